//! The `corrugation` command line: one module per command, each a thin wrapper over the
//! library. Every command has `--help` and `--json`; bad input exits with status 2 and one line.

pub mod cosim;
pub mod curve;
pub mod fmu;
pub mod geometry;
pub mod model_args;
pub mod operating_point_args;
pub mod route;
pub mod run;
mod run_output;
pub mod stability;
pub mod sweep;

use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether stderr's last line is a progress line still open (written with `\r`, no newline).
static PROGRESS_LINE_OPEN: AtomicBool = AtomicBool::new(false);

/// Rewrites the open progress line on stderr with `text` (`\r`, no newline).
pub fn progress_line(text: &str) {
    eprint!("\r{text}");
    let _ = std::io::stderr().flush();
    PROGRESS_LINE_OPEN.store(true, Ordering::Relaxed);
}

/// Ends an open progress line, so that what follows (an error, a summary) starts a line of
/// its own.
pub fn end_progress_line() {
    if PROGRESS_LINE_OPEN.swap(false, Ordering::Relaxed) {
        eprintln!();
    }
}

/// A command-line failure: printed as one line, exit status 2.
#[derive(Debug)]
pub struct CliError(pub String);

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<corrugation_vehicle::VehicleError> for CliError {
    fn from(e: corrugation_vehicle::VehicleError) -> Self {
        CliError(e.to_string())
    }
}

impl From<crate::Error> for CliError {
    fn from(e: crate::Error) -> Self {
        CliError(e.to_string())
    }
}

/// Result of a command.
pub type CliResult = Result<(), CliError>;

/// Requires a finite value, naming the flag otherwise.
pub fn finite(flag: &str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CliError(format!(
            "{flag} must be a finite number, got {value}"
        )))
    }
}

/// A file to be written after the analysis must have an existing directory: checked first.
pub fn check_parent(flag: &str, path: &Path) -> CliResult {
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) if !dir.is_dir() => Err(CliError(format!(
            "{flag} {}: no such directory {}",
            path.display(),
            dir.display()
        ))),
        _ => Ok(()),
    }
}

/// Writes `text` to `path`, naming the file on failure.
pub fn write_file(path: &Path, text: &str) -> CliResult {
    std::fs::write(path, text)
        .map_err(|e| CliError(format!("cannot write {}: {e}", path.display())))
}

/// Serialises a report as pretty JSON.
pub fn to_json<T: serde::Serialize>(report: &T) -> Result<String, CliError> {
    serde_json::to_string_pretty(report)
        .map_err(|e| CliError(format!("cannot serialise the report: {e}")))
}
