//! Co-simulation of SSP 1.0 systems of FMI 2.0 co-simulation FMUs with our FMI host
//! ([`crate::fmi`]): `corrugation cosim FILE.ssp` and `corrugation fmu`'s
//! `CurveToStability.ssp` (docs/contracts.md §6–7).
//!
//! - [`ssd`]: reading `SystemStructure.ssd` and `.ssv` parameter sets (SSP 1.0);
//! - [`bind`]: an opened system: the .ssp extracted, every component FMU opened, connectors
//!   checked against the model descriptions, connections resolved and ordered, parameter
//!   values resolved;
//! - [`params`]: parameter values (bindings, `--set`);
//! - [`master`]: the fixed-step master (initialisation and Gauss–Seidel steps in dependency
//!   order, inputs from a time series, one row of every connector per communication point);
//! - [`series`]: the input CSV (interpolation) and value formatting;
//! - [`ssp`]: writing an .ssp from .fmu files (same-named output → input connections).
//!
//! Errors are the library's [`crate::Error`]: a system the reader or the master refuses is
//! [`crate::Error::InvalidInput`], an FMU that fails is [`crate::Error::Fmi`] with the
//! component (and the call and time) in front.
//!
//! ```no_run
//! use corrugation::cosim::{CosimSystem, Experiment, InputSampling, RunOptions};
//! let mut system = CosimSystem::open("target/fmu/CurveToStability.ssp".as_ref())?;
//! let columns = system.columns();
//! let experiment = system.experiment(None, None, None)?;
//! let options = RunOptions { experiment, sampling: InputSampling::StepStart, input: None };
//! let summary = system.run(&options, &mut |t, row| {
//!     println!("{t}: {} = {:?}", columns[0], row[0]);
//!     Ok(())
//! }, &mut |_, _, _| {})?;
//! println!("{} steps", summary.steps);
//! # Ok::<(), corrugation::Error>(())
//! ```

pub mod bind;
pub mod master;
pub mod params;
pub mod series;
pub mod ssd;
pub mod ssp;

pub use bind::CosimSystem;
pub use master::{Experiment, InputSampling, RunOptions, RunSummary};
pub use series::{InputSignal, InputTable};
pub use ssd::SystemStructure;
