//! The full model's derivative evaluation ([`System`] for [`FullModel`]), in the named
//! passes of the module docs: body state, suspension forces, contact pass, tire forces,
//! force distribution, body accelerations, unsprung heave, body rates.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use super::{Contact, FullLayout, FullModel, FullWork, TireOutput, SPIN_EPS_RADPS};
use crate::math::{asin_mf, atan_mf, tanh_mf};
use crate::ode::System;
use crate::tire::TireInput;

/// The sprung body's pose and rates in one state, with the rotations every pass uses.
struct BodyState {
    /// World position of the sprung CG, m.
    pos: Vector3<f64>,
    /// Orientation body → world (not normalised: the quaternion rate is taken of it as is).
    q: Quaternion<f64>,
    /// Rotation body → world and its transpose.
    rm: Matrix3<f64>,
    rt: Matrix3<f64>,
    /// Velocity and angular velocity of the body, body axes.
    vel: Vector3<f64>,
    om: Vector3<f64>,
    /// Gravity in body axes, m/s².
    g_body: Vector3<f64>,
}

impl BodyState {
    /// Reads the body block of `x` through the [`FullLayout`] offsets.
    #[inline]
    fn read(x: &[f64], gravity_world: &Vector3<f64>) -> Self {
        let p = FullLayout::POS;
        let pos = Vector3::new(x[p], x[p + 1], x[p + 2]);
        let q = FullLayout::quaternion(x);
        let uq = UnitQuaternion::new_normalize(q);
        let rm = *uq.to_rotation_matrix().matrix();
        let rt = rm.transpose();
        let (vl, om) = (FullLayout::VEL, FullLayout::OMEGA);
        BodyState {
            pos,
            q,
            rm,
            rt,
            vel: Vector3::new(x[vl], x[vl + 1], x[vl + 2]),
            om: Vector3::new(x[om], x[om + 1], x[om + 2]),
            g_body: rt * gravity_world,
        }
    }
}

/// What the tire forces put into the body: in-plane force and moment about the CG (body
/// axes) and the sum of the linkages' jacking forces.
struct TireLoads {
    f_inplane: Vector3<f64>,
    moment: Vector3<f64>,
    jack_sum: f64,
}

impl FullModel<'_> {
    /// Spring + damper + anti-roll bar force of each station, on the body along +z body.
    #[inline]
    fn suspension_forces(&self, x: &[f64], w: &mut FullWork) {
        let (v, lay) = (self.v, &self.layout);
        for (s, st) in v.stations.iter().enumerate() {
            let a = &v.axles[st.axle];
            let z = x[lay.bump(s)];
            let zd = x[lay.bump_rate(s)];
            let other = if st.left { s + 1 } else { s - 1 };
            let arb = a.arb_npm * (z - x[lay.bump(other)]);
            w.spring_force[s] = st.preload_n + a.spring_npm * z + a.damper_nspm * zd + arb;
        }
    }

    /// Relaxation lengths (σα, σκ) of tire `t` rolling at `speed_mps`, m: its own, floored
    /// at `speed_mps × min_lag_s` ([`FullModel::set_step_s`]).
    #[inline]
    fn lag_lengths_m(&self, t: usize, speed_mps: f64) -> (f64, f64) {
        let floor = speed_mps * self.min_lag_s;
        (
            self.sigma_a_m[t].max(floor),
            self.v.tires[t].sigma_x_m.max(floor),
        )
    }

    /// Pass 1, per tire: contact geometry, the slip-lag derivatives and the tire model's
    /// input. Returns the sum of the road normals under the tires (world axes).
    #[inline]
    fn contact_pass(
        &self,
        x: &[f64],
        b: &BodyState,
        dx: &mut [f64],
        w: &mut FullWork,
    ) -> Vector3<f64> {
        let (v, lay) = (self.v, &self.layout);
        let mut n_sum = Vector3::zeros();
        // Every wheel's road query first, in one call: they are independent of each other,
        // and the processor overlaps them when no tire's contact work sits between them.
        for (s, st) in v.stations.iter().enumerate() {
            let z = x[lay.bump(s)];
            for t in st.first_tire..st.first_tire + st.tire_count {
                let p_body = Vector3::new(st.x_body_m, v.tires[t].y_body_m, st.z_body_m + z);
                let c_world = b.pos + b.rm * p_body;
                w.wheel_centres_world[t] = c_world;
                w.queries[t] = (c_world.x, c_world.y, w.tires[t].station_m);
            }
        }
        self.road.surface_at_many(&w.queries, &mut w.surfaces);
        for (s, st) in v.stations.iter().enumerate() {
            let z = x[lay.bump(s)];
            let zd = x[lay.bump_rate(s)];
            let spin = x[lay.spin(s)];
            for t in st.first_tire..st.first_tire + st.tire_count {
                let ts = &v.tires[t];
                let p_body = Vector3::new(st.x_body_m, ts.y_body_m, st.z_body_m + z);
                let c_world = w.wheel_centres_world[t];
                let sp = w.surfaces[t];
                let n = sp.normal_world;
                n_sum += n;
                // Everything below is in body axes (one rotation of the normal per tire).
                let n_b = b.rt * n;
                let d = (c_world.z - sp.height_m) * n.z; // wheel-centre distance from the road plane
                let pen = v.r0_m - d;
                // Contact point and its velocity (the patch moves with the unsprung mass).
                let p_contact = p_body - n_b * d;
                let v_contact_body = b.vel + b.om.cross(&p_contact) + Vector3::new(0.0, 0.0, zd);
                let v_centre_body = b.vel + b.om.cross(&p_body) + Vector3::new(0.0, 0.0, zd);
                let pen_rate = -v_centre_body.dot(&n_b);
                let fz = if pen > 0.0 {
                    (v.kt_npm * pen + v.ct_nspm * pen_rate).max(0.0)
                } else {
                    0.0
                };
                let (cd, sd) = self.steer_cs[t];
                let hx = Vector3::new(cd, sd, 0.0);
                let ex = (hx - n_b * hx.dot(&n_b)).normalize();
                let ey = n_b.cross(&ex);
                let vx = v_contact_body.dot(&ex);
                let vy = v_contact_body.dot(&ey);
                let spin_axis = Vector3::new(-sd, cd, 0.0);
                let camber = asin_mf(spin_axis.dot(&n_b).clamp(-1.0, 1.0));

                // Lateral lag as a contact deflection, state q = tan α' (Pacejka 2012 §7.2):
                // σα·dq/dt = −v_y − |v_x|·q. At speed this is |v_x|/σα·(tan α − q), a
                // first-order lag on the slip angle; at standstill it is a spring that holds
                // the vehicle instead of a division by a vanishing speed.
                let q_lag = x[lay.alpha(t)];
                let alpha_lag = atan_mf(q_lag);
                let kappa_lag = x[lay.kappa(t)];
                let (sigma_a, sigma_x) = self.lag_lengths_m(t, vx.abs());
                dx[lay.alpha(t)] = (-vy - vx.abs() * q_lag) / sigma_a;
                let r_loaded = (v.r0_m - pen.max(0.0)).max(0.3 * v.r0_m);
                let r_eff = (v.r0_m - pen.max(0.0) / 3.0).max(0.3 * v.r0_m);
                dx[lay.kappa(t)] = ((spin * r_eff - vx) - vx.abs() * kappa_lag) / sigma_x;

                w.inputs[t] = TireInput {
                    fz_n: fz,
                    slip_angle_rad: alpha_lag,
                    slip_ratio: kappa_lag,
                    camber_rad: camber,
                    road_friction: sp.friction,
                    speed_mps: vx.abs(),
                };
                w.contacts[t] = Contact {
                    normal_body: n_b,
                    ex_body: ex,
                    ey_body: ey,
                    p_contact_body: p_contact,
                    r_loaded_m: r_loaded,
                    station_m: sp.station_m,
                };
            }
        }
        n_sum
    }

    /// Pass 3, per tire: the forces into the body and the wheels. Writes the wheel-spin
    /// derivatives, each station's tire force and the per-tire outputs.
    #[inline]
    fn distribute_tire_forces(&self, x: &[f64], dx: &mut [f64], w: &mut FullWork) -> TireLoads {
        let (v, lay) = (self.v, &self.layout);
        let mut f_inplane = Vector3::zeros(); // in-plane tire forces, body axes
        let mut jack_sum = 0.0;
        let mut moment = Vector3::zeros();
        for (s, st) in v.stations.iter().enumerate() {
            let a = &v.axles[st.axle];
            let spin = x[lay.spin(s)];
            let mut f_station = Vector3::zeros();
            let mut fx_sum_r = 0.0; // Σ Fx·r_loaded + rolling resistance moment
            for t in st.first_tire..st.first_tire + st.tire_count {
                let ts = &v.tires[t];
                let c = &w.contacts[t];
                let input = &w.inputs[t];
                let forces = w.forces[t];
                let (n_b, fz, r_loaded) = (c.normal_body, input.fz_n, c.r_loaded_m);
                let f_body = c.ex_body * forces.fx_n + c.ey_body * forces.fy_n + n_b * fz;
                // Lateral part through the linkage: along the line from the contact patch to
                // the roll centre, i.e. Fy at the roll centre plus the jacking force
                // V = −Fy·h_rc/y on the body (the geometric load transfer), −V on the wheel.
                let f_lat = Vector3::new(0.0, f_body.y, 0.0);
                let r_rc = Vector3::new(st.x_body_m, ts.y_body_m, a.rc_z_body_m);
                moment += r_rc.cross(&f_lat);
                let jack = -f_body.y * a.rc_height_m / ts.y_body_m;
                moment += Vector3::new(0.0, -st.x_body_m * jack, 0.0);
                jack_sum += jack;
                // Longitudinal part at the contact patch (no anti-dive / anti-squat geometry:
                // the whole pitch load transfer goes through the springs).
                let f_lon = Vector3::new(f_body.x, 0.0, 0.0);
                moment += c.p_contact_body.cross(&f_lon);
                moment += n_b * forces.mz_nm;
                f_inplane += f_lat + f_lon;
                f_station.z += f_body.z - jack;
                fx_sum_r += forces.fx_n * r_loaded
                    + v.rolling_resistance * fz * r_loaded * tanh_mf(spin / SPIN_EPS_RADPS);
                w.tires[t] = TireOutput {
                    fz_n: fz,
                    fx_n: forces.fx_n,
                    fy_n: forces.fy_n,
                    alpha_rad: input.slip_angle_rad,
                    kappa: input.slip_ratio,
                    friction: input.road_friction,
                    station_m: c.station_m,
                };
            }
            w.station_force[s] = f_station;
            // Wheel spin.
            let brake = self.brake_nm[s] * tanh_mf(spin / self.brake_eps_radps[s]);
            dx[lay.spin(s)] = (self.drive_nm[s] - brake - fx_sum_r) / a.wheel_inertia_kgm2;
        }
        TireLoads {
            f_inplane,
            moment,
            jack_sum,
        }
    }

    /// Acceleration of the body, body axes, gravity included: in-plane with the total mass,
    /// body-normal with the sprung mass (after the unsprung masses' linkage forces join
    /// `loads`). Records the accelerometer in `w.accel_body`.
    #[inline]
    fn body_acceleration(
        &self,
        x: &[f64],
        b: &BodyState,
        loads: &mut TireLoads,
        w: &mut FullWork,
    ) -> Vector3<f64> {
        let v = self.v;
        let m = v.mass_kg;
        let drag = -v.drag_half_rho_cda * b.vel.x * b.vel.x.abs();
        let mut f_spring_total = 0.0;
        for s in 0..v.stations.len() {
            f_spring_total += w.spring_force[s];
        }
        let g = &b.g_body;
        let f_ext = w.external_force_body;
        let a_x = (loads.f_inplane.x + f_ext.x + drag) / m + g.x;
        let a_y = (loads.f_inplane.y + f_ext.y) / m + g.y;
        self.unsprung_through_linkage(x, b, a_x, a_y, loads, w);
        let a_z = (f_spring_total + loads.jack_sum + f_ext.z) / v.sprung_mass_kg + g.z;
        w.accel_body = Vector3::new(a_x - g.x, a_y - g.y, a_z - g.z);
        Vector3::new(a_x, a_y, a_z)
    }

    /// The accelerometer resolved along the heading and the lateral axis of the road plane
    /// under the vehicle (the mean of the patch normals `n_sum`), into `w.accel_road`.
    #[inline]
    fn road_plane_acceleration(b: &BodyState, n_sum: &Vector3<f64>, w: &mut FullWork) {
        let n = if n_sum.norm() > 0.0 {
            n_sum.normalize()
        } else {
            Vector3::z()
        };
        let hx = b.rm.column(0).into_owned();
        let ex = (hx - n * hx.dot(&n)).normalize();
        let ey = n.cross(&ex);
        let a_world = b.rm * w.accel_body;
        w.accel_road = (a_world.dot(&ex), a_world.dot(&ey));
    }

    /// The unsprung masses' in-plane weight − inertia, `f_u = m_u·(g − a)` with the body's
    /// in-plane acceleration `(a_x, a_y)`, through the wheel and the linkage into `loads` and
    /// the stations. The lateral part goes along the line from the wheel centre to the axle's
    /// roll centre, as the tire's lateral force goes from the patch: `f_u,y` at the roll
    /// centre plus the jacking force `V_u = f_u,y·(h_wc − h_rc)/y` on the body, −V_u on the
    /// wheel. The unsprung masses' roll moment about the roll centre thus reaches the tire
    /// loads without passing through the springs (`ΔF_z·T = m_s·a_y·h_rc + K_φ·φ +
    /// m_u·a_y·h_wc` per axle), and the stiff vehicle's roll moment stays `m·a_y·h` about the
    /// ground. The longitudinal part acts on the body at the wheel centre (no anti-dive /
    /// anti-squat geometry, as for the tire's Fx).
    #[inline]
    fn unsprung_through_linkage(
        &self,
        x: &[f64],
        b: &BodyState,
        a_x: f64,
        a_y: f64,
        loads: &mut TireLoads,
        w: &mut FullWork,
    ) {
        let (v, lay) = (self.v, &self.layout);
        for (s, st) in v.stations.iter().enumerate() {
            let a = &v.axles[st.axle];
            let mu = a.unsprung_station_kg;
            let (f_x, f_y) = (mu * (b.g_body.x - a_x), mu * (b.g_body.y - a_y));
            let z_wc = st.z_body_m + x[lay.bump(s)];
            let jack = f_y * (z_wc - a.rc_z_body_m) / st.y_body_m;
            // f_y at the roll centre, f_x at the wheel centre, the jacking force's pitch.
            loads.moment += Vector3::new(
                -a.rc_z_body_m * f_y,
                z_wc * f_x - st.x_body_m * jack,
                st.x_body_m * f_y - st.y_body_m * f_x,
            );
            loads.jack_sum += jack;
            w.station_force[s].z -= jack;
        }
    }

    /// Angular acceleration of the body, body axes (Euler's equation with the full inertia
    /// tensor): the tire and linkage moment `moment` plus the springs at the stations.
    #[inline]
    fn angular_acceleration(
        &self,
        b: &BodyState,
        mut moment: Vector3<f64>,
        w: &FullWork,
    ) -> Vector3<f64> {
        let v = self.v;
        moment += w.external_moment_body;
        for (s, st) in v.stations.iter().enumerate() {
            let fs = w.spring_force[s];
            moment += Vector3::new(st.y_body_m * fs, -st.x_body_m * fs, 0.0);
        }
        v.inertia_inv * (moment - b.om.cross(&(v.inertia * b.om)))
    }

    /// Unsprung heave relative to the body: `m_u·(a_attach,z + z̈) = F_tire,z − F_spring + m_u·g_z`.
    #[inline]
    fn unsprung_heave(
        &self,
        x: &[f64],
        b: &BodyState,
        a_in: &Vector3<f64>,
        omdot: &Vector3<f64>,
        dx: &mut [f64],
        w: &FullWork,
    ) {
        let (v, lay) = (self.v, &self.layout);
        for (s, st) in v.stations.iter().enumerate() {
            let a = &v.axles[st.axle];
            let p = Vector3::new(st.x_body_m, st.y_body_m, st.z_body_m + x[lay.bump(s)]);
            let a_att = a_in + omdot.cross(&p) + b.om.cross(&b.om.cross(&p));
            let zdd = (w.station_force[s].z - w.spring_force[s]) / a.unsprung_station_kg
                + b.g_body.z
                - a_att.z;
            dx[lay.bump(s)] = x[lay.bump_rate(s)];
            dx[lay.bump_rate(s)] = zdd;
        }
    }
}

/// The body block of the derivative: position and quaternion rates (world), velocity and
/// angular-velocity rates (body axes), through the [`FullLayout`] offsets.
#[inline]
fn write_body_rates(b: &BodyState, vdot: &Vector3<f64>, omdot: &Vector3<f64>, dx: &mut [f64]) {
    let pdot = b.rm * b.vel;
    let om = &b.om;
    let qdot = b.q * Quaternion::new(0.0, om.x, om.y, om.z) * 0.5;
    let (p, q, vl, o) = (
        FullLayout::POS,
        FullLayout::QUAT,
        FullLayout::VEL,
        FullLayout::OMEGA,
    );
    dx[p] = pdot.x;
    dx[p + 1] = pdot.y;
    dx[p + 2] = pdot.z;
    dx[q] = qdot.i;
    dx[q + 1] = qdot.j;
    dx[q + 2] = qdot.k;
    dx[q + 3] = qdot.w;
    dx[vl] = vdot.x;
    dx[vl + 1] = vdot.y;
    dx[vl + 2] = vdot.z;
    dx[o] = omdot.x;
    dx[o + 1] = omdot.y;
    dx[o + 2] = omdot.z;
}

impl System for FullModel<'_> {
    type Work = FullWork;

    /// The stiff rates (`StiffRates`) at `x`, from the evaluation at `x` that `w` holds.
    fn freeze_jacobian(&self, x: &[f64], w: &mut FullWork) {
        let (v, lay) = (self.v, &self.layout);
        for (s, st) in v.stations.iter().enumerate() {
            let a = &v.axles[st.axle];
            let spin = x[lay.spin(s)];
            // ∂/∂ω of the brake's and the rolling resistance's regularised tanh(ω/ε) moments.
            let sech2 = |eps: f64| {
                let th = tanh_mf(spin / eps);
                (1.0 - th * th) / eps
            };
            let mut torque_rate = self.brake_nm[s] * sech2(self.brake_eps_radps[s]);
            for t in st.first_tire..st.first_tire + st.tire_count {
                let (input, r_loaded) = (&w.inputs[t], w.contacts[t].r_loaded_m);
                let speed = input.speed_mps;
                let (sigma_a, sigma_x) = self.lag_lengths_m(t, speed);
                // r_eff = r0 − pen/3 where r_loaded = r0 − pen (`contact_pass`).
                let r_eff = v.r0_m - (v.r0_m - r_loaded) / 3.0;
                torque_rate += v.rolling_resistance * input.fz_n * r_loaded * sech2(SPIN_EPS_RADPS);
                w.stiff.tire[t] = [
                    speed / sigma_a,
                    speed / sigma_x,
                    r_eff / sigma_x,
                    self.slip_stiffness_per_n[t] * input.fz_n * r_loaded / a.wheel_inertia_kgm2,
                ];
            }
            w.stiff.spin_damping[s] = torque_rate / a.wheel_inertia_kgm2;
            // The wheel hop against the held body: spring, bar and the tires in contact.
            let mut hop = [a.spring_npm + a.arb_npm, a.damper_nspm];
            for t in st.first_tire..st.first_tire + st.tire_count {
                if w.inputs[t].fz_n > 0.0 {
                    hop[0] += v.kt_npm;
                    hop[1] += v.ct_nspm;
                }
            }
            w.stiff.hop[s] = [
                hop[0] / a.unsprung_station_kg,
                hop[1] / a.unsprung_station_kg,
            ];
        }
    }

    /// Per station, the wheel spin ω and its tires' slip lags κ and q against the frozen
    /// stiff rates: each q alone, (1 + g·a)·z_q = v_q; the κ rows (1 + g·b)·z_κ − g·c·z_ω =
    /// v_κ solved for z_κ and put into the ω row (1 + g·e)·z_ω + g·Σ d·z_κ = v_ω, with
    /// [a, b, c, d] a tire's `StiffRates` and e its station's spin damping; then the
    /// station's wheel hop, a 2 × 2 block.
    fn solve_shifted(&self, g: f64, z: &mut [f64], w: &FullWork) {
        let (lay, rates) = (&self.layout, &w.stiff);
        for (s, st) in self.v.stations.iter().enumerate() {
            let tires = st.first_tire..st.first_tire + st.tire_count;
            let (mut rhs, mut diag) = (z[lay.spin(s)], 1.0 + g * rates.spin_damping[s]);
            for t in tires.clone() {
                let [a, b, c, d] = rates.tire[t];
                z[lay.alpha(t)] /= 1.0 + g * a;
                let den = 1.0 + g * b;
                rhs -= g * d * z[lay.kappa(t)] / den;
                diag += g * g * d * c / den;
            }
            let z_spin = rhs / diag;
            for t in tires {
                let [_, b, c, _] = rates.tire[t];
                z[lay.kappa(t)] = (z[lay.kappa(t)] + g * c * z_spin) / (1.0 + g * b);
            }
            z[lay.spin(s)] = z_spin;
            // Wheel hop: z_z − g·z_v = v_z and g·k·z_z + (1 + g·c)·z_v = v_v.
            let [k, c] = rates.hop[s];
            let (vz, vv) = (z[lay.bump(s)], z[lay.bump_rate(s)]);
            let z_rate = (vv - g * k * vz) / (1.0 + g * c + g * g * k);
            z[lay.bump(s)] = vz + g * z_rate;
            z[lay.bump_rate(s)] = z_rate;
        }
    }

    /// One evaluation in named passes (module docs, "Evaluation order").
    fn derivatives(&self, _t_s: f64, x: &[f64], dx: &mut [f64], w: &mut FullWork) {
        let b = BodyState::read(x, &self.gravity_world);
        self.suspension_forces(x, w);
        let n_sum = self.contact_pass(x, &b, dx, w);
        // Pass 2: every tire's forces in one batch (the Magic Formula's SIMD lanes).
        self.v
            .tire
            .forces_batch(&w.inputs, &mut w.forces, self.aligning_moment);
        let mut loads = self.distribute_tire_forces(x, dx, w);
        let a_in = self.body_acceleration(x, &b, &mut loads, w);
        Self::road_plane_acceleration(&b, &n_sum, w);
        let vdot = a_in - b.om.cross(&b.vel);
        let omdot = self.angular_acceleration(&b, loads.moment, w);
        self.unsprung_heave(x, &b, &a_in, &omdot, dx, w);
        write_body_rates(&b, &vdot, &omdot, dx);
    }

    fn normalize(&self, x: &mut [f64]) {
        let q = FullLayout::QUAT..FullLayout::QUAT + 4;
        let n = x[q.clone()].iter().map(|e| e * e).sum::<f64>().sqrt();
        if n > 0.0 && n.is_finite() {
            for e in &mut x[q] {
                *e /= n;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::PlaneSurface;
    use crate::vehicle::{classes, Vehicle};

    /// Residual of the block solve against (I − g·J)·z = v, relative to |v|.
    const TOL_SOLVE_REL: f64 = 1e-12;
    /// Frozen entries that are the model's own partial derivatives (the lags' rates, the
    /// spin's r_eff/σκ and its brake and rolling-resistance slope) against central
    /// differences of `derivatives`, relative.
    const TOL_EXACT_RATE_REL: f64 = 1e-4;
    /// Entries the block approximates, relative: Cκ at the static load scaled with load
    /// against the Magic Formula's own slope (≈ 0.1 % here), and the wheel hop with the body
    /// held against a body that moves with the suspension force: the bump is measured from
    /// the body, so its spring and damper act on m_u against the body's share of the
    /// station, ≈ m_u / (sprung mass per wheel) more (11 % for the sedan's damping).
    const TOL_APPROX_RATE_REL: f64 = 0.15;

    /// The model of `v` at 10 ms with `controls` (steering wheel rad, drive and brake N·m),
    /// rolling at `speed_mps` from station 10 m: its state, the work holding the evaluation
    /// there with the rates frozen, and the derivative.
    fn frozen_at<'a>(
        v: &'a Vehicle,
        road: &'a PlaneSurface,
        (steer_rad, drive_nm, brake_nm): (f64, f64, f64),
        speed_mps: f64,
    ) -> (FullModel<'a>, Vec<f64>, FullWork, Vec<f64>) {
        let mut model = FullModel::new(v, road);
        model.set_step_s(0.01);
        model.set_controls(steer_rad, drive_nm, brake_nm, speed_mps);
        let x = model.initial_state(10.0, 0.0, speed_mps);
        let mut w = FullWork::new(v, 10.0);
        let mut dx = vec![0.0; x.len()];
        model.derivatives(0.0, &x, &mut dx, &mut w);
        model.freeze_jacobian(&x, &mut w);
        (model, x, w, dx)
    }

    #[test]
    fn the_frozen_rates_are_the_partial_derivatives_of_the_model() {
        let road = PlaneSurface::default();
        for id in ["sedan", "heavy_duty"] {
            let v = classes::builtin(id).expect("class");
            // A light brake at a crawl, so that the brake's tanh has a slope to check.
            let (model, x, mut w, dx) = frozen_at(&v, &road, (0.05, 0.0, 50.0), 0.5);
            let r = w.stiff.clone();
            // ∂ẋ_row/∂x_col by central difference.
            let mut fd = |row: usize, col: usize, h: f64| {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[col] += h;
                xm[col] -= h;
                let (mut dp, mut dm) = (dx.clone(), dx.clone());
                model.derivatives(0.0, &xp, &mut dp, &mut w);
                model.derivatives(0.0, &xm, &mut dm, &mut w);
                (dp[row] - dm[row]) / (2.0 * h)
            };
            let close = |what: &str, fd: f64, frozen: f64, tol: f64| {
                assert!(
                    (fd - frozen).abs() <= tol * frozen.abs().max(1e-9),
                    "{id} {what}: finite difference {fd}, frozen {frozen}"
                );
            };
            let lay = FullLayout {
                stations: v.stations.len(),
                tires: v.tires.len(),
            };
            for (s, st) in v.stations.iter().enumerate() {
                let (spin, bump, rate) = (lay.spin(s), lay.bump(s), lay.bump_rate(s));
                close(
                    "∂ω̇/∂ω",
                    fd(spin, spin, 1e-4),
                    -r.spin_damping[s],
                    TOL_EXACT_RATE_REL,
                );
                close(
                    "∂ż̇/∂z",
                    fd(rate, bump, 1e-6),
                    -r.hop[s][0],
                    TOL_APPROX_RATE_REL,
                );
                close(
                    "∂ż̇/∂ż",
                    fd(rate, rate, 1e-5),
                    -r.hop[s][1],
                    TOL_APPROX_RATE_REL,
                );
                for t in st.first_tire..st.first_tire + st.tire_count {
                    let [a, b, c, d] = r.tire[t];
                    let (q, k) = (lay.alpha(t), lay.kappa(t));
                    close("∂q̇/∂q", fd(q, q, 1e-6), -a, TOL_EXACT_RATE_REL);
                    close("∂κ̇/∂κ", fd(k, k, 1e-6), -b, TOL_EXACT_RATE_REL);
                    close("∂κ̇/∂ω", fd(k, spin, 1e-4), c, TOL_EXACT_RATE_REL);
                    close("∂ω̇/∂κ", fd(spin, k, 1e-6), -d, TOL_APPROX_RATE_REL);
                }
            }
        }
    }

    #[test]
    fn the_stiff_block_solve_inverts_i_minus_g_j() {
        let road = PlaneSurface::default();
        for id in ["sedan", "heavy_duty"] {
            let v = classes::builtin(id).expect("class");
            let (model, x, w, _) = frozen_at(&v, &road, (0.1, 300.0, 200.0), 20.0);
            let rhs: Vec<f64> = (0..x.len())
                .map(|i| ((i * 7919) % 13) as f64 - 6.0)
                .collect();
            let g = 0.003;
            let mut z = rhs.clone();
            model.solve_shifted(g, &mut z, &w);
            // (I − g·J)·z from the frozen rates, row by row.
            let (lay, r) = (&model.layout, &w.stiff);
            let mut back = z.clone();
            for (s, st) in v.stations.iter().enumerate() {
                let mut spin_row = z[lay.spin(s)] * (1.0 + g * r.spin_damping[s]);
                for t in st.first_tire..st.first_tire + st.tire_count {
                    let [a, b, c, d] = r.tire[t];
                    back[lay.alpha(t)] = z[lay.alpha(t)] * (1.0 + g * a);
                    back[lay.kappa(t)] = z[lay.kappa(t)] * (1.0 + g * b) - g * c * z[lay.spin(s)];
                    spin_row += g * d * z[lay.kappa(t)];
                }
                back[lay.spin(s)] = spin_row;
                let [k, c] = r.hop[s];
                back[lay.bump(s)] = z[lay.bump(s)] - g * z[lay.bump_rate(s)];
                back[lay.bump_rate(s)] =
                    z[lay.bump_rate(s)] + g * (k * z[lay.bump(s)] + c * z[lay.bump_rate(s)]);
            }
            let norm = rhs.iter().map(|x| x * x).sum::<f64>().sqrt();
            let err = back
                .iter()
                .zip(&rhs)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(err < TOL_SOLVE_REL * norm, "{id}: residual {err}");
            // The rates are those of a loaded, rolling vehicle.
            assert!(
                r.tire.iter().all(|t| t.iter().all(|&e| e > 0.0)),
                "{id}: {:?}",
                r.tire
            );
            assert!(r.hop.iter().all(|h| h[0] > 0.0 && h[1] > 0.0));
        }
    }
}
