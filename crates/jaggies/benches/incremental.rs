//! The annealing's candidates evaluated quickly (the threshold first, the likely centres first,
//! then every centre) against incrementally (only the spans of directions a move crossed): one
//! chain of the quarter-turn from a `cmj` start, on one thread, at n = 100 and 256. Both make the
//! same decisions, so each pair of iterations does the same work; the ratio of their times is the
//! gain. Recorded in docs/benchmarks.md, "Incremental evaluation".

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use jaggies::internals::quick_chain;
use jaggies::sampling::{generate, Kind};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("chain");
    group.sample_size(10);
    for (n, budget) in [(100usize, 4000usize), (256, 1500)] {
        let start = generate(Kind::Cmj, n, 1).unwrap();
        let (quick, incremental) =
            (quick_chain(start.points(), budget, 7, false), quick_chain(start.points(), budget, 7, true));
        assert_eq!(quick.to_bits(), incremental.to_bits(), "n = {n}: the two chains must agree");
        for (name, fast) in [("quick", false), ("incremental", true)] {
            group.bench_with_input(BenchmarkId::new(name, n), &start, |b, start| {
                b.iter(|| quick_chain(start.points(), budget, 7, fast))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
