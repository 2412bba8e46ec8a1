//! `POST /api/export/{format}`: the route as a file, the bytes `plan route` writes for the
//! same route, vessel and creation time (`SOURCE_DATE_EPOCH`).

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::{Path, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use encroute::export::formats::{write_drawn, RouteFormat};

use super::plan::planned;
use crate::error::ApiError;
use crate::request::{json_body, PlanRequest};
use crate::state::Served;

/// The route of the body (a [`PlanRequest`]) written as `format`, as an attachment named
/// after the request's `file` (default `route`).
pub async fn export(
    State(s): State<Arc<Served>>,
    Path(format): Path<String>,
    body: Bytes,
) -> Result<Response, ApiError> {
    let format: RouteFormat = format.parse().map_err(ApiError::bad)?;
    let plan = json_body::<PlanRequest>(&body)?.checked()?;
    let state = s.clone();
    let (bytes, file) = s
        .jobs
        .run(move || {
            let p = planned(&state, &plan)?;
            let meta = p.meta(&plan);
            let mut bytes = Vec::new();
            write_drawn(&mut bytes, format, &p.grid.env, &p.route, &meta, &plan.file).map_err(
                |e| {
                    ApiError::classified(
                        encroute::fault::Fault::Output,
                        format!("cannot write the route as {}: {e}", format.name()),
                    )
                },
            )?;
            Ok((bytes, plan.file))
        })
        .await?;
    let disposition = format!("attachment; filename=\"{file}.{}\"", format.extension());
    Ok((
        [
            (header::CONTENT_TYPE, format.media_type().to_string()),
            (header::CONTENT_DISPOSITION, disposition),
        ],
        bytes,
    )
        .into_response())
}
