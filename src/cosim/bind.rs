//! An opened SSP system: the archive extracted, the SSD read, every component FMU opened with
//! our host, and everything the master needs resolved and checked once, before any FMU runs:
//!
//! - each component connector names a variable of its FMU whose causality matches the
//!   connector's kind (input ↔ input, output ↔ output, parameter ↔ parameter,
//!   calculatedParameter ↔ calculatedParameter) and whose type matches the connector's type
//!   element if one is given; two Real units that differ are refused (this master does no unit
//!   conversion);
//! - each connection runs from a component output or a system input to a component input or a
//!   system output, between equal types and units; an input has at most one connection;
//! - the components are ordered by their connections (Kahn's algorithm, ties in document
//!   order); a cycle is an error naming its components — this master has no fixed-point
//!   iteration for algebraic loops;
//! - parameter values (SSP 1.0 `ParameterBinding` semantics): component bindings name the
//!   FMU's variables, system bindings name `component.variable` (or a system connector);
//!   each binding's `prefix` is prepended; a later binding overrides an earlier one of the
//!   same level and system bindings override component bindings. Names that match nothing are
//!   ignored, as the standard says, and listed in [`CosimSystem::warnings`]; a value of the
//!   wrong type, or for an output, is an error.

use std::collections::BTreeMap;
use std::path::Path;

use super::ssd::{Component, ConnectorKind, ConnectorType, SystemStructure};
use crate::error::{Error, Result, ResultExt};
use crate::fmi::archive::{self, TempDir};
use crate::fmi::{Causality, Fmu, ModelDescription, Value, VariableType};

/// One end of a connection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Endpoint {
    /// Connector `connector` of the system itself.
    System(usize),
    /// Connector `connector` of component `component` (indices in document order).
    Component(usize, usize),
}

/// A resolved connection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Link {
    /// The driving end (a component output or a system input).
    pub from: Endpoint,
    /// The driven end (a component input or a system output).
    pub to: Endpoint,
}

/// A connector with the type and unit the master uses.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedConnector {
    /// The connector's (= the variable's) name.
    pub name: String,
    /// Its kind.
    pub kind: ConnectorKind,
    /// The variable's type (for a system connector: its type element, else that of the
    /// first component connector it is connected to).
    pub variable_type: VariableType,
    /// The Real unit, when known.
    pub unit: Option<String>,
}

/// An opened, checked SSP system (see the module documentation).
pub struct CosimSystem {
    /// The SSD.
    pub structure: SystemStructure,
    pub(super) fmus: Vec<Fmu>,
    pub(super) connectors: Vec<Vec<ResolvedConnector>>,
    pub(super) system_connectors: Vec<ResolvedConnector>,
    pub(super) links: Vec<Link>,
    pub(super) order: Vec<usize>,
    /// Per component: (variable, value) to set before initialisation.
    pub(super) parameters: Vec<Vec<(String, Value)>>,
    /// Initial values of system connectors from system bindings.
    pub(super) system_values: BTreeMap<usize, Value>,
    /// What was accepted but not used (parameter names that match nothing).
    pub warnings: Vec<String>,
    pub(super) dir: TempDir,
}

impl std::fmt::Debug for CosimSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CosimSystem")
            .field("name", &self.structure.name)
            .field("components", &self.component_names())
            .finish_non_exhaustive()
    }
}

/// A system the SSP describes that cannot be co-simulated as written ([`Error::InvalidInput`]).
fn err(message: impl Into<String>) -> Error {
    Error::InvalidInput(message.into())
}

fn connector_type_matches(declared: &ConnectorType, actual: VariableType) -> bool {
    matches!(
        (declared, actual),
        (ConnectorType::Real { .. }, VariableType::Real)
            | (ConnectorType::Integer, VariableType::Integer)
            | (ConnectorType::Boolean, VariableType::Boolean)
            | (ConnectorType::String, VariableType::String)
            | (ConnectorType::Enumeration { .. }, VariableType::Enumeration)
    )
}

fn declared_variable_type(t: &ConnectorType) -> Option<VariableType> {
    match t {
        ConnectorType::Real { .. } => Some(VariableType::Real),
        ConnectorType::Integer => Some(VariableType::Integer),
        ConnectorType::Boolean => Some(VariableType::Boolean),
        ConnectorType::String => Some(VariableType::String),
        ConnectorType::Enumeration { .. } => Some(VariableType::Enumeration),
        ConnectorType::Binary => None,
    }
}

fn resolve_component_connectors(
    component: &Component,
    md: &ModelDescription,
) -> Result<Vec<ResolvedConnector>> {
    component
        .connectors
        .iter()
        .map(|c| {
            let what = format!("connector {}.{}", component.name, c.name);
            let variable = md.variable(&c.name).ok_or_else(|| {
                err(format!(
                    "{what}: {} has no variable named \"{}\"",
                    md.model_name, c.name
                ))
            })?;
            let expected = match c.kind {
                ConnectorKind::Input => Causality::Input,
                ConnectorKind::Output => Causality::Output,
                ConnectorKind::Parameter => Causality::Parameter,
                ConnectorKind::CalculatedParameter => Causality::CalculatedParameter,
                ConnectorKind::Inout => {
                    return Err(err(format!(
                        "{what}: kind=\"inout\" is not supported (FMI 2.0 co-simulation has no inout variables)"
                    )))
                }
            };
            if variable.causality != expected {
                return Err(err(format!(
                    "{what}: kind=\"{}\" but the variable's causality is {:?}",
                    c.kind.name(),
                    variable.causality
                )));
            }
            let mut unit = variable.unit.clone();
            if let Some(declared) = &c.connector_type {
                if !connector_type_matches(declared, variable.variable_type) {
                    return Err(err(format!(
                        "{what}: the connector's type {declared:?} does not match the variable's {}",
                        variable.variable_type.name()
                    )));
                }
                if let ConnectorType::Real { unit: Some(u) } = declared {
                    match &variable.unit {
                        Some(v) if v != u => {
                            return Err(err(format!(
                                "{what}: unit \"{u}\" but the variable's unit is \"{v}\" (unit conversion is not supported)"
                            )))
                        }
                        _ => unit = Some(u.clone()),
                    }
                }
            }
            Ok(ResolvedConnector {
                name: c.name.clone(),
                kind: c.kind,
                variable_type: variable.variable_type,
                unit,
            })
        })
        .collect()
}

fn compatible(a: VariableType, b: VariableType) -> bool {
    a == b
        || matches!(
            (a, b),
            (VariableType::Integer, VariableType::Enumeration)
                | (VariableType::Enumeration, VariableType::Integer)
        )
}

impl CosimSystem {
    /// Opens the `.ssp` at `path` (see the module documentation for what is checked).
    pub fn open(path: &Path) -> Result<CosimSystem> {
        let dir = archive::extract(path).map_err(|e| match e {
            crate::fmi::FmiError::Archive { reason, .. } => {
                err(format!("invalid SSP archive {}: {reason}", path.display()))
            }
            other => Error::Fmi(other),
        })?;
        let ssd_path = dir.path().join("SystemStructure.ssd");
        let text = std::fs::read_to_string(&ssd_path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                err(format!(
                    "{}: no SystemStructure.ssd at the archive's root (not an SSP)",
                    path.display()
                ))
            } else {
                Error::Fmi(crate::fmi::FmiError::Io {
                    path: "SystemStructure.ssd".into(),
                    source: e,
                })
                .context(path.display().to_string())
            }
        })?;
        let structure = SystemStructure::parse(&text)?;
        if structure.system.components.is_empty() {
            return Err(err(format!(
                "system \"{}\" has no components",
                structure.system.name
            )));
        }
        let mut fmus = Vec::new();
        let mut connectors = Vec::new();
        for component in &structure.system.components {
            let fmu_path = dir.path().join(&component.source);
            if !fmu_path.is_file() {
                return Err(err(format!(
                    "component \"{}\": source {} is not in the archive",
                    component.name, component.source
                )));
            }
            let fmu = Fmu::open(&fmu_path)
                .with_context(|| format!("component \"{}\"", component.name))?;
            connectors.push(resolve_component_connectors(
                component,
                fmu.model_description(),
            )?);
            fmus.push(fmu);
        }
        let mut system = CosimSystem {
            system_connectors: Vec::new(),
            links: Vec::new(),
            order: Vec::new(),
            parameters: vec![Vec::new(); fmus.len()],
            system_values: BTreeMap::new(),
            warnings: Vec::new(),
            structure,
            fmus,
            connectors,
            dir,
        };
        system.resolve_links()?;
        system.order = system.dependency_order()?;
        let sets = system.load_parameter_sets(path)?;
        system.resolve_parameters(&sets)?;
        Ok(system)
    }

    /// The component names in document order.
    pub fn component_names(&self) -> Vec<String> {
        self.structure
            .system
            .components
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    /// The component names in the order the master steps them.
    pub fn step_order(&self) -> Vec<String> {
        self.order
            .iter()
            .map(|&i| self.structure.system.components[i].name.clone())
            .collect()
    }

    /// The opened FMUs, in document order.
    pub fn fmus(&self) -> &[Fmu] {
        &self.fmus
    }

    /// The resolved connections.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The column names of a result row (after `time`): every component connector as
    /// `component.connector` (document order), then the system's connectors by name.
    pub fn columns(&self) -> Vec<String> {
        let mut columns = Vec::new();
        for (component, list) in self
            .structure
            .system
            .components
            .iter()
            .zip(&self.connectors)
        {
            for c in list {
                columns.push(format!("{}.{}", component.name, c.name));
            }
        }
        columns.extend(self.system_connectors.iter().map(|c| c.name.clone()));
        columns
    }

    pub(super) fn connector(&self, end: Endpoint) -> &ResolvedConnector {
        match end {
            Endpoint::System(k) => &self.system_connectors[k],
            Endpoint::Component(i, k) => &self.connectors[i][k],
        }
    }

    /// A connector's display name.
    pub fn endpoint_name(&self, end: Endpoint) -> String {
        match end {
            Endpoint::System(k) => format!("system connector {}", self.system_connectors[k].name),
            Endpoint::Component(i, k) => format!(
                "{}.{}",
                self.structure.system.components[i].name, self.connectors[i][k].name
            ),
        }
    }

    fn find_endpoint(&self, element: Option<&str>, connector: &str) -> Result<Endpoint> {
        match element {
            None => self
                .structure
                .system
                .connectors
                .iter()
                .position(|c| c.name == connector)
                .map(Endpoint::System)
                .ok_or_else(|| err(format!("the system has no connector \"{connector}\""))),
            Some(element) => {
                let i = self
                    .structure
                    .system
                    .components
                    .iter()
                    .position(|c| c.name == element)
                    .ok_or_else(|| err(format!("the system has no element \"{element}\"")))?;
                self.connectors[i]
                    .iter()
                    .position(|c| c.name == connector)
                    .map(|k| Endpoint::Component(i, k))
                    .ok_or_else(|| {
                        err(format!(
                            "component \"{element}\" has no connector \"{connector}\""
                        ))
                    })
            }
        }
    }

    fn resolve_links(&mut self) -> Result<()> {
        let system = &self.structure.system;
        // System connectors: type from their element, else from what they connect to.
        let mut system_types: Vec<Option<(VariableType, Option<String>)>> = system
            .connectors
            .iter()
            .map(|c| {
                c.connector_type.as_ref().and_then(|t| {
                    let unit = match t {
                        ConnectorType::Real { unit } => unit.clone(),
                        _ => None,
                    };
                    declared_variable_type(t).map(|v| (v, unit))
                })
            })
            .collect();
        let mut links = Vec::new();
        for (index, c) in system.connections.iter().enumerate() {
            let what = format!(
                "connection {} ({}.{} → {}.{})",
                index + 1,
                c.start_element.as_deref().unwrap_or(&system.name),
                c.start_connector,
                c.end_element.as_deref().unwrap_or(&system.name),
                c.end_connector
            );
            let from = self
                .find_endpoint(c.start_element.as_deref(), &c.start_connector)
                .context(what.as_str())?;
            let to = self
                .find_endpoint(c.end_element.as_deref(), &c.end_connector)
                .context(what.as_str())?;
            let kind_of = |end: Endpoint| match end {
                Endpoint::System(k) => (true, system.connectors[k].kind),
                Endpoint::Component(i, k) => (false, self.connectors[i][k].kind),
            };
            let ok_from = matches!(
                kind_of(from),
                (false, ConnectorKind::Output)
                    | (false, ConnectorKind::CalculatedParameter)
                    | (true, ConnectorKind::Input)
                    | (true, ConnectorKind::Parameter)
            );
            let ok_to = matches!(
                kind_of(to),
                (false, ConnectorKind::Input) | (true, ConnectorKind::Output)
            );
            if !ok_from || !ok_to {
                return Err(err(format!(
                    "{what}: a connection runs from a component output or a system input to a component input or a system output (here {} → {})",
                    kind_of(from).1.name(),
                    kind_of(to).1.name()
                )));
            }
            if links.iter().any(|l: &Link| l.to == to) {
                return Err(err(format!(
                    "{what}: {} is driven by two connections",
                    self.endpoint_name(to)
                )));
            }
            links.push(Link { from, to });
        }
        // Infer the types of untyped system connectors from their links.
        for link in &links {
            for (sys, other) in [(link.from, link.to), (link.to, link.from)] {
                if let (Endpoint::System(k), Endpoint::Component(i, j)) = (sys, other) {
                    if system_types[k].is_none() {
                        let c = &self.connectors[i][j];
                        system_types[k] = Some((c.variable_type, c.unit.clone()));
                    }
                }
            }
        }
        self.system_connectors = system
            .connectors
            .iter()
            .zip(system_types)
            .map(|(c, t)| {
                let (variable_type, unit) = t.ok_or_else(|| {
                    err(format!(
                        "system connector \"{}\": no type element and no connection to take one from",
                        c.name
                    ))
                })?;
                Ok(ResolvedConnector { name: c.name.clone(), kind: c.kind, variable_type, unit })
            })
            .collect::<Result<_>>()?;
        for (index, link) in links.iter().enumerate() {
            let (a, b) = (self.connector(link.from), self.connector(link.to));
            let what = format!(
                "connection {} ({} → {})",
                index + 1,
                self.endpoint_name(link.from),
                self.endpoint_name(link.to)
            );
            if !compatible(a.variable_type, b.variable_type) {
                return Err(err(format!(
                    "{what}: {} → {} (types differ)",
                    a.variable_type.name(),
                    b.variable_type.name()
                )));
            }
            if let (Some(ua), Some(ub)) = (&a.unit, &b.unit) {
                if ua != ub {
                    return Err(err(format!(
                        "{what}: unit \"{ua}\" → \"{ub}\" (unit conversion is not supported)"
                    )));
                }
            }
        }
        self.links = links;
        Ok(())
    }

    /// Kahn's algorithm over component → component links, ties in document order.
    fn dependency_order(&self) -> Result<Vec<usize>> {
        let n = self.fmus.len();
        let mut edges = vec![std::collections::BTreeSet::new(); n];
        for link in &self.links {
            if let (Endpoint::Component(a, _), Endpoint::Component(b, _)) = (link.from, link.to) {
                edges[a].insert(b);
            }
        }
        let mut indegree = vec![0usize; n];
        for targets in &edges {
            for &b in targets {
                indegree[b] += 1;
            }
        }
        let mut order = Vec::with_capacity(n);
        let mut done = vec![false; n];
        while let Some(next) = (0..n).find(|&i| !done[i] && indegree[i] == 0) {
            done[next] = true;
            order.push(next);
            for &b in &edges[next] {
                indegree[b] -= 1;
            }
        }
        if order.len() < n {
            let names: Vec<&str> = (0..n)
                .filter(|&i| !done[i])
                .map(|i| self.structure.system.components[i].name.as_str())
                .collect();
            return Err(err(format!(
                "the connections form a cycle through components {} (algebraic loops are not supported: this master steps components in dependency order)",
                names.join(", ")
            )));
        }
        Ok(order)
    }
}
