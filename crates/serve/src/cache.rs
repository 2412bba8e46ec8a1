//! The grids the server has built, one per vessel profile and cell size, the most recently
//! used kept: moving the goal replans on the cached grid without rebuilding it. A grid asked
//! for by several requests at once is built once; the others wait for it.

use std::sync::{Arc, Mutex, OnceLock};

use encroute::facade::Environment;
use encroute::planner::SpacePool;
use encroute::s57::Chart;
use serde_json::{json, Value};

use crate::error::ApiError;
use crate::request::{GridKey, GridRequest};

/// A grid and the search buffers of the routes planned on it.
#[derive(Debug)]
pub struct Grid {
    /// The charts and the vessel's grid.
    pub env: Environment,
    /// Search buffers, one per worker at most: a route does not allocate its own.
    pub spaces: SpacePool,
}

/// A grid, or why it could not be built (kept, so that a refused grid is refused at once).
type Built = Result<Arc<Grid>, ApiError>;

#[derive(Debug)]
struct Entry {
    key: GridKey,
    request: GridRequest,
    built: Arc<OnceLock<Built>>,
    used: u64,
}

/// The cache.
#[derive(Debug)]
pub struct GridCache {
    capacity: usize,
    memory_limit: u64,
    workers: usize,
    entries: Mutex<(u64, Vec<Entry>)>,
}

impl GridCache {
    /// A cache of at most `capacity` grids, each built within `memory_limit` bytes, each
    /// planned on by at most `workers` threads at once.
    pub fn new(capacity: usize, memory_limit: u64, workers: usize) -> Self {
        Self {
            capacity: capacity.max(1),
            memory_limit,
            workers,
            entries: Mutex::new((0, Vec::new())),
        }
    }

    /// The grid of `request` on `chart`, built now if it is not cached (call it on a
    /// blocking thread); `true` when it was cached.
    ///
    /// # Errors
    /// Why the grid cannot be built, in the CLI's words (a grid too large for the memory
    /// limit says how much it would need).
    pub fn get(&self, chart: &Chart, request: &GridRequest) -> Result<(Arc<Grid>, bool), ApiError> {
        let slot = self.slot(request);
        let cached = slot.get().is_some();
        let built = slot.get_or_init(|| {
            Environment::new(
                chart.clone(),
                request.vessel(),
                request.spec(self.memory_limit),
            )
            .map(|env| {
                Arc::new(Grid {
                    env,
                    spaces: SpacePool::new(self.workers),
                })
            })
            .map_err(|e| {
                let mut e = ApiError::of(&e);
                e.message = format!("cannot build the grid: {}", e.message);
                e
            })
        });
        built.clone().map(|env| (env, cached))
    }

    /// The slot of `request`, made (and the least recently used grid dropped) if new.
    fn slot(&self, request: &GridRequest) -> Arc<OnceLock<Built>> {
        let key = request.key();
        let mut guard = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        let (clock, entries) = &mut *guard;
        *clock += 1;
        if let Some(e) = entries.iter_mut().find(|e| e.key == key) {
            e.used = *clock;
            return e.built.clone();
        }
        if entries.len() >= self.capacity {
            if let Some(oldest) = (0..entries.len()).min_by_key(|&i| entries[i].used) {
                entries.swap_remove(oldest);
            }
        }
        let built = Arc::new(OnceLock::new());
        entries.push(Entry {
            key,
            request: request.clone(),
            built: built.clone(),
            used: *clock,
        });
        built
    }

    /// The grids cached: each one's vessel, state, cells and blocked cells.
    pub fn status(&self) -> Value {
        let guard = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        let grids: Vec<Value> = guard
            .1
            .iter()
            .map(|e| {
                let r = &e.request;
                let vessel = json!({ "draft": r.draft, "ukc": r.ukc, "clearance": r.clearance,
                                     "air_draft": r.air_draft, "cell_m": r.cell_m,
                                     "cell_deg": r.cell_deg });
                match e.built.get() {
                    None => json!({ "vessel": vessel, "state": "building" }),
                    Some(Err(err)) => json!({ "vessel": vessel, "state": "refused",
                                              "error": err.message }),
                    Some(Ok(g)) => json!({ "vessel": vessel, "state": "ready",
                                           "cells": g.env.grid().len(),
                                           "blocked_cells": g.env.grid().blocked_count() }),
                }
            })
            .collect();
        json!(grids)
    }
}
