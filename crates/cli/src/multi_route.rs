//! `plan route` with several `--from`: one route from each start to the one goal.
//!
//! On one grid, the exact grid searches (dijkstra, astar, improved-astar, fast) read every
//! route off one cost-to-go field of the goal ([`Environment::field_to`]): one backward sweep,
//! then each route in time proportional to its length, at the algorithm's optimal cost.
//! Theta* plans each start on its own, as does a grid that follows the charts
//! ([`crate::voyage`], which shares the steps here). Every route is planned and checked
//! before any file is written, and the files of all routes form one group: all in place or
//! none.

use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

use encroute::check::RouteCheck;
use encroute::export::RouteMeta;
use encroute::facade::Environment;
use encroute::fault::Classify;
use encroute::numbers::thousands;
use encroute::output::AtomicFiles;
use encroute::planner::{Algorithm, Endpoint, Field, PlanError, PlanOptions, Position, Route};
use encroute::report::RouteReport;
use encroute::s57::LonLat;
use encroute::Error;
use serde_json::{json, Value};

use crate::common::{millis, Context};
use crate::failure::{Exit, Failure, OrExit};
use crate::outputs::Outputs;
use crate::route::{
    check_text_of, environment, plan_failure, refuse_unclean, route_doc, route_text, RouteArgs,
};
use crate::zone_args::zones_text;

/// One route of a run with several starts, planned and checked, ready to write and print.
pub struct Planned {
    /// Its start, as given.
    pub from: LonLat,
    /// The route.
    pub route: Route,
    /// Its check against the charts (`None` for a route of one waypoint).
    pub check: Option<RouteCheck>,
    /// Its report, with the check.
    pub report: RouteReport,
    /// Its name and report for the files.
    pub meta: RouteMeta,
}

/// What a run with several starts prints of one route.
pub struct Printed {
    /// Its start, as given.
    pub from: LonLat,
    /// The object `--json` prints for a single route.
    pub json: Value,
    /// The text printed for a single route, with its check (`--check`).
    pub text: String,
}

/// The size and time of the field the routes were read off.
#[derive(Debug, Clone, Copy)]
pub struct FieldStats {
    /// Cells that can reach the goal.
    pub reached: usize,
    /// Time of the sweep.
    pub elapsed: Duration,
    /// Bytes the field keeps.
    pub bytes: usize,
    /// Cells of the grid.
    pub cells: usize,
}

impl FieldStats {
    /// The statistics of `field`.
    fn of(field: &Field<&encroute::grid::NavGrid>) -> Self {
        Self {
            reached: field.reached(),
            elapsed: field.elapsed(),
            bytes: field.memory_bytes(),
            cells: field.grid().len(),
        }
    }

    /// `"field"` in `--json`.
    fn json(&self) -> Value {
        json!({
            "reached": self.reached,
            "time_ms": self.elapsed.as_secs_f64() * 1000.0,
            "bytes": self.bytes,
        })
    }

    /// `field: 1,234,567 cells reached in 512 ms, 5 bytes per cell`.
    fn text(&self) -> String {
        let per_cell = self.bytes as f64 / self.cells.max(1) as f64;
        format!(
            "field: {} cells reached in {}, {per_cell:.0} bytes per cell\n",
            thousands(self.reached),
            millis(self.elapsed)
        )
    }
}

/// Whether routes of `algorithm` can be read off a cost-to-go field: the exact grid
/// searches, whose optimal cost the field's routes have.
fn reads_a_field(algorithm: Algorithm) -> bool {
    match algorithm {
        Algorithm::Dijkstra | Algorithm::AStar | Algorithm::ImprovedAStar | Algorithm::Fast => true,
        Algorithm::ThetaStar => false,
    }
}

/// Runs `plan route` with several starts on one grid.
pub fn run(args: &RouteArgs, ctx: &Context) -> Result<(), Failure> {
    let options = args.search.options();
    let env = environment(&args.charts, &args.vessel, &args.zones, &args.grid, ctx)?;
    let (routes, field) = plan_all(&env, args, &options, ctx)?;
    let n = routes.len();
    let mut planned = Vec::with_capacity(n);
    for (i, (from, route)) in args.endpoints.from.iter().zip(routes).enumerate() {
        let check = {
            let _spinner = ctx.spinner(format!("checking route {} of {n}", i + 1));
            env.check_planned(&route)
                .map_err(|e| route_failure(i, n, Failure::msg(e.fault().into(), e)))?
        };
        planned.push(finish(args, (i, n), *from, route, check, ctx)?);
    }
    let written = write_all(&env, args, &planned, ctx)?;
    let printed: Vec<Printed> = planned
        .iter()
        .zip(&written)
        .map(|(p, files)| Printed {
            from: p.from,
            json: route_doc(args, &env, &p.report, p.check.as_ref(), files),
            text: text_of(args, p),
        })
        .collect();
    let zones = zones_text(&env.vessel().zones, Some(env.grid()));
    print(args, ctx, &printed, &zones, field.as_ref())?;
    note_written(ctx, &written);
    Ok(())
}

/// The route from every start: off one field for an exact grid search (with its size and
/// time), else one search per start.
fn plan_all(
    env: &Environment,
    args: &RouteArgs,
    options: &PlanOptions,
    ctx: &Context,
) -> Result<(Vec<Route>, Option<FieldStats>), Failure> {
    let (starts, to) = (&args.endpoints.from, args.endpoints.to);
    let n = starts.len();
    let describe = |e: Error| plan_failure(env, e);
    if !reads_a_field(options.algorithm) {
        let mut planner = env.planner();
        let _spinner = ctx.spinner(format!("searching ({}) from {n} starts", options.algorithm));
        let routes = starts.iter().enumerate().map(|(i, &from)| {
            planner
                .plan(from, to, options)
                .map_err(|e| start_failure((i, n), e.into(), describe))
        });
        return Ok((routes.collect::<Result<_, _>>()?, None));
    }
    let field = {
        let _spinner = ctx.spinner("sweeping the cost-to-go field of the goal");
        env.field_to(to, options).map_err(describe)?
    };
    let routes = starts.iter().enumerate().map(|(i, &from)| {
        field
            .route_from(from)
            .map_err(|e| start_failure((i, n), e.into(), describe))
    });
    Ok((
        routes.collect::<Result<_, _>>()?,
        Some(FieldStats::of(&field)),
    ))
}

/// Whether a planning error concerns the start (it lies outside the grid or the charts, on a
/// danger, or in other waters than the goal) rather than the goal or the options.
pub fn about_start(e: &Error) -> bool {
    match e {
        Error::Plan(p) => match p.as_ref() {
            PlanError::OutsideGrid { which, .. } | PlanError::Blocked { which, .. } => {
                *which == Endpoint::Start
            }
            PlanError::NoPath { .. } | PlanError::NoPathInZones { .. } => true,
            _ => false,
        },
        Error::OutsideCoverage { which, .. } => *which == Endpoint::Start,
        _ => false,
    }
}

/// The failure of start `i` (from 0) of `n` as `describe` words it, headed `start 2 of 3`
/// when it concerns the start.
pub fn start_failure(
    (i, n): (usize, usize),
    e: Error,
    describe: impl FnOnce(Error) -> Failure,
) -> Failure {
    let about = about_start(&e);
    let failure = describe(e);
    if about {
        failure.context(format!("start {} of {n}", i + 1))
    } else {
        failure
    }
}

/// A failure of route `i` (from 0) of `n`, headed `route 2 of 3`.
pub fn route_failure(i: usize, n: usize, failure: Failure) -> Failure {
    failure.context(format!("route {} of {n}", i + 1))
}

/// Route `i` (from 0) of `n` from `from`, checked: refused as `--check` says (naming it), with
/// its report and its name (`--name` numbered, else from its endpoints).
pub fn finish(
    args: &RouteArgs,
    (i, n): (usize, usize),
    from: LonLat,
    route: Route,
    check: Option<RouteCheck>,
    ctx: &Context,
) -> Result<Planned, Failure> {
    refuse_unclean(args, check.as_ref(), ctx).map_err(|f| route_failure(i, n, f))?;
    let report = RouteReport::of(&route).with_check_if(check.as_ref());
    let name = match &args.name {
        Some(name) => format!("{name} {}", i + 1),
        None => encroute::export::route_name(from, args.endpoints.to),
    };
    let meta = RouteMeta::new(name).with_report(report.clone());
    Ok(Planned {
        from,
        route,
        check,
        report,
        meta,
    })
}

/// Writes the files of every route, numbered, as one group; the files of each route.
fn write_all(
    env: &Environment,
    args: &RouteArgs,
    planned: &[Planned],
    ctx: &Context,
) -> Result<Vec<Vec<PathBuf>>, Failure> {
    let outputs = Outputs::of(args);
    let mut files = AtomicFiles::protecting(&args.inputs());
    let mut ends = Vec::with_capacity(planned.len());
    for (i, p) in planned.iter().enumerate() {
        outputs
            .numbered(i + 1)
            .add_to(&mut files, env, &p.route, &p.meta, ctx)?;
        ends.push(files.len());
    }
    commit_by_route(files, &ends)
}

/// Renames the group into place and splits the files by route, `ends` being the group's
/// length after each route's files were added.
pub fn commit_by_route(files: AtomicFiles, ends: &[usize]) -> Result<Vec<Vec<PathBuf>>, Failure> {
    let written = files.commit().or_exit(Exit::Output)?;
    let mut begin = 0;
    Ok(ends
        .iter()
        .map(|&end| {
            let part = written.get(begin..end).unwrap_or_default().to_vec();
            begin = end;
            part
        })
        .collect())
}

/// The text of one route as a single route prints it, with its check; the zones are printed
/// once for all routes.
pub fn text_of(args: &RouteArgs, p: &Planned) -> String {
    route_text(&p.route, &p.report) + &check_text_of(args, p.check.as_ref())
}

/// Prints the routes: with `--json` one object, `{"field": …, "routes": […]}`; else one block
/// per route headed `route 1 of 3: from … to …`, then the zones and the field (nothing with
/// `-q`).
pub fn print(
    args: &RouteArgs,
    ctx: &Context,
    routes: &[Printed],
    zones: &str,
    field: Option<&FieldStats>,
) -> Result<(), Failure> {
    let mut out = crate::stdout::stdout();
    if args.json {
        let routes: Vec<&Value> = routes.iter().map(|r| &r.json).collect();
        let doc = json!({ "field": field.map(FieldStats::json), "routes": routes });
        writeln!(out, "{doc}").or_exit(Exit::Output)?;
    } else if !ctx.quiet {
        let text = batch_text(args.endpoints.to, routes, zones, field);
        out.write_all(text.as_bytes()).or_exit(Exit::Output)?;
    }
    out.flush().or_exit(Exit::Output)
}

/// The text of a run with several starts (see [`print`]).
fn batch_text(to: LonLat, routes: &[Printed], zones: &str, field: Option<&FieldStats>) -> String {
    let n = routes.len();
    let blocks: Vec<String> = routes
        .iter()
        .enumerate()
        .map(|(i, r)| {
            format!(
                "route {} of {n}: from {} to {}\n{}",
                i + 1,
                Position(r.from),
                Position(to),
                r.text
            )
        })
        .collect();
    let mut s = blocks.join("\n");
    for tail in [
        zones.to_string(),
        field.map(FieldStats::text).unwrap_or_default(),
    ] {
        if !tail.is_empty() {
            s.push('\n');
            s.push_str(&tail);
        }
    }
    s
}

/// Says on stderr which files were written.
pub fn note_written(ctx: &Context, written: &[Vec<PathBuf>]) {
    for p in written.iter().flatten() {
        ctx.note(format!("wrote {}", p.display()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_grid_searches_read_a_field_and_theta_star_does_not() {
        for a in Algorithm::ALL {
            assert_eq!(reads_a_field(a), a != Algorithm::ThetaStar, "{a}");
        }
    }

    #[test]
    fn a_start_is_named_only_for_what_concerns_it() {
        let at = LonLat::new(-76.3, 38.93);
        let outside = |which| Error::from(PlanError::OutsideGrid { which, at });
        let describe = |e: Error| Failure::msg(Exit::Route, e);
        let f = start_failure((1, 3), outside(Endpoint::Start), describe);
        assert!(
            f.to_string()
                .starts_with("start 2 of 3: start 38.9300 N 76.3000 W lies outside"),
            "{f}"
        );
        let f = start_failure((1, 3), outside(Endpoint::Goal), describe);
        assert!(f.to_string().starts_with("goal 38.9300 N"), "{f}");
        let no_path = Error::from(PlanError::NoPath {
            start: at,
            goal: at,
        });
        assert!(about_start(&no_path));
    }

    #[test]
    fn the_text_has_a_block_per_route_then_the_zones_and_the_field() {
        let at = |lat| LonLat::new(-76.37, lat);
        let r = |lat, text: &str| Printed {
            from: at(lat),
            json: Value::Null,
            text: text.to_string(),
        };
        let field = FieldStats {
            reached: 1_234_567,
            elapsed: Duration::from_millis(512),
            bytes: 5 * 2_000_000,
            cells: 2_000_000,
        };
        let text = batch_text(
            at(38.41),
            &[r(38.99, "a\n"), r(38.7, "b\n")],
            "",
            Some(&field),
        );
        assert_eq!(
            text,
            "route 1 of 2: from 38.9900 N 76.3700 W to 38.4100 N 76.3700 W\na\n\n\
             route 2 of 2: from 38.7000 N 76.3700 W to 38.4100 N 76.3700 W\nb\n\n\
             field: 1,234,567 cells reached in 512 ms, 5 bytes per cell\n"
        );
        assert_eq!(field.json()["bytes"], 10_000_000);
    }

    #[test]
    fn committed_files_are_split_by_route() {
        let dir = tempfile::tempdir().unwrap();
        let mut files = AtomicFiles::new();
        let mut ends = Vec::new();
        for names in [&["a", "b"][..], &[], &["c"]] {
            for name in names {
                files.write(&dir.path().join(name), |_| Ok(())).unwrap();
            }
            ends.push(files.len());
        }
        let split = commit_by_route(files, &ends).unwrap();
        let counts: Vec<usize> = split.iter().map(Vec::len).collect();
        assert_eq!(counts, [2, 0, 1]);
        assert!(split[2][0].ends_with("c"));
    }
}
