//! Vehicle and curve descriptions for quasi-static curving, readable from TOML.
//!
//! The default is an A-type metro car with 840 mm wheels (LM) on CHN60 rails; parameters and
//! their provenance are listed in `docs/vehicle.md`. Masses are loaded masses; stiffnesses are
//! per axle box (primary) and per air spring (secondary).

use crate::creep::CreepLaw;
use crate::error::{non_negative, positive, Result, VehicleError};
use crate::geometry::GeometryConfig;
use serde::{Deserialize, Serialize};

/// Standard gravity (m/s²).
pub const GRAVITY: f64 = 9.81;

/// A railway vehicle: car body, two bogies, four wheelsets, primary and secondary suspension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Vehicle {
    /// Car body mass, loaded (kg).
    pub car_body_mass_kg: f64,
    /// Car body centre of gravity above the rail top (m).
    pub car_body_cg_height_m: f64,
    /// Bogie frame mass with the equipment it carries (kg).
    pub bogie_mass_kg: f64,
    /// Bogie frame centre of gravity above the rail top (m).
    pub bogie_cg_height_m: f64,
    /// Wheelset mass (kg); its centre is on the axle.
    pub wheelset_mass_kg: f64,
    /// Half the distance between the bogie centres (m).
    pub bogie_semi_spacing_m: f64,
    /// Half the bogie wheelbase (m).
    pub semi_wheelbase_m: f64,
    /// Half the lateral distance between the primary springs (axle boxes) (m).
    pub primary_semi_span_m: f64,
    /// Primary longitudinal stiffness per axle box (N/m).
    pub primary_kx_n_per_m: f64,
    /// Primary lateral stiffness per axle box (N/m).
    pub primary_ky_n_per_m: f64,
    /// Primary vertical stiffness per axle box (N/m).
    pub primary_kz_n_per_m: f64,
    /// Half the lateral distance between the air springs (m).
    pub secondary_semi_span_m: f64,
    /// Height of the secondary suspension above the rail top (m).
    pub secondary_height_m: f64,
    /// Secondary longitudinal stiffness per air spring (N/m).
    pub secondary_kx_n_per_m: f64,
    /// Secondary lateral stiffness per air spring (N/m).
    pub secondary_ky_n_per_m: f64,
    /// Secondary vertical stiffness per air spring (N/m).
    pub secondary_kz_n_per_m: f64,
    /// Extra secondary yaw stiffness per bogie, e.g. from yaw dampers' series stiffness
    /// (N·m/rad); 0 for none.
    pub secondary_yaw_n_m_per_rad: f64,
    /// Anti-roll bar stiffness per bogie (N·m/rad).
    pub anti_roll_n_m_per_rad: f64,
    /// Wheel/rail contact data.
    pub contact: ContactData,
}

/// Wheel/rail contact data of a vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ContactData {
    /// Wheel profile: `LM` or a `.prw`/`.csv` file.
    pub wheel_profile: String,
    /// Rail profile: `CHN60` or a `.prr`/`.csv` file.
    pub rail_profile: String,
    /// Wheel and rail placement (gauge is replaced by the curve's gauge).
    pub geometry: GeometryConfig,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Young's modulus of wheel and rail steel (Pa).
    pub young_pa: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Creep-force law.
    pub creep_law: CreepLaw,
    /// Include spin creepage in the creep forces.
    pub spin: bool,
}

impl Default for ContactData {
    fn default() -> Self {
        Self {
            wheel_profile: "LM".into(),
            rail_profile: "CHN60".into(),
            geometry: GeometryConfig::paper(),
            mu: 0.4,
            young_pa: 1.9e11,
            poisson: 0.3,
            creep_law: CreepLaw::ShenHedrickElkins,
            spin: true,
        }
    }
}

impl Default for Vehicle {
    /// A-type metro car, loaded to a static axle-box load of about 80 kN (docs/vehicle.md).
    fn default() -> Self {
        Self {
            car_body_mass_kg: 57_200.0,
            car_body_cg_height_m: 1.75,
            bogie_mass_kg: 3_800.0,
            bogie_cg_height_m: 0.60,
            wheelset_mass_kg: 1_900.0,
            bogie_semi_spacing_m: 7.85,
            semi_wheelbase_m: 1.25,
            primary_semi_span_m: 1.0,
            primary_kx_n_per_m: 12.0e6,
            primary_ky_n_per_m: 5.0e6,
            primary_kz_n_per_m: 1.2e6,
            secondary_semi_span_m: 0.95,
            secondary_height_m: 0.90,
            secondary_kx_n_per_m: 0.18e6,
            secondary_ky_n_per_m: 0.18e6,
            secondary_kz_n_per_m: 0.25e6,
            secondary_yaw_n_m_per_rad: 0.0,
            anti_roll_n_m_per_rad: 1.5e6,
            contact: ContactData::default(),
        }
    }
}

/// Largest FASTSIM grid dimension a vehicle may ask for (cells along each axis).
pub const FASTSIM_GRID_MAX: usize = 200;

impl Vehicle {
    /// Reads a vehicle from TOML text; missing keys take the default A-type values.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let v: Vehicle = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|span| text[..span.start].matches('\n').count() + 1);
            VehicleError::VehicleFile(match line {
                Some(line) => format!("line {line}: {}", e.message().trim()),
                None => e.message().trim().to_string(),
            })
        })?;
        v.validate()?;
        Ok(v)
    }

    /// Reads a vehicle TOML file.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| VehicleError::VehicleFile(format!("{}: {e}", path.display())))?;
        Self::from_toml_str(&text).map_err(|e| match e {
            VehicleError::VehicleFile(reason) => {
                VehicleError::VehicleFile(format!("{}: {reason}", path.display()))
            }
            other => other,
        })
    }

    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<()> {
        for (n, v) in [
            ("car_body_mass_kg", self.car_body_mass_kg),
            ("car_body_cg_height_m", self.car_body_cg_height_m),
            ("bogie_mass_kg", self.bogie_mass_kg),
            ("bogie_cg_height_m", self.bogie_cg_height_m),
            ("wheelset_mass_kg", self.wheelset_mass_kg),
            ("bogie_semi_spacing_m", self.bogie_semi_spacing_m),
            ("semi_wheelbase_m", self.semi_wheelbase_m),
            ("primary_semi_span_m", self.primary_semi_span_m),
            ("primary_kx_n_per_m", self.primary_kx_n_per_m),
            ("primary_ky_n_per_m", self.primary_ky_n_per_m),
            ("primary_kz_n_per_m", self.primary_kz_n_per_m),
            ("secondary_semi_span_m", self.secondary_semi_span_m),
            ("secondary_height_m", self.secondary_height_m),
            ("secondary_kx_n_per_m", self.secondary_kx_n_per_m),
            ("secondary_ky_n_per_m", self.secondary_ky_n_per_m),
            ("secondary_kz_n_per_m", self.secondary_kz_n_per_m),
            ("contact.mu", self.contact.mu),
            ("contact.young_pa", self.contact.young_pa),
        ] {
            positive(n, v)?;
        }
        non_negative("secondary_yaw_n_m_per_rad", self.secondary_yaw_n_m_per_rad)?;
        non_negative("anti_roll_n_m_per_rad", self.anti_roll_n_m_per_rad)?;
        if !(0.0..0.5).contains(&self.contact.poisson) {
            return Err(VehicleError::Parameter {
                name: "contact.poisson".into(),
                value: self.contact.poisson,
                reason: "must lie in [0, 0.5)".into(),
            });
        }
        if let CreepLaw::Fastsim { nx, ny } = self.contact.creep_law {
            // Each creep-force evaluation sweeps the nx × ny grid, and the curving evaluates
            // thousands of them: a grid of 10⁵ × 10⁵ would run for days.
            let largest = FASTSIM_GRID_MAX;
            if !(2..=largest).contains(&nx) || !(2..=largest).contains(&ny) {
                return Err(VehicleError::Parameter {
                    name: "contact.creep_law.fastsim".into(),
                    value: nx.max(ny) as f64,
                    reason: format!(
                        "the FASTSIM grid (nx {nx} × ny {ny}) must have 2–{largest} cells each way"
                    ),
                });
            }
        }
        if self.semi_wheelbase_m >= self.bogie_semi_spacing_m {
            return Err(VehicleError::Parameter {
                name: "semi_wheelbase_m".into(),
                value: self.semi_wheelbase_m,
                reason: "bogies would overlap (must be below bogie_semi_spacing_m)".into(),
            });
        }
        self.contact.geometry.validate()
    }

    /// Shear modulus G = E / (2(1 + ν)) of the contact steel (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.contact.young_pa / (2.0 * (1.0 + self.contact.poisson))
    }
}

/// A constant curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Radius (m), > 0; the curve turns toward −y (y points to the outer, high rail).
    pub radius_m: f64,
    /// Vehicle speed (m/s).
    pub speed_mps: f64,
    /// Cant (superelevation) of the high rail (m).
    pub cant_m: f64,
    /// Lateral distance over which the cant is measured (m), 1.5 m for standard gauge.
    pub cant_base_m: f64,
    /// Track gauge on the curve, including any widening (m).
    pub gauge_m: f64,
}

impl Curve {
    /// The paper's curve: R 300 m, 70 km/h, 100 mm cant, gauge 1440 mm.
    pub fn paper() -> Self {
        Self {
            radius_m: 300.0,
            speed_mps: 70.0 / 3.6,
            cant_m: 0.100,
            cant_base_m: 1.5,
            gauge_m: 1.440,
        }
    }

    /// A curve of radius `radius_m` (m), cant `cant_mm` (mm) and speed `speed_kmh` (km/h), the
    /// units of the command line and of route files, with the paper's cant base and gauge.
    pub fn from_radius_cant_speed(radius_m: f64, cant_mm: f64, speed_kmh: f64) -> Self {
        Self {
            radius_m,
            speed_mps: speed_kmh / 3.6,
            cant_m: cant_mm * 1e-3,
            ..Self::paper()
        }
    }

    /// Checks R > 0, v ≥ 0, |cant| ≤ 200 mm, gauge in range.
    pub fn validate(&self) -> Result<()> {
        positive("radius_m", self.radius_m)?;
        non_negative("speed_mps", self.speed_mps)?;
        positive("cant_base_m", self.cant_base_m)?;
        positive("gauge_m", self.gauge_m)?;
        if !(self.cant_m.is_finite() && self.cant_m.abs() <= 0.2) {
            return Err(VehicleError::Parameter {
                name: "cant_m".into(),
                value: self.cant_m,
                reason: "|cant| must not exceed 200 mm".into(),
            });
        }
        if self.speed_mps > 150.0 {
            return Err(VehicleError::Parameter {
                name: "speed_mps".into(),
                value: self.speed_mps,
                reason: "above 150 m/s".into(),
            });
        }
        Ok(())
    }

    /// Cant angle θ (rad): sin θ = h / base.
    pub fn cant_angle(&self) -> f64 {
        (self.cant_m / self.cant_base_m).asin()
    }

    /// Speed at which the cant balances the centripetal acceleration: v² = g R tan θ.
    pub fn equilibrium_speed(&self) -> f64 {
        (GRAVITY * self.radius_m * self.cant_angle().tan())
            .max(0.0)
            .sqrt()
    }

    /// Quasi-static forces per unit mass in the track plane: (lateral toward the high rail,
    /// normal into the track), a cos θ − g sin θ and g cos θ + a sin θ with a = v²/R.
    pub fn specific_forces(&self) -> (f64, f64) {
        let th = self.cant_angle();
        let a = self.speed_mps * self.speed_mps / self.radius_m;
        (
            a * th.cos() - GRAVITY * th.sin(),
            GRAVITY * th.cos() + a * th.sin(),
        )
    }
}
