//! Times one algorithm on the five benchmark pairs of US4MD81M at one cell size, with CPU
//! time so that a busy machine disturbs the numbers less than wall time:
//! `cargo run --release -p encroute-planner --example speed -- improved-astar 50 5`.
//! The algorithm may also be `pathfinding-astar` or `pathfinding-dijkstra`: the `pathfinding`
//! crate on the same grid with the same weighted move costs (and the improved A* heuristic).
//! It may also be `fast-landmarks` (the fast search after `Planner::with_landmarks(8)`, whose
//! cost is printed apart) or `route-from` (one cost-to-go field per goal, then the path from
//! the start read off it; the fields' time is printed apart).
//! A fourth argument names a directory to dump the grid into for `benches/scipy_dijkstra.py`.

#[path = "../benches/support/mod.rs"]
mod support;

use std::error::Error;
use std::time::Instant;

use encroute_planner::{improved_heuristic, Algorithm, Planner};
use support::{bay_grid, endpoints, pos, successors, us4md81m, Cost};

fn cpu_seconds() -> f64 {
    // /proc/self/stat fields 14 and 15: user and system time in clock ticks (100 Hz).
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = s.rsplit(')').next()?.to_string();
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
        })
        .unwrap_or(0.0)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args
        .first()
        .map_or("improved-astar", |s| s.as_str())
        .to_string();
    let peer = name.starts_with("pathfinding-") || name == "route-from";
    let algorithm: Algorithm = if name == "fast-landmarks" {
        Algorithm::Fast
    } else if peer {
        Algorithm::ImprovedAStar
    } else {
        name.parse()?
    };
    let size: f64 = args.get(1).map_or(Ok(50.0), |s| s.parse())?;
    let reps: usize = args.get(2).map_or(Ok(5), |s| s.parse())?;
    let chart = encroute_s57::open(us4md81m())?;
    let grid = bay_grid(&chart, size)?;
    let pairs = endpoints(&grid)?;
    let mut planner = Planner::new(&grid);
    if name == "fast-landmarks" {
        let (c0, t0) = (cpu_seconds(), Instant::now());
        planner = planner.with_landmarks(8);
        let l = planner.landmarks().map_or(0, |l| l.memory_bytes());
        println!(
            "landmarks: 8 in {:.0} ms CPU, {:.0} ms wall, {:.1} MB ({:.1} bytes per cell)",
            (cpu_seconds() - c0) * 1e3,
            t0.elapsed().as_secs_f64() * 1e3,
            l as f64 / 1e6,
            l as f64 / grid.len() as f64
        );
    }
    let fields: Vec<_> = if name == "route-from" {
        let (c0, t0) = (cpu_seconds(), Instant::now());
        let options = encroute_planner::PlanOptions::new(Algorithm::Fast);
        let f: Vec<_> = pairs
            .iter()
            .map(|&(_, g)| {
                let at = grid.center_of(grid.cell(g));
                planner.field_to(at, &options).expect("goal on the grid")
            })
            .collect();
        println!(
            "fields: {} in {:.0} ms CPU, {:.0} ms wall, {:.1} bytes per cell each",
            f.len(),
            (cpu_seconds() - c0) * 1e3,
            t0.elapsed().as_secs_f64() * 1e3,
            f[0].memory_bytes() as f64 / grid.len() as f64
        );
        f
    } else {
        Vec::new()
    };
    if let Some(dir) = args.get(3) {
        // Dump the grid for `benches/scipy_dijkstra.py`: weights (f32, infinity = blocked,
        // row-major), and the shape, cell size, pairs and our optimal weighted costs.
        let dir = std::path::Path::new(dir);
        std::fs::create_dir_all(dir)?;
        let bytes: Vec<u8> = grid
            .weights()
            .iter()
            .flat_map(|w| w.to_le_bytes())
            .collect();
        std::fs::write(dir.join("weights.f32"), bytes)?;
        let (dx, dy) = grid.cell_size_m();
        let mut meta = format!("{} {} {dx} {dy}\n", grid.width(), grid.height());
        for &(s, g) in &pairs {
            let cost = planner
                .search(Algorithm::Dijkstra, s, g, true)
                .map_or(f64::NAN, |p| p.cost);
            meta.push_str(&format!("{s} {g} {cost:.12e}\n"));
        }
        std::fs::write(dir.join("meta.txt"), meta)?;
    }
    let mut expanded = 0;
    let (c0, t0) = (cpu_seconds(), Instant::now());
    for _ in 0..reps {
        for (k, &(s, g)) in pairs.iter().enumerate() {
            if let Some(f) = fields.get(k) {
                expanded += f.path_from(s).map_or(0, |p| p.expanded);
            } else if name == "pathfinding-astar" {
                let (gs, gg) = (pos(&grid, s), pos(&grid, g));
                let r = pathfinding::directed::astar::astar(
                    &s,
                    |&i| successors(&grid, i),
                    |&i| Cost(improved_heuristic(pos(&grid, i), gs, gg)),
                    |&i| i == g,
                );
                expanded += usize::from(r.is_some());
            } else if name == "pathfinding-dijkstra" {
                let r = pathfinding::directed::dijkstra::dijkstra(
                    &s,
                    |&i| successors(&grid, i),
                    |&i| i == g,
                );
                expanded += usize::from(r.is_some());
            } else {
                expanded += planner
                    .search(algorithm, s, g, true)
                    .map_or(0, |p| p.expanded);
            }
        }
    }
    let n = (reps * pairs.len()) as f64;
    println!(
        "{name} {size} m: {:.2} ms CPU, {:.2} ms wall per pair, {:.0} expanded per pair (1 = found, for pathfinding)",
        (cpu_seconds() - c0) * 1e3 / n,
        t0.elapsed().as_secs_f64() * 1e3 / n,
        expanded as f64 / n
    );
    Ok(())
}
