//! The wheel from its drawing: the built-in wheels, the web's mapped mesh (positive corner
//! Jacobians, straight centre line = shorthand), the tread from the contact's wheel profile,
//! and the configuration forms (name, file, table) with their errors; a wheel given by its
//! outline (`tests/data/wheels/generic_outline.csv`) as a whole wheelset and in a
//! configuration.

mod common;

use corrugation::eigen::{real_modes, RealModeSettings};
use corrugation::fe::hex8::hex8_volume;
use corrugation::fe::Model;
use corrugation::stability::StabilityConfig;
use corrugation::wheelset::outline_wheel::OUTLINE_ELEMENT_SIZE_FACTOR;
use corrugation::wheelset::section_mesh::quad_corner_jacobians;
use corrugation::wheelset::{
    build_wheelset, builtin_wheel, builtin_wheel_names, pappus_volume, resolve_wheel, SectionMesh,
    TreadContour, WebPoint, WheelSection, WheelsetSpec,
};
use corrugation_vehicle::wheel_profile;

fn wheel_from(toml_text: &str) -> Result<WheelSection, String> {
    toml::from_str::<WheelsetSpec>(toml_text)
        .map(|s| s.wheel)
        .map_err(|e| e.to_string())
}

fn point(a_mm: f64, r_mm: f64, t_mm: f64) -> WebPoint {
    WebPoint {
        a_m: a_mm / 1e3,
        r_m: r_mm / 1e3,
        thickness_m: t_mm / 1e3,
    }
}

/// The sections the mesh checks run on: every built-in wheel, a reversed S, both dish signs
/// of a straight web, a flat web.
fn test_sections() -> Vec<WheelSection> {
    let mut out: Vec<WheelSection> = builtin_wheel_names()
        .iter()
        .map(|n| builtin_wheel(n).unwrap())
        .collect();
    let generic = builtin_wheel("generic").unwrap();
    for dish in [-0.045, 0.0, 0.045] {
        out.push(generic.with_dish_m(dish));
    }
    let mut s_reversed = generic.clone();
    s_reversed.web = vec![
        point(60.0, 360.0, 30.0),
        point(20.0, 280.0, 26.0),
        point(100.0, 200.0, 28.0),
        point(70.0, 140.0, 36.0),
    ];
    s_reversed.name = "reversed S".into();
    out.push(s_reversed);
    out
}

#[test]
fn every_section_quad_has_positive_corner_jacobians() {
    for section in test_sections() {
        for h in [0.03, 0.015, 0.006] {
            let mesh = SectionMesh::new(&section, h)
                .unwrap_or_else(|e| panic!("{} at h = {h}: {e}", section.name));
            let mut min_ratio = f64::INFINITY;
            for q in &mesh.quads {
                let corners = q.map(|n| mesh.nodes[n]);
                let j = quad_corner_jacobians(corners);
                let mean = j.iter().sum::<f64>() / 4.0;
                min_ratio = min_ratio.min(j.iter().fold(f64::INFINITY, |m, &x| m.min(x)) / mean);
                assert!(j.iter().all(|&x| x > 0.0), "{}: {corners:?}", section.name);
            }
            println!(
                "{:<14} h {:>4.0} mm: {:>4} quads, smallest corner/mean Jacobian {min_ratio:.2}",
                section.name,
                h * 1e3,
                mesh.quads.len()
            );
        }
    }
}

#[test]
fn section_area_moment_matches_pappus_of_the_exact_outline() {
    // Σ over quads of the quad's exact ∫∫ r dA (each quad a polygon) against the outline's.
    for section in test_sections() {
        let exact = corrugation::wheelset::pappus_volume(&section.outline_sampled(2000).unwrap());
        for h in [0.015, 0.004] {
            let mesh = SectionMesh::new(&section, h).unwrap();
            let meshed: f64 = mesh
                .quads
                .iter()
                .map(|q| corrugation::wheelset::pappus_volume(&q.map(|n| mesh.nodes[n])))
                .sum();
            let err = meshed / exact - 1.0;
            println!(
                "{:<14} h {:>2.0} mm: V {:.6} m³ meshed, {:.6} exact, {:+.3} %",
                section.name,
                h * 1e3,
                meshed,
                exact,
                100.0 * err
            );
            // Inscription error: faceted tread (flange arcs) and web chords, O(h²).
            let bound = if h > 0.01 { 0.01 } else { 0.002 };
            assert!(err.abs() < bound, "{}: {err}", section.name);
        }
    }
}

#[test]
fn a_straight_centre_line_meshes_bit_identically_to_the_shorthand() {
    let shorthand = wheel_from(
        "[wheel]\nbase = \"generic\"\ndish_m = -0.03\nweb_thickness_rim_m = 0.045\n\
         web_thickness_hub_m = 0.055\n",
    )
    .unwrap();
    let line = wheel_from(
        "[wheel]\nbase = \"generic\"\nweb = [{ a_m = 0.06, r_m = 0.36, thickness_m = 0.045 }, \
         { a_m = 0.03, r_m = 0.14, thickness_m = 0.055 }]\n",
    )
    .unwrap();
    assert_eq!(shorthand.web, line.web);
    let (a, b) = (
        SectionMesh::new(&shorthand, 0.015).unwrap(),
        SectionMesh::new(&line, 0.015).unwrap(),
    );
    assert_eq!(a.nodes, b.nodes);
    assert_eq!(a.quads, b.quads);
    // And the shorthand on the default base is the paper wheel itself.
    let paper = builtin_wheel("paper").unwrap();
    let on_paper = wheel_from(
        "[wheel]\ndish_m = -0.02\nweb_thickness_rim_m = 0.046\nweb_thickness_hub_m = 0.056\n",
    )
    .unwrap();
    assert_eq!(on_paper.web, paper.web);
    assert_eq!(SectionMesh::new(&paper, 0.03).unwrap().nodes, {
        SectionMesh::new(&on_paper, 0.03).unwrap().nodes
    });
}

#[test]
fn built_in_wheels_and_the_default() {
    assert_eq!(WheelSection::default(), builtin_wheel("paper").unwrap());
    assert_eq!(WheelsetSpec::default().wheel.name, "paper");
    let generic = builtin_wheel("GENERIC").unwrap();
    assert_eq!(
        generic.web,
        vec![point(60.0, 360.0, 26.0), point(90.0, 140.0, 36.0)]
    );
    assert_eq!(generic.hub_extent(), (0.0, 0.18));
    assert!((generic.dish_m() - 0.03).abs() < 1e-15);
    let paper = builtin_wheel("paper").unwrap();
    assert!((paper.dish_m() + 0.02).abs() < 1e-15);
    assert_eq!(paper.web[0].thickness_m, 0.046);
    assert_eq!(paper.web[1].thickness_m, 0.056);
    let s = builtin_wheel("ep2792502").unwrap();
    assert_eq!(s.web.len(), 3);
    assert!(
        s.web[1].a_m > s.web[0].a_m && s.web[1].a_m > s.web[2].a_m,
        "S bulges outboard"
    );
    let err = builtin_wheel("ER7").unwrap_err().0;
    assert!(
        err.contains("unknown wheel `ER7`") && err.contains("generic"),
        "{err}"
    );
}

#[test]
fn the_tread_is_the_contacts_wheel_profile() {
    let lm = wheel_profile("LM").unwrap();
    let default = WheelSection::default();
    assert_eq!(default.tread, TreadContour::from_profile(&lm).unwrap());
    assert_eq!(default.tape_offset_m, lm.back_offset());
    // The mesh's tread nodes lie on the profile's raw points (z = r − R₀ at s = a − a_tape).
    let mesh = SectionMesh::new(&default, 0.015).unwrap();
    for &n in &mesh.tread_nodes {
        let [a, r] = mesh.nodes[n];
        let z = default.tread.radius_increase(a - default.tape_offset_m);
        assert!((r - default.rolling_radius_m - z).abs() < 1e-12);
    }
    // with_wheel_profile: another back offset moves the tape circle with it.
    let moved = lm.clone().with_back_offset(0.0702).unwrap();
    let s = default.with_wheel_profile(&moved).unwrap();
    assert_eq!(s.tape_offset_m, 0.0702);
    // Errors: a back offset outside the rim, a profile short of the field face, a rail.
    let far = lm.clone().with_back_offset(0.2).unwrap();
    let e = default.with_wheel_profile(&far).unwrap_err().0;
    assert!(e.contains("does not fit the rim"), "{e}");
    let wide = WheelSection {
        rim_width_m: 0.160,
        ..default.clone()
    };
    let e = wide.with_wheel_profile(&lm).unwrap_err().0;
    assert!(e.contains("covers") && e.contains("field face"), "{e}");
    let rail = corrugation_vehicle::rail_profile("CHN60").unwrap();
    let e = default.with_wheel_profile(&rail).unwrap_err().0;
    assert!(e.contains("rail profile"), "{e}");
}

#[test]
fn wheel_names_files_and_tables_read_and_write_back() {
    let by_name = wheel_from("wheel = \"generic\"\n").unwrap();
    assert_eq!(by_name, builtin_wheel("generic").unwrap());
    assert_eq!(wheel_from("").unwrap(), WheelSection::default());
    // A table over a base keeps the base's other keys; rim thickness sets the inner radius.
    let t = wheel_from("[wheel]\nbase = \"generic\"\nrim_thickness_m = 0.05\n").unwrap();
    assert!((t.rim_inner_radius_m - 0.37).abs() < 1e-15);
    assert!(
        (t.web[0].r_m - 0.37).abs() < 1e-15,
        "the web starts on the moved rim face"
    );
    assert_eq!(t.name, "generic (modified)");
    // Files: keys at the top level or under [wheel]; the path names the wheel.
    let dir = std::env::temp_dir().join(format!("wheel-drawing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let top = dir.join("top.toml");
    std::fs::write(&top, "base = \"generic\"\ndish_m = 0.01\n").unwrap();
    let wrapped = dir.join("wrapped.toml");
    std::fs::write(
        &wrapped,
        "[wheel]\nname = \"mine\"\nbase = \"generic\"\ndish_m = 0.01\n",
    )
    .unwrap();
    let (a, b) = (
        resolve_wheel(top.to_str().unwrap()).unwrap(),
        resolve_wheel(wrapped.to_str().unwrap()).unwrap(),
    );
    assert_eq!(a.web, b.web);
    assert_eq!(a.name, top.to_str().unwrap());
    assert_eq!(b.name, "mine");
    let via_config = wheel_from(&format!("wheel = {:?}\n", wrapped.to_str().unwrap())).unwrap();
    assert_eq!(via_config, b);
    std::fs::write(&top, "base = \"generic\"\ndish = 0.01\n").unwrap();
    let e = resolve_wheel(top.to_str().unwrap()).unwrap_err().0;
    assert!(e.contains("top.toml") && e.contains("dish"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
    // Written back and read again: the same wheel, for every built-in one and a table.
    for wheel in builtin_wheel_names()
        .iter()
        .map(|n| builtin_wheel(n).unwrap())
        .chain([t])
    {
        let spec = WheelsetSpec {
            wheel,
            ..WheelsetSpec::default()
        };
        let text = toml::to_string(&spec).unwrap();
        let back: WheelsetSpec = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back.wheel.web, spec.wheel.web, "{text}");
        assert_eq!(back.wheel.name, spec.wheel.name, "{text}");
        assert!(back == spec, "{text}");
        // JSON (the reports) too; serde_json's float parsing may round the last bit.
        let json = serde_json::to_string(&spec).unwrap();
        let back: WheelsetSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(back.wheel.name, spec.wheel.name);
        for (p, q) in back.wheel.web.iter().zip(&spec.wheel.web) {
            assert!((p.a_m - q.a_m).abs() + (p.thickness_m - q.thickness_m).abs() < 1e-15);
        }
    }
}

#[test]
fn configuration_errors_are_specific() {
    let web = "web = [{ a_m = 0.06, r_m = 0.36, thickness_m = 0.045 }, \
               { a_m = 0.03, r_m = 0.14, thickness_m = 0.055 }]";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            format!("[wheel]\ndish_m = -0.03\nweb_thickness_hub_m = 0.05\n{web}\n"),
            vec!["`web`", "`dish_m`", "`web_thickness_hub_m`", "one form"],
        ),
        (
            "[wheel]\ndish_mm = 0.03\n".into(),
            vec!["dish_mm", "unknown field"],
        ),
        (
            "[wheel.tread]\npoints = [[0.0, 0.0]]\n".into(),
            vec!["tread", "unknown field"],
        ),
        (
            "wheel = \"S1002\"\n".into(),
            vec!["unknown wheel `S1002`", "paper"],
        ),
        (
            "wheel = \"outline.CSV\"\n".into(),
            vec!["wheel outline outline.CSV", "cannot read"],
        ),
        ("wheel = \"missing.toml\"\n".into(), vec!["missing.toml"]),
        (
            "[wheel]\nrim_thickness_m = 0.05\nrim_inner_radius_m = 0.36\n".into(),
            vec!["rim_inner_radius_m", "rim_thickness_m"],
        ),
        (
            "[wheel]\nbase = \"ep2792502\"\ndish_m = 0.01\n".into(),
            vec!["needs a straight base web", "ep2792502", "3-point"],
        ),
        (
            "[wheel]\nweb = [{ a_m = 0.008, r_m = 0.36, thickness_m = 0.026 }, \
             { a_m = 0.03, r_m = 0.14, thickness_m = 0.03 }]\n"
                .into(),
            vec!["leaves the rim"],
        ),
        (
            "[wheel]\nweb = [{ a_m = 0.06, r_m = 0.36, thickness_m = 0.026 }, \
             { a_m = 0.06, r_m = 0.12, thickness_m = 0.03 }, \
             { a_m = 0.06, r_m = 0.14, thickness_m = 0.03 }]\n"
                .into(),
            vec!["point 1", "crosses into the hub"],
        ),
        (
            "[wheel]\nweb = [{ a_m = 0.06, r_m = 0.36, thickness_m = 0.026 }, \
             { a_m = 0.2, r_m = 0.14, thickness_m = 0.03 }]\nhub_offset_m = -0.1\n"
                .into(),
            vec!["meets the hub outside it"],
        ),
        (
            "[wheel]\nweb = [{ a_m = 0.06, r_m = 0.35, thickness_m = 0.026 }, \
             { a_m = 0.06, r_m = 0.14, thickness_m = 0.03 }]\n"
                .into(),
            vec!["must start on the rim's inner face", "360.0"],
        ),
        (
            "[wheel]\nweb = [{ a_m = 0.06, r_m = 0.36, thickness_m = 0.026 }, \
             { a_m = 0.06, r_m = 0.25, thickness_m = 0.03, colour = 1 }, \
             { a_m = 0.06, r_m = 0.14, thickness_m = 0.03 }]\n"
                .into(),
            vec!["colour"],
        ),
    ];
    for (text, needles) in cases {
        let e = wheel_from(&text).expect_err(&text);
        for n in needles {
            assert!(e.contains(n), "`{n}` not in the error for\n{text}\n{e}");
        }
    }
    // A web curved more sharply than its half thickness folds: an error, not a bad mesh.
    let mut kinked = builtin_wheel("generic").unwrap();
    kinked.web = vec![
        point(60.0, 360.0, 40.0),
        point(60.0, 300.0, 40.0),
        point(110.0, 290.0, 40.0),
        point(60.0, 280.0, 40.0),
        point(60.0, 140.0, 40.0),
    ];
    let e = SectionMesh::new(&kinked, 0.005).unwrap_err().0;
    assert!(e.contains("folds in the web"), "{e}");
}

const OUTLINE_CSV: &str = "tests/data/wheels/generic_outline.csv";

/// Free wheelset: its frequencies (Hz) up to 400 Hz, total mass (kg) and the model.
fn free_wheelset(spec: &WheelsetSpec) -> (Vec<f64>, f64, Model) {
    let mut model = Model::new();
    let ws = build_wheelset(&mut model, spec, [0.0, 0.0, 0.42]).unwrap();
    let system = model.assemble().unwrap();
    let settings = RealModeSettings {
        max_frequency_hz: 400.0,
        ..Default::default()
    };
    let modes = real_modes(&system, &settings).unwrap();
    (modes.frequencies_hz().to_vec(), ws.total_mass_kg, model)
}

/// The CSV outline of the generic wheel as a whole wheelset (the analysis' mesh, 24
/// segments, h = 30 mm, the outline meshed at 0.8 h): positive corner Jacobians everywhere,
/// the axle's seat on the outline's bore, the mass within 1 % and the free wheelset's first
/// flexible modes within 3 % of the generic drawing's wheelset.
#[test]
fn outline_wheelset_matches_the_drawings() {
    let outline = resolve_wheel(OUTLINE_CSV).unwrap();
    let drawing = builtin_wheel("generic").unwrap();
    let o = outline.outline.clone().expect("an outline wheel");
    assert_eq!(outline.name, OUTLINE_CSV);
    assert!((outline.rim_width_m - 0.135).abs() < 1e-9);
    assert!((outline.bore_radius_m - drawing.bore_radius_m).abs() < 1e-9);
    assert!((outline.rolling_radius_m - drawing.rolling_radius_m).abs() < 1e-9);
    assert_eq!(outline.tape_offset_m, drawing.tape_offset_m);
    assert!(outline.dish_m().is_nan() && outline.web.is_empty());
    assert!(outline.rim_inner_radius_m.is_nan() && outline.hub_outer_radius_m.is_nan());
    assert_eq!(outline.with_dish_m(0.01), outline);
    let (h0, h1) = outline.hub_extent();
    let (d0, d1) = drawing.hub_extent();
    assert_eq!((h0, h1), o.hub_extent_m());
    assert!((h0 - d0).abs() < 1e-9 && (h1 - d1).abs() < 1e-9);
    // The section it meshes is the outline with the contact's tread (Pappus within 0.1 %).
    let v = pappus_volume(&outline.outline().unwrap());
    let v_drawing = pappus_volume(&drawing.outline().unwrap());
    assert!((v / v_drawing - 1.0).abs() < 1e-3, "{v} vs {v_drawing}");
    let spec = WheelsetSpec {
        wheel: outline,
        ..WheelsetSpec::default()
    };
    let section = SectionMesh::new(&spec.wheel, spec.element_size_m).unwrap();
    let direct = o
        .mesh(
            &spec.wheel.tread,
            spec.wheel.tape_offset_m,
            OUTLINE_ELEMENT_SIZE_FACTOR * spec.element_size_m,
        )
        .unwrap();
    assert_eq!(section.quads, direct.quads, "the outline meshed directly");
    // The axle's seat is the outline's bore.
    let half = 0.5 * spec.back_to_back_m;
    let profile = spec.axle_profile().unwrap();
    assert_eq!(profile[2], (half + h0, o.bore_radius_m()));
    assert_eq!(profile[3], (half + h1, o.bore_radius_m()));
    let (f, mass, model) = free_wheelset(&spec);
    for (i, hex) in model.hexahedra.iter().enumerate() {
        let c = hex.nodes.map(|n| model.positions()[n]);
        let jmin = common::hex_corner_jacobians(&c)
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        assert!(
            hex8_volume(&c) > 0.0 && jmin > 0.0,
            "hexahedron {i}: {jmin:e}"
        );
    }
    let drawing_spec = WheelsetSpec {
        wheel: drawing,
        ..WheelsetSpec::default()
    };
    let (f_drawing, mass_drawing, _) = free_wheelset(&drawing_spec);
    println!("mass: outline {mass:.2} kg, drawing {mass_drawing:.2} kg");
    assert!((mass / mass_drawing - 1.0).abs() < 0.01);
    let flexible = |f: &[f64]| f.iter().copied().filter(|&x| x > 5.0).collect::<Vec<f64>>();
    let (a, b) = (flexible(&f), flexible(&f_drawing));
    assert!(f.iter().take(6).all(|&x| x < 1.0) && a.len() >= 4, "{f:?}");
    for k in 0..4 {
        let d = a[k] / b[k] - 1.0;
        println!(
            "flexible mode {}: outline {:.1} Hz, drawing {:.1} Hz ({:+.2} %)",
            k + 1,
            a[k],
            b[k],
            100.0 * d
        );
        assert!(d.abs() < 0.03, "mode {}: {} vs {} Hz", k + 1, a[k], b[k]);
    }
}

/// `[wheelset] wheel = "….csv"` in a configuration gives the outline wheel; a bad CSV's own
/// fault comes through the configuration; the wheel profile moves the tape circle and R₀.
#[test]
fn outline_wheel_in_a_configuration() {
    let text = format!("[wheelset]\nwheel = {OUTLINE_CSV:?}\n");
    let config = StabilityConfig::from_toml_str(&text).unwrap();
    let wheel = &config.wheelset.wheel;
    assert_eq!(wheel, &resolve_wheel(OUTLINE_CSV).unwrap());
    assert!(wheel.outline.is_some());
    let json = serde_json::to_value(&config.wheelset).unwrap();
    assert_eq!(json["wheel"]["name"], OUTLINE_CSV);
    assert!(json["wheel"]["outline"]["points"].as_array().unwrap().len() > 4);
    assert!(json["wheel"].get("web").is_none());
    wheel.validate().unwrap();
    // Another back offset: the tape circle moves and R₀ is the outline's radius there.
    let lm = wheel_profile("LM").unwrap();
    let moved = lm.with_back_offset(0.0702).unwrap();
    let s = wheel.with_wheel_profile(&moved).unwrap();
    assert_eq!(s.tape_offset_m, 0.0702);
    let o = s.outline.as_ref().unwrap();
    assert_eq!(s.rolling_radius_m, o.radius_at_m(0.0702));
    assert!((s.outer_radius(0.0702) - s.rolling_radius_m).abs() < 1e-12);
    let mut changed = wheel.clone();
    changed.bore_radius_m += 0.001;
    let e = changed.validate().unwrap_err().0;
    assert!(e.contains("bore_radius_m") && e.contains("outline"), "{e}");
    // Bad CSVs: their specific faults, naming the file.
    let dir = std::env::temp_dir().join(format!("wheel-outline-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (body, expected) in [
        ("y_mm,r_mm\n0,100\n10,100\n10,100\n0,200\n", "coincide"),
        ("0,100\n10,abc\n", "line 2"),
        ("0,100\n10,100\n0,200\n", "at least 4"),
    ] {
        let path = dir.join("bad.csv");
        std::fs::write(&path, body).unwrap();
        let text = format!("[wheelset]\nwheel = {:?}\n", path.to_str().unwrap());
        let e = StabilityConfig::from_toml_str(&text)
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.csv") && e.contains(expected), "{e}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
