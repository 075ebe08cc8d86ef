//! Argument types and checks shared by the commands: seeds, pattern kinds, numbers of points.

use crate::error::{input, Result};
use clap::builder::TypedValueParser as _;
use jaggies::sampling::Kind;

/// The most points a generated pattern may have.
pub const MAX_POINTS: usize = 1 << 24;

/// A seed: any 64-bit integer, negative ones included (`--seed -1` is the seed `2^64 − 1`).
pub fn parse_seed(s: &str) -> std::result::Result<u64, String> {
    s.parse::<u64>()
        .or_else(|_| s.parse::<i64>().map(|v| v as u64))
        .map_err(|_| format!("'{s}' is not a seed (an integer, such as 0, 42 or -1)"))
}

/// A pattern kind by name, with the list of names in the error.
pub fn parse_kind(s: &str) -> std::result::Result<Kind, String> {
    s.parse()
}

/// The kind names, for `--help`.
pub fn kind_parser() -> impl clap::builder::TypedValueParser<Value = Kind> {
    clap::builder::PossibleValuesParser::new(Kind::ALL.map(|k| k.name())).map(|s| parse_kind(&s).expect("a kind"))
}

/// `n` must be at least 1 and at most [`MAX_POINTS`].
pub fn check_n(n: usize) -> Result<()> {
    if n == 0 {
        return Err(input("-n: a pattern has at least one point"));
    }
    if n > MAX_POINTS {
        return Err(input(format!("-n {n}: at most {MAX_POINTS} points")));
    }
    Ok(())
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
