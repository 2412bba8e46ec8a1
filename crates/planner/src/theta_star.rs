//! Theta*: any-angle search (Nash, Daniel, Koenig & Felner 2007) with a line-of-sight test
//! by exact supercover walk and a segment cost that integrates the safety weights of the
//! cells it crosses.
//!
//! A segment between two cell centres costs `Σ length inside cell k × w(k)` over the cells
//! it crosses (plain length without weights); it has line of sight when every cell it
//! touches, corner-touching cells included, is free. When a cell `s` is expanded, each
//! neighbour `s'` is offered both the grid move from `s` (path 1, priced the same way: half
//! the move in each cell) and the straight segment from `s`'s parent (path 2) when that has
//! line of sight; the cheaper one wins. Because path 1 is always offered and the Euclidean
//! heuristic is consistent, every cell is closed at a cost no higher than the best 8-connected
//! path priced with the same integrated cost, and the returned path cost is the exact cost
//! of its segments.

use encroute_grid::NavGrid;

use crate::search::{Entry, GridPath, Moves, SearchSpace, MAX_CELLS, NO_PARENT};
use crate::supercover::walk;

/// The integrated cost of the straight segment between the centres of cells `a` and `b`
/// (flat indices): metres, each metre weighted by the safety weight of the cell it lies in
/// when `weighted`. `None` when the segment touches a blocked cell (including a cell it only
/// touches at a corner) or either index is outside the grid.
pub fn segment_cost(grid: &NavGrid, a: usize, b: usize, weighted: bool) -> Option<f64> {
    if a >= grid.len() || b >= grid.len() {
        return None;
    }
    let moves = Moves::new(grid);
    segment(grid, &moves, a, b, weighted, f64::INFINITY)
}

/// True when the straight segment between the centres of cells `a` and `b` touches only free
/// cells (an exact supercover test, corners included).
pub fn line_of_sight(grid: &NavGrid, a: usize, b: usize) -> bool {
    segment_cost(grid, a, b, false).is_some()
}

/// Cost of the segment a→b, or `None` if it is blocked or its cost would reach `limit`.
#[inline]
fn segment(
    grid: &NavGrid,
    moves: &Moves,
    a: usize,
    b: usize,
    weighted: bool,
    limit: f64,
) -> Option<f64> {
    let w = moves.width;
    let len = moves.dist(a, b);
    let mut cost = 0.0;
    let ok = walk(w, (a / w, a % w), (b / w, b % w), len, |k, l| {
        if grid.is_blocked(k) {
            return false;
        }
        cost += if weighted {
            l * moves.weight(grid, k)
        } else {
            l
        };
        cost < limit
    });
    ok.then_some(cost)
}

/// The cheapest any-angle path found by Theta* from `start` to `goal` (flat indices), as its
/// turning points; `None` when either is blocked or outside the grid, or the goal cannot be
/// reached. `cost` is the integrated segment cost of the returned polyline.
pub fn theta_star(
    grid: &NavGrid,
    space: &mut SearchSpace,
    start: usize,
    goal: usize,
    weighted: bool,
) -> Option<GridPath> {
    if grid.len() > MAX_CELLS || start >= grid.len() || goal >= grid.len() {
        return None;
    }
    if grid.is_blocked(start) || grid.is_blocked(goal) {
        return None;
    }
    let moves = Moves::new(grid);
    let (gx, gy) = moves.pos(goal);
    let h = |r: usize, c: usize| {
        let (x, y) = moves.pos_rc(r, c);
        ((x - gx) * (x - gx) + (y - gy) * (y - gy)).sqrt()
    };
    space.prepare(grid.len(), moves.bucket_width());
    space.reach(start, 0.0, NO_PARENT);
    let h0 = h(start / moves.width, start % moves.width);
    space.heap.push(Entry::new(h0, h0, start));
    let mut expanded = 0usize;
    while let Some(e) = space.heap.pop() {
        let s = e.index();
        if space.is_closed(s) {
            continue;
        }
        let gs = space.g[s];
        space.close(s);
        expanded += 1;
        if s == goal {
            return Some(GridPath {
                cells: space.trace(goal),
                cost: gs,
                expanded,
            });
        }
        let ws = moves.weight(grid, s);
        let p = space.parent[s];
        let (gp, pp) = if p == NO_PARENT {
            (f64::INFINITY, 0)
        } else {
            (space.cost(p as usize), p as usize)
        };
        moves.for_each_move(grid, s, |j, rj, cj, len| {
            if space.is_closed(j) {
                return;
            }
            // Path 1: the grid move, half of it in each cell.
            let mut best = gs
                + if weighted {
                    0.5 * len * (ws + moves.weight(grid, j))
                } else {
                    len
                };
            let mut parent = s as u32;
            // Path 2: straight from s's parent, if it can beat path 1 at all (a segment costs
            // at least its length) and has line of sight.
            if gp.is_finite() {
                let bound = best.min(space.g[j]);
                if gp + moves.dist(pp, j) < bound {
                    if let Some(c) = segment(grid, &moves, pp, j, weighted, bound - gp) {
                        if gp + c < best {
                            best = gp + c;
                            parent = pp as u32;
                        }
                    }
                }
            }
            if best < space.g[j] {
                space.reach(j, best, parent);
                let hj = h(rj, cj);
                space.heap.push(Entry::new(best + hj, hj, j));
            }
        });
    }
    None
}
