//! Recounting a witness: which sample points lie in a reported half-plane, decided exactly.
//!
//! The algorithms report counts they obtained incrementally; this recounts from scratch with
//! [`orient2d`], for tests, plots and users who want to check a reported half-plane themselves.

use super::{Side, Witness};
use crate::predicates::{orient2d, Point, Sign};

/// Whether `p` belongs to the witness's half-plane.
pub fn contains(witness: &Witness, p: Point) -> bool {
    let s = orient2d(witness.through[0], witness.through[1], p);
    let inside = match witness.side {
        Side::Left => Sign::Positive,
        Side::Right => Sign::Negative,
    };
    s == inside || (witness.closed && s == Sign::Zero)
}

/// The number of points of `points` (with multiplicity) in the witness's half-plane.
pub fn recount(witness: &Witness, points: &[Point]) -> u32 {
    points.iter().filter(|&&p| contains(witness, p)).count() as u32
}
