//! One attempt at a region: a single window when the region fits one, else the coarse level
//! and a chain of windows; and the route they make.

use std::time::Duration;

use encroute_grid::NavGrid;
use encroute_planner::{
    line_of_sight, metrics, nearest_free, Endpoint, Metrics, PlanError, PlanOptions, Reduced,
    Route, Snap, Turns,
};
use encroute_s57::{BBox, LonLat};

use super::coarse::{self, Coarse};
use super::windows::{
    cell_size_for, cut, extent_cells, finest_at, free_at, index_at, near_edge, plan_leg,
    window_grid, Leg, Request, Window, MIN_PAD_M, WINDOW_MAX_KM,
};
use super::Progress;
use crate::facade::Error;

/// What one window of the route was planned on.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowReport {
    /// The window's box.
    pub bbox: BBox,
    /// Its cell size, metres.
    pub cell_m: f64,
    /// Its grid's columns and rows.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Chart cells its grid was built from.
    pub charts: usize,
    /// Waypoints of the route in it.
    pub waypoints: usize,
}

/// The coarse level a route was guided by.
#[derive(Debug, Clone, PartialEq)]
pub struct CoarseLevel {
    /// Its cell size, metres (approximate for a grid in degrees).
    pub cell_m: f64,
    /// Its cells.
    pub cells: usize,
    /// The centres of the coarse path's cells: the corridor the windows were cut along.
    pub path: Vec<LonLat>,
}

/// A route across a portfolio: waypoints, metrics, and the windows it was planned in.
#[derive(Debug)]
pub struct PortfolioRoute {
    /// The options it was planned with.
    pub options: PlanOptions,
    /// The waypoints, start to goal.
    pub waypoints: Vec<LonLat>,
    /// Metrics of the whole route: distance and turns over all waypoints, hazards, nodes and
    /// clearance added up or taken as the minimum over the windows (each on its own grid).
    pub metrics: Metrics,
    /// The windows, start to goal, each with its grid and its part of the route.
    pub legs: Vec<Leg>,
    /// The coarse level, when the region needed one.
    pub coarse: Option<CoarseLevel>,
    /// Endpoints moved because of [`PlanOptions::snap`].
    pub snaps: Vec<Snap>,
    /// The wheel-over arcs of the waypoints, each window's fitted on its own grid, when the
    /// vessel has a turn radius and the route was smoothed; the joints between windows are
    /// corners (radius 0).
    pub turns: Option<Turns>,
    /// Distinct chart cells decoded for the route's grids.
    pub cells_used: usize,
    /// Wall time of planning (decoding included).
    pub elapsed: Duration,
    pub(super) at_edge: bool,
}

impl PortfolioRoute {
    /// One line per window.
    pub fn windows(&self) -> Vec<WindowReport> {
        self.legs
            .iter()
            .map(|l| {
                let (w, s) = (l.grid.width(), l.grid.height());
                let corners = [
                    l.grid.frame().to_lonlat(0.0, 0.0),
                    l.grid.frame().to_lonlat(f64::from(w), f64::from(s)),
                ];
                WindowReport {
                    bbox: BBox::of_points(corners).unwrap_or_default(),
                    cell_m: l.cell_m,
                    width: w,
                    height: s,
                    charts: l.charts,
                    waypoints: l.waypoints.len(),
                }
            })
            .collect()
    }

    /// The route's report (the keys of `plan route --json`): metrics over the whole route,
    /// snaps and waypoints.
    pub fn report(&self) -> crate::report::RouteReport {
        crate::report::RouteReport::of(&self.to_route())
    }

    /// The route as the single-grid exporters take it (GeoJSON, GPX, RTZ): waypoints, metrics,
    /// options and snaps. Its `path` and `waypoint_cells` are empty, since no single grid
    /// holds the route; [`PortfolioEnvironment::overview`](super::PortfolioEnvironment::overview)
    /// gives a grid and a route on it for the exporters that draw cells (PNG, MCAP).
    pub fn to_route(&self) -> Route {
        Route {
            options: self.options,
            path: Vec::new(),
            waypoint_cells: Vec::new(),
            waypoints: self.waypoints.clone(),
            cost: self.metrics.path_cost,
            snaps: self.snaps.clone(),
            turns: self.turns.clone(),
            metrics: self.metrics.clone(),
        }
    }

    /// The route on `grid`: [`to_route`](Self::to_route) with the windows' search paths and
    /// the waypoints as cells of `grid` (positions outside it are left out).
    pub fn on_grid(&self, grid: &NavGrid) -> Route {
        let cell = |p: LonLat| grid.cell_of(p);
        let mut path: Vec<encroute_grid::Cell> = Vec::new();
        for leg in &self.legs {
            for &i in &leg.path {
                if let Some(c) = cell(leg.grid.center_of(leg.grid.cell(i as usize))) {
                    if path.last() != Some(&c) {
                        path.push(c);
                    }
                }
            }
        }
        Route {
            path,
            waypoint_cells: self.waypoints.iter().filter_map(|&p| cell(p)).collect(),
            ..self.to_route()
        }
    }

    /// The first window (index into [`legs`](Self::legs)) whose part of the route leaves the
    /// free cells of its own grid, `None` when every leg stays in free cells.
    pub fn blocked_window(&self) -> Option<usize> {
        self.legs.iter().position(|l| {
            l.waypoints
                .windows(2)
                .any(|w| !line_of_sight(&l.grid, w[0] as usize, w[1] as usize))
                || l.waypoints.iter().any(|&i| l.grid.is_blocked(i as usize))
        })
    }
}

/// How an attempt ended.
pub(super) enum Attempt {
    /// A route.
    Done(Box<PortfolioRoute>),
    /// No route in this region (a larger one may have one).
    Failed(Error),
}

/// Plans from `from` to `to` inside `region`.
pub(super) fn plan_in(
    req: &Request<'_>,
    region: &BBox,
    from: LonLat,
    to: LonLat,
) -> Result<Attempt, Error> {
    let finest = cell_size_for(req, region);
    let (cells, w_km) = extent_cells(region, finest);
    if cells <= req.window_cells && w_km <= WINDOW_MAX_KM {
        return single(req, region, finest, from, to);
    }
    let corridor = match coarse::search(req, region, finest, from, to)? {
        Coarse::Found(c) => c,
        Coarse::Apart => return Ok(Attempt::Failed(no_path(from, to))),
    };
    let pad = MIN_PAD_M.max(6.0 * corridor.cell_m);
    let windows = cut(req, &corridor.points, pad);
    let mut chain = Chain::new(req, from, to);
    for (k, w) in windows.iter().enumerate() {
        let next = windows.get(k + 1);
        chain.targets = next.map_or_else(Vec::new, |n| overlap(&corridor.points, n.first, w.last));
        if let Some(failed) = chain.window(w, next)? {
            return Ok(Attempt::Failed(failed));
        }
    }
    let mut route = chain.finish();
    route.coarse = Some(CoarseLevel {
        cell_m: corridor.cell_m,
        cells: corridor.cells,
        path: corridor.points,
    });
    route.at_edge = corridor.at_edge;
    route.metrics.nodes_traversed += corridor.expanded;
    Ok(Attempt::Done(Box::new(route)))
}

/// The whole region in one window: an exact search at its finest resolution.
fn single(
    req: &Request<'_>,
    region: &BBox,
    cell_m: f64,
    from: LonLat,
    to: LonLat,
) -> Result<Attempt, Error> {
    let window = Window {
        first: 0,
        last: 0,
        bbox: *region,
        cell_m,
    };
    let mut chain = Chain::new(req, from, to);
    if let Some(failed) = chain.window(&window, None)? {
        return Ok(Attempt::Failed(failed));
    }
    let mut route = chain.finish();
    route.at_edge = route
        .legs
        .first()
        .is_some_and(|l| l.path.iter().any(|&i| near_edge(&l.grid, i as usize, 2)));
    Ok(Attempt::Done(Box::new(route)))
}

/// The coarse points `first..=last` (the overlap of two windows), the middle one first, then
/// outwards.
fn overlap(points: &[LonLat], first: usize, last: usize) -> Vec<LonLat> {
    let (first, last) = (first.min(last), last.min(points.len().saturating_sub(1)));
    let mid = (first + last) / 2;
    let mut order: Vec<usize> = (first..=last).collect();
    order.sort_by_key(|&i| i.abs_diff(mid));
    order.into_iter().map(|i| points[i]).collect()
}

fn no_path(from: LonLat, to: LonLat) -> Error {
    Error::from(PlanError::NoPath {
        start: from,
        goal: to,
    })
}

/// How many times a window is planned again at a finer cell size when its path enters charts
/// that call for one.
const MAX_REFINE: usize = 3;

/// The windows planned so far and where the next one starts.
struct Chain<'r, 'a> {
    req: &'r Request<'a>,
    start: LonLat,
    /// Where the window being planned may end: coarse points of its overlap with the next
    /// window, the middle first (empty for the last window, which ends at the goal).
    targets: Vec<LonLat>,
    goal: LonLat,
    legs: Vec<Leg>,
    snaps: Vec<Snap>,
    charts: std::collections::BTreeSet<usize>,
    /// The grid of the next window, built for the last joint.
    pending: Option<(Window, NavGrid, usize)>,
}

impl<'r, 'a> Chain<'r, 'a> {
    fn new(req: &'r Request<'a>, from: LonLat, goal: LonLat) -> Self {
        Self {
            req,
            start: from,
            targets: Vec::new(),
            goal,
            legs: Vec::new(),
            snaps: Vec::new(),
            charts: Default::default(),
            pending: None,
        }
    }

    /// Plans the next window `here` towards its target, padding it twice and four times as
    /// wide when its search fails. `Ok(Some(e))`: no route in this window.
    fn window(&mut self, here: &Window, next: Option<&Window>) -> Result<Option<Error>, Error> {
        let next_grid = match next {
            Some(n) => Some((*n, window_grid(self.req, &n.bbox, n.cell_m)?)),
            None => None,
        };
        let mut failure = None;
        for widen in [0.0, 2.0, 4.0] {
            let mut w = *here;
            if widen > 0.0 {
                let side = here.bbox.height().min(here.bbox.width()) * 111_320.0;
                w.bbox = here.bbox.grow_m(MIN_PAD_M.max(side / 4.0) * widen);
                if extent_cells(&w.bbox, w.cell_m).1 > WINDOW_MAX_KM {
                    break;
                }
            }
            match self.leg(&w, next_grid.as_ref().map(|(_, (g, _))| g))? {
                Ok(leg) => {
                    if let Some(&end) = leg.path.last() {
                        self.start = leg.grid.center_of(leg.grid.cell(end as usize));
                    }
                    self.legs.push(leg);
                    self.pending = next_grid.map(|(n, (g, c))| (n, g, c));
                    return Ok(None);
                }
                Err(e) => failure = Some(e),
            }
        }
        Ok(failure)
    }

    /// Plans window `w`, again at a finer cell size while its path enters charts that call for
    /// one. `Ok(Err(e))`: no route in this window.
    fn leg(&mut self, w: &Window, next: Option<&NavGrid>) -> Result<Result<Leg, Error>, Error> {
        let mut cell_m = w.cell_m;
        let mut refine = 0;
        loop {
            (self.req.progress)(Progress::Window {
                index: self.legs.len() + 1,
                cell_m,
            });
            let (grid, charts) = self.grid_for(w, cell_m)?;
            self.charts.extend(self.req.portfolio.select(&w.bbox));
            let Some((start, goal)) = self.endpoints(&grid, next)? else {
                return Ok(Err(no_path(self.start, self.goal)));
            };
            let options = PlanOptions {
                snap: Some(f64::MAX),
                ..*self.req.options
            };
            let leg = match plan_leg(grid, cell_m, charts, (start, goal), &options, next) {
                Ok(leg) => leg,
                Err(e) => return Ok(Err(e)),
            };
            let needed = finest_at(self.req, path_points(&leg));
            refine += 1;
            if needed >= cell_m || refine > MAX_REFINE {
                return Ok(Ok(leg));
            }
            cell_m = needed;
        }
    }

    /// The grid of `w` at `cell_m`: the one built for the last joint when it is that window's.
    fn grid_for(&mut self, w: &Window, cell_m: f64) -> Result<(NavGrid, usize), Error> {
        if let Some((pw, grid, charts)) = self.pending.take() {
            if pw.bbox == w.bbox && pw.cell_m == cell_m {
                return Ok((grid, charts));
            }
        }
        window_grid(self.req, &w.bbox, cell_m)
    }

    /// Start and goal of the window on `grid`: the route's own endpoints resolved (snapped
    /// as the caller allows, else an error), a joint that must lie in a free cell (`None`
    /// when it does not: the window is planned again wider), and as the goal of a window
    /// before the last the first overlap point free in both `grid` and `next`.
    fn endpoints(
        &mut self,
        grid: &NavGrid,
        next: Option<&NavGrid>,
    ) -> Result<Option<(LonLat, LonLat)>, Error> {
        let start = if self.legs.is_empty() {
            self.start = self.resolve(grid, Endpoint::Start, self.start)?;
            self.start
        } else {
            if !free_at(grid, self.start) {
                return Ok(None);
            }
            self.start
        };
        let goal = match next {
            None => {
                self.goal = self.resolve(grid, Endpoint::Goal, self.goal)?;
                self.goal
            }
            Some(next) => {
                let both = |&&p: &&LonLat| free_at(grid, p) && free_at(next, p);
                match self.targets.iter().find(both).or(self.targets.first()) {
                    Some(&t) => t,
                    None => return Ok(None),
                }
            }
        };
        Ok(Some((start, goal)))
    }

    /// `p` when its cell in `grid` is free; else the nearest free water when the caller's
    /// snap allows it (recorded), else the planner's "lies on …" error.
    fn resolve(&mut self, grid: &NavGrid, which: Endpoint, p: LonLat) -> Result<LonLat, Error> {
        let Some(i) = index_at(grid, p) else {
            return Err(Error::from(PlanError::OutsideGrid { which, at: p }));
        };
        if !grid.is_blocked(i) {
            return Ok(p);
        }
        let nearest = nearest_free(grid, p);
        let snap = self.req.options.snap;
        if let (Some(limit), Some((_, n))) = (snap, nearest) {
            if n.distance_m <= limit {
                self.snaps.push(Snap {
                    which,
                    from: p,
                    to: n.at,
                    distance_m: n.distance_m,
                    direction: n.direction,
                });
                return Ok(n.at);
            }
        }
        Err(Error::from(PlanError::Blocked {
            which,
            at: p,
            reason: grid.reason(i).cloned().map(Box::new),
            nearest: nearest.map(|(_, n)| n),
            snap,
        }))
    }

    /// The route the windows make.
    fn finish(self) -> PortfolioRoute {
        let mut waypoints: Vec<LonLat> = Vec::new();
        let mut turns = self.legs.iter().any(|l| l.turns.is_some()).then(|| Turns {
            radius_m: self.req.vessel.turn_radius,
            radii_m: Vec::new(),
            reduced: Vec::new(),
            mended: 0,
        });
        for leg in &self.legs {
            for (k, &i) in leg.waypoints.iter().enumerate() {
                let p = leg.grid.center_of(leg.grid.cell(i as usize));
                if waypoints.last() == Some(&p) {
                    continue;
                }
                if let (Some(all), Some(own)) = (turns.as_mut(), leg.turns.as_ref()) {
                    all.radii_m.push(own.radii_m.get(k).copied().unwrap_or(0.0));
                    let reduced = own.reduced.iter().filter(|r| r.waypoint == k);
                    all.reduced.extend(reduced.map(|r| Reduced {
                        waypoint: waypoints.len(),
                        ..*r
                    }));
                }
                waypoints.push(p);
            }
        }
        if let Some(all) = turns.as_mut() {
            all.mended = self
                .legs
                .iter()
                .filter_map(|l| l.turns.as_ref())
                .map(|t| t.mended)
                .sum();
            all.radii_m.resize(waypoints.len(), 0.0);
            if let Some(last) = all.radii_m.last_mut() {
                *last = 0.0;
            }
        }
        let metrics = combine(&self.legs, &waypoints);
        PortfolioRoute {
            options: *self.req.options,
            waypoints,
            metrics,
            legs: self.legs,
            coarse: None,
            snaps: self.snaps,
            turns,
            cells_used: self.charts.len(),
            elapsed: Duration::ZERO,
            at_edge: false,
        }
    }
}

/// Every fourth cell centre of a window's path, and its last.
fn path_points(leg: &Leg) -> impl Iterator<Item = LonLat> + '_ {
    let n = leg.path.len();
    leg.path
        .iter()
        .enumerate()
        .filter(move |&(k, _)| k % 4 == 0 || k + 1 == n)
        .map(|(_, &i)| leg.grid.center_of(leg.grid.cell(i as usize)))
}

/// The whole route's metrics from its windows'.
fn combine(legs: &[Leg], waypoints: &[LonLat]) -> Metrics {
    let (turns, total_turn_deg) = metrics::turns(waypoints);
    let sum = |f: fn(&Metrics) -> usize| legs.iter().map(|l| f(&l.metrics)).sum::<usize>();
    Metrics {
        distance_nm: metrics::geodesic_length_m(waypoints) / encroute_planner::METRES_PER_NM,
        route_nodes: waypoints.len(),
        nodes_traversed: sum(|m| m.nodes_traversed),
        potential_hazards: sum(|m| m.potential_hazards),
        turns,
        total_turn_deg,
        min_clearance_m: legs
            .iter()
            .map(|l| l.metrics.min_clearance_m)
            .fold(f64::INFINITY, f64::min),
        search_time: legs.iter().map(|l| l.metrics.search_time).sum(),
        path_cost: legs.iter().map(|l| l.metrics.path_cost).sum(),
    }
}
