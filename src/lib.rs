//! corrugation: from a curve to a stability verdict for friction-induced wheelset–track
//! vibration (short-pitch rail corrugation; Cui, Chen et al.).
//!
//! Pipeline (docs/architecture.md): the vehicle's quasi-static curving
//! (`corrugation-vehicle`) gives the leading wheelset's operating point; [`track`],
//! [`wheelset`] and [`mesh`] build the finite-element model in [`fe`]; [`eigen`] extracts its
//! real modes (shift-invert Lanczos with Sturm checks, component mode synthesis or
//! Craig–Bampton substructuring) and solves the complex modes of the friction-coupled system
//! projected onto them; [`stability`] ties these into the analysis of one operating point and
//! its report. Around it: [`run`] (curve → FMU → verdict), [`sweep`] and [`route`] (studies),
//! [`fmi`] (our FMI 2.0 host) and [`cosim`] (SSP systems), [`report`] (the HTML page) and
//! [`cli`] (the `corrugation` command).

pub mod cli;
pub mod cosim;
pub mod eigen;
pub mod error;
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

pub use error::{Error, Result};
