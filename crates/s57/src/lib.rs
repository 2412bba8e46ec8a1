//! encroute-s57: a decoder for S-57 electronic navigational charts.
//!
//! (The decoder is being written: this crate currently holds the owned chart model and the
//! object catalogue that the rest of the workspace builds on.)
#![deny(missing_docs)]

pub mod catalogue;
pub mod codes;
mod decode;
pub mod error;
pub mod geometry;
pub mod iso8211;
pub mod model;
mod open;
pub mod records;
pub mod text;
mod update;

pub use codes::{AttributeCode, ObjectClass};
pub use error::{Error, FieldTag, FormatErrorKind};
pub use model::{
    AttrValue, Attribute, CellInfo, Chart, Feature, FeatureRef, Geometry, LonLat, Polygon,
    Primitive, Problem, Severity, Sounding,
};
pub use open::{
    decode_cell, decode_cell_into, decode_records, find_updates, open, open_files, open_files_into,
    open_with, DecodedCell, OpenOptions,
};
pub use update::DELETE_MARKER;
