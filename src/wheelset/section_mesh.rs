//! The structured quadrilateral mesh of a [`WheelSection`]: rim, web and hub as three mapped
//! patches sharing node rows, so the mesh is conforming.
//!
//! - Rim: vertical columns at axial positions over [0, W], rows from the rim's inner face
//!   R_ri up to the tread contour r_o(a).
//! - Hub: vertical columns over [h0, h1], rows from the bore to the hub's outer face R_ho.
//! - Web: column i at the fraction `f_i = i/n − ½` of the thickness, row j at the centre-line
//!   radius `r = r_h(f) + (r_r(f) − r_h(f)) j/m` between the radii `r_h(f)`, `r_r(f)` whose
//!   face points at fraction f lie on R_ho and on R_ri; node = `P(r, f)`, the point at
//!   distance f·t(r) along the centre line's normal ([`super::web`]). Its first and last rows
//!   are the hub's top and the rim's bottom row (the rim's and hub's columns under the web are
//!   placed at those rows' axial positions).
//!
//! Every quad's four corner Jacobians (2-D, in (a, r)) are checked positive, which makes the
//! revolved hexahedra's positive too (r > 0).

use super::outline_wheel::OUTLINE_ELEMENT_SIZE_FACTOR;
pub use super::quad_mesh::{quad_corner_jacobians, SectionMesh};
use super::section::WheelSection;
use crate::fe::ModelError;

/// Number of divisions of a length at element size h: max(min, ⌈len/h⌉).
fn divisions(len: f64, h: f64, min: usize) -> usize {
    ((len / h - 1e-9).ceil() as usize).max(min)
}

/// Axial node positions: the zone [x0, web[0]] in `d0` divisions, the web's own positions,
/// then the zone [web[last], x1] in `d1` divisions.
fn columns(x0: f64, web: &[f64], x1: f64, d0: usize, d1: usize) -> Vec<f64> {
    let (w0, w1) = (web[0], web[web.len() - 1]);
    let mut out: Vec<f64> = (0..d0)
        .map(|i| x0 + (w0 - x0) * i as f64 / d0 as f64)
        .collect();
    out.extend_from_slice(web);
    out.extend((1..=d1).map(|i| w1 + (x1 - w1) * i as f64 / d1 as f64));
    out
}

impl SectionMesh {
    /// Meshes `section` with in-plane element size `h` (m): rim, web and hub as mapped patches
    /// (at least two elements through the rim, web and hub thicknesses); the web's end rows
    /// are the rim's and the hub's, so the mesh is conforming. Errors if the section is
    /// invalid or a quad would fold (a web curved more sharply than its half thickness).
    /// An outline wheel ([`WheelSection::outline`]) is meshed by [`super::outline::WheelOutline::mesh`] with
    /// its tread contour at element size [`OUTLINE_ELEMENT_SIZE_FACTOR`] · h.
    pub fn new(section: &WheelSection, h: f64) -> Result<SectionMesh, ModelError> {
        section.validate()?;
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError(format!("element size {h} m must be > 0")));
        }
        if let Some(outline) = &section.outline {
            return outline.mesh(
                &section.tread,
                section.tape_offset_m,
                OUTLINE_ELEMENT_SIZE_FACTOR * h,
            );
        }
        let curve = section.web_curve()?;
        let w = section.rim_width_m;
        let (rb, rh, ri) = (
            section.bore_radius_m,
            section.hub_outer_radius_m,
            section.rim_inner_radius_m,
        );
        let (h0, h1) = section.hub_extent();
        let t_max = section
            .web
            .iter()
            .map(|p| p.thickness_m)
            .fold(0.0, f64::max);
        let n_web = divisions(t_max, h, 2);
        let fractions: Vec<f64> = (0..=n_web).map(|i| i as f64 / n_web as f64 - 0.5).collect();
        // Centre-line radii whose face points lie on the hub's and the rim's face.
        let r_hub: Vec<f64> = fractions
            .iter()
            .map(|&f| curve.centre_radius_for(rh, f))
            .collect();
        let r_rim: Vec<f64> = fractions
            .iter()
            .map(|&f| curve.centre_radius_for(ri, f))
            .collect();
        let web_hub_a: Vec<f64> = (0..=n_web)
            .map(|i| curve.offset_point(r_hub[i], fractions[i])[0])
            .collect();
        let web_rim_a: Vec<f64> = (0..=n_web)
            .map(|i| curve.offset_point(r_rim[i], fractions[i])[0])
            .collect();
        let mut mesh = SectionMesh {
            nodes: Vec::new(),
            quads: Vec::new(),
            tread_nodes: Vec::new(),
            tread_quads: Vec::new(),
            bore_nodes: Vec::new(),
        };
        // Rim grid: columns over [0, a1], the web's rim row, [a2, W]; rows to the contour.
        let (a1, a2) = (web_rim_a[0], web_rim_a[n_web]);
        let rim_d0 = divisions(a1, h, 1);
        let rim_a = columns(0.0, &web_rim_a, w, rim_d0, divisions(w - a2, h, 1));
        let rim_rows = divisions(section.rolling_radius_m - ri, h, 2);
        let rim = mesh.grid(&rim_a, rim_rows, |a, t| {
            [a, ri + (section.outer_radius(a) - ri) * t]
        });
        mesh.tread_nodes = rim.iter().map(|col| col[rim_rows]).collect();
        // Hub grid: columns over [h0, b1], the web's hub row, [b2, h1]; rows bore → R_ho.
        let (b1, b2) = (web_hub_a[0], web_hub_a[n_web]);
        let hub_d0 = divisions(b1 - h0, h, 1);
        let hub_a = columns(h0, &web_hub_a, h1, hub_d0, divisions(h1 - b2, h, 1));
        let hub_rows = divisions(rh - rb, h, 2);
        let hub = mesh.grid(&hub_a, hub_rows, |a, t| [a, rb + (rh - rb) * t]);
        mesh.bore_nodes = hub.iter().map(|col| col[0]).collect();
        // Web: rows along the centre line (its length by 200 chords), end rows shared.
        let web_len: f64 = (0..200)
            .map(|k| {
                let r = |k: usize| rh + (ri - rh) * k as f64 / 200.0;
                let (p, q) = (
                    curve.offset_point(r(k), 0.0),
                    curve.offset_point(r(k + 1), 0.0),
                );
                ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt()
            })
            .sum();
        let web_rows = divisions(web_len, h, 1);
        let mut web: Vec<Vec<usize>> = Vec::with_capacity(n_web + 1);
        for (i, &f) in fractions.iter().enumerate() {
            let mut col = vec![hub[hub_d0 + i][hub_rows]];
            for j in 1..web_rows {
                let v = j as f64 / web_rows as f64;
                let r = r_hub[i] + (r_rim[i] - r_hub[i]) * v;
                mesh.nodes.push(curve.offset_point(r, f));
                col.push(mesh.nodes.len() - 1);
            }
            col.push(rim[rim_d0 + i][0]);
            web.push(col);
        }
        mesh.quads_of(&hub);
        let first_web_quad = mesh.quads.len();
        mesh.quads_of(&web);
        let first_rim_quad = mesh.quads.len();
        mesh.quads_of(&rim);
        mesh.tread_quads = (0..rim_a.len() - 1)
            .map(|i| first_rim_quad + i * rim_rows + rim_rows - 1)
            .collect();
        mesh.check_orientation(section, first_web_quad..first_rim_quad)?;
        Ok(mesh)
    }

    /// Errors unless every corner Jacobian of every quad is positive.
    fn check_orientation(
        &self,
        section: &WheelSection,
        web: std::ops::Range<usize>,
    ) -> Result<(), ModelError> {
        for (q, quad) in self.quads.iter().enumerate() {
            let corners = quad.map(|n| self.nodes[n]);
            if quad_corner_jacobians(corners).iter().all(|&j| j > 0.0) {
                continue;
            }
            let part = if web.contains(&q) {
                "web"
            } else {
                "rim or hub"
            };
            return Err(ModelError(format!(
                "wheel `{}`: the section mesh folds in the {part} (quad at a = {:.1} mm, \
                 r = {:.1} mm): {}",
                section.name,
                corners[0][0] * 1e3,
                corners[0][1] * 1e3,
                if part == "web" {
                    "the web centre line bends more sharply than its half thickness, or runs \
                     too flat (near axial) for radial rows"
                } else {
                    "an element size too coarse for the section's features"
                }
            )));
        }
        Ok(())
    }

    /// Adds a grid of nodes: columns at `a_values`, `rows` divisions each, node (a, t) placed
    /// by `place(a, t)` with t = j/rows. Returns node ids [column][row].
    fn grid(
        &mut self,
        a_values: &[f64],
        rows: usize,
        place: impl Fn(f64, f64) -> [f64; 2],
    ) -> Vec<Vec<usize>> {
        a_values
            .iter()
            .map(|&a| {
                (0..=rows)
                    .map(|j| {
                        self.nodes.push(place(a, j as f64 / rows as f64));
                        self.nodes.len() - 1
                    })
                    .collect()
            })
            .collect()
    }

    /// Quads of a grid [column][row]: (i, j), (i+1, j), (i+1, j+1), (i, j+1), column-major.
    fn quads_of(&mut self, grid: &[Vec<usize>]) {
        for i in 0..grid.len() - 1 {
            for j in 0..grid[i].len() - 1 {
                self.quads.push([
                    grid[i][j],
                    grid[i + 1][j],
                    grid[i + 1][j + 1],
                    grid[i][j + 1],
                ]);
            }
        }
    }
}
