//! Parameter values of an opened system (SSP 1.0 `ParameterBinding` semantics, see
//! [`super::bind`]): the bound .ssv files and inline sets resolved to component variables, and
//! overrides set by the caller (`corrugation cosim --set`).

use std::collections::BTreeMap;
use std::path::Path;

use super::bind::CosimSystem;
use super::ssd::{ParameterSet, ParameterSource};
use crate::error::{Error, Result};
use crate::fmi::{Causality, Value};

/// A parameter value that cannot be applied as given ([`Error::InvalidInput`]).
fn err(message: impl Into<String>) -> Error {
    Error::InvalidInput(message.into())
}

fn compatible(a: crate::fmi::VariableType, b: crate::fmi::VariableType) -> bool {
    use crate::fmi::VariableType::{Enumeration, Integer};
    a == b || matches!((a, b), (Integer, Enumeration) | (Enumeration, Integer))
}

impl CosimSystem {
    /// Sets (or overrides) the value of `component.variable` before initialisation, like a
    /// system-level parameter binding that comes last; `text` is parsed as the variable's
    /// type (Boolean as true/false/1/0). The variable must be a parameter or an input.
    pub fn set_parameter(&mut self, name: &str, text: &str) -> Result<()> {
        let (i, variable_name) = self
            .structure
            .system
            .components
            .iter()
            .enumerate()
            .find_map(|(i, c)| {
                name.strip_prefix(c.name.as_str())?
                    .strip_prefix('.')
                    .map(|v| (i, v.to_string()))
            })
            .ok_or_else(|| {
                err(format!(
                    "{name}: names no component (components: {})",
                    self.component_names().join(", ")
                ))
            })?;
        let md = self.fmus[i].model_description();
        let variable = md.variable(&variable_name).ok_or_else(|| {
            err(format!(
                "{name}: {} has no variable \"{variable_name}\"",
                md.model_name
            ))
        })?;
        if !matches!(variable.causality, Causality::Parameter | Causality::Input) {
            return Err(err(format!(
                "{name}: the variable is {:?}, only parameters and inputs take values",
                variable.causality
            )));
        }
        let value =
            super::series::parse_cell(text.trim(), variable.variable_type).ok_or_else(|| {
                err(format!(
                    "{name}: \"{text}\" is not a valid {}",
                    variable.variable_type.name()
                ))
            })?;
        let list = &mut self.parameters[i];
        match list.iter_mut().find(|(n, _)| *n == variable_name) {
            Some(entry) => entry.1 = value,
            None => list.push((variable_name, value)),
        }
        Ok(())
    }

    /// The values set before initialisation, as (`component.variable`, value).
    pub fn parameter_values(&self) -> Vec<(String, Value)> {
        self.structure
            .system
            .components
            .iter()
            .zip(&self.parameters)
            .flat_map(|(c, list)| {
                list.iter()
                    .map(move |(n, v)| (format!("{}.{n}", c.name), v.clone()))
            })
            .collect()
    }

    pub(super) fn load_parameter_sets(
        &self,
        ssp: &Path,
    ) -> Result<Vec<(usize, String, ParameterSet)>> {
        // (level: 0 component, 1 system; owner; prefix; set) flattened in precedence order.
        let mut sets = Vec::new();
        let read = |source: &ParameterSource| -> Result<ParameterSet> {
            match source {
                ParameterSource::Inline(set) => Ok(set.clone()),
                ParameterSource::File(file) => {
                    let text =
                        std::fs::read_to_string(self.dir.path().join(file)).map_err(|e| {
                            err(format!("{}: parameter values {file}: {e}", ssp.display()))
                        })?;
                    ParameterSet::parse(&text, file)
                }
            }
        };
        for (i, component) in self.structure.system.components.iter().enumerate() {
            for binding in &component.parameter_bindings {
                sets.push((i, binding.prefix.clone(), read(&binding.source)?));
            }
        }
        for binding in &self.structure.system.parameter_bindings {
            sets.push((usize::MAX, binding.prefix.clone(), read(&binding.source)?));
        }
        Ok(sets)
    }

    pub(super) fn resolve_parameters(
        &mut self,
        sets: &[(usize, String, ParameterSet)],
    ) -> Result<()> {
        let mut values: Vec<BTreeMap<String, Value>> = vec![BTreeMap::new(); self.fmus.len()];
        for (owner, prefix, set) in sets {
            for p in &set.parameters {
                let name = format!("{prefix}{}", p.name);
                let target = if *owner == usize::MAX {
                    if let Some(k) = self.system_connectors.iter().position(|c| c.name == name) {
                        self.system_values.insert(k, p.value.clone());
                        continue;
                    }
                    self.structure
                        .system
                        .components
                        .iter()
                        .enumerate()
                        .find_map(|(i, c)| {
                            name.strip_prefix(&format!("{}.", c.name))
                                .map(|v| (i, v.to_string()))
                        })
                } else {
                    Some((*owner, name.clone()))
                };
                let Some((i, variable_name)) = target else {
                    self.warnings.push(format!(
                        "parameter \"{name}\" (set \"{}\") matches no component and was ignored",
                        set.name
                    ));
                    continue;
                };
                let md = self.fmus[i].model_description();
                let component = &self.structure.system.components[i].name;
                let Some(variable) = md.variable(&variable_name) else {
                    self.warnings.push(format!("parameter \"{name}\" (set \"{}\"): {component} has no variable \"{variable_name}\"; ignored", set.name));
                    continue;
                };
                let what = format!("parameter \"{name}\" (set \"{}\")", set.name);
                if !matches!(variable.causality, Causality::Parameter | Causality::Input) {
                    return Err(err(format!("{what}: {component}.{variable_name} is {:?}, only parameters and inputs take values", variable.causality)));
                }
                if !compatible(p.value.variable_type(), variable.variable_type) {
                    return Err(err(format!(
                        "{what}: a {} value for the {} variable {component}.{variable_name}",
                        p.value.variable_type().name(),
                        variable.variable_type.name()
                    )));
                }
                if let (Some(u), Some(v)) = (&p.unit, &variable.unit) {
                    if u != v {
                        return Err(err(format!("{what}: unit \"{u}\" but {component}.{variable_name} is in \"{v}\" (unit conversion is not supported)")));
                    }
                }
                values[i].insert(variable_name, p.value.clone());
            }
        }
        self.parameters = values
            .into_iter()
            .map(|m| m.into_iter().collect())
            .collect();
        Ok(())
    }
}
