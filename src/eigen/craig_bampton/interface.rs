//! What a substructure shares with the interface: its K_IB, M_IB columns and the parts of
//! the extra matrices, and the templates that recognise a substructure equal to an earlier
//! one (whose reduction is then re-used).

use faer::sparse::SparseColMat;
use faer::{Mat, MatRef};

use super::super::dense_ops::tall_transpose_times;
use super::super::sparse_ops::symmetric_matmat;
use super::super::synthesis::restrict;
use super::super::EigenError;
use crate::fe::SystemMatrices;

/// A reduced substructure's matrices, to recognise a later one with the same matrices (the
/// repeated bays of a uniform track: translates, equal to round-off), whose reduction is then
/// re-used instead of recomputed.
pub(super) struct Template {
    pub(super) substructure: usize,
    pub(super) stiffness: SparseColMat<usize, f64>,
    pub(super) mass: SparseColMat<usize, f64>,
    pub(super) columns: InterfaceColumns,
    pub(super) extras: Vec<ExtraPart>,
}

/// Entries of a re-used substructure's matrices may differ from its template's by this much
/// relative to the largest entry (round-off of translated coordinates is ~1e−13).
const TEMPLATE_TOLERANCE: f64 = 1e-10;

impl Template {
    /// Whether `interior`, `columns` and the extra matrices' parts equal the template's: same
    /// patterns, every entry within [`TEMPLATE_TOLERANCE`] of the largest.
    pub(super) fn matches(
        &self,
        interior: &SystemMatrices,
        columns: &InterfaceColumns,
        extras: &[ExtraPart],
    ) -> bool {
        let same_matrix = |a: &SparseColMat<usize, f64>, b: &SparseColMat<usize, f64>| {
            let scale = a.val().iter().fold(0.0f64, |m, v| m.max(v.abs()));
            same_pattern_and_values(a, b, scale)
        };
        let entries = || self.columns.iter().flatten();
        let k_scale = entries().fold(0.0f64, |m, e| m.max(e.1.abs()));
        let m_scale = entries().fold(0.0f64, |m, e| m.max(e.2.abs()));
        same_matrix(&self.stiffness, &interior.stiffness)
            && same_matrix(&self.mass, &interior.mass)
            && same_columns(&self.columns, columns, |x, y| {
                x.0 == y.0
                    && (x.1 - y.1).abs() <= TEMPLATE_TOLERANCE * k_scale
                    && (x.2 - y.2).abs() <= TEMPLATE_TOLERANCE * m_scale
            })
            && self.extras.len() == extras.len()
            && self.extras.iter().zip(extras).all(|(a, b)| a.matches(b))
    }
}

/// An extra matrix's part on one substructure: A_II, and A_IB as (interior row, value) per
/// interface equation the substructure touches (in the order of its `interface`).
#[derive(Debug)]
pub(super) struct ExtraPart {
    interior: SparseColMat<usize, f64>,
    columns: Vec<Vec<(usize, f64)>>,
}

/// The part of `a` on the substructure of interior `equations` touching the interface
/// positions `touched`; an error when `a` joins the substructure to an interface equation
/// that its stiffness and mass do not.
pub(super) fn extra_part(
    a: &SparseColMat<usize, f64>,
    equations: &[usize],
    touched: &[usize],
    interface: &[usize],
    interface_position: &[usize],
) -> Result<ExtraPart, EigenError> {
    let mut local = vec![None; a.nrows()];
    for (i, &e) in equations.iter().enumerate() {
        local[e] = Some(i);
    }
    let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    let column = |j: usize| -> Vec<(usize, f64)> {
        (col_ptr[j]..col_ptr[j + 1])
            .filter(|&p| values[p] != 0.0)
            .filter_map(|p| local[row_idx[p]].map(|i| (i, values[p])))
            .collect()
    };
    if let Some(&j) = interface
        .iter()
        .find(|&&j| touched.binary_search(&interface_position[j]).is_err() && !column(j).is_empty())
    {
        return Err(EigenError::Input(format!(
            "an extra matrix joins a substructure to interface equation {j}, which its stiffness and mass do not"
        )));
    }
    Ok(ExtraPart {
        interior: restrict(a, &local, equations.len()),
        columns: touched.iter().map(|&p| column(interface[p])).collect(),
    })
}

impl ExtraPart {
    /// RᵀA_II R + RᵀA_IB E + EᵀA_BI R for R = [Φ, X, Ψ] (`basis`), E the unit columns of the
    /// interface equations (the last |B_s| coordinates), formed on the rows where A has
    /// entries only (a damping matrix touches a few hundred of a substructure's equations).
    pub(super) fn block(&self, basis: [MatRef<'_, f64>; 3]) -> Mat<f64> {
        let n = self.interior.nrows();
        let a = &self.interior;
        let (col_ptr, row_idx, values) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        let mut used = vec![false; n];
        for j in 0..n {
            for p in col_ptr[j]..col_ptr[j + 1] {
                if values[p] != 0.0 {
                    used[row_idx[p]] = true;
                    used[j] = true;
                }
            }
        }
        for &(i, _) in self.columns.iter().flatten() {
            used[i] = true;
        }
        let rows: Vec<usize> = (0..n).filter(|&i| used[i]).collect();
        let mut local = vec![None; n];
        for (k, &i) in rows.iter().enumerate() {
            local[i] = Some(k);
        }
        let width: usize = basis.iter().map(|b| b.ncols()).sum();
        let mut r_s = Mat::<f64>::zeros(rows.len(), width);
        let mut first = 0;
        for part in basis {
            for k in 0..part.ncols() {
                for (i, &row) in rows.iter().enumerate() {
                    r_s[(i, first + k)] = part[(row, k)];
                }
            }
            first += part.ncols();
        }
        let a_ss = restrict(a, &local, rows.len());
        let mut g =
            tall_transpose_times(r_s.as_ref(), symmetric_matmat(&a_ss, r_s.as_ref()).as_ref());
        let b = self.columns.len();
        let mut a_sb = Mat::<f64>::zeros(rows.len(), b);
        for (c, entries) in self.columns.iter().enumerate() {
            for &(i, v) in entries {
                a_sb[(local[i].expect("a used row"), c)] += v;
            }
        }
        let cross = tall_transpose_times(r_s.as_ref(), a_sb.as_ref());
        let v = width - b;
        for k in 0..b {
            for i in 0..width {
                g[(i, v + k)] += cross[(i, k)];
                g[(v + k, i)] += cross[(i, k)];
            }
        }
        g
    }

    /// Whether `other` has the same pattern and entries within [`TEMPLATE_TOLERANCE`].
    fn matches(&self, other: &ExtraPart) -> bool {
        let scale = self
            .interior
            .val()
            .iter()
            .chain(self.columns.iter().flatten().map(|e| &e.1))
            .fold(0.0f64, |m, v| m.max(v.abs()));
        same_pattern_and_values(&self.interior, &other.interior, scale)
            && same_columns(&self.columns, &other.columns, |x, y| {
                x.0 == y.0 && (x.1 - y.1).abs() <= TEMPLATE_TOLERANCE * scale
            })
    }
}

/// Whether two sets of interface columns have the same lengths and `same` entries.
fn same_columns<T>(a: &[Vec<T>], b: &[Vec<T>], same: impl Fn(&T, &T) -> bool) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q)))
}

/// Whether `a` and `b` have one pattern and entries within [`TEMPLATE_TOLERANCE`] × `scale`.
fn same_pattern_and_values(
    a: &SparseColMat<usize, f64>,
    b: &SparseColMat<usize, f64>,
    scale: f64,
) -> bool {
    a.nrows() == b.nrows()
        && a.symbolic().col_ptr() == b.symbolic().col_ptr()
        && a.symbolic().row_idx() == b.symbolic().row_idx()
        && a.val()
            .iter()
            .zip(b.val())
            .all(|(x, y)| (x - y).abs() <= TEMPLATE_TOLERANCE * scale)
}

/// Per interface column a substructure touches: (interior row, K entry, M entry).
pub(super) type InterfaceColumns = Vec<Vec<(usize, f64, f64)>>;

/// The interface equations that substructure `s` touches (positions in the interface list)
/// and its entries of K_IB, M_IB in those columns.
pub(super) fn interface_columns(
    system: &SystemMatrices,
    equations: &[usize],
    interface_position: &[usize],
    s: usize,
    substructure: &[Option<usize>],
) -> (Vec<usize>, InterfaceColumns) {
    let mut local = vec![usize::MAX; system.size()];
    for (i, &e) in equations.iter().enumerate() {
        local[e] = i;
    }
    let (k, m) = (&system.stiffness, &system.mass);
    let (col_ptr, row_idx) = (k.symbolic().col_ptr(), k.symbolic().row_idx());
    let mut touched = Vec::new();
    let mut columns = Vec::new();
    for j in (0..system.size()).filter(|&j| substructure[j].is_none()) {
        let entries: Vec<(usize, f64, f64)> = (col_ptr[j]..col_ptr[j + 1])
            .filter(|&p| substructure[row_idx[p]] == Some(s))
            .map(|p| (local[row_idx[p]], k.val()[p], m.val()[p]))
            .filter(|&(_, kv, mv)| kv != 0.0 || mv != 0.0)
            .collect();
        if !entries.is_empty() {
            touched.push(interface_position[j]);
            columns.push(entries);
        }
    }
    (touched, columns)
}

/// K_IB and M_IB as dense blocks (`rows` interior equations × the columns).
pub(super) fn dense_columns(rows: usize, columns: &InterfaceColumns) -> (Mat<f64>, Mat<f64>) {
    let mut k_ib = Mat::<f64>::zeros(rows, columns.len());
    let mut m_ib = Mat::<f64>::zeros(rows, columns.len());
    for (c, entries) in columns.iter().enumerate() {
        for &(i, kv, mv) in entries {
            k_ib[(i, c)] = kv;
            m_ib[(i, c)] = mv;
        }
    }
    (k_ib, m_ib)
}
