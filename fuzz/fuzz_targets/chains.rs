//! The annealing's three ways of evaluating candidates on arbitrary starts: the quick evaluation,
//! the incremental one with spans cut from fresh keys, and the incremental one with the kept
//! pencil orders must make the same decisions and find the same best value, bit for bit. Starts
//! are decoded so that subnormals, lattice points, the pixel's edges and near-duplicates are
//! common: the cases where the incremental evaluation refuses a cut or falls back to a whole one.
#![no_main]

use jaggies::internals::{quick_chain, ChainEvaluation};
use jaggies::SampleSet;
use libfuzzer_sys::fuzz_target;

#[path = "decode.rs"]
mod decode;

fuzz_target!(|data: &[u8]| {
    let Some((&seed, rest)) = data.split_first() else { return };
    let points = decode::points(rest, 40);
    if points.len() < 2 || SampleSet::new(points.clone()).is_err() {
        return;
    }
    let chain = |evaluation| quick_chain(&points, 40, u64::from(seed), evaluation).to_bits();
    let quick = chain(ChainEvaluation::Quick);
    assert_eq!(chain(ChainEvaluation::IncrementalFromKeys), quick, "spans cut from fresh keys");
    assert_eq!(chain(ChainEvaluation::Incremental), quick, "spans cut from the kept orders");
});
