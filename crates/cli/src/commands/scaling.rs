//! `jaggies scaling`: the exact half-plane discrepancy of several generators at n = 2^k, the
//! constant c = D·n^(3/4) and the time (the studies crate's `scaling`): scaling.md, .json, .png.

use crate::error::Result;
use crate::output::print;
use crate::progress;
use jaggies_studies::figures::painter::Format;
use jaggies_studies::scaling::{run as study, Scaling};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory for scaling.md, scaling.json and scaling.png.
    #[arg(long, default_value = "scaling-out")]
    pub out: PathBuf,
    /// The exponents k of n = 2^k.
    #[arg(long, value_delimiter = ',', default_value = "10,11,12,13,14")]
    pub exponents: Vec<u32>,
}

pub fn run(args: &Args) -> Result<()> {
    let outputs =
        crate::output::prepare_in(&args.out, &["scaling.png", "scaling.md", "scaling.json"].map(String::from))?;
    let bar = progress::bar(Scaling::units(&args.exponents), "exact discrepancy at large n");
    let report = study(&args.exponents, &bar)?;
    bar.finish_and_clear();
    let exponents = args.exponents.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(",");
    let md = report
        .markdown(&format!("jaggies scaling --out {} --exponents {exponents}", args.out.display()), "scaling.png");
    let json = serde_json::to_string_pretty(&report).expect("JSON of numbers and strings");
    let png = report.plot(Format::Png);
    for (file, bytes) in outputs.into_iter().zip([&png[..], md.as_bytes(), json.as_bytes()]) {
        file.write(bytes)?;
    }
    print(&md)
}
