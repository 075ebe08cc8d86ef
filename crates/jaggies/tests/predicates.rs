//! The exact predicates against exact rational arithmetic, on generated near-degenerate triples:
//! collinear points nudged by a few ulps, lattice points, and coordinates scaled down to `1e-300`
//! and into the subnormals (`5e-324`), where products underflow and a floating-point filter alone
//! would be wrong.

mod common;

use common::*;
use jaggies::internals::*;
use jaggies::predicates::*;
use num_traits::Signed;
use std::cmp::Ordering;

fn nudge(x: f64, ulps: i64) -> f64 {
    let mut v = x;
    for _ in 0..ulps.abs() {
        v = if ulps > 0 { v.next_up() } else { v.next_down() };
    }
    v
}

fn exact_sign(a: Point, b: Point, c: Point) -> Sign {
    let (a, b, c) = (qp(a), qp(b), qp(c));
    Sign::from_ordering(orient_exact((&a.0, &a.1), (&b.0, &b.1), (&c.0, &c.1)))
}

/// A triple that is collinear or within a few ulps of it, at a random scale.
fn near_degenerate_triple(rng: &mut Rng) -> [Point; 3] {
    let scale = match rng.below(4) {
        0 => 1.0,
        1 => 1e-300,
        2 => f64::from_bits(1 + rng.below(1 << 20)), // subnormal
        _ => 2f64.powi(-(rng.below(1074) as i32)),
    };
    let point = |rng: &mut Rng| -> Point {
        if rng.chance(0.3) {
            let d = 1 + rng.below(12);
            Point::new(rng.below(d + 1) as f64 / d as f64, rng.below(d + 1) as f64 / d as f64)
        } else {
            Point::new(rng.unit(), rng.unit())
        }
    };
    let a = point(rng);
    let b = point(rng);
    let t = match rng.below(3) {
        0 => rng.unit(),
        1 => rng.below(5) as f64 / 4.0,
        _ => 1.0 + rng.unit(),
    };
    let mut c = Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
    if rng.chance(0.6) {
        c.x = nudge(c.x, rng.below(7) as i64 - 3);
        c.y = nudge(c.y, rng.below(7) as i64 - 3);
    }
    let mut triple = [a, b, c].map(|p| Point::new(p.x * scale, p.y * scale));
    // Mix magnitudes: sometimes one point stays at full scale.
    if rng.chance(0.2) {
        let k = rng.below(3) as usize;
        triple[k] = point(rng);
    }
    // Shuffle so that the nudged point is not always last.
    let k = rng.below(3) as usize;
    triple.swap(k, 2);
    triple
}

#[test]
fn orient2d_matches_rational_arithmetic_on_near_degenerate_triples() {
    let mut rng = Rng::new(0x0121_7e47);
    let (mut zero, mut nonzero_after_filter) = (0, 0);
    for case in 0..200_000 {
        let [a, b, c] = near_degenerate_triple(&mut rng);
        let expected = exact_sign(a, b, c);
        let got = orient2d(a, b, c);
        assert_eq!(got, expected, "case {case}: orient2d({a:?}, {b:?}, {c:?})");
        assert_eq!(orient2d_exact(a, b, c), expected, "case {case}: exact stage");
        // Antisymmetry and cyclic symmetry, decided independently each time.
        assert_eq!(orient2d(b, a, c), expected.reversed(), "case {case}: swap");
        assert_eq!(orient2d(b, c, a), expected, "case {case}: rotate");
        if expected == Sign::Zero {
            zero += 1;
        } else {
            // Count the non-zero cases whose float evaluation is wrong or zero: the ones that need
            // the exact stage to be right.
            let det = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            if det == 0.0 || (det > 0.0) != (expected == Sign::Positive) {
                nonzero_after_filter += 1;
            }
        }
    }
    // The generator must actually exercise both the exactly degenerate and the hard non-degenerate
    // cases, or this test proves little.
    assert!(zero > 10_000, "only {zero} collinear triples");
    assert!(nonzero_after_filter > 1_000, "only {nonzero_after_filter} triples where naive floats fail");
}

#[test]
fn named_case_products_underflow() {
    // (0,0), (t, t), (t, 2t) with t = 5e-324: det = t² > 0, every float product is 0.
    let t = f64::from_bits(1);
    let (a, b, c) = (Point::new(0.0, 0.0), Point::new(t, t), Point::new(t, 2.0 * t));
    assert_eq!(exact_sign(a, b, c), Sign::Positive);
    assert_eq!(orient2d(a, b, c), Sign::Positive);
    // 1e-300 scale: det ~ 1e-600 underflows.
    let s = 1e-300;
    let (a, b, c) = (Point::new(0.1 * s, 0.2 * s), Point::new(0.3 * s, 0.7 * s), Point::new(0.5 * s, 1.2 * s));
    assert_eq!(orient2d(a, b, c), exact_sign(a, b, c));
}

#[test]
fn named_case_underflow_flips_the_float_sign() {
    // Constructed (not found by chance): `a.x − c.x` rounds, and the two products straddle
    // 1.5·2^-1074 within 2^-1179, so the float determinant is +5e-324 while the exact one is
    // negative. Shewchuk's relative bound alone would accept the float sign; the filter's absolute
    // underflow term sends this case to the exact stage.
    let a = Point::new(4.4455174736730474e-162, 8.891034997940306e-162);
    let b = Point::new(8.335345310569045e-163, 1.6670690716002235e-162);
    let c = Point::new(1.2338789709326767e-178, 0.0);
    let float_det = (a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x);
    assert!(float_det > 0.0, "the construction must fool plain floats");
    assert_eq!(exact_sign(a, b, c), Sign::Negative);
    assert_eq!(orient2d(a, b, c), Sign::Negative);
}

/// The exact order of the lines `centre–q1` and `centre–q2` by folded direction, in rationals (angle
/// of the lexicographically positive direction, compared by cross product).
fn exact_pencil_order(centre: Point, q1: Point, q2: Point) -> Ordering {
    let fold = |q: Point| {
        let (cx, cy) = qp(centre);
        let (x, y) = qp(q);
        let (dx, dy) = (&x - &cx, &y - &cy);
        let positive =
            dx > num_traits::Zero::zero() || (dx == num_traits::Zero::zero() && dy > num_traits::Zero::zero());
        if positive {
            (dx, dy)
        } else {
            (-dx, -dy)
        }
    };
    let (v1, v2) = (fold(q1), fold(q2));
    let cross = &v1.0 * &v2.1 - &v1.1 * &v2.0;
    cross.cmp(&num_traits::Zero::zero()).reverse()
}

#[test]
fn pencil_order_matches_rational_slopes() {
    // cmp_pencil_direction against the exact order of folded directions computed in rationals.
    let mut rng = Rng::new(0x0121_7e48);
    for case in 0..50_000 {
        let [centre, q1, q2] = near_degenerate_triple(&mut rng);
        if q1 == centre || q2 == centre {
            continue;
        }
        let got = cmp_pencil_direction(centre, q1, pencil_half(centre, q1), q2, pencil_half(centre, q2));
        assert_eq!(got, exact_pencil_order(centre, q1, q2), "case {case}: {centre:?} {q1:?} {q2:?}");
    }
}

#[test]
fn pencil_keys_decide_only_what_they_decide_right() {
    // Whenever two keys claim an order (two units apart), it is the exact one; the eight-lane form
    // claims exactly what the scalar one does. Near-degenerate triples of the pixel, triples whose
    // keys are one unit apart in the wrong order (a margin of one unit would fail on them), and
    // random ones.
    let mut rng = Rng::new(0x0121_7e49);
    let (mut decided, mut undecided, mut one_apart_wrong) = (0, 0, 0);
    let mut triples = Vec::new();
    while triples.len() < 60_000 {
        let triple = match triples.len() % 3 {
            0 => near_degenerate_triple(&mut rng),
            1 => keys_one_unit_apart_in_the_wrong_order(&mut rng),
            _ => [(); 3].map(|_| Point::new(rng.unit(), rng.unit())),
        };
        let in_pixel = triple.iter().all(|p| (0.0..=1.0).contains(&p.x) && (0.0..=1.0).contains(&p.y));
        if in_pixel && triple[1] != triple[0] && triple[2] != triple[0] {
            triples.push(triple);
        }
    }
    for (case, chunk) in triples.chunks(8).enumerate() {
        let [centre, q1, _] = chunk[0];
        let other = pencil_key(centre, q1, pencil_half(centre, q1));
        let mut keys = [0i32; 8];
        for (t, &[c, a, b]) in chunk.iter().enumerate() {
            let (ka, kb) = (pencil_key(c, a, pencil_half(c, a)), pencil_key(c, b, pencil_half(c, b)));
            match cmp_pencil_keys(ka, kb) {
                Some(order) => {
                    assert_eq!(order, exact_pencil_order(c, a, b), "case {case}.{t}: {c:?} {a:?} {b:?}");
                    decided += 1;
                }
                None => undecided += 1,
            }
            if ka.abs_diff(kb) == 1 && ka.cmp(&kb) != exact_pencil_order(c, a, b) {
                one_apart_wrong += 1;
            }
            keys[t] = biased_pencil_key(kb);
            // Keys from other centres too: the eight-lane form is checked on the keys alone.
            if t % 2 == 1 {
                keys[t] = biased_pencil_key(other.wrapping_add(t as u32 % 3).min(u32::MAX - 1));
            }
        }
        let (earlier, later) = cmp_pencil_keys_x8(biased_pencil_key(other), wide::i32x8::new(keys));
        for (t, &biased) in keys.iter().enumerate().take(chunk.len()) {
            let expected = cmp_pencil_keys(other, (biased as u32) ^ 0x8000_0000);
            assert_eq!(earlier.as_array()[t] == -1, expected == Some(Ordering::Less), "case {case}.{t}");
            assert_eq!(later.as_array()[t] == -1, expected == Some(Ordering::Greater), "case {case}.{t}");
        }
    }
    // The generated cases reach both outcomes, and the cases that need the margin.
    let counts = (decided, undecided, one_apart_wrong);
    assert!(decided > 10_000 && undecided > 10_000 && one_apart_wrong > 10_000, "{counts:?}");
}

#[test]
fn dual_predicates_match_rational_dual_geometry() {
    // The dual line r*: y = rx·x − ry against the vertex p* ∩ q*, computed in rationals in the dual
    // plane itself (not via the primal orientation the library uses).
    let mut rng = Rng::new(0x0121_7e49);
    for case in 0..50_000 {
        let [p, q, r] = near_degenerate_triple(&mut rng);
        if p.x == q.x {
            continue;
        }
        let (px, py) = qp(p);
        let (qx, qy) = qp(q);
        let (rx, ry) = qp(r);
        // p*: y = px x − py ; q*: y = qx x − qy  =>  x = (py − qy)/(px − qx)
        let x = (&py - &qy) / (&px - &qx);
        let y = &px * &x - &py;
        let r_at_x = &rx * &x - &ry;
        let expected = Sign::from_ordering(r_at_x.cmp(&y));
        assert_eq!(dual_line_above_vertex(r, p, q), expected, "case {case}: {p:?} {q:?} {r:?}");
    }
    // Order at ±∞ against the dual lines evaluated far out, exactly.
    for case in 0..20_000 {
        let [p, q, _] = near_degenerate_triple(&mut rng);
        if p == q {
            continue;
        }
        let (px, py) = qp(p);
        let (qx, qy) = qp(q);
        let far = if px == qx { qi(1, 1) } else { (&py - &qy).abs() / (&px - &qx).abs() + qi(1, 1) };
        let at = |x: &Q, ax: &Q, ay: &Q| ax * x - ay;
        let plus = Sign::from_ordering(at(&far, &px, &py).cmp(&at(&far, &qx, &qy)));
        let minus_x = -far.clone();
        let minus = Sign::from_ordering(at(&minus_x, &px, &py).cmp(&at(&minus_x, &qx, &qy)));
        assert_eq!(Sign::from_ordering(cmp_dual_at_plus_infinity(p, q)), plus, "case {case} +inf");
        assert_eq!(Sign::from_ordering(cmp_dual_at_minus_infinity(p, q)), minus, "case {case} -inf");
    }
}

#[test]
fn affine_sign_matches_rationals() {
    let mut rng = Rng::new(0x0121_7e4a);
    for case in 0..50_000 {
        let [p, p2, r] = near_degenerate_triple(&mut rng);
        // The line through p and p2 as a·x + b·y = c, evaluated at r; c nudged to make near-ties.
        let (a, b) = (p2.y - p.y, p.x - p2.x);
        let c = nudge(a * p.x + b * p.y, rng.below(5) as i64 - 2);
        let expected = (q(a) * q(r.x) + q(b) * q(r.y) - q(c)).cmp(&num_traits::Zero::zero());
        assert_eq!(affine_sign(a, b, c, r.x, r.y), Sign::from_ordering(expected), "case {case}");
    }
    let _ = Ordering::Equal;
}

/// The stage for coordinates with few significant bits (exact differences and products, then a
/// comparison) at its boundary: differences of 26 and 27 significant bits, whose products need 52,
/// 53 (exact, decided by the comparison) and 54 bits (rounded: the exact stage decides), on triples
/// one unit in the last place from collinear, against rational arithmetic.
#[test]
fn named_case_products_at_the_53_bit_boundary() {
    let mut rng = Rng::new(53);
    let mut collinear = 0;
    for case in 0..50_000 {
        let bits = [26, 27][rng.below(2) as usize];
        let grid = |rng: &mut Rng| (rng.below(1 << bits) | 1) as f64 / (1u64 << bits) as f64 / 2.0;
        let (a, b) = (Point::new(grid(&mut rng), grid(&mut rng)), Point::new(grid(&mut rng), grid(&mut rng)));
        // c on the line through a and b when the arithmetic is exact, else off it by rounding.
        let t = rng.below(4) as f64 / 4.0;
        let mut c = Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
        if rng.chance(0.5) {
            c.y = nudge(c.y, rng.below(3) as i64 - 1);
        }
        let expected = exact_sign(a, b, c);
        collinear += (expected == Sign::Zero) as u32;
        assert_eq!(orient2d(a, b, c), expected, "case {case}: orient2d({a:?}, {b:?}, {c:?})");
        assert_eq!(orient2d(c, a, b), expected, "case {case}: rotated");
    }
    assert!(collinear > 5_000, "only {collinear} collinear triples");
    // Determinants of one unit in the 54th bit: 27-bit p, r and q, s from Bézout with
    // p·q − r·s = 1, so the two 54-bit products round to the same double and only exact
    // arithmetic sees which is larger.
    let mut tight = 0;
    while tight < 2_000 {
        let (p, r) = ((1 << 26) | rng.below(1 << 26) as i64, (1 << 26) | rng.below(1 << 26) as i64);
        let Some((q, s)) = bezout(p, r) else { continue };
        let scale = |v: i64| v as f64 / (1u64 << 28) as f64;
        let (c, a, b) = (Point::new(0.0, 0.0), Point::new(scale(p), scale(r)), Point::new(scale(s), scale(q)));
        // With the origin last, the determinant's two products are exactly p·q and r·s.
        assert_eq!(exact_sign(a, b, c), Sign::Positive);
        assert_eq!(orient2d(a, b, c), Sign::Positive, "orient2d({a:?}, {b:?}, {c:?})");
        assert_eq!(orient2d(b, a, c), Sign::Negative, "orient2d({b:?}, {a:?}, {c:?})");
        tight += 1;
    }
}

/// `(q, s)` with `p·q − r·s = 1` and `0 < q < r`, `0 < s < p`, when `p` and `r` are coprime.
fn bezout(p: i64, r: i64) -> Option<(i64, i64)> {
    // Extended Euclid: x·p + y·r = gcd.
    let (mut old_r, mut rr) = (p, r);
    let (mut old_x, mut x) = (1i64, 0i64);
    while rr != 0 {
        let k = old_r / rr;
        (old_r, rr) = (rr, old_r - k * rr);
        (old_x, x) = (x, old_x - k * x);
    }
    if old_r != 1 {
        return None;
    }
    // p·q ≡ 1 (mod r): q = old_x mod r, then s = (p·q − 1)/r.
    let q = old_x.rem_euclid(r);
    let s = (p * q - 1) / r;
    (q > 0 && s > 0).then_some((q, s))
}
