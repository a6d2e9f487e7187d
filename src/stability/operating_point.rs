//! The operating point of the leading wheelset, in SI: per wheel the contact angle δ (rad),
//! the creep direction (traction angle α in rad and a [`Sign`] for the lateral and the
//! longitudinal direction), the saturation, the normal force ([`NormalForce`]) and where the
//! contact sits on the wheel; the vehicle speed (m/s) and the friction coefficient μ of the
//! stability model. Degrees appear only at the edges: the CLI flags, the FMU inputs and the
//! report JSON (whose keys, `contact_angle_deg` …, stay those of docs/contracts.md §7).
//!
//! Every source (the curving solution, the CLI flags, a sweep point, the FMU inputs) builds the
//! point through its own constructor, and every one of them ends in
//! [`OperatingPoint::validate`], the one place that checks the values against the bounds of
//! [`super::parameters`].

use serde::{Deserialize, Serialize};

use super::config::SuspensionForces;
use super::parameters::{
    CONTACT_ANGLE_MAX_DEG, SATURATION, TRACTION_ANGLE_MAX_DEG, WHEEL_POSITION_MAX_M,
};
use crate::wheelset::{Side, WheelGroup};
use crate::Error;

/// Standard gravity (m/s²).
pub const GRAVITY_M_S2: f64 = 9.80665;

/// An angle (rad) in degrees for a report or an FMU input, chosen among the values within two
/// ulps of `rad.to_degrees()` that map back to `rad` exactly (`to_radians`): the shortest if it
/// has at most 15 significant digits (a point given as 30° reports 30, not
/// 29.999999999999996), else `rad.to_degrees()` itself (a full-precision angle, such as the
/// curving's, keeps its digits). Either way the degrees handed on give the same radians again.
/// Degrees appear only at the edges.
pub fn degrees(rad: f64) -> f64 {
    let d = rad.to_degrees();
    let (mut up, mut down) = (d, d);
    let mut candidates = vec![d];
    for _ in 0..2 {
        up = up.next_up();
        down = down.next_down();
        candidates.extend([up, down]);
    }
    candidates.retain(|x| x.to_radians() == rad);
    let Some(shortest) = candidates
        .iter()
        .copied()
        .min_by_key(|x| x.to_string().len())
    else {
        return d;
    };
    let digits = |x: f64| {
        format!("{:e}", x.abs())
            .split('e')
            .next()
            .map_or(0, |m| m.chars().filter(char::is_ascii_digit).count())
    };
    if digits(shortest) <= 15 || !candidates.contains(&d) {
        shortest
    } else {
        d
    }
}

/// The sign of a creep-force component on the wheel (docs/contracts.md §3): lateral +1 toward the
/// high rail, longitudinal +1 along the direction of travel. Written ±1.0 in reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Sign {
    /// +1.
    Plus,
    /// −1.
    Minus,
}

impl Sign {
    /// +1.0 or −1.0.
    pub fn value(self) -> f64 {
        match self {
            Sign::Plus => 1.0,
            Sign::Minus => -1.0,
        }
    }

    /// The sign of `v` (0 counts as +1), for a creep-force component.
    pub fn of(v: f64) -> Sign {
        if v >= 0.0 {
            Sign::Plus
        } else {
            Sign::Minus
        }
    }

    /// A sign given as a number: exactly +1 or −1, else an [`Error::OutOfRange`] naming `what`.
    pub fn from_unit(v: f64, what: &str) -> crate::Result<Sign> {
        if v == 1.0 {
            Ok(Sign::Plus)
        } else if v == -1.0 {
            Ok(Sign::Minus)
        } else {
            Err(Error::OutOfRange {
                parameter: what.into(),
                requirement: "+1 or -1".into(),
                value: v,
            })
        }
    }
}

impl Serialize for Sign {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(self.value())
    }
}

impl<'de> Deserialize<'de> for Sign {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Sign, D::Error> {
        let v = f64::deserialize(d)?;
        Sign::from_unit(v, "a creep sign").map_err(serde::de::Error::custom)
    }
}

/// A wheel's normal force: given (N), or from the wheelset's equilibrium under the suspension
/// forces ([`equilibrium_normal_forces`]). Written as a number or `null` in reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalForce {
    /// Given (N, > 0).
    Given(f64),
    /// From the wheelset's equilibrium.
    Equilibrium,
}

impl NormalForce {
    /// `Given(n)` for `Some(n)`, `Equilibrium` for `None`.
    pub fn from_option(n: Option<f64>) -> NormalForce {
        n.map_or(NormalForce::Equilibrium, NormalForce::Given)
    }

    /// The given force (N), if any.
    pub fn given(self) -> Option<f64> {
        match self {
            NormalForce::Given(n) => Some(n),
            NormalForce::Equilibrium => None,
        }
    }
}

impl Serialize for NormalForce {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.given().serialize(s)
    }
}

impl<'de> Deserialize<'de> for NormalForce {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<NormalForce, D::Error> {
        Ok(NormalForce::from_option(Option::<f64>::deserialize(d)?))
    }
}

/// One wheel of the operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelPoint {
    /// Contact angle δ (rad), toward the wheel's flange side.
    pub contact_angle_rad: f64,
    /// Traction angle α (rad): 0 lateral … π/2 longitudinal creep force.
    pub traction_angle_rad: f64,
    /// Sign of the lateral creep force on the wheel (+ toward the high rail).
    pub lateral_creep: Sign,
    /// Sign of the longitudinal creep force on the wheel (+ along +x, the direction of travel).
    pub longitudinal_creep: Sign,
    /// Saturation |F|/(μN) (1 = saturated).
    pub saturation: f64,
    /// The normal force.
    pub normal_force: NormalForce,
    /// Where the contact sits on the wheel profile (m from the tread datum, toward the field
    /// side), as the curving found it; `None` places it where one lateral displacement of the
    /// wheelset gives both contact angles ([`super::placement::ContactPlacement::place`]).
    pub wheel_position_m: Option<f64>,
}

/// The report form of a [`WheelPoint`] (docs/contracts.md §7 keys, angles in degrees).
#[derive(Serialize, Deserialize)]
struct WheelPointJson {
    contact_angle_deg: f64,
    traction_angle_deg: f64,
    lateral_creep_sign: Sign,
    longitudinal_creep_sign: Sign,
    saturation: f64,
    normal_force_n: NormalForce,
    #[serde(default)]
    wheel_position_m: Option<f64>,
}

impl Serialize for WheelPoint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        WheelPointJson {
            contact_angle_deg: degrees(self.contact_angle_rad),
            traction_angle_deg: degrees(self.traction_angle_rad),
            lateral_creep_sign: self.lateral_creep,
            longitudinal_creep_sign: self.longitudinal_creep,
            saturation: self.saturation,
            normal_force_n: self.normal_force,
            wheel_position_m: self.wheel_position_m,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for WheelPoint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<WheelPoint, D::Error> {
        let j = WheelPointJson::deserialize(d)?;
        Ok(WheelPoint {
            contact_angle_rad: j.contact_angle_deg.to_radians(),
            traction_angle_rad: j.traction_angle_deg.to_radians(),
            lateral_creep: j.lateral_creep_sign,
            longitudinal_creep: j.longitudinal_creep_sign,
            saturation: j.saturation,
            normal_force: j.normal_force_n,
            wheel_position_m: j.wheel_position_m,
        })
    }
}

impl WheelPoint {
    /// A wheel from the units of the edges (CLI flags, sweep values, FMU inputs): angles in
    /// degrees, creep signs as ±1, the normal force (N) or `None` for the equilibrium, the
    /// contact position on the wheel (m) or `None`; `side` names the wheel in errors. The
    /// values are checked with the whole point ([`OperatingPoint::validate`]).
    pub fn from_degrees(
        side: Side,
        contact_angle_deg: f64,
        traction_angle_deg: f64,
        creep_signs: [f64; 2],
        saturation: f64,
        normal_force_n: Option<f64>,
        wheel_position_m: Option<f64>,
    ) -> crate::Result<WheelPoint> {
        let name = side.group_name();
        Ok(WheelPoint {
            contact_angle_rad: contact_angle_deg.to_radians(),
            traction_angle_rad: traction_angle_deg.to_radians(),
            lateral_creep: Sign::from_unit(creep_signs[0], &format!("{name}: lateral creep sign"))?,
            longitudinal_creep: Sign::from_unit(
                creep_signs[1],
                &format!("{name}: longitudinal creep sign"),
            )?,
            saturation,
            normal_force: NormalForce::from_option(normal_force_n),
            wheel_position_m,
        })
    }

    /// Contact angle δ (deg), the report form ([`degrees`]).
    pub fn contact_angle_deg(&self) -> f64 {
        degrees(self.contact_angle_rad)
    }

    /// Traction angle α (deg), the report form ([`degrees`]).
    pub fn traction_angle_deg(&self) -> f64 {
        degrees(self.traction_angle_rad)
    }

    /// A wheel at contact angle `contact_angle_rad` with lateral saturated creep (α = 0,
    /// both signs +), the normal force from equilibrium and the contact placed from δ.
    pub fn lateral_saturated(contact_angle_rad: f64) -> WheelPoint {
        WheelPoint {
            contact_angle_rad,
            traction_angle_rad: 0.0,
            lateral_creep: Sign::Plus,
            longitudinal_creep: Sign::Plus,
            saturation: 1.0,
            normal_force: NormalForce::Equilibrium,
            wheel_position_m: None,
        }
    }

    /// Checks the ranges of the parameter table, naming the wheel and the bad value.
    ///
    /// Errors: the first bad value ([`Error::OutOfRange`] for the normal force,
    /// [`Error::InvalidInput`] for the others) with the wheel's name as its context.
    pub fn validate(&self, side: Side) -> crate::Result<()> {
        let name = side.group_name();
        let deg = degrees;
        let checks = [
            (
                self.contact_angle_rad.is_finite()
                    && (0.0..=CONTACT_ANGLE_MAX_DEG.to_radians()).contains(&self.contact_angle_rad),
                Error::InvalidInput(format!(
                    "contact angle must lie in 0–{CONTACT_ANGLE_MAX_DEG}°, got {}",
                    deg(self.contact_angle_rad)
                )),
            ),
            (
                self.traction_angle_rad.is_finite()
                    && (0.0..=TRACTION_ANGLE_MAX_DEG.to_radians())
                        .contains(&self.traction_angle_rad),
                Error::InvalidInput(format!(
                    "traction angle must lie in 0–{TRACTION_ANGLE_MAX_DEG}°, got {}",
                    deg(self.traction_angle_rad)
                )),
            ),
            (
                SATURATION.contains(self.saturation),
                Error::InvalidInput(format!(
                    "saturation {}, got {}",
                    SATURATION.describe(),
                    self.saturation
                )),
            ),
            (
                match self.normal_force {
                    NormalForce::Given(n) => n.is_finite() && n > 0.0,
                    NormalForce::Equilibrium => true,
                },
                Error::OutOfRange {
                    parameter: "normal force".into(),
                    requirement: "> 0 N".into(),
                    value: self.normal_force.given().unwrap_or(f64::NAN),
                },
            ),
            (
                self.wheel_position_m
                    .is_none_or(|s| s.is_finite() && s.abs() <= WHEEL_POSITION_MAX_M),
                Error::InvalidInput(format!(
                    "wheel contact position must lie within ±{} mm, got {} mm",
                    WHEEL_POSITION_MAX_M * 1e3,
                    self.wheel_position_m.unwrap_or(f64::NAN) * 1e3
                )),
            ),
        ];
        match checks.into_iter().find(|(ok, _)| !ok) {
            Some((_, what)) => Err(what.context(name)),
            None => Ok(()),
        }
    }
}

/// The operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    /// The high wheel.
    pub high: WheelPoint,
    /// The low wheel.
    pub low: WheelPoint,
    /// Vehicle speed (m/s), for the corrugation wavelength v/f.
    pub speed_mps: f64,
    /// Friction coefficient μ of the stability model (the friction coupling s μ N and the
    /// equilibrium's creep forces); written in the report's `config.mu`, not here.
    #[serde(skip, default = "default_mu")]
    pub mu: f64,
}

fn default_mu() -> f64 {
    super::config::StabilityConfig::default().mu
}

impl OperatingPoint {
    /// The paper's Fig. 4 point: δ 37.02° (high) and 1.53° (low), lateral saturated creep
    /// (α = 0), at 70 km/h; both lateral creep forces on the wheels toward the high rail,
    /// the direction the curving kinematics give for a leading wheelset with a positive angle
    /// of attack (docs/vehicle.md); normal forces from equilibrium; μ of the default
    /// configuration.
    pub fn paper_fig4() -> OperatingPoint {
        OperatingPoint {
            high: WheelPoint::lateral_saturated(37.02_f64.to_radians()),
            low: WheelPoint::lateral_saturated(1.53_f64.to_radians()),
            speed_mps: 70.0 / 3.6,
            mu: default_mu(),
        }
    }

    /// The wheel on `side`.
    pub fn wheel(&self, side: Side) -> &WheelPoint {
        match side {
            Side::High => &self.high,
            Side::Low => &self.low,
        }
    }

    /// Both wheels, [high, low].
    pub fn wheels(&self) -> [&WheelPoint; 2] {
        [&self.high, &self.low]
    }

    /// Checks the whole point against the parameter table's bounds, naming the bad value:
    /// the one validation every source of an operating point ends in.
    ///
    /// Errors: [`Error::OutOfRange`] for the speed or μ, a wheel's error
    /// ([`WheelPoint::validate`]), [`Error::InvalidInput`] for one normal force without the other.
    pub fn validate(&self) -> crate::Result<()> {
        if !(self.speed_mps.is_finite() && self.speed_mps >= 0.0) {
            return Err(Error::OutOfRange {
                parameter: "speed".into(),
                requirement: "finite and ≥ 0 m/s".into(),
                value: self.speed_mps,
            });
        }
        if !(self.mu.is_finite() && self.mu >= 0.0) {
            return Err(Error::OutOfRange {
                parameter: "mu".into(),
                requirement: "finite and ≥ 0".into(),
                value: self.mu,
            });
        }
        self.high.validate(Side::High)?;
        self.low.validate(Side::Low)?;
        match (self.high.normal_force, self.low.normal_force) {
            (NormalForce::Given(_), NormalForce::Equilibrium)
            | (NormalForce::Equilibrium, NormalForce::Given(_)) => Err(Error::InvalidInput(
                "give both normal forces (normal-force-high-n and normal-force-low-n) or \
                 neither (both from the wheelset's equilibrium), not one"
                    .into(),
            )),
            _ => Ok(()),
        }
    }

    /// This point at friction coefficient `mu`.
    pub fn with_mu(self, mu: f64) -> OperatingPoint {
        OperatingPoint { mu, ..self }
    }

    /// This point, validated.
    pub fn validated(self) -> crate::Result<OperatingPoint> {
        self.validate()?;
        Ok(self)
    }

    /// Sets the traction angles by the one override rule of the CLI and the sweep: a
    /// both-wheel angle (rad) first, then a wheel's own angle over it.
    pub fn set_traction_angles(
        &mut self,
        both_rad: Option<f64>,
        high_rad: Option<f64>,
        low_rad: Option<f64>,
    ) {
        for (wheel, own) in [(&mut self.high, high_rad), (&mut self.low, low_rad)] {
            if let Some(alpha) = own.or(both_rad) {
                wheel.traction_angle_rad = alpha;
            }
        }
    }
}

/// One contact for the equilibrium: its (y, z) position relative to the axle centre (m), its
/// normal n, its creep direction t and its saturation s.
#[derive(Debug, Clone, Copy)]
pub struct ContactLever {
    /// (y, z) of the contact point relative to the axle centre (m).
    pub position_m: [f64; 2],
    /// Contact normal n (rail → wheel).
    pub normal: [f64; 3],
    /// Creep-force direction t on the wheel.
    pub creep_direction: [f64; 3],
    /// Saturation s.
    pub saturation: f64,
}

/// Normal forces (N_high, N_low) from the vertical force and roll-moment equilibrium of the
/// wheelset (mass `wheelset_mass_kg`) under the suspension forces, with the saturated creep
/// forces s μ N t included (Cui, Chen et al., §2: the suspension forces are held constant).
/// Contact j at lateral position y_j (m) and height z_j (m, relative to the axle centre)
/// carries N_j (n_j + s_j μ t_j); the axle boxes at ±b carry the suspension forces downward.
/// Solves  Σ_j N_j g_jz = F_vh + F_vl + m g  and
///         Σ_j N_j (y_j g_jz − z_j g_jy) = b (F_vh − F_vl) (roll moment about x),
/// with g_j = n_j + s_j μ t_j. The lateral balance is not imposed (the flange force adjusts it
/// in the vehicle); its residual is returned as the third value.
pub fn equilibrium_normal_forces(
    contacts: [ContactLever; 2],
    mu: f64,
    suspension: &SuspensionForces,
    wheelset_mass_kg: f64,
) -> crate::Result<(f64, f64, f64)> {
    let g: Vec<[f64; 3]> = contacts
        .iter()
        .map(|c| std::array::from_fn(|i| c.normal[i] + c.saturation * mu * c.creep_direction[i]))
        .collect();
    let vertical =
        suspension.vertical_high_n + suspension.vertical_low_n + wheelset_mass_kg * GRAVITY_M_S2;
    let moment =
        suspension.axle_box_half_span_m * (suspension.vertical_high_n - suspension.vertical_low_n);
    let row_moment =
        |j: usize| contacts[j].position_m[0] * g[j][2] - contacts[j].position_m[1] * g[j][1];
    let (a11, a12, a21, a22) = (g[0][2], g[1][2], row_moment(0), row_moment(1));
    let det = a11 * a22 - a12 * a21;
    if det.abs() < 1e-9 * (a11.abs() + a12.abs()) * (a21.abs() + a22.abs()) {
        return Err(Error::Solver(
            "the wheelset equilibrium is singular for these contact angles".into(),
        ));
    }
    let n_high = (vertical * a22 - a12 * moment) / det;
    let n_low = (a11 * moment - a21 * vertical) / det;
    if !(n_high > 0.0 && n_low > 0.0) {
        return Err(Error::Solver(format!(
            "the wheelset equilibrium gives non-positive normal forces ({n_high:.0} N, \
             {n_low:.0} N): give them explicitly"
        )));
    }
    let lateral =
        n_high * g[0][1] + n_low * g[1][1] + suspension.lateral_high_n + suspension.lateral_low_n;
    Ok((n_high, n_low, lateral))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_give_back_the_decimal_input_and_the_same_radians() {
        for i in 0..=9000 {
            let deg = f64::from(i) / 100.0;
            let rad = deg.to_radians();
            assert_eq!(degrees(rad), deg, "{deg}");
            assert_eq!(degrees(rad).to_radians(), rad);
        }
        // 30° is one of the angles whose plain round trip is off by one ulp.
        assert_ne!(30.0_f64.to_radians().to_degrees(), 30.0);
        // A full-precision angle (the curving's α) keeps its digits.
        let alpha = 28.991673525489613_f64;
        assert_eq!(degrees(alpha.to_radians()), alpha);
        assert!(degrees(f64::NAN).is_nan());
    }

    #[test]
    fn signs_are_plus_or_minus_one_only() {
        assert_eq!(Sign::from_unit(1.0, "s").unwrap(), Sign::Plus);
        assert_eq!(Sign::from_unit(-1.0, "s").unwrap(), Sign::Minus);
        for bad in [0.0, 0.5, 2.0, f64::NAN] {
            let e = Sign::from_unit(bad, "lateral creep sign").unwrap_err();
            assert!(
                matches!(&e, Error::OutOfRange { parameter, value, .. }
                    if parameter == "lateral creep sign" && value.to_bits() == bad.to_bits()),
                "{e:?}"
            );
            assert!(e
                .to_string()
                .contains("lateral creep sign must be +1 or -1"));
        }
        assert_eq!(Sign::of(-0.1), Sign::Minus);
        assert_eq!(Sign::of(0.0).value(), 1.0);
    }

    #[test]
    fn validation_names_the_wheel_and_the_value() {
        let fig4 = OperatingPoint::paper_fig4();
        fig4.validate().unwrap();
        let mut op = fig4;
        op.low.contact_angle_rad = 80.0_f64.to_radians();
        let message = |op: &OperatingPoint| op.validate().unwrap_err().to_string();
        let e = message(&op);
        assert!(e.contains("low") && e.contains("0–75°, got 80"), "{e}");
        let mut op = fig4;
        op.high.saturation = 1.5;
        assert!(message(&op).contains("saturation"));
        let mut op = fig4;
        op.high.normal_force = NormalForce::Given(90e3);
        let e = message(&op);
        assert!(
            e.contains("both normal forces") && e.contains("or neither"),
            "{e}"
        );
        op.low.normal_force = NormalForce::Given(-1.0);
        assert!(message(&op).contains("> 0 N"));
        let mut op = fig4;
        op.mu = f64::NAN;
        assert!(message(&op).contains("mu"));
        let mut op = fig4;
        op.high.wheel_position_m = Some(0.5);
        assert!(message(&op).contains("wheel contact position"));
    }

    #[test]
    fn a_wheels_own_traction_angle_overrides_the_both_wheel_one() {
        let mut op = OperatingPoint::paper_fig4();
        op.set_traction_angles(Some(0.5), None, Some(0.2));
        assert_eq!(
            (op.high.traction_angle_rad, op.low.traction_angle_rad),
            (0.5, 0.2)
        );
        op.set_traction_angles(None, Some(0.1), None);
        assert_eq!(
            (op.high.traction_angle_rad, op.low.traction_angle_rad),
            (0.1, 0.2)
        );
    }

    #[test]
    fn the_report_form_keeps_the_design_keys_in_degrees() {
        let op = OperatingPoint::paper_fig4();
        let json = serde_json::to_value(op).unwrap();
        assert_eq!(json["high"]["contact_angle_deg"], 37.02);
        assert_eq!(json["low"]["lateral_creep_sign"], 1.0);
        assert!(json["low"]["normal_force_n"].is_null());
        assert!(json.get("mu").is_none());
        let back: OperatingPoint = serde_json::from_value(json).unwrap();
        assert_eq!(back.high, op.high);
    }
}
