//! `--avoid-area` and `--within` on the real chart US4MD81M: a GeoJSON keep-out zone across
//! the main channel moves the route around it, an endpoint inside it is refused naming it, and
//! a bad zone file is a usage error naming the file and the feature.

mod common;

use std::path::Path;

use common::{fails, json, ok, MD};

const FROM: &str = "38.990,-76.370";
const TO: &str = "38.410,-76.349";
/// Across the channel at 38.70 N (west, south, east, north).
const BOX: [f64; 4] = [-76.45, 38.68, -76.37, 38.72];

fn zone_file(dir: &Path, name: &str, clearance: f64) -> String {
    let [w, s, e, n] = BOX;
    let doc = serde_json::json!({
        "type": "FeatureCollection",
        "features": [{
            "type": "Feature",
            "properties": {"name": name, "clearance": clearance},
            "geometry": {"type": "Polygon", "coordinates": [[[w, s], [e, s], [e, n], [w, n], [w, s]]]},
        }],
    });
    let path = dir.join("zone.geojson");
    std::fs::write(&path, doc.to_string()).unwrap();
    path.to_str().unwrap().to_owned()
}

fn inside_box(lat: f64, lon: f64) -> bool {
    let [w, s, e, n] = BOX;
    (w..=e).contains(&lon) && (s..=n).contains(&lat)
}

#[test]
fn a_keep_out_file_moves_the_route_and_the_report_names_it() {
    let dir = tempfile::tempdir().unwrap();
    let zone = zone_file(dir.path(), "exercise area", 200.0);
    let args = [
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
        "--avoid-area",
        &zone,
        "--json",
    ];
    let doc = json(&ok(&args));
    let pts: Vec<(f64, f64)> = doc["waypoints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| (w["lat"].as_f64().unwrap(), w["lon"].as_f64().unwrap()))
        .collect();
    assert!(pts.len() >= 2);
    assert!(
        pts.iter().all(|&(lat, lon)| !inside_box(lat, lon)),
        "{pts:?}"
    );
    let zones = &doc["zones"]["avoid"][0];
    assert_eq!(zones["name"], "exercise area");
    assert_eq!(zones["clearance_m"], 200.0);
    assert!(zones["blocked_cells"].as_u64().unwrap() > 1000, "{zones}");

    let text = String::from_utf8(ok(&args[..args.len() - 1]).stdout).unwrap();
    assert!(
        text.contains("keep-out zone 'exercise area' (200 m clearance): "),
        "{text}"
    );
    let err = fails(
        &[
            "route",
            MD,
            "--from",
            "38.70,-76.40",
            "--to",
            TO,
            "--draft",
            "2.5",
            "--cell",
            "50",
            "--avoid-area",
            &zone,
            "-q",
        ],
        5,
    );
    assert!(
        err.contains("start 38.7000 N 76.4000 W lies in keep-out zone 'exercise area'"),
        "{err}"
    );
}

#[test]
fn bad_zone_files_are_usage_errors_naming_file_and_feature() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.geojson");
    std::fs::write(
        &bad,
        r#"{"type": "FeatureCollection", "features": [
            {"type": "Feature", "properties": {"name": "a"}, "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}},
            {"type": "Feature", "properties": {"name": "b"}, "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}}]}"#,
    )
    .unwrap();
    let b = bad.to_str().unwrap();
    for sub in [
        vec!["grid", MD, "--draft", "2", "--avoid-area", b],
        vec![
            "route", MD, "--from", FROM, "--to", TO, "--draft", "2", "--within", b,
        ],
        vec!["info", MD, "--avoid-area", b],
    ] {
        let err = fails(&sub, 2);
        assert_eq!(
            err,
            format!("plan: error: {b}, feature 2: 'b': its geometry is a LineString, not a Polygon or MultiPolygon")
        );
    }
}

#[test]
fn plan_info_says_whether_a_zone_lies_on_the_charts() {
    let dir = tempfile::tempdir().unwrap();
    let zone = zone_file(dir.path(), "exercise area", 0.0);
    let far = dir.path().join("far.geojson");
    std::fs::write(
        &far,
        r#"{"type": "Polygon", "coordinates": [[[10, 10], [11, 10], [11, 11]]]}"#,
    )
    .unwrap();
    let out = ok(&[
        "info",
        MD,
        "--avoid-area",
        &zone,
        "--within",
        far.to_str().unwrap(),
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("keep-out zone 'exercise area': on the charts"),
        "{text}"
    );
    assert!(
        text.contains("keep-in zone 'far': outside the charts' extent: it changes nothing on them"),
        "{text}"
    );
}

/// The route planned with the keep-out zone passes `plan check` given the same zone; the
/// route planned without it, checked with it, enters it and fails naming it; a keep-in zone
/// that holds only the start of the route fails where the route leaves it.
#[test]
fn plan_check_finds_the_zones_a_route_breaks() {
    let dir = tempfile::tempdir().unwrap();
    let zone = zone_file(dir.path(), "exercise area", 200.0);
    let route = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name).display().to_string();
        let mut args = vec![
            "route", MD, "--from", FROM, "--to", TO, "--draft", "2.5", "--ukc", "0.5", "--cell",
            "50", "--gpx", &out, "-q",
        ];
        args.extend_from_slice(extra);
        ok(&args);
        out
    };
    let around = route("around.gpx", &["--avoid-area", &zone]);
    let through = route("through.gpx", &[]);
    let check = |gpx: &str, zone_args: &[&str]| {
        let mut args = vec![
            "check", gpx, MD, "--draft", "2.5", "--ukc", "0.5", "--rules", "--json",
        ];
        args.extend_from_slice(zone_args);
        let out = common::plan(&args);
        (out.status.code(), json(&out))
    };

    let (code, doc) = check(&around, &["--avoid-area", &zone]);
    assert_eq!(code, Some(0), "{doc}");
    assert!(doc["findings"]
        .as_array()
        .unwrap()
        .iter()
        .all(|f| f["kind"] != "zone"));

    let (code, doc) = check(&through, &["--avoid-area", &zone]);
    assert_eq!(code, Some(7));
    let zones: Vec<&serde_json::Value> = doc["legs"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|l| l["zones"].as_array().unwrap())
        .collect();
    assert!(!zones.is_empty(), "{doc}");
    assert!(zones.iter().any(|z| z["crossed"] == true
        && z["what"] == "enters keep-out zone 'exercise area'"
        && z["kind"] == "keep-out"));
    // Where it enters lies on the zone's edge (or within it).
    let [w, s, e, n] = BOX;
    for z in &zones {
        let (lat, lon) = (
            z["on_leg"]["lat"].as_f64().unwrap(),
            z["on_leg"]["lon"].as_f64().unwrap(),
        );
        let grow = 0.003; // the 200 m clearance, in degrees
        assert!(
            (w - grow..=e + grow).contains(&lon) && (s - grow..=n + grow).contains(&lat),
            "{z}"
        );
    }
    let text = String::from_utf8(
        common::plan(&[
            "check",
            &through,
            MD,
            "--draft",
            "2.5",
            "--ukc",
            "0.5",
            "--avoid-area",
            &zone,
        ])
        .stdout,
    )
    .unwrap();
    assert!(
        text.contains("DANGER  enters keep-out zone 'exercise area' at "),
        "{text}"
    );
    assert!(text.contains("zone(s) broken"), "{text}");

    // A keep-in zone north of 38.70 N holds the start only: the route leaves it.
    let north = dir.path().join("north.geojson");
    std::fs::write(
        &north,
        r#"{"type": "Feature", "properties": {"name": "upper bay"}, "geometry": {"type": "Polygon",
            "coordinates": [[[-76.6, 38.70], [-76.1, 38.70], [-76.1, 39.1], [-76.6, 39.1], [-76.6, 38.70]]]}}"#,
    )
    .unwrap();
    let (code, doc) = check(&through, &["--within", north.to_str().unwrap()]);
    assert_eq!(code, Some(7));
    let left: Vec<&serde_json::Value> = doc["findings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["kind"] == "zone")
        .collect();
    assert!(
        left.iter().any(
            |f| f["what"] == "leaves the keep-in zones across the edge of 'upper bay'"
                && (f["lat"].as_f64().unwrap() - 38.70).abs() < 1e-6
        ),
        "{left:?}"
    );
    // Every leg after the one that leaves starts outside.
    assert!(
        left.iter()
            .any(|f| f["what"] == "starts outside every keep-in zone"),
        "{left:?}"
    );
}
