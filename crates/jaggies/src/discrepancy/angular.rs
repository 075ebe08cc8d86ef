//! Rotating a line about every point: `O(m² log m)` time, `O(m)` memory per thread.
//!
//! # Design note
//!
//! *What.* The same candidate lines as [`super::brute`], with their counts obtained by a rotational
//! sweep instead of by recounting.
//!
//! *How.* Fix a distinct point `c`, the *centre*. Every other distinct point `q` defines the line
//! `c–q`; fold its direction into `(−π/2, π/2]` (multiply `q − c` by −1 when `q` is lexicographically
//! before `c`) and sort the points by folded direction. Points collinear with `c` are equal in this
//! order and form a *group*. Rotate a directed line about `c` from direction `−π/2` (pointing down)
//! counter-clockwise to `π/2`:
//! - at the start, the points strictly to its left are exactly those lexicographically after `c`;
//! - reaching a group, its points lexicographically after `c` leave the left side and lie on the
//!   line, together with `c`; passing it, those lexicographically before `c` join the left side.
//!
//! So each group's line is evaluated with `left` and `on` known in `O(1)`. A line through `k ≥ 2`
//! distinct points is reached from each of them; it is evaluated only from the lexicographically
//! smallest (the one whose group has no point before it), so once. The single-point candidates of
//! `c` ([`boundary_partners`]) are sorted along as entries of weight zero: one that falls in a group
//! of sample points is that group's line, already evaluated; one alone takes the current count.
//!
//! *Exact order, cheaply.* Entries sort by a fixed-point pseudo-angle (`pencil_key`) packed with
//! the point's index into one `u64`, by a counting sort on the top bits (in two levels past 2¹⁶
//! entries, so that the scattered stores stay in cache: `sort_entries`). By the error bound proved
//! at `pencil_key`, two keys at least two units apart are in the exact order
//! (`cmp_pencil_keys`); so the order can be wrong only inside *uncertain runs* of entries whose
//! consecutive keys are closer than that, and everything across runs is certified. Each uncertain
//! run (rare for generic points; the collinear groups of lattices) is sorted with the exact
//! comparator [`cmp_pencil_direction`] (an insertion sort, or a merge sort past a budget, so the worst
//! case stays `O(m log m)`) when the sweep reaches it, and the sweep decides adjacent pairs by the
//! keys where they are two units apart and exactly otherwise. No decision depends on an unchecked
//! float.
//!
//! *Passes.* Per centre: the keys (one loop per half, no scattered store, so they vectorise), the
//! bucket counts, the sort, then pass 1 (groups and counts, branch-free for single points) and
//! pass 2 (evaluation) alternating over chunks of 2,048 entries, so the candidates between them
//! stay in the first-level cache. Per entry that is about 10 ns at `m = 4,096` and 12 ns at
//! `10⁵` on the reference machine (docs/benchmarks.md, "Large n"), against 1.8 ns for one exact
//! orientation test.
//!
//! *Areas.* For a centre strictly inside the pixel, the directions to the four corners are events
//! of the same sweep (`CornerEvents`): between events the rotating line leaves the pixel through
//! fixed edges, decided exactly, so each area is a two-term formula (`area_left_of_chord`).
//!
//! *Pruning.* Rotating about an interior centre, the area is `R²/2`-Lipschitz in the angle (`R` the
//! distance to the farthest corner), and the angle is within a factor 2 of the pseudo-angle; so the
//! key difference to the last line whose area was constructed bounds the area of the next
//! (`area_reach`). When no area in that interval lets the
//! line strictly beat the best so far (`Best::cannot_improve`), its area is not constructed.
//! Skipped lines could not have replaced the best (ties keep the earlier one), so the result, witness
//! included, is the same as without pruning; only fewer areas are built.
//!
//! *Parallelism.* The per-point sweeps are independent; with enough points they run on the current
//! rayon pool (`sweep_centres`), each split of the range of centres keeping one running best. The
//! best keeps every line within a margin of the float maximum and `Best::finish` decides among
//! them exactly with a canonical tie-break, so neither the order of the centres nor the splitting
//! nor the number of threads changes the value or the witness.

use super::{boundary_partners, distinct, fractions, Best, Contender, Discrepancy, Through};
use crate::construct::area_left_of;
use crate::construct::fast::{area_left_of_chord, coordinates_are_regular, Edge};
use crate::predicates::{cmp_pencil_direction, cmp_pencil_keys, pencil_half, pencil_key, Point, Sign};
use crate::progress::{Cancelled, Progress, Quiet};
use crate::sample_set::{Distinct, SampleSet};
use rayon::prelude::*;
use std::cmp::Ordering;

/// Below this many distinct points the sweeps run on the calling thread: spawning costs more than
/// it saves.
const PARALLEL_MIN_POINTS: usize = 96;

/// Bit of an entry set when the point is lexicographically after the centre.
const AFTER_CENTRE: u64 = 1 << 31;
/// The low bits: the point's index.
const INDEX: u64 = (1 << 30) - 1;

/// Per-thread buffers, reused across centres.
#[derive(Default)]
pub(crate) struct Scratch {
    /// The other points and the centre's partners, as `key << 32 | after-centre bit << 31 | index`
    /// (indices `m..` are partners; bit 30 is clear): sorting these `u64`s sorts by key.
    order: Vec<u64>,
    /// Buffers of the counting sort.
    unsorted: Vec<u64>,
    bucket_counts: Vec<u32>,
    fine_counts: Vec<u32>,
    /// The lines a sweep evaluates, collected before any is evaluated (see [`sweep`]).
    candidates: Vec<Candidate>,
    /// Construct every area (tests compare this with the pruned sweep).
    no_pruning: bool,
    /// The contenders' allocation, kept between evaluations.
    contenders: Vec<Contender>,
}

/// A line through the centre to evaluate: the entry of one point on it (the representative: a
/// sample point, or a partner when no sample point is on the line), and its counts.
#[derive(Clone, Copy, Debug, Default)]
struct Candidate {
    entry: u64,
    left: u32,
    on: u32,
}

/// The exact half-plane discrepancy, by rotational sweeps.
pub fn discrepancy(set: &SampleSet) -> Discrepancy {
    discrepancy_with_progress(set, &Quiet).expect("quiet progress never cancels")
}

/// As [`discrepancy`], reporting each centre's sweep to `progress` (in units of the centre's
/// multiplicity: `n` units in all) and stopping when it asks.
pub fn discrepancy_with_progress(set: &SampleSet, progress: &dyn Progress) -> Result<Discrepancy, Cancelled> {
    let d = distinct(set);
    let fractions = fractions(d.n);
    let weights = weights_with_partners(&d);
    if d.len() < PARALLEL_MIN_POINTS {
        let result = discrepancy_of_distinct(&d, &fractions, &weights, &mut Scratch::default());
        return if progress.advance(d.n as u64) { Ok(result) } else { Err(Cancelled) };
    }
    Ok(sweep_centres(&d, &weights, &fractions, 0..d.len(), progress)?.finish(&d))
}

/// Sweeps the centres `range` (indices of distinct points) on the current rayon pool, reporting
/// each to `progress`: the running best of their lines, for [`Best::finish`] or a partial result.
///
/// Each rayon split sweeps a contiguous range of centres with one running best (which makes the
/// pruning stronger); the contenders of all splits are merged, and the exact maximum and its
/// tie-break do not depend on the splitting ([`Best::finish`] decides exactly among every line
/// within a margin of the float maximum).
pub(crate) fn sweep_centres<'f>(
    d: &Distinct,
    weights: &[u32],
    fractions: &'f [f64],
    range: std::ops::Range<usize>,
    progress: &dyn Progress,
) -> Result<Best<'f>, Cancelled> {
    let regular = coordinates_are_regular(&d.points);
    range
        .into_par_iter()
        .try_fold(
            || (Scratch::default(), Best::new(fractions)),
            |(mut scratch, mut best), i| {
                if !progress.advance(d.weights[i] as u64) {
                    return Err(Cancelled);
                }
                sweep(d, weights, i, regular, &mut scratch, &mut best);
                Ok((scratch, best))
            },
        )
        .map(|r| r.map(|(_, best)| best))
        .try_reduce(|| Best::new(fractions), |a, b| Ok(a.merge(b)))
}

/// Sequential, with caller-provided buffers (`weights` from [`weights_with_partners`]): the inner
/// loop of searches that evaluate many small sets.
pub(crate) fn discrepancy_of_distinct(
    d: &Distinct,
    fractions: &[f64],
    weights: &[u32],
    scratch: &mut Scratch,
) -> Discrepancy {
    let best = sweep_sequentially(d, fractions, weights, scratch, 0..d.len());
    let (discrepancy, buffer) = best.finish_keeping_buffer(d);
    scratch.contenders = buffer;
    discrepancy
}

/// The largest float value of the lines [`sweep`] evaluates from `centres` (indices of distinct
/// points): a lower bound on the maximum, up to rounding.
pub(crate) fn largest_from(
    d: &Distinct,
    fractions: &[f64],
    weights: &[u32],
    scratch: &mut Scratch,
    centres: &[usize],
) -> f64 {
    let best = sweep_sequentially(d, fractions, weights, scratch, centres.iter().copied());
    let (value, _, buffer) = best.into_parts();
    scratch.contenders = buffer;
    value
}

/// The sweeps of `centres` on the calling thread, into a best that holds the contenders'
/// allocation (hand it back to `scratch.contenders`).
fn sweep_sequentially<'f>(
    d: &Distinct,
    fractions: &'f [f64],
    weights: &[u32],
    scratch: &mut Scratch,
    centres: impl Iterator<Item = usize>,
) -> Best<'f> {
    let mut best = Best::with_buffer(fractions, std::mem::take(&mut scratch.contenders));
    let regular = coordinates_are_regular(&d.points);
    for i in centres {
        sweep(d, weights, i, regular, scratch, &mut best);
    }
    best
}

/// The multiplicities of the distinct points followed by six zeros, the weights of a centre's
/// partners (entries `m..m + 6`), so that counting needs no branch on the kind of entry.
pub(crate) fn weights_with_partners(d: &Distinct) -> Vec<u32> {
    let mut weights = Vec::with_capacity(d.len() + 6);
    fill_weights_with_partners(d, &mut weights);
    weights
}

pub(crate) fn fill_weights_with_partners(d: &Distinct, weights: &mut Vec<u32>) {
    weights.clear();
    weights.extend(d.weights.iter().copied().chain([0; 6]));
}

#[inline]
fn index_of(entry: u64) -> usize {
    (entry & INDEX) as usize
}

#[inline]
fn key_of(entry: u64) -> u32 {
    (entry >> 32) as u32
}

#[inline]
fn half_of(entry: u64) -> Sign {
    if entry & AFTER_CENTRE != 0 {
        Sign::Positive
    } else {
        Sign::Negative
    }
}

/// The points a sweep talks about: the distinct sample points, then the centre's partners.
struct Pencil<'a> {
    d: &'a Distinct,
    centre: Point,
    partners: &'a [Point],
}

impl Pencil<'_> {
    #[inline]
    fn point(&self, entry: u64) -> Point {
        let j = index_of(entry);
        if j < self.d.len() {
            self.d.points[j]
        } else {
            self.partners[j - self.d.len()]
        }
    }

    /// The exact order of two entries by the folded direction of their line to the centre.
    #[inline]
    fn cmp_exact(&self, a: u64, b: u64) -> Ordering {
        cmp_pencil_direction(self.centre, self.point(a), half_of(a), self.point(b), half_of(b))
    }

    /// Sorts an uncertain run exactly: insertion sort (one comparison per entry plus one per
    /// inversion), or a merge sort when inversions are many.
    fn sort_exactly(&self, run: &mut [u64]) {
        let budget = 4 * run.len() + 32;
        let mut repairs = 0;
        for k in 1..run.len() {
            let mut j = k;
            while j > 0 && self.cmp_exact(run[j], run[j - 1]) == Ordering::Less {
                run.swap(j, j - 1);
                j -= 1;
                repairs += 1;
            }
            if repairs > budget {
                run.sort_by(|&a, &b| self.cmp_exact(a, b));
                return;
            }
        }
    }
}

/// Sorts the entries in `unsorted` by key (then index), in `O(m)` for spread keys: the sweeps'
/// ordering. Returns the buffer that holds the result (the other is left as scratch).
///
/// Below [`TWO_LEVEL_MIN`] entries, one counting sort on the key's top bits, into about one bucket
/// per entry ([`BucketSort`]). From there its buffers outgrow the second-level cache and the
/// scattered stores miss it, so the entries are first distributed by their top [`COARSE_BITS`] bits
/// (a few hundred output streams, each written sequentially), and each coarse bucket, a few
/// kilobytes, is then sorted by the same counting sort inside the first-level cache, back into
/// `unsorted`.
fn sort_entries<'b>(
    unsorted: &'b mut [u64],
    order: &'b mut [u64],
    counts: &mut Vec<u32>,
    fine_counts: &mut Vec<u32>,
) -> &'b mut [u64] {
    if unsorted.len() < TWO_LEVEL_MIN {
        BucketSort::new(unsorted.len(), 0, counts).sort(unsorted, counts, order);
        return order;
    }
    // The first level is the same counting sort on the top bits, without the repair passes: its
    // buckets are sorted by the second level. Scattering leaves counts[b] where bucket b ends.
    let coarse = BucketSort::with_bits(COARSE_BITS, 0, counts);
    coarse.count(unsorted, counts);
    coarse.scatter(unsorted, counts, order);
    let mut start = 0;
    for &end in &counts[..1 << COARSE_BITS] {
        let (from, to) = (&order[start..end as usize], &mut unsorted[start..end as usize]);
        BucketSort::new(from.len(), COARSE_BITS, fine_counts).sort(from, fine_counts, to);
        start = end as usize;
    }
    unsorted
}

/// From this many entries [`sort_entries`] sorts in two levels. Measured at 2¹⁵ entries one level
/// is faster (its buffers fit the 2 MB second-level cache), at 10⁵ two levels are.
const TWO_LEVEL_MIN: usize = 1 << 16;
/// The top bits of the first level of [`sort_entries`]: 256 output streams.
const COARSE_BITS: u32 = 8;

/// A counting sort on the key's top bits below the `skip` bits that all its entries share, into
/// about one bucket per entry ([`BucketSort::sort`]): [`BucketSort::count`] counts them per bucket
/// (`counts[bucket + 1]`), [`BucketSort::scatter`] puts them in bucket order into `order`, then
/// one branch-free compare-exchange pass and one insertion pass fix the buckets holding several
/// entries. When many keys share a bucket
/// (lattices, collinear points) the insertion pass exceeds its budget and a comparison sort takes
/// over.
struct BucketSort {
    skip: u32,
    shift: u32,
}

impl BucketSort {
    /// Below this many entries a comparison sort wins.
    const MIN_ENTRIES: usize = 8;

    /// About one bucket per entry: `2^bits ≥ entries`.
    fn new(entries: usize, skip: u32, counts: &mut Vec<u32>) -> BucketSort {
        BucketSort::with_bits(usize::BITS - (entries.max(2) - 1).leading_zeros(), skip, counts)
    }

    /// `2^bits` buckets, with `counts` cleared for them.
    fn with_bits(bits: u32, skip: u32, counts: &mut Vec<u32>) -> BucketSort {
        counts.clear();
        counts.resize((1 << bits) + 1, 0);
        BucketSort { skip, shift: 64 - bits }
    }

    #[inline]
    fn bucket(&self, entry: u64) -> usize {
        ((entry << self.skip) >> self.shift) as usize
    }

    fn count(&self, unsorted: &[u64], counts: &mut [u32]) {
        for &e in unsorted {
            counts[self.bucket(e) + 1] += 1;
        }
    }

    /// Sorts `unsorted` into `order` (`counts` as [`BucketSort::new`] left them).
    fn sort(&self, unsorted: &[u64], counts: &mut [u32], order: &mut [u64]) {
        let m = unsorted.len();
        if m < BucketSort::MIN_ENTRIES {
            order.copy_from_slice(unsorted);
            order.sort_unstable();
            return;
        }
        self.count(unsorted, counts);
        self.scatter(unsorted, counts, order);
        BucketSort::repair(order);
    }

    /// Puts the counted entries into `order` bucket by bucket, each bucket in input order; leaves
    /// `counts[b]` where bucket `b` ends.
    fn scatter(&self, unsorted: &[u64], counts: &mut [u32], order: &mut [u64]) {
        let mut total = 0;
        for c in counts.iter_mut() {
            total += *c;
            *c = total;
        }
        for &e in unsorted {
            let slot = &mut counts[self.bucket(e)];
            order[*slot as usize] = e;
            *slot += 1;
        }
    }

    /// Sorts an order whose buckets are in place but not sorted inside.
    fn repair(order: &mut [u64]) {
        let m = order.len();
        // Most buckets hold one or two entries, the two in random order: one compare-exchange pass
        // puts those right without the mispredictions of an insertion sort. The larger of each pair
        // is carried in a register, not stored and reloaded: that store-to-load chain was the cost.
        let mut carried = order[0];
        for k in 1..m {
            let next = order[k];
            order[k - 1] = carried.min(next);
            carried = carried.max(next);
        }
        order[m - 1] = carried;
        let budget = 4 * m;
        let mut moves = 0;
        for k in 1..m {
            let e = order[k];
            if order[k - 1] <= e {
                continue;
            }
            let mut j = k;
            while j > 0 && order[j - 1] > e {
                order[j] = order[j - 1];
                j -= 1;
            }
            order[j] = e;
            moves += k - j;
            if moves > budget {
                order.sort_unstable();
                return;
            }
        }
    }
}

/// For consecutive entries of a key-sorted order (`key(a) ≤ key(b)`): true when the keys certify
/// `a < b`, which for sorted keys is [`cmp_pencil_keys`]`(key(a), key(b)) == Some(Less)`.
#[inline]
fn certainly_before(a: u64, b: u64) -> bool {
    debug_assert_eq!((b >> 32) >= (a >> 32) + 2, cmp_pencil_keys(key_of(a), key_of(b)) == Some(Ordering::Less));
    (b >> 32) >= (a >> 32) + 2
}

/// Sorts exactly the uncertain run of a key-sorted order that starts at `start`: the maximal run of
/// entries whose consecutive keys are too close to certify their order (`certainly_before` fails
/// between `start` and `start + 1`). Returns where it ends. Entries of different runs are certified
/// in order by their keys whatever their order inside a run, and after the sort the last entry's key
/// is still at most the largest of the run, so the pair across the run's end stays certain. Runs are
/// rare for generic points (and are the collinear groups of lattices).
fn sort_uncertain_run(pencil: &Pencil, order: &mut [u64], start: usize) -> usize {
    let mut end = start + 2;
    while end < order.len() && !certainly_before(order[end - 1], order[end]) {
        end += 1;
    }
    pencil.sort_exactly(&mut order[start..end]);
    end
}

/// How far the area left of a line through an interior centre can move while the line turns from
/// one direction to another whose [`pencil_key`] is `key_difference` units later, including the
/// rounding of both constructed areas; `lipschitz` is [`area_lipschitz`] of the centre.
///
/// `|dA/dθ| = |r₁² − r₂²| / 2 ≤ R²/2` (`r₁, r₂` are the distances from the centre to where the line
/// leaves the pixel, at most the distance `R` to the farthest corner), the pseudo-angle has
/// `dt/dθ ≥ 1/2`, and keys are `t` in units of `1/(2^31 − 1)` within one unit each way (`1/2 +
/// 10⁻⁵`, in fact): `|ΔA| ≤ (R²/2)·2·(Δkey + 2)/(2^31 − 1)`. The `1e-12` covers the constructions'
/// rounding (about `1e-15`) with room to spare.
#[inline]
pub(crate) fn area_reach(key_difference: u32, lipschitz: f64) -> f64 {
    (key_difference as f64 + 2.0) * (2.0 / 2147483647.0) * lipschitz + 1e-12
}

/// Strictly inside the pixel: the centres whose areas follow the chord formula and may be pruned
/// (on the boundary the chord shapes degenerate).
pub(crate) fn is_interior(p: Point) -> bool {
    p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0
}

/// `R²/2` for the distance `R` from `centre` to the farthest pixel corner, rounded up generously
/// (it bounds a pruning interval; see [`area_reach`]).
pub(crate) fn area_lipschitz(centre: Point) -> f64 {
    let dx = centre.x.max(1.0 - centre.x);
    let dy = centre.y.max(1.0 - centre.y);
    (dx * dx + dy * dy) / 2.0 * (1.0 + 1e-9)
}

/// The directions from an interior centre to the pixel's corners, as events of the sweep: between
/// two events, the forward and the backward ray of the rotating line leave the pixel through fixed
/// edges, so each line's area is a fixed-shape polygon ([`area_left_of_chord`]).
pub(crate) struct CornerEvents {
    centre: Point,
    /// Forward exits: bottom until the direction of corner (1,0), right until (1,1), then top.
    /// Backward exits: top until the folded direction of (0,1), left until (0,0), then bottom.
    thresholds: [[(Point, Sign, u32); 2]; 2],
}

impl CornerEvents {
    const FORWARD: [Edge; 3] = [Edge::Bottom, Edge::Right, Edge::Top];
    const BACKWARD: [Edge; 3] = [Edge::Top, Edge::Left, Edge::Bottom];

    pub(crate) fn new(centre: Point) -> CornerEvents {
        let event = |corner: Point| {
            let half = pencil_half(centre, corner);
            (corner, half, pencil_key(centre, corner, half))
        };
        CornerEvents {
            centre,
            thresholds: [
                [event(Point::new(1.0, 0.0)), event(Point::new(1.0, 1.0))],
                [event(Point::new(0.0, 1.0)), event(Point::new(0.0, 0.0))],
            ],
        }
    }

    /// The exit edges of the line through the centre and `q` (on the side `q_half` of it, with key
    /// `key`): how many corner directions of each kind its direction is past, decided by the keys
    /// where they are two units apart and exactly otherwise.
    #[inline]
    pub(crate) fn exits(&self, q: Point, q_half: Sign, key: u32) -> (Edge, Edge) {
        let mut passed = [0usize; 2];
        for (side, count) in passed.iter_mut().enumerate() {
            for &(corner, half, corner_key) in &self.thresholds[side] {
                // cmp_pencil_keys, spelled out: keys two units apart decide.
                let past = if key >= corner_key.saturating_add(2) {
                    true
                } else if key.saturating_add(2) <= corner_key {
                    false
                } else {
                    cmp_pencil_direction(self.centre, q, q_half, corner, half) == Ordering::Greater
                };
                *count += past as usize;
            }
        }
        (CornerEvents::FORWARD[passed[0]], CornerEvents::BACKWARD[passed[1]])
    }
}

/// Evaluates every candidate line through the `i`-th distinct point that this point is responsible
/// for: group lines where it is lexicographically smallest, and its single-point candidates.
/// `regular` is [`coordinates_are_regular`] of the set: when false, the chord formula is not used.
pub(crate) fn sweep(d: &Distinct, weights: &[u32], i: usize, regular: bool, scratch: &mut Scratch, best: &mut Best) {
    let centre = d.points[i];
    let centre_weight = d.weights[i];
    let m = d.len();
    assert!(m + 6 <= INDEX as usize, "at most 2^30 distinct points");
    debug_assert_eq!(weights.len(), m + 6, "weights of the points, then zeros for partners");
    let partners = boundary_partners(centre);
    let pencil = Pencil { d, centre, partners: partners.as_slice() };
    let Scratch { order, unsorted, bucket_counts, fine_counts, candidates, no_pruning, .. } = scratch;

    // Every other point and every partner, with its key and side; the points after the centre are
    // the ones left of the starting direction. The distinct points are in lexicographic order, so
    // the points after the centre are those after it in the array: no comparison needed.
    let entry = |j: usize, q: Point, half: Sign| {
        let after = (half == Sign::Positive) as u64;
        (pencil_key(centre, q, half) as u64) << 32 | after << 31 | j as u64
    };
    let entries = m - 1 + pencil.partners.len();
    // Every slot of these buffers is written before it is read: grow them, never clear them.
    grow(unsorted, entries);
    grow(order, entries);
    grow(candidates, entries.min(CHUNK + 1));
    // The keys first, then the bucket counts: apart, the key loops have no scattered store and
    // the compiler runs them two lanes at a time.
    let (before, rest) = unsorted[..entries].split_at_mut(i);
    let (after, partner_slots) = rest.split_at_mut(m - 1 - i);
    for (j, (slot, &q)) in before.iter_mut().zip(&d.points[..i]).enumerate() {
        *slot = entry(j, q, Sign::Negative);
    }
    for (j, (slot, &q)) in after.iter_mut().zip(&d.points[i + 1..]).enumerate() {
        *slot = entry(i + 1 + j, q, Sign::Positive);
    }
    for (k, (slot, &b)) in partner_slots.iter_mut().zip(pencil.partners).enumerate() {
        *slot = entry(m + k, b, pencil_half(centre, b));
    }
    let mut left: u32 = weights[i + 1..m].iter().sum();
    let unit_weights = d.n as usize == m;
    let order = sort_entries(&mut unsorted[..entries], &mut order[..entries], bucket_counts, fine_counts);

    // On the pixel's boundary the chord shapes degenerate; those centres use the general clipping.
    let mut evaluator = Evaluation {
        pencil: &pencil,
        interior: is_interior(centre),
        regular,
        pruning: !*no_pruning,
        corners: CornerEvents::new(centre),
        last_area: None,
        lipschitz: area_lipschitz(centre),
    };

    // Pass 1 cuts the order into groups and collects the lines to evaluate; pass 2 evaluates them.
    // They alternate over chunks of the order, so that the candidates stay in the first-level cache
    // rather than making a round trip through memory at large `m`. Almost every group is a single
    // point, after or before the centre at random: that case is counted without branches.
    //
    // The key-sorted order is made exact as the pass goes: where consecutive keys certify the
    // order, a group ends; where they do not, the uncertain run starting there is sorted exactly
    // (once: `exact_until`) and group ends inside it are decided by the exact comparator.
    let len = order.len();
    let mut exact_until = 0;
    let mut k = 0;
    while k < len {
        let chunk_end = (k + CHUNK).min(len);
        let mut count = 0;
        while k < chunk_end {
            let entry = order[k];
            // k always starts a group: a group of one entry ends where it starts.
            if k + 1 == len || certainly_before(entry, order[k + 1]) {
                // Without duplicates every sample weighs one and every partner nothing: no load,
                // which at large `m` is a miss in the weights.
                let j = index_of(entry);
                let weight = if unit_weights { (j < m) as u32 } else { weights[j] };
                let mask = after_mask(entry);
                let (after, before) = (weight & mask, weight & !mask);
                let left_of_line = left - after;
                candidates[count] = Candidate { entry, left: left_of_line, on: centre_weight + after };
                // Evaluated here if the point is after the centre, or if it is a partner (weight 0).
                count += (before == 0) as usize;
                left = left_of_line + before;
                k += 1;
                continue;
            }
            // A group of several entries (collinear points, or partners on a sample line), or of
            // one whose key is close to the next; it may run past the chunk's end, only a hint.
            if k >= exact_until {
                exact_until = sort_uncertain_run(&pencil, order, k);
            }
            let entry = order[k];
            let (mut after, mut before) = (0u32, 0u32);
            let mut representative = entry;
            let mut has_sample = false;
            let mut e = k;
            loop {
                let entry = order[e];
                let j = index_of(entry);
                let mask = after_mask(entry);
                after += weights[j] & mask;
                before += weights[j] & !mask;
                if j < m && !has_sample {
                    has_sample = true;
                    representative = entry;
                }
                e += 1;
                if e == len || certainly_before(entry, order[e]) || pencil.cmp_exact(entry, order[e]) == Ordering::Less
                {
                    break;
                }
            }
            let left_of_line = left - after;
            // A sample line is evaluated from its lexicographically smallest point; a line of
            // partners only is a single-point candidate of the centre.
            candidates[count] = Candidate { entry: representative, left: left_of_line, on: centre_weight + after };
            count += (before == 0 || !has_sample) as usize;
            left = left_of_line + before;
            k = e;
        }
        for c in &candidates[..count] {
            evaluator.evaluate(c, best);
        }
    }
}

/// Entries of the order per chunk of [`sweep`]'s two passes: 2¹¹ candidates are 32 KB.
const CHUNK: usize = 2048;

/// Pass 2 of [`sweep`]: the state of one centre's evaluations.
struct Evaluation<'a> {
    pencil: &'a Pencil<'a>,
    /// The centre is strictly inside the pixel: the chord formula and pruning apply.
    interior: bool,
    /// [`coordinates_are_regular`] of the set: when false, the chord formula is not used.
    regular: bool,
    pruning: bool,
    corners: CornerEvents,
    /// The last area constructed at this centre and its line's key, for pruning.
    last_area: Option<(f64, u32)>,
    lipschitz: f64,
}

impl Evaluation<'_> {
    #[inline]
    fn evaluate(&mut self, c: &Candidate, best: &mut Best) {
        let key = key_of(c.entry);
        // Decided from the key and the counts alone: a pruned line never touches its point, which at
        // large `m` is a cache miss.
        let prunable = self.interior
            && self.pruning
            && self.last_area.is_some_and(|(area, last_key)| {
                let reach = area_reach(key.abs_diff(last_key), self.lipschitz);
                best.cannot_improve(c.left, c.on, area - reach, area + reach)
            });
        if prunable {
            return;
        }
        let m = self.pencil.d.len();
        let centre = self.pencil.centre;
        let j = index_of(c.entry);
        let q = self.pencil.point(c.entry);
        // The line runs from the centre towards the lexicographically later point.
        let (from, to, kinds) = if j < m {
            (centre, q, [Through::Sample, Through::Sample])
        } else if half_of(c.entry) == Sign::Positive {
            (centre, q, [Through::Sample, Through::Boundary])
        } else {
            (q, centre, [Through::Boundary, Through::Sample])
        };
        if !self.interior {
            best.offer(from, to, kinds, c.left, c.on);
            return;
        }
        // Directed towards the later point: its direction is the folded one, `u.0 ≥ 0`.
        let u = (to.x - from.x, to.y - from.y);
        let area = if self.regular {
            let (forward, backward) = self.corners.exits(q, half_of(c.entry), key);
            area_left_of_chord(centre, u, forward, backward)
        } else {
            // A set with coordinates within 2^-900 of zero: the general clipping, which has no
            // quotient to overflow.
            area_left_of(from, to)
        };
        best.offer_with_area(from, to, kinds, c.left, c.on, area);
        self.last_area = Some((area, key));
    }
}

/// Makes `buffer` at least `len` long, keeping (stale) contents.
fn grow<T: Default + Clone>(buffer: &mut Vec<T>, len: usize) {
    if buffer.len() < len {
        buffer.resize(len, T::default());
    }
}

/// All ones when the entry's point is after the centre, else zero: for counting without branches.
#[inline]
fn after_mask(entry: u64) -> u32 {
    0u32.wrapping_sub(((entry & AFTER_CENTRE) >> 31) as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn generated(seed: u64, n: usize) -> SampleSet {
        // Lattices and random points, with duplicates.
        let mut rng = crate::sampling::rng::Rng::new(seed);
        let lattice = seed % 3 == 0;
        SampleSet::new(
            (0..n)
                .map(|_| {
                    let (x, y) = (rng.unit(), rng.unit());
                    if lattice {
                        Point::new((x * 9.0).floor() / 8.0, (y * 9.0).floor() / 8.0)
                    } else {
                        Point::new(x, y)
                    }
                })
                .collect(),
        )
        .unwrap()
    }

    /// Both levels of the counting sort against the standard library's sort: spread keys, keys
    /// crowded into a few buckets (lattices), equal keys and the extreme keys, on both sides of
    /// [`TWO_LEVEL_MIN`].
    #[test]
    fn sort_entries_sorts_like_the_standard_sort() {
        let mut rng = crate::sampling::rng::Rng::new(7);
        let (mut counts, mut fine_counts) = (Vec::new(), Vec::new());
        for len in [0, 1, 7, 8, 1000, TWO_LEVEL_MIN - 1, TWO_LEVEL_MIN, 200_003] {
            for kind in 0..4 {
                let entries: Vec<u64> = (0..len)
                    .map(|j| {
                        let key = match kind {
                            0 => (rng.unit() * 4294967294.0) as u64,
                            1 => (rng.below(40) << 26) + rng.below(3),
                            2 => 1 << 31,
                            _ => [0, 4294967294][j % 2],
                        };
                        key << 32 | rng.below(2) << 31 | j as u64
                    })
                    .collect();
                let mut expected = entries.clone();
                expected.sort_unstable();
                let (mut unsorted, mut order) = (entries.clone(), vec![0; len]);
                let sorted = sort_entries(&mut unsorted, &mut order, &mut counts, &mut fine_counts);
                assert!(sorted == expected.as_slice(), "len {len}, kind {kind}");
            }
        }
    }

    #[test]
    fn pruning_changes_nothing_not_even_the_witness() {
        for seed in 0..300u64 {
            let set = generated(seed, 1 + (seed as usize * 7) % 120);
            let d = distinct(&set);
            let fractions = fractions(d.n);
            let weights = weights_with_partners(&d);
            let pruned = discrepancy_of_distinct(&d, &fractions, &weights, &mut Scratch::default());
            let full = discrepancy_of_distinct(
                &d,
                &fractions,
                &weights,
                &mut Scratch { no_pruning: true, ..Scratch::default() },
            );
            assert_eq!(pruned, full, "seed {seed}");
        }
    }

    #[test]
    fn threads_and_splitting_change_nothing() {
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let three = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
        for seed in 0..40u64 {
            let set = generated(seed, PARALLEL_MIN_POINTS + (seed as usize * 13) % 200);
            let d = distinct(&set);
            let sequential =
                discrepancy_of_distinct(&d, &fractions(d.n), &weights_with_partners(&d), &mut Scratch::default());
            for pool in [&one, &two, &three] {
                assert_eq!(pool.install(|| discrepancy(&set)), sequential, "seed {seed}");
            }
        }
    }
}
