//! Contact forces on one wheelset in a given pose: elastic (Hertz) normal forces at every
//! interpenetration region (see [`ContactGeometry::penetration_regions`]), creepages from rigid-body kinematics at the real contact points,
//! and creep forces.
//!
//! Track frame: x along travel, y toward the high rail, z up; the curve (curvature κ = 1/R)
//! turns toward −y, so the track frame yaws at Ω_z = −V κ. A wheelset at lateral position y,
//! yaw ψ (nose toward the high rail positive), roll φ and spin ω = (V/r0)(1 + ε) about its axle
//! a = (−sin ψ cos φ, cos ψ cos φ, sin φ) has the angular velocity Ω = ω a − Vκ e_z and its
//! centre moves at v_C = V(1 + κ y) e_x. A contact on side σ (+1 high, −1 low) with angle δ has
//! the normal n = (0, −σ sin δ, cos δ) (from rail into wheel, tilted toward the flange) and the
//! lateral tangent t = (0, cos δ, σ sin δ); x, t, n are right-handed.
//!
//! On a yawed wheel the contact leads the axle plane: the wheel normal lies in a meridian plane
//! and the rail normal has no x component, which puts the contact at
//! X = −Y_rel ψ + σ r ψ tan δ (r rolling radius, Y_rel lateral offset from the centre). The
//! material velocity there is v = v_C + Ω × r_P and the creepages are ξ = v·e_x/V, η = v·t/V,
//! φ_spin = Ω·n/V. To first order η = −ψ/cos δ (the flange-contact lateral creepage) and
//! ξ = σ Y/R − Δr/r0 − ε: the classical results.
//!
//! **Lateral creep sign** (docs/contracts.md §3): for a yawed wheelset with ψ > 0 (leading wheelset of a
//! bogie in a curve) η < 0 on both wheels, so the creep force on each wheel, F_t = −G ab C22 η
//! (+ spin), points along +t, i.e. toward the high rail (+1), and on the rails toward the curve
//! centre. A wheelset with ψ < 0 gets −1. The sign reported is that of the computed F_t, so the
//! spin contribution is included.

use crate::creep::{creep_force, CreepForce, CreepLaw, Creepage, Patch};
use crate::error::Result;
use crate::geometry::{ContactGeometry, Side, SurfacePoint};
use crate::hertz::{hertz_from_approach, HertzPatch};
use crate::kalker::{KalkerCoefficients, KalkerTable};
use nalgebra::Vector3;

/// Smallest relative curvature used for Hertz (1/m): equivalent radius 10 m. Near-conformal
/// points (worn tread on a gauge corner) are outside Hertz theory; the floor keeps them finite.
pub const MIN_RELATIVE_CURVATURE: f64 = 0.05;

/// Contact model shared by all wheelsets.
#[derive(Debug, Clone)]
pub struct ContactModel {
    /// Placed profiles.
    pub geometry: ContactGeometry,
    kalker: KalkerTable,
    e_star: f64,
    shear: f64,
    poisson: f64,
    /// Creep law.
    pub law: CreepLaw,
    /// Whether spin enters the creep forces.
    pub spin: bool,
}

/// Pose and spin of a wheelset relative to its local track.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Lateral displacement toward the high rail (m).
    pub y: f64,
    /// Yaw, nose toward the high rail positive (rad): the angle of attack.
    pub yaw: f64,
    /// Roll, high side up (rad).
    pub roll: f64,
    /// Axle height above the rail crowns (m).
    pub centre_height: f64,
    /// Relative spin excess ε: ω = (V/r0)(1 + ε).
    pub spin_excess: f64,
}

/// One contact point with its forces.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactState {
    /// Side of the track.
    pub side: Side,
    /// Geometry at the point.
    pub point: SurfacePoint,
    /// Normal force (N).
    pub normal_force: f64,
    /// Hertz semi-axes a (rolling direction) and b (m).
    pub semi_axes: (f64, f64),
    /// Creepages.
    pub creepage: Creepage,
    /// Creep force on the wheel (contact frame).
    pub creep: CreepForce,
    /// Total contact force on the wheel in track axes (N).
    pub force: [f64; 3],
    /// Contact position relative to the wheelset centre (m).
    pub position: [f64; 3],
}

/// One elastic contact's normal part: geometry, Hertz patch and Kalker coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalPoint {
    /// Side of the track.
    pub side: Side,
    /// Geometry at the point.
    pub point: SurfacePoint,
    /// Hertz patch under the point's normal force.
    pub hertz: HertzPatch,
    /// Kalker coefficients of the patch.
    pub kalker: KalkerCoefficients,
}

/// The normal part of a wheelset's contacts for one (y, centre height, roll), high side first.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalContacts {
    /// Lateral displacement it was computed for (m).
    pub y: f64,
    /// Axle height it was computed for (m).
    pub centre_height: f64,
    /// Roll it was computed for (rad).
    pub roll: f64,
    /// Contacts with a positive normal force.
    pub points: Vec<NormalPoint>,
}

/// Resultant of all contacts of a wheelset about its centre.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelsetContacts {
    /// Contact points, high side first, then by normal force.
    pub points: Vec<ContactState>,
    /// Resultant force on the wheelset (N).
    pub force: Vector3<f64>,
    /// Resultant moment about the wheelset centre (N·m).
    pub moment: Vector3<f64>,
    /// Axle direction.
    pub axle: Vector3<f64>,
}

impl WheelsetContacts {
    /// The contact points of one wheel, largest normal force first (equal forces in their
    /// order in `points`).
    pub fn on(&self, side: Side) -> Vec<&ContactState> {
        let mut on: Vec<&ContactState> = self.points.iter().filter(|p| p.side == side).collect();
        on.sort_by(|a, b| b.normal_force.total_cmp(&a.normal_force));
        on
    }

    /// The wheel's principal contact point: the one with the largest normal force, the point
    /// the reports describe first and the stability model takes (docs/contracts.md §3).
    pub fn principal(&self, side: Side) -> Option<&ContactState> {
        self.on(side).first().copied()
    }
}

impl ContactModel {
    /// Builds the model; `young`, `poisson` are the steel's (same for wheel and rail).
    pub fn new(
        geometry: ContactGeometry,
        young: f64,
        poisson: f64,
        law: CreepLaw,
        spin: bool,
    ) -> Result<Self> {
        crate::error::positive("young", young)?;
        Ok(Self {
            geometry,
            kalker: KalkerTable::embedded()?,
            e_star: crate::hertz::contact_modulus(young, poisson),
            shear: young / (2.0 * (1.0 + poisson)),
            poisson,
            law,
            spin,
        })
    }

    /// Hertz relative curvatures (A along x, B lateral) of a surface point, floored.
    pub fn curvatures(&self, p: &SurfacePoint) -> (f64, f64) {
        let a = 0.5 * p.contact_angle.cos() / p.rolling_radius;
        let b = 0.5 * (p.wheel_curvature + p.rail_curvature);
        (a.max(MIN_RELATIVE_CURVATURE), b.max(MIN_RELATIVE_CURVATURE))
    }

    /// Normal force (N) at a gap minimum: N = C δ^{3/2}, δ = −gap·cos δ_c.
    pub fn normal_force(&self, p: &SurfacePoint) -> Result<f64> {
        let approach = -p.gap * p.contact_angle.cos();
        if approach <= 0.0 {
            return Ok(0.0);
        }
        let (a, b) = self.curvatures(p);
        crate::hertz::force_from_approach(a, b, approach, self.e_star)
    }

    /// The normal (elastic) part of the contacts of a wheelset at lateral position `y`, axle
    /// height `centre_height` and roll `roll`: interpenetration regions, Hertz patches and
    /// Kalker coefficients. It does not depend on yaw, spin or speed, so Jacobian columns in
    /// those unknowns reuse it ([`ContactModel::contacts_on`]).
    pub fn normal_contacts(&self, y: f64, centre_height: f64, roll: f64) -> Result<NormalContacts> {
        let mut points = Vec::new();
        for side in Side::BOTH {
            let regions = self
                .geometry
                .penetration_regions(side, y, centre_height, roll)?;
            for p in regions {
                let (a_c, b_c) = self.curvatures(&p);
                let approach = -p.gap * p.contact_angle.cos();
                let Some(h) = hertz_from_approach(a_c, b_c, approach, self.e_star)? else {
                    continue;
                };
                if h.normal_force <= 0.0 {
                    continue;
                }
                let kalker = self.kalker.coefficients(h.a, h.b, self.poisson)?;
                points.push(NormalPoint {
                    side,
                    point: p,
                    hertz: h,
                    kalker,
                });
            }
        }
        Ok(NormalContacts {
            y,
            centre_height,
            roll,
            points,
        })
    }

    /// Contact forces for `pose` at speed `speed` (m/s) on curvature `kappa` (1/m) with
    /// friction `mu`.
    pub fn contacts(
        &self,
        pose: &Pose,
        speed: f64,
        kappa: f64,
        mu: f64,
    ) -> Result<WheelsetContacts> {
        let normal = self.normal_contacts(pose.y, pose.centre_height, pose.roll)?;
        self.forces(&normal, pose, speed, kappa, mu)
    }

    /// [`ContactModel::contacts`] from the normal part `normal`, which must have been computed
    /// for the pose's y, centre height and roll (checked; a mismatch recomputes it).
    pub fn contacts_on(
        &self,
        normal: &NormalContacts,
        pose: &Pose,
        speed: f64,
        kappa: f64,
        mu: f64,
    ) -> Result<WheelsetContacts> {
        if normal.y != pose.y
            || normal.centre_height != pose.centre_height
            || normal.roll != pose.roll
        {
            return self.contacts(pose, speed, kappa, mu);
        }
        self.forces(normal, pose, speed, kappa, mu)
    }

    /// Kinematics and creep forces on top of the normal part.
    fn forces(
        &self,
        normal: &NormalContacts,
        pose: &Pose,
        speed: f64,
        kappa: f64,
        mu: f64,
    ) -> Result<WheelsetContacts> {
        let v = speed.max(1e-3);
        let r0 = self.geometry.nominal_radius();
        let (sp, cp) = pose.yaw.sin_cos();
        let (sr, cr) = pose.roll.sin_cos();
        let axle = Vector3::new(-sp * cr, cp * cr, sr);
        let omega = axle * (v / r0 * (1.0 + pose.spin_excess)) - Vector3::new(0.0, 0.0, v * kappa);
        let v_c = Vector3::new(v * (1.0 + kappa * pose.y), 0.0, 0.0);
        let mut points = Vec::with_capacity(normal.points.len());
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for np in &normal.points {
            let (side, p, h) = (np.side, np.point, np.hertz);
            let sg = side.sign();
            let n_force = h.normal_force;
            let (sd, cd) = p.contact_angle.sin_cos();
            let n = Vector3::new(0.0, -sg * sd, cd);
            let t = Vector3::new(0.0, cd, sg * sd);
            let y_rel = sg * p.lateral - pose.y;
            let z_rel = p.height - pose.centre_height;
            let x_rel =
                -y_rel * pose.yaw + sg * p.rolling_radius * pose.yaw * p.contact_angle.tan();
            let r_p = Vector3::new(x_rel, y_rel, z_rel);
            let vel = v_c + omega.cross(&r_p);
            let creepage = Creepage {
                longitudinal: vel.x / v,
                lateral: vel.dot(&t) / v,
                spin: omega.dot(&n) / v,
            };
            let law_creep = Creepage {
                spin: if self.spin { creepage.spin } else { 0.0 },
                ..creepage
            };
            let patch = Patch {
                a: h.a,
                b: h.b,
                normal_force: n_force,
                mu,
                shear_modulus: self.shear,
                kalker: np.kalker,
            };
            let creep = creep_force(self.law, &patch, &law_creep)?;
            let f = n * n_force + Vector3::new(creep.fx, 0.0, 0.0) + t * creep.fy;
            force += f;
            moment += r_p.cross(&f);
            points.push(ContactState {
                side,
                point: p,
                normal_force: n_force,
                semi_axes: (h.a, h.b),
                creepage,
                creep,
                force: [f.x, f.y, f.z],
                position: [r_p.x, r_p.y, r_p.z],
            });
        }
        Ok(WheelsetContacts {
            points,
            force,
            moment,
            axle,
        })
    }
}
