//! encroute-planner: safe route search on a navigability grid.
//!
//! The paper's section 3 done so that a USV can follow the result: Dijkstra, A*, the paper's
//! improved A* (safety weights, eq. 1, and pilot quantity, eqs. 2–5) and Lazy Theta* (any-angle,
//! integrated segment costs) on an 8-connected [`NavGrid`](encroute_grid::NavGrid) whose
//! diagonal moves never cut the corner of a blocked cell; the paper's line-of-sight smoothing
//! made safe (it never adds a potential hazard); and the metrics of the paper's Table 1.
//! With a vessel's turn radius on the grid ([`NavGrid::turn_radius`](encroute_grid::NavGrid::turn_radius)),
//! every waypoint of a smoothed route gets a wheel-over arc kept in free water
//! ([`turns`]; [`Route::turns`]).
//!
//! An endpoint on a blocked cell is refused with [`PlanError::Blocked`], which carries the
//! cell's typed [`BlockCause`](encroute_grid::BlockCause) (the danger feature and the rule it
//! broke, the charts' edge, or the hazard clearance around either); a bad option is
//! [`PlanError::InvalidOption`] with an [`OptionKind`] naming the option and its value.
//!
//! ```
//! use encroute_grid::{Frame, NavGrid};
//! use encroute_planner::{plan, Algorithm, PlanOptions};
//! use encroute_s57::LonLat;
//!
//! // A 40 × 30 grid of 0.005° cells with an island in the middle.
//! let (w, h) = (40u32, 30u32);
//! let mask: Vec<bool> = (0..w * h)
//!     .map(|i| {
//!         let (r, c) = (i / w, i % w);
//!         (10..20).contains(&r) && (15..25).contains(&c)
//!     })
//!     .collect();
//! let frame = Frame::Degrees { west: -76.5, north: 39.0, dlon: 0.005, dlat: 0.005 };
//! let grid = NavGrid::from_mask(frame, w, h, &mask)?;
//!
//! let start = LonLat::new(-76.49, 38.93);
//! let goal = LonLat::new(-76.31, 38.92);
//! let route = plan(&grid, start, goal, &PlanOptions::new(Algorithm::ImprovedAStar))?;
//! assert!(route.waypoints.len() >= 2);
//! assert_eq!(route.metrics.potential_hazards, 0);
//! println!("{:.2} NM, {} waypoints", route.metrics.distance_nm, route.waypoints.len());
//!
//! // The same cost as a weighted Dijkstra, with fewer cells expanded.
//! let exact = plan(&grid, start, goal, &PlanOptions { weights: true, ..PlanOptions::new(Algorithm::Dijkstra) })?;
//! assert!((exact.cost - route.cost).abs() <= 1e-9 * exact.cost);
//! assert!(route.metrics.nodes_traversed <= exact.metrics.nodes_traversed);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod astar;
pub mod dijkstra;
pub mod error;
pub mod explain;
pub mod fast;
pub mod field;
pub mod improved_astar;
pub mod landmarks;
pub mod metrics;
pub mod plan;
pub mod pool;
pub mod search;
pub mod smooth;
mod supercover;
pub mod theta_star;
pub mod turns;

pub use astar::astar;
pub use dijkstra::dijkstra;
pub use encroute_s57::LonLat;
pub use error::{Compass, Endpoint, NearestFree, OptionKind, PlanError, Position};
pub use explain::{explain, explain_without, Checked, Explanation, Fix, Opening, Stretch};
pub use fast::{fast, fast_with_landmarks};
pub use field::Field;
pub use improved_astar::{improved_astar, improved_heuristic, pilot_quantity};
pub use landmarks::Landmarks;
pub use metrics::{measure, Metrics, METRES_PER_NM};
pub use plan::{check_ends, nearest_free, plan, Algorithm, PlanOptions, Planner, Route, Snap};
pub use pool::SpacePool;
pub use search::{grid_path_cost, GridPath, SearchSpace, MAX_CELLS};
pub use smooth::{smooth, COST_TOLERANCE, SHORTCUT_SLACK};
pub use theta_star::{line_of_sight, segment_cost, theta_star};
pub use turns::{Reduced, ReducedWhy, Turns};
