//! `GET /api/info` and `GET /api/status`.

use std::sync::Arc;

use axum::extract::State;
use axum::Json;
use encroute::export::formats::RouteFormat;
use encroute::planner::Algorithm;
use serde_json::{json, Value};

use crate::state::Served;

/// The charts served (each cell's name, scale and extent), the cells found but left out
/// (cancelled, superseded: name, path and why), their extent, the algorithms and formats, and
/// the defaults of the vessel form.
pub async fn info(State(s): State<Arc<Served>>) -> Json<Value> {
    let cells: Vec<Value> = s
        .chart
        .cells
        .iter()
        .map(|c| json!({ "name": c.name, "scale": c.scale, "bbox": c.bbox.map(|b| b.to_array()) }))
        .collect();
    Json(json!({
        "version": env!("CARGO_PKG_VERSION"),
        "charts": s.paths.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "cells": cells,
        "left_out": s.left_out.iter().map(|c| json!({
            "name": c.name, "path": c.path.display().to_string(), "why": c.why })).collect::<Vec<_>>(),
        "bbox": s.chart.bbox().map(|b| b.to_array()),
        "algorithms": Algorithm::ALL.iter().map(|a| json!({
            "name": a.name(), "default_weights": a.default_weights() })).collect::<Vec<_>>(),
        "formats": RouteFormat::ALL.iter().map(|f| f.name()).collect::<Vec<_>>(),
        "defaults": { "draft": 2.0, "ukc": 0.5, "clearance": 0.0, "cell_m": encroute::facade::DEFAULT_CELL_M,
                      "algorithm": Algorithm::ImprovedAStar.name(), "smooth": true },
    }))
}

/// The work queued and running, and the grids cached.
pub async fn status(State(s): State<Arc<Served>>) -> Json<Value> {
    Json(json!({
        "jobs": s.jobs.status(),
        "grids": s.grids.status(|g| json!({ "cells": g.env.grid().len(),
                                            "blocked_cells": g.env.grid().blocked_count() })),
        "portfolios": s.portfolios.status(|p| json!({ "cells_indexed": p.portfolio().cells().len() })),
        "tiles_cached": s.tiles.len(),
    }))
}
