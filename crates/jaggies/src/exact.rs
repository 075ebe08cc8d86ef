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
//! *Integers.* [`Wide`] is a sign-magnitude integer of `L` 64-bit limbs on the stack, with only the
//! operations this module needs; it tracks the limbs in use, so its cost follows the numbers' size.
//! Written here rather than taken from a crate because a heap-allocating big integer (num-bigint)
//! measured 875 ns per exact value, several times an evaluation of a 16-point set, and the
//! fixed-width crates either work in bytes or are 256-bit only. Coordinates that are multiples of
//! `2^-60` (every generated pattern, most files) need `S ≤ 60` and fit [`NARROW`] limbs; others (down to
//! `5e-324`) use [`WIDE`] limbs, so no input is out of range. `num-bigint` is used only to print a
//! value in lowest terms.
//!
//! *Bounds.* With `S` as above, coordinates have at most `S + 1` bits, `b − a` at most `S + 2`, the
//! `σ`s at most `2S + 5`, the area's numerator `4S + 12` and denominator `4S + 5`; a value's
//! numerator and denominator at most `4S + 45`; the products that compare two values `8S + 90`, and
//! the rounding at most `4S + 110`. `NARROW = 10` limbs covers `S ≤ 60`, `WIDE = 140` covers
//! `S ≤ 1074`, the largest there is. Every operation checks that its result fits (a bug otherwise).
//!
//! *Rounding.* [`ExactValue::to_f64`] finds `floor(value · 2^k)` with 55 significant bits by one
//! estimated quotient corrected with exact multiplications, then rounds to nearest, ties to even,
//! with the remainder as sticky bit; subnormal results are handled by capping `k` at 1074.

use crate::predicates::Point;
use std::cmp::Ordering;
use std::fmt;

/// Limbs for coordinates that are multiples of `2^-60`.
const NARROW: usize = 10;
/// Limbs for any double coordinates.
const WIDE: usize = 140;
/// The largest scale `S` the narrow integers take.
const NARROW_MAX_SCALE: i32 = 60;

/// A sign-magnitude integer of at most `L` 64-bit limbs, little-endian.
#[derive(Clone, Copy)]
pub(crate) struct Wide<const L: usize> {
    limbs: [u64; L],
    /// Limbs in use: `limbs[len..]` are zero, and `limbs[len − 1] ≠ 0` unless the value is zero.
    len: usize,
    negative: bool,
}

impl<const L: usize> Wide<L> {
    const ZERO: Wide<L> = Wide { limbs: [0; L], len: 0, negative: false };

    fn from_u128(v: u128) -> Wide<L> {
        let mut w = Wide::ZERO;
        w.limbs[0] = v as u64;
        w.limbs[1] = (v >> 64) as u64;
        w.trim_from(2);
        w
    }

    fn from_u64(v: u64) -> Wide<L> {
        Wide::from_u128(v as u128)
    }

    /// `m · 2^shift`.
    fn from_shifted(m: u64, shift: u32) -> Wide<L> {
        Wide::from_u64(m).shl(shift)
    }

    fn is_zero(&self) -> bool {
        self.len == 0
    }

    fn is_negative(&self) -> bool {
        self.negative && self.len > 0
    }

    fn is_positive(&self) -> bool {
        !self.negative && self.len > 0
    }

    /// Sets `len` from the limbs below `upper`; a zero is never negative.
    fn trim_from(&mut self, upper: usize) {
        let mut len = upper.min(L);
        while len > 0 && self.limbs[len - 1] == 0 {
            len -= 1;
        }
        self.len = len;
        if len == 0 {
            self.negative = false;
        }
    }

    /// The number of significant bits of the magnitude (0 for zero).
    fn bits(&self) -> u32 {
        if self.len == 0 {
            0
        } else {
            64 * (self.len as u32 - 1) + (64 - self.limbs[self.len - 1].leading_zeros())
        }
    }

    fn neg(mut self) -> Wide<L> {
        if self.len > 0 {
            self.negative = !self.negative;
        }
        self
    }

    fn abs(mut self) -> Wide<L> {
        self.negative = false;
        self
    }

    fn cmp_magnitude(&self, other: &Wide<L>) -> Ordering {
        if self.len != other.len {
            return self.len.cmp(&other.len);
        }
        for k in (0..self.len).rev() {
            match self.limbs[k].cmp(&other.limbs[k]) {
                Ordering::Equal => continue,
                o => return o,
            }
        }
        Ordering::Equal
    }

    /// `|self| + |other|`, with `self`'s sign.
    fn add_magnitude(&self, other: &Wide<L>) -> Wide<L> {
        let mut out = Wide { limbs: [0; L], len: 0, negative: self.negative };
        let len = self.len.max(other.len);
        let mut carry = false;
        for k in 0..len {
            let (s1, c1) = self.limbs[k].overflowing_add(other.limbs[k]);
            let (s2, c2) = s1.overflowing_add(carry as u64);
            out.limbs[k] = s2;
            carry = c1 || c2;
        }
        if carry {
            assert!(len < L, "exact arithmetic: a sum does not fit in {L} limbs");
            out.limbs[len] = 1;
        }
        out.trim_from(len + 1);
        out
    }

    /// `|self| − |other|` for `|self| ≥ |other|`, with `self`'s sign.
    fn sub_magnitude(&self, other: &Wide<L>) -> Wide<L> {
        let mut out = Wide { limbs: [0; L], len: 0, negative: self.negative };
        let mut borrow = false;
        for k in 0..self.len {
            let (d1, b1) = self.limbs[k].overflowing_sub(other.limbs[k]);
            let (d2, b2) = d1.overflowing_sub(borrow as u64);
            out.limbs[k] = d2;
            borrow = b1 || b2;
        }
        debug_assert!(!borrow, "sub_magnitude needs |self| ≥ |other|");
        out.trim_from(self.len);
        out
    }

    fn add(&self, other: &Wide<L>) -> Wide<L> {
        if self.is_negative() == other.is_negative() {
            let mut sum = self.add_magnitude(other);
            sum.negative = self.is_negative() && sum.len > 0;
            return sum;
        }
        match self.cmp_magnitude(other) {
            Ordering::Less => other.sub_magnitude(self),
            _ => self.sub_magnitude(other),
        }
    }

    fn sub(&self, other: &Wide<L>) -> Wide<L> {
        self.add(&other.neg())
    }

    fn mul(&self, other: &Wide<L>) -> Wide<L> {
        let mut out = Wide { limbs: [0; L], len: 0, negative: self.is_negative() != other.is_negative() };
        if self.len == 0 || other.len == 0 {
            return Wide::ZERO;
        }
        assert!(self.len + other.len <= L + 1, "exact arithmetic: a product does not fit in {L} limbs");
        for i in 0..self.len {
            let mut carry = 0u128;
            let x = self.limbs[i] as u128;
            for j in 0..other.len {
                let k = i + j;
                let t = x * other.limbs[j] as u128 + out.limbs[k] as u128 + carry;
                out.limbs[k] = t as u64;
                carry = t >> 64;
            }
            let k = i + other.len;
            if carry != 0 {
                assert!(k < L, "exact arithmetic: a product does not fit in {L} limbs");
                out.limbs[k] = carry as u64;
            }
        }
        out.trim_from(self.len + other.len);
        out
    }

    fn mul_u64(&self, m: u64) -> Wide<L> {
        self.mul(&Wide::from_u64(m))
    }

    fn shl(&self, shift: u32) -> Wide<L> {
        if self.len == 0 {
            return *self;
        }
        let (words, bits) = ((shift / 64) as usize, shift % 64);
        assert!(self.bits() + shift <= 64 * L as u32, "exact arithmetic: a shift does not fit in {L} limbs");
        let mut out = Wide { limbs: [0; L], len: 0, negative: self.negative };
        for k in (0..self.len).rev() {
            let v = self.limbs[k];
            if bits == 0 {
                out.limbs[k + words] = v;
            } else {
                if k + words + 1 < L {
                    out.limbs[k + words + 1] |= v >> (64 - bits);
                }
                out.limbs[k + words] |= v << bits;
            }
        }
        out.trim_from(self.len + words + 1);
        out
    }

    /// `floor(|self| / 2^shift)` with `self`'s sign (the magnitude shifted right).
    fn shr_magnitude(&self, shift: u32) -> Wide<L> {
        let (words, bits) = ((shift / 64) as usize, shift % 64);
        let mut out = Wide { limbs: [0; L], len: 0, negative: self.negative };
        if words >= self.len {
            return Wide::ZERO;
        }
        for k in words..self.len {
            let mut v = self.limbs[k] >> bits;
            if bits > 0 && k + 1 < self.len {
                v |= self.limbs[k + 1] << (64 - bits);
            }
            out.limbs[k - words] = v;
        }
        out.trim_from(self.len - words);
        out
    }

    /// The low 128 bits of the magnitude.
    fn low_u128(&self) -> u128 {
        self.limbs[0] as u128 | (self.limbs.get(1).copied().unwrap_or(0) as u128) << 64
    }

    fn cmp(&self, other: &Wide<L>) -> Ordering {
        match (self.is_negative(), other.is_negative()) {
            (false, true) => Ordering::Greater,
            (true, false) => Ordering::Less,
            (false, false) => self.cmp_magnitude(other),
            (true, true) => other.cmp_magnitude(self),
        }
    }

    fn widen<const M: usize>(&self) -> Wide<M> {
        assert!(self.len <= M);
        let mut out = Wide::<M>::ZERO;
        out.limbs[..self.len].copy_from_slice(&self.limbs[..self.len]);
        out.len = self.len;
        out.negative = self.negative;
        out
    }

    fn to_biguint(&self) -> num_bigint::BigUint {
        let mut words = Vec::with_capacity(2 * self.len);
        for &l in &self.limbs[..self.len] {
            words.push(l as u32);
            words.push((l >> 32) as u32);
        }
        num_bigint::BigUint::new(words)
    }
}

/// `x = m · 2^e` with `m` odd (or zero): exact for finite doubles.
fn odd_decomposition(x: f64) -> (u64, i32) {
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
    values
        .iter()
        .filter(|&&v| v != 0.0)
        .map(|&v| -odd_decomposition(v).1)
        .max()
        .unwrap_or(0)
        .max(0)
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
    let (ax, ay, bx, by) = (scaled::<L>(a.x, scale), scaled::<L>(a.y, scale), scaled::<L>(b.x, scale), scaled::<L>(b.y, scale));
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
    fn to_f64(&self) -> f64 {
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
fn round_to_f64(q: u64, exact: bool, k: i32) -> f64 {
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

/// The integers of a value: narrow ones inline; wide ones (over 2 KB, for coordinates that are not
/// multiples of `2^-60`) boxed, so that the common value stays small to move.
#[derive(Clone)]
enum Tier {
    Narrow(Ratio<NARROW>),
    Wide(Box<Ratio<WIDE>>),
}

impl ExactValue {
    /// The nearest double (ties to even).
    pub fn to_f64(&self) -> f64 {
        match &self.ratio {
            Tier::Narrow(r) => r.to_f64(),
            Tier::Wide(r) => r.to_f64(),
        }
    }

    fn wide(&self) -> Ratio<WIDE> {
        match &self.ratio {
            Tier::Narrow(r) => r.widen(),
            Tier::Wide(r) => **r,
        }
    }

    /// The numerator and denominator in lowest terms, as decimal strings.
    pub fn lowest_terms(&self) -> (String, String) {
        use num_integer::Integer;
        let r = self.wide();
        let (n, d) = (r.numerator.abs().to_biguint(), r.denominator.to_biguint());
        let g = n.gcd(&d);
        let (n, d) = if g == num_bigint::BigUint::from(0u32) { (n, num_bigint::BigUint::from(1u32)) } else { (n / &g, d / &g) };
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
            (Tier::Narrow(a), Tier::Narrow(b)) => a.cmp(b),
            _ => self.wide().cmp(&other.wide()),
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
    if scale <= NARROW_MAX_SCALE {
        let (closed, open, area) = values_in::<NARROW>(a, b, left, on, n, scale);
        LineValues {
            closed: ExactValue { ratio: Tier::Narrow(closed) },
            open: ExactValue { ratio: Tier::Narrow(open) },
            area: ExactValue { ratio: Tier::Narrow(area) },
        }
    } else {
        let (closed, open, area) = values_in::<WIDE>(a, b, left, on, n, scale);
        LineValues {
            closed: ExactValue { ratio: Tier::Wide(Box::new(closed)) },
            open: ExactValue { ratio: Tier::Wide(Box::new(open)) },
            area: ExactValue { ratio: Tier::Wide(Box::new(area)) },
        }
    }
}

/// The exact values of a line's two half-planes and its area (see [`line_values`]).
#[derive(Clone, Debug)]
pub(crate) struct LineValues {
    pub(crate) closed: ExactValue,
    pub(crate) open: ExactValue,
    pub(crate) area: ExactValue,
}

fn values_in<const L: usize>(a: Point, b: Point, left: u32, on: u32, n: u32, scale: i32) -> (Ratio<L>, Ratio<L>, Ratio<L>) {
    debug_assert!(a != b);
    let area = area_left_of::<L>(a, b, scale);
    let n_wide = Wide::<L>::from_u64(n as u64);
    let denominator = area.denominator.mul(&n_wide);
    let n_area = area.numerator.mul(&n_wide);
    let closed = area.denominator.mul_u64((left + on) as u64).sub(&n_area);
    let open = n_area.sub(&area.denominator.mul_u64(left as u64));
    (Ratio { numerator: closed, denominator }, Ratio { numerator: open, denominator }, area)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_bigint::{BigInt, Sign as BigSign};

    fn big<const L: usize>(w: &Wide<L>) -> BigInt {
        let sign = if w.is_negative() { BigSign::Minus } else { BigSign::Plus };
        BigInt::from_biguint(sign, w.to_biguint())
    }

    struct Xorshift(u64);
    impl Xorshift {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
        fn wide<const L: usize>(&mut self, limbs: usize) -> Wide<L> {
            let mut w = Wide::<L>::ZERO;
            for k in 0..limbs {
                w.limbs[k] = if self.next() % 5 == 0 { 0 } else { self.next() >> (self.next() % 64) };
            }
            w.negative = self.next() % 2 == 0;
            w.trim_from(limbs);
            w
        }
    }

    #[test]
    fn wide_arithmetic_agrees_with_num_bigint() {
        let mut rng = Xorshift(0x1234_5678_9abc_def1);
        for _ in 0..20_000 {
            let (la, lb) = ((rng.next() % 5) as usize, (rng.next() % 5) as usize);
            let a = rng.wide::<12>(la);
            let b = rng.wide::<12>(lb);
            assert_eq!(big(&a.add(&b)), big(&a) + big(&b));
            assert_eq!(big(&a.sub(&b)), big(&a) - big(&b));
            assert_eq!(big(&a.mul(&b)), big(&a) * big(&b));
            let s = (rng.next() % 200) as u32;
            assert_eq!(big(&a.shl(s)), big(&a) << s);
            let magnitude = BigInt::from_biguint(BigSign::Plus, a.to_biguint());
            assert_eq!(big(&a.abs().shr_magnitude(s)), magnitude >> s);
            assert_eq!(a.cmp(&b), big(&a).cmp(&big(&b)));
        }
    }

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
        let mut rng = Xorshift(0x0dd_ba11_cafe_f00d);
        let mut checked = 0;
        for case in 0..6000 {
            let (la, lb) = (1 + (rng.next() % 6) as usize, 1 + (rng.next() % 6) as usize);
            let mut a = rng.wide::<40>(la);
            let mut b = rng.wide::<40>(lb).abs();
            a.negative = false;
            if b.is_zero() {
                continue;
            }
            // Exact midpoints and exact doubles too: a = (2m + 1)·2^j, b = 2^i.
            if case % 7 == 0 {
                let m = rng.next() >> 10 | 1;
                a = Wide::from_u64(m).shl((rng.next() % 100) as u32);
                b = Wide::from_u64(1).shl((rng.next() % 1200) as u32);
            }
            let r = Ratio { numerator: a, denominator: b };
            let expected = rounded_by_decimal(&big(&a), &big(&b));
            assert_eq!(r.to_f64().to_bits(), expected.to_bits(), "{} / {}", big(&a), big(&b));
            checked += 1;
        }
        assert!(checked > 5000);
        // Subnormal and tiny results.
        for (n, shift) in [(1u64, 1074u32), (3, 1075), (1, 1075), (1, 1076), (5, 1076), (7, 1100), (12345, 1080)] {
            let r = Ratio::<40> { numerator: Wide::from_u64(n), denominator: Wide::from_u64(1).shl(shift) };
            let expected = rounded_by_decimal(&BigInt::from(n), &(BigInt::from(1) << shift));
            assert_eq!(r.to_f64().to_bits(), expected.to_bits(), "{n} / 2^{shift}");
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
}
