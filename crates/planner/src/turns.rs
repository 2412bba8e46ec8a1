//! Turning circles: a wheel-over arc at every waypoint of a smoothed route, kept in free water.
//!
//! A vessel with a turn radius R ([`NavGrid::turn_radius`], from the vessel's
//! [`turn_radius`](encroute_grid::VesselProfile::turn_radius)) does not turn on the spot: at a
//! waypoint where the course changes by Δ it sails the circle of radius R tangent to both legs
//! ([`WheelOver`]), leaving the arriving leg R·tan(Δ/2) before the waypoint. The arc lies
//! inside the corner, so a route round a headland whose corner is in free water may turn
//! across the headland. [`fit`] runs after smoothing and makes every arc sailable:
//!
//! 1. A waypoint is **sound** when the tangent points of its arc of radius R fit its legs
//!    (with those its neighbours need on the same legs) and every cell the arc touches (closed
//!    squares, corners included) is free. The blocked cells already hold the vessel's hazard
//!    clearance, so an arc in free cells keeps it.
//! 2. A waypoint that is not sound is mended, when that can be done, by the cheapest of:
//!    dropping it, moving it to another cell (outward round the corner, within about 1.5 R),
//!    or merging it with the waypoint before or after it into one cell. A mend is taken only
//!    when its new legs touch only free cells, run against no traffic lane and enter no cell
//!    of a larger rule cost factor than the legs they replace (as smoothing's rule 6), its new
//!    waypoints are sound and no neighbour that was sound stops being so; of those, the one
//!    that lengthens the route least wins.
//! 3. Where no mend works, the waypoint keeps a smaller radius, and the route says so
//!    ([`Turns::reduced`]): first what its legs leave room for (a short leg is shared between
//!    the arcs at its two ends, [`fit_tangents`]), then, when that arc still leaves the free
//!    cells, the largest radius found by bisection whose arc does not. A radius of 0 is the
//!    corner itself, in a free cell, so every route has an answer.
//!
//! The endpoints have no arc (radius 0) and never move. Routes that are not smoothed keep
//! their corners: a grid path turns at every cell and no radius fits it. Positions are the
//! grid's plane (metres east and south of its north-west corner); the route check measures
//! the same arcs on the charts' geometry (`encroute_check`).

use std::fmt;

use encroute_grid::wheel_over::{
    course_change, fit_tangents, tangent_length, WheelOver, Xy, MIN_TURN_RAD,
};
use encroute_grid::NavGrid;

use crate::search::Moves;
use crate::supercover::walk;

/// The arcs of a route planned with a turn radius.
#[derive(Debug, Clone, PartialEq)]
pub struct Turns {
    /// The radius asked for, metres (the grid's [`NavGrid::turn_radius`]).
    pub radius_m: f64,
    /// The radius of the arc at each waypoint, metres: 0 at the endpoints, the radius asked
    /// for unless [`reduced`](Self::reduced) says otherwise (a waypoint where the course does
    /// not change has it too: its arc has no length).
    pub radii_m: Vec<f64>,
    /// The waypoints whose arc is smaller than asked, in order.
    pub reduced: Vec<Reduced>,
    /// How many waypoints were dropped, moved or merged to make room for the arcs.
    pub mended: usize,
}

/// A waypoint whose arc has a smaller radius than the vessel's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduced {
    /// The waypoint (0-based).
    pub waypoint: usize,
    /// The radius it has, metres.
    pub radius_m: f64,
    /// Why.
    pub why: ReducedWhy,
}

/// Why an arc is smaller than asked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ReducedWhy {
    /// Its legs are too short for the tangent points of the full arc.
    Legs,
    /// The full arc would touch a blocked cell (a danger or the hazard clearance round it).
    Water,
}

impl fmt::Display for ReducedWhy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ReducedWhy::Legs => "its legs are too short for the tangent points of a larger arc",
            ReducedWhy::Water => "a larger arc would leave the free water (dangers and the hazard clearance round them)",
        })
    }
}

/// The turns of `waypoints` (flat indices on `grid`) when the grid has a turn radius and the
/// route was smoothed ([`fit`]); else the waypoints as they are and `None`. What
/// [`Planner::plan`](crate::Planner::plan) and [`Field::route_from`](crate::Field::route_from)
/// do after smoothing, for callers that smooth paths of their own.
pub fn after_smoothing(
    grid: &NavGrid,
    waypoints: Vec<u32>,
    smoothed: bool,
) -> (Vec<u32>, Option<Turns>) {
    if !smoothed || grid.turn_radius() <= 0.0 {
        return (waypoints, None);
    }
    let (w, turns) = fit(grid, &waypoints);
    (w, Some(turns))
}

/// Fits an arc of the grid's turn radius at every interior waypoint of `waypoints` (flat
/// indices, straight legs between cell centres), mending waypoints whose arc does not fit and
/// reducing the radius where nothing does (see the module doc). Returns the waypoints and
/// their turns; the first and last waypoints are kept. A polyline of fewer than three
/// waypoints, or one with an index outside the grid, is returned as it is, every radius the
/// grid's but 0 at the ends.
pub fn fit(grid: &NavGrid, waypoints: &[u32]) -> (Vec<u32>, Turns) {
    let radius = grid.turn_radius().max(0.0);
    let plane = Plane::new(grid, radius);
    let mut w = waypoints.to_vec();
    let mut mended = 0;
    if w.len() >= 3 && radius > 0.0 && w.iter().all(|&i| (i as usize) < grid.len()) {
        // Each mend removes an unsound waypoint and makes none, so mends end; the budget
        // only bounds the work.
        let mut budget = 4 * w.len() + 16;
        let mut k = 1;
        while k + 1 < w.len() {
            if budget == 0 || plane.sound(&w, k) {
                k += 1;
                continue;
            }
            budget -= 1;
            match plane.mend(&w, k) {
                Some(mended_route) => {
                    w = mended_route;
                    mended += 1;
                    k = k.saturating_sub(1).max(1);
                }
                None => k += 1,
            }
        }
    }
    let (radii_m, reduced) = plane.radii(&w);
    (
        w,
        Turns {
            radius_m: radius,
            radii_m,
            reduced,
            mended,
        },
    )
}

/// Whether every cell the arc of radius `radius_m` at `p` between the legs from `a` and to `b`
/// (flat indices) touches is free: true when there is no arc (no turn, or a radius of 0).
/// Whether its tangent points fit the legs is not asked.
pub fn arc_is_free(grid: &NavGrid, (a, p, b): (u32, u32, u32), radius_m: f64) -> bool {
    let plane = Plane::new(grid, radius_m);
    if [a, p, b].iter().any(|&i| i as usize >= grid.len()) {
        return false;
    }
    match WheelOver::new(plane.pos(a), plane.pos(p), plane.pos(b), radius_m) {
        Some(arc) => plane.free(&arc),
        None => true,
    }
}

/// The grid's plane and what a fit needs of it.
struct Plane<'g> {
    grid: &'g NavGrid,
    moves: Moves,
    radius: f64,
}

/// Candidates of one mend are looked for on a lattice of at most this many cells a side.
const LATTICE: usize = 25;

impl<'g> Plane<'g> {
    fn new(grid: &'g NavGrid, radius: f64) -> Self {
        Self {
            grid,
            moves: Moves::new(grid),
            radius,
        }
    }

    fn pos(&self, k: u32) -> Xy {
        let (x, y) = self.moves.pos(k as usize);
        [x, y]
    }

    fn dist(&self, a: u32, b: u32) -> f64 {
        self.moves.dist(a as usize, b as usize)
    }

    /// The course change at interior waypoint `k`, radians (0 when a leg has no length).
    fn delta(&self, w: &[u32], k: usize) -> f64 {
        course_change(self.pos(w[k - 1]), self.pos(w[k]), self.pos(w[k + 1])).map_or(0.0, |d| d.0)
    }

    /// The tangent length the full arc at `k` needs (0 at the ends).
    fn want(&self, w: &[u32], k: usize) -> f64 {
        if k == 0 || k + 1 >= w.len() {
            return 0.0;
        }
        tangent_length(self.radius, self.delta(w, k))
    }

    /// Whether every cell the arc touches is free (see [`arc_is_free`]): the arc is walked in
    /// steps of at most a quarter of a cell, and the 3 × 3 cells round each step's cell are
    /// tested exactly against it (a touched cell holds a point of the arc, within an eighth
    /// of a cell of some step, so within one cell of that step's cell).
    fn free(&self, arc: &WheelOver) -> bool {
        let (dx, dy) = (self.moves.dx, self.moves.dy);
        let (w, h) = (self.moves.width as i64, self.moves.height as i64);
        let mut seen: Vec<(i64, i64)> = Vec::new();
        for p in arc.points(0.0, 1.0, 0.25 * dx.min(dy)) {
            let (c0, r0) = ((p[0] / dx).floor() as i64, (p[1] / dy).floor() as i64);
            for r in r0 - 1..=r0 + 1 {
                for c in c0 - 1..=c0 + 1 {
                    if seen.contains(&(r, c)) {
                        continue;
                    }
                    let lo = [c as f64 * dx, r as f64 * dy];
                    let hi = [lo[0] + dx, lo[1] + dy];
                    if !arc.meets_box(lo, hi) {
                        continue;
                    }
                    if r < 0
                        || c < 0
                        || r >= h
                        || c >= w
                        || self.grid.is_blocked((r * w + c) as usize)
                    {
                        return false;
                    }
                    if seen.len() >= 64 {
                        seen.remove(0);
                    }
                    seen.push((r, c));
                }
            }
        }
        true
    }

    /// Step 1 of the module doc for interior waypoint `k`.
    fn sound(&self, w: &[u32], k: usize) -> bool {
        let (a, p, b) = (w[k - 1], w[k], w[k + 1]);
        let t = self.want(w, k);
        if t == 0.0 {
            return true;
        }
        if t + self.want(w, k - 1) > self.dist(a, p) || t + self.want(w, k + 1) > self.dist(p, b) {
            return false;
        }
        match WheelOver::new(self.pos(a), self.pos(p), self.pos(b), self.radius) {
            Some(arc) => self.free(&arc),
            None => false,
        }
    }

    /// The largest rule cost factor of a free cell the legs of `w` touch (0 without rule
    /// costs).
    fn factor_limit(&self, w: &[u32]) -> f64 {
        let costs = self.grid.rule_costs();
        if costs.is_none() {
            return 0.0;
        }
        let width = self.moves.width;
        let mut limit = 0.0f64;
        for l in w.windows(2) {
            let (a, b) = (l[0] as usize, l[1] as usize);
            walk(
                width,
                (a / width, a % width),
                (b / width, b % width),
                1.0,
                |k, _| {
                    if !self.grid.is_blocked(k) {
                        limit = limit.max(f64::from(costs.factor(k)));
                    }
                    true
                },
            );
        }
        limit
    }

    /// Whether a new leg from `a` to `b` may be sailed: free cells only, no traffic lane run
    /// against, no cell costlier than `limit` under the rules.
    fn leg_ok(&self, a: u32, b: u32, limit: f64) -> bool {
        let (grid, width) = (self.grid, self.moves.width);
        let costs = grid.rule_costs();
        let plain = costs.is_none();
        let bearing = if plain {
            0.0
        } else {
            self.moves.bearing_between(a as usize, b as usize)
        };
        let (a, b) = (a as usize, b as usize);
        walk(
            width,
            (a / width, a % width),
            (b / width, b % width),
            1.0,
            |k, part| {
                if grid.is_blocked(k) {
                    return false;
                }
                if plain {
                    return true;
                }
                if f64::from(costs.factor(k)) > limit {
                    return false;
                }
                part == 0.0 || Moves::cell_factor(costs, k, bearing).is_some()
            },
        )
    }

    /// Cells on a lattice round the point `at` of the plane, within about 1.5 R and two cells.
    fn around(&self, at: Xy) -> Vec<u32> {
        let (dx, dy) = (self.moves.dx, self.moves.dy);
        let (w, h) = (self.moves.width as i64, self.moves.height as i64);
        let reach = ((1.5 * self.radius) / dx.min(dy)).ceil() as i64 + 2;
        let step = ((2 * reach + 1) as usize).div_ceil(LATTICE).max(1) as i64;
        let (c0, r0) = ((at[0] / dx).floor() as i64, (at[1] / dy).floor() as i64);
        let mut out = Vec::new();
        let mut r = r0 - reach;
        while r <= r0 + reach {
            let mut c = c0 - reach;
            while c <= c0 + reach {
                if r >= 0 && c >= 0 && r < h && c < w {
                    let k = (r * w + c) as usize;
                    if !self.grid.is_blocked(k) {
                        out.push(k as u32);
                    }
                }
                c += step;
            }
            r += step;
        }
        out
    }

    /// Where the lines `a → p` and `b → q` (the legs before and after a run of waypoints
    /// `p … q`) meet beyond `p` and `q`, if they do within reach.
    fn meet(&self, a: Xy, p: Xy, q: Xy, b: Xy) -> Option<Xy> {
        let (d1, d2) = ([p[0] - a[0], p[1] - a[1]], [q[0] - b[0], q[1] - b[1]]);
        let den = d1[0] * d2[1] - d1[1] * d2[0];
        if den.abs() < 1e-12 {
            return None;
        }
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let s = (ex * d2[1] - ey * d2[0]) / den;
        let u = (ex * d1[1] - ey * d1[0]) / den;
        let x = [a[0] + s * d1[0], a[1] + s * d1[1]];
        let far = 4.0 * self.radius + self.dist_xy(p, q);
        (s >= 1.0 && u >= 1.0 && self.dist_xy(x, p) <= far).then_some(x)
    }

    fn dist_xy(&self, a: Xy, b: Xy) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    /// Step 2 of the module doc for the unsound interior waypoint `k`: the mended route, or
    /// `None`.
    fn mend(&self, w: &[u32], k: usize) -> Option<Vec<u32>> {
        let n = w.len();
        // Runs `lo..=hi` of interior waypoints to replace, each with the cells to try.
        let mut runs: Vec<(usize, usize, Vec<Option<u32>>)> = Vec::new();
        let mut one = vec![None];
        one.extend(self.around(self.pos(w[k])).into_iter().map(Some));
        runs.push((k, k, one));
        for (lo, hi) in [(k, k + 1), (k.wrapping_sub(1), k)] {
            if lo == 0 || lo == usize::MAX || hi + 1 >= n {
                continue;
            }
            let (a, p, q, b) = (w[lo - 1], w[lo], w[hi], w[hi + 1]);
            let (pp, pq) = (self.pos(p), self.pos(q));
            let centre = self
                .meet(self.pos(a), pp, pq, self.pos(b))
                .unwrap_or([0.5 * (pp[0] + pq[0]), 0.5 * (pp[1] + pq[1])]);
            runs.push((lo, hi, self.around(centre).into_iter().map(Some).collect()));
        }
        // Every candidate with how much longer it makes the route, cheapest first.
        let mut candidates: Vec<(f64, usize, usize, Option<u32>)> = Vec::new();
        for (lo, hi, cells) in &runs {
            let (lo, hi) = (*lo, *hi);
            let old: f64 = w[lo - 1..=hi + 1]
                .windows(2)
                .map(|l| self.dist(l[0], l[1]))
                .sum();
            for &cell in cells {
                // A new leg needs length, and a move, somewhere new.
                let pointless =
                    |c: u32| c == w[lo - 1] || c == w[hi + 1] || (lo == hi && c == w[lo]);
                if cell.is_some_and(pointless) {
                    continue;
                }
                let new = match cell {
                    Some(c) => self.dist(w[lo - 1], c) + self.dist(c, w[hi + 1]),
                    None => self.dist(w[lo - 1], w[hi + 1]),
                };
                candidates.push((new - old, lo, hi, cell));
            }
        }
        candidates.sort_by(|x, y| {
            x.0.total_cmp(&y.0)
                .then((x.1, x.2, x.3).cmp(&(y.1, y.2, y.3)))
        });
        let mut limits: Vec<((usize, usize), f64)> = Vec::new();
        for (_, lo, hi, cell) in candidates {
            let mut route = Vec::with_capacity(n);
            route.extend_from_slice(&w[..lo]);
            route.extend(cell);
            route.extend_from_slice(&w[hi + 1..]);
            // The waypoints whose arcs change: the neighbours and the new one.
            let added = usize::from(cell.is_some());
            let before = lo - 1;
            let after = lo + added;
            let neighbours_ok =
                [(before, lo - 1), (after, hi + 1)]
                    .iter()
                    .all(|&(new_k, old_k)| {
                        new_k == 0
                            || new_k + 1 >= route.len()
                            || self.sound(&route, new_k)
                            || !self.sound(w, old_k)
                    });
            if !neighbours_ok || (added == 1 && !self.sound(&route, lo)) {
                continue;
            }
            let limit = match limits.iter().find(|(run, _)| *run == (lo, hi)) {
                Some(&(_, l)) => l,
                None => {
                    let l = self.factor_limit(&w[lo - 1..=hi + 1]);
                    limits.push(((lo, hi), l));
                    l
                }
            };
            if route[before..=after]
                .windows(2)
                .all(|l| self.leg_ok(l[0], l[1], limit))
            {
                return Some(route);
            }
        }
        None
    }

    /// Step 3 of the module doc: the radius of every waypoint's arc, and those reduced.
    fn radii(&self, w: &[u32]) -> (Vec<f64>, Vec<Reduced>) {
        let n = w.len();
        let mut radii = vec![0.0; n];
        let mut reduced = Vec::new();
        if n < 3 || self.radius <= 0.0 || w.iter().any(|&i| i as usize >= self.grid.len()) {
            if n >= 3 {
                radii[1..n - 1].fill(self.radius);
            }
            return (radii, reduced);
        }
        let want: Vec<f64> = (0..n).map(|k| self.want(w, k)).collect();
        let legs: Vec<f64> = w.windows(2).map(|l| self.dist(l[0], l[1])).collect();
        let got = fit_tangents(&want, &legs);
        for k in 1..n - 1 {
            let delta = self.delta(w, k);
            if delta < MIN_TURN_RAD {
                radii[k] = self.radius;
                continue;
            }
            let (a, p, b) = (self.pos(w[k - 1]), self.pos(w[k]), self.pos(w[k + 1]));
            let mut r = self.radius;
            let mut why = None;
            if got[k] < want[k] {
                r = WheelOver::radius_for(got[k], delta).min(self.radius);
                why = Some(ReducedWhy::Legs);
            }
            let free = |r: f64| WheelOver::new(a, p, b, r).is_none_or(|arc| self.free(&arc));
            if r > 0.0 && !free(r) {
                let (mut lo, mut hi) = (0.0, r);
                for _ in 0..24 {
                    let mid = 0.5 * (lo + hi);
                    if free(mid) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                r = lo;
                why = Some(ReducedWhy::Water);
            }
            radii[k] = r;
            if let Some(why) = why {
                reduced.push(Reduced {
                    waypoint: k,
                    radius_m: r,
                    why,
                });
            }
        }
        (radii, reduced)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_grid::Frame;

    /// A grid of `w × h` cells of 10 m with the cells `blocked` says blocked.
    fn grid(w: u32, h: u32, blocked: impl Fn(u32, u32) -> bool, radius: f64) -> NavGrid {
        let mask: Vec<bool> = (0..w * h).map(|i| blocked(i / w, i % w)).collect();
        let frame = Frame::Metric {
            projection: encroute_grid::LocalProjection::new(0.0, 0.0),
            x0: 0.0,
            y0: 0.0,
            size: 10.0,
        };
        NavGrid::from_mask(frame, w, h, &mask)
            .unwrap()
            .with_turn_radius(radius)
            .unwrap()
    }

    fn at(g: &NavGrid, r: u32, c: u32) -> u32 {
        r * g.width() + c
    }

    /// Every arc of `w` at its radius is free and every leg in free cells.
    fn sailable(g: &NavGrid, w: &[u32], t: &Turns) -> bool {
        w.windows(2)
            .all(|l| crate::line_of_sight(g, l[0] as usize, l[1] as usize))
            && (1..w.len() - 1).all(|k| arc_is_free(g, (w[k - 1], w[k], w[k + 1]), t.radii_m[k]))
    }

    #[test]
    fn a_corner_round_a_headland_moves_out_until_its_arc_is_free() {
        // A headland: columns 0–29 of rows 30–59 blocked. The route from north of it to the
        // south turns 78° at the headland's tip (row 29, col 30); the arc of 100 m would pass
        // 28 m inside the corner, over the headland.
        let g = grid(60, 60, |r, c| r >= 30 && c < 30, 100.0);
        let route = [at(&g, 25, 2), at(&g, 29, 30), at(&g, 55, 32)];
        assert!(!arc_is_free(&g, (route[0], route[1], route[2]), 100.0));
        assert!(arc_is_free(&g, (route[0], route[1], route[2]), 0.0));
        let (w, t) = fit(&g, &route);
        assert_eq!(t.radius_m, 100.0);
        assert!(t.reduced.is_empty(), "{t:?}");
        assert_eq!(t.mended, 1);
        assert_eq!((w[0], w[w.len() - 1]), (route[0], route[2]));
        assert_ne!(w[1], route[1]);
        assert!(sailable(&g, &w, &t), "{w:?}");
        assert_eq!(t.radii_m, [0.0, 100.0, 0.0]);
        // Without a radius nothing is fitted.
        let flat = grid(60, 60, |r, c| r >= 30 && c < 30, 0.0);
        assert_eq!(
            after_smoothing(&flat, route.to_vec(), true),
            (route.to_vec(), None)
        );
        assert_eq!(
            after_smoothing(&g, route.to_vec(), false),
            (route.to_vec(), None)
        );
    }

    #[test]
    fn a_radius_the_water_cannot_hold_is_reduced_and_said() {
        // A channel three cells wide with a right-angle bend: no 100 m arc fits anywhere.
        let g = grid(
            40,
            40,
            |r, c| {
                let bar = (5..=7).contains(&r) && c <= 30;
                let post = (28..=30).contains(&c) && r >= 5;
                !bar && !post
            },
            100.0,
        );
        let route = [at(&g, 6, 1), at(&g, 6, 29), at(&g, 38, 29)];
        let (w, t) = fit(&g, &route);
        assert_eq!(w, route);
        assert_eq!(t.reduced.len(), 1);
        let r = t.reduced[0];
        assert_eq!((r.waypoint, r.why), (1, ReducedWhy::Water));
        // The arc's midpoint, 0.29 R inside the corner's cell centre, meets the inner bank's
        // corner 15 m away on both axes at R = 15 / 0.293 = 51.2 m.
        assert!((r.radius_m - 51.21).abs() < 0.05, "{r:?}");
        assert!(sailable(&g, &w, &t));
        assert!(r.why.to_string().contains("free water"));
    }

    #[test]
    fn short_legs_share_their_length() {
        // Open water; a zigzag of legs 50 m long turning 90° each time cannot hold 100 m arcs:
        // its waypoints are merged or dropped, or their radius shrinks to what the legs hold.
        let g = grid(40, 40, |_, _| false, 100.0);
        let route = [
            at(&g, 10, 10),
            at(&g, 10, 15),
            at(&g, 15, 15),
            at(&g, 15, 20),
            at(&g, 30, 20),
        ];
        let (w, t) = fit(&g, &route);
        assert!(sailable(&g, &w, &t));
        let legs: Vec<f64> = w
            .windows(2)
            .map(|l| Moves::new(&g).dist(l[0] as usize, l[1] as usize))
            .collect();
        let plane = Plane::new(&g, 100.0);
        for k in 1..w.len() - 1 {
            let d = plane.delta(&w, k);
            let tk = tangent_length(t.radii_m[k], d);
            assert!(tk <= legs[k - 1] + 1e-6 && tk <= legs[k] + 1e-6);
        }
        assert!(t.mended > 0 || !t.reduced.is_empty());
    }
}
