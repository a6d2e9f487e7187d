//! Writing an SSP 1.0 archive from FMI 2.0 co-simulation `.fmu` files: `CurveToStability.ssp`
//! for `corrugation fmu` ([`write_curve_to_stability`]) and any system of that shape
//! ([`write_system`]).
//!
//! The archive holds `SystemStructure.ssd` at its root, every FMU as `resources/<FMU file
//! name>` and the start values as `resources/<system name>.ssv`, bound at the system level
//! (names `component.variable`). Each component gets a connector for every variable of
//! causality input, output, parameter and calculatedParameter of its modelDescription.xml
//! (type element and Real unit from the variable; an Enumeration's connector has no type
//! element, which SSP 1.0 allows, since the SSD then needs no enumeration definitions), and
//! the SSD's `Units` carry the base units of the connectors' units from the FMUs'
//! `UnitDefinitions`. The connections join every output to every input of the same name in
//! another component (equal types required; an input that two components' outputs name is an
//! error).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::ssd::{NS_SSC, NS_SSD, NS_SSV};
use crate::error::{Error, Result, ResultExt};
use crate::fmi::archive::{read_entries, write_zip};
use crate::fmi::{Causality, ModelDescription, Value, VariableType};

/// A component of a system to write.
#[derive(Debug, Clone, PartialEq)]
pub struct SspComponent {
    /// The component (instance) name.
    pub name: String,
    /// The `.fmu` file.
    pub fmu: PathBuf,
}

/// A system to write.
#[derive(Debug, Clone, PartialEq)]
pub struct SspSpec {
    /// The SSD's and the system's name.
    pub name: String,
    /// The components, in the order written.
    pub components: Vec<SspComponent>,
    /// Start values as (`component.variable`, value); each must name a parameter or input.
    pub start_values: Vec<(String, Value)>,
    /// `DefaultExperiment startTime` (s).
    pub start_time_s: f64,
    /// `DefaultExperiment stopTime` (s).
    pub stop_time_s: f64,
}

/// What [`write_system`] wrote.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SspReport {
    /// The archive.
    pub ssp: PathBuf,
    /// The connections as (`component.output`, `component.input`).
    pub connections: Vec<(String, String)>,
    /// The number of connectors of all components.
    pub connectors: usize,
    /// The archive's size (bytes).
    pub bytes: u64,
}

/// The file name `corrugation fmu` writes the system under, beside the FMUs.
pub const SSP_FILE_NAME: &str = "CurveToStability.ssp";

/// The component names of `CurveToStability.ssp`.
pub const CURVING_COMPONENT: &str = "curving";
/// See [`CURVING_COMPONENT`].
pub const STABILITY_COMPONENT: &str = "stability";

/// The paper's curve as start values of the curving FMU's inputs: R = 300 m, cant 0.1 m,
/// v = 70 km/h = 70/3.6 m/s (docs/paper-comparison.md); the same speed for the stability
/// FMU's `speed` input, which no connection drives (`speed` is an input of both FMUs).
pub fn paper_curve_start_values() -> Vec<(String, Value)> {
    vec![
        (format!("{CURVING_COMPONENT}.radius"), Value::Real(300.0)),
        (format!("{CURVING_COMPONENT}.cant"), Value::Real(0.1)),
        (
            format!("{CURVING_COMPONENT}.speed"),
            Value::Real(70.0 / 3.6),
        ),
        (
            format!("{STABILITY_COMPONENT}.speed"),
            Value::Real(70.0 / 3.6),
        ),
    ]
}

/// Writes `CurveToStability.ssp` at `out`: the curving FMU (component `curving`) feeding the
/// stability FMU (component `stability`) through their same-named variables, started at the
/// paper's curve ([`paper_curve_start_values`]), DefaultExperiment 0 … 1 s.
pub fn write_curve_to_stability(
    curving_fmu: &Path,
    stability_fmu: &Path,
    out: &Path,
) -> Result<SspReport> {
    write_system(
        &SspSpec {
            name: "CurveToStability".into(),
            components: vec![
                SspComponent {
                    name: CURVING_COMPONENT.into(),
                    fmu: curving_fmu.to_path_buf(),
                },
                SspComponent {
                    name: STABILITY_COMPONENT.into(),
                    fmu: stability_fmu.to_path_buf(),
                },
            ],
            start_values: paper_curve_start_values(),
            start_time_s: 0.0,
            stop_time_s: 1.0,
        },
        out,
    )
}

/// XML attribute escaping.
fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            c => out.push(c),
        }
    }
    out
}

struct Loaded {
    name: String,
    file_name: String,
    bytes: Vec<u8>,
    md: ModelDescription,
    /// Unit name → the BaseUnit element's attributes.
    units: BTreeMap<String, Vec<(String, String)>>,
}

fn load(component: &SspComponent) -> Result<Loaded> {
    let what = format!("{} ({})", component.name, component.fmu.display());
    let bytes =
        std::fs::read(&component.fmu).map_err(|e| Error::InvalidInput(format!("{what}: {e}")))?;
    let entries = read_entries(&component.fmu).context(what.as_str())?;
    let xml = entries
        .iter()
        .find(|(n, _)| n == "modelDescription.xml")
        .map(|(_, b)| String::from_utf8_lossy(b).into_owned())
        .ok_or_else(|| Error::InvalidInput(format!("{what}: no modelDescription.xml")))?;
    let md = ModelDescription::parse(&xml).context(what.as_str())?;
    let mut units = BTreeMap::new();
    let document = roxmltree::Document::parse(&xml)
        .map_err(|e| Error::InvalidInput(format!("{what}: {e}")))?;
    for unit in document.descendants().filter(|n| {
        n.has_tag_name("Unit")
            && n.parent()
                .is_some_and(|p| p.has_tag_name("UnitDefinitions"))
    }) {
        if let (Some(name), Some(base)) = (
            unit.attribute("name"),
            unit.children().find(|c| c.has_tag_name("BaseUnit")),
        ) {
            let attributes = base
                .attributes()
                .map(|a| (a.name().to_string(), a.value().to_string()))
                .collect();
            units.insert(name.to_string(), attributes);
        }
    }
    let file_name = component
        .fmu
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| Error::InvalidInput(format!("{what}: not a file name")))?;
    Ok(Loaded {
        name: component.name.clone(),
        file_name,
        bytes,
        md,
        units,
    })
}

fn connector_causalities(c: Causality) -> Option<&'static str> {
    match c {
        Causality::Input => Some("input"),
        Causality::Output => Some("output"),
        Causality::Parameter => Some("parameter"),
        Causality::CalculatedParameter => Some("calculatedParameter"),
        Causality::Local | Causality::Independent => None,
    }
}

fn value_element(value: &Value, unit: Option<&str>) -> String {
    match value {
        Value::Real(v) => match unit {
            Some(u) => format!("<ssv:Real value=\"{v}\" unit=\"{}\"/>", esc(u)),
            None => format!("<ssv:Real value=\"{v}\"/>"),
        },
        Value::Integer(v) | Value::Enumeration(v) => format!("<ssv:Integer value=\"{v}\"/>"),
        Value::Boolean(v) => format!("<ssv:Boolean value=\"{v}\"/>"),
        Value::String(v) => format!("<ssv:String value=\"{}\"/>", esc(v)),
    }
}

/// Writes the system `spec` as an .ssp at `out` (module documentation).
pub fn write_system(spec: &SspSpec, out: &Path) -> Result<SspReport> {
    if spec.components.is_empty() {
        return Err(Error::InvalidInput(
            "a system needs at least one component".into(),
        ));
    }
    if !(spec.start_time_s.is_finite() && spec.stop_time_s.is_finite())
        || spec.stop_time_s < spec.start_time_s
    {
        return Err(Error::InvalidInput(format!(
            "the default experiment {} … {} s is not an interval",
            spec.start_time_s, spec.stop_time_s
        )));
    }
    let loaded = spec
        .components
        .iter()
        .map(load)
        .collect::<Result<Vec<_>, _>>()?;
    for (i, a) in loaded.iter().enumerate() {
        if loaded[..i].iter().any(|b| b.name == a.name) {
            return Err(Error::InvalidInput(format!(
                "two components are named \"{}\"",
                a.name
            )));
        }
        if loaded[..i].iter().any(|b| b.file_name == a.file_name) {
            return Err(Error::InvalidInput(format!(
                "two components come from files named {}",
                a.file_name
            )));
        }
    }
    // Connections: same-named output → input of another component.
    let mut connections: Vec<(usize, usize, String)> = Vec::new();
    for (j, b) in loaded.iter().enumerate() {
        for input in b.md.with_causality(Causality::Input) {
            let sources: Vec<usize> = loaded
                .iter()
                .enumerate()
                .filter(|&(i, a)| {
                    i != j
                        && a.md
                            .variable(&input.name)
                            .is_some_and(|v| v.causality == Causality::Output)
                })
                .map(|(i, _)| i)
                .collect();
            match sources.as_slice() {
                [] => {}
                [i] => {
                    let output = loaded[*i].md.variable(&input.name).expect("filtered");
                    if output.variable_type != input.variable_type {
                        return Err(Error::InvalidInput(format!(
                            "{}.{} is {} but {}.{} is {}",
                            loaded[*i].name,
                            input.name,
                            output.variable_type.name(),
                            b.name,
                            input.name,
                            input.variable_type.name()
                        )));
                    }
                    connections.push((*i, j, input.name.clone()));
                }
                many => {
                    let names: Vec<&str> = many.iter().map(|&i| loaded[i].name.as_str()).collect();
                    return Err(Error::InvalidInput(format!(
                        "input {}.{} is an output of several components ({})",
                        b.name,
                        input.name,
                        names.join(", ")
                    )));
                }
            }
        }
    }
    // Start values.
    let mut parameters = String::new();
    for (name, value) in &spec.start_values {
        let (component, variable) = name
            .split_once('.')
            .and_then(|(c, v)| Some((loaded.iter().find(|l| l.name == c)?, v)))
            .ok_or_else(|| {
                Error::InvalidInput(format!("start value \"{name}\" names no component"))
            })?;
        let v = component.md.variable(variable).ok_or_else(|| {
            Error::InvalidInput(format!(
                "start value \"{name}\": {} has no variable \"{variable}\"",
                component.md.model_name
            ))
        })?;
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return Err(Error::InvalidInput(format!(
                "start value \"{name}\": not a parameter or input"
            )));
        }
        let same = value.variable_type() == v.variable_type
            || matches!(
                (value.variable_type(), v.variable_type),
                (VariableType::Integer, VariableType::Enumeration)
            );
        if !same {
            return Err(Error::InvalidInput(format!(
                "start value \"{name}\": a {} value for a {} variable",
                value.variable_type().name(),
                v.variable_type.name()
            )));
        }
        let _ = writeln!(
            parameters,
            "    <ssv:Parameter name=\"{}\">{}</ssv:Parameter>",
            esc(name),
            value_element(value, v.unit.as_deref())
        );
    }
    let ssv_name = format!("resources/{}.ssv", spec.name);
    let ssv = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet xmlns:ssv=\"{NS_SSV}\" version=\"1.0\" name=\"{}\" generationTool=\"corrugation {}\">\n  <ssv:Parameters>\n{parameters}  </ssv:Parameters>\n</ssv:ParameterSet>\n",
        esc(&spec.name),
        env!("CARGO_PKG_VERSION")
    );
    // The SSD.
    let mut ssd = String::new();
    let _ = writeln!(ssd, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        ssd,
        "<ssd:SystemStructureDescription xmlns:ssd=\"{NS_SSD}\" xmlns:ssc=\"{NS_SSC}\" xmlns:ssv=\"{NS_SSV}\" version=\"1.0\" name=\"{}\" generationTool=\"corrugation {}\">",
        esc(&spec.name),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(ssd, "  <ssd:System name=\"{}\">", esc(&spec.name));
    let _ = writeln!(ssd, "    <ssd:ParameterBindings>\n      <ssd:ParameterBinding source=\"{ssv_name}\"/>\n    </ssd:ParameterBindings>");
    let _ = writeln!(ssd, "    <ssd:Elements>");
    let mut used_units: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
    let mut n_connectors = 0;
    for l in &loaded {
        let _ = writeln!(
            ssd,
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\" implementation=\"CoSimulation\">",
            esc(&l.name),
            esc(&l.file_name)
        );
        let _ = writeln!(ssd, "        <ssd:Connectors>");
        for v in &l.md.variables {
            let Some(kind) = connector_causalities(v.causality) else {
                continue;
            };
            n_connectors += 1;
            let type_element = match v.variable_type {
                VariableType::Real => match &v.unit {
                    Some(u) => {
                        if let Some(base) = l.units.get(u) {
                            used_units.entry(u.clone()).or_insert_with(|| base.clone());
                        }
                        format!("<ssc:Real unit=\"{}\"/>", esc(u))
                    }
                    None => "<ssc:Real/>".into(),
                },
                VariableType::Integer => "<ssc:Integer/>".into(),
                VariableType::Boolean => "<ssc:Boolean/>".into(),
                VariableType::String => "<ssc:String/>".into(),
                VariableType::Enumeration => String::new(),
            };
            let _ = writeln!(
                ssd,
                "          <ssd:Connector name=\"{}\" kind=\"{kind}\">{type_element}</ssd:Connector>",
                esc(&v.name)
            );
        }
        let _ = writeln!(ssd, "        </ssd:Connectors>\n      </ssd:Component>");
    }
    let _ = writeln!(ssd, "    </ssd:Elements>");
    if !connections.is_empty() {
        let _ = writeln!(ssd, "    <ssd:Connections>");
        for (i, j, name) in &connections {
            let _ = writeln!(
                ssd,
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{n}\" endElement=\"{}\" endConnector=\"{n}\"/>",
                esc(&loaded[*i].name),
                esc(&loaded[*j].name),
                n = esc(name)
            );
        }
        let _ = writeln!(ssd, "    </ssd:Connections>");
    }
    let _ = writeln!(ssd, "  </ssd:System>");
    if !used_units.is_empty() {
        let _ = writeln!(ssd, "  <ssd:Units>");
        for (name, base) in &used_units {
            let attributes: String = base
                .iter()
                .map(|(k, v)| format!(" {k}=\"{}\"", esc(v)))
                .collect();
            let _ = writeln!(
                ssd,
                "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{attributes}/></ssc:Unit>",
                esc(name)
            );
        }
        let _ = writeln!(ssd, "  </ssd:Units>");
    }
    let _ = writeln!(
        ssd,
        "  <ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\"/>",
        spec.start_time_s, spec.stop_time_s
    );
    let _ = writeln!(ssd, "</ssd:SystemStructureDescription>");
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("SystemStructure.ssd".into(), ssd.into_bytes()),
        (ssv_name, ssv.into_bytes()),
    ];
    for l in loaded.iter() {
        entries.push((format!("resources/{}", l.file_name), l.bytes.clone()));
    }
    write_zip(out, &entries)?;
    let bytes = std::fs::metadata(out).map(|m| m.len()).unwrap_or(0);
    Ok(SspReport {
        ssp: out.to_path_buf(),
        connections: connections
            .iter()
            .map(|(i, j, n)| {
                (
                    format!("{}.{n}", loaded[*i].name),
                    format!("{}.{n}", loaded[*j].name),
                )
            })
            .collect(),
        connectors: n_connectors,
        bytes,
    })
}
