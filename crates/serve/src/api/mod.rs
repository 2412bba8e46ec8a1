//! The HTTP API under the page: JSON in and out, the same field names as `plan route --json`.
//!
//! | method and path | what |
//! |---|---|
//! | `GET /api/info` | the charts served (cells in force), the cells left out, their extent, the algorithms and formats |
//! | `GET /api/status` | the work queued and running, the grids cached |
//! | `POST /api/grid` | a vessel's grid (built once, then cached): its shape and blocked cells |
//! | `POST /api/plan` | a route, as `plan route --json` prints it, with the legs' courses and the route report in `plan route`'s words |
//! | `POST /api/compare` | the paper's Table 1 for the pair, as `plan compare --json` |
//! | `POST /api/export/{format}` | the route as `geojson`, `gpx`, `rtz`, `mcap` or `png`, the bytes `plan route` writes |
//! | `GET /api/features?bbox=W,S,E,N` | the chart's features in a box, as GeoJSON |
//! | `GET /tiles/chart/{z}/{x}/{y}.png` | a chart tile shaded for `safety_depth` |
//! | `GET /tiles/grid/{z}/{x}/{y}.png` | a vessel's blocked and risky cells (the grid's query) |
//!
//! Every failure is a 4xx or 5xx with `{"error": sentence, "kind", "exit"}`.

use std::sync::Arc;

use axum::routing::{get, post};
use axum::Router;

use crate::assets;
use crate::error::ApiError;
use crate::state::Served;

mod export;
mod features;
mod grid;
mod info;
mod plan;
mod tiles;

/// The server's routes on `state`.
pub fn router(state: Arc<Served>) -> Router {
    Router::new()
        .route("/", get(assets::index))
        .route("/assets/{*path}", get(assets::asset))
        .route("/api/info", get(info::info))
        .route("/api/status", get(info::status))
        .route("/api/grid", post(grid::grid))
        .route("/api/plan", post(plan::plan))
        .route("/api/compare", post(plan::compare))
        .route("/api/export/{format}", post(export::export))
        .route("/api/features", get(features::features))
        .route("/tiles/chart/{z}/{x}/{y}", get(tiles::chart))
        .route("/tiles/grid/{z}/{x}/{y}", get(tiles::grid))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            crate::guard::check,
        ))
        .with_state(state)
}

async fn not_found(uri: axum::http::Uri) -> ApiError {
    ApiError::not_found(format!("nothing is served at {}", uri.path()))
}

async fn method_not_allowed(method: axum::http::Method, uri: axum::http::Uri) -> ApiError {
    let mut e = ApiError::not_found(format!("{} does not take {method}", uri.path()));
    e.status = axum::http::StatusCode::METHOD_NOT_ALLOWED;
    e
}
