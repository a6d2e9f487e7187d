//! Our FMI 2.0 host (`corrugation::fmi`) against two FMUs:
//!
//! - `WheelsetTrackStability.fmu`, packaged in the test from the corrugation-fmu cdylib that
//!   cargo builds for this crate's tests (crate-type cdylib): `cargo test --release` leaves it
//!   beside this test executable, in `target/release/deps/libcorrugation_fmu.so` (only
//!   `cargo build` also copies it to `target/release/`, which is looked at second). Its
//!   outputs after initialisation and after each of three steps with changing inputs equal
//!   the library's own analysis (`corrugation::stability::PreparedAnalysis`) with the same
//!   configuration and operating point;
//! - `FirstOrderLag.fmu`, an independent FMU written in C (`tests/data/c_fmu/`), compiled
//!   here with gcc: results against the closed form, every variable type, logging, errors.
//!
//! And the host's errors: a library lacking an FMI function, a wrong platform folder, a
//! malformed or incomplete modelDescription.xml, a library that is not ours for packaging.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use support::{cdylib, operating_point_of_inputs, workspace_root, SMALL_CONFIG};

use corrugation::fmi::archive::{read_entries, write_zip, TempDir};
use corrugation::fmi::package::package;
use corrugation::fmi::{Causality, FmiError, Fmu, InstantiateOptions, Status, Value, VariableType};
use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig};

/// Our FMU, packaged once per test process.
fn packaged() -> &'static Path {
    static FMU: OnceLock<(TempDir, PathBuf)> = OnceLock::new();
    &FMU.get_or_init(|| {
        let dir = TempDir::new("corrugation-host-test").unwrap();
        let out = dir.path().join("WheelsetTrackStability.fmu");
        let report = package(&cdylib(), &out).unwrap_or_else(|e| panic!("packaging: {e}"));
        assert_eq!(report.model_identifier, "WheelsetTrackStability");
        (dir, out)
    })
    .1
}

/// Compiles the C FMU (with extra gcc `defines`) and zips it into `dir`.
fn c_fmu(dir: &Path, defines: &[&str]) -> PathBuf {
    let source = workspace_root().join("tests/data/c_fmu");
    let so = dir.join("FirstOrderLag.so");
    let output = Command::new("gcc")
        .args(["-shared", "-fPIC", "-O2", "-Wall", "-o"])
        .arg(&so)
        .args(defines)
        .arg(source.join("first_order_lag.c"))
        .arg("-lm")
        .output()
        .unwrap_or_else(|e| panic!("gcc is needed to build the C test FMU: {e}"));
    assert!(
        output.status.success(),
        "gcc failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let fmu = dir.join("FirstOrderLag.fmu");
    let xml = std::fs::read(source.join("modelDescription.xml")).unwrap();
    let binary = std::fs::read(&so).unwrap();
    write_zip(
        &fmu,
        &[
            ("modelDescription.xml", xml.as_slice()),
            ("binaries/linux64/FirstOrderLag.so", binary.as_slice()),
        ],
    )
    .unwrap();
    fmu
}

fn expect_error<T: std::fmt::Debug>(result: Result<T, FmiError>) -> FmiError {
    match result {
        Ok(value) => panic!("expected an error, got {value:?}"),
        Err(e) => e,
    }
}

#[test]
fn c_fmu_first_order_lag_matches_the_closed_form() {
    let dir = TempDir::new("corrugation-host-c").unwrap();
    let fmu = Fmu::open(&c_fmu(dir.path(), &[])).unwrap();
    let md = fmu.model_description();
    assert_eq!(md.model_name, "FirstOrderLag");
    assert_eq!(md.co_simulation.model_identifier, "FirstOrderLag");
    assert!(md.co_simulation.can_handle_variable_communication_step_size);
    assert_eq!(md.default_experiment.unwrap().step_size, Some(0.01));
    let t = md.variable("T").unwrap();
    assert_eq!(
        (t.unit.as_deref(), t.start.clone()),
        (Some("s"), Some(Value::Real(0.5)))
    );
    assert_eq!(
        md.variable("method").unwrap().variable_type,
        VariableType::Enumeration
    );
    assert_eq!(md.with_causality(Causality::Output).count(), 2);

    // Explicit Euler: x_n = u + (x0 - u) (1 - h/T)^n. Two instances live at once.
    let options = InstantiateOptions {
        logging_on: true,
        ..Default::default()
    };
    let mut euler = fmu.instantiate_with("euler", options).unwrap();
    let mut exact = fmu.instantiate("exact").unwrap();
    let (x0, u, h, tau) = (1.0, 2.0, 0.1, 0.5);
    for instance in [&mut euler, &mut exact] {
        instance.setup_experiment(None, 0.0, Some(2.0)).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.set_real("x0", x0).unwrap();
        instance.set_real("u", u).unwrap();
    }
    exact.set_integer("method", 2).unwrap();
    exact
        .set_value("label", &Value::String("exponential λ".into()))
        .unwrap();
    exact.set_boolean("clampNegative", true).unwrap();
    for instance in [&mut euler, &mut exact] {
        instance.exit_initialization_mode().unwrap();
        assert_eq!(instance.get_real("x").unwrap(), x0);
    }
    for n in 1..=20 {
        let t = (n - 1) as f64 * h;
        euler.do_step(t, h).unwrap();
        exact.do_step(t, h).unwrap();
        let closed_euler = u + (x0 - u) * (1.0 - h / tau).powi(n);
        let closed_exact = u + (x0 - u) * (-(n as f64) * h / tau).exp();
        assert!(
            (euler.get_real("x").unwrap() - closed_euler).abs() < 1e-12,
            "step {n}"
        );
        assert!(
            (exact.get_real("x").unwrap() - closed_exact).abs() < 1e-12,
            "step {n}"
        );
        assert_eq!(euler.get_integer("steps").unwrap(), n);
    }
    assert!((exact.last_successful_time().unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(exact.get_string("label").unwrap(), "exponential λ");
    assert_eq!(exact.get_value("method").unwrap(), Value::Enumeration(2));
    assert!(exact.get_boolean("clampNegative").unwrap());
    assert!(!euler.get_boolean("clampNegative").unwrap());
    // By value reference: T, x0, u, x.
    let values = euler.get_reals(&[0, 1, 2, 3]).unwrap();
    assert_eq!(&values[..3], &[tau, x0, u]);

    // Logging: a message without conversions, and "%s" with its argument expanded.
    euler.terminate().unwrap();
    let log = euler.take_log();
    let messages: Vec<&str> = log.iter().map(|r| r.message.as_str()).collect();
    assert_eq!(
        messages,
        ["instantiated (plain message, no conversions)", "terminated"],
        "{log:?}"
    );
    assert!(log
        .iter()
        .all(|r| r.instance_name == "euler" && r.status == Status::Ok));
    assert!(exact.log().is_empty(), "logging is off for `exact`");
}

#[test]
fn c_fmu_errors_carry_the_fmu_log() {
    let dir = TempDir::new("corrugation-host-c-errors").unwrap();
    let fmu = Fmu::open(&c_fmu(dir.path(), &[])).unwrap();

    // The host's own checks: unknown names and wrong types.
    let mut lag = fmu.instantiate("lag").unwrap();
    let error = expect_error(lag.set_real("nope", 1.0)).to_string();
    assert_eq!(error, "FirstOrderLag has no variable named \"nope\"");
    let error = expect_error(lag.set_real("steps", 1.0)).to_string();
    assert!(
        error.contains("\"steps\" of FirstOrderLag is Integer, not Real"),
        "{error}"
    );
    let error = expect_error(lag.get_integer("label")).to_string();
    assert!(error.contains("is String, not Integer"), "{error}");

    // "%u" expanded from the first variadic argument.
    let error = expect_error(lag.get_reals(&[99]));
    assert_eq!(
        error.to_string(),
        "fmi2GetReal returned fmi2Error: [fmi2Error] logStatusError: unknown value reference 99"
    );
    assert_eq!(error.log().len(), 1);
    drop(lag);

    // "%s" with a formatted argument.
    let mut lag = fmu.instantiate("lag").unwrap();
    lag.setup_experiment(None, 0.0, None).unwrap();
    lag.enter_initialization_mode().unwrap();
    lag.exit_initialization_mode().unwrap();
    let error = expect_error(lag.do_step(0.0, -1.0));
    match &error {
        FmiError::Status {
            function,
            status,
            log,
            ..
        } => {
            assert_eq!((*function, *status), ("fmi2DoStep", Status::Error));
            assert_eq!(
                log[0].message,
                "communication step size must be > 0, got -1"
            );
            assert_eq!(log[0].category, "logStatusError");
        }
        other => panic!("{other:?}"),
    }
    lag.reset().unwrap();
    lag.enter_initialization_mode().unwrap();
    lag.exit_initialization_mode().unwrap();
    let error = expect_error(lag.set_real("T", 2.0)).to_string();
    assert!(error.contains("T and x0 are fixed parameters"), "{error}");
    drop(lag);

    // A floating-point conversion is logged verbatim (documented limitation).
    let mut lag = fmu.instantiate("lag").unwrap();
    lag.set_real("T", 0.0).unwrap();
    lag.enter_initialization_mode().unwrap();
    let error = expect_error(lag.exit_initialization_mode()).to_string();
    assert!(
        error.contains("time constant T = %g must be > 0"),
        "{error}"
    );

    // A wrong GUID: fmi2Instantiate returns NULL, with the FMU's reason.
    let fmu_path = dir.path().join("FirstOrderLag.fmu");
    let entries: Vec<(String, Vec<u8>)> = read_entries(&fmu_path)
        .unwrap()
        .into_iter()
        .map(|(name, bytes)| {
            if name == "modelDescription.xml" {
                let xml = String::from_utf8(bytes)
                    .unwrap()
                    .replace("first-order-lag}", "other}");
                (name, xml.into_bytes())
            } else {
                (name, bytes)
            }
        })
        .collect();
    let wrong_guid = dir.path().join("wrong_guid.fmu");
    write_zip(&wrong_guid, &entries).unwrap();
    let error = expect_error(Fmu::open(&wrong_guid).unwrap().instantiate("x")).to_string();
    assert!(
        error.starts_with("fmi2Instantiate of FirstOrderLag returned NULL"),
        "{error}"
    );
    assert!(error.contains("wrong GUID"), "{error}");
}

#[test]
fn missing_fmi_symbol_is_named() {
    let dir = TempDir::new("corrugation-host-missing").unwrap();
    let error = expect_error(Fmu::open(&c_fmu(dir.path(), &["-DOMIT_FMI2DOSTEP"])));
    match &error {
        FmiError::MissingSymbols { missing, .. } => assert_eq!(missing, &["fmi2DoStep"]),
        other => panic!("{other:?}"),
    }
    let text = error.to_string();
    assert!(
        text.ends_with(
            "FirstOrderLag.so lacks 1 of the 34 FMI 2.0 co-simulation functions: fmi2DoStep"
        ),
        "{text}"
    );

    // Packaging a library that is not corrugation-fmu names the missing export.
    let error = expect_error(package(
        &dir.path().join("FirstOrderLag.so"),
        &dir.path().join("out.fmu"),
    ))
    .to_string();
    assert!(
        error.contains("does not export corrugation_fmu_model_description"),
        "{error}"
    );
}

/// The packaged FMU's entries with `edit` applied (None drops an entry), written to `name`.
fn rewritten(
    dir: &Path,
    name: &str,
    edit: impl Fn(&str, Vec<u8>) -> Option<(String, Vec<u8>)>,
) -> PathBuf {
    let entries: Vec<(String, Vec<u8>)> = read_entries(packaged())
        .unwrap()
        .into_iter()
        .filter_map(|(n, bytes)| edit(&n, bytes))
        .collect();
    let path = dir.join(name);
    write_zip(&path, &entries).unwrap();
    path
}

#[test]
fn wrong_platform_and_bad_model_descriptions() {
    let dir = TempDir::new("corrugation-host-bad").unwrap();
    let entries = read_entries(packaged()).unwrap();
    let names: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/WheelsetTrackStability.so",
            "documentation/index.html"
        ]
    );

    let win64 = rewritten(dir.path(), "win64.fmu", |n, b| {
        Some((
            n.replace(
                "binaries/linux64/WheelsetTrackStability.so",
                "binaries/win64/WheelsetTrackStability.dll",
            ),
            b,
        ))
    });
    assert_eq!(
        expect_error(Fmu::open(&win64)).to_string(),
        "the FMU has no binaries/linux64/ folder for this host; it has binaries for: win64"
    );

    let no_binary = rewritten(dir.path(), "renamed.fmu", |n, b| {
        Some((n.replace("WheelsetTrackStability.so", "Other.so"), b))
    });
    let error = expect_error(Fmu::open(&no_binary)).to_string();
    assert_eq!(
        error,
        "the FMU has binaries/linux64/ but not binaries/linux64/WheelsetTrackStability.so"
    );

    let with_xml = |name: &str, change: &dyn Fn(String) -> String| {
        rewritten(dir.path(), name, |n, b| {
            if n == "modelDescription.xml" {
                Some((
                    n.to_string(),
                    change(String::from_utf8(b).unwrap()).into_bytes(),
                ))
            } else {
                Some((n.to_string(), b))
            }
        })
    };
    let malformed = with_xml("malformed.fmu", &|xml| {
        xml.replacen("</ModelVariables>", "", 1)
    });
    let error = expect_error(Fmu::open(&malformed)).to_string();
    assert!(
        error.starts_with("invalid modelDescription.xml: not well-formed XML:"),
        "{error}"
    );

    let no_guid = with_xml("no_guid.fmu", &|xml| {
        let start = xml.find(" guid=\"").unwrap();
        let end = start + 7 + xml[start + 7..].find('"').unwrap() + 1;
        format!("{}{}", &xml[..start], &xml[end..])
    });
    assert_eq!(
        expect_error(Fmu::open(&no_guid)).to_string(),
        "invalid modelDescription.xml: <fmiModelDescription> lacks the required attribute guid"
    );

    let missing = rewritten(dir.path(), "missing.fmu", |n, b| {
        (n != "modelDescription.xml").then(|| (n.to_string(), b))
    });
    assert!(expect_error(Fmu::open(&missing))
        .to_string()
        .contains("the FMU has no modelDescription.xml at its root"));

    let traversal = rewritten(dir.path(), "traversal.fmu", |n, b| {
        Some((n.replace("documentation/", "../"), b))
    });
    let error = expect_error(Fmu::open(&traversal)).to_string();
    assert!(error.contains("path traversal refused"), "{error}");
}

/// The operating point the FMU analyses: its inputs' start values, with `set` applied.
fn operating_point(fmu: &Fmu, set: &[(&str, f64)]) -> OperatingPoint {
    let md = fmu.model_description();
    let value = |name: &str| -> f64 {
        set.iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
            .or_else(|| md.variable(name)?.start.as_ref()?.as_f64())
            .unwrap_or_else(|| panic!("no start value for {name}"))
    };
    operating_point_of_inputs(value)
}

#[test]
fn packaged_fmu_outputs_equal_the_library() {
    let fmu = Fmu::open(packaged()).unwrap();
    let md = fmu.model_description();
    assert_eq!(md.co_simulation.model_identifier, "WheelsetTrackStability");
    // The contract's names (docs/contracts.md §6) with their causality and type.
    use Causality::{Input, Output, Parameter};
    let mut contract: Vec<(String, Causality, VariableType)> = vec![
        ("fidelity".into(), Parameter, VariableType::Integer),
        ("configFile".into(), Parameter, VariableType::String),
        ("nUnstable".into(), Output, VariableType::Integer),
    ];
    for p in [
        "mu",
        "KRV",
        "KRL",
        "CRV",
        "CRL",
        "KSV",
        "KSL",
        "CSV",
        "CSL",
        "sleeperSpacing",
        "trackLength",
        "fMin",
        "fMax",
    ] {
        contract.push((p.into(), Parameter, VariableType::Real));
    }
    for side in ["High", "Low"] {
        for i in [
            "normalForce",
            "contactAngle",
            "tractionAngle",
            "lateralCreepSign",
            "saturation",
        ] {
            contract.push((format!("{i}{side}"), Input, VariableType::Real));
        }
    }
    contract.push(("speed".into(), Input, VariableType::Real));
    for o in [
        "minDampingRatio",
        "frequencyAtMin",
        "wavelengthAtMin",
        "lowRailShareAtMin",
        "highRailShareAtMin",
        "couplingHigh",
        "couplingLow",
        "couplingWindowHighMin",
        "couplingWindowHighMax",
        "couplingWindowLowMin",
        "couplingWindowLowMax",
        "mode[1].frequency",
        "mode[1].dampingRatio",
        "mode[1].lowRailShare",
    ] {
        contract.push((o.into(), Output, VariableType::Real));
    }
    for (name, causality, ty) in &contract {
        let v = md.require(name).unwrap();
        assert_eq!((v.causality, v.variable_type), (*causality, *ty), "{name}");
    }

    let dir = TempDir::new("corrugation-host-config").unwrap();
    let config_path = dir.path().join("small.toml");
    std::fs::write(&config_path, SMALL_CONFIG).unwrap();
    let mut config = StabilityConfig::from_toml_str(SMALL_CONFIG).unwrap();
    config.track.track_length_m = 2.4;

    // The small mesh makes the solver warn (a residual above its bound): the FMU reports it
    // as fmi2Warning, and the library puts it in its report's warnings.
    let options = InstantiateOptions {
        accept_warnings: true,
        ..Default::default()
    };
    let mut instance = fmu.instantiate_with("host test", options).unwrap();
    instance.setup_experiment(None, 0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance
        .set_string("configFile", config_path.to_str().unwrap())
        .unwrap();
    instance.set_real("trackLength", 2.4).unwrap();
    let forces = [("normalForceHigh", 86_000.0), ("normalForceLow", 70_000.0)];
    for (name, value) in forces {
        instance.set_real(name, value).unwrap();
    }
    instance
        .exit_initialization_mode()
        .unwrap_or_else(|e| panic!("{e}"));

    // (inputs set before the step, analysed at its end); the first row is the initialisation.
    let steps: [&[(&str, f64)]; 4] = [
        &[],
        &[("tractionAngleHigh", 30.0), ("tractionAngleLow", 30.0)],
        &[("tractionAngleHigh", 60.0), ("tractionAngleLow", 60.0)],
        &[
            ("tractionAngleHigh", 60.0),
            ("tractionAngleLow", 60.0),
            ("contactAngleLow", 5.0),
        ],
    ];
    let mut prepared: Option<PreparedAnalysis> = None;
    for (k, set) in steps.iter().enumerate() {
        if k > 0 {
            for (name, value) in *set {
                instance.set_real(name, *value).unwrap();
            }
            instance
                .do_step((k - 1) as f64, 1.0)
                .unwrap_or_else(|e| panic!("step {k}: {e}"));
        }
        let mut inputs: Vec<(&str, f64)> = forces.to_vec();
        inputs.extend_from_slice(set);
        let op = operating_point(&fmu, &inputs);
        if !prepared
            .as_ref()
            .is_some_and(|p| p.reusable_for(&config, &op))
        {
            prepared =
                Some(PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {}).unwrap());
        }
        let report = prepared.as_ref().unwrap().analyse(&op).unwrap();

        let fmu_warnings: Vec<String> = instance
            .take_log()
            .into_iter()
            .filter(|r| r.status == Status::Warning)
            .map(|r| r.message)
            .collect();
        println!(
            "step {k}: FMU warnings {fmu_warnings:?}, library warnings {:?}",
            report.warnings
        );
        assert_eq!(
            fmu_warnings.is_empty(),
            report.warnings.is_empty(),
            "step {k}"
        );
        let n_unstable = instance.get_integer("nUnstable").unwrap();
        let xi = instance.get_real("minDampingRatio").unwrap();
        let f = instance.get_real("frequencyAtMin").unwrap();
        let wavelength = instance.get_real("wavelengthAtMin").unwrap();
        let low = instance.get_real("lowRailShareAtMin").unwrap();
        println!(
            "step {k}: {set:?}: FMU nUnstable {n_unstable} ξmin {xi:.8} at {f:.3} Hz; library {} {:.8} at {:.3} Hz",
            report.n_unstable, report.min_damping_ratio, report.frequency_at_min_hz
        );
        assert_eq!(n_unstable as usize, report.n_unstable, "step {k}");
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-9 + 1e-6 * b.abs(),
                "step {k} {what}: FMU {a}, library {b}"
            );
        };
        close(xi, report.min_damping_ratio, "minDampingRatio");
        close(f, report.frequency_at_min_hz, "frequencyAtMin");
        close(wavelength, report.wavelength_at_min_m, "wavelengthAtMin");
        close(low, report.low_rail_share_at_min, "lowRailShareAtMin");
        let coupling = report.coupling.expect("the band holds a mode");
        for (name, value) in [
            ("couplingHigh", coupling.high.c),
            ("couplingLow", coupling.low.c),
            ("couplingWindowHighMin", coupling.high.window_min),
            ("couplingWindowHighMax", coupling.high.window_max),
            ("couplingWindowLowMin", coupling.low.window_min),
            ("couplingWindowLowMax", coupling.low.window_max),
            (
                "couplingShiftHigh",
                coupling.high.shift_to_edge_m.unwrap_or(0.0),
            ),
            (
                "couplingShiftLow",
                coupling.low.shift_to_edge_m.unwrap_or(0.0),
            ),
        ] {
            close(instance.get_real(name).unwrap(), value, name);
        }
        let unstable: Vec<_> = report.modes.iter().filter(|m| m.unstable).collect();
        if let Some(first) = unstable
            .iter()
            .min_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz))
        {
            close(
                instance.get_real("mode[1].frequency").unwrap(),
                first.frequency_hz,
                "mode[1].frequency",
            );
            close(
                instance.get_real("mode[1].dampingRatio").unwrap(),
                first.damping_ratio,
                "mode[1].dampingRatio",
            );
        } else {
            assert_eq!(instance.get_real("mode[1].frequency").unwrap(), 0.0);
        }
    }

    // A bad input is an fmi2Error with the FMU's reason, not a crash.
    let error = expect_error(instance.set_real("tractionAngleHigh", f64::NAN));
    assert!(
        matches!(
            error,
            FmiError::Status {
                status: Status::Error,
                ..
            }
        ),
        "{error}"
    );
    assert!(!error.log().is_empty(), "the FMU logs why: {error}");
    println!("bad input: {error}");
}
