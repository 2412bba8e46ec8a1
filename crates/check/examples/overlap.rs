//! What the overlap policy changes on two pairs of overlapping NOAA cells: the dangers of the
//! smaller-scale cell under the larger-scale cell's coverage that the larger-scale cell does not
//! chart within 100 m (`unmatched_dangers`), points and lines or areas, by class.
//!
//! Panics on a missing test chart: it is a tool for the repository's own data.
//!
//! ```text
//! cargo run --release -p encroute-check --example overlap
//! ```

use std::collections::BTreeMap;

use encroute_check::unmatched_dangers;
use encroute_grid::VesselProfile;
use encroute_s57::Chart;

fn open(rel: &str) -> Chart {
    let path = format!("{}/../../tests/data/{rel}", env!("CARGO_MANIFEST_DIR"));
    encroute_s57::open(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn main() {
    let vessel = VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0);
    let pairs = [
        (
            "noaa/US4MD81M/US4MD81M.000",
            "noaa-cells/US5MD1MC/US5MD1MC.000",
        ),
        (
            "noaa-cells/US1WC01M/US1WC01M.000",
            "noaa-cells/US5CA16M/US5CA16M.000",
        ),
    ];
    for (small, large) in pairs {
        let (a, b) = (open(small), open(large));
        let unmatched = match unmatched_dangers(&[&a, &b], &vessel, 100.0) {
            Ok(u) => u,
            Err(e) => {
                eprintln!("{small} + {large}: {e}");
                continue;
            }
        };
        let mut classes: BTreeMap<String, usize> = BTreeMap::new();
        for u in &unmatched {
            *classes.entry(u.class.to_string()).or_default() += 1;
        }
        let points = unmatched.iter().filter(|u| u.point).count();
        println!(
            "{small} + {large}: {} unmatched dangers ({points} points, {} lines or areas) {classes:?}",
            unmatched.len(),
            unmatched.len() - points
        );
        for u in unmatched.iter().filter(|u| !u.point) {
            println!(
                "  {} RCID {} in {} at {:.5},{:.5} under {}: {}",
                u.class, u.rcid, u.cell, u.position.lat, u.position.lon, u.under, u.why
            );
        }
    }
}
