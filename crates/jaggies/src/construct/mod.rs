//! Floating-point constructions: quantities that are *measured*, never used to decide.
//!
//! # Design note
//!
//! *What.* The area of the part of the pixel on one side of a line, three ways: by clipping the unit
//! square ([`area_left_of`], any line), by a chord whose exit edges are known (`area_left_of_chord`,
//! the rotational sweep), and four lines at once through an interior point
//! (`areas_left_of_lines_through_interior`, the small-set kernel). Which corners are on which side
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
//! within `72u`, the area within `36u`. `area_left_of_chord`: within `20u` by the same count.
//! `areas_left_of_lines_through_interior`: the exit parameters within `5u` relative, the clamped
//! edge terms within `8u`, the chord term within `21u` (chord length at most `√2`): within `23u`.
//! So every constructed area is within `43u` of the exact one; [`crate::discrepancy`](mod@crate::discrepancy) relies on that
//! bound (its `VALUE_ERROR`), and the tests compare all three with exact rational areas.

pub(crate) mod fast;
pub mod polygon;

pub use polygon::{clip_to_halfplane, line_in_pixel, polygon_area};

use crate::predicates::{orient2d, Point, Sign};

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

#[cfg(test)]
mod tests {
    use super::fast::*;
    use super::*;
    use wide::f64x4;

    #[test]
    fn chord_areas_match_the_clipping() {
        // Every (forward, backward) edge pair, against the general clipping construction.
        let c = Point::new(0.3, 0.6);
        let mut checked = 0;
        for k in 0..3600 {
            let angle = -std::f64::consts::FRAC_PI_2 + (k as f64 + 0.5) * std::f64::consts::PI / 3600.0;
            let u = (angle.cos(), angle.sin());
            let b = Point::new(c.x + u.0, c.y + u.1);
            // The edge the line `c + t·u` leaves the pixel by, forward (`t > 0`) or backward.
            let leaves_by = |edges: [Edge; 3], forward: bool| {
                edges
                    .into_iter()
                    .find(|&e| {
                        let t = match e {
                            Edge::Bottom => -c.y / u.1,
                            Edge::Top => (1.0 - c.y) / u.1,
                            Edge::Right => (1.0 - c.x) / u.0,
                            Edge::Left => -c.x / u.0,
                        };
                        let p = Point::new(c.x + t * u.0, c.y + t * u.1);
                        let inside = |v: f64| (-1e-12..=1.0 + 1e-12).contains(&v);
                        (t > 0.0) == forward && inside(p.x) && inside(p.y)
                    })
                    .unwrap()
            };
            let forward = leaves_by([Edge::Bottom, Edge::Right, Edge::Top], true);
            let backward = leaves_by([Edge::Top, Edge::Left, Edge::Bottom], false);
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
        let mut rng = crate::sampling::rng::Rng::new(0x9e37_79b9_7f4a_7c15);
        let mut bits = |k: u32| (rng.next_u64() >> (64 - k)) as f64;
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
