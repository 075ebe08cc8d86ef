//! The regular grid and the stratified random patterns.
//!
//! With the layout `r × c` ([`layout`]): cell `(i, j)` (column `i < c`, row `j < r`) is
//! `[i/c, (i+1)/c) × [j/r, (j+1)/r)`, and the `n` fine columns and rows of the n-rooks condition are
//! `[k/n, (k+1)/n)` in each axis.

use super::rng::Rng;
use super::{below_one, layout};
use crate::predicates::Point;

/// The regular grid, each point at the centre of its cell.
pub fn grid(n: usize) -> Vec<Point> {
    let (r, c) = layout(n);
    let mut points = Vec::with_capacity(n);
    for j in 0..r {
        for i in 0..c {
            points.push(Point::new((i as f64 + 0.5) / c as f64, (j as f64 + 0.5) / r as f64));
        }
    }
    points
}

/// Uniform random points.
pub fn random(n: usize, seed: u64) -> Vec<Point> {
    let mut rng = Rng::new(seed);
    (0..n).map(|_| Point::new(rng.unit(), rng.unit())).collect()
}

/// One uniform point per cell.
pub fn jittered(n: usize, seed: u64) -> Vec<Point> {
    let (r, c) = layout(n);
    let mut rng = Rng::new(seed);
    let mut points = Vec::with_capacity(n);
    for j in 0..r {
        for i in 0..c {
            let x = below_one((i as f64 + rng.unit()) / c as f64);
            let y = below_one((j as f64 + rng.unit()) / r as f64);
            points.push(Point::new(x, y));
        }
    }
    points
}

/// Latin hypercube: point `k` in fine column `k` and in fine row `π(k)` for a random permutation.
pub fn nrooks(n: usize, seed: u64) -> Vec<Point> {
    let mut rng = Rng::new(seed);
    let rows = rng.permutation(n);
    (0..n)
        .map(|k| {
            let x = below_one((k as f64 + rng.unit()) / n as f64);
            let y = below_one((rows[k] as f64 + rng.unit()) / n as f64);
            Point::new(x, y)
        })
        .collect()
}

/// The canonical multi-jittered arrangement with given sub-positions: cell `(i, j)` holds the point
/// in fine column `i·r + sx(i, j)` and fine row `j·c + sy(i, j)`, jittered within them.
fn canonical(
    r: usize,
    c: usize,
    sx: impl Fn(usize, usize) -> usize,
    sy: impl Fn(usize, usize) -> usize,
    rng: &mut Rng,
) -> Vec<Point> {
    let n = (r * c) as f64;
    let mut points = Vec::with_capacity(r * c);
    for j in 0..r {
        for i in 0..c {
            let x = below_one(((i * r + sx(i, j)) as f64 + rng.unit()) / n);
            let y = below_one(((j * c + sy(i, j)) as f64 + rng.unit()) / n);
            points.push(Point::new(x, y));
        }
    }
    points
}

/// Chiu, Shirley and Wang's multi-jittered pattern: one point per cell *and* one per fine row and
/// column. Within each column of cells the fine columns are shuffled among the rows, and within each
/// row of cells the fine rows among the columns, independently.
pub fn multijitter(n: usize, seed: u64) -> Vec<Point> {
    let (r, c) = layout(n);
    let mut rng = Rng::new(seed);
    // sub_x[i][j]: which of the r fine columns of cell column i the point of row j takes.
    let sub_x: Vec<Vec<usize>> = (0..c).map(|_| rng.permutation(r)).collect();
    let sub_y: Vec<Vec<usize>> = (0..r).map(|_| rng.permutation(c)).collect();
    canonical(r, c, |i, j| sub_x[i][j], |i, j| sub_y[j][i], &mut rng)
}

/// Kensler's correlated multi-jittered pattern: as [`multijitter`], but every column of cells uses
/// the same shuffle of fine columns, and every row the same shuffle of fine rows, which keeps the
/// pattern closer to the grid's evenness while staying random.
pub fn cmj(n: usize, seed: u64) -> Vec<Point> {
    let (r, c) = layout(n);
    let mut rng = Rng::new(seed);
    let sub_x = rng.permutation(r);
    let sub_y = rng.permutation(c);
    canonical(r, c, |_, j| sub_x[j], |i, _| sub_y[i], &mut rng)
}
