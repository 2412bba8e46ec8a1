//! The route as RFC 7946 GeoJSON: a FeatureCollection whose first Feature is the route, a
//! `LineString` through the waypoints (longitude, latitude), with the metrics as properties,
//! followed by one `Point` Feature per waypoint.
//!
//! Properties of the route Feature: `kind` (`"route"`), `name`, and the route's report
//! ([`RouteReport`], the keys of `plan route --json`) without its waypoints: `distance_nm`,
//! `route_nodes`, `nodes_traversed`, `potential_hazards`, `turns`, `total_turn_deg`,
//! `min_clearance_m` (`null` when the grid has no blocked cell: the clearance is unbounded),
//! `cost` (the search objective, metres, weighted when the search was), `time_ms` (search
//! time), `algorithm`, `weights`, `smoothed`, `snaps` (endpoints moved to navigable water:
//! which, from and to as `{lat, lon}`, distance in metres, direction), and, when the route was
//! checked against the charts ([`RouteMeta::report`](super::RouteMeta::report)), the true
//! clearance `min_clearance_m` with its `nearest_danger` and the `areas` with special
//! conditions on the way (`grid_clearance_m` is the grid's figure), and for a route planned
//! with a turn radius its `turn_radius` (the radius asked for, the waypoints mended for the
//! arcs and those whose arc is smaller). Properties of a waypoint: `kind` (`"waypoint"`),
//! `index` (0-based), `name` ([`waypoint_name`]), and for a route planned with a turn radius
//! `turn_radius_m`, the radius of its arc in metres (0 at the endpoints).
//!
//! [`dangers_collection`] writes the dangers of a chart for one vessel the same way (one
//! Feature per danger with its class, record id, cell and reason), for maps and for the MCAP
//! `/dangers` channel.

use std::io::{self, Write};
use std::path::Path;

use encroute_grid::{Danger, DangerShape};
use encroute_planner::Route;
use encroute_s57::{Chart, Geometry, LonLat};
use serde_json::{json, Map, Value};

use crate::report::RouteReport;

use super::features_geojson::write_geometry;
use super::{line_positions, waypoint_name, RouteMeta};
use crate::output::{write_atomic, OutputError};

/// The route as a GeoJSON FeatureCollection value (see the [module docs](self)).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a route without waypoints or with a position that is
/// not a WGS-84 position.
pub fn route_collection(route: &Route, meta: &RouteMeta) -> io::Result<Value> {
    let line = line_positions(&route.waypoints)?;
    let report = meta
        .report
        .clone()
        .unwrap_or_else(|| RouteReport::of(route));
    // Everything of the report but the waypoints, which are the line and the Points.
    let mut properties = report.to_map();
    properties.remove("waypoints");
    properties.insert("kind".into(), json!("route"));
    properties.insert("name".into(), json!(meta.name));
    let mut features = Vec::with_capacity(route.waypoints.len() + 1);
    features.push(json!({
        "type": "Feature",
        "properties": properties,
        "geometry": {
            "type": "LineString",
            "coordinates": line.iter().map(|&p| position(p)).collect::<Vec<_>>(),
        },
    }));
    // One Point per waypoint of the route (a doubled single waypoint is still one Point).
    for (i, &p) in line.iter().take(route.waypoints.len()).enumerate() {
        let mut properties = json!({ "kind": "waypoint", "index": i, "name": waypoint_name(i) });
        if let Some(r) = crate::report::turn_radius_at(route, i) {
            properties["turn_radius_m"] = json!(r);
        }
        features.push(json!({
            "type": "Feature",
            "properties": properties,
            "geometry": { "type": "Point", "coordinates": position(p) },
        }));
    }
    Ok(json!({ "type": "FeatureCollection", "features": features }))
}

/// Writes the route as GeoJSON (see the [module docs](self)) followed by a newline.
///
/// # Errors
/// As [`route_collection`], and any I/O error from `out`.
pub fn write_route<W: Write>(mut out: W, route: &Route, meta: &RouteMeta) -> io::Result<()> {
    let value = route_collection(route, meta)?;
    serde_json::to_writer(&mut out, &value)?;
    out.write_all(b"\n")
}

/// Writes the route as GeoJSON to `path` atomically.
///
/// # Errors
/// [`OutputError`] naming `path` when the route cannot be written (see [`write_route`]).
pub fn write_route_file(path: &Path, route: &Route, meta: &RouteMeta) -> Result<(), OutputError> {
    write_atomic(path, |w| write_route(w, route, meta))
}

/// The dangers of `chart` (as found by [`encroute_grid::dangers`] for one vessel) as a GeoJSON
/// FeatureCollection value: one Feature per danger, with properties `class` (object class
/// acronym), `rcid`, `cell` (cell name) and `why`, and the danger's geometry (a shallow
/// sounding as a `Point` with its depth as third coordinate).
pub fn dangers_collection(chart: &Chart, dangers: &[Danger<'_>]) -> Value {
    let features: Vec<Value> = dangers
        .iter()
        .filter_map(|d| {
            let feature = chart.features.get(d.feature)?;
            let geometry = match d.shape {
                DangerShape::Geometry(g) => geometry(g)?,
                DangerShape::Point(p) => geometry(&Geometry::Point(p))?,
            };
            let cell = chart
                .cells
                .get(feature.cell)
                .map_or("", |c| c.name.as_str());
            Some(json!({
                "type": "Feature",
                "properties": {
                    "class": feature.objl.to_string(),
                    "rcid": feature.rcid,
                    "cell": cell,
                    "why": d.why.to_string(),
                },
                "geometry": geometry,
            }))
        })
        .collect();
    json!({ "type": "FeatureCollection", "features": features })
}

/// A chart geometry as a GeoJSON geometry value, or `None` for no geometry or an empty one:
/// what [`write_geometry`] writes (the chart features' writer), read back. Numbers keep their
/// exact value (serde_json reads the shortest round-trip form back to the same `f64`).
pub fn geometry(g: &Geometry) -> Option<Value> {
    let mut bytes = Vec::new();
    // cannot fail: writing to a Vec, then reading back JSON we wrote.
    write_geometry(&mut bytes, g).ok()?;
    serde_json::from_slice::<Value>(&bytes)
        .ok()
        .filter(|v| !v.is_null())
}

fn position(p: LonLat) -> Value {
    json!([p.lon, p.lat])
}

/// The properties object of the route Feature of a collection made by [`route_collection`].
pub fn route_properties(collection: &Value) -> Option<&Map<String, Value>> {
    collection
        .get("features")?
        .get(0)?
        .get("properties")?
        .as_object()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::testing;

    #[test]
    fn the_route_is_a_line_string_with_its_metrics_and_points() {
        let route = testing::route();
        let mut out = Vec::new();
        write_route(&mut out, &route, &RouteMeta::new("Test")).unwrap();
        let v: Value = serde_json::from_slice(&out).unwrap();
        let features = v["features"].as_array().unwrap();
        assert_eq!(features.len(), 4);
        let line = &features[0]["geometry"]["coordinates"];
        assert_eq!(line[1][0].as_f64().unwrap(), -76.36123456789012);
        assert_eq!(line[1][1].as_f64().unwrap(), 38.9);
        let p = route_properties(&v).unwrap();
        assert_eq!(p["distance_nm"], 34.5);
        assert_eq!(p["algorithm"], "improved-astar");
        assert_eq!(p["time_ms"], 1.5);
        // The grid's figure; the true clearance needs the charts ([`RouteMeta::report`]).
        assert_eq!(p["grid_clearance_m"], 75.0);
        assert_eq!(p["min_clearance_m"], Value::Null);
        assert_eq!(features[3]["properties"]["name"], "WP003");
        assert_eq!(features[3]["geometry"]["type"], "Point");
        assert!(features[1]["properties"].get("turn_radius_m").is_none());
        assert!(p.get("turn_radius").is_none());
    }

    #[test]
    fn a_route_planned_with_a_turn_radius_gives_each_point_its_own() {
        let mut route = testing::route();
        route.turns = Some(encroute_planner::Turns {
            radius_m: 300.0,
            radii_m: vec![0.0, 120.0, 0.0],
            reduced: vec![encroute_planner::Reduced {
                waypoint: 1,
                radius_m: 120.0,
                why: encroute_planner::ReducedWhy::Legs,
            }],
            mended: 1,
        });
        let v = route_collection(&route, &RouteMeta::new("r")).unwrap();
        let f = v["features"].as_array().unwrap();
        let radii: Vec<f64> = f[1..]
            .iter()
            .map(|p| p["properties"]["turn_radius_m"].as_f64().unwrap())
            .collect();
        assert_eq!(radii, [0.0, 120.0, 0.0]);
        let t = &route_properties(&v).unwrap()["turn_radius"];
        assert_eq!(t["radius_m"], 300.0);
        assert_eq!(t["mended"], 1);
        assert_eq!(t["reduced"][0]["waypoint"], "WP002");
    }

    #[test]
    fn infinite_clearance_is_null_and_one_waypoint_is_a_zero_length_line() {
        let mut route = testing::route();
        route.metrics.min_clearance_m = f64::INFINITY;
        route.waypoints.truncate(1);
        let v = route_collection(&route, &RouteMeta::new("x")).unwrap();
        assert!(route_properties(&v).unwrap()["min_clearance_m"].is_null());
        let features = v["features"].as_array().unwrap();
        assert_eq!(features.len(), 2);
        assert_eq!(
            features[0]["geometry"]["coordinates"]
                .as_array()
                .unwrap()
                .len(),
            2
        );
        route.waypoints.clear();
        assert!(route_collection(&route, &RouteMeta::new("x")).is_err());
    }
}
