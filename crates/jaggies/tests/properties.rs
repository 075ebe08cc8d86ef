//! Property tests with fixed seeds. Every path (brute, angular, arrangement, sweep, the Evaluator) returns
//! the same result bit for bit (the correctly rounded exact value and the same canonical witness)
//! on more than 10,000 generated degenerate sets per run: rational lattices with denominators 2 to
//! 12, duplicates, points on the pixel's edges and corners, columns at x = 1/2, tiny coordinates
//! (subnormals and points a few ulps apart), n from 1 to 40. On small sets every path agrees with an
//! exact rational evaluation of the definition (no floating point), including the documented
//! tie-break of the witness; and no half-plane drawn at random exceeds the exact value.

mod common;

use common::*;
use jaggies::discrepancy::{brute, Algorithm, Discrepancy};
use jaggies::text::format_points;
use jaggies::{Evaluator, Point};
use std::cmp::Ordering;

/// The result of every path on `points`, the brute force first.
fn every_path(points: &[Point], evaluator: &mut Evaluator) -> Vec<(&'static str, Discrepancy)> {
    let s = set(points);
    let mut results = vec![("brute", brute::discrepancy(&s))];
    for algorithm in [Algorithm::Angular, Algorithm::Arrangement, Algorithm::Sweep] {
        results.push((algorithm.name(), by(&s, algorithm)));
    }
    results.push(("evaluator", evaluator.evaluate(&s)));
    results
}

/// The first path whose result is not the brute force's, bit for bit.
fn disagreement(points: &[Point]) -> Option<String> {
    let results = every_path(points, &mut Evaluator::new());
    let reference = results[0].1;
    results
        .iter()
        .find(|(_, d)| *d != reference)
        .map(|(name, d)| format!("{name} gives {d:?}\nbrute gives {reference:?}"))
}

#[test]
fn every_path_agrees_with_brute_bit_for_bit_on_ten_thousand_degenerate_sets() {
    let mut rng = Rng::new(0x4a41_4747_4945_5301);
    let mut evaluator = Evaluator::new();
    let mut cases = 0;
    while cases < 10_200 {
        for family in FAMILIES {
            // One case in fifty is large enough for the Evaluator's sweep (over 64 distinct points).
            let n = if cases % 50 == 0 { 65 + rng.below(40) } else { 1 + rng.below(40) } as usize;
            let points = generate(&mut rng, family, n);
            let results = every_path(&points, &mut evaluator);
            if results.iter().any(|(_, d)| *d != results[0].1) {
                let small = shrink(points.clone(), |p| disagreement(p).is_some());
                panic!(
                    "case {cases} ({family:?}, n = {n}): {}\nshrunk to {} points:\n{}",
                    disagreement(&small).unwrap_or_default(),
                    small.len(),
                    format_points(&small, None)
                );
            }
            assert_witness_attains(&set(&points), &results[0].1, &format!("case {cases} ({family:?})"));
            cases += 1;
        }
    }
}

/// Past 256 distinct points the angular sweep bounds each centre first and skips those that cannot
/// reach the best so far (after a pilot of every 32nd centre): every family at 260–420 points,
/// where brute can still run, so that the skipping path meets the oracle and not only the other
/// fast paths. Most random centres are skipped here; lattices and duplicates back off.
#[test]
fn every_path_agrees_with_brute_where_angular_skips_centres() {
    let mut rng = Rng::new(0x4a41_4747_4945_5302);
    let mut evaluator = Evaluator::new();
    for round in 0..2 {
        for family in FAMILIES {
            let n = 260 + rng.below(160) as usize;
            let points = generate(&mut rng, family, n);
            let results = every_path(&points, &mut evaluator);
            for (name, d) in &results[1..] {
                assert_eq!(*d, results[0].1, "round {round} ({family:?}, n = {n}): {name} against brute");
            }
            assert_witness_attains(&set(&points), &results[0].1, &format!("round {round} ({family:?})"));
        }
    }
}

#[test]
fn every_path_agrees_with_exact_rational_evaluation_on_small_sets() {
    let mut rng = Rng::new(0x4a41_4747_4945_5302);
    let mut evaluator = Evaluator::new();
    for case in 0..1400 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(8) as usize;
        let points = generate(&mut rng, family, n);
        let oracle = exact_witness(&points);
        for (name, d) in every_path(&points, &mut evaluator) {
            assert_matches_oracle(
                &oracle,
                &d,
                &format!("case {case} ({family:?}) by {name}\n{}", format_points(&points, None)),
            );
        }
    }
}

#[test]
fn tiny_coordinates_on_every_path_against_the_rational_oracle() {
    // The constructions' hard case: subnormal coordinates, points 5e-324 apart, mixed with 0, ½, 1.
    // Every path, the Evaluator included, at every scale.
    let mut rng = Rng::new(0x4a41_4747_4945_5306);
    let mut evaluator = Evaluator::new();
    for case in 0..1200 {
        let n = 1 + rng.below(7) as usize;
        let points = generate(&mut rng, Family::Tiny, n);
        let oracle = exact_witness(&points);
        for (name, d) in every_path(&points, &mut evaluator) {
            assert_matches_oracle(
                &oracle,
                &d,
                &format!("tiny case {case} by {name}\n{}", format_points(&points, None)),
            );
        }
    }
}

/// The exact values of the closed and open half-planes left of a → b, recounted in rationals.
fn half_plane_values(points: &[Point], a: Point, b: Point) -> [Q; 2] {
    let n = points.len() as i64;
    let (ax, ay) = qp(a);
    let (bx, by) = qp(b);
    let (mut left, mut on) = (0, 0);
    for &p in points {
        let (px, py) = qp(p);
        match orient_exact((&ax, &ay), (&bx, &by), (&px, &py)) {
            Ordering::Greater => left += 1,
            Ordering::Equal => on += 1,
            Ordering::Less => {}
        }
    }
    let area = area_left_exact(a, b);
    [qi(left + on, n) - &area, &area - qi(left, n)]
}

#[test]
fn no_random_half_plane_exceeds_the_exact_discrepancy() {
    // An independent check of the candidate set: lines through random points, through a sample
    // point at a random angle, and through a sample point and a random boundary point; their exact
    // values never exceed the reported exact value.
    let mut rng = Rng::new(0x4a41_4747_4945_5303);
    for case in 0..300 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(12) as usize;
        let points = generate(&mut rng, family, n);
        let d = jaggies::discrepancy::angular::discrepancy(&set(&points));
        let exact = exact_of(&d);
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
                    v <= exact,
                    "case {case}: the half-plane left of {a:?} → {b:?} has {v} > {exact}\n{}",
                    format_points(&points, None)
                );
            }
        }
    }
}

#[test]
fn near_ties_of_the_pencil_keys_agree_with_brute_bit_for_bit() {
    // Sets around three points whose keys are one unit apart in the wrong order (the uncertain path
    // of every sweep), alone and among a few other points.
    let mut rng = Rng::new(0x4a41_4747_4945_5305);
    let mut evaluator = Evaluator::new();
    for case in 0..300 {
        let mut points = keys_one_unit_apart_in_the_wrong_order(&mut rng).to_vec();
        if case % 2 == 1 {
            points.extend((0..1 + rng.below(6)).map(|_| Point::new(rng.unit(), rng.unit())));
        }
        let results = every_path(&points, &mut evaluator);
        for (name, d) in &results {
            assert_eq!(*d, results[0].1, "case {case} by {name}\n{}", format_points(&points, None));
        }
        if case % 10 == 0 {
            assert_matches_oracle(&exact_witness(&points), &results[0].1, &format!("near-tie case {case}"));
        }
    }
}

/// The angular sweep works through its order in chunks of 2,048 entries and counts without loading
/// weights when there are no duplicates: past 2,048 distinct points, collinear groups straddle the
/// chunks' ends. Grids (groups of up to 48 points), a duplicated grid (weights two) and random
/// points with some on the pixel's edges, each against the arrangement, an independent exact method,
/// the Evaluator (the sequential sweep) and the topological sweep (bundles of 48 concurrent lines).
#[test]
fn angular_agrees_with_the_arrangement_past_one_chunk_of_the_order() {
    let grid = |k: usize| -> Vec<Point> {
        (0..k * k).map(|i| Point::new((i % k) as f64 / k as f64 + 0.5 / k as f64, (i / k) as f64 / k as f64)).collect()
    };
    let mut rng = Rng::new(2048);
    let mut edges: Vec<Point> = (0..2200).map(|_| Point::new(rng.unit(), rng.unit())).collect();
    for (k, p) in edges.iter_mut().enumerate().take(80) {
        *p = match k % 4 {
            0 => Point::new(0.0, p.y),
            1 => Point::new(1.0, p.y),
            2 => Point::new(p.x, 0.0),
            _ => Point::new(p.x, 1.0),
        };
    }
    let doubled: Vec<Point> = grid(46).into_iter().flat_map(|p| [p, p]).collect();
    let mut evaluator = Evaluator::new();
    for (name, points) in
        [("48×48 grid", grid(48)), ("46×46 grid, every point twice", doubled), ("random with edges", edges)]
    {
        let s = set(&points);
        let reference = by(&s, Algorithm::Arrangement);
        assert_eq!(by(&s, Algorithm::Angular), reference, "{name}: angular");
        assert_eq!(by(&s, Algorithm::Sweep), reference, "{name}: sweep");
        assert_eq!(evaluator.evaluate(&s), reference, "{name}: evaluator");
    }
}

/// The topological sweep against the angular sweep past the sizes brute can check: 4,096 random
/// points, the 64 × 64 grid (bundles of 64 concurrent dual lines) and a 4,181-point Fibonacci
/// lattice (a rotated lattice: many collinear triples in no axis direction).
#[test]
fn the_sweep_agrees_with_angular_on_large_random_grid_and_lattice_sets() {
    use jaggies::sampling::{generate, Kind};
    for (kind, n) in [(Kind::Random, 4096), (Kind::Grid, 4096), (Kind::Fibonacci, 4181)] {
        let s = generate(kind, n, 1).unwrap();
        assert_eq!(by(&s, Algorithm::Sweep), by(&s, Algorithm::Angular), "{kind} n = {n}");
    }
}
