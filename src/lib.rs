//! encroute: safe global route planning for unmanned surface vehicles on S-57 charts.
//!
//! The facade over the workspace: the decoder ([`s57`]), the navigability grid ([`grid`]) and
//! the planner ([`planner`]), plus the writers the `plan` command line uses: chart features
//! as GeoJSON ([`features_geojson`]), grids as NumPy arrays ([`npy`], [`grid_export`]) and as
//! PNG ([`grid_png`]), positions as mariners write them ([`coords`]), and output files that are
//! never left half-written ([`output`]).
#![deny(missing_docs)]

pub use encroute_grid as grid;
pub use encroute_planner as planner;
pub use encroute_s57 as s57;

pub mod coords;
pub mod export;
pub mod features_geojson;
pub mod grid_export;
pub mod grid_png;
pub mod npy;
pub mod output;
