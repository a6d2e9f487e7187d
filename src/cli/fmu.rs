//! `corrugation fmu`: packages the `corrugation-fmu` cdylib as the FMI 2.0 co-simulation FMU
//! `WheelsetTrackStability.fmu` and the `corrugation-fmu-curving` cdylib as
//! `VehicleCurving.fmu` (see [`crate::fmi::package`]).

use std::path::{Path, PathBuf};

use clap::Args;

use super::{to_json, CliError, CliResult};
use crate::fmi::package::{package, PackageReport, CDYLIB_FILE_NAME, CURVING_CDYLIB_FILE_NAME};

/// The long help of `corrugation fmu`.
pub const LONG_ABOUT: &str = "\
Build the FMI 2.0 co-simulation FMUs WheelsetTrackStability.fmu and VehicleCurving.fmu
(docs/contracts.md §6).

Packs the corrugation-fmu shared library (libcorrugation_fmu.so) with the modelDescription.xml
and documentation/index.html it generates into a .fmu archive:
  modelDescription.xml
  binaries/linux64/WheelsetTrackStability.so
  documentation/index.html
and likewise the corrugation-fmu-curving library (libcorrugation_fmu_curving.so) into
VehicleCurving.fmu (binaries/linux64/VehicleCurving.so). Each written archive is then opened as
an FMI host would (extraction, model description, all 34 FMI functions) before the command
succeeds.

Without --so / --curving-so, the libraries are taken from beside this executable or from its
deps/ folder, the newer when both exist: `cargo build --release` (or `cargo run --release`) at
the workspace root builds them with the command line into target/release/deps/. Cargo is
never run by this command: a missing library is an error naming the command that builds it.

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
    /// The corrugation-fmu shared library to package [default: libcorrugation_fmu.so beside
    /// this executable or in its deps/ folder].
    #[arg(long, value_name = "PATH")]
    so: Option<PathBuf>,
    /// Where to write the FMU [default: target/fmu/WheelsetTrackStability.fmu in the
    /// workspace, or ./WheelsetTrackStability.fmu outside it].
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
    /// The corrugation-fmu-curving shared library to package as VehicleCurving.fmu [default:
    /// libcorrugation_fmu_curving.so beside this executable or in its deps/ folder].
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

/// An FMU cdylib of the workspace: (cargo package that builds it, file name of the cdylib, the
/// option that names it explicitly).
type Cdylib = (&'static str, &'static str, &'static str);

/// The stability FMU's cdylib.
const STABILITY_CDYLIB: Cdylib = ("corrugation-fmu", CDYLIB_FILE_NAME, "--so");
/// The curving FMU's cdylib.
const CURVING_CDYLIB: Cdylib = (
    "corrugation-fmu-curving",
    CURVING_CDYLIB_FILE_NAME,
    "--curving-so",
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

/// The directory of this executable and the corrugation workspace above it, if any.
pub fn exe_context() -> (Option<PathBuf>, Option<PathBuf>) {
    let exe_dir = std::env::current_exe()
        .ok()
        .and_then(|exe| exe.parent().map(Path::to_path_buf));
    let root = exe_dir.as_deref().and_then(workspace_root_above);
    (exe_dir, root)
}

/// Where a cdylib named `file` is looked for, in order: beside this executable (`exe_dir`:
/// target/release/ after `cargo build --release --workspace`, which copies the libraries
/// there, or wherever the binary and the libraries were installed together), then its
/// `deps/` folder (target/release/deps/, where `cargo run --release` and `cargo build
/// --release` of the command line leave them: the FMU packages are dependencies of the
/// corrugation-cli package, and cargo copies a dependency's cdylib no further).
pub fn cdylib_candidates(exe_dir: &Path, file: &str) -> [PathBuf; 2] {
    [exe_dir.join(file), exe_dir.join("deps").join(file)]
}

/// The command that builds the FMU libraries for the executable in `exe_dir`: `cargo build
/// --release` at the workspace root (plain `cargo build` for a target/debug/ executable).
pub fn build_command(exe_dir: Option<&Path>) -> &'static str {
    if exe_dir
        .and_then(Path::file_name)
        .is_some_and(|n| n == "debug")
    {
        "cargo build"
    } else {
        "cargo build --release"
    }
}

/// The corrugation-fmu cdylib to package: `so` when given (it must exist), else
/// libcorrugation_fmu.so from [`cdylib_candidates`] of this executable's directory
/// (`exe_dir`), the newer of the two when both exist. Cargo is never called: a missing library
/// is a one-line error naming the command that builds it.
pub fn locate_cdylib(so: Option<&Path>, exe_dir: Option<&Path>) -> Result<PathBuf, CliError> {
    locate(so, STABILITY_CDYLIB, exe_dir)
}

/// As [`locate_cdylib`] for the curving FMU's cdylib (libcorrugation_fmu_curving.so,
/// option --curving-so).
pub fn locate_curving_cdylib(
    so: Option<&Path>,
    exe_dir: Option<&Path>,
) -> Result<PathBuf, CliError> {
    locate(so, CURVING_CDYLIB, exe_dir)
}

/// The newer of the existing candidates: a fresh `cargo run` rebuilds only deps/, so the copy
/// beside the executable may be older; after `cargo build --workspace` the two are one file
/// (a hard link) and the first is taken.
fn locate(so: Option<&Path>, cdylib: Cdylib, exe_dir: Option<&Path>) -> Result<PathBuf, CliError> {
    let (package, file, option) = cdylib;
    if let Some(so) = so {
        return if so.is_file() {
            Ok(so.to_path_buf())
        } else {
            Err(CliError(format!("{option} {}: no such file", so.display())))
        };
    }
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let found = exe_dir
        .map(|dir| cdylib_candidates(dir, file))
        .into_iter()
        .flatten()
        .filter(|p| p.is_file())
        .fold(None::<PathBuf>, |best, p| match best {
            Some(b) if modified(&p) <= modified(&b) => Some(b),
            _ => Some(p),
        });
    found.ok_or_else(|| {
        let build = build_command(exe_dir);
        let place = exe_dir.map_or("beside this executable".to_string(), |d| {
            format!("in {} or its deps/", d.display())
        });
        CliError(format!(
            "{file} not found {place}: build it with `{build}` at the corrugation workspace root \
             (or `{build} -p {package}`), or pass {option} PATH"
        ))
    })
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
    let so = locate_cdylib(args.so.as_deref(), exe_dir)?;
    let curving_so = locate_curving_cdylib(args.curving_so.as_deref(), exe_dir)?;
    let out = args.out.clone().unwrap_or_else(|| default_fmu_path(root));
    let curving_out = args
        .curving_out
        .clone()
        .unwrap_or_else(|| default_curving_fmu_path(root));
    let report = package(&so, &out).map_err(crate::Error::from)?;
    let curving = package(&curving_so, &curving_out).map_err(crate::Error::from)?;
    // The SSP system joining both (src/cosim/ssp.rs), beside the stability FMU.
    let ssp = out.with_file_name(crate::cosim::ssp::SSP_FILE_NAME);
    let system = crate::cosim::ssp::write_curve_to_stability(&curving_out, &out, &ssp)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::archive::TempDir;
    use std::time::{Duration, SystemTime};

    /// `dir` as a target/release/ with the given cdylibs beside the executable and in deps/,
    /// each with the modification time `age_s` seconds in the past.
    fn library(dir: &Path, place: &str, file: &str, age_s: u64) -> PathBuf {
        let folder = dir.join(place);
        std::fs::create_dir_all(&folder).unwrap();
        let path = folder.join(file);
        let handle = std::fs::File::create(&path).unwrap();
        handle
            .set_modified(SystemTime::now() - Duration::from_secs(age_s))
            .unwrap();
        path
    }

    #[test]
    fn a_missing_library_is_one_line_naming_the_build_command() {
        let dir = TempDir::new("corrugation-cdylib-missing").unwrap();
        let release = dir.path().join("release");
        std::fs::create_dir_all(&release).unwrap();
        let error = locate_cdylib(None, Some(&release)).unwrap_err().0;
        assert_eq!(error.lines().count(), 1, "{error}");
        assert!(
            error.starts_with("libcorrugation_fmu.so not found in "),
            "{error}"
        );
        assert!(error.contains("`cargo build --release`"), "{error}");
        assert!(
            error.contains("`cargo build --release -p corrugation-fmu`"),
            "{error}"
        );
        assert!(error.ends_with("or pass --so PATH"), "{error}");
        let error = locate_curving_cdylib(None, Some(&release)).unwrap_err().0;
        assert!(error.starts_with("libcorrugation_fmu_curving.so not found"));
        assert!(error.contains("-p corrugation-fmu-curving`"), "{error}");
        assert!(error.ends_with("or pass --curving-so PATH"), "{error}");
        // A debug executable is told the debug build.
        let debug = dir.path().join("debug");
        std::fs::create_dir_all(&debug).unwrap();
        let error = locate_cdylib(None, Some(&debug)).unwrap_err().0;
        assert!(error.contains("`cargo build` at"), "{error}");
        // No executable directory at all.
        let error = locate_cdylib(None, None).unwrap_err().0;
        assert!(
            error.contains("not found beside this executable"),
            "{error}"
        );
    }

    #[test]
    fn the_library_is_found_beside_the_executable_or_in_deps_the_newer_first() {
        let dir = TempDir::new("corrugation-cdylib-found").unwrap();
        let release = dir.path();
        // Only deps/ (after `cargo run --release`).
        let deps = library(release, "deps", CDYLIB_FILE_NAME, 100);
        assert_eq!(locate_cdylib(None, Some(release)).unwrap(), deps);
        // An older copy beside the executable does not shadow the fresh deps/ build.
        let beside = library(release, "", CDYLIB_FILE_NAME, 1000);
        assert_eq!(locate_cdylib(None, Some(release)).unwrap(), deps);
        // A newer copy beside it (installed or uplifted later) is taken.
        library(release, "", CDYLIB_FILE_NAME, 10);
        assert_eq!(locate_cdylib(None, Some(release)).unwrap(), beside);
        // The curving library is looked for on its own.
        assert!(locate_curving_cdylib(None, Some(release)).is_err());
        let curving = library(release, "", CURVING_CDYLIB_FILE_NAME, 0);
        assert_eq!(locate_curving_cdylib(None, Some(release)).unwrap(), curving);
    }

    #[test]
    fn a_given_library_must_exist_and_wins() {
        let dir = TempDir::new("corrugation-cdylib-given").unwrap();
        let release = dir.path();
        library(release, "deps", CDYLIB_FILE_NAME, 0);
        let mine = library(release, "mine", "my.so", 500);
        assert_eq!(locate_cdylib(Some(&mine), Some(release)).unwrap(), mine);
        let none = release.join("none.so");
        let error = locate_curving_cdylib(Some(&none), Some(release))
            .unwrap_err()
            .0;
        assert_eq!(
            error,
            format!("--curving-so {}: no such file", none.display())
        );
    }
}
