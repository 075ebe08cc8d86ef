//! The explorer's API, endpoint by endpoint, against independent computations: the shared test
//! vectors' exact values, the brute-force algorithm, direct counts of levels and of pixel
//! coverage, and every bad input the API must refuse with HTTP 400.

use axum::body::Body as RequestBody;
use axum::http::{Request, StatusCode};
use http_body_util::BodyExt;
use jaggies::discrepancy::{discrepancy_with, Algorithm, Options};
use jaggies::measures::Measure;
use jaggies::predicates::orient2d;
use jaggies::sampling::{generate, Kind};
use jaggies::{Point, Quiet, SampleSet, Sign};
use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};
use tower::ServiceExt;

async fn call(method: &str, path: &str, body: String) -> (StatusCode, Vec<u8>) {
    let request = Request::builder()
        .method(method)
        .uri(path)
        .header("content-type", "application/json")
        .body(RequestBody::from(body))
        .unwrap();
    let response = jaggies_explorer::router().oneshot(request).await.unwrap();
    let status = response.status();
    (status, response.into_body().collect().await.unwrap().to_bytes().to_vec())
}

async fn post(path: &str, body: &Value) -> (StatusCode, Value) {
    let (status, bytes) = call("POST", path, body.to_string()).await;
    (status, serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("{path}: not JSON ({e}): {bytes:?}")))
}

async fn ok(path: &str, body: &Value) -> Value {
    let (status, answer) = post(path, body).await;
    assert_eq!(status, StatusCode::OK, "{path}: {answer}");
    answer
}

fn points_of(value: &Value) -> Vec<Point> {
    value.as_array().unwrap().iter().map(|p| Point::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap())).collect()
}

fn as_json(points: &[Point]) -> Value {
    Value::Array(points.iter().map(|p| json!([p.x, p.y])).collect())
}

fn vectors() -> Vec<(String, Vec<Point>, String)> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../jaggies/tests/data/halfplane-public.json");
    let data: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    data["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (c["name"].as_str().unwrap().to_string(), points_of(&c["points"]), c["exact"].as_str().unwrap().to_string())
        })
        .collect()
}

/// Server-sent events of a body: (event, data) pairs.
fn events(body: &[u8]) -> Vec<(String, Value)> {
    let text = String::from_utf8(body.to_vec()).unwrap();
    text.split("\n\n")
        .filter_map(|block| {
            let mut event = None;
            let mut data = String::new();
            for line in block.lines() {
                if let Some(e) = line.strip_prefix("event:") {
                    event = Some(e.trim().to_string());
                } else if let Some(d) = line.strip_prefix("data:") {
                    data.push_str(d.trim());
                }
            }
            Some((event?, serde_json::from_str(&data).unwrap()))
        })
        .collect()
}

#[tokio::test]
async fn the_page_and_its_scripts_come_from_the_binary_with_nothing_from_elsewhere() {
    for (path, kind, must_hold) in [
        ("/", "text/html", r#"<script src="/explorer.js""#),
        ("/explorer.js", "text/javascript", "/api/discrepancy"),
        ("/explorer.css", "text/css", "#toolbar"),
    ] {
        let request = Request::builder().uri(path).body(RequestBody::empty()).unwrap();
        let response = jaggies_explorer::router().oneshot(request).await.unwrap();
        assert_eq!(response.status(), StatusCode::OK, "{path}");
        assert!(response.headers()["content-type"].to_str().unwrap().starts_with(kind), "{path}");
        let text = String::from_utf8(response.into_body().collect().await.unwrap().to_bytes().to_vec()).unwrap();
        assert!(text.contains(must_hold), "{path} lacks {must_hold}");
        // No CDN, no remote font, no absolute URL: the page works offline.
        for remote in ["http://", "https://", "//cdn", "@import"] {
            assert!(!text.contains(remote), "{path} refers to {remote}");
        }
    }
}

#[tokio::test]
async fn info_lists_the_library_generators_measures_and_limits() {
    let (status, bytes) = call("GET", "/api/info", String::new()).await;
    assert_eq!(status, StatusCode::OK);
    let info: Value = serde_json::from_slice(&bytes).unwrap();
    let names = |key: &str| -> Vec<String> {
        info[key].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect()
    };
    assert_eq!(names("kinds"), Kind::NAMES);
    assert_eq!(names("measures"), Measure::NAMES);
    assert_eq!(info["limits"]["points"], jaggies_explorer::LIMITS.points);
    assert_eq!(info["max_body_bytes"], 1 << 20);
}

#[tokio::test]
async fn generated_sets_are_the_library_sets_bit_for_bit() {
    for kind in Kind::ALL {
        for (n, seed) in [(1, 0), (16, 3), (37, 11)] {
            let answer = ok("/api/generate", &json!({ "kind": kind.name(), "n": n, "seed": seed })).await;
            let expected = generate(kind, n, seed).unwrap();
            assert_eq!(points_of(&answer["points"]), expected.points(), "{kind} n = {n} seed = {seed}");
        }
    }
}

#[tokio::test]
async fn discrepancy_equals_the_shared_vectors_exact_values_and_the_brute_force() {
    let brute = Options { algorithm: Algorithm::Brute, ..Options::default() };
    for (name, points, exact) in vectors() {
        let answer = ok("/api/discrepancy", &json!({ "points": as_json(&points) })).await;
        let h = &answer["halfplane"];
        assert_eq!(h["exact"], exact, "{name}");
        assert_eq!(answer["measured"]["exact"], exact, "{name}");
        let oracle = discrepancy_with(&SampleSet::new(points.clone()).unwrap(), &brute, &Quiet).unwrap();
        assert_eq!(h["discrepancy"].as_f64().unwrap().to_bits(), oracle.value.to_bits(), "{name}");
        let through = points_of(&h["witness"]["through"]);
        assert_eq!(through, oracle.witness.through, "{name}: the witness");
        // The witness's dual vertex: the crossing of its two points' dual lines, at the level of
        // the samples strictly below its line, counted here directly.
        let [a, b] = [through[0], through[1]];
        if a.x != b.x {
            let vertex = points_of(&json!([h["dual"]["vertex"]]))[0];
            let slope = (b.y - a.y) / (b.x - a.x);
            assert!((vertex.x - slope).abs() <= 1e-9 * slope.abs().max(1.0), "{name}: {vertex:?} vs slope {slope}");
            assert!((vertex.y - (a.x * slope - a.y)).abs() <= 1e-9 * vertex.y.abs().max(1.0), "{name}");
            let below = points.iter().filter(|&&p| orient2d(a, b, p) == Sign::Negative).count();
            assert_eq!(h["dual"]["level"], below, "{name}");
        } else {
            assert!(h["dual"]["vertex"].is_null(), "{name}: a vertical line has no dual vertex");
        }
    }
}

#[tokio::test]
async fn every_measure_is_the_library_value() {
    let set = generate(Kind::Halton, 24, 0).unwrap();
    for measure in Measure::ALL {
        let answer =
            ok("/api/discrepancy", &json!({ "points": as_json(set.points()), "measure": measure.name() })).await;
        let expected = jaggies::measure(&set, measure, &Options::default(), &Quiet).unwrap();
        assert_eq!(answer["measured"]["measure"], measure.name());
        assert_eq!(
            answer["measured"]["discrepancy"].as_f64().unwrap().to_bits(),
            expected.value().to_bits(),
            "{measure}"
        );
    }
}

/// The witness's vertex is a vertex of the arrangement, at the level the arrangement gives it.
#[tokio::test]
async fn the_witness_vertex_is_in_the_arrangement_at_its_level() {
    for (kind, n) in [(Kind::Random, 12), (Kind::Jittered, 16), (Kind::Sobol, 32)] {
        let set = generate(kind, n, 5).unwrap();
        let d = ok("/api/discrepancy", &json!({ "points": as_json(set.points()) })).await;
        let a = ok("/api/arrangement", &json!({ "points": as_json(set.points()) })).await;
        let dual = &d["halfplane"]["dual"];
        if !dual["of_samples"].as_bool().unwrap() {
            continue;
        }
        let through = points_of(&d["halfplane"]["witness"]["through"]);
        let lines = a["lines"].as_array().unwrap();
        let index = |p: Point| lines.iter().position(|l| points_of(&json!([l["point"]]))[0] == p).unwrap() as u64;
        let mut wanted = [index(through[0]), index(through[1])];
        wanted.sort();
        let vertex = a["vertices"]
            .as_array()
            .unwrap()
            .iter()
            .find(|v| {
                let mut l = [v["lines"][0].as_u64().unwrap(), v["lines"][1].as_u64().unwrap()];
                l.sort();
                l == wanted
            })
            .unwrap_or_else(|| panic!("{kind}: no vertex of lines {wanted:?}"));
        assert_eq!(vertex["level"], dual["level"], "{kind}");
        assert_eq!(vertex["at"], dual["vertex"], "{kind}");
    }
}

#[tokio::test]
async fn arrangement_vertices_and_levels_match_pairwise_brute_force() {
    let mut cases = vec![("grid 4x4", generate(Kind::Grid, 16, 0).unwrap())];
    cases.push(("random 20", generate(Kind::Random, 20, 2).unwrap()));
    cases.push(("hammersley 16", generate(Kind::Hammersley, 16, 0).unwrap()));
    for (name, set) in cases {
        let a = ok("/api/arrangement", &json!({ "points": as_json(set.points()) })).await;
        // Brute force: the distinct primal lines through two or more samples that are not vertical,
        // each a vertex; its level counted directly.
        let points = set.points();
        let mut lines: Vec<(Point, Point)> = Vec::new();
        for i in 0..points.len() {
            for j in i + 1..points.len() {
                let (p, q) = (points[i], points[j]);
                if p.x == q.x {
                    continue;
                }
                let known =
                    lines.iter().any(|&(a, b)| orient2d(a, b, p) == Sign::Zero && orient2d(a, b, q) == Sign::Zero);
                if !known {
                    lines.push(if p.x < q.x { (p, q) } else { (q, p) });
                }
            }
        }
        let vertices = a["vertices"].as_array().unwrap();
        assert_eq!(vertices.len(), lines.len(), "{name}: vertices");
        assert_eq!(a["counts"]["vertices"], lines.len(), "{name}");
        let mut levels_expected: Vec<usize> = lines
            .iter()
            .map(|&(p, q)| points.iter().filter(|&&r| orient2d(p, q, r) == Sign::Negative).count())
            .collect();
        let mut levels: Vec<usize> = vertices.iter().map(|v| v["level"].as_u64().unwrap() as usize).collect();
        levels_expected.sort();
        levels.sort();
        assert_eq!(levels, levels_expected, "{name}: levels");
    }
}

#[tokio::test]
async fn each_zone_walk_meets_every_earlier_line_it_crosses() {
    for (kind, n) in [(Kind::Random, 15), (Kind::Grid, 16), (Kind::Halton, 20)] {
        let set = generate(kind, n, 9).unwrap();
        let c = ok("/api/construction", &json!({ "points": as_json(set.points()) })).await;
        let lines =
            points_of(&Value::Array(c["lines"].as_array().unwrap().iter().map(|l| l["point"].clone()).collect()));
        let steps = c["steps"].as_array().unwrap();
        assert_eq!(steps.len(), lines.len());
        for (k, step) in steps.iter().enumerate() {
            let edges = step["edges"].as_array().unwrap();
            assert_eq!(step["visits"], edges.len(), "{kind} step {k}");
            // The new line crosses every earlier line of another slope (another x): its walk
            // leaves a face through an edge on that line, or through a vertex on it.
            for (j, earlier) in lines[..k].iter().enumerate() {
                if earlier.x == lines[k].x {
                    continue;
                }
                assert!(edges.iter().any(|e| e["line"] == j), "{kind}: step {k} never met line {j}");
            }
            // Only earlier lines and the frame are walked, and at a vertex the walk turns around,
            // the line's own edge just made there.
            assert!(edges.iter().all(|e| e["line"].is_null() || e["line"].as_u64().unwrap() <= k as u64));
            assert!(step["visits"].as_u64().unwrap() <= 12 * k.max(1) as u64, "{kind} step {k}: a long walk");
        }
    }
}

/// Each rendered pixel is the fraction of its samples left of the edge, recounted here, and its
/// error against the exact coverage never exceeds the pattern's half-plane discrepancy.
#[tokio::test]
async fn render_pixels_are_sample_fractions_and_their_errors_stay_within_d() {
    for (kind, n, angle) in [(Kind::Jittered, 16, 10.0), (Kind::Grid, 9, 30.0), (Kind::Sobol, 32, -63.5)] {
        let set = generate(kind, n, 4).unwrap();
        let r = ok("/api/render", &json!({ "points": as_json(set.points()), "angle": angle })).await;
        let d = ok("/api/discrepancy", &json!({ "points": as_json(set.points()) })).await["halfplane"]["discrepancy"]
            .as_f64()
            .unwrap();
        let (width, height) = (r["width"].as_u64().unwrap() as usize, r["height"].as_u64().unwrap() as usize);
        let theta = f64::to_radians(angle);
        let (a, b) = (theta.cos(), -theta.sin());
        let c = a * width as f64 / 2.0 + b * height as f64 / 2.0;
        let image = r["image"].as_array().unwrap();
        let error = r["error"].as_array().unwrap();
        let mut largest = 0.0f64;
        for j in 0..height {
            for i in 0..width {
                let k = j * width + i;
                let inside = set.points().iter().filter(|p| a * (i as f64 + p.x) + b * (j as f64 + p.y) <= c).count();
                let fraction = inside as f64 / n as f64;
                assert!((image[k].as_f64().unwrap() - fraction).abs() < 1e-6, "{kind}: pixel ({i}, {j})");
                let exact = jaggies_render::reference::halfplane_coverage(a, b, c, i, j);
                let e = error[k].as_f64().unwrap();
                assert!((e - (fraction - exact)).abs() < 1e-6, "{kind}: error at ({i}, {j})");
                largest = largest.max(e.abs());
            }
        }
        assert!(largest <= d + 1e-6, "{kind}: a pixel error {largest} above D = {d}");
        assert!(largest > 0.0, "{kind}: an edge with no error at all");
        assert!((r["max"].as_f64().unwrap() - largest).abs() < 1e-6);
    }
}

#[tokio::test]
async fn search_and_optimise_stream_progress_then_the_exact_result() {
    let (status, body) =
        call("POST", "/api/search", json!({ "kind": "jittered", "n": 16, "candidates": 300, "seed": 4 }).to_string())
            .await;
    assert_eq!(status, StatusCode::OK);
    let stream = events(&body);
    let (last, result) = stream.last().unwrap();
    assert_eq!(last, "result", "{stream:?}");
    assert!(stream[..stream.len() - 1].iter().all(|(e, _)| e == "progress"));
    let points = points_of(&result["points"]);
    let oracle = discrepancy_with(
        &SampleSet::new(points.clone()).unwrap(),
        &Options { algorithm: Algorithm::Brute, ..Options::default() },
        &Quiet,
    )
    .unwrap();
    assert_eq!(result["discrepancy"].as_f64().unwrap().to_bits(), oracle.value.to_bits());
    assert_eq!(result["evaluations"], 300);
    // The best of the same 300 candidates, drawn here: the search's value is the least of them.
    let least = (0..300)
        .map(|k| {
            jaggies::discrepancy(&generate(Kind::Jittered, 16, jaggies::search::candidate_seed(4, k)).unwrap()).value
        })
        .fold(f64::INFINITY, f64::min);
    assert_eq!(result["discrepancy"].as_f64().unwrap(), least);

    let start = generate(Kind::Random, 12, 1).unwrap();
    let before = jaggies::discrepancy(&start).value;
    let (status, body) = call(
        "POST",
        "/api/optimize",
        json!({ "points": as_json(start.points()), "evaluations": 500, "seed": 2 }).to_string(),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    let (last, result) = events(&body).pop().unwrap();
    assert_eq!(last, "result");
    let improved = SampleSet::new(points_of(&result["points"])).unwrap();
    let value = discrepancy_with(&improved, &Options { algorithm: Algorithm::Brute, ..Options::default() }, &Quiet)
        .unwrap()
        .value;
    assert_eq!(result["discrepancy"].as_f64().unwrap(), value);
    assert!(value < before, "optimising made {before} into {value}");

    // A symmetry the set cannot have, or one the measure does not keep, is a 400 that names it,
    // before any job starts.
    for (request, needle) in [
        (json!({ "points": as_json(start.points()), "evaluations": 50, "symmetry": "sideways" }), "unknown symmetry"),
        (json!({ "points": as_json(&start.points()[..10]), "evaluations": 50, "symmetry": "quarter-turn" }), "n mod 4"),
        (
            json!({ "points": as_json(start.points()), "evaluations": 50, "symmetry": "half-turn", "measure": "star" }),
            "rotations",
        ),
        (json!({ "points": as_json(start.points()), "evaluations": 50, "refinement": 1_000_000_000 }), "refinement"),
        (json!({ "points": as_json(start.points()), "evaluations": 50, "refinement": -1 }), "refinement"),
    ] {
        let (status, body) = call("POST", "/api/optimize", request.to_string()).await;
        let body = String::from_utf8_lossy(&body);
        assert_eq!(status, StatusCode::BAD_REQUEST, "{body}");
        assert!(body.contains(needle), "{body}");
    }
}

// ------------------------------------------------------------------ a real server over TCP

async fn start_server() -> SocketAddr {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let address = listener.local_addr().unwrap();
    tokio::spawn(jaggies_explorer::serve(listener, std::future::pending()));
    address
}

/// Sends raw bytes and reads one answer: its head, then its body by `Content-Length`, or to the
/// end when the server closes. `half_close` tells the server nothing more is coming, for
/// requests cut short (which would otherwise wait for the rest).
fn send(address: SocketAddr, raw: &[u8], half_close: bool) -> String {
    let mut stream = TcpStream::connect(address).unwrap();
    stream.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    let _ = stream.write_all(raw);
    if half_close {
        let _ = stream.shutdown(std::net::Shutdown::Write);
    }
    let mut answer = Vec::new();
    let mut buffer = [0u8; 65536];
    loop {
        let text = String::from_utf8_lossy(&answer).into_owned();
        if let Some(head_end) = text.find("\r\n\r\n") {
            let length = text[..head_end].lines().find_map(|l| {
                l.to_ascii_lowercase().strip_prefix("content-length:").map(|v| v.trim().parse::<usize>().unwrap())
            });
            if length.is_some_and(|length| answer.len() >= head_end + 4 + length) {
                return text;
            }
        }
        match stream.read(&mut buffer) {
            Ok(0) | Err(_) => return text,
            Ok(k) => answer.extend_from_slice(&buffer[..k]),
        }
    }
}

fn exchange(address: SocketAddr, raw: &[u8]) -> String {
    send(address, raw, false)
}

fn request(method: &str, path: &str, body: &str) -> Vec<u8> {
    format!(
        "{method} {path} HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .into_bytes()
}

fn status_of(answer: &str) -> u16 {
    answer.split_whitespace().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0)
}

fn json_body(answer: &str) -> Value {
    let body = answer.split("\r\n\r\n").nth(1).unwrap_or("");
    serde_json::from_str(body).unwrap_or_else(|e| panic!("not JSON ({e}): {answer}"))
}

fn running_jobs(address: SocketAddr) -> u64 {
    json_body(&exchange(address, &request("GET", "/api/jobs", "")))["running"].as_u64().unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_job_stops_when_its_client_goes_away() {
    let address = start_server().await;
    let set = generate(Kind::Random, 64, 3).unwrap();
    let body = json!({ "points": as_json(set.points()), "evaluations": 2_000_000, "seed": 1 }).to_string();
    let handle = tokio::task::spawn_blocking(move || {
        let mut stream = TcpStream::connect(address).unwrap();
        stream.write_all(&request("POST", "/api/optimize", &body)).unwrap();
        // Read until the first progress event, then hang up (what closing the page does).
        let mut seen = Vec::new();
        let mut buffer = [0u8; 4096];
        while !String::from_utf8_lossy(&seen).contains("event: progress") {
            let k = stream.read(&mut buffer).unwrap();
            assert!(k > 0, "the stream ended early: {}", String::from_utf8_lossy(&seen));
            seen.extend_from_slice(&buffer[..k]);
        }
        assert_eq!(running_jobs(address), 1, "the optimisation is running");
        drop(stream);
        // Two million evaluations take minutes; a stopped job ends within one evaluation.
        let start = Instant::now();
        while running_jobs(address) != 0 {
            assert!(start.elapsed() < Duration::from_secs(10), "the job still runs 10 s after its client left");
            std::thread::sleep(Duration::from_millis(20));
        }
        start.elapsed()
    });
    let stopped_after = handle.await.unwrap();
    println!("the job stopped {:.0} ms after its client left", stopped_after.as_secs_f64() * 1e3);
}

/// Every refusal: HTTP 400 with a JSON message that says what and where.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_requests_get_400_and_a_message_that_names_the_mistake() {
    let address = start_server().await;
    let many: Vec<[f64; 2]> = (0..5000).map(|i| [i as f64 / 5000.0, 0.5]).collect();
    let grid200 = as_json(generate(Kind::Random, 200, 0).unwrap().points());
    let grid100 = as_json(generate(Kind::Random, 100, 0).unwrap().points());
    let cases: Vec<(&str, String, &str)> = vec![
        ("/api/discrepancy", "{\"points\": [[0.5, 0.5]".into(), "request body: EOF while parsing"),
        ("/api/discrepancy", "?not json".into(), "request body: expected value at line 1 column 1"),
        ("/api/discrepancy", "".into(), "the request body is empty"),
        (
            "/api/discrepancy",
            json!({ "points": [[0.5, 0.5], [1.5, 0.2]] }).to_string(),
            "points: point 2: x = 1.5 is outside the pixel [0, 1]",
        ),
        (
            "/api/discrepancy",
            json!({ "points": [[0.5, -0.25]] }).to_string(),
            "points: point 1: y = -0.25 is outside the pixel [0, 1]",
        ),
        ("/api/discrepancy", json!({ "points": [] }).to_string(), "points: the sample set is empty"),
        ("/api/discrepancy", json!({ "points": [[0.5]] }).to_string(), "request body: points[0]: invalid length 1"),
        ("/api/discrepancy", "{\"points\": [[0.5, 1e999]]}".into(), "request body: number out of range"),
        (
            "/api/discrepancy",
            json!({ "points": [[0.5, 0.5]], "measure": "nope" }).to_string(),
            "measure: unknown measure 'nope'",
        ),
        (
            "/api/discrepancy",
            json!({ "points": [[0.5, 0.5]], "pionts": 1 }).to_string(),
            "request body: pionts: unknown field `pionts`",
        ),
        (
            "/api/discrepancy",
            json!({ "points": many }).to_string(),
            "points: 5000 points, over the explorer's limit of 4096",
        ),
        (
            "/api/arrangement",
            json!({ "points": grid200 }).to_string(),
            "points: 200 distinct points, over the explorer's limit of 160",
        ),
        (
            "/api/construction",
            json!({ "points": grid100 }).to_string(),
            "points: 100 distinct points, over the explorer's limit of 64",
        ),
        ("/api/generate", json!({ "kind": "grdi", "n": 4 }).to_string(), "kind: unknown pattern 'grdi'"),
        ("/api/generate", json!({ "kind": "grid", "n": 0 }).to_string(), "n: a pattern has at least one point"),
        (
            "/api/generate",
            json!({ "kind": "grid", "n": 5000 }).to_string(),
            "n: 5000 points, over the explorer's limit",
        ),
        (
            "/api/generate",
            json!({ "kind": "grid", "n": -1 }).to_string(),
            "request body: n: invalid value: integer `-1`",
        ),
        (
            "/api/parse",
            json!({ "text": "0.5 0.5\n1.5 0.2\n", "name": "bad.txt" }).to_string(),
            "bad.txt:2: x = 1.5 is outside the pixel [0, 1]",
        ),
        ("/api/parse", json!({ "text": "# nothing\n", "name": "empty.txt" }).to_string(), "empty.txt: no points"),
        ("/api/render", json!({ "points": [[0.5, 0.5]], "angle": 1000 }).to_string(), "angle: 1000 is not an angle"),
        (
            "/api/search",
            json!({ "kind": "jittered", "n": 16, "candidates": 0 }).to_string(),
            "candidates: at least one candidate",
        ),
        (
            "/api/search",
            json!({ "kind": "jittered", "n": 16, "candidates": 1_000_000 }).to_string(),
            "candidates: 1000000, over the explorer's limit",
        ),
        (
            "/api/optimize",
            json!({ "points": [[0.5, 0.5]], "evaluations": 0 }).to_string(),
            "evaluations: 0, but 1 to 2000000 are allowed",
        ),
        (
            "/api/optimize",
            json!({ "points": [[2.0, 0.5]], "evaluations": 10 }).to_string(),
            "points: point 1: x = 2 is outside the pixel [0, 1]",
        ),
    ];
    for (path, body, message) in cases {
        let answer =
            tokio::task::spawn_blocking(move || exchange(address, &request("POST", path, &body))).await.unwrap();
        assert_eq!(status_of(&answer), 400, "{path}: {answer}");
        let error = json_body(&answer)["error"].as_str().unwrap().to_string();
        assert!(error.starts_with(message), "{path}: '{error}' does not start with '{message}'");
    }
    // Over 1 MB: refused by its declared length, and, sent in chunks without one, as it passes 1 MB.
    let big = format!("{{\"points\": [{}[0.5, 0.5]]}}", "[0.5, 0.5], ".repeat(100_000));
    let answer = tokio::task::spawn_blocking({
        let big = big.clone();
        move || exchange(address, &request("POST", "/api/discrepancy", &big))
    })
    .await
    .unwrap();
    assert_eq!(status_of(&answer), 400, "{answer}");
    assert!(json_body(&answer)["error"].as_str().unwrap().contains("over the limit of 1048576 bytes (1 MB)"));
    let answer = tokio::task::spawn_blocking(move || {
        let mut raw = b"POST /api/discrepancy HTTP/1.1\r\nHost: localhost\r\nTransfer-Encoding: chunked\r\nConnection: close\r\n\r\n".to_vec();
        for chunk in big.as_bytes().chunks(65536) {
            raw.extend_from_slice(format!("{:x}\r\n", chunk.len()).as_bytes());
            raw.extend_from_slice(chunk);
            raw.extend_from_slice(b"\r\n");
        }
        raw.extend_from_slice(b"0\r\n\r\n");
        exchange(address, &raw)
    })
    .await
    .unwrap();
    assert_eq!(status_of(&answer), 400, "{answer}");
    let unknown =
        tokio::task::spawn_blocking(move || exchange(address, &request("GET", "/api/nothing", ""))).await.unwrap();
    assert_eq!(status_of(&unknown), 404);
    assert_eq!(json_body(&unknown)["error"], "no such endpoint: GET /api/nothing");
}

/// A thousand malformed requests of every kind, from four clients at once; then the server still
/// answers a good request with the exact value.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_server_survives_a_burst_of_a_thousand_malformed_requests() {
    let address = start_server().await;
    let malformed: Vec<Vec<u8>> = vec![
        request("POST", "/api/discrepancy", "{\"points\": [[0.5, 0.5]"),
        request("POST", "/api/discrepancy", "{\"points\": [[0.5, 7]]}"),
        request("POST", "/api/discrepancy", "[1, 2, 3]"),
        request("POST", "/api/arrangement", "{\"points\": \"none\"}"),
        request("POST", "/api/optimize", "{\"points\": [[0.5, 0.5]], \"evaluations\": -3}"),
        request("POST", "/api/search", "{\"kind\": \"\\u0000\", \"n\": 1, \"candidates\": 1}"),
        request("POST", "/api/render", "{\"points\": [[0.5, 0.5]], \"angle\": \"steep\"}"),
        request("POST", "/api/parse", "{\"text\": \"1 2 3\\nx\"}"),
        b"GARBAGE / HTTP/1.1\r\n\r\n".to_vec(),
        b"POST /api/discrepancy HTTP/1.1\r\nContent-Length: 99999999999\r\n\r\n{".to_vec(),
        b"\xff\xfe\x00 binary \r\n\r\n".to_vec(),
        // Cut short: the client goes away in the middle of the body.
        b"POST /api/discrepancy HTTP/1.1\r\nContent-Length: 50\r\nConnection: close\r\n\r\n{\"points\"".to_vec(),
    ];
    let clients: Vec<_> = (0..4)
        .map(|c| {
            let malformed = malformed.clone();
            std::thread::spawn(move || {
                let mut answered = 0;
                for k in 0..250 {
                    let raw = &malformed[(c * 250 + k) % malformed.len()];
                    let cut_short = raw.ends_with(b"{\"points\"");
                    let answer = send(address, raw, cut_short);
                    let status = status_of(&answer);
                    // A reply, when there is one, is a refusal, never a success or a server error.
                    assert!(status == 0 || (400..500).contains(&status), "{status}: {answer}");
                    answered += usize::from(status != 0);
                }
                answered
            })
        })
        .collect();
    let answered: usize = clients.into_iter().map(|c| c.join().unwrap()).sum();
    println!("{answered} of 1000 malformed requests answered with a 4xx; the rest closed");
    assert!(answered >= 800, "only {answered} of 1000 malformed requests got an answer");
    let set = generate(Kind::Hammersley, 16, 0).unwrap();
    let good = json!({ "points": as_json(set.points()) }).to_string();
    let answer = tokio::task::spawn_blocking(move || exchange(address, &request("POST", "/api/discrepancy", &good)))
        .await
        .unwrap();
    assert_eq!(status_of(&answer), 200, "{answer}");
    assert_eq!(json_body(&answer)["halfplane"]["exact"], "95/512");
}

#[tokio::test]
async fn best_is_the_atlas_file() {
    for (measure, n) in [("halfplane", 16usize), ("halfplane", 256), ("star", 9), ("random-edge", 64)] {
        let answer = ok("/api/best", &json!({ "n": n, "measure": measure })).await;
        let path = format!("{}/../../atlas/{measure}/n{n:03}.txt", env!("CARGO_MANIFEST_DIR"));
        let file = jaggies::atlas::Entry::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
        assert_eq!(points_of(&answer["points"]), file.points, "{measure} {n}");
        assert_eq!(answer["value"].as_f64().unwrap(), file.value);
        // And the value is the exact discrepancy of those points, computed here.
        let set = SampleSet::new(file.points.clone()).unwrap();
        let m: Measure = measure.parse().unwrap();
        assert_eq!(jaggies::measure(&set, m, &Options::default(), &Quiet).unwrap().value(), file.value);
    }
    let (status, answer) = post("/api/best", &json!({ "n": 65 })).await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
    assert!(answer["error"].as_str().unwrap().starts_with("n: the atlas has no halfplane entry for n = 65"));
}
