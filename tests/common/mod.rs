//! What the library's end-to-end tests share: the repository's NOAA cells, paths in the
//! repository and a flood fill that finds water a route cannot reach. Each test file
//! (`mod common;`) uses a part. The tests that run the `plan` binary live with it in
//! `crates/cli/tests/`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

mod shared;

// Each test file uses a part.
#[allow(unused_imports)]
pub use shared::*;

/// A path relative to the repository root, made absolute.
pub fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}
