//! Benchmark of one quasi-static curving solve (issue 7 target: ≤ 100 ms at the paper's curve)
//! and of its parts, printed as a table.
//!
//! ```text
//! cargo run --release -p corrugation-vehicle --example bench_curving [-- --runs N]
//!     [--dump FILE.json] [--compare FILE.json]
//! ```
//!
//! `--dump` writes every numeric output of a set of reference solves (paper curve with SHE and
//! FASTSIM, straight track, balanced cant, a linear-creep large-radius curve) to a JSON file;
//! `--compare` checks the same solves against such a file and prints the largest relative
//! difference (the optimisation contract: results unchanged beyond 1e-6 relative).

use corrugation_vehicle::creep::CreepLaw;
use corrugation_vehicle::geometry::Side;
use corrugation_vehicle::vehicle::{Curve, Vehicle};
use corrugation_vehicle::wheelset::Pose;
use corrugation_vehicle::{curve_report, curving_solver};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median wall time (s) of `f` over `n` runs.
fn time<T>(n: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut t = Vec::with_capacity(n);
    for _ in 0..n {
        let t0 = Instant::now();
        std::hint::black_box(f());
        t.push(t0.elapsed().as_secs_f64());
    }
    median(t)
}

fn reference_cases() -> Vec<(&'static str, Vehicle, Curve)> {
    let paper = Curve::paper();
    let mut fastsim = Vehicle::default();
    fastsim.contact.creep_law = CreepLaw::Fastsim { nx: 30, ny: 30 };
    let mut linear = Vehicle::default();
    linear.contact.creep_law = CreepLaw::KalkerLinear;
    linear.contact.spin = false;
    let mut balanced = Curve {
        radius_m: 600.0,
        ..paper
    };
    balanced.speed_mps = balanced.equilibrium_speed();
    vec![
        ("paper SHE", Vehicle::default(), paper),
        ("paper FASTSIM", fastsim, paper),
        (
            "straight",
            Vehicle::default(),
            Curve {
                radius_m: 1e9,
                cant_m: 0.0,
                ..paper
            },
        ),
        ("balanced R600", Vehicle::default(), balanced),
        (
            "linear R3000",
            linear,
            Curve {
                radius_m: 3000.0,
                cant_m: 0.0,
                ..paper
            },
        ),
    ]
}

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, f64)>) {
    match v {
        serde_json::Value::Number(n) => out.push((prefix.to_string(), n.as_f64().unwrap())),
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), x, out);
            }
        }
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                // Iteration counters depend on the path, not on the solution.
                if k == "newton_iterations" || k == "continuation_steps" {
                    continue;
                }
                flatten(&format!("{prefix}.{k}"), x, out);
            }
        }
        _ => {}
    }
}

fn reference_values() -> serde_json::Value {
    let mut all = serde_json::Map::new();
    for (name, v, c) in reference_cases() {
        let (sol, rep) = curve_report(&v, &c).expect(name);
        let state = serde_json::json!({
            "wheelsets": sol.state.wheelsets.iter().map(|p| [p.y, p.yaw, p.roll, p.centre_height, p.spin_excess]).collect::<Vec<_>>(),
            "bogies": sol.state.bogies,
            "car_body": [sol.state.car_body.0, sol.state.car_body.1],
            "axle_boxes": sol.axle_boxes.iter().map(|s| s.into_array()).collect::<Vec<_>>(),
            "points": sol.contacts.iter().map(|c| serde_json::to_value(&c.points).unwrap()).collect::<Vec<_>>(),
        });
        all.insert(
            name.to_string(),
            serde_json::json!({"state": state, "report": serde_json::to_value(&rep).unwrap()}),
        );
    }
    serde_json::Value::Object(all)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: &str| {
        args.iter()
            .position(|a| a == k)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let runs: usize = arg("--runs").and_then(|s| s.parse().ok()).unwrap_or(10);
    if let Some(path) = arg("--dump") {
        let v = reference_values();
        std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        println!("wrote {path}");
        return;
    }
    if let Some(path) = arg("--compare") {
        let old: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let new = reference_values();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        flatten("", &old, &mut a);
        flatten("", &new, &mut b);
        assert_eq!(a.len(), b.len(), "different number of outputs");
        // Relative to the value, with a floor at 1e-5 of the largest value S of the same key
        // over all cases: values below 1e-5·S (e.g. ψ or F_x on straight track, which are at
        // the Newton tolerance, 1e-4 N) are compared absolutely, at 1e-11·S.
        let leaf = |k: &str| -> String {
            k.splitn(3, '.')
                .nth(2)
                .unwrap_or("")
                .split(['[', '.'])
                .filter(|t| !t.is_empty() && !t.ends_with(']'))
                .collect::<Vec<_>>()
                .join(".")
        };
        let mut scales = std::collections::HashMap::<String, f64>::new();
        for (k, v) in &a {
            let e = scales.entry(leaf(k)).or_insert(0.0);
            *e = e.max(v.abs());
        }
        let key_scale = |k: &str| scales.get(&leaf(k)).copied().unwrap_or(0.0);
        let mut diffs = Vec::new();
        for ((k, x), (k2, y)) in a.iter().zip(&b) {
            assert_eq!(k, k2);
            let scale = x.abs().max(y.abs()).max(1e-5 * key_scale(k)).max(1e-300);
            diffs.push(((x - y).abs() / scale, k.clone(), *x, *y));
        }
        diffs.sort_by(|p, q| q.0.total_cmp(&p.0));
        for d in diffs.iter().take(8) {
            println!("  {:.3e}  {}  {} -> {}", d.0, d.1, d.2, d.3);
        }
        let worst = diffs[0].clone();
        println!(
            "{} outputs compared; largest relative difference {:.3e} at {} ({} vs {})",
            a.len(),
            worst.0,
            worst.1,
            worst.2,
            worst.3
        );
        if worst.0 > 1e-6 {
            println!("FAIL: above 1e-6");
            std::process::exit(1);
        }
        return;
    }

    let vehicle = Vehicle::default();
    let curve = Curve::paper();
    println!("bench_curving: default A-type car, paper curve (R 300 m, 70 km/h, 100 mm cant), median of {runs} runs\n");
    println!("{:<44} {:>12} {:>8}", "stage", "time", "count");
    let row = |name: &str, t: f64, count: String| {
        let t_str = if t >= 1e-3 {
            format!("{:.2} ms", t * 1e3)
        } else {
            format!("{:.2} µs", t * 1e6)
        };
        println!("{name:<44} {t_str:>12} {count:>8}");
    };
    let t_build = time(runs, || curving_solver(&vehicle, &curve).unwrap());
    row("solver build (profiles, placement)", t_build, String::new());
    let solver = curving_solver(&vehicle, &curve).unwrap();
    let sol = solver.solve(&curve).unwrap();
    let t_solve = time(runs, || solver.solve(&curve).unwrap());
    row(
        "solve (SHE), Newton iterations / steps",
        t_solve,
        format!("{}/{}", sol.iterations, sol.steps),
    );
    let mut fv = vehicle.clone();
    fv.contact.creep_law = CreepLaw::Fastsim { nx: 30, ny: 30 };
    let fsolver = curving_solver(&fv, &curve).unwrap();
    let fsol = fsolver.solve(&curve).unwrap();
    let t_fsolve = time(runs.min(3), || fsolver.solve(&curve).unwrap());
    row(
        "solve (FASTSIM 30x30), iterations / steps",
        t_fsolve,
        format!("{}/{}", fsol.iterations, fsol.steps),
    );
    let t_report = time(runs, || curve_report(&vehicle, &curve).unwrap());
    row(
        "curve_report (build + solve + report)",
        t_report,
        String::new(),
    );

    let model = solver.model();
    let lead: Pose = sol.state.wheelsets[0];
    let mid: Pose = sol.state.wheelsets[1];
    let n = 2000;
    let kappa = 1.0 / curve.radius_m;
    let t_c = time(n, || {
        model
            .contacts(&lead, curve.speed_mps, kappa, vehicle.contact.mu)
            .unwrap()
    });
    row(
        "ContactModel::contacts, leading (flange)",
        t_c,
        format!("{}", sol.contacts[0].points.len()),
    );
    let t_c2 = time(n, || {
        model
            .contacts(&mid, curve.speed_mps, kappa, vehicle.contact.mu)
            .unwrap()
    });
    row(
        "ContactModel::contacts, 2nd wheelset",
        t_c2,
        format!("{}", sol.contacts[1].points.len()),
    );
    let geo = &model.geometry;
    let t_pr = time(n, || {
        geo.penetration_regions(Side::High, lead.y, lead.centre_height, lead.roll)
            .unwrap()
    });
    row("penetration_regions, high side", t_pr, String::new());
    let t_min = time(n, || {
        geo.minima(Side::High, lead.y, lead.centre_height, lead.roll)
            .unwrap()
    });
    row(
        "minima (grid scan + refine), high side",
        t_min,
        String::new(),
    );
    let p = sol.contacts[0].points[0].point;
    let (ca, cb) = model.curvatures(&p);
    let t_h = time(n, || {
        corrugation_vehicle::hertz::hertz(ca, cb, 80e3, 1.04e11).unwrap()
    });
    row("hertz (one patch)", t_h, String::new());
    let t_rigid = time(runs.max(20), || geo.rigid_contact(0.005, 1e-4).unwrap());
    row("rigid_contact (y = 5 mm)", t_rigid, String::new());
    println!(
        "\nper Newton iteration: 12 full contact evaluations (y, axle height, roll columns) + 8 that \
         reuse the normal contact (yaw, spin columns) + 4 per line-search trial"
    );
    println!(
        "target (issue 7): solve ≤ 100 ms; now {:.1} ms ({})",
        t_solve * 1e3,
        if t_solve <= 0.1 { "met" } else { "not met" }
    );
}
