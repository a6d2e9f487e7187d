//! Real modes: our shift-invert Lanczos against `scipy.sparse.linalg.eigsh` in shift-invert
//! mode on the same matrices (issue 7, target 1).
//!
//! For each model it assembles K and M, runs [`real_modes_with_progress`] (whole-model Lanczos
//! with its Sturm check, to f_extract), writes K and M as Matrix Market files, and runs
//! `examples/python/eigsh_ref.py` on them with the same number of modes and the same shift our
//! Lanczos starts from (σ₀ = −0.01 ω_max², so the nearest eigenvalues are the lowest ones).
//! Both times come from this one run. Models:
//!
//! - `beam`: the default stability model (`StabilityConfig::default()`, the Fig. 4 operating
//!   point = the defaults of `corrugation stability`; Timoshenko-beam rails, 12 m of track,
//!   solid wheelset), modes to f_extract = 1800 Hz.
//! - `solid1e5`: the same with C3D8I solid rails (`fidelity = "solid"`), the rail mesh refined
//!   along the track (coarse element 65 mm instead of 300 mm) to reach ≈ 1e5 DOF.
//! - `solid3e5`: solid rails with 10 mm section elements and 50 mm coarse elements, ≈ 3e5 DOF.
//!
//! The solid sizes come from mesh refinement at the default 12 m, not from a longer track:
//! a longer track multiplies the modes below 1800 Hz (1 012 at 36 m, ~3 800 at 3e5 DOF), and
//! ARPACK's 2k + 1 Lanczos vectors of 3e5 entries would then alone take ~18 GiB.
//!
//! ```sh
//! python3 -m venv target/scipy-venv && target/scipy-venv/bin/pip install scipy
//! cargo run --release --example bench_real_modes -- --python target/scipy-venv/bin/python
//! ```
//!
//! Options: `--models beam,solid1e5,solid3e5` (default all three), `--quick` (two small
//! models: beam rails and solid rails on 3.6 m of track), `--skip-scipy`, `--python PATH`
//! (default `python3`), `--scipy-timeout-s T` (default 3600: a longer scipy run is killed and
//! reported as "> T s", the ratio then a lower bound), `--scipy-max-rss-mib R` (default 14336:
//! a scipy run whose resident memory exceeds it is killed and reported), `--scipy-tol TOL`
//! (ARPACK tolerance, default 1e-11), `--work-dir DIR` (where the .mtx files go; default a
//! temporary directory, removed at the end unless `--keep-files`), and overrides of our
//! Lanczos settings for tuning: `--block-size P`, `--modes-per-shift K`,
//! `--max-lanczos-steps M` ([`RealModeSettings`]).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use corrugation::eigen::matrix_market::write_symmetric;
use corrugation::eigen::{real_modes_with_progress, RealModeSettings};
use corrugation::fe::SystemMatrices;
use corrugation::stability::config::Fidelity;
use corrugation::stability::model::build_stability_model;
use corrugation::stability::{OperatingPoint, StabilityConfig};

#[path = "common/memory.rs"]
mod memory;
use memory::*;

struct Options {
    models: Vec<String>,
    quick: bool,
    skip_scipy: bool,
    python: String,
    script: PathBuf,
    timeout_s: f64,
    max_rss_mib: f64,
    tol: f64,
    work_dir: Option<PathBuf>,
    keep_files: bool,
    overrides: Vec<(String, f64)>,
}

fn usage() -> ! {
    eprintln!(
        "usage: bench_real_modes [--quick] [--models beam,solid1e5,solid3e5] [--skip-scipy] \
         [--python PATH] [--scipy-timeout-s T] [--scipy-max-rss-mib R] [--scipy-tol TOL] \
         [--work-dir DIR] [--keep-files]"
    );
    std::process::exit(2)
}

fn parse_options() -> Options {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut o = Options {
        models: vec!["beam".into(), "solid1e5".into(), "solid3e5".into()],
        quick: false,
        skip_scipy: false,
        python: "python3".into(),
        script: Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/python/eigsh_ref.py"),
        timeout_s: 3600.0,
        max_rss_mib: 14336.0,
        tol: 1e-11,
        work_dir: None,
        keep_files: false,
        overrides: Vec::new(),
    };
    let mut models_given = false;
    let mut i = 0;
    let value = |i: usize| -> &str {
        args.get(i + 1)
            .map(String::as_str)
            .unwrap_or_else(|| usage())
    };
    while i < args.len() {
        let number = |i: usize| -> f64 { value(i).parse().unwrap_or_else(|_| usage()) };
        match args[i].as_str() {
            "--quick" => o.quick = true,
            "--skip-scipy" => o.skip_scipy = true,
            "--keep-files" => o.keep_files = true,
            "--models" => {
                o.models = value(i).split(',').map(str::to_string).collect();
                models_given = true;
                i += 1;
            }
            "--python" => {
                o.python = value(i).to_string();
                i += 1;
            }
            "--scipy-timeout-s" => {
                o.timeout_s = number(i);
                i += 1;
            }
            "--scipy-max-rss-mib" => {
                o.max_rss_mib = number(i);
                i += 1;
            }
            "--scipy-tol" => {
                o.tol = number(i);
                i += 1;
            }
            "--block-size" | "--modes-per-shift" | "--max-lanczos-steps" => {
                o.overrides.push((args[i].clone(), number(i)));
                i += 1;
            }
            "--work-dir" => {
                o.work_dir = Some(PathBuf::from(value(i)));
                i += 1;
            }
            _ => usage(),
        }
        i += 1;
    }
    if o.quick && !models_given {
        o.models = vec!["beam-quick".into(), "solid-quick".into()];
    }
    o
}

/// The stability configuration of a named model.
fn config_of(name: &str) -> Option<StabilityConfig> {
    let mut c = StabilityConfig::default();
    match name {
        "beam" => {}
        "solid1e5" => {
            c.fidelity = Fidelity::Solid;
            c.rail_mesh.coarse_length_m = 0.065;
        }
        "solid3e5" => {
            c.fidelity = Fidelity::Solid;
            c.rail_mesh.coarse_length_m = 0.05;
            c.rail_mesh.section_element_m = 0.01;
        }
        "beam-quick" => c.track.track_length_m = 3.6,
        "solid-quick" => {
            c.fidelity = Fidelity::Solid;
            c.track.track_length_m = 3.6;
            c.wheelset.n_theta = 16;
        }
        _ => return None,
    }
    Some(c)
}

struct Ours {
    dof: usize,
    modes: usize,
    sturm: usize,
    seconds: f64,
    factor_seconds: f64,
    shifts: usize,
    steps: usize,
    worst_residual: f64,
    peak_mib: Option<f64>,
    lower_shift: f64,
    factor_nonzeros: usize,
    eigenvalues: Vec<f64>,
}

enum Scipy {
    Skipped(String),
    Done(serde_json::Value, Vec<f64>),
    Killed {
        reason: String,
        seconds: f64,
        peak_mib: f64,
    },
    Failed(String),
}

fn solve_ours(
    system: &SystemMatrices,
    config: &StabilityConfig,
    overrides: &[(String, f64)],
) -> Ours {
    let mut settings = RealModeSettings {
        max_frequency_hz: config.solver.f_extract_hz,
        ..config.solver.lanczos.clone()
    };
    for (name, value) in overrides {
        let value = *value as usize;
        match name.as_str() {
            "--block-size" => settings.block_size = value,
            "--modes-per-shift" => settings.modes_per_shift = value,
            _ => settings.max_lanczos_steps = value,
        }
    }
    reset_peak_memory();
    let modes = real_modes_with_progress(system, &settings, &mut |p| {
        eprintln!(
            "    ours: {} / {} modes after {:.1} s",
            p.found, p.expected, p.elapsed_seconds
        )
    })
    .expect("our real modes");
    for s in &modes.shifts {
        eprintln!(
            "    shift {:.4e} rad²/s² ({:.1} Hz): {} below, {} Lanczos vectors, {} modes",
            s.shift,
            s.shift.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
            s.eigenvalues_below,
            s.lanczos_steps,
            s.modes_found
        );
    }
    Ours {
        dof: system.size(),
        modes: modes.len(),
        sturm: modes.sturm.expected,
        seconds: modes.total_seconds,
        factor_seconds: modes.factorization_seconds,
        shifts: modes.shifts.len(),
        steps: modes.shifts.iter().map(|s| s.lanczos_steps).sum(),
        worst_residual: modes.residuals.iter().copied().fold(0.0, f64::max),
        peak_mib: peak_memory_mib(),
        lower_shift: modes.sturm.lower_shift,
        factor_nonzeros: modes.factor_nonzeros,
        eigenvalues: modes.eigenvalues.clone(),
    }
}

/// Whether `python` can import scipy; the error text otherwise.
fn check_scipy(python: &str) -> Result<String, String> {
    let out = Command::new(python)
        .args(["-c", "import numpy, scipy; print(scipy.__version__)"])
        .output()
        .map_err(|e| format!("cannot run `{python}`: {e}"))?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
    } else {
        Err(format!(
            "`{python}` cannot import numpy and scipy ({}). Create a venv: python3 -m venv target/scipy-venv && target/scipy-venv/bin/pip install scipy, then pass --python target/scipy-venv/bin/python (or --skip-scipy)",
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}

fn run_scipy(options: &Options, dir: &Path, ours: &Ours) -> Scipy {
    let eigenvalue_file = dir.join("eigsh_eigenvalues.txt");
    let mut child = match Command::new(&options.python)
        .arg(&options.script)
        .arg(dir.join("K.mtx"))
        .arg(dir.join("M.mtx"))
        .args(["--modes", &ours.modes.to_string()])
        .arg(format!("--sigma={:e}", ours.lower_shift))
        .args(["--tol", &format!("{:e}", options.tol)])
        .arg("--split-factor")
        .arg("--eigenvalues-out")
        .arg(&eigenvalue_file)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => return Scipy::Failed(format!("cannot start {}: {e}", options.python)),
    };
    let pid = child.id();
    let start = Instant::now();
    let mut peak_seen: f64 = 0.0;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) => {}
            Err(e) => return Scipy::Failed(format!("waiting for scipy: {e}")),
        }
        let elapsed = start.elapsed().as_secs_f64();
        let rss = resident_mib(pid).unwrap_or(0.0);
        peak_seen = peak_seen.max(rss);
        let reason = if elapsed > options.timeout_s {
            Some(format!("> {:.0} s", options.timeout_s))
        } else if rss > options.max_rss_mib {
            Some(format!(
                "killed at {rss:.0} MiB resident (limit {:.0} MiB) after {elapsed:.0} s",
                options.max_rss_mib
            ))
        } else {
            None
        };
        if let Some(reason) = reason {
            let _ = child.kill();
            let _ = child.wait();
            return Scipy::Killed {
                reason,
                seconds: elapsed,
                peak_mib: peak_seen,
            };
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    let mut stdout = String::new();
    let mut stderr = String::new();
    if let Some(mut s) = child.stdout.take() {
        let _ = s.read_to_string(&mut stdout);
    }
    if let Some(mut s) = child.stderr.take() {
        let _ = s.read_to_string(&mut stderr);
    }
    if !status.success() {
        return Scipy::Failed(format!("eigsh_ref.py: {status}: {}", stderr.trim()));
    }
    let Some(line) = stdout
        .lines()
        .rev()
        .find(|l| l.trim_start().starts_with('{'))
    else {
        return Scipy::Failed(format!("eigsh_ref.py printed no JSON: {stdout}"));
    };
    match serde_json::from_str::<serde_json::Value>(line) {
        Ok(v) => {
            let values = std::fs::read_to_string(&eigenvalue_file)
                .unwrap_or_default()
                .lines()
                .filter_map(|l| l.trim().parse().ok())
                .collect();
            Scipy::Done(v, values)
        }
        Err(e) => Scipy::Failed(format!("eigsh_ref.py JSON: {e}: {line}")),
    }
}

fn main() {
    let options = parse_options();
    for m in &options.models {
        if config_of(m).is_none() {
            eprintln!("unknown model {m:?}: beam, solid1e5, solid3e5, beam-quick, solid-quick");
            std::process::exit(2);
        }
    }
    let scipy_version = if options.skip_scipy {
        None
    } else {
        match check_scipy(&options.python) {
            Ok(v) => Some(v),
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(2);
            }
        }
    };
    let work = options.work_dir.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!(
            "corrugation-bench-real-modes-{}",
            std::process::id()
        ))
    });
    let mut rows = Vec::new();
    for name in &options.models {
        let config = config_of(name).expect("checked");
        eprintln!("{name}: building the model");
        let t = Instant::now();
        let built =
            build_stability_model(&config, &OperatingPoint::paper_fig4().with_mu(config.mu))
                .expect("model");
        let system = built.model.assemble().expect("assembly");
        drop(built);
        eprintln!(
            "{name}: {} DOF, assembled in {:.1} s; our Lanczos to {} Hz",
            system.size(),
            t.elapsed().as_secs_f64(),
            config.solver.f_extract_hz
        );
        let ours = solve_ours(&system, &config, &options.overrides);
        eprintln!(
            "{name}: ours {:.1} s, {} modes, worst residual {:.1e}",
            ours.seconds, ours.modes, ours.worst_residual
        );
        let scipy = if options.skip_scipy {
            Scipy::Skipped("--skip-scipy".into())
        } else {
            let dir = work.join(name);
            std::fs::create_dir_all(&dir).expect("create the work directory");
            let t = Instant::now();
            let comment = format!("corrugation bench_real_modes, model {name}");
            write_symmetric(&dir.join("K.mtx"), &system.stiffness, &comment).expect("write K");
            write_symmetric(&dir.join("M.mtx"), &system.mass, &comment).expect("write M");
            eprintln!(
                "{name}: K, M written to {} in {:.1} s; scipy eigsh k = {}, sigma = {:e}",
                dir.display(),
                t.elapsed().as_secs_f64(),
                ours.modes,
                ours.lower_shift
            );
            drop(system);
            let s = run_scipy(&options, &dir, &ours);
            if !options.keep_files {
                let _ = std::fs::remove_dir_all(&dir);
            }
            s
        };
        if let Scipy::Done(v, _) = &scipy {
            eprintln!("{name}: scipy {v}");
        }
        rows.push((name.clone(), ours, scipy));
    }
    if !options.keep_files && options.work_dir.is_none() {
        let _ = std::fs::remove_dir_all(&work);
    }

    let mib = |m: Option<f64>| m.map_or("n/a".to_string(), |m| format!("{m:.0}"));
    println!(
        "Real modes, ours (shift-invert Lanczos, Sturm-checked) against scipy {} eigsh (shift-invert, ARPACK + SuperLU, tol {:e}); one run, wall clock.\n",
        scipy_version.as_deref().unwrap_or("(skipped)"),
        options.tol
    );
    println!("| model | DOF | modes | ours s | scipy s | ratio | worst residual ours / scipy | peak MiB ours / scipy |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, ours, scipy) in &rows {
        let (scipy_s, ratio, residual, peak) = match scipy {
            Scipy::Done(v, _) => {
                let s = v["seconds"].as_f64().unwrap_or(f64::NAN);
                (
                    format!("{s:.1}"),
                    format!("{:.1}×", s / ours.seconds),
                    format!("{:.1e}", v["worst_residual"].as_f64().unwrap_or(f64::NAN)),
                    format!("{:.0}", v["peak_rss_mib"].as_f64().unwrap_or(f64::NAN)),
                )
            }
            Scipy::Killed {
                reason,
                seconds,
                peak_mib,
            } => (
                reason.clone(),
                format!("> {:.1}×", seconds / ours.seconds),
                "—".into(),
                format!("≥ {peak_mib:.0} (killed)"),
            ),
            Scipy::Skipped(why) | Scipy::Failed(why) => {
                (format!("({why})"), "—".into(), "—".into(), "—".into())
            }
        };
        println!(
            "| {name} | {} | {} | {:.1} | {scipy_s} | {ratio} | {:.1e} / {residual} | {} / {peak} |",
            ours.dof,
            ours.modes,
            ours.seconds,
            ours.worst_residual,
            mib(ours.peak_mib)
        );
    }
    println!();
    println!("| model | Sturm count | our shifts / Lanczos steps | our factorisations s | scipy splu s (one, separate) | nonzeros of L ours / L+U scipy | max \\|Δλ\\| / max(λ, \\|σ₀\\|) |");
    println!("|---|---|---|---|---|---|---|");
    for (name, ours, scipy) in &rows {
        let (splu, fill, agreement) = match scipy {
            Scipy::Done(v, values) => {
                let scale = |l: f64| l.abs().max(ours.lower_shift.abs());
                let diff = if values.len() == ours.eigenvalues.len() {
                    let d = values
                        .iter()
                        .zip(&ours.eigenvalues)
                        .map(|(s, o)| (s - o).abs() / scale(*o))
                        .fold(0.0, f64::max);
                    format!("{d:.1e}")
                } else {
                    format!("{} vs {} values", values.len(), ours.eigenvalues.len())
                };
                (
                    v["splu_seconds"]
                        .as_f64()
                        .map_or("n/a".into(), |s| format!("{s:.1}")),
                    v["splu_factor_nonzeros"]
                        .as_f64()
                        .map_or("n/a".into(), |s| format!("{:.2e}", s)),
                    diff,
                )
            }
            _ => ("—".into(), "—".into(), "—".into()),
        };
        println!(
            "| {name} | {} | {} / {} | {:.1} | {splu} | {:.2e} / {fill} | {agreement} |",
            ours.sturm, ours.shifts, ours.steps, ours.factor_seconds, ours.factor_nonzeros as f64
        );
    }
    for (name, _, scipy) in &rows {
        if let Scipy::Failed(why) = scipy {
            println!("\n{name}: scipy failed: {why}");
        }
    }
}
