//! Assembly of the reduced KKT matrix from the problem's Hessian and Jacobian triplets
//! through a scatter map computed once.

use super::kkt::{KktError, KktPattern};
use super::problem::{Layout, RowKind};
use crate::solver::StageStructure;

/// The KKT structure of one problem and the scatter maps into its value slots.
///
/// Rows `0..n` are the variables, rows `n..n+m` the constraints. Entries that touch a
/// fixed variable or a free constraint row go to a dummy slot past the end (such rows
/// are decoupled: unit diagonal for a fixed variable, −1 for a free row).
#[derive(Debug, Clone)]
pub(crate) struct KktAssembly {
    pub pattern: KktPattern,
    hess_slot: Vec<usize>,
    jac_slot: Vec<usize>,
    /// Hessian and Jacobian values only (length nnz + 1, the last is the dummy slot).
    base: Vec<f64>,
    /// The full matrix: base plus diagonal (length nnz + 1).
    values: Vec<f64>,
}

impl KktAssembly {
    /// Builds the structure for `layout` (allocates; called once per problem structure).
    /// The KKT pattern carries the problem's `stages` (variables' then constraints') when
    /// it declares them with the right lengths; a structure of other lengths is ignored.
    ///
    /// # Errors
    /// Only if the layout's structures were not validated (a bug).
    pub fn new(layout: &Layout, stages: Option<StageStructure>) -> Result<Self, KktError> {
        let (n, m) = (layout.n, layout.m);
        let mut entries = Vec::with_capacity(layout.hess.len() + layout.jac.len());
        let mut hess_keep = Vec::with_capacity(layout.hess.len());
        for (&r, &c) in layout.hess.rows.iter().zip(&layout.hess.cols) {
            let keep = !layout.fixed[r] && !layout.fixed[c];
            hess_keep.push(keep);
            if keep {
                entries.push((r, c));
            }
        }
        let mut jac_keep = Vec::with_capacity(layout.jac.len());
        for (&i, &j) in layout.jac.rows.iter().zip(&layout.jac.cols) {
            let keep = !layout.fixed[j] && layout.rows[i] != RowKind::Free;
            jac_keep.push(keep);
            if keep {
                entries.push((n + i, j));
            }
        }
        let dual = (0..n + m).map(|k| k >= n).collect();
        let (mut pattern, slots) = KktPattern::from_entries(n + m, &entries, dual)?;
        if let Some(st) =
            stages.filter(|s| s.variable_stage.len() == n && s.constraint_stage.len() == m)
        {
            pattern = pattern.with_stages(st.kkt_stages())?;
        }
        let dummy = pattern.nnz();
        let mut it = slots.into_iter();
        let mut map = |keep: &Vec<bool>| -> Vec<usize> {
            keep.iter()
                .map(|&k| if k { it.next().unwrap_or(dummy) } else { dummy })
                .collect()
        };
        let hess_slot = map(&hess_keep);
        let jac_slot = map(&jac_keep);
        Ok(Self {
            base: vec![0.0; dummy + 1],
            values: vec![0.0; dummy + 1],
            pattern,
            hess_slot,
            jac_slot,
        })
    }

    /// Scatters the Hessian (`None`: zero Hessian) and Jacobian values into the base.
    pub fn load(&mut self, hess: Option<&[f64]>, jac: &[f64]) {
        self.base.fill(0.0);
        if let Some(h) = hess {
            for (&slot, &v) in self.hess_slot.iter().zip(h) {
                self.base[slot] += v;
            }
        }
        for (&slot, &v) in self.jac_slot.iter().zip(jac) {
            self.base[slot] += v;
        }
    }

    /// The matrix values (without the dummy slot) for the given diagonal additions:
    /// `diag_x` (n) on the variable block, `diag_c` (m) on the constraint block.
    pub fn with_diagonal(&mut self, diag_x: &[f64], diag_c: &[f64]) -> &[f64] {
        self.values.copy_from_slice(&self.base);
        let slots = self.pattern.diag_slots();
        let n = diag_x.len();
        for (j, &d) in diag_x.iter().enumerate() {
            self.values[slots[j]] += d;
        }
        for (i, &d) in diag_c.iter().enumerate() {
            self.values[slots[n + i]] += d;
        }
        let nnz = self.pattern.nnz();
        &self.values[..nnz]
    }
}
