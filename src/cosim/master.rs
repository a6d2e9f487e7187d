//! The fixed-step co-simulation master over a [`CosimSystem`].
//!
//! Communication points t_k = t_start + k·h (k = 0 … n, n = ⌈(t_stop − t_start)/h⌉ with a
//! relative slack of 1e−9; the last step ends exactly at t_stop and may be shorter; every
//! other step is `fmi2DoStep(t_k, h)` with h exactly as given). Every
//! FMU is instantiated (its component name as instance name, fmi2Warning accepted and
//! collected), `fmi2SetupExperiment(t_start, t_stop)`, given its parameter values (.ssv), then,
//! one component at a time in dependency order: `fmi2EnterInitializationMode`, its inputs set
//! (from the time series at t_start and from the outputs of the components before it, which
//! have already left initialisation), `fmi2ExitInitializationMode`, its connectors read. That
//! gives the row at t_start. Each step k → k+1 is Gauss–Seidel in dependency order: set the
//! component's series inputs at the sampling time, its connected inputs from the current
//! values of their sources (so a component sees the new outputs of the components before it),
//! `fmi2DoStep(t_k, t_{k+1} − t_k)`, read its connectors; then the row at t_{k+1}.
//!
//! The sampling time of the series is t_k ([`InputSampling::StepStart`], the FMI convention:
//! inputs hold over the step that starts there, as fmpy does) or t_{k+1}
//! ([`InputSampling::StepEnd`]): for FMUs without dynamics that analyse the inputs they hold
//! when the step ends, like ours, this puts the inputs and the outputs computed from them in
//! the same row. A row holds every connector's value after the step (inputs as held during
//! it).

use super::bind::{CosimSystem, Endpoint};
use super::series::{InputSignal, InputTable};
use crate::error::{Error, Result, ResultExt};
use crate::fmi::{Instance, InstantiateOptions, Status, Value, VariableType};

/// When a step samples the input time series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InputSampling {
    /// At the step's start t_k (the FMI convention).
    #[default]
    StepStart,
    /// At the step's end t_{k+1}.
    StepEnd,
}

/// Start, stop and step (s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Experiment {
    /// t_start (s).
    pub start_s: f64,
    /// t_stop (s).
    pub stop_s: f64,
    /// h (s).
    pub step_s: f64,
}

impl Experiment {
    /// The communication points t_0 … t_n (module documentation).
    pub fn times_s(&self) -> Vec<f64> {
        let span = self.stop_s - self.start_s;
        let n = if span <= 0.0 {
            0
        } else {
            ((span / self.step_s) * (1.0 - 1e-9)).ceil().max(1.0) as usize
        };
        let mut times: Vec<f64> = (0..n)
            .map(|k| self.start_s + k as f64 * self.step_s)
            .collect();
        times.push(self.stop_s);
        times
    }
}

/// What [`CosimSystem::run`] needs.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The times.
    pub experiment: Experiment,
    /// When the series is sampled.
    pub sampling: InputSampling,
    /// The input time series, if any.
    pub input: Option<InputTable>,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    /// The times used.
    pub experiment: Experiment,
    /// The input sampling used.
    pub sampling: InputSampling,
    /// Steps taken.
    pub steps: usize,
    /// Rows written (steps + 1).
    pub rows: usize,
    /// The components in step order.
    pub step_order: Vec<String>,
    /// The series columns that drove inputs.
    pub driven: Vec<String>,
    /// fmi2Warning log lines (deduplicated, at most 50) and ignored parameters.
    pub warnings: Vec<String>,
}

/// The receiver of each result row: (t in s, the values in column order).
pub type RowSink<'a> = dyn FnMut(f64, &[Value]) -> Result<()> + 'a;

/// A series column bound to the connector it drives.
struct Driven {
    signal: InputSignal,
    target: Endpoint,
}

impl CosimSystem {
    /// The experiment from the options given, else the SSD's `DefaultExperiment`, else
    /// t_start = 0, t_stop = 1; the step from `step`, else the smallest `stepSize` of the
    /// components' DefaultExperiments, else (t_stop − t_start)/100 (1 when they are equal).
    pub fn experiment(
        &self,
        start_s: Option<f64>,
        stop_s: Option<f64>,
        step_s: Option<f64>,
    ) -> Result<Experiment> {
        let default = self.structure.default_experiment.unwrap_or_default();
        let start = start_s.or(default.start_time_s).unwrap_or(0.0);
        let stop = stop_s.or(default.stop_time_s).unwrap_or(1.0);
        let fmu_step = self
            .fmus
            .iter()
            .filter_map(|f| f.model_description().default_experiment?.step_size)
            .filter(|h| *h > 0.0 && h.is_finite())
            .reduce(f64::min);
        let step = step_s.or(fmu_step).unwrap_or(if stop > start {
            (stop - start) / 100.0
        } else {
            1.0
        });
        for (name, v) in [("start", start), ("stop", stop), ("step", step)] {
            if !v.is_finite() {
                return Err(Error::OutOfRange {
                    parameter: format!("--{name}"),
                    requirement: "finite".into(),
                    value: v,
                });
            }
        }
        if stop < start {
            return Err(Error::InvalidInput(format!(
                "the stop time {stop} s lies before the start time {start} s"
            )));
        }
        if step <= 0.0 {
            return Err(Error::OutOfRange {
                parameter: "the step".into(),
                requirement: "> 0 s".into(),
                value: step,
            });
        }
        Ok(Experiment {
            start_s: start,
            stop_s: stop,
            step_s: step,
        })
    }

    fn bind_input(&self, table: &InputTable) -> Result<Vec<Driven>> {
        let components = &self.structure.system.components;
        table
            .columns
            .iter()
            .map(|(name, cells)| {
                let target = components
                    .iter()
                    .enumerate()
                    .find_map(|(i, c)| {
                        let rest = name.strip_prefix(&c.name)?.strip_prefix('.')?;
                        let k = self.connectors[i].iter().position(|k| k.name == rest)?;
                        Some(Endpoint::Component(i, k))
                    })
                    .or_else(|| {
                        self.system_connectors
                            .iter()
                            .position(|c| &c.name == name)
                            .map(Endpoint::System)
                    })
                    .ok_or_else(|| {
                        Error::InvalidInput(format!(
                            "{}: column \"{name}\" names no connector (columns are time and <component>.<input connector>, components: {})",
                            table.origin,
                            self.component_names().join(", ")
                        ))
                    })?;
                let connector = self.connector(target);
                let is_input = matches!(
                    (target, connector.kind),
                    (Endpoint::Component(..), super::ssd::ConnectorKind::Input)
                        | (Endpoint::System(_), super::ssd::ConnectorKind::Input)
                );
                if !is_input {
                    return Err(Error::InvalidInput(format!(
                        "{}: column \"{name}\" names a connector of kind {}, not an input",
                        table.origin,
                        connector.kind.name()
                    )));
                }
                if self.links.iter().any(|l| l.to == target) {
                    return Err(Error::InvalidInput(format!(
                        "{}: column \"{name}\" drives an input that a connection drives already",
                        table.origin
                    )));
                }
                let signal = InputSignal::new(
                    &table.origin,
                    name,
                    &table.times_s,
                    cells,
                    connector.variable_type,
                )?;
                Ok(Driven { signal, target })
            })
            .collect()
    }

    /// Runs the system (module documentation): `on_row(t, values)` receives each row, in the
    /// order of [`CosimSystem::columns`]; `progress(step, steps, t)` hears each step.
    pub fn run(
        &mut self,
        options: &RunOptions,
        on_row: &mut RowSink,
        progress: &mut dyn FnMut(usize, usize, f64),
    ) -> Result<RunSummary> {
        let experiment = options.experiment;
        let driven = match &options.input {
            Some(table) => self.bind_input(table)?,
            None => Vec::new(),
        };
        let times = experiment.times_s();
        let names = self.component_names();
        let n = self.fmus.len();
        let mut warnings = self.warnings.clone();
        let instance_options = InstantiateOptions {
            accept_warnings: true,
            ..InstantiateOptions::default()
        };
        // Current values: per component per connector, and the system connectors.
        let mut values: Vec<Vec<Value>> = self
            .connectors
            .iter()
            .map(|list| list.iter().map(|c| zero(c.variable_type)).collect())
            .collect();
        let mut system_values: Vec<Value> = self
            .system_connectors
            .iter()
            .enumerate()
            .map(|(k, c)| {
                self.system_values
                    .get(&k)
                    .cloned()
                    .unwrap_or_else(|| zero(c.variable_type))
            })
            .collect();
        let mut instances: Vec<Instance> = Vec::with_capacity(n);
        for (i, fmu) in self.fmus.iter().enumerate() {
            let at = |what: &str, e: crate::fmi::FmiError| {
                Error::Fmi(e)
                    .context(what)
                    .context(format!("component \"{}\"", names[i]))
            };
            let mut instance = fmu
                .instantiate_with(&names[i], instance_options)
                .map_err(|e| at("instantiate", e))?;
            instance
                .setup_experiment(None, experiment.start_s, Some(experiment.stop_s))
                .map_err(|e| at("setup", e))?;
            for (name, value) in &self.parameters[i] {
                instance
                    .set_value(name, value)
                    .map_err(|e| at(&format!("parameter {name}"), e))?;
            }
            instances.push(instance);
        }
        let mut row = Vec::new();
        let mut summary_warnings = |instances: &mut [Instance], t: f64| {
            for (i, instance) in instances.iter_mut().enumerate() {
                for record in instance.take_log() {
                    if record.status == Status::Warning && warnings.len() < 50 {
                        let line = format!("{} at t = {t} s: {}", names[i], record.message);
                        if !warnings.contains(&line) {
                            warnings.push(line);
                        }
                    }
                }
            }
        };
        for (k, &t) in times.iter().enumerate() {
            let sample_t = match options.sampling {
                InputSampling::StepStart if k > 0 => times[k - 1],
                _ => t,
            };
            for d in &driven {
                if let Endpoint::System(s) = d.target {
                    system_values[s] = d.signal.value_at(sample_t);
                }
            }
            for &i in &self.order {
                let instance = &mut instances[i];
                let at = |what: &str, e: crate::fmi::FmiError| {
                    Error::Fmi(e)
                        .context(format!("{what} at t = {t} s"))
                        .context(format!("component \"{}\"", names[i]))
                };
                if k == 0 {
                    instance
                        .enter_initialization_mode()
                        .map_err(|e| at("fmi2EnterInitializationMode", e))?;
                }
                for d in driven
                    .iter()
                    .filter(|d| matches!(d.target, Endpoint::Component(c, _) if c == i))
                {
                    if let Endpoint::Component(_, j) = d.target {
                        let value = d.signal.value_at(sample_t);
                        let name = &self.connectors[i][j].name;
                        instance
                            .set_value(name, &value)
                            .map_err(|e| at(&format!("input {name}"), e))?;
                    }
                }
                for link in self
                    .links
                    .iter()
                    .filter(|l| matches!(l.to, Endpoint::Component(c, _) if c == i))
                {
                    let value = match link.from {
                        Endpoint::System(s) => system_values[s].clone(),
                        Endpoint::Component(a, b) => values[a][b].clone(),
                    };
                    if let Endpoint::Component(_, j) = link.to {
                        let name = &self.connectors[i][j].name;
                        let value = convert(value, self.connectors[i][j].variable_type);
                        instance
                            .set_value(name, &value)
                            .map_err(|e| at(&format!("input {name}"), e))?;
                    }
                }
                if k == 0 {
                    instance
                        .exit_initialization_mode()
                        .map_err(|e| at("fmi2ExitInitializationMode", e))?;
                } else {
                    let previous = times[k - 1];
                    // Full steps are h exactly; the last one ends at t_stop.
                    let h = if k + 1 == times.len() {
                        t - previous
                    } else {
                        experiment.step_s
                    };
                    instance
                        .do_step(previous, h)
                        .map_err(|e| at("fmi2DoStep", e))?;
                }
                for (j, c) in self.connectors[i].iter().enumerate() {
                    values[i][j] = instance
                        .get_value(&c.name)
                        .map_err(|e| at(&format!("reading {}", c.name), e))?;
                }
            }
            for link in &self.links {
                if let (Endpoint::System(s), Endpoint::Component(a, b)) = (link.to, link.from) {
                    system_values[s] = values[a][b].clone();
                }
            }
            summary_warnings(&mut instances, t);
            row.clear();
            row.extend(values.iter().flatten().cloned());
            row.extend(system_values.iter().cloned());
            on_row(t, &row)?;
            if k > 0 {
                progress(k, times.len() - 1, t);
            }
        }
        for (i, instance) in instances.iter_mut().enumerate() {
            instance
                .terminate()
                .context("fmi2Terminate")
                .with_context(|| format!("component \"{}\"", names[i]))?;
        }
        summary_warnings(&mut instances, experiment.stop_s);
        Ok(RunSummary {
            experiment,
            sampling: options.sampling,
            steps: times.len() - 1,
            rows: times.len(),
            step_order: self.step_order(),
            driven: driven.iter().map(|d| d.signal.name.clone()).collect(),
            warnings,
        })
    }
}

/// The zero of a type (the value of a connector nothing has set yet).
fn zero(variable_type: VariableType) -> Value {
    match variable_type {
        VariableType::Real => Value::Real(0.0),
        VariableType::Integer => Value::Integer(0),
        VariableType::Enumeration => Value::Enumeration(0),
        VariableType::Boolean => Value::Boolean(false),
        VariableType::String => Value::String(String::new()),
    }
}

/// Integer ↔ Enumeration across a connection (the only conversion; bind.rs refuses others).
fn convert(value: Value, to: VariableType) -> Value {
    match (value, to) {
        (Value::Integer(v), VariableType::Enumeration) => Value::Enumeration(v),
        (Value::Enumeration(v), VariableType::Integer) => Value::Integer(v),
        (value, _) => value,
    }
}
