//! A* with the Euclidean heuristic (the paper's plain A*).
//!
//! The heuristic is the metric straight-line distance to the goal. Every move costs at least
//! its length (safety weights are ≥ 1), so the heuristic is admissible and consistent, and A*
//! returns the optimal cost of the same weight mode, expanding no cell Dijkstra would not.

use encroute_grid::NavGrid;

use crate::search::{best_first, GridPath, Moves, SearchSpace};

/// The cheapest 8-connected path from `start` to `goal` by A* with the Euclidean heuristic,
/// or `None` when either is blocked or outside the grid, or the goal cannot be reached.
pub fn astar(
    grid: &NavGrid,
    space: &mut SearchSpace,
    start: usize,
    goal: usize,
    weighted: bool,
) -> Option<GridPath> {
    if goal >= grid.len() {
        return None;
    }
    let moves = Moves::new(grid);
    let (gx, gy) = moves.pos(goal);
    best_first(grid, space, start, goal, weighted, move |r, c| {
        let (x, y) = moves.pos_rc(r, c);
        ((x - gx) * (x - gx) + (y - gy) * (y - gy)).sqrt()
    })
}
