//! Eigen solvers: real modes of (K, M) by shift-invert Lanczos with Sturm checks
//! ([`real_modes`]) or by component mode synthesis ([`synthesis`], with a verified disk cache:
//! [`mode_cache`]), complex modes of the friction-coupled system by projection onto them
//! ([`complex_modes`]), and dense full-space references for small models ([`dense`]).

pub mod complex_modes;
pub mod complex_schur;
pub mod craig_bampton;
pub mod dense;
pub mod dense_ops;
pub mod factor;
pub mod friction_free;
pub mod low_rank_update;
pub mod matrix_market;
pub mod mode_cache;
pub mod real_modes;
pub mod real_schur;
pub mod residual_modes;
mod secular;
pub mod sparse_ops;
pub mod synthesis;

pub use complex_modes::{complex_modes, project, projected_modes, ComplexMode, ComplexModes};
pub use real_modes::{
    real_modes, real_modes_with_progress, Progress, ProgressStage, RealModeSettings, RealModes,
};

/// Why an eigen solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EigenError {
    /// A DOF without mass: M is singular.
    #[error("the mass matrix is singular: node {node}, DOF component {component} has no mass")]
    SingularMass {
        /// Node of the massless DOF.
        node: usize,
        /// Component (0..6) of the massless DOF.
        component: usize,
    },
    /// No eigenvalue in the requested interval, or an invalid interval.
    #[error("no mode lies in [0, {max_frequency_hz} Hz]: raise the extraction frequency")]
    EmptyInterval {
        /// The requested upper frequency (Hz).
        max_frequency_hz: f64,
    },
    /// The LDLᵀ of K − σM failed.
    #[error("factorisation of K - σM failed at σ = {shift:.6e} rad²/s²: {detail}")]
    Factorization {
        /// The shift (rad²/s²).
        shift: f64,
        /// What went wrong.
        detail: String,
    },
    /// The modes found disagree with the Sturm-sequence count.
    #[error("Sturm check failed: the inertia count says {expected} modes, {found} were found ({detail})")]
    SturmMismatch {
        /// Modes by inertia.
        expected: usize,
        /// Modes found.
        found: usize,
        /// Where.
        detail: String,
    },
    /// An iteration did not converge.
    #[error("eigen solver did not converge: {detail}")]
    NotConverged {
        /// What did not converge.
        detail: String,
    },
    /// Invalid input.
    #[error("{0}")]
    Input(String),
}
