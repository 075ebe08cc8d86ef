//! Experiment: local minimax refinement of a set by linear programming on its near-active
//! half-planes (issue 13's "local minimax refinement"), every step verified exactly.
//!
//! `cargo run --release -p jaggies-studies --example minimax -- FILE [ITERATIONS]`
//!
//! The value is the largest of smooth functions of the points (one per candidate line: through
//! two samples, or a sample and a point of the pixel's boundary) while no sample crosses a line.
//! Each step linearises the candidates within a window of the largest (finite differences of
//! the area), solves `min t` subject to `g + ∇g·δ ≤ t` and `|δ| ≤ r` by LP (microlp), and keeps
//! the step only if the exact discrepancy of the moved set is smaller; `r` grows on success and
//! shrinks on failure.

use jaggies::construct::{clip_pixel_left_of, polygon_area};
use jaggies::discrepancy::boundary_partners;
use jaggies::Point;
use microlp::{ComparisonOp, OptimizationDirection, Problem};

/// A candidate line: through samples i and j, or sample i and its boundary partner k.
#[derive(Clone, Copy)]
enum Line {
    Pair(usize, usize),
    Partner(usize, usize),
}

fn ends(points: &[Point], line: Line) -> Option<(Point, Point)> {
    match line {
        Line::Pair(i, j) => Some((points[i], points[j])),
        Line::Partner(i, k) => boundary_partners(points[i]).as_slice().get(k).map(|&b| (points[i], b)),
    }
}

fn area(a: Point, b: Point) -> f64 {
    let (k, poly) = clip_pixel_left_of(a, b);
    polygon_area(&poly[..k]).abs()
}

/// The closed left half-plane's excess and the open one's deficit: (k+m)/n − A and A − k/n.
fn gaps(points: &[Point], a: Point, b: Point) -> (f64, f64) {
    let (mut left, mut on) = (0usize, 0usize);
    for &p in points {
        match jaggies::predicates::orient2d(a, b, p) {
            jaggies::Sign::Positive => left += 1,
            jaggies::Sign::Zero => on += 1,
            jaggies::Sign::Negative => {}
        }
    }
    let n = points.len() as f64;
    let area = area(a, b);
    ((left + on) as f64 / n - area, area - left as f64 / n)
}

/// Polishes `points` by LP steps until the trust region collapses; the exact D reached.
fn polish(points: &mut Vec<Point>, iterations: usize) -> (f64, usize) {
    let n = points.len();
    let exact = |p: &[Point]| jaggies::discrepancy(&jaggies::SampleSet::new(p.to_vec()).unwrap()).value;
    let mut d = exact(points);
    let mut radius = 0.2 / n as f64;
    let mut accepted = 0;
    for _ in 0..iterations {
        let mut candidates: Vec<(f64, f64, Line)> = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                if points[i] != points[j] {
                    let (g1, g2) = gaps(points, points[i], points[j]);
                    candidates.push((g1, 1.0, Line::Pair(i, j)));
                    candidates.push((g2, -1.0, Line::Pair(i, j)));
                }
            }
            for k in 0..boundary_partners(points[i]).as_slice().len() {
                if let Some((a, b)) = ends(points, Line::Partner(i, k)) {
                    if a != b {
                        let (g1, g2) = gaps(points, a, b);
                        candidates.push((g1, 1.0, Line::Partner(i, k)));
                        candidates.push((g2, -1.0, Line::Partner(i, k)));
                    }
                }
            }
        }
        candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
        let top = candidates[0].0;
        let window = 8.0 * radius;
        let active: Vec<_> = candidates.iter().filter(|c| c.0 >= top - window).take(800).copied().collect();
        let mut lp = Problem::new(OptimizationDirection::Minimize);
        let t = lp.add_var(1.0, (0.0, f64::INFINITY));
        let vars: Vec<(microlp::Variable, microlp::Variable)> = points
            .iter()
            .map(|p| {
                (
                    lp.add_var(0.0, ((-radius).max(-p.x), radius.min(1.0 - p.x))),
                    lp.add_var(0.0, ((-radius).max(-p.y), radius.min(1.0 - p.y))),
                )
            })
            .collect();
        let h = 1e-7;
        for &(g, sign, line) in &active {
            let movers: Vec<usize> = match line {
                Line::Pair(i, j) => vec![i, j],
                Line::Partner(i, _) => vec![i],
            };
            let mut terms = vec![(t, -1.0)];
            let (a0, b0) = ends(points, line).unwrap();
            let base = area(a0, b0);
            for &m in &movers {
                for axis in 0..2 {
                    let mut moved = points.clone();
                    if axis == 0 {
                        moved[m].x += h;
                    } else {
                        moved[m].y += h;
                    }
                    let Some((a, b)) = ends(&moved, line) else { continue };
                    let da = (area(a, b) - base) / h;
                    // g = count/n − A (sign +1) or A − count/n (sign −1): ∇g = −sign·∇A.
                    let v = if axis == 0 { vars[m].0 } else { vars[m].1 };
                    terms.push((v, -sign * da));
                }
            }
            lp.add_constraint(&terms, ComparisonOp::Le, -g);
        }
        let Ok(microlp::SolveOutcome::Solution(solution)) = lp.solve() else {
            radius *= 0.5;
            continue;
        };
        let moved: Vec<Point> = points
            .iter()
            .zip(&vars)
            .map(|(p, (vx, vy))| {
                Point::new((p.x + solution[*vx]).clamp(0.0, 1.0), (p.y + solution[*vy]).clamp(0.0, 1.0))
            })
            .collect();
        let d_new = exact(&moved);
        if d_new < d {
            *points = moved;
            d = d_new;
            accepted += 1;
            radius = (radius * 1.5).min(0.5 / n as f64);
        } else {
            radius *= 0.5;
        }
        if radius < 1e-12 {
            break;
        }
    }
    (d, accepted)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).unwrap();
    let seconds: f64 = args.get(2).map_or(30.0, |s| s.parse().unwrap());
    let mut best = jaggies::text::parse_points(&text).unwrap().into_points();
    let n = best.len();
    let start = jaggies::discrepancy(&jaggies::SampleSet::new(best.clone()).unwrap()).value;
    let started = std::time::Instant::now();
    let (mut d, _) = polish(&mut best, 400);
    eprintln!("polished: {start} -> {d}");
    // Basin hopping: move a few points, polish, keep if better.
    let mut rng = jaggies::sampling::rng::Rng::new(7);
    let mut hops = 0;
    while started.elapsed().as_secs_f64() < seconds {
        hops += 1;
        let mut trial = best.clone();
        let moves = 1 + rng.below(3) as usize;
        let sigma = 0.6 / (n as f64).sqrt() * rng.unit();
        for _ in 0..moves {
            let i = rng.below(n as u64) as usize;
            trial[i] = Point::new(
                (trial[i].x + sigma * (2.0 * rng.unit() - 1.0)).clamp(0.0, 1.0),
                (trial[i].y + sigma * (2.0 * rng.unit() - 1.0)).clamp(0.0, 1.0),
            );
        }
        let (dt, _) = polish(&mut trial, 400);
        if dt < d {
            best = trial;
            d = dt;
            eprintln!("hop {hops} at {:.1} s: D = {d}", started.elapsed().as_secs_f64());
        }
    }
    eprintln!(
        "{start} -> {d} ({:+.2}%), {hops} hops, in {:.1} s",
        100.0 * (d / start - 1.0),
        started.elapsed().as_secs_f64()
    );
    print!("{}", jaggies::text::format_points(&best, Some("minimax-refined")));
}
