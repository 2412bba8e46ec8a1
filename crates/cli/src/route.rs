//! `plan route`: one route from `--from` to `--to` for a vessel, printed as text or JSON and
//! written as GeoJSON, GPX, RTZ, MCAP, PNG and a ROS 2 bag on request (all files or none). Several `--from`
//! are planned by [`crate::multi_route`], a grid that follows the charts by
//! [`crate::voyage`].

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use encroute::advice::plan_error_sentence;
use encroute::check::RouteCheck;
use encroute::check_report::{check_json, check_text, check_text_after_report};
use encroute::coords::{format_dm, position_arg};
use encroute::export::{waypoint_name, RouteMeta};
use encroute::facade::Environment;
use encroute::fault::Classify;
use encroute::grid::{GridError, NavGrid};
use encroute::planner::{PlanError, Route};
use encroute::report::RouteReport;
use encroute::s57::LonLat;
use encroute::Error;
use serde_json::{json, Value};

use crate::common::{millis, ChartArgs, Context, GridArgs, VesselArgs};
use crate::failure::{Exit, Failure, OrExit};
use crate::outputs::Outputs;
use crate::ros2_args::Ros2Args;
use crate::search_args::SearchArgs;
use crate::zone_args::{zones_json, zones_text, ZoneArgs};
use encroute::numbers::thousands;

/// Options of `plan route`.
#[derive(Debug, Args)]
#[command(after_help = "\
Safety weights (the paper's eq. 1) are on by default for improved-astar, theta-star and fast
and off for dijkstra and astar, as in the paper's Table 1; --weights overrides. Every file asked
for is written completely or not at all.

--json prints one object: distance_nm, route_nodes, nodes_traversed, potential_hazards, turns,
total_turn_deg, min_clearance_m (null without any danger), cost, time_ms, algorithm, weights,
smoothed, snaps, waypoints ([{name, lat, lon}]), grid and files.

Several starts to one goal: repeat --from. Every route is planned and checked before any file
is written; each file option writes one file per route, numbered before its extension
(--out bay.geojson: bay-1.geojson, bay-2.geojson, ...), all of them or none. On one grid,
dijkstra, astar, improved-astar and fast read every route off one cost-to-go field of the goal
(one sweep, then each route in time proportional to its length, at the algorithm's optimal
cost; nodes_traversed counts the cells followed, time_ms the reading); theta-star and a grid
that follows the charts plan each start on its own. The text has one block per route, headed
'route 1 of 3: from ... to ...', then 'field: N cells reached in T ms, 5 bytes per cell';
--json prints {\"field\": {\"reached\", \"time_ms\", \"bytes\"} or null, \"routes\": [one object per
route, as above]}. A start that cannot be used fails the command, naming it (start 2 of 3).

Examples:
  plan route tests/data/noaa/US4MD81M/US4MD81M.000 --from 38.990,-76.370 --to 38.410,-76.349 --draft 2.5 --ukc 0.5
  plan route tests/data/noaa/US4MD81M/US4MD81M.000 --from \"38°59.4'N 76°22.2'W\" --to \"38°24.6'N 76°20.9'W\" --draft 2.5 --out bay.geojson --gpx bay.gpx --png bay.png
  plan route tests/data/noaa/US5AK5SI/US5AK5SI.000 tests/data/noaa/US5AK5SJ/US5AK5SJ.000 --from 59.585,-151.420 --to 59.610,-151.255 --draft 2 --cell 25 --json
  plan route tests/data/noaa/US4MD81M/US4MD81M.000 --from 38.990,-76.370 --from 38.700,-76.420 --to 38.410,-76.349 --draft 2.5 --cell 50 --algorithm fast --out bay.geojson
  plan route tests/data/noaa/US4MD81M/US4MD81M.000 --from 38.990,-76.370 --to 38.410,-76.349 --draft 2.5 --ukc 0.5 --cell 50 --ros2-bag bay_bag --stamp 2026-12-20T21:00:00Z")]
pub struct RouteArgs {
    #[command(flatten)]
    pub charts: ChartArgs,
    #[command(flatten)]
    pub endpoints: StartsArgs,
    #[command(flatten)]
    pub vessel: VesselArgs,
    #[command(flatten)]
    pub zones: ZoneArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    #[command(flatten)]
    pub search: SearchArgs,
    /// Write the route as GeoJSON (RFC 7946: a LineString with the metrics, and the waypoints).
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write the route as GPX 1.1 (rte/rtept, short waypoint names for chartplotters).
    #[arg(long, value_name = "FILE")]
    pub gpx: Option<PathBuf>,
    /// Write the route as RTZ 1.0 (IEC 61174) for an ECDIS; legs' cross-track distance is the
    /// hazard clearance.
    #[arg(long, value_name = "FILE")]
    pub rtz: Option<PathBuf>,
    /// Write an MCAP file for Foxglove: cost grid, route, dangers and waypoints.
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Draw the chart, the blocked and risky cells, the grid path and the route to a PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    #[command(flatten)]
    pub ros2: Ros2Args,
    /// The route's name in the files (default: from the endpoints; with several --from,
    /// numbered: TEXT 1, TEXT 2, ...).
    #[arg(long, value_name = "TEXT")]
    pub name: Option<String>,
    /// Print the metrics and waypoints as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Print the route's vector check after it, leg by leg, as `plan check` does (in --json
    /// under "check"), and refuse the route, with exit code 7 and no file written, when the
    /// check finds a danger in a leg's corridor, a leg outside every chart's coverage or a
    /// leg against a traffic lane (`plan check --rules`).
    #[arg(long)]
    pub check: bool,
}

impl RouteArgs {
    /// The files the command reads (charts and zones), which no output may replace.
    pub fn inputs(&self) -> encroute::inputs::Inputs {
        let mut inputs = self.charts.inputs();
        self.zones.add_inputs(&mut inputs);
        inputs
    }
}

/// Where the route of `plan compare` begins and ends.
#[derive(Debug, Clone, Args)]
pub struct EndpointArgs {
    /// Start position, LAT,LON in decimal degrees (38.99,-76.37) or degrees and minutes
    /// (38°59.4'N 76°22.2'W).
    #[arg(long, value_name = "LAT,LON", value_parser = position_arg, allow_hyphen_values = true)]
    pub from: LonLat,
    /// Goal position, in the same forms as --from.
    #[arg(long, value_name = "LAT,LON", value_parser = position_arg, allow_hyphen_values = true)]
    pub to: LonLat,
}

/// Where the routes of `plan route` begin (one or more starts) and end.
#[derive(Debug, Clone, Args)]
pub struct StartsArgs {
    /// Start position, LAT,LON in decimal degrees (38.99,-76.37) or degrees and minutes
    /// (38°59.4'N 76°22.2'W). Repeat it for one route from each start to the goal.
    #[arg(
        long,
        value_name = "LAT,LON",
        value_parser = position_arg,
        allow_hyphen_values = true,
        required = true
    )]
    pub from: Vec<LonLat>,
    /// Goal position, in the same forms as --from.
    #[arg(long, value_name = "LAT,LON", value_parser = position_arg, allow_hyphen_values = true)]
    pub to: LonLat,
}

/// Decodes the charts given and builds the grid: the environment `route` and `compare` plan on.
pub fn environment(
    charts: &ChartArgs,
    vessel: &VesselArgs,
    zones: &ZoneArgs,
    grid: &GridArgs,
    ctx: &Context,
) -> Result<Environment, Failure> {
    let profile = zones.apply(vessel.profile())?;
    let opened = charts.open(ctx)?;
    charts.refuse_stale(&opened.chart.problems, ctx)?;
    let start = Instant::now();
    let env = {
        let _spinner = ctx.spinner("building the grid");
        Environment::new(opened.chart, profile, grid.spec()).map_err(|e| match e {
            Error::Grid(g) => grid_failure(g),
            other => Failure::new(Exit::Grid, other),
        })?
    };
    ctx.note(format!(
        "decoded in {}, grid {} × {} = {} cells built in {}",
        millis(opened.elapsed),
        env.grid().width(),
        env.grid().height(),
        thousands(env.grid().len()),
        millis(start.elapsed())
    ));
    Ok(env)
}

pub fn grid_failure(e: GridError) -> Failure {
    let exit = e.fault().into();
    Failure::new(exit, anyhow::Error::new(e).context("cannot build the grid"))
}

/// What to tell the user when no route can be planned: the planner's sentence and what to do
/// ([`Environment::plan_error_sentence`]).
pub fn plan_failure(env: &Environment, e: Error) -> Failure {
    match e {
        Error::Plan(p) if matches!(*p, PlanError::InvalidOption { .. }) => Failure::usage(*p),
        Error::Plan(p) => Failure::msg(Exit::Route, env.plan_error_sentence(&p)),
        other => Failure::new(Exit::Internal, other),
    }
}

/// The planner's sentence and what to do ([`encroute::advice::plan_error_sentence`]);
/// `charts_extent` is `Some` (the extent in words, or empty) when the grid covers the charts
/// given, so that "outside the grid" means outside the charts.
pub fn planner_failure(p: PlanError, charts_extent: Option<String>) -> Failure {
    if matches!(p, PlanError::InvalidOption { .. }) {
        return Failure::usage(p);
    }
    Failure::msg(
        Exit::Route,
        plan_error_sentence(&p, charts_extent.as_deref()),
    )
}

/// The grid in JSON: shape and cell size.
pub fn grid_json(env: &Environment) -> Value {
    encroute::grid_info::grid_json(env.grid(), env.vessel())
}

/// The route as `--json` prints it, with its check (`--check`) and the zones given.
pub fn route_doc(
    args: &RouteArgs,
    env: &Environment,
    report: &RouteReport,
    check: Option<&RouteCheck>,
    files: &[PathBuf],
) -> Value {
    let mut doc = with_check_json(args, route_json(env, report, files), check);
    with_zones_json(&mut doc, &env.vessel().zones, Some(env.grid()));
    doc
}

/// The route's report in JSON, with the grid and the files written.
pub fn route_json(env: &Environment, report: &RouteReport, files: &[PathBuf]) -> Value {
    let mut doc = report.to_map();
    doc.insert("grid".into(), grid_json(env));
    doc.insert(
        "files".into(),
        files.iter().map(|p| p.display().to_string()).collect(),
    );
    Value::Object(doc)
}

/// The route as text: a summary line with the route's clearance, the waypoints, then what the
/// check found on the way, each chart, zone of confidence and area once with the legs it
/// touches ([`RouteReport::findings_lines`], when `report` was checked against the charts).
pub fn route_text(route: &Route, report: &RouteReport) -> String {
    let m = &route.metrics;
    let mut s = format!(
        "route {:.2} NM, {} waypoints, {} turns, {} potential hazards, {}\n\
         {}, weights {}, {}; {} cells traversed in {}\n",
        m.distance_nm,
        m.route_nodes,
        m.turns,
        m.potential_hazards,
        report.clearance_line(),
        route.options.algorithm,
        if route.options.weights { "on" } else { "off" },
        if route.options.smooth {
            "smoothed"
        } else {
            "not smoothed"
        },
        thousands(m.nodes_traversed),
        millis(m.search_time),
    );
    for snap in &route.snaps {
        s.push_str(&format!(
            "{} moved {:.0} m {} to navigable water at {}\n",
            snap.which,
            snap.distance_m,
            snap.direction,
            format_dm(snap.to)
        ));
    }
    s.push_str(&turns_text(route));
    for (i, p) in route.waypoints.iter().enumerate() {
        let arc = match encroute::report::turn_radius_at(route, i) {
            Some(r) if i > 0 && i + 1 < route.waypoints.len() => format!("  turn radius {r:.0} m"),
            _ => String::new(),
        };
        s.push_str(&format!("{:<7} {}{arc}\n", waypoint_name(i), format_dm(*p)));
    }
    for line in report.findings_lines() {
        s.push_str(&line);
        s.push('\n');
    }
    s
}

/// What the text says of a route planned with a turn radius: the radius, the waypoints mended
/// for the arcs and each arc made smaller, with why; empty for a route planned without one.
pub fn turns_text(route: &Route) -> String {
    let Some(t) = &route.turns else {
        return String::new();
    };
    let mended = match t.mended {
        0 => String::new(),
        1 => "; 1 waypoint moved, merged or dropped to make room for the arcs".to_string(),
        n => format!("; {n} waypoints moved, merged or dropped to make room for the arcs"),
    };
    let mut s = format!(
        "turn radius {} m: a wheel-over arc at every waypoint, kept in free water{mended}\n",
        t.radius_m
    );
    for r in &t.reduced {
        s.push_str(&format!(
            "{} turns on {:.0} m, not {} m: {}\n",
            waypoint_name(r.waypoint),
            r.radius_m,
            t.radius_m,
            r.why
        ));
    }
    s
}

/// `--check` on a route that is not clean: prints the check (its JSON with `--json`, nothing
/// with `-q`) and fails with exit code 7 before any file is written.
pub fn refuse_unclean(
    args: &RouteArgs,
    check: Option<&RouteCheck>,
    ctx: &Context,
) -> Result<(), Failure> {
    let Some(c) = check.filter(|c| args.check && !c.obeys_rules()) else {
        return Ok(());
    };
    let mut out = crate::stdout::stdout();
    if args.json {
        writeln!(out, "{}", json!({ "check": check_json(c) })).or_exit(Exit::Output)?;
    } else if !ctx.quiet {
        out.write_all(check_text(c).as_bytes())
            .or_exit(Exit::Output)?;
    }
    out.flush().or_exit(Exit::Output)?;
    let dangers = c.dangers().count();
    let uncovered = c.uncovered().count();
    let against = c.against_lanes().count();
    let lanes = if against > 0 {
        format!(", {against} leg(s) against a traffic lane")
    } else {
        String::new()
    };
    Err(Failure::msg(
        Exit::NotClean,
        format!(
            "the route's check against the charts found {dangers} danger(s) in the legs' corridors and {uncovered} part(s) outside coverage{lanes}; no file was written"
        ),
    ))
}

/// `--check`: the route's JSON with its check under `"check"`.
pub fn with_check_json(args: &RouteArgs, mut doc: Value, check: Option<&RouteCheck>) -> Value {
    if let (true, Value::Object(map)) = (args.check, &mut doc) {
        map.insert("check".into(), check.map_or(Value::Null, check_json));
    }
    doc
}

/// `--check`: the route's check as printed after the route (a blank line, then as `plan
/// check` prints it, but for the zones and areas that the route's report gave); empty
/// without `--check`.
pub fn check_text_of(args: &RouteArgs, check: Option<&RouteCheck>) -> String {
    match (args.check, check) {
        (true, Some(c)) => format!("\n{}", check_text_after_report(c)),
        _ => String::new(),
    }
}

/// `--check`: the route's check after the route, as `plan check` prints it.
pub fn print_check(
    out: &mut impl Write,
    args: &RouteArgs,
    check: Option<&RouteCheck>,
) -> Result<(), Failure> {
    out.write_all(check_text_of(args, check).as_bytes())
        .or_exit(Exit::Output)
}

/// Runs `plan route`.
pub fn run(args: &RouteArgs, ctx: &Context) -> Result<(), Failure> {
    if args.grid.follows_charts() {
        return crate::voyage::run(args, ctx);
    }
    let &[from] = args.endpoints.from.as_slice() else {
        return crate::multi_route::run(args, ctx);
    };
    let to = args.endpoints.to;
    let options = args.search.options();
    let env = environment(&args.charts, &args.vessel, &args.zones, &args.grid, ctx)?;
    let route = {
        let _spinner = ctx.spinner(format!("searching ({})", options.algorithm));
        env.plan(from, to, &options)
            .map_err(|e| plan_failure(&env, e))?
    };
    let check = {
        let _spinner = ctx.spinner("checking the route against the charts");
        env.check_planned(&route)
            .map_err(|e| Failure::msg(e.fault().into(), e))?
    };
    refuse_unclean(args, check.as_ref(), ctx)?;
    let report = RouteReport::of(&route).with_check_if(check.as_ref());
    let meta = RouteMeta::new(
        args.name
            .clone()
            .unwrap_or_else(|| encroute::export::route_name(from, to)),
    )
    .with_report(report.clone());
    let written = Outputs::of(args).write(&args.inputs(), &env, &route, &meta, ctx)?;

    let mut out = crate::stdout::stdout();
    if args.json {
        let doc = route_doc(args, &env, &report, check.as_ref(), &written);
        writeln!(out, "{doc}").or_exit(Exit::Output)?;
    } else if !ctx.quiet {
        // -q: nothing but errors (and what was asked for explicitly: --json, files).
        out.write_all(route_text(&route, &report).as_bytes())
            .or_exit(Exit::Output)?;
        out.write_all(zones_text(&env.vessel().zones, Some(env.grid())).as_bytes())
            .or_exit(Exit::Output)?;
        print_check(&mut out, args, check.as_ref())?;
    }
    out.flush().or_exit(Exit::Output)?;
    for p in &written {
        ctx.note(format!("wrote {}", p.display()));
    }
    Ok(())
}

/// Adds `"zones"` ([`zones_json`]) to a JSON report when there is any zone.
pub fn with_zones_json(doc: &mut Value, zones: &encroute::grid::Zones, grid: Option<&NavGrid>) {
    if let (false, Value::Object(map)) = (zones.is_empty(), doc) {
        map.insert("zones".into(), zones_json(zones, grid));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_weights_follow_the_paper() {
        use clap::Parser;
        #[derive(Parser)]
        struct T {
            #[command(flatten)]
            r: RouteArgs,
        }
        let parse = |extra: &[&str]| {
            let mut argv = vec![
                "t",
                "a.000",
                "--from",
                "38.99,-76.37",
                "--to",
                "38.41,-76.349",
                "--draft",
                "2",
            ];
            argv.extend_from_slice(extra);
            T::try_parse_from(argv).map(|t| t.r.search.options())
        };
        let o = parse(&[]).unwrap();
        assert_eq!(o.algorithm, encroute::planner::Algorithm::ImprovedAStar);
        assert!(o.weights && o.smooth && o.snap.is_none());
        let o = parse(&["--algorithm", "dijkstra"]).unwrap();
        assert!(!o.weights);
        let o = parse(&["--algorithm", "astar", "--weights", "on", "--no-smooth"]).unwrap();
        assert!(o.weights && !o.smooth);
        let o = parse(&["--algorithm", "theta-star", "--snap", "200"]).unwrap();
        assert!(o.weights && o.snap == Some(200.0));
        let o = parse(&["--algorithm", "fast"]).unwrap();
        assert!(o.algorithm == encroute::planner::Algorithm::Fast && o.weights && o.smooth);
        assert!(parse(&["--algorithm", "bfs"]).is_err());
        // Names are matched exactly, as clap matches value names.
        assert!(parse(&["--algorithm", "Dijkstra"]).is_err());
        assert!(parse(&["--weights", "maybe"]).is_err());
        assert!(parse(&["--snap", "-3"]).is_err());
    }

    #[test]
    fn from_is_repeatable_and_required() {
        use clap::Parser;
        #[derive(Parser)]
        struct T {
            #[command(flatten)]
            r: RouteArgs,
        }
        let parse = |from: &[&str]| {
            let mut argv = vec!["t", "a.000", "--to", "38.41,-76.349", "--draft", "2"];
            for f in from {
                argv.extend(["--from", f]);
            }
            T::try_parse_from(argv).map(|t| t.r.endpoints.from)
        };
        let starts = parse(&["38.99,-76.37", "38°42'N 76°25.2'W"]).unwrap();
        assert_eq!(starts.len(), 2);
        assert!((starts[1].lat - 38.7).abs() < 1e-9 && (starts[1].lon + 76.42).abs() < 1e-9);
        assert_eq!(parse(&["38.99,-76.37"]).unwrap().len(), 1);
        assert!(parse(&[]).is_err());
        assert!(parse(&["38.99,-76.37", "north,west"]).is_err());
    }
}
