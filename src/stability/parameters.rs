//! The bounds of the operating-point parameters, in one place: the operating point's
//! validation ([`super::OperatingPoint::validate`]), the sweep's value checks and the FMU's
//! input bounds read them from here.

use std::ops::RangeInclusive;

/// Largest contact angle δ (deg): beyond it the rail head's slope has no contact point on the
/// built-in profiles and the Hertz curvature A = ½ cos δ / r degenerates.
pub const CONTACT_ANGLE_MAX_DEG: f64 = 75.0;

/// Largest traction angle α (deg): 0 lateral … 90 longitudinal creep force.
pub const TRACTION_ANGLE_MAX_DEG: f64 = 90.0;

/// The saturation s = |F|/(μN): 0 (no creep force, the friction-free model) … 1 (saturated).
/// Zero is kept: the coupling s μ k_n then vanishes, which is the friction-free reference the
/// low-rank update starts from, and the equilibrium is well posed.
pub const SATURATION_RANGE: RangeInclusive<f64> = 0.0..=1.0;

/// Largest |wheel contact position| (m) from the tread datum (the FMU's input bound).
pub const WHEEL_POSITION_MAX_M: f64 = 0.08;

/// The FMU's and `run`'s code of a fidelity (the `fidelity` parameter: 0 beam, 1 solid).
pub fn fidelity_code(fidelity: super::Fidelity) -> i32 {
    match fidelity {
        super::Fidelity::Beam => 0,
        super::Fidelity::Solid => 1,
    }
}

/// The fidelity of a code of [`fidelity_code`].
pub fn fidelity_from_code(code: i32) -> Result<super::Fidelity, String> {
    match code {
        0 => Ok(super::Fidelity::Beam),
        1 => Ok(super::Fidelity::Solid),
        _ => Err(format!("{code} must be 0 (beam) or 1 (solid)")),
    }
}
