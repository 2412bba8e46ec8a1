//! Building the index: discover the cells, take unchanged ones from the cache, summarise the
//! rest in parallel, write the cache back.

use std::path::PathBuf;

use encroute_s57::{CellSource, CellSummary, Problem};
use rayon::prelude::*;

use crate::cache::{Cache, Entry, Stamp};
use crate::error::Error;
use crate::portfolio::{CancelledCell, IndexedCell, PortfolioOptions};

/// What [`build`] found.
pub(crate) struct Built {
    pub cells: Vec<IndexedCell>,
    /// The cells an update cancelled (DSID EDTN 0), left out of `cells`.
    pub cancelled: Vec<CancelledCell>,
    pub problems: Vec<Problem>,
    pub cached: usize,
    pub summarised: usize,
}

/// One discovered cell, summarised or not.
struct Indexed {
    source: CellSource,
    stamps: Vec<Stamp>,
    summary: Result<CellSummary, encroute_s57::Error>,
    from_cache: bool,
}

/// Discovers and indexes every cell under `roots`.
pub(crate) fn build(roots: &[PathBuf], options: &PortfolioOptions) -> Result<Built, Error> {
    let (sources, mut problems) = encroute_s57::discover(roots, &options.open)?.into_parts();
    let (cache, warning) = Cache::read(&options.cache, roots);
    if let Some(w) = warning {
        problems.push(cache_problem(&cache, w));
    }
    let indexed: Vec<Indexed> = sources
        .into_par_iter()
        .map(|source| index_one(source, &cache, options))
        .collect();
    let summarised = indexed.iter().filter(|c| !c.from_cache).count();
    let mut cells = Vec::with_capacity(indexed.len());
    let mut cancelled = Vec::new();
    let mut entries = Vec::with_capacity(indexed.len());
    let mut first_error = None;
    let mut cached = 0;
    for c in indexed {
        match c.summary {
            Ok(summary) => {
                cached += usize::from(c.from_cache);
                problems.extend(summary.problems.iter().cloned());
                entries.push(Entry {
                    stamps: c.stamps,
                    summary: summary.clone(),
                });
                let cancellation = summary.cancelled.clone();
                let cell = IndexedCell::new(c.source, summary);
                match cancellation {
                    Some(cancellation) => cancelled.push(CancelledCell { cell, cancellation }),
                    None => cells.push(cell),
                }
            }
            Err(e) => {
                problems.push(Problem::error(
                    c.source.base.clone(),
                    format!("the cell cannot be indexed: {e}"),
                ));
                first_error.get_or_insert(e);
            }
        }
    }
    if cells.is_empty() {
        return Err(match first_error {
            Some(e) => Error::Chart(e),
            None if !cancelled.is_empty() => Error::Empty {
                path: roots.first().cloned().unwrap_or_default(),
                reason: format!(
                    "every cell found ({}) is cancelled by an update from its producer (DSID EDTN 0)",
                    cancelled.len()
                ),
            },
            None => Error::Empty {
                path: roots.first().cloned().unwrap_or_default(),
                reason: problems
                    .first()
                    .map_or("no base cell (.000) was found".to_string(), |p| {
                        p.to_string()
                    }),
            },
        });
    }
    if summarised > 0 {
        if let Err(w) = cache.write(&entries) {
            problems.push(cache_problem(
                &cache,
                format!("the index cache cannot be written: {w}"),
            ));
        }
    }
    Ok(Built {
        cells,
        cancelled,
        problems,
        cached,
        summarised,
    })
}

/// The summary of one cell: from the cache when its files are unchanged, else read.
fn index_one(source: CellSource, cache: &Cache, options: &PortfolioOptions) -> Indexed {
    let stamps: Vec<Stamp> = source.files().filter_map(Stamp::of).collect();
    if let Some(summary) = cache.get(&stamps) {
        return Indexed {
            source,
            stamps,
            summary: Ok(summary.clone()),
            from_cache: true,
        };
    }
    let summary = encroute_s57::summarise(&source, &options.open);
    Indexed {
        source,
        stamps,
        summary,
        from_cache: false,
    }
}

fn cache_problem(cache: &Cache, message: String) -> Problem {
    Problem::warning(cache.path().map(PathBuf::from).unwrap_or_default(), message)
}
