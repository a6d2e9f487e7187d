//! The secular equation of a low-rank update D + Ũ W̃ᵀ of a diagonal matrix and its
//! Ehrlich–Aberth solution (the equations are in [`super::low_rank_update`]): the poles d_k,
//! their rank-one terms T_k = w̃_k ũ_kᵀ, deflation, the iteration (its sums of A_i(λ), A_i'(λ)
//! and the Aberth pair sum in [`sums`]), and the eigenvectors y of the similar form
//! ([`vectors`]).
//!
//! Free rigid-body modes that the update reaches (K = C = 0 and decoupled in A₀, so each is a
//! Jordan block [0 ω_s; 0 0] that cannot be diagonalised) enter S(λ) as a double pole at zero:
//! with W nonzero only at their displacement states and U only at their velocity states,
//! W_tᵀ(J − λ)⁻¹U_t = −ω_s W_t,dᵀ U_t,v / λ², so S(λ) gains P/λ², P = −ω_s Σ_t w_t,d u_t,vᵀ.
//! Of the 2m eigenvalues of m such modes 2m − 2ρ stay at zero (ρ the number of non-zero rows
//! of P: the columns of W that reach them) and 2ρ move; those are iterated as free roots, with
//! no pole of their own, from the small-λ start λ² = eig(−Q S_F(0)⁻¹ E) (P = E Q).

mod coefficients;
mod sums;
mod vectors;

use faer::{c64, MatRef};
use rayon::prelude::*;

use self::sums::{GroupValues, GroupedTerms, Sums, BLOCK, NO_POLE};
pub(super) use self::vectors::VectorRequest;
use super::EigenError;

/// Relative coupling ‖ũ_k‖‖w̃_k‖ / max|d| below which a pole is an eigenvalue unchanged.
const DEFLATION_TOLERANCE: f64 = 4.0 * f64::EPSILON;
/// An eigenvalue has converged when its Aberth correction is below this times |λ| + max|d|·ε
/// (the iteration converges cubically, so the eigenvalue is then far more accurate than this).
const CONVERGENCE_TOLERANCE: f64 = 1e-11;
/// Aberth sweeps before the update gives up.
const MAX_SWEEPS: usize = 80;

/// The secular problem D + ŨW̃ᵀ: poles, their rank-one terms T_k = w̃_k ũ_kᵀ and which poles
/// are deflated.
pub(super) struct Secular<'a> {
    poles: &'a [c64],
    partner: &'a [usize],
    u_tilde: MatRef<'a, c64>,
    w_tilde: MatRef<'a, c64>,
    rank: usize,
    /// max|d_k|, the scale of the tolerances.
    radius: f64,
    pub(super) deflated: Vec<bool>,
    /// The poles that take part (not deflated).
    active: Vec<usize>,
    /// The active poles' terms, grouped in conjugate pairs, for the sums.
    terms: GroupedTerms,
    /// The rigid modes' double pole at zero, when the update reaches any.
    rigid: Option<RigidPole>,
}

/// The term P/λ² of free rigid-body modes in S(λ) (see the module documentation).
#[derive(Debug, Clone)]
pub(super) struct RigidPole {
    /// P, r × r row-major.
    pub(super) p: Vec<c64>,
    /// The rows of P that are not zero (ρ of them).
    pub(super) rows: Vec<usize>,
    /// ‖U_v‖_F: the rigid modes' rows of U (velocity states).
    pub(super) u_velocity_norm: f64,
}

/// The roots of a secular problem: one per pole (in their order), then the free roots of the
/// rigid modes.
pub(super) struct Roots {
    pub(super) values: Vec<c64>,
    pub(super) free: Vec<c64>,
    /// A_i(λ_i)⁻¹ of each converged root that was iterated (r × r row-major), for its
    /// eigenvector.
    pub(super) inverses: Vec<Option<Vec<c64>>>,
    pub(super) sweeps: usize,
}

/// One Aberth correction and the A(λ)⁻¹ it was formed with.
struct Step {
    size: c64,
    inverse: Vec<c64>,
}

impl<'a> Secular<'a> {
    pub(super) fn new(
        poles: &'a [c64],
        partner: &'a [usize],
        u_tilde: MatRef<'a, c64>,
        w_tilde: MatRef<'a, c64>,
        radius: f64,
        rigid: Option<RigidPole>,
    ) -> Secular<'a> {
        let (n, r) = (poles.len(), u_tilde.ncols());
        let coupling = |k: usize| {
            let norm = |m: MatRef<'_, c64>| (0..r).map(|a| m[(k, a)].norm_sqr()).sum::<f64>();
            (norm(u_tilde) * norm(w_tilde)).sqrt()
        };
        // A pair is deflated as a whole (its members' couplings are equal).
        let deflated: Vec<bool> = (0..n)
            .map(|k| coupling(k.min(partner[k])) <= DEFLATION_TOLERANCE * radius)
            .collect();
        let active: Vec<usize> = (0..n).filter(|&k| !deflated[k]).collect();
        Secular {
            terms: GroupedTerms::new(poles, partner, &active, u_tilde, w_tilde, radius),
            poles,
            partner,
            u_tilde,
            w_tilde,
            rank: r,
            radius,
            deflated,
            active,
            rigid,
        }
    }

    /// The sums of each (i, λ) of `requests` ([`GroupedTerms::sums`]) with the rigid modes'
    /// term P/λ² in A_i and −2P/λ³ in A_i'.
    fn secular_matrices(
        &self,
        requests: &[(usize, c64)],
        roots: Option<&GroupValues>,
    ) -> Vec<Sums> {
        let mut sums = self.terms.sums(requests, roots);
        if let Some(rigid) = &self.rigid {
            for (sum, &(_, lambda)) in sums.iter_mut().zip(requests) {
                let inverse_square = (lambda * lambda).inv();
                let inverse_cube = inverse_square / lambda;
                for (e, p) in rigid.p.iter().enumerate() {
                    sum.a[e] += p * inverse_square;
                    sum.da[e] -= 2.0 * p * inverse_cube;
                }
            }
        }
        sums
    }

    /// The Aberth pair terms of the rigid modes' roots for eigenvalue λ (index `own` among
    /// the free roots, if it is one): their 2m poles at zero, 2m − 2ρ roots at zero and the
    /// free roots ν_j give 2ρ/λ − Σ_{j≠own} 1/(λ − ν_j).
    fn rigid_pair_terms(&self, lambda: c64, free: &[c64], own: Option<usize>) -> c64 {
        let Some(rigid) = &self.rigid else {
            return c64::new(0.0, 0.0);
        };
        let mut sum = c64::new(2.0 * rigid.rows.len() as f64, 0.0) / lambda;
        for (j, nu) in free.iter().enumerate() {
            if Some(j) != own {
                sum -= (lambda - nu).inv();
            }
        }
        sum
    }

    /// The Aberth correction of eigenvalue i at λ from its sums, with the current free roots
    /// `free`.
    fn correction(&self, i: usize, lambda: c64, sums: Sums, free: &[c64]) -> Option<Step> {
        let r = self.rank;
        let Sums { a, da, pair } = sums;
        let a_inv = small_inverse(&a, r)?;
        let ui: Vec<c64> = (0..r).map(|b| self.u_tilde[(i, b)]).collect();
        let wi: Vec<c64> = (0..r).map(|b| self.w_tilde[(i, b)]).collect();
        let x = small_matvec(&a_inv, &wi, r);
        let yt = small_vecmat(&ui, &a_inv, r);
        let q = self.poles[i] - lambda + dot(&ui, &x);
        let dq = c64::new(-1.0, 0.0) - dot(&yt, &small_matvec(&da, &x, r));
        let trace = trace_of_product(&a_inv, &da, r);
        if q == c64::new(0.0, 0.0) {
            return Some(Step {
                size: c64::new(0.0, 0.0),
                inverse: a_inv,
            });
        }
        let denominator = trace + dq / q + pair + self.rigid_pair_terms(lambda, free, None);
        let size = denominator.inv();
        size.is_finite().then_some(Step {
            size,
            inverse: a_inv,
        })
    }

    /// The Aberth correction of free root `own` at λ: no pole is taken out of S.
    fn free_correction(&self, own: usize, lambda: c64, sums: Sums, free: &[c64]) -> Option<Step> {
        let r = self.rank;
        let Sums { a, da, pair } = sums;
        let a_inv = small_inverse(&a, r)?;
        let trace = trace_of_product(&a_inv, &da, r);
        let size = (trace + pair + self.rigid_pair_terms(lambda, free, Some(own))).inv();
        size.is_finite().then_some(Step {
            size,
            inverse: a_inv,
        })
    }

    /// Start values of the free roots: for small λ, det(λ² S_F(0) + P) = 0 gives λ² = μ for
    /// the non-zero eigenvalues μ of −S_F(0)⁻¹P, those of the ρ × ρ matrix −Q S_F(0)⁻¹E
    /// (P = E Q, E the columns of the identity at the non-zero rows); λ = ±√μ.
    fn free_starts(&self) -> Result<Vec<c64>, EigenError> {
        let Some(rigid) = &self.rigid else {
            return Ok(Vec::new());
        };
        let r = self.rank;
        let singular = || EigenError::NotConverged {
            detail: "the rigid-body modes' secular start is singular".into(),
        };
        let s0 = &self.terms.sums(&[(NO_POLE, c64::new(0.0, 0.0))], None)[0].a;
        let s0_inv = small_inverse(s0, r).ok_or_else(singular)?;
        let rows = &rigid.rows;
        let g = |a: usize, b: usize| -> c64 {
            -(0..r)
                .map(|c| rigid.p[rows[a] * r + c] * s0_inv[c * r + rows[b]])
                .sum::<c64>()
        };
        let mu = match rows.len() {
            1 => vec![g(0, 0)],
            2 => {
                let (trace, det) = (g(0, 0) + g(1, 1), g(0, 0) * g(1, 1) - g(0, 1) * g(1, 0));
                let root = (trace * trace - 4.0 * det).sqrt();
                vec![0.5 * (trace + root), 0.5 * (trace - root)]
            }
            rho => {
                return Err(EigenError::Input(format!(
                    "{rho} update columns reach the rigid-body modes (at most 2 supported)"
                )))
            }
        };
        if mu
            .iter()
            .any(|m| *m == c64::new(0.0, 0.0) || !m.is_finite())
        {
            return Err(singular());
        }
        Ok(mu
            .iter()
            .flat_map(|m| {
                let root = m.sqrt();
                [root, -root]
            })
            .collect())
    }

    /// All eigenvalues (paired with the poles) and the number of sweeps: first with the
    /// members of each complex pair tied as conjugates (half the work), and when that does
    /// not converge (a pair splitting into two real eigenvalues) with every eigenvalue free.
    pub(super) fn roots(&self) -> Result<Roots, EigenError> {
        self.aberth(true).or_else(|_| self.aberth(false))
    }

    /// The Aberth iteration; `tied`: iterate only one member of each conjugate pair (the free
    /// roots of rigid modes are always iterated one by one).
    fn aberth(&self, tied: bool) -> Result<Roots, EigenError> {
        let (n, radius) = (self.poles.len(), self.radius);
        let r = self.rank;
        // Start at the first-order shifts; a real pole starts a little off the real axis
        // (alternating sides) so that two real eigenvalues can meet and leave it as a pair.
        let mut roots: Vec<c64> = (0..n)
            .map(|k| {
                if self.deflated[k] {
                    return self.poles[k];
                }
                let first_order: c64 = (0..r)
                    .map(|a| self.w_tilde[(k, a)] * self.u_tilde[(k, a)])
                    .sum();
                let mut start = self.poles[k] + first_order;
                if self.partner[k] == k {
                    let side = if k % 2 == 0 { 1.0 } else { -1.0 };
                    start.im += side * 1e-8 * radius;
                }
                start
            })
            .collect();
        let mut free = self.free_starts()?;
        let mut inverses = vec![None; n];
        // Pending roots: indices below n are the poles', n + j the free root j.
        let mut pending: Vec<usize> = self
            .active
            .iter()
            .copied()
            .filter(|&k| !tied || self.partner[k] >= k)
            .chain((0..free.len()).map(|j| n + j))
            .collect();
        for sweep in 1..=MAX_SWEEPS {
            let current = self.terms.roots(&roots);
            let steps: Vec<(usize, Option<Step>)> = pending
                .par_chunks(BLOCK)
                .flat_map_iter(|block| {
                    let requests: Vec<(usize, c64)> = block
                        .iter()
                        .map(|&i| {
                            if i < n {
                                (i, roots[i])
                            } else {
                                (NO_POLE, free[i - n])
                            }
                        })
                        .collect();
                    let sums = self.secular_matrices(&requests, Some(&current));
                    block
                        .iter()
                        .zip(sums)
                        .map(|(&i, sums)| {
                            let step = if i < n {
                                self.correction(i, roots[i], sums, &free)
                            } else {
                                self.free_correction(i - n, free[i - n], sums, &free)
                            };
                            (i, step)
                        })
                        .collect::<Vec<_>>()
                })
                .collect();
            let mut still = Vec::new();
            for (i, step) in steps {
                let current = if i < n { roots[i] } else { free[i - n] };
                let Step { size, inverse } = step.ok_or_else(|| EigenError::NotConverged {
                    detail: format!(
                        "the secular equation is singular at λ = {:.6e} {:+.6e}i",
                        current.re, current.im
                    ),
                })?;
                // The free roots sit at the rigid modes' zero, a near-double root known only to
                // about √ε of the scale: they converge in absolute terms.
                let scale = if i < n {
                    current.norm() + f64::EPSILON * radius
                } else {
                    radius
                };
                if size.norm() <= CONVERGENCE_TOLERANCE * scale {
                    // Converged: the eigenvalue stays where A_i(λ)⁻¹ was formed (the step is
                    // below the tolerance), so its eigenvector can use that inverse.
                    if i < n {
                        inverses[i] = Some(inverse);
                    }
                    continue;
                }
                still.push(i);
                let value = current - size;
                if i < n {
                    roots[i] = value;
                    if tied && self.partner[i] != i {
                        roots[self.partner[i]] = value.conj();
                    }
                } else {
                    free[i - n] = value;
                }
            }
            if still.is_empty() {
                return Ok(Roots {
                    values: roots,
                    free,
                    inverses,
                    sweeps: sweep,
                });
            }
            pending = still;
        }
        Err(EigenError::NotConverged {
            detail: format!(
                "the secular (Aberth) iteration left {} eigenvalues unconverged after {MAX_SWEEPS} sweeps",
                pending.len()
            ),
        })
    }
}

/// tr(A B) for row-major r × r A and B.
fn trace_of_product(a: &[c64], b: &[c64], r: usize) -> c64 {
    (0..r)
        .map(|x| (0..r).map(|y| a[x * r + y] * b[y * r + x]).sum::<c64>())
        .sum()
}

fn dot(a: &[c64], b: &[c64]) -> c64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// M x for a row-major r × r M.
fn small_matvec(m: &[c64], x: &[c64], r: usize) -> Vec<c64> {
    (0..r).map(|a| dot(&m[a * r..(a + 1) * r], x)).collect()
}

/// xᵀ M for a row-major r × r M.
fn small_vecmat(x: &[c64], m: &[c64], r: usize) -> Vec<c64> {
    (0..r)
        .map(|b| (0..r).map(|a| x[a] * m[a * r + b]).sum())
        .collect()
}

/// Inverse of a small row-major r × r matrix (Gauss–Jordan with partial pivoting); None when
/// singular.
fn small_inverse(m: &[c64], r: usize) -> Option<Vec<c64>> {
    let mut a = m.to_vec();
    let mut inv = vec![c64::new(0.0, 0.0); r * r];
    for d in 0..r {
        inv[d * r + d] = c64::new(1.0, 0.0);
    }
    for col in 0..r {
        let pivot =
            (col..r).max_by(|&x, &y| a[x * r + col].norm().total_cmp(&a[y * r + col].norm()))?;
        if a[pivot * r + col].norm() == 0.0 {
            return None;
        }
        for j in 0..r {
            a.swap(col * r + j, pivot * r + j);
            inv.swap(col * r + j, pivot * r + j);
        }
        let scale = a[col * r + col].inv();
        for j in 0..r {
            a[col * r + j] *= scale;
            inv[col * r + j] *= scale;
        }
        for row in 0..r {
            if row != col {
                let factor = a[row * r + col];
                for j in 0..r {
                    let (aj, ij) = (a[col * r + j], inv[col * r + j]);
                    a[row * r + j] -= factor * aj;
                    inv[row * r + j] -= factor * ij;
                }
            }
        }
    }
    Some(inv)
}
