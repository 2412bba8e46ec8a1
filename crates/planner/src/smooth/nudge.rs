//! The hazard pass of the smoothing (see the [module](super) doc).

use encroute_grid::NavGrid;

use super::leg::{leg, union};
use super::NUDGE_CELLS;
use crate::search::Moves;

/// Moves interior waypoints up to [`NUDGE_CELLS`] cells when that strictly shrinks the
/// hazards of their two legs without breaking rules 1, 2 and 4 (nor running against a lane).
/// Among the moves that do, the one leaving the fewest hazards wins, then the shortest; no
/// move makes the route longer than `max_len` metres or its cost under rules 5–6 more than
/// `max_cost`.
pub(super) fn nudge(grid: &NavGrid, moves: &Moves, route: &mut [u32], max_len: f64, max_cost: f64) {
    let (width, height) = (moves.width, moves.height);
    let mut total: f64 = route
        .windows(2)
        .map(|p| moves.dist(p[0] as usize, p[1] as usize))
        .sum();
    let mut total_cost: f64 = route
        .windows(2)
        .map(|p| leg(grid, moves, p[0], p[1]))
        .filter(|l| !l.blocked)
        .map(|l| l.cost)
        .sum();
    // A move never adds a hazard and removes at least one, so passes end; three suffice in
    // practice (a move can free a neighbouring waypoint to move in the next pass).
    for _ in 0..3 {
        let mut moved = false;
        for k in 1..route.len().saturating_sub(1) {
            let (a, m, b) = (route[k - 1], route[k], route[k + 1]);
            let (l1, l2) = (leg(grid, moves, a, m), leg(grid, moves, m, b));
            if l1.blocked || l2.blocked {
                continue;
            }
            let old = union(&l1.hazards, &l2.hazards);
            if old.is_empty() {
                continue;
            }
            let wmax = l1.weight.max(l2.weight);
            let cmin = l1.clear.min(l2.clear);
            let (r, c) = (m as usize / width, m as usize % width);
            let mut best: Option<(usize, f64, u32, f64)> = None;
            for rr in r.saturating_sub(NUDGE_CELLS)..=(r + NUDGE_CELLS).min(height - 1) {
                for cc in c.saturating_sub(NUDGE_CELLS)..=(c + NUDGE_CELLS).min(width - 1) {
                    let cand = (rr * width + cc) as u32;
                    if cand == m || cand == a || cand == b || grid.is_blocked(cand as usize) {
                        continue;
                    }
                    let (n1, n2) = (leg(grid, moves, a, cand), leg(grid, moves, cand, b));
                    if n1.blocked || n2.blocked {
                        continue;
                    }
                    let after = total - (l1.len + l2.len) + (n1.len + n2.len);
                    let after_cost = total_cost - (l1.cost + l2.cost) + (n1.cost + n2.cost);
                    if n1.weight.max(n2.weight) > wmax
                        || n1.clear.min(n2.clear) < cmin
                        || after > max_len
                        || after_cost > max_cost
                    {
                        continue;
                    }
                    let new = union(&n1.hazards, &n2.hazards);
                    if new.len() >= old.len() || !new.iter().all(|h| old.binary_search(h).is_ok()) {
                        continue;
                    }
                    let key = (new.len(), after, cand, after_cost);
                    if best.is_none_or(|b| (key.0, key.1) < (b.0, b.1)) {
                        best = Some(key);
                    }
                }
            }
            if let Some((_, after, cand, after_cost)) = best {
                route[k] = cand;
                total = after;
                total_cost = after_cost;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
}
