//! `corrugation route`: one verdict per curve of a line. Each row of the line file
//! ([`input`]) is a curve; per curve the vehicle's quasi-static curving gives the leading
//! wheelset's operating point and its safety and wear figures ([`LeadingCurving`]), the
//! stability analysis of that point the verdict (which rail, f, v/f, ξ_min, the margin to the
//! instability threshold). Rows run in parallel and resume like `sweep`: the route is a
//! [`CsvStudy`] on the sweep's engine ([`crate::sweep::plan`], [`crate::sweep::run_to_csv`]).
//! A row that cannot be resolved or solved is reported in its `error` column; the others go on.
//!
//! CSV columns: `row` (1-based input row) and the input cells as written
//! ([`input::INPUT_COLUMNS`]), `curve_mu` (the μ used), the sweep's result columns, `prone_rail`
//! and `instability_margin` (ξ_min minus the threshold `unstable_below`, −1e−6: > 0 stable by
//! that much, < 0 unstable), the operating point (`op_…`), the curving summary (`curve_…`,
//! [`crate::sweep::CURVING_COLUMNS`]) and `error`.
//!
//! The results per curve, for the text table, JSON and the HTML page: [`result::RouteCurve`].

pub mod input;
pub mod result;

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::run::{verdict, StabilityOutcome};
use crate::stability::{OperatingPoint, StabilityConfig, StabilityReport};
use crate::sweep::{
    fmt_value, CsvStudy, ExecutionStats, LeadingCurving, Plan, PlannedPoint, PointOutcome,
    CURVING_COLUMNS, ERROR_COLUMN, OPERATING_POINT_COLUMNS, RESULT_COLUMNS,
};
use input::{RawRow, RowDefaults, RowInput, INPUT_COLUMNS};

/// The verdict columns, after the result columns.
pub const VERDICT_COLUMNS: [&str; 2] = ["prone_rail", "instability_margin"];

/// A line's curves and how to analyse them.
#[derive(Debug, Clone)]
pub struct Route {
    /// The line file.
    pub file: PathBuf,
    /// Its rows as written.
    pub rows: Vec<RawRow>,
    /// Each row's resolved inputs, or why it has none.
    pub inputs: Vec<Result<RowInput, String>>,
    /// The base stability configuration (μ and the contact profiles are set per row).
    pub config: StabilityConfig,
    /// The defaults of empty cells.
    pub defaults: RowDefaults,
}

/// A row resolved for the engine: the stability configuration of its model, its operating
/// point and curving summary.
struct Resolved {
    config: StabilityConfig,
    op: OperatingPoint,
    curving: LeadingCurving,
}

impl Route {
    /// Reads the line file and resolves every row's inputs (no solve). A row's bad value is
    /// that row's error; a bad file is the error.
    pub fn from_file(
        file: &Path,
        config: StabilityConfig,
        defaults: RowDefaults,
    ) -> Result<Route, String> {
        let rows = input::read_line_file(file)?;
        let base = file.parent().unwrap_or(Path::new(""));
        let inputs = rows
            .iter()
            .map(|r| input::resolve_row(r, &defaults, base))
            .collect();
        Ok(Route {
            file: file.to_path_buf(),
            rows,
            inputs,
            config,
            defaults,
        })
    }

    /// The stability configuration of a row: the base one with the row's μ and the vehicle's
    /// contact profiles (a base configuration naming other profiles than the defaults and the
    /// vehicle's is the row's error: the contacts must sit on the profiles the curving used).
    fn config_of(&self, input: &RowInput) -> Result<StabilityConfig, String> {
        let mut c = self.config.clone();
        let defaults = StabilityConfig::default();
        for (key, own, default, vehicles) in [
            (
                "wheel_profile",
                &mut c.wheel_profile,
                &defaults.wheel_profile,
                &input.vehicle.contact.wheel_profile,
            ),
            (
                "rail_profile",
                &mut c.rail_profile,
                &defaults.rail_profile,
                &input.vehicle.contact.rail_profile,
            ),
        ] {
            if own != default && own != vehicles {
                return Err(format!(
                    "the stability configuration's {key} {own:?} differs from the row's {vehicles:?}"
                ));
            }
            own.clone_from(vehicles);
        }
        c.mu = input.mu;
        c.validate()?;
        Ok(c)
    }

    /// Curving and operating point of row `index`.
    fn resolve(&self, index: usize) -> Result<Resolved, String> {
        let input = self.inputs[index].as_ref().map_err(Clone::clone)?;
        let config = self.config_of(input)?;
        let solver = corrugation_vehicle::curving_solver(&input.vehicle, &input.curve)
            .map_err(|e| format!("curving: {e}"))?;
        let (op, report) =
            crate::stability::curving_point::operating_point_on(&solver, &input.curve, config.mu)?;
        let curving = LeadingCurving::of(&report).ok_or("the curving report has no wheelsets")?;
        Ok(Resolved {
            config,
            op,
            curving,
        })
    }

    /// The key fields of row `index`: its number and its cells.
    fn keys(&self, index: usize) -> Vec<String> {
        let r = &self.rows[index];
        let mut k = vec![r.row.to_string()];
        k.extend(r.cells.iter().cloned());
        k
    }

    /// The CSV fields after the keys.
    fn fields(
        &self,
        index: usize,
        outcome: &PointOutcome,
        report: Option<&StabilityReport>,
        unstable_below: f64,
    ) -> Vec<String> {
        let mut f = self.keys(index);
        f.push(
            self.inputs[index]
                .as_ref()
                .map(|i| fmt_value(i.mu))
                .unwrap_or_default(),
        );
        let rest = outcome.fields(true);
        let (results, tail) = rest.split_at(RESULT_COLUMNS.len());
        f.extend(results.iter().cloned());
        match (report, &outcome.summary) {
            (Some(report), Some(s)) => {
                let speed = outcome.op.map_or(0.0, |op| op.speed_mps);
                let v =
                    verdict(&StabilityOutcome::from_report(report.clone()).verdict_input(speed));
                f.push(v.prone_rail.unwrap_or("").to_string());
                f.push(fmt_value(s.min_damping_ratio - unstable_below));
            }
            _ => f.extend([String::new(), String::new()]),
        }
        f.extend(tail.iter().cloned());
        f
    }
}

impl CsvStudy for Route {
    fn kind(&self) -> &'static str {
        "route"
    }

    fn unit(&self) -> &'static str {
        "curves"
    }

    fn rows(&self) -> usize {
        self.rows.len()
    }

    fn header(&self) -> Vec<String> {
        let mut h = vec!["row".to_string()];
        h.extend(INPUT_COLUMNS.iter().map(|s| s.to_string()));
        h.push("curve_mu".into());
        h.extend(RESULT_COLUMNS.iter().map(|s| s.to_string()));
        h.extend(VERDICT_COLUMNS.iter().map(|s| s.to_string()));
        h.extend(OPERATING_POINT_COLUMNS.iter().map(|s| s.to_string()));
        h.extend(CURVING_COLUMNS.iter().map(|s| s.to_string()));
        h.push(ERROR_COLUMN.to_string());
        h
    }

    fn key_columns(&self) -> usize {
        1 + INPUT_COLUMNS.len()
    }

    fn key_fields(&self, index: usize) -> Vec<String> {
        self.keys(index)
    }

    fn fingerprint(&self) -> String {
        let rows: Vec<serde_json::Value> = self
            .rows
            .iter()
            .zip(&self.inputs)
            .map(|(r, i)| match i {
                Ok(i) => serde_json::json!({"row": r, "input": i}),
                Err(e) => serde_json::json!({"row": r, "error": e}),
            })
            .collect();
        let value = serde_json::json!({
            "format": 1,
            "kind": "route",
            "rows": rows,
            "config": self.config,
        });
        serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
    }

    fn describe_row(&self, index: usize) -> String {
        let r = &self.rows[index];
        format!("row {} ({})", r.row, r.cell("name"))
    }

    fn validate(&self) -> Result<(), String> {
        Ok(self.config.validate()?)
    }

    fn execute(
        &self,
        done: &[bool],
        planned: &mut dyn FnMut(usize),
        on_row: &(dyn Fn(usize, Vec<String>) + Sync),
    ) -> Result<ExecutionStats, String> {
        let n = self.rows.len();
        let resolved: Vec<Option<Result<Resolved, String>>> = (0..n)
            .into_par_iter()
            .map(|i| (!done[i]).then(|| self.resolve(i)))
            .collect();
        let mut plan = Plan::new(false);
        let mut curving = Vec::with_capacity(n);
        for r in &resolved {
            let (point, key, config) = match r {
                Some(Ok(r)) => {
                    // One model per configuration (μ aside) and contact place.
                    let mut c = r.config.clone();
                    c.mu = 0.0;
                    let json = serde_json::to_string(&c).unwrap_or_default();
                    let mut key: Vec<u64> = json
                        .as_bytes()
                        .chunks(8)
                        .map(|b| b.iter().fold(0u64, |k, &x| (k << 8) | u64::from(x)))
                        .collect();
                    key.push(json.len() as u64);
                    for w in [r.op.high, r.op.low] {
                        key.push(w.contact_angle_rad.to_bits());
                        key.push(w.wheel_position_m.unwrap_or(f64::NAN).to_bits());
                    }
                    curving.push(Some(r.curving));
                    (PlannedPoint { op: Ok(r.op) }, key, Some(r.config.clone()))
                }
                Some(Err(e)) => {
                    curving.push(None);
                    (PlannedPoint { op: Err(e.clone()) }, Vec::new(), None)
                }
                None => {
                    curving.push(None);
                    (
                        PlannedPoint {
                            op: Err("done".into()),
                        },
                        Vec::new(),
                        None,
                    )
                }
            };
            plan.push(point, key, || config.unwrap_or_default());
        }
        planned(plan.builds_needed(done));
        let unstable_below = self.config.solver.unstable_below;
        let row = |e: &crate::sweep::Executed, report: Option<&StabilityReport>| {
            let outcome = PointOutcome {
                index: e.index,
                values: Vec::new(),
                summary: e.summary,
                op: e.op,
                curving: curving[e.index],
                error: e.error.clone(),
            };
            on_row(
                e.index,
                self.fields(e.index, &outcome, report, unstable_below),
            );
        };
        Ok(plan.execute(done, &row))
    }
}
