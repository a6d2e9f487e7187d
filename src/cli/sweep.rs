//! `corrugation sweep`: what-if study over the Cartesian product of parameter values, one CSV
//! row per point, resumable (the engine is [`crate::sweep`]).

use std::path::PathBuf;

use clap::Args;
use corrugation_vehicle::vehicle::Vehicle;

use crate::sweep::{parse_specs, run_to_csv, CsvSummary, Sweep};

use super::model_args::ModelArgs;
use super::{to_json, CliError, CliResult};

/// The long help of `corrugation sweep`.
pub const LONG_ABOUT: &str = "\
What-if sweep: the stability of the leading wheelset and the track over the Cartesian product
of parameter values, one CSV row per point.

Each PARAM=VALUES gives a parameter and its values: a comma-separated list of numbers and
ranges start:stop:step (stop included), e.g. radius-m=200:800:50, traction-angle-deg=0,15,30,
KRV=5e7:1.2e8:1e7, mu=0.2:0.4:0.1,0.6. A single value fixes a parameter. The points run as
nested loops over the parameters in the order given, the first varying slowest; that is the
row order of the CSV.

The operating point:
  without --from-curve  the `stability` defaults (the paper's Fig. 4 point: δ 37.02° / 1.53°,
                        lateral saturated creep, both lateral creep signs +1, normal forces
                        from the wheelset's equilibrium under the configured suspension forces);
  with --from-curve     the leading wheelset of the vehicle's quasi-static curving solution on
                        the curve radius-m, speed-kmh, cant-mm, curve-mu (defaults: R 300 m,
                        70 km/h, 100 mm cant, the vehicle's μ): per wheel δ, N, traction angle,
                        creep signs and saturation of the principal contact point.
Operating-point parameters then override single fields of that point (traction-angle-deg
sets both wheels; traction-angle-high-deg / -low-deg override it per wheel).

Parameters:
  curve (need --from-curve): radius-m, cant-mm, curve-mu; speed-kmh (the curve's speed with
    --from-curve, and always the speed of the corrugation wavelength v/f)
  operating point: contact-angle-high-deg, contact-angle-low-deg (a new model per value);
    normal-force-high-n, normal-force-low-n, traction-angle-deg, traction-angle-high-deg,
    traction-angle-low-deg, lateral-creep-sign-high, lateral-creep-sign-low,
    longitudinal-creep-sign-high, longitudinal-creep-sign-low, saturation-high,
    saturation-low, mu (normal forces and friction state: the prepared model is reused)
  track: KRV, KRL, CRV, CRL, KSV, KSL, CSV, CSL, sleeper-spacing-m, track-length-m
  solver: f-min-hz, f-max-hz, f-extract-hz

Points that differ only in the friction state and the normal forces share one model (real
modes and projection) and cost one low-rank update of the complex eigenproblem each (tens of
milliseconds). Normal forces that are neither given nor from curving come from the wheelset's
equilibrium, which depends on the friction state: the points sharing a model take them from
its first point (the first value of each friction parameter), as the paper keeps the Fig. 4
loads through its traction-angle study; --equilibrium-per-point resolves them at every point
instead (on the same model).

CSV columns: the parameters (names with units), n_unstable, min_damping_ratio,
frequency_at_min_hz, wavelength_at_min_m, wheelset_share_at_min, high_rail_share_at_min,
low_rail_share_at_min, sleepers_share_at_min, the operating point as analysed (op_…: δ, N,
traction angles, signs, saturation of both wheels), with --from-curve the leading wheelset's
curve_lateral_displacement_mm, curve_angle_of_attack_mrad and per wheel (_high, _low)
curve_y_over_q, curve_nadal_margin, curve_flange_contact, curve_wear_number_…_n (Tγ) and
curve_friction_work_rate_…_w (H = μN·ψ·v), and error (empty, or why the point has no result,
e.g. a curve the solver cannot run).

Rows are written as points finish. Rerunning the same command resumes: finished rows are
kept, the rest computed, and the file is rewritten in sweep order, so an interrupted sweep
ends with the same CSV as an uninterrupted one (byte for byte with the same --jobs: the
parallel linear algebra splits its sums by the thread count, which moves the last digits). A
file written by a different sweep (other header, or other values/configuration per
FILE.sweep.json beside it) is refused.

Example: corrugation sweep traction-angle-deg=0:90:15 mu=0.3,0.4 --out fig10.csv";

/// Arguments of `corrugation sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Parameters and their values: NAME=v1,v2,… or NAME=start:stop:step (see --help).
    #[arg(required = true, value_name = "PARAM=VALUES")]
    parameters: Vec<String>,
    /// The CSV file (required); rerunning with the same file resumes.
    #[arg(long)]
    out: PathBuf,
    /// Take the operating point from the vehicle's curving solution (the leading wheelset).
    #[arg(long)]
    from_curve: bool,
    /// Vehicle description (TOML) for --from-curve; default the A-type metro car.
    #[arg(long)]
    vehicle: Option<PathBuf>,
    /// Threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Resolve equilibrium normal forces at every point (on the shared model).
    #[arg(long)]
    equilibrium_per_point: bool,
    /// Print a JSON summary on stdout instead of the text summary.
    #[arg(long)]
    json: bool,
    /// The model: --config, --fidelity, --wheel, --max-memory-gib.
    #[command(flatten)]
    model: ModelArgs,
}

/// Builds the sweep the arguments describe (all input checks, no solve).
pub fn sweep_of(args: &SweepArgs) -> Result<Sweep, CliError> {
    let specs = parse_specs(&args.parameters)?;
    let config = args.model.load(None)?;
    let mut sweep = Sweep::new(specs, config, args.from_curve);
    sweep.equilibrium_per_point = args.equilibrium_per_point;
    if let Some(path) = &args.vehicle {
        if !args.from_curve {
            return Err(CliError(
                "--vehicle is used by the curving solver: add --from-curve".into(),
            ));
        }
        sweep.vehicle = Vehicle::from_toml_file(path)?;
    }
    sweep.validate()?;
    Ok(sweep)
}

/// Runs the command.
pub fn run(args: &SweepArgs) -> CliResult {
    let sweep = sweep_of(args)?;
    let jobs = match args.jobs {
        Some(0) => return Err(CliError("--jobs must be at least 1".into())),
        Some(j) => j,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let summary = run_to_csv(&sweep, &args.out, jobs, true)?;
    if args.json {
        println!("{}", to_json(&summary)?);
    } else {
        print!("{}", text_summary(&summary));
    }
    Ok(())
}

/// The human-readable summary.
pub fn text_summary(s: &CsvSummary) -> String {
    let mut out = format!(
        "{} points ({} resumed, {} computed, {} model build(s)) in {:.1} s with {} thread(s) → {}\n",
        s.points,
        s.resumed,
        s.computed,
        s.model_builds,
        s.seconds,
        s.jobs,
        s.out.display()
    );
    out += &format!("{} point(s) with unstable modes", s.unstable_points);
    if let (Some(xi), Some(at)) = (s.least_damping_ratio, &s.least_damping_at) {
        out += &format!("; least damping ratio {xi:.5} at {at}");
    }
    out.push('\n');
    if s.failed > 0 {
        out += &format!(
            "{} point(s) without a result (see the error column)\n",
            s.failed
        );
    }
    out
}
