//! The exact L∞ star discrepancy in two dimensions, with a witness box.
//!
//! # Design note
//!
//! *What.* `D*(S) = sup_{x,y} max(x·y − |S ∩ [0,x)×[0,y)|/n, |S ∩ [0,x]×[0,y]|/n − x·y)`
//! (`docs/measures.md`): open boxes hold too few points, closed ones too many. The supremum is
//! attained with `x ∈ X = {x_i} ∪ {1}` and `y ∈ Y = {y_i} ∪ {1}`.
//!
//! *How.* Sweep `x` over `X` in increasing order, keeping a histogram of the points left of it by
//! the rank of their `y` in `Y`. At each `x` one prefix sum over the histogram gives every open
//! box's count (points with `p.x < x`), the points with `p.x = x` are added, and a second prefix
//! sum gives every closed box's count. `O(|X|·|Y|) = O(n²)` time, `O(n)` memory; blocks of `X` run
//! in parallel, each starting from its own histogram.
//!
//! *Exactness.* Counts are exact comparisons of input coordinates. A box's value is computed in
//! floating point with an error below `3·2⁻⁵⁴` (one product, one quotient, one difference, all
//! below 1); every box within `MARGIN` (`2⁻⁵⁰`) of the largest is a contender, and the contenders are
//! evaluated exactly ([`crate::exact`]): `x·y − c/n` is a ratio of integers. The value is the exact
//! maximum, correctly rounded. The witness is the first maximal box by `(x, y)`, open before closed.
//!
//! *Oracle.* [`brute`]: every box of `X × Y`, counted by a scan, every value exact: `O(n³)`.
//!
//! *Reference.* Clément, Doerr, Klamroth and Paquete, "Constructing optimal L∞ star discrepancy
//! sets" (2023), for the optimal values the optimiser is compared with.

use crate::exact::{box_value, ExactValue};
use crate::predicates::Point;
use crate::progress::{Cancelled, Progress};
use rayon::prelude::*;
use std::cmp::Ordering;

/// Boxes whose floating-point value is within this of the largest are evaluated exactly: more than
/// twice the error bound `3·2⁻⁵⁴`.
const MARGIN: f64 = 1.0 / (1u64 << 50) as f64;

/// The anchored box attaining the star discrepancy: `[0, x) × [0, y)` (open) or `[0, x] × [0, y]`
/// (closed), with `corner = (x, y)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarWitness {
    /// The box's far corner `(x, y)`.
    pub corner: Point,
    /// Closed (holds its far edges: too many points) or open (too few).
    pub closed: bool,
    /// `x·y`, correctly rounded.
    pub area: f64,
    /// The samples in the box, with multiplicity.
    pub count: u32,
}

/// The star discrepancy of a set and a box attaining it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarDiscrepancy {
    /// The exact value, correctly rounded to the nearest double.
    pub value: f64,
    /// The number of points, with multiplicity.
    pub n: u32,
    /// The first box attaining it, by `(x, y)`, open before closed.
    pub witness: StarWitness,
}

impl StarDiscrepancy {
    /// The witness box in words, for people.
    pub fn description_of_witness(&self, n: u32) -> String {
        let w = &self.witness;
        let (open, close) = if w.closed { ("[", "]") } else { ("[", ")") };
        format!(
            "the {} box {open}0, {}{close} × {open}0, {}{close}: {} of {n} points, area {}",
            if w.closed { "closed" } else { "open" },
            w.corner.x,
            w.corner.y,
            w.count,
            w.area
        )
    }

    /// The exact value, a rational number.
    pub fn exact(&self) -> ExactValue {
        let w = &self.witness;
        box_value(w.corner.x, w.corner.y, w.count, self.n, w.closed).expect("the maximum is not negative")
    }
}

/// A candidate box: indices into `X` and `Y`, closed or not, and its count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct BoxKey {
    x: usize,
    y: usize,
    closed: bool,
    count: u32,
}

/// The largest floating-point value seen, and the boxes near it.
struct Contenders {
    best: f64,
    boxes: Vec<BoxKey>,
    values: Vec<f64>,
}

impl Contenders {
    fn new() -> Contenders {
        Contenders { best: f64::NEG_INFINITY, boxes: Vec::new(), values: Vec::new() }
    }

    #[inline]
    fn offer(&mut self, value: f64, key: impl FnOnce() -> BoxKey) {
        debug_assert!(value.is_finite());
        if value < self.best - MARGIN {
            return;
        }
        if value > self.best {
            self.best = value;
            if self.boxes.len() > 64 {
                self.prune();
            }
        }
        self.boxes.push(key());
        self.values.push(value);
    }

    fn prune(&mut self) {
        let floor = self.best - MARGIN;
        let mut kept = 0;
        for i in 0..self.boxes.len() {
            if self.values[i] >= floor {
                self.boxes[kept] = self.boxes[i];
                self.values[kept] = self.values[i];
                kept += 1;
            }
        }
        self.boxes.truncate(kept);
        self.values.truncate(kept);
    }

    fn merge(mut self, other: Contenders) -> Contenders {
        self.best = self.best.max(other.best);
        self.boxes.extend(other.boxes);
        self.values.extend(other.values);
        self.prune();
        self
    }
}

/// The sorted distinct coordinates with 1 added.
fn candidates(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut c: Vec<f64> = values.chain(std::iter::once(1.0)).collect();
    c.sort_by(f64::total_cmp);
    c.dedup();
    c
}

/// The number of `x` candidates of `points`, the units [`star`] reports: distinct `x`, and 1.
pub fn x_candidates(points: &[Point]) -> usize {
    candidates(points.iter().map(|p| p.x)).len()
}

/// The exact star discrepancy of `points` (a valid sample set: finite, in `[0, 1]`, no `-0.0`),
/// reporting one unit per `x` candidate (`distinct x + 1` in all).
pub fn star(points: &[Point], progress: &dyn Progress) -> Result<StarDiscrepancy, Cancelled> {
    let n = points.len() as u32;
    let xs = candidates(points.iter().map(|p| p.x));
    let ys = candidates(points.iter().map(|p| p.y));
    let rank_of = |y: f64| ys.binary_search_by(|c| c.total_cmp(&y)).expect("every y is a candidate");
    // Points in increasing x, with their y ranks.
    let mut by_x: Vec<(f64, usize)> = points.iter().map(|p| (p.x, rank_of(p.y))).collect();
    by_x.sort_by(|a, b| a.0.total_cmp(&b.0));
    let fractions: Vec<f64> = (0..=n).map(|c| c as f64 / n as f64).collect();

    let block = |range: std::ops::Range<usize>| -> Result<Contenders, Cancelled> {
        let mut histogram = vec![0u32; ys.len()];
        let mut next = by_x.partition_point(|&(x, _)| x < xs[range.start]);
        for &(_, r) in &by_x[..next] {
            histogram[r] += 1;
        }
        let mut contenders = Contenders::new();
        for xi in range {
            let x = xs[xi];
            // Open boxes [0, x) × [0, y): the points with p.x < x and p.y < y.
            let mut running = 0u32;
            for (yi, &y) in ys.iter().enumerate() {
                let count = running;
                contenders.offer(x * y - fractions[count as usize], || BoxKey { x: xi, y: yi, closed: false, count });
                running += histogram[yi];
            }
            while next < by_x.len() && by_x[next].0 == x {
                histogram[by_x[next].1] += 1;
                next += 1;
            }
            // Closed boxes [0, x] × [0, y].
            let mut running = 0u32;
            for (yi, &y) in ys.iter().enumerate() {
                running += histogram[yi];
                let count = running;
                contenders.offer(fractions[count as usize] - x * y, || BoxKey { x: xi, y: yi, closed: true, count });
            }
            if !progress.advance(1) {
                return Err(Cancelled);
            }
        }
        Ok(contenders)
    };
    // Blocks of x candidates: one for small sets, enough to balance the threads for large ones.
    let blocks = if points.len() < 512 { 1 } else { (4 * rayon::current_num_threads()).min(xs.len()) };
    let size = xs.len().div_ceil(blocks);
    let ranges: Vec<_> = (0..xs.len()).step_by(size).map(|s| s..(s + size).min(xs.len())).collect();
    let parts: Vec<Contenders> = if ranges.len() == 1 {
        vec![block(ranges[0].clone())?]
    } else {
        ranges.into_par_iter().map(block).collect::<Result<_, _>>()?
    };
    let merged = parts.into_iter().reduce(Contenders::merge).expect("at least one block");
    Ok(finish(&merged.boxes, &xs, &ys, n))
}

/// The first box of the largest exact value, by `(x, y)`, open before closed.
fn finish(boxes: &[BoxKey], xs: &[f64], ys: &[f64], n: u32) -> StarDiscrepancy {
    let mut sorted = boxes.to_vec();
    sorted.sort();
    let mut best: Option<(ExactValue, BoxKey)> = None;
    for key in sorted {
        let Some(value) = box_value(xs[key.x], ys[key.y], key.count, n, key.closed) else { continue };
        if best.as_ref().is_none_or(|(b, _)| value.cmp(b) == Ordering::Greater) {
            best = Some((value, key));
        }
    }
    let (value, key) = best.expect("the closed box at (1, 1) has value 0");
    let (x, y) = (xs[key.x], ys[key.y]);
    StarDiscrepancy {
        value: value.to_f64(),
        n,
        witness: StarWitness { corner: Point::new(x, y), closed: key.closed, area: x * y, count: key.count },
    }
}

/// The oracle: every box of `X × Y` counted by a scan and evaluated exactly. `O(n³)`.
pub fn brute(points: &[Point]) -> StarDiscrepancy {
    let n = points.len() as u32;
    let xs = candidates(points.iter().map(|p| p.x));
    let ys = candidates(points.iter().map(|p| p.y));
    let mut boxes = Vec::new();
    for (xi, &x) in xs.iter().enumerate() {
        for (yi, &y) in ys.iter().enumerate() {
            let open = points.iter().filter(|p| p.x < x && p.y < y).count() as u32;
            let closed = points.iter().filter(|p| p.x <= x && p.y <= y).count() as u32;
            boxes.push(BoxKey { x: xi, y: yi, closed: false, count: open });
            boxes.push(BoxKey { x: xi, y: yi, closed: true, count: closed });
        }
    }
    finish(&boxes, &xs, &ys, n)
}
