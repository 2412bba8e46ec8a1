//! The path being smoothed and the test of one shortcut against rules 1–6 (see the
//! [module](super) doc).

use std::collections::HashMap;

use encroute_grid::NavGrid;

use super::leg::{leg, metre_cost, square_distance};
use super::{blocked_around, COST_TOLERANCE, SHORTCUT_SLACK};
use crate::search::Moves;
use crate::supercover::walk;

/// The input path with what each of its legs touches: the largest safety weight, the
/// clearance to blocked squares, the cost under rules 5–6 up to each waypoint, and for each
/// nearby blocked cell the legs it is near (in order).
pub(super) struct Input<'a> {
    grid: &'a NavGrid,
    pub moves: &'a Moves,
    pub path: &'a [u32],
    leg_weight: Vec<f64>,
    leg_clear: Vec<f64>,
    cost_to: Vec<f64>,
    near: HashMap<u32, Vec<u32>>,
    /// Length of the input, grid metres.
    pub len: f64,
    /// Whether costs are compared (rules 5–6): a cost map or rule costs.
    priced: bool,
    /// How much dearer than the legs it replaces a shortcut may be (1 on a plain cost map).
    slack: f64,
    /// How much dearer than the input the smoothed route may be (1 on a plain cost map).
    tolerance: f64,
}

impl<'a> Input<'a> {
    /// `path` (at least two cells, all inside the grid) on `grid`.
    pub fn new(grid: &'a NavGrid, moves: &'a Moves, path: &'a [u32]) -> Self {
        let legs = path.len() - 1;
        let mut input = Input {
            grid,
            moves,
            path,
            leg_weight: vec![1.0; legs],
            leg_clear: vec![moves.dx.min(moves.dy); legs],
            cost_to: vec![0.0; path.len()],
            near: HashMap::new(),
            len: 0.0,
            priced: grid.custom_weights().is_some() || !grid.rule_costs().is_none(),
            slack: if grid.rule_costs().is_none() {
                1.0
            } else {
                1.0 + SHORTCUT_SLACK
            },
            tolerance: if grid.rule_costs().is_none() {
                1.0
            } else {
                1.0 + COST_TOLERANCE
            },
        };
        for (k, pair) in path.windows(2).enumerate() {
            let l = leg(grid, moves, pair[0], pair[1]);
            for &b in &l.hazards {
                input.near.entry(b).or_default().push(k as u32);
            }
            input.leg_weight[k] = l.weight;
            input.leg_clear[k] = l.clear;
            input.cost_to[k + 1] = input.cost_to[k] + l.cost;
            input.len += l.len;
        }
        input
    }

    /// The number of legs of the input.
    pub fn legs(&self) -> usize {
        self.path.len() - 1
    }

    /// The cost under rules 5–6 of the route through the path cells `keep` (indices into the
    /// path), each leg as the shortcut it is; infinite when costs are not compared.
    pub fn cost_of(&self, keep: &[usize]) -> f64 {
        if !self.priced {
            return f64::INFINITY;
        }
        keep.windows(2)
            .map(|w| leg(self.grid, self.moves, self.path[w[0]], self.path[w[1]]).cost)
            .sum()
    }

    /// Whether the straight leg from path cell `i` to path cell `j` (`i < j`) may replace the
    /// legs `i..j` under rules 1–6.
    pub fn shortcut_ok(&self, i: usize, j: usize) -> bool {
        if j == i + 1 {
            return true;
        }
        let budget = if self.priced {
            (self.cost_to[j] - self.cost_to[i]) * self.slack
        } else {
            f64::INFINITY
        };
        self.chord(i, j, budget).is_some()
    }

    /// The most the smoothed route may cost under rules 5–6: the input's cost times the
    /// tolerance (1 on a plain cost map); infinite when costs are not compared.
    pub fn max_cost(&self) -> f64 {
        if self.priced {
            self.cost_to[self.legs()] * self.tolerance
        } else {
            f64::INFINITY
        }
    }

    /// The cost under rules 5–6 of the straight leg from path cell `i` to path cell `j`
    /// (`i < j`) when it obeys rules 1–4 and the lane rule against the legs `i..j` and costs
    /// at most `cap`; `None` otherwise.
    pub fn chord(&self, i: usize, j: usize, cap: f64) -> Option<f64> {
        let (grid, moves) = (self.grid, self.moves);
        let wlimit = self.leg_weight[i..j].iter().copied().fold(1.0, f64::max);
        let clear_needed = self.leg_clear[i..j]
            .iter()
            .copied()
            .fold(f64::MAX, f64::min);
        let (a, b) = (self.path[i] as usize, self.path[j] as usize);
        let len = moves.dist(a, b);
        let (pa, pb) = (moves.pos(a), moves.pos(b));
        let bearing = moves.bearing_between(a, b);
        let width = moves.width;
        let rc = |k: usize| (k / width, k % width);
        let mut cost = 0.0;
        let clear = walk(width, rc(a), rc(b), len, |cell, part| {
            if grid.is_blocked(cell) {
                return false;
            }
            let Some(c) = metre_cost(grid, moves, cell, part, bearing) else {
                return false;
            };
            cost += part * c;
            if moves.weight(grid, cell) > wlimit || cost > cap {
                return false;
            }
            self.known_hazards_only(cell, i, j) && self.clearance(cell, pa, pb) >= clear_needed
        });
        clear.then_some(cost)
    }

    /// Rule 3: every blocked neighbour of `cell` is near one of the legs `i..j`.
    fn known_hazards_only(&self, cell: usize, i: usize, j: usize) -> bool {
        let mut fine = true;
        blocked_around(self.grid, self.moves.width, cell, |b| {
            let known = self.near.get(&(b as u32)).is_some_and(|ls| {
                let first = ls.partition_point(|&l| (l as usize) < i);
                ls.get(first).is_some_and(|&l| (l as usize) < j)
            });
            fine &= known;
        });
        fine
    }

    /// Rule 4: the distance from the segment `pa`–`pb` to the blocked squares around `cell`,
    /// capped at one cell.
    fn clearance(&self, cell: usize, pa: (f64, f64), pb: (f64, f64)) -> f64 {
        let mut clear = self.moves.dx.min(self.moves.dy);
        blocked_around(self.grid, self.moves.width, cell, |n| {
            clear = clear.min(square_distance(self.moves, pa, pb, n));
        });
        clear
    }
}
