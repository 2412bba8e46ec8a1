//! Conversions of chart values to Python objects: attribute values, GeoJSON-like geometry
//! mappings (`__geo_interface__`), WKB, and the facade's JSON reports.

use encroute::s57::{AttrValue, BBox, Feature, Geometry, LonLat, Polygon};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde_json::Value;

/// The attribute value as Python: `int` for enumerations and integers, `list[int]` for lists,
/// `float`, `str`, and `None` for an attribute present without a value.
pub(crate) fn attr_value<'py>(py: Python<'py>, v: &AttrValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        AttrValue::Enum(e) => e.into_pyobject(py)?.into_any(),
        AttrValue::List(l) => PyList::new(py, l)?.into_any(),
        AttrValue::Integer(i) => i.into_pyobject(py)?.into_any(),
        AttrValue::Float(f) => f.into_pyobject(py)?.into_any(),
        AttrValue::Text(t) => t.into_pyobject(py)?.into_any(),
        AttrValue::Unknown => py.None().into_bound(py),
    })
}

/// The feature's attributes as a dict keyed by acronym (the code as a string for a code the
/// catalogue does not know), in file order.
pub(crate) fn attributes<'py>(py: Python<'py>, f: &Feature) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for a in &f.attributes {
        d.set_item(a.code.to_string(), attr_value(py, &a.value)?)?;
    }
    Ok(d)
}

/// The GeoJSON geometry type of a geometry, `None` for no geometry.
pub(crate) fn geo_type(g: &Geometry) -> Option<&'static str> {
    Some(match g {
        Geometry::None => return None,
        Geometry::Point(_) => "Point",
        Geometry::Soundings(_) => "MultiPoint",
        Geometry::Line(chains) if chains.len() == 1 => "LineString",
        Geometry::Line(_) => "MultiLineString",
        Geometry::Area(polys) if polys.len() == 1 => "Polygon",
        Geometry::Area(_) => "MultiPolygon",
    })
}

fn position<'py>(py: Python<'py>, p: &LonLat) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, [p.lon, p.lat])
}

fn positions<'py>(py: Python<'py>, ps: &[LonLat]) -> PyResult<Bound<'py, PyTuple>> {
    let items = ps
        .iter()
        .map(|p| position(py, p))
        .collect::<PyResult<Vec<_>>>()?;
    PyTuple::new(py, items)
}

fn polygon<'py>(py: Python<'py>, p: &Polygon) -> PyResult<Bound<'py, PyTuple>> {
    let mut rings = Vec::with_capacity(1 + p.holes.len());
    rings.push(positions(py, &p.exterior)?);
    for h in &p.holes {
        rings.push(positions(py, h)?);
    }
    PyTuple::new(py, rings)
}

/// The GeoJSON `coordinates` of a geometry (tuples, lon/lat order; soundings carry the depth
/// as a third value), `None` for no geometry.
pub(crate) fn coordinates<'py>(py: Python<'py>, g: &Geometry) -> PyResult<Bound<'py, PyAny>> {
    Ok(match g {
        Geometry::None => py.None().into_bound(py),
        Geometry::Point(p) => position(py, p)?.into_any(),
        Geometry::Soundings(s) => {
            let items = s
                .iter()
                .map(|s| PyTuple::new(py, [s.lon, s.lat, s.depth]))
                .collect::<PyResult<Vec<_>>>()?;
            PyTuple::new(py, items)?.into_any()
        }
        Geometry::Line(chains) => match chains.as_slice() {
            [one] => positions(py, one)?.into_any(),
            many => {
                let items = many
                    .iter()
                    .map(|c| positions(py, c))
                    .collect::<PyResult<Vec<_>>>()?;
                PyTuple::new(py, items)?.into_any()
            }
        },
        Geometry::Area(polys) => match polys.as_slice() {
            [one] => polygon(py, one)?.into_any(),
            many => {
                let items = many
                    .iter()
                    .map(|p| polygon(py, p))
                    .collect::<PyResult<Vec<_>>>()?;
                PyTuple::new(py, items)?.into_any()
            }
        },
    })
}

/// The `__geo_interface__` mapping of a geometry: `{"type": …, "coordinates": …}`.
pub(crate) fn geo_interface<'py>(py: Python<'py>, g: &Geometry) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("type", geo_type(g))?;
    d.set_item("coordinates", coordinates(py, g)?)?;
    Ok(d)
}

/// A box as Python sees it: `(west, south, east, north)`.
pub(crate) fn bbox_tuple(b: BBox) -> (f64, f64, f64, f64) {
    (b.west, b.south, b.east, b.north)
}

/// The bounding box `(west, south, east, north)` of a geometry (of an area's exteriors, as
/// shapely gives it), `None` for no geometry.
pub(crate) fn bounds(g: &Geometry) -> Option<(f64, f64, f64, f64)> {
    let b = match g {
        Geometry::Area(polys) => BBox::of_points(polys.iter().flat_map(|p| &p.exterior)),
        _ => g.bbox(),
    };
    b.map(bbox_tuple)
}

// ISO WKB (OGC 06-103r4) geometry type codes; +1000 for geometries with Z.
const WKB_POINT: u32 = 1;
const WKB_LINESTRING: u32 = 2;
const WKB_POLYGON: u32 = 3;
const WKB_MULTIPOINT: u32 = 4;
const WKB_MULTILINESTRING: u32 = 5;
const WKB_MULTIPOLYGON: u32 = 6;
const WKB_Z: u32 = 1000;

/// ISO well-known binary, little endian (what GDAL and shapely read): soundings are a
/// MultiPoint Z with the depth as Z. Empty for no geometry.
pub(crate) fn wkb(g: &Geometry) -> Vec<u8> {
    let mut w = Wkb(Vec::new());
    match g {
        Geometry::None => {}
        Geometry::Point(p) => {
            w.header(WKB_POINT);
            w.xy(p);
        }
        Geometry::Soundings(s) => {
            w.header(WKB_MULTIPOINT + WKB_Z);
            w.count(s.len());
            for s in s {
                w.header(WKB_POINT + WKB_Z);
                w.f64(s.lon);
                w.f64(s.lat);
                w.f64(s.depth);
            }
        }
        Geometry::Line(chains) => match chains.as_slice() {
            [one] => w.line(one),
            many => {
                w.header(WKB_MULTILINESTRING);
                w.count(many.len());
                many.iter().for_each(|c| w.line(c));
            }
        },
        Geometry::Area(polys) => match polys.as_slice() {
            [one] => w.polygon(one),
            many => {
                w.header(WKB_MULTIPOLYGON);
                w.count(many.len());
                many.iter().for_each(|p| w.polygon(p));
            }
        },
    }
    w.0
}

struct Wkb(Vec<u8>);

impl Wkb {
    fn header(&mut self, kind: u32) {
        self.0.push(1); // little endian
        self.0.extend_from_slice(&kind.to_le_bytes());
    }

    fn count(&mut self, n: usize) {
        // Counts come from in-memory vectors; a WKB count is 32 bits, so saturate (a chart
        // cell's size limit keeps every real count far below).
        self.0
            .extend_from_slice(&u32::try_from(n).unwrap_or(u32::MAX).to_le_bytes());
    }

    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    fn xy(&mut self, p: &LonLat) {
        self.f64(p.lon);
        self.f64(p.lat);
    }

    fn points(&mut self, ps: &[LonLat]) {
        self.count(ps.len());
        self.0.reserve(ps.len() * 16);
        ps.iter().for_each(|p| self.xy(p));
    }

    fn line(&mut self, ps: &[LonLat]) {
        self.header(WKB_LINESTRING);
        self.points(ps);
    }

    fn polygon(&mut self, p: &Polygon) {
        self.header(WKB_POLYGON);
        self.count(1 + p.holes.len());
        self.points(&p.exterior);
        p.holes.iter().for_each(|h| self.points(h));
    }
}

/// A JSON value of the facade's reports as Python: `None`, `bool`, `int`, `float`, `str`,
/// `list` and `dict`, so Python sees the same keys and values as `plan … --json`.
pub(crate) fn json_value<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_value(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let d = PyDict::new(py);
            for (key, value) in map {
                d.set_item(key, json_value(py, value)?)?;
            }
            d.into_any()
        }
    })
}
