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

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::error::Error;

use encroute_grid::{build, GridSpec, NavGrid, VesselProfile};
use encroute_planner::search::best_first;
use encroute_planner::{nearest_free, pilot_quantity, Algorithm, LonLat, Planner, SearchSpace};

const PAIRS: [((f64, f64), (f64, f64)); 5] = [
    ((38.990, 76.370), (38.410, 76.349)),
    ((38.960, 76.453), (38.629, 76.146)),
    ((38.760, 76.524), (38.526, 76.312)),
    ((38.859, 76.280), (38.436, 76.429)),
    ((38.701, 76.174), (38.985, 76.400)),
];

/// The exact weighted cost from every cell to `goal` (moves as the planner's: 8-connected, no
/// corner cutting, length × weight of the cell entered).
fn cost_to_goal(grid: &NavGrid, goal: usize) -> Vec<f64> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (dx, dy) = grid.cell_size_m();
    let free = |r: i64, c: i64| {
        r >= 0 && c >= 0 && r < h && c < w && !grid.is_blocked((r * w + c) as usize)
    };
    let mut dist = vec![f64::INFINITY; grid.len()];
    let mut open = BinaryHeap::new();
    dist[goal] = 0.0;
    open.push(Reverse((0u64, goal)));
    while let Some(Reverse((bits, u))) = open.pop() {
        let du = f64::from_bits(bits);
        if du > dist[u] {
            continue;
        }
        // Every move v → u costs its length times the weight of u.
        let wu = f64::from(grid.weight(u));
        let (r, c) = (u as i64 / w, u as i64 % w);
        for (dr, dc) in [
            (-1, 0),
            (1, 0),
            (0, -1),
            (0, 1),
            (-1, -1),
            (-1, 1),
            (1, -1),
            (1, 1),
        ] {
            let (rv, cv) = (r + dr, c + dc);
            if !free(rv, cv) || (dr != 0 && dc != 0 && !(free(rv, c) && free(r, cv))) {
                continue;
            }
            let len = ((dr as f64 * dy).powi(2) + (dc as f64 * dx).powi(2)).sqrt();
            let v = (rv * w + cv) as usize;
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
    let chart = encroute_s57::open(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa/US4MD81M/US4MD81M.000"
    ))?;
    let grid = build(
        &chart,
        &VesselProfile::new(2.5).with_ukc(0.5),
        &GridSpec::metres(size),
    )?;
    let w = grid.width() as usize;
    let (dx, dy) = grid.cell_size_m();
    let dd = dx.hypot(dy);
    let pos = |r: usize, c: usize| ((c as f64 + 0.5) * dx, (r as f64 + 0.5) * dy);
    let mut planner = Planner::new(&grid);
    let mut space = SearchSpace::new();
    println!("{size} m cells, safety depth 3 m: cells expanded per heuristic");
    println!("pair  dijkstra  paper (euclid × p)  h* × p  h*  octile");
    let mut sums = [0usize; 5];
    for (k, (a, b)) in PAIRS.iter().enumerate() {
        let idx = |(lat, lon): (f64, f64)| -> Result<usize, Box<dyn Error>> {
            let p = LonLat::new(-lon, lat);
            let i = grid
                .cell_of(p)
                .and_then(|c| grid.index(c))
                .ok_or("pair outside the grid")?;
            Ok(if grid.is_blocked(i) {
                nearest_free(&grid, p).ok_or("no water")?.0
            } else {
                i
            })
        };
        let (s, g) = (idx(*a)?, idx(*b)?);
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
