//! Builds the track into a [`Model`]: two CHN60 rails (Timoshenko beams or extruded C3D8I
//! solids), rigid-body sleepers, fasteners at every rail seat and the sleeper supports.
//!
//! Geometry (track axes, docs/contracts.md §3: x along the track, y toward the high rail, z up; the
//! rail crowns at z = 0): each rail is inclined by β = atan(1/N) toward the track centre
//! about its foot centre, and placed so that its gauge point, 16 mm below the crown on the
//! gauge face, lies at y = ±gauge/2. Sleepers are rigid bodies (type III concrete: mass,
//! block inertia) under the rail feet, mid-span at the wheelset (x = 0). Fasteners join each
//! rail seat to its sleeper with KRV/CRV vertically and KRL/CRL laterally and longitudinally
//! (the paper gives no longitudinal value: the lateral one is used), spread evenly over the
//! rail-foot nodes of the seat on a solid rail. Sleeper supports KSV/CSV, KSL/CSL act at
//! `support_points_per_sleeper` points along the sleeper bottom. Rail ends are hinged: beam
//! ends have their translations and twist fixed; solid end sections have y and z fixed along
//! the web's centre line and x at one node of it, so they rotate freely in bending.

use crate::fe::beam::BeamSection;
use crate::fe::discrete::{PointMass, RotaryInertia, SpringDashpot};
use crate::fe::hex8::HexFormulation;
use crate::fe::model::{Beam, MassKind};
use crate::fe::point::AttachmentPoint;
use crate::fe::{Model, ModelError, NodeKind};
use crate::mesh::extrude::{graded_stations, ExtrudeSpec, ExtrudedMesh, SectionMesh};
use crate::track::chn60::{chn60_outline, chn60_patches, chn60_section_properties, HEIGHT_MM};
use crate::track::parameters::TrackParameters;
use crate::wheelset::Side;

/// Depth of the gauge point below the crown (m).
pub const GAUGE_POINT_DEPTH_M: f64 = 0.016;

/// How the rails are modelled.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum RailModel {
    /// 3D Timoshenko beams with the CHN60 section; contact and fasteners by rigid offsets.
    Beam,
    /// The CHN60 section extruded into 8-node hexahedra with incompatible modes.
    Solid,
}

/// Mesh sizes of the rails.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RailMesh {
    /// Element length along the rail at the wheelset (m).
    pub fine_length_m: f64,
    /// Largest element length along the rail, far from the wheelset (m).
    pub coarse_length_m: f64,
    /// Growth factor of the element length away from the wheelset.
    pub growth: f64,
    /// In-plane element size of the solid rail section (m).
    pub section_element_m: f64,
}

impl Default for RailMesh {
    fn default() -> Self {
        RailMesh {
            fine_length_m: 0.02,
            coarse_length_m: 0.3,
            growth: 1.2,
            section_element_m: 0.02,
        }
    }
}

/// One rail in the model.
#[derive(Debug, Clone)]
pub struct Rail {
    /// High (y > 0) or low rail.
    pub side: Side,
    /// +1 when the rail's field side is +y (the high rail), −1 for the low rail.
    pub field_sign: f64,
    /// Rotation of the section about +x (rad), turning the head toward the track centre.
    pub cant_rad: f64,
    /// Global (y, z) of the section origin (foot-bottom centre).
    pub origin_yz_m: [f64; 2],
    /// The rail's component group.
    pub group: usize,
    /// Stations along x (m).
    pub stations_x_m: Vec<f64>,
    /// The mesh.
    pub mesh: RailElements,
}

/// The elements of a rail.
#[derive(Debug, Clone)]
pub enum RailElements {
    /// Beam nodes at the stations, on the section centroid.
    Beam {
        /// Structural node per station.
        nodes: Vec<usize>,
        /// Centroid height above the foot bottom (m).
        centroid_height_m: f64,
    },
    /// The extruded solid.
    Solid(Box<ExtrudedMesh>),
}

/// A rigid-body sleeper.
#[derive(Debug, Clone, Copy)]
pub struct Sleeper {
    /// Position along the track (m).
    pub x_m: f64,
    /// Its structural node (centre of mass).
    pub node: usize,
}

/// The track in a model.
#[derive(Debug, Clone)]
pub struct Track {
    /// High rail (y > 0) and low rail.
    pub rails: [Rail; 2],
    /// Sleepers, by x.
    pub sleepers: Vec<Sleeper>,
    /// The sleepers' component group.
    pub sleeper_group: usize,
}

impl Track {
    /// The rail on `side`.
    pub fn rail(&self, side: Side) -> &Rail {
        match side {
            Side::High => &self.rails[0],
            Side::Low => &self.rails[1],
        }
    }
}

impl Rail {
    /// Global position of section point (y_s, z_s) (section axes: origin at the foot-bottom
    /// centre, y_s toward the field side, z_s up) at `x_m`.
    pub fn position(&self, section_point: [f64; 2], x_m: f64) -> [f64; 3] {
        let (s, c) = self.cant_rad.sin_cos();
        let (y, z) = (self.field_sign * section_point[0], section_point[1]);
        [
            x_m,
            self.origin_yz_m[0] + y * c - z * s,
            self.origin_yz_m[1] + y * s + z * c,
        ]
    }

    /// An attachment point at section point (y_s toward the field, z_s up) and station `x_m`
    /// (which must be a station), with the global position it represents. On a beam rail a
    /// rigid offset from the centroid node; on a solid rail a shape-function tie in the
    /// hexahedron that holds the point (moved onto the nearest element face if the point lies
    /// just outside the mesh; the distance moved is returned).
    pub fn attach(
        &self,
        model: &Model,
        section_point: [f64; 2],
        x_m: f64,
    ) -> Result<(AttachmentPoint, [f64; 3], f64), ModelError> {
        let k = self.station(x_m)?;
        let target = self.position(section_point, x_m);
        match &self.mesh {
            RailElements::Beam { nodes, .. } => {
                let base = model.positions()[nodes[k]];
                let offset = [0.0, target[1] - base[1], target[2] - base[2]];
                Ok((model.point_rigid_offset(nodes[k], offset)?, target, 0.0))
            }
            RailElements::Solid(mesh) => {
                let segment = if k + 1 < mesh.station_count() {
                    k
                } else {
                    k - 1
                };
                let candidates: Vec<usize> = (0..mesh.section.quads.len())
                    .map(|q| mesh.element(q, segment))
                    .collect();
                let (point, actual, moved) = model.point_near_hexahedra(&candidates, target)?;
                Ok((point, actual, moved))
            }
        }
    }

    /// Index of the station at `x_m` (within 1 µm).
    pub fn station(&self, x_m: f64) -> Result<usize, ModelError> {
        self.stations_x_m
            .iter()
            .position(|&s| (s - x_m).abs() < 1e-6)
            .ok_or_else(|| {
                ModelError(format!(
                    "x = {x_m} m is not a station of the {:?} rail",
                    self.side
                ))
            })
    }
}

/// Builds the track into `model`.
pub fn build_track(
    model: &mut Model,
    params: &TrackParameters,
    rail_model: RailModel,
    mesh: &RailMesh,
) -> crate::Result<Track> {
    params.validate()?;
    mesh.validate()?;
    let half = 0.5 * params.track_length_m;
    let sleeper_x = params.sleeper_positions_m();
    let stations = insert_stations(
        graded_stations(
            -half,
            half,
            0.0,
            mesh.fine_length_m,
            mesh.coarse_length_m,
            mesh.growth,
        ),
        &sleeper_x,
    );
    let section = match rail_model {
        RailModel::Solid => Some(SectionMesh::from_patches(&chn60_patches(
            mesh.section_element_m,
        ))?),
        RailModel::Beam => None,
    };
    let rails = [Side::High, Side::Low]
        .map(|side| build_rail(model, params, side, &stations, section.as_ref()));
    let [high, low] = rails;
    let rails = [high?, low?];
    let sleeper_group = model.group("sleepers");
    let mut sleepers = Vec::with_capacity(sleeper_x.len());
    for &x in &sleeper_x {
        sleepers.push(build_sleeper(model, params, &rails, x, sleeper_group)?);
    }
    Ok(Track {
        rails,
        sleepers,
        sleeper_group,
    })
}

impl RailMesh {
    /// Checks the element lengths, the growth and the section's element size.
    pub fn validate(&self) -> Result<(), ModelError> {
        let mesh = self;
        let ok = mesh.fine_length_m > 0.0
            && mesh.coarse_length_m >= mesh.fine_length_m
            && mesh.growth >= 1.0
            && mesh.growth.is_finite()
            && mesh.coarse_length_m.is_finite()
            && mesh.section_element_m > 0.0
            && mesh.section_element_m.is_finite();
        if ok {
            Ok(())
        } else {
            Err(ModelError(format!("rail mesh: need 0 < fine_length_m ≤ coarse_length_m, growth ≥ 1, section_element_m > 0, got {mesh:?}")))
        }
    }
}

/// Merges `required` positions into `stations`, dropping stations closer than a third of the
/// local spacing to a required one.
fn insert_stations(stations: Vec<f64>, required: &[f64]) -> Vec<f64> {
    let mut kept: Vec<f64> = Vec::with_capacity(stations.len() + required.len());
    for (i, &x) in stations.iter().enumerate() {
        let h = if i + 1 < stations.len() {
            stations[i + 1] - x
        } else {
            x - stations[i - 1]
        };
        let near_required = required
            .iter()
            .any(|&r| (r - x).abs() < h / 3.0 && (r - x).abs() > 1e-9);
        let is_end = i == 0 || i + 1 == stations.len();
        if is_end || !near_required {
            kept.push(x);
        }
    }
    kept.extend(required.iter().copied());
    kept.sort_by(f64::total_cmp);
    kept.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    kept
}

/// Lateral half-width of the CHN60 head at the gauge-point depth, from the outline (m).
fn head_half_width_at_gauge_point() -> f64 {
    let outline = chn60_outline();
    let z = HEIGHT_MM * 1e-3 - GAUGE_POINT_DEPTH_M;
    let mut best: f64 = 0.0;
    for i in 0..outline.len() {
        let (a, b) = (outline[i], outline[(i + 1) % outline.len()]);
        if (a[1] - z) * (b[1] - z) <= 0.0 && a[1] != b[1] {
            let y = a[0] + (z - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            best = best.max(y.abs());
        }
    }
    best
}

fn build_rail(
    model: &mut Model,
    params: &TrackParameters,
    side: Side,
    stations: &[f64],
    section: Option<&SectionMesh>,
) -> Result<Rail, ModelError> {
    let field_sign = side.sign();
    let cant = field_sign * params.rail_inclination_rad();
    let height = HEIGHT_MM * 1e-3;
    let (s, c) = cant.sin_cos();
    let gauge_point = [
        -head_half_width_at_gauge_point(),
        height - GAUGE_POINT_DEPTH_M,
    ];
    let rotated_gauge_y = field_sign * gauge_point[0] * c - gauge_point[1] * s;
    let origin = [
        field_sign * 0.5 * params.gauge_m - rotated_gauge_y,
        -height * c,
    ];
    let group = model.group(match side {
        Side::High => "high rail",
        Side::Low => "low rail",
    });
    let mut rail = Rail {
        side,
        field_sign,
        cant_rad: cant,
        origin_yz_m: origin,
        group,
        stations_x_m: stations.to_vec(),
        mesh: RailElements::Beam {
            nodes: Vec::new(),
            centroid_height_m: 0.0,
        },
    };
    match section {
        None => {
            let properties = chn60_section_properties();
            let centroid = [0.0, properties.centroid_z_m];
            let section: BeamSection = properties.to_beam_section();
            let nodes: Vec<usize> = stations
                .iter()
                .map(|&x| model.add_node(rail.position(centroid, x), NodeKind::Structural, group))
                .collect();
            let up = {
                let top = rail.position([0.0, 1.0], 0.0);
                let bottom = rail.position([0.0, 0.0], 0.0);
                [0.0, top[1] - bottom[1], top[2] - bottom[2]]
            };
            for pair in nodes.windows(2) {
                model.beams.push(Beam {
                    nodes: [pair[0], pair[1]],
                    up,
                    section,
                    material: params.rail_material,
                });
            }
            for &end in [nodes[0], nodes[nodes.len() - 1]].iter() {
                for component in [0, 1, 2, 3] {
                    model.fix(end, component)?;
                }
            }
            rail.mesh = RailElements::Beam {
                nodes,
                centroid_height_m: properties.centroid_z_m,
            };
        }
        Some(section) => {
            let spec = ExtrudeSpec {
                stations_x_m: stations.to_vec(),
                origin_yz_m: origin,
                cant_rad: cant,
                material: params.rail_material,
                formulation: HexFormulation::IncompatibleModes,
                mass: MassKind::Consistent,
            };
            let mesh = ExtrudedMesh::add_to(model, section, &spec, group)?;
            let web_line: Vec<usize> = (0..section.points.len())
                .filter(|&p| section.points[p][0].abs() < 1e-9)
                .collect();
            if web_line.is_empty() {
                return Err(ModelError(
                    "the rail section mesh has no nodes on its centre line for the hinged ends"
                        .into(),
                ));
            }
            let centroid_z = chn60_section_properties().centroid_z_m;
            let axial = *web_line
                .iter()
                .min_by(|&&a, &&b| {
                    (section.points[a][1] - centroid_z)
                        .abs()
                        .total_cmp(&(section.points[b][1] - centroid_z).abs())
                })
                .expect("non-empty");
            for k in [0, mesh.station_count() - 1] {
                for &p in &web_line {
                    model.fix(mesh.node(p, k), 1)?;
                    model.fix(mesh.node(p, k), 2)?;
                }
                model.fix(mesh.node(axial, k), 0)?;
            }
            rail.mesh = RailElements::Solid(Box::new(mesh));
        }
    }
    Ok(rail)
}

fn build_sleeper(
    model: &mut Model,
    params: &TrackParameters,
    rails: &[Rail; 2],
    x: f64,
    group: usize,
) -> Result<Sleeper, ModelError> {
    let foot_z = rails[0].position([0.0, 0.0], x)[2];
    let top_z = foot_z - params.pad_thickness_m;
    let centre_z = top_z - 0.5 * params.sleeper_height_m;
    let node = model.add_node([x, 0.0, centre_z], NodeKind::Structural, group);
    let (m, l, w, h) = (
        params.sleeper_mass_kg,
        params.sleeper_length_m,
        params.sleeper_width_m,
        params.sleeper_height_m,
    );
    let centre = model.point_at_node(node)?;
    model.point_masses.push(PointMass {
        point: centre,
        mass_kg: m,
    });
    model.rotary_inertias.push(RotaryInertia {
        node,
        inertia_kg_m2: [
            m * (l * l + h * h) / 12.0,
            m * (w * w + h * h) / 12.0,
            m * (l * l + w * w) / 12.0,
        ],
    });
    for rail in rails {
        let seats: Vec<(AttachmentPoint, [f64; 3], f64)> = match &rail.mesh {
            RailElements::Beam { .. } => vec![rail
                .attach(model, [0.0, 0.0], x)
                .map(|(p, pos, _)| (p, pos, 1.0))?],
            RailElements::Solid(mesh) => {
                let k = rail.station(x)?;
                let feet = mesh.foot_bottom_nodes(k);
                let share = 1.0 / feet.len().max(1) as f64;
                let mut seats = Vec::with_capacity(feet.len());
                for n in feet {
                    let position = model.positions()[n];
                    seats.push((model.point_at_node(n)?, position, share));
                }
                seats
            }
        };
        for (foot, position, share) in seats {
            let seat = model.point_rigid_offset(node, [0.0, position[1], top_z - centre_z])?;
            let springs = [
                ([0.0, 0.0, 1.0], params.krv_n_per_m, params.crv_n_s_per_m),
                ([0.0, 1.0, 0.0], params.krl_n_per_m, params.crl_n_s_per_m),
                ([1.0, 0.0, 0.0], params.krl_n_per_m, params.crl_n_s_per_m),
            ];
            for (direction, k, c) in springs {
                model.springs.push(SpringDashpot {
                    a: foot.clone(),
                    b: Some(seat.clone()),
                    direction,
                    stiffness_n_per_m: k * share,
                    damping_n_s_per_m: c * share,
                });
            }
        }
    }
    let points = params.support_points_per_sleeper;
    let share = 1.0 / points as f64;
    for j in 0..points {
        let y = -0.5 * l + (j as f64 + 0.5) * l / points as f64;
        let bottom = model.point_rigid_offset(node, [0.0, y, -0.5 * h])?;
        let supports = [
            ([0.0, 0.0, 1.0], params.ksv_n_per_m, params.csv_n_s_per_m),
            ([0.0, 1.0, 0.0], params.ksl_n_per_m, params.csl_n_s_per_m),
            ([1.0, 0.0, 0.0], params.ksl_n_per_m, params.csl_n_s_per_m),
        ];
        for (direction, k, c) in supports {
            model.springs.push(SpringDashpot {
                a: bottom.clone(),
                b: None,
                direction,
                stiffness_n_per_m: k * share,
                damping_n_s_per_m: c * share,
            });
        }
    }
    Ok(Sleeper { x_m: x, node })
}
