//! `plan batch` on a portfolio (no `--cell`, `--cell-deg` or `--bbox`, as `plan route` without
//! them): the charts indexed once, each pair planned through the portfolio's windows at the
//! resolution its charts call for, vessel by vessel (the decoded cells are kept).

use encroute::batch::{plan_each_portfolio, PortfolioPlanned};
use encroute::fault::Classify;
use encroute::PortfolioEnvironment;
use serde_json::Value;

use super::output::{Answer, Outcome, Output};
use super::{vessel_text, Run, CHUNK};
use crate::failure::Failure;
use crate::route::with_zones_json;
use crate::voyage::failure;

/// Plans every row that can be planned on the portfolio `env`, vessel by vessel.
///
/// # Errors
/// An output failure (exit 6) when stdout or a GeoJSON file cannot be written.
pub fn plan_all(
    run: &Run<'_>,
    mut env: PortfolioEnvironment,
    out: &mut Output<'_>,
) -> Result<(), Failure> {
    let options = run.args.search.options();
    for (vessel, members) in run.profiles() {
        out.progress.note(format!(
            "{} pair{} for {} through the portfolio's windows",
            members.len(),
            if members.len() == 1 { "" } else { "s" },
            vessel_text(&vessel)
        ));
        env.set_vessel(vessel);
        for chunk in members.chunks(CHUNK) {
            let results =
                plan_each_portfolio(&env, &run.ends(chunk), &options, &out.progress.ticker());
            for (&i, result) in chunk.iter().zip(results) {
                out.answer(i, outcome(&env, result))?;
            }
            out.flush()?;
        }
    }
    Ok(())
}

/// A portfolio route as a row's answer: its `plan route DIR --json` document, or the sentence
/// `plan route DIR` prints.
fn outcome(
    env: &PortfolioEnvironment,
    result: Result<PortfolioPlanned, encroute::Error>,
) -> Outcome {
    match result {
        Ok(p) => {
            let mut doc = Value::Object(env.route_json(&p.route, &p.report));
            with_zones_json(&mut doc, &env.vessel().zones, None);
            Ok(Answer {
                doc,
                route: p.route.to_route(),
                report: p.report,
            })
        }
        Err(e) => Err((e.fault(), failure(e))),
    }
}
