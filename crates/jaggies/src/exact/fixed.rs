//! The fast path of the exact values: lines through points whose coordinates are multiples of
//! `2^-60` (scale `S ≤ 60`: every generated pattern and most files), where every integer of the
//! computation has a fixed bound and fits [`Fixed`], six 64-bit limbs in two's complement with
//! fully unrolled loops: no length to track, no allocation, no branch on size.
//!
//! *Bounds* (`S ≤ 60`). Scaled coordinates are at most `2^60`, the direction's components at most
//! `2^60` in size (`i64`), the corner values `σ` at most `2^121` (`i128`), their squares `2^242`, the
//! area's numerator `2^244` and denominator `2α·β·2^(2S)` `2^241`; a value's numerator is below
//! `2^277` and its denominator `2^273`. Rounding shifts the numerator to at most `55 + 274` bits and
//! multiplies the denominator by a quotient below `2^57`: at most `2^331`. Six limbs hold `2^383`.
//! The generic path ([`super::wide`]) computes the same values; the tests compare the two.

use super::wide::Wide;
use super::{odd_decomposition, round_to_f64};
use crate::predicates::Point;
use std::cmp::Ordering;

const LIMBS: usize = 6;

/// The largest scale this path takes.
pub(super) const MAX_SCALE: i32 = 60;

/// A 384-bit two's-complement integer, little-endian.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Fixed([u64; LIMBS]);

// Carries run through parallel arrays limb by limb: indexed loops read better than zipped iterators.
#[allow(clippy::needless_range_loop)]
impl Fixed {
    const ZERO: Fixed = Fixed([0; LIMBS]);

    fn from_i128(v: i128) -> Fixed {
        let fill = if v < 0 { u64::MAX } else { 0 };
        let mut limbs = [fill; LIMBS];
        limbs[0] = v as u64;
        limbs[1] = (v >> 64) as u64;
        Fixed(limbs)
    }

    fn from_u128(v: u128) -> Fixed {
        let mut limbs = [0; LIMBS];
        limbs[0] = v as u64;
        limbs[1] = (v >> 64) as u64;
        Fixed(limbs)
    }

    fn is_negative(&self) -> bool {
        self.0[LIMBS - 1] >> 63 == 1
    }

    fn is_zero(&self) -> bool {
        self.0.iter().all(|&l| l == 0)
    }

    fn add(&self, other: &Fixed) -> Fixed {
        let mut out = [0; LIMBS];
        let mut carry = 0u64;
        for k in 0..LIMBS {
            let (s1, c1) = self.0[k].overflowing_add(other.0[k]);
            let (s2, c2) = s1.overflowing_add(carry);
            out[k] = s2;
            carry = (c1 | c2) as u64;
        }
        Fixed(out)
    }

    fn neg(&self) -> Fixed {
        let mut out = [0; LIMBS];
        let mut carry = 1u64;
        for k in 0..LIMBS {
            let (s, c) = (!self.0[k]).overflowing_add(carry);
            out[k] = s;
            carry = c as u64;
        }
        Fixed(out)
    }

    fn sub(&self, other: &Fixed) -> Fixed {
        let mut out = [0; LIMBS];
        let mut borrow = 0u64;
        for k in 0..LIMBS {
            let (d1, b1) = self.0[k].overflowing_sub(other.0[k]);
            let (d2, b2) = d1.overflowing_sub(borrow);
            out[k] = d2;
            borrow = (b1 | b2) as u64;
        }
        Fixed(out)
    }

    /// `self · m`, for values whose product stays within the bound (two's complement wraps, so the
    /// sign comes out right).
    fn mul_u64(&self, m: u64) -> Fixed {
        let mut out = [0; LIMBS];
        let mut carry = 0u128;
        for k in 0..LIMBS {
            let t = self.0[k] as u128 * m as u128 + carry;
            out[k] = t as u64;
            carry = t >> 64;
        }
        Fixed(out)
    }

    /// `σ²` for `|σ| < 2^127`.
    fn square(v: i128) -> Fixed {
        let m = v.unsigned_abs();
        let (lo, hi) = (m as u64 as u128, m >> 64);
        // (hi·2^64 + lo)² = hi²·2^128 + 2·hi·lo·2^64 + lo²
        let low = lo * lo;
        let middle = hi * lo; // < 2^127: hi < 2^63
        let high = hi * hi;
        let mut out = Fixed::from_u128(low);
        out = out.add(&Fixed::from_u128(middle).shl(65));
        out.add(&Fixed::from_u128(high).shl(128))
    }

    fn shl(&self, shift: u32) -> Fixed {
        let (words, bits) = ((shift / 64) as usize, shift % 64);
        let mut out = [0; LIMBS];
        for k in (words..LIMBS).rev() {
            let v = self.0[k - words];
            out[k] = if bits == 0 {
                v
            } else {
                v << bits | if k > words { self.0[k - words - 1] >> (64 - bits) } else { 0 }
            };
        }
        Fixed(out)
    }

    /// Logical shift right (for non-negative values).
    fn shr(&self, shift: u32) -> Fixed {
        let (words, bits) = ((shift / 64) as usize, shift % 64);
        let mut out = [0; LIMBS];
        for k in 0..LIMBS.saturating_sub(words) {
            let v = self.0[k + words];
            out[k] = if bits == 0 {
                v
            } else {
                v >> bits | if k + words + 1 < LIMBS { self.0[k + words + 1] << (64 - bits) } else { 0 }
            };
        }
        Fixed(out)
    }

    /// Significant bits of a non-negative value.
    fn bits(&self) -> u32 {
        for k in (0..LIMBS).rev() {
            if self.0[k] != 0 {
                return 64 * k as u32 + 64 - self.0[k].leading_zeros();
            }
        }
        0
    }

    fn cmp(&self, other: &Fixed) -> Ordering {
        match (self.is_negative(), other.is_negative()) {
            (false, true) => return Ordering::Greater,
            (true, false) => return Ordering::Less,
            _ => {}
        }
        // Same sign: two's complement orders like the unsigned bits.
        for k in (0..LIMBS).rev() {
            match self.0[k].cmp(&other.0[k]) {
                Ordering::Equal => continue,
                o => return o,
            }
        }
        Ordering::Equal
    }

    pub(super) fn to_wide<const L: usize>(self) -> Wide<L> {
        let negative = self.is_negative();
        let magnitude = if negative { self.neg() } else { self };
        let mut w = Wide::<L>::ZERO;
        for k in (0..LIMBS).rev() {
            w = w.shl(64).add(&Wide::from_u64(magnitude.0[k]));
        }
        if negative {
            w.neg()
        } else {
            w
        }
    }
}

/// A rational with a [`Fixed`] numerator and a positive denominator; not reduced.
#[derive(Clone, Copy, Debug)]
pub(super) struct FixedRatio {
    pub(super) numerator: Fixed,
    pub(super) denominator: Fixed,
}

impl FixedRatio {
    /// The nearest double, ties to even (as [`super::Ratio::nearest_double`]).
    pub(super) fn nearest_double(&self) -> f64 {
        let negative = self.numerator.is_negative();
        let numerator = if negative { self.numerator.neg() } else { self.numerator };
        let denominator = self.denominator;
        if numerator.is_zero() {
            return 0.0;
        }
        let d = numerator.bits() as i32 - denominator.bits() as i32;
        let k = (55 - d).min(1074 + 2);
        let (a, b) =
            if k >= 0 { (numerator.shl(k as u32), denominator) } else { (numerator, denominator.shl((-k) as u32)) };
        // Estimate the quotient (below 2^57) from the top 64 bits of b, then correct it exactly.
        let t = b.bits().saturating_sub(64);
        let b_top = b.shr(t).0[0];
        let a_top = a.shr(t);
        let mut q = ((a_top.0[0] as u128 | (a_top.0[1] as u128) << 64) / b_top as u128) as u64;
        let mut r = a.sub(&b.mul_u64(q));
        while r.is_negative() {
            q -= 1;
            r = r.add(&b);
        }
        while r.cmp(&b) != Ordering::Less {
            q += 1;
            r = r.sub(&b);
        }
        let value = round_to_f64(q, r.is_zero(), k);
        if negative {
            -value
        } else {
            value
        }
    }
}

/// `x · 2^scale` as an integer (`x ≥ 0` a multiple of `2^-scale`, at most 1).
fn scaled(x: f64, scale: i32) -> u64 {
    let (m, e) = odd_decomposition(x);
    if m == 0 {
        0
    } else {
        m << (e + scale) as u32
    }
}

/// The exact values of the line `a → b`: `(closed, open, area)` as in [`super::line_values`], for
/// coordinates that are multiples of `2^-scale`, `scale ≤ MAX_SCALE`.
pub(super) fn values(
    a: Point,
    b: Point,
    left: u32,
    on: u32,
    n: u32,
    scale: i32,
) -> (FixedRatio, FixedRatio, FixedRatio) {
    debug_assert!((0..=MAX_SCALE).contains(&scale));
    let (ax, ay, bx, by) = (scaled(a.x, scale), scaled(a.y, scale), scaled(b.x, scale), scaled(b.y, scale));
    let one = 1u64 << scale;
    let (ux, uy) = (bx as i64 - ax as i64, by as i64 - ay as i64);
    let area = if ux == 0 || uy == 0 {
        // Vertical: left of an upward line is x < ax; horizontal: left of a rightward line is y > ay.
        let numerator = match (ux == 0, ux > 0 || uy > 0) {
            (true, true) => ax,
            (true, false) => one - ax,
            (false, true) => one - ay,
            (false, false) => ay,
        };
        FixedRatio { numerator: Fixed::from_u128(numerator as u128), denominator: Fixed::from_u128(one as u128) }
    } else {
        let (ux, uy) = (ux as i128, uy as i128);
        let (ax, ay, one) = (ax as i128, ay as i128, one as i128);
        let sigma = |cx: i128, cy: i128| ux * (cy - ay) - uy * (cx - ax);
        let positive_square = |s: i128| if s > 0 { Fixed::square(s) } else { Fixed::ZERO };
        let sum = positive_square(sigma(one, one))
            .sub(&positive_square(sigma(one, 0)))
            .sub(&positive_square(sigma(0, one)))
            .add(&positive_square(sigma(0, 0)));
        let denominator = Fixed::from_i128(-uy * ux).shl(2 * scale as u32 + 1);
        if denominator.is_negative() {
            FixedRatio { numerator: sum.neg(), denominator: denominator.neg() }
        } else {
            FixedRatio { numerator: sum, denominator }
        }
    };
    let denominator = area.denominator.mul_u64(n as u64);
    let n_area = area.numerator.mul_u64(n as u64);
    let closed = area.denominator.mul_u64((left + on) as u64).sub(&n_area);
    let open = n_area.sub(&area.denominator.mul_u64(left as u64));
    (FixedRatio { numerator: closed, denominator }, FixedRatio { numerator: open, denominator }, area)
}

/// Whether `first ≥ second` for two ratios with the same denominator (a line's two values).
pub(super) fn at_least_same_denominator(first: &FixedRatio, second: &FixedRatio) -> bool {
    debug_assert_eq!(first.denominator, second.denominator);
    first.numerator.cmp(&second.numerator) != Ordering::Less
}

#[cfg(test)]
mod tests {
    use super::super::Ratio;
    use super::*;
    use crate::sampling::rng::Rng;

    #[test]
    fn fixed_rounding_agrees_with_the_wide_rounding_at_midpoints_and_elsewhere() {
        // Numerators and denominators within the fast path's bounds (below 2^277 and 2^273), and
        // exact midpoints between doubles (an odd 54-bit integer over a power of two).
        let mut rng = Rng::new(0xf1_ed00);
        for case in 0..20_000 {
            let (numerator, denominator) = if case % 3 == 0 {
                let m = (rng.next_u64() >> 10) | 1;
                (
                    Fixed::from_u128(m as u128).shl((rng.next_u64() % 200) as u32),
                    Fixed::from_u128(1).shl((rng.next_u64() % 270) as u32),
                )
            } else {
                let n = Fixed::from_u128(rng.next_u64() as u128 | (rng.next_u64() as u128) << 64)
                    .shl((rng.next_u64() % 148) as u32);
                let d = Fixed::from_u128(rng.next_u64() as u128 | 1).shl((rng.next_u64() % 200) as u32);
                (n, d)
            };
            let fixed = FixedRatio { numerator, denominator };
            let wide = Ratio::<12> { numerator: numerator.to_wide(), denominator: denominator.to_wide() };
            assert_eq!(fixed.nearest_double().to_bits(), wide.nearest_double().to_bits(), "case {case}");
            let negative = FixedRatio { numerator: numerator.neg(), denominator };
            assert_eq!(negative.nearest_double(), -fixed.nearest_double());
        }
    }
}
