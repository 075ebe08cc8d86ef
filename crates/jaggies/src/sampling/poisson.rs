//! Poisson-disk points by weighted sample elimination (Yuksel, "Sample elimination for generating
//! Poisson disk sample sets", Computer Graphics Forum 34(2), 2015).
//!
//! # Design note
//!
//! *What.* Exactly `n` points of `[0, 1)²` that keep apart from each other (a blue-noise pattern),
//! with toroidal distances: the pattern tiles the plane, as it does when every pixel uses it.
//!
//! *How.* Draw `5n` uniform candidates. Give each a weight, the sum over its neighbours closer than
//! `d_max` of `(1 − d/d_max)^8`, where `d_max = 2·sqrt(1/(2√3·n))` is twice the radius of `n`
//! hexagonally packed disks (distances below `d_min = d_max·0.65·(1 − (1/5)^1.5)` count as `d_min`,
//! as the paper suggests). Then repeatedly remove the candidate of largest weight (ties to the
//! lower index) and subtract its contribution from its neighbours, until `n` remain. They are
//! returned in the order they were drawn.
//!
//! *Complexity.* Neighbours come from a uniform grid of cells at least `d_max` wide, about 18 per
//! candidate; a binary heap of indices, lowered in place, orders the weights: `O(n log n)` time,
//! `O(n)` memory
//! (Mitchell's best-candidate, used before, is `O(n²)`: 112 s for 20,000 points, against 0.19 s).
//!
//! *Determinism.* Every weight is summed in a fixed order (candidates, then grid cells, in index
//! order), with IEEE operations only, so the same `n` and seed give the same points everywhere.

use super::below_one;
use super::rng::Rng;
use crate::predicates::Point;
use std::cmp::Ordering;

/// Candidates per output point.
const CANDIDATES_PER_POINT: usize = 5;
/// The weight function's exponent (the paper's α).
const ALPHA: i32 = 8;

/// Toroidal distance.
#[inline]
fn distance(a: Point, b: Point) -> f64 {
    let dx = (a.x - b.x).abs();
    let dy = (a.y - b.y).abs();
    let (dx, dy) = (dx.min(1.0 - dx), dy.min(1.0 - dy));
    (dx * dx + dy * dy).sqrt()
}

/// The candidates in a uniform toroidal grid, for neighbour queries within `radius`.
struct Grid {
    size: usize,
    /// Candidate indices, grouped by cell (cells in row-major order).
    indices: Vec<usize>,
    /// `indices[starts[c]..starts[c + 1]]` are the candidates of cell `c`.
    starts: Vec<usize>,
}

impl Grid {
    fn new(points: &[Point], radius: f64) -> Grid {
        // Cells at least `radius` wide, so the 3 × 3 cells around a point hold its neighbours.
        let size = ((1.0 / radius).floor() as usize).clamp(1, 4096);
        let cell = |p: Point| {
            let c = |v: f64| ((v * size as f64) as usize).min(size - 1);
            c(p.y) * size + c(p.x)
        };
        let mut starts = vec![0usize; size * size + 1];
        for &p in points {
            starts[cell(p) + 1] += 1;
        }
        for c in 0..size * size {
            starts[c + 1] += starts[c];
        }
        let mut fill = starts.clone();
        let mut indices = vec![0usize; points.len()];
        for (i, &p) in points.iter().enumerate() {
            let c = cell(p);
            indices[fill[c]] = i;
            fill[c] += 1;
        }
        Grid { size, indices, starts }
    }

    /// Calls `visit(j)` for every candidate `j ≠ i` in the cells around candidate `i` (each cell
    /// once, even when the grid is smaller than 3 × 3).
    fn neighbours(&self, points: &[Point], i: usize, mut visit: impl FnMut(usize)) {
        let size = self.size as isize;
        let p = points[i];
        let (ci, cj) =
            (((p.x * self.size as f64) as isize).min(size - 1), ((p.y * self.size as f64) as isize).min(size - 1));
        let span = if size >= 3 { -1..=1 } else { 0..=size - 1 };
        for dj in span.clone() {
            for di in span.clone() {
                let (x, y) =
                    if size >= 3 { ((ci + di).rem_euclid(size), (cj + dj).rem_euclid(size)) } else { (di, dj) };
                let c = (y * size + x) as usize;
                for &j in &self.indices[self.starts[c]..self.starts[c + 1]] {
                    if j != i {
                        visit(j);
                    }
                }
            }
        }
    }
}

/// A binary max-heap of candidate indices by weight (ties to the lower index), with each index's
/// position kept so that a weight can be lowered in place.
struct IndexedHeap {
    heap: Vec<usize>,
    position: Vec<usize>,
}

impl IndexedHeap {
    fn new(weights: &[f64]) -> IndexedHeap {
        let mut h = IndexedHeap { heap: (0..weights.len()).collect(), position: (0..weights.len()).collect() };
        for k in (0..weights.len() / 2).rev() {
            h.sift_down(k, weights);
        }
        h
    }

    /// Whether candidate `a` goes before `b`: larger weight, then lower index. Weights are finite and
    /// non-negative, so comparing their bit patterns is comparing the numbers.
    fn before(weights: &[f64], a: usize, b: usize) -> bool {
        match weights[a].to_bits().cmp(&weights[b].to_bits()) {
            Ordering::Greater => true,
            Ordering::Less => false,
            Ordering::Equal => a < b,
        }
    }

    fn swap(&mut self, i: usize, j: usize) {
        self.heap.swap(i, j);
        self.position[self.heap[i]] = i;
        self.position[self.heap[j]] = j;
    }

    fn sift_down(&mut self, mut k: usize, weights: &[f64]) {
        loop {
            let (l, r) = (2 * k + 1, 2 * k + 2);
            let mut top = k;
            if l < self.heap.len() && IndexedHeap::before(weights, self.heap[l], self.heap[top]) {
                top = l;
            }
            if r < self.heap.len() && IndexedHeap::before(weights, self.heap[r], self.heap[top]) {
                top = r;
            }
            if top == k {
                return;
            }
            self.swap(k, top);
            k = top;
        }
    }

    fn pop(&mut self, weights: &[f64]) -> usize {
        let top = self.heap[0];
        let last = self.heap.len() - 1;
        self.swap(0, last);
        self.heap.pop();
        if !self.heap.is_empty() {
            self.sift_down(0, weights);
        }
        top
    }

    /// Restores the order after candidate `i`'s weight was lowered.
    fn lowered(&mut self, i: usize, weights: &[f64]) {
        self.sift_down(self.position[i], weights);
    }
}

/// `n` Poisson-disk points.
pub fn poisson_disk(n: usize, seed: u64) -> Vec<Point> {
    assert!(n >= 1);
    let mut rng = Rng::new(seed);
    let total = CANDIDATES_PER_POINT * n;
    let drawn: Vec<Point> = (0..total).map(|_| Point::new(below_one(rng.unit()), below_one(rng.unit()))).collect();
    let d_max = 2.0 * (1.0 / (2.0 * 3f64.sqrt() * n as f64)).sqrt();
    let d_min = d_max * 0.65 * (1.0 - (1.0 / CANDIDATES_PER_POINT as f64).powf(1.5));
    let weight = |d: f64| (1.0 - d.max(d_min) / d_max).powi(ALPHA);
    // Work on the candidates renumbered cell by cell, so that neighbours, their weights and their
    // heap positions are close in memory (a million points: 26 s instead of 44 s); `drawn`
    // keeps the drawing order for the output.
    let order = Grid::new(&drawn, d_max).indices;
    let candidates: Vec<Point> = order.iter().map(|&i| drawn[i]).collect();
    let grid = Grid::new(&candidates, d_max);

    let mut weights = vec![0.0f64; total];
    for (i, w) in weights.iter_mut().enumerate() {
        grid.neighbours(&candidates, i, |j| {
            let d = distance(candidates[i], candidates[j]);
            if d < d_max {
                *w += weight(d);
            }
        });
    }
    let mut heap = IndexedHeap::new(&weights);
    let mut removed = vec![false; total];
    for _ in n..total {
        let i = heap.pop(&weights);
        removed[i] = true;
        grid.neighbours(&candidates, i, |j| {
            if removed[j] {
                return;
            }
            let d = distance(candidates[i], candidates[j]);
            if d < d_max {
                // Clamped at zero: rounding must not make a weight negative (the heap orders bits).
                weights[j] = (weights[j] - weight(d)).max(0.0);
                heap.lowered(j, &weights);
            }
        });
    }
    let mut kept: Vec<usize> = (0..total).filter(|&k| !removed[k]).map(|k| order[k]).collect();
    kept.sort_unstable();
    kept.into_iter().map(|i| drawn[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn min_gap(points: &[Point]) -> f64 {
        let mut m = f64::INFINITY;
        for i in 0..points.len() {
            for j in 0..i {
                m = m.min(distance(points[i], points[j]));
            }
        }
        m
    }

    #[test]
    fn the_grid_finds_every_neighbour_within_the_radius() {
        let points = super::super::stratified::random(500, 9);
        for radius in [0.02, 0.1, 0.4, 0.9] {
            let grid = Grid::new(&points, radius);
            for i in 0..points.len() {
                let mut found = Vec::new();
                grid.neighbours(&points, i, |j| {
                    if distance(points[i], points[j]) < radius {
                        found.push(j);
                    }
                });
                found.sort_unstable();
                let brute: Vec<usize> =
                    (0..points.len()).filter(|&j| j != i && distance(points[i], points[j]) < radius).collect();
                assert_eq!(found, brute, "radius {radius}, point {i}");
            }
        }
    }

    #[test]
    fn exactly_n_points_spread_out_far_more_than_random_ones() {
        for n in [1, 2, 3, 16, 100, 1000] {
            let points = poisson_disk(n, 3);
            assert_eq!(points.len(), n);
            assert!(points.iter().all(|p| (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y)));
            if n >= 100 {
                let random = super::super::stratified::random(n, 3);
                let (gap, random_gap) = (min_gap(&points) * (n as f64).sqrt(), min_gap(&random) * (n as f64).sqrt());
                eprintln!("n = {n}: min gap {gap:.3}/√n, random {random_gap:.3}/√n");
                assert!(gap > 3.0 * random_gap && gap > 0.5, "n = {n}: {gap} vs {random_gap}");
            }
        }
    }
}
