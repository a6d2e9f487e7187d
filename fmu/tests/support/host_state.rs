//! FMU state through our FMI host (`corrugation::fmi::state`), shared by the tests of both
//! FMUs: the Reference-FMUs' round trips on a packaged `.fmu`, and refused bytes.

#![allow(dead_code)]

use corrugation::fmi::{FmiError, Fmu, Instance, InstantiateOptions};

/// An instance that accepts fmi2Warning (the solver's doubts on the small configuration).
pub fn instance(fmu: &Fmu, name: &str) -> Instance {
    let options = InstantiateOptions {
        accept_warnings: true,
        ..InstantiateOptions::default()
    };
    fmu.instantiate_with(name, options).expect("instantiates")
}

fn reals(inst: &mut Instance, names: &[&str]) -> Vec<f64> {
    names.iter().map(|n| inst.get_real(n).unwrap()).collect()
}

/// `initialise` brings an instance to stepComplete at t = 0; then as
/// `capi::check_state_round_trip`: save at t1 = 1 s, step on with `change`, restore, step
/// again (equal outputs); serialise, deserialise into a second, only instantiated instance
/// (equal outputs after restoring and after stepping); bytes of the wrong kind are errors
/// naming the reason.
pub fn check_host_state_round_trip(
    fmu: &Fmu,
    initialise: impl Fn(&mut Instance),
    change: &[(&str, f64)],
    outputs: &[&str],
) {
    let md = fmu.model_description();
    assert!(md.co_simulation.can_get_and_set_fmu_state);
    assert!(md.co_simulation.can_serialize_fmu_state);
    let mut a = instance(fmu, "host-a");
    initialise(&mut a);
    a.do_step(0.0, 1.0).unwrap();
    let at_t1 = reals(&mut a, outputs);
    let saved = a.get_fmu_state().unwrap();
    let apply = |inst: &mut Instance| {
        for (name, value) in change {
            inst.set_real(name, *value).unwrap();
        }
    };
    apply(&mut a);
    a.do_step(1.0, 1.0).unwrap();
    let at_t2 = reals(&mut a, outputs);
    assert_ne!(at_t1, at_t2);
    a.set_fmu_state(&saved).unwrap();
    assert_eq!(reals(&mut a, outputs), at_t1);
    apply(&mut a);
    a.do_step(1.0, 1.0).unwrap();
    assert_eq!(reals(&mut a, outputs), at_t2);
    // Overwriting a state in place holds the new time: it restores t2's outputs.
    let mut later = a.get_fmu_state().unwrap();
    a.set_fmu_state(&saved).unwrap();
    a.update_fmu_state(&mut later).unwrap();
    assert_eq!(reals(&mut a, outputs), at_t1);

    let bytes = a.serialize_fmu_state(&saved).unwrap();
    a.free_fmu_state(saved).unwrap();
    a.free_fmu_state(later).unwrap();
    let mut b = instance(fmu, "host-b");
    let copy = b.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(copy.guid(), md.guid);
    b.set_fmu_state(&copy).unwrap();
    assert_eq!(reals(&mut b, outputs), at_t1);
    apply(&mut b);
    b.do_step(1.0, 1.0).unwrap();
    assert_eq!(reals(&mut b, outputs), at_t2);
    b.free_fmu_state(copy).unwrap();

    let mut c = instance(fmu, "host-c");
    for (what, bad, reason) in [
        ("truncated", &bytes[..bytes.len() / 2], "truncated"),
        ("not ours", &b"PK\x03\x04 a zip file"[..], "bad magic"),
    ] {
        match c.deserialize_fmu_state(bad) {
            Err(e @ FmiError::Status { .. }) => {
                let text = e.to_string();
                assert!(text.contains("fmi2DeSerializeFMUstate"), "{what}: {text}");
                assert!(text.contains(reason), "{what}: {text}");
            }
            other => panic!("{what}: {other:?}"),
        }
        c.reset().unwrap();
    }
}
