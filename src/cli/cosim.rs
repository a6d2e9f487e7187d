//! `corrugation cosim FILE.ssp`: runs an SSP 1.0 system of FMI 2.0 co-simulation FMUs with our
//! FMI host and the master of [`crate::cosim`].

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};

use super::{to_json, CliError, CliResult};
use crate::cosim::series::format_value;
use crate::cosim::{CosimSystem, InputSampling, InputTable, RunOptions};
use crate::fmi::Value;

/// The long help of `corrugation cosim`.
pub const LONG_ABOUT: &str = "\
Run an SSP 1.0 system (.ssp) of FMI 2.0 co-simulation FMUs with corrugation's FMI host.

The master reads SystemStructure.ssd, opens every component FMU (resources/*.fmu), applies the
parameter values of the .ssv files bound to the system and its components, orders the
components by their connections (a cycle is an error), and then:
  t_start: each component in order: enter initialisation, inputs set (series at t_start,
           connected outputs of the components before it), exit initialisation
  each step t_k -> t_k+1: each component in order: inputs set (series at t_k, or at t_k+1
           with --sample-inputs end; connected outputs as they are now), fmi2DoStep
After t_start and after every step it writes one row: time, then every connector of every
component as <component>.<connector>, then the system's own connectors.

Times: --start/--stop default to the SSD's DefaultExperiment (else 0 and 1 s); --step to the
smallest stepSize of the FMUs' DefaultExperiments, else (stop - start)/100. The last step ends
at --stop exactly.

--input FILE.csv: a header with `time` (s, increasing) and one column per driven input,
named <component>.<connector> (or a system input connector's name). Real inputs are
interpolated linearly, Integer/Boolean/String inputs hold the previous row's value; outside
the table the end values hold. A column that names no input, or an input a connection
already drives, is an error.

--sample-inputs start (default, the FMI convention, as fmpy) sets the series' value at the
step's start; `end` sets the value at the step's end, so that FMUs without dynamics that
analyse the inputs they hold at the end of the step (VehicleCurving, WheelsetTrackStability)
report in each row the outputs of that row's inputs.

--set COMPONENT.VARIABLE=VALUE overrides or adds a parameter or input start value, e.g.
  --set stability.configFile=/abs/path/small.toml --set curving.radius=500

Not supported (each a one-line error): nested systems, signal dictionaries, components that are
not FMUs, FMI 1.0 or model-exchange-only FMUs, connection transformations, parameter mappings,
unit conversion, algebraic loops.

Examples:
  corrugation cosim target/fmu/CurveToStability.ssp --stop 0 --json
  corrugation cosim target/fmu/CurveToStability.ssp --input entry.csv --stop 12 --step 0.1 \\
      --sample-inputs end --out entry-result.csv
Progress goes to stderr; without --out the table goes to stdout (with --json: only the summary).";

/// When the input series is sampled (see [`LONG_ABOUT`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Sampling {
    /// At the step's start (the FMI convention).
    Start,
    /// At the step's end.
    End,
}

/// Arguments of `corrugation cosim` (see [`LONG_ABOUT`]).
#[derive(Args, Debug)]
pub struct CosimArgs {
    /// The .ssp archive.
    ssp: PathBuf,
    /// Start time (s) [default: the SSD's DefaultExperiment, else 0].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    start: Option<f64>,
    /// Stop time (s) [default: the SSD's DefaultExperiment, else 1].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    stop: Option<f64>,
    /// Communication step (s) [default: the FMUs' stepSize, else (stop - start)/100].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    step: Option<f64>,
    /// Input time series (CSV: time, <component>.<connector>, ...).
    #[arg(long, value_name = "FILE.csv")]
    input: Option<PathBuf>,
    /// Set a parameter or input start value, overriding the .ssv (repeatable).
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE")]
    set: Vec<String>,
    /// When a step samples the input series.
    #[arg(long, value_enum, default_value = "start")]
    sample_inputs: Sampling,
    /// Write the result table here (CSV) instead of stdout.
    #[arg(long, value_name = "FILE.csv")]
    out: Option<PathBuf>,
    /// Print a JSON summary (with the last row's values) on stdout.
    #[arg(long)]
    json: bool,
}

fn json_value(value: &Value) -> serde_json::Value {
    match value {
        Value::Real(v) => serde_json::Number::from_f64(*v)
            .map(serde_json::Value::Number)
            .unwrap_or(serde_json::Value::Null),
        Value::Integer(v) | Value::Enumeration(v) => (*v).into(),
        Value::Boolean(v) => (*v).into(),
        Value::String(v) => v.clone().into(),
    }
}

fn csv_error(path: &str, e: impl std::fmt::Display) -> CliError {
    CliError(format!("cannot write {path}: {e}"))
}

/// A row the CSV writer could not write to `out_name` (a file or stdout), as the master's
/// error: [`crate::Error::Io`] when the output failed, [`crate::Error::Internal`] otherwise
/// (a row of the wrong length).
fn row_error(out_name: &str, e: csv::Error) -> crate::Error {
    let text = format!("cannot write {out_name}: {e}");
    match e.into_kind() {
        csv::ErrorKind::Io(source) => crate::Error::Io {
            action: "write",
            path: out_name.into(),
            source,
        },
        _ => crate::Error::Internal(text),
    }
}

/// Runs the command.
pub fn run(args: &CosimArgs) -> CliResult {
    let input = args.input.as_deref().map(InputTable::read).transpose()?;
    let mut system = CosimSystem::open(&args.ssp)?;
    for assignment in &args.set {
        let (name, value) = assignment.split_once('=').ok_or_else(|| {
            CliError(format!(
                "--set {assignment}: expected COMPONENT.VARIABLE=VALUE"
            ))
        })?;
        system
            .set_parameter(name.trim(), value)
            .map_err(|e| CliError(format!("--set {e}")))?;
    }
    let experiment = system.experiment(args.start, args.stop, args.step)?;
    let columns = system.columns();
    let out_name = args
        .out
        .as_deref()
        .map_or("stdout".to_string(), |p| p.display().to_string());
    let sink: Box<dyn Write> = match &args.out {
        Some(path) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(path).map_err(|e| csv_error(&out_name, e))?,
        )),
        None if args.json => Box::new(std::io::sink()),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut writer = csv::Writer::from_writer(sink);
    let header = std::iter::once("time").chain(columns.iter().map(String::as_str));
    writer
        .write_record(header)
        .map_err(|e| csv_error(&out_name, e))?;
    let options = RunOptions {
        experiment,
        sampling: match args.sample_inputs {
            Sampling::Start => InputSampling::StepStart,
            Sampling::End => InputSampling::StepEnd,
        },
        input,
    };
    let mut last_row: Vec<Value> = Vec::new();
    let mut last_time = experiment.start_s;
    let started = Instant::now();
    let mut last_report = Instant::now();
    let summary = system.run(
        &options,
        &mut |t, row| {
            let mut record = vec![format!("{t}")];
            record.extend(row.iter().map(format_value));
            writer
                .write_record(&record)
                .map_err(|e| row_error(&out_name, e))?;
            last_row = row.to_vec();
            last_time = t;
            Ok(())
        },
        &mut |step, steps, t| {
            if last_report.elapsed() >= Duration::from_secs(2)
                || (step == steps && steps > 1 && started.elapsed() >= Duration::from_secs(2))
            {
                eprintln!(
                    "cosim: step {step}/{steps}, t = {t} s ({:.1} s elapsed)",
                    started.elapsed().as_secs_f64()
                );
                last_report = Instant::now();
            }
        },
    )?;
    writer.flush().map_err(|e| csv_error(&out_name, e))?;
    drop(writer);
    for warning in &summary.warnings {
        eprintln!("warning: {warning}");
    }
    if args.json {
        let last: serde_json::Map<String, serde_json::Value> = columns
            .iter()
            .zip(&last_row)
            .map(|(c, v)| (c.clone(), json_value(v)))
            .collect();
        #[derive(serde::Serialize)]
        struct Json<'a> {
            ssp: &'a Path,
            system: &'a str,
            components: Vec<serde_json::Value>,
            connections: usize,
            #[serde(flatten)]
            summary: &'a crate::cosim::RunSummary,
            out: Option<&'a Path>,
            seconds: f64,
            last_time_s: f64,
            last: serde_json::Map<String, serde_json::Value>,
        }
        let components = system
            .structure
            .system
            .components
            .iter()
            .zip(system.fmus())
            .map(|(c, f)| {
                let md = f.model_description();
                serde_json::json!({
                    "name": c.name, "source": c.source, "model_name": md.model_name,
                    "guid": md.guid, "generation_tool": md.generation_tool,
                })
            })
            .collect();
        println!(
            "{}",
            to_json(&Json {
                ssp: &args.ssp,
                system: &system.structure.system.name,
                components,
                connections: system.links().len(),
                summary: &summary,
                out: args.out.as_deref(),
                seconds: started.elapsed().as_secs_f64(),
                last_time_s: last_time,
                last,
            })?
        );
    } else if args.out.is_some() {
        eprintln!(
            "wrote {out_name}: {} rows × {} connectors, {} steps of {} s from {} s to {} s (order {})",
            summary.rows,
            columns.len(),
            summary.steps,
            summary.experiment.step_s,
            summary.experiment.start_s,
            summary.experiment.stop_s,
            summary.step_order.join(" → ")
        );
    }
    Ok(())
}
