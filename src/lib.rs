//! corrugation: wheelset–track finite-element model and Abaqus-style complex eigenvalue
//! stability analysis for friction-induced vibration (short-pitch rail corrugation).
//!
//! Pipeline: [`fe`] (elements, assembly) → [`eigen`] (real modes by shift-invert Lanczos,
//! complex modes by projection).

pub mod cli;
pub mod cosim;
pub mod eigen;
pub mod fe;
pub mod fmi;
pub mod machine;
pub mod mesh;
pub mod report;
pub mod route;
pub mod run;
pub mod stability;
pub mod sweep;
pub mod track;
pub mod wheelset;
