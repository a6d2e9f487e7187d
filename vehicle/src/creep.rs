//! Tangential contact: creep forces from creepages, with saturation.
//!
//! Contact frame: x along the rolling direction of the wheel (body 1, rolling in +x), y in the
//! tangent plane, z = x × y. Creepages are the rigid slip velocities of the wheel relative to
//! the rail divided by the rolling speed V: ξ (longitudinal), η (lateral), and the spin
//! φ = (Ω_wheel − Ω_rail)·z / V (1/m). Forces are those acting **on the wheel**.
//!
//! - Kalker linear theory: F_x = −G a b C11 ξ, F_y = −G a b C22 η − G (ab)^{3/2} C23 φ.
//! - Shen–Hedrick–Elkins (1983): with F_lin = |F_linear| and u = F_lin/(μN), the resultant is
//!   scaled to μN (u − u²/3 + u³/27) for u < 3 and to μN beyond.
//! - FASTSIM (Kalker 1982): strips across y, marching from the leading edge x = a(y) toward the
//!   trailing edge with ∂p/∂x = ((ξ − φ y)/L1, η/L2 + φ x/L3), p = 0 at the leading edge, and
//!   the traction bound |p| ≤ μ p_z with the elliptic Hertz pressure
//!   p_z = (3N / 2πab) √(1 − x²/a² − y²/b²). The flexibilities L1 = 8a/(3 G C11),
//!   L2 = 8a/(3 G C22), L3 = π a √(a/b) / (4 G C23) make FASTSIM agree with the linear theory at
//!   vanishing creepage (derivation in docs/vehicle.md).
//!
//! The sign of the spin term follows from that derivation: integrating ∂p_y/∂x = φ x/L3 from
//! the leading edge gives p_y = φ (x² − a²)/(2 L3) ≤ 0 for φ > 0, so C23 > 0 enters with a minus.

use crate::error::{non_negative, positive, Result};
use crate::kalker::KalkerCoefficients;

/// Which creep-force law to use.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CreepLaw {
    /// Kalker linear theory without any saturation (for linear-limit checks).
    KalkerLinear,
    /// Kalker linear theory with Shen–Hedrick–Elkins saturation.
    ShenHedrickElkins,
    /// FASTSIM on an `nx` × `ny` grid.
    Fastsim { nx: usize, ny: usize },
}

/// Material and friction data of a contact patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    /// Semi-axis along the rolling direction (m).
    pub a: f64,
    /// Lateral semi-axis (m).
    pub b: f64,
    /// Normal force (N).
    pub normal_force: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Combined shear modulus G (Pa).
    pub shear_modulus: f64,
    /// Kalker coefficients for this patch.
    pub kalker: KalkerCoefficients,
}

/// Creepages of one contact.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Creepage {
    /// Longitudinal creepage ξ.
    pub longitudinal: f64,
    /// Lateral creepage η.
    pub lateral: f64,
    /// Spin φ (1/m).
    pub spin: f64,
}

/// Creep force on the wheel, in the contact frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct CreepForce {
    /// Longitudinal force F_x (N).
    pub fx: f64,
    /// Lateral force F_y in the tangent plane (N).
    pub fy: f64,
    /// Saturation |F| / (μN).
    pub saturation: f64,
}

impl CreepForce {
    /// Traction angle α ∈ [0°, 90°] (rad here): 0 lateral, π/2 longitudinal (docs/contracts.md §3).
    pub fn traction_angle(&self) -> f64 {
        if self.fx == 0.0 && self.fy == 0.0 {
            0.0
        } else {
            self.fx.abs().atan2(self.fy.abs())
        }
    }
}

/// Creep force for `creepage` on `patch` with `law`.
pub fn creep_force(law: CreepLaw, patch: &Patch, creepage: &Creepage) -> Result<CreepForce> {
    positive("semi-axis a", patch.a)?;
    positive("semi-axis b", patch.b)?;
    non_negative("normal force", patch.normal_force)?;
    non_negative("friction coefficient", patch.mu)?;
    positive("shear modulus", patch.shear_modulus)?;
    for (n, v) in [
        ("longitudinal creepage", creepage.longitudinal),
        ("lateral creepage", creepage.lateral),
        ("spin", creepage.spin),
    ] {
        crate::error::finite(n, v)?;
    }
    let limit = patch.mu * patch.normal_force;
    let (fx, fy) = match law {
        CreepLaw::KalkerLinear => linear(patch, creepage),
        CreepLaw::ShenHedrickElkins => {
            let (fx, fy) = linear(patch, creepage);
            let f = fx.hypot(fy);
            if f == 0.0 || limit == 0.0 {
                (0.0, 0.0)
            } else {
                let u = f / limit;
                let scaled = if u < 3.0 {
                    limit * (u - u * u / 3.0 + u * u * u / 27.0)
                } else {
                    limit
                };
                (fx * scaled / f, fy * scaled / f)
            }
        }
        CreepLaw::Fastsim { nx, ny } => fastsim(patch, creepage, nx.max(2), ny.max(2)),
    };
    let saturation = if limit > 0.0 {
        fx.hypot(fy) / limit
    } else {
        0.0
    };
    Ok(CreepForce { fx, fy, saturation })
}

fn linear(p: &Patch, c: &Creepage) -> (f64, f64) {
    let gab = p.shear_modulus * p.a * p.b;
    (
        -gab * p.kalker.c11 * c.longitudinal,
        -gab * p.kalker.c22 * c.lateral - gab * (p.a * p.b).sqrt() * p.kalker.c23 * c.spin,
    )
}

fn fastsim(p: &Patch, c: &Creepage, nx: usize, ny: usize) -> (f64, f64) {
    let (a, b, g) = (p.a, p.b, p.shear_modulus);
    let l1 = 8.0 * a / (3.0 * g * p.kalker.c11);
    let l2 = 8.0 * a / (3.0 * g * p.kalker.c22);
    let l3 = std::f64::consts::PI * a * (a / b).sqrt() / (4.0 * g * p.kalker.c23);
    let pz0 = 3.0 * p.normal_force / (2.0 * std::f64::consts::PI * a * b);
    let dy = 2.0 * b / ny as f64;
    let (mut fx, mut fy) = (0.0, 0.0);
    for j in 0..ny {
        let y = -b + (j as f64 + 0.5) * dy;
        let ay = a * (1.0 - (y / b).powi(2)).max(0.0).sqrt();
        if ay <= 0.0 {
            continue;
        }
        let dx = 2.0 * ay / nx as f64;
        let (mut px, mut py) = (0.0f64, 0.0f64);
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 1..=nx {
            let x = ay - i as f64 * dx;
            let xm = x + 0.5 * dx;
            // Adhesion step (exact for the linear-in-x spin term over the step).
            px -= dx * (c.longitudinal - c.spin * y) / l1;
            py -= dx * (c.lateral / l2 + c.spin * xm / l3);
            let bound = p.mu * pz0 * (1.0 - (x / a).powi(2) - (y / b).powi(2)).max(0.0).sqrt();
            let mag = px.hypot(py);
            if mag > bound {
                px *= bound / mag;
                py *= bound / mag;
            }
            // Trapezoid rule along the strip (p = 0 at the leading edge).
            let w = if i == nx { 0.5 } else { 1.0 };
            sx += w * px * dx;
            sy += w * py * dx;
        }
        fx += sx * dy;
        fy += sy * dy;
    }
    (fx, fy)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn patch() -> Patch {
        Patch {
            a: 6e-3,
            b: 4e-3,
            normal_force: 80e3,
            mu: 0.4,
            shear_modulus: 8e10,
            kalker: KalkerCoefficients {
                c11: 4.5,
                c22: 4.0,
                c23: 1.8,
            },
        }
    }

    #[test]
    fn she_limits() {
        let p = patch();
        let small = Creepage {
            longitudinal: 1e-7,
            ..Default::default()
        };
        let lin = creep_force(CreepLaw::KalkerLinear, &p, &small).unwrap();
        let she = creep_force(CreepLaw::ShenHedrickElkins, &p, &small).unwrap();
        assert!((she.fx / lin.fx - 1.0).abs() < 1e-3);
        let big = Creepage {
            lateral: 0.05,
            ..Default::default()
        };
        let she = creep_force(CreepLaw::ShenHedrickElkins, &p, &big).unwrap();
        assert!((she.saturation - 1.0).abs() < 1e-12 && she.fy < 0.0);
        assert!((she.traction_angle()).abs() < 1e-12);
    }
}
