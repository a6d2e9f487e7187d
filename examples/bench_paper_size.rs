//! The paper-size solid model (issue 7, target 3): the real modes of its components, the
//! track by Craig–Bampton substructuring.
//!
//! The paper's model is 60 m of C3D8I rails (105 280 nodes each), 100 sleepers and a solid
//! wheelset, about 1.1e6 DOF. Ours at the defaults of this benchmark: 60 m of solid rails with
//! 25 mm coarse elements along the track (20 mm section elements), 1 030 037 DOF, of which the
//! track component (rails, sleepers, fasteners, supports) has 1 008 920 equations and
//! 2 231 modes below the component cutoff 1.5 × 1 500 Hz — 18 GB of shapes, and a whole-track
//! Lanczos that converges about one mode per 2.5 s here (measured: 53 modes in 280 s, 14.5 GB).
//! Measured with these defaults (docs/performance.md): 24 min, 11.4 GiB peak, the reduced
//! mode counts equal to the whole track's Sturm counts at 1 500 and 2 250 Hz.
//! Instead the track is cut through both rails at mid-span every `--bays` sleeper bays
//! ([`cut_positions_m`]); each substructure is reduced to its fixed-interface modes (to
//! `--interior-factor` × the cutoff) and `--residual-depth` blocks of residual vectors of its
//! interface's inertia loads, with the cuts' rail nodes kept whole ([`CraigBampton`]); the reduced problem
//! (Σ modes + residual vectors + interface equations) is solved by the same Sturm-checked
//! Lanczos. One factorisation of the whole track at the cutoff and at f_extract checks the
//! reduced mode counts against the Sturm counts. The wheelset component is solved whole, as
//! in the stability pipeline.
//!
//! The table gives each phase's wall time and peak resident memory (VmHWM, reset between
//! phases).
//!
//! ```sh
//! cargo run --release --example bench_paper_size
//! #   --track-length-m 60 --coarse-length-m 0.025 --section-element-m 0.02
//! #   --f-extract-hz 1500 --bays 10 --interior-factor 1.2 --residual-depth 2
//! ```

use std::time::Instant;

use corrugation::eigen::craig_bampton::CraigBampton;
use corrugation::eigen::factor::PencilAnalysis;
use corrugation::eigen::synthesis::sub_system;
use corrugation::eigen::{real_modes_with_progress, RealModeSettings};
use corrugation::stability::config::Fidelity;
use corrugation::stability::model::build_stability_model;
use corrugation::stability::synthesis::wheelset_equations;
use corrugation::stability::track_substructures::{cut_positions_m, track_substructures};
use corrugation::stability::{OperatingPoint, StabilityConfig};

#[path = "common/memory.rs"]
mod memory;
use memory::*;

struct Options {
    track_length_m: f64,
    coarse_length_m: f64,
    section_element_m: f64,
    f_extract_hz: f64,
    bays: usize,
    interior_factor: f64,
    residual_depth: usize,
}

fn parse_options() -> Options {
    let mut o = Options {
        track_length_m: 60.0,
        coarse_length_m: 0.025,
        section_element_m: 0.02,
        f_extract_hz: 1500.0,
        bays: 10,
        interior_factor: 1.2,
        residual_depth: 2,
    };
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = || -> ! {
        eprintln!(
            "usage: bench_paper_size [--track-length-m L] [--coarse-length-m C] \
             [--section-element-m S] [--f-extract-hz F] [--bays B] [--interior-factor X] \
             [--residual-depth D]"
        );
        std::process::exit(2)
    };
    let mut i = 0;
    while i < args.len() {
        let value = args.get(i + 1).cloned().unwrap_or_else(|| usage());
        let number = || value.parse::<f64>().unwrap_or_else(|_| usage());
        match args[i].as_str() {
            "--track-length-m" => o.track_length_m = number(),
            "--coarse-length-m" => o.coarse_length_m = number(),
            "--section-element-m" => o.section_element_m = number(),
            "--f-extract-hz" => o.f_extract_hz = number(),
            "--bays" => o.bays = number() as usize,
            "--interior-factor" => o.interior_factor = number(),
            "--residual-depth" => o.residual_depth = number() as usize,
            _ => usage(),
        }
        i += 2;
    }
    o
}

struct Row {
    phase: &'static str,
    seconds: f64,
    peak_mib: f64,
    detail: String,
}

fn worst(values: &[f64]) -> f64 {
    values.iter().copied().fold(0.0, f64::max)
}

fn main() {
    let o = parse_options();
    let mut config = StabilityConfig {
        fidelity: Fidelity::Solid,
        ..Default::default()
    };
    config.track.track_length_m = o.track_length_m;
    config.rail_mesh.coarse_length_m = o.coarse_length_m;
    config.rail_mesh.section_element_m = o.section_element_m;
    config.solver.f_extract_hz = o.f_extract_hz;
    let cutoff_hz = o.f_extract_hz * config.solver.component_cutoff_factor;
    let settings = RealModeSettings {
        max_frequency_hz: cutoff_hz,
        ..config.solver.lanczos.clone()
    };
    let mut rows = Vec::new();
    let total = Instant::now();
    let phase = |rows: &mut Vec<Row>, phase, t: Instant, detail: String| {
        rows.push(Row {
            phase,
            seconds: t.elapsed().as_secs_f64(),
            peak_mib: peak_memory_mib().unwrap_or(f64::NAN),
            detail,
        });
        eprintln!("{phase}: {:.1} s", t.elapsed().as_secs_f64());
        reset_peak_memory();
    };

    reset_peak_memory();
    let t = Instant::now();
    let mut built =
        build_stability_model(&config, &OperatingPoint::paper_fig4().with_mu(config.mu))
            .expect("model");
    // The components are solved without the two contact springs that join them.
    let mut springs = built.contact_springs;
    springs.sort_unstable();
    for &i in springs.iter().rev() {
        built.model.springs.remove(i);
    }
    let free = built.model.assemble().expect("assembly");
    let in_wheelset = wheelset_equations(&built, &free);
    let keep_track: Vec<bool> = in_wheelset.iter().map(|&w| !w).collect();
    let track_equations: Vec<usize> = (0..free.size()).filter(|&e| keep_track[e]).collect();
    let track = sub_system(&free, &keep_track);
    let wheelset = sub_system(&free, &in_wheelset);
    let cuts = cut_positions_m(&built, o.bays);
    let substructure = track_substructures(&built, &free, &track_equations, &cuts);
    let dof = free.size();
    drop((free, built));
    phase(
        &mut rows,
        "build and assembly",
        t,
        format!("{dof} DOF; track {} equations", track.size()),
    );

    let t = Instant::now();
    let wheelset_modes =
        real_modes_with_progress(&wheelset, &settings, &mut |_| {}).expect("wheelset modes");
    phase(
        &mut rows,
        "wheelset modes (whole)",
        t,
        format!(
            "{} equations, {} modes (Sturm {}), worst residual {:.1e}",
            wheelset.size(),
            wheelset_modes.len(),
            wheelset_modes.sturm.expected,
            worst(&wheelset_modes.residuals)
        ),
    );
    drop((wheelset_modes, wheelset));

    let t = Instant::now();
    let interior = RealModeSettings {
        max_frequency_hz: o.interior_factor * cutoff_hz,
        ..settings.clone()
    };
    let cb = CraigBampton::new(
        &track,
        &substructure,
        &interior,
        o.residual_depth,
        false,
        &[],
        &mut |p| {
            eprintln!(
                "  substructure {} / {}: {} equations, {} fixed-interface modes{}, {:.0} s, peak {:.0} MiB",
                p.done,
                p.total,
                p.equations,
                p.modes,
                p.copy_of
                    .map(|c| format!(" (same matrices as {}: re-used)", c + 1))
                    .unwrap_or_default(),
                p.elapsed_seconds,
                peak_memory_mib().unwrap_or(f64::NAN)
            )
        },
    )
    .expect("substructures");
    let interior_modes: Vec<usize> = cb.substructures.iter().map(|s| s.modes.len()).collect();
    let residual_vectors: usize = cb.substructures.iter().map(|s| s.residual_count).sum();
    let reused = cb
        .substructures
        .iter()
        .filter(|s| s.copy_of.is_some())
        .count();
    let interior_residual = cb
        .substructures
        .iter()
        .map(|s| worst(&s.modes.residuals))
        .fold(0.0, f64::max);
    phase(
        &mut rows,
        "track substructures",
        t,
        format!(
            "{} cuts, {} substructures of {}–{} equations ({reused} re-used the reduction of an identical one); fixed-interface modes to {:.0} Hz: {:?} (worst residual {:.1e}); {} residual vectors; interface {} equations; modes {:.0} s, constraint modes and residual vectors {:.0} s, reduced matrices {:.0} s",
            cuts.len(),
            cb.substructures.len(),
            cb.substructures.iter().map(|s| s.equations.len()).min().unwrap_or(0),
            cb.substructures.iter().map(|s| s.equations.len()).max().unwrap_or(0),
            interior.max_frequency_hz,
            interior_modes,
            interior_residual,
            residual_vectors,
            cb.interface.len(),
            cb.seconds[0],
            cb.seconds[1],
            cb.seconds[2],
        ),
    );

    let t = Instant::now();
    let reduced = cb
        .reduced_modes(&settings, &mut |p| {
            eprintln!(
                "  reduced track: {} / {} modes after {:.0} s",
                p.found, p.expected, p.elapsed_seconds
            )
        })
        .expect("reduced track modes");
    let in_band = reduced
        .frequencies_hz()
        .iter()
        .filter(|&&f| f < o.f_extract_hz)
        .count();
    phase(
        &mut rows,
        "reduced track modes",
        t,
        format!(
            "{} equations, {} modes to {cutoff_hz:.0} Hz (Sturm of the reduced {}), {in_band} below {:.0} Hz; worst residual {:.1e}",
            cb.size(),
            reduced.len(),
            reduced.sturm.expected,
            o.f_extract_hz,
            worst(&reduced.residuals)
        ),
    );
    drop(cb);

    let t = Instant::now();
    let analysis = PencilAnalysis::new(&track.stiffness, &track.mass).expect("symbolic");
    let counts: Vec<usize> = [o.f_extract_hz, cutoff_hz]
        .iter()
        .map(|f| {
            let w = 2.0 * std::f64::consts::PI * f;
            analysis.factor(w * w).expect("factor").negative_pivots
        })
        .collect();
    phase(
        &mut rows,
        "Sturm check of the whole track",
        t,
        format!(
            "{} eigenvalues below {:.0} Hz (reduced: {in_band}), {} below {cutoff_hz:.0} Hz (reduced: {}); factor {} nonzeros",
            counts[0],
            o.f_extract_hz,
            counts[1],
            reduced.len(),
            analysis.factor_nonzeros()
        ),
    );

    println!(
        "paper-size model: {} m of solid rails, coarse elements {} m, section elements {} m; modes to {cutoff_hz} Hz (f_extract {} Hz × {}); substructures of {} bays, interior modes to {} × the cutoff, {} block(s) of residual vectors",
        o.track_length_m,
        o.coarse_length_m,
        o.section_element_m,
        o.f_extract_hz,
        config.solver.component_cutoff_factor,
        o.bays,
        o.interior_factor,
        o.residual_depth
    );
    println!();
    println!("| phase | s | peak MiB | detail |");
    println!("|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {:.1} | {:.0} | {} |",
            r.phase, r.seconds, r.peak_mib, r.detail
        );
    }
    println!();
    println!(
        "total {:.1} s; Sturm counts {}",
        total.elapsed().as_secs_f64(),
        if counts[0] == in_band {
            "agree in the band"
        } else {
            "DISAGREE in the band"
        }
    );
}
