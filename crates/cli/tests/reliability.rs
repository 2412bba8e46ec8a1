//! Hostile input the `plan` binary must refuse at once, in one sentence: devices, named pipes
//! and links to them given as charts, routes, zones, pair tables or found as an index cache.
//! Each case read forever (or waited forever for a writer) before files were read only when
//! regular (`encroute_s57::files::read_regular`). Every run is bounded by a deadline, so a
//! regression fails instead of hanging the suite.

mod common;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{repo, workspace_root, MD};

/// How long any refusal may take (they take milliseconds).
const DEADLINE: Duration = Duration::from_secs(20);

/// Runs `plan args` with `env`, killing it at the deadline; the output and how long it took.
fn bounded(args: &[&str], env: &[(&str, &Path)]) -> (Output, Duration) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_plan"));
    cmd.args(args)
        .current_dir(workspace_root())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let start = Instant::now();
    let child = cmd.spawn().expect("the plan binary runs");
    let pid = child.id();
    // Drained on a thread of its own (a full pipe would stop the child), waited for here.
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(DEADLINE) {
        Ok(out) => (out.expect("its output"), start.elapsed()),
        Err(_) => {
            let _ = Command::new("kill").arg("-9").arg(pid.to_string()).status();
            panic!("plan {args:?} still runs after {DEADLINE:?}");
        }
    }
}

fn refused(args: &[&str], code: i32) -> String {
    let (out, took) = bounded(args, &[]);
    assert_eq!(out.status.code(), Some(code), "plan {args:?}: {out:?}");
    assert!(took < DEADLINE, "{took:?}");
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "one sentence: {err}");
    err
}

fn fifo(dir: &Path, name: &str) -> Option<String> {
    let path = dir.join(name);
    let made = Command::new("mkfifo").arg(&path).status().ok()?;
    made.success().then(|| path.display().to_string())
}

#[test]
fn devices_and_links_to_them_are_refused_as_charts_at_once() {
    let err = refused(&["info", "/dev/zero"], 3);
    assert_eq!(
        err.trim_end(),
        "plan: error: cannot read /dev/zero: it is a character device, not a regular file; give S-57 base cells (.000, their updates beside them are applied), exchange-set catalogues (CATALOG.031) or directories holding them"
    );
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("US9ZERO1.000");
    std::os::unix::fs::symlink("/dev/urandom", &link).unwrap();
    let err = refused(
        &[
            "grid",
            link.to_str().unwrap(),
            "--draft",
            "2",
            "--cell",
            "500",
        ],
        3,
    );
    assert!(
        err.contains("it is a character device, not a regular file"),
        "{err}"
    );
    // Beside a real cell in a directory, the link is one problem and the cell loads.
    std::fs::copy(repo(MD), dir.path().join("US4MD81M.000")).unwrap();
    let (out, took) = bounded(&["features", dir.path().to_str().unwrap(), "-q"], &[]);
    assert!(took < DEADLINE);
    assert!(out.status.success(), "{out:?}");
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let features = doc["features"].as_array().unwrap();
    assert!(features.len() > 1000);
    assert!(features
        .iter()
        .all(|f| f["properties"]["cell"] == "US4MD81M"));
}

#[test]
fn a_named_pipe_is_refused_without_waiting_for_a_writer() {
    let dir = tempfile::tempdir().unwrap();
    let Some(f) = fifo(dir.path(), "f.000") else {
        return; // no mkfifo on this system
    };
    let err = refused(
        &[
            "route",
            &f,
            "--from",
            "38.99,-76.37",
            "--to",
            "38.41,-76.349",
            "--draft",
            "2",
            "--cell",
            "50",
        ],
        3,
    );
    assert!(
        err.contains("it is a named pipe (FIFO), not a regular file"),
        "{err}"
    );
    // As a route to check, a zone file and a table of pairs.
    let route = fifo(dir.path(), "r.gpx").unwrap();
    let err = refused(&["check", &route, MD, "--draft", "2"], 2);
    assert!(err.contains("not a regular file"), "{err}");
    let zones = fifo(dir.path(), "z.geojson").unwrap();
    let err = refused(
        &[
            "route",
            MD,
            "--from",
            "38.99,-76.37",
            "--to",
            "38.41,-76.349",
            "--draft",
            "2",
            "--cell",
            "50",
            "--avoid-area",
            &zones,
        ],
        2,
    );
    assert!(err.contains("not a regular file"), "{err}");
    let pairs = fifo(dir.path(), "p.csv").unwrap();
    let (out, took) = bounded(&["batch", &pairs, MD, "--draft", "2", "--cell", "100"], &[]);
    assert!(took < DEADLINE);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("not a regular file"), "{err}");
}

#[test]
fn an_index_cache_linked_to_a_device_is_rebuilt_not_read() {
    let cache = tempfile::tempdir().unwrap();
    let root = repo("tests/data/noaa/US4MD81M");
    let root = root.to_str().unwrap();
    let env = [("ENCROUTE_CACHE_DIR", cache.path())];
    let (first, _) = bounded(&["info", root, "-q"], &env);
    assert!(first.status.success(), "{first:?}");
    let files: Vec<_> = std::fs::read_dir(cache.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(!files.is_empty(), "the first run writes its index cache");
    for f in &files {
        std::fs::remove_file(f).unwrap();
        std::os::unix::fs::symlink("/dev/zero", f).unwrap();
    }
    let (again, took) = bounded(&["info", root], &env);
    assert!(again.status.success(), "{again:?}");
    assert!(took < DEADLINE);
    // The problems of `plan info` name the cache and what it is; the cache is written anew.
    let text = String::from_utf8(again.stdout).unwrap();
    assert!(
        text.contains("cannot read the index cache (it is a character device, not a regular file); it is rebuilt"),
        "{text}"
    );
    assert!(files
        .iter()
        .all(|f| f.symlink_metadata().is_ok_and(|m| m.is_file())));
}

#[test]
fn lengths_past_their_bounds_are_refused_naming_the_range() {
    let route = |extra: &[&str]| {
        let mut args = vec![
            "route",
            MD,
            "--from",
            "38.99,-76.37",
            "--to",
            "38.41,-76.349",
            "--draft",
            "2",
            "-q",
        ];
        args.extend_from_slice(extra);
        refused(&args, 2)
    };
    assert_eq!(
        route(&["--comfort", "1e308"]).trim_end(),
        "plan: error: cannot build the grid: the comfort distance must be a number of metres from 0 to 10000, not 1e308"
    );
    assert!(route(&["--cell", "50", "--air-draft", "900"])
        .contains("the air draft must be a number of metres from 0 to 200, not 900"));
    let dir = tempfile::tempdir().unwrap();
    let gpx = dir.path().join("r.gpx");
    std::fs::write(
        &gpx,
        r#"<gpx version="1.1" creator="t" xmlns="http://www.topografix.com/GPX/1/1"><rte><rtept lat="38.70" lon="-76.40"/><rtept lat="38.72" lon="-76.40"/></rte></gpx>"#,
    )
    .unwrap();
    let err = refused(
        &[
            "check",
            gpx.to_str().unwrap(),
            MD,
            "--draft",
            "2",
            "--corridor",
            "1e308",
        ],
        2,
    );
    assert!(
        err.contains(
            "the corridor half-width must be a number of metres from 0 to 50000, not 1e308"
        ),
        "{err}"
    );
}

#[test]
fn a_goal_at_the_start_is_refused_on_one_grid_on_a_portfolio_and_in_a_batch() {
    let same = [
        "--from",
        "38.99,-76.37",
        "--to",
        "38°59.4'N 76°22.2'W",
        "--draft",
        "2",
        "-q",
    ];
    let sentence = "the goal is the start itself (38.990000, -76.370000); a route needs two different positions";
    let on_grid = refused(&[&["route", MD, "--cell", "200"][..], &same].concat(), 2);
    assert_eq!(
        on_grid.trim_end(),
        format!("plan: error: invalid option: {sentence}")
    );
    let dir = repo("tests/data/noaa");
    let portfolio = refused(&[&["route", dir.to_str().unwrap()][..], &same].concat(), 2);
    assert_eq!(portfolio, on_grid);
    let tmp = tempfile::tempdir().unwrap();
    let pairs = tmp.path().join("pairs.csv");
    std::fs::write(
        &pairs,
        "id,from_lat,from_lon,to_lat,to_lon\nhere,38.99,-76.37,38.99,-76.37\n",
    )
    .unwrap();
    let args = [
        "batch",
        pairs.to_str().unwrap(),
        MD,
        "--draft",
        "2",
        "--cell",
        "200",
        "-q",
    ];
    let (out, _) = bounded(&args, &[]);
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(line["id"], "here");
    assert_eq!(line["kind"], "option");
    assert_eq!(line["exit"], 2);
    assert_eq!(line["error"], format!("invalid option: {sentence}"));
}

#[test]
fn nan_is_not_a_number_rather_than_two_hemispheres() {
    let (out, _) = bounded(
        &[
            "route",
            MD,
            "--from",
            "NaN,-76.37",
            "--to",
            "38.41,-76.349",
            "--draft",
            "2",
        ],
        &[],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("cannot read \"NaN,-76.37\" as a position: \"NaN\" is not a number"),
        "{err}"
    );
}

#[test]
fn a_full_disk_under_standard_output_fails_naming_standard_output() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // not a Linux machine
    };
    for args in [&["info", MD][..], &["features", MD][..]] {
        let out = Command::new(env!("CARGO_BIN_EXE_plan"))
            .args(args)
            .current_dir(workspace_root())
            .stdout(full.try_clone().unwrap())
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(6), "plan {args:?}: {out:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.ends_with(
                "plan: error: cannot write to standard output: No space left on device (os error 28)\n"
            ),
            "plan {args:?}: {err}"
        );
    }
}

/// A pairs table in which an unclosed quote, an extra column and a short row each spoil
/// their own line: before the reader was strict, the quote merged every row after it into one
/// id and the run ended 0 with the rows lost.
#[test]
fn a_malformed_batch_row_is_named_and_every_good_row_is_planned() {
    let tmp = tempfile::tempdir().unwrap();
    let pairs = tmp.path().join("pairs.csv");
    let good = "38.99,-76.37,38.93,-76.40";
    std::fs::write(
        &pairs,
        format!(
            "id,from_lat,from_lon,to_lat,to_lon\n\
             a,{good}\n\"b,{good}\nc,{good}\nd,{good},extra\ne,38.99\n\"f, the pier\",{good}\n"
        ),
    )
    .unwrap();
    let args = [
        "batch",
        pairs.to_str().unwrap(),
        MD,
        "--draft",
        "2",
        "--cell",
        "200",
    ];
    let (out, _) = bounded(&args, &[]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let summary: Vec<(String, u64, bool)> = lines
        .iter()
        .map(|l| {
            let id = l["id"].as_str().map_or(l["id"].to_string(), str::to_owned);
            (id, l["line"].as_u64().unwrap(), l.get("error").is_none())
        })
        .collect();
    assert_eq!(
        summary,
        [
            ("a".to_string(), 2, true),
            ("2".to_string(), 3, false),
            ("c".to_string(), 4, true),
            ("d".to_string(), 5, false),
            ("e".to_string(), 6, false),
            ("f, the pier".to_string(), 7, true),
        ]
    );
    assert_eq!(
        lines[1]["error"],
        "the quote that opens field 1 is not closed on its line"
    );
    assert_eq!(
        lines[3]["error"],
        "the row has 6 fields but the header names 5 columns"
    );
    assert_eq!(
        lines[4]["error"],
        "the row has 2 fields but the header names 5 columns"
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("6 pairs in "), "{err}");
    assert!(err.contains(": 3 routes ("), "{err}");
    assert!(err.contains(", 3 without (3 option)"), "{err}");
}

#[test]
fn a_server_grid_budget_of_nothing_is_refused_before_it_serves() {
    for (option, value, range) in [
        ("--grid-memory", "0", "16..=1048576"),
        ("--grids", "0", "1..=256"),
    ] {
        let (out, took) = bounded(&["serve", MD, "--port", "0", option, value], &[]);
        assert_eq!(out.status.code(), Some(2), "{out:?}");
        assert!(took < DEADLINE);
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.starts_with(&format!("error: invalid value '{value}' for '{option} <"))
                && err.contains(&format!("{value} is not in {range}")),
            "{err}"
        );
    }
}

/// Before outputs were compared with inputs by identity, each of these ended 0 with the chart
/// (or its update) turned into GeoJSON, and two outputs of one name kept only the last.
#[test]
fn an_output_onto_an_input_or_onto_another_output_is_refused_and_nothing_is_touched() {
    let tmp = tempfile::tempdir().unwrap();
    let md = repo(MD);
    for ext in ["000", "001", "002", "003"] {
        std::fs::copy(
            md.with_extension(ext),
            tmp.path().join(format!("US4MD81M.{ext}")),
        )
        .unwrap();
    }
    let cell = tmp.path().join("US4MD81M.000");
    let update = tmp.path().join("US4MD81M.001");
    let before: Vec<Vec<u8>> = [&cell, &update]
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    let link = tmp.path().join("chart-link.000");
    std::os::unix::fs::symlink(&cell, &link).unwrap();
    let (cell_s, update_s, dir_s) = (
        cell.to_str().unwrap(),
        update.to_str().unwrap(),
        tmp.path().to_str().unwrap(),
    );
    let route = |chart: &str, outputs: &[&str]| {
        let mut args = vec![
            "route",
            chart,
            "--from",
            "38.99,-76.37",
            "--to",
            "38.93,-76.40",
            "--draft",
            "2",
            "--cell",
            "200",
            "-q",
        ];
        args.extend_from_slice(outputs);
        refused(&args, 6)
    };
    assert_eq!(
        route(cell_s, &["--out", cell_s]).trim_end(),
        format!("plan: error: cannot write {cell_s}: this command reads it; give the output another name")
    );
    let err = route(cell_s, &["--gpx", link.to_str().unwrap()]);
    assert!(
        err.contains(&format!("it is {cell_s}, which this command reads")),
        "{err}"
    );
    let err = route(dir_s, &["--rtz", update_s]);
    assert!(err.contains(&format!("cannot write {update_s}: ")), "{err}");
    let err = refused(&["features", dir_s, "-o", update_s, "-q"], 6);
    assert!(
        err.contains("which this command reads") || err.contains("reads it"),
        "{err}"
    );
    let out = tmp.path().join("r.json");
    let again = format!("{dir_s}/./r.json");
    let err = route(cell_s, &["--out", out.to_str().unwrap(), "--gpx", &again]);
    assert!(
        err.contains("another output of this command has that name"),
        "{err}"
    );
    let after: Vec<Vec<u8>> = [&cell, &update]
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    assert!(after == before, "the chart files are unchanged");
    let mut left: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(
        left,
        [
            "US4MD81M.000",
            "US4MD81M.001",
            "US4MD81M.002",
            "US4MD81M.003",
            "chart-link.000"
        ]
    );
}

/// The entries of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Before temporaries were removed on signals, SIGTERM during `plan batch --geojson-dir` left
/// a hidden directory of the routes written so far.
#[test]
fn an_interrupted_batch_leaves_no_temporary_behind() {
    for signal in ["INT", "TERM", "HUP"] {
        let tmp = tempfile::tempdir().unwrap();
        let pairs = tmp.path().join("pairs.csv");
        let mut table = String::from("id,from_lat,from_lon,to_lat,to_lon\n");
        for i in 0..5000 {
            table.push_str(&format!("r{i},38.99,-76.37,38.93,-76.40\n"));
        }
        std::fs::write(&pairs, table).unwrap();
        let out = tmp.path().join("routes");
        let mut child = Command::new(env!("CARGO_BIN_EXE_plan"))
            .args(["batch", pairs.to_str().unwrap(), MD, "--draft", "2"])
            .args([
                "--cell",
                "200",
                "-q",
                "--geojson-dir",
                out.to_str().unwrap(),
            ])
            .current_dir(workspace_root())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while !entries(tmp.path())
            .iter()
            .any(|n| n.starts_with(".routes."))
        {
            assert!(start.elapsed() < DEADLINE, "no staged directory appeared");
            assert!(child.try_wait().unwrap().is_none(), "the batch ended early");
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        let sent = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(
                start.elapsed() < DEADLINE * 2,
                "SIG{signal} did not end the batch"
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        assert_eq!(status.code(), Some(130), "SIG{signal}");
        assert_eq!(entries(tmp.path()), ["pairs.csv"], "SIG{signal}");
    }
}

/// What a run killed outright (SIGKILL) leaves beside an output is removed by the next run
/// that writes that output; a temporary of a live process is not touched.
#[test]
fn a_killed_runs_leftovers_go_at_the_next_run_in_the_same_place() {
    let tmp = tempfile::tempdir().unwrap();
    // Process ids stop well below 2^31 - 2 on Linux (pid_max is at most 2^22).
    let dead = tmp.path().join(".r.geojson.2147483646.Ab3x9.tmp");
    let live = tmp
        .path()
        .join(format!(".r.geojson.{}.Zz9.tmp", std::process::id()));
    std::fs::write(&dead, b"{\"type\":").unwrap();
    std::fs::write(&live, b"{").unwrap();
    let out = tmp.path().join("r.geojson");
    let (o, _) = bounded(
        &[
            "route",
            MD,
            "--from",
            "38.99,-76.37",
            "--to",
            "38.93,-76.40",
            "--draft",
            "2",
            "--cell",
            "200",
            "-q",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(0), "{o:?}");
    let mut want = vec![
        live.file_name().unwrap().to_string_lossy().into_owned(),
        "r.geojson".to_string(),
    ];
    if !cfg!(target_os = "linux") {
        want.push(dead.file_name().unwrap().to_string_lossy().into_owned());
    }
    want.sort();
    assert_eq!(entries(tmp.path()), want);
}

/// Before, a truncated update made `plan route` plan on update 0 without a word (only `plan
/// info` said so).
#[test]
fn a_truncated_update_stops_a_route_unless_stale_updates_are_allowed() {
    let tmp = tempfile::tempdir().unwrap();
    let md = repo(MD);
    for ext in ["000", "001", "002", "003"] {
        std::fs::copy(
            md.with_extension(ext),
            tmp.path().join(format!("US4MD81M.{ext}")),
        )
        .unwrap();
    }
    let update = tmp.path().join("US4MD81M.001");
    let bytes = std::fs::read(&update).unwrap();
    std::fs::write(&update, &bytes[..5000]).unwrap();
    let cache = tempfile::tempdir().unwrap();
    let env = [("ENCROUTE_CACHE_DIR", cache.path())];
    let cell = tmp.path().join("US4MD81M.000");
    let route = |chart: &Path, extra: &[&str]| {
        let mut args = vec![
            "route",
            chart.to_str().unwrap(),
            "--from",
            "38.99,-76.37",
            "--to",
            "38.93,-76.40",
            "--draft",
            "2",
        ];
        args.extend_from_slice(extra);
        bounded(&args, &env).0
    };
    let update_s = update.display().to_string();
    for (chart, extra) in [
        (cell.as_path(), &["--cell", "200"][..]),
        (tmp.path(), &[][..]),
    ] {
        let out = route(chart, extra);
        assert_eq!(out.status.code(), Some(3), "{out:?}");
        let stderr = String::from_utf8(out.stderr).unwrap();
        let err = stderr.lines().last().unwrap_or_default();
        assert!(
            err.starts_with(&format!(
                "plan: error: {update_s}: the update file cannot be decoded, so it and later ones are not applied: malformed data"
            )) && err.ends_with(
                "the chart would be used without it: restore the update files, or give --allow-stale-updates to use the chart as it is"
            ),
            "{err}"
        );
        let out = route(
            chart,
            &[extra, &["--allow-stale-updates", "--json"]].concat(),
        );
        assert_eq!(out.status.code(), Some(0), "{out:?}");
        let stderr = String::from_utf8(out.stderr).unwrap();
        let warning = stderr
            .lines()
            .find(|l| l.starts_with("warning: "))
            .unwrap_or_else(|| panic!("a warning: {stderr}"));
        assert!(
            warning.starts_with(&format!(
                "warning: {update_s}: the update file cannot be decoded"
            )) && warning.ends_with("planning on the cell without it (--allow-stale-updates)"),
            "{warning}"
        );
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert!(doc["distance_nm"].as_f64().unwrap() > 0.0);
    }
}
