//! Reading sample sets from files or standard input, with errors that name the file and line.

use crate::error::{input, Result};
use jaggies::text::parse_points;
use jaggies::SampleSet;
use std::io::Read;
use std::path::Path;

/// Reads a sample set from `path`, or from standard input when `path` is `None` or `-`.
pub fn read_sample_set(path: Option<&Path>) -> Result<SampleSet> {
    let (name, text) = match path {
        Some(p) if p != Path::new("-") => {
            let text = std::fs::read_to_string(p).map_err(|e| input(format!("{}: cannot read: {e}", p.display())))?;
            (p.display().to_string(), text)
        }
        _ => {
            let mut text = String::new();
            std::io::stdin().read_to_string(&mut text).map_err(|e| input(format!("<stdin>: cannot read: {e}")))?;
            ("<stdin>".to_string(), text)
        }
    };
    parse_points(&text).map_err(|e| match e.line {
        Some(line) => input(format!("{name}:{line}: {}", e.message)),
        None => input(format!("{name}: {}", e.message)),
    })
}
