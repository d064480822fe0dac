//! From runs to a recommendation: the five limit searches of DESIGN §6 on one shared run
//! cache, the recommended speed and its governing criterion, and design consistency.

use crate::audit::aashto::{
    aashto_side_friction, point_mass_comfort_speed_kmh, point_mass_speed_kmh,
};
use crate::audit::limits::{find_limit, LimitSearch, RunCache, SearchBounds, Verdict};
use crate::audit::metrics::{RunEvaluation, SLIP_UTILISATION};
use crate::audit::report::{Consistency, Criterion, Limits, Outcome};
use crate::units::G_MPS2;

/// What the searches need to know of the curve and vehicle besides the runs themselves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitInputs {
    /// Smallest radius of the curve, m.
    pub radius_m: f64,
    /// Superelevation toward the inside at the sharpest point.
    pub superelevation: f64,
    /// Smallest friction coefficient of the two wheel paths over the curve (under the condition).
    pub friction_min: f64,
    /// Static rollover threshold t/(2h) of the vehicle, g (for the first rollover guess).
    pub rollover_threshold_g: f64,
    /// Vehicle width, m, and lane width, m (for the lane-departure margin).
    pub vehicle_width_m: f64,
    /// Lane width at the curve, m.
    pub lane_width_m: f64,
    /// Side-friction safety margin δ (seed 002 eq. 12).
    pub safety_margin: f64,
    /// Rollover criterion on |LTR|.
    pub ltr_limit: f64,
    /// Search bounds: lowest / highest speed, km/h, and precision.
    pub bounds: SearchBounds,
}

/// All limit searches of one result and what follows from them.
#[derive(Debug, Clone, PartialEq)]
pub struct Recommendation {
    /// The report's limits (side slip, rollover, lane departure as first failing speeds;
    /// comfort and side friction as last passing speeds).
    pub limits: Limits,
    /// Recommended speed, km/h.
    pub recommended_speed_kmh: f64,
    /// The criterion that gives it.
    pub governing_criterion: Criterion,
    /// True when no criterion fails up to the top of the search: the recommendation is that
    /// top speed (the vehicle's, or `max_speed_kmh`), not a limit of the curve.
    pub top_speed_limited: bool,
    /// Raw searches: side slip, rollover, lane departure, comfort, side friction.
    pub searches: [LimitSearch; 5],
}

/// Side slip: a tire or axle at its friction limit, or worse than leaving the lane (spin,
/// rollover). A lane departure without a tire at its limit is a tracking failure, counted
/// by the lane-departure criterion only.
fn slip_verdict(ev: &RunEvaluation) -> Verdict {
    Verdict {
        fails: ev.at_friction_limit || ev.metrics.outcome >= Outcome::LossOfControl,
        margin: ev.metrics.friction_utilisation_max - SLIP_UTILISATION,
    }
}

/// Runs the five searches on `cache` and picks the recommendation (DESIGN §6):
/// recommended = the lowest of the criteria's highest passing speeds (side friction,
/// rollover, lane departure, comfort), rounded down to `speed_step_kmh`. When no criterion
/// fails up to the top of the search (the vehicle's top speed or `max_speed_kmh`), that top
/// speed rounded down is recommended and the criterion named is the one closest to its
/// limit there (largest ratio of demand to limit).
pub fn recommend<E>(
    cache: &mut RunCache<'_, E>,
    inp: &LimitInputs,
    speed_step_kmh: f64,
) -> Result<Recommendation, E> {
    let b = inp.bounds;
    let r = inp.radius_m;
    let e = inp.superelevation;
    let speed_for_demand = |d: f64| ((d + e).max(0.01) * G_MPS2 * r).sqrt() * 3.6;

    // Comfort: demand against AASHTO f(V).
    let comfort_guess = point_mass_comfort_speed_kmh(r, e).unwrap_or(b.max_kmh);
    let comfort_verdict = |v: f64, ev: &RunEvaluation| {
        let margin = ev.friction_demand_mean - aashto_side_friction(v);
        Verdict {
            fails: margin > 0.0 || slip_verdict(ev).fails,
            margin,
        }
    };
    let comfort = find_limit(cache, &comfort_verdict, comfort_guess, b)?;

    // Side slip: first tire at its limit.
    let slip_guess = 0.95 * point_mass_speed_kmh(r, e, inp.friction_min, 0.0).unwrap_or(b.max_kmh);
    let side_slip = find_limit(cache, &|_, ev| slip_verdict(ev), slip_guess, b)?;

    // Side friction: F_RMS ≤ (1 − δ)·F_RMS at side_slip_kmh (seed 002 eq. 12), with the
    // inward F_RMS (metrics::RunEvaluation::f_rms_inward_n) so the criterion rises with speed.
    let side_friction = match side_slip.fail_kmh {
        None => LimitSearch {
            pass_kmh: Some(b.max_kmh),
            fail_kmh: None,
        },
        Some(v_ss) => {
            // F_RMS at side slip; when that run ended early (it rolled or spun before or in
            // the window, e.g. on the previous curve of a reverse pair) its F_RMS is
            // truncated, so the largest F_RMS of the runs up to v_ss is taken.
            let at_slip = cache.get(v_ss)?.f_rms_inward_n;
            let f_ref = cache
                .evaluations()
                .filter(|(v, ev)| *v <= v_ss && ev.f_rms_inward_n.is_finite())
                .map(|(_, ev)| ev.f_rms_inward_n)
                .fold(if at_slip.is_finite() { at_slip } else { 0.0 }, f64::max);
            let f_allowed = (1.0 - inp.safety_margin) * f_ref;
            let d_ss = (v_ss / 3.6).powi(2) / (G_MPS2 * r) - e;
            let guess = speed_for_demand((1.0 - inp.safety_margin) * d_ss);
            let verdict = |_: f64, ev: &RunEvaluation| {
                let margin = (ev.f_rms_inward_n - f_allowed) / f_allowed.abs().max(1.0);
                Verdict {
                    fails: margin > 0.0 || slip_verdict(ev).fails,
                    margin,
                }
            };
            find_limit(cache, &verdict, guess, b)?
        }
    };

    // Rollover: the largest |LTR| of the vehicle or of any one axle, averaged over 0.2 s
    // (metrics::ROLLOVER_LTR_WINDOW_S), ≥ ltr_limit (an axle's wheels lift first on a
    // multi-axle vehicle); guess from the static threshold.
    let roll_guess = 0.9 * speed_for_demand(inp.ltr_limit * inp.rollover_threshold_g);
    let ltr_limit = inp.ltr_limit;
    let rollover = find_limit(
        cache,
        &|_, ev| {
            let margin = ev.rollover_ltr - ltr_limit;
            Verdict {
                fails: margin >= 0.0 || ev.metrics.outcome == Outcome::Rollover,
                margin,
            }
        },
        roll_guess,
        b,
    )?;

    // Lane departure: the edge leaves the lane (spin and rollover leave it too).
    let half_free = 0.5 * (inp.lane_width_m - inp.vehicle_width_m);
    let lane = find_limit(
        cache,
        &|_, ev| Verdict {
            fails: ev.metrics.outcome >= Outcome::LaneDeparture,
            margin: ev.metrics.lateral_deviation_max_m - half_free,
        },
        side_slip.fail_kmh.unwrap_or(slip_guess) * 1.05,
        b,
    )?;

    let limits = Limits {
        side_slip_kmh: side_slip.fail_kmh,
        rollover_kmh: rollover.fail_kmh,
        lane_departure_kmh: lane.fail_kmh,
        comfort_kmh: comfort.fail_kmh.map(|_| comfort.pass_kmh.unwrap_or(0.0)),
        side_friction_kmh: side_friction
            .fail_kmh
            .map(|_| side_friction.pass_kmh.unwrap_or(0.0)),
    };
    // Highest passing speed of each criterion that fails somewhere.
    let candidates = [
        (Criterion::SideFriction, &side_friction),
        (Criterion::Rollover, &rollover),
        (Criterion::LaneDeparture, &lane),
        (Criterion::Comfort, &comfort),
    ];
    let mut best = (Criterion::Comfort, b.max_kmh);
    for (c, s) in candidates {
        if s.fail_kmh.is_some() {
            let v = s.pass_kmh.unwrap_or(0.0);
            if v < best.1 {
                best = (c, v);
            }
        }
    }
    let top_speed_limited = candidates.iter().all(|(_, s)| s.fail_kmh.is_none());
    if top_speed_limited {
        // Nothing fails up to the top speed: name the criterion closest to its limit there.
        let ev = cache.get(b.max_kmh)?;
        let ratios = [
            (
                Criterion::Comfort,
                ev.friction_demand_mean / aashto_side_friction(b.max_kmh),
            ),
            (Criterion::Rollover, ev.rollover_ltr / inp.ltr_limit),
            (
                Criterion::LaneDeparture,
                ev.metrics.lateral_deviation_max_m / half_free.max(0.01),
            ),
            (
                Criterion::SideFriction,
                ev.metrics.friction_utilisation_max / SLIP_UTILISATION,
            ),
        ];
        best.0 = ratios
            .iter()
            .copied()
            .fold((Criterion::Comfort, f64::NEG_INFINITY), |a, b| {
                if b.1 > a.1 {
                    b
                } else {
                    a
                }
            })
            .0;
    }
    let step = speed_step_kmh.max(SPEED_STEP_MIN_KMH);
    let recommended = (best.1 / step + 1e-9).floor() * step;
    Ok(Recommendation {
        limits,
        recommended_speed_kmh: recommended.max(0.0),
        governing_criterion: best.0,
        top_speed_limited,
        searches: [side_slip, rollover, lane, comfort, side_friction],
    })
}

/// Smallest rounding step accepted, km/h.
const SPEED_STEP_MIN_KMH: f64 = 0.1;

/// Design consistency by the speed differential approach − curve (Lamm et al. 1999):
/// ≤ 10 km/h good, 10–20 fair, > 20 poor.
pub fn consistency(speed_drop_kmh: f64) -> Consistency {
    if speed_drop_kmh <= 10.0 {
        Consistency::Good
    } else if speed_drop_kmh <= 20.0 {
        Consistency::Fair
    } else {
        Consistency::Poor
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audit::limits::tests::point_mass_run;

    const BOUNDS: SearchBounds = SearchBounds {
        min_kmh: 10.0,
        max_kmh: 160.0,
        tolerance_kmh: 1.0,
    };
    /// Runs one limit search may take on average (issue 4: under 12).
    const MAX_RUNS_PER_LIMIT: u32 = 12;
    /// Closed-form limits are matched to the search tolerance plus the grid.
    const TOL_KMH: f64 = 1.1;

    fn inputs(r: f64, e: f64, mu: f64) -> LimitInputs {
        LimitInputs {
            radius_m: r,
            superelevation: e,
            friction_min: mu,
            rollover_threshold_g: 1.2,
            vehicle_width_m: 1.8,
            lane_width_m: 3.75,
            safety_margin: 0.182,
            ltr_limit: 0.8,
            bounds: BOUNDS,
        }
    }

    #[test]
    fn point_mass_g31_on_dry_road_is_governed_by_comfort_at_80_kmh() {
        let (r, e, mu) = (287.0, 0.054, 0.82);
        let mut cache = RunCache::new(|v| Ok::<_, ()>(point_mass_run(v, r, e, mu, 1.0 / 1.2)));
        let rec = recommend(&mut cache, &inputs(r, e, mu), 5.0).expect("runs");
        assert_eq!(rec.governing_criterion, Criterion::Comfort);
        assert_eq!(rec.recommended_speed_kmh, 80.0);
        let comfort = rec.limits.comfort_kmh.expect("comfort limit");
        let exact = point_mass_comfort_speed_kmh(r, e).expect("crossing");
        assert!((comfort - exact).abs() <= TOL_KMH, "{comfort} vs {exact}");
        assert!(
            cache.runs() < 5 * MAX_RUNS_PER_LIMIT,
            "{} runs",
            cache.runs()
        );
    }

    #[test]
    fn a_vehicle_whose_top_speed_is_below_every_limit_is_flagged_top_speed_limited() {
        // G31 dry: comfort fails near 83 km/h; a 60 km/h vehicle never reaches it.
        let (r, e, mu) = (287.0, 0.054, 0.82);
        let mut slow = inputs(r, e, mu);
        slow.bounds.max_kmh = 60.0;
        let mut cache = RunCache::new(|v| Ok::<_, ()>(point_mass_run(v, r, e, mu, 1.0 / 1.2)));
        let rec = recommend(&mut cache, &slow, 5.0).expect("runs");
        assert!(rec.top_speed_limited);
        assert_eq!(rec.recommended_speed_kmh, 60.0);
        let mut cache = RunCache::new(|v| Ok::<_, ()>(point_mass_run(v, r, e, mu, 1.0 / 1.2)));
        let rec = recommend(&mut cache, &inputs(r, e, mu), 5.0).expect("runs");
        assert!(!rec.top_speed_limited, "comfort limits the 160 km/h search");
    }

    #[test]
    fn point_mass_g31_on_ice_is_governed_by_side_friction_at_the_margin_speed() {
        let (r, e, mu) = (287.0, 0.054, 0.1);
        let mut cache = RunCache::new(|v| Ok::<_, ()>(point_mass_run(v, r, e, mu, 1.0 / 1.2)));
        let rec = recommend(&mut cache, &inputs(r, e, mu), 5.0).expect("runs");
        assert_eq!(rec.governing_criterion, Criterion::SideFriction);
        // Side slip at demand 0.98 μ; F_RMS ∝ demand, so the margin speed has demand 0.818·that.
        let slip = ((0.98 * mu + e) * G_MPS2 * r).sqrt() * 3.6;
        let margin = ((0.818 * 0.98 * mu + e) * G_MPS2 * r).sqrt() * 3.6;
        let got_slip = rec.limits.side_slip_kmh.expect("slips");
        let got_margin = rec.limits.side_friction_kmh.expect("margin");
        assert!((got_slip - slip).abs() <= TOL_KMH, "{got_slip} vs {slip}");
        assert!(
            (got_margin - margin).abs() <= 2.0 * TOL_KMH,
            "{got_margin} vs {margin}"
        );
        assert!(
            rec.recommended_speed_kmh <= got_margin && rec.recommended_speed_kmh > got_margin - 5.0
        );
    }

    #[test]
    fn consistency_follows_lamm_thresholds() {
        assert_eq!(consistency(4.0), Consistency::Good);
        assert_eq!(consistency(10.0), Consistency::Good);
        assert_eq!(consistency(15.0), Consistency::Fair);
        assert_eq!(consistency(25.0), Consistency::Poor);
    }
}
