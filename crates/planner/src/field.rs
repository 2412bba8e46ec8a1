//! Cost-to-go fields: one backward Dijkstra from a goal settles the optimal cost from every
//! cell that can reach it, so that every later route towards that goal (a vessel that
//! drifted off its track, several vessels bound for one harbour) is read off the field in
//! time proportional to its length.
//!
//! The sweep runs the grid's own cost model backwards: a cell `u` is offered
//! `cost(v) + cost(u → v)` from each settled neighbour `v`, where `cost(u → v)` is the move
//! of [`search`](crate::search) (the weight and rule costs of `v`, the lane rules of both
//! cells for the move's bearing), so the directed costs of traffic lanes are honoured. Each
//! cell keeps the move towards the neighbour it was settled from: following those moves from
//! any cell walks a shortest-path tree to the goal, an optimal path under the same model as
//! every exact search of this crate.
//!
//! # Memory
//! A field keeps **5 bytes per cell**: the move to take (1 byte) and the cost to go rounded
//! down to an `f32` (4 bytes; a route's own cost is summed exactly along its cells). The
//! sweep itself uses the planner's search buffers.

use std::borrow::Borrow;
use std::time::{Duration, Instant};

use encroute_grid::{Cell, NavGrid};
use encroute_s57::LonLat;

use crate::error::{Endpoint, PlanError};
use crate::metrics;
use crate::plan::{check, check_ends, no_path, resolve, PlanOptions, Route, Snap};
use crate::search::{grid_path_cost, Entry, GridPath, Moves, SearchSpace, NO_PARENT, STEPS};
use crate::{smooth, turns};

/// The move index (in the order of the search's moves: N, S, W, E, NW, NE, SW, SE) of the
/// reverse of each move.
const OPPOSITE: [usize; 8] = [1, 0, 3, 2, 7, 6, 5, 4];
/// The move of a cell that cannot reach the goal (or is the goal).
const NONE: u8 = u8::MAX;

/// Settles, with Dijkstra's algorithm, every cell that `source` can reach (`towards` false:
/// the cost from `source`) or that can reach `source` (`towards` true: the cost to it), in
/// `space`: each settled cell's cost is stored negated (closed) and its parent is the
/// neighbour it was settled from. Returns the number of cells settled.
pub(crate) fn sweep(
    grid: &NavGrid,
    space: &mut SearchSpace,
    source: usize,
    weighted: bool,
    towards: bool,
) -> usize {
    let moves = Moves::new(grid);
    space.prepare(grid.len(), moves.bucket_width());
    if source >= grid.len() || grid.is_blocked(source) {
        return 0;
    }
    space.reach(source, 0.0, NO_PARENT);
    space.heap.push(Entry::new(0.0, 0.0, source));
    let mut settled = 0;
    while let Some(e) = space.heap.pop(|j| space.g[j].is_sign_negative()) {
        let v = e.index();
        if space.is_closed(v) {
            continue;
        }
        let gv = space.g[v];
        space.close(v);
        settled += 1;
        moves.for_each_move(grid, v, |u, _, _, len, dir| {
            let step = if towards {
                (u, v, OPPOSITE[dir])
            } else {
                (v, u, dir)
            };
            let Some(c) = moves.move_cost(grid, weighted, step, len) else {
                return;
            };
            let ng = gv + c;
            if ng < space.g[u] {
                space.reach(u, ng, v as u32);
                space.heap.push(Entry::new(ng, 0.0, u));
            }
        });
    }
    settled
}

/// The optimal cost to one goal from every cell that can reach it, and the move towards it;
/// made by [`Planner::field_to`](crate::Planner::field_to) (borrowing the grid) or
/// [`Field::new`] (with any handle on it, such as an `Arc<NavGrid>`).
#[derive(Debug, Clone)]
pub struct Field<G: Borrow<NavGrid>> {
    grid: G,
    goal: usize,
    /// The goal position given (before any snap).
    goal_at: LonLat,
    options: PlanOptions,
    goal_snap: Option<Snap>,
    /// Per cell: the index of the move towards the goal, [`NONE`] when none.
    next: Vec<u8>,
    /// Per cell: the cost to go rounded down to `f32`, infinity when the goal is out of reach.
    cost: Vec<f32>,
    reached: usize,
    elapsed: Duration,
}

impl<G: Borrow<NavGrid>> Field<G> {
    /// The field towards `goal` on the grid `grid` holds (see
    /// [`Planner::field_to`](crate::Planner::field_to), which borrows the grid and reuses its
    /// planner's buffers).
    ///
    /// # Errors
    /// As [`Planner::field_to`](crate::Planner::field_to).
    pub fn new(grid: G, goal: LonLat, options: &PlanOptions) -> Result<Self, PlanError> {
        let g = grid.borrow();
        check(g, options)?;
        let mut snaps = Vec::new();
        let at = resolve(g, Endpoint::Goal, goal, options.snap, &mut snaps)?;
        let mut space = SearchSpace::new();
        Ok(Self::compute(
            grid,
            &mut space,
            (at, goal),
            options,
            snaps.pop(),
        ))
    }

    /// Sweeps `grid` backwards from the goal cell `goal` (flat index, free; with the position
    /// given for it) with the search buffers `space`.
    pub(crate) fn compute(
        grid: G,
        space: &mut SearchSpace,
        (goal, goal_at): (usize, LonLat),
        options: &PlanOptions,
        goal_snap: Option<Snap>,
    ) -> Self {
        let t0 = Instant::now();
        let g = grid.borrow();
        let reached = sweep(g, space, goal, options.weights, true);
        let w = g.width() as usize;
        let mut next = vec![NONE; g.len()];
        let mut cost = vec![f32::INFINITY; g.len()];
        for &t in &space.touched {
            let u = t as usize;
            if !space.is_closed(u) {
                continue;
            }
            cost[u] = round_down(space.cost(u));
            let v = space.parent[u];
            if v != NO_PARENT {
                let v = v as usize;
                let (dr, dc) = (
                    (v / w) as i64 - (u / w) as i64,
                    (v % w) as i64 - (u % w) as i64,
                );
                // cannot fail: a parent is one of the 8 neighbours
                next[u] = Moves::dir_of(dr, dc).unwrap_or(0) as u8;
            }
        }
        Self {
            grid,
            goal,
            goal_at,
            options: *options,
            goal_snap,
            next,
            cost,
            reached,
            elapsed: t0.elapsed(),
        }
    }

    /// The goal's cell.
    pub fn goal(&self) -> Cell {
        self.grid.borrow().cell(self.goal)
    }

    /// The grid.
    pub fn grid(&self) -> &NavGrid {
        self.grid.borrow()
    }

    /// The options routes from this field are made with (weights, smoothing, snapping).
    pub fn options(&self) -> &PlanOptions {
        &self.options
    }

    /// Number of cells that can reach the goal (the goal included).
    pub fn reached(&self) -> usize {
        self.reached
    }

    /// How long the sweep took.
    pub fn elapsed(&self) -> Duration {
        self.elapsed
    }

    /// Bytes the field keeps (5 per cell of the grid).
    pub fn memory_bytes(&self) -> usize {
        self.next.capacity() + self.cost.capacity() * std::mem::size_of::<f32>()
    }

    /// The optimal cost from the cell at `index` to the goal, rounded down to `f32`
    /// precision; `None` when the goal cannot be reached from it.
    pub fn cost_to_go(&self, index: usize) -> Option<f64> {
        self.cost
            .get(index)
            .map(|&c| f64::from(c))
            .filter(|c| c.is_finite())
    }

    /// The optimal grid path from the cell at `index` to the goal, every cell of it, with its
    /// exact cost (summed along the path) and `expanded` the number of cells followed;
    /// `None` when the goal cannot be reached from it.
    pub fn path_from(&self, index: usize) -> Option<GridPath> {
        self.cost_to_go(index)?;
        let grid = self.grid.borrow();
        let w = grid.width() as i64;
        let mut cells = vec![index as u32];
        let mut at = index;
        while at != self.goal && cells.len() <= self.reached {
            let (dr, dc) = *STEPS.get(usize::from(self.next[at]))?;
            at = (at as i64 + dr * w + dc) as usize;
            cells.push(at as u32);
        }
        let cost = grid_path_cost(grid, &cells, self.options.weights);
        Some(GridPath {
            expanded: cells.len(),
            cells,
            cost,
        })
    }

    /// The optimal route from `start` to the field's goal, smoothed when the field's options
    /// say so, with its metrics: the same route [`Planner::plan`](crate::Planner::plan) gives
    /// with an exact algorithm (the same cost; among equally cheap paths it may take another),
    /// in time proportional to the route. `nodes_traversed` counts the cells followed.
    ///
    /// # Errors
    /// [`PlanError::OutsideGrid`] or [`PlanError::Blocked`] for the start as
    /// [`Planner::plan`](crate::Planner::plan) (snapped if the options allow);
    /// [`PlanError::NoPath`] when the goal cannot be reached from it;
    /// [`PlanError::InvalidOption`] for a start at the goal position itself.
    pub fn route_from(&self, start: LonLat) -> Result<Route, PlanError> {
        check_ends(start, self.goal_at)?;
        let grid = self.grid.borrow();
        let mut snaps = Vec::new();
        let s = resolve(grid, Endpoint::Start, start, self.options.snap, &mut snaps)?;
        snaps.extend(self.goal_snap);
        let t0 = Instant::now();
        let found = self
            .path_from(s)
            .ok_or_else(|| no_path(grid, s, self.goal))?;
        let search_time = t0.elapsed();
        let waypoints = if self.options.smooth {
            smooth::smooth(grid, &found.cells)
        } else {
            found.cells.clone()
        };
        let (waypoints, turns) = turns::after_smoothing(grid, waypoints, self.options.smooth);
        let metrics = metrics::measure(grid, &waypoints, found.expanded, search_time, found.cost);
        Ok(Route {
            options: self.options,
            path: metrics::as_cells(grid, &found.cells),
            waypoint_cells: metrics::as_cells(grid, &waypoints),
            waypoints: metrics::centres(grid, &waypoints),
            cost: found.cost,
            snaps,
            turns,
            metrics,
        })
    }
}

/// The largest `f32` not above `x` (`x` ≥ 0; infinity stays infinity).
pub(crate) fn round_down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) > x && y > 0.0 {
        f32::from_bits(y.to_bits() - 1)
    } else {
        y
    }
}

/// The smallest `f32` not below `x` (`x` ≥ 0; infinity stays infinity).
pub(crate) fn round_up(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) < x && y.is_finite() {
        f32::from_bits(y.to_bits() + 1)
    } else {
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_brackets_the_value() {
        for x in [
            0.0,
            1e-3,
            0.1,
            1.0 / 3.0,
            12_345.678_9,
            1e7 + 0.3,
            f64::INFINITY,
        ] {
            assert!(
                f64::from(round_down(x)) <= x && f64::from(round_up(x)) >= x,
                "{x}"
            );
        }
        assert_eq!(round_down(0.5), 0.5);
        assert_eq!(round_up(0.5), 0.5);
    }
}
