//! `VehicleCurving.fmu` in fmpy, a third-party FMI host (Python): `validate_fmu` finds no
//! problem; `simulate_fmu` at the paper's curve (R 300 m, 0.1 m cant, 70 km/h — the start
//! values) and then, from t = 1 s, at R 600 m (an input table) records the leading
//! wheelset's outputs equal to `corrugation curve`'s report (`corrugation_vehicle::
//! curve_report`, what the command prints) at both curves; the FMU state round trip and
//! refused bytes in fmpy (`support::python::fmpy_state_check`, shared with the stability
//! FMU). fmpy comes from the venv at `<target>/fmpy-venv` (created if missing).

#[path = "../../tests/support/mod.rs"]
mod support;

use std::process::Command;

use corrugation::fmi::archive::TempDir;
use corrugation::fmi::package::{package, CURVING_CDYLIB_FILE_NAME};
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use support::python::{fmpy_python, fmpy_state_check, run};

const SCRIPT: &str = r#"
import sys
import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

fmu, out = sys.argv[1], sys.argv[2]
names = sys.argv[3:]
problems = validate_fmu(fmu)
# fmpy sets the inputs at t and steps to t + 1: the sample at t = 2 holds R 600 m.
signals = np.array([(0.0, 300.0), (0.999, 300.0), (1.0, 600.0), (2.0, 600.0)],
                   dtype=[("time", np.float64), ("radius", np.float64)])
result = simulate_fmu(fmu, start_time=0.0, stop_time=2.0, output_interval=1.0,
                      input=signals, output=names)
with open(out, "w") as f:
    for p in problems:
        f.write("problem " + " ".join(str(p).split()) + "\n")
    for row in result:
        f.write("row " + " ".join(repr(float(row[n])) for n in ["time"] + names) + "\n")
"#;

const NAMES: [&str; 10] = [
    "normalForceHigh",
    "normalForceLow",
    "contactAngleHigh",
    "contactAngleLow",
    "tractionAngleHigh",
    "saturationHigh",
    "lateralDisplacement",
    "angleOfAttack",
    "yOverQHigh",
    "wheelPositionHigh",
];

fn packaged(dir: &TempDir) -> std::path::PathBuf {
    let fmu = dir.path().join("VehicleCurving.fmu");
    package(&support::cdylib_named(CURVING_CDYLIB_FILE_NAME), &fmu)
        .unwrap_or_else(|e| panic!("packaging: {e}"));
    fmu
}

/// The leading wheelset's values of `NAMES` in `corrugation curve`'s report.
fn curve_values(radius_m: f64) -> Vec<f64> {
    let curve = Curve {
        radius_m,
        ..Curve::paper()
    };
    let (_, report) = corrugation_vehicle::curve_report(&Vehicle::default(), &curve).unwrap();
    let w = &report.wheelsets[0];
    let (h, l) = (&w.contacts.high, &w.contacts.low);
    let [fx, fy] = h.creep_force_n;
    vec![
        h.normal_force_n,
        l.normal_force_n,
        h.contact_angle_deg,
        l.contact_angle_deg,
        fx.abs().atan2(fy.abs()).to_degrees(),
        h.saturation.clamp(0.0, 1.0),
        w.lateral_displacement_mm * 1e-3,
        w.angle_of_attack_mrad * 1e-3,
        h.y_over_q,
        h.points[0].wheel_position_mm * 1e-3,
    ]
}

#[test]
fn fmpy_validates_and_simulates_the_fmu_like_corrugation_curve() {
    let python = fmpy_python();
    let dir = TempDir::new("corrugation-curving-fmpy").unwrap();
    let fmu = packaged(&dir);
    let script = dir.path().join("simulate.py");
    std::fs::write(&script, SCRIPT).unwrap();
    let out = dir.path().join("result.txt");
    let stdout = run(Command::new(&python)
        .arg(&script)
        .arg(&fmu)
        .arg(&out)
        .args(NAMES))
    .unwrap_or_else(|e| panic!("{e}"));
    print!("{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    let problems: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("problem "))
        .collect();
    assert!(problems.is_empty(), "fmpy finds problems: {problems:#?}");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter_map(|l| l.strip_prefix("row "))
        .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3, "samples at t = 0, 1, 2");
    let paper = curve_values(300.0);
    let wide = curve_values(600.0);
    for (row, expected, what) in [
        (&rows[0], &paper, "t = 0 (R 300 m)"),
        (&rows[1], &paper, "t = 1 (R 300 m)"),
        (&rows[2], &wide, "t = 2 (R 600 m)"),
    ] {
        for (i, name) in NAMES.iter().enumerate() {
            assert_eq!(row[i + 1], expected[i], "{what}: {name}");
        }
    }
    assert_ne!(paper, wide);
}

#[test]
fn fmpy_saves_restores_and_serialises_the_fmu_state() {
    let dir = TempDir::new("corrugation-curving-fmpy-state").unwrap();
    let fmu = packaged(&dir);
    fmpy_state_check(
        &fmu,
        &["mu=0.35".into()],
        ("radius", 450.0),
        &[
            "contactAngleHigh",
            "normalForceHigh",
            "yOverQLow",
            "wheelset[3].lateralDisplacement",
        ],
    );
}
