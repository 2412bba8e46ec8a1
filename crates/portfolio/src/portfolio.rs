//! The portfolio: every cell found under the paths given, indexed without decoding features,
//! and the decoded cells kept once loaded.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use encroute_s57::{
    BBox, Cancellation, CellInfo, CellSource, Chart, LonLat, OpenOptions, Polygon, Problem,
};
use rayon::prelude::*;

use crate::cache::CacheLocation;
use crate::coverage::polygon_contains;
use crate::error::Error;
use crate::in_force::SupersededCell;
use crate::index;

/// How a portfolio is opened.
#[derive(Debug, Clone, Default)]
pub struct PortfolioOptions {
    /// How cells are read (updates applied, file size limit).
    pub open: OpenOptions,
    /// Where the index cache lives.
    pub cache: CacheLocation,
}

/// One cell of the index: where its files are and what its DSID, DSPM and M_COVR say.
#[derive(Debug, Clone)]
pub struct IndexedCell {
    /// The files (base, updates) and the catalogue entries that list them.
    pub source: CellSource,
    /// Name, edition, update, dates, usage band, scale, bounding box and CATCOV 1 coverage.
    pub info: CellInfo,
    /// The M_COVR CATCOV 2 polygons: where the cell says it has no data.
    pub no_data: Vec<Polygon>,
    /// Problems met reading the cell's metadata and coverage.
    pub problems: Vec<Problem>,
    /// The bounding box of the CATCOV 1 coverage (of every coordinate when the cell has
    /// none), `None` for a cell without coordinates.
    pub coverage_box: Option<BBox>,
}

impl IndexedCell {
    /// The index entry of a summarised cell.
    pub(crate) fn new(source: CellSource, summary: encroute_s57::CellSummary) -> Self {
        let coverage_box = BBox::of_points(summary.info.coverage.iter().flat_map(|p| &p.exterior))
            .or(summary.info.bbox);
        IndexedCell {
            source,
            info: summary.info,
            no_data: summary.no_data,
            problems: summary.problems,
            coverage_box,
        }
    }

    /// True when the cell's CATCOV 1 coverage holds `p` (edges included).
    pub fn covers(&self, p: LonLat) -> bool {
        self.coverage_box.is_some_and(|b| b.contains(p))
            && self
                .info
                .coverage
                .iter()
                .any(|poly| polygon_contains(poly, p))
    }

    /// The scale denominator for ordering: unknown (0) ranks as the smallest scale.
    fn scale_rank(&self) -> u32 {
        match self.info.scale {
            0 => u32::MAX,
            s => s,
        }
    }
}

/// A cell that an update cancelled (DSID EDTN 0, S-57 Appendix B.1): its producer has
/// withdrawn it, often because new cells of another scheme chart its area, and an ECDIS
/// deletes it. A [`Portfolio`] indexes it but never selects it or lets it govern a position.
#[derive(Debug, Clone)]
pub struct CancelledCell {
    /// The cell as the updates before the cancellation left it.
    pub cell: IndexedCell,
    /// The update that cancelled it.
    pub cancellation: Cancellation,
}

/// How the index was made.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IndexStats {
    /// Cells whose summary came from the cache.
    pub cached: usize,
    /// Cells summarised from their files.
    pub summarised: usize,
    /// Cells found cancelled (counted in `cached` or `summarised` too), left out of
    /// [`Portfolio::cells`]: see [`Portfolio::cancelled`].
    pub cancelled: usize,
    /// Copies of a cell superseded by a newer copy of the same name (counted in `cached` or
    /// `summarised` too), left out of [`Portfolio::cells`]: see [`Portfolio::superseded`].
    pub superseded: usize,
    /// Wall time of discovery and indexing.
    pub elapsed: Duration,
}

/// Every cell under a set of paths, indexed; decoded cells are loaded on demand and kept.
/// Cells cancelled by their producer are left out of [`cells`](Self::cells) and listed in
/// [`cancelled`](Self::cancelled); of several copies of one cell (the same name in two
/// folders) only the newest is in force, the others are listed in
/// [`superseded`](Self::superseded).
///
/// ```
/// use encroute_portfolio::{CacheLocation, Portfolio, PortfolioOptions};
/// use encroute_s57::{BBox, LonLat};
///
/// let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa-great-lakes/ENC_ROOT");
/// let options = PortfolioOptions { cache: CacheLocation::Off, ..Default::default() };
/// let portfolio = Portfolio::open(&[root], &options)?;
/// // 124 cells found, 5 of them cancelled by NOAA (re-schemed into 1:90,000 cells).
/// assert_eq!(portfolio.cells().len(), 119);
/// assert_eq!(portfolio.cancelled().len(), 5);
/// // Off Rochester, NY: the largest-scale cell whose coverage holds the position decides it.
/// let here = LonLat::new(-77.60, 43.27);
/// let cell = &portfolio.cells()[portfolio.governing(here).unwrap()];
/// println!("{} (1:{}) governs {here:?}", cell.info.name, cell.info.scale);
/// // Only the cells a region needs are decoded.
/// let ids = portfolio.select(&BBox::around(here).grow(0.02));
/// let charts = portfolio.charts(&ids)?;
/// assert_eq!(charts.len(), ids.len());
/// # Ok::<(), encroute_portfolio::Error>(())
/// ```
#[derive(Debug)]
pub struct Portfolio {
    roots: Vec<PathBuf>,
    cells: Vec<IndexedCell>,
    cancelled: Vec<CancelledCell>,
    superseded: Vec<SupersededCell>,
    problems: Vec<Problem>,
    /// The problems that are not a cell in force's own (discovery, cancelled and superseded
    /// cells): what [`chart`](Self::chart) reports beside the problems of decoding.
    own_problems: Vec<Problem>,
    options: OpenOptions,
    stats: IndexStats,
    decoded: Mutex<Vec<Option<Arc<Chart>>>>,
}

impl Portfolio {
    /// Finds every cell under `paths` (ENC_ROOT directories, `CATALOG.031` files, base cells
    /// `.000`, directories of cells; symbolic links followed) and indexes them from their
    /// catalogue entries and DSID/DSPM/M_COVR, reading the summaries of unchanged cells from
    /// the cache.
    ///
    /// # Errors
    /// [`Error::NoPaths`] for no path; [`Error::Chart`] when a path given cannot be read;
    /// [`Error::Empty`] when no cell could be indexed.
    pub fn open<P: AsRef<std::path::Path>>(
        paths: &[P],
        options: &PortfolioOptions,
    ) -> Result<Portfolio, Error> {
        let start = Instant::now();
        let roots: Vec<PathBuf> = paths.iter().map(|p| p.as_ref().to_path_buf()).collect();
        if roots.is_empty() {
            return Err(Error::NoPaths);
        }
        let built = index::build(&roots, options)?;
        let n = built.cells.len();
        Ok(Portfolio {
            roots,
            cells: built.cells,
            stats: IndexStats {
                cached: built.cached,
                summarised: built.summarised,
                cancelled: built.cancelled.len(),
                superseded: built.superseded.len(),
                elapsed: start.elapsed(),
            },
            cancelled: built.cancelled,
            superseded: built.superseded,
            problems: built.problems,
            own_problems: built.own_problems,
            options: options.open.clone(),
            decoded: Mutex::new(vec![None; n]),
        })
    }

    /// The paths the portfolio was opened from.
    pub fn roots(&self) -> &[PathBuf] {
        &self.roots
    }

    /// Every cell indexed and in force, in discovery order: the ids that
    /// [`select`](Self::select), [`governing`](Self::governing) and [`charts`](Self::charts)
    /// use. One copy per cell name, the newest; cancelled cells and superseded copies are not
    /// here. Every front end (routes, `plan info`, `plan serve`'s features and tiles) takes
    /// the cells in force from this list.
    pub fn cells(&self) -> &[IndexedCell] {
        &self.cells
    }

    /// The cells an update cancelled (DSID EDTN 0), in discovery order: indexed, each with a
    /// warning among the [`problems`](Self::problems), but never selected, governing or
    /// decoded.
    pub fn cancelled(&self) -> &[CancelledCell] {
        &self.cancelled
    }

    /// The copies of a cell that a newer copy of the same name supersedes (higher edition,
    /// then update, then issue date; of identical copies, every one but the first found), in
    /// discovery order: indexed, each with a warning among the [`problems`](Self::problems)
    /// naming both copies, but never selected, governing or decoded.
    pub fn superseded(&self) -> &[SupersededCell] {
        &self.superseded
    }

    /// Problems of discovery and indexing (missing files, CRC mismatches, unreadable cells,
    /// gaps in update chains, cancelled cells, superseded copies, an unusable cache).
    pub fn problems(&self) -> &[Problem] {
        &self.problems
    }

    /// How the index was made (cells from the cache, cells summarised, cells cancelled and
    /// superseded, time).
    pub fn stats(&self) -> IndexStats {
        self.stats
    }

    /// The box of every cell's coverage, `None` when no cell has coordinates.
    pub fn extent(&self) -> Option<BBox> {
        BBox::union_all(self.cells.iter().filter_map(|c| c.coverage_box))
    }

    /// The cells whose coverage box meets `region`, in discovery order.
    pub fn select(&self, region: &BBox) -> Vec<usize> {
        (0..self.cells.len())
            .filter(|&i| {
                self.cells[i]
                    .coverage_box
                    .is_some_and(|b| b.intersects(region))
            })
            .collect()
    }

    /// The cell whose data decides `p`: of the cells whose CATCOV 1 coverage holds it, the one
    /// of largest scale (the first found among equal scales); `None` outside every coverage.
    pub fn governing(&self, p: LonLat) -> Option<usize> {
        (0..self.cells.len())
            .filter(|&i| self.cells[i].covers(p))
            .min_by_key(|&i| (self.cells[i].scale_rank(), i))
    }

    /// The decoded charts of cells `ids` (one [`Chart`] per cell, in the order asked), decoding
    /// in parallel those not decoded before and keeping them for later calls.
    ///
    /// # Errors
    /// [`Error::Chart`] when a cell cannot be decoded (the error names its file); an id out of
    /// range is [`Error::Empty`].
    pub fn charts(&self, ids: &[usize]) -> Result<Vec<Arc<Chart>>, Error> {
        self.charts_with(ids, &|_, _| {})
    }

    /// As [`charts`](Self::charts), calling `progress(done, total)` as cells finish decoding.
    ///
    /// # Errors
    /// As [`charts`](Self::charts).
    pub fn charts_with(
        &self,
        ids: &[usize],
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Vec<Arc<Chart>>, Error> {
        if let Some(&bad) = ids.iter().find(|&&i| i >= self.cells.len()) {
            return Err(Error::Empty {
                path: self.roots.first().cloned().unwrap_or_default(),
                reason: format!("the portfolio has no cell number {bad}"),
            });
        }
        let missing: Vec<usize> = {
            let decoded = self.lock();
            let mut m: Vec<usize> = ids
                .iter()
                .copied()
                .filter(|&i| decoded[i].is_none())
                .collect();
            m.sort_unstable();
            m.dedup();
            m
        };
        let done = std::sync::atomic::AtomicUsize::new(0);
        let loaded: Vec<(usize, Result<Chart, encroute_s57::Error>)> = missing
            .par_iter()
            .map(|&i| {
                let chart = encroute_s57::load(&self.cells[i].source, &self.options);
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n, missing.len());
                (i, chart)
            })
            .collect();
        let mut decoded = self.lock();
        for (i, chart) in loaded {
            decoded[i] = Some(Arc::new(chart?));
        }
        Ok(ids.iter().filter_map(|&i| decoded[i].clone()).collect())
    }

    /// Every cell in force decoded (in parallel) and merged into one [`Chart`], in the order
    /// of [`cells`](Self::cells): the charts a front end draws or grids whole (`plan serve`'s
    /// features and tiles), so that it shows what routes are planned on and no cancelled
    /// cell or superseded copy. Nothing is kept: call it once. The chart's problems are the
    /// portfolio's own (discovery, cancelled cells, superseded copies) and then each cell's,
    /// as decoding met them; a cell that cannot be decoded is one more problem.
    ///
    /// # Errors
    /// [`Error::Chart`] when no cell in force can be decoded (the first cell's error).
    pub fn chart(&self) -> Result<Chart, Error> {
        let sources: Vec<_> = self.cells.iter().map(|c| c.source.clone()).collect();
        let loaded = encroute_s57::par_load(&sources, &self.options);
        let mut chart = Chart {
            problems: self.own_problems.clone(),
            ..Chart::default()
        };
        let mut first_error = None;
        for (source, result) in sources.iter().zip(loaded) {
            match result {
                Ok(one) => chart.append(one),
                Err(e) => {
                    chart.problems.push(Problem::of_error(
                        &source.base,
                        &e,
                        "the cell cannot be loaded",
                    ));
                    first_error.get_or_insert(e);
                }
            }
        }
        match first_error {
            Some(e) if chart.cells.is_empty() => Err(Error::Chart(e)),
            _ => Ok(chart),
        }
    }

    /// How many cells are decoded and kept.
    pub fn decoded_count(&self) -> usize {
        self.lock().iter().filter(|c| c.is_some()).count()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<Option<Arc<Chart>>>> {
        // A panic while holding the lock leaves the list as it was: keep using it.
        self.decoded.lock().unwrap_or_else(|e| e.into_inner())
    }
}
