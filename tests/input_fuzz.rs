//! Issue 22 item 6: the readers of user input never panic, and every error they give is one
//! line. Property tests (proptest) on mutations of valid inputs and on arbitrary text: the
//! configuration (TOML), the Simpack and CSV profile readers, the FMI model description and
//! the SSP readers (SystemStructure.ssd, .ssv).

use corrugation::cosim::ssd::{ParameterSet, SystemStructure};
use corrugation::fmi::model_description::ModelDescription;
use corrugation::stability::config::StabilityConfig;
use corrugation_vehicle::{Profile, ProfileKind};
use proptest::prelude::*;

/// Keys of the configuration, with the table they live in.
const KEYS: &[(&str, &str)] = &[
    ("", "mu"),
    ("", "fidelity"),
    ("", "wheel_profile"),
    ("track", "track_length_m"),
    ("track", "sleeper_spacing_m"),
    ("track", "gauge_m"),
    ("track", "rail_inclination"),
    ("track", "KRV"),
    ("track", "support_points_per_sleeper"),
    ("rail_mesh", "fine_length_m"),
    ("rail_mesh", "coarse_length_m"),
    ("rail_mesh", "growth"),
    ("rail_mesh", "section_element_m"),
    ("wheelset", "n_theta"),
    ("wheelset", "element_size_m"),
    ("wheelset", "axle_element_length_m"),
    ("wheelset", "back_to_back_m"),
    ("wheelset", "wheel"),
    ("solver", "f_min_hz"),
    ("solver", "f_max_hz"),
    ("solver", "f_extract_hz"),
    ("solver", "unstable_below"),
    ("solver", "component_cutoff_factor"),
    ("solver", "max_memory_gib"),
    ("solver.lanczos", "ritz_tolerance"),
    ("solver.lanczos", "max_lanczos_steps"),
    ("solver.lanczos", "block_size"),
    ("suspension", "vertical_high_n"),
];

/// TOML values of every kind, the awkward floats among them.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("1e-308".to_string()),
        Just("18446744073709551615".to_string()),
        Just("\"paper\"".to_string()),
        Just("\"solid\"".to_string()),
        Just("\"/nonexistent.toml\"".to_string()),
        Just("[]".to_string()),
        Just("true".to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        any::<i64>().prop_map(|x| x.to_string()),
        "[a-z0-9\"\\[\\]{}=., -]{0,12}",
    ]
}

fn one_line(error: &str) -> bool {
    !error.trim_end().contains('\n') && !error.is_empty()
}

proptest! {
    // A fixed seed: the same cases on every run (reproducible CI); failures are also kept
    // in proptest's regression files.
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261224),
        ..ProptestConfig::default()
    })]

    #[test]
    fn configurations_parse_or_fail_in_one_line(
        entries in proptest::collection::vec((0..KEYS.len(), value()), 1..4)
    ) {
        let text: String = entries
            .iter()
            .map(|(k, v)| {
                let (table, key) = KEYS[*k];
                if table.is_empty() {
                    format!("{key} = {v}\n")
                } else {
                    format!("[{table}]\n{key} = {v}\n")
                }
            })
            .collect();
        if let Err(e) = StabilityConfig::from_toml_str(&text) {
            prop_assert!(one_line(&e.to_string()), "{text:?}: {e}");
        }
    }

    #[test]
    fn arbitrary_text_is_no_configuration_panic(text in "\\PC{0,200}") {
        if let Err(e) = StabilityConfig::from_toml_str(&text) {
            prop_assert!(one_line(&e.to_string()), "{text:?}: {e}");
        }
    }

    #[test]
    fn simpack_profiles_with_damaged_lines_fail_in_one_line(
        edits in proptest::collection::vec((any::<prop::sample::Index>(), "\\PC{0,30}"), 1..6)
    ) {
        let mut lines: Vec<String> = UIC60.lines().map(str::to_string).collect();
        for (at, text) in &edits {
            let i = at.index(lines.len());
            lines[i] = text.clone();
        }
        let text = lines.join("\n");
        if let Err(e) = Profile::from_simpack_str("damaged", &text) {
            prop_assert!(one_line(&e.to_string()), "{e}");
        }
    }

    #[test]
    fn csv_profiles_of_any_text_fail_in_one_line(text in "([-0-9.eE,;# na]{0,16}\n){0,40}") {
        for kind in [ProfileKind::Wheel, ProfileKind::Rail] {
            if let Err(e) = Profile::from_csv_str("arbitrary", kind, &text) {
                prop_assert!(one_line(&e.to_string()), "{e}");
            }
        }
    }

    #[test]
    fn model_descriptions_with_damaged_attributes_fail_in_one_line(
        at in any::<prop::sample::Index>(),
        cut in 0usize..40,
        insert in "[ <>\"=/a-zA-Z0-9.-]{0,20}",
    ) {
        let xml = damaged(C_FMU_DESCRIPTION, at, cut, &insert);
        if let Err(e) = ModelDescription::parse(&xml) {
            prop_assert!(one_line(&e.to_string()), "{e}");
        }
    }
}

/// A small SSP system (two components, one connection, an inline parameter set) and a
/// parameter file, for the SSP readers.
const SSD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="Pair">
  <ssd:System name="Pair">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/A.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real unit="m"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding source="resources/a.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="resources/B.fmu" implementation="CoSimulation">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"/>
          <ssd:Connector name="n" kind="output"><ssc:Integer/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="x" endElement="b" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#;

const SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="a">
  <ssv:Parameters>
    <ssv:Parameter name="T"><ssv:Real value="0.5" unit="s"/></ssv:Parameter>
    <ssv:Parameter name="method"><ssv:Integer value="2"/></ssv:Parameter>
    <ssv:Parameter name="label"><ssv:String value="x"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#;

/// `text` with `cut` bytes from (about) `at` replaced by `insert`, on character boundaries.
fn damaged(text: &str, at: prop::sample::Index, cut: usize, insert: &str) -> String {
    let i = at.index(text.len());
    let i = (0..=i)
        .rev()
        .find(|&j| text.is_char_boundary(j))
        .unwrap_or(0);
    let end = (i + cut).min(text.len());
    let end = (end..=text.len())
        .find(|&j| text.is_char_boundary(j))
        .unwrap_or(text.len());
    format!("{}{insert}{}", &text[..i], &text[end..])
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261224),
        ..ProptestConfig::default()
    })]

    #[test]
    fn damaged_ssp_systems_and_parameter_sets_fail_in_one_line(
        at in any::<prop::sample::Index>(),
        cut in 0usize..40,
        insert in "[ <>\"=/:a-zA-Z0-9.-]{0,20}",
    ) {
        prop_assert!(SystemStructure::parse(SSD).is_ok());
        if let Err(e) = SystemStructure::parse(&damaged(SSD, at, cut, &insert)) {
            prop_assert!(one_line(&e.to_string()), "{e}");
        }
        prop_assert!(ParameterSet::parse(SSV, "a.ssv").is_ok());
        if let Err(e) = ParameterSet::parse(&damaged(SSV, at, cut, &insert), "a.ssv") {
            prop_assert!(one_line(&e.to_string()), "{e}");
        }
    }
}

const UIC60: &str = include_str!("../vehicle/data/profiles/MBench_UIC60_v3.prr");
const C_FMU_DESCRIPTION: &str = include_str!("data/c_fmu/modelDescription.xml");
