//! The page, embedded in the binary: one HTML file, one script, one style sheet (`page/`).
//!
//! Nothing is fetched from elsewhere: the page works offline and cannot change under a running
//! binary. The files are plain text, small, and edited by hand (no build step).

use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};

/// `page/index.html`.
pub const INDEX_HTML: &str = include_str!("../page/index.html");
/// `page/explorer.js`.
pub const SCRIPT: &str = include_str!("../page/explorer.js");
/// `page/explorer.css`.
pub const STYLE: &str = include_str!("../page/explorer.css");

fn asset(body: &'static str, content_type: &'static str) -> Response {
    let mut response = body.into_response();
    let headers = response.headers_mut();
    headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    headers.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    // The page talks only to the server that served it.
    headers.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static("default-src 'self'; img-src 'self' data: blob:; style-src 'self'"),
    );
    response
}

/// `GET /`.
pub async fn index() -> Response {
    asset(INDEX_HTML, "text/html; charset=utf-8")
}

/// `GET /explorer.js`.
pub async fn script() -> Response {
    asset(SCRIPT, "text/javascript; charset=utf-8")
}

/// `GET /explorer.css`.
pub async fn style() -> Response {
    asset(STYLE, "text/css; charset=utf-8")
}
