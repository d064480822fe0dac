//! From runs to a recommendation: the five limit searches of DESIGN §6 on one shared run
//! cache, the recommended speed and its governing criterion, and design consistency.
//!
//! Documented deviations from the letter of DESIGN §6 / seed 002:
//!
//! - **Inward F_RMS.** The side-friction criterion uses the RMS of the lateral force toward
//!   the curve's inside ([`RunEvaluation::f_rms_inward_n`]), not seed 002 eq. 11's RMS of
//!   the signed force, so the criterion rises with speed on a banked curve.
//! - **Side-friction reference is a friction event.** `side_slip_kmh` stays what DESIGN §6
//!   says: the lowest speed whose run fails the side-slip test (a loaded tire or an axle at
//!   its friction limit, or an outcome ≥ `loss_of_control`, rollover included). The
//!   side-friction criterion F_RMS ≤ (1 − δ)·F_RMS(v_ref) (seed 002 eq. 12) is a reserve on
//!   the road's *friction*, so its reference speed v_ref is the lowest speed at which a
//!   loaded tire or axle actually reached its friction limit
//!   ([`RunEvaluation::at_friction_limit`], with the tire's load share above the
//!   1 − `ltr_limit` an inner wheel keeps at the rollover criterion: a lifting wheel that
//!   spins under drive torque is rollover's business) or the vehicle lost control (spin,
//!   stall, timeout) — not a rollover alone. When `side_slip_kmh` is such a run, v_ref =
//!   `side_slip_kmh` and nothing changes; when it is a rollover with no tire at its limit
//!   (`heavy_duty`, 79 t with its CG at 2.66 m, rolls before it slides) v_ref is searched
//!   above it, and when no run up to the top of the search has a friction event the
//!   side-friction criterion does not fail. Likewise a run fails the side-friction
//!   criterion on its F_RMS or on a friction event, not on a rollover: otherwise F_RMS at a
//!   rollover speed would stand for the road's friction capacity, δ below it would
//!   double-count the rollover criterion's own margin (`ltr_limit` 0.8), and the label
//!   `side_friction` would be given to what is rollover (measured, `heavy_duty` dry in a
//!   3.5 m lane: the old side-friction limit lay within 0.6 km/h of the rollover limit on
//!   most sharp curves, so the governing label flipped on the 1 km/h search tolerance; on
//!   R 30–80 m × e 0.02–0.08 with the 3.5 m lane, 9 of 20 cells were named `side_friction`,
//!   0 since, with the same recommended speeds).
//! - **Attainable speed.** A constant-target run that cannot hold its target over the curve
//!   (power-limited: 79 t up a 7 % grade needs ~900 kW at 60 km/h) is not a run at that
//!   speed; the search is capped at the speed the vehicle can hold there
//!   ([`attainable_speed_kmh`]), and a result with nothing failing below that cap is
//!   `top_speed_limited` with `attainable_speed_kmh` set.

use crate::audit::aashto::{
    aashto_side_friction, point_mass_comfort_speed_kmh, point_mass_speed_kmh,
};
use crate::audit::limits::{
    find_limit, grid_floor_kmh, LimitSearch, RunCache, SearchBounds, Verdict,
};
use crate::audit::metrics::{RunEvaluation, SLIP_UTILISATION};
use crate::audit::report::{Consistency, Criterion, Limits, Outcome};
use crate::sim::Termination;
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
    /// Reference speed of the side-friction criterion, km/h (module docs): the lowest speed
    /// with a friction event; `None` when no run up to the top of the search has one.
    pub side_friction_reference_kmh: Option<f64>,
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

/// A friction event (module docs): a loaded tire or an axle at its friction limit, or a
/// loss of control (spin, stall, timeout; a spin that ends in a roll counts) — a rollover
/// alone does not. "Loaded": a tire whose share of its axle's mean load stays above
/// 1 − `ltr_limit` while at its limit ([`RunEvaluation::friction_limit_load_share`]), the
/// share an inner wheel keeps on an axle at the rollover criterion's |LTR|; below it the
/// wheel is lifting off and spins under drive torque whatever the road's friction (measured,
/// `heavy_duty` dry, R 30 m, e 0.04 at its side-slip speed 32.9 km/h: inner wheels at
/// 11–13 % of their axle's mean load, axle |LTR| 0.87–0.89, Fx 4.8 kN against Fy 0.6 kN).
fn friction_event(ev: &RunEvaluation, ltr_limit: f64) -> bool {
    let loaded_share = (1.0 - ltr_limit).max(0.0);
    (ev.at_friction_limit && ev.friction_limit_load_share >= loaded_share)
        || ev.metrics.outcome == Outcome::LossOfControl
        || ev.termination == Termination::Spin
}

/// Share of its target speed a constant-speed run must hold over the curve window (its
/// lowest speed there, [`RunEvaluation::curve_speed_min_kmh`]) to count as a run at that
/// speed: 0.97. Below it the vehicle could not hold the target (module docs).
pub const HELD_SPEED_SHARE: f64 = 0.97;
/// Most capping steps of [`attainable_speed_kmh`]: 8 (measured: `heavy_duty` up the 6–8 %
/// grade of `road-samples/mountain.json` curve 2 settles in 3).
pub const MAX_ATTAINABLE_STEPS: usize = 8;

/// True when the run could not hold its target speed `speed_kmh` over the curve while the
/// vehicle was under control: outcome `none` (no tire at its limit, in lane, no spin or
/// roll) and its lowest speed over the curve window below [`HELD_SPEED_SHARE`] of the
/// target. A driver who brakes because the vehicle spins, a vehicle that scrubs speed with
/// its tires at their limit (a car on ice) or slows as it leaves its lane is not
/// power-limited.
fn not_held(speed_kmh: f64, ev: &RunEvaluation) -> bool {
    ev.metrics.outcome == Outcome::None && ev.curve_speed_min_kmh < HELD_SPEED_SHARE * speed_kmh
}

/// The highest speed, km/h, the vehicle can hold over the curve when the runs in `cache`
/// show it cannot hold some speed within `bounds` (a run with outcome `none` whose lowest
/// speed over the curve window is below [`HELD_SPEED_SHARE`] of its target; spin, tires at
/// their limit or a lane departure do not count); `None` when every run
/// under control held its target (the usual case: no extra run).
///
/// From the lowest such run, the cap becomes the speed it held, rounded down to the
/// 0.1 km/h grid ([`grid_floor_kmh`]), and the run at the cap is checked the same way, at
/// most [`MAX_ATTAINABLE_STEPS`] times: a run starts at its target speed on the approach, so
/// one started faster enters the curve faster and one step may not yet reach a speed the
/// vehicle holds (measured: `heavy_duty` on `road-samples/mountain.json` curve 2, 6–8 %
/// up, 60 km/h target → 23.4 km/h held → 14.x → 13.9 km/h held). Never below
/// `bounds.min_kmh`. Call it after [`recommend`] over the full bounds (so the searches'
/// runs are the evidence) and run [`recommend`] again with the cap as the top.
pub fn attainable_speed_kmh<E>(
    cache: &mut RunCache<'_, E>,
    bounds: SearchBounds,
) -> Result<Option<f64>, E> {
    let lo = bounds.min_kmh;
    let first = cache
        .evaluations()
        .filter(|(v, _)| *v >= lo && *v <= bounds.max_kmh + 1e-9)
        .find(|(v, ev)| not_held(*v, ev))
        .map(|(v, ev)| (v, ev.curve_speed_min_kmh));
    let Some((mut v, mut held)) = first else {
        return Ok(None);
    };
    let mut cap = None;
    for _ in 0..MAX_ATTAINABLE_STEPS {
        let next = grid_floor_kmh(held).max(lo);
        if next >= v {
            break;
        }
        cap = Some(next);
        v = next;
        let ev = cache.get(v)?;
        if !not_held(v, ev) || v <= lo + 1e-9 {
            break;
        }
        held = ev.curve_speed_min_kmh;
    }
    Ok(cap)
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

    // Side-friction reference (module docs): the side-slip speed when that run is a
    // friction event, else the lowest friction event above it, searched from the
    // point-mass friction estimate (the runs below the side-slip speed all pass).
    let v_ref = match side_slip.fail_kmh {
        None => None,
        Some(v_ss) if friction_event(cache.get(v_ss)?, inp.ltr_limit) => Some(v_ss),
        Some(v_ss) => {
            let verdict = |_: f64, ev: &RunEvaluation| Verdict {
                fails: friction_event(ev, inp.ltr_limit),
                margin: ev.metrics.friction_utilisation_max - SLIP_UTILISATION,
            };
            find_limit(cache, &verdict, slip_guess.max(v_ss), b)?.fail_kmh
        }
    };

    // Side friction: F_RMS ≤ (1 − δ)·F_RMS at v_ref (seed 002 eq. 12), with the inward
    // F_RMS (metrics::RunEvaluation::f_rms_inward_n) so the criterion rises with speed.
    let side_friction = match v_ref {
        None => LimitSearch {
            pass_kmh: Some(b.max_kmh),
            fail_kmh: None,
        },
        Some(v_ref) => {
            // F_RMS at the reference; when that run ended early (it rolled or spun before
            // or in the window, e.g. on the previous curve of a reverse pair) its F_RMS is
            // truncated, so the largest F_RMS of the runs up to v_ref is taken.
            let at_ref = cache.get(v_ref)?.f_rms_inward_n;
            let f_ref = cache
                .evaluations()
                .filter(|(v, ev)| *v <= v_ref && ev.f_rms_inward_n.is_finite())
                .map(|(_, ev)| ev.f_rms_inward_n)
                .fold(if at_ref.is_finite() { at_ref } else { 0.0 }, f64::max);
            let f_allowed = (1.0 - inp.safety_margin) * f_ref;
            let d_ref = (v_ref / 3.6).powi(2) / (G_MPS2 * r) - e;
            let guess = speed_for_demand((1.0 - inp.safety_margin) * d_ref);
            let verdict = |_: f64, ev: &RunEvaluation| {
                let margin = (ev.f_rms_inward_n - f_allowed) / f_allowed.abs().max(1.0);
                Verdict {
                    fails: margin > 0.0 || friction_event(ev, inp.ltr_limit),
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
        side_friction_reference_kmh: v_ref,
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
    use crate::audit::limits::SPEED_GRID_KMH;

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

    /// A point-mass vehicle with an LTR of 6 per g of demand: it reaches |LTR| 0.8 at demand
    /// 0.13 (below the AASHTO comfort factor, so rollover governs) and rolls over (|LTR| 1)
    /// at 0.17; on this grippy road (μ 5) no tire ever reaches its friction limit.
    fn tall_vehicle_run(v: f64, r: f64, e: f64) -> RunEvaluation {
        point_mass_run(v, r, e, 5.0, 6.0)
    }

    #[test]
    fn a_vehicle_that_rolls_before_it_slides_has_no_side_friction_limit_and_is_named_rollover() {
        let (r, e) = (60.0, 0.04);
        let mut cache = RunCache::new(|v| Ok::<_, ()>(tall_vehicle_run(v, r, e)));
        let rec = recommend(&mut cache, &inputs(r, e, 0.82), 5.0).expect("runs");
        // Side slip stays DESIGN §6's: the first outcome ≥ loss of control, here the roll.
        let slip = rec.limits.side_slip_kmh.expect("it rolls below 160 km/h");
        let at_slip = cache.get(slip).expect("cached").clone();
        assert_eq!(at_slip.metrics.outcome, Outcome::Rollover);
        assert!(!at_slip.at_friction_limit);
        // No tire reaches its limit up to 160 km/h: no friction reference, no side-friction limit.
        assert_eq!(rec.side_friction_reference_kmh, None);
        assert_eq!(rec.limits.side_friction_kmh, None);
        assert_eq!(rec.governing_criterion, Criterion::Rollover);
        assert!(
            cache.runs() < 5 * MAX_RUNS_PER_LIMIT,
            "{} runs",
            cache.runs()
        );
    }

    #[test]
    fn a_lifting_wheel_at_its_friction_limit_is_side_slip_but_no_side_friction_reference() {
        // From |LTR| 0.85 the inner wheel (load share 1 − |LTR| < 1 − ltr_limit) spins.
        let (r, e) = (60.0, 0.04);
        let lifting = |v: f64| {
            let mut ev = tall_vehicle_run(v, r, e);
            if ev.rollover_ltr >= 0.85 {
                ev.at_friction_limit = true;
                ev.friction_limit_load_share = 1.0 - ev.rollover_ltr;
            }
            ev
        };
        let mut cache = RunCache::new(|v| Ok::<_, ()>(lifting(v)));
        let rec = recommend(&mut cache, &inputs(r, e, 0.82), 5.0).expect("runs");
        let slip = rec.limits.side_slip_kmh.expect("a side-slip speed");
        let ltr_at_slip = cache.get(slip).expect("cached").rollover_ltr;
        assert!(
            ltr_at_slip < 1.0,
            "side slip at the spinning wheel, LTR {ltr_at_slip}"
        );
        assert_eq!(rec.limits.side_friction_kmh, None);
        assert_eq!(rec.governing_criterion, Criterion::Rollover);
    }

    #[test]
    fn a_loaded_tire_at_its_limit_above_the_rollover_speed_is_the_side_friction_reference() {
        // Rolls at demand 0.17 (|LTR| 1) with every tire loaded at its limit from demand 0.15
        // (share 0.5, above 1 − ltr_limit): the reference is the side-slip speed itself.
        let (r, e) = (60.0, 0.04);
        let loaded = |v: f64| {
            let mut ev = tall_vehicle_run(v, r, e);
            if ev.friction_demand_mean >= 0.15 {
                ev.at_friction_limit = true;
                ev.friction_limit_load_share = 0.5;
            }
            ev
        };
        let mut cache = RunCache::new(|v| Ok::<_, ()>(loaded(v)));
        let rec = recommend(&mut cache, &inputs(r, e, 0.82), 5.0).expect("runs");
        assert_eq!(rec.side_friction_reference_kmh, rec.limits.side_slip_kmh);
        assert!(rec.limits.side_friction_kmh.is_some(), "{:?}", rec.limits);
    }

    /// A run of a vehicle that can sustain `sustained_kmh` on this curve: faster targets
    /// decay toward it (held = sustained + 40 % of the excess).
    fn power_limited_run(v: f64, sustained_kmh: f64) -> RunEvaluation {
        let mut ev = point_mass_run(v, 400.0, 0.04, 0.82, 1.0 / 1.2);
        ev.curve_speed_min_kmh = v.min(sustained_kmh + 0.4 * (v - sustained_kmh).max(0.0));
        ev
    }

    #[test]
    fn the_search_is_capped_at_a_speed_the_vehicle_holds_when_it_cannot_hold_the_top() {
        let sustained = 25.0;
        let mut cache = RunCache::new(|v| Ok::<_, ()>(power_limited_run(v, sustained)));
        cache.get(BOUNDS.max_kmh).expect("the top run");
        let cap = attainable_speed_kmh(&mut cache, BOUNDS)
            .expect("runs")
            .expect("capped");
        let held = cache.get(cap).expect("cached").curve_speed_min_kmh;
        assert!(held >= HELD_SPEED_SHARE * cap, "cap {cap}, held {held}");
        // held(v) ≥ 0.97·v up to v = 0.6·sustained / (0.97 − 0.4); never below what it sustains.
        let highest_held = 0.6 * sustained / (HELD_SPEED_SHARE - 0.4);
        assert!(
            cap <= highest_held && cap >= sustained - SPEED_GRID_KMH,
            "cap {cap}"
        );
        assert!(cache.runs() <= 1 + MAX_ATTAINABLE_STEPS as u32);
    }

    #[test]
    fn a_vehicle_that_holds_its_targets_or_slows_because_it_spins_is_not_capped() {
        let mut holds = RunCache::new(|v| Ok::<_, ()>(power_limited_run(v, 500.0)));
        holds.get(BOUNDS.max_kmh).expect("the top run");
        assert_eq!(
            attainable_speed_kmh(&mut holds, BOUNDS).expect("runs"),
            None
        );
        let spinning = |v: f64| {
            let mut ev = power_limited_run(v, 25.0);
            ev.metrics.outcome = Outcome::LossOfControl;
            ev.termination = Termination::Spin;
            ev
        };
        let mut spins = RunCache::new(|v| Ok::<_, ()>(spinning(v)));
        spins.get(BOUNDS.max_kmh).expect("the top run");
        assert_eq!(
            attainable_speed_kmh(&mut spins, BOUNDS).expect("runs"),
            None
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
