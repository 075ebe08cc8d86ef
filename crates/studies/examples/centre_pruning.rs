//! How much could pruning whole centres save? (issue 15, measured rather than guessed.)
//!
//! For each centre, the largest value over the lines it is responsible for (its own partial
//! sweep, `jaggies::discrepancy::partial` on that one centre), against the set's exact D. A
//! centre whose largest value is below `f·D` could be skipped by a bound that is exact to within
//! a factor `f` and knew D in advance; the share of such centres is an upper limit on what any
//! centre pruning saves. Run: `cargo run --release -p jaggies-studies --example centre_pruning`.

use jaggies::discrepancy::partial::{centres, partial};
use jaggies::progress::Quiet;
use jaggies::sampling::{generate, Kind};

fn main() {
    let n = 4096;
    println!("| generator | n | D | centres below 0.5·D | below 0.8·D | below 0.9·D | below D |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for kind in [Kind::Random, Kind::Jittered, Kind::Cmj, Kind::Sobol, Kind::Grid] {
        let set = generate(kind, n, 0).unwrap();
        let d = jaggies::discrepancy(&set).value;
        let m = centres(&set);
        let largest: Vec<f64> =
            (0..m).map(|i| partial(&set, i..i + 1, &Quiet).unwrap().largest.unwrap_or(0.0)).collect();
        let share = |f: f64| 100.0 * largest.iter().filter(|&&v| v < f * d).count() as f64 / m as f64;
        println!(
            "| {kind} | {n} | {d:.6} | {:.1}% | {:.1}% | {:.1}% | {:.1}% |",
            share(0.5),
            share(0.8),
            share(0.9),
            share(1.0)
        );
    }
}
