//! The FMU through its C API: the exported `extern "C"` functions called directly (through
//! the rlib), with a Rust logger that records every message.
//!
//! The C logger is variadic; the FMU always calls it with the format "%s" and one string
//! argument, so the test logger is a plain `extern "C"` function of six arguments adapted by
//! `logger_from_fixed_arity` (sound on x86-64 System V and AArch64 Linux, see its doc); the
//! recorder and logger are the shared harness's (`support::capi`, also used by the FMU-state
//! tests and the curving FMU's tests).
//!
//! Full model solves take seconds even on the small configuration used here, so the tests
//! share one library reference solve and change mostly the friction state (cheap). The
//! tests take a process-wide lock so that the memory measurement of the instantiate/free
//! cycles sees no other test's allocations.

mod support;

use std::ffi::{CStr, CString};
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard, OnceLock};
use support::capi::{callbacks, LogLine, Recorder};
use support::{check_generated_section, SMALL_CONFIG};

use corrugation::stability::{
    OperatingPoint, PreparedAnalysis, ShareScope, Sign, StabilityConfig, StabilityReport,
};
use corrugation_fmu::fmi2::*;
use corrugation_fmu::variables::{default_operating_point, variable_by_name, variables, K_MODES};
use corrugation_fmu::{documentation_html, model_description_xml, variables_markdown, GUID};

fn serial() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

fn small_config_path() -> &'static PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let path =
            std::env::temp_dir().join(format!("corrugation-fmu-small-{}.toml", std::process::id()));
        std::fs::write(&path, SMALL_CONFIG).unwrap();
        path
    })
}

/// An instance with its recorder; freed on drop.
struct Fmu {
    c: fmi2Component,
    recorder: Box<Recorder>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

/// Instantiates with `guid`; `Err` carries the log when fmi2Instantiate returned NULL.
fn instantiate(name: &str, guid: &str, resources: Option<&str>) -> Result<Fmu, Vec<LogLine>> {
    let recorder = Box::<Recorder>::default();
    let functions = callbacks(&recorder);
    let (name, guid) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
    let resources = resources.map(|r| CString::new(r).unwrap());
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            resources.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
            &*functions,
            0,
            1,
        )
    };
    if c.is_null() {
        return Err(recorder.lines.lock().unwrap().clone());
    }
    Ok(Fmu {
        c,
        recorder,
        _callbacks: functions,
    })
}

/// An analysing call succeeded: fmi2OK, or fmi2Warning when the solver has doubts (the small
/// test configuration has a synthesis residual above the library's warning level).
fn solved(status: fmi2Status) -> bool {
    matches!(status, fmi2Status::Ok | fmi2Status::Warning)
}

fn vr(name: &str) -> u32 {
    variable_by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

impl Fmu {
    fn new(name: &str) -> Fmu {
        instantiate(name, GUID, None).expect("instantiates")
    }

    /// A small-configuration instance in initialization mode.
    fn small(name: &str) -> Fmu {
        let fmu = Fmu::new(name);
        assert_eq!(
            fmu.set_string("configFile", small_config_path().to_str().unwrap()),
            fmi2Status::Ok
        );
        assert_eq!(fmu.set_real("trackLength", 2.4), fmi2Status::Ok);
        assert_eq!(
            unsafe { fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0) },
            fmi2Status::Ok
        );
        assert_eq!(
            unsafe { fmi2EnterInitializationMode(fmu.c) },
            fmi2Status::Ok
        );
        fmu
    }

    fn set_real(&self, name: &str, value: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr(name), 1, &value) }
    }

    fn set_string(&self, name: &str, value: &str) -> fmi2Status {
        let value = CString::new(value).unwrap();
        unsafe { fmi2SetString(self.c, &vr(name), 1, &value.as_ptr()) }
    }

    fn real(&self, name: &str) -> f64 {
        let mut x = f64::NAN;
        assert!(
            solved(unsafe { fmi2GetReal(self.c, &vr(name), 1, &mut x) }),
            "{name}"
        );
        x
    }

    fn integer(&self, name: &str) -> i32 {
        let mut i = -1;
        assert!(
            solved(unsafe { fmi2GetInteger(self.c, &vr(name), 1, &mut i) }),
            "{name}"
        );
        i
    }

    fn string(&self, name: &str) -> String {
        let mut s: fmi2String = std::ptr::null();
        assert_eq!(
            unsafe { fmi2GetString(self.c, &vr(name), 1, &mut s) },
            fmi2Status::Ok
        );
        unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
    }

    fn log(&self) -> Vec<LogLine> {
        self.recorder.lines.lock().unwrap().clone()
    }

    /// The last logStatusError message.
    fn last_error(&self) -> String {
        let lines = self.log();
        let line = lines
            .iter()
            .rev()
            .find(|l| l.category == "logStatusError")
            .unwrap_or_else(|| panic!("no error logged: {lines:?}"))
            .clone();
        assert_eq!(line.status, fmi2Status::Error);
        line.message
    }

    fn events_since(&self, start: usize) -> Vec<String> {
        self.log()[start..]
            .iter()
            .filter(|l| l.category == "logEvents")
            .map(|l| l.message.clone())
            .collect()
    }

    fn outputs(&self) -> Outputs {
        let modes = (1..=K_MODES)
            .map(|k| {
                ["frequency", "dampingRatio", "lowRailShare", "highRailShare"]
                    .map(|f| self.real(&format!("mode[{k}].{f}")))
            })
            .collect();
        Outputs {
            n_unstable: self.integer("nUnstable"),
            n_modes: self.integer("nModes"),
            at_min: [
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
                "couplingShiftHigh",
                "couplingShiftLow",
            ]
            .map(|n| self.real(n)),
            modes,
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// The outputs, from the FMU or computed from a library report.
#[derive(Debug, Clone, PartialEq)]
struct Outputs {
    n_unstable: i32,
    n_modes: i32,
    /// min ξ, f, wavelength, low-rail share, high-rail share; the coupling diagnostic: c
    /// high, c low, the high window (min, max), the low window (min, max), the shifts to the
    /// nearest edge (high, low; 0 when undefined).
    at_min: [f64; 13],
    /// The K slots: f, ξ, low-rail share, high-rail share.
    modes: Vec<[f64; 4]>,
}

impl Outputs {
    fn of(report: &StabilityReport) -> Outputs {
        let unstable: Vec<_> = report.modes.iter().filter(|m| m.unstable).collect();
        let k = report.coupling.expect("the band holds a mode");
        Outputs {
            n_unstable: report.n_unstable as i32,
            n_modes: report.modes.len() as i32,
            at_min: [
                report.min_damping_ratio,
                report.frequency_at_min_hz,
                report.wavelength_at_min_m,
                report.low_rail_share_at_min,
                report.high_rail_share_at_min,
                k.high.c,
                k.low.c,
                k.high.window_min,
                k.high.window_max,
                k.low.window_min,
                k.low.window_max,
                k.high.shift_to_edge_m.unwrap_or(0.0),
                k.low.shift_to_edge_m.unwrap_or(0.0),
            ],
            modes: (0..K_MODES)
                .map(|k| {
                    unstable.get(k).map_or([0.0; 4], |m| {
                        [
                            m.frequency_hz,
                            m.damping_ratio,
                            m.shares.unwrap().low_rail,
                            m.shares.unwrap().high_rail,
                        ]
                    })
                })
                .collect(),
        }
    }

    /// Equal counts, min ξ within 1e-12, everything else within 1e-9 relative.
    fn assert_matches(&self, expected: &Outputs, what: &str) {
        assert_eq!(self.n_unstable, expected.n_unstable, "{what}: nUnstable");
        assert_eq!(self.n_modes, expected.n_modes, "{what}: nModes");
        assert!(
            (self.at_min[0] - expected.at_min[0]).abs() <= 1e-12,
            "{what}: min ξ {self:?} vs {expected:?}"
        );
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        for (a, b) in self.at_min.iter().zip(&expected.at_min) {
            assert!(
                close(*a, *b),
                "{what}: at-min outputs {:?} vs {:?}",
                self.at_min,
                expected.at_min
            );
        }
        for (k, (a, b)) in self.modes.iter().zip(&expected.modes).enumerate() {
            assert!(
                a.iter().zip(b).all(|(x, y)| close(*x, *y)),
                "{what}: mode[{}] {a:?} vs {b:?}",
                k + 1
            );
        }
    }
}

/// The library's analysis of the default operating point under the small configuration,
/// computed once per test process.
fn reference() -> &'static (StabilityConfig, Mutex<PreparedAnalysis>) {
    static REFERENCE: OnceLock<(StabilityConfig, Mutex<PreparedAnalysis>)> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let config = StabilityConfig::from_toml_str(SMALL_CONFIG).unwrap();
        let prepared = PreparedAnalysis::new(
            &config,
            &default_operating_point().with_mu(config.mu),
            &mut |_| {},
        )
        .unwrap();
        (config, Mutex::new(prepared))
    })
}

fn reference_outputs(mu: f64, op: &OperatingPoint) -> Outputs {
    let (config, prepared) = reference();
    let prepared = prepared.lock().unwrap();
    let mut config = config.clone();
    config.mu = mu;
    assert!(prepared.reusable_for(&config, op));
    Outputs::of(&prepared.analyse(&OperatingPoint { mu, ..*op }).unwrap())
}

#[test]
fn guid_mismatch_and_wrong_type_give_null_and_a_log_line() {
    let _serial = serial();
    let log = instantiate("wrong", "{00000000-0000-0000-0000-000000000000}", None)
        .err()
        .expect("NULL");
    assert!(
        log.iter()
            .any(|l| l.category == "logStatusError" && l.message.contains("GUID mismatch")),
        "{log:?}"
    );
    assert_eq!(log[0].instance, "wrong");
    let recorder = Recorder::default();
    let functions = callbacks(&recorder);
    let guid = CString::new(GUID).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            c"me".as_ptr(),
            0,
            guid.as_ptr(),
            std::ptr::null(),
            &*functions,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(recorder.lines.lock().unwrap()[0]
        .message
        .contains("co-simulation"));
    // The packager's exports give the same texts as the Rust functions.
    let xml = unsafe {
        CStr::from_ptr(corrugation_fmu::description::corrugation_fmu_model_description())
    };
    assert_eq!(xml.to_str().unwrap(), model_description_xml());
    assert!(model_description_xml().contains(&format!("guid=\"{GUID}\"")));
    let html = unsafe {
        CStr::from_ptr(corrugation_fmu::description::corrugation_fmu_documentation_html())
    };
    assert_eq!(html.to_str().unwrap(), documentation_html());
}

#[test]
fn calls_out_of_order_are_errors_with_a_log_line() {
    let _serial = serial();
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetVersion()) }, c"2.0");
    assert_eq!(
        unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) },
        c"default"
    );
    // Resource locations in the accepted spellings; a bad one is tolerated with a warning.
    for uri in ["file:///tmp/x%20y/resources", "file:/tmp/r", "not a uri"] {
        let fmu = instantiate("res", GUID, Some(uri)).expect("instantiates");
        let warned = fmu.log().iter().any(|l| l.category == "logStatusWarning");
        assert_eq!(warned, uri == "not a uri", "{uri}");
    }
    let fmu = Fmu::new("order");
    let s = unsafe { fmi2DoStep(fmu.c, 0.0, 1.0, 1) };
    assert_eq!(s, fmi2Status::Error);
    assert!(
        fmu.last_error()
            .starts_with("fmi2DoStep: may not be called in state instantiated"),
        "{}",
        fmu.last_error()
    );
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2ExitInitializationMode(fmu.c) },
        fmi2Status::Error
    );
    assert!(fmu
        .last_error()
        .contains("fmi2ExitInitializationMode: may not be called in state instantiated"));
    // In the error state only Reset, FreeInstance, the getters and logging settings work.
    assert_eq!(
        unsafe { fmi2EnterInitializationMode(fmu.c) },
        fmi2Status::Error
    );
    assert!(fmu.last_error().contains("state error"));
    assert_eq!(fmu.real("mu"), 0.4);
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    // Getters are not allowed before initialization mode.
    let mut x = 0.0;
    assert_eq!(
        unsafe { fmi2GetReal(fmu.c, &vr("mu"), 1, &mut x) },
        fmi2Status::Error
    );
    assert!(fmu.last_error().contains("allowed in: initializationMode"));
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    assert_eq!(fmu.set_real("minDampingRatio", 0.0), fmi2Status::Error);
    assert!(fmu.last_error().contains("is an output"));
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    // FMU state is supported (fmu/tests/state.rs); a NULL state pointer is an error.
    assert_eq!(
        unsafe { fmi2GetFMUstate(fmu.c, std::ptr::null_mut()) },
        fmi2Status::Error
    );
    assert!(fmu.last_error().contains("NULL array"));
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    let unknown = c"logEverything".as_ptr();
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, 1, 1, &unknown) },
        fmi2Status::Error
    );
    assert!(fmu.last_error().contains("unknown log category"));
    // A fixed parameter cannot change after initialisation; a missing config file is a
    // logged error of fmi2ExitInitializationMode, and the instance recovers after Reset.
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    assert_eq!(
        fmu.set_string("configFile", "/nonexistent/config.toml"),
        fmi2Status::Ok
    );
    assert_eq!(
        unsafe { fmi2EnterInitializationMode(fmu.c) },
        fmi2Status::Ok
    );
    assert_eq!(fmu.string("configFile"), "/nonexistent/config.toml");
    assert_eq!(
        unsafe { fmi2ExitInitializationMode(fmu.c) },
        fmi2Status::Error
    );
    assert!(fmu.last_error().contains("/nonexistent/config.toml"));
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2EnterInitializationMode(fmu.c) },
        fmi2Status::Ok
    );
    assert_eq!(
        fmu.string("configFile"),
        "",
        "Reset restores the start values"
    );
}

#[test]
fn bad_inputs_are_rejected_with_a_reason_and_the_instance_recovers_after_reset() {
    let _serial = serial();
    let fmu = Fmu::new("bad");
    let cases = [
        ("speed", f64::NAN, "speed = NaN is not a finite number"),
        ("normalForceLow", 0.0, "normalForceLow = 0 must be > 0"),
        (
            "contactAngleHigh",
            76.0,
            "contactAngleHigh = 76 must lie in [0, 75]",
        ),
        (
            "tractionAngleLow",
            -1.0,
            "tractionAngleLow = -1 must lie in [0, 90]",
        ),
        (
            "lateralCreepSignHigh",
            0.0,
            "lateralCreepSignHigh = 0 must be +1 or -1",
        ),
        (
            "saturationLow",
            1.5,
            "saturationLow = 1.5 must lie in (0, 1]",
        ),
        ("mu", f64::INFINITY, "mu = inf is not a finite number"),
    ];
    for (name, value, reason) in cases {
        assert_eq!(fmu.set_real(name, value), fmi2Status::Error, "{name}");
        assert_eq!(fmu.last_error(), format!("fmi2SetReal: {reason}"));
        assert_eq!(
            fmu.set_real("speed", 20.0),
            fmi2Status::Error,
            "unusable before Reset"
        );
        assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    }
    let fidelity = vr("fidelity");
    assert_eq!(
        unsafe { fmi2SetInteger(fmu.c, &fidelity, 1, &7) },
        fmi2Status::Error
    );
    assert!(fmu.last_error().contains("fidelity = 7"));
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    // Usable again: values set, read back in initialization mode.
    assert_eq!(fmu.set_real("speed", 20.0), fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2EnterInitializationMode(fmu.c) },
        fmi2Status::Ok
    );
    assert_eq!(fmu.real("speed"), 20.0);
    assert_eq!(fmu.real("contactAngleHigh"), 37.02);
}

#[test]
fn steps_match_the_library_and_reuse_the_prepared_modes() {
    let _serial = serial();
    let fmu = Fmu::small("steps");
    // An output read during initialisation is computed on demand; fmi2ExitInitializationMode
    // then finds nothing changed.
    let mut op = default_operating_point();
    let initial = reference_outputs(0.4, &op);
    assert_eq!(fmu.integer("nUnstable"), initial.n_unstable);
    let mark = fmu.log().len();
    assert!(
        solved(unsafe { fmi2ExitInitializationMode(fmu.c) }),
        "{:?}",
        fmu.log()
    );
    assert!(fmu
        .events_since(mark)
        .iter()
        .any(|e| e.contains("unchanged")));
    fmu.outputs().assert_matches(&initial, "initialisation");
    // The solver's doubts reach the log as fmi2Warning lines (those of the analysis a step
    // makes: shares, and so eigenvectors, of the unstable and least-damped modes only).
    let (config, prepared) = reference();
    let doubts = prepared
        .lock()
        .unwrap()
        .analyse_with(
            &OperatingPoint {
                mu: config.mu,
                ..op
            },
            ShareScope::UnstableAndLeastDamped,
        )
        .unwrap()
        .warnings;
    for doubt in &doubts {
        let logged = fmu.log().into_iter().any(|l| {
            l.category == "logStatusWarning"
                && l.status == fmi2Status::Warning
                && l.message.contains(doubt.as_str())
        });
        assert!(logged, "{doubt}");
    }
    // Parameters read back the effective values: from the file unless set.
    assert_eq!(fmu.real("fMax"), 1000.0);
    assert_eq!(fmu.real("trackLength"), 2.4);
    assert_eq!(fmu.real("mu"), 0.4);

    // Step 1: friction state (traction angles, tunable mu) → prepared modes re-used.
    let mark = fmu.log().len();
    for (name, value) in [
        ("tractionAngleHigh", 20.0),
        ("tractionAngleLow", 10.0),
        ("mu", 0.35),
    ] {
        assert_eq!(fmu.set_real(name, value), fmi2Status::Ok);
    }
    (op.high.traction_angle_rad, op.low.traction_angle_rad) =
        (20.0_f64.to_radians(), 10.0_f64.to_radians());
    assert!(
        solved(unsafe { fmi2DoStep(fmu.c, 0.0, 0.5, 1) }),
        "{:?}",
        fmu.log()
    );
    assert!(fmu
        .events_since(mark)
        .iter()
        .any(|e| e.contains("re-using")));
    fmu.outputs()
        .assert_matches(&reference_outputs(0.35, &op), "step 1");

    // Step 2: saturation, creep sign and speed → re-used as well.
    let mark = fmu.log().len();
    for (name, value) in [
        ("saturationLow", 0.8),
        ("lateralCreepSignHigh", -1.0),
        ("speed", 15.0),
    ] {
        assert_eq!(fmu.set_real(name, value), fmi2Status::Ok);
    }
    (op.low.saturation, op.high.lateral_creep, op.speed_mps) = (0.8, Sign::Minus, 15.0);
    assert!(solved(unsafe { fmi2DoStep(fmu.c, 0.5, 0.5, 0) }));
    assert!(fmu
        .events_since(mark)
        .iter()
        .any(|e| e.contains("re-using")));
    fmu.outputs()
        .assert_matches(&reference_outputs(0.35, &op), "step 2");

    // A step with unchanged inputs keeps the outputs without solving; a step that does not
    // start where the last one ended is an error.
    let mark = fmu.log().len();
    assert!(solved(unsafe { fmi2DoStep(fmu.c, 1.0, 0.25, 0) }));
    assert!(fmu
        .events_since(mark)
        .iter()
        .any(|e| e.contains("unchanged")));
    assert_eq!(
        unsafe { fmi2DoStep(fmu.c, 3.0, 0.25, 0) },
        fmi2Status::Error
    );
    assert!(fmu.last_error().contains("is not the time reached, 1.25 s"));

    // Reset keeps the prepared modes: the same contact state re-initialises cheaply.
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    assert_eq!(
        fmu.set_string("configFile", small_config_path().to_str().unwrap()),
        fmi2Status::Ok
    );
    assert_eq!(fmu.set_real("mu", 0.35), fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2EnterInitializationMode(fmu.c) },
        fmi2Status::Ok
    );
    let mark = fmu.log().len();
    assert!(solved(unsafe { fmi2ExitInitializationMode(fmu.c) }));
    assert!(fmu
        .events_since(mark)
        .iter()
        .any(|e| e.contains("re-using")));
    fmu.outputs().assert_matches(
        &reference_outputs(0.35, &default_operating_point()),
        "after reset",
    );

    // Step 3: a contact angle that takes the wheelset off the high rail's flange (both
    // contacts move onto other tread elements) → the model is rebuilt.
    let mark = fmu.log().len();
    assert_eq!(fmu.set_real("contactAngleHigh", 3.0), fmi2Status::Ok);
    assert!(solved(unsafe { fmi2DoStep(fmu.c, 0.0, 1.0, 0) }));
    assert!(fmu
        .events_since(mark)
        .iter()
        .any(|e| e.contains("building the model")));
    let mut op3 = default_operating_point();
    op3.high.contact_angle_rad = 3.0_f64.to_radians();
    let mut config = reference().0.clone();
    config.mu = 0.35;
    let prepared3 = PreparedAnalysis::new(&config, &op3.with_mu(config.mu), &mut |_| {}).unwrap();
    op3.mu = 0.35;
    let direct = prepared3.analyse(&op3).unwrap();
    fmu.outputs()
        .assert_matches(&Outputs::of(&direct), "step 3");

    // Step 4: a contact angle that keeps the contact on its mesh nodes → the prepared model is
    // re-used (the moved contact replaces its spring in the low-rank update).
    let mark = fmu.log().len();
    assert_eq!(fmu.set_real("contactAngleHigh", 3.1), fmi2Status::Ok);
    assert!(solved(unsafe { fmi2DoStep(fmu.c, 1.0, 1.0, 0) }));
    assert!(fmu
        .events_since(mark)
        .iter()
        .any(|e| e.contains("re-using")));
    let mut op4 = op3;
    op4.high.contact_angle_rad = 3.1_f64.to_radians();
    let moved = prepared3.analyse(&op4).unwrap();
    assert!(moved.solve.complex_solver.starts_with("low_rank_update"));
    fmu.outputs().assert_matches(&Outputs::of(&moved), "step 4");
    let mut t = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(fmu.c, 2, &mut t) },
        fmi2Status::Ok
    );
    assert_eq!(t, 2.0);
    assert_eq!(unsafe { fmi2DoStep(fmu.c, 2.0, 0.0, 0) }, fmi2Status::Error);
    assert!(fmu
        .last_error()
        .contains("communicationStepSize must be > 0"));

    // Issue 22: a reset back to the start values (the default contacts, prepared first) and
    // then the host's inputs again (prepared in step 3) re-use both prepared analyses: no
    // rebuild at each reset.
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
    assert_eq!(
        fmu.set_string("configFile", small_config_path().to_str().unwrap()),
        fmi2Status::Ok
    );
    assert_eq!(fmu.set_real("mu", 0.35), fmi2Status::Ok);
    assert_eq!(
        unsafe { fmi2EnterInitializationMode(fmu.c) },
        fmi2Status::Ok
    );
    let mark = fmu.log().len();
    assert!(solved(unsafe { fmi2ExitInitializationMode(fmu.c) }));
    assert_eq!(fmu.set_real("contactAngleHigh", 3.1), fmi2Status::Ok);
    assert!(solved(unsafe { fmi2DoStep(fmu.c, 0.0, 1.0, 0) }));
    let events = fmu.events_since(mark);
    assert!(
        events.iter().all(|e| !e.contains("building the model")),
        "{events:?}"
    );
    assert_eq!(events.iter().filter(|e| e.contains("re-using")).count(), 2);
    fmu.outputs()
        .assert_matches(&Outputs::of(&moved), "after the second reset");
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
}

#[test]
fn four_threads_with_one_instance_each_give_the_results_of_one_thread() {
    let _serial = serial();
    let mut op = default_operating_point();
    op.high.traction_angle_rad = 30.0_f64.to_radians();
    let expected = reference_outputs(0.4, &op);
    let results: Vec<(Outputs, Outputs)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|i| {
                s.spawn(move || {
                    let fmu = Fmu::small(&format!("thread{i}"));
                    assert!(solved(unsafe { fmi2ExitInitializationMode(fmu.c) }));
                    let initial = fmu.outputs();
                    assert_eq!(fmu.set_real("tractionAngleHigh", 30.0), fmi2Status::Ok);
                    assert!(solved(unsafe { fmi2DoStep(fmu.c, 0.0, 1.0, 0) }));
                    assert!(fmu.log().iter().all(|l| l.instance == format!("thread{i}")));
                    (initial, fmu.outputs())
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let initial = reference_outputs(0.4, &default_operating_point());
    for (i, (first, stepped)) in results.iter().enumerate() {
        first.assert_matches(&initial, &format!("thread {i}, initialisation"));
        stepped.assert_matches(&expected, &format!("thread {i}, step"));
        assert_eq!(stepped, &results[0].1, "threads agree exactly");
    }
}

/// Resident set size (bytes) from /proc/self/statm (4 KiB pages, x86-64 Linux).
fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    statm
        .split_whitespace()
        .nth(1)
        .unwrap()
        .parse::<u64>()
        .unwrap()
        * 4096
}

#[test]
fn instantiate_free_cycles_keep_memory_bounded() {
    let _serial = serial();
    let cycle = |i: usize| {
        let fmu = Fmu::new(&format!("cycle{i}"));
        assert_eq!(
            fmu.set_string("configFile", &"x".repeat(4096)),
            fmi2Status::Ok
        );
        assert_eq!(fmu.set_real("speed", 10.0 + i as f64), fmi2Status::Ok);
        assert_eq!(fmu.set_real("speed", f64::NAN), fmi2Status::Error);
        assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2Status::Ok);
        assert_eq!(
            unsafe { fmi2EnterInitializationMode(fmu.c) },
            fmi2Status::Ok
        );
        assert_eq!(fmu.string("configFile"), "");
    };
    for i in 0..20 {
        cycle(i);
    }
    let before = rss_bytes();
    for i in 0..200 {
        cycle(i);
    }
    let growth = rss_bytes().saturating_sub(before);
    println!("RSS growth over 200 instantiate/free cycles: {growth} bytes");
    assert!(
        growth < 512 * 1024,
        "RSS grew by {growth} bytes over 200 cycles"
    );
}

#[test]
fn docs_list_every_variable() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/fmu.md");
    check_generated_section(&path, "variables", &variables_markdown());
    let doc = std::fs::read_to_string(&path).unwrap();
    for v in variables() {
        assert!(doc.contains(&format!("`{}`", v.name)), "{}", v.name);
    }
}

#[test]
fn default_normal_forces_are_the_wheelset_equilibrium_of_the_defaults() {
    let built = corrugation::stability::model::build_stability_model(
        &StabilityConfig::default(),
        &OperatingPoint::paper_fig4(),
    )
    .unwrap();
    let op = default_operating_point();
    let given = [
        op.high.normal_force.given().unwrap(),
        op.low.normal_force.given().unwrap(),
    ];
    for (contact, n) in built.contacts.iter().zip(given) {
        assert!(
            (contact.input.normal_force_n - n).abs() <= 0.5,
            "{} vs {n}",
            contact.input.normal_force_n
        );
    }
}

#[test]
fn model_description_is_complete() {
    let xml = model_description_xml();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("fmiVersion"), Some("2.0"));
    assert_eq!(root.attribute("guid"), Some(GUID));
    let cs = root
        .children()
        .find(|n| n.has_tag_name("CoSimulation"))
        .unwrap();
    assert_eq!(
        cs.attribute("modelIdentifier"),
        Some("WheelsetTrackStability")
    );
    let units: Vec<&str> = root
        .descendants()
        .filter(|n| n.has_tag_name("Unit"))
        .filter_map(|n| n.attribute("name"))
        .collect();
    let scalars: Vec<_> = root
        .descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .collect();
    assert_eq!(scalars.len(), variables().len());
    let mut outputs = Vec::new();
    for (i, s) in scalars.iter().enumerate() {
        assert_eq!(s.attribute("valueReference"), Some(i.to_string().as_str()));
        let ty = s.first_element_child().unwrap();
        if let Some(unit) = ty.attribute("unit") {
            assert!(units.contains(&unit), "{unit}");
        }
        if s.attribute("causality") == Some("output") {
            outputs.push((i + 1).to_string());
            assert_eq!(s.attribute("initial"), Some("calculated"));
            assert!(ty.attribute("start").is_none());
        } else {
            assert!(ty.attribute("start").is_some(), "{:?}", s.attribute("name"));
        }
    }
    for section in ["Outputs", "InitialUnknowns"] {
        let listed: Vec<&str> = root
            .descendants()
            .find(|n| n.has_tag_name(section))
            .unwrap()
            .children()
            .filter(|n| n.has_tag_name("Unknown"))
            .filter_map(|n| n.attribute("index"))
            .collect();
        assert_eq!(listed, outputs, "{section}");
    }
    let names: Vec<&str> = scalars.iter().filter_map(|s| s.attribute("name")).collect();
    for contract in [
        "mu",
        "fidelity",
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
        "speed",
        "normalForceHigh",
        "normalForceLow",
        "contactAngleHigh",
        "contactAngleLow",
        "tractionAngleHigh",
        "tractionAngleLow",
        "lateralCreepSignHigh",
        "lateralCreepSignLow",
        "saturationHigh",
        "saturationLow",
        "nUnstable",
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
        "couplingShiftHigh",
        "couplingShiftLow",
        "mode[1].frequency",
        "mode[1].dampingRatio",
        "mode[1].lowRailShare",
        "mode[10].lowRailShare",
    ] {
        assert!(names.contains(&contract), "{contract}");
    }
}
