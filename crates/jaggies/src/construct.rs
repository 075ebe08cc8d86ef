//! Floating-point constructions: quantities that are *measured*, never used to decide.
//!
//! # Design note
//!
//! *What.* The area of the part of the pixel on one side of a line, three ways: by clipping the unit
//! square ([`area_left_of`], any line), by a chord whose exit edges are known ([`area_left_of_chord`],
//! the rotational sweep), and four lines at once through an interior point
//! ([`areas_left_of_lines_through_interior`], the small-set kernel). Which corners are on which side
//! is decided exactly by [`orient2d`] (or, in the sweep, by exact events); only crossing points and
//! shoelace sums are floating point.
//!
//! *Finite for every input.* Crossings are computed parameter first, `t = (X − a.x) / dx`, then
//! `y = a.y + t·dy`, with the direction `(dx, dy)` scaled by a power of two (exactly) so that its
//! larger component is in `[1, 2)`. A crossing is only needed where the line really meets that edge,
//! so `|t·dy| ≤ 1` there and nothing overflows, however close the two points are (`5e-324` apart
//! included); slopes `dy/dx`, which overflow for nearly coincident points, are never formed. The
//! vector formula takes reciprocals and is only given directions whose larger component is at least
//! `2^-500` (its callers check); its infinite intermediate values are clamped, never NaN.
//!
//! *Error bounds* (`u = 2^-53`, coordinates in `[0, 1]`). A crossing coordinate: the differences,
//! the division, the product and the sum each round once, relative to quantities at most 1 where the
//! crossing lies on the edge: within `6u`. [`area_left_of`]: two inexact coordinates enter two cross
//! products each (`24u`), and the shoelace sum of at most six terms adds at most `48u`: twice the area
//! within `72u`, the area within `36u`. [`area_left_of_chord`]: within `20u` by the same count.
//! [`areas_left_of_lines_through_interior`]: the exit parameters within `5u` relative, the clamped
//! edge terms within `8u`, the chord term within `21u` (chord length at most `√2`): within `23u`.
//! So every constructed area is within `43u` of the exact one; [`crate::discrepancy`] relies on that
//! bound (its `VALUE_ERROR`), and the tests compare all three with exact rational areas.

use crate::predicates::{orient2d, Point, Sign};
use wide::f64x4;

/// The corners of the pixel, counter-clockwise from the origin.
pub const PIXEL_CORNERS: [Point; 4] =
    [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];

/// `(b − a)` rounded and scaled by a power of two so that its larger component is in `[1, 2)`:
/// the direction of the line `a → b`, with neither component overflowing a later division.
#[inline]
fn scaled_direction(a: Point, b: Point) -> (f64, f64) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let larger = dx.abs().max(dy.abs());
    debug_assert!(larger > 0.0, "a line needs two distinct points");
    // Subnormal: scale up by 2^600 first (exact), so that the exponent below is that of a normal.
    let (dx, dy, larger) = if larger < f64::MIN_POSITIVE {
        (dx * TWO_TO_600, dy * TWO_TO_600, larger * TWO_TO_600)
    } else {
        (dx, dy, larger)
    };
    let exponent = ((larger.to_bits() >> 52) & 0x7ff) as i64 - 1023;
    let scale = f64::from_bits(((1023 - exponent) as u64) << 52);
    (dx * scale, dy * scale)
}

const TWO_TO_600: f64 = f64::from_bits((1023 + 600) << 52);

/// Where the line through `a` with (scaled) direction `d` crosses pixel edge `edge` (0 bottom, 1
/// right, 2 top, 3 left). Only called when the edge's corners are strictly on opposite sides of the
/// line, so the line meets the edge and is not parallel to it: the denominator is non-zero and the
/// parameter times the other component is at most 1 in size.
#[inline]
fn edge_crossing(a: Point, d: (f64, f64), edge: usize) -> Point {
    match edge {
        0 | 2 => {
            let y = if edge == 0 { 0.0 } else { 1.0 };
            let t = (y - a.y) / d.1;
            Point::new((a.x + t * d.0).clamp(0.0, 1.0), y)
        }
        _ => {
            let x = if edge == 1 { 1.0 } else { 0.0 };
            let t = (x - a.x) / d.0;
            Point::new(x, (a.y + t * d.1).clamp(0.0, 1.0))
        }
    }
}

/// The polygon `{z ∈ [0,1]² : orient2d(a, b, z) ≥ 0}` (the closed part of the pixel to the left of
/// the directed line `a → b`), counter-clockwise; at most 6 vertices.
#[inline]
pub fn clip_pixel_left_of(a: Point, b: Point) -> (usize, [Point; 6]) {
    // Spelled out rather than `PIXEL_CORNERS.map(..)`: the closure form is not inlined, and this
    // is the inner loop of every algorithm.
    let side = [
        orient2d(a, b, PIXEL_CORNERS[0]),
        orient2d(a, b, PIXEL_CORNERS[1]),
        orient2d(a, b, PIXEL_CORNERS[2]),
        orient2d(a, b, PIXEL_CORNERS[3]),
    ];
    let mut polygon = [Point::default(); 6];
    let mut len = 0;
    let mut direction = None;
    for i in 0..4 {
        let j = (i + 1) % 4;
        if side[i] != Sign::Negative {
            polygon[len] = PIXEL_CORNERS[i];
            len += 1;
        }
        let crosses = matches!((side[i], side[j]), (Sign::Positive, Sign::Negative) | (Sign::Negative, Sign::Positive));
        if crosses {
            let d = *direction.get_or_insert_with(|| scaled_direction(a, b));
            polygon[len] = edge_crossing(a, d, i);
            len += 1;
        }
    }
    (len, polygon)
}

/// The area of the part of the pixel to the left of the directed line `a → b` (open or closed: the
/// same number). `a ≠ b`.
#[inline]
pub fn area_left_of(a: Point, b: Point) -> f64 {
    let (len, polygon) = clip_pixel_left_of(a, b);
    polygon_area(&polygon[..len])
}

/// A side of the pixel, numbered counter-clockwise from the bottom (edge `e` runs from corner `e` to
/// corner `e + 1` of [`PIXEL_CORNERS`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    Bottom = 0,
    Right = 1,
    Top = 2,
    Left = 3,
}

/// The area of the pixel to the left of the directed line through `c` with direction `u`, when the
/// caller has decided (exactly) which edges the forward ray `c + t·u, t > 0` and the backward ray
/// leave the pixel by. `c` lies strictly inside the pixel and `u.0 ≥ 0`, `u ≠ 0`, so the forward exit
/// is on the bottom, right or top edge and the backward one on the top, left or bottom edge. When
/// the line passes through a corner either adjacent edge may be named: both give that corner. The
/// direction must be regular ([`direction_is_regular`]; callers take [`area_left_of`] otherwise).
///
/// The left side is the polygon: forward exit `F`, the corners counter-clockwise from `F`'s edge to
/// the backward exit's edge, backward exit `B`. Its shoelace sum is
/// `F × first + (the corners' own sum) + last × B + B × F`, where the corners and their sum depend
/// only on the two edges: table lookups. With both crossings of each ray computed and selected by
/// index, there is no branch on the shape, which a predictor would miss for every other line (the
/// shapes vary from line to line); this is what makes the rotational sweeps cheap.
#[inline]
pub fn area_left_of_chord(c: Point, u: (f64, f64), forward: Edge, backward: Edge) -> f64 {
    let (ux, uy) = u;
    debug_assert!(direction_is_regular(ux, uy), "the chord formula needs a regular direction: {u:?}");
    // Crossings with the four edge lines, clamped into the pixel (for a line along an edge, or
    // parallel to one, the unused crossings are infinite and get clamped, never selected). The
    // slopes are finite for a regular direction (at most 2^1000), and where a crossing is used,
    // `|(y − c.y)·r| ≤ 1`.
    let s = uy / ux;
    let r = ux / uy;
    // max/min rather than clamp: measured branch mispredictions with clamp, and a NaN becomes 0.
    #[allow(clippy::manual_clamp)]
    let x_on = |y: f64| (c.x + (y - c.y) * r).max(0.0).min(1.0);
    #[allow(clippy::manual_clamp)]
    let y_on = |x: f64| (c.y + (x - c.x) * s).max(0.0).min(1.0);
    let exits = [
        Point::new(x_on(0.0), 0.0), // bottom
        Point::new(1.0, y_on(1.0)), // right
        Point::new(x_on(1.0), 1.0), // top
        Point::new(0.0, y_on(0.0)), // left
    ];
    let (f_edge, b_edge) = (forward as usize, backward as usize);
    let (f, b) = (exits[f_edge], exits[b_edge]);
    // Edge e runs from corner e to corner e + 1 (counter-clockwise); the corners left of the line are
    // corners f_edge + 1 ..= b_edge (cyclically).
    let first = PIXEL_CORNERS[(f_edge + 1) % 4];
    let last = PIXEL_CORNERS[b_edge];
    let cross = |p: Point, q: Point| p.x * q.y - q.x * p.y;
    let twice = cross(f, first) + CORNER_CHAIN[f_edge][b_edge] + cross(last, b) + cross(b, f);
    twice / 2.0
}

/// The areas of the pixel to the left of four directed lines through `c`, with directions
/// `(ux[k], uy[k])`, for `c` strictly inside the pixel and folded directions (`ux > 0`, or `ux = +0`
/// and `uy > 0`), without knowing which edges the lines leave by: no table, no branch, four lines
/// side by side.
///
/// By Green's theorem `2A = ∮ x dy − y dx` around the left part. Along the bottom (`y = 0, dy = 0`)
/// and the left edge (`x = 0, dx = 0`) the integrand vanishes; along the right edge it is the
/// length of the part left of the line, along the top edge likewise (traversed right to left,
/// `−y dx = |dx|`); along the chord from the backward exit `B = c − t_b·u` to the forward exit
/// `F = c + t_f·u` it is `B × F = (t_f + t_b)·(c × u)`. So
/// `2A = right + top + (t_f + t_b)·(c × u)`, where `t_f, t_b` are the smaller positive exit
/// parameters over the two axes. A direction along an axis makes the other axis's parameters and
/// slope infinite (`1/+0 = +∞` with a positive numerator), never NaN, so the minima and clamps are
/// right without a case (and the NaN-blind `fast_min`/`fast_max` are safe). The directions must be
/// regular ([`direction_is_regular`]): a component within `2^-1000` of zero would overflow its
/// reciprocal and give a wrong exit parameter. Every term is at most about 2 in size, each with a
/// few roundings, and there is no fused multiply-add: the areas are the same on every platform and
/// within `23·2^-53` of the exact areas of the lines through `c` with directions `u` (see the design
/// note).
#[inline]
pub fn areas_left_of_lines_through_interior(c: Point, ux: f64x4, uy: f64x4) -> f64x4 {
    let (zero, one) = (f64x4::ZERO, f64x4::ONE);
    let (cx, cy) = (f64x4::splat(c.x), f64x4::splat(c.y));
    let (ix, iy) = (one / ux, one / uy);
    let up = uy.simd_ge(zero);
    let unit = |v: f64x4| v.fast_max(zero).fast_min(one);
    let forward = ((one - cx) * ix).fast_min(up.select(one - cy, -cy) * iy);
    let backward = (cx * ix).fast_min(up.select(cy, cy - one) * iy);
    // Where the lines meet x = 1 and y = 1; the left side is above the first (ux ≥ 0) and, for an
    // upward line, left of the second.
    let right = one - unit(cy + (one - cx) * (uy * ix));
    let crossing_top = unit(cx + (one - cy) * (ux * iy));
    let top = up.select(crossing_top, one - crossing_top);
    f64x4::splat(0.5) * (right + top + (forward + backward) * (cx * uy - cy * ux))
}

/// Whether the fast formulas ([`area_left_of_chord`], [`areas_left_of_lines_through_interior`]) may
/// be given the direction `(ux, uy)`: each component is zero or at least `2^-1000` in size. Their
/// quotients and reciprocals are then at most `2^1000`, so nothing overflows, and an infinite
/// quotient (a zero component) only ever meets a non-zero factor. A component below that (two
/// points closer than `2^-1000` in one coordinate, but not equal) goes to [`area_left_of`].
#[inline]
pub fn direction_is_regular(ux: f64, uy: f64) -> bool {
    (ux == 0.0 || ux.abs() >= SMALLEST_REGULAR_COMPONENT) && (uy == 0.0 || uy.abs() >= SMALLEST_REGULAR_COMPONENT)
}

/// `2^-1000`: see [`direction_is_regular`].
pub const SMALLEST_REGULAR_COMPONENT: f64 = f64::from_bits((1023 - 1000) << 52);

/// Whether every direction between these points of the pixel and their single-point partners is
/// regular ([`direction_is_regular`]), decided once per set: it is so when every non-zero
/// coordinate is at least `2^-900`. Two distinct doubles of at least `2^-900` differ by at least
/// the smaller one's ulp, `2^-952`, and one of them minus zero is at least `2^-900`; the partners'
/// coordinates are `0`, `1`, the points' own, twice them, or `2p − 1 ≥ 2^-52` (for `p > 1/2`),
/// so the same holds for them.
pub fn coordinates_are_regular(points: &[Point]) -> bool {
    const SMALLEST: f64 = f64::from_bits((1023 - 900) << 52);
    // Branch-free over the whole set (it vectorises): the smallest non-zero coordinate.
    let smallest = points.iter().fold(f64::INFINITY, |m, p| {
        let x = if p.x == 0.0 { f64::INFINITY } else { p.x };
        let y = if p.y == 0.0 { f64::INFINITY } else { p.y };
        m.min(x).min(y)
    });
    smallest >= SMALLEST
}

/// `CORNER_CHAIN[f][b]`: the shoelace sum along the pixel's corners from corner `f + 1` to corner `b`
/// counter-clockwise. With corners (0,0), (1,0), (1,1), (0,1), the only non-zero steps are
/// (1,0) → (1,1) and (1,1) → (0,1), each 1.
const CORNER_CHAIN: [[f64; 4]; 4] = {
    let step = [0.0, 1.0, 1.0, 0.0]; // cross(corner k, corner k + 1)
    let mut table = [[0.0; 4]; 4];
    let mut f = 0;
    while f < 4 {
        let mut b = 0;
        while b < 4 {
            let mut sum = 0.0;
            let mut k = (f + 1) % 4;
            while k != b {
                sum += step[k];
                k = (k + 1) % 4;
            }
            table[f][b] = sum;
            b += 1;
        }
        f += 1;
    }
    table
};

/// The signed area of a simple polygon (positive when counter-clockwise), by the shoelace formula.
pub fn polygon_area(polygon: &[Point]) -> f64 {
    if polygon.len() < 3 {
        return 0.0;
    }
    let mut twice = 0.0;
    for i in 0..polygon.len() {
        let p = polygon[i];
        let q = polygon[(i + 1) % polygon.len()];
        twice += p.x * q.y - q.x * p.y;
    }
    twice / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chord_areas_match_the_clipping() {
        // Every (forward, backward) edge pair, against the general clipping construction.
        let c = Point::new(0.3, 0.6);
        let mut checked = 0;
        for k in 0..3600 {
            let angle = -std::f64::consts::FRAC_PI_2 + (k as f64 + 0.5) * std::f64::consts::PI / 3600.0;
            let u = (angle.cos(), angle.sin());
            let b = Point::new(c.x + u.0, c.y + u.1);
            let forward = [Edge::Bottom, Edge::Right, Edge::Top]
                .into_iter()
                .find(|&e| {
                    let t = match e {
                        Edge::Bottom => -c.y / u.1,
                        Edge::Top => (1.0 - c.y) / u.1,
                        _ => (1.0 - c.x) / u.0,
                    };
                    let p = Point::new(c.x + t * u.0, c.y + t * u.1);
                    t > 0.0 && (-1e-12..=1.0 + 1e-12).contains(&p.x) && (-1e-12..=1.0 + 1e-12).contains(&p.y)
                })
                .unwrap();
            let backward = [Edge::Top, Edge::Left, Edge::Bottom]
                .into_iter()
                .find(|&e| {
                    let t = match e {
                        Edge::Bottom => -c.y / u.1,
                        Edge::Top => (1.0 - c.y) / u.1,
                        _ => -c.x / u.0,
                    };
                    let p = Point::new(c.x + t * u.0, c.y + t * u.1);
                    t < 0.0 && (-1e-12..=1.0 + 1e-12).contains(&p.x) && (-1e-12..=1.0 + 1e-12).contains(&p.y)
                })
                .unwrap();
            let a = area_left_of_chord(c, u, forward, backward);
            assert!((a - area_left_of(c, b)).abs() < 1e-14, "angle {angle}: {a} vs {}", area_left_of(c, b));
            checked += 1;
        }
        assert_eq!(checked, 3600);
    }

    #[test]
    fn interior_line_areas_match_the_clipping() {
        // Random centres and folded directions, the axis directions, and lines through corners.
        // Coordinates are multiples of 2^-20 and directions of 2^-40, so that `b = c + u` is exact
        // and the clipping sees the very same line.
        let mut state = 0x9e3779b97f4a7c15u64;
        let mut bits = |k: u32| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> (64 - k)) as f64
        };
        let (coarse, fine) = (2f64.powi(-20), 2f64.powi(-40));
        let mut worst = 0.0f64;
        let mut checked = 0;
        for k in 0..20000 {
            let c = Point::new(bits(20).max(1.0) * coarse, bits(20).max(1.0) * coarse);
            let mut u = [(0.0, 1.0), (1.0, 0.0), (1.0 - c.x, 1.0 - c.y), (1.0 - c.x, -c.y)];
            if k % 2 == 1 {
                // Random folded directions, two of them within 2^-32 of an axis.
                u = [
                    (bits(20) * coarse, (bits(20) - 524288.0) * coarse),
                    ((bits(20) + 1.0) * coarse, (bits(8) - 128.0) * fine),
                    (bits(8) * fine, (bits(20) + 1.0) * coarse),
                    (bits(8) * fine, -(bits(20) + 1.0) * coarse),
                ];
                for d in &mut u {
                    if d.0 == 0.0 && d.1 <= 0.0 {
                        *d = (1.0, 0.0);
                    }
                }
            }
            let areas = areas_left_of_lines_through_interior(c, f64x4::new(u.map(|d| d.0)), f64x4::new(u.map(|d| d.1)));
            for (area, d) in areas.to_array().into_iter().zip(u) {
                let b = Point::new(c.x + d.0, c.y + d.1);
                worst = worst.max((area - area_left_of(c, b)).abs());
                checked += 1;
            }
        }
        assert_eq!(checked, 80000);
        assert!(worst < 1e-15, "largest difference {worst:e}");
    }

    #[test]
    fn areas_of_simple_cuts() {
        let p = Point::new;
        // Horizontal line y = 0.25, directed right: the left side is above.
        assert_eq!(area_left_of(p(0.0, 0.25), p(1.0, 0.25)), 0.75);
        assert_eq!(area_left_of(p(1.0, 0.25), p(0.0, 0.25)), 0.25);
        // The diagonal.
        assert_eq!(area_left_of(p(0.0, 0.0), p(1.0, 1.0)), 0.5);
        // Along the left edge, directed up: the left side is outside the pixel.
        assert_eq!(area_left_of(p(0.0, 0.0), p(0.0, 1.0)), 0.0);
        assert_eq!(area_left_of(p(0.0, 1.0), p(0.0, 0.0)), 1.0);
        // Corner cut x + y = 0.5 directed from (0.5,0) to (0,0.5): the left side holds the corner.
        assert!((area_left_of(p(0.5, 0.0), p(0.0, 0.5)) - 0.125).abs() < 1e-16);
        // A line missing the pixel.
        assert_eq!(area_left_of(p(2.0, 0.0), p(2.0, 1.0)), 1.0);
    }
}
