//! The secular matrices A_i(λ) = I_r + Σ_{k≠i} T_k/(d_k − λ), their derivatives
//! A_i'(λ) = Σ_{k≠i} T_k/(d_k − λ)² and the Aberth pair sums of a block of eigenvalues, as one
//! real matrix product.
//!
//! A real A₀ with real U and W gives the two poles of a conjugate pair conjugate terms,
//! T_k̄ = conj(T_k) (their rows of V⁻¹ and of V are conjugate), so the pair adds
//!
//! ```text
//! T p + conj(T) q = Re T · (p + q) + Im T · i(p − q),   p = 1/(d_k − λ),  q = 1/(conj(d_k) − λ),
//! ```
//!
//! and a real pole Re T · p + Im T · ip (q = 0). With the G groups (pairs and real poles) in
//! the real 2G × r² matrix R (rows g: Re T_g, rows G + g: Im T_g) and an eigenvalue's complex
//! coefficients c (2G of them: p + q, then i(p − q)), vec(A − I) = Rᵀc and vec(A') = Rᵀc'
//! (c' from p², q²). For b eigenvalues at once one real product [Re c, Im c, Re c', Im c']ᵀ R
//! (4b × 2G times 2G × r²) gives all of them: half the multiply-adds of summing each pole's
//! complex term, in the blocked kernel of a matrix product. The coefficients are formed by the
//! SIMD loop of [`super::coefficients`].

use faer::linalg::matmul::matmul;
use faer::{c64, Accum, Mat, MatRef, Par};
use pulp::Arch;

use super::coefficients::Kernel;

/// The groups are padded to a multiple of this (the widest SIMD vector of f64).
const LANES: usize = 8;

/// Eigenvalues whose sums are formed by one product.
pub(super) const BLOCK: usize = 12;

/// No pole is taken out of the sums (a free root, or S(λ) itself).
pub(super) const NO_POLE: usize = usize::MAX;

/// The active poles grouped as conjugate pairs and real poles, with their terms as the rows
/// of a real matrix.
pub(super) struct GroupedTerms {
    /// The first pole of each group and its partner (the same pole for a real one).
    first: Vec<usize>,
    second: Vec<usize>,
    /// Each pole's group (`NO_POLE` when not active).
    group_of: Vec<usize>,
    /// The group count padded to a multiple of [`LANES`], and the padding groups' pole.
    padded: usize,
    padding: c64,
    /// Each group's index, and 1 where its second member is dropped (real poles, padding).
    index: Vec<f64>,
    second_dropped: Vec<f64>,
    /// The SIMD instruction set of this processor.
    arch: Arch,
    /// The groups' poles, real and imaginary parts.
    poles: GroupValues,
    /// R (2G × r², G padded): row g is Re T_k of group g's first pole, row G + g its Im T_k;
    /// entry a r + b of T_k = w̃_k,a ũ_k,b.
    terms: Mat<f64>,
    rank: usize,
}

/// One complex value per group member, as arrays of real and imaginary parts.
pub(super) struct GroupValues {
    first_re: Vec<f64>,
    first_im: Vec<f64>,
    second_re: Vec<f64>,
    second_im: Vec<f64>,
}

/// A_i(λ) (identity included) and A_i'(λ), r × r row-major, and the Aberth pair sum
/// Σ_{k≠i} (d_k − λ_k)/((λ − d_k)(λ − λ_k)) (zero without the eigenvalues).
pub(super) struct Sums {
    pub(super) a: Vec<c64>,
    pub(super) da: Vec<c64>,
    pub(super) pair: c64,
}

impl GroupedTerms {
    /// Groups the `active` poles by their `partner`s (a pair is active as a whole).
    pub(super) fn new(
        poles: &[c64],
        partner: &[usize],
        active: &[usize],
        u_tilde: MatRef<'_, c64>,
        w_tilde: MatRef<'_, c64>,
        radius: f64,
    ) -> GroupedTerms {
        let r = u_tilde.ncols();
        // Pairs first, then real poles.
        let (pairs, reals): (Vec<usize>, Vec<usize>) = active
            .iter()
            .copied()
            .filter(|&k| partner[k] >= k)
            .partition(|&k| partner[k] != k);
        let pair_count = pairs.len();
        let first: Vec<usize> = pairs.into_iter().chain(reals).collect();
        let padded = first.len().div_ceil(LANES) * LANES;
        let second: Vec<usize> = first.iter().map(|&k| partner[k]).collect();
        let mut group_of = vec![NO_POLE; poles.len()];
        for (g, (&k, &l)) in first.iter().zip(&second).enumerate() {
            group_of[k] = g;
            group_of[l] = g;
        }
        // Padding groups: a real pole far outside the spectrum with no term.
        let terms = Mat::from_fn(2 * padded, r * r, |c, e| match first.get(c % padded) {
            Some(&k) => {
                let t = w_tilde[(k, e / r)] * u_tilde[(k, e % r)];
                if c < padded {
                    t.re
                } else {
                    t.im
                }
            }
            None => 0.0,
        });
        let padding = c64::new(4.0 * radius + 1.0, 0.0);
        GroupedTerms {
            poles: GroupValues::gather(&first, &second, poles, padded, padding),
            first,
            second,
            group_of,
            padded,
            padding,
            index: (0..padded).map(|g| g as f64).collect(),
            second_dropped: (0..padded)
                .map(|g| if g < pair_count { 0.0 } else { 1.0 })
                .collect(),
            arch: Arch::new(),
            terms,
            rank: r,
        }
    }

    /// The current eigenvalues of the groups' poles, for [`Self::sums`] (a padding group's
    /// is its pole: no pair term).
    pub(super) fn roots(&self, roots: &[c64]) -> GroupValues {
        GroupValues::gather(&self.first, &self.second, roots, self.padded, self.padding)
    }

    /// The sums for each (i, λ) of `requests` (i = [`NO_POLE`] takes no pole out), with the
    /// pair sums when the current eigenvalues are given (`roots`, from [`Self::roots`]).
    pub(super) fn sums(&self, requests: &[(usize, c64)], roots: Option<&GroupValues>) -> Vec<Sums> {
        let (count, rr) = (self.padded, self.rank * self.rank);
        // Without active poles (only free rigid modes move) A = I, A' = 0, no pair terms.
        let mut pairs = vec![c64::new(0.0, 0.0); requests.len()];
        let mut products = Mat::<f64>::zeros(4 * requests.len(), rr);
        if count > 0 {
            let mut coefficients = vec![0.0; 8 * count * requests.len()];
            for ((&(i, lambda), block), pair) in requests
                .iter()
                .zip(coefficients.chunks_exact_mut(8 * count))
                .zip(&mut pairs)
            {
                let own = self.group_of.get(i).copied().unwrap_or(NO_POLE);
                let own_first = own != NO_POLE && self.first[own] == i;
                *pair = match roots {
                    Some(roots) => self.coefficients::<true>(lambda, own, own_first, roots, block),
                    None => self.coefficients::<false>(lambda, own, own_first, &self.poles, block),
                };
            }
            let coefficients =
                MatRef::from_column_major_slice(&coefficients, 2 * count, 4 * requests.len());
            matmul(
                products.as_mut(),
                Accum::Replace,
                coefficients.transpose(),
                self.terms.as_ref(),
                1.0,
                Par::Seq,
            );
        }
        pairs
            .into_iter()
            .enumerate()
            .map(|(j, pair)| {
                let entry = |e: usize, part: usize| {
                    c64::new(products[(4 * j + part, e)], products[(4 * j + part + 1, e)])
                };
                let mut a: Vec<c64> = (0..rr).map(|e| entry(e, 0)).collect();
                for d in 0..self.rank {
                    a[d * self.rank + d] += c64::new(1.0, 0.0);
                }
                Sums {
                    a,
                    da: (0..rr).map(|e| entry(e, 2)).collect(),
                    pair,
                }
            })
            .collect()
    }

    /// One eigenvalue's coefficients into `block` (Re c, Im c, Re c', Im c', 2G each) and its
    /// pair sum; group `own` (its first pole if `own_first`) is the pole taken out.
    fn coefficients<const WITH_ROOTS: bool>(
        &self,
        lambda: c64,
        own: usize,
        own_first: bool,
        roots: &GroupValues,
        block: &mut [f64],
    ) -> c64 {
        let own = if own < self.padded { own as f64 } else { -1.0 };
        let (re, im) = self.arch.dispatch(Kernel::<WITH_ROOTS> {
            poles: self.poles.runs(),
            roots: roots.runs(),
            index: &self.index,
            second_dropped: &self.second_dropped,
            lambda: (lambda.re, lambda.im),
            own_first: if own_first { own } else { -1.0 },
            own_second: if own_first { -1.0 } else { own },
            block,
        });
        c64::new(re, im)
    }
}

impl GroupValues {
    /// Re and Im of the first members, then of the second.
    fn runs(&self) -> [&[f64]; 4] {
        [
            &self.first_re,
            &self.first_im,
            &self.second_re,
            &self.second_im,
        ]
    }

    /// The values of the groups' `first` and `second` poles, `padding` up to `padded` groups.
    fn gather(
        first: &[usize],
        second: &[usize],
        values: &[c64],
        padded: usize,
        padding: c64,
    ) -> GroupValues {
        let run = |members: &[usize], part: fn(c64) -> f64| -> Vec<f64> {
            (0..padded)
                .map(|g| part(members.get(g).map_or(padding, |&k| values[k])))
                .collect()
        };
        GroupValues {
            first_re: run(first, |v| v.re),
            first_im: run(first, |v| v.im),
            second_re: run(second, |v| v.re),
            second_im: run(second, |v| v.im),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Six poles: two conjugate pairs (Im > 0 first) and two real ones, with conjugate rows
    /// of Ũ and W̃ for the pairs and real rows for the real poles (rank 3).
    fn problem() -> (Vec<c64>, Vec<usize>, Mat<c64>, Mat<c64>) {
        let poles = vec![
            c64::new(-1.0, 30.0),
            c64::new(-1.0, -30.0),
            c64::new(-4.0, 0.0),
            c64::new(-0.5, 12.0),
            c64::new(-0.5, -12.0),
            c64::new(-9.0, 0.0),
        ];
        let partner = vec![1, 0, 2, 4, 3, 5];
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut row = |k: usize| -> Vec<c64> {
            (0..3)
                .map(|_| match poles[k].im {
                    0.0 => c64::new(next(), 0.0),
                    _ => c64::new(next(), next()),
                })
                .collect()
        };
        let rows: Vec<(Vec<c64>, Vec<c64>)> = (0..6).map(|k| (row(k), row(k))).collect();
        let member = |k: usize, which: usize| -> Vec<c64> {
            let first = partner[k].min(k);
            let values = if which == 0 {
                &rows[first].0
            } else {
                &rows[first].1
            };
            values
                .iter()
                .map(|v| if first == k { *v } else { v.conj() })
                .collect()
        };
        let u = Mat::from_fn(6, 3, |k, a| member(k, 0)[a]);
        let w = Mat::from_fn(6, 3, |k, a| member(k, 1)[a]);
        (poles, partner, u, w)
    }

    /// A_i, A_i' and the pair sum summed pole by pole.
    fn direct(
        poles: &[c64],
        u: MatRef<'_, c64>,
        w: MatRef<'_, c64>,
        i: usize,
        lambda: c64,
        roots: Option<&[c64]>,
    ) -> Sums {
        let r = u.ncols();
        let mut sums = Sums {
            a: (0..r * r)
                .map(|e| c64::new(if e / r == e % r { 1.0 } else { 0.0 }, 0.0))
                .collect(),
            da: vec![c64::new(0.0, 0.0); r * r],
            pair: c64::new(0.0, 0.0),
        };
        for (k, &d) in poles.iter().enumerate().filter(|&(k, _)| k != i) {
            let p = (d - lambda).inv();
            for e in 0..r * r {
                let t = w[(k, e / r)] * u[(k, e % r)];
                sums.a[e] += t * p;
                sums.da[e] += t * p * p;
            }
            if let Some(roots) = roots {
                sums.pair += (d - roots[k]) / ((lambda - d) * (lambda - roots[k]));
            }
        }
        sums
    }

    #[test]
    fn grouped_sums_equal_the_direct_sums_with_and_without_simd() {
        let (poles, partner, u, w) = problem();
        let active: Vec<usize> = (0..poles.len()).collect();
        let grouped = GroupedTerms::new(&poles, &partner, &active, u.as_ref(), w.as_ref(), 30.0);
        let roots: Vec<c64> = poles
            .iter()
            .map(|d| {
                d + c64::new(
                    0.3,
                    if d.im == 0.0 {
                        0.0
                    } else {
                        0.2 * d.im.signum()
                    },
                )
            })
            .collect();
        let current = grouped.roots(&roots);
        let lambda = c64::new(-0.7, 11.0);
        // Taken out: the first member of a pair, the second, a real pole, none.
        let requests: Vec<(usize, c64)> = [3, 1, 5, NO_POLE].iter().map(|&i| (i, lambda)).collect();
        let scalar = GroupedTerms {
            arch: Arch::Scalar,
            ..GroupedTerms::new(&poles, &partner, &active, u.as_ref(), w.as_ref(), 30.0)
        };
        for with_roots in [false, true] {
            let given = with_roots.then_some(&current);
            let sums = grouped.sums(&requests, given);
            let scalar_sums = scalar.sums(&requests, given);
            for (j, &(i, lambda)) in requests.iter().enumerate() {
                let expected = direct(
                    &poles,
                    u.as_ref(),
                    w.as_ref(),
                    i,
                    lambda,
                    with_roots.then_some(&roots),
                );
                let close = |x: &[c64], y: &[c64]| {
                    x.iter()
                        .zip(y)
                        .all(|(a, b)| (a - b).norm() <= 1e-13 * (1.0 + b.norm()))
                };
                assert!(close(&sums[j].a, &expected.a), "A, taken out {i}");
                assert!(close(&sums[j].da, &expected.da), "A', taken out {i}");
                assert!(
                    close(&[sums[j].pair], &[expected.pair]),
                    "pair sum, taken out {i}"
                );
                // Each coefficient rounds as in scalar code; the pair sum adds its lanes in
                // another order.
                assert_eq!(sums[j].a, scalar_sums[j].a, "SIMD and scalar differ");
                assert_eq!(sums[j].da, scalar_sums[j].da);
                assert!(close(&[sums[j].pair], &[scalar_sums[j].pair]));
            }
        }
    }
}
