//! The library's errors come in the category a caller can act on (`corrugation::Error`), with
//! the message the user has always read: range checks as `OutOfRange` naming the key, limits
//! as `ResourceLimit`, failed eigen solves as `Eigen`, where it happened as `Context`.

use corrugation::eigen::friction_free::FrictionFreeSpectrum;
use corrugation::eigen::EigenError;
use corrugation::fe::beam::BeamSection;
use corrugation::fe::{Material, Model};
use corrugation::stability::model_size::ModelSizeEstimate;
use corrugation::stability::{NormalForce, OperatingPoint, StabilityConfig};
use corrugation::Error;
use faer::Mat;

fn config_error(toml: &str) -> Error {
    StabilityConfig::from_toml_str(toml).expect_err(toml)
}

#[test]
fn a_bad_lanczos_tolerance_is_out_of_range_and_names_its_key() {
    let e = config_error("[solver.lanczos]\nritz_tolerance = -1.0\n");
    assert_eq!(
        e.to_string(),
        "solver.lanczos.ritz_tolerance must be in (0, 1e-3], got -1"
    );
    match &e {
        Error::OutOfRange {
            parameter, value, ..
        } => assert_eq!(
            (parameter.as_str(), *value),
            ("solver.lanczos.ritz_tolerance", -1.0)
        ),
        other => panic!("not OutOfRange: {other:?}"),
    }
    assert!(e.is_input());
    let e = config_error("[solver.lanczos]\nmax_solve_seconds = 0.0\n");
    assert!(
        matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "solver.lanczos.max_solve_seconds"),
        "{e:?}"
    );
    // Inconsistent counts are input, but no single range.
    let e = config_error("[solver.lanczos]\nblock_size = 0\n");
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
}

#[test]
fn configuration_ranges_name_the_key_and_the_value() {
    let e = config_error("mu = -0.1\n");
    assert_eq!(e.to_string(), "mu must be finite and ≥ 0, got -0.1");
    assert!(matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "mu"));
    let e = config_error("[track]\nKRV = -5.0\n");
    assert_eq!(
        e.to_string(),
        "track parameter KRV must be finite and > 0, got -5"
    );
    assert!(matches!(&e, Error::OutOfRange { parameter, value, .. }
        if parameter == "track parameter KRV" && *value == -5.0));
    let e = config_error("[solver]\nmax_memory_gib = -2.0\n");
    assert!(matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "max_memory_gib"));
    let e = config_error("[solver]\nf_min_hz = 900.0\nf_max_hz = 100.0\n");
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
}

#[test]
fn a_toml_error_is_input_in_the_context_of_its_line() {
    let e = config_error("[track]\nKRV = 1e8\nKRV = 2e8\n");
    match &e {
        Error::Context { context, source } => {
            assert_eq!(context, "configuration, line 3");
            assert!(matches!(**source, Error::InvalidInput(_)), "{source:?}");
        }
        other => panic!("no context: {other:?}"),
    }
    assert!(e.is_input());
}

#[test]
fn an_unknown_profile_keeps_the_vehicle_error_behind_the_key() {
    let e = config_error("wheel_profile = \"no-such-profile.csv\"\n");
    assert!(
        e.to_string()
            .starts_with("wheel_profile \"no-such-profile.csv\": "),
        "{e}"
    );
    assert!(matches!(e.root(), Error::Vehicle(_)), "{e:?}");
}

#[test]
fn a_model_too_large_for_the_memory_or_time_limit_is_a_resource_limit() {
    let e = config_error("[solver]\nmax_memory_gib = 1e-6\n");
    assert!(matches!(e, Error::ResourceLimit(_)), "{e:?}");
    assert!(e.to_string().starts_with("the model is too large"), "{e}");
    assert!(!e.is_input());
    let estimate = ModelSizeEstimate::of(&StabilityConfig::default()).unwrap();
    estimate.check(f64::INFINITY).unwrap();
    let e = estimate.check_time(1e-6).unwrap_err();
    assert!(matches!(e, Error::ResourceLimit(_)), "{e:?}");
    assert!(e.to_string().contains("max_solve_seconds"), "{e}");
}

#[test]
fn a_failing_eigen_solve_surfaces_as_the_eigen_error() {
    // M = diag(1, −1) is not positive definite: the companion matrix cannot be formed.
    let mass = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => 1.0,
        (1, 1) => -1.0,
        _ => 0.0,
    });
    let stiffness = Mat::<f64>::identity(2, 2);
    let damping = Mat::<f64>::zeros(2, 2);
    let normals = vec![vec![1.0, 0.0]];
    let e = FrictionFreeSpectrum::new(
        mass.as_ref(),
        damping.as_ref(),
        stiffness.as_ref(),
        &normals,
    )
    .unwrap_err();
    assert!(matches!(e, Error::Eigen(EigenError::Input(_))), "{e:?}");
    assert_eq!(
        e.to_string(),
        "the (reduced) mass matrix is not positive definite"
    );
    // A well-posed system whose contacts touch no mode: the method's own check refuses it.
    let mass = Mat::<f64>::identity(2, 2);
    let untouched = vec![vec![0.0, 0.0]];
    let e = FrictionFreeSpectrum::new(
        mass.as_ref(),
        damping.as_ref(),
        stiffness.as_ref(),
        &untouched,
    )
    .unwrap_err();
    assert!(matches!(e, Error::Solver(_)), "{e:?}");
    assert_eq!(e.to_string(), "no real mode takes part in the contacts");
}

#[test]
fn element_data_out_of_range_names_the_property() {
    let mut section = BeamSection::rectangle(0.1, 0.2, 0.3);
    section.validate().unwrap();
    section.iy_m4 = 0.0;
    let e = section.validate().unwrap_err();
    assert_eq!(
        e.to_string(),
        "beam section iy_m4 must be finite and > 0, got 0"
    );
    assert!(matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "beam section iy_m4"));
    let material = Material {
        poisson_ratio: 0.5,
        ..Material::PAPER_STEEL
    };
    let e = material.validate().unwrap_err();
    assert!(matches!(e, Error::InvalidInput(_)), "{e:?}");
    assert_eq!(
        e.to_string(),
        "Poisson's ratio must lie in (-1, 0.5), got 0.5"
    );
}

#[test]
fn a_model_that_cannot_be_assembled_converts_to_error_model() {
    let e: Error = Model::new().assemble().unwrap_err().into();
    assert!(matches!(e, Error::Model(_)), "{e:?}");
    assert_eq!(e.to_string(), "the model has no free DOFs");
}

#[test]
fn an_operating_point_names_the_wheel_as_the_context_of_its_bad_value() {
    let fig4 = OperatingPoint::paper_fig4();
    let mut op = fig4;
    op.low.contact_angle_rad = 80.0_f64.to_radians();
    let e = op.validate().unwrap_err();
    assert!(
        matches!(&e, Error::Context { context, source }
            if context == "low wheel" && matches!(**source, Error::InvalidInput(_))),
        "{e:?}"
    );
    assert!(e.is_input());
    let mut op = fig4;
    op.high.normal_force = NormalForce::Given(90e3);
    assert!(matches!(op.validate(), Err(Error::InvalidInput(_))));
    op.low.normal_force = NormalForce::Given(-1.0);
    let e = op.validate().unwrap_err();
    assert_eq!(
        e.to_string(),
        "low wheel: normal force must be > 0 N, got -1"
    );
    assert!(
        matches!(e.root(), Error::OutOfRange { parameter, value, .. }
        if parameter == "normal force" && *value == -1.0)
    );
    let e = fig4.with_mu(f64::NAN).validate().unwrap_err();
    assert!(matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "mu"));
}

#[test]
fn a_track_built_with_a_bad_parameter_says_which_and_stays_out_of_range() {
    use corrugation::track::{build_track, RailMesh, RailModel, TrackParameters};
    let params = TrackParameters {
        krv_n_per_m: -5.0,
        ..TrackParameters::default()
    };
    let e = build_track(
        &mut Model::new(),
        &params,
        RailModel::Beam,
        &RailMesh::default(),
    )
    .expect_err("a negative KRV");
    assert_eq!(
        e.to_string(),
        "track parameter KRV must be finite and > 0, got -5"
    );
    assert!(
        matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "track parameter KRV"),
        "{e:?}"
    );
}
