//! Route metrics: the paper's Table 1 (sailing distance, route nodes, nodes traversed,
//! potential hazards, route turn times) and what it leaves out (total turn angle, minimum
//! clearance to any danger, search time, path cost).

use std::time::Duration;

use encroute_grid::{Cell, NavGrid};
use encroute_s57::LonLat;
use geographiclib_rs::{Geodesic, InverseGeodesic};

use crate::search::Moves;
use crate::smooth::blocked_around;
use crate::supercover::walk;

/// Metres in one international nautical mile.
pub const METRES_PER_NM: f64 = 1852.0;

/// A heading change counts as a turn when it exceeds this many degrees.
pub const TURN_THRESHOLD_DEG: f64 = 1.0;

/// What a route is like, in the terms of the paper's Table 1 and more.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// Sailing distance along the waypoints, geodesic on WGS-84, nautical miles.
    pub distance_nm: f64,
    /// Number of waypoints (the paper's "route nodes").
    pub route_nodes: usize,
    /// Cells expanded by the search (the paper's "nodes traversed").
    pub nodes_traversed: usize,
    /// Distinct blocked cells within one cell (8-neighbourhood) of any cell the route's legs
    /// touch (exact supercover of each leg).
    pub potential_hazards: usize,
    /// Heading changes above [`TURN_THRESHOLD_DEG`] at the waypoints (the paper's "route turn
    /// times").
    pub turns: usize,
    /// Sum of the absolute heading changes at all waypoints, degrees.
    pub total_turn_deg: f64,
    /// Smallest distance in metres from the route polyline to the square of any blocked cell:
    /// a lower bound on the distance to the nearest danger, since a blocked cell's square
    /// contains the part of the danger that blocks it. Infinity when the grid has no blocked
    /// cell.
    pub min_clearance_m: f64,
    /// Wall-clock time of the search (not of smoothing or metrics).
    pub search_time: Duration,
    /// The search objective of the path found (metres, weighted when the search was).
    pub path_cost: f64,
}

/// Geodesic length of a polyline on WGS-84, metres.
pub fn geodesic_length_m(points: &[LonLat]) -> f64 {
    let g = Geodesic::wgs84();
    // A fold from +0: `sum` of no legs is −0.0, which prints as "-0.00 NM".
    points
        .windows(2)
        .map(|p| {
            let s: f64 = g.inverse(p[0].lat, p[0].lon, p[1].lat, p[1].lon);
            s
        })
        .fold(0.0, |total, s| total + s)
}

/// Heading changes along a polyline: the number above [`TURN_THRESHOLD_DEG`] and the sum of
/// all of them in degrees. The heading change at a waypoint is the difference between the
/// geodesic azimuth on arrival and on departure; zero-length legs are skipped.
pub fn turns(points: &[LonLat]) -> (usize, f64) {
    let g = Geodesic::wgs84();
    let mut legs: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for p in points.windows(2) {
        let (s12, azi1, azi2, _a12): (f64, f64, f64, f64) =
            g.inverse(p[0].lat, p[0].lon, p[1].lat, p[1].lon);
        if s12 > 0.0 {
            legs.push((azi1, azi2));
        }
    }
    let mut count = 0;
    let mut total = 0.0;
    for pair in legs.windows(2) {
        let mut d = pair[1].0 - pair[0].1;
        d = (d + 180.0).rem_euclid(360.0) - 180.0;
        let d = d.abs();
        total += d;
        if d > TURN_THRESHOLD_DEG {
            count += 1;
        }
    }
    (count, total)
}

/// Every cell the straight legs between consecutive `path` cells touch (exact supercover,
/// corners included), sorted and without duplicates. Indices outside the grid are ignored.
pub fn touched_cells(grid: &NavGrid, path: &[u32]) -> Vec<u32> {
    let width = grid.width() as usize;
    let inside: Vec<u32> = path
        .iter()
        .copied()
        .filter(|&i| (i as usize) < grid.len())
        .collect();
    let mut out = Vec::new();
    if let [only] = inside.as_slice() {
        out.push(*only);
    }
    for pair in inside.windows(2) {
        let (a, b) = (pair[0] as usize, pair[1] as usize);
        walk(
            width,
            (a / width, a % width),
            (b / width, b % width),
            1.0,
            |k, _| {
                out.push(k as u32);
                true
            },
        );
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The potential hazards of a route given as a polyline of cells: the distinct blocked cells
/// within one cell (8-neighbourhood) of any cell its legs touch, plus any blocked cell they
/// touch themselves; sorted flat indices.
pub fn hazard_cells(grid: &NavGrid, path: &[u32]) -> Vec<u32> {
    let width = grid.width() as usize;
    let mut hazards = Vec::new();
    for k in touched_cells(grid, path) {
        if grid.is_blocked(k as usize) {
            hazards.push(k);
        }
        blocked_around(grid, width, k as usize, |b| hazards.push(b as u32));
    }
    hazards.sort_unstable();
    hazards.dedup();
    hazards
}

/// The number of [`hazard_cells`] of a route.
pub fn potential_hazards(grid: &NavGrid, path: &[u32]) -> usize {
    hazard_cells(grid, path).len()
}

/// Distance from segment `a`–`b` to the axis-aligned box `lo`–`hi` (0 when they meet).
pub(crate) fn segment_box_distance(
    a: (f64, f64),
    b: (f64, f64),
    lo: (f64, f64),
    hi: (f64, f64),
) -> f64 {
    // Liang–Barsky: does the segment meet the box?
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let mut meets = true;
    for (p, q) in [
        (-dx, a.0 - lo.0),
        (dx, hi.0 - a.0),
        (-dy, a.1 - lo.1),
        (dy, hi.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                meets = false;
                break;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                meets = false;
                break;
            }
        }
    }
    if meets {
        return 0.0;
    }
    let point_box = |p: (f64, f64)| {
        let ex = (lo.0 - p.0).max(p.0 - hi.0).max(0.0);
        let ey = (lo.1 - p.1).max(p.1 - hi.1).max(0.0);
        ex.hypot(ey)
    };
    let point_seg = |p: (f64, f64)| {
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a.0 + t * dx - p.0).hypot(a.1 + t * dy - p.1)
    };
    point_box(a)
        .min(point_box(b))
        .min(point_seg(lo))
        .min(point_seg(hi))
        .min(point_seg((lo.0, hi.1)))
        .min(point_seg((hi.0, lo.1)))
}

/// Smallest distance in metres from the polyline through the centres of `path` cells to the
/// square of any blocked cell; infinity when there is none.
///
/// Grows Chebyshev rings of cells around the cells the route touches; a blocked cell in ring
/// `k` is at least `(k − 1)` cell sizes from the route, so the search stops once the bound of
/// the next ring reaches the best distance found.
pub fn min_clearance_m(grid: &NavGrid, path: &[u32]) -> f64 {
    let moves = Moves::new(grid);
    let (width, height) = (moves.width, moves.height);
    let pts: Vec<(f64, f64)> = path
        .iter()
        .filter(|&&i| (i as usize) < grid.len())
        .map(|&i| moves.pos(i as usize))
        .collect();
    if pts.is_empty() {
        return f64::INFINITY;
    }
    let segs: Vec<((f64, f64), (f64, f64))> = if pts.len() == 1 {
        vec![(pts[0], pts[0])]
    } else {
        pts.windows(2).map(|p| (p[0], p[1])).collect()
    };
    let dist_to_cell = |k: usize, best: f64| -> f64 {
        let (r, c) = (k / width, k % width);
        let lo = (c as f64 * moves.dx, r as f64 * moves.dy);
        let hi = (lo.0 + moves.dx, lo.1 + moves.dy);
        let mut d = best;
        for &(a, b) in &segs {
            // Bounding-box prefilter: skip legs that cannot come closer than `d`.
            let gx = (lo.0 - a.0.max(b.0)).max(a.0.min(b.0) - hi.0).max(0.0);
            let gy = (lo.1 - a.1.max(b.1)).max(a.1.min(b.1) - hi.1).max(0.0);
            if gx.hypot(gy) < d {
                d = d.min(segment_box_distance(a, b, lo, hi));
            }
        }
        d
    };
    let mut seen = vec![0u64; grid.len().div_ceil(64)];
    let mut mark = |k: usize| -> bool {
        let (w, b) = (k / 64, 1u64 << (k % 64));
        let fresh = seen[w] & b == 0;
        seen[w] |= b;
        fresh
    };
    let mut frontier: Vec<u32> = touched_cells(grid, path);
    let mut best = f64::INFINITY;
    for &k in &frontier {
        mark(k as usize);
        if grid.is_blocked(k as usize) {
            best = 0.0;
        }
    }
    let step = moves.dx.min(moves.dy);
    let mut ring = 0usize;
    let mut next = Vec::new();
    while !frontier.is_empty() && best > ring as f64 * step {
        ring += 1;
        next.clear();
        for &k in &frontier {
            let (r, c) = (k as usize / width, k as usize % width);
            for rr in r.saturating_sub(1)..=(r + 1).min(height - 1) {
                for cc in c.saturating_sub(1)..=(c + 1).min(width - 1) {
                    let n = rr * width + cc;
                    if mark(n) {
                        next.push(n as u32);
                        if grid.is_blocked(n) {
                            best = dist_to_cell(n, best);
                        }
                    }
                }
            }
        }
        std::mem::swap(&mut frontier, &mut next);
    }
    best
}

/// The cell path as positions (cell centres).
pub(crate) fn centres(grid: &NavGrid, path: &[u32]) -> Vec<LonLat> {
    path.iter()
        .map(|&i| grid.center_of(grid.cell(i as usize)))
        .collect()
}

/// All metrics of a route given as its waypoint cells.
pub fn measure(
    grid: &NavGrid,
    waypoints: &[u32],
    nodes_traversed: usize,
    search_time: Duration,
    path_cost: f64,
) -> Metrics {
    let pts = centres(grid, waypoints);
    let (turn_count, total_turn_deg) = turns(&pts);
    Metrics {
        distance_nm: geodesic_length_m(&pts) / METRES_PER_NM,
        route_nodes: waypoints.len(),
        nodes_traversed,
        potential_hazards: potential_hazards(grid, waypoints),
        turns: turn_count,
        total_turn_deg,
        min_clearance_m: min_clearance_m(grid, waypoints),
        search_time,
        path_cost,
    }
}

/// The cells of a path as [`Cell`]s.
pub(crate) fn as_cells(grid: &NavGrid, path: &[u32]) -> Vec<Cell> {
    path.iter().map(|&i| grid.cell(i as usize)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_grid::Frame;

    fn grid(w: u32, h: u32, blocked: &[(u32, u32)]) -> NavGrid {
        let mut mask = vec![false; (w * h) as usize];
        for &(r, c) in blocked {
            mask[(r * w + c) as usize] = true;
        }
        let frame = Frame::Degrees {
            west: 0.0,
            north: 0.5,
            dlon: 0.001,
            dlat: 0.001,
        };
        NavGrid::from_mask(frame, w, h, &mask).unwrap()
    }

    #[test]
    fn a_route_of_one_point_has_a_length_of_plus_zero() {
        let one = [LonLat::new(-76.4, 38.9)];
        for pts in [&one[..], &[]] {
            let m = geodesic_length_m(pts);
            assert!(m == 0.0 && m.is_sign_positive(), "{m}");
        }
        assert_eq!(
            format!("{:.2}", geodesic_length_m(&one) / METRES_PER_NM),
            "0.00"
        );
    }

    #[test]
    fn hazards_and_clearance_of_a_straight_leg() {
        // A 10 × 5 grid, leg along row 2; one blocked cell diagonally next to it and one two
        // rows away.
        let g = grid(10, 5, &[(1, 5), (4, 7)]);
        let w = 10;
        let path = [2 * w, 2 * w + 9];
        assert_eq!(hazard_cells(&g, &path), vec![w + 5]);
        let (_, dy) = g.cell_size_m();
        // The leg runs along row 2's centre line: half a cell from the square of (1, 5).
        assert!((min_clearance_m(&g, &path) - 0.5 * dy).abs() < 1e-9);
        let far = grid(10, 5, &[(4, 7)]);
        assert_eq!(potential_hazards(&far, &path), 0);
        assert!((min_clearance_m(&far, &path) - 1.5 * dy).abs() < 1e-9);
        assert_eq!(min_clearance_m(&grid(10, 5, &[]), &path), f64::INFINITY);
    }

    #[test]
    fn turns_count_heading_changes_above_one_degree() {
        let p = |lon: f64, lat: f64| LonLat::new(lon, lat);
        let (n, total) = turns(&[p(0.0, 0.0), p(0.01, 0.0), p(0.01, 0.01), p(0.02, 0.01)]);
        assert_eq!(n, 2);
        assert!((total - 180.0).abs() < 0.1, "{total}");
        let (n, _) = turns(&[p(0.0, 0.0), p(0.01, 0.0), p(0.02, 0.0001)]);
        assert_eq!(n, 0);
        let d = geodesic_length_m(&[p(0.0, 0.0), p(0.0, 1.0)]);
        assert!((d - 110_574.4).abs() < 1.0, "{d}");
    }
}
