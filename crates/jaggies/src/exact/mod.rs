//! Exact values of candidate half-planes, and their correct rounding to `f64`.
//!
//! # Design note
//!
//! *What.* For a directed line `a → b` through exact points of the pixel and a half-plane on its left
//! holding `count` of `n` samples, the exact rational `count/n − area` (closed) or `area − count/n`
//! (open), where `area` is the exact area of the part of `U = [0,1]²` left of the line. These are the
//! numbers the discrepancy is the maximum of; [`ExactValue`] compares them exactly and rounds them to
//! the nearest double (ties to even).
//!
//! *How: the area as a second difference.* Let `σ(z) = cross(b − a, z − a)`, the affine function whose
//! sign is `orient2d(a, b, z)`; write `σ(x, y) = σ₀₀ + α·x + β·y` with `α = −(b − a).y`,
//! `β = (b − a).x`. With `g(s) = max(s, 0)²/2` we have `g'' = H` (the step function), so
//! `∫₀¹∫₀¹ H(σ(x, y)) dx dy = [g(σ₁₁) − g(σ₁₀) − g(σ₀₁) + g(σ₀₀)] / (α·β)`, where `σ_ij` is `σ` at
//! the corner `(i, j)`. Hence, for a line parallel to neither axis,
//!
//! ```text
//! area = [P(σ₁₁) − P(σ₁₀) − P(σ₀₁) + P(σ₀₀)] / (2·α·β),   P(s) = max(s, 0)²,
//! ```
//!
//! and for a horizontal or vertical line the area is linear in one coordinate. The corner values
//! `σ_ij` are orientation determinants: polynomials of degree 2 in the input coordinates. Every
//! double is an integer times a power of two, so after scaling all four coordinates by one power of
//! two `2^S` (the smallest that makes them integers) the area is a ratio of integers, and so is the
//! value. No division, no rounding, no case analysis beyond the signs of the `σ`s, which are exact.
//!
//! *Integers.* Two paths compute the same values. Coordinates that are multiples of `2^-60` (every
//! generated pattern, most files: scale `S ≤ 60`) take `fixed`: six-limb two's-complement
//! integers with unrolled loops, every bound fixed in advance. Any other doubles (down to `5e-324`)
//! take `wide`: sign-magnitude integers of up to `WIDE` limbs that track the limbs in use. Both
//! are written here rather than taken from a crate: a heap-allocating big integer (num-bigint)
//! measured 875 ns per exact value, several times a whole evaluation of a 16-point set, and the
//! fixed-width crates either work in bytes or stop at 256 bits. `num-bigint` is used only to print a
//! value in lowest terms.
//!
//! *Bounds.* With `S` as above, coordinates have at most `S + 1` bits, `b − a` at most `S + 2`, the
//! `σ`s at most `2S + 5`, the area's numerator `4S + 12` and denominator `4S + 5`; a value's
//! numerator and denominator at most `4S + 45`; the products that compare two values `8S + 90`, and
//! the rounding at most `4S + 110`. `WIDE = 140` limbs cover `S ≤ 1074`, the largest there is, and
//! comparisons of fast-path values use `COMPARE` limbs. Every wide operation checks that its
//! result fits (a bug otherwise).
//!
//! *Rounding.* [`ExactValue::to_f64`] finds `floor(value · 2^k)` with 55 significant bits by one
//! estimated quotient corrected with exact multiplications, then rounds to nearest, ties to even,
//! with the remainder as sticky bit; subnormal results are handled by capping `k` at 1074.

mod fixed;
mod wide;

use crate::predicates::Point;
use fixed::FixedRatio;
use std::cmp::Ordering;
use std::fmt;
use wide::Wide;

/// Limbs for any double coordinates.
const WIDE: usize = 140;
/// Limbs to compare two fast-path values (products of numbers below `2^277`).
const COMPARE: usize = 10;

/// `x = m · 2^e` with `m` odd (or zero): exact for finite doubles.
pub(super) fn odd_decomposition(x: f64) -> (u64, i32) {
    debug_assert!(x.is_finite());
    let bits = x.abs().to_bits();
    let biased = (bits >> 52) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 { (fraction, -1074) } else { (fraction | (1u64 << 52), biased - 1075) };
    if m == 0 {
        return (0, 0);
    }
    let tz = m.trailing_zeros();
    (m >> tz, e + tz as i32)
}

/// The smallest `S ≥ 0` such that every value times `2^S` is an integer.
fn common_scale(values: &[f64]) -> i32 {
    values.iter().filter(|&&v| v != 0.0).map(|&v| -odd_decomposition(v).1).max().unwrap_or(0).max(0)
}

/// `x · 2^scale` as an exact integer (`x ≥ 0`, `x · 2^scale` an integer).
fn scaled<const L: usize>(x: f64, scale: i32) -> Wide<L> {
    debug_assert!(x >= 0.0);
    let (m, e) = odd_decomposition(x);
    if m == 0 {
        return Wide::ZERO;
    }
    debug_assert!(e + scale >= 0);
    Wide::from_shifted(m, (e + scale) as u32)
}

/// A non-negative rational `numerator / denominator` (`denominator > 0`) in `L` limbs; not reduced.
#[derive(Clone, Copy)]
pub(crate) struct Ratio<const L: usize> {
    numerator: Wide<L>,
    denominator: Wide<L>,
}

/// The exact area left of `a → b` as a ratio: `(numerator, denominator)` with `denominator > 0`.
fn area_left_of<const L: usize>(a: Point, b: Point, scale: i32) -> Ratio<L> {
    let (ax, ay, bx, by) =
        (scaled::<L>(a.x, scale), scaled::<L>(a.y, scale), scaled::<L>(b.x, scale), scaled::<L>(b.y, scale));
    let one = Wide::<L>::from_shifted(1, scale as u32);
    let ux = bx.sub(&ax);
    let uy = by.sub(&ay);
    // The pixel's left part is {z : σ(z) ≥ 0}, σ(z) = ux·(zy − ay) − uy·(zx − ax).
    if ux.is_zero() {
        // Vertical: left of an upward line is x < ax, of a downward one x > ax.
        let numerator = if uy.is_positive() { ax } else { one.sub(&ax) };
        return Ratio { numerator, denominator: one };
    }
    if uy.is_zero() {
        // Horizontal: left of a rightward line is y > ay.
        let numerator = if ux.is_positive() { one.sub(&ay) } else { ay };
        return Ratio { numerator, denominator: one };
    }
    let zero = Wide::<L>::ZERO;
    let sigma = |cx: &Wide<L>, cy: &Wide<L>| ux.mul(&cy.sub(&ay)).sub(&uy.mul(&cx.sub(&ax)));
    let positive_square = |s: Wide<L>| if s.is_positive() { s.mul(&s) } else { Wide::ZERO };
    let sum = positive_square(sigma(&one, &one))
        .sub(&positive_square(sigma(&one, &zero)))
        .sub(&positive_square(sigma(&zero, &one)))
        .add(&positive_square(sigma(&zero, &zero)));
    // 2·α·β in scaled units, times 2^(2S) to return to the unit square: α = −uy, β = ux.
    let denominator = uy.neg().mul(&ux).shl(2 * scale as u32 + 1);
    if denominator.is_negative() {
        Ratio { numerator: sum.neg(), denominator: denominator.neg() }
    } else {
        Ratio { numerator: sum, denominator }
    }
}

impl<const L: usize> Ratio<L> {
    fn cmp(&self, other: &Ratio<L>) -> Ordering {
        self.numerator.mul(&other.denominator).cmp(&other.numerator.mul(&self.denominator))
    }

    fn widen<const M: usize>(&self) -> Ratio<M> {
        Ratio { numerator: self.numerator.widen(), denominator: self.denominator.widen() }
    }

    /// The nearest double, ties to even.
    fn nearest_double(&self) -> f64 {
        let negative = self.numerator.is_negative();
        let (numerator, denominator) = (self.numerator.abs(), self.denominator);
        if numerator.is_zero() {
            return 0.0;
        }
        // value ∈ [2^(d − 1), 2^(d + 1)) with d = bits(num) − bits(den). Take k so that
        // floor(value · 2^k) has 55 or 56 bits (53 for the mantissa, one to round, one spare),
        // but never past 2^-1074 · 2^-2 (subnormal results have fewer bits).
        let d = numerator.bits() as i32 - denominator.bits() as i32;
        let k = (55 - d).min(1074 + 2);
        let (shifted_numerator, shifted_denominator) =
            if k >= 0 { (numerator.shl(k as u32), denominator) } else { (numerator, denominator.shl((-k) as u32)) };
        let (quotient, exact) = divide_small_quotient(&shifted_numerator, &shifted_denominator);
        let value = round_to_f64(quotient, exact, k);
        if negative {
            -value
        } else {
            value
        }
    }
}

/// `(floor(a / b), a mod b == 0)` for `a ≥ 0`, `b > 0` with a quotient below `2^63`.
fn divide_small_quotient<const L: usize>(a: &Wide<L>, b: &Wide<L>) -> (u64, bool) {
    // Estimate from the top 64 bits of b and the corresponding bits of a, then correct exactly.
    let t = b.bits().saturating_sub(64);
    let b_top = b.shr_magnitude(t).low_u128() as u64;
    let a_top = a.shr_magnitude(t);
    assert!(a_top.bits() <= 128, "divide_small_quotient: the quotient is too large");
    let mut q = (a_top.low_u128() / b_top as u128).min(u64::MAX as u128 >> 1) as u64;
    let mut r = a.sub(&b.mul_u64(q));
    while r.is_negative() {
        q -= 1;
        r = r.add(b);
    }
    while r.cmp(b) != Ordering::Less {
        q += 1;
        r = r.sub(b);
    }
    assert!(q < 1 << 63);
    (q, r.is_zero())
}

/// The nearest double to `(q + δ) · 2^-k` where `δ ∈ [0, 1)` is zero exactly when `exact`; `q` has
/// at most 57 bits and `k ≤ 1076`.
pub(super) fn round_to_f64(q: u64, exact: bool, k: i32) -> f64 {
    // Reduce q to at most 53 significant bits, keeping the dropped bits as a rounding decision; in
    // the subnormal range (exponent of the last kept bit below −1074) drop more.
    let bits = 64 - q.leading_zeros() as i32;
    let mut drop = (bits - 53).max(0);
    // The last kept bit has weight 2^(drop − k); it must be at least 2^-1074.
    drop = drop.max(-1074 + k);
    let (kept, half, sticky) = if drop == 0 {
        (q, false, !exact)
    } else if drop >= 64 {
        (0, false, q != 0 || !exact)
    } else {
        let kept = q >> drop;
        let rest = q & ((1u64 << drop) - 1);
        let half_bit = 1u64 << (drop - 1);
        (kept, rest & half_bit != 0, rest & (half_bit - 1) != 0 || !exact)
    };
    let round_up = half && (sticky || kept & 1 == 1);
    let mantissa = kept + round_up as u64;
    // mantissa · 2^(drop − k): exact in f64 (at most 2^53, scaled by a power of two in range).
    scale_by_power_of_two(mantissa as f64, drop - k)
}

/// `x · 2^e`, exactly, for `x` an integer below `2^54` and a result in the range of doubles.
fn scale_by_power_of_two(x: f64, e: i32) -> f64 {
    // Two steps so that neither factor over- or underflows on its own.
    let step = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    let mut value = x;
    let mut e = e;
    while e > 1000 {
        value *= step(1000);
        e -= 1000;
    }
    while e < -1000 {
        value *= step(-1000);
        e += 1000;
    }
    value * step(e)
}

/// An exact value: a rational number, compared exactly, rounded correctly, printed in lowest terms.
#[derive(Clone)]
pub struct ExactValue {
    ratio: Tier,
}

/// The integers of a value: fast-path ones inline; wide ones (over 2 KB, for coordinates that are
/// not multiples of `2^-60`) boxed, so that the common value stays small to move.
#[derive(Clone)]
enum Tier {
    Fixed(FixedRatio),
    Wide(Box<Ratio<WIDE>>),
}

impl ExactValue {
    /// The nearest double (ties to even).
    pub fn to_f64(&self) -> f64 {
        match &self.ratio {
            Tier::Fixed(r) => r.nearest_double(),
            Tier::Wide(r) => r.nearest_double(),
        }
    }

    fn as_ratio<const L: usize>(&self) -> Ratio<L> {
        match &self.ratio {
            Tier::Fixed(r) => Ratio { numerator: r.numerator.to_wide(), denominator: r.denominator.to_wide() },
            Tier::Wide(r) => r.widen(),
        }
    }

    /// The numerator and denominator in lowest terms, as decimal strings.
    pub fn lowest_terms(&self) -> (String, String) {
        use num_integer::Integer;
        let r = self.as_ratio::<WIDE>();
        let (n, d) = (r.numerator.abs().biguint(), r.denominator.biguint());
        let g = n.gcd(&d);
        let (n, d) =
            if g == num_bigint::BigUint::from(0u32) { (n, num_bigint::BigUint::from(1u32)) } else { (n / &g, d / &g) };
        let sign = if r.numerator.is_negative() { "-" } else { "" };
        (format!("{sign}{n}"), d.to_string())
    }
}

impl PartialEq for ExactValue {
    fn eq(&self, other: &ExactValue) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for ExactValue {}

impl PartialOrd for ExactValue {
    fn partial_cmp(&self, other: &ExactValue) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for ExactValue {
    fn cmp(&self, other: &ExactValue) -> Ordering {
        match (&self.ratio, &other.ratio) {
            (Tier::Fixed(_), Tier::Fixed(_)) => self.as_ratio::<COMPARE>().cmp(&other.as_ratio::<COMPARE>()),
            _ => self.as_ratio::<WIDE>().cmp(&other.as_ratio::<WIDE>()),
        }
    }
}

impl fmt::Display for ExactValue {
    /// `p/q` in lowest terms.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (n, d) = self.lowest_terms();
        write!(f, "{n}/{d}")
    }
}

impl fmt::Debug for ExactValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ExactValue({self} ≈ {:e})", self.to_f64())
    }
}

/// The exact values of the two half-planes of the directed line `a → b` (points of the pixel,
/// `a ≠ b`) with `left` of `n` samples strictly left of it and `on` on it:
/// `(closed, open) = ((left + on)/n − area, area − left/n)`, and the exact area itself.
pub(crate) fn line_values(a: Point, b: Point, left: u32, on: u32, n: u32) -> LineValues {
    let scale = common_scale(&[a.x, a.y, b.x, b.y]);
    if scale <= fixed::MAX_SCALE {
        let (closed, open, area) = fixed::values(a, b, left, on, n, scale);
        let closed_is_larger = fixed::at_least_same_denominator(&closed, &open);
        LineValues {
            closed: ExactValue { ratio: Tier::Fixed(closed) },
            open: ExactValue { ratio: Tier::Fixed(open) },
            area: ExactValue { ratio: Tier::Fixed(area) },
            closed_is_larger,
        }
    } else {
        let (closed, open, area) = values_in::<WIDE>(a, b, left, on, n, scale);
        // The same denominator: compare the numerators.
        let closed_is_larger = closed.numerator.cmp(&open.numerator) != Ordering::Less;
        LineValues {
            closed: ExactValue { ratio: Tier::Wide(Box::new(closed)) },
            open: ExactValue { ratio: Tier::Wide(Box::new(open)) },
            area: ExactValue { ratio: Tier::Wide(Box::new(area)) },
            closed_is_larger,
        }
    }
}

/// The larger of the exact values of the line's two half-planes (as [`line_values`]; the closed one
/// on a tie), whether it is the closed one, and the exact area: without building the other value.
pub(crate) fn larger_line_value(a: Point, b: Point, left: u32, on: u32, n: u32) -> (ExactValue, bool, ExactValue) {
    let scale = common_scale(&[a.x, a.y, b.x, b.y]);
    if scale <= fixed::MAX_SCALE {
        let (closed, open, area) = fixed::values(a, b, left, on, n, scale);
        let closed_is_larger = fixed::at_least_same_denominator(&closed, &open);
        let value = if closed_is_larger { closed } else { open };
        (ExactValue { ratio: Tier::Fixed(value) }, closed_is_larger, ExactValue { ratio: Tier::Fixed(area) })
    } else {
        line_values(a, b, left, on, n).larger()
    }
}

/// The exact values of a line's two half-planes and its area (see [`line_values`]).
#[derive(Clone, Debug)]
pub(crate) struct LineValues {
    pub(crate) closed: ExactValue,
    pub(crate) open: ExactValue,
    pub(crate) area: ExactValue,
    /// `closed ≥ open`.
    pub(crate) closed_is_larger: bool,
}

impl LineValues {
    /// The larger of the two values, closed on a tie, and whether it is the closed one.
    pub(crate) fn larger(self) -> (ExactValue, bool, ExactValue) {
        if self.closed_is_larger {
            (self.closed, true, self.area)
        } else {
            (self.open, false, self.area)
        }
    }
}

fn values_in<const L: usize>(
    a: Point,
    b: Point,
    left: u32,
    on: u32,
    n: u32,
    scale: i32,
) -> (Ratio<L>, Ratio<L>, Ratio<L>) {
    debug_assert!(a != b);
    let area = area_left_of::<L>(a, b, scale);
    let n_wide = Wide::<L>::from_u64(n as u64);
    let denominator = area.denominator.mul(&n_wide);
    let n_area = area.numerator.mul(&n_wide);
    let closed = area.denominator.mul_u64((left + on) as u64).sub(&n_area);
    let open = n_area.sub(&area.denominator.mul_u64(left as u64));
    (Ratio { numerator: closed, denominator }, Ratio { numerator: open, denominator }, area)
}

/// The generic path's values of a line, for tests that compare the two paths.
#[cfg(test)]
fn wide_line_values(a: Point, b: Point, left: u32, on: u32, n: u32) -> LineValues {
    let scale = common_scale(&[a.x, a.y, b.x, b.y]);
    let (closed, open, area) = values_in::<WIDE>(a, b, left, on, n, scale);
    let closed_is_larger = closed.numerator.cmp(&open.numerator) != Ordering::Less;
    LineValues {
        closed: ExactValue { ratio: Tier::Wide(Box::new(closed)) },
        open: ExactValue { ratio: Tier::Wide(Box::new(open)) },
        area: ExactValue { ratio: Tier::Wide(Box::new(area)) },
        closed_is_larger,
    }
}

/// The exact value of an anchored box `[0, x) × [0, y)` (open) or `[0, x] × [0, y]` (closed) of the
/// star discrepancy holding `count` of `n` samples: `x·y − count/n` for an open box (too few
/// points), `count/n − x·y` for a closed one (too many); `None` when that is negative (such a box is
/// never the maximum, which is at least 0). `x`, `y` are in `[0, 1]`.
///
/// With `S` the common scale of `x` and `y`, `x·y = X·Y / 2^2S` for integers `X`, `Y` below
/// `2^(S+1)`, so the value is `±(n·X·Y − count·2^2S) / (n·2^2S)`: at most `2S + 100` bits.
pub(crate) fn box_value(x: f64, y: f64, count: u32, n: u32, closed: bool) -> Option<ExactValue> {
    let scale = common_scale(&[x, y]);
    let product = scaled::<WIDE>(x, scale).mul(&scaled::<WIDE>(y, scale)).mul_u64(n as u64);
    let counted = Wide::<WIDE>::from_shifted(count as u64, 2 * scale as u32);
    let numerator = if closed { counted.sub(&product) } else { product.sub(&counted) };
    if numerator.is_negative() {
        return None;
    }
    let denominator = Wide::<WIDE>::from_shifted(n as u64, 2 * scale as u32);
    Some(ExactValue { ratio: Tier::Wide(Box::new(Ratio { numerator, denominator })) })
}

#[cfg(test)]
mod tests {
    use super::wide::tests::{big, random_wide};
    use super::*;
    use crate::sampling::rng::Rng;
    use num_bigint::BigInt;

    /// An independent correct rounding: the rational as a long decimal with a sticky digit, read by
    /// Rust's (correctly rounded) decimal parser.
    fn rounded_by_decimal(n: &BigInt, d: &BigInt) -> f64 {
        use num_integer::Integer;
        let negative = (n < &BigInt::from(0)) != (d < &BigInt::from(0));
        let (n, d) = (n.magnitude().clone(), d.magnitude().clone());
        let (whole, mut rest) = n.div_rem(&d);
        let mut text = format!("{whole}.");
        for _ in 0..1200 {
            rest *= 10u32;
            let (digit, r) = rest.div_rem(&d);
            text.push_str(&digit.to_string());
            rest = r;
        }
        if rest != num_bigint::BigUint::from(0u32) {
            text.push('1');
        }
        let v: f64 = text.parse().unwrap();
        if negative {
            -v
        } else {
            v
        }
    }

    #[test]
    fn rounding_is_correct_against_a_decimal_oracle() {
        let mut rng = Rng::new(0x0dd_ba11_cafe_f00d);
        let mut checked = 0;
        for case in 0..6000 {
            let (la, lb) = (1 + (rng.next_u64() % 6) as usize, 1 + (rng.next_u64() % 6) as usize);
            let mut a = random_wide::<40>(&mut rng, la).abs();
            let mut b = random_wide::<40>(&mut rng, lb).abs();
            if b.is_zero() {
                continue;
            }
            // Exact midpoints and exact doubles too: a = (2m + 1)·2^j, b = 2^i.
            if case % 7 == 0 {
                let m = rng.next_u64() >> 10 | 1;
                a = Wide::from_u64(m).shl((rng.next_u64() % 100) as u32);
                b = Wide::from_u64(1).shl((rng.next_u64() % 1200) as u32);
            }
            let r = Ratio { numerator: a, denominator: b };
            let expected = rounded_by_decimal(&big(&a), &big(&b));
            assert_eq!(r.nearest_double().to_bits(), expected.to_bits(), "{} / {}", big(&a), big(&b));
            checked += 1;
        }
        assert!(checked > 5000);
        // Subnormal and tiny results.
        for (n, shift) in [(1u64, 1074u32), (3, 1075), (1, 1075), (1, 1076), (5, 1076), (7, 1100), (12345, 1080)] {
            let r = Ratio::<40> { numerator: Wide::from_u64(n), denominator: Wide::from_u64(1).shl(shift) };
            let expected = rounded_by_decimal(&BigInt::from(n), &(BigInt::from(1) << shift));
            assert_eq!(r.nearest_double().to_bits(), expected.to_bits(), "{n} / 2^{shift}");
        }
    }

    #[test]
    fn areas_of_simple_lines() {
        let p = Point::new;
        let area = |a: Point, b: Point| line_values(a, b, 0, 0, 1).area.to_f64();
        assert_eq!(area(p(0.0, 0.25), p(1.0, 0.25)), 0.75);
        assert_eq!(area(p(1.0, 0.25), p(0.0, 0.25)), 0.25);
        assert_eq!(area(p(0.0, 0.0), p(1.0, 1.0)), 0.5);
        assert_eq!(area(p(0.0, 0.0), p(0.0, 1.0)), 0.0);
        assert_eq!(area(p(0.0, 1.0), p(0.0, 0.0)), 1.0);
        assert_eq!(area(p(0.5, 0.0), p(0.0, 0.5)), 0.125);
        assert_eq!(area(p(0.25, 0.1), p(0.75, 0.9)), 0.5);
        // The corner cut of the shared note: {(0,0)}, the closed half-plane x ≤ 0.
        let v = line_values(p(0.0, 0.0), p(0.0, 1.0), 0, 1, 1);
        assert_eq!(v.closed.to_f64(), 1.0);
        assert_eq!(v.closed.to_string(), "1/1");
        // Tiny coordinates take the wide integers.
        let tiny = f64::from_bits(1);
        assert_eq!(area(p(tiny, 0.0), p(tiny, 1.0)), tiny);
        // The issue's example: {(0, 0.75), (5e-324, 0.25)}, the open half-plane beside their line
        // holds no point and all of the pixel but a sliver of area 0.5625·5e-324.
        let v = line_values(p(0.0, 0.75), p(tiny, 0.25), 0, 2, 2);
        assert_eq!(v.open.to_f64(), 1.0);
        assert!(v.open < line_values(p(0.0, 1.0), p(0.0, 0.0), 0, 0, 2).area, "below 1 exactly");
    }

    #[test]
    fn the_fast_path_agrees_with_the_wide_path() {
        // Random lines through points that are multiples of 2^-k (k up to 60), lattice lines, axis
        // lines and lines through corners, with random counts: the same values, the same rounding.
        let mut rng = Rng::new(0xfa57_0001);
        let coordinate = |rng: &mut Rng| -> f64 {
            match rng.next_u64() % 6 {
                0 => 0.0,
                1 => 1.0,
                2 => (rng.next_u64() % 9) as f64 / 8.0,
                _ => {
                    let k = 1 + rng.next_u64() % 60;
                    ((rng.next_u64() >> (64 - k)) as f64 / (1u64 << k) as f64).min(1.0)
                }
            }
        };
        let mut checked = 0;
        for _ in 0..30_000 {
            let (a, b) = (
                Point::new(coordinate(&mut rng), coordinate(&mut rng)),
                Point::new(coordinate(&mut rng), coordinate(&mut rng)),
            );
            if a == b {
                continue;
            }
            let n = 1 + (rng.next_u64() % 5000) as u32;
            let left = (rng.next_u64() % (n as u64 + 1)) as u32;
            let on = (rng.next_u64() % (n as u64 + 1 - left as u64)) as u32;
            let fast = line_values(a, b, left, on, n);
            let wide = wide_line_values(a, b, left, on, n);
            assert!(matches!(fast.closed.ratio, Tier::Fixed(_)), "{a:?} {b:?} take the fast path");
            for (f, w) in [(&fast.closed, &wide.closed), (&fast.open, &wide.open), (&fast.area, &wide.area)] {
                assert_eq!(f, w, "{a:?} → {b:?}, {left}, {on}, {n}");
                assert_eq!(f.to_f64().to_bits(), w.to_f64().to_bits(), "{a:?} → {b:?}, {left}, {on}, {n}");
            }
            assert_eq!(fast.closed_is_larger, wide.closed_is_larger);
            checked += 1;
        }
        assert!(checked > 25_000);
    }
}
