//! Re-evaluating a set after a few of its points move: the annealing's kept candidates.
//!
//! # Design note
//!
//! *What.* [`Incremental`] holds a current set and, for each of its points, the largest float
//! value of the lines the point evaluates as a centre of [`angular::sweep`] (the lines on which it
//! is the lexicographically smallest point, and its single-point candidates), with the key of one
//! line that attains it. Asked about a candidate that differs from the current set in a few points
//! (an orbit of the symmetric annealing: one, two or four), it answers the annealing's question,
//! whether the candidate is kept below a bound, and on a keep its exact discrepancy, bit for bit
//! what [`super::Evaluator`] gives: the same value, the same witness.
//!
//! *Why it is cheaper.* The area of a line does not depend on the other points, and its counts
//! change only where a moved point changes side. Seen from a centre `c` that did not move, a point
//! moving from `s` to `s'` changes side for exactly the lines whose folded direction lies between
//! the directions of `s` and `s'` when both are on the same side of `c` in the lexicographic order
//! (`left_s(θ) = after_s ⊕ [θ past s]`: one step per point), and for the lines outside that
//! range when they are not; the lines through `s` and `s'` themselves are at its ends. So `c`
//! keeps its cached maximum for every other line, and only the lines in those *spans* are swept
//! again ([`angular::sweep_spans`], from the count at each span's start), starting from the cached
//! maximum. Unless the line that attained the cached maximum is itself in a span (its count may
//! have fallen): then, as for the moved points themselves, the centre is swept whole.
//!
//! *Exactly the full evaluation's answer.* Every line's float value is computed by the same sweep
//! code from the same centre as in the full evaluation, so the per-centre maxima are the full
//! evaluation's, bit for bit. The candidate is rejected exactly when the quick evaluation would
//! reject it (a line from the `first` centres above the bound:
//! [`super::Evaluator::evaluate_valid_unless_above`]) or when its exact value is above the bound
//! (some line is above it by more than [`CONTENDER_MARGIN`], or the exact value says so). Otherwise
//! the centres whose maximum is within the margin of the largest are swept again into one
//! [`Best`], whose [`Best::finish`] depends only on the lines within the margin: the full
//! evaluation's discrepancy and witness.
//!
//! *Degeneracies.* Keys are within half a unit of the exact pseudo-angle, so every span is widened
//! by a unit on both sides, and [`angular::sweep_spans`] refuses cuts the keys do not certify
//! (keys at a span's end one unit apart: collinear groups, or directions too close to order by
//! key); then the centre is swept whole. So is a centre whose spans cover a quarter of the
//! directions or more, where sweeping everything costs about the same. A set with
//! coincident points, or one whose coordinates change between regular and tiny
//! (`coordinates_are_regular`), is evaluated whole by the ordinary evaluator, and a cache is
//! rebuilt from it.
//!
//! *Complexity.* A kept candidate with `k` moved points costs `k` whole sweeps, the sweeps of the
//! centres whose maximum was crossed, and for every other centre the cut of its spans, then the
//! sort and sweep of their few entries. Up to [`SORTED_MAX_POINTS`] points a cut is binary
//! searches in the centre's pencil kept in key order ([`PencilOrders`], `O(k log m)` plus what it
//! keeps; a commit slides the moved points' entries in every order): about `O(k·m log m)` a
//! candidate against `O(m² log m)`. Past the cap, where the orders' `O(m²)` memory would be too
//! much, the cut computes the centre's keys and makes one vectorised pass over them per span
//! (`O(k·m)` a centre). The state is `O(m)`, with the orders `O(m²)`. Measured in
//! docs/benchmarks.md ("Incremental evaluation", "Kept pencil orders").
//!
//! *Invariant* (`Incremental::validate`, run after each commit in the tests): the cached maxima
//! and the witness keys are those of whole sweeps of the current set.

use super::angular::{self, Scratch};
use super::pencil_orders::{key_and_side, MovedEntry, PencilOrders, SORTED_MAX_POINTS};
use super::{fractions, Best, Contender, Discrepancy, Evaluator, CONTENDER_MARGIN};
use crate::construct::fast::coordinates_are_regular;
use crate::predicates::{lex_key, Point};
use crate::sample_set::Distinct;

/// No line evaluated from a centre (the lexicographically last point off the pixel's edges).
const NO_KEY: u64 = u64::MAX;

/// The largest key a line can have.
const KEY_MAX: u64 = u32::MAX as u64;

/// A set, its per-centre maxima, and a staged candidate (see the module's note).
#[derive(Default)]
pub(crate) struct Incremental {
    /// The current set, in the caller's order.
    points: Vec<Point>,
    /// Per point of `points` (the caller's index): the largest float value of its lines, −∞ for
    /// none, and the key of one line that attains it ([`NO_KEY`] for none).
    maxima: Vec<(f64, u64)>,
    /// The cache describes `points` (false when the set has coincident points).
    cached: bool,
    /// `coordinates_are_regular` of `points`.
    regular: bool,
    /// The candidate of the last keep, with its maxima, for [`Incremental::commit`].
    staged_points: Vec<Point>,
    staged: Vec<(f64, u64)>,
    /// The keep was decided by the ordinary evaluator: the commit rebuilds the cache.
    staged_whole: bool,
    staged_regular: bool,
    /// The candidate's distinct points (each of weight one when cached) and, for each, the
    /// caller's index.
    distinct: Distinct,
    caller: Vec<usize>,
    /// For each caller's index, its distinct index.
    position: Vec<usize>,
    fractions: Vec<f64>,
    weights: Vec<u32>,
    scratch: Scratch,
    spans: Vec<(u64, u64)>,
    moved: Vec<bool>,
    first: Vec<bool>,
    /// The distinct indices in the order they are visited.
    order: Vec<usize>,
    /// For sets the cache does not describe.
    whole: Evaluator,
    /// Every point's pencil in key order, for the span cuts (`ordered`: they describe `points`;
    /// sets of at most [`SORTED_MAX_POINTS`] points unless `keys_only`).
    orders: PencilOrders,
    ordered: bool,
    keys_only: bool,
    /// The moved points seen from the centre being updated.
    moved_entries: Vec<MovedEntry>,
    /// The candidate's moved points (caller's indices), for the commit, and as flags.
    staged_moved: Vec<usize>,
    staged_flags: Vec<bool>,
}

impl Incremental {
    pub(crate) fn new() -> Incremental {
        Incremental::default()
    }

    /// An evaluator that cuts the spans from freshly computed keys at every size, as it does
    /// above [`SORTED_MAX_POINTS`] points (tests compare the two).
    pub(crate) fn keys_only() -> Incremental {
        Incremental { keys_only: true, ..Incremental::default() }
    }

    /// Makes `points` (a valid sample set, as the optimisers make them) the current set and
    /// returns its discrepancy, [`Evaluator::evaluate_valid`]'s bit for bit.
    pub(crate) fn reset(&mut self, points: &[Point]) -> Discrepancy {
        if !self.rebuild(points) {
            return self.whole.evaluate_valid(points);
        }
        let maxima = std::mem::take(&mut self.maxima);
        let d = self.finish(&maxima, self.regular);
        self.maxima = maxima;
        d
    }

    /// Makes `points` the current set and builds its cache by whole sweeps; false (no cache) when
    /// two of its points coincide.
    fn rebuild(&mut self, points: &[Point]) -> bool {
        self.points.clear();
        self.points.extend_from_slice(points);
        self.cached = self.prepare(points);
        self.ordered = self.cached && !self.keys_only && points.len() <= SORTED_MAX_POINTS;
        if !self.cached {
            return false;
        }
        if self.ordered {
            // Memory refused: the spans are cut from the keys, as past the cap.
            self.ordered = self.orders.build(points);
        }
        self.regular = coordinates_are_regular(&self.distinct.points);
        let mut maxima = std::mem::take(&mut self.maxima);
        maxima.clear();
        maxima.resize(points.len(), (f64::NEG_INFINITY, NO_KEY));
        for i in 0..self.distinct.len() {
            maxima[self.caller[i]] = self.whole_sweep(i, self.regular);
        }
        self.maxima = maxima;
        true
    }

    /// The candidate `points`: the current set with the points at the caller's indices `moved`
    /// (distinct) replaced (a valid sample set of the same size). `None` when the annealing rejects it: a line
    /// evaluated from one of the points `first` has a float value above `bound` (as
    /// [`Evaluator::evaluate_valid_unless_above`] decides), or its exact value is above `bound`.
    /// Otherwise its discrepancy, [`Evaluator::evaluate_valid`]'s bit for bit, and the candidate
    /// is staged for [`Incremental::commit`].
    pub(crate) fn try_candidate(
        &mut self,
        points: &[Point],
        moved: &[usize],
        bound: f64,
        first: &[Point],
    ) -> Option<Discrepancy> {
        debug_assert_eq!(points.len(), self.points.len());
        debug_assert!(moved.iter().enumerate().all(|(a, k)| !moved[..a].contains(k)), "distinct moves: {moved:?}");
        if !self.cached || !self.prepare(points) {
            // Coincident points, now or before: the ordinary evaluation, and a cache built from
            // scratch on a keep.
            let d = self.whole.evaluate_valid_unless_above(points, bound, first).filter(|d| d.value <= bound)?;
            self.staged_points.clear();
            self.staged_points.extend_from_slice(points);
            self.staged_whole = true;
            return Some(d);
        }
        let regular = coordinates_are_regular(&self.distinct.points);
        let m = self.distinct.len();
        // A change between regular and tiny coordinates changes the area formula of every line:
        // then every point is swept whole, as if it had moved.
        let every_line_changed = regular != self.regular;
        self.moved.clear();
        self.moved.resize(points.len(), every_line_changed);
        for &k in moved {
            self.moved[k] = true;
        }
        self.first.clear();
        self.first.resize(points.len(), false);
        for p in first {
            if let Ok(i) = self.distinct.points.binary_search_by_key(&lex_key(*p), |&q| lex_key(q)) {
                self.first[self.caller[i]] = true;
            }
        }
        let mut staged = std::mem::take(&mut self.staged);
        staged.clear();
        staged.resize(points.len(), (f64::NEG_INFINITY, NO_KEY));
        // The first centres before the others, as the quick evaluation sweeps them.
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        order.extend((0..m).filter(|&i| self.first[self.caller[i]]));
        order.extend((0..m).filter(|&i| !self.first[self.caller[i]]));
        for &i in &order {
            let k = self.caller[i];
            let maximum = if self.moved[k] { self.whole_sweep(i, regular) } else { self.update(i, moved, regular) };
            staged[k] = maximum;
            let above = if self.first[k] { bound } else { bound + CONTENDER_MARGIN };
            if maximum.0 > above {
                (self.staged, self.order) = (staged, order);
                return None;
            }
        }
        self.order = order;
        let d = self.finish(&staged, regular);
        self.staged = staged;
        if d.value > bound {
            return None;
        }
        self.staged_points.clear();
        self.staged_points.extend_from_slice(points);
        (self.staged_whole, self.staged_regular) = (false, regular);
        self.staged_moved.clear();
        self.staged_moved.extend_from_slice(moved);
        Some(d)
    }

    /// Makes the candidate of the last `Some` of [`Incremental::try_candidate`] the current set.
    pub(crate) fn commit(&mut self) {
        if self.staged_whole {
            let points = std::mem::take(&mut self.staged_points);
            self.rebuild(&points);
            self.staged_points = points;
            return;
        }
        std::mem::swap(&mut self.points, &mut self.staged_points);
        std::mem::swap(&mut self.maxima, &mut self.staged);
        self.regular = self.staged_regular;
        if self.ordered {
            self.staged_flags.clear();
            self.staged_flags.resize(self.points.len(), false);
            for &k in &self.staged_moved {
                self.staged_flags[k] = true;
            }
            self.orders.commit(&self.staged_points, &self.points, &self.staged_moved, &self.staged_flags);
        }
    }

    /// Makes `points` the candidate's distinct points; false when two coincide.
    fn prepare(&mut self, points: &[Point]) -> bool {
        let n = points.len();
        self.caller.clear();
        self.caller.extend(0..n);
        self.caller.sort_unstable_by_key(|&k| lex_key(points[k]));
        if self.caller.windows(2).any(|w| points[w[0]] == points[w[1]]) {
            return false;
        }
        self.distinct.points.clear();
        self.distinct.points.extend(self.caller.iter().map(|&k| points[k]));
        self.distinct.weights.clear();
        self.distinct.weights.resize(n, 1);
        self.distinct.n = n as u32;
        self.position.clear();
        self.position.resize(n, 0);
        for (i, &k) in self.caller.iter().enumerate() {
            self.position[k] = i;
        }
        if self.fractions.len() != n + 1 {
            self.fractions = fractions(n as u32);
        }
        angular::fill_weights_with_partners(&self.distinct, &mut self.weights);
        true
    }

    /// The largest float value of the lines of the `i`-th distinct point, by a whole sweep, and
    /// the key of one that attains it.
    fn whole_sweep(&mut self, i: usize, regular: bool) -> (f64, u64) {
        let contenders = std::mem::take(&mut self.scratch.contenders);
        let mut best = Best::with_buffer(&self.fractions, contenders);
        angular::sweep(&self.distinct, &self.weights, i, regular, &mut self.scratch, &mut best);
        let (maximum, contenders) = maximum_of(self.distinct.points[i], best, (f64::NEG_INFINITY, NO_KEY));
        self.scratch.contenders = contenders;
        maximum
    }

    /// The `i`-th distinct point's maximum for the candidate, from its cached one: its spans swept
    /// again, or the whole sweep when the cached maximum's line is in one.
    fn update(&mut self, i: usize, moved: &[usize], regular: bool) -> (f64, u64) {
        let k = self.caller[i];
        let cached = self.maxima[k];
        let centre = self.distinct.points[i];
        self.spans.clear();
        self.moved_entries.clear();
        for &s in moved {
            let (from, to) = (self.points[s], self.distinct.points[self.position[s]]);
            if from == centre || to == centre {
                return self.whole_sweep(i, regular);
            }
            let entry = MovedEntry { index: s, from: key_and_side(centre, from), to: key_and_side(centre, to) };
            self.moved_entries.push(entry);
            // Exact keys are within half a unit of the computed ones: the spans are widened by one.
            let (key_from, key_to) = (u64::from(entry.from.0), u64::from(entry.to.0));
            let (low, high) = (key_from.min(key_to), key_from.max(key_to));
            if entry.from.1 == entry.to.1 {
                // The lines between the two directions change sides.
                self.spans.push((low.saturating_sub(1), high + 1));
            } else {
                // The lines outside them do: the start and the end of the sweep.
                self.spans.push((0, low + 1));
                self.spans.push((high.saturating_sub(1), KEY_MAX));
            }
        }
        merge_spans(&mut self.spans);
        let width: u64 = self.spans.iter().map(|&(low, high)| high - low + 1).sum();
        let crossed =
            cached.1 != NO_KEY && self.spans.iter().any(|&(low, high)| cached.1 + 1 >= low && cached.1 <= high + 1);
        if crossed || width > KEY_MAX / 4 {
            return self.whole_sweep(i, regular);
        }
        // Seeded empty: a stale contender of another centre could tie the maximum and give its key.
        let contenders = std::mem::take(&mut self.scratch.contenders);
        let mut best = Best::seeded(&self.fractions, cached.0, contenders);
        let spans = std::mem::take(&mut self.spans);
        let certified = if self.ordered {
            // The same cut as `sweep_spans` makes from the keys, from the kept orders, into room
            // for every entry (the other points and at most six partners).
            let (out, cuts) = self.scratch.span_buffers(self.distinct.len() + 5);
            let certified = self.orders.cut(k, &self.moved_entries, &self.moved, &self.position, &spans, out, cuts);
            if certified {
                angular::sweep_cuts(&self.distinct, &self.weights, i, regular, &mut self.scratch, &mut best);
            }
            certified
        } else {
            angular::sweep_spans(&self.distinct, &self.weights, i, regular, &mut self.scratch, &mut best, &spans)
        };
        self.spans = spans;
        if !certified {
            let (_, _, contenders) = best.into_parts();
            self.scratch.contenders = contenders;
            return self.whole_sweep(i, regular);
        }
        let (maximum, contenders) = maximum_of(centre, best, cached);
        self.scratch.contenders = contenders;
        maximum
    }

    /// The exact discrepancy from the per-centre maxima of the set in `self.distinct`: the centres
    /// within the margin of the largest swept again into one best.
    fn finish(&mut self, maxima: &[(f64, u64)], regular: bool) -> Discrepancy {
        if maxima.iter().any(|m| m.0.is_nan()) {
            // A non-finite construction: the ordinary evaluation reports the internal error.
            let points = self.distinct.points.clone();
            return self.whole.evaluate_valid(&points);
        }
        let largest = maxima.iter().fold(f64::NEG_INFINITY, |a, m| a.max(m.0));
        let contenders = std::mem::take(&mut self.scratch.contenders);
        let mut best = Best::with_buffer(&self.fractions, contenders);
        for i in 0..self.distinct.len() {
            if maxima[self.caller[i]].0 >= largest - CONTENDER_MARGIN {
                angular::sweep(&self.distinct, &self.weights, i, regular, &mut self.scratch, &mut best);
            }
        }
        let (d, contenders) = best.finish_keeping_buffer(&self.distinct);
        self.scratch.contenders = contenders;
        d
    }

    /// Checks the invariant: the cached maxima are those of whole sweeps of the current set.
    #[cfg(test)]
    pub(crate) fn validate(&mut self) -> Result<(), String> {
        if !self.cached {
            return Ok(());
        }
        let points = self.points.clone();
        if !self.prepare(&points) {
            return Err("the cache describes a set with coincident points".into());
        }
        if self.ordered {
            self.orders.validate(&points)?;
        }
        for i in 0..self.distinct.len() {
            let k = self.caller[i];
            let fresh = self.whole_sweep(i, self.regular);
            let cached = self.maxima[k];
            if fresh.0.to_bits() != cached.0.to_bits() {
                return Err(format!(
                    "point {k} ({:?}): cached maximum {} but a sweep gives {}",
                    points[k], cached.0, fresh.0
                ));
            }
        }
        Ok(())
    }
}

/// The maximum a sweep of `centre` left in `best`, which started from `seed`: the seed's key when
/// nothing passed it; `NaN` after a non-finite construction, so that the full evaluation
/// ([`Incremental::finish`]) reports it. With the contenders' allocation, for reuse.
fn maximum_of(centre: Point, best: Best, seed: (f64, u64)) -> ((f64, u64), Vec<Contender>) {
    let (value, non_finite, contenders) = best.into_parts();
    let maximum = if non_finite > 0 {
        (f64::NAN, NO_KEY)
    } else if value > seed.0 {
        let top = contenders.iter().find(|c| c.value == value).expect("the maximum is a contender");
        (value, line_key(centre, top))
    } else {
        seed
    };
    (maximum, contenders)
}

/// The key, seen from `centre`, of a contender's line through it.
fn line_key(centre: Point, line: &Contender) -> u64 {
    let other = if line.a == centre { line.b } else { line.a };
    u64::from(key_and_side(centre, other).0)
}

/// Sorts `spans` and merges those that overlap or nearly touch (the cuts need two units apart).
fn merge_spans(spans: &mut Vec<(u64, u64)>) {
    spans.sort_unstable();
    let mut merged = 0;
    for k in 0..spans.len() {
        if merged > 0 && spans[k].0 <= spans[merged - 1].1 + 4 {
            spans[merged - 1].1 = spans[merged - 1].1.max(spans[k].1);
        } else {
            spans[merged] = spans[k];
            merged += 1;
        }
    }
    spans.truncate(merged);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discrepancy::test_sets::start;
    use crate::sampling::rng::Rng;

    /// `free` and its turns by one, two and three quarters about the pixel's centre.
    fn quarter_turns(free: &[Point]) -> Vec<Point> {
        let turn = |p: Point| Point::new(1.0 - p.y + 0.0, p.x);
        let mut points = free.to_vec();
        for t in 1..4 {
            let turned: Vec<Point> = points[(t - 1) * free.len()..t * free.len()].iter().map(|&p| turn(p)).collect();
            points.extend(turned);
        }
        points
    }

    /// A move of the point at `k`: small or anywhere, onto an edge or a lattice line, or onto
    /// another point.
    fn moved(p: Point, points: &[Point], rng: &mut Rng) -> Point {
        let clamp = |v: f64| v.clamp(0.0, 1.0) + 0.0;
        match rng.below(6) {
            0 => Point::new(rng.unit(), rng.unit()),
            1 => Point::new(clamp(p.x + 0.01 * (rng.unit() - 0.5)), clamp(p.y + 0.01 * (rng.unit() - 0.5))),
            2 => Point::new(clamp(p.x + 1e-7 * (rng.unit() - 0.5)), p.y),
            3 => Point::new((rng.below(9) as f64) / 8.0, clamp(p.y + 0.05 * (rng.unit() - 0.5))),
            4 => points[rng.below(points.len() as u64) as usize],
            _ => Point::new(clamp(p.x + 0.1 * (rng.unit() - 0.5)), if rng.unit() < 0.5 { 0.0 } else { 1.0 }),
        }
    }

    /// Every candidate's answer against the ordinary evaluator's (the quick evaluation, kept when
    /// its exact value is at most the bound), bit for bit, the witness included; the cache checked
    /// against whole sweeps after every commit.
    #[test]
    fn every_answer_is_the_ordinary_evaluations_and_the_cache_stays_true() {
        let mut kept_total = 0;
        for seed in 0..18u64 {
            let mut rng = Rng::new(seed);
            let n = [65, 70, 97, 130, 257][seed as usize % 5];
            // Every third set is made of quarter-turn orbits, and moves whole orbits, as the
            // symmetric chains do: its lines come in four copies of nearly equal value.
            let symmetric = seed % 3 == 2;
            let n = if symmetric { n / 4 * 4 } else { n };
            let mut current =
                if symmetric { quarter_turns(&start(0, n / 4, &mut rng)) } else { start(seed % 3, n, &mut rng) };
            assert!(crate::sample_set::SampleSet::new(current.clone()).is_ok(), "seed {seed}: {current:?}");
            // Odd seeds cut the spans from fresh keys, even ones from the kept orders.
            let mut incremental = if seed % 2 == 1 { Incremental::keys_only() } else { Incremental::new() };
            let mut evaluator = Evaluator::new();
            let d = incremental.reset(&current);
            assert_eq!(d, evaluator.evaluate_valid(&current), "seed {seed}: reset");
            incremental.validate().unwrap();
            let mut value = d.value;
            let mut witness: Vec<Point> = d.witness.through.to_vec();
            for step in 0..120 {
                let mut candidate = current.clone();
                let indices: Vec<usize> = if symmetric {
                    let r = rng.below(n as u64 / 4) as usize;
                    let free: Vec<Point> = (0..n / 4)
                        .map(|k| if k == r { moved(current[k], &current, &mut rng) } else { current[k] })
                        .collect();
                    candidate = quarter_turns(&free);
                    (0..4).map(|t| t * (n / 4) + r).collect()
                } else {
                    let count = [1, 2, 4][rng.below(3) as usize];
                    let mut indices: Vec<usize> = (0..count).map(|_| rng.below(n as u64) as usize).collect();
                    indices.sort_unstable();
                    indices.dedup();
                    for &k in &indices {
                        candidate[k] = moved(current[k], &current, &mut rng);
                    }
                    indices
                };
                // The evaluators assume valid sets (points of the pixel, checked only in debug
                // builds): every candidate must be one.
                assert!(crate::sample_set::SampleSet::new(candidate.clone()).is_ok(), "seed {seed}: {candidate:?}");
                let bound = value * (0.99 + 0.03 * rng.unit());
                let mut first = witness.clone();
                first.extend(indices.iter().map(|&k| candidate[k]));
                let expected =
                    evaluator.evaluate_valid_unless_above(&candidate, bound, &first).filter(|d| d.value <= bound);
                let got = incremental.try_candidate(&candidate, &indices, bound, &first);
                assert_eq!(got, expected, "seed {seed}, step {step}: moved {indices:?}");
                if let Some(d) = got {
                    incremental.commit();
                    incremental.validate().unwrap_or_else(|e| panic!("seed {seed}, step {step}: {e}"));
                    current = candidate;
                    value = d.value;
                    witness = d.witness.through.to_vec();
                    kept_total += 1;
                }
            }
        }
        assert!(kept_total > 300, "the test keeps enough candidates to mean something: {kept_total}");
    }
}
