//! The optimiser against the plain annealing, side by side at equal evaluations and at equal wall
//! time (issue 13). Prints a markdown table for docs/benchmarks.md.
//!
//! `cargo run --release -p jaggies-studies --example optimisers -- [N:EVALUATIONS:SEEDS ...]`
//! (default `16:100000:4 64:300000:2 256:100000:1`).
//!
//! Each run starts, as `jaggies atlas build` does, from the best of 256 `cmj` sets drawn with the
//! run's seed. The plain annealing (`--symmetry none --refinement 0`) runs first with the
//! evaluations the optimiser may spend (its chains' and at most [`REFINEMENT`] of its minimax
//! refinement), then the symmetric chains without and with the refinement (`--symmetry auto
//! --refinement 0`, and the default), then the plain annealing again with the evaluations that
//! fill the optimiser's wall time at its measured rate. Every value is a fresh exact evaluation.

use jaggies::progress::Quiet;
use jaggies::sampling::Kind;
use jaggies::search::{BestOf, Optimize, Symmetry, REFINEMENT};
use std::time::Instant;

/// The values of `seeds` runs (sorted) and the total seconds.
fn runs(n: usize, evaluations: usize, seeds: u64, symmetry: Symmetry, refinement: usize) -> (Vec<f64>, f64) {
    let begin = Instant::now();
    let mut values: Vec<f64> = (0..seeds)
        .map(|seed| {
            let start =
                BestOf { kind: Kind::Cmj, n, candidates: 256, seed, threads: None, measure: Default::default() }
                    .run(&Quiet)
                    .expect("a valid search");
            let start = jaggies::SampleSet::new(start.points).expect("a valid set");
            Optimize { evaluations, seed, threads: None, measure: Default::default(), symmetry, refinement }
                .run(&start, &Quiet)
                .expect("a valid run")
                .discrepancy
                .value
        })
        .collect();
    values.sort_by(f64::total_cmp);
    (values, begin.elapsed().as_secs_f64())
}

fn cell(values: &[f64]) -> String {
    format!("{:.5} / {:.5}", values[0], values[values.len() / 2])
}

fn main() {
    let mut specs: Vec<String> = std::env::args().skip(1).collect();
    if specs.is_empty() {
        specs = ["16:100000:4", "64:300000:2", "256:100000:1"].map(String::from).to_vec();
    }
    println!("| n | evaluations × seeds | plain annealing: best / median, time | symmetric chains | then refined (the optimiser) | plain annealing at the optimiser's time |");
    println!("|---|---|---|---|---|---|");
    for spec in specs {
        let parts: Vec<usize> = spec.split(':').map(|p| p.parse().expect("N:EVALUATIONS:SEEDS")).collect();
        let (n, evaluations, seeds) = (parts[0], parts[1], parts[2] as u64);
        let (plain, plain_seconds) = runs(n, evaluations + REFINEMENT, seeds, Symmetry::None, 0);
        let (chains, chains_seconds) = runs(n, evaluations, seeds, Symmetry::Auto, 0);
        let (auto, auto_seconds) = runs(n, evaluations, seeds, Symmetry::Auto, REFINEMENT);
        let same_time = (((evaluations + REFINEMENT) as f64 * auto_seconds / plain_seconds).round() as usize).max(1);
        let (plain_timed, plain_timed_seconds) = runs(n, same_time, seeds, Symmetry::None, 0);
        println!(
            "| {n} | {evaluations} × {seeds} | {}, {plain_seconds:.1} s | {}, {chains_seconds:.1} s | {}, {auto_seconds:.1} s | {same_time} evaluations: {}, {plain_timed_seconds:.1} s |",
            cell(&plain),
            cell(&chains),
            cell(&auto),
            cell(&plain_timed)
        );
    }
}
