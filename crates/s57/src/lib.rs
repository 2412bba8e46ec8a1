//! encroute-s57: a decoder for S-57 electronic navigational charts.
//!
//! (The decoder is being written: this crate currently holds the owned chart model and the
//! object catalogue that the rest of the workspace builds on.)
#![deny(missing_docs)]

pub mod catalogue;
pub mod codes;
pub mod error;
pub mod geometry;
pub mod iso8211;
pub mod model;
pub mod records;

pub use codes::{AttributeCode, ObjectClass};
pub use error::{Error, FieldTag, FormatErrorKind};
pub use model::{
    AttrValue, Attribute, CellInfo, Chart, Feature, FeatureRef, Geometry, LonLat, Polygon,
    Primitive, Problem, Severity, Sounding,
};
