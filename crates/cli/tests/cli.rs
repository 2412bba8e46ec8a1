//! End-to-end tests of the `plan` command line on the real charts in `tests/data/noaa`.

mod common;

use encroute::s57::{self, Geometry};
use serde_json::Value;

use common::{fails, files_in, json, ok, repo, MD, QG, SI, SJ};

#[test]
fn info_reports_cells_classes_and_problems() {
    let lib = s57::open(repo(MD)).unwrap();
    let out = ok(&["info", MD, "--quiet"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("US4MD81M\n"), "{text}");
    let c = &lib.cells[0];
    assert!(
        text.contains(&format!("edition    {}, update 3,", c.edition)),
        "{text}"
    );
    assert!(
        text.contains("scale      1:80,000, intended usage 4 (approach)"),
        "{text}"
    );
    assert!(text.contains("+ 3 updates"), "{text}");
    let depare = lib
        .features
        .iter()
        .filter(|f| f.objl == s57::ObjectClass::DEPARE)
        .count();
    assert!(
        text.contains(&format!("  {:<8} {depare:>9}  Depth area\n", "DEPARE")),
        "{text}"
    );
    assert!(out.stderr.is_empty(), "--quiet printed on stderr");

    let v = json(&ok(&["info", MD, "--json", "-q"]));
    assert_eq!(v["cells"][0]["name"], "US4MD81M");
    assert_eq!(v["cells"][0]["update"], 3);
    assert_eq!(v["cells"][0]["scale"], 80_000);
    assert_eq!(v["cells"][0]["updates"].as_array().unwrap().len(), 3);
    assert_eq!(v["features"], lib.features.len());
    assert_eq!(v["classes"]["DEPARE"], depare);
    let sum: u64 = v["classes"]
        .as_object()
        .unwrap()
        .values()
        .map(|n| n.as_u64().unwrap())
        .sum();
    assert_eq!(sum as usize, lib.features.len());
    assert_eq!(v["problems"]["count"], lib.problems.len());
    let bbox = c.bbox.unwrap().to_array();
    assert_eq!(v["bbox"][0].as_f64().unwrap(), bbox[0]);
    assert_eq!(v["bbox"][3].as_f64().unwrap(), bbox[3]);
}

#[test]
fn info_on_the_two_adjacent_alaska_cells() {
    let v = json(&ok(&["info", SI, SJ, "--json"]));
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 2);
    assert_eq!(cells[0]["name"], "US5AK5SI");
    assert_eq!(cells[1]["name"], "US5AK5SJ");
    let si = s57::open(repo(SI)).unwrap();
    let sj = s57::open(repo(SJ)).unwrap();
    assert_eq!(cells[0]["features"], si.features.len());
    assert_eq!(cells[1]["features"], sj.features.len());
    assert_eq!(v["features"], si.features.len() + sj.features.len());
    // The union box spans both cells.
    let (a, b) = (si.bbox().unwrap().to_array(), sj.bbox().unwrap().to_array());
    assert_eq!(v["bbox"][0].as_f64().unwrap(), a[0].min(b[0]));
    assert_eq!(v["bbox"][2].as_f64().unwrap(), a[2].max(b[2]));
    let text = String::from_utf8(ok(&["info", SI, SJ]).stdout).unwrap();
    assert!(
        text.contains("  class     US5AK5SI  US5AK5SJ     total  name"),
        "{text}"
    );
}

/// The first position of a geometry, as the library holds it.
fn first_position(g: &Geometry) -> Option<[f64; 2]> {
    match g {
        Geometry::None => None,
        Geometry::Point(p) => Some([p.lon, p.lat]),
        Geometry::Soundings(s) => s.first().map(|s| [s.lon, s.lat]),
        Geometry::Line(l) => l.first()?.first().map(|p| [p.lon, p.lat]),
        Geometry::Area(a) => a.first()?.exterior.first().map(|p| [p.lon, p.lat]),
    }
}

fn first_json_position(g: &Value) -> Option<[f64; 2]> {
    let mut c = &g["coordinates"];
    while c[0].is_array() {
        c = &c[0];
    }
    Some([c[0].as_f64()?, c[1].as_f64()?])
}

#[test]
fn features_match_the_decoder_exactly_on_every_noaa_cell() {
    for cell in [MD, SI, SJ, QG] {
        let lib = s57::open(repo(cell)).unwrap();
        let v = json(&ok(&["features", cell, "--format", "geojson", "-q"]));
        assert_eq!(v["type"], "FeatureCollection");
        let features = v["features"].as_array().unwrap();
        assert_eq!(features.len(), lib.features.len(), "{cell}");
        for (f, g) in lib.features.iter().zip(features) {
            let p = &g["properties"];
            assert_eq!(p["RCID"], f.rcid);
            assert_eq!(p["OBJL"], f.objl.0);
            assert_eq!(p["PRIM"], f.prim.code());
            assert_eq!(p["LNAM"], f.lnam());
            assert_eq!(p["cell"], lib.cells[0].name.as_str());
            for a in &f.attributes {
                let key = a.code.to_string();
                assert!(p.get(&key).is_some(), "{cell} RCID {} lacks {key}", f.rcid);
            }
            // Coordinates are bit-exact: the shortest round-trip text reads back as the same f64.
            assert_eq!(
                first_position(&f.geometry),
                first_json_position(&g["geometry"])
            );
            match &f.geometry {
                Geometry::None => assert!(g["geometry"].is_null()),
                Geometry::Soundings(s) => {
                    assert_eq!(g["geometry"]["type"], "MultiPoint");
                    let c = g["geometry"]["coordinates"].as_array().unwrap();
                    assert_eq!(c.len(), s.len());
                    assert_eq!(c[0][2].as_f64().unwrap(), s[0].depth);
                }
                Geometry::Area(a) if a.len() == 1 => assert_eq!(g["geometry"]["type"], "Polygon"),
                Geometry::Area(_) => assert_eq!(g["geometry"]["type"], "MultiPolygon"),
                _ => {}
            }
        }
    }
}

#[test]
fn features_of_one_class_and_of_two_cells() {
    let v = json(&ok(&["features", MD, "--class", "SOUNDG", "-q"]));
    let features = v["features"].as_array().unwrap();
    assert!(!features.is_empty());
    for f in features {
        assert_eq!(f["properties"]["class"], "SOUNDG");
        assert_eq!(f["geometry"]["type"], "MultiPoint");
        assert!(f["geometry"]["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c.as_array().unwrap().len() == 3));
    }
    let v = json(&ok(&["features", SI, SJ, "--class", "lndare,DEPARE", "-q"]));
    let features = v["features"].as_array().unwrap();
    let cells: std::collections::BTreeSet<&str> = features
        .iter()
        .map(|f| f["properties"]["cell"].as_str().unwrap())
        .collect();
    assert_eq!(
        cells.into_iter().collect::<Vec<_>>(),
        ["US5AK5SI", "US5AK5SJ"]
    );
    assert!(features
        .iter()
        .all(|f| matches!(f["properties"]["class"].as_str(), Some("LNDARE" | "DEPARE"))));
}

#[test]
fn features_to_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("md.geojson");
    let out = ok(&["features", MD, "-o", path.to_str().unwrap()]);
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("md.geojson"));
    let v: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert!(v["features"].as_array().unwrap().len() > 7000);
    assert_eq!(files_in(dir.path()), ["md.geojson"]);
}

fn npy_header(bytes: &[u8]) -> String {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + len) % 64, 0);
    String::from_utf8(bytes[10..10 + len].to_vec()).unwrap()
}

#[test]
fn grid_writes_png_npy_and_sidecar() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("bay.png");
    let prefix = dir.path().join("bay");
    let out = ok(&[
        "grid",
        MD,
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell",
        "200",
        "--png",
        png.to_str().unwrap(),
        "--png-scale",
        "2",
        "--npy",
        prefix.to_str().unwrap(),
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("grid "), "{text}");
    assert!(
        text.contains("safety depth 3 m (draft 2.5 m + UKC 0.5 m)"),
        "{text}"
    );
    assert_eq!(
        files_in(dir.path()),
        ["bay.blocked.npy", "bay.json", "bay.png", "bay.weights.npy"]
    );
    let side: Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("bay.json")).unwrap()).unwrap();
    let (w, h) = (
        side["width"].as_u64().unwrap() as usize,
        side["height"].as_u64().unwrap() as usize,
    );
    assert_eq!(side["frame"]["kind"], "metric");
    assert_eq!(side["frame"]["cell_size_m"], 200.0);

    let blocked = std::fs::read(dir.path().join("bay.blocked.npy")).unwrap();
    let hb = npy_header(&blocked);
    assert!(
        hb.contains(&format!(
            "'descr': '|b1', 'fortran_order': False, 'shape': ({h}, {w})"
        )),
        "{hb}"
    );
    let mask = &blocked[10 + hb.len()..];
    assert_eq!(mask.len(), w * h);
    let n_blocked = mask.iter().filter(|&&b| b == 1).count();
    assert_eq!(side["blocked_cells"], n_blocked);
    assert!(n_blocked > 0 && n_blocked < w * h);

    let weights = std::fs::read(dir.path().join("bay.weights.npy")).unwrap();
    let hw = npy_header(&weights);
    assert!(hw.contains("'descr': '<f4'"), "{hw}");
    let values: Vec<f32> = weights[10 + hw.len()..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    assert_eq!(values.len(), w * h);
    let allowed = [1.0, 1.5, 2.0, 3.0, 5.0, 9.0, 17.0, 33.0, 65.0];
    for (m, v) in mask.iter().zip(&values) {
        if *m == 1 {
            assert!(v.is_infinite());
        } else {
            assert!(allowed.contains(v), "weight {v}");
        }
    }

    let decoder = png::Decoder::new(std::io::Cursor::new(std::fs::read(&png).unwrap()));
    let reader = decoder.read_info().unwrap();
    assert_eq!(reader.info().width as usize, 2 * w);
    assert_eq!(reader.info().height as usize, 2 * h);
}

#[test]
fn grid_of_the_two_adjacent_alaska_cells() {
    let v = json(&ok(&[
        "grid", SI, SJ, "--draft", "3", "--cell", "50", "--json",
    ]));
    let one = json(&ok(&["grid", SI, "--draft", "3", "--cell", "50", "--json"]));
    assert!(v["cells"].as_u64().unwrap() > one["cells"].as_u64().unwrap());
    let share = v["blocked_share"].as_f64().unwrap();
    assert!(share > 0.0 && share < 1.0, "{share}");
    assert_eq!(v["safety_depth_m"], 3.0);
    // In degrees, with a box inside both cells' extent.
    let v = json(&ok(&[
        "grid",
        SI,
        SJ,
        "--draft",
        "3",
        "--cell-deg",
        "0.001",
        "--json",
    ]));
    assert!(v["width"].as_u64().unwrap() > 100);
}

#[test]
fn help_shows_an_example_for_every_subcommand() {
    for sub in ["info", "features", "grid"] {
        let out = ok(&[sub, "--help"]);
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains("Examples:\n  plan "), "{sub}: {text}");
    }
    let text = String::from_utf8(ok(&["--help"]).stdout).unwrap();
    assert!(text.contains("Exit codes:"));
}

#[test]
fn unknown_and_non_s57_files_are_chart_errors() {
    // The library's wording (encroute::describe_chart_error), which Python raises too.
    const HINT: &str = "give S-57 base cells (.000, their updates beside them are applied), \
                        exchange-set catalogues (CATALOG.031) or directories holding them";
    let line = fails(&["info", "tests/data/noaa/NOPE/NOPE.000"], 3);
    assert_eq!(
        line,
        format!("plan: error: tests/data/noaa/NOPE/NOPE.000 does not exist; {HINT}")
    );
    let line = fails(
        &["features", "tests/data/noaa/NOAA-ENC-USER-AGREEMENT.TXT"],
        3,
    );
    assert_eq!(
        line,
        format!(
            "plan: error: tests/data/noaa/NOAA-ENC-USER-AGREEMENT.TXT is not an S-57 chart (it \
             does not start with an ISO 8211 record); {HINT}"
        )
    );
    let line = fails(&["grid", "Cargo.toml", "--draft", "2"], 3);
    assert!(line.contains("Cargo.toml"), "{line}");
    let line = fails(&["info", "tests/data/noaa/US4MD81M/US4MD81M.001"], 3);
    assert!(line.contains("update file"), "{line}");
    // An empty directory holds no chart.
    let empty = tempfile::tempdir().unwrap();
    fails(&["info", empty.path().to_str().unwrap()], 3);
    // One bad chart among good ones still fails, naming the bad one.
    let line = fails(&["info", SI, "tests/data/noaa/SJ.000"], 3);
    assert!(line.contains("SJ.000"), "{line}");
}

#[test]
fn nonsense_options_are_usage_errors() {
    let line = fails(&["features", MD, "--class", "NOTACLASS"], 2);
    assert!(
        line.contains("unknown object class \"NOTACLASS\""),
        "{line}"
    );
    fails(&["features", MD, "--format", "kml"], 2);
    fails(&["grid", MD], 2); // --draft is required
    fails(&["grid", MD, "--draft", "-1"], 2);
    fails(&["grid", MD, "--draft", "deep"], 2);
    fails(&["grid", MD, "--draft", "2", "--cell", "0"], 2);
    fails(
        &[
            "grid",
            MD,
            "--draft",
            "2",
            "--cell",
            "50",
            "--cell-deg",
            "0.01",
        ],
        2,
    );
    fails(
        &["grid", MD, "--draft", "2", "--bbox", "38.4,-76.6,39.0"],
        2,
    );
    fails(
        &["grid", MD, "--draft", "2", "--bbox", "39,-76.6,38.4,-76.2"],
        2,
    );
    fails(&["route-to-nowhere"], 2);
    fails(&["info"], 2);
    // `plan` alone runs the demo (tests/route_cli.rs).
}

#[test]
fn failed_grids_leave_no_file_behind() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("g.png");
    let prefix = dir.path().join("g");
    let (png, prefix) = (png.to_str().unwrap(), prefix.to_str().unwrap());
    // A box far from the chart: a grid error naming both extents.
    let line = fails(
        &[
            "grid",
            MD,
            "--draft",
            "2",
            "--bbox",
            "10,10,11,11",
            "--png",
            png,
            "--npy",
            prefix,
        ],
        4,
    );
    assert!(line.contains("does not overlap"), "{line}");
    // Too many cells for the memory limit.
    let line = fails(
        &["grid", MD, "--draft", "2", "--cell", "0.5", "--png", png],
        4,
    );
    assert!(line.contains("MiB"), "{line}");
    // A chart that cannot be read.
    fails(&["grid", "Cargo.toml", "--draft", "2", "--png", png], 3);
    assert!(
        files_in(dir.path()).is_empty(),
        "{:?}",
        files_in(dir.path())
    );
    // An output directory that does not exist: output error, and the PNG of the same run is
    // not left behind either.
    let missing = dir.path().join("no/such/dir/g");
    let line = fails(
        &[
            "grid",
            MD,
            "--draft",
            "2",
            "--cell",
            "400",
            "--png",
            png,
            "--npy",
            missing.to_str().unwrap(),
        ],
        6,
    );
    assert!(line.contains("no/such/dir/g.blocked.npy"), "{line}");
    assert!(
        files_in(dir.path()).is_empty(),
        "{:?}",
        files_in(dir.path())
    );
    let line = fails(&["features", MD, "-o", missing.to_str().unwrap()], 6);
    assert!(line.contains("cannot write"), "{line}");
    assert!(files_in(dir.path()).is_empty());
}
