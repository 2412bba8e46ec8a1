//! The charts given, decoded whole as the cells in force: what every front end that grids or
//! draws the charts at once reads (`plan route --cell`, `plan grid`, `plan features`,
//! `plan check`, Python's `Chart.open`, `Encroute::builder().charts`), so that they see the
//! cells a portfolio route plans on and no cancelled cell or superseded copy.
//!
//! The choice is [`crate::in_force`]'s. When the paths hold one copy of each cell name and no
//! update that cancels a cell (nothing to choose: only the update files' DSIDs are read to
//! know it, [`encroute_s57::is_cancelled`]), they are decoded as [`encroute_s57::open_any`]
//! decodes them, with no summary read first; otherwise the cells are indexed (no cache) and
//! the cells in force decoded ([`Portfolio::chart`]), the chart's problems saying which cells
//! were left out and why.

use std::collections::HashSet;
use std::path::Path;

use encroute_s57::{Chart, Discovery, OpenOptions, Problem};

use crate::cache::CacheLocation;
use crate::error::Error;
use crate::portfolio::{Portfolio, PortfolioOptions};

/// The charts given, as the cells in force.
#[derive(Debug, Clone, Default)]
pub struct InForce {
    /// The cells in force decoded into one chart (its problems include those below).
    pub chart: Chart,
    /// One warning per cell left out, naming it and why: a copy superseded by a newer one
    /// (naming both), a cell an update cancels (on the cancelling file). Empty when nothing
    /// was left out: what a front end says even when it prints no other problem.
    pub left_out: Vec<Problem>,
}

/// Decodes the cells in force of `paths` (base cells, catalogues, directories) into one chart.
///
/// # Errors
/// The decoder's error for a path that cannot be read or holds no cell that loads (as
/// [`encroute_s57::open_any`]), and [`encroute_s57::Error::InvalidInput`] naming the first
/// path when every cell in it is cancelled.
pub fn open_in_force<P: AsRef<Path>>(
    paths: &[P],
    options: &OpenOptions,
) -> Result<InForce, encroute_s57::Error> {
    let found = encroute_s57::discover(paths, options)?;
    let whole = |chart| InForce {
        chart,
        left_out: Vec::new(),
    };
    if !has_choice(&found, options) {
        return encroute_s57::open_any(paths, options).map(whole);
    }
    let portfolio_options = PortfolioOptions {
        open: options.clone(),
        cache: CacheLocation::Off,
    };
    let decoded = Portfolio::open(paths, &portfolio_options).and_then(|p| {
        p.chart().map(|chart| InForce {
            chart,
            left_out: left_out(&p),
        })
    });
    match decoded {
        Ok(in_force) => Ok(in_force),
        Err(Error::Chart(e)) => Err(e),
        Err(Error::Empty { path, reason }) => {
            Err(encroute_s57::Error::InvalidInput { path, reason })
        }
        Err(Error::NoPaths) => encroute_s57::open_any(paths, options).map(whole),
    }
}

/// The portfolio's warnings on the cells it left out: on each superseded copy's base file and
/// each cancelling update.
fn left_out(p: &Portfolio) -> Vec<Problem> {
    let files: HashSet<&Path> = p
        .superseded()
        .iter()
        .map(|s| s.cell.info.path.as_path())
        .chain(p.cancelled().iter().map(|c| c.cancellation.file.as_path()))
        .collect();
    let mut seen = HashSet::new();
    p.problems()
        .iter()
        .filter(|q| files.contains(q.file.as_path()) && seen.insert(q.to_string()))
        .cloned()
        .collect()
}

/// Whether the cells found leave a choice to make: a cell name found twice, or a cell that
/// an update cancels.
fn has_choice(found: &Discovery, options: &OpenOptions) -> bool {
    let mut names = HashSet::new();
    let cells = found.cells();
    cells
        .iter()
        .any(|c| !names.insert(c.name.to_ascii_uppercase()))
        || cells.iter().any(|c| encroute_s57::is_cancelled(c, options))
}
