//! Discrepancy from a topological sweep of the dual arrangement: `O(n²)` time, `O(n)` memory.
//!
//! The same candidates and counts as [`super::arrangement`], from the topological sweep
//! (`arrangement/sweep.rs`, whose design note has the method) instead of a DCEL:
//! - every crossing is a line through two or more samples, with its level (samples strictly
//!   below) and weight (samples on it);
//! - a single-point candidate of a sample `p`, the line from `p` to a boundary partner `b`, is a
//!   point of `p`'s dual line (at `x = slope(p, b)`). The sweep passes it on the cut edge of `p*`
//!   that holds it: strictly inside the edge, the samples below the line are the cut's weight above
//!   `p*`; at the edge's end crossing, the line passes through that crossing's samples and takes its
//!   counts. So every partner costs one `orient2d` per crossing it is compared with, not a count of
//!   `O(n)`. Partners on a vertical line through `p` (no point of `p*`) are counted directly;
//! - vertical lines through samples sharing an `x`, from the sorted order, as the arrangement does.
//!
//! Sequential: the sweep is one pass over the arrangement.

use super::angular::{area_lipschitz, is_interior};
use super::{arrangement::offer_vertical_lines, boundary_partners, distinct, fractions, Best, Discrepancy, Through};
use crate::arrangement::sweep::{sweep, Visitor};
use crate::construct::area_left_of;
use crate::error::Error;
use crate::predicates::{cmp_dual_crossings_along, Point};
use crate::progress::Progress;
use crate::sample_set::{Distinct, SampleSet};
use std::cmp::Ordering;

/// The exact half-plane discrepancy by the topological sweep, reporting `n` units of progress in
/// all and stopping when `progress` asks ([`Error::Cancelled`]).
pub fn discrepancy_with_progress(set: &SampleSet, progress: &dyn Progress) -> Result<Discrepancy, Error> {
    let d = distinct(set);
    let fractions = fractions(d.n);
    let mut best = Best::new(&fractions);
    offer_vertical_lines(&d, &mut best);

    // Each point's partners that are points of its dual line, in order along it; the others are
    // vertical lines, counted directly.
    let mut partners: Vec<Point> = Vec::with_capacity(3 * d.len());
    let mut first_partner: Vec<u32> = Vec::with_capacity(d.len() + 1);
    for &p in &d.points {
        first_partner.push(partners.len() as u32);
        let start = partners.len();
        for &b in boundary_partners(p).as_slice() {
            if b.x == p.x {
                let (left, on) = super::brute::count(&d, p, b);
                best.offer(p, b, [Through::Sample, Through::Boundary], left, on);
            } else {
                partners.push(b);
            }
        }
        partners[start..].sort_by(|&a, &b| cmp_dual_crossings_along(p, a, b));
    }
    first_partner.push(partners.len() as u32);

    let next_partner: Vec<u32> = first_partner[..d.len()].to_vec();
    let next_partner_angle =
        (0..d.len()).map(|l| partner_angle(&d, &partners, &first_partner, l, next_partner[l])).collect();
    let lipschitz = d.points.iter().map(|&p| if is_interior(p) { area_lipschitz(p) } else { f64::INFINITY }).collect();
    let mut visitor = Offers {
        d: &d,
        best,
        partners,
        first_partner,
        next_partner,
        next_partner_angle,
        last_area: vec![(f64::NAN, 0.0); d.len()],
        lipschitz,
    };
    sweep(&d.points, &d.weights, &mut visitor, progress, d.n as u64)?;
    Ok(visitor.best.finish(&d))
}

/// The visitor: offers every crossing's line and every partner line as the sweep passes it.
struct Offers<'a, 'f> {
    d: &'a Distinct,
    best: Best<'f>,
    /// All partners, grouped by point and in order along its dual line.
    partners: Vec<Point>,
    /// Per point: its first partner in `partners` (one more entry: the end).
    first_partner: Vec<u32>,
    /// Per point: its first partner not yet offered.
    next_partner: Vec<u32>,
    /// Per point: the [`pseudo_angle`] of that partner's line (+∞ when none is left).
    next_partner_angle: Vec<f64>,
    /// Per point: the last area constructed for a line through it, and that line's pseudo-angle
    /// (`NaN` before the first).
    last_area: Vec<(f64, f64)>,
    /// Per point: [`area_lipschitz`], or +∞ for points on the pixel's boundary (never pruned).
    lipschitz: Vec<f64>,
}

/// The pseudo-angle `dy / (|dx| + |dy|)` of the direction from the left point of a line to its
/// right one (`dx > 0`): increasing with the slope, so along a dual line it increases with `x`.
/// `|dθ/dt| ≤ 2`, and the float value is within `1e-15` of the exact one (three roundings of
/// numbers at most 2 in size).
#[inline]
fn pseudo_angle(a: Point, b: Point) -> f64 {
    let (dx, dy) = if a.x < b.x { (b.x - a.x, b.y - a.y) } else { (a.x - b.x, a.y - b.y) };
    dy / (dx + dy.abs())
}

/// The pseudo-angle of point `l`'s partner number `next`, or +∞ past its last.
fn partner_angle(d: &Distinct, partners: &[Point], first_partner: &[u32], l: usize, next: u32) -> f64 {
    if next < first_partner[l + 1] {
        pseudo_angle(d.points[l], partners[next as usize])
    } else {
        f64::INFINITY
    }
}

/// Float pseudo-angles closer than this are compared exactly.
const ANGLE_MARGIN: f64 = 1e-12;

impl Visitor for Offers<'_, '_> {
    fn crossing(&mut self, lines: &[u32], above: &[u32], on: u32) {
        let level = above[0];
        let (a, b) = (lines[0] as usize, lines[1] as usize);
        let (p, q) = (self.d.points[a], self.d.points[b]);
        let (left, right) = if p.x < q.x { (p, q) } else { (q, p) };
        let angle = pseudo_angle(left, right);
        // Pruned from the last area constructed through either point, as the angular sweep does:
        // turning about a point by `Δθ ≤ 2·Δt` moves the area by at most `lipschitz · Δθ`.
        let pruned = lines.len() == 2
            && [a, b].iter().any(|&l| {
                let (area, last_angle) = self.last_area[l];
                let reach = self.lipschitz[l] * 2.0 * ((angle - last_angle).abs() + 1e-15) + 1e-12;
                !area.is_nan() && reach.is_finite() && self.best.cannot_improve(level, on, area - reach, area + reach)
            });
        if !pruned {
            let area = area_left_of(right, left);
            self.best.offer_with_area(right, left, [Through::Sample, Through::Sample], level, on, area);
            for &l in lines {
                self.last_area[l as usize] = (area, angle);
            }
        }
        // The partners of each line on the edge that ends here, or at this crossing.
        for (k, &line) in lines.iter().enumerate() {
            let l = line as usize;
            if self.next_partner_angle[l] > angle + ANGLE_MARGIN {
                continue; // certainly beyond this crossing
            }
            let p = self.d.points[l];
            let other = self.d.points[lines[if k == 0 { 1 } else { 0 }] as usize];
            while self.next_partner[l] < self.first_partner[l + 1] {
                let b = self.partners[self.next_partner[l] as usize];
                match cmp_dual_crossings_along(p, b, other) {
                    Ordering::Less => {
                        self.best.offer_below(p, b, [Through::Sample, Through::Boundary], above[k], self.d.weights[l])
                    }
                    Ordering::Equal => self.best.offer_below(p, b, [Through::Sample, Through::Boundary], level, on),
                    Ordering::Greater => break,
                }
                self.next_partner[l] += 1;
            }
            self.next_partner_angle[l] =
                partner_angle(self.d, &self.partners, &self.first_partner, l, self.next_partner[l]);
        }
    }

    fn finish(&mut self, cut: &[u32], above: &[u32]) {
        for (t, &line) in cut.iter().enumerate() {
            let l = line as usize;
            let p = self.d.points[l];
            for i in self.next_partner[l]..self.first_partner[l + 1] {
                let b = self.partners[i as usize];
                self.best.offer_below(p, b, [Through::Sample, Through::Boundary], above[t], self.d.weights[l]);
            }
        }
    }
}
