//! The optimiser's minimax refinement on arbitrary sample sets (decoded so that subnormals,
//! lattice points, the pixel's edges and near-duplicates are common): the set it
//! returns stays in the pixel, its reported value is the brute force's of exactly those points, and
//! it is never above the start's.
#![no_main]

use jaggies::discrepancy::brute;
use jaggies::progress::Quiet;
use jaggies::search::{Optimize, Symmetry};
use jaggies::SampleSet;
use libfuzzer_sys::fuzz_target;

#[path = "decode.rs"]
mod decode;

fuzz_target!(|data: &[u8]| {
    let points = decode::points(data, 20);
    let Ok(set) = SampleSet::new(points) else { return };
    let start = brute::discrepancy(&set).value;
    // One evaluation of chains (the start itself), then the refinement alone.
    let optimize = Optimize {
        evaluations: 1,
        seed: 0,
        threads: Some(1),
        measure: Default::default(),
        symmetry: Symmetry::None,
        refinement: 12,
    };
    let found = optimize.run(&set, &Quiet).expect("a valid run");
    assert!(found.evaluations <= 13, "{} evaluations", found.evaluations);
    let refined = SampleSet::new(found.points.clone()).expect("the refined set is a sample set");
    assert_eq!(brute::discrepancy(&refined), found.discrepancy, "the value reported is the brute force's");
    assert!(found.discrepancy.value <= start, "{} above the start's {start}", found.discrepancy.value);
});
