//! The topological sweep of the dual arrangement: every crossing with its level, in `O(n²)` time
//! and `O(n)` memory.
//!
//! # Design note
//!
//! *What.* The same vertices and levels as [`super::levels`], without building the arrangement:
//! a curve (the *cut*) sweeps the dual lines from `x = −∞` to `x = +∞`, passing one crossing at a
//! time, and a [`Visitor`] sees each crossing once, with every line through it and the number of
//! lines above it. Only the cut and two pointers per line are kept, so `n` lines take `O(n)`
//! memory however many crossings they have. This is what makes the arrangement's method usable
//! past the memory the DCEL needs.
//!
//! *How* (Edelsbrunner and Guibas, "Topologically sweeping an arrangement", 1989). The cut holds
//! one edge of every line, from top to bottom. Each step passes a crossing whose lines are
//! consecutive in the cut and all end their cut edges there (a *ready* crossing), and reverses them
//! in the cut. To find ready crossings without sorting, every line keeps:
//! - `above[ℓ]`: the line from higher in the cut that `ℓ` meets first to the right of the cut (the
//!   upper horizon tree, as one pointer per line);
//! - `below[ℓ]`: the same from lower in the cut (the lower horizon tree).
//!
//! A cut edge ends at the nearer of the two, so the lines at cut positions `i` and `i + 1` meet at
//! a ready crossing when `below[c_i] = c_{i+1}` and `above[c_{i+1}] = c_i`. After a step only the
//! crossing's own lines need new pointers (the lines above every other line are the same set as
//! before). The new `above` pointer of a line is found by walking the chain `c, above[c],
//! above[above[c]], …` from the line `c` just above it in the cut: that chain is the lower boundary
//! of what lies above, and the walk stops at the first chain line the moving line meets before that
//! chain line's own end. Edelsbrunner and Guibas show the walks cost `O(n)` amortised per line, so
//! `O(n²)` in all.
//!
//! *Decisions.* Every comparison is of two crossings along one dual line, which is the order of
//! the slopes of two primal lines through a common sample point: one `orient2d`
//! ([`cmp_dual_crossings_along`]). Whether a line meets another to the right is a comparison of
//! slopes (sample `x`s). No coordinate is constructed.
//!
//! *Degeneracies.*
//! - Parallel dual lines (samples sharing an `x`) never meet: the walks pass them by, and the
//!   vertical primal lines they stand for are the caller's (the visitor never sees them).
//! - Coincident dual lines (duplicate samples) are one line with a weight.
//! - Concurrent lines (collinear samples). A walk that meets two chain lines at one point keeps the
//!   nearer, so the lines through a crossing form runs of consecutive ready pairs, passed together.
//!   But a run can be ready before every line through its crossing has reached it (another line
//!   through it may still be held back by a crossing of its own, further up or down the cut). So a
//!   run is passed only when *complete*: when neither its top line's `above` crossing nor its
//!   bottom line's `below` crossing is the run's own crossing. An incomplete run waits; the step
//!   that brings the missing line next to it makes it ready again. The leftmost crossing not yet
//!   passed always has every line through it ending there, so the sweep never stalls.
//!
//! *Invariants* (checked at the end, always: a failure is an internal error). Every pair of
//! non-parallel lines is passed exactly once, and the final cut is the order at `x = +∞`.
//!
//! *Complexity.* `O(n log n)` for the first cut (a sort), then `O(n²)` for the steps and walks;
//! memory: five arrays of `n` words and the stack of ready positions.

use crate::error::Error;
use crate::predicates::{cmp_dual_at_minus_infinity, cmp_dual_crossings_along, Point};
use crate::progress::{Cancelled, Progress};
use std::cmp::Ordering;

/// No line: a chain's end (the line meets nothing more on that side).
const NONE: u32 = u32::MAX;

/// Steps between progress reports (and chances to cancel).
const REPORT_EVERY: u32 = 1 << 14;

/// What the sweep reports.
pub(crate) trait Visitor {
    /// A crossing: `lines` are the lines through it from top to bottom just before it (indices
    /// into the points), `above[k]` is the weight of the cut above `lines[k]` just before it (so
    /// `above[0]` is the crossing's level), and `on` the total weight of `lines`.
    fn crossing(&mut self, lines: &[u32], above: &[u32], on: u32);

    /// The sweep is over: `cut` is the order at `x = +∞`, top to bottom, with `above` as in
    /// [`Visitor::crossing`].
    fn finish(&mut self, cut: &[u32], above: &[u32]);
}

/// The sweep's state: the cut and the two horizon trees, one pointer per line each.
struct Sweep<'a> {
    points: &'a [Point],
    /// The line at each cut position, top to bottom.
    cut: Vec<u32>,
    /// `prefix[t]`: the weight of `cut[..t]` (so `prefix[len] = n`).
    prefix: Vec<u32>,
    /// Per line: the first line from higher in the cut it meets, or [`NONE`].
    above: Vec<u32>,
    /// Per line: the first line from lower in the cut it meets, or [`NONE`].
    below: Vec<u32>,
}

impl Sweep<'_> {
    #[inline]
    fn point(&self, line: u32) -> Point {
        self.points[line as usize]
    }

    /// The first line of the chain from `start` upwards that `x` meets, `x` lying just below
    /// `start` in the cut; [`NONE`] if `x` meets nothing above.
    fn walk_above(&self, x: u32, mut start: u32) -> u32 {
        let px = self.point(x);
        while start != NONE {
            let l = self.point(start);
            let end = self.above[start as usize];
            // From below, `x` meets `l` only if it is steeper: larger sample x.
            if px.x > l.x && (end == NONE || cmp_dual_crossings_along(l, px, self.point(end)) != Ordering::Greater) {
                return start;
            }
            start = end;
        }
        NONE
    }

    /// As [`Sweep::walk_above`], downwards: `x` lies just above `start`.
    fn walk_below(&self, x: u32, mut start: u32) -> u32 {
        let px = self.point(x);
        while start != NONE {
            let l = self.point(start);
            let end = self.below[start as usize];
            if px.x < l.x && (end == NONE || cmp_dual_crossings_along(l, px, self.point(end)) != Ordering::Greater) {
                return start;
            }
            start = end;
        }
        NONE
    }

    /// Whether cut positions `i` and `i + 1` end their edges at their common crossing.
    #[inline]
    fn ready(&self, i: usize) -> bool {
        let (upper, lower) = (self.cut[i], self.cut[i + 1]);
        self.below[upper as usize] == lower && self.above[lower as usize] == upper
    }

    /// Whether the run of ready pairs `lo..=hi` holds every line through its crossing.
    fn complete(&self, lo: usize, hi: usize) -> bool {
        let (top, bottom) = (self.cut[lo], self.cut[hi]);
        let top_end = self.above[top as usize];
        if top_end != NONE
            && cmp_dual_crossings_along(self.point(top), self.point(top_end), self.point(self.cut[lo + 1]))
                == Ordering::Equal
        {
            return false;
        }
        let bottom_end = self.below[bottom as usize];
        !(bottom_end != NONE
            && cmp_dual_crossings_along(self.point(bottom), self.point(bottom_end), self.point(self.cut[hi - 1]))
                == Ordering::Equal)
    }
}

/// Sweeps the dual lines of the distinct `points` (with `weights`, in lexicographic order as
/// [`crate::sample_set::Distinct`] holds them), reporting every crossing to
/// `visitor` and progress to `progress`, in `total_units` units over the whole sweep. Returns how
/// many times a run of ready lines had to wait for another line through its crossing.
pub(crate) fn sweep(
    points: &[Point],
    weights: &[u32],
    visitor: &mut dyn Visitor,
    progress: &dyn Progress,
    total_units: u64,
) -> Result<u64, Error> {
    let m = points.len();
    debug_assert!(points.windows(2).all(|w| crate::predicates::cmp_lex(w[0], w[1]) == Ordering::Less));
    let mut cut: Vec<u32> = (0..m as u32).collect();
    // Top to bottom at x = −∞.
    cut.sort_by(|&a, &b| cmp_dual_at_minus_infinity(points[b as usize], points[a as usize]));
    let mut prefix = vec![0u32; m + 1];
    for t in 0..m {
        prefix[t + 1] = prefix[t] + weights[cut[t] as usize];
    }
    let mut s = Sweep { points, cut, prefix, above: vec![NONE; m], below: vec![NONE; m] };
    for t in 0..m {
        let start = if t == 0 { NONE } else { s.cut[t - 1] };
        s.above[s.cut[t] as usize] = s.walk_above(s.cut[t], start);
    }
    for t in (0..m).rev() {
        let start = if t + 1 == m { NONE } else { s.cut[t + 1] };
        s.below[s.cut[t] as usize] = s.walk_below(s.cut[t], start);
    }
    let mut ready: Vec<u32> = (0..m.saturating_sub(1)).filter(|&i| s.ready(i)).map(|i| i as u32).collect();

    // Every pair of non-parallel lines meets once; parallel ones share an x, consecutive in the
    // lexicographic order.
    let parallel_pairs: u64 =
        points.chunk_by(|a, b| a.x == b.x).map(|g| (g.len() as u64) * (g.len() as u64 - 1) / 2).sum();
    let total_pairs = (m as u64) * (m as u64).saturating_sub(1) / 2 - parallel_pairs;
    let (mut passed_pairs, mut reported, mut since_report, mut waited) = (0u64, 0u64, 0u32, 0u64);

    while let Some(i) = ready.pop() {
        let i = i as usize;
        if !s.ready(i) {
            continue; // stale: a step since it was pushed changed its lines
        }
        let (mut lo, mut hi) = (i, i + 1);
        while lo > 0 && s.ready(lo - 1) {
            lo -= 1;
        }
        while hi + 1 < m && s.ready(hi) {
            hi += 1;
        }
        if !s.complete(lo, hi) {
            waited += 1;
            continue; // the step that brings the missing line pushes this run again
        }
        let on = s.prefix[hi + 1] - s.prefix[lo];
        visitor.crossing(&s.cut[lo..=hi], &s.prefix[lo..=hi], on);
        s.cut[lo..=hi].reverse();
        for t in lo + 1..=hi {
            s.prefix[t] = s.prefix[t - 1] + weights[s.cut[t - 1] as usize];
        }
        // The run's old top (now its bottom) keeps its `above`, its old bottom its `below`.
        for t in lo..hi {
            let start = if t == 0 { NONE } else { s.cut[t - 1] };
            s.above[s.cut[t] as usize] = s.walk_above(s.cut[t], start);
        }
        for t in (lo + 1..=hi).rev() {
            let start = if t + 1 == m { NONE } else { s.cut[t + 1] };
            s.below[s.cut[t] as usize] = s.walk_below(s.cut[t], start);
        }
        if lo > 0 && s.ready(lo - 1) {
            ready.push(lo as u32 - 1);
        }
        if hi + 1 < m && s.ready(hi) {
            ready.push(hi as u32);
        }
        let k = (hi - lo + 1) as u64;
        passed_pairs += k * (k - 1) / 2;
        since_report += 1;
        if since_report == REPORT_EVERY {
            since_report = 0;
            let units = passed_pairs * total_units / total_pairs.max(1);
            if !progress.advance(units - reported) {
                return Err(Cancelled.into());
            }
            reported = units;
        }
    }
    assert!(
        passed_pairs == total_pairs
            && s.cut.windows(2).all(|w| {
                crate::predicates::cmp_dual_at_plus_infinity(points[w[0] as usize], points[w[1] as usize])
                    == Ordering::Greater
            }),
        "internal error: the topological sweep passed {passed_pairs} of {total_pairs} crossings (please report the input)"
    );
    visitor.finish(&s.cut, &s.prefix[..m]);
    if !progress.advance(total_units - reported) {
        return Err(Cancelled.into());
    }
    Ok(waited)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::{cmp_dual_at_plus_infinity, dual_line_above_vertex, Sign};
    use crate::progress::Quiet;
    use crate::sample_set::Distinct;
    use crate::sampling::rng::Rng;
    use std::collections::HashSet;

    /// Records what the sweep reports, checking each crossing against a direct count over all
    /// lines (`O(n)` exact tests per crossing: the oracle).
    struct Recorder<'a> {
        d: &'a Distinct,
        pairs: HashSet<(u32, u32)>,
        crossings: usize,
        finished: bool,
    }

    impl Visitor for Recorder<'_> {
        fn crossing(&mut self, lines: &[u32], above: &[u32], on: u32) {
            let (p, q) = (self.d.points[lines[0] as usize], self.d.points[lines[1] as usize]);
            let (mut level, mut through) = (0u32, Vec::new());
            for (r, (&point, &w)) in self.d.points.iter().zip(&self.d.weights).enumerate() {
                match dual_line_above_vertex(point, p, q) {
                    Sign::Positive => level += w,
                    Sign::Zero => through.push(r as u32),
                    Sign::Negative => {}
                }
            }
            let mut reported = lines.to_vec();
            reported.sort_unstable();
            assert_eq!(reported, through, "the run is every line through its crossing");
            assert_eq!(above[0], level, "the level is the weight of the lines above");
            let weights: Vec<u32> = lines.iter().map(|&l| self.d.weights[l as usize]).collect();
            assert_eq!(on, weights.iter().sum::<u32>());
            for k in 1..lines.len() {
                assert_eq!(above[k], above[k - 1] + weights[k - 1], "the cut's weight above each line");
            }
            // Top to bottom just before the crossing: by slope, less steep above.
            assert!(lines.windows(2).all(|w| self.d.points[w[0] as usize].x < self.d.points[w[1] as usize].x));
            for (i, &a) in lines.iter().enumerate() {
                for &b in &lines[i + 1..] {
                    assert!(self.pairs.insert((a.min(b), a.max(b))), "the pair {a}, {b} is passed twice");
                }
            }
            self.crossings += 1;
        }

        fn finish(&mut self, cut: &[u32], above: &[u32]) {
            assert!(cut.windows(2).all(|w| {
                cmp_dual_at_plus_infinity(self.d.points[w[0] as usize], self.d.points[w[1] as usize])
                    == Ordering::Greater
            }));
            assert_eq!(above[0], 0);
            self.finished = true;
        }
    }

    /// Sweeps `points` under the recorder: every non-parallel pair exactly once, each crossing as
    /// the direct count says. Returns the crossings and the waits.
    fn check(name: &str, points: &[Point]) -> (usize, u64) {
        let d = Distinct::new(points);
        let mut recorder = Recorder { d: &d, pairs: HashSet::new(), crossings: 0, finished: false };
        let waited = sweep(&d.points, &d.weights, &mut recorder, &Quiet, d.n as u64).unwrap();
        let m = d.len();
        let non_parallel = (0..m)
            .flat_map(|i| (i + 1..m).map(move |j| (i, j)))
            .filter(|&(i, j)| d.points[i].x != d.points[j].x)
            .count();
        assert_eq!(recorder.pairs.len(), non_parallel, "{name}: every crossing pair");
        assert!(recorder.finished, "{name}");
        (recorder.crossings, waited)
    }

    fn grid(k: usize, scale: f64) -> Vec<Point> {
        (0..k * k)
            .map(|i| Point::new(((i % k) as f64 + 0.5) / k as f64 * scale, ((i / k) as f64 + 0.5) / k as f64 * scale))
            .collect()
    }

    fn random(n: usize, seed: u64) -> Vec<Point> {
        let mut rng = Rng::new(seed);
        (0..n).map(|_| Point::new(rng.unit(), rng.unit())).collect()
    }

    #[test]
    fn random_points_every_pair_once_at_its_level() {
        for seed in 0..5 {
            let (crossings, waited) = check("random", &random(200, seed));
            assert_eq!((crossings, waited), (200 * 199 / 2, 0), "general position: one pair per crossing, no waits");
        }
    }

    #[test]
    fn grids_pass_each_bundle_of_concurrent_lines_once() {
        // A 9 × 9 grid: its rows, columns and diagonals are bundles of up to 9 concurrent dual lines,
        // and the columns are parallel dual lines.
        let (crossings, waited) = check("9 × 9 grid", &grid(9, 1.0));
        assert!(crossings < 81 * 80 / 2, "collinear points share crossings");
        assert!(waited > 0, "some runs wait for a line held back elsewhere: the path is exercised");
        check("16 × 16 grid", &grid(16, 1.0));
    }

    #[test]
    fn degenerate_sets_are_swept_exactly() {
        let line: Vec<Point> = (0..30).map(|i| Point::new(i as f64 / 32.0, 0.25 + i as f64 / 64.0)).collect();
        assert_eq!(check("all on one line", &line).0, 1, "one crossing, of every line");
        let mut duplicated = random(60, 7);
        duplicated.extend(random(60, 7));
        duplicated.extend(grid(5, 1.0));
        duplicated.extend(grid(5, 1.0));
        check("duplicates (weights two)", &duplicated);
        let columns: Vec<Point> =
            random(80, 8).into_iter().map(|p| Point::new((p.x * 4.0).floor() / 4.0, p.y)).collect();
        check("four columns: parallel dual lines", &columns);
        let mut edges = random(100, 9);
        for (k, p) in edges.iter_mut().enumerate().take(40) {
            *p = [Point::new(0.0, p.y), Point::new(1.0, p.y), Point::new(p.x, 0.0), Point::new(p.x, 1.0)][k % 4];
        }
        edges.extend([Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0), Point::new(1.0, 0.0)]);
        check("points on the pixel's edges and corners", &edges);
        check("a grid scaled by 1e-300", &grid(7, 1e-300));
        let subnormal: Vec<Point> =
            (0..40).map(|i| Point::new((i % 7) as f64 * 5e-324, (i / 7) as f64 * 5e-324)).collect();
        check("subnormal lattice", &subnormal);
        let close: Vec<Point> = (0..40)
            .map(|i| Point::new(0.5 + (i % 5) as f64 * f64::EPSILON, 0.5 + (i / 5) as f64 * f64::EPSILON))
            .collect();
        check("points a few ulps apart", &close);
        check("one point", &[Point::new(0.3, 0.3)]);
    }

    #[test]
    fn cancellation_stops_the_sweep() {
        let d = Distinct::new(&random(600, 3));
        let mut recorder = Recorder { d: &d, pairs: HashSet::new(), crossings: 0, finished: false };
        let calls = std::sync::atomic::AtomicU32::new(0);
        let stop = |_units: u64| calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed) < 2;
        assert!(matches!(sweep(&d.points, &d.weights, &mut recorder, &stop, 600), Err(Error::Cancelled)));
        assert!(!recorder.finished && recorder.crossings < 600 * 599 / 2);
    }
}
