//! Sets for the tests of the incremental evaluation and its kept orders: the kinds the annealing
//! meets, and the degenerate ones it may.

use crate::predicates::Point;
use crate::sampling::rng::Rng;

/// `n` points of kind `kind`: 0 random; 1 a lattice, rows of nine on the pixel's edges and between
/// them (collinear groups), shifted up for every 81 points; 2 random with every seventh point at
/// one place (coincident points); 3 random with every fourth on the left edge; 4 near-coincident
/// triples, whose directions from most points are a unit or two of a key apart.
pub(crate) fn start(kind: u64, n: usize, rng: &mut Rng) -> Vec<Point> {
    (0..n)
        .map(|k| match kind {
            0 => Point::new(rng.unit(), rng.unit()),
            1 => Point::new((k % 9) as f64 / 8.0, (((k / 9) % 9) as f64 * 7.5 + (k / 81) as f64) / 64.0),
            2 if k % 7 == 3 => Point::new(0.25, 0.75),
            3 if k % 4 == 0 => Point::new(0.0, rng.unit()),
            2 | 3 => Point::new(rng.unit(), rng.unit()),
            _ => {
                let (a, b) = (Point::new(0.3, 0.2 + 0.01 * (k / 3) as f64), Point::new(0.8, 0.6));
                let offset = [0.0, 2e-10, 7e-10][k % 3] + 1e-3 * (k / 3) as f64;
                Point::new(b.x - offset * (b.y - a.y), b.y + offset * (b.x - a.x))
            }
        })
        .collect()
}
