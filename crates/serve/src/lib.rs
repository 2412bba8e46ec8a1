//! `plan serve`: plan routes on S-57 charts in a web browser, on the user's own machine and
//! offline.
//!
//! A local HTTP server (axum on tokio; loopback unless told otherwise) serves a page (built
//! into the binary, with a vendored Leaflet) showing the charts (the portfolio's cells in
//! force: no cancelled cell, one copy per cell name; [`state`]) as map tiles drawn by
//! encroute's own renderer, and an API under it ([`api`]) that plans on grids cached per
//! vessel profile and cell size ([`cache`]). Every answer is what the command line would
//! say: routes as `plan route --json` prints them, downloads byte for byte the files `plan
//! route` writes, errors in its sentences with its classes of exit code ([`error`]).
//!
//! The work behind requests runs on a bounded pool of blocking threads ([`jobs`]): requests
//! beyond wait, a request whose client went away never starts, and a grid larger than the
//! memory limit is refused with its estimate before anything is allocated.
//!
//! ```no_run
//! use encroute_serve::{serve, ServeConfig};
//!
//! let config = ServeConfig::new(vec!["tests/data/noaa/US4MD81M/US4MD81M.000".into()]);
//! serve(&config, "127.0.0.1:8080".parse().unwrap(), |addr, _| {
//!     println!("serving on http://{addr}/");
//! })?;
//! # Ok::<(), encroute_serve::ServeError>(())
//! ```
#![deny(missing_docs)]

pub mod api;
mod assets;
pub mod cache;
pub mod error;
pub mod guard;
pub mod jobs;
pub mod request;
mod server;
pub mod state;
pub mod tile_cache;

pub use api::router;
pub use guard::Allowed;
pub use server::{serve, ServeError};
pub use state::{LeftOut, ServeConfig, Served};
