//! Errors of the FMI host: each one names what failed (the archive, the file, the symbol, the
//! variable, the FMI function) in one line, and a failed FMI call carries the lines the FMU
//! logged during it.

use std::fmt;
use std::path::PathBuf;

/// The status an FMI 2.0 function returns (standard §2.1.3, `fmi2Status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// `fmi2OK`: all well.
    Ok,
    /// `fmi2Warning`: not quite right, the computation can go on.
    Warning,
    /// `fmi2Discard`: the step or value was not accepted (co-simulation: the step was cut).
    Discard,
    /// `fmi2Error`: the call failed; the instance may be in an undefined state.
    Error,
    /// `fmi2Fatal`: the model is corrupt; no further call to the instance is allowed.
    Fatal,
    /// `fmi2Pending`: an asynchronous `fmi2DoStep` is still running.
    Pending,
    /// A value outside the enumeration (a broken FMU).
    Unknown(i32),
}

impl Status {
    /// Maps the C enumeration value.
    pub fn from_raw(raw: i32) -> Status {
        match raw {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Unknown(other),
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Ok => f.write_str("fmi2OK"),
            Status::Warning => f.write_str("fmi2Warning"),
            Status::Discard => f.write_str("fmi2Discard"),
            Status::Error => f.write_str("fmi2Error"),
            Status::Fatal => f.write_str("fmi2Fatal"),
            Status::Pending => f.write_str("fmi2Pending"),
            Status::Unknown(raw) => write!(f, "unknown status {raw}"),
        }
    }
}

/// One message the FMU sent to the logger callback (standard §2.1.5, `fmi2CallbackLogger`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogRecord {
    /// The instance name the FMU passed.
    pub instance_name: String,
    /// The status the message belongs to.
    pub status: Status,
    /// The log category (`logStatusError`, `logEvents`, ... as the FMU names them).
    pub category: String,
    /// The message; its printf format is expanded only in the cases
    /// [`crate::fmi::callbacks`] documents, otherwise it is kept verbatim.
    pub message: String,
}

impl fmt::Display for LogRecord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}] {}: {}", self.status, self.category, self.message)
    }
}

/// A failure of the FMI host.
#[derive(Debug, thiserror::Error)]
pub enum FmiError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The `.fmu` is not a usable zip archive (corrupt, or an entry escapes the directory).
    #[error("invalid FMU archive {}: {reason}", path.display())]
    Archive {
        /// The archive.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// `modelDescription.xml` is missing, malformed or not FMI 2.0 co-simulation.
    #[error("invalid modelDescription.xml: {0}")]
    ModelDescription(String),
    /// The FMU has no binary for this platform (standard §2.4: `binaries/<platform>/`).
    #[error("{0}")]
    Platform(String),
    /// The shared library could not be loaded or is not FMI 2.0 with the default types.
    #[error("cannot load {}: {reason}", path.display())]
    Load {
        /// The shared library.
        path: PathBuf,
        /// The loader's message.
        reason: String,
    },
    /// The shared library lacks FMI 2.0 co-simulation functions.
    #[error("{} lacks {} of the 34 FMI 2.0 co-simulation functions: {}", path.display(), missing.len(), missing.join(", "))]
    MissingSymbols {
        /// The shared library.
        path: PathBuf,
        /// The names of the missing functions.
        missing: Vec<String>,
    },
    /// A variable name is unknown, or its type does not match the accessor.
    #[error("{0}")]
    Variable(String),
    /// `fmi2Instantiate` returned NULL.
    #[error("fmi2Instantiate of {model} returned NULL{}", log_suffix(log))]
    Instantiate {
        /// The model name.
        model: String,
        /// What the FMU logged during the call.
        log: Vec<LogRecord>,
    },
    /// An FMI function returned a status other than `fmi2OK`.
    #[error("{function} returned {status}{}", log_suffix(log))]
    Status {
        /// The FMI function.
        function: &'static str,
        /// Its status.
        status: Status,
        /// What the FMU logged during the call.
        log: Vec<LogRecord>,
    },
    /// The instance returned `fmi2Fatal` earlier: no further call is allowed (§2.1.3).
    #[error("the FMU instance is unusable after fmi2Fatal")]
    Fatal,
    /// Packaging failed.
    #[error("packaging: {0}")]
    Package(String),
}

fn log_suffix(log: &[LogRecord]) -> String {
    if log.is_empty() {
        " (the FMU logged nothing)".to_string()
    } else {
        let lines: Vec<String> = log.iter().map(|r| r.to_string()).collect();
        format!(": {}", lines.join(" | "))
    }
}

impl FmiError {
    /// The lines the FMU logged during the failed call, if it is a call failure.
    pub fn log(&self) -> &[LogRecord] {
        match self {
            FmiError::Instantiate { log, .. } | FmiError::Status { log, .. } => log,
            _ => &[],
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> FmiError {
        FmiError::Io {
            path: path.into(),
            source,
        }
    }
}

/// Result of the FMI host.
pub type Result<T> = std::result::Result<T, FmiError>;
