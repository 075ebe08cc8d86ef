//! The reference algorithm, straight from the definition: for every candidate line (every pair of
//! distinct points, and every single-point candidate of every point), count the points on its left
//! and on it with [`orient2d`], and evaluate. `O(m³)` for `m` distinct points, `O(1)` extra memory.
//!
//! Nothing here is clever, on purpose: this is the oracle every faster algorithm is tested against,
//! and it stays in the library for as long as they do.

use super::{boundary_partners, distinct, fractions, Best, Discrepancy, Through};
use crate::predicates::{orient2d, Point, Sign};
use crate::progress::{Cancelled, Progress, Quiet};
use crate::sample_set::{Distinct, SampleSet};

/// Counts the points strictly left of `a → b` and on the line, with multiplicity.
pub(crate) fn count(d: &Distinct, a: Point, b: Point) -> (u32, u32) {
    let (mut left, mut on) = (0, 0);
    for (&p, &w) in d.points.iter().zip(&d.weights) {
        match orient2d(a, b, p) {
            Sign::Positive => left += w,
            Sign::Zero => on += w,
            Sign::Negative => {}
        }
    }
    (left, on)
}

/// The exact half-plane discrepancy, by brute force.
pub fn discrepancy(set: &SampleSet) -> Discrepancy {
    discrepancy_with_progress(set, &Quiet).expect("Quiet never cancels")
}

/// As [`discrepancy`], reporting each distinct point's candidate lines as done (its multiplicity in
/// units: `n` in all) and stopping between points when `progress` asks: the oracle is `O(n³)`, so a
/// large set must be cancellable too.
pub fn discrepancy_with_progress(set: &SampleSet, progress: &dyn Progress) -> Result<Discrepancy, Cancelled> {
    let d = distinct(set);
    let fractions = fractions(d.n);
    let mut best = Best::new(&fractions);
    for i in 0..d.len() {
        let a = d.points[i];
        for j in i + 1..d.len() {
            let b = d.points[j];
            let (left, on) = count(&d, a, b);
            best.offer(a, b, [Through::Sample, Through::Sample], left, on);
        }
        for &b in boundary_partners(a).as_slice() {
            let (left, on) = count(&d, a, b);
            best.offer(a, b, [Through::Sample, Through::Boundary], left, on);
        }
        if !progress.advance(d.weights[i] as u64) {
            return Err(Cancelled);
        }
    }
    Ok(best.finish(&d))
}
