//! Real-mode benchmark: a slender C3D8I bar of about 1e5 DOF, clamped at one end, all modes
//! below a frequency that gives about 200 modes. Prints DOF, modes, factorisation and total
//! time, the worst residual and the peak memory (VmHWM).
//!
//! `cargo run --release --example bench_eigen [-- --divisions NX NY NZ --max-frequency-hz F]`

use std::time::Instant;

use corrugation::eigen::{real_modes_with_progress, RealModeSettings};
use corrugation::fe::hex8::HexFormulation;
use corrugation::fe::model::MassKind;
use corrugation::fe::{Material, Model};
use corrugation::mesh::{Block, BlockSpec};

#[path = "common/memory.rs"]
mod memory;
use memory::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut divisions = [240, 8, 16];
    let mut max_frequency_hz = 9000.0;
    let mut i = 1;
    while i < args.len() {
        match args[i].as_str() {
            "--divisions" if i + 3 < args.len() => {
                for (k, d) in divisions.iter_mut().enumerate() {
                    *d = args[i + 1 + k]
                        .parse()
                        .expect("--divisions takes three integers");
                }
                i += 4;
            }
            "--max-frequency-hz" if i + 1 < args.len() => {
                max_frequency_hz = args[i + 1]
                    .parse()
                    .expect("--max-frequency-hz takes a number");
                i += 2;
            }
            other => {
                eprintln!("unknown argument {other}; usage: bench_eigen [--divisions NX NY NZ] [--max-frequency-hz F]");
                std::process::exit(2);
            }
        }
    }
    let t0 = Instant::now();
    let mut model = Model::new();
    let group = model.group("bar");
    let spec = BlockSpec {
        origin_m: [0.0; 3],
        size_m: [6.0, 0.1, 0.2],
        divisions,
        material: Material::PAPER_STEEL,
        formulation: HexFormulation::IncompatibleModes,
        mass: MassKind::Consistent,
    };
    let block = Block::add_to(&mut model, &spec, group).expect("mesh");
    for node in block.face_x_min() {
        for c in 0..3 {
            model.fix(node, c).expect("fix");
        }
    }
    let system = model.assemble().expect("assembly");
    let assembly_s = t0.elapsed().as_secs_f64();
    let settings = RealModeSettings {
        max_frequency_hz,
        ..Default::default()
    };
    let modes = real_modes_with_progress(&system, &settings, &mut |p| {
        eprintln!(
            "  {} / {} modes after {:.1} s",
            p.found, p.expected, p.elapsed_seconds
        )
    })
    .expect("real modes");
    let worst = modes.residuals.iter().copied().fold(0.0, f64::max);
    println!("| quantity | value |");
    println!("|---|---|");
    println!(
        "| mesh | {} × {} × {} C3D8I, 6 m × 0.1 m × 0.2 m bar |",
        divisions[0], divisions[1], divisions[2]
    );
    println!("| DOF (free) | {} |", system.size());
    println!("| nonzeros of K | {} |", system.stiffness.compute_nnz());
    println!("| nonzeros of L | {} |", modes.factor_nonzeros);
    println!("| interval | 0 – {max_frequency_hz} Hz |");
    println!(
        "| modes (Sturm count) | {} ({}) |",
        modes.len(),
        modes.sturm.expected
    );
    println!("| shifts | {} |", modes.shifts.len());
    println!(
        "| Lanczos steps | {} |",
        modes.shifts.iter().map(|s| s.lanczos_steps).sum::<usize>()
    );
    println!("| assembly time | {assembly_s:.2} s |");
    println!(
        "| factorisation time | {:.2} s |",
        modes.factorization_seconds
    );
    println!("| real-mode time (total) | {:.2} s |", modes.total_seconds);
    println!("| worst residual ‖Kφ−λMφ‖/‖Kφ‖ | {worst:.2e} |");
    println!(
        "| peak memory (VmHWM) | {} |",
        peak_memory_mib().map_or("n/a".into(), |m| format!("{m:.0} MiB"))
    );
}
