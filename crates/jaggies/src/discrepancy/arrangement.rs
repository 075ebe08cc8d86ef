//! Discrepancy from the levels of the dual arrangement: `O(n²)` time and memory.
//!
//! Every crossing of the arrangement is a primal line through two or more sample points, and its
//! level and multiplicity are the counts strictly below it and on it ([`crate::arrangement::levels`]).
//! The vertical lines through points that share an `x` (parallel dual lines, which never cross) come
//! from the groups of equal `x` in the sorted points, and the single-point candidates of every
//! point are counted directly, `O(n)` each. The memory the arrangement needs is estimated before it
//! is built, and a request over the limit is refused.

use super::{boundary_partners, distinct, fractions, Best, Discrepancy, Through};
use crate::arrangement::{levels::levels, Arrangement, TooLarge, VertexKind};
use crate::error::Error;
use crate::progress::{Progress, Quiet};
use crate::sample_set::{Distinct, SampleSet};

/// The default limit on the arrangement's memory: 4 GiB.
pub const DEFAULT_MEMORY_LIMIT: usize = 4 << 30;

/// The exact half-plane discrepancy from the arrangement's levels, or [`TooLarge`] when the
/// arrangement would need more than `memory_limit` bytes (or more than is available).
pub fn discrepancy(set: &SampleSet, memory_limit: usize) -> Result<Discrepancy, TooLarge> {
    match discrepancy_with_progress(set, memory_limit, &Quiet) {
        Ok(d) => Ok(d),
        Err(Error::TooLarge(e)) => Err(e),
        Err(e) => unreachable!("only a quiet progress and a memory refusal here: {e}"),
    }
}

/// As [`discrepancy`], reporting each line inserted into the arrangement to `progress` (one unit
/// per distinct point) and stopping when it asks: [`Error::TooLarge`] or [`Error::Cancelled`].
pub fn discrepancy_with_progress(
    set: &SampleSet,
    memory_limit: usize,
    progress: &dyn Progress,
) -> Result<Discrepancy, Error> {
    let d = distinct(set);
    Arrangement::check_memory(d.len(), memory_limit)?;
    let arrangement = Arrangement::from_distinct_with_progress(&d, progress)?;
    let levels = levels(&arrangement);
    let fractions = fractions(d.n);
    let mut best = Best::new(&fractions);
    let lines = arrangement.lines();

    // Lines through two or more points: one per crossing, below it `level` points, on it `on`.
    for (v, kind) in arrangement.vertex_kinds().iter().enumerate() {
        if let VertexKind::Crossing(a, b) = *kind {
            let (p, q) = (lines[a as usize], lines[b as usize]);
            best.offer_below(p, q, [Through::Sample, Through::Sample], levels.level_at(v), levels.on_at(v));
        }
    }

    offer_vertical_lines(&d, &mut best);

    // Single-point candidates, counted directly (O(n) each).
    for &p in &d.points {
        for &b in boundary_partners(p).as_slice() {
            let (left, on) = super::brute::count(&d, p, b);
            best.offer(p, b, [Through::Sample, Through::Boundary], left, on);
        }
    }
    Ok(best.finish(&d))
}

/// Offers the vertical lines through samples that share an `x` (parallel dual lines, which never
/// cross): consecutive groups in the sorted order. Directed upwards, the left side holds the points
/// with smaller `x`.
pub(super) fn offer_vertical_lines(d: &Distinct, best: &mut Best) {
    let mut before = 0u32;
    let mut start = 0;
    while start < d.len() {
        let mut end = start + 1;
        while end < d.len() && d.points[end].x == d.points[start].x {
            end += 1;
        }
        let on: u32 = d.weights[start..end].iter().sum();
        if end - start > 1 {
            best.offer(d.points[start], d.points[end - 1], [Through::Sample, Through::Sample], before, on);
        }
        before += on;
        start = end;
    }
}
