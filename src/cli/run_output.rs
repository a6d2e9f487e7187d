//! The files of `corrugation run --out DIR` besides report.json and report.html: the curving
//! table and the modes as CSV, ξ against f as SVG.

use std::fmt::Write as _;

use corrugation_vehicle::report::CurveReport;

use crate::run::RunReport;
use crate::stability::plot::{damping_panels_svg, Panel};

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// One row per wheelset and wheel (the principal contact point, and the second point of a
/// two-point contact).
pub fn curving_csv(c: &CurveReport) -> String {
    let mut out = String::from(
        "wheelset,side,lateral_displacement_mm,angle_of_attack_mrad,flange_contact,contact_angle_deg,normal_force_n,creep_force_x_n,creep_force_y_n,saturation,traction_angle_deg,lateral_creep_sign,longitudinal_creep_sign,second_point_contact_angle_deg,second_point_normal_force_n,axle_box_vertical_n,axle_box_lateral_n,y_over_q,nadal_limit,nadal_margin,wheel_flange_contact,wear_number_n,friction_work_rate_w\n",
    );
    for (i, w) in c.wheelsets.iter().enumerate() {
        for (side, contact, axle_box) in [
            ("high", &w.contacts.high, &w.axle_box.high),
            ("low", &w.contacts.low, &w.axle_box.low),
        ] {
            let second = contact.points.get(1);
            let _ = writeln!(
                out,
                "{},{side},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                i + 1,
                w.lateral_displacement_mm,
                w.angle_of_attack_mrad,
                w.flange_contact,
                contact.contact_angle_deg,
                contact.normal_force_n,
                contact.creep_force_n[0],
                contact.creep_force_n[1],
                contact.saturation,
                contact.traction_angle_deg,
                contact.lateral_creep_sign,
                contact.longitudinal_creep_sign,
                opt(second.map(|p| p.contact_angle_deg)),
                opt(second.map(|p| p.normal_force_n)),
                axle_box.vertical_n,
                axle_box.lateral_n,
                contact.y_over_q,
                contact.nadal_limit,
                contact.nadal_margin,
                contact.flange_contact,
                contact.wear_number_n,
                contact.friction_work_rate_w
            );
        }
    }
    out
}

/// Every mode in the band (in-process), or the unstable modes the FMU reports (the shares it
/// does not give left empty).
pub fn modes_csv(r: &RunReport) -> String {
    let mut out = String::from(
        "frequency_hz,damping_ratio,unstable,wavelength_m,wheelset_share,high_rail_share,low_rail_share,sleepers_share,high_wheel_share,low_wheel_share,axle_share,eigenvalue_re,eigenvalue_im\n",
    );
    match &r.stability.modes {
        Some(modes) => {
            for m in modes {
                let share = |name: &str| opt(m.component_shares.get(name).copied());
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    m.frequency_hz,
                    m.damping_ratio,
                    m.unstable,
                    m.wavelength_m,
                    opt(m.shares.map(|s| s.wheelset)),
                    opt(m.shares.map(|s| s.high_rail)),
                    opt(m.shares.map(|s| s.low_rail)),
                    opt(m.shares.map(|s| s.sleepers)),
                    share("high wheel"),
                    share("low wheel"),
                    share("axle"),
                    m.eigenvalue[0],
                    m.eigenvalue[1]
                );
            }
        }
        None => {
            for m in &r.stability.unstable_modes {
                let _ = writeln!(
                    out,
                    "{},{},true,{},,{},{},,,,,,",
                    m.frequency_hz,
                    m.damping_ratio,
                    m.wavelength_m,
                    m.high_rail_share,
                    m.low_rail_share
                );
            }
        }
    }
    out
}

/// ξ against f: every mode in-process, the unstable ones through the FMU.
pub fn damping_svg(r: &RunReport) -> String {
    let s = &r.stability;
    let (modes, which): (Vec<(f64, f64, bool)>, String) = match &s.modes {
        Some(modes) => (
            modes
                .iter()
                .map(|m| (m.frequency_hz, m.damping_ratio, m.unstable))
                .collect(),
            format!("{} modes", modes.len()),
        ),
        None => (
            s.unstable_modes
                .iter()
                .map(|m| (m.frequency_hz, m.damping_ratio, true))
                .collect(),
            format!("{} unstable, FMU", s.unstable_modes.len()),
        ),
    };
    let title = format!(
        "ξ(f): R {} m, {} km/h, {} mm ({which})",
        r.curve.radius_m, r.curve.speed_kmh, r.curve.cant_mm
    );
    damping_panels_svg(&[Panel { title, modes }], 1, s.band_hz[0], s.band_hz[1])
}
