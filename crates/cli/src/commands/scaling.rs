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
    /// Time the one-thread sweep and the orientation floor only up to this exponent (both cost
    /// minutes past 2^16).
    #[arg(long, default_value_t = 16, value_name = "K")]
    pub one_thread_up_to: u32,
    /// Measure nothing: write the report again from a scaling.json an earlier run wrote (its
    /// command line is then that run's, given by --exponents and --one-thread-up-to).
    #[arg(long, value_name = "FILE")]
    pub report_from: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    let outputs =
        crate::output::prepare_in(&args.out, &["scaling.png", "scaling.md", "scaling.json"].map(String::from))?;
    let report = match &args.report_from {
        Some(file) => {
            let text = std::fs::read_to_string(file)
                .map_err(|e| crate::error::input(format!("{}: cannot read: {e}", file.display())))?;
            serde_json::from_str::<Scaling>(&text)
                .map_err(|e| crate::error::input(format!("{}: not a scaling.json: {e}", file.display())))?
        }
        None => {
            let units = Scaling::units(&args.exponents, args.one_thread_up_to);
            let bar = progress::work_bar(units, "exact discrepancy at large n");
            let report = study(&args.exponents, args.one_thread_up_to, &bar)?;
            bar.finish_and_clear();
            report
        }
    };
    // The command that measures this report (for --report-from, the run that wrote its JSON).
    let exponents = report.exponents.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(",");
    let one_thread_up_to = report
        .points
        .iter()
        .filter(|p| p.seconds_one_thread.is_some())
        .map(|p| p.n.trailing_zeros())
        .max()
        .unwrap_or(0);
    let md = report.markdown(
        &format!(
            "jaggies scaling --out {} --exponents {exponents} --one-thread-up-to {}",
            args.out.display(),
            one_thread_up_to
        ),
        "scaling.png",
    );
    let json = serde_json::to_string_pretty(&report).expect("JSON of numbers and strings");
    let png = report.plot(Format::Png);
    for (file, bytes) in outputs.into_iter().zip([&png[..], md.as_bytes(), json.as_bytes()]) {
        file.write(bytes)?;
    }
    print(&md)
}
