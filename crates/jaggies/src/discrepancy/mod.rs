//! Exact half-plane discrepancy.
//!
//! # Design note
//!
//! *What.* For a sample set `S` of `n` points in the pixel `U = [0,1]²` (a multiset),
//! `D(S) = sup_h |area(h ∩ U) − |S ∩ h| / n|` over all open and closed half-planes `h`
//! (`../shared/docs/halfplane-discrepancy.md`, copied in `docs/halfplane-discrepancy.md`). Every
//! algorithm returns the value together with a [`Witness`]: a half-plane, given by two exact points on
//! its boundary line, that attains it, so that anyone can recount and recompute it.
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
//! exact predicates; only the area and the final subtraction are floating point ([`Best::offer`]).
//!
//! The algorithms differ only in how they obtain the counts:
//! - [`brute`]: count every candidate line directly, `O(n³)`. The oracle, kept forever.
//! - [`angular`]: for each point, sort the others by direction exactly and rotate, `O(n² log n)`.
//! - [`arrangement`]: the levels of the vertices of the dual line arrangement, `O(n²)` time and memory.
//!
//! *Invariants.* Duplicate points are merged into one point with a multiplicity before any
//! geometry ([`Distinct`]); every count is a sum of multiplicities. Lines through several points are
//! evaluated once (brute evaluates them once per pair, which is harmless).

pub mod angular;
pub mod arrangement;
pub mod brute;
pub mod check;
pub mod small;

use crate::construct::area_left_of;
use crate::predicates::Point;
use crate::sample_set::{Distinct, SampleSet};
use std::fmt;
use std::str::FromStr;

/// The exact algorithms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Algorithm {
    /// `O(n³)`: every candidate line, counted directly. The reference.
    Brute,
    /// `O(n² log n)`: rotating a line about every point.
    Angular,
    /// `O(n²)` time and memory: levels in the dual arrangement.
    Arrangement,
}

impl Algorithm {
    pub const ALL: [Algorithm; 3] = [Algorithm::Brute, Algorithm::Angular, Algorithm::Arrangement];

    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Brute => "brute",
            Algorithm::Angular => "angular",
            Algorithm::Arrangement => "arrangement",
        }
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Algorithm, String> {
        Algorithm::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| format!("unknown algorithm '{s}' (expected brute, angular or arrangement)"))
    }
}

/// What a point on a witness line is: one of the samples, or an exact point of the pixel's boundary
/// (an end of a midpoint chord, or a corner for the lines along the pixel's edges).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Through {
    Sample,
    Boundary,
}

/// A side of the directed line `through[0] → through[1]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    Left,
    Right,
}

/// A half-plane that attains the discrepancy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Witness {
    /// Two distinct exact points on the boundary line.
    pub through: [Point; 2],
    pub kinds: [Through; 2],
    /// The half-plane is this side of the directed line `through[0] → through[1]`.
    pub side: Side,
    /// Whether the points on the line belong to the half-plane.
    pub closed: bool,
    /// `area(h ∩ U)`, a construction.
    pub area: f64,
    /// The number of sample points in the half-plane, with multiplicity.
    pub count: u32,
}

impl Witness {
    /// `|area − count/n|`.
    pub fn value(&self, n: u32) -> f64 {
        (self.count as f64 / n as f64 - self.area).abs()
    }
}

/// The discrepancy of a sample set and a half-plane attaining it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrepancy {
    pub value: f64,
    pub n: u32,
    pub witness: Witness,
}

/// The exact half-plane discrepancy by the chosen algorithm. `Arrangement` uses
/// [`arrangement::DEFAULT_MEMORY_LIMIT`]; call [`arrangement::discrepancy`] to choose the limit.
pub fn discrepancy(set: &SampleSet, algorithm: Algorithm) -> Result<Discrepancy, crate::arrangement::TooLarge> {
    match algorithm {
        Algorithm::Brute => Ok(brute::discrepancy(set)),
        Algorithm::Angular => Ok(angular::discrepancy(set)),
        Algorithm::Arrangement => arrangement::discrepancy(set, arrangement::DEFAULT_MEMORY_LIMIT),
    }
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

/// The best candidate seen so far. Ties keep the earlier candidate, so that a fixed evaluation order
/// gives a fixed witness whatever the number of threads.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Best<'a> {
    n: u32,
    /// `fractions[k] = k / n`, correctly rounded, built once per evaluation ([`fractions`]).
    fractions: &'a [f64],
    value: f64,
    witness: Option<Witness>,
}

/// The table of `k / n` for `k = 0..=n`.
pub(crate) fn fractions(n: u32) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

impl<'a> Best<'a> {
    pub(crate) fn new(fractions: &'a [f64]) -> Best<'a> {
        Best { n: (fractions.len() - 1) as u32, fractions, value: f64::NEG_INFINITY, witness: None }
    }

    /// Evaluates the line `a → b` with `left` sample points strictly to its left and `on` on it.
    #[inline]
    pub(crate) fn offer(&mut self, a: Point, b: Point, kinds: [Through; 2], left: u32, on: u32) {
        self.offer_with_area(a, b, kinds, left, on, area_left_of(a, b));
    }

    /// The largest value offered so far (−∞ before the first).
    #[inline]
    pub(crate) fn value(&self) -> f64 {
        self.value
    }

    /// As [`Best::offer`], with the area of the left side already constructed.
    #[inline]
    pub(crate) fn offer_with_area(&mut self, a: Point, b: Point, kinds: [Through; 2], left: u32, on: u32, area: f64) {
        let closed = self.fractions[(left + on) as usize] - area;
        let open = area - self.fractions[left as usize];
        if closed > self.value || open > self.value {
            self.record(a, b, kinds, left, on, area, closed, open);
        }
    }

    /// The rare case of [`Best::offer_with_area`], kept out of line so the common one stays small.
    #[cold]
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn record(&mut self, a: Point, b: Point, kinds: [Through; 2], left: u32, on: u32, area: f64, closed: f64, open: f64) {
        // Closed first: on a tie between the two values of one line, the closed half-plane is kept.
        if closed > self.value {
            self.value = closed;
            self.witness =
                Some(Witness { through: [a, b], kinds, side: Side::Left, closed: true, area, count: left + on });
        }
        if open > self.value {
            self.value = open;
            self.witness =
                Some(Witness { through: [a, b], kinds, side: Side::Left, closed: false, area, count: left });
        }
    }

    /// True when a line with these counts cannot strictly beat the best so far, for any area in
    /// `[area_low, area_high]`: then its area need not be constructed, and skipping it changes
    /// nothing, not even the witness (ties keep the earlier candidate).
    #[inline]
    pub(crate) fn cannot_improve(&self, left: u32, on: u32, area_low: f64, area_high: f64) -> bool {
        self.fractions[(left + on) as usize] - area_low <= self.value
            && area_high - self.fractions[left as usize] <= self.value
    }

    /// The better of two; `self` on ties.
    pub(crate) fn merge(self, other: Best<'a>) -> Best<'a> {
        if other.value > self.value {
            other
        } else {
            self
        }
    }

    pub(crate) fn finish(self) -> Discrepancy {
        let witness = self.witness.expect("every sample set has at least one candidate line");
        Discrepancy { value: self.value, n: self.n, witness }
    }
}

/// Exact evaluations of many sets, one after another, without allocating: the inner loop of
/// searches and optimisers. Small sets go through [`small`], larger ones through the sequential
/// [`angular`] sweep (a search runs many evaluators in parallel, one per thread, rather than one
/// evaluation on many threads).
#[derive(Default)]
pub struct Evaluator {
    distinct: Distinct,
    fractions: Vec<f64>,
    weights: Vec<u32>,
    scratch: angular::Scratch,
    small: small::SmallScratch,
}

impl Evaluator {
    pub fn new() -> Evaluator {
        Evaluator::default()
    }

    /// The exact half-plane discrepancy of `set`.
    pub fn evaluate(&mut self, set: &SampleSet) -> Discrepancy {
        self.evaluate_points(set.points())
    }

    /// As [`Evaluator::evaluate`], for points already known to be a valid sample set (non-empty,
    /// finite, in `[0, 1]`, no `-0.0`), as a generator or an optimiser produces them.
    pub fn evaluate_points(&mut self, points: &[Point]) -> Discrepancy {
        debug_assert!(SampleSet::new(points.to_vec()).map(|s| s.points() == points).unwrap_or(false));
        self.distinct.refill(points);
        let n = self.distinct.n;
        if self.fractions.len() != n as usize + 1 {
            self.fractions = fractions(n);
        }
        if self.distinct.len() <= small::SMALL_MAX_POINTS {
            return small::discrepancy(&self.distinct, &self.fractions, &mut self.small);
        }
        angular::fill_weights_with_partners(&self.distinct, &mut self.weights);
        angular::discrepancy_of_distinct(&self.distinct, &self.fractions, &self.weights, &mut self.scratch)
    }
}

/// Distinct points of a set, shared by the algorithms.
pub(crate) fn distinct(set: &SampleSet) -> Distinct {
    Distinct::new(set.points())
}
