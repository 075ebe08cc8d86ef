//! The predicates' internal building blocks, visible to the crate (and, with the `internals`
//! feature, to the project's tests): the exact stage of [`super::orient2d`], the integer key of the
//! lexicographic order, and the certified fixed-point pseudo-angles with which the sweeps sort and
//! compare directions cheaply (and their eight-lane vector form). None of them decides alone where a
//! key is uncertain: [`super::cmp_pencil_direction`] does.

use super::{sign_of_sum_of_products, Point, Sign};
use std::cmp::Ordering;
use wide::i32x8;

/// The exact stage of [`orient2d`], public so that tests can exercise it directly.
pub fn orient2d_exact(a: Point, b: Point, c: Point) -> Sign {
    sign_of_sum_of_products(&[
        (a.x, b.y, false),
        (a.x, c.y, true),
        (b.x, c.y, false),
        (b.x, a.y, true),
        (c.x, a.y, false),
        (c.x, b.y, true),
    ])
}

/// A key whose integer order is the lexicographic order of points of the pixel (`x`, then `y`).
///
/// Precondition: coordinates are non-negative with no `-0.0` (as [`crate::SampleSet`] guarantees):
/// the bit patterns of non-negative doubles order like the numbers.
#[inline]
pub fn lex_key(p: Point) -> u128 {
    debug_assert!(p.x.is_sign_positive() && p.y.is_sign_positive(), "lex_key needs non-negative coordinates");
    (p.x.to_bits() as u128) << 64 | p.y.to_bits() as u128
}

/// Fixed-point pseudo-angle of the folded direction of the line `centre–q` (`half` is
/// [`pencil_half`]`(centre, q)`), increasing with the angle over `(−π/2, π/2]`: a sorting key, and
/// with [`cmp_pencil_keys`] a certified filter for [`cmp_pencil_direction`].
///
/// Precondition: both points lie in `[0, 1]²` (so differences neither overflow nor lose more than
/// a relative `ε = 2^-53`), and `q ≠ centre`.
///
/// Error analysis. With the folded direction `(dx, dy)`, `dx ≥ 0`, the pseudo-angle
/// `t = dy / (dx + |dy|) ∈ (−1, 1]` is a strictly increasing function of the angle `θ` with
/// `|dt/dθ| ≤ 1`. The two rounded differences turn the direction by at most `ε`; the sum and the
/// division add a relative `2ε`, `t + 1` an absolute `ε`: the computed `t` is within `4ε + O(ε²)` of
/// the exact one (subnormal differences are exact, and a subnormal quotient errs by `2^-1075`).
/// Scaled by `2^31 − 1` (one more rounding) and rounded to an integer, the key `K` of an exact value
/// `T` lies within `1/2 + 10⁻⁵` units of it. Hence `K₂ ≥ K₁ + 2` implies `T₂ − T₁ > 0`.
#[inline]
pub fn pencil_key(centre: Point, q: Point, half: Sign) -> u32 {
    debug_assert!(
        (0.0..=1.0).contains(&centre.x)
            && (0.0..=1.0).contains(&centre.y)
            && (0.0..=1.0).contains(&q.x)
            && (0.0..=1.0).contains(&q.y),
        "pencil_key needs points of the pixel"
    );
    // Folding negates (exactly) when q is before the centre: a multiplication rather than a branch,
    // because which half a point falls in is a coin toss that a predictor loses half the time.
    let fold = if half == Sign::Positive { 1.0 } else { -1.0 };
    pencil_key_of_folded((q.x - centre.x) * fold, (q.y - centre.y) * fold)
}

/// [`pencil_key`] from the folded direction itself, `(dx, dy) = ±(q − centre)` with both differences
/// rounded as there (the error analysis above covers exactly this input). For loops that keep the
/// coordinates in separate arrays, so that the keys of many lines are computed side by side.
#[inline]
pub fn pencil_key_of_folded(dx: f64, dy: f64) -> u32 {
    let t = dy / (dx + dy.abs());
    // (t + 1)·(2^31 − 1) ∈ [0, 2^32 − 2]; adding 2^52 rounds it to the nearest integer, which then
    // sits in the low 32 bits of the mantissa: one addition instead of a saturating conversion.
    let scaled = (t + 1.0) * 2147483647.0 + 4503599627370496.0;
    scaled.to_bits() as u32
}

/// The order of two directions from their [`pencil_key`]s when the keys decide it (they differ by
/// at least 2 units), `None` when only [`cmp_pencil_direction`] can.
#[inline]
pub fn cmp_pencil_keys(k1: u32, k2: u32) -> Option<Ordering> {
    if k1 as u64 + 2 <= k2 as u64 {
        Some(Ordering::Less)
    } else if k2 as u64 + 2 <= k1 as u64 {
        Some(Ordering::Greater)
    } else {
        None
    }
}

/// A [`pencil_key`] with its sign bit flipped, as `i32`: signed comparison orders these as unsigned
/// comparison orders the keys, and signed comparison is what vector units have. At most `2^31 − 2`.
#[inline]
pub fn biased_pencil_key(key: u32) -> i32 {
    (key ^ 0x8000_0000) as i32
}

/// [`cmp_pencil_keys`]`(other, keys[t])` for eight keys at once, all biased ([`biased_pencil_key`]),
/// for loops that compare one direction with many: the masks (−1 where true) of the lanes where
/// `other`'s direction is certainly earlier (`Some(Less)`) and certainly later (`Some(Greater)`).
/// Where neither, only [`cmp_pencil_direction`] can decide.
#[inline]
pub fn cmp_pencil_keys_x8(other: i32, keys: i32x8) -> (i32x8, i32x8) {
    // Biased keys are at most 2^31 − 2: `+ 1` cannot overflow.
    let earlier = keys.simd_gt(i32x8::splat(other + 1)); // other ≤ key − 2
    let later = i32x8::splat(other).simd_gt(keys + i32x8::ONE); // other ≥ key + 2
    (earlier, later)
}
