//! The stability analysis with the track substructured (`real_modes = "substructured"`)
//! against the whole model's Lanczos: the same modes in the band (f, ξ, energy shares), the
//! same mode shapes, the Sturm count of the whole model, and a contact angle re-analysed on
//! the substructured basis as a rebuild.

use corrugation::eigen::{Progress, ProgressStage};
use corrugation::stability::config::RealModeMethod;
use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig, StabilityReport};

fn config(method: RealModeMethod, fidelity: &str, depth: usize) -> StabilityConfig {
    let (length, section) = if fidelity == "solid" {
        (3.6, 0.03)
    } else {
        (6.0, 0.02)
    };
    let mut config = StabilityConfig::from_toml_str(&format!(
        r#"
        fidelity = "{fidelity}"
        [track]
        track_length_m = {length}
        [rail_mesh]
        fine_length_m = 0.05
        coarse_length_m = 0.15
        section_element_m = {section}
        [wheelset]
        n_theta = 16
        element_size_m = 0.04
        axle_element_length_m = 0.1
        [solver]
        f_max_hz = 1000.0
        f_extract_hz = 1500.0
        component_cache = false
        [solver.substructures]
        bays = 2
        residual_depth = {depth}
    "#
    ))
    .unwrap();
    config.solver.real_modes = method;
    config
}

/// The prepared analysis, its report and the progress reports it made.
fn analyse(
    config: &StabilityConfig,
    op: &OperatingPoint,
) -> (PreparedAnalysis, StabilityReport, Vec<Progress>) {
    let mut reports = Vec::new();
    let prepared =
        PreparedAnalysis::new(config, &op.with_mu(config.mu), &mut |p| reports.push(p)).unwrap();
    let report = prepared.analyse(&op.with_mu(config.mu)).unwrap();
    (prepared, report, reports)
}

/// Worst relative difference in f, worst differences in ξ of the lightly damped modes
/// (ξ < 0.05) and of all, and worst difference in the energy shares of the lightly damped
/// modes that are not one of an exactly repeated pair (any combination of such a pair is a
/// mode, so its shares are not defined) and of the others, between two reports' modes
/// (matched in order: same counts asserted).
fn differences(a: &StabilityReport, b: &StabilityReport) -> [f64; 5] {
    assert_eq!(a.modes.len(), b.modes.len());
    let mut worst = [0.0_f64; 5];
    for (k, (x, y)) in a.modes.iter().zip(&b.modes).enumerate() {
        let light = x.damping_ratio.abs() < 0.05;
        let repeated = a.modes.iter().enumerate().any(|(l, z)| {
            l != k && (z.frequency_hz - x.frequency_hz).abs() < 1e-8 * x.frequency_hz
        });
        worst[0] = worst[0].max((x.frequency_hz - y.frequency_hz).abs() / x.frequency_hz);
        let xi = (x.damping_ratio - y.damping_ratio).abs();
        worst[if light { 1 } else { 2 }] = worst[if light { 1 } else { 2 }].max(xi);
        for (name, s) in &x.component_shares {
            let d = (s - y.component_shares[name]).abs();
            let slot = if light && !repeated { 3 } else { 4 };
            worst[slot] = worst[slot].max(d);
        }
    }
    worst
}

/// Analyses the Fig. 4 point on the `fidelity` model by the whole model's Lanczos and
/// substructured, checks the counts, and the worst differences (in the order of
/// [`differences`]: f, ξ of the lightly damped and of the other modes, the lightly damped
/// modes' shares) against `tolerances`; returns the substructured analysis and both reports.
fn compare_with_lanczos(
    fidelity: &str,
    tolerances: [f64; 4],
) -> (PreparedAnalysis, StabilityReport, StabilityReport) {
    let op = OperatingPoint::paper_fig4();
    let (_, lanczos, _) = analyse(&config(RealModeMethod::Lanczos, fidelity, 2), &op);
    let (prepared, sub, progress) =
        analyse(&config(RealModeMethod::Substructured, fidelity, 2), &op);
    let summary = sub
        .solve
        .substructures
        .as_ref()
        .expect("substructure summary");
    println!("{}", serde_json::to_string(summary).unwrap());
    assert!(summary.substructures >= 3);
    // Progress: every substructure reduced, in order, then the reduced model's modes.
    let (reductions, modes): (Vec<Progress>, Vec<Progress>) = progress
        .iter()
        .partition(|p| p.stage == ProgressStage::TrackSubstructures);
    let counted: Vec<(usize, usize)> = reductions.iter().map(|p| (p.found, p.expected)).collect();
    let expected: Vec<(usize, usize)> = (1..=summary.substructures)
        .map(|done| (done, summary.substructures))
        .collect();
    assert_eq!(counted, expected);
    assert!(progress[..reductions.len()]
        .iter()
        .all(|p| p.stage == ProgressStage::TrackSubstructures));
    let last = modes.last().expect("the reduced model's Lanczos reports");
    assert_eq!(
        (last.found, last.expected),
        (sub.solve.real_modes, sub.solve.real_modes)
    );
    assert!(summary.reduced_equations < sub.solve.dof);
    // The reduced model's count against the whole assembled model's inertia count.
    assert_eq!(sub.solve.real_modes, sub.solve.sturm_count);
    assert_eq!(sub.solve.real_modes, lanczos.solve.real_modes);
    assert_eq!(sub.solve.sturm_count, lanczos.solve.sturm_count);
    assert_eq!(sub.n_unstable, lanczos.n_unstable);
    let worst = differences(&lanczos, &sub);
    println!(
        "{fidelity}: {} modes: worst relative f {:.1e}; ξ {:.1e} (ξ < 0.05), {:.1e} (others); shares {:.1e} (ξ < 0.05, not repeated), {:.1e} (others); least ξ {:.7} vs {:.7}",
        sub.modes.len(),
        worst[0],
        worst[1],
        worst[2],
        worst[3],
        worst[4],
        lanczos.min_damping_ratio,
        sub.min_damping_ratio
    );
    let names = ["f", "lightly damped ξ", "other ξ", "lightly damped shares"];
    for ((name, w), tolerance) in names.iter().zip(worst).zip(tolerances) {
        assert!(w < tolerance, "{fidelity}: {name} differ by {w:.1e}");
    }
    assert!(
        worst[4] < 1e-2,
        "repeated or heavily damped modes' shares differ by {:.1e}",
        worst[4]
    );
    (prepared, lanczos, sub)
}

#[test]
fn substructured_track_matches_the_whole_model_lanczos() {
    let (prepared, lanczos, sub) = compare_with_lanczos("beam", [1e-6, 1e-7, 1e-5, 1e-6]);
    // The unstable modes' physical shapes: the same vector up to a complex factor.
    assert_eq!(sub.unstable_shapes.len(), lanczos.unstable_shapes.len());
    for ((i, a), (j, b)) in lanczos.unstable_shapes.iter().zip(&sub.unstable_shapes) {
        assert_eq!(i, j);
        let dot = a
            .iter()
            .zip(b)
            .map(|(x, y)| x.conj() * y)
            .sum::<faer::c64>()
            .norm();
        let norm = |v: &[faer::c64]| v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        let mac = dot / (norm(a) * norm(b));
        println!("mode {i}: 1 − MAC {:.1e}", 1.0 - mac);
        assert!(1.0 - mac < 1e-8, "mode {i}: 1 − MAC {:.1e}", 1.0 - mac);
    }
    let config = config(RealModeMethod::Substructured, "beam", 2);
    assert!(prepared.reusable_for(&config, &OperatingPoint::paper_fig4()));
}

#[test]
fn substructured_solid_track_matches_the_whole_model_lanczos() {
    compare_with_lanczos("solid", [1e-7, 1e-9, 1e-7, 1e-8]);
}

#[test]
fn substructured_reanalysis_and_a_basis_without_shapes() {
    let op = OperatingPoint::paper_fig4();
    let mut moved = op;
    moved.low.contact_angle_rad = (moved.low.contact_angle_deg() + 0.2).to_radians();
    moved.high.traction_angle_rad = f64::to_radians(30.0);
    let lanczos = PreparedAnalysis::new(
        &config(RealModeMethod::Lanczos, "beam", 2),
        &op,
        &mut |_| {},
    )
    .unwrap();
    let with_shapes = config(RealModeMethod::Substructured, "beam", 2);
    let sub =
        PreparedAnalysis::new(&with_shapes, &op.with_mu(with_shapes.mu), &mut |_| {}).unwrap();
    assert!(
        sub.reusable_for(&with_shapes, &moved),
        "the moved contact stays on its nodes"
    );
    // A contact angle and a traction angle changed on each prepared basis.
    let (a, b) = (
        lanczos.analyse(&moved.with_mu(0.3)).unwrap(),
        sub.analyse(&moved.with_mu(0.3)).unwrap(),
    );
    let [f, xi_light, _, share_light, _] = differences(&a, &b);
    println!("re-analysed: worst relative f {f:.1e}; ξ {xi_light:.1e} (ξ < 0.05); shares {share_light:.1e}; least ξ {:.7} vs {:.7}", a.min_damping_ratio, b.min_damping_ratio);
    assert!((a.min_damping_ratio - b.min_damping_ratio).abs() < 1e-7);
    assert!(xi_light < 1e-7 && share_light < 1e-6);

    // Without the substructures' shapes: the same modes, no shapes, and a warning.
    let mut without = with_shapes.clone();
    without.solver.substructures.keep_shapes = false;
    let bare = PreparedAnalysis::new(&without, &op.with_mu(without.mu), &mut |_| {})
        .and_then(|p| p.analyse(&op.with_mu(without.mu)))
        .unwrap();
    let full = sub.analyse(&op.with_mu(with_shapes.mu)).unwrap();
    assert!(full.n_unstable > 0 && !full.unstable_shapes.is_empty());
    assert!(bare.unstable_shapes.is_empty());
    assert!(bare.warnings.iter().any(|w| w.contains("no mode shapes")));
    let eigenvalues =
        |r: &StabilityReport| r.modes.iter().map(|m| m.eigenvalue).collect::<Vec<_>>();
    assert_eq!(eigenvalues(&bare), eigenvalues(&full));
}

#[test]
fn substructures_need_a_track_long_enough_to_cut() {
    let mut config = config(RealModeMethod::Substructured, "beam", 2);
    config.solver.substructures.bays = 40;
    let error = PreparedAnalysis::new(
        &config,
        &OperatingPoint::paper_fig4().with_mu(config.mu),
        &mut |_| {},
    )
    .unwrap_err();
    assert!(error.to_string().contains("too short"), "{error}");
    assert!(
        matches!(error, corrugation::Error::InvalidInput(_)),
        "{error:?}"
    );
    config.solver.substructures.bays = 0;
    let error = config.validate().unwrap_err();
    assert!(error.to_string().contains("bays ≥ 1"), "{error}");
    assert!(error.is_input(), "{error:?}");
}
