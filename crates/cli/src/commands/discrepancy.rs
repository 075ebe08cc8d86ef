//! `jaggies discrepancy`: the exact half-plane discrepancy of a sample set.

use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{parse_bytes, witness_json};
use jaggies::discrepancy::{angular, arrangement, brute, Algorithm};
use jaggies::text::format_significant;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The exact algorithm (default: the fastest).
    #[arg(long, value_parser = parse_algorithm, default_value = "angular")]
    pub algorithm: Algorithm,
    /// Print a JSON object with the value, the witness half-plane and the time taken.
    #[arg(long)]
    pub json: bool,
    /// Memory the `arrangement` algorithm may use (bytes, or with K, M, G, T); it refuses larger sets.
    #[arg(long, value_parser = parse_bytes, default_value = "4G")]
    pub memory_limit: usize,
    /// The sample set: one point `x y` per line; `-` or nothing for standard input.
    pub file: Option<PathBuf>,
}

pub fn parse_algorithm(s: &str) -> std::result::Result<Algorithm, String> {
    s.parse()
}

pub fn run(args: &Args) -> Result<()> {
    let set = read_sample_set(args.file.as_deref())?;
    let start = Instant::now();
    let d = match args.algorithm {
        Algorithm::Brute => brute::discrepancy(&set),
        Algorithm::Angular => angular::discrepancy(&set),
        Algorithm::Arrangement => {
            arrangement::discrepancy(&set, args.memory_limit).map_err(|e| input(e.to_string()))?
        }
    };
    let seconds = start.elapsed().as_secs_f64();
    if args.json {
        let out = json!({
            "n": d.n,
            "discrepancy": d.value,
            "algorithm": args.algorithm.name(),
            "witness": witness_json(&d),
            "seconds": seconds,
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("JSON of numbers and strings"));
    } else {
        println!("{}", format_significant(d.value, 17));
    }
    Ok(())
}
