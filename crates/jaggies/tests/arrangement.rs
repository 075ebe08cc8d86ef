//! The dual arrangement: counts against an independent count in rational arithmetic, the DCEL's
//! invariants after every insertion, the zone bound, levels against direct counting, and the
//! duality's order-preserving property.

mod common;

use common::*;
use jaggies::arrangement::{Arrangement, Counts, VertexKind};
use jaggies::dual::{dual_line, dual_point, Line};
use jaggies::internals::{distinct, empty_arrangement, insert_line};
use jaggies::predicates::{orient2d, Sign};
use jaggies::Point;
use num_traits::Zero;
use std::collections::BTreeSet;

/// Counts of the arrangement of the dual lines of distinct points, computed in exact rationals from
/// the definition: vertices are distinct crossing points, each line is cut into (its distinct
/// crossing points + 1) edges, and F = E − V + 1 (Euler's relation for an arrangement of lines).
fn expected_counts(points: &[Point]) -> Counts {
    let (distinct_points, _) = distinct(points);
    let qs: Vec<(Q, Q)> = distinct_points.iter().map(|&p| qp(p)).collect();
    let crossing = |i: usize, j: usize| -> Option<(Q, Q)> {
        let ((px, py), (qx, qy)) = (&qs[i], &qs[j]);
        if px == qx {
            return None; // parallel dual lines
        }
        let x = (py - qy) / (px - qx);
        let y = px * &x - py;
        Some((x, y))
    };
    let mut all = BTreeSet::new();
    let mut edges = 0;
    for i in 0..qs.len() {
        let mut on_line = BTreeSet::new();
        for j in 0..qs.len() {
            if i != j {
                if let Some(c) = crossing(i, j) {
                    on_line.insert(c.clone());
                    all.insert(c);
                }
            }
        }
        edges += on_line.len() + 1;
    }
    let vertices = all.len();
    Counts { lines: qs.len(), vertices, edges, faces: edges - vertices + 1 }
}

fn build_validated(points: &[Point], order: &[usize]) -> Arrangement {
    let (points, weights) = distinct(points);
    let mut a = empty_arrangement();
    for &k in order {
        insert_line(&mut a, points[k], weights[k]);
        a.validate().unwrap_or_else(|e| panic!("after inserting line {k} of {points:?}: {e}"));
    }
    a
}

fn grid(k: usize) -> Vec<Point> {
    (0..k * k).map(|i| Point::new(((i / k) as f64 + 0.5) / k as f64, ((i % k) as f64 + 0.5) / k as f64)).collect()
}

#[test]
fn general_position_counts() {
    let mut rng = Rng::new(0xa11a_0001);
    for n in 1..=30 {
        let points = generate(&mut rng, Family::Random, n);
        let a = Arrangement::of(&set(&points)).unwrap();
        a.validate().unwrap();
        let c = a.counts();
        assert_eq!(c, Counts { lines: n, vertices: n * (n - 1) / 2, edges: n * n, faces: n * (n - 1) / 2 + n + 1 });
    }
}

#[test]
fn parallel_lines_counts() {
    for n in 1..=12 {
        let points: Vec<Point> = (0..n).map(|i| Point::new(0.25, i as f64 / n as f64)).collect();
        let a = Arrangement::of(&set(&points)).unwrap();
        a.validate().unwrap();
        assert_eq!(a.counts(), Counts { lines: n, vertices: 0, edges: n, faces: n + 1 });
    }
}

#[test]
fn degenerate_counts_match_an_exact_count() {
    let mut cases: Vec<(String, Vec<Point>)> = Vec::new();
    for k in 2..=7 {
        cases.push((format!("grid {k}x{k}"), grid(k)));
    }
    // Collinear: a diagonal, an antidiagonal, a row and a column at 1/2, and points off them.
    cases.push(("diagonal".into(), (0..7).map(|i| Point::new(i as f64 / 6.0, i as f64 / 6.0)).collect()));
    cases.push((
        "row, column and diagonal".into(),
        (0..5)
            .flat_map(|i| {
                let t = i as f64 / 4.0;
                [Point::new(t, 0.5), Point::new(0.5, t), Point::new(t, 1.0 - t)]
            })
            .collect(),
    ));
    cases.push(("duplicates".into(), [grid(3), grid(3), vec![Point::new(0.5, 0.5); 4]].concat()));
    cases.push((
        "equal x columns".into(),
        (0..12).map(|i| Point::new((i % 3) as f64 / 2.0, (i * 7 % 12) as f64 / 11.0)).collect(),
    ));
    let mut rng = Rng::new(0xa11a_0002);
    for family in FAMILIES {
        for case in 0..30 {
            let n = 1 + rng.below(24) as usize;
            cases.push((format!("{family:?} {case}"), generate(&mut rng, family, n)));
        }
    }
    for (name, points) in &cases {
        // Insertion in the default (slope) order, and in a shuffled order, validated after each line.
        let mut order: Vec<usize> = (0..distinct(points).0.len()).collect();
        let sorted = build_validated(points, &order);
        for i in (1..order.len()).rev() {
            order.swap(i, rng.below(i as u64 + 1) as usize);
        }
        let shuffled = build_validated(points, &order);
        let expected = expected_counts(points);
        assert_eq!(sorted.counts(), expected, "{name}");
        assert_eq!(shuffled.counts(), expected, "{name} (shuffled insertion)");
        assert_eq!(Arrangement::of(&set(points)).unwrap().counts(), expected, "{name}");
    }
}

#[test]
fn a_grid_has_vertices_where_k_lines_meet() {
    // In the dual of a k × k grid, the crossing of the main diagonal's points has k lines.
    for k in 3..=6 {
        let a = Arrangement::of(&set(&grid(k))).unwrap();
        let most = a.dcel().vertices().map(|v| a.dcel().around(v).count() / 2).max().unwrap();
        assert_eq!(most, k, "grid {k}");
    }
}

#[test]
fn zone_walks_stay_within_a_constant_times_the_lines_so_far() {
    // The zone theorem: inserting the i-th line visits O(i) half-edges. The constant seen here is
    // recorded in docs/benchmarks.md; the test asserts a generous bound on it.
    let mut rng = Rng::new(0xa11a_0003);
    let mut inputs: Vec<(String, Vec<Point>)> = vec![
        ("random 400".into(), generate(&mut rng, Family::Random, 400)),
        ("grid 20x20".into(), grid(20)),
        ("lattice 300".into(), generate(&mut rng, Family::Lattice, 300)),
    ];
    // Collinear: 200 points on one line plus 100 random ones.
    let mut collinear: Vec<Point> = (0..200).map(|i| Point::new(i as f64 / 199.0, 0.25 + i as f64 / 398.0)).collect();
    collinear.extend(generate(&mut rng, Family::Random, 100));
    inputs.push(("collinear 300".into(), collinear));
    for (name, points) in &inputs {
        let a = Arrangement::of(&set(points)).unwrap();
        let worst =
            a.zone_visits().iter().enumerate().skip(1).map(|(i, &visits)| visits as f64 / i as f64).fold(0.0, f64::max);
        println!("{name}: at most {worst:.2} visited half-edges per line already inserted");
        assert!(worst <= 12.0, "{name}: a zone walk visited {worst:.2} × i half-edges");
    }
}

#[test]
fn levels_match_direct_counts() {
    let mut rng = Rng::new(0xa11a_0004);
    for case in 0..300 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(30) as usize;
        let points = generate(&mut rng, family, n);
        let a = Arrangement::of(&set(&points)).unwrap();
        let l = a.levels();
        for v in a.crossings() {
            if let VertexKind::Crossing(i, j) = a.vertex_kind(v) {
                let (p, q) = (a.lines()[i as usize], a.lines()[j as usize]);
                let (left, right) = if p.x < q.x { (p, q) } else { (q, p) };
                let (mut below, mut on) = (0, 0);
                for &s in &points {
                    match orient2d(left, right, s) {
                        Sign::Negative => below += 1,
                        Sign::Zero => on += 1,
                        Sign::Positive => {}
                    }
                }
                assert_eq!((l.level(v), l.on(v)), (below, on), "case {case} ({family:?}): vertex {v:?}");
            }
        }
    }
}

#[test]
fn duality_preserves_order() {
    // p above l  ⇔  l* above p*, decided in exact rationals.
    let mut rng = Rng::new(0xa11a_0005);
    let above = |p: Point, l: Line| -> std::cmp::Ordering {
        let (px, py) = qp(p);
        (py - (q(l.slope) * px + q(l.intercept))).cmp(&Q::zero())
    };
    for _ in 0..20_000 {
        let p = Point::new(rng.unit() * 2.0 - 1.0, rng.unit() * 2.0 - 1.0);
        let l = Line { slope: rng.unit() * 4.0 - 2.0, intercept: rng.unit() * 2.0 - 1.0 };
        assert_eq!(above(p, l), above(dual_point(l), dual_line(p)));
        assert_eq!(dual_point(dual_line(p)), p, "an involution");
    }
}

#[test]
fn refuses_arrangements_over_the_memory_limit() {
    let points: Vec<Point> = (0..50).map(|i| Point::new(i as f64 / 49.0, (i * 17 % 50) as f64 / 49.0)).collect();
    let set = set(&points);
    let needed = Arrangement::estimated_bytes(50);
    let refused = jaggies::discrepancy::arrangement::discrepancy(&set, needed - 1).unwrap_err();
    assert!(refused.to_string().contains("angular"), "{refused}");
    assert!(jaggies::discrepancy::arrangement::discrepancy(&set, needed).is_ok());
    // The estimate is an upper bound of what is held.
    let a = Arrangement::of(&set).unwrap();
    assert!(a.heap_bytes() <= needed, "{} > {needed}", a.heap_bytes());
}

#[test]
fn past_the_memory_limit_the_arrangement_algorithm_is_the_topological_sweep_with_the_same_result() {
    use jaggies::discrepancy::{discrepancy_with, Algorithm, Options};
    let grid: Vec<Point> =
        (0..144).map(|i| Point::new(((i % 12) as f64 + 0.5) / 12.0, ((i / 12) as f64 + 0.5) / 12.0)).collect();
    let random = jaggies::sampling::generate(jaggies::sampling::Kind::Random, 300, 5).unwrap();
    for (name, s) in [("12 × 12 grid", set(&grid)), ("300 random", random)] {
        let reference = jaggies::discrepancy::brute::discrepancy(&s);
        let limited = Options { algorithm: Algorithm::Arrangement, memory_limit: 1000, ..Options::default() };
        assert!(jaggies::discrepancy::arrangement::discrepancy(&s, 1000).is_err(), "{name}: over the limit");
        assert_eq!(discrepancy_with(&s, &limited, &jaggies::Quiet).unwrap(), reference, "{name}");
    }
}

#[test]
fn the_traced_construction_is_the_arrangement_and_each_walk_meets_the_lines_it_crosses() {
    let mut rng = Rng::new(0xa11a_0007);
    for case in 0..200 {
        let family = FAMILIES[case % FAMILIES.len()];
        let n = 1 + rng.below(25) as usize;
        let points = generate(&mut rng, family, n);
        let s = set(&points);
        let built = Arrangement::of(&s).unwrap();
        let traced = Arrangement::construction(&s, 1 << 30, &jaggies::Quiet).unwrap();
        traced.arrangement.validate().unwrap();
        assert_eq!(traced.arrangement.counts(), built.counts(), "case {case}");
        assert_eq!(traced.arrangement.vertex_kinds(), built.vertex_kinds(), "case {case}");
        let lines = built.lines();
        for (k, step) in traced.steps.iter().enumerate() {
            assert_eq!(step.visited.len(), built.zone_visits()[k] as usize, "case {case} step {k}");
            // Line k crosses every earlier line of another slope: the walk meets each of them.
            for (j, earlier) in lines[..k].iter().enumerate() {
                if earlier.x != lines[k].x {
                    assert!(step.visited.iter().any(|e| e.line == j as u32), "case {case}: step {k} missed line {j}");
                }
            }
            assert!(step.visited.iter().all(|e| e.line == jaggies::arrangement::FRAME || e.line <= k as u32));
        }
    }
}
