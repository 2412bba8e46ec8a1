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
//!    runs against a lane (more than 90° off its traffic) in a cell it crosses, and costs at
//!    most [`SHORTCUT_SLACK`] more than the legs it replaces under the rules' model: each
//!    metre times the cell's cost factor and its lane factor for the leg's bearing (times the
//!    caller's weight on a cost map, as in rule 5; the paper's weights stay out for the
//!    reason given there). A chord may cross priced cells (a caution area, a lane at an
//!    angle) when its line-integrated cost says so: a leg runs along an area's edge, clipping
//!    the cells its edge cuts, instead of stepping round them, or straight across the area
//!    when that is no dearer than the way round. A shortcut never cuts across a lane the
//!    search crossed at right angles (the lane factor prices the slant), and never enters a
//!    separation zone or an avoided area (they are blocked cells).
//!
//! Each kept waypoint is the farthest cell of the path that a shortcut from the previous one
//! may reach, looking up to [`LOOKAHEAD`] cells past the first one it may not (a chord that
//! brushes a danger's neighbour may be refused where a longer one is not). Then legs shorter
//! than [`MIN_LEG_CELLS`] cells are merged away where the same rules allow: the two waypoints
//! of a short leg are replaced by one cell of the path between them, or one of them is
//! dropped. A short leg is left only where the water requires it.
//!
//! Then each kept interior waypoint may move up to [`NUDGE_CELLS`] cells (Chebyshev) when that
//! takes its two legs away from dangers: the move is made only when the two new legs obey
//! rules 1, 2 and 4 against the two legs they replace (on a cost map or with rule costs, the
//! route's cost under rules 5–6 also stays within that of the smoothed route, and no new leg
//! runs against a lane) and their potential hazards are a strict
//! subset of the old legs', and the route stays shorter than its input by at least 0.1 % (so a
//! smoothed route is never longer than the path it smooths, even after the move from grid
//! metres to geodesic miles). Dropping waypoints alone keeps every hazard the grid path brushed
//! past; on US4MD81M at 50 m the Table 1 route kept two shoal cells that a waypoint one cell
//! farther out avoids. The endpoints never move.
//!
//! Then the cost pass (`budget.rs`) drops, cheapest first, waypoints where the optimum bends
//! round priced areas, while the route's cost under the rules stays within
//! [`COST_TOLERANCE`] of the input's; each new leg obeys rules 1, 2 and 4 against the two it
//! replaces and brings no danger near that they do not. So the smoothed route costs at most
//! `1 + COST_TOLERANCE` times its input under the rules (and no more at all on a plain cost
//! map).
//!
//! Rule 3 makes the potential hazards of the smoothed route a subset of those of the input,
//! so smoothing never raises that count; rule 4 keeps the minimum clearance of the input
//! (when it is below one cell); rules 1–2 keep the route off blocked cells and away from
//! cells more crowded by dangers than those the search chose.

mod budget;
mod leg;
mod merge;
mod nudge;
mod shortcut;

use encroute_grid::NavGrid;

use crate::search::Moves;
use shortcut::Input;

/// How much dearer under the rules' costs (rule 6) a shortcut of the line-of-sight pass may
/// be than the legs it replaces: 1 %. A chord that clips the corner of a priced area's cell
/// costs a little more than the staircase round it; refusing any such chord kept staircases
/// of 100-m legs along the fish-trap areas of US4MD81M.
pub const SHORTCUT_SLACK: f64 = 0.01;

/// How much dearer under the rules' costs the smoothed route may be than the search's path
/// it smooths: 2 %. The cost pass spends it (with what the straight legs saved on the grid's
/// staircases) on dropping waypoints where the optimum bends round priced areas.
pub const COST_TOLERANCE: f64 = 0.02;

/// How far (in cells, Chebyshev distance) the hazard pass may move a waypoint.
pub const NUDGE_CELLS: usize = 2;

/// How many cells of the path past the first refused one a shortcut is still tried to.
pub const LOOKAHEAD: usize = 8;

/// Legs shorter than this many cells are merged away where the rules allow.
pub const MIN_LEG_CELLS: f64 = 3.0;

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
    let input = Input::new(grid, &moves, path);
    let mut keep = farthest(&input);
    merge::short_legs(&input, &mut keep);
    let mut out: Vec<u32> = keep.iter().map(|&k| path[k]).collect();
    let max_cost = input.cost_of(&keep);
    nudge::nudge(grid, &moves, &mut out, input.len * (1.0 - 1e-3), max_cost);
    budget::spend(grid, &moves, &mut out, input.max_cost());
    out
}

/// The path indices of the waypoints kept by the line-of-sight pass: from each kept one, the
/// farthest a shortcut may reach, looking [`LOOKAHEAD`] cells past each refusal.
fn farthest(input: &Input<'_>) -> Vec<usize> {
    let legs = input.legs();
    let mut keep = vec![0];
    let mut i = 0;
    while i < legs {
        let (mut best, mut misses, mut j) = (i + 1, 0, i + 2);
        while j <= legs && misses <= LOOKAHEAD {
            if input.shortcut_ok(i, j) {
                (best, misses) = (j, 0);
            } else {
                misses += 1;
            }
            j += 1;
        }
        keep.push(best);
        i = best;
    }
    keep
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
