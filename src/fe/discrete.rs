//! Discrete elements: springs and dashpots in any direction, point masses, rotary inertia, and
//! the rank-one unsymmetric friction coupling.
//!
//! A spring of stiffness k along the unit direction d between points a and b stores the energy
//! ½ k (d·(u_a − u_b))²; with the functional g(q) = d·(u_a − u_b) its stiffness is k g gᵀ
//! (b absent: grounded). A dashpot c gives c g gᵀ in C, a point mass m gives m Σ_i e_i e_iᵀ over
//! the point's three components.
//!
//! Friction coupling (Hoffmann, Fischer, Allgaier & Gaul 2002, *Mech. Res. Commun.* 29,
//! eq. (1)–(3); Abaqus Theory Guide §2.5.1): a sliding contact transmits a tangential force
//! F_t = μ N along the sliding direction t. Linearised about the steady state, the change of the
//! normal force δN = k_n δg_n (δg_n the normal approach) changes the friction force by
//! μ k_n δg_n t. Moved to the stiffness side of M q̈ + C q̇ + (K + K_f) q = 0 this is
//! K_f += coefficient · h gᵀ with h = t·(u_a − u_b) the tangential functional, g the normal one.

use super::point::{relative_along, AttachmentPoint, DofCombination};
use crate::Error;

/// A spring and a dashpot in parallel along one direction, between two points or to ground.
#[derive(Debug, Clone)]
pub struct SpringDashpot {
    /// First point.
    pub a: AttachmentPoint,
    /// Second point; `None` connects `a` to the ground.
    pub b: Option<AttachmentPoint>,
    /// Direction of action (normalised when assembled).
    pub direction: [f64; 3],
    /// Stiffness k (N/m).
    pub stiffness_n_per_m: f64,
    /// Viscous damping c (N·s/m).
    pub damping_n_s_per_m: f64,
}

/// A point mass acting on the three translations of a point.
#[derive(Debug, Clone)]
pub struct PointMass {
    /// Where the mass sits.
    pub point: AttachmentPoint,
    /// Mass (kg).
    pub mass_kg: f64,
}

/// Rotary inertia about the global axes at a structural node (diagonal).
#[derive(Debug, Clone, Copy)]
pub struct RotaryInertia {
    /// The structural node.
    pub node: usize,
    /// Moments of inertia about x, y, z (kg·m²).
    pub inertia_kg_m2: [f64; 3],
}

/// The linearised friction coupling K_f += coefficient · h gᵀ.
#[derive(Debug, Clone)]
pub struct FrictionCoupling {
    /// Point a of the tangential functional h = t · (u_a − u_b) (rows: where the force acts).
    pub force_a: AttachmentPoint,
    /// Point b of the tangential functional (reaction), `None` for ground.
    pub force_b: Option<AttachmentPoint>,
    /// Tangential direction t (unit).
    pub tangent: [f64; 3],
    /// Point a of the normal functional g = n · (u_a − u_b) (columns: what drives the force).
    pub normal_a: AttachmentPoint,
    /// Point b of the normal functional, `None` for ground.
    pub normal_b: Option<AttachmentPoint>,
    /// Normal direction n (unit).
    pub normal: [f64; 3],
    /// The coefficient, typically −μ k_n or μ k_n depending on the orientation of t and n (N/m).
    pub coefficient_n_per_m: f64,
}

/// Normalises a direction, rejecting zero or non-finite vectors.
///
/// Errors: [`Error::InvalidInput`] for a zero or non-finite direction.
pub fn unit(direction: [f64; 3]) -> crate::Result<[f64; 3]> {
    let norm = direction.iter().map(|d| d * d).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::InvalidInput(format!(
            "direction {direction:?} is zero or not finite"
        )));
    }
    Ok(direction.map(|d| d / norm))
}

impl SpringDashpot {
    /// The functional g = d · (u_a − u_b) with d normalised.
    pub fn functional(&self) -> crate::Result<DofCombination> {
        Ok(relative_along(
            &self.a,
            self.b.as_ref(),
            unit(self.direction)?,
        ))
    }
}

impl FrictionCoupling {
    /// The functionals (h, g) of K_f += coefficient · h gᵀ.
    pub fn functionals(&self) -> crate::Result<(DofCombination, DofCombination)> {
        Ok((
            relative_along(&self.force_a, self.force_b.as_ref(), unit(self.tangent)?),
            relative_along(&self.normal_a, self.normal_b.as_ref(), unit(self.normal)?),
        ))
    }
}
