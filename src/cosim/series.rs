//! The master's input time series (`--input FILE.csv`) and its result table (`--out`).
//!
//! Input: a CSV file with a header; the column `time` (s, strictly increasing) and one column
//! per driven connector, named `<component>.<connector>` (or a system input connector's own
//! name). A Real input is interpolated linearly between rows,
//! u(t) = u_i + (u_{i+1} − u_i)(t − t_i)/(t_{i+1} − t_i) for t_i ≤ t ≤ t_{i+1}; any other type
//! holds the value of the last row with t_i ≤ t ("previous value"). Before the first row and
//! after the last the end values are held. Empty lines and lines starting with `#` are
//! skipped.

use std::path::Path;

use crate::error::{Error, Result};
use crate::fmi::{Value, VariableType};

/// A parsed input table: times and raw text columns, not yet tied to connectors.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// Where it came from (for messages).
    pub origin: String,
    /// The `time` column (s), strictly increasing.
    pub times_s: Vec<f64>,
    /// The other columns: (header, one text cell per row).
    pub columns: Vec<(String, Vec<String>)>,
}

impl InputTable {
    /// Reads and parses a CSV file.
    pub fn read(path: &Path) -> Result<InputTable> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::InvalidInput(format!("--input {}: {e}", path.display())))?;
        InputTable::parse(&text, &path.display().to_string())
    }

    /// Parses CSV text (`origin` names it in errors).
    pub fn parse(text: &str, origin: &str) -> Result<InputTable> {
        let bad = |what: String| Error::InvalidInput(format!("{origin}: {what}"));
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let headers: Vec<String> = reader
            .headers()
            .map_err(|e| bad(format!("cannot read the header: {e}")))?
            .iter()
            .map(str::to_string)
            .collect();
        let time_index = headers
            .iter()
            .position(|h| h == "time")
            .ok_or_else(|| bad("no column named \"time\"".into()))?;
        for (i, h) in headers.iter().enumerate() {
            if h.is_empty() {
                return Err(bad(format!("column {} has an empty name", i + 1)));
            }
            if headers[..i].contains(h) {
                return Err(bad(format!("column \"{h}\" appears twice")));
            }
        }
        let mut times_s: Vec<f64> = Vec::new();
        let mut columns: Vec<(String, Vec<String>)> = headers
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != time_index)
            .map(|(_, h)| (h.clone(), Vec::new()))
            .collect();
        for (row, record) in reader.records().enumerate() {
            let line = row + 2;
            let record = record.map_err(|e| bad(format!("line {line}: {e}")))?;
            if record.len() != headers.len() {
                return Err(bad(format!(
                    "line {line} has {} fields, the header {}",
                    record.len(),
                    headers.len()
                )));
            }
            let t: f64 = record[time_index]
                .parse()
                .ok()
                .filter(|t: &f64| t.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "line {line}: time \"{}\" is not a finite number",
                        &record[time_index]
                    ))
                })?;
            if let Some(&last) = times_s.last() {
                if t <= last {
                    return Err(bad(format!(
                        "line {line}: time {t} s does not increase (previous {last} s)"
                    )));
                }
            }
            times_s.push(t);
            let mut k = 0;
            for (i, cell) in record.iter().enumerate() {
                if i != time_index {
                    columns[k].1.push(cell.to_string());
                    k += 1;
                }
            }
        }
        if times_s.is_empty() {
            return Err(bad("no data rows".into()));
        }
        Ok(InputTable {
            origin: origin.to_string(),
            times_s,
            columns,
        })
    }
}

/// One column of an [`InputTable`] parsed to the type of the connector it drives.
#[derive(Debug, Clone, PartialEq)]
pub struct InputSignal {
    /// The column header.
    pub name: String,
    times_s: Vec<f64>,
    values: Vec<Value>,
}

impl InputSignal {
    /// Parses column `name` (cells `cells`, at `times_s`) as values of `variable_type`.
    pub fn new(
        origin: &str,
        name: &str,
        times_s: &[f64],
        cells: &[String],
        variable_type: VariableType,
    ) -> Result<InputSignal> {
        let values = cells
            .iter()
            .enumerate()
            .map(|(row, cell)| {
                parse_cell(cell, variable_type).ok_or_else(|| {
                    Error::InvalidInput(format!(
                        "{origin}: line {}: column \"{name}\": \"{cell}\" is not a valid {}",
                        row + 2,
                        variable_type.name()
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(InputSignal {
            name: name.to_string(),
            times_s: times_s.to_vec(),
            values,
        })
    }

    /// The value at time `t_s`: linear interpolation for Real, previous value otherwise, the
    /// end values held outside the table (module documentation).
    pub fn value_at(&self, t_s: f64) -> Value {
        let n = self.times_s.len();
        // Index of the first row with time > t.
        let after = self.times_s.partition_point(|&ti| ti <= t_s);
        if after == 0 {
            return self.values[0].clone();
        }
        if after == n {
            return self.values[n - 1].clone();
        }
        let i = after - 1;
        match (&self.values[i], &self.values[i + 1]) {
            (Value::Real(a), Value::Real(b)) => {
                let (t0, t1) = (self.times_s[i], self.times_s[i + 1]);
                Value::Real(a + (b - a) * (t_s - t0) / (t1 - t0))
            }
            (previous, _) => previous.clone(),
        }
    }
}

/// Parses one cell as a value of `variable_type` (Real finite; Boolean 1/0/true/false).
pub fn parse_cell(cell: &str, variable_type: VariableType) -> Option<Value> {
    match variable_type {
        VariableType::Real => cell
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .map(Value::Real),
        VariableType::Integer => cell.parse().ok().map(Value::Integer),
        VariableType::Enumeration => cell.parse().ok().map(Value::Enumeration),
        VariableType::Boolean => match cell {
            "1" | "true" => Some(Value::Boolean(true)),
            "0" | "false" => Some(Value::Boolean(false)),
            _ => None,
        },
        VariableType::String => Some(Value::String(cell.to_string())),
    }
}

/// A value as a CSV cell: Reals in Rust's shortest round-trip form, Booleans as 1/0.
pub fn format_value(value: &Value) -> String {
    match value {
        Value::Real(v) => format!("{v}"),
        Value::Integer(v) | Value::Enumeration(v) => v.to_string(),
        Value::Boolean(v) => u8::from(*v).to_string(),
        Value::String(v) => v.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_interpolate_others_hold() {
        let table = InputTable::parse(
            "time, a.x, a.n\n# comment\n0, 0, 1\n2, 10, 5\n3, 10, 7\n",
            "t.csv",
        )
        .unwrap();
        assert_eq!(table.times_s, vec![0.0, 2.0, 3.0]);
        let x = InputSignal::new(
            "t.csv",
            "a.x",
            &table.times_s,
            &table.columns[0].1,
            VariableType::Real,
        )
        .unwrap();
        let n = InputSignal::new(
            "t.csv",
            "a.n",
            &table.times_s,
            &table.columns[1].1,
            VariableType::Integer,
        )
        .unwrap();
        assert_eq!(x.value_at(-1.0), Value::Real(0.0));
        assert_eq!(x.value_at(0.5), Value::Real(2.5));
        assert_eq!(x.value_at(2.0), Value::Real(10.0));
        assert_eq!(x.value_at(9.0), Value::Real(10.0));
        assert_eq!(n.value_at(1.999), Value::Integer(1));
        assert_eq!(n.value_at(2.0), Value::Integer(5));
        assert_eq!(n.value_at(2.5), Value::Integer(5));
        assert_eq!(n.value_at(3.5), Value::Integer(7));
    }

    #[test]
    fn bad_tables_are_one_line_errors() {
        let cases = [
            ("a\n1\n", "no column named \"time\""),
            ("time,a\n", "no data rows"),
            ("time,a,a\n0,1,2\n", "appears twice"),
            ("time,a\n0,1\n0,2\n", "does not increase"),
            ("time,a\nx,1\n", "is not a finite number"),
            ("time,a\n0,1,2\n", "fields"),
        ];
        for (text, expected) in cases {
            let error = InputTable::parse(text, "t.csv").unwrap_err().to_string();
            assert!(error.contains(expected), "{expected:?} not in {error:?}");
            assert!(!error.contains('\n'), "{error:?}");
        }
        let table = InputTable::parse("time,a\n0,abc\n", "t.csv").unwrap();
        let error = InputSignal::new(
            "t.csv",
            "a",
            &table.times_s,
            &table.columns[0].1,
            VariableType::Real,
        )
        .unwrap_err()
        .to_string();
        assert!(error.contains("\"abc\" is not a valid Real"), "{error}");
    }
}
