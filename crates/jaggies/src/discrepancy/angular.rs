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
//! keys where they are two units apart and exactly otherwise (with the insertion sort's own
//! comparisons where it moved nothing: `ExactRun`, so that a lattice's collinear groups, already
//! in order, are compared once). No decision depends on an unchecked float.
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
//! *Skipping centres, or most of their directions.* From 256 points (`CENTRE_BOUND_MIN_POINTS`),
//! before a centre's entries are even made, one pass counts its points by direction range and side,
//! unsorted, and bounds every line through it from those counts and the areas at the ranges' ends
//! (`centre_verdict`): when no line can come within the margin of the best so far, the centre is
//! skipped. When only some ranges fail, only the entries of the span from the first failing range
//! to the last (one key unit more each way, for the keys' error) are sorted and swept, from the
//! count at the span's start (`keep_span`), provided the keys certify the cut (two units clear of
//! the rest on both sides; otherwise, and when the span is a quarter of all directions or more,
//! the whole sweep runs). A pilot of every 32nd centre (`PILOT_STRIDE`) runs first so that the rest
//! start from a best near the maximum; where the bound keeps failing (lattices, whose every centre
//! reaches it), it backs off. On 4,096 random points 95% of the centres are skipped and almost all
//! the rest are swept over a span (about 20 of their 4,095 entries), and a skipped centre costs a
//! fraction of a sweep: one key per point (all keys first, a loop without scattered stores, then
//! the counts, one side at a time) and `O(F)` for the ranges, tested eight at a time as one union
//! range and one by one only where the union fails (docs/benchmarks.md, "Large n"). The loop of
//! the union tests is a function of its own, out of line (`next_failing_group`): inlined into the
//! sweep, it kept its counters on the stack, and 4,096 random points took 5% longer. Neither a
//! skipped centre nor a skipped direction holds a contender, so the value and the witness are the
//! same as without them.
//!
//! *Spans only* (`sweep_spans`). After a few points move, a centre's lines change only within
//! the spans of directions the moved points crossed (`super::incremental`). Its entries are made
//! as for a whole sweep, then each span is cut from them as by `keep_span`, all spans in one pass
//! over the keys as `u32` columns (`keep_spans`), and only the kept entries are sorted and swept,
//! from the count at each span's start. The same passes as the whole sweep (`Pass::sweep_kept`)
//! evaluate them, so each line's value is the same, bit for bit.
//!
//! *Parallelism.* The per-point sweeps are independent; with enough points they run on the current
//! rayon pool (`sweep_centres`), each split of the range of centres keeping one running best. The
//! best keeps every line within a margin of the float maximum and `Best::finish` decides among
//! them exactly with a canonical tie-break, so neither the order of the centres nor the splitting
//! nor the number of threads changes the value or the witness.

use super::{boundary_partners, distinct, fractions, Best, Contender, Discrepancy, Through};
use crate::construct::area_left_of;
use crate::construct::fast::{
    area_left_of_chord, areas_left_of_lines_through_interior_along, coordinates_are_regular, Edge, FourDirections,
};
use crate::predicates::{cmp_pencil_direction, cmp_pencil_keys, pencil_half, pencil_key, Point, Sign};
use crate::progress::{Cancelled, Progress, Quiet};
use crate::sample_set::{Distinct, SampleSet};
use rayon::prelude::*;
use std::cmp::Ordering;
use wide::f64x4;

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
    /// A centre's entries before [`sweep_spans`] cuts its spans from them, and the cuts.
    filled: Vec<u64>,
    span_cuts: Vec<SpanCut>,
    span_columns: SpanColumns,
    bucket_counts: Vec<u32>,
    fine_counts: Vec<u32>,
    /// The lines a sweep evaluates, collected before any is evaluated (see [`sweep`]).
    candidates: Vec<Candidate>,
    /// Construct every area and sweep every centre (tests compare this with the pruned sweep).
    no_pruning: bool,
    /// The buffers of [`centre_verdict`].
    bound: BoundScratch,
    /// Centres to sweep without trying the bound first, and how many after the next failure: the
    /// bound backs off where it keeps failing (on a lattice, where every centre reaches the
    /// maximum, it would cost a fifth of the sweep for nothing).
    bound_wait: u32,
    bound_backoff: u32,
    /// How many centres the bound skipped, and how many it cut down to a span of directions (tests
    /// and measurements).
    skipped_centres: usize,
    partial_sweeps: usize,
    /// The contenders' allocation, kept between evaluations.
    pub(crate) contenders: Vec<Contender>,
    /// [`Pencil::sort_exactly`]'s comparisons of the run being swept.
    same_direction: Vec<bool>,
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
    // A pilot of every PILOT_STRIDE-th centre first, so that the rest start from a best near the
    // maximum and the centre bound skips most of them; the pilot's contenders are merged once, at
    // the end, and the rest only borrow its value.
    let start = range.start;
    let is_pilot = move |i: &usize| (i - start) % PILOT_STRIDE == 0;
    let sweep_some = |pilot: bool, seed: f64| {
        range
            .clone()
            .into_par_iter()
            .filter(|i| is_pilot(i) == pilot)
            .try_fold(
                || (Scratch::default(), Best::seeded(fractions, seed, Vec::new())),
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
    };
    let pilot = sweep_some(true, f64::NEG_INFINITY)?;
    let rest = sweep_some(false, pilot.value())?;
    Ok(pilot.merge(rest))
}

/// [`sweep_centres`] sweeps every `PILOT_STRIDE`-th centre first.
const PILOT_STRIDE: usize = 32;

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
    /// inversion), or a merge sort when inversions are many. Returns whether the insertion sort
    /// moved nothing; then `same_direction[k]` says whether `run[k]` is in exactly the direction of
    /// `run[k − 1]` (the sort's own comparisons, which the sweep's groups reuse: on a lattice most
    /// runs are collinear groups, already in order, and each exact comparison is then made once).
    fn sort_exactly(&self, run: &mut [u64], same_direction: &mut Vec<bool>) -> bool {
        same_direction.clear();
        same_direction.push(false);
        let budget = 4 * run.len() + 32;
        let mut repairs = 0;
        for k in 1..run.len() {
            // The comparison with the entry before is the one the groups reuse; it is the
            // insertion sort's first, so none is made twice.
            let mut order = self.cmp_exact(run[k], run[k - 1]);
            same_direction.push(order == Ordering::Equal);
            let mut j = k;
            while order == Ordering::Less {
                run.swap(j, j - 1);
                j -= 1;
                repairs += 1;
                order = if j > 0 { self.cmp_exact(run[j], run[j - 1]) } else { Ordering::Equal };
            }
            if repairs > budget {
                run.sort_by(|&a, &b| self.cmp_exact(a, b));
                return false;
            }
        }
        repairs == 0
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
fn sort_uncertain_run(pencil: &Pencil, order: &mut [u64], start: usize, same_direction: &mut Vec<bool>) -> ExactRun {
    let mut end = start + 2;
    while end < order.len() && !certainly_before(order[end - 1], order[end]) {
        end += 1;
    }
    let compared = pencil.sort_exactly(&mut order[start..end], same_direction);
    ExactRun { start, end, compared }
}

/// An uncertain run of the order after [`sort_uncertain_run`]: `start..end`, and whether the sort's
/// comparisons of each entry with the one before it were kept (see [`Pencil::sort_exactly`]).
#[derive(Clone, Copy, Default)]
struct ExactRun {
    start: usize,
    end: usize,
    compared: bool,
}

impl ExactRun {
    /// Whether the entry at `e` (inside the sorted run, after its start) is in a later direction
    /// than the one before it: from the sort's comparison when it was kept, exactly otherwise.
    #[inline]
    fn later_than_previous(&self, pencil: &Pencil, order: &[u64], same_direction: &[bool], e: usize) -> bool {
        debug_assert!(self.start < e && e < self.end);
        if self.compared {
            !same_direction[e - self.start]
        } else {
            pencil.cmp_exact(order[e - 1], order[e]) == Ordering::Less
        }
    }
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

/// From this many distinct points a centre's sweep is first bounded ([`centre_verdict`]);
/// below it the bound costs about what the sweep does.
const CENTRE_BOUND_MIN_POINTS: usize = 256;
/// [`DirectionRanges::bits_for`]: about this many ranges per unit of `1/D`.
const RANGES_PER_INVERSE_VALUE: f64 = 32.0;
/// At most this many centres are swept without trying the bound between two tries that fail.
const MAX_BOUND_BACKOFF: u32 = 16;
/// The bound constructs areas at the ends of groups of this many ranges first, and tests each
/// group whole. [`DirectionRanges::bits_for`] makes at least 16 ranges, so a set of ranges is whole
/// groups.
const GROUP: usize = 8;

/// The `i`-th distinct point as a centre, for [`centre_verdict`]: the set, its weights (as
/// [`weights_with_partners`]), and the weights after the centre and of the centre.
struct CentreBound<'a> {
    d: &'a Distinct,
    i: usize,
    weights: &'a [u32],
    after_weight: u32,
}

impl<'a> CentreBound<'a> {
    fn new(d: &'a Distinct, weights: &'a [u32], i: usize) -> CentreBound<'a> {
        CentreBound { d, i, weights, after_weight: weight_after(d, weights, i) }
    }

    fn centre_weight(&self) -> u32 {
        self.d.weights[self.i]
    }
}

/// The weight of the distinct points after the `i`-th: without duplicates every point weighs one,
/// and no pass over the weights is needed.
fn weight_after(d: &Distinct, weights: &[u32], i: usize) -> u32 {
    if d.n as usize == d.len() {
        (d.len() - 1 - i) as u32
    } else {
        weights[i + 1..d.len()].iter().sum()
    }
}

/// The weights of [`DirectionRanges`], and whether the last centre wrote any on a range's end.
#[derive(Default)]
struct Histogram {
    counts: Vec<u32>,
    on_ends_written: bool,
}

/// Buffers of [`centre_verdict`], reused across centres.
#[derive(Default)]
pub(crate) struct BoundScratch {
    /// The keys of the centre's other points, in the order of the points.
    keys: Vec<u32>,
    histogram: Histogram,
    /// The folded directions `(1 − |t|, t)` of the ranges' ends, for the number of ranges they
    /// were made for (the same for every centre of a set).
    ends_ux: Vec<f64>,
    ends_uy: Vec<f64>,
    ends_bits: u32,
    /// The ends of the area groups, four at a time, with their reciprocals made once.
    group_ends: Vec<FourDirections>,
    /// The areas at the ends of the area groups, then at the ends inside one group.
    group_areas: Vec<f64>,
    inner_areas: [f64; GROUP],
}

/// Which lines through this interior centre may come within the margin of the best so far
/// ([`Best::cannot_improve`]): none (the sweep, its entries, sort and passes, is skipped), those of
/// a span of directions (only its entries are swept: [`keep_span`]), or too many to tell.
///
/// The folded directions are cut into `F` ranges of equal key width (`F` about `32/D` for the
/// best so far `D`, at most two to four times the points: [`DirectionRanges::bits_for`]), and the
/// points are counted by range and by side of the centre, unsorted: one pass that computes each
/// point's key and adds its weight ([`DirectionRanges::fill`]). A line whose direction lies in a
/// closed range has, strictly left of it, every point after the centre whose direction is
/// certainly past the range and every point before it whose direction is certainly short of it;
/// the points of the range itself may be left, on or right; the centre is on it
/// ([`DirectionRanges::counts`]). Its area is within the areas at the range's two ends (exact
/// directions: whole numbers of key units) and the Lipschitz bound [`area_reach`] in between.
/// `|area − count/n|` is convex in both, so the corners of that box bound every line of the range.
///
/// The areas come four at a time ([`areas_left_of_lines_through_interior_along`], the ends'
/// reciprocals made once per set), first at the ends of groups of [`GROUP`] ranges only. A group
/// is first tested whole, as the union of its ranges ([`DirectionRanges::union_counts`]) against
/// the area within half its Lipschitz reach of the mean of its ends; where that fails, each range
/// is bounded by the Lipschitz bound from both ends of the group; and a group that fails that too
/// is tried again with the areas at each of its ranges' ends ([`failing_ranges_of_group`]); the
/// ranges that fail that are the ones to sweep. A centre is skipped only when
/// every range passes, which needs a best so far (see the pilot in [`sweep_centres`]). Skipping a
/// centre or a range changes nothing, witness included: none of their lines could have become a
/// contender.
fn centre_verdict(bound: &CentreBound, lipschitz: f64, best: &Best, scratch: &mut BoundScratch) -> CentreVerdict {
    if best.value() == f64::NEG_INFINITY {
        return CentreVerdict::SweepAll;
    }
    let centre = bound.d.points[bound.i];
    let BoundScratch { keys, histogram, ends_ux, ends_uy, ends_bits, group_ends, group_areas, inner_areas } = scratch;
    let ranges = DirectionRanges::fill(bound, DirectionRanges::bits_for(bound.d.len(), best.value()), keys, histogram);
    let (bits, shift) = (ranges.bits, ranges.shift);
    if *ends_bits != bits || ends_ux.is_empty() {
        // Inverse of the pseudo-angle t = dy / (dx + |dy|) on the folded half: (1 − |t|, t), at the
        // exact keys b << shift. The first end (straight down) is not a folded direction: its area
        // is set apart below. The last, 2^32, is past every key: straight up.
        let end = |b: usize| {
            let t = (((b as u64) << shift) as f64 / 2147483647.0 - 1.0).clamp(-1.0, 1.0);
            if b == 0 {
                (1.0, 0.0)
            } else {
                (1.0 - t.abs(), t)
            }
        };
        (*ends_ux, *ends_uy) = (0..=ranges.len()).map(end).unzip();
        *ends_bits = bits;
        let ends: Vec<usize> = (0..=ranges.len()).step_by(GROUP).collect();
        *group_ends = ends.chunks(4).map(|chunk| four_directions(ends_ux, ends_uy, chunk)).collect();
    }
    group_areas.resize(4 * group_ends.len(), 0.0);
    for (directions, areas) in group_ends.iter().zip(group_areas.chunks_exact_mut(4)) {
        areas.copy_from_slice(&areas_left_of_lines_through_interior_along(centre, directions).to_array());
    }
    // Straight down, the left side is everything right of the centre.
    group_areas[0] = 1.0 - centre.x;
    // The area moves by at most `slope` per range of the way (rounding included: `area_reach` of
    // whole ranges is linear in their number, up to its constant terms, which `slack` holds).
    let slack = area_reach(0, lipschitz) + 1e-12;
    let slope = area_reach(1 << shift, lipschitz) - area_reach(0, lipschitz);
    let test = RangeTest {
        threshold: best.threshold(),
        per_point: 1.0 / bound.d.n as f64,
        slope,
        slack,
        centre_weight: bound.centre_weight(),
    };
    let mut running = (0, bound.after_weight);
    // The first and the last range whose lines the bound cannot rule out.
    let mut failing: Option<(usize, usize)> = None;
    // Over a whole group the area is within half the group's Lipschitz reach of the mean of its
    // ends' areas, and the counts are those of the union of its ranges: one test for the group,
    // which most groups of most centres pass.
    let group_reach = slope * GROUP as f64 / 2.0 + slack;
    let mut next = 0;
    while let Some((g, at_group)) = next_failing_group(&ranges, &test, group_areas, group_reach, next, &mut running) {
        next = g + 1;
        let group = GroupEnds { from: g * GROUP, at_group, areas: (group_areas[g], group_areas[g + 1]) };
        if let Some((first, last)) =
            failing_ranges_of_group(&ranges, &test, &group, centre, ends_ux, ends_uy, inner_areas)
        {
            let span = failing.get_or_insert((first, last));
            span.1 = last;
            // A span of failing ranges this wide costs about what the whole sweep does.
            if span.1 - span.0 >= ranges.len() / MAX_SPAN_SHARE {
                return CentreVerdict::SweepAll;
            }
        }
    }
    match failing {
        None => CentreVerdict::Skip,
        Some((first, last)) => {
            CentreVerdict::SweepKeys { low: (first as u64) << shift, high: (last as u64 + 1) << shift }
        }
    }
}

/// The constants of [`centre_verdict`]'s tests for one centre.
struct RangeTest {
    /// [`Best::threshold`] of the best so far.
    threshold: f64,
    /// `1/n`.
    per_point: f64,
    /// The area moves by at most `slope` per range of the way, and `slack` more in all.
    slope: f64,
    slack: f64,
    centre_weight: u32,
}

impl RangeTest {
    /// Whether no line with counts in `(certain, uncertain)` and area in `low..=high` can come
    /// within the margin of the best. `k/n` as `k · (1/n)`, within an ulp of `fractions[k]`: inside
    /// `slack`.
    #[inline]
    fn passes(&self, (certain, uncertain): (u32, u32), low: f64, high: f64) -> bool {
        let (least, most) = (certain as f64 * self.per_point, (certain + uncertain) as f64 * self.per_point);
        (most - low < self.threshold) & (high - least < self.threshold)
    }
}

/// From group `from` on, the first group of [`GROUP`] ranges whose union fails the test (its lines'
/// counts are those of the union of its ranges, their area within `reach` of the mean of the areas
/// at its ends, `areas[g]` and `areas[g + 1]`), with `running` at its start; `running` is left past
/// it (past every group when none fails). Out of line, so that this loop, where the bound spends
/// most of its time, has the registers to itself.
#[inline(never)]
fn next_failing_group(
    ranges: &DirectionRanges,
    test: &RangeTest,
    areas: &[f64],
    reach: f64,
    from: usize,
    running: &mut (u32, u32),
) -> Option<(usize, (u32, u32))> {
    let groups = ranges.len() / GROUP;
    // A local copy, kept in registers.
    let mut counts = *running;
    for (g, ends) in areas[..=groups].windows(2).enumerate().skip(from) {
        let at_group = counts;
        let middle = (ends[0] + ends[1]) / 2.0;
        let union = ranges.union_counts::<GROUP>(g * GROUP, &mut counts, test.centre_weight);
        if !test.passes(union, middle - reach, middle + reach) {
            *running = counts;
            return Some((g, at_group));
        }
    }
    *running = counts;
    None
}

/// A group of [`GROUP`] ranges from range `from` whose union failed the test: the running counts at
/// its start and the areas at its two ends.
struct GroupEnds {
    from: usize,
    at_group: (u32, u32),
    areas: (f64, f64),
}

/// The first and the last range of `group` whose lines the bound cannot rule out, if any: each range
/// by the Lipschitz bound from both ends of the group, then, where that fails, from the areas at
/// each range's own ends. About one group in eight at 4,096 random points: apart from
/// [`next_failing_group`], whose loop stays small.
fn failing_ranges_of_group(
    ranges: &DirectionRanges,
    test: &RangeTest,
    group: &GroupEnds,
    centre: Point,
    ends_ux: &[f64],
    ends_uy: &[f64],
    inner_areas: &mut [f64; GROUP],
) -> Option<(usize, usize)> {
    let (from, (area_from, area_to), slope, slack) = (group.from, group.areas, test.slope, test.slack);
    let mut running = group.at_group;
    let mut counts = [(0, 0); GROUP];
    ranges.counts(from..from + GROUP, &mut running, test.centre_weight, &mut counts);
    // No short-circuit: the loop has no branch and vectorises.
    let coarse = counts.iter().enumerate().fold(true, |all, (k, &c)| {
        let (ahead, behind) = ((k + 1) as f64, (GROUP - k) as f64);
        let high = (area_from + slope * ahead).min(area_to + slope * behind) + slack;
        let low = (area_from - slope * ahead).max(area_to - slope * behind) - slack;
        all & test.passes(c, low, high)
    });
    if coarse {
        return None;
    }
    inner_areas[0] = area_from;
    let inner: [usize; GROUP - 1] = std::array::from_fn(|k| from + 1 + k);
    for (chunk, areas) in inner.chunks(4).zip(inner_areas[1..GROUP].chunks_mut(4)) {
        let found = areas_left_of_lines_through_interior_along(centre, &four_directions(ends_ux, ends_uy, chunk));
        areas.copy_from_slice(&found.to_array()[..areas.len()]);
    }
    let reach = slope / 2.0 + slack;
    let mut failing: Option<(usize, usize)> = None;
    for (k, &c) in counts.iter().enumerate() {
        let end = if k + 1 == GROUP { area_to } else { inner_areas[k + 1] };
        let middle = (inner_areas[k] + end) / 2.0;
        if !test.passes(c, middle - reach, middle + reach) {
            failing.get_or_insert((from + k, from + k)).1 = from + k;
        }
    }
    failing
}

/// What [`centre_verdict`] found out about a centre's lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum CentreVerdict {
    /// No line through the centre can come within the margin of the best so far.
    Skip,
    /// Only the lines whose exact key is in `low..=high` may (`high` is at most `2^32`, past every
    /// key).
    SweepKeys { low: u64, high: u64 },
    /// The bound did not run, or too many lines may.
    SweepAll,
}

/// [`centre_verdict`] gives up on a centre whose failing ranges span more than this share of all
/// ranges.
const MAX_SPAN_SHARE: usize = 4;

/// The ranges' ends `ends` (at most four) as [`FourDirections`], the unused lanes straight right.
fn four_directions(ends_ux: &[f64], ends_uy: &[f64], ends: &[usize]) -> FourDirections {
    let (mut ux, mut uy) = ([1.0; 4], [0.0; 4]);
    for (lane, &b) in ends.iter().enumerate() {
        (ux[lane], uy[lane]) = (ends_ux[b], ends_uy[b]);
    }
    FourDirections::new(f64x4::from(ux), f64x4::from(uy))
}

/// [`centre_verdict`]'s direction ranges: the folded directions cut into `2^bits` ranges of
/// `2^shift` key units each, with the weights of the centre's points by range and side, and of
/// those among them whose key is exactly the range's lower end: `histogram` holds four sections of
/// `slots = 2^bits + 1` (one more slot, empty, past the last range), in the order before, after,
/// before on an end, after on an end.
struct DirectionRanges<'h> {
    bits: u32,
    shift: u32,
    /// The four sections, each of `slots` weights.
    sections: [&'h [u32]; 4],
    /// Whether any weight is on a range's end: the on-end sections are all zero otherwise.
    on_ends_written: bool,
}

impl<'h> DirectionRanges<'h> {
    /// Counts the points of the centre into `2^bits` ranges ([`DirectionRanges::bits_for`]).
    ///
    /// Out of line, so that the code of its two loops, most of the bound's time, does not depend on
    /// the sweep's: inlined, a change to the sweep's first pass made them 5% slower.
    #[inline(never)]
    fn fill(bound: &CentreBound, bits: u32, keys: &mut Vec<u32>, scratch: &'h mut Histogram) -> DirectionRanges<'h> {
        let (d, i) = (bound.d, bound.i);
        let centre = d.points[i];
        let shift = 32 - bits;
        let slots = (1 << bits) + 1;
        let Histogram { counts: histogram, on_ends_written } = scratch;
        if histogram.len() != 4 * slots {
            histogram.clear();
            histogram.resize(4 * slots, 0);
        } else {
            // The on-end sections are rarely written (never, for most generic sets): cleared only
            // when they were.
            let clear = if *on_ends_written { 4 * slots } else { 2 * slots };
            histogram[..clear].fill(0);
        }
        *on_ends_written = false;
        // The keys first, then the counts: apart, the key loops have no scattered store and run two
        // lanes at a time.
        keys.clear();
        keys.extend(d.points[..i].iter().map(|&q| pencil_key(centre, q, Sign::Negative)));
        keys.extend(d.points[i + 1..].iter().map(|&q| pencil_key(centre, q, Sign::Positive)));
        let low_bits = (1u32 << shift) - 1;
        let unit_weights = d.n as usize == d.len();
        // One side's counts at a time, each in its own section: a smaller working set for the
        // scattered increments.
        let mut add = |counts: &mut [u32], on_ends: &mut [u32], j: usize, key: u32| {
            let range = (key >> shift) as usize;
            let weight = if unit_weights { 1 } else { bound.weights[j] };
            counts[range] += weight;
            // Rare for generic points, common for lattices (`t = ±1/2` is a multiple of any range).
            if key & low_bits == 0 {
                on_ends[range] += weight;
                *on_ends_written = true;
            }
        };
        let (before_keys, after_keys) = keys.split_at(i);
        let (counts, on_ends) = histogram.split_at_mut(2 * slots);
        let (before, after) = counts.split_at_mut(slots);
        let (before_on_ends, after_on_ends) = on_ends.split_at_mut(slots);
        for (j, &key) in before_keys.iter().enumerate() {
            add(before, before_on_ends, j, key);
        }
        for (j, &key) in after_keys.iter().enumerate() {
            add(after, after_on_ends, i + 1 + j, key);
        }
        let (counts, on_ends) = histogram.split_at(2 * slots);
        let (before, after) = counts.split_at(slots);
        let (before_on_ends, after_on_ends) = on_ends.split_at(slots);
        DirectionRanges {
            bits,
            shift,
            sections: [before, after, before_on_ends, after_on_ends],
            on_ends_written: *on_ends_written,
        }
    }

    /// How many ranges (as bits) for `m` points against a best of `value`: the fewer, the cheaper
    /// the tests, and the looser both parts of the bound. The area's slack per range is about `π/F`
    /// times its Lipschitz constant, and the counts' slack is the weight of the range itself, about
    /// `1/F` of the points: both shrink like `1/F` against `value`. So `F` is
    /// `RANGES_PER_INVERSE_VALUE / value` to the nearest power of two, from 16 to 2^20, and at most
    /// `2^(⌈log₂ m⌉ + 1)`, two to four times the points, so that the histogram stays `O(m)`.
    /// Low-discrepancy sets, whose `value` is small, get more ranges than points: capped at half
    /// the points, as before stop 26, they took 1.5–2.3 times as long (docs/benchmarks.md, "Ranges
    /// for the value").
    fn bits_for(m: usize, value: f64) -> u32 {
        // ⌈log₂ m⌉ + 1.
        let for_points = usize::BITS - (m - 1).leading_zeros() + 1;
        let for_value = (RANGES_PER_INVERSE_VALUE / value).log2().round().clamp(0.0, 32.0) as u32;
        for_points.min(for_value).clamp(4, 20)
    }

    fn len(&self) -> usize {
        1 << self.bits
    }

    /// `(certain, uncertain)` for each of the consecutive ranges `ranges` into `out`: a line whose
    /// direction is in the closed range has `certain ≤ left` and `left + on ≤ certain + uncertain`.
    /// `running` is `(weight before the centre short of the first range, weight after it past
    /// everything before the first range)`, and is left so for the next range.
    ///
    /// A computed key is within `0.51` units of the exact one ([`pencil_key`]), so a key `k ≤ lo −
    /// 1` is certainly short of `lo`, and `k ≥ hi + 1` certainly past `hi`: only the points whose key
    /// is exactly the next range's lower end are uncertain for a range beyond its own points.
    fn counts(
        &self,
        ranges: std::ops::Range<usize>,
        running: &mut (u32, u32),
        centre_weight: u32,
        out: &mut [(u32, u32)],
    ) {
        // One range is the union of itself: one formula for both.
        for (range, slot) in ranges.zip(out) {
            *slot = self.union_counts::<1>(range, running, centre_weight);
        }
    }

    /// [`DirectionRanges::counts`] of the union of the `RANGES` consecutive ranges from `start`, as
    /// if it were one range: `certain` at most, and `certain + uncertain` at least, those of each of them. Leaves
    /// `running` as `counts` does.
    fn union_counts<const RANGES: usize>(
        &self,
        start: usize,
        running: &mut (u32, u32),
        centre_weight: u32,
    ) -> (u32, u32) {
        let (short, past) = running;
        let end = start + RANGES;
        // Of a length known to the compiler: the sums unroll.
        let section = |k: usize| -> &[u32; RANGES] { self.sections[k][start..end].try_into().expect("RANGES ranges") };
        let (inside_before, inside_after) = (section(0).iter().sum::<u32>(), section(1).iter().sum::<u32>());
        let (edge_before, edge_after) =
            if self.on_ends_written { (self.sections[2][end], self.sections[3][end]) } else { (0, 0) };
        *past -= inside_after;
        let union =
            (*short + *past - edge_after, inside_before + inside_after + edge_before + edge_after + centre_weight);
        *short += inside_before;
        union
    }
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

/// Every other point of the `i`-th centre and every partner, with its key and side, into `entries`
/// (`m − 1` points, then the partners): the points after the centre are the ones left of the
/// starting direction. The distinct points are in lexicographic order, so the points after the
/// centre are those after it in the array: no comparison needed.
fn fill_entries(d: &Distinct, i: usize, partners: &[Point], entries: &mut [u64]) {
    let centre = d.points[i];
    let m = d.len();
    let entry = |j: usize, q: Point, half: Sign| {
        let after = (half == Sign::Positive) as u64;
        (pencil_key(centre, q, half) as u64) << 32 | after << 31 | j as u64
    };
    // The keys first, then (in the sort) the bucket counts: apart, the key loops have no scattered
    // store and the compiler runs them two lanes at a time.
    let (before, rest) = entries.split_at_mut(i);
    let (after, partner_slots) = rest.split_at_mut(m - 1 - i);
    for (j, (slot, &q)) in before.iter_mut().zip(&d.points[..i]).enumerate() {
        *slot = entry(j, q, Sign::Negative);
    }
    for (j, (slot, &q)) in after.iter_mut().zip(&d.points[i + 1..]).enumerate() {
        *slot = entry(i + 1 + j, q, Sign::Positive);
    }
    for (k, (slot, &b)) in partner_slots.iter_mut().zip(partners).enumerate() {
        *slot = entry(m + k, b, pencil_half(centre, b));
    }
}

/// Keeps, at the front of `entries` (all of a centre's, in any order), those that may be on a line
/// whose exact key is in `low..=high`, and returns how many, with the weight left of the rotating
/// line just before the first of them: the state from which [`sweep`]'s passes evaluate exactly
/// the lines of the kept entries. `None` when the keys do not certify that the kept entries are
/// apart from the rest in the exact order (then the whole sweep runs).
///
/// A computed key is within `0.51` units of the exact one ([`pencil_key`]), so every entry whose
/// exact key is in `low..=high` has a computed key in `low − 1..=high + 1`: those are kept. If every
/// kept key is at least two units past every smaller key, and two short of every larger one, the
/// kept entries are exactly those between two directions `s < e` ([`cmp_pencil_keys`]), and
/// collinear groups are whole on one side. At `s` the left side holds the points after the centre
/// whose direction is past `s` (computed key at least `low − 1`) and the points before it whose
/// direction is short of `s`.
fn keep_span(entries: &mut [u64], weights: &[u32], low: u64, high: u64) -> Option<(usize, u32)> {
    let (from, to) = (low.saturating_sub(1), high + 1);
    let (mut kept, mut left) = (0, 0u32);
    // The largest key short of the span, the smallest and the largest kept, the smallest past it.
    let (mut short, mut first, mut last, mut past) = (None, u64::MAX, 0, u64::MAX);
    // First only look: an uncertified cut leaves the entries as they were, for the whole sweep.
    for &entry in entries.iter() {
        let key = entry >> 32;
        let weight = weights[index_of(entry)];
        let after = entry & AFTER_CENTRE != 0;
        if key < from {
            short = short.max(Some(key));
            left += if after { 0 } else { weight };
        } else {
            left += if after { weight } else { 0 };
            if key > to {
                past = past.min(key);
            } else {
                (first, last) = (first.min(key), last.max(key));
                kept += 1;
            }
        }
    }
    let apart = short.is_none_or(|short| kept == 0 || first >= short + 2) && (kept == 0 || past >= last + 2);
    if !apart {
        return None;
    }
    let mut next = 0;
    for k in 0..entries.len() {
        let key = entries[k] >> 32;
        if (from..=to).contains(&key) {
            entries[next] = entries[k];
            next += 1;
        }
    }
    Some((kept, left))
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
    let Scratch {
        order,
        unsorted,
        bucket_counts,
        fine_counts,
        candidates,
        no_pruning,
        bound: bound_scratch,
        bound_wait,
        bound_backoff,
        skipped_centres,
        partial_sweeps,
        same_direction,
        ..
    } = scratch;

    let lipschitz = area_lipschitz(centre);
    let mut verdict = CentreVerdict::SweepAll;
    if !*no_pruning && regular && m >= CENTRE_BOUND_MIN_POINTS && is_interior(centre) {
        if *bound_wait > 0 {
            *bound_wait -= 1;
        } else {
            verdict = centre_verdict(&CentreBound::new(d, weights, i), lipschitz, best, bound_scratch);
            if verdict == CentreVerdict::SweepAll {
                *bound_backoff = (2 * *bound_backoff).clamp(1, MAX_BOUND_BACKOFF);
                *bound_wait = *bound_backoff;
            } else {
                *bound_backoff = 0;
            }
        }
    }
    if verdict == CentreVerdict::Skip {
        *skipped_centres += 1;
        return;
    }
    let entries = m - 1 + pencil.partners.len();
    // Every slot of these buffers is written before it is read: grow them, never clear them.
    grow(unsorted, entries);
    fill_entries(d, i, pencil.partners, &mut unsorted[..entries]);
    let span = match verdict {
        CentreVerdict::SweepKeys { low, high } => keep_span(&mut unsorted[..entries], weights, low, high),
        _ => None,
    };
    *partial_sweeps += span.is_some() as usize;
    // The whole sweep starts straight down, where the left side is every point after the centre.
    let (entries, left) = span.unwrap_or_else(|| (entries, weight_after(d, weights, i)));
    let buffers = SortAndPass { order, bucket_counts, fine_counts, candidates, same_direction };
    let pass = Pass { pencil: &pencil, weights, centre_weight, regular, pruning: !*no_pruning, lipschitz };
    pass.sweep_kept(&mut unsorted[..entries], left, buffers, best);
}

/// The buffers of [`Pass::sweep_kept`], borrowed from a [`Scratch`].
struct SortAndPass<'s> {
    order: &'s mut Vec<u64>,
    bucket_counts: &'s mut Vec<u32>,
    fine_counts: &'s mut Vec<u32>,
    candidates: &'s mut Vec<Candidate>,
    same_direction: &'s mut Vec<bool>,
}

/// What [`Pass::sweep_kept`] needs to know about a centre and its set.
struct Pass<'a> {
    pencil: &'a Pencil<'a>,
    weights: &'a [u32],
    centre_weight: u32,
    regular: bool,
    pruning: bool,
    lipschitz: f64,
}

impl Pass<'_> {
    /// Sorts a centre's kept entries (`unsorted`: all of them, or those of a certified span,
    /// [`keep_span`]) and evaluates their lines, starting with `left` sample points left of the
    /// rotating line: the two passes of [`sweep`] and [`sweep_spans`].
    ///
    /// Not inlined: in one body of its own the evaluation and the exact sort of uncertain runs are
    /// inlined into the passes, as they were when this was the end of [`sweep`]; inlined into both
    /// callers, they were not, and a 1,024-point grid took 4% more instructions (cachegrind).
    #[inline(never)]
    fn sweep_kept(&self, unsorted: &mut [u64], mut left: u32, buffers: SortAndPass, best: &mut Best) {
        let SortAndPass { order, bucket_counts, fine_counts, candidates, same_direction } = buffers;
        let Pass { pencil, weights, centre_weight, regular, pruning, lipschitz } = *self;
        let (d, centre) = (pencil.d, pencil.centre);
        let m = d.len();
        let unit_weights = d.n as usize == m;
        let entries = unsorted.len();
        // Every slot of these buffers is written before it is read: grow them, never clear them.
        grow(order, entries);
        grow(candidates, entries.min(CHUNK + 1));
        let corners = CornerEvents::new(centre);
        let order = sort_entries(&mut unsorted[..entries], &mut order[..entries], bucket_counts, fine_counts);

        // On the pixel's boundary the chord shapes degenerate; those centres use the general clipping.
        let mut evaluator =
            Evaluation { pencil, interior: is_interior(centre), regular, pruning, corners, last_area: None, lipschitz };

        // Pass 1 cuts the order into groups and collects the lines to evaluate; pass 2 evaluates them.
        // They alternate over chunks of the order, so that the candidates stay in the first-level cache
        // rather than making a round trip through memory at large `m`. Almost every group is a single
        // point, after or before the centre at random: that case is counted without branches.
        //
        // The key-sorted order is made exact as the pass goes: where consecutive keys certify the
        // order, a group ends; where they do not, the uncertain run starting there is sorted exactly
        // (once: `run`) and group ends inside it are decided by the exact comparator, whose results
        // the sort keeps where it moved nothing.
        let len = order.len();
        let mut run = ExactRun::default();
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
                if k >= run.end {
                    run = sort_uncertain_run(pencil, order, k, same_direction);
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
                    if e == len
                        || certainly_before(entry, order[e])
                        || run.later_than_previous(pencil, order, same_direction, e)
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
}

/// As [`sweep`] without the centre bound, but only for the lines whose exact keys are in one of
/// `spans` (inclusive key ranges, sorted, at least three units apart): the lines a move of other
/// points can have changed (`super::incremental`). The spans are cut from the centre's entries in
/// one pass ([`keep_spans`]) and each is swept from the count at its start ([`sweep_cuts`]).
/// Returns false, having offered nothing, when the keys do not certify a cut: then the caller
/// sweeps the centre whole.
pub(crate) fn sweep_spans(
    d: &Distinct,
    weights: &[u32],
    i: usize,
    regular: bool,
    scratch: &mut Scratch,
    best: &mut Best,
    spans: &[(u64, u64)],
) -> bool {
    assert!(d.len() + 6 <= INDEX as usize, "at most 2^30 distinct points");
    if cut_spans(d, weights, i, spans, scratch).is_none() {
        return false;
    }
    sweep_cuts(d, weights, i, regular, scratch, best);
    true
}

/// The `i`-th centre's entries filled and its spans cut by [`keep_spans`] into the scratch's
/// `unsorted` and `span_cuts`; how many entries the centre has, or `None` for an uncertified cut.
fn cut_spans(d: &Distinct, weights: &[u32], i: usize, spans: &[(u64, u64)], scratch: &mut Scratch) -> Option<usize> {
    let partners = boundary_partners(d.points[i]);
    let entries = d.len() - 1 + partners.as_slice().len();
    let Scratch { unsorted, filled, span_cuts, span_columns, .. } = scratch;
    grow(filled, entries);
    grow(unsorted, entries);
    fill_entries(d, i, partners.as_slice(), &mut filled[..entries]);
    keep_spans(&filled[..entries], weights, spans, unsorted, span_columns, span_cuts).then_some(entries)
}

/// The `i`-th centre's entry for a point (`index < m`) or partner (`index = m + p`): its key,
/// whether it is lexicographically after the centre, its index; as [`fill_entries`] makes them.
#[inline]
pub(crate) fn entry_of(key: u32, after: bool, index: usize) -> u64 {
    debug_assert!(index as u64 <= INDEX);
    (key as u64) << 32 | (after as u64) << 31 | index as u64
}

impl Scratch {
    /// Where a cut of a centre with `entries` entries (its other points and partners) goes for
    /// [`sweep_cuts`]: room for every entry, and the cuts, cleared.
    pub(crate) fn span_buffers(&mut self, entries: usize) -> (&mut [u64], &mut Vec<SpanCut>) {
        grow(&mut self.unsorted, entries);
        self.span_cuts.clear();
        (&mut self.unsorted[..entries], &mut self.span_cuts)
    }
}

/// Sweeps the `i`-th centre's spans as cut into the scratch ([`keep_spans`], or the same cut from
/// a kept order, `super::pencil_orders`): each span's lines, from the count at its start.
pub(crate) fn sweep_cuts(
    d: &Distinct,
    weights: &[u32],
    i: usize,
    regular: bool,
    scratch: &mut Scratch,
    best: &mut Best,
) {
    let centre = d.points[i];
    let partners = boundary_partners(centre);
    let pencil = Pencil { d, centre, partners: partners.as_slice() };
    let Scratch {
        order, unsorted, span_cuts, bucket_counts, fine_counts, candidates, no_pruning, same_direction, ..
    } = scratch;
    let pass = Pass {
        pencil: &pencil,
        weights,
        centre_weight: d.weights[i],
        regular,
        pruning: !*no_pruning,
        lipschitz: area_lipschitz(centre),
    };
    for cut in span_cuts.iter().filter(|cut| cut.kept > 0) {
        let buffers = SortAndPass { order, bucket_counts, fine_counts, candidates, same_direction };
        pass.sweep_kept(&mut unsorted[cut.start..cut.start + cut.kept], cut.left, buffers, best);
    }
}

/// [`keep_spans`] of the `i`-th centre's entries, as [`sweep_spans`] cuts them (tests compare
/// `super::pencil_orders` with it).
#[cfg(test)]
pub(crate) fn cut_from_keys(
    d: &Distinct,
    weights: &[u32],
    i: usize,
    spans: &[(u64, u64)],
    scratch: &mut Scratch,
) -> Option<(Vec<u64>, Vec<SpanCut>)> {
    let entries = cut_spans(d, weights, i, spans, scratch)?;
    Some((scratch.unsorted[..entries].to_vec(), scratch.span_cuts.clone()))
}

/// One span of [`keep_spans`]: where its entries start in the output, how many, and the weight
/// left of the rotating line just before the first.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SpanCut {
    pub(crate) start: usize,
    pub(crate) kept: usize,
    pub(crate) left: u32,
}

/// [`keep_span`] for several spans at once: the entries that may be on a line whose exact key is
/// in a span go to `out`, span after span, and `cuts` says where each span's are and the count at
/// its start. False when the keys do not certify some span's cut.
///
/// A span `low..=high` keeps the computed keys `from = low − 1` to `to = high + 1` ([`keep_span`]).
/// Its cut is certified, kept keys two units from the others, unless one key is `from − 1` and
/// another `from` (then the two may be in either exact order), or one is `to` and another
/// `to + 1`. Each span is one pass over the keys as `u32`s with the signed weights beside them, which
/// the compiler vectorises (the spans are few, a move's one to eight), and a second pass only when
/// it keeps something. The count at a span's start is the weight after the centre plus, short of
/// the span, the weight before it less the weight after it.
fn keep_spans(
    entries: &[u64],
    weights: &[u32],
    spans: &[(u64, u64)],
    out: &mut [u64],
    columns: &mut SpanColumns,
    cuts: &mut Vec<SpanCut>,
) -> bool {
    debug_assert!(spans.windows(2).all(|w| w[0].1 + 3 <= w[1].0), "sorted spans, apart: {spans:?}");
    let SpanColumns { keys, signed, masks } = columns;
    keys.clear();
    keys.extend(entries.iter().map(|&entry| (entry >> 32) as u32));
    signed.clear();
    signed.extend(entries.iter().map(|&entry| {
        let weight = weights[index_of(entry)] as i32;
        if entry & AFTER_CENTRE != 0 {
            -weight
        } else {
            weight
        }
    }));
    let after_total = signed.iter().map(|&w| (-w).max(0) as u32).sum::<u32>();
    if spans.len() > MAX_SPANS {
        return false;
    }
    // Bit `s` of an entry's mask: the entry is in span `s`.
    masks.clear();
    masks.resize(entries.len(), 0);
    cuts.clear();
    let mut start = 0;
    for (s, &(low, high)) in spans.iter().enumerate() {
        let from = low.saturating_sub(1).min(u32::MAX as u64) as u32;
        let to = (high + 1).min(u32::MAX as u64) as u32;
        let (mut short, mut kept) = (0i32, 0u32);
        let (mut below_from, mut at_from, mut at_to, mut above_to) = (0u32, 0u32, 0u32, 0u32);
        for ((&key, &weight), mask) in keys.iter().zip(signed.iter()).zip(masks.iter_mut()) {
            // `from ≤ key ≤ to` as one unsigned comparison.
            let inside = key.wrapping_sub(from) <= to - from;
            short += if key < from { weight } else { 0 };
            kept += inside as u32;
            *mask |= (inside as u32) << s;
            below_from += (from > 0 && key == from.wrapping_sub(1)) as u32;
            at_from += (key == from) as u32;
            at_to += (key == to) as u32;
            above_to += (to < u32::MAX && key == to.wrapping_add(1)) as u32;
        }
        if (below_from > 0 && at_from > 0) || (at_to > 0 && above_to > 0) {
            return false;
        }
        let left = (after_total as i64 + short as i64) as u32;
        cuts.push(SpanCut { start, kept: kept as usize, left });
        start += kept as usize;
    }
    // Each kept entry to its span's next slot, the others to a spare slot, without a branch.
    // There is a spare slot unless every entry is kept, and then none needs it.
    let spare = start.min(out.len() - 1);
    let mut next = [spare; MAX_SPANS + 1];
    for (s, cut) in cuts.iter().enumerate() {
        next[s] = cut.start;
    }
    for (&mask, &entry) in masks.iter().zip(entries) {
        let s = (mask.trailing_zeros() as usize).min(MAX_SPANS);
        out[next[s]] = entry;
        next[s] += (mask != 0) as usize;
    }
    true
}

/// At most this many spans per sweep (a move of four points makes at most eight); more are
/// refused, and the centre is swept whole.
pub(crate) const MAX_SPANS: usize = 8;

/// The keys and signed weights of a centre's entries, side by side, for [`keep_spans`].
#[derive(Default)]
pub(crate) struct SpanColumns {
    keys: Vec<u32>,
    signed: Vec<i32>,
    /// Per entry, the spans it is in (bit `s` for span `s`).
    masks: Vec<u32>,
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
    use crate::discrepancy::CONTENDER_MARGIN;
    use crate::predicates::{is_after, sign_of_sum_of_products};
    use crate::sampling::{generate, Kind};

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

    /// The sequential sweep of `set` with every pruning, and without any (every area built, every
    /// centre swept), and how many centres the first skipped and swept in part.
    fn pruned_and_full(set: &SampleSet) -> (Discrepancy, Discrepancy, usize, usize) {
        let d = distinct(set);
        let (fractions, weights) = (fractions(d.n), weights_with_partners(&d));
        let mut scratch = Scratch::default();
        let pruned = discrepancy_of_distinct(&d, &fractions, &weights, &mut scratch);
        let mut unpruned = Scratch { no_pruning: true, ..Scratch::default() };
        let full = discrepancy_of_distinct(&d, &fractions, &weights, &mut unpruned);
        (pruned, full, scratch.skipped_centres, scratch.partial_sweeps)
    }

    #[test]
    fn pruning_changes_nothing_not_even_the_witness() {
        for seed in 0..300u64 {
            let (pruned, full, ..) = pruned_and_full(&generated(seed, 1 + (seed as usize * 7) % 120));
            assert_eq!(pruned, full, "seed {seed}");
        }
    }

    /// Sets past [`CENTRE_BOUND_MIN_POINTS`], where whole centres are skipped: random points,
    /// lattices (whose keys fall on the ranges' ends, `t = ±1/2`), duplicates and points on the
    /// pixel's edges.
    fn bounded(seed: u64) -> SampleSet {
        let n = CENTRE_BOUND_MIN_POINTS + (seed as usize * 37) % 300;
        let mut points = generated(seed, n).points().to_vec();
        match seed % 4 {
            1 => points.extend_from_within(..n / 3),
            2 => points.iter_mut().step_by(5).for_each(|p| p.x = 0.0),
            _ => {}
        }
        SampleSet::new(points).unwrap()
    }

    #[test]
    fn skipping_centres_and_sweeping_spans_changes_nothing_not_even_the_witness() {
        let (mut skipped, mut partial) = (0, 0);
        for seed in 0..24u64 {
            let (pruned, full, skipped_here, partial_here) = pruned_and_full(&bounded(seed));
            skipped += skipped_here;
            partial += partial_here;
            assert_eq!(pruned, full, "seed {seed}");
        }
        // The bound is not vacuous: these sets skip thousands of their centres, and sweep hundreds
        // in part.
        assert!(skipped > 1000 && partial > 100, "{skipped} centres skipped, {partial} swept in part");
    }

    /// [`keep_span`] on hand-made entries: it keeps every key within one unit of the span, counts
    /// the left side at the span's start, and refuses a cut that the keys do not certify (a key one
    /// unit from a kept one on either side), leaving the entries as they were for the whole sweep.
    #[test]
    fn keep_span_keeps_keys_within_a_unit_and_refuses_uncertified_cuts() {
        let entry = |key: u64, after: bool, index: u64| key << 32 | (after as u64) << 31 | index;
        let weights = [1, 2, 4, 8, 16, 32, 64, 128];
        // Short of the span: 10 (before the centre: left at the start), 97 (after: not left).
        // Kept: 99, 100, 150, 200, 201. Past it: 203 (after: left), 300 (before: not left).
        let mut entries = vec![
            entry(150, true, 0),
            entry(10, false, 1),
            entry(99, false, 2),
            entry(203, true, 3),
            entry(201, true, 4),
            entry(97, true, 5),
            entry(300, false, 6),
            entry(100, false, 7),
        ];
        let (kept, left) = keep_span(&mut entries, &weights, 100, 200).expect("a certified cut");
        let mut keys: Vec<u64> = entries[..kept].iter().map(|e| e >> 32).collect();
        keys.sort_unstable();
        assert_eq!(keys, [99, 100, 150, 201]);
        // Left at the start: 10 (weight 2, before), then the kept and past entries after the
        // centre: 150 (1), 203 (8), 201 (16).
        assert_eq!(left, 2 + 1 + 8 + 16);
        // 98 is short of the span and 99 kept, 202 past it and 201 kept: one unit apart.
        for (outside, kept) in [(98, 99), (202, 201)] {
            let mut entries = vec![entry(150, true, 0), entry(outside, false, 1), entry(kept, true, 2)];
            let before = entries.clone();
            assert_eq!(keep_span(&mut entries, &weights, 100, 200), None, "{outside} beside {kept}");
            // The whole sweep then runs on them: they must be as they were.
            assert_eq!(entries, before, "{outside} beside {kept}");
            let mut entries = vec![entry(150, true, 0), entry(outside, false, 1)];
            assert!(keep_span(&mut entries, &weights, 100, 200).is_some(), "{outside} alone");
        }
    }

    /// `keep_spans` against `keep_span` span by span, on entries crowded into few keys (so that
    /// keys meet the spans' ends and are one unit apart there) with random weights and sides:
    /// the same refusals, and otherwise the same entries and counts for every span.
    #[test]
    fn keep_spans_cuts_every_span_as_keep_span_does() {
        let mut rng = crate::sampling::rng::Rng::new(11);
        let (mut refused, mut certified) = (0, 0);
        for _ in 0..3000 {
            let len = 1 + rng.below(40) as usize;
            let weights: Vec<u32> = (0..len).map(|_| rng.below(4) as u32).collect();
            let entries: Vec<u64> =
                (0..len).map(|j| (rng.below(60) << 32) | ((rng.unit() < 0.5) as u64) << 31 | j as u64).collect();
            let mut spans = Vec::new();
            let mut low = rng.below(8);
            while spans.len() < MAX_SPANS && low < 60 {
                let high = low + rng.below(6);
                spans.push((low, high));
                low = high + 3 + rng.below(10);
            }
            let mut out = vec![0; len];
            let (mut columns, mut cuts) = (SpanColumns::default(), Vec::new());
            let got = keep_spans(&entries, &weights, &spans, &mut out, &mut columns, &mut cuts);
            let expected: Vec<Option<(Vec<u64>, u32)>> = spans
                .iter()
                .map(|&(low, high)| {
                    let mut copy = entries.clone();
                    keep_span(&mut copy, &weights, low, high).map(|(kept, left)| {
                        let mut kept = copy[..kept].to_vec();
                        kept.sort_unstable();
                        (kept, left)
                    })
                })
                .collect();
            if expected.iter().any(Option::is_none) {
                assert!(!got, "refused by keep_span, not by keep_spans: {entries:?} {spans:?}");
                refused += 1;
                continue;
            }
            assert!(got, "refused by keep_spans only: {entries:?} {spans:?}");
            certified += 1;
            for (cut, expected) in cuts.iter().zip(&expected) {
                let mut kept = out[cut.start..cut.start + cut.kept].to_vec();
                kept.sort_unstable();
                assert_eq!(Some((kept, cut.left)), expected.clone(), "{entries:?} {spans:?}");
            }
        }
        assert!(refused > 100 && certified > 100, "both cases met: {refused} refused, {certified} certified");
    }

    /// The bound against brute force, centre by centre and line by line: every line through the
    /// centre (every other point's line and every single-point candidate, counted with `orient2d`,
    /// its area by the general clipping) that could come within the margin of the best is in the
    /// span of directions the verdict leaves to sweep, decided exactly (`cmp_direction_with_key`);
    /// so a skipped centre has no such line. Tried against a best at the centre's own value (its
    /// largest line must be kept), at 0.97 of it (more lines must be), and at 1.3 times it, where
    /// most random centres must be skipped: the bound is not vacuous.
    #[test]
    fn the_centre_bound_keeps_every_line_that_could_come_near_the_best() {
        let (mut skippable, mut interior, mut spans, mut more_ranges_than_points) = (0, 0, 0, 0);
        // Random sets and lattices, and low-discrepancy sets, whose small values get more ranges
        // than points.
        let low_discrepancy = [(Kind::Sobol, 300), (Kind::Cmj, 400)].map(|(kind, n)| generate(kind, n, 1).unwrap());
        let random_and_lattices = 8;
        let sets = (0..random_and_lattices as u64).map(bounded).chain(low_discrepancy);
        for (seed, set) in sets.enumerate() {
            let d = distinct(&set);
            let (fractions, weights) = (fractions(d.n), weights_with_partners(&d));
            let m = d.len();
            let mut scratch = BoundScratch::default();
            for i in 0..m {
                let centre = d.points[i];
                if !is_interior(centre) {
                    continue;
                }
                interior += 1;
                let mut own = Best::new(&fractions);
                let mut lines = Vec::new();
                let partners = boundary_partners(centre);
                for (j, &q) in d.points.iter().enumerate() {
                    if j != i {
                        let (left, on) = super::super::brute::count(&d, centre, q);
                        own.offer(centre, q, [Through::Sample, Through::Sample], left, on);
                        lines.push((q, left, on));
                    }
                }
                for &b in partners.as_slice() {
                    let (left, on) = super::super::brute::count(&d, centre, b);
                    own.offer(centre, b, [Through::Sample, Through::Boundary], left, on);
                    lines.push((b, left, on));
                }
                let (value, ..) = own.into_parts();
                if seed >= random_and_lattices {
                    more_ranges_than_points += (DirectionRanges::bits_for(m, value) > m.ilog2()) as usize;
                }
                let bound = CentreBound::new(&d, &weights, i);
                for factor in [1.0, 0.97, 1.3] {
                    let best = Best::seeded(&fractions, factor * value + CONTENDER_MARGIN, Vec::new());
                    let verdict = centre_verdict(&bound, area_lipschitz(centre), &best, &mut scratch);
                    let (low, high) = match verdict {
                        CentreVerdict::SweepAll => continue,
                        CentreVerdict::Skip => (1, 0),
                        CentreVerdict::SweepKeys { low, high } => {
                            spans += 1;
                            (low, high)
                        }
                    };
                    skippable += (factor > 1.0 && verdict == CentreVerdict::Skip) as usize;
                    for &(q, left, on) in &lines {
                        let area = area_left_of(centre, q);
                        if best.cannot_improve(left, on, area, area) {
                            continue;
                        }
                        let kept = low <= high
                            && cmp_direction_with_key(centre, q, low) != Ordering::Less
                            && (high >= 1 << 32 || cmp_direction_with_key(centre, q, high) != Ordering::Greater);
                        assert!(
                            kept,
                            "seed {seed}, centre {i} {centre:?}, best {factor} × {value}: the line to {q:?} \
                             ({left} left, {on} on, area {area}) is outside {verdict:?}"
                        );
                    }
                }
            }
        }
        assert!(4 * skippable > interior, "{skippable} of {interior} interior centres skippable at 1.3 × their value");
        assert!(spans > 100, "only {spans} verdicts cut a centre down to a span");
        assert!(more_ranges_than_points > 100, "only {more_ranges_than_points} centres with more ranges than points");
    }

    /// Whether the folded direction of `q` from `centre` is at most (`Less`), at (`Equal`) or past
    /// the exact key `end`, exactly: `t = dy/(dx + |dy|)` against `T = end/K − 1` (`K = 2^31 − 1`) is
    /// the sign of `dy·K − (end − K)·(dx + |dy|)`, a sum of products of doubles.
    fn cmp_direction_with_key(centre: Point, q: Point, end: u64) -> Ordering {
        let fold = if is_after(centre, q) { 1.0 } else { -1.0 };
        let up = match (fold * q.y).partial_cmp(&(fold * centre.y)).unwrap() {
            Ordering::Greater => 1.0,
            Ordering::Less => -1.0,
            Ordering::Equal => 0.0,
        };
        let (k, e) = (2147483647.0, end as f64 - 2147483647.0);
        let s = sign_of_sum_of_products(&[
            (k, fold * q.y, false),
            (k, fold * centre.y, true),
            (e, fold * q.x, true),
            (e, fold * centre.x, false),
            (e, up * fold * q.y, true),
            (e, up * fold * centre.y, false),
        ]);
        s.as_ordering()
    }

    /// The count bounds of every direction range against brute force: for the line from each
    /// centre through every other point and every single-point candidate, in each range that holds
    /// its direction exactly (two, when it is a range's end), `certain ≤ left` and `left + on ≤
    /// certain + uncertain`, with `left` and `on` counted by `orient2d`. The lattices put many
    /// points' keys on the ranges' ends.
    #[test]
    fn every_range_and_union_of_ranges_bounds_the_counts_of_its_lines() {
        let mut on_an_end = 0;
        for seed in 0..8u64 {
            let set = bounded(seed);
            let d = distinct(&set);
            let weights = weights_with_partners(&d);
            let m = d.len();
            let (mut keys, mut histogram) = (Vec::new(), Histogram::default());
            for i in (0..m).step_by(3) {
                let centre = d.points[i];
                let partners = boundary_partners(centre);
                let bound = CentreBound::new(&d, &weights, i);
                let ranges =
                    DirectionRanges::fill(&bound, DirectionRanges::bits_for(m, 1.0 / 64.0), &mut keys, &mut histogram);
                let mut counts = vec![(0, 0); ranges.len()];
                ranges.counts(0..ranges.len(), &mut (0, bound.after_weight), bound.centre_weight(), &mut counts);
                // The unions of aligned groups of 8 and of 32 ranges, as the skipping tests them first.
                fn unions<const SIZE: usize>(ranges: &DirectionRanges, bound: &CentreBound) -> Vec<(u32, u32)> {
                    let mut running = (0, bound.after_weight);
                    (0..ranges.len() / SIZE)
                        .map(|g| ranges.union_counts::<SIZE>(g * SIZE, &mut running, bound.centre_weight()))
                        .collect()
                }
                let (by_8, by_32) = (unions::<8>(&ranges, &bound), unions::<32>(&ranges, &bound));
                let others = d.points.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &q)| q);
                for q in others.chain(partners.as_slice().iter().copied()) {
                    let (left, on) = crate::discrepancy::brute::count(&d, centre, q);
                    // Left of the folded direction, as the sweep counts.
                    let (left, on) = if is_after(centre, q) { (left, on) } else { (d.n - left - on, on) };
                    let key = pencil_key(centre, q, pencil_half(centre, q)) as u64 >> ranges.shift;
                    let mut held = 0;
                    for range in key.saturating_sub(1)..=(key + 1).min(ranges.len() as u64 - 1) {
                        let (lo, hi) = (range << ranges.shift, (range + 1) << ranges.shift);
                        let (from_lo, to_hi) =
                            (cmp_direction_with_key(centre, q, lo), cmp_direction_with_key(centre, q, hi));
                        if from_lo == Ordering::Less || to_hi == Ordering::Greater {
                            continue;
                        }
                        held += 1;
                        on_an_end += (from_lo == Ordering::Equal || to_hi == Ordering::Equal) as usize;
                        let range = range as usize;
                        for (what, (certain, uncertain)) in
                            [("range", counts[range]), ("8 ranges", by_8[range / 8]), ("32 ranges", by_32[range / 32])]
                        {
                            assert!(
                                certain <= left && left + on <= certain + uncertain,
                                "seed {seed}, centre {centre:?}, q {q:?}, range {range} ({what}): {certain} + {uncertain} against {left}, {on}"
                            );
                        }
                    }
                    assert!(held >= 1, "seed {seed}, centre {centre:?}, q {q:?}: in no range near its key");
                }
            }
        }
        eprintln!("{on_an_end} lines on a range's end");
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
