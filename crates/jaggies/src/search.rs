//! Choosing patterns by their exact discrepancy: best of `K` candidates, and an optimiser.
//!
//! # Design note
//!
//! *Best of K* ([`best_of`]). The seed's plan: draw `K` sets of a kind, measure each exactly, keep
//! the best. Candidate `k` is generated from `hash(seed, k)`, so it does not depend on which thread
//! makes it; candidates are evaluated in parallel, one [`Evaluator`] per thread, and the minimum is
//! taken with ties to the lowest `k`. The same seed gives the same result whatever the threads.
//!
//! *The optimiser* ([`optimize`]). Simulated annealing on the exact discrepancy, with moves aimed at
//! the witness: the discrepancy is the gap of one worst half-plane `h`, and it shrinks only if that
//! gap does, so most moves take a sample point on `h`'s boundary line (a point that defines the
//! witness) or near it, and push it across the line the way that closes the gap: out of `h` when `h`
//! holds too many points for its area, into `h` when too few. The other moves jitter a random point.
//! A move is kept if it does not increase the discrepancy by more than the temperature allows
//! (Metropolis), and the temperature and step shrink geometrically. Several chains run from the same
//! start with their own seeds (a fixed number, split from the seed, so again independent of the
//! threads), each restarting from its best set when it stalls; the best set over all chains wins.
//! Every evaluation is exact, and the budget counts them all.
//!
//! *Complexity.* `O(E · n² log n)` for `E` evaluations: a search is the discrepancy's inner loop.

use crate::discrepancy::{Discrepancy, Evaluator, Side};
use crate::predicates::{orient2d, Point, Sign};
use crate::sampling::rng::{hash, Rng};
use crate::sampling::{generate, Kind};
use rayon::prelude::*;

/// A chosen set with its exact discrepancy.
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    pub points: Vec<Point>,
    pub discrepancy: Discrepancy,
    /// Exact evaluations spent.
    pub evaluations: usize,
}

/// The seed of candidate `k` of a search with `seed`.
pub fn candidate_seed(seed: u64, k: usize) -> u64 {
    hash(seed, &[k as u64])
}

/// The best of `candidates` sets of `kind`, by exact discrepancy. `progress` is told of each
/// evaluation (from any thread).
pub fn best_of(kind: Kind, n: usize, candidates: usize, seed: u64, progress: &(dyn Fn(usize) + Sync)) -> Found {
    assert!(candidates >= 1 && n >= 1);
    let (value, k) = (0..candidates)
        .into_par_iter()
        .map_init(Evaluator::new, |evaluator, k| {
            let points = generate(kind, n, candidate_seed(seed, k));
            let value = evaluator.evaluate_points(&points).value;
            progress(1);
            (value, k)
        })
        .reduce(|| (f64::INFINITY, usize::MAX), |a, b| if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) { b } else { a });
    let points = generate(kind, n, candidate_seed(seed, k));
    let discrepancy = Evaluator::new().evaluate_points(&points);
    debug_assert_eq!(discrepancy.value, value);
    Found { points, discrepancy, evaluations: candidates }
}

/// Independent annealing chains of [`optimize`].
pub const CHAINS: usize = 4;

/// Improves `start` by simulated annealing on the exact discrepancy (see the note), spending
/// `evaluations` exact evaluations in all. `start` must be a valid sample set (points of `[0, 1]²`);
/// the points stay in the pixel.
pub fn optimize(start: &[Point], evaluations: usize, seed: u64, progress: &(dyn Fn(usize) + Sync)) -> Found {
    assert!(!start.is_empty());
    let chains = CHAINS.min(evaluations.max(1));
    let budgets: Vec<usize> =
        (0..chains).map(|c| evaluations / chains + usize::from(c < evaluations % chains)).collect();
    let results: Vec<Found> = (0..chains)
        .into_par_iter()
        .map(|c| anneal(start, budgets[c], hash(seed, &[0x0a11ea1, c as u64]), progress))
        .collect();
    let spent = results.iter().map(|f| f.evaluations).sum();
    let mut best = results
        .into_iter()
        .reduce(|a, b| if b.discrepancy.value < a.discrepancy.value { b } else { a })
        .expect("at least one chain");
    best.evaluations = spent;
    best
}

/// Indices of the sample points on the witness's line, and the direction (unit normal) that moves a
/// point so as to close the witness's gap; `None` for the direction when the line's two points are
/// too close for a normal to be constructed (then moves jitter instead).
fn witness_moves(points: &[Point], d: &Discrepancy) -> (Vec<usize>, Option<(f64, f64)>) {
    let w = &d.witness;
    let (a, b) = (w.through[0], w.through[1]);
    let on_line: Vec<usize> = (0..points.len()).filter(|&i| orient2d(a, b, points[i]) == Sign::Zero).collect();
    // Left normal of a → b (a construction, only used to move points). `hypot` neither underflows
    // nor overflows: points 1e-160 apart have a length of 1e-160, not 0.
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let length = dx.hypot(dy);
    let left = (-dy / length, dx / length);
    if !(left.0.is_finite() && left.1.is_finite()) || length == 0.0 {
        return (on_line, None);
    }
    // Too many points in h (count/n > area): move them out of h; too few: move them in.
    let excess = w.count as f64 / d.n as f64 > w.area;
    let into_h = match w.side {
        Side::Left => left,
        Side::Right => (-left.0, -left.1),
    };
    let direction = if excess { (-into_h.0, -into_h.1) } else { into_h };
    (on_line, Some(direction))
}

/// Reflects a coordinate into the pixel `[0, 1]` (a sample set's domain).
fn reflect(v: f64) -> f64 {
    let mut v = v;
    if v < 0.0 {
        v = -v;
    }
    if v > 1.0 {
        v = 2.0 - v;
    }
    v.clamp(0.0, 1.0) + 0.0
}

fn anneal(start: &[Point], budget: usize, seed: u64, progress: &(dyn Fn(usize) + Sync)) -> Found {
    let mut rng = Rng::new(seed);
    let mut evaluator = Evaluator::new();
    let n = start.len();
    let mut current = start.to_vec();
    let mut current_d = evaluator.evaluate_points(&current);
    let mut spent = 1;
    progress(1);
    let mut best = (current.clone(), current_d);
    // Steps and temperatures in units of the grid spacing and of the discrepancy scale.
    let spacing = 1.0 / (n as f64).sqrt();
    let (step_start, step_end) = (0.5 * spacing, 0.002 * spacing);
    let (temperature_start, temperature_end) = (0.02 / (n as f64).sqrt(), 1e-6);
    let mut since_improvement = 0;
    let mut candidate = current.clone();
    while spent < budget {
        let t = spent as f64 / budget as f64;
        let step = step_start * (step_end / step_start).powf(t);
        let temperature = temperature_start * (temperature_end / temperature_start).powf(t);
        candidate.clone_from(&current);
        let (on_line, direction) = witness_moves(&current, &current_d);
        if let (false, Some(direction), true) = (on_line.is_empty(), direction, rng.unit() < 0.7) {
            // Push a point of the witness line across it, with some sideways jitter.
            let i = on_line[rng.below(on_line.len() as u64) as usize];
            let along = step * (0.25 + rng.unit());
            let sideways = step * (rng.unit() - 0.5);
            let p = candidate[i];
            candidate[i] = Point::new(
                reflect(p.x + direction.0 * along - direction.1 * sideways),
                reflect(p.y + direction.1 * along + direction.0 * sideways),
            );
        } else {
            let i = rng.below(n as u64) as usize;
            let p = candidate[i];
            candidate[i] = Point::new(
                reflect(p.x + step * (2.0 * rng.unit() - 1.0)),
                reflect(p.y + step * (2.0 * rng.unit() - 1.0)),
            );
        }
        let d = evaluator.evaluate_points(&candidate);
        spent += 1;
        progress(1);
        let delta = d.value - current_d.value;
        if delta <= 0.0 || rng.unit() < (-delta / temperature).exp() {
            std::mem::swap(&mut current, &mut candidate);
            current_d = d;
        }
        if current_d.value < best.1.value {
            best = (current.clone(), current_d);
            since_improvement = 0;
        } else {
            since_improvement += 1;
            if since_improvement > 2000 {
                // Stalled: go back to the best set.
                current.clone_from(&best.0);
                current_d = best.1;
                since_improvement = 0;
            }
        }
    }
    Found { points: best.0, discrepancy: best.1, evaluations: spent }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discrepancy::brute;
    use crate::SampleSet;

    #[test]
    fn best_of_is_the_minimum_over_the_candidates_and_independent_of_threads() {
        let quiet = |_: usize| {};
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let a = one.install(|| best_of(Kind::Jittered, 9, 40, 5, &quiet));
        let b = two.install(|| best_of(Kind::Jittered, 9, 40, 5, &quiet));
        assert_eq!(a, b);
        // Against an independent evaluation of every candidate by the brute-force oracle.
        let values: Vec<f64> = (0..40)
            .map(|k| {
                brute::discrepancy(&SampleSet::new(generate(Kind::Jittered, 9, candidate_seed(5, k))).unwrap()).value
            })
            .collect();
        let min = values.iter().cloned().fold(f64::INFINITY, f64::min);
        assert_eq!(a.discrepancy.value, min);
    }

    #[test]
    fn optimize_keeps_points_finite_when_the_witness_points_nearly_coincide() {
        // Moved points to NaN (the witness line's normal had length 0 for points 1e-170 apart) and
        // then panicked on an index out of bounds. Points on x = 1 and y = 1 are valid starts.
        let quiet = |_: usize| {};
        let start = vec![
            Point::new(1e-170, 1e-170),
            Point::new(2e-170, 3e-170),
            Point::new(1.0, 0.5),
            Point::new(0.5, 1.0),
            Point::new(1.0, 1.0),
        ];
        let found = optimize(&start, 300, 1, &quiet);
        let set = SampleSet::new(found.points.clone()).expect("a valid sample set");
        assert_eq!(brute::discrepancy(&set), found.discrepancy);
    }

    #[test]
    fn moves_aimed_at_a_witness_through_nearly_coincident_points_are_finite_or_none() {
        // (dx² + dy²).sqrt() underflowed to 0 for points 1e-170 apart, and the direction was NaN.
        let points = [Point::new(1e-170, 1e-170), Point::new(2e-170, 3e-170)];
        let d = brute::discrepancy(&SampleSet::new(points.to_vec()).unwrap());
        let mut crafted = d;
        crafted.witness.through = points;
        let (on_line, direction) = witness_moves(&points, &crafted);
        assert_eq!(on_line, vec![0, 1]);
        let (x, y) = direction.expect("hypot keeps the length of 2.2e-170");
        assert!(x.is_finite() && y.is_finite() && ((x * x + y * y) - 1.0).abs() < 1e-12);
        let tiny = [Point::new(0.3, 0.3), Point::new(0.3, 0.3 + 5e-324)];
        crafted.witness.through = [Point::new(0.0, 0.0), Point::new(5e-324, 5e-324)];
        let (_, direction) = witness_moves(&tiny, &crafted);
        assert!(direction.is_none_or(|(x, y)| x.is_finite() && y.is_finite()));
    }

    #[test]
    fn optimize_never_returns_worse_than_its_start_and_is_independent_of_threads() {
        let quiet = |_: usize| {};
        let start = generate(Kind::Random, 12, 3);
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let a = one.install(|| optimize(&start, 400, 7, &quiet));
        let b = two.install(|| optimize(&start, 400, 7, &quiet));
        assert_eq!(a, b);
        assert_eq!(a.evaluations, 400);
        let start_value = brute::discrepancy(&SampleSet::new(start).unwrap()).value;
        let checked = brute::discrepancy(&SampleSet::new(a.points.clone()).unwrap());
        assert_eq!(checked, a.discrepancy, "the reported result is the brute force's, bit for bit");
        assert!(checked.value <= start_value);
    }
}
