//! A progressive sequence: one ordering of `N` points whose every prefix has a low half-plane
//! discrepancy, measured against a reference value at each size (the atlas).
//!
//! # Design note
//!
//! *What.* A renderer that adds samples to a pixel until it converges uses the first `k` points
//! of one sequence, for whatever `k` it stops at, the way progressive multi-jittered sequences are
//! used. So the quality of a sequence is that of its worst prefix: `max_k D(P_k) / r_k`, where
//! `P_k` is the first `k` points and `r_k` the reference at size `k` (the atlas's best known
//! value). That ratio is what [`Progressive::build`] lowers, and what [`Sequence`] reports.
//!
//! *How.* Chosen by measurement (docs/benchmarks.md, "The progressive sequence"): orderings of
//! the atlas's `N`-point set (greedy forward or backward) keep the last prefix optimal but leave
//! the middle ones near twice their reference, so the sequence is grown instead.
//! 1. *Growth.* Point `k` is the best of [`Progressive::candidates`] uniform points for
//!    `D(P_{k−1} + q)`, then polished by a pattern search (eight directions, the step halving
//!    from half a spacing to `10⁻⁴` of one).
//! 2. *Climb.* [`Progressive::moves`] moves of one point by a Gaussian step (shrinking from a
//!    quarter of a spacing to a twentieth of that), annealed on the worst ratio: a move is kept
//!    when the worst ratio stays below the current one plus a Metropolis allowance (temperature
//!    0.005 of the ratio, falling to zero), and at zero temperature only when it lowers the worst
//!    ratio or keeps it and lowers the sum. The best sequence seen is the result. Only the points of
//!    the worst prefix can lower the worst ratio, so three moves in four take one of them. A move of point `i` changes the prefixes from
//!    `i + 1` on; each is evaluated with an early exit as soon as a line through the moved point
//!    or the prefix's last witness exceeds the ratio allowed (drawn before the evaluation, so most
//!    rejections cost a few centres' sweeps).
//!
//! *Exact.* Floats only decide which moves to keep. Every value reported is a fresh exact
//! evaluation of the points returned, correctly rounded.
//!
//! *Deterministic.* One thread, one seeded stream per stage (`Rng::stream(seed, …)`): the same
//! seed gives the same sequence on every machine.
//!
//! *Complexity.* Growth: `N · (candidates + about 100)` evaluations of up to `N` points; each
//! move up to `N` (mostly early-exited) evaluations. At `N = 64`, 20,000 moves take about 13 s
//! and 100,000 about a minute.

use crate::discrepancy::Evaluator;
use crate::error::Error;
use crate::predicates::Point;
use crate::progress::{Cancelled, Progress};
use crate::sampling::rng::Rng;

/// How to build a progressive sequence.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Progressive {
    /// Uniform candidates tried for each new point.
    pub candidates: usize,
    /// Moves of the climb after the growth.
    pub moves: usize,
    /// The seed of every random choice.
    pub seed: u64,
}

impl Default for Progressive {
    fn default() -> Progressive {
        Progressive { candidates: 32, moves: 20_000, seed: 0 }
    }
}

/// A progressive sequence and the exact discrepancy of each of its prefixes.
#[derive(Clone, Debug, PartialEq)]
pub struct Sequence {
    /// The points, in order.
    pub points: Vec<Point>,
    /// `prefix_values[k − 1]`: the exact half-plane discrepancy of the first `k` points, correctly
    /// rounded.
    pub prefix_values: Vec<f64>,
}

impl Sequence {
    /// `prefix_values[k − 1] / references[k − 1]` for every `k`.
    pub fn ratios(&self, references: &[f64]) -> Vec<f64> {
        self.prefix_values.iter().zip(references).map(|(v, r)| v / r).collect()
    }
}

/// The growth's pattern search stops below this fraction of a spacing.
const SMALLEST_STEP: f64 = 1e-4;

/// The climb's state: the sequence, each prefix's ratio and the witness points of its worst line.
struct Climb<'a> {
    points: Vec<Point>,
    references: &'a [f64],
    ratios: Vec<f64>,
    witnesses: Vec<[Point; 2]>,
}

impl Climb<'_> {
    fn worst(&self) -> f64 {
        self.ratios.iter().copied().fold(0.0, f64::max)
    }

    /// The first size whose prefix has the worst ratio.
    fn worst_prefix(&self) -> usize {
        let worst = self.worst();
        1 + self.ratios.iter().position(|&r| r == worst).expect("a prefix attains the worst")
    }

    fn sum(&self) -> f64 {
        self.ratios.iter().sum()
    }
}

impl Progressive {
    /// A sequence of `references.len()` points (`references[k − 1] > 0` the reference value at
    /// size `k`), reporting one unit per point grown and per move to `progress`.
    ///
    /// Errors: [`Error::InvalidArgument`] for no references, a reference that is not a positive
    /// finite number, or no candidates; [`Error::Cancelled`].
    ///
    /// ```
    /// use jaggies::search::progressive::Progressive;
    /// use jaggies::{discrepancy, Quiet, SampleSet};
    ///
    /// // Four points against the best known values at sizes 1 to 4 (the atlas's).
    /// let references = [0.5, 0.5, 0.33333336496179466, 0.25];
    /// let sequence = Progressive { candidates: 16, moves: 200, seed: 1 }.build(&references, &Quiet).unwrap();
    /// assert_eq!(sequence.points.len(), 4);
    /// let prefix = SampleSet::new(sequence.points[..3].to_vec()).unwrap();
    /// assert_eq!(sequence.prefix_values[2], discrepancy(&prefix).value);
    /// ```
    pub fn build(&self, references: &[f64], progress: &dyn Progress) -> Result<Sequence, Error> {
        let n = references.len();
        if n == 0 {
            return Err(Error::InvalidArgument { name: "references", message: "at least one size".into() });
        }
        if let Some(k) = references.iter().position(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(Error::InvalidArgument {
                name: "references",
                message: format!("the reference at size {} is {}, not a positive number", k + 1, references[k]),
            });
        }
        if self.candidates == 0 {
            return Err(Error::InvalidArgument { name: "candidates", message: "at least one candidate".into() });
        }
        let mut evaluator = Evaluator::new();
        let mut climb = Climb { points: Vec::with_capacity(n), references, ratios: Vec::new(), witnesses: Vec::new() };
        for k in 1..=n {
            let point = self.grow(&climb.points, k, &mut evaluator);
            climb.points.push(point);
            let d = evaluator.evaluate_valid(&climb.points);
            climb.ratios.push(d.value / references[k - 1]);
            climb.witnesses.push(d.witness.through);
            if !progress.advance(1) {
                return Err(Cancelled.into());
            }
        }
        self.climb(&mut climb, &mut evaluator, progress)?;
        let prefix_values = (1..=n).map(|k| evaluator.evaluate_valid(&climb.points[..k]).value).collect();
        Ok(Sequence { points: climb.points, prefix_values })
    }

    /// Point `k` (from 1): the best candidate after `prefix`, polished.
    fn grow(&self, prefix: &[Point], k: usize, evaluator: &mut Evaluator) -> Point {
        let mut rng = Rng::stream(self.seed, &[1, k as u64]);
        let mut trial = prefix.to_vec();
        trial.push(Point::new(0.5, 0.5));
        let mut value_with = |q: Point, trial: &mut Vec<Point>| {
            *trial.last_mut().expect("one point at least") = q;
            evaluator.evaluate_valid(trial).value
        };
        let (mut best, mut best_value) = (Point::new(0.5, 0.5), f64::INFINITY);
        for _ in 0..self.candidates {
            let q = Point::new(rng.unit(), rng.unit());
            let v = value_with(q, &mut trial);
            if v < best_value {
                (best, best_value) = (q, v);
            }
        }
        let spacing = 1.0 / (k as f64).sqrt();
        let mut step = spacing / 2.0;
        const DIAGONAL: f64 = std::f64::consts::FRAC_1_SQRT_2;
        let directions = [
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (DIAGONAL, DIAGONAL),
            (-DIAGONAL, DIAGONAL),
            (DIAGONAL, -DIAGONAL),
            (-DIAGONAL, -DIAGONAL),
        ];
        while step > SMALLEST_STEP * spacing {
            let mut improved = false;
            for (dx, dy) in directions {
                let q = clamped(best.x + dx * step, best.y + dy * step);
                let v = value_with(q, &mut trial);
                if v < best_value {
                    (best, best_value, improved) = (q, v, true);
                }
            }
            if !improved {
                step /= 2.0;
            }
        }
        best
    }

    /// The climb: single-point moves kept when they lower the worst ratio (or keep it and lower the
    /// sum).
    fn climb(&self, climb: &mut Climb, evaluator: &mut Evaluator, progress: &dyn Progress) -> Result<(), Error> {
        let n = climb.points.len();
        let mut rng = Rng::stream(self.seed, &[2]);
        let spacing = 1.0 / (n as f64).sqrt();
        let (mut ratios, mut witnesses) = (climb.ratios.clone(), climb.witnesses.clone());
        let mut best = (climb.worst(), climb.sum(), climb.points.clone());
        for m in 0..self.moves {
            // Only a point of the worst prefix can lower the worst ratio: three moves in four take
            // one of those, the others any point (which may lower the sum).
            let i = if rng.below(4) < 3 {
                rng.below(climb.worst_prefix() as u64) as usize
            } else {
                rng.below(n as u64) as usize
            };
            let left = (1.0 - m as f64 / self.moves as f64).max(0.0);
            let scale = spacing / 4.0 * left.max(0.05);
            // Metropolis on the worst ratio, the threshold drawn first so that an evaluation can
            // stop as soon as a prefix passes it.
            let temperature = TEMPERATURE * left * left;
            let allowed = climb.worst() - temperature * rng.unit().max(f64::MIN_POSITIVE).ln();
            let old = climb.points[i];
            let moved = clamped(old.x + scale * gaussian(&mut rng), old.y + scale * gaussian(&mut rng));
            climb.points[i] = moved;
            ratios.copy_from_slice(&climb.ratios);
            witnesses.copy_from_slice(&climb.witnesses);
            let mut kept = true;
            for k in i + 1..=n {
                let bound = allowed * climb.references[k - 1];
                let first = [moved, climb.witnesses[k - 1][0], climb.witnesses[k - 1][1]];
                match evaluator.evaluate_valid_unless_above(&climb.points[..k], bound, &first) {
                    Some(d) if d.value / climb.references[k - 1] <= allowed => {
                        ratios[k - 1] = d.value / climb.references[k - 1];
                        witnesses[k - 1] = d.witness.through;
                    }
                    _ => {
                        kept = false;
                        break;
                    }
                }
            }
            if kept {
                let new_worst = ratios.iter().copied().fold(0.0, f64::max);
                let new_sum: f64 = ratios.iter().sum();
                let worst = climb.worst();
                kept = new_worst < worst || (new_worst == worst && new_sum < climb.sum()) || temperature > 0.0;
            }
            if kept {
                climb.ratios.copy_from_slice(&ratios);
                climb.witnesses.copy_from_slice(&witnesses);
                let (worst, sum) = (climb.worst(), climb.sum());
                if worst < best.0 || (worst == best.0 && sum < best.1) {
                    best = (worst, sum, climb.points.clone());
                }
            } else {
                climb.points[i] = old;
            }
            if !progress.advance(1) {
                return Err(Cancelled.into());
            }
        }
        // The ratios and witnesses are the last state's; `build` evaluates the result afresh.
        climb.points = best.2;
        Ok(())
    }
}

/// The climb's starting temperature, in units of the worst ratio.
const TEMPERATURE: f64 = 0.005;

/// A point of the pixel, clamped into it (`+ 0.0` turns a `-0.0` into `0.0`).
fn clamped(x: f64, y: f64) -> Point {
    Point::new(x.clamp(0.0, 1.0) + 0.0, y.clamp(0.0, 1.0) + 0.0)
}

/// A standard normal deviate (Box–Muller).
fn gaussian(rng: &mut Rng) -> f64 {
    let u = rng.unit().max(f64::MIN_POSITIVE);
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * rng.unit()).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discrepancy::brute;
    use crate::progress::Quiet;
    use crate::SampleSet;

    fn references(n: usize) -> Vec<f64> {
        // c·k^(−3/4), roughly the atlas's law: any positive references will do for these tests.
        (1..=n).map(|k| 0.75 * (k as f64).powf(-0.75)).collect()
    }

    #[test]
    fn every_prefix_value_is_the_brute_forces_and_the_climb_never_raises_the_worst_ratio() {
        let refs = references(12);
        let grown = Progressive { candidates: 8, moves: 0, seed: 4 }.build(&refs, &Quiet).unwrap();
        let climbed = Progressive { candidates: 8, moves: 300, seed: 4 }.build(&refs, &Quiet).unwrap();
        for s in [&grown, &climbed] {
            assert_eq!(s.points.len(), 12);
            for k in 1..=12 {
                let prefix = SampleSet::new(s.points[..k].to_vec()).unwrap();
                assert_eq!(s.prefix_values[k - 1], brute::discrepancy(&prefix).value, "prefix {k}");
            }
        }
        let worst = |s: &Sequence| s.ratios(&refs).into_iter().fold(0.0, f64::max);
        assert!(worst(&climbed) <= worst(&grown), "{} > {}", worst(&climbed), worst(&grown));
    }

    #[test]
    fn the_same_seed_gives_the_same_sequence_and_another_seed_another() {
        let refs = references(9);
        let build = |seed| Progressive { candidates: 6, moves: 100, seed }.build(&refs, &Quiet).unwrap();
        assert_eq!(build(7), build(7));
        assert_ne!(build(7).points, build(8).points);
    }

    #[test]
    fn bad_arguments_and_cancellation_are_errors() {
        let p = Progressive::default();
        let message = |r: Result<Sequence, Error>| r.unwrap_err().to_string();
        assert_eq!(message(p.build(&[], &Quiet)), "references: at least one size");
        assert!(message(p.build(&[0.5, f64::NAN], &Quiet)).contains("at size 2 is NaN"));
        let none = Progressive { candidates: 0, ..Progressive::default() };
        assert_eq!(message(none.build(&[0.5], &Quiet)), "candidates: at least one candidate");
        let calls = std::sync::atomic::AtomicU32::new(0);
        let stop = |_units: u64| calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed) < 5;
        assert!(matches!(p.build(&references(20), &stop), Err(Error::Cancelled)));
    }
}
