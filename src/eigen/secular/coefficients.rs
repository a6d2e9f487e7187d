//! The coefficients of one eigenvalue's secular sums (see [`super::sums`]): for every group
//! p = 1/(d_k − λ) and q = 1/(conj(d_k) − λ) (q = 0 for a real pole, either zero for the pole
//! taken out), as Re and Im of p + q, i(p − q), p² + q², i(p² − q²), and the Aberth pair sum
//! −Σ (d_k − λ_k)/((d_k − λ)(λ − λ_k)). One reciprocal of (d_k − λ)(λ − λ_k) gives both p
//! and the pair term; where λ = λ_k (or without the eigenvalues) p = 1/(d_k − λ) and there is
//! no pair term.
//!
//! Written with [`pulp`]'s SIMD vectors and dispatched at run time (AVX2 where the processor
//! has it, scalar otherwise). Plain multiplies and adds, no fused ones: each coefficient
//! rounds as in scalar code; only the pair sum adds its lanes in another order. The groups
//! are padded to a multiple of the widest vector.

use pulp::{Simd, WithSimd};

/// The inputs of one eigenvalue's coefficients.
pub(super) struct Kernel<'a, const WITH_ROOTS: bool> {
    /// The groups' first and second poles (re, im of each).
    pub(super) poles: [&'a [f64]; 4],
    /// Their current eigenvalues, laid out as `poles` (not read without roots).
    pub(super) roots: [&'a [f64]; 4],
    /// Each group's index, and 1 where its second member is dropped (real poles, padding).
    pub(super) index: &'a [f64],
    pub(super) second_dropped: &'a [f64],
    /// λ (re, im).
    pub(super) lambda: (f64, f64),
    /// The group whose first, and whose second, pole is taken out (−1 for none).
    pub(super) own_first: f64,
    pub(super) own_second: f64,
    /// The eight runs of coefficients, one after the other, each as long as the groups.
    pub(super) block: &'a mut [f64],
}

/// A complex SIMD value as (re, im) vectors.
type Complex<S> = (<S as Simd>::f64s, <S as Simd>::f64s);

impl<const WITH_ROOTS: bool> WithSimd for Kernel<'_, WITH_ROOTS> {
    /// The pair sum (re, im).
    type Output = (f64, f64);

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> (f64, f64) {
        let [first_re, first_im, second_re, second_im] = self.poles.map(simd_slice::<S>);
        let [root_first_re, root_first_im, root_second_re, root_second_im] =
            self.roots.map(simd_slice::<S>);
        let (index, second_dropped) = (
            simd_slice::<S>(self.index),
            simd_slice::<S>(self.second_dropped),
        );
        let count = self.index.len();
        let mut runs = self.block.chunks_exact_mut(count).map(|run| {
            let (head, tail) = S::as_mut_simd_f64s(run);
            debug_assert!(tail.is_empty());
            head
        });
        let mut run = || runs.next().expect("eight runs");
        let (sum_re, difference_re, sum_im, difference_im) = (run(), run(), run(), run());
        let (square_sum_re, square_difference_re) = (run(), run());
        let (square_sum_im, square_difference_im) = (run(), run());

        let (zero, one) = (simd.splat_f64s(0.0), simd.splat_f64s(1.0));
        let lambda = (
            simd.splat_f64s(self.lambda.0),
            simd.splat_f64s(self.lambda.1),
        );
        let (own_first, own_second) = (
            simd.splat_f64s(self.own_first),
            simd.splat_f64s(self.own_second),
        );
        let mut pair = (zero, zero);
        for c in 0..index.len() {
            let skip_first = simd.equal_f64s(index[c], own_first);
            let skip_second = simd.or_m64s(
                simd.equal_f64s(second_dropped[c], one),
                simd.equal_f64s(index[c], own_second),
            );
            let (p, first_pair) = reciprocal::<S, WITH_ROOTS>(
                simd,
                (first_re[c], first_im[c]),
                lambda,
                (root_first_re[c], root_first_im[c]),
                skip_first,
            );
            let (q, second_pair) = reciprocal::<S, WITH_ROOTS>(
                simd,
                (second_re[c], second_im[c]),
                lambda,
                (root_second_re[c], root_second_im[c]),
                skip_second,
            );
            pair.0 = simd.sub_f64s(pair.0, simd.add_f64s(first_pair.0, second_pair.0));
            pair.1 = simd.sub_f64s(pair.1, simd.add_f64s(first_pair.1, second_pair.1));
            let (p2, q2) = (multiply(simd, p, p), multiply(simd, q, q));
            sum_re[c] = simd.add_f64s(p.0, q.0);
            sum_im[c] = simd.add_f64s(p.1, q.1);
            difference_re[c] = simd.sub_f64s(q.1, p.1);
            difference_im[c] = simd.sub_f64s(p.0, q.0);
            square_sum_re[c] = simd.add_f64s(p2.0, q2.0);
            square_sum_im[c] = simd.add_f64s(p2.1, q2.1);
            square_difference_re[c] = simd.sub_f64s(q2.1, p2.1);
            square_difference_im[c] = simd.sub_f64s(p2.0, q2.0);
        }
        (simd.reduce_sum_f64s(pair.0), simd.reduce_sum_f64s(pair.1))
    }
}

/// `x` as SIMD vectors (its length a multiple of the lanes).
#[inline(always)]
fn simd_slice<S: Simd>(x: &[f64]) -> &[S::f64s] {
    let (head, tail) = S::as_simd_f64s(x);
    debug_assert!(tail.is_empty());
    head
}

/// p = 1/(d − λ) and the pair term (d − λ_k)/((d − λ)(λ − λ_k)) of one pole per lane, both
/// zero where `skip`, the pair term also where λ = λ_k.
#[inline(always)]
fn reciprocal<S: Simd, const WITH_ROOTS: bool>(
    simd: S,
    pole: Complex<S>,
    lambda: Complex<S>,
    root: Complex<S>,
    skip: S::m64s,
) -> (Complex<S>, Complex<S>) {
    let (zero, one) = (simd.splat_f64s(0.0), simd.splat_f64s(1.0));
    let t = (
        simd.sub_f64s(pole.0, lambda.0),
        simd.sub_f64s(pole.1, lambda.1),
    );
    let (g, degenerate) = if WITH_ROOTS {
        let g = (
            simd.sub_f64s(lambda.0, root.0),
            simd.sub_f64s(lambda.1, root.1),
        );
        let degenerate = simd.and_m64s(simd.equal_f64s(g.0, zero), simd.equal_f64s(g.1, zero));
        (
            (
                simd.select_f64s(degenerate, one, g.0),
                simd.select_f64s(degenerate, zero, g.1),
            ),
            degenerate,
        )
    } else {
        ((one, zero), simd.equal_f64s(zero, zero))
    };
    let product = multiply(simd, t, g);
    let norm = simd.add_f64s(
        simd.mul_f64s(product.0, product.0),
        simd.mul_f64s(product.1, product.1),
    );
    let scale = simd.div_f64s(one, norm);
    let inverse = (
        simd.mul_f64s(product.0, scale),
        simd.sub_f64s(zero, simd.mul_f64s(product.1, scale)),
    );
    let p = multiply(simd, g, inverse);
    let p = (
        simd.select_f64s(skip, zero, p.0),
        simd.select_f64s(skip, zero, p.1),
    );
    if !WITH_ROOTS {
        return (p, (zero, zero));
    }
    let offset = (simd.sub_f64s(pole.0, root.0), simd.sub_f64s(pole.1, root.1));
    let pair = multiply(simd, offset, inverse);
    let none = simd.or_m64s(skip, degenerate);
    (
        p,
        (
            simd.select_f64s(none, zero, pair.0),
            simd.select_f64s(none, zero, pair.1),
        ),
    )
}

/// a b for complex SIMD values.
#[inline(always)]
fn multiply<S: Simd>(simd: S, a: Complex<S>, b: Complex<S>) -> Complex<S> {
    (
        simd.sub_f64s(simd.mul_f64s(a.0, b.0), simd.mul_f64s(a.1, b.1)),
        simd.add_f64s(simd.mul_f64s(a.0, b.1), simd.mul_f64s(a.1, b.0)),
    )
}
