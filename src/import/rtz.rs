//! Routes from RTZ 1.0 and 1.1 (IEC 61174:2015 Annex S; namespaces
//! `http://www.cirm.org/RTZ/1/0` and `http://www.cirm.org/RTZ/1/1`, or none), the route
//! exchange format of ECDIS, and as [`crate::export::rtz`] writes it.
//!
//! What is read:
//! - `routeInfo routeName`: the route's name;
//! - each `waypoint` of `waypoints`, in the order of the file: its `name`, its
//!   `position lat lon` (decimal degrees, WGS-84) and its `leg`, which describes the leg
//!   *arriving* at the waypoint: `portsideXTD` and `starboardXTD` (nautical miles, converted to
//!   metres at 1852 m/NM) and `geometryType` (`Loxodrome` or `Orthodrome`);
//! - each `waypoint`'s `radius`, the turn radius there (nautical miles, as metres): the check
//!   measures the arc of that radius instead of the corner ([`encroute_check::turns`]);
//! - `defaultWaypoint`'s `leg`: each of its attributes stands for the same attribute of a
//!   waypoint's leg that lacks it. Where neither gives an XTD, the check's default corridor
//!   applies; where neither gives a geometry, the leg is a loxodrome (the schema's default).
//!   Its `radius` likewise stands for a waypoint's that lacks one; where neither gives one,
//!   the vessel's turn radius applies (0 by default: a corner).
//!
//! The first waypoint has no arriving leg: a `leg` on it (or the default) is not read; the
//! first and last waypoints' radii are read but have no arc to turn.
//!
//! **Order.** RTZ lists waypoints in sailing order; `id` identifies a waypoint (schedules
//! refer to it) but is no sequence number. Waypoints are therefore read in the order of the
//! file, whatever their ids; two waypoints with the same `id` are refused, since a schedule
//! could not tell them apart.
//!
//! What is ignored: `schedules`, `extensions` (anywhere), every other attribute (`revision`,
//! speeds, `legInfo`, …) and any element in another namespace.

use encroute_check::{LegGeometry, Route, Waypoint};
use encroute_planner::METRES_PER_NM;

use super::xml::{Doc, Element, Item};
use super::{check_position, non_empty, number, route, ImportError, RouteFormat, WaypointProblem};

/// The RTZ 1.0 namespace (the one [`crate::export::rtz`] writes).
pub const RTZ_1_0_NAMESPACE: &str = crate::export::rtz::RTZ_NAMESPACE;

/// The RTZ 1.1 namespace.
pub const RTZ_1_1_NAMESPACE: &str = "http://www.cirm.org/RTZ/1/1";

const FORMAT: RouteFormat = RouteFormat::Rtz;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ctx {
    Route,
    Waypoints,
    Default,
    Waypoint,
    Other,
}

/// A leg as written: attribute texts, checked once the route is complete.
#[derive(Debug, Default, Clone)]
struct RawLeg {
    port: Option<String>,
    starboard: Option<String>,
    geometry: Option<String>,
    line: u64,
}

impl RawLeg {
    fn of(e: &Element) -> Self {
        Self {
            port: e.attr("portsideXTD").map(str::to_owned),
            starboard: e.attr("starboardXTD").map(str::to_owned),
            geometry: e.attr("geometryType").map(str::to_owned),
            line: e.line,
        }
    }
}

#[derive(Debug, Default)]
struct RawWaypoint {
    id: Option<String>,
    name: Option<String>,
    line: u64,
    /// `lat`, `lon` and the line of the `position`.
    position: Option<(Option<String>, Option<String>, u64)>,
    leg: Option<RawLeg>,
    /// The `radius` attribute.
    radius: Option<String>,
}

/// Reads the route of an RTZ document (see the [module docs](self)).
pub(super) fn read(bytes: &[u8]) -> Result<Route, ImportError> {
    let (mut doc, root) = Doc::with_root(bytes, FORMAT, "route")?;
    let ns = root.ns.clone();
    match ns.as_deref() {
        None | Some(RTZ_1_0_NAMESPACE | RTZ_1_1_NAMESPACE) => {}
        Some(other) if other.starts_with("http://www.cirm.org/RTZ/") => {
            return Err(ImportError::unsupported(
                FORMAT,
                Some(root.line),
                format!("the RTZ namespace {other:?} is not supported (RTZ 1.0 and 1.1 are)"),
            ))
        }
        Some(other) => {
            return Err(ImportError::not_a_route(
                FORMAT,
                Some(root.line),
                format!(
                    "its root element <route> is in namespace {other:?}, not RTZ 1.0's or 1.1's"
                ),
            ))
        }
    }

    let mut stack = vec![Ctx::Route];
    let mut name: Option<String> = None;
    let mut default = RawLeg::default();
    let mut default_radius: Option<(String, u64)> = None;
    let mut seen_waypoints = false;
    let mut raw: Vec<RawWaypoint> = Vec::new();
    loop {
        match doc.next()? {
            Item::Open(e) => {
                let parent = stack.last().copied().unwrap_or(Ctx::Other);
                let mut ctx = Ctx::Other;
                if e.ns == ns {
                    match (parent, e.local.as_str()) {
                        (Ctx::Route, "routeInfo") => {
                            name = e.attr("routeName").and_then(non_empty);
                        }
                        (Ctx::Route, "waypoints") => {
                            seen_waypoints = true;
                            ctx = Ctx::Waypoints;
                        }
                        (Ctx::Waypoints, "defaultWaypoint") => {
                            default_radius = e.attr("radius").map(|r| (r.to_owned(), e.line));
                            ctx = Ctx::Default;
                        }
                        (Ctx::Waypoints, "waypoint") => {
                            raw.push(RawWaypoint {
                                id: e.attr("id").map(|s| s.trim().to_owned()),
                                name: e.attr("name").and_then(non_empty),
                                line: e.line,
                                radius: e.attr("radius").map(str::to_owned),
                                ..RawWaypoint::default()
                            });
                            ctx = Ctx::Waypoint;
                        }
                        (Ctx::Default, "leg") => default = RawLeg::of(&e),
                        (Ctx::Waypoint, "leg") => {
                            if let Some(w) = raw.last_mut() {
                                w.leg = Some(RawLeg::of(&e));
                            }
                        }
                        (Ctx::Waypoint, "position") => {
                            if let Some(w) = raw.last_mut() {
                                w.position = Some((
                                    e.attr("lat").map(str::to_owned),
                                    e.attr("lon").map(str::to_owned),
                                    e.line,
                                ));
                            }
                        }
                        _ => {}
                    }
                }
                stack.push(ctx);
            }
            Item::Close => {
                stack.pop();
            }
            Item::Text(_) => {}
            Item::Done => break,
        }
    }
    if !seen_waypoints {
        return Err(ImportError::not_a_route(
            FORMAT,
            None,
            "it has no waypoints element",
        ));
    }

    let mut waypoints = Vec::with_capacity(raw.len());
    let mut ids: Vec<(&str, usize)> = Vec::with_capacity(raw.len());
    for (i, w) in raw.iter().enumerate() {
        let number_ = i + 1;
        let fail = |line, problem| ImportError::waypoint(FORMAT, number_, Some(line), problem);
        if let Some(id) = w.id.as_deref() {
            if let Some(&(_, first)) = ids.iter().find(|(other, _)| *other == id) {
                let problem = WaypointProblem::DuplicateId {
                    id: id.to_owned(),
                    first,
                };
                return Err(fail(w.line, problem));
            }
            ids.push((id, number_));
        }
        let Some((lat, lon, line)) = &w.position else {
            return Err(fail(w.line, WaypointProblem::Missing("position element")));
        };
        let at = |problem| fail(*line, problem);
        let lat = lat
            .as_deref()
            .ok_or(WaypointProblem::Missing("lat attribute"));
        let lon = lon
            .as_deref()
            .ok_or(WaypointProblem::Missing("lon attribute"));
        let lat = lat.and_then(|t| number(t, "lat")).map_err(at)?;
        let lon = lon.and_then(|t| number(t, "lon")).map_err(at)?;
        let mut waypoint = Waypoint::at(check_position(lon, lat).map_err(at)?);
        waypoint.name = w.name.clone();
        let radius = attribute(
            w.radius.as_ref(),
            default_radius.as_ref().map(|(r, _)| r),
            w.line,
            default_radius.as_ref().map_or(0, |(_, l)| *l),
        );
        waypoint.radius_m = nautical_miles(radius, "radius", |value| {
            WaypointProblem::NegativeRadius { value }
        })
        .map_err(|(l, p)| fail(l, p))?;
        if i > 0 {
            let leg = w.leg.as_ref();
            let own_line = leg.map_or(w.line, |l| l.line);
            let port = attribute(
                leg.and_then(|l| l.port.as_ref()),
                default.port.as_ref(),
                own_line,
                default.line,
            );
            let starboard = attribute(
                leg.and_then(|l| l.starboard.as_ref()),
                default.starboard.as_ref(),
                own_line,
                default.line,
            );
            let geometry = attribute(
                leg.and_then(|l| l.geometry.as_ref()),
                default.geometry.as_ref(),
                own_line,
                default.line,
            );
            waypoint.xtd_port_m = xtd(port, "portsideXTD").map_err(|(l, p)| fail(l, p))?;
            waypoint.xtd_starboard_m =
                xtd(starboard, "starboardXTD").map_err(|(l, p)| fail(l, p))?;
            waypoint.leg = match geometry {
                None => LegGeometry::Loxodrome,
                Some((text, line)) => match text.trim() {
                    t if t.eq_ignore_ascii_case("Loxodrome") => LegGeometry::Loxodrome,
                    t if t.eq_ignore_ascii_case("Orthodrome") => LegGeometry::Orthodrome,
                    _ => return Err(fail(line, WaypointProblem::Geometry(text.to_owned()))),
                },
            };
        }
        waypoints.push(waypoint);
    }
    route(name, waypoints)
}

/// The waypoint's own attribute with the line of its `leg`, else the default's with the line
/// of `defaultWaypoint`'s `leg`.
fn attribute<'a>(
    own: Option<&'a String>,
    default: Option<&'a String>,
    own_line: u64,
    default_line: u64,
) -> Option<(&'a str, u64)> {
    own.map(|t| (t.as_str(), own_line))
        .or_else(|| default.map(|t| (t.as_str(), default_line)))
}

/// A cross-track distance in nautical miles as metres.
fn xtd(
    value: Option<(&str, u64)>,
    what: &'static str,
) -> Result<Option<f64>, (u64, WaypointProblem)> {
    nautical_miles(value, what, |nm| WaypointProblem::NegativeXtd {
        what,
        value: nm,
    })
}

/// A length of 0 or more in nautical miles as metres; `negative` says what a negative one is.
fn nautical_miles(
    value: Option<(&str, u64)>,
    what: &'static str,
    negative: impl Fn(f64) -> WaypointProblem,
) -> Result<Option<f64>, (u64, WaypointProblem)> {
    let Some((text, line)) = value else {
        return Ok(None);
    };
    let nm = number(text, what).map_err(|p| (line, p))?;
    if nm < 0.0 {
        return Err((line, negative(nm)));
    }
    Ok(Some(nm * METRES_PER_NM))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::read_route_bytes;

    fn read_str(s: &str) -> Result<Route, ImportError> {
        read_route_bytes(s.as_bytes(), RouteFormat::Rtz)
    }

    fn err(s: &str) -> String {
        read_str(s).unwrap_err().to_string()
    }

    fn rtz(waypoints: &str) -> String {
        format!(
            "<route xmlns=\"http://www.cirm.org/RTZ/1/1\" version=\"1.1\">\n<routeInfo routeName=\"R\"/>\n<waypoints>\n<defaultWaypoint><leg portsideXTD=\"0.1\" geometryType=\"Orthodrome\"/></defaultWaypoint>\n{waypoints}\n</waypoints></route>"
        )
    }

    const A: &str = "<waypoint id=\"1\"><position lat=\"1\" lon=\"2\"/></waypoint>";

    #[test]
    fn legs_take_the_defaults_attribute_by_attribute() {
        let r = read_str(&rtz(&format!(
            "{A}\n<waypoint id=\"2\" name=\"B\"><position lat=\"1.5\" lon=\"2\"/><leg starboardXTD=\"0.2\"/></waypoint>\n<waypoint id=\"3\"><position lat=\"2\" lon=\"2\"/><leg portsideXTD=\"0\" geometryType=\"Loxodrome\"/></waypoint>"
        )))
        .unwrap();
        assert_eq!(r.name.as_deref(), Some("R"));
        let w = r.waypoints();
        assert_eq!(w[0].xtd_port_m, None);
        assert_eq!(w[1].name.as_deref(), Some("B"));
        assert_eq!(w[1].xtd_port_m, Some(0.1 * 1852.0));
        assert_eq!(w[1].xtd_starboard_m, Some(0.2 * 1852.0));
        assert_eq!(w[1].leg, LegGeometry::Orthodrome);
        assert_eq!(w[2].xtd_port_m, Some(0.0));
        assert_eq!(w[2].xtd_starboard_m, None);
        assert_eq!(w[2].leg, LegGeometry::Loxodrome);
    }

    #[test]
    fn radii_are_read_in_nautical_miles_with_the_default_for_the_rest() {
        let doc = |default: &str| {
            format!(
                "<route xmlns=\"http://www.cirm.org/RTZ/1/0\"><waypoints><defaultWaypoint{default}/>\n{A}\n<waypoint id=\"2\" radius=\"0.5\"><position lat=\"1.5\" lon=\"2\"/></waypoint>\n<waypoint id=\"3\"><position lat=\"2\" lon=\"2\"/></waypoint></waypoints></route>"
            )
        };
        let r = read_str(&doc(" radius=\"0.1\"")).unwrap();
        let radii: Vec<Option<f64>> = r.waypoints().iter().map(|w| w.radius_m).collect();
        assert_eq!(
            radii,
            [Some(0.1 * 1852.0), Some(0.5 * 1852.0), Some(0.1 * 1852.0)]
        );
        let r = read_str(&doc("")).unwrap();
        let radii: Vec<Option<f64>> = r.waypoints().iter().map(|w| w.radius_m).collect();
        assert_eq!(radii, [None, Some(926.0), None]);
        assert_eq!(
            err(&doc(" radius=\"-1\"")),
            "<bytes>: waypoint 1 (line 1): its radius is -1 NM: a turn radius is 0 or more"
        );
        assert_eq!(
            err(&rtz(&format!("{A}\n<waypoint id=\"2\" radius=\"wide\"><position lat=\"2\" lon=\"2\"/></waypoint>"))),
            "<bytes>: waypoint 2 (line 6): its radius \"wide\" is not a number"
        );
    }

    #[test]
    fn waypoints_keep_the_order_of_the_file_whatever_their_ids() {
        let r = read_str(&rtz(&format!(
            "<waypoint id=\"7\"><position lat=\"3\" lon=\"2\"/></waypoint>{A}"
        )))
        .unwrap();
        assert_eq!(r.waypoints()[0].position.lat, 3.0);
        assert_eq!(
            err(&rtz(&format!("{A}\n{A}"))),
            "<bytes>: waypoint 2 (line 6): its id \"1\" is also the id of waypoint 1"
        );
    }

    #[test]
    fn bad_legs_and_positions_name_waypoint_and_line() {
        let two = |leg: &str| {
            rtz(&format!(
                "{A}\n<waypoint id=\"2\"><position lat=\"2\" lon=\"2\"/>\n{leg}</waypoint>"
            ))
        };
        assert_eq!(
            err(&two("<leg portsideXTD=\"-0.1\"/>")),
            "<bytes>: waypoint 2 (line 7): its portsideXTD is -0.1 NM: a cross-track distance is 0 or more"
        );
        assert_eq!(
            err(&two("<leg geometryType=\"Spline\"/>")),
            "<bytes>: waypoint 2 (line 7): its leg geometryType \"Spline\" is neither Loxodrome nor Orthodrome"
        );
        assert_eq!(
            err(&two("<leg starboardXTD=\"wide\"/>")),
            "<bytes>: waypoint 2 (line 7): its starboardXTD \"wide\" is not a number"
        );
        assert_eq!(
            err(&rtz(&format!("{A}\n<waypoint id=\"2\"/>"))),
            "<bytes>: waypoint 2 (line 6): it has no position element"
        );
        assert_eq!(
            err(&rtz(
                "<waypoint><position lat=\"95\" lon=\"2\"/></waypoint>"
            )),
            "<bytes>: waypoint 1 (line 5): its latitude 95 is outside -90 to 90"
        );
    }

    #[test]
    fn other_documents_and_versions_are_refused() {
        assert_eq!(
            err("<gpx/>"),
            "<bytes> is not an RTZ route (line 1): its root element is <gpx>, not <route>"
        );
        assert_eq!(
            err("<route xmlns=\"http://www.cirm.org/RTZ/2/0\"/>"),
            "<bytes> cannot be read (line 1): the RTZ namespace \"http://www.cirm.org/RTZ/2/0\" is not supported (RTZ 1.0 and 1.1 are)"
        );
        assert_eq!(
            err("<route xmlns=\"http://www.cirm.org/RTZ/1/0\"><routeInfo/></route>"),
            "<bytes> is not an RTZ route: it has no waypoints element"
        );
    }
}
