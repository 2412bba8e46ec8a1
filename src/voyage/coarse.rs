//! The coarse level: an optimistic grid over the whole region, searched once to find the
//! corridor the fine level plans in.
//!
//! The coarse grid ([`encroute_grid::build_optimistic`]) blocks a square only when no point
//! of it can be navigable, so every safe continuous path of the fine level passes only
//! through free coarse squares: the coarse level never loses a narrow passage. It may offer a
//! passage the fine level closes; then the fine search of that window fails, and the caller
//! widens the window or the region (see [`super`]). Coarse squares decide nothing about
//! safety.

use encroute_grid::{CellSize, GridSpec, NavGrid};
use encroute_planner::{Algorithm, Planner};
use encroute_s57::{BBox, LonLat};

use super::windows::{extent_cells, index_at, near_edge, pairs, Request};
use crate::facade::Error;

/// The most cells the coarse grid may have, by default.
pub const COARSE_MAX_CELLS: u64 = 1_500_000;
/// Regions wider than this are gridded in degrees (a metric grid's projection would stretch).
const METRIC_MAX_KM: f64 = 500.0;

/// The coarse route: its positions, the grid it was found on, the cells it expanded.
pub struct Corridor {
    /// Centres of the coarse path's cells, start to goal.
    pub points: Vec<LonLat>,
    /// The coarse cell size, metres (approximate for degree grids).
    pub cell_m: f64,
    /// Cells of the coarse grid.
    pub cells: usize,
    /// Cells the coarse search expanded.
    pub expanded: usize,
    /// True when the path runs within two cells of the region's edge.
    pub at_edge: bool,
}

/// What the coarse search found.
pub enum Coarse {
    /// A corridor.
    Found(Corridor),
    /// No coarse path: the endpoints are apart in this region.
    Apart,
}

/// The coarse cell size for `region`: no finer than the finest the charts call for, and
/// coarse enough for `max_cells`.
pub fn coarse_cell_m(region: &BBox, finest_m: f64, max_cells: u64) -> f64 {
    let (cells_1m, _) = extent_cells(region, 1.0);
    let fit = (cells_1m as f64 / max_cells.max(1) as f64).sqrt();
    fit.max(finest_m).max(1.0)
}

/// Builds the coarse grid over `region` and searches it from `from` to `to`.
pub fn search(
    req: &Request<'_>,
    region: &BBox,
    finest_m: f64,
    from: LonLat,
    to: LonLat,
) -> Result<Coarse, Error> {
    let cell_m = coarse_cell_m(region, finest_m, req.coarse_cells);
    let (_, w_km) = extent_cells(region, cell_m);
    let cell = if w_km > METRIC_MAX_KM {
        CellSize::Degrees(cell_m / 111_320.0)
    } else {
        CellSize::Metres(cell_m)
    };
    let spec = GridSpec {
        cell,
        ..GridSpec::metres(cell_m)
    }
    .with_region(*region)
    .with_memory_limit(req.memory_limit);
    let ids = req.portfolio.select(region);
    (req.progress)(super::Progress::Coarse);
    let classified = req.classified(&ids)?;
    let grid = encroute_grid::build_optimistic_classified(&pairs(&classified), req.vessel, &spec)?;
    let (Some(s), Some(g)) = (free_cell(&grid, from), free_cell(&grid, to)) else {
        return Ok(Coarse::Apart);
    };
    // Any-angle: the corridor follows the straight legs a vessel would sail, not a grid
    // path's staircase, so the windows' joints on it cost (almost) no length.
    let Some(found) = Planner::new(&grid).search(Algorithm::ThetaStar, s, g, false) else {
        return Ok(Coarse::Apart);
    };
    let corners: Vec<LonLat> = found
        .cells
        .iter()
        .map(|&i| grid.center_of(grid.cell(i as usize)))
        .collect();
    let points = densify(&corners, cell_m);
    let at_edge = points
        .iter()
        .any(|&p| index_at(&grid, p).is_some_and(|i| near_edge(&grid, i, 2)));
    Ok(Coarse::Found(Corridor {
        points,
        cell_m,
        cells: grid.len(),
        expanded: found.expanded,
        at_edge,
    }))
}

/// The polyline `corners` with points inserted so that consecutive points are at most about
/// `step_m` apart (linear in longitude and latitude: legs are a few hundred km at most).
fn densify(corners: &[LonLat], step_m: f64) -> Vec<LonLat> {
    let mut out = Vec::with_capacity(corners.len());
    for w in corners.windows(2) {
        let (a, b) = (w[0], w[1]);
        let d = encroute_planner::metrics::geodesic_length_m(&[a, b]);
        let n = (d / step_m.max(1.0)).ceil().max(1.0) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64;
            out.push(LonLat::new(
                a.lon + t * (b.lon - a.lon),
                a.lat + t * (b.lat - a.lat),
            ));
        }
    }
    out.extend(corners.last());
    out
}

/// The flat index of the free cell holding `p` (the optimistic grid's own cell, or a free
/// neighbour: an endpoint on a coarse square's edge may sit in a blocked one).
fn free_cell(grid: &NavGrid, p: LonLat) -> Option<usize> {
    let c = grid.cell_of(p)?;
    let (w, h) = (i64::from(grid.width()), i64::from(grid.height()));
    let mut best = None;
    for dr in -1i64..=1 {
        for dc in -1i64..=1 {
            let (r, col) = (i64::from(c.row) + dr, i64::from(c.col) + dc);
            if r < 0 || col < 0 || r >= h || col >= w {
                continue;
            }
            let i = (r * w + col) as usize;
            if !grid.is_blocked(i) && (best.is_none() || (dr == 0 && dc == 0)) {
                best = Some(i);
            }
        }
    }
    best
}
