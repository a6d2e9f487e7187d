//! `modelDescription.xml` (FMI 2.0 standard §2.2): the parts a co-simulation host needs.
//!
//! Parsed with roxmltree: the root `fmiModelDescription` (§2.2.1: `fmiVersion` must be 2.0,
//! `modelName`, `guid`), the `CoSimulation` element (§4.3.1: `modelIdentifier` and the
//! capability flags), `TypeDefinitions` (§2.2.3, for the unit of a `declaredType`),
//! `DefaultExperiment` (§2.2.5) and `ModelVariables` (§2.2.7: each `ScalarVariable` with its
//! name, value reference, causality, variability, initial, type element, start and unit).
//! Every error names the element and attribute at fault.

use std::collections::HashMap;
use std::path::Path;

use roxmltree::{Document, Node};

use super::error::{FmiError, Result};

/// The type of a variable (§2.2.7, the child element of `ScalarVariable`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableType {
    /// `<Real>`: `fmi2Real` (f64).
    Real,
    /// `<Integer>`: `fmi2Integer` (i32).
    Integer,
    /// `<Boolean>`: `fmi2Boolean` (C int, 0 or 1).
    Boolean,
    /// `<String>`: `fmi2String` (NUL-terminated).
    String,
    /// `<Enumeration>`: accessed with the Integer functions.
    Enumeration,
}

impl VariableType {
    /// The XML element name.
    pub fn name(self) -> &'static str {
        match self {
            VariableType::Real => "Real",
            VariableType::Integer => "Integer",
            VariableType::Boolean => "Boolean",
            VariableType::String => "String",
            VariableType::Enumeration => "Enumeration",
        }
    }
}

/// A typed value (a start value, or a value to set or get).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A Real.
    Real(f64),
    /// An Integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
    /// An Enumeration item value.
    Enumeration(i32),
}

impl Value {
    /// The variable type this value belongs to.
    pub fn variable_type(&self) -> VariableType {
        match self {
            Value::Real(_) => VariableType::Real,
            Value::Integer(_) => VariableType::Integer,
            Value::Boolean(_) => VariableType::Boolean,
            Value::String(_) => VariableType::String,
            Value::Enumeration(_) => VariableType::Enumeration,
        }
    }

    /// The value as f64, for Real, Integer, Enumeration and Boolean (0 or 1).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Real(v) => Some(*v),
            Value::Integer(v) | Value::Enumeration(v) => Some(f64::from(*v)),
            Value::Boolean(v) => Some(f64::from(u8::from(*v))),
            Value::String(_) => None,
        }
    }
}

/// `causality` (§2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    /// `parameter`: set by the environment, constant during the simulation.
    Parameter,
    /// `calculatedParameter`: computed from parameters during initialization.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local` (the default).
    Local,
    /// `independent`: the time.
    Independent,
}

/// `variability` (§2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    /// `constant`.
    Constant,
    /// `fixed`: constant after initialization.
    Fixed,
    /// `tunable`: changed only at event instants.
    Tunable,
    /// `discrete`.
    Discrete,
    /// `continuous` (the default).
    Continuous,
}

/// `initial` (§2.2.7); absent means the default for the causality/variability pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    /// `exact`.
    Exact,
    /// `approx`.
    Approx,
    /// `calculated`.
    Calculated,
}

/// One `ScalarVariable`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// `name` (unique in the model).
    pub name: String,
    /// `valueReference`.
    pub value_reference: u32,
    /// `description`.
    pub description: Option<String>,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial`, if given.
    pub initial: Option<Initial>,
    /// The type element.
    pub variable_type: VariableType,
    /// `start`, parsed to the type.
    pub start: Option<Value>,
    /// `unit` of a Real (its own, else that of its `declaredType`).
    pub unit: Option<String>,
    /// `declaredType`, if given.
    pub declared_type: Option<String>,
}

/// The `CoSimulation` element (§4.3.1).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
#[allow(missing_docs)] // the fields are the standard's attributes, in snake case
pub struct CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

/// `DefaultExperiment` (§2.2.5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    /// `startTime` (s).
    pub start_time: Option<f64>,
    /// `stopTime` (s).
    pub stop_time: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `stepSize` (s).
    pub step_size: Option<f64>,
}

/// The parsed model description of a co-simulation FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion` ("2.0").
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, passed to `fmi2Instantiate`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// The co-simulation capabilities.
    pub co_simulation: CoSimulation,
    /// The default experiment, if given.
    pub default_experiment: Option<DefaultExperiment>,
    /// The variables in document order (the 1-based `index` of `ModelStructure` counts these).
    pub variables: Vec<ScalarVariable>,
    by_name: HashMap<String, usize>,
}

fn md_error(message: impl Into<String>) -> FmiError {
    FmiError::ModelDescription(message.into())
}

fn parse_bool(element: &str, attribute: &str, text: &str) -> Result<bool> {
    match text.trim() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        other => Err(md_error(format!(
            "<{element}> {attribute}=\"{other}\" is not a boolean (true/false)"
        ))),
    }
}

fn flag(node: Node, attribute: &str) -> Result<bool> {
    node.attribute(attribute).map_or(Ok(false), |text| {
        parse_bool(node.tag_name().name(), attribute, text)
    })
}

fn number<T: std::str::FromStr>(node: Node, attribute: &str) -> Result<Option<T>> {
    match node.attribute(attribute) {
        None => Ok(None),
        Some(text) => text.trim().parse::<T>().map(Some).map_err(|_| {
            md_error(format!(
                "<{}> {attribute}=\"{text}\" is not a valid number",
                node.tag_name().name()
            ))
        }),
    }
}

fn child<'a, 'input>(node: Node<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

impl ModelDescription {
    /// Reads and parses `<dir>/modelDescription.xml` (an extracted FMU).
    pub fn read(dir: &Path) -> Result<ModelDescription> {
        let path = dir.join("modelDescription.xml");
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(md_error(
                    "the FMU has no modelDescription.xml at its root (FMI 2.0 §2.4)",
                ))
            }
            Err(e) => return Err(md_error(format!("cannot read it: {e}"))),
        };
        ModelDescription::parse(&text)
    }

    /// Parses the text of a `modelDescription.xml`.
    pub fn parse(xml: &str) -> Result<ModelDescription> {
        let document =
            Document::parse(xml).map_err(|e| md_error(format!("not well-formed XML: {e}")))?;
        let root = document.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(md_error(format!(
                "the root element is <{}>, expected <fmiModelDescription>",
                root.tag_name().name()
            )));
        }
        let required = |attribute: &str| -> Result<String> {
            match root.attribute(attribute) {
                Some(value) if !value.trim().is_empty() => Ok(value.to_string()),
                Some(_) => Err(md_error(format!(
                    "<fmiModelDescription> attribute {attribute} is empty"
                ))),
                None => Err(md_error(format!(
                    "<fmiModelDescription> lacks the required attribute {attribute}"
                ))),
            }
        };
        let fmi_version = required("fmiVersion")?;
        if fmi_version.trim() != "2.0" && !fmi_version.trim().starts_with("2.0.") {
            return Err(md_error(format!(
                "fmiVersion=\"{fmi_version}\": this host reads FMI 2.0 only"
            )));
        }
        let model_name = required("modelName")?;
        let guid = required("guid")?;

        let cs = child(root, "CoSimulation").ok_or_else(|| {
            let me = if child(root, "ModelExchange").is_some() {
                " (it is a model-exchange FMU only)"
            } else {
                ""
            };
            md_error(format!(
                "no <CoSimulation> element: this host runs co-simulation FMUs{me}"
            ))
        })?;
        let model_identifier = match cs.attribute("modelIdentifier") {
            Some(id) if !id.trim().is_empty() => id.to_string(),
            _ => {
                return Err(md_error(
                    "<CoSimulation> lacks the required attribute modelIdentifier",
                ))
            }
        };
        let co_simulation = CoSimulation {
            model_identifier,
            needs_execution_tool: flag(cs, "needsExecutionTool")?,
            can_handle_variable_communication_step_size: flag(
                cs,
                "canHandleVariableCommunicationStepSize",
            )?,
            can_interpolate_inputs: flag(cs, "canInterpolateInputs")?,
            max_output_derivative_order: number(cs, "maxOutputDerivativeOrder")?.unwrap_or(0),
            can_run_asynchronuously: flag(cs, "canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: flag(
                cs,
                "canBeInstantiatedOnlyOncePerProcess",
            )?,
            can_not_use_memory_management_functions: flag(
                cs,
                "canNotUseMemoryManagementFunctions",
            )?,
            can_get_and_set_fmu_state: flag(cs, "canGetAndSetFMUstate")?,
            can_serialize_fmu_state: flag(cs, "canSerializeFMUstate")?,
            provides_directional_derivative: flag(cs, "providesDirectionalDerivative")?,
        };

        let default_experiment = match child(root, "DefaultExperiment") {
            None => None,
            Some(node) => Some(DefaultExperiment {
                start_time: number(node, "startTime")?,
                stop_time: number(node, "stopTime")?,
                tolerance: number(node, "tolerance")?,
                step_size: number(node, "stepSize")?,
            }),
        };

        // Units of declared Real types, for variables that name only a declaredType.
        let mut type_units = HashMap::new();
        if let Some(types) = child(root, "TypeDefinitions") {
            for simple in types
                .children()
                .filter(|c| c.is_element() && c.tag_name().name() == "SimpleType")
            {
                if let (Some(name), Some(real)) = (simple.attribute("name"), child(simple, "Real"))
                {
                    if let Some(unit) = real.attribute("unit") {
                        type_units.insert(name.to_string(), unit.to_string());
                    }
                }
            }
        }

        let mut variables = Vec::new();
        let mut by_name = HashMap::new();
        if let Some(list) = child(root, "ModelVariables") {
            for node in list
                .children()
                .filter(|c| c.is_element() && c.tag_name().name() == "ScalarVariable")
            {
                let variable = parse_variable(node, variables.len() + 1, &type_units)?;
                if by_name
                    .insert(variable.name.clone(), variables.len())
                    .is_some()
                {
                    return Err(md_error(format!(
                        "two ScalarVariables are named \"{}\"",
                        variable.name
                    )));
                }
                variables.push(variable);
            }
        } else {
            return Err(md_error("no <ModelVariables> element"));
        }

        Ok(ModelDescription {
            fmi_version,
            model_name,
            guid,
            description: root.attribute("description").map(str::to_string),
            generation_tool: root.attribute("generationTool").map(str::to_string),
            co_simulation,
            default_experiment,
            variables,
            by_name,
        })
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The variable called `name`, or an error naming it and the model.
    pub fn require(&self, name: &str) -> Result<&ScalarVariable> {
        self.variable(name).ok_or_else(|| {
            FmiError::Variable(format!(
                "{} has no variable named \"{name}\"",
                self.model_name
            ))
        })
    }

    /// The variables with causality `causality`, in document order.
    pub fn with_causality(&self, causality: Causality) -> impl Iterator<Item = &ScalarVariable> {
        self.variables
            .iter()
            .filter(move |v| v.causality == causality)
    }
}

fn parse_variable(
    node: Node,
    index: usize,
    type_units: &HashMap<String, String>,
) -> Result<ScalarVariable> {
    let name = node
        .attribute("name")
        .filter(|n| !n.is_empty())
        .ok_or_else(|| md_error(format!("ScalarVariable #{index} lacks a name")))?
        .to_string();
    let context = |what: String| md_error(format!("ScalarVariable \"{name}\": {what}"));
    let value_reference = match node.attribute("valueReference") {
        None => return Err(context("no valueReference".into())),
        Some(text) => text
            .trim()
            .parse::<u32>()
            .map_err(|_| context(format!("valueReference=\"{text}\" is not an unsigned int")))?,
    };
    let causality = match node.attribute("causality").unwrap_or("local") {
        "parameter" => Causality::Parameter,
        "calculatedParameter" => Causality::CalculatedParameter,
        "input" => Causality::Input,
        "output" => Causality::Output,
        "local" => Causality::Local,
        "independent" => Causality::Independent,
        other => return Err(context(format!("unknown causality \"{other}\""))),
    };
    let variability = match node.attribute("variability").unwrap_or("continuous") {
        "constant" => Variability::Constant,
        "fixed" => Variability::Fixed,
        "tunable" => Variability::Tunable,
        "discrete" => Variability::Discrete,
        "continuous" => Variability::Continuous,
        other => return Err(context(format!("unknown variability \"{other}\""))),
    };
    let initial = match node.attribute("initial") {
        None => None,
        Some("exact") => Some(Initial::Exact),
        Some("approx") => Some(Initial::Approx),
        Some("calculated") => Some(Initial::Calculated),
        Some(other) => return Err(context(format!("unknown initial \"{other}\""))),
    };
    let type_node = node
        .children()
        .find(|c| {
            c.is_element()
                && matches!(
                    c.tag_name().name(),
                    "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
                )
        })
        .ok_or_else(|| {
            context("no type element (Real, Integer, Boolean, String or Enumeration)".into())
        })?;
    let variable_type = match type_node.tag_name().name() {
        "Real" => VariableType::Real,
        "Integer" => VariableType::Integer,
        "Boolean" => VariableType::Boolean,
        "String" => VariableType::String,
        _ => VariableType::Enumeration,
    };
    let start = match type_node.attribute("start") {
        None => None,
        Some(text) => {
            let bad = || {
                context(format!(
                    "start=\"{text}\" is not a valid {}",
                    variable_type.name()
                ))
            };
            Some(match variable_type {
                VariableType::Real => Value::Real(text.trim().parse().map_err(|_| bad())?),
                VariableType::Integer => Value::Integer(text.trim().parse().map_err(|_| bad())?),
                VariableType::Enumeration => {
                    Value::Enumeration(text.trim().parse().map_err(|_| bad())?)
                }
                VariableType::Boolean => Value::Boolean(match text.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(bad()),
                }),
                VariableType::String => Value::String(text.to_string()),
            })
        }
    };
    let declared_type = type_node.attribute("declaredType").map(str::to_string);
    let unit = match variable_type {
        VariableType::Real => type_node.attribute("unit").map(str::to_string).or_else(|| {
            declared_type
                .as_ref()
                .and_then(|t| type_units.get(t).cloned())
        }),
        _ => None,
    };
    Ok(ScalarVariable {
        description: node.attribute("description").map(str::to_string),
        name,
        value_reference,
        causality,
        variability,
        initial,
        variable_type,
        start,
        unit,
        declared_type,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions><SimpleType name="Force"><Real unit="N"/></SimpleType></TypeDefinitions>
  <DefaultExperiment stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="f" valueReference="3" causality="input"><Real declaredType="Force" start="1.5"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="b" valueReference="1" causality="parameter" variability="fixed"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="2" causality="parameter" variability="fixed"><String start="a b"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn parses_variables_and_capabilities() {
        let md = ModelDescription::parse(MINIMAL).unwrap();
        assert_eq!(md.guid, "{g}");
        assert_eq!(md.co_simulation.model_identifier, "M");
        assert!(md.co_simulation.can_handle_variable_communication_step_size);
        assert_eq!(md.default_experiment.unwrap().step_size, Some(0.1));
        let f = md.variable("f").unwrap();
        assert_eq!(f.value_reference, 3);
        assert_eq!(f.causality, Causality::Input);
        assert_eq!(f.variability, Variability::Continuous);
        assert_eq!(f.unit.as_deref(), Some("N"));
        assert_eq!(f.start, Some(Value::Real(1.5)));
        assert_eq!(md.variable("b").unwrap().start, Some(Value::Boolean(true)));
        assert_eq!(
            md.variable("s").unwrap().start,
            Some(Value::String("a b".into()))
        );
        assert_eq!(md.with_causality(Causality::Parameter).count(), 2);
        assert!(md.require("nope").unwrap_err().to_string().contains("nope"));
    }

    #[test]
    fn clear_errors() {
        let cases = [
            ("<fmiModelDescription", "not well-formed XML"),
            (
                &MINIMAL.replace(" guid=\"{g}\"", ""),
                "lacks the required attribute guid",
            ),
            (&MINIMAL.replace("\"2.0\"", "\"3.0\""), "FMI 2.0 only"),
            (
                &MINIMAL.replace("CoSimulation", "ModelExchange"),
                "model-exchange FMU only",
            ),
            (
                &MINIMAL.replace("valueReference=\"3\"", "valueReference=\"x\""),
                "\"f\": valueReference=\"x\"",
            ),
            (
                &MINIMAL.replace("name=\"n\"", "name=\"f\""),
                "two ScalarVariables are named \"f\"",
            ),
        ];
        for (xml, expected) in cases {
            let error = ModelDescription::parse(xml).unwrap_err().to_string();
            assert!(error.contains(expected), "{expected:?} not in {error:?}");
        }
    }
}
