//! A [`KktSolver`] for stage-structured KKT matrices: a block LDLᵀ over the time stages
//! with Bunch–Kaufman pivoting inside every stage.
//!
//! When every entry of the matrix couples stages at most one apart (an optimal control
//! problem over knots, see [`StageStructure`](crate::solver::StageStructure)), the matrix
//! with its unknowns ordered by stage is block tridiagonal,
//!
//! ```text
//!     [ A_00  B_1ᵀ              ]
//!     [ B_1   A_11  B_2ᵀ        ]        S_0 = A_00,
//!     [       B_2   A_22  ⋱     ]        S_k = A_kk − B_k S_{k−1}⁻¹ B_kᵀ,
//!     [             ⋱     ⋱     ]
//! ```
//!
//! and it is factored by the block recursion on the right: every Schur complement `S_k` is
//! factored by a dense symmetric-indefinite LDLᵀ with Bunch–Kaufman pivoting (1×1 and 2×2
//! pivots, α = (1 + √17)/8), and the inertia of the matrix is the sum of the stages'
//! inertias (Haynsworth). Only a few unknowns of stage k + 1 couple to stage k (the next
//! state, through the dynamics rows and the Hessian of the step): call them the border
//! `R_{k+1}`. Stage k is stored as one dense lower-triangular column-major block of its
//! own unknowns followed by the border rows, `[[S_k, ·], [B_{k+1}, 0]]`; eliminating the
//! stage's unknowns (pivots chosen among them only) leaves `−B_{k+1} S_k⁻¹ B_{k+1}ᵀ` in the
//! border block, which is added into `A_{k+1,k+1}`. The full `S_k⁻¹` is never formed, and
//! the border rows of the eliminated block are the off-diagonal blocks of the factor L.
//!
//! Inside a stage the unknowns are ordered once: every dual row is matched to a primal
//! neighbour, the pairs are ordered by minimum fill (AMD for large stages) with the border
//! last, and a pair is placed as its primal followed by its dual, so that the 2×2 pivot a
//! dual row with a tiny diagonal needs usually sits on consecutive positions. The dense
//! kernels skip what stays zero: every column carries an upper bound of its last nonzero
//! row, the rank-1/rank-2 updates run over contiguous row ranges up to it only and skip
//! columns whose multiplier is zero, a 1×1 pivot whose successor Bunch–Kaufman accepts as
//! it stands is applied together with it (rank 2), and only those ranges are cleared
//! before the next factorization.
//!
//! Cost. The stage order is a constraint on the elimination: whatever the order inside a
//! stage, the Schur complement passed on is a dense border block, and the elimination of a
//! stage couples its unknowns to that border (the Riccati recursion's dense cost-to-go).
//! Bunch–Kaufman's pivots add to it. On the hopper's KKT matrices this does about twice
//! the arithmetic of [`SparseLdl`](super::SparseLdl)'s global AMD order under implicit
//! Euler (≈ 1.8·10⁵ multiply-adds against 0.8·10⁵ for the back-flip: 22 unknowns and 8
//! border rows per knot, dense after the first few pivots) and about four times under
//! physical Hermite–Simpson (2.9·10⁶ against 0.8·10⁶: 106 unknowns per knot), and its
//! factor has about twice as many entries, which the substitutions of every refinement
//! step pay for. The dense kernels run faster per operation than the sparse ones, but not
//! by that much: see benches/kkt.rs. What the pivoting buys is robustness: a matrix on
//! which the static regularization does not keep every pivot of a fixed order away from
//! zero is factored with 2×2 pivots (the pure-dynamics task under Hermite–Simpson with
//! δ_w = 0 at its initial point meets an exactly zero pivot in SparseLdl's order).
//!
//! What it shares with [`SparseLdl`](super::SparseLdl): it factors the symmetrically
//! equilibrated `S K S` (`S = diag(1/√max_j |K_ij|)`), adds the same static regularization
//! (`+δ_p` primal, `−δ_d` dual) to the diagonal, counts a pivot tiny relative to its row as
//! zero, and refines iteratively against the unregularized matrix (or the shifted one of
//! [`KktSolver::set_refinement_shift`]). Unlike it, it pivots: a structurally zero
//! diagonal meets a 2×2 pivot rather than only the static regularization.

use std::collections::HashMap;
use std::ops::Range;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMatRef;
use faer::sparse::linalg::amd;

use super::refine::{
    Equilibrated, Equilibration, count_pivot, set_dual_entries, static_regularization,
};
use super::{Inertia, KktError, KktPattern, KktSolver};

/// Bunch–Kaufman's pivot threshold (1 + √17)/8, which minimizes the bound on element growth.
const ALPHA: f64 = 0.640_388_203_202_208;

/// A stage's local graph (adjacency lists of its unknowns and border rows) and dual flags:
/// what its elimination order depends on.
type StageShape = (Vec<Vec<usize>>, Vec<bool>);

/// Analysed shape of one stage.
#[derive(Debug, Clone)]
struct Stage {
    /// Unknowns of the stage (pivoted here).
    n: usize,
    /// Border rows: unknowns of the next stage coupled to this one.
    r: usize,
    /// First global column id of the stage block (`n + r` columns).
    col0: usize,
    /// First factor position of the stage's unknowns.
    pos0: usize,
    /// Offset of the stage block in the buffer.
    base: usize,
    /// Length of the stage block, `(n + r)(n + r + 1)/2`.
    len: usize,
    /// The border's original rows in `Factor::border`.
    border: Range<usize>,
    /// The stage's Schur-complement transfers into the next stage.
    transfer: Range<usize>,
}

/// The factor and everything its numeric factorization and substitutions need.
#[derive(Debug, Clone)]
struct Factor {
    stages: Vec<Stage>,
    /// Every stage block, lower triangle packed by columns: column `c` of stage `s` (global
    /// id `g = col0 + c`) holds rows `c..n + r` from `base + col_off[g]`.
    buf: Vec<f64>,
    /// Offset of every column's diagonal within its stage block.
    col_off: Vec<usize>,
    /// Upper bound (stage-local row) of the last nonzero of every column; entries below it
    /// are zero.
    hi: Vec<usize>,
    /// `hi` right after the scatter (the structure of the stage before elimination).
    init_hi: Vec<usize>,
    /// Buffer index of every slot of the pattern.
    slot_dst: Vec<usize>,
    /// Buffer index pairs of the Schur-complement transfers (border block of stage k into
    /// stage k + 1), grouped by stage.
    transfer_src: Vec<usize>,
    transfer_dst: Vec<usize>,
    /// Original row of every border row, grouped by stage.
    border: Vec<usize>,
    /// Original row of every factor position before pivoting (the analysed order).
    init_perm: Vec<usize>,
    /// Original row of every factor position after the last factorization's interchanges.
    perm: Vec<usize>,
    /// Buffer index of the diagonal of every factor position (analysed order).
    diag_dst: Vec<usize>,
    /// Static regularization of every factor position (analysed order).
    reg: Vec<f64>,
    /// Block diagonal D: `d` its diagonal, `e[p]` the off-diagonal of a 2×2 pivot that
    /// starts at position `p` (0 elsewhere), `two[p]` whether `p` starts a 2×2 pivot.
    d: Vec<f64>,
    e: Vec<f64>,
    two: Vec<bool>,
    /// Work vectors: `z` the factor-order vector of the substitutions, the others one stage
    /// long.
    z: Vec<f64>,
    t: Vec<f64>,
    /// Work vectors of the elimination, one stage block long.
    w1: Vec<f64>,
    w2: Vec<f64>,
    l1: Vec<f64>,
    l2: Vec<f64>,
    /// Number of 2×2 pivots of the last factorization.
    two_by_two: usize,
    /// Multiply-adds of the updates of the last factorization.
    updates: u64,
}

/// Stage-structured block LDLᵀ KKT solver with Bunch–Kaufman pivoting inside the stages
/// (see the [module documentation](self)). Needs a pattern with stages
/// ([`KktPattern::with_stages`]) whose entries couple stages at most one apart. All
/// memory is allocated in [`KktSolver::new`].
#[derive(Debug, Clone)]
pub struct BlockLdl {
    pattern: KktPattern,
    f: Factor,
    /// The equilibrated values `S K S` of the last factorization.
    values: Vec<f64>,
    row_max: Vec<f64>,
    /// The symmetric scaling S of the last factorization, the refinement against `S K S`
    /// and the solve in the original units.
    eq: Equilibrated,
    max_abs: f64,
    factored: bool,
}

impl BlockLdl {
    /// Fixes the relative residual at which iterative refinement stops, in place of the
    /// default rule (10⁻² δ_d, the static dual regularization: 10⁻¹² by default); `None` returns to the rule. The residual
    /// is `‖rhs − K v‖∞ / (‖rhs‖∞ + max|K| ‖v‖∞)`; `Some(0.0)` refines as long as a step
    /// cuts it by a tenth.
    pub fn set_refinement_tolerance(&mut self, tolerance: Option<f64>) {
        self.eq.fix_refinement_tolerance(tolerance);
    }

    /// Number of stages (one more than the largest stage index of the pattern).
    pub fn num_stages(&self) -> usize {
        self.f.stages.len()
    }

    /// The largest number of unknowns of one stage (the order of the largest dense `S_k`).
    pub fn max_stage_dim(&self) -> usize {
        self.f.stages.iter().map(|s| s.n).max().unwrap_or(0)
    }

    /// The largest border: unknowns of a stage coupled to the stage before it (the order of
    /// the Schur-complement update passed from stage to stage).
    pub fn max_border_dim(&self) -> usize {
        self.f.stages.iter().map(|s| s.r).max().unwrap_or(0)
    }

    /// Number of `f64` of the dense stage blocks (lower triangles with their border rows).
    pub fn storage_len(&self) -> usize {
        self.f.buf.len()
    }

    /// Number of 2×2 pivots of the last factorization.
    pub fn two_by_two_pivots(&self) -> usize {
        self.f.two_by_two
    }

    /// Number of multiply-adds of the Schur-complement updates of the last factorization
    /// (a 2×2 pivot's update counts two per entry): the arithmetic the dense kernels did.
    pub fn update_count(&self) -> u64 {
        self.f.updates
    }
}

/// Allocates a zeroed vector, reporting failure as [`KktError::OutOfMemory`].
fn zeros<T: Clone>(len: usize, zero: T, what: &str) -> Result<Vec<T>, KktError> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|e| KktError::OutOfMemory(format!("{what} ({len} entries): {e}")))?;
    v.resize(len, zero);
    Ok(v)
}

/// Approximate minimum degree order of a small graph given by adjacency lists (no self
/// loops needed): `order[new] = old`.
fn amd_order(adj: &[Vec<usize>]) -> Result<Vec<usize>, KktError> {
    let n = adj.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::new();
    col_ptr.push(0);
    for (j, list) in adj.iter().enumerate() {
        row_idx.extend(list.iter().copied().filter(|&i| i < j));
        row_idx.push(j);
        col_ptr.push(row_idx.len());
    }
    let mut fwd = vec![0usize; n];
    let mut inv = vec![0usize; n];
    let structure = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
    let mut mem = MemBuffer::try_new(amd::order_scratch::<usize>(n, row_idx.len()))
        .map_err(|e| KktError::OutOfMemory(format!("{e:?}")))?;
    amd::order(
        &mut fwd,
        &mut inv,
        structure,
        amd::Control::default(),
        MemStack::new(&mut mem),
    )
    .map_err(|e| KktError::Analysis(format!("stage ordering: {e:?}")))?;
    Ok(fwd)
}

/// Stages whose compressed graph has at most this many nodes are ordered by greedy minimum
/// fill (cubic in the nodes, and a little less fill than AMD on the hopper's stages: 6%
/// fewer multiply-adds under implicit Euler, 18% under Hermite–Simpson), larger ones by AMD.
const MIN_FILL_NODES: usize = 256;

/// Greedy minimum-fill order of a small graph: repeatedly the node whose elimination adds
/// the fewest entries (`weight[a] · weight[b]` for every new edge between neighbours `a`,
/// `b`; ties by the weighted degree, then the index), the nodes marked `last` after all
/// others in index order. `order[new] = old`.
fn min_fill_order(adj: &[Vec<usize>], weight: &[usize], last: &[bool]) -> Vec<usize> {
    let m = adj.len();
    let words = m.div_ceil(64);
    let set = |bits: &mut [u64], i: usize| bits[i / 64] |= 1 << (i % 64);
    let mut bits = vec![0u64; m * words];
    for (a, list) in adj.iter().enumerate() {
        for &b in list {
            set(&mut bits[a * words..(a + 1) * words], b);
        }
    }
    let (mut alive, mut heavy) = (vec![0u64; words], vec![0u64; words]);
    for (v, &w) in weight.iter().enumerate() {
        set(&mut alive, v);
        if w > 1 {
            set(&mut heavy, v);
        }
    }
    let members = |row: &[u64]| -> Vec<usize> {
        let mut out = Vec::new();
        for (w, &word) in row.iter().enumerate() {
            let mut x = word;
            while x != 0 {
                out.push(64 * w + x.trailing_zeros() as usize);
                x &= x - 1;
            }
        }
        out
    };
    // Neighbours of v among the live nodes.
    let neighbours = |bits: &[u64], alive: &[u64], v: usize| -> Vec<u64> {
        let mut nb: Vec<u64> = (0..words).map(|w| bits[v * words + w] & alive[w]).collect();
        nb[v / 64] &= !(1 << (v % 64));
        nb
    };
    let weighted = |row: &[u64], heavy: &[u64]| -> usize {
        row.iter()
            .zip(heavy)
            .map(|(&x, &h)| (x.count_ones() + (x & h).count_ones()) as usize)
            .sum()
    };
    let mut order = Vec::with_capacity(m);
    let mut missing = vec![0u64; words];
    loop {
        let mut best: Option<(usize, usize, usize)> = None;
        for v in 0..m {
            if alive[v / 64] >> (v % 64) & 1 == 0 || last[v] {
                continue;
            }
            let nb = neighbours(&bits, &alive, v);
            // Each missing edge between two neighbours, weighted, counted from both ends.
            let mut fill = 0;
            for a in members(&nb) {
                for w in 0..words {
                    missing[w] = nb[w] & !bits[a * words + w];
                }
                missing[a / 64] &= !(1 << (a % 64));
                fill += weight[a] * weighted(&missing, &heavy);
            }
            let key = (fill / 2, weighted(&nb, &heavy), v);
            if best.is_none_or(|b| key < b) {
                best = Some(key);
            }
        }
        let Some((_, _, v)) = best else { break };
        let nb = neighbours(&bits, &alive, v);
        for a in members(&nb) {
            for w in 0..words {
                bits[a * words + w] |= nb[w];
            }
            bits[a * words + a / 64] &= !(1 << (a % 64));
        }
        alive[v / 64] &= !(1 << (v % 64));
        order.push(v);
    }
    order.extend((0..m).filter(|&v| alive[v / 64] >> (v % 64) & 1 == 1));
    order
}

/// The elimination order of a stage's `n = dual.len()` unknowns (local indices) from the
/// stage's graph `graph` (its unknowns `0..n`, then the border rows `n..`, which stay last;
/// adjacency lists sorted, without duplicates).
///
/// Every dual row is matched, where possible, to a distinct primal neighbour (maximum
/// bipartite matching by augmenting paths, rows and candidates taken by increasing
/// degree), each matched pair is ordered as one node (by minimum fill, see
/// [`MIN_FILL_NODES`], or approximate minimum degree), and a pair is expanded as its
/// primal followed by its dual: the 2×2 pivot that a dual row with a tiny diagonal needs
/// then sits on consecutive positions, and Bunch–Kaufman rarely has to interchange distant
/// rows (which would spread the fill).
fn order_stage(graph: &[Vec<usize>], dual: &[bool]) -> Result<Vec<usize>, KktError> {
    const NONE: usize = usize::MAX;
    let n = dual.len();
    let degree = |a: usize| graph[a].len();
    // Maximum matching of dual rows to primal neighbours of the stage (Kuhn).
    let candidates: Vec<Vec<usize>> = (0..n)
        .map(|a| {
            let mut c: Vec<usize> = if dual[a] {
                graph[a]
                    .iter()
                    .copied()
                    .filter(|&b| b < n && !dual[b])
                    .collect()
            } else {
                Vec::new()
            };
            c.sort_by_key(|&b| (degree(b), b));
            c
        })
        .collect();
    let mut rows: Vec<usize> = (0..n).filter(|&a| dual[a]).collect();
    rows.sort_by_key(|&a| (candidates[a].len(), degree(a), a));
    let mut mate = vec![NONE; n]; // mate[primal] = dual, mate[dual] = primal
    let mut seen = vec![usize::MAX; n];
    for (stamp, &row) in rows.iter().enumerate() {
        // Iterative depth-first search for an augmenting path from `row`.
        let mut stack: Vec<(usize, usize)> = vec![(row, 0)];
        while let Some(&mut (r, ref mut next)) = stack.last_mut() {
            if let Some(&p) = candidates[r].get(*next) {
                *next += 1;
                if seen[p] == stamp {
                    continue;
                }
                seen[p] = stamp;
                if mate[p] == NONE {
                    // Augment along the stack.
                    let mut p = p;
                    while let Some((r, _)) = stack.pop() {
                        let previous = mate[r];
                        mate[r] = p;
                        mate[p] = r;
                        p = previous;
                    }
                    break;
                }
                stack.push((mate[p], 0));
            } else {
                stack.pop();
            }
        }
    }
    // Compressed graph: one node per matched pair, per unmatched unknown, per border row.
    let total = graph.len();
    let mut group = vec![NONE; total];
    let mut members: Vec<[usize; 2]> = Vec::with_capacity(total);
    for a in 0..total {
        if group[a] != NONE {
            continue;
        }
        let partner = if a < n { mate[a] } else { NONE };
        let g = members.len();
        group[a] = g;
        if partner != NONE {
            group[partner] = g;
            let (p, d) = if dual[a] { (partner, a) } else { (a, partner) };
            members.push([p, d]);
        } else {
            members.push([a, NONE]);
        }
    }
    let mut compressed: Vec<Vec<usize>> = vec![Vec::new(); members.len()];
    for (a, list) in graph.iter().enumerate() {
        for &b in list {
            let (ga, gb) = (group[a], group[b]);
            if ga != gb {
                compressed[ga].push(gb);
            }
        }
    }
    for list in &mut compressed {
        list.sort_unstable();
        list.dedup();
    }
    let mut order = Vec::with_capacity(n);
    let groups = if members.len() <= MIN_FILL_NODES {
        let weight: Vec<usize> = members
            .iter()
            .map(|m| m.iter().filter(|&&a| a != NONE).count())
            .collect();
        let border: Vec<bool> = members.iter().map(|m| m[0] >= n).collect();
        min_fill_order(&compressed, &weight, &border)
    } else {
        amd_order(&compressed)?
    };
    for g in groups {
        for &a in &members[g] {
            if a < n {
                order.push(a);
            }
        }
    }
    Ok(order)
}

impl KktSolver for BlockLdl {
    fn new(pattern: &KktPattern) -> Result<Self, KktError> {
        let dim = pattern.dim();
        let stage_of = pattern.stages().ok_or_else(|| {
            KktError::Analysis(
                "BlockLdl needs the stage of every row (KktPattern::with_stages)".into(),
            )
        })?;
        let (ptr, rows) = (pattern.col_ptr(), pattern.row_idx());
        for j in 0..dim {
            for &i in &rows[ptr[j]..ptr[j + 1]] {
                if stage_of[i].abs_diff(stage_of[j]) > 1 {
                    return Err(KktError::Analysis(format!(
                        "entry ({i}, {j}) couples stage {} to stage {}: BlockLdl needs every \
                         entry within one stage or between neighbouring stages",
                        stage_of[i], stage_of[j]
                    )));
                }
            }
        }
        let num_stages = stage_of.iter().max().map_or(0, |&s| s + 1);
        // Symmetric adjacency (both triangles, no diagonal).
        let mut degree = vec![0usize; dim];
        for j in 0..dim {
            for &i in &rows[ptr[j]..ptr[j + 1]] {
                if i != j {
                    degree[i] += 1;
                    degree[j] += 1;
                }
            }
        }
        let mut adj_ptr = vec![0usize; dim + 1];
        for i in 0..dim {
            adj_ptr[i + 1] = adj_ptr[i] + degree[i];
        }
        let mut fill = adj_ptr.clone();
        let mut adj = vec![0usize; adj_ptr[dim]];
        for j in 0..dim {
            for &i in &rows[ptr[j]..ptr[j + 1]] {
                if i != j {
                    adj[fill[i]] = j;
                    fill[i] += 1;
                    adj[fill[j]] = i;
                    fill[j] += 1;
                }
            }
        }
        let neighbours = |i: usize| &adj[adj_ptr[i]..adj_ptr[i + 1]];
        let mut members = vec![Vec::new(); num_stages];
        for (i, &s) in stage_of.iter().enumerate() {
            members[s].push(i);
        }
        // Border membership: a row of stage s + 1 coupled to stage s.
        let mut in_border = vec![false; dim];
        for i in 0..dim {
            if stage_of[i] > 0 && neighbours(i).iter().any(|&j| stage_of[j] < stage_of[i]) {
                in_border[i] = true;
            }
        }
        // Order every stage; `pos_of[i]` is the position of row i within its stage.
        const NONE: usize = usize::MAX;
        let mut pos_of = vec![NONE; dim];
        let mut local = vec![NONE; dim];
        let mut borders: Vec<Vec<usize>> = Vec::with_capacity(num_stages);
        let mut orders: Vec<Vec<usize>> = Vec::with_capacity(num_stages);
        let mut known: HashMap<StageShape, Vec<usize>> = HashMap::new();
        for s in 0..num_stages {
            let nodes = &members[s];
            let border: Vec<usize> = members
                .get(s + 1)
                .map(|next| next.iter().copied().filter(|&i| in_border[i]).collect())
                .unwrap_or_default();
            let n = nodes.len();
            for (a, &i) in nodes.iter().chain(&border).enumerate() {
                local[i] = a;
            }
            let mut graph: Vec<Vec<usize>> = vec![Vec::new(); n + border.len()];
            for (a, &i) in nodes.iter().enumerate() {
                for &j in neighbours(i) {
                    let b = local[j];
                    if b != NONE && b != a {
                        graph[a].push(b);
                        graph[b].push(a);
                    }
                }
            }
            // The previous stage's update fills this stage's own border rows densely, and
            // its elimination fills the border towards the next stage.
            let incoming: Vec<usize> = (0..n).filter(|&a| in_border[nodes[a]]).collect();
            for (x, &a) in incoming.iter().enumerate() {
                for &b in &incoming[..x] {
                    graph[a].push(b);
                    graph[b].push(a);
                }
            }
            for a in n..n + border.len() {
                for b in n..a {
                    graph[a].push(b);
                    graph[b].push(a);
                }
            }
            let dual_local: Vec<bool> = nodes.iter().map(|&i| pattern.dual_rows()[i]).collect();
            for list in &mut graph {
                list.sort_unstable();
                list.dedup();
            }
            // Stages of the same local structure (every interior knot of a phase) share
            // their order.
            let key = (graph, dual_local);
            let local_order = match known.get(&key) {
                Some(order) => order.clone(),
                None => {
                    let order = order_stage(&key.0, &key.1)?;
                    known.insert(key, order.clone());
                    order
                }
            };
            let order: Vec<usize> = local_order.into_iter().map(|a| nodes[a]).collect();
            for (p, &i) in order.iter().enumerate() {
                pos_of[i] = p;
            }
            for &i in nodes.iter().chain(&border) {
                local[i] = NONE;
            }
            borders.push(border);
            orders.push(order);
        }
        // Border index of every border row (within the border of the stage before it).
        let mut border_index = vec![NONE; dim];
        for border in &borders {
            for (b, &i) in border.iter().enumerate() {
                border_index[i] = b;
            }
        }
        // Storage: stage blocks of n + r columns, lower triangles packed by columns.
        let mut stages = Vec::with_capacity(num_stages);
        let (mut col0, mut pos0, mut base, mut border0) = (0usize, 0usize, 0usize, 0usize);
        let mut col_off = Vec::new();
        for s in 0..num_stages {
            let (n, r) = (members[s].len(), borders[s].len());
            let nn = n + r;
            let mut off = 0usize;
            for c in 0..nn {
                col_off.push(off);
                off += nn - c;
            }
            stages.push(Stage {
                n,
                r,
                col0,
                pos0,
                base,
                len: off,
                border: border0..border0 + r,
                transfer: 0..0,
            });
            col0 += nn;
            pos0 += n;
            base = base
                .checked_add(off)
                .ok_or_else(|| KktError::OutOfMemory("stage blocks overflow usize".into()))?;
            border0 += r;
        }
        let total_cols = col0;
        let index = |stages: &[Stage], s: usize, row: usize, col: usize| -> usize {
            let st = &stages[s];
            st.base + col_off[st.col0 + col] + row - col
        };
        // Every column's structural last row: the diagonal, the scatter, the transfers.
        let mut init_hi: Vec<usize> = Vec::with_capacity(total_cols);
        for st in &stages {
            init_hi.extend(0..st.n);
            init_hi.extend(std::iter::repeat_n(st.n + st.r - 1, st.r));
        }
        // Scatter map.
        let mut slot_dst = vec![0usize; pattern.nnz()];
        for j in 0..dim {
            for (p, &i) in rows.iter().enumerate().take(ptr[j + 1]).skip(ptr[j]) {
                let (si, sj) = (stage_of[i], stage_of[j]);
                let (s, row, col) = if si == sj {
                    let (a, b) = (pos_of[i], pos_of[j]);
                    (si, a.max(b), a.min(b))
                } else {
                    let (u, v) = if si < sj { (i, j) } else { (j, i) };
                    let s = stage_of[u];
                    (s, stages[s].n + border_index[v], pos_of[u])
                };
                let g = stages[s].col0 + col;
                init_hi[g] = init_hi[g].max(row);
                slot_dst[p] = index(&stages, s, row, col);
            }
        }
        // Schur-complement transfers: border block of stage s into stage s + 1.
        let mut transfer_src = Vec::new();
        let mut transfer_dst = Vec::new();
        for s in 0..num_stages {
            let start = transfer_src.len();
            let (n, border) = (stages[s].n, &borders[s]);
            for b in 0..border.len() {
                for a in b..border.len() {
                    let (pa, pb) = (pos_of[border[a]], pos_of[border[b]]);
                    let (row, col) = (pa.max(pb), pa.min(pb));
                    transfer_src.push(index(&stages, s, n + a, n + b));
                    transfer_dst.push(index(&stages, s + 1, row, col));
                    let g = stages[s + 1].col0 + col;
                    init_hi[g] = init_hi[g].max(row);
                }
            }
            stages[s].transfer = start..transfer_src.len();
        }
        let border: Vec<usize> = borders.concat();
        let init_perm: Vec<usize> = orders.concat();
        let mut diag_dst = Vec::with_capacity(dim);
        for (s, st) in stages.iter().enumerate() {
            for p in 0..st.n {
                diag_dst.push(index(&stages, s, p, p));
            }
        }
        let reg = init_perm
            .iter()
            .map(|&i| static_regularization(pattern.dual_rows()[i]))
            .collect();
        let max_block = stages.iter().map(|s| s.n + s.r).max().unwrap_or(0);
        let buf = zeros(base, 0.0, "BlockLdl stage blocks")?;
        Ok(Self {
            pattern: pattern.clone(),
            f: Factor {
                stages,
                buf,
                col_off,
                hi: init_hi.clone(),
                init_hi,
                slot_dst,
                transfer_src,
                transfer_dst,
                border,
                perm: init_perm.clone(),
                init_perm,
                diag_dst,
                reg,
                d: vec![0.0; dim],
                e: vec![0.0; dim],
                two: vec![false; dim],
                z: vec![0.0; dim],
                t: vec![0.0; max_block],
                w1: vec![0.0; max_block],
                w2: vec![0.0; max_block],
                l1: vec![0.0; max_block],
                l2: vec![0.0; max_block],
                two_by_two: 0,
                updates: 0,
            },
            values: vec![0.0; pattern.nnz()],
            row_max: vec![0.0; dim],
            eq: Equilibrated::regularized(dim, Equilibration::OnePass),
            max_abs: 0.0,
            factored: false,
        })
    }

    fn factor(&mut self, values: &[f64]) -> Result<Inertia, KktError> {
        // Symmetric equilibration S K S with S = diag(1/√max_j |K_ij|), as SparseLdl does
        // (the inertia is that of K): scaled once into the refinement's copy, the largest
        // entry of every scaled row (for the zero-pivot test) and the stage blocks.
        self.eq
            .start_factor(&self.pattern, values, &mut self.row_max)?;
        self.f.clear();
        self.max_abs =
            self.eq
                .scale_matrix(&self.pattern, values, &mut self.values, &mut self.row_max);
        for (&x, &dst) in self.values.iter().zip(&self.f.slot_dst) {
            self.f.buf[dst] = x;
        }
        let (inertia, ok) = self.f.factor(self.pattern.dual_rows(), &self.row_max);
        self.factored = ok && inertia.zero == 0;
        Ok(inertia)
    }

    fn refinement_steps(&self) -> usize {
        self.eq.refinement_steps()
    }

    fn set_dual_regularization(&mut self, delta: f64) {
        let dual = self.pattern.dual_rows();
        set_dual_entries(
            &mut self.f.reg,
            self.f.init_perm.iter().map(|&i| dual[i]),
            delta,
        );
        self.eq.follow_regularization(delta);
    }

    fn set_refinement_shift(&mut self, shift: &[f64]) -> Result<(), KktError> {
        self.eq.set_shift(shift)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<f64, KktError> {
        let f = &mut self.f;
        self.eq.solve(
            &self.pattern,
            &self.values,
            self.max_abs,
            self.factored,
            rhs,
            &mut |v| f.backsolve(v),
        )
    }
}

/// One stage block during its elimination: packed lower columns `a` (column `c` from
/// `off[c]`), the bound `hi[c]` of every column's last nonzero row, `n` pivoted columns.
struct Block<'a> {
    a: &'a mut [f64],
    off: &'a [usize],
    hi: &'a mut [usize],
    n: usize,
}

impl Block<'_> {
    /// Index of entry (i, c), `i ≥ c`.
    #[inline]
    fn at(&self, i: usize, c: usize) -> usize {
        self.off[c] + i - c
    }

    /// The last row `≤ hi[c]` of column c with a nonzero below the diagonal (`c` if none),
    /// or of columns c and c + 1 below row c + 1 (`c + 1` if none) for a 2×2 pivot.
    fn last_nonzero(&self, c: usize, width: usize) -> usize {
        let first = c + width - 1;
        let mut h = first;
        for col in c..c + width {
            let top = self.hi[col];
            let start = self.off[col] + first + 1 - col;
            let seg = &self.a[start..start + top.saturating_sub(first)];
            if let Some(q) = seg.iter().rposition(|&v| v != 0.0) {
                h = h.max(first + 1 + q);
            }
        }
        h
    }

    /// Largest off-diagonal magnitude of row/column `r` in the unpivoted part `j..n`
    /// (excluding the diagonal).
    fn row_max(&self, j: usize, r: usize) -> f64 {
        let mut m = 0.0f64;
        for c in j..r {
            if self.hi[c] >= r {
                let v = self.a[self.at(r, c)].abs();
                if v > m {
                    m = v;
                }
            }
        }
        let top = self.hi[r].min(self.n - 1);
        let start = self.off[r] + 1;
        for &v in &self.a[start..start + top.saturating_sub(r)] {
            if v.abs() > m {
                m = v.abs();
            }
        }
        m
    }

    /// Interchanges rows and columns `k < p < n` of the symmetric block (the already
    /// computed columns of L included, so that one permutation describes the factor).
    fn swap(&mut self, k: usize, p: usize) {
        for c in 0..k {
            if self.hi[c] >= k {
                let (x, y) = (self.at(k, c), self.at(p, c));
                self.a.swap(x, y);
                if self.hi[c] < p {
                    self.hi[c] = p;
                }
            }
        }
        let (x, y) = (self.off[k], self.off[p]);
        self.a.swap(x, y);
        for c in k + 1..p {
            let (x, y) = (self.at(c, k), self.at(p, c));
            self.a.swap(x, y);
            if self.hi[c] < p {
                self.hi[c] = p;
            }
        }
        let h = self.hi[k].max(self.hi[p]).max(p);
        for i in p + 1..=h {
            let (x, y) = (self.at(i, k), self.at(i, p));
            self.a.swap(x, y);
        }
        self.hi[k] = h;
        self.hi[p] = h;
    }
}

impl Factor {
    /// Clears what the last factorization left in the stage blocks (the rows up to every
    /// column's bound) and restores the structural bounds, so that the matrix can be
    /// scattered into them.
    fn clear(&mut self) {
        for st in &self.stages {
            for c in 0..st.n + st.r {
                let g = st.col0 + c;
                let start = st.base + self.col_off[g];
                self.buf[start..start + self.hi[g] - c + 1].fill(0.0);
                self.hi[g] = self.init_hi[g];
            }
        }
    }

    /// Factors the equilibrated matrix scattered into the stage blocks, stage by stage.
    /// Returns the inertia and whether the factorization ran to the end (no exactly zero
    /// or non-finite pivot).
    fn factor(&mut self, dual: &[bool], row_max: &[f64]) -> (Inertia, bool) {
        let mut inertia = Inertia::default();
        self.perm.copy_from_slice(&self.init_perm);
        self.two.fill(false);
        self.e.fill(0.0);
        self.two_by_two = 0;
        self.updates = 0;
        let dim = self.d.len();
        for k in 0..self.stages.len() {
            let st = self.stages[k].clone();
            let nn = st.n + st.r;
            let cols = st.col0..st.col0 + nn;
            for p in st.pos0..st.pos0 + st.n {
                self.buf[self.diag_dst[p]] += self.reg[p];
            }
            if k > 0 {
                for q in self.stages[k - 1].transfer.clone() {
                    self.buf[self.transfer_dst[q]] += self.buf[self.transfer_src[q]];
                }
            }
            let mut block = Block {
                a: &mut self.buf[st.base..st.base + st.len],
                off: &self.col_off[cols.clone()],
                hi: &mut self.hi[cols],
                n: st.n,
            };
            let positions = st.pos0..st.pos0 + st.n;
            let result = eliminate(
                &mut block,
                &mut self.perm[positions.clone()],
                &mut self.d[positions.clone()],
                &mut self.e[positions.clone()],
                &mut self.two[positions],
                &mut Work {
                    w1: &mut self.w1,
                    w2: &mut self.w2,
                    l1: &mut self.l1,
                    l2: &mut self.l2,
                },
                dual,
                row_max,
                &mut inertia,
                &mut self.updates,
            );
            self.two_by_two += self.two[st.pos0..st.pos0 + st.n]
                .iter()
                .filter(|&&t| t)
                .count();
            if let Err(consumed) = result {
                // Cannot continue; what is left counts as zero.
                inertia.zero += dim - st.pos0 - consumed;
                return (inertia, false);
            }
        }
        (inertia, true)
    }

    /// Forward, block-diagonal and backward substitution in place (original order).
    fn backsolve(&mut self, v: &mut [f64]) {
        for st in &self.stages {
            let nn = st.n + st.r;
            let t = &mut self.t[..nn];
            for (x, &i) in t.iter_mut().zip(&self.perm[st.pos0..st.pos0 + st.n]) {
                *x = v[i];
            }
            t[st.n..].fill(0.0);
            for j in 0..st.n {
                let tj = t[j];
                let h = self.hi[st.col0 + j];
                if tj != 0.0 && h > j {
                    let start = st.base + self.col_off[st.col0 + j] + 1;
                    axpy(&mut t[j + 1..=h], &self.buf[start..start + h - j], tj);
                }
            }
            for (&i, &x) in self.border[st.border.clone()].iter().zip(&t[st.n..]) {
                v[i] += x;
            }
            self.z[st.pos0..st.pos0 + st.n].copy_from_slice(&t[..st.n]);
        }
        let mut p = 0;
        let dim = self.z.len();
        while p < dim {
            if self.two[p] {
                let (a, b, c) = (self.d[p], self.e[p], self.d[p + 1]);
                let det = a * c - b * b;
                let (x, y) = (self.z[p], self.z[p + 1]);
                self.z[p] = (c * x - b * y) / det;
                self.z[p + 1] = (a * y - b * x) / det;
                p += 2;
            } else {
                self.z[p] /= self.d[p];
                p += 1;
            }
        }
        for st in self.stages.iter().rev() {
            let nn = st.n + st.r;
            let t = &mut self.t[..nn];
            t[..st.n].copy_from_slice(&self.z[st.pos0..st.pos0 + st.n]);
            for (x, &i) in t[st.n..].iter_mut().zip(&self.border[st.border.clone()]) {
                *x = v[i];
            }
            for j in (0..st.n).rev() {
                let h = self.hi[st.col0 + j];
                if h > j {
                    let start = st.base + self.col_off[st.col0 + j] + 1;
                    let col = &self.buf[start..start + h - j];
                    t[j] -= dot(col, &t[j + 1..=h]);
                }
            }
            for (&i, &x) in self.perm[st.pos0..st.pos0 + st.n].iter().zip(t.iter()) {
                v[i] = x;
            }
        }
    }
}

/// `Σ a_i b_i` with four partial sums (vectorizable).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for q in 0..4 {
            acc[q] += x[q] * y[q];
        }
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// The sign count of a 2×2 pivot `[[a, b], [b, c]]` of rows `rows` (original indices):
/// its two eigenvalues counted as pivots of the pair (dual only if both rows are; tiny
/// relative to the larger of the two rows' maxima). The eigenvalue of larger magnitude is
/// `(a + c)/2 ± √(((a − c)/2)² + b²)` with the sign of `a + c`, the other one the
/// determinant divided by it (no cancellation when `|a + c| ≫ |det|`).
fn count_two_by_two(
    inertia: &mut Inertia,
    (a, b, c): (f64, f64, f64),
    rows: (usize, usize),
    dual: &[bool],
    row_max: &[f64],
) {
    let mean = 0.5 * (a + c);
    let radius = (0.5 * (a - c)).hypot(b);
    let big = if mean >= 0.0 {
        mean + radius
    } else {
        mean - radius
    };
    let small = if big != 0.0 {
        (a * c - b * b) / big
    } else {
        0.0
    };
    let is_dual = dual[rows.0] && dual[rows.1];
    let scale = row_max[rows.0].max(row_max[rows.1]);
    for lambda in [small, big] {
        count_pivot(inertia, lambda, is_dual, scale);
    }
}

/// `dst −= t · src` (equal lengths), four entries per step so that short columns run
/// vectorized with at most three entries left over.
#[inline]
fn axpy(dst: &mut [f64], src: &[f64], t: f64) {
    let mut d4 = dst.chunks_exact_mut(4);
    let mut s4 = src.chunks_exact(4);
    for (d, s) in (&mut d4).zip(&mut s4) {
        d[0] -= s[0] * t;
        d[1] -= s[1] * t;
        d[2] -= s[2] * t;
        d[3] -= s[3] * t;
    }
    for (x, &y) in d4.into_remainder().iter_mut().zip(s4.remainder()) {
        *x -= y * t;
    }
}

/// `dst −= t1 · s1 + t2 · s2` (equal lengths), as [`axpy`].
#[inline]
fn axpy2(dst: &mut [f64], s1: &[f64], t1: f64, s2: &[f64], t2: f64) {
    let mut d4 = dst.chunks_exact_mut(4);
    let mut a4 = s1.chunks_exact(4);
    let mut b4 = s2.chunks_exact(4);
    for ((d, a), b) in (&mut d4).zip(&mut a4).zip(&mut b4) {
        d[0] -= a[0] * t1 + b[0] * t2;
        d[1] -= a[1] * t1 + b[1] * t2;
        d[2] -= a[2] * t1 + b[2] * t2;
        d[3] -= a[3] * t1 + b[3] * t2;
    }
    for ((x, &y), &z) in d4
        .into_remainder()
        .iter_mut()
        .zip(a4.remainder())
        .zip(b4.remainder())
    {
        *x -= y * t1 + z * t2;
    }
}

/// Work vectors of one stage elimination (one stage block long).
struct Work<'a> {
    w1: &'a mut [f64],
    w2: &'a mut [f64],
    l1: &'a mut [f64],
    l2: &'a mut [f64],
}

/// Bunch–Kaufman LDLᵀ of the first `block.n` columns of a stage block (pivots chosen among
/// them only; the border rows below are updated along, leaving the Schur complement
/// `−B S⁻¹ Bᵀ` in the border block). Records the pivots in `d`, `e`, `two`, the
/// interchanges in `perm`, counts the inertia and the multiply-adds. Stops at an exactly
/// zero or non-finite pivot (or 2×2 determinant) and then returns the number of positions
/// counted so far, the failed pivot included.
///
/// Right-looking, with the sparsity the stage ordering leaves: a pivot's update runs over
/// the rows up to its column's last nonzero and skips the columns its multiplier misses.
#[allow(clippy::too_many_arguments)]
fn eliminate(
    block: &mut Block<'_>,
    perm: &mut [usize],
    d: &mut [f64],
    e: &mut [f64],
    two: &mut [bool],
    work: &mut Work<'_>,
    dual: &[bool],
    row_max: &[f64],
    inertia: &mut Inertia,
    updates: &mut u64,
) -> Result<(), usize> {
    let n = block.n;
    let mut j = 0;
    while j < n {
        // Pivot choice (Bunch–Kaufman, LAPACK's dsytf2 with the search limited to the
        // stage's own rows).
        let akk = block.a[block.off[j]].abs();
        let top = block.hi[j].min(n - 1);
        let start = block.off[j] + 1;
        let mut colmax = 0.0f64;
        for &v in &block.a[start..start + top.saturating_sub(j)] {
            let v = v.abs();
            if v > colmax {
                colmax = v;
            }
        }
        let (size, kp) = if colmax == 0.0 || akk >= ALPHA * colmax {
            (1, j)
        } else {
            let imax = j
                + 1
                + block.a[start..start + top - j]
                    .iter()
                    .position(|v| v.abs() == colmax)
                    .unwrap_or(0);
            let rowmax = block.row_max(j, imax);
            if akk * rowmax >= ALPHA * colmax * colmax {
                (1, j)
            } else if block.a[block.off[imax]].abs() >= ALPHA * rowmax {
                (1, imax)
            } else {
                (2, imax)
            }
        };
        let kk = j + size - 1;
        if kp != kk {
            block.swap(kk, kp);
            perm.swap(kk, kp);
        }
        if size == 1 {
            let dj = block.a[block.off[j]];
            d[j] = dj;
            count_pivot(inertia, dj, dual[perm[j]], row_max[perm[j]]);
            if dj == 0.0 || !dj.is_finite() {
                return Err(j + 1);
            }
            let h = block.last_nonzero(j, 1);
            block.hi[j] = h;
            let len = h - j;
            let start = block.off[j] + 1;
            let inv = 1.0 / dj;
            for ((a, w), l) in block.a[start..start + len]
                .iter_mut()
                .zip(work.w1[..len].iter_mut())
                .zip(work.l1[..len].iter_mut())
            {
                *w = *a;
                *l = *a * inv;
                *a = *l;
            }
            // Look ahead: bring column j + 1 up to date with this pivot and, if Bunch–Kaufman
            // takes its diagonal as it stands, eliminate it as well and apply both pivots'
            // updates in one pass over the rest (rank 2: half the passes over the columns).
            if j + 1 < n {
                let j2 = j + 1;
                let t0 = if len > 0 { work.w1[0] } else { 0.0 };
                if t0 != 0.0 {
                    let dst = block.off[j2];
                    axpy(&mut block.a[dst..dst + len], &work.l1[..len], t0);
                    *updates += len as u64;
                    if block.hi[j2] < h {
                        block.hi[j2] = h;
                    }
                }
                let d2 = block.a[block.off[j2]];
                let top2 = block.hi[j2].min(n - 1);
                let s2 = block.off[j2] + 1;
                let colmax2 = block.a[s2..s2 + top2.saturating_sub(j2)]
                    .iter()
                    .fold(0.0f64, |m, v| if v.abs() > m { v.abs() } else { m });
                if (colmax2 == 0.0 || d2.abs() >= ALPHA * colmax2) && d2 != 0.0 && d2.is_finite() {
                    d[j2] = d2;
                    count_pivot(inertia, d2, dual[perm[j2]], row_max[perm[j2]]);
                    let h2 = block.last_nonzero(j2, 1);
                    block.hi[j2] = h2;
                    let len2 = h2 - j2;
                    let inv2 = 1.0 / d2;
                    for ((a, w), l) in block.a[s2..s2 + len2]
                        .iter_mut()
                        .zip(work.w2[..len2].iter_mut())
                        .zip(work.l2[..len2].iter_mut())
                    {
                        *w = *a;
                        *l = *a * inv2;
                        *a = *l;
                    }
                    // Both pivots' columns on the common rows j + 2..=big.
                    let big = h.max(h2).max(j2);
                    let m = big - j2;
                    work.w1[len..=m].fill(0.0);
                    work.l1[len..=m].fill(0.0);
                    work.w2[len2..m].fill(0.0);
                    work.l2[len2..m].fill(0.0);
                    for q in 0..m {
                        let (t1, t2) = (work.w1[q + 1], work.w2[q]);
                        if t1 == 0.0 && t2 == 0.0 {
                            continue;
                        }
                        let c = j2 + 1 + q;
                        let dst = block.off[c];
                        axpy2(
                            &mut block.a[dst..dst + m - q],
                            &work.l1[q + 1..=m],
                            t1,
                            &work.l2[q..m],
                            t2,
                        );
                        *updates += 2 * (m - q) as u64;
                        if block.hi[c] < big {
                            block.hi[c] = big;
                        }
                    }
                    j += 2;
                    continue;
                }
            }
            // One pivot: its rank-1 update (column j + 1 already done when it is a stage
            // column).
            let first = usize::from(j + 1 < n);
            let (w, l) = (&work.w1[..len], &work.l1[..len]);
            for q in first..len {
                let t = w[q];
                if t == 0.0 {
                    continue;
                }
                let c = j + 1 + q;
                let dst = block.off[c];
                axpy(&mut block.a[dst..dst + len - q], &l[q..], t);
                *updates += (len - q) as u64;
                if block.hi[c] < h {
                    block.hi[c] = h;
                }
            }
            j += 1;
        } else {
            let (a, b, c) = (
                block.a[block.off[j]],
                block.a[block.off[j] + 1],
                block.a[block.off[j + 1]],
            );
            count_two_by_two(inertia, (a, b, c), (perm[j], perm[j + 1]), dual, row_max);
            let det = a * c - b * b;
            if det == 0.0 || !det.is_finite() {
                return Err(j + 2);
            }
            d[j] = a;
            d[j + 1] = c;
            e[j] = b;
            two[j] = true;
            let h = block.last_nonzero(j, 2);
            block.hi[j] = h;
            block.hi[j + 1] = h;
            let len = h - j - 1;
            let (s1, s2) = (block.off[j] + 2, block.off[j + 1] + 1);
            let (w1, w2) = (&mut work.w1[..len], &mut work.w2[..len]);
            let (l1, l2) = (&mut work.l1[..len], &mut work.l2[..len]);
            let (ia, ib, ic) = (a / det, b / det, c / det);
            for (q, (w1, w2)) in w1.iter_mut().zip(w2.iter_mut()).enumerate() {
                let (x, y) = (block.a[s1 + q], block.a[s2 + q]);
                *w1 = x;
                *w2 = y;
                l1[q] = x * ic - y * ib;
                l2[q] = y * ia - x * ib;
                block.a[s1 + q] = l1[q];
                block.a[s2 + q] = l2[q];
            }
            // The pivot's off-diagonal lives in D: L has a zero there.
            block.a[block.off[j] + 1] = 0.0;
            for q in 0..len {
                let (t1, t2) = (w1[q], w2[q]);
                if t1 == 0.0 && t2 == 0.0 {
                    continue;
                }
                let col = j + 2 + q;
                let dst = block.off[col];
                axpy2(&mut block.a[dst..dst + len - q], &l1[q..], t1, &l2[q..], t2);
                *updates += 2 * (len - q) as u64;
                if block.hi[col] < h {
                    block.hi[col] = h;
                }
            }
            j += 2;
        }
    }
    Ok(())
}
