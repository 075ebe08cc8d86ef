//! Low-discrepancy sequences and lattices: Hammersley, Halton, Sobol', Fibonacci, R2.

use super::below_one;
use super::rng::{hash, Rng};
use crate::predicates::Point;

const TWO_TO_MINUS_32: f64 = 1.0 / 4294967296.0;

/// The van der Corput radical inverse in base 2 of a 32-bit index, exactly.
#[inline]
pub fn radical_inverse_2(i: u32) -> f64 {
    i.reverse_bits() as f64 * TWO_TO_MINUS_32
}

/// The radical inverse of `i` in `base`, as the quotient of two integers (correctly rounded).
pub fn radical_inverse(mut i: u64, base: u64) -> f64 {
    let (mut reversed, mut scale) = (0u64, 1u64);
    while i > 0 {
        reversed = reversed * base + i % base;
        scale *= base;
        i /= base;
    }
    reversed as f64 / scale as f64
}

/// `(i/n, φ₂(i))` for `i = 0..n`.
pub fn hammersley(n: usize) -> Vec<Point> {
    (0..n).map(|i| Point::new(i as f64 / n as f64, radical_inverse_2(i as u32))).collect()
}

/// Random digit scrambling of a radical inverse: digit `k` of `i` in `base` goes through its own
/// random permutation `perms[k]` of the digits, for all `perms.len()` digits (leading zeros
/// included, so the scrambled value is not a finite-digit number of `i`'s length).
fn scrambled_radical_inverse(mut i: u64, base: u64, perms: &[Vec<u8>]) -> f64 {
    let mut numerator = 0u64;
    let mut denominator = 1u64;
    for perm in perms {
        numerator = numerator * base + perm[(i % base) as usize] as u64;
        denominator *= base;
        i /= base;
    }
    below_one(numerator as f64 / denominator as f64)
}

/// `(φ₂(i), φ₃(i))` for `i = 1..=n`, the textbook Halton sequence (starting at `(1/2, 1/3)`);
/// with a seed, each digit position of each base has its own random permutation of the digits.
pub fn halton(n: usize, scramble: Option<u64>) -> Vec<Point> {
    match scramble {
        None => (1..=n as u64).map(|i| Point::new(radical_inverse(i, 2), radical_inverse(i, 3))).collect(),
        Some(seed) => {
            let mut rng = Rng::new(seed);
            // 2^63 and 3^39 fit in u64 and resolve doubles fully.
            let perms = |base: u64, digits: usize, rng: &mut Rng| -> Vec<Vec<u8>> {
                (0..digits).map(|_| rng.permutation(base as usize).into_iter().map(|d| d as u8).collect()).collect()
            };
            let p2 = perms(2, 63, &mut rng);
            let p3 = perms(3, 39, &mut rng);
            (1..=n as u64)
                .map(|i| Point::new(scrambled_radical_inverse(i, 2, &p2), scrambled_radical_inverse(i, 3, &p3)))
                .collect()
        }
    }
}

/// The second dimension of the Sobol' sequence for index `i` (generator matrix the Pascal matrix
/// mod 2: direction numbers `v₁ = 2^31`, `v_{k+1} = v_k ⊕ (v_k ≫ 1)`), as a 32-bit fraction.
#[inline]
fn sobol_second(mut i: u32) -> u32 {
    let (mut v, mut y) = (1u32 << 31, 0u32);
    while i != 0 {
        if i & 1 != 0 {
            y ^= v;
        }
        i >>= 1;
        v ^= v >> 1;
    }
    y
}

/// Burley's nested uniform scramble (an Owen scramble) of a 32-bit fraction: a hash whose output
/// bit `k` depends only on input bits `≥ k` of the fraction, applied to the reversed bits.
#[inline]
pub fn owen_scramble(x: u32, seed: u32) -> u32 {
    let mut v = x.reverse_bits();
    v = v.wrapping_add(seed);
    v ^= v.wrapping_mul(0x6c50_b47c);
    v ^= v.wrapping_mul(0xb82f_1e52);
    v ^= v.wrapping_mul(0xc7af_e638);
    v ^= v.wrapping_mul(0x8d22_f6e6);
    v.reverse_bits()
}

/// The 2D Sobol' (0,2)-sequence. Unscrambled: in Gray-code order, as published (`(0,0)`,
/// `(1/2,1/2)`, `(3/4,1/4)`, `(1/4,3/4)`, …). Scrambled: the index is Owen-scrambled (a random
/// aligned block of the sequence, shuffled) and both coordinates are Owen-scrambled; each aligned
/// block of `2^m` points stays a (0,m,2)-net.
pub fn sobol(n: usize, scramble: Option<u64>) -> Vec<Point> {
    assert!(n <= 1 << 32, "at most 2^32 Sobol' points");
    let point = |x: u32, y: u32| Point::new(x as f64 * TWO_TO_MINUS_32, y as f64 * TWO_TO_MINUS_32);
    match scramble {
        None => (0..n as u64)
            .map(|i| {
                let g = (i ^ (i >> 1)) as u32;
                point(g.reverse_bits(), sobol_second(g))
            })
            .collect(),
        Some(seed) => {
            let s = |k: u64| hash(seed, &[k]) as u32;
            let (index_seed, x_seed, y_seed) = (s(0), s(1), s(2));
            (0..n as u64)
                .map(|i| {
                    let j = owen_scramble(i as u32, index_seed);
                    point(owen_scramble(j.reverse_bits(), x_seed), owen_scramble(sobol_second(j), y_seed))
                })
                .collect()
        }
    }
}

/// The Fibonacci lattice: for `n = F_k` a Fibonacci number, the rank-1 lattice
/// `(i/n, {i·F_{k−1}/n})` (computed exactly in integers); otherwise its golden-ratio form
/// `(i/n, {i/φ})`.
pub fn fibonacci(n: usize) -> Vec<Point> {
    let (mut a, mut b) = (1usize, 1usize); // consecutive Fibonacci numbers, b ≥ a
    while b < n {
        (a, b) = (b, a + b);
    }
    if b == n && n >= 2 {
        (0..n).map(|i| Point::new(i as f64 / n as f64, ((i * a) % n) as f64 / n as f64)).collect()
    } else {
        let inverse_golden = 0.618_033_988_749_894_9;
        (0..n).map(|i| Point::new(i as f64 / n as f64, below_one((i as f64 * inverse_golden).fract()))).collect()
    }
}

/// Roberts' R2 sequence: `{1/2 + i·(1/g, 1/g²)}` for `i = 1..=n`, with `g` the plastic number
/// (the real root of `x³ = x + 1`).
pub fn r2(n: usize) -> Vec<Point> {
    let g = 1.324_717_957_244_746;
    let (a1, a2) = (1.0 / g, 1.0 / (g * g));
    (1..=n)
        .map(|i| {
            let t = i as f64;
            Point::new(below_one((0.5 + a1 * t).fract()), below_one((0.5 + a2 * t).fract()))
        })
        .collect()
}
