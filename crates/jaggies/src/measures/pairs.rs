//! Sums over pairs of points, compensated, parallel and deterministic: the `O(n²)` loops of the
//! smooth measures.
//!
//! Each row `i` sums `kernel(p_i, p_j)` over `j > i` four lanes at a time (`wide::f64x4`), with
//! every lane compensated by TwoSum (Knuth), so that a row's error is a few ulps of its magnitude
//! whatever its length. Rows run in parallel (rayon) above [`PARALLEL_FROM`] points, but the rows'
//! sums are added in row order, by a Neumaier sum, so the result is the same bit for bit whatever
//! the number of threads. The measures are differences of such sums (energy distances, the L2
//! discrepancies), where this accuracy is what the result keeps.

use crate::progress::{Cancelled, Progress};
use rayon::prelude::*;
use wide::f64x4;

/// Below this many points the rows run in one thread (a thread's start costs more).
pub(crate) const PARALLEL_FROM: usize = 384;

/// A Neumaier-compensated scalar sum.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Sum {
    sum: f64,
    compensation: f64,
}

impl Sum {
    pub(crate) fn add(&mut self, v: f64) {
        let t = self.sum + v;
        if self.sum.abs() >= v.abs() {
            self.compensation += (self.sum - t) + v;
        } else {
            self.compensation += (v - t) + self.sum;
        }
        self.sum = t;
    }

    pub(crate) fn value(self) -> f64 {
        self.sum + self.compensation
    }
}

/// Four compensated sums, one per lane.
#[derive(Clone, Copy)]
struct LaneSum {
    sum: f64x4,
    compensation: f64x4,
}

impl LaneSum {
    const ZERO: LaneSum = LaneSum { sum: f64x4::ZERO, compensation: f64x4::ZERO };

    #[inline(always)]
    fn add(&mut self, v: f64x4) {
        // TwoSum: t + e = sum + v exactly.
        let t = self.sum + v;
        let back = t - self.sum;
        let e = (self.sum - (t - back)) + (v - back);
        self.compensation += e;
        self.sum = t;
    }

    fn value(self) -> f64 {
        let mut total = Sum::default();
        for (s, c) in self.sum.to_array().into_iter().zip(self.compensation.to_array()) {
            total.add(s);
            total.add(c);
        }
        total.value()
    }
}

/// `Σ_{i<j} kernel(p_i, p_j)` over the points whose `C` columns are `columns` (coordinates, and any
/// per-point values a kernel precomputes), reporting each row to `progress` (`n` units in all).
/// `kernel` takes the columns of `p_i` (splatted) and of four `p_j` at a time.
pub(crate) fn upper_triangle<const C: usize, K>(
    columns: [&[f64]; C],
    kernel: K,
    progress: &dyn Progress,
) -> Result<f64, Cancelled>
where
    K: Fn(&[f64x4; C], &[f64x4; C]) -> f64x4 + Sync,
{
    let n = columns[0].len();
    debug_assert!(columns.iter().all(|c| c.len() == n));
    let row = |i: usize| -> Result<f64, Cancelled> {
        let pi: [f64x4; C] = std::array::from_fn(|c| f64x4::splat(columns[c][i]));
        let mut lanes = LaneSum::ZERO;
        let mut j = i + 1;
        while j + 4 <= n {
            let pj: [f64x4; C] = std::array::from_fn(|c| {
                let four: [f64; 4] = columns[c][j..j + 4].try_into().expect("four values");
                f64x4::from(four)
            });
            lanes.add(kernel(&pi, &pj));
            j += 4;
        }
        let mut total = Sum::default();
        total.add(lanes.value());
        // The last few pairs one at a time (lane 0 of a splat).
        #[allow(clippy::needless_range_loop)]
        for k in j..n {
            let pk: [f64x4; C] = std::array::from_fn(|c| f64x4::splat(columns[c][k]));
            total.add(kernel(&pi, &pk).to_array()[0]);
        }
        if progress.advance(1) {
            Ok(total.value())
        } else {
            Err(Cancelled)
        }
    };
    let rows: Vec<f64> = if n >= PARALLEL_FROM {
        (0..n).into_par_iter().with_min_len(16).map(row).collect::<Result<_, _>>()?
    } else {
        (0..n).map(row).collect::<Result<_, _>>()?
    };
    let mut total = Sum::default();
    for r in rows {
        total.add(r);
    }
    Ok(total.value())
}

/// For every point `p`, `Σ_j term(p, p_j)` over all `j` (both components), in parallel for large
/// sets: the pair parts of the gradients.
pub(crate) fn row_vectors<T>(xs: &[f64], ys: &[f64], term: T) -> Vec<[f64; 2]>
where
    T: Fn(f64, f64, f64, f64) -> [f64; 2] + Sync,
{
    let n = xs.len();
    let row = |i: usize| {
        let (mut gx, mut gy) = (Sum::default(), Sum::default());
        for j in 0..n {
            let [a, b] = term(xs[i], ys[i], xs[j], ys[j]);
            gx.add(a);
            gy.add(b);
        }
        [gx.value(), gy.value()]
    };
    if n >= PARALLEL_FROM {
        (0..n).into_par_iter().with_min_len(8).map(row).collect()
    } else {
        (0..n).map(row).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Quiet;

    #[test]
    fn the_triangle_sum_is_every_pair_once_whatever_the_threads() {
        let xs: Vec<f64> = (0..1000).map(|i| ((i * 37) % 1000) as f64 / 1000.0).collect();
        let ys: Vec<f64> = (0..1000).map(|i| ((i * 91) % 1000) as f64 / 1000.0).collect();
        let kernel = |p: &[f64x4; 2], q: &[f64x4; 2]| (p[0] - q[0]).abs() + (p[1] - q[1]).abs();
        let mut direct = Sum::default();
        for i in 0..1000 {
            for j in i + 1..1000 {
                direct.add((xs[i] - xs[j]).abs() + (ys[i] - ys[j]).abs());
            }
        }
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let many = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
        let a = one.install(|| upper_triangle([&xs, &ys], kernel, &Quiet)).unwrap();
        let b = many.install(|| upper_triangle([&xs, &ys], kernel, &Quiet)).unwrap();
        assert_eq!(a.to_bits(), b.to_bits());
        assert!((a - direct.value()).abs() <= 1e-15 * a);
    }
}
