//! Parity with GDAL's S-57 driver on every NOAA cell in `tests/data/noaa`: the same features
//! (RCID, class, primitive, LNAM and LNAM_REFS), the same attribute values and the same
//! geometry (kind, number of positions, line chains, bbox within 1e-7°, polygon area within
//! 1e-6 relative, ring count, sounding depths), with the updates applied and without.
//!
//! The references are written by `tests/gdal/make_reference.py` (GDAL 3.12 through pyogrio);
//! every difference that remains is listed in [`ALLOWED`] with its reason, and the test fails
//! on any other difference, on an allowed one that has gone away, and below 99.9 % parity.

mod compare;

use std::path::{Path, PathBuf};

use compare::{compare, load_reference, Diff, Mismatch};
use encroute_s57::{Chart, Geometry, LonLat};

/// Minimum share of features that must match GDAL exactly (within the tolerances).
const MIN_PARITY: f64 = 0.999;

/// Differences from GDAL that are understood: (reference file, RCID, what differs, why).
/// Empty: with the decoder and the assembly as they are, every feature of every NOAA cell
/// matches GDAL within the tolerances. A difference that appears must be investigated and
/// either fixed or entered here with its reason.
const ALLOWED: &[(&str, u32, Diff, &str)] = &[];

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Opens one cell, with its update files or without.
fn open_cell(base: &Path, updates: bool) -> Chart {
    let options = encroute_s57::OpenOptions::new().apply_updates(updates);
    encroute_s57::open_with(base, &options)
        .unwrap_or_else(|e| panic!("cannot open {}: {e}", base.display()))
}

/// The (cell, base file, reference file, apply updates) of every committed reference.
fn cases() -> Vec<(String, PathBuf, PathBuf, bool)> {
    let root = repo_root();
    let mut out = Vec::new();
    for cell in ["US4MD81M", "US5AK5QG", "US5AK5SI", "US5AK5SJ"] {
        let base = root.join(format!("tests/data/noaa/{cell}/{cell}.000"));
        for (mode, updates) in [("upd", true), ("noupd", false)] {
            let reference = root.join(format!("tests/data/gdal/{cell}.000-{mode}.jsonl"));
            if reference.exists() {
                out.push((
                    format!("{cell}.000-{mode}"),
                    base.clone(),
                    reference,
                    updates,
                ));
            }
        }
    }
    out
}

#[test]
fn every_noaa_cell_matches_gdal() {
    let cases = cases();
    assert_eq!(
        cases.len(),
        5,
        "expected 4 cells and US4MD81M without updates"
    );
    let mut total = 0usize;
    let mut total_bad = 0usize;
    let mut unexpected: Vec<String> = Vec::new();
    let mut matched_allowances = vec![false; ALLOWED.len()];
    let mut summary = Vec::new();
    for (name, base, reference, updates) in &cases {
        let (header, reference) = load_reference(reference);
        assert_eq!(
            header["features"].as_u64(),
            Some(reference.len() as u64),
            "{name}: reference header and body disagree"
        );
        let chart = open_cell(base, *updates);
        let report = compare(&chart.features, &reference);
        assert_eq!(
            report.compared,
            reference.len(),
            "{name}: features compared"
        );
        for m in &report.mismatches {
            let allowed = allowance(name, m);
            match allowed {
                Some(i) => {
                    if let Some(slot) = matched_allowances.get_mut(i) {
                        *slot = true;
                    }
                }
                None => unexpected.push(format!("{name}: {m}")),
            }
        }
        let bad = report.mismatches.len();
        let parity = 1.0 - bad as f64 / report.compared.max(1) as f64;
        summary.push(format!(
            "{name}: {} features, {bad} differ, parity {:.3} %",
            report.compared,
            parity * 100.0
        ));
        assert!(
            parity >= MIN_PARITY,
            "{name}: parity {:.3} % below {:.1} %",
            parity * 100.0,
            MIN_PARITY * 100.0
        );
        total += report.compared;
        total_bad += bad;
    }
    let parity = 1.0 - total_bad as f64 / total.max(1) as f64;
    summary.push(format!(
        "all: {total} features, {total_bad} differ, parity {:.3} %",
        parity * 100.0
    ));
    eprintln!("{}", summary.join("\n"));
    assert!(
        unexpected.is_empty(),
        "{} differences from GDAL not in ALLOWED:\n{}",
        unexpected.len(),
        unexpected.join("\n")
    );
    let stale: Vec<_> = ALLOWED
        .iter()
        .zip(&matched_allowances)
        .filter(|(_, &m)| !m)
        .map(|(a, _)| format!("{a:?}"))
        .collect();
    assert!(
        stale.is_empty(),
        "allowed differences that no longer occur: {stale:?}"
    );
}

/// Index of the [`ALLOWED`] entry that covers every difference of `m`, if any.
fn allowance(file: &str, m: &Mismatch) -> Option<usize> {
    let entries: Vec<usize> = ALLOWED
        .iter()
        .enumerate()
        .filter(|(_, (f, rcid, _, _))| *f == file && *rcid == m.rcid)
        .map(|(i, _)| i)
        .collect();
    let covered = m.diffs.iter().all(|d| {
        entries
            .iter()
            .any(|&i| ALLOWED.get(i).is_some_and(|a| a.2 == *d))
    });
    if covered {
        entries.first().copied()
    } else {
        None
    }
}

/// Signed area relative to the first vertex, square degrees (positive counter-clockwise).
fn signed_area(r: &[LonLat]) -> f64 {
    let Some(o) = r.first() else { return 0.0 };
    r.windows(2)
        .map(|w| (w[0].lon - o.lon) * (w[1].lat - o.lat) - (w[1].lon - o.lon) * (w[0].lat - o.lat))
        .sum::<f64>()
        / 2.0
}

#[test]
fn assembled_rings_are_closed_and_oriented_on_real_cells() {
    let mut holes = 0usize;
    let mut polygons = 0usize;
    for (name, base, _, updates) in cases() {
        let chart = open_cell(&base, updates);
        let geometry_problems: Vec<String> = chart
            .problems
            .iter()
            .filter(|p| p.field_name() == "FSPT" || p.field_name() == "VRPT")
            .map(ToString::to_string)
            .collect();
        assert!(
            geometry_problems.is_empty(),
            "{name}: {geometry_problems:#?}"
        );
        for f in &chart.features {
            let Geometry::Area(polys) = &f.geometry else {
                continue;
            };
            for p in polys {
                polygons += 1;
                for (i, r) in std::iter::once(&p.exterior).chain(&p.holes).enumerate() {
                    holes += usize::from(i > 0);
                    assert!(
                        r.len() >= 4,
                        "{name} RCID {}: ring of {} positions",
                        f.rcid,
                        r.len()
                    );
                    assert_eq!(
                        r.first(),
                        r.last(),
                        "{name} RCID {}: ring not closed",
                        f.rcid
                    );
                    let a = signed_area(r);
                    if i == 0 {
                        assert!(
                            a > 0.0,
                            "{name} RCID {}: exterior not counter-clockwise",
                            f.rcid
                        );
                    } else {
                        assert!(a < 0.0, "{name} RCID {}: hole not clockwise", f.rcid);
                    }
                }
            }
        }
    }
    // GDAL finds 4,770 area features (one polygon each) with 1,950 holes over the five files.
    assert_eq!((polygons, holes), (4_770, 1_950));
}

/// The comparison is not blind: the updated US4MD81M compared with GDAL's reading of the base
/// alone differs exactly where the three update files change features.
#[test]
fn comparison_detects_what_the_updates_change() {
    let root = repo_root();
    let base = root.join("tests/data/noaa/US4MD81M/US4MD81M.000");
    let (_, without) = load_reference(&root.join("tests/data/gdal/US4MD81M.000-noupd.jsonl"));
    let (_, with) = load_reference(&root.join("tests/data/gdal/US4MD81M.000-upd.jsonl"));
    let report = compare(&open_cell(&base, true).features, &without);
    // What GDAL itself sees changing between the two readings, by RCID.
    let mut changed: Vec<u32> = with
        .keys()
        .chain(without.keys())
        .copied()
        .filter(|r| match (with.get(r), without.get(r)) {
            (Some(a), Some(b)) => format!("{a:?}") != format!("{b:?}"),
            _ => true,
        })
        .collect();
    changed.sort_unstable();
    changed.dedup();
    let flagged: Vec<u32> = report.mismatches.iter().map(|m| m.rcid).collect();
    assert!(!changed.is_empty());
    assert_eq!(flagged, changed, "{:#?}", report.mismatches);
    assert!(report
        .mismatches
        .iter()
        .any(|m| m.diffs.contains(&Diff::Extra)));
}
