//! The HTML pages in a real browser: Debian's `chromium`, headless with SwiftShader WebGL
//! (.ci/run installs it; without it these tests fail and say how to install it, they never
//! skip). Each page kind is written (stability and run through the binary on the small model,
//! route from hand-made rows), loaded with `--dump-dom`, and must have run cleanly: the page
//! script's `data-ready="1"`, `data-errors="0"` (uncaught errors and console.error calls) and
//! for a mode shape `data-webgl="ok"`, with no "Uncaught" console line on chromium's stderr.
//! The key numbers of the JSON report must be in the DOM, and screenshots of the 3-D canvas
//! and of each plot alone (`#only=ID`) must not be blank (pixel statistics of the PNG).

mod support;

use support::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use corrugation::report::route::{page as route_page, RouteRowView};
use corrugation::run::verdict::format_damping_ratio;
use serde_json::Value;

/// A name unique in this test process.
fn unique(name: &str) -> String {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    format!("{k}-{name}")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corrugation-html-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn small_config() -> PathBuf {
    let path = temp(&unique("small.toml"));
    std::fs::write(&path, common::SMALL_CONFIG).unwrap();
    path
}

/// The chromium binary, or a failure that says how to install it.
fn chromium() -> PathBuf {
    for candidate in ["/usr/bin/chromium", "/usr/bin/chromium-browser"] {
        if Path::new(candidate).is_file() {
            return PathBuf::from(candidate);
        }
    }
    panic!(
        "chromium is missing: install it with `apt-get install -y chromium` (as .ci/run does); \
         the HTML report tests need a real browser"
    );
}

/// Runs headless chromium on `page` (with `#hash`) with the extra `args`; returns stdout and
/// stderr.
fn browse(page: &Path, hash: &str, args: &[String]) -> (String, String) {
    let profile = temp(&unique("profile"));
    let url = format!("file://{}{hash}", page.display());
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--use-gl=swiftshader",
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=4000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(&url)
        .output()
        .expect("run chromium");
    let _ = std::fs::remove_dir_all(&profile);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "chromium on {url} failed: {stderr}");
    (String::from_utf8_lossy(&out.stdout).to_string(), stderr)
}

/// The DOM after the page's scripts ran; asserts that they ran cleanly.
fn clean_dom(page: &Path, want_webgl: bool) -> String {
    clean_dom_at(page, "", want_webgl)
}

/// [`clean_dom`] of `page#hash`.
fn clean_dom_at(page: &Path, hash: &str, want_webgl: bool) -> String {
    let (dom, stderr) = browse(page, hash, &["--dump-dom".to_string()]);
    let root = dom.lines().find(|l| l.starts_with("<html")).unwrap_or("");
    assert!(
        root.contains("data-ready=\"1\""),
        "the page script did not finish: {root}"
    );
    assert!(
        root.contains("data-errors=\"0\""),
        "errors on the page: {root}"
    );
    if want_webgl {
        assert!(
            root.contains("data-webgl=\"ok\""),
            "the WebGL viewer: {root}"
        );
    }
    for line in stderr.lines() {
        assert!(
            !(line.contains("CONSOLE") && line.contains("Uncaught")),
            "console error: {line}"
        );
    }
    dom
}

/// RGBA pixels of a screenshot of `page#only=id` at `size`.
fn screenshot(page: &Path, id: &str, size: (u32, u32)) -> (Vec<u8>, u32, u32) {
    let png = temp(&unique(&format!("shot-{id}.png")));
    browse(
        page,
        &format!("#only={id}"),
        &[
            format!("--window-size={},{}", size.0, size.1),
            format!("--screenshot={}", png.display()),
        ],
    );
    let mut decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&png).expect("the screenshot"),
    ));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let _ = std::fs::remove_file(&png);
    let channels = info.color_type.samples();
    let rgba = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| [p[0], p[1], p[2], if channels == 4 { p[3] } else { 255 }])
        .collect();
    (rgba, info.width, info.height)
}

/// Over the top-left `region` of the image: the fraction of pixels that differ from the most
/// common colour (the background) by more than 40 in a channel, and whether a strongly red
/// pixel (an unstable mode's dot, a red wheel) is among them.
fn ink(image: &(Vec<u8>, u32, u32), region: (u32, u32)) -> (f64, bool) {
    let (pixels, width, height) = image;
    let (w, h) = (region.0.min(*width), region.1.min(*height));
    let at = |x: u32, y: u32| {
        let i = 4 * (y * width + x) as usize;
        [pixels[i], pixels[i + 1], pixels[i + 2]]
    };
    let mut counts = std::collections::HashMap::new();
    for y in 0..h {
        for x in 0..w {
            *counts.entry(at(x, y)).or_insert(0usize) += 1;
        }
    }
    let background = counts.into_iter().max_by_key(|c| c.1).unwrap().0;
    let (mut inked, mut red) = (0usize, false);
    for y in 0..h {
        for x in 0..w {
            let p = at(x, y);
            if (0..3).any(|k| p[k].abs_diff(background[k]) > 40) {
                inked += 1;
            }
            red |= p[0] > 150 && p[1] < 80 && p[2] < 80;
        }
    }
    (inked as f64 / f64::from(w * h), red)
}

fn corrugation(args: &[&str]) -> std::process::Output {
    support::command()
        .env(
            "CORRUGATION_CACHE_DIR",
            std::env::temp_dir().join("corrugation-html-cache"),
        )
        .args(args)
        .output()
        .expect("run corrugation")
}

fn json_of(args: &[&str]) -> Value {
    let out = corrugation(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The key numbers of a stability or run report in the DOM.
fn key_numbers_in(dom: &str, report: &Value) {
    let n = report["n_unstable"].as_u64().unwrap();
    assert!(
        dom.contains(&format!("<span id=\"n-unstable\">{n}</span>")),
        "n_unstable {n}"
    );
    let xi = format_damping_ratio(report["min_damping_ratio"].as_f64().unwrap());
    assert!(
        dom.contains(&format!("<span id=\"min-damping-ratio\">{xi}</span>")),
        "min_damping_ratio {xi}"
    );
    let f = format!("{:.2}", report["frequency_at_min_hz"].as_f64().unwrap());
    assert!(
        dom.contains(&format!("<span id=\"frequency-at-min\">{f}</span>")),
        "f {f}"
    );
}

#[test]
fn the_stability_page_runs_cleanly_with_its_numbers_its_plots_and_the_3d_mode() {
    let config = small_config();
    let page = temp("stability.html");
    let report = json_of(&[
        "stability",
        "--config",
        config.to_str().unwrap(),
        "--html",
        page.to_str().unwrap(),
        "--json",
    ]);
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(
        !html.contains("src=\"http") && !html.contains("href=\"http"),
        "offline"
    );
    let dom = clean_dom(&page, report["n_unstable"].as_u64().unwrap() > 0);
    key_numbers_in(&dom, &report);
    // One hover dot per mode in the band.
    let modes = report["modes"].as_array().unwrap().len();
    assert!(
        dom.contains(&format!("data-dots=\"{modes}\"")),
        "{modes} dots"
    );
    // Hovering the least-damped mode's dot shows its f and ξ.
    let hovered = clean_dom_at(&page, "#hover-test", true);
    let f = format!(
        "f = {:.2} Hz",
        report["frequency_at_min_hz"].as_f64().unwrap()
    );
    let root = hovered.lines().find(|l| l.starts_with("<html")).unwrap();
    assert!(
        root.contains(&format!("data-hover=\"{f}; ξ = ")),
        "hover: {root}"
    );
    assert!(root.contains("low rail: "), "hover shares: {root}");
    // The pictures are not blank.
    let viewer = ink(&screenshot(&page, "viewer", (1000, 600)), (900, 520));
    assert!(
        viewer.0 > 0.03 && viewer.1,
        "3-D canvas nearly blank: {viewer:?}"
    );
    let scatter = ink(&screenshot(&page, "scatter", (1000, 500)), (900, 420));
    assert!(scatter.0 > 0.01 && scatter.1, "ξ–f plot: {scatter:?}");
    let profiles = ink(&screenshot(&page, "profiles-plot", (1000, 450)), (900, 340));
    assert!(profiles.0 > 0.01, "profile plot: {profiles:?}");
    let _ = std::fs::remove_file(&page);
}

#[test]
fn the_run_page_has_the_curving_table_and_out_writes_the_same_page() {
    let config = small_config();
    let page = temp("run.html");
    let dir = temp("run-out");
    let report = json_of(&[
        "run",
        "--in-process",
        "--config",
        config.to_str().unwrap(),
        "--html",
        page.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    let html = std::fs::read_to_string(&page).unwrap();
    assert_eq!(
        html,
        std::fs::read_to_string(dir.join("report.html")).unwrap(),
        "--out's report.html is the --html page"
    );
    let dom = clean_dom(&page, report["n_unstable"].as_u64().unwrap() > 0);
    key_numbers_in(&dom, &report);
    let text = report["verdict"]["text"].as_str().unwrap();
    let escaped = text
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    assert!(dom.contains(&escaped), "verdict text {text}");
    // The curving table: the leading wheelset's high-wheel contact angle.
    let delta = report["curving"]["wheelsets"][0]["contacts"]["high"]["contact_angle_deg"]
        .as_f64()
        .unwrap();
    assert!(dom.contains("id=\"curving\""));
    assert!(
        dom.contains(&format!("<td>{delta:.2}</td>")),
        "δ {delta:.2}"
    );
    assert!(
        dom.contains("the run's own"),
        "the page says where its spectrum is from"
    );
    let viewer = ink(&screenshot(&page, "viewer", (1000, 600)), (900, 520));
    assert!(viewer.0 > 0.03, "3-D canvas nearly blank: {viewer:?}");
    let _ = std::fs::remove_file(&page);
    let _ = std::fs::remove_dir_all(&dir);
}

fn row(name: &str, radius_m: f64, xi: Option<f64>, rail: Option<&str>) -> RouteRowView {
    RouteRowView {
        name: name.to_string(),
        radius_m,
        cant_mm: 100.0,
        speed_kmh: 60.0,
        prone_rail: rail.map(str::to_string),
        frequency_hz: xi.map(|_| 480.0 + radius_m / 10.0),
        wavelength_m: xi.map(|_| 60.0 / 3.6 / (480.0 + radius_m / 10.0)),
        min_damping_ratio: xi,
        margin: xi.map(f64::abs),
        error: None,
    }
}

#[test]
fn the_route_page_ranks_hand_made_curves_and_draws_its_plots() {
    let mut rows = vec![
        row("C1", 1200.0, Some(0.004), None),
        row("C2", 250.0, Some(-0.006), Some("low")),
        row("C3", 400.0, Some(-0.002), Some("high")),
        row("C4", 800.0, Some(0.001), None),
    ];
    rows.push(RouteRowView {
        error: Some("radius_m: not a number".to_string()),
        ..row("C5", f64::NAN, None, None)
    });
    let page = temp("route.html");
    std::fs::write(&page, route_page(&rows, "test line").unwrap()).unwrap();
    let dom = clean_dom(&page, false);
    assert!(dom.contains("<span id=\"n-curves\">5</span>"));
    assert!(dom.contains("<span id=\"n-unstable\">2</span>"));
    let order: Vec<usize> = ["C2", "C3", "C4", "C1", "C5"]
        .iter()
        .map(|n| {
            dom.find(&format!("<td>{n}</td>"))
                .unwrap_or_else(|| panic!("{n}"))
        })
        .collect();
    assert!(
        order.windows(2).all(|w| w[0] < w[1]),
        "ranked by ξ_min: {order:?}"
    );
    assert!(dom.contains("radius_m: not a number"));
    assert!(!dom.contains("NaN"), "no NaN on the page");
    let damping = ink(&screenshot(&page, "route-damping", (1000, 400)), (900, 360));
    assert!(damping.0 > 0.01 && damping.1, "ξ_min plot: {damping:?}");
    let wavelength = ink(
        &screenshot(&page, "route-wavelength", (1000, 400)),
        (900, 360),
    );
    assert!(wavelength.0 > 0.01, "wavelength plot: {wavelength:?}");
    let _ = std::fs::remove_file(&page);
}

#[test]
fn an_html_file_in_a_missing_directory_is_refused_before_the_analysis() {
    for command in ["stability", "run"] {
        let out = corrugation(&[command, "--html", "/nonexistent-dir/page.html"]);
        assert_eq!(out.status.code(), Some(2), "{command}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
        assert!(stderr.contains("--html /nonexistent-dir/page.html: no such directory"));
    }
}
