//! `corrugation route`: one verdict per curve of a line, ranked by corrugation risk, to a
//! resumable CSV (the engine is [`crate::route`] on [`crate::sweep`]'s).

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use corrugation_vehicle::vehicle::Vehicle;
use serde::Serialize;

use crate::route::input::RowDefaults;
use crate::route::result::{by_risk, rank_by_risk, table, RouteCurve};
use crate::route::Route;
use crate::sweep::{run_to_csv, CsvSummary};

use super::model_args::ModelArgs;
use super::{finite, to_json, CliError, CliResult};
use crate::report::route::RouteRowView;

/// The long help of `corrugation route`.
pub const LONG_ABOUT: &str = "\
Corrugation along a whole line: one verdict per curve, ranked by corrugation risk.

FILE is a CSV with one curve per row and a header naming its columns (any order):
  name, radius_m, cant_mm, speed_kmh   required
  mu                                   friction coefficient of the curving and the stability
                                       model (default --mu, else the vehicle's, 0.4)
  gauge_mm                             track gauge on the curve (default --gauge-mm, 1440)
  wheel_profile, rail_profile          contact profiles: LM / CHN60 or .prw/.prr/.csv files
  vehicle                              vehicle TOML (default --vehicle, else the A-type metro)
File names are relative to FILE's directory; an empty cell takes the default; lines starting
with # are comments. Example: examples/routes/metro_line.csv.

Per curve: the vehicle's quasi-static curving (leading wheelset: lateral displacement y,
angle of attack, per wheel Y/Q and its margin to the Nadal limit, flange contact, the wear
number Tγ and the paper's friction work rate H = μN·ψ·v), then the complex eigenvalue
stability of the leading wheelset's operating point: unstable modes, the least damping ratio
ξ_min with its frequency f and the corrugation wavelength v/f, the rail prone to corrugation
and the instability margin ξ_min − threshold (threshold −1e−6; < 0: unstable).

Risk ranking (printed table, --sort risk, the JSON's risk_rank): lowest ξ_min first (the
least damped, most unstable curve is the most likely to corrugate), then the instability
margin, then more unstable modes, then the input order. Rows with an error are not ranked.

Output: --out FILE.csv, one row per curve in input order: row, the input cells as written,
curve_mu, n_unstable, min_damping_ratio, frequency_at_min_hz, wavelength_at_min_m, the mode's
energy shares, prone_rail, instability_margin, the operating point (op_…), the curving
summary (curve_…: y, angle of attack, Y/Q, Nadal margin, flange contact, Tγ, H per wheel) and
error. A bad row (a value that is not a number, radius <= 0, an unreadable profile or vehicle
file, a curve the curving cannot solve) gets its reason in the error column and the other
curves go on; an unknown column or a missing required one stops before any work.

Rows are written as curves finish (in parallel, --jobs threads). Rerunning the same command
resumes: finished rows are kept, the rest computed, and the file ends in input order, the
same as an uninterrupted run. A file written for another line or configuration (FILE.csv and
its fingerprint FILE.csv.route.json) is refused. Progress goes to stderr.

Exit status: 0 every curve has a verdict, 1 some row has an error (see the error column), 2
bad input (nothing computed).

Example: corrugation route examples/routes/metro_line.csv --out metro.csv --sort risk";

/// How to order the printed table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SortOrder {
    /// Input order.
    Input,
    /// Most corrugation-prone first.
    Risk,
}

/// Arguments of `corrugation route`.
#[derive(Args, Debug)]
pub struct RouteArgs {
    /// The line: a CSV with one curve per row (see --help for the columns).
    file: PathBuf,
    /// The result CSV (required); rerunning with the same file resumes.
    #[arg(long)]
    out: PathBuf,
    /// Default vehicle (TOML) of rows without a `vehicle` cell.
    #[arg(long)]
    vehicle: Option<PathBuf>,
    /// Default μ of rows without a `mu` cell (curving and stability).
    #[arg(long, allow_negative_numbers = true)]
    mu: Option<f64>,
    /// Default track gauge of rows without a `gauge_mm` cell (mm).
    #[arg(long, default_value_t = 1440.0, allow_negative_numbers = true)]
    gauge_mm: f64,
    /// Threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Order of the printed table.
    #[arg(long, value_enum, default_value_t = SortOrder::Input)]
    sort: SortOrder,
    /// Print the report (summary and curves) as JSON on stdout instead of the table.
    #[arg(long)]
    json: bool,
    /// Also write the line's report as one self-contained HTML page (works offline): the
    /// curves ranked and coloured by margin, ξ_min per curve, the wavelength against speed.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// The model: --config, --fidelity, --wheel, --max-memory-gib.
    #[command(flatten)]
    model: ModelArgs,
}

/// The report of `corrugation route --json`.
#[derive(Debug, Clone, Serialize)]
pub struct RouteReport {
    /// The line file.
    pub file: PathBuf,
    /// What the CSV run did.
    pub summary: CsvSummary,
    /// Every curve in input order, with its risk rank.
    pub curves: Vec<RouteCurve>,
    /// Curve names from the most to the least corrugation-prone (ranked rows only).
    pub ranking: Vec<String>,
    /// How the ranking is made.
    pub risk_definition: &'static str,
}

/// The ranking rule in words.
pub const RISK_DEFINITION: &str = "lowest min_damping_ratio first, then the lower instability_margin, then more unstable modes, then input order; rows with an error are not ranked";

/// Builds the route the arguments describe (all input checks, no solve).
pub fn route_of(args: &RouteArgs) -> Result<Route, CliError> {
    let config = args.model.load(None)?;
    let vehicle = match &args.vehicle {
        Some(path) => Vehicle::from_toml_file(path)?,
        None => Vehicle::default(),
    };
    let mu = args.mu.map(|m| finite("--mu", m)).transpose()?;
    if let Some(mu) = mu {
        if !(0.0..0.5).contains(&mu) {
            return Err(CliError(format!("--mu {mu} must lie in [0, 0.5)")));
        }
    }
    let gauge_mm = finite("--gauge-mm", args.gauge_mm)?;
    let defaults = RowDefaults {
        vehicle,
        vehicle_file: args.vehicle.clone(),
        mu,
        gauge_mm,
    };
    Ok(Route::from_file(&args.file, config, defaults)?)
}

/// The curves of a finished CSV run, ranked.
pub fn curves_of(summary: &CsvSummary) -> Vec<RouteCurve> {
    let mut curves: Vec<RouteCurve> = summary
        .rows
        .iter()
        .map(|f| RouteCurve::from_fields(&summary.columns, f))
        .collect();
    rank_by_risk(&mut curves);
    curves
}

/// Runs the command.
pub fn run(args: &RouteArgs) -> CliResult {
    let route = route_of(args)?;
    let jobs = match args.jobs {
        Some(0) => return Err(CliError("--jobs must be at least 1".into())),
        Some(j) => j,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    if let Some(path) = &args.html {
        super::check_parent("--html", path)?;
    }
    let summary = run_to_csv(&route, &args.out, jobs, true)?;
    let curves = curves_of(&summary);
    let failed = summary.failed;
    let ranked = by_risk(&curves);
    if let Some(path) = &args.html {
        let rows: Vec<RouteRowView> = ranked.iter().map(|c| row_view(c)).collect();
        let title = args.file.display().to_string();
        let page = crate::report::route::page(&rows, &title)?;
        super::write_file(path, &page)?;
    }
    if args.json {
        let report = RouteReport {
            file: args.file.clone(),
            ranking: ranked
                .iter()
                .filter(|c| c.risk_rank.is_some())
                .map(|c| c.name.clone())
                .collect(),
            summary,
            curves: curves.clone(),
            risk_definition: RISK_DEFINITION,
        };
        println!("{}", to_json(&report)?);
    } else {
        let ordered: Vec<&RouteCurve> = match args.sort {
            SortOrder::Input => curves.iter().collect(),
            SortOrder::Risk => ranked.clone(),
        };
        print!("{}", text_summary(&summary, &ranked));
        print!("{}", table(&ordered));
    }
    let _ = std::io::stdout().flush();
    if failed > 0 {
        eprintln!("route: {failed} curve(s) without a verdict (see the error column)");
        std::process::exit(1);
    }
    Ok(())
}

/// The lines above the table: what ran, and the riskiest curves.
pub fn text_summary(s: &CsvSummary, ranked: &[&RouteCurve]) -> String {
    let mut out = format!(
        "{} curves ({} resumed, {} computed, {} model build(s)) in {:.1} s with {} thread(s) → {}\n",
        s.points,
        s.resumed,
        s.computed,
        s.model_builds,
        s.seconds,
        s.jobs,
        s.out.display()
    );
    out += &format!("{} curve(s) with unstable modes", s.unstable_points);
    if s.failed > 0 {
        out += &format!(", {} without a verdict (error column)", s.failed);
    }
    out.push('\n');
    let top: Vec<String> = ranked
        .iter()
        .filter(|c| c.risk_rank.is_some())
        .take(3)
        .map(|c| {
            format!(
                "{} (ξ_min {}{})",
                c.name,
                c.min_damping_ratio
                    .map_or("-".into(), crate::run::verdict::format_damping_ratio),
                c.prone_rail
                    .as_deref()
                    .map_or(String::new(), |r| format!(", {r} rail"))
            )
        })
        .collect();
    if !top.is_empty() {
        out += &format!("most corrugation-prone: {}\n", top.join("; "));
    }
    out += "risk: lowest ξ_min first, then instability margin, then more unstable modes\n\n";
    out
}

/// A curve as the HTML route page shows it. The rows go to the page in `route`'s risk order;
/// the page's own ordering (ascending ξ_min, failed rows last) is a stable sort, so it keeps
/// the ties as `route` broke them.
fn row_view(c: &RouteCurve) -> RouteRowView {
    let missing = |what: &str| format!("no {what} in the row");
    let error = c.error.clone().or_else(|| {
        [
            (c.radius_m, "radius"),
            (c.cant_mm, "cant"),
            (c.speed_kmh, "speed"),
        ]
        .iter()
        .find(|(v, _)| v.is_none())
        .map(|(_, what)| missing(what))
    });
    RouteRowView {
        name: c.name.clone(),
        radius_m: c.radius_m.unwrap_or(0.0),
        cant_mm: c.cant_mm.unwrap_or(0.0),
        speed_kmh: c.speed_kmh.unwrap_or(0.0),
        prone_rail: c.prone_rail.clone(),
        frequency_hz: c.frequency_at_min_hz,
        wavelength_m: c.wavelength_at_min_m,
        min_damping_ratio: c.min_damping_ratio,
        margin: c.instability_margin.map(f64::abs),
        error,
    }
}
