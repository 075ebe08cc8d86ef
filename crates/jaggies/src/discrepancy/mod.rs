//! Exact half-plane discrepancy.
//!
//! # Design note
//!
//! *What.* For a sample set `S` of `n` points in the pixel `U = [0,1]²` (a multiset),
//! `D(S) = sup_h |area(h ∩ U) − |S ∩ h| / n|` over all open and closed half-planes `h`
//! (`docs/halfplane-discrepancy.md`). Every algorithm returns the value, correctly rounded, together
//! with a [`Witness`]: a half-plane, given by two exact points on its boundary line, that attains
//! it, so that anyone can recount and recompute it.
//!
//! *How.* The supremum is attained on a finite set of candidate lines:
//! 1. every line through two distinct sample points (vertical ones included);
//! 2. for every sample point `p`, the lines through `p` at which the area is extremal as a line
//!    rotates about `p`: the chord of `U` with midpoint `p` (cutting off the corner nearest to `p`),
//!    the two extreme chords through corners when `px = 1/2` or `py = 1/2`, and, for `p` on the
//!    boundary of `U`, the line along each edge through `p` ([`boundary_partners`]).
//!
//! For a line with `left` sample points strictly on its left and `on` on it, the *closed* value
//! `(left + on)/n − area(left side)` and the *open* value `area(left side) − left/n` are the two
//! numbers to take; the right side gives the same two again. Counts are exact integers decided by
//! exact predicates; only the area and the final subtraction are floating point, with a proven error
//! bound. Every candidate within twice that bound of the largest float value is kept, and only those
//! are evaluated exactly ([`crate::exact`]): the exact maximum is rounded to the nearest double, and
//! the witness is the first maximal half-plane in a fixed order (see [`Witness`]).
//!
//! The algorithms differ only in how they obtain the counts:
//! - [`brute`]: count every candidate line directly, `O(n³)`. The oracle, kept forever.
//! - [`angular`]: for each point, sort the others by direction exactly and rotate, `O(n² log n)`.
//! - [`arrangement`]: the levels of the vertices of the dual line arrangement, `O(n²)` time and memory.
//! - [`sweep`]: the same levels from a topological sweep of the arrangement (Edelsbrunner and
//!   Guibas), `O(n²)` time and `O(n)` memory; the arrangement's path past its memory limit.
//!
//! All of them, and the [`Evaluator`], return the same [`Discrepancy`], bit for bit.
//!
//! *Invariants.* Duplicate points are merged into one point with a multiplicity before any
//! geometry; every count is a sum of multiplicities. Lines through several points are evaluated once
//! (brute evaluates them once per pair, which is harmless).

pub mod angular;
pub mod arrangement;
pub mod brute;
pub(crate) mod incremental;
pub mod partial;
pub(crate) mod pencil_orders;
pub(crate) mod small;
pub mod sweep;
#[cfg(test)]
mod test_sets;

use crate::construct::area_left_of;
use crate::error::Error;
use crate::exact::{larger_line_value, line_values, ExactValue};
use crate::predicates::{cmp_folded_directions, cmp_lex, orient2d, Point, Sign};
use crate::progress::Progress;
use crate::sample_set::{Distinct, SampleSet};
use std::cmp::Ordering;

crate::named_enum! {
    /// The exact algorithms. All give the same result, bit for bit.
    pub enum Algorithm: "algorithm" {
        /// `O(n³)`: every candidate line, counted directly. The reference.
        Brute = "brute",
        /// `O(n² log n)` time, `O(n)` memory: rotating a line about every point. The default.
        Angular = "angular",
        /// `O(n²)` time and memory: levels in the dual arrangement (past the memory limit, the
        /// topological sweep's, which are the same).
        Arrangement = "arrangement",
        /// `O(n²)` time, `O(n)` memory: a topological sweep of the dual arrangement.
        Sweep = "sweep",
    }
}

#[cfg(feature = "serde")]
crate::serde_by_name!(Algorithm);

crate::named_enum! {
    /// What a point on a witness line is: one of the samples, or an exact point of the pixel's
    /// boundary (an end of a midpoint chord, or a corner for the lines along the pixel's edges).
    pub enum Through: "kind of point" {
        /// A sample point.
        Sample = "sample",
        /// An exact point of the pixel's boundary.
        Boundary = "boundary",
    }
}

#[cfg(feature = "serde")]
crate::serde_by_name!(Through);

/// A half-plane that attains the discrepancy, in its canonical form.
///
/// The half-plane is the part of the plane *left of the directed line* `through[0] → through[1]`
/// (closed: points on the line belong to it; open: they do not). The two points are exact and in
/// lexicographic order: the two lexicographically smallest samples on the line when two or more lie
/// on it, else its one sample and the first of that sample's single-point partners
/// ([`boundary_partners`]) on the line.
///
/// *Tie-break.* Of the half-planes attaining the exact maximum, the witness is the first by the
/// direction of its boundary line (folded into `(−π/2, π/2]`, counter-clockwise from straight down),
/// then, for parallel lines, from right to left, then closed before open: an order of the
/// half-planes themselves, the same whichever algorithm found them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Witness {
    /// Two distinct exact points on the boundary line, in lexicographic order.
    pub through: [Point; 2],
    /// What each of the two points is.
    pub kinds: [Through; 2],
    /// Whether the points on the line belong to the half-plane.
    pub closed: bool,
    /// `area(h ∩ U)`: the exact area, correctly rounded.
    pub area: f64,
    /// The number of sample points in the half-plane, with multiplicity.
    pub count: u32,
}

impl Witness {
    /// Whether `p` belongs to the half-plane, decided exactly.
    pub fn contains(&self, p: Point) -> bool {
        match orient2d(self.through[0], self.through[1], p) {
            Sign::Positive => true,
            Sign::Zero => self.closed,
            Sign::Negative => false,
        }
    }

    /// How many of `points` (with multiplicity) the half-plane holds: a recount from scratch.
    pub fn count_in(&self, points: &[Point]) -> u32 {
        points.iter().filter(|&&p| self.contains(p)).count() as u32
    }

    /// The exact value `|count/n − area|` of this half-plane (with its exact area).
    pub fn exact_value(&self, n: u32) -> ExactValue {
        let values = line_values(self.through[0], self.through[1], self.count, 0, n);
        if self.closed {
            values.closed
        } else {
            values.open
        }
    }

    /// The half-plane in words, for people.
    pub fn description(&self, n: u32) -> String {
        let [a, b] = self.through;
        format!(
            "the {} half-plane left of the directed line from ({}, {}) to ({}, {}): {} of {n} points, area {}",
            if self.closed { "closed" } else { "open" },
            a.x,
            a.y,
            b.x,
            b.y,
            self.count,
            self.area
        )
    }
}

/// The discrepancy of a sample set and a half-plane attaining it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrepancy {
    /// The exact discrepancy, correctly rounded to the nearest double (ties to even).
    pub value: f64,
    /// The number of points of the set, with multiplicity.
    pub n: u32,
    /// A half-plane attaining it (see [`Witness`] for which one).
    pub witness: Witness,
}

impl Discrepancy {
    /// The exact discrepancy as a rational number (recomputed exactly from the witness).
    pub fn exact(&self) -> ExactValue {
        self.witness.exact_value(self.n)
    }
}

/// How [`discrepancy_with`] computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// The algorithm; all give the same result.
    pub algorithm: Algorithm,
    /// The memory the arrangement may use, in bytes (it also refuses more than is available).
    pub memory_limit: usize,
    /// Threads for the angular sweep: `None` for the current pool (by default all cores). The result
    /// never depends on it.
    pub threads: Option<usize>,
}

impl Default for Options {
    fn default() -> Options {
        Options { algorithm: Algorithm::Angular, memory_limit: arrangement::DEFAULT_MEMORY_LIMIT, threads: None }
    }
}

/// The exact half-plane discrepancy of `set`, with a witness (the angular sweep, on all cores).
///
/// ```
/// use jaggies::{discrepancy, Point, SampleSet};
///
/// // The 2 × 2 grid: its worst half-planes cut off a row or a column, 1/4 too many points.
/// let set = SampleSet::try_from(&[[0.25, 0.25], [0.25, 0.75], [0.75, 0.25], [0.75, 0.75]][..]).unwrap();
/// let d = discrepancy(&set);
/// assert_eq!(d.value, 0.25);
/// assert_eq!(d.exact().to_string(), "1/4");
/// assert_eq!(d.witness.count_in(set.points()), d.witness.count);
/// ```
pub fn discrepancy(set: &SampleSet) -> Discrepancy {
    angular::discrepancy(set)
}

/// The exact half-plane discrepancy with a chosen algorithm, memory limit and number of threads,
/// reporting to `progress` (in units of points: `n` in all) and stopping when it asks.
///
/// Errors: [`Error::TooLarge`] when the arrangement would not fit, [`Error::Cancelled`], and
/// [`Error::InvalidArgument`] for zero threads.
///
/// ```
/// use jaggies::discrepancy::{discrepancy_with, Algorithm, Options};
/// use jaggies::{progress::Quiet, SampleSet};
///
/// let set: SampleSet = "0.1 0.6\n0.8 0.6\n".parse().unwrap();
/// let options = Options { algorithm: Algorithm::Arrangement, ..Options::default() };
/// let d = discrepancy_with(&set, &options, &Quiet).unwrap();
/// // The exact value 5404319552844595/2^53 is itself a double: 0.6.
/// assert_eq!(d.value, 0.6);
/// ```
pub fn discrepancy_with(set: &SampleSet, options: &Options, progress: &dyn Progress) -> Result<Discrepancy, Error> {
    crate::parallel::with_threads(options.threads, || match options.algorithm {
        Algorithm::Brute => Ok(brute::discrepancy_with_progress(set, progress)?),
        Algorithm::Angular => Ok(angular::discrepancy_with_progress(set, progress)?),
        Algorithm::Arrangement => match arrangement::discrepancy_with_progress(set, options.memory_limit, progress) {
            // The same levels without the DCEL: O(n) memory.
            Err(Error::TooLarge(_)) => sweep::discrepancy_with_progress(set, progress),
            result => result,
        },
        Algorithm::Sweep => sweep::discrepancy_with_progress(set, progress),
    })?
}

/// At most six exact boundary points `b` such that the lines `p–b` are the single-point candidates
/// of `p` (see the design note). None equals `p`; duplicates are removed.
#[derive(Clone, Copy, Debug)]
pub struct Partners {
    points: [Point; 6],
    len: usize,
}

impl Partners {
    fn push(&mut self, centre: Point, b: Point) {
        if b != centre && !self.points[..self.len].contains(&b) {
            self.points[self.len] = b;
            self.len += 1;
        }
    }

    /// The partner points.
    pub fn as_slice(&self) -> &[Point] {
        &self.points[..self.len]
    }
}

/// The single-point candidate lines of `p`, as partner points on the pixel's boundary.
///
/// Every coordinate is exact: it is one of `0`, `1`, `2px − cx` (with `cx ∈ {0, 1}` the nearer
/// vertical edge; `2px − 1` is exact for `px ≥ 1/2` by Sterbenz's lemma) or `cy`.
pub fn boundary_partners(p: Point) -> Partners {
    let mut partners = Partners { points: [Point::default(); 6], len: 0 };
    let cx = if p.x < 0.5 { 0.0 } else { 1.0 };
    let cy = if p.y < 0.5 { 0.0 } else { 1.0 };
    match (p.x == 0.5, p.y == 0.5) {
        // Generic: the chord with midpoint p runs from (2px − cx, cy) to (cx, 2py − cy).
        (false, false) => partners.push(p, Point::new(2.0 * p.x - cx, cy)),
        // A family of chords of constant area; its extremes pass through the corners (0, cy), (1, cy).
        (true, false) => {
            partners.push(p, Point::new(0.0, cy));
            partners.push(p, Point::new(1.0, cy));
        }
        (false, true) => {
            partners.push(p, Point::new(cx, 0.0));
            partners.push(p, Point::new(cx, 1.0));
        }
        // The centre: every line through it halves the pixel; any one will do.
        (true, true) => partners.push(p, Point::new(0.0, 0.0)),
    }
    // Points on the boundary: the line along each edge through p, given by a corner of that edge.
    if p.x == 0.0 || p.x == 1.0 {
        let other = if p.y == 0.0 { 1.0 } else { 0.0 };
        partners.push(p, Point::new(p.x, other));
    }
    if p.y == 0.0 || p.y == 1.0 {
        let other = if p.x == 0.0 { 1.0 } else { 0.0 };
        partners.push(p, Point::new(other, p.y));
    }
    partners
}

/// Every candidate value a path computes in floating point, `fl(k/n) − area` or `area − fl(k/n)`
/// with a constructed area, is within this of the exact value. The constructions are within `43ε`
/// of the exact area (`ε = 2^-53`; the bounds are derived in [`crate::construct`]), the fraction
/// within `ε/2`, the subtraction within `ε/2`: `44ε` in all. `2^-45 = 256ε` leaves a factor of 5.
pub(crate) const VALUE_ERROR: f64 = 1.0 / (1u64 << 45) as f64;

/// How far below the largest float value a line's float value may be and still attain the exact
/// maximum: two [`VALUE_ERROR`]s, and half of one more for the rounding of `largest − margin`.
pub(crate) const CONTENDER_MARGIN: f64 = 2.5 * VALUE_ERROR;

/// A line that may attain the exact maximum: its two exact points, its counts and its float value.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Contender {
    pub(crate) a: Point,
    pub(crate) b: Point,
    pub(crate) kinds: [Through; 2],
    pub(crate) left: u32,
    pub(crate) on: u32,
    /// The larger of the line's two float values.
    pub(crate) value: f64,
}

impl Contender {
    /// The same line directed from its lexicographically smaller point: the left side becomes the
    /// right one, so the points strictly left are the others.
    fn folded(self, n: u32) -> Contender {
        if cmp_lex(self.a, self.b) == Ordering::Greater {
            Contender {
                a: self.b,
                b: self.a,
                kinds: [self.kinds[1], self.kinds[0]],
                left: n - self.left - self.on,
                ..self
            }
        } else {
            self
        }
    }
}

/// The candidates seen so far that may attain the maximum, and the largest float value.
///
/// Every path offers every candidate line (or proves, with [`Best::cannot_improve`], that it cannot
/// come within [`CONTENDER_MARGIN`] of the largest value). Lines within the margin of the largest
/// float value are kept as contenders; [`Best::finish`] evaluates them exactly ([`larger_line_value`]),
/// takes the exact maximum, rounds it correctly, and breaks ties by the intrinsic order of
/// [`precedes`]. The result therefore depends neither on the order of the offers nor on how they
/// were split among threads, and every path that offers the same lines gives the same result, bit
/// for bit, witness included.
#[derive(Debug)]
pub(crate) struct Best<'a> {
    n: u32,
    /// `fractions[k] = k / n`, correctly rounded, built once per evaluation ([`fractions`]).
    fractions: &'a [f64],
    /// The largest float value offered (−∞ before the first).
    value: f64,
    /// `value − CONTENDER_MARGIN`: offers below it are dropped.
    threshold: f64,
    contenders: Vec<Contender>,
    /// The length at which the contenders are next filtered against the threshold.
    compact_at: usize,
    /// Candidates whose constructed area was not finite: an internal error, reported by `finish`.
    non_finite: u64,
}

/// The table of `k / n` for `k = 0..=n`.
pub(crate) fn fractions(n: u32) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

impl<'a> Best<'a> {
    pub(crate) fn new(fractions: &'a [f64]) -> Best<'a> {
        Best::with_buffer(fractions, Vec::new())
    }

    /// As [`Best::new`], reusing `buffer`'s allocation for the contenders.
    pub(crate) fn with_buffer(fractions: &'a [f64], mut buffer: Vec<Contender>) -> Best<'a> {
        buffer.clear();
        Best {
            n: (fractions.len() - 1) as u32,
            fractions,
            value: f64::NEG_INFINITY,
            threshold: f64::NEG_INFINITY,
            contenders: buffer,
            compact_at: 16,
            non_finite: 0,
        }
    }

    /// Evaluates the line `a → b` with `left` sample points strictly to its left and `on` on it.
    #[inline]
    pub(crate) fn offer(&mut self, a: Point, b: Point, kinds: [Through; 2], left: u32, on: u32) {
        self.offer_with_area(a, b, kinds, left, on, area_left_of(a, b));
    }

    /// Offers the non-vertical line through `p` and `q` (`p.x ≠ q.x`) with `below` sample points
    /// strictly below it and `on` on it, `kinds` naming `p` and `q`: below the line is left of the
    /// direction from its right point to its left one.
    #[inline]
    pub(crate) fn offer_below(&mut self, p: Point, q: Point, kinds: [Through; 2], below: u32, on: u32) {
        debug_assert!(p.x != q.x, "a vertical line has no below");
        if p.x > q.x {
            self.offer(p, q, kinds, below, on);
        } else {
            self.offer(q, p, [kinds[1], kinds[0]], below, on);
        }
    }

    /// Offers below this are dropped: no line whose float value is below it attains the maximum.
    #[inline]
    pub(crate) fn threshold(&self) -> f64 {
        self.threshold
    }

    /// As [`Best::offer`], with the area of the left side already constructed.
    #[inline]
    pub(crate) fn offer_with_area(&mut self, a: Point, b: Point, kinds: [Through; 2], left: u32, on: u32, area: f64) {
        debug_assert!(area.is_finite(), "a constructed area is not finite: {area} for {a:?} → {b:?}");
        let closed = self.fractions[(left + on) as usize] - area;
        let open = area - self.fractions[left as usize];
        if closed >= self.threshold || open >= self.threshold {
            self.record(a, b, kinds, left, on, area, closed.max(open));
        } else if area.is_nan() {
            self.non_finite += 1;
        }
    }

    /// The rare case of [`Best::offer_with_area`], kept out of line so the common one stays small.
    #[cold]
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn record(&mut self, a: Point, b: Point, kinds: [Through; 2], left: u32, on: u32, area: f64, value: f64) {
        if !area.is_finite() {
            self.non_finite += 1;
            return;
        }
        if value > self.value {
            self.value = value;
            self.threshold = value - CONTENDER_MARGIN;
        }
        self.contenders.push(Contender { a, b, kinds, left, on, value });
        if self.contenders.len() >= self.compact_at {
            self.compact();
        }
    }

    /// Drops the contenders the threshold has passed.
    fn compact(&mut self) {
        let threshold = self.threshold;
        self.contenders.retain(|c| c.value >= threshold);
        self.compact_at = (2 * self.contenders.len()).max(16);
    }

    /// The largest float value offered so far (`−∞` before anything).
    pub(crate) fn value(&self) -> f64 {
        self.value
    }

    /// True when a line with these counts cannot come within the margin of the best so far, for
    /// any area in `[area_low, area_high]`: then its area need not be constructed, and skipping it
    /// changes nothing.
    #[inline]
    pub(crate) fn cannot_improve(&self, left: u32, on: u32, area_low: f64, area_high: f64) -> bool {
        self.fractions[(left + on) as usize] - area_low < self.threshold
            && area_high - self.fractions[left as usize] < self.threshold
    }

    /// The contenders and the largest float value: what a partial evaluation hands on.
    pub(crate) fn into_parts(mut self) -> (f64, u64, Vec<Contender>) {
        self.compact();
        (self.value, self.non_finite, self.contenders)
    }

    /// An empty best that offers must pass `value` to enter, reusing `buffer`'s allocation
    /// (its contents are dropped): the start of a sweep that only looks for lines above a
    /// value already known.
    pub(crate) fn seeded(fractions: &'a [f64], value: f64, buffer: Vec<Contender>) -> Best<'a> {
        let mut best = Best::with_buffer(fractions, buffer);
        best.value = value;
        best.threshold = value - CONTENDER_MARGIN;
        best
    }

    /// A best rebuilt from parts (see [`Best::into_parts`]).
    pub(crate) fn from_parts(
        fractions: &'a [f64],
        value: f64,
        non_finite: u64,
        contenders: Vec<Contender>,
    ) -> Best<'a> {
        let mut best = Best::new(fractions);
        best.value = value;
        best.threshold = value - CONTENDER_MARGIN;
        best.non_finite = non_finite;
        best.contenders = contenders;
        best.compact();
        best
    }

    /// Both sets of offers together.
    pub(crate) fn merge(mut self, mut other: Best<'a>) -> Best<'a> {
        if other.value > self.value {
            std::mem::swap(&mut self, &mut other);
        }
        self.non_finite += other.non_finite;
        let threshold = self.threshold;
        self.contenders.extend(other.contenders.into_iter().filter(|c| c.value >= threshold));
        self
    }

    /// The exact maximum over everything offered, correctly rounded, with its canonical witness.
    /// `d` holds the distinct points the lines were drawn through.
    pub(crate) fn finish(self, d: &Distinct) -> Discrepancy {
        self.finish_keeping_buffer(d).0
    }

    /// As [`Best::finish`], handing back the contenders' allocation for reuse.
    pub(crate) fn finish_keeping_buffer(mut self, d: &Distinct) -> (Discrepancy, Vec<Contender>) {
        assert!(
            self.non_finite == 0,
            "internal error: {} candidate line(s) had a non-finite constructed area; the result would be wrong \
             (please report the input)",
            self.non_finite
        );
        self.compact();
        let n = self.n;
        let mut chosen: Option<Chosen> = None;
        for contender in &self.contenders {
            let c = contender.folded(n);
            // On one line, the closed half-plane precedes the open one: `larger` keeps the closed
            // on a tie.
            let (value, closed, area) = larger_line_value(c.a, c.b, c.left, c.on, n);
            let better = match &chosen {
                None => true,
                Some(best) => match value.cmp(&best.value) {
                    Ordering::Greater => true,
                    Ordering::Less => false,
                    Ordering::Equal => precedes((c, closed), (best.line, best.closed)),
                },
            };
            if better {
                chosen = Some(Chosen { value, line: c, closed, area });
            }
        }
        let chosen = chosen.expect("every sample set has at least one candidate line");
        let (through, kinds) = canonical_points(d, chosen.line.a, chosen.line.b);
        let count = if chosen.closed { chosen.line.left + chosen.line.on } else { chosen.line.left };
        let witness = Witness { through, kinds, closed: chosen.closed, area: chosen.area.to_f64(), count };
        let discrepancy = Discrepancy { value: chosen.value.to_f64(), n, witness };
        (discrepancy, self.contenders)
    }
}

/// The best contender so far in [`Best::finish`].
struct Chosen {
    value: ExactValue,
    line: Contender,
    closed: bool,
    area: ExactValue,
}

/// The tie-break among half-planes of equal exact value: by the direction of the boundary line,
/// folded into `(−π/2, π/2]`, counter-clockwise from straight down; parallel lines from right to
/// left (seen along their direction); on one line, closed before open. An order of the half-planes
/// themselves, whatever points describe them, decided exactly.
fn precedes(first: (Contender, bool), second: (Contender, bool)) -> bool {
    let ((c1, closed1), (c2, closed2)) = (first, second);
    match cmp_folded_directions(c1.a, c1.b, c2.a, c2.b) {
        Ordering::Less => true,
        Ordering::Greater => false,
        // Parallel: the first is right of the second when it lies right of the second's line.
        Ordering::Equal => match orient2d(c2.a, c2.b, c1.a) {
            Sign::Negative => true,
            Sign::Positive => false,
            Sign::Zero => closed1 && !closed2,
        },
    }
}

/// The canonical two points of the line `a → b` (folded; see [`Witness`]).
fn canonical_points(d: &Distinct, a: Point, b: Point) -> ([Point; 2], [Through; 2]) {
    // The distinct points are in lexicographic order: the first two found on the line are the two
    // smallest.
    let mut on_line = d.points.iter().copied().filter(|&p| orient2d(a, b, p) == Sign::Zero);
    let first = on_line.next().expect("every candidate line passes through a sample point");
    if let Some(second) = on_line.next() {
        return ([first, second], [Through::Sample, Through::Sample]);
    }
    let partner = boundary_partners(first)
        .as_slice()
        .iter()
        .copied()
        .find(|&q| orient2d(a, b, q) == Sign::Zero)
        .expect("a line through one sample is one of its single-point candidates");
    if cmp_lex(first, partner) == Ordering::Less {
        ([first, partner], [Through::Sample, Through::Boundary])
    } else {
        ([partner, first], [Through::Boundary, Through::Sample])
    }
}

/// Exact evaluations of many sets, one after another, without allocating: the inner loop of
/// searches and optimisers. Small sets go through a kernel made for them, larger ones through the
/// sequential angular sweep (a search runs many evaluators in parallel, one per thread, rather than
/// one evaluation on many threads). The results are those of [`discrepancy`], bit for bit.
///
/// ```
/// use jaggies::{discrepancy, sampling::{generate, Kind}, Evaluator, Point};
///
/// let mut evaluator = Evaluator::new();
/// for seed in 0..10 {
///     let set = generate(Kind::Jittered, 16, seed).unwrap();
///     assert_eq!(evaluator.evaluate(&set), discrepancy(&set));
/// }
/// // Raw points are checked first.
/// assert!(evaluator.evaluate_points(&[Point::new(0.5, 2.0)]).is_err());
/// ```
#[derive(Default)]
pub struct Evaluator {
    distinct: Distinct,
    fractions: Vec<f64>,
    weights: Vec<u32>,
    scratch: angular::Scratch,
    small: small::SmallScratch,
    /// Points normalised (`-0.0` to `0.0`) when a caller's had a negative zero.
    normalised: Vec<Point>,
}

impl Evaluator {
    /// An evaluator with empty buffers; they grow to the largest set it sees.
    pub fn new() -> Evaluator {
        Evaluator::default()
    }

    /// The exact half-plane discrepancy of `set`.
    pub fn evaluate(&mut self, set: &SampleSet) -> Discrepancy {
        self.evaluate_valid(set.points())
    }

    /// The exact half-plane discrepancy of `points`, checked to be a sample set first (non-empty,
    /// finite, in `[0, 1]`): [`Error::SampleSet`] naming the first bad point otherwise.
    pub fn evaluate_points(&mut self, points: &[Point]) -> Result<Discrepancy, Error> {
        if points.is_empty() {
            return Err(crate::sample_set::SampleSetError::Empty.into());
        }
        let mut negative_zero = false;
        for (index, p) in points.iter().enumerate() {
            crate::sample_set::check_coordinate(index, 'x', p.x)?;
            crate::sample_set::check_coordinate(index, 'y', p.y)?;
            negative_zero |= p.x.is_sign_negative() || p.y.is_sign_negative();
        }
        if negative_zero {
            let mut normalised = std::mem::take(&mut self.normalised);
            normalised.clear();
            normalised.extend(points.iter().map(|p| Point::new(p.x + 0.0, p.y + 0.0)));
            let d = self.evaluate_valid(&normalised);
            self.normalised = normalised;
            return Ok(d);
        }
        Ok(self.evaluate_valid(points))
    }

    /// As [`Evaluator::evaluate_points`], for points known to be a valid sample set (non-empty,
    /// finite, in `[0, 1]`, no `-0.0`), as the library's generators and optimisers make them.
    pub(crate) fn evaluate_valid(&mut self, points: &[Point]) -> Discrepancy {
        self.prepare(points);
        if self.distinct.len() <= small::SMALL_MAX_POINTS {
            return small::discrepancy(&self.distinct, &self.fractions, &mut self.small);
        }
        angular::fill_weights_with_partners(&self.distinct, &mut self.weights);
        angular::discrepancy_of_distinct(&self.distinct, &self.fractions, &self.weights, &mut self.scratch)
    }

    /// The distinct points of `points` and the fractions table of their `n`.
    fn prepare(&mut self, points: &[Point]) {
        debug_assert!(SampleSet::new(points.to_vec()).map(|s| s.points() == points).unwrap_or(false));
        self.distinct.refill(points);
        let n = self.distinct.n;
        if self.fractions.len() != n as usize + 1 {
            self.fractions = fractions(n);
        }
    }

    /// As [`Evaluator::evaluate_valid`], unless a line evaluated from one of the points `first`
    /// (points of the set; others are ignored) has a float value above `bound`: then `None`, having
    /// swept only those centres. A search that would reject any set worse than `bound` asks this
    /// with the points most likely to carry the maximum (the last witness's, the moved ones), and
    /// most rejections cost a few centres instead of all. Whenever it returns a value, the value
    /// is [`Evaluator::evaluate_valid`]'s, bit for bit.
    pub(crate) fn evaluate_valid_unless_above(
        &mut self,
        points: &[Point],
        bound: f64,
        first: &[Point],
    ) -> Option<Discrepancy> {
        self.prepare(points);
        let d = &self.distinct;
        let mut centres: Vec<usize> = first
            .iter()
            .filter_map(|&p| {
                d.points.binary_search_by_key(&crate::predicates::lex_key(p), |&q| crate::predicates::lex_key(q)).ok()
            })
            .collect();
        centres.sort_unstable();
        centres.dedup();
        if d.len() <= small::SMALL_MAX_POINTS {
            if small::largest_from(d, &self.fractions, &mut self.small, &centres) > bound {
                return None;
            }
            return Some(small::discrepancy_of_keys(d, &self.fractions, &mut self.small));
        }
        angular::fill_weights_with_partners(d, &mut self.weights);
        if angular::largest_from(d, &self.fractions, &self.weights, &mut self.scratch, &centres) > bound {
            return None;
        }
        Some(angular::discrepancy_of_distinct(d, &self.fractions, &self.weights, &mut self.scratch))
    }
}

/// Distinct points of a set, shared by the algorithms.
pub(crate) fn distinct(set: &SampleSet) -> Distinct {
    Distinct::new(set.points())
}
