//! Hundreds of cells in one chart and one grid: no limit on the number of cells (grids used to
//! rank cells into a `u8` and stop at 250).

mod common;

use std::path::{Path, PathBuf};

use encroute::grid::{build_charts, GridSpec, VesselProfile};
use encroute::portfolio::{CacheLocation, Portfolio, PortfolioOptions};
use encroute::s57::{open_any, OpenOptions};

use common::repo;

/// Links (or copies, across file systems) every file of `from` into `to`, folder by folder.
fn mirror(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            mirror(&entry.path(), &target);
        } else if std::fs::hard_link(entry.path(), &target).is_err() {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

#[test]
fn three_hundred_and_seventy_two_cells_make_one_chart_and_one_grid() {
    // The Great Lakes exchange set three times under other names: 3 × 124 cells.
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).unwrap();
    let roots: Vec<PathBuf> = (1..=3)
        .map(|k| dir.path().join(format!("set{k}")))
        .collect();
    for root in &roots {
        mirror(&repo("tests/data/noaa-great-lakes/ENC_ROOT"), root);
    }
    let chart = open_any(&roots, &OpenOptions::default()).unwrap();
    assert_eq!(chart.cells.len(), 372);
    let refs = [&chart];
    let spec = GridSpec::metres(200.0).with_bbox(43.2, -77.8, 43.5, -77.4);
    let grid = build_charts(&refs, &VesselProfile::new(2.5), &spec).unwrap();
    assert!(grid.len() > 10_000);
    assert!(grid.blocked_count() < grid.len(), "the lake is navigable");

    let portfolio = Portfolio::open(
        &roots,
        &PortfolioOptions {
            cache: CacheLocation::Off,
            ..Default::default()
        },
    )
    .unwrap();
    // As a portfolio, one copy of each cell is in force: the first set's, the others are
    // identical copies and superseded.
    assert_eq!(portfolio.cells().len(), 119);
    assert_eq!(portfolio.cancelled().len(), 5);
    assert_eq!(portfolio.superseded().len(), 2 * 124);
    assert!(portfolio
        .cells()
        .iter()
        .all(|c| c.info.path.starts_with(&roots[0])));
}
