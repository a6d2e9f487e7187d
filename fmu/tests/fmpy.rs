//! `WheelsetTrackStability.fmu` in fmpy, a third-party FMI host (Python):
//!
//! (a) `fmpy.validation.validate_fmu` finds no problem;
//! (b) `fmpy.simulate_fmu` with an input table ramping `tractionAngleHigh` and
//!     `tractionAngleLow` from 0 to 90 deg records `nUnstable` and `minDampingRatio` equal
//!     to the library's analysis (`PreparedAnalysis`) at the same inputs;
//! (c) FMU state in fmpy (`FMU2Slave`): save at t1, step on, restore, step again; serialise,
//!     deserialise into a fresh instance: equal outputs; bad bytes raise (fmi2Error).
//!
//! fmpy comes from a virtual environment at `<target>/fmpy-venv` (`.ci/run` creates it; this
//! test creates it if it is missing, with `python3 -m venv` and `pip install fmpy`, and fails
//! with the reason if it cannot). The FMU is packaged from the corrugation-fmu cdylib cargo
//! built with this test (`target/release/deps/libcorrugation_fmu.so` under `cargo test`).

mod support;

use std::process::Command;
use support::python::{fmpy_python, run};
use support::{cdylib, operating_point_of_inputs, SMALL_CONFIG};

use corrugation::fmi::archive::TempDir;
use corrugation::fmi::package::package;
use corrugation::fmi::ModelDescription;
use corrugation::stability::{PreparedAnalysis, StabilityConfig};

/// Normal forces set as start values (N).
const NORMAL_FORCES: [(&str, f64); 2] =
    [("normalForceHigh", 86_000.0), ("normalForceLow", 70_000.0)];

const SCRIPT: &str = r#"
import sys
import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

fmu, config, out = sys.argv[1], sys.argv[2], sys.argv[3]
problems = validate_fmu(fmu)
print("validate_fmu:", problems)
# Ramp both traction angles 0 -> 90 deg over t = 0..2; fmpy sets the inputs at t and steps
# to t + 1, so the samples at t = 1, 2, 3 hold the analyses of the inputs at t = 0, 1, 2.
signals = np.array(
    [(0.0, 0.0, 0.0), (2.0, 90.0, 90.0)],
    dtype=[("time", np.float64), ("tractionAngleHigh", np.float64), ("tractionAngleLow", np.float64)],
)
start_values = {"configFile": config, "trackLength": 2.4}
start_values.update({NORMAL_FORCES})
result = simulate_fmu(
    fmu,
    start_time=0.0,
    stop_time=3.0,
    output_interval=1.0,
    start_values=start_values,
    input=signals,
    output=["tractionAngleHigh", "tractionAngleLow", "nUnstable", "minDampingRatio"],
)
with open(out, "w") as f:
    for p in problems:
        f.write("problem " + " ".join(str(p).split()) + "\n")
    for row in result:
        f.write("row %r %r %r %d %r\n" % (
            float(row["time"]), float(row["tractionAngleHigh"]), float(row["tractionAngleLow"]),
            int(row["nUnstable"]), float(row["minDampingRatio"])))
"#;

/// One recorded row: time, α high, α low, nUnstable, minDampingRatio.
type Row = (f64, f64, f64, i64, f64);

#[test]
fn fmpy_validates_and_simulates_the_fmu_like_the_library() {
    let python = fmpy_python();
    let dir = TempDir::new("corrugation-fmpy-test").unwrap();
    let fmu = dir.path().join("WheelsetTrackStability.fmu");
    package(&cdylib(), &fmu).unwrap_or_else(|e| panic!("packaging: {e}"));
    let config_path = dir.path().join("small.toml");
    std::fs::write(&config_path, SMALL_CONFIG).unwrap();
    let forces: Vec<String> = NORMAL_FORCES
        .iter()
        .map(|(n, v)| format!("\"{n}\": {v:?}"))
        .collect();
    let script = dir.path().join("simulate.py");
    std::fs::write(
        &script,
        SCRIPT.replace("{NORMAL_FORCES}", &format!("{{{}}}", forces.join(", "))),
    )
    .unwrap();
    let out = dir.path().join("result.txt");

    let stdout = run(Command::new(&python)
        .arg(&script)
        .arg(&fmu)
        .arg(&config_path)
        .arg(&out))
    .unwrap_or_else(|e| panic!("{e}"));
    print!("{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    let problems: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("problem "))
        .collect();
    println!("fmpy.validation.validate_fmu problems: {problems:?}");
    assert!(problems.is_empty(), "fmpy finds problems: {problems:#?}");
    let rows: Vec<Row> = text
        .lines()
        .filter_map(|l| l.strip_prefix("row "))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let num = |i: usize| {
                f[i].parse::<f64>()
                    .unwrap_or_else(|_| panic!("bad row {l}"))
            };
            (num(0), num(1), num(2), f[3].parse().unwrap(), num(4))
        })
        .collect();
    assert_eq!(rows.len(), 4, "samples at t = 0, 1, 2, 3: {rows:?}");
    let angles: Vec<f64> = rows.iter().map(|r| r.1).collect();
    assert_eq!(
        angles,
        [0.0, 0.0, 45.0, 90.0],
        "the analysed traction angles"
    );

    // The library at the same inputs.
    let md = ModelDescription::parse(&{
        let entries = corrugation::fmi::archive::read_entries(&fmu).unwrap();
        String::from_utf8(
            entries
                .into_iter()
                .find(|(n, _)| n == "modelDescription.xml")
                .unwrap()
                .1,
        )
        .unwrap()
    })
    .unwrap();
    let start = |name: &str| -> f64 {
        NORMAL_FORCES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
            .or_else(|| md.variable(name)?.start.as_ref()?.as_f64())
            .unwrap_or_else(|| panic!("no start value for {name}"))
    };
    let mut config = StabilityConfig::from_toml_str(SMALL_CONFIG).unwrap();
    config.track.track_length_m = 2.4;
    let op = |high: f64, low: f64| {
        operating_point_of_inputs(|name| match name {
            "tractionAngleHigh" => high,
            "tractionAngleLow" => low,
            "mu" => config.mu,
            _ => start(name),
        })
    };
    let prepared =
        PreparedAnalysis::new(&config, &op(0.0, 0.0).with_mu(config.mu), &mut |_| {}).unwrap();
    for &(t, high, low, n_unstable, xi) in &rows {
        let report = prepared.analyse(&op(high, low)).unwrap();
        println!(
            "t = {t}: α {high}/{low} deg: fmpy nUnstable {n_unstable} ξmin {xi:.8}; library {} {:.8}",
            report.n_unstable, report.min_damping_ratio
        );
        assert_eq!(n_unstable as usize, report.n_unstable, "t = {t}");
        assert!(
            (xi - report.min_damping_ratio).abs() <= 1e-9 + 1e-6 * xi.abs(),
            "t = {t}: fmpy {xi}, library {}",
            report.min_damping_ratio
        );
    }
}

#[test]
fn fmpy_saves_restores_and_serialises_the_fmu_state() {
    let dir = TempDir::new("corrugation-fmpy-state").unwrap();
    let fmu = dir.path().join("WheelsetTrackStability.fmu");
    package(&cdylib(), &fmu).unwrap_or_else(|e| panic!("packaging: {e}"));
    let config_path = dir.path().join("small.toml");
    std::fs::write(&config_path, SMALL_CONFIG).unwrap();
    support::python::fmpy_state_check(
        &fmu,
        &[
            format!("configFile=s:{}", config_path.display()),
            "trackLength=2.4".into(),
        ],
        ("tractionAngleHigh", 30.0),
        &["minDampingRatio", "frequencyAtMin", "mode[1].frequency"],
    );
}
