//! A traffic separation scheme on a cell written by the test ([`encroute_s57::testing`]): the
//! only TSSLPT of the test data has no ORIENT, so the scheme is built here. Two lanes 2 km wide
//! and 8 km long, the north-east-bound one (ORIENT 45°) on the south-east side of a 1 km
//! separation zone and the south-west-bound one (ORIENT 225°) on the north-west side, as
//! COLREG Rule 10 has them (keep to starboard); boundary lines along both outer sides; the
//! whole in a 20–50 m depth area covering the cell.

use encroute_check::{
    check, AreaFinding, CheckOptions, LegGeometry, Route, RouteCheck, Severity, Side, Waypoint,
};
use encroute_grid::areas::{AreaKind, LaneHeading};
use encroute_grid::{AreaPolicy, AreaSelector, VesselProfile};
use encroute_s57::testing::CellBuilder;
use encroute_s57::{AttributeCode, Chart, Geometry, LonLat, ObjectClass};
use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};

const CELL: &str = "ZZ5TSS01";
/// The centre of the scheme.
const LON0: f64 = 2.0;
const LAT0: f64 = 51.5;
/// Metres per degree of latitude and of longitude at 51.5° N (WGS-84, to 0.1 %: the lanes'
/// sides are straight in longitude/latitude, so their direction is 45° to about 0.1°).
const M_PER_DEG_LAT: f64 = 111_250.0;
const M_PER_DEG_LON: f64 = 69_440.0;

/// The position `u` metres along the scheme's axis (towards 045°) and `v` metres across it
/// (towards 135°) from its centre, as `(lon, lat)`.
fn at(u: f64, v: f64) -> (f64, f64) {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let (east, north) = ((u + v) * h, (u - v) * h);
    (LON0 + east / M_PER_DEG_LON, LAT0 + north / M_PER_DEG_LAT)
}

/// The rectangle `u0..u1` × `v0..v1` of the scheme's frame.
fn rect(u0: f64, u1: f64, v0: f64, v1: f64) -> [(f64, f64); 4] {
    [at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1)]
}

/// FRID RCIDs of the scheme's features.
struct Scheme {
    chart: Chart,
    north_east: u32,
    south_west: u32,
    zone: u32,
    boundaries: [u32; 2],
}

fn scheme() -> Scheme {
    let mut cell = CellBuilder::new(CELL).with_scale(50_000).with_usage(3);
    let (w, e, s, n) = (LON0 - 0.1, LON0 + 0.1, LAT0 - 0.06, LAT0 + 0.06);
    let whole = [(w, s), (e, s), (e, n), (w, n)];
    cell.area("M_COVR", &whole, &[("CATCOV", "1")]);
    cell.area("DEPARE", &whole, &[("DRVAL1", "20"), ("DRVAL2", "50")]);
    let north_east = cell.area(
        "TSSLPT",
        &rect(-4000.0, 4000.0, 500.0, 2500.0),
        &[("ORIENT", "45"), ("OBJNAM", "Test North-East Lane")],
    );
    let south_west = cell.area(
        "TSSLPT",
        &rect(-4000.0, 4000.0, -2500.0, -500.0),
        &[("ORIENT", "225"), ("OBJNAM", "Test South-West Lane")],
    );
    let zone = cell.area("TSEZNE", &rect(-4000.0, 4000.0, -500.0, 500.0), &[]);
    let boundaries = [2500.0, -2500.0].map(|v| {
        cell.line(
            "TSSBND",
            &[at(-4000.0, v), at(4000.0, v)],
            &[("CATTSS", "1")],
        )
    });
    Scheme {
        chart: cell.decode().unwrap(),
        north_east,
        south_west,
        zone,
        boundaries,
    }
}

/// Draft 2.5 m, under-keel clearance 0.5 m, clearance 30 m.
fn vessel() -> VesselProfile {
    VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0)
}

fn route(pts: &[(f64, f64)]) -> Route {
    Route::through(pts.iter().map(|&(u, v)| {
        let (lon, lat) = at(u, v);
        LonLat::new(lon, lat)
    }))
    .unwrap()
}

/// The check of waypoints in the scheme's frame, for a vessel whose area policy lets it
/// cross the separation zone (by default a danger, see
/// `the_default_policy_makes_the_separation_zone_a_danger`), so that the zone is reported
/// as an area.
fn run(chart: &Chart, pts: &[(f64, f64)]) -> RouteCheck {
    let crossing = vessel().with_areas(AreaPolicy::new().allow(AreaSelector::Class(
        ObjectClass::from_acronym("TSEZNE").unwrap(),
    )));
    let report = check(&[chart], &route(pts), &CheckOptions::new(crossing)).unwrap();
    // Deep water everywhere and covered everywhere: areas are warnings only.
    assert!(report.is_clean(), "{report:#?}");
    for leg in &report.legs {
        let governing = leg.coverage[0].governing.as_ref().unwrap();
        assert_eq!(governing.name, CELL);
        for a in &leg.areas {
            assert_eq!(a.severity(), Severity::Warning);
            assert_eq!(a.cell, CELL);
        }
    }
    report
}

/// The RCIDs of a leg's areas, in order along it.
fn rcids(report: &RouteCheck, leg: usize) -> Vec<u32> {
    report.legs[leg].areas.iter().map(|a| a.rcid).collect()
}

fn find(report: &RouteCheck, leg: usize, rcid: u32) -> &AreaFinding {
    report.legs[leg]
        .areas
        .iter()
        .find(|a| a.rcid == rcid)
        .unwrap_or_else(|| panic!("leg {leg} has no RCID {rcid}: {:#?}", report.legs[leg]))
}

const NE_MEANING: &str = "traffic separation scheme lane \"Test North-East Lane\", direction 045°";
const SW_MEANING: &str = "traffic separation scheme lane \"Test South-West Lane\", direction 225°";

#[test]
fn the_written_cell_decodes_with_the_scheme() {
    let s = scheme();
    let c = &s.chart;
    assert!(c.problems.is_empty(), "{:?}", c.problems);
    assert_eq!(c.cells.len(), 1);
    assert_eq!(c.cells[0].name, CELL);
    assert_eq!((c.cells[0].scale, c.cells[0].intended_usage), (50_000, 3));
    assert_eq!(c.cells[0].coverage.len(), 1);
    let count = |class| c.features_of(class).count();
    assert_eq!(count(ObjectClass::M_COVR), 1);
    assert_eq!(count(ObjectClass::TSSLPT), 2);
    let depare = c.features_of(ObjectClass::DEPARE).next().unwrap();
    assert_eq!(depare.attr_f64(AttributeCode::DRVAL1), Some(20.0));
    assert_eq!(depare.attr_f64(AttributeCode::DRVAL2), Some(50.0));

    let feature = |rcid| c.features.iter().find(|f| f.rcid == rcid).unwrap();
    let orient = AttributeCode::from_acronym("ORIENT").unwrap();
    for (rcid, dir, name) in [
        (s.north_east, 45.0, "Test North-East Lane"),
        (s.south_west, 225.0, "Test South-West Lane"),
    ] {
        let f = feature(rcid);
        assert_eq!(f.objl, ObjectClass::TSSLPT);
        assert_eq!(f.attr_f64(orient), Some(dir));
        assert_eq!(f.attribute(AttributeCode::OBJNAM).unwrap().raw, name);
        let Geometry::Area(p) = &f.geometry else {
            panic!("{:?}", f.geometry)
        };
        assert_eq!((p.len(), p[0].exterior.len(), p[0].holes.len()), (1, 5, 0));
    }
    assert_eq!(
        feature(s.zone).objl.acronym(),
        Some("TSEZNE"),
        "{:?}",
        feature(s.zone)
    );
    for b in s.boundaries {
        let f = feature(b);
        assert_eq!(f.objl.acronym(), Some("TSSBND"));
        assert!(matches!(&f.geometry, Geometry::Line(l) if l.len() == 1 && l[0].len() == 2));
    }
}

#[test]
fn a_leg_down_the_north_east_lane_is_against_its_direction() {
    let s = scheme();
    // Into the lane at its north-east end, down its middle and out at the other end: course
    // 225°.
    let report = run(&s.chart, &[(5000.0, 1500.0), (-5000.0, 1500.0)]);
    assert_eq!(rcids(&report, 0), [s.north_east]);
    let a = find(&report, 0, s.north_east);
    assert_eq!(a.class, ObjectClass::TSSLPT);
    assert_eq!(a.kind, AreaKind::TrafficLane);
    assert_eq!(a.meaning, NE_MEANING);
    assert!(a.crossed);
    assert_eq!(a.distance_m, 0.0);
    assert_eq!(a.side, Side::OnLeg);
    // It enters the lane 1 km along the leg.
    assert!((a.along_m - 1000.0).abs() < 15.0, "{}", a.along_m);
    match a.lane {
        Some(LaneHeading::Against { off }) => assert!((off.abs() - 180.0).abs() < 1.0, "{off}"),
        other => panic!("{other:?}"),
    }
    assert!(a.is_against());
    let against: Vec<(usize, u32)> = report.against_lanes().map(|(l, a)| (l, a.rcid)).collect();
    assert_eq!(against, [(0, s.north_east)]);
}

#[test]
fn legs_that_follow_both_lanes_are_along_them() {
    let s = scheme();
    // Up the north-east lane (course 45°), across the scheme's end outside it, and down the
    // south-west lane (course 225°): the scheme sailed as Rule 10 asks.
    let report = run(
        &s.chart,
        &[
            (-5000.0, 1500.0),
            (5000.0, 1500.0),
            (5000.0, -1500.0),
            (-5000.0, -1500.0),
        ],
    );
    assert_eq!(rcids(&report, 0), [s.north_east]);
    assert!(rcids(&report, 1).is_empty(), "{:#?}", report.legs[1].areas);
    assert_eq!(rcids(&report, 2), [s.south_west]);
    for (leg, rcid, meaning) in [(0, s.north_east, NE_MEANING), (2, s.south_west, SW_MEANING)] {
        let a = find(&report, leg, rcid);
        assert!(a.crossed);
        assert_eq!(a.meaning, meaning);
        match a.lane {
            Some(LaneHeading::Along { off }) => assert!(off.abs() < 1.0, "leg {leg}: {off}"),
            other => panic!("leg {leg}: {other:?}"),
        }
        assert!(!a.is_against());
    }
    assert!(report.against_lanes().next().is_none());
}

#[test]
fn a_leg_across_the_scheme_crosses_both_lanes_at_right_angles_and_the_zone() {
    let s = scheme();
    // From outside the south-east boundary straight across to outside the north-west one:
    // course 315°, which comes out a few thousandths of a degree past the right angle to the
    // lanes (lane_heading once called that against the flow).
    let report = run(&s.chart, &[(0.0, 4000.0), (0.0, -4000.0)]);
    let [se_boundary, nw_boundary] = s.boundaries;
    let mut got = rcids(&report, 0);
    got.sort_unstable();
    let mut want = vec![se_boundary, nw_boundary, s.north_east, s.south_west, s.zone];
    want.sort_unstable();
    assert_eq!(got, want);
    // Where each is entered: the boundary and the lane's outer side at 1.5 km, the zone at
    // 3.5 km, the other lane at 4.5 km, the other boundary at 6.5 km.
    for (rcid, along) in [
        (se_boundary, 1500.0),
        (s.north_east, 1500.0),
        (s.zone, 3500.0),
        (s.south_west, 4500.0),
        (nw_boundary, 6500.0),
    ] {
        let a = find(&report, 0, rcid);
        assert!(a.crossed, "{a:?}");
        assert!((a.along_m - along).abs() < 15.0, "{rcid}: {}", a.along_m);
    }
    for (rcid, meaning) in [(s.north_east, NE_MEANING), (s.south_west, SW_MEANING)] {
        let a = find(&report, 0, rcid);
        assert_eq!(a.meaning, meaning);
        match a.lane {
            Some(LaneHeading::Across { off_perpendicular }) => {
                assert!(off_perpendicular < 1.0, "{off_perpendicular}")
            }
            other => panic!("{other:?}"),
        }
    }
    let zone = find(&report, 0, s.zone);
    assert_eq!(zone.kind, AreaKind::SeparationZone);
    assert_eq!(zone.meaning, "traffic separation zone");
    assert_eq!(zone.lane, None);
    for b in s.boundaries {
        let a = find(&report, 0, b);
        assert_eq!(a.kind, AreaKind::SchemeBoundary);
        assert_eq!(a.meaning, "traffic separation scheme boundary");
        assert_eq!(a.lane, None);
    }
    assert!(report.against_lanes().next().is_none());
}

#[test]
fn the_default_policy_makes_the_separation_zone_a_danger() {
    let s = scheme();
    let pts = [(0.0, -4000.0), (0.0, 4000.0)];
    let report = check(&[&s.chart], &route(&pts), &CheckOptions::new(vessel())).unwrap();
    assert!(!report.is_clean());
    let dangers = &report.legs[0].dangers;
    assert_eq!(dangers.len(), 1, "{dangers:#?}");
    assert_eq!(dangers[0].rcid, s.zone);
    assert!(dangers[0].crossed);
    assert_eq!(
        dangers[0].why,
        "traffic separation zone: not to be entered except to cross the scheme (COLREG Rule 10 e)"
    );
}

#[test]
fn a_leg_through_the_separation_zone_reports_the_zone_only() {
    let s = scheme();
    // Down the middle of the zone, course 45°: the lanes are 500 m off either side.
    let report = run(&s.chart, &[(-5000.0, 0.0), (5000.0, 0.0)]);
    assert_eq!(rcids(&report, 0), [s.zone]);
    let zone = find(&report, 0, s.zone);
    assert_eq!(zone.class.acronym(), Some("TSEZNE"));
    assert_eq!(zone.kind, AreaKind::SeparationZone);
    assert_eq!(zone.meaning, "traffic separation zone");
    assert!(zone.crossed);
    assert!((zone.along_m - 1000.0).abs() < 15.0, "{}", zone.along_m);
    assert_eq!(zone.lane, None);
    assert!(!zone.is_against());
    assert!(report.against_lanes().next().is_none());
}

#[test]
fn a_crossing_that_slants_against_the_flow_is_still_a_crossing() {
    let s = scheme();
    // Across the scheme from south-east to north-west, 10° past the right angle: course about
    // 145°, 100° off the north-east lane's direction and 80° off the south-west lane's.
    let report = run(&s.chart, &[(-700.0, 4000.0), (700.0, -4000.0)]);
    for rcid in [s.north_east, s.south_west] {
        let a = find(&report, 0, rcid);
        assert!(a.crossed);
        match a.lane {
            Some(LaneHeading::Across { off_perpendicular }) => {
                assert!((off_perpendicular - 9.9).abs() < 0.5, "{off_perpendicular}")
            }
            other => panic!("{rcid}: {other:?}"),
        }
    }
    assert!(report.against_lanes().next().is_none());
}

#[test]
fn a_great_circle_leg_is_judged_by_its_course_where_it_meets_the_lane() {
    // The great circle from 70° N 30° W to 70° N 30° E sets out on 061° and arrives on 119°. A
    // lane lies across it nine tenths of the way, directed along its course there.
    let (a, b) = (LonLat::new(-30.0, 70.0), LonLat::new(30.0, 70.0));
    let g = Geodesic::wgs84();
    let (s12, azi1, _azi2, _a12): (f64, f64, f64, f64) = g.inverse(a.lat, a.lon, b.lat, b.lon);
    let (lat, lon, azi): (f64, f64, f64) = g.direct(a.lat, a.lon, azi1, 0.9 * s12);
    let orient = azi.round();
    assert!(orient - azi1 > 50.0, "{azi1} {azi}");
    let mut cell = CellBuilder::new("ZZ3GC001")
        .with_scale(350_000)
        .with_usage(2);
    let lane = cell.area(
        "TSSLPT",
        &[
            (lon - 0.3, lat - 0.1),
            (lon + 0.3, lat - 0.1),
            (lon + 0.3, lat + 0.1),
            (lon - 0.3, lat + 0.1),
        ],
        &[("ORIENT", &orient.to_string())],
    );
    let chart = cell.decode().unwrap();
    let to = Waypoint {
        leg: LegGeometry::Orthodrome,
        ..Waypoint::at(b)
    };
    let route = Route::new(None, vec![Waypoint::at(a), to]).unwrap();
    let vessel = VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0);
    let report = check(&[&chart], &route, &CheckOptions::new(vessel)).unwrap();
    let a = find(&report, 0, lane);
    assert!(a.crossed);
    match a.lane {
        Some(LaneHeading::Along { off }) => assert!(off.abs() < 1.0, "{off}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_leg_beside_a_lane_the_wrong_way_is_not_against_it() {
    let s = scheme();
    // 20 m outside the north-east lane's outer boundary, heading 225°: the lane and the
    // boundary lie within the 30 m corridor, but the leg never enters the lane, so it keeps
    // clear of the scheme rather than sailing against it.
    let report = run(&s.chart, &[(3000.0, 2520.0), (-3000.0, 2520.0)]);
    let lane = find(&report, 0, s.north_east);
    assert!(!lane.crossed, "{lane:?}");
    assert!((lane.distance_m - 20.0).abs() < 0.5, "{}", lane.distance_m);
    assert_eq!(lane.lane, None);
    assert_eq!(find(&report, 0, s.boundaries[0]).lane, None);
    assert_eq!(report.against_lanes().count(), 0);
}
