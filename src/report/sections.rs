//! The HTML sections the stability and run pages share: tables of the inputs, the curving,
//! the modes and the coupling diagnostic, the ξ–f scatter with its hover data, the viewer.

use serde::Serialize;

use super::shape::ModeShape3d;
use super::{escape, num, opt_num};
use crate::run::Verdict;
use crate::stability::analysis::SolveSummary;
use crate::stability::contact::WheelContact;
use crate::stability::coupling::CouplingReport;
use crate::stability::plot::{damping_panels_svg_sized, drawn, Panel};
use crate::stability::{ModeReport, StabilityConfig};
use corrugation_vehicle::report::CurveReport;

/// A table with a header row; cells are HTML already.
pub(super) fn table(id: &str, headers: &[&str], rows: &[Vec<String>]) -> String {
    styled_table(id, headers, rows, &[])
}

/// A table whose row i has the CSS `styles[i]` (when given).
pub(super) fn styled_table(
    id: &str,
    headers: &[&str],
    rows: &[Vec<String>],
    styles: &[String],
) -> String {
    let mut out = format!("<table id=\"{id}\"><thead><tr>");
    for h in headers {
        out.push_str(&format!("<th>{}</th>", escape(h)));
    }
    out.push_str("</tr></thead><tbody>\n");
    for (i, row) in rows.iter().enumerate() {
        match styles.get(i) {
            Some(style) => out.push_str(&format!("<tr style=\"{}\">", escape(style))),
            None => out.push_str("<tr>"),
        }
        for cell in row {
            out.push_str(&format!("<td>{cell}</td>"));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody></table>\n");
    out
}

/// `<section>` with a heading.
pub(super) fn section(id: &str, heading: &str, inner: &str) -> String {
    format!(
        "<section id=\"{id}\"><h2>{}</h2>\n{inner}</section>\n",
        escape(heading)
    )
}

/// The verdict box, with the key numbers in elements the browser test reads.
pub(super) fn verdict_box(
    verdict: &Verdict,
    n_unstable: usize,
    n_modes: usize,
    min_damping_ratio: f64,
    frequency_at_min_hz: f64,
) -> String {
    let class = if verdict.stable { "stable" } else { "unstable" };
    format!(
        "<div id=\"verdict\" class=\"verdict {class}\"><p id=\"verdict-text\">{}</p>\n<p class=\"keys\"><span id=\"n-unstable\">{n_unstable}</span> unstable of <span id=\"n-modes\">{n_modes}</span> modes · least ξ <span id=\"min-damping-ratio\">{}</span> at <span id=\"frequency-at-min\">{}</span> Hz · margin {}{}</p></div>\n",
        escape(&verdict.text),
        crate::run::verdict::format_damping_ratio(min_damping_ratio),
        num(frequency_at_min_hz, 2),
        crate::run::verdict::format_damping_ratio(verdict.margin),
        verdict
            .wavelength_m
            .map_or(String::new(), |w| format!(
                " · corrugation wavelength <span id=\"wavelength\">{}</span> mm on the {} rail",
                num(w * 1e3, 1),
                verdict.prone_rail.unwrap_or("–")
            ))
    )
}

/// The two linearised contacts.
pub(super) fn contacts_table(contacts: &[WheelContact; 2]) -> String {
    let rows: Vec<Vec<String>> = contacts
        .iter()
        .map(|c| {
            let i = &c.input;
            vec![
                format!("{:?}", c.side).to_lowercase(),
                num(i.contact_angle_deg(), 2),
                num(i.normal_force_n / 1e3, 2),
                num(i.traction_angle_deg(), 1),
                num(i.wheel.lateral_creep.value(), 0),
                num(i.wheel.longitudinal_creep.value(), 0),
                num(i.wheel.saturation, 3),
                num(c.wheel_offset_m * 1e3, 2),
                num(c.rail_offset_m * 1e3, 2),
                format!("{:.3e}", c.normal_stiffness_n_per_m),
                num(c.rolling_radius_m * 1e3, 1),
            ]
        })
        .collect();
    table(
        "contacts",
        &[
            "wheel",
            "δ (deg)",
            "N (kN)",
            "α (deg)",
            "lateral sign",
            "longitudinal sign",
            "saturation",
            "wheel position (mm)",
            "rail offset (mm)",
            "k_n (N/m)",
            "rolling radius (mm)",
        ],
        &rows,
    )
}

/// The key settings, the solver statistics and the whole configuration (JSON, folded).
pub(super) fn settings(config: &StabilityConfig, solve: Option<&SolveSummary>) -> String {
    let s = &config.solver;
    let mut rows = vec![
        vec![
            "fidelity".into(),
            format!("{:?}", config.fidelity).to_lowercase(),
        ],
        vec!["friction coefficient μ".into(), num(config.mu, 3)],
        vec![
            "wheel / rail profile".into(),
            escape(&format!(
                "{} / {}",
                config.wheel_profile, config.rail_profile
            )),
        ],
        vec![
            "track length (m)".into(),
            num(config.track.track_length_m, 2),
        ],
        vec![
            "reporting band (Hz)".into(),
            format!("{}–{}", num(s.f_min_hz, 0), num(s.f_max_hz, 0)),
        ],
        vec![
            "real modes extracted to (Hz)".into(),
            num(s.f_extract_hz, 0),
        ],
        vec![
            "unstable when ξ below".into(),
            format!("{:e}", s.unstable_below),
        ],
    ];
    if let Some(solve) = solve {
        rows.extend([
            vec![
                "model".into(),
                format!(
                    "{} nodes, {} hexahedra, {} beams, {} DOF",
                    solve.nodes, solve.hexahedra, solve.beams, solve.dof
                ),
            ],
            vec![
                "real modes (Sturm count)".into(),
                format!("{} ({})", solve.real_modes, solve.sturm_count),
            ],
            vec![
                "worst real / complex residual".into(),
                format!(
                    "{:.1e} / {:.1e}",
                    solve.worst_residual, solve.complex_residual
                ),
            ],
            vec!["complex solver".into(), escape(&solve.complex_solver)],
        ]);
    }
    let json = serde_json::to_string_pretty(config).unwrap_or_else(|e| e.to_string());
    format!(
        "{}<details><summary>the whole stability configuration (JSON)</summary><pre>{}</pre></details>\n",
        table("settings", &["setting", "value"], &rows),
        escape(&json)
    )
}

/// The curving table: every wheelset and wheel.
pub(super) fn curving_table(c: &CurveReport) -> String {
    let mut rows = Vec::new();
    for (i, w) in c.wheelsets.iter().enumerate() {
        for (side, contact, axle_box) in [
            ("high", &w.contacts.high, &w.axle_box.high),
            ("low", &w.contacts.low, &w.axle_box.low),
        ] {
            rows.push(vec![
                (i + 1).to_string(),
                side.to_string(),
                num(w.lateral_displacement_mm, 2),
                num(w.angle_of_attack_mrad, 2),
                if w.flange_contact { "yes" } else { "" }.to_string(),
                num(contact.contact_angle_deg, 2),
                num(contact.normal_force_n / 1e3, 2),
                num(contact.creep_force_n[0] / 1e3, 2),
                num(contact.creep_force_n[1] / 1e3, 2),
                num(contact.saturation, 3),
                num(contact.traction_angle_deg, 1),
                num(contact.y_over_q, 3),
                num(contact.nadal_limit, 3),
                num(contact.nadal_margin, 3),
                num(contact.wear_number_n, 1),
                num(contact.friction_work_rate_w, 1),
                contact.points.len().to_string(),
                num(axle_box.vertical_n / 1e3, 2),
                num(axle_box.lateral_n / 1e3, 2),
            ]);
        }
    }
    format!(
        "<p>R {} m, {} km/h, cant {} mm, gauge {} mm; wheelsets leading first.</p>\n{}",
        num(c.radius_m, 0),
        num(c.speed_kmh, 1),
        num(c.cant_mm, 0),
        num(c.gauge_mm, 0),
        table(
            "curving",
            &[
                "wheelset",
                "wheel",
                "lateral (mm)",
                "angle of attack (mrad)",
                "flange",
                "δ (deg)",
                "N (kN)",
                "creep force x (kN)",
                "creep force y (kN)",
                "saturation",
                "α (deg)",
                "Y/Q",
                "Nadal limit",
                "Nadal margin",
                "wear number Tγ (N)",
                "friction work H (W)",
                "points",
                "axle box vertical (kN)",
                "axle box lateral (kN)",
            ],
            &rows,
        )
    )
}

/// One drawn mode of the scatter, for the hover (same order as the SVG's circles).
#[derive(Debug, Clone, Serialize)]
pub(super) struct ScatterPoint {
    pub frequency_hz: f64,
    pub damping_ratio: f64,
    pub unstable: bool,
    pub wavelength_mm: f64,
    pub shares: std::collections::BTreeMap<String, f64>,
}

/// The ξ–f scatter of every mode in the band and its hover data.
pub(super) fn scatter(
    modes: &[ModeReport],
    band_hz: [f64; 2],
    title: &str,
) -> (String, Vec<ScatterPoint>) {
    let points: Vec<ScatterPoint> = modes
        .iter()
        .filter(|m| drawn(m.frequency_hz, m.damping_ratio, band_hz[0], band_hz[1]))
        .map(|m| ScatterPoint {
            frequency_hz: m.frequency_hz,
            damping_ratio: m.damping_ratio,
            unstable: m.unstable,
            wavelength_mm: m.wavelength_m * 1e3,
            shares: m.component_shares.clone(),
        })
        .collect();
    let panel = Panel {
        title: title.to_string(),
        modes: modes
            .iter()
            .map(|m| (m.frequency_hz, m.damping_ratio, m.unstable))
            .collect(),
    };
    let svg = damping_panels_svg_sized(&[panel], 1, band_hz[0], band_hz[1], (900, 420));
    (
        format!(
            "<div id=\"scatter\" class=\"plot\">{svg}</div><div id=\"tooltip\" hidden></div>\n<p class=\"note\">Every mode in the band; ξ is clipped to the axis range so the unstable modes stand out. Hover a dot for f, ξ, v/f and the energy shares.</p>\n"
        ),
        points,
    )
}

/// The unstable modes with all their shares.
pub(super) fn unstable_table(modes: &[ModeReport]) -> String {
    let names = [
        "high wheel",
        "low wheel",
        "axle",
        "high rail",
        "low rail",
        "sleepers",
    ];
    let rows: Vec<Vec<String>> = modes
        .iter()
        .filter(|m| m.unstable)
        .map(|m| {
            let mut row = vec![
                num(m.frequency_hz, 2),
                crate::run::verdict::format_damping_ratio(m.damping_ratio),
                num(m.wavelength_m * 1e3, 1),
            ];
            row.extend(
                names
                    .iter()
                    .map(|n| opt_num(m.component_shares.get(*n).copied(), 3)),
            );
            row
        })
        .collect();
    if rows.is_empty() {
        return "<p>No unstable mode in the band.</p>\n".to_string();
    }
    let mut headers = vec!["f (Hz)", "ξ", "v/f (mm)"];
    headers.extend(names);
    table("unstable-modes", &headers, &rows)
}

/// The coupling diagnostic of the least-damped mode.
pub(super) fn coupling_table(k: &CouplingReport) -> String {
    let rows: Vec<Vec<String>> = [("high", &k.high), ("low", &k.low)]
        .iter()
        .map(|(side, c)| {
            vec![
                side.to_string(),
                num(c.c, 4),
                opt_num(c.c_imaginary, 4),
                format!("{} … {}", num(c.window_min, 4), num(c.window_max, 4)),
                if c.inside { "yes" } else { "no" }.to_string(),
                opt_num(c.dc_da_per_m, 3),
                opt_num(c.shift_to_edge_m.map(|s| s * 1e3), 2),
            ]
        })
        .collect();
    format!(
        "<p>Of the least-damped mode ({} Hz, ξ {}): c = the mode's motion into the rail over its axial motion toward the track centre at each contact; the two-mode reduction lets the mode flutter when c lies inside the window.</p>\n{}",
        num(k.frequency_hz, 2),
        crate::run::verdict::format_damping_ratio(k.damping_ratio),
        table(
            "coupling",
            &[
                "wheel",
                "c",
                "Im c",
                "window",
                "inside",
                "dc/da (1/m)",
                "shift to edge (mm, field +)"
            ],
            &rows,
        )
    )
}

/// The WebGL viewer of `shape`, or why there is none.
pub(super) fn viewer(shape: Option<&ModeShape3d>) -> String {
    match shape {
        Some(s) => format!(
            "<p id=\"shape-title\">{}: the wheelset and ±{} m of track, animated; drag to rotate, wheel or the buttons to zoom.</p>\n<div class=\"viewer\"><canvas id=\"viewer\" width=\"900\" height=\"520\"></canvas></div>\n<p class=\"controls\"><label>deformation scale <input id=\"scale\" type=\"range\" min=\"0\" max=\"100\" value=\"30\"></label> <span id=\"scale-value\"></span> <button id=\"zoom-in\" type=\"button\">zoom +</button> <button id=\"zoom-out\" type=\"button\">zoom −</button> <button id=\"pause\" type=\"button\">pause</button></p>\n<p id=\"viewer-status\" class=\"note\"></p>\n",
            escape(&s.title),
            super::shape::WINDOW_M
        ),
        None => "<p id=\"shape-title\">No unstable mode: no mode shape to show.</p>\n".to_string(),
    }
}

/// The warnings, if any.
pub(super) fn warnings(warnings: &[String]) -> String {
    if warnings.is_empty() {
        return String::new();
    }
    let items: String = warnings
        .iter()
        .map(|w| format!("<li>{}</li>", escape(w)))
        .collect();
    section("warnings", "Warnings", &format!("<ul>{items}</ul>\n"))
}
