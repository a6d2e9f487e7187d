//! Issue 22: configurations that once crashed (allocation aborts), hung or answered wrongly
//! are refused with one line and exit 2, before any mesh is built.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs `corrugation stability --config` on `toml`; (exit code, stderr). A run that takes
/// longer than two minutes is killed and fails the test: these inputs must be refused at once.
fn stability_with(toml: &str, tag: usize) -> (Option<i32>, String) {
    let path = std::env::temp_dir().join(format!(
        "corrugation-bad-config-{}-{tag}.toml",
        std::process::id()
    ));
    std::fs::write(&path, toml).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["stability", "--config"])
        .arg(&path)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run corrugation");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("{toml:?} ran for two minutes instead of being refused");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let _ = std::fs::remove_file(&path);
    (status.code(), stderr)
}

#[test]
fn configurations_too_large_or_meaningless_exit_2_with_one_line() {
    let cases = [
        ("[wheelset]\nn_theta = 1000000000\n", "too large"),
        ("[wheelset]\nelement_size_m = 1e-6\n", "too large"),
        ("[wheelset]\naxle_element_length_m = 1e-9\n", "too large"),
        (
            "[rail_mesh]\nfine_length_m = 1e-9\ncoarse_length_m = 1e-9\n",
            "too large",
        ),
        (
            "fidelity = \"solid\"\n[rail_mesh]\nsection_element_m = 1e-6\n",
            "too large",
        ),
        ("[track]\ntrack_length_m = 1e9\n", "too large"),
        (
            "[track]\nsupport_points_per_sleeper = 1000000000\n",
            "too large",
        ),
        ("[track]\nsleeper_spacing_m = 1e-6\n", "too large"),
        ("[solver]\nmax_memory_gib = 0.01\n", "too large"),
        ("[solver]\nmax_memory_gib = -1\n", "max_memory_gib"),
        ("[solver.lanczos]\nritz_tolerance = nan\n", "ritz_tolerance"),
        ("[solver.lanczos]\nritz_tolerance = -1\n", "ritz_tolerance"),
        (
            "[solver.lanczos]\nresidual_tolerance = 0\n",
            "residual_tolerance",
        ),
        (
            "[solver.lanczos]\nmax_lanczos_steps = 1000000000\nblock_size = 100000\n",
            "max_lanczos_steps",
        ),
        ("[solver]\nunstable_below = nan\n", "unstable_below"),
        ("[track]\ngauge_m = 100\n", "gauge_m"),
        ("[wheelset.wheel]\nrolling_radius_m = 1e6\n", "too large"),
        ("[track]\ntrack_length_m = 1e5\n", "too large"),
        // Fit in memory, but would take hours: refused by the time estimate.
        ("[track]\ntrack_length_m = 1e4\n", "max_solve_seconds"),
        (
            "[solver]\ncomponent_cutoff_factor = 1e6\n",
            "max_solve_seconds",
        ),
        ("[solver]\nf_extract_hz = 1e9\n", "max_solve_seconds"),
        (
            "[solver]\nf_max_hz = 1e9\nf_extract_hz = 1e9\n",
            "max_solve_seconds",
        ),
        (
            "[solver.lanczos]\nmax_solve_seconds = 1\n",
            "max_solve_seconds",
        ),
        (
            "[solver.lanczos]\nmax_solve_seconds = nan\n",
            "max_solve_seconds",
        ),
        (
            "[solver.lanczos]\nmax_solve_seconds = 0\n",
            "max_solve_seconds",
        ),
    ];
    for (tag, (toml, expected)) in cases.iter().enumerate() {
        let (code, stderr) = stability_with(toml, tag);
        assert_eq!(code, Some(2), "{toml:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{toml:?}: {stderr}");
        assert!(stderr.contains(expected), "{toml:?}: {stderr}");
    }
}

/// The estimate that guards the builders is an estimate of the model they build: within a
/// factor of two of the built model's equations for the beam and the solid track.
#[test]
fn the_size_estimate_is_within_a_factor_two_of_the_built_model() {
    use corrugation::stability::config::StabilityConfig;
    use corrugation::stability::model::build_stability_model;
    use corrugation::stability::model_size::ModelSizeEstimate;
    use corrugation::stability::operating_point::OperatingPoint;
    let solid = "fidelity = \"solid\"\n[track]\ntrack_length_m = 2.4\n";
    for text in ["", solid] {
        let config = StabilityConfig::from_toml_str(text).unwrap();
        let estimate = ModelSizeEstimate::of(&config).unwrap();
        let built =
            build_stability_model(&config, &OperatingPoint::paper_fig4().with_mu(config.mu))
                .unwrap();
        let equations = built.model.assemble().unwrap().size() as f64;
        let ratio = estimate.equations / equations;
        eprintln!(
            "{text:?}: estimated {:.0} equations, built {equations}",
            estimate.equations
        );
        assert!(
            (0.8..2.0).contains(&ratio),
            "{text:?}: estimated {} equations, built {equations}",
            estimate.equations
        );
    }
}

/// Issue 22: a bare `corrugation` says that a command is required and lists them.
#[test]
fn a_bare_command_line_names_the_commands() {
    let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .output()
        .expect("run corrugation");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("a command is required: "), "{stderr}");
    for command in ["stability", "run", "sweep", "fmu", "cosim"] {
        assert!(stderr.contains(command), "{stderr}");
    }
}

/// `--max-memory-gib` sets the limit of the size check on every model command.
#[test]
fn the_memory_limit_flag_refuses_a_model_that_needs_more() {
    for command in ["stability", "run", "sweep", "route"] {
        let mut args = vec![command, "--max-memory-gib", "0.01"];
        match command {
            "sweep" => args.extend(["mu=0.3", "--out", "/tmp/never-written.csv"]),
            "route" => args.extend(["examples/routes/metro_line.csv", "--out", "/tmp/never.csv"]),
            _ => {}
        }
        let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
            .args(&args)
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
            .output()
            .expect("run corrugation");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains("too large"), "{args:?}: {stderr}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["stability", "--max-memory-gib", "nan"])
        .output()
        .expect("run corrugation");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--max-memory-gib"));
}

/// `stability --dry-run` prints the estimate and builds nothing (in well under a second).
#[test]
fn dry_run_prints_the_estimate_without_building() {
    let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["stability", "--dry-run", "--json"])
        .output()
        .expect("run corrugation");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let estimate: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let equations = estimate["equations"].as_f64().unwrap();
    assert!((15_000.0..40_000.0).contains(&equations), "{estimate}");
    assert!(estimate["assembly_bytes"].as_f64().unwrap() > 0.0);
    let seconds = estimate["solve_seconds"].as_f64().unwrap();
    assert!((5.0..60.0).contains(&seconds), "{estimate}");
    let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["stability", "--dry-run"])
        .output()
        .expect("run corrugation");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("time to build and solve about"), "{text}");
    assert!(text.contains("real modes: wheelset"), "{text}");
}

/// The time estimate reproduces the cold runs it was calibrated on (the table in
/// src/stability/model_size.rs: 2 cores of an AMD EPYC) within 0.5–2×, and keeps the
/// paper-size substructured analysis (23.5–50.8 min measured, docs/performance.md) under the
/// default limit of two hours.
#[test]
fn the_time_estimate_reproduces_its_calibration_runs() {
    use corrugation::stability::config::StabilityConfig;
    use corrugation::stability::model_size::ModelSizeEstimate;
    let runs = [
        ("", 16.2),
        (
            "fidelity = \"solid\"\n[track]\ntrack_length_m = 2.4\n",
            18.9,
        ),
        ("[track]\ntrack_length_m = 36.0\n", 243.0),
        ("[solver]\nf_extract_hz = 3600.0\n", 30.2),
    ];
    for (text, measured_s) in runs {
        let config = StabilityConfig::from_toml_str(text).unwrap();
        let estimate = ModelSizeEstimate::of(&config).unwrap();
        let ratio = estimate.solve_seconds / measured_s;
        assert!(
            (0.5..2.0).contains(&ratio),
            "{text:?}: estimated {:.1} s, measured {measured_s} s",
            estimate.solve_seconds
        );
    }
    let paper = "fidelity = \"solid\"\n[track]\ntrack_length_m = 60\n[rail_mesh]\n\
                 coarse_length_m = 0.025\n[solver]\nreal_modes = \"substructured\"\n\
                 f_extract_hz = 1500\ncomplex_modes = \"dense\"\n";
    let config = StabilityConfig::parse_toml_str(paper).unwrap();
    let estimate = ModelSizeEstimate::of(&config).unwrap();
    assert!(
        (1400.0..7200.0).contains(&estimate.solve_seconds),
        "paper size: {} s",
        estimate.solve_seconds
    );
    estimate.check_time(7200.0).unwrap();
}
