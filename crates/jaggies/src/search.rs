//! Choosing patterns by their exact discrepancy: best of `K` candidates, and an optimiser.
//!
//! # Design note
//!
//! *Best of K* ([`BestOf`]). The course material's plan: draw `K` sets of a kind, measure each exactly, keep
//! the best. Candidate `k` is generated from `hash(seed, k)`, so it does not depend on which thread
//! makes it; candidates are evaluated in parallel, one [`Evaluator`] per thread, and the minimum is
//! taken with ties to the lowest `k`. The same seed gives the same result whatever the threads.
//!
//! *The optimiser* ([`Optimize`]). Simulated annealing on the exact discrepancy, with moves aimed at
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
//! *Other measures* ([`Measure`]). Both take the measure to minimise. Best-of-K ranks the
//! candidates by it. The optimiser anneals the exact ones (`halfplane`, and `star`, whose moves
//! push the points on the witness box's far edges across them) and descends the smooth ones
//! (`random-edge`, `l2-star`, `cd`, `wd`, `md`) along their gradients: Adam steps on the points,
//! projected back into the pixel, with a step that shrinks geometrically; one gradient is one
//! evaluation of the budget, and the best set seen wins. The seed of a descent only jitters the
//! start by `1e-9` of the spacing, so that coincident points can separate.
//!
//! *Progress and cancellation.* Both report one unit per exact evaluation and stop within one
//! evaluation (per thread) when their progress asks.
//!
//! *Complexity.* `O(E · n² log n)` for `E` evaluations: a search is the discrepancy's inner loop.

use crate::discrepancy::{Discrepancy, Evaluator};
use crate::error::Error;
use crate::measures::{Measure, Measured};
use crate::predicates::{orient2d, Point, Sign};
use crate::progress::Progress;
use crate::sample_set::SampleSet;
use crate::sampling::rng::{hash, Rng};
use crate::sampling::{check_points, generate_points, Kind};
use rayon::prelude::*;

/// A chosen set with its exact discrepancy.
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    /// The set.
    pub points: Vec<Point>,
    /// Its exact half-plane discrepancy (a fresh evaluation of exactly these points), whatever the
    /// measure searched on.
    pub discrepancy: Discrepancy,
    /// The measure searched on, of these points (for `halfplane`, the same as `discrepancy`).
    pub measured: Measured,
    /// Evaluations spent.
    pub evaluations: usize,
}

impl Found {
    /// The set's results, measured afresh.
    fn of(points: Vec<Point>, measure: Measure, evaluations: usize) -> Found {
        let discrepancy = Evaluator::new().evaluate_valid(&points);
        let measured = match measure {
            Measure::HalfPlane => Measured::HalfPlane(discrepancy),
            m => crate::measures::of_valid_points(&points, m),
        };
        Found { points, discrepancy, measured, evaluations }
    }

    /// The value of the measure searched on.
    pub fn value(&self) -> f64 {
        self.measured.value()
    }
}

/// Scores candidate sets by a measure, keeping the evaluator's buffers for the half-plane.
enum Scorer {
    HalfPlane(Box<Evaluator>),
    Other(Measure),
}

impl Scorer {
    fn new(measure: Measure) -> Scorer {
        match measure {
            Measure::HalfPlane => Scorer::HalfPlane(Box::new(Evaluator::new())),
            m => Scorer::Other(m),
        }
    }

    fn score(&mut self, points: &[Point]) -> f64 {
        match self {
            Scorer::HalfPlane(e) => e.evaluate_valid(points).value,
            Scorer::Other(m) => crate::measures::of_valid_points(points, *m).value(),
        }
    }
}

/// The best of `candidates` sets of `kind` with `n` points, by exact discrepancy.
///
/// ```
/// use jaggies::sampling::Kind;
/// use jaggies::{progress::Quiet, search::BestOf};
///
/// let found = BestOf { kind: Kind::Jittered, n: 16, candidates: 200, seed: 1, threads: None, measure: Default::default() }
///     .run(&Quiet)
///     .unwrap();
/// let typical = jaggies::discrepancy(&jaggies::sampling::generate(Kind::Jittered, 16, 0).unwrap());
/// assert!(found.discrepancy.value < typical.value);
/// assert_eq!(found.evaluations, 200);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BestOf {
    /// The pattern to draw candidates from.
    pub kind: Kind,
    /// Points per set.
    pub n: usize,
    /// Candidate sets, each evaluated exactly (at least 1).
    pub candidates: usize,
    /// Seed of the candidates (candidate `k` is drawn with [`candidate_seed`]).
    pub seed: u64,
    /// Threads: `None` for the current pool. The result never depends on it.
    pub threads: Option<usize>,
    /// The measure the candidates are ranked by.
    pub measure: Measure,
}

impl BestOf {
    /// Draws and evaluates the candidates, reporting each to `progress`.
    pub fn run(&self, progress: &dyn Progress) -> Result<Found, Error> {
        let best = self.best_in(0..self.candidates, progress)?;
        let found = self.candidate(best.k)?;
        debug_assert_eq!(found.value(), best.value);
        Ok(found)
    }

    /// The best of candidates `range` (a part of `0..candidates`): its index and value, ties to the
    /// smallest index. The best of the parts' bests (by value, then index) is the best of all, so
    /// a search split over machines ends as one run does ([`BestOf::candidate`]).
    ///
    /// ```
    /// use jaggies::sampling::Kind;
    /// use jaggies::{progress::Quiet, search::BestOf};
    ///
    /// let search = BestOf { kind: Kind::Jittered, n: 9, candidates: 60, seed: 4, threads: None, measure: Default::default() };
    /// let parts = [0..17, 17..40, 40..60].map(|r| search.best_in(r, &Quiet).unwrap());
    /// let best = parts.iter().min_by(|a, b| a.value.total_cmp(&b.value).then(a.k.cmp(&b.k))).unwrap();
    /// assert_eq!(search.candidate(best.k).unwrap(), search.run(&Quiet).unwrap());
    /// ```
    pub fn best_in(&self, range: std::ops::Range<usize>, progress: &dyn Progress) -> Result<Candidate, Error> {
        check_points(self.n)?;
        if self.candidates == 0 {
            return Err(Error::InvalidArgument { name: "candidates", message: "at least one candidate".into() });
        }
        if range.is_empty() || range.end > self.candidates {
            return Err(Error::InvalidArgument {
                name: "range",
                message: format!(
                    "{}..{}: a non-empty part of the {} candidates",
                    range.start, range.end, self.candidates
                ),
            });
        }
        let (kind, n, seed, measure) = (self.kind, self.n, self.seed, self.measure);
        let best = crate::parallel::with_threads(self.threads, || {
            range
                .into_par_iter()
                .map_init(
                    || (Scorer::new(measure), Vec::new()),
                    |(scorer, points), k| {
                        if !progress.advance(1) {
                            return Err(Error::Cancelled);
                        }
                        points.clear();
                        points.extend(generate_points(kind, n, candidate_seed(seed, k)));
                        Ok((scorer.score(points), k))
                    },
                )
                .try_reduce(
                    || (f64::INFINITY, usize::MAX),
                    |a, b| Ok(if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) { b } else { a }),
                )
        })??;
        Ok(Candidate { k: best.1, value: best.0 })
    }

    /// Candidate `k`'s set with its results, measured afresh, as the search's result (its
    /// `evaluations` are the search's `candidates`).
    pub fn candidate(&self, k: usize) -> Result<Found, Error> {
        check_points(self.n)?;
        if k >= self.candidates {
            return Err(Error::InvalidArgument {
                name: "k",
                message: format!("candidate {k} of a search of {} candidates", self.candidates),
            });
        }
        Ok(Found::of(generate_points(self.kind, self.n, candidate_seed(self.seed, k)), self.measure, self.candidates))
    }
}

/// A candidate of a [`BestOf`] search: its index and its value under the search's measure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Its index, `0..candidates`.
    pub k: usize,
    /// Its value.
    pub value: f64,
}

/// The seed of candidate `k` of a search with `seed`.
pub fn candidate_seed(seed: u64, k: usize) -> u64 {
    hash(seed, &[k as u64])
}

/// Independent annealing chains of [`Optimize`].
pub const CHAINS: usize = 4;

/// Improves a set by simulated annealing on its exact discrepancy (see the design note), spending
/// `evaluations` exact evaluations in all; the points stay in the pixel.
///
/// ```
/// use jaggies::sampling::{generate, Kind};
/// use jaggies::{progress::Quiet, search::Optimize};
///
/// let start = generate(Kind::Random, 12, 3).unwrap();
/// let found = Optimize { evaluations: 400, seed: 7, threads: None, measure: Default::default() }.run(&start, &Quiet).unwrap();
/// assert!(found.discrepancy.value < jaggies::discrepancy(&start).value);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Optimize {
    /// Exact evaluations to spend (at least 1).
    pub evaluations: usize,
    /// Seed of the chains' random moves.
    pub seed: u64,
    /// Threads: `None` for the current pool. The result never depends on it.
    pub threads: Option<usize>,
    /// The measure to minimise.
    pub measure: Measure,
}

impl Optimize {
    /// Optimises from `start`, reporting each evaluation to `progress`: its [`Optimize::chains`]
    /// run in parallel, then [`Optimize::best_of_chains`].
    pub fn run(&self, start: &SampleSet, progress: &dyn Progress) -> Result<Found, Error> {
        self.check()?;
        let chains: Vec<Chain> = crate::parallel::with_threads(self.threads, || {
            (0..self.chains()).into_par_iter().map(|c| self.chain_of(start, c, progress)).collect::<Result<_, _>>()
        })??;
        self.best_of_chains(chains)
    }

    /// The independent chains of a run: a run can be split by chains over machines (one chain
    /// per task), each run by [`Optimize::chain`], and [`Optimize::best_of_chains`] gives the
    /// result of [`Optimize::run`] bit for bit. [`CHAINS`] annealing chains (fewer when there are
    /// fewer evaluations), or one descent for the smooth measures.
    ///
    /// ```
    /// use jaggies::sampling::{generate, Kind};
    /// use jaggies::{progress::Quiet, search::Optimize};
    ///
    /// let start = generate(Kind::Random, 12, 3).unwrap();
    /// let optimize = Optimize { evaluations: 400, seed: 7, threads: None, measure: Default::default() };
    /// let chains = (0..optimize.chains()).map(|c| optimize.chain(&start, c, &Quiet).unwrap()).collect();
    /// assert_eq!(optimize.best_of_chains(chains).unwrap(), optimize.run(&start, &Quiet).unwrap());
    /// ```
    pub fn chains(&self) -> usize {
        if self.measure.is_smooth() {
            1
        } else {
            CHAINS.min(self.evaluations)
        }
    }

    /// Chain `c` of [`Optimize::chains`] alone, on the current thread, reporting its evaluations
    /// to `progress`.
    pub fn chain(&self, start: &SampleSet, c: usize, progress: &dyn Progress) -> Result<Chain, Error> {
        self.check()?;
        if c >= self.chains() {
            return Err(Error::InvalidArgument {
                name: "chain",
                message: format!("{c} is not one of the run's chains, 0..{}", self.chains()),
            });
        }
        self.chain_of(start, c, progress)
    }

    /// The result of a run from all its chains, in order (the first of the best on a tie): what
    /// [`Optimize::run`] returns.
    pub fn best_of_chains(&self, chains: Vec<Chain>) -> Result<Found, Error> {
        self.check()?;
        if chains.len() != self.chains() {
            return Err(Error::InvalidArgument {
                name: "chains",
                message: format!("{} chains given, the run has {}", chains.len(), self.chains()),
            });
        }
        let spent = chains.iter().map(|c| c.evaluations).sum();
        let best = chains.into_iter().reduce(|a, b| if b.value < a.value { b } else { a }).expect("at least one chain");
        Ok(Found::of(best.points, self.measure, spent))
    }

    fn check(&self) -> Result<(), Error> {
        if self.evaluations == 0 {
            return Err(Error::InvalidArgument { name: "evaluations", message: "at least one evaluation".into() });
        }
        Ok(())
    }

    fn chain_of(&self, start: &SampleSet, c: usize, progress: &dyn Progress) -> Result<Chain, Error> {
        let (evaluations, seed, measure, chains) = (self.evaluations, self.seed, self.measure, self.chains());
        if measure.is_smooth() {
            let found = descend(start.points(), evaluations, seed, measure, progress)?;
            let value = found.value();
            return Ok(Chain { points: found.points, value, evaluations: found.evaluations });
        }
        let budget = evaluations / chains + usize::from(c < evaluations % chains);
        let (points, value, spent) =
            anneal(start.points(), budget, hash(seed, &[0x0a11ea1, c as u64]), measure, progress)?;
        Ok(Chain { points, value, evaluations: spent })
    }
}

/// One chain of an [`Optimize`] run: its best set, that set's value on the measure and the
/// evaluations it spent.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The chain's best set.
    pub points: Vec<Point>,
    /// Its value on the run's measure.
    pub value: f64,
    /// Evaluations spent.
    pub evaluations: usize,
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
    // The witness is the half-plane left of its directed line.
    let direction = if excess { (-left.0, -left.1) } else { left };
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

/// Where the aimed moves of an annealing step may go: points and the direction that closes the
/// witness's gap.
type Moves = Vec<(usize, (f64, f64))>;

/// The value of a set under an exact measure, and its aimed moves.
fn value_and_moves(points: &[Point], measure: Measure, evaluator: &mut Evaluator) -> (f64, Moves) {
    match measure {
        Measure::Star => {
            let s = crate::measures::star::star(points, &crate::progress::Quiet).expect("Quiet never cancels");
            (s.value, star_moves(points, &s))
        }
        _ => {
            let d = evaluator.evaluate_valid(points);
            let (on_line, direction) = witness_moves(points, &d);
            let moves = match direction {
                Some(direction) => on_line.into_iter().map(|i| (i, direction)).collect(),
                None => Vec::new(),
            };
            (d.value, moves)
        }
    }
}

/// The points on the star witness box's far edges, pushed out of a closed box (too many points) or
/// into an open one (too few).
fn star_moves(points: &[Point], s: &crate::measures::StarDiscrepancy) -> Moves {
    let w = &s.witness;
    let (cx, cy) = (w.corner.x, w.corner.y);
    let sign = if w.closed { 1.0 } else { -1.0 };
    let mut moves = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let on_x = p.x == cx && if w.closed { p.y <= cy } else { p.y < cy };
        let on_y = p.y == cy && if w.closed { p.x <= cx } else { p.x < cx };
        match (on_x, on_y) {
            (true, true) => {
                moves.push((i, (sign * std::f64::consts::FRAC_1_SQRT_2, sign * std::f64::consts::FRAC_1_SQRT_2)))
            }
            (true, false) => moves.push((i, (sign, 0.0))),
            (false, true) => moves.push((i, (0.0, sign))),
            (false, false) => {}
        }
    }
    moves
}

/// One annealing chain on an exact measure: the best set, its value and the evaluations spent.
fn anneal(
    start: &[Point],
    budget: usize,
    seed: u64,
    measure: Measure,
    progress: &dyn Progress,
) -> Result<(Vec<Point>, f64, usize), Error> {
    let mut rng = Rng::new(seed);
    let mut evaluator = Evaluator::new();
    let n = start.len();
    let mut current = start.to_vec();
    let (mut current_value, mut current_moves) = value_and_moves(&current, measure, &mut evaluator);
    let mut spent = 1;
    if !progress.advance(1) {
        return Err(Error::Cancelled);
    }
    let mut best = (current.clone(), current_value);
    // Steps and temperatures in units of the grid spacing and of the discrepancy scale.
    let spacing = 1.0 / (n as f64).sqrt();
    let (step_start, step_end) = (0.5 * spacing, 0.002 * spacing);
    // The star discrepancy's landscape has many near-maximal boxes: it needs ten times the
    // half-plane's temperatures to leave a local minimum (measured: 0.0750 against 0.0780 at
    // n = 16 with 2,000,000 evaluations).
    let scale = if measure == Measure::Star { 10.0 } else { 1.0 };
    let (temperature_start, temperature_end) = (scale * 0.02 / (n as f64).sqrt(), scale * 1e-6);
    let mut since_improvement = 0;
    let mut candidate = current.clone();
    while spent < budget {
        let t = spent as f64 / budget as f64;
        let step = step_start * (step_end / step_start).powf(t);
        let temperature = temperature_start * (temperature_end / temperature_start).powf(t);
        candidate.clone_from(&current);
        if let (false, true) = (current_moves.is_empty(), rng.unit() < 0.7) {
            // Push a point of the witness across its boundary, with some sideways jitter.
            let (i, direction) = current_moves[rng.below(current_moves.len() as u64) as usize];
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
        let (value, moves) = value_and_moves(&candidate, measure, &mut evaluator);
        spent += 1;
        if !progress.advance(1) {
            return Err(Error::Cancelled);
        }
        let delta = value - current_value;
        if delta <= 0.0 || rng.unit() < (-delta / temperature).exp() {
            std::mem::swap(&mut current, &mut candidate);
            current_value = value;
            current_moves = moves;
        }
        if current_value < best.1 {
            best = (current.clone(), current_value);
            since_improvement = 0;
        } else {
            since_improvement += 1;
            if since_improvement > 2000 {
                // Stalled: go back to the best set.
                current.clone_from(&best.0);
                (current_value, current_moves) = value_and_moves(&current, measure, &mut evaluator);
                since_improvement = 0;
            }
        }
    }
    Ok((best.0, best.1, spent))
}

/// Projected Adam on a smooth measure (see the design note): `budget` gradients.
fn descend(
    start: &[Point],
    budget: usize,
    seed: u64,
    measure: Measure,
    progress: &dyn Progress,
) -> Result<Found, Error> {
    let n = start.len();
    let spacing = 1.0 / (n as f64).sqrt();
    let mut rng = Rng::new(hash(seed, &[0xad4a]));
    let jitter = 1e-9 * spacing;
    let mut xs: Vec<f64> = start.iter().map(|p| reflect(p.x + jitter * (2.0 * rng.unit() - 1.0))).collect();
    let mut ys: Vec<f64> = start.iter().map(|p| reflect(p.y + jitter * (2.0 * rng.unit() - 1.0))).collect();
    let (beta1, beta2, epsilon) = (0.9f64, 0.999f64, 1e-12);
    let (rate_start, rate_end) = (0.02 * spacing, 0.0002 * spacing);
    let mut m = vec![[0.0f64; 2]; n];
    let mut v = vec![[0.0f64; 2]; n];
    let mut best: (Vec<f64>, Vec<f64>, f64) = (xs.clone(), ys.clone(), f64::INFINITY);
    for step in 0..budget {
        let (value, gradient) = crate::measures::gradient_of_columns(&xs, &ys, measure, progress)?;
        if !progress.advance(1) {
            return Err(Error::Cancelled);
        }
        if value < best.2 {
            best = (xs.clone(), ys.clone(), value);
        }
        if step + 1 == budget {
            break;
        }
        let t = step as f64 / budget as f64;
        let rate = rate_start * (rate_end / rate_start).powf(t);
        let (c1, c2) = (1.0 - beta1.powi(step as i32 + 1), 1.0 - beta2.powi(step as i32 + 1));
        for i in 0..n {
            for axis in 0..2 {
                let g = gradient[i][axis];
                m[i][axis] = beta1 * m[i][axis] + (1.0 - beta1) * g;
                v[i][axis] = beta2 * v[i][axis] + (1.0 - beta2) * g * g;
                let update = rate * (m[i][axis] / c1) / ((v[i][axis] / c2).sqrt() + epsilon);
                let coordinate = if axis == 0 { &mut xs[i] } else { &mut ys[i] };
                *coordinate = (*coordinate - update).clamp(0.0, 1.0) + 0.0;
            }
        }
    }
    let points = best.0.iter().zip(&best.1).map(|(&x, &y)| Point::new(x, y)).collect();
    Ok(Found::of(points, measure, budget))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discrepancy::brute;
    use crate::progress::Quiet;
    use crate::sampling::generate;

    #[test]
    fn best_of_is_the_minimum_over_the_candidates_and_independent_of_threads() {
        let search = |threads| BestOf {
            kind: Kind::Jittered,
            n: 9,
            candidates: 40,
            seed: 5,
            threads: Some(threads),
            measure: Measure::HalfPlane,
        };
        let a = search(1).run(&Quiet).unwrap();
        assert_eq!(a, search(2).run(&Quiet).unwrap());
        assert_eq!(a, search(3).run(&Quiet).unwrap());
        // Against an independent evaluation of every candidate by the brute-force oracle.
        let min = (0..40)
            .map(|k| brute::discrepancy(&generate(Kind::Jittered, 9, candidate_seed(5, k)).unwrap()).value)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(a.discrepancy.value, min);
        assert_eq!(brute::discrepancy(&SampleSet::new(a.points.clone()).unwrap()), a.discrepancy);
    }

    #[test]
    fn bad_arguments_and_cancellation_are_errors() {
        let search =
            BestOf { kind: Kind::Grid, n: 16, candidates: 0, seed: 0, threads: None, measure: Measure::HalfPlane };
        assert!(matches!(search.run(&Quiet), Err(Error::InvalidArgument { name: "candidates", .. })));
        assert!(matches!(
            BestOf { n: 0, candidates: 1, ..search }.run(&Quiet),
            Err(Error::InvalidArgument { name: "n", .. })
        ));
        let stop = |_: u64| false;
        assert_eq!(BestOf { candidates: 100, ..search }.run(&stop), Err(Error::Cancelled));
        let start = generate(Kind::Random, 8, 0).unwrap();
        assert_eq!(
            Optimize { evaluations: 100, seed: 0, threads: None, measure: Measure::HalfPlane }.run(&start, &stop),
            Err(Error::Cancelled)
        );
        assert!(Optimize { evaluations: 0, seed: 0, threads: None, measure: Measure::HalfPlane }
            .run(&start, &Quiet)
            .is_err());
    }

    #[test]
    fn optimize_keeps_points_finite_when_the_witness_points_nearly_coincide() {
        // Moved points to NaN (the witness line's normal had length 0 for points 1e-170 apart) and
        // then panicked on an index out of bounds. Points on x = 1 and y = 1 are valid starts.
        let start = SampleSet::new(vec![
            Point::new(1e-170, 1e-170),
            Point::new(2e-170, 3e-170),
            Point::new(1.0, 0.5),
            Point::new(0.5, 1.0),
            Point::new(1.0, 1.0),
        ])
        .unwrap();
        let found = Optimize { evaluations: 300, seed: 1, threads: None, measure: Measure::HalfPlane }
            .run(&start, &Quiet)
            .unwrap();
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
    fn optimize_improves_on_its_start_by_an_independent_count_whatever_the_threads() {
        let start = generate(Kind::Random, 12, 3).unwrap();
        let optimize = |threads| {
            Optimize { evaluations: 400, seed: 7, threads: Some(threads), measure: Measure::HalfPlane }
                .run(&start, &Quiet)
                .unwrap()
        };
        let a = optimize(1);
        assert_eq!(a, optimize(2));
        assert_eq!(a.evaluations, 400);
        // The brute-force oracle, not the optimiser's own evaluator, judges the improvement.
        let before = brute::discrepancy(&start);
        let after = brute::discrepancy(&SampleSet::new(a.points.clone()).unwrap());
        assert_eq!(after, a.discrepancy, "the reported result is the brute force's, bit for bit");
        assert!(
            after.value < 0.8 * before.value,
            "{} should be well below the random start's {}",
            after.value,
            before.value
        );
    }
}
