//! The paper's Table 1: one pair of endpoints planned with every algorithm, for the command
//! line, the demo and Python alike.
//!
//! [`Comparison::plan`] plans the rows on a grid; [`Comparison::table1`] are the rows of the
//! paper's table (every algorithm without and then with smoothing, each with its default
//! safety weights); its `Display` is the aligned text table `plan compare` prints.

use std::fmt;

use encroute_grid::NavGrid;
use encroute_planner::{Algorithm, PlanOptions, Planner, Route};
use encroute_s57::LonLat;

use crate::report::RouteReport;
use crate::Error;

/// The paper's Table 1 for one pair of endpoints: one route per algorithm and smoothing.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The routes, in the order of the rows asked for ([`Comparison::table1`]: the order of
    /// [`Algorithm::ALL`], each without then with smoothing).
    pub rows: Vec<Route>,
}

impl Comparison {
    /// The rows of the paper's Table 1: every algorithm of [`Algorithm::ALL`] (the paper's,
    /// then Theta* and the fast search), without and then with smoothing, each with its
    /// default safety weights (on for the improved A*, Theta* and the fast search, off for
    /// Dijkstra and A*), endpoints moved at most `snap` metres
    /// ([`PlanOptions::snap`]).
    pub fn table1(snap: Option<f64>) -> Vec<PlanOptions> {
        Algorithm::ALL
            .iter()
            .flat_map(|&algorithm| {
                [false, true].map(|smooth| PlanOptions {
                    algorithm,
                    weights: algorithm.default_weights(),
                    smooth,
                    snap,
                })
            })
            .collect()
    }

    /// Plans from `from` to `to` on `grid` once per row of `rows`, in order, reusing one
    /// planner's buffers.
    ///
    /// # Errors
    /// [`Error::Plan`]: the first route that fails stops the comparison: every row sees the same endpoints,
    /// so a refused endpoint or an unreachable goal is the same for all.
    pub fn plan(
        grid: &NavGrid,
        from: LonLat,
        to: LonLat,
        rows: &[PlanOptions],
    ) -> Result<Self, Error> {
        let mut planner = Planner::new(grid);
        let rows = rows
            .iter()
            .map(|options| Ok(planner.plan(from, to, options)?))
            .collect::<Result<_, Error>>()?;
        Ok(Self { rows })
    }

    /// The rows in JSON as `plan compare --json` prints them: each row's report with its
    /// vector check ([`Environment::report`](crate::Environment::report)), without snaps,
    /// waypoints and areas.
    ///
    /// # Errors
    /// As [`Environment::report`](crate::Environment::report).
    pub fn rows_json(&self, env: &crate::Environment) -> Result<serde_json::Value, Error> {
        self.rows
            .iter()
            .map(|r| Ok(serde_json::Value::Object(env.report(r)?.metrics_map())))
            .collect()
    }

    /// The route of `algorithm` with or without smoothing.
    pub fn get(&self, algorithm: Algorithm, smooth: bool) -> Option<&Route> {
        self.rows
            .iter()
            .find(|r| r.options.algorithm == algorithm && r.options.smooth == smooth)
    }

    /// One report per row, in order.
    pub fn reports(&self) -> Vec<RouteReport> {
        self.rows.iter().map(RouteReport::of).collect()
    }
}

/// The column headings of [`Comparison`]'s table.
const HEADINGS: [&str; 10] = [
    "algorithm",
    "weights",
    "smoothed",
    "distance NM",
    "route nodes",
    "nodes traversed",
    "potential hazards",
    "turns",
    "grid clearance m",
    "time ms",
];

impl fmt::Display for Comparison {
    /// An aligned text table: one row per route, the paper's columns (sailing distance, route
    /// nodes, nodes traversed, potential hazards, turns) and the minimum clearance and search
    /// time.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let on_off = |b: bool| if b { "on" } else { "off" }.to_string();
        let rows: Vec<[String; 10]> = self
            .rows
            .iter()
            .map(|r| {
                let m = &r.metrics;
                [
                    r.options.algorithm.name().to_string(),
                    on_off(r.options.weights),
                    on_off(r.options.smooth),
                    format!("{:.3}", m.distance_nm),
                    m.route_nodes.to_string(),
                    m.nodes_traversed.to_string(),
                    m.potential_hazards.to_string(),
                    m.turns.to_string(),
                    if m.min_clearance_m.is_finite() {
                        format!("{:.0}", m.min_clearance_m)
                    } else {
                        "-".to_string()
                    },
                    format!("{:.1}", m.search_time.as_secs_f64() * 1000.0),
                ]
            })
            .collect();
        let mut widths = HEADINGS.map(str::len);
        for row in &rows {
            for (w, cell) in widths.iter_mut().zip(row) {
                *w = (*w).max(cell.chars().count());
            }
        }
        let line = |f: &mut fmt::Formatter<'_>, cells: &[&str]| -> fmt::Result {
            for (i, (cell, w)) in cells.iter().zip(widths).enumerate() {
                // Text columns left-aligned, numbers right-aligned.
                match i {
                    0 => write!(f, "{cell:<w$}")?,
                    1 | 2 => write!(f, "  {cell:<w$}")?,
                    _ => write!(f, "  {cell:>w$}")?,
                }
            }
            writeln!(f)
        };
        line(f, &HEADINGS)?;
        for row in &rows {
            let cells: Vec<&str> = row.iter().map(String::as_str).collect();
            line(f, &cells)?;
        }
        Ok(())
    }
}
