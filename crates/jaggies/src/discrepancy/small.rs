//! Small sets: counts straight from the definition, in loops made for vectors.
//!
//! # Design note
//!
//! *What.* The same candidate lines and counts as [`super::angular`], for sets of a few dozen points,
//! where the sweep's sorting and bookkeeping cost more than the counting they save.
//!
//! *How.* The folded direction of the line through two points is the same seen from either, and so
//! is its [`pencil_key`] (the fold negates exactly): one matrix `K` of keys per evaluation, `K[i][j]`
//! for the line `p_i p_j`. For a centre `p_i` the line to `p_j` in folded direction `θ` has on its left
//! the points after `p_i` (index above `i`: the points are sorted) whose direction is later than `θ`,
//! and the points before `p_i` whose direction is earlier; on it, those of direction `θ` (see the
//! angular note). So each candidate's count is two passes over row `i` of `K`, one over the indices
//! below `i`, one over those above: branch-free integer work that the compiler vectorises. Keys at
//! least two units apart decide by themselves ([`cmp_pencil_keys`]); if another key is closer than
//! that, the candidate is recounted with the exact comparator ([`cmp_pencil_direction`]), which also
//! finds the points collinear with it.
//!
//! A line through several points is evaluated once: from its lexicographically smallest point, and
//! there by its lowest-index point after the centre. The centre's single-point candidates
//! ([`boundary_partners`], weight zero) are counted the same way, and skipped when a sample point
//! lies on their line or an earlier partner has their direction.
//!
//! *Complexity.* `O(m²)` per centre, `O(m³)` in all, with a small constant: for `m` up to a few dozen
//! it beats the `O(m² log m)` sweep ([`SMALL_MAX_POINTS`], measured in docs/benchmarks.md).

use super::angular::CornerEvents;
use super::{boundary_partners, Best, Discrepancy, Through};
use crate::construct::area_left_of_chord;
use crate::predicates::{cmp_pencil_direction, cmp_pencil_keys, pencil_half, pencil_key, Point, Sign};
use crate::sample_set::Distinct;
use std::cmp::Ordering;

/// Up to this many distinct points [`super::Evaluator`] uses this kernel rather than the sweep
/// (measured: faster up to about 25, even at 36, slower above; docs/benchmarks.md).
pub const SMALL_MAX_POINTS: usize = 32;

/// The key matrix and an index ramp, reused across evaluations.
#[derive(Default)]
pub(crate) struct SmallScratch {
    keys: Vec<u32>,
    ramp: Vec<u32>,
}

/// Left of the line in direction `key` through centre `i`, from row `i` of the key matrix: points
/// before `i` with an earlier direction, after `i` with a later one. Also how many other keys are
/// closer than two units to `key` (then the count is not certified). One loop over the whole row with
/// the side as a mask of the index, so that it vectorises even for short rows; the diagonal (the
/// centre itself) is taken out afterwards. Keys are at most `2^32 − 2`, so `± 1` cannot wrap.
#[inline]
fn certified_count(row: &[u32], weights: &[u32], ramp: &[u32], i: usize, key: u32) -> (u32, u32) {
    // Equal lengths, u32 lanes throughout (`ramp[j] = j`: a 64-bit index compare would not vectorise).
    let n = row.len().min(weights.len()).min(ramp.len());
    let (row, weights, ramp) = (&row[..n], &weights[..n], &ramp[..n]);
    let centre = i as u32;
    let tally = |index: u32, k: u32| -> (u32, u32) {
        let after = ((index > centre) as u32).wrapping_neg();
        let earlier = ((k + 1 < key) as u32).wrapping_neg(); // k ≤ key − 2
        let later = ((k > key + 1) as u32).wrapping_neg(); // k ≥ key + 2
        ((later & after) | (earlier & !after), 1 & !(earlier | later))
    };
    let (mut left, mut close) = (0u32, 0u32);
    for j in 0..n {
        let (counted, near) = tally(ramp[j], row[j]);
        left += weights[j] & counted;
        close += near;
    }
    let (counted, near) = tally(centre, row[i]);
    (left - (weights[i] & counted), close - near)
}

/// The exact half-plane discrepancy of a small set.
pub(crate) fn discrepancy(d: &Distinct, fractions: &[f64], scratch: &mut SmallScratch) -> Discrepancy {
    let m = d.len();
    let SmallScratch { keys, ramp } = scratch;
    keys.clear();
    keys.resize(m * m, 0);
    if ramp.len() < m {
        *ramp = (0..m as u32).collect();
    }
    for i in 0..m {
        for j in i + 1..m {
            let k = pencil_key(d.points[i], d.points[j], Sign::Positive);
            keys[i * m + j] = k;
            keys[j * m + i] = k;
        }
    }
    let mut best = Best::new(fractions);
    for i in 0..m {
        centre(d, &keys[i * m..(i + 1) * m], &ramp[..m], i, &mut best);
    }
    best.finish()
}

fn centre(d: &Distinct, row: &[u32], ramp: &[u32], i: usize, best: &mut Best) {
    let c = d.points[i];
    let m = d.len();
    let weight = d.weights[i];
    let interior = c.x > 0.0 && c.x < 1.0 && c.y > 0.0 && c.y < 1.0;
    let corners = CornerEvents::new(c);
    let mut evaluate = |q: Point, half: Sign, key: u32, left: u32, on: u32, through: Through| {
        // Directed towards the lexicographically later point: the folded direction.
        let (from, to, kinds) = if half == Sign::Positive {
            (c, q, [Through::Sample, through])
        } else {
            (q, c, [through, Through::Sample])
        };
        if interior {
            let (forward, backward) = corners.exits(q, half, key);
            let area = area_left_of_chord(c, (to.x - from.x, to.y - from.y), forward, backward);
            best.offer_with_area(from, to, kinds, left, on, area);
        } else {
            best.offer(from, to, kinds, left, on);
        }
    };
    // The exact count of the line through the centre and `q`, and whether another point of it makes
    // this the wrong place to evaluate it (`skip(j)` for a sample point j on the line).
    let exact_count = |q: Point, half: Sign, skip: &dyn Fn(usize) -> bool| -> Option<(u32, u32)> {
        let (mut left, mut on) = (0u32, 0u32);
        for (j, (&r, &w)) in d.points.iter().zip(&d.weights).enumerate() {
            if j == i || r == q {
                continue;
            }
            let r_half = if j > i { Sign::Positive } else { Sign::Negative };
            match cmp_pencil_direction(c, r, r_half, q, half) {
                Ordering::Greater => left += if j > i { w } else { 0 },
                Ordering::Less => left += if j > i { 0 } else { w },
                Ordering::Equal => {
                    if skip(j) {
                        return None;
                    }
                    on += w;
                }
            }
        }
        Some((left, on))
    };

    // Lines to the points after the centre.
    for j in i + 1..m {
        let (q, key) = (d.points[j], row[j]);
        let (mut left, close) = certified_count(row, &d.weights, ramp, i, key);
        let mut on = weight + d.weights[j];
        if close > 1 {
            // A point before the centre on the line, or one after it with a lower index (either way
            // an index below j): the line is evaluated from there.
            match exact_count(q, Sign::Positive, &|k| k < j) {
                Some((l, o)) => (left, on) = (l, on + o),
                None => continue,
            }
        }
        evaluate(q, Sign::Positive, key, left, on, Through::Sample);
    }

    // The single-point candidates.
    let partners = boundary_partners(c);
    let partners = partners.as_slice();
    for (k, &b) in partners.iter().enumerate() {
        let half = pencil_half(c, b);
        let key = pencil_key(c, b, half);
        // An earlier partner with the same direction is the same line.
        let repeated = partners[..k].iter().any(|&e| {
            let e_half = pencil_half(c, e);
            cmp_pencil_keys(pencil_key(c, e, e_half), key).is_none()
                && cmp_pencil_direction(c, e, e_half, b, half) == Ordering::Equal
        });
        if repeated {
            continue;
        }
        let (mut left, close) = certified_count(row, &d.weights, ramp, i, key);
        if close > 0 {
            // Any sample point on the line makes it a sample line, evaluated as such.
            match exact_count(b, half, &|_| true) {
                Some((l, _)) => left = l,
                None => continue,
            }
        }
        evaluate(b, half, key, left, weight, Through::Boundary);
    }
}
