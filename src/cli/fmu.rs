//! `corrugation fmu`: packages the `corrugation-fmu` cdylib as the FMI 2.0 co-simulation FMU
//! `WheelsetTrackStability.fmu` (see [`crate::fmi::package`]).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use clap::Args;

use super::{to_json, CliError, CliResult};
use crate::fmi::package::{package, CDYLIB_FILE_NAME};

/// The long help of `corrugation fmu`.
pub const LONG_ABOUT: &str = "\
Build the FMI 2.0 co-simulation FMU WheelsetTrackStability.fmu (DESIGN §6).

Packs the corrugation-fmu shared library (libcorrugation_fmu.so) with the modelDescription.xml
and documentation/index.html it generates into a .fmu archive:
  modelDescription.xml
  binaries/linux64/WheelsetTrackStability.so
  documentation/index.html
The written archive is then opened as an FMI host would (extraction, model description, all 34
FMI functions) before the command succeeds.

Without --so, the library next to this executable is used (target/release/ for
`cargo run --release`); if it is missing and this executable belongs to a build of the
corrugation workspace, `cargo build --release -p corrugation-fmu` runs first (said on stderr).

Use the FMU from Python with fmpy (pip install fmpy):
  from fmpy import simulate_fmu
  simulate_fmu(\"target/fmu/WheelsetTrackStability.fmu\", stop_time=1.0, output_interval=1.0,
               start_values={\"tractionAngleHigh\": 30.0}, output=[\"nUnstable\", \"minDampingRatio\"])
or from Rust with corrugation::fmi::Fmu::open. Variables: docs/fmu.md.

Examples:
  corrugation fmu                      # → target/fmu/WheelsetTrackStability.fmu
  corrugation fmu --out my.fmu --json  # {\"fmu\": ..., \"guid\": ..., \"variables\": n}
  corrugation fmu --so path/to/libcorrugation_fmu.so";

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
    /// Print {"fmu": path, "guid": ..., "variables": n} on stdout instead of a sentence.
    #[arg(long)]
    json: bool,
}

/// The FMU's file name.
pub const FMU_FILE_NAME: &str = "WheelsetTrackStability.fmu";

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
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    eprintln!(
        "running `cargo build --release -p corrugation-fmu` in {} (a no-op when it is up to date)",
        root.display()
    );
    let output = Command::new(&cargo)
        .args([
            "build",
            "--release",
            "-p",
            "corrugation-fmu",
            "--message-format=json-render-diagnostics",
        ])
        .current_dir(root)
        .stdin(Stdio::null())
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| CliError(format!("cannot run cargo ({e}); pass --so PATH")))?;
    if !output.status.success() {
        return Err(CliError(format!(
            "cargo build --release -p corrugation-fmu failed ({})",
            output.status
        )));
    }
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| serde_json::from_str::<serde_json::Value>(line).ok())
        .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == "corrugation_fmu")
        .flat_map(|m| {
            m["filenames"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .into_iter()
                .filter_map(|f| f.as_str().map(PathBuf::from))
        })
        .find(|f| f.file_name().is_some_and(|n| n == CDYLIB_FILE_NAME))
        .ok_or_else(|| {
            CliError(format!(
                "cargo built corrugation-fmu but reported no {CDYLIB_FILE_NAME}"
            ))
        })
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
    match so {
        Some(so) if so.is_file() => Ok(so.to_path_buf()),
        Some(so) => Err(CliError(format!("--so {}: no such file", so.display()))),
        None => {
            let beside = exe_dir.map(|d| d.join(CDYLIB_FILE_NAME));
            match (beside, root) {
                (Some(so), _) if so.is_file() => Ok(so),
                (_, Some(root)) => build_cdylib(root),
                (beside, None) => Err(CliError(format!(
                    "{} not found and no corrugation workspace above this executable: pass --so PATH",
                    beside.map_or(CDYLIB_FILE_NAME.into(), |p| p.display().to_string())
                ))),
            }
        }
    }
}

/// Where `corrugation fmu` writes the FMU by default: target/fmu/WheelsetTrackStability.fmu
/// in the workspace `root`, or ./WheelsetTrackStability.fmu outside one.
pub fn default_fmu_path(root: Option<&Path>) -> PathBuf {
    match root {
        Some(root) => root.join("target").join("fmu").join(FMU_FILE_NAME),
        None => PathBuf::from(FMU_FILE_NAME),
    }
}

/// Runs the command.
pub fn run(args: &FmuArgs) -> CliResult {
    let (exe_dir, root) = exe_context();
    let so = locate_cdylib(args.so.as_deref(), exe_dir.as_deref(), root.as_deref())?;
    let out = match &args.out {
        Some(out) => out.clone(),
        None => default_fmu_path(root.as_deref()),
    };
    let report = package(&so, &out).map_err(|e| CliError(e.to_string()))?;
    if args.json {
        #[derive(serde::Serialize)]
        struct Json<'a> {
            fmu: &'a Path,
            guid: &'a str,
            variables: usize,
            model_identifier: &'a str,
            bytes: u64,
            library: &'a Path,
        }
        println!(
            "{}",
            to_json(&Json {
                fmu: &report.fmu,
                guid: &report.guid,
                variables: report.variables,
                model_identifier: &report.model_identifier,
                bytes: report.bytes,
                library: &so,
            })?
        );
    } else {
        println!(
            "wrote {} ({} variables, guid {}, {:.1} MB) from {}",
            report.fmu.display(),
            report.variables,
            report.guid,
            report.bytes as f64 / 1e6,
            so.display()
        );
    }
    Ok(())
}
