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
//! *Symmetric annealing* ([`Symmetry`]). The half-plane discrepancy does not change when the set
//! turns a quarter turn about the pixel's centre. A chain may keep the set made of whole orbits of
//! the quarter-turn (fours, and the centre when `n mod 4 = 1`) or of the half-turn (pairs, and the
//! centre for odd `n`), and anneal only the orbits' representatives: a search space 4 or 2 times
//! smaller, in which every move balances opposite sides of the pixel at once. An aimed move at a
//! witness point on a turned copy moves its representative along the direction turned back. The
//! start is the given set folded into the fundamental region (its points there, then the others
//! turned into it). The last quarter of a symmetric chain's budget is a free polish from the
//! middle of the schedule, which may break the symmetry where that helps. [`Symmetry::Auto`], the
//! default, is a portfolio of chains with different symmetries ([`Symmetry::of_chain`]): which one
//! wins depends on `n` (measured in docs/benchmarks.md, "The optimiser").
//!
//! *Quick rejection.* The new chains draw the Metropolis threshold before evaluating: the
//! candidate is kept exactly when its value is at most `current − T·ln u` (the same rule as
//! `u < exp(−Δ/T)`), so the evaluation may stop as soon as a line through the last witness's points
//! or the moved points exceeds that bound (`Evaluator::evaluate_valid_unless_above`, which sweeps
//! those centres first and otherwise returns the full evaluation, bit for bit). A rejected move
//! then costs a few centres' sweeps instead of all. [`Symmetry::None`] is the plain annealing,
//! unchanged (it draws `u` only for worse candidates), so that the atlas entries it made still
//! reproduce from their commands.
//!
//! *Incremental evaluation.* From 57 points (`INCREMENTAL_MIN_POINTS`), the quick chains keep a
//! cache of every point's largest line (`Incremental`, in the `discrepancy::incremental` module):
//! a moved orbit changes the counts only of the lines whose directions it crossed, so a candidate
//! sweeps the moved points whole and only those spans of the others, found by binary search in
//! every point's pencil kept in key order (`discrepancy::pencil_orders`). Its decisions and values
//! are the quick evaluation's, bit for bit (tested, and the atlas entries rebuild byte for byte
//! from their commands), at a sixth of the time at n = 256 (docs/benchmarks.md, "Incremental
//! evaluation" and "Kept pencil orders").
//!
//! *Minimax refinement* ([`Optimize::refinement`], the `minimax` module). Annealing ends within
//! its last step of a local minimum. After the chains, the best set is refined by trust-region
//! linear programs on its near-maximal lines, each step kept only when the exact value falls: it
//! gains 0.2% at n = 64 and 0.4% at 256 over the annealing's best, for a second or a few
//! (docs/benchmarks.md, "The optimiser"). It runs once, on the calling thread, so that a run split
//! by chains over machines ends the same.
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
//! The incremental evaluation brings a candidate that moves `k` points to about `O(k·n log n)`
//! (`O(k·n²)` with a small constant past 1,024 points, where the pencils' orders are not kept).

mod minimax;
pub mod progressive;

use crate::discrepancy::incremental::Incremental;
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
/// `evaluations` exact evaluations on its chains, then at most `refinement` more on the minimax
/// refinement of their best set; the points stay in the pixel.
///
/// ```
/// use jaggies::sampling::{generate, Kind};
/// use jaggies::{progress::Quiet, search::{Optimize, REFINEMENT}};
///
/// let start = generate(Kind::Random, 12, 3).unwrap();
/// let optimize = Optimize {
///     evaluations: 400,
///     seed: 7,
///     threads: None,
///     measure: Default::default(),
///     symmetry: Default::default(),
///     refinement: REFINEMENT,
/// };
/// let found = optimize.run(&start, &Quiet).unwrap();
/// assert!(found.discrepancy.value < jaggies::discrepancy(&start).value);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Optimize {
    /// Exact evaluations of the chains (at least 1).
    pub evaluations: usize,
    /// Seed of the chains' random moves.
    pub seed: u64,
    /// Threads: `None` for the current pool. The result never depends on it.
    pub threads: Option<usize>,
    /// The measure to minimise.
    pub measure: Measure,
    /// The rotation symmetry the chains keep while they anneal: [`Symmetry::Auto`] for the
    /// strongest, [`Symmetry::None`] for the plain annealing. Rotations leave only the half-plane
    /// measure unchanged: the others take `None` or `Auto`.
    pub symmetry: Symmetry,
    /// Exact evaluations, after the chains and on top of `evaluations`, for the minimax
    /// refinement of the best set: at most this many (it stops when it converges, typically
    /// after 40 to 60 at n = 64 and 130 at 256), 0 for none. [`REFINEMENT`] is the front ends'
    /// default. A step costs an evaluation and a linear program: about 0.01 s at n = 64, 0.2 s
    /// at 256 and 1 s at 1,000. The half-plane measure only: the others spend nothing on it.
    pub refinement: usize,
}

/// The front ends' default [`Optimize::refinement`]: enough for the refinement to converge at
/// n = 16 to 256 (docs/benchmarks.md, "The optimiser").
pub const REFINEMENT: usize = 200;

impl Optimize {
    /// Optimises from `start`, reporting each evaluation to `progress`: its [`Optimize::chains`]
    /// run in parallel, then [`Optimize::best_of_chains`].
    pub fn run(&self, start: &SampleSet, progress: &dyn Progress) -> Result<Found, Error> {
        self.check(start.len())?;
        let chains: Vec<Chain> = crate::parallel::with_threads(self.threads, || {
            (0..self.chains()).into_par_iter().map(|c| self.chain_of(start, c, progress)).collect::<Result<_, _>>()
        })??;
        self.best_of_chains(chains, progress)
    }

    /// The independent chains of a run: a run can be split by chains over machines (one chain
    /// per task), each run by [`Optimize::chain`], and [`Optimize::best_of_chains`] gives the
    /// result of [`Optimize::run`] bit for bit. [`CHAINS`] annealing chains (fewer when there are
    /// fewer evaluations), or one descent for the smooth measures.
    ///
    /// ```
    /// use jaggies::sampling::{generate, Kind};
    /// use jaggies::{progress::Quiet, search::{Optimize, REFINEMENT}};
    ///
    /// let start = generate(Kind::Random, 12, 3).unwrap();
    /// let optimize = Optimize {
    ///     evaluations: 400,
    ///     seed: 7,
    ///     threads: None,
    ///     measure: Default::default(),
    ///     symmetry: Default::default(),
    ///     refinement: REFINEMENT,
    /// };
    /// let chains = (0..optimize.chains()).map(|c| optimize.chain(&start, c, &Quiet).unwrap()).collect();
    /// assert_eq!(optimize.best_of_chains(chains, &Quiet).unwrap(), optimize.run(&start, &Quiet).unwrap());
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
        self.check(start.len())?;
        if c >= self.chains() {
            return Err(Error::InvalidArgument {
                name: "chain",
                message: format!("{c} is not one of the run's chains, 0..{}", self.chains()),
            });
        }
        self.chain_of(start, c, progress)
    }

    /// The result of a run from all its chains, in order (the first of the best on a tie), after
    /// the minimax refinement ([`Optimize::refinement`], reporting its evaluations to `progress`):
    /// what [`Optimize::run`] returns.
    pub fn best_of_chains(&self, chains: Vec<Chain>, progress: &dyn Progress) -> Result<Found, Error> {
        self.check_settings()?;
        if chains.len() != self.chains() {
            return Err(Error::InvalidArgument {
                name: "chains",
                message: format!("{} chains given, the run has {}", chains.len(), self.chains()),
            });
        }
        let spent = chains.iter().map(|c| c.evaluations).sum();
        let best = chains.into_iter().reduce(|a, b| if b.value < a.value { b } else { a }).expect("at least one chain");
        if self.measure != Measure::HalfPlane || self.refinement == 0 {
            return Ok(Found::of(best.points, self.measure, spent));
        }
        let refined = minimax::refine(&best.points, best.value, self.refinement, &mut Evaluator::new(), progress)?;
        Ok(Found::of(refined.points, self.measure, spent + refined.evaluations))
    }

    /// Whether a run of these settings can start from `n` points: the errors [`Optimize::run`]
    /// would return before any work (no evaluations; a rotation with a measure it changes, or
    /// the quarter-turn with `n mod 4` of 2 or 3). A front end that hands the chains out checks
    /// this before submitting anything.
    ///
    /// ```
    /// use jaggies::search::{Optimize, Symmetry};
    ///
    /// let optimize = Optimize {
    ///     evaluations: 10,
    ///     seed: 0,
    ///     threads: None,
    ///     measure: Default::default(),
    ///     symmetry: Symmetry::QuarterTurn,
    ///     refinement: 0,
    /// };
    /// assert!(optimize.check(16).is_ok());
    /// assert!(optimize.check(18).is_err());
    /// ```
    pub fn check(&self, n: usize) -> Result<(), Error> {
        self.check_settings()?;
        (0..self.chains()).try_for_each(|c| Orbits::new(self.symmetry.of_chain(n, c), n).map(|_| ()))
    }

    fn check_settings(&self) -> Result<(), Error> {
        if self.evaluations == 0 {
            return Err(Error::InvalidArgument { name: "evaluations", message: "at least one evaluation".into() });
        }
        if matches!(self.symmetry, Symmetry::HalfTurn | Symmetry::QuarterTurn) && self.measure != Measure::HalfPlane {
            return Err(Error::InvalidArgument {
                name: "symmetry",
                message: format!(
                    "{}: only the half-plane measure is unchanged by rotations; use none or auto with {}",
                    self.symmetry, self.measure
                ),
            });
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
        let chain_seed = hash(seed, &[0x0a11ea1, c as u64]);
        // Auto is the plain annealing for the measures rotations change.
        if self.symmetry == Symmetry::None || measure != Measure::HalfPlane {
            let orbits = Orbits::new(Symmetry::None, start.len())?;
            let (points, value, spent) =
                anneal(start.points(), &orbits, budget, chain_seed, measure, 0.0, Candidates::Full, progress)?;
            return Ok(Chain { points, value, evaluations: spent });
        }
        let orbits = Orbits::new(self.symmetry.of_chain(start.len(), c), start.len())?;
        let fast = Candidates::fast(start.len());
        if orbits.order == 1 {
            let (points, value, spent) =
                anneal(start.points(), &orbits, budget, chain_seed, measure, 0.0, fast, progress)?;
            return Ok(Chain { points, value, evaluations: spent });
        }
        // Symmetric annealing, then a free polish from the middle of the schedule, which may
        // break the symmetry where that helps.
        let polish = budget / POLISH_SHARE;
        let folded = orbits.expand(&orbits.fold(start.points()));
        let (points, value, spent) =
            anneal(&folded, &orbits, budget - polish, chain_seed, measure, 0.0, fast, progress)?;
        if polish == 0 {
            return Ok(Chain { points, value, evaluations: spent });
        }
        let free = Orbits::new(Symmetry::None, start.len())?;
        let (polished, polished_value, polish_spent) =
            anneal(&points, &free, polish, hash(chain_seed, &[0x9011]), measure, 0.5, fast, progress)?;
        let (points, value) = if polished_value < value { (polished, polished_value) } else { (points, value) };
        Ok(Chain { points, value, evaluations: spent + polish_spent })
    }
}

/// The share of a symmetric chain's budget (one part in this many) spent on the free polish.
const POLISH_SHARE: usize = 4;

/// A rotation symmetry about the pixel's centre that [`Optimize`] keeps while it anneals.
///
/// The half-plane discrepancy does not change when the set is rotated a quarter turn about the
/// centre, so a set made of whole orbits of a rotation has its half-planes in classes of equal
/// gap: annealing its orbit representatives searches a space 2 or 4 times smaller, and every move
/// balances the set's opposite sides at once. Which symmetry wins depends on `n`; the portfolio
/// [`Symmetry::Auto`] reaches lower values than the plain annealing at n = 16, 64 and 256, at
/// equal evaluations and at equal time (docs/benchmarks.md, "The optimiser").
///
/// ```
/// use jaggies::search::Symmetry;
///
/// assert_eq!(Symmetry::Auto.resolve(16), Symmetry::QuarterTurn);
/// assert_eq!(Symmetry::Auto.resolve(17), Symmetry::QuarterTurn); // 4 orbits of 4 and the centre
/// assert_eq!(Symmetry::Auto.resolve(18), Symmetry::HalfTurn);
/// assert_eq!("quarter-turn".parse::<Symmetry>(), Ok(Symmetry::QuarterTurn));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Symmetry {
    /// No constraint: the plain annealing, every point moving on its own.
    None,
    /// Orbits of the half-turn `(x, y) ↦ (1 − x, 1 − y)`: pairs, and the centre when `n` is odd.
    HalfTurn,
    /// Orbits of the quarter-turn `(x, y) ↦ (1 − y, x)`: fours, and the centre when `n mod 4 = 1`
    /// (other `n` are an error).
    QuarterTurn,
    /// A portfolio of chains ([`Symmetry::of_chain`]) for the half-plane measure, the plain
    /// annealing for the others: the default.
    #[default]
    Auto,
}

impl Symmetry {
    /// Every symmetry, by its name.
    pub const ALL: [Symmetry; 4] = [Symmetry::None, Symmetry::HalfTurn, Symmetry::QuarterTurn, Symmetry::Auto];

    /// Its name on the command line and in Python.
    pub fn name(self) -> &'static str {
        match self {
            Symmetry::None => "none",
            Symmetry::HalfTurn => "half-turn",
            Symmetry::QuarterTurn => "quarter-turn",
            Symmetry::Auto => "auto",
        }
    }

    /// The largest rotation group `n` points can be made of: [`Symmetry::Auto`] resolved, the
    /// others as they are.
    pub fn resolve(self, n: usize) -> Symmetry {
        match self {
            Symmetry::Auto if n % 4 <= 1 => Symmetry::QuarterTurn,
            Symmetry::Auto => Symmetry::HalfTurn,
            s => s,
        }
    }

    /// The symmetry chain `c` of an [`Optimize`] run keeps. [`Symmetry::Auto`] is a portfolio,
    /// by what won where (docs/benchmarks.md, "The optimiser"): for `n` divisible by 4 the
    /// quarter-turn is best at every size measured, and three chains take it and one the
    /// half-turn; for `n mod 4 = 1` (the quarter-turn's orbits and the centre) the chains take the
    /// quarter-turn, the half-turn, none and the quarter-turn; otherwise neither the half-turn nor
    /// none wins everywhere, and the chains alternate them.
    ///
    /// ```
    /// use jaggies::search::Symmetry::{self, *};
    ///
    /// let chains = |n| (0..4).map(|c| Auto.of_chain(n, c)).collect::<Vec<Symmetry>>();
    /// assert_eq!(chains(64), [QuarterTurn, QuarterTurn, QuarterTurn, HalfTurn]);
    /// assert_eq!(chains(17), [QuarterTurn, HalfTurn, None, QuarterTurn]);
    /// assert_eq!(chains(18), [HalfTurn, None, HalfTurn, None]);
    /// assert_eq!(HalfTurn.of_chain(64, 0), HalfTurn);
    /// ```
    pub fn of_chain(self, n: usize, c: usize) -> Symmetry {
        use Symmetry::{HalfTurn, None, QuarterTurn};
        let portfolio = match n % 4 {
            0 => [QuarterTurn, QuarterTurn, QuarterTurn, HalfTurn],
            1 => [QuarterTurn, HalfTurn, None, QuarterTurn],
            _ => [HalfTurn, None, HalfTurn, None],
        };
        match self {
            Symmetry::Auto => portfolio[c % 4],
            s => s,
        }
    }
}

impl std::fmt::Display for Symmetry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Symmetry {
    type Err = Error;

    fn from_str(s: &str) -> Result<Symmetry, Error> {
        Symmetry::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| Error::InvalidArgument {
            name: "symmetry",
            message: format!("unknown symmetry {s:?}; one of {}", Symmetry::ALL.map(Symmetry::name).join(", ")),
        })
    }
}

/// How a set is made of orbits: `order` rotated copies (1, 2 or 4) of `free` representatives,
/// then the centre if `centre`. Copy `r` of representative `j` is point `r·free + j`, the
/// representative turned `r · 4/order` quarter turns.
#[derive(Clone, Copy, Debug)]
struct Orbits {
    order: usize,
    free: usize,
    centre: bool,
}

impl Orbits {
    fn new(symmetry: Symmetry, n: usize) -> Result<Orbits, Error> {
        let order = match symmetry.resolve(n) {
            Symmetry::None | Symmetry::Auto => 1,
            Symmetry::HalfTurn => 2,
            Symmetry::QuarterTurn => 4,
        };
        if n % order > 1 {
            return Err(Error::InvalidArgument {
                name: "symmetry",
                message: format!("{symmetry} needs n mod 4 to be 0 or 1, not {n} (try half-turn or auto)"),
            });
        }
        Ok(Orbits { order, free: n / order, centre: n % order == 1 })
    }

    /// Quarter turns of copy `r`.
    fn turns(&self, r: usize) -> u8 {
        (r * 4 / self.order) as u8
    }

    /// `p` turned `turns` quarter turns about the centre (a construction: `1 − y` may round).
    fn turn(p: Point, turns: u8) -> Point {
        (0..turns % 4).fold(p, |p, _| crate::atlas::symmetry(5, p))
    }

    /// A direction turned back by `turns` quarter turns: how a representative moves so that its
    /// copy moves along `d`.
    fn turn_back(d: (f64, f64), turns: u8) -> (f64, f64) {
        (0..turns % 4).fold(d, |(x, y), _| (y, -x))
    }

    /// The whole set from its representatives.
    fn expand(&self, free: &[Point]) -> Vec<Point> {
        let mut points = Vec::with_capacity(self.order * free.len() + usize::from(self.centre));
        for r in 0..self.order {
            points.extend(free.iter().map(|&p| Orbits::turn(p, self.turns(r))));
        }
        if self.centre {
            points.push(Point::new(0.5, 0.5));
        }
        points
    }

    /// Representatives for a symmetric start from any `start` of the same size: its points in
    /// the fundamental region (the lower-left quadrant for the quarter-turn, the lower half for
    /// the half-turn) in order, then the others turned into it, the first `free` of them.
    fn fold(&self, start: &[Point]) -> Vec<Point> {
        let inside = |p: Point| p.y < 0.5 && (self.order < 4 || p.x < 0.5);
        let mut free: Vec<Point> = start.iter().copied().filter(|&p| inside(p)).take(self.free).collect();
        for &p in start.iter().filter(|&&p| !inside(p)) {
            if free.len() == self.free {
                break;
            }
            let turned = (1..self.order).map(|r| Orbits::turn(p, self.turns(r))).find(|&q| inside(q));
            free.push(turned.unwrap_or(p));
        }
        free
    }

    /// The representative a point of the whole set is a copy of, with its copy's quarter turns;
    /// `None` for the centre, which never moves.
    fn representative(&self, i: usize) -> Option<(usize, u8)> {
        (i < self.order * self.free).then(|| (i % self.free, self.turns(i / self.free)))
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

/// The value of a set under an exact measure, its aimed moves, and the points its half-plane
/// witness's line is drawn through (none for the star measure).
fn value_and_moves(points: &[Point], measure: Measure, evaluator: &mut Evaluator) -> (f64, Moves, Vec<Point>) {
    match measure {
        Measure::Star => {
            let s = crate::measures::star::star(points, &crate::progress::Quiet).expect("Quiet never cancels");
            (s.value, star_moves(points, &s), Vec::new())
        }
        _ => {
            let d = evaluator.evaluate_valid(points);
            (d.value, halfplane_moves(points, &d), d.witness.through.to_vec())
        }
    }
}

/// The aimed moves of a half-plane witness.
fn halfplane_moves(points: &[Point], d: &Discrepancy) -> Moves {
    match witness_moves(points, d) {
        (on_line, Some(direction)) => on_line.into_iter().map(|i| (i, direction)).collect(),
        (_, None) => Vec::new(),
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

/// One chain of `auto`'s first symmetry from `start` (folded into its space), evaluated quickly
/// or incrementally: its best value (the benchmark's subject, `internals::quick_chain`).
#[cfg(feature = "internals")]
pub(crate) fn quick_chain(start: &[Point], budget: usize, seed: u64, evaluation: ChainEvaluation) -> f64 {
    let n = start.len();
    let orbits = Orbits::new(Symmetry::Auto.of_chain(n, 0), n).expect("auto fits every size");
    let folded = orbits.expand(&orbits.fold(start));
    let candidates = match evaluation {
        ChainEvaluation::Quick => Candidates::Quick,
        ChainEvaluation::IncrementalFromKeys => Candidates::IncrementalFromKeys,
        ChainEvaluation::Incremental => Candidates::Incremental,
    };
    let progress = crate::progress::Quiet;
    anneal(&folded, &orbits, budget, seed, Measure::HalfPlane, 0.0, candidates, &progress).expect("quiet").1
}

/// How the benchmark's chain evaluates its candidates (`internals::quick_chain`).
#[cfg(feature = "internals")]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChainEvaluation {
    /// The quick evaluation.
    Quick,
    /// The incremental one, cutting the spans from fresh keys (as past 1,024 points).
    IncrementalFromKeys,
    /// The incremental one, cutting the spans from the kept orders of the pencils.
    Incremental,
}

/// How a chain evaluates its candidates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Candidates {
    /// Every candidate evaluated whole: the plain annealing, whose entries reproduce from it.
    Full,
    /// The threshold drawn first, and the quick evaluation (see the design note).
    Quick,
    /// The same decisions and values, bit for bit, from [`Incremental`]: only what a move changed
    /// is swept again.
    Incremental,
    /// The same, cutting the spans from fresh keys at every size, as [`Incremental`] does past
    /// its orders' cap (the tests and the benchmark compare the two).
    #[cfg_attr(not(any(test, feature = "internals")), allow(dead_code))]
    IncrementalFromKeys,
}

impl Candidates {
    /// The quick evaluation at `n` points: the incremental one from [`INCREMENTAL_MIN_POINTS`].
    fn fast(n: usize) -> Candidates {
        if n >= INCREMENTAL_MIN_POINTS {
            Candidates::Incremental
        } else {
            Candidates::Quick
        }
    }
}

/// From this many points the chains evaluate incrementally. Below, the quick evaluation with the
/// small sets' kernel is as fast: one chain of 20,000 evaluations from a `cmj` start took 1.05
/// times as long incrementally at 32 points, 0.91–1.05 at 48 and 56, 0.93 at 60 and 0.78 at 64
/// (docs/benchmarks.md, "Kept pencil orders").
const INCREMENTAL_MIN_POINTS: usize = 57;

/// One annealing chain on an exact measure from `start` (whole orbits of `orbits`), moving the
/// orbits' representatives: the best set, its value and the evaluations spent. The schedule
/// begins at fraction `from` of its way (0: the start; 0.5: a polish with the middle's step and
/// temperature).
///
/// With `Candidates::Quick` or `Incremental` (the half-plane measure only), the Metropolis
/// threshold is drawn before the candidate is evaluated: the candidate is kept exactly when its
/// value is at most `current − T·ln u`, the same rule as `u < exp(−Δ/T)`. The evaluation then
/// stops as soon as a line through the last witness's points or the moved points exceeds that
/// bound, and most rejected moves cost a few centres' sweeps instead of all of them. (Drawing `u`
/// for every move changes the random stream, so the plain annealing keeps its own, and its
/// results.) `Incremental` makes the same decisions from what the move changed.
#[allow(clippy::too_many_arguments)]
fn anneal(
    start: &[Point],
    orbits: &Orbits,
    budget: usize,
    seed: u64,
    measure: Measure,
    from: f64,
    candidates: Candidates,
    progress: &dyn Progress,
) -> Result<(Vec<Point>, f64, usize), Error> {
    let quick = candidates != Candidates::Full;
    debug_assert!(!quick || measure == Measure::HalfPlane);
    let mut rng = Rng::new(seed);
    let mut evaluator = Evaluator::new();
    let mut incremental = match candidates {
        Candidates::Incremental => Some(Incremental::new()),
        Candidates::IncrementalFromKeys => Some(Incremental::keys_only()),
        _ => None,
    };
    // The value, aimed moves and witness points of a set that becomes the current one.
    let evaluate_current =
        |points: &[Point], evaluator: &mut Evaluator, incremental: &mut Option<Incremental>| match incremental.as_mut()
        {
            Some(incremental) => {
                let d = incremental.reset(points);
                (d.value, halfplane_moves(points, &d), d.witness.through.to_vec())
            }
            None => value_and_moves(points, measure, evaluator),
        };
    let n = start.len();
    let m = orbits.free;
    // The aimed moves of the whole set, as moves of representatives.
    let to_representatives = |moves: Moves| -> Moves {
        moves
            .into_iter()
            .filter_map(|(i, d)| orbits.representative(i).map(|(j, turns)| (j, Orbits::turn_back(d, turns))))
            .collect()
    };
    let mut current = start.to_vec();
    // The current witness's points, which the quick evaluation sweeps first.
    let (mut current_value, moves, mut current_first) = evaluate_current(&current, &mut evaluator, &mut incremental);
    let mut current_moves = to_representatives(moves);
    let mut spent = 1;
    if !progress.advance(1) {
        return Err(Error::Cancelled);
    }
    let mut best = (current.clone(), current_value);
    if m == 0 {
        // Only the centre: nothing moves.
        return Ok((best.0, best.1, spent));
    }
    // Steps and temperatures in units of the grid spacing and of the discrepancy scale.
    let spacing = 1.0 / (n as f64).sqrt();
    let (step_start, step_end) = (0.5 * spacing, 0.002 * spacing);
    // The star discrepancy's landscape has many near-maximal boxes: it needs ten times the
    // half-plane's temperatures to leave a local minimum (measured: 0.0750 against 0.0780 at
    // n = 16 with 2,000,000 evaluations).
    let scale = if measure == Measure::Star { 10.0 } else { 1.0 };
    let (temperature_start, temperature_end) = (scale * 0.02 / (n as f64).sqrt(), scale * 1e-6);
    let mut since_improvement = 0;
    let mut candidate_free: Vec<Point> = Vec::with_capacity(m);
    let mut first: Vec<Point> = Vec::new();
    let mut moved_points: Vec<usize> = Vec::new();
    while spent < budget {
        let t = from + (1.0 - from) * spent as f64 / budget as f64;
        let step = step_start * (step_end / step_start).powf(t);
        let temperature = temperature_start * (temperature_end / temperature_start).powf(t);
        // The representatives are the current set's first copy (turned by nothing).
        let (moved, p) = if let (false, true) = (current_moves.is_empty(), rng.unit() < 0.7) {
            // Push a point of the witness across its boundary, with some sideways jitter.
            let (i, direction) = current_moves[rng.below(current_moves.len() as u64) as usize];
            let along = step * (0.25 + rng.unit());
            let sideways = step * (rng.unit() - 0.5);
            let p = current[i];
            let moved_to = Point::new(
                reflect(p.x + direction.0 * along - direction.1 * sideways),
                reflect(p.y + direction.1 * along + direction.0 * sideways),
            );
            (i, moved_to)
        } else {
            let i = rng.below(m as u64) as usize;
            let p = current[i];
            (
                i,
                Point::new(
                    reflect(p.x + step * (2.0 * rng.unit() - 1.0)),
                    reflect(p.y + step * (2.0 * rng.unit() - 1.0)),
                ),
            )
        };
        candidate_free.clear();
        candidate_free.extend_from_slice(&current[..m]);
        candidate_free[moved] = p;
        let candidate = orbits.expand(&candidate_free);
        // The candidate's value and moves, or `None` when it is rejected without them.
        let (evaluated, keep) = if quick {
            let bound = current_value - temperature * rng.unit().ln();
            first.clone_from(&current_first);
            first.extend((0..orbits.order).map(|r| candidate[r * m + moved]));
            let d = match incremental.as_mut() {
                Some(incremental) => {
                    moved_points.clear();
                    moved_points.extend((0..orbits.order).map(|r| r * m + moved));
                    incremental.try_candidate(&candidate, &moved_points, bound, &first)
                }
                None => evaluator.evaluate_valid_unless_above(&candidate, bound, &first).filter(|d| d.value <= bound),
            };
            match d {
                Some(d) => (Some((d.value, halfplane_moves(&candidate, &d), d.witness.through.to_vec())), true),
                None => (None, false),
            }
        } else {
            let (value, moves, witness) = value_and_moves(&candidate, measure, &mut evaluator);
            let delta = value - current_value;
            (Some((value, moves, witness)), delta <= 0.0 || rng.unit() < (-delta / temperature).exp())
        };
        spent += 1;
        if !progress.advance(1) {
            return Err(Error::Cancelled);
        }
        if let (Some((value, moves, witness)), true) = (evaluated, keep) {
            if let Some(incremental) = incremental.as_mut() {
                incremental.commit();
            }
            current = candidate;
            current_value = value;
            current_moves = to_representatives(moves);
            current_first = witness;
        }
        if current_value < best.1 {
            best = (current.clone(), current_value);
            since_improvement = 0;
        } else {
            since_improvement += 1;
            if since_improvement > 2000 {
                // Stalled: go back to the best set.
                current.clone_from(&best.0);
                let (value, moves, witness) = evaluate_current(&current, &mut evaluator, &mut incremental);
                (current_value, current_moves, current_first) = (value, to_representatives(moves), witness);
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
            Optimize {
                evaluations: 100,
                seed: 0,
                threads: None,
                measure: Measure::HalfPlane,
                symmetry: Symmetry::None,
                refinement: 0
            }
            .run(&start, &stop),
            Err(Error::Cancelled)
        );
        assert!(Optimize {
            evaluations: 0,
            seed: 0,
            threads: None,
            measure: Measure::HalfPlane,
            symmetry: Symmetry::None,
            refinement: 0
        }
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
        let found = Optimize {
            evaluations: 300,
            seed: 1,
            threads: None,
            measure: Measure::HalfPlane,
            symmetry: Symmetry::None,
            refinement: REFINEMENT,
        }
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
        // The plain annealing, then the symmetric portfolio on the small kernel (16, 19 points)
        // and on the sweep (70), with and without the minimax refinement.
        for (n, symmetry, refinement, factor) in [
            (12, Symmetry::None, 0, 0.8),
            (12, Symmetry::None, 30, 0.8),
            (16, Symmetry::Auto, 0, 1.0),
            (19, Symmetry::Auto, 30, 1.0),
            (70, Symmetry::Auto, 30, 1.0),
        ] {
            let start = generate(Kind::Random, n, 3).unwrap();
            let optimize = |threads| {
                Optimize {
                    evaluations: 400,
                    seed: 7,
                    threads: Some(threads),
                    measure: Measure::HalfPlane,
                    symmetry,
                    refinement,
                }
                .run(&start, &Quiet)
                .unwrap()
            };
            let a = optimize(1);
            assert_eq!(a, optimize(2));
            assert!((400..=400 + refinement).contains(&a.evaluations), "n = {n}: {} evaluations", a.evaluations);
            // The brute-force oracle, not the optimiser's own evaluator, judges the improvement.
            let before = brute::discrepancy(&start);
            let after = brute::discrepancy(&SampleSet::new(a.points.clone()).unwrap());
            assert_eq!(after, a.discrepancy, "n = {n}: the reported result is the brute force's, bit for bit");
            assert!(
                after.value < factor * before.value,
                "n = {n}: {} should be below {factor} × the random start's {}",
                after.value,
                before.value
            );
        }
    }

    /// The set as a sorted list, for comparing sets as multisets.
    fn sorted(points: &[Point]) -> Vec<(f64, f64)> {
        let mut v: Vec<(f64, f64)> = points.iter().map(|p| (p.x, p.y)).collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        v
    }

    /// Whether turning `points` by `turns` quarter turns gives the same set, to within `tolerance`
    /// per coordinate (`1 − y` rounds for coordinates below ½).
    fn invariant(points: &[Point], turns: u8, tolerance: f64) -> bool {
        let turned: Vec<Point> = points.iter().map(|&p| Orbits::turn(p, turns)).collect();
        sorted(points)
            .iter()
            .zip(sorted(&turned))
            .all(|(a, b)| (a.0 - b.0).abs() <= tolerance && (a.1 - b.1).abs() <= tolerance)
    }

    #[test]
    fn orbits_are_whole_orbits_of_their_rotation_and_the_grid_folds_to_itself() {
        // Dyadic coordinates turn exactly, so the sets must be invariant exactly.
        for n in [1usize, 4, 5, 16, 17, 18, 19, 30, 33] {
            let start: Vec<Point> = generate(Kind::Jittered, n, 3)
                .unwrap()
                .points()
                .iter()
                .map(|p| Point::new((p.x * 64.0).floor() / 64.0, (p.y * 64.0).floor() / 64.0))
                .collect();
            let orbits = Orbits::new(Symmetry::Auto, n).unwrap();
            let set = orbits.expand(&orbits.fold(&start));
            assert_eq!(set.len(), n);
            let turns = (4 / orbits.order) as u8;
            assert!(invariant(&set, turns, 0.0), "n = {n}: not invariant under {turns} quarter turns");
            assert_eq!(orbits.order, if n % 4 <= 1 { 4 } else { 2 }, "n = {n}");
            assert_eq!(orbits.centre, n % 2 == 1, "n = {n}");
        }
        // The 4×4 grid is invariant under the quarter-turn: folding it gives it back.
        let grid = generate(Kind::Grid, 16, 0).unwrap();
        let orbits = Orbits::new(Symmetry::QuarterTurn, 16).unwrap();
        assert_eq!(sorted(&orbits.expand(&orbits.fold(grid.points()))), sorted(grid.points()));
    }

    /// The incremental evaluation changes no decision of a chain: the same set, value and
    /// evaluations as the quick one, bit for bit, in every symmetry's space.
    #[test]
    fn an_incremental_chain_is_the_quick_chain_bit_for_bit() {
        for (n, symmetry, budget) in [
            (100, Symmetry::QuarterTurn, 3000),
            (82, Symmetry::HalfTurn, 3000),
            (81, Symmetry::QuarterTurn, 2000),
            (70, Symmetry::None, 3000),
            // Past 256 points the whole sweeps also skip centres by their bound.
            (262, Symmetry::HalfTurn, 600),
        ] {
            let orbits = Orbits::new(symmetry, n).unwrap();
            let start = orbits.expand(&orbits.fold(generate(Kind::Cmj, n, 2).unwrap().points()));
            let run =
                |candidates| anneal(&start, &orbits, budget, 5, Measure::HalfPlane, 0.0, candidates, &Quiet).unwrap();
            let quick = run(Candidates::Quick);
            assert_eq!(run(Candidates::Incremental), quick, "n = {n}, {symmetry}");
            assert_eq!(run(Candidates::IncrementalFromKeys), quick, "n = {n}, {symmetry}: spans cut from keys");
            assert!(quick.1 < Evaluator::new().evaluate_valid(&start).value, "n = {n}: the chain improved its start");
        }
    }

    #[test]
    fn a_symmetric_chain_keeps_its_rotation_and_reports_the_oracle_value() {
        for (n, symmetry) in [
            (16, Symmetry::QuarterTurn),
            (17, Symmetry::QuarterTurn),
            (18, Symmetry::HalfTurn),
            (72, Symmetry::QuarterTurn),
        ] {
            let orbits = Orbits::new(symmetry, n).unwrap();
            let start = orbits.expand(&orbits.fold(generate(Kind::Cmj, n, 1).unwrap().points()));
            let (points, value, spent) =
                anneal(&start, &orbits, 300, 9, Measure::HalfPlane, 0.0, Candidates::Quick, &Quiet).unwrap();
            assert_eq!(spent, 300);
            assert!(invariant(&points, (4 / orbits.order) as u8, 1e-15), "n = {n}");
            let oracle = brute::discrepancy(&SampleSet::new(points).unwrap());
            assert_eq!(oracle.value, value, "n = {n}: the chain's value is the oracle's");
            assert!(value <= brute::discrepancy(&SampleSet::new(start).unwrap()).value);
        }
    }

    #[test]
    fn the_quick_evaluation_is_the_full_one_or_a_true_rejection() {
        // The small kernel (up to 64 distinct points) and the sweep, on generic and degenerate sets:
        // a grid (collinear rows, concurrent diagonals), duplicates, points on the pixel's edges,
        // and coordinates of 1e-300.
        let mut sets: Vec<Vec<Point>> = vec![
            generate(Kind::Random, 20, 1).unwrap().into_points(),
            generate(Kind::Random, 100, 2).unwrap().into_points(),
            generate(Kind::Grid, 100, 0).unwrap().into_points(),
            generate(Kind::Grid, 25, 0).unwrap().into_points(),
        ];
        let mut edges = generate(Kind::Jittered, 30, 4).unwrap().into_points();
        edges.extend([Point::new(0.0, 0.3), Point::new(1.0, 0.7), Point::new(0.4, 1.0), Point::new(0.0, 0.0)]);
        let duplicates = edges[..5].to_vec();
        edges.extend(duplicates);
        sets.push(edges);
        let mut tiny = generate(Kind::Random, 70, 5).unwrap().into_points();
        tiny.extend([Point::new(1e-300, 2e-300), Point::new(3e-300, 1e-300), Point::new(0.0, 5e-324)]);
        sets.push(tiny);
        let mut evaluator = Evaluator::new();
        let mut rng = Rng::new(11);
        let (mut rejected, mut full) = (0, 0);
        for points in &sets {
            let oracle = brute::discrepancy(&SampleSet::new(points.clone()).unwrap());
            let d = oracle.value;
            for bound in [0.0, 0.5 * d, d - 1e-9, d, d + 1e-9, f64::INFINITY] {
                for first in [
                    oracle.witness.through.to_vec(),
                    (0..3).map(|_| points[rng.below(points.len() as u64) as usize]).collect(),
                    vec![Point::new(0.123456, 0.654321)],
                    Vec::new(),
                ] {
                    match evaluator.evaluate_valid_unless_above(points, bound, &first) {
                        Some(quick) => {
                            assert_eq!(quick, oracle, "bound {bound}: the full value, bit for bit");
                            full += 1;
                        }
                        None => {
                            assert!(d > bound - 1e-12, "rejected at {bound}, but D = {d}");
                            rejected += 1;
                        }
                    }
                }
                if bound >= d + 1e-9 {
                    assert!(evaluator.evaluate_valid_unless_above(points, bound, &oracle.witness.through).is_some());
                }
            }
            // Through the witness's own points, anything below D is rejected.
            assert!(evaluator.evaluate_valid_unless_above(points, 0.9 * d, &oracle.witness.through).is_none());
        }
        assert!(rejected > 0 && full > 0);
    }

    #[test]
    fn symmetries_are_checked_against_the_measure_and_the_size() {
        let optimize = |symmetry, measure| Optimize {
            evaluations: 200,
            seed: 3,
            threads: None,
            measure,
            symmetry,
            refinement: 20,
        };
        let start = generate(Kind::Jittered, 18, 0).unwrap();
        assert!(matches!(
            optimize(Symmetry::QuarterTurn, Measure::HalfPlane).run(&start, &Quiet),
            Err(Error::InvalidArgument { name: "symmetry", .. })
        ));
        assert!(optimize(Symmetry::QuarterTurn, Measure::HalfPlane).check(18).is_err());
        assert!(optimize(Symmetry::Auto, Measure::HalfPlane).check(18).is_ok());
        assert!(matches!(
            optimize(Symmetry::HalfTurn, Measure::Star).check(18),
            Err(Error::InvalidArgument { name: "symmetry", .. })
        ));
        // Auto is the plain annealing for a measure rotations change, bit for bit.
        let star = |symmetry| optimize(symmetry, Measure::Star).run(&start, &Quiet).unwrap();
        assert_eq!(star(Symmetry::Auto), star(Symmetry::None));
        for s in Symmetry::ALL {
            assert_eq!(s.name().parse::<Symmetry>().unwrap(), s);
        }
        assert!(matches!("rotate".parse::<Symmetry>(), Err(Error::InvalidArgument { name: "symmetry", .. })));
    }
}
