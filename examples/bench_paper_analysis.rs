//! The paper-size solid model's whole complex eigenvalue analysis (issue 7, target 3): the
//! stability pipeline with the track substructured (`real_modes = "substructured"`), from the
//! operating point of the paper's Fig. 4 to the verdict.
//!
//! The model is that of `bench_paper_size` (60 m of C3D8I rails with 25 mm coarse elements
//! along the track and 20 mm in the section, 100 sleepers, the solid wheelset: 1 030 037 DOF).
//! The track is cut every `--bays` sleeper bays; its substructures keep their fixed-interface
//! modes to `--cutoff-factor` × f_extract and `--residual-depth` blocks of residual vectors,
//! and no shapes (`keep_shapes = false`: the report then has no mode shapes). One analysis is
//! one friction state, solved densely (`complex_modes = "dense"`; `--low-rank` diagonalises the
//! friction-free companion first, as for sweeps: measured at this size it did not diagonalise,
//! 8.2e11, and fell back to the dense solve after paying for its own). The table gives
//! the report's phase times, the substructuring's own phases, and the run's peak resident
//! memory (VmHWM).
//!
//! ```sh
//! cargo run --release --example bench_paper_analysis
//! #   --track-length-m 60 --coarse-length-m 0.025 --section-element-m 0.02
//! #   --f-extract-hz 1500 --bays 10 --cutoff-factor 1.5 --residual-depth 2 [--low-rank]
//! ```

use std::time::Instant;

use corrugation::stability::config::{ComplexModeMethod, Fidelity, RealModeMethod};
use corrugation::stability::{OperatingPoint, PreparedAnalysis, ShareScope, StabilityConfig};

#[path = "common/memory.rs"]
mod memory;
use memory::*;

fn main() {
    let mut config = StabilityConfig {
        fidelity: Fidelity::Solid,
        ..Default::default()
    };
    config.track.track_length_m = 60.0;
    config.rail_mesh.coarse_length_m = 0.025;
    config.rail_mesh.section_element_m = 0.02;
    config.solver.f_extract_hz = 1500.0;
    config.solver.real_modes = RealModeMethod::Substructured;
    config.solver.component_cache = false;
    config.solver.substructures.keep_shapes = false;
    config.solver.complex_modes = ComplexModeMethod::Dense;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = || -> ! {
        eprintln!(
            "usage: bench_paper_analysis [--track-length-m L] [--coarse-length-m C] \
             [--section-element-m S] [--f-extract-hz F] [--bays B] [--cutoff-factor X] \
             [--residual-depth D] [--low-rank]"
        );
        std::process::exit(2)
    };
    let mut args = args;
    if let Some(i) = args.iter().position(|a| a == "--low-rank") {
        args.remove(i);
        config.solver.complex_modes = ComplexModeMethod::LowRankUpdate;
    }
    for pair in args.chunks(2) {
        let [flag, value] = pair else { usage() };
        let number = || value.parse::<f64>().unwrap_or_else(|_| usage());
        match flag.as_str() {
            "--track-length-m" => config.track.track_length_m = number(),
            "--coarse-length-m" => config.rail_mesh.coarse_length_m = number(),
            "--section-element-m" => config.rail_mesh.section_element_m = number(),
            "--f-extract-hz" => config.solver.f_extract_hz = number(),
            "--bays" => config.solver.substructures.bays = number() as usize,
            "--cutoff-factor" => config.solver.component_cutoff_factor = number(),
            "--residual-depth" => config.solver.substructures.residual_depth = number() as usize,
            _ => usage(),
        }
    }
    if let Err(e) = config.validate() {
        eprintln!("{e}");
        std::process::exit(2);
    }
    let op = OperatingPoint::paper_fig4();
    reset_peak_memory();
    let start = Instant::now();
    let prepared =
        PreparedAnalysis::new(&config, &op.with_mu(config.mu), &mut |p| eprintln!("  {p}"))
            .unwrap_or_else(|e| {
                eprintln!("analysis: {e}");
                std::process::exit(1)
            });
    let prepared_s = start.elapsed().as_secs_f64();
    let report = prepared
        .analyse_with(&op.with_mu(config.mu), ShareScope::AllModes)
        .unwrap_or_else(|e| {
            eprintln!("analysis: {e}");
            std::process::exit(1)
        });
    let total_s = start.elapsed().as_secs_f64();
    let peak = peak_memory_mib().unwrap_or(f64::NAN);
    let s = &report.solve;
    let sub = s.substructures.as_ref().expect("a substructured analysis");
    println!(
        "model: {} DOF ({} nodes, {} hexahedra); reduced model {} equations ({} substructures, {} re-used; {} fixed-interface modes, {} residual vectors, {} kept track equations)",
        s.dof, s.nodes, s.hexahedra, sub.reduced_equations, sub.substructures, sub.reused,
        sub.fixed_interface_modes, sub.residual_vectors, sub.kept_track_equations
    );
    println!(
        "real modes to {} Hz: {} (whole-model Sturm count {}), worst residual {:.1e}, {} shifts, reduced factor {} nonzeros; residual modes {}; complex solve: {}, residual {:.1e}",
        config.solver.f_extract_hz, s.real_modes, s.sturm_count, s.worst_residual,
        s.shifts, sub.reduced_factor_nonzeros, s.residual_modes, s.complex_solver, s.complex_residual
    );
    println!(
        "verdict: {} unstable, least ξ {:.7} at {:.2} Hz; {} modes in {}–{} Hz",
        report.n_unstable,
        report.min_damping_ratio,
        report.frequency_at_min_hz,
        report.modes.len(),
        config.solver.f_min_hz,
        config.solver.f_max_hz
    );
    for w in &report.warnings {
        println!("warning: {w}");
    }
    println!();
    println!("| phase | s |");
    println!("|---|---|");
    for (phase, seconds) in &s.seconds {
        println!("| {phase} | {seconds:.1} |");
    }
    for (phase, seconds) in &sub.seconds {
        println!("| real_modes: {phase} | {seconds:.1} |");
    }
    println!("| prepared analysis | {prepared_s:.1} |");
    println!(
        "| **total** | **{total_s:.1}** ({:.1} min) |",
        total_s / 60.0
    );
    println!("| peak resident memory | {:.1} GiB |", peak / 1024.0);
}
