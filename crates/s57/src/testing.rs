//! Synthetic S-57 base cells for tests, written with the crate's own ISO 8211 writer
//! ([`crate::iso8211::write`]): features given as lon/lat points, lines and rings, with
//! attributes as `(acronym, value)` text, become the bytes of a `.000` file that this decoder
//! (and GDAL's S-57 driver) reads.
//!
//! The module is behind the cargo feature `testing`, which no build of the library enables;
//! the tests of another crate get it from a dev-dependency:
//!
//! ```toml
//! [dev-dependencies]
//! encroute-s57 = { workspace = true, features = ["testing"] }
//! ```
//!
//! (This crate's own unit tests always see it.)
//!
//! ```
//! use encroute_s57::testing::CellBuilder;
//! use encroute_s57::{AttributeCode, ObjectClass};
//!
//! let square = [(1.0, 50.0), (1.1, 50.0), (1.1, 50.1), (1.0, 50.1)];
//! let mut cell = CellBuilder::new("ZZ5TEST1");
//! cell.area("M_COVR", &square, &[("CATCOV", "1")]);
//! cell.area("DEPARE", &square, &[("DRVAL1", "20"), ("DRVAL2", "50")]);
//! let wreck = cell.point("WRECKS", (1.05, 50.05), &[("CATWRK", "2"), ("VALSOU", "4.5")]);
//! let chart = cell.decode()?;
//! assert_eq!(chart.cells[0].name, "ZZ5TEST1");
//! assert_eq!(chart.cells[0].coverage.len(), 1);
//! let f = chart.features.iter().find(|f| f.rcid == wreck).unwrap();
//! assert_eq!(f.objl, ObjectClass::WRECKS);
//! assert_eq!(f.attr_f64(AttributeCode::VALSOU), Some(4.5));
//! # Ok::<(), encroute_s57::Error>(())
//! ```
//!
//! # What is written
//!
//! One base cell (EXPP 1, product ENC, profile EN, S-57 edition 3.1), chain-node topology:
//! - DSID and DSSI (record counts filled in; ATTF in ISO 8859-1, lexical level 1; NATF in
//!   UCS-2, level 2), then DSPM: WGS-84, depths and heights in metres, COMF 10⁷, SOMF 10.
//! - A point is an isolated node (SG2D). A line is one edge between two connected nodes, its
//!   other positions the edge's SG2D. An area ring is one closed edge from and back to a
//!   connected node at its first position, stored clockwise; the exterior ring points to it
//!   forward (ORNT 1, USAG 1), a hole backward (ORNT 2, USAG 2), so exteriors are clockwise and
//!   holes anticlockwise as S-57 asks. Nodes at the same position are one node, and the same
//!   ring given twice (an M_COVR and a DEPARE over the whole cell) is one edge used by both.
//! - Feature records (FRID, FOID with AGEN 550 and FIDN = RCID, ATTF, NATF, FSPT) in the order
//!   they were added, RCIDs from 1; GRUP 1 for the skin-of-the-earth classes, else 2.
//!
//! Rings that only touch are not split into shared edges: a border between two areas is
//! stored once per ring. Decoders read that as intended; an S-58 validator would flag it.
//!
//! Classes and attributes are named by acronym (or by code, as digits); attributes 300–304
//! (NINFOM, NOBJNM, NPLDST, $NTXST, NTXTDS) go into NATF, the others into ATTF. The builder
//! panics on an acronym the catalogue does not know, a ring of fewer than three positions, a
//! line of fewer than two, or an ATTF value that ISO 8859-1 cannot hold: these are mistakes in
//! the test, not in data.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::catalogue;
use crate::codes::{AttributeCode, ObjectClass};
use crate::iso8211::write::{FieldData, FileBuilder};
use crate::model::Chart;
use crate::records::{RCNM_CONNECTED_NODE, RCNM_EDGE, RCNM_FEATURE, RCNM_ISOLATED_NODE};

/// Coordinate multiplication factor: 10⁷ units per degree.
const COMF: f64 = 10_000_000.0;
/// FOID AGEN of every feature.
const AGEN: u16 = 550;
/// Unused (null) value of a `b11` subfield.
const NULL: u8 = 255;

/// A position in stored units: (x = longitude, y = latitude) × COMF.
type Pt = (i32, i32);

#[derive(Debug, Clone)]
enum Shape {
    Point(Pt),
    Line(Vec<Pt>),
    /// Exterior first, then holes; each ring open (first position not repeated).
    Area(Vec<Vec<Pt>>),
}

#[derive(Debug, Clone)]
struct Feat {
    objl: u16,
    attrs: Vec<(u16, String)>,
    shape: Shape,
}

/// Builds one synthetic S-57 base cell; see the [module documentation](self).
#[derive(Debug, Clone)]
pub struct CellBuilder {
    name: String,
    scale: u32,
    usage: u8,
    edition: u32,
    issue_date: String,
    features: Vec<Feat>,
}

fn to_pt((lon, lat): (f64, f64)) -> Pt {
    ((lon * COMF).round() as i32, (lat * COMF).round() as i32)
}

/// An object class by acronym (or code as digits).
fn class_code(acronym: &str) -> u16 {
    acronym
        .parse()
        .ok()
        .or_else(|| ObjectClass::from_acronym(acronym).map(|c| c.0))
        .unwrap_or_else(|| panic!("object class {acronym:?} is not in the catalogue"))
}

/// An attribute by acronym (or code as digits).
fn attribute_code(acronym: &str) -> u16 {
    acronym
        .parse()
        .ok()
        .or_else(|| AttributeCode::from_acronym(acronym).map(|c| c.0))
        .unwrap_or_else(|| panic!("attribute {acronym:?} is not in the catalogue"))
}

fn is_national(code: u16) -> bool {
    (300..=304).contains(&code)
}

/// Twice the signed area (shoelace; positive anticlockwise).
fn area2(ring: &[Pt]) -> i128 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            i128::from(a.0) * i128::from(b.1) - i128::from(b.0) * i128::from(a.1)
        })
        .sum()
}

/// The ring as stored: clockwise, from its smallest position (so that the same ring given
/// twice, from any start and either way round, is one edge).
fn canonical(mut ring: Vec<Pt>) -> Vec<Pt> {
    if area2(&ring) > 0 {
        ring.reverse();
    }
    let start = (0..ring.len()).min_by_key(|&i| ring[i]).unwrap_or(0);
    ring.rotate_left(start);
    ring
}

/// ISO 8859-1 bytes of an ATTF value.
fn latin1(s: &str) -> Vec<u8> {
    s.chars()
        .map(|c| {
            u8::try_from(u32::from(c))
                .unwrap_or_else(|_| panic!("{c:?} in {s:?} is not in ISO 8859-1 (use NATF)"))
        })
        .collect()
}

impl CellBuilder {
    /// An empty cell named `name` (8 characters, e.g. `ZZ5TEST1`): compilation scale
    /// 1:22,000, intended usage 5 (harbour), edition 1, issued 2025-01-01.
    pub fn new(name: &str) -> Self {
        Self {
            name: name.to_owned(),
            scale: 22_000,
            usage: 5,
            edition: 1,
            issue_date: "20250101".to_owned(),
            features: Vec::new(),
        }
    }

    /// The same cell with another compilation scale denominator (DSPM CSCL).
    #[must_use]
    pub fn with_scale(mut self, scale: u32) -> Self {
        self.scale = scale;
        self
    }

    /// The same cell with another intended usage (DSID INTU, 1 overview … 6 berthing).
    #[must_use]
    pub fn with_usage(mut self, usage: u8) -> Self {
        self.usage = usage;
        self
    }

    /// The same cell with another edition number (DSID EDTN).
    #[must_use]
    pub fn with_edition(mut self, edition: u32) -> Self {
        self.edition = edition;
        self
    }

    /// The same cell with another issue date (DSID ISDT, `YYYYMMDD`).
    #[must_use]
    pub fn with_issue_date(mut self, date: &str) -> Self {
        self.issue_date = date.to_owned();
        self
    }

    /// The file name of the base cell: the name with `.000`.
    pub fn file_name(&self) -> String {
        format!("{}.000", self.name)
    }

    fn add(&mut self, class: &str, attrs: &[(&str, &str)], shape: Shape) -> u32 {
        self.features.push(Feat {
            objl: class_code(class),
            attrs: attrs
                .iter()
                .map(|&(a, v)| (attribute_code(a), v.to_owned()))
                .collect(),
            shape,
        });
        self.features.len() as u32
    }

    /// Adds a point feature at `(lon, lat)`; returns its FRID RCID.
    pub fn point(&mut self, class: &str, at: (f64, f64), attrs: &[(&str, &str)]) -> u32 {
        self.add(class, attrs, Shape::Point(to_pt(at)))
    }

    /// Adds a line feature through `positions` (`(lon, lat)`; at least two; the same first and
    /// last position close it); returns its FRID RCID.
    pub fn line(&mut self, class: &str, positions: &[(f64, f64)], attrs: &[(&str, &str)]) -> u32 {
        assert!(positions.len() >= 2, "a line needs two positions");
        let pts = positions.iter().copied().map(to_pt).collect();
        self.add(class, attrs, Shape::Line(pts))
    }

    /// Adds an area feature bounded by `ring` (`(lon, lat)`, either way round, closed or not;
    /// at least three distinct positions); returns its FRID RCID.
    pub fn area(&mut self, class: &str, ring: &[(f64, f64)], attrs: &[(&str, &str)]) -> u32 {
        self.area_with_holes(class, ring, &[], attrs)
    }

    /// Adds an area feature bounded by `exterior` with the holes `holes` (rings as in
    /// [`area`](Self::area)); returns its FRID RCID.
    pub fn area_with_holes(
        &mut self,
        class: &str,
        exterior: &[(f64, f64)],
        holes: &[&[(f64, f64)]],
        attrs: &[(&str, &str)],
    ) -> u32 {
        let rings = std::iter::once(exterior)
            .chain(holes.iter().copied())
            .map(|r| {
                let mut pts: Vec<Pt> = r.iter().copied().map(to_pt).collect();
                if pts.len() > 1 && pts.first() == pts.last() {
                    pts.pop();
                }
                assert!(pts.len() >= 3, "a ring needs three positions");
                pts
            })
            .collect();
        self.add(class, attrs, Shape::Area(rings))
    }

    /// The bytes of the base cell file.
    pub fn build(&self) -> Vec<u8> {
        Writer::new(self).finish()
    }

    /// The cell decoded by [`crate::decode_cell`], as if read from [`file_name`](Self::file_name).
    ///
    /// # Errors
    /// Those of [`crate::decode_cell`] (none for a cell this builder writes).
    pub fn decode(&self) -> crate::error::Result<Chart> {
        crate::decode_cell(Path::new(&self.file_name()), &self.build(), &[])
    }

    /// Writes the base cell into `dir` as [`file_name`](Self::file_name); returns its path.
    ///
    /// # Errors
    /// Any error writing the file.
    pub fn write_to(&self, dir: &Path) -> std::io::Result<PathBuf> {
        let path = dir.join(self.file_name());
        std::fs::write(&path, self.build())?;
        Ok(path)
    }
}

/// One file being written: the vector records first (isolated nodes, connected nodes, edges),
/// then the features.
struct Writer<'a> {
    cell: &'a CellBuilder,
    isolated: Vec<Pt>,
    connected: Vec<Pt>,
    connected_at: HashMap<Pt, u32>,
    /// Each edge: begin node, interior positions, end node (RCIDs from 1 in order).
    edges: Vec<(u32, Vec<Pt>, u32)>,
    ring_edges: HashMap<Vec<Pt>, u32>,
    /// Each feature's spatial pointers: (RCNM, RCID, ORNT, USAG).
    pointers: Vec<Vec<(u8, u32, u8, u8)>>,
}

impl<'a> Writer<'a> {
    fn new(cell: &'a CellBuilder) -> Self {
        let mut w = Writer {
            cell,
            isolated: Vec::new(),
            connected: Vec::new(),
            connected_at: HashMap::new(),
            edges: Vec::new(),
            ring_edges: HashMap::new(),
            pointers: Vec::new(),
        };
        for f in &cell.features {
            let ptrs = match &f.shape {
                Shape::Point(p) => {
                    w.isolated.push(*p);
                    vec![(RCNM_ISOLATED_NODE, w.isolated.len() as u32, NULL, NULL)]
                }
                Shape::Line(pts) => {
                    let (first, last) = (w.node(pts[0]), w.node(pts[pts.len() - 1]));
                    w.edges.push((first, pts[1..pts.len() - 1].to_vec(), last));
                    vec![(RCNM_EDGE, w.edges.len() as u32, 1, NULL)]
                }
                Shape::Area(rings) => rings
                    .iter()
                    .enumerate()
                    .map(|(i, ring)| {
                        let edge = w.ring(ring);
                        // Stored clockwise: an exterior forward, a hole backward.
                        let (ornt, usag) = if i == 0 { (1, 1) } else { (2, 2) };
                        (RCNM_EDGE, edge, ornt, usag)
                    })
                    .collect(),
            };
            w.pointers.push(ptrs);
        }
        w
    }

    /// The connected node at `p`, added if there is none.
    fn node(&mut self, p: Pt) -> u32 {
        if let Some(&n) = self.connected_at.get(&p) {
            return n;
        }
        self.connected.push(p);
        let n = self.connected.len() as u32;
        self.connected_at.insert(p, n);
        n
    }

    /// The closed edge of a ring, added if the ring is new.
    fn ring(&mut self, ring: &[Pt]) -> u32 {
        let stored = canonical(ring.to_vec());
        if let Some(&e) = self.ring_edges.get(&stored) {
            return e;
        }
        let node = self.node(stored[0]);
        self.edges.push((node, stored[1..].to_vec(), node));
        let e = self.edges.len() as u32;
        self.ring_edges.insert(stored, e);
        e
    }

    fn finish(self) -> Vec<u8> {
        let cell = self.cell;
        let mut f = ddr();
        let mut n: u16 = 0;
        let mut id = || {
            n += 1;
            ("0001", FieldData::new().b12(n).end())
        };
        let kind = |objl: u16| catalogue::object_class(ObjectClass(objl)).map(|c| c.class);
        let count = |k: &str| {
            cell.features
                .iter()
                .filter(|x| kind(x.objl).unwrap_or("G") == k)
                .count() as u32
        };
        let dsid = FieldData::new()
            .b11(10)
            .b14(1)
            .b11(1) // EXPP: new data set
            .b11(cell.usage)
            .text(&cell.file_name())
            .text(&cell.edition.to_string())
            .text("0")
            .fixed(&cell.issue_date) // UADT
            .fixed(&cell.issue_date) // ISDT
            .fixed("03.1")
            .b11(1) // PRSP: ENC
            .text("")
            .text("2.0")
            .b11(1) // PROF: EN
            .b12(AGEN)
            .text("encroute_s57::testing")
            .end();
        let dssi = FieldData::new()
            .b11(2) // DSTR: chain-node
            .b11(1) // AALL: ISO 8859-1
            .b11(2) // NALL: UCS-2
            .b14(count("M"))
            .b14(count("$"))
            .b14(count("G"))
            .b14(count("C"))
            .b14(self.isolated.len() as u32)
            .b14(self.connected.len() as u32)
            .b14(self.edges.len() as u32)
            .b14(0)
            .end();
        f.record(&[id(), ("DSID", dsid), ("DSSI", dssi)]);
        let dspm = FieldData::new()
            .b11(20)
            .b14(1)
            .b11(2) // HDAT: WGS-84
            .b11(17) // VDAT: mean sea level
            .b11(23) // SDAT: lowest astronomical tide
            .b14(cell.scale)
            .b11(1) // DUNI: metres
            .b11(1) // HUNI: metres
            .b11(1) // PUNI: metres
            .b11(1) // COUN: latitude/longitude
            .b14(COMF as u32)
            .b14(10) // SOMF
            .text("")
            .end();
        f.record(&[id(), ("DSPM", dspm)]);

        let sg2d = |pts: &[Pt]| {
            pts.iter()
                .fold(FieldData::new(), |d, &(x, y)| d.b24(y).b24(x))
                .end()
        };
        let vrid = |rcnm: u8, rcid: usize| {
            let d = FieldData::new()
                .b11(rcnm)
                .b14(rcid as u32 + 1)
                .b12(1)
                .b11(1);
            ("VRID", d.end())
        };
        for (i, p) in self.isolated.iter().enumerate() {
            f.record(&[id(), vrid(RCNM_ISOLATED_NODE, i), ("SG2D", sg2d(&[*p]))]);
        }
        for (i, p) in self.connected.iter().enumerate() {
            f.record(&[id(), vrid(RCNM_CONNECTED_NODE, i), ("SG2D", sg2d(&[*p]))]);
        }
        for (i, (begin, interior, end)) in self.edges.iter().enumerate() {
            let vrpt = FieldData::new()
                .name(RCNM_CONNECTED_NODE, *begin)
                .b11(NULL)
                .b11(NULL)
                .b11(1) // TOPI: beginning node
                .b11(NULL)
                .name(RCNM_CONNECTED_NODE, *end)
                .b11(NULL)
                .b11(NULL)
                .b11(2) // TOPI: end node
                .b11(NULL)
                .end();
            let mut fields = vec![id(), vrid(RCNM_EDGE, i), ("VRPT", vrpt)];
            if !interior.is_empty() {
                fields.push(("SG2D", sg2d(interior)));
            }
            f.record(&fields);
        }

        for (i, (feat, ptrs)) in cell.features.iter().zip(&self.pointers).enumerate() {
            let rcid = i as u32 + 1;
            let prim = match feat.shape {
                Shape::Point(_) => 1,
                Shape::Line(_) => 2,
                Shape::Area(_) => 3,
            };
            let grup = match feat.objl {
                // DEPARE, DRGARE, FLODOC, HULKES, LNDARE, PONTON, UNSARE
                42 | 46 | 57 | 65 | 71 | 95 | 154 => 1,
                _ => 2,
            };
            let frid = FieldData::new()
                .b11(RCNM_FEATURE)
                .b14(rcid)
                .b11(prim)
                .b11(grup)
                .b12(feat.objl)
                .b12(1)
                .b11(1);
            let foid = FieldData::new().b12(AGEN).b14(rcid).b12(1);
            let mut fields = vec![id(), ("FRID", frid.end()), ("FOID", foid.end())];
            let (national, plain): (Vec<_>, Vec<_>) =
                feat.attrs.iter().partition(|(c, _)| is_national(*c));
            if !plain.is_empty() {
                let attf = plain.iter().fold(FieldData::new(), |d, (c, v)| {
                    d.b12(*c).bytes(&latin1(v)).bytes(&[0x1F])
                });
                fields.push(("ATTF", attf.end()));
            }
            if !national.is_empty() {
                let natf = national
                    .iter()
                    .fold(FieldData::new(), |d, (c, v)| d.b12(*c).text_ucs2(v));
                // The field terminator in UCS-2 takes two bytes too.
                fields.push(("NATF", natf.bytes(&[0x1E, 0]).into_bytes()));
            }
            let fspt = ptrs
                .iter()
                .fold(FieldData::new(), |d, &(rcnm, rcid, ornt, usag)| {
                    d.name(rcnm, rcid).b11(ornt).b11(usag).b11(NULL)
                });
            fields.push(("FSPT", fspt.end()));
            f.record(&fields);
        }
        f.build()
    }
}

/// The DDR of an S-57 base cell: the fields this module writes, described as NOAA's cells
/// describe them.
fn ddr() -> FileBuilder {
    let mut f = FileBuilder::new();
    let fields = [
        (
            "0001",
            "0500;&   ",
            "ISO/IEC 8211 Record Identifier",
            "",
            "(b12)",
        ),
        (
            "DSID",
            "1600;&   ",
            "Data set identification field",
            "RCNM!RCID!EXPP!INTU!DSNM!EDTN!UPDN!UADT!ISDT!STED!PRSP!PSDN!PRED!PROF!AGEN!COMT",
            "(b11,b14,2b11,3A,2A(8),R(4),b11,2A,b11,b12,A)",
        ),
        (
            "DSSI",
            "1600;&   ",
            "Data set structure information field",
            "DSTR!AALL!NALL!NOMR!NOCR!NOGR!NOLR!NOIN!NOCN!NOED!NOFA",
            "(3b11,8b14)",
        ),
        (
            "DSPM",
            "1600;&   ",
            "Data set parameter field",
            "RCNM!RCID!HDAT!VDAT!SDAT!CSCL!DUNI!HUNI!PUNI!COUN!COMF!SOMF!COMT",
            "(b11,b14,3b11,b14,4b11,2b14,A)",
        ),
        (
            "VRID",
            "1600;&   ",
            "Vector record identifier field",
            "RCNM!RCID!RVER!RUIN",
            "(b11,b14,b12,b11)",
        ),
        (
            "VRPT",
            "2600;&   ",
            "Vector record pointer field",
            "*NAME!ORNT!USAG!TOPI!MASK",
            "(B(40),4b11)",
        ),
        (
            "SG2D",
            "2500;&   ",
            "2-D coordinate field",
            "*YCOO!XCOO",
            "(2b24)",
        ),
        (
            "FRID",
            "1600;&   ",
            "Feature record identifier field",
            "RCNM!RCID!PRIM!GRUP!OBJL!RVER!RUIN",
            "(b11,b14,2b11,2b12,b11)",
        ),
        (
            "FOID",
            "1600;&   ",
            "Feature object identifier field",
            "AGEN!FIDN!FIDS",
            "(b12,b14,b12)",
        ),
        (
            "ATTF",
            "2600;&-A ",
            "Feature record attribute field",
            "*ATTL!ATVL",
            "(b12,A)",
        ),
        (
            "NATF",
            "2600;&-A ",
            "Feature record national attribute field",
            "*ATTL!ATVL",
            "(b12,A)",
        ),
        (
            "FSPT",
            "2600;&   ",
            "Feature record to spatial record pointer field",
            "*NAME!ORNT!USAG!MASK",
            "(B(40),3b11)",
        ),
    ];
    for (tag, controls, name, labels, formats) in fields {
        f.describe(tag, controls, name, labels, formats);
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Geometry, LonLat, Severity};

    fn ll(pts: &[(f64, f64)]) -> Vec<LonLat> {
        pts.iter().map(|&(x, y)| LonLat::new(x, y)).collect()
    }

    #[test]
    fn a_built_cell_decodes_to_what_was_given() {
        let outer = [(1.0, 50.0), (1.2, 50.0), (1.2, 50.2), (1.0, 50.2)];
        // Anticlockwise, closed: the builder stores it clockwise, once for both features.
        let island = [(1.05, 50.05), (1.1, 50.05), (1.1, 50.1), (1.05, 50.05)];
        let mut b = CellBuilder::new("ZZ5TEST1")
            .with_scale(12_000)
            .with_usage(6)
            .with_edition(3)
            .with_issue_date("20240615");
        let cov = b.area("M_COVR", &outer, &[("CATCOV", "1")]);
        let dep = b.area_with_holes(
            "DEPARE",
            &outer,
            &[&island],
            &[("DRVAL1", "20"), ("DRVAL2", "50")],
        );
        let land = b.area("LNDARE", &island, &[("OBJNAM", "Île"), ("NOBJNM", "Ἀ")]);
        let cable = b.line("CBLSUB", &[(1.0, 50.0), (1.15, 50.15), (1.2, 50.2)], &[]);
        let wreck = b.point("WRECKS", (1.03, 50.03), &[("VALSOU", "4.5")]);
        let chart = b.decode().unwrap();
        assert!(chart.problems.is_empty(), "{:?}", chart.problems);

        let info = &chart.cells[0];
        assert_eq!(info.name, "ZZ5TEST1");
        assert_eq!(
            (info.scale, info.intended_usage, info.edition, info.update),
            (12_000, 6, 3, 0)
        );
        assert_eq!(info.issue_date, "20240615");
        assert_eq!(info.coverage.len(), 1);

        let get = |rcid| chart.features.iter().find(|f| f.rcid == rcid).unwrap();
        assert_eq!(get(cov).objl, ObjectClass::M_COVR);
        assert_eq!(get(cov).attr_list(AttributeCode::CATCOV), [1]);
        let dep = get(dep);
        assert_eq!((dep.objl, dep.grup), (ObjectClass::DEPARE, 1));
        assert_eq!(dep.attr_f64(AttributeCode::DRVAL2), Some(50.0));
        let Geometry::Area(polys) = &dep.geometry else {
            panic!("{:?}", dep.geometry)
        };
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0].holes.len(), 1);
        // RFC 7946: the exterior anticlockwise, from wherever the decoder starts it.
        assert_eq!(polys[0].exterior.len(), 5);
        for p in ll(&outer) {
            assert!(polys[0].exterior.contains(&p), "{p:?}");
        }
        let land = get(land);
        assert_eq!(land.attribute(AttributeCode::OBJNAM).unwrap().raw, "Île");
        let nobjnm = land.attribute(AttributeCode::NOBJNM).unwrap();
        assert!(nobjnm.national);
        assert_eq!(nobjnm.raw, "Ἀ");
        assert_eq!(
            get(cable).geometry,
            Geometry::Line(vec![ll(&[(1.0, 50.0), (1.15, 50.15), (1.2, 50.2)])])
        );
        assert_eq!(
            get(wreck).geometry,
            Geometry::Point(LonLat::new(1.03, 50.03))
        );
        assert_eq!(get(wreck).grup, 2);
    }

    #[test]
    fn a_written_cell_opens_like_the_bytes_decode() {
        let mut b = CellBuilder::new("ZZ5TEST2");
        let square = [(1.0, 50.0), (1.1, 50.0), (1.1, 50.1), (1.0, 50.1)];
        b.area("M_COVR", &square, &[("CATCOV", "1")]);
        // Codes as digits: WRECKS (159) with ORIENT (117).
        let wreck = b.point("159", (1.05, 50.05), &[("117", "45")]);
        let dir = tempfile::tempdir().unwrap();
        let path = b.write_to(dir.path()).unwrap();
        let opened = crate::open(&path).unwrap();
        let decoded = b.decode().unwrap();
        assert_eq!(opened.features, decoded.features);
        let f = &opened.features[wreck as usize - 1];
        assert_eq!(f.objl, ObjectClass::WRECKS);
        assert_eq!(f.attr_f64(AttributeCode(117)), Some(45.0));
        assert!(opened.problems.iter().all(|p| p.severity < Severity::Error));
    }

    #[test]
    #[should_panic(expected = "not in the catalogue")]
    fn an_unknown_acronym_is_a_mistake_in_the_test() {
        CellBuilder::new("ZZ5TEST3").point("NOSUCH", (0.0, 0.0), &[]);
    }
}
