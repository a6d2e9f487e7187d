//! The model flags that `stability`, `run`, `sweep` and `route` share (`--config`,
//! `--fidelity`, `--wheel`, `--max-memory-gib`), declared once and flattened into each command.

use std::path::{Path, PathBuf};

use clap::Args;

use super::{finite, CliError};
use crate::stability::{Fidelity, StabilityConfig};
use crate::wheelset::resolve_wheel;

/// The stability model's configuration and its overrides.
#[derive(Args, Debug, Clone)]
pub struct ModelArgs {
    /// Stability configuration (TOML): track, rail mesh, wheelset, suspension, solver; the
    /// base of every analysis of the command (`run` also hands it to the FMU as configFile).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Model fidelity (overrides the configuration): beam (Timoshenko-beam rails) or solid
    /// (C3D8I rails).
    #[arg(long, value_enum)]
    pub fidelity: Option<Fidelity>,
    /// The wheels' cross-section: a built-in wheel (paper, the default, identified from the
    /// paper's Fig. 4; generic; ep2792502) or a wheel drawing file (.toml; docs/wheelset.md);
    /// overrides the configuration's `[wheelset] wheel` (`run` passes it as the FMU's `wheel`).
    #[arg(long)]
    pub wheel: Option<String>,
    /// Largest memory the model may need (GiB; default: the machine's physical memory): a
    /// configuration estimated to need more is refused before anything is built, naming what
    /// makes it large. Overrides `[solver] max_memory_gib`.
    #[arg(long, value_name = "GIB")]
    pub max_memory_gib: Option<f64>,
}

impl ModelArgs {
    /// The configuration these flags describe, with friction coefficient `mu` when given
    /// ([`load_config`]).
    pub fn load(&self, mu: Option<f64>) -> Result<StabilityConfig, CliError> {
        load_config(
            self.config.as_deref(),
            mu,
            self.fidelity,
            self.wheel.as_deref(),
            self.max_memory_gib,
        )
    }
}

/// The configuration of `--config FILE` (the defaults without it) with the `--mu`,
/// `--fidelity`, `--wheel` and `--max-memory-gib` overrides, validated.
pub fn load_config(
    path: Option<&Path>,
    mu: Option<f64>,
    fidelity: Option<Fidelity>,
    wheel: Option<&str>,
    max_memory_gib: Option<f64>,
) -> Result<StabilityConfig, CliError> {
    let in_file = |e: String| match path {
        Some(path) => CliError(format!("{}: {e}", path.display())),
        None => CliError(e),
    };
    let mut config = match path {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| CliError(format!("cannot read {}: {e}", path.display())))?;
            StabilityConfig::parse_toml_str(&text).map_err(|e| in_file(e.into()))?
        }
        None => StabilityConfig::default(),
    };
    if let Some(mu) = mu {
        config.mu = finite("--mu", mu)?;
    }
    if let Some(f) = fidelity {
        config.fidelity = f;
    }
    if let Some(wheel) = wheel {
        config.wheelset.wheel =
            resolve_wheel(wheel).map_err(|e| CliError(format!("--wheel: {e}")))?;
    }
    if let Some(gib) = max_memory_gib {
        config.solver.max_memory_gib = Some(finite("--max-memory-gib", gib)?);
    }
    config.validate().map_err(|e| in_file(e.into()))?;
    Ok(config)
}
