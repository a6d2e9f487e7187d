//! Every study example runs in its `--quick` mode and writes its outputs.
//!
//! The examples are not rebuilt here (cargo holds its lock while tests run): the test runs
//! the binaries that `cargo test` builds for this package (target/<profile>/examples/, beside
//! the deps/ folder of this test executable), which a `cargo test` without target filters
//! always does first.

use std::path::PathBuf;
use std::process::Command;

fn example(name: &str) -> PathBuf {
    // This test executable is target/<profile>/deps/examples_run-<hash>.
    let test_exe = std::env::current_exe().expect("the test executable");
    let path = test_exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/")
        .join("examples")
        .join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(
        path.exists(),
        "{} is missing: run `cargo test --release` without filters (or `cargo build --release --examples`) so that the examples are built",
        path.display()
    );
    path
}

fn run(name: &str, outputs: &[&str]) -> (String, PathBuf) {
    let dir =
        std::env::temp_dir().join(format!("corrugation-example-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(example(name))
        .args(["--quick", "--out"])
        .arg(&dir)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run the example");
    assert!(
        out.status.success(),
        "{name}: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    for file in outputs {
        let text = std::fs::read_to_string(dir.join(file))
            .unwrap_or_else(|e| panic!("{name} did not write {file}: {e}"));
        assert!(!text.is_empty(), "{name}: {file} is empty");
        if file.ends_with(".svg") {
            assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
        }
    }
    (String::from_utf8_lossy(&out.stdout).to_string(), dir)
}

#[test]
fn contact_angle_sweep_runs() {
    let (table, dir) = run(
        "contact_angle_sweep",
        &["contact_angle_sweep.csv", "contact_angle_sweep.svg"],
    );
    for case in ["6a", "6e", "6i"] {
        assert!(table.contains(case), "{table}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn traction_angle_sweep_runs() {
    let (table, dir) = run(
        "traction_angle_sweep",
        &["traction_angle_sweep.csv", "traction_angle_sweep.svg"],
    );
    assert!(table.contains("one model"), "{table}");
    let csv = std::fs::read_to_string(dir.join("traction_angle_sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 8, "α = 0, 15, …, 90: {csv}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn speed_radius_map_runs() {
    let (table, dir) = run(
        "speed_radius_map",
        &["speed_radius_map.csv", "speed_radius_map.svg"],
    );
    assert!(table.contains("least ξ"), "{table}");
    let csv = std::fs::read_to_string(dir.join("speed_radius_map.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "a 2 × 2 grid: {csv}");
    let _ = std::fs::remove_dir_all(dir);
}
