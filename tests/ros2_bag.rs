//! The ROS 2 bag of the demo route on the bundled chart (US4MD81M at 50 m), read back with the
//! `mcap` crate: the ros2 profile, one channel per topic with CDR messages and `ros2msg`
//! schemas, the counts in `metadata.yaml`, and the grid's cells against the grid.
//! `tests/python/test_ros2.py` opens the same bag with rosbags and mcap_ros2.

use std::path::Path;
use std::time::{Duration, UNIX_EPOCH};

use encroute::export::ros2::{occupancy, write_bag, Ros2Bag, Ros2Options};
use encroute::grid::{build, GridSpec, NavGrid, VesselProfile};
use encroute::planner::{plan, PlanOptions, Route};
use encroute::s57::{open, LonLat};
use mcap::records::Record;

fn demo() -> (NavGrid, Route) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/noaa/US4MD81M/US4MD81M.000");
    let chart = open(path).unwrap();
    let vessel = VesselProfile::new(2.5).with_ukc(0.5);
    let grid = build(&chart, &vessel, &GridSpec::metres(50.0)).unwrap();
    let route = plan(
        &grid,
        LonLat::new(-76.370, 38.990),
        LonLat::new(-76.349, 38.410),
        &PlanOptions::default(),
    )
    .unwrap();
    (grid, route)
}

fn options() -> Ros2Options {
    Ros2Options {
        stamp: UNIX_EPOCH + Duration::new(1_797_800_400, 250),
        tf_parent: Some("earth".into()),
        ..Ros2Options::default()
    }
}

#[test]
fn the_demo_bag_reads_back_with_the_mcap_crate() {
    let (grid, route) = demo();
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("bay");
    let options = options();
    let scene = Ros2Bag {
        route: Some(&route),
        grid: Some(&grid),
        options: &options,
    };
    let summary = write_bag(&bag, &scene).unwrap();
    assert_eq!(summary.origin, route.waypoints[0]);
    let placement = summary.grid.unwrap();
    // The grid is 48 × 74 km with the origin at its northern edge: the tangent plane and the
    // grid's projection part by about 1.5 m at its far end, 3 % of a cell.
    assert!(placement.max_error_m < 2.0, "{placement:?}");

    let mut names: Vec<String> = std::fs::read_dir(&bag)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["bay_0.mcap", "metadata.yaml"]);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary left"
    );

    let bytes = std::fs::read(bag.join("bay_0.mcap")).unwrap();
    let first = mcap::read::LinearReader::new(&bytes)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let Record::Header(header) = first else {
        panic!("the file does not start with a header: {first:?}");
    };
    assert_eq!(header.profile, "ros2");

    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut channels: Vec<(String, String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().unwrap();
            assert!(c.metadata["offered_qos_profiles"].contains("durability: 1"));
            (
                c.topic.clone(),
                c.message_encoding.clone(),
                s.name.clone(),
                s.encoding.clone(),
            )
        })
        .collect();
    channels.sort();
    let want = [
        ("/grid", "nav_msgs/msg/OccupancyGrid"),
        ("/route", "nav_msgs/msg/Path"),
        ("/route/geo", "geographic_msgs/msg/GeoPath"),
        ("/tf_static", "tf2_msgs/msg/TFMessage"),
    ];
    let want: Vec<(String, String, String, String)> = want
        .iter()
        .map(|(t, s)| (t.to_string(), "cdr".into(), s.to_string(), "ros2msg".into()))
        .collect();
    assert_eq!(channels, want);
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!(stats.message_count, 4);
    let grid_schema = summary
        .schemas
        .values()
        .find(|s| s.name.ends_with("OccupancyGrid"))
        .unwrap();
    let text = String::from_utf8(grid_schema.data.to_vec()).unwrap();
    assert!(text.contains("\nMSG: nav_msgs/MapMetaData\n"));
    assert!(text.contains("\nMSG: builtin_interfaces/Time\n"));

    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.log_time, 1_797_800_400_000_000_250);
        assert_eq!(m.data[..4], [0, 1, 0, 0]);
        if m.channel.topic == "/grid" {
            check_grid_message(&m.data, &grid);
        }
        if m.channel.topic == "/route" {
            // After the header (stamp 8, "map\0" 8): the pose count.
            assert_eq!(m.data[20..24], (route.waypoints.len() as u32).to_le_bytes());
        }
    }

    let yaml = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    assert!(yaml.contains("  storage_identifier: mcap\n"));
    assert!(yaml.contains("  message_count: 4\n"));
    assert!(yaml.contains("    - \"bay_0.mcap\"\n"));
}

/// The grid message's width, height, resolution and cells.
fn check_grid_message(data: &[u8], grid: &NavGrid) {
    let u32_at = |i: usize| u32::from_le_bytes(data[i..i + 4].try_into().unwrap());
    // Header 16 bytes ("map"), load time 8: resolution at body 24, width 28, height 32.
    assert_eq!(f32::from_le_bytes(data[28..32].try_into().unwrap()), 50.0);
    assert_eq!(u32_at(32), grid.width());
    assert_eq!(u32_at(36), grid.height());
    let cells = occupancy::cells(grid);
    let tail = &data[data.len() - cells.len()..];
    assert_eq!(u32_at(data.len() - cells.len() - 4) as usize, cells.len());
    assert!(tail.iter().zip(&cells).all(|(&b, &c)| b as i8 == c));
    // The first cell of the data is the south-west cell of the grid.
    let sw = ((grid.height() - 1) * grid.width()) as usize;
    assert_eq!(
        cells[0],
        occupancy::occupancy(grid.weight(sw), cells[0] == -1)
    );
    assert!(cells.contains(&0) && cells.contains(&100));
}

#[test]
fn an_existing_bag_is_refused_and_left_alone() {
    let (grid, _) = demo();
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("bay");
    std::fs::create_dir(&bag).unwrap();
    std::fs::write(bag.join("keep.txt"), b"mine").unwrap();
    let options = options();
    let scene = Ros2Bag {
        route: None,
        grid: Some(&grid),
        options: &options,
    };
    let err = write_bag(&bag, &scene).unwrap_err();
    assert!(
        err.to_string().contains("bay") && err.to_string().contains("not empty"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(&bag).unwrap().count(), 1);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}
