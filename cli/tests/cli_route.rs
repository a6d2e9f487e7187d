//! `corrugation route`: a small line end to end (one bad row reported in its error column,
//! the rest analysed, exit status 1), the risk ranking, resume after a partial CSV (same
//! bytes), a fingerprint mismatch and bad files (exit 2, one line, nothing written).

mod support;

use support::{common, corrugation};

use std::path::{Path, PathBuf};
use std::process::Output;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corrugation-route-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("small.toml"), common::SMALL_CONFIG).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn assert_one_line_exit_2(out: &Output, what: &str) {
    let e = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{what}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{what}: {e}");
}

const LINE: &str = "\
# a small line: the paper's curve, a wide curve and a bad row
name,radius_m,cant_mm,speed_kmh,mu
Paper curve,300,100,70,
Wide curve,600,90,80,0.35
Broken,-5,100,70,
";

fn route(line: &Path, config: &Path, out: &Path) -> Output {
    corrugation(&[
        "route",
        s(line),
        "--config",
        s(config),
        "--jobs",
        "2",
        "--json",
        "--out",
        s(out),
    ])
}

#[test]
fn small_line_end_to_end_with_a_bad_row_resume_and_fingerprint() {
    let dir = scratch("e2e");
    let (line, config, full) = (
        dir.join("line.csv"),
        dir.join("small.toml"),
        dir.join("full.csv"),
    );
    std::fs::write(&line, LINE).unwrap();
    let out = route(&line, &config, &full);
    assert_eq!(
        out.status.code(),
        Some(1),
        "one row failed: {}",
        stderr(&out)
    );
    assert!(
        stderr(&out).contains("route: 3 curves"),
        "progress on stderr: {}",
        stderr(&out)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["summary"]["points"], 3);
    assert_eq!(report["summary"]["failed"], 1);
    let curves = report["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 3);
    let names: Vec<&str> = curves.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["Paper curve", "Wide curve", "Broken"],
        "input order"
    );
    assert!(curves[2]["error"]
        .as_str()
        .unwrap()
        .contains("radius_m -5 must be positive"));
    assert!(curves[2]["risk_rank"].is_null());
    for c in &curves[..2] {
        assert!(c["error"].is_null(), "{c}");
        assert!(c["min_damping_ratio"].as_f64().unwrap().is_finite());
        let cv = &c["curving"];
        for side in ["high", "low"] {
            let w = &cv[side];
            assert!(w["y_over_q"].as_f64().unwrap().is_finite());
            assert!(w["nadal_margin"].as_f64().unwrap() > 0.0);
            assert!(w["wear_number_n"].as_f64().unwrap() > 0.0);
            assert!(w["friction_work_rate_w"].as_f64().unwrap() > 0.0);
        }
        // The instability margin is ξ_min − (−1e−6).
        let (xi, m) = (
            c["min_damping_ratio"].as_f64().unwrap(),
            c["instability_margin"].as_f64().unwrap(),
        );
        assert!((m - (xi + 1e-6)).abs() < 1e-12, "{xi} {m}");
    }
    // --html on the finished CSV (resumed, nothing recomputed): the page names every curve
    // in risk order, the failed one last with its reason.
    let page = dir.join("line.html");
    let mut with_html: Vec<&str> = vec!["route", s(&line), "--config", s(&config)];
    with_html.extend(["--out", s(&full), "--html", s(&page)]);
    let again = corrugation(&with_html);
    assert_eq!(again.status.code(), Some(1), "{}", stderr(&again));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"), "{}", &html[..80]);
    let at = |name: &str| {
        html.find(name)
            .unwrap_or_else(|| panic!("{name} not on the page"))
    };
    let first = report["ranking"][0].as_str().unwrap();
    let second = report["ranking"][1].as_str().unwrap();
    assert!(at(first) < at(second) && at(second) < at("Broken"));
    assert!(html.contains("must be positive"));
    // The paper's curve: the leading wheelset's contacts as `curve` finds them, μ 0.4.
    assert!((curves[0]["contact_angle_deg"][0].as_f64().unwrap() - 43.8).abs() < 0.1);
    assert_eq!(curves[0]["mu"], 0.4);
    assert_eq!(curves[1]["mu"], 0.35);
    // The tighter curve has the larger angle of attack and the larger friction work rate.
    let h = |i: usize| {
        curves[i]["curving"]["high"]["friction_work_rate_w"]
            .as_f64()
            .unwrap()
    };
    assert!(h(0) > h(1));
    // Ranking: lower ξ_min first.
    let xi = |i: usize| curves[i]["min_damping_ratio"].as_f64().unwrap();
    let first = if xi(0) <= xi(1) { 0 } else { 1 };
    assert_eq!(curves[first]["risk_rank"], 1);
    assert_eq!(report["ranking"][0], curves[first]["name"]);
    assert_eq!(report["ranking"].as_array().unwrap().len(), 2);

    let reference = std::fs::read_to_string(&full).unwrap();
    let rows: Vec<&str> = reference.lines().collect();
    assert_eq!(rows.len(), 4, "header and one row per curve");
    assert!(rows[0].starts_with("row,name,radius_m,cant_mm,speed_kmh,mu,gauge_mm,wheel_profile,rail_profile,vehicle,curve_mu,n_unstable,min_damping_ratio,"));
    assert!(rows[0].contains(",prone_rail,instability_margin,op_contact_angle_high_deg,"));
    assert!(rows[0].contains(",curve_y_over_q_high,curve_y_over_q_low,curve_nadal_margin_high,"));
    assert!(rows[0].ends_with(",error"));
    assert!(rows[1].starts_with("1,Paper curve,300,100,70,,"));
    assert!(rows[3].starts_with("3,Broken,-5,"));

    // Resume: the bad row finished and the first cut in mid-write.
    let partial = dir.join("partial.csv");
    let cut = &rows[1][..rows[1].len() / 2];
    std::fs::write(&partial, format!("{}\n{}\n{cut}", rows[0], rows[3])).unwrap();
    std::fs::copy(
        dir.join("full.csv.route.json"),
        dir.join("partial.csv.route.json"),
    )
    .unwrap();
    let out = route(&line, &config, &partial);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (
            report["summary"]["resumed"].as_u64(),
            report["summary"]["computed"].as_u64()
        ),
        (Some(1), Some(2))
    );
    assert_eq!(std::fs::read_to_string(&partial).unwrap(), reference);

    // A line of its first curve alone: the same row, exit status 0.
    let one = dir.join("one.csv");
    std::fs::write(
        &one,
        LINE.lines().take(3).collect::<Vec<_>>().join("\n") + "\n",
    )
    .unwrap();
    let one_out = dir.join("one-out.csv");
    let out = route(&one, &config, &one_out);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&one_out).unwrap();
    assert_eq!(text, format!("{}\n{}\n", rows[0], rows[1]));

    // The same output for a changed line is refused, and the file is left as it is.
    std::fs::write(&line, LINE.replace("600,90,80", "600,90,85")).unwrap();
    let out = route(&line, &config, &full);
    assert_one_line_exit_2(&out, "changed line");
    assert!(stderr(&out).contains("different route"), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&full).unwrap(), reference);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_files_exit_2_with_one_line_and_write_nothing() {
    let dir = scratch("bad");
    let out = dir.join("out.csv");
    let file = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let unknown = file(
        "unknown.csv",
        "name,radius_m,cant_mm,speed_kmh,colour\nA,300,100,70,red\n",
    );
    let missing = file("missing.csv", "name,radius_m,cant_mm\nA,300,100\n");
    let empty = file("empty.csv", "name,radius_m,cant_mm,speed_kmh\n");
    let good = file(
        "good.csv",
        "name,radius_m,cant_mm,speed_kmh\nA,300,100,70\n",
    );
    for (args, want) in [
        (
            vec!["route", s(&unknown), "--out", s(&out)],
            "unknown column 'colour'",
        ),
        (vec!["route", s(&missing), "--out", s(&out)], "speed_kmh"),
        (vec!["route", s(&empty), "--out", s(&out)], "no curves"),
        (
            vec!["route", "/nonexistent/line.csv", "--out", s(&out)],
            "cannot read",
        ),
        (vec!["route", s(&good)], "--out"),
        (
            vec!["route", s(&good), "--out", s(&out), "--jobs", "0"],
            "--jobs",
        ),
        (
            vec!["route", s(&good), "--out", s(&out), "--mu", "0.9"],
            "--mu",
        ),
        (
            vec![
                "route",
                s(&good),
                "--out",
                s(&out),
                "--config",
                "/nonexistent.toml",
            ],
            "cannot read",
        ),
    ] {
        let result = corrugation(&args);
        assert_one_line_exit_2(&result, &format!("{args:?}"));
        assert!(
            stderr(&result).contains(want),
            "{args:?}: {}",
            stderr(&result)
        );
    }
    assert!(!out.exists(), "no file is written on bad input");
    let help = corrugation(&["route", "--help"]);
    assert!(help.status.success());
    let help = String::from_utf8_lossy(&help.stdout);
    for topic in [
        "radius_m",
        "Risk ranking",
        "resumes",
        "Exit status",
        "metro_line.csv",
    ] {
        assert!(help.contains(topic), "--help explains {topic}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
