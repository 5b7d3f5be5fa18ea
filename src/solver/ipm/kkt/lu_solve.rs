//! [`LuSolve`]: the inertia of [`PivotingFallback`] and the directions of a sparse LU with
//! partial pivoting of the unregularized matrix.
//!
//! The LDLᵀ factorizations here ([`SparseLdl`](super::SparseLdl), [`BlockLdl`](super::BlockLdl))
//! add a static regularization (`+δ_p` primal, `−δ_d` dual) to the diagonal and remove it
//! from the solutions by iterative refinement. That refinement converges at the rate
//! δ_d / (δ_d + λ) along an eigenvector of eigenvalue λ of the dual block, and on the
//! Hermite–Simpson physical tasks, whose foot pins are nearly implied by the velocity
//! projections and the collocation (singular values ≈ h²/12), it stalls: the refinement stops
//! when its residual falls by less than a tenth per step, and the direction it returns is
//! far from the Newton direction. Measured at the first iterate of the physical back flip:
//! ‖Δx‖∞ 540 and a step of 0.087 where the exact direction has 786 and 0.188, which IPOPT
//! (with MUMPS's pivoting) takes; 131 refinement steps reach it.
//!
//! `LuSolve` keeps the inertia, which decides the perturbations δ_w and δ_c of the inertia
//! correction, from [`PivotingFallback`], and solves with faer's sparse LU (COLAMD column
//! order, partial pivoting, the simplicial left-looking factorization) of the same
//! equilibrated matrix without the static regularization, factored once per matrix that is
//! solved with (not for the attempts of the inertia correction that fail). Iterative
//! refinement against that matrix then usually needs no step. Where the LU meets an exactly
//! singular matrix the solve falls back to the regularized factorization.
//!
//! Memory: the symbolic analysis and all work space are allocated in
//! [`KktSolver::new`], and so is the LU's numeric storage, sized there by factoring random
//! matrices of the pattern (partial pivoting decides the fill as it goes, so no bound is
//! known before). A matrix whose pivots produce more fill than those would allocate again;
//! none of the built-in tasks' does (`tests/solver_allocations.rs`).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::lu::{LuRef, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::sparse::linalg::{SupernodalThreshold, lu::factorize_symbolic_lu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

use super::refine::Equilibrated;
use super::{Inertia, KktError, KktPattern, KktSolver, PivotingFallback};

/// The full (both triangles) column-compressed structure of the symmetric pattern and the
/// pattern slot of every entry.
#[derive(Debug, Clone)]
struct FullPattern {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    slot: Vec<usize>,
}

impl FullPattern {
    fn new(pattern: &KktPattern) -> Self {
        let n = pattern.dim();
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let mut entries = Vec::with_capacity(2 * ri.len());
        for j in 0..n {
            for (p, &i) in ri.iter().enumerate().take(cp[j + 1]).skip(cp[j]) {
                entries.push((j, i, p));
                if i != j {
                    entries.push((i, j, p));
                }
            }
        }
        entries.sort_unstable();
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::with_capacity(entries.len());
        let mut slot = Vec::with_capacity(entries.len());
        for &(c, r, p) in &entries {
            col_ptr[c + 1] += 1;
            row_idx.push(r);
            slot.push(p);
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        Self {
            col_ptr,
            row_idx,
            slot,
        }
    }

    fn symbolic(&self) -> SymbolicSparseColMatRef<'_, usize> {
        let n = self.col_ptr.len() - 1;
        SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx)
    }
}

/// Random matrices factored at construction to size the LU's numeric storage.
const STORAGE_TRIALS: usize = 3;

/// [`PivotingFallback`]'s inertia, a sparse LU's solves (see the
/// [module documentation](self)).
pub struct LuSolve {
    inertia: PivotingFallback,
    pattern: KktPattern,
    full: FullPattern,
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factor_mem: MemBuffer,
    solve_mem: MemBuffer,
    /// The equilibrated matrix `S K S` in the pattern's slots and in the full structure.
    scaled: Vec<f64>,
    full_values: Vec<f64>,
    row_max: Vec<f64>,
    eq: Equilibrated,
    max_abs: f64,
    /// Whether the last factorization's inertia is valid (it may be solved with).
    factored: bool,
    /// Whether the LU of the last matrix is computed (`Some(true)`), failed (`Some(false)`)
    /// or still to be computed at the next solve (`None`).
    lu: Option<bool>,
    /// Solves that fell back to the regularized factorization.
    fallback_solves: usize,
}

impl std::fmt::Debug for LuSolve {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LuSolve")
            .field("dim", &self.pattern.dim())
            .field("nnz", &self.pattern.nnz())
            .field("inertia", &self.inertia)
            .field("factored", &self.factored)
            .field("lu", &self.lu)
            .field("fallback_solves", &self.fallback_solves)
            .finish_non_exhaustive()
    }
}

impl LuSolve {
    /// Solves so far for which the LU was singular and the regularized factorization solved.
    pub fn fallback_solves(&self) -> usize {
        self.fallback_solves
    }

    /// The inertia-providing solver.
    pub fn inertia_solver(&self) -> &PivotingFallback {
        &self.inertia
    }

    /// Grows the LU's numeric storage to the fill of [`STORAGE_TRIALS`] matrices of the
    /// pattern with pseudo-random entries in [−1, 1], so that the factorizations of the solve
    /// find it allocated: partial pivoting decides the fill as it goes, and on generic
    /// entries it pivots off the diagonal at least as often as on the KKT matrices (whose
    /// primal diagonal dominates). Measured: without it the first factorization of the
    /// physical vertical hop's restoration phase allocated 72 times, a later one twice.
    fn size_numeric_storage(&mut self) {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        for _ in 0..STORAGE_TRIALS {
            for v in &mut self.full_values {
                // Uniform in [−1, 1) from 53 random bits.
                *v = (rng.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0;
            }
            // A failure (a singular draw, or no memory) only leaves the storage to grow later.
            let _ = self.factor_full_values();
        }
    }

    /// The LU of `full_values` (the full structure's values) into `numeric`; whether it
    /// succeeded.
    fn factor_full_values(&mut self) -> bool {
        let mat = SparseColMatRef::new(self.full.symbolic(), &self.full_values);
        self.symbolic
            .factorize_numeric_lu(
                &mut self.numeric,
                mat,
                Par::Seq,
                MemStack::new(&mut self.factor_mem),
                Default::default(),
            )
            .is_ok()
    }

    /// Computes the LU of the current scaled matrix if it is not yet.
    fn ensure_lu(&mut self) -> bool {
        if let Some(ok) = self.lu {
            return ok;
        }
        for (v, &p) in self.full_values.iter_mut().zip(&self.full.slot) {
            *v = self.scaled[p];
        }
        let ok = self.factor_full_values();
        self.lu = Some(ok);
        ok
    }
}

impl KktSolver for LuSolve {
    /// [`PivotingFallback`]'s analysis, and the LU's: the full structure, COLAMD and the
    /// work space of the factorization and the solves.
    ///
    /// # Errors
    /// [`PivotingFallback`]'s errors; [`KktError::Analysis`] or [`KktError::OutOfMemory`]
    /// from the LU's symbolic analysis.
    fn new(pattern: &KktPattern) -> Result<Self, KktError> {
        let inertia = PivotingFallback::new(pattern)?;
        let full = FullPattern::new(pattern);
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_lu(full.symbolic(), params)
            .map_err(|e| KktError::Analysis(format!("sparse LU: {e:?}")))?;
        let factor_mem = MemBuffer::try_new(
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
        )
        .map_err(|e| KktError::OutOfMemory(format!("{e:?}")))?;
        let solve_mem = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|e| KktError::OutOfMemory(format!("{e:?}")))?;
        let n = pattern.dim();
        let mut solver = Self {
            inertia,
            pattern: pattern.clone(),
            full_values: vec![0.0; full.row_idx.len()],
            full,
            symbolic,
            numeric: NumericLu::new(),
            factor_mem,
            solve_mem,
            scaled: vec![0.0; pattern.nnz()],
            row_max: vec![0.0; n],
            eq: Equilibrated::new(n),
            max_abs: 0.0,
            factored: false,
            lu: None,
            fallback_solves: 0,
        };
        solver.size_numeric_storage();
        Ok(solver)
    }

    /// [`PivotingFallback`]'s factorization and inertia; the LU follows at the first solve.
    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        let inertia = self.inertia.factor(values)?;
        self.eq
            .start_factor(&self.pattern, values, &mut self.row_max)?;
        self.max_abs =
            self.eq
                .scale_matrix(&self.pattern, values, &mut self.scaled, &mut self.row_max);
        self.factored = inertia.zero == 0;
        self.lu = None;
        Ok(inertia)
    }

    /// Solves with the LU, refined against the factored matrix; with the regularized
    /// factorization where the LU is singular.
    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError> {
        if !self.factored {
            return Err(KktError::NotFactored);
        }
        if !self.ensure_lu() {
            self.fallback_solves += 1;
            return self.inertia.solve(rhs);
        }
        let lu = LuRef::new_unchecked(&self.symbolic, &self.numeric);
        let mem = &mut self.solve_mem;
        self.eq.solve(
            &self.pattern,
            &self.scaled,
            self.max_abs,
            true,
            rhs,
            &mut |v| {
                let n = v.len();
                let m = MatMut::from_column_major_slice_mut(v, n, 1);
                lu.solve_in_place_with_conj(Conj::No, m, Par::Seq, MemStack::new(mem));
            },
        )
    }

    fn refinement_steps(&self) -> usize {
        match self.lu {
            Some(true) => self.eq.refinement_steps(),
            _ => self.inertia.refinement_steps(),
        }
    }

    fn set_dual_regularization(&mut self, delta: f64) {
        self.inertia.set_dual_regularization(delta);
    }

    fn prepare_fallback(&mut self) -> Result<(), KktError> {
        self.inertia.prepare_fallback()
    }

    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        self.inertia.set_refinement_shift(shift)?;
        self.eq.set_shift(shift)
    }
}
