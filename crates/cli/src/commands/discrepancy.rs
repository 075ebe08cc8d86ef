//! `jaggies discrepancy`: the exact half-plane discrepancy of a sample set, or another measure.

use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{parse_bytes, print_json, println};
use crate::progress;
use clap::builder::TypedValueParser as _;
use jaggies::measures::{measure, Measure, Measured};
use jaggies::{Algorithm, Options};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The exact algorithm; all four give the same value and witness, bit for bit. angular:
    /// O(n² log n) time, O(n) memory, skipping the centres it can bound; arrangement: O(n²) time and
    /// memory (past --memory-limit, its levels come from the sweep); sweep: the topological sweep,
    /// O(n²) time, O(n) memory; brute: O(n³), the oracle. (Default angular; only for --measure
    /// halfplane.)
    #[arg(long, value_parser = algorithm_parser())]
    pub algorithm: Option<Algorithm>,
    /// The measure: halfplane (exact), random-edge (RMS error over random edges), star (exact),
    /// l2-star, cd, wd, md (scipy.stats.qmc.discrepancy's; cd, wd and md squared, as scipy's).
    #[arg(long, value_parser = measure_parser(), default_value = "halfplane")]
    pub measure: Measure,
    /// Print a JSON object with the value, the exact rational, the witness half-plane and the time.
    #[arg(long)]
    pub json: bool,
    /// Sweep only these centres (distinct points, in lexicographic order): `a..b`, or `a..` to the
    /// end. Needs --partial; `jaggies merge` combines the partials.
    #[arg(long, value_name = "A..B", requires = "partial")]
    pub centres: Option<String>,
    /// Write the partial result of --centres (JSON) to this file, for `jaggies merge`.
    #[arg(long, value_name = "FILE", requires = "centres")]
    pub partial: Option<PathBuf>,
    /// Memory the arrangement algorithm may use (bytes, or with K, M, G, T); it refuses sets that
    /// need more, or more than the machine has free.
    #[arg(long, value_parser = parse_bytes, default_value = "4G", value_name = "BYTES")]
    pub memory_limit: usize,
    /// The sample set: one point `x y` per line; `-` or nothing for standard input.
    pub file: Option<PathBuf>,
}

/// The algorithm names, listed in `--help`.
pub fn algorithm_parser() -> impl clap::builder::TypedValueParser<Value = Algorithm> {
    clap::builder::PossibleValuesParser::new(Algorithm::NAMES)
        .map(|s| s.parse::<Algorithm>().expect("one of the possible values"))
}

/// The measure names, listed in `--help`.
pub fn measure_parser() -> impl clap::builder::TypedValueParser<Value = Measure> {
    clap::builder::PossibleValuesParser::new(Measure::NAMES)
        .map(|s| s.parse::<Measure>().expect("one of the possible values"))
}

/// Above this many points a sweep shows a progress bar (on a terminal).
const PROGRESS_FROM: usize = 20_000;

/// The brute force's time, from its measured speed (25 ms at 256 points, O(n³)).
fn brute_estimate_seconds(n: usize) -> f64 {
    0.025 * (n as f64 / 256.0).powi(3)
}

/// A duration for people.
pub fn human_seconds(s: f64) -> String {
    match s {
        s if s < 120.0 => format!("{s:.0} s"),
        s if s < 7200.0 => format!("{:.0} minutes", s / 60.0),
        s if s < 2.0 * 86400.0 => format!("{:.0} hours", s / 3600.0),
        s if s < 2.0 * 365.0 * 86400.0 => format!("{:.0} days", s / 86400.0),
        s => format!("{:.0} years", s / (365.0 * 86400.0)),
    }
}

/// `a..b` or `a..` as a range of centres (`end` for the latter).
fn parse_centres(text: &str, end: usize) -> Result<std::ops::Range<usize>> {
    let bad =
        || input(format!("--centres: '{text}' is not a range such as 0..100 or 100.. (the set has {end} centres)"));
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    let a: usize = a.trim().parse().map_err(|_| bad())?;
    let b: usize = if b.trim().is_empty() { end } else { b.trim().parse().map_err(|_| bad())? };
    Ok(a..b)
}

fn run_partial(args: &Args, centres: &str, out: &std::path::Path) -> Result<()> {
    if args.measure != Measure::HalfPlane || args.algorithm.is_some_and(|a| a != Algorithm::Angular) {
        return Err(input(
            "--centres splits the angular sweep of the half-plane discrepancy: no --measure or --algorithm",
        ));
    }
    let file = crate::output::OutputFile::prepare(out)?;
    let set = read_sample_set(args.file.as_deref())?;
    let range = parse_centres(centres, jaggies::discrepancy::partial::centres(&set))?;
    let bar = progress::bar(set.len() as u64, &format!("centres {}..{}", range.start, range.end));
    let partial = jaggies::discrepancy::partial::partial(&set, range, &bar)?;
    bar.finish_and_clear();
    file.write(serde_json::to_string(&partial).expect("a partial serialises").as_bytes())
}

pub fn run(args: &Args) -> Result<()> {
    if let (Some(centres), Some(out)) = (&args.centres, &args.partial) {
        return run_partial(args, centres, out);
    }
    if args.algorithm.is_some() && args.measure != Measure::HalfPlane {
        return Err(crate::error::input(format!(
            "--algorithm chooses how the half-plane discrepancy is computed: it does not apply to --measure {}",
            args.measure
        )));
    }
    let algorithm = args.algorithm.unwrap_or(Algorithm::Angular);
    let set = read_sample_set(args.file.as_deref())?;
    let n = set.len();
    if args.measure == Measure::HalfPlane && algorithm == Algorithm::Brute && brute_estimate_seconds(n) > 60.0 {
        eprintln!(
            "jaggies: warning: brute is O(n³): about {} for {n} points; angular gives the same exact result in O(n² log n)",
            human_seconds(brute_estimate_seconds(n))
        );
    }
    let start = Instant::now();
    let options = Options { algorithm, memory_limit: args.memory_limit, threads: None };
    // Long runs show a bar: the arrangement and the sweep always (O(n²) memory, or one thread), the
    // rest from 20,000 points.
    let long = (args.measure == Measure::HalfPlane && matches!(algorithm, Algorithm::Arrangement | Algorithm::Sweep))
        || n >= PROGRESS_FROM;
    let result = if long {
        let what = if args.measure == Measure::HalfPlane { algorithm.name() } else { args.measure.name() };
        let bar = progress::bar(args.measure.progress_units(&set), &format!("{what} on {n} points"));
        let d = measure(&set, args.measure, &options, &bar)?;
        bar.finish_and_clear();
        d
    } else {
        measure(&set, args.measure, &options, &jaggies::Quiet)?
    };
    let seconds = start.elapsed().as_secs_f64();
    if args.json {
        let mut object = serde_json::to_value(result).expect("a result serialises");
        if let Measured::HalfPlane(_) = result {
            object["algorithm"] = json!(algorithm.name());
        }
        object["seconds"] = json!(seconds);
        print_json(&object)
    } else {
        // The shortest text that reads back to the same double.
        println(&result.value().to_string())
    }
}
