//! `corrugation fmu`: packages the `corrugation-fmu` cdylib as the FMI 2.0 co-simulation FMU
//! `WheelsetTrackStability.fmu` and the `corrugation-fmu-curving` cdylib as
//! `VehicleCurving.fmu` (see [`crate::fmi::package`]).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use clap::Args;

use super::{to_json, CliError, CliResult};
use crate::fmi::package::{package, PackageReport, CDYLIB_FILE_NAME, CURVING_CDYLIB_FILE_NAME};

/// The long help of `corrugation fmu`.
pub const LONG_ABOUT: &str = "\
Build the FMI 2.0 co-simulation FMUs WheelsetTrackStability.fmu and VehicleCurving.fmu
(DESIGN §6).

Packs the corrugation-fmu shared library (libcorrugation_fmu.so) with the modelDescription.xml
and documentation/index.html it generates into a .fmu archive:
  modelDescription.xml
  binaries/linux64/WheelsetTrackStability.so
  documentation/index.html
and likewise the corrugation-fmu-curving library (libcorrugation_fmu_curving.so) into
VehicleCurving.fmu (binaries/linux64/VehicleCurving.so). Each written archive is then opened as
an FMI host would (extraction, model description, all 34 FMI functions) before the command
succeeds.

Without --so / --curving-so, the libraries next to this executable are used (target/release/
for `cargo run --release`); if one is missing and this executable belongs to a build of the
corrugation workspace, `cargo build --release -p corrugation-fmu -p corrugation-fmu-curving`
runs first (said on stderr).

Use the FMU from Python with fmpy (pip install fmpy):
  from fmpy import simulate_fmu
  simulate_fmu(\"target/fmu/WheelsetTrackStability.fmu\", stop_time=1.0, output_interval=1.0,
               start_values={\"tractionAngleHigh\": 30.0}, output=[\"nUnstable\", \"minDampingRatio\"])
or from Rust with corrugation::fmi::Fmu::open. Variables: docs/fmu.md.

Examples:
  corrugation fmu                      # → target/fmu/WheelsetTrackStability.fmu, VehicleCurving.fmu
  corrugation fmu --out my.fmu --json  # {\"fmu\": ..., \"guid\": ..., \"variables\": n, \"curving\": {...}}
  corrugation fmu --so path/to/libcorrugation_fmu.so --curving-so path/to/libcorrugation_fmu_curving.so";

/// Arguments of `corrugation fmu` (see [`LONG_ABOUT`]).
#[derive(Args, Debug)]
pub struct FmuArgs {
    /// The corrugation-fmu shared library to package [default: libcorrugation_fmu.so next to
    /// this executable, built with cargo if missing].
    #[arg(long, value_name = "PATH")]
    so: Option<PathBuf>,
    /// Where to write the FMU [default: target/fmu/WheelsetTrackStability.fmu in the
    /// workspace, or ./WheelsetTrackStability.fmu outside it].
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
    /// The corrugation-fmu-curving shared library to package as VehicleCurving.fmu [default:
    /// libcorrugation_fmu_curving.so next to this executable, built with cargo if missing].
    #[arg(long, value_name = "PATH")]
    curving_so: Option<PathBuf>,
    /// Where to write the curving FMU [default: target/fmu/VehicleCurving.fmu in the
    /// workspace, or ./VehicleCurving.fmu outside it].
    #[arg(long, value_name = "PATH")]
    curving_out: Option<PathBuf>,
    /// Print {"fmu": path, "guid": ..., "variables": n, "curving": {the same for
    /// VehicleCurving.fmu}} on stdout instead of sentences.
    #[arg(long)]
    json: bool,
}

/// The FMU's file name.
pub const FMU_FILE_NAME: &str = "WheelsetTrackStability.fmu";
/// The curving FMU's file name.
pub const CURVING_FMU_FILE_NAME: &str = "VehicleCurving.fmu";

/// A cargo package of the workspace that builds an FMU cdylib: (package, library target
/// name, file name of the cdylib).
type CdylibPackage = (&'static str, &'static str, &'static str);

/// The stability FMU's cdylib.
const STABILITY_PACKAGE: CdylibPackage = ("corrugation-fmu", "corrugation_fmu", CDYLIB_FILE_NAME);
/// The curving FMU's cdylib.
const CURVING_PACKAGE: CdylibPackage = (
    "corrugation-fmu-curving",
    "corrugation_fmu_curving",
    CURVING_CDYLIB_FILE_NAME,
);

/// The root of the corrugation workspace above `start` (a directory whose Cargo.toml has a
/// `[workspace]` and whose fmu/Cargo.toml is the corrugation-fmu package), if any.
pub fn workspace_root_above(start: &Path) -> Option<PathBuf> {
    start.ancestors().find_map(|dir| {
        let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).ok()?;
        let fmu = std::fs::read_to_string(dir.join("fmu").join("Cargo.toml")).ok()?;
        (manifest.contains("[workspace]") && fmu.contains("name = \"corrugation-fmu\""))
            .then(|| dir.to_path_buf())
    })
}

/// Runs `cargo build --release -p corrugation-fmu` in `root` and returns the cdylib cargo
/// reports (its progress goes to stderr; stdout stays clean for --json). Cargo rebuilds it
/// only when its sources changed, so this is also the freshness check.
pub fn build_cdylib(root: &Path) -> Result<PathBuf, CliError> {
    Ok(build_packages(root, &[STABILITY_PACKAGE])?.remove(0))
}

/// As [`build_cdylib`] for both FMUs in one cargo run: (stability, curving) cdylibs.
pub fn build_cdylibs(root: &Path) -> Result<(PathBuf, PathBuf), CliError> {
    let mut built = build_packages(root, &[STABILITY_PACKAGE, CURVING_PACKAGE])?;
    let curving = built.remove(1);
    Ok((built.remove(0), curving))
}

/// Builds the cdylibs of `packages` with one `cargo build --release` and returns them in order.
fn build_packages(root: &Path, packages: &[CdylibPackage]) -> Result<Vec<PathBuf>, CliError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut args = vec!["build", "--release"];
    for (package, _, _) in packages {
        args.extend(["-p", package]);
    }
    let shown = format!("cargo {}", args.join(" "));
    eprintln!(
        "running `{shown}` in {} (a no-op when it is up to date)",
        root.display()
    );
    let output = Command::new(&cargo)
        .args(&args)
        .arg("--message-format=json-render-diagnostics")
        .current_dir(root)
        .stdin(Stdio::null())
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| CliError(format!("cannot run cargo ({e}); pass --so PATH")))?;
    if !output.status.success() {
        return Err(CliError(format!("{shown} failed ({})", output.status)));
    }
    let messages: Vec<serde_json::Value> = String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| serde_json::from_str::<serde_json::Value>(line).ok())
        .collect();
    packages
        .iter()
        .map(|(package, target, file)| {
            messages
                .iter()
                .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == *target)
                .flat_map(|m| {
                    m["filenames"]
                        .as_array()
                        .cloned()
                        .unwrap_or_default()
                        .into_iter()
                        .filter_map(|f| f.as_str().map(PathBuf::from))
                })
                .find(|f| f.file_name().is_some_and(|n| n == *file))
                .ok_or_else(|| CliError(format!("cargo built {package} but reported no {file}")))
        })
        .collect()
}

/// The directory of this executable and the corrugation workspace above it, if any.
pub fn exe_context() -> (Option<PathBuf>, Option<PathBuf>) {
    let exe_dir = std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().map(Path::to_path_buf));
    let root = exe_dir.as_deref().and_then(workspace_root_above);
    (exe_dir, root)
}

/// The corrugation-fmu cdylib to package: `so` when given (it must exist), else
/// libcorrugation_fmu.so beside this executable (`exe_dir`), else built with
/// `cargo build --release -p corrugation-fmu` in the workspace `root` (said on stderr).
pub fn locate_cdylib(
    so: Option<&Path>,
    exe_dir: Option<&Path>,
    root: Option<&Path>,
) -> Result<PathBuf, CliError> {
    locate(so, "--so", STABILITY_PACKAGE, exe_dir, root)
}

/// As [`locate_cdylib`] for the curving FMU's cdylib (libcorrugation_fmu_curving.so,
/// option --curving-so).
pub fn locate_curving_cdylib(
    so: Option<&Path>,
    exe_dir: Option<&Path>,
    root: Option<&Path>,
) -> Result<PathBuf, CliError> {
    locate(so, "--curving-so", CURVING_PACKAGE, exe_dir, root)
}

fn locate(
    so: Option<&Path>,
    option: &str,
    package: CdylibPackage,
    exe_dir: Option<&Path>,
    root: Option<&Path>,
) -> Result<PathBuf, CliError> {
    let file = package.2;
    match so {
        Some(so) if so.is_file() => Ok(so.to_path_buf()),
        Some(so) => Err(CliError(format!("{option} {}: no such file", so.display()))),
        None => {
            let beside = exe_dir.map(|d| d.join(file));
            match (beside, root) {
                (Some(so), _) if so.is_file() => Ok(so),
                (_, Some(root)) => Ok(build_packages(root, &[package])?.remove(0)),
                (beside, None) => Err(CliError(format!(
                    "{} not found and no corrugation workspace above this executable: pass {option} PATH",
                    beside.map_or(file.into(), |p| p.display().to_string())
                ))),
            }
        }
    }
}

/// Where `corrugation fmu` writes the FMU by default: target/fmu/WheelsetTrackStability.fmu
/// in the workspace `root`, or ./WheelsetTrackStability.fmu outside one.
pub fn default_fmu_path(root: Option<&Path>) -> PathBuf {
    default_path(root, FMU_FILE_NAME)
}

/// As [`default_fmu_path`] for VehicleCurving.fmu.
pub fn default_curving_fmu_path(root: Option<&Path>) -> PathBuf {
    default_path(root, CURVING_FMU_FILE_NAME)
}

fn default_path(root: Option<&Path>, file: &str) -> PathBuf {
    match root {
        Some(root) => root.join("target").join("fmu").join(file),
        None => PathBuf::from(file),
    }
}

/// The --json form of one packaged FMU.
#[derive(serde::Serialize)]
struct PackageJson<'a> {
    fmu: &'a Path,
    guid: &'a str,
    variables: usize,
    model_identifier: &'a str,
    bytes: u64,
    library: &'a Path,
}

impl<'a> PackageJson<'a> {
    fn of(report: &'a PackageReport, library: &'a Path) -> Self {
        PackageJson {
            fmu: &report.fmu,
            guid: &report.guid,
            variables: report.variables,
            model_identifier: &report.model_identifier,
            bytes: report.bytes,
            library,
        }
    }
}

/// The sentence printed for one packaged FMU.
fn sentence(report: &PackageReport, library: &Path) -> String {
    format!(
        "wrote {} ({} variables, guid {}, {:.1} MB) from {}",
        report.fmu.display(),
        report.variables,
        report.guid,
        report.bytes as f64 / 1e6,
        library.display()
    )
}

/// Runs the command.
pub fn run(args: &FmuArgs) -> CliResult {
    let (exe_dir, root) = exe_context();
    let (exe_dir, root) = (exe_dir.as_deref(), root.as_deref());
    let beside = |file: &str| exe_dir.is_some_and(|d| d.join(file).is_file());
    // Both missing in a workspace: one cargo run builds both.
    let (so, curving_so) = match (&args.so, &args.curving_so, root) {
        (None, None, Some(root))
            if !beside(CDYLIB_FILE_NAME) && !beside(CURVING_CDYLIB_FILE_NAME) =>
        {
            build_cdylibs(root)?
        }
        _ => (
            locate_cdylib(args.so.as_deref(), exe_dir, root)?,
            locate_curving_cdylib(args.curving_so.as_deref(), exe_dir, root)?,
        ),
    };
    let out = args.out.clone().unwrap_or_else(|| default_fmu_path(root));
    let curving_out = args
        .curving_out
        .clone()
        .unwrap_or_else(|| default_curving_fmu_path(root));
    let report = package(&so, &out).map_err(|e| CliError(e.to_string()))?;
    let curving = package(&curving_so, &curving_out).map_err(|e| CliError(e.to_string()))?;
    // The SSP system joining both (src/cosim/ssp.rs), beside the stability FMU.
    let ssp = out.with_file_name(crate::cosim::ssp::SSP_FILE_NAME);
    let system = crate::cosim::ssp::write_curve_to_stability(&curving_out, &out, &ssp)
        .map_err(|e| CliError(e.0))?;
    eprintln!(
        "wrote {} ({} connections)",
        ssp.display(),
        system.connections.len()
    );
    if args.json {
        #[derive(serde::Serialize)]
        struct Json<'a> {
            #[serde(flatten)]
            stability: PackageJson<'a>,
            curving: PackageJson<'a>,
        }
        println!(
            "{}",
            to_json(&Json {
                stability: PackageJson::of(&report, &so),
                curving: PackageJson::of(&curving, &curving_so),
            })?
        );
    } else {
        println!("{}", sentence(&report, &so));
        println!("{}", sentence(&curving, &curving_so));
    }
    Ok(())
}
