//! The L2-type discrepancies of `scipy.stats.qmc.discrepancy`: `l2-star` (Warnock), `cd`
//! (centred), `wd` (wrap-around) and `md` (mixture), with the same normalisation, and their
//! gradients.
//!
//! # Design note
//!
//! *What.* In two dimensions each of them is, for a constant `C`, a weight `α`, a one-point
//! factor `A` and a two-point factor `B`,
//!
//! ```text
//! Q = C + (α/n) Σ_i A(x_i)·A(y_i) + (1/n²) Σ_{i,j} B(x_i, x_j)·B(y_i, y_j),
//! ```
//!
//! exactly as scipy writes them (`scipy/stats/_qmc_cy.pyx`). scipy returns `Q` itself for `cd`,
//! `wd` and `md` (squared discrepancies) and `√Q` for `l2-star` (scipy issue 19839); so does
//! Jaggies, so that one can replace the other: [`squared_as_scipy`] says which.
//!
//! | method | `C` | `α` | `A(t)` | `B(s, t)` |
//! |---|---|---|---|---|
//! | `l2-star` | `1/9` | `−1/2` | `1 − t²` | `1 − max(s, t)` |
//! | `cd` | `(13/12)²` | `−2` | `1 + ½|t−½| − ½(t−½)²` | `1 + ½|s−½| + ½|t−½| − ½|s−t|` |
//! | `wd` | `−(4/3)²` | `0` | – | `3/2 − |s−t| + (s−t)²` |
//! | `md` | `(19/12)²` | `−2` | `5/3 − ¼|t−½| − ¼(t−½)²` | `15/8 − ¼|s−½| − ¼|t−½| − ¾|s−t| + ½(s−t)²` |
//!
//! *How.* The double sum is its diagonal plus twice `pairs::upper_triangle`: `O(n²)`, four
//! pairs per instruction, compensated, parallel and deterministic. The gradient is
//! `∂Q/∂x_p = (α/n)·A'(x_p)·A(y_p) + (2/n²) Σ_j ∂₁B(x_p, x_j)·B(y_p, y_j)`, with the one-sided
//! derivatives of `|·|` and `max` averaged at a tie (so that the diagonal term's derivative comes
//! out right); `∂√Q = ∂Q/(2√Q)`.
//!
//! *Accuracy.* Floating point: the value is a small difference of terms near 1, so its absolute
//! error is a few `1e-16` (scipy's plain sums lose more at large `n`).

use super::pairs::{self, Sum};
use crate::progress::{Cancelled, Progress};
use wide::f64x4;

/// Which of the family (the names are scipy's `method`s, lower-cased).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Family {
    L2Star,
    Centered,
    WrapAround,
    Mixture,
}

/// Whether scipy (and so Jaggies) returns this discrepancy squared.
pub(crate) fn squared_as_scipy(family: Family) -> bool {
    family != Family::L2Star
}

trait Kernel: Sync {
    const C: f64;
    const ALPHA: f64;
    const SQUARE_ROOT: bool;
    fn a(t: f64) -> f64;
    fn a_prime(t: f64) -> f64;
    /// `B(s, t)`, given also `cs = |s − ½|` and `ct = |t − ½|` (computed once per point).
    fn b(s: f64x4, t: f64x4, cs: f64x4, ct: f64x4) -> f64x4;
    fn b1(s: f64, t: f64) -> f64 {
        let (cs, ct) = (f64x4::splat((s - 0.5).abs()), f64x4::splat((t - 0.5).abs()));
        Self::b(f64x4::splat(s), f64x4::splat(t), cs, ct).to_array()[0]
    }
    /// `∂B/∂s`, averaged over the two sides at a tie.
    fn b_ds(s: f64, t: f64) -> f64;
}

/// `sign(v)`, 0 at 0: the average of the one-sided derivatives of `|v|`.
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

struct L2Star;
struct Centered;
struct WrapAround;
struct Mixture;

impl Kernel for L2Star {
    const C: f64 = 1.0 / 9.0;
    const ALPHA: f64 = -0.5;
    const SQUARE_ROOT: bool = true;
    fn a(t: f64) -> f64 {
        1.0 - t * t
    }
    fn a_prime(t: f64) -> f64 {
        -2.0 * t
    }
    fn b(s: f64x4, t: f64x4, _: f64x4, _: f64x4) -> f64x4 {
        f64x4::ONE - s.max(t)
    }
    fn b_ds(s: f64, t: f64) -> f64 {
        if s > t {
            -1.0
        } else if s < t {
            0.0
        } else {
            -0.5
        }
    }
}

impl Kernel for Centered {
    const C: f64 = (13.0 / 12.0) * (13.0 / 12.0);
    const ALPHA: f64 = -2.0;
    const SQUARE_ROOT: bool = false;
    fn a(t: f64) -> f64 {
        let c = (t - 0.5).abs();
        1.0 + 0.5 * c - 0.5 * c * c
    }
    fn a_prime(t: f64) -> f64 {
        0.5 * sign(t - 0.5) - (t - 0.5)
    }
    fn b(s: f64x4, t: f64x4, cs: f64x4, ct: f64x4) -> f64x4 {
        let half = f64x4::splat(0.5);
        f64x4::ONE + half * cs + half * ct - half * (s - t).abs()
    }
    fn b_ds(s: f64, t: f64) -> f64 {
        0.5 * sign(s - 0.5) - 0.5 * sign(s - t)
    }
}

impl Kernel for WrapAround {
    const C: f64 = -(4.0 / 3.0) * (4.0 / 3.0);
    const ALPHA: f64 = 0.0;
    const SQUARE_ROOT: bool = false;
    fn a(_: f64) -> f64 {
        0.0
    }
    fn a_prime(_: f64) -> f64 {
        0.0
    }
    fn b(s: f64x4, t: f64x4, _: f64x4, _: f64x4) -> f64x4 {
        let d = (s - t).abs();
        f64x4::splat(1.5) - d + d * d
    }
    fn b_ds(s: f64, t: f64) -> f64 {
        -sign(s - t) + 2.0 * (s - t)
    }
}

impl Kernel for Mixture {
    const C: f64 = (19.0 / 12.0) * (19.0 / 12.0);
    const ALPHA: f64 = -2.0;
    const SQUARE_ROOT: bool = false;
    fn a(t: f64) -> f64 {
        let c = (t - 0.5).abs();
        5.0 / 3.0 - 0.25 * c - 0.25 * c * c
    }
    fn a_prime(t: f64) -> f64 {
        -0.25 * sign(t - 0.5) - 0.5 * (t - 0.5)
    }
    fn b(s: f64x4, t: f64x4, cs: f64x4, ct: f64x4) -> f64x4 {
        let (half, quarter) = (f64x4::splat(0.5), f64x4::splat(0.25));
        let d = (s - t).abs();
        f64x4::splat(15.0 / 8.0) - quarter * cs - quarter * ct - f64x4::splat(0.75) * d + half * d * d
    }
    fn b_ds(s: f64, t: f64) -> f64 {
        -0.25 * sign(s - 0.5) - 0.75 * sign(s - t) + (s - t)
    }
}

/// A double-double: `hi + lo` exactly, `|lo| ≤ ulp(hi)/2`, for sums that must not lose bits.
#[derive(Clone, Copy, Default)]
struct DoubleDouble {
    hi: f64,
    lo: f64,
}

impl DoubleDouble {
    fn add(self, v: f64) -> DoubleDouble {
        // TwoSum of hi and v, then the low parts.
        let s = self.hi + v;
        let back = s - self.hi;
        let e = (self.hi - (s - back)) + (v - back);
        let lo = self.lo + e;
        let hi = s + lo;
        DoubleDouble { hi, lo: lo - (hi - s) }
    }

    fn plus(self, o: DoubleDouble) -> DoubleDouble {
        self.add(o.hi).add(o.lo)
    }

    fn minus(self, o: DoubleDouble) -> DoubleDouble {
        self.add(-o.hi).add(-o.lo)
    }

    fn value(self) -> f64 {
        self.hi + self.lo
    }
}

/// `Σ_{i,j} (1 − max(x_i, x_j))·(1 − max(y_i, y_j))` over all ordered pairs in `O(n log n)`.
///
/// In increasing `x`, the pairs of `p_i` with the points before it (`x_j ≤ x_i`) contribute
/// `(1 − x_i)·[(1 − y_i)·#{j : y_j ≤ y_i} + Σ_{j : y_j > y_i} (1 − y_j)]`, both read off a Fenwick
/// tree over the ranks of `y` holding counts and double-double sums of `1 − y_j`. The sums are
/// as accurate as the `O(n²)` loop's (the same products, added without loss); it is its oracle in
/// the tests.
fn l2_star_pair_sum(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len();
    let mut distinct: Vec<f64> = ys.to_vec();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    let rank = |y: f64| distinct.partition_point(|&d| d < y);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| xs[i].total_cmp(&xs[j]));
    let size = distinct.len();
    let mut counts = vec![0u64; size + 1];
    let mut sums = vec![DoubleDouble::default(); size + 1];
    let mut total = DoubleDouble::default();
    let (mut earlier, mut diagonal) = (Sum::default(), Sum::default());
    for &i in &order {
        let (x, y) = (xs[i], ys[i]);
        let r = rank(y) + 1; // 1-based, and the points with y_j ≤ y_i are ranks ≤ r
        let (mut below, mut below_sum) = (0u64, DoubleDouble::default());
        let mut k = r;
        while k > 0 {
            below += counts[k];
            below_sum = below_sum.plus(sums[k]);
            k &= k - 1;
        }
        let above_sum = total.minus(below_sum).value();
        earlier.add((1.0 - x) * ((1.0 - y) * below as f64 + above_sum));
        diagonal.add((1.0 - x) * (1.0 - y));
        let mut k = r;
        while k <= size {
            counts[k] += 1;
            sums[k] = sums[k].add(1.0 - y);
            k += k & k.wrapping_neg();
        }
        total = total.add(1.0 - y);
    }
    let mut all = Sum::default();
    all.add(diagonal.value());
    all.add(2.0 * earlier.value());
    all.value()
}

/// `Q` (before any square root).
fn quadratic<K: Kernel>(xs: &[f64], ys: &[f64], progress: &dyn Progress) -> Result<f64, Cancelled> {
    let n = xs.len() as f64;
    let mut single = Sum::default();
    for (&x, &y) in xs.iter().zip(ys) {
        single.add(K::a(x) * K::a(y));
    }
    if K::SQUARE_ROOT {
        // L2-star: the pair sum in O(n log n) (its O(n²) form below is the oracle in the tests).
        let pairs = l2_star_pair_sum(xs, ys);
        if !progress.advance(xs.len() as u64) {
            return Err(Cancelled);
        }
        let mut total = Sum::default();
        total.add(K::C);
        total.add(K::ALPHA / n * single.value());
        total.add(pairs / (n * n));
        return Ok(total.value());
    }
    let mut diagonal = Sum::default();
    for (&x, &y) in xs.iter().zip(ys) {
        diagonal.add(K::b1(x, x) * K::b1(y, y));
    }
    let cx: Vec<f64> = xs.iter().map(|x| (x - 0.5).abs()).collect();
    let cy: Vec<f64> = ys.iter().map(|y| (y - 0.5).abs()).collect();
    let upper = pairs::upper_triangle(
        [xs, ys, &cx, &cy],
        |p, q| K::b(p[0], q[0], p[2], q[2]) * K::b(p[1], q[1], p[3], q[3]),
        progress,
    )?;
    let mut total = Sum::default();
    total.add(K::C);
    total.add(K::ALPHA / n * single.value());
    total.add(diagonal.value() / (n * n));
    total.add(2.0 * upper / (n * n));
    Ok(total.value())
}

fn value_of<K: Kernel>(xs: &[f64], ys: &[f64], progress: &dyn Progress) -> Result<f64, Cancelled> {
    let q = quadratic::<K>(xs, ys, progress)?;
    Ok(if K::SQUARE_ROOT { q.max(0.0).sqrt() } else { q })
}

fn gradient_of<K: Kernel>(xs: &[f64], ys: &[f64], progress: &dyn Progress) -> Result<(f64, Vec<[f64; 2]>), Cancelled> {
    let q = quadratic::<K>(xs, ys, progress)?;
    let n = xs.len() as f64;
    let pair_terms =
        pairs::row_vectors(xs, ys, |x, y, u, v| [K::b_ds(x, u) * K::b1(y, v), K::b1(x, u) * K::b_ds(y, v)]);
    let (value, scale) = if K::SQUARE_ROOT {
        let root = q.max(0.0).sqrt();
        (root, if root > 0.0 { 1.0 / (2.0 * root) } else { 0.0 })
    } else {
        (q, 1.0)
    };
    let gradient = xs
        .iter()
        .zip(ys)
        .zip(pair_terms)
        .map(|((&x, &y), [px, py])| {
            [
                scale * (K::ALPHA / n * K::a_prime(x) * K::a(y) + 2.0 / (n * n) * px),
                scale * (K::ALPHA / n * K::a(x) * K::a_prime(y) + 2.0 / (n * n) * py),
            ]
        })
        .collect();
    Ok((value, gradient))
}

/// The value scipy's `discrepancy(sample, method=...)` returns.
pub(crate) fn value(family: Family, xs: &[f64], ys: &[f64], progress: &dyn Progress) -> Result<f64, Cancelled> {
    match family {
        Family::L2Star => value_of::<L2Star>(xs, ys, progress),
        Family::Centered => value_of::<Centered>(xs, ys, progress),
        Family::WrapAround => value_of::<WrapAround>(xs, ys, progress),
        Family::Mixture => value_of::<Mixture>(xs, ys, progress),
    }
}

/// The value and its gradient with respect to every point.
pub(crate) fn with_gradient(
    family: Family,
    xs: &[f64],
    ys: &[f64],
    progress: &dyn Progress,
) -> Result<(f64, Vec<[f64; 2]>), Cancelled> {
    match family {
        Family::L2Star => gradient_of::<L2Star>(xs, ys, progress),
        Family::Centered => gradient_of::<Centered>(xs, ys, progress),
        Family::WrapAround => gradient_of::<WrapAround>(xs, ys, progress),
        Family::Mixture => gradient_of::<Mixture>(xs, ys, progress),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Quiet;

    /// The O(n log n) L2-star pair sum against the O(n²) loop, on sets with ties in x and in y.
    #[test]
    fn the_fenwick_pair_sum_is_the_pair_loop() {
        let mut rng = crate::sampling::rng::Rng::new(3);
        for n in [1usize, 2, 5, 64, 333, 1000] {
            let xs: Vec<f64> = (0..n).map(|i| if i % 7 == 0 { 0.5 } else { rng.unit() }).collect();
            let ys: Vec<f64> = (0..n).map(|i| if i % 5 == 0 { (i % 3) as f64 / 2.0 } else { rng.unit() }).collect();
            let cx: Vec<f64> = xs.iter().map(|x| (x - 0.5).abs()).collect();
            let cy: Vec<f64> = ys.iter().map(|y| (y - 0.5).abs()).collect();
            let upper = pairs::upper_triangle(
                [&xs[..], &ys[..], &cx, &cy],
                |p, q| L2Star::b(p[0], q[0], p[2], q[2]) * L2Star::b(p[1], q[1], p[3], q[3]),
                &Quiet,
            )
            .unwrap();
            let mut diagonal = Sum::default();
            for (&x, &y) in xs.iter().zip(&ys) {
                diagonal.add(L2Star::b1(x, x) * L2Star::b1(y, y));
            }
            let loop_sum = diagonal.value() + 2.0 * upper;
            let fenwick = l2_star_pair_sum(&xs, &ys);
            assert!(
                (fenwick - loop_sum).abs() <= 1e-15 * loop_sum.abs().max(1.0),
                "n = {n}: {fenwick} against {loop_sum}"
            );
        }
    }
}
