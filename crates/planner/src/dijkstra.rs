//! Dijkstra's algorithm on the 8-connected grid: the exact reference every other planner is
//! checked against.
//!
//! Move costs are the metric move lengths, times the safety weight of the cell entered when
//! `weighted` (paper eq. 1); all are positive, so the first time the goal is closed its cost
//! is optimal.

use encroute_grid::NavGrid;

use crate::search::{best_first, GridPath, SearchSpace};

/// The cheapest 8-connected path from `start` to `goal` (flat cell indices), or `None` when
/// either is blocked or outside the grid, or the goal cannot be reached.
///
/// Diagonal moves never cut the corner of a blocked cell. `expanded` counts every closed
/// cell, the goal included.
pub fn dijkstra(
    grid: &NavGrid,
    space: &mut SearchSpace,
    start: usize,
    goal: usize,
    weighted: bool,
) -> Option<GridPath> {
    best_first(grid, space, start, goal, weighted, |_, _| 0.0)
}
