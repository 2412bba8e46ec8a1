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

use std::fmt;

use encroute_check::RouteCheck;
use encroute_grid::VesselProfile;
use encroute_planner::{Route, Snap, Turns};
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
    /// The radius of its wheel-over arc, metres (0 at the endpoints), when the route was
    /// planned with a turn radius ([`Route::turns`]); left out otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn_radius_m: Option<f64>,
}

/// The turns of a route planned with a turn radius ([`Route::turns`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TurnRadiusReport {
    /// The vessel's turn radius, metres.
    pub radius_m: f64,
    /// How many waypoints were dropped, moved or merged to make room for the arcs.
    pub mended: usize,
    /// The waypoints whose arc is smaller, in order.
    pub reduced: Vec<ReducedTurnReport>,
}

/// A waypoint whose arc is smaller than the vessel's turn radius.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReducedTurnReport {
    /// The waypoint's name (`WP005`).
    pub waypoint: String,
    /// The radius of its arc, metres.
    pub radius_m: f64,
    /// Why, in words.
    pub why: String,
}

impl TurnRadiusReport {
    /// The report of a route's turns.
    pub fn of(turns: &Turns) -> Self {
        Self {
            radius_m: turns.radius_m,
            mended: turns.mended,
            reduced: turns
                .reduced
                .iter()
                .map(|r| ReducedTurnReport {
                    waypoint: waypoint_name(r.waypoint),
                    radius_m: r.radius_m,
                    why: r.why.to_string(),
                })
                .collect(),
        }
    }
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
    pub fn of(leg: &encroute_check::LegCheck) -> Self {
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
    /// The turns, when the route was planned with a turn radius; left out otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn_radius: Option<TurnRadiusReport>,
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
            turn_radius: route.turns.as_ref().map(TurnRadiusReport::of),
            waypoints: route
                .waypoints
                .iter()
                .enumerate()
                .map(|(i, p)| WaypointReport {
                    name: waypoint_name(i),
                    lat: p.lat,
                    lon: p.lon,
                    turn_radius_m: turn_radius_at(route, i),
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
        self.areas = area_reports(check);
        self.legs = check.legs.iter().map(LegQuality::of).collect();
        self
    }

    /// Whether the report holds the vector check of the route (a checked route has at least
    /// one leg).
    pub fn is_checked(&self) -> bool {
        !self.legs.is_empty()
    }

    /// The route's clearance as every output states it ([`ClearanceFigure`]): the true clearance
    /// when the route was checked against its charts, else the grid's figure under its own
    /// name.
    pub fn clearance(&self) -> ClearanceFigure {
        match (
            self.is_checked(),
            self.min_clearance_m,
            self.grid_clearance_m,
        ) {
            (_, Some(m), _) => ClearanceFigure::Danger(m),
            (true, None, _) => ClearanceFigure::Beyond(encroute_check::CLEARANCE_SEARCH_M),
            (false, None, Some(g)) => ClearanceFigure::Grid(g),
            (false, None, None) => ClearanceFigure::Unknown,
        }
    }

    /// What the check found on the way, in the words of the text reports, each thing once
    /// however many legs it touches: the charts under the legs, the zones of confidence
    /// ([`charts_line`], [`zoc_line`]), then each area with special conditions with the legs
    /// it touches ([`area_lines`]). Empty for a route that was not checked. `plan route`
    /// prints these lines after the waypoints; `plan serve` shows them as the route report,
    /// after the [`clearance_line`](Self::clearance_line).
    pub fn findings_lines(&self) -> Vec<String> {
        if !self.is_checked() {
            return Vec::new();
        }
        let mut lines = vec![charts_line(&self.legs), zoc_line(&self.legs)];
        lines.extend(area_lines(&self.areas));
        lines
    }

    /// The [`clearance`](Self::clearance) with the danger it is measured to, as the route
    /// summary of `plan route` and `plan serve` give it: `"clearance 88.1 m (nearest danger
    /// DEPARE RCID 4043 in US4MD81M, by leg 12)"`.
    pub fn clearance_line(&self) -> String {
        match &self.nearest_danger {
            Some(d) => format!(
                "{} (nearest danger {} RCID {} in {}, by leg {})",
                self.clearance(),
                d.class,
                d.rcid,
                d.cell,
                d.leg
            ),
            None => self.clearance().to_string(),
        }
    }

    /// The report as a JSON object (keys in sorted order, as `plan route --json` prints them).
    pub fn to_map(&self) -> Map<String, Value> {
        match serde_json::to_value(self) {
            Ok(Value::Object(map)) => map,
            // A struct of numbers, strings and lists always serialises to an object.
            _ => Map::new(),
        }
    }

    /// The metrics alone: the report without `snaps`, `waypoints`, `nearest_danger`, `areas`,
    /// `legs` and `turn_radius`; its keys are [`METRIC_KEYS`], whatever the route.
    pub fn metrics_map(&self) -> Map<String, Value> {
        let mut map = self.to_map();
        for key in [
            "snaps",
            "waypoints",
            "nearest_danger",
            "areas",
            "legs",
            "turn_radius",
        ] {
            map.remove(key);
        }
        map
    }
}

/// A route's clearance as every output states it — the text reports, the GPX `desc`, the RTZ
/// `routeStatus`, the PNG's figures and `plan serve`'s page — from [`RouteReport::clearance`],
/// so that one route has one clearance figure under one name. Its [`Display`](fmt::Display)
/// is the phrase they print: `"clearance 88.1 m"` (the true clearance, metres to one decimal),
/// `"clearance over 18520 m"`, `"grid clearance 56.0 m (to the nearest blocked cell)"` or
/// `"clearance not measured"`. In JSON the true clearance is `min_clearance_m` and the grid's
/// figure `grid_clearance_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClearanceFigure {
    /// The true clearance (DESIGN.md): the geodesic distance from the route to the nearest
    /// danger of the governing charts, measured on their vector geometry, metres.
    Danger(f64),
    /// The route was checked and no danger lies within this many metres of it
    /// ([`encroute_check::CLEARANCE_SEARCH_M`]).
    Beyond(f64),
    /// The route was not checked against charts (a grid made from arrays): only the grid
    /// clearance, the distance to the nearest blocked cell, metres (a lower bound of the true
    /// clearance: blocked cells include the vessel's clearance band).
    Grid(f64),
    /// Not checked, and the grid has no blocked cell.
    Unknown,
}

impl ClearanceFigure {
    /// The grid's figure of a route alone, for a writer given no report: the distance to the
    /// nearest blocked cell ([`ClearanceFigure::Grid`]), or [`ClearanceFigure::Unknown`] without one.
    pub fn of_grid(route: &Route) -> Self {
        finite(route.metrics.min_clearance_m).map_or(Self::Unknown, Self::Grid)
    }
}

impl fmt::Display for ClearanceFigure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Danger(m) => write!(f, "clearance {m:.1} m"),
            Self::Beyond(m) => write!(f, "clearance over {m:.0} m"),
            Self::Grid(m) => write!(f, "grid clearance {m:.1} m (to the nearest blocked cell)"),
            Self::Unknown => f.write_str("clearance not measured"),
        }
    }
}

/// Leg numbers (1-based) as ranges: `"leg 4"`, `"legs 3-7, 12"`; duplicates and order do not
/// matter. Empty for no leg.
pub fn leg_ranges(legs: impl IntoIterator<Item = usize>) -> String {
    let mut legs: Vec<usize> = legs.into_iter().collect();
    legs.sort_unstable();
    legs.dedup();
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < legs.len() {
        let mut j = i;
        while j + 1 < legs.len() && legs[j + 1] == legs[j] + 1 {
            j += 1;
        }
        parts.push(if j == i {
            legs[i].to_string()
        } else {
            format!("{}-{}", legs[i], legs[j])
        });
        i = j + 1;
    }
    match legs.len() {
        0 => String::new(),
        1 => format!("leg {}", parts.join(", ")),
        _ => format!("legs {}", parts.join(", ")),
    }
}

/// The values of `items` grouped by their keys, each key once, in the order keys are first
/// met (a report's few charts, zones or areas, each with its legs).
pub(crate) fn grouped<K: PartialEq, V>(
    items: impl IntoIterator<Item = (K, V)>,
) -> Vec<(K, Vec<V>)> {
    let mut out: Vec<(K, Vec<V>)> = Vec::new();
    for (k, v) in items {
        match out.iter_mut().find(|(key, _)| *key == k) {
            Some((_, vs)) => vs.push(v),
            None => out.push((k, vec![v])),
        }
    }
    out
}

/// Keys that share the same legs, merged: `"US4NY2GH, US4NY2HH on leg 59"`.
fn merged(groups: Vec<(String, Vec<usize>)>) -> Vec<String> {
    let ranged = groups.into_iter().map(|(k, legs)| (leg_ranges(legs), k));
    grouped(ranged)
        .into_iter()
        .map(|(legs, keys)| format!("{} on {legs}", keys.join(", ")))
        .collect()
}

/// The charts under a route's legs, each once with the legs it governs: `"charts: US5NY25M
/// on leg 1; US4NY2GF on legs 1-44; US4NY2GH, US4NY2HH on leg 59"`.
pub fn charts_line(legs: &[LegQuality]) -> String {
    let cells = legs
        .iter()
        .flat_map(|q| q.cells.iter().map(move |c| (c.clone(), q.leg)));
    let mut line = merged(grouped(cells)).join("; ");
    if line.is_empty() {
        line = "none".into();
    }
    format!("charts: {line}")
}

/// The zones of confidence under a route's legs, each once with the legs that cross it, best
/// first: `"zones of confidence: B on legs 1-59, 80-88; C on legs 59-66; U on legs 66-80"`;
/// legs whose cells give no zone are named too (`"none given on legs 3-5"`).
pub fn zoc_line(legs: &[LegQuality]) -> String {
    let mut zones: Vec<(String, Vec<usize>)> = (1..=6)
        .filter_map(zoc_name)
        .map(|z| {
            let on: Vec<usize> = legs
                .iter()
                .filter(|q| q.zoc.contains(&z))
                .map(|q| q.leg)
                .collect();
            (z.to_string(), on)
        })
        .filter(|(_, on)| !on.is_empty())
        .collect();
    let none: Vec<usize> = legs
        .iter()
        .filter(|q| q.zoc.is_empty())
        .map(|q| q.leg)
        .collect();
    if !none.is_empty() {
        zones.push(("none given".into(), none));
    }
    let parts: Vec<String> = zones
        .into_iter()
        .map(|(z, on)| format!("{z} on {}", leg_ranges(on)))
        .collect();
    format!("zones of confidence: {}", parts.join("; "))
}

/// The areas with special conditions on a route, each once with the legs it touches: a count,
/// then one indented line per area, `"  RESARE RCID 300 in US4NY2GF, crossed by legs 1-44:
/// restricted area: …"` (`"passed within 40 m by leg 45"` for legs whose corridor only meets
/// it, `"AGAINST the lane's direction of traffic flow on leg 7"`). Empty without areas.
pub fn area_lines(areas: &[AreaReport]) -> Vec<String> {
    area_lines_with(areas, |_, _, _| None)
}

/// [`area_lines`] with what `more` says of an area (by class, RCID and cell) after how the
/// legs meet it: `plan check`'s headings in traffic lanes.
pub(crate) fn area_lines_with(
    areas: &[AreaReport],
    more: impl Fn(&str, u32, &str) -> Option<String>,
) -> Vec<String> {
    let groups = grouped(areas.iter().map(|a| {
        (
            (
                a.class.as_str(),
                a.rcid,
                a.cell.as_str(),
                a.meaning.as_str(),
            ),
            a,
        )
    }));
    if groups.is_empty() {
        return Vec::new();
    }
    let mut lines = vec![format!(
        "{} area(s) with special conditions on the way:",
        groups.len()
    )];
    for ((class, rcid, cell, meaning), on) in groups {
        let crossed = leg_ranges(on.iter().filter(|a| a.crossed).map(|a| a.leg));
        let passed: Vec<&&AreaReport> = on.iter().filter(|a| !a.crossed).collect();
        let against = leg_ranges(on.iter().filter(|a| a.against_lane).map(|a| a.leg));
        let mut how: Vec<String> = Vec::new();
        if !crossed.is_empty() {
            how.push(format!("crossed by {crossed}"));
        }
        if !passed.is_empty() {
            let nearest = passed
                .iter()
                .map(|a| a.distance_m)
                .fold(f64::INFINITY, f64::min);
            how.push(format!(
                "passed within {nearest:.0} m by {}",
                leg_ranges(passed.iter().map(|a| a.leg))
            ));
        }
        if !against.is_empty() {
            how.push(format!(
                "AGAINST the lane's direction of traffic flow on {against}"
            ));
        }
        how.extend(more(class, rcid, cell));
        lines.push(format!(
            "  {class} RCID {rcid} in {cell}, {}: {meaning}",
            how.join(", ")
        ));
    }
    lines
}

/// The areas with special conditions that `check` found on each leg, as the report lists
/// them (one per leg and area).
pub fn area_reports(check: &RouteCheck) -> Vec<AreaReport> {
    check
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
        .collect()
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

/// The radius of the arc at waypoint `index` of `route`, when it was planned with a turn
/// radius.
pub fn turn_radius_at(route: &Route, index: usize) -> Option<f64> {
    let turns = route.turns.as_ref()?;
    Some(turns.radii_m.get(index).copied().unwrap_or(0.0))
}

/// The waypoints of a planned route as the route check takes them: loxodrome legs, the
/// default corridor, and each waypoint's turn radius as planned (0, a corner, for a route
/// planned without one, whatever the vessel's turn radius).
pub fn check_waypoints(route: &Route) -> Vec<encroute_check::Waypoint> {
    route
        .waypoints
        .iter()
        .enumerate()
        .map(|(i, &p)| encroute_check::Waypoint {
            radius_m: Some(turn_radius_at(route, i).unwrap_or(0.0)),
            ..encroute_check::Waypoint::at(p)
        })
        .collect()
}

/// The vector route check of a planned route: its waypoints as legs, turning on the arcs it
/// was planned with ([`check_waypoints`]), against `charts`, for `vessel` (corridor: the
/// hazard clearance; best-scale overlap). `None` for a route of one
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
    let legs = encroute_check::Route::new(None, check_waypoints(route))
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
    fn legs_read_as_ranges() {
        assert_eq!(leg_ranges([]), "");
        assert_eq!(leg_ranges([4]), "leg 4");
        assert_eq!(leg_ranges([12, 3, 4, 5, 6, 7, 7]), "legs 3-7, 12");
        assert_eq!(leg_ranges([1, 2, 4, 6, 7]), "legs 1-2, 4, 6-7");
    }

    fn area(leg: usize, rcid: u32, crossed: bool, distance_m: f64) -> AreaReport {
        AreaReport {
            leg,
            class: "CTNARE".into(),
            rcid,
            cell: "US4MD81M".into(),
            meaning: "caution area".into(),
            crossed,
            distance_m,
            against_lane: false,
        }
    }

    #[test]
    fn each_area_and_zone_is_named_once_with_its_legs() {
        let mut areas: Vec<AreaReport> = (1..=40)
            .map(|l| area(l, 7, l != 40, if l == 40 { 15.0 } else { 0.0 }))
            .collect();
        areas.extend((3..=5).map(|l| area(l, 9, false, 10.0 * l as f64)));
        let lines = area_lines(&areas);
        assert_eq!(
            lines,
            [
                "2 area(s) with special conditions on the way:",
                "  CTNARE RCID 7 in US4MD81M, crossed by legs 1-39, passed within 15 m by leg 40: caution area",
                "  CTNARE RCID 9 in US4MD81M, passed within 30 m by legs 3-5: caution area",
            ]
        );
        assert!(area_lines(&[]).is_empty());
        let q = |leg: usize, cells: &[&str], zoc: &[&'static str]| LegQuality {
            leg,
            cells: cells.iter().map(|c| c.to_string()).collect(),
            zoc: zoc.to_vec(),
        };
        let legs = [
            q(1, &["A"], &["B"]),
            q(2, &["A", "B", "C"], &["B", "C"]),
            q(3, &["C"], &[]),
            q(4, &["C"], &["C"]),
        ];
        assert_eq!(
            zoc_line(&legs),
            "zones of confidence: B on legs 1-2; C on legs 2, 4; none given on leg 3"
        );
        assert_eq!(
            charts_line(&legs),
            "charts: A on legs 1-2; B on leg 2; C on legs 2-4"
        );
    }

    #[test]
    fn the_clearance_has_one_name_and_the_grid_figure_its_own() {
        assert_eq!(
            ClearanceFigure::Danger(88.1085).to_string(),
            "clearance 88.1 m"
        );
        assert_eq!(
            ClearanceFigure::Grid(56.01).to_string(),
            "grid clearance 56.0 m (to the nearest blocked cell)"
        );
        assert_eq!(
            ClearanceFigure::Beyond(18_520.0).to_string(),
            "clearance over 18520 m"
        );
    }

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
        // Not checked against charts: the grid's figure, under its own name.
        assert!(!report.is_checked() && report.findings_lines().is_empty());
        assert_eq!(
            report.clearance(),
            ClearanceFigure::Grid(report.grid_clearance_m.unwrap())
        );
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
