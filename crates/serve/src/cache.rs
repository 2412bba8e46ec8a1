//! What the server builds per vessel, kept for the next requests, the most recently used
//! first: grids (one per vessel profile and cell size) and portfolios (one per vessel, for
//! routes that follow the charts' own scales). Moving the goal replans without rebuilding;
//! what several requests ask for at once is built once, the others wait for it.

use std::sync::{Arc, Mutex, OnceLock};

use encroute::facade::Environment;
use encroute::planner::SpacePool;
use encroute::portfolio::PortfolioOptions;
use encroute::s57::Chart;
use encroute::voyage::PortfolioEnvironment;
use encroute::Encroute;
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

/// A value, or why it could not be built (kept, so that a refused grid is refused at once).
type Built<V> = Result<Arc<V>, ApiError>;

#[derive(Debug)]
struct Entry<V> {
    key: GridKey,
    request: GridRequest,
    built: Arc<OnceLock<Built<V>>>,
    used: u64,
}

/// At most `capacity` values, by the request that made them.
#[derive(Debug)]
pub struct Cache<V> {
    capacity: usize,
    entries: Mutex<(u64, Vec<Entry<V>>)>,
}

impl<V> Cache<V> {
    /// A cache of at most `capacity` values.
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity: capacity.max(1),
            entries: Mutex::new((0, Vec::new())),
        }
    }

    /// The value of `request`, built by `build` now if it is not cached (call it on a
    /// blocking thread); `true` when it was cached.
    ///
    /// # Errors
    /// Why it cannot be built (kept for the next request of the same value).
    pub fn get(
        &self,
        request: &GridRequest,
        build: impl FnOnce() -> Result<V, ApiError>,
    ) -> Result<(Arc<V>, bool), ApiError> {
        let slot = self.slot(request);
        let cached = slot.get().is_some();
        let built = slot.get_or_init(|| build().map(Arc::new));
        built.clone().map(|v| (v, cached))
    }

    /// The slot of `request`, made (and the least recently used value dropped) if new.
    fn slot(&self, request: &GridRequest) -> Arc<OnceLock<Built<V>>> {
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

    /// What is cached: each value's vessel, its state (`building`, `refused` with the
    /// error, `ready` with `describe`'s fields).
    pub fn status(&self, describe: impl Fn(&V) -> Value) -> Value {
        let guard = self.entries.lock().unwrap_or_else(|p| p.into_inner());
        let items: Vec<Value> = guard
            .1
            .iter()
            .map(|e| {
                let r = &e.request;
                let mut vessel = json!({ "draft": r.draft, "ukc": r.ukc, "clearance": r.clearance,
                                     "air_draft": r.air_draft, "cell_m": r.cell_m,
                                     "cell_deg": r.cell_deg });
                if r.turn_radius > 0.0 {
                    vessel["turn_radius"] = json!(r.turn_radius);
                }
                match e.built.get() {
                    None => json!({ "vessel": vessel, "state": "building" }),
                    Some(Err(err)) => {
                        json!({ "vessel": vessel, "state": "refused", "error": err.message })
                    }
                    Some(Ok(v)) => {
                        json!({ "vessel": vessel, "state": "ready", "value": describe(v) })
                    }
                }
            })
            .collect();
        json!(items)
    }
}

/// Builds the grid of `request` on `chart` within `memory_limit` bytes, with buffers for
/// `workers` routes at once.
///
/// # Errors
/// Why the grid cannot be built, in the CLI's words (a grid too large for the memory limit
/// says how much it would need).
pub fn build_grid(
    chart: &Chart,
    request: &GridRequest,
    memory_limit: u64,
    workers: usize,
) -> Result<Grid, ApiError> {
    let env = Environment::new(chart.clone(), request.vessel(), request.spec(memory_limit))
        .map_err(|e| {
            let mut e = ApiError::of(&e);
            e.message = format!("cannot build the grid: {}", e.message);
            e
        })?;
    Ok(Grid {
        env,
        spaces: SpacePool::new(workers),
    })
}

/// Indexes the portfolio of `paths` (opened with `options`) for the vessel of `request` (its cell size is not
/// used: the route follows the charts), each window within `memory_limit` bytes.
///
/// # Errors
/// Why the charts cannot be indexed, in the CLI's words.
pub fn build_portfolio(
    paths: &[std::path::PathBuf],
    options: &PortfolioOptions,
    request: &GridRequest,
    memory_limit: u64,
) -> Result<PortfolioEnvironment, ApiError> {
    Encroute::portfolio(paths.iter().cloned())
        .options(options.clone())
        .vessel(request.vessel())
        .memory_limit(memory_limit)
        .build()
        .map_err(|e| ApiError::of(&e))
}
