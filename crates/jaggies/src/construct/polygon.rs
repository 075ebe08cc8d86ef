//! Polygon constructions shared by everything that clips: the shoelace area, clipping a polygon to a
//! half-plane (Sutherland–Hodgman), and the part of a line inside the pixel (Liang–Barsky).
//!
//! These decide in floating point which side a vertex is on, so they serve references, pictures and
//! the pixel's half-planes where their rounding is measured (the render crate's analytic coverage,
//! the figures); the discrepancy's own clipping decides those sides exactly with `orient2d`
//! ([`super::clip_pixel_left_of`]) and uses only the area from here.

use crate::predicates::Point;

/// The signed area of a simple polygon (positive when counter-clockwise), by the shoelace formula;
/// zero for fewer than three vertices.
///
/// ```
/// use jaggies::{construct::polygon_area, Point};
/// let square = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
/// assert_eq!(polygon_area(&square), 1.0);
/// ```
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

/// The part of `polygon` where `a·x + b·y ≤ c` (Sutherland–Hodgman; convex polygons stay convex).
///
/// ```
/// use jaggies::{construct::{clip_to_halfplane, polygon_area}, Point};
/// let square = [Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
/// // x + y ≤ 1: half the square.
/// assert_eq!(polygon_area(&clip_to_halfplane(&square, 1.0, 1.0, 1.0)), 0.5);
/// ```
pub fn clip_to_halfplane(polygon: &[Point], a: f64, b: f64, c: f64) -> Vec<Point> {
    let mut out = Vec::with_capacity(polygon.len() + 2);
    for k in 0..polygon.len() {
        let (p, q) = (polygon[k], polygon[(k + 1) % polygon.len()]);
        let (fp, fq) = (a * p.x + b * p.y - c, a * q.x + b * q.y - c);
        if fp <= 0.0 {
            out.push(p);
        }
        if (fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0) {
            let t = fp / (fp - fq);
            out.push(Point::new(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)));
        }
    }
    out
}

/// The part of the line through `a` and `b` inside the pixel `[0, 1]²`, as its two ends, or `None`
/// if the line misses the pixel (Liang–Barsky clipping of the line's parameter range).
///
/// ```
/// use jaggies::{construct::line_in_pixel, Point};
/// let (u, v) = line_in_pixel(Point::new(0.25, 0.5), Point::new(0.75, 0.5)).unwrap();
/// assert_eq!((u, v), (Point::new(0.0, 0.5), Point::new(1.0, 0.5)));
/// assert!(line_in_pixel(Point::new(2.0, 0.0), Point::new(2.0, 1.0)).is_none());
/// ```
pub fn line_in_pixel(a: Point, b: Point) -> Option<(Point, Point)> {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for (p, q) in [(-dx, a.x), (dx, 1.0 - a.x), (-dy, a.y), (dy, 1.0 - a.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| (Point::new(a.x + t0 * dx, a.y + t0 * dy), Point::new(a.x + t1 * dx, a.y + t1 * dy)))
}
