//! Metamorphic properties: the 8 symmetries of the square and any permutation of the input leave
//! the exact discrepancy unchanged (the rational itself, so its rounding bit for bit).
//!
//! Points are snapped to multiples of 2^-40 so that `1 − x` is exact and each symmetry maps the set
//! to its exact image (for other doubles `1 − x` rounds, and the image is a different set).

mod common;

use common::*;
use jaggies::discrepancy::Algorithm;
use jaggies::text::format_points;
use jaggies::Point;

type Symmetry = (&'static str, fn(Point) -> Point);

const SYMMETRIES: [Symmetry; 8] = [
    ("identity", |p| p),
    ("rotate 90", |p| Point::new(1.0 - p.y, p.x)),
    ("rotate 180", |p| Point::new(1.0 - p.x, 1.0 - p.y)),
    ("rotate 270", |p| Point::new(p.y, 1.0 - p.x)),
    ("mirror x", |p| Point::new(1.0 - p.x, p.y)),
    ("mirror y", |p| Point::new(p.x, 1.0 - p.y)),
    ("transpose", |p| Point::new(p.y, p.x)),
    ("anti-transpose", |p| Point::new(1.0 - p.y, 1.0 - p.x)),
];

fn snap(p: Point) -> Point {
    let s = (1u64 << 40) as f64;
    Point::new((p.x * s).round() / s, (p.y * s).round() / s)
}

#[test]
fn symmetries_of_the_square_leave_the_value_unchanged() {
    let mut rng = Rng::new(0x5e77_0001);
    for case in 0..2000 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(40) as usize;
        let points: Vec<Point> = generate(&mut rng, family, n).into_iter().map(snap).collect();
        for algorithm in Algorithm::ALL {
            let reference = by(&set(&points), algorithm);
            for (name, f) in SYMMETRIES {
                let image: Vec<Point> = points.iter().map(|&p| f(p)).collect();
                let d = by(&set(&image), algorithm);
                assert_eq!(
                    exact_of(&d),
                    exact_of(&reference),
                    "case {case} ({family:?}) by {algorithm}, {name}\n{}",
                    format_points(&points, None)
                );
                assert_eq!(d.value.to_bits(), reference.value.to_bits());
            }
        }
    }
}

#[test]
fn permutations_leave_the_result_bit_for_bit_unchanged() {
    let mut rng = Rng::new(0x5e77_0002);
    for case in 0..2000 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(40) as usize;
        let points = generate(&mut rng, family, n);
        let mut shuffled = points.clone();
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, rng.below(i as u64 + 1) as usize);
        }
        for algorithm in Algorithm::ALL {
            let a = by(&set(&points), algorithm);
            let b = by(&set(&shuffled), algorithm);
            // The algorithms work on the sorted distinct points, so even the witness is the same.
            assert_eq!(a, b, "case {case} ({family:?}) by {algorithm}");
        }
    }
}

#[test]
fn replicating_every_point_leaves_the_value_unchanged() {
    // Counts are fractions of n: k copies of every point change no fraction. This exercises the
    // duplicate handling (multiplicities) of every algorithm.
    let mut rng = Rng::new(0x5e77_0003);
    for case in 0..1000 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(20) as usize;
        let points = generate(&mut rng, family, n);
        let k = 2 + rng.below(3) as usize;
        let replicated: Vec<Point> = points.iter().flat_map(|&p| std::iter::repeat_n(p, k)).collect();
        for algorithm in Algorithm::ALL {
            let a = by(&set(&points), algorithm);
            let b = by(&set(&replicated), algorithm);
            assert_eq!(exact_of(&a), exact_of(&b), "case {case} ({family:?}) by {algorithm} with {k} copies");
            // The same half-plane, with every count multiplied by k.
            assert_eq!((a.witness.through, a.witness.closed), (b.witness.through, b.witness.closed));
            assert_eq!(a.witness.count * k as u32, b.witness.count);
        }
    }
}
