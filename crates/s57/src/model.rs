//! The owned, decoded chart: cells, features with assembled WGS-84 geometry, and the problems met.
//!
//! This module is the contract between the decoder and everything downstream (the grid, the
//! facade, the Python bindings). Downstream code reads these types only; it never sees ISO 8211.

use std::path::PathBuf;

use crate::bbox::BBox;
use crate::codes::{AttributeCode, ObjectClass};
use crate::error::{Error, FieldTag, Place, RecordRef};

/// A WGS-84 position in decimal degrees, longitude first (GeoJSON order).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LonLat {
    /// Longitude east of Greenwich in degrees, −180..=180 (S-57 allows values beyond ±180 for
    /// cells that span the antimeridian; they are kept as decoded).
    pub lon: f64,
    /// Latitude north in degrees, −90..=90.
    pub lat: f64,
}

impl LonLat {
    /// A position from longitude and latitude in degrees.
    pub const fn new(lon: f64, lat: f64) -> Self {
        Self { lon, lat }
    }
}

/// A sounding: a position and a depth in metres (positive down, as S-57 stores it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sounding {
    /// Longitude in degrees.
    pub lon: f64,
    /// Latitude in degrees.
    pub lat: f64,
    /// Depth in metres below the sounding datum (VE3D / SOMF); negative values dry.
    pub depth: f64,
}

/// One polygon: an exterior ring and its holes. Rings are closed (first == last position).
/// Orientation follows RFC 7946: exterior counter-clockwise, holes clockwise.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Polygon {
    /// The outer boundary, counter-clockwise, closed.
    pub exterior: Vec<LonLat>,
    /// The holes, each clockwise and closed.
    pub holes: Vec<Vec<LonLat>>,
}

/// The geometry of one feature, assembled from the vector topology.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Geometry {
    /// No geometry (meta features without spatial reference, PRIM = 255, or assembly failed;
    /// in the latter case a [`Problem`] on the chart says why).
    #[default]
    None,
    /// A single point (isolated node).
    Point(LonLat),
    /// Soundings (SG3D): a multipoint with depths.
    Soundings(Vec<Sounding>),
    /// A line: one or more connected chains of positions (several when the edges do not chain).
    Line(Vec<Vec<LonLat>>),
    /// An area: one or more polygons (several when the feature has several exterior rings).
    Area(Vec<Polygon>),
}

impl Polygon {
    /// The box of every finite vertex, holes included; `None` when there is none.
    pub fn bbox(&self) -> Option<BBox> {
        BBox::of_points(std::iter::once(&self.exterior).chain(&self.holes).flatten())
    }
}

impl Geometry {
    /// The box of every finite vertex (of every ring of an area, holes included); `None` for
    /// no geometry or when no vertex is finite.
    ///
    /// ```
    /// use encroute_s57::{BBox, Geometry, LonLat};
    /// let line = Geometry::Line(vec![vec![LonLat::new(1.0, 2.0), LonLat::new(-1.0, 3.0)]]);
    /// assert_eq!(line.bbox(), Some(BBox::new(-1.0, 2.0, 1.0, 3.0)));
    /// assert_eq!(Geometry::None.bbox(), None);
    /// ```
    pub fn bbox(&self) -> Option<BBox> {
        match self {
            Geometry::None => None,
            Geometry::Point(p) => BBox::of_points([p]),
            Geometry::Soundings(s) => BBox::of_points(s.iter().map(|s| LonLat::new(s.lon, s.lat))),
            Geometry::Line(chains) => BBox::of_points(chains.iter().flatten()),
            Geometry::Area(polys) => BBox::union_all(polys.iter().filter_map(Polygon::bbox)),
        }
    }
}

/// The S-57 geometric primitive of a feature (FRID PRIM).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// PRIM = 1.
    Point,
    /// PRIM = 2.
    Line,
    /// PRIM = 3.
    Area,
    /// PRIM = 255: no geometry.
    None,
    /// Any other value, kept as decoded.
    Other(u8),
}

impl Primitive {
    /// The primitive for a FRID PRIM value.
    pub fn from_code(code: u8) -> Self {
        match code {
            1 => Self::Point,
            2 => Self::Line,
            3 => Self::Area,
            255 => Self::None,
            other => Self::Other(other),
        }
    }

    /// The FRID PRIM value.
    pub fn code(self) -> u8 {
        match self {
            Self::Point => 1,
            Self::Line => 2,
            Self::Area => 3,
            Self::None => 255,
            Self::Other(c) => c,
        }
    }
}

/// An attribute value, typed by the object catalogue.
#[derive(Debug, Clone, PartialEq)]
pub enum AttrValue {
    /// Enumerated (catalogue type E) value.
    Enum(u32),
    /// List of enumerated values (catalogue type L), e.g. `"3,1"` → `[3, 1]`.
    List(Vec<u32>),
    /// Integer (catalogue type I).
    Integer(i64),
    /// Float (catalogue type F).
    Float(f64),
    /// Text (catalogue types A and S, and national attributes), decoded to UTF-8.
    Text(String),
    /// The attribute is present with an empty value ("value unknown" in S-57).
    Unknown,
}

/// One attribute of a feature (ATTF or NATF). The text exactly as stored (decoded to UTF-8) is
/// kept beside the typed value, so nothing the chart said is lost.
#[derive(Debug, Clone, PartialEq)]
pub struct Attribute {
    /// The attribute code (ATTL).
    pub code: AttributeCode,
    /// The value typed by the catalogue. A value that does not parse as its catalogue type
    /// is kept as [`AttrValue::Text`] and reported as a problem.
    pub value: AttrValue,
    /// The value exactly as stored (ATVL), decoded to UTF-8.
    pub raw: String,
    /// True for national attributes (NATF), false for ATTF.
    pub national: bool,
}

/// A reference from a feature to another feature (FFPT): LNAM and the relationship indicator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FeatureRef {
    /// Producing agency of the referenced feature.
    pub agen: u16,
    /// Feature identification number.
    pub fidn: u32,
    /// Feature identification subdivision.
    pub fids: u16,
    /// Relationship indicator (RIND): 1 master, 2 slave, 3 peer.
    pub rind: u8,
}

/// One chart feature, with its updates applied and its geometry assembled.
#[derive(Debug, Clone, PartialEq)]
pub struct Feature {
    /// Index of the cell this feature came from, into [`Chart::cells`].
    pub cell: usize,
    /// Record identification number (FRID RCID).
    pub rcid: u32,
    /// Geometric primitive (FRID PRIM).
    pub prim: Primitive,
    /// Group (FRID GRUP): 1 skin of the earth, 2 other, 255 none.
    pub grup: u8,
    /// Object class (FRID OBJL).
    pub objl: ObjectClass,
    /// Record version (FRID RVER), after updates.
    pub rver: u16,
    /// Producing agency (FOID AGEN).
    pub agen: u16,
    /// Feature identification number (FOID FIDN).
    pub fidn: u32,
    /// Feature identification subdivision (FOID FIDS).
    pub fids: u16,
    /// Attributes (ATTF then NATF), in file order.
    pub attributes: Vec<Attribute>,
    /// Feature-to-feature references (FFPT).
    pub related: Vec<FeatureRef>,
    /// The assembled geometry in WGS-84.
    pub geometry: Geometry,
}

impl Feature {
    /// The long name LNAM as S-57 prints it: `%04X%08X%04X` of AGEN, FIDN, FIDS.
    pub fn lnam(&self) -> String {
        format!("{:04X}{:08X}{:04X}", self.agen, self.fidn, self.fids)
    }

    /// The attribute with the given code, if present.
    pub fn attribute(&self, code: AttributeCode) -> Option<&Attribute> {
        self.attributes.iter().find(|a| a.code == code)
    }

    /// The attribute's value as a float, if present and numeric (integer, float or enum).
    pub fn attr_f64(&self, code: AttributeCode) -> Option<f64> {
        match &self.attribute(code)?.value {
            AttrValue::Float(v) => Some(*v),
            AttrValue::Integer(v) => Some(*v as f64),
            AttrValue::Enum(v) => Some(f64::from(*v)),
            _ => None,
        }
    }

    /// The attribute's values as a list of enumeration codes (one element for an enum).
    pub fn attr_list(&self, code: AttributeCode) -> Vec<u32> {
        match self.attribute(code).map(|a| &a.value) {
            Some(AttrValue::List(v)) => v.clone(),
            Some(AttrValue::Enum(v)) => vec![*v],
            Some(AttrValue::Integer(v)) if *v >= 0 => vec![*v as u32],
            _ => Vec::new(),
        }
    }
}

/// What is known of one cell (one base file with its updates).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CellInfo {
    /// The cell name (DSID DSNM without extension, e.g. `US4MD81M`).
    pub name: String,
    /// The base file read.
    pub path: PathBuf,
    /// The update files applied, in order.
    pub updates: Vec<PathBuf>,
    /// Edition number (DSID EDTN).
    pub edition: u32,
    /// Number of the last update applied (DSID UPDN of the last update, 0 for the base).
    pub update: u32,
    /// Issue date of the base (DSID ISDT, `YYYYMMDD`).
    pub issue_date: String,
    /// Issue date of the last update applied (`YYYYMMDD`), empty when none.
    pub update_date: String,
    /// Intended usage (DSID INTU): 1 overview … 6 berthing.
    pub intended_usage: u8,
    /// Compilation scale denominator (DSPM CSCL).
    pub scale: u32,
    /// Coordinate multiplication factor (DSPM COMF).
    pub comf: u32,
    /// Sounding multiplication factor (DSPM SOMF).
    pub somf: u32,
    /// The bounding box of all decoded coordinates, or `None` when the cell has no
    /// coordinates.
    pub bbox: Option<BBox>,
    /// The cell's data coverage: the polygons of its M_COVR features with CATCOV = 1.
    pub coverage: Vec<Polygon>,
}

/// The cancellation of a cell (S-57 Edition 3.1, Appendix B.1, ENC Product Specification):
/// an update file whose DSID EDTN is 0. The producer has withdrawn the cell (often because
/// its area is now charted by new cells of another scheme) and an ECDIS deletes it; no update
/// after it is applied.
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Cancellation {
    /// The update file that cancels the cell (e.g. `US4NY24M.001`).
    pub file: PathBuf,
    /// Its update number (DSID UPDN): the next in the cell's chain.
    pub update: u32,
    /// Its issue date (DSID ISDT, `YYYYMMDD`), empty when the file gives none.
    pub issue_date: String,
}

/// How serious a [`Problem`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Severity {
    /// Unusual but decoded as the standard intends (e.g. an unknown attribute code).
    Warning,
    /// Something was wrong and part of the data could not be used as given (e.g. a ring that
    /// does not close, an update that deletes a missing record).
    Error,
}

/// A problem met while decoding: where, and what was wrong. The rest of the chart still loads.
///
/// ```
/// use encroute_s57::{FieldTag, Problem, RecordRef};
/// let p = Problem::error("US4MD81M.000", "the ring does not close")
///     .at(RecordRef::Feature { rcid: 42 })
///     .in_field(FieldTag(*b"FSPT"));
/// assert_eq!(p.to_string(), "US4MD81M.000, feature RCID 42, field FSPT: the ring does not close");
/// assert_eq!((p.record_name(), p.field_name()), ("feature RCID 42".into(), "FSPT".into()));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Problem {
    /// How serious it is.
    pub severity: Severity,
    /// The file it was met in.
    pub file: PathBuf,
    /// The record, or `None` when the problem is not tied to one.
    pub record: Option<RecordRef>,
    /// The field, or `None`.
    pub field: Option<FieldTag>,
    /// One sentence saying what was wrong.
    pub message: String,
}

impl Problem {
    /// A problem met in `file` and tied to no record or field yet ([`Problem::at`] and
    /// [`Problem::in_field`] add them); `message` is one sentence saying what was wrong.
    pub fn new(severity: Severity, file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Problem {
            severity,
            file: file.into(),
            record: None,
            field: None,
            message: message.into(),
        }
    }

    /// Whether this is an error met in an update file (`.001` to `.999`): an update, or some
    /// of its records, that could not be applied, so the cell decoded is not the cell as its
    /// producer issued it.
    ///
    /// ```
    /// use encroute_s57::Problem;
    /// assert!(Problem::error("US4MD81M.002", "update 1 is missing").is_in_an_update());
    /// assert!(!Problem::warning("US4MD81M.002", "a record repeats").is_in_an_update());
    /// assert!(!Problem::error("US4MD81M.000", "the ring does not close").is_in_an_update());
    /// ```
    pub fn is_in_an_update(&self) -> bool {
        let update = self
            .file
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.len() == 3 && e != "000" && e.bytes().all(|b| b.is_ascii_digit()));
        self.severity == Severity::Error && update
    }

    /// A [`Severity::Error`] problem; see [`Problem::new`].
    pub fn error(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, file, message)
    }

    /// A [`Severity::Warning`] problem; see [`Problem::new`].
    pub fn warning(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, file, message)
    }

    /// The [`Severity::Error`] problem of an error that stopped `file` (or a record of it)
    /// from loading: the record and field of a format error, and the message
    /// `{what}: {error}`.
    pub fn of_error(file: impl Into<PathBuf>, error: &Error, what: &str) -> Self {
        let (record, field) = error.place();
        Problem {
            record,
            field,
            ..Self::error(file, format!("{what}: {error}"))
        }
    }

    /// The problem tied to `record`.
    #[must_use]
    pub fn at(self, record: RecordRef) -> Self {
        Problem {
            record: Some(record),
            ..self
        }
    }

    /// The problem tied to field `tag`.
    #[must_use]
    pub fn in_field(self, tag: FieldTag) -> Self {
        Problem {
            field: Some(tag),
            ..self
        }
    }

    /// The record as the messages name it (e.g. `feature RCID 42`), empty when there is none.
    pub fn record_name(&self) -> String {
        self.record.map(|r| r.to_string()).unwrap_or_default()
    }

    /// The field tag as text (e.g. `FSPT`), empty when there is none.
    pub fn field_name(&self) -> String {
        self.field.map(|t| t.to_string()).unwrap_or_default()
    }
}

impl std::fmt::Display for Problem {
    /// `file, record, field TAG: message`, as a format [`Error`] names its place.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}{}: {}",
            self.file.display(),
            Place(self.record, self.field),
            self.message
        )
    }
}

/// A decoded chart: one or more cells, their features, and the problems met.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// The cells, in the order they were opened.
    pub cells: Vec<CellInfo>,
    /// Every feature of every cell; [`Feature::cell`] indexes [`Chart::cells`].
    pub features: Vec<Feature>,
    /// Problems met while decoding, in the order met.
    pub problems: Vec<Problem>,
}

impl Chart {
    /// The features of one object class.
    pub fn features_of(&self, class: ObjectClass) -> impl Iterator<Item = &Feature> + '_ {
        self.features.iter().filter(move |f| f.objl == class)
    }

    /// Adds the cells, features and problems of `other` after this chart's own, re-indexing
    /// each added [`Feature::cell`] so it still names its cell in [`Chart::cells`]. This is
    /// how several cells, each decoded on its own, become one chart.
    ///
    /// ```
    /// let noaa = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa");
    /// let mut chart = encroute_s57::open(format!("{noaa}/US5AK5SI/US5AK5SI.000"))?;
    /// chart.append(encroute_s57::open(format!("{noaa}/US5AK5SJ/US5AK5SJ.000"))?);
    /// assert_eq!(chart.cells.len(), 2);
    /// assert!(chart.features.iter().any(|f| f.cell == 1));
    /// # Ok::<(), encroute_s57::Error>(())
    /// ```
    pub fn append(&mut self, other: Chart) {
        let Chart {
            cells,
            mut features,
            problems,
        } = other;
        let offset = self.cells.len();
        if offset != 0 {
            for f in &mut features {
                f.cell += offset;
            }
        }
        self.cells.extend(cells);
        if self.features.is_empty() {
            self.features = features;
        } else {
            self.features.extend(features);
        }
        if self.problems.is_empty() {
            self.problems = problems;
        } else {
            self.problems.extend(problems);
        }
    }

    /// The bounding box of all cells.
    pub fn bbox(&self) -> Option<BBox> {
        BBox::union_all(self.cells.iter().filter_map(|c| c.bbox))
    }
}
