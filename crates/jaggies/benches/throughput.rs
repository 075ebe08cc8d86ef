//! Exact evaluations per second on one core, the inner loop of searches: the Evaluator (the
//! small-set kernel up to 64 points, the sweep above), against the sweep and brute, on 256 jittered
//! sets of n = 16 and n = 64 (fixed seeds). Time per iteration = 256 evaluations.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use jaggies::discrepancy::{angular, brute};
use jaggies::sampling::{generate, Kind};
use jaggies::{Evaluator, SampleSet};

fn bench(c: &mut Criterion) {
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut group = c.benchmark_group("throughput");
    for n in [16usize, 64] {
        let sets: Vec<SampleSet> = (0..256).map(|s| generate(Kind::Jittered, n, s).unwrap()).collect();
        group.throughput(Throughput::Elements(sets.len() as u64));
        group.bench_with_input(BenchmarkId::new("evaluator", n), &sets, |b, sets| {
            let mut evaluator = Evaluator::new();
            b.iter(|| sets.iter().map(|s| evaluator.evaluate(s).value).sum::<f64>())
        });
        group.bench_with_input(BenchmarkId::new("angular-sweep", n), &sets, |b, sets| {
            one_thread.install(|| b.iter(|| sets.iter().map(|s| angular::discrepancy(s).value).sum::<f64>()))
        });
        group.bench_with_input(BenchmarkId::new("brute", n), &sets, |b, sets| {
            b.iter(|| sets.iter().map(|s| brute::discrepancy(s).value).sum::<f64>())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
