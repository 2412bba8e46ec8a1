//! What the server holds: the charts, decoded once; the grids and tiles made from them; the
//! pool of work.
//!
//! The charts are the portfolio's cells in force ([`encroute::portfolio::Portfolio::chart`]):
//! the same cells `plan info` lists and `plan route` plans on, so a cell that its producer
//! cancelled, or an older copy of a cell that is also present in a newer one, is in none of
//! the features, tiles and grids served; they are listed in [`Served::left_out`].

use std::path::PathBuf;
use std::sync::Arc;

use encroute::portfolio::{CacheLocation, Portfolio, PortfolioOptions};
use encroute::s57::Chart;
use encroute::voyage::PortfolioEnvironment;

use crate::cache::{build_grid, build_portfolio, Cache, Grid};
use crate::error::ApiError;
use crate::guard::Allowed;
use crate::jobs::Jobs;
use crate::request::GridRequest;
use crate::server::ServeError;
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
    /// Where the portfolio's index cache lives (the default: as `plan info` keeps it).
    pub index_cache: CacheLocation,
    /// Host names and origins answered besides the server's own ([`crate::guard`]).
    pub allowed: Allowed,
    /// How long a connection may take to send the head of its next request (idle keep-alive
    /// connections and slow clients are closed after it).
    pub idle_timeout: std::time::Duration,
    /// Connections open at once; one more is closed as soon as it is taken.
    pub max_connections: usize,
}

impl ServeConfig {
    /// The defaults for `charts`: grids of at most 1 GiB, 4 grids and 4096 tiles kept, as
    /// many workers as cores, connections idle for 10 s closed, 512 at most.
    pub fn new(charts: Vec<PathBuf>) -> Self {
        Self {
            charts,
            grid_memory_limit: 1 << 30,
            grids_cached: 4,
            tiles_cached: 4096,
            workers: std::thread::available_parallelism().map_or(2, |n| n.get()),
            index_cache: CacheLocation::Default,
            allowed: Allowed::default(),
            idle_timeout: std::time::Duration::from_secs(10),
            max_connections: 512,
        }
    }
}

/// A cell found under the charts given but not served.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LeftOut {
    /// The cell name.
    pub name: String,
    /// Its base file.
    pub path: PathBuf,
    /// Why, as a phrase: `cancelled by update 1 (…/US4NY24M.001)`, or `edition 4, update 0,
    /// superseded by …/US5MD1MC.000 (edition 4, update 2)`.
    pub why: String,
}

/// The server's state, shared by every request.
#[derive(Debug)]
pub struct Served {
    /// The charts: every cell in force, decoded.
    pub chart: Arc<Chart>,
    /// The cells found but not served: the cancelled ones, then the superseded copies, each in
    /// discovery order.
    pub left_out: Vec<LeftOut>,
    /// The paths they were read from, as given.
    pub paths: Vec<PathBuf>,
    /// Grids by vessel profile and cell size.
    pub grids: Cache<Grid>,
    /// Portfolios by vessel, for routes that follow the charts' own scales.
    pub portfolios: Cache<PortfolioEnvironment>,
    /// How the portfolios are opened (where their index cache lives).
    pub portfolio_options: PortfolioOptions,
    /// The most memory one grid may need while it is built, bytes.
    pub memory_limit: u64,
    /// Pieces of work at once.
    pub workers: usize,
    /// Host names and origins answered besides the server's own.
    pub allowed: Allowed,
    /// Tiles drawn.
    pub tiles: TileCache,
    /// The pool of work.
    pub jobs: Arc<Jobs>,
}

impl Served {
    /// Indexes `config.charts` as a portfolio and decodes its cells in force: the state
    /// `plan serve` serves.
    ///
    /// # Errors
    /// [`ServeError::Chart`] when the charts cannot be read, in `plan`'s sentence.
    pub fn open(config: &ServeConfig) -> Result<Arc<Self>, ServeError> {
        let failed = |e: encroute::portfolio::Error| {
            ServeError::Chart(match e {
                encroute::portfolio::Error::Chart(c) => encroute::describe_chart_error(&c),
                other => other.to_string(),
            })
        };
        let options = PortfolioOptions {
            cache: config.index_cache.clone(),
            ..PortfolioOptions::default()
        };
        let portfolio = Portfolio::open(&config.charts, &options).map_err(failed)?;
        let chart = portfolio.chart().map_err(failed)?;
        let cancelled = portfolio.cancelled().iter().map(|c| LeftOut {
            name: c.cell.info.name.clone(),
            path: c.cell.info.path.clone(),
            why: format!(
                "cancelled by update {} ({})",
                c.cancellation.update,
                c.cancellation.file.display()
            ),
        });
        let superseded = portfolio.superseded().iter().map(|c| LeftOut {
            name: c.cell.info.name.clone(),
            path: c.cell.info.path.clone(),
            why: format!(
                "{}, superseded by {} ({})",
                c.version,
                c.by.display(),
                c.by_version
            ),
        });
        let left_out = cancelled.chain(superseded).collect();
        let mut served = Self::build(chart, config);
        served.left_out = left_out;
        Ok(Arc::new(served))
    }

    /// The state for `chart`, decoded already (from `config.charts`): nothing is left out of
    /// it.
    pub fn new(chart: Chart, config: &ServeConfig) -> Arc<Self> {
        Arc::new(Self::build(chart, config))
    }

    fn build(chart: Chart, config: &ServeConfig) -> Self {
        Self {
            chart: Arc::new(chart),
            left_out: Vec::new(),
            paths: config.charts.clone(),
            grids: Cache::new(config.grids_cached),
            portfolios: Cache::new(config.grids_cached),
            portfolio_options: PortfolioOptions {
                cache: config.index_cache.clone(),
                ..PortfolioOptions::default()
            },
            memory_limit: config.grid_memory_limit,
            workers: config.workers,
            allowed: config.allowed.clone(),
            tiles: TileCache::new(config.tiles_cached),
            jobs: Jobs::new(config.workers),
        }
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
                build_portfolio(
                    &self.paths,
                    &self.portfolio_options,
                    &vessel_only,
                    self.memory_limit,
                )
            })
            .map(|(p, _)| p)
    }
}
