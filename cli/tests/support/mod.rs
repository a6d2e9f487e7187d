//! Shared by the binary's integration tests: the `corrugation` binary cargo built for them and
//! the workspace's test fixtures (tests/common: the small model).

#![allow(dead_code)]

use std::process::{Command, Output};

#[path = "../../../tests/common/mod.rs"]
pub mod common;

/// The `corrugation` binary under test, to add arguments and environment to.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_corrugation"))
}

/// Runs the binary with `args` and waits for its output.
pub fn corrugation(args: &[&str]) -> Output {
    command().args(args).output().expect("run corrugation")
}
