//! Small sets: counts straight from the definition, in loops made for vectors.
//!
//! # Design note
//!
//! *What.* The same candidate lines and counts as [`super::angular`], for sets of up to 64 points,
//! where the sweep's sorting and bookkeeping cost more than the counting they save.
//!
//! *How.* The folded direction of the line through two points is the same seen from either, and so
//! is its [`pencil_key`] (the fold negates exactly): one matrix `K` of keys per evaluation, `K[i][j]`
//! for the line `p_i p_j`, each row's upper part computed side by side from coordinate arrays. For a
//! centre `p_i` the line to `p_j` in folded direction `θ` has on its left the points after `p_i`
//! (index above `i`: the points are sorted) whose direction is later than `θ`, and the points before
//! `p_i` whose direction is earlier; on it, those of direction `θ` (see the angular note).
//!
//! A centre's candidate lines are laid out as *lanes*: the lines to the points after it, then its
//! single-point candidates ([`boundary_partners`]), padded to blocks of [`LANES`]. The counts are one
//! pass over the other points, each compared with all lanes at once (no horizontal sums), and the
//! areas one pass over the lanes ([`areas_left_of_lines_through_interior`], no table, no branch):
//! explicit vector code ([`wide`], safe, SSE2 or wider as the target allows). Keys at least two
//! units apart decide by themselves ([`cmp_pencil_keys`]). A lane with another key closer than that
//! is repaired with the exact comparator ([`cmp_pencil_direction`]) on those close points only, which
//! also finds the points collinear with it (their keys are at most one unit apart). Keys are stored
//! biased ([`biased_pencil_key`]) and compared eight at a time ([`cmp_pencil_keys_x8`]).
//!
//! Lanes are offered to [`Best`] four at a time: a quad whose counts are all certified and none of
//! whose lines comes within a rounding margin of the best value so far is skipped whole, which is
//! most of them once a good candidate has been seen.
//!
//! A line through several points is evaluated once: from its lexicographically smallest point, and
//! there by its lowest-index point after the centre. The single-point candidates (weight zero) are
//! skipped when a sample point lies on their line or an earlier partner has their direction. Lanes
//! are offered to [`Best`] in a fixed order (points after the centre by index, then partners), so
//! the witness is the one the order picks on ties.
//!
//! *Complexity.* `O(m²)` per centre, `O(m³)` in all, with a small constant: for `m` up to 64 it
//! beats the `O(m² log m)` sweep ([`SMALL_MAX_POINTS`], measured in docs/benchmarks.md).

use super::{boundary_partners, Best, Contender, Discrepancy, Through};
use crate::construct::fast::{areas_left_of_lines_through_interior, coordinates_are_regular};
use crate::predicates::{
    biased_pencil_key, cmp_pencil_direction, cmp_pencil_keys, cmp_pencil_keys_x8, pencil_half, pencil_key,
    pencil_key_of_folded, Point, Sign,
};
use crate::sample_set::Distinct;
use std::cmp::Ordering;
use wide::{f64x4, i32x4, i32x8};

/// Up to this many distinct points [`super::Evaluator`] uses this kernel rather than the sweep:
/// measured faster on random, jittered and grid sets up to 64 points, about even at 96 to 128
/// (docs/benchmarks.md).
pub const SMALL_MAX_POINTS: usize = 64;

/// How far short of the threshold ([`Best::threshold`]) a line's value, computed with `k · fl(1/n)`
/// instead of the table's `fl(k/n)`, must fall for its quad to be skipped. For `k ≤ n` the two
/// fractions differ by at most `3·2^-53` (three roundings of a value at most 1), and the
/// subtractions from the area add `2^-53` each: the computed values differ by less than `2.5·ε`, and
/// with `4·ε` (less the rounding of `threshold − 4ε` itself) a line that reaches the threshold is
/// never skipped.
const SKIP_MARGIN: f64 = 4.0 * f64::EPSILON;

/// Lanes are padded to a multiple of this: two 128-bit vectors of `i32`, one 256-bit one, and the
/// vector loops need no scalar remainder.
const LANES: usize = 8;

/// Buffers reused across evaluations, grown and never cleared: every slot whose value is used is
/// written first.
#[derive(Default)]
pub(crate) struct SmallScratch {
    /// `m × m`, row-major, biased keys; the diagonal is unused.
    keys: Vec<i32>,
    xs: Vec<f64>,
    ys: Vec<f64>,
    lanes: Lanes,
    /// The contenders' allocation, kept between evaluations.
    contenders: Vec<Contender>,
}

/// One centre's candidate lines, one entry per lane.
#[derive(Default)]
struct Lanes {
    key: Vec<i32>,
    /// The folded direction of the line (towards the lexicographically later point).
    ux: Vec<f64>,
    uy: Vec<f64>,
    /// Weight of the points certified left of the line; of the points known on it (the centre, and
    /// the lane's own point); how many other keys are within one unit of its key (then the counts
    /// are not certified). Signed, as the vector units compare.
    left: Vec<i32>,
    on: Vec<i32>,
    close: Vec<i32>,
    area: Vec<f64>,
    /// The partner and its half, for the single-point lanes (after the `m − 1 − i` point lanes).
    partners: Vec<(Point, Sign)>,
    /// Lanes in use, padding included; the vectors may be longer.
    len: usize,
}

impl Lanes {
    /// Room for `count` lanes, padded to whole blocks. The padding lanes hold whatever an earlier
    /// centre left there (or the initial values): the vector loops compute them, nothing reads them.
    fn reset(&mut self, count: usize) {
        self.len = count.div_ceil(LANES) * LANES;
        if self.key.len() < self.len {
            self.key.resize(self.len, 0);
            self.ux.resize(self.len, 1.0);
            self.uy.resize(self.len, 0.0);
            self.left.resize(self.len, 0);
            self.on.resize(self.len, 0);
            self.close.resize(self.len, 0);
            self.area.resize(self.len, 0.0);
        }
        self.partners.clear();
    }
}

/// The exact half-plane discrepancy of a small set.
pub(crate) fn discrepancy(d: &Distinct, fractions: &[f64], scratch: &mut SmallScratch) -> Discrepancy {
    fill_keys(d, scratch);
    discrepancy_of_keys(d, fractions, scratch)
}

/// The largest float value of the lines [`discrepancy`] evaluates from `centres` (indices of
/// distinct points): a lower bound on the maximum, up to rounding. The key matrix is filled for
/// [`discrepancy_of_keys`] to go on with.
pub(crate) fn largest_from(d: &Distinct, fractions: &[f64], scratch: &mut SmallScratch, centres: &[usize]) -> f64 {
    fill_keys(d, scratch);
    let best = offer_centres(d, fractions, scratch, centres.iter().copied());
    let (value, _, buffer) = best.into_parts();
    scratch.contenders = buffer;
    value
}

/// The lines of `centres` offered to a best that holds the contenders' allocation (hand it back
/// to `scratch.contenders`), once [`fill_keys`] has run.
fn offer_centres<'f>(
    d: &Distinct,
    fractions: &'f [f64],
    scratch: &mut SmallScratch,
    centres: impl Iterator<Item = usize>,
) -> Best<'f> {
    let m = d.len();
    let SmallScratch { keys, xs, ys, lanes, contenders } = scratch;
    let mut best = Best::with_buffer(fractions, std::mem::take(contenders));
    let regular = coordinates_are_regular(&d.points);
    for i in centres {
        centre(d, &keys[i * m..(i + 1) * m], xs, ys, i, regular, lanes, &mut best);
    }
    best
}

/// The coordinate arrays and the key matrix of `d`.
fn fill_keys(d: &Distinct, scratch: &mut SmallScratch) {
    let m = d.len();
    let SmallScratch { keys, xs, ys, .. } = scratch;
    xs.clear();
    ys.clear();
    xs.extend(d.points.iter().map(|p| p.x));
    ys.extend(d.points.iter().map(|p| p.y));
    keys.resize(keys.len().max(m * m), 0);
    for i in 0..m {
        // The points after the centre are in the positive half: no fold.
        let (cx, cy) = (xs[i], ys[i]);
        let row = &mut keys[i * m + i + 1..(i + 1) * m];
        for ((key, &x), &y) in row.iter_mut().zip(&xs[i + 1..]).zip(&ys[i + 1..]) {
            *key = biased_pencil_key(pencil_key_of_folded(x - cx, y - cy));
        }
        for j in i + 1..m {
            keys[j * m + i] = keys[i * m + j];
        }
    }
}

/// [`discrepancy`] once [`fill_keys`] has run.
pub(crate) fn discrepancy_of_keys(d: &Distinct, fractions: &[f64], scratch: &mut SmallScratch) -> Discrepancy {
    let best = offer_centres(d, fractions, scratch, 0..d.len());
    let (discrepancy, buffer) = best.finish_keeping_buffer(d);
    scratch.contenders = buffer;
    discrepancy
}

/// For every lane, the weight of the other points certified left of its line, and how many keys
/// other than its own point's (the first `point_lanes` lanes have one) are within one unit of its
/// key. Block by block, each block's keys and tallies held in vector registers while every other
/// point (its key in `row`, the centre's row of the key matrix) is compared with all of its lanes at
/// once. (Explicit vectors: left to itself the compiler vectorises over the other points instead,
/// and spills the lanes.)
fn count_lanes<const UNIT_WEIGHTS: bool>(
    row: &[i32],
    weights: &[u32],
    i: usize,
    point_lanes: usize,
    lanes: &mut Lanes,
) {
    let len = lanes.len;
    let Lanes { key, left, close, .. } = lanes;
    let others = row.len() as i32 - 1;
    let blocks = key[..len].chunks_exact(LANES).zip(left.chunks_exact_mut(LANES)).zip(close.chunks_exact_mut(LANES));
    for (block, ((key, left), close)) in blocks.enumerate() {
        let key = i32x8::from(key);
        let (mut counted, mut far) = (i32x8::ZERO, i32x8::ZERO);
        // Before the centre a point is left of a lane's line when its direction is earlier, after the
        // centre when it is later: two loops, so that the choice is not made per lane. Masks are −1
        // where true; `far` sums minus the points whose key decides. Without duplicates every
        // weight is 1 and `counted` sums minus the points left.
        let weigh = |mask: i32x8, weight: u32| if UNIT_WEIGHTS { mask } else { mask & i32x8::splat(-(weight as i32)) };
        for (&other, &weight) in row[..i].iter().zip(&weights[..i]) {
            let (earlier, later) = cmp_pencil_keys_x8(other, key);
            counted += weigh(earlier, weight);
            far += earlier | later;
        }
        for (&other, &weight) in row[i + 1..].iter().zip(&weights[i + 1..]) {
            let (earlier, later) = cmp_pencil_keys_x8(other, key);
            counted += weigh(later, weight);
            far += earlier | later;
        }
        let close_keys = i32x8::splat(others) + far;
        for (t, (&l, &c)) in counted.as_array().iter().zip(close_keys.as_array()).enumerate() {
            left[t] = -l;
            close[t] = c - (block * LANES + t < point_lanes) as i32;
        }
    }
}

/// The bit mask of the lanes (of four) whose line might reach `threshold`: with `left` points left
/// of it, `on` on it and area `area` on the left, value `max(fl(l+o)/n − A, A − fl(l)/n)`, here
/// computed with `reciprocal = fl(1/n)` and the `SKIP_MARGIN`; and of the lanes whose area is NaN
/// (which [`Best::offer_with_area`] reports). Never clear for a lane that reaches `threshold` by the
/// fractions table; may be set for one that does not.
#[inline]
fn may_reach(left: i32x4, on: i32x4, area: f64x4, reciprocal: f64x4, threshold: f64) -> u32 {
    let value = f64x4::splat(threshold - SKIP_MARGIN);
    let open = area - f64x4::from_i32x4(left) * reciprocal;
    let closed = f64x4::from_i32x4(left + on) * reciprocal - area;
    (closed.simd_gt(value) | open.simd_gt(value) | area.simd_ne(area)).to_bitmask()
}

#[allow(clippy::too_many_arguments)]
fn centre(
    d: &Distinct,
    row: &[i32],
    xs: &[f64],
    ys: &[f64],
    i: usize,
    regular: bool,
    lanes: &mut Lanes,
    best: &mut Best,
) {
    let c = d.points[i];
    let m = d.len();
    let weight = d.weights[i];

    // The lanes: lines to the points after the centre, then the single-point candidates.
    let partners = boundary_partners(c);
    let partners = partners.as_slice();
    let point_lanes = m - 1 - i;
    lanes.reset(point_lanes + partners.len());
    lanes.key[..point_lanes].copy_from_slice(&row[i + 1..]);
    for (u, &x) in lanes.ux.iter_mut().zip(&xs[i + 1..]) {
        *u = x - c.x;
    }
    for (u, &y) in lanes.uy.iter_mut().zip(&ys[i + 1..]) {
        *u = y - c.y;
    }
    for (k, &b) in partners.iter().enumerate() {
        let half = pencil_half(c, b);
        let key = pencil_key(c, b, half);
        // An earlier partner with the same direction is the same line.
        let repeated = partners[..k].iter().any(|&e| {
            let e_half = pencil_half(c, e);
            cmp_pencil_keys(pencil_key(c, e, e_half), key).is_none()
                && cmp_pencil_direction(c, e, e_half, b, half) == Ordering::Equal
        });
        if !repeated {
            let lane = point_lanes + lanes.partners.len();
            let fold = if half == Sign::Positive { 1.0 } else { -1.0 };
            lanes.key[lane] = biased_pencil_key(key);
            lanes.ux[lane] = (b.x - c.x) * fold;
            lanes.uy[lane] = (b.y - c.y) * fold;
            lanes.partners.push((b, half));
        }
    }
    let used = point_lanes + lanes.partners.len();
    // On the pixel's boundary the vector formula's chords degenerate, and in a set with irregular
    // directions (coordinates within 2^-900 of zero) its reciprocals could overflow: such centres
    // use the general clipping.
    let interior = c.x > 0.0 && c.x < 1.0 && c.y > 0.0 && c.y < 1.0 && regular;
    for (on, &w) in lanes.on[..point_lanes].iter_mut().zip(&d.weights[i + 1..]) {
        *on = (weight + w) as i32;
    }
    lanes.on[point_lanes..used].fill(weight as i32);
    if d.n as usize == m {
        count_lanes::<true>(row, &d.weights, i, point_lanes, lanes);
    } else {
        count_lanes::<false>(row, &d.weights, i, point_lanes, lanes);
    }
    if interior {
        // In fours, over the lanes in use only.
        let quads = used.div_ceil(4) * 4;
        let directions = lanes.ux.chunks_exact(4).zip(lanes.uy.chunks_exact(4));
        for (area, (ux, uy)) in lanes.area[..quads].chunks_exact_mut(4).zip(directions) {
            let areas = areas_left_of_lines_through_interior(c, f64x4::from(ux), f64x4::from(uy));
            area.copy_from_slice(areas.as_array());
        }
    }

    // For a lane whose counts are not certified: the weight of the points left of the line through
    // the centre and `q` and of those on it, among the points whose keys are within one unit of the
    // lane's (the others are certified and counted already), by the exact comparator; `None` when
    // another point on the line makes this the wrong place to evaluate it (`skip(j)` for a sample
    // point j on the line). All the points on the line are among these: collinear directions have
    // keys at most one unit apart.
    let exact_count = |lane: usize, q: Point, half: Sign, skip: &dyn Fn(usize) -> bool| -> Option<(u32, u32)> {
        let key = lanes.key[lane];
        let (mut left, mut on) = (0u32, 0u32);
        for (j, (&r, &w)) in d.points.iter().zip(&d.weights).enumerate() {
            if j == i || r == q || row[j].abs_diff(key) > 1 {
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
        Some((lanes.left[lane] as u32 + left, on))
    };

    let reciprocal = f64x4::splat(1.0 / d.n as f64);
    for quad in 0..used.div_ceil(4) {
        let quad_lanes = 4 * quad..(4 * quad + 4).min(used);
        if interior {
            // A quad whose counts are all certified and none of whose lines reaches the threshold
            // changes nothing: skipped whole, with a margin for the multiplication that stands in
            // for the table's division (`SKIP_MARGIN`).
            let all = 4 * quad..4 * quad + 4;
            let uncertain = i32x4::from(&lanes.close[all.clone()]).simd_gt(i32x4::ZERO).to_bitmask();
            let left = i32x4::from(&lanes.left[all.clone()]);
            let on = i32x4::from(&lanes.on[all.clone()]);
            let beats = may_reach(left, on, f64x4::from(&lanes.area[all]), reciprocal, best.threshold());
            if (uncertain | beats) & ((1 << quad_lanes.len()) - 1) == 0 {
                continue;
            }
        }
        for lane in quad_lanes {
            let (mut left, close) = (lanes.left[lane] as u32, lanes.close[lane]);
            let (from, to, kinds, on) = if lane < point_lanes {
                let j = i + 1 + lane;
                let q = d.points[j];
                let mut on = lanes.on[lane] as u32;
                // A point before the centre on the line, or one after it with a lower index (either
                // way an index below j) evaluates the line from there.
                if close > 0 {
                    match exact_count(lane, q, Sign::Positive, &|k| k < j) {
                        Some((l, o)) => (left, on) = (l, on + o),
                        None => continue,
                    }
                }
                (c, q, [Through::Sample, Through::Sample], on)
            } else {
                let (b, half) = lanes.partners[lane - point_lanes];
                if close > 0 {
                    // Any sample point on the line makes it a sample line, evaluated as such.
                    match exact_count(lane, b, half, &|_| true) {
                        Some((l, _)) => left = l,
                        None => continue,
                    }
                }
                // Directed towards the lexicographically later point: the folded direction.
                if half == Sign::Positive {
                    (c, b, [Through::Sample, Through::Boundary], weight)
                } else {
                    (b, c, [Through::Boundary, Through::Sample], weight)
                }
            };
            if interior {
                best.offer_with_area(from, to, kinds, left, on, lanes.area[lane]);
            } else {
                best.offer(from, to, kinds, left, on);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discrepancy::fractions;

    #[test]
    fn lanes_that_reach_the_threshold_are_never_skipped() {
        // Lines whose value by the fractions table is a few ulps above, at or below the threshold,
        // for every n up to 64 and every count: `may_reach` must flag every line that reaches it,
        // and every lane whose area is NaN.
        let mut rng = crate::sampling::rng::Rng::new(0x2545_f491_4f6c_dd1d);
        let mut next = || rng.next_u64();
        let mut reaching = 0;
        for n in 1..=64u32 {
            let table = fractions(n);
            let reciprocal = f64x4::splat(1.0 / n as f64);
            for _ in 0..2000 {
                let mut left = [0i32; 4];
                let mut on = [0i32; 4];
                let mut area = [0.0f64; 4];
                for t in 0..4 {
                    left[t] = (next() % (n as u64 + 1)) as i32;
                    on[t] = (next() % (n as u64 + 1 - left[t] as u64)) as i32;
                    area[t] = (next() >> 11) as f64 / (1u64 << 53) as f64;
                }
                // The threshold sits just below, at or just above one lane's value by the table.
                let t = (next() % 4) as usize;
                let value_of = |t: usize| {
                    let closed = table[(left[t] + on[t]) as usize] - area[t];
                    let open = area[t] - table[left[t] as usize];
                    closed.max(open)
                };
                let mut threshold = value_of(t);
                for _ in 0..next() % 4 {
                    threshold = if next() % 2 == 0 { threshold.next_down() } else { threshold.next_up() };
                }
                let mask = may_reach(i32x4::new(left), i32x4::new(on), f64x4::new(area), reciprocal, threshold);
                for (lane, reaches) in (0..4).map(|lane| (lane, value_of(lane) >= threshold)) {
                    if reaches {
                        reaching += 1;
                        assert!(mask & (1 << lane) != 0, "n = {n}, lane {lane}: reaches {threshold} but skipped");
                    }
                }
            }
        }
        assert!(reaching > 20_000, "{reaching} lanes at or above the threshold");
        let nan = f64x4::new([0.25, f64::NAN, 0.5, 0.5]);
        let mask = may_reach(i32x4::splat(0), i32x4::splat(0), nan, f64x4::splat(1.0), 2.0);
        assert_eq!(mask, 0b10, "a NaN area is flagged (and only it: no value reaches 2)");
    }
}
