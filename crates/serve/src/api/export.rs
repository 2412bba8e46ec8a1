//! `POST /api/export/{format}`: the route as a file, the bytes `plan route` writes for the
//! same route, vessel and creation time (`SOURCE_DATE_EPOCH`).

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::{Path, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use encroute::export::formats::{write_drawn, write_plain, RouteFormat};
use encroute::fault::Fault;

use super::plan::{planned, Planned};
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
            let bytes = written(&p, format, &plan)?;
            Ok((bytes, plan.file))
        })
        .await?;
    let disposition = attachment(&format!("{file}.{}", format.extension()));
    Ok((
        [
            (header::CONTENT_TYPE, format.media_type().to_string()),
            (header::CONTENT_DISPOSITION, disposition),
        ],
        bytes,
    )
        .into_response())
}

/// The route written as `format`, as `plan route` writes it: on its grid, or for a portfolio
/// route MCAP and PNG on an overview grid of the route's box.
fn written(
    p: &Planned,
    format: RouteFormat,
    plan: &crate::request::Plan,
) -> Result<Vec<u8>, ApiError> {
    let meta = p.meta(plan);
    let mut bytes = Vec::new();
    let done = match p {
        Planned::Grid { grid, route, .. } => {
            write_drawn(&mut bytes, format, &grid.env, route, &meta, &plan.file)
        }
        Planned::Portfolio { env, route, .. } if format.is_drawn() => {
            let (overview, on_grid) = env.overview(route).map_err(|e| ApiError::of(&e))?;
            write_drawn(&mut bytes, format, &overview, &on_grid, &meta, &plan.file)
        }
        Planned::Portfolio { env, route, .. } => write_plain(
            &mut bytes,
            format,
            &route.to_route(),
            &meta,
            &plan.file,
            env.vessel().clearance,
        ),
    };
    done.map_err(|e| {
        ApiError::classified(
            Fault::Output,
            format!("cannot write the route as {}: {e}", format.name()),
        )
    })?;
    Ok(bytes)
}

/// A `Content-Disposition` naming the download `name`: `filename` with the name in ASCII (each
/// other character `_`) for old clients, and `filename*` with the name itself in UTF-8,
/// percent-encoded (RFC 6266, RFC 8187), so that any name is a valid header.
fn attachment(name: &str) -> String {
    let ascii: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_graphic() || c == ' ' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let mut encoded = String::with_capacity(name.len());
    for b in name.bytes() {
        // RFC 8187 attr-char: letters, digits and !#$&+-.^_`|~ stand for themselves.
        if b.is_ascii_alphanumeric() || b"!#$&+-.^_`|~".contains(&b) {
            encoded.push(char::from(b));
        } else {
            encoded.push_str(&format!("%{b:02X}"));
        }
    }
    format!("attachment; filename=\"{ascii}\"; filename*=UTF-8''{encoded}")
}

#[cfg(test)]
mod tests {
    use super::attachment;

    #[test]
    fn any_name_is_a_valid_header_and_survives_in_utf_8() {
        assert_eq!(
            attachment("route.gpx"),
            "attachment; filename=\"route.gpx\"; filename*=UTF-8''route.gpx"
        );
        let d = attachment("Hafen Kiel–Ærø\u{2028}.rtz");
        assert_eq!(
            d,
            "attachment; filename=\"Hafen Kiel__r__.rtz\"; filename*=UTF-8''Hafen%20Kiel%E2%80%93%C3%86r%C3%B8%E2%80%A8.rtz"
        );
        assert!(axum::http::HeaderValue::from_str(&d).is_ok());
    }
}
