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
//!    open water for this purpose).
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
    // Per leg: the largest weight it touches; per nearby danger: the legs it is near.
    let mut leg_weight = vec![1.0f64; legs];
    let step = moves.dx.min(moves.dy);
    // Distance from the segment a–b to the nearest blocked cell within one cell of the cells
    // it touches, capped at one cell size (a farther blocked cell is at least that far).
    let clearance = |a: u32, b: u32, cell: usize, best: &mut f64| {
        let (pa, pb) = (moves.pos(a as usize), moves.pos(b as usize));
        blocked_around(grid, width, cell, |n| {
            let (r, c) = ((n / width) as f64, (n % width) as f64);
            let lo = (c * moves.dx, r * moves.dy);
            let hi = (lo.0 + moves.dx, lo.1 + moves.dy);
            *best = best.min(segment_box_distance(pa, pb, lo, hi));
        });
    };
    let mut leg_clear = vec![step; legs];
    let mut near: HashMap<u32, Vec<u32>> = HashMap::new();
    for (k, pair) in path.windows(2).enumerate() {
        let mut wmax = 1.0f64;
        let mut clear = step;
        walk(width, rc(pair[0]), rc(pair[1]), 1.0, |cell, _| {
            clearance(pair[0], pair[1], cell, &mut clear);
            wmax = wmax.max(if grid.is_blocked(cell) {
                f64::INFINITY
            } else {
                moves.weight(grid, cell)
            });
            blocked_around(grid, width, cell, |b| {
                let v = near.entry(b as u32).or_default();
                if v.last() != Some(&(k as u32)) {
                    v.push(k as u32);
                }
            });
            true
        });
        leg_weight[k] = wmax;
        leg_clear[k] = clear;
    }
    let shortcut_ok = |i: usize, j: usize, wlimit: f64, clear_needed: f64| -> bool {
        let len = moves.dist(path[i] as usize, path[j] as usize);
        walk(width, rc(path[i]), rc(path[j]), len, |cell, _| {
            if grid.is_blocked(cell) || moves.weight(grid, cell) > wlimit {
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
                clearance(path[i], path[j], cell, &mut clear);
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
        let mut cmin = leg_clear[i];
        while j < legs {
            let w2 = wmax.max(leg_weight[j]);
            let c2 = cmin.min(leg_clear[j]);
            if shortcut_ok(i, j + 1, w2, c2) {
                j += 1;
                wmax = w2;
                cmin = c2;
            } else {
                break;
            }
        }
        out.push(path[j]);
        i = j;
    }
    out
}
