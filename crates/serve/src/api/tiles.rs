//! `GET /tiles/chart/{z}/{x}/{y}.png?safety_depth=M` and `GET /tiles/grid/{z}/{x}/{y}.png?
//! draft=…` (a [`GridRequest`]'s fields): map tiles drawn by [`encroute::export::tile`],
//! cached.

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::{Path, RawQuery, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use encroute::export::tile::{chart_tile, grid_tile, TileId};
use serde::Deserialize;

use crate::error::ApiError;
use crate::request::{query, GridRequest};
use crate::state::Served;
use crate::tile_cache::TileKey;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ChartQuery {
    #[serde(default)]
    safety_depth: Option<f64>,
}

/// The safety depth a chart tile is shaded for when none is given, metres.
pub const DEFAULT_SAFETY_DEPTH: f64 = 2.5;

/// A chart tile shaded for `safety_depth`.
pub async fn chart(
    State(s): State<Arc<Served>>,
    Path((z, x, y)): Path<(String, String, String)>,
    RawQuery(raw): RawQuery,
) -> Result<Response, ApiError> {
    let id = tile_id(&z, &x, &y)?;
    let q: ChartQuery = query(raw.as_deref())?;
    let depth = q.safety_depth.unwrap_or(DEFAULT_SAFETY_DEPTH);
    if !(depth.is_finite() && depth >= 0.0) {
        return Err(ApiError::bad(format!(
            "safety_depth: {depth} is not a depth: give a number of metres ≥ 0"
        )));
    }
    let key = TileKey::Chart(depth.to_bits(), id.z, id.x, id.y);
    cached(&s, key, move |state| chart_tile(&state.chart, depth, id)).await
}

/// A grid's overlay tile: blocked and risky cells of the vessel in the query.
pub async fn grid(
    State(s): State<Arc<Served>>,
    Path((z, x, y)): Path<(String, String, String)>,
    RawQuery(raw): RawQuery,
) -> Result<Response, ApiError> {
    let id = tile_id(&z, &x, &y)?;
    let request = query::<GridRequest>(raw.as_deref())?.checked()?;
    let key = TileKey::Grid(request.key(), id.z, id.x, id.y);
    cached(&s, key, move |state| {
        let (g, _) = state
            .grid(&request)
            .map_err(|e| std::io::Error::other(e.message))?;
        grid_tile(g.env.grid(), id)
    })
    .await
}

/// The tile of `key` from the cache, or drawn by `draw` and cached.
async fn cached<F>(s: &Arc<Served>, key: TileKey, draw: F) -> Result<Response, ApiError>
where
    F: FnOnce(&Served) -> std::io::Result<Vec<u8>> + Send + 'static,
{
    let png = match s.tiles.get(&key) {
        Some(png) => png,
        None => {
            let state = s.clone();
            let png = s
                .jobs
                .run(move || {
                    draw(&state).map(Bytes::from).map_err(|e| {
                        ApiError::classified(encroute::fault::Fault::Grid, e.to_string())
                    })
                })
                .await?;
            s.tiles.put(key, png.clone());
            png
        }
    };
    Ok((
        [
            (header::CONTENT_TYPE, "image/png"),
            (header::CACHE_CONTROL, "max-age=3600"),
        ],
        png,
    )
        .into_response())
}

/// The tile of path `z/x/y.png`, checked.
fn tile_id(z: &str, x: &str, y: &str) -> Result<TileId, ApiError> {
    let y = y.strip_suffix(".png").unwrap_or(y);
    let bad =
        |what: &str, v: &str| ApiError::bad(format!("tile {what} '{v}' is not a whole number"));
    let z: u8 = z.parse().map_err(|_| bad("zoom", z))?;
    let x: u32 = x.parse().map_err(|_| bad("column", x))?;
    let y: u32 = y.parse().map_err(|_| bad("row", y))?;
    TileId::new(z, x, y).map_err(ApiError::bad)
}
