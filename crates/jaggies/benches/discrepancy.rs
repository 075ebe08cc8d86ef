//! Exact discrepancy by `brute` and `angular` on uniform random points (fixed seed), n = 16 … 4096;
//! `angular` on one thread and on all threads. `brute` at n = 4096 takes minutes per iteration and
//! runs only with `JAGGIES_BENCH_SLOW=1`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use jaggies::discrepancy::{angular, brute};
use jaggies::sampling::{generate, Kind};
use jaggies::{Point, SampleSet};
use std::time::Duration;

fn random_set(n: usize, seed: u64) -> SampleSet {
    generate(Kind::Random, n, seed).unwrap()
}

fn bench(c: &mut Criterion) {
    let slow = std::env::var_os("JAGGIES_BENCH_SLOW").is_some();
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let all_threads = rayon::ThreadPoolBuilder::new().build().unwrap();
    let mut group = c.benchmark_group("discrepancy");
    for n in [16usize, 64, 256, 1024, 4096] {
        let set = random_set(n, 0x6a61_6767 + n as u64);
        if n >= 1024 {
            group.sample_size(10).measurement_time(Duration::from_secs(if n >= 4096 { 20 } else { 10 }));
        }
        // `install` once around the whole measurement: the pool hand-off is not part of the work.
        group.bench_with_input(BenchmarkId::new("angular-1-thread", n), &set, |b, s| {
            one_thread.install(|| b.iter(|| angular::discrepancy(s)))
        });
        group.bench_with_input(BenchmarkId::new("angular-all-threads", n), &set, |b, s| {
            all_threads.install(|| b.iter(|| angular::discrepancy(s)))
        });
        if n <= 1024 || slow {
            group.bench_with_input(BenchmarkId::new("brute", n), &set, |b, s| b.iter(|| brute::discrepancy(s)));
        }
    }
    group.finish();

    // Degenerate input: a centred k × k grid (collinear rows, columns and diagonals, equal x), where
    // the exact stages do the work.
    let mut group = c.benchmark_group("discrepancy-grid");
    for k in [16usize, 32] {
        let set = SampleSet::new(
            (0..k * k)
                .map(|i| Point::new(((i / k) as f64 + 0.5) / k as f64, ((i % k) as f64 + 0.5) / k as f64))
                .collect(),
        )
        .unwrap();
        group.sample_size(10);
        group.bench_with_input(BenchmarkId::new("angular-1-thread", k * k), &set, |b, s| {
            one_thread.install(|| b.iter(|| angular::discrepancy(s)))
        });
        group.bench_with_input(BenchmarkId::new("brute", k * k), &set, |b, s| b.iter(|| brute::discrepancy(s)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
