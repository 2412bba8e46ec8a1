//! encroute-portfolio: a whole ENC portfolio — an `ENC_ROOT` of hundreds of cells of every
//! usage band — indexed once, and only the cells a route needs decoded.
//!
//! It sits between the decoder and the grid (`s57 → portfolio → grid → planner`): it knows
//! cells, scales, coverage and editions, never vessels. [`Portfolio::open`] discovers every
//! cell (catalogues, directories, symbolic links), reads each one's DSID/DSPM and M_COVR
//! coverage without decoding its features ([`encroute_s57::summarise`]) and keeps the index in
//! a cache on disk ([`CacheLocation`]) that notices changed or new files, so a second run
//! starts at once. [`Portfolio::select`] picks the cells a region needs,
//! [`Portfolio::governing`] the cell whose data decides a position (largest scale whose CATCOV
//! 1 coverage holds it), and [`Portfolio::charts`] decodes cells in parallel and keeps them
//! for the next route.
//!
//! Cancelled cells are left out: a cell that its producer cancelled (an update whose DSID
//! EDTN is 0, S-57 Appendix B.1; an ECDIS deletes it, as when NOAA re-schemes its cells) is
//! not in [`Portfolio::cells`], so it is never selected, governing or decoded; it is listed in
//! [`Portfolio::cancelled`] with the update that cancelled it, counted in
//! [`IndexStats::cancelled`], and warned of in [`Portfolio::problems`].
//!
//! One cell per name: a portfolio holding the same cell twice (two folders, an old download
//! beside a new one) keeps only the newest copy in force — the higher edition, then update,
//! then issue date; of identical copies the first found. The others are listed in
//! [`Portfolio::superseded`], each with a warning naming both copies. [`Portfolio::cells`] is
//! the one list of cells in force that every front end uses: routes, `plan info`, and
//! [`Portfolio::chart`] for those that draw or grid the whole portfolio at once (`plan serve`).
//!
//! ```
//! use encroute_portfolio::{CacheLocation, Portfolio, PortfolioOptions};
//!
//! let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa-great-lakes/ENC_ROOT");
//! let portfolio = Portfolio::open(&[root], &PortfolioOptions { cache: CacheLocation::Off, ..Default::default() })?;
//! let bands: Vec<u8> = portfolio.cells().iter().map(|c| c.info.intended_usage).collect();
//! assert!(bands.contains(&4) && bands.contains(&5) && bands.contains(&6));
//! # Ok::<(), encroute_portfolio::Error>(())
//! ```
#![deny(missing_docs)]

mod cache;
mod coverage;
mod error;
mod in_force;
mod index;
mod open;
mod portfolio;
mod resolution;

pub use cache::{CacheLocation, Stamp};
pub use coverage::polygon_contains;
pub use error::Error;
pub use in_force::{SupersededCell, Version};
pub use open::{open_in_force, InForce};
pub use portfolio::{CancelledCell, IndexStats, IndexedCell, Portfolio, PortfolioOptions};
pub use resolution::{cell_size_for_scale, DETAIL_M_PER_SCALE, MAX_CELL_M, MIN_CELL_M};
