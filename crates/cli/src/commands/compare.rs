//! `jaggies compare`: every pattern, best-of-K and optimised sets, by exact discrepancy, for a range
//! of sizes (the studies crate's [`Comparison`]); Markdown, CSV and JSON tables and a log-log plot.

use crate::error::Result;
use crate::output::print;
use crate::progress;
use jaggies_studies::compare::Comparison;
use jaggies_studies::figures::painter::Format;
use std::path::PathBuf;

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
    /// The measure to compare by (and to search and optimise on): halfplane, random-edge, star,
    /// l2-star, cd, wd, md.
    #[arg(long, value_parser = crate::commands::discrepancy::measure_parser(), default_value = "halfplane")]
    pub measure: jaggies::Measure,
}

pub fn run(args: &Args) -> Result<()> {
    // `threads: None`: the whole command already runs on `--threads`.
    let comparison = Comparison {
        sizes: args.sizes.clone(),
        seeds: args.seeds,
        candidates: args.candidates,
        search_seeds: args.search_seeds,
        threads: None,
        measure: args.measure,
    };
    // Every output is checked before the work, and written atomically after it.
    // The half-plane comparison is `patterns.*`; another measure's `patterns-<measure>.*`, beside it.
    let stem = match args.measure {
        jaggies::Measure::HalfPlane => "patterns".to_string(),
        m => format!("patterns-{m}"),
    };
    let names: Vec<String> = ["png", "md", "csv", "json"].iter().map(|e| format!("{stem}.{e}")).collect();
    let outputs = crate::output::prepare_in(&args.out, &names)?;
    let bar = progress::bar(comparison.units(), "comparing patterns");
    let table = comparison.run(&bar)?;
    bar.finish_and_clear();
    let sizes = args.sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(",");
    let measure = match args.measure {
        jaggies::Measure::HalfPlane => String::new(),
        m => format!(" --measure {m}"),
    };
    let command = format!(
        "jaggies compare --out {} --sizes {sizes} --seeds {} --candidates {} --search-seeds {}{measure}",
        args.out.display(),
        args.seeds,
        args.candidates,
        args.search_seeds
    );
    let md = table.markdown(&command, &format!("{stem}.png"));
    let json = serde_json::to_string_pretty(&table.json()).expect("JSON of numbers and strings");
    let png = table.plot(Format::Png);
    for (file, bytes) in outputs.into_iter().zip([&png[..], md.as_bytes(), table.csv().as_bytes(), json.as_bytes()]) {
        file.write(bytes)?;
    }
    print(&md)?;
    eprintln!("wrote {}/{stem}.{{md,csv,json,png}} in {:.1} s", args.out.display(), table.seconds);
    Ok(())
}
