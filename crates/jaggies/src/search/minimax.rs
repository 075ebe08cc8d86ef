//! Minimax refinement: the optimiser's last steps, as linear programs on the near-maximal lines.
//!
//! # Design note
//!
//! *What.* Near a local minimum the half-plane discrepancy is the largest of many smooth functions
//! of the points. A candidate line (through two samples, or one sample's single-point partner,
//! [`boundary_partners`]) with its counts held fixed has the value `±(area(left side) − c)`, `c` a
//! constant, and the area moves smoothly with the points that define the line. Annealing reaches
//! such a minimum only to within its last step size. [`refine`] goes the rest of the way by
//! sequential linear programming with a trust region, the classical method for minimax problems
//! (Madsen 1975):
//!
//! ```text
//! minimise t  subject to  v_k + g_k · Δ ≤ t  for the near-maximal lines k,
//!                         |Δ|∞ ≤ r,  the moved points in the pixel,
//! ```
//!
//! then keeps the step exactly when the exact discrepancy of the moved set is lower. The radius
//! `r` doubles after a step that gains at least half of what the program predicted, and halves
//! after a step that is not kept.
//!
//! *How.*
//! - Lines ([`near_maximal_lines`]). For each centre, the other points are sorted by folded
//!   direction with the exact comparator ([`cmp_folded_directions`]). A line's count on its left is
//!   the points after the centre (lexicographically) with a later direction and the points before
//!   it with an earlier one; the points of its own direction are on it. Pencil keys at least two
//!   units apart decide a comparison by themselves ([`cmp_pencil_keys`]); only closer ones go to
//!   the exact comparator, so the order is the exact one. Each line through two
//!   samples is listed once per pair, from the pair's lower index; coincident points are one centre
//!   and count on every line through it. The single-point candidates are counted directly. Values
//!   are floating point: they only choose the constraints. Pairs closer than [`CLOSE`] spacings are
//!   left out, since their line turns arbitrarily under a small move and its gradient means nothing.
//! - Gradients ([`gradient`]). Central differences of [`area_left_of`] in the defining points'
//!   coordinates (a line's area is C¹ in them). For the midpoint chord the gradient is exact: the
//!   area is stationary as the chord turns about its midpoint, so moving the point translates the
//!   chord, and the area changes by the chord's length times the normal displacement.
//! - The program ([`microlp`]): one column per coordinate of a point on some kept line (the
//!   others stay where they are), at most [`max_lines`] rows, the largest values first.
//!
//! *Exactness.* Floating point proposes; the exact evaluator decides. The value returned is the
//! exact discrepancy of exactly the points returned, correctly rounded, and it is never above the
//! start's.
//!
//! *Complexity.* Per step: `O(n² log n)` exact comparisons for the lines, one linear program of at
//! most `4n + 64` rows over at most `2n + 1` columns, and one exact evaluation (counted in the
//! budget). It converges in 40 to 60 steps at n = 16 and 64, and about 130 at 256
//! (docs/benchmarks.md).
//!
//! *References.* K. Madsen, "An algorithm for minimax solution of overdetermined systems of
//! non-linear equations", J. Inst. Maths Applics 16 (1975) 321–328: the trust-region linear
//! program used here.

use crate::construct::area_left_of;
use crate::discrepancy::{boundary_partners, Evaluator};
use crate::error::Error;
use crate::predicates::{cmp_folded_directions, cmp_lex, cmp_pencil_keys, orient2d, pencil_key, Point, Sign};
use crate::progress::Progress;
use microlp::{ComparisonOp, OptimizationDirection, Problem, Variable};
use std::cmp::Ordering;

/// The first trust radius, in grid spacings `1/√n`.
const RADIUS_START: f64 = 0.01;
/// The largest trust radius, in spacings.
const RADIUS_MAX: f64 = 0.1;
/// The refinement ends when the radius falls below this, in spacings: far below any gain the
/// exact value can still show.
const RADIUS_MIN: f64 = 1e-9;
/// A line whose value is within this many radii of the largest is a row of the program: a step
/// of radius `r` moves the (at most four) coordinates of a line, each with a gradient of at most
/// about 2, so a line further below cannot reach the top.
const MARGIN_RADII: f64 = 8.0;
/// Pairs of points closer than this many spacings define no line for the program.
const CLOSE: f64 = 1e-6;
/// The step of the central differences (coordinates are in `[0, 1]`: the rounding of the area,
/// about `1e-16`, costs `1e-9` of the derivative).
const DIFFERENCE_STEP: f64 = 1e-7;

/// At most this many lines, the largest values first, are rows of the program for `n` points.
fn max_lines(n: usize) -> usize {
    4 * n + 64
}

/// What a candidate line is drawn through: its value is `sign · area_left_of(a, b) + constant`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Defined {
    /// The line through samples `a` and `b`, directed from `a` to `b`.
    Pair(usize, usize),
    /// The line from sample `point` to a fixed point of the boundary (a corner, or an edge's end).
    Fixed { point: usize, partner: Point },
    /// The chord whose midpoint is sample `point`, directed towards its end `end`.
    Chord { point: usize, end: Point },
}

/// A candidate line with its counts held fixed.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Line {
    defined: Defined,
    /// Its value `|area − count/n|` for the side and closure that make it largest.
    value: f64,
    /// `+1` when the value grows with the area left of the directed line (the open value), `−1`
    /// when it falls (the closed value).
    sign: f64,
}

/// The largest of a line's open and closed values, from its counts `left` (strictly left of the
/// directed line) and `on`, and the area left of it, with the sign of the area in it.
fn value_of(left: u32, on: u32, area: f64, n: f64) -> (f64, f64) {
    let closed = f64::from(left + on) / n - area;
    let open = area - f64::from(left) / n;
    if closed >= open {
        (closed, -1.0)
    } else {
        (open, 1.0)
    }
}

/// Every candidate line whose value is within `margin` of the largest (computed in floating
/// point, with exact counts), largest first (ties in the order of listing), at most
/// [`max_lines`]; and the largest value.
fn near_maximal_lines(points: &[Point], margin: f64) -> (f64, Vec<Line>) {
    let n = points.len();
    let weight = n as f64;
    let close = CLOSE / weight.sqrt();
    let mut lines: Vec<Line> = Vec::new();
    let mut largest = f64::NEG_INFINITY;
    let mut offer = |line: Line, lines: &mut Vec<Line>| {
        if line.value >= largest - margin {
            largest = largest.max(line.value);
            lines.push(line);
        }
    };
    // (the lexicographically smaller and larger of the centre and the other point, the other's
    // index, whether it is after the centre, the direction's pencil key)
    let mut others: Vec<(Point, Point, usize, bool, u32)> = Vec::with_capacity(n);
    // The exact order of folded directions, decided by the keys when they are far enough apart.
    let order = |a: &(Point, Point, usize, bool, u32), b: &(Point, Point, usize, bool, u32)| {
        cmp_pencil_keys(a.4, b.4).unwrap_or_else(|| cmp_folded_directions(a.0, a.1, b.0, b.1))
    };
    for (i, &centre) in points.iter().enumerate() {
        others.clear();
        let mut coincident = 0u32;
        let mut first_copy = true;
        for (j, &p) in points.iter().enumerate() {
            match cmp_lex(centre, p) {
                Ordering::Equal => {
                    coincident += 1;
                    first_copy &= j >= i;
                }
                Ordering::Less => others.push((centre, p, j, true, pencil_key(centre, p, Sign::Positive))),
                Ordering::Greater => others.push((p, centre, j, false, pencil_key(centre, p, Sign::Negative))),
            }
        }
        // Coincident points: one centre, the first copy.
        if !first_copy {
            continue;
        }
        others.sort_by(order);
        let after_total = others.iter().filter(|o| o.3).count() as u32;
        // After the centre with a direction up to the group's, before it with an earlier one.
        let (mut after_up_to, mut before_earlier) = (0u32, 0u32);
        let mut start = 0;
        while start < others.len() {
            let (lo, hi) = (others[start].0, others[start].1);
            let mut end = start + 1;
            while end < others.len() && order(&others[start], &others[end]) == Ordering::Equal {
                end += 1;
            }
            let group = &others[start..end];
            let after_here = group.iter().filter(|o| o.3).count() as u32;
            after_up_to += after_here;
            let left = after_total - after_up_to + before_earlier;
            let on = group.len() as u32 + coincident;
            let mut area = None;
            for &(a, b, j, after, _) in group {
                if j < i || (b.x - a.x).hypot(b.y - a.y) < close {
                    continue;
                }
                let area = *area.get_or_insert_with(|| area_left_of(lo, hi));
                let (value, sign) = value_of(left, on, area, weight);
                let defined = if after { Defined::Pair(i, j) } else { Defined::Pair(j, i) };
                offer(Line { defined, value, sign }, &mut lines);
            }
            before_earlier += group.len() as u32 - after_here;
            start = end;
        }
        // The single-point candidates through this centre.
        let chord = centre.x != 0.5 && centre.y != 0.5;
        for (k, &partner) in boundary_partners(centre).as_slice().iter().enumerate() {
            let (mut left, mut on) = (0u32, 0u32);
            for &r in points {
                match orient2d(centre, partner, r) {
                    Sign::Positive => left += 1,
                    Sign::Zero => on += 1,
                    Sign::Negative => {}
                }
            }
            let (value, sign) = value_of(left, on, area_left_of(centre, partner), weight);
            // The generic point's first partner is its midpoint chord's end.
            let defined = if chord && k == 0 {
                Defined::Chord { point: i, end: partner }
            } else {
                Defined::Fixed { point: i, partner }
            };
            offer(Line { defined, value, sign }, &mut lines);
        }
    }
    lines.retain(|l| l.value >= largest - margin);
    // Stable: ties keep the order of listing.
    lines.sort_by(|a, b| b.value.total_cmp(&a.value));
    lines.truncate(max_lines(n));
    (largest, lines)
}

/// The gradient of a line's value in the coordinates `2i` (x of point `i`) and `2i + 1` (y),
/// appended to `out` as (coordinate, derivative).
fn gradient(points: &[Point], line: &Line, out: &mut Vec<(usize, f64)>) {
    let h = DIFFERENCE_STEP;
    let nudged = |p: Point, axis: usize, by: f64| {
        if axis == 0 {
            Point::new(p.x + by, p.y)
        } else {
            Point::new(p.x, p.y + by)
        }
    };
    match line.defined {
        Defined::Chord { point, end } => {
            // d area_left / dp = −(chord length) · (unit left normal) = (2(q − p)_y, −2(q − p)_x).
            let p = points[point];
            out.push((2 * point, line.sign * 2.0 * (end.y - p.y)));
            out.push((2 * point + 1, line.sign * -2.0 * (end.x - p.x)));
        }
        Defined::Fixed { point, partner } => {
            let p = points[point];
            for axis in 0..2 {
                let d = area_left_of(nudged(p, axis, h), partner) - area_left_of(nudged(p, axis, -h), partner);
                out.push((2 * point + axis, line.sign * d / (2.0 * h)));
            }
        }
        Defined::Pair(a, b) => {
            let (pa, pb) = (points[a], points[b]);
            for axis in 0..2 {
                let d = area_left_of(nudged(pa, axis, h), pb) - area_left_of(nudged(pa, axis, -h), pb);
                out.push((2 * a + axis, line.sign * d / (2.0 * h)));
                let d = area_left_of(pa, nudged(pb, axis, h)) - area_left_of(pa, nudged(pb, axis, -h));
                out.push((2 * b + axis, line.sign * d / (2.0 * h)));
            }
        }
    }
}

/// The program's step for `lines` within `radius`: the moved points and the predicted largest
/// value; `None` when the program fails or its answer is not finite.
fn step(points: &[Point], lines: &[Line], radius: f64) -> Option<(Vec<Point>, f64)> {
    let mut rows: Vec<Vec<(usize, f64)>> = Vec::with_capacity(lines.len());
    let mut columns: Vec<Option<Variable>> = vec![None; 2 * points.len()];
    let mut problem = Problem::new(OptimizationDirection::Minimize);
    let t = problem.add_var(1.0, (f64::NEG_INFINITY, f64::INFINITY));
    for line in lines {
        let mut row = Vec::with_capacity(4);
        gradient(points, line, &mut row);
        if row.iter().any(|&(_, g)| !g.is_finite()) {
            return None;
        }
        for &(k, _) in &row {
            if columns[k].is_none() {
                let x = if k % 2 == 0 { points[k / 2].x } else { points[k / 2].y };
                columns[k] = Some(problem.add_var(0.0, ((-radius).max(-x), radius.min(1.0 - x))));
            }
        }
        rows.push(row);
    }
    for (line, row) in lines.iter().zip(&rows) {
        let mut terms: Vec<(Variable, f64)> = row.iter().map(|&(k, g)| (columns[k].expect("made above"), g)).collect();
        terms.push((t, -1.0));
        problem.add_constraint(&terms, ComparisonOp::Le, -line.value);
    }
    let solution = problem.solve().ok()?.into_solution().ok()?;
    let predicted = solution.var_value(t);
    let mut moved = points.to_vec();
    for (k, column) in columns.iter().enumerate() {
        if let Some(v) = column {
            let delta = solution.var_value(*v);
            if !delta.is_finite() {
                return None;
            }
            let p = &mut moved[k / 2];
            let c = if k % 2 == 0 { &mut p.x } else { &mut p.y };
            // In the pixel, and never −0.0.
            *c = (*c + delta).clamp(0.0, 1.0) + 0.0;
        }
    }
    predicted.is_finite().then_some((moved, predicted))
}

/// What [`refine`] made.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Refined {
    /// The refined set (the start when no step was kept).
    pub points: Vec<Point>,
    /// Its exact discrepancy, correctly rounded.
    pub value: f64,
    /// Exact evaluations spent.
    pub evaluations: usize,
}

/// Refines a valid sample set `start` of exact discrepancy `start_value` by minimax steps (see the
/// design note), spending at most `budget` exact evaluations, each reported to `progress`.
pub(crate) fn refine(
    start: &[Point],
    start_value: f64,
    budget: usize,
    evaluator: &mut Evaluator,
    progress: &dyn Progress,
) -> Result<Refined, Error> {
    let spacing = 1.0 / (start.len() as f64).sqrt();
    let mut points = start.to_vec();
    let mut value = start_value;
    let mut evaluations = 0;
    let mut radius = RADIUS_START * spacing;
    while evaluations < budget && radius >= RADIUS_MIN * spacing {
        let (largest, lines) = near_maximal_lines(&points, MARGIN_RADII * radius);
        let Some((moved, predicted)) = step(&points, &lines, radius) else {
            radius *= 0.5;
            continue;
        };
        if moved == points {
            radius *= 0.5;
            continue;
        }
        let moved_value = evaluator.evaluate_valid(&moved).value;
        evaluations += 1;
        if !progress.advance(1) {
            return Err(Error::Cancelled);
        }
        if moved_value < value {
            let gain = value - moved_value;
            if gain >= 0.5 * (largest - predicted) {
                radius = (2.0 * radius).min(RADIUS_MAX * spacing);
            }
            points = moved;
            value = moved_value;
        } else {
            radius *= 0.5;
        }
    }
    Ok(Refined { points, value, evaluations })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discrepancy::brute;
    use crate::progress::Quiet;
    use crate::sample_set::SampleSet;
    use crate::sampling::{generate, Kind};

    /// Every line's value, recounted from scratch for its directed line (the oracle of the sweep's
    /// counts).
    fn recounted(points: &[Point], line: &Line) -> f64 {
        let (a, b) = match line.defined {
            Defined::Pair(a, b) => (points[a], points[b]),
            Defined::Fixed { point, partner } => (points[point], partner),
            Defined::Chord { point, end } => (points[point], end),
        };
        let left = points.iter().filter(|&&r| orient2d(a, b, r) == Sign::Positive).count() as u32;
        let on = points.iter().filter(|&&r| orient2d(a, b, r) == Sign::Zero).count() as u32;
        value_of(left, on, area_left_of(a, b), points.len() as f64).0
    }

    fn degenerate_sets() -> Vec<(&'static str, Vec<Point>)> {
        let grid: Vec<Point> =
            (0..16).map(|k| Point::new((k % 4) as f64 / 4.0 + 0.125, (k / 4) as f64 / 4.0 + 0.125)).collect();
        let mut duplicates = generate(Kind::Random, 9, 4).unwrap().into_points();
        duplicates.extend_from_slice(&duplicates.clone()[..3]);
        let edges = vec![
            Point::new(0.0, 0.0),
            Point::new(0.5, 0.0),
            Point::new(1.0, 0.3),
            Point::new(0.5, 0.5),
            Point::new(0.5, 0.9),
            Point::new(0.0, 0.5),
            Point::new(0.2, 1.0),
        ];
        let random = generate(Kind::Random, 24, 7).unwrap().into_points();
        // Tiny coordinates: the whole set within 1e-300 (and within subnormals) of the origin.
        let scaled = |by: f64| random.iter().map(|p| Point::new(p.x * by, p.y * by)).collect::<Vec<_>>();
        vec![
            ("grid", grid),
            ("duplicates", duplicates),
            ("edges", edges),
            ("tiny", scaled(1e-300)),
            ("subnormal", scaled(1e-310)),
            ("random", random),
        ]
    }

    #[test]
    fn the_sweeps_counts_are_the_recounts_and_its_largest_line_is_the_exact_discrepancy() {
        for (name, points) in degenerate_sets() {
            let (largest, lines) = near_maximal_lines(&points, f64::INFINITY);
            assert!(!lines.is_empty(), "{name}");
            for line in &lines {
                assert_eq!(line.value, recounted(&points, line), "{name}: {line:?}");
            }
            // Every candidate line of the definition is listed, so the largest is D (up to the
            // float rounding of the value, which the exact evaluation removes).
            let exact = brute::discrepancy(&SampleSet::new(points.clone()).unwrap()).value;
            assert!((largest - exact).abs() <= 1e-15, "{name}: {largest} against {exact}");
        }
    }

    #[test]
    fn gradients_are_the_central_differences_of_the_recounted_values() {
        let points = generate(Kind::Jittered, 16, 3).unwrap().into_points();
        let (_, lines) = near_maximal_lines(&points, f64::INFINITY);
        let mut checked = [0usize; 3];
        for line in &lines {
            let mut g = Vec::new();
            gradient(&points, line, &mut g);
            for &(k, derivative) in &g {
                // The value as a function of coordinate k, with the line redefined from the moved
                // points (a chord's end moves with its midpoint) and its counts held fixed.
                let at = |by: f64| {
                    let mut moved = points.clone();
                    let p = &mut moved[k / 2];
                    if k % 2 == 0 {
                        p.x += by
                    } else {
                        p.y += by
                    }
                    let defined = match line.defined {
                        Defined::Chord { point, .. } => {
                            Defined::Chord { point, end: boundary_partners(moved[point]).as_slice()[0] }
                        }
                        d => d,
                    };
                    let (a, b) = match defined {
                        Defined::Pair(a, b) => (moved[a], moved[b]),
                        Defined::Fixed { point, partner } => (moved[point], partner),
                        Defined::Chord { point, end } => (moved[point], end),
                    };
                    line.sign * area_left_of(a, b)
                };
                let h = 1e-6;
                let numeric = (at(h) - at(-h)) / (2.0 * h);
                assert!((numeric - derivative).abs() < 1e-6, "{line:?} coordinate {k}: {derivative} against {numeric}");
            }
            checked[match line.defined {
                Defined::Pair(..) => 0,
                Defined::Fixed { .. } => 1,
                Defined::Chord { .. } => 2,
            }] += 1;
        }
        assert!(checked[0] > 0 && checked[2] > 0, "{checked:?}");
    }

    #[test]
    fn refinement_never_rises_and_reports_the_exact_value_of_its_points() {
        for (name, points) in degenerate_sets() {
            let set = SampleSet::new(points.clone()).unwrap();
            let start = brute::discrepancy(&set).value;
            let refined = refine(&points, start, 60, &mut Evaluator::new(), &Quiet).unwrap();
            assert!(refined.evaluations <= 60, "{name}");
            assert!(refined.value <= start, "{name}: {} above {start}", refined.value);
            let again = SampleSet::new(refined.points.clone()).unwrap();
            assert_eq!(refined.value, brute::discrepancy(&again).value, "{name}");
            assert_eq!(refined.points.len(), points.len());
        }
    }

    #[test]
    fn refinement_improves_a_jittered_set_and_is_deterministic() {
        let points = generate(Kind::Jittered, 16, 11).unwrap().into_points();
        let start = brute::discrepancy(&SampleSet::new(points.clone()).unwrap()).value;
        let a = refine(&points, start, 200, &mut Evaluator::new(), &Quiet).unwrap();
        let b = refine(&points, start, 200, &mut Evaluator::new(), &Quiet).unwrap();
        assert_eq!(a, b);
        assert!(a.value < 0.95 * start, "{} from {start}", a.value);
    }

    #[test]
    fn refinement_stops_when_cancelled() {
        let points = generate(Kind::Random, 16, 2).unwrap().into_points();
        let start = brute::discrepancy(&SampleSet::new(points.clone()).unwrap()).value;
        let never = |_: u64| false;
        assert_eq!(refine(&points, start, 50, &mut Evaluator::new(), &never), Err(Error::Cancelled));
    }
}
