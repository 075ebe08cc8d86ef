//! The point–line duality of the course material the project follows.
//!
//! `p = (px, py)` ↦ the line `p*: y = px·x − py`; the line `l: y = m·x + b` ↦ the point
//! `l* = (m, −b)`. It is an involution (`(p*)* = p`) and preserves order: **`p` lies above `l` iff `l*`
//! lies above `p*`**. Indeed `p` above `l` means `py > m·px + b`, and `l*` above `p*` means
//! `−b > px·m − py`: the same inequality. So a primal line through `p` and `q` is the crossing
//! `p* ∩ q*`, and the sample points strictly below that primal line are the dual lines strictly above
//! the crossing: its level.
//!
//! These constructions are for drawing and for tests; the arrangement decides through
//! [`crate::predicates`], on the primal points, and never builds a dual coordinate.

use crate::predicates::Point;

/// A non-vertical line `y = slope·x + intercept`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// `m` in `y = m·x + b`.
    pub slope: f64,
    /// `b` in `y = m·x + b`.
    pub intercept: f64,
}

impl Line {
    /// The line's height at `x` (a construction).
    pub fn at(self, x: f64) -> f64 {
        self.slope * x + self.intercept
    }
}

/// `p*: y = px·x − py`.
pub fn dual_line(p: Point) -> Line {
    Line { slope: p.x, intercept: -p.y }
}

/// `l*: (slope, −intercept)`.
pub fn dual_point(l: Line) -> Point {
    Point::new(l.slope, -l.intercept)
}

/// The crossing of `p*` and `q*` (a construction; `p.x ≠ q.x`): at `x` = the slope of the primal line
/// through `p` and `q`.
pub fn crossing(p: Point, q: Point) -> Point {
    let x = (p.y - q.y) / (p.x - q.x);
    Point::new(x, p.x * x - p.y)
}
