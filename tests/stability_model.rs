//! The wheelset–track stability model at a small size (2.4 m of track, a coarse wheelset):
//! friction drives the instability, the traction angle weakens it, and the model is mirror
//! symmetric. Paper-size results are in docs/paper-comparison.md.

mod common;

use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig, StabilityReport};

fn small_config() -> StabilityConfig {
    common::small_config("")
}

fn least(report: &StabilityReport) -> f64 {
    report.min_damping_ratio
}

#[test]
fn friction_drives_the_instability_and_traction_angle_weakens_it() {
    let config = small_config();
    let op = OperatingPoint::paper_fig4();
    let prepared =
        PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {}).expect("analysis");
    let frictionless = prepared.analyse(&op.with_mu(0.0)).unwrap();
    assert_eq!(frictionless.n_unstable, 0, "μ = 0: no unstable mode");
    assert!(
        frictionless.modes.iter().all(|m| m.damping_ratio > -1e-9),
        "μ = 0: every ξ ≥ 0"
    );
    let saturated = prepared.analyse(&op.with_mu(config.mu)).unwrap();
    println!(
        "α = 0: {} unstable, least ξ {:.5} at {:.1} Hz",
        saturated.n_unstable, saturated.min_damping_ratio, saturated.frequency_at_min_hz
    );
    assert!(
        saturated.n_unstable >= 1,
        "lateral saturated creep at μ = 0.4 destabilises the model"
    );
    let mut previous = f64::NEG_INFINITY;
    for alpha in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
        let mut point = op;
        point.high.traction_angle_rad = f64::to_radians(alpha);
        point.low.traction_angle_rad = f64::to_radians(alpha);
        let report = prepared.analyse(&point.with_mu(config.mu)).unwrap();
        println!(
            "α = {alpha:>4}°: {} unstable, least ξ {:.6}",
            report.n_unstable,
            least(&report)
        );
        assert!(
            least(&report) >= previous - 1e-9,
            "least ξ must not decrease with α (at {alpha}°)"
        );
        previous = least(&report);
    }
}

#[test]
fn swapping_high_and_low_contacts_mirrors_the_shares() {
    let config = small_config();
    let mut op = OperatingPoint::paper_fig4();
    op.high.normal_force = corrugation::stability::NormalForce::Given(90_000.0);
    op.low.normal_force = corrugation::stability::NormalForce::Given(75_000.0);
    let mut mirrored = op;
    std::mem::swap(&mut mirrored.high, &mut mirrored.low);
    // The mirror image y → −y turns a force toward the high rail into one toward the low rail.
    mirrored.high.lateral_creep = corrugation::stability::Sign::of(-op.low.lateral_creep.value());
    mirrored.low.lateral_creep = corrugation::stability::Sign::of(-op.high.lateral_creep.value());
    let a = PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {})
        .unwrap()
        .analyse(&op.with_mu(config.mu))
        .unwrap();
    let b = PreparedAnalysis::new(&config, &mirrored.with_mu(config.mu), &mut |_| {})
        .unwrap()
        .analyse(&mirrored.with_mu(config.mu))
        .unwrap();
    assert_eq!(a.modes.len(), b.modes.len());
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert!(
            (x.frequency_hz - y.frequency_hz).abs() < 1e-6 * x.frequency_hz,
            "{} vs {} Hz",
            x.frequency_hz,
            y.frequency_hz
        );
        assert!(
            (x.damping_ratio - y.damping_ratio).abs() < 1e-6,
            "ξ {} vs {}",
            x.damping_ratio,
            y.damping_ratio
        );
        let distinct = a
            .modes
            .iter()
            .filter(|m| (m.frequency_hz - x.frequency_hz).abs() < 1e-3 * x.frequency_hz)
            .count()
            == 1;
        if distinct {
            let (x, y) = (x.shares.unwrap(), y.shares.unwrap());
            assert!(
                (x.high_rail - y.low_rail).abs() < 1e-4,
                "high-rail share {} vs mirrored low-rail share {}",
                x.high_rail,
                y.low_rail
            );
            assert!((x.wheelset - y.wheelset).abs() < 1e-4);
        }
    }
}

#[test]
fn bad_operating_points_are_errors() {
    let config = small_config();
    let mut op = OperatingPoint::paper_fig4();
    op.high.contact_angle_rad = f64::to_radians(80.0);
    assert!(PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {}).is_err());
    let mut op = OperatingPoint::paper_fig4();
    op.low.normal_force = corrugation::stability::NormalForce::Given(-5.0);
    op.high.normal_force = corrugation::stability::NormalForce::Given(80_000.0);
    assert!(PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {}).is_err());
    assert!(StabilityConfig::from_toml_str("[track]\nnot_a_key = 1\n").is_err());
    assert!(StabilityConfig::from_toml_str("mu = -0.1\n").is_err());
}

#[test]
fn configuration_errors_name_the_line_and_the_reason() {
    let duplicate = StabilityConfig::from_toml_str("[track]\nKRV = 1e8\nKRV = 2e8\n")
        .unwrap_err()
        .to_string();
    assert!(
        duplicate.contains("line 3") && duplicate.contains("duplicate"),
        "{duplicate}"
    );
    let material = StabilityConfig::from_toml_str("[wheelset.material]\ncolour = 1\n")
        .unwrap_err()
        .to_string();
    assert!(material.contains("colour"), "{material}");
    let partial = StabilityConfig::from_toml_str("[wheelset.material]\ndensity_kg_m3 = 7850.0\n")
        .expect("a partial material table keeps the other defaults");
    assert_eq!(partial.wheelset.material.poisson_ratio, 0.3);
    // The tread is the contact's wheel profile, not a configuration key (issue 18).
    let tread = StabilityConfig::from_toml_str("[wheelset.wheel.tread]\npoints = [[0.0, 0.0]]\n")
        .unwrap_err()
        .to_string();
    assert!(tread.contains("unknown field `tread`"), "{tread}");
}
