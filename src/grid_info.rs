//! A grid described in JSON, as `plan route --json` prints it under `"grid"`, `plan grid
//! --json` starts with and `plan serve` answers: shape, cell size, blocked cells, safety
//! depth, clearance.

use encroute_grid::{Frame, NavGrid, VesselProfile};
use serde_json::{json, Value};

/// The grid built for `vessel`: `width`, `height`, `cell` (`{"metres": m}` or `{"degrees":
/// [dlon, dlat]}`), `cell_size_m`, `blocked_cells`, `safety_depth_m`, `clearance_m`.
pub fn grid_json(g: &NavGrid, vessel: &VesselProfile) -> Value {
    let (w, h) = g.cell_size_m();
    let frame = match *g.frame() {
        Frame::Degrees { dlon, dlat, .. } => json!({ "degrees": [dlon, dlat] }),
        Frame::Metric { size, .. } => json!({ "metres": size }),
    };
    json!({
        "width": g.width(),
        "height": g.height(),
        "cell": frame,
        "cell_size_m": [w, h],
        "blocked_cells": g.blocked_count(),
        "safety_depth_m": vessel.safety_depth(),
        "clearance_m": vessel.clearance,
    })
}
