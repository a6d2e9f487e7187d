//! The complex modes of one friction state on the prepared real modes.
//!
//! In modal coordinates the friction is a sum of rank-one stiffness terms
//! K_f = Σ_j c_j h_j g_jᵀ (c_j = s_j μ k_n,j, h_j = Φᵀ × the creep-force direction at contact j,
//! g_j = Φᵀ × its normal displacement; model.md), and a change of a contact's normal stiffness
//! from the prepared k₀,j (a new normal force) adds (k_j − k₀,j) g_j g_jᵀ: both are
//! (c_j h_j + Δk_j g_j) g_jᵀ. A contact that moved (a new contact angle: a new point and
//! normal g'_j within the nodes the residual modes cover) replaces its prepared spring:
//! −k₀,j g_j g_jᵀ + (c_j h_j + k_j g'_j) g'_jᵀ, two rank-one terms. So the companion matrix of a
//! friction state is A = A₀ + U Wᵀ with A₀ the friction-free companion of the prepared
//! contacts, W = [g; 0] (one column per term) and U = [0; −M⁻¹(stiffness column)/ω_s] (see
//! [`crate::eigen::complex_modes::Companion::stiffness_column`]). With
//! [`ComplexModeMethod::LowRankUpdate`] A₀ is diagonalised once
//! ([`crate::eigen::friction_free::FrictionFreeSpectrum`]) and every friction state is solved
//! from the r × r secular determinant (r = 2 to 4; [`crate::eigen::low_rank_update`]) in O(n²); when the decomposition or an
//! update fails its checks the state is solved densely and the report says so.
//! [`ComplexModeMethod::Dense`] solves every state densely.

use faer::{c64, Mat};

use super::config::ComplexModeMethod;
use crate::eigen::complex_modes::{companion_modes, damping_ratio, frequency_hz};
use crate::eigen::friction_free::{FrictionFreeSpectrum, StiffnessTerm};
use crate::eigen::ComplexMode;

/// One contact's stiffness terms in modal coordinates: the friction c h g'ᵀ and its normal
/// spring k g' g'ᵀ in place of the prepared k₀ g gᵀ, with g' = g unless the contact moved.
#[derive(Debug, Clone, Copy)]
pub struct ContactTerm<'a> {
    /// c = s μ k_n (N/m).
    pub friction_coefficient: f64,
    /// h = Φᵀ × the creep-force direction.
    pub creep_force: &'a [f64],
    /// k_n (N/m).
    pub normal_stiffness: f64,
    /// g' = Φᵀ × the normal displacement at the moved contact point, or `None` when the point
    /// and normal are the prepared ones.
    pub moved_normal: Option<&'a [f64]>,
}

impl<'a> ContactTerm<'a> {
    /// The rank-one terms that turn the prepared spring k₀ g gᵀ into this state:
    /// (c h + (k − k₀) g) gᵀ in place, or −k₀ g gᵀ and (c h + k g') g'ᵀ for a moved contact.
    fn stiffness_terms(&self, normal: &[f64], prepared_stiffness: f64) -> Vec<StiffnessTerm<'a>> {
        let combine = |g: &[f64], k: f64| -> Vec<f64> {
            self.creep_force
                .iter()
                .zip(g)
                .map(|(h, g)| self.friction_coefficient * h + k * g)
                .collect()
        };
        match self.moved_normal {
            None => vec![StiffnessTerm {
                a: combine(normal, self.normal_stiffness - prepared_stiffness),
                b: None,
            }],
            Some(moved) => vec![
                StiffnessTerm {
                    a: normal.iter().map(|g| -prepared_stiffness * g).collect(),
                    b: None,
                },
                StiffnessTerm {
                    a: combine(moved, self.normal_stiffness),
                    b: Some(moved),
                },
            ],
        }
    }
}

/// One complex mode in the reporting band.
#[derive(Debug, Clone)]
pub struct BandMode {
    /// Eigenvalue λ (1/s), Im λ > 0.
    pub eigenvalue: c64,
    /// f = Im λ / 2π (Hz).
    pub frequency_hz: f64,
    /// ξ = −2 Re λ / Im λ.
    pub damping_ratio: f64,
    /// Modal coordinates of the eigenvector, for the modes the caller selected.
    pub coordinates: Option<Vec<c64>>,
}

impl BandMode {
    /// The mode of eigenvalue λ.
    fn new(eigenvalue: c64, coordinates: Option<Vec<c64>>) -> BandMode {
        BandMode {
            eigenvalue,
            frequency_hz: frequency_hz(eigenvalue),
            damping_ratio: damping_ratio(eigenvalue),
            coordinates,
        }
    }
}

/// Picks, from the eigenvalues of the band, the modes whose eigenvectors are wanted.
pub type VectorSelection<'a> = &'a dyn Fn(&[c64]) -> Vec<bool>;

/// The complex modes in the reporting band and how they were found.
#[derive(Debug, Clone)]
pub struct ComplexSolution {
    /// Modes with f in the band, ascending in frequency.
    pub modes: Vec<BandMode>,
    /// Worst relative eigenvector residual of the solve.
    pub worst_residual: f64,
    /// "low_rank_update (S sweeps, D poles deflated)" or "dense", with the reason for a fallback.
    pub solver: String,
    /// Doubts (a fallback to the dense solve).
    pub warnings: Vec<String>,
}

/// The projected system M_r, C_r, K_r (friction-free) and the contact normals g_j.
#[derive(Debug, Clone)]
pub struct ReducedSystem {
    /// k₀,j: the stiffness (N/m) of each contact spring in K_r.
    pub normal_stiffness: Vec<f64>,
    /// M_r = ΦᵀMΦ.
    pub mass: Mat<f64>,
    /// C_r = ΦᵀCΦ.
    pub damping: Mat<f64>,
    /// K_r = ΦᵀKΦ (symmetric: without the friction).
    pub stiffness: Mat<f64>,
    /// g_j = Φᵀ × the normal displacement at contact j.
    pub normals: Vec<Vec<f64>>,
}

/// Solves the friction states of one reduced system.
#[derive(Debug)]
pub struct ComplexSolver {
    system: ReducedSystem,
    /// The friction-free spectrum of the low-rank update, or why it could not be prepared;
    /// `None` when dense solves were requested.
    update: Option<crate::Result<FrictionFreeSpectrum>>,
}

/// Every contact's rank-one stiffness terms, each with the index of its contact.
fn stiffness_terms<'a>(
    terms: &[ContactTerm<'a>],
    system: &ReducedSystem,
) -> Vec<(usize, StiffnessTerm<'a>)> {
    terms
        .iter()
        .enumerate()
        .flat_map(|(j, term)| {
            term.stiffness_terms(&system.normals[j], system.normal_stiffness[j])
                .into_iter()
                .map(move |t| (j, t))
        })
        .collect()
}

impl ComplexSolver {
    /// Prepares the solves of the friction states of `system`; for the low-rank update this
    /// diagonalises the friction-free companion matrix (one dense solve).
    pub fn new(system: ReducedSystem, method: ComplexModeMethod) -> ComplexSolver {
        let update = match method {
            ComplexModeMethod::Dense => None,
            ComplexModeMethod::LowRankUpdate => Some(FrictionFreeSpectrum::new(
                system.mass.as_ref(),
                system.damping.as_ref(),
                system.stiffness.as_ref(),
                &system.normals,
            )),
        };
        ComplexSolver { system, update }
    }

    /// The same system solved by `method`.
    pub fn with_method(self, method: ComplexModeMethod) -> ComplexSolver {
        ComplexSolver::new(self.system, method)
    }

    /// The complex modes with f in [f_min, f_max] of the contact terms `terms` (one per
    /// contact, in the order of the normals), with eigenvectors for those `select` picks.
    pub fn solve(
        &self,
        terms: &[ContactTerm<'_>],
        band_hz: (f64, f64),
        select: VectorSelection<'_>,
    ) -> crate::Result<ComplexSolution> {
        let in_band = |f: f64| f >= band_hz.0 && f <= band_hz.1;
        let fallback = match &self.update {
            Some(Ok(spectrum)) => {
                let stiffness = stiffness_terms(terms, &self.system);
                match spectrum.solve(&stiffness, &in_band, select) {
                    Ok(updated) => {
                        return Ok(ComplexSolution {
                            modes: updated
                                .modes
                                .into_iter()
                                .map(|(lambda, coordinates)| BandMode::new(lambda, coordinates))
                                .collect(),
                            worst_residual: updated.worst_residual,
                            solver: updated.solver,
                            warnings: Vec::new(),
                        })
                    }
                    Err(reason) => Some(reason.to_string()),
                }
            }
            Some(Err(reason)) => Some(reason.to_string()),
            None => None,
        };
        let system = &self.system;
        let mut k_total = system.stiffness.clone();
        for (j, term) in stiffness_terms(terms, system) {
            let b = term.b.unwrap_or(&system.normals[j]);
            for (row, ai) in term.a.iter().enumerate() {
                for (col, bj) in b.iter().enumerate() {
                    k_total[(row, col)] += ai * bj;
                }
            }
        }
        let complex = companion_modes(
            system.mass.as_ref(),
            system.damping.as_ref(),
            k_total.as_ref(),
        )?;
        let warnings = fallback
            .iter()
            .map(|reason| {
                format!("the low-rank complex solve was not used ({reason}); solved densely")
            })
            .collect();
        let modes: Vec<ComplexMode> = complex
            .modes
            .into_iter()
            .filter(|m| in_band(m.frequency_hz))
            .collect();
        let eigenvalues: Vec<c64> = modes.iter().map(|m| m.eigenvalue).collect();
        let wanted = select(&eigenvalues);
        Ok(ComplexSolution {
            modes: modes
                .into_iter()
                .zip(wanted)
                .map(|(m, w)| BandMode::new(m.eigenvalue, w.then_some(m.coordinates)))
                .collect(),
            worst_residual: complex.worst_residual,
            solver: match fallback {
                Some(reason) => format!("dense (fallback: {reason})"),
                None => "dense".to_string(),
            },
            warnings,
        })
    }
}
