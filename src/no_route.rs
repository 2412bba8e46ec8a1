//! Why no route exists, checked: when the endpoints are in separate waters, the planner's
//! explanation ([`encroute_planner::explain`]: the way nearest to open, where and by what it
//! is blocked, what would open it), with its vessel values given back to the planner on a
//! grid built for them. Every front end (`plan route`, `plan serve`, Python) words a route
//! that cannot be planned this way.
//!
//! A grid cell records only the cause highest in the danger table, so the first opening can
//! fall short (a sounding shallower than the depth area it lies in, a zone of confidence
//! worse than the first one found, a second danger within the clearance): when the grid built
//! for it still has no route, that grid is explained in turn and both openings are joined, up
//! to [`ROUNDS`] grids. The explanation then says whether, and how long, a route planned.
//!
//! ```
//! use encroute::grid::{CellSize, VesselProfile};
//! use encroute::planner::{PlanError, PlanOptions};
//! use encroute::s57::LonLat;
//! use encroute::Encroute;
//!
//! let bay = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/noaa/US4MD81M/US4MD81M.000");
//! // Too deep for the bar of a creek off the Choptank: 1.5 m of draft, 0.5 m under the keel,
//! // where the way in has 1.8 m.
//! let env = Encroute::builder()
//!     .chart(bay)
//!     .vessel(VesselProfile::new(1.5).with_ukc(0.5))
//!     .cell(CellSize::Metres(100.0))
//!     .build()?;
//! let e = env
//!     .plan(LonLat::new(-76.370, 38.990), LonLat::new(-76.2305, 38.5348), &PlanOptions::default())
//!     .unwrap_err();
//! let Some(PlanError::Explained(why)) = e.as_plan() else { panic!("{e}") };
//! let draft = why.opening.draft.expect("a smaller draft opens it");
//! assert!((draft - 1.3).abs() < 1e-9, "{e}");
//! assert!(matches!(why.checked, Some(encroute::planner::Checked::Planned { .. })), "{e}");
//! println!("{e}");
//! # Ok::<(), encroute::Error>(())
//! ```

use encroute_grid::{BlockCause, GridSpec, NavGrid, VesselProfile};
use encroute_planner::{
    explain, explain_without, Checked, Explanation, Opening, PlanError, PlanOptions, Planner,
};
use encroute_s57::{Chart, LonLat};
use serde_json::{json, Value};

/// The most grids built to check an opening (the first, and those of openings joined after
/// it).
pub const ROUNDS: usize = 4;

/// What a grid is rebuilt from to check an opening: its charts and spec.
#[derive(Debug, Clone, Copy)]
pub struct Rebuild<'a> {
    /// The charts the grid was built on.
    pub charts: &'a [&'a Chart],
    /// The spec it was built with (the same region and cell size are used again).
    pub spec: &'a GridSpec,
}

/// `e` explained when it says the endpoints are in separate waters
/// ([`PlanError::NoPath`], [`PlanError::NoPathInZones`]): [`PlanError::Explained`] with the
/// way nearest to open on `grid` (built for `vessel`) and, with `rebuild`, the opening given
/// back to the planner with `options` on grids built for it. Any other error is returned as
/// it is.
pub fn explained(
    e: PlanError,
    grid: &NavGrid,
    vessel: &VesselProfile,
    rebuild: Option<Rebuild<'_>>,
    options: &PlanOptions,
) -> PlanError {
    let (start, goal) = match &e {
        PlanError::NoPath { start, goal } | PlanError::NoPathInZones { start, goal, .. } => {
            (*start, *goal)
        }
        _ => return e,
    };
    let Some(mut why) = explain(grid, vessel, start, goal) else {
        return e;
    };
    if let Some(r) = rebuild {
        check(&mut why, grid, vessel, r, options);
    }
    PlanError::Explained(Box::new(why))
}

/// Gives the opening back to the planner on grids built for it, joining what each grid that
/// still has no route says, until a route plans or [`ROUNDS`] grids were built; then leaves
/// out each kind of change the route does not need (one grid each, for an opening of two
/// kinds or more).
fn check(
    why: &mut Explanation,
    grid: &NavGrid,
    vessel: &VesselProfile,
    rebuild: Rebuild<'_>,
    options: &PlanOptions,
) {
    if why.opening.is_empty() {
        return;
    }
    let plans = |o: &Opening| -> Result<f64, Option<Box<(NavGrid, VesselProfile)>>> {
        let v = o.apply(vessel);
        let Ok(g) = encroute_grid::build_charts(rebuild.charts, &v, rebuild.spec) else {
            return Err(None);
        };
        match Planner::new(&g).plan(why.start, why.goal, options) {
            Ok(route) => Ok(route.metrics.distance_nm),
            Err(PlanError::NoPath { .. } | PlanError::NoPathInZones { .. }) => {
                Err(Some(Box::new((g, v))))
            }
            Err(_) => Err(None),
        }
    };
    let mut opening = why.opening.clone();
    let mut planned = None;
    for _ in 0..ROUNDS {
        let (g, v) = match plans(&opening) {
            Ok(nm) => {
                planned = Some(nm);
                break;
            }
            Err(Some(failed)) => *failed,
            Err(None) => break,
        };
        let Some(more) = explain(&g, &v, why.start, why.goal) else {
            break;
        };
        let mut joined = opening.clone();
        joined.merge(&more.opening);
        if joined == opening {
            break;
        }
        for s in more.stretches {
            if !why.stretches.iter().any(|t| t.cause == s.cause) {
                why.stretches.push(s);
            }
        }
        opening = joined;
    }
    let Some(mut distance_nm) = planned else {
        why.opening = opening;
        why.checked = Some(Checked::NotPlanned);
        return;
    };
    let kinds = opening.kinds();
    let mut dropped = Vec::new();
    if kinds.len() > 1 {
        for k in kinds {
            let smaller = opening.without(&k);
            if let Ok(nm) = plans(&smaller) {
                (opening, distance_nm) = (smaller, nm);
                dropped.push(k);
            }
        }
    }
    if !dropped.is_empty() {
        // The way and its places by the changes kept, on the vessel's own grid.
        let kept = explain_without(grid, vessel, (why.start, why.goal), &dropped);
        match kept {
            Some(e) if !e.stretches.is_empty() => (why.way, why.stretches) = (e.way, e.stretches),
            _ => why
                .stretches
                .retain(|s| !dropped.iter().any(|k| k.same_kind(&s.fix))),
        }
    }
    why.opening = opening;
    why.checked = Some(Checked::Planned { distance_nm });
}

fn position(p: LonLat) -> Value {
    json!({ "lat": p.lat, "lon": p.lon })
}

/// The feature behind a cause (followed through a clearance band), as
/// `{"class", "rcid", "cell"}`; `None` for a cause that is no feature (a zone, the charts'
/// edge).
pub fn feature_of(cause: &BlockCause) -> Option<(String, u32, String)> {
    match cause.origin() {
        BlockCause::Danger {
            class,
            rcid,
            cell_name,
            ..
        } => Some((class.to_string(), *rcid, cell_name.clone())),
        _ => None,
    }
}

/// The vessel values of an opening in JSON: `draft`, `clearance`, `air_draft` (metres or
/// null), `no_air_draft`, `allow` (selectors as `--allow` takes them), `leave_out` (keep-out
/// zone names), `leave_keep_in`, `unknown_depths`, and `changes` (each in words).
pub fn opening_json(o: &Opening) -> Value {
    json!({
        "draft": o.draft,
        "clearance": o.clearance,
        "air_draft": o.air_draft,
        "no_air_draft": o.no_air_draft,
        "allow": o.allow.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "leave_out": o.leave_out,
        "leave_keep_in": o.leave_keep_in,
        "unknown_depths": o.unknown_depths,
        "changes": o.phrases(),
    })
}

/// An explanation in JSON, as `plan serve` returns it under `"no_route"` and the map draws it:
/// `way` (`[{lat, lon}]`, where it turns), `blocked` (one object per stretch: `lat`, `lon` of
/// its deciding cell, `from`, `to`, `cells`, `cause` in words, `feature` `{class, rcid, cell}`
/// or null, `opens` in words), `opening` ([`opening_json`]), `planned` (whether a route
/// planned with the opening) and `distance_nm` (that route's length, or null).
pub fn explanation_json(why: &Explanation) -> Value {
    let blocked: Vec<Value> = why
        .stretches
        .iter()
        .map(|s| {
            let feature = feature_of(&s.cause)
                .map(|(class, rcid, cell)| json!({ "class": class, "rcid": rcid, "cell": cell }));
            json!({
                "lat": s.at.lat,
                "lon": s.at.lon,
                "from": position(s.from),
                "to": position(s.to),
                "cells": s.cells,
                "cause": s.cause.to_string(),
                "feature": feature,
                "opens": Opening::of(&s.fix, why.ukc).phrases().join(", "),
            })
        })
        .collect();
    let (planned, distance) = match why.checked {
        Some(Checked::Planned { distance_nm }) => (Some(true), Some(distance_nm)),
        Some(Checked::NotPlanned) => (Some(false), None),
        None => (None, None),
    };
    json!({
        "way": why.way.iter().map(|&p| position(p)).collect::<Vec<_>>(),
        "blocked": blocked,
        "opening": opening_json(&why.opening),
        "planned": planned,
        "distance_nm": distance,
    })
}
