//! End-to-end tests of `plan` on a portfolio: `plan route DIR` without `--cell` or `--bbox`
//! chooses the cells the route needs in a directory of several regions, and `plan info DIR`
//! keeps its index in a cache that notices changed and new files. The facade's portfolio
//! routes are tested in the repository's `tests/portfolio.rs`.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

use common::{repo, workspace_root};

/// The Great Lakes exchange set: 124 cells of bands 4–6.
const LAKES: &str = "tests/data/noaa-great-lakes/ENC_ROOT";

/// Runs `plan` in the repository with its own index cache directory; must succeed.
fn plan_ok(cache: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(args)
        .env("ENCROUTE_CACHE_DIR", cache)
        .current_dir(workspace_root())
        .output()
        .expect("the plan binary runs");
    assert!(
        out.status.success(),
        "plan {args:?} failed ({:?}): {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

#[test]
fn a_directory_of_several_regions_just_works() {
    let cache = tempfile::tempdir().unwrap();
    // The Maryland and Alaska cells lie 5,000 km apart: the route picks Maryland's.
    let out = plan_ok(
        cache.path(),
        &[
            "route",
            "tests/data/noaa",
            "--from",
            "38.990,-76.370",
            "--to",
            "38.410,-76.349",
            "--draft",
            "2.5",
            "--json",
            "-q",
        ],
    );
    let doc = json(&out);
    assert_eq!(doc["portfolio"]["cells_indexed"], 4);
    assert_eq!(doc["portfolio"]["cells_used"], 1);
    let d = doc["distance_nm"].as_f64().unwrap();
    assert!((34.8..37.5).contains(&d), "{d} NM");
    assert_eq!(doc["potential_hazards"], 0);
}

#[test]
fn the_index_is_cached_and_noticed_when_stale() {
    let cache = tempfile::tempdir().unwrap();
    let first = json(&plan_ok(cache.path(), &["info", LAKES, "--json", "-q"]));
    // 124 cells, 5 of them cancelled by NOAA (an update with EDTN 0).
    assert_eq!(first["cells"].as_array().unwrap().len(), 119);
    assert_eq!(first["cancelled"].as_array().unwrap().len(), 5);
    assert_eq!(first["index"]["summarised"], 124);
    let bands: Vec<u64> = first["bands"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["cells"].as_u64().unwrap())
        .collect();
    assert_eq!(bands, [26, 92, 1]);
    let second = json(&plan_ok(cache.path(), &["info", LAKES, "--json", "-q"]));
    assert_eq!(second["index"]["cached"], 124);
    assert_eq!(second["index"]["summarised"], 0);
    assert_eq!(first["cells"], second["cells"]);
}

#[test]
fn a_changed_or_new_file_is_indexed_again() {
    let cache = tempfile::tempdir().unwrap();
    let root = tempfile::tempdir().unwrap();
    for cell in ["US5AK5SI", "US5AK5SJ"] {
        let dir = root.path().join(cell);
        std::fs::create_dir(&dir).unwrap();
        let name = format!("{cell}.000");
        std::fs::copy(
            repo(&format!("tests/data/noaa/{cell}/{name}")),
            dir.join(&name),
        )
        .unwrap();
    }
    let dir = root.path().to_str().unwrap();
    let index = |args: &[&str]| json(&plan_ok(cache.path(), args))["index"].clone();
    assert_eq!(index(&["info", dir, "--json", "-q"])["summarised"], 2);
    assert_eq!(index(&["info", dir, "--json", "-q"])["cached"], 2);
    // A new modification time on one cell: that cell alone is read again.
    let file = std::fs::File::options()
        .write(true)
        .open(root.path().join("US5AK5SI/US5AK5SI.000"))
        .unwrap();
    file.set_modified(std::time::SystemTime::now() + std::time::Duration::from_secs(5))
        .unwrap();
    let again = index(&["info", dir, "--json", "-q"]);
    assert_eq!(
        (again["cached"].as_u64(), again["summarised"].as_u64()),
        (Some(1), Some(1))
    );
    // A new cell is indexed, the others come from the cache.
    let qg = root.path().join("US5AK5QG");
    std::fs::create_dir(&qg).unwrap();
    std::fs::copy(
        repo("tests/data/noaa/US5AK5QG/US5AK5QG.000"),
        qg.join("US5AK5QG.000"),
    )
    .unwrap();
    let more = index(&["info", dir, "--json", "-q"]);
    assert_eq!(
        (more["cached"].as_u64(), more["summarised"].as_u64()),
        (Some(2), Some(1))
    );
}

/// Copies the real cell folder `from` (its base, and its updates when `updates`) into
/// `to/<cell>/`; returns the base cell's new path.
fn copy_cell(from: &str, to: &Path, updates: bool) -> std::path::PathBuf {
    let src = repo(from);
    let name = src.file_name().unwrap().to_string_lossy().into_owned();
    let dir = to.join(&name);
    std::fs::create_dir_all(&dir).unwrap();
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "000" || (updates && ext.len() == 3 && ext.bytes().all(|b| b.is_ascii_digit())) {
            std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
        }
    }
    dir.join(format!("{name}.000"))
}

/// US4MD81M twice under `root`: in `a` as issued, its DSID rewritten to the edition before
/// (30); in `b` edition 31 with its three updates. Gives (older, newer).
fn two_copies(root: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let older = copy_cell("tests/data/noaa/US4MD81M", &root.join("a"), false);
    let newer = copy_cell("tests/data/noaa/US4MD81M", &root.join("b"), true);
    let mut bytes = std::fs::read(&older).unwrap();
    let edtn = b"US4MD81M.000\x1f31\x1f";
    let at = bytes
        .windows(edtn.len())
        .position(|w| w == edtn)
        .expect("the DSID names the cell and its edition");
    bytes[at + 13..at + 15].copy_from_slice(b"30");
    std::fs::write(&older, bytes).unwrap();
    (older, newer)
}

/// The commands that decode the charts whole (a fixed cell size, the grid, the features, the
/// check) read the cells in force too: of two copies the newer, and no cancelled cell.
#[test]
fn fixed_cell_commands_read_the_cells_in_force_only() {
    let cache = tempfile::tempdir().unwrap();
    let root = tempfile::tempdir().unwrap();
    let (_, newer) = two_copies(root.path());
    let (dir, alone) = (
        root.path().to_str().unwrap(),
        newer.parent().unwrap().to_str().unwrap(),
    );
    let route = |charts: &str| {
        let out = plan_ok(
            cache.path(),
            &[
                "route",
                charts,
                "--from",
                "38.990,-76.370",
                "--to",
                "38.410,-76.349",
                "--draft",
                "2.5",
                "--cell",
                "100",
                "--json",
            ],
        );
        let stderr = String::from_utf8(out.stderr.clone()).unwrap();
        (json(&out), stderr)
    };
    let ((both, warned), (one, _)) = (route(dir), route(alone));
    assert_eq!(both["waypoints"], one["waypoints"]);
    assert_eq!(both["distance_nm"], one["distance_nm"]);
    assert!(
        warned.contains(&format!(
            "the cell US4MD81M here (edition 30, update 0) is superseded by the copy at {}",
            newer.display()
        )),
        "{warned}"
    );
    let grid = |charts: &str| {
        json(&plan_ok(
            cache.path(),
            &[
                "grid", charts, "--draft", "2.5", "--cell", "200", "--json", "-q",
            ],
        ))
    };
    assert_eq!(grid(dir)["blocked_cells"], grid(alone)["blocked_cells"]);
    assert_eq!(grid(dir)["risky_cells"], grid(alone)["risky_cells"]);
    let features = |charts: &str| plan_ok(cache.path(), &["features", charts, "-q"]).stdout;
    assert_eq!(features(dir), features(alone));
    // A cancelled cell alone is refused, saying why; beside a cell in force it is left out.
    let lakes = repo("tests/data/noaa-great-lakes/ENC_ROOT");
    let cancelled = lakes.join("US4NY24M/US4NY24M.000");
    let out = common::plan(&[
        "grid",
        cancelled.to_str().unwrap(),
        "--draft",
        "2",
        "--cell",
        "500",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains(
            "every cell found (1) is cancelled by an update from its producer (DSID EDTN 0)"
        ),
        "{err}"
    );
    let kept = lakes.join("US4NY2GH/US4NY2GH.000");
    let both = plan_ok(
        cache.path(),
        &[
            "features",
            cancelled.to_str().unwrap(),
            kept.to_str().unwrap(),
            "-q",
        ],
    )
    .stdout;
    assert_eq!(both, features(kept.to_str().unwrap()));
}

#[test]
fn the_same_cell_in_two_folders_is_listed_and_planned_once_the_newer() {
    let cache = tempfile::tempdir().unwrap();
    let root = tempfile::tempdir().unwrap();
    // a: US4MD81M as issued, its DSID rewritten to the edition before (30); b: edition 31
    // with its three updates.
    let (older, newer) = two_copies(root.path());
    let dir = root.path().to_str().unwrap();
    let doc = json(&plan_ok(cache.path(), &["info", dir, "--json", "-q"]));
    let cells = doc["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 1);
    assert_eq!(cells[0]["path"], newer.display().to_string());
    assert_eq!(cells[0]["update"], 3);
    assert_eq!(doc["index"]["superseded"], 1);
    let superseded = doc["superseded"].as_array().unwrap();
    assert_eq!(superseded.len(), 1);
    assert_eq!(superseded[0]["path"], older.display().to_string());
    assert_eq!(superseded[0]["by"], newer.display().to_string());
    assert_eq!(
        [
            &superseded[0]["edition"],
            &superseded[0]["update"],
            &superseded[0]["by_edition"],
            &superseded[0]["by_update"]
        ],
        [30, 0, 31, 3].map(Value::from).each_ref()
    );
    assert_eq!(doc["bands"][0]["cells"], 1);
    // The text: the head line counts it, the table shows it under the copy in force, and the
    // warning names both copies.
    let out = plan_ok(cache.path(), &["info", dir, "-q"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("portfolio of 1 cells in force (0 cancelled, 1 superseded), indexed in"),
        "{text}"
    );
    let line = format!(
        "US4MD81M    superseded by {} (edition 31, update 3): {} (edition 30, update 0) left out\n",
        newer.display(),
        older.display()
    );
    let in_force = text
        .find("US4MD81M       4  1:80,000           31       3")
        .unwrap();
    assert!(text[in_force..].contains(&line), "{text}");
    assert!(
        text.contains(&format!(
            "warning: {}: the cell US4MD81M here (edition 30, update 0) is superseded by the copy at {} (edition 31, update 3): this copy is left out",
            older.display(),
            newer.display()
        )),
        "{text}"
    );
    // A route through the folders decodes the newer copy only, and is the route planned on it
    // alone.
    let route = |charts: &str| {
        json(&plan_ok(
            cache.path(),
            &[
                "route",
                charts,
                "--from",
                "38.990,-76.370",
                "--to",
                "38.410,-76.349",
                "--draft",
                "2.5",
                "--json",
                "-q",
            ],
        ))
    };
    let both = route(dir);
    assert_eq!(both["portfolio"]["cells_indexed"], 1);
    assert_eq!(both["portfolio"]["cells_used"], 1);
    let alone = route(newer.parent().unwrap().to_str().unwrap());
    assert_eq!(both["distance_nm"], alone["distance_nm"]);
    assert_eq!(both["waypoints"], alone["waypoints"]);
}

#[test]
fn a_catalogue_in_its_cells_folder_is_not_a_cell_missing() {
    // Five of the noaa-cells folders hold their cell beside a CATALOG.031 whose paths name the
    // folder again (US5BOSCD\US5BOSCD.000): the cells load through their catalogue.
    let cache = tempfile::tempdir().unwrap();
    let doc = json(&plan_ok(
        cache.path(),
        &["info", "tests/data/noaa-cells", "--json", "-q"],
    ));
    assert_eq!(doc["cells"].as_array().unwrap().len(), 8);
    let problems = doc["problems"].as_array().unwrap();
    let messages: Vec<&str> = problems
        .iter()
        .map(|p| p["message"].as_str().unwrap())
        .collect();
    assert!(
        messages.iter().all(
            |m| !m.contains("not loaded") && !m.contains("base cell \"US5")
                || m.contains("beside the catalogue")
        ),
        "{messages:#?}"
    );
    let beside: Vec<&Value> = problems
        .iter()
        .filter(|p| {
            p["message"]
                .as_str()
                .unwrap()
                .contains("is not where the catalogue's path puts it but beside the catalogue")
        })
        .collect();
    assert_eq!(beside.len(), 5);
    assert!(beside.iter().all(
        |p| p["severity"] == "warning" && p["file"].as_str().unwrap().ends_with("CATALOG.031")
    ));
    // Only the three cells without a catalogue are opened by name.
    let by_name = messages
        .iter()
        .filter(|m| m.contains("opened by name"))
        .count();
    assert_eq!(by_name, 3);
    let bos = doc["cells"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "US5BOSCD")
        .unwrap();
    assert_eq!(bos["update"], 5);
}
