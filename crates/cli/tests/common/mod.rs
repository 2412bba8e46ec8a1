//! What the command line's end-to-end tests share: running the `plan` binary in the repository
//! and checking how it succeeded or failed, plus what every end-to-end test shares (the NOAA
//! cells, a flood fill that finds water a route cannot reach; `tests/common/shared.rs` at the
//! repository root). Each test file (`mod common;`) uses a part.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

#[path = "../../../../tests/common/shared.rs"]
mod shared;

// Each test file uses a part.
#[allow(unused_imports)]
pub use shared::*;

/// The repository root (the workspace), where the test charts lie: two levels above this
/// package.
pub fn workspace_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("crates/cli lies two levels below the repository root")
}

/// A path relative to the repository root, made absolute.
pub fn repo(rel: &str) -> PathBuf {
    workspace_root().join(rel)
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
    plan_in(workspace_root(), args)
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
