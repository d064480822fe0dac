//! Static equilibrium of the full vehicle: the body starts at rest on its preloaded springs,
//! so the wheel loads must sum to m·g·cos(grade) and split between the axles as statics say.
//!
//! The classes' tires are replaced by linear tires with the same carcass (radius, vertical
//! stiffness and damping): the PAC2002 files carry ply-steer / conicity offsets (SHY, SVY,
//! SVX) that push on a stopped vehicle while the formula fades its slip response below
//! VXLOW, so the vehicle creeps — real for the tire file, but not what this test is about.

use dvres::road::PlaneSurface;
use dvres::sim::{Integrator, IntegratorKind};
use dvres::tire::{CarcassParams, LinearTire};
use dvres::units::G_MPS2;
use dvres::vehicle::body::{FullModel, FullWork};
use dvres::vehicle::{classes, TireSpec, Vehicle};

/// The class `id` with linear tires of the same carcass.
fn class_with_linear_tires(id: &str) -> Vehicle {
    let mf = classes::builtin(id).expect("built-in class");
    let t = mf.tire_model();
    let mut p = mf.params().clone();
    p.tire = TireSpec::Linear(LinearTire {
        carcass: CarcassParams {
            unloaded_radius_m: t.unloaded_radius_m(),
            vertical_stiffness_npm: t.vertical_stiffness_npm(),
            vertical_damping_nspm: t.vertical_damping_nspm(),
            relaxation_length_m: t.relaxation_length_m(t.nominal_load_n()),
            nominal_load_n: t.nominal_load_n(),
        },
        cornering_stiffness_npr: t.cornering_stiffness_npr(t.nominal_load_n()),
        ..LinearTire::default()
    });
    Vehicle::from_params(p, None).expect("valid vehicle")
}

/// Relative tolerance on the wheel-load sum and the axle split (DESIGN: 0.1 %).
const TOL_REL: f64 = 0.001;

/// Settles `id` at rest on `road` (brakes on) and returns (Σ Fz, per-axle Fz).
fn settle(id: &str, road: &PlaneSurface) -> (f64, Vec<f64>) {
    let v = class_with_linear_tires(id);
    let mut model = FullModel::new(&v, road);
    let mut x = model.initial_state(10.0, 0.0, 0.0);
    let mut work = FullWork::new(&v, 10.0);
    model.set_controls(0.0, 0.0, v.max_brake_torque_nm(), 0.0);
    let mut integ = Integrator::new(IntegratorKind::Rk4, x.len());
    let dt = 0.0025;
    let mut dx = vec![0.0; x.len()];
    for k in 0..1200 {
        integ.step(&model, k as f64 * dt, dt, &mut x, &mut work);
    }
    use dvres::sim::System;
    model.derivatives(3.0, &x, &mut dx, &mut work);
    let mut axle = vec![0.0; v.axle_count()];
    for (k, t) in work.tires.iter().enumerate() {
        axle[v.tire_slot(k).0] += t.fz_n;
    }
    (axle.iter().sum(), axle)
}

#[test]
fn wheel_loads_sum_to_the_weight_and_split_as_statics_on_a_flat_road() {
    for id in ["sedan", "suv", "bus"] {
        let v = class_with_linear_tires(id);
        let (sum, axle) = settle(id, &PlaneSurface::default());
        let w = v.mass_kg() * G_MPS2;
        assert!(
            (sum / w - 1.0).abs() < TOL_REL,
            "{id}: ΣFz = {sum:.1} N vs m·g = {w:.1} N"
        );
        let l = v.wheelbase_m();
        let front = w * (l - v.cg_from_front_axle_m()) / l;
        assert!(
            (axle[0] / front - 1.0).abs() < TOL_REL,
            "{id}: front {:.1} N vs {front:.1} N",
            axle[0]
        );
    }
}

#[test]
fn multi_axle_loads_match_the_vehicle_static_split() {
    for id in ["truck", "heavy_duty"] {
        let v = class_with_linear_tires(id);
        let (sum, axle) = settle(id, &PlaneSurface::default());
        let w = v.mass_kg() * G_MPS2;
        assert!(
            (sum / w - 1.0).abs() < TOL_REL,
            "{id}: ΣFz = {sum:.1} N vs m·g = {w:.1} N"
        );
        for (a, (got, want)) in axle.iter().zip(v.static_axle_loads_n()).enumerate() {
            assert!(
                (got / want - 1.0).abs() < TOL_REL,
                "{id} axle {}: {got:.1} vs {want:.1} N",
                a + 1
            );
        }
        // Moment balance about the front axle: Σ Fᵢ·xᵢ = W·x_cg.
        let m: f64 = axle
            .iter()
            .zip(v.axle_positions_m())
            .map(|(f, x)| f * x)
            .sum();
        assert!(
            (m / (w * v.cg_from_front_axle_m()) - 1.0).abs() < TOL_REL,
            "{id}: moment balance"
        );
    }
}

#[test]
fn on_a_graded_and_cross_sloped_road_the_loads_sum_to_m_g_cos_grade() {
    let road = PlaneSurface {
        grade: 0.06,
        cross_slope: 0.04,
        ..PlaneSurface::default()
    };
    for id in ["suv", "truck"] {
        let v = class_with_linear_tires(id);
        let (sum, _) = settle(id, &road);
        // The plane's normal makes cos(θ) = 1/√(1 + grade² + cross_slope²) with the vertical.
        let cos_t =
            1.0 / (1.0 + road.grade * road.grade + road.cross_slope * road.cross_slope).sqrt();
        let w = v.mass_kg() * G_MPS2 * cos_t;
        assert!(
            (sum / w - 1.0).abs() < TOL_REL,
            "{id}: ΣFz = {sum:.1} N vs m·g·cosθ = {w:.1} N"
        );
    }
}
