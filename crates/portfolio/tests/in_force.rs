//! One cell per name: a portfolio holding the same cell in two folders keeps only the newest
//! copy in force (edition, then update, then issue date; of identical copies the first found),
//! from a fresh index and from the cache alike, and follows the files when they change. And a
//! catalogue that sits in its cell's own folder loads the cell beside it.
//!
//! The portfolios are made of real NOAA cells copied into temporary folders: a copy without
//! the updates that another copy has, and copies whose DSID edition or issue date is rewritten
//! in place (the same number of characters, so the file stays valid ISO 8211).

use std::path::{Path, PathBuf};

use encroute_portfolio::{CacheLocation, Error, Portfolio, PortfolioOptions};
use encroute_s57::{LonLat, OpenOptions, Severity};

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(path)
}

fn no_cache() -> PortfolioOptions {
    PortfolioOptions {
        cache: CacheLocation::Off,
        ..Default::default()
    }
}

/// Options keeping the index cache in `dir`.
fn cached_in(dir: &Path) -> PortfolioOptions {
    PortfolioOptions {
        cache: CacheLocation::Dir(dir.to_path_buf()),
        ..Default::default()
    }
}

/// Copies the files of the real cell folder `from` (the base, and the updates when
/// `updates`) into `to/<cell>/`.
fn copy_cell(from: &str, to: &Path, updates: bool) -> PathBuf {
    let src = data(from);
    let name = src.file_name().unwrap().to_owned();
    let dir = to.join(&name);
    std::fs::create_dir_all(&dir).unwrap();
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "000" || (updates && ext.len() == 3 && ext.bytes().all(|b| b.is_ascii_digit())) {
            std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
        }
    }
    dir.join(format!("{}.000", name.to_string_lossy()))
}

/// Rewrites the DSID of the base cell `base` in place: EDTN to `edition` and/or ISDT to
/// `issued`, each of the same length as before.
fn rewrite_dsid(base: &Path, edition: Option<&str>, issued: Option<&str>) {
    let mut bytes = std::fs::read(base).unwrap();
    let dsnm = format!("{}\x1f", base.file_name().unwrap().to_string_lossy());
    let at = bytes
        .windows(dsnm.len())
        .position(|w| w == dsnm.as_bytes())
        .expect("the DSID names the cell");
    // DSNM, then EDTN and UPDN (variable, ended by 0x1F), then UADT and ISDT (8 characters).
    let edtn = at + dsnm.len();
    let edtn_end = edtn + bytes[edtn..].iter().position(|&b| b == 0x1f).unwrap();
    let updn_end = edtn_end
        + 1
        + bytes[edtn_end + 1..]
            .iter()
            .position(|&b| b == 0x1f)
            .unwrap();
    let isdt = updn_end + 1 + 8;
    if let Some(e) = edition {
        assert_eq!(e.len(), edtn_end - edtn);
        bytes[edtn..edtn_end].copy_from_slice(e.as_bytes());
    }
    if let Some(d) = issued {
        assert_eq!(d.len(), 8);
        bytes[isdt..isdt + 8].copy_from_slice(d.as_bytes());
    }
    std::fs::write(base, bytes).unwrap();
}

/// The in-force cell of `name`, if any.
fn in_force<'p>(p: &'p Portfolio, name: &str) -> Option<&'p encroute_portfolio::IndexedCell> {
    p.cells().iter().find(|c| c.info.name == name)
}

/// Two folders, `a` found first, `b` second: in `a` US4MD81M without its updates, US5AK5SI,
/// US5AK5SJ and US5AK5QG as NOAA issued them; in `b` US4MD81M with its three updates,
/// US5AK5SI identical, US5AK5SJ rewritten to edition 2 and US5AK5QG reissued a month later.
fn two_folders(root: &Path) -> (PathBuf, PathBuf) {
    let (a, b) = (root.join("a"), root.join("b"));
    copy_cell("noaa/US4MD81M", &a, false);
    copy_cell("noaa/US4MD81M", &b, true);
    for cell in ["US5AK5SI", "US5AK5SJ", "US5AK5QG"] {
        copy_cell(&format!("noaa/{cell}"), &a, true);
        copy_cell(&format!("noaa/{cell}"), &b, true);
    }
    rewrite_dsid(&b.join("US5AK5SJ/US5AK5SJ.000"), Some("2"), None);
    rewrite_dsid(&b.join("US5AK5QG/US5AK5QG.000"), None, Some("20241104"));
    (a, b)
}

/// The newest copies are in force, the others superseded with a warning naming both.
fn check_two_folders(p: &Portfolio, a: &Path, b: &Path) {
    assert_eq!(p.cells().len(), 4);
    assert_eq!(p.superseded().len(), 4);
    assert_eq!(p.stats().superseded, 4);
    assert_eq!(p.stats().cached + p.stats().summarised, 8);
    let md = in_force(p, "US4MD81M").unwrap();
    assert_eq!(md.info.path, b.join("US4MD81M/US4MD81M.000"));
    assert_eq!((md.info.edition, md.info.update), (31, 3));
    assert_eq!(
        in_force(p, "US5AK5SJ").unwrap().info.path,
        b.join("US5AK5SJ/US5AK5SJ.000")
    );
    assert_eq!(in_force(p, "US5AK5SJ").unwrap().info.edition, 2);
    assert_eq!(
        in_force(p, "US5AK5QG").unwrap().info.path,
        b.join("US5AK5QG/US5AK5QG.000")
    );
    // Identical copies: the first found.
    assert_eq!(
        in_force(p, "US5AK5SI").unwrap().info.path,
        a.join("US5AK5SI/US5AK5SI.000")
    );
    let left_out: Vec<(String, PathBuf, PathBuf, u32, u32)> = p
        .superseded()
        .iter()
        .map(|s| {
            (
                s.cell.info.name.clone(),
                s.cell.info.path.clone(),
                s.by.clone(),
                s.version.update,
                s.by_version.update,
            )
        })
        .collect();
    let copy = |dir: &Path, c: &str| dir.join(format!("{c}/{c}.000"));
    assert_eq!(
        left_out,
        [
            (
                "US4MD81M".into(),
                copy(a, "US4MD81M"),
                copy(b, "US4MD81M"),
                0,
                3
            ),
            (
                "US5AK5QG".into(),
                copy(a, "US5AK5QG"),
                copy(b, "US5AK5QG"),
                0,
                0
            ),
            (
                "US5AK5SJ".into(),
                copy(a, "US5AK5SJ"),
                copy(b, "US5AK5SJ"),
                0,
                0
            ),
            (
                "US5AK5SI".into(),
                copy(b, "US5AK5SI"),
                copy(a, "US5AK5SI"),
                0,
                0
            ),
        ]
    );
    for s in p.superseded() {
        let warning = p
            .problems()
            .iter()
            .find(|q| q.severity == Severity::Warning && q.file == s.cell.info.path)
            .unwrap_or_else(|| panic!("no warning on {}", s.cell.info.path.display()));
        assert!(
            warning.message.contains(&s.by.display().to_string())
                && warning.message.contains("this copy is left out")
                && warning
                    .message
                    .contains(&format!("edition {}", s.version.edition))
                && warning
                    .message
                    .contains(&format!("edition {}", s.by_version.edition)),
            "{warning}"
        );
    }
    let md_warning = p
        .problems()
        .iter()
        .find(|q| q.file == copy(a, "US4MD81M"))
        .unwrap();
    assert!(
        md_warning
            .message
            .contains("(edition 31, update 0) is superseded by the copy at")
            && md_warning.message.contains("(edition 31, update 3)"),
        "{md_warning}"
    );
    let qg_warning = p
        .problems()
        .iter()
        .find(|q| q.file == copy(a, "US5AK5QG"))
        .unwrap();
    assert!(
        qg_warning.message.contains("issued 2024-10-03")
            && qg_warning.message.contains("issued 2024-11-04"),
        "{qg_warning}"
    );
    // In Chesapeake Bay the updated copy governs, and only it is selected.
    let here = LonLat::new(-76.37, 38.99);
    assert_eq!(
        p.cells()[p.governing(here).unwrap()].info.path,
        copy(b, "US4MD81M")
    );
    let around = p.select(&encroute_s57::BBox::around(here).grow(0.05));
    assert_eq!(around.len(), 1);
    assert_eq!(p.cells()[around[0]].info.path, copy(b, "US4MD81M"));
}

#[test]
fn the_newest_copy_of_a_cell_is_in_force_fresh_and_from_the_cache() {
    let root = tempfile::tempdir().unwrap();
    let (a, b) = two_folders(root.path());
    let cache = tempfile::tempdir().unwrap();
    let options = cached_in(cache.path());
    let first = Portfolio::open(&[root.path()], &options).unwrap();
    assert_eq!(first.stats().summarised, 8);
    check_two_folders(&first, &a, &b);
    let second = Portfolio::open(&[root.path()], &options).unwrap();
    assert_eq!(second.stats().cached, 8);
    check_two_folders(&second, &a, &b);
    // The folders given one by one, the later first: the same copies win, but of the
    // identical ones the first found is now b's.
    let swapped = Portfolio::open(&[&b, &a], &no_cache()).unwrap();
    assert_eq!(swapped.cells().len(), 4);
    assert_eq!(
        in_force(&swapped, "US5AK5SI").unwrap().info.path,
        b.join("US5AK5SI/US5AK5SI.000")
    );
    assert_eq!(
        in_force(&swapped, "US4MD81M").unwrap().info.path,
        b.join("US4MD81M/US4MD81M.000")
    );
}

#[test]
fn the_copy_in_force_follows_the_files_not_the_cache() {
    let root = tempfile::tempdir().unwrap();
    let (a, b) = two_folders(root.path());
    let cache = tempfile::tempdir().unwrap();
    let options = cached_in(cache.path());
    let before = Portfolio::open(&[root.path()], &options).unwrap();
    assert_eq!(
        in_force(&before, "US4MD81M").unwrap().info.path,
        b.join("US4MD81M/US4MD81M.000")
    );
    // b's updates removed: the two copies are identical now, and a's, found first, is used.
    for n in 1..=3 {
        std::fs::remove_file(b.join(format!("US4MD81M/US4MD81M.00{n}"))).unwrap();
    }
    let identical = Portfolio::open(&[root.path()], &options).unwrap();
    assert_eq!(identical.stats().summarised, 1);
    assert_eq!(identical.stats().cached, 7);
    assert_eq!(
        in_force(&identical, "US4MD81M").unwrap().info.path,
        a.join("US4MD81M/US4MD81M.000")
    );
    assert_eq!(identical.superseded().len(), 4);
    // The newer copy removed altogether: the old one is in force, from the cache, and nothing
    // is superseded any more.
    std::fs::remove_dir_all(&b).unwrap();
    let alone = Portfolio::open(&[root.path()], &options).unwrap();
    assert_eq!(alone.stats().cached, 4);
    assert_eq!(alone.cells().len(), 4);
    assert!(alone.superseded().is_empty());
    assert!(alone
        .problems()
        .iter()
        .all(|q| !q.message.contains("superseded") && !q.message.contains("left out")));
    assert_eq!(
        in_force(&alone, "US5AK5SJ").unwrap().info.edition,
        1,
        "a's own edition"
    );
}

#[test]
fn the_chart_of_a_portfolio_holds_the_cells_in_force_only() {
    let root = tempfile::tempdir().unwrap();
    let (_, b) = two_folders(root.path());
    copy_cell(
        "noaa-great-lakes/ENC_ROOT/US4NY24M",
        &root.path().join("c"),
        true,
    );
    let p = Portfolio::open(&[root.path()], &no_cache()).unwrap();
    assert_eq!(p.cancelled().len(), 1);
    let chart = p.chart().unwrap();
    let infos: Vec<_> = p.cells().iter().map(|c| c.info.clone()).collect();
    assert_eq!(chart.cells, infos);
    // The updated copy of US4MD81M, decoded as it would be alone.
    let alone = encroute_s57::open_any(&[b.join("US4MD81M/US4MD81M.000")], &OpenOptions::default())
        .unwrap();
    let md = chart
        .cells
        .iter()
        .position(|c| c.name == "US4MD81M")
        .unwrap();
    assert_eq!(
        chart.features.iter().filter(|f| f.cell == md).count(),
        alone.features.len()
    );
    // The warnings of the copies left out are the chart's too.
    for s in p.superseded() {
        assert!(chart
            .problems
            .iter()
            .any(|q| q.file == s.cell.info.path && q.message.contains("left out")));
    }
    assert!(chart.problems.iter().any(|q| q
        .message
        .contains("the cell US4NY24M is cancelled by this update")));
}

#[test]
fn a_cancellation_newer_than_another_copy_leaves_the_cell_out() {
    let root = tempfile::tempdir().unwrap();
    // c: US4NY24M as issued; d: with the update that cancels it.
    copy_cell(
        "noaa-great-lakes/ENC_ROOT/US4NY24M",
        &root.path().join("c"),
        false,
    );
    copy_cell(
        "noaa-great-lakes/ENC_ROOT/US4NY24M",
        &root.path().join("d"),
        true,
    );
    copy_cell("noaa/US5AK5SI", &root.path().join("d"), false);
    let p = Portfolio::open(&[root.path()], &no_cache()).unwrap();
    let names: Vec<&str> = p.cells().iter().map(|c| c.info.name.as_str()).collect();
    assert_eq!(names, ["US5AK5SI"]);
    assert_eq!(p.cancelled().len(), 1);
    assert_eq!(
        p.cancelled()[0].cell.info.path,
        root.path().join("d/US4NY24M/US4NY24M.000")
    );
    let old = &p.superseded()[0];
    assert_eq!(p.superseded().len(), 1);
    assert_eq!(
        old.cell.info.path,
        root.path().join("c/US4NY24M/US4NY24M.000")
    );
    assert!(old.by_version.cancelled);
    assert_eq!(
        old.by_version.to_string(),
        "edition 13, cancelled by update 1"
    );
    // Both copies alone: nothing is in force, and the error says why.
    let only = Portfolio::open(
        &[root.path().join("c"), root.path().join("d/US4NY24M")],
        &no_cache(),
    )
    .unwrap_err();
    match only {
        Error::Empty { reason, .. } => assert!(
            reason.contains("every cell found (2) is cancelled") && reason.contains("older copy"),
            "{reason}"
        ),
        other => panic!("{other}"),
    }
}

#[test]
fn a_catalogue_in_its_cells_folder_loads_the_cell_beside_it() {
    // NOAA's download of US5BOSCD with its CATALOG.031 moved into the cell's folder: the
    // catalogue's paths (US5BOSCD\US5BOSCD.000, .001–.005) do not resolve from there.
    let folder = data("noaa-cells/US5BOSCD");
    for given in [folder.clone(), folder.join("CATALOG.031")] {
        let p = Portfolio::open(&[&given], &no_cache()).unwrap();
        assert_eq!(p.cells().len(), 1, "{}", given.display());
        let cell = &p.cells()[0];
        assert_eq!(cell.info.path, folder.join("US5BOSCD.000"));
        assert_eq!((cell.info.edition, cell.info.update), (4, 5));
        let listing = cell
            .source
            .listing
            .as_ref()
            .expect("listed by the catalogue");
        assert_eq!(listing.catalog, folder.join("CATALOG.031"));
        assert_eq!(listing.updates.len(), 5);
        let beside: Vec<String> = p
            .problems()
            .iter()
            .filter(|q| q.message.contains("beside the catalogue"))
            .map(ToString::to_string)
            .collect();
        assert_eq!(
            beside,
            [format!(
                "{}, CATD RCID 4, field FILE: the base cell \"US5BOSCD\\\\US5BOSCD.000\" is not where the catalogue's path puts it but beside the catalogue: {} is loaded, with the 5 listed update files beside it",
                folder.join("CATALOG.031").display(),
                folder.join("US5BOSCD.000").display()
            )]
        );
        // Neither "not loaded" nor "missing" for a cell that is loaded.
        let contradicts = |m: &str| {
            m.contains("not loaded")
                || m.contains("opened by name")
                || (m.contains("missing") && m.contains("US5BOSCD.0"))
        };
        assert!(
            p.problems().iter().all(|q| !contradicts(&q.message)),
            "{:#?}",
            p.problems()
        );
        assert!(p.problems().iter().all(|q| q.severity == Severity::Warning));
    }
}

#[test]
fn a_catalogue_that_appears_beside_a_cached_cell_is_checked() {
    // US5BOSDC first without its catalogue (opened by name, no CRC), then with a catalogue
    // whose CRC for the base cell is wrong: the same cell files, but the summary must be
    // made again to report the mismatch.
    let root = tempfile::tempdir().unwrap();
    let base = copy_cell("noaa-cells/US5BOSDC", root.path(), false);
    let dir = base.parent().unwrap().to_path_buf();
    let cache = tempfile::tempdir().unwrap();
    let options = cached_in(cache.path());
    let by_name = Portfolio::open(&[&dir], &options).unwrap();
    assert_eq!(by_name.stats().summarised, 1);
    assert!(by_name.problems().iter().all(|q| q.field_name() != "CRCS"));
    let mut catalogue = std::fs::read(data("noaa-cells/US5BOSDC/CATALOG.031")).unwrap();
    let crc = format!("{:08X}", crc32(&std::fs::read(&base).unwrap()));
    let at = catalogue
        .windows(8)
        .position(|w| w == crc.as_bytes())
        .expect("the catalogue gives the base cell's CRC");
    catalogue[at..at + 8].copy_from_slice(b"00000000");
    std::fs::write(dir.join("CATALOG.031"), catalogue).unwrap();
    let listed = Portfolio::open(&[&dir], &options).unwrap();
    assert_eq!(listed.stats().summarised, 1, "not the by-name summary");
    assert!(
        listed
            .problems()
            .iter()
            .any(|q| q.severity == Severity::Error
                && q.field_name() == "CRCS"
                && q.message.contains("says 00000000")),
        "{:#?}",
        listed.problems()
    );
    let again = Portfolio::open(&[&dir], &options).unwrap();
    assert_eq!(again.stats().cached, 1);
    assert_eq!(again.problems(), listed.problems());
}

/// CRC-32 (IEEE), as catalogues give it.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A new edition copied over the old one with the same size and modification time (a copy
/// that keeps times, a clock reset) was once taken from the cache as the old edition.
#[test]
fn a_new_edition_with_the_same_size_and_time_is_read_again_not_taken_from_the_cache() {
    let root = tempfile::tempdir().unwrap();
    let cache = tempfile::tempdir().unwrap();
    let base = copy_cell("noaa/US5AK5SJ", root.path(), false);
    let opened = |expect: u32| {
        let p = Portfolio::open(&[root.path()], &cached_in(cache.path())).unwrap();
        let cell = in_force(&p, "US5AK5SJ").unwrap();
        assert_eq!(cell.info.edition, expect);
    };
    let before = std::fs::read(&base).unwrap();
    let edition = in_force(
        &Portfolio::open(&[root.path()], &no_cache()).unwrap(),
        "US5AK5SJ",
    )
    .unwrap()
    .info
    .edition;
    opened(edition);
    let (len, when) = {
        let m = std::fs::metadata(&base).unwrap();
        (m.len(), m.modified().unwrap())
    };
    let new = if edition == 7 { "8" } else { "7" };
    assert_eq!(
        edition.to_string().len(),
        1,
        "a one-digit edition to rewrite in place"
    );
    rewrite_dsid(&base, Some(new), None);
    std::fs::File::options()
        .write(true)
        .open(&base)
        .unwrap()
        .set_modified(when)
        .unwrap();
    let m = std::fs::metadata(&base).unwrap();
    assert_eq!((m.len(), m.modified().unwrap()), (len, when));
    assert_ne!(std::fs::read(&base).unwrap(), before);
    opened(new.parse().unwrap());
}
