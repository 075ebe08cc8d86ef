//! Every path on arbitrary sample sets: brute, angular, arrangement and the Evaluator must return
//! the same result bit for bit (the correctly rounded exact value and the same witness), and the
//! witness must hold what it says; the star discrepancy's sweep must equal its brute force, and
//! the smooth measures must be finite. Coordinates are decoded so that the hard cases are common:
//! subnormals and tiny values, lattice points, 0, ½ and 1, and points a few ulps from another.
#![no_main]

use jaggies::discrepancy::{angular, arrangement, brute, Options};
use jaggies::measures::{measure, star, Measure};
use jaggies::progress::Quiet;
use jaggies::{Evaluator, Point, SampleSet};
use libfuzzer_sys::fuzz_target;

/// A coordinate in [0, 1] from a mode byte and eight value bytes; `previous` is the last one made.
fn coordinate(mode: u8, bits: u64, previous: f64) -> f64 {
    let v = match mode % 8 {
        // Any double of the pixel (most bit patterns are not: fold them in).
        0 => {
            let x = f64::from_bits(bits);
            if x.is_finite() && (0.0..=1.0).contains(&x) {
                x
            } else {
                (bits >> 11) as f64 / (1u64 << 53) as f64
            }
        }
        // Subnormals.
        1 => f64::from_bits(bits & ((1 << 52) - 1)),
        // Tiny normals, down to 2^-1022.
        2 => f64::from_bits((bits & ((1 << 52) - 1)) | ((bits >> 52) % 200 + 1) << 52),
        // Lattice points.
        3 => (bits % 13) as f64 / 12.0,
        // The pixel's edges and centre.
        4 => [0.0, 0.5, 1.0][(bits % 3) as usize],
        // A few ulps from the previous coordinate.
        5 => {
            let mut x = previous;
            for _ in 0..bits % 4 {
                x = if bits & 4 == 0 { x.next_up() } else { x.next_down() };
            }
            x
        }
        // Uniform.
        _ => (bits >> 11) as f64 / (1u64 << 53) as f64,
    };
    v.clamp(0.0, 1.0) + 0.0
}

fuzz_target!(|data: &[u8]| {
    let mut points = Vec::new();
    let mut previous = 0.5;
    for chunk in data.chunks_exact(9).take(2 * 24) {
        let bits = u64::from_le_bytes(chunk[1..9].try_into().unwrap());
        previous = coordinate(chunk[0], bits, previous);
        points.push(previous);
    }
    let points: Vec<Point> = points.chunks_exact(2).map(|c| Point::new(c[0], c[1])).collect();
    let Ok(set) = SampleSet::new(points) else { return };
    let reference = brute::discrepancy(&set);
    assert_eq!(angular::discrepancy(&set), reference, "angular");
    assert_eq!(arrangement::discrepancy(&set, 1 << 30).unwrap(), reference, "arrangement");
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
