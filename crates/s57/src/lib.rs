//! encroute-s57: a decoder for S-57 electronic navigational charts (ENC).
//!
//! Open a base cell; the update files beside it (`.001`, `.002`, …) are applied in order, and
//! every feature comes out with typed attributes and WGS-84 geometry:
//!
//! ```
//! use encroute_s57::{AttributeCode, ObjectClass, Severity};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa/US5AK5QG/US5AK5QG.000");
//! let chart = encroute_s57::open(path)?;
//! assert_eq!(chart.cells[0].name, "US5AK5QG");
//! assert_eq!(chart.cells[0].scale, 12_000);
//! let shallowest = chart
//!     .features_of(ObjectClass::DEPARE)
//!     .filter_map(|f| f.attr_f64(AttributeCode::DRVAL1))
//!     .fold(f64::INFINITY, f64::min);
//! assert!(shallowest < 0.0); // drying areas
//! assert!(chart.problems.iter().all(|p| p.severity < Severity::Error));
//! # Ok::<(), encroute_s57::Error>(())
//! ```
//!
//! Layers, each usable alone: [`iso8211`] reads ISO 8211 records zero-copy; the S-57 layer
//! turns them into [`records::CellRecords`] and applies updates (problems become
//! [`Problem`]s naming file, record and field, never silent merges); [`geometry`] assembles
//! the topology; [`open`] and [`decode_cell`] return the owned [`Chart`]. Bytes that are not
//! valid ISO 8211 give an [`Error`], never a panic.
//!
//! Several cells, exchange sets and directories: [`open`] takes one base cell; the general
//! way in is [`open_any`], which opens any mix of `.000` cells, `CATALOG.031` catalogues and
//! directories (searched for catalogues, else for cells) into one [`Chart`], each
//! [`Feature::cell`] indexing [`Chart::cells`]:
//!
//! ```
//! let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data");
//! let options = encroute_s57::OpenOptions::default();
//! // An exchange set: its catalogue lists AA500006.000 with the updates .001 and .002.
//! let chart = encroute_s57::open_any(&[format!("{data}/iho-s58/AA500006/ENC_ROOT")], &options)?;
//! assert_eq!(chart.cells[0].update, 2);
//! // A directory without a catalogue: every cell in it, each with the updates beside it.
//! let chart = encroute_s57::open_any(&[format!("{data}/noaa")], &options)?;
//! assert_eq!(chart.cells.len(), 4);
//! # Ok::<(), encroute_s57::Error>(())
//! ```
//!
//! [`ExchangeSet`] reads a catalogue on its own. Missing files, CRC mismatches and file names
//! that would leave the exchange set's root are reported as problems naming the CATD record.
#![deny(missing_docs)]

mod bbox;
pub mod catalogue;
pub mod codes;
mod decode;
pub mod error;
pub mod exchange;
pub mod geometry;
pub mod iso8211;
pub mod model;
mod open;
pub mod records;
pub mod text;
mod update;

pub use bbox::BBox;
pub use codes::{AttributeCode, ObjectClass};
pub use error::{Error, FieldTag, FormatErrorKind};
pub use exchange::{open_any, CatalogEntry, CellFiles, ExchangeSet, Implementation};
pub use model::{
    AttrValue, Attribute, CellInfo, Chart, Feature, FeatureRef, Geometry, LonLat, Polygon,
    Primitive, Problem, Severity, Sounding,
};
pub use open::{
    decode_cell, decode_cell_into, decode_records, find_updates, open, open_files, open_files_into,
    open_with, DecodedCell, OpenOptions,
};
pub use update::DELETE_MARKER;
