//! Everything generated from the variable table ([`crate::variables`]): the
//! `modelDescription.xml`, the `documentation/index.html`, the Markdown table of
//! docs/fmu.md, and the GUID.
//!
//! GUID rule: the FNV-1a 128-bit hash of the modelDescription rendered with an empty `guid`
//! attribute, written as an RFC 9562 version-8 (custom) UUID in braces. Anything in the
//! interface — a name, value reference, unit, start value, bound, description, capability
//! flag, the crate version — changes it. [`crate::GUID`] holds the value as a constant; a
//! test checks that it equals [`guid_of_interface`].
//!
//! The packager (src/fmi, loading the cdylib with libloading) gets both texts from the
//! exported C functions [`corrugation_fmu_model_description`] and
//! [`corrugation_fmu_documentation_html`].

use std::ffi::{c_char, CString};
use std::fmt::Write as _;
use std::panic::catch_unwind;
use std::sync::OnceLock;

use crate::fmi2::LOG_CATEGORIES;
use crate::variables::{
    variables, BaseType, Binding, Bounds, Causality, Start, Variability, Variable, K_MODES,
};
use crate::{GUID, MODEL_IDENTIFIER};

/// Units with their SI base-unit exponents (and factor to the base unit).
pub const UNITS: [(&str, &str); 7] = [
    ("N", r#"kg="1" m="1" s="-2""#),
    ("m", r#"m="1""#),
    ("m/s", r#"m="1" s="-1""#),
    ("Hz", r#"s="-1""#),
    ("deg", r#"rad="1" factor="0.017453292519943295""#),
    ("N/m", r#"kg="1" s="-2""#),
    ("N.s/m", r#"kg="1" s="-1""#),
];

/// A number as written in the generated files: the shortest text that reads back to the same
/// f64, with an exponent for large and small magnitudes (valid xs:double).
pub fn format_real(x: f64) -> String {
    if x != 0.0 && (x.abs() >= 1e5 || x.abs() < 1e-3) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn escape(text: &str) -> String {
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

fn initial_name(v: &Variable) -> Option<&'static str> {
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

fn start_text(v: &Variable) -> String {
    match &v.start {
        Some(Start::Real(x)) => format_real(*x),
        Some(Start::Integer(i)) => i.to_string(),
        Some(Start::String(s)) => s.clone(),
        None => String::new(),
    }
}

/// The type element (`<Real unit=… min=… start=…/>`) of a variable.
fn type_element(v: &Variable) -> String {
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
fn index(v: &Variable) -> u32 {
    v.vr + 1
}

/// The modelDescription with the given `guid` attribute.
fn render_model_description(guid: &str) -> String {
    let vars = variables();
    let mut x = String::new();
    let w = &mut x;
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#).unwrap();
    writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}" guid="{guid}" description="Friction-induced vibration stability of a wheelset and track (complex eigenvalue analysis per communication step)" version="{version}" generationTool="corrugation-fmu {version}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        version = env!("CARGO_PKG_VERSION")
    )
    .unwrap();
    writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    )
    .unwrap();
    writeln!(w, "  <UnitDefinitions>").unwrap();
    for (name, base) in UNITS {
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
    let inputs: Vec<&Variable> = vars
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    let outputs: Vec<&Variable> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    writeln!(w, "  <ModelStructure>").unwrap();
    writeln!(w, "    <Outputs>").unwrap();
    for v in &outputs {
        let uses_speed = matches!(
            v.binding,
            Binding::OutputReal {
                uses_speed: true,
                ..
            }
        );
        let deps: Vec<String> = inputs
            .iter()
            .filter(|i| uses_speed || i.name != "speed")
            .map(|i| index(i).to_string())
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
pub fn guid_of_interface() -> String {
    let mut b = fnv1a_128(render_model_description("").as_bytes()).to_be_bytes();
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
pub fn model_description_xml() -> String {
    render_model_description(GUID)
}

/// The `documentation/index.html` of the FMU: every variable with its causality, unit,
/// start value and description, and the rules of use.
pub fn documentation_html() -> String {
    let mut h = String::new();
    let w = &mut h;
    writeln!(w, "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{MODEL_IDENTIFIER}</title>").unwrap();
    writeln!(w, "<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style></head><body>").unwrap();
    writeln!(w, "<h1>{MODEL_IDENTIFIER}</h1>").unwrap();
    writeln!(w, "<p>FMI 2.0 co-simulation FMU of the corrugation project (version {}, GUID <code>{GUID}</code>). Each <code>fmi2DoStep</code> — and <code>fmi2ExitInitializationMode</code> — analyses the friction-induced vibration stability of the leading wheelset and the track at the current inputs (the operating point at the end of the step): real modes of the finite-element model, projected complex eigenvalue problem, and the unstable modes (ξ &lt; −1e−6) in [fMin, fMax].</p>", env!("CARGO_PKG_VERSION")).unwrap();
    writeln!(w, "<h2>Rules</h2><ul>").unwrap();
    for rule in RULES {
        writeln!(w, "<li>{}</li>", escape(rule)).unwrap();
    }
    writeln!(w, "</ul>").unwrap();
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
    ] {
        writeln!(w, "<h2>{title}</h2>\n<table><tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>").unwrap();
        for v in variables().iter().filter(|v| v.causality == causality) {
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

/// The rules of use, for the HTML documentation.
const RULES: [&str; 6] = [
    "configFile (a StabilityConfig TOML, empty for the paper defaults) is read when the analysis first needs it, at fmi2ExitInitializationMode; every parameter set through fmi2Set* then overrides the file's value, parameters never set keep it. After initialisation the parameters read back the effective values.",
    "Only mu is tunable; the other parameters shape the finite-element model and are fixed after fmi2ExitInitializationMode.",
    "The model and its real modes are cached: changes of mu, traction angles, creep signs, saturations, normal forces, speed, or of a contact angle that keeps the contact on the mesh nodes it was prepared on re-use them (a low-rank update, milliseconds); a contact angle that moves a contact onto other nodes rebuilds (seconds to minutes); unchanged inputs re-use the outputs.",
    "Bad values (NaN, N <= 0, contact angle outside 0-75 deg, traction angle outside 0-90 deg, a sign other than +1/-1, saturation outside (0, 1]) are rejected with fmi2Error and a logged reason; the instance is usable again after fmi2Reset.",
    "The mode[k] outputs hold the unstable modes in order of increasing frequency; unused slots are 0.",
    "FMU state, directional derivatives, input interpolation and asynchronous steps are not supported (their functions log and return fmi2Error).",
];

/// The cells of a variable's row in the HTML and Markdown tables.
fn row_cells(v: &Variable) -> [String; 7] {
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
pub fn variables_markdown() -> String {
    let mut m = String::from(
        "| name | causality | variability | type | unit | start | description |\n|---|---|---|---|---|---|---|\n",
    );
    for v in variables() {
        let [name, caus, var, ty, unit, start, desc] = row_cells(v);
        let desc = desc.replace('|', "\\|");
        writeln!(
            m,
            "| `{name}` | {caus} | {var} | {ty} | {unit} | {start} | {desc} |"
        )
        .unwrap();
    }
    writeln!(m, "\n({K_MODES} unstable-mode slots.)").unwrap();
    m
}

/// NUL-terminated UTF-8 `modelDescription.xml`, valid for the library's lifetime (for the
/// packager); NULL only if generation failed.
#[no_mangle]
pub extern "C" fn corrugation_fmu_model_description() -> *const c_char {
    static XML: OnceLock<CString> = OnceLock::new();
    catch_unwind(|| {
        XML.get_or_init(|| CString::new(model_description_xml()).expect("no NUL in XML"))
            .as_ptr()
    })
    .unwrap_or(std::ptr::null())
}

/// NUL-terminated UTF-8 `documentation/index.html`, valid for the library's lifetime;
/// NULL only if generation failed.
#[no_mangle]
pub extern "C" fn corrugation_fmu_documentation_html() -> *const c_char {
    static HTML: OnceLock<CString> = OnceLock::new();
    catch_unwind(|| {
        HTML.get_or_init(|| CString::new(documentation_html()).expect("no NUL in HTML"))
            .as_ptr()
    })
    .unwrap_or(std::ptr::null())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_constant_is_the_hash_of_the_interface() {
        assert_eq!(
            GUID,
            guid_of_interface(),
            "the interface changed: set crate::GUID to the new value"
        );
    }

    #[test]
    fn every_unit_used_is_defined() {
        for v in variables() {
            if let Some(unit) = v.unit {
                assert!(UNITS.iter().any(|(u, _)| *u == unit), "{}: {unit}", v.name);
            }
        }
    }

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.4, 7.8e7, 2.947e7, 70.0 / 3.6, 1e-6, 0.0, 37.02] {
            assert_eq!(format_real(x).parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn html_lists_every_variable() {
        let html = documentation_html();
        for v in variables() {
            assert!(
                html.contains(&format!("<code>{}</code>", escape(&v.name))),
                "{}",
                v.name
            );
        }
    }

    #[test]
    fn speed_is_a_dependency_of_the_wavelength_only() {
        let xml = model_description_xml();
        let speed = crate::variables::variable_by_name("speed").unwrap().vr + 1;
        let lines: Vec<&str> = xml
            .lines()
            .filter(|l| l.contains("dependencies="))
            .collect();
        let with_speed: Vec<&&str> = lines
            .iter()
            .filter(|l| {
                l.split('"')
                    .nth(3)
                    .unwrap()
                    .split(' ')
                    .any(|d| d == speed.to_string())
            })
            .collect();
        let wavelength = crate::variables::variable_by_name("wavelengthAtMin")
            .unwrap()
            .vr
            + 1;
        assert_eq!(with_speed.len(), 1);
        assert!(with_speed[0].contains(&format!("index=\"{wavelength}\"")));
    }
}
