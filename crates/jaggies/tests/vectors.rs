//! Every case of the public vectors (`tests/data/halfplane-public.json`, exact rational values
//! computed outside this project), for every algorithm, within 1e-12; each witness recounted and its
//! area recomputed exactly.

mod common;

use common::*;
use jaggies::discrepancy::{discrepancy, Algorithm};
use num_traits::ToPrimitive;

#[test]
fn public_vectors_every_algorithm() {
    let vectors = public_vectors();
    assert!(vectors.len() >= 40, "the vectors file should hold all cases, found {}", vectors.len());
    for v in &vectors {
        let set = set(&v.points);
        let exact = v.exact.to_f64().unwrap();
        assert!((exact - v.discrepancy).abs() <= 1e-15, "{}: file's double and rational disagree", v.name);
        for algorithm in Algorithm::ALL {
            let d = discrepancy(&set, algorithm).expect("within the memory limit");
            assert!(
                (d.value - v.discrepancy).abs() <= 1e-12,
                "{} by {algorithm}: got {}, expected {} ({})",
                v.name,
                d.value,
                v.discrepancy,
                v.exact
            );
            assert_witness_attains(&set, &d, &format!("{} by {algorithm}", v.name));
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
