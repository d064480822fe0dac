//! Multi-axle Ackermann steering, seed 003 eq. 4–7.
//!
//! The reference wheel is the inner wheel of the first axle: `δ_ref = δ_sw / ratio`
//! (seed 003 eq. 5, `δ₁ₗ = c_d·δ_st` for a left turn, `c_d = 1/ratio`), or, for cars whose
//! data sheets quote the ratio of the mean angle, a virtual wheel on the centreline (B = 0
//! below; seed 001's bicycle angle `δ = δ_sw/16.3`). It fixes the turning
//! centre O on the line square to the vehicle through the Ackermann centre (a longitudinal
//! position, default the non-steered axles): its lateral position is
//! `Y = ±B + l₁ / tan δ_ref` from the centreline (B half the track, `+` for a left turn).
//! Every steered tire then points square to the ray from O, `tan δ = lᵢ / (Y − yᵢ)`, which is
//! eq. 4 (`cot δᵢₗ − cot δᵢᵣ = 2B/lᵢ`) and eq. 6 (`tan δᵢ / tan δ₁ = lᵢ / l₁` for the wheels of
//! one side) at once; `lᵢ < 0` behind the centre steers the other way (rear steer). Dual tires
//! each get their own yᵢ. Non-steered axles keep δ = 0 (eq. 7).

/// Lateral position of the turning centre from the vehicle centreline, m (left +), for the
/// reference (inner, first-axle) wheel angle `delta_ref_rad`, that axle's distance
/// `ref_lever_m` ahead of the turning centre and half track `ref_half_track_m`
/// (seed 003 eq. 5). `None` when straight (|δ_ref| < 1e-9 rad).
#[inline]
pub fn turn_centre_y_m(delta_ref_rad: f64, ref_lever_m: f64, ref_half_track_m: f64) -> Option<f64> {
    if delta_ref_rad.abs() < 1e-9 || ref_lever_m.abs() < 1e-9 {
        return None;
    }
    Some(delta_ref_rad.signum() * ref_half_track_m + ref_lever_m / delta_ref_rad.tan())
}

/// Steer angle of a steered tire `lever_m` ahead of the turning centre at lateral position
/// `y_m`, rad: square to the ray from the centre at `y_centre_m` (seed 003 eq. 4, 6).
#[inline]
pub fn wheel_angle_rad(y_centre_m: f64, lever_m: f64, y_m: f64) -> f64 {
    (lever_m / (y_centre_m - y_m)).atan()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-9;

    #[test]
    fn a_two_axle_car_satisfies_the_ackermann_cotangent_relation() {
        let (l, b) = (2.9, 0.8);
        let yc = turn_centre_y_m(0.2, l, b).expect("turning");
        let mut out = [wheel_angle_rad(yc, l, b), wheel_angle_rad(yc, l, -b)];
        assert!((out[0] - 0.2).abs() < TOL, "inner wheel takes δ_ref");
        let lhs = 1.0 / out[1].tan() - 1.0 / out[0].tan();
        assert!((lhs - 2.0 * b / l).abs() < TOL, "seed 003 eq. 4");
        let yc = turn_centre_y_m(-0.2, l, b).expect("turning");
        out = [wheel_angle_rad(yc, l, b), wheel_angle_rad(yc, l, -b)];
        assert!(
            (out[1] + 0.2).abs() < TOL,
            "right wheel is inner in a right turn"
        );
        assert!(out[0] > -0.2 && out[0] < 0.0);
    }

    #[test]
    fn axles_behind_the_turning_centre_steer_the_other_way_with_eq6_ratio() {
        let b = 1.25;
        let yc = turn_centre_y_m(0.3, 10.0, b).expect("turning");
        let levers = [10.0, 10.0, -5.0, -5.0];
        let ys = [b, -b, b, -b];
        let out: Vec<f64> = (0..4)
            .map(|i| wheel_angle_rad(yc, levers[i], ys[i]))
            .collect();
        assert!(out[2] < 0.0 && out[3] < 0.0);
        // eq. 6 on the left side: tan δ₃ₗ / tan δ₁ₗ = l₃ / l₁.
        assert!((out[2].tan() / out[0].tan() - (-0.5)).abs() < TOL);
    }
}
