//! The paper's improved A* (section 3.1): safety weights in the move cost (eq. 1) and the
//! pilot quantity in the heuristic (eqs. 2–5).
//!
//! For the current cell C, start S and goal G (metric positions of cell centres):
//!
//! ```text
//! sin θ = |(C − G) × (S − G)| / (|C − G| · |S − G|)      (eq. 2, without the stray root)
//! p     = 3 / (4 − sin θ)                                   (eq. 3)
//! h     = |C − G| · p                                       (eq. 5)
//! ```
//!
//! `p` lies in [¾, 1], so `h` never exceeds the Euclidean distance, which never exceeds the
//! remaining cost: `h` is admissible. It is also consistent: with `d = |C − G|` and `e` the
//! distance from C to the line SG, `h = 3d² / (4d − e)`, whose partial derivatives satisfy
//! `∂h/∂d + ∂h/∂e = (15 − 6t) / (4 − t)² ≤ 1` for `t = e/d ∈ [0, 1]` (equivalent to
//! `(1 − t)² ≥ 0`); since `d` and `e` are both 1-Lipschitz, so is `h`. Hence the improved A*
//! closes every cell at its optimal cost and returns exactly the cost of a weighted Dijkstra.

use encroute_grid::NavGrid;

use crate::search::{best_first, GridPath, Moves, SearchSpace};

/// The pilot quantity `p = 3 / (4 − sin θ)` (eq. 3) for the current point `c`, start `s` and
/// goal `g` (metric coordinates). `sin θ` comes from the cross product (eq. 2); when `c` or
/// `s` coincides with `g` the angle is undefined and `sin θ = 0` is used (`p = ¾`).
#[inline]
pub fn pilot_quantity(c: (f64, f64), s: (f64, f64), g: (f64, f64)) -> f64 {
    let (cx, cy) = (c.0 - g.0, c.1 - g.1);
    let (sx, sy) = (s.0 - g.0, s.1 - g.1);
    let denom = cx.hypot(cy) * sx.hypot(sy);
    let sin = if denom > 0.0 {
        ((cx * sy - sx * cy).abs() / denom).min(1.0)
    } else {
        0.0
    };
    3.0 / (4.0 - sin)
}

/// The improved A* heuristic `h = |C − G| · p` (eq. 5) in metres.
#[inline]
pub fn improved_heuristic(c: (f64, f64), s: (f64, f64), g: (f64, f64)) -> f64 {
    (c.0 - g.0).hypot(c.1 - g.1) * pilot_quantity(c, s, g)
}

/// The cheapest 8-connected path from `start` to `goal` by the paper's improved A*, or `None`
/// when either is blocked or outside the grid, or the goal cannot be reached.
///
/// `weighted` selects the safety-weighted move cost (eq. 1, the paper's setting) or plain
/// distance.
pub fn improved_astar(
    grid: &NavGrid,
    space: &mut SearchSpace,
    start: usize,
    goal: usize,
    weighted: bool,
) -> Option<GridPath> {
    if goal >= grid.len() || start >= grid.len() {
        return None;
    }
    let moves = Moves::new(grid);
    let g = moves.pos(goal);
    let s = moves.pos(start);
    let (sx, sy) = (s.0 - g.0, s.1 - g.1);
    let ls = sx.hypot(sy);
    // With d = |C − G| and e = |(C − G) × (S − G)| / |S − G| (the distance from C to the line
    // SG), sin θ = e / d and h = d · 3 / (4 − e/d) = 3d² / (4d − e): one root, one division.
    let inv_ls = if ls > 0.0 { 1.0 / ls } else { 0.0 };
    best_first(grid, space, start, goal, weighted, move |r, c| {
        let (x, y) = moves.pos_rc(r, c);
        let (cx, cy) = (x - g.0, y - g.1);
        let d2 = cx * cx + cy * cy;
        let d = d2.sqrt();
        let e = ((cx * sy - sx * cy).abs() * inv_ls).min(d);
        if d > 0.0 {
            3.0 * d2 / (4.0 * d - e)
        } else {
            0.0
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pilot_quantity_spans_three_quarters_to_one() {
        let g = (0.0, 0.0);
        let s = (10.0, 0.0);
        assert!((pilot_quantity((5.0, 0.0), s, g) - 0.75).abs() < 1e-15);
        assert!((pilot_quantity((0.0, 7.0), s, g) - 1.0).abs() < 1e-15);
        assert_eq!(pilot_quantity(g, s, g), 0.75);
        let h = improved_heuristic((3.0, 4.0), s, g);
        assert!((0.75 * 5.0..=5.0).contains(&h));
    }

    #[test]
    fn heuristic_is_one_lipschitz() {
        // Sample pairs of nearby points; |h(a) − h(b)| ≤ |a − b| (consistency).
        let s = (37.0, -11.0);
        let g = (-5.0, 3.0);
        let mut worst: f64 = 0.0;
        for i in 0..200 {
            for j in 0..200 {
                let a = (-60.0 + i as f64 * 0.6, -60.0 + j as f64 * 0.6);
                for (ddx, ddy) in [(0.3, 0.0), (0.0, 0.3), (0.3, 0.3), (-0.3, 0.3)] {
                    let b = (a.0 + ddx, a.1 + ddy);
                    let dh = (improved_heuristic(a, s, g) - improved_heuristic(b, s, g)).abs();
                    let dab = f64::hypot(ddx, ddy);
                    worst = worst.max(dh / dab);
                }
            }
        }
        assert!(worst <= 1.0 + 1e-9, "Lipschitz ratio {worst}");
    }
}
