//! Every case of the public vectors (`tests/data/halfplane-public.json`, exact rational values
//! computed outside this project), for every path: the exact value as the rational in lowest terms,
//! the value as its nearest double bit for bit, the same witness from every path, each witness
//! recounted and its area recomputed exactly.

mod common;

use common::*;
use jaggies::discrepancy::Algorithm;
use jaggies::Evaluator;

#[test]
fn public_vectors_every_path_exactly() {
    let vectors = public_vectors();
    assert!(vectors.len() >= 40, "the vectors file should hold all cases, found {}", vectors.len());
    let mut evaluator = Evaluator::new();
    for v in &vectors {
        let set = set(&v.points);
        assert_eq!(
            rounded(&v.exact).to_bits(),
            v.discrepancy.to_bits(),
            "{}: the file's double is not its rational's",
            v.name
        );
        let mut results: Vec<(String, jaggies::Discrepancy)> =
            Algorithm::ALL.into_iter().map(|a| (a.name().to_string(), by(&set, a))).collect();
        results.push(("evaluator".into(), evaluator.evaluate(&set)));
        for (name, d) in &results {
            assert_eq!(
                d.value.to_bits(),
                v.discrepancy.to_bits(),
                "{} by {name}: {} instead of {}",
                v.name,
                d.value,
                v.discrepancy
            );
            assert_eq!(exact_of(d), v.exact, "{} by {name}", v.name);
            assert_eq!(
                d.exact().to_string(),
                format!("{}/{}", v.exact.numer(), v.exact.denom()),
                "{} by {name}",
                v.name
            );
            assert_eq!(d, &results[0].1, "{} by {name}: not the same result as {}", v.name, results[0].0);
            assert_witness_attains(&set, d, &format!("{} by {name}", v.name));
        }
    }
}

#[test]
fn exact_rational_oracle_agrees_with_the_vectors() {
    // The tests' own rational oracle (no floating point) against the published exact values, on the
    // cases small enough for it: this validates the oracle used by the property tests.
    for v in public_vectors().iter().filter(|v| v.points.len() <= 18) {
        let exact = exact_discrepancy(&v.points);
        assert_eq!(exact, v.exact, "{}", v.name);
    }
}
