//! The fast exact search: A* with the octile distance that prunes symmetric paths where the
//! grid is uniform, in the manner of jump point search on weighted grids (Harabor &
//! Grastien 2011, 2014; JPSW, Carlson et al. 2023), written for this crate's cost model.
//!
//! Same moves (8-connected, no corner cutting), same cost per move as every other search
//! (`len × w(j) × factor(j) × lane_factor`, see [`search`](crate::search)), same optimal cost
//! as a weighted Dijkstra: the pruning only leaves out moves that an equally cheap or cheaper
//! path already makes.
//!
//! # Heuristic
//! The octile distance `k·dd + (a − k)·dx + (b − k)·dy` (`a` columns and `b` rows to the
//! goal, `k = min(a, b)`, cells `dx` × `dy` metres with diagonal `dd`) is the length of the
//! shortest 8-connected path on an empty grid, hence a metric on the cells: it never exceeds
//! the length of a move between neighbours (triangle inequality) nor, therefore, any move's
//! cost (every move costs at least its length times the grid's
//! [`min_factor`](encroute_grid::RuleCosts::min_factor), by which it is scaled). So it is
//! admissible and consistent, and it is the exact remaining cost across open water. Other
//! searches here use the Euclidean distance, up to 8 % less.
//!
//! # Pruning
//! A cell `x` is **uniform** when it and its 8 neighbours are navigable, lie in no traffic
//! lane and cost the same per metre (the same weight × factor; with the paper's weights that
//! is a 5 × 5 block of navigable cells, without weights a 3 × 3 block). The search remembers
//! by which move each cell was reached (a byte per cell: a bit per direction). A uniform cell
//! reached by a straight move `d` is left only by `d`; one reached by a diagonal `d = (dr, dc)`
//! only by `d`, `(dr, 0)` and `(0, dc)`; every other cell (and the start) by all 8 moves.
//!
//! **Why an optimal path survives.** Let `x` be uniform, reached optimally from its neighbour
//! `p = x − d`, and `n` a neighbour of `x` the rule leaves out. Inside the 3 × 3 block around
//! `x` every move costs its length times the same `c`, and there is a path from `p` to `n`
//! that avoids `x` (every cell of the block is navigable, so no corner is cut):
//! - `d` straight, `n` straight beside it (e.g. `d` = E, `n` = `x` + N): `p → n` diagonally,
//!   `dd < dx + dy`;
//! - `d` straight, `n` behind (`x` + NW, `x` + W): `p → p + N` or `n = p`, shorter;
//! - `d` diagonal (NE), `n` ∈ {W, NW, S, SE, SW} of `x`: `p + N`, `p + 2N`, `p + E`,
//!   `p + 2E`, `p` by one or two straight moves, each strictly shorter (`dy < dd + dx`,
//!   `2dy < 2dd`, …);
//! - `d` straight, `n` diagonal ahead (`d` = E, `n` = `x` + NE): `p → x + N` diagonally then
//!   `x + N → n` by `d`, exactly as long: the one tie.
//!
//! So whenever the move `x → n` lies on an optimal path to `n`, it is the tie, and the path
//! `p → x + N → n` is optimal too and ends with a straight move. By induction on the optimal
//! cost (moves cost more than 0): every cell `y` is reached by some state (cell, direction)
//! at its optimal cost. Take an optimal path to `y` and its last move `x → y`; `x` has an
//! optimal state; if its rule allows the move, done; otherwise it is the tie, and `x + N`
//! (cheaper than `y`) has an optimal state, whose rule allows the straight move to `y`
//! (the rule never leaves out a straight move on an optimal path: the only tie is diagonal).
//! The search keeps every optimal state: a cell reached again at the same cost (within a
//! relative 10⁻⁹, for rounding) by another move adds that move's bit, and a cell already
//! expanded is expanded again with the new bit (at most 8 times). Keeping more bits than
//! needed only adds moves, never removes one. A* with a consistent heuristic on this graph
//! therefore closes the goal at the optimal cost of the full graph.
//!
//! # Runs
//! A uniform cell reached by a straight move has one move left, the next cell of its run; one
//! reached diagonally has the next diagonal cell and the two straight runs of the diagonal's
//! parts. The search follows runs at once instead of queuing each cell (the jumps of jump
//! point search): a cell a run enters for the first time is recorded with its cost, parent
//! and move and counted as expanded by the run (a diagonal run sends out its two straight
//! runs from it). A run stops at the first cell that
//! - is not uniform, or is the goal: queued, to be expanded in full;
//! - was reached before: offered the run's cost like any move (above);
//! - lies more than [`RUN_WINDOW`] cells' length beyond the `f` of the cell the run left:
//!   queued, and the run goes on from it if the open list ever gets there. Unbounded runs
//!   record cells far past the optimal cost (on charts almost every run ends at the costlier
//!   ring of cells along a shore): measured 2 × slower.
//!
//! A run records cells before the open list would have reached them, so a recorded cell may
//! later be offered a cheaper cost; it then opens again like any cell. Every recorded or
//! closed cell has had its moves made at its recorded cost, and every cheaper cost offered
//! later is made good the same way, so when the goal comes off the open list the first cell
//! of an optimal path not yet settled at its optimal cost is queued with `f` at most the
//! optimum: the goal's cost is optimal.
//!
//! # Memory
//! The 12 bytes per cell of [`SearchSpace`] and one byte of arrival directions: 13 bytes per
//! cell, plus the open list. `expanded` counts the cells taken off the open list; the cells
//! runs record are not counted.

use encroute_grid::NavGrid;

use crate::landmarks::Landmarks;
use crate::search::{Entry, GridPath, Moves, SearchSpace, MAX_CELLS, NO_PARENT};

/// Bits of the 8 moves, in the order of [`Moves`] (N, S, W, E, NW, NE, SW, SE).
const N: u8 = 1;
const S: u8 = 1 << 1;
const W: u8 = 1 << 2;
const E: u8 = 1 << 3;
const NW: u8 = 1 << 4;
const NE: u8 = 1 << 5;
const SW: u8 = 1 << 6;
const SE: u8 = 1 << 7;
/// Every move: the start, and any cell that is not uniform.
pub(crate) const ALL: u8 = 0xFF;

/// The moves that leave a uniform cell reached by each move (see the module doc).
const CANONICAL: [u8; 8] = [N, S, W, E, NW | N | W, NE | N | E, SW | S | W, SE | S | E];

/// The moves that leave a uniform cell reached by any of the moves of a bit set.
const ALLOWED: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut m = 0;
    while m < 256 {
        let mut d = 0;
        while d < 8 {
            if m & (1 << d) != 0 {
                t[m] |= CANONICAL[d];
            }
            d += 1;
        }
        m += 1;
    }
    t
};

/// Two costs of one cell within this relative distance are the same cost (rounding of
/// sums taken in another order): the second move's bit joins the first's.
const TIE: f64 = 1e-9;

/// How far, in cells' length of `f`, a run goes beyond the `f` of the cell it left before it
/// queues its cell (measured fastest of 1, 2, 4, 8 and 16 on US4MD81M at 50 m; unbounded
/// runs took twice as long).
pub const RUN_WINDOW: f64 = 8.0;

/// The octile distance to the goal, in metres, times a scale (the grid's least cost per
/// metre).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Octile {
    row: f64,
    col: f64,
    dx: f64,
    dy: f64,
    /// `dd − dx − dy`, negative.
    saving: f64,
    scale: f64,
}

impl Octile {
    pub(crate) fn new(moves: &Moves, goal: usize, scale: f64) -> Self {
        Self {
            row: (goal / moves.width) as f64,
            col: (goal % moves.width) as f64,
            dx: moves.dx,
            dy: moves.dy,
            saving: moves.dd - moves.dx - moves.dy,
            scale,
        }
    }

    /// The distance from the cell at row `r`, column `c`.
    #[inline]
    pub(crate) fn at(&self, r: usize, c: usize) -> f64 {
        let a = (c as f64 - self.col).abs();
        let b = (r as f64 - self.row).abs();
        (a * self.dx + b * self.dy + a.min(b) * self.saving) * self.scale
    }
}

/// The cheapest 8-connected path from `start` to `goal` (flat cell indices), or `None` when
/// either is blocked or outside the grid, or the goal cannot be reached: the same cost as
/// [`dijkstra`](crate::dijkstra()) with the same `weighted`, found with far fewer cells
/// expanded (see the [module](self)).
pub fn fast(
    grid: &NavGrid,
    space: &mut SearchSpace,
    start: usize,
    goal: usize,
    weighted: bool,
) -> Option<GridPath> {
    let moves = Moves::new(grid);
    let octile = Octile::new(&moves, goal, f64::from(grid.rule_costs().min_factor()));
    let h = |_: usize, r: usize, c: usize| octile.at(r, c);
    pruned(grid, space, (start, goal), weighted, (h, h))
}

/// [`fast`] with the landmark bound as well: the heuristic is the larger of the octile
/// distance and the [`Landmarks`]' lower bound (see [`landmarks`](crate::landmarks)), the
/// same optimal cost with fewer cells expanded. Landmarks computed for another grid size
/// or weight mode are not used (plain [`fast`]).
pub fn fast_with_landmarks(
    grid: &NavGrid,
    space: &mut SearchSpace,
    (start, goal): (usize, usize),
    weighted: bool,
    landmarks: &Landmarks,
) -> Option<GridPath> {
    if landmarks.weighted() != weighted || landmarks.grid_cells() != grid.len() {
        return fast(grid, space, start, goal, weighted);
    }
    let moves = Moves::new(grid);
    let octile = Octile::new(&moves, goal, f64::from(grid.rule_costs().min_factor()));
    let alt = landmarks.towards(goal);
    let quick = |_: usize, r: usize, c: usize| octile.at(r, c);
    let h = |i: usize, r: usize, c: usize| octile.at(r, c).max(alt(i));
    pruned(grid, space, (start, goal), weighted, (h, quick))
}

/// The pruned A* of [`fast`] with a caller's heuristic `h(index, row, col)` in metres,
/// admissible for the cost model (already scaled), and a cheaper one `quick` (never above
/// `h`) for the runs' windows. When `h` is consistent the cost is optimal; the landmark
/// heuristic is consistent up to the rounding of its stored fields, and a cell is expanded
/// again whenever a cheaper path reaches it after its expansion.
pub(crate) fn pruned(
    grid: &NavGrid,
    space: &mut SearchSpace,
    (start, goal): (usize, usize),
    weighted: bool,
    (h, quick): (
        impl Fn(usize, usize, usize) -> f64,
        impl Fn(usize, usize, usize) -> f64,
    ),
) -> Option<GridPath> {
    if grid.len() > MAX_CELLS || start >= grid.len() || goal >= grid.len() {
        return None;
    }
    if grid.is_blocked(start) || grid.is_blocked(goal) {
        return None;
    }
    let moves = Moves::new(grid);
    let w = moves.width;
    let ends = (start, goal);
    let costs = grid.rule_costs();
    let rules = !costs.is_none();
    let cost = |i: usize, j: usize, dir: usize, len: f64| {
        let base = if weighted {
            len * moves.weight(grid, j)
        } else {
            len
        };
        if rules {
            Some(base * moves.rule_factor(costs, i, j, dir)?)
        } else {
            Some(base)
        }
    };
    // The 3 × 3 block of an open cell (its neighbours are inside the grid).
    let block = |i: usize| {
        [
            i - w - 1,
            i - w,
            i - w + 1,
            i - 1,
            i,
            i + 1,
            i + w - 1,
            i + w,
            i + w + 1,
        ]
    };
    // The cells a straight step `s` into the open cell `z` adds to the block of the uniform
    // cell it came from: the row (or column) beyond `z`.
    let beyond = |z: usize, s: usize| {
        let across = if s == 1 || s == 1usize.wrapping_neg() {
            w
        } else {
            1
        };
        let k = z.wrapping_add(s);
        [k, k.wrapping_add(across), k.wrapping_sub(across)]
    };
    // Every cell of `cells` has the factor of `i` and no lane.
    let same_rules = |i: usize, cells: &[usize]| {
        !rules || {
            let f = costs.factor(i);
            cells
                .iter()
                .all(|&k| costs.factor(k) == f && costs.lane(k).is_none())
        }
    };
    if grid.custom_weights().is_none() {
        if weighted {
            // Weight 1 in the whole block: every cell of it has no blocked neighbour.
            let clear = |i: usize| {
                grid.is_open(i) && {
                    let b = block(i);
                    b.iter().all(|&k| grid.is_open(k)) && same_rules(i, &b)
                }
            };
            let ahead = |z: usize, s: usize| {
                let b = beyond(z, s);
                b.iter().all(|&k| grid.is_open(k)) && same_rules(z, &b)
            };
            return run(grid, space, ends, &moves, ((h, quick), cost, clear, ahead));
        }
        let clear = |i: usize| grid.is_open(i) && same_rules(i, &block(i));
        let ahead = |z: usize, s: usize| grid.is_open(z) && same_rules(z, &beyond(z, s));
        return run(grid, space, ends, &moves, ((h, quick), cost, clear, ahead));
    }
    // A caller's weights: the whole block costs the same per metre.
    let per_metre = |k: usize| {
        let w = if weighted { moves.weight(grid, k) } else { 1.0 };
        w * f64::from(costs.factor(k))
    };
    let clear = |i: usize| {
        grid.is_open(i) && {
            let c = per_metre(i);
            block(i)
                .into_iter()
                .all(|k| costs.lane(k).is_none() && per_metre(k) == c)
        }
    };
    let ahead = |z: usize, _: usize| clear(z);
    run(grid, space, ends, &moves, ((h, quick), cost, clear, ahead))
}

/// The loop of [`pruned`]: `h(index, row, col)` the heuristic, `cost(i, j, dir, len)` the
/// move cost (`None`: no move), `clear(i)` whether cell `i` is uniform.
#[inline(always)]
fn run(
    grid: &NavGrid,
    space: &mut SearchSpace,
    (start, goal): (usize, usize),
    moves: &Moves,
    ((h, quick), cost, clear, ahead): (
        (
            impl Fn(usize, usize, usize) -> f64,
            impl Fn(usize, usize, usize) -> f64,
        ),
        impl Fn(usize, usize, usize, f64) -> Option<f64>,
        impl Fn(usize) -> bool,
        impl Fn(usize, usize) -> bool,
    ),
) -> Option<GridPath> {
    space.prepare(grid.len(), moves.bucket_width());
    if space.dirs.len() != grid.len() {
        space.dirs.clear();
        space.dirs.resize(grid.len(), 0);
    }
    let w = moves.width;
    let hf = |j: usize| h(j, j / w, j % w);
    let hq = |j: usize| quick(j, j / w, j % w);
    space.reach(start, 0.0, NO_PARENT);
    space.dirs[start] = ALL;
    let h0 = hf(start);
    space.heap.push(Entry::new(h0, h0, start));
    let mut expanded = 0usize;
    let window = RUN_WINDOW * moves.dx.max(moves.dy);
    while let Some(e) = space.heap.pop(|j| space.g[j].is_sign_negative()) {
        let i = e.index();
        if space.is_closed(i) {
            continue;
        }
        let gi = space.g[i];
        space.close(i);
        expanded += 1;
        if i == goal {
            return Some(GridPath {
                cells: space.trace(goal),
                cost: gi,
                expanded,
            });
        }
        let arrived = space.dirs[i];
        if arrived != ALL && clear(i) {
            let limit = gi + hq(i) + window;
            let allowed = ALLOWED[usize::from(arrived)];
            let ends = (goal, limit);
            expand_runs(
                grid,
                space,
                moves,
                (i, gi, allowed),
                ends,
                (&cost, &clear, &ahead),
                (&hf, &hq),
            );
        } else {
            moves.for_each_move(grid, i, |j, _, _, len, dir| {
                if let Some(c) = cost(i, j, dir, len) {
                    relax(space, (i, j), gi + c, 1 << dir, &hf);
                }
            });
        }
    }
    None
}

/// Expands the uniform cell `i` (cost `gi`) by the moves of `allowed`: a straight move as a
/// straight run, a diagonal one as a diagonal run (see the [module](self)), each ending at
/// `ends` (the goal, and the `f` limit of the runs' window).
#[allow(clippy::type_complexity)]
#[inline(always)]
fn expand_runs(
    grid: &NavGrid,
    space: &mut SearchSpace,
    moves: &Moves,
    (i, gi, allowed): (usize, f64, u8),
    ends: (usize, f64),
    (cost, clear, ahead): (
        &impl Fn(usize, usize, usize, f64) -> Option<f64>,
        &impl Fn(usize) -> bool,
        &impl Fn(usize, usize) -> bool,
    ),
    hs: (&impl Fn(usize) -> f64, &impl Fn(usize) -> f64),
) {
    let w = moves.width;
    // Index steps of the straight moves N, S, W, E, and their lengths.
    let straight = [w.wrapping_neg(), w, 1usize.wrapping_neg(), 1];
    let lengths = [moves.dy, moves.dy, moves.dx, moves.dx];
    moves.for_each_move(grid, i, |j, _, _, len, dir| {
        if allowed & (1 << dir) == 0 {
            return;
        }
        let Some(c) = cost(i, j, dir, len) else {
            return;
        };
        let step = j.wrapping_sub(i);
        if dir < 4 {
            run_straight(space, (i, gi), (step, c, dir), ends, (ahead, hs));
            return;
        }
        // The straight parts of the diagonal: N or S, then W or E; uniform water prices them
        // as from `i`.
        let part = |d: usize| {
            let c = cost(i, i.wrapping_add(straight[d]), d, lengths[d]);
            (straight[d], c.unwrap_or(f64::INFINITY), d)
        };
        let parts = [part((dir - 4) / 2), part(2 + (dir - 4) % 2)];
        run_diagonal(
            space,
            (i, gi),
            (step, c, dir),
            parts,
            ends,
            (clear, ahead, hs),
        );
    });
}

/// Follows the straight run from the uniform cell `i` (cost `gi`) in direction `dir` (index
/// step `step`, each move costing `c`, the same across uniform water) without queuing it:
/// each cell the run enters for the first time is recorded as expanded (its only move is the
/// next one of the run); the run stops at the first cell that is not uniform or is the goal
/// (queued, to be expanded in full) or that was reached before (offered the run's cost like
/// any move).
#[inline(always)]
fn run_straight(
    space: &mut SearchSpace,
    (i, gi): (usize, f64),
    (step, c, dir): (usize, f64, usize),
    (goal, limit): (usize, f64),
    (ahead, (h, hq)): (
        &impl Fn(usize, usize) -> bool,
        (&impl Fn(usize) -> f64, &impl Fn(usize) -> f64),
    ),
) {
    let bit = 1u8 << dir;
    let (mut prev, mut g) = (i, gi);
    loop {
        // cannot leave the grid: every cell before `z` on the run is uniform, so its
        // neighbours are inside the grid
        let z = prev.wrapping_add(step);
        g += c;
        let uniform = || ahead(z, step);
        if !enter(space, (prev, z, g, bit), (goal, limit), uniform, (h, hq)) {
            return;
        }
        prev = z;
    }
}

/// Follows the diagonal run from the uniform cell `i` like [`run_straight`], each cell it
/// records sending out the two straight runs of its diagonal's parts (`parts`: step, cost
/// and direction of each).
#[inline(always)]
fn run_diagonal(
    space: &mut SearchSpace,
    (i, gi): (usize, f64),
    (step, c, dir): (usize, f64, usize),
    parts: [(usize, f64, usize); 2],
    (goal, limit): (usize, f64),
    (clear, ahead, (h, hq)): (
        &impl Fn(usize) -> bool,
        &impl Fn(usize, usize) -> bool,
        (&impl Fn(usize) -> f64, &impl Fn(usize) -> f64),
    ),
) {
    let bit = 1u8 << dir;
    let (mut prev, mut g) = (i, gi);
    loop {
        let z = prev.wrapping_add(step);
        g += c;
        if !enter(
            space,
            (prev, z, g, bit),
            (goal, limit),
            || clear(z),
            (h, hq),
        ) {
            return;
        }
        for part in parts {
            run_straight(space, (z, g), part, (goal, limit), (ahead, (h, hq)));
        }
        prev = z;
    }
}

/// One step of a run from `prev` into `z` at cost `g` by the move with bit `bit`: a cell
/// reached before is offered the cost like any move, a new one is recorded; a new cell that
/// is the goal, lies past the window's `limit` or is not `uniform` is queued. True when the
/// run goes on from `z` (recorded as expanded).
#[inline(always)]
fn enter(
    space: &mut SearchSpace,
    (prev, z, g, bit): (usize, usize, f64, u8),
    (goal, limit): (usize, f64),
    uniform: impl FnOnce() -> bool,
    (h, hq): (&impl Fn(usize) -> f64, &impl Fn(usize) -> f64),
) -> bool {
    if space.g[z] != f64::INFINITY {
        relax(space, (prev, z), g, bit, h);
        return false;
    }
    space.reach(z, g, prev as u32);
    space.dirs[z] = bit;
    if z == goal || g + hq(z) > limit || !uniform() {
        let hz = h(z);
        space.heap.push(Entry::new(g + hz, hz, z));
        return false;
    }
    space.close(z);
    true
}

/// Offers cell `j` the cost `ng` by the move with bit `bit` from `i`: a first or strictly
/// cheaper cost replaces the cell's cost, parent and moves and queues it; the same cost (within
/// [`TIE`]) by a move not yet recorded adds its bit and queues the cell again if it was
/// expanded (or if the cost went down by the rounding).
#[inline(always)]
fn relax(
    space: &mut SearchSpace,
    (i, j): (usize, usize),
    ng: f64,
    bit: u8,
    h: &impl Fn(usize) -> f64,
) {
    let gj = space.g[j];
    let old = gj.abs();
    if ng < old * (1.0 - TIE) || old == f64::INFINITY {
        // A closed cell has its optimal cost under a consistent heuristic unless a straight
        // run recorded it early, or the landmarks' rounding: then it opens again.
        space.reach(j, ng, i as u32);
        space.dirs[j] = bit;
        let hj = h(j);
        space.heap.push(Entry::new(ng + hj, hj, j));
    } else if ng <= old * (1.0 + TIE) && space.dirs[j] & bit == 0 {
        space.dirs[j] |= bit;
        let better = ng < old;
        if better {
            space.parent[j] = i as u32;
        }
        if gj.is_sign_negative() || better {
            space.g[j] = ng.min(old);
            let hj = h(j);
            space.heap.push(Entry::new(space.g[j] + hj, hj, j));
        }
    }
}
