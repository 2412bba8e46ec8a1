//! encroute-grid: the navigability grid of one vessel on S-57 charts.
//!
//! [`build`] turns a decoded [`Chart`](encroute_s57::Chart) and a [`VesselProfile`] into a
//! [`NavGrid`]: a cell is blocked exactly when its closed square touches a danger for that
//! vessel (the table in [`dangers`]), touches water outside the charts' coverage, or lies within
//! the vessel's hazard clearance of such a cell; every other cell carries the paper's safety
//! weight (eq. 1 of Wang et al.), from the number of blocked cells among its 8 neighbours.
//! Where chart cells overlap, the largest-scale cell whose coverage holds a point decides it,
//! and a point inside any cell's coverage is never "outside coverage" (see [`build`]).
//!
//! [`build_charts`] does the same on several charts at once without merging them (one decoded
//! cell each, as a portfolio hands them over), and gives the grid [`build`] gives on the same
//! cells opened together. [`build_optimistic`] builds the grid of a coarse search level that
//! never loses a passage a finer level has: a cell is blocked there only when no point of its
//! closed square can be navigable.
//!
//! [`build_classified`] and [`build_optimistic_classified`] build the same grids from a
//! [`DangerSet`] per chart, classified once ([`DangerSet::of_chart`]) and kept by the caller
//! for many builds (the windows of a voyage); every build looks only at the dangers whose
//! longitude/latitude box may meet its grid.
//!
//! Why a cell is blocked is a value, not text: every blocked cell names a [`BlockCause`] — a
//! danger feature (class, RCID, cell and the [`DangerCause`] of its table row: land, a depth
//! below the safety depth, an unknown depth, a low clearance, a refused RESTRN…), the charts'
//! edge, or the hazard clearance around one of them — whose `Display` is the sentence a
//! mariner reads. The errors the caller causes carry typed kinds as well ([`ShapeKind`],
//! [`TooLargeKind`], [`InputKind`]).
//!
//! ```
//! use encroute_grid::{build, GridSpec, VesselProfile};
//! use encroute_s57::{CellInfo, Chart, Feature, Geometry, LonLat, ObjectClass, Polygon, Primitive};
//!
//! fn square(w: f64, s: f64, e: f64, n: f64) -> Polygon {
//!     let ring = [(w, s), (e, s), (e, n), (w, n), (w, s)];
//!     Polygon { exterior: ring.iter().map(|&(x, y)| LonLat::new(x, y)).collect(), holes: vec![] }
//! }
//! // One chart cell of 0.1° × 0.1° with an island in the middle.
//! let cell = CellInfo {
//!     name: "XX5DEMO1".into(), path: "XX5DEMO1.000".into(), updates: vec![], edition: 1,
//!     update: 0, issue_date: String::new(), update_date: String::new(), intended_usage: 5,
//!     scale: 20_000, comf: 10_000_000, somf: 10, bbox: Some(encroute_s57::BBox::new(-76.4, 38.6, -76.3, 38.7)),
//!     coverage: vec![square(-76.4, 38.6, -76.3, 38.7)],
//! };
//! let island = Feature {
//!     cell: 0, rcid: 7, prim: Primitive::Area, grup: 1, objl: ObjectClass::LNDARE, rver: 1,
//!     agen: 550, fidn: 7, fids: 1, attributes: vec![], related: vec![],
//!     geometry: Geometry::Area(vec![square(-76.36, 38.64, -76.34, 38.66)]),
//! };
//! let chart = Chart { cells: vec![cell], features: vec![island], problems: vec![] };
//!
//! let vessel = VesselProfile::new(2.0).with_ukc(0.5).with_clearance(100.0);
//! let grid = build(&chart, &vessel, &GridSpec::metres(50.0))?;
//! assert!(grid.width() > 150 && grid.height() > 200);
//! let island_cell = grid.cell_of(LonLat::new(-76.35, 38.65)).unwrap();
//! let i = grid.index(island_cell).unwrap();
//! assert!(grid.is_blocked(i));
//! assert_eq!(grid.reason(i).unwrap().to_string(), "land (LNDARE, RCID 7 in XX5DEMO1)");
//! // 2 km west of the island: open water, weight 1.
//! let open = grid.index(grid.cell_of(LonLat::new(-76.38, 38.65)).unwrap()).unwrap();
//! assert_eq!(grid.weight(open), 1.0);
//! println!("{} × {} cells, {:.1} % blocked", grid.width(), grid.height(),
//!          100.0 * grid.blocked_count() as f64 / grid.len() as f64);
//! # Ok::<(), encroute_grid::GridError>(())
//! ```
//!
//! [`areas`] is the table of areas for which special conditions exist, beside the danger
//! table: traffic separation schemes, restricted and military practice areas, caution, cable
//! and pipeline areas, anchorages, marine farms, … — for each S-57 class what it means to a
//! mariner. [`special_areas`] lists and describes them on a chart (class, RESTRN values with
//! their names, categories, ORIENT, INFORM/TXTDSC, names), and [`lane_heading`] classifies a
//! course against a traffic lane's direction (along, across, against: COLREG Rule 10).
//!
//! [`zones`]: the operator's keep-out and keep-in zones ([`VesselProfile::with_keep_out`],
//! [`VesselProfile::with_keep_in`]), which block cells with their own reasons
//! ([`BlockCause::KeepOut`], [`BlockCause::OutsideKeepIn`]) in every build.
//!
//! [`wheel_over`]: the arc of a turn at a waypoint for a vessel's
//! [`turn_radius`](VesselProfile::turn_radius), the one geometry the planner and the route
//! check both keep in free water.
//!
//! Exports: [`NavGrid::blocked_mask`], [`NavGrid::weights`], [`NavGrid::neighbour_counts`] and
//! [`NavGrid::geo_transform`] give what a PNG or NumPy writer needs.
#![deny(missing_docs)]

pub mod areas;
mod build;
pub mod cause;
mod clearance;
pub mod comfort;
pub mod costs;
mod coverage;
pub mod danger_set;
pub mod dangers;
pub mod error;
mod lanes;
pub mod navgrid;
pub mod policy;
pub mod projection;
mod raster;
pub mod region;
pub mod vessel;
pub mod wheel_over;
pub mod zoc;
pub mod zones;

pub use areas::{
    lane_heading, special_area, special_areas, AreaKind, AreaRule, LaneHeading, Restriction,
    SpecialArea, AREA_TABLE,
};
pub use build::{
    build, build_charts, build_classified, build_optimistic, build_optimistic_classified,
    scale_groups, ScaleGroups,
};
pub use cause::{BlockCause, DangerCause};
pub use costs::{lane_factor, RuleCosts};
pub use danger_set::{ClassifiedDanger, DangerSet};
pub use dangers::{
    dangers, dangers_of, vertical_clearance, ChartDanger, Danger, DangerRule, DangerShape,
    DANGER_TABLE,
};
pub use error::{GridArray, GridError, InputKind, ShapeKind, TooLargeKind, VesselLength};
pub use navgrid::{safety_weight, Cell, Frame, NavGrid};
pub use policy::{AreaAction, AreaPolicy, AreaSelector, PolicyError, AREA_POLICY, RESTRN_POLICY};
pub use projection::LocalProjection;
pub use region::{CellSize, GridSpec, Region};
pub use vessel::VesselProfile;
pub use zones::{RingProblem, Zone, ZoneKind, ZoneProblem, Zones};
