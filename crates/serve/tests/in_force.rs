//! `plan serve` serves the cells in force and nothing else: a cell its producer cancelled and an
//! older copy of a cell present twice are in none of `/api/info`'s cells, `/api/features`'
//! features and the chart tiles; `/api/info` lists them as left out. The portfolio is made of
//! real NOAA cells copied into a temporary folder.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use axum::body::Body;
use axum::http::{Request, StatusCode};
use encroute::export::tile::{chart_tile, TileId};
use encroute::portfolio::CacheLocation;
use encroute::s57::{open_any, BBox, Chart, ObjectClass, OpenOptions};
use encroute_serve::{router, ServeConfig, Served};
use http_body_util::BodyExt;
use serde_json::Value;
use tower::ServiceExt;

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data")
        .join(path)
}

/// Copies the real cell folder `from` (its base, and its updates when `updates`) into
/// `to/<cell>/`; returns the base cell's new path.
fn copy_cell(from: &str, to: &Path, updates: bool) -> PathBuf {
    let src = data(from);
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

/// `a`: US4MD81M without its updates; `b`: US4MD81M with its three updates; `c`: US4NY24M
/// with the update that cancels it.
struct Charts {
    _root: tempfile::TempDir,
    root: PathBuf,
    older: PathBuf,
    newer: PathBuf,
    cancelled: PathBuf,
}

fn charts() -> Charts {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().to_path_buf();
    Charts {
        older: copy_cell("noaa/US4MD81M", &root.join("a"), false),
        newer: copy_cell("noaa/US4MD81M", &root.join("b"), true),
        cancelled: copy_cell("noaa-great-lakes/ENC_ROOT/US4NY24M", &root.join("c"), true),
        root,
        _root: dir,
    }
}

fn served(root: &Path) -> Arc<Served> {
    let mut config = ServeConfig::new(vec![root.to_path_buf()]);
    config.index_cache = CacheLocation::Off;
    config.workers = 2;
    Served::open(&config).unwrap()
}

fn open(path: &Path) -> Chart {
    open_any(&[path], &OpenOptions::default()).unwrap()
}

async fn get(state: &Arc<Served>, uri: &str) -> (StatusCode, Vec<u8>) {
    let answer = router(state.clone())
        .oneshot(Request::get(uri).body(Body::empty()).unwrap())
        .await
        .unwrap();
    let status = answer.status();
    let body = answer.into_body().collect().await.unwrap().to_bytes();
    (status, body.to_vec())
}

async fn get_json(state: &Arc<Served>, uri: &str) -> Value {
    let (status, body) = get(state, uri).await;
    assert_eq!(status, StatusCode::OK, "{}", String::from_utf8_lossy(&body));
    serde_json::from_slice(&body).unwrap()
}

fn bbox_query(b: BBox) -> String {
    format!("{},{},{},{}", b.west, b.south, b.east, b.north)
}

/// The features of `chart` of class `class` whose extent meets `b`, as `/api/features` counts.
fn count(chart: &Chart, class: ObjectClass, b: &BBox) -> usize {
    chart
        .features
        .iter()
        .filter(|f| f.objl == class && f.geometry.bbox().is_some_and(|x| x.intersects(b)))
        .count()
}

/// The tile of zoom `z` holding `b`'s centre.
fn tile_at(b: BBox, z: u8) -> TileId {
    let (lon, lat) = ((b.west + b.east) / 2.0, (b.south + b.north) / 2.0);
    let n = f64::from(1u32 << z);
    let x = ((lon + 180.0) / 360.0 * n).floor() as u32;
    let lat = lat.to_radians();
    let y = ((1.0 - (lat.tan() + 1.0 / lat.cos()).ln() / std::f64::consts::PI) / 2.0 * n).floor()
        as u32;
    TileId::new(z, x, y).unwrap()
}

#[tokio::test]
async fn the_server_serves_the_cells_in_force_only() {
    let c = charts();
    let state = served(&c.root);
    // The newer copy of US4MD81M only.
    let names: Vec<(String, PathBuf, u32)> = state
        .chart
        .cells
        .iter()
        .map(|i| (i.name.clone(), i.path.clone(), i.update))
        .collect();
    assert_eq!(names, [("US4MD81M".to_string(), c.newer.clone(), 3)]);
    let info = get_json(&state, "/api/info").await;
    let cells: Vec<&str> = info["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(cells, ["US4MD81M"]);
    let left_out: Vec<(&str, &str)> = info["left_out"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["name"].as_str().unwrap(), c["path"].as_str().unwrap()))
        .collect();
    let (older, cancelled) = (
        c.older.display().to_string(),
        c.cancelled.display().to_string(),
    );
    assert_eq!(
        left_out,
        [
            ("US4NY24M", cancelled.as_str()),
            ("US4MD81M", older.as_str())
        ]
    );
    let why = info["left_out"][1]["why"].as_str().unwrap();
    assert_eq!(
        why,
        format!(
            "edition 31, update 0, superseded by {} (edition 31, update 3)",
            c.newer.display()
        )
    );
    assert!(info["left_out"][0]["why"]
        .as_str()
        .unwrap()
        .starts_with("cancelled by update 1 ("));
}

#[tokio::test]
async fn features_come_from_the_newer_copy_and_none_from_a_cancelled_cell() {
    let c = charts();
    let state = served(&c.root);
    // Where only the cancelled cell charts: nothing.
    let gone = open(&c.cancelled);
    let lake = gone.bbox().unwrap();
    assert!(count(&gone, ObjectClass::DEPARE, &lake) > 0);
    let doc = get_json(
        &state,
        &format!("/api/features?bbox={}&classes=DEPARE", bbox_query(lake)),
    )
    .await;
    assert_eq!(doc["features"].as_array().unwrap().len(), 0, "{doc}");
    // Off Annapolis: exactly the depth areas of the updated copy, not those of both copies.
    let bay = BBox::new(-76.45, 38.90, -76.35, 39.00);
    let newer = open(&c.newer);
    let expected = count(&newer, ObjectClass::DEPARE, &bay);
    assert!(expected > 0);
    let doc = get_json(
        &state,
        &format!("/api/features?bbox={}&classes=DEPARE", bbox_query(bay)),
    )
    .await;
    assert_eq!(doc["features"].as_array().unwrap().len(), expected);
}

#[tokio::test]
async fn chart_tiles_are_drawn_from_the_cells_in_force() {
    let c = charts();
    let state = served(&c.root);
    let newer = open(&c.newer);
    // What every cell found would draw, as the server drew before.
    let everything = open(&c.root);
    assert_eq!(everything.cells.len(), 3);
    // A tile on a depth area of the cancelled cell, and one off Annapolis where both copies
    // of US4MD81M chart.
    let gone = open(&c.cancelled);
    let depth_area = gone
        .features
        .iter()
        .filter(|f| f.objl == ObjectClass::DEPARE)
        .find_map(|f| f.geometry.bbox())
        .unwrap();
    let lake = tile_at(depth_area, 10);
    let bay = tile_at(BBox::new(-76.45, 38.90, -76.35, 39.00), 10);
    for (id, what) in [(lake, "the cancelled cell"), (bay, "Annapolis")] {
        let (status, png) = get(
            &state,
            &format!("/tiles/chart/{}/{}/{}.png", id.z, id.x, id.y),
        )
        .await;
        assert_eq!(status, StatusCode::OK, "{what}");
        assert!(
            png == chart_tile(&newer, 2.5, id).unwrap(),
            "{what}: not the tile of the cells in force"
        );
    }
    // The cancelled cell's tile is not what every cell found would draw (as the server drew
    // before): the test tells them apart.
    assert!(chart_tile(&newer, 2.5, lake).unwrap() != chart_tile(&everything, 2.5, lake).unwrap());
}
