//! Any-angle search: Lazy Theta* (Nash, Koenig & Tovey 2010) with a line-of-sight test by
//! exact supercover walk and a segment cost that integrates the safety weights and the
//! rules' directional costs of the cells it crosses.
//!
//! A segment of bearing `θ` between two cell centres costs
//! `Σ length inside cell k × w(k) × factor(k) × lane_factor(lane(k), θ)` over the cells it
//! crosses (`w = 1` without weights; see [`encroute_grid::costs`]); it has line of sight when
//! every cell it touches, corner-touching cells included, is free, and it is refused when it
//! runs more than 90° (plus [`LANE_CROSSING_SLACK_DEG`](encroute_grid::costs::LANE_CROSSING_SLACK_DEG)) off the traffic of a lane in a cell it crosses for some length. When a
//! cell `s` is expanded, each neighbour `s'` is offered the grid move from `s` (path 1,
//! priced the same way: half the move in each cell; none when it runs against a lane) and
//! the straight segment from `s`'s parent (path 2). A cell whose assumed segment turns out
//! against a lane, with no closed neighbour's grid move allowed into it, is unreached again
//! until a later expansion offers it a way. Theta* walks path 2 for every neighbour; the lazy
//! variant assumes it, priced at its length times the grid's
//! [`min_factor`](encroute_grid::RuleCosts::min_factor) (a lower bound, since weights and
//! lane factors are at least 1), and walks it once, when `s'` comes off the open list: if the
//! segment is blocked, against a lane or dearer, `s'` takes the cheapest of the true segment
//! and the grid moves from its closed neighbours, and goes back on the list if that raised
//! its cost. One walk per cell instead of up to eight. The heuristic is the distance to the
//! goal times `min_factor`.
//!
//! Every cell is closed at its checked cost, and that cost is no higher than the best
//! 8-connected path priced with the same integrated cost (a closed neighbour's grid move is
//! always among the choices), so the returned path costs no more than that grid path and its
//! cost is the exact cost of its segments.

use encroute_grid::NavGrid;

use crate::search::{Entry, GridPath, Moves, SearchSpace, MAX_CELLS, NO_PARENT, PARENT_FLAG};
use crate::supercover::walk;

/// The integrated cost of the straight segment between the centres of cells `a` and `b`
/// (flat indices): metres, each metre weighted by the safety weight of the cell it lies in
/// when `weighted` and by that cell's rule costs for the segment's bearing (see the
/// [module](self)). `None` when the segment touches a blocked cell (including a cell it only
/// touches at a corner), runs against a lane, or either index is outside the grid.
pub fn segment_cost(grid: &NavGrid, a: usize, b: usize, weighted: bool) -> Option<f64> {
    if a >= grid.len() || b >= grid.len() {
        return None;
    }
    let moves = Moves::new(grid);
    segment(grid, &moves, a, b, weighted, f64::INFINITY)
}

/// True when the straight segment between the centres of cells `a` and `b` touches only free
/// cells (an exact supercover test, corners included). Only the geometry: a segment against
/// a lane has line of sight ([`segment_cost`] refuses it).
pub fn line_of_sight(grid: &NavGrid, a: usize, b: usize) -> bool {
    if a >= grid.len() || b >= grid.len() {
        return false;
    }
    let w = grid.width() as usize;
    walk(w, (a / w, a % w), (b / w, b % w), 1.0, |k, _| {
        !grid.is_blocked(k)
    })
}

/// Cost of the segment a→b, or `None` if it is blocked, against a lane, or its cost would
/// reach `limit`.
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
    let costs = grid.rule_costs();
    let plain = costs.is_none();
    let bearing = if plain {
        0.0
    } else {
        moves.bearing_between(a, b)
    };
    let mut cost = 0.0;
    let ok = walk(w, (a / w, a % w), (b / w, b % w), len, |k, l| {
        if grid.is_blocked(k) {
            return false;
        }
        let base = if weighted {
            l * moves.weight(grid, k)
        } else {
            l
        };
        if plain || l == 0.0 {
            cost += base;
        } else {
            match Moves::cell_factor(costs, k, bearing) {
                Some(f) => cost += base * f,
                None => return false,
            }
        }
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
    let m = f64::from(grid.rule_costs().min_factor());
    let (gx, gy) = moves.pos(goal);
    let h = |r: usize, c: usize| {
        let (x, y) = moves.pos_rc(r, c);
        m * ((x - gx) * (x - gx) + (y - gy) * (y - gy)).sqrt()
    };
    space.prepare(grid.len(), moves.bucket_width());
    space.reach(start, 0.0, NO_PARENT);
    let h0 = h(start / moves.width, start % moves.width);
    space.heap.push(Entry::new(h0, h0, start));
    // The integrated cost of the grid move of direction `dir` between neighbours `a` and `b`
    // (`len` metres), `None` against a lane in either.
    let step = |a: usize, b: usize, len: f64, dir: usize| {
        step_cost(grid, &moves, (a, b, dir), len, weighted)
    };
    let mut expanded = 0usize;
    while let Some(e) = space.heap.pop(|j| space.g[j].is_sign_negative()) {
        let s = e.index();
        if space.is_closed(s) {
            continue;
        }
        // An entry queued before the cell's cost was raised (checking an assumed segment can
        // raise it, unlike any other step of a search) is stale: the cell went back on the
        // list at its true cost, and expanding it now would close it too early.
        let hs = h(s / moves.width, s % moves.width);
        if e.f() < space.g[s] + hs {
            continue;
        }
        if space.parent[s] & PARENT_FLAG != 0 {
            // Reached by an assumed segment from its parent, priced at its length: price it
            // now, against the grid moves from the closed neighbours (the cell that offered the
            // segment is one of them, so the choice is never empty).
            let p = (space.parent[s] & !PARENT_FLAG) as usize;
            let assumed = space.g[s];
            let mut best = segment(grid, &moves, p, s, weighted, f64::INFINITY)
                .map_or(f64::INFINITY, |c| space.cost(p) + c);
            let mut parent = p as u32;
            moves.for_each_move(grid, s, |n, _, _, len, dir| {
                if space.is_closed(n) {
                    let Some(c) = step(n, s, len, OPPOSITE[dir]) else {
                        return;
                    };
                    let c = space.cost(n) + c;
                    if c < best {
                        best = c;
                        parent = n as u32;
                    }
                }
            });
            if best == f64::INFINITY {
                // No true way in yet (the segment runs against a lane and no closed
                // neighbour's grid move may enter): unreached again, until a move offers one.
                space.g[s] = f64::INFINITY;
                space.parent[s] = NO_PARENT;
                continue;
            }
            space.g[s] = best;
            space.parent[s] = parent;
            if best > assumed {
                // Dearer than it was queued for: back on the list at its true cost.
                space.heap.push(Entry::new(best + hs, hs, s));
                continue;
            }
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
        let p = space.parent[s];
        let (gp, pp) = if p == NO_PARENT {
            (f64::INFINITY, 0)
        } else {
            (space.cost(p as usize), p as usize)
        };
        moves.for_each_move(grid, s, |j, rj, cj, len, dir| {
            if space.is_closed(j) {
                return;
            }
            // Path 1, exact (infinite when the grid move runs against a lane); path 2 at its
            // lower bound, checked when `j` is popped.
            let path1 = step(s, j, len, dir).map_or(f64::INFINITY, |c| gs + c);
            let lower = gp + m * moves.dist(pp, j);
            let (cost, parent) = if gp.is_finite() && lower < path1 {
                (lower, pp as u32 | PARENT_FLAG)
            } else {
                (path1, s as u32)
            };
            if cost < space.g[j] {
                space.reach(j, cost, parent);
                let hj = h(rj, cj);
                space.heap.push(Entry::new(cost + hj, hj, j));
            }
        });
    }
    None
}

/// The opposite of each move direction of [`Moves::for_each_move`] (N↔S, W↔E, NW↔SE, NE↔SW).
const OPPOSITE: [usize; 8] = [1, 0, 3, 2, 7, 6, 5, 4];

/// The integrated cost of the grid move `a` → `b` of direction `dir` and `len` metres: half
/// of it in each cell, `None` when it runs against a lane in either.
#[inline]
fn step_cost(
    grid: &NavGrid,
    moves: &Moves,
    (a, b, dir): (usize, usize, usize),
    len: f64,
    weighted: bool,
) -> Option<f64> {
    let (wa, wb) = if weighted {
        (moves.weight(grid, a), moves.weight(grid, b))
    } else {
        (1.0, 1.0)
    };
    let costs = grid.rule_costs();
    if costs.is_none() {
        return Some(if weighted { 0.5 * len * (wa + wb) } else { len });
    }
    let bearing = moves.bearing.get(dir).copied().unwrap_or(0.0);
    let fa = Moves::cell_factor(costs, a, bearing)?;
    let fb = Moves::cell_factor(costs, b, bearing)?;
    Some(0.5 * len * (wa * fa + wb * fb))
}
