//! The flexible wheelset: a solid mesh of revolution (two wheels and the axle, 8-node
//! hexahedra, conforming at the wheel seats).
//!
//! Track axes (docs/contracts.md §3): x along the track, y lateral (positive toward the high rail; the
//! axle lies along y), z up. The wheelset centre (axle centre) is the `origin` passed to
//! [`build_wheelset`], normally (x₀, 0, R₀) with R₀ the rolling radius, so that the tape
//! circles touch the plane z = 0. The wheel at y > 0 is the high wheel, at y < 0 the low wheel,
//! mirror images of each other; each wheel's flange back face lies at |y| = back-to-back / 2.
//!
//! - [`section`]: the half cross-section as drawings give it (rim with the tread contour of
//!   the contact's wheel profile, the web's centre line with its thickness, hub);
//! - [`web`]: the web's interpolated centre line and faces;
//! - [`section_mesh`]: the section's mapped quadrilateral mesh;
//! - [`drawing`]: reading a wheel from a configuration (name, file or table) and writing it;
//! - [`outline`], [`outline_wheel`]: a wheel given by its closed outline (CSV), meshed
//!   directly, and the [`WheelSection`] it gives;
//! - [`catalog`]: the built-in wheels (`paper`, the default; `generic`; `ep2792502`);
//! - [`mesh`]: revolution into hexahedra, the axle with an O-grid core.
//!
//! Components are three groups, "high wheel", "low wheel" and "axle"; the wheel-seat nodes
//! (shared) belong to the wheels. Dimensions and sources: `docs/wheelset.md`.

pub mod catalog;
pub mod drawing;
pub mod mesh;
pub mod outline;
pub mod outline_wheel;
pub mod quad_mesh;
pub mod section;
pub mod section_mesh;
pub mod tread;
pub mod web;

pub use catalog::{builtin_wheel, builtin_wheel_names};
pub use drawing::resolve_wheel;
pub use mesh::{AxleMesh, WheelMesh};
pub use section::{pappus_volume, TreadContour, WheelSection};
pub use section_mesh::SectionMesh;
pub use web::{WebCurve, WebPoint};

use crate::fe::hex8::HexFormulation;
use crate::fe::model::MassKind;
use crate::fe::{Material, Model, ModelError};

/// Group names of the wheelset's components.
pub const HIGH_WHEEL_GROUP: &str = "high wheel";
/// Group of the low (y < 0) wheel.
pub const LOW_WHEEL_GROUP: &str = "low wheel";
/// Group of the axle.
pub const AXLE_GROUP: &str = "axle";

/// Which wheel of the wheelset: the workspace's one side type, from the vehicle crate.
pub use corrugation_vehicle::side::Side;

/// The component group of a wheel (for the model's groups and the messages that name a wheel).
pub trait WheelGroup {
    /// [`HIGH_WHEEL_GROUP`] or [`LOW_WHEEL_GROUP`].
    fn group_name(self) -> &'static str;
}

/// A side as the stability report's JSON has always written it, `"High"` or `"Low"` (the
/// vehicle's reports write `"high"`, `"low"`).
pub fn serialize_side_title_case<S: serde::Serializer>(
    side: &Side,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(match side {
        Side::High => "High",
        Side::Low => "Low",
    })
}

impl WheelGroup for Side {
    fn group_name(self) -> &'static str {
        match self {
            Side::High => HIGH_WHEEL_GROUP,
            Side::Low => LOW_WHEEL_GROUP,
        }
    }
}

/// The axle (m): diameters and lengths of a solid axle for 130 mm journals.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AxleGeometry {
    /// Body diameter between the wheel seats (m): 0.175.
    pub body_diameter_m: f64,
    /// Dust-guard collar diameter between the hub and the journal (m): 0.165.
    pub collar_diameter_m: f64,
    /// Collar length from the hub's outer face to the journal (m): 0.030.
    pub collar_length_m: f64,
    /// Journal diameter (m): 0.130.
    pub journal_diameter_m: f64,
    /// Journal length to the axle end (m): 0.180.
    pub journal_length_m: f64,
    /// Length of each linear transition between diameters (m): 0.010.
    pub transition_m: f64,
}

impl Default for AxleGeometry {
    fn default() -> Self {
        AxleGeometry {
            body_diameter_m: 0.175,
            collar_diameter_m: 0.165,
            collar_length_m: 0.030,
            journal_diameter_m: 0.130,
            journal_length_m: 0.180,
            transition_m: 0.010,
        }
    }
}

/// The wheelset and its mesh sizes. `Default` is the paper's wheelset (840 mm `paper` wheels
/// with the LM tread, back-to-back 1353 mm, the paper's steel, C3D8I-like hexahedra).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WheelsetSpec {
    /// Wheel half section (the same for both wheels, mirrored): in a configuration a built-in
    /// name, a `.toml` file or a table ([`drawing`]).
    pub wheel: WheelSection,
    /// Axle; its wheel seat is the wheel's bore.
    pub axle: AxleGeometry,
    /// Distance between the flange back faces (m): 1.353.
    pub back_to_back_m: f64,
    /// Material: [`Material::PAPER_STEEL`].
    pub material: Material,
    /// Hexahedron formulation: incompatible modes.
    pub formulation: HexFormulation,
    /// Mass matrix kind: consistent.
    pub mass: MassKind,
    /// Segments around the circumference (multiple of 4, ≥ 8): 24, the fast setting of the
    /// analysis; 40 with 15 mm elements puts the clamped wheel's n = 2 axial mode within
    /// 1.2 % of a converged mesh (tests/wheelset_modes.rs).
    pub n_theta: usize,
    /// In-plane element size of the wheel section (m): 0.03.
    pub element_size_m: f64,
    /// Axial element length of the axle outside the seats (m): 0.06.
    pub axle_element_length_m: f64,
}

impl Default for WheelsetSpec {
    fn default() -> Self {
        WheelsetSpec {
            wheel: WheelSection::default(),
            axle: AxleGeometry::default(),
            back_to_back_m: 1.353,
            material: Material::PAPER_STEEL,
            formulation: HexFormulation::IncompatibleModes,
            mass: MassKind::Consistent,
            n_theta: 24,
            element_size_m: 0.03,
            axle_element_length_m: 0.06,
        }
    }
}

impl WheelsetSpec {
    /// The axle radius profile (|y|, r) for y ≥ 0 (m), piecewise linear, increasing |y|:
    /// body to the seat (transition ending at the hub's inner face), the seat (bore radius)
    /// over the hub, transition to the collar, collar, transition to the journal, journal.
    pub fn axle_profile(&self) -> Result<Vec<(f64, f64)>, ModelError> {
        let ax = &self.axle;
        let (h0, h1) = self.wheel.hub_extent();
        let half = 0.5 * self.back_to_back_m;
        let (seat0, seat1) = (half + h0, half + h1);
        let t = ax.transition_m;
        let journal0 = seat1 + ax.collar_length_m;
        let p = vec![
            (0.0, 0.5 * ax.body_diameter_m),
            (seat0 - t, 0.5 * ax.body_diameter_m),
            (seat0, self.wheel.bore_radius_m),
            (seat1, self.wheel.bore_radius_m),
            (seat1 + t, 0.5 * ax.collar_diameter_m),
            (journal0 - t, 0.5 * ax.collar_diameter_m),
            (journal0, 0.5 * ax.journal_diameter_m),
            (journal0 + ax.journal_length_m, 0.5 * ax.journal_diameter_m),
        ];
        let increasing = p.windows(2).all(|w| w[1].0 > w[0].0 + 1e-6);
        let positive = p
            .iter()
            .all(|q| q.1 > 0.0 && q.0.is_finite() && q.1.is_finite());
        if increasing && positive && seat0 - t > 0.0 {
            Ok(p)
        } else {
            Err(ModelError(format!(
                "axle: inconsistent dimensions (stations must increase, radii be > 0): {p:?}"
            )))
        }
    }

    /// Volume of the axle (m³) from its profile: Σ frustums π Δy (r₁² + r₁r₂ + r₂²)/3, both
    /// halves.
    pub fn axle_volume_m3(&self) -> Result<f64, ModelError> {
        let p = self.axle_profile()?;
        Ok(2.0
            * p.windows(2)
                .map(|w| {
                    let ((y0, r0), (y1, r1)) = (w[0], w[1]);
                    std::f64::consts::PI * (y1 - y0) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0
                })
                .sum::<f64>())
    }

    /// Checks the segment count, the mesh sizes and the wheel and axle dimensions.
    pub fn validate(&self) -> Result<(), ModelError> {
        if self.n_theta < 8 || !self.n_theta.is_multiple_of(4) {
            return Err(ModelError(format!(
                "n_theta = {} must be a multiple of 4 and ≥ 8",
                self.n_theta
            )));
        }
        let sizes = [
            self.element_size_m,
            self.axle_element_length_m,
            self.back_to_back_m,
        ];
        if sizes.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(ModelError(format!(
                "element sizes and back-to-back must be > 0, got {sizes:?} m"
            )));
        }
        self.wheel.validate()?;
        self.axle_profile().map(|_| ())
    }
}

/// The wheelset as meshed into a model.
#[derive(Debug, Clone)]
pub struct WheelsetMesh {
    /// The high (y > 0) wheel.
    pub high: WheelMesh,
    /// The low (y < 0) wheel.
    pub low: WheelMesh,
    /// The axle.
    pub axle: AxleMesh,
    /// Total mass (kg), ρ·ΣV over all hexahedra.
    pub total_mass_kg: f64,
    /// Groups used, (name, model group index).
    pub groups: Vec<(String, usize)>,
    /// The axle centre (m).
    pub origin: [f64; 3],
}

impl WheelsetMesh {
    /// The wheel on `side`.
    pub fn wheel(&self, side: Side) -> &WheelMesh {
        match side {
            Side::High => &self.high,
            Side::Low => &self.low,
        }
    }

    /// The lowest point of the meshed tread of wheel `side` at global lateral position `y`
    /// (m): θ pointing down (−z), on the faceted tread contour (so it lies on an element
    /// face); y is clamped to the rim.
    pub fn tread_point(&self, side: Side, y: f64) -> [f64; 3] {
        self.wheel(side).tread_point(y - self.origin[1])
    }

    /// The hexahedron (model index) that holds the tread point of `side` at global lateral
    /// position `y`, and the point, for [`Model::point_in_hexahedron`].
    pub fn contact_element(&self, side: Side, y: f64) -> (usize, [f64; 3]) {
        self.wheel(side).contact_element(y - self.origin[1])
    }
}

/// Builds the wheelset of `spec` into `model` with its axle centre at `origin` (m): the two
/// wheels revolved from the section mesh, then the axle sharing the wheels' bore nodes.
pub fn build_wheelset(
    model: &mut Model,
    spec: &WheelsetSpec,
    origin: [f64; 3],
) -> Result<WheelsetMesh, ModelError> {
    spec.validate()?;
    let section = SectionMesh::new(&spec.wheel, spec.element_size_m)?;
    let groups: Vec<(String, usize)> = [HIGH_WHEEL_GROUP, LOW_WHEEL_GROUP, AXLE_GROUP]
        .iter()
        .map(|g| (g.to_string(), model.group(g)))
        .collect();
    let high = WheelMesh::build(
        model,
        spec,
        Side::High,
        section.clone(),
        origin,
        groups[0].1,
    )?;
    let low = WheelMesh::build(model, spec, Side::Low, section, origin, groups[1].1)?;
    let axle = AxleMesh::build(model, spec, &high, &low, origin, groups[2].1)?;
    Ok(WheelsetMesh {
        total_mass_kg: high.mass_kg + low.mass_kg + axle.mass_kg,
        high,
        low,
        axle,
        groups,
        origin,
    })
}

/// Builds one wheel alone (no axle) of `spec` on `side`, positioned as in the wheelset with
/// axle centre `origin`; for wheel-only modal studies (clamp [`WheelMesh::bore_nodes`]).
pub fn build_wheel(
    model: &mut Model,
    spec: &WheelsetSpec,
    side: Side,
    origin: [f64; 3],
) -> Result<WheelMesh, ModelError> {
    spec.validate()?;
    let section = SectionMesh::new(&spec.wheel, spec.element_size_m)?;
    let group = model.group(side.group_name());
    WheelMesh::build(model, spec, side, section, origin, group)
}
