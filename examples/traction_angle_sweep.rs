//! The paper's Fig. 10 study: the direction of the saturated creep force. At the Fig. 4 point
//! (δ 37.02° high / 1.53° low) the traction angle α of both wheels goes from 0° (lateral creep
//! force) to 90° (longitudinal) in steps of 15°. The paper finds two unstable modes at 0°, a
//! least damping ratio that rises and a count that falls as α grows, and none at 90°: a
//! lateral saturated creep force excites corrugation more easily than a longitudinal one.
//!
//! `cargo run --release --example traction_angle_sweep [-- --quick] [--out DIR]`
//!
//! One model (real modes and projection) serves every α: only the friction terms change
//! ([`PreparedAnalysis::analyse`]), so the study costs one model and seven small complex
//! eigenproblems. The normal forces are those of the α = 0 equilibrium throughout, as in the
//! paper. Prints a table and writes `traction_angle_sweep.csv` and `traction_angle_sweep.svg`
//! (ξ against f per α) into DIR (default `target/examples-out/traction_angle_sweep`).
//! `--quick`: a 2.4 m track and a coarse wheelset.

use std::fmt::Write as _;

use corrugation::stability::plot::{damping_panels_svg, Panel};
use corrugation::stability::{OperatingPoint, PreparedAnalysis, StabilityConfig, StabilityReport};
use rayon::prelude::*;

#[path = "common/study.rs"]
mod study;
use study::{out_dir, quick_config};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let dir = out_dir(&args, "traction_angle_sweep");
    std::fs::create_dir_all(&dir).expect("create the output directory");
    let config = if quick {
        quick_config()
    } else {
        StabilityConfig::default()
    };
    let base = OperatingPoint::paper_fig4();
    let t = std::time::Instant::now();
    let prepared = PreparedAnalysis::new(&config, &base.with_mu(config.mu), &mut |_| {})
        .expect("the Fig. 4 model builds");
    let prepare_seconds = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let alphas: Vec<f64> = (0..=6).map(|k| 15.0 * k as f64).collect();
    let reports: Vec<StabilityReport> = alphas
        .par_iter()
        .map(|&alpha| {
            let mut op = base;
            op.high.traction_angle_rad = f64::to_radians(alpha);
            op.low.traction_angle_rad = f64::to_radians(alpha);
            prepared
                .analyse(&op.with_mu(config.mu))
                .unwrap_or_else(|e| panic!("α = {alpha}: {e}"))
        })
        .collect();
    let analyse_seconds = t.elapsed().as_secs_f64();

    let mut table = format!(
        "Fig. 10 (δ 37.02° / 1.53°, μ {}): {:?} fidelity, {} m of track, band {}–{} Hz\n{:>6} {:>5} {:>10} {:>9} {:>8} {:>7}  unstable modes (f Hz, ξ)\n",
        config.mu, config.fidelity, config.track.track_length_m, config.solver.f_min_hz,
        config.solver.f_max_hz, "α °", "unst", "least ξ", "f Hz", "λ mm", "low %"
    );
    let mut csv = String::from("traction_angle_deg,n_unstable,min_damping_ratio,frequency_at_min_hz,wavelength_at_min_m,low_rail_share_at_min,high_rail_share_at_min\n");
    let mut panels = Vec::new();
    for (alpha, r) in alphas.iter().zip(&reports) {
        let unstable: Vec<String> = r
            .modes
            .iter()
            .filter(|m| m.unstable)
            .map(|m| format!("{:.1} {:.5}", m.frequency_hz, m.damping_ratio))
            .collect();
        let _ = writeln!(
            table,
            "{alpha:>6.0} {:>5} {:>10.5} {:>9.1} {:>8.1} {:>7.0}  {}",
            r.n_unstable,
            r.min_damping_ratio,
            r.frequency_at_min_hz,
            r.wavelength_at_min_m * 1e3,
            r.low_rail_share_at_min * 100.0,
            if unstable.is_empty() {
                "none".to_string()
            } else {
                unstable.join("; ")
            }
        );
        let _ = writeln!(
            csv,
            "{alpha},{},{},{},{},{},{}",
            r.n_unstable,
            r.min_damping_ratio,
            r.frequency_at_min_hz,
            r.wavelength_at_min_m,
            r.low_rail_share_at_min,
            r.high_rail_share_at_min
        );
        panels.push(Panel {
            title: format!("α = {alpha:.0}°"),
            modes: r
                .modes
                .iter()
                .map(|m| (m.frequency_hz, m.damping_ratio, m.unstable))
                .collect(),
        });
    }
    print!("{table}");
    let csv_path = dir.join("traction_angle_sweep.csv");
    let svg_path = dir.join("traction_angle_sweep.svg");
    std::fs::write(&csv_path, csv).expect("write the CSV");
    std::fs::write(
        &svg_path,
        damping_panels_svg(&panels, 4, config.solver.f_min_hz, config.solver.f_max_hz),
    )
    .expect("write the SVG");
    println!(
        "one model in {prepare_seconds:.1} s, {} friction states in {analyse_seconds:.2} s; wrote {} and {}",
        alphas.len(),
        csv_path.display(),
        svg_path.display()
    );
}
