//! The floating-point constructions against exact rational areas: each stays within the error bound
//! its design note derives (and `discrepancy`'s `VALUE_ERROR` relies on), and each is finite, on
//! random lines, lattice lines, lines through corners, nearly axis-parallel lines, and lines through
//! nearly coincident points at every scale down to the subnormals.

mod common;

use common::*;
use jaggies::construct::area_left_of;
use jaggies::internals::{area_left_of_chord, areas_left_of_lines_through_interior, direction_is_regular, Edge};
use jaggies::Point;
use num_traits::ToPrimitive;
use std::cmp::Ordering;
use wide::f64x4;

const U: f64 = f64::EPSILON / 2.0;

/// A line `c → q` through two points of the pixel, `q` lexicographically after `c`, of one of the
/// hard kinds.
fn line(rng: &mut Rng, kind: u64) -> (Point, Point) {
    let interior = |rng: &mut Rng| Point::new(rng.unit().max(1e-9), rng.unit().max(1e-9));
    loop {
        let c = interior(rng);
        let q = match kind {
            // Random.
            0 => interior(rng),
            // Lattice points.
            1 => {
                let d = 2 + rng.below(11);
                Point::new(rng.below(d + 1) as f64 / d as f64, rng.below(d + 1) as f64 / d as f64)
            }
            // Towards a corner.
            2 => Point::new(rng.below(2) as f64, rng.below(2) as f64),
            // Nearly axis-parallel: one coordinate a few ulps (or a tiny amount) from c's.
            3 => {
                let off = [f64::EPSILON * c.y, 1e-200, 5e-324][rng.below(3) as usize];
                if rng.chance(0.5) {
                    Point::new(rng.unit(), c.y + off)
                } else {
                    Point::new(c.x + off, rng.unit())
                }
            }
            // Nearly coincident points, at every scale: a small lattice at a tiny scale near the
            // origin, or a few ulps apart near the centre.
            _ => {
                let (origin, step) =
                    if rng.chance(0.5) { (0.0, TINY_SCALES[rng.below(4) as usize]) } else { (0.5, f64::EPSILON / 2.0) };
                let at = |rng: &mut Rng| origin + step * (1 + rng.below(8)) as f64;
                let c = Point::new(at(rng), at(rng));
                let q = Point::new(at(rng), at(rng));
                if q == c {
                    continue;
                }
                let (a, b) = if (c.x, c.y) < (q.x, q.y) { (c, q) } else { (q, c) };
                return (a, b);
            }
        };
        if !(0.0..=1.0).contains(&q.x) || !(0.0..=1.0).contains(&q.y) || q == c {
            continue;
        }
        let (a, b) = if (c.x, c.y) < (q.x, q.y) { (c, q) } else { (q, c) };
        return (a, b);
    }
}

fn error_of(area: f64, a: Point, b: Point) -> f64 {
    assert!(area.is_finite(), "not finite: {area} for {a:?} → {b:?}");
    (area - area_left_exact(a, b).to_f64().unwrap()).abs()
}

#[test]
fn clipping_is_within_36_units_of_the_exact_area() {
    let mut rng = Rng::new(0xc0_0001);
    let mut worst = 0.0f64;
    for case in 0..20_000 {
        let (a, b) = line(&mut rng, case % 5);
        // Both directions: the left sides are complementary.
        for (from, to) in [(a, b), (b, a)] {
            let e = error_of(area_left_of(from, to), from, to);
            assert!(e <= 36.0 * U, "case {case}: {from:?} → {to:?} off by {e:e}");
            worst = worst.max(e);
        }
    }
    eprintln!("clipping: largest error {:.1} units", worst / U);
}

/// Which edges the forward and backward rays from interior `c` along `u` leave by, decided in
/// rationals (the sweep decides them with exact events).
fn exits(c: Point, u: (f64, f64)) -> (Edge, Edge) {
    let (cx, cy) = qp(c);
    let (ux, uy) = (q(u.0), q(u.1));
    // Parameters at which the line meets each edge's line; the exit is the smallest positive one.
    let exit = |sign: i64| -> Edge {
        let sign = qi(sign, 1);
        let (dx, dy) = (&ux * &sign, &uy * &sign);
        let mut best: Option<(Q, Edge)> = None;
        for (edge, t) in [
            (Edge::Bottom, if dy < qi(0, 1) { Some(-&cy / &dy) } else { None }),
            (Edge::Top, if dy > qi(0, 1) { Some((qi(1, 1) - &cy) / &dy) } else { None }),
            (Edge::Left, if dx < qi(0, 1) { Some(-&cx / &dx) } else { None }),
            (Edge::Right, if dx > qi(0, 1) { Some((qi(1, 1) - &cx) / &dx) } else { None }),
        ] {
            if let Some(t) = t {
                if best.as_ref().is_none_or(|(b, _)| t.cmp(b) == Ordering::Less) {
                    best = Some((t, edge));
                }
            }
        }
        best.expect("an interior point's ray leaves the pixel").1
    };
    (exit(1), exit(-1))
}

#[test]
fn the_sweeps_chord_and_the_vector_formula_are_within_their_bounds() {
    let mut rng = Rng::new(0xc0_0002);
    let (mut worst_chord, mut worst_vector) = (0.0f64, 0.0f64);
    let mut checked = 0;
    for case in 0..20_000 {
        let (a, b) = line(&mut rng, case % 5);
        // Through an interior point, directed towards the later point as the algorithms do.
        let interior = |p: Point| p.x > 0.0 && p.x < 1.0 && p.y > 0.0 && p.y < 1.0;
        let (c, other) = if interior(a) {
            (a, b)
        } else if interior(b) {
            (b, a)
        } else {
            continue;
        };
        let u = if (c.x, c.y) < (other.x, other.y) {
            (other.x - c.x, other.y - c.y)
        } else {
            (c.x - other.x, c.y - other.y)
        };
        let (from, to) = if (c.x, c.y) < (other.x, other.y) { (c, other) } else { (other, c) };
        // Both formulas take regular directions only (the others go to the clipping).
        if !direction_is_regular(u.0, u.1) {
            continue;
        }
        let (forward, backward) = exits(c, u);
        let chord = error_of(area_left_of_chord(c, u, forward, backward), from, to);
        assert!(chord <= 20.0 * U, "case {case}: chord through {c:?} along {u:?} off by {chord:e}");
        let vector = areas_left_of_lines_through_interior(c, f64x4::splat(u.0), f64x4::splat(u.1)).to_array()[0];
        let vector = error_of(vector, from, to);
        assert!(vector <= 23.0 * U, "case {case}: vector formula through {c:?} along {u:?} off by {vector:e}");
        worst_chord = worst_chord.max(chord);
        worst_vector = worst_vector.max(vector);
        checked += 1;
    }
    assert!(checked > 8000, "{checked} interior lines");
    eprintln!("chord: {:.1} units, vector formula: {:.1} units", worst_chord / U, worst_vector / U);
}

#[test]
fn named_case_nearly_coincident_points_give_finite_exact_areas() {
    // The failures: a slope overflowing for points 5e-324 apart, and reciprocals overflowing
    // for interior points closer than 5.6e-309.
    let tiny = f64::from_bits(1);
    let cases = [
        (Point::new(0.0, 0.75), Point::new(tiny, 0.25)),
        (Point::new(0.0, tiny), Point::new(0.5, 0.0)),
        (Point::new(tiny, tiny), Point::new(2.0 * tiny, 3.0 * tiny)),
        (Point::new(1e-310, 0.5), Point::new(2e-310, 0.6)),
        (Point::new(0.3, 0.3), Point::new(0.3 + 1e-309, 0.3)),
        // A direction component of 1e-310: 1/uy overflows, and the fast formulas would take the
        // wrong exit; the clipping does not.
        (Point::new(0.5, 1e-310), Point::new(0.9, 0.0)),
    ];
    for (a, b) in cases {
        for (from, to) in [(a, b), (b, a)] {
            let e = error_of(area_left_of(from, to), from, to);
            assert!(e <= 36.0 * U, "{from:?} → {to:?} off by {e:e}");
        }
    }
}
