//! The fixed sparsity structure of a symmetric KKT matrix in upper-triangular compressed
//! sparse column (CSC) form, and the scatter map from coordinate entries to value slots.

use super::KktError;

/// Upper-triangular CSC structure of a symmetric matrix with every diagonal entry present,
/// plus which rows belong to the dual (constraint) block and, optionally, the time stage
/// of every row (see [`with_stages`](Self::with_stages)).
///
/// Built once from coordinate entries; the values of a matrix with this structure live in
/// a plain `[f64]` of length [`nnz`](Self::nnz), slot `k` holding the entry at
/// `(row_idx[k], column)` with `col_ptr[column] ≤ k < col_ptr[column + 1]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KktPattern {
    dim: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    diag_slot: Vec<usize>,
    dual: Vec<bool>,
    stages: Option<Vec<usize>>,
}

impl KktPattern {
    /// Builds the structure of a `dim × dim` symmetric matrix from coordinate entries
    /// `(row, col)` of either triangle (an entry and its mirror are the same slot;
    /// duplicates share a slot and mean summation). `dual[i]` marks row `i` as part of the
    /// negative-definite constraint block (used for static regularization and inertia).
    ///
    /// Returns the pattern and, for every entry, its value slot.
    ///
    /// # Errors
    /// [`KktError::Dimension`] if `dual` does not have `dim` entries,
    /// [`KktError::EntryOutOfRange`] if an entry has an index `≥ dim`.
    pub fn from_entries(
        dim: usize,
        entries: &[(usize, usize)],
        dual: Vec<bool>,
    ) -> Result<(Self, Vec<usize>), KktError> {
        if dual.len() != dim {
            return Err(KktError::Dimension {
                what: "dual row flags",
                got: dual.len(),
                expected: dim,
            });
        }
        if let Some((index, &(row, col))) = entries
            .iter()
            .enumerate()
            .find(|(_, (r, c))| *r >= dim || *c >= dim)
        {
            return Err(KktError::EntryOutOfRange {
                index,
                row,
                col,
                dim,
            });
        }
        let mut counts = vec![1usize; dim];
        for &(r, c) in entries {
            let (_, j) = upper(r, c);
            counts[j] += 1;
        }
        let mut col_ptr = vec![0usize; dim + 1];
        for j in 0..dim {
            col_ptr[j + 1] = col_ptr[j] + counts[j];
        }
        let mut fill = col_ptr.clone();
        let mut rows = vec![0usize; col_ptr[dim]];
        for j in 0..dim {
            rows[fill[j]] = j;
            fill[j] += 1;
        }
        for &(r, c) in entries {
            let (i, j) = upper(r, c);
            rows[fill[j]] = i;
            fill[j] += 1;
        }
        // Sort and deduplicate each column.
        let mut new_ptr = vec![0usize; dim + 1];
        let mut row_idx = Vec::with_capacity(rows.len());
        for j in 0..dim {
            let col = &mut rows[col_ptr[j]..col_ptr[j + 1]];
            col.sort_unstable();
            let mut last = usize::MAX;
            for &i in col.iter() {
                if i != last {
                    row_idx.push(i);
                    last = i;
                }
            }
            new_ptr[j + 1] = row_idx.len();
        }
        let col_ptr = new_ptr;
        let find = |i: usize, j: usize| -> usize {
            let col = &row_idx[col_ptr[j]..col_ptr[j + 1]];
            // Present by construction.
            col_ptr[j] + col.binary_search(&i).unwrap_or(0)
        };
        let diag_slot: Vec<usize> = (0..dim).map(|j| find(j, j)).collect();
        let slots = entries
            .iter()
            .map(|&(r, c)| {
                let (i, j) = upper(r, c);
                find(i, j)
            })
            .collect();
        Ok((
            Self {
                dim,
                col_ptr,
                row_idx,
                diag_slot,
                dual,
                stages: None,
            },
            slots,
        ))
    }

    /// Matrix dimension (rows = columns).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of stored entries of the upper triangle (value slots).
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Column pointers (length `dim + 1`).
    pub fn col_ptr(&self) -> &[usize] {
        &self.col_ptr
    }

    /// Row index of every slot, sorted within each column (all `≤` the column).
    pub fn row_idx(&self) -> &[usize] {
        &self.row_idx
    }

    /// The slot of diagonal entry `(i, i)` for every `i`.
    pub fn diag_slots(&self) -> &[usize] {
        &self.diag_slot
    }

    /// Whether row `i` belongs to the dual (constraint) block, for every `i`.
    pub fn dual_rows(&self) -> &[bool] {
        &self.dual
    }

    /// Attaches the time stage of every row: `stages[i]` is the stage of row `i` (length
    /// [`dim`](Self::dim)), stages numbered `0, 1, …` in time order. For the reduced KKT
    /// matrix of an NLP these are the variables' stages followed by the constraints' stages
    /// ([`StageStructure::kkt_stages`](crate::solver::StageStructure::kkt_stages)). Nothing
    /// is checked here beyond the length; a solver that needs the matrix to be block
    /// tridiagonal over the stages (every entry coupling stages at most one apart) checks it
    /// itself ([`BlockLdl`](super::BlockLdl)).
    ///
    /// # Errors
    /// [`KktError::Dimension`] if `stages` does not have `dim` entries.
    pub fn with_stages(mut self, stages: Vec<usize>) -> Result<Self, KktError> {
        if stages.len() != self.dim {
            return Err(KktError::Dimension {
                what: "row stages",
                got: stages.len(),
                expected: self.dim,
            });
        }
        self.stages = Some(stages);
        Ok(self)
    }

    /// The stage of every row if [`with_stages`](Self::with_stages) attached them.
    pub fn stages(&self) -> Option<&[usize]> {
        self.stages.as_deref()
    }

    /// `out = K v` for the symmetric matrix with these values (both triangles applied).
    pub fn mul_vec(&self, values: &[f64], v: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        let (rows, values) = (&self.row_idx[..], &values[..self.row_idx.len()]);
        for j in 0..self.dim {
            // Rows ascend within a column and the diagonal, always present, comes last.
            let (a, diag) = (self.col_ptr[j], self.col_ptr[j + 1] - 1);
            let vj = v[j];
            let mut acc = 0.0;
            for (&i, &x) in rows[a..diag].iter().zip(&values[a..diag]) {
                out[i] += x * vj;
                acc += x * v[i];
            }
            acc += values[diag] * vj;
            out[j] += acc;
        }
    }
}

/// The upper-triangle position `(min, max)` of an entry of a symmetric matrix.
fn upper(r: usize, c: usize) -> (usize, usize) {
    if r <= c { (r, c) } else { (c, r) }
}
