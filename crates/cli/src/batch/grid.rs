//! `plan batch` on one grid per vessel (`--cell`, `--cell-deg` or `--bbox` given): the charts
//! decoded once, each vessel's grid built once on them, its pairs planned a chunk at a time.

use encroute::batch::{plan_each, Planned};
use encroute::facade::{cell_size_text, Environment};
use encroute::fault::Classify;
use encroute::grid::{GridSpec, VesselProfile};
use encroute::s57::Chart;

use super::output::{Answer, Outcome, Output};
use super::{vessel_text, Run, CHUNK};
use crate::failure::Failure;
use crate::route::{grid_failure, plan_failure, route_json, with_zones_json};

/// Plans every row that can be planned on `chart`, vessel by vessel.
///
/// # Errors
/// An output failure (exit 6) when stdout or a GeoJSON file cannot be written.
pub fn plan_all(run: &Run<'_>, chart: Chart, out: &mut Output<'_>) -> Result<(), Failure> {
    let spec = run.args.grid.spec();
    let options = run.args.search.options();
    let mut chart = chart;
    let mut env = None;
    for (vessel, members) in run.profiles() {
        out.progress
            .doing(format!("building the grid for {}", vessel_text(&vessel)));
        let env = match grid_for(&mut env, &mut chart, vessel.clone(), spec) {
            Ok(env) => env,
            Err(e) => {
                let fault = e.fault();
                let f = match e {
                    encroute::Error::Grid(g) => grid_failure(g),
                    other => Failure::new(fault.into(), other),
                };
                out.refuse(&vessel, &members, fault, &f)?;
                continue;
            }
        };
        out.progress.note(grid_text(env, members.len()));
        let target = env.target();
        for chunk in members.chunks(CHUNK) {
            let results = plan_each(&target, &run.ends(chunk), &options, &out.progress.ticker());
            for (&i, result) in chunk.iter().zip(results) {
                out.answer(i, outcome(env, result))?;
            }
            out.flush()?;
        }
    }
    Ok(())
}

/// A route planned on `env` as a row's answer: its `plan route --json` document, or the
/// sentence `plan route` prints.
fn outcome(env: &Environment, result: Result<Planned, encroute::Error>) -> Outcome {
    match result {
        Ok(p) => {
            let mut doc = route_json(env, &p.report, &[]);
            with_zones_json(&mut doc, &env.vessel().zones, Some(env.grid()));
            Ok(Answer {
                doc,
                route: p.route,
                report: p.report,
            })
        }
        Err(e) => Err((e.fault(), plan_failure(env, e))),
    }
}

/// The environment of `vessel`: `env`'s chart with a new grid, or the first environment,
/// built on `chart` (which is given back when that grid cannot be built).
fn grid_for<'e>(
    env: &'e mut Option<Environment>,
    chart: &mut Chart,
    vessel: VesselProfile,
    spec: GridSpec,
) -> Result<&'e Environment, encroute::Error> {
    match env {
        Some(e) => {
            e.regrid(vessel, spec)?;
            Ok(e)
        }
        None => {
            let built =
                Environment::try_new(std::mem::take(chart), vessel, spec).map_err(|failed| {
                    let (given_back, e) = *failed;
                    *chart = given_back;
                    e
                })?;
            Ok(env.insert(built))
        }
    }
}

/// The status line of a grid built: its vessel, size and time, and its rows.
fn grid_text(env: &Environment, rows: usize) -> String {
    format!(
        "grid for {}: {} × {} cells of {} built in {}; {rows} pair{}",
        vessel_text(env.vessel()),
        env.grid().width(),
        env.grid().height(),
        cell_size_text(env.spec().cell),
        crate::common::millis(env.timings().grid),
        if rows == 1 { "" } else { "s" }
    )
}
