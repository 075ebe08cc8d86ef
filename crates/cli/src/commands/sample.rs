//! `jaggies sample`: print a pattern in the input format.

use crate::args::{check_n, kind_parser, SeedArg};
use crate::error::Result;
use crate::output::{print, OutputFile};
use jaggies::sampling::{generate, Kind};
use jaggies::text::format_points;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The pattern.
    #[arg(value_parser = kind_parser())]
    pub kind: Kind,
    /// Number of points, 1 to 16,777,216.
    #[arg(short, long)]
    pub n: usize,
    #[command(flatten)]
    pub seed: SeedArg,
    /// Write the points to this file (atomically) instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    check_n(args.n)?;
    let out = args.out.as_deref().map(OutputFile::prepare).transpose()?;
    // Large patterns take seconds (a million poisson points: about 26 s): say so.
    let spinner =
        (args.n >= 100_000).then(|| crate::progress::spinner(&format!("generating {} {} points", args.n, args.kind)));
    let points = generate(args.kind, args.n, args.seed.seed)?;
    if let Some(s) = spinner {
        s.finish_and_clear();
    }
    let comment = format!("{} pattern, n = {}, seed = {}", args.kind, args.n, args.seed.seed);
    let text = format_points(points.points(), Some(&comment));
    match out {
        Some(file) => file.write(text.as_bytes()),
        None => print(&text),
    }
}
