//! The measures against independent oracles: the star discrepancy against an exact rational brute
//! force written here, the random-edge discrepancy against a Monte-Carlo estimate under the
//! motion-invariant measure and a numerical integration of its definition, and every gradient
//! against finite differences. (The L2 family is checked against scipy itself, in the Python
//! tests.)

mod common;

use common::{generate, q, qi, rounded, Rng, FAMILIES, Q};
use jaggies::discrepancy::Options;
use jaggies::measures::{gradient, measure, star, Measure, Measured};
use jaggies::progress::Quiet;
use jaggies::sampling::{generate as pattern, Kind};
use jaggies::{Point, SampleSet};

/// The star discrepancy by exact rationals over every box of `X × Y`.
fn star_exact(points: &[Point]) -> Q {
    let n = points.len() as i64;
    let mut xs: Vec<f64> = points.iter().map(|p| p.x).chain([1.0]).collect();
    let mut ys: Vec<f64> = points.iter().map(|p| p.y).chain([1.0]).collect();
    xs.sort_by(f64::total_cmp);
    ys.sort_by(f64::total_cmp);
    let mut best = qi(0, 1);
    for &x in &xs {
        for &y in &ys {
            let area = q(x) * q(y);
            let open = points.iter().filter(|p| p.x < x && p.y < y).count() as i64;
            let closed = points.iter().filter(|p| p.x <= x && p.y <= y).count() as i64;
            best = best.max(&area - qi(open, n)).max(qi(closed, n) - &area);
        }
    }
    best
}

fn star_of(points: &[Point]) -> jaggies::measures::StarDiscrepancy {
    match measure(&SampleSet::new(points.to_vec()).unwrap(), Measure::Star, &Options::default(), &Quiet).unwrap() {
        Measured::Star(s) => s,
        other => panic!("not a star result: {other:?}"),
    }
}

fn check_star(points: &[Point], context: &str) {
    let fast = star_of(points);
    let brute = star::brute(points);
    assert_eq!(fast, brute, "{context}: sweep and brute force differ");
    let exact = star_exact(points);
    assert_eq!(common::parse_rational(&fast.exact().to_string()), exact, "{context}: not the exact maximum");
    assert_eq!(fast.value, rounded(&exact), "{context}: not correctly rounded");
    // The witness box holds the count it says and attains the value.
    let w = fast.witness;
    let (x, y) = (w.corner.x, w.corner.y);
    let inside = |p: &&Point| if w.closed { p.x <= x && p.y <= y } else { p.x < x && p.y < y };
    assert_eq!(points.iter().filter(inside).count() as u32, w.count, "{context}");
    assert_eq!(w.area, x * y);
}

#[test]
fn star_equals_the_brute_force_on_degenerate_families() {
    let mut rng = Rng::new(20261216);
    for family in FAMILIES {
        for round in 0..60 {
            let n = 1 + rng.below(30) as usize;
            let points = generate(&mut rng, family, n);
            check_star(&points, &format!("{family:?} #{round} ({n} points)"));
        }
    }
}

#[test]
fn star_on_lattices_duplicates_and_the_far_edges() {
    for kind in [Kind::Grid, Kind::Hammersley, Kind::Fibonacci, Kind::SobolUnscrambled, Kind::Halton] {
        for n in [1, 2, 4, 9, 16, 25, 36, 64] {
            check_star(pattern(kind, n, 0).unwrap().points(), &format!("{kind} {n}"));
        }
    }
    // Points on x = 1 and y = 1, the corner (1, 1) and (0, 0), duplicated.
    let edges = [(1.0, 0.5), (0.5, 1.0), (1.0, 1.0), (1.0, 1.0), (0.0, 0.0), (0.25, 1.0), (1.0, 0.0)];
    check_star(&edges.map(|(x, y)| Point::new(x, y)), "far edges");
    let duplicates: Vec<Point> = (0..12).map(|i| Point::new([0.2, 0.7][i % 2], [0.3, 0.9][i % 3 % 2])).collect();
    check_star(&duplicates, "duplicates");
    check_star(&[Point::new(1.0, 1.0)], "one point at (1, 1)");
    // Tiny coordinates: exact all the same.
    check_star(&[Point::new(5e-324, 1e-310), Point::new(1e-300, 5e-324), Point::new(0.5, 0.5)], "subnormal");
}

#[test]
fn star_is_the_same_whatever_the_threads_on_large_sets() {
    let set = pattern(Kind::Random, 3000, 5).unwrap();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let three = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
    let a = one.install(|| star_of(set.points()));
    let b = three.install(|| star_of(set.points()));
    assert_eq!(a, b);
    // And a lattice large enough to have thousands of exact ties.
    let grid = pattern(Kind::Grid, 4096, 0).unwrap();
    assert_eq!(one.install(|| star_of(grid.points())), three.install(|| star_of(grid.points())));
}

/// The area of `{x : x·u ≤ r} ∩ U` by clipping the square (Sutherland–Hodgman) and the shoelace.
fn clipped_area(u: (f64, f64), r: f64) -> f64 {
    let square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    let inside = |p: (f64, f64)| p.0 * u.0 + p.1 * u.1 <= r;
    let mut polygon = Vec::new();
    for i in 0..4 {
        let (a, b) = (square[i], square[(i + 1) % 4]);
        if inside(a) {
            polygon.push(a);
        }
        if inside(a) != inside(b) {
            let (fa, fb) = (a.0 * u.0 + a.1 * u.1 - r, b.0 * u.0 + b.1 * u.1 - r);
            let t = fa / (fa - fb);
            polygon.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
        }
    }
    let mut twice = 0.0;
    for i in 0..polygon.len() {
        let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
        twice += a.0 * b.1 - a.1 * b.0;
    }
    twice.abs() / 2.0
}

fn squared_error(points: &[Point], theta: f64, r: f64) -> f64 {
    let u = (theta.cos(), theta.sin());
    let count = points.iter().filter(|p| p.x * u.0 + p.y * u.1 <= r).count();
    let e = clipped_area(u, r) - count as f64 / points.len() as f64;
    e * e
}

fn random_edge(points: &[Point]) -> f64 {
    measure(&SampleSet::new(points.to_vec()).unwrap(), Measure::RandomEdge, &Options::default(), &Quiet)
        .unwrap()
        .value()
}

#[test]
fn random_edge_matches_monte_carlo_under_the_invariant_measure() {
    // Lines x·u(θ) = r, θ uniform, r uniform on a range covering U: the motion-invariant measure,
    // restricted to the lines that meet U by rejection.
    let mut rng = Rng::new(7);
    for (name, points) in [
        ("grid 16", pattern(Kind::Grid, 16, 0).unwrap().into_points()),
        ("random 16", pattern(Kind::Random, 16, 3).unwrap().into_points()),
        ("jittered 64", pattern(Kind::Jittered, 64, 1).unwrap().into_points()),
    ] {
        let (mut sum, mut squares, mut count) = (0.0, 0.0, 0u64);
        while count < 1_000_000 {
            let theta = rng.unit() * std::f64::consts::TAU;
            let r = -1.5 + 3.0 * rng.unit();
            let u = (theta.cos(), theta.sin());
            let corners = [0.0, u.0, u.1, u.0 + u.1];
            let (lo, hi) = corners.iter().fold((f64::MAX, f64::MIN), |(l, h), &c| (l.min(c), h.max(c)));
            if r < lo || r > hi {
                continue;
            }
            let e = squared_error(&points, theta, r);
            sum += e;
            squares += e * e;
            count += 1;
        }
        let mean = sum / count as f64;
        let standard_error = ((squares / count as f64 - mean * mean) / count as f64).sqrt();
        let closed_form = random_edge(&points).powi(2);
        assert!(
            (closed_form - mean).abs() < 4.0 * standard_error,
            "{name}: closed form {closed_form} against Monte-Carlo {mean} ± {standard_error}"
        );
    }
    // The note's value for the 4 × 4 grid.
    let grid = random_edge(pattern(Kind::Grid, 16, 0).unwrap().points()).powi(2);
    assert!((grid - 0.000925).abs() < 5e-7, "{grid}");
}

#[test]
fn random_edge_matches_a_numerical_integration_of_its_definition() {
    // ∫∫ (A − c/n)² dr dθ / ∫∫ dr dθ: in r, exactly piecewise (3-point Gauss–Legendre between the
    // breakpoints where c jumps or A changes form: the integrand is a polynomial of degree ≤ 4
    // there); in θ, the midpoint rule on 20,000 directions.
    let gauss = [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)];
    for (name, points) in [
        ("hammersley 16", pattern(Kind::Hammersley, 16, 0).unwrap().into_points()),
        ("random 9", pattern(Kind::Random, 9, 11).unwrap().into_points()),
    ] {
        let steps = 20_000;
        let (mut integral, mut measure_of_lines) = (0.0, 0.0);
        for s in 0..steps {
            let theta = (s as f64 + 0.5) / steps as f64 * std::f64::consts::TAU;
            let u = (theta.cos(), theta.sin());
            let mut breaks: Vec<f64> = [0.0, u.0, u.1, u.0 + u.1].to_vec();
            let (lo, hi) = breaks.iter().fold((f64::MAX, f64::MIN), |(l, h), &c| (l.min(c), h.max(c)));
            breaks.extend(points.iter().map(|p| p.x * u.0 + p.y * u.1));
            breaks.sort_by(f64::total_cmp);
            for w in breaks.windows(2) {
                let (a, b) = (w[0], w[1]);
                if b <= a {
                    continue;
                }
                for &(t, weight) in &gauss {
                    let r = (a + b) / 2.0 + t * (b - a) / 2.0;
                    integral += weight * (b - a) / 2.0 * squared_error(&points, theta, r);
                }
            }
            measure_of_lines += hi - lo;
        }
        let numerical = integral / measure_of_lines;
        let closed_form = random_edge(&points).powi(2);
        assert!((closed_form - numerical).abs() < 1e-6 * closed_form, "{name}: {closed_form} against {numerical}");
    }
}

#[test]
#[allow(clippy::needless_range_loop)]
fn gradients_are_the_derivatives_of_the_values() {
    let set = pattern(Kind::Jittered, 12, 4).unwrap();
    for m in Measure::ALL.into_iter().filter(|m| m.is_smooth()) {
        let (value, g) = gradient(&set, m, &Quiet).unwrap();
        assert_eq!(value, measure(&set, m, &Options::default(), &Quiet).unwrap().value(), "{m}");
        let h = 1e-7;
        for i in [0, 5, 11] {
            for axis in 0..2 {
                let moved = |delta: f64| {
                    let mut points = set.points().to_vec();
                    if axis == 0 {
                        points[i].x += delta;
                    } else {
                        points[i].y += delta;
                    }
                    measure(&SampleSet::new(points).unwrap(), m, &Options::default(), &Quiet).unwrap().value()
                };
                let numerical = (moved(h) - moved(-h)) / (2.0 * h);
                assert!(
                    (g[i][axis] - numerical).abs() < 1e-6 * (1.0 + numerical.abs()),
                    "{m} point {i} axis {axis}: {} against {numerical}",
                    g[i][axis]
                );
            }
        }
    }
    assert!(gradient(&set, Measure::Star, &Quiet).is_err());
    assert!(gradient(&set, Measure::HalfPlane, &Quiet).is_err());
}

#[test]
fn smooth_measures_are_the_same_whatever_the_threads() {
    let set = pattern(Kind::Random, 2000, 9).unwrap();
    for m in Measure::ALL.into_iter().filter(|m| m.is_smooth()) {
        let with = |t| measure(&set, m, &Options { threads: Some(t), ..Options::default() }, &Quiet).unwrap().value();
        assert_eq!(with(1).to_bits(), with(3).to_bits(), "{m}");
    }
}

#[test]
fn measures_are_finite_on_tiny_and_degenerate_sets() {
    let sets: Vec<Vec<Point>> = vec![
        vec![Point::new(0.0, 0.0)],
        vec![Point::new(5e-324, 5e-324), Point::new(5e-324, 5e-324)],
        vec![Point::new(1.0, 1.0); 5],
        (0..10).map(|i| Point::new(i as f64 / 9.0, 0.0)).collect(),
    ];
    for points in sets {
        let set = SampleSet::new(points.clone()).unwrap();
        for m in Measure::ALL {
            let v = measure(&set, m, &Options::default(), &Quiet).unwrap().value();
            assert!(v.is_finite() && v >= 0.0 || m == Measure::WrapAround, "{m} on {points:?}: {v}");
            if m.is_smooth() {
                let (_, g) = gradient(&set, m, &Quiet).unwrap();
                assert!(g.iter().flatten().all(|d| d.is_finite()), "{m} gradient on {points:?}");
            }
        }
    }
}
