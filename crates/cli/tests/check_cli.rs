//! `plan check`: routes in GeoJSON, GPX and RTZ against the real charts, the exit codes, and
//! bad route files.

mod common;

use std::path::Path;

use common::{fails, json, plan, MD};
use serde_json::Value;

const MD1: &str = "tests/data/noaa-cells/US5MD1MC/US5MD1MC.000";

/// The same route written in each format the check reads.
fn files(dir: &Path, pts: &[(f64, f64)]) -> Vec<String> {
    let coords: Vec<String> = pts
        .iter()
        .map(|(lat, lon)| format!("[{lon}, {lat}]"))
        .collect();
    let geojson = format!(
        r#"{{"type": "Feature", "properties": {{}}, "geometry": {{"type": "LineString", "coordinates": [{}]}}}}"#,
        coords.join(", ")
    );
    let rtepts: String = pts
        .iter()
        .map(|(lat, lon)| format!(r#"<rtept lat="{lat}" lon="{lon}"/>"#))
        .collect();
    let gpx = format!(
        r#"<?xml version="1.0"?><gpx version="1.1" creator="t" xmlns="http://www.topografix.com/GPX/1/1"><rte><name>t</name>{rtepts}</rte></gpx>"#
    );
    let wps: String = pts
        .iter()
        .enumerate()
        .map(|(i, (lat, lon))| {
            format!(
                r#"<waypoint id="{}"><position lat="{lat}" lon="{lon}"/></waypoint>"#,
                i + 1
            )
        })
        .collect();
    let rtz = format!(
        r#"<?xml version="1.0"?><route xmlns="http://www.cirm.org/RTZ/1/0" version="1.0"><routeInfo routeName="t"/><waypoints>{wps}</waypoints></route>"#
    );
    [("t.geojson", geojson), ("t.gpx", gpx), ("t.rtz", rtz)]
        .into_iter()
        .map(|(name, text)| {
            let path = dir.join(name);
            std::fs::write(&path, text).unwrap();
            path.display().to_string()
        })
        .collect()
}

/// `plan check --json` of `route` on `charts` for a 2.5 m draft, 0.5 m UKC, 30 m clearance:
/// the exit code and the document.
fn check(route: &str, charts: &[&str], extra: &[&str]) -> (i32, Value) {
    let mut args = vec!["check", route];
    args.extend_from_slice(charts);
    args.extend_from_slice(&[
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--clearance",
        "30",
        "--json",
    ]);
    args.extend_from_slice(extra);
    let out = plan(&args);
    (out.status.code().unwrap_or(-1), json(&out))
}

fn dangers(doc: &Value) -> Vec<(String, u64, String, bool)> {
    doc["legs"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|l| l["dangers"].as_array().unwrap().clone())
        .map(|d| {
            (
                d["class"].as_str().unwrap().to_string(),
                d["rcid"].as_u64().unwrap(),
                d["cell"].as_str().unwrap().to_string(),
                d["crossed"].as_bool().unwrap(),
            )
        })
        .collect()
}

/// A route's (lat, lon) points and the danger expected: class, RCID, crossed.
type Case<'a> = (&'a [(f64, f64)], Option<(&'a str, u64, bool)>);

#[test]
fn land_shoal_wreck_and_clean_routes_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [Case<'_>; 4] = [
        // Across Kent Island.
        (
            &[(38.98, -76.36), (38.98, -76.30)],
            Some(("LNDARE", 5096, true)),
        ),
        // Into a depth area of DRVAL1 1.8 m, shallower than the 3 m safety depth.
        (
            &[(38.60, -76.42), (38.60, -76.40)],
            Some(("DEPARE", 4302, true)),
        ),
        // 19 m east of a wreck of unknown depth: inside the 30 m corridor.
        (
            &[(38.644102, -76.395619), (38.654102, -76.395619)],
            Some(("WRECKS", 3754, false)),
        ),
        (&[(38.85, -76.40), (38.90, -76.40)], None),
    ];
    for (pts, expected) in cases {
        for route in files(dir.path(), pts) {
            let (code, doc) = check(&route, &[MD], &[]);
            let found = dangers(&doc);
            match expected {
                Some((class, rcid, crossed)) => {
                    assert_eq!(code, 7, "{route}: {doc}");
                    assert_eq!(doc["clean"], false);
                    assert!(
                        found.contains(&(class.into(), rcid, "US4MD81M".into(), crossed)),
                        "{route}: {found:?}"
                    );
                }
                None => {
                    assert_eq!(code, 0, "{route}: {doc}");
                    assert!(
                        found.is_empty() && doc["clean"] == true,
                        "{route}: {found:?}"
                    );
                    let cell = &doc["legs"][0]["coverage"][0]["cell"];
                    assert_eq!(
                        (cell["name"].as_str(), cell["scale"].as_u64()),
                        (Some("US4MD81M"), Some(80_000))
                    );
                    assert!(doc["clearance"]["distance_m"].as_f64().unwrap() > 30.0);
                }
            }
        }
    }
}

#[test]
fn a_planned_harbour_route_is_clean_and_its_true_clearance_is_the_vector_one() {
    let dir = tempfile::tempdir().unwrap();
    let gpx = dir.path().join("annapolis.gpx");
    let rtz = dir.path().join("annapolis.rtz");
    let planned = plan(&[
        "route",
        MD,
        MD1,
        "--from",
        "38.930,-76.400",
        "--to",
        "38.9762,-76.4768",
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--clearance",
        "30",
        "--cell",
        "10",
        "--gpx",
        gpx.to_str().unwrap(),
        "--rtz",
        rtz.to_str().unwrap(),
        "-q",
    ]);
    assert!(planned.status.success(), "{planned:?}");
    for route in [&gpx, &rtz] {
        let (code, doc) = check(route.to_str().unwrap(), &[MD, MD1], &[]);
        assert_eq!(code, 0, "{doc}");
        let c = &doc["clearance"];
        // The nearest danger of the governing charts, on their geometry: about 56.3 m (GDAL's
        // geometry gives 56.3 m), never less than the 30 m the route was planned to keep.
        let metres = c["distance_m"].as_f64().unwrap();
        assert!((55.3..57.3).contains(&metres) && metres >= 30.0, "{c}");
        assert_eq!(
            (c["class"].as_str(), c["cell"].as_str()),
            (Some("DEPARE"), Some("US5MD1MC"))
        );
        // Every chart's dangers everywhere: the band-4 cell's drying depth area under the
        // harbour cell's coverage is crossed.
        let (code, doc) = check(route.to_str().unwrap(), &[MD, MD1], &["--overlap", "union"]);
        assert_eq!(code, 7);
        assert!(dangers(&doc).contains(&("DEPARE".into(), 3870, "US4MD81M".into(), true)));
    }
}

#[test]
fn bad_route_files_are_refused_in_one_sentence() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let cases = [
        write("empty.gpx", ""),
        write("bad.rtz", "<route><waypoints><waypoint"),
        write(
            "one.geojson",
            r#"{"type": "LineString", "coordinates": [[-76.4, 38.9]]}"#,
        ),
        dir.path().join("missing.gpx").display().to_string(),
    ];
    for route in &cases {
        let line = fails(&["check", route, MD, "--draft", "2.5"], 2);
        assert!(
            line.contains(Path::new(route).file_name().unwrap().to_str().unwrap()),
            "{line}"
        );
    }
    // A route outside every chart is checked, and every leg of it is reported uncovered.
    let far = write(
        "far.geojson",
        r#"{"type": "LineString", "coordinates": [[10, 10], [10.1, 10.1]]}"#,
    );
    let (code, doc) = check(&far, &[MD], &[]);
    assert_eq!(code, 7);
    assert!(doc["legs"][0]["coverage"][0]["cell"].is_null(), "{doc}");
}

#[test]
fn under_the_bay_bridge_the_vertical_clearance_is_reported_and_strict_fails_on_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let pts = [(38.9975, -76.3819), (38.9915, -76.3819)];
    let route = files(dir.path(), &pts).remove(0);
    let overhead = |doc: &Value| -> Vec<(u64, Option<f64>, String)> {
        doc["legs"][0]["overhead"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| {
                (
                    o["rcid"].as_u64().unwrap(),
                    o["margin_m"].as_f64(),
                    o["severity"].as_str().unwrap().to_string(),
                )
            })
            .collect()
    };
    // No air draft: both spans listed as warnings; the route is clean unless --strict.
    let (code, doc) = check(&route, &[MD], &[]);
    assert_eq!(
        (code, doc["severity"].as_str()),
        (0, Some("warning")),
        "{doc}"
    );
    assert_eq!(
        overhead(&doc),
        [
            (3223, None, "warning".into()),
            (3227, None, "warning".into())
        ]
    );
    let (code, _) = check(&route, &[MD], &["--strict"]);
    assert_eq!(code, 7);
    // 20 m of air draft passes 35.4 m below the span: nothing to warn of, --strict passes.
    let (code, doc) = check(&route, &[MD], &["--air-draft", "20", "--strict"]);
    assert_eq!(
        (code, doc["severity"].as_str()),
        (0, Some("information")),
        "{doc}"
    );
    let margins: Vec<f64> = overhead(&doc).iter().map(|o| o.1.unwrap()).collect();
    assert!(
        margins.iter().all(|m| (m - 35.4).abs() < 1e-9),
        "{margins:?}"
    );
    // 60 m does not pass: a danger, exit 7, and the crossing named in the flat findings.
    let (code, doc) = check(&route, &[MD], &["--air-draft", "60"]);
    assert_eq!(code, 7);
    assert!(dangers(&doc).contains(&("BRIDGE".into(), 3223, "US4MD81M".into(), true)));
    let kinds: Vec<&str> = doc["findings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["kind"].as_str().unwrap())
        .collect();
    assert!(
        kinds.contains(&"overhead") && kinds.contains(&"danger"),
        "{kinds:?}"
    );
    // The text names the clearance and the margin.
    let text = plan(&["check", &route, MD, "--draft", "2.5", "--air-draft", "60"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("BRIDGE RCID 3223 in US4MD81M")
            && text.contains("vertical clearance VERCLR 55.4 m, 4.6 m BELOW the air draft 60 m"),
        "{text}"
    );
    assert!(text.contains("US4MD81M (band 4, 1:80,000,"), "{text}");
}

#[test]
fn a_pile_only_the_band_4_cell_charts_is_listed_for_review_by_check_and_info() {
    let dir = tempfile::tempdir().unwrap();
    // 20 m east of US4MD81M's PILPNT 7437 (38.94830 N 76.46150 W), under US5MD1MC.
    let info = plan(&["info", MD, MD1, "--draft", "2.5", "--ukc", "0.5", "--json"]);
    assert!(info.status.success(), "{info:?}");
    let info = json(&info);
    let unmatched = &info["unmatched"];
    assert_eq!(unmatched["count"], 2, "{unmatched}");
    let pile = unmatched["list"]
        .as_array()
        .unwrap()
        .iter()
        .find(|u| u["rcid"] == 7437)
        .unwrap();
    assert_eq!(
        (
            pile["class"].as_str(),
            pile["cell"].as_str(),
            pile["under"].as_str()
        ),
        (Some("PILPNT"), Some("US4MD81M"), Some("US5MD1MC"))
    );
    let (lat, lon) = (
        pile["position"]["lat"].as_f64().unwrap(),
        pile["position"]["lon"].as_f64().unwrap(),
    );
    let east = 20.0 / (111_320.0 * lat.to_radians().cos());
    let route = files(
        dir.path(),
        &[(lat - 0.002, lon + east), (lat + 0.002, lon + east)],
    );
    for route in &route {
        let (code, doc) = check(route, &[MD, MD1], &[]);
        let review = doc["legs"][0]["review"].as_array().unwrap();
        let r = review.iter().find(|r| r["rcid"] == 7437).unwrap();
        assert_eq!(
            (r["under"].as_str(), r["side"].as_str()),
            (Some("US5MD1MC"), Some("port"))
        );
        assert!(
            (r["distance_m"].as_f64().unwrap() - 20.0).abs() < 0.5,
            "{r}"
        );
        // A warning: exit 0 unless --strict, or a dangers of its own on the way.
        assert_eq!(code, if dangers(&doc).is_empty() { 0 } else { 7 }, "{doc}");
        let (strict, _) = check(route, &[MD, MD1], &["--strict"]);
        assert_eq!(strict, 7);
        // A wide matching distance finds the harbour cell's own piles: nothing to review.
        let (_, wide) = check(route, &[MD, MD1], &["--reconcile-distance", "20000"]);
        assert!(wide["legs"][0]["review"].as_array().unwrap().is_empty());
    }
    let text = plan(&["info", MD, MD1, "--draft", "2.5", "--ukc", "0.5"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("unmatched dangers: 2 (1 PILPNT, 1 SOUNDG)")
            && text.contains(
                "PILPNT RCID 7437 in US4MD81M at 38.9483 N 76.4615 W, under US5MD1MC: pile"
            ),
        "{text}"
    );
    let bad = fails(
        &["info", MD, "--draft", "2.5", "--reconcile-distance=-3"],
        2,
    );
    assert!(bad.contains("reconcile-distance"), "{bad}");
}

#[test]
fn plan_route_check_prints_the_check_and_puts_it_in_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.geojson");
    let args = [
        "route",
        MD,
        "--from",
        "38.9975,-76.3819",
        "--to",
        "38.9915,-76.3819",
        "--draft",
        "2.5",
        "--clearance",
        "30",
        "--air-draft",
        "20",
        "--check",
        "--out",
        out.to_str().unwrap(),
    ];
    let text = plan(&args);
    assert!(text.status.success(), "{text:?}");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("leg 1 ")
            && text.contains("BRIDGE RCID 3223 in US4MD81M")
            && text.contains("clean: no danger in any leg's corridor"),
        "{text}"
    );
    assert!(out.exists());
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let doc = json(&plan(&with_json));
    assert_eq!(doc["check"]["clean"], true, "{doc}");
    assert_eq!(doc["check"]["legs"][0]["overhead"][0]["rcid"], 3223);
    // Without --check the JSON has no "check".
    let doc = json(&plan(
        &with_json[..with_json.len() - 4]
            .iter()
            .copied()
            .chain(["--json"])
            .collect::<Vec<_>>(),
    ));
    assert!(doc.get("check").is_none(), "{doc}");
}
