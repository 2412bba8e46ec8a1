//! Discover, then load: symbolic links followed without looping, cells listed without being
//! read, and the summaries of the Great Lakes exchange set equal to what a full decode gives.
//!
//! The Great Lakes test prints how long summarising and loading its 124 cells take:
//! `cargo test -p encroute-s57 --test discover -- --nocapture`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use encroute_s57::{
    discover, load, open_any, par_load, summarise, CellSource, Chart, OpenOptions, Problem,
    Severity,
};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(rel)
}

/// Copies the files of `from` (one level, as a NOAA cell folder is) into `to`.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// `problems` is `all` with some left out, in the same order.
fn is_subsequence(problems: &[Problem], all: &[Problem]) -> bool {
    let mut rest = all.iter();
    problems.iter().all(|p| rest.any(|q| q == p))
}

#[cfg(unix)]
mod links {
    use super::*;
    use std::os::unix::fs::symlink;

    /// `store/` holds copies of two NOAA cell folders; `links/` links to them.
    fn linked_cells() -> (tempfile::TempDir, PathBuf, PathBuf) {
        let tmp = tempfile::tempdir().unwrap();
        let (store, links) = (tmp.path().join("store"), tmp.path().join("links"));
        for name in ["US5AK5SI", "US5AK5SJ"] {
            copy_dir(&data("noaa").join(name), &store.join(name));
        }
        std::fs::create_dir_all(&links).unwrap();
        symlink(store.join("US5AK5SI"), links.join("SI")).unwrap();
        symlink(store.join("US5AK5SJ"), links.join("SJ")).unwrap();
        (tmp, store, links)
    }

    #[test]
    fn a_directory_of_linked_cell_folders_opens_every_cell() {
        let (_tmp, store, links) = linked_cells();
        let options = OpenOptions::default();
        let chart = open_any(&[&links], &options).unwrap();
        let names: Vec<&str> = chart.cells.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["US5AK5SI", "US5AK5SJ"]);
        assert_eq!(chart.cells[0].path, links.join("SI").join("US5AK5SI.000"));
        for i in 0..2 {
            assert!(chart.features.iter().any(|f| f.cell == i));
        }
        // The cells are the ones opened directly.
        let direct = open_any(
            &[
                store.join("US5AK5SI/US5AK5SI.000"),
                store.join("US5AK5SJ/US5AK5SJ.000"),
            ],
            &options,
        )
        .unwrap();
        assert_eq!(chart.features, direct.features);
        // Reached twice, directly and through a link: loaded once.
        let twice = open_any(&[&store.join("US5AK5SI/US5AK5SI.000"), &links], &options).unwrap();
        assert_eq!(twice.cells.len(), 2);
        assert_eq!(twice.cells[0].path, store.join("US5AK5SI/US5AK5SI.000"));
        assert_eq!(twice.cells[1].name, "US5AK5SJ");
        // A link to a base cell file is followed too.
        let files = tempfile::tempdir().unwrap();
        symlink(
            store.join("US5AK5SJ/US5AK5SJ.000"),
            files.path().join("US5AK5SJ.000"),
        )
        .unwrap();
        let found = discover(&[files.path()], &options).unwrap();
        assert_eq!(found.cells().len(), 1);
        assert_eq!(found.cells()[0].name, "US5AK5SJ");
    }

    #[test]
    fn link_loops_end_with_one_warning_each() {
        let (tmp, store, links) = linked_cells();
        // A link to its own parent, one to the root of the walk, and one to a folder
        // already walked through another link ("SI" sorts before "again").
        symlink(&links, links.join("SI").join("back")).unwrap();
        symlink(tmp.path(), links.join("SJ").join("top")).unwrap();
        symlink(store.join("US5AK5SI"), links.join("again")).unwrap();
        let options = OpenOptions::default();
        let chart = open_any(&[&links], &options).unwrap();
        assert_eq!(chart.cells.len(), 2, "each cell once");
        let skipped = |what: &str| -> Vec<PathBuf> {
            chart
                .problems
                .iter()
                .filter(|p| p.message.contains(what))
                .map(|p| {
                    assert_eq!(p.severity, Severity::Warning);
                    let target = p.file.canonicalize().unwrap();
                    assert!(
                        p.message.contains(&target.display().to_string()),
                        "{}",
                        p.message
                    );
                    p.file.clone()
                })
                .collect()
        };
        // The links in the order met, each named with where it points.
        assert_eq!(
            skipped("the symbolic link points to"),
            [links.join("SI").join("back"), links.join("again")]
        );
        // Through `top` the walk reaches the root again, and the cell folders by their
        // own names: each is skipped once.
        let top = links.join("SJ").join("top");
        assert_eq!(
            skipped("already searched by another path"),
            [
                top.join("links"),
                top.join("store").join("US5AK5SI"),
                top.join("store").join("US5AK5SJ"),
            ]
        );
        // Discovery reports the same, once each.
        let found = discover(&[&links], &options).unwrap();
        assert_eq!(
            found
                .problems()
                .iter()
                .filter(|p| p.message.contains("already searched"))
                .count(),
            5
        );
    }
}

#[test]
fn discovery_reads_no_cell_file() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("XX000001.000"), b"not a cell").unwrap();
    std::fs::write(tmp.path().join("XX000001.001"), b"not an update").unwrap();
    let options = OpenOptions::default();
    let found = discover(&[tmp.path()], &options).unwrap();
    let source = &found.cells()[0];
    assert_eq!(source.name, "XX000001");
    assert_eq!(source.updates, [tmp.path().join("XX000001.001")]);
    assert_eq!(source.listing, None);
    let files: Vec<&Path> = source.files().collect();
    assert_eq!(
        files,
        [
            tmp.path().join("XX000001.000"),
            tmp.path().join("XX000001.001")
        ]
    );
    assert_eq!(found.problems().len(), 1, "{:?}", found.problems());
    assert!(found.problems()[0].message.contains("no CATALOG.031"));
    // Reading it is what fails, and names the file.
    let err = load(source, &options).unwrap_err();
    assert!(err.to_string().contains("XX000001.000"), "{err}");
    assert!(summarise(source, &options).is_err());
    // No updates asked for: none listed.
    let found = discover(&[tmp.path()], &options.clone().apply_updates(false)).unwrap();
    assert!(found.cells()[0].updates.is_empty());
}

#[test]
fn an_exchange_set_lists_each_cell_with_its_catalogue_entries() {
    let root = data("iho-s58/AA500006/ENC_ROOT");
    let options = OpenOptions::default();
    let found = discover(&[&root], &options).unwrap();
    assert_eq!(found.cells().len(), 1);
    let source = &found.cells()[0];
    let listing = source.listing.as_ref().unwrap();
    assert_eq!(listing.catalog, root.join("CATALOG.031"));
    assert_eq!(listing.base.cell_file(), Some(("AA500006", 0)));
    let numbers: Vec<u32> = listing
        .updates
        .iter()
        .filter_map(|e| e.cell_file().map(|(_, n)| n))
        .collect();
    assert_eq!(numbers, [1, 2]);
    assert_eq!(source.updates.len(), 2);
    let chart = load(source, &options).unwrap();
    assert_eq!(chart.cells.len(), 1);
    assert_eq!(chart.cells[0].update, 2);
    assert_eq!(
        found.open(&options).unwrap(),
        open_any(&[&root], &options).unwrap()
    );
    // A source built by hand loads the same cell.
    let by_hand = CellSource::by_name(&source.base, source.updates.clone());
    assert_eq!(load(&by_hand, &options).unwrap().features, chart.features);
}

#[test]
fn great_lakes_summaries_equal_full_decodes() {
    let root = data("noaa-great-lakes/ENC_ROOT");
    let options = OpenOptions::default();
    let found = discover(&[&root], &options).unwrap();
    let sources = found.cells();
    assert_eq!(sources.len(), 124);
    let updates: usize = sources.iter().map(|s| s.updates.len()).sum();
    assert_eq!(updates, 37);
    assert!(sources.iter().all(|s| s.listing.is_some()));

    let start = Instant::now();
    let summaries: Vec<_> = sources
        .iter()
        .map(|s| summarise(s, &options).unwrap())
        .collect();
    let summarised = start.elapsed();
    let start = Instant::now();
    let charts: Vec<Chart> = sources.iter().map(|s| load(s, &options).unwrap()).collect();
    let loaded = start.elapsed();
    println!(
        "124 Great Lakes cells, one thread: summarise {:.3} s, load {:.3} s ({:.1}x)",
        summarised.as_secs_f64(),
        loaded.as_secs_f64(),
        loaded.as_secs_f64() / summarised.as_secs_f64()
    );

    for (summary, chart) in summaries.iter().zip(&charts) {
        assert_eq!(chart.cells.len(), 1);
        assert_eq!(summary.info, chart.cells[0], "{}", summary.info.name);
        assert!(
            is_subsequence(&summary.problems, &chart.problems),
            "{}",
            summary.info.name
        );
    }
    assert!(summaries.iter().all(|s| !s.info.coverage.is_empty()));

    // In parallel: the same charts, in order; merged, what open_any gives.
    let parallel: Vec<Chart> = par_load(sources, &options)
        .into_iter()
        .map(Result::unwrap)
        .collect();
    assert_eq!(parallel, charts);
    let mut merged = Chart::default();
    for c in charts {
        merged.append(c);
    }
    let all = open_any(&[&root], &options).unwrap();
    assert_eq!(all.cells, merged.cells);
    assert_eq!(all.features, merged.features);
    assert!(is_subsequence(found.problems(), &all.problems));
}

/// Five 1:80,000 cells of the Great Lakes set are cancelled by an update whose DSID EDTN is 0
/// (NOAA re-schemed them into 1:90,000 cells such as US4NY2GH and US4NY2GI, as README.TXT and
/// CATALOG.031 say): each summary says so, typed, and the problem is a warning on that file's
/// DSID EDTN. `load` still gives the cell's data as the updates before it left it.
#[test]
fn great_lakes_cancellations_are_typed_warnings() {
    let root = data("noaa-great-lakes/ENC_ROOT");
    let options = OpenOptions::default();
    let found = discover(&[&root], &options).unwrap();
    let mut cancelled = Vec::new();
    for source in found.cells() {
        let summary = summarise(source, &options).unwrap();
        let edtn: Vec<&Problem> = summary
            .problems
            .iter()
            .filter(|p| p.field_name() == "EDTN")
            .collect();
        let Some(c) = &summary.cancelled else {
            assert!(edtn.is_empty(), "{}: {edtn:?}", source.name);
            continue;
        };
        let file = c.file.file_name().unwrap().to_string_lossy().into_owned();
        assert_eq!(file, format!("{}.{:03}", source.name, c.update));
        assert_eq!(source.updates.last(), Some(&c.file), "the last update");
        assert_eq!(c.issue_date.len(), 8, "{c:?}");
        // The cell as the updates before the cancellation left it.
        assert_eq!(summary.info.update, c.update - 1, "{}", source.name);
        assert_eq!(summary.info.updates.len() as u32, c.update - 1);
        assert_eq!(edtn.len(), 1, "{}: {edtn:?}", source.name);
        let p = edtn[0];
        assert_eq!(
            (p.severity, p.file.as_path(), p.record_name().as_str()),
            (Severity::Warning, c.file.as_path(), "DSID")
        );
        let issued = format!(
            "{}-{}-{}",
            &c.issue_date[..4],
            &c.issue_date[4..6],
            &c.issue_date[6..]
        );
        assert_eq!(
            p.message,
            format!(
                "the cell {} is cancelled by this update (EDTN 0, issued {issued}): its data is withdrawn and an ECDIS deletes it",
                source.name
            )
        );
        assert!(
            summary
                .problems
                .iter()
                .all(|p| p.severity < Severity::Error),
            "{}: {:?}",
            source.name,
            summary.problems
        );
        let chart = load(source, &options).unwrap();
        assert_eq!(chart.cells, std::slice::from_ref(&summary.info));
        assert!(!chart.features.is_empty());
        assert!(chart.problems.contains(p));
        cancelled.push((source.name.clone(), c.update));
    }
    let names = |v: &[(&str, u32)]| -> Vec<(String, u32)> {
        v.iter().map(|(n, u)| ((*n).to_owned(), *u)).collect()
    };
    assert_eq!(
        cancelled,
        names(&[
            ("US4NY20M", 2),
            ("US4NY22M", 1),
            ("US4NY23M", 1),
            ("US4NY24M", 1),
            ("US4NY26M", 3),
        ])
    );
}
