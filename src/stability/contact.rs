//! The linearised wheel–rail contact of one wheel: where it sits, how stiff it is, and the
//! direction of the saturated creep force.
//!
//! * Position: on the rail head the contact lies where the head's surface normal, tilted by
//!   the rail inclination β, makes the contact angle δ with the track-plane normal:
//!   −dz_r/ds = tan(δ − β) in the rail profile's frame (s toward the field side, z depth),
//!   measured from the crown; on the wheel at the given position (the curving's, or where
//!   [`ContactPlacement`] puts δ), whose slope −dz_w/ds must be tan δ within 0.5°.
//! * Normal stiffness: Hertz (Johnson, *Contact Mechanics*, §4.2) with the relative curvatures
//!   A = ½ cos δ / r (rolling direction; Meusnier: the normal section of the wheel of rolling
//!   radius r through the contact normal) and B = ½ (κ_rail + κ_wheel) laterally, the
//!   approach δ_H(N) giving the tangent stiffness k_n = dN/dδ_H = 3N / (2 δ_H). B is floored
//!   at 0.05 1/m for conformal contact (as in the vehicle crate).
//! * Normal n (unit, from rail into wheel, in the y–z plane): tilted by δ toward the wheel's
//!   flange side, i.e. toward the track centre: n = (0, −f sin δ, cos δ) with f = +1 on the
//!   high wheel (y > 0) and −1 on the low wheel.
//! * Creep force on the wheel (docs/contracts.md §3): F = s μ N t with the saturation s and
//!   t = s_lat cos α t_lat + s_lon sin α e_x, t_lat the tangent in the y–z plane with a
//!   positive y component (toward the high rail): t_lat = (0, cos δ, f sin δ).

use corrugation_vehicle::hertz::{contact_modulus, hertz};
use corrugation_vehicle::Profile;

use super::operating_point::{degrees, Sign, WheelPoint};
use super::placement::ContactPlacement;
use crate::error::ResultExt;
use crate::fe::Material;
use crate::wheelset::{Side, WheelGroup};
use crate::Error;

/// Floor on the lateral relative curvature B (1/m) for near-conformal contact.
pub const MIN_LATERAL_CURVATURE: f64 = 0.05;

/// What one wheel's contact is built from: the wheel of the operating point and its normal
/// force, given or resolved from the equilibrium (N). Reported with the keys
/// `contact_angle_deg`, `normal_force_n`, `traction_angle_deg`, `lateral_creep_sign`,
/// `longitudinal_creep_sign`, `saturation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactInput {
    /// The wheel of the operating point.
    pub wheel: WheelPoint,
    /// Its normal force N (N), > 0.
    pub normal_force_n: f64,
}

impl ContactInput {
    /// Contact angle δ (deg), for reports.
    pub fn contact_angle_deg(&self) -> f64 {
        degrees(self.wheel.contact_angle_rad)
    }

    /// Traction angle α (deg), for reports.
    pub fn traction_angle_deg(&self) -> f64 {
        degrees(self.wheel.traction_angle_rad)
    }
}

impl serde::Serialize for ContactInput {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Json {
            contact_angle_deg: f64,
            normal_force_n: f64,
            traction_angle_deg: f64,
            lateral_creep_sign: Sign,
            longitudinal_creep_sign: Sign,
            saturation: f64,
        }
        Json {
            contact_angle_deg: self.contact_angle_deg(),
            normal_force_n: self.normal_force_n,
            traction_angle_deg: self.traction_angle_deg(),
            lateral_creep_sign: self.wheel.lateral_creep,
            longitudinal_creep_sign: self.wheel.longitudinal_creep,
            saturation: self.wheel.saturation,
        }
        .serialize(s)
    }
}

/// One wheel's linearised contact.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WheelContact {
    /// Which wheel.
    #[serde(serialize_with = "crate::wheelset::serialize_side_title_case")]
    pub side: Side,
    /// The inputs.
    pub input: ContactInput,
    /// Lateral offset of the contact on the rail profile from its crown
    /// ([`ContactPlacement::rail_crown_m`]), toward the field (m).
    pub rail_offset_m: f64,
    /// Depth of the contact below the rail crown (m).
    pub rail_depth_m: f64,
    /// Lateral offset of the contact on the wheel from the tread datum, toward the field (m).
    pub wheel_offset_m: f64,
    /// Rolling radius at the contact (m).
    pub rolling_radius_m: f64,
    /// Lateral curvatures of rail and wheel at the contact (1/m, convex positive).
    pub lateral_curvatures_per_m: [f64; 2],
    /// Hertz semi-axes (m), rolling and lateral.
    pub semi_axes_m: [f64; 2],
    /// Tangent normal stiffness k_n (N/m).
    pub normal_stiffness_n_per_m: f64,
    /// Contact normal n, rail → wheel.
    pub normal: [f64; 3],
    /// Direction t of the creep force on the wheel.
    pub creep_direction: [f64; 3],
}

/// Solves g(s) = 0 on [a, b] for a g that changes sign there (bisection to 1e−10 m).
fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if (g(m) > 0.0) == (ga > 0.0) {
            a = m;
        } else {
            b = m;
        }
        if (b - a).abs() < 1e-10 {
            break;
        }
    }
    0.5 * (a + b)
}

/// First root of g, walking from `start` toward `end` in steps of 0.1 mm.
fn first_root(g: impl Fn(f64) -> f64, start: f64, end: f64) -> Option<f64> {
    let step = 1e-4 * (end - start).signum();
    let steps = ((end - start) / step).abs().floor() as usize;
    let mut previous = (start, g(start));
    for i in 1..=steps {
        let s = start + step * i as f64;
        let value = g(s);
        if value == 0.0 || (value > 0.0) != (previous.1 > 0.0) {
            return Some(bisect(&g, previous.0, s));
        }
        previous = (s, value);
    }
    None
}

/// Largest difference (deg) between a given contact angle and the wheel profile's slope at a
/// given contact position: the wheelset's roll (≈ 1 mrad at the paper's curve) and the
/// curving's contact-patch averaging stay well inside it; more means the position and the
/// angle describe different contacts (another profile).
pub const POSITION_SLOPE_TOLERANCE_DEG: f64 = 0.5;

/// Checks a wheel contact position `s` (m) against the contact angle (deg): an
/// [`Error::InvalidInput`] when it lies off the profile or where its slope is not the angle.
fn given_wheel_position(
    wheel: &Profile,
    s: f64,
    contact_angle_deg: f64,
    name: &str,
) -> crate::Result<f64> {
    if !(s.is_finite() && wheel.contains(s)) {
        let (lo, hi) = wheel.s_range();
        return Err(Error::InvalidInput(format!(
            "{name}: wheel contact position {:.1} mm lies outside the wheel profile {} ({:.1} … {:.1} mm)",
            s * 1e3,
            wheel.name(),
            lo * 1e3,
            hi * 1e3
        )));
    }
    let slope_deg = (-wheel.eval(s).1).atan().to_degrees();
    if (slope_deg - contact_angle_deg).abs() > POSITION_SLOPE_TOLERANCE_DEG {
        return Err(Error::InvalidInput(format!(
            "{name}: the wheel profile {} has a {slope_deg:.2}° slope at {:.1} mm, not the \
             {contact_angle_deg:.2}° contact angle given (another profile than the curving's?)",
            wheel.name(),
            s * 1e3
        )));
    }
    Ok(s)
}

/// One wheel's contact geometry: everything of [`WheelContact`] but the normal force and
/// the Hertz patch, which do not move the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Which wheel.
    pub side: Side,
    /// The wheel of the operating point.
    pub wheel: WheelPoint,
    /// Lateral offset of the contact on the rail profile from its crown, toward the field (m).
    pub rail_offset_m: f64,
    /// Depth of the contact below the rail crown (m).
    pub rail_depth_m: f64,
    /// Lateral offset of the contact on the wheel from the tread datum, toward the field (m).
    pub wheel_offset_m: f64,
    /// Rolling radius at the contact (m).
    pub rolling_radius_m: f64,
    /// Lateral curvatures of rail and wheel at the contact (1/m, convex positive).
    pub lateral_curvatures_per_m: [f64; 2],
    /// Contact normal n, rail → wheel.
    pub normal: [f64; 3],
    /// Direction t of the creep force on the wheel.
    pub creep_direction: [f64; 3],
}

/// Locates one wheel's contact, its wheel point at `wheel_position_m` on the wheel profile
/// (the curving's, or [`ContactPlacement::place`]'s; checked against δ), its rail point where
/// −dz_r/ds = tan(δ − β) (β = `inclination_rad`).
pub fn contact_geometry(
    side: Side,
    wheel_point: &WheelPoint,
    wheel_position_m: f64,
    placement: &ContactPlacement,
    nominal_radius_m: f64,
    inclination_rad: f64,
) -> crate::Result<ContactGeometry> {
    wheel_point.validate(side)?;
    let (wheel, rail) = (&placement.wheel, &placement.rail);
    let delta = wheel_point.contact_angle_rad;
    let delta_deg = delta.to_degrees();
    let name = side.group_name();
    let (rail_min, rail_max) = rail.s_range();
    let rail_slope_target = (delta - inclination_rad).tan();
    let rail_s = first_root(|s| -rail.eval(s).1 - rail_slope_target, rail_max, rail_min)
        .ok_or_else(|| {
            Error::InvalidInput(format!(
                "{name}: no point of the rail head has a {delta_deg:.2}° contact angle"
            ))
        })?;
    let wheel_s = given_wheel_position(wheel, wheel_position_m, delta_deg, name)?;
    let (rail_z, rail_d1, rail_d2) = rail.eval(rail_s);
    let crown = placement.rail_crown_m;
    let (wheel_z, wheel_d1, wheel_d2) = wheel.eval(wheel_s);
    let kappa_rail = rail_d2 / (1.0 + rail_d1 * rail_d1).powf(1.5);
    let kappa_wheel = -wheel_d2 / (1.0 + wheel_d1 * wheel_d1).powf(1.5);
    let (sd, cd) = delta.sin_cos();
    Ok(ContactGeometry {
        side,
        wheel: *wheel_point,
        rail_offset_m: rail_s - crown.0,
        rail_depth_m: rail_z - crown.1,
        wheel_offset_m: wheel_s,
        rolling_radius_m: nominal_radius_m + wheel_z,
        lateral_curvatures_per_m: [kappa_rail, kappa_wheel],
        normal: [0.0, -side.sign() * sd, cd],
        creep_direction: creep_direction(side, wheel_point),
    })
}

impl ContactGeometry {
    /// The linearised contact at normal force `normal_force_n` (N): the Hertz patch with
    /// A = ½ cos δ / r, B = max(½ (κ_rail + κ_wheel), [`MIN_LATERAL_CURVATURE`]) and the
    /// tangent stiffness k_n = 3N / (2 δ_H) (Johnson §4.2).
    pub fn with_normal_force(
        &self,
        normal_force_n: f64,
        material: &Material,
    ) -> crate::Result<WheelContact> {
        let name = self.side.group_name();
        if !(normal_force_n.is_finite() && normal_force_n > 0.0) {
            let fault = Error::OutOfRange {
                parameter: "normal force".into(),
                requirement: "> 0 N".into(),
                value: normal_force_n,
            };
            return Err(fault.context(name));
        }
        let a_curv = 0.5 * self.wheel.contact_angle_rad.cos() / self.rolling_radius_m;
        let [kappa_rail, kappa_wheel] = self.lateral_curvatures_per_m;
        let b_curv = (0.5 * (kappa_rail + kappa_wheel)).max(MIN_LATERAL_CURVATURE);
        let e_star = contact_modulus(material.youngs_modulus_pa, material.poisson_ratio);
        let patch = hertz(a_curv, b_curv, normal_force_n, e_star)
            .with_context(|| format!("{name}: Hertz contact"))?;
        Ok(WheelContact {
            side: self.side,
            input: ContactInput {
                wheel: self.wheel,
                normal_force_n,
            },
            rail_offset_m: self.rail_offset_m,
            rail_depth_m: self.rail_depth_m,
            wheel_offset_m: self.wheel_offset_m,
            rolling_radius_m: self.rolling_radius_m,
            lateral_curvatures_per_m: self.lateral_curvatures_per_m,
            semi_axes_m: [patch.a, patch.b],
            normal_stiffness_n_per_m: 1.5 * normal_force_n / patch.approach,
            normal: self.normal,
            creep_direction: self.creep_direction,
        })
    }
}

/// Locates and linearises one wheel's contact at normal force `normal_force_n` (N):
/// [`contact_geometry`] then [`ContactGeometry::with_normal_force`].
#[allow(clippy::too_many_arguments)]
pub fn wheel_contact(
    side: Side,
    wheel_point: &WheelPoint,
    normal_force_n: f64,
    wheel_position_m: f64,
    placement: &ContactPlacement,
    nominal_radius_m: f64,
    inclination_rad: f64,
    material: &Material,
) -> crate::Result<WheelContact> {
    contact_geometry(
        side,
        wheel_point,
        wheel_position_m,
        placement,
        nominal_radius_m,
        inclination_rad,
    )?
    .with_normal_force(normal_force_n, material)
}

/// The unit direction t of the creep force on the wheel:
/// t = s_lat cos α (0, cos δ, f sin δ) + s_lon sin α (1, 0, 0), f = ±1 for the high/low wheel.
pub fn creep_direction(side: Side, wheel: &WheelPoint) -> [f64; 3] {
    let (sd, cd) = wheel.contact_angle_rad.sin_cos();
    let alpha = wheel.traction_angle_rad;
    let lateral = [0.0, cd, side.sign() * sd];
    std::array::from_fn(|i| {
        wheel.lateral_creep.value() * alpha.cos() * lateral[i]
            + wheel.longitudinal_creep.value() * alpha.sin() * [1.0, 0.0, 0.0][i]
    })
}
