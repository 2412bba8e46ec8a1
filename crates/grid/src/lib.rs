//! encroute-grid: the navigability grid of one vessel on S-57 charts.
#![deny(missing_docs)]

pub mod error;
pub mod navgrid;
pub mod projection;

pub use error::GridError;
pub use navgrid::{safety_weight, BlockReason, Cell, Frame, NavGrid};
pub use projection::LocalProjection;
