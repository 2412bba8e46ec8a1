//! The route check: a route, from wherever it came, against the charts' **vector** geometry, as
//! an ECDIS checks it before it is sailed (IEC 61174).
//!
//! It sits beside the grid's danger table in the data flow (`s57 → grid → planner →
//! encroute`): it reads the decoded charts and classifies their features with the same
//! [`encroute_grid::dangers`](mod@encroute_grid::dangers) table the grid rasterises, but
//! measures on the features' geometry in geodesic metres instead of on grid cells.
//!
//! A [`Route`] is a list of [`Waypoint`]s; each waypoint after the first says how the leg
//! arriving at it is sailed ([`LegGeometry`]) and how far the vessel may leave it on either
//! side (its cross-track distances), and each may give the radius the vessel turns on there,
//! as RTZ does. Where a waypoint has a turn radius (its own, or the vessel's
//! [`turn_radius`](encroute_grid::VesselProfile::turn_radius)), the legs are checked as they
//! are sailed: along the wheel-over arc, not round the corner ([`turns`]).
//!
//! # What is checked
//!
//! [`check`] gives, for every leg ([`LegCheck`]):
//! - every **danger** of the danger table for the vessel within the leg's corridor (port and
//!   starboard half-widths may differ): its class, RCID, cell, why it is dangerous, the
//!   geodesic distance (0 when the leg crosses it), the side it lies on and the closest points
//!   on the danger and on the leg ([`DangerFinding`]);
//! - every **area with special conditions** of the area table ([`encroute_grid::areas`]: traffic
//!   separation schemes, restricted and military practice areas, cable areas, anchorages, …)
//!   the leg crosses or passes within its corridor, in order along the leg: its class, RCID,
//!   cell, kind, what it means to a mariner, whether it is crossed, its distance and side, and
//!   for an area with a direction of traffic flow (a traffic lane, a one-way route part) that
//!   the leg enters, how the leg's course lies against it ([`AreaFinding`]); the same overlap policy as the
//!   dangers applies;
//! - every **overhead structure** the leg passes under (bridges, overhead cables and
//!   pipelines, conveyors) with its charted vertical clearance and what is left of it above
//!   the air draft ([`OverheadFinding`]); one too low is also a danger of the leg;
//! - the **governing cell** of each part of the leg (name, usage band, compilation scale,
//!   edition, update, and the CATZOC of the M_QUAL polygons the part crosses in that cell), and
//!   the parts **outside every chart's coverage** ([`CoveragePart`]);
//! - the vessel's **keep-out zones** the leg enters or passes within their clearance, and the
//!   **keep-in zones** it leaves or comes within a clearance of leaving ([`ZoneFinding`],
//!   [`zones`]): the operator's zones the grid blocks, measured on their polygons;
//!
//! and for the route its **true clearance** ([`Clearance`]): the distance to the nearest danger
//! wherever it is, searched outwards up to [`CLEARANCE_SEARCH_M`]. Dangers and parts outside
//! the coverage and broken zones are [`Severity::Danger`]; [`RouteCheck::is_clean`] says whether there are none.
//! Areas are [`Severity::Warning`] and never make a route unclean, a leg against a lane's
//! direction included; [`RouteCheck::against_lanes`] lists those.
//!
//! A danger lies in a leg's corridor when its closest point to the leg is within the
//! half-width of the side it lies on; the corridor's ends are round (a danger just beyond a
//! waypoint is measured from the waypoint).
//!
//! # Overlapping charts
//!
//! [`Overlap::BestScale`] (the default): each position is governed by the cell of largest
//! scale whose coverage holds it (the grid's ranking, [`encroute_grid::scale_groups`]), and a
//! danger counts only where no finer cell's coverage holds it. [`Overlap::Union`]: every
//! danger counts everywhere. See [`governing`] for the rule. [`unmatched_dangers`] lists the
//! dangers of smaller-scale cells that best scale leaves out and the larger-scale cell does not
//! chart nearby ([`CheckOptions::reconcile_m`]); a best-scale check lists those within a leg's
//! corridor for review ([`LegCheck::review`], warnings).
//!
//! # Geometry
//!
//! Distances are geodesic on WGS-84 between the closest points found, which are within about
//! 1.5 mm of the true closest pair for features within 2 km of the leg: see [`geometry`] for
//! the shapes (loxodrome, orthodrome, chart edges straight in longitude/latitude) and the bound.
//! The same measuring serves any table of features through [`RoutePath::near`].
//!
//! ```
//! use encroute_check::{check, CheckOptions, Route};
//! use encroute_grid::VesselProfile;
//! use encroute_s57::LonLat;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa/US4MD81M/US4MD81M.000");
//! let chart = encroute_s57::open(path)?;
//! let route = Route::through([LonLat::new(-76.35, 38.70), LonLat::new(-76.37, 38.74)])?;
//! let vessel = VesselProfile::new(2.0).with_ukc(0.5).with_clearance(50.0);
//! let report = check(&[&chart], &route, &CheckOptions::new(vessel))?;
//! for (leg, d) in report.dangers() {
//!     println!("leg {}: {:?} {} of {} at {:.1} m: {}", leg + 1, d.class, d.rcid, d.cell, d.distance_m, d.why);
//! }
//! assert_eq!(report.legs[0].coverage[0].governing.as_ref().unwrap().name, "US4MD81M");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod areas;
mod check;
mod dangers;
mod error;
pub mod geometry;
pub mod governing;
mod near;
mod overhead;
mod report;
mod route;
pub mod turns;
mod unmatched;
pub mod zones;

pub use areas::{traffic_flow, AreaFinding};
pub use check::{check, CheckOptions, Overlap, CLEARANCE_SEARCH_M};
pub use error::{CheckError, CheckLength};
pub use near::{Candidate, Hit, RoutePath, Shape, Side};
pub use overhead::{OverheadFinding, VerticalClearance};
pub use report::{
    Clearance, CoveragePart, DangerFinding, GoverningCell, LegCheck, ReviewFinding, RouteCheck,
    Severity,
};
pub use route::{Leg, LegGeometry, Route, RouteError, Waypoint};
pub use turns::TurnFinding;
pub use unmatched::{unmatched_dangers, UnmatchedDanger, DEFAULT_RECONCILE_M};
pub use zones::ZoneFinding;
