//! Shared test support: the public vectors, exact rational arithmetic (an independent oracle for the
//! library's floating-point filters and constructions), and a small deterministic generator of
//! degenerate sample sets.
#![allow(dead_code)]

use jaggies::discrepancy::Discrepancy;
use jaggies::{Point, SampleSet};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};
use std::cmp::Ordering;

pub type Q = BigRational;

pub fn q(x: f64) -> Q {
    Q::from_float(x).expect("finite")
}

pub fn qi(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

/// Exact orientation in rationals: sign of (b − a) × (c − a).
pub fn orient_exact(a: (&Q, &Q), b: (&Q, &Q), c: (&Q, &Q)) -> Ordering {
    let det = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    det.cmp(&Q::zero())
}

pub fn qp(p: Point) -> (Q, Q) {
    (q(p.x), q(p.y))
}

/// Exact area of the closed part of the unit square left of the directed line a → b.
pub fn area_left_exact(a: Point, b: Point) -> Q {
    let (ax, ay) = qp(a);
    let (bx, by) = qp(b);
    let corners = [(qi(0, 1), qi(0, 1)), (qi(1, 1), qi(0, 1)), (qi(1, 1), qi(1, 1)), (qi(0, 1), qi(1, 1))];
    let side: Vec<Ordering> = corners.iter().map(|c| orient_exact((&ax, &ay), (&bx, &by), (&c.0, &c.1))).collect();
    let mut poly: Vec<(Q, Q)> = Vec::new();
    for i in 0..4 {
        let j = (i + 1) % 4;
        if side[i] != Ordering::Less {
            poly.push(corners[i].clone());
        }
        if (side[i] == Ordering::Greater && side[j] == Ordering::Less)
            || (side[i] == Ordering::Less && side[j] == Ordering::Greater)
        {
            // Intersection of segment c_i c_j with the line: parametrise c_i + t (c_j − c_i).
            let (cx, cy) = &corners[i];
            let (dx, dy) = (&corners[j].0 - cx, &corners[j].1 - cy);
            // (b − a) × (c + t d − a) = 0  =>  t = − (b−a)×(c−a) / (b−a)×d
            let ex = &bx - &ax;
            let ey = &by - &ay;
            let num = &ex * (cy - &ay) - &ey * (cx - &ax);
            let den = &ex * &dy - &ey * &dx;
            let t = -(num / den);
            poly.push((cx + &t * &dx, cy + &t * &dy));
        }
    }
    let mut twice = Q::zero();
    for i in 0..poly.len() {
        let (p, r) = (&poly[i], &poly[(i + 1) % poly.len()]);
        twice += &p.0 * &r.1 - &r.0 * &p.1;
    }
    twice / qi(2, 1)
}

/// The exact value |count/n − area| of a reported witness, recounting the points from scratch.
pub fn witness_value_exact(set: &SampleSet, d: &Discrepancy) -> Q {
    let w = &d.witness;
    let count = w.count_in(set.points());
    assert_eq!(count, w.count, "reported count differs from the recount for {w:?}");
    let (a, b) = (w.through[0], w.through[1]);
    let area = area_left_exact(a, b);
    let value = qi(count as i64, set.len() as i64) - area;
    value.abs()
}

/// Checks a reported discrepancy against its own witness, exactly: the recounted, exactly recomputed
/// value of the witness half-plane (in the tests' rationals) is the reported exact value, the
/// reported double is its rounding, and the witness's area is its exact area rounded.
pub fn assert_witness_attains(set: &SampleSet, d: &Discrepancy, context: &str) {
    let exact = witness_value_exact(set, d);
    assert_eq!(exact, exact_of(d), "{context}: the witness's value is not the reported exact value: {:?}", d.witness);
    assert_eq!(rounded(&exact).to_bits(), d.value.to_bits(), "{context}: the value is not the rounded exact value");
    let area = area_left_exact(d.witness.through[0], d.witness.through[1]);
    assert_eq!(
        rounded(&area).to_bits(),
        d.witness.area.to_bits(),
        "{context}: the witness's area is not its rounded exact area"
    );
}

pub fn parse_rational(s: &str) -> Q {
    let (n, d) = s.split_once('/').expect("n/d");
    Q::new(n.parse::<BigInt>().unwrap(), d.parse::<BigInt>().unwrap())
}

pub struct Vector {
    pub name: String,
    pub points: Vec<Point>,
    pub discrepancy: f64,
    pub exact: Q,
}

pub fn public_vectors() -> Vec<Vector> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/halfplane-public.json");
    let text = std::fs::read_to_string(path).expect("tests/data/halfplane-public.json is in the repository");
    let json: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    json["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .map(|c| Vector {
            name: c["name"].as_str().unwrap().to_string(),
            points: c["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| Point::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
                .collect(),
            discrepancy: c["discrepancy"].as_f64().unwrap(),
            exact: parse_rational(c["exact"].as_str().unwrap()),
        })
        .collect()
}

/// The tests' one seeded generator: the library's own (xoshiro256++), with an explicit seed in
/// every test.
pub use jaggies::sampling::rng::Rng;

/// The kinds of degenerate sets the property tests draw from.
#[derive(Clone, Copy, Debug)]
pub enum Family {
    /// Points of a rational lattice `i/q` (denominator 2..=12): grids, collinear triples galore.
    Lattice,
    /// Lattice points, each repeated a random number of times.
    Duplicates,
    /// Points on the pixel's edges and corners, with a few inside.
    Boundary,
    /// A column at x = 1/2 (and a row at y = 1/2), plus random points.
    HalfColumn,
    /// Uniform random doubles.
    Random,
    /// Coordinates at tiny scales (`5e-324`, `1e-310`, `1e-300`, `1e-200` times 1 to 4) mixed with 0,
    /// ½ and 1, and points a few ulps apart near ½ and 1: nearly coincident points, subnormals.
    Tiny,
    /// All of the above at once.
    Mixed,
}

pub const FAMILIES: [Family; 7] = [
    Family::Lattice,
    Family::Duplicates,
    Family::Boundary,
    Family::HalfColumn,
    Family::Random,
    Family::Tiny,
    Family::Mixed,
];

/// The scales of [`Family::Tiny`].
pub const TINY_SCALES: [f64; 4] = [5e-324, 1e-310, 1e-300, 1e-200];

fn tiny_point(rng: &mut Rng) -> Point {
    let scale = TINY_SCALES[rng.below(4) as usize];
    let ulp = f64::EPSILON / 2.0; // 2^-53: the spacing of doubles in [1/2, 1)
    let mut coordinate = || match rng.below(7) {
        0 => 0.0,
        1 => 0.5,
        2 => 1.0,
        3 => 0.5 + ulp * rng.below(4) as f64,
        4 => 1.0 - ulp * rng.below(4) as f64,
        _ => scale * (1 + rng.below(4)) as f64,
    };
    Point::new(coordinate(), coordinate())
}

fn lattice_point(rng: &mut Rng, denominator: u64) -> Point {
    let d = denominator as f64;
    Point::new(rng.below(denominator + 1) as f64 / d, rng.below(denominator + 1) as f64 / d)
}

fn boundary_point(rng: &mut Rng) -> Point {
    let t = if rng.chance(0.5) { rng.below(9) as f64 / 8.0 } else { rng.unit() };
    match rng.below(6) {
        0 => Point::new(0.0, t),
        1 => Point::new(1.0, t),
        2 => Point::new(t, 0.0),
        3 => Point::new(t, 1.0),
        _ => Point::new(rng.below(2) as f64, rng.below(2) as f64),
    }
}

/// A generated sample set with `n` points (`n ≥ 1`).
pub fn generate(rng: &mut Rng, family: Family, n: usize) -> Vec<Point> {
    let denominator = 2 + rng.below(11);
    let mut points = Vec::with_capacity(n);
    while points.len() < n {
        let p = match family {
            Family::Lattice => lattice_point(rng, denominator),
            Family::Duplicates => {
                let p = lattice_point(rng, denominator);
                let copies = 1 + rng.below(4) as usize;
                for _ in 1..copies.min(n - points.len()) {
                    points.push(p);
                }
                p
            }
            Family::Boundary => {
                if rng.chance(0.75) {
                    boundary_point(rng)
                } else {
                    lattice_point(rng, denominator)
                }
            }
            Family::HalfColumn => match rng.below(3) {
                0 => Point::new(0.5, lattice_point(rng, denominator).y),
                1 => Point::new(lattice_point(rng, denominator).x, 0.5),
                _ => Point::new(rng.unit(), rng.unit()),
            },
            Family::Random => Point::new(rng.unit(), rng.unit()),
            Family::Tiny => tiny_point(rng),
            Family::Mixed => {
                let f = [
                    Family::Lattice,
                    Family::Duplicates,
                    Family::Boundary,
                    Family::HalfColumn,
                    Family::Random,
                    Family::Tiny,
                ][rng.below(6) as usize];
                let more = generate(rng, f, 1);
                more[0]
            }
        };
        points.push(p);
    }
    points.truncate(n);
    points
}

/// Removes points one at a time while `fails` still holds: a smaller counterexample to report.
pub fn shrink(points: Vec<Point>, fails: impl Fn(&[Point]) -> bool) -> Vec<Point> {
    let mut current = points;
    loop {
        let mut smaller = None;
        for i in 0..current.len() {
            if current.len() == 1 {
                break;
            }
            let mut candidate = current.clone();
            candidate.remove(i);
            if fails(&candidate) {
                smaller = Some(candidate);
                break;
            }
        }
        match smaller {
            Some(s) => current = s,
            None => return current,
        }
    }
}

/// The discrepancy of `set` by `algorithm`, within the default memory limit.
pub fn by(set: &SampleSet, algorithm: jaggies::Algorithm) -> Discrepancy {
    let options = jaggies::Options { algorithm, ..jaggies::Options::default() };
    jaggies::discrepancy_with(set, &options, &jaggies::Quiet).expect("within the memory limit")
}

pub fn set(points: &[Point]) -> SampleSet {
    SampleSet::new(points.to_vec()).expect("generated sets are valid")
}

/// The exact rational discrepancy over the candidate set of the shared note, for small sets:
/// counting and areas in rationals, no floating point at all.
pub fn exact_discrepancy(points: &[Point]) -> Q {
    exact_witness(points).value
}

/// The half-plane the documented tie-break picks (see `jaggies::discrepancy::Witness`), computed
/// here independently in rationals: its value, its canonical line and whether it is closed.
pub struct ExactWitness {
    pub value: Q,
    pub through: [Point; 2],
    pub closed: bool,
    pub count: u32,
}

/// Lexicographic order of points.
fn lex(a: Point, b: Point) -> Ordering {
    a.x.partial_cmp(&b.x).unwrap().then(a.y.partial_cmp(&b.y).unwrap())
}

/// Whether the half-plane on `line1` precedes the one on `line2` in the documented order: by folded
/// direction counter-clockwise from straight down, parallel lines from right to left, closed first.
fn precedes(line1: (Point, Point, bool), line2: (Point, Point, bool)) -> bool {
    let (a1, b1, closed1) = line1;
    let (a2, b2, closed2) = line2;
    let (u, v) = ((q(b1.x) - q(a1.x), q(b1.y) - q(a1.y)), (q(b2.x) - q(a2.x), q(b2.y) - q(a2.y)));
    let cross = &u.0 * &v.1 - &u.1 * &v.0;
    if cross > Q::zero() {
        return true;
    }
    if cross < Q::zero() {
        return false;
    }
    match orient_exact((&q(a2.x), &q(a2.y)), (&q(b2.x), &q(b2.y)), (&q(a1.x), &q(a1.y))) {
        Ordering::Less => true,
        Ordering::Greater => false,
        Ordering::Equal => closed1 && !closed2,
    }
}

/// The exact maximum over every candidate line, both half-planes of each, and the first half-plane
/// attaining it in the documented order, with its canonical points.
pub fn exact_witness(points: &[Point]) -> ExactWitness {
    let n = points.len() as i64;
    let qs: Vec<(Q, Q)> = points.iter().map(|&p| qp(p)).collect();
    let mut lines: Vec<(Point, Point)> = Vec::new();
    for i in 0..points.len() {
        for j in 0..points.len() {
            if lex(points[i], points[j]) == Ordering::Less {
                lines.push((points[i], points[j]));
            }
        }
        for &b in jaggies::discrepancy::boundary_partners(points[i]).as_slice() {
            let (a, b) = if lex(points[i], b) == Ordering::Less { (points[i], b) } else { (b, points[i]) };
            lines.push((a, b));
        }
    }
    let mut best: Option<(Q, Point, Point, bool, u32)> = None;
    for (a, b) in lines {
        let (ax, ay) = qp(a);
        let (bx, by) = qp(b);
        let (mut left, mut on) = (0i64, 0i64);
        for p in &qs {
            match orient_exact((&ax, &ay), (&bx, &by), (&p.0, &p.1)) {
                Ordering::Greater => left += 1,
                Ordering::Equal => on += 1,
                Ordering::Less => {}
            }
        }
        let area = area_left_exact(a, b);
        let closed = qi(left + on, n) - &area;
        let open = &area - qi(left, n);
        for (v, is_closed, count) in [(closed, true, left + on), (open, false, left)] {
            let better = match &best {
                None => true,
                Some((bv, ba, bb, bc, _)) => v > *bv || (v == *bv && precedes((a, b, is_closed), (*ba, *bb, *bc))),
            };
            if better {
                best = Some((v, a, b, is_closed, count as u32));
            }
        }
    }
    let (value, a, b, closed, count) = best.expect("at least one line");
    ExactWitness { value, through: canonical_points(points, a, b), closed, count }
}

/// The two lexicographically smallest distinct samples on the line, or the one sample and its first
/// partner on the line, in lexicographic order.
fn canonical_points(points: &[Point], a: Point, b: Point) -> [Point; 2] {
    let (qa, qb) = (qp(a), qp(b));
    let on = |p: Point| orient_exact((&qa.0, &qa.1), (&qb.0, &qb.1), (&q(p.x), &q(p.y))) == Ordering::Equal;
    let mut on_line: Vec<Point> = points.iter().copied().filter(|&p| on(p)).collect();
    on_line.sort_by(|&p, &r| lex(p, r));
    on_line.dedup();
    if on_line.len() >= 2 {
        return [on_line[0], on_line[1]];
    }
    let p = on_line[0];
    let partner = *jaggies::discrepancy::boundary_partners(p).as_slice().iter().find(|&&r| on(r)).expect("a partner");
    if lex(p, partner) == Ordering::Less {
        [p, partner]
    } else {
        [partner, p]
    }
}

/// The nearest double to a rational, ties to even, by an independent route: a long decimal
/// expansion with a sticky digit, read by Rust's correctly rounded decimal parser.
pub fn rounded(value: &Q) -> f64 {
    use num_integer::Integer;
    let negative = value < &Q::zero();
    let (n, d) = (value.numer().magnitude().clone(), value.denom().magnitude().clone());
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
    let v: f64 = text.parse().expect("a decimal");
    if negative {
        -v
    } else {
        v
    }
}

/// The library's exact value as a rational of the tests' own arithmetic.
pub fn exact_of(d: &Discrepancy) -> Q {
    parse_rational(&d.exact().to_string())
}

/// Checks a result against the rational oracle's (`exact_witness`), bit for bit: the exact value,
/// its rounding, and the witness the documented tie-break picks.
pub fn assert_matches_oracle(oracle: &ExactWitness, d: &Discrepancy, context: &str) {
    assert_eq!(exact_of(d), oracle.value, "{context}: exact value");
    assert_eq!(d.value.to_bits(), rounded(&oracle.value).to_bits(), "{context}: rounding of {}", oracle.value);
    assert_eq!(d.witness.through, oracle.through, "{context}: witness line");
    assert_eq!(d.witness.closed, oracle.closed, "{context}: witness closed");
    assert_eq!(d.witness.count, oracle.count, "{context}: witness count");
}

/// Three points `c, q1, q2` whose pencil keys seen from `c` differ by exactly one unit while the
/// exact order of the lines `c–q1`, `c–q2` is the opposite: the case the two-unit certification
/// margin of the keys exists for. Found by aiming lines at a key just between two integers, where
/// the rounding of the coordinates decides which way each key rounds.
pub fn keys_one_unit_apart_in_the_wrong_order(rng: &mut Rng) -> [Point; 3] {
    use jaggies::internals::pencil_key;
    use jaggies::predicates::{cmp_pencil_direction, pencil_half};
    loop {
        let c = Point::new(0.2 + 0.3 * rng.unit(), 0.2 + 0.3 * rng.unit());
        let key = (rng.unit() * 4.0e9).floor() + 0.5;
        let t = key / 2147483647.0 - 1.0; // the pseudo-angle dy / (dx + |dy|) with that key
        let slope = if t >= 0.0 { t / (1.0 - t) } else { t / (1.0 + t) };
        let norm = (1.0 + slope * slope).sqrt();
        let along = |r: f64| Point::new(c.x + r / norm, c.y + r * slope / norm);
        let (q1, q2) = (along(0.05 + 0.2 * rng.unit()), along(0.05 + 0.2 * rng.unit()));
        if [q1, q2].iter().any(|q| !(0.0..=1.0).contains(&q.x) || !(0.0..=1.0).contains(&q.y)) {
            continue;
        }
        let (h1, h2) = (pencil_half(c, q1), pencil_half(c, q2));
        let (k1, k2) = (pencil_key(c, q1, h1), pencil_key(c, q2, h2));
        if k1.abs_diff(k2) == 1 && cmp_pencil_direction(c, q1, h1, q2, h2) != k1.cmp(&k2) {
            return [c, q1, q2];
        }
    }
}
