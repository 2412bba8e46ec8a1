//! Property tests on random grids: every optimal planner returns the cost of an independent
//! reference Dijkstra (written here, sharing no code with the crate), heuristics never
//! expand more than Dijkstra, paths stay in free cells without cutting corners, smoothing
//! never enters a blocked cell nor adds a potential hazard, and Theta* never costs more than
//! the best grid path. Failing cases print the grid as ASCII art.

use std::collections::BTreeSet;

use encroute_grid::{Frame, NavGrid, RuleCosts};
use encroute_planner::{
    astar, dijkstra, fast, fast_with_landmarks, improved_astar, metrics, segment_cost, smooth,
    theta_star, Algorithm, Landmarks, PlanOptions, Planner, SearchSpace,
};
use proptest::prelude::*;

/// A random grid, with start and goal picked among its free cells.
#[derive(Debug, Clone)]
struct Case {
    w: u32,
    h: u32,
    mask: Vec<bool>,
    dlat: f64,
    start: usize,
    goal: usize,
}

impl Case {
    fn grid(&self) -> NavGrid {
        let frame = Frame::Degrees {
            west: -76.5,
            north: 39.0,
            dlon: 0.005,
            dlat: self.dlat,
        };
        NavGrid::from_mask(frame, self.w, self.h, &self.mask).expect("shape matches")
    }
}

fn case() -> impl Strategy<Value = Option<Case>> {
    (2u32..36, 2u32..36, 0.0f64..0.45, 0.002f64..0.008)
        .prop_flat_map(|(w, h, p, dlat)| {
            let n = (w * h) as usize;
            (
                Just((w, h, dlat)),
                proptest::collection::vec(proptest::bool::weighted(p), n),
                any::<u64>(),
                any::<u64>(),
            )
        })
        .prop_map(|((w, h, dlat), mask, a, b)| {
            let free: Vec<usize> = (0..mask.len()).filter(|&i| !mask[i]).collect();
            if free.is_empty() {
                return None;
            }
            let start = free[(a % free.len() as u64) as usize];
            let goal = free[(b % free.len() as u64) as usize];
            Some(Case {
                w,
                h,
                mask,
                dlat,
                start,
                goal,
            })
        })
}

/// The grid as ASCII art: `#` blocked, `.` free, `*` on the path, `S` and `G` the endpoints.
fn art(grid: &NavGrid, path: &[u32], start: usize, goal: usize) -> String {
    let w = grid.width() as usize;
    let mut s = String::new();
    for i in 0..grid.len() {
        let ch = if i == start {
            'S'
        } else if i == goal {
            'G'
        } else if path.contains(&(i as u32)) {
            '*'
        } else if grid.is_blocked(i) {
            '#'
        } else {
            '.'
        };
        s.push(ch);
        if i % w == w - 1 {
            s.push('\n');
        }
    }
    s
}

/// Edge cost models for the reference search.
#[derive(Clone, Copy)]
enum Model {
    /// Plain length.
    Length,
    /// Length × weight of the cell entered (paper eq. 1).
    Entered,
    /// Half the length in each cell (the integrated model of Theta*).
    Integrated,
}

/// The 8-connected moves of cell `i` that a vessel may make, as (neighbour, length m).
fn moves(grid: &NavGrid, i: usize) -> Vec<(usize, f64)> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (dx, dy) = grid.cell_size_m();
    let (r, c) = (i as i64 / w, i as i64 % w);
    let free = |r: i64, c: i64| {
        r >= 0 && c >= 0 && r < h && c < w && !grid.is_blocked((r * w + c) as usize)
    };
    let mut out = Vec::new();
    for dr in -1..=1i64 {
        for dc in -1..=1i64 {
            if (dr, dc) == (0, 0) || !free(r + dr, c + dc) {
                continue;
            }
            if dr != 0 && dc != 0 && !(free(r + dr, c) && free(r, c + dc)) {
                continue;
            }
            let len = ((dr as f64 * dy).powi(2) + (dc as f64 * dx).powi(2)).sqrt();
            out.push((((r + dr) * w + c + dc) as usize, len));
        }
    }
    out
}

/// A reference Dijkstra on an ordered set: the optimal cost, or `None`.
fn reference(grid: &NavGrid, start: usize, goal: usize, model: Model) -> Option<f64> {
    let mut dist = vec![f64::INFINITY; grid.len()];
    let mut open = BTreeSet::new();
    dist[start] = 0.0;
    open.insert((0u64, start));
    while let Some((bits, i)) = open.pop_first() {
        let d = f64::from_bits(bits);
        if d > dist[i] {
            continue;
        }
        if i == goal {
            return Some(d);
        }
        for (j, len) in moves(grid, i) {
            let wi = f64::from(grid.weight(i));
            let wj = f64::from(grid.weight(j));
            let c = match model {
                Model::Length => len,
                Model::Entered => len * wj,
                Model::Integrated => 0.5 * len * (wi + wj),
            };
            if d + c < dist[j] {
                dist[j] = d + c;
                open.insert(((d + c).to_bits(), j));
            }
        }
    }
    None
}

/// Cells whose closed square the segment between the centres of `a` and `b` touches, by
/// testing every cell of the bounding box exactly in doubled integer coordinates.
fn touched(grid: &NavGrid, a: usize, b: usize) -> Vec<usize> {
    let w = grid.width() as i64;
    let (ar, ac) = (a as i64 / w, a as i64 % w);
    let (br, bc) = (b as i64 / w, b as i64 % w);
    let (x0, y0, x1, y1) = (2 * ac + 1, 2 * ar + 1, 2 * bc + 1, 2 * br + 1);
    let side = |px: i64, py: i64| ((x1 - x0) * (py - y0) - (y1 - y0) * (px - x0)).signum();
    let mut out = Vec::new();
    for r in ar.min(br)..=ar.max(br) {
        for c in ac.min(bc)..=ac.max(bc) {
            let corners = [
                (2 * c, 2 * r),
                (2 * c + 2, 2 * r),
                (2 * c, 2 * r + 2),
                (2 * c + 2, 2 * r + 2),
            ];
            let sides: Vec<i64> = corners.iter().map(|&(x, y)| side(x, y)).collect();
            let all_pos = sides.iter().all(|&s| s > 0);
            let all_neg = sides.iter().all(|&s| s < 0);
            if !(all_pos || all_neg) {
                out.push((r * w + c) as usize);
            }
        }
    }
    out
}

/// Checks a grid path: right endpoints, free cells, 8-neighbour steps, no corner cutting.
fn check_grid_path(grid: &NavGrid, path: &[u32], start: usize, goal: usize) -> Result<(), String> {
    if path.first() != Some(&(start as u32)) || path.last() != Some(&(goal as u32)) {
        return Err("path does not join start and goal".into());
    }
    for pair in path.windows(2) {
        let (a, b) = (pair[0] as usize, pair[1] as usize);
        if !moves(grid, a).iter().any(|&(j, _)| j == b) {
            return Err(format!("illegal step {a} → {b}"));
        }
    }
    if path.iter().any(|&i| grid.is_blocked(i as usize)) {
        return Err("path enters a blocked cell".into());
    }
    Ok(())
}

/// Potential hazards computed here: blocked cells within one cell of the touched cells.
fn hazards(grid: &NavGrid, path: &[u32]) -> BTreeSet<usize> {
    let w = grid.width() as i64;
    let h = grid.height() as i64;
    let mut cells = BTreeSet::new();
    if path.len() == 1 {
        cells.insert(path[0] as usize);
    }
    for pair in path.windows(2) {
        cells.extend(touched(grid, pair[0] as usize, pair[1] as usize));
    }
    let mut out = BTreeSet::new();
    for k in cells {
        let (r, c) = (k as i64 / w, k as i64 % w);
        for dr in -1..=1 {
            for dc in -1..=1 {
                let (rr, cc) = (r + dr, c + dc);
                if rr >= 0 && cc >= 0 && rr < h && cc < w && grid.is_blocked((rr * w + cc) as usize)
                {
                    out.insert((rr * w + cc) as usize);
                }
            }
        }
    }
    out
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// A random grid with the caller's own weights (1–20 per cell, as a robot's cost map would
/// give) in place of the paper's.
fn case_with_weights() -> impl Strategy<Value = Option<(Case, Vec<f32>)>> {
    case()
        .prop_flat_map(|c| {
            let n = c.as_ref().map_or(0, |c| c.mask.len());
            (Just(c), proptest::collection::vec(1.0f32..20.0, n))
        })
        .prop_map(|(c, w)| c.map(|c| (c, w)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn optimal_planners_agree_with_the_reference_on_custom_weights(cw in case_with_weights()) {
        let Some((case, weights)) = cw else { return Ok(()); };
        let grid = case.grid().with_weights(weights).expect("weights are at least 1");
        let (s, g) = (case.start, case.goal);
        let mut space = SearchSpace::new();
        let want = reference(&grid, s, g, Model::Entered);
        let d = dijkstra(&grid, &mut space, s, g, true);
        let a = astar(&grid, &mut space, s, g, true);
        let ia = improved_astar(&grid, &mut space, s, g, true);
        let f = fast(&grid, &mut space, s, g, true);
        match want {
            None => prop_assert!(d.is_none() && a.is_none() && ia.is_none() && f.is_none()),
            Some(cost) => {
                for (name, p) in [("dijkstra", d), ("astar", a), ("improved-astar", ia), ("fast", f)] {
                    let p = p.unwrap();
                    let pic = art(&grid, &p.cells, s, g);
                    prop_assert!(close(p.cost, cost), "{name}: cost {} vs reference {cost}\n{pic}", p.cost);
                    prop_assert!(close(encroute_planner::grid_path_cost(&grid, &p.cells, true), p.cost), "{name}: reported cost is not the path's cost\n{pic}");
                }
            }
        }
        // On a cost map, smoothing never raises the route's weighted length.
        if let Some(p) = improved_astar(&grid, &mut space, s, g, true) {
            let integrated = |cells: &[u32]| -> f64 {
                cells.windows(2).map(|w| segment_cost(&grid, w[0] as usize, w[1] as usize, true).unwrap_or(f64::INFINITY)).sum()
            };
            let sm = smooth(&grid, &p.cells);
            let (before, after) = (integrated(&p.cells), integrated(&sm));
            prop_assert!(after <= before * (1.0 + 1e-9), "smoothing raised the weighted length from {before} to {after}\n{}", art(&grid, &sm, s, g));
        }
        if let Some(t) = theta_star(&grid, &mut space, s, g, true) {
            let best = reference(&grid, s, g, Model::Integrated).unwrap_or(f64::INFINITY);
            prop_assert!(t.cost <= best * (1.0 + 1e-9), "theta* {} above the integrated grid optimum {best}", t.cost);
        }
    }

    #[test]
    fn optimal_planners_agree_with_the_reference(case in case()) {
        let Some(case) = case else { return Ok(()); };
        let grid = case.grid();
        let (s, g) = (case.start, case.goal);
        let mut space = SearchSpace::new();
        for weighted in [false, true] {
            let model = if weighted { Model::Entered } else { Model::Length };
            let want = reference(&grid, s, g, model);
            let d = dijkstra(&grid, &mut space, s, g, weighted);
            let a = astar(&grid, &mut space, s, g, weighted);
            let ia = improved_astar(&grid, &mut space, s, g, weighted);
            let f = fast(&grid, &mut space, s, g, weighted);
            let pic = art(&grid, &[], s, g);
            match want {
                None => {
                    prop_assert!(d.is_none() && a.is_none() && ia.is_none() && f.is_none(), "found a path where none exists\n{pic}");
                }
                Some(cost) => {
                    let (d, a, ia, f) = (d.unwrap(), a.unwrap(), ia.unwrap(), f.unwrap());
                    for (name, p) in [("dijkstra", &d), ("astar", &a), ("improved-astar", &ia), ("fast", &f)] {
                        let pic = art(&grid, &p.cells, s, g);
                        prop_assert!(close(p.cost, cost), "{name} weighted={weighted}: cost {} vs reference {cost}\n{pic}", p.cost);
                        prop_assert!(check_grid_path(&grid, &p.cells, s, g).is_ok(), "{name}: {:?}\n{pic}", check_grid_path(&grid, &p.cells, s, g));
                        prop_assert!(close(encroute_planner::grid_path_cost(&grid, &p.cells, weighted), p.cost), "{name}: reported cost is not the path's cost\n{pic}");
                    }
                    prop_assert!(a.expanded <= d.expanded, "astar expanded {} > dijkstra {}\n{pic}", a.expanded, d.expanded);
                    prop_assert!(ia.expanded <= d.expanded, "improved-astar expanded {} > dijkstra {}\n{pic}", ia.expanded, d.expanded);
                }
            }
        }
    }

    #[test]
    fn smoothing_is_safe(case in case()) {
        let Some(case) = case else { return Ok(()); };
        let grid = case.grid();
        let (s, g) = (case.start, case.goal);
        let mut space = SearchSpace::new();
        for weighted in [false, true] {
            let Some(p) = improved_astar(&grid, &mut space, s, g, weighted) else { continue };
            let sm = smooth(&grid, &p.cells);
            let pic = art(&grid, &sm, s, g);
            prop_assert_eq!(sm.first(), p.cells.first());
            prop_assert_eq!(sm.last(), p.cells.last());
            prop_assert!(sm.len() <= p.cells.len());
            for pair in sm.windows(2) {
                for k in touched(&grid, pair[0] as usize, pair[1] as usize) {
                    prop_assert!(!grid.is_blocked(k), "smoothed leg {:?} touches blocked cell {k}\n{pic}", pair);
                }
            }
            let before = hazards(&grid, &p.cells);
            let after = hazards(&grid, &sm);
            prop_assert!(after.is_subset(&before), "smoothing added hazards {:?}\n{pic}\nbefore:\n{}", after.difference(&before).collect::<Vec<_>>(), art(&grid, &p.cells, s, g));
            prop_assert_eq!(metrics::potential_hazards(&grid, &sm), after.len());
            let (dx, dy) = grid.cell_size_m();
            let step = dx.min(dy);
            let (c0, c1) = (metrics::min_clearance_m(&grid, &p.cells), metrics::min_clearance_m(&grid, &sm));
            prop_assert!(c1 >= c0.min(step) - 1e-9, "smoothing cut the clearance from {c0} to {c1}\n{pic}");
            prop_assert_eq!(metrics::potential_hazards(&grid, &p.cells), before.len());
        }
    }

    #[test]
    fn theta_star_never_costs_more_than_the_grid(case in case()) {
        let Some(case) = case else { return Ok(()); };
        let grid = case.grid();
        let (s, g) = (case.start, case.goal);
        let mut space = SearchSpace::new();
        for weighted in [false, true] {
            let model = if weighted { Model::Integrated } else { Model::Length };
            let want = reference(&grid, s, g, model);
            let t = theta_star(&grid, &mut space, s, g, weighted);
            prop_assert_eq!(want.is_some(), t.is_some());
            let (Some(want), Some(t)) = (want, t) else { continue };
            let pic = art(&grid, &t.cells, s, g);
            prop_assert!(t.cost <= want * (1.0 + 1e-9), "theta* {} > grid {want}\n{pic}", t.cost);
            prop_assert_eq!(t.cells.first(), Some(&(s as u32)));
            prop_assert_eq!(t.cells.last(), Some(&(g as u32)));
            let mut sum = 0.0;
            for pair in t.cells.windows(2) {
                for k in touched(&grid, pair[0] as usize, pair[1] as usize) {
                    prop_assert!(!grid.is_blocked(k), "theta* leg {:?} touches blocked {k}\n{pic}", pair);
                }
                sum += segment_cost(&grid, pair[0] as usize, pair[1] as usize, weighted).unwrap_or(f64::INFINITY);
            }
            prop_assert!(close(sum, t.cost), "theta* cost {} is not its segments' {sum}\n{pic}", t.cost);
        }
    }

    #[test]
    fn supercover_is_exact(case in case()) {
        let Some(case) = case else { return Ok(()); };
        let grid = case.grid();
        let (s, g) = (case.start, case.goal);
        let mine = metrics::touched_cells(&grid, &[s as u32, g as u32]);
        let mut theirs: Vec<u32> = touched(&grid, s, g).into_iter().map(|k| k as u32).collect();
        theirs.sort_unstable();
        prop_assert_eq!(mine, theirs);
    }
}

/// The rules' costs of a random grid: a factor per cell (some below 1) and patches of lanes,
/// each with its own traffic direction (some on the grid's 8 directions, so that moves at
/// exactly 90° off a lane occur).
#[derive(Debug, Clone)]
struct Rules {
    factors: Vec<f32>,
    lanes: Vec<f32>,
}

/// A lane patch: first row and column, height, width, direction.
type Patch = (u32, u32, u32, u32, f32);

fn lane_direction() -> impl Strategy<Value = f32> {
    prop_oneof![
        2 => 0.0f32..360.0,
        1 => (0u8..8).prop_map(|k| f32::from(k) * 45.0),
    ]
}

/// A random grid (or one of one-cell corridors: every cell blocked but one row and one
/// column) with random rule costs.
fn case_with_rules() -> impl Strategy<Value = Option<(Case, Rules)>> {
    (case(), any::<bool>(), any::<u64>())
        .prop_flat_map(|(c, corridor, seed)| {
            let n = c.as_ref().map_or(0, |c| c.mask.len());
            let patch = (0u32..36, 0u32..36, 1u32..12, 1u32..12, lane_direction());
            (
                Just((c, corridor, seed)),
                proptest::collection::vec(prop_oneof![3 => Just(1.0f32), 2 => 0.3f32..4.0], n),
                proptest::collection::vec(patch, 0..5),
            )
        })
        .prop_map(|((c, corridor, seed), factors, patches)| {
            let mut c = c?;
            if corridor {
                let (row, col) = (
                    (seed % u64::from(c.h)) as u32,
                    (seed % u64::from(c.w)) as u32,
                );
                let w = c.w as usize;
                for (i, m) in c.mask.iter_mut().enumerate() {
                    *m = (i / w) as u32 != row && (i % w) as u32 != col;
                }
                let free: Vec<usize> = (0..c.mask.len()).filter(|&i| !c.mask[i]).collect();
                c.start = free[(seed as usize / 7) % free.len()];
                c.goal = free[(seed as usize / 13) % free.len()];
            }
            let lanes = paint(c.w, c.h, &patches);
            Some((c, Rules { factors, lanes }))
        })
}

/// The lane direction of every cell: the last patch holding it, NaN outside every patch.
fn paint(w: u32, h: u32, patches: &[Patch]) -> Vec<f32> {
    let mut lanes = vec![f32::NAN; (w * h) as usize];
    for &(r0, c0, ph, pw, d) in patches {
        for r in r0..(r0 + ph).min(h) {
            for c in c0..(c0 + pw).min(w) {
                lanes[(r * w + c) as usize] = d;
            }
        }
    }
    lanes
}

/// The bearing of a move of `dr` rows (south) and `dc` columns (east), degrees clockwise from
/// north, on cells `dx` × `dy` metres: computed here, not by the crate.
fn bearing(grid: &NavGrid, dr: f64, dc: f64) -> f64 {
    let (dx, dy) = grid.cell_size_m();
    let b = (dc * dx).atan2(-dr * dy).to_degrees();
    if b < 0.0 {
        b + 360.0
    } else {
        b
    }
}

/// The lane factor of `encroute_grid::costs` (1 up to 22.5° off, growing with the sine of the
/// deviation to 2 at 90° and up to the slack past it, nothing beyond), written here from its documented shape.
fn lane_cost(lane: Option<f32>, bearing: f64) -> Option<f64> {
    let Some(l) = lane else { return Some(1.0) };
    let mut d = (bearing - f64::from(l)).abs() % 360.0;
    if d > 180.0 {
        d = 360.0 - d;
    }
    if d > 90.0 + encroute_grid::costs::LANE_CROSSING_SLACK_DEG {
        return None;
    }
    let free = (22.5f64).to_radians().sin();
    let s = d.min(90.0).to_radians().sin();
    Some(1.0 + ((s - free) / (1.0 - free)).max(0.0))
}

/// What each metre in cell `k` on `bearing` costs beyond its weight: factor × lane factor.
fn rule_at(grid: &NavGrid, k: usize, bearing: f64) -> Option<f64> {
    let costs = grid.rule_costs();
    Some(f64::from(costs.factor(k)) * lane_cost(costs.lane(k), bearing)?)
}

/// A reference Dijkstra with the directional costs: a move is allowed when it goes with the
/// lanes of both cells; it costs `len × w(j) × rule(j)` (`Entered`, `w = 1` unweighted) or
/// half of it in each cell (`Integrated`).
fn directional_reference(
    grid: &NavGrid,
    start: usize,
    goal: usize,
    weighted: bool,
    integrated: bool,
) -> Option<f64> {
    let w = grid.width() as i64;
    let mut dist = vec![f64::INFINITY; grid.len()];
    let mut open = BTreeSet::new();
    dist[start] = 0.0;
    open.insert((0u64, start));
    while let Some((bits, i)) = open.pop_first() {
        let d = f64::from_bits(bits);
        if d > dist[i] {
            continue;
        }
        if i == goal {
            return Some(d);
        }
        for (j, len) in moves(grid, i) {
            let (dr, dc) = (
                (j as i64 / w - i as i64 / w) as f64,
                (j as i64 % w - i as i64 % w) as f64,
            );
            let b = bearing(grid, dr, dc);
            let (Some(ri), Some(rj)) = (rule_at(grid, i, b), rule_at(grid, j, b)) else {
                continue;
            };
            let weight = |k: usize| {
                if weighted {
                    f64::from(grid.weight(k))
                } else {
                    1.0
                }
            };
            let c = if integrated {
                0.5 * len * (weight(i) * ri + weight(j) * rj)
            } else {
                len * weight(j) * rj
            };
            if d + c < dist[j] {
                dist[j] = d + c;
                open.insert(((d + c).to_bits(), j));
            }
        }
    }
    None
}

/// Cells the segment between the centres of `a` and `b` crosses for some length (not only at
/// a corner): some corner of the cell lies strictly on each side of it.
fn crossed(grid: &NavGrid, a: usize, b: usize) -> Vec<usize> {
    let w = grid.width() as i64;
    let (ar, ac) = (a as i64 / w, a as i64 % w);
    let (br, bc) = (b as i64 / w, b as i64 % w);
    if a == b {
        return vec![a];
    }
    let (x0, y0, x1, y1) = (2 * ac + 1, 2 * ar + 1, 2 * bc + 1, 2 * br + 1);
    let side = |px: i64, py: i64| ((x1 - x0) * (py - y0) - (y1 - y0) * (px - x0)).signum();
    let mut out = Vec::new();
    for r in ar.min(br)..=ar.max(br) {
        for c in ac.min(bc)..=ac.max(bc) {
            let s: Vec<i64> = [(0, 0), (2, 0), (0, 2), (2, 2)]
                .iter()
                .map(|&(ox, oy)| side(2 * c + ox, 2 * r + oy))
                .collect();
            if s.contains(&1) && s.contains(&-1) {
                out.push((r * w + c) as usize);
            }
        }
    }
    out
}

/// Whether the leg between the centres of `a` and `b` runs against a lane in a cell it
/// crosses.
fn against_a_lane(grid: &NavGrid, a: usize, b: usize) -> bool {
    let w = grid.width() as i64;
    let (dr, dc) = (
        (b as i64 / w - a as i64 / w) as f64,
        (b as i64 % w - a as i64 % w) as f64,
    );
    let brg = bearing(grid, dr, dc);
    crossed(grid, a, b)
        .into_iter()
        .any(|k| lane_cost(grid.rule_costs().lane(k), brg).is_none())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn every_search_is_exact_for_directional_costs(cr in case_with_rules()) {
        let Some((case, rules)) = cr else { return Ok(()); };
        let costs = RuleCosts::none()
            .with_factors(rules.factors.clone(), case.w, case.h)
            .and_then(|c| c.with_lanes(&rules.lanes, case.w, case.h))
            .expect("shapes match");
        let grid = case.grid().with_rule_costs(costs).expect("shapes match");
        let (s, g) = (case.start, case.goal);
        let mut space = SearchSpace::new();
        for weighted in [false, true] {
            let want = directional_reference(&grid, s, g, weighted, false);
            let found = [
                ("dijkstra", dijkstra(&grid, &mut space, s, g, weighted)),
                ("astar", astar(&grid, &mut space, s, g, weighted)),
                ("improved-astar", improved_astar(&grid, &mut space, s, g, weighted)),
                ("fast", fast(&grid, &mut space, s, g, weighted)),
                ("fast+landmarks", fast_with_landmarks(&grid, &mut space, (s, g), weighted, &Landmarks::new(&grid, 3, weighted))),
            ];
            for (name, p) in found {
                let pic = art(&grid, p.as_ref().map_or(&[][..], |p| &p.cells), s, g);
                match (want, p) {
                    (None, None) => {}
                    (Some(cost), Some(p)) => {
                        prop_assert!(close(p.cost, cost), "{name} weighted={weighted}: cost {} vs reference {cost}\n{pic}", p.cost);
                        prop_assert!(check_grid_path(&grid, &p.cells, s, g).is_ok(), "{name}: {:?}\n{pic}", check_grid_path(&grid, &p.cells, s, g));
                        prop_assert!(close(encroute_planner::grid_path_cost(&grid, &p.cells, weighted), p.cost), "{name}: reported cost is not the path's cost\n{pic}");
                        for pair in p.cells.windows(2) {
                            prop_assert!(!against_a_lane(&grid, pair[0] as usize, pair[1] as usize), "{name}: move {pair:?} against a lane\n{pic}");
                        }
                    }
                    (want, p) => prop_assert!(false, "{name} weighted={weighted}: reference {want:?}, found {:?}\n{pic}", p.map(|p| p.cost)),
                }
            }
            // The cost-to-go field runs the directed costs backwards: the same optimum.
            let options = PlanOptions { weights: weighted, smooth: false, snap: None, ..PlanOptions::new(Algorithm::Fast) };
            let field = Planner::new(&grid).field_to(grid.center_of(grid.cell(g)), &options).expect("the goal is free");
            match (want, field.path_from(s)) {
                (None, None) => {}
                (Some(cost), Some(p)) => prop_assert!(close(p.cost, cost), "route_from weighted={weighted}: cost {} vs reference {cost}\n{}", p.cost, art(&grid, &p.cells, s, g)),
                (want, p) => prop_assert!(false, "route_from weighted={weighted}: reference {want:?}, found {:?}", p.map(|p| p.cost)),
            }
            let t = theta_star(&grid, &mut space, s, g, weighted);
            let best = directional_reference(&grid, s, g, weighted, true);
            // Theta* reaches wherever the grid does (a closed neighbour's grid move is always
            // among its choices); it may reach more where lanes of different directions meet:
            // a grid move is judged in both its cells, a segment in each cell it crosses with its
            // own bearing. Such a path is checked leg by leg below.
            prop_assert!(t.is_some() || best.is_none(), "the integrated grid reaches the goal and theta* does not");
            if let Some(t) = t {
                let pic = art(&grid, &t.cells, s, g);
                let best = best.unwrap_or(f64::INFINITY);
                prop_assert!(t.cost <= best * (1.0 + 1e-9), "theta* {} above the integrated grid optimum {best}\n{pic}", t.cost);
                let mut sum = 0.0;
                for pair in t.cells.windows(2) {
                    let (a, b) = (pair[0] as usize, pair[1] as usize);
                    prop_assert!(!against_a_lane(&grid, a, b), "theta* leg {pair:?} against a lane\n{pic}");
                    sum += segment_cost(&grid, a, b, weighted).unwrap_or(f64::INFINITY);
                }
                prop_assert!(close(sum, t.cost), "theta* cost {} is not its segments' {sum}\n{pic}", t.cost);
            }
        }
        // Smoothing never turns a leg against a lane nor raises the rules' cost of the route.
        if let Some(p) = improved_astar(&grid, &mut space, s, g, true) {
            let rules_cost = |cells: &[u32]| -> f64 {
                cells.windows(2).map(|w| segment_cost(&grid, w[0] as usize, w[1] as usize, false).unwrap_or(f64::INFINITY)).sum()
            };
            let sm = smooth(&grid, &p.cells);
            let pic = art(&grid, &sm, s, g);
            for pair in sm.windows(2) {
                prop_assert!(!against_a_lane(&grid, pair[0] as usize, pair[1] as usize), "smoothed leg {pair:?} against a lane\n{pic}");
            }
            let (before, after) = (rules_cost(&p.cells), rules_cost(&sm));
            let allowed = before * (1.0 + encroute_planner::COST_TOLERANCE) * (1.0 + 1e-9);
            prop_assert!(after <= allowed, "smoothing raised the rules' cost from {before} to {after}\n{pic}");
        }
    }
}

/// An island rectangle or a band of weights: row, column, height, width.
type Rect = (u32, u32, u32, u32);

/// Open water with islands, the setting where the fast search prunes: rectangles and single
/// rocks on a grid large enough for uniform water (narrow gaps between islands and diagonals
/// past blocked corners come from the random placement), optionally with bands of a
/// caller's weights (a cost map whose bands are uniform inside and change at their edges).
fn open_case() -> impl Strategy<Value = Option<(Case, Option<Vec<f32>>)>> {
    let rect = (0u32..64, 0u32..64, 1u32..20, 1u32..20);
    let band = (
        (0u32..64, 0u32..64, 1u32..30, 1u32..30),
        prop_oneof![Just(1.5f32), Just(3.0), Just(20.0), 1.0f32..5.0],
    );
    (
        (8u32..64, 8u32..64, 0.003f64..0.007),
        proptest::collection::vec(rect, 0..7),
        proptest::collection::vec((0u32..64, 0u32..64), 0..30),
        proptest::option::of(proptest::collection::vec(band, 1..5)),
        (any::<u64>(), any::<u64>()),
    )
        .prop_map(|((w, h, dlat), rects, rocks, bands, (a, b))| {
            let inside = |(r0, c0, rh, rw): Rect, r: u32, c: u32| {
                (r0..r0 + rh).contains(&r) && (c0..c0 + rw).contains(&c)
            };
            let mask: Vec<bool> = (0..w * h)
                .map(|i| {
                    let (r, c) = (i / w, i % w);
                    rects.iter().any(|&q| inside(q, r, c)) || rocks.contains(&(r, c))
                })
                .collect();
            let weights = bands.map(|bands| {
                (0..w * h)
                    .map(|i| {
                        let (r, c) = (i / w, i % w);
                        bands
                            .iter()
                            .rev()
                            .find(|&&(q, _)| inside(q, r, c))
                            .map(|&(_, v)| v)
                            .unwrap_or(1.0)
                    })
                    .collect()
            });
            let free: Vec<usize> = (0..mask.len()).filter(|&i| !mask[i]).collect();
            if free.is_empty() {
                return None;
            }
            let start = free[(a % free.len() as u64) as usize];
            let goal = free[(b % free.len() as u64) as usize];
            Some((
                Case {
                    w,
                    h,
                    mask,
                    dlat,
                    start,
                    goal,
                },
                weights,
            ))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    #[test]
    fn the_fast_search_is_exact_in_open_water(
        oc in open_case(),
        k in 1usize..6,
        starts in proptest::collection::vec(any::<u64>(), 1..6),
        areas in proptest::option::of(proptest::collection::vec(((0u32..64, 0u32..64, 1u32..30, 1u32..30), prop_oneof![Just(0.9f32), Just(1.5), Just(3.0)]), 1..4)),
        lanes in proptest::collection::vec((0u32..64, 0u32..64, 1u32..20, 1u32..20, lane_direction()), 0..3),
    ) {
        let Some((case, weights)) = oc else { return Ok(()); };
        let mut grid = case.grid();
        let custom = weights.is_some();
        if let Some(w) = weights {
            grid = grid.with_weights(w).expect("weights are at least 1");
        }
        // Areas of the rules' factors (uniform inside) and traffic lanes.
        let factors: Vec<f32> = (0..case.w * case.h)
            .map(|i| {
                let (r, c) = (i / case.w, i % case.w);
                areas.iter().flatten().rev()
                    .find(|&&((r0, c0, rh, rw), _)| (r0..r0 + rh).contains(&r) && (c0..c0 + rw).contains(&c))
                    .map_or(1.0, |&(_, f)| f)
            })
            .collect();
        let ruled = areas.is_some() || !lanes.is_empty();
        if ruled {
            let costs = RuleCosts::none()
                .with_factors(factors, case.w, case.h)
                .and_then(|c| c.with_lanes(&paint(case.w, case.h, &lanes), case.w, case.h))
                .expect("shapes match");
            grid = grid.with_rule_costs(costs).expect("shapes match");
        }
        let (s, g) = (case.start, case.goal);
        let mut space = SearchSpace::new();
        for weighted in [false, true] {
            let model = if weighted { Model::Entered } else { Model::Length };
            let exact = |from: usize| if ruled { directional_reference(&grid, from, g, weighted, false) } else { reference(&grid, from, g, model) };
            let want = exact(s);
            let f = fast(&grid, &mut space, s, g, weighted);
            let pic = art(&grid, f.as_ref().map_or(&[][..], |p| &p.cells), s, g);
            match (want, f) {
                (None, None) => {}
                (Some(cost), Some(p)) => {
                    prop_assert!(close(p.cost, cost), "fast weighted={weighted} custom={custom}: cost {} vs reference {cost}\n{pic}", p.cost);
                    prop_assert!(check_grid_path(&grid, &p.cells, s, g).is_ok(), "fast: {:?}\n{pic}", check_grid_path(&grid, &p.cells, s, g));
                    prop_assert!(close(encroute_planner::grid_path_cost(&grid, &p.cells, weighted), p.cost), "fast: reported cost is not the path's cost\n{pic}");
                }
                (want, f) => prop_assert!(false, "fast weighted={weighted}: reference {want:?}, found {:?}\n{pic}", f.map(|p| p.cost)),
            }
            // The landmark bound: the same optimum.
            let landmarks = Landmarks::new(&grid, k, weighted);
            prop_assert!(landmarks.cells().len() <= k);
            let l = fast_with_landmarks(&grid, &mut space, (s, g), weighted, &landmarks);
            prop_assert_eq!(l.is_some(), want.is_some(), "fast+landmarks reaches the goal exactly when the reference does");
            if let (Some(l), Some(cost)) = (l, want) {
                let pic = art(&grid, &l.cells, s, g);
                prop_assert!(close(l.cost, cost), "fast+{k} landmarks weighted={weighted}: cost {} vs reference {cost}\n{pic}", l.cost);
                prop_assert!(check_grid_path(&grid, &l.cells, s, g).is_ok(), "fast+landmarks: {:?}\n{pic}", check_grid_path(&grid, &l.cells, s, g));
                prop_assert!(close(encroute_planner::grid_path_cost(&grid, &l.cells, weighted), l.cost), "fast+landmarks: reported cost is not the path's cost\n{pic}");
            }
            // The cost-to-go field: the optimum from random starts.
            let options = PlanOptions { weights: weighted, smooth: false, snap: None, ..PlanOptions::new(Algorithm::Fast) };
            let mut planner = Planner::new(&grid);
            let field = planner.field_to(grid.center_of(grid.cell(g)), &options).expect("the goal is free");
            let free: Vec<usize> = (0..grid.len()).filter(|&i| !grid.is_blocked(i)).collect();
            for from in starts.iter().map(|&r| free[(r % free.len() as u64) as usize]).chain([s, g]) {
                let want = exact(from);
                let got = field.path_from(from);
                prop_assert_eq!(got.is_some(), want.is_some(), "route_from reaches the goal from {} exactly when the reference does", from);
                prop_assert_eq!(field.cost_to_go(from).is_some(), want.is_some());
                if let (Some(p), Some(cost)) = (got, want) {
                    let pic = art(&grid, &p.cells, from, g);
                    prop_assert!(close(p.cost, cost), "route_from weighted={weighted}: cost {} vs reference {cost}\n{pic}", p.cost);
                    prop_assert!(check_grid_path(&grid, &p.cells, from, g).is_ok(), "route_from: {:?}\n{pic}", check_grid_path(&grid, &p.cells, from, g));
                    let approx = field.cost_to_go(from).unwrap_or(f64::NAN);
                    prop_assert!(approx <= cost && approx >= cost * (1.0 - 1e-6) - 1e-6, "cost to go {approx} vs {cost}");
                }
            }
        }
    }
}
