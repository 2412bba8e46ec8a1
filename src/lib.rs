//! encroute: safe global route planning for unmanned surface vehicles on S-57 charts.
//!
//! The facade over the workspace: the decoder ([`s57`]), the navigability grid ([`grid`]) and
//! the planner ([`planner`]), plus every writer in [`export`]: routes as GeoJSON, GPX, RTZ,
//! MCAP and PNG, routes and grids as rosbag2 bags of standard ROS 2 messages
//! ([`export::ros2`]), chart features as GeoJSON ([`export::features_geojson`]), grids as NumPy
//! arrays ([`export::npy`], [`export::grid_npy`]) and as PNG ([`export::grid_png`]); positions
//! as mariners write them ([`coords`]), and output files that are never left half-written
//! ([`output`]). Routes from elsewhere (GeoJSON, GPX, RTZ) are read into the route check's
//! [`encroute_check::Route`] by [`import`].
//!
//! # From charts to a route
//!
//! [`Encroute::builder`] decodes the charts once and builds the vessel's grid once, into an
//! [`Environment`]; plan as many routes on it as needed ([`facade`] has the details):
//!
//! ```
//! use encroute::grid::{CellSize, VesselProfile};
//! use encroute::planner::PlanOptions;
//! use encroute::s57::LonLat;
//! use encroute::Encroute;
//!
//! let bay = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/noaa/US4MD81M/US4MD81M.000");
//! let env = Encroute::builder()
//!     .chart(bay) // with its updates .001 to .003
//!     .vessel(VesselProfile::new(2.5).with_ukc(0.5))
//!     .cell(CellSize::Degrees(0.005)) // the paper's cells
//!     .build()?;
//!
//! // From off the Bay Bridge to the southern edge of the chart, with the paper's improved A*.
//! let from = LonLat::new(-76.370, 38.990);
//! let to = LonLat::new(-76.349, 38.410);
//! let route = env.plan(from, to, &PlanOptions::default())?;
//! assert_eq!(env.blocked_leg(&route), None); // every leg stays in free cells
//! assert!((34.8..37.0).contains(&route.metrics.distance_nm));
//! println!("{:.1} NM in {} waypoints", route.metrics.distance_nm, route.waypoints.len());
//!
//! // The paper's Table 1: every algorithm (five), without and with smoothing.
//! let table = env.compare(from, to)?;
//! assert_eq!(table.rows.len(), 10);
//! print!("{table}");
//! # Ok::<(), encroute::Error>(())
//! ```
//!
//! # A whole portfolio
//!
//! [`Encroute::portfolio`] indexes a directory of cells (an `ENC_ROOT`, catalogues, folders
//! of cells of several regions) and plans between any two positions in it, decoding only the
//! cells the route needs and following each chart's resolution ([`voyage`] has the method):
//!
//! ```
//! use encroute::grid::VesselProfile;
//! use encroute::planner::PlanOptions;
//! use encroute::portfolio::{CacheLocation, PortfolioOptions};
//! use encroute::s57::LonLat;
//! use encroute::Encroute;
//!
//! // Maryland and Alaska cells side by side: the route picks the two Kachemak Bay cells.
//! let noaa = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/noaa");
//! let options = PortfolioOptions { cache: CacheLocation::Off, ..Default::default() };
//! let env = Encroute::portfolio([noaa]).options(options).vessel(VesselProfile::new(2.0)).build()?;
//! let route = env.plan(LonLat::new(-151.420, 59.585), LonLat::new(-151.255, 59.610),
//!                      &PlanOptions::default())?;
//! assert_eq!(route.blocked_window(), None);
//! assert!(route.cells_used <= 3);
//! // Harbour cells of 1:20,000 or so: planned on cells of 0.5 mm at that scale.
//! println!("{:.2} NM on {:?} m cells", route.metrics.distance_nm,
//!          route.legs.iter().map(|l| l.cell_m).collect::<Vec<_>>());
//! # Ok::<(), encroute::Error>(())
//! ```
#![deny(missing_docs)]

pub use encroute_check as check;
pub use encroute_grid as grid;
pub use encroute_planner as planner;
pub use encroute_portfolio as portfolio;
pub use encroute_s57 as s57;

pub use chart_error::describe_chart_error;
pub use facade::{Comparison, Encroute, Environment, EnvironmentBuilder, Error, Timings};
pub use voyage::{PortfolioEnvironment, PortfolioRoute};

pub mod advice;
pub mod batch;
pub mod chart_error;
pub mod check_report;
pub mod comparison;
pub mod coords;
pub mod export;
pub mod facade;
pub mod fault;
pub mod grid_info;
pub mod import;
pub mod inputs;
pub mod no_route;
pub mod numbers;
pub mod output;
pub mod report;
pub mod temporaries;
pub mod voyage;
