//! Re-analysis benchmark (issue 7, target 2): one prepared model (the default configuration at
//! the paper's Fig. 4 contact angles, normal forces given so that only the friction state
//! changes), then friction states (traction angle α, μ, creep signs) analysed by the dense
//! solve and by the low-rank update of the friction-free companion, the latter with energy
//! shares for every mode (the CLI's report) and for the unstable and least-damped modes only
//! (what an FMU step or a sweep point outputs). Prints one row per state: the three times, the
//! least ξ of each solve, and the largest differences in ξ and f over the band.
//!
//! With `--normal-forces` it then changes the normal forces on the prepared basis (given ones
//! scaled, and the equilibrium's as μ and α move) and compares each with a rebuild of the model
//! at that point (a new [`PreparedAnalysis`]): the times, and the largest differences in ξ and f.
//!
//! With `--contact-angles` it changes the contact angles on the prepared basis (one wheel, then
//! both, as far as the contacts stay on their prepared mesh nodes) and compares each with the
//! dense solve on the same basis (the algebra) and with a rebuild (the bases).
//!
//! `cargo run --release --example bench_reanalysis [-- --quick | --short] [--repeat N]
//! [--normal-forces] [--contact-angles]` (`--quick`: the small test model and four states;
//! `--short`: the default model and six states; `--repeat N`: also analyse one state N times
//! and print the median and fastest).

use std::time::Instant;

use faer::c64;

use corrugation::stability::config::ComplexModeMethod;
use corrugation::stability::{
    OperatingPoint, PreparedAnalysis, ShareScope, StabilityConfig, StabilityReport,
};

/// The small model of the tests (2.4 m of track, 16-segment wheelset, band to 1 kHz).
const QUICK_CONFIG: &str = "[track]\ntrack_length_m = 2.4\n[rail_mesh]\nfine_length_m = 0.05\ncoarse_length_m = 0.15\n[wheelset]\nn_theta = 16\nelement_size_m = 0.04\naxle_element_length_m = 0.1\n[solver]\nf_max_hz = 1000.0\nf_extract_hz = 1500.0\n";

/// Largest |Δξ| and |Δf|/f over the lightly damped modes (ξ < 0.05, where instability is
/// decided) of `reference`, each matched to the mode of `a` with the nearest eigenvalue.
fn lightly_damped_differences(a: &StabilityReport, reference: &StabilityReport) -> (f64, f64) {
    let lambda =
        |m: &corrugation::stability::ModeReport| c64::new(m.eigenvalue[0], m.eigenvalue[1]);
    reference
        .modes
        .iter()
        .filter(|m| m.damping_ratio < 0.05)
        .fold((0.0, 0.0), |(dx, df), y| {
            let Some(x) = a.modes.iter().min_by(|p, q| {
                (lambda(p) - lambda(y))
                    .norm()
                    .total_cmp(&(lambda(q) - lambda(y)).norm())
            }) else {
                return (f64::INFINITY, f64::INFINITY);
            };
            (
                f64::max(dx, (x.damping_ratio - y.damping_ratio).abs()),
                f64::max(df, (x.frequency_hz - y.frequency_hz).abs() / y.frequency_hz),
            )
        })
}

/// Largest |Δξ| and |Δf|/f between two reports' modes (matched in order; counts must agree).
fn differences(a: &StabilityReport, b: &StabilityReport) -> (f64, f64) {
    if a.modes.len() != b.modes.len() {
        return (f64::INFINITY, f64::INFINITY);
    }
    a.modes
        .iter()
        .zip(&b.modes)
        .fold((0.0, 0.0), |(dx, df), (x, y)| {
            (
                f64::max(dx, (x.damping_ratio - y.damping_ratio).abs()),
                f64::max(df, (x.frequency_hz - y.frequency_hz).abs() / y.frequency_hz),
            )
        })
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let config = if quick {
        StabilityConfig::from_toml_str(QUICK_CONFIG).expect("quick configuration")
    } else {
        StabilityConfig::default()
    };
    let mut op = OperatingPoint::paper_fig4();
    op.high.normal_force = corrugation::stability::NormalForce::Given(88_000.0);
    op.low.normal_force = corrugation::stability::NormalForce::Given(72_000.0);
    let t = Instant::now();
    let prepared = PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {})
        .expect("prepared analysis");
    let prepare_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let dense = prepared.with_complex_method(ComplexModeMethod::Dense);
    let swap_dense_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let fast = PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |_| {})
        .expect("prepared analysis")
        .with_complex_method(ComplexModeMethod::LowRankUpdate);
    let prepare_fast_s = t.elapsed().as_secs_f64();
    println!(
        "prepared: {} DOF, {} nodes; prepare {prepare_s:.1} s (incl. diagonalisation), again {prepare_fast_s:.1} s ({swap_dense_s:.3} s to switch to dense)",
        fast.system().size(),
        fast.model().model.node_count(),
    );
    let mut states = Vec::new();
    let short = std::env::args().any(|a| a == "--short");
    let (angles, mus): (Vec<f64>, Vec<f64>) = if quick {
        (vec![0.0, 45.0], vec![0.3])
    } else if short {
        (vec![0.0, 45.0, 90.0], vec![0.3])
    } else {
        ((0..=9).map(|i| 10.0 * i as f64).collect(), vec![0.3, 0.5])
    };
    for &mu in &mus {
        for &alpha in &angles {
            for sign in [1.0, -1.0] {
                let mut state = op;
                state.high.traction_angle_rad = f64::to_radians(alpha);
                state.low.traction_angle_rad = f64::to_radians(alpha);
                state.low.longitudinal_creep = corrugation::stability::Sign::of(sign);
                states.push((mu, state));
            }
        }
    }
    println!("| μ | α (°) | low-wheel long. sign | dense (ms) | update, all shares (ms) | update, outputs' shares (ms) | ξ_min dense | ξ_min update | max Δξ | max Δf/f | max Δξ (ξ < 0.05) | update solver |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut worst = (0.0f64, 0.0f64);
    let mut times = (Vec::new(), Vec::new(), Vec::new());
    for (mu, state) in &states {
        let t = Instant::now();
        let reference = dense.analyse(&state.with_mu(*mu)).expect("dense analysis");
        let dense_ms = 1e3 * t.elapsed().as_secs_f64();
        let t = Instant::now();
        let updated = fast
            .analyse(&state.with_mu(*mu))
            .expect("low-rank analysis");
        let update_ms = 1e3 * t.elapsed().as_secs_f64();
        let t = Instant::now();
        let outputs = fast
            .analyse_with(&state.with_mu(*mu), ShareScope::UnstableAndLeastDamped)
            .expect("low-rank analysis, outputs' shares");
        let outputs_ms = 1e3 * t.elapsed().as_secs_f64();
        assert_eq!(differences(&outputs, &updated), (0.0, 0.0));
        let (dxi, df) = differences(&updated, &reference);
        let (dxi_light, _) = lightly_damped_differences(&updated, &reference);
        worst = (worst.0.max(dxi), worst.1.max(df));
        times.0.push(dense_ms);
        times.1.push(update_ms);
        times.2.push(outputs_ms);
        println!(
            "| {mu} | {} | {} | {dense_ms:.0} | {update_ms:.1} | {outputs_ms:.1} | {:.6} | {:.6} | {dxi:.1e} | {df:.1e} | {dxi_light:.1e} | {} |",
            state.high.traction_angle_deg(),
            state.low.longitudinal_creep.value(),
            reference.min_damping_ratio,
            updated.min_damping_ratio,
            updated.solve.complex_solver,
        );
    }
    let repeats = std::env::args()
        .skip_while(|a| a != "--repeat")
        .nth(1)
        .and_then(|n| n.parse::<usize>().ok());
    if let Some(repeats) = repeats {
        let (mu, state) = states[states.len() / 2];
        let mut samples: Vec<f64> = (0..repeats)
            .map(|_| {
                let t = Instant::now();
                fast.analyse_with(&state.with_mu(mu), ShareScope::UnstableAndLeastDamped)
                    .expect("repeat");
                1e3 * t.elapsed().as_secs_f64()
            })
            .collect();
        samples.sort_by(f64::total_cmp);
        println!(
            "{repeats} repeats of one state (outputs' shares): median {:.1} ms, fastest {:.1} ms",
            samples[repeats / 2],
            samples[0]
        );
    }
    if std::env::args().any(|a| a == "--normal-forces") {
        normal_force_states(&config, &op, &fast);
    }
    if std::env::args().any(|a| a == "--contact-angles") {
        contact_angle_states(&config, &op, &fast, &dense, repeats.unwrap_or(1).max(1));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "\n{} states: median dense {:.0} ms, update {:.1} ms (all shares), {:.1} ms (outputs' shares); worst |Δξ| {:.1e}, worst |Δf|/f {:.1e}",
        states.len(),
        median(&mut times.0),
        median(&mut times.1),
        median(&mut times.2),
        worst.0,
        worst.1
    );
}

/// Normal-force changes on the prepared basis against rebuilds at the same points.
fn normal_force_states(config: &StabilityConfig, op: &OperatingPoint, fast: &PreparedAnalysis) {
    let mut states = Vec::new();
    for (high, low) in [(0.8, 0.8), (1.25, 0.9), (0.6, 1.4)] {
        let mut state = *op;
        state.high.normal_force = corrugation::stability::NormalForce::Equilibrium;
        state.low.normal_force = corrugation::stability::NormalForce::Equilibrium;
        states.push((0.3, state, format!("given × {high}/{low}")));
    }
    for (mu, alpha) in [(0.3, 0.0), (0.5, 45.0)] {
        let mut state = *op;
        state.high.normal_force = corrugation::stability::NormalForce::Equilibrium;
        state.low.normal_force = corrugation::stability::NormalForce::Equilibrium;
        state.high.traction_angle_rad = f64::to_radians(alpha);
        state.low.traction_angle_rad = f64::to_radians(alpha);
        states.push((mu, state, "equilibrium".to_string()));
    }
    println!("\nNormal-force changes on the prepared basis against a rebuild:");
    println!("| μ | α (°) | normal forces | N high, low (kN) | update (ms) | rebuild (s) | ξ_min update | ξ_min rebuild | max Δξ (ξ < 0.05) | max Δf/f (ξ < 0.05) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut worst = (0.0f64, 0.0f64);
    for (mu, state, what) in &states {
        let mut state_config = config.clone();
        state_config.mu = *mu;
        assert!(fast.reusable_for(&state_config, state), "{what}: reusable");
        let t = Instant::now();
        let updated = fast
            .analyse_with(&state.with_mu(*mu), ShareScope::UnstableAndLeastDamped)
            .expect("update");
        let update_ms = 1e3 * t.elapsed().as_secs_f64();
        let t = Instant::now();
        let rebuilt =
            PreparedAnalysis::new(&state_config, &state.with_mu(state_config.mu), &mut |_| {})
                .and_then(|p| {
                    p.analyse_with(&state.with_mu(*mu), ShareScope::UnstableAndLeastDamped)
                })
                .expect("rebuild");
        let rebuild_s = t.elapsed().as_secs_f64();
        let (dxi, df) = lightly_damped_differences(&updated, &rebuilt);
        worst = (worst.0.max(dxi), worst.1.max(df));
        println!(
            "| {mu} | {} | {what} | {:.1}, {:.1} | {update_ms:.1} | {rebuild_s:.1} | {:.6} | {:.6} | {dxi:.1e} | {df:.1e} |",
            state.high.traction_angle_deg(),
            1e-3 * updated.contacts[0].input.normal_force_n,
            1e-3 * updated.contacts[1].input.normal_force_n,
            updated.min_damping_ratio,
            rebuilt.min_damping_ratio,
        );
    }
    println!(
        "worst against the rebuilds (modes with ξ < 0.05): |Δξ| {:.1e}, |Δf|/f {:.1e}",
        worst.0, worst.1
    );
}

/// Contact-angle changes on the prepared basis (`fast`) against the dense solve on that basis
/// (`dense`) and against rebuilds; the update time is the median of `repeats` runs.
fn contact_angle_states(
    config: &StabilityConfig,
    op: &OperatingPoint,
    fast: &PreparedAnalysis,
    dense: &PreparedAnalysis,
    repeats: usize,
) {
    let changes = [
        (-1.0, 0.0),
        (0.5, 0.0),
        (3.0, 0.0),
        (0.0, -0.5),
        (0.0, 0.2),
        (0.0, 0.5),
        (0.5, -0.2),
    ];
    println!(
        "\nContact-angle changes on the prepared basis (μ {}):",
        config.mu
    );
    println!("| δ high, low (°) | solver | update (ms) | rebuild (s) | ξ_min update | ξ_min rebuild | max Δξ vs dense, same basis | max Δξ vs rebuild (ξ < 0.05) | max Δf/f vs rebuild |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (high, low) in changes {
        let mut state = *op;
        state.high.contact_angle_rad = (state.high.contact_angle_deg() + high).to_radians();
        state.low.contact_angle_rad = (state.low.contact_angle_deg() + low).to_radians();
        let angles = format!(
            "{:.2}, {:.2}",
            state.high.contact_angle_deg(),
            state.low.contact_angle_deg()
        );
        if !fast.reusable_for(config, &state) {
            println!("| {angles} | a contact leaves its prepared nodes: rebuild | | | | | | | |");
            continue;
        }
        let mut samples = Vec::with_capacity(repeats);
        let mut updated = None;
        for _ in 0..repeats {
            let t = Instant::now();
            updated = Some(
                fast.analyse_with(
                    &state.with_mu(config.mu),
                    ShareScope::UnstableAndLeastDamped,
                )
                .expect("update"),
            );
            samples.push(1e3 * t.elapsed().as_secs_f64());
        }
        samples.sort_by(f64::total_cmp);
        let updated = updated.expect("at least one run");
        let same_basis = dense
            .analyse_with(
                &state.with_mu(config.mu),
                ShareScope::UnstableAndLeastDamped,
            )
            .expect("dense");
        let t = Instant::now();
        let rebuilt = PreparedAnalysis::new(config, &state.with_mu(config.mu), &mut |_| {})
            .and_then(|p| {
                p.analyse_with(
                    &state.with_mu(config.mu),
                    ShareScope::UnstableAndLeastDamped,
                )
            })
            .expect("rebuild");
        let rebuild_s = t.elapsed().as_secs_f64();
        let (algebra, _) = lightly_damped_differences(&updated, &same_basis);
        let (dxi, df) = lightly_damped_differences(&updated, &rebuilt);
        let solver = updated
            .solve
            .complex_solver
            .split(" (")
            .next()
            .unwrap_or_default()
            .to_string();
        println!(
            "| {angles} | {solver} | {:.1} | {rebuild_s:.1} | {:.7} | {:.7} | {algebra:.1e} | {dxi:.1e} | {df:.1e} |",
            samples[repeats / 2],
            updated.min_damping_ratio,
            rebuilt.min_damping_ratio,
        );
    }
}
