//! Dense full-space reference solvers for small models, used to verify the sparse Lanczos
//! extraction and the modal projection; the dense kernels of the production path are in
//! [`super::dense_ops`].

use faer::sparse::SparseColMat;
use faer::Mat;

use super::complex_modes::{companion_modes, ComplexModes};
use super::dense_ops::check_size;
use super::EigenError;
use crate::fe::SystemMatrices;

/// A sparse matrix as a dense one.
pub fn to_dense(a: &SparseColMat<usize, f64>) -> Mat<f64> {
    a.to_dense()
}

/// Complex modes of the full physical system (no projection), shapes in physical equations.
pub fn full_space_complex_modes(system: &SystemMatrices) -> Result<ComplexModes, EigenError> {
    check_size(system.size())?;
    let k = to_dense(&system.stiffness) + to_dense(&system.friction_stiffness);
    companion_modes(
        to_dense(&system.mass).as_ref(),
        to_dense(&system.damping).as_ref(),
        k.as_ref(),
    )
}
