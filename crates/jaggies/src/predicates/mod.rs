//! Exact geometric predicates: every combinatorial decision in Jaggies is made here.
//!
//! # Design note
//!
//! *What.* Sign-valued predicates on points with `f64` coordinates: `orient2d` (which side of a
//! directed line a point lies on), the lexicographic order of points, the angular order of points
//! around a centre, the order of dual lines at `x = ±∞`, and the sign of an affine form
//! `a·x + b·y − c`. Each returns a [`Sign`] (or an [`Ordering`]) that is **exact** for every finite
//! double, subnormal ones (`5e-324`) included.
//!
//! *How.* `orient2d` is staged, after Shewchuk ("Adaptive precision floating-point arithmetic and
//! fast robust geometric predicates", 1997):
//!
//! 1. **Filter.** The determinant is evaluated in floating point together with a forward error bound
//!    (Shewchuk's `ccwerrboundA`, plus an absolute term that covers the gradual underflow of the two
//!    products, which Shewchuk's relative bound does not). If the computed value is farther from zero
//!    than the bound, its sign is the exact sign. Almost every call on generic input ends here.
//! 2. **Representable.** Exactly collinear triples never pass the filter. When the four
//!    differences were exact (Knuth's two-difference error term is zero) and both products were
//!    (the operands' significant bits add up to at most 53, and nothing is subnormal), the sign is
//!    the comparison of the two products: grids and dyadic lattices end here. Measured: the
//!    4,096-point grid's angular sweep from 0.85 s to 0.33 s.
//! 3. **Exact.** Otherwise the determinant is expanded into six products of input coordinates,
//!    `ax·by − ax·cy + bx·cy − bx·ay + cx·ay − cx·by`, and summed *exactly* in a fixed-point
//!    two's-complement integer (`ExactSum`). Every finite double is `±m·2^e` with an integer
//!    `m < 2^53` and `e ≥ −1074`, so each product is an integer `< 2^106` times a power of two and
//!    the sum is exact integer arithmetic. No floating-point operation takes part, hence there is
//!    nothing to underflow or overflow: this is what keeps `1e-300` and `5e-324` exact, where the
//!    usual expansion arithmetic (whose error-free product needs the product's low half to be
//!    representable) silently loses bits.
//!
//! *Complexity.* The filter is a handful of flops. The exact stage touches
//! `(e_max − e_min + 170) / 64` limbs, a few for coordinates of similar magnitude and at most
//! `ExactSum::LIMBS` for the widest possible spread of exponents.
//!
//! *Invariants.* Callers never test the sign of a floating-point construction (an intersection point,
//! an area) to make a decision; they call a function of this module on input coordinates (or on exact
//! boundary points such as `2·px − 1`, which are representable).

pub(crate) mod internal;

use std::cmp::Ordering;

pub(crate) use internal::{
    biased_pencil_key, cmp_pencil_keys, cmp_pencil_keys_x8, lex_key, orient2d_exact, pencil_key, pencil_key_of_folded,
};

/// A point of the plane with `f64` coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point {
    /// The horizontal coordinate.
    pub x: f64,
    /// The vertical coordinate.
    pub y: f64,
}

impl Point {
    /// The point `(x, y)`.
    pub const fn new(x: f64, y: f64) -> Point {
        Point { x, y }
    }
}

/// The exact sign of a real number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Sign {
    /// Below zero.
    Negative,
    /// Exactly zero.
    Zero,
    /// Above zero.
    Positive,
}

impl Sign {
    #[inline]
    /// The sign of the negated number.
    pub fn reversed(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }

    /// `self` times `other`.
    #[inline]
    pub fn times(self, other: Sign) -> Sign {
        match (self, other) {
            (Sign::Zero, _) | (_, Sign::Zero) => Sign::Zero,
            (a, b) if a == b => Sign::Positive,
            _ => Sign::Negative,
        }
    }

    /// The ordering of `x` against zero, for use in comparators.
    #[inline]
    pub fn as_ordering(self) -> Ordering {
        match self {
            Sign::Negative => Ordering::Less,
            Sign::Zero => Ordering::Equal,
            Sign::Positive => Ordering::Greater,
        }
    }

    #[inline]
    /// The sign of `a − b` from the ordering of `a` and `b`.
    pub fn from_ordering(o: Ordering) -> Sign {
        match o {
            Ordering::Less => Sign::Negative,
            Ordering::Equal => Sign::Zero,
            Ordering::Greater => Sign::Positive,
        }
    }

    #[inline]
    fn of_filtered(v: f64) -> Sign {
        if v > 0.0 {
            Sign::Positive
        } else {
            Sign::Negative
        }
    }
}

/// Relative error bound of the floating-point determinant, from Shewchuk's `ccwerrboundA`:
/// `(3 + 16ε)ε` with `ε = 2^-53`.
const CCW_ERRBOUND_A: f64 = (3.0 + 16.0 * EPSILON) * EPSILON;
/// Half an ulp of 1: the unit roundoff of round-to-nearest doubles.
const EPSILON: f64 = f64::EPSILON / 2.0;
/// Absolute error that gradual underflow can add to the filter: each of the two products may lose up
/// to half the smallest subnormal (`2^-1075`); four smallest subnormals bound both with room to spare.
const UNDERFLOW_GUARD: f64 = 4.0 * f64::from_bits(1);

/// The orientation of the triangle `(a, b, c)`: `Positive` if `c` lies to the left of the directed
/// line `a → b` (the triple is counter-clockwise), `Negative` if to the right, `Zero` if collinear.
/// Exact for all finite inputs.
#[inline]
pub fn orient2d(a: Point, b: Point, c: Point) -> Sign {
    let acx = a.x - c.x;
    let bcx = b.x - c.x;
    let acy = a.y - c.y;
    let bcy = b.y - c.y;
    let det_left = acx * bcy;
    let det_right = acy * bcx;
    let det = det_left - det_right;
    let bound = CCW_ERRBOUND_A * (det_left.abs() + det_right.abs()) + UNDERFLOW_GUARD;
    // For huge inputs the filter overflows: a NaN or infinite determinant fails this comparison
    // (`NaN > x` and `∞ > ∞` are false) and falls through to the exact stage, which cannot overflow.
    if det.abs() > bound {
        return Sign::of_filtered(det);
    }
    // Both products are exactly zero because a factor is exactly zero (a subtraction of doubles is
    // zero only when the operands are equal): the points are exactly collinear. This catches the
    // axis-aligned triples of grids without the exact stage.
    if (acx == 0.0 || bcy == 0.0) && (acy == 0.0 || bcx == 0.0) {
        return Sign::Zero;
    }
    // Coordinates with few significant bits (grids, lattices on dyadic denominators: most of what
    // reaches this point): when the four differences and both products were computed without
    // rounding, the determinant's sign is the comparison of the two products. A quarter of the
    // exact stage's cost, and on grids most collinear triples end here.
    if difference_is_exact(a.x, c.x, acx)
        && difference_is_exact(b.x, c.x, bcx)
        && difference_is_exact(a.y, c.y, acy)
        && difference_is_exact(b.y, c.y, bcy)
        && product_is_exact(acx, bcy, det_left)
        && product_is_exact(acy, bcx, det_right)
    {
        return match det_left.partial_cmp(&det_right) {
            Some(Ordering::Greater) => Sign::Positive,
            Some(Ordering::Less) => Sign::Negative,
            _ => Sign::Zero,
        };
    }
    orient2d_exact(a, b, c)
}

/// Whether `difference`, the rounded `a − b`, is exact: Knuth's two-difference error term is
/// zero (exact for finite `a`, `b` whose difference does not overflow; points of the pixel's
/// scale cannot).
#[inline]
fn difference_is_exact(a: f64, b: f64, difference: f64) -> bool {
    let b_virtual = a - difference;
    let a_virtual = difference + b_virtual;
    (a - a_virtual) + (b_virtual - b) == 0.0
}

/// Whether `product`, the rounded `x·y`, is exact, decided from the operands' significant bits: two
/// normal doubles whose significands have `p` and `q` significant bits multiply exactly into
/// `p + q ≤ 53` bits unless the product leaves the normal range. Conservative: a subnormal operand
/// or product answers `false` (and the exact stage decides).
#[inline]
fn product_is_exact(x: f64, y: f64, product: f64) -> bool {
    if x == 0.0 || y == 0.0 {
        return true;
    }
    let significant_bits = |v: f64| {
        let bits = v.to_bits();
        let mantissa = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
        53 - mantissa.trailing_zeros()
    };
    x.is_normal()
        && y.is_normal()
        && product.abs() >= f64::MIN_POSITIVE
        && significant_bits(x) + significant_bits(y) <= 53
}

/// The exact sign of `Σ ± xᵢ·yᵢ` where each term is `(xᵢ, yᵢ, negated)`. At most 16 terms.
///
/// Used for `orient2d` and for the affine form `a·x + b·y − c` of the renderer's half-plane scene.
pub fn sign_of_sum_of_products(terms: &[(f64, f64, bool)]) -> Sign {
    assert!(terms.len() <= 16, "sign_of_sum_of_products takes at most 16 terms");
    let mut decoded = [(0u128, 0i32, false); 16];
    let mut count = 0;
    let mut e_min = i32::MAX;
    let mut e_max = i32::MIN;
    for &(x, y, negated) in terms {
        let (mx, ex, sx) = decompose(x);
        let (my, ey, sy) = decompose(y);
        if mx == 0 || my == 0 {
            continue;
        }
        let m = (mx as u128) * (my as u128);
        let e = ex + ey;
        e_min = e_min.min(e);
        e_max = e_max.max(e);
        decoded[count] = (m, e, sx ^ sy ^ negated);
        count += 1;
    }
    if count == 0 {
        return Sign::Zero;
    }
    let mut sum = ExactSum::new((e_max - e_min) as u32);
    for &(m, e, negative) in &decoded[..count] {
        sum.add(m, (e - e_min) as u32, negative);
    }
    sum.sign()
}

/// `x = (-1)^sign · m · 2^e` with an integer `m < 2^53`; `m = 0` for zero. Exact for finite `x`.
#[inline]
fn decompose(x: f64) -> (u64, i32, bool) {
    debug_assert!(x.is_finite(), "exact predicates take finite doubles");
    let bits = x.to_bits();
    let negative = bits >> 63 == 1;
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    if biased == 0 {
        // Subnormal (or zero): no implicit bit, fixed exponent.
        (fraction, -1074, negative)
    } else {
        (fraction | (1u64 << 52), biased - 1075, negative)
    }
}

/// A fixed-point two's-complement accumulator wide enough for any sum of products of two finite
/// doubles: products span exponents `−2148 ..= 1942` with 106-bit mantissas, so
/// `4090 + 106 + 5` bits (16 terms of carry) and a sign bit, with up to 63 bits of in-limb offset:
/// 68 limbs ([`ExactSum::LIMBS`]).
struct ExactSum {
    limbs: [u64; ExactSum::LIMBS],
    /// Limbs in use; the rest are sign extension.
    used: usize,
}

impl ExactSum {
    const LIMBS: usize = 68;

    fn new(max_shift: u32) -> ExactSum {
        // 106 bits of mantissa, 64 more from the in-limb bit offset, 16 terms of carry, sign bit.
        let bits = max_shift as usize + 106 + 64 + 5 + 1;
        let used = (bits / 64 + 1).min(ExactSum::LIMBS);
        ExactSum { limbs: [0; ExactSum::LIMBS], used }
    }

    /// Adds (or subtracts) `m · 2^shift`.
    fn add(&mut self, m: u128, shift: u32, negative: bool) {
        let index = (shift / 64) as usize;
        let bit = shift % 64;
        let lo = m as u64;
        let hi = (m >> 64) as u64;
        let words =
            if bit == 0 { [lo, hi, 0] } else { [lo << bit, (lo >> (64 - bit)) | (hi << bit), hi >> (64 - bit)] };
        let mut carry = false;
        for i in index..self.used {
            let w = if i - index < 3 { words[i - index] } else { 0 };
            if i - index >= 3 && !carry {
                break;
            }
            if negative {
                let (d1, b1) = self.limbs[i].overflowing_sub(w);
                let (d2, b2) = d1.overflowing_sub(carry as u64);
                self.limbs[i] = d2;
                carry = b1 || b2;
            } else {
                let (s1, c1) = self.limbs[i].overflowing_add(w);
                let (s2, c2) = s1.overflowing_add(carry as u64);
                self.limbs[i] = s2;
                carry = c1 || c2;
            }
        }
    }

    fn sign(&self) -> Sign {
        let top = self.limbs[self.used - 1];
        if top >> 63 == 1 {
            return Sign::Negative;
        }
        if self.limbs[..self.used].iter().any(|&l| l != 0) {
            Sign::Positive
        } else {
            Sign::Zero
        }
    }
}

/// Lexicographic order of points: by `x`, then by `y`. Exact (comparisons of doubles).
#[inline]
pub fn cmp_lex(a: Point, b: Point) -> Ordering {
    cmp_f64(a.x, b.x).then(cmp_f64(a.y, b.y))
}

/// Order of finite doubles (`-0.0 == 0.0`).
#[inline]
pub fn cmp_f64(a: f64, b: f64) -> Ordering {
    debug_assert!(a.is_finite() && b.is_finite());
    a.partial_cmp(&b).unwrap_or(Ordering::Equal)
}

/// Which half of the pencil of directions around `centre` the point `q` lies in, for the angular
/// order of lines through `centre`: `Positive` if `q` is lexicographically after `centre` (the
/// direction `q − centre` points into the half-open half-plane of angles `(−π/2, π/2]`), `Negative`
/// if before, `Zero` if `q == centre`.
#[inline]
pub fn pencil_half(centre: Point, q: Point) -> Sign {
    if is_after(centre, q) {
        Sign::Positive
    } else if q.x == centre.x && q.y == centre.y {
        Sign::Zero
    } else {
        Sign::Negative
    }
}

/// Whether `q` is lexicographically after `centre`, evaluated without branches (`|` and `&` on
/// booleans), for loops where the answer is unpredictable. (Comparing the bit patterns as integers
/// would also be exact for non-negative doubles, and was measured 1.5 times slower in the sweep: the
/// values then cross between float and integer registers.)
#[inline]
pub fn is_after(centre: Point, q: Point) -> bool {
    (q.x > centre.x) | ((q.x == centre.x) & (q.y > centre.y))
}

/// The order of the *lines* `centre–q1` and `centre–q2` by direction, both directions folded into
/// `(−π/2, π/2]` (equivalently: by slope, vertical last). `half1`, `half2` are
/// [`pencil_half`]`(centre, q)`, passed in because callers compute them once per point.
/// `Equal` means the three points are collinear.
#[inline]
pub fn cmp_pencil_direction(centre: Point, q1: Point, half1: Sign, q2: Point, half2: Sign) -> Ordering {
    // Folding multiplies a direction by −1 when it points into the other half; the cross product
    // of the folded vectors is then `half1 · half2 · orient2d(centre, q1, q2)`, positive when q2's
    // line comes after q1's counter-clockwise.
    let s = orient2d(centre, q1, q2).times(half1).times(half2);
    s.reversed().as_ordering()
}

/// The order of the directions of two directed lines `a1 → b1` and `a2 → b2`, each folded into
/// `(−π/2, π/2]` (`b` lexicographically after `a`): `Less` when the first turns counter-clockwise into
/// the second, `Equal` when they are parallel. Exact: the sign of `cross(b1 − a1, b2 − a2)`, expanded
/// into eight products of input coordinates.
pub fn cmp_folded_directions(a1: Point, b1: Point, a2: Point, b2: Point) -> Ordering {
    debug_assert!(cmp_lex(a1, b1) == Ordering::Less && cmp_lex(a2, b2) == Ordering::Less, "folded directions");
    // cross(u, v) = ux·vy − uy·vx with u = b1 − a1, v = b2 − a2.
    let s = sign_of_sum_of_products(&[
        (b1.x, b2.y, false),
        (b1.x, a2.y, true),
        (a1.x, b2.y, true),
        (a1.x, a2.y, false),
        (b1.y, b2.x, true),
        (b1.y, a2.x, false),
        (a1.y, b2.x, false),
        (a1.y, a2.x, true),
    ]);
    // Both directions lie in one half-open half-turn, so a positive cross product means the second
    // is counter-clockwise of the first, that is, later.
    s.reversed().as_ordering()
}

/// The order of the dual lines `p*` and `q*` (`p* : y = px·x − py`) at `x = +∞`, from bottom to top:
/// by slope `px`, then by intercept `−py`.
#[inline]
pub fn cmp_dual_at_plus_infinity(p: Point, q: Point) -> Ordering {
    cmp_f64(p.x, q.x).then(cmp_f64(q.y, p.y))
}

/// The order of the dual lines `p*` and `q*` at `x = −∞`, from bottom to top: larger slope is lower,
/// and for equal slopes larger intercept `−py` is higher.
#[inline]
pub fn cmp_dual_at_minus_infinity(p: Point, q: Point) -> Ordering {
    cmp_f64(q.x, p.x).then(cmp_f64(q.y, p.y))
}

/// The side of the dual vertex `p* ∩ q*` relative to the dual line `r*`: `Positive` if `r*` passes
/// strictly above the vertex, which happens exactly when `r` lies strictly below the primal line
/// through `p` and `q` (the order-preserving property of the duality). Requires `p.x ≠ q.x`.
#[inline]
pub fn dual_line_above_vertex(r: Point, p: Point, q: Point) -> Sign {
    debug_assert!(p.x != q.x, "parallel dual lines have no vertex");
    // With p left of q, `orient2d(p, q, r) < 0` means r is below the line pq.
    let (left, right) = if p.x < q.x { (p, q) } else { (q, p) };
    orient2d(left, right, r).reversed()
}

/// Along the dual line `l*`, the order from left to right of its crossings with `a*` and `b*`:
/// the order of the slopes of the primal lines `l–a` and `l–b` (the crossing `l* ∩ a*` lies at
/// `x = slope(l, a)`). `a` and `b` need not be samples: any exact point with `a.x ≠ l.x` names the
/// point of `l*` that is the dual of the line `l–a`. Requires `a.x ≠ l.x` and `b.x ≠ l.x`.
#[inline(always)]
pub fn cmp_dual_crossings_along(l: Point, a: Point, b: Point) -> Ordering {
    debug_assert!(a.x != l.x && b.x != l.x, "a parallel dual line has no crossing");
    // slope(l, a) − slope(l, b) = −orient2d(l, a, b) / ((a.x − l.x)(b.x − l.x)).
    let towards_a = Sign::from_ordering(cmp_f64(a.x, l.x));
    let towards_b = Sign::from_ordering(cmp_f64(b.x, l.x));
    orient2d_inlined_filter(l, a, b).reversed().times(towards_a).times(towards_b).as_ordering()
}

/// [`orient2d`] with its first, floating-point stage inlined into the caller, for the topological
/// sweep's inner loops: the same filter, then the whole predicate when it cannot decide.
#[inline(always)]
fn orient2d_inlined_filter(a: Point, b: Point, c: Point) -> Sign {
    let det_left = (a.x - c.x) * (b.y - c.y);
    let det_right = (a.y - c.y) * (b.x - c.x);
    let det = det_left - det_right;
    let bound = CCW_ERRBOUND_A * (det_left.abs() + det_right.abs()) + UNDERFLOW_GUARD;
    if det.abs() > bound {
        Sign::of_filtered(det)
    } else {
        orient2d(a, b, c)
    }
}

/// The exact sign of `a·x + b·y − c`.
#[inline]
pub fn affine_sign(a: f64, b: f64, c: f64, x: f64, y: f64) -> Sign {
    let v = a * x + b * y - c;
    // The filter: the three terms each carry at most one rounding, the two additions one each.
    let magnitude = (a * x).abs() + (b * y).abs() + c.abs();
    let bound = 4.0 * f64::EPSILON * magnitude + UNDERFLOW_GUARD;
    if v.abs() > bound {
        return Sign::of_filtered(v);
    }
    sign_of_sum_of_products(&[(a, x, false), (b, y, false), (c, 1.0, true)])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn named_case_counter_clockwise_clockwise_collinear() {
        assert_eq!(orient2d(p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)), Sign::Positive);
        assert_eq!(orient2d(p(0.0, 0.0), p(0.0, 1.0), p(1.0, 0.0)), Sign::Negative);
        assert_eq!(orient2d(p(0.0, 0.0), p(0.5, 0.5), p(1.0, 1.0)), Sign::Zero);
    }

    #[test]
    fn named_case_subnormal_collinear_and_not() {
        let tiny = f64::from_bits(1); // 5e-324
        assert_eq!(orient2d(p(0.0, 0.0), p(tiny, tiny), p(2.0 * tiny, 2.0 * tiny)), Sign::Zero);
        // det = tiny·(2·tiny) − tiny·tiny > 0 but every product underflows to zero.
        assert_eq!(orient2d(p(0.0, 0.0), p(tiny, tiny), p(tiny, 2.0 * tiny)), Sign::Positive);
        assert_eq!(orient2d(p(0.0, 0.0), p(tiny, 2.0 * tiny), p(tiny, tiny)), Sign::Negative);
        assert_eq!(orient2d(p(1e-300, 1e-300), p(2e-300, 3e-300), p(1.0, 1.0)), Sign::Negative);
    }

    #[test]
    fn named_case_mixed_magnitudes() {
        // Points at 1e-300 and at 1: the exact stage spans ~2000 bits of exponent.
        let a = p(1e-300, 0.0);
        let b = p(1.0, 1.0);
        let on = p(0.5 + 0.5e-300, 0.5);
        let s = orient2d(a, b, on);
        assert_eq!(s, orient2d_exact(a, b, on));
    }

    #[test]
    fn sum_of_products_extremes() {
        let big = f64::MAX;
        let tiny = f64::from_bits(1);
        assert_eq!(sign_of_sum_of_products(&[(big, big, false), (tiny, tiny, true)]), Sign::Positive);
        assert_eq!(sign_of_sum_of_products(&[(big, big, true), (tiny, tiny, false)]), Sign::Negative);
        assert_eq!(sign_of_sum_of_products(&[(big, 2.0, false), (big, 2.0, true)]), Sign::Zero);
        assert_eq!(
            sign_of_sum_of_products(&[(big, big, false), (big, big, true), (tiny, tiny, false)]),
            Sign::Positive
        );
        assert_eq!(sign_of_sum_of_products(&[]), Sign::Zero);
    }

    #[test]
    fn lex_key_orders_pixel_points_like_cmp_lex() {
        let values = [0.0, f64::from_bits(1), 1e-300, 0.25, 0.5, 0.5f64.next_up(), 0.75, 1.0];
        for &ax in &values {
            for &ay in &values {
                for &bx in &values {
                    for &by in &values {
                        let (a, b) = (p(ax, ay), p(bx, by));
                        assert_eq!(lex_key(a).cmp(&lex_key(b)), cmp_lex(a, b), "{a:?} {b:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn affine_sign_on_the_line() {
        assert_eq!(affine_sign(1.0, 1.0, 1.0, 0.5, 0.5), Sign::Zero);
        assert_eq!(
            affine_sign(0.1, 0.2, 0.3, 1.0, 1.0),
            sign_of_sum_of_products(&[(0.1, 1.0, false), (0.2, 1.0, false), (0.3, 1.0, true)])
        );
    }
}
