//! The pages of `corrugation stability --html` and `corrugation run --html`: the verdict in
//! words, the inputs and solver settings, the curving table (run), the profiles with the
//! contact points, the ξ–f scatter of every mode in the band (the paper's Figs. 5 and 7), the
//! unstable modes, the least-damped unstable mode in 3-D and the coupling diagnostic.
//!
//! The spectrum and the mode shape come from a library analysis ([`PreparedAnalysis`] and
//! its [`StabilityReport`]): the FMU outputs only the unstable modes and no shape, so on the
//! FMU route `run` analyses the same operating point in process for the page as well, and the
//! page says so.

use serde::Serialize;

use super::profiles::{profiles_svg, ContactMark};
use super::sections::{self, section, ScatterPoint};
use super::shape::{mode_shape_3d, ModeShape3d};
use super::{escape, num, page};
use crate::error::Result;
use crate::run::{verdict, Route, RunReport, StabilityOutcome, Verdict};
use crate::stability::{PreparedAnalysis, StabilityReport};

/// The data the page's scripts read.
#[derive(Debug, Serialize)]
struct PageData {
    kind: &'static str,
    n_unstable: usize,
    n_modes: usize,
    min_damping_ratio: f64,
    frequency_at_min_hz: f64,
    points: Vec<ScatterPoint>,
    shape: Option<ModeShape3d>,
}

/// The least-damped unstable mode's shape in 3-D, if the report has an unstable mode.
fn least_damped_shape(
    prepared: &PreparedAnalysis,
    report: &StabilityReport,
) -> Option<ModeShape3d> {
    let (index, shape) = report.unstable_shapes.iter().min_by(|a, b| {
        report.modes[a.0]
            .damping_ratio
            .total_cmp(&report.modes[b.0].damping_ratio)
    })?;
    let mode = &report.modes[*index];
    let title = format!(
        "least-damped unstable mode: {} Hz, ξ {}",
        num(mode.frequency_hz, 2),
        crate::run::verdict::format_damping_ratio(mode.damping_ratio)
    );
    mode_shape_3d(
        prepared.model(),
        prepared.system(),
        shape,
        &title,
        mode.frequency_hz,
        mode.damping_ratio,
    )
}

/// The sections common to both pages, after the verdict and the inputs.
fn analysis_sections(
    prepared: &PreparedAnalysis,
    report: &StabilityReport,
    provenance: &str,
) -> (String, Vec<ScatterPoint>, Option<ModeShape3d>) {
    let placement = &prepared.model().placement;
    let marks = report.contacts.map(|c| [ContactMark::of(&c)]);
    let profiles = profiles_svg(
        &placement.wheel,
        &placement.rail,
        placement.rail_crown_m,
        [&marks[0], &marks[1]],
    );
    let band = [report.config.solver.f_min_hz, report.config.solver.f_max_hz];
    let title = format!("ξ against f: {} modes in the band", report.modes.len());
    let (scatter, points) = sections::scatter(&report.modes, band, &title);
    let shape = least_damped_shape(prepared, report);
    let mut body = String::new();
    body.push_str(&section(
        "profiles",
        "Wheel and rail profiles at the contacts",
        &format!(
            "<div class=\"plot\" id=\"profiles-plot\">{profiles}</div>\n<p class=\"note\">Each wheel in its own side frame (s toward the field side); the rail is placed so that its contact point meets the wheel's, as the stability model linearises it.</p>\n"
        ),
    ));
    body.push_str(&section(
        "spectrum",
        "Damping ratio against frequency",
        &format!("{scatter}<p class=\"note\">{}</p>\n", escape(provenance)),
    ));
    body.push_str(&section(
        "unstable",
        "Unstable modes (energy shares)",
        &sections::unstable_table(&report.modes),
    ));
    body.push_str(&section(
        "mode-shape",
        "Mode shape in 3-D",
        &sections::viewer(shape.as_ref()),
    ));
    if let Some(k) = &report.coupling {
        body.push_str(&section(
            "coupling-diagnostic",
            "Coupling diagnostic",
            &sections::coupling_table(k),
        ));
    }
    (body, points, shape)
}

fn finish(
    title: &str,
    kind: &'static str,
    head: String,
    body: String,
    summary: (usize, usize, f64, f64),
    points: Vec<ScatterPoint>,
    shape: Option<ModeShape3d>,
) -> Result<String> {
    let data = PageData {
        kind,
        n_unstable: summary.0,
        n_modes: summary.1,
        min_damping_ratio: summary.2,
        frequency_at_min_hz: summary.3,
        points,
        shape,
    };
    page(
        title,
        &format!("<header><h1>{}</h1></header>\n<main>\n{head}{body}</main>\n<footer>Written by corrugation {}; self-contained, works offline.</footer>", escape(title), env!("CARGO_PKG_VERSION")),
        &data,
    )
}

/// The page of `corrugation stability --html`: `report` from `prepared` (with its mode
/// shapes: the CLI's [`crate::stability::ShareScope::AllModes`]).
pub fn stability_page(prepared: &PreparedAnalysis, report: &StabilityReport) -> Result<String> {
    let outcome = StabilityOutcome::from_report(report.clone());
    let v: Verdict = verdict(&outcome.verdict_input(report.operating_point.speed_mps));
    let mut head = sections::verdict_box(
        &v,
        report.n_unstable,
        report.modes.len(),
        report.min_damping_ratio,
        report.frequency_at_min_hz,
    );
    head.push_str(&section(
        "inputs",
        "Operating point and settings",
        &format!(
            "<p>Speed {} m/s ({} km/h).</p>\n{}{}",
            num(report.operating_point.speed_mps, 2),
            num(report.operating_point.speed_mps * 3.6, 1),
            sections::contacts_table(&report.contacts),
            sections::settings(&report.config, Some(&report.solve))
        ),
    ));
    let (body, points, shape) = analysis_sections(
        prepared,
        report,
        "Computed by the stability library in this process (corrugation stability).",
    );
    let body = body + &sections::warnings(&report.warnings);
    finish(
        "Wheelset–track stability",
        "stability",
        head,
        body,
        (
            report.n_unstable,
            report.modes.len(),
            report.min_damping_ratio,
            report.frequency_at_min_hz,
        ),
        points,
        shape,
    )
}

/// The page of `corrugation run --html` (and `--out DIR`'s report.html): `run` is the run's
/// report (either route), `library` the library's analysis of the same operating point
/// (`prepared`'s; on the in-process route the run's own).
pub fn run_page(
    run: &RunReport,
    prepared: &PreparedAnalysis,
    library: &StabilityReport,
) -> Result<String> {
    let s = &run.stability;
    let mut head = sections::verdict_box(
        &run.verdict,
        s.n_unstable,
        s.n_modes,
        s.min_damping_ratio,
        s.frequency_at_min_hz,
    );
    let c = &run.curve;
    head.push_str(&section(
        "inputs",
        "Curve, operating point and settings",
        &format!(
            "<p>Curve R {} m, {} km/h, cant {} mm, gauge {} mm; vehicle {}.</p>\n{}{}",
            num(c.radius_m, 0),
            num(c.speed_kmh, 1),
            num(c.cant_mm, 0),
            num(c.gauge_mm, 0),
            c.vehicle_file
                .as_ref()
                .map_or("the default A-type metro car".to_string(), |p| escape(
                    &p.display().to_string()
                )),
            sections::contacts_table(&library.contacts),
            sections::settings(&run.config, s.solve.as_ref().or(Some(&library.solve)))
        ),
    ));
    head.push_str(&section(
        "curving-table",
        "Quasi-static curving",
        &sections::curving_table(&run.curving),
    ));
    let provenance = match (&run.route, &run.fmu) {
        (Route::Fmu, Some(fmu)) => format!(
            "The verdict and the summary above are the FMU's ({}, {}). The FMU outputs only the unstable modes and no mode shape, so this spectrum, the unstable-mode table and the 3-D shape come from the stability library run in this process at the same operating point and configuration ({} modes, {} unstable; the FMU found {} and {}).",
            fmu.model_name,
            fmu.path.display(),
            library.modes.len(),
            library.n_unstable,
            s.n_modes,
            s.n_unstable
        ),
        _ => "Computed by the stability library in this process (corrugation run --in-process): the spectrum is the run's own.".to_string(),
    };
    let (body, points, shape) = analysis_sections(prepared, library, &provenance);
    let body = body + &sections::warnings(&s.warnings);
    finish(
        &format!(
            "Corrugation run: R {} m, {} km/h",
            num(c.radius_m, 0),
            num(c.speed_kmh, 0)
        ),
        "run",
        head,
        body,
        (
            s.n_unstable,
            s.n_modes,
            s.min_damping_ratio,
            s.frequency_at_min_hz,
        ),
        points,
        shape,
    )
}
