//! A portfolio route in JSON, as `plan route --json` prints it on a portfolio and `plan
//! serve` answers: the keys of a single-grid route, with `grid` the first window's and
//! `portfolio` saying which cells and windows were used.

use serde_json::{json, Map, Value};

use super::{PortfolioEnvironment, PortfolioRoute};
use crate::report::RouteReport;

impl PortfolioEnvironment {
    /// `route`'s report in JSON with `grid` (its first window's) and `portfolio`
    /// (`cells_indexed`, `cells_used`, `coarse`, `windows`, `time_ms`).
    pub fn route_json(&self, route: &PortfolioRoute, report: &RouteReport) -> Map<String, Value> {
        let mut doc = report.to_map();
        let windows: Vec<Value> = route
            .windows()
            .iter()
            .map(|w| {
                json!({
                    "cell_m": w.cell_m,
                    "width": w.width,
                    "height": w.height,
                    "charts": w.charts,
                    "waypoints": w.waypoints,
                    "bbox": w.bbox.to_array(),
                })
            })
            .collect();
        if let Some(first) = route.legs.first() {
            doc.insert(
                "grid".into(),
                crate::grid_info::grid_json(&first.grid, self.vessel()),
            );
        }
        doc.insert(
            "portfolio".into(),
            json!({
                "cells_indexed": self.portfolio().cells().len(),
                "cells_used": route.cells_used,
                "coarse": route.coarse.as_ref().map(|c| json!({ "cell_m": c.cell_m, "cells": c.cells })),
                "windows": windows,
                "time_ms": route.elapsed.as_secs_f64() * 1000.0,
            }),
        );
        doc
    }
}
