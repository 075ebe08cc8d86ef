//! Every point's pencil in key order, kept across moves: the incremental evaluation's span cuts in
//! `O(log m)` instead of `O(m)`.
//!
//! # Design note
//!
//! *What.* [`PencilOrders`] holds, for every point of a set without coincident points (by the
//! caller's index), the other points and its boundary partners sorted by [`pencil_key`], with
//! their sides (lexicographically after the centre or not) and the prefix sums of their signed
//! weights (`+1` before the centre, `−1` after it, `0` for a partner). [`PencilOrders::cut`] gives,
//! for a candidate that moved a few points, exactly what [`super::angular`]'s `keep_spans` gives
//! from the candidate's freshly computed keys: the entries whose keys are in each span, the count
//! at each span's start, and the same refusal when the keys do not certify a cut.
//!
//! *Why.* The incremental evaluation sweeps, for every centre that did not move, only the few
//! lines in its spans. Finding them from scratch costs every other point's key and a pass over
//! them per span: `O(m)` per centre, `O(m²)` per candidate, which was 74% of a 256-point chain
//! (docs/benchmarks.md, "Incremental evaluation"). A centre's keys of the points that did not move
//! are the current set's, so from a sorted order a span is two binary searches, its start's count
//! a prefix sum, and only the moved points' old entries (skipped) and new ones (added) are looked
//! at one by one.
//!
//! *How.* A cut of span `low..=high` keeps the keys `from = low − 1 ..= to = high + 1` (the
//! widening of `keep_spans`). Its count is the weight after the centre plus the signed weights
//! short of `from`: the prefix sum at the first key `≥ from`, corrected for the moved points' old
//! and new entries. The certification needs to know whether the keys `from − 1`, `from`, `to` and
//! `to + 1` occur: each is a run next to one of the two binary searches' results, walked while the
//! key repeats (moved points' old entries do not count). A commit ([`PencilOrders::commit`])
//! rebuilds the moved points' orders (`O(m log m)` each) and, in every other order, slides each
//! moved point's entry from its old place to its new one, fixing the prefix sums on the way: one
//! step of an insertion sort, as short as the move late in an annealing. (A first version merged
//! every order anew, `O(m)` each: 46% of a 256-point chain.)
//!
//! *Complexity.* `O(m²)` memory: `12 (m + 6)` bytes per point, 0.8 MB at 256 points; used up to
//! [`SORTED_MAX_POINTS`] (12.6 MB). Above it, or when that memory is refused (`try_reserve`), the
//! incremental evaluation cuts from the keys.
//! A cut is `O(s log m + kept + k·s)` for `s` spans and `k` moved points; a commit is
//! `O(k·m (log m + d) + k·m log m)`, `d` the slides' length (`O(m)` only when a side changes).
//!
//! *Invariant* (`PencilOrders::validate`, run after each commit in the tests): every order is the
//! one a fresh build of the current set gives, up to the order of equal keys.

use super::angular::{entry_of, SpanCut, MAX_SPANS};
use super::boundary_partners;
use crate::predicates::{pencil_half, pencil_key, Point, Sign};

/// Sets of at most this many points keep their pencils' orders (12.6 MB at the cap).
pub(crate) const SORTED_MAX_POINTS: usize = 1024;

/// Bit of a tag set when the entry's point is lexicographically after the centre.
const AFTER: u32 = 1 << 31;
/// Bit of a tag set when the entry is a partner; the low bits are the partner's number, else the
/// point's caller index.
const PARTNER: u32 = 1 << 30;
const NUMBER: u32 = PARTNER - 1;

/// A point that moved, seen from one centre: its caller index, and its key and side before and
/// after the move.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MovedEntry {
    pub(crate) index: usize,
    pub(crate) from: (u32, bool),
    pub(crate) to: (u32, bool),
}

/// The orders of every point's pencil (see the module's note).
#[derive(Default)]
pub(crate) struct PencilOrders {
    /// Row length: the `n − 1` other points and at most 6 partners.
    stride: usize,
    lens: Vec<usize>,
    /// Row `k` (`k · stride ..`): the keys of point `k`'s entries, ascending, and their tags.
    keys: Vec<u32>,
    tags: Vec<u32>,
    /// Row `k` (`k · (stride + 1) ..`): `prefix[t]` is the signed weight of the first `t` entries.
    prefix: Vec<i32>,
    /// Per point: the number of points after it.
    after_total: Vec<u32>,
    /// A row being built.
    row: Vec<(u32, u32)>,
}

/// The key of the line from `centre` through `q`, and whether `q` is lexicographically after it.
pub(crate) fn key_and_side(centre: Point, q: Point) -> (u32, bool) {
    let half = pencil_half(centre, q);
    (pencil_key(centre, q, half), half == Sign::Positive)
}

fn tag(number: usize, after: bool) -> u32 {
    number as u32 | if after { AFTER } else { 0 }
}

impl PencilOrders {
    /// The orders of `points` (distinct; at most [`SORTED_MAX_POINTS`]); false, with nothing
    /// built, when their memory cannot be allocated (then the caller cuts from the keys).
    pub(crate) fn build(&mut self, points: &[Point]) -> bool {
        let n = points.len();
        debug_assert!(n <= SORTED_MAX_POINTS);
        self.stride = n + 5;
        let entries = n * self.stride;
        self.keys.clear();
        self.tags.clear();
        self.prefix.clear();
        if self.keys.try_reserve_exact(entries).is_err()
            || self.tags.try_reserve_exact(entries).is_err()
            || self.prefix.try_reserve_exact(entries + n).is_err()
        {
            return false;
        }
        self.lens.clear();
        self.lens.resize(n, 0);
        self.keys.resize(entries, 0);
        self.tags.resize(entries, 0);
        self.prefix.resize(entries + n, 0);
        self.after_total.clear();
        self.after_total.resize(n, 0);
        for k in 0..n {
            self.build_row(points, k);
        }
        true
    }

    /// Rebuilds point `k`'s order from scratch.
    fn build_row(&mut self, points: &[Point], k: usize) {
        let centre = points[k];
        let mut row = std::mem::take(&mut self.row);
        row.clear();
        for (q, &p) in points.iter().enumerate().filter(|&(q, _)| q != k) {
            let (key, after) = key_and_side(centre, p);
            row.push((key, tag(q, after)));
        }
        for (number, &b) in boundary_partners(centre).as_slice().iter().enumerate() {
            let (key, after) = key_and_side(centre, b);
            row.push((key, PARTNER | tag(number, after)));
        }
        row.sort_unstable();
        self.store_row(k, &row);
        self.row = row;
    }

    /// Writes `row` (sorted by key) as point `k`'s order, with its prefix sums.
    fn store_row(&mut self, k: usize, row: &[(u32, u32)]) {
        let start = k * self.stride;
        let prefix = &mut self.prefix[k * (self.stride + 1)..(k + 1) * (self.stride + 1)];
        let (mut sum, mut after_total) = (0i32, 0u32);
        prefix[0] = 0;
        for (t, &(key, tag)) in row.iter().enumerate() {
            self.keys[start + t] = key;
            self.tags[start + t] = tag;
            let weight = i32::from(tag & PARTNER == 0);
            let after = tag & AFTER != 0;
            sum += if after { -weight } else { weight };
            after_total += if after { weight as u32 } else { 0 };
            prefix[t + 1] = sum;
        }
        self.lens[k] = row.len();
        self.after_total[k] = after_total;
    }

    /// Makes the orders those of `points`, the set `old` with the points at the caller's indices
    /// `moved` (marked in `is_moved`) moved. In every other order each moved point's entry slides
    /// from its old place to its new one, as one step of an insertion sort: late in an annealing
    /// the moves are short, and so are the slides.
    pub(crate) fn commit(&mut self, old: &[Point], points: &[Point], moved: &[usize], is_moved: &[bool]) {
        for k in 0..points.len() {
            if is_moved[k] {
                continue;
            }
            let centre = points[k];
            for &s in moved {
                let from = key_and_side(centre, old[s]);
                let to = key_and_side(centre, points[s]);
                self.slide(k, s, from, to);
            }
        }
        for &s in moved {
            self.build_row(points, s);
        }
    }

    /// Moves point `s`'s entry in point `k`'s order from key and side `from` to `to`, keeping the
    /// keys sorted and the prefix sums true.
    fn slide(&mut self, k: usize, s: usize, from: (u32, bool), to: (u32, bool)) {
        let start = k * self.stride;
        let len = self.lens[k];
        let keys = &mut self.keys[start..start + len];
        let tags = &mut self.tags[start..start + len];
        let prefix = &mut self.prefix[k * (self.stride + 1)..][..len + 1];
        let signed = |tag: u32| {
            let weight = i32::from(tag & PARTNER == 0);
            if tag & AFTER != 0 {
                -weight
            } else {
                weight
            }
        };
        let old_tag = tag(s, from.1);
        let new_tag = tag(s, to.1);
        let mut t = keys.partition_point(|&x| x < from.0);
        while tags[t] != old_tag {
            t += 1;
            debug_assert_eq!(keys[t], from.0, "point {s}'s entry is in point {k}'s order");
        }
        let p = t;
        if to.0 > from.0 {
            while t + 1 < len && keys[t + 1] < to.0 {
                keys[t] = keys[t + 1];
                tags[t] = tags[t + 1];
                t += 1;
            }
        } else {
            while t > 0 && keys[t - 1] > to.0 {
                keys[t] = keys[t - 1];
                tags[t] = tags[t - 1];
                t -= 1;
            }
        }
        keys[t] = to.0;
        tags[t] = new_tag;
        // The sums change from the first moved slot to the last; past it only by a change of side.
        let (low, high) = (t.min(p), t.max(p));
        for u in low..=high {
            prefix[u + 1] = prefix[u] + signed(tags[u]);
        }
        let change = signed(new_tag) - signed(old_tag);
        if change != 0 {
            prefix[high + 2..].iter_mut().for_each(|sum| *sum += change);
            self.after_total[k] = (self.after_total[k] as i32 - change / 2) as u32;
        }
    }

    /// Cuts point `k`'s spans for the candidate as `keep_spans` cuts them from the candidate's
    /// entries (`m` distinct points, `position` their indices by caller index): the kept entries
    /// into `out`, span after span, and `cuts`; false when the keys do not certify a cut. `moved`
    /// are the moved points seen from `k` (which did not move), marked in `is_moved`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn cut(
        &self,
        k: usize,
        moved: &[MovedEntry],
        is_moved: &[bool],
        position: &[usize],
        spans: &[(u64, u64)],
        out: &mut [u64],
        cuts: &mut Vec<SpanCut>,
    ) -> bool {
        if spans.len() > MAX_SPANS {
            return false;
        }
        let m = position.len();
        let start = k * self.stride;
        let keys = &self.keys[start..start + self.lens[k]];
        let tags = &self.tags[start..start + self.lens[k]];
        let prefix = &self.prefix[k * (self.stride + 1)..];
        let signed = |after: bool| if after { -1 } else { 1 };
        let stays = |t: usize| tags[t] & PARTNER != 0 || !is_moved[(tags[t] & NUMBER) as usize];
        let mut after_total = self.after_total[k] as i64;
        for entry in moved {
            after_total += i64::from(entry.to.1) - i64::from(entry.from.1);
        }
        // Whether the candidate has an entry of key `key`: the run of equal keys from `t` on (or
        // back from `t`), and the moved points' new keys.
        let occurs_forward = |key: u32, t: usize| {
            keys[t..].iter().take_while(|&&x| x == key).enumerate().any(|(e, _)| stays(t + e))
                || moved.iter().any(|entry| entry.to.0 == key)
        };
        let occurs_backward = |key: u32, t: usize| {
            keys[..t].iter().rev().take_while(|&&x| x == key).enumerate().any(|(e, _)| stays(t - 1 - e))
                || moved.iter().any(|entry| entry.to.0 == key)
        };
        let mut written = 0;
        for &(low, high) in spans {
            let from = low.saturating_sub(1).min(u32::MAX as u64) as u32;
            let to = (high + 1).min(u32::MAX as u64) as u32;
            let first = keys.partition_point(|&x| x < from);
            let end = keys.partition_point(|&x| x <= to);
            let below_from = from > 0 && occurs_backward(from - 1, first);
            let at_from = occurs_forward(from, first);
            let at_to = occurs_backward(to, end);
            let above_to = to < u32::MAX && occurs_forward(to + 1, end);
            if (below_from && at_from) || (at_to && above_to) {
                return false;
            }
            let mut short = i64::from(prefix[first]);
            for entry in moved {
                short -= if entry.from.0 < from { signed(entry.from.1) } else { 0 };
                short += if entry.to.0 < from { signed(entry.to.1) } else { 0 };
            }
            let cut_start = written;
            for t in first..end {
                let tag = tags[t];
                let index = if tag & PARTNER != 0 {
                    m + (tag & NUMBER) as usize
                } else if is_moved[(tag & NUMBER) as usize] {
                    continue;
                } else {
                    position[(tag & NUMBER) as usize]
                };
                out[written] = entry_of(keys[t], tag & AFTER != 0, index);
                written += 1;
            }
            for entry in moved.iter().filter(|entry| (from..=to).contains(&entry.to.0)) {
                out[written] = entry_of(entry.to.0, entry.to.1, position[entry.index]);
                written += 1;
            }
            cuts.push(SpanCut { start: cut_start, kept: written - cut_start, left: (after_total + short) as u32 });
        }
        true
    }

    /// Checks the invariant against a fresh build of `points`.
    #[cfg(test)]
    pub(crate) fn validate(&self, points: &[Point]) -> Result<(), String> {
        let mut fresh = PencilOrders::default();
        assert!(fresh.build(points), "the test's orders fit in memory");
        for k in 0..points.len() {
            let row = |o: &PencilOrders| {
                let start = k * o.stride;
                let mut row: Vec<(u32, u32)> = (start..start + o.lens[k]).map(|t| (o.keys[t], o.tags[t])).collect();
                let sorted = row.windows(2).all(|w| w[0].0 <= w[1].0);
                row.sort_unstable();
                (row, sorted, o.after_total[k], o.prefix[k * (o.stride + 1)..][..o.lens[k] + 1].to_vec())
            };
            let (kept, kept_sorted, kept_after, kept_prefix) = row(self);
            let (want, _, want_after, want_prefix) = row(&fresh);
            if !kept_sorted || kept != want || kept_after != want_after {
                return Err(format!("point {k}: its kept order is not the fresh one"));
            }
            // Prefix sums agree where the keys change (equal keys may be in any order).
            let keys = &fresh.keys[k * fresh.stride..][..fresh.lens[k]];
            for t in (0..=keys.len()).filter(|&t| t == 0 || t == keys.len() || keys[t - 1] != keys[t]) {
                if kept_prefix[t] != want_prefix[t] {
                    return Err(format!(
                        "point {k}: prefix {t} is {} but should be {}",
                        kept_prefix[t], want_prefix[t]
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discrepancy::angular::{cut_from_keys, fill_weights_with_partners, Scratch};
    use crate::discrepancy::test_sets::start;
    use crate::predicates::lex_key;
    use crate::sample_set::Distinct;
    use crate::sampling::rng::Rng;

    /// A move: anywhere, a little, along a lattice line, onto an edge, or next to another point
    /// (its keys a unit or two from that point's).
    fn moved(p: Point, points: &[Point], rng: &mut Rng) -> Point {
        let clamp = |v: f64| v.clamp(0.0, 1.0) + 0.0;
        match rng.below(5) {
            4 => {
                let q = points[rng.below(points.len() as u64) as usize];
                Point::new(clamp(q.x + 3e-10), clamp(q.y - 2e-10))
            }
            0 => Point::new(rng.unit(), rng.unit()),
            1 => Point::new(clamp(p.x + 1e-3 * (rng.unit() - 0.5)), clamp(p.y + 1e-3 * (rng.unit() - 0.5))),
            2 => Point::new((rng.below(7) as f64) / 6.0, clamp(p.y + 0.05 * (rng.unit() - 0.5))),
            _ => Point::new(clamp(p.x + 0.1 * (rng.unit() - 0.5)), 1.0),
        }
    }

    /// Spans as the incremental evaluation makes them, sorted and three units apart: around a
    /// random key of the centre's (where equal and adjacent keys test the certification), around
    /// a moved point's keys, or reaching an end of the sweep.
    fn spans(keys: &[u32], moved: &[MovedEntry], rng: &mut Rng) -> Vec<(u64, u64)> {
        let mut spans: Vec<(u64, u64)> = Vec::new();
        for _ in 0..1 + rng.below(4) {
            // Keys one unit apart: a cut between them is not certified.
            let adjacent: Vec<u32> = keys.windows(2).filter(|w| w[1] == w[0] + 1).map(|w| w[1]).collect();
            if !adjacent.is_empty() && rng.below(2) == 0 {
                let key = u64::from(adjacent[rng.below(adjacent.len() as u64) as usize]);
                // `from = low − 1` or `to = high + 1` is the upper of the two.
                spans.push(if rng.below(2) == 0 {
                    (key + 1, key + 1 + rng.below(100))
                } else {
                    (key.saturating_sub(100), key - 2)
                });
                continue;
            }
            // Ending next to a moved point's new key: its entry decides the certification.
            if !moved.is_empty() && rng.below(3) == 0 {
                let key = u64::from(moved[rng.below(moved.len() as u64) as usize].to.0);
                spans.push(match rng.below(4) {
                    0 => (key + 1, key + 1 + rng.below(100)),
                    1 => (key + 2, key + 2 + rng.below(100)),
                    2 => (key.saturating_sub(100), key.saturating_sub(2)),
                    _ => (key.saturating_sub(100), key.saturating_sub(3)),
                });
                continue;
            }
            let around = match rng.below(3) {
                0 => u64::from(keys[rng.below(keys.len() as u64) as usize]),
                1 if !moved.is_empty() => u64::from(moved[rng.below(moved.len() as u64) as usize].to.0),
                _ => rng.below(u64::from(u32::MAX)),
            };
            let low = (around + rng.below(5)).saturating_sub(2 + [0, 3, 1000][rng.below(3) as usize]);
            let high = (around + [0, 1, 2, 50_000_000][rng.below(4) as usize]).min(u64::from(u32::MAX));
            spans.push(match rng.below(6) {
                0 => (0, high),
                1 => (low, u64::from(u32::MAX)),
                _ => (low, high),
            });
        }
        spans.sort_unstable();
        let mut merged: Vec<(u64, u64)> = Vec::new();
        for span in spans {
            match merged.last_mut() {
                Some(last) if span.0 <= last.1 + 3 => last.1 = last.1.max(span.1),
                _ => merged.push(span),
            }
        }
        merged
    }

    /// Every cut from the kept orders is the cut `keep_spans` makes from the candidate's fresh
    /// keys (the same entries per span, the same counts, the same refusals), and after each
    /// commit the orders are a fresh build's.
    #[test]
    fn a_cut_from_the_kept_orders_is_the_cut_from_fresh_keys() {
        let (mut cuts_compared, mut refused) = (0, 0);
        for seed in 0..30u64 {
            let mut rng = Rng::new(seed);
            let n = [9, 30, 64, 100][seed as usize / 5 % 4];
            let mut current = start(seed % 5, n, &mut rng);
            current.sort_unstable_by_key(|&p| lex_key(p));
            current.dedup();
            let n = current.len();
            // The keys assume points of the pixel (checked only in debug builds).
            assert!(crate::sample_set::SampleSet::new(current.clone()).is_ok(), "seed {seed}: {current:?}");
            let mut orders = PencilOrders::default();
            assert!(orders.build(&current));
            orders.validate(&current).unwrap();
            let mut scratch = Scratch::default();
            for step in 0..30 {
                let mut indices: Vec<usize> = (0..1 + rng.below(4)).map(|_| rng.below(n as u64) as usize).collect();
                indices.sort_unstable();
                indices.dedup();
                let mut candidate = current.clone();
                for &s in &indices {
                    candidate[s] = moved(current[s], &current, &mut rng);
                }
                assert!(crate::sample_set::SampleSet::new(candidate.clone()).is_ok(), "seed {seed}: {candidate:?}");
                let mut caller: Vec<usize> = (0..n).collect();
                caller.sort_unstable_by_key(|&k| lex_key(candidate[k]));
                if caller.windows(2).any(|w| candidate[w[0]] == candidate[w[1]]) {
                    continue;
                }
                let distinct = Distinct {
                    points: caller.iter().map(|&k| candidate[k]).collect(),
                    weights: vec![1; n],
                    n: n as u32,
                };
                let mut position = vec![0; n];
                for (i, &k) in caller.iter().enumerate() {
                    position[k] = i;
                }
                let mut weights = Vec::new();
                fill_weights_with_partners(&distinct, &mut weights);
                let mut is_moved = vec![false; n];
                indices.iter().for_each(|&s| is_moved[s] = true);
                for k in (0..n).filter(|&k| !is_moved[k]) {
                    let centre = current[k];
                    if indices.iter().any(|&s| candidate[s] == centre) {
                        continue;
                    }
                    let entries: Vec<MovedEntry> = indices
                        .iter()
                        .map(|&s| MovedEntry {
                            index: s,
                            from: key_and_side(centre, current[s]),
                            to: key_and_side(centre, candidate[s]),
                        })
                        .collect();
                    let keys = &orders.keys[k * orders.stride..][..orders.lens[k]];
                    let spans = spans(keys, &entries, &mut rng);
                    let partners = boundary_partners(centre).as_slice().len();
                    let mut out = vec![0u64; n - 1 + partners];
                    let mut cuts = Vec::new();
                    let kept = orders
                        .cut(k, &entries, &is_moved, &position, &spans, &mut out, &mut cuts)
                        .then_some((out, cuts));
                    let fresh = cut_from_keys(&distinct, &weights, position[k], &spans, &mut scratch);
                    let context = format!("seed {seed}, step {step}, centre {k}, spans {spans:?}");
                    match (kept, fresh) {
                        (None, None) => refused += 1,
                        (Some((out, cuts)), Some((fresh_out, fresh_cuts))) => {
                            assert_eq!(cuts.len(), fresh_cuts.len(), "{context}");
                            for (cut, fresh) in cuts.iter().zip(&fresh_cuts) {
                                assert_eq!((cut.kept, cut.left), (fresh.kept, fresh.left), "{context}");
                                let mut a = out[cut.start..cut.start + cut.kept].to_vec();
                                let mut b = fresh_out[fresh.start..fresh.start + fresh.kept].to_vec();
                                a.sort_unstable();
                                b.sort_unstable();
                                assert_eq!(a, b, "{context}");
                                cuts_compared += 1;
                            }
                        }
                        (kept, fresh) => {
                            panic!("{context}: kept orders {:?}, fresh keys {:?}", kept.is_some(), fresh.is_some())
                        }
                    }
                }
                if rng.below(2) == 0 {
                    orders.commit(&current, &candidate, &indices, &is_moved);
                    current = candidate;
                    orders.validate(&current).unwrap_or_else(|e| panic!("seed {seed}, step {step}: {e}"));
                }
            }
        }
        assert!(cuts_compared > 5000 && refused > 20, "enough cuts of both kinds: {cuts_compared}, {refused}");
    }
}
