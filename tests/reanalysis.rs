//! The low-rank friction re-analysis (issue 7, target 2) against the dense solve, and the
//! reduced share scope of FMU steps and sweep points, on the small test model.

use corrugation::stability::config::ComplexModeMethod;
use corrugation::stability::{
    OperatingPoint, PreparedAnalysis, ShareScope, StabilityConfig, StabilityReport,
};

fn small_config() -> StabilityConfig {
    StabilityConfig::from_toml_str(
        "[track]\ntrack_length_m = 2.4\n[rail_mesh]\nfine_length_m = 0.05\ncoarse_length_m = 0.15\n[wheelset]\nn_theta = 16\nelement_size_m = 0.04\naxle_element_length_m = 0.1\n[solver]\nf_max_hz = 1000.0\nf_extract_hz = 1500.0\n",
    )
    .expect("valid configuration")
}

/// Friction states: μ (0 included), traction angles 0–90°, both longitudinal signs.
fn states() -> Vec<(f64, OperatingPoint)> {
    let mut states = Vec::new();
    for mu in [0.0, 0.3, 0.6] {
        for alpha in [0.0, 30.0, 90.0] {
            for sign in [1.0, -1.0] {
                let mut op = OperatingPoint::paper_fig4();
                op.high.traction_angle_deg = alpha;
                op.low.traction_angle_deg = alpha;
                op.low.longitudinal_creep_sign = sign;
                states.push((mu, op));
            }
        }
    }
    states
}

fn assert_same_modes(fast: &StabilityReport, dense: &StabilityReport, what: &str) {
    assert_eq!(fast.modes.len(), dense.modes.len(), "{what}: mode count");
    for (a, b) in fast.modes.iter().zip(&dense.modes) {
        assert!(
            (a.frequency_hz - b.frequency_hz).abs() <= 1e-9 * b.frequency_hz,
            "{what}: f {} vs dense {}",
            a.frequency_hz,
            b.frequency_hz
        );
        assert!(
            (a.damping_ratio - b.damping_ratio).abs() <= 1e-9,
            "{what}: ξ {} vs dense {} at {} Hz",
            a.damping_ratio,
            b.damping_ratio,
            b.frequency_hz
        );
    }
    assert_eq!(fast.n_unstable, dense.n_unstable, "{what}: unstable count");
}

#[test]
fn low_rank_update_equals_the_dense_solve_and_reduced_shares_equal_full_ones() {
    let config = small_config();
    let fast = PreparedAnalysis::new(&config, &OperatingPoint::paper_fig4(), &mut |_| {})
        .expect("prepared analysis");
    let fast_reports: Vec<(StabilityReport, StabilityReport)> = states()
        .iter()
        .map(|(mu, op)| {
            (
                fast.analyse(*mu, op).expect("low-rank analysis"),
                fast.analyse_with(*mu, op, ShareScope::UnstableAndLeastDamped)
                    .expect("reduced analysis"),
            )
        })
        .collect();
    let dense = fast.with_complex_method(ComplexModeMethod::Dense);
    let mut unstable_seen = 0;
    for ((mu, op), (full, reduced)) in states().iter().zip(&fast_reports) {
        let what = format!(
            "μ {mu}, α {}, sign {}",
            op.high.traction_angle_deg, op.low.longitudinal_creep_sign
        );
        assert!(
            full.solve.complex_solver.starts_with("low_rank_update"),
            "{what}: solved by {}",
            full.solve.complex_solver
        );
        let reference = dense.analyse(*mu, op).expect("dense analysis");
        assert_eq!(reference.solve.complex_solver, "dense");
        assert_same_modes(full, &reference, &what);
        // Shares are computed from the same eigenvectors up to a scale: equal to rounding.
        for (a, b) in full.modes.iter().zip(&reference.modes) {
            let (a, b) = (a.shares.expect("all shares"), b.shares.expect("all shares"));
            assert!(
                (a.low_rail - b.low_rail).abs() < 1e-6 && (a.wheelset - b.wheelset).abs() < 1e-6,
                "{what}: shares {a:?} vs {b:?}"
            );
        }
        // The reduced scope: the same eigenvalues, shares only where the outputs need them.
        assert_same_modes(reduced, full, &what);
        let least = full
            .modes
            .iter()
            .position(|m| m.damping_ratio == full.min_damping_ratio)
            .expect("a least-damped mode");
        for (k, (r, f)) in reduced.modes.iter().zip(&full.modes).enumerate() {
            if r.unstable || k == least {
                let (r, f) = (
                    r.shares.expect("reduced share"),
                    f.shares.expect("full share"),
                );
                let gap = [
                    r.wheelset - f.wheelset,
                    r.high_rail - f.high_rail,
                    r.low_rail - f.low_rail,
                    r.sleepers - f.sleepers,
                ];
                assert!(
                    gap.iter().all(|g| g.abs() < 1e-12),
                    "{what}: shares of mode {k}: {r:?} vs {f:?}"
                );
            } else {
                assert!(r.shares.is_none() && r.component_shares.is_empty());
            }
        }
        assert!((reduced.low_rail_share_at_min - full.low_rail_share_at_min).abs() < 1e-12);
        assert!(reduced.unstable_shapes.is_empty());
        assert_eq!(full.unstable_shapes.len(), full.n_unstable);
        unstable_seen += full.n_unstable;
        if *mu == 0.0 {
            assert_eq!(full.n_unstable, 0, "{what}: no friction, no instability");
        }
    }
    assert!(
        unstable_seen > 0,
        "some states are unstable, so the comparison covers them"
    );
}

#[test]
fn complex_mode_method_is_a_solver_setting() {
    let mut text = String::from("[solver]\ncomplex_modes = \"dense\"\n");
    let config = StabilityConfig::from_toml_str(&text).expect("dense is a method");
    assert_eq!(config.solver.complex_modes, ComplexModeMethod::Dense);
    text = String::from("[solver]\ncomplex_modes = \"qr\"\n");
    let error = StabilityConfig::from_toml_str(&text).expect_err("qr is not a method");
    assert!(
        error.contains("complex_modes") || error.contains("qr"),
        "{error}"
    );
}
