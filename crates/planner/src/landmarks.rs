//! Landmark heuristics (ALT: A*, landmarks, triangle inequality; Goldberg & Harrelson 2005)
//! for a grid that serves many routes.
//!
//! For a landmark `L`, the exact costs `d(v, L)` (to it) and `d(L, v)` (from it) of every
//! cell give two lower bounds on the cost from `v` to a goal `t`, by the triangle inequality
//! on the grid's directed costs (a move costs the weight of the cell it enters, and lanes
//! are directional, so `d(u, v) ≠ d(v, u)` in general):
//!
//! ```text
//! d(v, t) ≥ d(v, L) − d(t, L)        d(v, t) ≥ d(L, t) − d(L, v)
//! ```
//!
//! The [fast search](crate::fast) uses the largest of these over all landmarks and the
//! octile distance. With exact fields each bound is admissible and consistent (`d(u, L) ≤
//! cost(u → v) + d(v, L)`, likewise from `L`), and so is their maximum. The fields are
//! stored as `f32`, `d(·, L)` rounded down and `d(L, ·)` rounded up, and the goal's own
//! values are widened by one `f32` step the other way, so each bound stays a lower bound.
//! Rounding could still make two neighbours' bounds differ by up to two `f32` steps (`ε`)
//! more than the move between them costs; the bounds are therefore scaled by `1 − η` with
//! `η = 2ε / c_min` (`c_min` the cheapest move of the grid, `ε` taken at the largest stored
//! cost), which makes them consistent again: `(1 − η)(c + 2ε) ≤ c` for every move cost
//! `c ≥ c_min`. On US4MD81M at 25 m `η` is about 0.2 %. A consistent heuristic closes every
//! cell at its optimal cost, so the search never opens a cell twice for the rounding.
//!
//! Landmarks are chosen by farthest-point selection in the largest body of water (the one a
//! sweep from a free cell reaches most of): the first is the cell farthest from a free cell
//! near the grid's centre, each next one the cell whose cost from the landmarks so far is
//! largest. Landmarks on the far ends of the water give tight bounds for routes that run
//! towards or away from them; a route in a smaller, separate water gets the octile distance
//! alone.
//!
//! # Memory
//! **8 bytes per cell per landmark** (two `f32` fields), interleaved so that the bounds of one
//! cell share a cache line (up to 8 landmarks in 64 bytes).

use encroute_grid::NavGrid;

use crate::field::{round_down, round_up, sweep};
use crate::search::SearchSpace;

/// Precomputed landmark fields for one grid and one weight mode.
#[derive(Debug, Clone)]
pub struct Landmarks {
    cells: Vec<usize>,
    weighted: bool,
    /// Per cell, per landmark: `d(cell, L)` rounded down, then `d(L, cell)` rounded up.
    bounds: Vec<f32>,
    len: usize,
    /// `1 − η`: the scale that keeps the rounded bounds consistent.
    scale: f64,
}

impl Landmarks {
    /// Chooses `k` landmarks on `grid` and computes their fields for the cost model with
    /// (`weighted`) or without the safety weights (2 Dijkstra sweeps of the reachable water
    /// per landmark, the from-sweeps one after another because each choice needs the last,
    /// the to-sweeps two at a time). Fewer are chosen when the water has fewer cells.
    pub fn new(grid: &NavGrid, k: usize, weighted: bool) -> Self {
        let mut space = SearchSpace::new();
        let n = grid.len();
        let mut cells = Vec::new();
        let mut from: Vec<Vec<f32>> = Vec::new();
        let mut nearest = vec![f64::INFINITY; n];
        if let Some(seed) = largest_water(grid, &mut space, weighted) {
            sweep(grid, &mut space, seed, weighted, false);
            let mut pick = farthest(&space);
            while let Some(l) = pick {
                if cells.len() == k || cells.contains(&l) {
                    break;
                }
                sweep(grid, &mut space, l, weighted, false);
                let mut field = vec![f32::INFINITY; n];
                for &t in &space.touched {
                    let t = t as usize;
                    let d = space.cost(t);
                    field[t] = round_up(d);
                    nearest[t] = nearest[t].min(d);
                }
                cells.push(l);
                from.push(field);
                pick = farthest_of(&nearest);
            }
        }
        let to = to_fields(grid, &cells, weighted);
        let k = cells.len();
        let mut bounds = vec![f32::INFINITY; n * 2 * k];
        for (l, (t, f)) in to.iter().zip(&from).enumerate() {
            for (v, b) in bounds.chunks_exact_mut(2 * k).enumerate() {
                b[2 * l] = t[v];
                b[2 * l + 1] = f[v];
            }
        }
        let largest = bounds
            .iter()
            .filter(|b| b.is_finite())
            .fold(0.0f32, |a, &b| a.max(b));
        let (dx, dy) = grid.cell_size_m();
        let cheapest = dx.min(dy) * f64::from(grid.rule_costs().min_factor());
        // Two f32 steps at the largest cost (2^-23 relative each), over the cheapest move.
        let eta = 2.0 * f64::from(largest) * 2f64.powi(-23) * 2.0 / cheapest;
        Self {
            cells,
            weighted,
            bounds,
            len: n,
            scale: (1.0 - eta).max(0.0),
        }
    }

    /// The landmarks' cells (flat indices).
    pub fn cells(&self) -> &[usize] {
        &self.cells
    }

    /// Whether the fields were computed with the safety weights.
    pub fn weighted(&self) -> bool {
        self.weighted
    }

    /// Number of cells of the grid the fields were computed for.
    pub fn grid_cells(&self) -> usize {
        self.len
    }

    /// Bytes the fields keep (8 per cell per landmark).
    pub fn memory_bytes(&self) -> usize {
        self.bounds.capacity() * std::mem::size_of::<f32>()
    }

    /// The landmark lower bound on the cost from any cell to `goal`, as a function of the
    /// cell's flat index (0 where no landmark says anything, infinity where the goal cannot
    /// be reached).
    pub(crate) fn towards(&self, goal: usize) -> impl Fn(usize) -> f64 + '_ {
        let k = self.cells.len();
        // Upper bounds of d(t, L) and lower bounds of d(L, t), one f32 step out.
        let mut at_goal = vec![0.0f64; 2 * k];
        if let Some(b) = self.bounds.get(goal * 2 * k..(goal + 1) * 2 * k) {
            for l in 0..k {
                at_goal[2 * l] = f64::from(step_up(b[2 * l]));
                at_goal[2 * l + 1] = f64::from(step_down(b[2 * l + 1]));
            }
        }
        let scale = self.scale;
        move |v: usize| {
            let Some(b) = self.bounds.get(v * 2 * k..(v + 1) * 2 * k) else {
                return 0.0;
            };
            let mut h: f64 = 0.0;
            for l in 0..k {
                // NaN (infinity minus infinity: neither cell reaches the landmark, or the
                // landmark neither) is ignored by `max`.
                h = h.max(f64::from(b[2 * l]) - at_goal[2 * l]);
                h = h.max(at_goal[2 * l + 1] - f64::from(b[2 * l + 1]));
            }
            h * scale
        }
    }
}

/// The to-fields `d(·, L)` rounded down, two sweeps at a time.
fn to_fields(grid: &NavGrid, cells: &[usize], weighted: bool) -> Vec<Vec<f32>> {
    let one = |l: usize| {
        let mut space = SearchSpace::new();
        sweep(grid, &mut space, l, weighted, true);
        let mut field = vec![f32::INFINITY; grid.len()];
        for &t in &space.touched {
            field[t as usize] = round_down(space.cost(t as usize));
        }
        field
    };
    let mut out = Vec::with_capacity(cells.len());
    for pair in cells.chunks(2) {
        match pair {
            [a, b] => {
                let (fa, fb) = rayon::join(|| one(*a), || one(*b));
                out.push(fa);
                out.push(fb);
            }
            [a] => out.push(one(*a)),
            _ => {}
        }
    }
    out
}

/// The next `f32` above `x` (infinity stays).
fn step_up(x: f32) -> f32 {
    if x.is_finite() {
        if x == 0.0 {
            f32::from_bits(1)
        } else {
            f32::from_bits(x.to_bits() + 1)
        }
    } else {
        x
    }
}

/// The next `f32` below `x`, not below 0 (infinity stays).
fn step_down(x: f32) -> f32 {
    if x.is_finite() && x > 0.0 {
        f32::from_bits(x.to_bits() - 1)
    } else {
        x
    }
}

/// The settled cell of `space` with the largest cost.
fn farthest(space: &SearchSpace) -> Option<usize> {
    space
        .touched
        .iter()
        .map(|&t| t as usize)
        .filter(|&t| space.is_closed(t))
        .max_by(|&a, &b| space.cost(a).total_cmp(&space.cost(b)).then(b.cmp(&a)))
}

/// The cell with the largest finite cost in `nearest`.
fn farthest_of(nearest: &[f64]) -> Option<usize> {
    nearest
        .iter()
        .enumerate()
        .filter(|(_, d)| d.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
        .map(|(i, _)| i)
}

/// A free cell of the largest body of water: sweeps from the free cell nearest the grid's
/// centre, then from the first free cell no sweep has reached, until one sweep reaches at
/// least half the free cells or every free cell has been reached; the seed of the sweep that
/// reached most.
fn largest_water(grid: &NavGrid, space: &mut SearchSpace, weighted: bool) -> Option<usize> {
    let free = (0..grid.len()).filter(|&i| !grid.is_blocked(i)).count();
    let mut seen = vec![false; grid.len()];
    let mut best: Option<(usize, usize)> = None;
    let mut seed = central_free_cell(grid);
    let mut covered = 0;
    while let Some(s) = seed {
        let reached = sweep(grid, space, s, weighted, false);
        for &t in &space.touched {
            seen[t as usize] = true;
        }
        covered += reached;
        if best.is_none_or(|(_, r)| reached > r) {
            best = Some((s, reached));
        }
        if 2 * reached >= free || covered >= free {
            break;
        }
        seed = (0..grid.len()).find(|&i| !seen[i] && !grid.is_blocked(i));
    }
    best.map(|(s, _)| s)
}

/// A free cell near the grid's centre: the first free cell on square rings around it.
fn central_free_cell(grid: &NavGrid) -> Option<usize> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (r0, c0) = (h / 2, w / 2);
    let free = |r: i64, c: i64| {
        ((0..h).contains(&r) && (0..w).contains(&c) && !grid.is_blocked((r * w + c) as usize))
            .then_some((r * w + c) as usize)
    };
    (0..w.max(h)).find_map(|radius| {
        (-radius..=radius).find_map(|t| {
            free(r0 - radius, c0 + t)
                .or_else(|| free(r0 + radius, c0 + t))
                .or_else(|| free(r0 + t, c0 - radius))
                .or_else(|| free(r0 + t, c0 + radius))
        })
    })
}
