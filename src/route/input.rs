//! The line file of `corrugation route`: one curve per row.
//!
//! Columns (header names, any order): `name`, `radius_m`, `cant_mm`, `speed_kmh` (required);
//! `mu`, `gauge_mm`, `wheel_profile`, `rail_profile`, `vehicle` (optional; an empty cell takes
//! the command's default). An unknown or repeated column name, a missing required column or
//! a file without rows is an error for the whole file; a bad *value* (not a number, radius
//! ≤ 0, a profile or vehicle file that cannot be read) only fails its row. File names are
//! relative to the line file's directory; `LM` and `CHN60` are the built-in profiles.

use std::path::{Path, PathBuf};

use corrugation_vehicle::vehicle::{Curve, Vehicle};

use crate::error::{Error, Result, ResultExt};

/// A malformed line file or row ([`Error::InvalidInput`]).
fn invalid(message: String) -> Error {
    Error::InvalidInput(message)
}

/// Every column a line file may have, in the order of the output's key columns.
pub const INPUT_COLUMNS: [&str; 9] = [
    "name",
    "radius_m",
    "cant_mm",
    "speed_kmh",
    "mu",
    "gauge_mm",
    "wheel_profile",
    "rail_profile",
    "vehicle",
];

/// The required columns.
pub const REQUIRED_COLUMNS: [&str; 4] = ["name", "radius_m", "cant_mm", "speed_kmh"];

/// Largest number of rows of a line file.
pub const MAX_ROWS: usize = 100_000;

/// One row as written: the cells of [`INPUT_COLUMNS`] (trimmed; empty when the column is
/// absent or the cell empty).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct RawRow {
    /// 1-based row number in the file (header excluded).
    pub row: usize,
    /// The cells, in the order of [`INPUT_COLUMNS`].
    pub cells: Vec<String>,
}

impl RawRow {
    /// The cell of column `name` (one of [`INPUT_COLUMNS`]).
    pub fn cell(&self, name: &str) -> &str {
        INPUT_COLUMNS
            .iter()
            .position(|c| *c == name)
            .map_or("", |i| self.cells[i].as_str())
    }
}

/// Defaults for empty cells.
#[derive(Debug, Clone)]
pub struct RowDefaults {
    /// The vehicle of rows without a `vehicle` cell.
    pub vehicle: Vehicle,
    /// Its file, if not the built-in car (for the fingerprint).
    pub vehicle_file: Option<PathBuf>,
    /// μ of rows without a `mu` cell (curving and stability); `None` takes the vehicle's.
    pub mu: Option<f64>,
    /// Gauge of rows without a `gauge_mm` cell (mm).
    pub gauge_mm: f64,
}

impl Default for RowDefaults {
    /// The built-in vehicle with its own μ, on the paper's gauge (1440 mm): `corrugation
    /// route`'s defaults.
    fn default() -> Self {
        Self {
            vehicle: Vehicle::default(),
            vehicle_file: None,
            mu: None,
            gauge_mm: 1440.0,
        }
    }
}

/// A row's resolved inputs: the curve, the vehicle it runs (its μ and profiles set) and the μ.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RowInput {
    /// The curve (SI).
    pub curve: Curve,
    /// The vehicle with the row's μ and profiles.
    pub vehicle: Vehicle,
    /// μ of the curving and the stability model.
    pub mu: f64,
}

/// Reads the line file `path`: its rows as written.
pub fn read_line_file(path: &Path) -> Result<Vec<RawRow>> {
    let text = std::fs::read_to_string(path).map_err(Error::io("read", path))?;
    parse_line_file(&text).context(path.display().to_string())
}

/// Parses the text of a line file (see the module documentation).
pub fn parse_line_file(text: &str) -> Result<Vec<RawRow>> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(false)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| invalid(format!("cannot read the header: {e}")))?
        .clone();
    let mut column_of = vec![None; INPUT_COLUMNS.len()];
    for (i, name) in header.iter().enumerate() {
        let k = INPUT_COLUMNS
            .iter()
            .position(|c| *c == name)
            .ok_or_else(|| {
                invalid(format!(
                    "unknown column '{name}' (columns: {})",
                    INPUT_COLUMNS.join(", ")
                ))
            })?;
        if column_of[k].replace(i).is_some() {
            return Err(invalid(format!("column '{name}' appears twice")));
        }
    }
    for required in REQUIRED_COLUMNS {
        let k = INPUT_COLUMNS
            .iter()
            .position(|c| *c == required)
            .expect("known");
        if column_of[k].is_none() {
            return Err(invalid(format!(
                "the required column '{required}' is missing (required: {})",
                REQUIRED_COLUMNS.join(", ")
            )));
        }
    }
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| invalid(format!("row {}: {e}", k + 1)))?;
        let cells = column_of
            .iter()
            // One output line per row: line breaks inside a quoted cell become spaces.
            .map(|c| {
                c.and_then(|i| record.get(i))
                    .unwrap_or("")
                    .replace(['\n', '\r'], " ")
            })
            .collect();
        rows.push(RawRow { row: k + 1, cells });
        if rows.len() > MAX_ROWS {
            return Err(Error::ResourceLimit(format!("more than {MAX_ROWS} rows")));
        }
    }
    if rows.is_empty() {
        return Err(invalid(
            "the file has no curves (a header and one row per curve)".into(),
        ));
    }
    Ok(rows)
}

/// A number cell of `row` (`None` when empty).
fn number(row: &RawRow, name: &str) -> Result<Option<f64>> {
    let cell = row.cell(name);
    if cell.is_empty() {
        return Ok(None);
    }
    let v: f64 = cell
        .parse()
        .map_err(|_| invalid(format!("{name} '{cell}' is not a number")))?;
    if !v.is_finite() {
        return Err(invalid(format!("{name} '{cell}' is not a finite number")));
    }
    Ok(Some(v))
}

/// A file cell resolved against the line file's directory `base` (built-in names kept).
fn file_cell(cell: &str, builtin: &str, base: &Path) -> String {
    if cell.eq_ignore_ascii_case(builtin) || Path::new(cell).is_absolute() {
        cell.to_string()
    } else {
        base.join(cell).to_string_lossy().into_owned()
    }
}

/// Resolves a row's inputs (files relative to `base`): the row's error, never a panic.
pub fn resolve_row(row: &RawRow, defaults: &RowDefaults, base: &Path) -> Result<RowInput> {
    if row.cell("name").is_empty() {
        return Err(invalid("the name is empty".into()));
    }
    let need = |name: &str| -> Result<f64> {
        number(row, name)?.ok_or_else(|| invalid(format!("{name} is empty")))
    };
    let radius_m = need("radius_m")?;
    if radius_m <= 0.0 {
        return Err(invalid(format!("radius_m {radius_m} must be positive")));
    }
    let cant_mm = need("cant_mm")?;
    let speed_kmh = need("speed_kmh")?;
    if speed_kmh <= 0.0 {
        return Err(invalid(format!("speed_kmh {speed_kmh} must be positive")));
    }
    let gauge_mm = number(row, "gauge_mm")?.unwrap_or(defaults.gauge_mm);
    let mut vehicle = match row.cell("vehicle") {
        "" => defaults.vehicle.clone(),
        file => Vehicle::from_toml_file(&base.join(file))?,
    };
    let mu = match number(row, "mu")? {
        Some(mu) => mu,
        None => defaults.mu.unwrap_or(vehicle.contact.mu),
    };
    vehicle.contact.mu = mu;
    if !row.cell("wheel_profile").is_empty() {
        vehicle.contact.wheel_profile = file_cell(row.cell("wheel_profile"), "LM", base);
    }
    if !row.cell("rail_profile").is_empty() {
        vehicle.contact.rail_profile = file_cell(row.cell("rail_profile"), "CHN60", base);
    }
    vehicle.validate()?;
    corrugation_vehicle::wheel_profile(&vehicle.contact.wheel_profile).context("wheel_profile")?;
    corrugation_vehicle::rail_profile(&vehicle.contact.rail_profile).context("rail_profile")?;
    let curve = Curve {
        gauge_m: gauge_mm * 1e-3,
        ..Curve::from_radius_cant_speed(radius_m, cant_mm, speed_kmh)
    };
    curve.validate()?;
    Ok(RowInput { curve, vehicle, mu })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> RowDefaults {
        RowDefaults::default()
    }

    #[test]
    fn columns_in_any_order_and_optional_cells() {
        let rows = parse_line_file(
            "speed_kmh,name,cant_mm,radius_m,mu\n70, A ,100,300,\n60,B,80,500,0.3\n",
        )
        .unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!((rows[0].cell("name"), rows[0].cell("mu")), ("A", ""));
        let base = Path::new(".");
        let a = resolve_row(&rows[0], &defaults(), base).unwrap();
        assert_eq!((a.curve.radius_m, a.mu), (300.0, 0.4));
        assert!((a.curve.speed_mps - 70.0 / 3.6).abs() < 1e-12);
        let b = resolve_row(&rows[1], &defaults(), base).unwrap();
        assert_eq!(
            (b.mu, b.vehicle.contact.mu, b.curve.cant_m),
            (0.3, 0.3, 0.08)
        );
    }

    #[test]
    fn the_example_line_resolves_every_row() {
        let rows = parse_line_file(include_str!("../../examples/routes/metro_line.csv")).unwrap();
        assert_eq!(rows.len(), 12);
        let radii: Vec<f64> = rows
            .iter()
            .map(|r| {
                resolve_row(r, &defaults(), Path::new("."))
                    .unwrap()
                    .curve
                    .radius_m
            })
            .collect();
        assert_eq!(radii.iter().cloned().fold(f64::INFINITY, f64::min), 250.0);
        assert_eq!(radii.iter().cloned().fold(0.0, f64::max), 1200.0);
    }

    #[test]
    fn file_errors_and_row_errors() {
        for (text, want) in [
            ("name,radius_m,cant_mm\nA,300,100\n", "speed_kmh"),
            (
                "name,radius_m,cant_mm,speed_kmh,colour\nA,300,100,70,red\n",
                "unknown column 'colour'",
            ),
            (
                "name,radius_m,cant_mm,speed_kmh,name\nA,300,100,70,B\n",
                "twice",
            ),
            ("name,radius_m,cant_mm,speed_kmh\n", "no curves"),
        ] {
            let e = parse_line_file(text).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
        let rows = parse_line_file(
            "name,radius_m,cant_mm,speed_kmh,wheel_profile\nA,-5,100,70,\nB,abc,100,70,\nC,300,100,70,missing.prw\nD,300,900,70,\n",
        )
        .unwrap();
        let base = Path::new("/nonexistent");
        let errors: Vec<String> = rows
            .iter()
            .map(|r| resolve_row(r, &defaults(), base).unwrap_err().to_string())
            .collect();
        assert!(
            errors[0].contains("radius_m -5 must be positive"),
            "{}",
            errors[0]
        );
        assert!(errors[1].contains("'abc' is not a number"), "{}", errors[1]);
        assert!(errors[2].contains("wheel_profile"), "{}", errors[2]);
        assert!(errors[3].contains("cant"), "{}", errors[3]);
    }
}
