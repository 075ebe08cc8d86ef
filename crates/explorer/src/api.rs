//! The JSON API: each endpoint converts its request, calls the library and reports.
//!
//! | endpoint | request | answer |
//! |---|---|---|
//! | `GET /api/info` | | generators, measures, [`crate::LIMITS`] |
//! | `POST /api/generate` | `kind`, `n`, `seed` | `points` |
//! | `POST /api/parse` | `text`, `name` | `points` (the text format; errors `name:line: message`) |
//! | `POST /api/best` | `n`, `measure` | the atlas's best known set: `points`, `value`, `exact`, `method` |
//! | `POST /api/discrepancy` | `points`, `measure` | `measured`, and `halfplane` with its witness's polygon, chord and dual vertex |
//! | `POST /api/arrangement` | `points` | dual `lines`, `vertices` with levels |
//! | `POST /api/construction` | `points` | per inserted line, the edges its zone walk visited |
//! | `POST /api/render` | `points`, `angle` | a half-plane edge rendered with the pattern, and the exact image |
//! | `POST /api/search` | `kind`, `n`, `candidates`, `seed`, `measure` | server-sent events ([`crate::jobs`]) |
//! | `POST /api/optimize` | `points`, `evaluations`, `seed`, `measure`, `symmetry` | server-sent events |
//! | `GET /api/jobs` | | `running`: searches and optimisations still computing |
//!
//! Points are `[x, y]` pairs of doubles, written and read back exactly (shortest round-trip text).
//! Every answer that has a value has the library's keys ([`jaggies`]'s `serde` feature): `n`,
//! `discrepancy`, `exact` (`"p/q"`), `witness`.

use crate::body::{bad_request, internal, sample_set, ApiError, Body};
use crate::{assets, jobs, State, LIMITS, MAX_BODY_BYTES};
use axum::extract::State as Shared;
use axum::http::{Method, Uri};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use jaggies::arrangement::{Arrangement, VertexKind, FRAME};
use jaggies::discrepancy::{Discrepancy, Through};
use jaggies::dual::crossing;
use jaggies::measures::{Measure, Measured};
use jaggies::predicates::orient2d;
use jaggies::sampling::{generate as generate_set, Kind};
use jaggies::search::{BestOf, Optimize};
use jaggies::{Point, Quiet, SampleSet, Sign};
use jaggies_render::reference::{analytic, errors};
use jaggies_render::render::{render as render_image, PixelPatterns, Settings};
use jaggies_render::scene::{Edge, Scene};
use serde::Deserialize;
use serde_json::{json, Value};
use std::sync::atomic::Ordering;

/// The page and every endpoint, sharing `state`.
pub fn routes(state: State) -> Router {
    Router::new()
        .route("/", get(assets::index))
        .route("/explorer.js", get(assets::script))
        .route("/explorer.css", get(assets::style))
        .route("/api/info", get(info))
        .route("/api/generate", post(generate))
        .route("/api/parse", post(parse))
        .route("/api/best", post(best))
        .route("/api/discrepancy", post(discrepancy))
        .route("/api/arrangement", post(arrangement))
        .route("/api/construction", post(construction))
        .route("/api/render", post(render))
        .route("/api/search", post(search))
        .route("/api/optimize", post(optimize))
        .route("/api/jobs", get(jobs))
        .fallback(not_found)
        .layer(tower_http::catch_panic::CatchPanicLayer::custom(panicked))
        .with_state(state)
}

/// A panic in a handler is a bug: this request gets a 500, the server goes on.
fn panicked(_: Box<dyn std::any::Any + Send + 'static>) -> Response {
    internal("internal error: the request's handler panicked").into_response()
}

async fn not_found(method: Method, uri: Uri) -> ApiError {
    ApiError {
        status: axum::http::StatusCode::NOT_FOUND,
        message: format!("no such endpoint: {method} {}", uri.path()),
    }
}

/// Runs `work` on the blocking pool (the library's work is CPU-bound).
async fn blocking<T: Send + 'static>(
    work: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(work)
        .await
        .unwrap_or_else(|_| Err(internal("internal error: the computation panicked")))
}

fn parse_name<T: std::str::FromStr>(field: &str, text: &str) -> Result<T, ApiError>
where
    T::Err: std::fmt::Display,
{
    text.parse().map_err(|e| bad_request(format!("{field}: {e}")))
}

fn measure_of(name: Option<&str>) -> Result<Measure, ApiError> {
    name.map_or(Ok(Measure::HalfPlane), |m| parse_name("measure", m))
}

fn points_json(points: &[Point]) -> Value {
    Value::Array(points.iter().map(|p| json!([p.x, p.y])).collect())
}

fn json_of(value: &impl serde::Serialize) -> Result<Value, ApiError> {
    serde_json::to_value(value).map_err(|e| internal(format!("internal error: cannot serialise the answer: {e}")))
}

async fn info() -> Json<Value> {
    Json(json!({
        "version": env!("CARGO_PKG_VERSION"),
        "kinds": Kind::NAMES,
        "measures": Measure::NAMES,
        "limits": LIMITS,
        "max_body_bytes": MAX_BODY_BYTES,
    }))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GenerateRequest {
    kind: String,
    n: usize,
    #[serde(default)]
    seed: u64,
}

async fn generate(Body(request): Body<GenerateRequest>) -> Result<Json<Value>, ApiError> {
    let kind: Kind = parse_name("kind", &request.kind)?;
    if request.n > LIMITS.points {
        return Err(bad_request(format!("n: {} points, over the explorer's limit of {}", request.n, LIMITS.points)));
    }
    let set = blocking(move || Ok(generate_set(kind, request.n, request.seed)?)).await?;
    Ok(Json(json!({ "points": points_json(set.points()) })))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BestRequest {
    n: usize,
    #[serde(default)]
    measure: Option<String>,
}

/// The atlas's entry (the copy built into the binary), as `jaggies best` prints it.
async fn best(Body(request): Body<BestRequest>) -> Result<Json<Value>, ApiError> {
    let measure = measure_of(request.measure.as_deref())?;
    let entry = jaggies_studies::atlas::embedded(measure, request.n)
        .ok_or_else(|| {
            bad_request(format!(
                "n: the atlas has no {measure} entry for n = {} (its sizes: {})",
                request.n,
                jaggies_studies::atlas::describe_sizes(&jaggies_studies::atlas::embedded_sizes(measure))
            ))
        })?
        .map_err(|e| internal(format!("internal error: the built-in atlas entry: {e}")))?;
    Ok(Json(json!({
        "points": points_json(&entry.points),
        "measure": measure.name(),
        "value": entry.value,
        "exact": entry.exact,
        "method": entry.method,
        "budget": entry.budget,
    })))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ParseRequest {
    text: String,
    #[serde(default)]
    name: Option<String>,
}

/// The text format, read by the library: the errors are the command line's, `name:line: message`.
async fn parse(Body(request): Body<ParseRequest>) -> Result<Json<Value>, ApiError> {
    let name = request.name.unwrap_or_else(|| "<text>".into());
    let set = jaggies::text::parse_points(&request.text).map_err(|e| match e.line {
        Some(line) => bad_request(format!("{name}:{line}: {}", e.message)),
        None => bad_request(format!("{name}: {}", e.message)),
    })?;
    if set.len() > LIMITS.points {
        return Err(bad_request(format!(
            "{name}: {} points, over the explorer's limit of {}",
            set.len(),
            LIMITS.points
        )));
    }
    Ok(Json(json!({ "points": points_json(set.points()) })))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointsRequest {
    points: Vec<[f64; 2]>,
    #[serde(default)]
    measure: Option<String>,
}

/// The half-plane result with what the views draw: the witness's part of the pixel, its chord,
/// and its dual vertex with the vertex's level.
fn halfplane_json(set: &SampleSet, d: &Discrepancy) -> Result<Value, ApiError> {
    let mut value = json_of(d)?;
    let [a, b] = d.witness.through;
    let (corners, polygon) = jaggies::construct::clip_pixel_left_of(a, b);
    let chord = jaggies::construct::line_in_pixel(a, b).map(|(u, v)| points_json(&[u, v]));
    // The primal line through a and b is the dual vertex a* ∩ b*, unless it is vertical (then
    // a* and b* are parallel and meet at infinity). Its level is the number of samples strictly
    // below the line, decided exactly; a → b runs left to right, so below is to its right.
    let dual = if a.x != b.x {
        let (mut level, mut on) = (0u32, 0u32);
        for &p in set.points() {
            match orient2d(a, b, p) {
                Sign::Negative => level += 1,
                Sign::Zero => on += 1,
                Sign::Positive => {}
            }
        }
        let vertex = crossing(a, b);
        json!({
            "vertex": [vertex.x, vertex.y],
            "level": level,
            "on": on,
            "of_samples": d.witness.kinds == [Through::Sample, Through::Sample],
        })
    } else {
        json!({ "vertex": null, "why": "the witness's line is vertical: its dual lines are parallel and meet at infinity" })
    };
    let object = value.as_object_mut().expect("a discrepancy serialises to an object");
    object.insert("polygon".into(), points_json(&polygon[..corners]));
    object.insert("chord".into(), chord.unwrap_or(Value::Null));
    object.insert("dual".into(), dual);
    Ok(value)
}

async fn discrepancy(Body(request): Body<PointsRequest>) -> Result<Json<Value>, ApiError> {
    let measure = measure_of(request.measure.as_deref())?;
    let set = sample_set(&request.points, LIMITS.points)?;
    let answer = blocking(move || {
        let start = std::time::Instant::now();
        let d = jaggies::discrepancy(&set);
        let measured = match measure {
            Measure::HalfPlane => Measured::HalfPlane(d),
            m => jaggies::measure(&set, m, &Default::default(), &Quiet)?,
        };
        Ok(json!({
            "measured": json_of(&measured)?,
            "halfplane": halfplane_json(&set, &d)?,
            "seconds": start.elapsed().as_secs_f64(),
        }))
    })
    .await?;
    Ok(Json(answer))
}

fn distinct_within(set: &SampleSet, limit: usize, what: &str) -> Result<(), ApiError> {
    let m = set.distinct_count();
    if m > limit {
        return Err(bad_request(format!(
            "points: {m} distinct points, over the explorer's limit of {limit} for {what}"
        )));
    }
    Ok(())
}

fn lines_json(a: &Arrangement) -> Value {
    let lines: Vec<Value> = a
        .lines()
        .iter()
        .zip(a.multiplicity())
        .map(|(p, &m)| json!({ "point": [p.x, p.y], "slope": p.x, "intercept": -p.y, "multiplicity": m }))
        .collect();
    Value::Array(lines)
}

/// The dual arrangement: its lines (`p*: y = px·x − py`, in the arrangement's order) and its
/// crossings with their levels (samples strictly below the primal line) and the lines through them.
async fn arrangement(Body(request): Body<PointsRequest>) -> Result<Json<Value>, ApiError> {
    if request.measure.is_some() {
        return Err(bad_request("measure: the arrangement does not take a measure"));
    }
    let set = sample_set(&request.points, LIMITS.points)?;
    distinct_within(&set, LIMITS.arrangement, "the arrangement")?;
    let answer = blocking(move || {
        let a = Arrangement::of(&set)?;
        let levels = a.levels();
        let lines = a.lines();
        let vertices: Vec<Value> = a
            .crossings()
            .filter_map(|v| match a.vertex_kind(v) {
                VertexKind::Crossing(i, j) => {
                    let at = crossing(lines[i as usize], lines[j as usize]);
                    Some(json!({ "at": [at.x, at.y], "level": levels.level(v), "on": levels.on(v), "lines": [i, j] }))
                }
                _ => None,
            })
            .collect();
        let (max_level, _) = levels.statistics(&a);
        let counts = a.counts();
        Ok(json!({
            "lines": lines_json(&a),
            "vertices": vertices,
            "max_level": max_level,
            "counts": { "lines": counts.lines, "vertices": counts.vertices, "edges": counts.edges, "faces": counts.faces },
        }))
    })
    .await?;
    Ok(Json(answer))
}

/// A vertex as the page draws it: a crossing's coordinates, or an end at infinity.
fn vertex_json(lines: &[Point], v: VertexKind) -> Value {
    match v {
        VertexKind::Crossing(i, j) => {
            let at = crossing(lines[i as usize], lines[j as usize]);
            json!([at.x, at.y])
        }
        VertexKind::LeftEnd(_) => json!("-inf"),
        VertexKind::RightEnd(_) => json!("+inf"),
    }
}

/// The zone theorem's bound on the edges of the zone of a line in an arrangement of `i` lines
/// (Chazelle, Guibas and Lee 1985; de Berg et al., *Computational Geometry*, Theorem 8.6: 6i).
pub const ZONE_EDGES_PER_LINE: u32 = 6;

/// The construction by zone walking: per inserted line, the half-edges its walk visited (edges of
/// the frame have `line: null`), against the zone theorem's bound.
async fn construction(Body(request): Body<PointsRequest>) -> Result<Json<Value>, ApiError> {
    if request.measure.is_some() {
        return Err(bad_request("measure: the construction does not take a measure"));
    }
    let set = sample_set(&request.points, LIMITS.points)?;
    distinct_within(&set, LIMITS.construction, "the step-by-step construction")?;
    let answer = blocking(move || {
        let c = Arrangement::construction(&set, 1 << 30, &Quiet)?;
        let lines = c.arrangement.lines();
        let steps: Vec<Value> = c
            .steps
            .iter()
            .enumerate()
            .map(|(k, step)| {
                let edges: Vec<Value> = step
                    .visited
                    .iter()
                    .map(|e| {
                        json!({
                            "line": if e.line == FRAME { Value::Null } else { json!(e.line) },
                            "from": vertex_json(lines, e.from),
                            "to": vertex_json(lines, e.to),
                        })
                    })
                    .collect();
                json!({ "line": k, "visits": step.visited.len(), "bound": ZONE_EDGES_PER_LINE * k as u32, "edges": edges })
            })
            .collect();
        Ok(json!({ "lines": lines_json(&c.arrangement), "steps": steps, "edges_per_line_bound": ZONE_EDGES_PER_LINE }))
    })
    .await?;
    Ok(Json(answer))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderRequest {
    points: Vec<[f64; 2]>,
    /// Degrees from vertical.
    #[serde(default = "default_angle")]
    angle: f64,
}

fn default_angle() -> f64 {
    10.0
}

/// The render's size in pixels (the page shows it at 4×).
pub const RENDER_SIZE: (usize, usize) = (64, 40);

/// A half-plane edge through the image's centre at `angle` degrees from vertical, rendered with
/// the pattern in every pixel, and the exact (analytic) image: `image`, `reference` and `error`
/// (image − reference) row by row from the top, with the RMSE and the largest error.
async fn render(Body(request): Body<RenderRequest>) -> Result<Json<Value>, ApiError> {
    if !request.angle.is_finite() || request.angle.abs() > 360.0 {
        return Err(bad_request(format!("angle: {} is not an angle in degrees between -360 and 360", request.angle)));
    }
    let set = sample_set(&request.points, LIMITS.render)?;
    let answer = blocking(move || {
        let (width, height) = RENDER_SIZE;
        let scene = Scene::halfplane(Edge::through_centre(width, height, request.angle));
        let settings = Settings { width, height, patterns: PixelPatterns::Same(set.points().to_vec()), threads: None };
        let image = render_image(&scene, &settings, &Quiet)?;
        let reference = analytic(&scene, width, height).ok_or_else(|| internal("internal error: no exact image"))?;
        let e = errors(&image, &reference);
        let values: Vec<f32> = image.pixels.iter().map(|p| p[0]).collect();
        let exact: Vec<f32> = reference.pixels.iter().map(|p| p[0]).collect();
        let error: Vec<f32> = values.iter().zip(&exact).map(|(v, r)| v - r).collect();
        Ok(json!({
            "width": width, "height": height, "angle": request.angle,
            "image": values, "reference": exact, "error": error,
            "rmse": e.rmse, "max": e.max,
        }))
    })
    .await?;
    Ok(Json(answer))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchRequest {
    kind: String,
    n: usize,
    candidates: usize,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    measure: Option<String>,
}

async fn search(Shared(state): Shared<State>, Body(request): Body<SearchRequest>) -> Result<Response, ApiError> {
    let kind: Kind = parse_name("kind", &request.kind)?;
    let measure = measure_of(request.measure.as_deref())?;
    if request.n > LIMITS.search_points {
        return Err(bad_request(format!(
            "n: {} points, over the explorer's limit of {}",
            request.n, LIMITS.search_points
        )));
    }
    if request.candidates > LIMITS.candidates {
        return Err(bad_request(format!(
            "candidates: {}, over the explorer's limit of {}",
            request.candidates, LIMITS.candidates
        )));
    }
    let search =
        BestOf { kind, n: request.n, candidates: request.candidates, seed: request.seed, threads: None, measure };
    // Refuse what the library would refuse before answering with a stream.
    jaggies::sampling::check_points(search.n)?;
    if search.candidates == 0 {
        return Err(bad_request("candidates: at least one candidate"));
    }
    Ok(jobs::stream(search.candidates as u64, &state.running_jobs, move |progress| json_of(&search.run(progress)?))
        .into_response())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizeRequest {
    points: Vec<[f64; 2]>,
    evaluations: usize,
    #[serde(default)]
    seed: u64,
    #[serde(default)]
    measure: Option<String>,
    /// `auto` (the default), `none`, `half-turn` or `quarter-turn`.
    #[serde(default)]
    symmetry: Option<String>,
    /// The most evaluations of the minimax refinement after the annealing (default
    /// [`jaggies::search::REFINEMENT`]; 0 for none).
    #[serde(default)]
    refinement: Option<usize>,
}

async fn optimize(Shared(state): Shared<State>, Body(request): Body<OptimizeRequest>) -> Result<Response, ApiError> {
    let measure = measure_of(request.measure.as_deref())?;
    let set = sample_set(&request.points, LIMITS.search_points)?;
    if request.evaluations == 0 || request.evaluations > LIMITS.evaluations {
        return Err(bad_request(format!(
            "evaluations: {}, but 1 to {} are allowed",
            request.evaluations, LIMITS.evaluations
        )));
    }
    let symmetry = match request.symmetry.as_deref() {
        None => jaggies::search::Symmetry::Auto,
        Some(name) => name.parse().map_err(|e: jaggies::Error| bad_request(e.to_string()))?,
    };
    let refinement = request.refinement.unwrap_or(jaggies::search::REFINEMENT);
    if refinement > LIMITS.evaluations {
        return Err(bad_request(format!("refinement: {refinement}, but 0 to {} are allowed", LIMITS.evaluations)));
    }
    let optimize =
        Optimize { evaluations: request.evaluations, seed: request.seed, threads: None, measure, symmetry, refinement };
    // Refused here, with a 400, rather than in the job's stream.
    optimize.check(set.len()).map_err(|e| bad_request(e.to_string()))?;
    let units = optimize.evaluations + if measure == Measure::HalfPlane { refinement } else { 0 };
    Ok(jobs::stream(units as u64, &state.running_jobs, move |progress| json_of(&optimize.run(&set, progress)?))
        .into_response())
}

async fn jobs(Shared(state): Shared<State>) -> Json<Value> {
    Json(json!({ "running": state.running_jobs.load(Ordering::SeqCst) }))
}
