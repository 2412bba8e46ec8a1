//! The route as GPX 1.1 (namespace `http://www.topografix.com/GPX/1/1`), the exchange format
//! of chartplotters and handheld GPS units.
//!
//! ```xml
//! <gpx version="1.1" creator="encroute 0.1.0" xmlns="http://www.topografix.com/GPX/1/1">
//!   <metadata>
//!     <name>…</name><desc>12.34 NM, 7 waypoints, improved-astar …</desc>
//!     <time>2025-01-01T12:00:00Z</time>
//!     <bounds minlat=".." minlon=".." maxlat=".." maxlon=".."/>
//!   </metadata>
//!   <rte>
//!     <name>…</name><desc>…</desc>
//!     <rtept lat="38.99" lon="-76.37"><name>WP001</name></rtept>
//!     …
//!   </rte>
//! </gpx>
//! ```
//!
//! Waypoint names are [`waypoint_name`]s (`WP001`…), at most 10 characters, as many
//! chartplotters truncate longer ones. Element order follows the GPX 1.1 schema
//! (`metadataType`: name, desc, time, bounds; `rteType`: name, desc, rtept; `wptType`: name).
//! Text and attribute values are XML-escaped by `quick-xml`.

use std::io::{self, Write};
use std::path::Path;

use encroute_planner::Route;
use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;

use super::{line_positions, utc_timestamp, waypoint_name, RouteMeta};
use crate::output::{write_atomic, OutputError};

/// The GPX 1.1 namespace.
pub const GPX_NAMESPACE: &str = "http://www.topografix.com/GPX/1/1";

/// The one-line summary used as `desc`: distance, waypoints, algorithm, clearance.
pub fn summary(route: &Route) -> String {
    let m = &route.metrics;
    let clearance = if m.min_clearance_m.is_finite() {
        format!(", minimum clearance {:.0} m", m.min_clearance_m)
    } else {
        String::new()
    };
    format!(
        "{:.2} NM, {} waypoints, {} turns, planned by encroute ({}{}){clearance}. Not for navigation.",
        m.distance_nm,
        route.waypoints.len(),
        m.turns,
        route.options.algorithm,
        if route.options.weights {
            ", safety weights"
        } else {
            ""
        },
    )
}

/// Writes the route as GPX 1.1 (see the [module docs](self)).
///
/// A route of a single waypoint (start and goal in one cell) is written with that one point.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a route without waypoints or with a position that is
/// not a WGS-84 position; any I/O error from `out`.
pub fn write_gpx<W: Write>(out: W, route: &Route, meta: &RouteMeta) -> io::Result<()> {
    let mut points = line_positions(&route.waypoints)?;
    points.truncate(route.waypoints.len());
    let desc = summary(route);
    let creator = concat!("encroute ", env!("CARGO_PKG_VERSION"));
    let (mut minlat, mut minlon, mut maxlat, mut maxlon) = (90.0f64, 180.0f64, -90.0f64, -180.0f64);
    for p in &points {
        minlat = minlat.min(p.lat);
        maxlat = maxlat.max(p.lat);
        minlon = minlon.min(p.lon);
        maxlon = maxlon.max(p.lon);
    }
    let (minlat, minlon, maxlat, maxlon) = (
        minlat.to_string(),
        minlon.to_string(),
        maxlat.to_string(),
        maxlon.to_string(),
    );

    let mut w = Writer::new_with_indent(out, b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    w.create_element("gpx")
        .with_attributes([
            ("version", "1.1"),
            ("creator", creator),
            ("xmlns", GPX_NAMESPACE),
            ("xmlns:xsi", "http://www.w3.org/2001/XMLSchema-instance"),
            (
                "xsi:schemaLocation",
                "http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd",
            ),
        ])
        .write_inner_content(|w| {
            w.create_element("metadata").write_inner_content(|w| {
                text_element(w, "name", &meta.name)?;
                text_element(w, "desc", &desc)?;
                text_element(w, "time", &utc_timestamp(meta.created))?;
                w.create_element("bounds")
                    .with_attributes([
                        ("minlat", minlat.as_str()),
                        ("minlon", minlon.as_str()),
                        ("maxlat", maxlat.as_str()),
                        ("maxlon", maxlon.as_str()),
                    ])
                    .write_empty()?;
                Ok(())
            })?;
            w.create_element("rte").write_inner_content(|w| {
                text_element(w, "name", &meta.name)?;
                text_element(w, "desc", &desc)?;
                for (i, p) in points.iter().enumerate() {
                    let (lat, lon) = (p.lat.to_string(), p.lon.to_string());
                    w.create_element("rtept")
                        .with_attributes([("lat", lat.as_str()), ("lon", lon.as_str())])
                        .write_inner_content(|w| text_element(w, "name", &waypoint_name(i)))?;
                }
                Ok(())
            })?;
            Ok(())
        })?;
    w.get_mut().write_all(b"\n")
}

/// Writes the route as GPX 1.1 to `path` atomically.
///
/// # Errors
/// [`OutputError`] naming `path` when the route cannot be written (see [`write_gpx`]).
pub fn write_gpx_file(path: &Path, route: &Route, meta: &RouteMeta) -> Result<(), OutputError> {
    write_atomic(path, |w| write_gpx(w, route, meta))
}

/// `<name>text</name>`, escaped.
pub(crate) fn text_element<W: Write>(w: &mut Writer<W>, name: &str, text: &str) -> io::Result<()> {
    w.create_element(name)
        .write_text_content(BytesText::new(text))
        .map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::testing;

    #[test]
    fn gpx_has_the_route_points_and_escapes_names() {
        let route = testing::route();
        let meta = RouteMeta::new("Bay <Bridge> & \"south\"");
        let mut out = Vec::new();
        write_gpx(&mut out, &route, &meta).unwrap();
        let s = String::from_utf8(out).unwrap();
        assert!(s.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
        assert!(s.contains("xmlns=\"http://www.topografix.com/GPX/1/1\""));
        assert!(s.contains("<name>Bay &lt;Bridge&gt; &amp; &quot;south&quot;</name>"));
        assert!(s.contains("<rtept lat=\"38.9\" lon=\"-76.36123456789012\">"));
        assert_eq!(s.matches("<rtept ").count(), 3);
        assert!(s.contains("<name>WP003</name>"));
        // metadata: name before desc before time.
        let (n, d, t) = (
            s.find("<name>").unwrap(),
            s.find("<desc>").unwrap(),
            s.find("<time>").unwrap(),
        );
        assert!(n < d && d < t);
    }
}
