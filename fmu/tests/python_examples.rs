//! The Python what-if sweeps `examples/python/fmpy_sweep.py` (fmpy, one FMU instance) and
//! `examples/python/dask_sweep.py` (dask.distributed `LocalCluster`, one instance per worker)
//! at `--quick` size (traction angle {0, 60}° × μ {0.3, 0.5}) on the small configuration:
//! both exit 0, both CSVs hold the 4 expected rows with identical contents, and each row's
//! `nUnstable` and `minDampingRatio` equal the library's (`PreparedAnalysis`) at the same
//! inputs. And both scripts exit with a clear error for a missing FMU.
//!
//! Python comes from the venv `<target>/fmpy-venv` (`.ci/run` creates it with fmpy and
//! dask[distributed]; this test creates or extends it with `pip install fmpy
//! "dask[distributed]"` when either is missing, and fails with the reason if it cannot).
//! The FMU is packaged into a temporary directory from the corrugation-fmu cdylib cargo
//! built with this test (`target/release/deps/libcorrugation_fmu.so` under `cargo test`).

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use support::{cdylib, deps_dir, operating_point_of_inputs, workspace_root, SMALL_CONFIG};

use corrugation::fmi::archive::{read_entries, TempDir};
use corrugation::fmi::package::package;
use corrugation::fmi::ModelDescription;
use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig};

/// The `--quick` grid of the scripts, in their canonical row order (α outer, μ inner).
const QUICK_POINTS: [(f64, f64); 4] = [(0.0, 0.3), (0.0, 0.5), (60.0, 0.3), (60.0, 0.5)];

/// The CSV header the scripts write.
const HEADER: &str = "point,mu,tractionAngleHigh,tractionAngleLow,nUnstable,nModes,\
minDampingRatio,frequencyAtMin,wavelengthAtMin,lowRailShareAtMin,highRailShareAtMin";

fn shown(command: &Command, output: &Output) -> String {
    format!(
        "{command:?} ({}):\n--- stdout\n{}\n--- stderr\n{}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

/// Runs `command`; its stdout, or an error with both streams.
fn run(command: &mut Command) -> Result<String, String> {
    let output = command
        .output()
        .map_err(|e| format!("cannot run {command:?}: {e}"))?;
    if output.status.success() {
        Ok(String::from_utf8_lossy(&output.stdout).into_owned())
    } else {
        Err(format!("failed: {}", shown(command, &output)))
    }
}

/// The venv's python with fmpy and dask.distributed importable, creating the venv or
/// installing into it when needed; once per test process.
fn python() -> &'static Path {
    static PYTHON: OnceLock<PathBuf> = OnceLock::new();
    PYTHON.get_or_init(|| {
        // target/ = the parent of target/<profile>/.
        let target = deps_dir()
            .ancestors()
            .nth(2)
            .expect("target/<profile>/deps")
            .to_path_buf();
        let venv = target.join("fmpy-venv");
        let python = venv.join("bin/python");
        let ready = |python: &Path| {
            python.is_file()
                && run(Command::new(python).args(["-c", "import fmpy, dask.distributed"])).is_ok()
        };
        if ready(&python) {
            return python;
        }
        eprintln!(
            "preparing {} (python3 -m venv if missing; pip install fmpy \"dask[distributed]\")",
            venv.display()
        );
        let created = if python.is_file() {
            Ok(String::new())
        } else {
            run(Command::new("python3").arg("-m").arg("venv").arg(&venv))
        };
        let installed = created.and_then(|_| {
            run(Command::new(venv.join("bin/pip")).args([
                "install",
                "--quiet",
                "--disable-pip-version-check",
                "fmpy",
                "dask[distributed]",
            ]))
        });
        if let Err(reason) = installed {
            panic!(
                "the Python example tests need a venv with fmpy and dask[distributed] at {}: \
                 {reason}",
                venv.display()
            );
        }
        assert!(
            ready(&python),
            "fmpy or dask.distributed is not importable from {} after installing them",
            python.display()
        );
        python
    })
}

fn script(name: &str) -> PathBuf {
    workspace_root().join("examples/python").join(name)
}

/// One CSV row: (α high, α low, μ, nUnstable, minDampingRatio).
type Row = (f64, f64, f64, usize, f64);

/// The rows of a sweep CSV, checking the header and the point indices.
fn parse_csv(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER), "the CSV header");
    lines
        .enumerate()
        .map(|(i, line)| {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(f.len(), HEADER.split(',').count(), "row {line}");
            assert_eq!(f[0], i.to_string(), "the point index of row {line}");
            let num = |k: usize| -> f64 {
                f[k].parse()
                    .unwrap_or_else(|_| panic!("bad number {:?} in row {line}", f[k]))
            };
            let n_unstable = f[4]
                .parse()
                .unwrap_or_else(|_| panic!("bad nUnstable in row {line}"));
            (num(2), num(3), num(1), n_unstable, num(6))
        })
        .collect()
}

/// The operating point the FMU analyses: its inputs' start values with both traction
/// angles `alpha`.
fn operating_point(md: &ModelDescription, alpha: f64, mu: f64) -> OperatingPoint {
    let start = |name: &str| -> f64 {
        md.variable(name)
            .and_then(|v| v.start.as_ref()?.as_f64())
            .unwrap_or_else(|| panic!("no start value for {name}"))
    };
    operating_point_of_inputs(|name| match name {
        "tractionAngleHigh" | "tractionAngleLow" => alpha,
        "mu" => mu,
        _ => start(name),
    })
}

#[test]
fn fmpy_and_dask_sweeps_agree_with_each_other_and_the_library() {
    let python = python();
    let dir = TempDir::new("corrugation-python-examples").unwrap();
    let fmu = dir.path().join("WheelsetTrackStability.fmu");
    package(&cdylib(), &fmu).unwrap_or_else(|e| panic!("packaging: {e}"));
    let config = dir.path().join("small.toml");
    std::fs::write(&config, SMALL_CONFIG).unwrap();

    let mut csvs = Vec::new();
    for (name, extra) in [
        ("fmpy_sweep.py", &[][..]),
        ("dask_sweep.py", &["--workers", "2"][..]),
    ] {
        let out = dir.path().join(name.replace(".py", ".csv"));
        let started = std::time::Instant::now();
        let stdout = run(Command::new(python)
            .arg(script(name))
            .arg("--quick")
            .args(extra)
            .arg("--fmu")
            .arg(&fmu)
            .arg("--config")
            .arg(&config)
            .arg("--out")
            .arg(&out)
            .current_dir(dir.path()))
        .unwrap_or_else(|e| panic!("{name} {e}"));
        println!(
            "{name} ({:.1} s):\n{stdout}",
            started.elapsed().as_secs_f64()
        );
        let text = std::fs::read_to_string(&out)
            .unwrap_or_else(|e| panic!("{name} wrote no {}: {e}", out.display()));
        csvs.push(text);
    }
    assert_eq!(
        csvs[0], csvs[1],
        "fmpy_sweep.py and dask_sweep.py wrote different CSVs"
    );
    let rows = parse_csv(&csvs[0]);
    assert_eq!(rows.len(), 4, "the --quick grid has 4 points: {rows:?}");
    for (row, &(alpha, mu)) in rows.iter().zip(&QUICK_POINTS) {
        assert_eq!(
            (row.0, row.1, row.2),
            (alpha, alpha, mu),
            "the swept values"
        );
    }

    // The library at the same inputs: the FMU's start values, the small configuration.
    let md = ModelDescription::parse(
        &read_entries(&fmu)
            .unwrap()
            .into_iter()
            .find(|(n, _)| n == "modelDescription.xml")
            .map(|(_, bytes)| String::from_utf8(bytes).unwrap())
            .expect("modelDescription.xml in the FMU"),
    )
    .unwrap();
    let config = StabilityConfig::from_toml_str(SMALL_CONFIG).unwrap();
    let prepared = PreparedAnalysis::new(
        &config,
        &operating_point(&md, 0.0, config.mu).with_mu(config.mu),
        &mut |_| {},
    )
    .expect("the small model builds");
    for &(alpha, _, mu, n_unstable, xi) in &rows {
        let report = prepared.analyse(&operating_point(&md, alpha, mu)).unwrap();
        println!(
            "α {alpha}° μ {mu}: sweep nUnstable {n_unstable} ξmin {xi:.10}; library {} {:.10}",
            report.n_unstable, report.min_damping_ratio
        );
        assert_eq!(n_unstable, report.n_unstable, "α {alpha}° μ {mu}");
        assert!(
            (xi - report.min_damping_ratio).abs() <= 1e-9 + 1e-6 * xi.abs(),
            "α {alpha}° μ {mu}: sweep ξmin {xi}, library {}",
            report.min_damping_ratio
        );
    }
}

#[test]
fn both_sweeps_exit_with_a_clear_error_for_a_missing_fmu() {
    let python = python();
    let dir = TempDir::new("corrugation-python-examples-missing").unwrap();
    let missing = dir.path().join("no-such.fmu");
    for name in ["fmpy_sweep.py", "dask_sweep.py"] {
        let mut command = Command::new(python);
        command
            .arg(script(name))
            .arg("--quick")
            .arg("--fmu")
            .arg(&missing)
            .arg("--out")
            .arg(dir.path().join("never.csv"));
        let output = command
            .output()
            .unwrap_or_else(|e| panic!("cannot run {command:?}: {e}"));
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            !output.status.success(),
            "{name} succeeded without an FMU: {}",
            shown(&command, &output)
        );
        assert!(
            stderr.contains("error: the FMU") && stderr.contains("does not exist"),
            "{name}'s message: {}",
            shown(&command, &output)
        );
        assert!(!dir.path().join("never.csv").exists(), "{name} wrote a CSV");
    }
}
