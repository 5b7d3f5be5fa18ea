//! A [`KktSolver`] of its own: an up-looking sparse LDLᵀ whose whole symbolic work
//! (AMD ordering from faer, elimination tree, the pattern of every row of L and the slot
//! of every entry) is done once, so that a numeric factorization is only the arithmetic.
//!
//! It exploits that the KKT structure never changes during a solve (nor between MPC
//! re-solves): faer's general factorization recomputes the reach of every row and
//! permutes the matrix on each call, which for the hopper's very sparse KKT matrices
//! (about 8 entries of L per column) costs several times the arithmetic. No pivoting:
//! like [`FaerLdlt`](super::FaerLdlt) it relies on the static regularization and on
//! iterative refinement, and counts the inertia from the signs of D. Unlike it, it factors
//! the symmetrically equilibrated matrix `S K S` (`S = diag(1/√max_j |K_ij|)`), so that
//! barrier terms of size 1/μ do not set the scale of every residual: refinement then
//! resolves a small constraint residual in its own units.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::amd;

use super::refine::{
    Equilibrated, Equilibration, count_pivot, set_dual_entries, static_regularization,
};
use super::{Inertia, KktError, KktPattern, KktSolver};
use std::sync::Arc;

/// The symbolic factorization: what depends on the pattern only. Factorizations of the
/// same pattern share it ([`SparseLdl::balanced_sharing`]).
#[derive(Debug)]
struct Symbolic {
    pattern: KktPattern,
    /// `fwd[new] = old`.
    fwd: Vec<usize>,
    /// L by columns: rows `l_row[q]` for `l_ptr[j] ≤ q < l_ptr[j+1]`, ascending. The index
    /// arrays of the numeric work are 32-bit (half the memory of 64-bit ones).
    l_ptr: Vec<usize>,
    l_row: Vec<u32>,
    /// Pattern of every row of L (strictly lower, ascending): columns `r_col[q]` for
    /// `r_ptr[k] ≤ q < r_ptr[k+1]`, with values `Factor::row_val[q]` (L by rows as well,
    /// what the forward substitution reads).
    r_ptr: Vec<usize>,
    r_col: Vec<u32>,
    /// Permuted upper-triangular columns: for column k, entries `a_ptr[k]..a_ptr[k+1]`
    /// with permuted row `a_row[p]` (< k) and source slot `a_src[p]`.
    a_ptr: Vec<usize>,
    a_row: Vec<u32>,
    a_src: Vec<u32>,
    /// Source slot of the diagonal of every permuted column.
    a_diag: Vec<usize>,
    /// The slot in `Factor::l_val` of every entry of L's row pattern (`r_col`).
    r_pos: Vec<u32>,
}

/// `v` as 32-bit indices.
///
/// # Errors
/// [`KktError::Analysis`] naming `what` if an entry does not fit.
fn narrow(v: Vec<usize>, what: &str) -> Result<Vec<u32>, KktError> {
    v.into_iter()
        .map(u32::try_from)
        .collect::<Result<_, _>>()
        .map_err(|_| KktError::Analysis(format!("{what} exceeds 32-bit indices")))
}

/// The numeric factor.
#[derive(Debug, Clone)]
struct Factor {
    l_val: Vec<f64>,
    row_val: Vec<f64>,
    d: Vec<f64>,
    work: Vec<f64>,
}

/// Up-looking sparse LDLᵀ with precomputed symbolic structure.
#[derive(Debug, Clone)]
pub struct SparseLdl {
    sym: Arc<Symbolic>,
    f: Factor,
    /// Static regularization of every permuted column.
    reg: Vec<f64>,
    x: Vec<f64>,
    values: Vec<f64>,
    row_max: Vec<f64>,
    /// The symmetric scaling S of the last factorization (S K S is what is factored), the
    /// refinement against it and the solve in the original units.
    eq: Equilibrated,
    max_abs: f64,
    factored: bool,
    /// Whether a pivot that counts as zero is replaced by its row's static regularization
    /// (and the factorization goes on) instead of ending the factorization.
    static_pivots: bool,
    /// Pivots so replaced in the last factorization.
    replaced: usize,
}

impl SparseLdl {
    /// Number of strictly-lower entries of L (a measure of fill-in).
    pub fn factor_len(&self) -> usize {
        self.f.l_val.len()
    }

    /// Multiply-adds of one numeric factorization (the updates of every row by the
    /// columns of its pattern, each as long as that column is above the row).
    pub fn update_count(&self) -> usize {
        let sym = &self.sym;
        (0..self.f.d.len())
            .flat_map(|k| sym.r_ptr[k]..sym.r_ptr[k + 1])
            .map(|q| sym.r_pos[q] as usize - sym.l_ptr[sym.r_col[q] as usize] + 1)
            .sum()
    }

    /// The same with Ruiz's equilibration (`S ← S/√(max_j |(S K S)_ij|)` from the one-pass
    /// scaling until every row maximum is within 0.1 of 1, at most 10 passes) and static
    /// pivots: a pivot that counts as zero is replaced by its row's static regularization
    /// and the factorization goes on (refinement removes the replacement from the solutions
    /// where it converges). For accurate solves of matrices whose inertia is known from
    /// elsewhere; the inertia it reports counts the replaced pivots by their new signs.
    ///
    /// # Errors
    /// As [`KktSolver::new`].
    pub fn balanced(pattern: &KktPattern) -> Result<Self, KktError> {
        Ok(Self::with_symbolic(
            Arc::new(Symbolic::analyse(pattern)?),
            Equilibration::Ruiz,
            true,
        ))
    }

    /// [`balanced`](Self::balanced) for the pattern of `other`, sharing its symbolic
    /// factorization (the ordering, the elimination tree and the patterns of L: at 19,200
    /// knots, with 64-bit indices, 165 of the 277 MiB a second `SparseLdl` cost) instead of
    /// analysing the pattern again. The numeric
    /// factor and the work vectors are its own; the static regularization starts at the
    /// default.
    pub fn balanced_sharing(other: &SparseLdl) -> Self {
        Self::with_symbolic(Arc::clone(&other.sym), Equilibration::Ruiz, true)
    }

    /// A solver over the symbolic factorization `sym` with fresh numeric storage, the
    /// default static regularization, the equilibration `mode` and, with `static_pivots`,
    /// zero pivots replaced (see [`balanced`](Self::balanced)).
    fn with_symbolic(sym: Arc<Symbolic>, mode: Equilibration, static_pivots: bool) -> Self {
        let n = sym.fwd.len();
        let nnz_l = sym.l_row.len();
        let nnz = sym.pattern.nnz();
        let reg = (0..n)
            .map(|k| static_regularization(sym.pattern.dual_rows()[sym.fwd[k]]))
            .collect();
        Self {
            sym,
            f: Factor {
                l_val: vec![0.0; nnz_l],
                row_val: vec![0.0; nnz_l],
                d: vec![0.0; n],
                work: vec![0.0; n],
            },
            reg,
            x: vec![0.0; n],
            values: vec![0.0; nnz],
            row_max: vec![0.0; n],
            // The balanced variant (static pivots) is there for accurate directions of
            // ill-conditioned matrices: it refines to the floor of double precision
            // (with 10⁻² δ_d, the back flip's direction at δ_w = 10⁴ is 2.8·10⁻⁴ away from
            // the pivoted LU's instead of 1.3·10⁻⁷; tests/solver_kkt_balanced.rs).
            eq: if static_pivots {
                Equilibrated::with_mode(n, mode)
            } else {
                Equilibrated::regularized(n, mode)
            },
            max_abs: 0.0,
            factored: false,
            static_pivots,
            replaced: 0,
        }
    }

    /// Fixes the relative residual at which iterative refinement stops, in place of the
    /// default rule (10⁻² δ_d, the static dual regularization: 10⁻¹² by default; the balanced
    /// variant refines to the floor of double precision); `None` returns to the rule. The residual
    /// is `‖rhs − K v‖∞ / (‖rhs‖∞ + max|K| ‖v‖∞)`; `Some(0.0)` refines as long as a step
    /// cuts it by a tenth.
    pub fn set_refinement_tolerance(&mut self, tolerance: Option<f64>) {
        self.eq.fix_refinement_tolerance(tolerance);
    }

    /// The pattern this solver was analysed for.
    pub(crate) fn pattern(&self) -> &KktPattern {
        &self.sym.pattern
    }

    /// Pivots of the last factorization replaced by the static regularization (see
    /// [`balanced`](Self::balanced)).
    pub fn replaced_pivots(&self) -> usize {
        self.replaced
    }

    /// The pivots `D` of the last factorization in factor order.
    pub fn pivots(&self) -> &[f64] {
        &self.f.d
    }
}

impl Symbolic {
    /// The symbolic factorization of `pattern`: AMD ordering, the permuted upper triangle
    /// with the source slot of every entry, the elimination tree and the row and column
    /// patterns of L.
    ///
    /// # Errors
    /// [`KktError::Analysis`] or [`KktError::OutOfMemory`] from the ordering.
    fn analyse(pattern: &KktPattern) -> Result<Self, KktError> {
        let n = pattern.dim();
        let (col_ptr, row_idx) = (pattern.col_ptr(), pattern.row_idx());
        // Fill-reducing ordering.
        let mut fwd = vec![0usize; n];
        let mut inv = vec![0usize; n];
        {
            let structure = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
            let mut mem = MemBuffer::try_new(amd::order_scratch::<usize>(n, pattern.nnz()))
                .map_err(|e| KktError::OutOfMemory(format!("{e:?}")))?;
            amd::order(
                &mut fwd,
                &mut inv,
                structure,
                amd::Control::default(),
                MemStack::new(&mut mem),
            )
            .map_err(|e| KktError::Analysis(format!("{e:?}")))?;
        }
        // Permuted upper triangle, column by column, with the source slot of each entry.
        let mut counts = vec![0usize; n];
        for j in 0..n {
            for &i in &row_idx[col_ptr[j]..col_ptr[j + 1]] {
                if i != j {
                    counts[inv[i].max(inv[j])] += 1;
                }
            }
        }
        let mut a_ptr = vec![0usize; n + 1];
        for k in 0..n {
            a_ptr[k + 1] = a_ptr[k] + counts[k];
        }
        let mut fill = a_ptr.clone();
        let mut a_row = vec![0usize; a_ptr[n]];
        let mut a_src = vec![0usize; a_ptr[n]];
        let mut a_diag = vec![0usize; n];
        for j in 0..n {
            for (p, &i) in row_idx
                .iter()
                .enumerate()
                .take(col_ptr[j + 1])
                .skip(col_ptr[j])
            {
                if i == j {
                    a_diag[inv[j]] = p;
                } else {
                    let (r, c) = (inv[i].min(inv[j]), inv[i].max(inv[j]));
                    a_row[fill[c]] = r;
                    a_src[fill[c]] = p;
                    fill[c] += 1;
                }
            }
        }
        // Elimination tree (Liu, with path compression through `ancestor`).
        const NONE: usize = usize::MAX;
        let mut parent = vec![NONE; n];
        let mut ancestor = vec![NONE; n];
        for k in 0..n {
            for &r in &a_row[a_ptr[k]..a_ptr[k + 1]] {
                let mut i = r;
                while i != NONE && i < k {
                    let next = ancestor[i];
                    ancestor[i] = k;
                    if next == NONE {
                        parent[i] = k;
                    }
                    i = next;
                }
            }
        }
        // Row patterns of L: the reach of each column's entries in the etree.
        let mut flag = vec![NONE; n];
        let mut r_ptr = vec![0usize; n + 1];
        let mut r_col = Vec::new();
        let mut col_count = vec![0usize; n];
        for k in 0..n {
            flag[k] = k;
            let start = r_col.len();
            for &r in &a_row[a_ptr[k]..a_ptr[k + 1]] {
                let mut i = r;
                while flag[i] != k {
                    flag[i] = k;
                    r_col.push(i);
                    i = parent[i];
                    if i == NONE {
                        break;
                    }
                }
            }
            r_col[start..].sort_unstable();
            for &j in &r_col[start..] {
                col_count[j] += 1;
            }
            r_ptr[k + 1] = r_col.len();
        }
        let mut l_ptr = vec![0usize; n + 1];
        for j in 0..n {
            l_ptr[j + 1] = l_ptr[j] + col_count[j];
        }
        let mut next = l_ptr.clone();
        let mut l_row = vec![0usize; l_ptr[n]];
        let mut r_pos = vec![0usize; r_col.len()];
        for k in 0..n {
            for q in r_ptr[k]..r_ptr[k + 1] {
                let j = r_col[q];
                l_row[next[j]] = k;
                r_pos[q] = next[j];
                next[j] += 1;
            }
        }
        Ok(Symbolic {
            pattern: pattern.clone(),
            fwd,
            l_ptr,
            l_row: narrow(l_row, "the factor's row indices")?,
            r_ptr,
            r_col: narrow(r_col, "the factor's column indices")?,
            a_ptr,
            a_row: narrow(a_row, "the matrix's row indices")?,
            a_src: narrow(a_src, "the matrix's entries")?,
            a_diag,
            r_pos: narrow(r_pos, "the factor's entries")?,
        })
    }
}

impl Factor {
    /// Forward, diagonal and backward substitution in place (no refinement). Both sweeps
    /// are dot products (the forward one over the rows of L, the backward one over its
    /// columns), each accumulated in the order of ascending index.
    fn backsolve(&mut self, sym: &Symbolic, v: &mut [f64]) {
        let n = self.d.len();
        let (fwd, d) = (&sym.fwd[..n], &self.d[..n]);
        let y = &mut self.work[..n];
        for (yk, &o) in y.iter_mut().zip(fwd) {
            *yk = v[o];
        }
        let (r_ptr, r_col) = (&sym.r_ptr[..=n], &sym.r_col[..]);
        let row_val = &self.row_val[..r_col.len()];
        for k in 0..n {
            subtract_dot(y, k, r_ptr[k]..r_ptr[k + 1], r_col, row_val);
        }
        for (yj, dj) in y.iter_mut().zip(d) {
            *yj /= dj;
        }
        let (l_ptr, l_row) = (&sym.l_ptr[..=n], &sym.l_row[..]);
        let l_val = &self.l_val[..l_row.len()];
        for j in (0..n).rev() {
            subtract_dot(y, j, l_ptr[j]..l_ptr[j + 1], l_row, l_val);
        }
        for (yk, &o) in y.iter().zip(fwd) {
            v[o] = *yk;
        }
    }
}

/// `y[k] −= Σ vals[q] y[idx[q]]` over the entries `range`, accumulated in their order.
#[inline]
fn subtract_dot(y: &mut [f64], k: usize, range: std::ops::Range<usize>, idx: &[u32], vals: &[f64]) {
    let (idx, vals) = (&idx[range.clone()], &vals[range]);
    let mut acc = y[k];
    for (&j, &l) in idx.iter().zip(vals) {
        acc -= l * y[j as usize];
    }
    y[k] = acc;
}

impl KktSolver for SparseLdl {
    fn new(pattern: &KktPattern) -> Result<Self, KktError> {
        Ok(Self::with_symbolic(
            Arc::new(Symbolic::analyse(pattern)?),
            Equilibration::OnePass,
            false,
        ))
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        // Symmetric equilibration S K S with S = diag(1/√max_j |K_ij|): every row's largest
        // entry becomes 1, so that the barrier terms (up to 1/μ) do not set the scale of the
        // whole solve and a small constraint residual is resolved in its own units. The
        // inertia of S K S is that of K (Sylvester).
        self.eq
            .start_factor(&self.sym.pattern, values, &mut self.row_max)?;
        self.max_abs = self.eq.scale_matrix(
            &self.sym.pattern,
            values,
            &mut self.values,
            &mut self.row_max,
        );
        // Local slices: the borrow checker then knows that the stores into L, D and the
        // work vector alias none of the index arrays (no reloads in the inner loop).
        let values = &self.values[..];
        let sym = &*self.sym;
        let (a_ptr, a_row, a_src, a_diag) = (
            &sym.a_ptr[..],
            &sym.a_row[..],
            &sym.a_src[..],
            &sym.a_diag[..],
        );
        let (r_pos, reg) = (&sym.r_pos[..], &self.reg[..]);
        let row_max = &self.row_max[..];
        let x = &mut self.x[..];
        let f = &mut self.f;
        let n = f.d.len();
        let (r_ptr, r_col) = (&sym.r_ptr[..], &sym.r_col[..]);
        let (l_ptr, l_row, l_val, row_val, d, fwd) = (
            &sym.l_ptr[..],
            &sym.l_row[..],
            &mut f.l_val[..],
            &mut f.row_val[..],
            &mut f.d[..],
            &sym.fwd[..],
        );
        let mut inertia = Inertia::default();
        let dual = sym.pattern.dual_rows();
        let mut ok = true;
        let mut replaced = 0usize;
        let static_pivots = self.static_pivots;
        for k in 0..n {
            // Scatter column k of the permuted upper triangle.
            for p in a_ptr[k]..a_ptr[k + 1] {
                x[a_row[p] as usize] = values[a_src[p] as usize];
            }
            let mut dk = values[a_diag[k]] + reg[k];
            for q in r_ptr[k]..r_ptr[k + 1] {
                let j = r_col[q] as usize;
                let pos = r_pos[q] as usize;
                let yj = x[j];
                x[j] = 0.0;
                let start = l_ptr[j];
                let (rows, vals) = (&l_row[start..pos], &l_val[start..pos]);
                for (&i, &l) in rows.iter().zip(vals) {
                    x[i as usize] -= l * yj;
                }
                let lkj = yj / d[j];
                l_val[pos] = lkj;
                row_val[q] = lkj;
                dk -= lkj * yj;
            }
            let original = fwd[k];
            if static_pivots && dk.is_finite() {
                let mut probe = Inertia::default();
                count_pivot(&mut probe, dk, dual[original], row_max[original]);
                if probe.zero > 0 && reg[k] != 0.0 {
                    dk = reg[k];
                    replaced += 1;
                }
            }
            d[k] = dk;
            count_pivot(&mut inertia, dk, dual[original], row_max[original]);
            if dk == 0.0 || !dk.is_finite() {
                // Cannot continue; report what is left as zero.
                inertia.zero += n - k - 1;
                x.fill(0.0);
                ok = false;
                break;
            }
        }
        self.replaced = replaced;
        self.factored = ok && inertia.zero == 0;
        Ok(inertia)
    }

    fn refinement_steps(&self) -> usize {
        self.eq.refinement_steps()
    }

    fn set_dual_regularization(&mut self, delta: f64) {
        let dual = self.sym.pattern.dual_rows();
        set_dual_entries(&mut self.reg, self.sym.fwd.iter().map(|&i| dual[i]), delta);
        if !self.static_pivots {
            self.eq.follow_regularization(delta);
        }
    }

    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        self.eq.set_shift(shift)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError> {
        let sym = &*self.sym;
        let f = &mut self.f;
        self.eq.solve(
            &sym.pattern,
            &self.values,
            self.max_abs,
            self.factored,
            rhs,
            &mut |v| f.backsolve(sym, v),
        )
    }
}
