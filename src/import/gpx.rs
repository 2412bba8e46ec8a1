//! Routes from GPX 1.0 and 1.1 (namespaces `http://www.topografix.com/GPX/1/0` and
//! `http://www.topografix.com/GPX/1/1`, or none), as chartplotters, OpenCPN and handheld GPS
//! units write them and as [`crate::export::gpx`] writes them.
//!
//! What is read:
//! - the route: the file's one `rte` with its `rtept`s; a file without `rte` gives its one
//!   `trk`, the `trkpt`s of all its `trkseg`s in order;
//! - each point's `lat` and `lon` attributes (decimal degrees, WGS-84) and its `name`;
//! - the route's name: the `rte` or `trk` `name`, else the file's (`metadata/name` in 1.1,
//!   `name` in 1.0).
//!
//! A file with several `rte` (or, without `rte`, several `trk`) is refused, listing their
//! names, unless [`ImportOptions::route_name`](super::ImportOptions::route_name) names one.
//! GPX says nothing of leg geometry or cross-track distance: legs are loxodromes and the
//! corridor is the check's default.
//!
//! - a point's turn radius in metres, `extensions/turn_radius_m` in the namespace
//!   [`ENCROUTE_GPX_NAMESPACE`] (as [`crate::export::gpx`] writes it for a route planned with a
//!   turn radius): the check measures the arc of that radius instead of the corner.
//!
//! What is ignored: `wpt` (waypoints that are not on a route), every other element of a
//! point or a route (`ele`, `time`, `sym`, `desc`, `link`, …) and of `extensions`, with any
//! element in another namespace, whatever it holds.

use encroute_check::{Route, Waypoint};

use crate::export::gpx::ENCROUTE_GPX_NAMESPACE;

use super::xml::{Doc, Element, Item};
use super::{
    check_position, non_empty, number, route, select, ImportError, RouteFormat, WaypointProblem,
};

/// The GPX 1.0 namespace.
pub const GPX_1_0_NAMESPACE: &str = "http://www.topografix.com/GPX/1/0";

/// The GPX 1.1 namespace (the one [`crate::export::gpx`] writes).
pub const GPX_1_1_NAMESPACE: &str = crate::export::gpx::GPX_NAMESPACE;

const FORMAT: RouteFormat = RouteFormat::Gpx;

/// Where the reader is in the document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ctx {
    Gpx,
    Metadata,
    Rte,
    Trk,
    Trkseg,
    Point,
    /// A point's `extensions`.
    Extensions,
    /// Its `turn_radius_m` in encroute's namespace.
    Radius,
    /// A `name` whose text is the file's, the route's or the point's name.
    Name(Owner),
    /// Anything else, with all it holds.
    Other,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Owner {
    File,
    Route,
    Point,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Rte,
    Trk,
}

/// A point as written: its coordinates still text, checked only once its route is chosen.
#[derive(Debug)]
struct RawPoint {
    lat: Option<String>,
    lon: Option<String>,
    line: u64,
    name: String,
    /// The text of its `turn_radius_m`, if it has one.
    radius: Option<String>,
}

#[derive(Debug)]
struct RawRoute {
    kind: Kind,
    name: String,
    points: Vec<RawPoint>,
}

/// Reads the route of a GPX document (see the [module docs](self)); `wanted` chooses a route
/// by name.
pub(super) fn read(bytes: &[u8], wanted: Option<&str>) -> Result<Route, ImportError> {
    let (mut doc, root) = Doc::with_root(bytes, FORMAT, "gpx")?;
    let ns = root.ns.clone();
    match ns.as_deref() {
        None | Some(GPX_1_0_NAMESPACE | GPX_1_1_NAMESPACE) => {}
        Some(other) => {
            return Err(ImportError::not_a_route(
                FORMAT,
                Some(root.line),
                format!("its root element <gpx> is in namespace {other:?}, not GPX 1.0's or 1.1's"),
            ))
        }
    }

    let mut stack = vec![Ctx::Gpx];
    let mut file_name = String::new();
    let mut routes: Vec<RawRoute> = Vec::new();
    loop {
        match doc.next()? {
            Item::Open(e) => {
                let parent = stack.last().copied().unwrap_or(Ctx::Other);
                let ctx = if e.ns == ns {
                    child(parent, &e.local)
                } else if parent == Ctx::Extensions
                    && e.ns.as_deref() == Some(ENCROUTE_GPX_NAMESPACE)
                    && e.local == "turn_radius_m"
                {
                    Ctx::Radius
                } else {
                    Ctx::Other
                };
                match ctx {
                    Ctx::Rte | Ctx::Trk => routes.push(RawRoute {
                        kind: if ctx == Ctx::Rte {
                            Kind::Rte
                        } else {
                            Kind::Trk
                        },
                        name: String::new(),
                        points: Vec::new(),
                    }),
                    Ctx::Point => {
                        if let Some(r) = routes.last_mut() {
                            r.points.push(raw_point(&e));
                        }
                    }
                    _ => {}
                }
                stack.push(ctx);
            }
            Item::Text(t) => {
                let target = match stack.last() {
                    Some(Ctx::Name(Owner::File)) => Some(&mut file_name),
                    Some(Ctx::Name(Owner::Route)) => routes.last_mut().map(|r| &mut r.name),
                    Some(Ctx::Name(Owner::Point)) => routes
                        .last_mut()
                        .and_then(|r| r.points.last_mut())
                        .map(|p| &mut p.name),
                    Some(Ctx::Radius) => routes
                        .last_mut()
                        .and_then(|r| r.points.last_mut())
                        .map(|p| p.radius.get_or_insert_with(String::new)),
                    _ => None,
                };
                if let Some(target) = target {
                    target.push_str(&t);
                }
            }
            Item::Close => {
                stack.pop();
            }
            Item::Done => break,
        }
    }

    let rte = routes.iter().filter(|r| r.kind == Kind::Rte).count();
    let (kind, label) = if rte > 0 {
        (Kind::Rte, "rte")
    } else {
        (Kind::Trk, "trk")
    };
    let candidates: Vec<(Option<String>, RawRoute)> = routes
        .into_iter()
        .filter(|r| r.kind == kind)
        .map(|r| (non_empty(&r.name), r))
        .collect();
    if candidates.is_empty() {
        return Err(ImportError::not_a_route(
            FORMAT,
            None,
            "it has neither a route (rte) nor a track (trk)",
        ));
    }
    let (name, chosen) = select(candidates, wanted, label)?;
    let mut waypoints = Vec::with_capacity(chosen.points.len());
    for (i, p) in chosen.points.iter().enumerate() {
        let at = |problem| ImportError::waypoint(FORMAT, i + 1, Some(p.line), problem);
        let lat = p
            .lat
            .as_deref()
            .ok_or(WaypointProblem::Missing("lat attribute"));
        let lon = p
            .lon
            .as_deref()
            .ok_or(WaypointProblem::Missing("lon attribute"));
        let lat = lat.and_then(|t| number(t, "lat")).map_err(at)?;
        let lon = lon.and_then(|t| number(t, "lon")).map_err(at)?;
        let mut w = Waypoint::at(check_position(lon, lat).map_err(at)?);
        w.name = non_empty(&p.name);
        w.radius_m = p
            .radius
            .as_deref()
            .map(|t| number(t, "turn_radius_m"))
            .transpose()
            .map_err(at)?;
        waypoints.push(w);
    }
    route(name.or_else(|| non_empty(&file_name)), waypoints)
}

/// What an element named `local` in the GPX namespace is inside `parent`.
fn child(parent: Ctx, local: &str) -> Ctx {
    match (parent, local) {
        (Ctx::Gpx, "metadata") => Ctx::Metadata,
        (Ctx::Gpx, "rte") => Ctx::Rte,
        (Ctx::Gpx, "trk") => Ctx::Trk,
        (Ctx::Trk, "trkseg") => Ctx::Trkseg,
        (Ctx::Rte, "rtept") | (Ctx::Trkseg, "trkpt") => Ctx::Point,
        // GPX 1.0 names the file in gpx/name, 1.1 in metadata/name.
        (Ctx::Gpx | Ctx::Metadata, "name") => Ctx::Name(Owner::File),
        (Ctx::Rte | Ctx::Trk, "name") => Ctx::Name(Owner::Route),
        (Ctx::Point, "name") => Ctx::Name(Owner::Point),
        (Ctx::Point, "extensions") => Ctx::Extensions,
        _ => Ctx::Other,
    }
}

fn raw_point(e: &Element) -> RawPoint {
    RawPoint {
        lat: e.attr("lat").map(str::to_owned),
        lon: e.attr("lon").map(str::to_owned),
        line: e.line,
        name: String::new(),
        radius: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::{read_route_bytes, read_route_bytes_with, ImportOptions};

    fn read_str(s: &str) -> Result<Route, ImportError> {
        read_route_bytes(s.as_bytes(), RouteFormat::Gpx)
    }

    fn err(s: &str) -> String {
        read_str(s).unwrap_err().to_string()
    }

    const TWO_ROUTES: &str = r#"<gpx xmlns="http://www.topografix.com/GPX/1/1">
<rte><name>North</name><rtept lat="1" lon="2"/><rtept lat="3" lon="4"/></rte>
<rte><name>South</name><rtept lat="-1" lon="2"/><rtept lat="-3" lon="4"/></rte>
</gpx>"#;

    #[test]
    fn a_gpx_1_0_route_without_namespace_prefix_tricks() {
        let r = read_str(
            r#"<?xml version="1.0"?>
<gpx version="1.0" xmlns="http://www.topografix.com/GPX/1/0"><name>File</name>
  <wpt lat="9" lon="9"><name>not on the route</name></wpt>
  <rte><rtept lat="38.9" lon="-76.4"><name> A </name><ele>0</ele></rtept>
       <rtept lat="38.8" lon="-76.3"><x:name xmlns:x="other">ignored</x:name></rtept></rte>
</gpx>"#,
        )
        .unwrap();
        assert_eq!(r.name.as_deref(), Some("File"));
        let w = r.waypoints();
        assert_eq!(w.len(), 2);
        assert_eq!(w[0].name.as_deref(), Some("A"));
        assert_eq!(w[1].name, None);
        assert_eq!((w[1].position.lon, w[1].position.lat), (-76.3, 38.8));
    }

    #[test]
    fn turn_radii_are_read_from_encroutes_extension_only() {
        let r = read_str(
            r#"<gpx xmlns="http://www.topografix.com/GPX/1/1" xmlns:e="urn:x-encroute:gpx:1" xmlns:o="other">
<rte><rtept lat="1" lon="2"><extensions><e:turn_radius_m>0</e:turn_radius_m></extensions></rtept>
<rtept lat="1.5" lon="2"><extensions><o:turn_radius_m>5</o:turn_radius_m><e:turn_radius_m> 250.5 </e:turn_radius_m></extensions></rtept>
<rtept lat="2" lon="2"><e:turn_radius_m>9</e:turn_radius_m></rtept></rte></gpx>"#,
        )
        .unwrap();
        let radii: Vec<Option<f64>> = r.waypoints().iter().map(|w| w.radius_m).collect();
        assert_eq!(radii, [Some(0.0), Some(250.5), None]);
        let bad = "<gpx xmlns:e=\"urn:x-encroute:gpx:1\"><rte><rtept lat=\"1\" lon=\"2\"/><rtept lat=\"2\" lon=\"2\"><extensions><e:turn_radius_m>-3</e:turn_radius_m></extensions></rtept></rte></gpx>";
        assert_eq!(
            err(bad),
            "<bytes> is not a usable route: waypoint 2 has a turn radius of -3 m: it must be a finite number of 0 or more"
        );
    }

    #[test]
    fn several_routes_are_refused_unless_one_is_chosen() {
        assert_eq!(
            err(TWO_ROUTES),
            "<bytes> holds 2 rtes where one is expected; choose one by name (\"North\", \"South\")"
        );
        let options = ImportOptions::new().route_name("South");
        let r = read_route_bytes_with(TWO_ROUTES.as_bytes(), RouteFormat::Gpx, &options).unwrap();
        assert_eq!(r.waypoints()[1].position.lat, -3.0);
        let options = ImportOptions::new().route_name("East");
        let e = read_route_bytes_with(TWO_ROUTES.as_bytes(), RouteFormat::Gpx, &options);
        assert_eq!(
            e.unwrap_err().to_string(),
            "<bytes> has no route named \"East\" (its routes are \"North\", \"South\")"
        );
    }

    #[test]
    fn bad_points_name_their_number_and_line() {
        assert_eq!(
            err("<gpx>\n<rte>\n<rtept lat=\"1\" lon=\"2\"/>\n<rtept lon=\"2\"/></rte></gpx>"),
            "<bytes>: waypoint 2 (line 4): it has no lat attribute"
        );
        assert_eq!(
            err("<gpx><rte><rtept lat=\"NaN\" lon=\"2\"/><rtept lat=\"1\" lon=\"2\"/></rte></gpx>"),
            "<bytes>: waypoint 1 (line 1): its lat \"NaN\" is not a number"
        );
        assert_eq!(
            err("<gpx><rte><rtept lat=\"1\" lon=\"200\"/><rtept lat=\"1\" lon=\"2\"/></rte></gpx>"),
            "<bytes>: waypoint 1 (line 1): its longitude 200 is outside -180 to 180"
        );
        assert_eq!(
            err("<gpx><rte><rtept lat=\"1\" lon=\"2\"/></rte></gpx>"),
            "<bytes> is not a usable route: a route needs at least two waypoints, this one has 1"
        );
    }

    #[test]
    fn other_documents_are_not_gpx_routes() {
        assert_eq!(
            err("<html><body/></html>"),
            "<bytes> is not a GPX route (line 1): its root element is <html>, not <gpx>"
        );
        assert_eq!(
            err("<gpx xmlns=\"http://example.com/gpx\"/>"),
            "<bytes> is not a GPX route (line 1): its root element <gpx> is in namespace \"http://example.com/gpx\", not GPX 1.0's or 1.1's"
        );
        assert_eq!(
            err("<gpx><wpt lat=\"1\" lon=\"2\"/></gpx>"),
            "<bytes> is not a GPX route: it has neither a route (rte) nor a track (trk)"
        );
        assert_eq!(
            err("{\"type\": \"LineString\"}"),
            "<bytes> is not well-formed XML (line 1): the document has no root element"
        );
    }
}
