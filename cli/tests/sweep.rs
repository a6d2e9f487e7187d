//! `corrugation sweep`: parameter specifications (inclusive ranges, lists, errors), the
//! Cartesian order, resume after an interruption (byte-identical CSV), friction-only points on
//! one model, the curving front end, and bad input (exit 2, one line).

mod support;

use support::{common, corrugation};

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use corrugation::sweep::spec::{parse_range, parse_values, product_len, product_point};
use corrugation::sweep::{parse_spec, parse_specs, Param};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corrugation-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("small.toml"), common::SMALL_CONFIG).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn assert_ok(out: &Output) {
    assert!(
        out.status.success(),
        "status {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}

fn assert_one_line_exit_2(out: &Output, what: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{what}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{what}: {stderr}");
}

#[test]
fn ranges_include_the_stop_within_a_tolerance() {
    let v = parse_values("0:1:0.1").unwrap();
    assert_eq!(v.len(), 11);
    assert_eq!((v[3], v[7], v[10]), (0.3, 0.7, 1.0));
    assert_eq!(
        parse_values("5e7:1.2e8:1e7").unwrap(),
        (5..=12).map(|k| k as f64 * 1e7).collect::<Vec<_>>()
    );
    assert_eq!(
        parse_values("0:90:15").unwrap(),
        [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0]
    );
    assert_eq!(
        parse_range("1:0:-0.25").unwrap(),
        [1.0, 0.75, 0.5, 0.25, 0.0]
    );
    assert_eq!(parse_range("0:1:0.3").unwrap(), [0.0, 0.3, 0.6, 0.9]);
    assert_eq!(parse_range("3:3:1").unwrap(), [3.0]);
    assert_eq!(
        parse_values("0:60:30, 75,90").unwrap(),
        [0.0, 30.0, 60.0, 75.0, 90.0]
    );
    assert_eq!(parse_values("-1,1").unwrap(), [-1.0, 1.0]);
    let spec = parse_spec("KRV=5e7,7.8e7").unwrap();
    assert_eq!((spec.param, spec.values), (Param::Krv, vec![5e7, 7.8e7]));
    assert_eq!(
        parse_spec("radius_m=300").unwrap().param,
        Param::RadiusM,
        "underscores work as dashes"
    );
}

#[test]
fn bad_specifications_are_rejected_with_the_reason() {
    for (text, reason) in [
        ("foo=1", "unknown parameter 'foo'; known: radius-m"),
        ("mu=", "no values"),
        ("mu=1:0:0.1", "empty"),
        ("mu=0:1:0", "step 0"),
        ("mu=0:1:-0.1", "wrong sign"),
        ("mu=abc", "not a number"),
        ("mu=nan", "not a finite number"),
        ("mu=0.1,,0.2", "empty item"),
        ("mu=0.1,0.1", "appears twice"),
        ("mu=0:1", "not start:stop:step"),
        ("mu", "not NAME=VALUES"),
        ("mu=-0.1", "must be ≥ 0"),
        ("contact-angle-low-deg=80", "0–75"),
        ("lateral-creep-sign-high=0.5", "+1 or -1"),
        ("traction-angle-deg=0:120:30", "0–90"),
    ] {
        let error = parse_spec(text).expect_err(text);
        assert!(error.is_input(), "{text}: {error:?}");
        let error = error.to_string();
        assert!(error.contains(reason), "{text}: {error}");
    }
    let error = parse_specs(&["mu=0.3", "mu=0.4"]).unwrap_err();
    assert!(
        matches!(error, corrugation::Error::InvalidInput(_)),
        "{error:?}"
    );
    let error = error.to_string();
    assert!(error.contains("given twice"), "{error}");
}

#[test]
fn cartesian_product_runs_the_first_parameter_slowest() {
    let specs = parse_specs(&["radius-m=300,600", "speed-kmh=50:70:10"]).unwrap();
    assert_eq!(product_len(&specs), 6);
    let points: Vec<Vec<f64>> = (0..6).map(|i| product_point(&specs, i)).collect();
    assert_eq!(
        points,
        [
            [300.0, 50.0],
            [300.0, 60.0],
            [300.0, 70.0],
            [600.0, 50.0],
            [600.0, 60.0],
            [600.0, 70.0]
        ]
    );
}

/// header + rows of a CSV.
fn lines(text: &str) -> Vec<&str> {
    text.lines().collect()
}

#[test]
fn interrupted_sweep_resumes_to_the_same_csv() {
    let dir = scratch("resume");
    let config = dir.join("small.toml");
    let full = dir.join("full.csv");
    let args = |out: &Path| -> Vec<String> {
        [
            "sweep",
            "traction-angle-deg=0,30,60,90",
            "mu=0.3,0.4",
            "--config",
            s(&config),
            "--jobs",
            "2",
            "--json",
            "--out",
            s(out),
        ]
        .map(String::from)
        .to_vec()
    };
    let run = |out: &Path| {
        let a = args(out);
        corrugation(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let out = run(&full);
    assert_ok(&out);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["points"], 8);
    assert_eq!(
        summary["model_builds"], 1,
        "friction-only points share one model"
    );
    let reference = std::fs::read_to_string(&full).unwrap();
    let rows = lines(&reference);
    assert_eq!(rows.len(), 9);
    assert!(rows[0].starts_with("traction_angle_deg,mu,n_unstable,min_damping_ratio,frequency_at_min_hz,wavelength_at_min_m,wheelset_share_at_min,high_rail_share_at_min,low_rail_share_at_min,sleepers_share_at_min,"));
    assert!(rows[0].ends_with(",error"));
    assert!(rows[1].starts_with("0,0.3,") && rows[2].starts_with("0,0.4,"));
    assert!(rows[8].starts_with("90,0.4,"));

    // An interruption: two rows finished out of order and a third cut in mid-write.
    let partial = dir.join("partial.csv");
    let cut = &rows[3][..rows[3].len() / 2];
    std::fs::write(
        &partial,
        format!("{}\n{}\n{}\n{cut}", rows[0], rows[6], rows[2]),
    )
    .unwrap();
    std::fs::copy(
        dir.join("full.csv.sweep.json"),
        dir.join("partial.csv.sweep.json"),
    )
    .unwrap();
    let out = run(&partial);
    assert_ok(&out);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (summary["resumed"].as_u64(), summary["computed"].as_u64()),
        (Some(2), Some(6))
    );
    assert_eq!(std::fs::read_to_string(&partial).unwrap(), reference);

    // Rerunning a finished sweep computes nothing and leaves the file as it is.
    let out = run(&full);
    assert_ok(&out);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (summary["resumed"].as_u64(), summary["computed"].as_u64()),
        (Some(8), Some(0))
    );
    assert_eq!(summary["model_builds"], 0);
    assert_eq!(std::fs::read_to_string(&full).unwrap(), reference);

    // Another configuration with the same header is refused, not mixed in.
    let other = dir.join("other.toml");
    std::fs::write(&other, common::SMALL_CONFIG.replace("2.4", "3.0")).unwrap();
    let mut a = args(&full);
    a[4] = s(&other).to_string();
    let out = corrugation(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_one_line_exit_2(&out, "other configuration");
    assert!(String::from_utf8_lossy(&out.stderr).contains("different sweep"));
    // Rows of other values are refused, and without the fingerprint file no row is resumed.
    let mut a = args(&full);
    a[1] = "traction-angle-deg=0,30".into();
    let out = corrugation(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_one_line_exit_2(&out, "rows of another sweep");
    assert!(String::from_utf8_lossy(&out.stderr).contains("different sweep"));
    std::fs::remove_file(dir.join("full.csv.sweep.json")).unwrap();
    let out = corrugation(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_one_line_exit_2(&out, "rows without a fingerprint");
    assert!(String::from_utf8_lossy(&out.stderr).contains("fingerprint"));
    assert_eq!(std::fs::read_to_string(&full).unwrap(), reference);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn killed_sweep_resumes_to_the_same_csv() {
    let dir = scratch("kill");
    let config = dir.join("small.toml");
    let args = |out: &Path| -> Vec<String> {
        [
            "sweep",
            "contact-angle-low-deg=1.53,2.5",
            "traction-angle-deg=0,90",
            "--config",
            s(&config),
            "--jobs",
            "1",
            "--out",
            s(out),
        ]
        .map(String::from)
        .to_vec()
    };
    let full = dir.join("full.csv");
    let a = args(&full);
    assert_ok(&corrugation(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
    ));
    let reference = std::fs::read_to_string(&full).unwrap();
    assert_eq!(lines(&reference).len(), 5);

    // Kill the run as soon as its first row is on disk (one model per contact angle, run one
    // after the other: the second is still being built).
    let killed = dir.join("killed.csv");
    let a = args(&killed);
    let mut child = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(&a)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        let rows = std::fs::read_to_string(&killed)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if rows >= 2 || started.elapsed() > Duration::from_secs(300) {
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    let before = std::fs::read_to_string(&killed).unwrap_or_default();
    let out = corrugation(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_ok(&out);
    assert_eq!(
        std::fs::read_to_string(&killed).unwrap(),
        reference,
        "resumed from:\n{before}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn curving_front_end_gives_the_leading_wheelsets_point() {
    let dir = scratch("curve");
    let out_csv = dir.join("curve.csv");
    let out = corrugation(&[
        "sweep",
        "--from-curve",
        "radius-m=300",
        "mu=0.4",
        "--config",
        s(&dir.join("small.toml")),
        "--out",
        s(&out_csv),
    ]);
    assert_ok(&out);
    let mut reader = csv::Reader::from_path(&out_csv).unwrap();
    let header = reader.headers().unwrap().clone();
    let row = reader.records().next().unwrap().unwrap();
    let get = |name: &str| -> f64 {
        let i = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
        row[i]
            .parse()
            .unwrap_or_else(|_| panic!("{name} = '{}'", &row[i]))
    };
    assert!(header.iter().any(|h| h == "curve_angle_of_attack_mrad"));
    assert!((get("op_contact_angle_high_deg") - 43.8).abs() < 0.1);
    assert!((get("op_contact_angle_low_deg") - 1.61).abs() < 0.02);
    assert!((get("op_normal_force_high_n") - 97.0e3).abs() < 0.2e3);
    assert!((get("op_normal_force_low_n") - 67.9e3).abs() < 0.2e3);
    assert_eq!(get("op_lateral_creep_sign_high"), 1.0);
    assert_eq!(get("op_lateral_creep_sign_low"), 1.0);
    assert!(get("min_damping_ratio").is_finite());
    let error = header.iter().position(|h| h == "error").unwrap();
    assert_eq!(&row[error], "");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let dir = scratch("bad");
    let out = dir.join("bad.csv");
    let out = s(&out);
    for args in [
        &["sweep", "foo=1", "--out", out][..],
        &["sweep", "mu=", "--out", out],
        &["sweep", "mu=1:0:0.1", "--out", out],
        &["sweep", "mu=0:1:0", "--out", out],
        &["sweep", "mu=0:1:-0.5", "--out", out],
        &["sweep", "mu=x", "--out", out],
        &["sweep", "mu=0.3", "mu=0.4", "--out", out],
        &["sweep", "radius-m=300", "--out", out],
        &["sweep", "contact-angle-high-deg=80", "--out", out],
        &["sweep", "f-max-hz=5000", "--out", out],
        &["sweep", "mu=0.4", "--jobs", "0", "--out", out],
        &["sweep", "mu=0.4", "--vehicle", "v.toml", "--out", out],
        &[
            "sweep",
            "mu=0.4",
            "--config",
            "/nonexistent.toml",
            "--out",
            out,
        ],
        &["sweep", "mu=0.4"],
        &["sweep", "--out", out],
    ] {
        assert_one_line_exit_2(&corrugation(args), &format!("{args:?}"));
    }
    assert!(!Path::new(out).exists(), "no file is written on bad input");
    // An existing file of another kind is not touched.
    std::fs::write(out, "a,b\n1,2\n").unwrap();
    let result = corrugation(&["sweep", "mu=0.4", "--out", out]);
    assert_one_line_exit_2(&result, "foreign CSV");
    assert!(String::from_utf8_lossy(&result.stderr).contains("another header"));
    assert_eq!(std::fs::read_to_string(out).unwrap(), "a,b\n1,2\n");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 22: two runs on one CSV never mix — a second one stops at once while the first holds
/// the file's lock — and rows whose fingerprint is gone are not resumed.
#[test]
fn a_locked_csv_and_rows_without_a_fingerprint_are_refused() {
    let dir = scratch("lock");
    let config = dir.join("small.toml");
    let out = dir.join("locked.csv");
    let args = [
        "sweep",
        "traction-angle-deg=0,90",
        "--config",
        s(&config),
        "--out",
        s(&out),
    ];
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(corrugation::sweep::output::lock_path(&out))
        .unwrap();
    lock.lock().unwrap();
    let refused = corrugation(&args);
    assert_one_line_exit_2(&refused, "locked");
    assert!(String::from_utf8_lossy(&refused.stderr).contains("being written by another sweep"));
    assert!(!out.exists(), "the refused run wrote nothing");
    lock.unlock().unwrap();

    assert_ok(&corrugation(&args));
    let full = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_file(corrugation::sweep::output::fingerprint_path(&out, "sweep")).unwrap();
    let orphan = corrugation(&args);
    assert_one_line_exit_2(&orphan, "no fingerprint");
    assert!(String::from_utf8_lossy(&orphan.stderr).contains("fingerprint"));
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        full,
        "rows kept untouched"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
