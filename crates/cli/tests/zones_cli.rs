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
