//! Craig–Bampton substructuring of the track against the whole track's Lanczos modes: the
//! track cut every few sleeper bays, each substructure reduced to its fixed-interface modes
//! (to 1.5 × the band) and its interface's constraint modes, gives the same eigenvalues in
//! the band, the same count as the Sturm sequence of the whole track, and expanded shapes
//! that are M-orthonormal eigenvectors of the whole track.

use corrugation::eigen::craig_bampton::CraigBampton;
use corrugation::eigen::sparse_ops::{matmat, matvec, norm};
use corrugation::eigen::synthesis::sub_system;
use corrugation::eigen::{real_modes, RealModeSettings};
use corrugation::fe::SystemMatrices;
use corrugation::stability::config::Fidelity;
use corrugation::stability::model::build_stability_model;
use corrugation::stability::synthesis::wheelset_equations;
use corrugation::stability::track_substructures::{cut_positions_m, track_substructures};
use corrugation::stability::{OperatingPoint, StabilityConfig};

/// Reduces the track of `config` cut every `bays` bays and compares it with the whole track;
/// returns how many substructures re-used an identical one's reduction.
fn check(
    config: &StabilityConfig,
    bays: usize,
    band_hz: f64,
    depth: usize,
    tolerance: f64,
    label: &str,
) -> usize {
    let built =
        build_stability_model(config, &OperatingPoint::paper_fig4().with_mu(config.mu)).unwrap();
    let system = built.model.assemble().unwrap();
    let in_wheelset = wheelset_equations(&built, &system);
    let keep: Vec<bool> = in_wheelset.iter().map(|&w| !w).collect();
    let equations: Vec<usize> = (0..keep.len()).filter(|&e| keep[e]).collect();
    let track: SystemMatrices = sub_system(&system, &keep);
    let cuts = cut_positions_m(&built, bays);
    assert!(cuts.len() >= 2, "{label}: cuts {cuts:?}");
    let substructure = track_substructures(&built, &system, &equations, &cuts);
    let band = RealModeSettings {
        max_frequency_hz: band_hz,
        ..Default::default()
    };
    let whole = real_modes(&track, &band).unwrap();
    let interior = RealModeSettings {
        max_frequency_hz: 1.5 * band_hz,
        ..Default::default()
    };
    let cb = CraigBampton::new(
        &track,
        &substructure,
        &interior,
        depth,
        true,
        &[],
        &mut |_| {},
    )
    .unwrap();
    let reduced = cb.reduced_modes(&band, &mut |_| {}).unwrap();
    // Relative errors, floored at 1e−6 of the band's eigenvalue for the zero modes.
    let errors: Vec<f64> = reduced
        .eigenvalues
        .iter()
        .zip(&whole.eigenvalues)
        .map(|(r, w)| (r - w) / w.abs().max(1e-6 * band.max_frequency_hz.powi(2)))
        .collect();
    let worst = errors.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lowest = errors.iter().copied().fold(f64::INFINITY, f64::min);
    let shapes = cb.expand(reduced.shapes.as_ref()).unwrap();
    let n = track.size();
    let residual = (0..reduced.len())
        .map(|k| {
            let phi: Vec<f64> = (0..n).map(|i| shapes[(i, k)]).collect();
            let (mut kp, mut mp) = (vec![0.0; n], vec![0.0; n]);
            matvec(&track.stiffness, &phi, &mut kp);
            matvec(&track.mass, &phi, &mut mp);
            let l = reduced.eigenvalues[k];
            let r: Vec<f64> = kp.iter().zip(&mp).map(|(a, b)| a - l * b).collect();
            norm(&r) / norm(&kp).max(l.abs() * norm(&mp)).max(1e-300)
        })
        .fold(0.0, f64::max);
    let gram = shapes.transpose() * matmat(&track.mass, &shapes);
    let departure = (0..gram.nrows())
        .flat_map(|i| (0..gram.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| (gram[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs())
        .fold(0.0, f64::max);
    println!(
        "{label}: {} equations, {} cuts, {} substructures ({} re-used), reduced {} (interface {}), modes {} / whole {}; Δλ/λ in [{lowest:.1e}, {worst:.1e}], worst residual {residual:.1e}, |ΦᵀMΦ − I| {departure:.1e}",
        n,
        cuts.len(),
        cb.substructures.len(),
        cb.substructures.iter().filter(|s| s.copy_of.is_some()).count(),
        cb.size(),
        cb.interface.len(),
        reduced.len(),
        whole.len()
    );
    assert_eq!(
        reduced.len(),
        whole.len(),
        "{label}: mode count in the band"
    );
    assert_eq!(reduced.sturm.expected, whole.sturm.expected);
    assert!(
        lowest > -1e-9,
        "{label}: a reduced eigenvalue below the true one ({lowest:e})"
    );
    assert!(worst < tolerance, "{label}: eigenvalue error {worst:e}");
    assert!(
        departure < 1e-9,
        "{label}: expanded shapes not M-orthonormal ({departure:e})"
    );
    assert!(
        residual < 10.0 * tolerance.sqrt(),
        "{label}: residual {residual:e}"
    );
    cb.substructures
        .iter()
        .filter(|s| s.copy_of.is_some())
        .count()
}

#[test]
fn beam_track_substructures_reproduce_the_whole_track() {
    for (depth, tolerance) in [(1, 1e-3), (2, 1e-6)] {
        check(
            &StabilityConfig::default(),
            5,
            1800.0,
            depth,
            tolerance,
            &format!("beam rails, 12 m, depth {depth}"),
        );
    }
}

#[test]
fn solid_track_substructures_reproduce_the_whole_track() {
    let mut config = StabilityConfig {
        fidelity: Fidelity::Solid,
        ..Default::default()
    };
    config.track.track_length_m = 3.6;
    for (depth, tolerance) in [(0, 0.1), (1, 1e-4), (2, 1e-9)] {
        check(
            &config,
            2,
            1800.0,
            depth,
            tolerance,
            &format!("solid rails, 3.6 m, depth {depth}"),
        );
    }
}

/// A uniform track (stations every 0.3 m, aligned with the sleepers): the bays repeat, so
/// substructures away from the ends have the same matrices and re-use one reduction, with
/// the same accuracy as computing each.
#[test]
fn repeated_substructures_reuse_one_reduction() {
    let mut config = StabilityConfig::default();
    config.track.track_length_m = 24.0;
    config.rail_mesh.fine_length_m = 0.3;
    config.rail_mesh.coarse_length_m = 0.3;
    let reused = check(
        &config,
        4,
        1800.0,
        2,
        1e-6,
        "uniform beam rails, 24 m, depth 2",
    );
    assert!(reused >= 2, "{reused} substructures re-used a reduction");
}
