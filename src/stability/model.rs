//! Builds the wheelset–track model of one operating point: track, flexible wheelset, and the
//! two linearised contacts (normal Hertz spring and the unsymmetric friction coupling).

use super::config::StabilityConfig;
use super::contact::{contact_geometry, ContactGeometry, WheelContact};
use super::operating_point::{
    equilibrium_normal_forces, ContactLever, NormalForce, OperatingPoint,
};
use super::placement::ContactPlacement;
use crate::error::ResultExt;
use crate::fe::discrete::{FrictionCoupling, SpringDashpot};
use crate::fe::point::AttachmentPoint;
use crate::fe::Model;
use crate::track::chn60::HEIGHT_MM;
use crate::track::{build_track, Track};
use crate::wheelset::{build_wheelset, Side, WheelGroup, WheelsetMesh};
use crate::Error;

/// Where the normal forces came from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalForceSource {
    /// Given in the operating point.
    Given,
    /// From the wheelset's equilibrium under the suspension forces; the lateral force left
    /// unbalanced (N) is recorded.
    Equilibrium {
        /// Lateral force residual (N).
        lateral_residual_n: f64,
    },
}

/// The assembled-ready model of one operating point.
#[derive(Debug, Clone)]
pub struct StabilityModel {
    /// The finite-element model.
    pub model: Model,
    /// The track in it.
    pub track: Track,
    /// The wheelset in it.
    pub wheelset: WheelsetMesh,
    /// High and low contacts.
    pub contacts: [WheelContact; 2],
    /// Origin of the normal forces.
    pub normal_force_source: NormalForceSource,
    /// The operating point the model was built for (its contacts resolved into `contacts`).
    pub operating_point: OperatingPoint,
    /// Global lateral position y (m) of each wheel's contact point ([`ContactState`]).
    pub wheel_y_m: [f64; 2],
    /// Lateral and vertical gap (m) between the wheel and rail contact points as meshed (the
    /// wheelset sits centred; the contact spring joins the two points).
    pub contact_point_gaps_m: [[f64; 2]; 2],
    /// The profiles of the contacts and where a contact angle puts a contact on them.
    pub placement: ContactPlacement,
    /// Indices in `model.springs` of the high and low contact springs (the only springs that
    /// join the wheelset to the track).
    pub contact_springs: [usize; 2],
    /// Each contact's location on the mesh: the nodes its wheel and rail points are tied to
    /// (sorted). A contact that moves within them (a new contact angle) keeps its residual
    /// modes exact, since those cover unit loads at all their DOFs.
    pub contact_nodes: [Vec<usize>; 2],
}

/// The two contacts of an operating point on a built track: their geometry, normal forces
/// (from the operating point, or the wheelset's equilibrium under the suspension forces with
/// the point's friction coefficient μ) and the lateral positions of the wheel contact points.
#[derive(Debug, Clone, Copy)]
pub struct ContactState {
    /// High and low contacts.
    pub contacts: [WheelContact; 2],
    /// Origin of the normal forces.
    pub normal_force_source: NormalForceSource,
    /// Global lateral position y (m) of each wheel's contact point (mesh at the nominal
    /// height).
    pub wheel_y_m: [f64; 2],
}

/// The contacts of `op` under `config` on `track`, for a wheelset of `wheelset_mass_kg`: each
/// wheel's contact at its given place on the wheel profile or, without one, where `placement`
/// puts the two contact angles (one lateral displacement of the wheelset). The geometry comes
/// first (it does not depend on N); the normal forces are the given ones or those of the
/// equilibrium on that geometry. This part of the build needs no mesh, so a prepared
/// analysis repeats it for a new operating point.
pub fn contact_state(
    config: &StabilityConfig,
    placement: &ContactPlacement,
    op: &OperatingPoint,
    track: &Track,
    wheelset_mass_kg: f64,
) -> crate::Result<ContactState> {
    op.validate()?;
    let positions = match (op.high.wheel_position_m, op.low.wheel_position_m) {
        (Some(high), Some(low)) => [high, low],
        (high, low) => {
            let placed = placement.place([op.high.contact_angle_rad, op.low.contact_angle_rad])?;
            [high.unwrap_or(placed[0]), low.unwrap_or(placed[1])]
        }
    };
    let beta = config.track.rail_inclination_rad();
    let radius = config.wheelset.wheel.rolling_radius_m;
    let material = config.wheelset.material;
    let geometry = [Side::High, Side::Low].map(|side| {
        let j = usize::from(side == Side::Low);
        contact_geometry(side, op.wheel(side), positions[j], placement, radius, beta)
    });
    let [high, low] = geometry;
    let geometry = [high?, low?];
    let wheel_y_m = geometry.map(|c| {
        c.side.sign()
            * (0.5 * config.wheelset.back_to_back_m
                + placement.wheel.back_offset()
                + c.wheel_offset_m)
    });
    let (n, normal_force_source) = match (op.high.normal_force, op.low.normal_force) {
        (NormalForce::Given(high), NormalForce::Given(low)) => {
            ([high, low], NormalForceSource::Given)
        }
        _ => {
            let rail_z = geometry.map(|c| track.rail(c.side).position(rail_point_of(&c), 0.0)[2]);
            // The lever arms of the equilibrium use the contact geometry's axle height.
            let axle_z = (0..2)
                .map(|j| rail_z[j] + geometry[j].rolling_radius_m)
                .sum::<f64>()
                / 2.0;
            let lever = |j: usize| ContactLever {
                position_m: [wheel_y_m[j], rail_z[j] - axle_z],
                normal: geometry[j].normal,
                creep_direction: geometry[j].creep_direction,
                saturation: geometry[j].wheel.saturation,
            };
            let (n_high, n_low, residual) = equilibrium_normal_forces(
                [lever(0), lever(1)],
                op.mu,
                &config.suspension,
                wheelset_mass_kg,
            )?;
            (
                [n_high, n_low],
                NormalForceSource::Equilibrium {
                    lateral_residual_n: residual,
                },
            )
        }
    };
    Ok(ContactState {
        contacts: [
            geometry[0].with_normal_force(n[0], &material)?,
            geometry[1].with_normal_force(n[1], &material)?,
        ],
        normal_force_source,
        wheel_y_m,
    })
}

/// Where one contact acts on the mesh.
#[derive(Debug, Clone)]
pub struct ContactPoints {
    /// The point on the wheel tread (tied to its hexahedron).
    pub wheel: AttachmentPoint,
    /// The point on the rail head (a rigid offset from a beam node, or tied to a hexahedron).
    pub rail: AttachmentPoint,
    /// Lateral and vertical gap (m) from the rail point to the meshed wheel point.
    pub gap_m: [f64; 2],
}

/// Attachment weights at or below this do not tie a point to a node (shape functions of the
/// far nodes of an element evaluate to rounding on its faces).
const NEGLIGIBLE_WEIGHT: f64 = 1e-9;

impl ContactPoints {
    /// The nodes the two points are tied to, sorted: the contact's location on the mesh.
    pub fn nodes(&self, model: &Model) -> Vec<usize> {
        let layout = model.layout_ref();
        let mut nodes: Vec<usize> = [&self.wheel, &self.rail]
            .iter()
            .flat_map(|p| p.components.iter().flatten())
            .filter(|(_, w)| w.abs() > NEGLIGIBLE_WEIGHT)
            .map(|&(dof, _)| layout.node_and_component(dof).0)
            .collect();
        nodes.sort_unstable();
        nodes.dedup();
        nodes
    }
}

/// The mesh points of `contact` (wheel point at lateral position `wheel_y_m`) in `model`.
pub fn contact_points(
    model: &Model,
    track: &Track,
    wheelset: &WheelsetMesh,
    contact: &WheelContact,
    wheel_y_m: f64,
) -> crate::Result<ContactPoints> {
    let (rail, rail_at, _) = track
        .rail(contact.side)
        .attach(model, rail_point(contact), 0.0)?;
    let (element, tread) = wheelset.contact_element(contact.side, wheel_y_m);
    let wheel = model.point_in_hexahedron(element, tread)?;
    let gap_m = [tread[1] - rail_at[1], tread[2] - rail_at[2]];
    check_gap(contact, gap_m)?;
    Ok(ContactPoints { wheel, rail, gap_m })
}

/// Largest lateral and vertical gap (m) between the meshed wheel and rail contact points that
/// a wheelset which fits its track leaves: the mesh sits at the nominal height and centred,
/// so the vertical gap is the rolling-radius change of the contact (a few mm on the tread,
/// ≈ 15 mm at the flange root), the lateral one the wheelset's displacement (≤ 10 mm before
/// flange contact).
const GAP_LIMITS_M: [f64; 2] = [0.025, 0.040];

/// Refuses a contact whose wheel and rail points are too far apart to be joined by a contact
/// spring: the gauge and the wheelset do not fit (e.g. `gauge_m = 100`), an
/// [`Error::InvalidInput`].
fn check_gap(contact: &WheelContact, gap_m: [f64; 2]) -> crate::Result<()> {
    let fits = gap_m
        .iter()
        .zip(GAP_LIMITS_M)
        .all(|(g, limit)| g.abs() <= limit);
    if fits {
        return Ok(());
    }
    Err(Error::InvalidInput(format!(
        "the {}'s contact point is {:.1} mm laterally and {:.1} mm vertically from the \
         rail's (at most {:.0} and {:.0} mm): the track's gauge_m and the wheelset \
         (back_to_back_m, the wheel profile, rolling_radius_m) do not fit together",
        contact.side.group_name(),
        1e3 * gap_m[0],
        1e3 * gap_m[1],
        1e3 * GAP_LIMITS_M[0],
        1e3 * GAP_LIMITS_M[1]
    )))
}

/// The contact's point on the rail section (y_s toward the field, z_s up; m).
fn rail_point(c: &WheelContact) -> [f64; 2] {
    [c.rail_offset_m, HEIGHT_MM * 1e-3 - c.rail_depth_m]
}

/// [`rail_point`] of a contact's geometry.
fn rail_point_of(c: &ContactGeometry) -> [f64; 2] {
    [c.rail_offset_m, HEIGHT_MM * 1e-3 - c.rail_depth_m]
}

/// Builds the model of `op` under `config`.
pub fn build_stability_model(
    config: &StabilityConfig,
    op: &OperatingPoint,
) -> crate::Result<StabilityModel> {
    config.validate()?;
    op.validate()?;
    let mut model = Model::new();
    let track = build_track(
        &mut model,
        &config.track,
        config.fidelity,
        &config.rail_mesh,
    )?;
    // The mesh sits at the nominal height (rail tops + nominal rolling radius), whatever the
    // contact angles: the wheelset's matrices are then bit-identical across operating points,
    // so its component modes come from the cache. The contact springs join the tread and
    // rail points across the few-mm vertical gap this leaves (recorded below).
    let rail_top_z = [Side::High, Side::Low]
        .iter()
        .map(|&side| track.rail(side).position([0.0, HEIGHT_MM * 1e-3], 0.0)[2])
        .sum::<f64>()
        / 2.0;
    let mesh_axle_z = rail_top_z + config.wheelset.wheel.rolling_radius_m;
    // One contact geometry: the mesh's tread is the wheel profile the contacts sit on.
    let placement = ContactPlacement::new(config)?;
    let mut wheelset_spec = config.wheelset.clone();
    wheelset_spec.wheel = wheelset_spec
        .wheel
        .with_wheel_profile(&placement.wheel)
        .with_context(|| format!("wheel_profile {}", placement.wheel.name()))?;
    let wheelset = build_wheelset(&mut model, &wheelset_spec, [0.0, 0.0, mesh_axle_z])?;
    let ContactState {
        contacts,
        normal_force_source: source,
        wheel_y_m: wheel_y,
    } = contact_state(config, &placement, op, &track, wheelset.total_mass_kg)?;
    let mut gaps = [[0.0; 2]; 2];
    let mut contact_springs = [0; 2];
    let mut contact_nodes = [Vec::new(), Vec::new()];
    for (j, contact) in contacts.iter().enumerate() {
        let points = contact_points(&model, &track, &wheelset, contact, wheel_y[j])?;
        gaps[j] = points.gap_m;
        contact_nodes[j] = points.nodes(&model);
        let k_n = contact.normal_stiffness_n_per_m;
        contact_springs[j] = model.springs.len();
        model.springs.push(SpringDashpot {
            a: points.wheel.clone(),
            b: Some(points.rail.clone()),
            direction: contact.normal,
            stiffness_n_per_m: k_n,
            damping_n_s_per_m: 0.0,
        });
        model.friction_couplings.push(FrictionCoupling {
            force_a: points.wheel.clone(),
            force_b: Some(points.rail.clone()),
            tangent: contact.creep_direction,
            normal_a: points.wheel,
            normal_b: Some(points.rail),
            normal: contact.normal,
            coefficient_n_per_m: contact.input.wheel.saturation * op.mu * k_n,
        });
    }
    Ok(StabilityModel {
        model,
        track,
        wheelset,
        contacts,
        normal_force_source: source,
        operating_point: *op,
        wheel_y_m: wheel_y,
        contact_point_gaps_m: gaps,
        placement,
        contact_springs,
        contact_nodes,
    })
}
