//! `jaggies study`: which measure predicts the pixel errors on edges (the studies crate's
//! `predict`): `measures.md`, `measures.json` and `measures.png`.

use crate::error::Result;
use crate::output::print;
use crate::progress;
use jaggies_studies::figures::painter::Format;
use jaggies_studies::predict::Study;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory for measures.md, measures.json and measures.png.
    #[arg(long, default_value = "study-out")]
    pub out: PathBuf,
    /// Numbers of points.
    #[arg(long, value_delimiter = ',', default_value = "16,64,256")]
    pub sizes: Vec<usize>,
    /// Seeds of each random generator.
    #[arg(long, default_value_t = 3)]
    pub seeds: u64,
    /// Random edges across the row of pixels.
    #[arg(long, default_value_t = 1000)]
    pub edges: usize,
    /// K of best-of-K, and the optimisers' evaluations.
    #[arg(long, default_value_t = 1000)]
    pub candidates: usize,
}

pub fn run(args: &Args) -> Result<()> {
    let study =
        Study { sizes: args.sizes.clone(), seeds: args.seeds, edges: args.edges, candidates: args.candidates, seed: 0 };
    let outputs =
        crate::output::prepare_in(&args.out, &["measures.png", "measures.md", "measures.json"].map(String::from))?;
    let started = std::time::Instant::now();
    let bar = progress::bar(study.units(), "measuring patterns on edges");
    let report = study.run(&bar)?;
    bar.finish_and_clear();
    let sizes = args.sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(",");
    let command = format!(
        "jaggies study --out {} --sizes {sizes} --seeds {} --edges {} --candidates {}",
        args.out.display(),
        args.seeds,
        args.edges,
        args.candidates
    );
    let md = report.markdown(&command, "measures.png");
    let json = serde_json::to_string_pretty(&report).expect("JSON of numbers and strings");
    let png = report.plot(Format::Png);
    for (file, bytes) in outputs.into_iter().zip([&png[..], md.as_bytes(), json.as_bytes()]) {
        file.write(bytes)?;
    }
    print(&md)?;
    eprintln!("wrote {}/measures.{{md,json,png}} in {:.1} s", args.out.display(), started.elapsed().as_secs_f64());
    Ok(())
}
