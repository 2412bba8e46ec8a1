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
//! A cell can be cancelled: an update file whose DSID EDTN is 0 withdraws it (S-57 Edition
//! 3.1, Appendix B.1, ENC Product Specification), as when a producer re-schemes its cells, and
//! an ECDIS deletes it. The decoder still gives the cell's data as the updates before it left
//! it, with a [`Severity::Warning`] on the cancelling file's DSID EDTN; no later update is
//! applied. [`summarise`] says so typed, in [`CellSummary::cancelled`], so that a portfolio
//! index leaves the cell out.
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
//! Discover, then load: [`discover`] lists the cells of the same mix of paths as
//! [`CellSource`]s without reading any cell file (catalogues read, symbolic links followed);
//! [`load`] decodes one source into a one-cell [`Chart`], [`par_load`] many in parallel, and
//! [`summarise`] reads a cell's [`CellInfo`] (edition, update, scale, bounding box, coverage)
//! and its no-data areas without decoding its features, for the index of a chart portfolio.
//! [`open_any`] is [`discover`], [`par_load`] and [`Chart::append`], in discovery order:
//!
//! ```
//! use encroute_s57::{discover, par_load, summarise, Chart, OpenOptions};
//!
//! let noaa = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa");
//! let options = OpenOptions::default();
//! let found = discover(&[noaa], &options)?;
//! assert_eq!(found.cells().len(), 4);
//! // Index every cell cheaply: name, scale and coverage, no features decoded.
//! let summaries = found
//!     .cells()
//!     .iter()
//!     .map(|source| summarise(source, &options))
//!     .collect::<Result<Vec<_>, _>>()?;
//! let harbour = summaries.iter().position(|s| s.info.scale == 12_000).unwrap();
//! assert_eq!(summaries[harbour].info.name, "US5AK5QG");
//! // Decode only the cells a route needs.
//! let mut chart = Chart::default();
//! for one in par_load(&found.cells()[harbour..=harbour], &options) {
//!     chart.append(one?);
//! }
//! assert_eq!(chart.cells, [summaries[harbour].info.clone()]);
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
pub mod discover;
pub mod error;
pub mod exchange;
pub mod files;
pub mod geometry;
pub mod iso8211;
pub mod model;
mod open;
pub mod records;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
pub mod text;
mod update;

pub use bbox::BBox;
pub use codes::{AttributeCode, ObjectClass};
pub use discover::{
    discover, is_cancelled, load, par_load, summarise, CellSource, CellSummary, Discovery, Listing,
};
pub use error::{Error, FieldTag, FormatErrorKind, RecordRef};
pub use exchange::{open_any, CatalogEntry, CellFiles, ExchangeSet, Implementation};
pub use model::{
    AttrValue, Attribute, Cancellation, CellInfo, Chart, Feature, FeatureRef, Geometry, LonLat,
    Polygon, Primitive, Problem, Severity, Sounding,
};
pub use open::{
    decode_cell, decode_cell_into, decode_records, find_updates, open, open_files, open_files_into,
    open_with, DecodedCell, OpenOptions,
};
pub use update::DELETE_MARKER;
