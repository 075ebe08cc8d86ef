//! `jaggies merge`: the exact half-plane discrepancy from partial sweeps (`discrepancy --centres
//! a..b --partial P`) that cover every centre once; the same result, bit for bit, as one run.

use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{print_json, println};
use jaggies::discrepancy::partial::{merge, Partial};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print the JSON object `jaggies discrepancy --json` prints.
    #[arg(long)]
    pub json: bool,
    /// The sample set the partials were computed from.
    pub file: PathBuf,
    /// The partial results, in any order.
    #[arg(required = true)]
    pub partials: Vec<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    let set = read_sample_set(Some(&args.file))?;
    let mut partials: Vec<Partial> = Vec::new();
    for path in &args.partials {
        let text = std::fs::read_to_string(path).map_err(|e| input(format!("{}: cannot read: {e}", path.display())))?;
        let partial = serde_json::from_str(&text).map_err(|e| {
            input(format!("{}:{}: not a partial of `jaggies discrepancy --partial`: {e}", path.display(), e.line()))
        })?;
        partials.push(partial);
    }
    let d = merge(&set, &partials).map_err(|e| match e {
        // The partials are positional arguments, not an option.
        jaggies::Error::InvalidArgument { name: "partials", message } => input(format!("the partials: {message}")),
        e => e.into(),
    })?;
    if args.json {
        let mut object = serde_json::to_value(jaggies::Measured::HalfPlane(d)).expect("a result serialises");
        object["algorithm"] = "angular".into();
        print_json(&object)
    } else {
        println(&d.value.to_string())
    }
}
