//! Prints what each exact search takes off its open list on the five benchmark pairs of
//! US4MD81M (safety weights on, the paper's setting), the cells the fast search's runs record
//! besides, and the cells a cost-to-go field settles and a route read off it follows:
//! `cargo run --release -p encroute-planner --example expansions -- 50` (cell size in metres).

#[path = "../benches/support/mod.rs"]
mod support;

use std::error::Error;

use encroute_planner::{Algorithm, PlanOptions, Planner};
use support::{bay_grid, endpoints, us4md81m};

fn main() -> Result<(), Box<dyn Error>> {
    let size: f64 = std::env::args().nth(1).map_or(Ok(50.0), |s| s.parse())?;
    let chart = encroute_s57::open(us4md81m())?;
    let grid = bay_grid(&chart, size)?;
    let pairs = endpoints(&grid)?;
    let mut planner = Planner::new(&grid);
    let mut marked = Planner::new(&grid).with_landmarks(8);
    println!("Expanded (taken off the open list); for the fast search also the cells reached, its runs' included.");
    println!("| pair | dijkstra | astar | improved-astar | fast (reached) | fast + 8 landmarks (reached) | route_from: cells followed (field cells) | cost m |");
    println!("|---|---|---|---|---|---|---|---|");
    for (k, &(s, g)) in pairs.iter().enumerate() {
        let mut row = Vec::new();
        let mut cost = f64::NAN;
        for a in [
            Algorithm::Dijkstra,
            Algorithm::AStar,
            Algorithm::ImprovedAStar,
            Algorithm::Fast,
        ] {
            let p = planner.search(a, s, g, true).ok_or("no path")?;
            cost = p.cost;
            row.push(if a == Algorithm::Fast {
                format!("{} ({})", p.expanded, planner.space().reached())
            } else {
                p.expanded.to_string()
            });
        }
        let l = marked
            .search(Algorithm::Fast, s, g, true)
            .ok_or("no path")?;
        row.push(format!("{} ({})", l.expanded, marked.space().reached()));
        let field = planner.field_to(
            grid.center_of(grid.cell(g)),
            &PlanOptions::new(Algorithm::Fast),
        )?;
        let r = field.path_from(s).ok_or("no path")?;
        row.push(format!("{} ({})", r.expanded, field.reached()));
        println!("| P{} | {} | {cost:.1} |", k + 1, row.join(" | "));
    }
    Ok(())
}
