//! End-to-end tests of `plan route`, `plan compare` and the demo (`plan` alone) on the real
//! charts in `tests/data/noaa`: routes, their files read back, Table 1, and bad input that
//! gives one sentence, its exit code and no file.

mod common;

use std::path::{Path, PathBuf};

use encroute::grid::{CellSize, VesselProfile};
use encroute::planner::line_of_sight;
use encroute::s57::LonLat;
use encroute::Encroute;
use serde_json::Value;

use common::{fails, files_in, isolated_water, json, ok, plan_in, workspace_root, MD, SI, SJ};

const FROM: &str = "38.990,-76.370";
const TO: &str = "38.410,-76.349";

fn s(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// `(lat, lon)` of every waypoint of a `--json` route.
fn waypoints(doc: &Value) -> Vec<(f64, f64)> {
    doc["waypoints"]
        .as_array()
        .expect("waypoints")
        .iter()
        .map(|w| (w["lat"].as_f64().unwrap(), w["lon"].as_f64().unwrap()))
        .collect()
}

/// The attributes `lat`/`lon` of every element named `tag` (GPX `rtept`, RTZ `position`).
fn xml_positions(xml: &str, tag: &str) -> Vec<(f64, f64)> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = Vec::new();
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) if e.local_name().as_ref() == tag => {
                let attr = |name: &str| -> f64 {
                    let a = e
                        .try_get_attribute(name)
                        .unwrap()
                        .expect("lat and lon attributes");
                    a.value.parse().unwrap()
                };
                out.push((attr("lat"), attr("lon")));
            }
            _ => {}
        }
    }
    out
}

#[test]
fn a_route_in_every_format_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    let (geo, gpx, rtz, mcap, png) = (
        p("bay.geojson"),
        p("bay.gpx"),
        p("Bay_South.rtz"),
        p("bay.mcap"),
        p("bay.png"),
    );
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
        "--clearance",
        "20",
        "--out",
        s(&geo),
        "--gpx",
        s(&gpx),
        "--rtz",
        s(&rtz),
        "--mcap",
        s(&mcap),
        "--png",
        s(&png),
        "--json",
        "--quiet",
    ]);
    let doc = json(&out);
    for key in [
        "distance_nm",
        "route_nodes",
        "nodes_traversed",
        "potential_hazards",
        "turns",
        "min_clearance_m",
        "cost",
        "time_ms",
    ] {
        assert!(doc[key].is_number(), "{key} missing: {doc}");
    }
    assert_eq!(doc["algorithm"], "improved-astar");
    assert_eq!(doc["weights"], true);
    assert_eq!(doc["smoothed"], true);
    let d = doc["distance_nm"].as_f64().unwrap();
    assert!((34.8..37.5).contains(&d), "{d} NM");
    // The hazard clearance keeps the route at least 20 m from every blocked cell's danger.
    assert!(doc["min_clearance_m"].as_f64().unwrap() > 0.0);
    let wps = waypoints(&doc);
    assert_eq!(wps.len() as u64, doc["route_nodes"].as_u64().unwrap());
    assert!((wps[0].0 - 38.990).abs() < 0.001 && (wps[0].1 + 76.370).abs() < 0.001);
    let last = wps[wps.len() - 1];
    assert!((last.0 - 38.410).abs() < 0.001 && (last.1 + 76.349).abs() < 0.001);
    assert_eq!(doc["files"].as_array().unwrap().len(), 5);

    // GeoJSON: the LineString through exactly these waypoints, the metrics as properties.
    let g: Value = serde_json::from_slice(&std::fs::read(&geo).unwrap()).unwrap();
    let route = &g["features"][0];
    assert_eq!(route["geometry"]["type"], "LineString");
    let line: Vec<(f64, f64)> = route["geometry"]["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c[1].as_f64().unwrap(), c[0].as_f64().unwrap()))
        .collect();
    assert_eq!(line, wps);
    assert_eq!(route["properties"]["distance_nm"], doc["distance_nm"]);
    assert_eq!(g["features"].as_array().unwrap().len(), wps.len() + 1);
    // GPX and RTZ: the same positions.
    assert_eq!(
        xml_positions(&std::fs::read_to_string(&gpx).unwrap(), "rtept"),
        wps
    );
    let rtz_text = std::fs::read_to_string(&rtz).unwrap();
    assert!(rtz_text.contains("http://www.cirm.org/RTZ/1/0"));
    assert!(rtz_text.contains("routeName=\"Bay_South\""));
    assert_eq!(xml_positions(&rtz_text, "position"), wps);
    // MCAP: the four channels with a message each (waypoints one per waypoint).
    let bytes = std::fs::read(&mcap).unwrap();
    let mut per_topic = std::collections::BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        *per_topic.entry(m.channel.topic.clone()).or_insert(0usize) += 1;
    }
    assert_eq!(per_topic.get("/grid"), Some(&1));
    assert_eq!(per_topic.get("/route"), Some(&1));
    assert_eq!(per_topic.get("/dangers"), Some(&1));
    assert_eq!(per_topic.get("/waypoints"), Some(&wps.len()));
    // PNG: a picture larger than a thumbnail.
    let decoder = png::Decoder::new(std::io::Cursor::new(std::fs::read(&png).unwrap()));
    let info = decoder.read_info().unwrap();
    assert!(info.info().width >= 500 && info.info().height >= 500);
    assert_eq!(files_in(dir.path()).len(), 5, "no temporary file left");
}

#[test]
fn text_output_lists_the_waypoints() {
    let out = ok(&[
        "route",
        MD,
        "--from",
        "38°59.4'N 76°22.2'W",
        "--to",
        TO,
        "--draft",
        "2.5",
        "--cell-deg",
        "0.005",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap();
    assert!(
        head.starts_with("route ") && head.contains(" NM, "),
        "{text}"
    );
    assert!(lines
        .next()
        .unwrap()
        .starts_with("improved-astar, weights on, smoothed"));
    // The waypoints, then the areas with special conditions the route crosses.
    let wps: Vec<&str> = lines.take_while(|l| l.starts_with("WP")).collect();
    assert!(
        wps.len() >= 2 && wps[0].starts_with("WP001   38°59."),
        "{text}"
    );
    assert!(
        text.contains("  MIPARE RCID 5037 in US4MD81M, crossed by leg")
            && text.contains("entry restricted"),
        "{text}"
    );
    assert!(
        wps.iter().all(|l| l.starts_with("WP") && l.ends_with('W')),
        "{text}"
    );
    // -q prints nothing but errors: no summary, no waypoints, no status lines.
    let quiet = ok(&[
        "route",
        MD,
        "--from",
        "38°59.4'N 76°22.2'W",
        "--to",
        TO,
        "--draft",
        "2.5",
        "--cell-deg",
        "0.005",
        "--quiet",
    ]);
    assert!(
        quiet.stdout.is_empty() && quiet.stderr.is_empty(),
        "{quiet:?}"
    );
}

/// The clearance a text states, as written: the number after `"clearance "`.
fn stated_clearance(text: &str) -> &str {
    let i = text
        .find("clearance ")
        .unwrap_or_else(|| panic!("{text:?}"))
        + "clearance ".len();
    let n = text[i..]
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(text.len() - i);
    assert!(text[i + n..].starts_with(" m"), "{text:?}");
    &text[i..i + n]
}

#[test]
fn the_route_report_gives_each_area_once_on_a_route_of_hundreds_of_legs() {
    // Unsmoothed, the demo pair at 100 m has some 650 waypoints (smoothing would leave a few
    // dozen): a route of hundreds of legs, each passing or crossing the same few areas.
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
        "--clearance",
        "100",
        "--cell",
        "100",
        "--no-smooth",
    ];
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("long.geojson");
    let doc = json(&ok(&[&args[..], &["--json", "--out", s(&file)]].concat()));
    let text = String::from_utf8(ok(&args).stdout).unwrap();
    let legs = doc["legs"].as_array().unwrap().len();
    assert!(legs >= 100, "{legs} legs");
    let mut areas: Vec<String> = doc["areas"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| {
            format!(
                "{} RCID {} in {},",
                a["class"].as_str().unwrap(),
                a["rcid"],
                a["cell"].as_str().unwrap()
            )
        })
        .collect();
    let per_leg = areas.len();
    areas.sort();
    areas.dedup();
    assert!(
        areas.len() >= 3 && per_leg > 5 * areas.len(),
        "{per_leg} {areas:?}"
    );
    // Two summary lines, the waypoints, the charts, the zones of confidence, a count of the
    // areas and one line per area: nothing per leg.
    let lines: Vec<&str> = text.lines().collect();
    let waypoints = doc["waypoints"].as_array().unwrap().len();
    assert_eq!(lines.len(), 2 + waypoints + 2 + 1 + areas.len(), "{text}");
    assert!(
        lines[2 + waypoints].starts_with("charts: US4MD81M on legs 1-"),
        "{text}"
    );
    assert!(
        lines[3 + waypoints].starts_with("zones of confidence: "),
        "{text}"
    );
    assert_eq!(
        lines[4 + waypoints],
        format!(
            "{} area(s) with special conditions on the way:",
            areas.len()
        )
    );
    for a in &areas {
        let with = lines.iter().filter(|l| l.contains(a.as_str())).count();
        assert_eq!(with, 1, "{a} on {with} lines: {text}");
    }
    // Each zone of confidence once too.
    let zones = lines[3 + waypoints];
    for z in ["A1 on ", "A2 on ", "B on ", "C on "] {
        assert!(zones.matches(z).count() <= 1, "{zones}");
    }

    // plan check of the same route: a line per leg (none has a danger), then the chart, the
    // zones and each area once, the clearance and the verdict.
    let check = String::from_utf8(
        ok(&[
            "check",
            s(&file),
            MD,
            "--draft",
            "2.5",
            "--ukc",
            "0.5",
            "--clearance",
            "100",
        ])
        .stdout,
    )
    .unwrap();
    let lines: Vec<&str> = check.lines().collect();
    assert_eq!(lines.iter().filter(|l| l.starts_with("leg ")).count(), legs);
    assert_eq!(lines.len(), legs + 2 + 1 + 1 + areas.len() + 2, "{check}");
    assert_eq!(
        lines
            .iter()
            .filter(|l| l.starts_with("  chart   US4MD81M "))
            .count(),
        1,
        "{check}"
    );
    assert!(lines.contains(&zones), "{check}");
    for a in &areas {
        let with = lines.iter().filter(|l| l.contains(a.as_str())).count();
        assert_eq!(with, 1, "{a} on {with} lines: {check}");
    }
}

#[test]
fn every_output_of_a_route_states_the_same_clearance() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    let (geo, gpx, rtz, png) = (p("bay.geojson"), p("bay.gpx"), p("bay.rtz"), p("bay.png"));
    let vessel = ["--draft", "2.5", "--ukc", "0.5"];
    let route = [
        &["route", MD, "--from", FROM, "--to", TO, "--cell", "100"][..],
        &vessel[..],
    ]
    .concat();
    let files = [
        "--out",
        s(&geo),
        "--gpx",
        s(&gpx),
        "--rtz",
        s(&rtz),
        "--png",
        s(&png),
    ];
    let text = String::from_utf8(ok(&[&route[..], &files[..]].concat()).stdout).unwrap();
    let doc = json(&ok(&[&route[..], &["--json"]].concat()));
    let true_m = doc["min_clearance_m"].as_f64().unwrap();
    let want = format!("{true_m:.1}");
    assert_ne!(
        want,
        format!("{:.1}", doc["grid_clearance_m"].as_f64().unwrap())
    );
    // The text's summary line.
    let head = text.lines().next().unwrap();
    assert_eq!(stated_clearance(head), want, "{head}");
    // GeoJSON: the same number as --json.
    let g: Value = serde_json::from_slice(&std::fs::read(&geo).unwrap()).unwrap();
    assert_eq!(
        g["features"][0]["properties"]["min_clearance_m"].as_f64(),
        Some(true_m)
    );
    // GPX desc and RTZ routeStatus, as written.
    let gpx_text = std::fs::read_to_string(&gpx).unwrap();
    let desc = &gpx_text[gpx_text.find("<desc>").unwrap()..];
    assert_eq!(stated_clearance(desc), want, "{desc}");
    let rtz_text = std::fs::read_to_string(&rtz).unwrap();
    let status = &rtz_text[rtz_text.find("routeStatus=").unwrap()..];
    assert_eq!(stated_clearance(status), want, "{status}");
    // PNG: its Description holds the figures drawn under the title.
    let reader = ::png::Decoder::new(std::io::Cursor::new(std::fs::read(&png).unwrap()))
        .read_info()
        .unwrap();
    let description = reader
        .info()
        .utf8_text
        .iter()
        .find(|t| t.keyword == "Description")
        .map(|t| t.get_text().unwrap())
        .unwrap();
    assert_eq!(stated_clearance(&description), want, "{description}");
    // plan check of the route file says the same.
    let check =
        String::from_utf8(ok(&[&["check", s(&geo), MD][..], &vessel[..]].concat()).stdout).unwrap();
    let line = check.lines().find(|l| l.starts_with("clearance ")).unwrap();
    assert_eq!(stated_clearance(line), want, "{check}");
}

#[test]
fn algorithm_weights_and_smoothing_options() {
    let base = [
        "route",
        MD,
        "--from",
        FROM,
        "--to",
        TO,
        "--draft",
        "2.5",
        "--cell-deg",
        "0.005",
        "--json",
        "-q",
    ];
    let run = |extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        json(&ok(&args))
    };
    let dijkstra = run(&["--algorithm", "dijkstra", "--no-smooth"]);
    assert_eq!(dijkstra["weights"], false);
    assert_eq!(dijkstra["smoothed"], false);
    let astar = run(&["--algorithm", "astar", "--no-smooth"]);
    assert_eq!(
        astar["cost"], dijkstra["cost"],
        "both find a shortest grid path"
    );
    assert!(astar["nodes_traversed"].as_u64() < dijkstra["nodes_traversed"].as_u64());
    let weighted = run(&["--algorithm", "dijkstra", "--weights", "on", "--no-smooth"]);
    let improved = run(&["--no-smooth"]);
    let rel = (weighted["cost"].as_f64().unwrap() - improved["cost"].as_f64().unwrap()).abs();
    assert!(
        rel <= 1e-9 * weighted["cost"].as_f64().unwrap(),
        "same optimal weighted cost"
    );
    let theta = run(&["--algorithm", "theta-star", "--weights", "off"]);
    assert_eq!(theta["algorithm"], "theta-star");
    assert_eq!(theta["weights"], false);
    // A start on land is moved when --snap allows it, and the output says so.
    let snapped = {
        let mut args = base.to_vec();
        args[3] = "38.84,-76.37"; // Kent Point, on the shore of the channel
        args.extend_from_slice(&["--snap", "5000"]);
        json(&ok(&args))
    };
    assert_eq!(snapped["snaps"][0]["which"], "start");
    assert!(snapped["snaps"][0]["distance_m"].as_f64().unwrap() > 100.0);
}

#[test]
fn a_route_across_the_two_adjacent_alaska_cells() {
    let out = ok(&[
        "route",
        SI,
        SJ,
        "--from",
        "59.585,-151.420",
        "--to",
        "59.610,-151.255",
        "--draft",
        "2",
        "--ukc",
        "0.5",
        "--cell",
        "25",
        "--json",
        "-q",
    ]);
    let doc = json(&out);
    let wps = waypoints(&doc);
    assert!(
        wps[0].1 < -151.35 && wps[wps.len() - 1].1 > -151.35,
        "{wps:?}"
    );
    assert_eq!(doc["potential_hazards"], 0);
    let d = doc["distance_nm"].as_f64().unwrap();
    assert!((5.0..6.0).contains(&d), "{d} NM");
    // Every leg stays in free cells of the same grid built by the library.
    let root = workspace_root();
    let env = Encroute::builder()
        .charts([root.join(SI), root.join(SJ)])
        .vessel(VesselProfile::new(2.0).with_ukc(0.5))
        .cell(CellSize::Metres(25.0))
        .build()
        .unwrap();
    let grid = env.grid();
    let index = |(lat, lon): (f64, f64)| grid.index(grid.cell_of(LonLat::new(lon, lat)).unwrap());
    for leg in wps.windows(2) {
        let (a, b) = (index(leg[0]).unwrap(), index(leg[1]).unwrap());
        assert!(
            line_of_sight(grid, a, b),
            "leg {leg:?} touches a blocked cell"
        );
    }
}

#[test]
fn compare_prints_table1_and_json_rows() {
    let args = [
        "compare",
        MD,
        "--from",
        FROM,
        "--to",
        TO,
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell-deg",
        "0.005",
        "-q",
    ];
    let text = String::from_utf8(ok(&args).stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let head = lines
        .iter()
        .position(|l| l.starts_with("algorithm"))
        .expect("a table heading");
    let rows = &lines[head + 1..];
    assert_eq!(rows.len(), 10, "{text}");
    for (row, name) in
        rows.chunks(2)
            .zip(["dijkstra", "astar", "improved-astar", "theta-star", "fast"])
    {
        assert!(
            row[0].starts_with(name) && row[0].contains(" off "),
            "{text}"
        );
        assert!(row[1].starts_with(name), "{text}");
    }
    assert!(lines[1].contains("0.005° cells"), "{text}");

    let mut with_json = args.to_vec();
    with_json.push("--json");
    let doc = json(&ok(&with_json));
    let rows = doc["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 10);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["smoothed"], i % 2 == 1);
        for key in [
            "distance_nm",
            "route_nodes",
            "nodes_traversed",
            "potential_hazards",
            "turns",
        ] {
            assert!(r[key].is_number(), "{key}: {r}");
        }
    }
    assert_eq!(rows[4]["algorithm"], "improved-astar");
    assert_eq!(rows[4]["weights"], true);
    assert_eq!(rows[0]["weights"], false);
    assert_eq!(rows[9]["algorithm"], "fast");
    assert_eq!(rows[9]["weights"], true);
    let cost = |i: usize| rows[i]["cost"].as_f64().unwrap();
    assert!(
        (cost(8) - cost(4)).abs() <= 1e-9 * cost(4),
        "fast and the improved A* find the same optimal weighted cost"
    );
    assert_eq!(doc["grid"]["width"], 111);
}

#[test]
fn plan_alone_runs_the_demo_and_writes_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = plan_in(dir.path(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the demo failed: {stderr}");
    let text = String::from_utf8(out.stdout).unwrap();
    let demo = dir.path().join("encroute-demo");
    assert_eq!(
        files_in(&demo),
        [
            "route.geojson",
            "route.gpx",
            "route.mcap",
            "route.png",
            "route.rtz",
            "table1.json"
        ]
    );
    assert!(text.contains("Wrote 6 files to "), "{text}");
    assert!(text.contains("encroute-demo"), "{text}");
    assert_eq!(
        text.matches("\nalgorithm ").count(),
        2,
        "two tables: {text}"
    );
    let tables: Value =
        serde_json::from_slice(&std::fs::read(demo.join("table1.json")).unwrap()).unwrap();
    let tables = tables["tables"].as_array().unwrap();
    assert_eq!(tables.len(), 2);
    assert_eq!(tables[0]["grid"]["cell"]["degrees"][0], 0.005);
    assert_eq!(tables[1]["grid"]["cell"]["metres"], 50.0);
    for t in tables {
        assert_eq!(t["rows"].as_array().unwrap().len(), 10);
    }
    // The route written is the improved A* row at 50 m.
    let route: Value =
        serde_json::from_slice(&std::fs::read(demo.join("route.geojson")).unwrap()).unwrap();
    assert_eq!(
        route["features"][0]["properties"]["distance_nm"],
        tables[1]["rows"][5]["distance_nm"]
    );
    // The text says the route file's true clearance.
    let clearance = route["features"][0]["properties"]["min_clearance_m"]
        .as_f64()
        .unwrap();
    assert!(
        text.contains(&format!("potential hazards, clearance {clearance:.1} m.\n")),
        "{text}"
    );
}

#[test]
fn bad_input_gives_one_sentence_its_exit_code_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| -> PathBuf { dir.path().join(n) };
    let outs = [
        p("r.geojson"),
        p("r.gpx"),
        p("r.rtz"),
        p("r.mcap"),
        p("r.png"),
    ];
    let with_files = |args: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = args.iter().map(|a| a.to_string()).collect();
        v.push("--quiet".to_string());
        for (flag, path) in ["--out", "--gpx", "--rtz", "--mcap", "--png"]
            .iter()
            .zip(&outs)
        {
            v.push(flag.to_string());
            v.push(s(path).to_string());
        }
        v
    };
    let run = |args: &[&str], code: i32| -> String {
        let v = with_files(args);
        let refs: Vec<&str> = v.iter().map(String::as_str).collect();
        let line = fails(&refs, code);
        assert!(
            files_in(dir.path()).is_empty(),
            "plan {args:?} left files behind"
        );
        line
    };
    let route = |from: &str, to: &str| -> Vec<String> {
        [
            "route",
            MD,
            "--from",
            from,
            "--to",
            to,
            "--draft",
            "2.5",
            "--ukc",
            "0.5",
            "--cell-deg",
            "0.005",
        ]
        .iter()
        .map(|a| a.to_string())
        .collect()
    };
    let run_route = |from: &str, to: &str, code: i32| -> String {
        let v = route(from, to);
        let refs: Vec<&str> = v.iter().map(String::as_str).collect();
        run(&refs, code)
    };

    // Charts that cannot be read: exit 3.
    let line = run(
        &[
            "route",
            "tests/data/noaa/NOPE/NOPE.000",
            "--from",
            FROM,
            "--to",
            TO,
            "--draft",
            "2",
        ],
        3,
    );
    assert!(line.contains("NOPE.000 does not exist"), "{line}");
    let line = run(
        &[
            "route",
            "Cargo.toml",
            "--from",
            FROM,
            "--to",
            TO,
            "--draft",
            "2",
        ],
        3,
    );
    assert!(line.contains("Cargo.toml is not an S-57 chart"), "{line}");

    // Endpoints that cannot be used: exit 5, saying why and what to do.
    let line = run_route("38.93,-76.30", TO, 5);
    assert!(
        line.contains("start 38.9300 N 76.3000 W lies on land"),
        "{line}"
    );
    assert!(
        line.contains("nearest navigable water is") && line.contains("--snap"),
        "{line}"
    );
    let line = run_route(FROM, "37.9,-76.349", 5);
    assert!(
        line.contains("goal 37.9000 N 76.3490 W lies outside the charts"),
        "{line}"
    );
    assert!(line.contains("they cover 38.3"), "{line}");
    let root = workspace_root();
    let env = Encroute::builder()
        .chart(root.join(MD))
        .vessel(VesselProfile::new(2.5).with_ukc(0.5))
        .cell(CellSize::Degrees(0.005))
        .build()
        .unwrap();
    let pond = isolated_water(env.grid(), LonLat::new(-76.370, 38.990));
    let line = run_route(FROM, &format!("{},{}", pond.lat, pond.lon), 5);
    assert!(line.contains("separate waters"), "{line}");
    // Moving the start is refused when the water is farther than --snap.
    let mut v = route("38.93,-76.30", TO);
    v.extend(["--snap".to_string(), "10".to_string()]);
    let refs: Vec<&str> = v.iter().map(String::as_str).collect();
    let line = run(&refs, 5);
    assert!(
        line.contains("farther than the snap distance of 10 m"),
        "{line}"
    );

    // Nonsense coordinates and options: usage errors, exit 2.
    for (from, why) in [
        ("91,-76.37", "latitude 91 is out of range"),
        ("38.99", "38.99"),
        ("north,west", "north,west"),
        ("38°75'N 76°22'W", "38°75'N 76°22'W"),
    ] {
        let line = run_route(from, TO, 2);
        assert!(line.contains(why), "{from}: {line}");
    }
    for bad in [
        &["--algorithm", "bfs"][..],
        &["--weights", "maybe"],
        &["--snap", "-5"],
        &["--cell", "0"],
        &["--ukc", "-1"],
        &["--clearance", "x"],
    ] {
        let mut v = route(FROM, TO);
        if bad[0] == "--cell" {
            // --cell conflicts with --cell-deg: drop the latter to reach the value check.
            v.truncate(v.len() - 2);
        }
        v.extend(bad.iter().map(|a| a.to_string()));
        let refs: Vec<&str> = v.iter().map(String::as_str).collect();
        run(&refs, 2);
    }
    run(&["route", MD, "--from", FROM, "--draft", "2"], 2); // --to is required
    run(
        &[
            "compare", MD, "--from", FROM, "--to", "nowhere", "--draft", "2",
        ],
        2,
    );

    // An output directory that does not exist: exit 6, and none of the other files appear.
    let mut v = route(FROM, TO);
    for (flag, path) in [
        ("--out", p("r.geojson")),
        ("--gpx", p("missing/r.gpx")),
        ("--png", p("r.png")),
    ] {
        v.extend([flag.to_string(), s(&path).to_string()]);
    }
    v.push("-q".to_string());
    let refs: Vec<&str> = v.iter().map(String::as_str).collect();
    let line = fails(&refs, 6);
    assert!(
        line.contains("cannot write") && line.contains("r.gpx"),
        "{line}"
    );
    assert!(files_in(dir.path()).is_empty(), "a file was left behind");

    // compare says the same as route for a bad endpoint.
    let line = fails(
        &[
            "compare",
            MD,
            "--from",
            "38.93,-76.30",
            "--to",
            TO,
            "--draft",
            "2.5",
            "--cell-deg",
            "0.005",
            "-q",
        ],
        5,
    );
    assert!(line.contains("lies on land"), "{line}");
}

#[test]
fn no_route_says_where_by_what_and_the_draft_that_plans() {
    // Up the Choptank to a creek behind a bar 1.8 m deep, too shallow for 1.5 m + 0.5 m.
    let route = |draft: &'static str, cell: bool| {
        // On the 50 m grid, a creek behind a bar; through the portfolio (40 m cells, where
        // that bar leaves a deeper passage), one of the Tred Avon behind another.
        let to = if cell {
            "38.5348,-76.2305"
        } else {
            "38.7744,-76.1514"
        };
        let mut v = vec![
            "route", MD, "--from", FROM, "--to", to, "--draft", draft, "--ukc", "0.5", "-q",
        ];
        if cell {
            v.extend(["--cell", "50"]);
        }
        v
    };
    let line = fails(&route("1.5", true), 5);
    assert!(
        line.contains(": the endpoints are in separate waters. The way nearest to open is blocked at 38.5321 N 76.2414 W"),
        "{line}"
    );
    assert!(
        line.contains("which lies on depth area DRVAL1 1.8 m < safety depth 2 m (DEPARE, RCID 3945 in US4MD81M)"),
        "{line}"
    );
    assert!(
        line.contains(". A draft of at most 1.3 m (the least depth on that way, 1.8 m, less the under-keel clearance of 0.5 m) opens it: with it, a route of "),
        "{line}"
    );
    ok(&route("1.3", true));
    // Through the portfolio (no --cell): explained on one grid over the region searched.
    let line = fails(&route("1.5", false), 5);
    assert!(line.contains("(DEPARE, RCID 4022 in US4MD81M)"), "{line}");
    assert!(line.contains("A draft of at most 1.3 m"), "{line}");
    ok(&route("1.3", false));
    fails(&route("1.31", false), 5);
}
