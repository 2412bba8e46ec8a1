//! Comparison of decoded features against the GDAL reference files written by
//! `tests/gdal/make_reference.py` (JSON lines, one feature per line; see the script for keys).

use std::collections::HashMap;
use std::fmt;
use std::path::Path;

use encroute_s57::{Feature, Geometry, LonLat, ObjectClass};
use serde_json::Value;

/// Tolerance on every bbox coordinate, degrees.
pub const BBOX_TOL: f64 = 1e-7;
/// Relative tolerance on polygon areas.
pub const AREA_REL_TOL: f64 = 1e-6;

/// One feature as GDAL read it.
#[derive(Debug, Clone)]
pub struct RefFeature {
    pub rcid: u32,
    pub objl: u16,
    pub class: String,
    pub prim: u8,
    pub lnam: String,
    pub lnam_refs: Vec<String>,
    pub attrs: Vec<(String, Value)>,
    pub geom: Option<String>,
    pub npts: usize,
    pub bbox: Option<[f64; 4]>,
    pub zrange: Option<[f64; 2]>,
    pub parts: usize,
    pub area: Option<f64>,
    pub rings: usize,
    pub ring_sum: Option<f64>,
}

/// Reads a reference file: its header and the features by RCID.
pub fn load_reference(path: &Path) -> (Value, HashMap<u32, RefFeature>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read reference {}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Value = serde_json::from_str(lines.next().unwrap_or("{}")).expect("header");
    let mut out = HashMap::new();
    for line in lines {
        let v: Value = serde_json::from_str(line).expect("reference line is JSON");
        let num = |k: &str| v.get(k).and_then(Value::as_u64).unwrap_or(0);
        let f = |k: &str| v.get(k).and_then(Value::as_f64);
        let arr = |k: &str| -> Option<Vec<f64>> {
            v.get(k)?.as_array()?.iter().map(Value::as_f64).collect()
        };
        let rf = RefFeature {
            rcid: num("r") as u32,
            objl: num("o") as u16,
            class: v["c"].as_str().unwrap_or_default().to_owned(),
            prim: num("p") as u8,
            lnam: v["l"].as_str().unwrap_or_default().to_owned(),
            lnam_refs: v
                .get("f")
                .and_then(Value::as_array)
                .map(|a| {
                    a.iter()
                        .filter_map(Value::as_str)
                        .map(str::to_owned)
                        .collect()
                })
                .unwrap_or_default(),
            attrs: v
                .get("a")
                .and_then(Value::as_object)
                .map(|o| o.iter().map(|(k, v)| (k.clone(), v.clone())).collect())
                .unwrap_or_default(),
            geom: v.get("g").and_then(Value::as_str).map(str::to_owned),
            npts: num("n") as usize,
            bbox: arr("b").and_then(|b| b.try_into().ok()),
            zrange: arr("z").and_then(|b| b.try_into().ok()),
            parts: num("k") as usize,
            area: f("ar"),
            rings: num("rg") as usize,
            ring_sum: f("rs"),
        };
        out.insert(rf.rcid, rf);
    }
    (header, out)
}

/// What differs for one feature.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Diff {
    /// In GDAL's output, not in ours.
    Missing,
    /// In ours, not in GDAL's.
    Extra,
    /// OBJL, class acronym or PRIM differ.
    Class,
    /// LNAM or LNAM_REFS differ.
    Lnam,
    /// An attribute value differs, or one side lacks an attribute.
    Attribute,
    /// One side has a geometry the other lacks, or the kinds differ.
    GeometryKind,
    /// Number of positions differs.
    PointCount,
    /// Number of line chains differs.
    Parts,
    /// Bounding box differs by more than [`BBOX_TOL`].
    Bbox,
    /// Sounding depth range differs.
    Depth,
    /// The same rings (count and total ring area match) but GDAL makes a different ring the
    /// exterior, or makes an outside ring a hole, so the polygon area differs.
    RingRoles,
    /// Polygon area (or ring count) differs.
    Area,
}

/// One mismatch: the feature and what differs, with details for the failure message.
#[derive(Debug, Clone)]
pub struct Mismatch {
    pub rcid: u32,
    pub class: String,
    pub diffs: Vec<Diff>,
    pub detail: String,
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "RCID {} {} {:?}: {}",
            self.rcid, self.class, self.diffs, self.detail
        )
    }
}

/// Summary of one cell's comparison.
#[derive(Debug, Default)]
pub struct Report {
    pub compared: usize,
    pub mismatches: Vec<Mismatch>,
}

/// The kind and summary of our geometry, in the reference's terms.
struct Ours {
    kind: &'static str,
    npts: usize,
    parts: usize,
    bbox: Option<[f64; 4]>,
    zrange: Option<[f64; 2]>,
    area: f64,
    rings: usize,
    ring_sum: f64,
}

/// |area| of a closed ring, square degrees; the shoelace runs relative to the first vertex
/// (with raw lon/lat the cancellation would cost five digits on small areas).
fn ring_area(r: &[LonLat]) -> f64 {
    let Some(o) = r.first() else { return 0.0 };
    let s: f64 = r
        .windows(2)
        .map(|w| {
            let (ax, ay, bx, by) = (
                w[0].lon - o.lon,
                w[0].lat - o.lat,
                w[1].lon - o.lon,
                w[1].lat - o.lat,
            );
            ax * by - bx * ay
        })
        .sum();
    (s / 2.0).abs()
}

fn summarise(g: &Geometry) -> Ours {
    let mut bbox: Option<[f64; 4]> = None;
    let mut add = |lon: f64, lat: f64| {
        let b = bbox.get_or_insert([lon, lat, lon, lat]);
        b[0] = b[0].min(lon);
        b[1] = b[1].min(lat);
        b[2] = b[2].max(lon);
        b[3] = b[3].max(lat);
    };
    let mut o = Ours {
        kind: "none",
        npts: 0,
        parts: 0,
        bbox: None,
        zrange: None,
        area: 0.0,
        rings: 0,
        ring_sum: 0.0,
    };
    match g {
        Geometry::None => {}
        Geometry::Point(p) => {
            o.kind = "point";
            o.npts = 1;
            add(p.lon, p.lat);
        }
        Geometry::Soundings(s) => {
            o.kind = "soundings";
            o.npts = s.len();
            let mut z = [f64::INFINITY, f64::NEG_INFINITY];
            for p in s {
                add(p.lon, p.lat);
                z[0] = z[0].min(p.depth);
                z[1] = z[1].max(p.depth);
            }
            o.zrange = Some(z);
        }
        Geometry::Line(chains) => {
            o.kind = "line";
            o.parts = chains.len();
            for c in chains {
                o.npts += c.len();
                c.iter().for_each(|p| add(p.lon, p.lat));
            }
        }
        Geometry::Area(polys) => {
            o.kind = "area";
            o.parts = polys.len();
            for p in polys {
                for (i, r) in std::iter::once(&p.exterior).chain(&p.holes).enumerate() {
                    o.npts += r.len();
                    o.rings += 1;
                    let a = ring_area(r);
                    o.ring_sum += a;
                    o.area += if i == 0 { a } else { -a };
                    r.iter().for_each(|q| add(q.lon, q.lat));
                }
            }
        }
    }
    o.bbox = bbox;
    o
}

fn ref_kind(g: Option<&str>) -> &'static str {
    match g {
        None => "none",
        Some("Point") => "point",
        Some("MultiPoint") => "soundings",
        Some("LineString" | "MultiLineString") => "line",
        Some("Polygon" | "MultiPolygon") => "area",
        Some(_) => "other",
    }
}

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-12)
}

/// Compares one attribute value as GDAL typed it with the text we decoded.
fn attr_matches(ours: &str, theirs: &Value) -> bool {
    match theirs {
        Value::String(s) => s == ours,
        Value::Number(n) => match (n.as_f64(), ours.trim().parse::<f64>()) {
            (Some(t), Ok(o)) => (t - o).abs() <= 1e-9 * t.abs().max(1.0),
            _ => false,
        },
        _ => false,
    }
}

/// Compares our features of one cell with GDAL's.
pub fn compare<'a>(
    ours: impl IntoIterator<Item = &'a Feature>,
    reference: &HashMap<u32, RefFeature>,
) -> Report {
    let mut report = Report::default();
    let mut seen = std::collections::HashSet::new();
    for f in ours {
        seen.insert(f.rcid);
        let class = f.objl.to_string();
        let Some(r) = reference.get(&f.rcid) else {
            // GDAL drops features of classes its catalogue lacks; they are listed as Extra.
            report.mismatches.push(Mismatch {
                rcid: f.rcid,
                class,
                diffs: vec![Diff::Extra],
                detail: "not in GDAL's output".into(),
            });
            continue;
        };
        report.compared += 1;
        let mut diffs = Vec::new();
        let mut detail = Vec::new();
        if f.objl != ObjectClass(r.objl) || class != r.class || f.prim.code() != r.prim {
            diffs.push(Diff::Class);
            detail.push(format!(
                "class {}/{} prim {} vs GDAL {}/{} prim {}",
                f.objl.0,
                class,
                f.prim.code(),
                r.objl,
                r.class,
                r.prim
            ));
        }
        let refs: Vec<String> = f
            .related
            .iter()
            .map(|x| format!("{:04X}{:08X}{:04X}", x.agen, x.fidn, x.fids))
            .collect();
        if f.lnam() != r.lnam || refs != r.lnam_refs {
            diffs.push(Diff::Lnam);
            detail.push(format!(
                "LNAM {} refs {refs:?} vs GDAL {} {:?}",
                f.lnam(),
                r.lnam,
                r.lnam_refs
            ));
        }
        // Attributes: every value GDAL set must be ours; every non-empty value of ours must
        // be GDAL's (GDAL leaves empty numeric values unset).
        let mut attr_bad = Vec::new();
        for (name, v) in &r.attrs {
            let mine = f
                .attributes
                .iter()
                .find(|a| a.code.acronym() == Some(name.as_str()));
            match mine {
                Some(a) if attr_matches(&a.raw, v) => {}
                Some(a) => attr_bad.push(format!("{name}={:?} vs GDAL {v}", a.raw)),
                None => attr_bad.push(format!("{name} missing, GDAL {v}")),
            }
        }
        for a in &f.attributes {
            if a.raw.is_empty() {
                continue;
            }
            let name = a.code.to_string();
            if !r.attrs.iter().any(|(k, _)| *k == name) {
                attr_bad.push(format!("{name}={:?} not in GDAL", a.raw));
            }
        }
        if !attr_bad.is_empty() {
            diffs.push(Diff::Attribute);
            detail.push(attr_bad.join("; "));
        }
        // Geometry.
        let o = summarise(&f.geometry);
        let rk = ref_kind(r.geom.as_deref());
        if o.kind != rk {
            diffs.push(Diff::GeometryKind);
            detail.push(format!("geometry {} vs GDAL {:?}", o.kind, r.geom));
        } else if rk != "none" {
            if o.npts != r.npts {
                diffs.push(Diff::PointCount);
                detail.push(format!("{} positions vs GDAL {}", o.npts, r.npts));
            }
            if rk == "line" && o.parts != r.parts {
                diffs.push(Diff::Parts);
                detail.push(format!("{} chains vs GDAL {}", o.parts, r.parts));
            }
            let bbox_ok = match (o.bbox, r.bbox) {
                (Some(a), Some(b)) => a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= BBOX_TOL),
                (None, None) => true,
                _ => false,
            };
            if !bbox_ok {
                diffs.push(Diff::Bbox);
                detail.push(format!("bbox {:?} vs GDAL {:?}", o.bbox, r.bbox));
            }
            if let (Some(a), Some(b)) = (o.zrange, r.zrange) {
                if (a[0] - b[0]).abs() > 1e-6 || (a[1] - b[1]).abs() > 1e-6 {
                    diffs.push(Diff::Depth);
                    detail.push(format!("depths {a:?} vs GDAL {b:?}"));
                }
            }
            if rk == "area" {
                let area_ok = r.area.is_some_and(|a| rel_close(o.area, a, AREA_REL_TOL));
                let rings_ok = o.rings == r.rings
                    && r.ring_sum
                        .is_some_and(|s| rel_close(o.ring_sum, s, AREA_REL_TOL));
                if !area_ok {
                    diffs.push(if rings_ok {
                        Diff::RingRoles
                    } else {
                        Diff::Area
                    });
                    detail.push(format!(
                        "area {:.9e} ({} rings, ring sum {:.9e}) vs GDAL {:?} ({} rings, ring sum {:?})",
                        o.area, o.rings, o.ring_sum, r.area, r.rings, r.ring_sum
                    ));
                } else if !rings_ok {
                    diffs.push(Diff::Area);
                    detail.push(format!("{} rings vs GDAL {}", o.rings, r.rings));
                }
            }
        }
        if !diffs.is_empty() {
            report.mismatches.push(Mismatch {
                rcid: f.rcid,
                class,
                diffs,
                detail: detail.join(" | "),
            });
        }
    }
    let mut missing: Vec<&RefFeature> = reference
        .values()
        .filter(|r| !seen.contains(&r.rcid))
        .collect();
    missing.sort_by_key(|r| r.rcid);
    for r in missing {
        report.compared += 1;
        report.mismatches.push(Mismatch {
            rcid: r.rcid,
            class: r.class.clone(),
            diffs: vec![Diff::Missing],
            detail: "in GDAL's output, not ours".into(),
        });
    }
    report.mismatches.sort_by_key(|m| m.rcid);
    report
}
