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
//! chartplotters truncate longer ones. A route planned with a turn radius
//! ([`Route::turns`]) gives each `rtept` the radius of its arc in metres in its `extensions`,
//! as `<encroute:turn_radius_m>` in the namespace [`ENCROUTE_GPX_NAMESPACE`] (GPX has no
//! element of its own for it; readers that do not know it skip it, as the schema lets them). Element order follows the GPX 1.1 schema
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

/// The namespace of encroute's own GPX extension elements (`turn_radius_m`).
pub const ENCROUTE_GPX_NAMESPACE: &str = "urn:x-encroute:gpx:1";

/// The one-line summary used as `desc`: distance, waypoints, algorithm and the route's
/// clearance as every output states it ([`RouteMeta::clearance`]).
pub fn summary(route: &Route, meta: &RouteMeta) -> String {
    let m = &route.metrics;
    format!(
        "{:.2} NM, {} waypoints, {} turns, planned by encroute ({}{}), {}. Not for navigation.",
        m.distance_nm,
        route.waypoints.len(),
        m.turns,
        route.options.algorithm,
        if route.options.weights {
            ", safety weights"
        } else {
            ""
        },
        meta.clearance(route),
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
    let desc = summary(route, meta);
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
    let mut attributes = vec![
        ("version", "1.1"),
        ("creator", creator),
        ("xmlns", GPX_NAMESPACE),
        ("xmlns:xsi", "http://www.w3.org/2001/XMLSchema-instance"),
        (
            "xsi:schemaLocation",
            "http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd",
        ),
    ];
    if route.turns.is_some() {
        attributes.push(("xmlns:encroute", ENCROUTE_GPX_NAMESPACE));
    }
    w.create_element("gpx")
        .with_attributes(attributes)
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
                    let radius = crate::report::turn_radius_at(route, i);
                    w.create_element("rtept")
                        .with_attributes([("lat", lat.as_str()), ("lon", lon.as_str())])
                        .write_inner_content(|w| {
                            text_element(w, "name", &waypoint_name(i))?;
                            if let Some(r) = radius {
                                w.create_element("extensions").write_inner_content(|w| {
                                    text_element(w, "encroute:turn_radius_m", &r.to_string())
                                })?;
                            }
                            Ok(())
                        })?;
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
        assert!(!s.contains("extensions") && !s.contains("encroute:"));
    }

    #[test]
    fn a_route_planned_with_a_turn_radius_gives_each_point_its_own() {
        let mut route = testing::route();
        route.turns = Some(encroute_planner::Turns {
            radius_m: 300.0,
            radii_m: vec![0.0, 250.5, 0.0],
            reduced: vec![],
            mended: 0,
        });
        let mut out = Vec::new();
        write_gpx(&mut out, &route, &RouteMeta::new("r")).unwrap();
        let s = String::from_utf8(out).unwrap();
        assert!(s.contains("xmlns:encroute=\"urn:x-encroute:gpx:1\""));
        assert!(s.contains("<encroute:turn_radius_m>250.5</encroute:turn_radius_m>"));
        assert_eq!(s.matches("<extensions>").count(), 3);
    }
}
