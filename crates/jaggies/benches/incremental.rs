//! The annealing's candidates evaluated quickly (the threshold first, the likely centres first,
//! then every centre) against incrementally (only the spans of directions a move crossed, cut from
//! fresh keys or from the kept orders of the pencils): one chain of the quarter-turn from a `cmj`
//! start, on one thread, at n = 100 and 256. All make the same decisions, so their iterations do
//! the same work; the ratios of their times are the gains. Recorded in docs/benchmarks.md,
//! "Incremental evaluation" and "Kept pencil orders".

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use jaggies::internals::{quick_chain, ChainEvaluation};
use jaggies::sampling::{generate, Kind};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("chain");
    group.sample_size(10);
    for (n, budget) in [(100usize, 4000usize), (256, 1500)] {
        let start = generate(Kind::Cmj, n, 1).unwrap();
        let evaluations = [
            ("quick", ChainEvaluation::Quick),
            ("incremental-from-keys", ChainEvaluation::IncrementalFromKeys),
            ("incremental", ChainEvaluation::Incremental),
        ];
        let quick = quick_chain(start.points(), budget, 7, ChainEvaluation::Quick);
        for (name, evaluation) in evaluations {
            let value = quick_chain(start.points(), budget, 7, evaluation);
            assert_eq!(quick.to_bits(), value.to_bits(), "n = {n}: {name} must agree with the quick chain");
            group.bench_with_input(BenchmarkId::new(name, n), &start, |b, start| {
                b.iter(|| quick_chain(start.points(), budget, 7, evaluation))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
