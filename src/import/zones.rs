//! Keep-out and keep-in zones from GeoJSON (RFC 7946): what `plan route --avoid-area FILE`
//! and `--within FILE` read, and what the Python package reads from dicts and shapely
//! geometries (`__geo_interface__`).
//!
//! What is read, by the top-level object's `type`:
//! - `Polygon` or `MultiPolygon`: one zone;
//! - `Feature` whose geometry is one of these: one zone, named by its property `name`, with
//!   the clearance of its property `clearance` (or `clearance_m`), metres;
//! - `FeatureCollection`: one zone per Feature, in order.
//!
//! An unnamed zone is called after the file (its name without extension: `exercise.geojson`
//! → `exercise`; `exercise 2` for the second feature of several), or `zone N` when the data
//! has no file. Positions are `[longitude, latitude]` in decimal degrees (WGS-84); a third
//! value is ignored. The first ring of a polygon is its exterior, the others its holes; rings
//! need not be closed and their orientation does not matter.
//!
//! Nothing the file holds is dropped silently: a Feature of another geometry, without
//! geometry, with a clearance that is not a number of metres ≥ 0, a position that is not two
//! numbers on the earth, a ring of fewer than three distinct positions, or an empty collection
//! is a [`ZoneFileError`] of one sentence naming the file and the feature.
//!
//! ```
//! use encroute::import::zones::read_zones_bytes;
//!
//! let json = br#"{"type": "Feature",
//!   "properties": {"name": "exercise area", "clearance": 200},
//!   "geometry": {"type": "Polygon", "coordinates":
//!     [[[-76.40, 38.80], [-76.38, 38.80], [-76.38, 38.82], [-76.40, 38.82]]]}}"#;
//! let zones = read_zones_bytes(json, None).unwrap();
//! assert_eq!((zones[0].name.as_str(), zones[0].clearance), ("exercise area", 200.0));
//!
//! let e = read_zones_bytes(br#"{"type": "Point", "coordinates": [0, 0]}"#, None).unwrap_err();
//! assert_eq!(e.to_string(), "<bytes>: its geometry is a Point, not a Polygon or MultiPolygon");
//! ```

use std::path::{Path, PathBuf};

use encroute_grid::{Zone, ZoneProblem};
use encroute_s57::{LonLat, Polygon};
use serde_json::{Map, Value};

use crate::fault::{Classify, Fault};

/// The largest zone file read, bytes.
pub const MAX_ZONE_BYTES: u64 = 64 << 20;

/// A zone file that cannot be used, and why: one sentence naming the file (`<bytes>` for data
/// from memory) and, where there are several, the feature (1-based).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ZoneFileError {
    /// Reading the file failed.
    #[error("cannot read the zone file {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The system error.
        #[source]
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_ZONE_BYTES`].
    #[error(
        "the zone file {} is more than {MAX_ZONE_BYTES} bytes long",
        path.display()
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
    },
    /// The bytes are not well-formed JSON.
    #[error(
        "{} is not well-formed JSON (line {line}): {message}",
        source_name(path)
    )]
    Syntax {
        /// The file.
        path: PathBuf,
        /// 1-based line of the fault.
        line: usize,
        /// What the parser found wrong.
        message: String,
    },
    /// Well-formed JSON that is not a zone, or a zone that cannot be used.
    #[error("{}{}: {reason}", source_name(path), feature_label(*feature))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// 1-based number of the Feature in its collection, when it is one of several.
        feature: Option<usize>,
        /// What is wrong, as a clause.
        reason: String,
    },
}

impl Classify for ZoneFileError {
    /// [`Fault::Option`]: the zone given cannot be used.
    fn fault(&self) -> Fault {
        Fault::Option
    }
}

fn source_name(path: &Path) -> String {
    if path.as_os_str().is_empty() {
        "<bytes>".to_owned()
    } else {
        path.display().to_string()
    }
}

fn feature_label(feature: Option<usize>) -> String {
    feature
        .map(|n| format!(", feature {n}"))
        .unwrap_or_default()
}

/// Reads the zones of a GeoJSON file (see the [module docs](self)).
///
/// # Errors
/// [`ZoneFileError`] naming `path`: it cannot be read, is too large, is not JSON, or does not
/// hold only usable polygon zones.
pub fn read_zones(path: impl AsRef<Path>) -> Result<Vec<Zone>, ZoneFileError> {
    let path = path.as_ref();
    let io = |source| ZoneFileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let bytes = encroute_s57::files::read_regular(path, MAX_ZONE_BYTES).map_err(|e| {
        if encroute_s57::files::too_large(&e) {
            ZoneFileError::TooLarge { path: path.into() }
        } else {
            io(e)
        }
    })?;
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    read_zones_bytes(&bytes, stem.as_deref()).map_err(|e| with_path(e, path))
}

/// Reads the zones of GeoJSON data; an unnamed zone is called `default_name` (`None`: `zone
/// N`). Errors name the data `<bytes>`.
///
/// # Errors
/// As [`read_zones`].
pub fn read_zones_bytes(
    bytes: &[u8],
    default_name: Option<&str>,
) -> Result<Vec<Zone>, ZoneFileError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let value: Value = serde_json::from_slice(bytes).map_err(|e| {
        let text = e.to_string();
        let message = match text.rfind(" at line ") {
            Some(i) => text.get(..i).unwrap_or(&text).to_owned(),
            None => text,
        };
        ZoneFileError::Syntax {
            path: PathBuf::new(),
            line: e.line(),
            message,
        }
    })?;
    let object = value
        .as_object()
        .ok_or_else(|| invalid(None, "it is not a GeoJSON object"))?;
    match object.get("type").and_then(Value::as_str) {
        Some("FeatureCollection") => collection(object, default_name),
        Some("Feature") => Ok(vec![feature(object, None, default_name)?]),
        _ => {
            let polygons = geometry(Some(&value)).map_err(|r| invalid(None, r))?;
            let name = default_name.map_or_else(|| "zone 1".to_owned(), str::to_owned);
            Ok(vec![checked(Zone::new(name, polygons), None)?])
        }
    }
}

fn with_path(mut e: ZoneFileError, file: &Path) -> ZoneFileError {
    match &mut e {
        ZoneFileError::Io { path, .. }
        | ZoneFileError::TooLarge { path }
        | ZoneFileError::Syntax { path, .. }
        | ZoneFileError::Invalid { path, .. } => *path = file.to_path_buf(),
    }
    e
}

fn invalid(feature: Option<usize>, reason: impl Into<String>) -> ZoneFileError {
    ZoneFileError::Invalid {
        path: PathBuf::new(),
        feature,
        reason: reason.into(),
    }
}

fn collection(
    object: &Map<String, Value>,
    default_name: Option<&str>,
) -> Result<Vec<Zone>, ZoneFileError> {
    let features = object
        .get("features")
        .and_then(Value::as_array)
        .ok_or_else(|| invalid(None, "its FeatureCollection has no \"features\" array"))?;
    if features.is_empty() {
        return Err(invalid(None, "its FeatureCollection holds no feature"));
    }
    let several = features.len() > 1;
    features
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let number = several.then_some(k + 1);
            let name = match (default_name, several) {
                (Some(stem), true) => Some(format!("{stem} {}", k + 1)),
                (Some(stem), false) => Some(stem.to_owned()),
                (None, _) => Some(format!("zone {}", k + 1)),
            };
            let object = f
                .as_object()
                .filter(|o| o.get("type").and_then(Value::as_str) == Some("Feature"))
                .ok_or_else(|| invalid(number, "it is not a GeoJSON Feature"))?;
            feature(object, number, name.as_deref())
        })
        .collect()
}

fn feature(
    object: &Map<String, Value>,
    number: Option<usize>,
    default_name: Option<&str>,
) -> Result<Zone, ZoneFileError> {
    let props = object.get("properties").and_then(Value::as_object);
    let prop = |k: &str| props.and_then(|p| p.get(k)).filter(|v| !v.is_null());
    let name = match prop("name") {
        Some(Value::String(s)) if !s.trim().is_empty() => s.clone(),
        Some(Value::String(_)) | None => {
            default_name.map_or_else(|| "zone 1".to_owned(), str::to_owned)
        }
        Some(other) => {
            return Err(invalid(
                number,
                format!("its name is {other}, not a string"),
            ))
        }
    };
    let clearance = match prop("clearance").or_else(|| prop("clearance_m")) {
        None => 0.0,
        Some(v) => v.as_f64().ok_or_else(|| {
            invalid(
                number,
                format!("the clearance of '{name}' is {v}, not a number of metres"),
            )
        })?,
    };
    let polygons =
        geometry(object.get("geometry")).map_err(|r| invalid(number, format!("'{name}': {r}")))?;
    checked(Zone::new(name, polygons).with_clearance(clearance), number)
}

fn checked(zone: Zone, number: Option<usize>) -> Result<Zone, ZoneFileError> {
    match zone.check() {
        Ok(()) => Ok(zone),
        Err(ZoneProblem::Clearance(c)) => Err(invalid(
            number,
            format!(
                "the clearance of '{}' is {c} m; give a finite number of metres ≥ 0",
                zone.name
            ),
        )),
        Err(p) => Err(invalid(number, format!("'{}' {p}", zone.name))),
    }
}

/// The polygons of a Polygon or MultiPolygon geometry; why not otherwise.
fn geometry(geometry: Option<&Value>) -> Result<Vec<Polygon>, String> {
    let Some(g) = geometry.and_then(Value::as_object) else {
        return Err("it has no geometry".to_owned());
    };
    let coordinates = g.get("coordinates").and_then(Value::as_array);
    let kind = g.get("type").and_then(Value::as_str);
    match (kind, coordinates) {
        (Some("Polygon"), Some(rings)) => Ok(vec![polygon(rings, 1)?]),
        (Some("MultiPolygon"), Some(polys)) => polys
            .iter()
            .enumerate()
            .map(|(k, p)| match p.as_array() {
                Some(rings) => polygon(rings, k + 1),
                None => Err(format!("polygon {} is not an array of rings", k + 1)),
            })
            .collect(),
        (Some(t @ ("Polygon" | "MultiPolygon")), None) => {
            Err(format!("its {t} has no coordinates array"))
        }
        (Some(t), _) => Err(format!(
            "its geometry is a {t}, not a Polygon or MultiPolygon"
        )),
        (None, _) => Err("its geometry has no \"type\"".to_owned()),
    }
}

fn polygon(rings: &[Value], number: usize) -> Result<Polygon, String> {
    let mut out: Vec<Vec<LonLat>> = Vec::with_capacity(rings.len());
    for (r, ring) in rings.iter().enumerate() {
        let pts = ring
            .as_array()
            .ok_or_else(|| format!("polygon {number}: ring {} is not an array", r + 1))?;
        let ring = pts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                position(p).ok_or_else(|| {
                    format!(
                        "polygon {number}: ring {}, position {}: {p} is not [longitude, latitude]",
                        r + 1,
                        i + 1
                    )
                })
            })
            .collect::<Result<Vec<LonLat>, String>>()?;
        out.push(ring);
    }
    let mut rings = out.into_iter();
    let exterior = rings
        .next()
        .ok_or_else(|| format!("polygon {number} has no ring"))?;
    Ok(Polygon {
        exterior,
        holes: rings.collect(),
    })
}

fn position(p: &Value) -> Option<LonLat> {
    match p.as_array()?.as_slice() {
        [lon, lat, ..] => Some(LonLat::new(lon.as_f64()?, lat.as_f64()?)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(json: &str) -> Result<Vec<Zone>, String> {
        read_zones_bytes(json.as_bytes(), Some("exercise")).map_err(|e| e.to_string())
    }

    const SQUARE: &str = "[[[-76.4, 38.8], [-76.38, 38.8], [-76.38, 38.82], [-76.4, 38.82]]]";

    #[test]
    fn features_geometries_and_collections_become_zones() {
        let bare = read(&format!(
            r#"{{"type": "Polygon", "coordinates": {SQUARE}}}"#
        ))
        .unwrap();
        assert_eq!(bare[0].name, "exercise");
        assert_eq!(bare[0].polygons[0].exterior.len(), 4);
        let multi = format!(
            r#"{{"type": "Feature", "properties": {{"clearance_m": 50.5}},
                "geometry": {{"type": "MultiPolygon", "coordinates": [{SQUARE}, {SQUARE}]}}}}"#
        );
        let multi = read(&multi).unwrap();
        assert_eq!((multi[0].polygons.len(), multi[0].clearance), (2, 50.5));
        let fc = format!(
            r#"{{"type": "FeatureCollection", "features": [
                {{"type": "Feature", "properties": {{"name": "a", "clearance": 10}},
                  "geometry": {{"type": "Polygon", "coordinates": {SQUARE}}}}},
                {{"type": "Feature", "properties": null,
                  "geometry": {{"type": "Polygon", "coordinates": {SQUARE}}}}}]}}"#
        );
        let fc = read(&fc).unwrap();
        let names: Vec<&str> = fc.iter().map(|z| z.name.as_str()).collect();
        assert_eq!(names, ["a", "exercise 2"]);
        assert_eq!(fc[0].clearance, 10.0);
    }

    #[test]
    fn bad_zones_are_one_sentence_naming_the_feature() {
        let feature = |props: &str, geometry: &str| {
            format!(
                r#"{{"type": "FeatureCollection", "features": [
                {{"type": "Feature", "properties": {{}}, "geometry": {{"type": "Polygon", "coordinates": {SQUARE}}}}},
                {{"type": "Feature", "properties": {props}, "geometry": {geometry}}}]}}"#
            )
        };
        let poly = format!(r#"{{"type": "Polygon", "coordinates": {SQUARE}}}"#);
        let cases = [
            (
                feature(r#"{"name": "x", "clearance": -5}"#, &poly),
                "<bytes>, feature 2: the clearance of 'x' is -5 m; give a finite number of metres ≥ 0",
            ),
            (
                feature(r#"{"name": "x", "clearance": "200"}"#, &poly),
                "<bytes>, feature 2: the clearance of 'x' is \"200\", not a number of metres",
            ),
            (
                feature(r#"{"name": "x"}"#, r#"{"type": "LineString", "coordinates": []}"#),
                "<bytes>, feature 2: 'x': its geometry is a LineString, not a Polygon or MultiPolygon",
            ),
            (
                feature(r#"{"name": "x"}"#, "null"),
                "<bytes>, feature 2: 'x': it has no geometry",
            ),
            (
                feature(
                    r#"{"name": "x"}"#,
                    r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, "a"], [1, 1]]]}"#,
                ),
                "<bytes>, feature 2: 'x': polygon 1: ring 1, position 2: [1,\"a\"] is not [longitude, latitude]",
            ),
            (
                feature(
                    r#"{"name": "x"}"#,
                    r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 0]]]}"#,
                ),
                "<bytes>, feature 2: 'x' polygon 1: its exterior has 2 distinct position(s); a ring needs at least 3",
            ),
            (
                feature(
                    r#"{"name": "x"}"#,
                    r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [200, 1]]]}"#,
                ),
                "<bytes>, feature 2: 'x' polygon 1: its exterior has the position lon 200, lat 1, which is not on the earth",
            ),
            (
                r#"{"type": "FeatureCollection", "features": []}"#.to_owned(),
                "<bytes>: its FeatureCollection holds no feature",
            ),
            ("[1, 2]".to_owned(), "<bytes>: it is not a GeoJSON object"),
        ];
        for (json, want) in cases {
            let e = read_zones_bytes(json.as_bytes(), None).unwrap_err();
            assert_eq!(e.to_string(), want);
            assert_eq!(e.fault(), Fault::Option);
        }
        let e = read_zones_bytes(b"{\"type\": ", None).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("<bytes> is not well-formed JSON (line 1): "),
            "{e}"
        );
    }

    #[test]
    fn files_are_named_in_errors_and_name_their_zones() {
        let dir = std::env::temp_dir().join(format!("encroute-zones-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = dir.join("exercise area.geojson");
        std::fs::write(
            &good,
            format!(r#"{{"type": "Polygon", "coordinates": {SQUARE}}}"#),
        )
        .unwrap();
        assert_eq!(read_zones(&good).unwrap()[0].name, "exercise area");
        let bad = dir.join("bad.geojson");
        std::fs::write(&bad, r#"{"type": "Point", "coordinates": [0, 0]}"#).unwrap();
        let e = read_zones(&bad).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "{}: its geometry is a Point, not a Polygon or MultiPolygon",
                bad.display()
            )
        );
        let missing = read_zones(dir.join("missing.geojson"))
            .unwrap_err()
            .to_string();
        assert!(
            missing.starts_with("cannot read the zone file "),
            "{missing}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
