//! Eigenvectors y of the similar form D + ŨW̃ᵀ and their residuals.
//!
//! For eigenvalue i at λ with s = A_i(λ)⁻¹ w̃_i: y_i = 1 and y_k = −ũ_kᵀs/(d_k − λ) for the
//! other active poles (zero on deflated ones); the rigid modes' displacement coordinates are
//! u_t,vᵀs/λ². Each pair's residual is ‖(D − λ)y + Ũ s_y‖ / ‖y‖ with s_y = W̃ᵀy − P s/λ² the
//! coupling of y and of the rigid coordinates that s gives, plus, with rigid modes, the bound
//! ‖U_v‖ ‖s_y − s‖ / ‖y‖ on their rows' residual. The eigenvalues are taken in parallel, each
//! in one buffer of n (a vector that is only checked is not kept).

use faer::c64;
use rayon::prelude::*;

use super::{small_inverse, small_matvec, Secular};

/// What to form for one eigenvalue.
#[derive(Debug, Clone, Copy)]
pub(in crate::eigen) struct VectorRequest {
    /// The eigenvalue's index (its pole's).
    pub(in crate::eigen) index: usize,
    /// Whether its residual is checked.
    pub(in crate::eigen) check: bool,
    /// Whether its eigenvector is kept.
    pub(in crate::eigen) keep: bool,
}

/// One eigenvalue's eigenvector of the similar form.
pub(in crate::eigen) struct Eigenpair {
    /// y, when it was to be kept.
    pub(in crate::eigen) y: Option<Vec<c64>>,
    /// Its coupling s = W̃ᵀy (+ W_dᵀ z_d of the rigid modes).
    pub(in crate::eigen) coupling: Vec<c64>,
    /// When checked: its residual ‖(D − λ)y + Ũ s_y‖ / ‖y‖ and the caller's `bound` of y.
    pub(in crate::eigen) residual: Option<[f64; 2]>,
}

impl Secular<'_> {
    /// The eigenpairs of `requests` (eigenvalues `values`), using the iteration's
    /// A_i(λ_i)⁻¹ where it kept one (`inverses`); `bound` is evaluated on each checked y.
    pub(in crate::eigen) fn eigenpairs(
        &self,
        requests: &[VectorRequest],
        values: &[c64],
        inverses: &[Option<Vec<c64>>],
        bound: &(dyn Fn(&[c64]) -> f64 + Sync),
    ) -> Vec<Eigenpair> {
        let n = self.poles.len();
        requests
            .par_iter()
            .map_init(
                || (vec![c64::new(0.0, 0.0); n], vec![c64::new(0.0, 0.0); n]),
                |(y, scratch), request| {
                    let (i, lambda) = (request.index, values[request.index]);
                    let coupling = self.eigenvector(i, lambda, inverses[i].as_deref(), y);
                    let residual = request
                        .check
                        .then(|| [self.residual(y, &coupling, lambda, scratch), bound(y)]);
                    Eigenpair {
                        y: request.keep.then(|| y.clone()),
                        coupling,
                        residual,
                    }
                },
            )
            .collect()
    }

    /// y of eigenvalue i at λ into `y`, and its coupling s; `inverse` is A_i(λ)⁻¹ when the
    /// iteration kept it. A deflated pole (or a singular A_i) has y = e_i and s = w̃_i.
    fn eigenvector(
        &self,
        i: usize,
        lambda: c64,
        inverse: Option<&[c64]>,
        y: &mut [c64],
    ) -> Vec<c64> {
        let r = self.rank;
        let wi: Vec<c64> = (0..r).map(|b| self.w_tilde[(i, b)]).collect();
        let inverse = match (inverse, self.deflated[i]) {
            (_, true) => None,
            (Some(kept), false) => Some(kept.to_vec()),
            (None, false) => small_inverse(&self.secular_matrices(&[(i, lambda)], None)[0].a, r),
        };
        y.fill(c64::new(0.0, 0.0));
        let coupling = match inverse {
            Some(inverse) => {
                let s = small_matvec(&inverse, &wi, r);
                self.times_u_tilde(&s, y);
                for (k, (y, d)) in y.iter_mut().zip(self.poles).enumerate() {
                    *y = if self.deflated[k] {
                        c64::new(0.0, 0.0)
                    } else {
                        -*y / (d - lambda)
                    };
                }
                s
            }
            None => wi,
        };
        y[i] = c64::new(1.0, 0.0);
        coupling
    }

    /// The residual of y with coupling s at λ (see the module documentation); `uw` is a
    /// buffer of n.
    fn residual(&self, y: &[c64], s: &[c64], lambda: c64, uw: &mut [c64]) -> f64 {
        let r = self.rank;
        let mut wy: Vec<c64> = (0..r)
            .map(|a| self.w_tilde.col(a).iter().zip(y).map(|(w, y)| w * y).sum())
            .collect();
        let mut mismatch = 0.0;
        if let Some(rigid) = &self.rigid {
            let ps = small_matvec(&rigid.p, s, r);
            let inverse_square = (lambda * lambda).inv();
            for a in 0..r {
                wy[a] -= ps[a] * inverse_square;
                mismatch += (wy[a] - s[a]).norm_sqr();
            }
        }
        uw.fill(c64::new(0.0, 0.0));
        self.times_u_tilde(&wy, uw);
        let residual: f64 = (self.poles.iter().zip(y))
            .zip(uw.iter())
            .map(|((d, y), uw)| ((d - lambda) * y + uw).norm_sqr())
            .sum();
        let norm = y.iter().map(|v| v.norm_sqr()).sum::<f64>();
        let rigid_rows = self.rigid.as_ref().map_or(0.0, |r| r.u_velocity_norm) * mismatch.sqrt();
        (residual.sqrt() + rigid_rows) / norm.max(f64::MIN_POSITIVE).sqrt()
    }

    /// out += Ũ x for one small x (r), by columns of Ũ.
    fn times_u_tilde(&self, x: &[c64], out: &mut [c64]) {
        for (b, xb) in x.iter().enumerate() {
            for (o, u) in out.iter_mut().zip(self.u_tilde.col(b).iter()) {
                *o += u * xb;
            }
        }
    }
}
