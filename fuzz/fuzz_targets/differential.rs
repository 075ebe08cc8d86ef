//! Every path on arbitrary sample sets: brute, angular, arrangement, the topological sweep and the
//! Evaluator must return the same result bit for bit (the correctly rounded exact value and the
//! same witness), and the witness must hold what it says; the star discrepancy's sweep must equal its brute force, and
//! the smooth measures must be finite. Coordinates are decoded so that the hard cases are common:
//! subnormals and tiny values, lattice points, 0, ½ and 1, and points a few ulps from another.
#![no_main]

use jaggies::discrepancy::{angular, arrangement, brute, sweep, Options};
use jaggies::measures::{measure, star, Measure};
use jaggies::progress::Quiet;
use jaggies::{Evaluator, SampleSet};
use libfuzzer_sys::fuzz_target;

#[path = "decode.rs"]
mod decode;

fuzz_target!(|data: &[u8]| {
    let points = decode::points(data, 24);
    let Ok(set) = SampleSet::new(points) else { return };
    let reference = brute::discrepancy(&set);
    assert_eq!(angular::discrepancy(&set), reference, "angular");
    assert_eq!(arrangement::discrepancy(&set, 1 << 30).unwrap(), reference, "arrangement");
    assert_eq!(sweep::discrepancy_with_progress(&set, &Quiet).unwrap(), reference, "sweep");
    assert_eq!(Evaluator::new().evaluate(&set), reference, "evaluator");
    assert_eq!(reference.witness.count_in(set.points()), reference.witness.count, "the witness's count");
    assert_eq!(reference.exact().to_f64().to_bits(), reference.value.to_bits(), "the value is the exact value rounded");
    let sweep = star::star(set.points(), &Quiet).unwrap();
    assert_eq!(sweep, star::brute(set.points()), "star: the sweep against the brute force");
    assert_eq!(sweep.exact().to_f64().to_bits(), sweep.value.to_bits(), "star: the exact value rounded");
    for m in Measure::ALL.into_iter().filter(|m| m.is_smooth()) {
        let v = measure(&set, m, &Options::default(), &Quiet).unwrap().value();
        assert!(v.is_finite(), "{m} is not finite: {v}");
    }
});
