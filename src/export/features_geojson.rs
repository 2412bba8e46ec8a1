//! Chart features as an RFC 7946 GeoJSON FeatureCollection, written feature by feature.
//!
//! One GeoJSON Feature per S-57 feature. Its properties are, in this order, `RCID`, `PRIM`,
//! `GRUP`, `OBJL`, `class` (the object class acronym), `AGEN`, `FIDN`, `FIDS`, `LNAM`
//! (`%04X%08X%04X`), `RVER`, `cell` (the cell name), then every attribute by its acronym:
//! enumerations, integers and floats as JSON numbers, lists and text as strings (a list as the
//! text stored in the chart, e.g. `"3,1"`), and `null` for an attribute present without a
//! value. Geometry: a point as `Point`, soundings as a `MultiPoint` of `[lon, lat, depth]`,
//! lines as `LineString` (or `MultiLineString` when the edges do not chain), areas as `Polygon`
//! (or `MultiPolygon`), and `null` for features without geometry.
//!
//! Coordinates are printed in the shortest form that reads back to the same `f64` (never with
//! fixed decimals), so nothing the decoder computed is lost. Nothing is held for the whole
//! collection: the writer streams, and the caller's `Write` should be buffered.
//!
//! ```
//! use encroute::export::features_geojson::write_feature_collection;
//! use encroute::s57::Chart;
//!
//! let chart = Chart::default();
//! let mut out = Vec::new();
//! write_feature_collection(&mut out, &chart, chart.features.iter()).unwrap();
//! assert_eq!(out, b"{\"type\":\"FeatureCollection\",\"features\":[\n]}\n");
//! ```

use std::io::{self, Write};

use encroute_s57::{AttrValue, Chart, Feature, Geometry, LonLat, Polygon};
use serde_json::ser::{CompactFormatter, Formatter};

/// Writes a FeatureCollection of `features` (features of `chart`) to `out`, one Feature per
/// line, and flushes nothing: the caller owns `out`.
///
/// Features are formatted in batches, each batch split across the threads of the rayon pool
/// and written in order: the output is byte for byte that of one thread, while memory stays
/// bounded by a batch (about a megabyte of text), not the whole collection.
///
/// # Errors
/// Any I/O error from `out`.
pub fn write_feature_collection<'a, W, I>(out: &mut W, chart: &Chart, features: I) -> io::Result<()>
where
    W: Write + ?Sized,
    I: IntoIterator<Item = &'a Feature>,
{
    use rayon::prelude::*;
    // Features per batch; a feature is about a kilobyte of GeoJSON on average (NOAA cells).
    const BATCH: usize = 1024;
    let threads = rayon::current_num_threads().max(1);
    let piece = BATCH.div_ceil(threads).max(1);
    let format = |part: &[(usize, &Feature)]| -> Vec<u8> {
        let mut buf = Vec::with_capacity(part.len() * 1024);
        for &(k, feature) in part {
            buf.extend_from_slice(if k == 0 { b"\n" } else { b",\n" });
            let cell = chart
                .cells
                .get(feature.cell)
                .map_or("", |c| c.name.as_str());
            // cannot fail: writing to a Vec never fails
            let _ = write_feature(&mut buf, feature, cell);
        }
        buf
    };
    out.write_all(b"{\"type\":\"FeatureCollection\",\"features\":[")?;
    let mut batch: Vec<(usize, &Feature)> = Vec::with_capacity(BATCH);
    let mut features = features.into_iter().enumerate().peekable();
    while features.peek().is_some() {
        batch.clear();
        batch.extend(features.by_ref().take(BATCH));
        let parts: Vec<Vec<u8>> = batch.par_chunks(piece).map(format).collect();
        for part in &parts {
            out.write_all(part)?;
        }
    }
    out.write_all(b"\n]}\n")
}

/// Writes one GeoJSON Feature (no trailing separator) for `feature` of the cell named `cell`.
///
/// # Errors
/// Any I/O error from `out`.
pub fn write_feature<W: Write + ?Sized>(
    out: &mut W,
    feature: &Feature,
    cell: &str,
) -> io::Result<()> {
    let mut w = Out(out);
    w.raw(b"{\"type\":\"Feature\",\"properties\":{\"RCID\":")?;
    w.uint(u64::from(feature.rcid))?;
    w.raw(b",\"PRIM\":")?;
    w.uint(u64::from(feature.prim.code()))?;
    w.raw(b",\"GRUP\":")?;
    w.uint(u64::from(feature.grup))?;
    w.raw(b",\"OBJL\":")?;
    w.uint(u64::from(feature.objl.0))?;
    w.raw(b",\"class\":")?;
    match feature.objl.acronym() {
        Some(a) => w.string(a)?,
        None => w.raw(b"null")?,
    }
    w.raw(b",\"AGEN\":")?;
    w.uint(u64::from(feature.agen))?;
    w.raw(b",\"FIDN\":")?;
    w.uint(u64::from(feature.fidn))?;
    w.raw(b",\"FIDS\":")?;
    w.uint(u64::from(feature.fids))?;
    w.raw(b",\"LNAM\":\"")?;
    w.hex(u64::from(feature.agen), 4)?;
    w.hex(u64::from(feature.fidn), 8)?;
    w.hex(u64::from(feature.fids), 4)?;
    w.raw(b"\",\"RVER\":")?;
    w.uint(u64::from(feature.rver))?;
    w.raw(b",\"cell\":")?;
    w.string(cell)?;
    for attr in &feature.attributes {
        w.raw(b",")?;
        match attr.code.acronym() {
            Some(a) => w.string(a)?,
            // A code the catalogue does not know keeps its number as the key.
            None => w.string(&attr.code.0.to_string())?,
        }
        w.raw(b":")?;
        match &attr.value {
            AttrValue::Enum(v) => w.uint(u64::from(*v))?,
            AttrValue::Integer(v) => w.int(*v)?,
            AttrValue::Float(v) => w.float(*v)?,
            AttrValue::List(_) | AttrValue::Text(_) => w.string(&attr.raw)?,
            AttrValue::Unknown => w.raw(b"null")?,
        }
    }
    w.raw(b"},\"geometry\":")?;
    geometry_json(&mut w, &feature.geometry)?;
    w.raw(b"}")
}

/// Writes `geometry` as an RFC 7946 GeoJSON geometry object, `null` for no geometry or an empty
/// one: a point as `Point`, soundings as a `MultiPoint` of `[lon, lat, depth]`, lines as
/// `LineString` (`MultiLineString` when the edges do not chain), areas as `Polygon`
/// (`MultiPolygon`). Keys in the order `type`, `coordinates`; numbers in their shortest
/// round-trip form (serde_json's), `null` when not finite. The one GeoJSON geometry writer:
/// features here, dangers in [`crate::export::geojson::geometry`].
///
/// # Errors
/// Any I/O error from `out`.
pub fn write_geometry<W: Write + ?Sized>(out: &mut W, geometry: &Geometry) -> io::Result<()> {
    geometry_json(&mut Out(out), geometry)
}

fn geometry_json<W: Write + ?Sized>(w: &mut Out<'_, W>, geometry: &Geometry) -> io::Result<()> {
    match geometry {
        Geometry::None => w.raw(b"null"),
        Geometry::Point(p) => {
            w.raw(b"{\"type\":\"Point\",\"coordinates\":")?;
            w.position(*p)?;
            w.raw(b"}")
        }
        Geometry::Soundings(s) if s.is_empty() => w.raw(b"null"),
        Geometry::Soundings(soundings) => {
            w.raw(b"{\"type\":\"MultiPoint\",\"coordinates\":[")?;
            for (i, s) in soundings.iter().enumerate() {
                if i > 0 {
                    w.raw(b",")?;
                }
                w.raw(b"[")?;
                w.float(s.lon)?;
                w.raw(b",")?;
                w.float(s.lat)?;
                w.raw(b",")?;
                w.float(s.depth)?;
                w.raw(b"]")?;
            }
            w.raw(b"]}")
        }
        Geometry::Line(chains) => match chains.as_slice() {
            [] => w.raw(b"null"),
            [one] => {
                w.raw(b"{\"type\":\"LineString\",\"coordinates\":")?;
                w.positions(one)?;
                w.raw(b"}")
            }
            many => {
                w.raw(b"{\"type\":\"MultiLineString\",\"coordinates\":[")?;
                for (i, chain) in many.iter().enumerate() {
                    if i > 0 {
                        w.raw(b",")?;
                    }
                    w.positions(chain)?;
                }
                w.raw(b"]}")
            }
        },
        Geometry::Area(polygons) => match polygons.as_slice() {
            [] => w.raw(b"null"),
            [one] => {
                w.raw(b"{\"type\":\"Polygon\",\"coordinates\":")?;
                w.polygon(one)?;
                w.raw(b"}")
            }
            many => {
                w.raw(b"{\"type\":\"MultiPolygon\",\"coordinates\":[")?;
                for (i, p) in many.iter().enumerate() {
                    if i > 0 {
                        w.raw(b",")?;
                    }
                    w.polygon(p)?;
                }
                w.raw(b"]}")
            }
        },
    }
}

/// A thin JSON emitter over a writer: numbers through serde_json's formatter (shortest
/// round-trip floats), strings with JSON escapes.
struct Out<'a, W: Write + ?Sized>(&'a mut W);

impl<W: Write + ?Sized> Out<'_, W> {
    #[inline]
    fn raw(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.0.write_all(bytes)
    }

    /// `v` as `digits` upper-case hexadecimal digits (`%0nX`; `v` fits in them here).
    #[inline]
    fn hex(&mut self, v: u64, digits: u32) -> io::Result<()> {
        const HEX: &[u8; 16] = b"0123456789ABCDEF";
        let mut text = [0u8; 16];
        let n = digits.min(16) as usize;
        for (i, t) in text[..n].iter_mut().enumerate() {
            let shift = 4 * (n - 1 - i);
            *t = HEX[((v >> shift) & 0xF) as usize];
        }
        self.0.write_all(&text[..n])
    }

    #[inline]
    fn uint(&mut self, v: u64) -> io::Result<()> {
        CompactFormatter.write_u64(self.0, v)
    }

    #[inline]
    fn int(&mut self, v: i64) -> io::Result<()> {
        CompactFormatter.write_i64(self.0, v)
    }

    /// A float in its shortest round-trip form; JSON has no NaN or infinity, so those become
    /// `null`.
    #[inline]
    fn float(&mut self, v: f64) -> io::Result<()> {
        if v.is_finite() {
            CompactFormatter.write_f64(self.0, v)
        } else {
            self.0.write_all(b"null")
        }
    }

    /// A JSON string: `"` and `\` escaped, control characters as `\n`, `\t`, … or `\u00XX`;
    /// everything else (valid UTF-8 already) copied in runs.
    fn string(&mut self, s: &str) -> io::Result<()> {
        let bytes = s.as_bytes();
        self.0.write_all(b"\"")?;
        let mut start = 0;
        for (i, &b) in bytes.iter().enumerate() {
            let escape: &[u8] = match b {
                b'"' => b"\\\"",
                b'\\' => b"\\\\",
                b'\n' => b"\\n",
                b'\r' => b"\\r",
                b'\t' => b"\\t",
                0x08 => b"\\b",
                0x0C => b"\\f",
                0x00..=0x1F => b"",
                _ => continue,
            };
            self.0.write_all(&bytes[start..i])?;
            if escape.is_empty() {
                write!(self.0, "\\u{b:04x}")?;
            } else {
                self.0.write_all(escape)?;
            }
            start = i + 1;
        }
        self.0.write_all(&bytes[start..])?;
        self.0.write_all(b"\"")
    }

    #[inline]
    fn position(&mut self, p: LonLat) -> io::Result<()> {
        self.raw(b"[")?;
        self.float(p.lon)?;
        self.raw(b",")?;
        self.float(p.lat)?;
        self.raw(b"]")
    }

    fn positions(&mut self, ps: &[LonLat]) -> io::Result<()> {
        self.raw(b"[")?;
        for (i, p) in ps.iter().enumerate() {
            if i > 0 {
                self.raw(b",")?;
            }
            self.position(*p)?;
        }
        self.raw(b"]")
    }

    fn polygon(&mut self, p: &Polygon) -> io::Result<()> {
        self.raw(b"[")?;
        self.positions(&p.exterior)?;
        for hole in &p.holes {
            self.raw(b",")?;
            self.positions(hole)?;
        }
        self.raw(b"]")
    }
}

#[cfg(test)]
mod tests {
    use encroute_s57::{Attribute, AttributeCode, CellInfo, ObjectClass, Primitive, Sounding};
    use serde_json::{json, Value};

    use super::*;

    fn cell(name: &str) -> CellInfo {
        CellInfo {
            name: name.into(),
            path: format!("{name}.000").into(),
            updates: Vec::new(),
            edition: 1,
            update: 0,
            issue_date: "20240101".into(),
            update_date: String::new(),
            intended_usage: 5,
            scale: 20_000,
            comf: 10_000_000,
            somf: 10,
            bbox: None,
            coverage: Vec::new(),
        }
    }

    fn feature(objl: ObjectClass, prim: Primitive, geometry: Geometry) -> Feature {
        Feature {
            cell: 0,
            rcid: 42,
            prim,
            grup: 2,
            objl,
            rver: 3,
            agen: 550,
            fidn: 0x1234_5678,
            fids: 0x1F,
            attributes: Vec::new(),
            related: Vec::new(),
            geometry,
        }
    }

    fn attr(acronym: &str, value: AttrValue, raw: &str) -> Attribute {
        Attribute {
            code: AttributeCode::from_acronym(acronym).unwrap(),
            value,
            raw: raw.into(),
            national: false,
        }
    }

    fn render(chart: &Chart) -> Value {
        let mut out = Vec::new();
        write_feature_collection(&mut out, chart, chart.features.iter()).unwrap();
        serde_json::from_slice(&out).unwrap()
    }

    #[test]
    fn batches_keep_every_feature_in_order() {
        // More features than one batch, and a count that leaves a partial last batch.
        let mut chart = Chart::default();
        chart.cells.push(cell("US0TEST0"));
        for k in 0..2_500u32 {
            let mut f = feature(ObjectClass::WRECKS, Primitive::Point, Geometry::None);
            f.rcid = k;
            chart.features.push(f);
        }
        let v = render(&chart);
        let features = v["features"].as_array().unwrap();
        assert_eq!(features.len(), 2_500);
        for (k, f) in features.iter().enumerate() {
            assert_eq!(
                f["properties"]["RCID"],
                json!(k),
                "feature {k} out of order"
            );
        }
        // The empty collection is still valid JSON.
        let empty = render(&Chart::default());
        assert_eq!(empty["features"].as_array().map(Vec::len), Some(0));
    }

    #[test]
    fn properties_and_attribute_types() {
        let mut f = feature(
            ObjectClass::WRECKS,
            Primitive::Point,
            Geometry::Point(LonLat::new(-76.123_456_789_012_3, 38.1)),
        );
        f.attributes = vec![
            attr("CATWRK", AttrValue::Enum(2), "2"),
            attr("VALSOU", AttrValue::Float(3.7), "3.7"),
            attr("SCAMIN", AttrValue::Integer(-5), "-5"),
            attr("QUASOU", AttrValue::List(vec![3, 1]), "3,1"),
            attr(
                "OBJNAM",
                AttrValue::Text("Wreck \"A\"\n".into()),
                "Wreck \"A\"\n",
            ),
            attr("EXPSOU", AttrValue::Unknown, ""),
            Attribute {
                code: AttributeCode(9999),
                value: AttrValue::Text("x".into()),
                raw: "x".into(),
                national: true,
            },
        ];
        let chart = Chart {
            cells: vec![cell("US4MD81M")],
            features: vec![f],
            problems: Vec::new(),
        };
        let v = render(&chart);
        assert_eq!(v["type"], "FeatureCollection");
        let f = &v["features"][0];
        assert_eq!(f["type"], "Feature");
        let p = &f["properties"];
        assert_eq!(
            *p,
            json!({
                "RCID": 42, "PRIM": 1, "GRUP": 2, "OBJL": 159, "class": "WRECKS", "AGEN": 550,
                "FIDN": 0x1234_5678, "FIDS": 31, "LNAM": "022612345678001F", "RVER": 3,
                "cell": "US4MD81M", "CATWRK": 2, "VALSOU": 3.7, "SCAMIN": -5, "QUASOU": "3,1",
                "OBJNAM": "Wreck \"A\"\n", "EXPSOU": null, "9999": "x"
            })
        );
        // Property order as documented.
        let keys: Vec<&String> = p.as_object().unwrap().keys().collect();
        let _ = keys; // serde_json's Map sorts keys; order is checked on the raw text below.
        let mut out = Vec::new();
        write_feature(&mut out, &chart.features[0], "US4MD81M").unwrap();
        let text = String::from_utf8(out).unwrap();
        let pos = |k: &str| text.find(&format!("\"{k}\":")).unwrap();
        let order = [
            "RCID", "PRIM", "GRUP", "OBJL", "class", "AGEN", "FIDN", "FIDS", "LNAM", "RVER",
            "cell", "CATWRK",
        ];
        assert!(order.windows(2).all(|w| pos(w[0]) < pos(w[1])), "{text}");
        // Exact shortest round-trip coordinates.
        assert!(text.contains("[-76.1234567890123,38.1]"), "{text}");
        assert_eq!(
            f["geometry"],
            json!({"type": "Point", "coordinates": [-76.1234567890123, 38.1]})
        );
    }

    #[test]
    fn geometry_kinds() {
        let ring = |x: f64| {
            vec![
                LonLat::new(x, 0.0),
                LonLat::new(x + 1.0, 0.0),
                LonLat::new(x + 1.0, 1.0),
                LonLat::new(x, 0.0),
            ]
        };
        let hole = vec![
            LonLat::new(0.2, 0.1),
            LonLat::new(0.3, 0.2),
            LonLat::new(0.4, 0.1),
            LonLat::new(0.2, 0.1),
        ];
        let chart = Chart {
            cells: vec![cell("A"), cell("B")],
            features: vec![
                feature(
                    ObjectClass::SOUNDG,
                    Primitive::Point,
                    Geometry::Soundings(vec![
                        Sounding {
                            lon: 1.5,
                            lat: 2.25,
                            depth: 12.3,
                        },
                        Sounding {
                            lon: 1.0e-7,
                            lat: -2.0,
                            depth: -0.4,
                        },
                    ]),
                ),
                feature(
                    ObjectClass::DEPCNT,
                    Primitive::Line,
                    Geometry::Line(vec![ring(0.0)]),
                ),
                feature(
                    ObjectClass::DEPCNT,
                    Primitive::Line,
                    Geometry::Line(vec![ring(0.0), ring(5.0)]),
                ),
                feature(
                    ObjectClass::DEPARE,
                    Primitive::Area,
                    Geometry::Area(vec![Polygon {
                        exterior: ring(0.0),
                        holes: vec![hole.clone()],
                    }]),
                ),
                Feature {
                    cell: 1,
                    ..feature(
                        ObjectClass::LNDARE,
                        Primitive::Area,
                        Geometry::Area(vec![
                            Polygon {
                                exterior: ring(0.0),
                                holes: Vec::new(),
                            },
                            Polygon {
                                exterior: ring(5.0),
                                holes: Vec::new(),
                            },
                        ]),
                    )
                },
                feature(ObjectClass::M_QUAL, Primitive::None, Geometry::None),
                feature(
                    ObjectClass::DEPCNT,
                    Primitive::Line,
                    Geometry::Line(Vec::new()),
                ),
            ],
            problems: Vec::new(),
        };
        let v = render(&chart);
        let g = |i: usize| v["features"][i]["geometry"].clone();
        assert_eq!(
            g(0),
            json!({"type": "MultiPoint", "coordinates": [[1.5, 2.25, 12.3], [1.0e-7, -2.0, -0.4]]})
        );
        assert_eq!(g(1)["type"], "LineString");
        assert_eq!(g(1)["coordinates"].as_array().unwrap().len(), 4);
        assert_eq!(g(2)["type"], "MultiLineString");
        assert_eq!(g(2)["coordinates"][1][0], json!([5.0, 0.0]));
        assert_eq!(g(3)["type"], "Polygon");
        assert_eq!(g(3)["coordinates"][1][1], json!([0.3, 0.2]));
        assert_eq!(g(4)["type"], "MultiPolygon");
        assert_eq!(v["features"][4]["properties"]["cell"], "B");
        assert_eq!(g(5), Value::Null);
        assert_eq!(g(6), Value::Null);
        assert_eq!(v["features"].as_array().unwrap().len(), 7);
    }

    #[test]
    fn non_finite_numbers_stay_valid_json() {
        let chart = Chart {
            cells: vec![cell("A")],
            features: vec![feature(
                ObjectClass::SOUNDG,
                Primitive::Point,
                Geometry::Soundings(vec![Sounding {
                    lon: 1.0,
                    lat: 2.0,
                    depth: f64::NAN,
                }]),
            )],
            problems: Vec::new(),
        };
        let v = render(&chart);
        assert_eq!(
            v["features"][0]["geometry"]["coordinates"],
            json!([[1.0, 2.0, null]])
        );
    }
}
