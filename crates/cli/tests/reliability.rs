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
