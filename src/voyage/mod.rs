//! Routes across a whole portfolio: cells chosen by the route, resolution that follows the
//! chart, any length.
//!
//! [`Encroute::portfolio`](crate::Encroute::portfolio) opens an ENC portfolio (an `ENC_ROOT`,
//! a `CATALOG.031`, directories of cells, base cells; indexed once and cached, see
//! [`encroute_portfolio`]) into a [`PortfolioEnvironment`]; [`PortfolioEnvironment::plan`]
//! plans between any two positions in it:
//!
//! 1. **Endpoints.** Each must lie in some cell's CATCOV 1 coverage (else
//!    [`Error::OutsideCoverage`] with the portfolio's extent).
//! 2. **Region.** The box of the endpoints, padded by a third of their distance (at least
//!    3 km), clipped to the portfolio's extent. Only the cells whose coverage meets it are
//!    decoded (in parallel, kept for the next route). When the whole region fits one window
//!    at the finest cell size its charts call for, it is planned in that one window: an
//!    exact search, the same as a single grid.
//! 3. **Coarse level** (`coarse.rs`): otherwise an optimistic grid over the region, coarse
//!    enough for [`COARSE_MAX_CELLS`], searched once with the any-angle search, so the
//!    corridor follows straight legs rather than a grid path's staircase. No coarse path, or a
//!    path along the region's edge: the region doubles its padding and the coarse level is
//!    built again, until the region is the whole portfolio; only then is the goal
//!    unreachable.
//! 4. **Fine level** (`windows.rs`): the coarse path is cut into overlapping windows (the
//!    path's box padded by 2 km or six coarse cells), each planned with the caller's algorithm
//!    on a conservative grid at the cell size that the charts governing its part of the path
//!    call for ([`cell_size_for_scale`](encroute_portfolio::cell_size_for_scale): harbour cells
//!    fine, overview cells coarse; or the size the caller fixed). When a window's path enters
//!    a chart that calls for a finer size, the window is planned again at that size. Windows
//!    are joined at points free in both windows' grids. A window whose fine search fails (the
//!    optimistic coarse level offered a passage the fine level closes) is padded twice and
//!    four times as wide and planned again; if it still fails the region grows as in step 3.
//!
//! Safety is decided only by the fine level: every leg lies in free cells of a conservative
//! grid at the resolution of the charts it crosses, with the vessel's clearance, exactly as a
//! single-grid route does. Memory and time grow with the route's length (a window holds at
//! most [`WINDOW_MAX_CELLS`] cells by default, and the route keeps each window's grid
//! for checking and drawing), not with the area of its bounding box; each window has its own
//! local projection, so routes of any length work.

mod coarse;
mod json;
mod route;
mod windows;

use std::path::PathBuf;
use std::time::Instant;

use encroute_grid::region::DEFAULT_MEMORY_LIMIT;
use encroute_grid::{VesselProfile, Zone, Zones};
use encroute_planner::{Endpoint, PlanError, PlanOptions};
use encroute_portfolio::{Portfolio, PortfolioOptions};
use encroute_s57::{BBox, LonLat};

pub use coarse::COARSE_MAX_CELLS;
pub use route::{CoarseLevel, PortfolioRoute, WindowReport};
pub use windows::{Leg, Progress, WINDOW_MAX_CELLS, WINDOW_MAX_KM};

use crate::facade::Error;
use windows::Request;

/// Collects the portfolio's paths, the vessel and the resolution.
#[derive(Debug, Clone)]
pub struct PortfolioBuilder {
    paths: Vec<PathBuf>,
    options: PortfolioOptions,
    vessel: VesselProfile,
    /// Zones of [`avoid`](PortfolioBuilder::avoid) and [`within`](PortfolioBuilder::within),
    /// added to the vessel's own at build.
    zones: Zones,
    cell_m: Option<f64>,
    memory_limit: u64,
    levels: (u64, u64),
}

impl PortfolioBuilder {
    pub(crate) fn new(paths: Vec<PathBuf>) -> Self {
        Self {
            paths,
            options: PortfolioOptions::default(),
            vessel: VesselProfile::default(),
            zones: Zones::default(),
            cell_m: None,
            memory_limit: DEFAULT_MEMORY_LIMIT,
            levels: (COARSE_MAX_CELLS, WINDOW_MAX_CELLS),
        }
    }

    /// The most cells of the coarse level and of one window (defaults
    /// [`COARSE_MAX_CELLS`] and [`WINDOW_MAX_CELLS`]): smaller windows use less memory per
    /// window and cut the route into more of them.
    pub fn levels(mut self, coarse_cells: u64, window_cells: u64) -> Self {
        self.levels = (coarse_cells.max(1), window_cells.max(1));
        self
    }

    /// How the portfolio is opened (update files, size limit, index cache).
    pub fn options(mut self, options: PortfolioOptions) -> Self {
        self.options = options;
        self
    }

    /// The vessel routes are planned for (its own [`zones`](VesselProfile::zones) are kept).
    pub fn vessel(mut self, vessel: VesselProfile) -> Self {
        self.vessel = vessel;
        self
    }

    /// Adds a keep-out zone for every route ([`EnvironmentBuilder::avoid`](crate::EnvironmentBuilder::avoid)):
    /// the coarse level and every window block it.
    pub fn avoid(mut self, zone: Zone) -> Self {
        self.zones.avoid.push(zone);
        self
    }

    /// Adds a keep-in zone for every route
    /// ([`EnvironmentBuilder::within`](crate::EnvironmentBuilder::within)).
    pub fn within(mut self, zone: Zone) -> Self {
        self.zones.within.push(zone);
        self
    }

    /// One cell size in metres for every window instead of the charts' own
    /// ([`cell_size_for_scale`](encroute_portfolio::cell_size_for_scale)).
    pub fn cell_m(mut self, metres: f64) -> Self {
        self.cell_m = Some(metres);
        self
    }

    /// The most memory one grid build may use, bytes (default 2 GiB).
    pub fn memory_limit(mut self, bytes: u64) -> Self {
        self.memory_limit = bytes;
        self
    }

    /// Opens (indexes) the portfolio.
    ///
    /// # Errors
    /// [`Error::Portfolio`] when no path was given, a path cannot be read or holds no cell.
    pub fn build(self) -> Result<PortfolioEnvironment, Error> {
        let portfolio = Portfolio::open(&self.paths, &self.options)?;
        let mut vessel = self.vessel;
        vessel.zones.avoid.extend(self.zones.avoid);
        vessel.zones.within.extend(self.zones.within);
        Ok(PortfolioEnvironment {
            portfolio,
            dangers: Default::default(),
            vessel,
            cell_m: self.cell_m,
            memory_limit: self.memory_limit,
            levels: self.levels,
        })
    }
}

/// An indexed portfolio and a vessel: plan routes between any two positions in it.
#[derive(Debug)]
pub struct PortfolioEnvironment {
    portfolio: Portfolio,
    /// The dangers of each decoded cell for `vessel`, classified once.
    dangers: windows::DangerCache,
    vessel: VesselProfile,
    cell_m: Option<f64>,
    memory_limit: u64,
    levels: (u64, u64),
}

/// How far around a route's waypoints [`PortfolioEnvironment::report`] takes the cells it
/// checks against, metres: the true clearance is searched up to
/// [`encroute_check::CLEARANCE_SEARCH_M`] from the route.
pub const REPORT_REACH_M: f64 = encroute_check::CLEARANCE_SEARCH_M;

/// How many times the region may grow before the goal is called unreachable.
const MAX_GROWTH: usize = 8;

impl PortfolioEnvironment {
    /// The portfolio (its index, problems and decoded cells).
    pub fn portfolio(&self) -> &Portfolio {
        &self.portfolio
    }

    /// The vessel.
    pub fn vessel(&self) -> &VesselProfile {
        &self.vessel
    }

    /// The report of a route planned on this portfolio, with the vector route check of its
    /// waypoints for this vessel ([`RouteReport::checked`](crate::report::RouteReport::checked))
    /// against every cell within [`REPORT_REACH_M`] of them (decoded if they were not yet).
    ///
    /// # Errors
    /// [`Error::Portfolio`] when a cell cannot be decoded; as
    /// [`RouteReport::checked`](crate::report::RouteReport::checked).
    pub fn report(&self, route: &PortfolioRoute) -> Result<crate::report::RouteReport, Error> {
        let report = crate::report::RouteReport::of(&route.to_route());
        Ok(report.with_check_if(self.check_planned(route)?.as_ref()))
    }

    /// The vector route check of a route planned on this portfolio, for this vessel
    /// ([`check_planned`](crate::report::check_planned)), against every cell within
    /// [`REPORT_REACH_M`] of its waypoints; `None` for a route of one waypoint.
    ///
    /// # Errors
    /// As [`report`](Self::report).
    pub fn check_planned(
        &self,
        route: &PortfolioRoute,
    ) -> Result<Option<encroute_check::RouteCheck>, Error> {
        let flat = route.to_route();
        let Some(bbox) = encroute_s57::BBox::of_points(&flat.waypoints) else {
            return Ok(None);
        };
        let ids = self.portfolio.select(&bbox.grow_m(REPORT_REACH_M));
        let charts = self.portfolio.charts(&ids)?;
        let charts: Vec<&encroute_s57::Chart> = charts.iter().map(|c| c.as_ref()).collect();
        crate::report::check_planned(&flat, &charts, &self.vessel)
    }

    /// Another vessel for the next routes (the index and decoded cells are kept).
    pub fn set_vessel(&mut self, vessel: VesselProfile) {
        let dangers = self.dangers.get_mut().unwrap_or_else(|e| e.into_inner());
        dangers.retain(|_, set| set.fits(&vessel));
        self.vessel = vessel;
    }

    /// Plans a route from `from` to `to` (see the [module docs](self)).
    ///
    /// # Errors
    /// [`Error::OutsideCoverage`] for an endpoint outside every cell's coverage;
    /// [`Error::Plan`] with [`PlanError::Blocked`] for an endpoint on a danger (that
    /// `options.snap` does not allow to move) and [`PlanError::Explained`] when no route
    /// exists in the whole portfolio (why, on one grid over the region last searched); [`Error::Portfolio`] when a cell cannot be decoded;
    /// [`Error::Grid`] when a grid cannot be built (bad vessel, memory).
    pub fn plan(
        &self,
        from: LonLat,
        to: LonLat,
        options: &PlanOptions,
    ) -> Result<PortfolioRoute, Error> {
        self.plan_with(from, to, options, &|_| {})
    }

    /// As [`plan`](Self::plan), telling `progress` what it is doing (cells decoding, the
    /// coarse level, each window), for a progress display.
    ///
    /// # Errors
    /// As [`plan`](Self::plan).
    pub fn plan_with(
        &self,
        from: LonLat,
        to: LonLat,
        options: &PlanOptions,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Result<PortfolioRoute, Error> {
        self.search(from, to, options, progress)
            .map_err(|failed| self.explained(failed.0, &failed.1, (from, to), options))
    }

    /// As [`plan`](Self::plan), but endpoints in separate waters are
    /// [`PlanError::NoPath`] as the search found them, without the explanation's grid and
    /// checks (when only whether a route exists matters).
    ///
    /// # Errors
    /// As [`plan`](Self::plan), with [`PlanError::NoPath`] for [`PlanError::Explained`].
    pub fn plan_unexplained(
        &self,
        from: LonLat,
        to: LonLat,
        options: &PlanOptions,
    ) -> Result<PortfolioRoute, Error> {
        self.search(from, to, options, &|_| {})
            .map_err(|failed| failed.0)
    }

    /// The search of [`plan_with`](Self::plan_with); a failure comes with the last region
    /// searched (boxed: it is the rare way out).
    fn search(
        &self,
        from: LonLat,
        to: LonLat,
        options: &PlanOptions,
        progress: &(dyn Fn(Progress) + Sync),
    ) -> Result<PortfolioRoute, Box<(Error, BBox)>> {
        let start = Instant::now();
        let span = BBox::of_points([from, to]).unwrap_or(BBox::around(from));
        let at = |e: Error| Box::new((e, span));
        encroute_planner::check_ends(from, to).map_err(|e| at(Error::from(e)))?;
        let extent = self.covered(Endpoint::Start, from).map_err(at)?;
        self.covered(Endpoint::Goal, to).map_err(at)?;
        let req = Request {
            portfolio: &self.portfolio,
            vessel: &self.vessel,
            options,
            fixed_cell_m: self.cell_m,
            memory_limit: self.memory_limit,
            coarse_cells: self.levels.0,
            window_cells: self.levels.1,
            progress,
            dangers: &self.dangers,
        };
        let distance_m = encroute_planner::metrics::geodesic_length_m(&[from, to]);
        let mut pad = (distance_m / 3.0).max(3_000.0);
        let mut last_error = None;
        let mut region = span;
        for _ in 0..MAX_GROWTH {
            region = clip(&span.grow_m(pad), &extent);
            let whole = region.contains_box(&extent) || region == extent;
            match route::plan_in(&req, &region, from, to).map_err(|e| Box::new((e, region)))? {
                route::Attempt::Done(mut r) if !r.at_edge || whole => {
                    r.elapsed = start.elapsed();
                    return Ok(*r);
                }
                route::Attempt::Done(_) => {}
                route::Attempt::Failed(e) => {
                    if whole {
                        return Err(Box::new((e, region)));
                    }
                    last_error = Some(e);
                }
            }
            if whole {
                break;
            }
            pad *= 2.0;
        }
        let e = last_error.unwrap_or_else(|| {
            Error::from(PlanError::NoPath {
                start: from,
                goal: to,
            })
        });
        Err(Box::new((e, region)))
    }

    /// `e`, the failure of [`plan`](Self::plan) with `options`, explained when it says the
    /// endpoints are in separate waters: on one conservative grid over `region` (the last one
    /// searched), at the finest cell size its charts call for that keeps the grid within a
    /// window's cells, as [`Environment::explained`](crate::Environment::explained) explains
    /// and checks a grid. Any other error, or one whose grid cannot be built, is returned as
    /// it is.
    fn explained(
        &self,
        e: Error,
        region: &BBox,
        (from, to): (LonLat, LonLat),
        options: &PlanOptions,
    ) -> Error {
        let Error::Plan(p) = &e else {
            return e;
        };
        if !matches!(
            **p,
            PlanError::NoPath { .. } | PlanError::NoPathInZones { .. }
        ) {
            return e;
        }
        let ids = self.portfolio.select(region);
        let finest = self.cell_m.unwrap_or_else(|| {
            ids.iter()
                .map(|&i| {
                    encroute_portfolio::cell_size_for_scale(self.portfolio.cells()[i].info.scale)
                })
                .fold(encroute_portfolio::MAX_CELL_M, f64::min)
        });
        let Ok(env) = self.region_environment(region, finest) else {
            return e;
        };
        let separate = PlanError::NoPath {
            start: from,
            goal: to,
        };
        Error::from(env.explained(separate, options))
    }

    /// A conservative grid over `region` for this vessel, at `finest` metres or coarser so
    /// that it holds at most a window's cells, on the portfolio's cells meeting it (merged).
    fn region_environment(&self, region: &BBox, finest: f64) -> Result<crate::Environment, Error> {
        let (cells_1m, _) = windows::extent_cells(region, 1.0);
        let cell_m = finest.max((cells_1m as f64 / self.levels.1 as f64).sqrt());
        let ids = self.portfolio.select(region);
        let mut chart = encroute_s57::Chart::default();
        for c in self.portfolio.charts(&ids)? {
            chart.append(c.as_ref().clone());
        }
        let spec = encroute_grid::GridSpec::metres(cell_m)
            .with_region(*region)
            .with_memory_limit(self.memory_limit);
        crate::Environment::new(chart, self.vessel.clone(), spec)
    }

    /// A grid and a chart for drawing `route` (PNG, MCAP): the cells its windows used, merged,
    /// and a conservative grid over the route's box at the finest of its windows' cell sizes
    /// that keeps the grid under [`WINDOW_MAX_CELLS`]; with the route mapped onto it.
    ///
    /// # Errors
    /// As [`plan`](Self::plan), for decoding and building.
    pub fn overview(
        &self,
        route: &PortfolioRoute,
    ) -> Result<(crate::Environment, encroute_planner::Route), Error> {
        let region = BBox::of_points(&route.waypoints)
            .unwrap_or_default()
            .grow_m(2_000.0);
        let finest = route
            .legs
            .iter()
            .map(|l| l.cell_m)
            .fold(encroute_portfolio::MAX_CELL_M, f64::min);
        let env = self.region_environment(&region, finest)?;
        let on_grid = route.on_grid(env.grid());
        Ok((env, on_grid))
    }

    /// The portfolio's extent when `p` is covered, else the error naming `which`.
    fn covered(&self, which: Endpoint, p: LonLat) -> Result<BBox, Error> {
        let extent = self.portfolio.extent().unwrap_or_default();
        if p.lon.is_finite() && p.lat.is_finite() && self.portfolio.governing(p).is_some() {
            Ok(extent)
        } else {
            Err(Error::OutsideCoverage {
                which,
                at: p,
                extent,
            })
        }
    }
}

/// `region` clipped to `extent` (the region itself when they do not meet).
fn clip(region: &BBox, extent: &BBox) -> BBox {
    region.intersection(extent).unwrap_or(*region)
}
