//! The shape of a problem as the algorithm sees it: dimensions, bounds and which of them
//! are finite, the role of every constraint row, and the validated derivative structures.

use super::IpmError;
use crate::solver::{Nlp, SparsityPattern};

/// What a constraint row is for the algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RowKind {
    /// `g_L = g_U`: the residual is `g − g_L`.
    Equality,
    /// `g_L < g_U`, at least one finite: a slack `s` with `g_L ≤ s ≤ g_U`, residual `g − s`.
    /// Holds the slack's index.
    Inequality(usize),
    /// Both bounds infinite: the row is ignored (its multiplier stays 0).
    Free,
}

/// Dimensions, bounds, row kinds and derivative structures of one problem.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    pub n: usize,
    pub m: usize,
    pub x_l: Vec<f64>,
    pub x_u: Vec<f64>,
    pub g_l: Vec<f64>,
    pub g_u: Vec<f64>,
    /// Variables with a finite lower bound (fixed variables excluded).
    pub x_lower: Vec<usize>,
    /// Variables with a finite upper bound (fixed variables excluded).
    pub x_upper: Vec<usize>,
    /// Whether each variable is fixed (`x_L = x_U`); fixed variables are parameters.
    pub fixed: Vec<bool>,
    pub rows: Vec<RowKind>,
    /// The constraint row of every slack.
    pub slack_row: Vec<usize>,
    /// Slacks with a finite lower bound.
    pub s_lower: Vec<usize>,
    /// Slacks with a finite upper bound.
    pub s_upper: Vec<usize>,
    pub jac: SparsityPattern,
    pub hess: SparsityPattern,
}

impl Layout {
    /// Reads and validates the shape of `nlp`.
    pub fn new(nlp: &dyn Nlp) -> Result<Self, IpmError> {
        let n = nlp.num_variables();
        let m = nlp.num_constraints();
        let jac = nlp.jacobian_structure();
        let hess = nlp.hessian_structure();
        validate_pattern("Jacobian", &jac, m, n, false)?;
        validate_pattern("Hessian", &hess, n, n, true)?;
        let mut layout = Self {
            n,
            m,
            x_l: vec![0.0; n],
            x_u: vec![0.0; n],
            g_l: vec![0.0; m],
            g_u: vec![0.0; m],
            x_lower: Vec::with_capacity(n),
            x_upper: Vec::with_capacity(n),
            fixed: vec![false; n],
            rows: vec![RowKind::Free; m],
            slack_row: Vec::with_capacity(m),
            s_lower: Vec::with_capacity(m),
            s_upper: Vec::with_capacity(m),
            jac: jac.into_owned(),
            hess: hess.into_owned(),
        };
        layout.read_bounds(nlp)?;
        Ok(layout)
    }

    /// Checks that `nlp` has this layout's dimensions and structures and re-reads its
    /// bounds. The set of fixed variables and the kinds of rows must not change (they
    /// shape the KKT matrix).
    pub fn refresh(&mut self, nlp: &dyn Nlp) -> Result<(), IpmError> {
        self.check_dims(nlp)?;
        if *nlp.jacobian_structure() != self.jac {
            return Err(IpmError::StructureChanged { what: "Jacobian" });
        }
        if *nlp.hessian_structure() != self.hess {
            return Err(IpmError::StructureChanged { what: "Hessian" });
        }
        self.refresh_bounds(nlp)
    }

    /// [`refresh`](Self::refresh) without comparing the derivative structures (which
    /// allocates for a problem that builds them on demand): for a problem whose structure
    /// is known to be this layout's, such as the restoration problem the solver builds
    /// itself. Allocates nothing.
    pub fn refresh_bounds(&mut self, nlp: &dyn Nlp) -> Result<(), IpmError> {
        self.check_dims(nlp)?;
        let (fixed_changed, rows_changed) = self.read_bounds(nlp)?;
        if fixed_changed {
            return Err(IpmError::StructureChanged {
                what: "fixed-variable",
            });
        }
        if rows_changed {
            return Err(IpmError::StructureChanged {
                what: "constraint-kind",
            });
        }
        Ok(())
    }

    fn check_dims(&self, nlp: &dyn Nlp) -> Result<(), IpmError> {
        check_dim("num_variables", nlp.num_variables(), self.n)?;
        check_dim("num_constraints", nlp.num_constraints(), self.m)
    }

    /// Reads the bounds and derives the index lists; returns whether the set of fixed
    /// variables and whether the kind of any row changed.
    fn read_bounds(&mut self, nlp: &dyn Nlp) -> Result<(bool, bool), IpmError> {
        let (mut fixed_changed, mut rows_changed) = (false, false);
        nlp.variable_bounds(&mut self.x_l, &mut self.x_u);
        nlp.constraint_bounds(&mut self.g_l, &mut self.g_u);
        self.x_lower.clear();
        self.x_upper.clear();
        for j in 0..self.n {
            let (l, u) = (self.x_l[j], self.x_u[j]);
            if l.is_nan() || u.is_nan() || l > u || l == f64::INFINITY || u == f64::NEG_INFINITY {
                return Err(IpmError::Bounds {
                    what: "variable",
                    index: j,
                    lower: l,
                    upper: u,
                });
            }
            fixed_changed |= self.fixed[j] != (l == u);
            self.fixed[j] = l == u;
            if self.fixed[j] {
                continue;
            }
            if l.is_finite() {
                self.x_lower.push(j);
            }
            if u.is_finite() {
                self.x_upper.push(j);
            }
        }
        self.slack_row.clear();
        self.s_lower.clear();
        self.s_upper.clear();
        for i in 0..self.m {
            let (l, u) = (self.g_l[i], self.g_u[i]);
            if l.is_nan() || u.is_nan() || l > u || l == f64::INFINITY || u == f64::NEG_INFINITY {
                return Err(IpmError::Bounds {
                    what: "constraint",
                    index: i,
                    lower: l,
                    upper: u,
                });
            }
            let kind = if l == u {
                RowKind::Equality
            } else if l.is_finite() || u.is_finite() {
                let k = self.slack_row.len();
                self.slack_row.push(i);
                if l.is_finite() {
                    self.s_lower.push(k);
                }
                if u.is_finite() {
                    self.s_upper.push(k);
                }
                RowKind::Inequality(k)
            } else {
                RowKind::Free
            };
            rows_changed |= self.rows[i] != kind;
            self.rows[i] = kind;
        }
        Ok((fixed_changed, rows_changed))
    }

    /// Number of slacks (inequality rows).
    pub fn ns(&self) -> usize {
        self.slack_row.len()
    }

    /// Slack lower bound of slack `k`.
    pub fn s_l(&self, k: usize) -> f64 {
        self.g_l[self.slack_row[k]]
    }

    /// Slack upper bound of slack `k`.
    pub fn s_u(&self, k: usize) -> f64 {
        self.g_u[self.slack_row[k]]
    }
}

pub(crate) fn check_dim(what: &'static str, got: usize, expected: usize) -> Result<(), IpmError> {
    if got == expected {
        Ok(())
    } else {
        Err(IpmError::Dimension {
            what,
            got,
            expected,
        })
    }
}

fn validate_pattern(
    what: &'static str,
    p: &SparsityPattern,
    nrows: usize,
    ncols: usize,
    lower: bool,
) -> Result<(), IpmError> {
    if p.rows.len() != p.cols.len() {
        return Err(IpmError::Dimension {
            what: if lower {
                "Hessian structure column array"
            } else {
                "Jacobian structure column array"
            },
            got: p.cols.len(),
            expected: p.rows.len(),
        });
    }
    for (index, (&row, &col)) in p.rows.iter().zip(&p.cols).enumerate() {
        let reason = if row >= nrows {
            Some("row index out of range")
        } else if col >= ncols {
            Some("column index out of range")
        } else if lower && row < col {
            Some("entry above the diagonal (only the lower triangle, row ≥ col, is allowed)")
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(IpmError::Structure {
                what,
                index,
                row,
                col,
                reason,
            });
        }
    }
    Ok(())
}
