//! Reading `SystemStructure.ssd` (SSP 1.0, "System Structure and Parameterization", Modelica
//! Association 2019, the SSD schema `SystemStructureDescription.xsd`) and parameter values
//! `.ssv` (`SystemStructureParameterValues.xsd`) with roxmltree.
//!
//! What is read: the root `ssd:SystemStructureDescription` (`version` 1.x, `name`), its one
//! `ssd:System` with `Connectors` (name, `kind`, the optional type element of `ssc:GTypeChoice`
//! with a Real's `unit`), `Elements` of `ssd:Component` (`source`, `type`, `implementation`,
//! connectors, parameter bindings), `Connections` (`startElement`/`startConnector` →
//! `endElement`/`endConnector`, an absent element meaning the system itself),
//! `ParameterBindings` (a `source` .ssv file or inline `ssv:ParameterSet`, with `prefix`), and
//! `DefaultExperiment` (`startTime`, `stopTime`). Geometry, graphical elements and annotations
//! are ignored. What a co-simulation of FMUs cannot honour without more machinery is refused
//! with a one-line [`Error`] naming it: nested systems, signal dictionaries, components
//! that are not FMUs, model-exchange implementation, connection transformations, parameter
//! mappings, `sourceBase="component"`, URIs with a scheme, and (in the master) unit conversion.

use roxmltree::{Document, Node};

use crate::error::{Error, Result, ResultExt};
use crate::fmi::Value;

/// The SSD namespace (SSP 1.0, also used by 1.x).
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// The common namespace (types, units, annotations).
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// The parameter-values namespace.
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// `kind` of a connector (SSD `TConnectors`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConnectorKind {
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `inout` (acausal; not runnable in a co-simulation master).
    Inout,
}

impl ConnectorKind {
    /// The attribute value.
    pub fn name(self) -> &'static str {
        match self {
            ConnectorKind::Input => "input",
            ConnectorKind::Output => "output",
            ConnectorKind::Parameter => "parameter",
            ConnectorKind::CalculatedParameter => "calculatedParameter",
            ConnectorKind::Inout => "inout",
        }
    }
}

/// The type element of a connector (`ssc:GTypeChoice`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ConnectorType {
    /// `ssc:Real` with its optional `unit`.
    Real {
        /// `unit`.
        unit: Option<String>,
    },
    /// `ssc:Integer`.
    Integer,
    /// `ssc:Boolean`.
    Boolean,
    /// `ssc:String`.
    String,
    /// `ssc:Enumeration` with the enumeration's `name`.
    Enumeration {
        /// `name`.
        name: String,
    },
    /// `ssc:Binary`.
    Binary,
}

/// One connector of a component or of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    /// `name`: for an FMU, the variable name.
    pub name: String,
    /// `kind`.
    pub kind: ConnectorKind,
    /// The type element, if given (optional in SSP 1.0).
    pub connector_type: Option<ConnectorType>,
}

/// A connection (SSD `Connection`); `None` elements are the system's own connectors.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    /// `startElement`.
    pub start_element: Option<String>,
    /// `startConnector`.
    pub start_connector: String,
    /// `endElement`.
    pub end_element: Option<String>,
    /// `endConnector`.
    pub end_connector: String,
}

/// One parameter of an `ssv:ParameterSet`.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// `name` (hierarchical at the system level: `component.variable`).
    pub name: String,
    /// The value, typed by its element.
    pub value: Value,
    /// The `unit` of a Real value, if given.
    pub unit: Option<String>,
}

/// An `ssv:ParameterSet`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSet {
    /// `name`.
    pub name: String,
    /// The parameters in document order.
    pub parameters: Vec<Parameter>,
}

/// Where a binding's values come from.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterSource {
    /// `source`: an .ssv file, relative to the SSD.
    File(String),
    /// Inline `ParameterValues/ssv:ParameterSet`.
    Inline(ParameterSet),
}

/// A `ParameterBinding` of a component or of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterBinding {
    /// The values.
    pub source: ParameterSource,
    /// `prefix`, prepended to every name of the set.
    pub prefix: String,
}

/// An `ssd:Component` (an FMU).
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// `name`, unique in the system.
    pub name: String,
    /// `source`: the .fmu, relative to the SSD.
    pub source: String,
    /// The connectors.
    pub connectors: Vec<Connector>,
    /// The parameter bindings, in document order.
    pub parameter_bindings: Vec<ParameterBinding>,
}

/// The one `ssd:System`.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// `name`.
    pub name: String,
    /// The system's own connectors.
    pub connectors: Vec<Connector>,
    /// The components in document order.
    pub components: Vec<Component>,
    /// The connections in document order.
    pub connections: Vec<Connection>,
    /// The system-level parameter bindings.
    pub parameter_bindings: Vec<ParameterBinding>,
}

/// `DefaultExperiment` of the SSD (times in s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SspDefaultExperiment {
    /// `startTime` (s).
    pub start_time_s: Option<f64>,
    /// `stopTime` (s).
    pub stop_time_s: Option<f64>,
}

/// A parsed `SystemStructure.ssd`.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemStructure {
    /// `name`.
    pub name: String,
    /// `version` (1.x).
    pub version: String,
    /// The system.
    pub system: System,
    /// The default experiment, if given.
    pub default_experiment: Option<SspDefaultExperiment>,
}

/// An SSD or SSV this reader refuses ([`Error::InvalidInput`]).
fn err(message: impl Into<String>) -> Error {
    Error::InvalidInput(message.into())
}

fn elements<'a, 'input: 'a>(node: Node<'a, 'input>) -> impl Iterator<Item = Node<'a, 'input>> + 'a {
    node.children().filter(|c| c.is_element())
}

fn child<'a, 'input>(node: Node<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
    elements(node).find(|c| c.tag_name().name() == name)
}

fn required<'a>(node: Node<'a, '_>, attribute: &str) -> Result<&'a str> {
    node.attribute(attribute).ok_or_else(|| {
        err(format!(
            "<{}> lacks the required attribute {attribute}",
            node.tag_name().name()
        ))
    })
}

fn number(node: Node, attribute: &str) -> Result<Option<f64>> {
    match node.attribute(attribute) {
        None => Ok(None),
        Some(text) => match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(err(format!(
                "<{}> {attribute}=\"{text}\" is not a finite number",
                node.tag_name().name()
            ))),
        },
    }
}

fn check_namespace(node: Node, expected: &str, file: &str) -> Result<()> {
    match node.tag_name().namespace() {
        Some(ns) if ns == expected => Ok(()),
        other => Err(err(format!(
            "{file}: <{}> is in namespace {:?}, expected {expected}",
            node.tag_name().name(),
            other.unwrap_or("(none)")
        ))),
    }
}

fn check_version(node: Node, file: &str) -> Result<String> {
    let version = required(node, "version")?.trim().to_string();
    let ok = version
        .strip_prefix("1.")
        .is_some_and(|rest| rest.starts_with(|c: char| c.is_ascii_digit()));
    if ok {
        Ok(version)
    } else {
        Err(err(format!(
            "{file}: version=\"{version}\" is not supported (this master reads SSP 1.x)"
        )))
    }
}

impl SystemStructure {
    /// Parses the text of a `SystemStructure.ssd`.
    pub fn parse(xml: &str) -> Result<SystemStructure> {
        const FILE: &str = "SystemStructure.ssd";
        let document =
            Document::parse(xml).map_err(|e| err(format!("{FILE}: not well-formed XML: {e}")))?;
        let root = document.root_element();
        if root.tag_name().name() != "SystemStructureDescription" {
            return Err(err(format!(
                "{FILE}: the root element is <{}>, expected <ssd:SystemStructureDescription>",
                root.tag_name().name()
            )));
        }
        check_namespace(root, NS_SSD, FILE)?;
        let version = check_version(root, FILE)?;
        let name = required(root, "name")?.to_string();
        let system_node =
            child(root, "System").ok_or_else(|| err(format!("{FILE}: no <ssd:System> element")))?;
        let system = parse_system(system_node).context(FILE)?;
        let default_experiment = child(root, "DefaultExperiment")
            .map(|node| {
                Ok::<_, Error>(SspDefaultExperiment {
                    start_time_s: number(node, "startTime")?,
                    stop_time_s: number(node, "stopTime")?,
                })
            })
            .transpose()
            .context(FILE)?;
        Ok(SystemStructure {
            name,
            version,
            system,
            default_experiment,
        })
    }

    /// The component called `name`.
    pub fn component(&self, name: &str) -> Option<&Component> {
        self.system.components.iter().find(|c| c.name == name)
    }
}

fn parse_system(node: Node) -> Result<System> {
    let name = required(node, "name")?.to_string();
    let mut components: Vec<Component> = Vec::new();
    let mut connections = Vec::new();
    for part in elements(node) {
        match part.tag_name().name() {
            "SignalDictionaries" => {
                return Err(err(format!(
                    "system \"{name}\": signal dictionaries are not supported"
                )))
            }
            "Elements" => {
                for element in elements(part) {
                    let element_name = element.attribute("name").unwrap_or("?");
                    match element.tag_name().name() {
                        "Component" => {
                            let component = parse_component(element)?;
                            if components.iter().any(|c| c.name == component.name) {
                                return Err(err(format!(
                                    "two elements are named \"{}\"",
                                    component.name
                                )));
                            }
                            components.push(component);
                        }
                        "System" => {
                            return Err(err(format!(
                                "nested systems are not supported (system \"{element_name}\" inside \"{name}\")"
                            )))
                        }
                        "SignalDictionaryReference" => {
                            return Err(err(format!(
                                "signal dictionaries are not supported (SignalDictionaryReference \"{element_name}\")"
                            )))
                        }
                        other => {
                            return Err(err(format!("unknown element <{other}> in <Elements>")))
                        }
                    }
                }
            }
            "Connections" => {
                for (index, c) in elements(part)
                    .filter(|c| c.tag_name().name() == "Connection")
                    .enumerate()
                {
                    connections.push(parse_connection(c, index + 1)?);
                }
            }
            _ => {}
        }
    }
    Ok(System {
        connectors: parse_connectors(node, &format!("system \"{name}\""))?,
        parameter_bindings: parse_bindings(node, &format!("system \"{name}\""))?,
        name,
        components,
        connections,
    })
}

fn parse_component(node: Node) -> Result<Component> {
    let name = required(node, "name")?.to_string();
    let what = format!("component \"{name}\"");
    let source = required(node, "source").context(what.as_str())?.to_string();
    let kind = node
        .attribute("type")
        .unwrap_or("application/x-fmu-sharedlibrary");
    if kind != "application/x-fmu-sharedlibrary" {
        return Err(err(format!(
            "{what}: type=\"{kind}\" is not supported (only FMUs, application/x-fmu-sharedlibrary; nested SSPs are not)"
        )));
    }
    match node.attribute("implementation").unwrap_or("any") {
        "any" | "CoSimulation" => {}
        other => {
            return Err(err(format!(
                "{what}: implementation=\"{other}\" is not supported (co-simulation FMUs only)"
            )))
        }
    }
    check_relative(&source).with_context(|| format!("{what}: source"))?;
    Ok(Component {
        connectors: parse_connectors(node, &what)?,
        parameter_bindings: parse_bindings(node, &what)?,
        name,
        source,
    })
}

/// Accepts a relative URI reference without a scheme or fragment (a path inside the .ssp).
fn check_relative(uri: &str) -> Result<()> {
    if uri.is_empty() {
        return Err(err("empty"));
    }
    if let Some(colon) = uri.find(':') {
        if !uri[..colon].contains('/') {
            return Err(err(format!(
                "\"{uri}\" has a URI scheme; only paths relative to the SSD are supported"
            )));
        }
    }
    if uri.contains('#') {
        return Err(err(format!(
            "\"{uri}\" has a fragment; only whole files are supported"
        )));
    }
    if uri.starts_with('/') {
        return Err(err(format!(
            "\"{uri}\" is absolute; only relative paths are supported"
        )));
    }
    Ok(())
}

fn parse_connectors(node: Node, what: &str) -> Result<Vec<Connector>> {
    let Some(list) = child(node, "Connectors") else {
        return Ok(Vec::new());
    };
    let mut connectors: Vec<Connector> = Vec::new();
    for c in elements(list).filter(|c| c.tag_name().name() == "Connector") {
        let name = required(c, "name").context(what)?.to_string();
        let kind = match required(c, "kind").context(what)? {
            "input" => ConnectorKind::Input,
            "output" => ConnectorKind::Output,
            "parameter" => ConnectorKind::Parameter,
            "calculatedParameter" => ConnectorKind::CalculatedParameter,
            "inout" => ConnectorKind::Inout,
            other => {
                return Err(err(format!(
                    "{what}: connector \"{name}\" has unknown kind=\"{other}\""
                )))
            }
        };
        let connector_type = elements(c).find_map(|t| match t.tag_name().name() {
            "Real" => Some(ConnectorType::Real {
                unit: t.attribute("unit").map(str::to_string),
            }),
            "Integer" => Some(ConnectorType::Integer),
            "Boolean" => Some(ConnectorType::Boolean),
            "String" => Some(ConnectorType::String),
            "Enumeration" => Some(ConnectorType::Enumeration {
                name: t.attribute("name").unwrap_or_default().to_string(),
            }),
            "Binary" => Some(ConnectorType::Binary),
            _ => None,
        });
        if connectors.iter().any(|o| o.name == name) {
            return Err(err(format!("{what}: two connectors are named \"{name}\"")));
        }
        connectors.push(Connector {
            name,
            kind,
            connector_type,
        });
    }
    Ok(connectors)
}

fn parse_connection(node: Node, index: usize) -> Result<Connection> {
    let what = format!("connection {index}");
    if let Some(t) = elements(node).find(|t| t.tag_name().name().ends_with("Transformation")) {
        return Err(err(format!(
            "{what}: <{}> is not supported (connections copy values unchanged)",
            t.tag_name().name()
        )));
    }
    let attr = |a: &str| required(node, a).context(what.as_str());
    let element = |a: &str| {
        node.attribute(a)
            .filter(|s| !s.is_empty())
            .map(str::to_string)
    };
    Ok(Connection {
        start_element: element("startElement"),
        start_connector: attr("startConnector")?.to_string(),
        end_element: element("endElement"),
        end_connector: attr("endConnector")?.to_string(),
    })
}

fn parse_bindings(node: Node, what: &str) -> Result<Vec<ParameterBinding>> {
    let Some(list) = child(node, "ParameterBindings") else {
        return Ok(Vec::new());
    };
    let mut bindings = Vec::new();
    for b in elements(list).filter(|b| b.tag_name().name() == "ParameterBinding") {
        let kind = b
            .attribute("type")
            .unwrap_or("application/x-ssp-parameter-set");
        if kind != "application/x-ssp-parameter-set" {
            return Err(err(format!(
                "{what}: parameter binding type=\"{kind}\" is not supported (only .ssv parameter sets)"
            )));
        }
        if b.attribute("sourceBase").unwrap_or("SSD") != "SSD" {
            return Err(err(format!(
                "{what}: parameter binding sourceBase=\"component\" is not supported"
            )));
        }
        if child(b, "ParameterMapping").is_some() {
            return Err(err(format!(
                "{what}: parameter mappings (ParameterMapping) are not supported"
            )));
        }
        let inline = child(b, "ParameterValues")
            .and_then(|values| elements(values).find(|s| s.tag_name().name() == "ParameterSet"));
        let source = match (b.attribute("source"), inline) {
            (Some(source), None) => {
                check_relative(source)
                    .with_context(|| format!("{what}: parameter binding source"))?;
                ParameterSource::File(source.to_string())
            }
            (None, Some(set)) => ParameterSource::Inline(
                parse_parameter_set_node(set, "inline ParameterSet").context(what)?,
            ),
            (Some(_), Some(_)) => {
                return Err(err(format!(
                    "{what}: a parameter binding has both a source and inline ParameterValues"
                )))
            }
            (None, None) => {
                return Err(err(format!(
                    "{what}: a parameter binding has neither a source nor inline ParameterValues"
                )))
            }
        };
        bindings.push(ParameterBinding {
            source,
            prefix: b.attribute("prefix").unwrap_or_default().to_string(),
        });
    }
    Ok(bindings)
}

impl ParameterSet {
    /// Parses the text of an `.ssv` file (`file` names it in errors).
    pub fn parse(xml: &str, file: &str) -> Result<ParameterSet> {
        let document =
            Document::parse(xml).map_err(|e| err(format!("{file}: not well-formed XML: {e}")))?;
        let root = document.root_element();
        if root.tag_name().name() != "ParameterSet" {
            return Err(err(format!(
                "{file}: the root element is <{}>, expected <ssv:ParameterSet>",
                root.tag_name().name()
            )));
        }
        check_namespace(root, NS_SSV, file)?;
        check_version(root, file)?;
        parse_parameter_set_node(root, file)
    }
}

fn parse_parameter_set_node(node: Node, file: &str) -> Result<ParameterSet> {
    let name = node.attribute("name").unwrap_or_default().to_string();
    let mut parameters = Vec::new();
    if let Some(list) = child(node, "Parameters") {
        for p in elements(list).filter(|p| p.tag_name().name() == "Parameter") {
            let pname = required(p, "name").context(file)?.to_string();
            let bad = |what: String| err(format!("{file}: parameter \"{pname}\": {what}"));
            let typed = elements(p)
                .find(|t| t.tag_name().name() != "Annotations")
                .ok_or_else(|| bad("no value element".into()))?;
            let text = required(typed, "value")
                .with_context(|| format!("{file}: parameter \"{pname}\""))?;
            let invalid = |t: &str| bad(format!("value=\"{text}\" is not a valid {t}"));
            let (value, unit) = match typed.tag_name().name() {
                "Real" => {
                    let v: f64 = text.trim().parse().map_err(|_| invalid("Real"))?;
                    (Value::Real(v), typed.attribute("unit").map(str::to_string))
                }
                "Integer" => (
                    Value::Integer(text.trim().parse().map_err(|_| invalid("Integer"))?),
                    None,
                ),
                "Boolean" => (
                    Value::Boolean(match text.trim() {
                        "true" | "1" => true,
                        "false" | "0" => false,
                        _ => return Err(invalid("Boolean")),
                    }),
                    None,
                ),
                "String" => (Value::String(text.to_string()), None),
                "Enumeration" => return Err(bad(
                    "Enumeration values (by item name) are not supported; give the Integer value"
                        .into(),
                )),
                "Binary" => return Err(bad("Binary values are not supported".into())),
                other => return Err(bad(format!("unknown value element <{other}>"))),
            };
            parameters.push(Parameter {
                name: pname,
                value,
                unit,
            });
        }
    }
    Ok(ParameterSet { name, parameters })
}
