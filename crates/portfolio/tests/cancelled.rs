//! Cancelled cells in the Great Lakes exchange set: NOAA cancelled five 1:80,000 cells (an
//! update whose DSID EDTN is 0) when it re-schemed them into 1:90,000 cells such as US4NY2GH
//! and US4NY2GI. The portfolio leaves them out, from a fresh index and from the cache alike.

use std::path::{Path, PathBuf};

use encroute_portfolio::{CacheLocation, Portfolio, PortfolioOptions};
use encroute_s57::{LonLat, Severity};

fn great_lakes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/noaa-great-lakes/ENC_ROOT")
}

const CANCELLED: [(&str, u32); 5] = [
    ("US4NY20M", 2),
    ("US4NY22M", 1),
    ("US4NY23M", 1),
    ("US4NY24M", 1),
    ("US4NY26M", 3),
];

fn check(p: &Portfolio) {
    assert_eq!(p.cells().len(), 119);
    let cancelled: Vec<(&str, u32)> = p
        .cancelled()
        .iter()
        .map(|c| (c.cell.info.name.as_str(), c.cancellation.update))
        .collect();
    assert_eq!(cancelled, CANCELLED);
    assert_eq!(p.stats().cancelled, 5);
    assert_eq!(p.stats().cached + p.stats().summarised, 124);
    for c in p.cancelled() {
        assert!(p.cells().iter().all(|k| k.info.name != c.cell.info.name));
        let warned = p.problems().iter().any(|q| {
            q.severity == Severity::Warning
                && q.file == c.cancellation.file
                && q.field_name() == "EDTN"
                && q.message.contains("is cancelled by this update")
        });
        assert!(warned, "{}", c.cell.info.name);
    }
    // US4NY24M overlapped the 1:90,000 cells that replace it: where it had data, a cell in
    // force governs now, never a cancelled one.
    let old = &p
        .cancelled()
        .iter()
        .find(|c| c.cell.info.name == "US4NY24M")
        .unwrap()
        .cell;
    let b = old.coverage_box.unwrap();
    let mut governed = 0;
    for i in 1..10 {
        for j in 1..10 {
            let here = LonLat::new(
                b.west + (b.east - b.west) * f64::from(i) / 10.0,
                b.south + (b.north - b.south) * f64::from(j) / 10.0,
            );
            if !old.covers(here) {
                continue;
            }
            if let Some(g) = p.governing(here) {
                governed += 1;
                let name = &p.cells()[g].info.name;
                assert!(CANCELLED.iter().all(|(n, _)| n != name), "{name}");
            }
        }
    }
    assert!(governed > 0);
    let around = p.select(&b);
    assert!(!around.is_empty());
    assert!(around
        .iter()
        .all(|&i| CANCELLED.iter().all(|(n, _)| *n != p.cells()[i].info.name)));
}

#[test]
fn cancelled_cells_are_left_out_fresh_and_from_the_cache() {
    let dir = tempfile::tempdir().unwrap();
    let options = PortfolioOptions {
        cache: CacheLocation::Dir(dir.path().to_path_buf()),
        ..Default::default()
    };
    let first = Portfolio::open(&[great_lakes()], &options).unwrap();
    assert_eq!(first.stats().summarised, 124);
    check(&first);
    let second = Portfolio::open(&[great_lakes()], &options).unwrap();
    assert_eq!(second.stats().cached, 124);
    check(&second);
    for (a, b) in first.cancelled().iter().zip(second.cancelled()) {
        assert_eq!(a.cancellation, b.cancellation);
        assert_eq!(a.cell.info, b.cell.info);
    }
}

#[test]
fn a_portfolio_of_cancelled_cells_only_is_empty_and_says_why() {
    let dir = great_lakes().join("US4NY24M");
    let options = PortfolioOptions {
        cache: CacheLocation::Off,
        ..Default::default()
    };
    let e = Portfolio::open(&[dir.join("US4NY24M.000")], &options).unwrap_err();
    assert!(e.to_string().contains("cancelled"), "{e}");
}
