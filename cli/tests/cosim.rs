//! The co-simulation master (`corrugation::cosim`, `corrugation cosim`) on systems of the
//! independent C test FMU (`tests/data/c_fmu/`, a first-order lag dx/dt = (u − x)/T, compiled
//! here with gcc): two lags in series, written by hand as an SSD and by `write_system`, against
//! the exact recurrence of the Gauss–Seidel master; and the master's one-line errors on
//! hand-written SSDs and input tables that it must refuse.

use std::path::{Path, PathBuf};
use std::process::Command;

use corrugation::cosim::ssp::{write_system, SspComponent, SspSpec};
use corrugation::cosim::{CosimSystem, InputSampling, InputTable, RunOptions};
use corrugation::fmi::archive::{write_zip, TempDir};
use corrugation::fmi::Value;

fn workspace_root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// Compiles the C FMU into `dir`, returns the .fmu.
fn c_fmu(dir: &Path) -> PathBuf {
    let source = workspace_root().join("tests/data/c_fmu");
    let so = dir.join("FirstOrderLag.so");
    let output = Command::new("gcc")
        .args(["-shared", "-fPIC", "-O2", "-o"])
        .arg(&so)
        .arg(source.join("first_order_lag.c"))
        .arg("-lm")
        .output()
        .expect("gcc is needed to build the C test FMU");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let fmu = dir.join("FirstOrderLag.fmu");
    write_zip(
        &fmu,
        &[
            (
                "modelDescription.xml",
                std::fs::read(source.join("modelDescription.xml")).unwrap(),
            ),
            (
                "binaries/linux64/FirstOrderLag.so",
                std::fs::read(&so).unwrap(),
            ),
        ],
    )
    .unwrap();
    fmu
}

const NS: &str = r#"xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues""#;

/// Two lags in series: lag1.x → lag2.u; lag1 from an .ssv (T = 0.5 s, exact), lag2 inline
/// (T = 0.25 s, x0 = 0.5, exact); lag1.u from the input series.
fn series_ssd() -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription {NS} version="1.0" name="TwoLags">
  <ssd:System name="TwoLags">
    <ssd:Elements>
      <ssd:Component name="lag1" source="resources/FirstOrderLag.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="T" kind="parameter"><ssc:Real unit="s"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding source="resources/lag1.ssv"/></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="lag2" source="resources/FirstOrderLag.fmu" implementation="CoSimulation">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"/>
          <ssd:Connector name="x" kind="output"/>
          <ssd:Connector name="steps" kind="output"><ssc:Integer/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="inline">
                <ssv:Parameters>
                  <ssv:Parameter name="T"><ssv:Real value="0.25" unit="s"/></ssv:Parameter>
                  <ssv:Parameter name="x0"><ssv:Real value="0.5"/></ssv:Parameter>
                  <ssv:Parameter name="method"><ssv:Integer value="2"/></ssv:Parameter>
                  <ssv:Parameter name="noSuchVariable"><ssv:Real value="1"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="lag1" startConnector="x" endElement="lag2" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"#
    )
}

const LAG1_SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="lag1">
  <ssv:Parameters>
    <ssv:Parameter name="T"><ssv:Real value="0.5" unit="s"/></ssv:Parameter>
    <ssv:Parameter name="method"><ssv:Integer value="2"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#;

fn write_ssp(dir: &Path, name: &str, ssd: &str, ssv: &str, fmu: &Path) -> PathBuf {
    let path = dir.join(name);
    write_zip(
        &path,
        &[
            ("SystemStructure.ssd", ssd.as_bytes().to_vec()),
            ("resources/lag1.ssv", ssv.as_bytes().to_vec()),
            ("resources/FirstOrderLag.fmu", std::fs::read(fmu).unwrap()),
        ],
    )
    .unwrap();
    path
}

const INPUT: &str = "time,lag1.u\n0,0\n0.4,2\n1,2\n";

fn u_of(t: f64) -> f64 {
    if t < 0.4 {
        5.0 * t
    } else {
        2.0
    }
}

fn real(v: &Value) -> f64 {
    match v {
        Value::Real(x) => *x,
        other => panic!("not a Real: {other:?}"),
    }
}

fn run_rows(
    ssp: &Path,
    sampling: InputSampling,
    step: f64,
) -> (Vec<String>, Vec<(f64, Vec<Value>)>) {
    let mut system = CosimSystem::open(ssp).unwrap();
    let columns = system.columns();
    let options = RunOptions {
        experiment: system.experiment(None, None, Some(step)).unwrap(),
        sampling,
        input: Some(InputTable::parse(INPUT, "input.csv").unwrap()),
    };
    let mut rows = Vec::new();
    let summary = system
        .run(
            &options,
            &mut |t, row| {
                rows.push((t, row.to_vec()));
                Ok(())
            },
            &mut |_, _, _| {},
        )
        .unwrap();
    assert_eq!(summary.step_order, ["lag1", "lag2"]);
    assert_eq!(summary.steps, rows.len() - 1);
    assert!(
        summary
            .warnings
            .iter()
            .any(|w| w.contains("noSuchVariable")),
        "{:?}",
        summary.warnings
    );
    (columns, rows)
}

#[test]
fn two_lags_in_series_follow_the_gauss_seidel_recurrence() {
    let dir = TempDir::new("corrugation-cosim-test").unwrap();
    let fmu = c_fmu(dir.path());
    let ssp = write_ssp(dir.path(), "TwoLags.ssp", &series_ssd(), LAG1_SSV, &fmu);
    for sampling in [InputSampling::StepStart, InputSampling::StepEnd] {
        let h = 0.05;
        let (columns, rows) = run_rows(&ssp, sampling, h);
        assert_eq!(
            columns,
            [
                "lag1.u",
                "lag1.x",
                "lag1.T",
                "lag2.u",
                "lag2.x",
                "lag2.steps"
            ]
        );
        assert_eq!(rows.len(), 21);
        assert!((rows[20].0 - 1.0).abs() < 1e-15);
        // The exact recurrence: lag1 sees u at the sampling time; lag2 sees lag1's new x.
        let (a1, a2) = ((-h / 0.5f64).exp(), (-h / 0.25f64).exp());
        let (mut x1, mut x2) = (0.0, 0.5);
        assert_eq!(rows[0].1[1], Value::Real(0.0));
        assert_eq!(rows[0].1[4], Value::Real(0.5));
        assert_eq!(rows[0].1[2], Value::Real(0.5), "T from the .ssv");
        for k in 0..20 {
            let t_k = k as f64 * h;
            let u = match sampling {
                InputSampling::StepStart => u_of(t_k),
                InputSampling::StepEnd => u_of(t_k + h),
            };
            x1 = u + (x1 - u) * a1;
            x2 = x1 + (x2 - x1) * a2;
            let row = &rows[k + 1].1;
            assert!((real(&row[0]) - u).abs() < 1e-12, "u at step {k}");
            assert!((real(&row[1]) - x1).abs() < 1e-12, "x1 at step {k}");
            assert_eq!(row[3], row[1], "lag2.u is lag1.x");
            assert!((real(&row[4]) - x2).abs() < 1e-12, "x2 at step {k}");
            assert_eq!(row[5], Value::Integer(k as i32 + 1));
        }
    }

    // The command line writes the same table.
    let input = dir.path().join("input.csv");
    std::fs::write(&input, INPUT).unwrap();
    let out = dir.path().join("out.csv");
    let status = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["cosim", "--step", "0.05", "--input"])
        .arg(&input)
        .arg("--out")
        .arg(&out)
        .arg(&ssp)
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "time,lag1.u,lag1.x,lag1.T,lag2.u,lag2.x,lag2.steps"
    );
    assert_eq!(lines.len(), 22);
    let (_, rows) = run_rows(&ssp, InputSampling::StepStart, 0.05);
    let last: Vec<f64> = lines[21].split(',').map(|c| c.parse().unwrap()).collect();
    assert_eq!(last[0], 1.0);
    assert_eq!(last[5], real(&rows[20].1[4]), "full precision in the CSV");
}

#[test]
fn written_system_round_trips_through_the_reader() {
    let dir = TempDir::new("corrugation-cosim-write").unwrap();
    let fmu = c_fmu(dir.path());
    let other = dir.path().join("OtherLag.fmu");
    std::fs::copy(&fmu, &other).unwrap();
    let ssp = dir.path().join("Pair.ssp");
    let report = write_system(
        &SspSpec {
            name: "Pair".into(),
            components: vec![
                SspComponent {
                    name: "a".into(),
                    fmu: fmu.clone(),
                },
                SspComponent {
                    name: "b".into(),
                    fmu: other,
                },
            ],
            start_values: vec![
                ("a.T".into(), Value::Real(0.25)),
                ("a.u".into(), Value::Real(1.0)),
                ("a.method".into(), Value::Integer(2)),
                ("b.label".into(), Value::String("b & <c>".into())),
            ],
            start_time_s: 0.0,
            stop_time_s: 0.5,
        },
        &ssp,
    )
    .unwrap();
    // Each FMU has 8 parameters, inputs and outputs; no same-named output → input pair.
    assert_eq!(report.connectors, 16);
    assert!(report.connections.is_empty());
    let mut system = CosimSystem::open(&ssp).unwrap();
    let experiment = system.experiment(None, None, None).unwrap();
    assert_eq!((experiment.start_s, experiment.stop_s), (0.0, 0.5));
    assert_eq!(
        experiment.step_s, 0.01,
        "the FMU's DefaultExperiment stepSize"
    );
    let columns = system.columns();
    let x = columns.iter().position(|c| c == "a.x").unwrap();
    let label = columns.iter().position(|c| c == "b.label").unwrap();
    let mut last = Vec::new();
    system
        .run(
            &RunOptions {
                experiment,
                sampling: InputSampling::StepStart,
                input: None,
            },
            &mut |_, row| {
                last = row.to_vec();
                Ok(())
            },
            &mut |_, _, _| {},
        )
        .unwrap();
    assert!((real(&last[x]) - (1.0 - (-0.5f64 / 0.25).exp())).abs() < 1e-12);
    assert_eq!(last[label], Value::String("b & <c>".into()));
}

fn open_error(dir: &Path, fmu: &Path, ssd: &str, ssv: &str) -> String {
    let ssp = write_ssp(dir, "bad.ssp", ssd, ssv, fmu);
    let error = CosimSystem::open(&ssp).unwrap_err().to_string();
    assert!(!error.contains('\n'), "one line: {error}");
    error
}

#[test]
fn unsupported_or_wrong_systems_are_one_line_errors() {
    let dir = TempDir::new("corrugation-cosim-bad").unwrap();
    let fmu = c_fmu(dir.path());
    let good = series_ssd();
    let connection = r#"<ssd:Connection startElement="lag1" startConnector="x" endElement="lag2" endConnector="u"/>"#;
    let ssv_string = LAG1_SSV.replace(
        "<ssv:Real value=\"0.5\" unit=\"s\"/>",
        "<ssv:String value=\"half\"/>",
    );
    let ssv_bad = LAG1_SSV.replace("value=\"0.5\"", "value=\"abc\"");
    let cases: Vec<(String, &str, &str)> = vec![
        (
            good.replace(
                connection,
                &format!("{connection}<ssd:Connection startElement=\"lag2\" startConnector=\"x\" endElement=\"lag1\" endConnector=\"u\"/>"),
            ),
            LAG1_SSV,
            "cycle through components lag1, lag2",
        ),
        (good.replace("startConnector=\"x\"", "startConnector=\"y\""), LAG1_SSV, "has no connector \"y\""),
        (good.replace("name=\"T\" kind=\"parameter\"", "name=\"T\" kind=\"input\""), LAG1_SSV, "causality is Parameter"),
        (good.replace("name=\"x\" kind=\"output\"><ssc:Real/>", "name=\"x\" kind=\"output\"><ssc:Integer/>"), LAG1_SSV, "does not match the variable's Real"),
        (good.replace("<ssc:Real unit=\"s\"/>", "<ssc:Real unit=\"h\"/>"), LAG1_SSV, "unit conversion is not supported"),
        (good.replace("<ssd:Elements>", "<ssd:Elements><ssd:System name=\"inner\"/>"), LAG1_SSV, "nested systems are not supported"),
        (good.replace("</ssd:Elements>", "</ssd:Elements><ssd:SignalDictionaries/>"), LAG1_SSV, "signal dictionaries are not supported"),
        (good.replace(connection, &connection.replace("/>", "><ssc:LinearTransformation factor=\"2\"/></ssd:Connection>")), LAG1_SSV, "LinearTransformation> is not supported"),
        (good.replace("<ssd:ParameterBinding source=\"resources/lag1.ssv\"/>", "<ssd:ParameterBinding source=\"resources/lag1.ssv\"><ssd:ParameterMapping/></ssd:ParameterBinding>"), LAG1_SSV, "parameter mappings"),
        (good.replace("source=\"resources/FirstOrderLag.fmu\" implementation", "source=\"resources/Missing.fmu\" implementation"), LAG1_SSV, "resources/Missing.fmu is not in the archive"),
        (good.replace("implementation=\"CoSimulation\"", "implementation=\"ModelExchange\""), LAG1_SSV, "co-simulation FMUs only"),
        (good.replace("<ssd:Component name=\"lag1\"", "<ssd:Component type=\"application/x-ssp-package\" name=\"lag1\""), LAG1_SSV, "nested SSPs are not"),
        (good.replace("version=\"1.0\" name=\"TwoLags\"", "version=\"2.0\" name=\"TwoLags\""), LAG1_SSV, "this master reads SSP 1.x"),
        (good.replace("http://ssp-standard.org/SSP1/SystemStructureDescription", "urn:other"), LAG1_SSV, "expected http://ssp-standard.org/SSP1/SystemStructureDescription"),
        (good.replace("source=\"resources/FirstOrderLag.fmu\">", "source=\"http://example.org/a.fmu\">"), LAG1_SSV, "has a URI scheme"),
        (good.clone(), &ssv_string, "a String value for the Real variable lag1.T"),
        (good.clone(), &ssv_bad, "value=\"abc\" is not a valid Real"),
        (good.replace(connection, &format!("{connection}{}", connection.replace("startElement=\"lag1\"", "startElement=\"lag2\""))), LAG1_SSV, "driven by two connections"),
        (good.replace("<ssd:Component name=\"lag2\"", "<ssd:Component name=\"lag1\""), LAG1_SSV, "two elements are named \"lag1\""),
    ];
    for (ssd, ssv, expected) in &cases {
        let error = open_error(dir.path(), &fmu, ssd, ssv);
        assert!(error.contains(expected), "{expected:?} not in {error:?}");
    }

    // Not an SSP at all.
    let not_zip = dir.path().join("notzip.ssp");
    std::fs::write(&not_zip, "hello").unwrap();
    let error = CosimSystem::open(&not_zip).unwrap_err().to_string();
    assert!(error.contains("invalid SSP archive"), "{error}");
    let no_ssd = dir.path().join("nossd.ssp");
    write_zip(&no_ssd, &[("resources/x.ssv", LAG1_SSV.as_bytes())]).unwrap();
    let error = CosimSystem::open(&no_ssd).unwrap_err().to_string();
    assert!(
        error.contains("no SystemStructure.ssd at the archive's root"),
        "{error}"
    );

    // Input tables that name nothing, or an input a connection drives.
    let ssp = write_ssp(dir.path(), "good.ssp", &good, LAG1_SSV, &fmu);
    for (table, expected) in [
        ("time,lag3.u\n0,1\n", "column \"lag3.u\" names no connector"),
        ("time,lag2.u\n0,1\n", "a connection drives already"),
        ("time,lag1.x\n0,1\n", "of kind output, not an input"),
    ] {
        let mut system = CosimSystem::open(&ssp).unwrap();
        let options = RunOptions {
            experiment: system.experiment(None, Some(0.1), Some(0.05)).unwrap(),
            sampling: InputSampling::StepStart,
            input: Some(InputTable::parse(table, "in.csv").unwrap()),
        };
        let error = system
            .run(&options, &mut |_, _| Ok(()), &mut |_, _, _| {})
            .unwrap_err()
            .to_string();
        assert!(error.contains(expected), "{expected:?} not in {error:?}");
    }

    // The command line: exit status 2 and one line on stderr.
    let input = dir.path().join("bad.csv");
    std::fs::write(&input, "time,nothing\n0,1\n").unwrap();
    for args in [
        vec![
            "cosim".to_string(),
            ssp.display().to_string(),
            "--input".into(),
            input.display().to_string(),
        ],
        vec![
            "cosim".to_string(),
            ssp.display().to_string(),
            "--step".into(),
            "-1".into(),
        ],
        vec![
            "cosim".to_string(),
            dir.path().join("none.ssp").display().to_string(),
        ],
    ] {
        let output = Command::new(env!("CARGO_BIN_EXE_corrugation"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}

#[test]
fn system_connectors_feed_and_expose_component_connectors() {
    let dir = TempDir::new("corrugation-cosim-system").unwrap();
    let fmu = c_fmu(dir.path());
    // The system's own input uIn drives lag1.u; lag2.x is exposed as the system output xOut.
    let ssd = series_ssd()
        .replace(
            "  <ssd:System name=\"TwoLags\">\n",
            "  <ssd:System name=\"TwoLags\">\n    <ssd:Connectors>\n      <ssd:Connector name=\"uIn\" kind=\"input\"/>\n      <ssd:Connector name=\"xOut\" kind=\"output\"><ssc:Real/></ssd:Connector>\n    </ssd:Connectors>\n",
        )
        .replace(
            "    </ssd:Connections>",
            "      <ssd:Connection startConnector=\"uIn\" endElement=\"lag1\" endConnector=\"u\"/>\n      <ssd:Connection startElement=\"lag2\" startConnector=\"x\" endConnector=\"xOut\"/>\n    </ssd:Connections>",
        );
    let ssp = write_ssp(dir.path(), "System.ssp", &ssd, LAG1_SSV, &fmu);
    let mut system = CosimSystem::open(&ssp).unwrap();
    let columns = system.columns();
    assert_eq!(&columns[6..], ["uIn", "xOut"]);
    let options = RunOptions {
        experiment: system.experiment(None, None, Some(0.05)).unwrap(),
        sampling: InputSampling::StepStart,
        input: Some(InputTable::parse(&INPUT.replace("lag1.u", "uIn"), "in.csv").unwrap()),
    };
    let mut rows = Vec::new();
    system
        .run(
            &options,
            &mut |_, row| {
                rows.push(row.to_vec());
                Ok(())
            },
            &mut |_, _, _| {},
        )
        .unwrap();
    // The same numbers as the system driven through lag1.u directly.
    let plain = write_ssp(dir.path(), "Plain.ssp", &series_ssd(), LAG1_SSV, &fmu);
    let (_, reference) = run_rows(&plain, InputSampling::StepStart, 0.05);
    assert_eq!(rows.len(), reference.len());
    for (row, (_, r)) in rows.iter().zip(&reference) {
        assert_eq!(&row[..6], &r[..], "the component connectors");
        assert_eq!(row[6], row[0], "uIn reaches lag1.u");
        assert_eq!(row[7], row[4], "xOut is lag2.x");
    }
    assert!(real(&rows[20][7]) > 0.5, "lag2 follows the ramp");
}
