//! Linear isotropic elastic material.

use nalgebra::SMatrix;

use crate::Error;

/// Linear isotropic elastic material, SI units. In a configuration, missing keys keep the
/// paper's steel and unknown keys are errors, like every other table.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν (–).
    pub poisson_ratio: f64,
    /// Mass density ρ (kg/m³).
    pub density_kg_m3: f64,
}

impl Default for Material {
    fn default() -> Self {
        Material::PAPER_STEEL
    }
}

impl Material {
    /// The steel of the source paper (Cui, Chen et al.): E = 1.9e11 Pa, ν = 0.3, ρ = 7800 kg/m³.
    pub const PAPER_STEEL: Material = Material {
        youngs_modulus_pa: 1.9e11,
        poisson_ratio: 0.3,
        density_kg_m3: 7800.0,
    };

    /// Shear modulus G = E / (2(1 + ν)) (Pa).
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Checks that E > 0, ρ > 0 and −1 < ν < 0.5, all finite.
    ///
    /// Errors: [`Error::InvalidInput`] naming the first bad value and its unit.
    pub fn validate(&self) -> crate::Result<()> {
        let Material {
            youngs_modulus_pa: e,
            poisson_ratio: nu,
            density_kg_m3: rho,
        } = *self;
        if !(e.is_finite() && e > 0.0) {
            return Err(Error::InvalidInput(format!(
                "Young's modulus must be finite and > 0, got {e} Pa"
            )));
        }
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(Error::InvalidInput(format!(
                "Poisson's ratio must lie in (-1, 0.5), got {nu}"
            )));
        }
        if !(rho.is_finite() && rho > 0.0) {
            return Err(Error::InvalidInput(format!(
                "density must be finite and > 0, got {rho} kg/m³"
            )));
        }
        Ok(())
    }

    /// 3D elasticity matrix D (σ = D ε) in Voigt order
    /// [ε_xx, ε_yy, ε_zz, γ_xy, γ_yz, γ_zx] with engineering shear strains
    /// (Zienkiewicz & Taylor, *The Finite Element Method*, vol. 1, §6.2).
    pub fn elasticity_matrix(&self) -> SMatrix<f64, 6, 6> {
        let e = self.youngs_modulus_pa;
        let nu = self.poisson_ratio;
        let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        let g = self.shear_modulus_pa();
        let mut d = SMatrix::<f64, 6, 6>::zeros();
        for i in 0..3 {
            for j in 0..3 {
                d[(i, j)] = lambda;
            }
            d[(i, i)] = lambda + 2.0 * g;
            d[(i + 3, i + 3)] = g;
        }
        d
    }
}
