//! M-orthonormal bases for the block Lanczos run ([`super::lanczos`]) and the refinement of
//! its rejected Ritz vectors ([`super::refinement`]): vectors kept with their mass products,
//! their classical Gram–Schmidt passes in the M inner product, and the Cholesky QR of a block.

use faer::{Mat, MatMut, MatRef};

use super::super::dense_ops::{tall_times_add, tall_transpose_times};

/// Vectors kept together with their mass products, as columns of two n × k matrices.
pub(super) struct MBasis {
    pub(super) n: usize,
    pub(super) vectors: Vec<f64>,
    pub(super) mass_vectors: Vec<f64>,
}

impl MBasis {
    /// An empty basis with room for `columns` vectors.
    pub(super) fn with_capacity(n: usize, columns: usize) -> Self {
        MBasis {
            n,
            vectors: Vec::with_capacity(n * columns),
            mass_vectors: Vec::with_capacity(n * columns),
        }
    }

    pub(super) fn len(&self) -> usize {
        self.vectors.len() / self.n.max(1)
    }

    /// Appends the columns of `v` and their mass products `mv`.
    pub(super) fn push(&mut self, v: MatRef<'_, f64>, mv: MatRef<'_, f64>) {
        for k in 0..v.ncols() {
            self.vectors.extend(v.col(k).iter());
            self.mass_vectors.extend(mv.col(k).iter());
        }
    }

    /// The vectors as an n × k matrix.
    pub(super) fn matrix(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.vectors, self.n, self.len())
    }

    fn mass_matrix(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.mass_vectors, self.n, self.len())
    }

    /// One classical Gram–Schmidt pass in the M inner product on the columns of `w`, as two
    /// matrix products: C = (MQ)ᵀ W, W ← W − Q C; returns C (k × p). Called twice per block
    /// (CGS2, "twice is enough": Giraud, Langou & Rozložník 2005).
    pub(super) fn orthogonalise(&self, w: MatMut<'_, f64>) -> Mat<f64> {
        let k = self.len();
        if k == 0 {
            return Mat::zeros(0, w.ncols());
        }
        let c = tall_transpose_times(self.mass_matrix(), w.as_ref());
        tall_times_add(w, self.matrix(), c.as_ref(), -1.0);
        c
    }

    /// One classical Gram–Schmidt pass against the columns `from..` only; returns their
    /// coefficients ((k − from) × p).
    pub(super) fn orthogonalise_tail(&self, w: MatMut<'_, f64>, from: usize) -> Mat<f64> {
        let k = self.len();
        let c = tall_transpose_times(self.mass_matrix().subcols(from, k - from), w.as_ref());
        tall_times_add(w, self.matrix().subcols(from, k - from), c.as_ref(), -1.0);
        c
    }
}

/// An M-orthonormal block Q, its mass product MQ, and the upper-triangular B of W = Q B.
pub(super) type OrthonormalBlock = (Mat<f64>, Mat<f64>, Mat<f64>);

/// The M-orthonormalisation W = Q B of a well-conditioned block by Cholesky QR, twice
/// (CholQR2: Yamamoto et al. 2015): G = Wᵀ M W = Rᵀ R, W ← W R⁻¹, all matrix products.
/// `None` when W is too ill-conditioned for it (a pivot of R below 1e−5 of the largest, i.e.
/// κ_M(W) ≳ 1e5), and the caller falls back to Gram–Schmidt with column replacement.
pub(super) fn cholesky_qr2(w: MatRef<'_, f64>, mw: MatRef<'_, f64>) -> Option<OrthonormalBlock> {
    let p = w.ncols();
    let (mut q, mut mq) = (w.to_owned(), mw.to_owned());
    let mut b = Mat::<f64>::identity(p, p);
    for _pass in 0..2 {
        let g = tall_transpose_times(q.as_ref(), mq.as_ref());
        let g = nalgebra::DMatrix::<f64>::from_fn(p, p, |r, c| 0.5 * (g[(r, c)] + g[(c, r)]));
        let l = g.cholesky()?.unpack();
        let pivots: Vec<f64> = (0..p).map(|i| l[(i, i)]).collect();
        let largest = pivots.iter().copied().fold(0.0, f64::max);
        let smallest = pivots.iter().copied().fold(f64::INFINITY, f64::min);
        if !(largest.is_finite() && smallest > 1e-5 * largest) {
            return None;
        }
        // R = Lᵀ; its inverse is upper triangular.
        let r_inverse = l.transpose().try_inverse()?;
        let r_inv = Mat::<f64>::from_fn(p, p, |i, j| r_inverse[(i, j)]);
        let r = Mat::<f64>::from_fn(p, p, |i, j| l[(j, i)]);
        let (mut q_next, mut mq_next) = (
            Mat::<f64>::zeros(q.nrows(), p),
            Mat::<f64>::zeros(q.nrows(), p),
        );
        tall_times_add(q_next.as_mut(), q.as_ref(), r_inv.as_ref(), 1.0);
        tall_times_add(mq_next.as_mut(), mq.as_ref(), r_inv.as_ref(), 1.0);
        q = q_next;
        mq = mq_next;
        b = &r * &b;
    }
    Some((q, mq, b))
}
