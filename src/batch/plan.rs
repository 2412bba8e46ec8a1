//! Planning many pairs on one grid over all cores.

use std::sync::Arc;

use encroute_grid::{GridSpec, NavGrid, VesselProfile};
use encroute_planner::{Landmarks, PlanError, PlanOptions, Route, SpacePool};
use encroute_s57::{Chart, LonLat};
use rayon::prelude::*;

use crate::report::RouteReport;
use crate::voyage::PortfolioRoute;
use crate::{Error, PortfolioEnvironment};

/// What the routes of a batch are planned on: a grid, and the charts and vessel that make
/// each route's report (the vector check's true clearance and the areas on the way).
#[derive(Clone)]
pub struct Target<'a> {
    /// The grid searched.
    pub grid: &'a NavGrid,
    /// The charts the routes are checked against (none: the grid's figures alone).
    pub charts: Vec<&'a Chart>,
    /// The vessel of the check (`None`: the grid's figures alone).
    pub vessel: Option<&'a VesselProfile>,
    /// Landmark fields for the fast search, if the grid has them.
    pub landmarks: Option<&'a Arc<Landmarks>>,
    /// The spec the grid was built with from `charts`: with it, a pair in separate waters is
    /// explained as `plan route` explains it, the opening checked on a grid built for it
    /// ([`crate::no_route`]); without it the explanation is not checked.
    pub spec: Option<&'a GridSpec>,
}

/// A route of a batch and its report, as `plan route` makes them.
#[derive(Debug, Clone)]
pub struct Planned {
    /// The route.
    pub route: Route,
    /// Its report: checked against the charts when the target has charts and a vessel.
    pub report: RouteReport,
}

/// Plans every pair of `pairs` (start, goal) on `target` with `options`, in parallel on the
/// current rayon pool (all cores, or the pool the caller installed), and returns one result
/// per pair in the order given; `done` is called once after each pair (for a progress bar).
/// Each thread keeps its search buffers from one route to the next. A pair in separate
/// waters fails with [`PlanError::Explained`] when the target has a vessel (the same
/// sentence as `plan route`'s), else [`PlanError::NoPath`].
pub fn plan_each(
    target: &Target<'_>,
    pairs: &[(LonLat, LonLat)],
    options: &PlanOptions,
    done: &(dyn Fn() + Sync),
) -> Vec<Result<Planned, Error>> {
    let spaces = SpacePool::new(rayon::current_num_threads());
    each(pairs, done, |from, to| {
        plan_one(target, &spaces, from, to, options)
    })
}

/// A route of a batch on a portfolio and its report, as `plan route DIR` makes them.
#[derive(Debug)]
pub struct PortfolioPlanned {
    /// The route, window by window.
    pub route: PortfolioRoute,
    /// Its report, checked against every cell near it.
    pub report: RouteReport,
}

/// As [`plan_each`] on a portfolio: each pair planned through the portfolio's windows at the
/// resolution its charts call for ([`PortfolioEnvironment::plan`], a pair in separate waters
/// explained as there) and checked ([`PortfolioEnvironment::report`]). Each route builds its
/// own windows: memory grows with the threads, up to the portfolio's memory limit per route.
pub fn plan_each_portfolio(
    env: &PortfolioEnvironment,
    pairs: &[(LonLat, LonLat)],
    options: &PlanOptions,
    done: &(dyn Fn() + Sync),
) -> Vec<Result<PortfolioPlanned, Error>> {
    each(pairs, done, |from, to| {
        let route = env.plan(from, to, options)?;
        let report = env.report(&route)?;
        Ok(PortfolioPlanned { route, report })
    })
}

/// `plan` of every pair, in parallel, in the pairs' order; `done` after each.
fn each<R: Send>(
    pairs: &[(LonLat, LonLat)],
    done: &(dyn Fn() + Sync),
    plan: impl Fn(LonLat, LonLat) -> Result<R, Error> + Sync,
) -> Vec<Result<R, Error>> {
    pairs
        .par_iter()
        .map(|&(from, to)| {
            let result = plan(from, to);
            done();
            result
        })
        .collect()
}

/// `e` explained as [`crate::Environment::explained`] does when it says the endpoints are in
/// separate waters and the target knows the vessel (checked when it knows the spec too).
fn explained(target: &Target<'_>, e: PlanError, options: &PlanOptions) -> PlanError {
    let Some(vessel) = target.vessel else {
        return e;
    };
    let rebuild = match (target.spec, target.charts.is_empty()) {
        (Some(spec), false) => Some(crate::no_route::Rebuild {
            charts: &target.charts,
            spec,
        }),
        _ => None,
    };
    crate::no_route::explained(e, target.grid, vessel, rebuild, options)
}

/// One route and its report, with buffers from `spaces`.
fn plan_one(
    target: &Target<'_>,
    spaces: &SpacePool,
    from: LonLat,
    to: LonLat,
    options: &PlanOptions,
) -> Result<Planned, Error> {
    let mut planner = spaces.planner(target.grid);
    if let Some(l) = target.landmarks {
        planner = planner.with_landmark_fields(Arc::clone(l));
    }
    let route = planner.plan(from, to, options);
    spaces.give_back(planner);
    let route = route.map_err(|e| explained(target, e, options))?;
    let report = match target.vessel {
        Some(vessel) if !target.charts.is_empty() => {
            RouteReport::checked(&route, &target.charts, vessel)?
        }
        _ => RouteReport::of(&route),
    };
    Ok(Planned { route, report })
}
