//! The leading wheelset's curving summary in the CSVs of `sweep --from-curve` and `route`:
//! lateral displacement, angle of attack and per wheel the safety and wear figures of
//! [`corrugation_vehicle::safety`].

use corrugation_vehicle::report::CurveReport;

use super::fmt_value;

/// The leading wheelset's curving state and safety and wear figures, with `from_curve` only
/// (and in `route`): [`LeadingCurving`].
pub const CURVING_COLUMNS: [&str; 12] = [
    "curve_lateral_displacement_mm",
    "curve_angle_of_attack_mrad",
    "curve_y_over_q_high",
    "curve_y_over_q_low",
    "curve_nadal_margin_high",
    "curve_nadal_margin_low",
    "curve_flange_contact_high",
    "curve_flange_contact_low",
    "curve_wear_number_high_n",
    "curve_wear_number_low_n",
    "curve_friction_work_rate_high_w",
    "curve_friction_work_rate_low_w",
];

/// One wheel's curving safety and wear figures ([`corrugation_vehicle::safety`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WheelCurving {
    /// Y/Q (Y toward the rail's field side, Q downward).
    pub y_over_q: f64,
    /// Nadal limit − Y/Q.
    pub nadal_margin: f64,
    /// Flange contact on this wheel.
    pub flange_contact: bool,
    /// Tγ (N).
    pub wear_number_n: f64,
    /// H = μN|ψ|v (W).
    pub friction_work_rate_w: f64,
}

/// The leading wheelset's curving summary.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LeadingCurving {
    /// Lateral displacement toward the high rail (mm).
    pub lateral_displacement_mm: f64,
    /// Angle of attack (mrad).
    pub angle_of_attack_mrad: f64,
    /// The high wheel.
    pub high: WheelCurving,
    /// The low wheel.
    pub low: WheelCurving,
}

impl LeadingCurving {
    /// The leading wheelset of a curving report (`None` without wheelsets).
    pub fn of(report: &CurveReport) -> Option<LeadingCurving> {
        let w = report.wheelsets.first()?;
        let wheel = |c: &corrugation_vehicle::report::ContactReport| WheelCurving {
            y_over_q: c.y_over_q,
            nadal_margin: c.nadal_margin,
            flange_contact: c.flange_contact,
            wear_number_n: c.wear_number_n,
            friction_work_rate_w: c.friction_work_rate_w,
        };
        Some(LeadingCurving {
            lateral_displacement_mm: w.lateral_displacement_mm,
            angle_of_attack_mrad: w.angle_of_attack_mrad,
            high: wheel(&w.contacts.high),
            low: wheel(&w.contacts.low),
        })
    }

    /// The [`CURVING_COLUMNS`] fields (empty when `None`).
    pub fn fields(curving: Option<&LeadingCurving>) -> Vec<String> {
        match curving {
            Some(c) => {
                let (h, l) = (c.high, c.low);
                vec![
                    fmt_value(c.lateral_displacement_mm),
                    fmt_value(c.angle_of_attack_mrad),
                    fmt_value(h.y_over_q),
                    fmt_value(l.y_over_q),
                    fmt_value(h.nadal_margin),
                    fmt_value(l.nadal_margin),
                    h.flange_contact.to_string(),
                    l.flange_contact.to_string(),
                    fmt_value(h.wear_number_n),
                    fmt_value(l.wear_number_n),
                    fmt_value(h.friction_work_rate_w),
                    fmt_value(l.friction_work_rate_w),
                ]
            }
            None => vec![String::new(); CURVING_COLUMNS.len()],
        }
    }
}
