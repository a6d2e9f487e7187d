//! The secular equation of a low-rank update D + Ũ W̃ᵀ of a diagonal matrix and its
//! Ehrlich–Aberth solution (the equations are in [`super::low_rank_update`]): the poles d_k,
//! their rank-one terms T_k = w̃_k ũ_kᵀ, deflation, the vectorised sums of A_i(λ), A_i'(λ) and
//! the Aberth pair sum, the iteration, and the eigenvectors y of the similar form.
//!
//! Free rigid-body modes that the update reaches (K = C = 0 and decoupled in A₀, so each is a
//! Jordan block [0 ω_s; 0 0] that cannot be diagonalised) enter S(λ) as a double pole at zero:
//! with W nonzero only at their displacement states and U only at their velocity states,
//! W_tᵀ(J − λ)⁻¹U_t = −ω_s W_t,dᵀ U_t,v / λ², so S(λ) gains P/λ², P = −ω_s Σ_t w_t,d u_t,vᵀ.
//! Of the 2m eigenvalues of m such modes 2m − 2ρ stay at zero (ρ the number of non-zero rows
//! of P: the columns of W that reach them) and 2ρ move; those are iterated as free roots, with
//! no pole of their own, from the small-λ start λ² = eig(−Q S_F(0)⁻¹ E) (P = E Q).

use faer::{c64, MatRef};
use rayon::prelude::*;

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
    /// T_k, r × r row-major per pole.
    terms: Vec<c64>,
    pub(super) deflated: Vec<bool>,
    /// The poles that take part (not deflated).
    active: Vec<usize>,
    /// The active poles and their terms as separate real and imaginary arrays (padded to a
    /// multiple of [`LANES`] with poles of zero weight), for the vectorised sums.
    packed: Packed,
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

/// An eigenvector y of the similar form and its coupling s = W̃ᵀy (+ W_dᵀ z_d of the rigid
/// modes).
#[derive(Debug, Clone)]
pub(super) struct Eigenvector {
    pub(super) y: Vec<c64>,
    pub(super) coupling: Vec<c64>,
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

/// Lanes of the vectorised secular sums.
const LANES: usize = 4;

/// Structure-of-arrays copy of the active poles: `pole_re[j] + i pole_im[j]` is pole
/// `index[j]`, `term_re[e][j]` its entry e of T_k.
struct Packed {
    index: Vec<usize>,
    pole_re: Vec<f64>,
    pole_im: Vec<f64>,
    term_re: Vec<Vec<f64>>,
    term_im: Vec<Vec<f64>>,
}

impl Packed {
    fn new(poles: &[c64], terms: &[c64], active: &[usize], rr: usize, radius: f64) -> Packed {
        let len = active.len().div_ceil(LANES) * LANES;
        // Padding poles sit far outside the spectrum and carry no weight.
        let pole = |j: usize| {
            active
                .get(j)
                .map_or(c64::new(4.0 * radius, 0.0), |&k| poles[k])
        };
        let term = |e: usize, j: usize| {
            active
                .get(j)
                .map_or(c64::new(0.0, 0.0), |&k| terms[k * rr + e])
        };
        Packed {
            index: (0..len)
                .map(|j| active.get(j).copied().unwrap_or(usize::MAX))
                .collect(),
            pole_re: (0..len).map(|j| pole(j).re).collect(),
            pole_im: (0..len).map(|j| pole(j).im).collect(),
            term_re: (0..rr)
                .map(|e| (0..len).map(|j| term(e, j).re).collect())
                .collect(),
            term_im: (0..rr)
                .map(|e| (0..len).map(|j| term(e, j).im).collect())
                .collect(),
        }
    }

    /// The current eigenvalue of each packed pole (padding: its pole), as real and imaginary
    /// arrays.
    fn roots(&self, roots: &[c64]) -> (Vec<f64>, Vec<f64>) {
        self.index
            .iter()
            .enumerate()
            .map(|(j, &k)| match roots.get(k) {
                Some(v) => (v.re, v.im),
                None => (self.pole_re[j] + 1.0, self.pole_im[j]),
            })
            .unzip()
    }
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
        let mut terms = vec![c64::new(0.0, 0.0); n * r * r];
        let mut deflated = vec![false; n];
        for k in 0..n {
            let (mut nu, mut nw) = (0.0, 0.0);
            for a in 0..r {
                nu += u_tilde[(k, a)].norm_sqr();
                nw += w_tilde[(k, a)].norm_sqr();
                for b in 0..r {
                    terms[(k * r + a) * r + b] = w_tilde[(k, a)] * u_tilde[(k, b)];
                }
            }
            deflated[k] = (nu * nw).sqrt() <= DEFLATION_TOLERANCE * radius;
        }
        let active: Vec<usize> = (0..n).filter(|&k| !deflated[k]).collect();
        let packed = Packed::new(poles, &terms, &active, r * r, radius);
        Secular {
            packed,
            poles,
            partner,
            u_tilde,
            w_tilde,
            rank: r,
            radius,
            terms,
            deflated,
            active,
            rigid,
        }
    }

    /// [`Self::sums`] with the rigid modes' term P/λ² in A_i and −2P/λ³ in A_i'.
    fn secular_matrix(
        &self,
        i: usize,
        lambda: c64,
        roots: Option<(&[f64], &[f64])>,
    ) -> (Vec<c64>, Vec<c64>, c64) {
        let (mut a, mut da, pair) = self.sums(i, lambda, roots);
        if let Some(rigid) = &self.rigid {
            let inverse_square = (lambda * lambda).inv();
            let inverse_cube = inverse_square / lambda;
            for (e, p) in rigid.p.iter().enumerate() {
                a[e] += p * inverse_square;
                da[e] -= 2.0 * p * inverse_cube;
            }
        }
        (a, da, pair)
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

    /// A_i(λ) and A_i'(λ) (r × r, row-major) and, given the current eigenvalues (packed, see
    /// [`Packed::roots`]), the Aberth pair sum Σ_{k≠i} (d_k − λ_k)/((λ_i − d_k)(λ_i − λ_k)),
    /// over the active poles, in [`LANES`] independent partial sums.
    fn sums(
        &self,
        i: usize,
        lambda: c64,
        roots: Option<(&[f64], &[f64])>,
    ) -> (Vec<c64>, Vec<c64>, c64) {
        let rr = self.rank * self.rank;
        let pk = &self.packed;
        let mut a = vec![[[0.0f64; LANES]; 2]; rr];
        let mut da = vec![[[0.0f64; LANES]; 2]; rr];
        let mut pair = [[0.0f64; LANES]; 2];
        let (lr, li) = (lambda.re, lambda.im);
        for base in (0..pk.index.len()).step_by(LANES) {
            let mut p = [[0.0f64; LANES]; 2];
            for l in 0..LANES {
                let j = base + l;
                // d_k − λ, and (with the eigenvalues) λ − λ_k: one reciprocal of their product
                // gives p = 1/(d_k − λ) and the pair term.
                let (tr, ti) = (pk.pole_re[j] - lr, pk.pole_im[j] - li);
                let skip = pk.index[j] == i;
                let (pr, pi) = match roots {
                    Some((root_re, root_im)) => {
                        let (gr, gi) = (lr - root_re[j], li - root_im[j]);
                        let (qr, qi) = (tr * gr - ti * gi, tr * gi + ti * gr);
                        let scale = 1.0 / (qr * qr + qi * qi);
                        let (ir, ii) = (qr * scale, -qi * scale);
                        let (or, oi) = (pk.pole_re[j] - root_re[j], pk.pole_im[j] - root_im[j]);
                        let degenerate = gr == 0.0 && gi == 0.0;
                        if !(skip || degenerate) {
                            pair[0][l] -= or * ir - oi * ii;
                            pair[1][l] -= or * ii + oi * ir;
                        }
                        if degenerate {
                            let scale = 1.0 / (tr * tr + ti * ti);
                            (tr * scale, -ti * scale)
                        } else {
                            (gr * ir - gi * ii, gr * ii + gi * ir)
                        }
                    }
                    None => {
                        let scale = 1.0 / (tr * tr + ti * ti);
                        (tr * scale, -ti * scale)
                    }
                };
                if !skip {
                    p[0][l] = pr;
                    p[1][l] = pi;
                }
            }
            let mut p2 = [[0.0f64; LANES]; 2];
            for l in 0..LANES {
                p2[0][l] = p[0][l] * p[0][l] - p[1][l] * p[1][l];
                p2[1][l] = 2.0 * p[0][l] * p[1][l];
            }
            for e in 0..rr {
                let (t_re, t_im) = (
                    &pk.term_re[e][base..base + LANES],
                    &pk.term_im[e][base..base + LANES],
                );
                for l in 0..LANES {
                    a[e][0][l] += t_re[l] * p[0][l] - t_im[l] * p[1][l];
                    a[e][1][l] += t_re[l] * p[1][l] + t_im[l] * p[0][l];
                    da[e][0][l] += t_re[l] * p2[0][l] - t_im[l] * p2[1][l];
                    da[e][1][l] += t_re[l] * p2[1][l] + t_im[l] * p2[0][l];
                }
            }
        }
        let total =
            |lanes: &[[f64; LANES]; 2]| c64::new(lanes[0].iter().sum(), lanes[1].iter().sum());
        let mut a: Vec<c64> = a.iter().map(total).collect();
        for d in 0..self.rank {
            a[d * self.rank + d] += c64::new(1.0, 0.0);
        }
        (a, da.iter().map(total).collect(), total(&pair))
    }

    /// The Aberth correction of eigenvalue i at λ, with the current free roots `free`.
    fn correction(
        &self,
        i: usize,
        lambda: c64,
        roots: (&[f64], &[f64]),
        free: &[c64],
    ) -> Option<Step> {
        let r = self.rank;
        let (a, da, pair) = self.secular_matrix(i, lambda, Some(roots));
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
    fn free_correction(
        &self,
        own: usize,
        lambda: c64,
        roots: (&[f64], &[f64]),
        free: &[c64],
    ) -> Option<Step> {
        let r = self.rank;
        let (a, da, pair) = self.secular_matrix(usize::MAX, lambda, Some(roots));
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
        let (s0, _, _) = self.sums(usize::MAX, c64::new(0.0, 0.0), None);
        let s0_inv = small_inverse(&s0, r).ok_or_else(singular)?;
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
                let first_order: c64 = (0..r).map(|a| self.terms[(k * r + a) * r + a]).sum();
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
            let packed = self.packed.roots(&roots);
            let sums = (packed.0.as_slice(), packed.1.as_slice());
            let steps: Vec<(usize, Option<Step>)> = pending
                .par_iter()
                .map(|&i| {
                    let step = if i < n {
                        self.correction(i, roots[i], sums, &free)
                    } else {
                        self.free_correction(i - n, free[i - n], sums, &free)
                    };
                    (i, step)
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

    /// Eigenvector y of D + ŨW̃ᵀ for eigenvalue i at λ, and its coupling s = W̃ᵀy (plus the
    /// rigid modes' W_dᵀ z_d): y_i = 1 and, with s = A_i(λ)⁻¹ w̃_i, y_k = −ũ_kᵀs/(d_k − λ)
    /// (zero on deflated poles). The rigid modes' displacement coordinates are u_t,vᵀs/λ².
    /// `inverse` is A_i(λ)⁻¹ when the iteration kept it.
    pub(super) fn eigenvector(
        &self,
        i: usize,
        lambda: c64,
        inverse: Option<&[c64]>,
    ) -> Eigenvector {
        let (n, r) = (self.poles.len(), self.rank);
        let mut y = vec![c64::new(0.0, 0.0); n];
        y[i] = c64::new(1.0, 0.0);
        let wi: Vec<c64> = (0..r).map(|b| self.w_tilde[(i, b)]).collect();
        if self.deflated[i] {
            return Eigenvector { y, coupling: wi };
        }
        let computed;
        let a_inv = match inverse {
            Some(inverse) => inverse,
            None => {
                let (a, _, _) = self.secular_matrix(i, lambda, None);
                let Some(a_inv) = small_inverse(&a, r) else {
                    return Eigenvector { y, coupling: wi };
                };
                computed = a_inv;
                &computed
            }
        };
        let s = small_matvec(a_inv, &wi, r);
        for &k in &self.active {
            if k != i {
                let mut us = c64::new(0.0, 0.0);
                for (b, sb) in s.iter().enumerate() {
                    us += self.u_tilde[(k, b)] * sb;
                }
                y[k] = -us / (self.poles[k] - lambda);
            }
        }
        Eigenvector { y, coupling: s }
    }

    /// ‖(D − λ)y + Ũ s_y‖ / ‖y‖ with s_y = W̃ᵀy − P s/λ² the coupling of y and of the rigid
    /// coordinates that s gives; with rigid modes plus the bound ‖U_v‖ ‖s_y − s‖ / ‖y‖ on
    /// their rows' residual U_v(s_y − s).
    pub(super) fn residual(&self, vector: &Eigenvector, lambda: c64) -> f64 {
        let (y, s) = (vector.y.as_slice(), vector.coupling.as_slice());
        let r = self.rank;
        let mut wy: Vec<c64> = (0..r)
            .map(|a| (0..y.len()).map(|k| self.w_tilde[(k, a)] * y[k]).sum())
            .collect();
        let mut mismatch = 0.0;
        if let Some(rigid) = &self.rigid {
            let ps = small_matvec(&rigid.p, s, r);
            let inverse_square = (lambda * lambda).inv();
            for a in 0..r {
                wy[a] -= ps[a] * inverse_square;
                mismatch += (wy[a] - s[a]).norm_sqr();
            }
        }
        let residual: f64 = (0..y.len())
            .map(|k| {
                let mut uw = c64::new(0.0, 0.0);
                for (b, wb) in wy.iter().enumerate() {
                    uw += self.u_tilde[(k, b)] * wb;
                }
                ((self.poles[k] - lambda) * y[k] + uw).norm_sqr()
            })
            .sum();
        let norm = y
            .iter()
            .map(|v| v.norm_sqr())
            .sum::<f64>()
            .max(f64::MIN_POSITIVE)
            .sqrt();
        let rigid_rows = self.rigid.as_ref().map_or(0.0, |r| r.u_velocity_norm) * mismatch.sqrt();
        (residual.sqrt() + rigid_rows) / norm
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
