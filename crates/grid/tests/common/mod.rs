//! Helpers shared by the integration tests (each test file uses some of them).
#![allow(dead_code)]

use std::collections::VecDeque;
use std::path::PathBuf;

use encroute_grid::{Cell, NavGrid};

/// A path under the repository's `tests/data`.
pub fn data(rel: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data")).join(rel)
}

/// Is there a path of free cells from `a` to `b`, 8-connected, a diagonal move only when both
/// side cells are free (no corner cutting)?
pub fn connected(grid: &NavGrid, a: Cell, b: Cell) -> bool {
    let (w, h) = (i64::from(grid.width()), i64::from(grid.height()));
    let free = |r: i64, c: i64| {
        r >= 0 && c >= 0 && r < h && c < w && !grid.is_blocked((r * w + c) as usize)
    };
    let (ar, ac) = (i64::from(a.row), i64::from(a.col));
    if !free(ar, ac) || !free(i64::from(b.row), i64::from(b.col)) {
        return false;
    }
    let mut seen = vec![false; grid.len()];
    seen[(ar * w + ac) as usize] = true;
    let mut queue = VecDeque::from([(ar, ac)]);
    while let Some((r, c)) = queue.pop_front() {
        if (r, c) == (i64::from(b.row), i64::from(b.col)) {
            return true;
        }
        for dr in -1..=1 {
            for dc in -1..=1 {
                let (nr, nc) = (r + dr, c + dc);
                if (dr, dc) == (0, 0) || !free(nr, nc) {
                    continue;
                }
                if dr != 0 && dc != 0 && !(free(r + dr, c) && free(r, c + dc)) {
                    continue;
                }
                let i = (nr * w + nc) as usize;
                if !seen[i] {
                    seen[i] = true;
                    queue.push_back((nr, nc));
                }
            }
        }
    }
    false
}

/// Does the reason of the cell say "outside the charts' coverage"?
pub fn outside_coverage(grid: &NavGrid, index: usize) -> bool {
    grid.reason(index)
        .is_some_and(|r| matches!(r.origin(), encroute_grid::BlockCause::OutsideCoverage))
}
