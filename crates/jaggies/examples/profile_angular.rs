//! Measures `angular` against `brute` on the same random points, interleaved in one process (the
//! minimum of several rounds each), for profiling and quick ratios:
//! `cargo run --release --example profile_angular -- N ROUNDS`.
use jaggies::discrepancy::{angular, brute};
use jaggies::sampling::rng::Rng;
use jaggies::{Point, SampleSet};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(256);
    let rounds: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(5);
    let mut rng = Rng::new(7);
    let set = SampleSet::new((0..n).map(|_| Point::new(rng.unit(), rng.unit())).collect()).unwrap();
    // The minimum over individually timed calls: robust to interference on a shared machine.
    let min_time = |f: &dyn Fn() -> f64, calls: usize| {
        let mut best = f64::MAX;
        let mut v = 0.0;
        for _ in 0..calls {
            let start = Instant::now();
            v = f();
            best = best.min(start.elapsed().as_secs_f64());
        }
        (best, v)
    };
    let (mut best_angular, mut best_brute) = (f64::MAX, f64::MAX);
    let angular_calls = (4_000_000 / (n * n)).max(3);
    for _ in 0..rounds {
        let (a, va) = min_time(&|| angular::discrepancy(&set).value, angular_calls);
        let (b, vb) = if std::env::var_os("ANGULAR_ONLY").is_some() {
            (f64::NAN, va)
        } else {
            min_time(&|| brute::discrepancy(&set).value, 1)
        };
        assert!(vb.is_nan() || (va - vb).abs() < 1e-12);
        best_angular = best_angular.min(a);
        best_brute = best_brute.min(b);
    }

    println!(
        "n={n}: angular {:.3} ms, brute {:.3} ms, ratio {:.1}",
        best_angular * 1e3,
        best_brute * 1e3,
        best_brute / best_angular
    );
}
