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
//! [`Companion::stiffness_column`]). With [`ComplexModeMethod::LowRankUpdate`] A₀ is
//! diagonalised once and every friction state is solved from the r × r secular determinant
//! (r = 2 to 4; [`crate::eigen::low_rank_update`]) in O(n²); when the decomposition or an
//! update fails its checks the state is solved densely and the report says so.
//! [`ComplexModeMethod::Dense`] solves every state densely.

use faer::{c64, Mat, MatRef};

use super::config::ComplexModeMethod;
use crate::eigen::complex_modes::{companion_modes, damping_ratio, frequency_hz, Companion};
use crate::eigen::low_rank_update::{Diagonalised, RigidCoupling, Selection};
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

/// A rank-one stiffness term a bᵀ; `b` `None` is the contact's prepared normal g.
struct StiffnessTerm<'a> {
    a: Vec<f64>,
    b: Option<&'a [f64]>,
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
    /// Which passive mode (index into the passive displacements) each of `passive_modes`
    /// belongs to.
    passive_mode_of: Vec<usize>,
    /// Whether each passive mode is a free rigid-body mode: K, C and its rows of A₀ vanish
    /// too, so its block is the Jordan block [0 ω_s; 0 0]. A moved contact may reach these
    /// (a rigid motion free at the prepared contacts is not at moved ones).
    rigid: Vec<bool>,
}

/// A moved contact's normal displacement below this times max|g'| on an elastic passive mode
/// counts as zero. Such modes are passive by symmetry (wheel modes with a node line through
/// the contacts), and their computed shapes carry rounding of about 1e−10 of max|g| there, at
/// the prepared point as at a moved one (measured 3e−10 at the defaults). Neglecting the entry
/// ε leaves the block-triangular form broken by ε, which moves an eigenvalue by about ε times
/// the coupling into the passive mode over its distance from the passive mode's eigenvalue
/// (measured: within 1.2e−12 of the dense solve in ξ at the defaults).
const MOVED_PASSIVE_TOLERANCE: f64 = 1e-8;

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
            (Ok(spectrum), _) => match spectrum.solve(terms, &self.system, &in_band, select) {
                Ok(solution) => return Ok(solution),
                Err(reason) => Some(reason),
            },
            (Err(_), ComplexModeMethod::Dense) => None,
            (Err(reason), ComplexModeMethod::LowRankUpdate) => Some(reason.clone()),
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
        let modes = passive.len() / 2;
        let passive_mode_of = passive_modes
            .iter()
            .map(|(_, v): &(c64, Vec<c64>)| {
                let state = (0..v.len())
                    .max_by(|&a, &b| v[a].norm().total_cmp(&v[b].norm()))
                    .unwrap_or(0);
                state % modes.max(1)
            })
            .collect();
        let a_max = a0.norm_max();
        let small = |x: f64| x.abs() <= PASSIVE_TOLERANCE * a_max;
        let rigid = passive[..modes]
            .iter()
            .map(|&k| {
                let rows_vanish = [k, n + k]
                    .iter()
                    .all(|&i| (0..2 * n).all(|j| j == k || j == n + k || small(a0[(i, j)])));
                rows_vanish && small(a0[(n + k, k)]) && small(a0[(n + k, n + k)])
            })
            .collect();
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
            passive_mode_of,
            rigid,
        })
    }

    /// The band modes of the contact terms `terms` on `system`, the reduced system this
    /// spectrum was built from.
    fn solve(
        &self,
        terms: &[ContactTerm<'_>],
        system: &ReducedSystem,
        in_band: &dyn Fn(f64) -> bool,
        select: VectorSelection<'_>,
    ) -> Result<ComplexSolution, String> {
        let n = self.companion.coordinates();
        let active_modes = self.active.len() / 2;
        let passive_modes = self.passive.len() / 2;
        let stiffness = stiffness_terms(terms, system);
        let rank = stiffness.len();
        let mut u_full = Mat::<f64>::zeros(2 * n, rank);
        let mut w = Mat::<f64>::zeros(self.active.len(), rank);
        let mut w_tilde = Mat::<c64>::zeros(self.active.len(), rank);
        let mut moved = Vec::new();
        // Rigid passive modes that a moved contact reaches, and their rows of W (moved columns
        // only: the prepared normals vanish on passive modes).
        let mut touched: Vec<usize> = Vec::new();
        for (c, (j, term)) in stiffness.iter().enumerate() {
            let column = self.companion.stiffness_column(&term.a);
            for (i, value) in column.into_iter().enumerate() {
                u_full[(i, c)] = value;
            }
            match term.b {
                None => {
                    w.col_mut(c).copy_from(self.w.col(*j));
                    w_tilde.col_mut(c).copy_from(self.w_tilde.col(*j));
                }
                Some(b) => {
                    let g_max = b.iter().map(|x| x.abs()).fold(0.0, f64::max);
                    for (p, &k) in self.passive[..passive_modes].iter().enumerate() {
                        let reach = b[k].abs();
                        if self.rigid[p] && reach > PASSIVE_TOLERANCE * g_max {
                            if !touched.contains(&p) {
                                touched.push(p);
                            }
                        } else if !self.rigid[p] && reach > MOVED_PASSIVE_TOLERANCE * g_max {
                            return Err("the moved contact point moves an elastic mode that was passive at the prepared one".into());
                        }
                    }
                    for (i, &state) in self.active[..active_modes].iter().enumerate() {
                        w[(i, c)] = b[state];
                    }
                    moved.push(c);
                }
            }
        }
        touched.sort_unstable();
        let w_rigid = Mat::<f64>::from_fn(touched.len(), rank, |t, c| match stiffness[c].1.b {
            Some(b) => b[self.passive[touched[t]]],
            None => 0.0,
        });
        let u_rigid = Mat::<f64>::from_fn(touched.len(), rank, |t, c| {
            u_full[(self.passive[passive_modes + touched[t]], c)]
        });
        let rigid = (!touched.is_empty()).then(|| RigidCoupling {
            omega_s: self.companion.omega_s,
            w_displacement: w_rigid.as_ref(),
            u_velocity: u_rigid.as_ref(),
        });
        if !moved.is_empty() {
            let columns = Mat::<f64>::from_fn(w.nrows(), moved.len(), |i, m| w[(i, moved[m])]);
            let projected = self.diagonal.project_right(columns.as_ref());
            for (m, &c) in moved.iter().enumerate() {
                w_tilde.col_mut(c).copy_from(projected.col(m));
            }
        }
        let pick = |states: &[usize]| {
            Mat::<f64>::from_fn(states.len(), rank, |i, j| u_full[(states[i], j)])
        };
        let (u, u_passive) = (pick(&self.active), pick(&self.passive));
        let band = |l: &c64| l.im > 0.0 && in_band(frequency_hz(*l));
        // The touched rigid modes' eigenvalues are the update's (its rigid values), no longer
        // the passive block's.
        let passive_in_band: Vec<usize> = (0..self.passive_modes.len())
            .filter(|&k| {
                band(&self.passive_modes[k].0) && !touched.contains(&self.passive_mode_of[k])
            })
            .collect();
        let mut active_in_band = Vec::new();
        let mut wanted = Vec::new();
        let updated = self
            .diagonal
            .update(
                u.as_ref(),
                w.as_ref(),
                w_tilde.as_ref(),
                rigid,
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
        if let Some(l) = updated.rigid_values.iter().find(|l| band(l)) {
            return Err(format!(
                "a rigid-body mode of the wheelset moved into the band ({:.1} Hz)",
                frequency_hz(*l)
            ));
        }
        let lambdas: Vec<c64> = updated
            .vector_indices
            .iter()
            .map(|&k| updated.values[k])
            .collect();
        let passive = if self.passive.is_empty() {
            Mat::<c64>::zeros(0, lambdas.len())
        } else {
            self.passive_responses(
                &lambdas,
                updated.coordinates.as_ref(),
                updated.couplings.as_ref(),
                u_passive.as_ref(),
            )?
        };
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

    /// The displacement part of z_R = (λ − A_RR)⁻¹ (A₀[R, F] z_F + U_R s) for the active
    /// eigenvectors of coordinates Y (z_F = V y, one column per mode, eigenvalues `lambdas`)
    /// and their couplings s = Wᵀz (columns of `couplings`: W_Fᵀ z_F, plus W_rᵀ z_r of the
    /// rigid modes a moved contact reaches, which this gives too). A_RR is block diagonal
    /// (each passive mode couples only its own two states), so each mode's block is solved by
    /// Cramer's rule.
    fn passive_responses(
        &self,
        lambdas: &[c64],
        y: MatRef<'_, c64>,
        couplings: MatRef<'_, c64>,
        u_passive: MatRef<'_, f64>,
    ) -> Result<Mat<c64>, String> {
        let modes = self.passive.len() / 2;
        let u_passive = Mat::<c64>::from_fn(u_passive.nrows(), u_passive.ncols(), |i, j| {
            c64::new(u_passive[(i, j)], 0.0)
        });
        let rhs = &self.passive_from_active * y + &u_passive * couplings;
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
