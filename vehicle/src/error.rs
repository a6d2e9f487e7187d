//! Error type of the vehicle crate: every failure is a specific, printable reason.

use thiserror::Error;

/// Everything that can go wrong in `corrugation-vehicle`.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum VehicleError {
    /// A profile file or point list could not be used.
    #[error("profile {name}: {reason}")]
    Profile { name: String, reason: String },
    /// A parameter is out of its physical range.
    #[error("invalid parameter {name} = {}: {reason}", compact(*value))]
    Parameter {
        name: String,
        value: f64,
        reason: String,
    },
    /// The wheel and rail profiles never touch (or no equilibrium roll exists) at this position.
    #[error("no wheel/rail contact at lateral displacement {y_mm:.3} mm: {reason}")]
    NoContact { y_mm: f64, reason: String },
    /// A Newton (or bracketing) iteration did not converge; names the worst residual.
    #[error("{solver} did not converge after {iterations} iterations: residual {residual} = {value:.4e}")]
    NoConvergence {
        solver: String,
        iterations: usize,
        residual: String,
        value: f64,
    },
    /// The curve has no quasi-static equilibrium: on the way from straight track to the curve
    /// (radius R/t, cant t·h) both wheels on one side of a bogie lost almost all their load, so
    /// the bogie tips over its other rail (the overturning limit).
    #[error(
        "no quasi-static equilibrium on this curve: both {side} wheels of bogie {bogie} lift off (loads {:.0} N and {:.0} N of {static_load_n:.0} N static at {:.1} % of the curve's curvature and cant); the bogie tips over",
        loads_n[0],
        loads_n[1],
        curve_fraction * 100.0
    )]
    WheelLift {
        bogie: usize,
        side: String,
        loads_n: [f64; 2],
        static_load_n: f64,
        curve_fraction: f64,
    },
    /// A vehicle TOML file could not be read or parsed.
    #[error("vehicle file: {0}")]
    VehicleFile(String),
}

/// A number for a message: as written for ordinary magnitudes, in scientific notation
/// outside 1e−4 ≤ |x| < 1e9 (so that 1e308 prints as 1e308, not as 309 digits).
pub fn compact(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e9).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, VehicleError>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(VehicleError::Parameter {
            name: name.to_string(),
            value,
            reason: "must be finite and > 0".to_string(),
        })
    }
}

/// Checks that `value` is finite and ≥ 0.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(VehicleError::Parameter {
            name: name.to_string(),
            value,
            reason: "must be finite and >= 0".to_string(),
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(VehicleError::Parameter {
            name: name.to_string(),
            value,
            reason: "must be finite".to_string(),
        })
    }
}
