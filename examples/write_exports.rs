//! Plans the demo route on the bundled chart (US4MD81M with its updates: from off the Bay
//! Bridge, 38.990 N 76.370 W, to the southern edge, 38.410 N 76.349 W, for 2.5 m draft) and
//! writes it in every export format into a directory, with a `manifest.json` that lists the
//! files and the facts a reader should find in them (waypoints, XTD, grid shape).
//!
//! The Python cross-checks in `tests/python/test_exports.py` run it:
//!
//! ```text
//! cargo run --release --example write_exports -- OUT_DIR [CELL_METRES | CELL_DEGREESdeg]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, UNIX_EPOCH};

use encroute::export::{geojson, gpx, mcap, png, rtz, RouteMeta};
use encroute::grid::{build, dangers, GridSpec, VesselProfile};
use encroute::planner::{plan, PlanOptions};
use encroute::report::RouteReport;
use encroute::s57::{open, LonLat};
use serde_json::json;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("write_exports: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1);
    let out = PathBuf::from(
        args.next()
            .ok_or("usage: write_exports OUT_DIR [CELL_METRES | CELL_DEGREESdeg]")?,
    );
    // Metres by default, degrees with a `deg` suffix (`0.005deg`, the paper's cells).
    let spec = match args.next().map(|s| s.to_string_lossy().into_owned()) {
        Some(s) => match s.strip_suffix("deg") {
            Some(deg) => GridSpec::degrees(deg.parse()?),
            None => GridSpec::metres(s.parse()?),
        },
        None => GridSpec::metres(100.0),
    };
    std::fs::create_dir_all(&out)?;
    let chart_path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/noaa/US4MD81M/US4MD81M.000");
    let chart = open(&chart_path)?;
    let vessel = VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0);
    let grid = build(&chart, &vessel, &spec)?;
    let route = plan(
        &grid,
        LonLat::new(-76.370, 38.990),
        LonLat::new(-76.349, 38.410),
        &PlanOptions {
            snap: Some(500.0),
            ..PlanOptions::default()
        },
    )?;
    // The route's report with its vector check (the true clearance), as `plan route` writes it.
    let report = RouteReport::checked(&route, &[&chart], &vessel)?;
    let meta = RouteMeta::new("Chesapeake Bay: Bay Bridge to southern edge")
        .with_created(UNIX_EPOCH + Duration::from_secs(1_750_000_000))
        .with_report(report);
    let found = dangers(&chart, &vessel);
    let rtz_options =
        rtz::RtzOptions::new(vessel.clearance).with_route_clearance(meta.clearance(&route));

    geojson::write_route_file(&out.join("route.geojson"), &route, &meta)?;
    gpx::write_gpx_file(&out.join("route.gpx"), &route, &meta)?;
    rtz::write_rtz_file(&out.join("route.rtz"), &route, &rtz_options)?;
    let scene = mcap::McapScene {
        grid: &grid,
        route: &route,
        chart: &chart,
        dangers: &found,
        meta: &meta,
    };
    mcap::write_mcap_file(&out.join("route.mcap"), &scene)?;
    let picture = png::PngScene {
        chart: &chart,
        grid: &grid,
        route: &route,
        meta: &meta,
        vessel: &vessel,
    };
    png::write_png_file(
        &out.join("route.png"),
        &picture,
        &png::PngOptions::default(),
    )?;

    let start = *route
        .waypoint_cells
        .first()
        .ok_or("the route has no waypoints")?;
    let manifest = json!({
        "waypoints": route.waypoints.iter().map(|p| [p.lon, p.lat]).collect::<Vec<_>>(),
        "distance_nm": route.metrics.distance_nm,
        "xtd_m": rtz_options.xtd_m,
        "turn_radius_m": rtz_options.turn_radius_m,
        "grid": {
            "width": grid.width(),
            "height": grid.height(),
            "blocked": grid.blocked_count(),
            // The start's cell (row 0 is the northern edge) and its weight: MCAP's rows run
            // from south to north.
            "start_cell": [start.row, start.col],
            "start_weight": grid.weight(grid.index(start).unwrap_or(0)),
        },
        "dangers": found.len(),
        "name": meta.name,
    });
    std::fs::write(
        out.join("manifest.json"),
        serde_json::to_vec_pretty(&manifest)?,
    )?;
    println!(
        "{} waypoints, {:.2} NM, grid {} × {}, {} dangers: written to {}",
        route.waypoints.len(),
        route.metrics.distance_nm,
        grid.width(),
        grid.height(),
        found.len(),
        out.display()
    );
    Ok(())
}
