//! `POST /api/plan` and `POST /api/compare`: a route, or Table 1, on the vessel's cached
//! grid; without a cell size the route follows the charts' own scales through the portfolio,
//! as `plan route` without `--cell` does.

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::State;
use axum::Json;
use encroute::advice::plan_error_sentence;
use encroute::export::RouteMeta;
use encroute::facade::Environment;
use encroute::fault::Classify;
use encroute::planner::{PlanOptions, Route, METRES_PER_NM};
use encroute::report::RouteReport;
use encroute::s57::LonLat;
use encroute::voyage::{PortfolioEnvironment, PortfolioRoute};
use encroute::Error;
use geographiclib_rs::{Geodesic, InverseGeodesic};
use serde_json::{json, Value};

use super::grid::grid_doc;
use crate::cache::Grid;
use crate::error::ApiError;
use crate::request::{json_body, Plan, PlanRequest};
use crate::state::Served;

/// A route planned and checked: what a response or a download is made of.
pub enum Planned {
    /// On one grid.
    Grid {
        /// The grid it was planned on.
        grid: Arc<Grid>,
        /// The route.
        route: Route,
        /// Its report with the vector check.
        report: RouteReport,
        /// Whether the grid was cached.
        cached: bool,
    },
    /// Through the portfolio, following the charts.
    Portfolio {
        /// The portfolio and vessel.
        env: Arc<PortfolioEnvironment>,
        /// The route.
        route: PortfolioRoute,
        /// Its report with the vector check.
        report: RouteReport,
    },
}

impl Planned {
    /// The route's report.
    pub fn report(&self) -> &RouteReport {
        match self {
            Planned::Grid { report, .. } | Planned::Portfolio { report, .. } => report,
        }
    }

    /// The route's name and report for the files (`plan route`'s default name: the
    /// endpoints).
    pub fn meta(&self, plan: &Plan) -> RouteMeta {
        let name = plan
            .name
            .clone()
            .unwrap_or_else(|| encroute::export::route_name(plan.from, plan.to));
        RouteMeta::new(name).with_report(self.report().clone())
    }

    /// The route as `plan route --json` prints it (no files), with `"legs_table"` and
    /// `"report_lines"`: the route report in `plan route`'s words, its clearance first
    /// ([`RouteReport::clearance_line`], [`RouteReport::findings_lines`]).
    pub fn doc(&self) -> Value {
        let (mut doc, waypoints) = match self {
            Planned::Grid {
                grid,
                route,
                report,
                cached,
            } => {
                let mut doc = report.to_map();
                doc.insert("grid".into(), grid_doc(&grid.env, *cached, 0.0));
                (doc, &route.waypoints)
            }
            Planned::Portfolio { env, route, report } => {
                (env.route_json(route, report), &route.waypoints)
            }
        };
        doc.insert("files".into(), json!([]));
        doc.insert("legs_table".into(), legs_table(waypoints));
        let report = self.report();
        let mut lines = vec![report.clearance_line()];
        lines.extend(report.findings_lines());
        doc.insert("report_lines".into(), json!(lines));
        Value::Object(doc)
    }
}

/// Plans and checks `plan` (on a blocking thread): on the server's grid for its vessel and
/// cell size, or through the portfolio when it gives no cell size.
///
/// # Errors
/// The grid's, the portfolio's or the planner's failure in the CLI's words.
pub fn planned(s: &Served, plan: &Plan) -> Result<Planned, ApiError> {
    if plan.grid.follows_charts() {
        return planned_on_portfolio(s, plan);
    }
    let (grid, cached) = s.grid(&plan.grid)?;
    let env = &grid.env;
    let mut planner = grid.spaces.planner(env.grid());
    let route = planner.plan(plan.from, plan.to, &plan.options);
    grid.spaces.give_back(planner);
    let route = route.map_err(|p| {
        let p = env.explained(p, &plan.options);
        ApiError::plan(&p, env.plan_error_sentence(&p))
    })?;
    let check = env.check_planned(&route).map_err(|e| ApiError::of(&e))?;
    let report = RouteReport::of(&route).with_check_if(check.as_ref());
    Ok(Planned::Grid {
        grid,
        route,
        report,
        cached,
    })
}

fn planned_on_portfolio(s: &Served, plan: &Plan) -> Result<Planned, ApiError> {
    let env = s.portfolio(&plan.grid)?;
    let route = env
        .plan(plan.from, plan.to, &plan.options)
        .map_err(|e| match &e {
            Error::Plan(p) => ApiError::plan(p, plan_error_sentence(p, None)),
            other => ApiError::of(other),
        })?;
    let report = env.report(&route).map_err(|e| ApiError::of(&e))?;
    Ok(Planned::Portfolio { env, route, report })
}

/// A planning failure on one grid in the words of `plan route` (explained, with `options`,
/// when the endpoints are in separate waters).
fn plan_error(env: &Environment, e: Error, options: &PlanOptions) -> ApiError {
    match e {
        Error::Plan(p) => {
            let p = env.explained(*p, options);
            ApiError::plan(&p, env.plan_error_sentence(&p))
        }
        other => ApiError::classified(other.fault(), encroute::fault::one_line(&other)),
    }
}

/// The route as `plan route --json` prints it (no files), with `"legs_table"` (each leg's
/// true course and geodesic length); on one grid `"grid"` says whether it was cached.
pub async fn plan(State(s): State<Arc<Served>>, body: Bytes) -> Result<Json<Value>, ApiError> {
    let plan = json_body::<PlanRequest>(&body)?.checked()?;
    let state = s.clone();
    let doc = s
        .jobs
        .run(move || planned(&state, &plan).map(|p| p.doc()))
        .await?;
    Ok(Json(doc))
}

/// Each leg: its number (from 1), true course at its start in degrees, and geodesic length
/// in nautical miles and metres on WGS-84.
pub fn legs_table(waypoints: &[LonLat]) -> Value {
    let g = Geodesic::wgs84();
    let legs: Vec<Value> = waypoints
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let (s12, azi1, _, _): (f64, f64, f64, f64) =
                g.inverse(w[0].lat, w[0].lon, w[1].lat, w[1].lon);
            json!({ "leg": i + 1, "course_deg": azi1.rem_euclid(360.0),
                    "distance_nm": s12 / METRES_PER_NM, "distance_m": s12 })
        })
        .collect();
    json!(legs)
}

/// The paper's Table 1 for the pair, as `plan compare --json` prints it (on the vessel's
/// grid; 50 m cells when none is given, as `plan compare`).
pub async fn compare(State(s): State<Arc<Served>>, body: Bytes) -> Result<Json<Value>, ApiError> {
    let plan = json_body::<PlanRequest>(&body)?.checked()?;
    let state = s.clone();
    let doc = s
        .jobs
        .run(move || {
            let (grid, _) = state.grid(&plan.grid)?;
            let env = &grid.env;
            let table = env
                .compare_with(plan.from, plan.to, plan.options.snap)
                .map_err(|e| plan_error(env, e, &plan.options))?;
            let rows = table.rows_json(env).map_err(|e| ApiError::of(&e))?;
            Ok(json!({
                "from": { "lat": plan.from.lat, "lon": plan.from.lon },
                "to": { "lat": plan.to.lat, "lon": plan.to.lon },
                "grid": encroute::grid_info::grid_json(env.grid(), env.vessel()),
                "rows": rows,
            }))
        })
        .await?;
    Ok(Json(doc))
}
