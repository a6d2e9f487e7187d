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

use corrugation_vehicle::curving::CurvingSolution;
use corrugation_vehicle::report::{ContactReport, CurveReport};
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::{curving_solver, FLANGE_ANGLE};

use super::operating_point::{NormalForce, OperatingPoint, Sign, WheelPoint};
use super::placement::ContactPlacement;
use crate::wheelset::{Side, WheelGroup};

/// One wheel of the operating point from its curving contact report (`side` names the wheel
/// in errors): δ, N, the saturation and the contact position of the principal point; α and
/// the signs as the vehicle crate computed them from the creep force
/// (`corrugation_vehicle::creep::CreepForce::traction_angle`, docs/contracts.md §3), not again here.
pub fn wheel_point(contact: &ContactReport, side: &str) -> Result<WheelPoint, String> {
    let n = contact.normal_force_n;
    if !(n.is_finite() && n > 0.0) {
        return Err(format!(
            "the {side} wheel of the leading wheelset has no contact (normal force {n} N)"
        ));
    }
    let [fx, fy] = contact.creep_force_n;
    if !(fx.is_finite()
        && fy.is_finite()
        && contact.contact_angle_deg.is_finite()
        && contact.traction_angle_deg.is_finite())
    {
        return Err(format!(
            "the {side} wheel's curving contact is not finite (δ {}°, F {fx} / {fy} N)",
            contact.contact_angle_deg
        ));
    }
    let sign = |v: i32| if v >= 0 { Sign::Plus } else { Sign::Minus };
    let saturation = if contact.saturation.is_finite() {
        contact.saturation.clamp(0.0, 1.0)
    } else {
        1.0
    };
    Ok(WheelPoint {
        contact_angle_rad: contact.contact_angle_deg.to_radians(),
        traction_angle_rad: contact.traction_angle_deg.to_radians(),
        lateral_creep: sign(contact.lateral_creep_sign),
        longitudinal_creep: sign(contact.longitudinal_creep_sign),
        saturation,
        normal_force: NormalForce::Given(n),
        wheel_position_m: contact.points.first().map(|p| p.wheel_position_mm * 1e-3),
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

/// The leading wheelset's contacts [high, low] as the curving report has them and as the
/// contact angles of `op` alone would place them on the profiles of `config`. The curving's
/// elastic contact and the wheelset's roll (≈ 1 mrad) make the two differ by a fraction of a
/// millimetre.
pub fn check_contact_positions(
    config: &super::StabilityConfig,
    op: &OperatingPoint,
    report: &CurveReport,
) -> Result<[ContactPositionCheck; 2], String> {
    let leading = report
        .wheelsets
        .first()
        .ok_or("the curving report has no wheelsets")?;
    let by_angles = ContactPlacement::new(config)?
        .place([op.high.contact_angle_rad, op.low.contact_angle_rad])?;
    let check = |j: usize, contact: &ContactReport| {
        let point = contact.points.first().ok_or_else(|| {
            format!(
                "the {} has no contact point",
                [Side::High, Side::Low][j].group_name()
            )
        })?;
        Ok::<_, String>(ContactPositionCheck {
            curving_wheel_position_mm: point.wheel_position_mm,
            model_wheel_position_mm: by_angles[j] * 1e3,
        })
    };
    Ok([
        check(0, &leading.contacts.high)?,
        check(1, &leading.contacts.low)?,
    ])
}

/// The leading wheelset's operating point in the curving report of `solution`, at the
/// stability model's friction coefficient `mu`; the speed is the curve's (m/s).
pub fn operating_point_from_report(
    solution: &CurvingSolution,
    report: &CurveReport,
    mu: f64,
) -> Result<OperatingPoint, String> {
    let leading = report
        .wheelsets
        .first()
        .ok_or("the curving report has no wheelsets")?;
    OperatingPoint {
        high: wheel_point(&leading.contacts.high, "high")?,
        low: wheel_point(&leading.contacts.low, "low")?,
        speed_mps: solution.curve.speed_mps,
        mu,
    }
    .validated()
    .map_err(String::from)
}

/// Solves the curving of `vehicle` on `curve` and returns the leading wheelset's operating
/// point (at the stability model's μ `mu`) with the curving report it came from.
pub fn curve_operating_point(
    vehicle: &Vehicle,
    curve: &Curve,
    mu: f64,
) -> Result<(OperatingPoint, CurveReport), String> {
    let solver = curving_solver(vehicle, curve).map_err(|e| format!("curving: {e}"))?;
    operating_point_on(&solver, curve, mu)
}

/// As [`curve_operating_point`] with a prepared curving solver (built for the curve's gauge),
/// for many curves.
pub fn operating_point_on(
    solver: &corrugation_vehicle::curving::CurvingSolver,
    curve: &Curve,
    mu: f64,
) -> Result<(OperatingPoint, CurveReport), String> {
    let solution = solver.solve(curve).map_err(|e| format!("curving: {e}"))?;
    let report = CurveReport::new(&solution, FLANGE_ANGLE);
    Ok((operating_point_from_report(&solution, &report, mu)?, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_curve_gives_the_leading_wheelsets_contacts() {
        let (op, report) =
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
        // The report's own signs and traction angles agree with the mapping.
        let c = &report.wheelsets[0].contacts;
        for (w, r) in [(h, &c.high), (l, &c.low)] {
            assert_eq!(w.lateral_creep.value(), r.lateral_creep_sign as f64);
            assert_eq!(
                w.longitudinal_creep.value(),
                r.longitudinal_creep_sign as f64
            );
            assert!((w.traction_angle_rad.to_degrees() - r.traction_angle_deg).abs() < 1e-9);
            assert!(w.saturation > 0.0 && w.saturation <= 1.0);
        }
        assert!((op.speed_mps - 70.0 / 3.6).abs() < 1e-12);
        op.validate().unwrap();
    }

    #[test]
    fn signs_and_traction_angle_follow_the_creep_force() {
        let (_, report) = curve_operating_point(&Vehicle::default(), &Curve::paper(), 0.4).unwrap();
        let mut contact = report.wheelsets[0].contacts.low.clone();
        // The report's α and signs as the vehicle crate derives them from a creep force.
        let with_force = |contact: &mut ContactReport, fx: f64, fy: f64| {
            let force = corrugation_vehicle::creep::CreepForce {
                fx,
                fy,
                saturation: contact.saturation,
            };
            contact.creep_force_n = [fx, fy];
            contact.traction_angle_deg = force.traction_angle().to_degrees();
            contact.lateral_creep_sign = if fy >= 0.0 { 1 } else { -1 };
            contact.longitudinal_creep_sign = if fx >= 0.0 { 1 } else { -1 };
        };
        with_force(&mut contact, -3.0, -3.0);
        contact.saturation = 1.0 + 1e-15;
        let w = wheel_point(&contact, "low").unwrap();
        assert_eq!(
            (w.lateral_creep.value(), w.longitudinal_creep.value()),
            (-1.0, -1.0)
        );
        assert!((w.traction_angle_rad.to_degrees() - 45.0).abs() < 1e-12);
        assert_eq!(w.saturation, 1.0);
        with_force(&mut contact, 0.0, 5.0);
        assert_eq!(
            wheel_point(&contact, "low")
                .unwrap()
                .traction_angle_rad
                .to_degrees(),
            0.0
        );
        with_force(&mut contact, 5.0, 0.0);
        assert_eq!(
            wheel_point(&contact, "low")
                .unwrap()
                .traction_angle_rad
                .to_degrees(),
            90.0
        );
        contact.normal_force_n = 0.0;
        assert!(wheel_point(&contact, "low").is_err());
    }
}
