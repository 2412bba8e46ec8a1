//! The route as RTZ 1.0 (IEC 61174:2015 Annex S, namespace `http://www.cirm.org/RTZ/1/0`), the
//! route exchange format ECDIS import.
//!
//! ```xml
//! <route xmlns="http://www.cirm.org/RTZ/1/0" version="1.0">
//!   <routeInfo routeName="demo" routeAuthor="encroute 0.1.0" routeStatus="…"/>
//!   <waypoints>
//!     <defaultWaypoint radius="0.05"><leg portsideXTD="0.02699" starboardXTD="0.02699" geometryType="Loxodrome"/></defaultWaypoint>
//!     <waypoint id="1" name="WP001" radius="0.05"><position lat="38.99" lon="-76.37"/></waypoint>
//!     <waypoint id="2" name="WP002" radius="0.05"><position lat="38.9" lon="-76.36"/>
//!       <leg portsideXTD="0.02699" starboardXTD="0.02699" geometryType="Loxodrome"/></waypoint>
//!   </waypoints>
//! </route>
//! ```
//!
//! Element order is the XSD's: `routeInfo`, `waypoints` (`defaultWaypoint`, then two or more
//! `waypoint`, each `position` then `leg`). A `leg` describes the leg *arriving* at its
//! waypoint, so the first waypoint has none. Legs are loxodromes (rhumb lines): the route's
//! legs are straight in the grid's projection, and over the few miles between waypoints of a
//! coastal route a rhumb line and the grid line differ by far less than a cell.
//!
//! The cross-track distance (XTD) on both sides is the vessel's hazard clearance: the grid kept
//! at least that much water between every navigable cell and every danger, so an ECDIS alarm
//! at that distance fires before the vessel leaves the water the planner checked. XTD and turn
//! radius are in nautical miles, rounded *down* to 10⁻⁵ NM (2 cm) so the file never promises
//! more room than there is; the schema allows 0 ≤ value < 10 NM.
//!
//! The turn radius (`radius`) of a route planned with one ([`Route::turns`]) is each
//! waypoint's own: the arc the planner kept in free water, 0 at the start and the goal;
//! `defaultWaypoint` has the vessel's. A route planned without one has
//! [`RtzOptions::turn_radius_m`] everywhere.
//!
//! IEC 61174 expects `routeName` to match the file name: [`write_rtz_file`] uses the file stem.

use std::io::{self, Write};
use std::path::Path;

use encroute_planner::{Route, METRES_PER_NM};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use super::{invalid, line_positions, waypoint_name};
use crate::output::{write_atomic, OutputError};
use crate::report::ClearanceFigure;

/// The RTZ 1.0 namespace.
pub const RTZ_NAMESPACE: &str = "http://www.cirm.org/RTZ/1/0";

/// The largest cross-track distance or turn radius RTZ 1.0 accepts, nautical miles
/// (exclusive).
pub const MAX_NM: f64 = 10.0;

/// What an RTZ route says besides its waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct RtzOptions {
    /// Cross-track distance allowed on each side of every leg, metres: the vessel's hazard
    /// clearance.
    pub xtd_m: f64,
    /// Turn radius at every waypoint of a route planned without a turn radius, metres (a
    /// route planned with one has its own at each waypoint: [`Route::turns`]).
    pub turn_radius_m: f64,
    /// The vessel's name (`routeInfo vesselName`), if known.
    pub vessel_name: Option<String>,
    /// The route's clearance that `routeStatus` states, as every output states it
    /// ([`RouteMeta::clearance`](super::RouteMeta::clearance)); `None`: the grid's figure of
    /// the route alone ([`ClearanceFigure::of_grid`]).
    pub route_clearance: Option<ClearanceFigure>,
}

impl RtzOptions {
    /// Options for a vessel with `clearance_m` metres of hazard clearance, a turn radius of
    /// 0.05 NM (about 93 m, the tight turn of a small craft) and no vessel name.
    pub fn new(clearance_m: f64) -> Self {
        Self {
            xtd_m: clearance_m,
            turn_radius_m: 0.05 * METRES_PER_NM,
            vessel_name: None,
            route_clearance: None,
        }
    }

    /// The same stating `clearance` as the route's clearance in `routeStatus`.
    pub fn with_route_clearance(mut self, clearance: ClearanceFigure) -> Self {
        self.route_clearance = Some(clearance);
        self
    }
}

/// Metres as nautical miles for an RTZ attribute: rounded down to 10⁻⁵ NM.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] when `metres` is negative, not finite, or 10 NM or more.
fn nm_attribute(metres: f64, what: &str) -> io::Result<String> {
    let nm = metres / METRES_PER_NM;
    if !(0.0..MAX_NM).contains(&nm) {
        return Err(invalid(format!(
            "the {what} must be at least 0 and less than {MAX_NM} NM ({} m) for RTZ, not {metres} m",
            MAX_NM * METRES_PER_NM
        )));
    }
    let units = (nm * 1e5).floor() as u64; // cannot overflow: nm < 10
    Ok(format!("{}.{:05}", units / 100_000, units % 100_000))
}

/// Writes the route as RTZ 1.0 named `route_name` (see the [module docs](self)).
///
/// A route of a single waypoint (start and goal in one cell) is written as two waypoints at
/// the same position, since RTZ requires at least two.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a route without waypoints, a position that is not a
/// WGS-84 position, or an XTD or turn radius outside 0 to 10 NM; any I/O error from `out`.
pub fn write_rtz<W: Write>(
    out: W,
    route: &Route,
    route_name: &str,
    options: &RtzOptions,
) -> io::Result<()> {
    let points = line_positions(&route.waypoints)?;
    let xtd = nm_attribute(options.xtd_m, "cross-track distance")?;
    let default_m = route
        .turns
        .as_ref()
        .map_or(options.turn_radius_m, |t| t.radius_m);
    let radius = nm_attribute(default_m, "turn radius")?;
    // Each waypoint's own radius, as planned; a doubled single waypoint has the first's.
    let radii = (0..points.len())
        .map(|i| match &route.turns {
            Some(t) => nm_attribute(t.radii_m.get(i).copied().unwrap_or(0.0), "turn radius"),
            None => Ok(radius.clone()),
        })
        .collect::<io::Result<Vec<String>>>()?;
    let author = concat!("encroute ", env!("CARGO_PKG_VERSION"));
    let clearance = options
        .route_clearance
        .unwrap_or_else(|| ClearanceFigure::of_grid(route));
    let status = format!(
        "Planned by encroute ({}), {:.2} NM, {clearance}. Not for navigation: check against official charts.",
        route.options.algorithm, route.metrics.distance_nm
    );
    let leg = |w: &mut Writer<W>| -> io::Result<()> {
        w.create_element("leg")
            .with_attributes([
                ("portsideXTD", xtd.as_str()),
                ("starboardXTD", xtd.as_str()),
                ("geometryType", "Loxodrome"),
            ])
            .write_empty()
            .map(|_| ())
    };

    let mut w = Writer::new_with_indent(out, b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    w.create_element("route")
        .with_attributes([("xmlns", RTZ_NAMESPACE), ("version", "1.0")])
        .write_inner_content(|w| {
            let mut info = w.create_element("routeInfo").with_attributes([
                ("routeName", route_name),
                ("routeAuthor", author),
                ("routeStatus", status.as_str()),
            ]);
            if let Some(v) = &options.vessel_name {
                info = info.with_attribute(("vesselName", v.as_str()));
            }
            info.write_empty()?;
            w.create_element("waypoints").write_inner_content(|w| {
                w.create_element("defaultWaypoint")
                    .with_attribute(("radius", radius.as_str()))
                    .write_inner_content(|w| leg(w))?;
                for (i, (p, radius)) in points.iter().zip(&radii).enumerate() {
                    let (id, name) = ((i + 1).to_string(), waypoint_name(i));
                    let (lat, lon) = (p.lat.to_string(), p.lon.to_string());
                    w.create_element("waypoint")
                        .with_attributes([
                            ("id", id.as_str()),
                            ("name", name.as_str()),
                            ("radius", radius.as_str()),
                        ])
                        .write_inner_content(|w| {
                            w.create_element("position")
                                .with_attributes([("lat", lat.as_str()), ("lon", lon.as_str())])
                                .write_empty()?;
                            if i > 0 {
                                leg(w)?;
                            }
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
            Ok(())
        })?;
    w.get_mut().write_all(b"\n")
}

/// Writes the route as RTZ 1.0 to `path` atomically, named after the file's stem (as IEC 61174
/// expects: `Bay_South.rtz` holds route `Bay_South`).
///
/// # Errors
/// [`OutputError`] naming `path` when the route cannot be written (see [`write_rtz`]).
pub fn write_rtz_file(path: &Path, route: &Route, options: &RtzOptions) -> Result<(), OutputError> {
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "route".to_string());
    write_atomic(path, |w| write_rtz(w, route, &name, options))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::testing;

    fn rtz(route: &Route, options: &RtzOptions) -> io::Result<String> {
        let mut out = Vec::new();
        write_rtz(&mut out, route, "Test & <route>", options)?;
        Ok(String::from_utf8(out).unwrap())
    }

    #[test]
    fn xtd_is_rounded_down_in_nautical_miles() {
        assert_eq!(nm_attribute(50.0, "x").unwrap(), "0.02699");
        assert_eq!(nm_attribute(1852.0, "x").unwrap(), "1.00000");
        assert_eq!(nm_attribute(0.0, "x").unwrap(), "0.00000");
        assert!(nm_attribute(-1.0, "x").is_err());
        assert!(nm_attribute(f64::NAN, "x").is_err());
        assert!(nm_attribute(10.0 * 1852.0, "x").is_err());
    }

    #[test]
    fn the_first_waypoint_has_no_leg() {
        let s = rtz(&testing::route(), &RtzOptions::new(50.0)).unwrap();
        assert!(s.contains("<route xmlns=\"http://www.cirm.org/RTZ/1/0\" version=\"1.0\">"));
        assert!(s.contains("routeName=\"Test &amp; &lt;route&gt;\""));
        assert_eq!(s.matches("<waypoint ").count(), 3);
        // One leg in defaultWaypoint and one for each waypoint but the first.
        assert_eq!(s.matches("<leg ").count(), 3);
        let first =
            &s[s.find("<waypoint id=\"1\"").unwrap()..s.find("<waypoint id=\"2\"").unwrap()];
        assert!(!first.contains("<leg"));
        assert!(s.contains("portsideXTD=\"0.02699\" starboardXTD=\"0.02699\""));
        assert!(s.contains("<position lat=\"38.9\" lon=\"-76.36123456789012\"/>"));
    }

    #[test]
    fn a_route_planned_with_a_turn_radius_gives_each_waypoint_its_own() {
        let mut route = testing::route();
        let before = rtz(&route, &RtzOptions::new(50.0)).unwrap();
        assert_eq!(before.matches("radius=\"0.05000\"").count(), 4);
        route.turns = Some(encroute_planner::Turns {
            radius_m: 300.0,
            radii_m: vec![0.0, 185.2, 0.0],
            reduced: vec![],
            mended: 0,
        });
        let s = rtz(&route, &RtzOptions::new(50.0)).unwrap();
        assert!(s.contains("<defaultWaypoint radius=\"0.16198\">"));
        assert!(s.contains("name=\"WP001\" radius=\"0.00000\""));
        assert!(s.contains("name=\"WP002\" radius=\"0.10000\""));
        assert!(s.contains("name=\"WP003\" radius=\"0.00000\""));
    }

    #[test]
    fn bad_options_and_routes_are_refused() {
        let route = testing::route();
        assert!(rtz(&route, &RtzOptions::new(20_000.0)).is_err());
        let mut one = route.clone();
        one.waypoints.truncate(1);
        let s = rtz(&one, &RtzOptions::new(10.0)).unwrap();
        assert_eq!(s.matches("<waypoint ").count(), 2);
    }
}
