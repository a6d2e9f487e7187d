//! The complex modes of one friction state on the prepared real modes.
//!
//! In modal coordinates the friction is a sum of rank-one stiffness terms
//! K_f = Σ_j c_j h_j g_jᵀ (c_j = s_j μ k_n,j, h_j = Φᵀ × the creep-force direction at contact j,
//! g_j = Φᵀ × its normal displacement; model.md), and a change Δk_j of a contact's normal
//! stiffness (a new normal force) adds Δk_j g_j g_jᵀ: both are (c_j h_j + Δk_j g_j) g_jᵀ. So
//! the companion matrix of a friction state is A = A₀ + U Wᵀ with A₀ the friction-free
//! companion, W = [g_j; 0] fixed by the contact geometry and
//! U = [0; −M⁻¹(c_j h_j + Δk_j g_j)/ω_s] (see [`Companion::stiffness_column`]). With
//! [`ComplexModeMethod::LowRankUpdate`] A₀ is diagonalised once and every friction state is
//! solved from the 2 × 2 secular determinant ([`crate::eigen::low_rank_update`]) in O(n²);
//! when the decomposition or an update fails its checks the state is solved densely and the
//! report says so. [`ComplexModeMethod::Dense`] solves every state densely.

use faer::{c64, Mat, MatRef};

use super::config::ComplexModeMethod;
use crate::eigen::complex_modes::{companion_modes, damping_ratio, frequency_hz, Companion};
use crate::eigen::low_rank_update::{Diagonalised, Selection};
use crate::eigen::real_schur::real_eigen;
use crate::eigen::ComplexMode;

/// Similarity residual ‖V⁻¹A₀V − D‖_max/max|d| above which the friction-free decomposition is
/// not used at all. The error E = V⁻¹A₀V − D is not spread evenly: it sits in the rows and
/// columns of clusters of nearly equal poles (at the defaults three heavily damped sleeper
/// modes at 84.5 Hz, ξ ≈ 0.45, within 1e−6 of each other, whose eigenvectors are
/// ill-conditioned), so each checked eigenpair carries its own bound ‖E y‖ in its residual
/// ([`crate::eigen::low_rank_update::UpdatedEigen::worst_residual`]), and the report warns
/// above 1e−8 as for the dense solve. An eigenvalue moves by about its residual × max|d|
/// (times its condition number), ξ of a mode at ω by twice that over ω. This gate only rejects
/// a decomposition that failed outright. Measured: 5e−11 on the small test model, 1.3e−8 at
/// the defaults (entries above 1e−9 only in the 84.5 Hz cluster).
const SIMILARITY_TOLERANCE: f64 = 1e-6;

/// One contact's stiffness terms (c h + Δk g) gᵀ in modal coordinates: the friction c h gᵀ
/// and the change Δk g gᵀ of its normal spring from the prepared one; g is the prepared
/// normal.
#[derive(Debug, Clone, Copy)]
pub struct ContactTerm<'a> {
    /// c = s μ k_n (N/m).
    pub friction_coefficient: f64,
    /// h = Φᵀ × the creep-force direction.
    pub creep_force: &'a [f64],
    /// Δk = k_n − k_n,prepared (N/m).
    pub normal_stiffness_change: f64,
}

impl ContactTerm<'_> {
    /// c h + Δk g for the contact's normal g.
    fn column(&self, normal: &[f64]) -> Vec<f64> {
        self.creep_force
            .iter()
            .zip(normal)
            .map(|(h, g)| self.friction_coefficient * h + self.normal_stiffness_change * g)
            .collect()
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
    method: ComplexModeMethod,
    update: Result<FrictionFreeSpectrum, String>,
}

/// The friction-free companion A₀ split into active and passive coordinates, the active part
/// diagonalised, with the fixed W, W̃ = VᵀW.
///
/// A real mode is passive when nothing it does reaches the others: its columns of A₀ vanish
/// outside its own two states and it has no normal displacement at a contact (g_k = 0), so
/// the friction cannot make it act either. The wheelset's free rigid motions (rolling,
/// longitudinal, yaw: the contact springs are normal only) and wheel modes with a node at a
/// contact are passive. With A ordered [active; passive] the matrix is block lower
/// triangular for every friction state, so eig(A) = eig(A_FF) ∪ eig(A_RR): A_RR does not
/// change with the friction, and the eigenvectors of A_FF extend by
/// z_R = (λ − A_RR)⁻¹ A_RF z_F. Leaving the passive modes out also takes the nearly defective
/// zero-frequency pairs out of the diagonalisation, whose eigenvectors cannot be computed
/// accurately.
#[derive(Debug)]
struct FrictionFreeSpectrum {
    companion: Companion,
    /// States (indices into [ω_s q; q̇]) of the active modes: their displacements, then their
    /// velocities.
    active: Vec<usize>,
    /// States of the passive modes, displacements then velocities.
    passive: Vec<usize>,
    diagonal: Diagonalised,
    w: Mat<f64>,
    w_tilde: Mat<c64>,
    /// A₀[R, F] V: the passive rows of A₀ acting on active eigenvector coordinates.
    passive_from_active: Mat<c64>,
    /// A₀[R, R] and its eigenvalues and (unit) eigenvectors.
    passive_block: Mat<f64>,
    passive_modes: Vec<(c64, Vec<c64>)>,
}

/// Couplings below this times max|A₀| (or max|g|) count as zero when finding passive modes.
const PASSIVE_TOLERANCE: f64 = 1e-10;

/// The modes k whose columns k and n + k of the companion `a` vanish outside their own two
/// states and whose contact normal displacements `normals[j][k]` vanish.
fn passive_modes(a: MatRef<'_, f64>, normals: &[Vec<f64>]) -> Vec<bool> {
    let n = a.nrows() / 2;
    let a_max = a.norm_max();
    let g_max = normals
        .iter()
        .flat_map(|g| g.iter().map(|x| x.abs()))
        .fold(0.0, f64::max);
    (0..n)
        .map(|k| {
            let own = |i: usize| i == k || i == n + k;
            let columns_vanish = [k, n + k].iter().all(|&j| {
                (0..2 * n).all(|i| own(i) || a[(i, j)].abs() <= PASSIVE_TOLERANCE * a_max)
            });
            let no_normal = normals
                .iter()
                .all(|g| g[k].abs() <= PASSIVE_TOLERANCE * g_max);
            columns_vanish && no_normal
        })
        .collect()
}

fn submatrix(a: MatRef<'_, f64>, rows: &[usize], cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
}

impl ComplexSolver {
    /// Prepares the solves of the friction states of `system`; for the low-rank update this
    /// diagonalises the friction-free companion matrix (one dense solve).
    pub fn new(system: ReducedSystem, method: ComplexModeMethod) -> ComplexSolver {
        let update = match method {
            ComplexModeMethod::Dense => Err("dense solves requested".to_string()),
            ComplexModeMethod::LowRankUpdate => FrictionFreeSpectrum::new(&system),
        };
        ComplexSolver {
            system,
            method,
            update,
        }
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
    ) -> Result<ComplexSolution, String> {
        let in_band = |f: f64| f >= band_hz.0 && f <= band_hz.1;
        let fallback = match (&self.update, self.method) {
            (Ok(spectrum), _) => {
                match spectrum.solve(terms, &self.system.normals, &in_band, select) {
                    Ok(solution) => return Ok(solution),
                    Err(reason) => Some(reason),
                }
            }
            (Err(_), ComplexModeMethod::Dense) => None,
            (Err(reason), ComplexModeMethod::LowRankUpdate) => Some(reason.clone()),
        };
        let system = &self.system;
        let mut k_total = system.stiffness.clone();
        for (term, g) in terms.iter().zip(&system.normals) {
            for (a, ha) in term.column(g).iter().enumerate() {
                for (b, gb) in g.iter().enumerate() {
                    k_total[(a, b)] += ha * gb;
                }
            }
        }
        let complex = companion_modes(
            system.mass.as_ref(),
            system.damping.as_ref(),
            k_total.as_ref(),
        )
        .map_err(|e| e.to_string())?;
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

impl FrictionFreeSpectrum {
    fn new(system: &ReducedSystem) -> Result<FrictionFreeSpectrum, String> {
        let normals = &system.normals;
        let companion = Companion::new(
            system.mass.as_ref(),
            system.damping.as_ref(),
            system.stiffness.as_ref(),
        )
        .map_err(|e| e.to_string())?;
        let a0 = companion.matrix.as_ref();
        let n = companion.coordinates();
        let is_passive = passive_modes(a0, normals);
        let states = |passive: bool| -> Vec<usize> {
            let modes: Vec<usize> = (0..n).filter(|&k| is_passive[k] == passive).collect();
            modes
                .iter()
                .copied()
                .chain(modes.iter().map(|k| n + k))
                .collect()
        };
        let (active, passive) = (states(false), states(true));
        if active.is_empty() {
            return Err("no real mode takes part in the contacts".into());
        }
        let diagonal = Diagonalised::new(submatrix(a0, &active, &active).as_ref())
            .map_err(|e| e.to_string())?;
        let residual = diagonal.similarity_residual();
        if residual.is_nan() || residual > SIMILARITY_TOLERANCE {
            return Err(format!(
                "the friction-free companion matrix diagonalises only to {:.1e}",
                diagonal.similarity_residual()
            ));
        }
        let active_modes = active.len() / 2;
        let w = Mat::<f64>::from_fn(active.len(), normals.len(), |i, j| {
            if i < active_modes {
                normals[j][active[i]]
            } else {
                0.0
            }
        });
        let w_tilde = diagonal.project_right(w.as_ref());
        let passive_from_active = diagonal.times_right(submatrix(a0, &passive, &active).as_ref());
        let passive_block = submatrix(a0, &passive, &passive);
        let passive_modes = if passive.is_empty() {
            Vec::new()
        } else {
            let size = passive.len();
            let (values, vectors) = real_eigen(nalgebra::DMatrix::from_fn(size, size, |i, j| {
                passive_block[(i, j)]
            }))
            .map_err(|e| e.to_string())?;
            values.into_iter().zip(vectors).collect()
        };
        Ok(FrictionFreeSpectrum {
            companion,
            active,
            passive,
            diagonal,
            w,
            w_tilde,
            passive_from_active,
            passive_block,
            passive_modes,
        })
    }

    /// The band modes of the contact terms `terms`; `normals` are the g_j over all modes of
    /// the reduced system this spectrum was built from.
    fn solve(
        &self,
        terms: &[ContactTerm<'_>],
        normals: &[Vec<f64>],
        in_band: &dyn Fn(f64) -> bool,
        select: VectorSelection<'_>,
    ) -> Result<ComplexSolution, String> {
        let n = self.companion.coordinates();
        let mut u_full = Mat::<f64>::zeros(2 * n, terms.len());
        for (j, (term, g)) in terms.iter().zip(normals).enumerate() {
            let column = self.companion.stiffness_column(&term.column(g));
            for (i, value) in column.into_iter().enumerate() {
                u_full[(i, j)] = value;
            }
        }
        let pick = |states: &[usize]| {
            Mat::<f64>::from_fn(states.len(), terms.len(), |i, j| u_full[(states[i], j)])
        };
        let (u, u_passive) = (pick(&self.active), pick(&self.passive));
        let band = |l: &c64| l.im > 0.0 && in_band(frequency_hz(*l));
        let passive_in_band: Vec<usize> = (0..self.passive_modes.len())
            .filter(|&k| band(&self.passive_modes[k].0))
            .collect();
        let mut active_in_band = Vec::new();
        let mut wanted = Vec::new();
        let active_modes = self.active.len() / 2;
        let updated = self
            .diagonal
            .update(
                u.as_ref(),
                self.w.as_ref(),
                self.w_tilde.as_ref(),
                0..active_modes,
                |values| {
                    active_in_band = (0..values.len()).filter(|&k| band(&values[k])).collect();
                    let all: Vec<c64> = active_in_band
                        .iter()
                        .map(|&k| values[k])
                        .chain(passive_in_band.iter().map(|&k| self.passive_modes[k].0))
                        .collect();
                    wanted = select(&all);
                    Selection {
                        vectors: active_in_band
                            .iter()
                            .zip(&wanted)
                            .filter(|(_, w)| **w)
                            .map(|(&k, _)| k)
                            .collect(),
                        checked: active_in_band.clone(),
                    }
                },
            )
            .map_err(|e| e.to_string())?;
        let lambdas: Vec<c64> = updated
            .vector_indices
            .iter()
            .map(|&k| updated.values[k])
            .collect();
        let passive = if self.passive.is_empty() {
            Mat::<c64>::zeros(0, lambdas.len())
        } else {
            let w_tilde_y = self.w_tilde.transpose() * &updated.coordinates;
            self.passive_responses(
                &lambdas,
                updated.coordinates.as_ref(),
                w_tilde_y.as_ref(),
                u_passive.as_ref(),
            )?
        };
        let passive_modes = self.passive.len() / 2;
        let mut vectors = updated.vector_indices.iter().enumerate().map(|(c, _)| {
            let mut coordinates = vec![c64::new(0.0, 0.0); n];
            for (i, &state) in self.active[..active_modes].iter().enumerate() {
                coordinates[state] = updated.vectors[(i, c)];
            }
            for (i, &state) in self.passive[..passive_modes].iter().enumerate() {
                coordinates[state] = passive[(i, c)];
            }
            coordinates
        });
        let mut modes: Vec<BandMode> = active_in_band
            .iter()
            .zip(&wanted)
            .map(|(&k, &w)| {
                let coordinates = if w { vectors.next() } else { None };
                BandMode::new(updated.values[k], coordinates)
            })
            .collect();
        for (&k, &w) in passive_in_band.iter().zip(&wanted[active_in_band.len()..]) {
            let (lambda, vector) = &self.passive_modes[k];
            let coordinates = w.then(|| {
                let mut coordinates = vec![c64::new(0.0, 0.0); n];
                for (i, &state) in self.passive[..passive_modes].iter().enumerate() {
                    coordinates[state] = vector[i];
                }
                coordinates
            });
            modes.push(BandMode::new(*lambda, coordinates));
        }
        modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        Ok(ComplexSolution {
            modes,
            worst_residual: updated.worst_residual,
            solver: format!(
                "low_rank_update ({} Aberth sweeps; {} active, {} passive modes; {} poles deflated; decomposition residual {:.0e})",
                updated.sweeps,
                active_modes,
                self.passive.len() / 2,
                updated.deflated,
                self.diagonal.similarity_residual(),
            ),
            warnings: Vec::new(),
        })
    }

    /// The displacement part of z_R = (λ − A_RR)⁻¹ A_RF z_F for the active eigenvectors of
    /// coordinates Y (z_F = V y, one column per mode, eigenvalues `lambdas`), with
    /// A_RF = A₀[R, F] + U_R W_Fᵀ. A_RR is block diagonal (each passive mode couples only its
    /// own two states), so each mode's block is solved by Cramer's rule.
    fn passive_responses(
        &self,
        lambdas: &[c64],
        y: MatRef<'_, c64>,
        w_tilde_y: MatRef<'_, c64>,
        u_passive: MatRef<'_, f64>,
    ) -> Result<Mat<c64>, String> {
        let modes = self.passive.len() / 2;
        let u_passive = Mat::<c64>::from_fn(u_passive.nrows(), u_passive.ncols(), |i, j| {
            c64::new(u_passive[(i, j)], 0.0)
        });
        let rhs = &self.passive_from_active * y + &u_passive * w_tilde_y;
        let b = &self.passive_block;
        let mut out = Mat::<c64>::zeros(modes, lambdas.len());
        for (c, &lambda) in lambdas.iter().enumerate() {
            for p in 0..modes {
                let v = p + modes;
                let (b00, b01, b10, b11) = (b[(p, p)], b[(p, v)], b[(v, p)], b[(v, v)]);
                let det = (lambda - b00) * (lambda - b11) - b01 * b10;
                let x = ((lambda - b11) * rhs[(p, c)] + b01 * rhs[(v, c)]) / det;
                if !x.is_finite() {
                    return Err(format!(
                        "an eigenvalue at {:.3} Hz coincides with a passive mode",
                        lambda.im / (2.0 * std::f64::consts::PI)
                    ));
                }
                out[(p, c)] = x;
            }
        }
        Ok(out)
    }
}
