//! Prints the paper's Table 1 for a chart: every algorithm, with and without smoothing.
//!
//! ```text
//! cargo run --release -p encroute-planner --example table1 -- \
//!     tests/data/noaa/US4MD81M/US4MD81M.000 0.005deg 38.990 -76.370 38.410 -76.349
//! ```
//! The cell size is `<n>deg` or `<n>m`; the vessel has draft 2.5 m and under-keel clearance
//! 0.5 m (safety depth 3 m).

use std::error::Error;
use std::time::Instant;

use encroute_grid::{build, GridSpec, VesselProfile};
use encroute_planner::{Algorithm, LonLat, PlanOptions, Planner};

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [path, size, lat0, lon0, lat1, lon1] = args.as_slice() else {
        return Err("usage: table1 CELL.000 SIZE(0.005deg|50m) LAT0 LON0 LAT1 LON1".into());
    };
    let t = Instant::now();
    let chart = encroute_s57::open(path)?;
    let spec = if let Some(d) = size.strip_suffix("deg") {
        GridSpec::degrees(d.parse()?)
    } else {
        GridSpec::metres(size.trim_end_matches('m').parse()?)
    };
    let vessel = VesselProfile::new(2.5).with_ukc(0.5);
    let grid = build(&chart, &vessel, &spec)?;
    let (cw, ch) = grid.cell_size_m();
    println!(
        "grid {} × {} = {} cells of {:.1} × {:.1} m, {:.1} % blocked, built in {:.2?}",
        grid.width(),
        grid.height(),
        grid.len(),
        cw,
        ch,
        100.0 * grid.blocked_count() as f64 / grid.len() as f64,
        t.elapsed()
    );
    let start = LonLat::new(lon0.parse()?, lat0.parse()?);
    let goal = LonLat::new(lon1.parse()?, lat1.parse()?);
    let mut planner = Planner::new(&grid);
    println!(
        "| algorithm | weights | smooth | distance NM | route nodes | nodes traversed | potential hazards | turns | total turn ° | min clearance m | cost | search ms |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for algorithm in Algorithm::ALL {
        for smooth in [false, true] {
            let options = PlanOptions {
                smooth,
                snap: Some(500.0),
                ..PlanOptions::new(algorithm)
            };
            match planner.plan(start, goal, &options) {
                Ok(r) => {
                    let m = &r.metrics;
                    println!(
                        "| {algorithm} | {} | {} | {:.2} | {} | {} | {} | {} | {:.0} | {:.0} | {:.0} | {:.2} |",
                        if options.weights { "on" } else { "off" },
                        if smooth { "on" } else { "off" },
                        m.distance_nm,
                        m.route_nodes,
                        m.nodes_traversed,
                        m.potential_hazards,
                        m.turns,
                        m.total_turn_deg,
                        m.min_clearance_m,
                        r.cost,
                        m.search_time.as_secs_f64() * 1e3
                    );
                    if std::env::var_os("TABLE1_HAZARDS").is_some() {
                        let cells: Vec<u32> = r
                            .waypoint_cells
                            .iter()
                            .filter_map(|&c| grid.index(c).map(|i| i as u32))
                            .collect();
                        for h in encroute_planner::metrics::hazard_cells(&grid, &cells) {
                            let c = grid.cell(h as usize);
                            let why = grid
                                .reason(h as usize)
                                .map(|b| b.to_string())
                                .unwrap_or_default();
                            println!("  hazard {c:?} {why}");
                        }
                    }
                    for s in &r.snaps {
                        println!(
                            "  (snapped {} by {:.0} m to the {})",
                            s.which, s.distance_m, s.direction
                        );
                    }
                }
                Err(e) => println!("| {algorithm} | error: {e} |"),
            }
        }
    }
    Ok(())
}
