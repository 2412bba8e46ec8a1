//! `--turn-radius`: a route planned with wheel-over arcs writes each waypoint's radius (RTZ
//! `radius`, read back here with an XML parser; GPX and GeoJSON as properties) and passes its
//! own check along the arcs; `plan check` of an RTZ whose arc, not its corner, meets a danger
//! reports it; without a radius the files are as before.

mod common;

use std::path::Path;

use common::{json, ok, plan, MD};
use serde_json::Value;

/// From off the Bay Bridge round Thomas Point into the South River (a corner a 300 m arc
/// cannot take as the route without one does).
const FROM: &str = "38.9911,-76.3708";
const TO: &str = "38.9503,-76.5530";

fn s(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// The `radius` attribute (nautical miles) of every `waypoint` element of an RTZ document, and
/// that of its `defaultWaypoint`, read with quick-xml.
fn rtz_radii(xml: &str) -> (Option<f64>, Vec<f64>) {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut default, mut radii) = (None, Vec::new());
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let radius = || -> f64 {
                    let a = e.try_get_attribute("radius").unwrap().expect("a radius");
                    a.value.parse().unwrap()
                };
                match e.local_name().as_ref() {
                    "waypoint" => radii.push(radius()),
                    "defaultWaypoint" => default = Some(radius()),
                    _ => {}
                }
            }
            _ => {}
        }
    }
    (default, radii)
}

/// The text of every `turn_radius_m` element (encroute's GPX extension) of a GPX document.
fn gpx_radii(xml: &str) -> Vec<f64> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut inside, mut out) = (false, Vec::new());
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Start(e) => inside = e.local_name().as_ref() == "turn_radius_m",
            Event::Text(t) if inside => {
                out.push(t.xml10_content().trim().parse().unwrap());
            }
            Event::End(_) => inside = false,
            _ => {}
        }
    }
    out
}

/// `plan check --json` of `route` on US4MD81M for draft 2.5 m, UKC 0.5 m: exit code and
/// document.
fn check(route: &str, extra: &[&str]) -> (i32, Value) {
    let mut args = vec![
        "check", route, MD, "--draft", "2.5", "--ukc", "0.5", "--json",
    ];
    args.extend_from_slice(extra);
    let out = plan(&args);
    (out.status.code().unwrap_or(-1), json(&out))
}

#[test]
fn a_route_planned_with_a_turn_radius_writes_its_radii_and_passes_its_own_check() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    let (rtz, gpx, geo) = (p("r.rtz"), p("r.gpx"), p("r.geojson"));
    let out = ok(&[
        "route",
        MD,
        "--from",
        FROM,
        "--to",
        TO,
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell",
        "50",
        "--turn-radius",
        "300",
        "--rtz",
        s(&rtz),
        "--gpx",
        s(&gpx),
        "--out",
        s(&geo),
        "--json",
        "--check",
    ]);
    let doc = json(&out);
    assert_eq!(doc["check"]["clean"], true, "{}", doc["check"]);
    assert_eq!(doc["turn_radius"]["radius_m"], 300.0);
    assert!(doc["turn_radius"]["mended"].as_u64().unwrap() > 0);
    let planned: Vec<f64> = doc["waypoints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| {
            w["turn_radius_m"]
                .as_f64()
                .expect("every waypoint has its radius")
        })
        .collect();
    let n = planned.len();
    assert!(n > 3);
    assert_eq!((planned[0], planned[n - 1]), (0.0, 0.0));

    // RTZ: nautical miles rounded down to 10⁻⁵ NM, each waypoint's own.
    let (default, radii) = rtz_radii(&std::fs::read_to_string(&rtz).unwrap());
    assert_eq!(default, Some(0.16198));
    assert_eq!(radii.len(), n);
    for (nm, m) in radii.iter().zip(&planned) {
        let back = nm * 1852.0;
        assert!(back <= m + 1e-9 && m - back < 0.02, "{nm} NM for {m} m");
    }
    // GPX and GeoJSON carry the metres as they are.
    assert_eq!(gpx_radii(&std::fs::read_to_string(&gpx).unwrap()), planned);
    let collection: Value = serde_json::from_str(&std::fs::read_to_string(&geo).unwrap()).unwrap();
    let points: Vec<f64> = collection["features"].as_array().unwrap()[1..]
        .iter()
        .map(|f| f["properties"]["turn_radius_m"].as_f64().unwrap())
        .collect();
    assert_eq!(points, planned);

    // Each file read back is checked along its arcs and is clean, as the planner's check was.
    for route in [&rtz, &gpx, &geo] {
        let (code, c) = check(s(route), &[]);
        assert_eq!(code, 0, "{}: {c}", route.display());
        let turns = c["turns"].as_array().expect("the turns measured");
        assert!(!turns.is_empty());
        assert!(turns.iter().all(|t| t["severity"] == "information"), "{c}");
    }
}

#[test]
fn without_a_turn_radius_the_files_are_as_before() {
    let dir = tempfile::tempdir().unwrap();
    let (rtz, gpx) = (dir.path().join("r.rtz"), dir.path().join("r.gpx"));
    let out = ok(&[
        "route",
        MD,
        "--from",
        FROM,
        "--to",
        TO,
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell",
        "50",
        "--rtz",
        s(&rtz),
        "--gpx",
        s(&gpx),
        "--json",
    ]);
    let doc = json(&out);
    assert!(doc.get("turn_radius").is_none());
    assert!(doc["waypoints"][1].get("turn_radius_m").is_none());
    let (default, radii) = rtz_radii(&std::fs::read_to_string(&rtz).unwrap());
    assert_eq!(default, Some(0.05));
    assert!(radii.iter().all(|&r| r == 0.05));
    let gpx = std::fs::read_to_string(&gpx).unwrap();
    assert!(!gpx.contains("extensions") && !gpx.contains("urn:x-encroute"));
}

#[test]
fn plan_check_reports_a_danger_the_arc_meets_and_the_corner_does_not() {
    // A right-angle turn 124 m south-west of the wreck RCID 3754 (unknown depth): the legs
    // pass 88 m from it, outside their 30 m corridors; the arc of 300 m (0.16199 NM), which
    // cuts the corner by 124 m, runs over it.
    let dir = tempfile::tempdir().unwrap();
    let rtz = |radius: &str| {
        let path = dir.path().join(format!("t{}.rtz", radius.len()));
        let text = format!(
            r#"<?xml version="1.0"?><route xmlns="http://www.cirm.org/RTZ/1/0" version="1.0"><routeInfo routeName="t"/><waypoints>
<waypoint id="1"><position lat="38.653714" lon="-76.396852"/></waypoint>
<waypoint id="2"{radius}><position lat="38.648309" lon="-76.396852"/></waypoint>
<waypoint id="3"><position lat="38.648309" lon="-76.389951"/></waypoint>
</waypoints></route>"#
        );
        std::fs::write(&path, text).unwrap();
        path
    };
    let corner = rtz("");
    let (code, doc) = check(s(&corner), &["--clearance", "30"]);
    assert_eq!(code, 0, "{doc}");
    assert!(doc.get("turns").is_none());
    let nearest = &doc["clearance"];
    assert_eq!(
        (nearest["class"].as_str(), nearest["rcid"].as_u64()),
        (Some("WRECKS"), Some(3754))
    );
    assert!(nearest["distance_m"].as_f64().unwrap() > 80.0, "{nearest}");

    let arc = rtz(r#" radius="0.16199""#);
    let (code, doc) = check(s(&arc), &["--clearance", "30"]);
    assert_eq!(code, 7, "{doc}");
    assert_eq!(doc["clean"], false);
    let dangers: Vec<&Value> = doc["legs"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|l| l["dangers"].as_array().unwrap())
        .collect();
    assert!(!dangers.is_empty());
    for d in dangers {
        assert_eq!(
            (d["class"].as_str(), d["rcid"].as_u64()),
            (Some("WRECKS"), Some(3754))
        );
        assert_eq!(d["on_turn"], 2, "{d}");
        assert!(d["distance_m"].as_f64().unwrap() < 30.0);
    }
    let turn = &doc["turns"][0];
    assert_eq!(
        (turn["waypoint"].as_u64(), turn["severity"].as_str()),
        (Some(2), Some("information"))
    );
    assert!((turn["radius_m"].as_f64().unwrap() - 300.0).abs() < 0.1);

    // The text says where: on the arc of the turn at waypoint 2.
    let text = plan(&[
        "check",
        s(&arc),
        MD,
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--clearance",
        "30",
    ]);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(
        text.contains("WRECKS RCID 3754") && text.contains("on the arc of the turn at waypoint 2"),
        "{text}"
    );
    assert!(
        text.contains("1 turn(s) checked along their arcs (radius 300 m)"),
        "{text}"
    );

    // The vessel's --turn-radius stands for the corner's missing radius.
    let (code, doc) = check(s(&corner), &["--clearance", "30", "--turn-radius", "300"]);
    assert_eq!(code, 7, "{doc}");
    assert_eq!(doc["legs"][0]["dangers"][0]["on_turn"], 2);
}
