//! Extractors that fail with the service's own problem+json instead of axum's plain text.

use axum::extract::{FromRequest, Request};
use axum::response::{IntoResponse, Response};
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::{ApiError, AppState};

/// JSON body in, JSON body out; a malformed or mistyped body becomes a 400 / 422 / 413 / 415
/// problem.
#[derive(Debug, Clone)]
pub struct AppJson<T>(pub T);

impl<T> FromRequest<AppState> for AppJson<T>
where
    T: DeserializeOwned,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        match axum::Json::<T>::from_request(req, state).await {
            Ok(axum::Json(v)) => Ok(AppJson(v)),
            Err(rejection) => Err(ApiError::from_json_rejection(
                rejection,
                state.config.body_limit_bytes,
            )),
        }
    }
}

impl<T: Serialize> IntoResponse for AppJson<T> {
    fn into_response(self) -> Response {
        axum::Json(self.0).into_response()
    }
}

/// The raw body bytes; over the limit becomes a 413 problem.
#[derive(Debug, Clone)]
pub struct AppBytes(pub bytes::Bytes);

impl FromRequest<AppState> for AppBytes {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        match bytes::Bytes::from_request(req, state).await {
            Ok(b) => Ok(AppBytes(b)),
            Err(rejection) => Err(ApiError::from_bytes_rejection(
                rejection,
                state.config.body_limit_bytes,
            )),
        }
    }
}
