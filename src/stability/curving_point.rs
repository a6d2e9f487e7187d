//! From the quasi-static curving solution of the vehicle (`corrugation-vehicle`) to the
//! operating point of the stability model: the **leading** wheelset (wheelset 1, the one the
//! paper analyses) and its two contacts.
//!
//! Per wheel (docs/contracts.md §3):
//!
//! * contact angle δ and normal force N: those of the wheel's principal contact point, the one
//!   with the largest normal force. In two-point (flange) contact the second, smaller point is
//!   dropped: the stability model has one contact per wheel (at R 300 m the high wheel of the
//!   leading wheelset carries 97 kN at δ 43.8° on the flange root and 17 kN at 5.6° on the
//!   tread; the model takes the first).
//! * traction angle α = atan2(|F_x|, |F_y|), from the creep force (F_x, F_y) on the wheel in
//!   the contact tangent plane: 0 lateral, π/2 longitudinal (computed once, by the vehicle
//!   crate's `CreepForce::traction_angle`).
//! * lateral creep sign: the sign of F_y, +1 when the creep force on the wheel points toward
//!   the high rail (+y); longitudinal creep sign: the sign of F_x, +1 along the direction of
//!   travel (+x). Both follow from the contact kinematics solved by the curving module (the
//!   creepages of a wheelset running with an angle of attack), not from a convention.
//! * saturation |F|/(μN) as the curving solver reports it, clamped into [0, 1] (the solver's
//!   saturated law can return 1 + 1 ulp).
//! * speed: the curve's (m/s); μ: the stability model's, given by the caller.
//!
//! Everything is read from the solution's contact states in SI (radians, metres), the numbers
//! the curving computed, not from its report's degrees and millimetres.

use corrugation_vehicle::curving::CurvingSolution;
use corrugation_vehicle::report::CurveReport;
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::wheelset::{ContactState, WheelsetContacts};
use corrugation_vehicle::{curving_solver, FLANGE_ANGLE};

use super::operating_point::{NormalForce, OperatingPoint, Sign, WheelPoint};
use super::placement::ContactPlacement;
use crate::error::{Error, Result, ResultExt};
use crate::wheelset::Side;

/// The principal contact of one wheel of a solved wheelset
/// ([`WheelsetContacts::principal`]); `wheel` names it in the error ("high wheel of …").
fn principal<'a>(
    contacts: &'a WheelsetContacts,
    side: Side,
    wheel: &str,
) -> Result<&'a ContactState> {
    contacts
        .principal(side)
        .ok_or_else(|| Error::InvalidInput(format!("the {wheel} has no contact point")))
}

/// One wheel of the operating point from the contacts of a solved wheelset: δ, N, the
/// saturation and the position on the wheel profile of the principal point; α and the signs
/// from its creep force (`corrugation_vehicle::creep::CreepForce::traction_angle`,
/// docs/contracts.md §3). `wheel` names the wheel in errors ("high wheel of wheelset 2").
pub fn wheel_point(contacts: &WheelsetContacts, side: Side, wheel: &str) -> Result<WheelPoint> {
    let contact = principal(contacts, side, wheel)?;
    let n = contact.normal_force;
    if !(n.is_finite() && n > 0.0) {
        return Err(Error::InvalidInput(format!(
            "the {wheel} has no contact (normal force {n} N)"
        )));
    }
    let (fx, fy) = (contact.creep.fx, contact.creep.fy);
    let delta = contact.point.contact_angle;
    if !(fx.is_finite() && fy.is_finite() && delta.is_finite()) {
        return Err(Error::Internal(format!(
            "the {wheel}'s curving contact is not finite (δ {delta} rad, F {fx} / {fy} N)"
        )));
    }
    let saturation = contact.creep.saturation;
    Ok(WheelPoint {
        contact_angle_rad: delta,
        traction_angle_rad: contact.creep.traction_angle(),
        lateral_creep: Sign::of(fy),
        longitudinal_creep: Sign::of(fx),
        saturation: if saturation.is_finite() {
            saturation.clamp(0.0, 1.0)
        } else {
            1.0
        },
        normal_force: NormalForce::Given(n),
        wheel_position_m: Some(contact.point.s_wheel),
    })
}

/// One wheel's contact on the wheel profile as the curving found it and as the stability
/// model places it (from the contact angle, on the configuration's profiles).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactPositionCheck {
    /// The curving's principal contact point on the wheel (mm from the tread datum, toward
    /// the field side).
    pub curving_wheel_position_mm: f64,
    /// Where the contact angles alone would put it ([`ContactPlacement`]: one lateral
    /// displacement for both wheels) (mm). The model takes the curving's position; this says
    /// whether the angles alone (an FMU host without the positions) would find the same.
    pub model_wheel_position_mm: f64,
}

impl ContactPositionCheck {
    /// |model − curving| (mm).
    pub fn difference_mm(&self) -> f64 {
        (self.model_wheel_position_mm - self.curving_wheel_position_mm).abs()
    }
}

/// A contact placed further than this (mm) from the curving's point is reported: the two do
/// not describe the same contact (profiles that differ, or a contact angle that the wheel
/// profile has at more than one place).
pub const CONTACT_POSITION_TOLERANCE_MM: f64 = 1.0;

/// The leading wheelset's contacts [high, low] as the curving solved them and as the contact
/// angles of `op` alone would place them on the profiles of `config`. The curving's elastic
/// contact and the wheelset's roll (≈ 1 mrad) make the two differ by a fraction of a
/// millimetre.
pub fn check_contact_positions(
    config: &super::StabilityConfig,
    op: &OperatingPoint,
    solution: &CurvingSolution,
) -> Result<[ContactPositionCheck; 2]> {
    let leading = leading_contacts(solution)?;
    let by_angles = ContactPlacement::new(config)?
        .place([op.high.contact_angle_rad, op.low.contact_angle_rad])?;
    let check = |j: usize, side: Side| {
        let point = principal(leading, side, LEADING[j])?;
        Ok::<_, Error>(ContactPositionCheck {
            curving_wheel_position_mm: point.point.s_wheel * 1e3,
            model_wheel_position_mm: by_angles[j] * 1e3,
        })
    };
    Ok([check(0, Side::High)?, check(1, Side::Low)?])
}

/// The contacts of the leading wheelset (wheelset 1) of a solution.
fn leading_contacts(solution: &CurvingSolution) -> Result<&WheelsetContacts> {
    solution
        .contacts
        .first()
        .ok_or_else(|| Error::Internal("the curving solution has no wheelsets".into()))
}

/// The leading wheelset's wheels as errors name them.
const LEADING: [&str; 2] = [
    "high wheel of the leading wheelset",
    "low wheel of the leading wheelset",
];

/// The leading wheelset's operating point in `solution`, at the stability model's friction
/// coefficient `mu`; the speed is the curve's (m/s).
pub fn operating_point_from_solution(
    solution: &CurvingSolution,
    mu: f64,
) -> Result<OperatingPoint> {
    let leading = leading_contacts(solution)?;
    OperatingPoint {
        high: wheel_point(leading, Side::High, LEADING[0])?,
        low: wheel_point(leading, Side::Low, LEADING[1])?,
        speed_mps: solution.curve.speed_mps,
        mu,
    }
    .validated()
}

/// Solves the curving of `vehicle` on `curve` and returns the leading wheelset's operating
/// point (at the stability model's μ `mu`), the solution it came from and its report.
pub fn curve_operating_point(vehicle: &Vehicle, curve: &Curve, mu: f64) -> Result<CurvedPoint> {
    let solver = curving_solver(vehicle, curve).context("curving")?;
    operating_point_on(&solver, curve, mu)
}

/// An operating point from the curving, with the solution and the report it came from.
#[derive(Debug, Clone)]
pub struct CurvedPoint {
    /// The leading wheelset's operating point.
    pub op: OperatingPoint,
    /// The curving solution.
    pub solution: CurvingSolution,
    /// Its report.
    pub report: CurveReport,
}

/// As [`curve_operating_point`] with a prepared curving solver (built for the curve's gauge),
/// for many curves.
pub fn operating_point_on(
    solver: &corrugation_vehicle::curving::CurvingSolver,
    curve: &Curve,
    mu: f64,
) -> Result<CurvedPoint> {
    let solution = solver.solve(curve).context("curving")?;
    let op = operating_point_from_solution(&solution, mu)?;
    let report = CurveReport::new(&solution, FLANGE_ANGLE);
    Ok(CurvedPoint {
        op,
        solution,
        report,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_curve_gives_the_leading_wheelsets_contacts() {
        let CurvedPoint { op, report, .. } =
            curve_operating_point(&Vehicle::default(), &Curve::paper(), 0.4).unwrap();
        let (h, l) = (op.high, op.low);
        assert!(
            (h.contact_angle_rad.to_degrees() - 43.8).abs() < 0.1,
            "{h:?}"
        );
        assert!(
            (l.contact_angle_rad.to_degrees() - 1.61).abs() < 0.02,
            "{l:?}"
        );
        assert!(
            (h.normal_force.given().unwrap() - 97.0e3).abs() < 0.2e3,
            "{h:?}"
        );
        assert!(
            (l.normal_force.given().unwrap() - 67.9e3).abs() < 0.2e3,
            "{l:?}"
        );
        assert_eq!((h.lateral_creep, l.lateral_creep), (Sign::Plus, Sign::Plus));
        // The report describes the same principal points, in degrees and millimetres.
        let c = &report.wheelsets[0].contacts;
        for (w, r) in [(h, &c.high), (l, &c.low)] {
            assert_eq!(w.lateral_creep.value(), r.lateral_creep_sign as f64);
            assert_eq!(
                w.longitudinal_creep.value(),
                r.longitudinal_creep_sign as f64
            );
            assert!((w.traction_angle_rad.to_degrees() - r.traction_angle_deg).abs() < 1e-9);
            assert!((w.contact_angle_rad.to_degrees() - r.contact_angle_deg).abs() < 1e-9);
            assert_eq!(w.normal_force.given(), Some(r.normal_force_n));
            let position_mm = w.wheel_position_m.unwrap() * 1e3;
            assert!((position_mm - r.points[0].wheel_position_mm).abs() < 1e-9);
            assert!(w.saturation > 0.0 && w.saturation <= 1.0);
        }
        assert!((op.speed_mps - 70.0 / 3.6).abs() < 1e-12);
        op.validate().unwrap();
    }

    #[test]
    fn signs_and_traction_angle_follow_the_creep_force() {
        let CurvedPoint { solution, .. } =
            curve_operating_point(&Vehicle::default(), &Curve::paper(), 0.4).unwrap();
        // The leading wheelset's low wheel alone, its creep force set by hand.
        let mut contacts = solution.contacts[0].clone();
        contacts.points = vec![*contacts.principal(Side::Low).unwrap()];
        let with_force = |contacts: &mut WheelsetContacts, fx: f64, fy: f64| {
            contacts.points[0].creep.fx = fx;
            contacts.points[0].creep.fy = fy;
            wheel_point(contacts, Side::Low, "low wheel")
        };
        contacts.points[0].creep.saturation = 1.0 + 1e-15;
        let w = with_force(&mut contacts, -3.0, -3.0).unwrap();
        assert_eq!(
            (w.lateral_creep.value(), w.longitudinal_creep.value()),
            (-1.0, -1.0)
        );
        assert!((w.traction_angle_rad.to_degrees() - 45.0).abs() < 1e-12);
        assert_eq!(w.saturation, 1.0);
        let lateral = with_force(&mut contacts, 0.0, 5.0).unwrap();
        assert_eq!(lateral.traction_angle_rad, 0.0);
        let longitudinal = with_force(&mut contacts, 5.0, 0.0).unwrap();
        assert_eq!(longitudinal.traction_angle_rad.to_degrees(), 90.0);
        contacts.points[0].normal_force = 0.0;
        let e = wheel_point(&contacts, Side::Low, "low wheel").unwrap_err();
        assert_eq!(
            e.to_string(),
            "the low wheel has no contact (normal force 0 N)"
        );
        assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
        let e = wheel_point(&contacts, Side::High, "high wheel").unwrap_err();
        assert_eq!(e.to_string(), "the high wheel has no contact point");
    }
}
