//! The `corrugation` command line: one module per command, each a thin wrapper over the
//! library. Every command has `--help` and `--json`; bad input exits with status 2 and one line.

pub mod curve;
pub mod fmu;
pub mod geometry;
pub mod route;
pub mod run;
pub mod stability;
pub mod sweep;

use std::path::Path;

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
