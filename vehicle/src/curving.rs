//! Quasi-static curving of a whole vehicle: car body, two bogies, four wheelsets.
//!
//! Unknowns (26): per wheelset y, ψ, ε (spin excess), axle height, roll; per bogie y, ψ; car
//! body y, ψ — lateral and yaw positions relative to the local track. Equations: per wheelset
//! lateral, vertical, roll, yaw and spin (about the axle) equilibrium; lateral and yaw of each
//! bogie and of the car body. The bodies' positions in a car-centred curve frame are
//! Y = −κX²/2 + y, Ψ = −κX + ψ (κ = 1/R, X from the car centre), and the suspension springs act
//! on the differences of those.
//!
//! Vertical loads on the axle boxes come from vertical and roll equilibrium of the sprung
//! masses (statically determinate apart from the roll flexibilities, see [`crate::loads`]).
//! Quasi-static inertial forces per unit mass in the track plane are a cos θ − g sin θ
//! (lateral) and g cos θ + a sin θ (normal), a = v²/R.
//!
//! Solution: Newton with a finite-difference Jacobian (block-wise: a wheelset's contacts only
//! depend on its own unknowns), backtracking line search, and continuation in a parameter t:
//! for t ≤ 1 curvature and cant are scaled by t (κ = t/R, cant t·h) at the friction times
//! [`SolverSettings::friction_start`]; when that multiplier is not 1, the friction then goes
//! geometrically to its real value over 1 < t ≤ 2. Steps are halved on failure; a failure at
//! the smallest step is an error naming the worst residual, or, when both wheels on one side
//! of a bogie have lost almost all their load on the way ([`WHEEL_LIFT_FRACTION`]), a
//! [`VehicleError::WheelLift`]: the bogie tips over, the curve has no quasi-static equilibrium.
//!
//! The default continuation is at the real friction throughout (multiplier 1). Ten times the
//! friction (nearly linear creep, an easier start) would take tight curves through
//! unphysical states: with μ = 3–4 a flange contact at δ ≈ 50° has μ > tan δ (Nadal's climb
//! condition), the leading wheelset rides up its flange as the friction is lowered, and the
//! equilibrium branch turns back (its Jacobian singular) before the real friction is reached:
//! at R 150 m that stopped 62 of 63 curves. At the real friction each stage t is a physical
//! curve (radius R/t, cant t·h) and the path meets no such fold.

use crate::error::{Result, VehicleError};
use crate::loads::{axle_box_vertical, LoadInput};
use crate::side::{Side, Sides};
use crate::vehicle::{Curve, Vehicle};
use crate::wheelset::{ContactModel, NormalContacts, Pose, WheelsetContacts};
use nalgebra::{DMatrix, DVector};

/// Number of unknowns.
pub const N_UNKNOWNS: usize = 26;
const WS: usize = 5;
/// Scales of the unknowns (physical = scale × scaled).
const SCALE: [f64; WS] = [1e-3, 1e-3, 1e-3, 1e-4, 1e-3];
const BODY_SCALE: [f64; 6] = [1e-3, 1e-3, 1e-3, 1e-3, 1e-2, 1e-3];
/// Residual scale (N and N·m).
const FORCE_SCALE: f64 = 1e3;
/// A wheel whose load has fallen below this fraction of its static load (unloading
/// ΔQ/Q0 ≥ 95 %) is taken as lifted off its rail. When the continuation fails with both wheels
/// on one side of a bogie lifted, the bogie has no support on that side: it (and the car
/// body on it) tips over the other rail, and the curve has no quasi-static equilibrium
/// ([`VehicleError::WheelLift`]). One lifted wheel alone is solved on (its wheelset rides on
/// the other wheel).
pub const WHEEL_LIFT_FRACTION: f64 = 0.05;

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Convergence: largest scaled residual (×1 kN or kN·m).
    pub tolerance: f64,
    /// Newton iterations per continuation step.
    pub max_iterations: usize,
    /// Friction multiplier during the curvature continuation (t ≤ 1), brought geometrically
    /// to 1 over 1 < t ≤ 2; 1 (the default) continues at the real friction and ends at t = 1.
    pub friction_start: f64,
    /// Smallest continuation step.
    pub min_step: f64,
    /// The time a solve may take (s): the continuation stops with an error naming this
    /// setting when it runs longer (a curve takes milliseconds; the step rule bounds the
    /// Newton solves to about 2/min_step × log₂(0.5/min_step), this bounds their time).
    pub max_solve_seconds: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-7,
            max_iterations: 40,
            friction_start: 1.0,
            min_step: 1.0 / 512.0,
            max_solve_seconds: 60.0,
        }
    }
}

/// Names of the residual equations, for error messages.
pub fn residual_name(i: usize) -> String {
    const W: [&str; WS] = [
        "lateral force",
        "vertical force",
        "roll moment",
        "yaw moment",
        "spin moment",
    ];
    match i {
        0..=19 => format!("wheelset {} {}", i / WS + 1, W[i % WS]),
        20..=23 => format!(
            "bogie {} {}",
            (i - 20) / 2 + 1,
            ["lateral force", "yaw moment"][(i - 20) % 2]
        ),
        _ => format!("car body {}", ["lateral force", "yaw moment"][i - 24]),
    }
}

/// The solved state in physical units.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvingState {
    /// Wheelset poses, leading first.
    pub wheelsets: [Pose; 4],
    /// Bogie (y, ψ), front first.
    pub bogies: [(f64, f64); 2],
    /// Car body (y, ψ).
    pub car_body: (f64, f64),
}

/// Everything the report needs about a solved curve.
#[derive(Debug, Clone)]
pub struct CurvingSolution {
    /// Curve solved.
    pub curve: Curve,
    /// State.
    pub state: CurvingState,
    /// Contacts per wheelset, leading first.
    pub contacts: Vec<WheelsetContacts>,
    /// Axle-box (vertical, lateral) forces on each wheelset, N; lateral positive toward the
    /// high rail, vertical positive downward on the wheelset.
    pub axle_boxes: Vec<Sides<(f64, f64)>>,
    /// Newton iterations in total.
    pub iterations: usize,
    /// Continuation steps taken.
    pub steps: usize,
    /// Friction coefficient μ of the solution.
    pub mu: f64,
    /// Steepest flange angle of the wheel profile (rad), for the Nadal limit
    /// ([`crate::safety::max_flange_angle`]).
    pub max_flange_angle_rad: f64,
}

/// One wheelset's contacts: the normal part (reused by the yaw and spin Jacobian columns) and
/// the forces.
#[derive(Debug, Clone)]
struct Evaluated {
    normal: NormalContacts,
    forces: WheelsetContacts,
}

/// Quasi-static curving solver for one vehicle.
#[derive(Debug, Clone)]
pub struct CurvingSolver {
    vehicle: Vehicle,
    model: ContactModel,
    settings: SolverSettings,
    h0: f64,
    max_flange_angle_rad: f64,
}

/// Longitudinal positions (m, from the car centre) of the wheelsets and bogies.
fn positions(v: &Vehicle) -> ([f64; 4], [f64; 2]) {
    let (l, a) = (v.bogie_semi_spacing_m, v.semi_wheelbase_m);
    ([l + a, l - a, -l + a, -l - a], [l, -l])
}

impl CurvingSolver {
    /// Builds the solver; `model` must use the curve's gauge.
    pub fn new(vehicle: Vehicle, model: ContactModel, settings: SolverSettings) -> Result<Self> {
        vehicle.validate()?;
        let rigid = model.geometry.rigid_contact(0.0, 0.0)?;
        let max_flange_angle_rad = crate::safety::max_flange_angle(model.geometry.wheel_profile());
        Ok(Self {
            vehicle,
            model,
            settings,
            h0: rigid.centre_height,
            max_flange_angle_rad,
        })
    }

    /// The contact model.
    pub fn model(&self) -> &ContactModel {
        &self.model
    }

    fn unpack(&self, u: &DVector<f64>) -> CurvingState {
        let ws = |j: usize| Pose {
            y: u[WS * j] * SCALE[0],
            yaw: u[WS * j + 1] * SCALE[1],
            spin_excess: u[WS * j + 2] * SCALE[2],
            centre_height: self.h0 + u[WS * j + 3] * SCALE[3],
            roll: u[WS * j + 4] * SCALE[4],
        };
        CurvingState {
            wheelsets: [ws(0), ws(1), ws(2), ws(3)],
            bogies: [
                (u[20] * BODY_SCALE[0], u[21] * BODY_SCALE[1]),
                (u[22] * BODY_SCALE[2], u[23] * BODY_SCALE[3]),
            ],
            car_body: (u[24] * BODY_SCALE[4], u[25] * BODY_SCALE[5]),
        }
    }

    /// Inverse of [`Self::unpack`].
    fn pack(&self, st: &CurvingState) -> DVector<f64> {
        let mut u = DVector::zeros(N_UNKNOWNS);
        for (j, w) in st.wheelsets.iter().enumerate() {
            let o = WS * j;
            u[o] = w.y / SCALE[0];
            u[o + 1] = w.yaw / SCALE[1];
            u[o + 2] = w.spin_excess / SCALE[2];
            u[o + 3] = (w.centre_height - self.h0) / SCALE[3];
            u[o + 4] = w.roll / SCALE[4];
        }
        let body = [
            st.bogies[0].0,
            st.bogies[0].1,
            st.bogies[1].0,
            st.bogies[1].1,
            st.car_body.0,
            st.car_body.1,
        ];
        for (k, (v, sc)) in body.iter().zip(BODY_SCALE).enumerate() {
            u[20 + k] = v / sc;
        }
        u
    }

    /// The equilibrium residuals (N and N·m, in the order of [`residual_name`]) of `state` on
    /// `curve` at the vehicle's friction: zero at a quasi-static equilibrium. For checking a
    /// solution independently of the solver's convergence test.
    pub fn equilibrium_residual(&self, state: &CurvingState, curve: &Curve) -> Result<Vec<f64>> {
        curve.validate()?;
        let (r, _) = self.residual(&self.pack(state), curve, self.vehicle.contact.mu)?;
        Ok(r.iter().map(|v| v * FORCE_SCALE).collect())
    }

    /// Normal part and forces of one wheelset's contacts.
    fn wheelset_contacts(&self, pose: &Pose, curve: &Curve, mu: f64) -> Result<Evaluated> {
        let normal = self
            .model
            .normal_contacts(pose.y, pose.centre_height, pose.roll)?;
        let forces = self.wheelset_forces(&normal, pose, curve, mu)?;
        Ok(Evaluated { normal, forces })
    }

    /// Forces of one wheelset's contacts on a known normal part (same y, height, roll).
    fn wheelset_forces(
        &self,
        normal: &NormalContacts,
        pose: &Pose,
        curve: &Curve,
        mu: f64,
    ) -> Result<WheelsetContacts> {
        self.model
            .contacts_on(normal, pose, curve.speed_mps, 1.0 / curve.radius_m, mu)
    }

    /// Residuals (scaled) and axle-box forces from the state and the wheelsets' contacts.
    fn assemble(
        &self,
        st: &CurvingState,
        contacts: &[WheelsetContacts],
        curve: &Curve,
    ) -> (DVector<f64>, Vec<Sides<(f64, f64)>>) {
        let v = &self.vehicle;
        let kappa = 1.0 / curve.radius_m;
        let (f_lat, f_n) = curve.specific_forces();
        let (xw, xb) = positions(v);
        let track_y = |x: f64| -0.5 * kappa * x * x;
        let track_psi = |x: f64| -kappa * x;
        let kpsi = 2.0 * v.primary_kx_n_per_m * v.primary_semi_span_m.powi(2);
        let ksec_psi = 2.0 * v.secondary_kx_n_per_m * v.secondary_semi_span_m.powi(2)
            + v.secondary_yaw_n_m_per_rad;
        let bog_abs: Vec<(f64, f64)> = (0..2)
            .map(|k| {
                (
                    track_y(xb[k]) + st.bogies[k].0,
                    track_psi(xb[k]) + st.bogies[k].1,
                )
            })
            .collect();
        let (yc, psic) = st.car_body;
        let mut r = DVector::zeros(N_UNKNOWNS);
        // Secondary: force on the body from bogie k (lateral, total of two springs), yaw moment.
        let sec: Vec<(f64, f64)> = (0..2)
            .map(|k| {
                let dy = yc + xb[k] * psic - bog_abs[k].0;
                let dpsi = psic - bog_abs[k].1;
                (-2.0 * v.secondary_ky_n_per_m * dy, -ksec_psi * dpsi)
            })
            .collect();
        // Primary per wheelset: lateral force per box on the wheelset, yaw moment on it.
        let mut prim = [(0.0, 0.0, 0.0); 4];
        for j in 0..4 {
            let k = j / 2;
            let d = xw[j] - xb[k];
            let w = &st.wheelsets[j];
            let dy = track_y(xw[j]) + w.y - (bog_abs[k].0 + d * bog_abs[k].1);
            let dpsi = track_psi(xw[j]) + w.yaw - bog_abs[k].1;
            prim[j] = (-v.primary_ky_n_per_m * dy, -kpsi * dpsi, d);
        }
        let boxes = axle_box_vertical(&LoadInput {
            vehicle: v,
            curve,
            wheelset_y: [0, 1, 2, 3].map(|j| st.wheelsets[j].y),
            wheelset_roll: [0, 1, 2, 3].map(|j| st.wheelsets[j].roll),
            bogie_y: [st.bogies[0].0, st.bogies[1].0],
            secondary_lateral: [sec[0].0, sec[1].0],
            body_at_bogie: [0, 1].map(|k| yc + xb[k] * psic - track_y(xb[k])),
        });
        let bp = v.primary_semi_span_m;
        let mut axle_boxes = Vec::with_capacity(4);
        for j in 0..4 {
            let c = &contacts[j];
            let (fv_high, fv_low) = boxes[j];
            let (p, myaw, _) = prim[j];
            let m_w = v.wheelset_mass_kg;
            let o = WS * j;
            r[o] = c.force.y + 2.0 * p + m_w * f_lat;
            r[o + 1] = c.force.z - fv_high - fv_low - m_w * f_n;
            r[o + 2] = c.moment.x + bp * (fv_low - fv_high);
            r[o + 3] = c.moment.z + myaw;
            r[o + 4] = c.moment.dot(&c.axle);
            axle_boxes.push(Sides::new((fv_high, p), (fv_low, p)));
        }
        for k in 0..2 {
            let mut lat = -sec[k].0 + v.bogie_mass_kg * f_lat;
            let mut yaw = -sec[k].1;
            for j in [2 * k, 2 * k + 1] {
                let (p, myaw, d) = prim[j];
                lat -= 2.0 * p;
                yaw += -d * 2.0 * p - myaw;
            }
            r[20 + 2 * k] = lat;
            r[21 + 2 * k] = yaw;
        }
        r[24] = sec[0].0 + sec[1].0 + v.car_body_mass_kg * f_lat;
        r[25] = xb[0] * sec[0].0 + xb[1] * sec[1].0 + sec[0].1 + sec[1].1;
        (r / FORCE_SCALE, axle_boxes)
    }

    fn residual(
        &self,
        u: &DVector<f64>,
        curve: &Curve,
        mu: f64,
    ) -> Result<(DVector<f64>, Vec<Evaluated>)> {
        let st = self.unpack(u);
        let evaluated = st
            .wheelsets
            .iter()
            .map(|p| self.wheelset_contacts(p, curve, mu))
            .collect::<Result<Vec<_>>>()?;
        let contacts: Vec<WheelsetContacts> = evaluated.iter().map(|e| e.forces.clone()).collect();
        let (r, _) = self.assemble(&st, &contacts, curve);
        Ok((r, evaluated))
    }

    fn jacobian(
        &self,
        u: &DVector<f64>,
        r0: &DVector<f64>,
        evaluated: &[Evaluated],
        curve: &Curve,
        mu: f64,
    ) -> Result<DMatrix<f64>> {
        const H: f64 = 1e-6;
        let mut jac = DMatrix::zeros(N_UNKNOWNS, N_UNKNOWNS);
        let contacts: Vec<WheelsetContacts> = evaluated.iter().map(|e| e.forces.clone()).collect();
        let mut cs = contacts.clone();
        for i in 0..N_UNKNOWNS {
            let mut up = u.clone();
            up[i] += H;
            let st = self.unpack(&up);
            if i < 20 {
                let j = i / WS;
                let pose = &st.wheelsets[j];
                // Yaw and spin excess leave the normal contact unchanged: reuse it.
                cs[j] = if i % WS == 1 || i % WS == 2 {
                    self.wheelset_forces(&evaluated[j].normal, pose, curve, mu)?
                } else {
                    self.wheelset_contacts(pose, curve, mu)?.forces
                };
                let (r, _) = self.assemble(&st, &cs, curve);
                cs[j] = contacts[j].clone();
                jac.set_column(i, &((r - r0) / H));
            } else {
                let (r, _) = self.assemble(&st, &cs, curve);
                jac.set_column(i, &((r - r0) / H));
            }
        }
        Ok(jac)
    }

    /// Newton at one continuation point; returns the converged unknowns and iterations.
    fn newton(&self, u0: &DVector<f64>, curve: &Curve, mu: f64) -> Result<(DVector<f64>, usize)> {
        let mut u = u0.clone();
        let (mut r, mut cs) = self.residual(&u, curve, mu)?;
        // Iterations done when the line search found no decrease (`None`: all were used).
        let mut stalled_after = None;
        for it in 0..self.settings.max_iterations {
            let worst = r.amax();
            if worst < self.settings.tolerance {
                return Ok((u, it));
            }
            let jac = self.jacobian(&u, &r, &cs, curve, mu)?;
            let step = jac
                .lu()
                .solve(&(-&r))
                .ok_or_else(|| VehicleError::NoConvergence {
                    solver: "curving Newton".into(),
                    iterations: it,
                    residual: "singular Jacobian".into(),
                    value: worst,
                })?;
            // Limit the step (scaled units) so the contacts are not jumped over.
            let big = step.amax();
            let mut lambda = if big > 2.0 { 2.0 / big } else { 1.0 };
            let norm0 = r.norm();
            let mut accepted = false;
            for _ in 0..12 {
                let trial = &u + &step * lambda;
                if let Ok((rt, ct)) = self.residual(&trial, curve, mu) {
                    if rt.norm() < norm0 * (1.0 - 1e-4 * lambda)
                        || rt.amax() < self.settings.tolerance
                    {
                        u = trial;
                        r = rt;
                        cs = ct;
                        accepted = true;
                        break;
                    }
                }
                lambda *= 0.5;
            }
            if !accepted {
                stalled_after = Some(it);
                break;
            }
        }
        let i = r.iamax();
        Err(VehicleError::NoConvergence {
            solver: match stalled_after {
                Some(_) => "curving Newton (its line search found no decrease)".into(),
                None => "curving Newton".into(),
            },
            iterations: stalled_after.unwrap_or(self.settings.max_iterations),
            residual: format!("{} (N or N·m)", residual_name(i)),
            value: r[i] * FORCE_SCALE,
        })
    }

    /// The end of the continuation: 1, or 2 with a friction continuation (a multiplier other
    /// than 1).
    fn t_end(&self) -> f64 {
        if self.settings.friction_start != 1.0 {
            2.0
        } else {
            1.0
        }
    }

    /// A bogie tipping over in state `u` at continuation parameter `t`: both wheels on one
    /// side of a bogie carry less than [`WHEEL_LIFT_FRACTION`] of `static_load_n`.
    fn bogie_lift(
        &self,
        u: &DVector<f64>,
        curve: &Curve,
        t: f64,
        static_load_n: f64,
    ) -> Option<VehicleError> {
        let (c, mu) = self.stage(curve, t);
        let (_, evaluated) = self.residual(u, &c, mu).ok()?;
        let load_n = |j: usize, side: Side| -> f64 {
            // `+ 0.0`: an empty sum is −0.
            evaluated[j]
                .forces
                .points
                .iter()
                .filter(|p| p.side == side)
                .map(|p| p.normal_force)
                .sum::<f64>()
                + 0.0
        };
        for bogie in 0..2 {
            for side in Side::BOTH {
                let loads_n = [load_n(2 * bogie, side), load_n(2 * bogie + 1, side)];
                if loads_n
                    .iter()
                    .all(|&q| q < WHEEL_LIFT_FRACTION * static_load_n)
                {
                    return Some(VehicleError::WheelLift {
                        bogie: bogie + 1,
                        side: format!("{side:?}").to_lowercase(),
                        loads_n,
                        static_load_n,
                        curve_fraction: t.min(1.0),
                    });
                }
            }
        }
        None
    }

    /// Curve and friction at continuation parameter t ∈ [0, 2].
    fn stage(&self, curve: &Curve, t: f64) -> (Curve, f64) {
        let mu = self.vehicle.contact.mu;
        if t <= 1.0 {
            let c = Curve {
                radius_m: curve.radius_m / t.max(1e-9),
                cant_m: curve.cant_m * t,
                ..*curve
            };
            (c, mu * self.settings.friction_start)
        } else {
            (*curve, mu * self.settings.friction_start.powf(2.0 - t))
        }
    }

    /// Solves the curve.
    pub fn solve(&self, curve: &Curve) -> Result<CurvingSolution> {
        curve.validate()?;
        let mut u = DVector::zeros(N_UNKNOWNS);
        // Start with the static penetration of a wheel under its share of the weight.
        let (_, f_n) = (Curve {
            cant_m: 0.0,
            ..*curve
        })
        .specific_forces();
        let v = &self.vehicle;
        let wheel_load =
            0.5 * f_n * (v.car_body_mass_kg / 4.0 + v.bogie_mass_kg / 2.0 + v.wheelset_mass_kg);
        let rigid = self.model.geometry.rigid_contact(0.0, 0.0)?;
        let p = rigid.high[0];
        let (ca, cb) = self.model.curvatures(&p);
        let unit = crate::hertz::hertz(
            ca,
            cb,
            1.0,
            crate::hertz::contact_modulus(v.contact.young_pa, v.contact.poisson),
        )?;
        let pen = (wheel_load / unit.stiffness_constant).powf(2.0 / 3.0) / p.contact_angle.cos();
        for j in 0..4 {
            u[WS * j + 3] = -pen / SCALE[3];
        }
        let (mut t, mut dt) = (0.0f64, 0.25f64);
        let (mut iterations, mut steps) = (0, 0);
        let (c0, mu0) = self.stage(curve, 1e-9);
        let (u1, it) = self.newton(&u, &c0, mu0)?;
        u = u1;
        iterations += it;
        let start = std::time::Instant::now();
        let t_end = self.t_end();
        while t < t_end {
            if start.elapsed().as_secs_f64() > self.settings.max_solve_seconds {
                return Err(VehicleError::NoConvergence {
                    solver: format!(
                        "curving continuation (time limit max_solve_seconds = {} s)",
                        self.settings.max_solve_seconds
                    ),
                    iterations,
                    residual: format!("continuation parameter t (0–{t_end})"),
                    value: t,
                });
            }
            let tn = (t + dt).min(t_end);
            let (c, mu) = self.stage(curve, tn);
            match self.newton(&u, &c, mu) {
                Ok((un, it)) => {
                    u = un;
                    t = tn;
                    iterations += it;
                    steps += 1;
                    dt = (dt * 1.5).min(0.5);
                }
                Err(e) => {
                    dt *= 0.5;
                    if dt < self.settings.min_step {
                        return Err(self.bogie_lift(&u, curve, t, wheel_load).unwrap_or(e));
                    }
                }
            }
        }
        let (_, evaluated) = self.residual(&u, curve, v.contact.mu)?;
        let contacts: Vec<WheelsetContacts> = evaluated.into_iter().map(|e| e.forces).collect();
        let st = self.unpack(&u);
        let (_, axle_boxes) = self.assemble(&st, &contacts, curve);
        Ok(CurvingSolution {
            curve: *curve,
            state: st,
            contacts,
            axle_boxes,
            iterations,
            steps,
            mu: v.contact.mu,
            max_flange_angle_rad: self.max_flange_angle_rad,
        })
    }
}
