//! `plan` without arguments (or `plan demo`): the main channel of the chart bundled in the
//! repository, US4MD81M (Chesapeake Bay) with its updates, from off the Bay Bridge to the
//! southern edge, for a vessel of 2.5 m draft. Prints the paper's Table 1 at the paper's 0.005°
//! cells and at 50 m cells, and writes the improved A* route (50 m) in every format.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use encroute::export::RouteMeta;
use encroute::facade::{find_demo_chart, DEMO_CHART};
use encroute::grid::{CellSize, GridSpec, VesselProfile};
use encroute::inputs::Inputs;
use encroute::output::AtomicFiles;
use encroute::planner::{Algorithm, Position};
use encroute::s57::LonLat;
use encroute::{Comparison, Encroute, Environment, Error};
use serde_json::json;

use crate::common::{millis, Context};
use encroute::fault::Classify;

use crate::compare::{rows_json, table_title};
use crate::failure::{Exit, Failure, OrExit};
use crate::outputs::Outputs;
use crate::route::{grid_json, plan_failure};

/// Off the Chesapeake Bay Bridge.
pub const FROM: LonLat = LonLat::new(-76.370, 38.990);
/// The southern edge of US4MD81M.
pub const TO: LonLat = LonLat::new(-76.349, 38.410);
/// The demo's output directory by default.
pub const OUT_DIR: &str = "encroute-demo";

/// Options of `plan demo`.
#[derive(Debug, Args)]
#[command(after_help = "\
The vessel: draft 2.5 m, under-keel clearance 0.5 m (safety depth 3 m), no hazard clearance.
Files written: route.geojson, route.gpx, route.rtz, route.mcap, route.png (the improved A*
route on the 50 m grid) and table1.json (both tables).

Examples:
  plan demo --out-dir /tmp/demo --json
  plan")]
pub struct DemoArgs {
    /// Where to write the files.
    #[arg(long, value_name = "DIR", default_value = OUT_DIR)]
    out_dir: PathBuf,
    /// Print the tables and files as one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

impl DemoArgs {
    /// The demo with its defaults (what `plan` alone runs).
    pub fn defaults() -> Self {
        Self {
            out_dir: PathBuf::from(OUT_DIR),
            json: false,
        }
    }
}

/// The demo vessel: 2.5 m draft, 0.5 m under-keel clearance.
pub fn vessel() -> VesselProfile {
    VesselProfile::new(2.5).with_ukc(0.5)
}

/// The bundled chart, or a failure that says where it was looked for.
fn chart() -> Result<PathBuf, Failure> {
    find_demo_chart().ok_or_else(|| {
        Failure::msg(
            Exit::Chart,
            format!(
                "the demo chart {DEMO_CHART} was not found under the current directory, the \
                 executable's directory or {}; run plan from a clone of the repository, or plan \
                 on your own charts with plan route",
                repository().display()
            ),
        )
    })
}

/// The repository this binary was built from (two levels above this package), where
/// `find_demo_chart` looks last.
fn repository() -> &'static Path {
    let package = Path::new(env!("CARGO_MANIFEST_DIR"));
    package.ancestors().nth(2).unwrap_or(package)
}

/// Table 1 on `env` for the demo's endpoints.
fn table(env: &Environment) -> Result<Comparison, Failure> {
    env.compare(FROM, TO).map_err(|e| plan_failure(env, e))
}

/// Runs the demo.
pub fn run(args: &DemoArgs, ctx: &Context) -> Result<(), Failure> {
    let path = chart()?;
    ctx.note(format!(
        "encroute demo on {} (NOAA ENC with its updates; not for navigation)",
        path.display()
    ));
    let mut env = {
        let _spinner = ctx.spinner("decoding the chart and building the 0.005° grid");
        Encroute::builder()
            .chart(&path)
            .vessel(vessel())
            .cell(CellSize::Degrees(0.005))
            .build()
            .map_err(|e| match e {
                Error::Chart(chart) => {
                    Failure::msg(Exit::Chart, encroute::describe_chart_error(&chart))
                }
                _ => Failure::new(Exit::Grid, e),
            })?
    };
    let decoded = env.timings().decode;
    let title_deg = table_title(&env);
    let table_deg = table(&env)?;
    let rows_deg = rows_json(&env, &table_deg)?;
    let grid_deg = grid_json(&env);

    // The decoded chart is reused for the finer grid.
    {
        let _spinner = ctx.spinner("building the 50 m grid");
        env.regrid(vessel(), GridSpec::metres(50.0))
            .or_exit(Exit::Grid)?;
    }
    let title_m = table_title(&env);
    let table_m = {
        let _spinner = ctx.spinner("planning with every algorithm");
        table(&env)?
    };
    ctx.note(format!(
        "decoded in {}, 50 m grid built in {}",
        millis(decoded),
        millis(env.timings().grid)
    ));
    let route = table_m
        .get(Algorithm::ImprovedAStar, true)
        .ok_or_else(|| Failure::msg(Exit::Internal, "the comparison has no improved A* row"))?;

    std::fs::create_dir_all(&args.out_dir)
        .map_err(|e| {
            anyhow::Error::new(e).context(format!("cannot create {}", args.out_dir.display()))
        })
        .or_exit(Exit::Output)?;
    let file = |name: &str| args.out_dir.join(name);
    let (geojson, gpx, rtz, mcap, png, table_file) = (
        file("route.geojson"),
        file("route.gpx"),
        file("route.rtz"),
        file("route.mcap"),
        file("route.png"),
        file("table1.json"),
    );
    let report = env
        .report(route)
        .map_err(|e| Failure::msg(e.fault().into(), e))?;
    let clearance = report.clearance();
    let meta = RouteMeta::new("Chesapeake Bay: Bay Bridge to the southern edge of US4MD81M")
        .with_report(report);
    let tables = json!({
        "chart": path.display().to_string(),
        "from": { "lat": FROM.lat, "lon": FROM.lon },
        "to": { "lat": TO.lat, "lon": TO.lon },
        "tables": [
            { "grid": grid_deg, "rows": rows_deg },
            { "grid": grid_json(&env), "rows": rows_json(&env, &table_m)? },
        ],
    });
    let mut files = AtomicFiles::protecting(&Inputs::of([&path]));
    Outputs {
        geojson: Some(geojson),
        gpx: Some(gpx),
        rtz: Some(rtz),
        mcap: Some(mcap),
        png: Some(png),
        ros2: None,
    }
    .add_to(&mut files, &env, route, &meta, ctx)?;
    files
        .write(&table_file, |w| {
            serde_json::to_writer_pretty(&mut *w, &tables)?;
            w.write_all(b"\n")
        })
        .or_exit(Exit::Output)?;
    let written = files.commit().or_exit(Exit::Output)?;

    let mut out = crate::stdout::stdout();
    if args.json {
        let mut doc = tables;
        doc["files"] = written.iter().map(|p| p.display().to_string()).collect();
        writeln!(out, "{doc}").or_exit(Exit::Output)?;
    } else {
        let names: Vec<String> = written
            .iter()
            .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
            .collect();
        let text = format!(
            "Main channel of Chesapeake Bay, {} to {}, vessel of 2.5 m draft\n\n\
             Table 1 at the paper's resolution: {title_deg}\n\n{table_deg}\n\
             Table 1 at 50 m: {title_m}\n\n{table_m}\n\
             The improved A* route (50 m, smoothed): {:.2} NM, {} waypoints, {} turns, {} \
             potential hazards, {clearance}.\nWrote {} files to {}: {}\n",
            Position(FROM),
            Position(TO),
            route.metrics.distance_nm,
            route.metrics.route_nodes,
            route.metrics.turns,
            route.metrics.potential_hazards,
            written.len(),
            shown_dir(&args.out_dir).display(),
            names.join(", "),
        );
        out.write_all(text.as_bytes()).or_exit(Exit::Output)?;
    }
    out.flush().or_exit(Exit::Output)
}

/// The output directory as the user should look for it: absolute when it can be resolved.
fn shown_dir(dir: &Path) -> PathBuf {
    dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf())
}
