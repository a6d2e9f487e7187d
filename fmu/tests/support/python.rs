//! fmpy from the tests of both FMUs: the virtual environment (created if missing), running a
//! command, and the Reference-FMUs' FMU-state check run in fmpy ([`fmpy_state_check`]).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

use super::deps_dir;

/// Runs `command`: its stdout, or the failure with stdout and stderr.
pub fn run(command: &mut Command) -> Result<String, String> {
    let shown = format!("{command:?}");
    let output = command
        .output()
        .map_err(|e| format!("cannot run {shown}: {e}"))?;
    if output.status.success() {
        Ok(String::from_utf8_lossy(&output.stdout).into_owned())
    } else {
        Err(format!(
            "{shown} failed ({}):\n{}\n{}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        ))
    }
}

/// The venv's python with fmpy importable (`<target>/fmpy-venv`, which `.ci/run` creates),
/// creating the venv if needed; panics with the reason if it cannot.
pub fn fmpy_python() -> PathBuf {
    // target/ = the parent of target/<profile>/.
    let target = deps_dir()
        .ancestors()
        .nth(2)
        .expect("target/<profile>/deps")
        .to_path_buf();
    let venv = target.join("fmpy-venv");
    let python = venv.join("bin/python");
    let has_fmpy = |python: &Path| {
        python.is_file() && run(Command::new(python).args(["-c", "import fmpy"])).is_ok()
    };
    if has_fmpy(&python) {
        return python;
    }
    eprintln!(
        "creating {} with fmpy (python3 -m venv; pip install fmpy)",
        venv.display()
    );
    let created = run(Command::new("python3").arg("-m").arg("venv").arg(&venv)).and_then(|_| {
        run(Command::new(venv.join("bin/pip")).args([
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "fmpy",
        ]))
    });
    if let Err(reason) = created {
        panic!(
            "the fmpy test needs a Python venv with fmpy at {}: {reason}",
            venv.display()
        );
    }
    assert!(
        has_fmpy(&python),
        "fmpy is not importable from {} after installing it",
        python.display()
    );
    python
}

/// The state check in fmpy (`fmpy.fmi2.FMU2Slave`): argv = fmu, then `name=value` start
/// values (Real unless the value is quoted 's:…'), `--change name=value`, `--out name`.
const STATE_SCRIPT: &str = r#"
import sys
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave

fmu = sys.argv[1]
starts, change, outs = [], [], []
args = iter(sys.argv[2:])
for a in args:
    if a == "--change":
        n, v = next(args).split("=", 1); change.append((n, float(v)))
    elif a == "--out":
        outs.append(next(args))
    else:
        n, v = a.split("=", 1); starts.append((n, v))
md = read_model_description(fmu)
unzip = extract(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
def make(name):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    return s
def apply(s):
    for n, v in change:
        s.setReal([vr[n]], [v])
out = [vr[n] for n in outs]
a = make("a")
a.setupExperiment(startTime=0.0)
for n, v in starts:
    if v.startswith("s:"):
        a.setString([vr[n]], [v[2:]])
    else:
        a.setReal([vr[n]], [float(v)])
a.enterInitializationMode()
a.exitInitializationMode()
a.doStep(0.0, 1.0)
t1 = a.getReal(out)
s1 = a.getFMUstate()
apply(a)
a.doStep(1.0, 1.0)
t2 = a.getReal(out)
a.setFMUstate(s1)
print("check restored_is_t1", a.getReal(out) == t1)
apply(a)
a.doStep(1.0, 1.0)
print("check stepped_again_is_t2", a.getReal(out) == t2)
print("check t2_differs", t2 != t1)
data = a.serializeFMUstate(s1)
a.freeFMUstate(s1)
b = make("b")
s = b.deSerializeFMUstate(data)
b.setFMUstate(s)
print("check fresh_is_t1", b.getReal(out) == t1)
apply(b)
b.doStep(1.0, 1.0)
print("check fresh_stepped_is_t2", b.getReal(out) == t2)
b.freeFMUstate(s)
for what, bad in [("truncated", data[: len(data) // 2]), ("garbage", b"not a state of ours")]:
    c = make("c_" + what)
    try:
        c.deSerializeFMUstate(bad)
        print("accepted", what)
    except Exception as e:
        print("refused", what, " ".join(str(e).split()))
    c.freeInstance()
print("values t1", t1, "t2", t2)
"#;

/// Runs the state check in fmpy on `fmu` with `starts` (`name=value`, `name=s:text` for a
/// String), one input `change` and the Real `outputs`; asserts every check and that fmpy sees
/// both bad byte strings refused (an fmi2Error raises in fmpy).
pub fn fmpy_state_check(fmu: &Path, starts: &[String], change: (&str, f64), outputs: &[&str]) {
    let python = fmpy_python();
    let script = fmu.with_extension("state.py");
    std::fs::write(&script, STATE_SCRIPT).unwrap();
    let mut command = Command::new(&python);
    command.arg(&script).arg(fmu).args(starts);
    command
        .arg("--change")
        .arg(format!("{}={:?}", change.0, change.1));
    for o in outputs {
        command.arg("--out").arg(o);
    }
    let stdout = run(&mut command).unwrap_or_else(|e| panic!("{e}"));
    print!("{stdout}");
    let checks: Vec<&str> = stdout.lines().filter(|l| l.starts_with("check ")).collect();
    assert_eq!(checks.len(), 5, "{stdout}");
    for c in checks {
        assert!(c.ends_with(" True"), "fmpy: {c}");
    }
    let refused = stdout.lines().filter(|l| l.starts_with("refused ")).count();
    assert_eq!(refused, 2, "both bad byte strings refused: {stdout}");
}
