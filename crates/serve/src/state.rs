//! What the server holds: the charts, decoded once; the grids and tiles made from them; the
//! pool of work.

use std::path::PathBuf;
use std::sync::Arc;

use encroute::s57::Chart;
use encroute::voyage::PortfolioEnvironment;

use crate::cache::{build_grid, build_portfolio, Cache, Grid};
use crate::error::ApiError;
use crate::jobs::Jobs;
use crate::request::GridRequest;
use crate::tile_cache::TileCache;

/// How the server is set up (`plan serve`'s options).
#[derive(Debug, Clone)]
pub struct ServeConfig {
    /// The charts served (cells, directories, catalogues), as given.
    pub charts: Vec<PathBuf>,
    /// The most memory one grid may need while it is built, bytes.
    pub grid_memory_limit: u64,
    /// Grids kept (one per vessel profile and cell size).
    pub grids_cached: usize,
    /// Tiles kept.
    pub tiles_cached: usize,
    /// Pieces of work at once (grid builds, searches, tiles).
    pub workers: usize,
}

impl ServeConfig {
    /// The defaults for `charts`: grids of at most 1 GiB, 4 grids and 4096 tiles kept, as
    /// many workers as cores.
    pub fn new(charts: Vec<PathBuf>) -> Self {
        Self {
            charts,
            grid_memory_limit: 1 << 30,
            grids_cached: 4,
            tiles_cached: 4096,
            workers: std::thread::available_parallelism().map_or(2, |n| n.get()),
        }
    }
}

/// The server's state, shared by every request.
#[derive(Debug)]
pub struct Served {
    /// The charts.
    pub chart: Arc<Chart>,
    /// The paths they were read from, as given.
    pub paths: Vec<PathBuf>,
    /// Grids by vessel profile and cell size.
    pub grids: Cache<Grid>,
    /// Portfolios by vessel, for routes that follow the charts' own scales.
    pub portfolios: Cache<PortfolioEnvironment>,
    /// The most memory one grid may need while it is built, bytes.
    pub memory_limit: u64,
    /// Pieces of work at once.
    pub workers: usize,
    /// Tiles drawn.
    pub tiles: TileCache,
    /// The pool of work.
    pub jobs: Arc<Jobs>,
}

impl Served {
    /// The state for `chart` (read from `config.charts`).
    pub fn new(chart: Chart, config: &ServeConfig) -> Arc<Self> {
        Arc::new(Self {
            chart: Arc::new(chart),
            paths: config.charts.clone(),
            grids: Cache::new(config.grids_cached),
            portfolios: Cache::new(config.grids_cached),
            memory_limit: config.grid_memory_limit,
            workers: config.workers,
            tiles: TileCache::new(config.tiles_cached),
            jobs: Jobs::new(config.workers),
        })
    }
}

impl Served {
    /// The grid of `request` (built now if it is not cached; on a blocking thread) and
    /// whether it was cached.
    ///
    /// # Errors
    /// Why it cannot be built.
    pub fn grid(&self, request: &GridRequest) -> Result<(Arc<Grid>, bool), ApiError> {
        self.grids.get(request, || {
            build_grid(&self.chart, request, self.memory_limit, self.workers)
        })
    }

    /// The portfolio of the charts served for the vessel of `request` (indexed now if it is
    /// not cached; on a blocking thread).
    ///
    /// # Errors
    /// Why the charts cannot be indexed.
    pub fn portfolio(&self, request: &GridRequest) -> Result<Arc<PortfolioEnvironment>, ApiError> {
        let vessel_only = GridRequest {
            cell_m: None,
            cell_deg: None,
            ..request.clone()
        };
        self.portfolios
            .get(&vessel_only, || {
                build_portfolio(&self.paths, &vessel_only, self.memory_limit)
            })
            .map(|(p, _)| p)
    }
}
