//! Size of the stability model and the number of modes below f_extract (Sturm count), for a
//! configuration: `cargo run --release --example stability_probe [-- CONFIG.toml]`.

use corrugation::eigen::factor::PencilAnalysis;
use corrugation::stability::model::build_stability_model;
use corrugation::stability::{OperatingPoint, StabilityConfig};

fn main() {
    let config = match std::env::args().nth(1) {
        Some(path) => {
            StabilityConfig::from_toml_str(&std::fs::read_to_string(path).expect("read config"))
                .expect("config")
        }
        None => StabilityConfig::default(),
    };
    let t = std::time::Instant::now();
    let built = build_stability_model(&config, &OperatingPoint::paper_fig4().with_mu(config.mu))
        .expect("model");
    let system = built.model.assemble().expect("assembly");
    println!(
        "build + assembly {:.2} s: {} nodes, {} hexahedra, {} beams, {} DOF",
        t.elapsed().as_secs_f64(),
        built.model.node_count(),
        built.model.hexahedra.len(),
        built.model.beams.len(),
        system.size()
    );
    let analysis = PencilAnalysis::new(&system.stiffness, &system.mass).expect("analysis");
    println!("factor nonzeros {}", analysis.factor_nonzeros());
    for f in [600.0, 1200.0, config.solver.f_extract_hz] {
        let t = std::time::Instant::now();
        let w = 2.0 * std::f64::consts::PI * f;
        let factor = analysis.factor(w * w).expect("factor");
        println!(
            "modes below {f} Hz: {} ({:.2} s)",
            factor.negative_pivots,
            t.elapsed().as_secs_f64()
        );
    }
    for c in &built.contacts {
        println!("{:?}: N {:.0} N, k_n {:.3e} N/m, rail offset {:.1} mm, wheel offset {:.1} mm, normal {:?}, t {:?}", c.side, c.input.normal_force_n, c.normal_stiffness_n_per_m, c.rail_offset_m * 1e3, c.wheel_offset_m * 1e3, c.normal, c.creep_direction);
    }
    println!(
        "gaps {:?}, source {:?}",
        built.contact_point_gaps_m, built.normal_force_source
    );
}
