//! encroute: safe global route planning for unmanned surface vehicles on S-57 charts.
#![deny(missing_docs)]

pub use encroute_grid as grid;
pub use encroute_planner as planner;
pub use encroute_s57 as s57;
