//! `GET /api/features?bbox=W,S,E,N[&classes=A,B]`: the chart's features in a box as a
//! GeoJSON FeatureCollection, each Feature as `plan features` writes it.

use std::sync::Arc;

use axum::extract::{RawQuery, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use encroute::export::features_geojson::write_feature_collection;
use encroute::s57::{BBox, ObjectClass};
use serde::Deserialize;

use crate::error::ApiError;
use crate::request::query;
use crate::state::Served;

/// The most features one answer holds.
pub const MAX_FEATURES: usize = 20_000;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FeaturesQuery {
    bbox: String,
    #[serde(default)]
    classes: Option<String>,
}

/// The features whose extent meets the box (`bbox=west,south,east,north` in degrees), of the
/// classes given (acronyms, comma-separated; default all).
pub async fn features(
    State(s): State<Arc<Served>>,
    RawQuery(raw): RawQuery,
) -> Result<Response, ApiError> {
    let q: FeaturesQuery = query(raw.as_deref())?;
    let bbox = parse_box(&q.bbox)?;
    let classes = match &q.classes {
        None => None,
        Some(list) => Some(parse_classes(list)?),
    };
    let state = s.clone();
    let body = s
        .jobs
        .run(move || {
            let chart = &state.chart;
            let chosen: Vec<_> = chart
                .features
                .iter()
                .filter(|f| classes.as_ref().is_none_or(|c| c.contains(&f.objl)))
                .filter(|f| f.geometry.bbox().is_some_and(|b| b.intersects(&bbox)))
                .collect();
            if chosen.len() > MAX_FEATURES {
                return Err(ApiError::bad(format!(
                    "the box holds {} features, more than the {MAX_FEATURES} one answer holds; ask for a smaller box or fewer classes",
                    chosen.len()
                )));
            }
            let mut out = Vec::new();
            write_feature_collection(&mut out, chart, chosen)
                .map_err(|e| ApiError::internal(format!("cannot write the features: {e}")))?;
            Ok(out)
        })
        .await?;
    Ok(([(header::CONTENT_TYPE, "application/geo+json")], body).into_response())
}

fn parse_box(text: &str) -> Result<BBox, ApiError> {
    let v: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| {
            ApiError::bad(format!(
                "bbox: \"{text}\" is not four numbers west,south,east,north"
            ))
        })?;
    let &[w, s, e, n] = v.as_slice() else {
        return Err(ApiError::bad(format!(
            "bbox: \"{text}\" is not four numbers west,south,east,north"
        )));
    };
    let ok = v.iter().all(|x| x.is_finite())
        && (-180.0..=180.0).contains(&w)
        && (-180.0..=180.0).contains(&e)
        && (-90.0..=90.0).contains(&s)
        && (-90.0..=90.0).contains(&n)
        && w < e
        && s < n;
    if !ok {
        return Err(ApiError::bad(format!(
            "bbox: {w},{s},{e},{n} is not a box (west < east within ±180°, south < north within ±90°)"
        )));
    }
    Ok(BBox::new(w, s, e, n))
}

fn parse_classes(list: &str) -> Result<Vec<ObjectClass>, ApiError> {
    list.split(',')
        .map(|a| {
            ObjectClass::from_acronym(a.trim()).ok_or_else(|| {
                ApiError::bad(format!(
                    "classes: '{a}' is not an S-57 object class (give acronyms such as DEPARE,LNDARE)"
                ))
            })
        })
        .collect()
}
