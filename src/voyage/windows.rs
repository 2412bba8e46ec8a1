//! The fine level: the coarse route cut into overlapping windows, each planned on its own
//! conservative grid at the resolution its charts call for, joined at points free in both.
//!
//! A window is the box of a run of coarse-path points, padded. Its cell size is the rule of
//! [`cell_size_for_scale`](encroute_portfolio::cell_size_for_scale) for the largest-scale cell
//! governing any point of the run (or the size the caller fixed), so a run through a harbour
//! cell is planned at harbour resolution; after planning, the cells governing the window's
//! path are checked the same way, and the window is planned again finer if one of them calls
//! for it. A window is closed when it would pass the window cell limit
//! ([`WINDOW_MAX_CELLS`] by default) or [`WINDOW_MAX_KM`] of width; the next one starts a
//! quarter of the run back, so consecutive windows overlap.
//!
//! **Joints.** Window *k* is searched from its start to the point of its overlap with window
//! *k + 1* nearest the overlap's middle that is free in both windows' grids; walking that
//! path back from its end, the first cell whose centre `J` lies in a free cell of window
//! *k + 1*'s grid is the joint. The route of window *k* ends at `J`; window *k + 1* starts in
//! the cell holding `J`, whose closed square is free in its own grid, so the short leg from
//! `J` to that cell's centre touches no danger of either grid. Every leg of the final route
//! thus lies in free cells of the grid of the window it belongs to, a conservative grid at
//! that window's resolution.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use encroute_grid::{DangerSet, GridSpec, NavGrid, VesselProfile};
use encroute_planner::{measure, smooth, turns, Metrics, PlanError, PlanOptions, Planner, Turns};
use encroute_portfolio::{cell_size_for_scale, Portfolio};
use encroute_s57::Chart;
use encroute_s57::{BBox, LonLat};
use rayon::prelude::*;

use crate::facade::Error;

/// The most cells a window's grid may have, by default.
pub const WINDOW_MAX_CELLS: u64 = 4_000_000;
/// The widest a window may be, km (well inside a local projection's 0.1 % zone).
pub const WINDOW_MAX_KM: f64 = 400.0;
/// The least padding around a window's run of coarse points, metres.
pub const MIN_PAD_M: f64 = 2_000.0;

/// One window's plan: the grid it was planned on and the part of the route inside it.
#[derive(Debug)]
pub struct Leg {
    /// The window's conservative grid.
    pub grid: NavGrid,
    /// Cell size of the grid, metres.
    pub cell_m: f64,
    /// How many chart cells the window's grid was built from.
    pub charts: usize,
    /// The search's path in `grid` (flat indices), start to joint.
    pub path: Vec<u32>,
    /// The waypoints in `grid` after smoothing (flat indices).
    pub waypoints: Vec<u32>,
    /// Their wheel-over arcs on `grid` when the vessel has a turn radius
    /// ([`encroute_planner::turns`]; the window's ends are corners).
    pub turns: Option<Turns>,
    /// Metrics of `waypoints` on `grid`.
    pub metrics: Metrics,
}

/// What the fine level needs to know of the request.
pub struct Request<'a> {
    pub portfolio: &'a Portfolio,
    pub vessel: &'a VesselProfile,
    pub options: &'a PlanOptions,
    /// A cell size fixed by the caller, metres (`None`: follow the charts).
    pub fixed_cell_m: Option<f64>,
    pub memory_limit: u64,
    /// The most cells a window's grid may have.
    pub window_cells: u64,
    /// The most cells the coarse grid may have.
    pub coarse_cells: u64,
    /// Told what is being done.
    pub progress: &'a (dyn Fn(Progress) + Sync),
    /// The dangers of each decoded cell for the vessel, classified once.
    pub dangers: &'a DangerCache,
}

/// The danger set of each chart cell (by portfolio index) for one vessel.
pub type DangerCache = Mutex<HashMap<usize, Arc<DangerSet>>>;

/// A decoded cell and its dangers for the vessel.
pub type Classified = (Arc<Chart>, Arc<DangerSet>);

/// What a portfolio route is doing, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Progress {
    /// `done` of `total` chart cells decoded for the next grid.
    Decoding {
        /// Cells decoded so far.
        done: usize,
        /// Cells this grid needs that were not decoded before.
        total: usize,
    },
    /// Building and searching the coarse level.
    Coarse,
    /// Planning window `index` (from 1) at `cell_m` metres.
    Window {
        /// Which window, from 1.
        index: usize,
        /// Its cell size, metres.
        cell_m: f64,
    },
}

impl Request<'_> {
    /// The decoded charts of `ids` with their dangers for the vessel: cells decoded (with
    /// progress) and classified (in parallel) once, then kept.
    pub fn classified(&self, ids: &[usize]) -> Result<Vec<Classified>, Error> {
        let report = |done, total| (self.progress)(Progress::Decoding { done, total });
        let charts = self.portfolio.charts_with(ids, &report)?;
        let lock = || self.dangers.lock().unwrap_or_else(|e| e.into_inner());
        let missing: Vec<(usize, &Arc<Chart>)> = {
            let known = lock();
            ids.iter()
                .zip(&charts)
                .filter(|(i, _)| !known.contains_key(i))
                .map(|(&i, c)| (i, c))
                .collect()
        };
        let fresh: Vec<(usize, Arc<DangerSet>)> = missing
            .par_iter()
            .map(|&(i, c)| (i, Arc::new(DangerSet::of_chart(c, self.vessel))))
            .collect();
        let mut known = lock();
        known.extend(fresh);
        Ok(ids
            .iter()
            .zip(charts)
            .filter_map(|(i, c)| Some((c, Arc::clone(known.get(i)?))))
            .collect())
    }
}

/// The `(chart, dangers)` pairs a classified build takes.
pub fn pairs(classified: &[Classified]) -> Vec<(&Chart, &DangerSet)> {
    classified
        .iter()
        .map(|(c, d)| (c.as_ref(), d.as_ref()))
        .collect()
}

/// The cell size a box calls for: the rule for the largest-scale cell meeting it.
pub fn cell_size_for(req: &Request<'_>, region: &BBox) -> f64 {
    if let Some(m) = req.fixed_cell_m {
        return m;
    }
    req.portfolio
        .select(region)
        .iter()
        .map(|&i| cell_size_for_scale(req.portfolio.cells()[i].info.scale))
        .fold(encroute_portfolio::MAX_CELL_M, f64::min)
}

/// Cells of a metric grid of `cell_m` over `region`, and its width in km.
pub fn extent_cells(region: &BBox, cell_m: f64) -> (u64, f64) {
    let lat = region.center().lat.to_radians().cos();
    let w_km = region.width() * 111.32 * lat;
    let h_km = region.height() * 111.32;
    let cells = ((w_km * 1000.0 / cell_m).ceil() * (h_km * 1000.0 / cell_m).ceil()) as u64;
    (cells, w_km)
}

/// One window: a run of coarse points, the padded box around it and its cell size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Index of the run's first coarse point.
    pub first: usize,
    /// Index of the run's last coarse point.
    pub last: usize,
    /// The padded box of the run.
    pub bbox: BBox,
    /// The cell size, metres.
    pub cell_m: f64,
}

/// The cell size the chart governing `p` calls for (the caller's when fixed), `None` outside
/// every coverage.
pub fn cell_size_at(req: &Request<'_>, p: LonLat) -> Option<f64> {
    if let Some(m) = req.fixed_cell_m {
        return Some(m);
    }
    let cell = req.portfolio.governing(p)?;
    Some(cell_size_for_scale(req.portfolio.cells()[cell].info.scale))
}

/// The finest cell size the charts governing any of `points` call for.
pub fn finest_at(req: &Request<'_>, points: impl IntoIterator<Item = LonLat>) -> f64 {
    points
        .into_iter()
        .filter_map(|p| cell_size_at(req, p))
        .fold(encroute_portfolio::MAX_CELL_M, f64::min)
}

/// Cuts the coarse path into overlapping windows: each run of points as long as its padded box
/// at the finest cell size its points' governing charts call for stays within the window
/// limits; the next run starts a quarter of the run back.
pub fn cut(req: &Request<'_>, points: &[LonLat], pad_m: f64) -> Vec<Window> {
    let sizes: Vec<f64> = points
        .iter()
        .map(|&p| cell_size_at(req, p).unwrap_or(encroute_portfolio::MAX_CELL_M))
        .collect();
    let mut windows = Vec::new();
    let mut a = 0;
    loop {
        let w = grow_run(req, points, &sizes, a, pad_m);
        let last = w.last;
        windows.push(w);
        if last + 1 >= points.len() {
            return windows;
        }
        a = (last - (last - a) / 4).max(a + 1);
    }
}

/// The longest run from `a` that fits one window (at least two points when there are).
fn grow_run(req: &Request<'_>, points: &[LonLat], sizes: &[f64], a: usize, pad: f64) -> Window {
    let window = |b: usize, bbox: BBox, cell_m: f64| Window {
        first: a,
        last: b,
        bbox: bbox.grow_m(pad),
        cell_m,
    };
    let mut bbox = BBox::around(points[a]);
    let mut cell_m = sizes[a];
    let mut b = a;
    while b + 1 < points.len() {
        let next_box = bbox.union(&BBox::around(points[b + 1]));
        let next_cell = cell_m.min(sizes[b + 1]);
        let (cells, w_km) = extent_cells(&next_box.grow_m(pad), next_cell);
        if b > a && (cells > req.window_cells || w_km > WINDOW_MAX_KM) {
            break;
        }
        (bbox, cell_m, b) = (next_box, next_cell, b + 1);
    }
    window(b, bbox, cell_m)
}

/// The conservative grid of `region` at `cell_m`, and how many chart cells it was built from.
pub fn window_grid(
    req: &Request<'_>,
    region: &BBox,
    cell_m: f64,
) -> Result<(NavGrid, usize), Error> {
    let ids = req.portfolio.select(region);
    let classified = req.classified(&ids)?;
    let spec = GridSpec::metres(cell_m)
        .with_region(*region)
        .with_memory_limit(req.memory_limit);
    let grid = encroute_grid::build_classified(&pairs(&classified), req.vessel, &spec)?;
    Ok((grid, classified.len()))
}

/// Plans one window from `start` to `goal` and cuts its path at the first cell (from the end)
/// whose centre is free in `next` (the next window's grid), when there is one.
pub fn plan_leg(
    grid: NavGrid,
    cell_m: f64,
    charts: usize,
    (start, goal): (LonLat, LonLat),
    options: &PlanOptions,
    next: Option<&NavGrid>,
) -> Result<Leg, Error> {
    let search = PlanOptions {
        smooth: false,
        ..*options
    };
    let route = Planner::new(&grid).plan(start, goal, &search)?;
    let mut path: Vec<u32> = route
        .path
        .iter()
        .filter_map(|&c| grid.index(c).map(|i| i as u32))
        .collect();
    if let Some(next) = next {
        let free_in_next = |i: u32| free_at(next, grid.center_of(grid.cell(i as usize)));
        let Some(cut) = path.iter().rposition(|&i| free_in_next(i)) else {
            return Err(Error::from(PlanError::NoPath { start, goal }));
        };
        path.truncate(cut + 1);
    }
    let waypoints = if options.smooth {
        smooth(&grid, &path)
    } else {
        path.clone()
    };
    let (waypoints, turns) = turns::after_smoothing(&grid, waypoints, options.smooth);
    let metrics = measure(
        &grid,
        &waypoints,
        route.metrics.nodes_traversed,
        route.metrics.search_time,
        route.cost,
    );
    Ok(Leg {
        grid,
        cell_m,
        charts,
        path,
        waypoints,
        turns,
        metrics,
    })
}

/// The flat index of the cell of `grid` holding `p`, `None` outside it.
pub fn index_at(grid: &NavGrid, p: LonLat) -> Option<usize> {
    grid.cell_of(p).and_then(|c| grid.index(c))
}

/// True when `p` lies in a free cell of `grid`.
pub fn free_at(grid: &NavGrid, p: LonLat) -> bool {
    index_at(grid, p).is_some_and(|i| !grid.is_blocked(i))
}

/// True when cell `i` lies within `k` cells of the grid's edge.
pub fn near_edge(grid: &NavGrid, i: usize, k: u32) -> bool {
    let c = grid.cell(i);
    c.row < k || c.col < k || c.row + k >= grid.height() || c.col + k >= grid.width()
}
