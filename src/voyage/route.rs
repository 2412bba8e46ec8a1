//! One attempt at a region: a single window when the region fits one, else the coarse level
//! and a chain of windows; and the route they make.

use std::time::Duration;

use encroute_grid::NavGrid;
use encroute_planner::{
    line_of_sight, metrics, nearest_free, Endpoint, Metrics, PlanError, PlanOptions, Route, Snap,
};
use encroute_s57::{BBox, LonLat};

use super::coarse::{self, Coarse};
use super::windows::{
    cell_size_for, cut, extent_cells, plan_leg, window_grid, Leg, Request, MIN_PAD_M, WINDOW_MAX_KM,
};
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
    /// The coarse level's cell size (metres) and cells, when there was one.
    pub coarse: Option<(f64, usize)>,
    /// Endpoints moved because of [`PlanOptions::snap`].
    pub snaps: Vec<Snap>,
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
                    bbox: BBox::of_points(&corners).unwrap_or_default(),
                    cell_m: l.cell_m,
                    width: w,
                    height: s,
                    charts: l.charts,
                    waypoints: l.waypoints.len(),
                }
            })
            .collect()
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
        return single(req, region, from, to);
    }
    let corridor = match coarse::search(req, region, finest, from, to)? {
        Coarse::Found(c) => c,
        Coarse::Apart => return Ok(Attempt::Failed(no_path(from, to))),
    };
    let pad = MIN_PAD_M.max(3.0 * corridor.cell_m);
    let cuts = cut(req, &corridor.points, pad);
    let mut chain = Chain::new(req, from, to);
    for (k, &(a, b)) in cuts.iter().enumerate() {
        let goal = match cuts.get(k + 1) {
            Some(&(next_a, _)) => corridor.points[(next_a + b) / 2],
            None => to,
        };
        let next_box = cuts
            .get(k + 1)
            .map(|&(na, nb)| run_box(&corridor.points[na..=nb], pad));
        let here = run_box(&corridor.points[a..=b], pad);
        if let Some(failed) = chain.window(here, next_box, goal, k + 1 == cuts.len())? {
            return Ok(Attempt::Failed(failed));
        }
    }
    let mut route = chain.finish();
    route.coarse = Some((corridor.cell_m, corridor.cells));
    route.at_edge = corridor.at_edge;
    route.metrics.nodes_traversed += corridor.expanded;
    Ok(Attempt::Done(Box::new(route)))
}

/// The whole region in one window: an exact search at its resolution.
fn single(req: &Request<'_>, region: &BBox, from: LonLat, to: LonLat) -> Result<Attempt, Error> {
    let mut chain = Chain::new(req, from, to);
    if let Some(failed) = chain.window(*region, None, to, true)? {
        return Ok(Attempt::Failed(failed));
    }
    let mut route = chain.finish();
    route.at_edge = route
        .legs
        .first()
        .is_some_and(|l| l.path.iter().any(|&i| near_edge(&l.grid, i as usize)));
    Ok(Attempt::Done(Box::new(route)))
}

/// The padded box of a run of coarse points.
fn run_box(run: &[LonLat], pad: f64) -> BBox {
    BBox::of_points(run).unwrap_or_default().grow_m(pad)
}

fn near_edge(grid: &NavGrid, i: usize) -> bool {
    let c = grid.cell(i);
    c.row < 2 || c.col < 2 || c.row + 2 >= grid.height() || c.col + 2 >= grid.width()
}

fn no_path(from: LonLat, to: LonLat) -> Error {
    Error::from(PlanError::NoPath {
        start: from,
        goal: to,
    })
}

/// The windows planned so far and where the next one starts.
struct Chain<'r, 'a> {
    req: &'r Request<'a>,
    start: LonLat,
    goal: LonLat,
    legs: Vec<Leg>,
    snaps: Vec<Snap>,
    charts: std::collections::BTreeSet<usize>,
    /// The grid of the next window, built for the last joint.
    pending: Option<(BBox, Built)>,
}

/// A window's grid, its cell size and how many chart cells it was built from.
type Built = (NavGrid, f64, usize);

impl<'r, 'a> Chain<'r, 'a> {
    fn new(req: &'r Request<'a>, from: LonLat, goal: LonLat) -> Self {
        Self {
            req,
            start: from,
            goal,
            legs: Vec::new(),
            snaps: Vec::new(),
            charts: Default::default(),
            pending: None,
        }
    }

    /// Plans the next window over `here` towards `goal` (the route's goal when `last`),
    /// padding it twice and four times as wide when its search fails. `Ok(Some(e))`: no route
    /// in this window.
    fn window(
        &mut self,
        here: BBox,
        next_box: Option<BBox>,
        goal: LonLat,
        last: bool,
    ) -> Result<Option<Error>, Error> {
        let next = match next_box {
            Some(b) => Some((b, window_grid(self.req, &b)?)),
            None => None,
        };
        let mut built = self
            .pending
            .take()
            .filter(|(b, _)| *b == here)
            .map(|(_, g)| g);
        let mut failure = None;
        for widen in [1.0, 2.0, 4.0] {
            let region = if widen == 1.0 {
                here
            } else {
                here.grow_m(MIN_PAD_M.max(here.height() * 111_320.0 / 4.0) * widen)
            };
            let (grid, cell_m, charts) = match built.take() {
                Some(g) => g,
                None => window_grid(self.req, &region)?,
            };
            self.charts.extend(self.req.portfolio.select(&region));
            if self.legs.is_empty() {
                self.start = self.resolve(&grid, Endpoint::Start, self.start)?;
            }
            let goal = if last {
                self.goal = self.resolve(&grid, Endpoint::Goal, self.goal)?;
                self.goal
            } else {
                goal
            };
            let options = PlanOptions {
                snap: Some(f64::MAX),
                ..*self.req.options
            };
            let next_grid = next.as_ref().map(|(_, (g, _, _))| g);
            match plan_leg(
                grid,
                cell_m,
                charts,
                (self.start, goal),
                &options,
                next_grid,
            ) {
                Ok(leg) => {
                    if let Some(&end) = leg.path.last() {
                        self.start = leg.grid.center_of(leg.grid.cell(end as usize));
                    }
                    self.legs.push(leg);
                    self.pending = next;
                    return Ok(None);
                }
                Err(e) => failure = Some(e),
            }
        }
        Ok(failure)
    }

    /// `p` when its cell in `grid` is free; else the nearest free water when the caller's
    /// snap allows it (recorded), else the planner's "lies on …" error.
    fn resolve(&mut self, grid: &NavGrid, which: Endpoint, p: LonLat) -> Result<LonLat, Error> {
        let Some(i) = grid.cell_of(p).and_then(|c| grid.index(c)) else {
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
            reason: grid.reason(i).cloned(),
            nearest: nearest.map(|(_, n)| n),
            snap,
        }))
    }

    /// The route the windows make.
    fn finish(self) -> PortfolioRoute {
        let mut waypoints: Vec<LonLat> = Vec::new();
        for leg in &self.legs {
            for &i in &leg.waypoints {
                let p = leg.grid.center_of(leg.grid.cell(i as usize));
                if waypoints.last() != Some(&p) {
                    waypoints.push(p);
                }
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
            cells_used: self.charts.len(),
            elapsed: Duration::ZERO,
            at_edge: false,
        }
    }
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
