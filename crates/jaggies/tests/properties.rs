//! Property tests with fixed seeds: every algorithm agrees with the brute-force oracle on at least
//! 10,000 generated degenerate sets per run (rational lattices with denominators 2 to 12, duplicates,
//! points on the pixel's edges and corners, columns at x = 1/2, n from 1 to 40); the brute force
//! agrees with an exact rational evaluation on small sets; and no half-plane drawn at random beats
//! the reported value.

mod common;

use common::*;
use jaggies::discrepancy::{brute, discrepancy, Algorithm};
use jaggies::text::format_points;
use jaggies::Point;
use num_traits::ToPrimitive;

fn disagreement(points: &[Point], algorithm: Algorithm) -> Option<String> {
    let s = set(points);
    let reference = brute::discrepancy(&s);
    let d = discrepancy(&s, algorithm).expect("within the memory limit");
    if (d.value - reference.value).abs() > 1e-12 {
        return Some(format!("{algorithm} gives {}, brute {}", d.value, reference.value));
    }
    None
}

#[test]
fn every_algorithm_agrees_with_brute_on_ten_thousand_degenerate_sets() {
    let mut rng = Rng::new(0x4a41_4747_4945_5301);
    let mut cases = 0;
    while cases < 10_200 {
        for family in FAMILIES {
            let n = 1 + rng.below(40) as usize;
            let points = generate(&mut rng, family, n);
            for algorithm in Algorithm::ALL {
                if let Some(message) = disagreement(&points, algorithm) {
                    let small = shrink(points.clone(), |p| disagreement(p, algorithm).is_some());
                    panic!(
                        "case {cases} ({family:?}, n = {n}): {message}\nshrunk to {} points:\n{}",
                        small.len(),
                        format_points(&small, None)
                    );
                }
            }
            // The witness of the fast algorithms is checked on every case too.
            let s = set(&points);
            for algorithm in Algorithm::ALL {
                let d = discrepancy(&s, algorithm).expect("within the memory limit");
                assert_witness_attains(&s, &d, &format!("case {cases} ({family:?}) by {algorithm}"));
            }
            cases += 1;
        }
    }
}

#[test]
fn brute_agrees_with_exact_rational_evaluation_on_small_sets() {
    let mut rng = Rng::new(0x4a41_4747_4945_5302);
    for case in 0..1200 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(8) as usize;
        let points = generate(&mut rng, family, n);
        let exact = exact_discrepancy(&points).to_f64().unwrap();
        let d = brute::discrepancy(&set(&points));
        assert!(
            (d.value - exact).abs() <= 1e-15,
            "case {case} ({family:?}): brute {} vs exact {exact}\n{}",
            d.value,
            format_points(&points, None)
        );
    }
}

/// The value of the closed and open half-planes left of a → b, recounted and recomputed exactly.
fn half_plane_values(points: &[Point], a: Point, b: Point) -> [f64; 2] {
    let n = points.len() as i64;
    let (ax, ay) = qp(a);
    let (bx, by) = qp(b);
    let (mut left, mut on) = (0, 0);
    for &p in points {
        let (px, py) = qp(p);
        match orient_exact((&ax, &ay), (&bx, &by), (&px, &py)) {
            std::cmp::Ordering::Greater => left += 1,
            std::cmp::Ordering::Equal => on += 1,
            std::cmp::Ordering::Less => {}
        }
    }
    let area = area_left_exact(a, b);
    [
        (qi(left + on, n) - &area).to_f64().unwrap().abs(),
        (&area - qi(left, n)).to_f64().unwrap().abs(),
    ]
}

#[test]
fn no_random_half_plane_beats_the_reported_discrepancy() {
    // An independent check of the candidate set: lines through random points, through a sample
    // point at a random angle, and through a sample point and a random boundary point.
    let mut rng = Rng::new(0x4a41_4747_4945_5303);
    for case in 0..300 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(12) as usize;
        let points = generate(&mut rng, family, n);
        let d = jaggies::discrepancy::angular::discrepancy(&set(&points));
        for _ in 0..60 {
            let p = points[rng.below(n as u64) as usize];
            let a = match rng.below(3) {
                0 => Point::new(rng.unit(), rng.unit()),
                _ => p,
            };
            let angle = rng.unit() * std::f64::consts::PI;
            let b = match rng.below(2) {
                0 => Point::new(a.x + angle.cos(), a.y + angle.sin()),
                _ => Point::new(rng.below(2) as f64, rng.unit()),
            };
            if a == b {
                continue;
            }
            for v in half_plane_values(&points, a, b) {
                assert!(
                    v <= d.value + 1e-15,
                    "case {case}: the half-plane left of {a:?} → {b:?} has {v} > {}\n{}",
                    d.value,
                    format_points(&points, None)
                );
            }
        }
    }
}

#[test]
fn the_evaluator_agrees_with_brute_on_ten_thousand_degenerate_sets() {
    // The Evaluator (the small-set kernel up to 64 distinct points, the sweep above) is the inner
    // loop of searches: it gets its own run against the oracle, witness included. One evaluator for
    // all cases, as a search uses it; one case in fifty is large enough for the sweep.
    let mut rng = Rng::new(0x4a41_4747_4945_5304);
    let mut evaluator = jaggies::Evaluator::new();
    let mut cases = 0;
    while cases < 10_200 {
        for family in FAMILIES {
            let n = if cases % 50 == 0 { 65 + rng.below(40) } else { 1 + rng.below(64) } as usize;
            let points = generate(&mut rng, family, n);
            let s = set(&points);
            let d = evaluator.evaluate(&s);
            let reference = brute::discrepancy(&s);
            if (d.value - reference.value).abs() > 1e-12 {
                let small = shrink(points.clone(), |p| {
                    (jaggies::Evaluator::new().evaluate(&set(p)).value - brute::discrepancy(&set(p)).value).abs() > 1e-12
                });
                panic!(
                    "case {cases} ({family:?}, n = {n}): evaluator {} vs brute {}\nshrunk:\n{}",
                    d.value,
                    reference.value,
                    format_points(&small, None)
                );
            }
            assert_witness_attains(&s, &d, &format!("evaluator case {cases} ({family:?})"));
            cases += 1;
        }
    }
}

#[test]
fn near_ties_of_the_pencil_keys_agree_with_brute() {
    // Sets around three points whose keys are one unit apart in the wrong order (the uncertain path
    // of every sweep). The points are within about 1e-16 of collinear, so a point put on the wrong
    // side moves the value by about that much only: these cases check that the uncertain path runs
    // and agrees, not the width of the margin (the predicate tests check that against rationals).
    let mut rng = Rng::new(0x4a41_4747_4945_5305);
    let mut evaluator = jaggies::Evaluator::new();
    for case in 0..300 {
        let mut points = keys_one_unit_apart_in_the_wrong_order(&mut rng).to_vec();
        // Alone, and among a few other points.
        if case % 2 == 1 {
            points.extend((0..1 + rng.below(6)).map(|_| Point::new(rng.unit(), rng.unit())));
        }
        let s = set(&points);
        let reference = brute::discrepancy(&s).value;
        let evaluated = evaluator.evaluate(&s).value;
        let listing = format_points(&points, None);
        assert!((evaluated - reference).abs() <= 1e-12, "case {case}: evaluator {evaluated}, brute {reference}\n{listing}");
        for algorithm in [Algorithm::Angular, Algorithm::Arrangement] {
            assert_eq!(disagreement(&points, algorithm), None, "case {case}\n{listing}");
        }
    }
}
