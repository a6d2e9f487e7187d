//! 3D Timoshenko beam element (12 DOF).
//!
//! Two-node straight beam with axial extension, St-Venant torsion and bending in two planes with
//! shear deformation; stiffness and consistent mass (translational and rotary inertia) built
//! from the exact static Timoshenko interpolation (Przemieniecki, *Theory of Matrix Structural
//! Analysis*, McGraw-Hill 1968, ch. 5 (stiffness) and ch. 11 (mass); the same shape functions are
//! written out in Friedman & Kosmatka, *An improved two-node Timoshenko beam finite element*,
//! Computers & Structures 47 (1993) 473–481).
//!
//! DOF order: node 1 then node 2, each `[u_x, u_y, u_z, θ_x, θ_y, θ_z]` in global axes.
//!
//! Local axes (the rows of [`beam_local_axes`]):
//! - local x = (x₂ − x₁)/L, from node 1 to node 2;
//! - local z = the component of `up` normal to local x, normalised;
//! - local y = z × x (right-handed).
//!
//! So a rail along global x with `up` = global z has local axes equal to the global ones.
//! `iy_m4` is the second moment about local y: it resists bending in the local x–z plane
//! (deflection w, rotation θ_y = −dw/dx) together with `shear_area_z_m2`. `iz_m4` is about
//! local z: bending in the local x–y plane (deflection v, θ_z = dv/dx) with `shear_area_y_m2`.
//! The shear centre is taken at the centroid (no bending–torsion coupling).

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::hex8::ElementError;
use super::material::Material;

/// 12 × 12 element matrix.
type Matrix12 = SMatrix<f64, 12, 12>;

/// Cross-section properties of a beam, in its local axes (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BeamSection {
    /// Area A (m²).
    pub area_m2: f64,
    /// Second moment of area about local y, I_y = ∫ z² dA (m⁴): bending in the x–z plane.
    pub iy_m4: f64,
    /// Second moment of area about local z, I_z = ∫ y² dA (m⁴): bending in the x–y plane.
    pub iz_m4: f64,
    /// St-Venant torsion constant J (m⁴); torsional stiffness G J.
    pub torsion_j_m4: f64,
    /// Effective shear area for shear force along local y, κ_y A (m²). `f64::INFINITY` makes
    /// the x–y plane shear-rigid (Euler–Bernoulli stiffness).
    pub shear_area_y_m2: f64,
    /// Effective shear area for shear force along local z, κ_z A (m²); may be infinite.
    pub shear_area_z_m2: f64,
}

impl BeamSection {
    /// Solid rectangle of width `width_y_m` (along local y) and height `height_z_m` (along
    /// local z): A = b h, I_y = b h³/12, I_z = h b³/12, shear areas κA with Cowper's coefficient
    /// κ = 10(1 + ν)/(12 + 11ν) (Cowper, *The shear coefficient in Timoshenko's beam theory*,
    /// J. Appl. Mech. 33 (1966) 335–340, Table 1), and the exact torsion constant of a
    /// rectangle with long side a and short side t (Timoshenko & Goodier, *Theory of
    /// Elasticity*, 3rd ed., §109):
    /// `J = a t³/3 · [1 − (192/π⁵)(t/a) Σ_{n odd} tanh(nπa/(2t))/n⁵]`.
    pub fn rectangle(width_y_m: f64, height_z_m: f64, poisson_ratio: f64) -> Self {
        let (b, h) = (width_y_m, height_z_m);
        let area = b * h;
        let kappa = 10.0 * (1.0 + poisson_ratio) / (12.0 + 11.0 * poisson_ratio);
        let (a, t) = if b >= h { (b, h) } else { (h, b) };
        let series: f64 = (0..50)
            .map(|k| {
                let n = (2 * k + 1) as f64;
                (n * std::f64::consts::PI * a / (2.0 * t)).tanh() / n.powi(5)
            })
            .sum();
        let j =
            a * t.powi(3) / 3.0 * (1.0 - 192.0 / std::f64::consts::PI.powi(5) * (t / a) * series);
        BeamSection {
            area_m2: area,
            iy_m4: b * h.powi(3) / 12.0,
            iz_m4: h * b.powi(3) / 12.0,
            torsion_j_m4: j,
            shear_area_y_m2: kappa * area,
            shear_area_z_m2: kappa * area,
        }
    }

    /// Solid circle of radius r: A = πr², I_y = I_z = πr⁴/4, J = πr⁴/2, shear areas κA with
    /// Cowper's κ = 6(1 + ν)/(7 + 6ν) (Cowper 1966, Table 1).
    pub fn circle(radius_m: f64, poisson_ratio: f64) -> Self {
        let pi = std::f64::consts::PI;
        let area = pi * radius_m.powi(2);
        let i = pi * radius_m.powi(4) / 4.0;
        let kappa = 6.0 * (1.0 + poisson_ratio) / (7.0 + 6.0 * poisson_ratio);
        BeamSection {
            area_m2: area,
            iy_m4: i,
            iz_m4: i,
            torsion_j_m4: 2.0 * i,
            shear_area_y_m2: kappa * area,
            shear_area_z_m2: kappa * area,
        }
    }

    /// Checks that A, I_y, I_z and J are finite and > 0, and the shear areas are > 0 (finite,
    /// or +∞ for a shear-rigid plane).
    ///
    /// Errors: [`crate::Error::OutOfRange`] naming the first bad property.
    pub fn validate(&self) -> crate::Result<()> {
        let finite = [
            ("area_m2", self.area_m2),
            ("iy_m4", self.iy_m4),
            ("iz_m4", self.iz_m4),
            ("torsion_j_m4", self.torsion_j_m4),
        ];
        for (name, v) in finite {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::Error::OutOfRange {
                    parameter: format!("beam section {name}"),
                    requirement: "finite and > 0".into(),
                    value: v,
                });
            }
        }
        for (name, v) in [
            ("shear_area_y_m2", self.shear_area_y_m2),
            ("shear_area_z_m2", self.shear_area_z_m2),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(crate::Error::OutOfRange {
                    parameter: format!("beam section {name}"),
                    requirement: "> 0 (or +inf for no shear deformation)".into(),
                    value: v,
                });
            }
        }
        Ok(())
    }
}

/// Rotation from global to local axes: the rows are local x, y, z in global components (see the
/// module documentation for the convention), and the length L.
///
/// Errors: zero or non-finite length; `up` zero or parallel to the axis (its normal component
/// below 1e-9 |up|).
pub fn beam_local_axes(
    x1: [f64; 3],
    x2: [f64; 3],
    up: [f64; 3],
) -> Result<(Matrix3<f64>, f64), ElementError> {
    let axis = Vector3::from(x2) - Vector3::from(x1);
    let length = axis.norm();
    if !(length.is_finite() && length > 0.0) {
        return Err(ElementError(format!(
            "beam from {x1:?} to {x2:?} has zero or non-finite length {length}"
        )));
    }
    let ex = axis / length;
    let up = Vector3::from(up);
    let normal = up - ex * up.dot(&ex);
    if !(up.iter().all(|v| v.is_finite()) && normal.norm() > 1e-9 * up.norm()) {
        return Err(ElementError(format!(
            "beam from {x1:?} to {x2:?}: the up vector {:?} is zero or parallel to the axis",
            [up.x, up.y, up.z]
        )));
    }
    let ez = normal.normalize();
    let ey = ez.cross(&ex);
    Ok((
        Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()]),
        length,
    ))
}

/// One bending plane in the order `[v₁, θ₁, v₂, θ₂]` with θ = dv/dx: stiffness and mass of the
/// Timoshenko element with shear parameter `Φ = 12 EI/(κGA L²)` (Przemieniecki 1968, ch. 5,
/// beam element with shear deformation, and ch. 11; Φ → 0 gives the Hermite element).
///
/// Stiffness: `EI/((1+Φ)L³) · [[12, 6L, −12, 6L], [6L, (4+Φ)L², −6L, (2−Φ)L²],
/// [−12, −6L, 12, −6L], [6L, (2−Φ)L², −6L, (4+Φ)L²]]`.
///
/// Translational mass `ρAL/(1+Φ)² · m` and rotary mass `ρI/((1+Φ)² L) · r`, with
/// m₁₁ = m₃₃ = 13/35 + 7Φ/10 + Φ²/3, m₂₂ = m₄₄ = (1/105 + Φ/60 + Φ²/120)L²,
/// m₁₂ = −m₃₄ = (11/210 + 11Φ/120 + Φ²/24)L, m₁₃ = 9/70 + 3Φ/10 + Φ²/6,
/// m₁₄ = −m₂₃ = −(13/420 + 3Φ/40 + Φ²/24)L, m₂₄ = −(1/140 + Φ/60 + Φ²/120)L²;
/// r₁₁ = r₃₃ = −r₁₃ = 6/5, r₁₂ = r₁₄ = −r₂₃ = −r₃₄ = (1/10 − Φ/2)L,
/// r₂₂ = r₄₄ = (2/15 + Φ/6 + Φ²/3)L², r₂₄ = (−1/30 − Φ/6 + Φ²/6)L².
/// These are `∫ρA N_vᵀN_v dx` and `∫ρI N_θᵀN_θ dx` for the exact static shape functions (checked
/// against quadrature in the unit tests).
fn bending_plane(
    ei: f64,
    phi: f64,
    length: f64,
    rho_a: f64,
    rho_i: f64,
) -> (SMatrix<f64, 4, 4>, SMatrix<f64, 4, 4>) {
    let (l, p) = (length, phi);
    let kc = ei / ((1.0 + p) * l.powi(3));
    let k = SMatrix::<f64, 4, 4>::from_row_slice(&[
        12.0,
        6.0 * l,
        -12.0,
        6.0 * l, //
        6.0 * l,
        (4.0 + p) * l * l,
        -6.0 * l,
        (2.0 - p) * l * l, //
        -12.0,
        -6.0 * l,
        12.0,
        -6.0 * l, //
        6.0 * l,
        (2.0 - p) * l * l,
        -6.0 * l,
        (4.0 + p) * l * l, //
    ]) * kc;
    let (p2, l2) = (p * p, l * l);
    let m11 = 13.0 / 35.0 + 7.0 * p / 10.0 + p2 / 3.0;
    let m12 = (11.0 / 210.0 + 11.0 * p / 120.0 + p2 / 24.0) * l;
    let m13 = 9.0 / 70.0 + 3.0 * p / 10.0 + p2 / 6.0;
    let m14 = -(13.0 / 420.0 + 3.0 * p / 40.0 + p2 / 24.0) * l;
    let m22 = (1.0 / 105.0 + p / 60.0 + p2 / 120.0) * l2;
    let m24 = -(1.0 / 140.0 + p / 60.0 + p2 / 120.0) * l2;
    let translational = SMatrix::<f64, 4, 4>::from_row_slice(&[
        m11, m12, m13, m14, //
        m12, m22, -m14, m24, //
        m13, -m14, m11, -m12, //
        m14, m24, -m12, m22, //
    ]) * (rho_a * l / (1.0 + p).powi(2));
    let r12 = (0.1 - p / 2.0) * l;
    let r22 = (2.0 / 15.0 + p / 6.0 + p2 / 3.0) * l2;
    let r24 = (-1.0 / 30.0 - p / 6.0 + p2 / 6.0) * l2;
    let rotary = SMatrix::<f64, 4, 4>::from_row_slice(&[
        1.2, r12, -1.2, r12, //
        r12, r22, -r12, r24, //
        -1.2, -r12, 1.2, -r12, //
        r12, r24, -r12, r22, //
    ]) * (rho_i / ((1.0 + p).powi(2) * l));
    (k, translational + rotary)
}

/// Adds a 2 × 2 `block` (rows and columns: node 1, node 2) on local DOF `dof` of both nodes.
fn add_two_node(target: &mut Matrix12, dof: usize, block: [[f64; 2]; 2]) {
    for (r, row) in block.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            target[(dof + 6 * r, dof + 6 * c)] += v;
        }
    }
}

/// Stiffness and consistent mass matrices of a 3D Timoshenko beam from `x1` to `x2`, in global
/// axes (DOF order and local axes in the module documentation).
///
/// In local axes:
/// - axial: `EA/L [[1, −1], [−1, 1]]`, mass `ρAL/6 [[2, 1], [1, 2]]`;
/// - torsion: `GJ/L [[1, −1], [−1, 1]]`, mass `ρI_p L/6 [[2, 1], [1, 2]]`: linear interpolation
///   of the twist with the section's polar moment about the centroid I_p = I_y + I_z (rotary
///   inertia of the rigid section; warping inertia neglected);
/// - bending in x–y: `bending_plane(EI_z, Φ_y = 12EI_z/(G A_sy L²))` on `[v₁, θz₁, v₂, θz₂]`;
/// - bending in x–z: the same with I_y, `Φ_z = 12EI_y/(G A_sz L²)` on `[w₁, θy₁, w₂, θy₂]`, the
///   signs of the rotation rows and columns flipped because θ_y = −dw/dx.
///
/// Then `K = Tᵀ K_local T`, `M = Tᵀ M_local T` with `T = diag(R, R, R, R)`, R from
/// [`beam_local_axes`] (the usual congruent transformation of element axes, Przemieniecki
/// 1968, ch. 6).
///
/// Errors: zero length, `up` parallel to the axis, invalid section or material.
pub fn timoshenko_beam_matrices(
    x1: [f64; 3],
    x2: [f64; 3],
    up: [f64; 3],
    section: &BeamSection,
    material: &Material,
) -> Result<(Matrix12, Matrix12), ElementError> {
    section
        .validate()
        .map_err(|e| ElementError(e.to_string()))?;
    material
        .validate()
        .map_err(|e| ElementError(format!("beam material: {e}")))?;
    let (rot, l) = beam_local_axes(x1, x2, up)?;
    let e = material.youngs_modulus_pa;
    let g = material.shear_modulus_pa();
    let rho = material.density_kg_m3;
    let s = section;

    let mut k = Matrix12::zeros();
    let mut m = Matrix12::zeros();
    let bar = |c: f64| [[c, -c], [-c, c]];
    let consistent = |c: f64| [[2.0 * c, c], [c, 2.0 * c]];
    add_two_node(&mut k, 0, bar(e * s.area_m2 / l));
    add_two_node(&mut m, 0, consistent(rho * s.area_m2 * l / 6.0));
    add_two_node(&mut k, 3, bar(g * s.torsion_j_m4 / l));
    add_two_node(&mut m, 3, consistent(rho * (s.iy_m4 + s.iz_m4) * l / 6.0));

    let planes = [
        // x–y plane: v, θz; I_z, shear area y; θz = +dv/dx.
        (
            s.iz_m4,
            s.shear_area_y_m2,
            [1, 5, 7, 11],
            [1.0, 1.0, 1.0, 1.0],
        ),
        // x–z plane: w, θy; I_y, shear area z; θy = −dw/dx.
        (
            s.iy_m4,
            s.shear_area_z_m2,
            [2, 4, 8, 10],
            [1.0, -1.0, 1.0, -1.0],
        ),
    ];
    for (i, shear_area, dofs, sign) in planes {
        let phi = 12.0 * e * i / (g * shear_area * l * l);
        let (kb, mb) = bending_plane(e * i, phi, l, rho * s.area_m2, rho * i);
        for a in 0..4 {
            for b in 0..4 {
                k[(dofs[a], dofs[b])] += sign[a] * sign[b] * kb[(a, b)];
                m[(dofs[a], dofs[b])] += sign[a] * sign[b] * mb[(a, b)];
            }
        }
    }

    let mut t = Matrix12::zeros();
    for block in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * block, 3 * block)
            .copy_from(&rot);
    }
    let kg = t.transpose() * k * t;
    let mg = t.transpose() * m * t;
    Ok(((kg + kg.transpose()) * 0.5, (mg + mg.transpose()) * 0.5))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact static Timoshenko shape functions for `[v₁, θ₁, v₂, θ₂]` at s = x/L (Friedman &
    /// Kosmatka 1993): deflection N_v and rotation N_θ.
    fn shape(s: f64, l: f64, p: f64) -> ([f64; 4], [f64; 4]) {
        let d = 1.0 + p;
        let nv = [
            (1.0 - 3.0 * s * s + 2.0 * s.powi(3) + p * (1.0 - s)) / d,
            l * (s - 2.0 * s * s + s.powi(3) + p / 2.0 * (s - s * s)) / d,
            (3.0 * s * s - 2.0 * s.powi(3) + p * s) / d,
            l * (-s * s + s.powi(3) + p / 2.0 * (s * s - s)) / d,
        ];
        let nt = [
            6.0 * (s * s - s) / (l * d),
            (1.0 - 4.0 * s + 3.0 * s * s + p * (1.0 - s)) / d,
            -6.0 * (s * s - s) / (l * d),
            (3.0 * s * s - 2.0 * s + p * s) / d,
        ];
        (nv, nt)
    }

    #[test]
    fn closed_form_mass_equals_integrated_shape_functions() {
        let (l, p, rho_a, rho_i) = (0.7, 0.37, 3.0, 0.2);
        // 4-point Gauss–Legendre on [0, 1]: exact for the degree-6 integrands.
        let gp = [
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        ];
        let mut m = SMatrix::<f64, 4, 4>::zeros();
        for (x, w) in gp {
            for s in [0.5 * (1.0 - x), 0.5 * (1.0 + x)] {
                let (nv, nt) = shape(s, l, p);
                for a in 0..4 {
                    for b in 0..4 {
                        m[(a, b)] += 0.5 * w * l * (rho_a * nv[a] * nv[b] + rho_i * nt[a] * nt[b]);
                    }
                }
            }
        }
        let (_, closed) = bending_plane(1.0, p, l, rho_a, rho_i);
        assert!((m - closed).amax() < 1e-14 * m.amax(), "{m}\n{closed}");
    }

    #[test]
    fn one_element_cantilever_tip_deflection_is_exact() {
        let mat = Material::PAPER_STEEL;
        let sec = BeamSection::rectangle(0.05, 0.12, mat.poisson_ratio);
        let l = 0.4;
        let (k, _) =
            timoshenko_beam_matrices([0.0; 3], [l, 0.0, 0.0], [0.0, 0.0, 1.0], &sec, &mat).unwrap();
        let kff = k.fixed_view::<6, 6>(6, 6).into_owned();
        let (e, g, p) = (mat.youngs_modulus_pa, mat.shear_modulus_pa(), 1000.0);
        let mut f = nalgebra::SVector::<f64, 6>::zeros();
        f[1] = p;
        f[2] = p;
        let u = kff.lu().solve(&f).unwrap();
        let v = p * l.powi(3) / (3.0 * e * sec.iz_m4) + p * l / (g * sec.shear_area_y_m2);
        let w = p * l.powi(3) / (3.0 * e * sec.iy_m4) + p * l / (g * sec.shear_area_z_m2);
        assert!((u[1] / v - 1.0).abs() < 1e-12);
        assert!((u[2] / w - 1.0).abs() < 1e-12);
        assert!((u[5] / (p * l * l / (2.0 * e * sec.iz_m4)) - 1.0).abs() < 1e-12);
        assert!((u[4] / (-p * l * l / (2.0 * e * sec.iy_m4)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn square_torsion_constant_is_0_1406_a4() {
        let s = BeamSection::rectangle(2.0, 2.0, 0.3);
        assert!(
            (s.torsion_j_m4 / 16.0 - 0.140_577).abs() < 1e-5,
            "{}",
            s.torsion_j_m4 / 16.0
        );
        let thin = BeamSection::rectangle(1.0, 0.01, 0.3);
        assert!((thin.torsion_j_m4 / (1e-6 / 3.0) - (1.0 - 0.630_2 * 0.01)).abs() < 1e-4);
    }
}
