//! `jaggies compare`: every pattern, best-of-K and optimised sets, by exact discrepancy, for a range
//! of sizes; Markdown, CSV and JSON tables and a log-log plot.

use crate::commands::plot::render;
use crate::error::{input, Result};
use crate::figures::loglog::{self, Series, PALETTE};
use crate::output::{print, OutputFile};
use crate::progress;
use jaggies::sampling::{generate, Kind};
use jaggies::search::{best_of, optimize};
use jaggies::text::format_significant;
use jaggies::Evaluator;
use jaggies_raster::Rgb;
use rayon::prelude::*;
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory for patterns.md, patterns.csv, patterns.json and patterns.png.
    #[arg(long, default_value = "compare-out")]
    pub out: PathBuf,
    /// Numbers of points.
    #[arg(long, value_delimiter = ',', default_value = "4,9,16,25,36,49,64,256")]
    pub sizes: Vec<usize>,
    /// Seeds per random generator.
    #[arg(long, default_value_t = 32)]
    pub seeds: u64,
    /// K of best-of-K; the optimiser gets the same number of exact evaluations.
    #[arg(long, default_value_t = 2048)]
    pub candidates: usize,
    /// Runs (seeds) of best-of-K and of the optimiser.
    #[arg(long, default_value_t = 4)]
    pub search_seeds: u64,
}

/// One row of the table at one size: a pattern's discrepancies over its runs.
#[derive(Clone, Debug)]
struct Cell {
    values: Vec<f64>,
}

impl Cell {
    fn mean(&self) -> f64 {
        self.values.iter().sum::<f64>() / self.values.len() as f64
    }
    fn min(&self) -> f64 {
        self.values.iter().cloned().fold(f64::INFINITY, f64::min)
    }
    fn max(&self) -> f64 {
        self.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    }
}

struct Row {
    name: String,
    note: String,
    cells: Vec<Cell>,
}

pub fn run(args: &Args) -> Result<()> {
    if args.sizes.is_empty() || args.sizes.contains(&0) {
        return Err(input("--sizes: a list of positive numbers of points"));
    }
    if args.seeds == 0 || args.search_seeds == 0 || args.candidates == 0 {
        return Err(input("--seeds, --search-seeds and --candidates must be positive"));
    }
    std::fs::create_dir_all(&args.out).map_err(|e| input(format!("{}: cannot create: {e}", args.out.display())))?;
    // Every output is checked before the work, and written atomically after it.
    let outputs: Vec<OutputFile> = ["patterns.png", "patterns.md", "patterns.csv", "patterns.json"]
        .iter()
        .map(|name| OutputFile::prepare(&args.out.join(name)))
        .collect::<Result<_>>()?;
    let started = Instant::now();
    let k = args.candidates;
    let searches = 3 * args.search_seeds as usize * k;
    let total = args.sizes.len() * (Kind::ALL.len() * args.seeds as usize + searches);
    let bar = progress::bar(total as u64, "comparing patterns");
    let tick = |count: usize| bar.inc(count as u64);

    let mut rows: Vec<Row> = Kind::ALL
        .iter()
        .map(|kind| Row {
            name: kind.name().to_string(),
            note: if kind.is_random() { format!("{} seeds", args.seeds) } else { "deterministic".into() },
            cells: Vec::new(),
        })
        .collect();
    let searched = [
        (format!("best of {k} jittered"), format!("{} runs", args.search_seeds)),
        (format!("optimised from jittered, {k} evaluations"), format!("{} runs", args.search_seeds)),
        (format!("optimised from grid, {k} evaluations"), format!("{} runs", args.search_seeds)),
    ];
    rows.extend(searched.iter().map(|(name, note)| Row { name: name.clone(), note: note.clone(), cells: Vec::new() }));

    for &n in &args.sizes {
        // Every generator, every seed: independent exact evaluations, in parallel.
        let jobs: Vec<(usize, u64)> = (0..Kind::ALL.len())
            .flat_map(|i| {
                let runs = if Kind::ALL[i].is_random() { args.seeds } else { 1 };
                (0..runs).map(move |s| (i, s))
            })
            .collect();
        let values: Vec<(usize, f64)> = jobs
            .par_iter()
            .map_init(Evaluator::new, |evaluator, &(i, seed)| {
                let v = evaluator.evaluate_points(&generate(Kind::ALL[i], n, seed)).value;
                tick(if Kind::ALL[i].is_random() { 1 } else { args.seeds as usize });
                (i, v)
            })
            .collect();
        for (i, row) in rows.iter_mut().take(Kind::ALL.len()).enumerate() {
            row.cells.push(Cell { values: values.iter().filter(|(j, _)| *j == i).map(|&(_, v)| v).collect() });
        }
        let mut best = Vec::new();
        let mut from_jittered = Vec::new();
        let mut from_grid = Vec::new();
        for s in 0..args.search_seeds {
            best.push(best_of(Kind::Jittered, n, k, s, &tick).discrepancy.value);
            from_jittered.push(optimize(&generate(Kind::Jittered, n, s), k, s, &tick).discrepancy.value);
            from_grid.push(optimize(&generate(Kind::Grid, n, 0), k, s, &tick).discrepancy.value);
        }
        let base = Kind::ALL.len();
        rows[base].cells.push(Cell { values: best });
        rows[base + 1].cells.push(Cell { values: from_jittered });
        rows[base + 2].cells.push(Cell { values: from_grid });
    }
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();

    // Markdown: a self-contained document, regenerated with the numbers.
    let mut md = String::new();
    let sizes_text = args.sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(",");
    let _ = writeln!(md, "# Sample patterns by exact half-plane discrepancy\n");
    let _ = writeln!(
        md,
        "Generated by `jaggies compare --out {} --sizes {} --seeds {} --candidates {} --search-seeds {}` \
         ({:.0} s on 2 cores). Each cell is the exact half-plane discrepancy: the mean over the runs, \
         with the smallest and largest in parentheses. Random generators are drawn with seeds `0..{}`; \
         best-of-K draws K jittered sets and keeps the best; the optimiser (simulated annealing on the exact \
         discrepancy, moves aimed at the witness half-plane) gets the same number of exact evaluations, K, \
         from one jittered set or from the grid. Lower is better.\n",
        args.out.display(),
        sizes_text,
        args.seeds,
        k,
        args.search_seeds,
        seconds,
        args.seeds
    );
    let _ = writeln!(md, "![discrepancy against n, log-log](patterns.png)\n");
    let _ = writeln!(md, "| pattern | runs |{}", args.sizes.iter().map(|n| format!(" n = {n} |")).collect::<String>());
    let _ = writeln!(md, "|---|---|{}", "---:|".repeat(args.sizes.len()));
    for row in &rows {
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
    let _ = write!(md, "| regular grid, theory: 1/(2√n) for square n | |");
    for &n in &args.sizes {
        let root = (n as f64).sqrt();
        if root.fract() == 0.0 {
            let _ = write!(md, " {} |", format_significant(1.0 / (2.0 * root), 4));
        } else {
            md.push_str(" |");
        }
    }
    md.push('\n');

    // The claims a reader checks first, computed from the table.
    let grid_row = 0;
    let jittered_row = Kind::ALL.iter().position(|&k| k == Kind::Jittered).expect("jittered is a kind");
    let base = Kind::ALL.len();
    let _ = writeln!(md, "\n## Checks\n");
    for (column, &n) in args.sizes.iter().enumerate() {
        let value = |row: usize| rows[row].cells[column].mean();
        let (optimised, best, typical, grid) = (value(base + 1), value(base), value(jittered_row), value(grid_row));
        let verdict = |ok: bool| if ok { "yes" } else { "**no**" };
        let _ = writeln!(
            md,
            "- n = {n}: optimised {} < best of {k} {} < typical jittered {}: {}; optimised below the grid ({}): {}.",
            format_significant(optimised, 4),
            format_significant(best, 4),
            format_significant(typical, 4),
            verdict(optimised < best && best < typical),
            format_significant(grid, 4),
            verdict(optimised < grid),
        );
    }

    // CSV and JSON.
    let mut csv = String::from("pattern,n,runs,mean,min,max\n");
    let mut entries = Vec::new();
    for row in &rows {
        for (cell, &n) in row.cells.iter().zip(&args.sizes) {
            let _ = writeln!(
                csv,
                "\"{}\",{},{},{:?},{:?},{:?}",
                row.name,
                n,
                cell.values.len(),
                cell.mean(),
                cell.min(),
                cell.max()
            );
            entries.push(json!({
                "pattern": row.name, "n": n, "runs": cell.values.len(),
                "mean": cell.mean(), "min": cell.min(), "max": cell.max(), "values": cell.values,
            }));
        }
    }
    let document = json!({
        "sizes": args.sizes, "seeds": args.seeds, "candidates": k, "search_seeds": args.search_seeds,
        "seconds": seconds, "rows": entries,
    });

    // The plot: the mean of each row against n.
    let series: Vec<Series> = rows
        .iter()
        .enumerate()
        .map(|(i, row)| Series {
            name: row.name.clone(),
            points: row.cells.iter().zip(&args.sizes).map(|(c, &n)| (n as f64, c.mean())).collect(),
            colour: Rgb::hex(PALETTE[i % PALETTE.len()]),
            dashed: i >= Kind::ALL.len(),
        })
        .collect();
    let png_path = args.out.join("patterns.png");
    let png = render(&png_path, loglog::WIDTH + 260.0, loglog::HEIGHT, |p| {
        loglog::draw(p, "exact half-plane discrepancy (mean over runs)", &series)
    })?;
    let json = serde_json::to_string_pretty(&document).expect("JSON");
    for (file, bytes) in outputs.into_iter().zip([&png[..], md.as_bytes(), csv.as_bytes(), json.as_bytes()]) {
        file.write(bytes)?;
    }
    print(&md)?;
    eprintln!("wrote {}/patterns.{{md,csv,json,png}} in {seconds:.1} s", args.out.display());
    Ok(())
}
