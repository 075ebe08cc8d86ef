//! The exact algorithms against the orientation floor, side by side in one run (issue 15): the
//! exact half-plane discrepancy of n = 1,024 and 4,096 uniform random points and of the 64 × 64
//! grid on one thread, by the angular sweep and by the topological sweep of the dual arrangement,
//! and one exact orientation test per pair of the same points ([`orientation_floor`]), the least
//! work of any exact method over the `n(n − 1)/2` candidate lines. The ratios are what each method
//! costs per line beyond that (docs/benchmarks.md).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use jaggies::discrepancy::{angular, sweep};
use jaggies::progress::Quiet;
use jaggies::sampling::{generate, Kind};
use jaggies_studies::scaling::orientation_floor;
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut group = c.benchmark_group("floor");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    let sets = [
        ("", generate(Kind::Random, 1024, 0).unwrap()),
        ("", generate(Kind::Random, 4096, 0).unwrap()),
        ("grid-", generate(Kind::Grid, 4096, 0).unwrap()),
    ];
    for (prefix, set) in &sets {
        let n = format!("{prefix}{}", set.len());
        group.bench_with_input(BenchmarkId::new("angular-1-thread", &n), set, |b, s| {
            one_thread.install(|| b.iter(|| angular::discrepancy(s)))
        });
        group.bench_with_input(BenchmarkId::new("topological-sweep", &n), set, |b, s| {
            one_thread.install(|| b.iter(|| sweep::discrepancy_with_progress(s, &Quiet).unwrap()))
        });
        group.bench_with_input(BenchmarkId::new("orientation-per-pair", &n), set, |b, s| {
            // On the same pool thread as the sweeps: the VM's two cores are not always equally fast.
            one_thread.install(|| b.iter(|| orientation_floor(black_box(s.points()))))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
