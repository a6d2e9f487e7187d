//! The generic part of an FMU's variable table: base types, causality, variability, bounds,
//! start values, one row ([`Variable`], generic over what the row is bound to in the model),
//! and the per-instance value storage ([`Values`]) that fmi2Get*/fmi2Set* read and write.
//!
//! Value references are the row indices (0, 1, 2, …), unique over all base types, so the
//! FMI `index` of a variable in `<ModelVariables>` is its value reference + 1.

use std::ffi::{CStr, CString};

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2String.
    String,
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before (fixed) or also during (tunable) the simulation.
    Parameter,
    /// Set by the environment at every communication point.
    Input,
    /// Computed by the FMU.
    Output,
}

/// FMI variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Constant after initialisation.
    Fixed,
    /// May change at communication points (parameters).
    Tunable,
    /// Integer inputs and outputs: change at communication points only.
    Discrete,
    /// Real inputs and outputs.
    Continuous,
}

/// Allowed values of a Real or Integer variable; checked at fmi2Set* and again before each
/// computation. NaN and ±∞ are rejected for every Real.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bounds {
    /// Any finite value (outputs).
    Finite,
    /// ≥ 0.
    NonNegative,
    /// > 0.
    Positive,
    /// In [lo, hi].
    Closed(f64, f64),
    /// In (lo, hi].
    LeftOpen(f64, f64),
    /// Exactly +1 or −1.
    Sign,
}

impl Bounds {
    /// Checks `value`, the error naming the rule.
    pub fn check(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("{value} is not a finite number"));
        }
        let (ok, rule) = match *self {
            Bounds::Finite => (true, String::new()),
            Bounds::NonNegative => (value >= 0.0, "must be ≥ 0".to_string()),
            Bounds::Positive => (value > 0.0, "must be > 0".to_string()),
            Bounds::Closed(lo, hi) => (
                (lo..=hi).contains(&value),
                format!("must lie in [{lo}, {hi}]"),
            ),
            Bounds::LeftOpen(lo, hi) => (
                value > lo && value <= hi,
                format!("must lie in ({lo}, {hi}]"),
            ),
            Bounds::Sign => (
                value == 1.0 || value == -1.0,
                "must be +1 or -1".to_string(),
            ),
        };
        if ok {
            Ok(())
        } else {
            Err(format!("{value} {rule}"))
        }
    }

    /// The `min`/`max` attributes of the modelDescription for these bounds.
    pub fn min_max(&self) -> (Option<f64>, Option<f64>) {
        match *self {
            Bounds::Finite => (None, None),
            Bounds::NonNegative | Bounds::Positive => (Some(0.0), None),
            Bounds::Closed(lo, hi) | Bounds::LeftOpen(lo, hi) => (Some(lo), Some(hi)),
            Bounds::Sign => (Some(-1.0), Some(1.0)),
        }
    }
}

/// A start value.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// Real start.
    Real(f64),
    /// Integer start.
    Integer(i32),
    /// String start.
    String(String),
}

/// One row of a variable table; `B` says what the row is connected to in the model.
#[derive(Debug, Clone)]
pub struct Variable<B> {
    /// Value reference (= row index).
    pub vr: u32,
    /// Structured name (contract).
    pub name: String,
    /// Base type.
    pub base: BaseType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Unit name from the UnitDefinitions, `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// Allowed values (Real and Integer).
    pub bounds: Bounds,
    /// Start value (parameters and inputs; outputs are `initial="calculated"`).
    pub start: Option<Start>,
    /// Where the variable lives in the model.
    pub binding: B,
    /// One-line description (modelDescription, HTML and docs/fmu.md).
    pub description: String,
}

/// The value of one variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer.
    Integer(i32),
    /// fmi2String (kept NUL-terminated: fmi2GetString hands out pointers into it).
    String(CString),
}

impl Value {
    /// The start value of row `v` (0, 0 or "" when it has none: outputs).
    pub fn start_of<B>(v: &Variable<B>) -> Value {
        match (&v.start, v.base) {
            (Some(Start::Real(x)), _) => Value::Real(*x),
            (Some(Start::Integer(i)), _) => Value::Integer(*i),
            (Some(Start::String(s)), _) => {
                Value::String(CString::new(s.as_str()).unwrap_or_default())
            }
            (None, BaseType::Real) => Value::Real(0.0),
            (None, BaseType::Integer) => Value::Integer(0),
            (None, BaseType::String) => Value::String(CString::default()),
        }
    }
}

/// The variable values of one instance, in table order, and which of them were set through
/// fmi2Set* since instantiation or the last reset.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    /// One value per row.
    pub values: Vec<Value>,
    /// Whether the row was set through fmi2Set*.
    pub user_set: Vec<bool>,
}

impl Values {
    /// The start values of `table`.
    pub fn start<B>(table: &[Variable<B>]) -> Values {
        Values {
            values: table.iter().map(Value::start_of).collect(),
            user_set: vec![false; table.len()],
        }
    }

    /// The row `vr` of `table`, checked to be of base type `base`.
    pub fn row<B>(table: &[Variable<B>], vr: u32, base: BaseType) -> Result<&Variable<B>, String> {
        let v = table
            .get(vr as usize)
            .ok_or_else(|| format!("unknown value reference {vr}"))?;
        if v.base != base {
            return Err(format!(
                "value reference {vr} ({}) is a {:?} variable, not {base:?}",
                v.name, v.base
            ));
        }
        Ok(v)
    }

    /// The Real with value reference `vr`.
    pub fn get_real<B>(&self, table: &[Variable<B>], vr: u32) -> Result<f64, String> {
        Self::row(table, vr, BaseType::Real)?;
        match self.values[vr as usize] {
            Value::Real(x) => Ok(x),
            _ => Err(format!(
                "value reference {vr}: storage out of step with the table"
            )),
        }
    }

    /// The Integer with value reference `vr`.
    pub fn get_integer<B>(&self, table: &[Variable<B>], vr: u32) -> Result<i32, String> {
        Self::row(table, vr, BaseType::Integer)?;
        match self.values[vr as usize] {
            Value::Integer(i) => Ok(i),
            _ => Err(format!(
                "value reference {vr}: storage out of step with the table"
            )),
        }
    }

    /// The String with value reference `vr` (valid until it is next set or reset).
    pub fn get_string<B>(&self, table: &[Variable<B>], vr: u32) -> Result<&CStr, String> {
        Self::row(table, vr, BaseType::String)?;
        match &self.values[vr as usize] {
            Value::String(s) => Ok(s),
            _ => Err(format!(
                "value reference {vr}: storage out of step with the table"
            )),
        }
    }

    /// The String of row `vr` as Rust text (lossy), "" for a non-String row.
    pub fn text(&self, vr: u32) -> String {
        match self.values.get(vr as usize) {
            Some(Value::String(s)) => s.to_string_lossy().into_owned(),
            _ => String::new(),
        }
    }

    /// The Real of row `vr`, NaN for a non-Real row.
    pub fn real(&self, vr: u32) -> f64 {
        match self.values.get(vr as usize) {
            Some(Value::Real(x)) => *x,
            _ => f64::NAN,
        }
    }

    fn store<B>(&mut self, v: &Variable<B>, value: Value) -> Result<(), String> {
        if v.causality == Causality::Output {
            return Err(format!("{} is an output and cannot be set", v.name));
        }
        self.values[v.vr as usize] = value;
        self.user_set[v.vr as usize] = true;
        Ok(())
    }

    /// Sets a Real after checking its bounds (NaN is always rejected).
    pub fn set_real<B>(
        &mut self,
        table: &[Variable<B>],
        vr: u32,
        value: f64,
    ) -> Result<(), String> {
        let v = Self::row(table, vr, BaseType::Real)?;
        v.bounds
            .check(value)
            .map_err(|e| format!("{} = {e}", v.name))?;
        self.store(v, Value::Real(value))
    }

    /// Sets an Integer after checking its bounds.
    pub fn set_integer<B>(
        &mut self,
        table: &[Variable<B>],
        vr: u32,
        value: i32,
    ) -> Result<(), String> {
        let v = Self::row(table, vr, BaseType::Integer)?;
        v.bounds
            .check(value as f64)
            .map_err(|e| format!("{} = {e}", v.name))?;
        self.store(v, Value::Integer(value))
    }

    /// Sets a String (it must be UTF-8).
    pub fn set_string<B>(
        &mut self,
        table: &[Variable<B>],
        vr: u32,
        value: &CStr,
    ) -> Result<(), String> {
        let v = Self::row(table, vr, BaseType::String)?;
        value
            .to_str()
            .map_err(|_| format!("{} must be UTF-8", v.name))?;
        self.store(v, Value::String(value.to_owned()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_reject_nan_and_out_of_range() {
        assert!(Bounds::Finite.check(f64::NAN).is_err());
        assert!(Bounds::Positive.check(0.0).is_err());
        assert!(Bounds::LeftOpen(0.0, 1.0).check(0.0).is_err());
        assert!(Bounds::LeftOpen(0.0, 1.0).check(1.0).is_ok());
        assert!(Bounds::Sign.check(0.5).is_err());
        assert!(Bounds::Closed(0.0, 75.0).check(75.5).is_err());
    }
}
