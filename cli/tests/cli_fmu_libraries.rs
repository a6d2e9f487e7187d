//! `corrugation fmu` and `corrugation run` find the FMU libraries that building this package
//! builds (its dependencies corrugation-fmu and corrugation-fmu-curving leave their cdylibs in
//! target/<profile>/deps/), with no cargo on PATH; a binary with no library beside it exits 2
//! with one line naming the command that builds it.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use corrugation::fmi::archive::TempDir;
use serde_json::Value;

/// PATH without cargo's folder (~/.cargo/bin): the system's own.
const PATH_WITHOUT_CARGO: &str = "/usr/bin:/bin";

/// `exe` with `args`, with no cargo reachable (PATH without it, CARGO unset).
fn without_cargo(exe: &Path, args: &[&str]) -> Output {
    Command::new(exe)
        .args(args)
        .env("PATH", PATH_WITHOUT_CARGO)
        .env_remove("CARGO")
        .output()
        .expect("run corrugation")
}

fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_corrugation"))
}

fn success_json(output: &Output, what: &str) -> Value {
    assert!(
        output.status.success(),
        "{what}: {:?}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| panic!("{what}: {e}"))
}

#[test]
fn fmu_packages_the_libraries_built_with_the_binary_without_cargo() {
    let dir = TempDir::new("corrugation-fmu-libraries").unwrap();
    let out = dir.path().join("W.fmu");
    let curving_out = dir.path().join("V.fmu");
    let json = success_json(
        &without_cargo(
            &binary(),
            &[
                "fmu",
                "--out",
                out.to_str().unwrap(),
                "--curving-out",
                curving_out.to_str().unwrap(),
                "--json",
            ],
        ),
        "fmu",
    );
    let bin_dir = binary().parent().unwrap().to_path_buf();
    for (library, file) in [
        (&json["library"], "libcorrugation_fmu.so"),
        (&json["curving"]["library"], "libcorrugation_fmu_curving.so"),
    ] {
        let library = PathBuf::from(library.as_str().expect("library is a path"));
        assert!(
            library == bin_dir.join(file) || library == bin_dir.join("deps").join(file),
            "{} is neither beside {} nor in its deps/",
            library.display(),
            bin_dir.display()
        );
    }
    assert!(out.is_file() && curving_out.is_file());
}

#[test]
fn run_through_the_fmu_finds_the_library_without_cargo() {
    let dir = TempDir::new("corrugation-run-libraries").unwrap();
    let config = dir.path().join("small.toml");
    std::fs::write(&config, common::SMALL_CONFIG).unwrap();
    let run = success_json(
        &without_cargo(
            &binary(),
            &["run", "--config", config.to_str().unwrap(), "--json"],
        ),
        "run",
    );
    assert_eq!(run["route"], "fmu", "{run}");
    let fmu = run["fmu"]["path"].as_str().expect("the FMU's path");
    assert!(
        fmu.ends_with("target/fmu/WheelsetTrackStability.fmu"),
        "{fmu}"
    );
    assert!(run["min_damping_ratio"].as_f64().is_some(), "{run}");
}

#[test]
fn a_binary_without_the_libraries_says_how_to_build_them() {
    let dir = TempDir::new("corrugation-no-libraries").unwrap();
    let lone = dir.path().join("corrugation");
    std::fs::copy(binary(), &lone).unwrap();
    let out = without_cargo(&lone, &["fmu", "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("error: libcorrugation_fmu.so not found in ")
            && stderr.contains(
                "build it with `cargo build --release` at the corrugation workspace root"
            )
            && stderr.trim_end().ends_with("or pass --so PATH"),
        "{stderr}"
    );
    assert!(out.stdout.is_empty());
}
