//! Routes from GeoJSON (RFC 7946), as map tools, GDAL and [`crate::export::geojson`] write
//! them.
//!
//! What is read, by the top-level object's `type`:
//! - `LineString`: its coordinates are the waypoints;
//! - `MultiLineString` of exactly one line: the same (several lines are refused: which order
//!   they are sailed in is not said);
//! - `Feature` whose geometry is one of these: the same, named by its property `name`;
//! - `FeatureCollection` with exactly one such Feature (the route file encroute writes: a
//!   LineString followed by one `Point` per waypoint), or with several and
//!   [`ImportOptions::route_name`](super::ImportOptions::route_name) naming one by its `name`
//!   property. A `Point` Feature with a string property `name` names the waypoint it stands
//!   on: the one at its property `index` (0-based) if it has one and that waypoint is at the
//!   Point's coordinates, else the first unnamed waypoint at exactly those coordinates. Its
//!   property `turn_radius_m` (metres, as [`crate::export::geojson`] writes it for a route
//!   planned with a turn radius) is that waypoint's turn radius: the check measures the arc of
//!   that radius instead of the corner.
//!
//! Positions are `[longitude, latitude]` in decimal degrees (WGS-84); a third value
//! (elevation) and any further ones are ignored. GeoJSON says nothing of leg geometry or
//! cross-track distance: legs are loxodromes and the corridor is the check's default.
//!
//! What is ignored: every other property, `bbox`, `id`, foreign members, Features of other
//! geometries, and Points with neither a `name` nor a `turn_radius_m`.

use encroute_check::{Route, Waypoint};
use serde_json::{Map, Value};

use super::{check_position, route, select, ImportError, RouteFormat, WaypointProblem};

const FORMAT: RouteFormat = RouteFormat::GeoJson;

/// Reads the route of a GeoJSON document (see the [module docs](self)); `wanted` chooses a
/// LineString Feature of a FeatureCollection by name.
pub(super) fn read(bytes: &[u8], wanted: Option<&str>) -> Result<Route, ImportError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let value: Value = serde_json::from_slice(bytes).map_err(|e| {
        let text = e.to_string();
        let message = match text.rfind(" at line ") {
            Some(i) => text.get(..i).unwrap_or(&text).to_owned(),
            None => text,
        };
        ImportError::syntax(FORMAT, Some(e.line() as u64), message)
    })?;
    let Some(object) = value.as_object() else {
        return Err(not_a_route(format!(
            "it is a JSON {}, not a GeoJSON object",
            json_kind(&value)
        )));
    };
    let kind =
        type_of(object).ok_or_else(|| not_a_route("its top-level object has no \"type\""))?;
    match kind {
        "FeatureCollection" => collection(object, wanted),
        "Feature" => {
            let (name, line) = feature_line(object)?
                .ok_or_else(|| not_a_route(geometry_refusal(object.get("geometry"))))?;
            waypoints(name, line, &[])
        }
        _ => match line_of(object)? {
            Some(line) => waypoints(None, line, &[]),
            None => Err(not_a_route(geometry_refusal(Some(&value)))),
        },
    }
}

fn not_a_route(reason: impl Into<String>) -> ImportError {
    ImportError::not_a_route(FORMAT, None, reason)
}

fn type_of(object: &Map<String, Value>) -> Option<&str> {
    object.get("type")?.as_str()
}

fn json_kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

/// Why a geometry (or its absence) is no route.
fn geometry_refusal(geometry: Option<&Value>) -> String {
    match geometry.and_then(Value::as_object).and_then(type_of) {
        Some(t) if is_geometry(t) => format!("its geometry is a {t}, not a LineString"),
        Some(t) => format!("its type is {t:?}, not a LineString, a Feature or a FeatureCollection"),
        None => "it has no geometry".to_owned(),
    }
}

fn is_geometry(t: &str) -> bool {
    matches!(
        t,
        "Point"
            | "MultiPoint"
            | "LineString"
            | "MultiLineString"
            | "Polygon"
            | "MultiPolygon"
            | "GeometryCollection"
    )
}

/// The coordinates of a LineString, or of a MultiLineString of one line; `None` for any other
/// object.
///
/// # Errors
/// [`ImportError::Unsupported`] for a MultiLineString of several lines,
/// [`ImportError::NotARoute`] for a line whose `coordinates` is not an array.
fn line_of(geometry: &Map<String, Value>) -> Result<Option<&[Value]>, ImportError> {
    let coordinates = geometry.get("coordinates");
    match type_of(geometry) {
        Some("LineString") => match coordinates.and_then(Value::as_array) {
            Some(c) => Ok(Some(c)),
            None => Err(not_a_route("its LineString has no coordinates array")),
        },
        Some("MultiLineString") => match coordinates.and_then(Value::as_array).map(Vec::as_slice) {
            Some([one]) => match one.as_array() {
                Some(c) => Ok(Some(c)),
                None => Err(not_a_route("its MultiLineString's line is not an array")),
            },
            Some(many) => Err(ImportError::unsupported(
                FORMAT,
                None,
                format!(
                    "a MultiLineString of {} lines is not supported (give one line)",
                    many.len()
                ),
            )),
            None => Err(not_a_route("its MultiLineString has no coordinates array")),
        },
        _ => Ok(None),
    }
}

/// A line's name (if any) and its coordinates.
type NamedLine<'a> = (Option<String>, &'a [Value]);

/// The name and line of a Feature whose geometry is a line; `None` for other Features.
fn feature_line(feature: &Map<String, Value>) -> Result<Option<NamedLine<'_>>, ImportError> {
    let Some(geometry) = feature.get("geometry").and_then(Value::as_object) else {
        return Ok(None);
    };
    Ok(line_of(geometry)?.map(|line| (property_name(feature), line)))
}

fn property_name(feature: &Map<String, Value>) -> Option<String> {
    let name = feature.get("properties")?.get("name")?.as_str()?.trim();
    (!name.is_empty()).then(|| name.to_owned())
}

fn collection(object: &Map<String, Value>, wanted: Option<&str>) -> Result<Route, ImportError> {
    let Some(features) = object.get("features").and_then(Value::as_array) else {
        return Err(not_a_route("its FeatureCollection has no features array"));
    };
    let mut lines = Vec::new();
    let mut points = Vec::new();
    for f in features.iter().filter_map(Value::as_object) {
        if let Some(line) = feature_line(f)? {
            lines.push(line);
        } else if let Some(p) = named_point(f) {
            points.push(p);
        }
    }
    if lines.is_empty() {
        return Err(not_a_route(format!(
            "its FeatureCollection of {} features has no LineString feature",
            features.len()
        )));
    }
    let (name, line) = select(lines, wanted, "LineString feature")?;
    waypoints(name, line, &points)
}

/// A Point Feature that says something of the waypoint it stands on.
struct WaypointPoint {
    name: Option<String>,
    /// Its `turn_radius_m`: `Some(Err(text))` when it is not a number.
    radius: Option<Result<f64, String>>,
    index: Option<u64>,
    lon: f64,
    lat: f64,
}

/// A Point Feature with a name or a turn radius.
fn named_point(f: &Map<String, Value>) -> Option<WaypointPoint> {
    let geometry = f.get("geometry")?.as_object()?;
    if type_of(geometry) != Some("Point") {
        return None;
    }
    let c = geometry.get("coordinates")?.as_array()?;
    let (lon, lat) = (c.first()?.as_f64()?, c.get(1)?.as_f64()?);
    let properties = f.get("properties")?;
    let radius = properties.get("turn_radius_m").map(|v| {
        v.as_f64()
            .ok_or_else(|| v.as_str().map_or_else(|| v.to_string(), str::to_owned))
    });
    let name = property_name(f);
    (name.is_some() || radius.is_some()).then(|| WaypointPoint {
        name,
        radius,
        index: properties.get("index").and_then(Value::as_u64),
        lon,
        lat,
    })
}

fn waypoints(
    name: Option<String>,
    line: &[Value],
    points: &[WaypointPoint],
) -> Result<Route, ImportError> {
    let mut waypoints = Vec::with_capacity(line.len());
    for (i, c) in line.iter().enumerate() {
        let at = |problem| ImportError::waypoint(FORMAT, i + 1, None, problem);
        let (lon, lat) = match c.as_array().map(Vec::as_slice) {
            Some([lon, lat, ..]) => (
                coordinate(lon, "longitude").map_err(at)?,
                coordinate(lat, "latitude").map_err(at)?,
            ),
            _ => {
                return Err(at(WaypointProblem::Missing(
                    "[longitude, latitude] position",
                )))
            }
        };
        waypoints.push(Waypoint::at(check_position(lon, lat).map_err(at)?));
    }
    for p in points {
        let on = |w: &Waypoint| w.position.lon == p.lon && w.position.lat == p.lat;
        let by_index = p
            .index
            .and_then(|i| usize::try_from(i).ok())
            .filter(|&i| waypoints.get(i).is_some_and(on));
        let free = |w: &Waypoint| match p.name {
            Some(_) => w.name.is_none(),
            None => w.radius_m.is_none(),
        };
        let target = by_index.or_else(|| waypoints.iter().position(|w| free(w) && on(w)));
        let Some(i) = target else {
            continue;
        };
        let w = &mut waypoints[i];
        if let Some(n) = &p.name {
            w.name = Some(n.clone());
        }
        match &p.radius {
            Some(Ok(r)) => w.radius_m = Some(*r),
            Some(Err(text)) => {
                let problem = WaypointProblem::NotANumber {
                    what: "turn_radius_m",
                    text: text.clone(),
                };
                return Err(ImportError::waypoint(FORMAT, i + 1, None, problem));
            }
            None => {}
        }
    }
    route(name, waypoints)
}

fn coordinate(v: &Value, what: &'static str) -> Result<f64, WaypointProblem> {
    v.as_f64().ok_or_else(|| WaypointProblem::NotANumber {
        what,
        text: v.as_str().map_or_else(|| v.to_string(), str::to_owned),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::{read_route_bytes, read_route_bytes_with, ImportOptions};

    fn read_str(s: &str) -> Result<Route, ImportError> {
        read_route_bytes(s.as_bytes(), RouteFormat::GeoJson)
    }

    fn err(s: &str) -> String {
        read_str(s).unwrap_err().to_string()
    }

    #[test]
    fn lines_features_and_single_line_multilines() {
        let r = read_str(r#"{"type":"LineString","coordinates":[[-76.4,38.9,5],[-76.3,38.8]]}"#)
            .unwrap();
        assert_eq!(r.waypoints()[0].position.lon, -76.4);
        let r = read_str(
            r#"{"type":"Feature","properties":{"name":"A"},"geometry":{"type":"MultiLineString","coordinates":[[[1,2],[3,4]]]}}"#,
        )
        .unwrap();
        assert_eq!(r.name.as_deref(), Some("A"));
        assert_eq!(r.waypoints()[1].position.lat, 4.0);
    }

    #[test]
    fn points_name_the_waypoints_they_stand_on() {
        let r = read_str(
            r#"{"type":"FeatureCollection","features":[
            {"type":"Feature","properties":{"name":"P"},"geometry":{"type":"Point","coordinates":[3,4]}},
            {"type":"Feature","properties":{"name":"L"},"geometry":{"type":"LineString","coordinates":[[1,2],[3,4],[1,2]]}},
            {"type":"Feature","properties":{"name":"last","index":2},"geometry":{"type":"Point","coordinates":[1,2]}},
            {"type":"Feature","properties":{"name":"first"},"geometry":{"type":"Point","coordinates":[1,2]}},
            {"type":"Feature","properties":{"name":"nowhere"},"geometry":{"type":"Point","coordinates":[9,9]}}]}"#,
        )
        .unwrap();
        let names: Vec<_> = r.waypoints().iter().map(|w| w.name.as_deref()).collect();
        assert_eq!(names, [Some("first"), Some("P"), Some("last")]);
        assert_eq!(r.name.as_deref(), Some("L"));
    }

    #[test]
    fn points_give_the_turn_radius_of_their_waypoint() {
        let doc = |radius: &str| {
            format!(
                r#"{{"type":"FeatureCollection","features":[
            {{"type":"Feature","properties":{{"name":"L"}},"geometry":{{"type":"LineString","coordinates":[[1,2],[3,4],[5,6]]}}}},
            {{"type":"Feature","properties":{{"index":1,"turn_radius_m":{radius}}},"geometry":{{"type":"Point","coordinates":[3,4]}}}},
            {{"type":"Feature","properties":{{"name":"WP003","turn_radius_m":0}},"geometry":{{"type":"Point","coordinates":[5,6]}}}}]}}"#
            )
        };
        let r = read_str(&doc("300.5")).unwrap();
        let radii: Vec<_> = r.waypoints().iter().map(|w| w.radius_m).collect();
        assert_eq!(radii, [None, Some(300.5), Some(0.0)]);
        assert_eq!(r.waypoints()[2].name.as_deref(), Some("WP003"));
        assert_eq!(
            read_str(&doc("\"wide\"")).unwrap_err().to_string(),
            "<bytes>: waypoint 2: its turn_radius_m \"wide\" is not a number"
        );
    }

    #[test]
    fn several_lines_need_a_name() {
        let two = r#"{"type":"FeatureCollection","features":[
            {"type":"Feature","properties":{"name":"A"},"geometry":{"type":"LineString","coordinates":[[1,2],[3,4]]}},
            {"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[5,6],[7,8]]}}]}"#;
        assert_eq!(
            err(two),
            "<bytes> holds 2 LineString features where one is expected; choose one by name (\"A\", (unnamed))"
        );
        let options = ImportOptions::new().route_name("A");
        let r = read_route_bytes_with(two.as_bytes(), RouteFormat::GeoJson, &options).unwrap();
        assert_eq!(r.waypoints()[0].position.lon, 1.0);
    }

    #[test]
    fn malformed_and_other_json_is_refused_in_one_sentence() {
        assert_eq!(
            err("{\"type\": \"LineString\",\n \"coordinates\": [[1, 2], [3, 4]"),
            "<bytes> is not well-formed JSON (line 2): EOF while parsing a list"
        );
        assert_eq!(
            err("[1, 2]"),
            "<bytes> is not a GeoJSON route: it is a JSON array, not a GeoJSON object"
        );
        assert_eq!(
            err(r#"{"type":"Polygon","coordinates":[]}"#),
            "<bytes> is not a GeoJSON route: its geometry is a Polygon, not a LineString"
        );
        assert_eq!(
            err(r#"{"type":"Topology"}"#),
            "<bytes> is not a GeoJSON route: its type is \"Topology\", not a LineString, a Feature or a FeatureCollection"
        );
        assert_eq!(
            err(r#"{"type":"MultiLineString","coordinates":[[[1,2],[3,4]],[[5,6],[7,8]]]}"#),
            "<bytes> cannot be read: a MultiLineString of 2 lines is not supported (give one line)"
        );
        assert_eq!(
            err(r#"{"type":"LineString","coordinates":[[1,2],[3,"4"]]}"#),
            "<bytes>: waypoint 2: its latitude \"4\" is not a number"
        );
        assert_eq!(
            err(r#"{"type":"LineString","coordinates":[[1,2],[3]]}"#),
            "<bytes>: waypoint 2: it has no [longitude, latitude] position"
        );
        assert_eq!(
            err(r#"{"type":"LineString","coordinates":[[1,2],[3,-91]]}"#),
            "<bytes>: waypoint 2: its latitude -91 is outside -90 to 90"
        );
        assert_eq!(
            err(r#"{"type":"FeatureCollection","features":[]}"#),
            "<bytes> is not a GeoJSON route: its FeatureCollection of 0 features has no LineString feature"
        );
    }
}
