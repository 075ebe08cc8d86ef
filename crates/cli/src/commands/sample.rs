//! `jaggies sample`: print a pattern in the input format.

use crate::error::{input, Result};
use crate::output::write_atomically;
use jaggies::sampling::{generate, Kind};
use jaggies::text::format_points;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The pattern: grid, random, jittered, nrooks, multijitter, cmj, hammersley, halton,
    /// halton-scrambled, sobol, sobol-unscrambled, fibonacci, r2, poisson.
    #[arg(value_parser = parse_kind)]
    pub kind: Kind,
    /// Number of points.
    #[arg(short, long)]
    pub n: usize,
    /// Seed of the random choices (the same seed gives the same points, bit for bit).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the points to this file (atomically) instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn parse_kind(s: &str) -> std::result::Result<Kind, String> {
    s.parse()
}

/// `n` must be at least 1 and small enough to be useful.
pub fn check_n(n: usize) -> Result<()> {
    if n == 0 {
        return Err(input("-n: a pattern has at least one point"));
    }
    if n > 1 << 24 {
        return Err(input(format!("-n {n}: at most {} points", 1 << 24)));
    }
    Ok(())
}

pub fn run(args: &Args) -> Result<()> {
    check_n(args.n)?;
    let points = generate(args.kind, args.n, args.seed);
    let comment = format!("{} pattern, n = {}, seed = {}", args.kind, args.n, args.seed);
    let text = format_points(&points, Some(&comment));
    match &args.out {
        Some(path) => write_atomically(path, text.as_bytes()),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}
