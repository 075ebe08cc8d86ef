//! The cost of exactness, side by side in one run: one exact value and its correct rounding (the
//! work `finish` adds to an evaluation) on the fast path (coordinates on a 2^-60 grid) and on the
//! wide path (subnormal coordinates), against one whole evaluation of a 16-point set. Each
//! iteration covers the same 64 jittered sets.

use criterion::{criterion_group, criterion_main, Criterion};
use jaggies::sampling::{generate, Kind};
use jaggies::{Evaluator, Point, SampleSet};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact");
    let sets: Vec<SampleSet> = (0..64).map(|s| generate(Kind::Jittered, 16, s).unwrap()).collect();
    let mut evaluator = Evaluator::new();
    let results: Vec<_> = sets.iter().map(|s| evaluator.evaluate(s)).collect();
    group.bench_function("exact value, fast path (64 sets)", |b| {
        b.iter(|| results.iter().map(|d| d.exact().to_f64()).sum::<f64>())
    });
    let tiny: Vec<_> = (0..64)
        .map(|s| {
            let points: Vec<Point> = generate(Kind::Jittered, 16, s)
                .unwrap()
                .points()
                .iter()
                .map(|p| Point::new(p.x * 1e-310, p.y))
                .collect();
            evaluator.evaluate(&SampleSet::new(points).unwrap())
        })
        .collect();
    group.bench_function("exact value, wide path (64 sets)", |b| {
        b.iter(|| tiny.iter().map(|d| d.exact().to_f64()).sum::<f64>())
    });
    group.bench_function("whole evaluation, n = 16 (64 sets)", |b| {
        b.iter(|| sets.iter().map(|s| evaluator.evaluate(s).value).sum::<f64>())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
