//! The VehicleCurving FMU's variable table, written once: the modelDescription.xml, the
//! documentation, docs/fmu.md's table and the GUID are generated from it
//! (`corrugation_fmi2::describe`), and [`crate::model`] reads and writes the values by it.
//!
//! Names are a contract (docs/contracts.md §6): the leading wheelset's outputs carry exactly the
//! names of the WheelsetTrackStability FMU's inputs, so that an SSP system connects them by
//! name; every wheelset k = 1…4 (leading first) is also given as `wheelset[k].…`.
//!
//! One exception to "the stability FMU's input names": `speed` is this FMU's *input* (the
//! curve's speed), and FMI 2.0 names are unique, so the stability FMU's `speed` is not an
//! output here — a system feeds the same speed to both (it is the curve's speed unchanged).

use std::sync::OnceLock;

use corrugation::stability::operating_point::degrees;
use corrugation::stability::WheelPoint;
use corrugation_fmi2::table::{BaseType, Bounds, Causality, Start, Variability};
use corrugation_vehicle::vehicle::{Curve, Vehicle};

/// A row of this FMU's table.
pub type Variable = corrugation_fmi2::Variable<Binding>;

/// Number of wheelsets of the vehicle (leading first).
pub const N_WHEELSETS: usize = 4;

/// The built-in vehicle's name for the `vehicle` parameter: the paper's A-type metro car
/// (`Vehicle::default()`).
pub const BUILTIN_VEHICLE: &str = "paper";

/// One wheelset's quantities as the outputs carry them (from the curving report).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetPoint {
    /// The high (outer) wheel's stability input (the mapping of `corrugation run`).
    pub high: WheelPoint,
    /// The low (inner) wheel's stability input.
    pub low: WheelPoint,
    /// Y/Q of the high and the low wheel (the curving report's).
    pub y_over_q: [f64; 2],
    /// Lateral displacement of the wheelset relative to the track (m, toward the high rail).
    pub lateral_displacement_m: f64,
    /// Angle of attack (yaw relative to the track) (rad).
    pub angle_of_attack_rad: f64,
}

/// What a variable is connected to.
#[derive(Debug, Clone, Copy)]
pub enum Binding {
    /// `vehicle` (String): the built-in car or a vehicle TOML file.
    Vehicle,
    /// `mu` (Real): the wheel–rail friction coefficient of the curving.
    Mu,
    /// `gauge` (Real, m): the track gauge on the curve.
    Gauge,
    /// An input: a field of the curve.
    Curve(fn(&mut Curve) -> &mut f64),
    /// A Real output of wheelset `k` (0 = leading).
    Real {
        /// Wheelset index, 0-based, leading first.
        k: usize,
        /// The value in the wheelset's point.
        get: fn(&WheelsetPoint) -> f64,
    },
    /// The Integer output `contactPositionsGiven` of wheelset `k`: 1 when the curving gives
    /// both wheels' contact points (always, for a solved curve), else 0.
    PositionsGiven {
        /// Wheelset index.
        k: usize,
    },
}

/// The table, built once per process.
pub fn variables() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build_table)
}

/// The row named `name`.
pub fn variable_by_name(name: &str) -> Option<&'static Variable> {
    variables().iter().find(|v| v.name == name)
}

/// The start curve of the inputs: the paper's (R 300 m, 0.1 m cant, 70 km/h, 1.44 m gauge).
pub fn start_curve() -> Curve {
    Curve::paper()
}

struct Rows(Vec<Variable>);

impl Rows {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: &str,
        base: BaseType,
        causality: Causality,
        variability: Variability,
        unit: Option<&'static str>,
        bounds: Bounds,
        start: Option<Start>,
        binding: Binding,
        description: &str,
    ) {
        self.0.push(Variable {
            vr: self.0.len() as u32,
            name: name.to_string(),
            base,
            causality,
            variability,
            unit,
            bounds,
            start,
            binding,
            description: description.to_string(),
        });
    }

    fn input(
        &mut self,
        name: &str,
        unit: &'static str,
        bounds: Bounds,
        field: fn(&mut Curve) -> &mut f64,
        description: &str,
    ) {
        let start = *field(&mut start_curve());
        self.push(
            name,
            BaseType::Real,
            Causality::Input,
            Variability::Continuous,
            Some(unit),
            bounds,
            Some(Start::Real(start)),
            Binding::Curve(field),
            description,
        );
    }

    fn real(
        &mut self,
        name: &str,
        unit: Option<&'static str>,
        k: usize,
        get: fn(&WheelsetPoint) -> f64,
        description: &str,
    ) {
        self.push(
            name,
            BaseType::Real,
            Causality::Output,
            Variability::Continuous,
            unit,
            Bounds::Finite,
            None,
            Binding::Real { k, get },
            description,
        );
    }

    /// The outputs of wheelset `k` with names `prefix` + the stability FMU's input names.
    #[rustfmt::skip]
    fn wheelset(&mut self, k: usize, prefix: &str, which: &str) {
        let n = |name: &str| format!("{prefix}{name}");
        let d = |text: &str| format!("{which}: {text}");
        self.real(&n("normalForceHigh"), Some("N"), k, |p| p.high.normal_force.given().unwrap_or(0.0), &d("normal force on the high (outer) wheel, its principal contact (the largest normal force)"));
        self.real(&n("normalForceLow"), Some("N"), k, |p| p.low.normal_force.given().unwrap_or(0.0), &d("normal force on the low (inner) wheel, its principal contact"));
        self.real(&n("contactAngleHigh"), Some("deg"), k, |p| degrees(p.high.contact_angle_rad), &d("contact angle δ of the high wheel's principal contact"));
        self.real(&n("contactAngleLow"), Some("deg"), k, |p| degrees(p.low.contact_angle_rad), &d("contact angle δ of the low wheel's principal contact"));
        self.real(&n("tractionAngleHigh"), Some("deg"), k, |p| degrees(p.high.traction_angle_rad), &d("traction angle α = atan2(|Fx|, |Fy|) of the high wheel's creep force (0 lateral, 90 longitudinal)"));
        self.real(&n("tractionAngleLow"), Some("deg"), k, |p| degrees(p.low.traction_angle_rad), &d("traction angle α of the low wheel's creep force"));
        self.real(&n("lateralCreepSignHigh"), None, k, |p| p.high.lateral_creep.value(), &d("sign of the high wheel's lateral creep force (+1 toward the high rail)"));
        self.real(&n("lateralCreepSignLow"), None, k, |p| p.low.lateral_creep.value(), &d("sign of the low wheel's lateral creep force (+1 toward the high rail)"));
        self.real(&n("longitudinalCreepSignHigh"), None, k, |p| p.high.longitudinal_creep.value(), &d("sign of the high wheel's longitudinal creep force (+1 along the direction of travel)"));
        self.real(&n("longitudinalCreepSignLow"), None, k, |p| p.low.longitudinal_creep.value(), &d("sign of the low wheel's longitudinal creep force (+1 along the direction of travel)"));
        self.real(&n("saturationHigh"), None, k, |p| p.high.saturation, &d("creep saturation |F|/(μN) of the high wheel, clamped into [0, 1]"));
        self.real(&n("saturationLow"), None, k, |p| p.low.saturation, &d("creep saturation |F|/(μN) of the low wheel, clamped into [0, 1]"));
        self.push(&n("contactPositionsGiven"), BaseType::Integer, Causality::Output, Variability::Discrete, None, Bounds::Finite,
                  None, Binding::PositionsGiven { k }, &d("1: wheelPositionHigh/Low hold the curving's contact points (for the stability FMU's input of that name)"));
        self.real(&n("wheelPositionHigh"), Some("m"), k, |p| p.high.wheel_position_m.unwrap_or(0.0), &d("the high wheel's principal contact on its profile, from the tread datum toward the field side"));
        self.real(&n("wheelPositionLow"), Some("m"), k, |p| p.low.wheel_position_m.unwrap_or(0.0), &d("the low wheel's principal contact on its profile, from the tread datum toward the field side"));
        self.real(&n("lateralDisplacement"), Some("m"), k, |p| p.lateral_displacement_m, &d("lateral displacement of the wheelset relative to the track centre line (+ toward the high rail)"));
        self.real(&n("angleOfAttack"), Some("rad"), k, |p| p.angle_of_attack_rad, &d("angle of attack: the wheelset's yaw relative to the track radial direction"));
        self.real(&n("yOverQHigh"), None, k, |p| p.y_over_q[0], &d("derailment quotient Y/Q of the high wheel (all its contact points; Y toward the rail's field side, Q downward, track axes)"));
        self.real(&n("yOverQLow"), None, k, |p| p.y_over_q[1], &d("derailment quotient Y/Q of the low wheel"));
    }
}

#[rustfmt::skip]
fn build_table() -> Vec<Variable> {
    use Bounds::*;
    let mut t = Rows(Vec::new());
    let vehicle = Vehicle::default();
    t.push("vehicle", BaseType::String, Causality::Parameter, Variability::Fixed, None, Finite,
           Some(Start::String(BUILTIN_VEHICLE.into())), Binding::Vehicle,
           "The vehicle: paper (built in: the paper's A-type metro car) or a vehicle TOML file (any key overrides the built-in car, docs/vehicle.md); a relative path is looked up in the FMU's resources directory, then in the working directory");
    t.push("mu", BaseType::Real, Causality::Parameter, Variability::Fixed, None, NonNegative,
           Some(Start::Real(vehicle.contact.mu)), Binding::Mu,
           "Wheel–rail friction coefficient of the curving; set through fmi2Set* it overrides the vehicle's, else the vehicle's applies (read back after initialisation)");
    t.push("gauge", BaseType::Real, Causality::Parameter, Variability::Fixed, Some("m"), Closed(1.3, 1.6),
           Some(Start::Real(start_curve().gauge_m)), Binding::Gauge,
           "Track gauge on the curve, widening included");
    t.input("radius", "m", Positive, |c| &mut c.radius_m, "Curve radius R (the curve turns toward the low rail)");
    t.input("cant", "m", Closed(-0.2, 0.2), |c| &mut c.cant_m, "Cant (superelevation) of the high rail over a 1.5 m base");
    t.input("speed", "m/s", Closed(0.0, 150.0), |c| &mut c.speed_mps, "Vehicle speed (also the stability FMU's speed input: give both the same value)");
    t.wheelset(0, "", "Leading wheelset");
    for k in 1..=N_WHEELSETS {
        t.wheelset(k - 1, &format!("wheelset[{k}]."), &format!("Wheelset {k}"));
    }
    t.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_value_references_row_indices() {
        for (i, v) in variables().iter().enumerate() {
            assert_eq!(v.vr as usize, i);
            assert_eq!(
                variable_by_name(&v.name).map(|w| w.vr),
                Some(v.vr),
                "{}",
                v.name
            );
        }
        for (k, prefix) in [(0, ""), (0, "wheelset[1]."), (3, "wheelset[4].")] {
            let v = variable_by_name(&format!("{prefix}yOverQLow")).unwrap();
            assert!(matches!(v.binding, Binding::Real { k: kk, .. } if kk == k));
        }
    }

    #[test]
    fn starts_satisfy_bounds() {
        for v in variables() {
            match &v.start {
                Some(Start::Real(x)) => v.bounds.check(*x).unwrap(),
                Some(Start::Integer(_)) | Some(Start::String(_)) => {}
                None => assert_eq!(v.causality, Causality::Output, "{}", v.name),
            }
        }
    }
}
