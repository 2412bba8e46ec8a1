//! Areas with special conditions along a route: US4MD81M's military practice areas (with its
//! updates) and the one-way deep-water route part of the IHO S-58 test dataset AA400002.

use encroute_check::{check, AreaFinding, CheckOptions, Route, RouteCheck, Severity};
use encroute_grid::areas::{AreaKind, LaneHeading};
use encroute_grid::VesselProfile;
use encroute_s57::{Chart, LonLat};

fn open(path: &str) -> Chart {
    encroute_s57::open(format!(
        "{}/../../tests/data/{path}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// Draft 2.5 m, under-keel clearance 0.5 m, clearance 30 m.
fn run(chart: &Chart, pts: &[(f64, f64)]) -> RouteCheck {
    let route = Route::through(pts.iter().map(|&(lat, lon)| LonLat::new(lon, lat))).unwrap();
    let vessel = VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0);
    check(&[chart], &route, &CheckOptions::new(vessel)).unwrap()
}

fn find(report: &RouteCheck, leg: usize, rcid: u32) -> Option<&AreaFinding> {
    report.legs[leg].areas.iter().find(|a| a.rcid == rcid)
}

#[test]
fn a_leg_into_the_naval_research_laboratory_area_reports_it() {
    let chart = open("noaa/US4MD81M/US4MD81M.000");
    // Down the bay east of the area, then west into Restricted Area C (RCID 5037, whose
    // polygon reaches from -76.48° to -76.39° between 38.58° and 38.75° N).
    let report = run(
        &chart,
        &[(38.990, -76.370), (38.700, -76.360), (38.660, -76.450)],
    );
    assert!(
        find(&report, 0, 5037).is_none(),
        "{:#?}",
        report.legs[0].areas
    );
    let c = find(&report, 1, 5037).expect("leg 2 crosses Restricted Area C");
    assert_eq!(c.kind, AreaKind::Military);
    assert!(c.crossed);
    assert_eq!(c.distance_m, 0.0);
    assert!(c
        .meaning
        .contains("Naval Research Laboratory Restricted Area C"));
    assert!(c.meaning.contains("entry restricted"), "{}", c.meaning);
    assert_eq!(c.lane, None);
    assert_eq!(c.severity(), Severity::Warning);
    assert!(c.along_m > 0.0 && c.along_m < report.legs[1].length_m);
    // In order along each leg, and every one a warning that leaves the route's verdict alone.
    for leg in &report.legs {
        assert!(leg.areas.windows(2).all(|w| w[0].along_m <= w[1].along_m));
    }
    assert!(report.areas().any(|(leg, a)| leg == 1 && a.rcid == 5037));
    assert!(report.against_lanes().next().is_none());
}

#[test]
fn a_leg_against_a_one_way_deep_water_route_is_reported_against() {
    let chart = open("iho-s58/AA400002/ENC_ROOT/AA400002.000");
    // RCID 73: a one-way deep-water route part of ORIENT 45°, about 200 m across, centred
    // near 32.3629° S 60.9513° E. Legs through its middle, 45° either way.
    let (lat, lon) = (-32.36289, 60.95133);
    let (dlat, dlon) = (0.002, 0.002 / 32.36_f64.to_radians().cos());
    let ne = (lat + dlat, lon + dlon);
    let sw = (lat - dlat, lon - dlon);

    let against = run(&chart, &[ne, sw]);
    let a = find(&against, 0, 73).expect("the south-west leg crosses RCID 73");
    assert_eq!(a.kind, AreaKind::DeepWaterRoute);
    assert!(a.crossed);
    match a.lane {
        Some(LaneHeading::Against { off }) => assert!((off.abs() - 180.0).abs() < 1.0, "{off}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(a.severity(), Severity::Warning);
    assert!(against
        .against_lanes()
        .any(|(leg, a)| leg == 0 && a.rcid == 73));

    let along = run(&chart, &[sw, ne]);
    let a = find(&along, 0, 73).expect("the north-east leg crosses RCID 73");
    match a.lane {
        Some(LaneHeading::Along { off }) => assert!(off.abs() < 1.0, "{off}"),
        other => panic!("{other:?}"),
    }
    assert!(along.against_lanes().next().is_none());
}
