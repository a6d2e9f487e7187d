//! `corrugation run`: curve → curving → the leading wheelset's operating point → the
//! `WheelsetTrackStability` FMU (or the library, `--in-process`) → stability report and
//! verdict. The pipeline is [`crate::run`]; this module locates (and if needed packages) the
//! FMU, prints and writes the report.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use corrugation_vehicle::vehicle::{Curve, Vehicle};

use super::fmu::{default_fmu_path, exe_context, locate_cdylib, FMU_FILE_NAME};
use super::model_args::ModelArgs;
pub use super::run_output::{curving_csv, damping_svg, modes_csv};
use super::stability::progress_on_stderr;
use super::{check_parent, finite, to_json, write_file, CliError, CliResult};
use crate::fmi::package::package;
use crate::report::run_page;
use crate::run::{
    analyse_in_process, analyse_with_fmu, verdict, CurveInput, FmuRequest, Route, RunReport,
    StabilityOutcome,
};
use crate::stability::curving_point::{check_contact_positions, CONTACT_POSITION_TOLERANCE_MM};
use crate::stability::{
    curve_operating_point, CurvedPoint, PreparedAnalysis, StabilityConfig, StabilityReport,
};

/// The long help of `corrugation run`.
pub const LONG_ABOUT: &str = "\
End to end: is the leading wheelset on this curve prone to friction-induced vibration, and
which rail would corrugate at what wavelength?

The route:
  1. the curve (R, v, cant) → quasi-static curving of the vehicle, as `corrugation curve`
     (--vehicle FILE.toml for another car; the curving uses the vehicle's own μ);
  2. the leading wheelset's operating point: per wheel the principal contact's angle δ,
     normal force N, the direction of its creep force (traction angle α, lateral and
     longitudinal signs) and saturation |F|/(μN); the speed;
  3. its stability, as `corrugation stability` at that point: through the FMI 2.0 FMU
     WheelsetTrackStability.fmu loaded by our own FMI host (--fmu PATH, else
     target/fmu/WheelsetTrackStability.fmu in the workspace, packaged first as
     `corrugation fmu` does, said on stderr, when it is missing or older than
     libcorrugation_fmu.so, found beside this executable or in its deps/ folder, where
     `cargo build --release` at the workspace root puts it; cargo is not run by this
     command), or with --in-process by the library in this process;
  4. the report: the curving table, the operating point, the unstable modes, and a verdict
     in words: which rail is prone to corrugation, the corrugation wavelength v/f of the
     least-damped unstable mode, and how far ξ is from the stability limit.

What each route reports. Through the FMU: what the FMU outputs, that is the numbers of
unstable and of all modes in the band, ξ, f, v/f and the two rail energy shares of the
least-damped mode, and the first K = 10 unstable modes (f, ξ, rail shares); the FMU's
warnings become the report's. With --in-process: the library's full report, every mode in the
band with all its energy shares (high and low wheel, axle, rails, sleepers), the linearised
contacts and the solver statistics. Both run the same solver on the same input and agree to
rounding. A mode whose energy lies mostly in a wheel (rails < 20 %) is named after that
wheel (in-process) or after the side whose rail takes more (FMU), the corrugation following
on the rail under it.

Defaults: the paper's curve, R 300 m, 70 km/h, 100 mm cant, gauge 1440 mm; the A-type metro
car; the stability model's defaults (beam fidelity, μ 0.4, 12 m of track, band 50–1200 Hz).
--config FILE.toml (the format of `corrugation stability --config`) is read here and handed
to the FMU as its configFile parameter (absolute path); --mu and --fidelity override it on
both routes.

Output: the text report, or with --json the report as JSON on stdout (route, fmu, curve,
curving {wheelsets, …}, operating_point, config, n_unstable, n_modes, min_damping_ratio,
frequency_at_min_hz, wavelength_at_min_m, low_rail_share_at_min, high_rail_share_at_min,
unstable_modes, modes (every mode; null through the FMU), verdict {stable, prone_rail,
wavelength_m, margin, text}, warnings, seconds). --out DIR writes DIR/report.json,
DIR/curving.csv (one row per wheelset and wheel), DIR/modes.csv (every mode in-process, the
unstable modes the FMU reports otherwise), DIR/damping.svg (ξ against f) and DIR/report.html
(the page of --html FILE: one self-contained HTML page with the verdict, the inputs, the
curving table, the profiles, ξ against f of every mode and the least-damped unstable mode in
3-D; through the FMU, whose outputs hold neither every mode nor a shape, the page's spectrum
and shape come from the library run in this process as well, and the page says so).

Time: under a minute at the defaults on two cores; component modes are cached on disk
($CORRUGATION_CACHE_DIR, else ~/.cache/corrugation), so repeated runs are faster.

Examples:
  corrugation run
  corrugation run --radius-m 250 --speed-kmh 60 --out results/
  corrugation run --in-process --json > report.json
  corrugation run --fmu elsewhere/WheelsetTrackStability.fmu --config small.toml";

/// Arguments of `corrugation run` (see [`LONG_ABOUT`]).
#[derive(Args, Debug)]
pub struct RunArgs {
    /// Curve radius (m).
    #[arg(long, default_value_t = 300.0, allow_negative_numbers = true)]
    radius_m: f64,
    /// Vehicle speed (km/h).
    #[arg(long, default_value_t = 70.0, allow_negative_numbers = true)]
    speed_kmh: f64,
    /// Cant (superelevation) of the high rail (mm).
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    cant_mm: f64,
    /// Track gauge on the curve, widening included (mm).
    #[arg(long, default_value_t = 1440.0, allow_negative_numbers = true)]
    gauge_mm: f64,
    /// Vehicle description (TOML; any key overrides the default A-type metro car).
    #[arg(long, value_name = "FILE.toml")]
    vehicle: Option<PathBuf>,
    /// Friction coefficient μ of the stability model [default: the configuration's, 0.4].
    #[arg(long, allow_negative_numbers = true)]
    mu: Option<f64>,
    /// The FMU to use [default: target/fmu/WheelsetTrackStability.fmu, packaged if missing].
    #[arg(long, value_name = "PATH", conflicts_with = "in_process")]
    fmu: Option<PathBuf>,
    /// Run the stability library in this process instead of the FMU (the full report).
    #[arg(long)]
    in_process: bool,
    /// Print the report as JSON on stdout instead of the text.
    #[arg(long)]
    json: bool,
    /// Also write report.json, curving.csv, modes.csv, damping.svg and report.html into this
    /// directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Also write the report as one self-contained HTML page (works offline): verdict,
    /// inputs, curving table, profiles with the contacts, ξ against f of every mode, the
    /// least-damped unstable mode in 3-D. Through the FMU, the page's spectrum and mode shape
    /// come from the library run in this process as well (the FMU outputs neither).
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// The model: --config, --fidelity, --wheel, --max-memory-gib.
    #[command(flatten)]
    model: ModelArgs,
}

impl RunArgs {
    /// Parses the arguments of `corrugation run` (those after `run`) as the command line does;
    /// a parse error is its first line.
    pub fn parse_from<I, T>(args: I) -> Result<RunArgs, CliError>
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        use clap::Parser as _;
        #[derive(clap::Parser)]
        struct Run {
            #[command(flatten)]
            args: RunArgs,
        }
        let argv = std::iter::once(std::ffi::OsString::from("run"))
            .chain(args.into_iter().map(Into::into));
        Run::try_parse_from(argv)
            .map(|run| run.args)
            .map_err(|e| CliError(e.to_string().lines().next().unwrap_or("").to_string()))
    }
}

/// The FMU to use: `--fmu PATH`, else the workspace's target/fmu/WheelsetTrackStability.fmu,
/// packaged first (as `corrugation fmu`) when it is missing or older than the cdylib, which is
/// found as `corrugation fmu` finds it ([`locate_cdylib`], no cargo at run time; `cargo run
/// --release` builds it with this executable). Returns the path and whether it was packaged
/// now.
fn locate_fmu(given: Option<&Path>) -> Result<(PathBuf, bool), CliError> {
    if let Some(path) = given {
        return if path.is_file() {
            Ok((path.to_path_buf(), false))
        } else {
            Err(CliError(format!("--fmu {}: no such file", path.display())))
        };
    }
    let (exe_dir, root) = exe_context();
    let Some(root) = root else {
        return Err(CliError(format!(
            "no --fmu given and no corrugation workspace above this executable to find target/fmu/{FMU_FILE_NAME} in: pass --fmu PATH or --in-process"
        )));
    };
    let path = default_fmu_path(Some(&root));
    let so = locate_cdylib(None, exe_dir.as_deref())?;
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let reason = match (modified(&path), modified(&so)) {
        (None, _) => "not found",
        (Some(fmu), Some(so)) if so > fmu => "older than the corrugation-fmu library",
        _ => return Ok((path, false)),
    };
    eprintln!(
        "{} {reason}: packaging it as `corrugation fmu` does",
        path.display()
    );
    let report = package(&so, &path).map_err(|e| CliError(e.to_string()))?;
    eprintln!(
        "wrote {} ({} variables) from {}",
        report.fmu.display(),
        report.variables,
        so.display()
    );
    Ok((path, true))
}

/// Runs the pipeline the arguments describe and returns its report (nothing printed on
/// stdout; progress and packaging notes on stderr). Cheap input checks come first.
pub fn report(args: &RunArgs) -> Result<RunReport, CliError> {
    report_and_library(args, false).map(|(report, _)| report)
}

/// The library's analysis of a run's operating point: the model and its full report (every
/// mode, the unstable mode shapes), for the HTML page.
pub struct LibraryRun {
    /// The prepared model.
    pub prepared: PreparedAnalysis,
    /// Its report at the configuration's μ.
    pub report: StabilityReport,
}

/// [`report`], and with `library` also the library's analysis of the same operating point:
/// on the in-process route the run's own, through the FMU a second analysis in this process
/// (timed as `seconds.page_library`).
pub fn report_and_library(
    args: &RunArgs,
    library: bool,
) -> Result<(RunReport, Option<LibraryRun>), CliError> {
    let started = Instant::now();
    let curve = Curve {
        radius_m: finite("--radius-m", args.radius_m)?,
        speed_mps: finite("--speed-kmh", args.speed_kmh)? / 3.6,
        cant_m: finite("--cant-mm", args.cant_mm)? * 1e-3,
        gauge_m: finite("--gauge-mm", args.gauge_mm)? * 1e-3,
        ..Curve::paper()
    };
    let vehicle = match &args.vehicle {
        Some(path) => Vehicle::from_toml_file(path)?,
        None => Vehicle::default(),
    };
    let mut config = args.model.load(args.mu)?;
    adopt_vehicle_profiles(&mut config, &vehicle)?;
    let config_file = args
        .model
        .config
        .as_deref()
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf()));
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError(format!("--out {}: {e}", dir.display())))?;
    }
    if let Some(path) = args.fmu.as_deref().filter(|p| !p.is_file()) {
        return Err(CliError(format!("--fmu {}: no such file", path.display())));
    }
    let mut seconds = BTreeMap::new();
    let t = Instant::now();
    let CurvedPoint {
        op,
        solution,
        report: curving,
    } = curve_operating_point(&vehicle, &curve, config.mu)?;
    seconds.insert("curving".to_string(), t.elapsed().as_secs_f64());
    let contact_positions = check_contact_positions(&config, &op, &solution)?;

    let fmu = if args.in_process {
        None
    } else {
        let t = Instant::now();
        let located = locate_fmu(args.fmu.as_deref())?;
        if located.1 {
            seconds.insert("packaging".to_string(), t.elapsed().as_secs_f64());
        }
        Some(located)
    };

    let t = Instant::now();
    let mut library_run = None;
    let (route, stability, fmu_info, fmu_packaged) = match &fmu {
        None if library => {
            let mut progress = progress_on_stderr(Instant::now());
            let prepared =
                PreparedAnalysis::new(&config, &op, &mut progress).map_err(CliError::from)?;
            let report = prepared.analyse(&op).map_err(CliError::from)?;
            super::end_progress_line();
            let outcome = StabilityOutcome::from_report(report.clone());
            library_run = Some(LibraryRun { prepared, report });
            (Route::InProcess, outcome, None, false)
        }
        None => {
            let mut progress = progress_on_stderr(Instant::now());
            let outcome = analyse_in_process(&config, &op, &mut progress);
            super::end_progress_line();
            (Route::InProcess, outcome?, None, false)
        }
        Some((path, packaged)) => {
            if std::io::stderr().is_terminal() {
                eprintln!("analysing through {} …", path.display());
            }
            let request = FmuRequest {
                fmu: path,
                config_file: config_file.as_deref(),
                mu: args.mu,
                fidelity: args.model.fidelity,
                wheel: args.model.wheel.as_deref(),
            };
            let (outcome, info) = analyse_with_fmu(&request, &config, &op)?;
            (Route::Fmu, outcome, Some(info), *packaged)
        }
    };
    seconds.insert("stability".to_string(), t.elapsed().as_secs_f64());
    if library && library_run.is_none() {
        let t = Instant::now();
        if std::io::stderr().is_terminal() {
            eprintln!("the page's spectrum and mode shape: analysing in this process as well …");
        }
        let mut progress = progress_on_stderr(Instant::now());
        let prepared =
            PreparedAnalysis::new(&config, &op, &mut progress).map_err(CliError::from)?;
        let report = prepared.analyse(&op).map_err(CliError::from)?;
        library_run = Some(LibraryRun { prepared, report });
        seconds.insert("page_library".to_string(), t.elapsed().as_secs_f64());
    }
    let mut stability = stability;
    for (side, check) in ["high", "low"].iter().zip(&contact_positions) {
        if check.difference_mm() > CONTACT_POSITION_TOLERANCE_MM {
            stability.warnings.push(format!(
                "the {side} wheel's contact angle alone would place its contact at {:.1} mm on \
                 the wheel profile, the curving's is at {:.1} mm (analysed at the curving's)",
                check.model_wheel_position_mm, check.curving_wheel_position_mm
            ));
        }
    }
    let verdict = verdict(&stability.verdict_input(op.speed_mps));
    seconds.insert("total".to_string(), started.elapsed().as_secs_f64());
    let run = RunReport {
        route,
        fmu: fmu_info,
        fmu_packaged,
        curve: CurveInput {
            radius_m: curve.radius_m,
            speed_kmh: args.speed_kmh,
            cant_mm: args.cant_mm,
            gauge_mm: args.gauge_mm,
            vehicle_file: args.vehicle.clone(),
        },
        curving,
        operating_point: op,
        contact_positions,
        config_file,
        config,
        stability,
        verdict,
        seconds,
    };
    Ok((run, library_run))
}

/// The stability model places the contacts on the profiles the vehicle ran on: `config`
/// takes the vehicle's wheel and rail profiles; a configuration that names other profiles
/// than the built-in defaults and the vehicle's is an error.
fn adopt_vehicle_profiles(config: &mut StabilityConfig, vehicle: &Vehicle) -> Result<(), CliError> {
    let defaults = StabilityConfig::default();
    for (key, own, default, vehicles) in [
        (
            "wheel_profile",
            &mut config.wheel_profile,
            &defaults.wheel_profile,
            &vehicle.contact.wheel_profile,
        ),
        (
            "rail_profile",
            &mut config.rail_profile,
            &defaults.rail_profile,
            &vehicle.contact.rail_profile,
        ),
    ] {
        if own != default && own != vehicles {
            return Err(CliError(format!(
                "the stability configuration's {key} {own:?} differs from the vehicle's \
                 {vehicles:?}: the contacts must sit on the profiles the curving used"
            )));
        }
        own.clone_from(vehicles);
    }
    config.validate().map_err(CliError::from)
}

/// Runs the command.
pub fn run(args: &RunArgs) -> CliResult {
    if let Some(path) = &args.html {
        check_parent("--html", path)?;
    }
    let want_page = args.html.is_some() || args.out.is_some();
    let (report, library) = report_and_library(args, want_page)?;
    let json = to_json(&report)?;
    let page = match &library {
        Some(l) => Some(run_page(&report, &l.prepared, &l.report)?),
        None => None,
    };
    if let Some((path, page)) = args.html.as_ref().zip(page.as_ref()) {
        write_file(path, page)?;
    }
    if let Some(dir) = &args.out {
        write_file(&dir.join("report.json"), &(json.clone() + "\n"))?;
        write_file(&dir.join("curving.csv"), &curving_csv(&report.curving))?;
        write_file(&dir.join("modes.csv"), &modes_csv(&report))?;
        write_file(&dir.join("damping.svg"), &damping_svg(&report))?;
        if let Some(page) = &page {
            write_file(&dir.join("report.html"), page)?;
        }
    }
    if args.json {
        println!("{json}");
        for warning in &report.stability.warnings {
            eprintln!("warning: {warning}");
        }
    } else {
        print!("{}", text(&report));
    }
    if let Some(dir) = &args.out {
        let note = format!(
            "wrote report.json, curving.csv, modes.csv, damping.svg and report.html to {}",
            dir.display()
        );
        if args.json {
            eprintln!("{note}");
        } else {
            println!("{note}");
        }
    }
    Ok(())
}

fn sign(s: f64) -> &'static str {
    if s < 0.0 {
        "-1"
    } else {
        "+1"
    }
}

/// The text report: curving table, operating point, unstable modes, warnings, verdict.
pub fn text(r: &RunReport) -> String {
    let mut out = r.curving.table();
    let op = &r.operating_point;
    let _ = writeln!(
        out,
        "\nleading wheelset → operating point at {:.2} m/s ({} km/h):",
        op.speed_mps, r.curve.speed_kmh
    );
    for (side, w) in [("high", &op.high), ("low", &op.low)] {
        let _ = writeln!(
            out,
            "  {side:<4} wheel: δ {:6.2}°  N {:7.2} kN  α {:5.1}°  lateral sign {}  longitudinal sign {}  saturation {:.3}",
            w.contact_angle_rad.to_degrees(),
            w.normal_force.given().unwrap_or(f64::NAN) / 1e3,
            w.traction_angle_rad.to_degrees(),
            sign(w.lateral_creep.value()),
            sign(w.longitudinal_creep.value()),
            w.saturation
        );
    }
    let s = &r.stability;
    let c = &r.config;
    let how = match (&r.fmu, &s.solve) {
        (Some(fmu), _) => format!("through {} ({})", fmu.model_name, fmu.path.display()),
        (None, Some(solve)) => format!(
            "in this process ({} DOF, {} real modes to {} Hz)",
            solve.dof, solve.real_modes, c.solver.f_extract_hz
        ),
        (None, None) => "in this process".to_string(),
    };
    let _ = writeln!(
        out,
        "\nstability {how}: {} fidelity, μ {}, {} m of track, {} modes in {}–{} Hz",
        format!("{:?}", c.fidelity).to_lowercase(),
        c.mu,
        c.track.track_length_m,
        s.n_modes,
        s.band_hz[0],
        s.band_hz[1]
    );
    if s.n_unstable == 0 {
        let _ = writeln!(out, "  no unstable mode");
    } else if let Some(modes) = &s.modes {
        let _ = writeln!(
            out,
            "  unstable modes (energy shares):\n  {:>9} {:>10} {:>8} {:>9} {:>9} {:>10} {:>9} {:>6} {:>8}",
            "f Hz", "ξ", "λ_c mm", "low rail", "high rail", "high wheel", "low wheel", "axle", "sleepers"
        );
        for m in modes.iter().filter(|m| m.unstable) {
            let share = |name: &str| m.component_shares.get(name).copied().unwrap_or(f64::NAN);
            let _ = writeln!(
                out,
                "  {:>9.2} {:>10.5} {:>8.1} {:>9.3} {:>9.3} {:>10.3} {:>9.3} {:>6.3} {:>8.3}",
                m.frequency_hz,
                m.damping_ratio,
                m.wavelength_m * 1e3,
                share("low rail"),
                share("high rail"),
                share("high wheel"),
                share("low wheel"),
                share("axle"),
                share("sleepers")
            );
        }
    } else {
        let _ = writeln!(
            out,
            "  unstable modes (the FMU's outputs):\n  {:>9} {:>10} {:>8} {:>9} {:>9}",
            "f Hz", "ξ", "λ_c mm", "low rail", "high rail"
        );
        for m in &s.unstable_modes {
            let _ = writeln!(
                out,
                "  {:>9.2} {:>10.5} {:>8.1} {:>9.3} {:>9.3}",
                m.frequency_hz,
                m.damping_ratio,
                m.wavelength_m * 1e3,
                m.low_rail_share,
                m.high_rail_share
            );
        }
        if !s.unstable_modes_complete {
            let _ = writeln!(
                out,
                "  (the FMU reports the first {} of the {} unstable modes; --in-process lists all)",
                s.unstable_modes.len(),
                s.n_unstable
            );
        }
    }
    for warning in &s.warnings {
        let _ = writeln!(out, "warning: {warning}");
    }
    let _ = writeln!(out, "\n{}", r.verdict.text);
    out
}
