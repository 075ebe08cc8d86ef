//! Poisson-disk points by Mitchell's best-candidate algorithm.
//!
//! Each new point is the best of `CANDIDATES_PER_POINT · k + 1` uniform candidates (`k` points placed
//! so far): the one farthest from its nearest placed point. Distances are toroidal (the pattern tiles
//! the plane, as it does when every pixel uses it). Nearest neighbours are found in a uniform grid of
//! about one placed point per cell, searched in rings until no closer point can exist: about `O(1)`
//! per query, `O(n²)` in all for the `O(n²)` candidates, `O(n)` memory. Exactly `n` points, unlike
//! dart throwing.

use super::below_one;
use super::rng::Rng;
use crate::predicates::Point;

/// Mitchell's factor: candidates per point already placed.
const CANDIDATES_PER_POINT: usize = 4;

/// Toroidal squared distance.
#[inline]
fn distance2(a: Point, b: Point) -> f64 {
    let dx = (a.x - b.x).abs();
    let dy = (a.y - b.y).abs();
    let (dx, dy) = (dx.min(1.0 - dx), dy.min(1.0 - dy));
    dx * dx + dy * dy
}

struct Grid {
    size: usize,
    cells: Vec<Vec<Point>>,
}

impl Grid {
    fn new(n: usize) -> Grid {
        let size = ((n as f64).sqrt().ceil() as usize).max(1);
        Grid { size, cells: vec![Vec::new(); size * size] }
    }

    fn cell(&self, p: Point) -> (usize, usize) {
        let c = |v: f64| ((v * self.size as f64) as usize).min(self.size - 1);
        (c(p.x), c(p.y))
    }

    fn insert(&mut self, p: Point) {
        let (i, j) = self.cell(p);
        self.cells[j * self.size + i].push(p);
    }

    /// Squared toroidal distance from `p` to the nearest point in the grid (∞ when empty).
    fn nearest2(&self, p: Point) -> f64 {
        let (ci, cj) = self.cell(p);
        let cell_width = 1.0 / self.size as f64;
        let mut best = f64::INFINITY;
        let size = self.size as isize;
        // Rings up to size/2 + 1 cover every cell of the torus (some twice, which is harmless).
        for ring in 0..=self.size / 2 + 1 {
            // Points in rings beyond this one are at least (ring − 1) cells away.
            let reach = (ring as f64 - 1.0).max(0.0) * cell_width;
            if reach * reach > best {
                break;
            }
            let r = ring as isize;
            for dj in -r..=r {
                for di in -r..=r {
                    if di.abs() != r && dj.abs() != r {
                        continue; // inside the ring: seen already
                    }
                    let i = (ci as isize + di).rem_euclid(size) as usize;
                    let j = (cj as isize + dj).rem_euclid(size) as usize;
                    for &q in &self.cells[j * self.size + i] {
                        best = best.min(distance2(p, q));
                    }
                }
            }
        }
        best
    }
}

/// `n` Poisson-disk points.
pub fn best_candidate(n: usize, seed: u64) -> Vec<Point> {
    let mut rng = Rng::new(seed);
    let mut grid = Grid::new(n);
    let mut points = Vec::with_capacity(n);
    for k in 0..n {
        let mut best = (f64::NEG_INFINITY, Point::default());
        for _ in 0..CANDIDATES_PER_POINT * k + 1 {
            let c = Point::new(below_one(rng.unit()), below_one(rng.unit()));
            let d = grid.nearest2(c);
            if d > best.0 {
                best = (d, c);
            }
        }
        grid.insert(best.1);
        points.push(best.1);
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_search_finds_the_true_nearest_point() {
        let points = super::super::stratified::random(300, 9);
        let mut grid = Grid::new(300);
        for &p in &points[..200] {
            grid.insert(p);
        }
        for &q in &points[200..] {
            let brute = points[..200].iter().map(|&p| distance2(p, q)).fold(f64::INFINITY, f64::min);
            assert_eq!(grid.nearest2(q), brute);
        }
    }

    #[test]
    fn best_candidate_spreads_points_out() {
        // Nearest-neighbour distances of best-candidate points are much more even than random ones.
        let min_gap = |pts: &[Point]| {
            let mut m = f64::INFINITY;
            for i in 0..pts.len() {
                for j in 0..i {
                    m = m.min(distance2(pts[i], pts[j]));
                }
            }
            m.sqrt()
        };
        let n = 256;
        let poisson = best_candidate(n, 3);
        let random = super::super::stratified::random(n, 3);
        assert!(min_gap(&poisson) > 3.0 * min_gap(&random), "{} vs {}", min_gap(&poisson), min_gap(&random));
        assert!(min_gap(&poisson) > 0.35 / (n as f64).sqrt());
    }
}
