//! The route formats, each written the one way every front end writes it: `plan route`'s
//! files, the Python exports and `plan serve`'s downloads are the same bytes for the same
//! route, report and creation time.
//!
//! GeoJSON, GPX and RTZ are made from the route alone ([`write_plain`]); MCAP and PNG also
//! draw the grid and chart the route was planned on ([`write_drawn`]).
//!
//! ```
//! use encroute::export::formats::RouteFormat;
//!
//! let f: RouteFormat = "gpx".parse().unwrap();
//! assert_eq!((f.extension(), f.media_type()), ("gpx", "application/gpx+xml"));
//! assert!("kml".parse::<RouteFormat>().unwrap_err().contains("geojson, gpx, rtz, mcap, png"));
//! ```

use std::io::{self, Write};
use std::str::FromStr;

use encroute_planner::Route;

use super::{geojson, gpx, invalid, mcap, png, rtz, RouteMeta};
use crate::facade::Environment;

/// A format a route is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RouteFormat {
    /// GeoJSON (RFC 7946): the route's line with its metrics and report, and its waypoints.
    GeoJson,
    /// GPX 1.1: a `rte` of `rtept`s.
    Gpx,
    /// RTZ 1.0 (IEC 61174) for an ECDIS.
    Rtz,
    /// MCAP for Foxglove: the cost grid, route, dangers and waypoints.
    Mcap,
    /// A PNG picture of the chart, the grid and the route.
    Png,
}

impl RouteFormat {
    /// Every format, in the order the documentation lists them.
    pub const ALL: [RouteFormat; 5] = [
        RouteFormat::GeoJson,
        RouteFormat::Gpx,
        RouteFormat::Rtz,
        RouteFormat::Mcap,
        RouteFormat::Png,
    ];

    /// The format's name (as parsed): `geojson`, `gpx`, `rtz`, `mcap`, `png`.
    pub const fn name(self) -> &'static str {
        match self {
            RouteFormat::GeoJson => "geojson",
            RouteFormat::Gpx => "gpx",
            RouteFormat::Rtz => "rtz",
            RouteFormat::Mcap => "mcap",
            RouteFormat::Png => "png",
        }
    }

    /// The file name extension.
    pub const fn extension(self) -> &'static str {
        self.name()
    }

    /// The media type of a download (IANA's where one is registered).
    pub const fn media_type(self) -> &'static str {
        match self {
            RouteFormat::GeoJson => "application/geo+json",
            RouteFormat::Gpx => "application/gpx+xml",
            RouteFormat::Rtz => "application/xml",
            RouteFormat::Mcap => "application/octet-stream",
            RouteFormat::Png => "image/png",
        }
    }

    /// True for the formats drawn on the grid and chart (MCAP, PNG).
    pub const fn is_drawn(self) -> bool {
        matches!(self, RouteFormat::Mcap | RouteFormat::Png)
    }
}

impl FromStr for RouteFormat {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|f| f.name()).collect();
                format!(
                    "'{s}' is not a route format (give one of {})",
                    names.join(", ")
                )
            })
    }
}

/// Writes `route` as `format` from the route alone: GeoJSON, GPX, or RTZ named `rtz_name`
/// (`plan route` names it after its file) with `clearance_m` as each leg's cross-track
/// distance. Each states the route's clearance of `meta` ([`RouteMeta::clearance`]).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for MCAP and PNG (they need the grid: [`write_drawn`]) and
/// for a route a writer refuses; I/O errors from `out`.
pub fn write_plain<W: Write>(
    out: W,
    format: RouteFormat,
    route: &Route,
    meta: &RouteMeta,
    rtz_name: &str,
    clearance_m: f64,
) -> io::Result<()> {
    match format {
        RouteFormat::GeoJson => geojson::write_route(out, route, meta),
        RouteFormat::Gpx => gpx::write_gpx(out, route, meta),
        RouteFormat::Rtz => {
            let options =
                rtz::RtzOptions::new(clearance_m).with_route_clearance(meta.clearance(route));
            rtz::write_rtz(out, route, rtz_name, &options)
        }
        RouteFormat::Mcap | RouteFormat::Png => Err(invalid(format!(
            "a {} file is drawn on the grid the route was planned on, which was not given",
            format.name()
        ))),
    }
}

/// Writes `route` as `format`, planned on `env`: MCAP and PNG drawn with its grid, chart and
/// dangers, the other formats as [`write_plain`] with the vessel's clearance.
///
/// # Errors
/// As [`write_plain`], [`mcap::write_mcap`] and [`png::write_png`].
pub fn write_drawn<W: Write>(
    out: W,
    format: RouteFormat,
    env: &Environment,
    route: &Route,
    meta: &RouteMeta,
    rtz_name: &str,
) -> io::Result<()> {
    match format {
        RouteFormat::Mcap => {
            let dangers = env.dangers();
            let scene = mcap::McapScene {
                grid: env.grid(),
                route,
                chart: env.chart(),
                dangers: &dangers,
                meta,
            };
            mcap::write_mcap(out, &scene)
        }
        RouteFormat::Png => {
            let scene = png::PngScene {
                chart: env.chart(),
                grid: env.grid(),
                route,
                meta,
                vessel: env.vessel(),
            };
            png::write_png(out, &scene, &png::PngOptions::default())
        }
        plain => write_plain(out, plain, route, meta, rtz_name, env.vessel().clearance),
    }
}
