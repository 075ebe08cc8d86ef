//! `jaggies search` (best of K by exact discrepancy, or another measure) and `jaggies optimize`.

use crate::args::{check_n, kind_parser, SeedArg};
use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{print_json, println, OutputFile};
use crate::progress;
use clap::builder::TypedValueParser;
use jaggies::sampling::{generate, Kind};
use jaggies::search::{BestOf, Found, Optimize, Symmetry};
use jaggies::text::format_points;
use jaggies::SampleSet;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// The seed and the outputs, shared by search and optimize.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub seed: SeedArg,
    /// Write the resulting set to this file (atomically), with its exact discrepancy in a comment.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print a JSON object with the discrepancy, the points and the witness.
    #[arg(long)]
    pub json: bool,
    /// The measure to minimise: halfplane (exact), random-edge, star (exact), l2-star, cd, wd, md.
    /// The smooth ones (random-edge and scipy's L2 family) are optimised along their gradients.
    #[arg(long, value_parser = crate::commands::discrepancy::measure_parser(), default_value = "halfplane")]
    pub measure: jaggies::Measure,
}

#[derive(clap::Args, Debug)]
pub struct SearchArgs {
    /// The pattern to draw candidates from.
    #[arg(long, value_parser = kind_parser())]
    pub kind: Kind,
    /// Number of points.
    #[arg(short, long)]
    pub n: usize,
    /// Number of candidate sets (at least 1); each is evaluated exactly.
    #[arg(long)]
    pub candidates: usize,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(clap::Args, Debug)]
pub struct OptimizeArgs {
    /// Number of points (with --kind), or a check on --start.
    #[arg(short, long)]
    pub n: Option<usize>,
    /// Start from this set (any valid sample set: points of [0, 1]²).
    #[arg(long, conflicts_with = "kind")]
    pub start: Option<PathBuf>,
    /// Start from a set of this pattern (drawn with --seed).
    #[arg(long, value_parser = kind_parser())]
    pub kind: Option<Kind>,
    /// Exact evaluations of the annealing (at least 1); the refinement's come on top.
    #[arg(long)]
    pub evaluations: usize,
    /// The rotation symmetry the annealing keeps: auto (a portfolio of quarter-turn, half-turn
    /// and free chains; the strongest), none (the plain annealing), half-turn, quarter-turn.
    #[arg(long, default_value = "auto", value_parser = symmetry_parser())]
    pub symmetry: Symmetry,
    /// At most this many more exact evaluations, after the annealing, for the minimax refinement
    /// of the best set (the half-plane measure; it stops when it converges); 0 for none. Each
    /// step also solves a linear program: about 0.01 s at n = 64, 0.2 s at 256, 1 s at 1,000.
    #[arg(long, default_value_t = jaggies::search::REFINEMENT)]
    pub refinement: usize,
    #[command(flatten)]
    pub run: RunArgs,
}

/// `--symmetry`: one of [`Symmetry::ALL`] by name.
pub fn symmetry_parser() -> impl clap::builder::TypedValueParser<Value = Symmetry> {
    clap::builder::PossibleValuesParser::new(Symmetry::ALL.map(Symmetry::name))
        .map(|s| s.parse::<Symmetry>().expect("one of the possible values"))
}

fn report(
    found: &Found,
    what: &str,
    extra: serde_json::Value,
    run: &RunArgs,
    out: Option<OutputFile>,
    seconds: f64,
) -> Result<()> {
    let value = found.value().to_string();
    if let Some(file) = out {
        let halfplane =
            format!("exact half-plane discrepancy {} = {}", found.discrepancy.value, found.discrepancy.exact());
        let comment = match found.measured {
            jaggies::Measured::HalfPlane(_) => format!("{what}: {halfplane}"),
            jaggies::Measured::Star(s) => {
                format!("{what}: exact star discrepancy {value} = {}; {halfplane}", s.exact())
            }
            m => format!("{what}: {} {value}; {halfplane}", m.measure()),
        };
        file.write(format_points(&found.points, Some(&comment)).as_bytes())?;
    }
    if run.json {
        let mut object = serde_json::to_value(found).expect("a result serialises");
        object["seconds"] = json!(seconds);
        if let (Some(o), Some(e)) = (object.as_object_mut(), extra.as_object()) {
            o.extend(e.clone());
        }
        print_json(&object)
    } else {
        println(&value)
    }
}

pub fn run_search(args: &SearchArgs) -> Result<()> {
    check_n(args.n)?;
    if args.candidates == 0 {
        return Err(input("--candidates: at least one candidate"));
    }
    let out = args.run.out.as_deref().map(OutputFile::prepare).transpose()?;
    let start = Instant::now();
    let bar = progress::bar(args.candidates as u64, &format!("best of {} {} sets", args.candidates, args.kind));
    let seed = args.run.seed.seed;
    let found = BestOf {
        kind: args.kind,
        n: args.n,
        candidates: args.candidates,
        seed,
        threads: None,
        measure: args.run.measure,
    }
    .run(&bar)?;
    bar.finish_and_clear();
    let what = format!("best of {} {} sets of {} points, seed {seed}", args.candidates, args.kind, args.n);
    let extra = json!({ "kind": args.kind.name(), "candidates": args.candidates, "seed": seed });
    report(&found, &what, extra, &args.run, out, start.elapsed().as_secs_f64())
}

pub fn run_optimize(args: &OptimizeArgs) -> Result<()> {
    if args.evaluations == 0 {
        return Err(input("--evaluations: at least one evaluation"));
    }
    let seed = args.run.seed.seed;
    let (start_points, origin): (SampleSet, String) = match (&args.start, args.kind) {
        (Some(path), _) => {
            let set = read_sample_set(Some(path))?;
            if let Some(n) = args.n {
                if n != set.len() {
                    return Err(input(format!("-n {n}, but {} holds {} points", path.display(), set.len())));
                }
            }
            (set, path.display().to_string())
        }
        (None, Some(kind)) => {
            let n = args.n.ok_or_else(|| input("-n is needed with --kind"))?;
            check_n(n)?;
            (generate(kind, n, seed)?, format!("{kind}"))
        }
        (None, None) => return Err(input("give a start: --start FILE or --kind KIND")),
    };
    let out = args.run.out.as_deref().map(OutputFile::prepare).transpose()?;
    let start = Instant::now();
    let refinement = if args.run.measure == jaggies::Measure::HalfPlane { args.refinement } else { 0 };
    let bar = progress::bar((args.evaluations + refinement) as u64, "optimising");
    let found = Optimize {
        evaluations: args.evaluations,
        seed,
        threads: None,
        measure: args.run.measure,
        symmetry: args.symmetry,
        refinement: args.refinement,
    }
    .run(&start_points, &bar)?;
    bar.finish_and_clear();
    let what = format!(
        "optimised from {origin} with {} evaluations, seed {seed}, symmetry {}",
        found.evaluations, args.symmetry
    );
    let extra =
        json!({ "start": origin, "seed": seed, "symmetry": args.symmetry.name(), "refinement": args.refinement });
    report(&found, &what, extra, &args.run, out, start.elapsed().as_secs_f64())
}
