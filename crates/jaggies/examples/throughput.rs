//! Exact evaluations per second on one thread, for jittered sets: `cargo run --release --example
//! throughput -- N`. (The recorded numbers come from `cargo bench --bench throughput`.)
use jaggies::sampling::{generate, Kind};
use jaggies::Evaluator;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(16);
    let sets: Vec<_> = (0..1000).map(|s| generate(Kind::Jittered, n, s).unwrap()).collect();
    let mut evaluator = Evaluator::new();
    let mut best = f64::MAX;
    for _ in 0..5 {
        let start = Instant::now();
        let mut total = 0.0;
        for set in &sets {
            total += evaluator.evaluate(set).value;
        }
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box(total);
    }
    println!("n={n}: {:.0} exact evaluations per second", sets.len() as f64 / best);
}
