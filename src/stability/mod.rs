//! The paper's stability analysis (Cui, Chen et al.): the wheelset–track model of an
//! operating point, its real modes, the projected complex modes, and the report.
//!
//! Pipeline: [`config`] + [`operating_point`] → [`contact`] (position, Hertz stiffness,
//! creep direction) → [`model`] (track, wheelset, contacts) → [`analysis`] (real modes and
//! residual modes, [`complex_solve`], verdict; energy shares in [`shares`]).

pub mod analysis;
mod basis;
pub mod complex_solve;
pub mod config;
pub mod contact;
pub mod coupling;
pub mod curving_point;
pub mod model;
pub mod model_size;
pub mod operating_point;
pub mod parameters;
pub mod placement;
pub mod plot;
pub mod report;
pub mod shares;
pub mod substructured;
pub mod synthesis;
pub mod track_substructures;
pub mod vtk;

pub use analysis::{analyse, PreparedAnalysis};
pub use config::{Fidelity, StabilityConfig};
pub use curving_point::{curve_operating_point, operating_point_from_solution, CurvedPoint};
pub use operating_point::{NormalForce, OperatingPoint, Sign, WheelPoint};
pub use report::{ModeReport, ShareScope, Shares, SolveSummary, StabilityReport};
