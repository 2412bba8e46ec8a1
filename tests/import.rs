//! End-to-end tests of the route readers: routes encroute planned and wrote with its own
//! writers read back to the same waypoints, names and cross-track distances; files as other
//! tools write them (OpenCPN's GPX with extensions and a track, an RTZ 1.1 with schedules and
//! extensions, a GeoJSON LineString with elevations) read as they mean; every malformed file
//! is refused in one sentence naming it; and no bytes make a reader panic.

use std::path::{Path, PathBuf};
use std::time::{Duration, UNIX_EPOCH};

use encroute::export::{geojson, gpx, rtz, waypoint_name, RouteMeta};
use encroute::fault::{Classify, Fault};
use encroute::grid::{Frame, NavGrid};
use encroute::import::{
    read_route, read_route_bytes, read_route_with, ImportError, ImportOptions, RouteFormat,
};
use encroute::planner::{plan, PlanOptions, Route as PlannedRoute};
use encroute::s57::LonLat;
use encroute_check::{LegGeometry, Route};
use proptest::prelude::*;

/// A route around an island on 60 × 40 cells of 0.001°, with several waypoints.
fn planned() -> PlannedRoute {
    let frame = Frame::Degrees {
        west: -76.40,
        north: 38.90,
        dlon: 0.001,
        dlat: 0.001,
    };
    let (w, h) = (60usize, 40usize);
    let mut mask = vec![false; w * h];
    for r in 12..28 {
        for c in 25..35 {
            mask[r * w + c] = true;
        }
    }
    let grid = NavGrid::from_mask(frame, w as u32, h as u32, &mask).unwrap();
    let route = plan(
        &grid,
        LonLat::new(-76.3955, 38.8795),
        LonLat::new(-76.3455, 38.8805),
        &PlanOptions::default(),
    )
    .unwrap();
    assert!(route.waypoints.len() >= 3, "{:?}", route.waypoints);
    route
}

fn meta() -> RouteMeta {
    RouteMeta::new("Round the island <test> & back")
        .with_created(UNIX_EPOCH + Duration::from_secs(1_700_000_000))
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// The positions, names and (for RTZ) XTDs read back are those written.
fn assert_same_waypoints(read: &Route, planned: &PlannedRoute) {
    let w = read.waypoints();
    assert_eq!(w.len(), planned.waypoints.len());
    for (i, (got, want)) in w.iter().zip(&planned.waypoints).enumerate() {
        // The writers write the shortest decimal that reads back to the same f64.
        assert_eq!(got.position, *want, "waypoint {}", i + 1);
        assert_eq!(got.name.as_deref(), Some(waypoint_name(i).as_str()));
    }
}

#[test]
fn gpx_written_by_encroute_reads_back() {
    let route = planned();
    let mut bytes = Vec::new();
    gpx::write_gpx(&mut bytes, &route, &meta()).unwrap();
    let read = read_route_bytes(&bytes, RouteFormat::Gpx).unwrap();
    assert_same_waypoints(&read, &route);
    assert_eq!(read.name.as_deref(), Some("Round the island <test> & back"));
    assert!(read.waypoints().iter().all(|w| w.xtd_port_m.is_none()));
}

#[test]
fn geojson_written_by_encroute_reads_back() {
    let route = planned();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("route.GeoJSON");
    geojson::write_route_file(&path, &route, &meta()).unwrap();
    let read = read_route(&path).unwrap();
    assert_same_waypoints(&read, &route);
    assert_eq!(read.name.as_deref(), Some("Round the island <test> & back"));
}

#[test]
fn rtz_written_by_encroute_reads_back_with_its_xtd() {
    let route = planned();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("Island_Round.rtz");
    rtz::write_rtz_file(&path, &route, &rtz::RtzOptions::new(50.0)).unwrap();
    let read = read_route(&path).unwrap();
    assert_same_waypoints(&read, &route);
    assert_eq!(read.name.as_deref(), Some("Island_Round"));
    let w = read.waypoints();
    assert_eq!(
        w[0].xtd_port_m, None,
        "the first waypoint has no arriving leg"
    );
    for w in &w[1..] {
        for xtd in [w.xtd_port_m.unwrap(), w.xtd_starboard_m.unwrap()] {
            // Written rounded down to 10⁻⁵ NM.
            assert!((49.98..=50.0).contains(&xtd), "{xtd}");
        }
        assert_eq!(w.leg, LegGeometry::Loxodrome);
    }
}

#[test]
fn the_format_comes_from_the_content_when_the_extension_says_nothing() {
    let route = planned();
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = Vec::new();
    rtz::write_rtz(&mut bytes, &route, "r", &rtz::RtzOptions::new(10.0)).unwrap();
    let path = write(dir.path(), "route.xml", &bytes);
    assert_eq!(
        read_route(&path).unwrap().waypoints().len(),
        route.waypoints.len()
    );
    let mut bytes = Vec::new();
    gpx::write_gpx(&mut bytes, &route, &meta()).unwrap();
    let path = write(dir.path(), "route", &bytes);
    assert_eq!(
        read_route(&path).unwrap().waypoints().len(),
        route.waypoints.len()
    );
}

/// As OpenCPN 5 writes a route and a track: its own extensions on every point, a `wpt`
/// outside the route.
const OPENCPN_GPX: &str = r#"<?xml version="1.0"?>
<gpx version="1.1" creator="OpenCPN" xmlns="http://www.topografix.com/GPX/1/1" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xmlns:opencpn="http://www.opencpn.org">
  <wpt lat="38.977000000" lon="-76.480000000">
    <name>Mark</name>
    <sym>triangle</sym>
  </wpt>
  <rte>
    <name>Annapolis approach</name>
    <extensions>
      <opencpn:guid>d9f1c1e4-0000-4000-8000-000000000001</opencpn:guid>
      <opencpn:viz>1</opencpn:viz>
      <opencpn:planned_speed>6.00</opencpn:planned_speed>
    </extensions>
    <rtept lat="38.930000000" lon="-76.400000000">
      <time>2026-05-01T12:00:00Z</time>
      <name>001</name>
      <sym>diamond</sym>
      <type>WPT</type>
      <extensions>
        <opencpn:guid>d9f1c1e4-0000-4000-8000-000000000002</opencpn:guid>
        <opencpn:name>not the name</opencpn:name>
        <opencpn:arrival_radius>0.050</opencpn:arrival_radius>
      </extensions>
    </rtept>
    <rtept lat="38.951000000" lon="-76.437000000">
      <name>Greenbury &amp; Thomas</name>
    </rtept>
    <rtept lat="38.976200000" lon="-76.476800000">
      <name><![CDATA[Harbour <inner>]]></name>
    </rtept>
  </rte>
</gpx>
"#;

#[test]
fn an_opencpn_route_with_extensions() {
    let r = read_route_bytes(OPENCPN_GPX.as_bytes(), RouteFormat::Gpx).unwrap();
    assert_eq!(r.name.as_deref(), Some("Annapolis approach"));
    let names: Vec<_> = r
        .waypoints()
        .iter()
        .map(|w| w.name.clone().unwrap())
        .collect();
    assert_eq!(names, ["001", "Greenbury & Thomas", "Harbour <inner>"]);
    assert_eq!(r.waypoints()[2].position, LonLat::new(-76.4768, 38.9762));
}

#[test]
fn a_track_is_read_when_there_is_no_route() {
    let gpx = r#"<gpx version="1.1" creator="OpenCPN" xmlns="http://www.topografix.com/GPX/1/1" xmlns:opencpn="http://www.opencpn.org">
  <metadata><name>Saturday</name></metadata>
  <trk>
    <extensions><opencpn:guid>x</opencpn:guid></extensions>
    <trkseg>
      <trkpt lat="38.90" lon="-76.40"><ele>1.5</ele><time>2026-05-02T10:00:00Z</time></trkpt>
      <trkpt lat="38.91" lon="-76.41"/>
    </trkseg>
    <trkseg>
      <trkpt lat="38.92" lon="-76.42"/>
    </trkseg>
  </trk>
</gpx>"#;
    let r = read_route_bytes(gpx.as_bytes(), RouteFormat::Gpx).unwrap();
    assert_eq!(r.name.as_deref(), Some("Saturday"));
    let lats: Vec<f64> = r.waypoints().iter().map(|w| w.position.lat).collect();
    assert_eq!(lats, [38.90, 38.91, 38.92]);
}

/// RTZ 1.1 as an ECDIS exports it: prefixed namespace, a schedule, extensions at every level,
/// waypoints whose ids are not in sailing order.
const ECDIS_RTZ: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<rtz:route xmlns:rtz="http://www.cirm.org/RTZ/1/1" xmlns:vendor="http://example.com/ecdis" version="1.1">
  <rtz:routeInfo routeName="Baltimore-Annapolis" routeAuthor="Officer" vesselName="USV 1">
    <rtz:extensions><rtz:extension manufacturer="Vendor" name="info" version="1"><vendor:note>x</vendor:note></rtz:extension></rtz:extensions>
  </rtz:routeInfo>
  <rtz:waypoints>
    <rtz:defaultWaypoint radius="0.1">
      <rtz:leg portsideXTD="0.05" starboardXTD="0.05" safetyContour="10" geometryType="Loxodrome"/>
    </rtz:defaultWaypoint>
    <rtz:waypoint id="10" name="Fort McHenry" revision="2">
      <rtz:position lat="39.2600" lon="-76.5800"/>
    </rtz:waypoint>
    <rtz:waypoint id="11" name="Key Bridge">
      <rtz:position lat="39.2170" lon="-76.5280"/>
      <rtz:leg starboardXTD="0.2" legInfo="narrow"/>
    </rtz:waypoint>
    <rtz:waypoint id="5" name="Sandy Point">
      <rtz:position lat="39.0150" lon="-76.3980"/>
      <rtz:leg portsideXTD="0.5" starboardXTD="0.5" geometryType="Orthodrome"/>
      <rtz:extensions><rtz:extension manufacturer="Vendor" name="wp"><vendor:leg portsideXTD="-9"/></rtz:extension></rtz:extensions>
    </rtz:waypoint>
  </rtz:waypoints>
  <rtz:schedules>
    <rtz:schedule id="1" name="Default">
      <rtz:calculated>
        <rtz:scheduleElement waypointId="11" etd="2026-05-01T08:00:00Z" speed="6"/>
      </rtz:calculated>
    </rtz:schedule>
  </rtz:schedules>
  <rtz:extensions><rtz:extension manufacturer="Vendor" name="route"/></rtz:extensions>
</rtz:route>
"#;

#[test]
fn an_ecdis_rtz_1_1_with_schedules_and_extensions() {
    let r = read_route_bytes(ECDIS_RTZ.as_bytes(), RouteFormat::Rtz).unwrap();
    assert_eq!(r.name.as_deref(), Some("Baltimore-Annapolis"));
    let w = r.waypoints();
    let names: Vec<_> = w.iter().map(|w| w.name.as_deref().unwrap()).collect();
    assert_eq!(names, ["Fort McHenry", "Key Bridge", "Sandy Point"]);
    assert_eq!(w[1].xtd_port_m, Some(0.05 * 1852.0));
    assert_eq!(w[1].xtd_starboard_m, Some(0.2 * 1852.0));
    assert_eq!(w[1].leg, LegGeometry::Loxodrome);
    assert_eq!(w[2].xtd_port_m, Some(0.5 * 1852.0));
    assert_eq!(w[2].leg, LegGeometry::Orthodrome);
    assert_eq!(w[2].position, LonLat::new(-76.398, 39.015));
}

#[test]
fn a_geojson_line_with_elevations() {
    let json = r##"{"type": "Feature", "id": 7, "bbox": [-76.5, 38.9, -76.4, 39.0],
        "properties": {"name": "drawn in QGIS", "stroke": "#f00"},
        "geometry": {"type": "LineString", "coordinates": [
            [-76.40, 38.93, 0.0], [-76.437, 38.951, -2.5, 99], [-76.4768, 38.9762, 0]]}}"##;
    let r = read_route_bytes(json.as_bytes(), RouteFormat::GeoJson).unwrap();
    assert_eq!(r.name.as_deref(), Some("drawn in QGIS"));
    assert_eq!(r.waypoints()[1].position, LonLat::new(-76.437, 38.951));
    assert_eq!(r.waypoints()[1].name, None);
}

/// Each malformed file, and the exact sentence it is refused with.
#[test]
fn malformed_files_are_refused_in_one_sentence_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().display().to_string();
    let two = |a: &str, b: &str| format!("<gpx><rte><rtept {a}/>\n<rtept {b}/></rte></gpx>");
    let cases: Vec<(&str, String, String)> = vec![
        ("empty.gpx", String::new(), format!("{d}/empty.gpx is empty: a route file holds at least two waypoints")),
        ("blank.rtz", " \n\t".into(), format!("{d}/blank.rtz is empty: a route file holds at least two waypoints")),
        ("empty", String::new(), format!("{d}/empty is empty: a route file holds at least two waypoints")),
        ("text.txt", "waypoints: 1, 2".into(), format!("{d}/text.txt is not a route file: its name does not end in .geojson, .json, .gpx or .rtz and its content is neither a JSON object nor XML with a gpx or route root element")),
        ("notxml.gpx", "lat,lon\n38.9,-76.4\n".into(), format!("{d}/notxml.gpx is not well-formed XML (line 3): the document has no root element")),
        ("cut.gpx", "<gpx>\n<rte>\n<rtept lat=\"1\" lon=\"2\">".into(), format!("{d}/cut.gpx is not well-formed XML (line 3): the document ends before </rtept>")),
        ("notjson.geojson", "<gpx/>".into(), format!("{d}/notjson.geojson is not well-formed JSON (line 1): expected value")),
        ("html.gpx", "<!DOCTYPE html>\n<html><body>route</body></html>".into(), format!("{d}/html.gpx is not a GPX route (line 2): its root element is <html>, not <gpx>")),
        ("gpx.rtz", "<gpx/>".into(), format!("{d}/gpx.rtz is not an RTZ route (line 1): its root element is <gpx>, not <route>")),
        ("one.gpx", "<gpx><rte><rtept lat=\"1\" lon=\"2\"/></rte></gpx>".into(), format!("{d}/one.gpx is not a usable route: a route needs at least two waypoints, this one has 1")),
        ("one.geojson", r#"{"type":"LineString","coordinates":[[1,2]]}"#.into(), format!("{d}/one.geojson is not a usable route: a route needs at least two waypoints, this one has 1")),
        ("nolat.gpx", two("lat=\"1\" lon=\"2\"", "lon=\"2\""), format!("{d}/nolat.gpx: waypoint 2 (line 2): it has no lat attribute")),
        ("badlon.gpx", two("lat=\"1\" lon=\"2,5\"", "lat=\"1\" lon=\"2\""), format!("{d}/badlon.gpx: waypoint 1 (line 1): its lon \"2,5\" is not a number")),
        ("nan.gpx", two("lat=\"1\" lon=\"2\"", "lat=\"NaN\" lon=\"2\""), format!("{d}/nan.gpx: waypoint 2 (line 2): its lat \"NaN\" is not a number")),
        ("range.gpx", two("lat=\"1\" lon=\"2\"", "lat=\"1\" lon=\"-181\""), format!("{d}/range.gpx: waypoint 2 (line 2): its longitude -181 is outside -180 to 180")),
        ("range.geojson", r#"{"type":"LineString","coordinates":[[1,2],[1,90.5]]}"#.into(), format!("{d}/range.geojson: waypoint 2: its latitude 90.5 is outside -90 to 90")),
        ("big.geojson", r#"{"type":"LineString","coordinates":[[1,2],[1e999,2]]}"#.into(), format!("{d}/big.geojson is not well-formed JSON (line 1): number out of range")),
        ("xtd.rtz", "<route xmlns=\"http://www.cirm.org/RTZ/1/0\"><waypoints>\n<waypoint id=\"1\"><position lat=\"1\" lon=\"2\"/></waypoint>\n<waypoint id=\"2\"><position lat=\"2\" lon=\"2\"/><leg portsideXTD=\"-0.01\"/></waypoint></waypoints></route>".into(), format!("{d}/xtd.rtz: waypoint 2 (line 3): its portsideXTD is -0.01 NM: a cross-track distance is 0 or more")),
        ("geom.rtz", "<route xmlns=\"http://www.cirm.org/RTZ/1/1\"><waypoints>\n<defaultWaypoint><leg geometryType=\"GreatCircle\"/></defaultWaypoint>\n<waypoint id=\"1\"><position lat=\"1\" lon=\"2\"/></waypoint>\n<waypoint id=\"2\"><position lat=\"2\" lon=\"2\"/></waypoint></waypoints></route>".into(), format!("{d}/geom.rtz: waypoint 2 (line 2): its leg geometryType \"GreatCircle\" is neither Loxodrome nor Orthodrome")),
        ("nopos.rtz", "<route><waypoints>\n<waypoint id=\"1\"><position lon=\"2\"/></waypoint></waypoints></route>".into(), format!("{d}/nopos.rtz: waypoint 1 (line 2): it has no lat attribute")),
    ];
    for (name, content, want) in cases {
        let path = write(dir.path(), name, content.as_bytes());
        let e = read_route(&path).expect_err(name);
        assert_eq!(e.to_string(), want, "{name}");
        assert_eq!(e.path(), path, "{name}");
        assert!(!e.to_string().contains('\n'), "{name}");
        assert_eq!(e.fault(), Fault::Option, "{name}");
    }
}

#[test]
fn missing_huge_and_ambiguous_files() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.gpx");
    let e = read_route(&missing).unwrap_err();
    assert!(matches!(e, ImportError::Io { .. }), "{e:?}");
    assert_eq!(e.fault(), Fault::Option);
    assert!(
        e.to_string()
            .starts_with(&format!("cannot read {}: ", missing.display())),
        "{e}"
    );

    let big = write(dir.path(), "big.gpx", &vec![b' '; 2000]);
    let e = read_route_with(&big, &ImportOptions::new().max_bytes(1000)).unwrap_err();
    assert_eq!(e.fault(), Fault::Option);
    assert_eq!(
        e.to_string(),
        format!(
            "{} is 2000 bytes, more than the 1000 bytes a route file may have",
            big.display()
        )
    );

    let two = "<gpx><trk><name>a</name><trkseg/></trk><trk><trkseg/></trk></gpx>";
    let path = write(dir.path(), "two.gpx", two.as_bytes());
    let e = read_route(&path).unwrap_err();
    assert_eq!(e.fault(), Fault::Option);
    assert_eq!(
        e.to_string(),
        format!(
            "{} holds 2 trks where one is expected; choose one by name (\"a\", (unnamed))",
            path.display()
        )
    );

    // The facade's error carries it.
    let facade: encroute::Error = e.into();
    assert!(matches!(facade, encroute::Error::Import(_)));
    assert_eq!(facade.fault(), Fault::Option);
}

/// A valid file to mutate.
fn sample(format: RouteFormat) -> &'static [u8] {
    match format {
        RouteFormat::Gpx => OPENCPN_GPX.as_bytes(),
        RouteFormat::Rtz => ECDIS_RTZ.as_bytes(),
        RouteFormat::GeoJson => br#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"name":"r"},"geometry":{"type":"LineString","coordinates":[[1,2],[3,4,5]]}},{"type":"Feature","properties":{"name":"A","index":0},"geometry":{"type":"Point","coordinates":[1,2]}}]}"#,
    }
}

fn any_format() -> impl Strategy<Value = RouteFormat> {
    prop_oneof![
        Just(RouteFormat::GeoJson),
        Just(RouteFormat::Gpx),
        Just(RouteFormat::Rtz)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512), format in any_format()) {
        let _ = read_route_bytes(&bytes, format);
        let _ = RouteFormat::sniff(&bytes);
    }

    #[test]
    fn mutated_files_never_panic(
        format in any_format(),
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8),
    ) {
        let mut bytes = sample(format).to_vec();
        for (at, byte, op) in edits {
            if bytes.is_empty() {
                break;
            }
            let i = at.index(bytes.len());
            match op {
                0 => bytes[i] = byte,
                1 => { bytes.remove(i); }
                _ => bytes.truncate(i),
            }
        }
        if let Ok(route) = read_route_bytes(&bytes, format) {
            prop_assert!(route.waypoints().len() >= 2);
        }
    }
}

#[test]
fn the_samples_read() {
    for format in [RouteFormat::GeoJson, RouteFormat::Gpx, RouteFormat::Rtz] {
        let r = read_route_bytes(sample(format), format).unwrap();
        assert!(r.waypoints().len() >= 2);
    }
    let r = read_route_bytes(sample(RouteFormat::GeoJson), RouteFormat::GeoJson).unwrap();
    assert_eq!(r.waypoints()[0].name.as_deref(), Some("A"));
}
