//! End-to-end tests of `plan route --algorithm fast` and of several `--from` to one `--to` on
//! the real chart US4MD81M: the fast search's cost is the weighted Dijkstra's, the routes read
//! off one field cost what each start's own search costs, their files are numbered and all
//! written or none, and a start that cannot be used is named.

mod common;

use std::path::Path;
use std::process::Command;

use serde_json::Value;

use common::{fails, files_in, json, ok, workspace_root, MD};

/// The README's pair: off the Bay Bridge to the chart's southern edge.
const FROM: &str = "38.990,-76.370";
const TO: &str = "38.410,-76.349";
/// Two more starts in the bay's main stem.
const MID: &str = "38.700,-76.420";
const SOUTH: &str = "38.550,-76.400";
/// On land (the Eastern Shore by Kent Island).
const LAND: &str = "38.93,-76.30";

fn s(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// `plan route` on US4MD81M at 100 m cells (one grid, not the portfolio) from every start
/// to [`TO`], with `extra` options, `--json -q`.
fn route(starts: &[&str], extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = ["route", MD, "--to", TO, "--draft", "2.5", "--ukc", "0.5"]
        .map(String::from)
        .to_vec();
    for from in starts {
        v.extend(["--from".to_string(), from.to_string()]);
    }
    v.extend(["--cell", "100", "--json", "-q"].map(String::from));
    v.extend(extra.iter().map(|a| a.to_string()));
    v
}

fn run(args: &[String]) -> Value {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    json(&ok(&refs))
}

/// Whether `a` and `b` agree to 1e-9 relative.
fn same_cost(a: &Value, b: &Value) -> bool {
    let (a, b) = (a["cost"].as_f64().unwrap(), b["cost"].as_f64().unwrap());
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

#[test]
fn fast_costs_what_a_weighted_dijkstra_costs() {
    let fast = run(&route(&[FROM], &["--algorithm", "fast"]));
    let dijkstra = run(&route(
        &[FROM],
        &["--algorithm", "dijkstra", "--weights", "on"],
    ));
    assert_eq!(fast["algorithm"], "fast");
    assert_eq!(fast["weights"], true, "weights are on by default");
    assert_eq!(fast["smoothed"], true);
    assert!(same_cost(&fast, &dijkstra), "{fast}\n{dijkstra}");
    assert!(fast["nodes_traversed"].as_u64() < dijkstra["nodes_traversed"].as_u64());
}

#[test]
fn three_starts_read_off_one_field_cost_what_each_search_costs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.geojson");
    let dijkstra = ["--algorithm", "dijkstra", "--weights", "on"];
    let mut extra = dijkstra.to_vec();
    extra.extend(["--out", s(&out)]);
    let starts = [FROM, MID, SOUTH];
    let doc = run(&route(&starts, &extra));
    let field = &doc["field"];
    let reached = field["reached"].as_u64().unwrap();
    assert!(field["time_ms"].as_f64().unwrap() >= 0.0);
    let width = doc["routes"][0]["grid"]["width"].as_u64().unwrap();
    let height = doc["routes"][0]["grid"]["height"].as_u64().unwrap();
    assert_eq!(field["bytes"].as_u64().unwrap(), 5 * width * height);
    assert!(reached > 10_000 && reached < width * height, "{field}");
    let routes = doc["routes"].as_array().unwrap();
    assert_eq!(routes.len(), 3);
    assert_eq!(
        files_in(dir.path()),
        ["x-1.geojson", "x-2.geojson", "x-3.geojson"]
    );
    for (k, (r, from)) in routes.iter().zip(starts).enumerate() {
        let alone = run(&route(&[from], &dijkstra));
        assert!(same_cost(r, &alone), "start {}: {r}\n{alone}", k + 1);
        assert_eq!(r["algorithm"], "dijkstra");
        let file = dir.path().join(format!("x-{}.geojson", k + 1));
        assert_eq!(r["files"], serde_json::json!([s(&file)]));
        let g: Value = serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
        assert_eq!(g["type"], "FeatureCollection");
        let line = &g["features"][0]["geometry"];
        assert_eq!(line["type"], "LineString");
        assert_eq!(
            line["coordinates"].as_array().unwrap().len() as u64,
            r["route_nodes"].as_u64().unwrap()
        );
        let first = &line["coordinates"][0];
        let (lat, lon) = from.split_once(',').unwrap();
        let near = |v: &Value, want: &str| {
            (v.as_f64().unwrap() - want.parse::<f64>().unwrap()).abs() < 0.001
        };
        assert!(near(&first[1], lat) && near(&first[0], lon), "{first}");
    }
}

#[test]
fn the_text_has_a_block_per_route_and_the_field() {
    let mut args = route(&[FROM, MID], &["--algorithm", "fast"]);
    args.retain(|a| a != "--json" && a != "-q");
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let text = String::from_utf8(ok(&refs).stdout).unwrap();
    assert!(
        text.starts_with("route 1 of 2: from 38.9900 N 76.3700 W to 38.4100 N 76.3490 W\nroute "),
        "{text}"
    );
    assert!(
        text.contains("\n\nroute 2 of 2: from 38.7000 N 76.4200 W to 38.4100 N 76.3490 W\n"),
        "{text}"
    );
    assert_eq!(
        text.matches("fast, weights on, smoothed").count(),
        2,
        "{text}"
    );
    let last = text.lines().last().unwrap();
    assert!(
        last.starts_with("field: ") && last.ends_with(" ms, 5 bytes per cell"),
        "{text}"
    );
}

#[test]
fn a_start_on_land_fails_the_command_naming_it_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (geo, gpx) = (dir.path().join("x.geojson"), dir.path().join("x.gpx"));
    let args = route(
        &[FROM, LAND, MID],
        &["--algorithm", "fast", "--out", s(&geo), "--gpx", s(&gpx)],
    );
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let line = fails(&refs, 5);
    assert!(
        line.contains("start 2 of 3: start 38.9300 N 76.3000 W lies on land"),
        "{line}"
    );
    assert!(line.contains("--snap"), "{line}");
    assert!(
        files_in(dir.path()).is_empty(),
        "{:?}",
        files_in(dir.path())
    );
}

#[test]
fn a_file_that_cannot_be_written_for_route_two_leaves_none_of_route_one() {
    let dir = tempfile::tempdir().unwrap();
    // A directory holds the name of route 2's file.
    std::fs::create_dir(dir.path().join("x-2.geojson")).unwrap();
    let geo = dir.path().join("x.geojson");
    let args = route(&[FROM, MID], &["--algorithm", "fast", "--out", s(&geo)]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let line = fails(&refs, 6);
    assert!(line.contains("x-2.geojson"), "{line}");
    assert_eq!(files_in(dir.path()), ["x-2.geojson"]);
}

#[test]
fn theta_star_plans_each_of_two_starts() {
    let theta = ["--algorithm", "theta-star"];
    let doc = run(&route(&[FROM, MID], &theta));
    assert!(doc["field"].is_null(), "{doc}");
    let routes = doc["routes"].as_array().unwrap();
    assert_eq!(routes.len(), 2);
    for (r, from) in routes.iter().zip([FROM, MID]) {
        assert_eq!(r["algorithm"], "theta-star");
        let alone = run(&route(&[from], &theta));
        assert!(same_cost(r, &alone), "{r}\n{alone}");
    }
}

#[test]
fn two_starts_on_the_charts_own_resolution_plan_through_the_portfolio() {
    let cache = tempfile::tempdir().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let gpx = dir.path().join("bay.gpx");
    let out = Command::new(env!("CARGO_BIN_EXE_plan"))
        .args([
            "route",
            MD,
            "--from",
            FROM,
            "--from",
            MID,
            "--to",
            TO,
            "--draft",
            "2.5",
            "--gpx",
            s(&gpx),
            "--name",
            "Bay",
            "--json",
            "-q",
        ])
        .env("ENCROUTE_CACHE_DIR", cache.path())
        .current_dir(workspace_root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc = json(&out);
    assert!(doc["field"].is_null());
    let routes = doc["routes"].as_array().unwrap();
    assert_eq!(routes.len(), 2);
    assert!(
        routes.iter().all(|r| r["portfolio"]["cells_used"] == 1),
        "{doc}"
    );
    assert_eq!(files_in(dir.path()), ["bay-1.gpx", "bay-2.gpx"]);
    let second = std::fs::read_to_string(dir.path().join("bay-2.gpx")).unwrap();
    assert!(second.contains("<name>Bay 2</name>"), "{second}");
}
