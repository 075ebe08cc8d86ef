//! Long jobs (search, optimise) as server-sent event streams that stop when nobody listens.
//!
//! A job runs on tokio's blocking pool with a [`jaggies::Progress`] that counts the units done
//! and reads a cancellation flag. The response is a stream of events:
//! - `progress`: `{"done": units, "total": units}`, about ten times a second;
//! - then one `result` (the library's serialised result) or one `error` (`{"error": message}`).
//!
//! The stream owns a guard that raises the flag when it is dropped: when the client aborts the
//! request or closes the page, hyper drops the response body, the work's next progress report
//! returns `false`, and the library stops with `Cancelled` within one unit of work. The job
//! counter of [`crate::State`] falls when the work itself has returned, not when the stream ends,
//! so it tells whether the computation is still running.

use crate::body::ApiError;
use axum::response::sse::{Event, KeepAlive, Sse};
use futures_util::stream::{self, Stream};
use std::convert::Infallible;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// How often progress is sent.
const PROGRESS_INTERVAL: Duration = Duration::from_millis(100);

/// What a running job shares with its stream.
struct Shared {
    done: AtomicU64,
    cancelled: AtomicBool,
}

/// Raises the cancellation flag when the response stream is dropped.
struct CancelOnDrop(Arc<Shared>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.cancelled.store(true, Ordering::Relaxed);
    }
}

/// Counts a job as running while it lives.
struct Running(Arc<AtomicUsize>);

impl Running {
    fn start(counter: &Arc<AtomicUsize>) -> Running {
        counter.fetch_add(1, Ordering::SeqCst);
        Running(counter.clone())
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Where a stream is: still running (with the job's answer to come) or finished.
enum Phase {
    Running(tokio::sync::oneshot::Receiver<Result<serde_json::Value, ApiError>>, tokio::time::Interval),
    Done,
}

/// Runs `work` (given a progress that counts and may cancel) with `total` units, as an event
/// stream. `running` counts the jobs in progress.
pub fn stream<F>(total: u64, running: &Arc<AtomicUsize>, work: F) -> Sse<impl Stream<Item = Result<Event, Infallible>>>
where
    F: FnOnce(&dyn jaggies::Progress) -> Result<serde_json::Value, ApiError> + Send + 'static,
{
    let shared = Arc::new(Shared { done: AtomicU64::new(0), cancelled: AtomicBool::new(false) });
    let (send, receive) = tokio::sync::oneshot::channel();
    let job = shared.clone();
    let guard = Running::start(running);
    tokio::task::spawn_blocking(move || {
        let _running = guard;
        let progress = |units: u64| {
            job.done.fetch_add(units, Ordering::Relaxed);
            !job.cancelled.load(Ordering::Relaxed)
        };
        // A panic in the library is a bug: report it to this request only.
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&progress)))
            .unwrap_or_else(|_| Err(crate::body::internal("internal error: the computation panicked")));
        let _ = send.send(outcome);
    });
    let cancel = CancelOnDrop(shared.clone());
    let phase = Phase::Running(receive, tokio::time::interval(PROGRESS_INTERVAL));
    let events = stream::unfold((phase, cancel), move |(phase, cancel)| {
        let shared = shared.clone();
        async move {
            let Phase::Running(mut receive, mut ticks) = phase else {
                return None;
            };
            let event = tokio::select! {
                outcome = &mut receive => {
                    let event = match outcome {
                        Ok(Ok(value)) => Event::default().event("result").data(value.to_string()),
                        Ok(Err(e)) => error_event(&e.message),
                        Err(_) => error_event("internal error: the job ended without an answer"),
                    };
                    return Some((Ok(event), (Phase::Done, cancel)));
                }
                _ = ticks.tick() => {
                    let done = shared.done.load(Ordering::Relaxed);
                    Event::default().event("progress").data(serde_json::json!({ "done": done, "total": total }).to_string())
                }
            };
            Some((Ok(event), (Phase::Running(receive, ticks), cancel)))
        }
    });
    Sse::new(events).keep_alive(KeepAlive::default())
}

fn error_event(message: &str) -> Event {
    Event::default().event("error").data(serde_json::json!({ "error": message }).to_string())
}
