//! What the planner's benchmark and its timing examples share: the five benchmark pairs of
//! the planner issue on US4MD81M, and the planner's move set written against the public grid
//! API (for the `pathfinding` crate and for independent reference searches).
//!
//! Included by `benches/plan.rs` (`mod support;`) and by `examples/speed.rs` and
//! `examples/heuristic_bound.rs` (`#[path = "../benches/support/mod.rs"]`). Each uses a part.
#![allow(dead_code)]

use std::path::PathBuf;

use encroute_grid::{build, GridError, GridSpec, NavGrid, VesselProfile};
use encroute_planner::{nearest_free, LonLat};
use encroute_s57::Chart;
use pathfinding::num_traits::Zero;

/// The five benchmark pairs: (lat N, lon W) → (lat N, lon W).
pub const PAIRS: [((f64, f64), (f64, f64)); 5] = [
    ((38.990, 76.370), (38.410, 76.349)),
    ((38.960, 76.453), (38.629, 76.146)),
    ((38.760, 76.524), (38.526, 76.312)),
    ((38.859, 76.280), (38.436, 76.429)),
    ((38.701, 76.174), (38.985, 76.400)),
];

/// The repository's copy of US4MD81M (its updates beside it are applied by `open`).
pub fn us4md81m() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa/US4MD81M/US4MD81M.000"
    ))
}

/// The benchmark grid: square cells of `size` metres over the whole chart, for a vessel of
/// 2.5 m draft with 0.5 m under-keel clearance (safety depth 3 m).
///
/// # Errors
/// As [`encroute_grid::build`].
pub fn bay_grid(chart: &Chart, size: f64) -> Result<NavGrid, GridError> {
    build(
        chart,
        &VesselProfile::new(2.5)
            .with_ukc(0.5)
            .with_areas(encroute_grid::AreaPolicy::off()),
        &GridSpec::metres(size),
    )
}

/// Flat indices of the pairs' cells, an endpoint in a blocked cell moved to the nearest
/// navigable cell (as for every planner compared).
///
/// # Errors
/// A sentence naming the pair when it lies outside the grid or no water is reachable.
pub fn endpoints(grid: &NavGrid) -> Result<Vec<(usize, usize)>, String> {
    let index = |(lat, lon): (f64, f64)| -> Result<usize, String> {
        let p = LonLat::new(-lon, lat);
        let i = grid
            .cell_of(p)
            .and_then(|c| grid.index(c))
            .ok_or_else(|| format!("{lat} N {lon} W lies outside the grid"))?;
        if grid.is_blocked(i) {
            Ok(nearest_free(grid, p)
                .ok_or_else(|| format!("no navigable water near {lat} N {lon} W"))?
                .0)
        } else {
            Ok(i)
        }
    };
    PAIRS
        .iter()
        .map(|&(a, b)| Ok((index(a)?, index(b)?)))
        .collect()
}

/// The planner's moves from cell `i`: (neighbour, length in metres) for the 8 neighbours that
/// are free and reachable without cutting the corner of a blocked cell.
pub fn moves(grid: &NavGrid, i: usize) -> Vec<(usize, f64)> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (dx, dy) = grid.cell_size_m();
    let (r, c) = (i as i64 / w, i as i64 % w);
    let free = |r: i64, c: i64| {
        r >= 0 && c >= 0 && r < h && c < w && !grid.is_blocked((r * w + c) as usize)
    };
    let mut out = Vec::with_capacity(8);
    for (dr, dc) in [
        (-1, 0),
        (1, 0),
        (0, -1),
        (0, 1),
        (-1, -1),
        (-1, 1),
        (1, -1),
        (1, 1),
    ] {
        if !free(r + dr, c + dc) || (dr != 0 && dc != 0 && !(free(r + dr, c) && free(r, c + dc))) {
            continue;
        }
        let len = ((dr as f64 * dy).powi(2) + (dc as f64 * dx).powi(2)).sqrt();
        out.push((((r + dr) * w + c + dc) as usize, len));
    }
    out
}

/// A cost for `pathfinding`: an `f64` with a total order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost(pub f64);

impl Eq for Cost {}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl std::ops::Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost(self.0 + o.0)
    }
}

impl Zero for Cost {
    fn zero() -> Self {
        Cost(0.0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}

/// The planner's moves with their weighted costs (length × weight of the cell entered, paper
/// eq. 1), for `pathfinding`.
pub fn successors(grid: &NavGrid, i: usize) -> Vec<(usize, Cost)> {
    moves(grid, i)
        .into_iter()
        .map(|(j, len)| (j, Cost(len * f64::from(grid.weight(j)))))
        .collect()
}

/// Metric position of the centre of cell `i` (metres east and south of the north-west corner).
pub fn pos(grid: &NavGrid, i: usize) -> (f64, f64) {
    let (dx, dy) = grid.cell_size_m();
    let w = grid.width() as usize;
    (((i % w) as f64 + 0.5) * dx, ((i / w) as f64 + 0.5) * dy)
}
