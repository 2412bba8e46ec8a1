//! `plan compare`: the paper's Table 1 for one pair of endpoints — every algorithm, without
//! and with smoothing, on one grid.

use std::io::Write;

use clap::Args;
use encroute::facade::Environment;
use encroute::planner::Position;
use encroute::Comparison;
use serde_json::{json, Value};

use crate::common::{metres, ChartArgs, Context, GridArgs, VesselArgs};
use crate::failure::{Exit, Failure, OrExit};
use encroute::fault::Classify;

use crate::route::{environment, grid_json, plan_failure, EndpointArgs};
use crate::zone_args::ZoneArgs;

/// Options of `plan compare`.
#[derive(Debug, Args)]
#[command(after_help = "\
Rows: dijkstra, astar, improved-astar, theta-star and fast, each without and with smoothing;
safety weights as in the paper's Table 1 (on for improved-astar, theta-star and fast, off for
dijkstra and astar). Columns: sailing distance (geodesic, NM), route nodes (waypoints), nodes traversed
(cells expanded), potential hazards (blocked cells next to the route), turns, minimum
clearance to a blocked cell (m) and search time (ms).

Examples:
  plan compare tests/data/noaa/US4MD81M/US4MD81M.000 --from 38.990,-76.370 --to 38.410,-76.349 --draft 2.5 --ukc 0.5 --cell-deg 0.005
  plan compare tests/data/noaa/US4MD81M/US4MD81M.000 --from 38.990,-76.370 --to 38.410,-76.349 --draft 2.5 --json")]
pub struct CompareArgs {
    #[command(flatten)]
    charts: ChartArgs,
    #[command(flatten)]
    endpoints: EndpointArgs,
    #[command(flatten)]
    vessel: VesselArgs,
    #[command(flatten)]
    zones: ZoneArgs,
    #[command(flatten)]
    grid: GridArgs,
    /// Move an endpoint that lies on a danger to the nearest navigable water when it is at
    /// most this many metres away.
    #[arg(long, value_name = "METRES", value_parser = metres)]
    snap: Option<f64>,
    /// Print one JSON object with one row per route.
    #[arg(long)]
    json: bool,
}

/// The rows of a comparison in JSON: each row's report with its vector check
/// ([`Environment::report`]), without snaps, waypoints and areas.
pub fn rows_json(env: &Environment, table: &Comparison) -> Result<Value, Failure> {
    table
        .rows_json(env)
        .map_err(|e| Failure::msg(e.fault().into(), e))
}

/// The line above a table: grid and vessel.
pub fn table_title(env: &Environment) -> String {
    let g = env.grid();
    let (w, h) = g.cell_size_m();
    let cell = match *g.frame() {
        encroute::grid::Frame::Degrees { dlon, .. } => {
            format!("{dlon}° cells (about {w:.0} × {h:.0} m)")
        }
        encroute::grid::Frame::Metric { size, .. } => format!("{size} m cells"),
    };
    let v = env.vessel();
    format!(
        "grid {} × {}, {cell}; safety depth {} m (draft {} m + UKC {} m), hazard clearance {} m",
        g.width(),
        g.height(),
        v.safety_depth(),
        v.draft,
        v.ukc,
        v.clearance
    )
}

/// Runs `plan compare`.
pub fn run(args: &CompareArgs, ctx: &Context) -> Result<(), Failure> {
    let env = environment(&args.charts, &args.vessel, &args.zones, &args.grid, ctx)?;
    let (from, to) = (args.endpoints.from, args.endpoints.to);
    let table = {
        let _spinner = ctx.spinner("planning with every algorithm");
        env.compare_with(from, to, args.snap)
            .map_err(|e| plan_failure(&env, e))?
    };
    let mut out = crate::stdout::stdout();
    if args.json {
        let doc = json!({
            "from": { "lat": from.lat, "lon": from.lon },
            "to": { "lat": to.lat, "lon": to.lon },
            "grid": grid_json(&env),
            "rows": rows_json(&env, &table)?,
        });
        writeln!(out, "{doc}").or_exit(Exit::Output)?;
    } else {
        let text = format!(
            "{} to {}\n{}\n\n{table}",
            Position(from),
            Position(to),
            table_title(&env)
        );
        out.write_all(text.as_bytes()).or_exit(Exit::Output)?;
    }
    out.flush().or_exit(Exit::Output)
}
