//! A USV mission on the bundled chart through the facade: decode and grid once, plan a
//! multi-leg patrol with one reusable planner, then check the plan against a deeper vessel's
//! grid built from the same decoded chart.
//!
//! ```text
//! cargo run --release --example mission
//! ```

use std::time::Instant;

use encroute::grid::{CellSize, GridSpec, VesselProfile};
use encroute::planner::{PlanOptions, Position};
use encroute::s57::LonLat;
use encroute::Encroute;

fn main() -> Result<(), encroute::Error> {
    let chart = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/noaa/US4MD81M/US4MD81M.000"
    );
    let t = Instant::now();
    let mut env = Encroute::builder()
        .chart(chart)
        .vessel(VesselProfile::new(1.2).with_ukc(0.3).with_clearance(25.0))
        .cell(CellSize::Metres(50.0))
        .build()?;
    let g = env.grid();
    println!(
        "{} × {} grid ready in {:.0} ms",
        g.width(),
        g.height(),
        t.elapsed().as_secs_f64() * 1000.0
    );

    // A patrol down the bay and back: Bay Bridge, off Thomas Point, mid-bay, off Kent Point.
    let stops = [
        LonLat::new(-76.370, 38.990),
        LonLat::new(-76.420, 38.880),
        LonLat::new(-76.420, 38.700),
        LonLat::new(-76.360, 38.820),
        LonLat::new(-76.370, 38.990),
    ];
    let options = PlanOptions::default();
    let mut planner = env.planner();
    let mut legs = Vec::new();
    let (mut total_nm, mut total_ms) = (0.0, 0.0);
    for pair in stops.windows(2) {
        let route = planner.plan(pair[0], pair[1], &options)?;
        let m = &route.metrics;
        println!(
            "{} → {}: {:.2} NM, {} waypoints, {} potential hazards, {:.1} ms",
            Position(pair[0]),
            Position(pair[1]),
            m.distance_nm,
            m.route_nodes,
            m.potential_hazards,
            m.search_time.as_secs_f64() * 1000.0
        );
        total_nm += m.distance_nm;
        total_ms += m.search_time.as_secs_f64() * 1000.0;
        legs.push(route);
    }
    println!("patrol: {total_nm:.2} NM, searched in {total_ms:.1} ms");

    // Loaded deeper: rebuild the grid from the decoded chart and re-check every leg.
    let spec: GridSpec = *env.spec();
    env.regrid(
        VesselProfile::new(4.5).with_ukc(0.5).with_clearance(25.0),
        spec,
    )?;
    for (i, leg) in legs.iter().enumerate() {
        match env.blocked_leg(leg) {
            None => println!("leg {}: still clear at 4.5 m draft", i + 1),
            Some(k) => println!(
                "leg {}: segment {} now touches a cell the deeper vessel cannot use; replan",
                i + 1,
                k + 1
            ),
        }
    }
    Ok(())
}
