//! The route report: one description of a planned route, with one set of names, for every
//! front end.
//!
//! `plan route --json`, the properties of the GeoJSON route file and the Python `metrics`
//! dicts all come from [`RouteReport`], so a field has the same name and meaning wherever a
//! user meets it (the README's changelog lists the names this replaced). The paper's Table 1
//! is planned once, by [`Comparison::plan`], for the command line, the demo and Python.
//!
//! ```
//! use encroute::grid::{CellSize, VesselProfile};
//! use encroute::planner::PlanOptions;
//! use encroute::report::RouteReport;
//! use encroute::s57::LonLat;
//! use encroute::Encroute;
//!
//! let bay = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/noaa/US4MD81M/US4MD81M.000");
//! let env = Encroute::builder()
//!     .chart(bay)
//!     .vessel(VesselProfile::new(2.5).with_ukc(0.5))
//!     .cell(CellSize::Degrees(0.005))
//!     .build()?;
//! let route = env.plan(
//!     LonLat::new(-76.370, 38.990),
//!     LonLat::new(-76.349, 38.410),
//!     &PlanOptions::default(),
//! )?;
//! let report = RouteReport::of(&route);
//! assert_eq!(report.algorithm, "improved-astar");
//! assert_eq!(report.waypoints.len(), report.route_nodes);
//! let json = report.to_map();
//! assert!(json.contains_key("time_ms") && json.contains_key("cost"));
//! # Ok::<(), encroute::Error>(())
//! ```

use encroute_check::RouteCheck;
use encroute_grid::VesselProfile;
use encroute_planner::{Route, Snap};
use encroute_s57::{Chart, LonLat};
use serde::Serialize;
use serde_json::{Map, Value};

use crate::export::waypoint_name;

/// A position as the reports write it: `{"lat": …, "lon": …}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LatLon {
    /// Latitude, degrees north.
    pub lat: f64,
    /// Longitude, degrees east.
    pub lon: f64,
}

impl From<LonLat> for LatLon {
    fn from(p: LonLat) -> Self {
        Self {
            lat: p.lat,
            lon: p.lon,
        }
    }
}

/// An endpoint moved to navigable water ([`PlanOptions::snap`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnapReport {
    /// `"start"` or `"goal"`.
    pub which: String,
    /// The position asked for.
    pub from: LatLon,
    /// Where it was moved.
    pub to: LatLon,
    /// How far, metres.
    pub distance_m: f64,
    /// In which direction, on an 8-point compass (`"north-east"`).
    pub direction: String,
}

impl From<&Snap> for SnapReport {
    fn from(s: &Snap) -> Self {
        Self {
            which: s.which.to_string(),
            from: s.from.into(),
            to: s.to.into(),
            distance_m: s.distance_m,
            direction: s.direction.to_string(),
        }
    }
}

/// A waypoint of the route: its name (`WP001`, … as every export names it) and position.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WaypointReport {
    /// The waypoint's name.
    pub name: String,
    /// Latitude, degrees north.
    pub lat: f64,
    /// Longitude, degrees east.
    pub lon: f64,
}

/// The danger nearest to a route, on the charts' vector geometry.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NearestDanger {
    /// Its object class (`"DEPARE"`).
    pub class: String,
    /// Its record id in its cell.
    pub rcid: u32,
    /// The cell.
    pub cell: String,
    /// Why it is a danger for the vessel.
    pub why: String,
    /// Its point nearest to the route.
    pub at: LatLon,
    /// The (1-based) leg nearest to it.
    pub leg: usize,
}

/// The data quality under one leg of a route: the cells that govern it and the zones of
/// confidence (M_QUAL CATZOC) of the parts of those cells it crosses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegQuality {
    /// 1-based number of the leg.
    pub leg: usize,
    /// The governing cells, in order along the leg.
    pub cells: Vec<String>,
    /// The zones of confidence crossed, best first: `"A1"`, `"A2"`, `"B"`, `"C"`, `"D"`, `"U"`
    /// (not assessed); empty where the cells say nothing.
    pub zoc: Vec<&'static str>,
}

impl LegQuality {
    /// The quality of one checked leg.
    fn of(leg: &encroute_check::LegCheck) -> Self {
        let mut cells: Vec<String> = Vec::new();
        let mut catzoc: Vec<u32> = Vec::new();
        for g in leg.coverage.iter().filter_map(|p| p.governing.as_ref()) {
            if cells.last() != Some(&g.name) {
                cells.push(g.name.clone());
            }
            catzoc.extend(&g.catzoc);
        }
        catzoc.sort_unstable();
        catzoc.dedup();
        Self {
            leg: leg.index + 1,
            cells,
            zoc: catzoc.into_iter().filter_map(zoc_name).collect(),
        }
    }

    /// The worst zone of the leg, when the cells give one.
    pub fn worst(&self) -> Option<&'static str> {
        self.zoc.last().copied()
    }
}

/// The name of a CATZOC value.
pub fn zoc_name(catzoc: u32) -> Option<&'static str> {
    ["A1", "A2", "B", "C", "D", "U"]
        .get((catzoc as usize).checked_sub(1)?)
        .copied()
}

/// An area with special conditions on a route (see `encroute::grid::areas`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AreaReport {
    /// The (1-based) leg.
    pub leg: usize,
    /// Its object class (`"MIPARE"`).
    pub class: String,
    /// Its record id in its cell.
    pub rcid: u32,
    /// The cell.
    pub cell: String,
    /// What it means to a mariner.
    pub meaning: String,
    /// Whether the leg crosses it (else it lies within the corridor).
    pub crossed: bool,
    /// Distance from the leg, metres (0 when crossed).
    pub distance_m: f64,
    /// Whether the leg runs against a traffic lane's direction of flow in it.
    pub against_lane: bool,
}

/// What a planned route is: how it was planned, the paper's metrics, and its waypoints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RouteReport {
    /// The search algorithm's name (`"improved-astar"`, …).
    pub algorithm: &'static str,
    /// Whether the safety weights (the paper's eq. 1) were on.
    pub weights: bool,
    /// Whether the path was smoothed into few waypoints.
    pub smoothed: bool,
    /// Sailing distance along the waypoints, geodesic on WGS-84, nautical miles.
    pub distance_nm: f64,
    /// Waypoints (the paper's "route nodes").
    pub route_nodes: usize,
    /// Cells the search expanded (the paper's "nodes traversed").
    pub nodes_traversed: usize,
    /// Blocked cells next to a cell the legs touch (the paper's "potential hazards").
    pub potential_hazards: usize,
    /// Heading changes above the turn threshold (the paper's "route turn times").
    pub turns: usize,
    /// Sum of the heading changes, degrees.
    pub total_turn_deg: f64,
    /// Geodesic distance from the route to the nearest danger of the governing charts, on
    /// their vector geometry, metres ([`RouteReport::with_check`]); `None` when the route was
    /// not checked against charts (a grid made from arrays) or no danger lies within
    /// [`encroute_check::CLEARANCE_SEARCH_M`].
    pub min_clearance_m: Option<f64>,
    /// Smallest distance from the route to a blocked cell of the grid, metres (a lower bound
    /// on [`min_clearance_m`](Self::min_clearance_m): blocked cells include the clearance band
    /// around each danger); `None` when the grid has no blocked cell.
    pub grid_clearance_m: Option<f64>,
    /// The danger nearest to the route, when checked.
    pub nearest_danger: Option<NearestDanger>,
    /// The areas with special conditions the route crosses or passes within its corridor
    /// (the hazard clearance), when checked; empty otherwise.
    pub areas: Vec<AreaReport>,
    /// The data quality under each leg (empty when the route was not checked).
    pub legs: Vec<LegQuality>,
    /// The search objective of the path: metres, weighted when the search was.
    pub cost: Option<f64>,
    /// Wall-clock time of the search, milliseconds.
    pub time_ms: f64,
    /// Endpoints moved to navigable water.
    pub snaps: Vec<SnapReport>,
    /// The waypoints, in order.
    pub waypoints: Vec<WaypointReport>,
}

impl RouteReport {
    /// The report of `route`.
    pub fn of(route: &Route) -> Self {
        let m = &route.metrics;
        Self {
            algorithm: route.options.algorithm.name(),
            weights: route.options.weights,
            smoothed: route.options.smooth,
            distance_nm: m.distance_nm,
            route_nodes: m.route_nodes,
            nodes_traversed: m.nodes_traversed,
            potential_hazards: m.potential_hazards,
            turns: m.turns,
            total_turn_deg: m.total_turn_deg,
            min_clearance_m: None,
            grid_clearance_m: finite(m.min_clearance_m),
            nearest_danger: None,
            areas: Vec::new(),
            legs: Vec::new(),
            cost: finite(route.cost),
            time_ms: m.search_time.as_secs_f64() * 1000.0,
            snaps: route.snaps.iter().map(SnapReport::from).collect(),
            waypoints: route
                .waypoints
                .iter()
                .enumerate()
                .map(|(i, p)| WaypointReport {
                    name: waypoint_name(i),
                    lat: p.lat,
                    lon: p.lon,
                })
                .collect(),
        }
    }

    /// The report of `route` with the vector route check of its waypoints against `charts`
    /// for `vessel` ([`check_planned`]): the true clearance, the nearest danger and the areas
    /// with special conditions on the way. A route of one waypoint has no leg to check: its
    /// report is [`RouteReport::of`]'s.
    ///
    /// # Errors
    /// As [`check_planned`].
    pub fn checked(
        route: &Route,
        charts: &[&Chart],
        vessel: &VesselProfile,
    ) -> Result<Self, crate::Error> {
        Ok(Self::of(route).with_check_if(check_planned(route, charts, vessel)?.as_ref()))
    }

    /// [`with_check`](Self::with_check) when there is a check (a route of one waypoint has
    /// none), else the report as it is.
    pub fn with_check_if(self, check: Option<&RouteCheck>) -> Self {
        match check {
            Some(c) => self.with_check(c),
            None => self,
        }
    }

    /// The same report with what the vector route check found: the true clearance, the
    /// nearest danger and the areas with special conditions on the way.
    pub fn with_check(mut self, check: &RouteCheck) -> Self {
        if let Some(c) = &check.clearance {
            let d = &c.danger;
            self.min_clearance_m = Some(d.distance_m);
            self.nearest_danger = Some(NearestDanger {
                class: d.class.to_string(),
                rcid: d.rcid,
                cell: d.cell.clone(),
                why: d.why.clone(),
                at: d.on_danger.into(),
                leg: c.leg + 1,
            });
        }
        self.areas = check
            .areas()
            .map(|(leg, a)| AreaReport {
                leg: leg + 1,
                class: a.class.to_string(),
                rcid: a.rcid,
                cell: a.cell.clone(),
                meaning: a.meaning.clone(),
                crossed: a.crossed,
                distance_m: a.distance_m,
                against_lane: a.is_against(),
            })
            .collect();
        self.legs = check.legs.iter().map(LegQuality::of).collect();
        self
    }

    /// The report as a JSON object (keys in sorted order, as `plan route --json` prints them).
    pub fn to_map(&self) -> Map<String, Value> {
        match serde_json::to_value(self) {
            Ok(Value::Object(map)) => map,
            // A struct of numbers, strings and lists always serialises to an object.
            _ => Map::new(),
        }
    }

    /// The metrics alone: the report without `snaps`, `waypoints`, `nearest_danger`, `areas`
    /// and `legs`; its keys are [`METRIC_KEYS`], whatever the route.
    pub fn metrics_map(&self) -> Map<String, Value> {
        let mut map = self.to_map();
        for key in ["snaps", "waypoints", "nearest_danger", "areas", "legs"] {
            map.remove(key);
        }
        map
    }
}

/// The keys of [`RouteReport::metrics_map`], in its (sorted) order: the columns of a table of
/// routes, known before any route is planned (a batch whose every pair failed still has them).
pub const METRIC_KEYS: [&str; 13] = [
    "algorithm",
    "cost",
    "distance_nm",
    "grid_clearance_m",
    "min_clearance_m",
    "nodes_traversed",
    "potential_hazards",
    "route_nodes",
    "smoothed",
    "time_ms",
    "total_turn_deg",
    "turns",
    "weights",
];

/// `Some(x)` when `x` is finite: JSON has no infinity.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The vector route check of a planned route: its waypoints as legs, against `charts`, for
/// `vessel` (corridor: the hazard clearance; best-scale overlap). `None` for a route of one
/// waypoint, which has no leg.
///
/// # Errors
/// [`Error::Check`](crate::Error::Check) for a vessel the check refuses or a leg it cannot
/// measure (across the antimeridian, beyond 85° of latitude).
pub fn check_planned(
    route: &Route,
    charts: &[&Chart],
    vessel: &VesselProfile,
) -> Result<Option<RouteCheck>, crate::Error> {
    if route.waypoints.len() < 2 {
        return Ok(None);
    }
    let legs = encroute_check::Route::through(route.waypoints.iter().copied())
        .map_err(encroute_check::CheckError::from)?;
    let options = encroute_check::CheckOptions::new(vessel.clone());
    Ok(Some(encroute_check::check(charts, &legs, &options)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_grid::{Frame, NavGrid};
    use encroute_planner::PlanOptions;

    #[test]
    fn metric_keys_are_the_keys_of_a_planned_routes_metrics() {
        // Three by three cells of 0.01°, the middle one blocked: a route around it.
        let frame = Frame::Degrees {
            west: 0.0,
            north: 0.03,
            dlon: 0.01,
            dlat: 0.01,
        };
        let mut blocked = [false; 9];
        blocked[4] = true;
        let grid = NavGrid::from_mask(frame, 3, 3, &blocked).unwrap();
        let route = encroute_planner::plan(
            &grid,
            LonLat::new(0.005, 0.025),
            LonLat::new(0.025, 0.005),
            &PlanOptions::default(),
        )
        .unwrap();
        let report = RouteReport::of(&route);
        // With and without the optional figures: the keys do not depend on the route.
        let keys: Vec<String> = report.metrics_map().keys().cloned().collect();
        assert_eq!(keys, METRIC_KEYS);
        let bare = RouteReport {
            cost: None,
            grid_clearance_m: None,
            ..report
        };
        let keys: Vec<String> = bare.metrics_map().keys().cloned().collect();
        assert_eq!(keys, METRIC_KEYS);
    }
}
