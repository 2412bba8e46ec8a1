//! The route check: a route, from wherever it came, against the charts' **vector** geometry, as
//! an ECDIS checks it before it is sailed (IEC 61174).
//!
//! It sits beside the grid's danger table in the data flow (`s57 → grid → planner →
//! encroute`): it reads the decoded charts and classifies their features with the same
//! [`encroute_grid::dangers`] table the grid rasterises, but measures on the features'
//! geometry in geodesic metres instead of on grid cells.
//!
//! A [`Route`] is a list of [`Waypoint`]s; each waypoint after the first says how the leg
//! arriving at it is sailed ([`LegGeometry`]) and how far the vessel may leave it on either
//! side (its cross-track distances), as RTZ does.

mod route;

pub use route::{Leg, LegGeometry, Route, RouteError, Waypoint};
