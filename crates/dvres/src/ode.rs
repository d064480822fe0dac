//! Fixed-step integration of first-order ODE systems. The model supplies derivatives
//! ([`System::derivatives`]); the integrator owns stepping, with `dt` always passed in.
//!
//! A leaf module: it knows nothing of vehicles, roads or runs. Which method and step a
//! vehicle run uses, and why, is documented in [`crate::sim`].

use serde::{Deserialize, Serialize};

/// A first-order ODE system `dx/dt = f(t, x)` with a per-run workspace.
pub trait System {
    /// Scratch space the derivative evaluation may write (outputs, road hints).
    type Work;
    /// Writes `dstate = f(t, state)`. Must not allocate.
    fn derivatives(&self, t_s: f64, state: &[f64], dstate: &mut [f64], work: &mut Self::Work);
    /// Projects the state back onto its manifold after a step (e.g. renormalises a
    /// quaternion). Default: nothing.
    fn normalize(&self, _state: &mut [f64]) {}
    /// Freezes the model's approximation `J` of the Jacobian ∂f/∂x over its stiff states at
    /// `state`, where `work` holds the evaluation (the start of the step), for
    /// [`Self::solve_shifted`]. Only [`IntegratorKind::Ros2`] calls it. Default: `J = 0`.
    fn freeze_jacobian(&self, _state: &[f64], _work: &mut Self::Work) {}
    /// Solves `(I − g·J)·z = v` in place for the frozen `J` (`g` = γ·h, s). Default: `z = v`
    /// (`J = 0`), which makes [`IntegratorKind::Ros2`] Heun's method.
    fn solve_shifted(&self, _g_s: f64, _v: &mut [f64], _work: &Self::Work) {}
}

/// Which fixed-step method to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Classic 4th-order Runge–Kutta (4 evaluations per step). Default.
    #[default]
    Rk4,
    /// Heun's 2nd-order method (2 evaluations per step), for comparisons.
    Heun,
    /// The linearly implicit two-stage Rosenbrock-W method ROS2 (Verwer, Spee, Blom and
    /// Hundsdorfer 1999) with γ = 1 − 1/√2, 2 evaluations per step: second order whatever
    /// the Jacobian `J` the model supplies ([`System::freeze_jacobian`]), A-stable on the
    /// states `J` covers exactly, Heun's method on the states it leaves out.
    Ros2,
}

/// ROS2's γ = 1 − 1/√2. Both roots of γ² − 2γ + 1/2 = 0 give an A-stable method whose
/// stability function vanishes at infinity; this one has the smaller error constant on the
/// solved states (|3γ² − 2γ³ − 1/6| = 0.04 against 1.38 for 1 + 1/√2), which shows as the
/// wheel-hop amplitude the full model keeps at 10 ms. Verwer's 1 + 1/√2 keeps solutions
/// positive, which a vehicle does not need.
const ROS2_GAMMA: f64 = 1.0 - std::f64::consts::FRAC_1_SQRT_2;

/// A fixed-step integrator with preallocated stage buffers (no allocation per step).
#[derive(Debug, Clone)]
pub struct Integrator {
    kind: IntegratorKind,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Integrator {
    /// An integrator for states of dimension `n`.
    pub fn new(kind: IntegratorKind, n: usize) -> Self {
        Integrator {
            kind,
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            tmp: vec![0.0; n],
        }
    }

    /// Advances `state` from `t_s` to `t_s + dt_s`.
    pub fn step<S: System>(
        &mut self,
        sys: &S,
        t_s: f64,
        dt_s: f64,
        state: &mut [f64],
        work: &mut S::Work,
    ) {
        self.begin(sys, t_s, state, work);
        self.finish(sys, t_s, dt_s, state, work);
    }

    /// The first stage of a step: the derivative at (`t_s`, `state`). It leaves `work` holding
    /// the model's outputs at exactly that state (what a telemetry row records), so a caller
    /// that needs them does not evaluate the model a second time. Follow with [`Self::finish`].
    pub fn begin<S: System>(&mut self, sys: &S, t_s: f64, state: &[f64], work: &mut S::Work) {
        sys.derivatives(t_s, state, &mut self.k1, work);
    }

    /// The rest of the step begun by [`Self::begin`] at the same `t_s` and `state`: advances
    /// `state` to `t_s + dt_s`.
    pub fn finish<S: System>(
        &mut self,
        sys: &S,
        t_s: f64,
        dt_s: f64,
        state: &mut [f64],
        work: &mut S::Work,
    ) {
        let n = state.len();
        match self.kind {
            IntegratorKind::Rk4 => {
                let h2 = 0.5 * dt_s;
                axpy(&mut self.tmp, state, h2, &self.k1);
                sys.derivatives(t_s + h2, &self.tmp, &mut self.k2, work);
                axpy(&mut self.tmp, state, h2, &self.k2);
                sys.derivatives(t_s + h2, &self.tmp, &mut self.k3, work);
                axpy(&mut self.tmp, state, dt_s, &self.k3);
                sys.derivatives(t_s + dt_s, &self.tmp, &mut self.k4, work);
                let h6 = dt_s / 6.0;
                for (i, x) in state.iter_mut().enumerate().take(n) {
                    *x += h6 * (self.k1[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
                }
            }
            IntegratorKind::Heun => {
                axpy(&mut self.tmp, state, dt_s, &self.k1);
                sys.derivatives(t_s + dt_s, &self.tmp, &mut self.k2, work);
                for (i, x) in state.iter_mut().enumerate().take(n) {
                    *x += 0.5 * dt_s * (self.k1[i] + self.k2[i]);
                }
            }
            IntegratorKind::Ros2 => {
                // (I − γhJ)·k1 = f(y); (I − γhJ)·k2 = f(y + h·k1) − 2·k1;
                // y ← y + h·(3/2·k1 + 1/2·k2).
                let g = ROS2_GAMMA * dt_s;
                sys.freeze_jacobian(state, work);
                sys.solve_shifted(g, &mut self.k1, work);
                axpy(&mut self.tmp, state, dt_s, &self.k1);
                sys.derivatives(t_s + dt_s, &self.tmp, &mut self.k2, work);
                for (k2, k1) in self.k2.iter_mut().zip(&self.k1) {
                    *k2 -= 2.0 * k1;
                }
                sys.solve_shifted(g, &mut self.k2, work);
                for (i, x) in state.iter_mut().enumerate().take(n) {
                    *x += dt_s * (1.5 * self.k1[i] + 0.5 * self.k2[i]);
                }
            }
        }
        sys.normalize(state);
    }
}

/// `out = x + h·k`, element-wise.
#[inline]
fn axpy(out: &mut [f64], x: &[f64], h: f64, k: &[f64]) {
    for ((o, xi), ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + h * ki;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator x'' = −ω²x, with the deliberately wrong Jacobian J = −c·I for
    /// ROS2 (a W-method keeps its order whatever J is; c = 0 is Heun).
    struct Oscillator {
        omega: f64,
        c: f64,
    }
    impl System for Oscillator {
        type Work = ();
        fn derivatives(&self, _t: f64, x: &[f64], dx: &mut [f64], _w: &mut ()) {
            dx[0] = x[1];
            dx[1] = -self.omega * self.omega * x[0];
        }
        fn solve_shifted(&self, g: f64, v: &mut [f64], _w: &()) {
            for z in v.iter_mut() {
                *z /= 1.0 + g * self.c;
            }
        }
    }

    const TOL_RK4: f64 = 1e-6;
    /// ROS2 on the slow state of a stiff pair: relative error against the closed form.
    const TOL_ROS2_SLOW: f64 = 1e-4;
    /// ROS2 on the stiff state: it follows its quasi-steady value to within about one step's
    /// relative change of the slow state that drives it (h·|y₂'/y₂| = 1 % here), the order
    /// a W-method keeps in the stiff limit.
    const TOL_ROS2_STIFF: f64 = 0.01;
    /// Observed order against the nominal one.
    const TOL_ORDER: f64 = 0.3;

    /// A stiff rate driven by a slow one: y₁' = −λ·y₁ + y₂, y₂' = −y₂. ROS2 solves the stiff
    /// rate (J = diag(−λ, 0)) or leaves it out (`solve` false: Heun).
    struct StiffPair {
        lambda: f64,
        solve: bool,
    }
    impl System for StiffPair {
        type Work = ();
        fn derivatives(&self, _t: f64, x: &[f64], dx: &mut [f64], _w: &mut ()) {
            dx[0] = -self.lambda * x[0] + x[1];
            dx[1] = -x[1];
        }
        fn solve_shifted(&self, g: f64, v: &mut [f64], _w: &()) {
            if self.solve {
                v[0] /= 1.0 + g * self.lambda;
            }
        }
    }

    fn integrate<S: System<Work = ()>>(
        sys: &S,
        kind: IntegratorKind,
        x0: &[f64],
        dt: f64,
        t_end: f64,
    ) -> Vec<f64> {
        let mut integ = Integrator::new(kind, x0.len());
        let mut x = x0.to_vec();
        let n = (t_end / dt).round() as usize;
        for k in 0..n {
            integ.step(sys, k as f64 * dt, dt, &mut x, &mut ());
        }
        x
    }

    #[test]
    fn ros2_is_second_order_with_any_jacobian() {
        let exact = (2.0_f64).cos();
        for c in [0.0, 5.0, 50.0] {
            let sys = Oscillator { omega: 2.0, c };
            let err = |dt: f64| {
                (integrate(&sys, IntegratorKind::Ros2, &[1.0, 0.0], dt, 1.0)[0] - exact).abs()
            };
            let order = (err(0.002) / err(0.001)).log2();
            assert!(
                (order - 2.0).abs() < TOL_ORDER,
                "J = −{c}·I: observed order {order}"
            );
        }
    }

    #[test]
    fn ros2_steps_a_stiff_rate_far_beyond_the_explicit_bound() {
        // λ·h = 100: Heun's bound is 2, RK4's 2.78.
        let (lambda, dt, t_end) = (1.0e4, 0.01, 1.0);
        let sys = StiffPair {
            lambda,
            solve: true,
        };
        let x = integrate(&sys, IntegratorKind::Ros2, &[1.0, 1.0], dt, t_end);
        let slow = (-t_end).exp();
        let follows = slow / (lambda - 1.0);
        assert!(
            (x[1] - slow).abs() < TOL_ROS2_SLOW * slow,
            "{} vs {slow}",
            x[1]
        );
        assert!(
            (x[0] - follows).abs() < TOL_ROS2_STIFF * follows,
            "{} vs {follows}",
            x[0]
        );
        let sys = StiffPair {
            lambda,
            solve: false,
        };
        let heun = integrate(&sys, IntegratorKind::Ros2, &[1.0, 1.0], dt, 0.1);
        assert!(
            heun[0].is_nan() || heun[0].abs() >= 10.0,
            "without the solve the step is unstable: {}",
            heun[0]
        );
    }

    #[test]
    fn rk4_follows_the_harmonic_oscillator_closed_form_and_converges_at_fourth_order() {
        let sys = Oscillator { omega: 2.0, c: 0.0 };
        let run = |dt: f64| {
            (integrate(&sys, IntegratorKind::Rk4, &[1.0, 0.0], dt, 1.0)[0] - (2.0_f64).cos()).abs()
        };
        let e1 = run(0.01);
        let e2 = run(0.005);
        assert!(e1 < TOL_RK4, "error {e1}");
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < TOL_ORDER, "observed order {order}");
    }
}
