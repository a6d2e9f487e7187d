//! Writes docs/paper-comparison.md and its SVG plots: every case of the paper (FACTS.md —
//! Fig. 4; Fig. 6 a–i; Fig. 10 at α = 0, 15, …, 90°) analysed with the default model, our
//! unstable modes beside the paper's, the lateral-creep-sign study, and convergence in
//! modes, track length and fidelity. The hand-written discussion after the marker
//! `<!-- discussion -->` in the existing document is kept.
//!
//! `cargo run --release --example paper_figures [-- --quick] [--track-length-m L] [--convergence]`
//! (`--quick`: a 2.4 m track and a coarse wheelset, for a smoke test; `--track-length-m`:
//! override the default track length; `--convergence`: add the convergence variants — modes,
//! wheelset mesh, track length, solid rails — which take tens of minutes). The document is
//! rewritten after every section, so an interrupted run keeps what it finished.

use std::fmt::Write as _;

use corrugation::stability::plot::{damping_panels_svg, Panel};
use corrugation::stability::{
    curve_operating_point, OperatingPoint, PreparedAnalysis, StabilityConfig, StabilityReport,
};
use corrugation_vehicle::vehicle::{Curve, Vehicle};

const DOC: &str = "docs/paper-comparison.md";
const MARKER: &str = "<!-- discussion -->";

/// (label, δ high, δ low, the paper's result).
const FIG6: [(&str, f64, f64, &str); 9] = [
    ("6a", 2.65, 5.62, "one unstable mode"),
    ("6b", 3.01, 4.63, "—"),
    ("6c", 3.44, 4.25, "—"),
    ("6d", 4.56, 3.21, "—"),
    ("6e", 6.63, 2.56, "six: 234.24 Hz −0.00390; 268.27 −0.01823; 504.33 −0.02119; 514.86 −0.01055; 517.72 −0.00903; 941.93 −0.00041"),
    ("6f", 8.41, 2.42, "two: 505.66 Hz −0.01778; 517.20 Hz −0.01781 (low rail and wheel)"),
    ("6g", 15.21, 1.63, "two (low rail)"),
    ("6h", 22.40, 1.51, "two (low rail)"),
    ("6i", 35.83, 1.54, "two (low rail)"),
];

fn point(high: f64, low: f64) -> OperatingPoint {
    let mut op = OperatingPoint::paper_fig4();
    op.high.contact_angle_rad = f64::to_radians(high);
    op.low.contact_angle_rad = f64::to_radians(low);
    op
}

fn dominant(r: &corrugation::stability::ModeReport) -> String {
    let (name, share) = r
        .component_shares
        .iter()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(n, s)| (n.clone(), *s))
        .unwrap_or_default();
    if name == "low rail" {
        format!("low rail {:.0} %", share * 100.0)
    } else {
        format!(
            "{name} {:.0} %, low rail {:.0} %",
            share * 100.0,
            r.component_shares
                .get("low rail")
                .copied()
                .unwrap_or_default()
                * 100.0
        )
    }
}

fn unstable_list(report: &StabilityReport) -> String {
    let list: Vec<String> = report
        .modes
        .iter()
        .filter(|m| m.unstable)
        .map(|m| {
            format!(
                "{:.1} Hz ξ {:.5} ({})",
                m.frequency_hz,
                m.damping_ratio,
                dominant(m)
            )
        })
        .collect();
    if list.is_empty() {
        "none".into()
    } else {
        list.join("; ")
    }
}

fn panel(title: String, report: &StabilityReport) -> Panel {
    Panel {
        title,
        modes: report
            .modes
            .iter()
            .map(|m| (m.frequency_hz, m.damping_ratio, m.unstable))
            .collect(),
    }
}

fn prepare(config: &StabilityConfig, op: &OperatingPoint, label: &str) -> PreparedAnalysis {
    let t = std::time::Instant::now();
    let prepared = PreparedAnalysis::new(config, &op.with_mu(config.mu), &mut |_| {})
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    eprintln!("{label}: prepared in {:.1} s", t.elapsed().as_secs_f64());
    prepared
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let convergence = args.iter().any(|a| a == "--convergence");
    let mut config = StabilityConfig::default();
    if let Some(i) = args.iter().position(|a| a == "--track-length-m") {
        config.track.track_length_m = args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .expect("--track-length-m takes a number");
    }
    if quick {
        config.track.track_length_m = 2.4;
        config.wheelset.n_theta = 16;
        config.wheelset.element_size_m = 0.04;
    }
    let (f_min, f_max) = (config.solver.f_min_hz, config.solver.f_max_hz);
    let existing = std::fs::read_to_string(DOC).unwrap_or_default();
    let discussion = existing
        .find(MARKER)
        .map(|i| existing[i..].to_string())
        .unwrap_or_else(|| format!("{MARKER}\n"));
    let save = |doc: &str| {
        std::fs::write(DOC, format!("{doc}\n{discussion}")).expect("write docs/paper-comparison.md")
    };
    let mut doc = String::new();
    let _ = writeln!(doc, "# Paper comparison\n\nWritten by `cargo run --release --example paper_figures`{}. Model: {:?} fidelity, {} m of track, wheelset with {} segments and {} mm elements, μ = {}, real modes to {} Hz, band {}–{} Hz. Normal forces from the wheelset's equilibrium under FSVL 88 kN / FSVR 72 kN unless stated.\n", if quick { " -- --quick" } else { "" }, config.fidelity, config.track.track_length_m, config.wheelset.n_theta, config.wheelset.element_size_m * 1e3, config.mu, config.solver.f_extract_hz, f_min, f_max);

    // Fig. 4 and Fig. 10, and the creep-sign study, on one set of real modes.
    let fig4 = point(37.02, 1.53);
    let prepared = prepare(&config, &fig4, "Fig. 4");
    let base = prepared.analyse(&fig4.with_mu(config.mu)).expect("Fig. 4");
    let s = &base.solve;
    let _ = writeln!(doc, "## Fig. 4 (δ 37.02° / 1.53°, α = 0)\n\nModel: {} DOF, {} real modes (Sturm count {}), worst residual {:.1e}; prepared in {:.1} s. Normal forces {:.1} kN (high) / {:.1} kN (low), k_n {:.3e} / {:.3e} N/m.\n", s.dof, s.real_modes, s.sturm_count, s.worst_residual, s.seconds.values().sum::<f64>(), base.contacts[0].input.normal_force_n / 1e3, base.contacts[1].input.normal_force_n / 1e3, base.contacts[0].normal_stiffness_n_per_m, base.contacts[1].normal_stiffness_n_per_m);
    let _ = writeln!(doc, "| | unstable modes |\n|---|---|\n| paper | ≈ 500 Hz (499.41 / 501.31 Hz), ξ = −0.02614, low rail and its wheel only |\n| ours | {} |\n", unstable_list(&base));

    let _ = writeln!(doc, "### Lateral creep signs (Fig. 4 geometry, α = 0)\n\n| sign high | sign low | unstable modes |\n|---|---|---|");
    for (sh, sl) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        let mut op = fig4;
        op.high.lateral_creep = corrugation::stability::Sign::of(sh);
        op.low.lateral_creep = corrugation::stability::Sign::of(sl);
        let row = match prepared.analyse(&op.with_mu(config.mu)) {
            Ok(r) => unstable_list(&r),
            Err(e) => format!("not analysed: {e}"),
        };
        let _ = writeln!(doc, "| {sh:+} | {sl:+} | {row} |");
    }
    let mut reversed = config.clone();
    reversed.wheelset.wheel = config
        .wheelset
        .wheel
        .with_dish_m(-config.wheelset.wheel.dish_m());
    let reversed_prepared = prepare(&reversed, &fig4, "reversed dish");
    for (sh, sl) in [(1.0, 1.0), (1.0, -1.0)] {
        let mut op = fig4;
        op.high.lateral_creep = corrugation::stability::Sign::of(sh);
        op.low.lateral_creep = corrugation::stability::Sign::of(sl);
        let row = match reversed_prepared.analyse(&op.with_mu(config.mu)) {
            Ok(r) => unstable_list(&r),
            Err(e) => format!("not analysed: {e}"),
        };
        let _ = writeln!(
            doc,
            "| {sh:+} (dish {:+.0} mm) | {sl:+} (dish {:+.0} mm) | {row} |",
            reversed.wheelset.wheel.dish_m() * 1e3,
            reversed.wheelset.wheel.dish_m() * 1e3,
        );
    }
    let _ = writeln!(doc, "\n+1 on a wheel: the creep force on the wheel points toward the high rail (docs/contracts.md §3); the curving solver gives +1 on both wheels of the leading wheelset. Rows without a dish use the default wheel's dish of {:+.0} mm (hub toward the {} side); the last rows reverse it. \"not analysed\": with those signs the wheelset's vertical and roll equilibrium has no positive pair of normal forces.\n", config.wheelset.wheel.dish_m() * 1e3, if config.wheelset.wheel.dish_m() < 0.0 { "flange" } else { "field" });
    save(&doc);

    // The paper's curve end to end: curving → the leading wheelset's contacts (at the
    // curving's points) → the stability analysis.
    let curve_op = curve_operating_point(
        &Vehicle::default(),
        &Curve::paper(),
        corrugation::stability::StabilityConfig::default().mu,
    )
    .expect("curving")
    .op;
    let curve_report = prepare(&config, &curve_op, "the paper's curve")
        .analyse(&curve_op.with_mu(config.mu))
        .expect("the paper's curve");
    let coupling = curve_report
        .coupling
        .as_ref()
        .map(|c| {
            format!(
                "low wheel c = {:.3} in ({:.3}, {:.3}), high wheel c = {:.3} in ({:.3}, {:.3})",
                c.low.c,
                c.low.window_min,
                c.low.window_max,
                c.high.c,
                c.high.window_min,
                c.high.window_max
            )
        })
        .unwrap_or_default();
    let _ = writeln!(doc, "## The paper's curve end to end (R 300 m, 70 km/h, 100 mm cant)\n\nThe default vehicle's quasi-static curving gives the leading wheelset δ {:.2}° / {:.2}°, N {:.1} / {:.1} kN, α {:.1}° / {:.1}°, contacts at {:.1} / {:.1} mm on the wheel profile (`corrugation run --in-process`).\n\n| | unstable modes | least-damped mode: wavelength v/f, coupling |\n|---|---|---|\n| paper | ≈ 500 Hz on the low rail (its Fig. 4 is this curve's Simpack point) | |\n| ours | {} | {:.1} mm; {coupling} |\n", curve_op.high.contact_angle_deg(), curve_op.low.contact_angle_deg(), curve_op.high.normal_force.given().unwrap_or(0.0) / 1e3, curve_op.low.normal_force.given().unwrap_or(0.0) / 1e3, curve_op.high.traction_angle_deg(), curve_op.low.traction_angle_deg(), curve_op.high.wheel_position_m.unwrap_or(f64::NAN) * 1e3, curve_op.low.wheel_position_m.unwrap_or(f64::NAN) * 1e3, unstable_list(&curve_report), curve_report.wavelength_at_min_m * 1e3);
    save(&doc);

    let _ = writeln!(doc, "## Fig. 10 (δ 37.02° / 1.53°, α = 0 … 90°)\n\nPaper: two unstable modes at α = 0°; the least ξ rises and the count falls as α grows; none at 90°.\n\n| α (deg) | unstable | least ξ | f at least ξ (Hz) | our unstable modes |\n|---|---|---|---|---|");
    let mut fig10_panels = Vec::new();
    for alpha in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
        let mut op = fig4;
        op.high.traction_angle_rad = f64::to_radians(alpha);
        op.low.traction_angle_rad = f64::to_radians(alpha);
        let r = prepared.analyse(&op.with_mu(config.mu)).expect("Fig. 10");
        let _ = writeln!(
            doc,
            "| {alpha:.0} | {} | {:.5} | {:.1} | {} |",
            r.n_unstable,
            r.min_damping_ratio,
            r.frequency_at_min_hz,
            unstable_list(&r)
        );
        fig10_panels.push(panel(format!("α = {alpha:.0}°"), &r));
    }
    std::fs::write(
        "docs/fig10-damping.svg",
        damping_panels_svg(&fig10_panels, 4, f_min, f_max),
    )
    .expect("write svg");
    let _ = writeln!(doc, "\n![ξ against f, Fig. 10 cases](fig10-damping.svg)\n");
    save(&doc);

    let _ = writeln!(doc, "## Fig. 6 (α = 0, contact angles from the paper's curving cases)\n\n| case | δ high | δ low | paper | ours: unstable modes (f, ξ, dominant component) |\n|---|---|---|---|---|");
    let mut fig6_panels = Vec::new();
    for (label, high, low, paper) in FIG6 {
        let op = point(high, low);
        let r = prepare(&config, &op, label)
            .analyse(&op.with_mu(config.mu))
            .expect("Fig. 6");
        let _ = writeln!(
            doc,
            "| {label} | {high:.2}° | {low:.2}° | {paper} | {} |",
            unstable_list(&r)
        );
        fig6_panels.push(panel(format!("Fig. {label}: δ {high:.2}° / {low:.2}°"), &r));
        save(&doc);
    }
    std::fs::write(
        "docs/fig6-damping.svg",
        damping_panels_svg(&fig6_panels, 3, f_min, f_max),
    )
    .expect("write svg");
    let _ = writeln!(doc, "\n![ξ against f, Fig. 6 cases](fig6-damping.svg)\n");

    let _ = writeln!(doc, "## Convergence (Fig. 4 point)\n\n| variant | DOF | real modes | time (s) | unstable modes |\n|---|---|---|---|---|");
    let mut variants: Vec<(String, StabilityConfig)> = vec![("default".into(), config.clone())];
    let mut more_modes = config.clone();
    more_modes.solver.f_extract_hz = 1.5 * config.solver.f_extract_hz;
    variants.push((
        format!("real modes to {} Hz", more_modes.solver.f_extract_hz),
        more_modes,
    ));
    let mut lanczos = config.clone();
    lanczos.solver.real_modes = corrugation::stability::config::RealModeMethod::Lanczos;
    variants.push(("whole-model Lanczos (no synthesis)".into(), lanczos));
    let mut more_component_modes = config.clone();
    more_component_modes.solver.component_cutoff_factor =
        2.0 * config.solver.component_cutoff_factor;
    variants.push((
        format!(
            "component modes to {} × f_extract",
            more_component_modes.solver.component_cutoff_factor
        ),
        more_component_modes,
    ));
    let mut finer_wheel = config.clone();
    finer_wheel.wheelset.n_theta = 40;
    finer_wheel.wheelset.element_size_m = 0.015;
    variants.push(("wheelset 40 segments, 15 mm".into(), finer_wheel));
    let mut longer = config.clone();
    longer.track.track_length_m = 2.0 * config.track.track_length_m;
    variants.push((format!("track {} m", longer.track.track_length_m), longer));
    let mut solid = config.clone();
    solid.fidelity = corrugation::stability::Fidelity::Solid;
    variants.push(("solid (C3D8I) rails".into(), solid));
    if quick || !convergence {
        variants.truncate(if convergence { 2 } else { 1 });
    }
    for (label, variant) in variants.iter().skip(1) {
        let t = std::time::Instant::now();
        let r = prepare(variant, &fig4, label)
            .analyse(&fig4.with_mu(variant.mu))
            .expect("variant");
        let _ = writeln!(
            doc,
            "| {label} | {} | {} | {:.1} | {} |",
            r.solve.dof,
            r.solve.real_modes,
            t.elapsed().as_secs_f64(),
            unstable_list(&r)
        );
    }
    let _ = writeln!(
        doc,
        "| default | {} | {} | {:.1} | {} |",
        base.solve.dof,
        base.solve.real_modes,
        base.solve.seconds.values().sum::<f64>(),
        unstable_list(&base)
    );

    save(&doc);
    eprintln!("wrote {DOC}");
}
