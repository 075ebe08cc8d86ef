//! The atlas: the best known sample set for each size and measure, as checked data.
//!
//! # Design note
//!
//! *What.* An atlas entry is one sample set of `n` points with what it claims: its value under a
//! measure, exactly (`p/q`) for the exact measures, and how it was found (the method, the budget,
//! the seed and the command that reproduces it). Nobody publishes half-plane-optimal sets, so
//! the claims are only worth the check: [`Entry::verify`] recomputes the value from the points and
//! refuses any difference, bit for bit and rational for rational.
//!
//! *Format.* An entry is a text file in the sample-set format ([`crate::text`]): a header of
//! `# key: value` comment lines, then one point per line, so that every tool that reads sample
//! sets reads an entry as it is (`jaggies discrepancy atlas/halfplane/n016.txt`). The keys are
//! `jaggies-atlas` (the format's version, 1), `n`, `measure`, `value` (the correctly rounded
//! double, shortest text), `exact` (exact measures only), `method`, `budget`, `seed` and
//! `command`. Unknown keys are refused, so a misspelt key is not a silent default.
//!
//! *Replacement.* An entry is replaced only by a strictly better one ([`Entry::improves_on`]),
//! compared exactly for the exact measures, so rebuilding the atlas can only lower it.
//!
//! *Building.* [`Budget::search`] makes the entry of one size: the best of [`START_CANDIDATES`]
//! `cmj` sets (or, with [`Start::Split`], the entry for `n/4` points split in fours), then the
//! optimiser, evaluated afresh, or the grid when that is at least as good.
//! It needs nothing but the library, so the command line (`jaggies atlas build`, one size after
//! another) and a cluster (`jaggies.distributed.atlas_build`, one task per size) build the same
//! entries, bit for bit.

use crate::measures::{Measure, Measured};
use crate::predicates::Point;
use crate::progress::Progress;
use crate::sampling::{generate, Kind};
use crate::search::{BestOf, Optimize, Symmetry};
use crate::text::{format_coordinate, parse_points, quoted};
use crate::{Error, SampleSet};
use std::fmt;

/// The format's version, the value of the `jaggies-atlas` key.
pub const FORMAT_VERSION: u32 = 1;

/// One atlas entry: a set and what it claims.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The measure the set was chosen by.
    pub measure: Measure,
    /// Its value under the measure, correctly rounded (exact measures) or as computed.
    pub value: f64,
    /// The exact value `p/q`, for the exact measures (`halfplane`, `star`).
    pub exact: Option<String>,
    /// How it was found, in words.
    pub method: String,
    /// What was spent, in words (`300000 evaluations`).
    pub budget: String,
    /// The seed of the search.
    pub seed: u64,
    /// The command that reproduces it.
    pub command: String,
    /// The points.
    pub points: Vec<Point>,
}

/// What is wrong with an entry: its text, or a claim its points do not bear out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EntryError {
    /// The 1-based line, when the mistake is on one.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for EntryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for EntryError {}

fn at(line: usize, message: impl Into<String>) -> EntryError {
    EntryError { line: Some(line), message: message.into() }
}

/// The value of `measured` and its exact text, when the measure is exact.
fn value_and_exact(measured: &Measured) -> (f64, Option<String>) {
    match measured {
        Measured::HalfPlane(d) => (d.value, Some(d.exact().to_string())),
        Measured::Star(s) => (s.value, Some(s.exact().to_string())),
        Measured::Smooth { value, .. } => (*value, None),
    }
}

impl Entry {
    /// An entry for `points` with its value computed here (the only way a claim is made).
    pub fn new(
        points: Vec<Point>,
        measure: Measure,
        method: impl Into<String>,
        budget: impl Into<String>,
        seed: u64,
        command: impl Into<String>,
    ) -> Result<Entry, Error> {
        let set = SampleSet::new(points)?;
        let measured = crate::measure(&set, measure, &Default::default(), &crate::Quiet)?;
        let (value, exact) = value_and_exact(&measured);
        Ok(Entry {
            measure,
            value,
            exact,
            method: method.into(),
            budget: budget.into(),
            seed,
            command: command.into(),
            points: set.into_points(),
        })
    }

    /// Points in the entry.
    pub fn n(&self) -> usize {
        self.points.len()
    }

    /// The entry as text: the header, then the points.
    ///
    /// ```
    /// use jaggies::atlas::Entry;
    /// use jaggies::{measures::Measure, Point};
    ///
    /// let grid = vec![Point::new(0.25, 0.25), Point::new(0.25, 0.75), Point::new(0.75, 0.25), Point::new(0.75, 0.75)];
    /// let entry = Entry::new(grid, Measure::HalfPlane, "the 2 × 2 grid", "none", 0, "jaggies sample grid -n 4").unwrap();
    /// let text = entry.to_text();
    /// assert!(text.contains("# exact: 1/4\n"));
    /// let back = Entry::parse(&text).unwrap();
    /// assert_eq!(back, entry);
    /// back.verify().unwrap();
    /// ```
    pub fn to_text(&self) -> String {
        let mut text = format!(
            "# jaggies-atlas: {FORMAT_VERSION}\n# n: {}\n# measure: {}\n# value: {}\n",
            self.n(),
            self.measure,
            format_coordinate(self.value)
        );
        if let Some(exact) = &self.exact {
            text.push_str(&format!("# exact: {exact}\n"));
        }
        for (key, value) in [("method", &self.method), ("budget", &self.budget)] {
            text.push_str(&format!("# {key}: {}\n", one_line(value)));
        }
        text.push_str(&format!("# seed: {}\n# command: {}\n", self.seed, one_line(&self.command)));
        for p in &self.points {
            text.push_str(&format!("{} {}\n", format_coordinate(p.x), format_coordinate(p.y)));
        }
        text
    }

    /// Reads an entry: the header's keys (each once, none unknown), then the points. The claims
    /// are not checked here: that is [`Entry::verify`].
    pub fn parse(text: &str) -> Result<Entry, EntryError> {
        let set = parse_points(text).map_err(|e| EntryError { line: e.line, message: e.message })?;
        let mut fields: Vec<(&str, &str, usize)> = Vec::new();
        for (index, line) in text.lines().enumerate() {
            let Some(comment) = line.trim_start().strip_prefix('#') else { continue };
            let Some((key, value)) = comment.split_once(':') else { continue };
            let key = key.trim();
            if !key.chars().all(|c| c.is_ascii_lowercase() || c == '-') || key.is_empty() {
                continue; // a comment in words, not a header line
            }
            if fields.iter().any(|(k, _, _)| *k == key) {
                return Err(at(index + 1, format!("the key '{}' is given twice", quoted(key))));
            }
            // Windows line ends are read as ends; a carriage return inside a line would be
            // written back as a space (an entry has one line per key), so it is refused here.
            if value.contains('\r') {
                return Err(at(index + 1, format!("{}: a carriage return inside the line", quoted(key))));
            }
            fields.push((key, value.trim(), index + 1));
        }
        const KEYS: [&str; 9] =
            ["jaggies-atlas", "n", "measure", "value", "exact", "method", "budget", "seed", "command"];
        if let Some((key, _, line)) = fields.iter().find(|(k, _, _)| !KEYS.contains(k)) {
            return Err(at(*line, format!("unknown key '{}' (expected one of: {})", quoted(key), KEYS.join(", "))));
        }
        let get = |key: &str| fields.iter().find(|(k, _, _)| *k == key).map(|&(_, v, line)| (v, line));
        let need =
            |key: &str| get(key).ok_or_else(|| EntryError { line: None, message: format!("no '{key}' in the header") });
        let (version, line) = need("jaggies-atlas")?;
        if version != FORMAT_VERSION.to_string() {
            return Err(at(
                line,
                format!("format version {}; this build reads version {FORMAT_VERSION}", quoted(version)),
            ));
        }
        let (n, line) = need("n")?;
        let n: usize = n.parse().map_err(|_| at(line, format!("n: '{}' is not a count", quoted(n))))?;
        if n != set.len() {
            return Err(at(line, format!("n: the header says {n} points, the entry has {}", set.len())));
        }
        let (measure, line) = need("measure")?;
        let measure: Measure = measure.parse().map_err(|e| at(line, format!("measure: {e}")))?;
        let (value, line) = need("value")?;
        let value: f64 = value
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| at(line, format!("value: '{}' is not a finite number", quoted(value))))?;
        let exact = get("exact").map(|(v, _)| v.to_string());
        if measure.is_exact() != exact.is_some() {
            return Err(EntryError {
                line: None,
                message: if measure.is_exact() {
                    format!("no 'exact' in the header: {measure} is an exact measure")
                } else {
                    format!("an 'exact' value for {measure}, which has none")
                },
            });
        }
        let (seed, line) = need("seed")?;
        let seed: u64 = seed.parse().map_err(|_| at(line, format!("seed: '{}' is not a seed", quoted(seed))))?;
        Ok(Entry {
            measure,
            value,
            exact,
            method: need("method")?.0.to_string(),
            budget: need("budget")?.0.to_string(),
            seed,
            command: need("command")?.0.to_string(),
            points: set.into_points(),
        })
    }

    /// Recomputes the value from the points and checks every claim: the same double, bit for bit,
    /// and for the exact measures the same rational. Returns the fresh result.
    pub fn verify(&self) -> Result<Measured, EntryError> {
        let set = SampleSet::new(self.points.clone()).map_err(|e| EntryError { line: None, message: e.to_string() })?;
        let measured = crate::measure(&set, self.measure, &Default::default(), &crate::Quiet)
            .map_err(|e| EntryError { line: None, message: e.to_string() })?;
        let (value, exact) = value_and_exact(&measured);
        if exact != self.exact {
            return Err(EntryError {
                line: None,
                message: format!(
                    "the exact {} is {}, not the {} the header claims",
                    self.measure,
                    exact.unwrap_or_default(),
                    self.exact.clone().unwrap_or_default()
                ),
            });
        }
        if value.to_bits() != self.value.to_bits() {
            return Err(EntryError {
                line: None,
                message: format!(
                    "the {} is {}, not the {} the header claims",
                    self.measure,
                    format_coordinate(value),
                    format_coordinate(self.value)
                ),
            });
        }
        Ok(measured)
    }

    /// The entry a split start made this one from, as its method names it: `(n, value)` of the
    /// coarse entry, or `None` for the other starts. The entry's command reproduces it only
    /// while the atlas's `n`-point entry still has that value.
    ///
    /// ```
    /// let text = concat!(
    ///     "# jaggies-atlas: 1\n# n: 1\n# measure: halfplane\n# value: 0.5\n# exact: 1/2\n",
    ///     "# method: the entry for n/4 points split in fours, then optimize; the start split the ",
    ///     "4-point entry of value 0.25\n# budget: 0\n# seed: 0\n# command: none\n0.5 0.5\n",
    /// );
    /// let entry = jaggies::atlas::Entry::parse(text).unwrap();
    /// assert_eq!(entry.split_from(), Some((4, 0.25)));
    /// ```
    pub fn split_from(&self) -> Option<(usize, f64)> {
        let (_, rest) = self.method.rsplit_once(SPLIT_FROM)?;
        let (n, value) = rest.split_once(SPLIT_VALUE)?;
        Some((n.parse().ok()?, value.parse().ok()?))
    }

    /// Why this entry's command would no longer reproduce it, given the atlas's entry of the size
    /// it was split from as it reads now (`None`: there is none): `None` when it still would,
    /// and for entries of the other starts.
    pub fn stale_split(&self, coarse_now: Option<&Result<Entry, EntryError>>) -> Option<String> {
        let (m, value) = self.split_from()?;
        let now = match coarse_now {
            Some(Ok(coarse)) if coarse.value.to_bits() == value.to_bits() => return None,
            Some(Ok(coarse)) => format!("that entry is now {}", coarse.value),
            Some(Err(e)) => format!("that entry does not read now ({e})"),
            None => "the atlas has no such entry now".to_string(),
        };
        Some(format!(
            "its start split the {m}-point entry of value {value}, and {now}: its command would make another set \
             (its own value is checked all the same)"
        ))
    }

    /// Whether this entry is strictly better than `other` (same measure and size): a smaller value,
    /// compared exactly for the exact measures.
    pub fn improves_on(&self, other: &Entry) -> bool {
        debug_assert_eq!((self.measure, self.n()), (other.measure, other.n()));
        if let (Some(a), Some(b)) = (&self.exact, &other.exact) {
            if let (Some((p, q)), Some((r, s))) = (parse_ratio(a), parse_ratio(b)) {
                return p * s < r * q; // p/q < r/s, with q, s > 0
            }
        }
        self.value < other.value
    }
}

/// Candidates of the starting best-of-K search of a build.
pub const START_CANDIDATES: usize = 256;

crate::named_enum! {
    /// Where an atlas search starts ([`Budget::start`]); its names are what `jaggies atlas build
    /// --start` takes.
    #[derive(Default)]
    pub enum Start: "start" {
        /// The best of [`START_CANDIDATES`] `cmj` sets drawn with the budget's seed.
        #[default]
        Cmj = "cmj",
        /// The entry for `n/4` points with each point split into four ([`split`]): a start with the
        /// coarse optimum's large-scale layout. Over 157 seeds at n = 64 its median was the `cmj`
        /// starts' (0.0341), but two of its runs were the best two of 680 (0.032984, the entry, and
        /// 0.033125; docs/benchmarks.md). An entry's method names the coarse entry it split: its
        /// command reproduces it while that entry stands ([`Entry::stale_split`]).
        Split = "split",
    }
}

/// The set of `4·|coarse|` points that [`Start::Split`] starts from: each point of `coarse`, in
/// order, becomes the four points `(x ± d, y ± d)` (`+ +`, `− +`, `+ −`, `− −`), clamped to the
/// pixel, with `d = 1/(4√n)` a quarter of the finer grid's spacing. A set symmetric under a turn
/// of the square stays so, as the four offsets are.
///
/// ```
/// use jaggies::atlas::split;
/// use jaggies::Point;
///
/// let fine = split(&[Point::new(0.5, 0.5)]);
/// assert_eq!(fine, [(0.625, 0.625), (0.375, 0.625), (0.625, 0.375), (0.375, 0.375)].map(|(x, y)| Point::new(x, y)));
/// ```
pub fn split(coarse: &[Point]) -> Vec<Point> {
    let d = 1.0 / (4.0 * ((4 * coarse.len()) as f64).sqrt());
    let clamp = |v: f64| v.clamp(0.0, 1.0);
    coarse
        .iter()
        .flat_map(|p| [(d, d), (-d, d), (d, -d), (-d, -d)].map(|(dx, dy)| Point::new(clamp(p.x + dx), clamp(p.y + dy))))
        .collect()
}

/// How an atlas entry is searched for ([`Budget::search`]).
///
/// ```
/// use jaggies::atlas::Budget;
/// use jaggies::progress::Quiet;
///
/// use jaggies::search::REFINEMENT;
///
/// let budget = Budget {
///     evaluations: 300,
///     seed: 1,
///     measure: Default::default(),
///     symmetry: Default::default(),
///     refinement: REFINEMENT,
///     start: Default::default(),
/// };
/// let entry = budget.search(8, None, &Quiet).unwrap();
/// assert!(budget.made(&entry));
/// assert_eq!(entry.verify().unwrap().value(), entry.value);
/// assert!(entry.value < 0.25);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Exact evaluations of the optimiser, per size.
    pub evaluations: usize,
    /// Seed of the start and of the optimiser.
    pub seed: u64,
    /// The measure.
    pub measure: Measure,
    /// The optimiser's symmetry (its default, [`Symmetry::Auto`], is the strongest).
    pub symmetry: Symmetry,
    /// The most evaluations of the optimiser's minimax refinement ([`Optimize::refinement`]; the
    /// default is [`crate::search::REFINEMENT`]).
    pub refinement: usize,
    /// Where the search starts.
    pub start: Start,
}

impl Budget {
    /// The entry's `method`: what [`Budget::search`] does for the measure.
    pub fn method(&self) -> String {
        let optimiser = match (self.measure, self.symmetry) {
            (m, _) if m.is_smooth() => "projected Adam descent".to_string(),
            (Measure::HalfPlane, s) if s != Symmetry::None => {
                format!("symmetric annealing, symmetry {s}, 4 chains, quick rejection, free polish")
            }
            _ => "simulated annealing, 4 chains".to_string(),
        };
        let refinement = if self.refines() { ", minimax refinement" } else { "" };
        let start = match self.start {
            Start::Cmj => format!("best of {START_CANDIDATES} cmj"),
            Start::Split => "the entry for n/4 points split in fours".to_string(),
        };
        format!("{start}, then optimize ({optimiser}{refinement})")
    }

    /// The entry's `budget`: what was spent (at most, for the refinement, which stops when it
    /// converges).
    pub fn spent(&self) -> String {
        let refinement = if self.refines() {
            format!(", then at most {} of minimax refinement", self.refinement)
        } else {
            String::new()
        };
        match self.start {
            Start::Cmj => format!("{START_CANDIDATES} + {} evaluations{refinement}", self.evaluations),
            Start::Split => format!("{} evaluations{refinement}", self.evaluations),
        }
    }

    /// The options of `jaggies atlas build` that reproduce this budget.
    pub fn options(&self) -> String {
        let symmetry = match self.symmetry {
            Symmetry::Auto => String::new(),
            s => format!(" --symmetry {s}"),
        };
        let refinement = match self.refinement {
            crate::search::REFINEMENT => String::new(),
            r => format!(" --refinement {r}"),
        };
        let start = match self.start {
            Start::Cmj => String::new(),
            s => format!(" --start {s}"),
        };
        format!(
            "--measure {} --budget {} --seed {}{symmetry}{refinement}{start}",
            self.measure, self.evaluations, self.seed
        )
    }

    /// The most evaluations a search spends: the progress it reports for one size.
    pub fn most_evaluations(&self) -> usize {
        let start = if self.start == Start::Cmj { START_CANDIDATES } else { 0 };
        start + self.evaluations + if self.refines() { self.refinement } else { 0 }
    }

    /// Whether the optimiser refines its best set: the half-plane measure, with a refinement.
    fn refines(&self) -> bool {
        self.measure == Measure::HalfPlane && self.refinement > 0
    }

    /// Whether `entry` came from this budget (method, spending and seed): a rebuild skips it.
    pub fn made(&self, entry: &Entry) -> bool {
        entry.method.contains(&self.method()) && entry.budget == self.spent() && entry.seed == self.seed
    }

    /// The entry this budget finds for `n` points, its claims a fresh evaluation of its points:
    /// [`Budget::entry`] of [`Budget::optimised`]. `coarse` is the entry for `n/4` points, which
    /// a [`Start::Split`] needs (and the other starts ignore). Progress is in evaluations: the
    /// start's ([`START_CANDIDATES`] for `cmj`), then the optimiser's.
    pub fn search(&self, n: usize, coarse: Option<&Entry>, progress: &dyn Progress) -> Result<Entry, Error> {
        let mut entry = self.entry(self.optimised(n, coarse, progress)?)?;
        if let (Start::Split, Some(coarse)) = (self.start, coarse) {
            // The command reproduces the entry only while the coarse entry is this one: say which.
            entry.method.push_str(&format!("{SPLIT_FROM}{}{SPLIT_VALUE}{}", coarse.n(), coarse.value));
        }
        Ok(entry)
    }

    /// The set the search starts from (see [`Start`]); `coarse` as for [`Budget::search`].
    pub fn start_set(&self, n: usize, coarse: Option<&Entry>, progress: &dyn Progress) -> Result<SampleSet, Error> {
        match self.start {
            Start::Cmj => {
                let best = BestOf {
                    kind: Kind::Cmj,
                    n,
                    candidates: START_CANDIDATES,
                    seed: self.seed,
                    threads: None,
                    measure: self.measure,
                }
                .run(progress)?;
                Ok(SampleSet::new(best.points)?)
            }
            Start::Split => {
                let refuse = |message: String| Error::InvalidArgument { name: "start", message };
                if n % 4 != 0 {
                    return Err(refuse(format!("a split start needs n divisible by 4, not n = {n}")));
                }
                match coarse {
                    Some(entry) if entry.n() == n / 4 && entry.measure == self.measure => {
                        Ok(SampleSet::new(split(&entry.points))?)
                    }
                    _ => Err(refuse(format!(
                        "a split start for n = {n} needs the {} entry for {} points",
                        self.measure,
                        n / 4
                    ))),
                }
            }
        }
    }

    /// The optimiser's set for `n` points: [`Budget::start_set`], optimised with the budget's
    /// seed.
    pub fn optimised(&self, n: usize, coarse: Option<&Entry>, progress: &dyn Progress) -> Result<Vec<Point>, Error> {
        let start = self.start_set(n, coarse, progress)?;
        let found = Optimize {
            evaluations: self.evaluations,
            seed: self.seed,
            threads: None,
            measure: self.measure,
            symmetry: self.symmetry,
            refinement: self.refinement,
        }
        .run(&start, progress)?;
        Ok(found.points)
    }

    /// The entry for the set [`Budget::optimised`] found, or the grid where the grid is better.
    pub fn entry(&self, optimised: Vec<Point>) -> Result<Entry, Error> {
        let n = optimised.len();
        let command = format!("jaggies atlas build --sizes {n} {}", self.options());
        let entry = Entry::new(optimised, self.measure, self.method(), self.spent(), self.seed, command.clone())?;
        // The grid is optimal or nearly so for the smallest sizes, where annealing from random
        // starts may not reach it: an entry is never worse than the grid.
        let grid = Entry::new(
            generate(Kind::Grid, n, 0)?.into_points(),
            self.measure,
            format!("the grid (better than {})", self.method()),
            self.spent(),
            self.seed,
            command,
        )?;
        Ok(if grid.improves_on(&entry) { grid } else { entry })
    }
}

/// A `p/q` as an exact rational: its numerator and its positive denominator.
fn parse_ratio(text: &str) -> Option<(num_bigint::BigInt, num_bigint::BigInt)> {
    let (p, q) = text.split_once('/')?;
    let (p, q): (num_bigint::BigInt, num_bigint::BigInt) = (p.trim().parse().ok()?, q.trim().parse().ok()?);
    (q > num_bigint::BigInt::from(0)).then_some((p, q))
}

fn one_line(text: &str) -> String {
    text.replace(['\n', '\r'], " ")
}

/// What a split-start entry's method says before the coarse entry's size ([`Budget::search`]
/// writes it, [`Entry::split_from`] reads it back).
const SPLIT_FROM: &str = "; the start split the ";
/// What it says between the coarse entry's size and its value.
const SPLIT_VALUE: &str = "-point entry of value ";

/// The entry's file name inside an atlas directory: `halfplane/n016.txt`.
pub fn file_name(measure: Measure, n: usize) -> String {
    format!("{measure}/n{n:03}.txt")
}

/// Symmetry `s` (0..8) of the square applied to `p`: a transposition (`s & 4`) then mirrors
/// `x ↦ 1 − x` (`s & 1`) and `y ↦ 1 − y` (`s & 2`). The half-plane discrepancy is invariant under
/// all eight, up to the rounding of `1 − x` (exact for coordinates of at least ½, within half an
/// ulp otherwise): a mirrored set is evaluated afresh, never assumed equal.
pub fn symmetry(s: u8, p: Point) -> Point {
    let flip = |v: f64| 1.0 - v;
    let (x, y) = if s & 4 != 0 { (p.y, p.x) } else { (p.x, p.y) };
    let x = if s & 1 != 0 { flip(x) } else { x };
    let y = if s & 2 != 0 { flip(y) } else { y };
    Point::new(x, y)
}
