//! Wheel and rail profiles: a smooth (C²) curve z(s) in the profile's own *side frame*, and
//! readers for Simpack `.prw`/`.prr` files and plain y,z CSV.
//!
//! Side frame (the same for wheels and rails, for either side of the track):
//! - `s` lateral, positive toward the **field side** (away from the track centre), so the
//!   wheel flange and the rail gauge face lie at negative `s`;
//! - `z` positive **downward**.
//!
//! Wheel: `s = 0` at the tread datum (nominal rolling circle), `z` is the radius increase over
//! the nominal radius (`r(s) = r0 + z(s)`), the flange back face lies at `s = −back_offset`.
//! Rail: `z` is the depth below the profile's reference (usually the crown); the rail is
//! placed on the track by the geometry module (inclination, gauge point).
//!
//! This is Simpack's own profile convention after its `mirror`/`inversion` processing, so the
//! files are read without any further transformation.

use crate::error::{Result, VehicleError};
use crate::spline::CubicSpline;

/// Steepest chord slope |dz/ds| kept from a profile (tan 80°): contact beyond an 80° contact
/// angle is not modelled and near-vertical flanks would make z(s) ill-conditioned.
pub const MAX_SLOPE: f64 = 5.671_281_819_617_709;

/// Whether a profile is a wheel or a rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    /// A wheel profile (`z` = radius increase).
    Wheel,
    /// A rail profile (`z` = depth).
    Rail,
}

/// A smooth profile z(s) in SI units (m).
#[derive(Debug, Clone)]
pub struct Profile {
    name: String,
    kind: ProfileKind,
    points: Vec<(f64, f64)>,
    raw: Vec<(f64, f64)>,
    spline: CubicSpline,
    back_offset: f64,
}

impl Profile {
    /// Builds a profile from side-frame points (m). Points are sorted, duplicates dropped, and
    /// the contiguous part around the reference (crown for rails, `s = 0` for wheels) whose chord
    /// slopes stay below [`MAX_SLOPE`] is kept. For wheels `back_offset` (m) is the distance from
    /// the flange back face to the tread datum; `None` takes the innermost point of the data.
    pub fn from_points(
        name: &str,
        kind: ProfileKind,
        points: &[(f64, f64)],
        back_offset: Option<f64>,
    ) -> Result<Self> {
        let err = |reason: String| VehicleError::Profile {
            name: name.to_string(),
            reason,
        };
        if points.iter().any(|(s, z)| !s.is_finite() || !z.is_finite()) {
            return Err(err("non-finite coordinate".into()));
        }
        let mut pts = points.to_vec();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts.dedup_by(|b, a| (b.0 - a.0).abs() < 1e-9);
        if pts.len() < 4 {
            return Err(err(format!(
                "needs at least 4 distinct points, got {}",
                pts.len()
            )));
        }
        let s_data_min = pts[0].0;
        // Reference index: the crown (min z) for rails, the point nearest s = 0 for wheels.
        let i_ref = match kind {
            ProfileKind::Rail => (0..pts.len())
                .min_by(|&i, &j| pts[i].1.total_cmp(&pts[j].1))
                .unwrap_or(0),
            ProfileKind::Wheel => (0..pts.len())
                .min_by(|&i, &j| pts[i].0.abs().total_cmp(&pts[j].0.abs()))
                .unwrap_or(0),
        };
        let steep = |i: usize| {
            let (a, b) = (pts[i], pts[i + 1]);
            ((b.1 - a.1) / (b.0 - a.0)).abs() > MAX_SLOPE
        };
        let mut lo = i_ref;
        while lo > 0 && !steep(lo - 1) {
            lo -= 1;
        }
        let mut hi = i_ref;
        while hi + 1 < pts.len() && !steep(hi) {
            hi += 1;
        }
        let kept: Vec<(f64, f64)> = pts[lo..=hi].to_vec();
        if kept.len() < 4 {
            return Err(err(
                "fewer than 4 points left after trimming steep flanks".into()
            ));
        }
        let span = kept[kept.len() - 1].0 - kept[0].0;
        if span < 0.02 {
            return Err(err(format!(
                "usable lateral extent {:.1} mm is too short (need >= 20 mm)",
                span * 1e3
            )));
        }
        let s: Vec<f64> = kept.iter().map(|p| p.0).collect();
        let z: Vec<f64> = kept.iter().map(|p| p.1).collect();
        let spline = CubicSpline::new(name, &s, &z)?;
        let back_offset = match (kind, back_offset) {
            (ProfileKind::Rail, _) => 0.0,
            (ProfileKind::Wheel, Some(b)) => crate::error::positive("back_offset", b)?,
            (ProfileKind::Wheel, None) => -s_data_min,
        };
        if kind == ProfileKind::Wheel && back_offset <= 0.0 {
            return Err(err(
                "wheel data has no flange side (all points at s >= 0); the tread datum must be s = 0"
                    .into(),
            ));
        }
        Ok(Self {
            name: name.to_string(),
            kind,
            points: kept,
            raw: pts,
            spline,
            back_offset,
        })
    }

    /// Profile name (file name or built-in name).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Wheel or rail.
    pub fn kind(&self) -> ProfileKind {
        self.kind
    }

    /// The kept side-frame points (m).
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// All sorted, de-duplicated input points (m), including the steep flanks that the smooth
    /// representation leaves out (used to find the gauge point on a rail's gauge face).
    pub fn raw_points(&self) -> &[(f64, f64)] {
        &self.raw
    }

    /// Distance from the flange back face to the tread datum (m); 0 for rails.
    pub fn back_offset(&self) -> f64 {
        self.back_offset
    }

    /// Returns the same wheel with another back-face offset (m).
    pub fn with_back_offset(mut self, back_offset: f64) -> Result<Self> {
        self.back_offset = crate::error::positive("back_offset", back_offset)?;
        Ok(self)
    }

    /// Lateral range (m) of the smooth representation.
    pub fn s_range(&self) -> (f64, f64) {
        (self.spline.s_min(), self.spline.s_max())
    }

    /// Whether `s` lies in the profile's range.
    pub fn contains(&self, s: f64) -> bool {
        self.spline.contains(s)
    }

    /// z, dz/ds, d²z/ds² at `s`.
    pub fn eval(&self, s: f64) -> (f64, f64, f64) {
        self.spline.eval(s)
    }

    /// Reads a Simpack `.prw` (wheel) or `.prr` (rail) profile from text.
    ///
    /// Honoured header keys: `type` (0 rail, 1 wheel), `shift.y`, `shift.z`, `rotate`,
    /// `mirror.y`, `mirror.z`, `bound.y.min/max`, `bound.z.min/max` (active when min < max),
    /// `units.len.f` (length units per metre) and `units.ang.f`. Lines starting with `!` are
    /// comments; the points are the rows between `point.begin` and `point.end`.
    pub fn from_simpack_str(name: &str, text: &str) -> Result<Self> {
        let err = |reason: String| VehicleError::Profile {
            name: name.to_string(),
            reason,
        };
        let mut kind = None;
        let mut len_f = 1000.0;
        let mut ang_f = 1.0;
        let (mut shift_y, mut shift_z, mut rotate) = (0.0, 0.0, 0.0);
        let (mut mirror_y, mut mirror_z) = (false, false);
        let (mut by, mut bz) = ((1.0, 0.0), (1.0, 0.0));
        let mut raw = Vec::new();
        let mut in_points = false;
        for (lineno, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.starts_with('!') || line.is_empty() {
                continue;
            }
            let body = line.split('!').next().unwrap_or("").trim();
            if body == "point.begin" {
                in_points = true;
                continue;
            }
            if body == "point.end" {
                in_points = false;
                continue;
            }
            if in_points {
                let vals: Vec<f64> = body
                    .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
                    .filter(|t| !t.is_empty())
                    .map(|t| t.parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|e| err(format!("line {}: bad number ({e})", lineno + 1)))?;
                if vals.len() < 2 {
                    return Err(err(format!("line {}: expected y and z", lineno + 1)));
                }
                if !(vals[0].is_finite() && vals[1].is_finite()) {
                    return Err(err(format!(
                        "line {}: the point ({}, {}) is not finite",
                        lineno + 1,
                        vals[0],
                        vals[1]
                    )));
                }
                raw.push((vals[0], vals[1]));
                continue;
            }
            if let Some((key, value)) = body.split_once('=') {
                let key = key.trim();
                let value = value.trim().trim_matches('\'');
                let num = || {
                    value
                        .parse::<f64>()
                        .map_err(|e| err(format!("line {}: {key}: {e}", lineno + 1)))
                };
                match key {
                    "type" if kind.is_none() => {
                        kind = Some(match num()? as i64 {
                            0 => ProfileKind::Rail,
                            1 => ProfileKind::Wheel,
                            t => return Err(err(format!("unknown profile type {t}"))),
                        })
                    }
                    "units.len.f" => len_f = num()?,
                    "units.ang.f" => ang_f = num()?,
                    "shift.y" => shift_y = num()?,
                    "shift.z" => shift_z = num()?,
                    "rotate" => rotate = num()?,
                    "mirror.y" => mirror_y = num()? != 0.0,
                    "mirror.z" => mirror_z = num()? != 0.0,
                    "bound.y.min" => by.0 = num()?,
                    "bound.y.max" => by.1 = num()?,
                    "bound.z.min" => bz.0 = num()?,
                    "bound.z.max" => bz.1 = num()?,
                    _ => {}
                }
            }
        }
        let kind = kind.ok_or_else(|| err("no header `type` (0 rail, 1 wheel)".into()))?;
        if !(len_f.is_finite() && len_f > 0.0 && ang_f.is_finite() && ang_f > 0.0) {
            return Err(err("bad unit factors".into()));
        }
        if raw.is_empty() {
            return Err(err("no points between point.begin and point.end".into()));
        }
        let (c, s) = ((rotate / ang_f).cos(), (rotate / ang_f).sin());
        let pts: Vec<(f64, f64)> = raw
            .into_iter()
            .filter(|&(y, _)| by.0 >= by.1 || (y >= by.0 && y <= by.1))
            .filter(|&(_, z)| bz.0 >= bz.1 || (z >= bz.0 && z <= bz.1))
            .map(|(y, z)| {
                let (y, z) = (y + shift_y, z + shift_z);
                let (y, z) = (c * y - s * z, s * y + c * z);
                let y = if mirror_y { -y } else { y };
                let z = if mirror_z { -z } else { z };
                (y / len_f, z / len_f)
            })
            .collect();
        check_width(&pts).map_err(|width| {
            err(format!(
                "the profile is {} wide: check units.len.f = {} (length units per metre, \
                 1000 for points in mm)",
                format_length(width),
                short_number(len_f)
            ))
        })?;
        if let Some(k) = first_reversal(&pts) {
            return Err(err(format!(
                "point {} (y = {} m) turns back: the points of a profile must run one way in y",
                k + 1,
                pts[k].0
            )));
        }
        Self::from_points(name, kind, &pts, None)
    }

    /// Reads a Simpack profile file.
    pub fn from_simpack_file(path: &std::path::Path) -> Result<Self> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| VehicleError::Profile {
            name: name.clone(),
            reason: format!("cannot read: {e}"),
        })?;
        Self::from_simpack_str(&name, &text)
    }

    /// Reads plain `y,z` rows in millimetres (side-frame convention above; a non-numeric first
    /// line is taken as a header; `#` starts a comment).
    pub fn from_csv_str(name: &str, kind: ProfileKind, text: &str) -> Result<Self> {
        let mut pts = Vec::new();
        let mut lines = Vec::new();
        for (lineno, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let vals: std::result::Result<Vec<f64>, _> = line
                .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
                .filter(|t| !t.is_empty())
                .map(str::parse::<f64>)
                .collect();
            match vals {
                Ok(v) if v.len() >= 2 && v[0].is_finite() && v[1].is_finite() => {
                    pts.push((v[0] * 1e-3, v[1] * 1e-3));
                    lines.push(lineno + 1);
                }
                _ if pts.is_empty() && lineno == 0 => continue,
                _ => {
                    return Err(VehicleError::Profile {
                        name: name.to_string(),
                        reason: format!(
                            "line {}: expected two finite numbers y,z (mm)",
                            lineno + 1
                        ),
                    })
                }
            }
        }
        check_width(&pts).map_err(|width| VehicleError::Profile {
            name: name.to_string(),
            reason: format!(
                "the profile is {} wide: CSV profiles are in millimetres",
                format_length(width)
            ),
        })?;
        if let Some(k) = first_reversal(&pts) {
            return Err(VehicleError::Profile {
                name: name.to_string(),
                reason: format!(
                    "line {}: y = {} mm turns back: the points of a profile must run one way in y",
                    lines[k],
                    pts[k].0 * 1e3
                ),
            });
        }
        Self::from_points(name, kind, &pts, None)
    }

    /// Loads a profile file by extension: `.prw` / `.prr` (Simpack) or `.csv` (y,z in mm, kind
    /// given by `csv_kind`).
    pub fn from_file(path: &std::path::Path, csv_kind: ProfileKind) -> Result<Self> {
        let name = path.display().to_string();
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "prw" | "prr" => Self::from_simpack_file(path),
            "csv" | "txt" => {
                let text = std::fs::read_to_string(path).map_err(|e| VehicleError::Profile {
                    name: name.clone(),
                    reason: format!("cannot read: {e}"),
                })?;
                Self::from_csv_str(&name, csv_kind, &text)
            }
            _ => Err(VehicleError::Profile {
                name,
                reason: "unknown extension (expected .prw, .prr or .csv)".into(),
            }),
        }
    }
}

/// Lateral extent (m) a wheel or rail profile can have: a rail head is ≈ 70 mm wide, a wheel
/// tread with its flange ≈ 140 mm; outside 5 mm – 1 m the length unit is wrong.
const PROFILE_WIDTH_RANGE_M: (f64, f64) = (0.005, 1.0);

/// `x` as written when it is short (1000, 0.5), else in exponent form (1e-300), so that a
/// message never prints hundreds of digits.
fn short_number(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() <= 12 {
        plain
    } else {
        format!("{x:e}")
    }
}

/// The index of the first point where y turns back against the direction of the points
/// before it (equal y, a vertical flank, is allowed): a profile file lists one curve, and
/// sorting a zig-zag would silently give another shape.
fn first_reversal(points: &[(f64, f64)]) -> Option<usize> {
    let mut direction = 0.0;
    for k in 1..points.len() {
        let step = points[k].0 - points[k - 1].0;
        if step == 0.0 {
            continue;
        }
        if direction == 0.0 {
            direction = step.signum();
        } else if step.signum() != direction {
            return Some(k);
        }
    }
    None
}

/// The profile's lateral extent when it is outside [`PROFILE_WIDTH_RANGE_M`] (an empty
/// profile passes: `from_points` names that).
fn check_width(points: &[(f64, f64)]) -> std::result::Result<(), f64> {
    if points.is_empty() {
        return Ok(());
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
    let width = hi - lo;
    let (min, max) = PROFILE_WIDTH_RANGE_M;
    if (min..=max).contains(&width) {
        Ok(())
    } else {
        Err(width)
    }
}

/// A length for a message: mm below 10 m, else metres in powers of ten.
fn format_length(m: f64) -> String {
    if m.abs() < 10.0 {
        format!("{:.3} mm", m * 1e3)
    } else {
        format!("{m:.3e} m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_and_errors() {
        let text = "y,z\n-30,5\n-20,2\n-10,0.5\n0,0\n10,-0.5\n20,-1\n";
        let p = Profile::from_csv_str("w", ProfileKind::Wheel, text).unwrap();
        assert_eq!(p.points().len(), 6);
        assert!((p.back_offset() - 0.03).abs() < 1e-12);
        assert!(Profile::from_csv_str("w", ProfileKind::Wheel, "1,2\nx,y\n").is_err());
        assert!(Profile::from_simpack_str("x", "header.begin\nheader.end\n").is_err());
    }
}
