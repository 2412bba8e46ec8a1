//! The single entry point: from a grid and two positions to a route with its metrics.

use std::fmt;
use std::str::FromStr;
use std::sync::Arc;
use std::time::Instant;

use encroute_grid::{Cell, NavGrid};
use encroute_s57::LonLat;

use crate::error::{Compass, Endpoint, NearestFree, OptionKind, PlanError};
use crate::field::Field;
use crate::landmarks::Landmarks;
use crate::metrics::{self, Metrics};
use crate::search::{GridPath, SearchSpace, MAX_CELLS};
use crate::turns::{self, Turns};
use crate::{astar, dijkstra, fast, improved_astar, smooth, theta_star};

/// A search algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Algorithm {
    /// Dijkstra's algorithm (`"dijkstra"`).
    Dijkstra,
    /// A* with the Euclidean heuristic (`"astar"`).
    AStar,
    /// The paper's improved A*: safety weights and pilot quantity (`"improved-astar"`).
    ImprovedAStar,
    /// Lazy Theta*, any-angle, with integrated segment costs (`"theta-star"`).
    ThetaStar,
    /// The fast exact search: A* with the octile distance pruning symmetric paths where the
    /// grid is uniform (`"fast"`, [`fast`](crate::fast::fast)); the cost of a weighted
    /// Dijkstra, with weights and smoothing on by default like the improved A*.
    Fast,
}

impl Algorithm {
    /// All algorithms, in the order of the paper's Table 1 (then the any-angle search).
    pub const ALL: [Algorithm; 5] = [
        Algorithm::Dijkstra,
        Algorithm::AStar,
        Algorithm::ImprovedAStar,
        Algorithm::ThetaStar,
        Algorithm::Fast,
    ];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Dijkstra => "dijkstra",
            Algorithm::AStar => "astar",
            Algorithm::ImprovedAStar => "improved-astar",
            Algorithm::ThetaStar => "theta-star",
            Algorithm::Fast => "fast",
        }
    }

    /// Whether the algorithm uses safety weights and smoothing by default: as in the paper's
    /// Table 1, on for the improved A* (and Theta*), off for Dijkstra and A*.
    pub fn default_weights(self) -> bool {
        matches!(
            self,
            Algorithm::ImprovedAStar | Algorithm::ThetaStar | Algorithm::Fast
        )
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algorithm {
    type Err = PlanError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Algorithm::ALL
            .into_iter()
            .find(|a| a.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| PlanError::InvalidOption {
                kind: OptionKind::Algorithm { name: s.to_owned() },
            })
    }
}

/// How to plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// The search algorithm.
    pub algorithm: Algorithm,
    /// Price moves with the paper's safety weights (eq. 1) instead of plain distance.
    pub weights: bool,
    /// Smooth the path into fewer waypoints ([`smooth::smooth`](crate::smooth::smooth)).
    pub smooth: bool,
    /// Move an endpoint that lies in a non-navigable cell to the nearest navigable cell when
    /// it is at most this many metres away (the route's [`Route::snaps`] says so). `None`
    /// never moves an endpoint: a blocked endpoint is an error.
    pub snap: Option<f64>,
}

impl PlanOptions {
    /// The paper's settings for `algorithm`: weights and smoothing on for the improved A* and
    /// Theta*, off for Dijkstra and A*; no snapping.
    pub fn new(algorithm: Algorithm) -> Self {
        Self {
            algorithm,
            weights: algorithm.default_weights(),
            smooth: algorithm.default_weights(),
            snap: None,
        }
    }
}

impl Default for PlanOptions {
    /// The improved A* with weights and smoothing.
    fn default() -> Self {
        Self::new(Algorithm::ImprovedAStar)
    }
}

/// An endpoint moved to the nearest navigable cell on request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snap {
    /// Which endpoint.
    pub which: Endpoint,
    /// The requested position.
    pub from: LonLat,
    /// The centre of the navigable cell used instead.
    pub to: LonLat,
    /// How far it was moved, metres.
    pub distance_m: f64,
    /// In which direction it was moved.
    pub direction: Compass,
}

/// A planned route.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// The options it was planned with.
    pub options: PlanOptions,
    /// The search's path: every cell for grid searches (each step to an 8-neighbour), the
    /// turning points for Theta*.
    pub path: Vec<Cell>,
    /// The cells of the final waypoints (after smoothing, if on).
    pub waypoint_cells: Vec<Cell>,
    /// The final waypoints: centres of [`waypoint_cells`](Self::waypoint_cells). The route
    /// begins and ends at the centres of the endpoint cells, within half a cell of the
    /// requested (or snapped) positions.
    pub waypoints: Vec<LonLat>,
    /// The search objective of [`path`](Self::path): metres, weighted when the search was.
    pub cost: f64,
    /// Endpoints moved because of [`PlanOptions::snap`].
    pub snaps: Vec<Snap>,
    /// The wheel-over arc at each waypoint ([`turns`](crate::turns)), when the grid has a
    /// turn radius ([`NavGrid::turn_radius`]) and the route was smoothed; `None` otherwise:
    /// the waypoints are corners.
    pub turns: Option<Turns>,
    /// Metrics of the final waypoints.
    pub metrics: Metrics,
}

/// A planner bound to one grid, reusing its search buffers across routes, optionally with
/// landmark fields that speed up every later [`Algorithm::Fast`] search.
#[derive(Debug)]
pub struct Planner<'g> {
    grid: &'g NavGrid,
    space: SearchSpace,
    landmarks: Option<Arc<Landmarks>>,
}

impl<'g> Planner<'g> {
    /// A planner for `grid`. The buffers (12 bytes per cell, 13 for the fast search) are
    /// allocated on first use.
    pub fn new(grid: &'g NavGrid) -> Self {
        Self {
            grid,
            space: SearchSpace::new(),
            landmarks: None,
        }
    }

    /// This planner with `k` landmarks chosen on its grid and their fields computed for the
    /// weighted cost model (the fast search's default; [`Landmarks::new`] for the other):
    /// every later [`Algorithm::Fast`] search with weights uses the larger of the octile
    /// distance and the landmark bound, the same optimal cost with fewer cells expanded.
    /// The paper's algorithms keep their own heuristics. Costs 2 Dijkstra sweeps of the
    /// water per landmark and 8 bytes per cell per landmark ([`Landmarks::memory_bytes`]).
    pub fn with_landmarks(self, k: usize) -> Self {
        let landmarks = Landmarks::new(self.grid, k, true);
        self.with_landmark_fields(Arc::new(landmarks))
    }

    /// This planner with landmark fields computed before, shared (for its grid: fields for
    /// a grid of another size are never used).
    pub fn with_landmark_fields(mut self, landmarks: Arc<Landmarks>) -> Self {
        self.landmarks = Some(landmarks);
        self
    }

    /// The landmark fields, when the planner has them.
    pub fn landmarks(&self) -> Option<&Landmarks> {
        self.landmarks.as_deref()
    }

    /// The cost to `goal` from every cell that can reach it, computed once (one backward
    /// Dijkstra sweep of the water; 5 bytes per cell kept), from which
    /// [`Field::route_from`] reads the optimal route from any start in time proportional to
    /// the route. `options` give the weight mode, the smoothing and the snapping of the
    /// routes (the goal is snapped here); the algorithm is recorded in them, the routes are
    /// those of an exact grid search.
    ///
    /// # Errors
    /// As [`Planner::plan`] for the goal: [`PlanError::TooLarge`],
    /// [`PlanError::InvalidOption`], [`PlanError::OutsideGrid`], [`PlanError::Blocked`].
    pub fn field_to(
        &mut self,
        goal: LonLat,
        options: &PlanOptions,
    ) -> Result<Field<&'g NavGrid>, PlanError> {
        let grid = self.grid;
        check(grid, options)?;
        let mut snaps = Vec::new();
        let g = resolve(grid, Endpoint::Goal, goal, options.snap, &mut snaps)?;
        Ok(Field::compute(
            grid,
            &mut self.space,
            (g, goal),
            options,
            snaps.pop(),
        ))
    }

    /// This planner with the search buffers of an earlier one ([`into_space`](Self::into_space)):
    /// a caller planning many routes on one grid from several places (the Python bindings)
    /// keeps buffers in a pool instead of allocating and clearing 12–14 bytes per cell for
    /// each route.
    pub fn with_space(mut self, space: SearchSpace) -> Self {
        self.space = space;
        self
    }

    /// The planner's search buffers, for [`with_space`](Self::with_space).
    pub fn into_space(self) -> SearchSpace {
        self.space
    }

    /// The grid.
    pub fn grid(&self) -> &'g NavGrid {
        self.grid
    }

    /// The search buffers (e.g. for [`SearchSpace::memory_bytes`]).
    pub fn space(&self) -> &SearchSpace {
        &self.space
    }

    /// Runs one search between flat cell indices, without endpoint checks or smoothing.
    pub fn search(
        &mut self,
        algorithm: Algorithm,
        start: usize,
        goal: usize,
        weights: bool,
    ) -> Option<GridPath> {
        let (g, s) = (self.grid, &mut self.space);
        match algorithm {
            Algorithm::Dijkstra => dijkstra::dijkstra(g, s, start, goal, weights),
            Algorithm::AStar => astar::astar(g, s, start, goal, weights),
            Algorithm::ImprovedAStar => improved_astar::improved_astar(g, s, start, goal, weights),
            Algorithm::ThetaStar => theta_star::theta_star(g, s, start, goal, weights),
            Algorithm::Fast => match &self.landmarks {
                Some(l) => fast::fast_with_landmarks(g, s, (start, goal), weights, l),
                None => fast::fast(g, s, start, goal, weights),
            },
        }
    }

    /// Plans a route from `start` to `goal`.
    ///
    /// # Errors
    /// [`PlanError::OutsideGrid`] when an endpoint is not on the grid;
    /// [`PlanError::Blocked`] when an endpoint lies in a non-navigable cell (saying why and
    /// where the nearest navigable water is) and `options.snap` does not allow moving it that
    /// far; [`PlanError::NoPath`] when the endpoints are in separate waters;
    /// [`PlanError::InvalidOption`] for a negative or non-finite snap distance or a goal at
    /// the start position; [`PlanError::TooLarge`] for grids of more than 2³¹ − 1 cells.
    pub fn plan(
        &mut self,
        start: LonLat,
        goal: LonLat,
        options: &PlanOptions,
    ) -> Result<Route, PlanError> {
        let grid = self.grid;
        check(grid, options)?;
        check_ends(start, goal)?;
        let mut snaps = Vec::new();
        let s = resolve(grid, Endpoint::Start, start, options.snap, &mut snaps)?;
        let g = resolve(grid, Endpoint::Goal, goal, options.snap, &mut snaps)?;
        let t0 = Instant::now();
        let found = self.search(options.algorithm, s, g, options.weights);
        let search_time = t0.elapsed();
        let found = found.ok_or_else(|| no_path(grid, s, g))?;
        let waypoints = if options.smooth {
            smooth::smooth(grid, &found.cells)
        } else {
            found.cells.clone()
        };
        let (waypoints, turns) = turns::after_smoothing(grid, waypoints, options.smooth);
        let metrics = metrics::measure(grid, &waypoints, found.expanded, search_time, found.cost);
        Ok(Route {
            options: *options,
            path: metrics::as_cells(grid, &found.cells),
            waypoint_cells: metrics::as_cells(grid, &waypoints),
            waypoints: metrics::centres(grid, &waypoints),
            cost: found.cost,
            snaps,
            turns,
            metrics,
        })
    }
}

/// Plans a route on `grid` from `start` to `goal` (see [`Planner::plan`]; use a [`Planner`]
/// to plan several routes on one grid without reallocating).
///
/// # Errors
/// As [`Planner::plan`].
pub fn plan(
    grid: &NavGrid,
    start: LonLat,
    goal: LonLat,
    options: &PlanOptions,
) -> Result<Route, PlanError> {
    Planner::new(grid).plan(start, goal, options)
}

/// The grid's size and the options' snap distance, checked before any search.
pub(crate) fn check(grid: &NavGrid, options: &PlanOptions) -> Result<(), PlanError> {
    if grid.len() > MAX_CELLS {
        return Err(PlanError::TooLarge {
            cells: grid.len(),
            max: MAX_CELLS,
        });
    }
    match options.snap {
        Some(s) if !(s.is_finite() && s >= 0.0) => Err(PlanError::InvalidOption {
            kind: OptionKind::Snap { metres: s },
        }),
        _ => Ok(()),
    }
}

/// A start and goal that make a route: two different positions.
///
/// # Errors
/// [`PlanError::InvalidOption`] with [`OptionKind::SameEnds`] when `goal` is `start`.
pub fn check_ends(start: LonLat, goal: LonLat) -> Result<(), PlanError> {
    if start == goal {
        return Err(PlanError::InvalidOption {
            kind: OptionKind::SameEnds { at: start },
        });
    }
    Ok(())
}

/// The error for cells `s` and `g` in separate waters, naming the user's zones if any.
pub(crate) fn no_path(grid: &NavGrid, s: usize, g: usize) -> PlanError {
    let (start, goal) = (grid.center_of(grid.cell(s)), grid.center_of(grid.cell(g)));
    match crate::error::zone_reasons(grid) {
        zones if zones.is_empty() => PlanError::NoPath { start, goal },
        zones => PlanError::NoPathInZones { start, goal, zones },
    }
}

/// The flat index of an endpoint's cell, snapped if blocked and allowed.
pub(crate) fn resolve(
    grid: &NavGrid,
    which: Endpoint,
    at: LonLat,
    snap: Option<f64>,
    snaps: &mut Vec<Snap>,
) -> Result<usize, PlanError> {
    let index = grid
        .cell_of(at)
        .and_then(|c| grid.index(c))
        .ok_or(PlanError::OutsideGrid { which, at })?;
    if !grid.is_blocked(index) {
        return Ok(index);
    }
    let nearest = nearest_free(grid, at);
    if let (Some(limit), Some((k, n))) = (snap, nearest) {
        if n.distance_m <= limit {
            snaps.push(Snap {
                which,
                from: at,
                to: n.at,
                distance_m: n.distance_m,
                direction: n.direction,
            });
            return Ok(k);
        }
    }
    Err(PlanError::Blocked {
        which,
        at,
        reason: grid.reason(index).cloned().map(Box::new),
        nearest: nearest.map(|(_, n)| n),
        snap,
    })
}

/// The free cell whose centre is nearest to `at` (metric distance in the grid's frame), by
/// growing Chebyshev rings around `at`'s cell until no closer centre can exist.
pub fn nearest_free(grid: &NavGrid, at: LonLat) -> Option<(usize, NearestFree)> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    if w == 0 || h == 0 {
        return None;
    }
    let (dx, dy) = grid.cell_size_m();
    let (col, row) = grid.frame().to_grid(at);
    if !(col.is_finite() && row.is_finite()) {
        return None;
    }
    let (c0, r0) = (
        (col.floor() as i64).clamp(0, w - 1),
        (row.floor() as i64).clamp(0, h - 1),
    );
    let step = dx.min(dy);
    let mut best: Option<(f64, usize, i64, i64)> = None;
    let consider = |r: i64, c: i64, best: &mut Option<(f64, usize, i64, i64)>| {
        if r < 0 || c < 0 || r >= h || c >= w {
            return;
        }
        let k = (r * w + c) as usize;
        if grid.is_blocked(k) {
            return;
        }
        let (ex, ey) = ((c as f64 + 0.5 - col) * dx, (r as f64 + 0.5 - row) * dy);
        let d = ex.hypot(ey);
        if best.is_none_or(|b| (d, k) < (b.0, b.1)) {
            *best = Some((d, k, r, c));
        }
    };
    let max_ring = w.max(h);
    for k in 0..=max_ring {
        if let Some(b) = best {
            // Every centre in ring k is at least (k − ½) cells away in some axis.
            if b.0 <= (k as f64 - 0.5) * step {
                break;
            }
        }
        if k == 0 {
            consider(r0, c0, &mut best);
            continue;
        }
        for c in (c0 - k)..=(c0 + k) {
            consider(r0 - k, c, &mut best);
            consider(r0 + k, c, &mut best);
        }
        for r in (r0 - k + 1)..=(r0 + k - 1) {
            consider(r, c0 - k, &mut best);
            consider(r, c0 + k, &mut best);
        }
    }
    best.map(|(d, k, r, c)| {
        let (east, south) = ((c as f64 + 0.5 - col) * dx, (r as f64 + 0.5 - row) * dy);
        (
            k,
            NearestFree {
                at: grid.center_of(Cell::new(r as u32, c as u32)),
                distance_m: d,
                direction: Compass::from_east_north(east, -south),
            },
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_grid::Frame;

    /// A 20 × 10 grid of 0.001° cells split by a wall at column 10 (rows 0–9) with a land
    /// block in the west half.
    fn split() -> NavGrid {
        let (w, h) = (20u32, 10u32);
        let mask: Vec<bool> = (0..w * h)
            .map(|i| {
                let (r, c) = (i / w, i % w);
                c == 10 || ((3..6).contains(&r) && (3..6).contains(&c))
            })
            .collect();
        let frame = Frame::Degrees {
            west: 10.0,
            north: 50.0,
            dlon: 0.001,
            dlat: 0.001,
        };
        NavGrid::from_mask(frame, w, h, &mask).unwrap()
    }

    fn at(grid: &NavGrid, r: u32, c: u32) -> LonLat {
        grid.center_of(Cell::new(r, c))
    }

    #[test]
    fn algorithm_names_round_trip() {
        for a in Algorithm::ALL {
            assert_eq!(a.name().parse::<Algorithm>().unwrap(), a);
            assert_eq!(a.to_string(), a.name());
        }
        assert!("bfs".parse::<Algorithm>().is_err());
        assert!(PlanOptions::new(Algorithm::ImprovedAStar).weights);
        assert!(!PlanOptions::new(Algorithm::AStar).weights);
    }

    #[test]
    fn separate_waters_are_reported() {
        let g = split();
        let err = plan(&g, at(&g, 1, 1), at(&g, 1, 15), &PlanOptions::default()).unwrap_err();
        assert!(matches!(err, PlanError::NoPath { .. }));
        assert!(err.to_string().contains("separate waters"), "{err}");
    }

    #[test]
    fn blocked_endpoint_is_an_error_unless_snapped() {
        let g = split();
        let land = at(&g, 4, 4);
        let err = plan(&g, land, at(&g, 8, 8), &PlanOptions::default()).unwrap_err();
        let PlanError::Blocked {
            which,
            nearest: Some(n),
            reason: None,
            ..
        } = &err
        else {
            panic!("{err}")
        };
        assert_eq!(*which, Endpoint::Start);
        // Two cells to any side of the 3 × 3 block's centre; rows are 111 m, columns 71 m at
        // 50° N, so the nearest free centre is two columns east or west.
        let (dx, _) = g.cell_size_m();
        assert!((n.distance_m - 2.0 * dx).abs() < 1e-6, "{}", n.distance_m);
        assert!(matches!(n.direction, Compass::E | Compass::W));
        assert!(err
            .to_string()
            .contains("lies in a non-navigable cell; the nearest navigable water is"));
        let opts = PlanOptions {
            snap: Some(200.0),
            ..PlanOptions::default()
        };
        let r = plan(&g, land, at(&g, 8, 8), &opts).unwrap();
        assert_eq!(r.snaps.len(), 1);
        assert_eq!(r.snaps[0].from, land);
        assert!(!g.is_blocked(g.index(r.waypoint_cells[0]).unwrap()));
        let bad = PlanOptions {
            snap: Some(f64::NAN),
            ..PlanOptions::default()
        };
        assert!(matches!(
            plan(&g, land, at(&g, 8, 8), &bad),
            Err(PlanError::InvalidOption { .. })
        ));
    }

    #[test]
    fn outside_and_same_cell() {
        let g = split();
        let err = plan(
            &g,
            LonLat::new(0.0, 0.0),
            at(&g, 1, 1),
            &PlanOptions::default(),
        );
        assert!(matches!(
            err,
            Err(PlanError::OutsideGrid {
                which: Endpoint::Start,
                ..
            })
        ));
        let err = plan(
            &g,
            at(&g, 1, 1),
            LonLat::new(f64::NAN, 1.0),
            &PlanOptions::default(),
        );
        assert!(matches!(
            err,
            Err(PlanError::OutsideGrid {
                which: Endpoint::Goal,
                ..
            })
        ));
        let c = at(&g, 1, 1);
        let err = plan(&g, c, c, &PlanOptions::default());
        assert!(matches!(
            err,
            Err(PlanError::InvalidOption {
                kind: OptionKind::SameEnds { at }
            }) if at == c
        ));
        // Two positions in one cell: a route of one waypoint and no cost.
        let near = LonLat::new(c.lon + 1e-9, c.lat);
        let r = plan(&g, c, near, &PlanOptions::default()).unwrap();
        assert_eq!(r.waypoints.len(), 1);
        assert_eq!(r.cost, 0.0);
        assert_eq!(r.metrics.distance_nm, 0.0);
    }

    #[test]
    fn every_algorithm_plans_around_the_block() {
        let g = split();
        let (s, e) = (at(&g, 4, 1), at(&g, 4, 8));
        let mut planner = Planner::new(&g);
        for a in Algorithm::ALL {
            let r = planner.plan(s, e, &PlanOptions::new(a)).unwrap();
            assert_eq!(r.waypoint_cells.first(), Some(&Cell::new(4, 1)));
            assert_eq!(r.waypoint_cells.last(), Some(&Cell::new(4, 8)));
            assert!(r.metrics.turns >= 1, "{a} must turn around the block");
            assert!(r.metrics.distance_nm > 0.0);
        }
        // Buffers: 12 bytes per cell plus the open and touched lists.
        assert!(planner.space().memory_bytes() >= 12 * g.len());
    }
}
