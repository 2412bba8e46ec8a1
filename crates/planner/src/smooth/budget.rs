//! The cost pass of the smoothing: waypoints dropped while the route's cost under the rules
//! stays within [`COST_TOLERANCE`](super::COST_TOLERANCE) of the input's (see the
//! [module](super) doc).
//!
//! The line-of-sight pass judges each shortcut against the legs it replaces alone, so where
//! the search's path winds round priced areas (the edge of a caution area, a practice area
//! beside a channel) each chord may cost at most 1 % more than its own stretch, and the route
//! keeps every bend of the optimum. Yet the straight legs it does take are cheaper than the
//! grid's staircases: the route usually costs a few per cent less than its input. This pass
//! spends that saving, and the tolerance, where a leg is gained: it drops, one at a time, the
//! waypoint whose removal costs least, for as long as the route's cost stays within the
//! tolerance of the input's. The new leg obeys rules 1, 2 and 4 against the two legs it
//! replaces, runs against no lane, and brings no danger near that they do not (so the
//! potential hazards of the route never grow).

use encroute_grid::NavGrid;

use super::leg::{leg, union};
use crate::search::Moves;

/// Drops waypoints of `route` (cells; the first and last fixed) while its cost under rules
/// 5–6 stays at most `max_cost`; cheapest removal first.
pub(super) fn spend(grid: &NavGrid, moves: &Moves, route: &mut Vec<u32>, max_cost: f64) {
    if !max_cost.is_finite() || route.len() < 3 {
        return;
    }
    let mut costs: Vec<f64> = route
        .windows(2)
        .map(|w| leg(grid, moves, w[0], w[1]).cost)
        .collect();
    let mut budget = max_cost - costs.iter().sum::<f64>();
    let extra =
        |route: &[u32], k: usize| drop_cost(grid, moves, route[k - 1], route[k], route[k + 1]);
    let mut extras: Vec<Option<f64>> = (0..route.len())
        .map(|k| {
            (k > 0 && k + 1 < route.len())
                .then(|| extra(route, k))
                .flatten()
        })
        .collect();
    let cheapest = |extras: &[Option<f64>], budget: f64| {
        extras
            .iter()
            .enumerate()
            .filter_map(|(k, e)| e.filter(|e| *e <= budget).map(|e| (k, e)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    };
    while let Some((k, e)) = cheapest(&extras, budget) {
        let merged = costs[k - 1] + costs[k] + e;
        route.remove(k);
        costs.remove(k);
        costs[k - 1] = merged;
        extras.remove(k);
        budget -= e;
        for n in [k - 1, k] {
            extras[n] = (n > 0 && n + 1 < route.len())
                .then(|| extra(route, n))
                .flatten();
        }
    }
}

/// How much dearer under rules 5–6 the leg `a → b` is than the legs `a → m → b`, when it may
/// replace them (see the module doc); `None` when it may not.
fn drop_cost(grid: &NavGrid, moves: &Moves, a: u32, m: u32, b: u32) -> Option<f64> {
    let (l1, l2, new) = (
        leg(grid, moves, a, m),
        leg(grid, moves, m, b),
        leg(grid, moves, a, b),
    );
    let near = union(&l1.hazards, &l2.hazards);
    let fine = !new.blocked
        && new.weight <= l1.weight.max(l2.weight)
        && new.clear >= l1.clear.min(l2.clear)
        && new.hazards.iter().all(|h| near.binary_search(h).is_ok());
    fine.then_some(new.cost - (l1.cost + l2.cost))
}
