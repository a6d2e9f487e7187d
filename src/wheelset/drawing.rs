//! Reading a [`WheelSection`] from a configuration, and writing it back.
//!
//! A configuration's `wheel` is either a string, a built-in name, a `.toml` file or a `.csv`
//! outline ([`resolve_wheel`], [`super::outline_wheel`]), or a table whose keys override a base wheel:
//!
//! ```toml
//! [wheelset.wheel]
//! base = "generic"          # built-in wheel the other keys override (default "paper")
//! dish_m = -0.03            # straight-web shorthand: dish, web_rim_axial_m,
//! web_thickness_rim_m = 0.045   # web_thickness_rim_m, web_thickness_hub_m
//! ```
//!
//! or, with the web's centre line (rim junction first, r strictly decreasing; thickness normal
//! to the line), which must not be combined with the shorthand keys:
//!
//! ```toml
//! [wheelset.wheel]
//! web = [{ a_m = 0.074, r_m = 0.36, thickness_m = 0.032 },
//!        { a_m = 0.118, r_m = 0.25, thickness_m = 0.029 },
//!        { a_m = 0.061, r_m = 0.14, thickness_m = 0.036 }]
//! ```
//!
//! Unknown keys are errors. Given rim and hub radii move a base's centre line with them (its
//! radii mapped linearly from the base's [R_ho, R_ri] onto the new one). The tread is not a
//! key: it is the contact's wheel profile ([`WheelSection::with_wheel_profile`]). Written
//! back, a wheel is its name and every resolved dimension with its centre line (no tread), a
//! table that reads back to the same wheel when the tread is the default LM. An outline wheel
//! is written as its name, its derived dimensions and its outline's points; that table does
//! not read back (give the `.csv` file again).

use super::catalog::{builtin_wheel, lm_tread, straight_web};
use super::outline::WheelOutline;
use super::section::WheelSection;
use super::web::WebPoint;
use crate::fe::ModelError;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

/// The keys of a `[wheel]` table, every one optional (the base wheel gives the rest).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct WheelTable {
    /// Built-in wheel the other keys override (default `paper`).
    base: Option<String>,
    /// A label for the wheel (default: the base's name, marked modified if keys override it).
    name: Option<String>,
    rolling_radius_m: Option<f64>,
    rim_width_m: Option<f64>,
    tape_offset_m: Option<f64>,
    rim_inner_radius_m: Option<f64>,
    /// Radial rim thickness under the tape circle, R₀ − R_ri (alternative to
    /// `rim_inner_radius_m`).
    rim_thickness_m: Option<f64>,
    /// The web's centre line.
    web: Option<Vec<WebPoint>>,
    web_rim_axial_m: Option<f64>,
    dish_m: Option<f64>,
    web_thickness_rim_m: Option<f64>,
    web_thickness_hub_m: Option<f64>,
    hub_length_m: Option<f64>,
    hub_offset_m: Option<f64>,
    hub_outer_radius_m: Option<f64>,
    bore_radius_m: Option<f64>,
}

/// A wheel file whose keys sit under one `[wheel]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WheelFile {
    wheel: WheelTable,
}

impl WheelTable {
    /// The wheel these keys describe; `default_name` names it when no `name` key is given and
    /// keys override the base (a file's path), else "<base> (modified)".
    fn resolve(self, default_name: Option<&str>) -> Result<WheelSection, ModelError> {
        let base = builtin_wheel(self.base.as_deref().unwrap_or("paper"))?;
        if let (Some(_), Some(_)) = (self.rim_inner_radius_m, self.rim_thickness_m) {
            return Err(ModelError(
                "wheel: `rim_inner_radius_m` and `rim_thickness_m` both given; they say the \
                 same thing, give one"
                    .into(),
            ));
        }
        let shorthand: Vec<&str> = [
            ("web_rim_axial_m", self.web_rim_axial_m),
            ("dish_m", self.dish_m),
            ("web_thickness_rim_m", self.web_thickness_rim_m),
            ("web_thickness_hub_m", self.web_thickness_hub_m),
        ]
        .iter()
        .filter(|(_, v)| v.is_some())
        .map(|(k, _)| *k)
        .collect();
        let scalars = [
            self.rolling_radius_m,
            self.rim_width_m,
            self.tape_offset_m,
            self.rim_inner_radius_m,
            self.rim_thickness_m,
            self.hub_length_m,
            self.hub_offset_m,
            self.hub_outer_radius_m,
            self.bore_radius_m,
        ];
        let modified =
            scalars.iter().any(|v| v.is_some()) || !shorthand.is_empty() || self.web.is_some();
        let mut s = base.clone();
        let set = |field: &mut f64, v: Option<f64>| *field = v.unwrap_or(*field);
        set(&mut s.rolling_radius_m, self.rolling_radius_m);
        set(&mut s.rim_width_m, self.rim_width_m);
        set(&mut s.tape_offset_m, self.tape_offset_m);
        set(&mut s.rim_inner_radius_m, self.rim_inner_radius_m);
        if let Some(t) = self.rim_thickness_m {
            s.rim_inner_radius_m = s.rolling_radius_m - t;
        }
        set(&mut s.hub_length_m, self.hub_length_m);
        set(&mut s.hub_offset_m, self.hub_offset_m);
        set(&mut s.hub_outer_radius_m, self.hub_outer_radius_m);
        set(&mut s.bore_radius_m, self.bore_radius_m);
        let (ri, rh) = (s.rim_inner_radius_m, s.hub_outer_radius_m);
        s.web = match (self.web, base.web.as_slice()) {
            (Some(_), _) if !shorthand.is_empty() => {
                return Err(ModelError(format!(
                    "wheel: both the web centre line `web` and the straight-web shorthand `{}` \
                     are given; use one form",
                    shorthand.join("`, `")
                )));
            }
            (Some(web), _) => web,
            (None, [rim, hub]) => straight_web(
                self.web_rim_axial_m.unwrap_or(rim.a_m),
                self.dish_m.unwrap_or(hub.a_m - rim.a_m),
                self.web_thickness_rim_m.unwrap_or(rim.thickness_m),
                self.web_thickness_hub_m.unwrap_or(hub.thickness_m),
                ri,
                rh,
            ),
            (None, _) if !shorthand.is_empty() => {
                return Err(ModelError(format!(
                    "wheel: the straight-web shorthand `{}` needs a straight base web, but \
                     `{}` has a {}-point centre line; give `web` instead",
                    shorthand.join("`, `"),
                    base.name,
                    base.web.len()
                )));
            }
            (None, web) => {
                let (bri, brh) = (base.rim_inner_radius_m, base.hub_outer_radius_m);
                web.iter()
                    .map(|p| WebPoint {
                        r_m: rh + (p.r_m - brh) * (ri - rh) / (bri - brh),
                        ..*p
                    })
                    .collect()
            }
        };
        s.name = match (self.name, modified, default_name) {
            (Some(n), _, _) => n,
            (None, false, _) => base.name.clone(),
            (None, true, Some(d)) => d.to_string(),
            (None, true, None) => format!("{} (modified)", base.name),
        };
        s.validate()?;
        Ok(s)
    }
}

/// Resolves a configuration's wheel: a built-in name, or a path ending in `.toml` holding the
/// `[wheel]` table's keys (at its top level, or under one `[wheel]` table), or a path ending in
/// `.csv` holding a closed outline ([`WheelOutline::from_file`]), which gives an outline wheel
/// ([`WheelSection::from_outline`]) with the default LM tread until the contact's wheel profile
/// replaces it ([`WheelSection::with_wheel_profile`]). Errors name the file and the fault.
pub fn resolve_wheel(spec: &str) -> Result<WheelSection, ModelError> {
    let lower = spec.to_ascii_lowercase();
    if lower.ends_with(".csv") {
        let outline = WheelOutline::from_file(std::path::Path::new(spec))?;
        let (tread, tape) = lm_tread();
        return WheelSection::from_outline(outline, tread, tape);
    }
    if lower.ends_with(".toml") {
        let text = std::fs::read_to_string(spec)
            .map_err(|e| ModelError(format!("wheel file `{spec}`: {e}")))?;
        return wheel_from_toml_str(&text, spec)
            .map_err(|e| ModelError(format!("wheel file `{spec}`: {}", e.0)));
    }
    builtin_wheel(spec)
}

/// Reads a wheel file's text (the `[wheel]` keys at the top level or under `[wheel]`);
/// `source` names the wheel unless the file gives `name`.
pub fn wheel_from_toml_str(text: &str, source: &str) -> Result<WheelSection, ModelError> {
    let one_line = |e: toml::de::Error| match e.span() {
        Some(span) => {
            let line = text.get(..span.start).unwrap_or(text).matches('\n').count() + 1;
            ModelError(format!("line {line}: {}", e.message()))
        }
        None => ModelError(e.message().to_string()),
    };
    let parsed: toml::Table = toml::from_str(text).map_err(one_line)?;
    let wrapped = parsed.len() == 1 && parsed.get("wheel").is_some_and(|v| v.is_table());
    let table = if wrapped {
        toml::from_str::<WheelFile>(text).map(|f| f.wheel)
    } else {
        toml::from_str::<WheelTable>(text)
    }
    .map_err(one_line)?;
    table.resolve(Some(source))
}

impl<'de> Deserialize<'de> for WheelSection {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct WheelVisitor;
        impl<'de> Visitor<'de> for WheelVisitor {
            type Value = WheelSection;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "a built-in wheel name, a .toml wheel file, a .csv outline, or a [wheel] table",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<WheelSection, E> {
                resolve_wheel(v).map_err(|e| E::custom(e.0))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<WheelSection, A::Error> {
                WheelTable::deserialize(de::value::MapAccessDeserializer::new(map))?
                    .resolve(None)
                    .map_err(|e| de::Error::custom(e.0))
            }
        }
        deserializer.deserialize_any(WheelVisitor)
    }
}

/// The written form: the name and every resolved dimension (see the module docs).
#[derive(Serialize)]
struct WheelOut<'a> {
    name: &'a str,
    rolling_radius_m: f64,
    rim_width_m: f64,
    tape_offset_m: f64,
    rim_inner_radius_m: f64,
    hub_length_m: f64,
    hub_offset_m: f64,
    hub_outer_radius_m: f64,
    bore_radius_m: f64,
    web: &'a [WebPoint],
}

/// The written form of an outline wheel: its name (the file), the dimensions derived from
/// the outline, and the outline itself (its points in wheel-local (a, r) metres).
#[derive(Serialize)]
struct OutlineWheelOut<'a> {
    name: &'a str,
    rolling_radius_m: f64,
    rim_width_m: f64,
    tape_offset_m: f64,
    hub_length_m: f64,
    bore_radius_m: f64,
    outline: &'a WheelOutline,
}

impl Serialize for WheelSection {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        if let Some(outline) = &self.outline {
            return OutlineWheelOut {
                name: &self.name,
                rolling_radius_m: self.rolling_radius_m,
                rim_width_m: self.rim_width_m,
                tape_offset_m: self.tape_offset_m,
                hub_length_m: self.hub_length_m,
                bore_radius_m: self.bore_radius_m,
                outline,
            }
            .serialize(serializer);
        }
        WheelOut {
            name: &self.name,
            rolling_radius_m: self.rolling_radius_m,
            rim_width_m: self.rim_width_m,
            tape_offset_m: self.tape_offset_m,
            rim_inner_radius_m: self.rim_inner_radius_m,
            hub_length_m: self.hub_length_m,
            hub_offset_m: self.hub_offset_m,
            hub_outer_radius_m: self.hub_outer_radius_m,
            bore_radius_m: self.bore_radius_m,
            web: &self.web,
        }
        .serialize(serializer)
    }
}
