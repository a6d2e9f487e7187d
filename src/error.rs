//! The library's error type: what went wrong, in a category a caller can act on, with a
//! one-line message that names the parameter, file or solver at fault.
//!
//! Strings exist only at the edges: the command line prints [`Error`]'s message (exit
//! status 2), the FMU logs it with `fmi2Error`. Errors of the lower layers keep their own
//! types ([`EigenError`], [`VehicleError`], [`FmiError`], [`MatrixMarketError`]) and convert
//! with `?`.

use crate::eigen::matrix_market::MatrixMarketError;
use crate::eigen::EigenError;
use crate::fmi::FmiError;
use corrugation_vehicle::VehicleError;
use std::path::PathBuf;

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Why a library call failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A number outside its valid range (the parameter table's bounds, a configuration key).
    #[error("{parameter} must be {requirement}, got {value}")]
    OutOfRange {
        /// The parameter's name as the user wrote it (flag, TOML key, CSV column, FMU variable).
        parameter: String,
        /// What it must be, e.g. "in (0, 1]" or "a positive number".
        requirement: String,
        /// The value given.
        value: f64,
    },
    /// Input that is malformed or inconsistent: a file's content, a combination of settings,
    /// a name that does not exist. The user's to fix.
    #[error("{0}")]
    InvalidInput(String),
    /// A file or directory that could not be read or written.
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was being done: "read", "write", "create", ….
        action: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// The model or the analysis would exceed a limit (memory, time): the message names the
    /// setting to raise or the model size to reduce.
    #[error("{0}")]
    ResourceLimit(String),
    /// A solve that failed, or whose self-check (residual, Sturm count, consistency) failed.
    #[error("{0}")]
    Solver(String),
    /// The finite-element eigen solvers.
    #[error(transparent)]
    Eigen(#[from] EigenError),
    /// The vehicle's profiles, contact and curving.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// A finite-element model that cannot be built or assembled (a mesh, an element, a
    /// wheel's drawing): the message of `fe::ModelError`, which names the item. Its
    /// conversion lives in `fe::model`, so that this file does not import the finite
    /// elements that use it.
    #[error("{0}")]
    Model(String),
    /// The FMI host.
    #[error(transparent)]
    Fmi(#[from] FmiError),
    /// A Matrix Market file.
    #[error(transparent)]
    MatrixMarket(#[from] MatrixMarketError),
    /// An error with where it happened in front: "{context}: {source}" (a file, a sweep row,
    /// a route's curve).
    #[error("{context}: {source}")]
    Context {
        /// Where: a file, a row, a flag.
        context: String,
        /// What went wrong there.
        #[source]
        source: Box<Error>,
    },
    /// A value outside its parameter's domain, written as a sweep point writes it:
    /// "{parameter}={value}: {requirement}" (`corrugation sweep radius-m=0` →
    /// "radius-m=0: must be > 0").
    #[error("{parameter}={value}: {requirement}")]
    OutOfDomain {
        /// The parameter's name as the user wrote it (a sweep parameter).
        parameter: String,
        /// The value given.
        value: f64,
        /// What it must be, as a phrase: "must be > 0", "must lie in 0–75".
        requirement: String,
    },
    /// A broken invariant of the program itself (a panic caught around a solve, a row the
    /// engine lost, a report that does not serialise): a bug to report, not the user's input.
    #[error("{0}")]
    Internal(String),
}

impl Error {
    /// This error with `context` in front of its message.
    pub fn context(self, context: impl Into<String>) -> Error {
        Error::Context {
            context: context.into(),
            source: Box::new(self),
        }
    }

    /// The error under any [`Error::Context`] wrappers.
    pub fn root(&self) -> &Error {
        match self {
            Error::Context { source, .. } => source.root(),
            other => other,
        }
    }

    /// Whether the user's input is at fault (a range, a malformed file, an inconsistent
    /// setting), as opposed to a solver, a file system or a resource limit.
    pub fn is_input(&self) -> bool {
        matches!(
            self.root(),
            Error::OutOfRange { .. }
                | Error::OutOfDomain { .. }
                | Error::InvalidInput(_)
                | Error::Eigen(EigenError::Input(_))
        )
    }

    /// The parameter a range error names ([`Error::OutOfRange`], [`Error::OutOfDomain`]),
    /// under any contexts.
    pub fn parameter(&self) -> Option<&str> {
        match self.root() {
            Error::OutOfRange { parameter, .. } | Error::OutOfDomain { parameter, .. } => {
                Some(parameter)
            }
            _ => None,
        }
    }

    /// For `map_err`: an I/O error while doing `action` ("read", "write", …) on `path`
    /// ([`Error::Io`]).
    pub fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
    ) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |source| Error::Io {
            action,
            path,
            source,
        }
    }
}

/// Adds a context to the error of a `Result`.
pub trait ResultExt<T> {
    /// On error, puts `context` in front of its message ([`Error::context`]).
    fn context(self, context: impl Into<String>) -> Result<T>;
    /// As [`ResultExt::context`], the context computed only on error.
    fn with_context<C: Into<String>>(self, context: impl FnOnce() -> C) -> Result<T>;
}

impl<T, E: Into<Error>> ResultExt<T> for std::result::Result<T, E> {
    fn context(self, context: impl Into<String>) -> Result<T> {
        self.map_err(|e| e.into().context(context))
    }

    fn with_context<C: Into<String>>(self, context: impl FnOnce() -> C) -> Result<T> {
        self.map_err(|e| e.into().context(context()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_error_names_the_parameter_its_bounds_and_the_value() {
        let e = Error::OutOfRange {
            parameter: "saturation-high".into(),
            requirement: "in (0, 1]".into(),
            value: f64::NAN,
        };
        assert_eq!(e.to_string(), "saturation-high must be in (0, 1], got NaN");
        assert!(e.is_input());
    }

    #[test]
    fn context_goes_in_front_and_keeps_the_category() {
        let e = Error::InvalidInput("unknown key x".into())
            .context("a.toml")
            .context("sweep row 3");
        assert_eq!(e.to_string(), "sweep row 3: a.toml: unknown key x");
        assert!(e.is_input());
        let io: Result<()> = Err(Error::Io {
            action: "read",
            path: "b.csv".into(),
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        });
        let e = io.context("--curves").unwrap_err();
        assert!(!e.is_input());
        assert!(e.to_string().starts_with("--curves: cannot read b.csv: "));
    }

    #[test]
    fn lower_layer_errors_convert_with_their_message() {
        let e: Error = EigenError::EmptyInterval {
            max_frequency_hz: 10.0,
        }
        .into();
        assert_eq!(
            e.to_string(),
            "no mode lies in [0, 10 Hz]: raise the extraction frequency"
        );
        assert!(!e.is_input());
    }
}
