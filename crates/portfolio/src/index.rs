//! Building the index: discover the cells, take unchanged ones from the cache, summarise the
//! rest in parallel, write the cache back.

use std::path::PathBuf;

use encroute_s57::{CellSource, CellSummary, Problem};
use rayon::prelude::*;

use crate::cache::{Cache, Entry, Key};
use crate::error::Error;
use crate::in_force::{self, SupersededCell};
use crate::portfolio::{CancelledCell, IndexedCell, PortfolioOptions};

/// What [`build`] found.
pub(crate) struct Built {
    /// The cells in force: one copy per name, none cancelled.
    pub cells: Vec<IndexedCell>,
    /// The cells an update cancelled (DSID EDTN 0), left out of `cells`.
    pub cancelled: Vec<CancelledCell>,
    /// The copies of a cell that a newer (or identical, earlier found) copy supersedes.
    pub superseded: Vec<SupersededCell>,
    /// Every problem: discovery, each cell's summary, superseded copies.
    pub problems: Vec<Problem>,
    /// The problems that are not those of a cell in force: discovery, the cache, cells that
    /// cannot be indexed, cancelled and superseded cells (and the warnings on the latter).
    pub own_problems: Vec<Problem>,
    pub cached: usize,
    pub summarised: usize,
}

/// One discovered cell, summarised or not.
struct Indexed {
    source: CellSource,
    key: Key,
    summary: Result<CellSummary, encroute_s57::Error>,
    from_cache: bool,
}

/// Discovers and indexes every cell under `roots`, and chooses those in force.
pub(crate) fn build(roots: &[PathBuf], options: &PortfolioOptions) -> Result<Built, Error> {
    let (sources, mut problems) = encroute_s57::discover(roots, &options.open)?.into_parts();
    let (cache, warning) = Cache::read(&options.cache, roots);
    if let Some(w) = warning {
        problems.push(cache_problem(&cache, w));
    }
    let mut own_problems = problems.clone();
    let indexed: Vec<Indexed> = sources
        .into_par_iter()
        .map(|source| index_one(source, &cache, options))
        .collect();
    let summarised = indexed.iter().filter(|c| !c.from_cache).count();
    let mut found = Vec::with_capacity(indexed.len());
    let mut entries = Vec::with_capacity(indexed.len());
    let mut first_error = None;
    let mut cached = 0;
    for c in indexed {
        match c.summary {
            Ok(summary) => {
                cached += usize::from(c.from_cache);
                problems.extend(summary.problems.iter().cloned());
                entries.push(Entry {
                    key: c.key,
                    summary: summary.clone(),
                });
                let cancellation = summary.cancelled.clone();
                found.push((IndexedCell::new(c.source, summary), cancellation));
            }
            Err(e) => {
                let p = Problem::error(
                    c.source.base.clone(),
                    format!("the cell cannot be indexed: {e}"),
                );
                problems.push(p.clone());
                own_problems.push(p);
                first_error.get_or_insert(e);
            }
        }
    }
    let chosen = in_force::choose(found);
    problems.extend(chosen.problems.iter().cloned());
    for c in &chosen.cancelled {
        own_problems.extend(c.cell.problems.iter().cloned());
    }
    for c in &chosen.superseded {
        own_problems.extend(c.cell.problems.iter().cloned());
    }
    own_problems.extend(chosen.problems);
    if chosen.cells.is_empty() {
        let path = roots.first().cloned().unwrap_or_default();
        return Err(match first_error {
            Some(e) => Error::Chart(e),
            None if !chosen.cancelled.is_empty() => Error::Empty {
                path,
                reason: match chosen.superseded.len() {
                    0 => format!(
                        "every cell found ({}) is cancelled by an update from its producer (DSID EDTN 0)",
                        chosen.cancelled.len()
                    ),
                    older => format!(
                        "every cell found ({}) is cancelled by an update from its producer (DSID EDTN 0) or is an older copy of one that is",
                        chosen.cancelled.len() + older
                    ),
                },
            },
            None => Error::Empty {
                path,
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
            let p = cache_problem(&cache, format!("the index cache cannot be written: {w}"));
            problems.push(p.clone());
            own_problems.push(p);
        }
    }
    Ok(Built {
        cells: chosen.cells,
        cancelled: chosen.cancelled,
        superseded: chosen.superseded,
        problems,
        own_problems,
        cached,
        summarised,
    })
}

/// The summary of one cell: from the cache when its files are unchanged, else read.
fn index_one(source: CellSource, cache: &Cache, options: &PortfolioOptions) -> Indexed {
    let key = Key::of(&source);
    if let Some(summary) = cache.get(&key) {
        return Indexed {
            source,
            key,
            summary: Ok(summary.clone()),
            from_cache: true,
        };
    }
    let summary = encroute_s57::summarise(&source, &options.open);
    Indexed {
        source,
        key,
        summary,
        from_cache: false,
    }
}

fn cache_problem(cache: &Cache, message: String) -> Problem {
    Problem::warning(cache.path().map(PathBuf::from).unwrap_or_default(), message)
}
