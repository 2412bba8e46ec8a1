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
