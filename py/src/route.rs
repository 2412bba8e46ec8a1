//! `Route`: a planned route, its metrics and its exports (GeoJSON, GPX, RTZ, MCAP, PNG).

use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

use encroute::export::{self, geojson, gpx, mcap, png, rtz, RouteMeta};
use encroute::grid::{dangers, NavGrid, VesselProfile};
use encroute::planner::{self, Algorithm, Snap};
use encroute::report::RouteReport;
use encroute::s57::{self, LonLat};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::json_value;
use crate::{detached, Error};

/// The algorithm named `name` (as `ALGORITHMS` lists them).
pub(crate) fn algorithm(name: &str) -> Result<Algorithm, Error> {
    name.parse::<Algorithm>().map_err(|e| match e {
        planner::PlanError::InvalidOption { kind } => Error::Option(kind.to_string()),
        other => Error::from(other),
    })
}

/// The names of the algorithms, in the order of the paper's Table 1.
pub(crate) fn algorithm_names() -> Vec<&'static str> {
    Algorithm::ALL.iter().map(|a| a.name()).collect()
}

/// The metrics of a route as a dict: the keys of `plan route --json` (the facade's
/// [`RouteReport`] without its snaps and waypoints).
pub(crate) fn metrics_dict<'py>(
    py: Python<'py>,
    report: &RouteReport,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (key, value) in report.metrics_map() {
        d.set_item(key, json_value(py, &value)?)?;
    }
    Ok(d)
}

/// The snaps of a route as a list of dicts: `which`, `from`, `to` (`(lat, lon)`),
/// `distance_m` and `direction`.
pub(crate) fn snaps_list<'py>(py: Python<'py>, snaps: &[Snap]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for s in snaps {
        let d = PyDict::new(py);
        d.set_item("which", s.which.to_string())?;
        d.set_item("from", (s.from.lat, s.from.lon))?;
        d.set_item("to", (s.to.lat, s.to.lon))?;
        d.set_item("distance_m", s.distance_m)?;
        d.set_item("direction", s.direction.to_string())?;
        out.append(d)?;
    }
    Ok(out)
}

/// The waypoints as a GeoJSON LineString mapping (lon, lat), for shapely.
pub(crate) fn line_interface<'py>(
    py: Python<'py>,
    waypoints: &[LonLat],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut coords: Vec<(f64, f64)> = waypoints.iter().map(|p| (p.lon, p.lat)).collect();
    if let [only] = coords.as_slice() {
        let only = *only;
        coords.push(only);
    }
    d.set_item("type", "LineString")?;
    d.set_item("coordinates", coords)?;
    Ok(d)
}

/// The exports of a route, shared by [`Route`] and
/// [`PortfolioRoute`](crate::portfolio::PortfolioRoute): the text formats need only the route
/// and the vessel; MCAP and PNG also a grid and a chart to draw on.
pub(crate) struct Exports {
    pub(crate) route: Arc<planner::Route>,
    pub(crate) vessel: Option<VesselProfile>,
}

impl Exports {
    /// Runs `write` into a buffer with the GIL released and returns the text.
    fn text<F>(&self, py: Python<'_>, write: F) -> PyResult<String>
    where
        F: FnOnce(&planner::Route, &mut Vec<u8>) -> std::io::Result<()> + Send,
    {
        let route = Arc::clone(&self.route);
        let bytes = detached(py, move || {
            let mut out = Vec::new();
            write(&route, &mut out)?;
            Ok(out)
        })?;
        String::from_utf8(bytes)
            .map_err(|e| Error::Internal(format!("a writer produced invalid UTF-8: {e}")).into())
    }

    /// GeoJSON (RFC 7946), as `plan route --out` writes it: with the route's checked
    /// `report` in its properties, as the command line has it.
    pub(crate) fn geojson(
        &self,
        py: Python<'_>,
        name: &str,
        report: RouteReport,
    ) -> PyResult<String> {
        let meta = RouteMeta::new(name).with_report(report);
        self.text(py, move |r, out| geojson::write_route(out, r, &meta))
    }

    /// GPX 1.1, as `plan route --gpx` writes it (with the clearance of `report`).
    pub(crate) fn gpx(&self, py: Python<'_>, name: &str, report: RouteReport) -> PyResult<String> {
        let meta = RouteMeta::new(name).with_report(report);
        self.text(py, move |r, out| gpx::write_gpx(out, r, &meta))
    }

    /// RTZ 1.0, as `plan route --rtz` writes it (cross-track distance: the hazard clearance
    /// unless `xtd_m` is given; the clearance of `report` in `routeStatus`).
    pub(crate) fn rtz(
        &self,
        py: Python<'_>,
        name: &str,
        report: &RouteReport,
        xtd_m: Option<f64>,
        turn_radius_m: Option<f64>,
        vessel_name: Option<String>,
    ) -> PyResult<String> {
        let clearance = self.vessel.as_ref().map_or(0.0, |v| v.clearance);
        let mut options = rtz::RtzOptions::new(xtd_m.unwrap_or(clearance))
            .with_route_clearance(report.clearance());
        if let Some(t) = turn_radius_m {
            options.turn_radius_m = t;
        }
        options.vessel_name = vessel_name;
        let name = name.to_owned();
        self.text(py, move |r, out| rtz::write_rtz(out, r, &name, &options))
    }

    /// Writes an MCAP file: `grid`, the route on it, `chart`'s dangers for the vessel (its
    /// route message the GeoJSON with `report`).
    pub(crate) fn mcap(
        &self,
        py: Python<'_>,
        grid: Arc<NavGrid>,
        chart: Arc<s57::Chart>,
        path: PathBuf,
        name: &str,
        report: RouteReport,
    ) -> PyResult<()> {
        let route = Arc::clone(&self.route);
        let vessel = self.vessel.clone().unwrap_or_default();
        let meta = RouteMeta::new(name).with_report(report);
        detached(py, move || {
            let dangers = dangers(&chart, &vessel);
            let scene = mcap::McapScene {
                grid: &grid,
                route: &route,
                chart: &chart,
                dangers: &dangers,
                meta: &meta,
            };
            Ok(mcap::write_mcap_file(&path, &scene)?)
        })?;
        Ok(())
    }

    /// Writes a PNG picture of `chart`, `grid` and the route on it, with the vessel's areas
    /// and zones and the clearance of `report`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn png(
        &self,
        py: Python<'_>,
        grid: Arc<NavGrid>,
        chart: Arc<s57::Chart>,
        path: PathBuf,
        name: &str,
        size: u32,
        report: RouteReport,
    ) -> PyResult<()> {
        let route = Arc::clone(&self.route);
        let vessel = self.vessel.clone().unwrap_or_default();
        let meta = RouteMeta::new(name).with_report(report);
        detached(py, move || {
            let scene = png::PngScene {
                chart: &chart,
                grid: &grid,
                route: &route,
                meta: &meta,
                vessel: &vessel,
            };
            let options = png::PngOptions { map_side: size };
            Ok(png::write_png_file(&path, &scene, &options)?)
        })?;
        Ok(())
    }
}

/// A planned route: waypoints, metrics and exports.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Route {
    route: Arc<planner::Route>,
    grid: Arc<NavGrid>,
    chart: Option<Arc<s57::Chart>>,
    exports: Exports,
    /// The report, checked once on first use.
    report: OnceLock<RouteReport>,
}

impl Route {
    /// The route's report: checked against the chart it was planned on (the true clearance,
    /// the areas on the way), or the grid's figures alone for a grid made from arrays. The
    /// check runs once; later calls return its report.
    fn report(&self) -> Result<RouteReport, Error> {
        if let Some(r) = self.report.get() {
            return Ok(r.clone());
        }
        let report = match (&self.chart, &self.exports.vessel) {
            (Some(chart), Some(vessel)) => {
                RouteReport::checked(&self.route, &[chart.as_ref()], vessel)?
            }
            _ => RouteReport::of(&self.route),
        };
        Ok(self.report.get_or_init(|| report).clone())
    }

    pub(crate) fn new(
        route: planner::Route,
        grid: Arc<NavGrid>,
        chart: Option<Arc<s57::Chart>>,
        vessel: Option<VesselProfile>,
    ) -> Self {
        let route = Arc::new(route);
        Self {
            exports: Exports {
                route: Arc::clone(&route),
                vessel,
            },
            route,
            grid,
            chart,
            report: OnceLock::new(),
        }
    }

    fn chart_or_empty(&self) -> Arc<s57::Chart> {
        self.chart
            .clone()
            .unwrap_or_else(|| Arc::new(s57::Chart::default()))
    }
}

#[pymethods]
impl Route {
    /// The waypoints as `(lat, lon)` in degrees, start first.
    #[getter]
    fn waypoints(&self) -> Vec<(f64, f64)> {
        self.route
            .waypoints
            .iter()
            .map(|p| (p.lat, p.lon))
            .collect()
    }

    /// The metrics of `plan route --json` (distance in NM, nodes, hazards, turns, …);
    /// `min_clearance_m` is the true clearance from the charts' vector geometry when the route
    /// was planned on a chart, `grid_clearance_m` the distance to the nearest blocked cell.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        metrics_dict(py, &self.report()?)
    }

    /// The algorithm's name.
    #[getter]
    fn algorithm(&self) -> &'static str {
        self.route.options.algorithm.name()
    }

    /// The search objective: metres, weighted by the safety weights when the search was.
    #[getter]
    fn cost(&self) -> f64 {
        self.route.cost
    }

    /// The search's cells `(row, col)`, start first.
    #[getter]
    fn path(&self) -> Vec<(u32, u32)> {
        self.route.path.iter().map(|c| (c.row, c.col)).collect()
    }

    /// The cells `(row, col)` of the waypoints.
    #[getter]
    fn waypoint_cells(&self) -> Vec<(u32, u32)> {
        self.route
            .waypoint_cells
            .iter()
            .map(|c| (c.row, c.col))
            .collect()
    }

    /// Endpoints moved to navigable water because of `snap`: dicts with `which`, `from`,
    /// `to` (`(lat, lon)`), `distance_m` and `direction`.
    #[getter]
    fn snaps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        snaps_list(py, &self.route.snaps)
    }

    /// The radius of each waypoint's wheel-over arc, metres (0 at the start and the goal),
    /// when the vessel has a turn radius and the route was smoothed; `None` otherwise (the
    /// waypoints are corners). `metrics` does not list it; the exports carry it.
    #[getter]
    fn turn_radii(&self) -> Option<Vec<f64>> {
        self.route.turns.as_ref().map(|t| t.radii_m.clone())
    }

    /// The route as a GeoJSON LineString mapping (lon, lat), for shapely.
    #[getter]
    fn __geo_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        line_interface(py, &self.route.waypoints)
    }

    /// The route as GeoJSON (RFC 7946): a FeatureCollection with the line and the waypoints.
    #[pyo3(signature = (name = "encroute route"))]
    fn to_geojson(&self, py: Python<'_>, name: &str) -> PyResult<String> {
        self.exports.geojson(py, name, self.report()?)
    }

    /// The route as GPX 1.1 (a `rte` with one `rtept` per waypoint).
    #[pyo3(signature = (name = "encroute route"))]
    fn to_gpx(&self, py: Python<'_>, name: &str) -> PyResult<String> {
        self.exports.gpx(py, name, self.report()?)
    }

    /// The route as RTZ 1.0 for ECDIS (IEC 61174). `xtd_m` (cross-track distance) defaults to
    /// the vessel's hazard clearance.
    #[pyo3(signature = (name = "encroute route", *, xtd_m = None, turn_radius_m = None, vessel_name = None))]
    fn to_rtz(
        &self,
        py: Python<'_>,
        name: &str,
        xtd_m: Option<f64>,
        turn_radius_m: Option<f64>,
        vessel_name: Option<String>,
    ) -> PyResult<String> {
        self.exports
            .rtz(py, name, &self.report()?, xtd_m, turn_radius_m, vessel_name)
    }

    /// Writes an MCAP file for Foxglove: the grid, the route, the dangers and the waypoints.
    #[pyo3(signature = (path, name = "encroute route"))]
    fn write_mcap(&self, py: Python<'_>, path: PathBuf, name: &str) -> PyResult<()> {
        let grid = Arc::clone(&self.grid);
        self.exports
            .mcap(py, grid, self.chart_or_empty(), path, name, self.report()?)
    }

    /// Writes a rosbag2 bag (MCAP, CDR) to the directory `dir` (new or empty): `/route`
    /// (nav_msgs/msg/Path in a local ENU frame named `frame_id`, at `origin` `(lat, lon)`,
    /// default the route's start), `/route/geo` (geographic_msgs/msg/GeoPath) and `/grid`
    /// (nav_msgs/msg/OccupancyGrid); with `tf_parent`, `/tf_static` from that frame to the
    /// ENU frame (identity). `stamp`: seconds since 1970 or RFC 3339 (default now). Returns
    /// the origin, the topics and where the grid lies.
    #[pyo3(signature = (dir, *, frame_id = "map", origin = None, stamp = None, tf_parent = None))]
    fn write_ros2_bag<'py>(
        &self,
        py: Python<'py>,
        dir: PathBuf,
        frame_id: &str,
        origin: Option<(f64, f64)>,
        stamp: Option<Bound<'py, PyAny>>,
        tf_parent: Option<String>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let options =
            crate::ros2::options(frame_id.to_string(), origin, stamp.as_ref(), tf_parent)?;
        let grid = Arc::clone(&self.grid);
        crate::ros2::write(py, dir, Some(Arc::clone(&self.route)), Some(grid), options)
    }

    /// Writes a PNG picture of the chart, the grid and the route (`size`: the map's longer
    /// side in pixels).
    #[pyo3(signature = (path, name = "encroute route", *, size = 1400))]
    fn to_png(&self, py: Python<'_>, path: PathBuf, name: &str, size: u32) -> PyResult<()> {
        let grid = Arc::clone(&self.grid);
        self.exports.png(
            py,
            grid,
            self.chart_or_empty(),
            path,
            name,
            size,
            self.report()?,
        )
    }

    /// The name a chartplotter shows for waypoint `index` (0-based), e.g. `"WP001"`.
    #[staticmethod]
    fn waypoint_name(index: usize) -> String {
        export::waypoint_name(index)
    }

    fn __len__(&self) -> usize {
        self.route.waypoints.len()
    }

    fn __repr__(&self) -> String {
        let m = &self.route.metrics;
        format!(
            "<encroute.Route {}: {} waypoints, {:.3} NM, {} potential hazards>",
            self.algorithm(),
            self.route.waypoints.len(),
            m.distance_nm,
            m.potential_hazards
        )
    }
}
