//! Turns on a cell written by the test ([`encroute_s57::testing`]): a rock 70 m square sits
//! inside a right-angle corner (the route comes from the north and leaves to the west; the
//! rock lies north-west of the corner), 30 m from both legs. The corner clears it; an arc of 300 m,
//! which cuts the corner by 124 m, runs across it.

use encroute_check::{check, CheckOptions, Route, Severity, Side, Waypoint};
use encroute_grid::VesselProfile;
use encroute_s57::testing::CellBuilder;
use encroute_s57::{Chart, LonLat, ObjectClass};

/// The corner: the route comes from the north along its meridian and leaves to the west
/// along its parallel.
const P: (f64, f64) = (-76.338, 38.662);
/// Metres per degree of latitude and of longitude at 38.66° N (to 0.1 %).
const M_LAT: f64 = 111_000.0;
const M_LON: f64 = 86_900.0;

/// The position `east` and `north` metres from the corner.
fn at(east: f64, north: f64) -> (f64, f64) {
    (P.0 + east / M_LON, P.1 + north / M_LAT)
}

fn chart() -> (Chart, u32) {
    let mut cell = CellBuilder::new("ZZ5TURN1")
        .with_scale(20_000)
        .with_usage(5);
    let (w, e, s, n) = (-76.45, -76.30, 38.60, 38.75);
    let whole = [(w, s), (e, s), (e, n), (w, n)];
    cell.area("M_COVR", &whole, &[("CATCOV", "1")]);
    cell.area("DEPARE", &whole, &[("DRVAL1", "20"), ("DRVAL2", "50")]);
    let rock = cell.area(
        "LNDARE",
        &[
            at(-100.0, 30.0),
            at(-30.0, 30.0),
            at(-30.0, 100.0),
            at(-100.0, 100.0),
        ],
        &[],
    );
    (cell.decode().unwrap(), rock)
}

fn route(radius_m: Option<f64>) -> Route {
    let ll = |(lon, lat): (f64, f64)| LonLat::new(lon, lat);
    let mut corner = Waypoint::at(ll(P));
    corner.radius_m = radius_m;
    Route::new(
        None,
        vec![
            Waypoint::at(ll(at(0.0, 3000.0))),
            corner,
            Waypoint::at(ll(at(-4000.0, 0.0))),
        ],
    )
    .unwrap()
}

/// Draft 2 m, 10 m of clearance (the corridor either side of a leg).
fn vessel() -> VesselProfile {
    VesselProfile::new(2.0).with_clearance(10.0)
}

#[test]
fn the_corner_clears_the_rock_and_the_arc_does_not() {
    let (chart, rock) = chart();
    let options = CheckOptions::new(vessel());
    let corner = check(&[&chart], &route(None), &options).unwrap();
    assert!(
        corner.is_clean(),
        "{:?}",
        corner.dangers().collect::<Vec<_>>()
    );
    assert!(corner.turns.is_empty());
    let nearest = corner.clearance.as_ref().unwrap();
    assert_eq!(nearest.danger.rcid, rock);
    assert!(
        (nearest.distance_m() - 30.0).abs() < 0.5,
        "{}",
        nearest.distance_m()
    );

    let arc = check(&[&chart], &route(Some(300.0)), &options).unwrap();
    assert!(!arc.is_clean());
    assert_eq!(arc.severity(), Severity::Danger);
    let found: Vec<_> = arc.dangers().collect();
    assert!(!found.is_empty());
    for (leg, d) in &found {
        assert_eq!((d.class, d.rcid), (ObjectClass::LNDARE, rock));
        assert!(d.crossed && d.side == Side::OnLeg);
        // On the arc: the end of leg 1's sailed path or the start of leg 2's.
        let l = &arc.legs[*leg];
        let on_arc =
            d.along_m <= l.turns_m[0] + 1e-6 || d.along_m >= l.length_m - l.turns_m[1] - 1e-6;
        assert!(
            on_arc,
            "leg {leg}: {} m along, turns {:?}",
            d.along_m, l.turns_m
        );
    }
    let turn = &arc.turns[0];
    assert_eq!((arc.turns.len(), turn.waypoint), (1, 1));
    assert!(
        (turn.course_change_deg - 90.0).abs() < 0.1,
        "{}",
        turn.course_change_deg
    );
    assert_eq!(turn.checked_m, 300.0);
    assert!((turn.tangent_m - 300.0).abs() < 1.0);
    // The legs end where the arc takes over: 300 m short of the corner on each leg, plus
    // half the arc (π/4 · 300 m).
    let half = std::f64::consts::FRAC_PI_4 * 300.0;
    assert!(
        (arc.legs[0].length_m - (3000.0 - 300.0 + half)).abs() < 5.0,
        "{}",
        arc.legs[0].length_m
    );
    assert!((arc.legs[0].turns_m[1] - half).abs() < 0.5);
    assert_eq!(arc.legs[0].turns_m[0], 0.0);

    // The vessel's radius stands for a waypoint that gives none; a waypoint's own radius wins.
    let by_vessel = CheckOptions::new(vessel().with_turn_radius(300.0));
    let r = check(&[&chart], &route(None), &by_vessel).unwrap();
    assert_eq!(r.dangers().count(), found.len());
    let r = check(&[&chart], &route(Some(0.0)), &by_vessel).unwrap();
    assert!(r.is_clean() && r.turns.is_empty());
    // A tight turn, 8 m inside the corner, clears the rock too.
    let tight = check(&[&chart], &route(Some(20.0)), &options).unwrap();
    assert!(tight.is_clean());
    assert_eq!(tight.turns.len(), 1);
    assert_eq!(tight.severity(), Severity::Information);
}

#[test]
fn an_arc_too_large_for_its_legs_is_checked_smaller_and_said() {
    let (chart, _) = chart();
    // A tangent of 5 km does not fit a leg of 3 km: the leg's whole length is the tangent.
    let r = check(
        &[&chart],
        &route(Some(5000.0)),
        &CheckOptions::new(vessel()),
    )
    .unwrap();
    let turn = &r.turns[0];
    assert!(turn.is_reduced());
    assert!((turn.checked_m - 3000.0).abs() < 5.0, "{}", turn.checked_m);
    assert_eq!(turn.severity(), Severity::Warning);
    // The arc of 3 km passes 1.2 km inside the corner: far from the rock, and the check
    // has found nothing but the warning.
    assert!(r.is_clean());
    assert_eq!(r.severity(), Severity::Warning);
}
