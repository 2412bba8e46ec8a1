//! `--ros2-bag DIR` of `plan route` and `plan grid` on the bundled chart: the bag's files, and
//! a directory that is not empty or a location that cannot be written refused in one
//! sentence with exit code 6 and nothing left behind.

mod common;

use std::path::Path;

use common::{fails, files_in, json, ok, MD};

const DEMO: [&str; 10] = [
    "--from",
    "38.990,-76.370",
    "--to",
    "38.410,-76.349",
    "--draft",
    "2.5",
    "--ukc",
    "0.5",
    "--cell",
    "50",
];

fn s(p: &Path) -> &str {
    p.to_str().expect("temporary paths are UTF-8")
}

fn route_args<'a>(bag: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["route", MD];
    args.extend(DEMO);
    args.extend(["--ros2-bag", bag, "--json", "-q"]);
    args.extend(extra);
    args
}

#[test]
fn plan_route_writes_a_bag() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("bay");
    let out = ok(&route_args(
        s(&bag),
        &[
            "--stamp",
            "2026-12-20T21:00:00Z",
            "--ros2-tf",
            "earth",
            "--out",
            s(&dir.path().join("r.geojson")),
        ],
    ));
    let doc = json(&out);
    let files: Vec<&str> = doc["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert!(files.contains(&s(&bag)), "{files:?}");
    assert_eq!(files_in(&bag), ["bay_0.mcap", "metadata.yaml"]);
    assert_eq!(files_in(dir.path()), ["bay", "r.geojson"]);
    let yaml = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    assert!(yaml.contains("  message_count: 4\n"), "{yaml}");
    // 2026-12-20T21:00:00Z.
    assert!(
        yaml.contains("nanoseconds_since_epoch: 1797800400000000000\n"),
        "{yaml}"
    );
}

#[test]
fn a_route_that_follows_the_charts_writes_its_bag_on_the_overview_grid() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("voyage");
    let args = [
        "route",
        MD,
        "--from",
        "38.990,-76.370",
        "--to",
        "38.410,-76.349",
        "--draft",
        "2.5",
        "--ros2-bag",
        s(&bag),
        "-q",
    ];
    ok(&args);
    let yaml = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    assert!(
        yaml.contains(
            "  message_count: 3
"
        ),
        "{yaml}"
    );
}

#[test]
fn plan_grid_writes_a_bag_of_the_grid() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("grid");
    ok(&[
        "grid",
        MD,
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell",
        "200",
        "--ros2-bag",
        s(&bag),
        "--json",
    ]);
    let yaml = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    assert!(
        yaml.contains("type: nav_msgs/msg/OccupancyGrid\n"),
        "{yaml}"
    );
    assert!(yaml.contains("  message_count: 1\n"), "{yaml}");
}

#[test]
fn a_directory_that_is_not_empty_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("bay");
    std::fs::create_dir(&bag).unwrap();
    std::fs::write(bag.join("old.txt"), b"keep").unwrap();
    let out_file = dir.path().join("r.geojson");
    let line = fails(&route_args(s(&bag), &["--out", s(&out_file)]), 6);
    assert!(
        line.contains(s(&bag)) && line.contains("not empty"),
        "{line}"
    );
    assert_eq!(files_in(&bag), ["old.txt"]);
    assert_eq!(
        files_in(dir.path()),
        ["bay"],
        "no route file, no temporary directory"
    );
}

#[test]
fn an_unwritable_location_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // A parent that is a file: nothing can be created under it.
    let file = dir.path().join("plain");
    std::fs::write(&file, b"x").unwrap();
    let bag = file.join("bag");
    let line = fails(&route_args(s(&bag), &[]), 6);
    assert!(line.contains(s(&bag)), "{line}");
    assert_eq!(files_in(dir.path()), ["plain"]);
    // A directory even root cannot write in.
    if Path::new("/proc/self").exists() {
        let line = fails(
            &[
                "grid",
                MD,
                "--draft",
                "2",
                "--cell",
                "400",
                "--ros2-bag",
                "/proc/encroute-bag",
                "-q",
            ],
            6,
        );
        assert!(line.contains("/proc/encroute-bag"), "{line}");
    }
}

#[test]
fn degree_cells_and_stray_options_are_usage_errors() {
    let line = fails(
        &[
            "grid",
            MD,
            "--draft",
            "2",
            "--cell-deg",
            "0.01",
            "--ros2-bag",
            "x",
        ],
        2,
    );
    assert!(line.contains("--cell-deg"), "{line}");
    let line = fails(&["grid", MD, "--draft", "2", "--stamp", "1797800400"], 2);
    assert!(line.contains("required arguments"), "{line}");
    let line = fails(
        &[
            "grid",
            MD,
            "--draft",
            "2",
            "--ros2-bag",
            "x",
            "--stamp",
            "soon",
        ],
        2,
    );
    assert!(line.contains("'soon' is not a time"), "{line}");
}
