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
    fn b(s: f64x4, t: f64x4) -> f64x4;
    fn b1(s: f64, t: f64) -> f64 {
        Self::b(f64x4::splat(s), f64x4::splat(t)).to_array()[0]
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
    fn b(s: f64x4, t: f64x4) -> f64x4 {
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
    fn b(s: f64x4, t: f64x4) -> f64x4 {
        let half = f64x4::splat(0.5);
        f64x4::ONE + half * (s - half).abs() + half * (t - half).abs() - half * (s - t).abs()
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
    fn b(s: f64x4, t: f64x4) -> f64x4 {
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
    fn b(s: f64x4, t: f64x4) -> f64x4 {
        let (half, quarter) = (f64x4::splat(0.5), f64x4::splat(0.25));
        let d = (s - t).abs();
        f64x4::splat(15.0 / 8.0) - quarter * (s - half).abs() - quarter * (t - half).abs() - f64x4::splat(0.75) * d
            + half * d * d
    }
    fn b_ds(s: f64, t: f64) -> f64 {
        -0.25 * sign(s - 0.5) - 0.75 * sign(s - t) + (s - t)
    }
}

/// `Q` (before any square root).
fn quadratic<K: Kernel>(xs: &[f64], ys: &[f64], progress: &dyn Progress) -> Result<f64, Cancelled> {
    let n = xs.len() as f64;
    let (mut single, mut diagonal) = (Sum::default(), Sum::default());
    for (&x, &y) in xs.iter().zip(ys) {
        single.add(K::a(x) * K::a(y));
        diagonal.add(K::b1(x, x) * K::b1(y, y));
    }
    let upper = pairs::upper_triangle(xs, ys, |xi, yi, xj, yj| K::b(xi, xj) * K::b(yi, yj), progress)?;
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
