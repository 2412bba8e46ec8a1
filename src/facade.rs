//! The facade: from charts, a vessel and two positions to a route, in one call.
//!
//! [`Encroute::builder`] collects the charts (paths, or a [`Chart`] already decoded), the
//! [`VesselProfile`] and the grid's cell size; [`EnvironmentBuilder::build`] decodes the charts
//! and rasterises them into the vessel's [`NavGrid`] once, giving an [`Environment`]. Plan as
//! many routes on it as needed: [`Environment::plan`] for one, [`Environment::planner`] for a
//! reusable [`Planner`] that keeps its search buffers between routes, [`Environment::field_to`]
//! for many starts to one goal (one sweep, then each route in time proportional to its
//! length), [`Environment::compare`]
//! for the paper's Table 1 (every algorithm, with and without smoothing). When the vessel or
//! the cell size changes, [`Environment::regrid`] builds a new grid from the decoded chart
//! without reading the files again.
//!
//! Every failure is an [`Error`] whose variant says which stage failed and carries the typed
//! error of that stage: [`Error::Plan`] with a [`PlanError::Blocked`] (see
//! [`Error::as_plan`]) tells which endpoint lies on what danger and where the nearest
//! navigable water is.
//!
//! ```
//! use encroute::grid::{CellSize, VesselProfile};
//! use encroute::planner::{Algorithm, PlanError, PlanOptions};
//! use encroute::s57::LonLat;
//! use encroute::Encroute;
//!
//! let noaa = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/noaa");
//! let env = Encroute::builder()
//!     .chart(format!("{noaa}/US5AK5SI/US5AK5SI.000"))
//!     .chart(format!("{noaa}/US5AK5SJ/US5AK5SJ.000"))
//!     .vessel(VesselProfile::new(2.0).with_ukc(0.5))
//!     .cell(CellSize::Metres(25.0))
//!     .build()?;
//!
//! // Across the seam between the two cells.
//! let (from, to) = (LonLat::new(-151.420, 59.585), LonLat::new(-151.255, 59.610));
//! let route = env.plan(from, to, &PlanOptions::new(Algorithm::ImprovedAStar))?;
//! assert_eq!(route.metrics.potential_hazards, 0);
//! assert_eq!(env.blocked_leg(&route), None);
//!
//! // A start on the drying flats is refused, saying why and where the water is.
//! let on_flats = LonLat::new(-151.45, 59.624);
//! let e = env.plan(on_flats, to, &PlanOptions::default()).unwrap_err();
//! assert!(matches!(e.as_plan(), Some(PlanError::Blocked { .. })), "{e}");
//! println!("{e}");
//! # Ok::<(), encroute::Error>(())
//! ```

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use encroute_grid::{
    CellSize, Danger, GridError, GridSpec, NavGrid, Region, VesselProfile, Zone, Zones,
};
use encroute_planner::{Field, PlanError, PlanOptions, Planner, Route};
use encroute_s57::{Chart, LonLat, OpenOptions};

pub use crate::comparison::Comparison;

/// Everything that can go wrong on the way from charts to a route, by stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No chart was given to the builder.
    #[error(
        "no charts were given: add S-57 base cells (.000), exchange-set catalogues (CATALOG.031) \
         or directories holding them"
    )]
    NoCharts,
    /// The charts could not be read (the error names the file and what was wrong;
    /// [`describe_chart_error`](crate::describe_chart_error) words it for a user).
    #[error(transparent)]
    Chart(#[from] encroute_s57::Error),
    /// The grid could not be built (region outside the charts, too large, no coverage, bad
    /// vessel or cell size).
    #[error(transparent)]
    Grid(#[from] GridError),
    /// No route: an endpoint is outside the grid or on a danger, or the goal is unreachable.
    /// (Boxed: the planner's explanation is large, and `Result<Route, Error>` stays small.)
    #[error(transparent)]
    Plan(Box<PlanError>),
    /// The portfolio could not be opened, or one of its cells could not be decoded.
    #[error(transparent)]
    Portfolio(#[from] encroute_portfolio::Error),
    /// An endpoint lies outside every cell's data coverage (M_COVR CATCOV 1) of the portfolio.
    #[error(
        "{which} {} lies outside every chart's coverage (the charts cover {extent}); give a position on the charts or add the chart that covers it",
        encroute_planner::Position(*.at)
    )]
    OutsideCoverage {
        /// Which endpoint.
        which: encroute_planner::Endpoint,
        /// The position asked for.
        at: LonLat,
        /// The box of every cell's coverage.
        extent: encroute_s57::BBox,
    },
    /// A route file could not be read (the error names the file and, where it can, the
    /// waypoint and line).
    #[error(transparent)]
    Import(#[from] crate::import::ImportError),
    /// A keep-out or keep-in zone file could not be used.
    #[error(transparent)]
    Zones(#[from] crate::import::zones::ZoneFileError),
    /// A route could not be checked (a bad vessel or corridor, a leg the check cannot measure).
    #[error(transparent)]
    Check(#[from] encroute_check::CheckError),
}

impl From<PlanError> for Error {
    fn from(e: PlanError) -> Self {
        Error::Plan(Box::new(e))
    }
}

impl Error {
    /// The planner's explanation when planning failed ([`Error::Plan`]), to match on.
    pub fn as_plan(&self) -> Option<&PlanError> {
        match self {
            Error::Plan(p) => Some(p),
            _ => None,
        }
    }
}

/// The entry point: `Encroute::builder()…build()`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Encroute;

impl Encroute {
    /// A builder with no charts, the default vessel ([`VesselProfile::default`]: 1 m draft) and
    /// 50 m cells over the charts' coverage.
    pub fn builder() -> EnvironmentBuilder {
        EnvironmentBuilder::default()
    }

    /// A builder for a whole portfolio: ENC_ROOT directories, `CATALOG.031` files, directories
    /// of cells or base cells, indexed once; routes between any two positions in it choose
    /// their cells and follow the charts' resolution ([`crate::voyage`]).
    pub fn portfolio<I, P>(paths: I) -> crate::voyage::PortfolioBuilder
    where
        I: IntoIterator<Item = P>,
        P: Into<PathBuf>,
    {
        crate::voyage::PortfolioBuilder::new(paths.into_iter().map(Into::into).collect())
    }
}

/// Where the chart of an [`Environment`] comes from.
#[derive(Debug, Clone)]
enum Source {
    Paths(Vec<PathBuf>),
    Decoded(Box<Chart>),
}

/// Collects charts, vessel and grid spec for [`Environment`]s.
#[derive(Debug, Clone)]
pub struct EnvironmentBuilder {
    source: Source,
    open_options: OpenOptions,
    vessel: VesselProfile,
    /// Zones added with [`avoid`](EnvironmentBuilder::avoid) and
    /// [`within`](EnvironmentBuilder::within), added to the vessel's own at build.
    zones: Zones,
    spec: GridSpec,
}

impl Default for EnvironmentBuilder {
    fn default() -> Self {
        Self {
            source: Source::Paths(Vec::new()),
            open_options: OpenOptions::default(),
            vessel: VesselProfile::default(),
            zones: Zones::default(),
            spec: GridSpec::metres(DEFAULT_CELL_M),
        }
    }
}

/// The default cell size of a builder, metres.
pub const DEFAULT_CELL_M: f64 = 50.0;

impl EnvironmentBuilder {
    /// Adds charts: S-57 base cells (`.000`, the updates beside them are applied),
    /// exchange-set catalogues (`CATALOG.031`) or directories holding either (see
    /// [`encroute_s57::open_any`]). Replaces a chart given with [`decoded`](Self::decoded).
    pub fn charts<I, P>(mut self, paths: I) -> Self
    where
        I: IntoIterator<Item = P>,
        P: Into<PathBuf>,
    {
        let mut list = match self.source {
            Source::Paths(list) => list,
            Source::Decoded(_) => Vec::new(),
        };
        list.extend(paths.into_iter().map(Into::into));
        self.source = Source::Paths(list);
        self
    }

    /// Adds one chart path (as [`charts`](Self::charts)).
    pub fn chart(self, path: impl Into<PathBuf>) -> Self {
        self.charts([path.into()])
    }

    /// Uses a chart that is already decoded instead of reading files (replaces any paths).
    pub fn decoded(mut self, chart: Chart) -> Self {
        self.source = Source::Decoded(Box::new(chart));
        self
    }

    /// How the chart files are read (update files applied or not, file size limit).
    pub fn open_options(mut self, options: OpenOptions) -> Self {
        self.open_options = options;
        self
    }

    /// The vessel the grid is built for (its own [`zones`](VesselProfile::zones) are kept, and
    /// those of [`avoid`](Self::avoid) and [`within`](Self::within) added to them).
    pub fn vessel(mut self, vessel: VesselProfile) -> Self {
        self.vessel = vessel;
        self
    }

    /// Adds a keep-out zone: the route never touches it nor comes within its clearance
    /// ([`encroute_grid::zones`]). A zone that is not usable (no polygon, a ring of fewer than
    /// three positions, a bad clearance) makes [`build`](Self::build) fail with
    /// [`Error::Grid`] naming it.
    pub fn avoid(mut self, zone: Zone) -> Self {
        self.zones.avoid.push(zone);
        self
    }

    /// Adds a keep-in zone: the route stays inside the union of the keep-in zones (see
    /// [`avoid`](Self::avoid) for errors).
    pub fn within(mut self, zone: Zone) -> Self {
        self.zones.within.push(zone);
        self
    }

    /// The cell size: metres in a local transverse Mercator projection, or degrees (the
    /// paper's 0.005°).
    pub fn cell(mut self, cell: CellSize) -> Self {
        self.spec.cell = cell;
        self
    }

    /// Grids only this box (degrees) instead of the charts' whole coverage.
    pub fn region(mut self, region: encroute_s57::BBox) -> Self {
        self.spec = self.spec.with_region(region);
        self
    }

    /// Grids only this box, given as `--bbox` gives it: south, west, north, east (degrees). A
    /// convenience for [`Self::region`].
    pub fn bbox(self, south: f64, west: f64, north: f64, east: f64) -> Self {
        self.region(encroute_s57::BBox::new(west, south, east, north))
    }

    /// The most memory the grid build may use, bytes (default 2 GiB).
    pub fn memory_limit(mut self, bytes: u64) -> Self {
        self.spec = self.spec.with_memory_limit(bytes);
        self
    }

    /// The whole grid spec at once (region, cell size, memory limit).
    pub fn spec(mut self, spec: GridSpec) -> Self {
        self.spec = spec;
        self
    }

    /// Decodes the charts and builds the vessel's grid.
    ///
    /// # Errors
    /// [`Error::NoCharts`] when no chart was given; [`Error::Chart`] when a chart cannot be
    /// read (missing file, not S-57, malformed); [`Error::Grid`] when the grid cannot be built
    /// (a bad vessel length or cell size, a box outside the charts, too many cells for the
    /// memory limit, no coverage).
    pub fn build(self) -> Result<Environment, Error> {
        let start = Instant::now();
        let chart = match self.source {
            Source::Decoded(chart) => *chart,
            Source::Paths(paths) if paths.is_empty() => return Err(Error::NoCharts),
            Source::Paths(paths) => {
                encroute_portfolio::open_in_force(&paths, &self.open_options)?.chart
            }
        };
        let decode = start.elapsed();
        let mut vessel = self.vessel;
        vessel.zones.avoid.extend(self.zones.avoid);
        vessel.zones.within.extend(self.zones.within);
        let mut env = Environment::new(chart, vessel, self.spec)?;
        env.timings.decode = decode;
        Ok(env)
    }
}

/// How long the stages of an [`Environment`] took.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Timings {
    /// Reading and decoding the charts (zero for a chart given decoded).
    pub decode: Duration,
    /// Building the grid.
    pub grid: Duration,
}

/// A decoded chart and the navigability grid of one vessel on it: plan any number of routes.
#[derive(Debug, Clone)]
pub struct Environment {
    chart: Chart,
    vessel: VesselProfile,
    spec: GridSpec,
    grid: NavGrid,
    timings: Timings,
}

impl Environment {
    /// Builds the grid of `vessel` on `chart`.
    ///
    /// # Errors
    /// [`Error::Grid`] as [`encroute_grid::build`].
    pub fn new(chart: Chart, vessel: VesselProfile, spec: GridSpec) -> Result<Self, Error> {
        Self::try_new(chart, vessel, spec).map_err(|failed| failed.1)
    }

    /// As [`new`](Self::new), giving the chart back with the error when the grid cannot be
    /// built (to try another vessel or spec without decoding again).
    ///
    /// # Errors
    /// The chart and [`Error::Grid`] as [`encroute_grid::build`].
    pub fn try_new(
        chart: Chart,
        vessel: VesselProfile,
        spec: GridSpec,
    ) -> Result<Self, Box<(Chart, Error)>> {
        let start = Instant::now();
        let grid = match encroute_grid::build(&chart, &vessel, &spec) {
            Ok(grid) => grid,
            Err(e) => return Err(Box::new((chart, e.into()))),
        };
        Ok(Self {
            chart,
            vessel,
            spec,
            grid,
            timings: Timings {
                decode: Duration::ZERO,
                grid: start.elapsed(),
            },
        })
    }

    /// Builds a new grid for another vessel or grid spec from the chart already decoded. On
    /// error the environment keeps its previous grid.
    ///
    /// # Errors
    /// [`Error::Grid`] as [`encroute_grid::build`].
    pub fn regrid(&mut self, vessel: VesselProfile, spec: GridSpec) -> Result<(), Error> {
        let start = Instant::now();
        let grid = encroute_grid::build(&self.chart, &vessel, &spec)?;
        self.grid = grid;
        self.vessel = vessel;
        self.spec = spec;
        self.timings.grid = start.elapsed();
        Ok(())
    }

    /// The decoded chart (every cell, feature and decoding problem).
    pub fn chart(&self) -> &Chart {
        &self.chart
    }

    /// The navigability grid.
    pub fn grid(&self) -> &NavGrid {
        &self.grid
    }

    /// The vessel the grid was built for.
    pub fn vessel(&self) -> &VesselProfile {
        &self.vessel
    }

    /// The spec the grid was built with.
    pub fn spec(&self) -> &GridSpec {
        &self.spec
    }

    /// How long decoding and building took.
    pub fn timings(&self) -> Timings {
        self.timings
    }

    /// The chart's dangers for the vessel (what the grid blocks, feature by feature), for
    /// maps and exports.
    pub fn dangers(&self) -> Vec<Danger<'_>> {
        encroute_grid::dangers(&self.chart, &self.vessel)
    }

    /// Takes the chart and grid apart.
    pub fn into_parts(self) -> (Chart, NavGrid) {
        (self.chart, self.grid)
    }

    /// A planner on this grid that reuses its search buffers (12 bytes per cell) across
    /// routes: the way to plan many routes quickly.
    pub fn planner(&self) -> Planner<'_> {
        Planner::new(&self.grid)
    }

    /// What [`crate::batch::plan_each`] plans many pairs on: this grid, checked against this
    /// chart for this vessel.
    pub fn target(&self) -> crate::batch::Target<'_> {
        crate::batch::Target {
            grid: &self.grid,
            charts: vec![&self.chart],
            vessel: Some(&self.vessel),
            landmarks: None,
            spec: Some(&self.spec),
        }
    }

    /// Plans one route from `from` to `to` (see [`Planner::plan`]).
    ///
    /// # Errors
    /// [`Error::Plan`]: [`PlanError::OutsideGrid`] for an endpoint outside the grid (outside
    /// the charts, or outside the box gridded), [`PlanError::Blocked`] for an endpoint on a
    /// danger (or outside the charts' coverage) that `options.snap` does not allow to move,
    /// [`PlanError::Explained`] when the goal cannot be reached (where the way nearest to open
    /// is blocked, by what, and what opens it: see [`explained`](Self::explained)),
    /// [`PlanError::InvalidOption`] for a bad snap distance.
    pub fn plan(&self, from: LonLat, to: LonLat, options: &PlanOptions) -> Result<Route, Error> {
        self.planner()
            .plan(from, to, options)
            .map_err(|e| Error::from(self.explained(e, options)))
    }

    /// `e`, a failure of [`plan`](Self::plan) with `options` (or of a [`planner`](Self::planner)
    /// on this grid), explained when it says the endpoints are in separate waters:
    /// [`PlanError::Explained`] with the way nearest to open, where and by what it is blocked,
    /// and the vessel values that open it, checked by planning on a grid built for them from
    /// this chart and spec ([`crate::no_route`]). Any other error is returned as it is.
    pub fn explained(&self, e: PlanError, options: &PlanOptions) -> PlanError {
        let charts = [&self.chart];
        let rebuild = crate::no_route::Rebuild {
            charts: &charts,
            spec: &self.spec,
        };
        crate::no_route::explained(e, &self.grid, &self.vessel, Some(rebuild), options)
    }

    /// The optimal cost to `goal` from every cell that can reach it, in one backward sweep of
    /// the water ([`Planner::field_to`]; the field keeps 5 bytes per cell), from which
    /// [`Field::route_from`] reads the route from any start in time proportional to the route:
    /// the cost of an exact grid search (Dijkstra, A*, the improved A*, the fast search) under
    /// `options`' weights, with the smoothing and metrics of [`plan`](Self::plan). The way to
    /// plan several starts to one goal.
    ///
    /// # Errors
    /// [`Error::Plan`] for the goal, as [`plan`](Self::plan): [`PlanError::OutsideGrid`],
    /// [`PlanError::Blocked`] (unless `options.snap` moves it), [`PlanError::InvalidOption`],
    /// [`PlanError::TooLarge`].
    pub fn field_to(&self, goal: LonLat, options: &PlanOptions) -> Result<Field<&NavGrid>, Error> {
        Ok(self.planner().field_to(goal, options)?)
    }

    /// The paper's Table 1: every algorithm of [`Algorithm::ALL`] (the paper's, then Theta*
    /// and the fast search: ten rows), without and then with smoothing, each with its default
    /// safety weights (on for the improved A*, Theta* and the fast search, off for Dijkstra
    /// and A*); endpoints are not moved.
    ///
    /// # Errors
    /// As [`plan`](Self::plan) (the first route that fails stops the comparison: every
    /// algorithm sees the same endpoints, so a refused endpoint or an unreachable goal is the
    /// same for all).
    pub fn compare(&self, from: LonLat, to: LonLat) -> Result<Comparison, Error> {
        self.compare_with(from, to, None)
    }

    /// As [`compare`](Self::compare), moving a blocked endpoint at most `snap` metres to
    /// navigable water (see [`PlanOptions::snap`]).
    ///
    /// # Errors
    /// As [`compare`](Self::compare).
    pub fn compare_with(
        &self,
        from: LonLat,
        to: LonLat,
        snap: Option<f64>,
    ) -> Result<Comparison, Error> {
        Comparison::plan(&self.grid, from, to, &Comparison::table1(snap))
    }

    /// The report of a route planned on this environment, with the vector route check of
    /// its waypoints for this vessel (corridor: the hazard clearance; best-scale overlap):
    /// the true clearance, the nearest danger and the areas with special conditions on the
    /// way ([`RouteReport::with_check`]). A route of one waypoint has no leg to check.
    ///
    /// # Errors
    /// As [`check`](Self::check).
    pub fn report(&self, route: &Route) -> Result<crate::report::RouteReport, Error> {
        crate::report::RouteReport::checked(route, &[&self.chart], &self.vessel)
    }

    /// The vector route check of a route planned on this environment, for this vessel
    /// ([`check_planned`](crate::report::check_planned)); `None` for a route of one waypoint.
    ///
    /// # Errors
    /// As [`check`](Self::check).
    pub fn check_planned(
        &self,
        route: &Route,
    ) -> Result<Option<encroute_check::RouteCheck>, Error> {
        crate::report::check_planned(route, &[&self.chart], &self.vessel)
    }

    /// Checks `route` against this environment's charts, on their vector geometry (not the
    /// grid), for `options`' vessel, corridor and overlap policy: see [`encroute_check`].
    ///
    /// # Errors
    /// [`Error::Check`] for a vessel or corridor that cannot be used or a leg the check
    /// cannot measure (across the antimeridian, beyond 85° of latitude).
    pub fn check(
        &self,
        route: &encroute_check::Route,
        options: &encroute_check::CheckOptions,
    ) -> Result<encroute_check::RouteCheck, Error> {
        Ok(encroute_check::check(&[&self.chart], route, options)?)
    }

    /// The index of the first leg of `route` (0 = from waypoint 0 to waypoint 1) whose straight
    /// line between the waypoints touches a blocked cell of this grid, corners included, or
    /// whose waypoint lies outside the grid; `None` when every leg stays in free cells. Use it
    /// to check a route planned earlier against a grid built later (a new vessel, an updated
    /// chart) with the same frame.
    pub fn blocked_leg(&self, route: &Route) -> Option<usize> {
        let grid = &self.grid;
        let index = |p: LonLat| grid.cell_of(p).and_then(|c| grid.index(c));
        let cells: Vec<Option<usize>> = route.waypoints.iter().map(|&p| index(p)).collect();
        if let [only] = cells.as_slice() {
            return match only {
                Some(i) if !grid.is_blocked(*i) => None,
                _ => Some(0),
            };
        }
        cells.windows(2).position(|leg| match leg {
            [Some(a), Some(b)] => !encroute_planner::line_of_sight(grid, *a, *b),
            _ => true,
        })
    }

    /// What to tell the user when [`plan`](Self::plan) failed with `e`: the planner's sentence
    /// and what to do ([`crate::advice::plan_error_sentence`]), saying where the charts are
    /// when an endpoint lies outside them.
    pub fn plan_error_sentence(&self, e: &PlanError) -> String {
        let extent = covers_charts(&self.spec).then(|| {
            self.chart
                .bbox()
                .map(|b| format!(" (they cover {})", crate::advice::extent_text(&b)))
                .unwrap_or_default()
        });
        crate::advice::plan_error_sentence(e, extent.as_deref())
    }
}

/// The grid spec's cell size in words: `50 m` or `0.005°`.
pub fn cell_size_text(cell: CellSize) -> String {
    match cell {
        CellSize::Metres(m) => format!("{m} m"),
        CellSize::Degrees(d) => format!("{d}°"),
    }
}

/// Whether `spec` grids the charts' whole coverage (then an endpoint outside the grid is
/// outside the charts).
pub fn covers_charts(spec: &GridSpec) -> bool {
    matches!(spec.region, Region::Coverage)
}

/// The bundled demo chart, if it can be found: `tests/data/noaa/US4MD81M/US4MD81M.000` under
/// the current directory, under the directories above the running executable (a build in
/// `target/…` of a clone), or under the directory this crate was built from.
pub fn find_demo_chart() -> Option<PathBuf> {
    let mut roots: Vec<PathBuf> = Vec::new();
    if let Ok(dir) = std::env::current_dir() {
        roots.push(dir);
    }
    if let Ok(exe) = std::env::current_exe() {
        roots.extend(exe.ancestors().skip(1).take(4).map(Path::to_path_buf));
    }
    roots.push(PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    roots
        .into_iter()
        .map(|r| r.join(DEMO_CHART))
        .find(|p| p.is_file())
}

/// Where the demo chart lies in the repository.
pub const DEMO_CHART: &str = "tests/data/noaa/US4MD81M/US4MD81M.000";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_builder_without_charts_says_so() {
        let e = Encroute::builder().build().unwrap_err();
        assert!(matches!(e, Error::NoCharts));
        assert!(e.to_string().starts_with("no charts were given"));
    }

    #[test]
    fn a_missing_chart_is_a_chart_error() {
        let e = Encroute::builder()
            .chart("/nonexistent/XX000000.000")
            .build()
            .unwrap_err();
        assert!(matches!(e, Error::Chart(_)), "{e:?}");
        assert!(e.to_string().contains("XX000000.000"), "{e}");
    }

    #[test]
    fn a_decoded_chart_replaces_paths_and_back() {
        let b = Encroute::builder().chart("a.000").decoded(Chart::default());
        assert!(matches!(b.source, Source::Decoded(_)));
        let b = b.chart("b.000");
        assert!(matches!(&b.source, Source::Paths(p) if p == &[PathBuf::from("b.000")]));
        // An empty chart has no coverage: the grid says so.
        let e = Encroute::builder()
            .decoded(Chart::default())
            .build()
            .unwrap_err();
        assert!(matches!(e, Error::Grid(GridError::NoCoverage)), "{e:?}");
    }

    #[test]
    fn cell_sizes_read_as_words() {
        assert_eq!(cell_size_text(CellSize::Metres(50.0)), "50 m");
        assert_eq!(cell_size_text(CellSize::Degrees(0.005)), "0.005°");
        assert!(covers_charts(&GridSpec::metres(50.0)));
        assert!(!covers_charts(
            &GridSpec::metres(50.0).with_bbox(1.0, 2.0, 3.0, 4.0)
        ));
    }

    #[test]
    fn the_demo_chart_is_found_from_the_crate() {
        let p = find_demo_chart().expect("the bundled chart is in the repository");
        assert!(p.ends_with(DEMO_CHART));
    }
}
