//! Safe line-of-sight smoothing: the paper's section 3.2, with a safety rule the paper lacks.
//!
//! The paper walks the path and drops waypoint `i+1` while the straight leg from the last
//! kept waypoint `i` to `i+2` is clear, keeping the last waypoint before the first leg that is
//! not. Applied as is, straight legs hug the coast: on US4MD81M at 50 m it cut the distance by
//! 2.9 % but raised the potential hazards from 2 to 280. Here a shortcut from kept waypoint
//! `i` to `j`, replacing the legs `i..j`, is taken only when every cell it touches (exact
//! supercover, corner-touching cells included)
//!
//! 1. is free,
//! 2. is at least as safe as the path it replaces: its safety weight is no larger than the
//!    largest weight of the cells the replaced legs touch, and
//! 3. brings no new danger near: every blocked 8-neighbour of it is already a potential
//!    hazard of the replaced legs, and
//! 4. keeps its distance: the shortcut comes no closer to a blocked cell's square than the
//!    replaced legs do (distances compared up to one cell size, beyond which a leg is in
//!    open water for this purpose), and
//! 5. on a grid with the caller's own weights ([`NavGrid::with_weights`]), costs no more: its
//!    weighted length (each metre times the weight of the cell it lies in) is no more than
//!    that of the replaced legs. A cost map's weights can mean anything, and rule 2 alone
//!    would let a shortcut whose legs brush one corner of a costly cell run the length of a
//!    costly band. The paper's weights only grade how close a cell is to dangers, which
//!    rules 3 and 4 already bound; checking their cost too would keep the zigzag of a grid
//!    path wherever a chord clips a corner of a cell beside a danger (measured on US4MD81M at
//!    50 m: 47 waypoints instead of 6, 0.12 NM longer, no fewer hazards), and
//! 6. on a grid with rule costs ([`NavGrid::rule_costs`]: cost factors, traffic lanes), never
//!    enters a cell whose cost factor is larger than the largest factor of the cells the
//!    replaced legs touch (as rule 2 for the safety weights: a shortcut never runs through a
//!    costlier area the search went round, but may clip the corner of an area the path
//!    already touches), never runs against a lane (more than 90° off its traffic) in a cell it
//!    crosses, and costs at most [`RULES_SLACK`] more under the rules' model: each metre
//!    times the cell's cost factor and its lane factor for the leg's bearing (times the
//!    caller's weight on a cost map, as in rule 5; the paper's weights stay out for the
//!    reason given there). So a shortcut never cuts across a lane the search crossed at right
//!    angles, nor through an area the search went round.
//!
//! Then each kept interior waypoint may move up to [`NUDGE_CELLS`] cells (Chebyshev) when that
//! takes its two legs away from dangers: the move is made only when the two new legs obey
//! rules 1, 2 and 4 against the two legs they replace (on a cost map or with rule costs, the
//! route's cost under rules 5–6 also stays within that of the input, and no new leg runs
//! against a lane) and their potential hazards are a strict
//! subset of the old legs', and the route stays shorter than its input by at least 0.1 % (so a
//! smoothed route is never longer than the path it smooths, even after the move from grid
//! metres to geodesic miles). Dropping waypoints alone keeps every hazard the grid path brushed
//! past; on US4MD81M at 50 m the Table 1 route kept two shoal cells that a waypoint one cell
//! farther out avoids. The endpoints never move.
//!
//! Rule 3 makes the potential hazards of the smoothed route a subset of those of the input,
//! so smoothing never raises that count; rule 4 keeps the minimum clearance of the input
//! (when it is below one cell); rules 1–2 keep the route off blocked cells and away from
//! cells more crowded by dangers than those the search chose.

use std::collections::HashMap;

use encroute_grid::NavGrid;

use crate::metrics::segment_box_distance;
use crate::search::Moves;
use crate::supercover::walk;

/// How much dearer under the rules' costs (rule 6) a shortcut may be than the legs it
/// replaces: a chord that clips the corner of a priced area's cell costs a little more than
/// the zigzag round it, and refusing it keeps the zigzag (on US4MD81M at 50 m, 80 waypoints
/// instead of 17 with no slack).
pub const RULES_SLACK: f64 = 0.02;

/// How far (in cells, Chebyshev distance) the hazard pass may move a waypoint.
pub const NUDGE_CELLS: usize = 2;

/// The blocked cells (inside the grid) among the 8 neighbours of `k`.
#[inline]
pub(crate) fn blocked_around(grid: &NavGrid, width: usize, k: usize, mut f: impl FnMut(usize)) {
    if grid.blocked_neighbours(k) == 0 {
        return;
    }
    let height = grid.len() / width.max(1);
    let (r, c) = (k / width, k % width);
    for rr in r.saturating_sub(1)..=(r + 1).min(height.saturating_sub(1)) {
        for cc in c.saturating_sub(1)..=(c + 1).min(width - 1) {
            let n = rr * width + cc;
            if n != k && grid.is_blocked(n) {
                f(n);
            }
        }
    }
}

/// Smooths a polyline of cells (flat indices, consecutive ones joined by straight legs, e.g.
/// a grid path or a Theta* path) into fewer waypoints, safely (see the module doc). The first
/// and last cells are always kept; a path of fewer than three cells is returned as is.
/// Indices outside the grid are kept unchanged and never shortcut.
pub fn smooth(grid: &NavGrid, path: &[u32]) -> Vec<u32> {
    if path.len() < 3 || path.iter().any(|&i| i as usize >= grid.len()) {
        return path.to_vec();
    }
    let moves = Moves::new(grid);
    let width = moves.width;
    let rc = |i: u32| (i as usize / width, i as usize % width);
    let legs = path.len() - 1;
    let step = moves.dx.min(moves.dy);
    let priced = grid.custom_weights().is_some() || !grid.rule_costs().is_none();
    let costs = grid.rule_costs();
    let slack = if costs.is_none() {
        1.0
    } else {
        1.0 + RULES_SLACK
    };
    // Per leg: the largest weight it touches and its clearance; per nearby danger: the legs it
    // is near (in order); the weighted length of the input up to each waypoint (rule 5).
    let mut leg_weight = vec![1.0f64; legs];
    let mut leg_factor = vec![0.0f64; legs];
    let mut leg_clear = vec![step; legs];
    let mut cost_to = vec![0.0f64; path.len()];
    let mut input_len = 0.0;
    let mut near: HashMap<u32, Vec<u32>> = HashMap::new();
    for (k, pair) in path.windows(2).enumerate() {
        let l = leg(grid, &moves, pair[0], pair[1]);
        for &b in &l.hazards {
            near.entry(b).or_default().push(k as u32);
        }
        leg_weight[k] = l.weight;
        leg_factor[k] = l.factor;
        leg_clear[k] = l.clear;
        cost_to[k + 1] = cost_to[k] + l.cost;
        input_len += l.len;
    }
    let shortcut_ok = |i: usize, j: usize, wlimit: f64, flimit: f64, clear_needed: f64| -> bool {
        let len = moves.dist(path[i] as usize, path[j] as usize);
        let (pa, pb) = (moves.pos(path[i] as usize), moves.pos(path[j] as usize));
        let budget = if priced {
            (cost_to[j] - cost_to[i]) * slack
        } else {
            f64::INFINITY
        };
        let bearing = moves.bearing_between(path[i] as usize, path[j] as usize);
        let mut cost = 0.0;
        walk(width, rc(path[i]), rc(path[j]), len, |cell, l| {
            if grid.is_blocked(cell) {
                return false;
            }
            let Some(c) = metre_cost(grid, &moves, cell, l, bearing) else {
                return false;
            };
            cost += l * c;
            let w = moves.weight(grid, cell);
            if w > wlimit || f64::from(costs.factor(cell)) > flimit || cost > budget {
                return false;
            }
            let mut fine = true;
            blocked_around(grid, width, cell, |b| {
                let known = near.get(&(b as u32)).is_some_and(|ls| {
                    let first = ls.partition_point(|&l| (l as usize) < i);
                    ls.get(first).is_some_and(|&l| (l as usize) < j)
                });
                fine &= known;
            });
            if fine {
                let mut clear = step;
                blocked_around(grid, width, cell, |n| {
                    clear = clear.min(square_distance(&moves, pa, pb, n));
                });
                fine = clear >= clear_needed;
            }
            fine
        })
    };
    let mut out = vec![path[0]];
    let mut i = 0;
    while i < legs {
        let mut j = i + 1;
        let mut wmax = leg_weight[i];
        let mut fmax = leg_factor[i];
        let mut cmin = leg_clear[i];
        while j < legs {
            let w2 = wmax.max(leg_weight[j]);
            let f2 = fmax.max(leg_factor[j]);
            let c2 = cmin.min(leg_clear[j]);
            if shortcut_ok(i, j + 1, w2, f2, c2) {
                j += 1;
                wmax = w2;
                fmax = f2;
                cmin = c2;
            } else {
                break;
            }
        }
        out.push(path[j]);
        i = j;
    }
    nudge(
        grid,
        &moves,
        &mut out,
        input_len * (1.0 - 1e-3),
        if priced {
            cost_to[path.len() - 1]
        } else {
            f64::INFINITY
        },
    );
    out
}

/// What one metre of a leg of `bearing` inside free cell `k` costs under rules 5–6: the
/// caller's weight (1 without a cost map) times the cell's rule factor; `None` when the leg
/// runs against the cell's lane for a length `part` above 0.
#[inline]
fn metre_cost(grid: &NavGrid, moves: &Moves, k: usize, part: f64, bearing: f64) -> Option<f64> {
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
fn square_distance(moves: &Moves, pa: (f64, f64), pb: (f64, f64), n: usize) -> f64 {
    let (r, c) = ((n / moves.width) as f64, (n % moves.width) as f64);
    let lo = (c * moves.dx, r * moves.dy);
    let hi = (lo.0 + moves.dx, lo.1 + moves.dy);
    segment_box_distance(pa, pb, lo, hi)
}

/// What a straight leg between two cell centres touches: its potential hazards (sorted), the
/// largest weight and the clearance to blocked squares near it (capped at one cell).
struct Leg {
    hazards: Vec<u32>,
    /// The leg touches a blocked cell or runs against a lane (its weight and cost are then
    /// infinite).
    blocked: bool,
    weight: f64,
    /// The largest rule cost factor of a free cell it touches.
    factor: f64,
    clear: f64,
    len: f64,
    /// Cost under rules 5–6: each metre times the caller's weight and the rule factor of the
    /// cell it lies in.
    cost: f64,
}

/// The [`Leg`] from `a` to `b`.
fn leg(grid: &NavGrid, moves: &Moves, a: u32, b: u32) -> Leg {
    let width = moves.width;
    let rc = |i: u32| (i as usize / width, i as usize % width);
    let (pa, pb) = (moves.pos(a as usize), moves.pos(b as usize));
    let mut l = Leg {
        hazards: Vec::new(),
        blocked: false,
        weight: 1.0,
        factor: 0.0,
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
            l.factor = l.factor.max(f64::from(grid.rule_costs().factor(cell)));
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
fn union(a: &[u32], b: &[u32]) -> Vec<u32> {
    let mut u: Vec<u32> = a.iter().chain(b).copied().collect();
    u.sort_unstable();
    u.dedup();
    u
}

/// The hazard pass (see the module doc): moves interior waypoints up to [`NUDGE_CELLS`] cells
/// when that strictly shrinks the hazards of their two legs without breaking rules 1, 2, 4
/// and 6's factor limit.
/// Among the moves that do, the one leaving the fewest hazards wins, then the shortest; no
/// move makes the route longer than `max_len` metres or its weighted length more than
/// `max_cost`.
fn nudge(grid: &NavGrid, moves: &Moves, route: &mut [u32], max_len: f64, max_cost: f64) {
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
            let fmax = l1.factor.max(l2.factor);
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
                        || n1.factor.max(n2.factor) > fmax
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{improved_astar, segment_cost, SearchSpace};
    use encroute_grid::Frame;

    /// A 12 × 40 cost map: a weight-50 band across columns 18–21 except a gap in the south
    /// rows; the route from west to east must detour through the gap, and smoothing must not
    /// cut across the band because its legs brush a corner of it.
    #[test]
    fn smoothing_keeps_off_a_costly_band_of_a_cost_map() {
        let (w, h) = (40usize, 12usize);
        let frame = Frame::Degrees {
            west: -76.5,
            north: 39.0,
            dlon: 0.001,
            dlat: 0.001,
        };
        let grid = NavGrid::from_mask(frame, w as u32, h as u32, &vec![false; w * h]).unwrap();
        let weights: Vec<f32> = (0..w * h)
            .map(|i| {
                let (r, c) = (i / w, i % w);
                if (18..22).contains(&c) && r < 9 {
                    50.0
                } else {
                    1.0
                }
            })
            .collect();
        let grid = grid.with_weights(weights).unwrap();
        let (s, g) = (2 * w + 2, 2 * w + 37);
        let mut space = SearchSpace::new();
        let p = improved_astar(&grid, &mut space, s, g, true).unwrap();
        let sm = smooth(&grid, &p.cells);
        let integrated = |cells: &[u32]| -> f64 {
            cells
                .windows(2)
                .map(|x| segment_cost(&grid, x[0] as usize, x[1] as usize, true).unwrap())
                .sum()
        };
        assert!(integrated(&sm) <= integrated(&p.cells) * (1.0 + 1e-12));
        // No smoothed leg runs through a band cell for more than a corner.
        for leg in sm.windows(2) {
            let len = {
                let (a, b) = (leg[0] as usize, leg[1] as usize);
                segment_cost(&grid, a, b, false).unwrap()
            };
            let cost = segment_cost(&grid, leg[0] as usize, leg[1] as usize, true).unwrap();
            assert!(
                cost < len * 1.5,
                "leg {leg:?} crosses the band: {cost} for {len} m"
            );
        }
        assert!(sm.len() < p.cells.len());
    }
}
