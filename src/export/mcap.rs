//! The route, its cost grid and the chart's dangers as an MCAP file for Foxglove: JSON-encoded
//! messages (`message_encoding` `json`) with Foxglove's JSON schemas (`schema encoding`
//! `jsonschema`), zstd-compressed chunks, indexed.
//!
//! | topic | schema | messages |
//! |---|---|---|
//! | `/grid` | `foxglove.Grid` | one: the safety weight of every cell as `float32` (field `weight`; +∞ for blocked cells) |
//! | `/route` | `foxglove.GeoJSON` | one: the route as written by [`geojson::route_collection`] |
//! | `/dangers` | `foxglove.GeoJSON` | one: the chart's dangers for the vessel ([`geojson::dangers_collection`]) |
//! | `/waypoints` | `foxglove.LocationFix` | one per waypoint, 1 ms apart |
//!
//! The grid is laid out as Foxglove reads it: rows from south to north (the first row of
//! `data` is the southern edge), cells from west to east, `pose` at the grid's south-west
//! corner with identity orientation, in frame `frame_id` [`GRID_FRAME`]. Its coordinates are
//! those of [`NavGrid::geo_transform`]: projected metres of the local transverse Mercator
//! projection for a metric grid, degrees for a degree grid; the `/grid` channel's metadata
//! holds the PROJ string (`crs`) and the grid's width, height and cell size in metres.
//!
//! Message times (`log_time`, `publish_time` and the messages' `timestamp`) are
//! [`RouteMeta::created`].

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;

use ::mcap::records::MessageHeader;
use ::mcap::write::{NoSeek, WriteOptions};
use ::mcap::{Compression, McapError};
use encroute_grid::{Danger, Frame, NavGrid};
use encroute_planner::Route;
use encroute_s57::Chart;
use serde_json::{json, Value};

use super::{geojson, line_positions, unix_time, waypoint_name, RouteMeta};
use crate::output::{write_atomic, OutputError};

/// The `frame_id` of the grid message.
pub const GRID_FRAME: &str = "encroute_grid";

/// The `frame_id` of the waypoint fixes.
pub const WAYPOINT_FRAME: &str = "wgs84";

/// Foxglove's `NumericType` FLOAT32.
pub const FLOAT32: u32 = 7;

/// What goes into the MCAP file.
#[derive(Debug, Clone, Copy)]
pub struct McapScene<'a> {
    /// The grid the route was planned on.
    pub grid: &'a NavGrid,
    /// The route.
    pub route: &'a Route,
    /// The chart the grid was built from (for the dangers' classes and cell names).
    pub chart: &'a Chart,
    /// The chart's dangers for the vessel ([`encroute_grid::dangers`]).
    pub dangers: &'a [Danger<'a>],
    /// Name and time.
    pub meta: &'a RouteMeta,
}

/// Writes the scene as MCAP (see the [module docs](self)). `out` needs no `Seek`: the file is
/// written front to back.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a route without waypoints or with a position that is
/// not a WGS-84 position, or a grid too large for one message (more than 2³¹ − 1 cells);
/// any I/O error from `out`.
pub fn write_mcap<W: Write>(out: W, scene: &McapScene<'_>) -> io::Result<()> {
    let points = line_positions(&scene.route.waypoints)?;
    let grid_msg = grid_message(scene.grid, scene.meta)?;
    let route_msg = json!({
        "timestamp": timestamp(scene.meta),
        "geojson": geojson::route_collection(scene.route, scene.meta)?.to_string(),
    });
    let dangers_msg = json!({
        "timestamp": timestamp(scene.meta),
        "geojson": geojson::dangers_collection(scene.chart, scene.dangers).to_string(),
    });

    let mut sink = out;
    let mut w = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .profile("")
        .library(concat!("encroute ", env!("CARGO_PKG_VERSION")))
        .disable_seeking(true)
        .create(NoSeek::new(&mut sink))
        .map_err(mcap_error)?;
    let grid_schema = w
        .add_schema(
            "foxglove.Grid",
            "jsonschema",
            grid_schema().to_string().as_bytes(),
        )
        .map_err(mcap_error)?;
    let geojson_schema = w
        .add_schema(
            "foxglove.GeoJSON",
            "jsonschema",
            geojson_schema().to_string().as_bytes(),
        )
        .map_err(mcap_error)?;
    let fix_schema = w
        .add_schema(
            "foxglove.LocationFix",
            "jsonschema",
            location_fix_schema().to_string().as_bytes(),
        )
        .map_err(mcap_error)?;

    let grid = scene.grid;
    let (cw, ch) = grid.cell_size_m();
    let grid_meta = BTreeMap::from([
        ("crs".to_string(), grid.crs_proj4()),
        ("width".to_string(), grid.width().to_string()),
        ("height".to_string(), grid.height().to_string()),
        ("cell_width_m".to_string(), cw.to_string()),
        ("cell_height_m".to_string(), ch.to_string()),
    ]);
    let no_meta = BTreeMap::new();
    let grid_ch = w
        .add_channel(grid_schema, "/grid", "json", &grid_meta)
        .map_err(mcap_error)?;
    let route_meta = BTreeMap::from([("name".to_string(), scene.meta.name.clone())]);
    let route_ch = w
        .add_channel(geojson_schema, "/route", "json", &route_meta)
        .map_err(mcap_error)?;
    let dangers_ch = w
        .add_channel(geojson_schema, "/dangers", "json", &no_meta)
        .map_err(mcap_error)?;
    let fix_ch = w
        .add_channel(fix_schema, "/waypoints", "json", &no_meta)
        .map_err(mcap_error)?;

    let t0 = u64::try_from(unix_time(scene.meta.created).as_nanos()).unwrap_or(u64::MAX);
    let mut put = |channel_id: u16, sequence: u32, time: u64, msg: &Value| {
        let header = MessageHeader {
            channel_id,
            sequence,
            log_time: time,
            publish_time: time,
        };
        w.write_to_known_channel(&header, msg.to_string().as_bytes())
            .map_err(mcap_error)
    };
    put(grid_ch, 0, t0, &grid_msg)?;
    put(route_ch, 0, t0, &route_msg)?;
    put(dangers_ch, 0, t0, &dangers_msg)?;
    for (i, p) in points.iter().take(scene.route.waypoints.len()).enumerate() {
        let time = t0.saturating_add(1_000_000 * i as u64);
        let msg = json!({
            "timestamp": { "sec": time / 1_000_000_000, "nsec": time % 1_000_000_000 },
            "frame_id": WAYPOINT_FRAME,
            "latitude": p.lat,
            "longitude": p.lon,
            "altitude": 0.0,
            "position_covariance": vec![0.0f64; 9],
            "position_covariance_type": 0,
            "metadata": [{ "key": "name", "value": waypoint_name(i) }],
        });
        put(fix_ch, i as u32, time, &msg)?;
    }
    w.finish().map_err(mcap_error)?;
    drop(w);
    sink.flush()
}

/// Writes the scene as MCAP to `path` atomically.
///
/// # Errors
/// [`OutputError`] naming `path` when the file cannot be written (see [`write_mcap`]).
pub fn write_mcap_file(path: &Path, scene: &McapScene<'_>) -> Result<(), OutputError> {
    write_atomic(path, |w| write_mcap(w, scene))
}

fn mcap_error(e: McapError) -> io::Error {
    match e {
        McapError::Io(e) => e,
        other => io::Error::other(other),
    }
}

fn timestamp(meta: &RouteMeta) -> Value {
    let t = unix_time(meta.created);
    json!({ "sec": t.as_secs(), "nsec": t.subsec_nanos() })
}

/// The `foxglove.Grid` message of the grid's safety weights (see the [module docs](self)).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a grid of more than 2³¹ − 1 cells.
pub fn grid_message(grid: &NavGrid, meta: &RouteMeta) -> io::Result<Value> {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    if grid.len() > i32::MAX as usize / 4 {
        return Err(super::invalid(format!(
            "a grid of {} cells is too large for one Foxglove grid message",
            grid.len()
        )));
    }
    let weights = grid.weights();
    let mut data = Vec::with_capacity(weights.len() * 4);
    // Foxglove's first row is the southern one; the grid's first row is the northern one.
    for row in weights.chunks(w.max(1)).rev() {
        for v in row {
            data.extend_from_slice(&v.to_le_bytes());
        }
    }
    let (x, y, sx, sy) = match *grid.frame() {
        Frame::Degrees {
            west,
            north,
            dlon,
            dlat,
        } => (west, north - dlat * h as f64, dlon, dlat),
        Frame::Metric { x0, y0, size, .. } => (x0, y0 - size * h as f64, size, size),
    };
    Ok(json!({
        "timestamp": timestamp(meta),
        "frame_id": GRID_FRAME,
        "pose": {
            "position": { "x": x, "y": y, "z": 0.0 },
            "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 },
        },
        "column_count": w,
        "cell_size": { "x": sx, "y": sy },
        "row_stride": 4 * w,
        "cell_stride": 4,
        "fields": [{ "name": "weight", "offset": 0, "type": FLOAT32 }],
        "data": base64(&data),
    }))
}

/// Standard base64 (RFC 4648, with padding), as JSON schemas' `contentEncoding: base64` wants.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            // cannot fail: `chunks` never yields an empty chunk.
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        let sextet = |k: u32| char::from(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize]);
        out.push(sextet(0));
        out.push(sextet(1));
        out.push(if chunk.len() > 1 { sextet(2) } else { '=' });
        out.push(if chunk.len() > 2 { sextet(3) } else { '=' });
    }
    out
}

fn time_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "time",
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
        "description": description,
    })
}

fn numeric_type_schema() -> Value {
    let names = [
        "UNKNOWN", "UINT8", "INT8", "UINT16", "INT16", "UINT32", "INT32", "FLOAT32", "FLOAT64",
    ];
    json!({
        "title": "foxglove.NumericType",
        "description": "Type of data in the field. Integers are stored using little-endian byte order.",
        "oneOf": names
            .iter()
            .enumerate()
            .map(|(i, n)| json!({ "title": n, "const": i }))
            .collect::<Vec<_>>(),
    })
}

/// The JSON schema of `foxglove.Grid`.
pub fn grid_schema() -> Value {
    let number = |d: &str| json!({ "type": "number", "description": d });
    json!({
        "title": "foxglove.Grid",
        "description": "A 2D grid of data",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of grid"),
            "frame_id": { "type": "string", "description": "Frame of reference" },
            "pose": {
                "title": "foxglove.Pose",
                "description": "Origin of grid's corner relative to frame of reference",
                "type": "object",
                "properties": {
                    "position": {
                        "title": "foxglove.Vector3",
                        "type": "object",
                        "properties": { "x": number("x"), "y": number("y"), "z": number("z") },
                    },
                    "orientation": {
                        "title": "foxglove.Quaternion",
                        "type": "object",
                        "properties": {
                            "x": number("x"), "y": number("y"), "z": number("z"), "w": number("w"),
                        },
                    },
                },
            },
            "column_count": { "type": "integer", "minimum": 0, "description": "Number of grid columns" },
            "cell_size": {
                "title": "foxglove.Vector2",
                "description": "Size of single grid cell along x and y axes, relative to `pose`",
                "type": "object",
                "properties": { "x": number("x"), "y": number("y") },
            },
            "row_stride": { "type": "integer", "minimum": 0, "description": "Number of bytes between rows in `data`" },
            "cell_stride": { "type": "integer", "minimum": 0, "description": "Number of bytes between cells within a row in `data`" },
            "fields": {
                "type": "array",
                "items": {
                    "title": "foxglove.PackedElementField",
                    "type": "object",
                    "properties": {
                        "name": { "type": "string", "description": "Name of the field" },
                        "offset": { "type": "integer", "minimum": 0, "description": "Byte offset from start of data buffer" },
                        "type": numeric_type_schema(),
                    },
                },
                "description": "Fields in `data`",
            },
            "data": {
                "type": "string",
                "contentEncoding": "base64",
                "description": "Grid cell data, interpreted using `fields`, in row-major (y-major) order",
            },
        },
    })
}

/// The JSON schema of `foxglove.GeoJSON`.
pub fn geojson_schema() -> Value {
    json!({
        "title": "foxglove.GeoJSON",
        "description": "GeoJSON data for annotating maps",
        "type": "object",
        "properties": {
            "geojson": { "type": "string", "description": "GeoJSON data encoded as a UTF-8 string" },
        },
        "required": ["geojson"],
    })
}

/// The JSON schema of `foxglove.LocationFix`.
pub fn location_fix_schema() -> Value {
    let covariance_types = ["UNKNOWN", "APPROXIMATED", "DIAGONAL_KNOWN", "KNOWN"];
    json!({
        "title": "foxglove.LocationFix",
        "description": "A navigation satellite fix for any Global Navigation Satellite System",
        "type": "object",
        "properties": {
            "timestamp": time_schema("Timestamp of the message"),
            "frame_id": { "type": "string", "description": "Frame for the sensor" },
            "latitude": { "type": "number", "description": "Latitude in degrees" },
            "longitude": { "type": "number", "description": "Longitude in degrees" },
            "altitude": { "type": "number", "description": "Altitude in meters" },
            "position_covariance": {
                "type": "array",
                "items": { "type": "number" },
                "minItems": 9,
                "maxItems": 9,
                "description": "Position covariance (m^2), East, North, Up, row-major",
            },
            "position_covariance_type": {
                "title": "foxglove.PositionCovarianceType",
                "oneOf": covariance_types
                    .iter()
                    .enumerate()
                    .map(|(i, n)| json!({ "title": n, "const": i }))
                    .collect::<Vec<_>>(),
            },
            "metadata": {
                "type": "array",
                "items": {
                    "title": "foxglove.KeyValuePair",
                    "type": "object",
                    "properties": {
                        "key": { "type": "string" },
                        "value": { "type": "string" },
                    },
                    "required": ["key", "value"],
                },
                "description": "Additional user-provided metadata associated with the location fix",
            },
        },
        "required": [
            "timestamp", "frame_id", "latitude", "longitude", "altitude",
            "position_covariance", "position_covariance_type",
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::testing;
    use encroute_grid::Frame;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (raw, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(raw.as_bytes()), enc);
        }
    }

    fn grid() -> NavGrid {
        let frame = Frame::Degrees {
            west: -76.4,
            north: 39.0,
            dlon: 0.01,
            dlat: 0.01,
        };
        // 3 × 2, the north-west cell blocked.
        NavGrid::from_mask(frame, 3, 2, &[true, false, false, false, false, false]).unwrap()
    }

    #[test]
    fn grid_rows_run_from_south_to_north() {
        let g = grid();
        let msg = grid_message(&g, &RouteMeta::new("x")).unwrap();
        assert_eq!(msg["column_count"], 3);
        assert_eq!(msg["row_stride"], 12);
        let y = msg["pose"]["position"]["y"].as_f64().unwrap();
        assert!((y - 38.98).abs() < 1e-12);
        let data = msg["data"].as_str().unwrap();
        assert_eq!(data.len(), 4 * 24 / 3);
        // The blocked (infinite) cell is the first of the second (northern) row.
        let inf = base64(&f32::INFINITY.to_le_bytes());
        assert_eq!(&base64(&grid_cells(&g))[..], data);
        assert!(base64(&grid_cells(&g)[12..16]) == inf);
    }

    fn grid_cells(g: &NavGrid) -> Vec<u8> {
        let w = g.weights();
        w[3..6]
            .iter()
            .chain(&w[0..3])
            .flat_map(|v| v.to_le_bytes())
            .collect()
    }

    #[test]
    fn the_file_starts_and_ends_with_the_mcap_magic() {
        let g = grid();
        let route = testing::route();
        let chart = Chart::default();
        let meta = RouteMeta::new("t");
        let scene = McapScene {
            grid: &g,
            route: &route,
            chart: &chart,
            dangers: &[],
            meta: &meta,
        };
        let mut out = Vec::new();
        write_mcap(&mut out, &scene).unwrap();
        assert_eq!(&out[..8], b"\x89MCAP0\r\n");
        assert_eq!(&out[out.len() - 8..], b"\x89MCAP0\r\n");
    }
}
