//! The low-rank friction re-analysis (issue 7, target 2) against the dense solve, and the
//! reduced share scope of FMU steps and sweep points, on the small test model.

mod common;

use corrugation::stability::config::ComplexModeMethod;
use corrugation::stability::{
    ModeReport, OperatingPoint, PreparedAnalysis, ShareScope, StabilityConfig, StabilityReport,
};
use faer::c64;

fn small_config() -> StabilityConfig {
    common::small_config("")
}

/// Friction states: μ (0 included), traction angles 0–90°, both longitudinal signs.
fn states() -> Vec<(f64, OperatingPoint)> {
    let mut states = Vec::new();
    for mu in [0.0, 0.3, 0.6] {
        for alpha in [0.0, 30.0, 90.0] {
            for sign in [1.0, -1.0] {
                let mut op = OperatingPoint::paper_fig4();
                op.high.traction_angle_rad = f64::to_radians(alpha);
                op.low.traction_angle_rad = f64::to_radians(alpha);
                op.low.longitudinal_creep = corrugation::stability::Sign::of(sign);
                states.push((mu, op));
            }
        }
    }
    states
}

/// The lightly damped modes (ξ < 0.05, where stability is decided) within 1e−9 (f relative, ξ
/// absolute); the heavily damped ones within 1e−7 (f relative, ξ relative): among them are
/// clusters of nearly equal track-mode eigenvalues (three sleeper modes at 84.5 Hz, ξ ≈ 0.45)
/// whose eigenvectors are ill-conditioned, so both solves carry errors of order 1e−8 there
/// (measured up to 2.7e−9 in f and 2.4e−8 in ξ, relative, depending on the last bits of the
/// real modes; docs/numerics.md, *Clusters*).
fn assert_same_modes(fast: &StabilityReport, dense: &StabilityReport, what: &str) {
    assert_eq!(fast.modes.len(), dense.modes.len(), "{what}: mode count");
    for (a, b) in fast.modes.iter().zip(&dense.modes) {
        let (f_tolerance, xi_tolerance) = if b.damping_ratio < 0.05 {
            (1e-9, 1e-9)
        } else {
            (1e-7, 1e-7 * b.damping_ratio)
        };
        assert!(
            (a.frequency_hz - b.frequency_hz).abs() <= f_tolerance * b.frequency_hz,
            "{what}: f {} vs dense {}",
            a.frequency_hz,
            b.frequency_hz
        );
        assert!(
            (a.damping_ratio - b.damping_ratio).abs() <= xi_tolerance,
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
    let fast = PreparedAnalysis::new(
        &config,
        &OperatingPoint::paper_fig4().with_mu(config.mu),
        &mut |_| {},
    )
    .expect("prepared analysis");
    let fast_reports: Vec<(StabilityReport, StabilityReport)> = states()
        .iter()
        .map(|(mu, op)| {
            (
                fast.analyse(&op.with_mu(*mu)).expect("low-rank analysis"),
                fast.analyse_with(&op.with_mu(*mu), ShareScope::UnstableAndLeastDamped)
                    .expect("reduced analysis"),
            )
        })
        .collect();
    let dense = fast.with_complex_method(ComplexModeMethod::Dense);
    let mut unstable_seen = 0;
    for ((mu, op), (full, reduced)) in states().iter().zip(&fast_reports) {
        let what = format!(
            "μ {mu}, α {}, sign {}",
            op.high.traction_angle_deg(),
            op.low.longitudinal_creep.value()
        );
        assert!(
            full.solve.complex_solver.starts_with("low_rank_update"),
            "{what}: solved by {}",
            full.solve.complex_solver
        );
        let reference = dense.analyse(&op.with_mu(*mu)).expect("dense analysis");
        assert_eq!(reference.solve.complex_solver, "dense");
        assert_same_modes(full, &reference, &what);
        // Shares are computed from the same eigenvectors up to a scale: equal to rounding, but
        // for the ill-conditioned eigenvectors of the heavily damped sleeper cluster (1e−5) and
        // of repeated eigenvalues (a wheel mode pair untouched by the contacts, equal to 1e−12:
        // any combination of the two is an eigenvector, so their shares are not determined).
        let repeated = |b: &ModeReport| {
            reference
                .modes
                .iter()
                .filter(|m| {
                    (m.frequency_hz - b.frequency_hz).abs() <= 1e-9 * b.frequency_hz
                        && (m.damping_ratio - b.damping_ratio).abs() <= 1e-9
                })
                .count()
                > 1
        };
        for (a, b) in full.modes.iter().zip(&reference.modes) {
            let tolerance = if b.damping_ratio < 0.05 && !repeated(b) {
                1e-6
            } else {
                1e-4
            };
            let (a, b) = (a.shares.expect("all shares"), b.shares.expect("all shares"));
            assert!(
                (a.low_rail - b.low_rail).abs() < tolerance
                    && (a.wheelset - b.wheelset).abs() < tolerance,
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
    let error = StabilityConfig::from_toml_str(&text)
        .expect_err("qr is not a method")
        .to_string();
    assert!(
        error.contains("complex_modes") || error.contains("qr"),
        "{error}"
    );
}

/// Normal forces changed on the prepared basis (given ones scaled, and the equilibrium's as μ
/// and α move) against a rebuild of the model at each point. The two differ by the truncation
/// of their real-mode bases (modes to f_extract and the contacts' residual modes), not by the
/// low-rank algebra: the verdict's ξ_min agrees within 1e−6, the lightly damped modes within
/// 1e−5 (docs/numerics.md).
#[test]
fn normal_force_changes_on_the_prepared_basis_match_a_rebuild() {
    let config = small_config();
    let base = OperatingPoint::paper_fig4();
    let prepared = PreparedAnalysis::new(&config, &base.with_mu(config.mu), &mut |_| {})
        .expect("prepared analysis");
    let mut cases = Vec::new();
    for (high, low) in [(60_000.0, 95_000.0), (120_000.0, 50_000.0)] {
        let mut op = base;
        op.high.normal_force = corrugation::stability::NormalForce::Given(high);
        op.low.normal_force = corrugation::stability::NormalForce::Given(low);
        cases.push((0.3, op));
    }
    let mut op = base;
    op.high.traction_angle_rad = f64::to_radians(45.0);
    op.low.traction_angle_rad = f64::to_radians(45.0);
    cases.push((0.5, op));
    for (mu, op) in &cases {
        let mut point_config = config.clone();
        point_config.mu = *mu;
        assert!(prepared.reusable_for(&point_config, op));
        let fast = prepared
            .analyse_with(&op.with_mu(*mu), ShareScope::UnstableAndLeastDamped)
            .expect("re-analysis");
        assert!(fast.solve.complex_solver.starts_with("low_rank_update"));
        assert!(fast.solve.residual_modes > 0);
        let rebuilt =
            PreparedAnalysis::new(&point_config, &op.with_mu(point_config.mu), &mut |_| {})
                .and_then(|p| p.analyse_with(&op.with_mu(*mu), ShareScope::UnstableAndLeastDamped))
                .expect("rebuild");
        let what = format!(
            "μ {mu}, N {:.0}/{:.0} N",
            rebuilt.contacts[0].input.normal_force_n, rebuilt.contacts[1].input.normal_force_n
        );
        for (a, b) in fast.contacts.iter().zip(&rebuilt.contacts) {
            assert_eq!(a.input, b.input, "{what}: the same contact inputs");
            assert_eq!(a.normal_stiffness_n_per_m, b.normal_stiffness_n_per_m);
        }
        assert_eq!(fast.normal_force_source, rebuilt.normal_force_source);
        assert_matches_rebuild(&fast, &rebuilt, &what);
    }
}

/// The verdict of a re-analysis equals a rebuild's (unstable count, ξ_min within 3e−6) and the
/// lightly damped modes agree within 1e−5 in ξ and f (relative), matched by eigenvalue. The two
/// project onto different bases (the prepared contact springs, or the new ones), so they differ
/// by the basis truncation: 1.2e−6 / 1.3e−6 in ξ_min for the `paper` wheel's modes at the
/// normal-force and contact-angle cases (below 1e−6 for the thinner-webbed generic wheel).
fn assert_matches_rebuild(fast: &StabilityReport, rebuilt: &StabilityReport, what: &str) {
    assert_eq!(fast.n_unstable, rebuilt.n_unstable, "{what}");
    assert!(
        (fast.min_damping_ratio - rebuilt.min_damping_ratio).abs() < 3e-6,
        "{what}: ξ_min {} vs rebuild {}",
        fast.min_damping_ratio,
        rebuilt.min_damping_ratio
    );
    let lambda = |m: &ModeReport| c64::new(m.eigenvalue[0], m.eigenvalue[1]);
    for b in rebuilt.modes.iter().filter(|m| m.damping_ratio < 0.05) {
        let distance = |m: &&ModeReport| (lambda(m) - lambda(b)).norm();
        let a = fast
            .modes
            .iter()
            .min_by(|p, q| distance(p).total_cmp(&distance(q)))
            .expect("modes");
        assert!(
            (a.damping_ratio - b.damping_ratio).abs() < 1e-5
                && (a.frequency_hz - b.frequency_hz).abs() < 1e-5 * b.frequency_hz,
            "{what}: {} Hz ξ {} vs rebuild {} Hz ξ {}",
            a.frequency_hz,
            a.damping_ratio,
            b.frequency_hz,
            b.damping_ratio
        );
    }
}

/// Contact angles changed on the prepared basis, as long as each contact stays on the mesh
/// nodes it was prepared on (the residual modes cover unit loads at all their DOFs): the
/// moved contact's spring replaces the prepared one (two rank-one terms per contact, rank 4
/// when both move), and the wheelset's rigid motion that was free at the prepared contacts
/// enters the secular equation as a double pole at zero. Against the dense solve on the same
/// basis to 1e−9 (the algebra), against rebuilds as for the normal forces (the bases).
#[test]
fn contact_angle_changes_on_the_contact_nodes_match_the_dense_solve_and_a_rebuild() {
    let config = small_config();
    let base = OperatingPoint::paper_fig4();
    let prepared = PreparedAnalysis::new(&config, &base.with_mu(config.mu), &mut |_| {})
        .expect("prepared analysis");
    let mut cases = Vec::new();
    for (high, low) in [
        (-1.0, 0.0),
        (0.5, 0.0),
        (0.0, -0.2),
        (0.0, 0.2),
        (0.5, -0.2),
    ] {
        let mut op = base;
        op.high.contact_angle_rad = (op.high.contact_angle_deg() + high).to_radians();
        op.low.contact_angle_rad = (op.low.contact_angle_deg() + low).to_radians();
        cases.push(op);
    }
    let what = |op: &OperatingPoint| {
        format!(
            "δ {}°/{}°",
            op.high.contact_angle_deg(),
            op.low.contact_angle_deg()
        )
    };
    let mut fast_reports = Vec::new();
    for op in &cases {
        let what = what(op);
        assert!(prepared.reusable_for(&config, op), "{what}");
        let fast = prepared
            .analyse_with(&op.with_mu(config.mu), ShareScope::UnstableAndLeastDamped)
            .expect("re-analysis");
        assert!(
            fast.solve.complex_solver.starts_with("low_rank_update"),
            "{what}: {}",
            fast.solve.complex_solver
        );
        assert!(fast.solve.complex_residual < 1e-8, "{what}");
        let rebuilt = PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {})
            .and_then(|p| {
                p.analyse_with(&op.with_mu(config.mu), ShareScope::UnstableAndLeastDamped)
            })
            .expect("rebuild");
        for (a, b) in fast.contacts.iter().zip(&rebuilt.contacts) {
            assert_eq!(a.input, b.input, "{what}: the same contact inputs");
        }
        assert_eq!(fast.contact_point_gaps_m, rebuilt.contact_point_gaps_m);
        assert_matches_rebuild(&fast, &rebuilt, &what);
        fast_reports.push(fast);
    }
    // A contact angle that takes the wheelset off the high rail's flange (δ_high 3°: the high
    // contact moves ≈ 32 mm onto the tread, the low one from +21.7 to +11.6 mm, the other root
    // of its 1.53°) moves the contacts onto other tread elements: it needs a new model.
    let mut moved = base;
    moved.high.contact_angle_rad = f64::to_radians(3.0);
    assert!(!prepared.reusable_for(&config, &moved));
    let error = prepared
        .analyse(&moved.with_mu(config.mu))
        .expect_err("contact moved off its nodes");
    assert!(error.to_string().contains("mesh nodes"), "{error}");
    // The same basis solved densely.
    let dense = prepared.with_complex_method(ComplexModeMethod::Dense);
    for (op, fast) in cases.iter().zip(&fast_reports) {
        let same_basis = dense
            .analyse_with(&op.with_mu(config.mu), ShareScope::UnstableAndLeastDamped)
            .expect("dense re-analysis");
        assert_same_modes(fast, &same_basis, &what(op));
    }
}
