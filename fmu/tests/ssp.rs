//! `CurveToStability.ssp` (VehicleCurving → WheelsetTrackStability, written by
//! `corrugation::cosim::ssp::write_curve_to_stability` as `corrugation fmu` does) at the
//! paper's curve (R 300 m, cant 0.1 m, 70 km/h), three ways that must agree to 1e−9:
//!
//! - `corrugation run` (its library entry `corrugation::cli::run::report`, FMU route);
//! - corrugation's co-simulation master (`corrugation::cosim::CosimSystem`);
//! - fmpy's SSP support: `fmpy.ssp.ssd.read_ssd` reads the .ssp and validates the SSD and the
//!   .ssv against the SSP 1.0 schemas; the FMUs run in fmpy's FMI 2.0 host (`FMU2Slave`),
//!   initialised and stepped in the connections' order by the script below (fmpy's own
//!   `simulate_ssp` cannot run this system: docs/fmu.md, "Co-simulation").
//!
//! The stability model is the small one of the tests (`configFile`), to stay within seconds.
//! The curving FMU's cdylib is the one `cargo test --release --workspace` builds beside this
//! test (`target/release/deps/libcorrugation_fmu_curving.so`), else the one of a
//! `cargo build --release -p corrugation-fmu-curving` (`target/release/`). fmpy comes from the
//! venv `.ci/run` creates at `target/fmpy-venv` (created here if missing, as fmu/tests/fmpy.rs).

mod support;

use std::process::Command;

use support::python::{fmpy_python, run};
use support::{cdylib, cdylib_named, SMALL_CONFIG};

use corrugation::cosim::ssp::write_curve_to_stability;
use corrugation::cosim::{CosimSystem, InputSampling, RunOptions};
use corrugation::fmi::archive::TempDir;
use corrugation::fmi::package::{package, CURVING_CDYLIB_FILE_NAME};
use corrugation::fmi::Value;

const SCRIPT: &str = r#""""Runs an .ssp with fmpy's SSP support (fmpy.ssp.ssd) and fmpy's FMI 2.0 host (FMU2Slave).

fmpy.ssp.ssd.read_ssd reads SystemStructure.ssd and validates it against the SSP 1.0 schema,
reading (and validating) the .ssv files its ParameterBindings name; the connections are resolved from its parsed Connection elements. The stepping is done here, initialisation and Gauss-Seidel steps in the
connections' dependency order, because fmpy.ssp.simulation.simulate_ssp starts every connector
at 0.0 and applies the connections only after all components stepped (docs/fmu.md).
Usage: ssp_fmpy.py SSP STOP STEP OUT.txt SETS.json NAME...
(SETS: {"component.variable": value} set after the SSD's values; NAME: component.variable)
"""
import json
import os
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import find_components, read_ssd

ssp, stop, step, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
sets = json.loads(sys.argv[5])
names = sys.argv[6:]
ssd = read_ssd(ssp, validate=True)
system = ssd.system
parameters = [
    p for b in system.parameterBindings for s in b.parameterValues for p in s.parameters
]
components = find_components(system)
by_name = {c.name: c for c in components}


def connector(element, name):
    # fmpy's parsed connectors; a system-level end (no element) is not used by our systems.
    found = [k for k in by_name[element].connectors if k.name == name]
    if not found:
        raise SystemExit("component %s has no connector %s" % (element, name))
    found[0].parent = by_name[element]
    return found[0]


# fmpy.ssp.ssd.get_connections needs every input connector to be connected, so the
# connections are resolved from the parsed Connection elements here.
connections = [
    (connector(c.startElement, c.startConnector), connector(c.endElement, c.endConnector))
    for c in system.connections
]
unzip = extract(ssp)


def setv(c, name, value):
    v = c.vars[name]
    vr = [v.valueReference]
    if v.type == "Real":
        c.fmu.setReal(vr, [float(value)])
    elif v.type in ("Integer", "Enumeration"):
        c.fmu.setInteger(vr, [int(value)])
    elif v.type == "Boolean":
        c.fmu.setBoolean(vr, [value in (True, 1, "true", "1")])
    else:
        c.fmu.setString(vr, [str(value)])


def getv(c, name):
    v = c.vars[name]
    vr = [v.valueReference]
    if v.type == "Real":
        return c.fmu.getReal(vr)[0]
    if v.type in ("Integer", "Enumeration"):
        return c.fmu.getInteger(vr)[0]
    if v.type == "Boolean":
        return bool(c.fmu.getBoolean(vr)[0])
    return c.fmu.getString(vr)[0].decode("utf-8")


for c in components:
    path = os.path.join(unzip, c.source)
    md = read_model_description(path)
    c.vars = {v.name: v for v in md.modelVariables}
    c.dir = extract(path)
    c.fmu = FMU2Slave(guid=md.guid, unzipDirectory=c.dir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=c.name)
    c.fmu.instantiate()
    c.fmu.setupExperiment(startTime=0.0, stopTime=stop)
    # SSP 1.0: component bindings name the FMU's variables, system bindings
    # component.variable and take precedence; names that match nothing are ignored.
    values = {}
    for b in c.parameterBindings:
        for s in b.parameterValues:
            for p in s.parameters:
                values[(b.prefix or "") + p.name] = p.value
    for p in parameters:
        if p.name.startswith(c.name + "."):
            values[p.name[len(c.name) + 1:]] = p.value
    for name, value in sets.items():
        if name.startswith(c.name + "."):
            values[name[len(c.name) + 1:]] = value
    for name, value in values.items():
        if name in c.vars:
            setv(c, name, value)

# Dependency order (Kahn, ties in document order).
edges = [(a.parent, b.parent) for a, b in connections if a.parent is not b.parent]
order, left = [], list(components)
while left:
    ready = [c for c in left if not any(e[1] is c and e[0] in left for e in edges)]
    if not ready:
        raise SystemExit("the connections form a cycle")
    order.append(ready[0])
    left.remove(ready[0])


def feed(c):
    for a, b in connections:
        if b.parent is c:
            setv(c, b.name, getv(a.parent, a.name))


for c in order:
    c.fmu.enterInitializationMode()
    feed(c)
    c.fmu.exitInitializationMode()


def report():
    row = {}
    for n in names:
        comp, var = n.split(".", 1)
        row[n] = getv(by_name[comp], var)
    return row


rows = [(0.0, report())]
t = 0.0
while t < stop - 1e-12:
    h = min(step, stop - t)
    for c in order:
        feed(c)
        c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    t += h
    rows.append((t, report()))
for c in components:
    c.fmu.terminate()
    c.fmu.freeInstance()
    shutil.rmtree(c.dir, ignore_errors=True)
shutil.rmtree(unzip, ignore_errors=True)
with open(out, "w") as f:
    f.write("order " + " ".join(c.name for c in order) + "\n")
    for t, row in rows:
        f.write("row %r %s\n" % (t, " ".join(repr(float(row[n])) for n in names)))
"#;

const REPORTED: [&str; 5] = [
    "stability.nUnstable",
    "stability.minDampingRatio",
    "stability.frequencyAtMin",
    "curving.contactAngleHigh",
    "curving.normalForceLow",
];

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

#[test]
fn curve_to_stability_agrees_with_corrugation_run_in_our_master_and_in_fmpy() {
    let dir = TempDir::new("corrugation-ssp-test").unwrap();
    let stability = dir.path().join("WheelsetTrackStability.fmu");
    let curving = dir.path().join("VehicleCurving.fmu");
    package(&cdylib(), &stability).unwrap_or_else(|e| panic!("packaging: {e}"));
    package(&cdylib_named(CURVING_CDYLIB_FILE_NAME), &curving)
        .unwrap_or_else(|e| panic!("packaging: {e}"));
    let ssp = dir.path().join("CurveToStability.ssp");
    let written = write_curve_to_stability(&curving, &stability, &ssp).unwrap();
    assert_eq!(written.connections.len(), 15, "{:?}", written.connections);
    assert!(written.connections.contains(&(
        "curving.contactAngleLow".into(),
        "stability.contactAngleLow".into()
    )));
    let config = dir.path().join("small.toml");
    std::fs::write(&config, SMALL_CONFIG).unwrap();

    // corrugation run, FMU route, at its defaults (the paper's curve).
    let args = corrugation::cli::run::RunArgs::parse_from([
        "--fmu".to_string(),
        stability.display().to_string(),
        "--config".into(),
        config.display().to_string(),
    ])
    .unwrap();
    let reference = corrugation::cli::run::report(&args).unwrap_or_else(|e| panic!("run: {e}"));
    let expected = [
        reference.stability.n_unstable as f64,
        reference.stability.min_damping_ratio,
        reference.stability.frequency_at_min_hz,
        reference.operating_point.high.contact_angle_deg(),
        reference.operating_point.low.normal_force.given().unwrap(),
    ];
    println!("corrugation run: {expected:?}");
    assert!(expected[0] >= 1.0, "the paper's curve has an unstable mode");

    // Our master: initialisation and one step of 1 s with unchanged inputs.
    let mut system = CosimSystem::open(&ssp).unwrap();
    system
        .set_parameter("stability.configFile", &config.display().to_string())
        .unwrap();
    let columns = system.columns();
    let index: Vec<usize> = REPORTED
        .iter()
        .map(|n| columns.iter().position(|c| c == n).unwrap())
        .collect();
    let options = RunOptions {
        experiment: system.experiment(None, None, Some(1.0)).unwrap(),
        sampling: InputSampling::StepStart,
        input: None,
    };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let summary = system
        .run(
            &options,
            &mut |_, row| {
                rows.push(index.iter().map(|&i| row[i].as_f64().unwrap()).collect());
                Ok(())
            },
            &mut |_, _, _| {},
        )
        .unwrap();
    assert_eq!(summary.step_order, ["curving", "stability"]);
    assert_eq!(rows.len(), 2);
    for row in &rows {
        for (k, name) in REPORTED.iter().enumerate() {
            assert!(
                close(row[k], expected[k]),
                "cosim {name}: {} vs run {}",
                row[k],
                expected[k]
            );
        }
    }
    assert!(matches!(
        system.parameter_values().iter().find(|(n, _)| n == "curving.radius"),
        Some((_, Value::Real(r))) if *r == 300.0
    ));

    // A curve entry as an input series, sampled at each step's end: straight (R 100 km),
    // half-way (R 600 m, cant 50 mm), the curve; the last row is the curve's verdict.
    let entry = "time,curving.radius,curving.cant\n0,100000,0\n1,600,0.05\n2,300,0.1\n";
    let options = RunOptions {
        experiment: system.experiment(Some(0.0), Some(2.0), Some(1.0)).unwrap(),
        sampling: InputSampling::StepEnd,
        input: Some(corrugation::cosim::InputTable::parse(entry, "entry.csv").unwrap()),
    };
    let radius = columns.iter().position(|c| c == "curving.radius").unwrap();
    let mut entry_rows: Vec<(f64, Vec<f64>)> = Vec::new();
    system
        .run(
            &options,
            &mut |_, row| {
                let values = index.iter().map(|&i| row[i].as_f64().unwrap()).collect();
                entry_rows.push((row[radius].as_f64().unwrap(), values));
                Ok(())
            },
            &mut |_, _, _| {},
        )
        .unwrap();
    let radii: Vec<f64> = entry_rows.iter().map(|r| r.0).collect();
    assert_eq!(radii, [100_000.0, 600.0, 300.0]);
    // The curving is path-independent (1e-9); the stability FMU reached R 300 m by
    // re-analysing the model it prepared at R 600 m (the contacts stayed on their mesh nodes),
    // which agrees with a fresh analysis to the re-analysis tolerance of tests/reanalysis.rs
    // (3e-6 on ξ; f to 1e-6 relative).
    let end = &entry_rows[2].1;
    for k in [0, 3, 4] {
        assert!(
            close(end[k], expected[k]),
            "entry's end {}: {} vs run {}",
            REPORTED[k],
            end[k],
            expected[k]
        );
    }
    assert!(
        (end[1] - expected[1]).abs() <= 3e-6,
        "entry's end ξ {} vs run {}",
        end[1],
        expected[1]
    );
    assert!(
        (end[2] - expected[2]).abs() <= 1e-6 * expected[2],
        "entry's end f {} vs run {}",
        end[2],
        expected[2]
    );
    assert!(
        entry_rows[0].1[3] < 10.0,
        "on the straight the high contact is on the tread: {:?}",
        entry_rows[0].1
    );
    assert!(
        entry_rows[1].1[1] > expected[1],
        "R 600 m is less unstable than R 300 m: {:?}",
        entry_rows[1].1
    );

    // fmpy's SSP reader (schema-validated) and FMI host.
    let python = fmpy_python();
    let script = dir.path().join("ssp_fmpy.py");
    std::fs::write(&script, SCRIPT).unwrap();
    let out = dir.path().join("fmpy.txt");
    let sets = format!(
        "{{\"stability.configFile\": {:?}}}",
        config.display().to_string()
    );
    let stdout = run(Command::new(&python)
        .arg(&script)
        .arg(&ssp)
        .args(["1", "1"])
        .arg(&out)
        .arg(&sets)
        .args(REPORTED))
    .unwrap_or_else(|e| panic!("{e}"));
    print!("{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.lines().any(|l| l == "order curving stability"),
        "{text}"
    );
    let fmpy_rows: Vec<Vec<f64>> = text
        .lines()
        .filter_map(|l| l.strip_prefix("row "))
        .map(|l| {
            l.split_whitespace()
                .skip(1)
                .map(|v| v.parse().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(fmpy_rows.len(), 2, "{text}");
    for row in &fmpy_rows {
        for (k, name) in REPORTED.iter().enumerate() {
            assert!(
                close(row[k], expected[k]),
                "fmpy {name}: {} vs run {}",
                row[k],
                expected[k]
            );
        }
    }
}
