//! `Field`: the optimal cost to one goal from every cell of a grid, made once by
//! `Grid.field_to`, and the routes read off it from any start.

use std::sync::Arc;

use encroute::grid::{NavGrid, VesselProfile};
use encroute::planner::{self, nearest_free, Endpoint, PlanError, Position};
use encroute::s57;
use pyo3::prelude::*;

use crate::grid::lonlat;
use crate::route::Route;
use crate::{detached, Error};

/// The optimal cost to one goal from every cell that can reach it (one backward Dijkstra
/// sweep of the water, 5 bytes per cell kept), made by `Grid.field_to`. `route_from` reads
/// the optimal route from any start off it in time proportional to the route.
#[pyclass(module = "encroute", frozen)]
pub(crate) struct Field {
    field: planner::Field<Arc<NavGrid>>,
    /// The same grid as the field's, for the routes (their exports draw on it).
    grid: Arc<NavGrid>,
    chart: Option<Arc<s57::Chart>>,
    vessel: Option<VesselProfile>,
}

impl Field {
    pub(crate) fn new(
        field: planner::Field<Arc<NavGrid>>,
        grid: Arc<NavGrid>,
        chart: Option<Arc<s57::Chart>>,
        vessel: Option<VesselProfile>,
    ) -> Self {
        Self {
            field,
            grid,
            chart,
            vessel,
        }
    }
}

#[pymethods]
impl Field {
    /// The optimal route from `start` (`(lat, lon)`) to the field's goal, smoothed and
    /// priced as the field was asked (the same cost as `Grid.plan` with `"dijkstra"` and
    /// the same `weights`; among equally cheap paths it may take another). A blocked start
    /// is moved as `snap` allows; `metrics["nodes_traversed"]` counts the cells followed.
    /// Raises `EndpointError` for a start outside the grid or on a non-navigable cell, and
    /// `NoRouteError` for a start in another water than the goal.
    fn route_from(&self, py: Python<'_>, start: (f64, f64)) -> PyResult<Route> {
        let field = &self.field;
        let route = detached(py, move || Ok(field.route_from(lonlat(start))?))?;
        Ok(Route::new(
            route,
            Arc::clone(&self.grid),
            self.chart.clone(),
            self.vessel.clone(),
        ))
    }

    /// The optimal cost from `position` (`(lat, lon)`) to the goal, in the units of
    /// `Route.cost` (metres, weighted when the field is), rounded down to single precision
    /// (within 1e-7 relative below the route's cost). A blocked position is moved to
    /// navigable water as `snap` allows, as `route_from` moves it; `None` when the goal
    /// cannot be reached from the position (another water, or a non-navigable cell that is
    /// not moved). Raises `EndpointError` for a position outside the grid.
    fn cost_to_go(&self, py: Python<'_>, position: (f64, f64)) -> PyResult<Option<f64>> {
        let at = lonlat(position);
        let field = &self.field;
        let grid = field.grid();
        let index = grid
            .cell_of(at)
            .and_then(|c| grid.index(c))
            .ok_or_else(|| {
                Error::from(PlanError::OutsideGrid {
                    which: Endpoint::Start,
                    at,
                })
            })?;
        if !grid.is_blocked(index) {
            return Ok(field.cost_to_go(index));
        }
        let Some(limit) = field.options().snap else {
            return Ok(None);
        };
        // The nearest water may be far on a grid of much land: searched without the GIL.
        let cost = detached(py, move || {
            Ok(nearest_free(grid, at)
                .filter(|(_, n)| n.distance_m <= limit)
                .and_then(|(k, _)| field.cost_to_go(k)))
        })?;
        Ok(cost)
    }

    /// The goal: the `(lat, lon)` of the centre of its cell (of the navigable cell it was
    /// moved to, when `snap` moved it).
    #[getter]
    fn goal(&self) -> (f64, f64) {
        let p = self.grid.center_of(self.field.goal());
        (p.lat, p.lon)
    }

    /// Number of cells from which the goal can be reached (the goal's included).
    #[getter]
    fn reached(&self) -> usize {
        self.field.reached()
    }

    /// Bytes the field keeps: 5 per cell of the grid.
    #[getter]
    fn memory_bytes(&self) -> usize {
        self.field.memory_bytes()
    }

    /// How long the sweep took, seconds.
    #[getter]
    fn elapsed_s(&self) -> f64 {
        self.field.elapsed().as_secs_f64()
    }

    fn __repr__(&self) -> String {
        let options = self.field.options();
        format!(
            "<encroute.Field to {}: {} of {} cells reach it, {:.1} MB, weights {}, smoothing {}>",
            Position(self.grid.center_of(self.field.goal())),
            self.field.reached(),
            self.grid.len(),
            self.field.memory_bytes() as f64 / 1e6,
            if options.weights { "on" } else { "off" },
            if options.smooth { "on" } else { "off" },
        )
    }
}
