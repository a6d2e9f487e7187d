//! Built-in named wheels: [`builtin_wheel`], [`builtin_wheel_names`], and the default wheel
//! (`paper`); a configuration's `wheel = "NAME" | "FILE.toml" | "FILE.csv"` is resolved by
//! [`super::drawing::resolve_wheel`]. Dimensions and their sources: `docs/wheelset.md`,
//! "Built-in wheels".
//!
//! All three are 840 mm wheels with the rim, tread and hub of the `generic` wheel (rim width
//! 135 mm, rim inner radius 360 mm, hub 180 mm long, Ø280 outside, Ø195 bore); the tread is
//! the built-in LM profile of `corrugation-vehicle` (the contact's profile, tape circle 70 mm
//! from the flange back).

use super::section::{TreadContour, WheelSection};
use super::web::WebPoint;
use crate::fe::ModelError;

/// The names [`builtin_wheel`] knows, the default (`paper`) first.
pub fn builtin_wheel_names() -> &'static [&'static str] {
    &["paper", "generic", "ep2792502"]
}

/// A built-in wheel by name (case-insensitive); the error lists the names.
pub fn builtin_wheel(name: &str) -> Result<WheelSection, ModelError> {
    match name.to_ascii_lowercase().as_str() {
        "paper" => Ok(paper()),
        "generic" => Ok(generic()),
        "ep2792502" => Ok(ep2792502()),
        _ => Err(ModelError(format!(
            "unknown wheel `{name}`: the built-in wheels are {}; or give a .toml or .csv file",
            builtin_wheel_names().join(", ")
        ))),
    }
}

/// The default tread: the built-in LM profile of `corrugation-vehicle`, whose back offset
/// (70 mm) is the tape offset.
pub(super) fn lm_tread() -> (TreadContour, f64) {
    let lm = corrugation_vehicle::wheel_profile("LM")
        .expect("the built-in LM wheel profile is constructed from fixed data");
    let tread = TreadContour::from_profile(&lm).expect("LM is a wheel profile");
    (tread, lm.back_offset())
}

/// A straight (conical) web: centre line from (a_rim, R_ri) to (a_rim + dish, R_ho), the
/// thicknesses at its ends.
pub(crate) fn straight_web(
    a_rim_m: f64,
    dish_m: f64,
    thickness_rim_m: f64,
    thickness_hub_m: f64,
    rim_inner_radius_m: f64,
    hub_outer_radius_m: f64,
) -> Vec<WebPoint> {
    vec![
        WebPoint {
            a_m: a_rim_m,
            r_m: rim_inner_radius_m,
            thickness_m: thickness_rim_m,
        },
        WebPoint {
            a_m: a_rim_m + dish_m,
            r_m: hub_outer_radius_m,
            thickness_m: thickness_hub_m,
        },
    ]
}

/// `generic`: the wheel used before the drawings (issue 3): 840 mm, rim width 135 mm, rim
/// inner radius 360 mm; a straight web 26 mm thick at the rim, 36 mm at the hub, meeting the
/// rim 60 mm from the flange back, dish +30 mm (hub toward the field side); hub 180 mm long
/// centred on the web, Ø280 outside, bore Ø195. Typical values, not from one drawing.
pub fn generic() -> WheelSection {
    let (tread, tape) = lm_tread();
    WheelSection {
        name: "generic".into(),
        rolling_radius_m: 0.420,
        rim_width_m: 0.135,
        tape_offset_m: tape,
        rim_inner_radius_m: 0.360,
        web: straight_web(0.060, 0.030, 0.026, 0.036, 0.360, 0.140),
        hub_length_m: 0.180,
        hub_offset_m: 0.0,
        hub_outer_radius_m: 0.140,
        bore_radius_m: 0.0975,
        tread,
        outline: None,
    }
}

/// `paper`: the wheel identified from the paper's Fig. 4, the default. Its dish **−20 mm (hub
/// toward the flange side)** and its web thicknesses **46 mm at the rim and 56 mm at the hub**
/// are CALIBRATED against the paper's Fig. 4 case (δ 37.02° / 1.53°, α 0, μ 0.4, the default
/// 12 m beam-rail model): the web thickness so that the least stable mode lies at the paper's
/// 500 Hz (45/55 mm gave 495.5 Hz, 47/57 mm 505.4 Hz), the dish where that mode's ξ is least
/// (−0.0230 at −20 mm against −0.0215 at −40 and −0.0205 at 0: the paper's −0.026 is not
/// reached by any dish; `examples/wheel_map.rs`, docs/wheelset.md). Everything else this wheel
/// gives (the mode's rail participation, other operating points, the other figures, the
/// paper's curve end to end) is a prediction. All other dimensions are those of [`generic`].
pub fn paper() -> WheelSection {
    WheelSection {
        name: "paper".into(),
        web: straight_web(0.060, -0.020, 0.046, 0.056, 0.360, 0.140),
        ..generic()
    }
}

/// The default wheel is the paper's.
impl Default for WheelSection {
    fn default() -> Self {
        paper()
    }
}

/// `ep2792502`: an S-shaped web of the design claimed in patent EP 2 792 502 (a railway
/// wheel whose web centre line runs from the rim junction, at most 0.08 W from the rim's
/// central plane away from the flange, through a central point 0.35–0.4 W from that plane
/// away from the flange, to the hub junction at most 0.1 W from it toward the flange; web
/// thickness ratios rim/hub 0.7–1.1 and centre/hub 0.7–0.9). Taken at mid-range values of
/// the claims on the `generic` rim and hub (W = 135 mm, central plane a = 67.5 mm): rim
/// junction +0.05 W (a = 74.25 mm), central point +0.375 W (a = 118.1 mm), hub junction
/// −0.05 W (a = 60.75 mm); thicknesses hub 36 mm (assumed, as `generic`), rim 0.9 × 36 =
/// 32.4 mm, centre 0.8 × 36 = 28.8 mm; the central point's radius, 250 mm (midway between rim
/// and hub), is assumed (the claims do not fix it).
pub fn ep2792502() -> WheelSection {
    let g = generic();
    let (w, plane) = (g.rim_width_m, 0.5 * g.rim_width_m);
    let t_hub = 0.036;
    WheelSection {
        name: "ep2792502".into(),
        web: vec![
            WebPoint {
                a_m: plane + 0.05 * w,
                r_m: g.rim_inner_radius_m,
                thickness_m: 0.9 * t_hub,
            },
            WebPoint {
                a_m: plane + 0.375 * w,
                r_m: 0.250,
                thickness_m: 0.8 * t_hub,
            },
            WebPoint {
                a_m: plane - 0.05 * w,
                r_m: g.hub_outer_radius_m,
                thickness_m: t_hub,
            },
        ],
        ..g
    }
}
