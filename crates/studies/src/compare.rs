//! The comparison of every pattern, best-of-K and optimised sets by a measure (by default the exact
//! half-plane discrepancy), over a range of sizes: a [`Table`] that writes itself as Markdown, CSV,
//! JSON and a log-log plot.

use crate::figures::canvas::Rgb;
use crate::figures::loglog::{self, Series, PALETTE};
use crate::figures::painter::{draw_figure, Format};
use jaggies::discrepancy::Options;
use jaggies::measures::Measure;
use jaggies::progress::Progress;
use jaggies::sampling::{generate, Kind};
use jaggies::search::{BestOf, Optimize};
use jaggies::text::format_significant;
use jaggies::{Error, Evaluator};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

/// The comparison's settings.
///
/// ```
/// use jaggies_studies::compare::Comparison;
///
/// let comparison =
///     Comparison { sizes: vec![4, 16], seeds: 2, candidates: 8, search_seeds: 1, threads: None, measure: Default::default() };
/// let table = comparison.run(&jaggies::Quiet).unwrap();
/// let grid = table.rows.iter().find(|row| row.name == "grid").unwrap();
/// assert_eq!(grid.cells[0].values, [0.25]); // a 2 × 2 grid: a quarter of the pixel holds no point
/// assert!(table.markdown("jaggies compare", "patterns.png").contains("| grid |"));
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Comparison {
    /// Numbers of points.
    pub sizes: Vec<usize>,
    /// Seeds per random generator.
    pub seeds: u64,
    /// K of best-of-K; the optimiser gets the same number of exact evaluations.
    pub candidates: usize,
    /// Runs (seeds) of best-of-K and of the optimiser.
    pub search_seeds: u64,
    /// Threads to run on (`None`: the current rayon pool). The table does not depend on it.
    pub threads: Option<usize>,
    /// The measure every set is compared by (and the searches minimise).
    pub measure: Measure,
}

/// A pattern's discrepancies at one size, over its runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// The exact discrepancy of each run.
    pub values: Vec<f64>,
}

impl Cell {
    /// The mean over the runs.
    pub fn mean(&self) -> f64 {
        self.values.iter().sum::<f64>() / self.values.len() as f64
    }

    /// The smallest run.
    pub fn min(&self) -> f64 {
        self.values.iter().cloned().fold(f64::INFINITY, f64::min)
    }

    /// The largest run.
    pub fn max(&self) -> f64 {
        self.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// A row of the table: one pattern (or search) at every size.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The pattern.
    pub name: String,
    /// How many runs: `32 seeds`, `deterministic`, `4 runs`.
    pub note: String,
    /// Whether it is a searched (best-of-K or optimised) row.
    pub searched: bool,
    /// One cell per size.
    pub cells: Vec<Cell>,
}

/// What [`Comparison::run`] measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    /// What was compared.
    pub settings: Comparison,
    /// Seconds it took.
    pub seconds: f64,
    /// The threads it ran on.
    pub threads: usize,
    /// Every generator's row, then best-of-K, optimised from jittered, optimised from the grid.
    pub rows: Vec<Row>,
}

impl Comparison {
    /// The exact evaluations [`Comparison::run`] spends and reports.
    pub fn units(&self) -> u64 {
        let searches = 3 * self.search_seeds * self.candidates as u64;
        self.sizes.len() as u64 * (Kind::ALL.len() as u64 * self.seeds + searches)
    }

    /// Evaluates every pattern at every size, reporting each exact evaluation to `progress`.
    pub fn run(&self, progress: &dyn Progress) -> Result<Table, Error> {
        jaggies::parallel::with_threads(self.threads, || self.run_here(progress))?
    }

    fn run_here(&self, progress: &dyn Progress) -> Result<Table, Error> {
        if self.sizes.is_empty() || self.sizes.contains(&0) {
            return Err(Error::InvalidArgument {
                name: "sizes",
                message: "a list of positive numbers of points".into(),
            });
        }
        if self.seeds == 0 || self.search_seeds == 0 || self.candidates == 0 {
            return Err(Error::InvalidArgument {
                name: "seeds, search_seeds and candidates",
                message: "must be positive".into(),
            });
        }
        let started = std::time::Instant::now();
        let k = self.candidates;
        let mut rows: Vec<Row> = Kind::ALL
            .iter()
            .map(|kind| Row {
                name: kind.name().to_string(),
                note: if kind.is_random() { format!("{} seeds", self.seeds) } else { "deterministic".into() },
                searched: false,
                cells: Vec::new(),
            })
            .collect();
        for name in [
            format!("best of {k} jittered"),
            format!("optimised from jittered, {k} evaluations"),
            format!("optimised from grid, {k} evaluations"),
        ] {
            rows.push(Row { name, note: format!("{} runs", self.search_seeds), searched: true, cells: Vec::new() });
        }
        for &n in &self.sizes {
            // Every generator, every seed: independent exact evaluations, in parallel.
            let jobs: Vec<(usize, u64)> = (0..Kind::ALL.len())
                .flat_map(|i| (0..if Kind::ALL[i].is_random() { self.seeds } else { 1 }).map(move |s| (i, s)))
                .collect();
            let values: Vec<(usize, f64)> = jobs
                .par_iter()
                .map_init(Evaluator::new, |evaluator, &(i, seed)| {
                    let set = generate(Kind::ALL[i], n, seed)?;
                    let v = match self.measure {
                        Measure::HalfPlane => evaluator.evaluate(&set).value,
                        m => jaggies::measure(&set, m, &Options::default(), &jaggies::Quiet)?.value(),
                    };
                    // Deterministic kinds count for all the seeds they stand for.
                    let units = if Kind::ALL[i].is_random() { 1 } else { self.seeds };
                    if progress.advance(units) {
                        Ok((i, v))
                    } else {
                        Err(Error::Cancelled)
                    }
                })
                .collect::<Result<_, Error>>()?;
            for (i, row) in rows.iter_mut().take(Kind::ALL.len()).enumerate() {
                row.cells.push(Cell { values: values.iter().filter(|(j, _)| *j == i).map(|&(_, v)| v).collect() });
            }
            let (mut best, mut from_jittered, mut from_grid) = (Vec::new(), Vec::new(), Vec::new());
            for s in 0..self.search_seeds {
                let measure = self.measure;
                let optimize = Optimize {
                    evaluations: k,
                    seed: s,
                    threads: None,
                    measure,
                    symmetry: jaggies::search::Symmetry::None,
                    refinement: 0,
                };
                best.push(
                    BestOf { kind: Kind::Jittered, n, candidates: k, seed: s, threads: None, measure }.run(progress)?,
                );
                from_jittered.push(optimize.run(&generate(Kind::Jittered, n, s)?, progress)?);
                from_grid.push(optimize.run(&generate(Kind::Grid, n, 0)?, progress)?);
            }
            let base = Kind::ALL.len();
            for (offset, found) in [best, from_jittered, from_grid].into_iter().enumerate() {
                rows[base + offset].cells.push(Cell { values: found.iter().map(|f| f.value()).collect() });
            }
        }
        Ok(Table {
            settings: self.clone(),
            seconds: started.elapsed().as_secs_f64(),
            threads: rayon::current_num_threads(),
            rows,
        })
    }
}

impl Table {
    /// The table as a Markdown document, with the claims a reader checks first computed from it;
    /// `command` is how it was made, and `plot` the plot's file name.
    pub fn markdown(&self, command: &str, plot: &str) -> String {
        let mut md = String::new();
        let what = measure_words(self.settings.measure);
        let _ = writeln!(md, "# Sample patterns by {what}\n");
        let optimiser = if self.settings.measure.is_smooth() {
            "gradient descent (Adam, projected into the pixel) on the measure"
        } else {
            "simulated annealing on the exact measure, moves aimed at its witness"
        };
        let _ = writeln!(
            md,
            "Generated by `{command}` ({:.0} s on {} threads). Each cell is the {what}: the mean over the runs, with the \
             smallest and largest in parentheses. Random generators are drawn with seeds `0..{}`; best-of-K draws K \
             jittered sets and keeps the best; the optimiser ({optimiser}) gets the same number of evaluations, K, from \
             one jittered set or from the grid. Lower is better.\n",
            self.seconds, self.threads, self.settings.seeds
        );
        let _ = writeln!(md, "![discrepancy against n, log-log]({plot})\n");
        let _ = writeln!(
            md,
            "| pattern | runs |{}",
            self.settings.sizes.iter().map(|n| format!(" n = {n} |")).collect::<String>()
        );
        let _ = writeln!(md, "|---|---|{}", "---:|".repeat(self.settings.sizes.len()));
        for row in &self.rows {
            let _ = write!(md, "| {} | {} |", row.name, row.note);
            for cell in &row.cells {
                if cell.values.len() == 1 {
                    let _ = write!(md, " {} |", format_significant(cell.mean(), 4));
                } else {
                    let _ = write!(
                        md,
                        " {} ({}–{}) |",
                        format_significant(cell.mean(), 4),
                        format_significant(cell.min(), 3),
                        format_significant(cell.max(), 3)
                    );
                }
            }
            md.push('\n');
        }
        if self.settings.measure == Measure::HalfPlane {
            let _ = write!(md, "| regular grid, theory: 1/(2√n) for square n | |");
            for &n in &self.settings.sizes {
                let root = (n as f64).sqrt();
                if root.fract() == 0.0 {
                    let _ = write!(md, " {} |", format_significant(1.0 / (2.0 * root), 4));
                } else {
                    md.push_str(" |");
                }
            }
            md.push('\n');
        }
        let grid_row = self.rows.iter().position(|r| r.name == "grid").expect("the grid's row");
        let jittered_row = self.rows.iter().position(|r| r.name == "jittered").expect("the jittered row");
        let base = Kind::ALL.len();
        let _ = writeln!(md, "\n## Checks\n");
        for (column, &n) in self.settings.sizes.iter().enumerate() {
            let value = |row: usize| self.rows[row].cells[column].mean();
            let (optimised, best, typical, grid) = (value(base + 1), value(base), value(jittered_row), value(grid_row));
            let verdict = |ok: bool| if ok { "yes" } else { "**no**" };
            let _ = writeln!(
                md,
                "- n = {n}: optimised {} < best of {} {} < typical jittered {}: {}; optimised below the grid ({}): {}.",
                format_significant(optimised, 4),
                self.settings.candidates,
                format_significant(best, 4),
                format_significant(typical, 4),
                verdict(optimised < best && best < typical),
                format_significant(grid, 4),
                verdict(optimised < grid),
            );
        }
        md
    }

    /// The table as CSV: `pattern,n,runs,mean,min,max`, one line per row and size.
    pub fn csv(&self) -> String {
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(["pattern", "n", "runs", "mean", "min", "max"]).expect("writing to memory");
        for row in &self.rows {
            for (cell, &n) in row.cells.iter().zip(&self.settings.sizes) {
                let record = [
                    row.name.clone(),
                    n.to_string(),
                    cell.values.len().to_string(),
                    format!("{:?}", cell.mean()),
                    format!("{:?}", cell.min()),
                    format!("{:?}", cell.max()),
                ];
                writer.write_record(&record).expect("writing to memory");
            }
        }
        String::from_utf8(writer.into_inner().expect("writing to memory")).expect("CSV of UTF-8")
    }

    /// The table as JSON: the settings, and per row and size the runs' values and their summary.
    pub fn json(&self) -> serde_json::Value {
        let mut entries = Vec::new();
        for row in &self.rows {
            for (cell, &n) in row.cells.iter().zip(&self.settings.sizes) {
                entries.push(serde_json::json!({
                    "pattern": row.name, "n": n, "runs": cell.values.len(),
                    "mean": cell.mean(), "min": cell.min(), "max": cell.max(), "values": cell.values,
                }));
            }
        }
        serde_json::json!({
            "measure": self.settings.measure, "sizes": self.settings.sizes, "seeds": self.settings.seeds, "candidates": self.settings.candidates, "search_seeds": self.settings.search_seeds,
            "seconds": self.seconds, "rows": entries,
        })
    }

    /// The log-log plot of every row's mean against n.
    pub fn plot(&self, format: Format) -> Vec<u8> {
        let series: Vec<Series> = self
            .rows
            .iter()
            .enumerate()
            .map(|(i, row)| Series {
                name: row.name.clone(),
                points: row.cells.iter().zip(&self.settings.sizes).map(|(c, &n)| (n as f64, c.mean())).collect(),
                colour: Rgb::hex(PALETTE[i % PALETTE.len()]),
                dashed: row.searched,
            })
            .collect();
        draw_figure(format, loglog::WIDTH + 260.0, loglog::HEIGHT, |p| {
            loglog::draw(
                p,
                &format!("{} (mean over runs)", measure_words(self.settings.measure)),
                self.settings.measure.name(),
                &series,
            )
        })
    }
}

/// A measure in words, for titles.
pub fn measure_words(measure: Measure) -> String {
    match measure {
        Measure::HalfPlane => "exact half-plane discrepancy".into(),
        Measure::RandomEdge => "random-edge discrepancy (RMS error over random edges)".into(),
        Measure::Star => "exact star discrepancy".into(),
        m if m.squared() => format!("{} discrepancy, squared as scipy returns it", m.scipy_name().unwrap_or(m.name())),
        m => format!("{} discrepancy", m.scipy_name().unwrap_or(m.name())),
    }
}
