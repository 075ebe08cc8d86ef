//! Named regression tests: each failure found (by users, reviews or property tests) stays here as a
//! test of its own, checked on every path.

mod common;

use common::*;
use jaggies::discrepancy::{angular, arrangement, brute, sweep, Discrepancy};
use jaggies::sampling::{generate, Kind};
use jaggies::{Evaluator, Point};

fn points(xy: &[(f64, f64)]) -> Vec<Point> {
    xy.iter().map(|&(x, y)| Point::new(x, y)).collect()
}

/// Every path on a small set: brute, angular, arrangement, the topological sweep, the Evaluator; all
/// must agree bit for bit.
fn every_path(p: &[Point]) -> Discrepancy {
    let s = set(p);
    let reference = brute::discrepancy(&s);
    assert_eq!(angular::discrepancy(&s), reference, "angular");
    assert_eq!(arrangement::discrepancy(&s, 1 << 30).unwrap(), reference, "arrangement");
    assert_eq!(sweep::discrepancy_with_progress(&s, &jaggies::Quiet).unwrap(), reference, "sweep");
    assert_eq!(Evaluator::new().evaluate(&s), reference, "evaluator");
    assert_matches_oracle(&exact_witness(p), &reference, "rational oracle");
    reference
}

#[test]
fn two_points_on_a_horizontal_line_give_the_nearest_double_not_the_next_one() {
    // Printed 0.60000000000000009; the exact value 5404319552844595/2^53 is the double 0.6 itself.
    let d = every_path(&points(&[(0.1, 0.6), (0.8, 0.6)]));
    assert_eq!(d.value, 0.6);
    assert_eq!(d.exact().to_string(), "5404319552844595/9007199254740992");
}

#[test]
fn the_100_by_100_grid_gives_the_rounding_of_its_exact_value() {
    // Printed 0.0050000000000001155: float noise of 1.2e-16. The grid's coordinates are the doubles
    // fl((j + 1/2)/100), so its exact discrepancy is 1/200 plus the largest rounding error of a row
    // coordinate, 281474976710659/56294995342131200 = 0.005 + 5.3e-17, and that is what is reported.
    let s = generate(Kind::Grid, 10_000, 0).unwrap();
    let d = angular::discrepancy(&s);
    assert_eq!(d.exact().to_string(), "281474976710659/56294995342131200");
    assert_eq!(d.value, 0.005000000000000053);
    assert_witness_attains(&s, &d, "100 × 100 grid");
    assert_eq!(Evaluator::new().evaluate(&s), d);
}

#[test]
fn an_8_by_8_grid_matches_the_rational_oracle_on_every_path() {
    let d = every_path(generate(Kind::Grid, 64, 0).unwrap().points());
    assert_eq!(d.value, 0.0625);
}

#[test]
fn a_point_on_the_left_edge_and_one_5e_324_beside_it() {
    // Gave 0.5 from brute, angular and the Evaluator: a slope overflowed and its line was dropped.
    let d = every_path(&points(&[(0.0, 0.75), (5e-324, 0.25)]));
    assert_eq!(d.value, 1.0);
    assert!(d.exact().to_string() != "1/1", "just below 1: the open side misses a sliver of area");
}

#[test]
fn a_point_5e_324_above_the_origin_and_one_on_the_bottom_edge() {
    // Gave 0.5 from the arrangement.
    let d = every_path(&points(&[(0.0, 5e-324), (0.5, 0.0)]));
    assert_eq!(d.value, 1.0);
}

#[test]
fn a_single_point_at_5e_324_in_both_coordinates() {
    // Panicked in the Evaluator ("every sample set has at least one candidate line"): every area was
    // NaN and silently skipped.
    let d = every_path(&points(&[(5e-324, 5e-324)]));
    assert_eq!(d.value, 1.0);
}

#[test]
fn interior_points_closer_than_the_reciprocal_overflow_threshold() {
    // Interior points within 5.6e-309 of each other in both coordinates overflowed 1/ux, 1/uy in the
    // small-set kernel (+inf, JSON null, or NaN).
    for scale in [1e-309, 1e-300, 1e-293] {
        let p = points(&[(0.4, 0.3), (0.4 + scale, 0.3 + scale), (0.7, 0.8), (0.2, 0.9)]);
        let d = every_path(&p);
        assert!(d.value.is_finite());
    }
}

#[test]
fn an_interior_point_1e_310_above_the_bottom_edge() {
    // Found while proving the constructions' bounds: the direction to (0.9, 0) has a component of
    // −1e-310, whose reciprocal overflows; the vector formula then took the wrong exit parameter.
    let d = every_path(&points(&[(0.5, 1e-310), (0.9, 0.0), (0.25, 0.75)]));
    assert!(d.value > 0.0);
}

#[test]
fn angular_arrangement_sweep_and_the_evaluator_agree_on_1000_random_points() {
    // They differed in the 15th digit.
    let s = generate(Kind::Random, 1000, 7).unwrap();
    let a = angular::discrepancy(&s);
    assert_eq!(arrangement::discrepancy(&s, 1 << 30).unwrap(), a);
    assert_eq!(sweep::discrepancy_with_progress(&s, &jaggies::Quiet).unwrap(), a);
    assert_eq!(Evaluator::new().evaluate(&s), a);
    assert_witness_attains(&s, &a, "1000 random points");
}

/// An atlas entry's text with `line` in place of its header line that starts with `key`.
fn entry_with(key: &str, line: &str) -> String {
    let grid = "# jaggies-atlas: 1\n# n: 2\n# measure: halfplane\n# value: 0.5\n# exact: 1/2\n# method: the grid\n\
                # budget: none\n# seed: 1\n# command: none\n0.25 0.5\n0.75 0.5\n";
    grid.lines()
        .map(|l| if l.starts_with(&format!("# {key}:")) { line.to_string() } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn an_atlas_entry_with_a_long_unknown_measure_quotes_it_in_part() {
    // Found by the atlas_entry fuzz target: the measure's name (a line of U+FFFD) was echoed
    // whole. Every header field that an error quotes is now cut at 60 characters.
    let long = "\u{fffd}".repeat(200);
    let cases = [
        ("measure", format!("# measure: {long} halfplane")),
        ("n", format!("# n: {}", "9".repeat(500))),
        ("value", format!("# value: {long}")),
        ("seed", format!("# seed: {long}")),
        ("jaggies-atlas", format!("# jaggies-atlas: {long}")),
        ("budget", format!("# {}: 1", "k".repeat(500))),
    ];
    for (key, line) in cases {
        let e = jaggies::atlas::Entry::parse(&entry_with(key, &line)).unwrap_err();
        assert!(e.message.len() < 400 && e.message.contains("more characters"), "{key}: {e}");
    }
    // A short one is still quoted whole.
    let e = jaggies::atlas::Entry::parse(&entry_with("measure", "# measure: nope")).unwrap_err();
    assert!(e.message.contains("unknown measure 'nope'"), "{e}");
}

#[test]
fn an_atlas_entry_valued_nan_or_infinite_is_refused() {
    // "NaN" and "inf" read as doubles, and a NaN value would not even equal itself when read back.
    for value in ["NaN", "inf", "-infinity"] {
        let e = jaggies::atlas::Entry::parse(&entry_with("value", &format!("# value: {value}"))).unwrap_err();
        assert!(e.message.contains("is not a finite number"), "{value}: {e}");
    }
    assert!(jaggies::atlas::Entry::parse(&entry_with("value", "# value: 0.5")).is_ok());
}

#[test]
fn an_atlas_entry_with_a_carriage_return_inside_a_header_line_is_refused() {
    // Found by the atlas_entry fuzz target: a lone CR inside the budget read as part of it, and
    // the entry written back (CR as a space, one line per key) read back as another entry.
    let e = jaggies::atlas::Entry::parse(&entry_with("budget", "# budget: 256 + 200000 evalua\rtions")).unwrap_err();
    assert_eq!(e.line, Some(7), "{e}");
    assert!(e.message.contains("budget: a carriage return inside the line"), "{e}");
    // Windows line ends are line ends.
    let windows = entry_with("budget", "# budget: none").replace('\n', "\r\n");
    assert_eq!(
        jaggies::atlas::Entry::parse(&windows).unwrap(),
        jaggies::atlas::Entry::parse(&entry_with("budget", "# budget: none")).unwrap()
    );
}
