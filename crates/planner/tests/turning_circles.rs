//! Turning circles on the real chart US4MD81M at 50 m for the default vessel of the issue
//! (draft 2.5 m, under-keel clearance 0.5 m, the default area policy): a 300 m turn radius
//! forces the route off a corner that the route without one cuts.

use std::sync::OnceLock;

use encroute_grid::{build, GridSpec, NavGrid, VesselProfile};
use encroute_planner::{line_of_sight, plan, turns, LonLat, PlanOptions, Route};

fn grid() -> &'static NavGrid {
    static G: OnceLock<NavGrid> = OnceLock::new();
    G.get_or_init(|| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/data/noaa/US4MD81M/US4MD81M.000"
        );
        let chart = encroute_s57::open(path).expect("US4MD81M");
        let vessel = VesselProfile::new(2.5).with_ukc(0.5);
        build(&chart, &vessel, &GridSpec::metres(50.0)).expect("grid")
    })
}

/// From off the Bay Bridge into the South River: round Thomas Point, the route turns in the
/// river's mouth a cell after its previous waypoint.
const FROM: LonLat = LonLat::new(-76.3708, 38.9911);
const TO: LonLat = LonLat::new(-76.5530, 38.9503);

fn cells(g: &NavGrid, r: &Route) -> Vec<u32> {
    r.waypoint_cells
        .iter()
        .map(|&c| g.index(c).expect("waypoint on the grid") as u32)
        .collect()
}

#[test]
fn a_300_m_radius_forces_the_route_off_a_corner_that_no_radius_cuts() {
    let flat = grid();
    let corners = plan(flat, FROM, TO, &PlanOptions::default()).unwrap();
    assert!(corners.turns.is_none());
    let w = cells(flat, &corners);
    let g = flat.clone().with_turn_radius(300.0).unwrap();
    let turned = plan(&g, FROM, TO, &PlanOptions::default()).unwrap();
    let t = turned
        .turns
        .as_ref()
        .expect("a route planned with a turn radius has turns");
    let tw = cells(&g, &turned);
    assert_eq!(t.radius_m, 300.0);
    assert!(t.mended > 0, "{t:?}");
    // Every arc is the full 300 m, in free water, and every leg in free cells.
    assert!(t.reduced.is_empty(), "{:?}", t.reduced);
    assert_eq!(t.radii_m.len(), tw.len());
    assert_eq!((t.radii_m[0], t.radii_m[tw.len() - 1]), (0.0, 0.0));
    for k in 1..tw.len() - 1 {
        assert_eq!(t.radii_m[k], 300.0);
        assert!(
            turns::arc_is_free(&g, (tw[k - 1], tw[k], tw[k + 1]), 300.0),
            "arc {k}"
        );
    }
    assert!(tw
        .windows(2)
        .all(|l| line_of_sight(&g, l[0] as usize, l[1] as usize)));
    // Corners of the route without a radius are gone: where a 300 m arc does not fit them
    // (in free water, within its legs) the route turns elsewhere, farther out. (Measured
    // with the smoothing of 2026-12-25: 2 corners mended in the river's mouth.)
    let moved: Vec<usize> = (1..w.len() - 1).filter(|&k| !tw.contains(&w[k])).collect();
    assert!(!moved.is_empty(), "no corner moved for 300 m: {w:?} {tw:?}");
    assert_eq!((tw[0], tw[tw.len() - 1]), (w[0], w[w.len() - 1]));
    // It is still the same passage: within 1 % of the length without a radius.
    let (a, b) = (corners.metrics.distance_nm, turned.metrics.distance_nm);
    assert!(
        (b - a).abs() <= 0.01 * a,
        "{a} NM without a radius, {b} NM with"
    );
    // A radius of 0 is no radius at all: the route is the one planned without.
    let zero = plan(
        &flat.clone().with_turn_radius(0.0).unwrap(),
        FROM,
        TO,
        &PlanOptions::default(),
    )
    .unwrap();
    assert_eq!((zero.waypoints, zero.turns), (corners.waypoints, None));
}

#[test]
fn the_demo_routes_staircase_holds_300_m_arcs_as_it_is() {
    // Small course changes on legs of 100–250 m: every 300 m arc fits and is free, so the
    // turns change no waypoint.
    let (from, to) = (LonLat::new(-76.370, 38.990), LonLat::new(-76.349, 38.410));
    let flat = plan(grid(), from, to, &PlanOptions::default()).unwrap();
    let g = grid().clone().with_turn_radius(300.0).unwrap();
    let turned = plan(&g, from, to, &PlanOptions::default()).unwrap();
    assert_eq!(turned.waypoints, flat.waypoints);
    let t = turned.turns.unwrap();
    assert_eq!((t.mended, t.reduced.len()), (0, 0));
}
