//! The angular sweep split by centres: partial evaluations over ranges of centres, and their
//! merge, for batch systems and clusters.
//!
//! # Design note
//!
//! *What.* The angular algorithm sweeps a line about every distinct point (a *centre*), and each
//! sweep needs all the points and nothing from the other sweeps. [`partial`] sweeps the centres
//! `range` (indices into the distinct points in lexicographic order, `0..centres(set)`) and
//! returns a [`Partial`]: the largest float value it saw and its contenders, the lines within the
//! contender margin of it. [`merge`] combines partials that cover every centre exactly once and
//! finishes as the single-machine run does: the exact maximum of the contenders, correctly
//! rounded, with the witness chosen by the same intrinsic order.
//!
//! *Why the result is the same bit for bit.* A line a partial drops is below its own largest value
//! minus the margin, so below the overall largest minus the margin: it cannot attain the maximum.
//! The merge keeps every line within the margin of the overall largest value, and the exact
//! maximum and its tie-break depend only on that set of lines, not on how it was split.
//!
//! *Checks.* A partial carries a fingerprint of the set (a hash of every coordinate's bits and of
//! `n`); [`merge`] refuses partials of another set, ranges that overlap or leave a gap, and
//! contenders that do not lie on the set's points.
//!
//! *Complexity.* A partial over `k` centres: `O(k·n log n)` time, `O(n)` memory; a merge: linear in
//! the contenders (usually a handful).

use super::angular::{fill_weights_with_partners, sweep_centres};
use super::{fractions, Best, Contender, Discrepancy, Through};
use crate::error::Error;
use crate::predicates::Point;
use crate::progress::Progress;
use crate::sample_set::{Distinct, SampleSet};
use crate::sampling::rng::hash;
use std::ops::Range;

/// A line kept by a partial evaluation: its two exact points, what they are, its counts, and the
/// larger of its two floating-point values.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PartialLine {
    /// The line's first point.
    pub a: Point,
    /// The line's second point.
    pub b: Point,
    /// What each point is.
    pub kinds: [Through; 2],
    /// Samples strictly left of `a → b`, with multiplicity.
    pub left: u32,
    /// Samples on the line.
    pub on: u32,
    /// The larger of the closed and open values, in floating point.
    pub value: f64,
}

/// The result of sweeping a range of centres.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Partial {
    /// The set's fingerprint ([`fingerprint`]).
    pub fingerprint: u64,
    /// The number of points, with multiplicity.
    pub n: u32,
    /// The number of centres (distinct points).
    pub centres: usize,
    /// The centres swept: `start..end`.
    pub start: usize,
    /// End of the range (exclusive).
    pub end: usize,
    /// The largest floating-point value seen (`None` for an empty range).
    pub largest: Option<f64>,
    /// Candidate lines whose constructed area was not finite (an internal error; always 0).
    pub non_finite: u64,
    /// The lines that may attain the maximum.
    pub lines: Vec<PartialLine>,
}

/// The number of centres of `set`: its distinct points.
pub fn centres(set: &SampleSet) -> usize {
    set.distinct_count()
}

/// A fingerprint of the set as the algorithms see it: its distinct points (exact bits) in
/// lexicographic order, with multiplicities.
pub fn fingerprint(set: &SampleSet) -> u64 {
    let d = Distinct::new(set.points());
    let mut words = vec![d.n as u64];
    for (p, &w) in d.points.iter().zip(&d.weights) {
        words.extend([p.x.to_bits(), p.y.to_bits(), w as u64]);
    }
    hash(0x5e7, &words)
}

/// Sweeps the centres `range` of `set` (on the current rayon pool), reporting each centre's
/// multiplicity to `progress`.
///
/// ```
/// use jaggies::discrepancy::partial::{centres, merge, partial};
/// use jaggies::{progress::Quiet, sampling::{generate, Kind}};
///
/// let set = generate(Kind::Random, 200, 1).unwrap();
/// let m = centres(&set);
/// let parts = [partial(&set, 0..70, &Quiet).unwrap(), partial(&set, 70..m, &Quiet).unwrap()];
/// assert_eq!(merge(&set, &parts).unwrap(), jaggies::discrepancy(&set));
/// ```
pub fn partial(set: &SampleSet, range: Range<usize>, progress: &dyn Progress) -> Result<Partial, Error> {
    let d = Distinct::new(set.points());
    if range.start > range.end || range.end > d.len() {
        return Err(Error::InvalidArgument {
            name: "centres",
            message: format!(
                "{}..{} is not within 0..{}, the set's centres (distinct points)",
                range.start,
                range.end,
                d.len()
            ),
        });
    }
    let fractions = fractions(d.n);
    let mut weights = Vec::new();
    fill_weights_with_partners(&d, &mut weights);
    let best = sweep_centres(&d, &weights, &fractions, range.clone(), progress)?;
    let (largest, non_finite, contenders) = best.into_parts();
    let mut lines: Vec<PartialLine> = contenders
        .into_iter()
        .map(|c| PartialLine { a: c.a, b: c.b, kinds: c.kinds, left: c.left, on: c.on, value: c.value })
        .collect();
    // The contenders come in the order the threads merged them: sorted, a partial is the same
    // file whatever the threads (the merge does not need it, but `diff` and caches do).
    lines.sort_by_key(|l| {
        let bits = |p: Point| (p.x.to_bits(), p.y.to_bits());
        (bits(l.a), bits(l.b), l.kinds.map(|k| k == Through::Boundary), l.left, l.on)
    });
    Ok(Partial {
        fingerprint: fingerprint(set),
        n: d.n,
        centres: d.len(),
        start: range.start,
        end: range.end,
        largest: largest.is_finite().then_some(largest),
        non_finite,
        lines,
    })
}

/// The discrepancy of `set` from partials that cover its centres exactly once: the same result,
/// bit for bit, as [`super::discrepancy`].
pub fn merge(set: &SampleSet, partials: &[Partial]) -> Result<Discrepancy, Error> {
    let invalid = |message: String| Error::InvalidArgument { name: "partials", message };
    let d = Distinct::new(set.points());
    let print = fingerprint(set);
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    for (k, p) in partials.iter().enumerate() {
        if p.fingerprint != print || p.n != d.n || p.centres != d.len() {
            return Err(invalid(format!(
                "partial {} is of another set (fingerprint {:016x}, not {print:016x})",
                k + 1,
                p.fingerprint
            )));
        }
        if p.start > p.end || p.end > d.len() {
            return Err(invalid(format!("partial {}: centres {}..{} outside 0..{}", k + 1, p.start, p.end, d.len())));
        }
        ranges.push((p.start, p.end));
    }
    ranges.sort();
    let mut next = 0;
    for &(start, end) in &ranges {
        if start != next {
            return Err(invalid(if start < next {
                format!("centres {start}..{end} overlap another partial's")
            } else {
                format!("centres {next}..{start} are in no partial")
            }));
        }
        next = end;
    }
    if next != d.len() {
        return Err(invalid(format!("centres {next}..{} are in no partial", d.len())));
    }
    let fractions = fractions(d.n);
    let mut merged = Best::new(&fractions);
    for p in partials {
        // A partial's lines must be lines through the set's points (a fingerprint collision or a
        // forged file would otherwise give a wrong witness).
        for line in &p.lines {
            let on_line = d
                .points
                .iter()
                .filter(|&&q| crate::predicates::orient2d(line.a, line.b, q) == crate::predicates::Sign::Zero)
                .count();
            if on_line == 0 || line.left + line.on > d.n {
                return Err(invalid("a line of a partial passes through none of the set's points".into()));
            }
        }
        let contenders: Vec<Contender> = p
            .lines
            .iter()
            .map(|l| Contender { a: l.a, b: l.b, kinds: l.kinds, left: l.left, on: l.on, value: l.value })
            .collect();
        match p.largest {
            Some(largest) if largest.is_finite() => {
                merged = merged.merge(Best::from_parts(&fractions, largest, p.non_finite, contenders));
            }
            _ if contenders.is_empty() => {}
            _ => return Err(invalid("a partial with lines has no largest value".into())),
        }
    }
    Ok(merged.finish(&d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Quiet;
    use crate::sampling::{generate, Kind};

    #[test]
    fn a_partial_is_the_same_whatever_the_threads() {
        // Past the centre bound's threshold, so that the pilot and the skipping are in play; the
        // grid's many lines within the margin make the order of the contenders matter.
        for (kind, n) in [(Kind::Random, 700), (Kind::Grid, 1024)] {
            let set = generate(kind, n, 5).unwrap();
            let m = centres(&set);
            let run = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
                pool.install(|| partial(&set, m / 4..m, &Quiet).unwrap())
            };
            let one = run(1);
            assert!(one.lines.len() > 1 || kind == Kind::Random, "{kind:?}: {} lines", one.lines.len());
            for threads in [2, 3] {
                assert_eq!(run(threads), one, "{kind:?}, {threads} threads");
            }
        }
    }

    #[test]
    fn every_split_gives_the_single_run_bit_for_bit() {
        for (kind, n) in [(Kind::Random, 300), (Kind::Grid, 256), (Kind::Hammersley, 64), (Kind::Jittered, 5)] {
            let set = generate(kind, n, 3).unwrap();
            let whole = crate::discrepancy(&set);
            let m = centres(&set);
            for parts in [1, 2, 3, 7, m] {
                let bounds: Vec<usize> = (0..=parts).map(|k| k * m / parts).collect();
                let partials: Vec<Partial> =
                    bounds.windows(2).map(|w| partial(&set, w[0]..w[1], &Quiet).unwrap()).collect();
                assert_eq!(merge(&set, &partials).unwrap(), whole, "{kind} n = {n} in {parts} parts");
                // The order of the partials changes nothing.
                let reversed: Vec<Partial> = partials.iter().rev().cloned().collect();
                assert_eq!(merge(&set, &reversed).unwrap(), whole);
            }
        }
    }

    #[test]
    fn bad_partials_are_refused() {
        let set = generate(Kind::Random, 50, 1).unwrap();
        let other = generate(Kind::Random, 50, 2).unwrap();
        let m = centres(&set);
        let a = partial(&set, 0..20, &Quiet).unwrap();
        let b = partial(&set, 20..m, &Quiet).unwrap();
        let message = |r: Result<Discrepancy, Error>| r.unwrap_err().to_string();
        assert!(message(merge(&set, std::slice::from_ref(&a))).contains(&format!("centres 20..{m} are in no partial")));
        assert!(message(merge(&set, &[a.clone(), a.clone(), b.clone()])).contains("overlap"));
        assert!(message(merge(&other, &[a.clone(), b.clone()])).contains("of another set"));
        assert!(partial(&set, 0..m + 1, &Quiet).is_err());
        let mut forged = b.clone();
        if let Some(line) = forged.lines.first_mut() {
            line.a = Point::new(0.123456, 0.654321);
            line.b = Point::new(0.2, 0.9);
            assert!(message(merge(&set, &[a, forged])).contains("passes through none"));
        }
    }
}
