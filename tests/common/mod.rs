//! What the end-to-end tests share: the repository's NOAA cells, running the `plan` binary
//! and checking how it succeeded or failed, and a flood fill that finds water a route cannot
//! reach. Each test file (`mod common;`) uses a part.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use encroute::grid::NavGrid;
use encroute::s57::LonLat;
use serde_json::Value;

/// Chesapeake Bay, Annapolis to the Patuxent (with updates .001–.003).
pub const MD: &str = "tests/data/noaa/US4MD81M/US4MD81M.000";
/// The two adjacent Alaska cells.
pub const SI: &str = "tests/data/noaa/US5AK5SI/US5AK5SI.000";
pub const SJ: &str = "tests/data/noaa/US5AK5SJ/US5AK5SJ.000";
/// A third Alaska cell.
pub const QG: &str = "tests/data/noaa/US5AK5QG/US5AK5QG.000";

/// A path relative to the repository root, made absolute.
pub fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Runs `plan` with `args` in `dir`.
pub fn plan_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the plan binary runs")
}

/// Runs `plan` with `args` in the repository root.
pub fn plan(args: &[&str]) -> Output {
    plan_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// Runs a command that must succeed.
pub fn ok(args: &[&str]) -> Output {
    let out = plan(args);
    assert!(
        out.status.success(),
        "plan {args:?} failed ({:?}): {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Standard output as one JSON document.
pub fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

/// Runs a command that must fail with `code`: checks that nothing went to stdout and that
/// the error is one line (`plan: error: …`, or clap's `error: …` line, followed by its usage,
/// for usage errors). Returns that line.
pub fn fails(args: &[&str], code: i32) -> String {
    let out = plan(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "plan {args:?}: {err}");
    assert!(out.stdout.is_empty(), "plan {args:?} wrote to stdout");
    let first = err.lines().next().unwrap_or_default().to_owned();
    if code == 2 && first.starts_with("error:") {
        return first;
    }
    assert!(first.starts_with("plan: error: "), "{err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "more than one line: {err}"
    );
    first
}

/// The names of the files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The centre of a free cell that no navigable path joins to `from`'s cell: a flood fill over
/// the grid's moves (8 neighbours, no corner cutting), independent of the planner.
pub fn isolated_water(grid: &NavGrid, from: LonLat) -> LonLat {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let start = grid.index(grid.cell_of(from).unwrap()).unwrap();
    let mut seen = vec![false; grid.len()];
    let mut stack = vec![start];
    seen[start] = true;
    while let Some(i) = stack.pop() {
        let (r, c) = ((i / w) as i64, (i % w) as i64);
        for (dr, dc) in [
            (-1i64, -1i64),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ] {
            let (rr, cc) = (r + dr, c + dc);
            if rr < 0 || cc < 0 || rr >= h as i64 || cc >= w as i64 {
                continue;
            }
            let j = rr as usize * w + cc as usize;
            let side_a = rr as usize * w + c as usize;
            let side_b = r as usize * w + cc as usize;
            if seen[j]
                || grid.is_blocked(j)
                || (dr != 0 && dc != 0 && (grid.is_blocked(side_a) || grid.is_blocked(side_b)))
            {
                continue;
            }
            seen[j] = true;
            stack.push(j);
        }
    }
    let k = (0..grid.len())
        .find(|&k| !grid.is_blocked(k) && !seen[k])
        .expect("the chart has water the channel does not reach");
    grid.center_of(grid.cell(k))
}
