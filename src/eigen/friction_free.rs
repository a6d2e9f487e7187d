//! The friction-free spectrum of a projected friction-coupled system, for the low-rank
//! friction updates ([`super::low_rank_update`]).
//!
//! A friction state of the projected system (M, C, K in modal coordinates, contacts j with
//! normals g_j) is A = A₀ + U Wᵀ: A₀ the friction-free companion matrix
//! ([`super::complex_modes::Companion`]), W = [g; 0] one column per rank-one stiffness term
//! a bᵀ and U = [0; −M⁻¹a/ω_s] ([`super::complex_modes::Companion::stiffness_column`]).
//! [`FrictionFreeSpectrum::new`] diagonalises A₀ once (its active part; see the type's docs
//! for the passive modes), [`FrictionFreeSpectrum::solve`] finds the band modes of one state
//! from the secular determinant in O(n²). The caller (`stability::complex_solve`) builds the
//! terms of a state and falls back to a dense solve when this fails its checks.

use faer::{c64, Mat, MatRef};

use super::complex_modes::{frequency_hz, Companion};
use super::low_rank_update::{Diagonalised, RigidCoupling, Selection};
use super::real_schur::real_eigen;
use crate::Error;

/// Similarity residual ‖V⁻¹A₀V − D‖_max/max|d| above which the friction-free decomposition is
/// not used at all. The error E = V⁻¹A₀V − D is not spread evenly: it sits in the rows and
/// columns of clusters of nearly equal poles (at the defaults three heavily damped sleeper
/// modes at 84.5 Hz, ξ ≈ 0.45, within 1e−6 of each other, whose eigenvectors are
/// ill-conditioned), so each checked eigenpair carries its own bound ‖E y‖ in its residual
/// ([`crate::eigen::low_rank_update::UpdatedEigen::worst_residual`]), and the report warns
/// above 1e−8 as for the dense solve. An eigenvalue moves by about its residual × max|d|
/// (times its condition number), ξ of a mode at ω by twice that over ω. This gate only rejects
/// a decomposition that failed outright: a sound one leaves 5e−11 on the small test model and
/// 1.3e−8 at the defaults (entries above 1e−9 only in the 84.5 Hz cluster).
const SIMILARITY_TOLERANCE: f64 = 1e-6;

/// A rank-one stiffness term a bᵀ of a friction state; `b` `None` is the prepared normal g_j
/// of its contact.
#[derive(Debug, Clone)]
pub struct StiffnessTerm<'a> {
    /// a (modal coordinates).
    pub a: Vec<f64>,
    /// b, or `None` for the contact's prepared normal g_j.
    pub b: Option<&'a [f64]>,
}

/// The band modes of one friction state by the low-rank update.
#[derive(Debug, Clone)]
pub struct UpdatedSpectrum {
    /// Eigenvalues λ (Im λ > 0) with f in the band, ascending in frequency, with the modal
    /// coordinates of the eigenvectors the caller selected.
    pub modes: Vec<(c64, Option<Vec<c64>>)>,
    /// Worst relative eigenvector residual of the checked eigenpairs.
    pub worst_residual: f64,
    /// "low_rank_update (S Aberth sweeps; …)": how the update went.
    pub solver: String,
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
pub struct FrictionFreeSpectrum {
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

impl FrictionFreeSpectrum {
    /// The spectrum of the friction-free companion of M, C, K (modal coordinates) with the
    /// contact normals g_j (`normals[j]`); an error (the reason the caller falls back to dense
    /// solves) when no mode takes part in the contacts or A₀ does not diagonalise to
    /// [`SIMILARITY_TOLERANCE`].
    pub fn new(
        mass: MatRef<'_, f64>,
        damping: MatRef<'_, f64>,
        stiffness: MatRef<'_, f64>,
        normals: &[Vec<f64>],
    ) -> crate::Result<FrictionFreeSpectrum> {
        let companion = Companion::new(mass, damping, stiffness)?;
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
            return Err(Error::Solver(
                "no real mode takes part in the contacts".into(),
            ));
        }
        let diagonal = Diagonalised::new(submatrix(a0, &active, &active).as_ref())?;
        let residual = diagonal.similarity_residual();
        if residual.is_nan() || residual > SIMILARITY_TOLERANCE {
            return Err(Error::Solver(format!(
                "the friction-free companion matrix diagonalises only to {:.1e}",
                diagonal.similarity_residual()
            )));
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
            }))?;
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

    /// The modes with f in the band (`in_band` of f in Hz) of A₀ + U Wᵀ, the friction state of
    /// the rank-one stiffness terms `stiffness` (each with the index j of its contact), with
    /// eigenvectors for those `select` picks from the band's eigenvalues; an error (the
    /// reason for a dense fallback) when the update fails its checks.
    pub fn solve(
        &self,
        stiffness: &[(usize, StiffnessTerm<'_>)],
        in_band: &dyn Fn(f64) -> bool,
        select: &dyn Fn(&[c64]) -> Vec<bool>,
    ) -> crate::Result<UpdatedSpectrum> {
        let n = self.companion.coordinates();
        let active_modes = self.active.len() / 2;
        let passive_modes = self.passive.len() / 2;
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
                            return Err(Error::Solver(
                                "the moved contact point moves an elastic mode that was \
                                 passive at the prepared one"
                                    .into(),
                            ));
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
        let updated = self.diagonal.update(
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
        )?;
        if let Some(l) = updated.rigid_values.iter().find(|l| band(l)) {
            return Err(Error::Solver(format!(
                "a rigid-body mode of the wheelset moved into the band ({:.1} Hz)",
                frequency_hz(*l)
            )));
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
        let mut modes: Vec<(c64, Option<Vec<c64>>)> = active_in_band
            .iter()
            .zip(&wanted)
            .map(|(&k, &w)| {
                let coordinates = if w { vectors.next() } else { None };
                (updated.values[k], coordinates)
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
            modes.push((*lambda, coordinates));
        }
        modes.sort_by(|a, b| frequency_hz(a.0).total_cmp(&frequency_hz(b.0)));
        Ok(UpdatedSpectrum {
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
    ) -> crate::Result<Mat<c64>> {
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
                    return Err(Error::Solver(format!(
                        "an eigenvalue at {:.3} Hz coincides with a passive mode",
                        lambda.im / (2.0 * std::f64::consts::PI)
                    )));
                }
                out[(p, c)] = x;
            }
        }
        Ok(out)
    }
}
