//! The exact star discrepancy's O(n²) sweep against its O(n³) brute force, side by side on the
//! same random sets (n = 32, 64, 128, 256), and the smooth measures' pair loops at n = 1024.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use jaggies::discrepancy::Options;
use jaggies::measures::{measure, star, Measure};
use jaggies::progress::Quiet;
use jaggies::sampling::{generate, Kind};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("star");
    group.sample_size(10);
    for n in [32usize, 64, 128, 256] {
        let set = generate(Kind::Random, n, 1).unwrap();
        group
            .bench_with_input(BenchmarkId::new("sweep", n), &set, |b, set| b.iter(|| star::star(set.points(), &Quiet)));
        group.bench_with_input(BenchmarkId::new("brute", n), &set, |b, set| b.iter(|| star::brute(set.points())));
    }
    group.finish();
    let mut group = c.benchmark_group("smooth");
    let set = generate(Kind::Random, 1024, 1).unwrap();
    for m in Measure::ALL.into_iter().filter(|m| m.is_smooth()) {
        group.bench_with_input(BenchmarkId::new(m.name(), 1024), &set, |b, set| {
            b.iter(|| measure(set, m, &Options::default(), &Quiet).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
