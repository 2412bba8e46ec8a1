//! Every writer, each in a format that a reader we did not write accepts. Routes: GeoJSON
//! (RFC 7946, [`geojson`]), GPX 1.1 ([`gpx`]), RTZ 1.0 for ECDIS (IEC 61174, [`rtz`]), MCAP for
//! Foxglove ([`mod@mcap`]), a rosbag2 bag of standard ROS 2 messages with the grid
//! ([`ros2`]) and a PNG picture of the chart with the route ([`mod@png`]). Charts:
//! their features as GeoJSON, streamed ([`features_geojson`], whose geometry writer the route
//! exports' dangers use too). Grids: NumPy arrays with a JSON sidecar ([`grid_npy`], on the
//! `.npy` format writer [`npy`]) and a PNG ([`grid_png`], encoded as the route picture is).
//!
//! Every route writer writes to any [`std::io::Write`] and has a `*_file` twin that writes a
//! file atomically through [`crate::output::write_atomic`] (a temporary file in the same
//! directory, renamed when complete), so a route file is never left half-written.
//!
//! Positions are written as the planner computed them: in the XML formats with Rust's shortest
//! decimal form that reads back to the same `f64` (never an exponent, as `xsd:decimal`
//! requires), in JSON with the shortest round-trip form. A reader therefore gets back exactly
//! the coordinates of [`Route::waypoints`](encroute_planner::Route::waypoints).
//!
//! ```
//! use encroute::export::{geojson, gpx, rtz, RouteMeta};
//! use encroute::grid::{Frame, NavGrid};
//! use encroute::planner::{plan, PlanOptions};
//! use encroute::s57::LonLat;
//!
//! // 20 × 10 cells of 0.001°, open water.
//! let frame = Frame::Degrees { west: -76.40, north: 38.90, dlon: 0.001, dlat: 0.001 };
//! let grid = NavGrid::from_mask(frame, 20, 10, &[false; 200]).unwrap();
//! let route = plan(&grid, LonLat::new(-76.3985, 38.8985), LonLat::new(-76.3815, 38.8915),
//!                  &PlanOptions::default()).unwrap();
//! let meta = RouteMeta::new("Demo route");
//!
//! let mut json = Vec::new();
//! geojson::write_route(&mut json, &route, &meta).unwrap();
//! let mut gpx_bytes = Vec::new();
//! gpx::write_gpx(&mut gpx_bytes, &route, &meta).unwrap();
//! let mut rtz_bytes = Vec::new();
//! rtz::write_rtz(&mut rtz_bytes, &route, "Demo route", &rtz::RtzOptions::new(50.0)).unwrap();
//! assert!(String::from_utf8(rtz_bytes).unwrap().contains("geometryType=\"Loxodrome\""));
//! ```

use std::io;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use encroute_s57::LonLat;

use crate::report::ClearanceFigure;

mod draw;
pub mod features_geojson;
mod font;
pub mod formats;
pub mod geojson;
pub mod gpx;
pub mod grid_npy;
pub mod grid_png;
pub mod mcap;
pub mod npy;
pub mod png;
mod png_encode;
pub mod ros2;
pub mod rtz;
mod rule_areas;
pub mod tile;

/// What every export says about the route besides its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteMeta {
    /// The route's name (GPX `name`, GeoJSON property `name`, PNG title, MCAP metadata).
    pub name: String,
    /// When the route was planned (GPX `time`, MCAP message times).
    pub created: SystemTime,
    /// The route's report with its vector check ([`Environment::report`]
    /// (crate::Environment::report)), for the GeoJSON properties; `None`: the report of the
    /// route alone ([`RouteReport::of`](crate::report::RouteReport::of)).
    pub report: Option<crate::report::RouteReport>,
}

impl RouteMeta {
    /// A route named `name`, planned now ([`creation_time`]: `SOURCE_DATE_EPOCH` when set).
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            created: creation_time(),
            report: None,
        }
    }

    /// The same with the route's checked report (see [`report`](Self::report)).
    pub fn with_report(mut self, report: crate::report::RouteReport) -> Self {
        self.report = Some(report);
        self
    }

    /// The route's clearance as every file states it: its report's
    /// ([`RouteReport::clearance`](crate::report::RouteReport::clearance), the true clearance
    /// when the report was checked), else the grid's figure of `route` alone, under its own
    /// name ([`ClearanceFigure::of_grid`]).
    pub fn clearance(&self, route: &encroute_planner::Route) -> ClearanceFigure {
        self.report.as_ref().map_or_else(
            || ClearanceFigure::of_grid(route),
            crate::report::RouteReport::clearance,
        )
    }

    /// The same with a given creation time (for reproducible files).
    pub fn with_created(mut self, created: SystemTime) -> Self {
        self.created = created;
        self
    }
}

/// When files made now say they were made: now, or the time `SOURCE_DATE_EPOCH` gives (whole
/// seconds since 1970, the reproducible-builds convention) when it is set to such a number,
/// so that two runs write the same bytes (`plan route` and `plan serve`'s downloads alike).
pub fn creation_time() -> SystemTime {
    std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
        .and_then(|secs| UNIX_EPOCH.checked_add(Duration::from_secs(secs)))
        .unwrap_or_else(SystemTime::now)
}

/// `plan route`'s default name of a route: its endpoints (`38.9900 N 76.3700 W to …`).
pub fn route_name(from: LonLat, to: LonLat) -> String {
    format!(
        "{} to {}",
        encroute_planner::Position(from),
        encroute_planner::Position(to)
    )
}

/// The short name of waypoint `index` (0-based) as chartplotters show it: `WP001`, `WP002`, …
/// (`WP1000` and beyond for long routes; at most 10 characters up to index 99 999 998).
pub fn waypoint_name(index: usize) -> String {
    format!("WP{:03}", index.saturating_add(1))
}

/// An [`io::ErrorKind::InvalidInput`] error with `message`.
pub(crate) fn invalid(message: impl Into<String>) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, message.into())
}

/// The waypoints a line format writes: the route's waypoints checked (finite, latitude within
/// ±90°) with longitudes brought into [−180°, 180°), and a single waypoint doubled into a
/// zero-length leg (every line format needs two positions).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a route without waypoints or with a position that is
/// not a WGS-84 position.
pub(crate) fn line_positions(waypoints: &[LonLat]) -> io::Result<Vec<LonLat>> {
    if waypoints.is_empty() {
        return Err(invalid("the route has no waypoints"));
    }
    let mut out = Vec::with_capacity(waypoints.len().max(2));
    for (i, p) in waypoints.iter().enumerate() {
        if !(p.lon.is_finite() && p.lat.is_finite() && (-90.0..=90.0).contains(&p.lat)) {
            return Err(invalid(format!(
                "waypoint {} ({}, {}) is not a WGS-84 position",
                i + 1,
                p.lat,
                p.lon
            )));
        }
        let lon = if (-180.0..180.0).contains(&p.lon) {
            p.lon
        } else {
            (p.lon + 180.0).rem_euclid(360.0) - 180.0
        };
        out.push(LonLat::new(lon, p.lat));
    }
    if let [only] = out.as_slice() {
        let only = *only;
        out.push(only);
    }
    Ok(out)
}

/// Seconds and nanoseconds since the Unix epoch (0 for times before it).
pub(crate) fn unix_time(t: SystemTime) -> Duration {
    t.duration_since(UNIX_EPOCH).unwrap_or_default()
}

/// A time as an RFC 3339 / ISO 8601 UTC timestamp with whole seconds, e.g.
/// `2024-05-01T12:34:56Z` (the `xsd:dateTime` form GPX uses).
pub fn utc_timestamp(t: SystemTime) -> String {
    let secs = unix_time(t).as_secs();
    let days = secs / 86_400;
    let rem = secs % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The proleptic Gregorian date of `days` since 1970-01-01 (H. Hinnant's `civil_from_days`).
fn civil_from_days(days: u64) -> (u64, u64, u64) {
    let z = days + 719_468;
    let era = z / 146_097;
    let doe = z % 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + u64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
pub(crate) mod testing {
    use std::time::Duration;

    use encroute_grid::Cell;
    use encroute_planner::{Algorithm, Metrics, PlanOptions, Route};
    use encroute_s57::LonLat;

    /// A three-waypoint route with made-up but consistent metrics.
    pub fn route() -> Route {
        Route {
            options: PlanOptions::new(Algorithm::ImprovedAStar),
            path: vec![Cell::new(0, 0), Cell::new(1, 1), Cell::new(2, 2)],
            waypoint_cells: vec![Cell::new(0, 0), Cell::new(1, 1), Cell::new(2, 2)],
            waypoints: vec![
                LonLat::new(-76.37, 38.99),
                LonLat::new(-76.36123456789012, 38.9),
                LonLat::new(-76.349, 38.41),
            ],
            cost: 65_432.1,
            snaps: vec![],
            turns: None,
            metrics: Metrics {
                distance_nm: 34.5,
                route_nodes: 3,
                nodes_traversed: 1234,
                potential_hazards: 2,
                turns: 1,
                total_turn_deg: 12.5,
                min_clearance_m: 75.0,
                search_time: Duration::from_micros(1500),
                path_cost: 65_432.1,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_are_utc_calendar_dates() {
        assert_eq!(utc_timestamp(UNIX_EPOCH), "1970-01-01T00:00:00Z");
        let t = UNIX_EPOCH + Duration::from_secs(951_782_400 + 3661); // 2000-02-29 01:01:01
        assert_eq!(utc_timestamp(t), "2000-02-29T01:01:01Z");
        let t = UNIX_EPOCH + Duration::from_secs(1_735_689_599); // last second of 2024
        assert_eq!(utc_timestamp(t), "2024-12-31T23:59:59Z");
    }

    #[test]
    fn waypoint_names_are_short() {
        assert_eq!(waypoint_name(0), "WP001");
        assert_eq!(waypoint_name(998), "WP999");
        assert_eq!(waypoint_name(999), "WP1000");
        assert!(waypoint_name(99_999_998).len() <= 10);
    }

    #[test]
    fn line_positions_check_and_normalise() {
        assert!(line_positions(&[]).is_err());
        assert!(line_positions(&[LonLat::new(f64::NAN, 1.0)]).is_err());
        assert!(line_positions(&[LonLat::new(0.0, 91.0)]).is_err());
        let one = line_positions(&[LonLat::new(180.0, 1.0)]).unwrap();
        assert_eq!(one, [LonLat::new(-180.0, 1.0), LonLat::new(-180.0, 1.0)]);
        let p = line_positions(&[LonLat::new(-76.5, 38.0), LonLat::new(181.0, 0.0)]).unwrap();
        assert_eq!(p[0], LonLat::new(-76.5, 38.0));
        assert!((p[1].lon - -179.0).abs() < 1e-12);
    }
}
