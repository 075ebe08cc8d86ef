//! The dual arrangement: construction (zone walking) and levels at n = 256 … 4096, and the
//! discrepancy by `arrangement` against `angular`, on uniform random points with a fixed seed.
//! Peak memory is measured per process by `jaggies arrangement --json` (see docs/benchmarks.md).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use jaggies::arrangement::Arrangement;
use jaggies::discrepancy::{angular, arrangement};
use jaggies::sampling::{generate, Kind};
use jaggies::SampleSet;
use std::time::Duration;

fn random_set(n: usize, seed: u64) -> SampleSet {
    generate(Kind::Random, n, seed).unwrap()
}

fn bench(c: &mut Criterion) {
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut group = c.benchmark_group("arrangement");
    group.sample_size(10).warm_up_time(Duration::from_secs(1));
    for n in [256usize, 1024, 2048, 4096] {
        let set = random_set(n, 0x6a61_6767 + n as u64);
        group.measurement_time(Duration::from_secs(if n >= 2048 { 30 } else { 8 }));
        // `of` includes merging duplicates, O(n log n) beside the O(n²) walk.
        group.bench_with_input(BenchmarkId::new("build", n), &set, |b, s| b.iter(|| Arrangement::of(s).unwrap()));
        let built = Arrangement::of(&set).unwrap();
        group.bench_with_input(BenchmarkId::new("levels", n), &built, |b, a| b.iter(|| a.levels()));
        drop(built);
        if n <= 2048 {
            group.bench_with_input(BenchmarkId::new("discrepancy-arrangement", n), &set, |b, s| {
                b.iter(|| arrangement::discrepancy(s, usize::MAX).unwrap())
            });
            group.bench_with_input(BenchmarkId::new("discrepancy-angular-1-thread", n), &set, |b, s| {
                one_thread.install(|| b.iter(|| angular::discrepancy(s)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
