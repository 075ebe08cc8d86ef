//! What the web API adds to an exact evaluation, side by side: the library's `discrepancy` of a
//! 64-point jittered set against `POST /api/discrepancy` of the same set through the router (JSON
//! parsed and checked, the blocking pool, the witness's polygon and dual vertex, JSON written), on
//! one runtime, without the network. The browser test measures the whole round trip.

use axum::body::Body;
use axum::http::Request;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use http_body_util::BodyExt;
use jaggies::sampling::{generate, Kind};
use tower::ServiceExt;

fn bench(c: &mut Criterion) {
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build().unwrap();
    let router = jaggies_explorer::router();
    let mut group = c.benchmark_group("explorer");
    for n in [16usize, 64] {
        let set = generate(Kind::Jittered, n, 1).unwrap();
        let points: Vec<[f64; 2]> = set.points().iter().map(|p| [p.x, p.y]).collect();
        let body = serde_json::json!({ "points": points }).to_string();
        group.bench_with_input(BenchmarkId::new("library", n), &set, |b, set| {
            b.iter(|| jaggies::discrepancy(set).value)
        });
        group.bench_with_input(BenchmarkId::new("api", n), &body, |b, body| {
            b.iter(|| {
                runtime.block_on(async {
                    let request = Request::post("/api/discrepancy").body(Body::from(body.clone())).unwrap();
                    let response = router.clone().oneshot(request).await.unwrap();
                    response.into_body().collect().await.unwrap().to_bytes().len()
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
