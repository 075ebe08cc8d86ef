//! The explorer: a local web page on the jaggies library, and the JSON API it talks to.
//!
//! # Design note
//!
//! *What.* `jaggies explore` serves one page with three linked views of a sample set: the pixel
//! (drag, add, delete samples; the worst half-plane shaded), the dual arrangement (lines, vertices
//! coloured by level, the witness's vertex), and a render of a half-plane edge with the pattern in
//! every pixel (and its per-pixel error). A teaching mode steps through the arrangement's
//! construction by zone walking. The page is plain HTML, CSS and JavaScript on canvases, embedded
//! in the binary ([`assets`]): no network access at run time, no build step, no framework.
//!
//! *How.* [`router`] is an axum router; every endpoint converts JSON, calls the library and
//! reports ([`api`]). Nothing is computed here that the library does not compute for the command
//! line and Python: the values, witnesses, levels and zone walks are the library's. Work runs on
//! tokio's blocking pool, so one slow request never stalls the others.
//!
//! *Streaming and cancelling* ([`jobs`]). Search and optimise answer with server-sent events:
//! progress about ten times a second, then the result. The work's [`jaggies::Progress`] reads a
//! flag that the response stream raises when it is dropped, which happens when the client stops
//! reading: the page's Stop button aborts the request, and closing the page closes the connection.
//! So a long job stops within one unit of work (a candidate set, an evaluation) of either.
//!
//! *Bad input* ([`body`]). Bodies are read up to [`MAX_BODY_BYTES`]; larger ones, malformed JSON,
//! unknown fields, coordinates outside `[0, 1]` and sets over the endpoint's limit ([`Limits`]) get
//! HTTP 400 with a JSON `{"error": message}`, the message the command line gives for the same
//! mistake. A panic in a handler becomes a 500 for that request only (tower-http's catch-panic), and
//! the server goes on.
//!
//! *Invariants.* The server binds where it is told ([`serve`]); the command line defaults to the
//! loopback address. Every response is a pure function of its request (seeds are explicit), so the
//! page, the tests and the command line agree bit for bit.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod api;
pub mod assets;
pub mod body;
pub mod jobs;

use axum::Router;
use std::future::Future;
use std::sync::atomic::AtomicUsize;
use std::sync::Arc;
use tokio::net::TcpListener;

/// The largest request body the API reads: 1 MB.
pub const MAX_BODY_BYTES: usize = 1 << 20;

/// The largest sets each kind of request takes, so that every answer stays interactive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Limits {
    /// Points for a discrepancy, another measure, a generator or an import.
    pub points: usize,
    /// Distinct points for the dual arrangement with its levels (`m(m−1)/2` vertices).
    pub arrangement: usize,
    /// Distinct points for the step-by-step construction (every zone walk's edges).
    pub construction: usize,
    /// Points per pixel for the render.
    pub render: usize,
    /// Candidate sets of one search.
    pub candidates: usize,
    /// Evaluations of one optimisation.
    pub evaluations: usize,
    /// Points of a search or an optimisation.
    pub search_points: usize,
}

/// The limits the explorer serves with (documented in the README and returned by `GET /api/info`).
pub const LIMITS: Limits = Limits {
    points: 4096,
    arrangement: 160,
    construction: 64,
    render: 1024,
    candidates: 100_000,
    evaluations: 2_000_000,
    search_points: 1024,
};

/// What every request handler shares.
#[derive(Clone, Debug, Default)]
pub struct State {
    /// Search and optimisation jobs running now (the tests check that Stop brings it to zero).
    pub running_jobs: Arc<AtomicUsize>,
}

/// The page and the API.
pub fn router() -> Router {
    api::routes(State::default())
}

/// Serves [`router`] on `listener` until `shutdown` completes.
pub async fn serve(listener: TcpListener, shutdown: impl Future<Output = ()> + Send + 'static) -> std::io::Result<()> {
    axum::serve(listener, router()).with_graceful_shutdown(shutdown).await
}
