//! How many cells could the paper's improved A* expand at best? Its heuristic is a distance
//! times the pilot quantity p = 3/(4 − sin θ) ∈ [¾, 1] (eq. 5). This example runs, on the five
//! benchmark pairs of US4MD81M, the best-first search with
//!
//! - the paper's heuristic (Euclidean distance × p),
//! - the exact remaining cost h* (from a reverse Dijkstra) × p: the strongest heuristic of the
//!   paper's form,
//! - h* alone, and the octile distance alone (for scale),
//!
//! and prints the cells each expands next to Dijkstra's:
//! `cargo run --release -p encroute-planner --example heuristic_bound -- 50`.

#[path = "../benches/support/mod.rs"]
mod support;

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::error::Error;

use encroute_grid::NavGrid;
use encroute_planner::search::best_first;
use encroute_planner::{pilot_quantity, Algorithm, Planner, SearchSpace};
use support::{bay_grid, endpoints, moves, us4md81m};

/// The exact weighted cost from every cell to `goal` (moves as the planner's: 8-connected, no
/// corner cutting, length × weight of the cell entered).
fn cost_to_goal(grid: &NavGrid, goal: usize) -> Vec<f64> {
    let mut dist = vec![f64::INFINITY; grid.len()];
    let mut open = BinaryHeap::new();
    dist[goal] = 0.0;
    open.push(Reverse((0u64, goal)));
    while let Some(Reverse((bits, u))) = open.pop() {
        let du = f64::from_bits(bits);
        if du > dist[u] {
            continue;
        }
        // Moves are symmetric; every move v → u costs its length times the weight of u.
        let wu = f64::from(grid.weight(u));
        for (v, len) in moves(grid, u) {
            let dv = du + len * wu;
            if dv < dist[v] {
                dist[v] = dv;
                open.push(Reverse((dv.to_bits(), v)));
            }
        }
    }
    dist
}

fn main() -> Result<(), Box<dyn Error>> {
    let size: f64 = std::env::args().nth(1).map_or(Ok(50.0), |s| s.parse())?;
    let chart = encroute_s57::open(us4md81m())?;
    let grid = bay_grid(&chart, size)?;
    let w = grid.width() as usize;
    let (dx, dy) = grid.cell_size_m();
    let dd = dx.hypot(dy);
    let pos = |r: usize, c: usize| ((c as f64 + 0.5) * dx, (r as f64 + 0.5) * dy);
    let mut planner = Planner::new(&grid);
    let mut space = SearchSpace::new();
    println!("{size} m cells, safety depth 3 m: cells expanded per heuristic");
    println!("pair  dijkstra  paper (euclid × p)  h* × p  h*  octile");
    let mut sums = [0usize; 5];
    for (k, (s, g)) in endpoints(&grid)?.into_iter().enumerate() {
        let d = planner
            .search(Algorithm::Dijkstra, s, g, true)
            .ok_or("no route")?;
        let paper = planner
            .search(Algorithm::ImprovedAStar, s, g, true)
            .ok_or("no route")?;
        let exact = cost_to_goal(&grid, g);
        let (sp, gp) = (pos(s / w, s % w), pos(g / w, g % w));
        let hp = best_first(&grid, &mut space, s, g, true, |r, c| {
            exact[r * w + c] * pilot_quantity(pos(r, c), sp, gp)
        })
        .ok_or("no route")?;
        let hstar =
            best_first(&grid, &mut space, s, g, true, |r, c| exact[r * w + c]).ok_or("no route")?;
        let octile = best_first(&grid, &mut space, s, g, true, |r, c| {
            let (x, y) = pos(r, c);
            let (ax, ay) = ((x - gp.0).abs() / dx, (y - gp.1).abs() / dy);
            if ax < ay {
                ax * dd + (ay - ax) * dy
            } else {
                ay * dd + (ax - ay) * dx
            }
        })
        .ok_or("no route")?;
        for p in [&paper, &hp, &hstar, &octile] {
            // Every one of these heuristics is admissible; h* × p and h* need not be
            // consistent, so check that the optimum was still found.
            if (p.cost - d.cost).abs() > 1e-9 * d.cost {
                println!(
                    "  (pair {}: a search ended {:.3} m above the optimum)",
                    k + 1,
                    p.cost - d.cost
                );
            }
        }
        let row = [
            d.expanded,
            paper.expanded,
            hp.expanded,
            hstar.expanded,
            octile.expanded,
        ];
        for (s, v) in sums.iter_mut().zip(row) {
            *s += v;
        }
        println!(
            "{}  {}  {}  {}  {}  {}",
            k + 1,
            row[0],
            row[1],
            row[2],
            row[3],
            row[4]
        );
    }
    let pct = |v: usize| 100.0 * v as f64 / sums[0] as f64;
    println!(
        "all  {}  {} ({:.0} %)  {} ({:.0} %)  {} ({:.0} %)  {} ({:.0} %)",
        sums[0],
        sums[1],
        pct(sums[1]),
        sums[2],
        pct(sums[2]),
        sums[3],
        pct(sums[3]),
        sums[4],
        pct(sums[4])
    );
    Ok(())
}
