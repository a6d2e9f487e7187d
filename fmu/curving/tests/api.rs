//! The VehicleCurving FMU through its C API (the shared harness of fmu/tests/support) and
//! through our FMI host on the packaged .fmu: outputs equal to `corrugation curve`'s solver
//! (`corrugation_vehicle::curve_report`, what the command prints) and to the operating point
//! `corrugation run` feeds the stability analysis; bad inputs; a curve that does not solve;
//! calls out of order, a wrong GUID; 4 threads; 200 instantiate/free cycles; FMU state.

#[path = "../../tests/support/mod.rs"]
mod support;

use corrugation::fmi::archive::TempDir;
use corrugation::fmi::package::{package, CURVING_CDYLIB_FILE_NAME};
use corrugation::fmi::Fmu;
use corrugation::stability::curve_operating_point;
use corrugation_fmi2::fmi2Status;
use corrugation_fmu_curving::variables::{variables, N_WHEELSETS};
use corrugation_vehicle::side::Side;
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use support::capi::{
    check_bad_state_bytes, check_calls_out_of_order, check_instantiate_free_cycles,
    check_state_round_trip, Inst,
};
use support::check_generated_section;
use support::host_state::check_host_state_round_trip;

const OK: fmi2Status = fmi2Status::Ok;

/// The tests take a process-wide lock, so that the memory measurement of the
/// instantiate/free cycles sees no other test's allocations.
fn serial() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

fn api() -> support::capi::Api {
    crate::capi_of!(corrugation_fmu_curving)
}

/// An instance initialised at the start values (the paper's curve).
fn initialised<'a>(api: &'a support::capi::Api, name: &str) -> Inst<'a> {
    let inst = Inst::new(api, name);
    assert_eq!(inst.setup(), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), OK, "{:?}", inst.log());
    inst
}

/// The outputs of wheelset `k` (1-based) as the FMU names them, with the values
/// `corrugation curve`'s report gives (the mapping of `corrugation run`).
fn expected(curve: &Curve, k: usize) -> Vec<(String, f64)> {
    let (solution, report) = corrugation_vehicle::curve_report(&Vehicle::default(), curve).unwrap();
    let w = &report.wheelsets[k - 1];
    let p = corrugation_fmu_curving::model::wheelset_point(&solution.contacts[k - 1], w, k - 1)
        .unwrap();
    let mut out = Vec::new();
    for (side, input, c) in [
        ("High", p.high, &w.contacts.high),
        ("Low", p.low, &w.contacts.low),
    ] {
        out.extend([
            (
                format!("normalForce{side}"),
                input.normal_force.given().unwrap(),
            ),
            (format!("contactAngle{side}"), input.contact_angle_deg()),
            (format!("tractionAngle{side}"), input.traction_angle_deg()),
            (
                format!("lateralCreepSign{side}"),
                input.lateral_creep.value(),
            ),
            (
                format!("longitudinalCreepSign{side}"),
                input.longitudinal_creep.value(),
            ),
            (format!("saturation{side}"), input.saturation),
            (
                format!("wheelPosition{side}"),
                input.wheel_position_m.unwrap(),
            ),
            (format!("yOverQ{side}"), c.y_over_q),
        ]);
        // The solution's own numbers, to the mapping (no second formula): the same radians
        // and newtons; the report's degrees are the same angle (rad.to_degrees(), where the
        // mapping's degrees are those that give back the radians exactly: within 2 ulps).
        let principal = solution.contacts[k - 1]
            .principal(if side == "High" {
                Side::High
            } else {
                Side::Low
            })
            .unwrap();
        assert_eq!(input.contact_angle_rad, principal.point.contact_angle);
        assert!(
            (input.contact_angle_deg() - c.contact_angle_deg).abs()
                <= 4.0 * f64::EPSILON * c.contact_angle_deg.abs()
        );
        assert_eq!(input.normal_force.given(), Some(c.normal_force_n));
    }
    out.push((
        "lateralDisplacement".into(),
        w.lateral_displacement_mm * 1e-3,
    ));
    out.push(("angleOfAttack".into(), w.angle_of_attack_mrad * 1e-3));
    out
}

#[test]
fn outputs_equal_corrugation_curve_and_the_run_mapping() {
    let _serial = serial();
    let api = api();
    let inst = initialised(&api, "paper");
    let curve = Curve::paper();
    for (name, value) in expected(&curve, 1) {
        assert_eq!(inst.real(&name), value, "{name}");
        assert_eq!(
            inst.real(&format!("wheelset[1].{name}")),
            value,
            "wheelset[1].{name}"
        );
    }
    for k in 2..=N_WHEELSETS {
        for (name, value) in expected(&curve, k) {
            assert_eq!(
                inst.real(&format!("wheelset[{k}].{name}")),
                value,
                "wheelset {k} {name}"
            );
        }
    }
    assert_eq!(inst.integer("contactPositionsGiven"), 1);
    // `corrugation run`'s operating point, input by input.
    let op = curve_operating_point(
        &Vehicle::default(),
        &curve,
        corrugation::stability::StabilityConfig::default().mu,
    )
    .unwrap()
    .op;
    assert_eq!(inst.real("contactAngleHigh"), op.high.contact_angle_deg());
    assert_eq!(
        inst.real("normalForceLow"),
        op.low.normal_force.given().unwrap()
    );
    assert_eq!(inst.real("tractionAngleHigh"), op.high.traction_angle_deg());
    assert_eq!(inst.real("saturationLow"), op.low.saturation);
    assert_eq!(
        inst.real("wheelPositionHigh"),
        op.high.wheel_position_m.unwrap()
    );
    assert_eq!(
        inst.real("speed"),
        op.speed_mps,
        "the input is the stability FMU's speed"
    );
    assert_eq!(inst.real("mu"), Vehicle::default().contact.mu);
    // A step at another curve gives that curve's report.
    let other = Curve {
        radius_m: 600.0,
        cant_m: 0.06,
        speed_mps: 20.0,
        ..Curve::paper()
    };
    assert_eq!(inst.set_real("radius", 600.0), OK);
    assert_eq!(inst.set_real("cant", 0.06), OK);
    assert_eq!(inst.set_real("speed", 20.0), OK);
    assert_eq!(inst.step(0.0, 0.5), OK);
    for (name, value) in expected(&other, 1) {
        assert_eq!(inst.real(&name), value, "R 600 m: {name}");
    }
    let solved: Vec<String> = inst
        .log()
        .into_iter()
        .filter(|l| l.message.starts_with("curving solved in"))
        .map(|l| l.message)
        .collect();
    println!("{solved:#?}");
    assert_eq!(solved.len(), 2);
    let builds = inst
        .log()
        .iter()
        .filter(|l| l.message.starts_with("building the curving solver"))
        .count();
    assert_eq!(builds, 1, "the solver is built once per vehicle and gauge");
}

#[test]
fn bad_inputs_and_unsolvable_curves_are_errors_and_reset_recovers() {
    let _serial = serial();
    let api = api();
    let inst = initialised(&api, "bad");
    for (name, value, reason) in [
        ("radius", f64::NAN, "not a finite number"),
        ("radius", 0.0, "must be > 0"),
        ("radius", -300.0, "must be > 0"),
        ("cant", 0.3, "must lie in [-0.2, 0.2]"),
        ("speed", f64::INFINITY, "not a finite number"),
        ("speed", -1.0, "must lie in [0, 150]"),
    ] {
        assert_eq!(
            inst.set_real(name, value),
            fmi2Status::Error,
            "{name} = {value}"
        );
        let error = inst.last_error();
        assert!(error.contains(name) && error.contains(reason), "{error}");
        assert_eq!(inst.reset(), OK);
        assert_eq!(inst.setup(), OK);
        assert_eq!(inst.enter(), OK);
        assert_eq!(inst.exit(), OK);
    }
    assert_eq!(
        inst.set_real("mu", 0.3),
        fmi2Status::Error,
        "mu is fixed after initialisation"
    );
    assert!(inst.last_error().contains("fixed parameter"));
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.setup(), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), OK);
    // R 30 m at 70 km/h: past the overturning limit, the curving has no equilibrium.
    assert_eq!(inst.set_real("radius", 30.0), OK);
    assert_eq!(inst.step(0.0, 1.0), fmi2Status::Error);
    let error = inst.last_error();
    assert!(
        error.starts_with("fmi2DoStep: curving at R 30 m"),
        "{error}"
    );
    assert!(error.contains("no quasi-static equilibrium"), "{error}");
    assert_eq!(
        inst.step(0.0, 1.0),
        fmi2Status::Error,
        "the error state refuses steps"
    );
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.setup(), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), OK);
    assert_eq!(
        inst.real("contactAngleHigh"),
        expected(&Curve::paper(), 1)[1].1
    );
    // A vehicle that is neither built in nor a file.
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_string("vehicle", "tram"), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), fmi2Status::Error);
    assert!(inst.last_error().contains("vehicle \"tram\""));
    assert_eq!(inst.reset(), OK);
    assert_eq!(inst.set_string("vehicle", "/nonexistent/car.toml"), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), fmi2Status::Error);
    assert!(inst.last_error().contains("/nonexistent/car.toml"));
}

#[test]
fn a_vehicle_file_and_mu_are_parameters() {
    let _serial = serial();
    let api = api();
    let dir = TempDir::new("corrugation-curving-vehicle").unwrap();
    let file = dir.path().join("light.toml");
    std::fs::write(&file, "car_body_mass_kg = 30000.0\n").unwrap();
    let inst = Inst::new(&api, "file");
    assert_eq!(inst.set_string("vehicle", file.to_str().unwrap()), OK);
    assert_eq!(inst.set_real("mu", 0.3), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), OK, "{:?}", inst.log());
    let mut vehicle = Vehicle::from_toml_file(&file).unwrap();
    vehicle.contact.mu = 0.3;
    let op = curve_operating_point(
        &vehicle,
        &Curve::paper(),
        corrugation::stability::StabilityConfig::default().mu,
    )
    .unwrap()
    .op;
    assert_eq!(
        inst.real("normalForceHigh"),
        op.high.normal_force.given().unwrap()
    );
    assert_eq!(inst.real("mu"), 0.3);
    assert_ne!(
        op.high.normal_force.given().unwrap(),
        expected(&Curve::paper(), 1)[0].1
    );
}

#[test]
fn calls_out_of_order_and_a_wrong_guid() {
    let _serial = serial();
    check_calls_out_of_order(&api());
}

#[test]
fn four_threads_with_one_instance_each_give_the_results_of_one_thread() {
    let _serial = serial();
    let api = api();
    let names: Vec<String> = variables()
        .iter()
        .filter(|v| {
            matches!(
                v.binding,
                corrugation_fmu_curving::variables::Binding::Real { .. }
            )
        })
        .map(|v| v.name.clone())
        .collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let one = {
        let inst = initialised(&api, "one");
        assert_eq!(inst.set_real("radius", 400.0), OK);
        assert_eq!(inst.step(0.0, 1.0), OK);
        inst.reals(&names)
    };
    let results: Vec<Vec<f64>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|i| {
                let (api, names) = (&api, &names);
                s.spawn(move || {
                    let inst = initialised(api, &format!("thread{i}"));
                    assert_eq!(inst.set_real("radius", 400.0), OK);
                    assert_eq!(inst.step(0.0, 1.0), OK);
                    assert!(inst
                        .log()
                        .iter()
                        .all(|l| l.instance == format!("thread{i}")));
                    inst.reals(names)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, r) in results.iter().enumerate() {
        assert_eq!(r, &one, "thread {i}");
    }
}

#[test]
fn instantiate_free_cycles_keep_memory_bounded() {
    let _serial = serial();
    let api = api();
    check_instantiate_free_cycles(&api, |inst, i| {
        assert_eq!(inst.set_string("vehicle", &"x".repeat(4096)), OK);
        assert_eq!(inst.set_real("radius", 100.0 + i as f64), OK);
        assert_eq!(inst.set_real("radius", f64::NAN), fmi2Status::Error);
        assert_eq!(inst.reset(), OK);
        assert_eq!(inst.setup(), OK);
        assert_eq!(inst.enter(), OK);
        assert_eq!(
            inst.real("radius"),
            300.0,
            "reset restores the start values"
        );
        assert_eq!(inst.exit(), OK, "each cycle solves the curve once");
    });
}

const OUTPUTS: [&str; 6] = [
    "contactAngleHigh",
    "normalForceHigh",
    "lateralDisplacement",
    "yOverQHigh",
    "wheelset[4].angleOfAttack",
    "saturationLow",
];

#[test]
fn state_round_trips_through_the_c_api() {
    let _serial = serial();
    let api = api();
    let a = initialised(&api, "a");
    let fresh = Inst::new(&api, "fresh");
    let bytes = check_state_round_trip(&a, &fresh, &[("radius", 500.0)], &OUTPUTS);
    let builds = |i: &Inst| {
        i.log()
            .iter()
            .filter(|l| l.message.starts_with("building the curving solver"))
            .count()
    };
    assert_eq!(builds(&a), 1, "states share the solver");
    assert_eq!(builds(&fresh), 1);
    // The stability FMU's GUID (this test cannot link both FMUs: the same C symbols).
    check_bad_state_bytes(&fresh, &bytes, "{e2bdd523-c429-8e3f-a960-358d57d04a00}");
}

#[test]
fn state_round_trips_through_our_host_and_the_package_is_complete() {
    let _serial = serial();
    let dir = TempDir::new("corrugation-curving-host").unwrap();
    let out = dir.path().join("VehicleCurving.fmu");
    let report = package(&support::cdylib_named(CURVING_CDYLIB_FILE_NAME), &out).unwrap();
    assert_eq!(report.model_identifier, "VehicleCurving");
    assert_eq!(report.guid, corrugation_fmu_curving::GUID);
    let fmu = Fmu::open(&out).unwrap();
    assert_eq!(fmu.model_description().variables.len(), variables().len());
    check_host_state_round_trip(
        &fmu,
        |inst| {
            inst.setup_experiment(None, 0.0, None).unwrap();
            inst.enter_initialization_mode().unwrap();
            inst.exit_initialization_mode().unwrap();
        },
        &[("cant", 0.08)],
        &OUTPUTS,
    );
}

#[test]
fn docs_list_every_variable() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/fmu.md");
    check_generated_section(
        &path,
        "curving-variables",
        &corrugation_fmu_curving::variables_markdown(),
    );
}

#[test]
fn model_description_is_complete() {
    let xml = corrugation_fmu_curving::model_description_xml();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("guid"), Some(corrugation_fmu_curving::GUID));
    let cs = root
        .children()
        .find(|n| n.has_tag_name("CoSimulation"))
        .unwrap();
    assert_eq!(cs.attribute("modelIdentifier"), Some("VehicleCurving"));
    assert_eq!(cs.attribute("canGetAndSetFMUstate"), Some("true"));
    assert_eq!(cs.attribute("canSerializeFMUstate"), Some("true"));
    let names: Vec<&str> = root
        .descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .filter_map(|n| n.attribute("name"))
        .collect();
    // docs/contracts.md §6, and the stability FMU's inputs but `speed` (this FMU's input).
    for contract in [
        "vehicle",
        "mu",
        "radius",
        "cant",
        "speed",
        "normalForceHigh",
        "normalForceLow",
        "contactAngleHigh",
        "contactAngleLow",
        "tractionAngleHigh",
        "tractionAngleLow",
        "lateralCreepSignHigh",
        "lateralCreepSignLow",
        "longitudinalCreepSignHigh",
        "longitudinalCreepSignLow",
        "saturationHigh",
        "saturationLow",
        "contactPositionsGiven",
        "wheelPositionHigh",
        "wheelPositionLow",
        "lateralDisplacement",
        "angleOfAttack",
        "yOverQHigh",
        "yOverQLow",
        "wheelset[1].yOverQHigh",
        "wheelset[4].angleOfAttack",
    ] {
        assert!(names.contains(&contract), "{contract}");
    }
    assert!(corrugation_fmu_curving::documentation_html()
        .contains("<code>wheelset[4].yOverQLow</code>"));
}
