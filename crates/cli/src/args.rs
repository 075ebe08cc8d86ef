//! Argument types and checks shared by the commands: seeds, pattern kinds, numbers of points.

use crate::error::{input, Result};
use clap::builder::TypedValueParser as _;
use jaggies::sampling::Kind;

/// A seed: any 64-bit integer, negative ones included (`--seed -1` is the seed `2^64 − 1`).
pub fn parse_seed(s: &str) -> std::result::Result<u64, String> {
    s.parse::<u64>()
        .or_else(|_| s.parse::<i64>().map(|v| v as u64))
        .map_err(|_| format!("'{s}' is not a seed (an integer, such as 0, 42 or -1)"))
}

/// A pattern kind by name, with the list of names in the error.
pub fn parse_kind(s: &str) -> std::result::Result<Kind, String> {
    s.parse().map_err(|e: jaggies::names::UnknownName| e.to_string())
}

/// The kind names, for `--help`.
pub fn kind_parser() -> impl clap::builder::TypedValueParser<Value = Kind> {
    clap::builder::PossibleValuesParser::new(Kind::NAMES).map(|s| parse_kind(&s).expect("a kind"))
}

/// `n` must be at least 1 and at most [`jaggies::sampling::MAX_POINTS`] (the library's check, named
/// as the option).
pub fn check_n(n: usize) -> Result<()> {
    jaggies::sampling::check_points(n).map_err(|e| match e {
        jaggies::Error::InvalidArgument { message, .. } => input(format!("-n: {message}")),
        other => other.into(),
    })
}

/// The seed of the random choices, shared by every command that draws.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct SeedArg {
    /// Seed of the random choices: any integer (negative ones too). The same seed gives the same
    /// result, bit for bit, whatever the number of threads.
    #[arg(long, default_value = "0", value_parser = parse_seed, allow_negative_numbers = true)]
    pub seed: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_take_negative_numbers() {
        assert_eq!(parse_seed("0"), Ok(0));
        assert_eq!(parse_seed("-1"), Ok(u64::MAX));
        assert_eq!(parse_seed("18446744073709551615"), Ok(u64::MAX));
        assert!(parse_seed("x").is_err());
    }
}

/// The image size and samples per pixel, shared by `render` and `demo` (which check the ranges:
/// `render` takes sides of 1 to 16384 pixels, `demo` 16 to 8192).
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ImageArgs {
    /// Image width in pixels.
    #[arg(long, default_value_t = 320)]
    pub width: usize,
    /// Image height in pixels.
    #[arg(long, default_value_t = 240)]
    pub height: usize,
    /// Samples per pixel, 1 to 65536 (default: 16; for render, the number of points of a pattern file).
    #[arg(long)]
    pub spp: Option<usize>,
}

impl ImageArgs {
    /// Samples per pixel when no pattern file decides it.
    pub const DEFAULT_SPP: usize = 16;
}
