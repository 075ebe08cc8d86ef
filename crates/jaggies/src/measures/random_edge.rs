//! The random-edge discrepancy `D_RE`: the RMS pixel error over random straight edges, by its
//! closed form (a quarter of an energy distance), with its gradient.
//!
//! # Design note
//!
//! *What.* `D_RE(S)² = E[(A(h) − c(h)/n)²]` over random edges drawn from the motion-invariant
//! measure on lines meeting `U` (`docs/measures.md`). By Crofton's formula
//! `P(p ∈ h, q ∈ h) = ½ − |p − q|/4`, and expanding the square,
//!
//! ```text
//! D_RE² = ¼ · [ (2/n) Σ_i g(p_i) − (1/n²) Σ_{i,j} |p_i − p_j| − E|X − Y| ],
//! ```
//!
//! with `g(p) = ∫_U |x − p| dx` in closed form (four rectangles split at `p`) and
//! `E|X − Y| = (2 + √2 + 5 ln(1 + √2))/15` for two uniform points of `U`.
//!
//! *How.* The pair sum is `pairs::upper_triangle`: `O(n²)`, four pairs per instruction,
//! compensated and parallel, the same bits whatever the threads. The gradient is
//! `∂D²/∂p_k = ¼ · [ (2/n) ∇g(p_k) − (2/n²) Σ_j (p_k − p_j)/|p_k − p_j| ]` (a duplicate's term is
//! 0, the subgradient), and `∂D = ∂D²/(2D)`.
//!
//! *Accuracy.* Floating point, not exact: the terms are about ½ and `D_RE²` is their small
//! difference, so the absolute error of `D_RE²` is a few `1e-16`; its relative error grows like
//! `1e-16 / D_RE²` (about `1e-9` at a million well-spread points). Every construction is finite:
//! `a³·asinh(b/a)` is taken as 0 below `a = 1e-100`, where it is below `1e-297`.
//!
//! *Reference.* Dobkin and Mitchell, "Random-edge discrepancy of supersampling patterns", Graphics
//! Interface 1993; Székely and Rizzo on energy distances.

use super::pairs::{self, Sum};
use crate::progress::{Cancelled, Progress};
use wide::f64x4;

/// `E|X − Y|` for independent uniform points of the unit square.
pub const MEAN_DISTANCE_IN_SQUARE: f64 = 0.521_405_433_164_720_7;

/// `a³·asinh(b/a)`, finite for every `a, b ≥ 0` (0 when `a` is below `1e-100`).
fn cube_asinh(a: f64, b: f64) -> f64 {
    if a < 1e-100 {
        0.0
    } else {
        a * a * a * (b / a).asinh()
    }
}

/// `∫₀^a ∫₀^b √(x² + y²) dy dx`.
fn rectangle(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    a * b * a.hypot(b) / 3.0 + cube_asinh(a, b) / 6.0 + cube_asinh(b, a) / 6.0
}

/// `∂/∂a` of [`rectangle`]: `∫₀^b √(a² + y²) dy = ½·(b·√(a² + b²) + a²·asinh(b/a))`.
fn rectangle_da(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        return 0.0;
    }
    let log_term = if a < 1e-100 { 0.0 } else { a * a * (b / a).asinh() };
    0.5 * (b * a.hypot(b) + log_term)
}

/// `g(p) = ∫_U |x − p| dx`, the mean distance from `p` to the unit square.
pub fn mean_distance_to_square(x: f64, y: f64) -> f64 {
    let (l, r, d, u) = (x, 1.0 - x, y, 1.0 - y);
    rectangle(l, d) + rectangle(r, d) + rectangle(l, u) + rectangle(r, u)
}

/// `∇g(p)`.
fn mean_distance_gradient(x: f64, y: f64) -> [f64; 2] {
    let (l, r, d, u) = (x, 1.0 - x, y, 1.0 - y);
    [
        rectangle_da(l, d) - rectangle_da(r, d) + rectangle_da(l, u) - rectangle_da(r, u),
        rectangle_da(d, l) - rectangle_da(u, l) + rectangle_da(d, r) - rectangle_da(u, r),
    ]
}

fn distance_kernel(p: &[f64x4; 2], q: &[f64x4; 2]) -> f64x4 {
    let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
    (dx * dx + dy * dy).sqrt()
}

/// `D_RE²` of the points `(xs[i], ys[i])`.
pub(crate) fn squared(xs: &[f64], ys: &[f64], progress: &dyn Progress) -> Result<f64, Cancelled> {
    let n = xs.len() as f64;
    let mut single = Sum::default();
    for (&x, &y) in xs.iter().zip(ys) {
        single.add(mean_distance_to_square(x, y));
    }
    let pairs = pairs::upper_triangle([xs, ys], distance_kernel, progress)?;
    // ¼·[(2/n)Σg − (2/n²)Σ_{i<j}|p_i − p_j| − E], the three terms added compensated.
    let mut total = Sum::default();
    total.add(2.0 * single.value() / n);
    total.add(-2.0 * pairs / (n * n));
    total.add(-MEAN_DISTANCE_IN_SQUARE);
    Ok(0.25 * total.value())
}

/// `D_RE` and its gradient with respect to every point (`[∂/∂x, ∂/∂y]` per point).
pub(crate) fn with_gradient(
    xs: &[f64],
    ys: &[f64],
    progress: &dyn Progress,
) -> Result<(f64, Vec<[f64; 2]>), Cancelled> {
    let d2 = squared(xs, ys, progress)?;
    let value = d2.max(0.0).sqrt();
    let n = xs.len() as f64;
    let pair_terms = pairs::row_vectors(xs, ys, |x, y, u, v| {
        let (dx, dy) = (x - u, y - v);
        let length = dx.hypot(dy);
        if length == 0.0 {
            [0.0, 0.0]
        } else {
            [dx / length, dy / length]
        }
    });
    // ∂D = ∂D²/(2D); at D = 0 (never, for a finite set) the gradient is taken as 0.
    let scale = if value > 0.0 { 0.25 / (2.0 * value) } else { 0.0 };
    let gradient = xs
        .iter()
        .zip(ys)
        .zip(pair_terms)
        .map(|((&x, &y), [px, py])| {
            let [gx, gy] = mean_distance_gradient(x, y);
            [scale * (2.0 / n * gx - 2.0 / (n * n) * px), scale * (2.0 / n * gy - 2.0 / (n * n) * py)]
        })
        .collect();
    Ok((value, gradient))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_constants_of_the_note() {
        let e = (2.0 + 2f64.sqrt() + 5.0 * (1.0 + 2f64.sqrt()).ln()) / 15.0;
        assert!((e - MEAN_DISTANCE_IN_SQUARE).abs() < 1e-16);
        assert!((mean_distance_to_square(0.5, 0.5) - 0.382598).abs() < 5e-7);
        // The mean of g over the square is E|X − Y| (midpoint rule on a fine grid).
        let m = 400;
        let mut s = 0.0;
        for i in 0..m {
            for j in 0..m {
                s += mean_distance_to_square((i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64);
            }
        }
        assert!((s / (m * m) as f64 - MEAN_DISTANCE_IN_SQUARE).abs() < 1e-6);
    }

    #[test]
    fn constructions_are_finite_at_the_tiniest_coordinates() {
        for &x in &[0.0, 5e-324, 1e-310, 1e-200, 1e-100, 0.5, 1.0 - f64::EPSILON, 1.0] {
            for &y in &[0.0, 5e-324, 0.25, 1.0] {
                assert!(mean_distance_to_square(x, y).is_finite());
                assert!(mean_distance_gradient(x, y).iter().all(|g| g.is_finite()));
            }
        }
    }

    #[test]
    fn the_gradient_of_g_is_its_derivative() {
        let h = 1e-6;
        for &(x, y) in &[(0.3, 0.7), (0.5, 0.5), (0.9, 0.1), (0.01, 0.99)] {
            let [gx, gy] = mean_distance_gradient(x, y);
            let fx = (mean_distance_to_square(x + h, y) - mean_distance_to_square(x - h, y)) / (2.0 * h);
            let fy = (mean_distance_to_square(x, y + h) - mean_distance_to_square(x, y - h)) / (2.0 * h);
            assert!((gx - fx).abs() < 1e-8 && (gy - fy).abs() < 1e-8, "{x} {y}: {gx} {fx} {gy} {fy}");
        }
    }
}
