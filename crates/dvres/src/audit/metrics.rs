//! Metrics of one closed-loop run over a curve window, and its outcome class (DESIGN §6).
//!
//! Rows are the telemetry rows (T = 0.01 s, seed 002) whose CG station lies in the window
//! [start_station_m, end_station_m] of the curve (start of the entry transition to the end
//! of the exit transition, seed 002 t₁ … t₂).
//!
//! - F_max, F_RMS of the total lateral tire force ΣFy (seed 002 eq. 8, 10, 11), signed toward
//!   the curve's inside before the max so a counter-force does not count as demand.
//! - F_lf, seed 002 eq. 7: m·(v²|κ|·cos α − g·sin α), α = atan(e) with e the superelevation
//!   toward the inside at the CG's station, max over the window.
//! - LTR (seed 003 eq. 17), per axle and whole vehicle, max of |LTR| and RMS.
//! - Friction demand: the mean over the arc of ΣFy/ΣFz (toward the inside), the tires'
//!   share of the weight component in the road plane; for a point mass it is
//!   (v²/(gR) − e)/(1 + e·v²/(gR)) ≈ v²/(gR) − e.
//!
//! - Speed held: the lowest speed over the window (of the whole run when it never reached
//!   the window). A constant-target run falls below its target when the vehicle cannot hold
//!   it — power-limited up a grade — and the audit caps its search there
//!   ([`crate::audit::recommend::attainable_speed_kmh`]).
//!
//! Outcome (worst applies): `rollover` on [`Termination::Rollover`] or an axle at
//! |LTR| ≥ [`WHEEL_LIFT_LTR`] for ≥ [`ROLLOVER_HOLD_S`]; `loss_of_control` on a spin (or a run
//! that stalled or timed out: the driver lost the vehicle); `lane_departure` when
//! |offset| + width/2 > lane_width/2 anywhere in the window, or off road;
//! `slight_side_slip` when a tire's utilisation stays ≥ [`SLIP_UTILISATION`] for
//! ≥ [`SLIP_HOLD_S`] while it carries at least [`SLIP_MIN_LOAD_SHARE`] of its axle's mean
//! tire load (a wheel that is lifting off belongs to the rollover test), or an axle's lateral
//! force ΣFy/(Σμ·Fz) stays ≥ [`AXLE_SATURATION`] as long.

use crate::audit::report::{Outcome, RunMetrics};
use crate::road::{Curve, Direction, Surface};
use crate::sim::{Telemetry, Termination};
use crate::units::{mps_to_kmh, G_MPS2, TELEMETRY_PERIOD_S};

/// |LTR| that means a wheel has lifted (seed 000: wheel lift = ±1), with float slack.
pub const WHEEL_LIFT_LTR: f64 = 0.999;
/// How long an axle must stay lifted to count as rollover, s.
pub const ROLLOVER_HOLD_S: f64 = 0.5;
/// Friction utilisation of a tire at its limit.
pub const SLIP_UTILISATION: f64 = 0.98;
/// Share of its axle's mean tire load below which a tire at its friction limit does not
/// count as side slip: 0.1 (for single tires, the inner wheel of an axle at |LTR| ≥ 0.9).
/// Such a wheel is lifting off — the rollover criterion's business — and any drive or
/// brake torque spins it whatever the road's friction (measured: the inner front wheel of
/// `heavy_duty` on the R 60 m curve of `tests/audit_vehicles.rs` at 45 km/h, 1.2 kN of its
/// 32 kN static load, saturated by 0.9 kN of drive force while the vehicle held its lane).
pub const SLIP_MIN_LOAD_SHARE: f64 = 0.1;
/// Lateral utilisation of an axle (ΣFy / Σμ·Fz) at which the axle saturates: with load
/// transfer and the Magic Formula's load sensitivity an axle peaks below 1.
pub const AXLE_SATURATION: f64 = 0.95;
/// How long a tire or axle must stay at its limit to count as side slip, s.
pub const SLIP_HOLD_S: f64 = 0.1;
/// Averaging window of the LTR the rollover criterion uses, s: long enough to average out
/// wheel hop on a rough road (10–15 Hz) — a wheel unloading over a bump is not a rollover —
/// short against the body's roll mode (1–2 Hz).
pub const ROLLOVER_LTR_WINDOW_S: f64 = 0.2;

/// A run's metrics plus what the audit's criteria need beyond the report fields.
#[derive(Debug, Clone, PartialEq)]
pub struct RunEvaluation {
    /// The report metrics.
    pub metrics: RunMetrics,
    /// Mean friction demand ΣFy/ΣFz over the arc (module docs); over the window when the
    /// curve has no arc rows.
    pub friction_demand_mean: f64,
    /// True when a tire or an axle reached its friction limit (the `slight_side_slip` test
    /// of the module docs), whatever the worse outcome that followed.
    pub at_friction_limit: bool,
    /// How loaded the tires at their friction limit were: the largest share s of its axle's
    /// mean tire load such that a tire stayed at utilisation ≥ [`SLIP_UTILISATION`] with
    /// load share ≥ s for [`SLIP_HOLD_S`]; 1 (and more, for a tire above the mean) when an
    /// axle saturated ([`AXLE_SATURATION`]); 0 when nothing reached its limit. A wheel of an
    /// axle at |LTR| = L on a two-tire axle has share 1 − L: `at_friction_limit` counts
    /// shares ≥ [`SLIP_MIN_LOAD_SHARE`], the side-friction reference only those of tires the
    /// rollover criterion has not claimed (`dvres::audit::recommend` module docs).
    pub friction_limit_load_share: f64,
    /// Largest |LTR| of the whole vehicle or of any axle after a centred moving average over
    /// [`ROLLOVER_LTR_WINDOW_S`]: what the rollover criterion compares with `ltr_limit`.
    pub rollover_ltr: f64,
    /// RMS over the window of the total lateral force toward the curve's inside only
    /// (outward values count as 0), N. Seed 002 eq. 11 squares the force whatever its sign;
    /// at speeds below the balance speed √(g·R·e) of a banked curve the tires hold the
    /// vehicle *up* the bank and that F_RMS grows as the speed falls. The side-friction
    /// criterion is about the outward slide, so it uses this one.
    pub f_rms_inward_n: f64,
    /// Lowest speed over the curve window, km/h (over the whole run when no row lies in the
    /// window; 0 for an empty telemetry): the speed the run actually held, against its target
    /// speed `metrics.speed_kmh`.
    pub curve_speed_min_kmh: f64,
    /// Rows in the window.
    pub rows: usize,
    /// How the run ended.
    pub termination: Termination,
}

/// Longest run of consecutive `true` values, in rows.
fn longest_run(flags: impl Iterator<Item = bool>) -> usize {
    let (mut best, mut cur) = (0, 0);
    for f in flags {
        if f {
            cur += 1;
            best = best.max(cur);
        } else {
            cur = 0;
        }
    }
    best
}

/// Largest over windows of `len` consecutive values of the window's smallest value: the
/// highest level `values` stays at or above for `len` rows (0 when shorter than `len`).
fn held_min_max(values: &[f64], len: usize) -> f64 {
    let len = len.max(1);
    if values.len() < len {
        return 0.0;
    }
    values
        .windows(len)
        .map(|w| w.iter().copied().fold(f64::INFINITY, f64::min))
        .fold(0.0, f64::max)
}

/// Largest |centred moving average| of `signal` over `rows`, `half` rows either side.
fn smoothed_max_abs(signal: &[f64], rows: &[usize], half: usize) -> f64 {
    let (Some(&first), Some(&last)) = (rows.first(), rows.last()) else {
        return 0.0;
    };
    let n = signal.len();
    let mut best: f64 = 0.0;
    for i in first..=last.min(n.saturating_sub(1)) {
        let a = i.saturating_sub(half);
        let b = (i + half).min(n - 1);
        let mean = signal[a..=b].iter().sum::<f64>() / (b - a + 1) as f64;
        best = best.max(mean.abs());
    }
    best
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for v in values {
        s += v * v;
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        (s / n as f64).sqrt()
    }
}

/// Evaluates one run over `curve`'s window. `road` is the surface the run drove (for the
/// lane width, curvature and superelevation at each row), `vehicle_width_m` the vehicle's
/// overall width, `speed_kmh` the run's target speed (echoed in the metrics).
pub fn evaluate_run(
    telemetry: &Telemetry,
    road: &dyn Surface,
    curve: &Curve,
    vehicle_width_m: f64,
    speed_kmh: f64,
) -> RunEvaluation {
    let tel = telemetry;
    let inside = match curve.direction {
        Direction::Left => 1.0,
        Direction::Right => -1.0,
    };
    let rows: Vec<usize> = (0..tel.len())
        .filter(|&i| {
            tel.station_m[i] >= curve.start_station_m && tel.station_m[i] <= curve.end_station_m
        })
        .collect();
    let period = tel
        .t_s
        .windows(2)
        .next()
        .map(|w| w[1] - w[0])
        .filter(|p| *p > 0.0)
        .unwrap_or(TELEMETRY_PERIOD_S);
    let hold_rows = |s: f64| ((s / period).round() as usize).max(1);

    let total_fy: Vec<f64> = rows.iter().map(|&i| inside * tel.total_fy_n(i)).collect();
    let f_max_n = total_fy.iter().copied().fold(0.0, f64::max);
    let f_rms_n = rms(total_fy.iter().copied());
    let f_rms_inward_n = rms(total_fy.iter().map(|f| f.max(0.0)));

    let mut f_lf_n: f64 = 0.0;
    let mut deviation: f64 = 0.0;
    let mut departed = false;
    for &i in &rows {
        let c = road.centerline(tel.station_m[i]);
        let e_inside = c.cross_slope * inside;
        let alpha = e_inside.atan();
        let v = tel.speed_mps[i];
        let lf =
            tel.mass_kg * (v * v * c.curvature_per_m.abs() * alpha.cos() - G_MPS2 * alpha.sin());
        f_lf_n = f_lf_n.max(lf);
        let off = tel.lateral_offset_m[i].abs();
        deviation = deviation.max(off);
        if off + 0.5 * vehicle_width_m > 0.5 * c.lane_width_m {
            departed = true;
        }
    }

    let (mut f_wheel_max_n, mut f_wheel_max_wheel) = (0.0, String::new());
    let mut util_max: f64 = 0.0;
    let mut tire_slip = false;
    let mut limit_load_share: f64 = 0.0;
    for t in &tel.tires {
        for &i in &rows {
            let fy = t.fy_n[i].abs();
            if fy > f_wheel_max_n {
                f_wheel_max_n = fy;
                f_wheel_max_wheel = t.label.clone();
            }
            util_max = util_max.max(t.util[i]);
        }
        let on_axle: Vec<&_> = tel.tires.iter().filter(|o| o.axle == t.axle).collect();
        // Load share of the tire while at its friction limit (0 when below the limit).
        let share_at_limit: Vec<f64> = rows
            .iter()
            .map(|&i| {
                let mean =
                    on_axle.iter().map(|o| o.fz_n[i].max(0.0)).sum::<f64>() / on_axle.len() as f64;
                if t.util[i] >= SLIP_UTILISATION && mean > 0.0 {
                    t.fz_n[i].max(0.0) / mean
                } else {
                    0.0
                }
            })
            .collect();
        let share = held_min_max(&share_at_limit, hold_rows(SLIP_HOLD_S));
        limit_load_share = limit_load_share.max(share);
        if share >= SLIP_MIN_LOAD_SHARE {
            tire_slip = true;
        }
    }
    let axles = tel
        .ltr_axle
        .len()
        .max(tel.tires.iter().map(|t| t.axle).max().unwrap_or(0));
    let mut axle_slip = false;
    for a in 1..=axles {
        let saturated = rows.iter().map(|&i| {
            let (mut fy, mut cap) = (0.0, 0.0);
            for t in tel.tires.iter().filter(|t| t.axle == a) {
                fy += inside * t.fy_n[i];
                cap += t.friction[i] * t.fz_n[i].max(0.0);
            }
            cap > 0.0 && fy / cap >= AXLE_SATURATION
        });
        if longest_run(saturated) >= hold_rows(SLIP_HOLD_S) {
            axle_slip = true;
            limit_load_share = limit_load_share.max(1.0);
        }
    }

    let ltr_max = rows.iter().map(|&i| tel.ltr[i].abs()).fold(0.0, f64::max);
    let ltr_rms = rms(rows.iter().map(|&i| tel.ltr[i]));
    let ltr_max_per_axle: Vec<f64> = tel
        .ltr_axle
        .iter()
        .map(|a| rows.iter().map(|&i| a[i].abs()).fold(0.0, f64::max))
        .collect();
    let lifted = tel.ltr_axle.iter().any(|a| {
        longest_run(rows.iter().map(|&i| a[i].abs() >= WHEEL_LIFT_LTR))
            >= hold_rows(ROLLOVER_HOLD_S)
    });

    let half = hold_rows(0.5 * ROLLOVER_LTR_WINDOW_S);
    let rollover_ltr = tel
        .ltr_axle
        .iter()
        .map(|a| smoothed_max_abs(a, &rows, half))
        .fold(smoothed_max_abs(&tel.ltr, &rows, half), f64::max);

    let ay_max = rows
        .iter()
        .map(|&i| tel.ay_mps2[i].abs())
        .fold(0.0, f64::max);
    let sideslip_max = rows
        .iter()
        .map(|&i| tel.sideslip_deg[i].abs())
        .fold(0.0, f64::max);

    // Friction demand over the arc; the whole window when no row lies on the arc.
    let demand_of = |i: usize| {
        let fz: f64 = tel.tires.iter().map(|t| t.fz_n[i]).sum();
        if fz > 0.0 {
            Some(inside * tel.total_fy_n(i) / fz)
        } else {
            None
        }
    };
    let arc_rows: Vec<usize> = rows
        .iter()
        .copied()
        .filter(|&i| {
            tel.station_m[i] >= curve.arc_start_station_m
                && tel.station_m[i] <= curve.arc_end_station_m
        })
        .collect();
    let demand_rows = if arc_rows.is_empty() {
        &rows
    } else {
        &arc_rows
    };
    let demands: Vec<f64> = demand_rows.iter().filter_map(|&i| demand_of(i)).collect();
    let friction_demand_mean = if demands.is_empty() {
        0.0
    } else {
        demands.iter().sum::<f64>() / demands.len() as f64
    };

    let held_rows: Vec<usize> = if rows.is_empty() {
        (0..tel.len()).collect()
    } else {
        rows.clone()
    };
    let held_mps = held_rows
        .iter()
        .map(|&i| tel.speed_mps[i])
        .fold(f64::INFINITY, f64::min);
    let curve_speed_min_kmh = if held_mps.is_finite() {
        mps_to_kmh(held_mps)
    } else {
        0.0
    };

    let mut outcome = Outcome::None;
    if tire_slip || axle_slip {
        outcome = Outcome::SlightSideSlip;
    }
    if departed || tel.termination == Termination::OffRoad {
        outcome = Outcome::LaneDeparture;
    }
    if matches!(
        tel.termination,
        Termination::Spin | Termination::Stalled | Termination::Timeout
    ) {
        outcome = Outcome::LossOfControl;
    }
    if lifted || tel.termination == Termination::Rollover {
        outcome = Outcome::Rollover;
    }

    RunEvaluation {
        metrics: RunMetrics {
            speed_kmh,
            f_max_n,
            f_rms_n,
            f_lf_n,
            f_wheel_max_n,
            f_wheel_max_wheel,
            ltr_max,
            ltr_rms,
            ltr_max_per_axle,
            friction_utilisation_max: util_max,
            lateral_accel_max_ms2: ay_max,
            lateral_deviation_max_m: deviation,
            sideslip_max_deg: sideslip_max,
            outcome,
        },
        friction_demand_mean,
        at_friction_limit: tire_slip || axle_slip,
        friction_limit_load_share: limit_load_share,
        rollover_ltr,
        f_rms_inward_n,
        curve_speed_min_kmh,
        rows: rows.len(),
        termination: tel.termination,
    }
}
