//! The paper's Fig. 4 point (δ 37.02° / 1.53°, α = 0, μ = 0.4) and its traction-angle study
//! (Fig. 10) at the default model (the `paper` wheel): what our model gives, asserted as such.
//! The `paper` wheel's web dish and thickness are identified from this point (docs/wheelset.md);
//! the mode's rail participation, its α-dependence and the curve's verdict are predictions.
//! docs/paper-comparison.md explains every remaining difference from the paper.

use corrugation::stability::{
    ModeReport, OperatingPoint, PreparedAnalysis, StabilityConfig, StabilityReport,
};

fn share(mode: &ModeReport, component: &str) -> f64 {
    mode.component_shares[component]
}

fn least(report: &StabilityReport) -> &ModeReport {
    report
        .modes
        .iter()
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
        .expect("a mode in the band")
}

#[test]
fn fig4_is_a_low_rail_and_wheel_instability_near_500_hz_that_lateral_creep_drives() {
    let op = OperatingPoint::paper_fig4();
    let config = StabilityConfig::default();
    let prepared =
        PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {}).expect("default model");
    let report = prepared.analyse(&op.with_mu(config.mu)).expect("Fig. 4");
    assert_eq!(report.solve.sturm_count, report.solve.real_modes);
    for m in report.modes.iter().filter(|m| m.unstable) {
        println!(
            "{:.2} Hz ξ {:.5}: low wheel {:.3}, low rail {:.4}, high wheel {:.4}, high rail {:.4}",
            m.frequency_hz,
            m.damping_ratio,
            share(m, "low wheel"),
            share(m, "low rail"),
            share(m, "high wheel"),
            share(m, "high rail")
        );
    }
    let mode = least(&report);
    assert!(
        (470.0..=530.0).contains(&mode.frequency_hz) && mode.damping_ratio <= -0.015,
        "least stable: {:.1} Hz ξ {:.5}",
        mode.frequency_hz,
        mode.damping_ratio
    );
    // The low rail and its wheel vibrate; the high side takes no part (the paper's Fig. 4).
    assert!(
        share(mode, "low rail") >= 0.05,
        "low rail {}",
        share(mode, "low rail")
    );
    let high_side = share(mode, "high rail") + share(mode, "high wheel");
    assert!(high_side < 0.05, "high side {high_side}");
    assert!(share(mode, "low wheel") > 0.5);

    // Without friction nothing is unstable; the least ξ rises with the traction angle
    // (Fig. 10) and pure longitudinal creep (α = 90°) is stable.
    let frictionless = prepared.analyse(&op.with_mu(0.0)).expect("μ = 0");
    assert_eq!(frictionless.n_unstable, 0, "μ = 0");
    let mut previous = f64::NEG_INFINITY;
    for alpha in [0.0, 30.0, 60.0, 90.0] {
        let mut at = op;
        at.high.traction_angle_rad = f64::to_radians(alpha);
        at.low.traction_angle_rad = f64::to_radians(alpha);
        let r = prepared.analyse(&at.with_mu(config.mu)).expect("α");
        println!(
            "α {alpha}°: {} unstable, ξ_min {:.5}",
            r.n_unstable, r.min_damping_ratio
        );
        assert!(r.min_damping_ratio > previous, "ξ_min must rise with α");
        previous = r.min_damping_ratio;
        if alpha == 90.0 {
            assert_eq!(r.n_unstable, 0, "α = 90° (longitudinal creep)");
        }
    }
}

#[test]
fn the_papers_curve_end_to_end_names_the_low_rail_between_400_and_600_hz() {
    use corrugation::run::{analyse_in_process, verdict};
    use corrugation::stability::curve_operating_point;
    use corrugation_vehicle::vehicle::{Curve, Vehicle};
    let op = curve_operating_point(
        &Vehicle::default(),
        &Curve::paper(),
        corrugation::stability::StabilityConfig::default().mu,
    )
    .expect("curving")
    .op;
    // End to end the contacts sit where the curving found them.
    assert!(op.high.wheel_position_m.is_some() && op.low.wheel_position_m.is_some());
    let config = StabilityConfig::default();
    let outcome = analyse_in_process(&config, &op, &mut |_| {}).expect("stability");
    let v = verdict(&outcome.verdict_input(op.speed_mps));
    println!(
        "{} unstable, ξ_min {:.5} at {:.1} Hz, low rail {:.3}: {}",
        outcome.n_unstable,
        outcome.min_damping_ratio,
        outcome.frequency_at_min_hz,
        outcome.low_rail_share_at_min,
        v.text
    );
    assert!(!v.stable);
    assert_eq!(v.prone_rail, Some("low"));
    assert!((400.0..=600.0).contains(&outcome.frequency_at_min_hz));
    let wavelength = v.wavelength_m.expect("a wavelength");
    assert!(
        (0.03..=0.05).contains(&wavelength),
        "wavelength {wavelength} m"
    );
}
