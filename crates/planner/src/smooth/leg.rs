//! What a straight leg between two cell centres touches and costs, for the smoothing rules.

use encroute_grid::NavGrid;

use super::blocked_around;
use crate::metrics::segment_box_distance;
use crate::search::Moves;
use crate::supercover::walk;

/// What one metre of a leg of `bearing` inside free cell `k` costs under rules 5–6: the
/// caller's weight (1 without a cost map) times the cell's rule factor and its lane factor;
/// `None` when the leg runs against the cell's lane for a length `part` above 0.
#[inline]
pub(super) fn metre_cost(
    grid: &NavGrid,
    moves: &Moves,
    k: usize,
    part: f64,
    bearing: f64,
) -> Option<f64> {
    let w = match grid.custom_weights() {
        Some(_) => moves.weight(grid, k),
        None => 1.0,
    };
    let costs = grid.rule_costs();
    if costs.is_none() {
        return Some(w);
    }
    match Moves::cell_factor(costs, k, bearing) {
        Some(f) => Some(w * f),
        None if part == 0.0 => Some(w),
        None => None,
    }
}

/// Distance from the segment `pa`–`pb` (metric positions) to the square of cell `n`.
#[inline]
pub(super) fn square_distance(moves: &Moves, pa: (f64, f64), pb: (f64, f64), n: usize) -> f64 {
    let (r, c) = ((n / moves.width) as f64, (n % moves.width) as f64);
    let lo = (c * moves.dx, r * moves.dy);
    let hi = (lo.0 + moves.dx, lo.1 + moves.dy);
    segment_box_distance(pa, pb, lo, hi)
}

/// What a straight leg between two cell centres touches: its potential hazards (sorted), the
/// largest weight and the clearance to blocked squares near it (capped at one cell).
pub(super) struct Leg {
    pub hazards: Vec<u32>,
    /// The leg touches a blocked cell or runs against a lane (its weight and cost are then
    /// infinite).
    pub blocked: bool,
    pub weight: f64,
    pub clear: f64,
    pub len: f64,
    /// Cost under rules 5–6: each metre times the caller's weight, the rule factor of the
    /// cell it lies in and the lane factor for the leg's bearing.
    pub cost: f64,
}

/// The [`Leg`] from `a` to `b`.
pub(super) fn leg(grid: &NavGrid, moves: &Moves, a: u32, b: u32) -> Leg {
    let width = moves.width;
    let rc = |i: u32| (i as usize / width, i as usize % width);
    let (pa, pb) = (moves.pos(a as usize), moves.pos(b as usize));
    let mut l = Leg {
        hazards: Vec::new(),
        blocked: false,
        weight: 1.0,
        clear: moves.dx.min(moves.dy),
        len: moves.dist(a as usize, b as usize),
        cost: 0.0,
    };
    let bearing = moves.bearing_between(a as usize, b as usize);
    walk(width, rc(a), rc(b), l.len, |cell, part| {
        if grid.is_blocked(cell) {
            l.blocked = true;
        } else {
            l.weight = l.weight.max(moves.weight(grid, cell));
            match metre_cost(grid, moves, cell, part, bearing) {
                Some(c) => l.cost += part * c,
                None => l.blocked = true,
            }
        }
        blocked_around(grid, width, cell, |n| {
            l.hazards.push(n as u32);
            l.clear = l.clear.min(square_distance(moves, pa, pb, n));
        });
        true
    });
    if l.blocked {
        l.weight = f64::INFINITY;
        l.cost = f64::INFINITY;
    }
    l.hazards.sort_unstable();
    l.hazards.dedup();
    l
}

/// Sorted union of two sorted hazard lists.
pub(super) fn union(a: &[u32], b: &[u32]) -> Vec<u32> {
    let mut u: Vec<u32> = a.iter().chain(b).copied().collect();
    u.sort_unstable();
    u.dedup();
    u
}
