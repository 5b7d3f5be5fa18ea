//! The finite bounds of a problem walked as one list: the variables' lower and upper bounds,
//! then the slacks' (the order of the bound multipliers `zl`, `zu`, `vl`, `vu` of an
//! [`Iterate`]).
//!
//! A bound's distance is `v − bound` for a lower bound and `bound − v` for an upper one,
//! and it moves by `sign · Δv` along a step (`sign` +1 for a lower bound, −1 for an upper),
//! so that one expression serves all four lists. Multiplying by `sign` and subtracting a
//! negated term are exact in floating point, so the walk gives the same results, bit for
//! bit, as four loops written out.

use super::iterate::Iterate;
use super::problem::Layout;

/// One finite bound of a variable or a slack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bound {
    /// Whether it bounds a slack (an index into s) rather than a variable (into x).
    pub on_slack: bool,
    /// Whether it is a lower bound.
    pub lower: bool,
    /// Index of the bounded variable in x, or of the slack in s.
    pub index: usize,
    /// Position in its list: the index of its multiplier in `zl`, `zu`, `vl` or `vu`.
    pub k: usize,
    /// The bound.
    pub value: f64,
    /// Whether the same variable or slack has a finite bound on the other side too (the
    /// barrier's damping term is only for one-sided bounds).
    pub two_sided: bool,
}

impl Bound {
    /// +1 for a lower bound, −1 for an upper one: the distance changes by `sign · Δv`.
    pub fn sign(&self) -> f64 {
        if self.lower { 1.0 } else { -1.0 }
    }

    /// The bounded component of (x, s).
    pub fn of(&self, x: &[f64], s: &[f64]) -> f64 {
        if self.on_slack {
            s[self.index]
        } else {
            x[self.index]
        }
    }

    /// The distance of the value `v` to the bound (positive inside).
    pub fn distance(&self, v: f64) -> f64 {
        if self.lower {
            v - self.value
        } else {
            self.value - v
        }
    }

    /// The distance of the point `it` to the bound.
    pub fn distance_at(&self, it: &Iterate) -> f64 {
        self.distance(self.of(&it.x, &it.s))
    }

    /// The bounded component of the step `dir` as seen by the distance: `sign · Δv`.
    pub fn step_of(&self, dir: &Iterate) -> f64 {
        self.sign() * self.of(&dir.x, &dir.s)
    }

    /// The bound's multiplier in `it`.
    pub fn mult(&self, it: &Iterate) -> f64 {
        self.list(it)[self.k]
    }

    /// The bound's multiplier in `it`, to write.
    pub fn mult_mut<'a>(&self, it: &'a mut Iterate) -> &'a mut f64 {
        let list = match (self.on_slack, self.lower) {
            (false, true) => &mut it.zl,
            (false, false) => &mut it.zu,
            (true, true) => &mut it.vl,
            (true, false) => &mut it.vu,
        };
        &mut list[self.k]
    }

    fn list<'a>(&self, it: &'a Iterate) -> &'a [f64] {
        match (self.on_slack, self.lower) {
            (false, true) => &it.zl,
            (false, false) => &it.zu,
            (true, true) => &it.vl,
            (true, false) => &it.vu,
        }
    }
}

impl Layout {
    /// Every finite bound, in the order x_L, x_U, s_L, s_U (that of the multipliers).
    pub fn bounds(&self) -> impl Iterator<Item = Bound> + '_ {
        self.variable_bounds(true)
            .chain(self.variable_bounds(false))
            .chain(self.slack_bounds(true))
            .chain(self.slack_bounds(false))
    }

    /// The finite lower (or upper) bounds of the variables.
    fn variable_bounds(&self, lower: bool) -> impl Iterator<Item = Bound> + '_ {
        let list = if lower { &self.x_lower } else { &self.x_upper };
        list.iter().enumerate().map(move |(k, &j)| {
            let (own, other) = if lower {
                (self.x_l[j], self.x_u[j])
            } else {
                (self.x_u[j], self.x_l[j])
            };
            Bound {
                on_slack: false,
                lower,
                index: j,
                k,
                value: own,
                two_sided: other.is_finite(),
            }
        })
    }

    /// The finite lower (or upper) bounds of the slacks.
    fn slack_bounds(&self, lower: bool) -> impl Iterator<Item = Bound> + '_ {
        let list = if lower { &self.s_lower } else { &self.s_upper };
        list.iter().enumerate().map(move |(k, &sk)| {
            let (own, other) = if lower {
                (self.s_l(sk), self.s_u(sk))
            } else {
                (self.s_u(sk), self.s_l(sk))
            };
            Bound {
                on_slack: true,
                lower,
                index: sk,
                k,
                value: own,
                two_sided: other.is_finite(),
            }
        })
    }
}
