//! `plan batch` on the bundled chart: one line per row in the rows' order, bad rows answered
//! beside the good ones, one grid per vessel, the GeoJSON directory written whole (or not at
//! all), and the files and options it refuses, each in one sentence.

mod common;

use std::path::Path;

use common::{fails, files_in, ok, plan, MD};
use serde_json::Value;

fn s(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

/// JSON lines of five rows: two routes (one with its own draft), a start on land, a latitude
/// beyond 90° and a row that is not an object.
const ROWS: &str = r#"{"id": 1, "from_lat": 38.99, "from_lon": -76.37, "to_lat": 38.41, "to_lon": -76.349}
{"id": "land", "from_lat": 38.99, "from_lon": -76.50, "to_lat": 38.41, "to_lon": -76.349}

{"id": "north", "from_lat": 95, "from_lon": -76.5, "to_lat": 38.41, "to_lon": -76.349}
[1, 2, 3]
{"id": "deep", "from_lat": 38.70, "from_lon": -76.42, "to_lat": 38.41, "to_lon": -76.349, "draft": 4}
"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    s(&path).to_string()
}

fn lines(stdout: &[u8]) -> Vec<Value> {
    String::from_utf8_lossy(stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("each line is one JSON object"))
        .collect()
}

fn batch(pairs: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "batch", pairs, MD, "--draft", "2.5", "--ukc", "0.5", "--cell", "50", "-q",
    ];
    args.extend(extra);
    plan(&args)
}

/// A JSON value without its `time_ms` keys, at any depth.
fn timeless(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| k.as_str() != "time_ms")
                .map(|(k, v)| (k.clone(), timeless(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(timeless).collect()),
        other => other.clone(),
    }
}

#[test]
fn every_row_is_answered_in_order_and_the_geojson_directory_is_whole() {
    let dir = tempfile::tempdir().unwrap();
    let pairs = write(dir.path(), "pairs.jsonl", ROWS);
    let out_dir = dir.path().join("routes");
    let out = batch(&pairs, &["--geojson-dir", s(&out_dir)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let answers = lines(&out.stdout);
    let ids: Vec<&Value> = answers.iter().map(|a| &a["id"]).collect();
    // Ids keep their JSON type; the line that is not an object is numbered (its 4th row).
    assert_eq!(
        ids,
        [
            &Value::from(1),
            &"land".into(),
            &"north".into(),
            &4.into(),
            &"deep".into()
        ]
    );
    let at: Vec<u64> = answers
        .iter()
        .map(|a| a["line"].as_u64().unwrap())
        .collect();
    assert_eq!(at, [1, 2, 4, 5, 6]);
    let exits: Vec<Value> = answers.iter().map(|a| a["exit"].clone()).collect();
    assert_eq!(
        exits,
        [Value::Null, 5.into(), 2.into(), 2.into(), Value::Null]
    );
    assert_eq!(answers[1]["kind"], "endpoint");
    assert_eq!(
        answers[2]["error"],
        "from_lat 95 is not a latitude: give decimal degrees from -90 to 90"
    );
    // Its own draft of 4 m and the UKC of 0.5 m for all.
    assert_eq!(answers[4]["grid"]["safety_depth_m"], 4.5);
    assert_eq!(answers[0]["grid"]["safety_depth_m"], 3.0);
    assert_eq!(files_in(&out_dir), ["1.geojson", "deep.geojson"]);
    assert_eq!(
        answers[0]["files"],
        serde_json::json!([s(&out_dir.join("1.geojson"))])
    );

    // The first row's line and file are `plan route`'s, but for the search's time.
    let single = dir.path().join("single.geojson");
    let route = ok(&[
        "route",
        MD,
        "--from",
        "38.99,-76.37",
        "--to",
        "38.41,-76.349",
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell",
        "50",
        "--json",
        "-q",
        "--out",
        s(&single),
    ]);
    let mut doc: Value = serde_json::from_slice(&route.stdout).unwrap();
    doc["id"] = 1.into();
    doc["line"] = 1.into();
    doc["files"] = answers[0]["files"].clone();
    assert!(
        timeless(&answers[0]) == timeless(&doc),
        "the line differs from plan route --json"
    );
    let read = |p: &Path| -> Value { serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap() };
    assert_eq!(
        timeless(&read(&out_dir.join("1.geojson"))),
        timeless(&read(&single))
    );
}

#[test]
fn pairs_come_from_standard_input_with_a_dash() {
    use std::io::Write;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(["batch", "-", MD, "--draft", "2.5", "--cell", "50", "-q"])
        .current_dir(common::workspace_root())
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(ROWS.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let ids: Vec<Value> = lines(&out.stdout).iter().map(|a| a["id"].clone()).collect();
    assert_eq!(
        ids,
        [
            Value::from(1),
            "land".into(),
            "north".into(),
            4.into(),
            "deep".into()
        ]
    );
}

#[test]
fn one_thread_and_two_give_the_same_lines() {
    let dir = tempfile::tempdir().unwrap();
    let pairs = write(dir.path(), "pairs.jsonl", ROWS);
    let one = batch(&pairs, &["--threads", "1"]);
    let two = batch(&pairs, &["--threads", "2", "--algorithm", "improved-astar"]);
    let strip = |o: &std::process::Output| -> Vec<Value> {
        lines(&o.stdout).iter().map(timeless).collect()
    };
    assert_eq!(strip(&one), strip(&two));
    assert_eq!(strip(&one).len(), 5);
}

#[test]
fn a_grid_that_cannot_be_built_answers_its_rows_as_plan_route_fails() {
    let dir = tempfile::tempdir().unwrap();
    let pairs = write(
        dir.path(),
        "pairs.csv",
        "id,from_lat,from_lon,to_lat,to_lon\nx,38.99,-76.37,38.41,-76.349\n",
    );
    let out = batch(&pairs, &["--bbox", "10,10,10.5,10.5"]);
    assert!(out.status.success());
    let answers = lines(&out.stdout);
    let route = plan(&[
        "route",
        MD,
        "--from",
        "38.99,-76.37",
        "--to",
        "38.41,-76.349",
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell",
        "50",
        "--bbox",
        "10,10,10.5,10.5",
    ]);
    let err = String::from_utf8_lossy(&route.stderr);
    let sentence = err.trim_end().strip_prefix("plan: error: ").unwrap();
    assert_eq!(answers[0]["error"], sentence);
    assert_eq!(answers[0]["exit"], route.status.code().unwrap());
}

#[test]
fn files_and_options_that_cannot_be_used_are_refused_in_one_sentence() {
    let dir = tempfile::tempdir().unwrap();
    let short = write(
        dir.path(),
        "short.csv",
        "id,from_lat,from_lon,to_lat\n1,2,3,4\n",
    );
    let e = fails(&["batch", &short, MD, "--draft", "2"], 2);
    assert!(e.contains("the table has no column to_lon"), "{e}");
    let missing = s(&dir.path().join("none.csv")).to_string();
    let e = fails(&["batch", &missing, MD, "--draft", "2"], 2);
    assert!(e.contains("cannot read the pairs file"), "{e}");
    let twice = write(
        dir.path(),
        "twice.csv",
        "id,from_lat,from_lon,to_lat,to_lon\na,1,2,3,4\na,1,2,3,4\n",
    );
    let out_dir = dir.path().join("routes");
    let e = fails(
        &[
            "batch",
            &twice,
            MD,
            "--draft",
            "2",
            "--geojson-dir",
            s(&out_dir),
        ],
        2,
    );
    assert!(
        e.contains("line 3: id \"a\" is also the id of line 2"),
        "{e}"
    );
    let e = fails(&["batch", &twice, MD, "--draft", "2", "--threads", "0"], 2);
    assert!(e.contains("--threads"), "{e}");
    let e = fails(
        &[
            "batch",
            &short.replace("short", "x"),
            "no-chart.000",
            "--draft",
            "2",
        ],
        2,
    );
    assert!(e.contains("cannot read the pairs file"), "{e}");
    let good = write(
        dir.path(),
        "good.csv",
        "id,from_lat,from_lon,to_lat,to_lon\na,38.99,-76.37,38.41,-76.349\n",
    );
    let e = fails(
        &[
            "batch",
            &good,
            "no-chart.000",
            "--draft",
            "2",
            "--cell",
            "50",
        ],
        3,
    );
    assert!(e.contains("no-chart.000"), "{e}");
    // A directory that is not empty: nothing planned, nothing written, exit 6.
    std::fs::create_dir(&out_dir).unwrap();
    std::fs::write(out_dir.join("keep.txt"), "mine").unwrap();
    let e = fails(
        &[
            "batch",
            &good,
            MD,
            "--draft",
            "2",
            "--cell",
            "50",
            "-q",
            "--geojson-dir",
            s(&out_dir),
        ],
        6,
    );
    assert!(e.contains(s(&out_dir)), "{e}");
    assert_eq!(files_in(&out_dir), ["keep.txt"]);
    assert_eq!(
        files_in(dir.path()),
        ["good.csv", "routes", "short.csv", "twice.csv"]
    );
}

/// Runs `plan` with its own index cache directory.
fn plan_cached(cache: &Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(args)
        .env("ENCROUTE_CACHE_DIR", cache)
        .current_dir(common::workspace_root())
        .output()
        .expect("the plan binary runs")
}

#[test]
fn without_a_cell_size_the_rows_follow_the_portfolio_as_plan_route_does() {
    let dir = tempfile::tempdir().unwrap();
    // Two regions 5,000 km apart (Maryland, Kachemak Bay): each pair uses its own cells.
    let pairs = write(
        dir.path(),
        "pairs.csv",
        "id,from_lat,from_lon,to_lat,to_lon,draft\n\
         kachemak,59.585,-151.420,59.610,-151.255,2\n\
         bay,38.990,-76.370,38.410,-76.349,\n\
         nowhere,10,10,38.410,-76.349,\n",
    );
    let out = plan_cached(
        dir.path(),
        &["batch", &pairs, "tests/data/noaa", "--draft", "2.5", "-q"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let answers = lines(&out.stdout);
    assert_eq!(answers.len(), 3);
    let routes = [
        ("59.585,-151.420", "59.610,-151.255", "2"),
        ("38.990,-76.370", "38.410,-76.349", "2.5"),
        ("10,10", "38.410,-76.349", "2.5"),
    ];
    for (answer, (from, to, draft)) in answers.iter().zip(routes) {
        let one = plan_cached(
            dir.path(),
            &[
                "route",
                "tests/data/noaa",
                "--from",
                from,
                "--to",
                to,
                "--draft",
                draft,
                "--json",
                "-q",
            ],
        );
        if one.status.success() {
            let mut doc: Value = serde_json::from_slice(&one.stdout).unwrap();
            doc["id"] = answer["id"].clone();
            doc["line"] = answer["line"].clone();
            assert!(timeless(answer) == timeless(&doc), "{from} to {to} differs");
            assert!(doc["portfolio"]["cells_used"].as_u64().unwrap() >= 1);
        } else {
            let err = String::from_utf8_lossy(&one.stderr);
            let sentence = err.trim_end().strip_prefix("plan: error: ").unwrap();
            assert_eq!(answer["error"], sentence);
            assert_eq!(answer["exit"], one.status.code().unwrap());
        }
    }
    assert!(answers[0]["distance_nm"].as_f64().unwrap() > 4.0);
    assert!(answers[1]["distance_nm"].as_f64().unwrap() > 30.0);
    assert_eq!(answers[2]["kind"], "endpoint");
}
