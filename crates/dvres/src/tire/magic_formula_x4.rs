//! The PAC2002 equations of [`super::magic_formula`] evaluated for four tires at once, one
//! tire per SIMD lane (`wide::f64x4`: AVX registers where the build targets them, two SSE2
//! halves otherwise).
//!
//! Same equations, same clamps and the same guards as the scalar [`Pac2002::forces`], written
//! without branches: each guard computes both sides and selects per lane. The transcendental
//! functions are polynomial instead of libm's: `wide`'s (Cephes / Agner Fog's vector class
//! library, about 1 ulp), and for sine and cosine, whose arguments here are bounded by the
//! shape factor times π/2, a Taylor sum on the argument reflected into [−π/2, π/2]
//! (`sin_mf`, `cos_mf`); so a lane agrees with the scalar evaluation to roundoff (the test
//! below holds it to `TOL_LANE_REL` of μ·Fz). A vehicle's tires are evaluated in groups of
//! four ([`super::TireModel::forces_batch`]): a car in one call, `heavy_duty`'s 16 tires in
//! four. It is the model's hot path (two thirds of a simulation's time in the scalar form).

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2};

use wide::{f64x4, CmpGt, CmpLt, CmpNe};

use super::{Pac2002, TireForces, TireInput};

/// Lanes per evaluation.
pub const LANES: usize = 4;

#[inline(always)]
fn splat(x: f64) -> f64x4 {
    f64x4::splat(x)
}

#[inline(always)]
fn gather(inputs: &[TireInput; LANES], f: impl Fn(&TireInput) -> f64) -> f64x4 {
    f64x4::from([f(&inputs[0]), f(&inputs[1]), f(&inputs[2]), f(&inputs[3])])
}

/// −1 where `x < 0`, else +1 (the scalar `sgn`).
#[inline(always)]
fn sgn(x: f64x4) -> f64x4 {
    x.cmp_lt(f64x4::ZERO).blend(splat(-1.0), f64x4::ONE)
}

/// Taylor coefficients (−1)ᵏ/(2k+1)! of sin r = r·Σ cₖ·r²ᵏ, k = 0 … 9, highest first.
const SIN_TAYLOR: [f64; 10] = [
    -1.0 / 121_645_100_408_832_000.0, // −1/19!
    1.0 / 355_687_428_096_000.0,      // 1/17!
    -1.0 / 1_307_674_368_000.0,       // −1/15!
    1.0 / 6_227_020_800.0,            // 1/13!
    -1.0 / 39_916_800.0,              // −1/11!
    1.0 / 362_880.0,                  // 1/9!
    -1.0 / 5_040.0,                   // −1/7!
    1.0 / 120.0,                      // 1/5!
    -1.0 / 6.0,                       // −1/3!
    1.0,
];

/// sin r for |r| ≤ π/2: the Taylor series to r¹⁹, whose remainder there is below
/// (π/2)²¹/21! = 2.6e-16.
#[inline(always)]
fn sin_half_pi(r: f64x4) -> f64x4 {
    let r2 = r * r;
    let mut p = splat(SIN_TAYLOR[0]);
    for c in &SIN_TAYLOR[1..] {
        p = p.mul_add(r2, splat(*c));
    }
    r * p
}

/// sin x for the Magic Formula's bounded arguments (C·atan(·), |x| < C·π/2): lanes with
/// |x| ≤ π are reflected into [−π/2, π/2] (sin x = sin(±π − x)) and summed by
/// [`sin_half_pi`]; a batch with any lane beyond ±π takes `wide`'s general sine. `wide`
/// computes its sine and cosine together and the Magic Formula needs one of them, so this
/// costs about a third of `wide::f64x4::sin`; the two agree to a few 1e-16.
#[inline(always)]
fn sin_mf(x: f64x4) -> f64x4 {
    let pi = splat(std::f64::consts::PI);
    let ax = x.abs();
    if ax.cmp_gt(pi).any() {
        return x.sin();
    }
    let reflected = x.cmp_lt(f64x4::ZERO).blend(-pi, pi) - x;
    sin_half_pi(ax.cmp_gt(splat(FRAC_PI_2)).blend(reflected, x))
}

/// cos x for |x| ≤ π as sin(π/2 − |x|) ([`sin_half_pi`]); beyond ±π `wide`'s cosine, as
/// [`sin_mf`].
#[inline(always)]
fn cos_mf(x: f64x4) -> f64x4 {
    let ax = x.abs();
    if ax.cmp_gt(splat(std::f64::consts::PI)).any() {
        return x.cos();
    }
    sin_half_pi(splat(FRAC_PI_2) - ax)
}

/// `y = D·sin(C·atan(B·x − E·(B·x − atan(B·x))))`.
#[inline(always)]
fn magic(b: f64x4, c: f64x4, d: f64x4, e: f64x4, x: f64x4) -> f64x4 {
    let bx = b * x;
    d * sin_mf(c * (bx - e * (bx - bx.atan())).atan())
}

/// The combined-slip weighting function `cos(C·atan(B·x − E·(B·x − atan(B·x))))`.
#[inline(always)]
fn weight(b: f64x4, c: f64x4, e: f64x4, x: f64x4) -> f64x4 {
    let bx = b * x;
    cos_mf(c * (bx - e * (bx - bx.atan())).atan())
}

/// cos(atan x) = 1/√(1 + x²).
#[inline(always)]
fn cos_atan(x: f64x4) -> f64x4 {
    f64x4::ONE / (f64x4::ONE + x * x).sqrt()
}

/// `x` where it is finite, else `fallback`.
#[inline(always)]
fn finite_or(x: f64x4, fallback: f64x4) -> f64x4 {
    x.is_finite().blend(x, fallback)
}

/// The per-lane values the aligning moment reads.
#[derive(Clone, Copy)]
struct MomentLanes {
    alpha: f64x4,
    kappa: f64x4,
    gamma: f64x4,
    fz: f64x4,
    dfz: f64x4,
    lmuy: f64x4,
    kx: f64x4,
    ky: f64x4,
    shy: f64x4,
    svy: f64x4,
    by: f64x4,
    cy: f64x4,
    fx: f64x4,
    fy: f64x4,
    svyk: f64x4,
}

impl Pac2002 {
    /// Four tires' forces and aligning moments, exactly as four calls of
    /// [`Pac2002::forces`] (`moment` true) or [`Pac2002::forces_xy`] (false), to roundoff.
    #[inline]
    pub fn forces_x4(&self, inputs: &[TireInput; LANES], moment: bool) -> [TireForces; LANES] {
        if moment {
            self.eval_x4::<true>(inputs)
        } else {
            self.eval_x4::<false>(inputs)
        }
    }

    #[inline]
    fn eval_x4<const MOMENT: bool>(&self, inputs: &[TireInput; LANES]) -> [TireForces; LANES] {
        let zero = f64x4::ZERO;
        let one = f64x4::ONE;
        let fz_in = gather(inputs, |i| i.fz_n);
        let mu_in = gather(inputs, |i| i.road_friction);
        // Lanes off the ground, without friction or with a non-finite load give zero forces;
        // they are evaluated at a harmless load and masked at the end.
        let valid = fz_in.cmp_gt(zero) & mu_in.cmp_gt(zero) & fz_in.is_finite();
        let fz0 = self.fnomin_n * self.lfzo;
        let fz_s = valid.blend(fz_in, splat(fz0));
        let mu_road = valid.blend(mu_in, one);

        let speed = gather(inputs, |i| i.speed_mps).abs();
        let fade = finite_or((speed / splat(self.vxlow_mps)).min(one), one);
        let alpha_raw = gather(inputs, |i| i.slip_angle_rad);
        let alpha_raw = alpha_raw.is_nan().blend(zero, alpha_raw);
        let alpha_clamped = alpha_raw.max(splat(-FRAC_PI_2)).min(splat(FRAC_PI_2));
        let alpha = splat(self.alpha_sign) * alpha_clamped * fade;
        let kappa_raw = gather(inputs, |i| i.slip_ratio);
        let kappa = kappa_raw.is_finite().blend(
            splat(self.kappa_sign) * kappa_raw.max(splat(-1.0)).min(one),
            zero,
        );
        let gamma_raw = gather(inputs, |i| i.camber_rad);
        let gamma = gamma_raw
            .is_finite()
            .blend(gamma_raw.max(splat(-0.5)).min(splat(0.5)), zero);

        let fz = fz_s.min(splat(self.fzmax_n));
        let inv_fz0 = splat(1.0 / fz0);
        let dfz = (fz - splat(fz0)) * inv_fz0;
        let scale_out = fz_s / fz;
        let lmux = splat(self.lmux / self.mu_ref_x) * mu_road;
        let lmuy = splat(self.lmuy / self.mu_ref_y) * mu_road;
        let s = splat;

        let (fx0, kx) = self.pure_longitudinal_x4(kappa, gamma, dfz, fz, lmux);

        // --- pure lateral (4.E19–4.E30)
        let gamma_y = gamma * s(self.lgay);
        let shy = (s(self.phy1) + s(self.phy2) * dfz) * s(self.lhy) + s(self.phy3) * gamma_y;
        let alpha_y = alpha + shy;
        let cy = s(self.pcy1 * self.lcy);
        let muy =
            ((s(self.pdy1) + s(self.pdy2) * dfz) * (one - s(self.pdy3) * gamma_y * gamma_y) * lmuy)
                .max(zero);
        let dy = muy * fz;
        let ey = ((s(self.pey1) + s(self.pey2) * dfz)
            * (one + s(self.pey5) * gamma_y * gamma_y
                - (s(self.pey3) + s(self.pey4) * gamma_y) * sgn(alpha_y))
            * s(self.ley))
        .min(one);
        let x_ky = fz / ((s(self.pky2) + s(self.pky5) * gamma_y * gamma_y) * s(fz0));
        let shape = if self.pky4 == 2.0 {
            s(2.0) * x_ky / (one + x_ky * x_ky)
        } else {
            sin_mf(s(self.pky4) * x_ky.atan())
        };
        let ky = s(self.pky1 * fz0) * shape * (one - s(self.pky3) * gamma_y.abs()) * s(self.lky);
        let svy = fz
            * ((s(self.pvy1) + s(self.pvy2) * dfz) * s(self.lvy)
                + (s(self.pvy3) + s(self.pvy4) * dfz) * gamma_y)
            * lmuy;
        let has_dy = dy.cmp_gt(s(1e-9));
        let dy_safe = has_dy.blend(dy, one);
        let by = has_dy.blend(ky / (cy * dy_safe), zero);
        let fy0 = has_dy.blend(magic(by, cy, dy_safe, ey, alpha_y) + svy, zero);

        // --- combined slip (4.E50–4.E67)
        let combined_x = self.rbx1 != 0.0 && self.rcx1 != 0.0;
        let combined_y = self.rby1 != 0.0 && self.rcy1 != 0.0;
        let fx = if combined_x {
            let bxa = s(self.rbx1) * cos_atan(s(self.rbx2) * kappa) * s(self.lxal);
            let cxa = s(self.rcx1);
            let exa = (s(self.rex1) + s(self.rex2) * dfz).min(one);
            let shxa = s(self.rhx1);
            let g0 = weight(bxa, cxa, exa, shxa);
            let g = weight(bxa, cxa, exa, alpha + shxa);
            let gxa = g0.abs().cmp_gt(s(1e-9)).blend(g / g0, one);
            gxa * fx0
        } else {
            fx0
        };
        let (fy, svyk) = if combined_y {
            let byk = s(self.rby1) * cos_atan(s(self.rby2) * (alpha - s(self.rby3))) * s(self.lyka);
            let cyk = s(self.rcy1);
            let eyk = (s(self.rey1) + s(self.rey2) * dfz).min(one);
            let shyk = s(self.rhy1) + s(self.rhy2) * dfz;
            let g0 = weight(byk, cyk, eyk, shyk);
            let g = weight(byk, cyk, eyk, kappa + shyk);
            let gyk = g0.abs().cmp_gt(s(1e-9)).blend(g / g0, one);
            let dvyk = muy * fz * (s(self.rvy1) + s(self.rvy2) * dfz + s(self.rvy3) * gamma_y);
            // Zero where κ = 0 or DVyκ = 0 (sin(atan 0) = 0), as the scalar form's shortcut.
            let svyk = dvyk
                * cos_atan(s(self.rvy4) * alpha)
                * sin_mf(s(self.rvy5) * (s(self.rvy6) * kappa).atan())
                * s(self.lvyka);
            (gyk * fy0 + svyk, svyk)
        } else {
            (fy0, zero)
        };

        // --- aligning moment (4.E31–4.E49, 4.E71–4.E78)
        let mz = if MOMENT {
            self.aligning_moment_x4(&MomentLanes {
                alpha,
                kappa,
                gamma,
                fz,
                dfz,
                lmuy,
                kx,
                ky,
                shy,
                svy,
                by,
                cy,
                fx,
                fy,
                svyk,
            })
        } else {
            zero
        };

        let fx_n = s(self.kappa_sign) * fx * scale_out;
        let fy_n = fy * scale_out;
        let mz_nm = mz * scale_out;
        let ok = valid & fx_n.is_finite() & fy_n.is_finite() & mz_nm.is_finite();
        let fx_n = ok.blend(fx_n, zero).to_array();
        let fy_n = ok.blend(fy_n, zero).to_array();
        let mz_nm = ok.blend(mz_nm, zero).to_array();
        std::array::from_fn(|k| TireForces {
            fx_n: fx_n[k],
            fy_n: fy_n[k],
            mz_nm: mz_nm[k],
        })
    }

    /// Pure longitudinal force Fx0 (4.E9–4.E18) and the slip stiffness Kx of four lanes.
    #[inline(always)]
    fn pure_longitudinal_x4(
        &self,
        kappa: f64x4,
        gamma: f64x4,
        dfz: f64x4,
        fz: f64x4,
        lmux: f64x4,
    ) -> (f64x4, f64x4) {
        let (zero, one, s) = (f64x4::ZERO, f64x4::ONE, splat);
        let gamma_x = gamma * s(self.lgax);
        let shx = (s(self.phx1) + s(self.phx2) * dfz) * s(self.lhx);
        let kappa_x = kappa + shx;
        let cx = s(self.pcx1 * self.lcx);
        let mux =
            ((s(self.pdx1) + s(self.pdx2) * dfz) * (one - s(self.pdx3) * gamma_x * gamma_x) * lmux)
                .max(zero);
        let dx = mux * fz;
        let ex = ((s(self.pex1) + s(self.pex2) * dfz + s(self.pex3) * dfz * dfz)
            * (one - s(self.pex4) * sgn(kappa_x))
            * s(self.lex))
        .min(one);
        let kx =
            fz * (s(self.pkx1) + s(self.pkx2) * dfz) * (s(self.pkx3) * dfz).exp() * s(self.lkx);
        let svx = fz * (s(self.pvx1) + s(self.pvx2) * dfz) * s(self.lvx) * lmux;
        let has_dx = dx.cmp_gt(s(1e-9));
        let dx_safe = has_dx.blend(dx, one);
        let bx = kx / (cx * dx_safe);
        let fx0 = has_dx.blend(magic(bx, cx, dx_safe, ex, kappa_x) + svx, zero);
        (fx0, kx)
    }

    /// Aligning moment of four lanes (4.E31–4.E49, 4.E71–4.E78), as
    /// `Pac2002::aligning_moment` lane by lane.
    #[inline(always)]
    fn aligning_moment_x4(&self, m: &MomentLanes) -> f64x4 {
        let MomentLanes {
            alpha,
            kappa,
            gamma,
            fz,
            dfz,
            lmuy,
            kx,
            ky,
            shy,
            svy,
            by,
            cy,
            fx,
            fy,
            svyk,
        } = *m;
        let zero = f64x4::ZERO;
        let one = f64x4::ONE;
        let s = splat;
        let fz0 = self.fnomin_n * self.lfzo;
        let inv_fz0 = splat(1.0 / fz0);
        let r0 = self.unloaded_radius_m;
        let gamma_z = gamma * s(self.lgaz);
        let cos_alpha = cos_mf(alpha);
        let sht = s(self.qhz1) + s(self.qhz2) * dfz + (s(self.qhz3) + s(self.qhz4) * dfz) * gamma_z;
        let alpha_t = alpha + sht;
        let lky_lmuy = s(self.lky) / lmuy;
        let bt = (s(self.qbz1) + s(self.qbz2) * dfz + s(self.qbz3) * dfz * dfz)
            * (one + s(self.qbz4) * gamma_z + s(self.qbz5) * gamma_z.abs())
            * lky_lmuy;
        let ct = s(self.qcz1);
        let dt = fz
            * (s(self.qdz1) + s(self.qdz2) * dfz)
            * (one + s(self.qdz3) * gamma_z + s(self.qdz4) * gamma_z * gamma_z)
            * s(r0 / fz0)
            * s(self.ltr);
        let has_ky = ky.abs().cmp_gt(s(1e-9));
        let ky_safe = has_ky.blend(ky, one);
        let shf = has_ky.blend(shy + svy / ky_safe, shy);
        let alpha_r = alpha + shf;
        let br = s(self.qbz9) * lky_lmuy + s(self.qbz10) * by * cy;
        let dr = fz
            * ((s(self.qdz6) + s(self.qdz7) * dfz) * s(self.lres)
                + (s(self.qdz8) + s(self.qdz9) * dfz) * gamma_z)
            * s(r0)
            * lmuy;
        // equivalent slip angles (4.E77–4.E78); with κ = 0 they equal α_t and α_r
        let kx_ky = has_ky.blend(kx / ky_safe, zero);
        let k2 = (kx_ky * kappa) * (kx_ky * kappa);
        let combined = k2.cmp_ne(zero);
        let equivalent = |a: f64x4| {
            let t = sin_mf(a) / cos_mf(a);
            combined.blend((t * t + k2).sqrt().atan() * sgn(a), a)
        };
        let alpha_t_eq = equivalent(alpha_t);
        let alpha_r_eq = equivalent(alpha_r);
        let et = ((s(self.qez1) + s(self.qez2) * dfz + s(self.qez3) * dfz * dfz)
            * (one
                + (s(self.qez4) + s(self.qez5) * gamma_z)
                    * s(FRAC_2_PI)
                    * (bt * ct * alpha_t).atan()))
        .min(one);
        let trail = dt * weight(bt, ct, et, alpha_t_eq) * cos_alpha;
        let mzr = dr * cos_atan(br * alpha_r_eq) * cos_alpha;
        let arm = s(r0)
            * (s(self.ssz1)
                + s(self.ssz2) * (fy * inv_fz0)
                + (s(self.ssz3) + s(self.ssz4) * dfz) * gamma_z)
            * s(self.ls);
        -trail * (fy - svyk) + mzr + arm * fx
    }
}

/// Largest difference allowed between a lane and the scalar evaluation, as a fraction of
/// μ·Fz (and of μ·Fz·R0 for Mz): roundoff of the two function libraries.
#[cfg(test)]
const TOL_LANE_REL: f64 = 1e-12;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tire::BUILTIN_TIRES;

    /// A deterministic spread of states: loads from lift-off to 2.5·Fz0, slip to saturation
    /// both ways, camber, three frictions, crawling to highway speed, and bad values.
    fn states(fz0: f64) -> Vec<TireInput> {
        let mut out = Vec::new();
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..4000 {
            out.push(TireInput {
                fz_n: fz0 * (2.6 * next() - 0.1),
                slip_angle_rad: 0.5 * (next() - 0.5),
                slip_ratio: 0.6 * (next() - 0.5),
                camber_rad: 0.1 * (next() - 0.5),
                road_friction: [0.2, 0.6, 1.0][(next() * 3.0) as usize % 3],
                speed_mps: 40.0 * next(),
            });
        }
        for bad in [f64::NAN, f64::INFINITY, -1.0, 0.0] {
            out.push(TireInput {
                fz_n: bad,
                slip_angle_rad: 0.05,
                slip_ratio: 0.01,
                camber_rad: 0.0,
                road_friction: 0.9,
                speed_mps: 20.0,
            });
            out.push(TireInput {
                fz_n: fz0,
                slip_angle_rad: bad,
                slip_ratio: bad,
                camber_rad: bad,
                road_friction: if bad.is_nan() { bad } else { 0.9 },
                speed_mps: bad,
            });
        }
        out
    }

    #[test]
    fn bounded_sine_and_cosine_match_libm_to_roundoff_and_fall_back_beyond_pi() {
        let mut worst: f64 = 0.0;
        for i in 0..=40_000 {
            let x = -3.5 + 7.0 * i as f64 / 40_000.0;
            let v = f64x4::from([x, -x, 0.5 * x, 0.9 * x]);
            let (s, c) = (sin_mf(v).to_array(), cos_mf(v).to_array());
            for (k, xk) in [x, -x, 0.5 * x, 0.9 * x].into_iter().enumerate() {
                worst = worst
                    .max((s[k] - xk.sin()).abs())
                    .max((c[k] - xk.cos()).abs());
            }
        }
        assert!(worst < 2e-15, "largest difference {worst:e}");
    }

    #[test]
    fn four_lanes_equal_four_scalar_evaluations_for_every_builtin_tire() {
        for builtin in BUILTIN_TIRES {
            let tire = Pac2002::from_tir_str(builtin.tir).expect("parse");
            let fz0 = tire.nominal_load_n();
            let r0 = tire.unloaded_radius_m();
            let inputs = states(fz0);
            let mut worst: f64 = 0.0;
            for chunk in inputs.chunks_exact(LANES) {
                let lanes: [TireInput; LANES] = chunk.try_into().expect("four");
                for moment in [true, false] {
                    let batch = tire.forces_x4(&lanes, moment);
                    for (inp, got) in lanes.iter().zip(batch) {
                        let want = if moment {
                            tire.forces(inp)
                        } else {
                            tire.forces_xy(inp)
                        };
                        let scale = (inp.road_friction.abs() * inp.fz_n.abs()).max(1.0);
                        let scale = if scale.is_finite() { scale } else { 1.0 };
                        worst = worst
                            .max((got.fx_n - want.fx_n).abs() / scale)
                            .max((got.fy_n - want.fy_n).abs() / scale)
                            .max((got.mz_nm - want.mz_nm).abs() / (scale * r0));
                        assert!(
                            got.fx_n.is_finite() && got.fy_n.is_finite() && got.mz_nm.is_finite()
                        );
                    }
                }
            }
            assert!(
                worst <= TOL_LANE_REL,
                "{}: largest difference {worst:e} of μ·Fz",
                builtin.name
            );
        }
    }
}
