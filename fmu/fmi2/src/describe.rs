//! Everything generated from an FMU's variable table: the `modelDescription.xml`, the
//! `documentation/index.html`, the Markdown table of docs/fmu.md, and the GUID.
//!
//! GUID rule: the FNV-1a 128-bit hash of the modelDescription rendered with an empty `guid`
//! attribute, written as an RFC 9562 version-8 (custom) UUID in braces. Anything in the
//! interface — a name, value reference, unit, start value, bound, description, capability
//! flag, the crate version — changes it. Each FMU holds its GUID as a constant
//! ([`crate::Interface::guid`]); a test of each FMU checks that it equals
//! [`guid_of_interface`].

use std::ffi::{c_char, CString};
use std::fmt::Write as _;
use std::panic::catch_unwind;
use std::sync::OnceLock;

use crate::table::{BaseType, Bounds, Causality, Start, Variability, Variable};
use crate::types::LOG_CATEGORIES;
use crate::Model;

/// A number as written in the generated files: the shortest text that reads back to the same
/// f64, with an exponent for large and small magnitudes (valid xs:double).
pub fn format_real(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// `text` escaped for XML and HTML.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial_name<B>(v: &Variable<B>) -> Option<&'static str> {
    match v.causality {
        Causality::Parameter => Some("exact"),
        Causality::Input => None,
        Causality::Output => Some("calculated"),
    }
}

fn type_name(b: BaseType) -> &'static str {
    match b {
        BaseType::Real => "Real",
        BaseType::Integer => "Integer",
        BaseType::String => "String",
    }
}

fn start_text<B>(v: &Variable<B>) -> String {
    match &v.start {
        Some(Start::Real(x)) => format_real(*x),
        Some(Start::Integer(i)) => i.to_string(),
        Some(Start::String(s)) => s.clone(),
        None => String::new(),
    }
}

/// The type element (`<Real unit=… min=… start=…/>`) of a variable.
fn type_element<B>(v: &Variable<B>) -> String {
    let mut attrs = String::new();
    if let Some(unit) = v.unit {
        write!(attrs, r#" unit="{}""#, escape(unit)).unwrap();
    }
    if v.base != BaseType::String && v.causality != Causality::Output {
        let (min, max) = match (v.base, v.bounds) {
            (BaseType::Integer, Bounds::Closed(lo, hi)) => (Some(lo), Some(hi)),
            _ => v.bounds.min_max(),
        };
        let int = v.base == BaseType::Integer;
        let text = |x: f64| {
            if int {
                (x as i64).to_string()
            } else {
                format_real(x)
            }
        };
        if let Some(lo) = min {
            write!(attrs, r#" min="{}""#, text(lo)).unwrap();
        }
        if let Some(hi) = max {
            write!(attrs, r#" max="{}""#, text(hi)).unwrap();
        }
    }
    if v.start.is_some() {
        write!(attrs, r#" start="{}""#, escape(&start_text(v))).unwrap();
    }
    format!("<{}{attrs}/>", type_name(v.base))
}

/// The 1-based `<ModelVariables>` index of a variable.
fn index<B>(v: &Variable<B>) -> u32 {
    v.vr + 1
}

/// The modelDescription with the given `guid` attribute.
fn render_model_description<M: Model>(guid: &str) -> String {
    let vars = M::variables();
    let i = M::INTERFACE;
    let model_identifier = i.model_identifier;
    let mut x = String::new();
    let w = &mut x;
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{model_identifier}" guid="{guid}" description="{description}" version="{version}" generationTool="corrugation-fmu {version}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        description = escape(i.description),
        version = i.version
    )
    .unwrap();
    writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{model_identifier}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    )
    .unwrap();
    writeln!(w, "  <UnitDefinitions>").unwrap();
    for (name, base) in i.units {
        writeln!(
            w,
            r#"    <Unit name="{}"><BaseUnit {base}/></Unit>"#,
            escape(name)
        )
        .unwrap();
    }
    writeln!(w, "  </UnitDefinitions>").unwrap();
    writeln!(w, "  <LogCategories>").unwrap();
    for (name, description) in LOG_CATEGORIES {
        writeln!(
            w,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape(description)
        )
        .unwrap();
    }
    writeln!(w, "  </LogCategories>").unwrap();
    writeln!(
        w,
        r#"  <DefaultExperiment startTime="0" stopTime="1" stepSize="1"/>"#
    )
    .unwrap();
    writeln!(w, "  <ModelVariables>").unwrap();
    for v in vars {
        let initial = initial_name(v)
            .map(|i| format!(r#" initial="{i}""#))
            .unwrap_or_default();
        writeln!(
            w,
            r#"    <!-- {} --><ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{initial}>"#,
            index(v),
            escape(&v.name),
            v.vr,
            escape(&v.description),
            causality_name(v.causality),
            variability_name(v.variability),
        )
        .unwrap();
        writeln!(w, "      {}", type_element(v)).unwrap();
        writeln!(w, "    </ScalarVariable>").unwrap();
    }
    writeln!(w, "  </ModelVariables>").unwrap();
    let inputs: Vec<&Variable<M::Binding>> = vars
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    let outputs: Vec<&Variable<M::Binding>> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    writeln!(w, "  <ModelStructure>").unwrap();
    writeln!(w, "    <Outputs>").unwrap();
    for v in &outputs {
        let deps: Vec<String> = inputs
            .iter()
            .filter(|input| M::depends_on(v, input))
            .map(|input| index(input).to_string())
            .collect();
        writeln!(
            w,
            r#"      <Unknown index="{}" dependencies="{}"/>"#,
            index(v),
            deps.join(" ")
        )
        .unwrap();
    }
    writeln!(w, "    </Outputs>").unwrap();
    writeln!(w, "    <InitialUnknowns>").unwrap();
    for v in &outputs {
        writeln!(w, r#"      <Unknown index="{}"/>"#, index(v)).unwrap();
    }
    writeln!(w, "    </InitialUnknowns>").unwrap();
    writeln!(w, "  </ModelStructure>").unwrap();
    writeln!(w, "</fmiModelDescription>").unwrap();
    x
}

/// FNV-1a, 128 bits.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013b;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

/// The GUID the current interface must have (see the module doc).
pub fn guid_of_interface<M: Model>() -> String {
    let mut b = fnv1a_128(render_model_description::<M>("").as_bytes()).to_be_bytes();
    b[6] = (b[6] & 0x0f) | 0x80;
    b[8] = (b[8] & 0x3f) | 0x80;
    let hex: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The `modelDescription.xml` of the FMU.
pub fn model_description_xml<M: Model>() -> String {
    render_model_description::<M>(M::INTERFACE.guid)
}

/// The `documentation/index.html` of the FMU: every variable with its causality, unit,
/// start value and description, and the rules of use.
pub fn documentation_html<M: Model>() -> String {
    let i = M::INTERFACE;
    let model_identifier = i.model_identifier;
    let mut h = String::new();
    let w = &mut h;
    writeln!(w, "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{model_identifier}</title>").unwrap();
    writeln!(w, "<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style></head><body>").unwrap();
    writeln!(w, "<h1>{model_identifier}</h1>").unwrap();
    writeln!(w, "<p>FMI 2.0 co-simulation FMU of the corrugation project (version {}, GUID <code>{}</code>). {}</p>", i.version, i.guid, i.html_intro).unwrap();
    writeln!(w, "<h2>Rules</h2><ul>").unwrap();
    for rule in i.rules {
        writeln!(w, "<li>{}</li>", escape(rule)).unwrap();
    }
    writeln!(w, "</ul>").unwrap();
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
    ] {
        writeln!(w, "<h2>{title}</h2>\n<table><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>").unwrap();
        for v in M::variables().iter().filter(|v| v.causality == causality) {
            let [name, caus, var, ty, unit, start, desc] = row_cells(v);
            writeln!(w, "<tr><td><code>{}</code></td><td>{caus}</td><td>{var}</td><td>{ty}</td><td>{}</td><td>{}</td><td>{}</td></tr>", escape(&name), escape(&unit), escape(&start), escape(&desc)).unwrap();
        }
        writeln!(w, "</table>").unwrap();
    }
    writeln!(w, "<h2>Log categories</h2><ul>").unwrap();
    for (name, description) in LOG_CATEGORIES {
        writeln!(w, "<li><code>{name}</code>: {}</li>", escape(description)).unwrap();
    }
    writeln!(w, "</ul></body></html>").unwrap();
    h
}

/// The cells of a variable's row in the HTML and Markdown tables.
fn row_cells<B>(v: &Variable<B>) -> [String; 7] {
    let start = match &v.start {
        Some(Start::String(s)) if s.is_empty() => "\"\"".to_string(),
        _ => start_text(v),
    };
    [
        v.name.clone(),
        causality_name(v.causality).to_string(),
        variability_name(v.variability).to_string(),
        type_name(v.base).to_string(),
        v.unit.unwrap_or("").to_string(),
        start,
        v.description.clone(),
    ]
}

/// The variable table of docs/fmu.md (between its `variables:begin` and `variables:end`
/// markers; a test keeps the two equal).
pub fn variables_markdown<M: Model>() -> String {
    let mut m = String::from(
        "| name | causality | variability | type | unit | start | description |\n|---|---|---|---|---|---|---|\n",
    );
    for v in M::variables() {
        let [name, caus, var, ty, unit, start, desc] = row_cells(v);
        let desc = desc.replace('|', "\\|");
        writeln!(
            m,
            "| `{name}` | {caus} | {var} | {ty} | {unit} | {start} | {desc} |"
        )
        .unwrap();
    }
    if !M::INTERFACE.markdown_footnote.is_empty() {
        writeln!(m, "\n{}", M::INTERFACE.markdown_footnote).unwrap();
    }
    m
}

/// The packager's `corrugation_fmu_model_description`: NUL-terminated UTF-8
/// `modelDescription.xml`, valid for the library's lifetime (`cell` is the cdylib's own
/// static); NULL only if generation failed.
pub fn model_description_text<M: Model>(cell: &'static OnceLock<CString>) -> *const c_char {
    catch_unwind(|| {
        cell.get_or_init(|| CString::new(model_description_xml::<M>()).expect("no NUL in XML"))
            .as_ptr()
    })
    .unwrap_or(std::ptr::null())
}

/// The packager's `corrugation_fmu_documentation_html`: NUL-terminated UTF-8
/// `documentation/index.html`, valid for the library's lifetime; NULL only if generation
/// failed.
pub fn documentation_text<M: Model>(cell: &'static OnceLock<CString>) -> *const c_char {
    catch_unwind(|| {
        cell.get_or_init(|| CString::new(documentation_html::<M>()).expect("no NUL in HTML"))
            .as_ptr()
    })
    .unwrap_or(std::ptr::null())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.4, 7.8e7, 2.947e7, 70.0 / 3.6, 1e-6, 0.0, 37.02] {
            assert_eq!(format_real(x).parse::<f64>().unwrap(), x);
        }
    }
}
