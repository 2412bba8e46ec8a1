//! encroute-grid.
#![deny(missing_docs)]
