//! Request bodies and error answers: every refusal is HTTP 400 with `{"error": message}`.
//!
//! A body is read up to [`crate::MAX_BODY_BYTES`] (a larger one is refused before it is read in
//! full when it declares its length, and as soon as it passes the limit otherwise), then parsed
//! as JSON into the endpoint's request type, whose unknown fields are refused (a misspelt field is
//! a mistake worth naming, not a default). Points are checked by the library
//! ([`jaggies::SampleSet::new`]), so the messages are the library's.

use crate::MAX_BODY_BYTES;
use axum::extract::{FromRequest, Request};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use jaggies::{Point, SampleSet};
use serde::de::DeserializeOwned;

/// An error answer: a status and a message for people.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ApiError {
    /// 400 for the request's mistakes, 500 for ours.
    pub status: StatusCode,
    /// What is wrong, and where (the field, the line).
    pub message: String,
}

/// A 400 answer.
pub fn bad_request(message: impl Into<String>) -> ApiError {
    ApiError { status: StatusCode::BAD_REQUEST, message: message.into() }
}

/// A 500 answer: a bug or the system failing, never the request's fault.
pub fn internal(message: impl Into<String>) -> ApiError {
    ApiError { status: StatusCode::INTERNAL_SERVER_ERROR, message: message.into() }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(serde_json::json!({ "error": self.message }))).into_response()
    }
}

impl From<jaggies::Error> for ApiError {
    /// The library's input errors are the request's (400); a cancellation or a system failure is
    /// ours (500).
    fn from(e: jaggies::Error) -> ApiError {
        match e {
            jaggies::Error::InvalidArgument { name, message } => bad_request(format!("{name}: {message}")),
            e if e.is_input() => bad_request(e.to_string()),
            e => internal(e.to_string()),
        }
    }
}

/// A JSON request body of type `T`, read within the size limit.
#[derive(Debug)]
pub struct Body<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for Body<T> {
    type Rejection = ApiError;

    async fn from_request(request: Request, _state: &S) -> Result<Body<T>, ApiError> {
        let too_large = || bad_request(format!("the request body is over the limit of {MAX_BODY_BYTES} bytes (1 MB)"));
        let declared = request
            .headers()
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<u64>().ok());
        if declared.is_some_and(|length| length > MAX_BODY_BYTES as u64) {
            return Err(too_large());
        }
        let bytes = axum::body::to_bytes(request.into_body(), MAX_BODY_BYTES).await.map_err(|e| {
            let inner = e.into_inner();
            if inner.downcast_ref::<http_body_util::LengthLimitError>().is_some() {
                too_large()
            } else {
                bad_request(format!("cannot read the request body: {inner}"))
            }
        })?;
        if bytes.is_empty() {
            return Err(bad_request("the request body is empty: a JSON object is expected"));
        }
        // The error names the field it is about: `request body: refinement: invalid value ...`.
        let mut json = serde_json::Deserializer::from_slice(&bytes);
        let body: T = serde_path_to_error::deserialize(&mut json).map_err(|e| {
            let field = e.path().to_string();
            // A syntax error has a line and column, and no field to name.
            let data = e.inner().classify() == serde_json::error::Category::Data;
            let at = if data && field != "." { format!("{field}: ") } else { String::new() };
            bad_request(format!("request body: {at}{}", e.into_inner()))
        })?;
        json.end().map_err(|e| bad_request(format!("request body: {e}")))?;
        Ok(Body(body))
    }
}

/// `points` as a sample set of at most `limit` points; the errors name the field.
pub fn sample_set(points: &[[f64; 2]], limit: usize) -> Result<SampleSet, ApiError> {
    if points.len() > limit {
        return Err(bad_request(format!(
            "points: {} points, over the explorer's limit of {limit} for this request",
            points.len()
        )));
    }
    SampleSet::new(points.iter().map(|&[x, y]| Point::new(x, y)).collect())
        .map_err(|e| bad_request(format!("points: {e}")))
}
