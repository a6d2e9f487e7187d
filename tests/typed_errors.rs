//! The library's public API fails with a typed [`corrugation::Error`] whose category a caller
//! can match on (issue 19, Build 5), with the one-line messages the command line prints.

use std::path::Path;

use corrugation::cosim::{CosimSystem, InputTable};
use corrugation::fmi::{FmiError, TempDir};
use corrugation::route::input::{parse_line_file, RowDefaults};
use corrugation::route::Route;
use corrugation::run::{analyse_with_fmu, FmuRequest};
use corrugation::stability::{OperatingPoint, StabilityConfig};
use corrugation::sweep::{parse_spec, parse_specs, run_to_csv, Sweep};
use corrugation::Error;

#[test]
fn a_sweep_value_outside_its_domain_is_out_of_domain_naming_the_parameter() {
    let e = parse_spec("radius-m=300,0").unwrap_err();
    match &e {
        Error::OutOfDomain {
            parameter,
            value,
            requirement,
        } => {
            assert_eq!(parameter, "radius-m");
            assert_eq!(*value, 0.0);
            assert_eq!(requirement, "must be > 0");
        }
        other => panic!("not OutOfDomain: {other:?}"),
    }
    assert_eq!(e.to_string(), "radius-m=0: must be > 0");
    assert_eq!(e.parameter(), Some("radius-m"));
    assert!(e.is_input());
    // A parameter of the operating-point table: its range in words.
    let e = parse_spec("contact-angle-low-deg=80").unwrap_err();
    assert_eq!(e.parameter(), Some("contact-angle-low-deg"));
    assert_eq!(e.to_string(), "contact-angle-low-deg=80: must lie in 0–75");
}

#[test]
fn malformed_sweep_values_are_invalid_input_under_the_parameter_name() {
    let e = parse_spec("mu=abc").unwrap_err();
    assert!(
        matches!(&e, Error::Context { context, .. } if context == "mu"),
        "{e:?}"
    );
    assert!(matches!(e.root(), Error::InvalidInput(_)), "{e:?}");
    assert_eq!(e.to_string(), "mu: 'abc' is not a number");
    assert_eq!(e.parameter(), None);
    let e = parse_specs(&["mu=0.3", "mu=0.4"]).unwrap_err();
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
    // A curve parameter without --from-curve: the sweep's combination is at fault.
    let specs = parse_specs(&["radius-m=300"]).unwrap();
    let e = Sweep::new(specs, StabilityConfig::default(), false)
        .validate()
        .unwrap_err();
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
    assert!(
        e.to_string().starts_with("radius-m is a curve parameter"),
        "{e}"
    );
}

#[test]
fn a_sweep_into_a_missing_directory_is_an_io_error_naming_the_lock_file() {
    let dir = TempDir::new("corrugation-typed-errors").unwrap();
    let out = dir.path().join("no-such-dir").join("sweep.csv");
    let specs = parse_specs(&["mu=0.3"]).unwrap();
    let sweep = Sweep::new(specs, StabilityConfig::default(), false);
    let e = run_to_csv(&sweep, &out, 1, false).unwrap_err();
    match &e {
        Error::Io { action, path, .. } => {
            assert_eq!(*action, "create the lock file");
            assert_eq!(path, &dir.path().join("no-such-dir").join("sweep.csv.lock"));
        }
        other => panic!("not Io: {other:?}"),
    }
    assert!(!e.is_input());
    assert!(
        e.to_string().starts_with(&format!(
            "cannot create the lock file {}.lock: ",
            out.display()
        )),
        "{e}"
    );
    // An existing CSV of another study is the user's to move: InvalidInput, nothing solved.
    let out = dir.path().join("other.csv");
    std::fs::write(&out, "a,b\n1,2\n").unwrap();
    let e = run_to_csv(&sweep, &out, 1, false).unwrap_err();
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
    assert!(e.to_string().contains("exists with another header"), "{e}");
}

fn defaults() -> RowDefaults {
    RowDefaults::default()
}

#[test]
fn a_missing_route_file_is_io_with_its_path_and_a_bad_one_has_the_path_in_front() {
    let dir = TempDir::new("corrugation-typed-errors").unwrap();
    let missing = dir.path().join("line.csv");
    let e = Route::from_file(&missing, StabilityConfig::default(), defaults()).unwrap_err();
    match &e {
        Error::Io {
            action,
            path,
            source,
        } => {
            assert_eq!((*action, path.as_path()), ("read", missing.as_path()));
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("not Io: {other:?}"),
    }
    assert!(
        e.to_string()
            .starts_with(&format!("cannot read {}: ", missing.display())),
        "{e}"
    );
    std::fs::write(
        &missing,
        "name,radius_m,cant_mm,speed_kmh,colour\nA,300,100,70,red\n",
    )
    .unwrap();
    let e = Route::from_file(&missing, StabilityConfig::default(), defaults()).unwrap_err();
    assert!(
        matches!(&e, Error::Context { context, .. } if Path::new(context) == missing),
        "{e:?}"
    );
    assert!(matches!(e.root(), Error::InvalidInput(_)), "{e:?}");
    assert!(e.to_string().contains(": unknown column 'colour'"), "{e}");
}

#[test]
fn a_bad_route_row_is_that_rows_typed_error() {
    let rows =
        parse_line_file("name,radius_m,cant_mm,speed_kmh\nA,300,100,70\nB,300,900,70\n").unwrap();
    let base = Path::new(".");
    let good = corrugation::route::input::resolve_row(&rows[0], &defaults(), base);
    assert!(good.is_ok(), "{good:?}");
    // A cant the vehicle crate refuses: its own error, passed up with `?`.
    let e = corrugation::route::input::resolve_row(&rows[1], &defaults(), base).unwrap_err();
    assert!(matches!(e, Error::Vehicle(_)), "{e:?}");
    assert!(e.to_string().contains("cant"), "{e}");
}

#[test]
fn a_bad_fmu_archive_is_the_fmi_hosts_archive_error() {
    let dir = TempDir::new("corrugation-typed-errors").unwrap();
    let fmu = dir.path().join("broken.fmu");
    std::fs::write(&fmu, b"not a zip archive").unwrap();
    let request = FmuRequest {
        fmu: &fmu,
        config_file: None,
        mu: None,
        fidelity: None,
        wheel: None,
    };
    let e = analyse_with_fmu(
        &request,
        &StabilityConfig::default(),
        &OperatingPoint::paper_fig4(),
    )
    .unwrap_err();
    assert!(
        matches!(e.root(), Error::Fmi(FmiError::Archive { path, .. }) if *path == fmu),
        "{e:?}"
    );
    assert!(
        e.to_string().starts_with(&format!(
            "FMU {}: invalid FMU archive {}: not a zip archive",
            fmu.display(),
            fmu.display()
        )),
        "{e}"
    );
    // An entry that climbs out of the extraction directory.
    let evil = dir.path().join("evil.fmu");
    corrugation::fmi::archive::write_zip(&evil, &[("../outside.txt", b"x".as_slice())]).unwrap();
    let e: Error = corrugation::fmi::archive::extract(&evil)
        .unwrap_err()
        .into();
    match &e {
        Error::Fmi(FmiError::Archive { path, reason }) => {
            assert_eq!(path, &evil);
            assert!(reason.contains("'..' (path traversal refused)"), "{reason}");
        }
        other => panic!("not FmiError::Archive: {other:?}"),
    }
    // The co-simulation master says which archive is no SSP.
    let e = CosimSystem::open(&evil).unwrap_err();
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
    assert!(
        e.to_string()
            .starts_with(&format!("invalid SSP archive {}: ", evil.display())),
        "{e}"
    );
}

#[test]
fn a_bad_cosim_input_table_is_invalid_input_naming_its_origin() {
    let e = InputTable::parse("time,a\n1,0\n0,1\n", "in.csv").unwrap_err();
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
    assert!(e.to_string().starts_with("in.csv: "), "{e}");
}
