//! Primary rays per second on one thread: `halfplane` and `spheres`, 16 jittered samples per pixel
//! at 320 × 240 (1.23 million rays per iteration).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use jaggies::sampling::{generate, Kind};
use jaggies_render::render::{render, PixelPatterns, Settings};
use jaggies_render::scene::{Edge, Scene};

fn bench(c: &mut Criterion) {
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let (width, height, spp) = (320, 240, 16);
    let settings = Settings {
        width,
        height,
        patterns: PixelPatterns::Same(generate(Kind::Jittered, spp, 0).unwrap().into_points()),
        threads: None,
    };
    let mut group = c.benchmark_group("render");
    group.sample_size(10);
    group.throughput(Throughput::Elements((width * height * spp) as u64));
    for (name, scene) in
        [("halfplane", Scene::halfplane(Edge::default_for(width, height))), ("spheres", Scene::spheres())]
    {
        group.bench_with_input(BenchmarkId::new("one-thread", name), &scene, |b, scene| {
            one_thread.install(|| b.iter(|| render(scene, &settings, &jaggies::Quiet).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
