//! `jaggies discrepancy`: the exact half-plane discrepancy of a sample set.

use crate::input::read_sample_set;
use crate::output::{parse_bytes, print_json, println, witness_json};
use crate::{error::Result, progress};
use clap::builder::TypedValueParser as _;
use jaggies::discrepancy::{angular, arrangement, brute, Algorithm};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The exact algorithm; all three give the same value and witness, bit for bit. angular:
    /// O(n² log n) time, O(n) memory; arrangement: O(n²) time and memory; brute: O(n³), the oracle.
    #[arg(long, value_parser = algorithm_parser(), default_value = "angular")]
    pub algorithm: Algorithm,
    /// Print a JSON object with the value, the exact rational, the witness half-plane and the time.
    #[arg(long)]
    pub json: bool,
    /// Memory the arrangement algorithm may use (bytes, or with K, M, G, T); it refuses sets that
    /// need more, or more than the machine has free.
    #[arg(long, value_parser = parse_bytes, default_value = "4G", value_name = "BYTES")]
    pub memory_limit: usize,
    /// The sample set: one point `x y` per line; `-` or nothing for standard input.
    pub file: Option<PathBuf>,
}

/// The algorithm names, listed in `--help`.
pub fn algorithm_parser() -> impl clap::builder::TypedValueParser<Value = Algorithm> {
    clap::builder::PossibleValuesParser::new(Algorithm::ALL.map(|a| a.name()))
        .map(|s| s.parse::<Algorithm>().expect("one of the possible values"))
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

pub fn run(args: &Args) -> Result<()> {
    let set = read_sample_set(args.file.as_deref())?;
    let n = set.len();
    if args.algorithm == Algorithm::Brute && brute_estimate_seconds(n) > 60.0 {
        eprintln!(
            "jaggies: warning: brute is O(n³): about {} for {n} points; angular gives the same exact result in O(n² log n)",
            human_seconds(brute_estimate_seconds(n))
        );
    }
    let start = Instant::now();
    let d = match args.algorithm {
        Algorithm::Brute => brute::discrepancy(&set),
        Algorithm::Angular if n >= PROGRESS_FROM => {
            let bar = progress::bar(n as u64, &format!("sweeping {n} points"));
            let d = angular::discrepancy_with_progress(&set, &bar)?;
            bar.finish_and_clear();
            d
        }
        Algorithm::Angular => angular::discrepancy(&set),
        Algorithm::Arrangement => {
            let bar = progress::bar(
                jaggies::sample_set::Distinct::new(set.points()).len() as u64,
                "building the arrangement",
            );
            let d = arrangement::discrepancy_with_progress(&set, args.memory_limit, &bar)?;
            bar.finish_and_clear();
            d
        }
    };
    let seconds = start.elapsed().as_secs_f64();
    if args.json {
        print_json(&json!({
            "n": d.n,
            "discrepancy": d.value,
            "exact": d.exact().to_string(),
            "algorithm": args.algorithm.name(),
            "witness": witness_json(&d),
            "seconds": seconds,
        }))
    } else {
        // The shortest text that reads back to the same double.
        println(&d.value.to_string())
    }
}
