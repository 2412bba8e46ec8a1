//! The route as RFC 7946 GeoJSON: a FeatureCollection whose first Feature is the route, a
//! `LineString` through the waypoints (longitude, latitude), with the metrics as properties,
//! followed by one `Point` Feature per waypoint.
//!
//! Properties of the route Feature: `kind` (`"route"`), `name`, `distance_nm`, `route_nodes`,
//! `nodes_traversed`, `potential_hazards`, `turns`, `total_turn_deg`, `min_clearance_m`
//! (`null` when the grid has no blocked cell: the clearance is unbounded), `cost` (the search
//! objective, metres, weighted when the search was), `time_ms` (search time), `algorithm`,
//! `weights`, `smoothed`, and `snaps` (endpoints moved to navigable water: which, from, to,
//! distance in metres). Properties of a waypoint: `kind` (`"waypoint"`), `index` (0-based),
//! `name` ([`waypoint_name`]).
//!
//! [`dangers_collection`] writes the dangers of a chart for one vessel the same way (one
//! Feature per danger with its class, record id, cell and reason), for maps and for the MCAP
//! `/dangers` channel.

use std::io::{self, Write};
use std::path::Path;

use encroute_grid::{Danger, DangerShape};
use encroute_planner::Route;
use encroute_s57::{Chart, Geometry, LonLat, Polygon};
use serde_json::{json, Map, Value};

use super::{line_positions, waypoint_name, RouteMeta};
use crate::output::{write_atomic, OutputError};

/// The route as a GeoJSON FeatureCollection value (see the [module docs](self)).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a route without waypoints or with a position that is
/// not a WGS-84 position.
pub fn route_collection(route: &Route, meta: &RouteMeta) -> io::Result<Value> {
    let line = line_positions(&route.waypoints)?;
    let m = &route.metrics;
    let snaps: Vec<Value> = route
        .snaps
        .iter()
        .map(|s| {
            json!({
                "which": s.which.to_string(),
                "from": position(s.from),
                "to": position(s.to),
                "distance_m": s.distance_m,
            })
        })
        .collect();
    let properties = json!({
        "kind": "route",
        "name": meta.name,
        "distance_nm": m.distance_nm,
        "route_nodes": m.route_nodes,
        "nodes_traversed": m.nodes_traversed,
        "potential_hazards": m.potential_hazards,
        "turns": m.turns,
        "total_turn_deg": m.total_turn_deg,
        "min_clearance_m": finite(m.min_clearance_m),
        "cost": finite(route.cost),
        "time_ms": m.search_time.as_secs_f64() * 1000.0,
        "algorithm": route.options.algorithm.name(),
        "weights": route.options.weights,
        "smoothed": route.options.smooth,
        "snaps": snaps,
    });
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
        features.push(json!({
            "type": "Feature",
            "properties": { "kind": "waypoint", "index": i, "name": waypoint_name(i) },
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
                DangerShape::Point(p) => json!({ "type": "Point", "coordinates": position(p) }),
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

/// A chart geometry as a GeoJSON geometry value, or `None` for no geometry.
pub fn geometry(g: &Geometry) -> Option<Value> {
    let v = match g {
        Geometry::None => return None,
        Geometry::Point(p) => json!({ "type": "Point", "coordinates": position(*p) }),
        Geometry::Soundings(s) => json!({
            "type": "MultiPoint",
            "coordinates": s.iter().map(|s| json!([s.lon, s.lat, s.depth])).collect::<Vec<_>>(),
        }),
        Geometry::Line(chains) => match chains.as_slice() {
            [one] => json!({ "type": "LineString", "coordinates": ring(one) }),
            many => json!({
                "type": "MultiLineString",
                "coordinates": many.iter().map(|c| ring(c)).collect::<Vec<_>>(),
            }),
        },
        Geometry::Area(polygons) => match polygons.as_slice() {
            [one] => json!({ "type": "Polygon", "coordinates": polygon(one) }),
            many => json!({
                "type": "MultiPolygon",
                "coordinates": many.iter().map(polygon).collect::<Vec<_>>(),
            }),
        },
    };
    Some(v)
}

fn position(p: LonLat) -> Value {
    json!([p.lon, p.lat])
}

fn ring(points: &[LonLat]) -> Vec<Value> {
    points.iter().map(|&p| position(p)).collect()
}

fn polygon(p: &Polygon) -> Vec<Vec<Value>> {
    std::iter::once(ring(&p.exterior))
        .chain(p.holes.iter().map(|h| ring(h)))
        .collect()
}

/// A number, or `null` when it is not finite (JSON has no infinity).
fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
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
        assert_eq!(p["min_clearance_m"], 75.0);
        assert_eq!(features[3]["properties"]["name"], "WP003");
        assert_eq!(features[3]["geometry"]["type"], "Point");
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
