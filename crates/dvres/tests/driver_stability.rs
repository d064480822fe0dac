//! The closed loop of the audit's driver and each full vehicle model is damped: held at a
//! constant speed on a straight, level, smooth road from an offset, every built-in class and
//! the tractor-semitrailer settles on the lane centre. A loop that rings or diverges here
//! would make every limit speed depend on where a run starts and call lane departures that
//! the road does not cause. The runs are the validation page's
//! ([`dvres::validation::assumptions::straight_road_weaves`]).

use dvres::validation::assumptions::{straight_road_weaves, WEAVE_SETTLED_TOL_M, WEAVE_SETTLE_S};
use dvres::vehicle::classes;

/// Test speeds, km/h: the speeds at which the audit's curves govern heavy vehicles.
const SPEEDS_KMH: [f64; 3] = [60.0, 80.0, 100.0];

#[test]
fn every_class_settles_on_the_lane_centre_of_a_straight_road_at_60_to_100_kmh() {
    let weaves = straight_road_weaves(&SPEEDS_KMH);
    // Every built-in class and the tractor-semitrailer, at every speed.
    assert_eq!(weaves.len(), (classes::ids().len() + 1) * SPEEDS_KMH.len());
    let mut failures = Vec::new();
    let mut worst = (0.0_f64, String::new());
    for (id, kmh, weave) in weaves {
        if weave > worst.0 {
            worst = (weave, format!("{id} at {kmh} km/h"));
        }
        if weave > WEAVE_SETTLED_TOL_M {
            failures.push(format!("{id} at {kmh} km/h: {weave:.3} m"));
        }
    }
    println!(
        "largest weave after {WEAVE_SETTLE_S} s: {:.4} m ({})",
        worst.0, worst.1
    );
    assert!(
        failures.is_empty(),
        "weave after {WEAVE_SETTLE_S} s above {WEAVE_SETTLED_TOL_M} m: {failures:?}"
    );
}
