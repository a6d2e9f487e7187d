//! Sparse LDLᵀ factorisation of the shifted pencil K − σM, with its inertia.
//!
//! K − σM = P L D Lᵀ Pᵀ (faer's supernodal or simplicial LDLᵀ on an AMD ordering, no
//! pivoting). By Sylvester's law of inertia the number of negative entries of D equals the
//! number of eigenvalues of K φ = λ M φ below σ when M is positive semi-definite and K − σM is
//! regular: the Sturm-sequence count (Grimes, Lewis & Simon 1994, *SIAM J. Matrix Anal. Appl.*
//! 15(1), §2). One symbolic analysis serves every shift because K and M share one pattern.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, simplicial, supernodal, LdltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMat, SparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

use super::EigenError;

/// The symbolic analysis of the pattern shared by K and M.
#[derive(Debug)]
pub struct PencilAnalysis<'a> {
    stiffness: &'a SparseColMat<usize, f64>,
    mass: &'a SparseColMat<usize, f64>,
    symbolic: SymbolicCholesky<usize>,
}

/// The numeric LDLᵀ of K − σM.
#[derive(Debug)]
pub struct ShiftedFactor<'a> {
    symbolic: &'a SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// The shift σ (rad²/s²).
    pub shift: f64,
    /// Number of negative pivots of D: eigenvalues below σ.
    pub negative_pivots: usize,
    /// Smallest |D_ii| relative to the largest: how close σ is to an eigenvalue.
    pub min_relative_pivot: f64,
}

impl<'a> PencilAnalysis<'a> {
    /// Analyses the common pattern of K and M (both stored in full).
    pub fn new(
        stiffness: &'a SparseColMat<usize, f64>,
        mass: &'a SparseColMat<usize, f64>,
    ) -> Result<Self, EigenError> {
        if stiffness.symbolic().col_ptr() != mass.symbolic().col_ptr()
            || stiffness.symbolic().row_idx() != mass.symbolic().row_idx()
        {
            return Err(EigenError::Input(
                "K and M must share one sparsity pattern".into(),
            ));
        }
        let symbolic = factorize_symbolic_cholesky(
            stiffness.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| EigenError::Factorization {
            shift: f64::NAN,
            detail: format!("symbolic analysis: {e:?}"),
        })?;
        Ok(PencilAnalysis {
            stiffness,
            mass,
            symbolic,
        })
    }

    /// Number of nonzeros of the factor L.
    pub fn factor_nonzeros(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Factorises K − σM.
    pub fn factor(&self, shift: f64) -> Result<ShiftedFactor<'_>, EigenError> {
        let values: Vec<f64> = self
            .stiffness
            .val()
            .iter()
            .zip(self.mass.val())
            .map(|(k, m)| k - shift * m)
            .collect();
        let matrix = SparseColMatRef::new(self.stiffness.symbolic(), &values);
        let mut l_values = vec![0.0; self.symbolic.len_val()];
        let par = Par::rayon(0);
        let mut mem = MemBuffer::try_new(
            self.symbolic
                .factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
        )
        .map_err(|_| EigenError::Factorization {
            shift,
            detail: "out of memory for the factorisation workspace".into(),
        })?;
        self.symbolic
            .factorize_numeric_ldlt(
                &mut l_values,
                matrix,
                Side::Lower,
                LdltRegularization::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|e| EigenError::Factorization {
                shift,
                detail: format!("{e:?}"),
            })?;
        let d = pivots(&self.symbolic, &l_values);
        let largest = d.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        let smallest = d.iter().fold(f64::INFINITY, |a, &b| a.min(b.abs()));
        if !(largest.is_finite() && smallest > 0.0) {
            return Err(EigenError::Factorization {
                shift,
                detail:
                    "zero or non-finite pivot: the shift is an eigenvalue or the pencil is singular"
                        .into(),
            });
        }
        Ok(ShiftedFactor {
            symbolic: &self.symbolic,
            negative_pivots: d.iter().filter(|&&x| x < 0.0).count(),
            min_relative_pivot: smallest / largest,
            values: l_values,
            shift,
        })
    }
}

impl ShiftedFactor<'_> {
    /// Solves (K − σM) x = b in place for the columns of `rhs`.
    ///
    /// The triangular solves are memory-bound (every column reads the whole factor), and
    /// faer's parallel supernodal solve was slower than its sequential one on our factors
    /// (bench_real_modes, 22k-DOF model: 42 ms vs 31 ms for 8 columns). So the columns are
    /// split into one chunk per thread and each chunk is solved sequentially: the threads
    /// share the factor's memory traffic, and a chunk of c columns reads the factor once.
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>) {
        let threads = rayon::current_num_threads().max(1);
        let columns = rhs.ncols();
        if columns < 2 * SOLVE_CHUNK_MIN || threads == 1 {
            self.solve_sequential(rhs);
            return;
        }
        let chunks = threads.min(columns / SOLVE_CHUNK_MIN);
        let width = columns.div_ceil(chunks);
        let mut parts = Vec::new();
        let mut rest = rhs;
        while rest.ncols() > width {
            let (head, tail) = rest.split_at_col_mut(width);
            parts.push(head);
            rest = tail;
        }
        parts.push(rest);
        use rayon::prelude::*;
        parts
            .into_par_iter()
            .for_each(|part| self.solve_sequential(part));
    }

    fn solve_sequential(&self, rhs: MatMut<'_, f64>) {
        let par = Par::Seq;
        let mut mem = MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), par),
        );
        LdltRef::new(self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            par,
            MemStack::new(&mut mem),
        );
    }
}

/// Fewest columns per thread in [`ShiftedFactor::solve_in_place`].
const SOLVE_CHUNK_MIN: usize = 4;

/// The diagonal D of an LDLᵀ factor, in factor order.
fn pivots(symbolic: &SymbolicCholesky<usize>, values: &[f64]) -> Vec<f64> {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(s) => {
            let factor = simplicial::SimplicialLdltRef::new(s, values);
            let pattern = s.factor();
            let (col_ptr, row_idx) = (pattern.col_ptr(), pattern.row_idx());
            (0..s.ncols())
                .map(|j| {
                    (col_ptr[j]..col_ptr[j + 1])
                        .find(|&p| row_idx[p] == j)
                        .map_or(0.0, |p| factor.values()[p])
                })
                .collect()
        }
        SymbolicCholeskyRaw::Supernodal(s) => {
            let factor = supernodal::SupernodalLdltRef::new(s, values);
            let mut d = Vec::with_capacity(s.ncols());
            for k in 0..s.n_supernodes() {
                let block = factor.supernode(k).val();
                for i in 0..block.ncols() {
                    d.push(block[(i, i)]);
                }
            }
            d
        }
    }
}
