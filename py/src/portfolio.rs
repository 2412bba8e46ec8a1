//! `Portfolio` and `PortfolioRoute`: a whole ENC portfolio indexed once, and routes across it
//! that pick their cells and follow the charts' resolution (the facade's
//! [`PortfolioEnvironment`]).
//!
//! The portfolio keeps its index and every cell it decoded between routes. The facade fixes
//! the cell size of its windows when it is built, so a `Portfolio` keeps one environment per
//! cell setting (`cell=None`, the charts' own, opened at once; each fixed size on first use);
//! the vessel is switched on an environment with `set_vessel`, under a write lock, while
//! routes for the same vessel plan side by side under read locks.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock, PoisonError, RwLock, TryLockError};

use encroute::grid::{NavGrid, VesselProfile};
use encroute::planner::PlanOptions;
use encroute::portfolio::{CacheLocation, IndexedCell, PortfolioOptions};
use encroute::s57::{self, LonLat, Severity};
use encroute::voyage;
use encroute::{Encroute, PortfolioEnvironment};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::bbox_tuple;
use crate::grid::Vessel;
use crate::route::{algorithm, line_interface, metrics_dict, snaps_list, Exports};
use crate::{detached, Error};

/// One environment, shared by the routes planned on it (they draw on it for MCAP and PNG).
type Env = RwLock<PortfolioEnvironment>;

/// Runs `work` on `env` set for `vessel`: under a read lock when it already is, else under the
/// write lock that switches it.
fn with_vessel<T>(
    env: &Env,
    vessel: &VesselProfile,
    work: impl FnOnce(&PortfolioEnvironment) -> T,
) -> T {
    {
        let shared = env.read().unwrap_or_else(PoisonError::into_inner);
        if shared.vessel() == vessel {
            return work(&shared);
        }
    }
    let mut own = env.write().unwrap_or_else(PoisonError::into_inner);
    if own.vessel() != vessel {
        own.set_vessel(vessel.clone());
    }
    work(&own)
}

/// What every environment of one portfolio is opened from.
struct Shared {
    paths: Vec<PathBuf>,
    options: PortfolioOptions,
    /// Windows at the resolution each chart calls for.
    charts: Arc<Env>,
    /// Windows of a fixed cell size (metres, by its bits), opened on first use.
    fixed: Mutex<HashMap<u64, Arc<Env>>>,
}

impl Shared {
    /// The environment for `cell` metres (`None`: the charts' own resolution).
    fn env(&self, cell: Option<f64>, vessel: &VesselProfile) -> Result<Arc<Env>, Error> {
        let Some(m) = cell else {
            return Ok(Arc::clone(&self.charts));
        };
        let mut fixed = self.fixed.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(env) = fixed.get(&m.to_bits()) {
            return Ok(Arc::clone(env));
        }
        let env = Encroute::portfolio(self.paths.iter().cloned())
            .options(self.options.clone())
            .vessel(vessel.clone())
            .cell_m(m)
            .build()?;
        let env = Arc::new(RwLock::new(env));
        fixed.insert(m.to_bits(), Arc::clone(&env));
        Ok(env)
    }
}

/// Where the index cache lives: `None` the default location, `False` none, else a directory.
fn cache_location(cache_dir: Option<&Bound<'_, PyAny>>) -> Result<CacheLocation, Error> {
    let Some(value) = cache_dir.filter(|v| !v.is_none()) else {
        return Ok(CacheLocation::Default);
    };
    if let Ok(flag) = value.extract::<bool>() {
        return if flag {
            Err(Error::Option(
                "cache_dir must be a directory, None (the default location) or False (no cache)"
                    .into(),
            ))
        } else {
            Ok(CacheLocation::Off)
        };
    }
    value
        .extract::<PathBuf>()
        .map(CacheLocation::Dir)
        .map_err(|_| {
            Error::Option(
                "cache_dir must be a directory, None (the default location) or False (no cache)"
                    .into(),
            )
        })
}

fn severity(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

fn cell_dict<'py>(py: Python<'py>, c: &IndexedCell) -> PyResult<Bound<'py, PyDict>> {
    let i = &c.info;
    let d = PyDict::new(py);
    d.set_item("name", &i.name)?;
    d.set_item("path", i.path.to_string_lossy())?;
    let updates: Vec<_> = i.updates.iter().map(|u| u.to_string_lossy()).collect();
    d.set_item("updates", updates)?;
    d.set_item("band", i.intended_usage)?;
    d.set_item("scale", i.scale)?;
    d.set_item("edition", i.edition)?;
    d.set_item("update", i.update)?;
    d.set_item("issue_date", &i.issue_date)?;
    d.set_item("update_date", &i.update_date)?;
    d.set_item("coverage_bbox", c.coverage_box.map(bbox_tuple))?;
    Ok(d)
}

/// An ENC portfolio: every cell under the paths given, indexed from its metadata and coverage
/// (cached on disk), decoded only when a route needs it and kept for the next.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Portfolio {
    shared: Arc<Shared>,
}

impl Portfolio {
    /// Runs `work` on the index (the charts-resolution environment's portfolio). While another
    /// thread switches that environment's vessel the lock is waited for without the GIL, so a
    /// getter never stalls every Python thread behind a route being planned.
    fn index<T>(
        &self,
        py: Python<'_>,
        work: impl FnOnce(&encroute::portfolio::Portfolio) -> T,
    ) -> T {
        let env = &self.shared.charts;
        loop {
            match env.try_read() {
                Ok(shared) => return work(shared.portfolio()),
                Err(TryLockError::Poisoned(e)) => return work(e.into_inner().portfolio()),
                Err(TryLockError::WouldBlock) => py.detach(|| {
                    drop(env.read());
                }),
            }
        }
    }
}

#[pymethods]
impl Portfolio {
    /// Indexes the cells under `paths` (one path or a list: `ENC_ROOT` directories,
    /// `CATALOG.031` files, directories of cells, base cells `.000`). `cache_dir`: where the
    /// index cache lives (`None`: `$ENCROUTE_CACHE_DIR`, `$XDG_CACHE_HOME/encroute` or
    /// `~/.cache/encroute`; `False`: no cache).
    #[staticmethod]
    #[pyo3(signature = (paths, *, cache_dir = None))]
    fn open(
        py: Python<'_>,
        paths: &Bound<'_, PyAny>,
        cache_dir: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let paths: Vec<PathBuf> = match paths.extract::<PathBuf>() {
            Ok(one) => vec![one],
            Err(_) => paths
                .extract()
                .map_err(|_| Error::Option("paths must be a path or a list of paths".into()))?,
        };
        if paths.is_empty() {
            return Err(Error::Option("no chart path given".into()).into());
        }
        let options = PortfolioOptions {
            cache: cache_location(cache_dir)?,
            ..PortfolioOptions::default()
        };
        let shared = detached(py, move || {
            let env = Encroute::portfolio(paths.iter().cloned())
                .options(options.clone())
                .build()?;
            Ok(Shared {
                paths,
                options,
                charts: Arc::new(RwLock::new(env)),
                fixed: Mutex::new(HashMap::new()),
            })
        })?;
        Ok(Self {
            shared: Arc::new(shared),
        })
    }

    /// The paths the portfolio was opened from.
    #[getter]
    fn paths(&self) -> Vec<String> {
        self.shared
            .paths
            .iter()
            .map(|p| p.to_string_lossy().into_owned())
            .collect()
    }

    /// Every cell in force, in discovery order: dicts with `name`, `path`, `updates`, `band`
    /// (intended usage 1–6), `scale`, `edition`, `update`, `issue_date`, `update_date` and
    /// `coverage_bbox` (`(west, south, east, north)` of its CATCOV 1 coverage).
    #[getter]
    fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        self.index(py, |p| {
            let out = PyList::empty(py);
            for c in p.cells() {
                out.append(cell_dict(py, c)?)?;
            }
            Ok(out)
        })
    }

    /// The cells an update cancelled (DSID EDTN 0), left out of `cells`: dicts with `name`,
    /// `path`, `by` (the cancelling update file), `update` and `issue_date`.
    #[getter]
    fn cancelled<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        self.index(py, |p| {
            let out = PyList::empty(py);
            for c in p.cancelled() {
                let d = PyDict::new(py);
                d.set_item("name", &c.cell.info.name)?;
                d.set_item("path", c.cell.info.path.to_string_lossy())?;
                d.set_item("by", c.cancellation.file.to_string_lossy())?;
                d.set_item("update", c.cancellation.update)?;
                d.set_item("issue_date", &c.cancellation.issue_date)?;
                out.append(d)?;
            }
            Ok(out)
        })
    }

    /// Problems of discovery and indexing, one line each as `plan info DIR` prints them
    /// (`"warning: FILE: message"`).
    #[getter]
    fn problems(&self, py: Python<'_>) -> Vec<String> {
        self.index(py, |p| {
            p.problems()
                .iter()
                .map(|q| format!("{}: {q}", severity(q.severity)))
                .collect()
        })
    }

    /// The box `(west, south, east, north)` of every cell's coverage.
    #[getter]
    fn extent(&self, py: Python<'_>) -> Option<(f64, f64, f64, f64)> {
        self.index(py, |p| p.extent().map(bbox_tuple))
    }

    /// How the index was made: `cached` and `summarised` cells, `cancelled` cells, `time_ms`.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.index(py, |p| p.stats());
        let d = PyDict::new(py);
        d.set_item("cached", s.cached)?;
        d.set_item("summarised", s.summarised)?;
        d.set_item("cancelled", s.cancelled)?;
        d.set_item("time_ms", s.elapsed.as_secs_f64() * 1e3)?;
        Ok(d)
    }

    /// How many cells are decoded and kept for the next route.
    #[getter]
    fn decoded(&self, py: Python<'_>) -> usize {
        self.index(py, |p| p.decoded_count())
    }

    /// The name of the cell whose data decides `position` (`(lat, lon)`): the largest-scale
    /// cell whose coverage holds it; `None` outside every coverage.
    fn governing(&self, py: Python<'_>, position: (f64, f64)) -> Option<String> {
        let (lat, lon) = position;
        self.index(py, |p| {
            p.governing(LonLat::new(lon, lat))
                .map(|i| p.cells()[i].info.name.clone())
        })
    }

    /// Plans a route from `start` to `goal` (`(lat, lon)`) for `vessel`, decoding only the
    /// cells it needs. `cell=None` plans each window at the resolution its largest-scale chart
    /// calls for; a number fixes the windows' cells to that many metres. `algorithm`,
    /// `weights`, `smooth` and `snap` as for `Grid.plan`; `avoid` and `within` keep-out and
    /// keep-in zones as for `Chart.grid`.
    #[pyo3(signature = (start, goal, vessel, algorithm = "improved-astar", *, weights = None, smooth = true, snap = None, cell = None, avoid = None, within = None))]
    #[allow(clippy::too_many_arguments)] // the Python signature: each keyword is an argument
    fn plan(
        &self,
        py: Python<'_>,
        start: (f64, f64),
        goal: (f64, f64),
        vessel: &Vessel,
        algorithm: &str,
        weights: Option<bool>,
        smooth: bool,
        snap: Option<f64>,
        cell: Option<f64>,
        avoid: Option<Vec<Bound<'_, PyAny>>>,
        within: Option<Vec<Bound<'_, PyAny>>>,
    ) -> PyResult<PortfolioRoute> {
        let mut options = PlanOptions::new(self::algorithm(algorithm)?);
        options.weights = weights.unwrap_or(options.weights);
        options.smooth = smooth;
        if let Some(s) = snap.filter(|s| !(s.is_finite() && *s >= 0.0)) {
            return Err(Error::Option(format!(
                "the snap distance must be a non-negative number of metres, not {s}"
            ))
            .into());
        }
        options.snap = snap;
        if let Some(m) = cell.filter(|m| !(m.is_finite() && *m > 0.0)) {
            return Err(Error::Option(format!(
                "cell must be a positive number of metres (or None: the charts' own), not {m}"
            ))
            .into());
        }
        let profile = crate::zones::with_zones(py, vessel.profile.clone(), avoid, within)?;
        let profile_kept = profile.clone();
        let shared = Arc::clone(&self.shared);
        let (env, route) = detached(py, move || {
            let env = shared.env(cell, &profile)?;
            let (from, to) = (lonlat(start), lonlat(goal));
            let route = with_vessel(&env, &profile, |e| e.plan(from, to, &options))?;
            Ok((env, route))
        })?;
        Ok(PortfolioRoute::new(route, env, profile_kept))
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.index(py, |p| p.cells().len())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        self.index(py, |p| {
            format!(
                "<encroute.Portfolio {} cells in force ({} cancelled), {} decoded>",
                p.cells().len(),
                p.cancelled().len(),
                p.decoded_count()
            )
        })
    }
}

fn lonlat((lat, lon): (f64, f64)) -> LonLat {
    LonLat::new(lon, lat)
}

/// What MCAP and PNG draw on: the overview grid of the route's box, its chart, and the route
/// on that grid.
struct Overview {
    exports: Exports,
    grid: Arc<NavGrid>,
    chart: Arc<s57::Chart>,
}

/// A route across a portfolio: waypoints, metrics, the windows it was planned in, and the
/// exports of `plan route`.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct PortfolioRoute {
    route: Arc<voyage::PortfolioRoute>,
    /// The route as the exporters take it (no single grid holds it).
    exports: Exports,
    env: Arc<Env>,
    vessel: VesselProfile,
    overview: OnceLock<Overview>,
    /// The report, checked once on first use.
    report: OnceLock<encroute::report::RouteReport>,
}

impl PortfolioRoute {
    /// The route's report with its vector check against the portfolio's cells around it
    /// ([`PortfolioEnvironment::report`]), as `plan route DIR` gives it.
    /// The check runs once; later calls return its report.
    fn report(&self, py: Python<'_>) -> PyResult<encroute::report::RouteReport> {
        if let Some(r) = self.report.get() {
            return Ok(r.clone());
        }
        let (env, route) = (Arc::clone(&self.env), Arc::clone(&self.route));
        let vessel = self.vessel.clone();
        let report = detached(py, move || {
            Ok(with_vessel(&env, &vessel, |e| e.report(&route))?)
        })?;
        Ok(self.report.get_or_init(|| report).clone())
    }

    fn new(route: voyage::PortfolioRoute, env: Arc<Env>, vessel: VesselProfile) -> Self {
        let exports = Exports {
            route: Arc::new(route.to_route()),
            vessel: Some(vessel.clone()),
        };
        Self {
            route: Arc::new(route),
            exports,
            env,
            vessel,
            overview: OnceLock::new(),
            report: OnceLock::new(),
        }
    }

    /// The overview grid and chart of the route's box (built once, on first use).
    fn overview(&self, py: Python<'_>) -> Result<&Overview, Error> {
        if let Some(o) = self.overview.get() {
            return Ok(o);
        }
        let (env, route, vessel) = (
            Arc::clone(&self.env),
            Arc::clone(&self.route),
            self.vessel.clone(),
        );
        let built = detached(py, move || {
            let (env, on_grid) = with_vessel(&env, &vessel, |e| e.overview(&route))?;
            let (chart, grid) = env.into_parts();
            Ok(Overview {
                exports: Exports {
                    route: Arc::new(on_grid),
                    vessel: Some(vessel),
                },
                grid: Arc::new(grid),
                chart: Arc::new(chart),
            })
        })?;
        // Another thread may have built it meanwhile: either is the same picture.
        let _ = self.overview.set(built);
        self.overview
            .get()
            .ok_or_else(|| Error::Internal("the overview was not kept".into()))
    }
}

#[pymethods]
impl PortfolioRoute {
    /// The waypoints as `(lat, lon)` in degrees, start first.
    #[getter]
    fn waypoints(&self) -> Vec<(f64, f64)> {
        self.route
            .waypoints
            .iter()
            .map(|p| (p.lat, p.lon))
            .collect()
    }

    /// The metrics of the whole route (the keys of `Route.metrics`): distance and turns over
    /// every waypoint; nodes, hazards, times and costs added up over the windows, the grid
    /// clearance their minimum; `min_clearance_m` the true clearance from the vector check
    /// against the portfolio's cells around the route.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let report = self.report(py)?;
        metrics_dict(py, &report)
    }

    /// The algorithm's name.
    #[getter]
    fn algorithm(&self) -> &'static str {
        self.route.options.algorithm.name()
    }

    /// The search objective, added up over the windows.
    #[getter]
    fn cost(&self) -> f64 {
        self.route.metrics.path_cost
    }

    /// The windows the route was planned in, start to goal: dicts with `cell_m`, `width`,
    /// `height` (cells), `charts` (chart cells its grid was built from), `waypoints` and
    /// `bbox` (`(west, south, east, north)`).
    #[getter]
    fn windows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for w in self.route.windows() {
            let d = PyDict::new(py);
            d.set_item("cell_m", w.cell_m)?;
            d.set_item("width", w.width)?;
            d.set_item("height", w.height)?;
            d.set_item("charts", w.charts)?;
            d.set_item("waypoints", w.waypoints)?;
            d.set_item("bbox", bbox_tuple(w.bbox))?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// The coarse level the windows followed, `{"cell_m", "cells"}`, or `None` when the
    /// route fitted one window.
    #[getter]
    fn coarse<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.route
            .coarse
            .as_ref()
            .map(|c| {
                let d = PyDict::new(py);
                d.set_item("cell_m", c.cell_m)?;
                d.set_item("cells", c.cells)?;
                Ok(d)
            })
            .transpose()
    }

    /// How many chart cells the route's grids were built from.
    #[getter]
    fn cells_used(&self) -> usize {
        self.route.cells_used
    }

    /// Wall time of planning, decoding included, in milliseconds.
    #[getter]
    fn time_ms(&self) -> f64 {
        self.route.elapsed.as_secs_f64() * 1e3
    }

    /// Endpoints moved to navigable water because of `snap` (dicts as in `Route.snaps`).
    #[getter]
    fn snaps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        snaps_list(py, &self.route.snaps)
    }

    /// The radius of each waypoint's wheel-over arc, metres, as in `Route.turn_radii` (each
    /// window's arcs fitted on its own grid; the joints between windows are corners).
    #[getter]
    fn turn_radii(&self) -> Option<Vec<f64>> {
        self.route.turns.as_ref().map(|t| t.radii_m.clone())
    }

    /// The first window whose part of the route leaves the free cells of its own grid, `None`
    /// when every leg stays in free cells (a check; it is always `None`).
    #[getter]
    fn blocked_window(&self, py: Python<'_>) -> PyResult<Option<usize>> {
        let route = Arc::clone(&self.route);
        Ok(detached(py, move || Ok(route.blocked_window()))?)
    }

    /// The route as a GeoJSON LineString mapping (lon, lat), for shapely.
    #[getter]
    fn __geo_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        line_interface(py, &self.route.waypoints)
    }

    /// The route as GeoJSON (RFC 7946), as `plan route DIR … --out` writes it.
    #[pyo3(signature = (name = "encroute route"))]
    fn to_geojson(&self, py: Python<'_>, name: &str) -> PyResult<String> {
        let report = self.report(py)?;
        self.exports.geojson(py, name, report)
    }

    /// The route as GPX 1.1, as `plan route DIR … --gpx` writes it.
    #[pyo3(signature = (name = "encroute route"))]
    fn to_gpx(&self, py: Python<'_>, name: &str) -> PyResult<String> {
        let report = self.report(py)?;
        self.exports.gpx(py, name, report)
    }

    /// The route as RTZ 1.0 for ECDIS, as `plan route DIR … --rtz` writes it (`xtd_m`
    /// defaults to the vessel's hazard clearance).
    #[pyo3(signature = (name = "encroute route", *, xtd_m = None, turn_radius_m = None, vessel_name = None))]
    fn to_rtz(
        &self,
        py: Python<'_>,
        name: &str,
        xtd_m: Option<f64>,
        turn_radius_m: Option<f64>,
        vessel_name: Option<String>,
    ) -> PyResult<String> {
        let report = self.report(py)?;
        self.exports
            .rtz(py, name, &report, xtd_m, turn_radius_m, vessel_name)
    }

    /// Writes an MCAP file for Foxglove, drawn on an overview grid of the route's box (built
    /// on first use, at the finest of the windows' cell sizes that fits).
    #[pyo3(signature = (path, name = "encroute route"))]
    fn write_mcap(&self, py: Python<'_>, path: PathBuf, name: &str) -> PyResult<()> {
        let report = self.report(py)?;
        let o = self.overview(py)?;
        o.exports.mcap(
            py,
            Arc::clone(&o.grid),
            Arc::clone(&o.chart),
            path,
            name,
            report,
        )
    }

    /// Writes a PNG picture of the route on the overview grid of its box (`size`: the map's
    /// longer side in pixels).
    #[pyo3(signature = (path, name = "encroute route", *, size = 1400))]
    fn to_png(&self, py: Python<'_>, path: PathBuf, name: &str, size: u32) -> PyResult<()> {
        let report = self.report(py)?;
        let o = self.overview(py)?;
        o.exports.png(
            py,
            Arc::clone(&o.grid),
            Arc::clone(&o.chart),
            path,
            name,
            size,
            report,
        )
    }

    fn __len__(&self) -> usize {
        self.route.waypoints.len()
    }

    fn __repr__(&self) -> String {
        let m = &self.route.metrics;
        format!(
            "<encroute.PortfolioRoute {}: {} waypoints, {:.3} NM, {} window(s), {} chart cells>",
            self.algorithm(),
            self.route.waypoints.len(),
            m.distance_nm,
            self.route.legs.len(),
            self.route.cells_used
        )
    }
}
