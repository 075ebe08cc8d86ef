//! [`Wide`]: sign-magnitude integers of `L` 64-bit limbs on the stack, with the operations the exact
//! values need. Its cost follows the numbers' size (it tracks the limbs in use), so the same type
//! serves numbers of a few limbs and of 140 (subnormal coordinates).

use std::cmp::Ordering;

/// A sign-magnitude integer of at most `L` 64-bit limbs, little-endian.
#[derive(Clone, Copy)]
pub(crate) struct Wide<const L: usize> {
    limbs: [u64; L],
    /// Limbs in use: `limbs[len..]` are zero, and `limbs[len − 1] ≠ 0` unless the value is zero.
    len: usize,
    negative: bool,
}

impl<const L: usize> Wide<L> {
    pub(crate) const ZERO: Wide<L> = Wide { limbs: [0; L], len: 0, negative: false };

    pub(crate) fn from_u128(v: u128) -> Wide<L> {
        let mut w = Wide::ZERO;
        w.limbs[0] = v as u64;
        w.limbs[1] = (v >> 64) as u64;
        w.trim_from(2);
        w
    }

    pub(crate) fn from_u64(v: u64) -> Wide<L> {
        Wide::from_u128(v as u128)
    }

    /// `m · 2^shift`.
    pub(crate) fn from_shifted(m: u64, shift: u32) -> Wide<L> {
        Wide::from_u64(m).shl(shift)
    }

    pub(crate) fn is_zero(&self) -> bool {
        self.len == 0
    }

    pub(crate) fn is_negative(&self) -> bool {
        self.negative && self.len > 0
    }

    pub(crate) fn is_positive(&self) -> bool {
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
    pub(crate) fn bits(&self) -> u32 {
        if self.len == 0 {
            0
        } else {
            64 * (self.len as u32 - 1) + (64 - self.limbs[self.len - 1].leading_zeros())
        }
    }

    pub(crate) fn neg(mut self) -> Wide<L> {
        if self.len > 0 {
            self.negative = !self.negative;
        }
        self
    }

    pub(crate) fn abs(mut self) -> Wide<L> {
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

    pub(crate) fn add(&self, other: &Wide<L>) -> Wide<L> {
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

    pub(crate) fn sub(&self, other: &Wide<L>) -> Wide<L> {
        self.add(&other.neg())
    }

    pub(crate) fn mul(&self, other: &Wide<L>) -> Wide<L> {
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

    pub(crate) fn mul_u64(&self, m: u64) -> Wide<L> {
        self.mul(&Wide::from_u64(m))
    }

    pub(crate) fn shl(&self, shift: u32) -> Wide<L> {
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
    pub(crate) fn shr_magnitude(&self, shift: u32) -> Wide<L> {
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
    pub(crate) fn low_u128(&self) -> u128 {
        self.limbs[0] as u128 | (self.limbs.get(1).copied().unwrap_or(0) as u128) << 64
    }

    pub(crate) fn cmp(&self, other: &Wide<L>) -> Ordering {
        match (self.is_negative(), other.is_negative()) {
            (false, true) => Ordering::Greater,
            (true, false) => Ordering::Less,
            (false, false) => self.cmp_magnitude(other),
            (true, true) => other.cmp_magnitude(self),
        }
    }

    pub(crate) fn widen<const M: usize>(&self) -> Wide<M> {
        assert!(self.len <= M);
        let mut out = Wide::<M>::ZERO;
        out.limbs[..self.len].copy_from_slice(&self.limbs[..self.len]);
        out.len = self.len;
        out.negative = self.negative;
        out
    }

    pub(crate) fn biguint(&self) -> num_bigint::BigUint {
        let mut words = Vec::with_capacity(2 * self.len);
        for &l in &self.limbs[..self.len] {
            words.push(l as u32);
            words.push((l >> 32) as u32);
        }
        num_bigint::BigUint::new(words)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sampling::rng::Rng;
    use num_bigint::{BigInt, Sign as BigSign};

    pub(crate) fn big<const L: usize>(w: &Wide<L>) -> BigInt {
        let sign = if w.is_negative() { BigSign::Minus } else { BigSign::Plus };
        BigInt::from_biguint(sign, w.biguint())
    }

    /// A random integer of at most `limbs` limbs, some of them zero, of either sign: the operands of the tests of
    /// this module and its siblings.
    pub(crate) fn random_wide<const L: usize>(rng: &mut Rng, limbs: usize) -> Wide<L> {
        let mut w = Wide::<L>::ZERO;
        for k in 0..limbs {
            w.limbs[k] = if rng.below(5) == 0 { 0 } else { rng.next_u64() >> rng.below(64) };
        }
        w.negative = rng.below(2) == 0;
        w.trim_from(limbs);
        w
    }

    #[test]
    fn wide_arithmetic_agrees_with_num_bigint() {
        let mut rng = Rng::new(0x1234_5678_9abc_def1);
        for _ in 0..20_000 {
            let (la, lb) = ((rng.next_u64() % 5) as usize, (rng.next_u64() % 5) as usize);
            let a = random_wide::<12>(&mut rng, la);
            let b = random_wide::<12>(&mut rng, lb);
            assert_eq!(big(&a.add(&b)), big(&a) + big(&b));
            assert_eq!(big(&a.sub(&b)), big(&a) - big(&b));
            assert_eq!(big(&a.mul(&b)), big(&a) * big(&b));
            let s = (rng.next_u64() % 200) as u32;
            assert_eq!(big(&a.shl(s)), big(&a) << s);
            let magnitude = BigInt::from_biguint(BigSign::Plus, a.biguint());
            assert_eq!(big(&a.abs().shr_magnitude(s)), magnitude >> s);
            assert_eq!(a.cmp(&b), big(&a).cmp(&big(&b)));
        }
    }
}
