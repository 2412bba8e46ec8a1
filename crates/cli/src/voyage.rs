//! `plan route` on a portfolio: without `--cell`, `--cell-deg` or `--bbox`, the charts given
//! are opened as a portfolio (indexed, cached), the route decodes only the cells it needs and
//! is planned at the resolution each chart calls for. Several `--from` are planned one after
//! the other with the steps of [`crate::multi_route`].

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use encroute::check::RouteCheck;
use encroute::export::RouteMeta;
use encroute::fault::Classify;
use encroute::grid::VesselProfile;
use encroute::output::AtomicFiles;
use encroute::portfolio::PortfolioOptions;
use encroute::report::RouteReport;
use encroute::s57::LonLat;
use encroute::voyage::{PortfolioRoute, Progress};
use encroute::{Encroute, Error, PortfolioEnvironment};
use serde_json::Value;

use crate::common::{millis, ChartArgs, Context};
use crate::failure::{Exit, Failure, OrExit};
use crate::multi_route::{
    commit_by_route, finish, note_written, print, route_failure, start_failure, text_of, Planned,
    Printed,
};
use crate::outputs::Outputs;
use crate::route::{
    grid_failure, planner_failure, print_check, refuse_unclean, route_text, with_check_json,
    with_zones_json, RouteArgs,
};
use crate::zone_args::zones_text;
use encroute::numbers::thousands;

/// Opens the portfolio of the charts given, saying how the index was made.
pub fn open(args: &RouteArgs, ctx: &Context) -> Result<PortfolioEnvironment, Failure> {
    open_portfolio(&args.charts, args.zones.apply(args.vessel.profile())?, ctx)
}

/// Opens `charts` as a portfolio for `vessel`, saying how the index was made (`plan route` and
/// `plan batch` without a cell size).
pub fn open_portfolio(
    charts: &ChartArgs,
    vessel: VesselProfile,
    ctx: &Context,
) -> Result<PortfolioEnvironment, Failure> {
    let env = {
        let _spinner = ctx.spinner("indexing the charts");
        Encroute::portfolio(charts.charts.iter().cloned())
            .options(PortfolioOptions::default())
            .vessel(vessel)
            .build()
            .map_err(failure)?
    };
    charts.refuse_stale(
        env.portfolio().cells().iter().flat_map(|c| &c.problems),
        ctx,
    )?;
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
    let &[from] = args.endpoints.from.as_slice() else {
        return run_several(args, &env, ctx);
    };
    let to = args.endpoints.to;
    let route = plan(&env, args, from, ctx).map_err(failure)?;
    let check = check(&env, &route, ctx)?;
    refuse_unclean(args, check.as_ref(), ctx)?;
    let flat = route.to_route();
    let report = RouteReport::of(&flat).with_check_if(check.as_ref());
    let meta = RouteMeta::new(
        args.name
            .clone()
            .unwrap_or_else(|| encroute::export::route_name(from, to)),
    )
    .with_report(report.clone());
    let mut files = AtomicFiles::protecting(&args.inputs());
    add_to(&mut files, &Outputs::of(args), &env, &route, &meta, ctx)?;
    let written = files.commit().or_exit(Exit::Output)?;
    let mut out = crate::stdout::stdout();
    if args.json {
        let doc = route_doc(args, &env, &route, &report, check.as_ref(), &written);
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

/// `plan route` on a portfolio with several starts: each planned and checked on its own
/// before any file is written, the files of all as one group ([`crate::multi_route`]).
fn run_several(args: &RouteArgs, env: &PortfolioEnvironment, ctx: &Context) -> Result<(), Failure> {
    let n = args.endpoints.from.len();
    let mut planned = Vec::with_capacity(n);
    for (i, &from) in args.endpoints.from.iter().enumerate() {
        let route = plan(env, args, from, ctx).map_err(|e| start_failure((i, n), e, failure))?;
        let check = check(env, &route, ctx).map_err(|f| route_failure(i, n, f))?;
        let flat = route.to_route();
        planned.push((route, finish(args, (i, n), from, flat, check, ctx)?));
    }
    let written = write_several(args, env, &planned, ctx)?;
    let printed: Vec<Printed> = planned
        .iter()
        .zip(&written)
        .map(|((route, p), files)| Printed {
            from: p.from,
            json: route_doc(args, env, route, &p.report, p.check.as_ref(), files),
            text: text_of(args, p),
        })
        .collect();
    print(
        args,
        ctx,
        &printed,
        &zones_text(&env.vessel().zones, None),
        None,
    )?;
    note_written(ctx, &written);
    Ok(())
}

/// Writes the files of every route, numbered, as one group; the files of each route.
fn write_several(
    args: &RouteArgs,
    env: &PortfolioEnvironment,
    planned: &[(PortfolioRoute, Planned)],
    ctx: &Context,
) -> Result<Vec<Vec<PathBuf>>, Failure> {
    let outputs = Outputs::of(args);
    let mut files = AtomicFiles::protecting(&args.inputs());
    let mut ends = Vec::with_capacity(planned.len());
    for (i, (route, p)) in planned.iter().enumerate() {
        let numbered = outputs.numbered(i + 1);
        add_to(&mut files, &numbered, env, route, &p.meta, ctx)?;
        ends.push(files.len());
    }
    commit_by_route(files, &ends)
}

/// Plans the route from `from` to the goal, saying what it does, then how it went.
fn plan(
    env: &PortfolioEnvironment,
    args: &RouteArgs,
    from: LonLat,
    ctx: &Context,
) -> Result<PortfolioRoute, Error> {
    let options = args.search.options();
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
        env.plan_with(from, args.endpoints.to, &options, &report)?
    };
    ctx.note(summary(&route, start.elapsed()));
    Ok(route)
}

/// The route's check against the charts.
fn check(
    env: &PortfolioEnvironment,
    route: &PortfolioRoute,
    ctx: &Context,
) -> Result<Option<RouteCheck>, Failure> {
    let _spinner = ctx.spinner("checking the route against the charts");
    env.check_planned(route).map_err(failure)
}

/// The route as `--json` prints it, with its check (`--check`) and the zones given.
fn route_doc(
    args: &RouteArgs,
    env: &PortfolioEnvironment,
    route: &PortfolioRoute,
    report: &RouteReport,
    check: Option<&RouteCheck>,
    files: &[PathBuf],
) -> Value {
    let mut doc = with_check_json(args, route_json(env, route, report, files), check);
    with_zones_json(&mut doc, &env.vessel().zones, None);
    doc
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

/// Writes the files of `outputs` into `files`: PNG, MCAP and the ROS 2 bag on an overview grid
/// of the route's box, then GeoJSON, GPX and RTZ from the route.
fn add_to(
    files: &mut AtomicFiles,
    outputs: &Outputs,
    env: &PortfolioEnvironment,
    route: &PortfolioRoute,
    meta: &RouteMeta,
    ctx: &Context,
) -> Result<(), Failure> {
    if outputs.needs_grid() {
        let overview = {
            let _spinner = ctx.spinner("building the overview grid");
            env.overview(route).map_err(failure)?
        };
        outputs
            .drawn()
            .add_to(files, &overview.0, &overview.1, meta, ctx)?;
    }
    outputs.add_route_files(files, &route.to_route(), meta, env.vessel().clearance)
}

/// The route as `--json` prints it ([`PortfolioEnvironment::route_json`]) with the files
/// written.
fn route_json(
    env: &PortfolioEnvironment,
    route: &PortfolioRoute,
    report: &RouteReport,
    files: &[PathBuf],
) -> Value {
    let mut doc = env.route_json(route, report);
    doc.insert(
        "files".into(),
        files.iter().map(|p| p.display().to_string()).collect(),
    );
    Value::Object(doc)
}
