//! Track parameters: the paper's values as defaults (FACTS.md; Cui, Chen et al.), every one
//! overridable from the TOML configuration.

use serde::{Deserialize, Serialize};

use crate::fe::Material;
use crate::Error;

/// The track below the wheelset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackParameters {
    /// Length of each rail (m); the wheelset sits at its middle, x = 0. Default 12 m: the
    /// paper models 60 m, which multiplies the real modes to extract about fivefold; the
    /// unstable modes live at the wheelset, and an earlier study found 12 m and 18 m of rail
    /// to give nearly the same ones (docs/paper-comparison.md has the length study).
    pub track_length_m: f64,
    /// Sleeper spacing (m).
    pub sleeper_spacing_m: f64,
    /// Track gauge between the gauge points, 16 mm below the crown (m).
    pub gauge_m: f64,
    /// Rail inclination N of 1:N (40 in the paper); 0 for upright rails. TOML key
    /// `rail_inclination`; [`TrackParameters::rail_inclination_rad`] is the angle.
    #[serde(rename = "rail_inclination")]
    pub rail_inclination_one_in_n: f64,
    /// Fastener vertical stiffness per rail seat, KRV (N/m).
    #[serde(rename = "KRV")]
    pub krv_n_per_m: f64,
    /// Fastener lateral stiffness per rail seat, KRL (N/m); also used longitudinally.
    #[serde(rename = "KRL")]
    pub krl_n_per_m: f64,
    /// Fastener vertical damping per rail seat, CRV (N·s/m).
    #[serde(rename = "CRV")]
    pub crv_n_s_per_m: f64,
    /// Fastener lateral damping per rail seat, CRL (N·s/m); also used longitudinally.
    #[serde(rename = "CRL")]
    pub crl_n_s_per_m: f64,
    /// Sleeper support vertical stiffness per sleeper, KSV (N/m).
    #[serde(rename = "KSV")]
    pub ksv_n_per_m: f64,
    /// Sleeper support lateral stiffness per sleeper, KSL (N/m); also used longitudinally.
    #[serde(rename = "KSL")]
    pub ksl_n_per_m: f64,
    /// Sleeper support vertical damping per sleeper, CSV (N·s/m).
    #[serde(rename = "CSV")]
    pub csv_n_s_per_m: f64,
    /// Sleeper support lateral damping per sleeper, CSL (N·s/m).
    #[serde(rename = "CSL")]
    pub csl_n_s_per_m: f64,
    /// Rail steel.
    pub rail_material: Material,
    /// Sleeper: type III concrete sleeper (TB/T 2190): length 2.6 m.
    pub sleeper_length_m: f64,
    /// Sleeper mean width (m).
    pub sleeper_width_m: f64,
    /// Sleeper height under the rail seat (m).
    pub sleeper_height_m: f64,
    /// Sleeper mass (kg).
    pub sleeper_mass_kg: f64,
    /// Rail-pad thickness between rail foot and sleeper top (m).
    pub pad_thickness_m: f64,
    /// Support points per sleeper over which KSV, KSL, CSV, CSL are spread evenly.
    pub support_points_per_sleeper: usize,
}

impl Default for TrackParameters {
    fn default() -> Self {
        TrackParameters {
            track_length_m: 12.0,
            sleeper_spacing_m: 0.6,
            gauge_m: 1.440,
            rail_inclination_one_in_n: 40.0,
            krv_n_per_m: 7.8e7,
            krl_n_per_m: 2.947e7,
            crv_n_s_per_m: 5.0e4,
            crl_n_s_per_m: 5.2e4,
            ksv_n_per_m: 8.9e7,
            ksl_n_per_m: 5.0e7,
            csv_n_s_per_m: 8.98e4,
            csl_n_s_per_m: 4.0e4,
            rail_material: Material::PAPER_STEEL,
            sleeper_length_m: 2.6,
            sleeper_width_m: 0.28,
            sleeper_height_m: 0.20,
            sleeper_mass_kg: 340.0,
            pad_thickness_m: 0.01,
            support_points_per_sleeper: 5,
        }
    }
}

/// The angle β = atan(1/N) (rad) of a rail inclination 1:N, 0 for N = 0 (upright rails): the
/// one conversion of the workspace (the track's `rail_inclination`, `geometry
/// --rail-inclination`), toward the vehicle's `GeometryConfig::rail_inclination_rad`.
pub fn rail_inclination_rad(one_in_n: f64) -> f64 {
    if one_in_n == 0.0 {
        0.0
    } else {
        (1.0 / one_in_n).atan()
    }
}

impl TrackParameters {
    /// Rail inclination angle β = atan(1/N) (rad) of the inclination 1:N, 0 for N = 0: the one
    /// place where N becomes the angle (the vehicle's `rail_inclination_rad`).
    pub fn rail_inclination_rad(&self) -> f64 {
        rail_inclination_rad(self.rail_inclination_one_in_n)
    }

    /// Sleeper positions x (m): spaced evenly, symmetric about x = 0, each half a spacing
    /// from its neighbours' mid-span, so the wheelset at x = 0 sits mid-span as in the paper.
    pub fn sleeper_positions_m(&self) -> Vec<f64> {
        let half = 0.5 * self.track_length_m;
        let mut positions = Vec::new();
        let mut x = 0.5 * self.sleeper_spacing_m;
        while x < half - 0.25 * self.sleeper_spacing_m {
            positions.push(x);
            positions.push(-x);
            x += self.sleeper_spacing_m;
        }
        positions.sort_by(f64::total_cmp);
        positions
    }

    /// Checks every value, naming the first bad one.
    ///
    /// Errors: [`Error::OutOfRange`] for a stiffness, damping or dimension that is not finite
    /// and positive (non-negative); [`Error::InvalidInput`] for the inclination, the support
    /// points, a track too short for its sleepers or a bad rail material.
    pub fn validate(&self) -> crate::Result<()> {
        let positive = [
            ("track_length_m", self.track_length_m),
            ("sleeper_spacing_m", self.sleeper_spacing_m),
            ("gauge_m", self.gauge_m),
            ("KRV", self.krv_n_per_m),
            ("KRL", self.krl_n_per_m),
            ("KSV", self.ksv_n_per_m),
            ("KSL", self.ksl_n_per_m),
            ("sleeper_length_m", self.sleeper_length_m),
            ("sleeper_width_m", self.sleeper_width_m),
            ("sleeper_height_m", self.sleeper_height_m),
            ("sleeper_mass_kg", self.sleeper_mass_kg),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::OutOfRange {
                    parameter: format!("track parameter {name}"),
                    requirement: "finite and > 0".into(),
                    value,
                });
            }
        }
        let non_negative = [
            ("CRV", self.crv_n_s_per_m),
            ("CRL", self.crl_n_s_per_m),
            ("CSV", self.csv_n_s_per_m),
            ("CSL", self.csl_n_s_per_m),
            ("pad_thickness_m", self.pad_thickness_m),
            ("rail_inclination", self.rail_inclination_one_in_n),
        ];
        for (name, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::OutOfRange {
                    parameter: format!("track parameter {name}"),
                    requirement: "finite and ≥ 0".into(),
                    value,
                });
            }
        }
        if self.rail_inclination_one_in_n != 0.0 && self.rail_inclination_one_in_n < 1.0 {
            return Err(Error::InvalidInput(format!(
                "rail_inclination is N of 1:N (≥ 1, or 0), got {}",
                self.rail_inclination_one_in_n
            )));
        }
        if self.support_points_per_sleeper == 0 {
            return Err(Error::InvalidInput(
                "support_points_per_sleeper must be ≥ 1".into(),
            ));
        }
        if self.sleeper_spacing_m > 0.5 * self.track_length_m {
            return Err(Error::InvalidInput(
                "the track must be longer than two sleeper spacings".into(),
            ));
        }
        self.rail_material.validate()
    }
}
