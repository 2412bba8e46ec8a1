//! Several charts without merging them.

mod common;

use common::data;
use encroute_grid::{build, build_charts, GridSpec, VesselProfile};
use encroute_s57::{open_any, OpenOptions};

#[test]
fn separate_charts_give_the_grid_of_the_merged_chart() {
    let (si, sj) = (
        data("noaa/US5AK5SI/US5AK5SI.000"),
        data("noaa/US5AK5SJ/US5AK5SJ.000"),
    );
    let a = encroute_s57::open(&si).unwrap();
    let b = encroute_s57::open(&sj).unwrap();
    let merged = open_any(&[&si, &sj], &OpenOptions::default()).unwrap();
    let names: Vec<&str> = merged.cells.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["US5AK5SI", "US5AK5SJ"]);
    let vessel = VesselProfile::new(2.0).with_clearance(60.0);
    let spec = GridSpec::metres(50.0);
    let separate = build_charts(&[&a, &b], &vessel, &spec).unwrap();
    let together = build(&merged, &vessel, &spec).unwrap();
    assert_eq!(
        (separate.width(), separate.height()),
        (together.width(), together.height())
    );
    let mut named = std::collections::BTreeSet::new();
    for i in 0..together.len() {
        assert_eq!(separate.is_blocked(i), together.is_blocked(i), "cell {i}");
        assert_eq!(separate.reason(i), together.reason(i), "cell {i}");
        if let Some(r) = together.reason(i) {
            named.insert(r.cell_name.clone());
        }
    }
    // Both cells' dangers block cells, each under its own name.
    assert!(
        named.contains("US5AK5SI") && named.contains("US5AK5SJ"),
        "{named:?}"
    );
    assert_eq!(separate, together);
}
