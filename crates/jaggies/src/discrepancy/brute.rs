//! The reference algorithm, straight from the definition: for every candidate line (every pair of
//! distinct points, and every single-point candidate of every point), count the points on its left
//! and on it with [`orient2d`], and evaluate. `O(m³)` for `m` distinct points, `O(1)` extra memory.
//!
//! Nothing here is clever, on purpose: this is the oracle every faster algorithm is tested against,
//! and it stays in the library for as long as they do.

use super::{boundary_partners, distinct, fractions, Best, Discrepancy, Through};
use crate::predicates::{orient2d, Point, Sign};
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
    let d = distinct(set);
    let fractions = fractions(d.n);
    let mut best = Best::new(&fractions);
    for i in 0..d.len() {
        for j in i + 1..d.len() {
            let (a, b) = (d.points[i], d.points[j]);
            let (left, on) = count(&d, a, b);
            best.offer(a, b, [Through::Sample, Through::Sample], left, on);
        }
    }
    for &p in &d.points {
        for &b in boundary_partners(p).as_slice() {
            let (left, on) = count(&d, p, b);
            best.offer(p, b, [Through::Sample, Through::Boundary], left, on);
        }
    }
    best.finish(&d)
}
