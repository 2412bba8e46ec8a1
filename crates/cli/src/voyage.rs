//! `plan route` on a portfolio: without `--cell`, `--cell-deg` or `--bbox`, the charts given
//! are opened as a portfolio (indexed, cached), the route decodes only the cells it needs and
//! is planned at the resolution each chart calls for.

use std::io::Write;
use std::time::Instant;

use encroute::export::{geojson, gpx, rtz, RouteMeta};
use encroute::fault::Classify;
use encroute::output::AtomicFiles;
use encroute::planner::Route;
use encroute::portfolio::PortfolioOptions;
use encroute::report::RouteReport;
use encroute::voyage::{PortfolioRoute, Progress};
use encroute::{Encroute, Error, PortfolioEnvironment};
use serde_json::{json, Value};

use crate::common::{millis, Context};
use crate::failure::{Exit, Failure, OrExit};
use crate::route::{
    grid_failure, grid_json_of, planner_failure, print_check, refuse_unclean, route_name,
    route_text, with_check_json, with_zones_json, RouteArgs,
};
use crate::zone_args::zones_text;
use encroute::numbers::thousands;

/// Opens the portfolio of the charts given, saying how the index was made.
pub fn open(args: &RouteArgs, ctx: &Context) -> Result<PortfolioEnvironment, Failure> {
    let env = {
        let _spinner = ctx.spinner("indexing the charts");
        Encroute::portfolio(args.charts.charts.iter().cloned())
            .options(PortfolioOptions::default())
            .vessel(args.zones.apply(args.vessel.profile())?)
            .build()
            .map_err(failure)?
    };
    let stats = env.portfolio().stats();
    ctx.note(format!(
        "indexed {} in {} ({} from the cache)",
        cells(env.portfolio().cells().len()),
        millis(stats.elapsed),
        stats.cached
    ));
    Ok(env)
}

/// What to tell the user when a portfolio route fails.
pub fn failure(e: Error) -> Failure {
    match e {
        Error::Plan(p) => planner_failure(*p, None),
        Error::Grid(g) => grid_failure(g),
        Error::Portfolio(encroute::portfolio::Error::Chart(c)) | Error::Chart(c) => {
            Failure::msg(Exit::Chart, encroute::describe_chart_error(&c))
        }
        other => Failure::msg(other.fault().into(), other),
    }
}

/// Runs `plan route` on a portfolio.
pub fn run(args: &RouteArgs, ctx: &Context) -> Result<(), Failure> {
    let env = open(args, ctx)?;
    let options = args.options();
    let (from, to) = (args.endpoints.from, args.endpoints.to);
    let start = Instant::now();
    let route = {
        let spinner = ctx.spinner(format!("planning ({})", options.algorithm));
        let report = |p: Progress| {
            spinner.say(match p {
                Progress::Decoding { done, total } => {
                    format!("decoding chart cells, {done} of {total}")
                }
                Progress::Coarse => "searching the coarse level".to_string(),
                Progress::Window { index, cell_m } => format!(
                    "planning window {index} on {cell_m} m cells ({})",
                    options.algorithm
                ),
            })
        };
        env.plan_with(from, to, &options, &report)
            .map_err(failure)?
    };
    ctx.note(summary(&route, start.elapsed()));
    let check = {
        let _spinner = ctx.spinner("checking the route against the charts");
        env.check_planned(&route).map_err(failure)?
    };
    refuse_unclean(args, check.as_ref(), ctx)?;
    let report = RouteReport::of(&route.to_route()).with_check_if(check.as_ref());
    let meta = RouteMeta::new(args.name.clone().unwrap_or_else(|| route_name(from, to)))
        .with_report(report.clone());
    let flat = route.to_route();
    let written = write(args, &env, &route, &flat, &meta, ctx)?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        let mut doc = with_check_json(
            args,
            route_json(&env, &route, &report, &written),
            check.as_ref(),
        );
        with_zones_json(&mut doc, &env.vessel().zones, None);
        writeln!(out, "{doc}").or_exit(Exit::Output)?;
    } else if !ctx.quiet {
        // -q: nothing but errors (and what was asked for explicitly: --json, files).
        out.write_all(route_text(&flat, &report).as_bytes())
            .or_exit(Exit::Output)?;
        out.write_all(zones_text(&env.vessel().zones, None).as_bytes())
            .or_exit(Exit::Output)?;
        print_check(&mut out, args, check.as_ref())?;
    }
    out.flush().or_exit(Exit::Output)?;
    for p in &written {
        ctx.note(format!("wrote {}", p.display()));
    }
    Ok(())
}

/// "1 chart cell", "27 chart cells".
fn cells(n: usize) -> String {
    match n {
        1 => "1 chart cell".to_string(),
        n => format!("{} chart cells", thousands(n)),
    }
}

/// One line: cells used, the levels and windows.
fn summary(route: &PortfolioRoute, elapsed: std::time::Duration) -> String {
    let sizes: Vec<String> = route
        .legs
        .iter()
        .map(|l| format!("{} m", l.cell_m))
        .collect();
    let coarse = route
        .coarse
        .as_ref()
        .map(|c| {
            format!(
                "a {:.0} m coarse level of {} cells, ",
                c.cell_m,
                thousands(c.cells)
            )
        })
        .unwrap_or_default();
    format!(
        "planned in {} on {}: {coarse}{} at {}",
        millis(elapsed),
        cells(route.cells_used),
        if route.legs.len() == 1 {
            "1 window".to_string()
        } else {
            format!("{} windows", route.legs.len())
        },
        sizes.join(", ")
    )
}

/// Writes every file asked for, all or none: GeoJSON, GPX and RTZ from the route, PNG and
/// MCAP on an overview grid of the route's box.
fn write(
    args: &RouteArgs,
    env: &PortfolioEnvironment,
    route: &PortfolioRoute,
    flat: &Route,
    meta: &RouteMeta,
    ctx: &Context,
) -> Result<Vec<std::path::PathBuf>, Failure> {
    let mut files = AtomicFiles::new();
    if args.png.is_some() || args.mcap.is_some() {
        let overview = {
            let _spinner = ctx.spinner("building the overview grid");
            env.overview(route).map_err(failure)?
        };
        let outputs = crate::route::Outputs {
            geojson: None,
            gpx: None,
            rtz: None,
            mcap: args.mcap.as_deref(),
            png: args.png.as_deref(),
        };
        outputs.add_to(&mut files, &overview.0, &overview.1, meta, ctx)?;
    }
    if let Some(p) = args.out.as_deref() {
        files
            .write(p, |w| geojson::write_route(w, flat, meta))
            .or_exit(Exit::Output)?;
    }
    if let Some(p) = args.gpx.as_deref() {
        files
            .write(p, |w| gpx::write_gpx(w, flat, meta))
            .or_exit(Exit::Output)?;
    }
    if let Some(p) = args.rtz.as_deref() {
        let name = p
            .file_stem()
            .map_or_else(|| meta.name.clone(), |s| s.to_string_lossy().into_owned());
        let options = rtz::RtzOptions::new(env.vessel().clearance);
        files
            .write(p, |w| rtz::write_rtz(w, flat, &name, &options))
            .or_exit(Exit::Output)?;
    }
    files.commit().or_exit(Exit::Output)
}

/// The route as `--json` prints it: the keys of a single-grid route, with `grid` the first
/// window's and `portfolio` saying which cells and windows were used.
fn route_json(
    env: &PortfolioEnvironment,
    route: &PortfolioRoute,
    report: &RouteReport,
    files: &[std::path::PathBuf],
) -> Value {
    let mut doc = report.to_map();
    let windows: Vec<Value> = route
        .windows()
        .iter()
        .map(|w| {
            json!({
                "cell_m": w.cell_m,
                "width": w.width,
                "height": w.height,
                "charts": w.charts,
                "waypoints": w.waypoints,
                "bbox": w.bbox.to_array(),
            })
        })
        .collect();
    if let Some(first) = route.legs.first() {
        doc.insert("grid".into(), grid_json_of(&first.grid, env.vessel()));
    }
    doc.insert(
        "portfolio".into(),
        json!({
            "cells_indexed": env.portfolio().cells().len(),
            "cells_used": route.cells_used,
            "coarse": route.coarse.as_ref().map(|c| json!({ "cell_m": c.cell_m, "cells": c.cells })),
            "windows": windows,
            "time_ms": route.elapsed.as_secs_f64() * 1000.0,
        }),
    );
    doc.insert(
        "files".into(),
        files.iter().map(|p| p.display().to_string()).collect(),
    );
    Value::Object(doc)
}
