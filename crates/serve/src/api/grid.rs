//! `POST /api/grid`: a vessel's grid, built once and cached.

use std::sync::Arc;
use std::time::Instant;

use axum::body::Bytes;
use axum::extract::State;
use axum::Json;
use encroute::facade::Environment;
use serde_json::{json, Value};

use crate::error::ApiError;
use crate::request::{json_body, GridRequest};
use crate::state::Served;

/// The grid of the vessel in the body (a [`GridRequest`]): `plan route --json`'s `"grid"`,
/// with `cached` and the build time.
pub async fn grid(State(s): State<Arc<Served>>, body: Bytes) -> Result<Json<Value>, ApiError> {
    let request = json_body::<GridRequest>(&body)?.checked()?;
    let state = s.clone();
    let doc = s
        .jobs
        .run(move || {
            let start = Instant::now();
            let (g, cached) = state.grid(&request)?;
            Ok(grid_doc(
                &g.env,
                cached,
                start.elapsed().as_secs_f64() * 1e3,
            ))
        })
        .await?;
    Ok(Json(doc))
}

/// The grid as `plan route --json` describes it, with whether it was cached and how long
/// this request waited for it.
pub fn grid_doc(env: &Environment, cached: bool, wait_ms: f64) -> Value {
    let mut doc = encroute::grid_info::grid_json(env.grid(), env.vessel());
    if let Value::Object(map) = &mut doc {
        map.insert("cached".into(), json!(cached));
        map.insert(
            "build_ms".into(),
            json!(env.timings().grid.as_secs_f64() * 1e3),
        );
        map.insert("wait_ms".into(), json!(wait_ms));
    }
    doc
}
