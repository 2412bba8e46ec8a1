//! Keep-out and keep-in zones on the real chart US4MD81M: the main channel of the demo route
//! (off the Bay Bridge to the chart's southern edge) with a zone across it.

use std::sync::OnceLock;

use encroute::grid::{
    build_charts, build_optimistic, BlockCause, CellSize, GridSpec, NavGrid, VesselProfile, Zone,
};
use encroute::planner::{PlanError, PlanOptions, Route};
use encroute::s57::{Chart, LonLat, Polygon};
use encroute::{Encroute, Environment};

const FROM: LonLat = LonLat::new(-76.370, 38.990);
const TO: LonLat = LonLat::new(-76.349, 38.410);
/// A box across the channel at 38.70 N, where the route runs near 76.405 W and the channel is
/// navigable from 76.514 W to 76.359 W: it leaves water to the west.
const ACROSS: [f64; 4] = [-76.45, 38.68, -76.37, 38.72];

fn chart() -> &'static Chart {
    static C: OnceLock<Chart> = OnceLock::new();
    C.get_or_init(|| {
        encroute::s57::open(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/noaa/US4MD81M/US4MD81M.000"
        ))
        .expect("US4MD81M decodes")
    })
}

fn rect([w, s, e, n]: [f64; 4]) -> Polygon {
    Polygon {
        exterior: [(w, s), (e, s), (e, n), (w, n), (w, s)]
            .iter()
            .map(|&(lon, lat)| LonLat::new(lon, lat))
            .collect(),
        holes: vec![],
    }
}

/// No area policy: these tests measure what the zones do to a route, which the policy's
/// priced areas (the military practice areas beside the channel) would also move.
fn vessel() -> VesselProfile {
    VesselProfile::new(2.5)
        .with_ukc(0.5)
        .with_areas(encroute::grid::AreaPolicy::off())
}

fn env(vessel: VesselProfile) -> Environment {
    Encroute::builder()
        .decoded(chart().clone())
        .vessel(vessel)
        .cell(CellSize::Metres(50.0))
        .build()
        .expect("the grid builds")
}

fn plan(env: &Environment) -> Route {
    env.plan(FROM, TO, &PlanOptions::default())
        .expect("a route exists")
}

/// Metres from a position to the box (0 inside), on a local tangent plane (the box is a few
/// kilometres wide: the error is far below a metre).
fn distance_to_box(p: LonLat, [w, s, e, n]: [f64; 4]) -> f64 {
    let lat0 = (s + n) / 2.0;
    let mx = 111_320.0 * lat0.to_radians().cos();
    let dx = (w - p.lon).max(0.0).max(p.lon - e) * mx;
    let dy = (s - p.lat).max(0.0).max(p.lat - n) * 110_950.0;
    dx.hypot(dy)
}

/// The smallest distance from the legs between the waypoints to the box, each leg sampled at
/// 20,001 points (every metre or less on these legs).
fn route_distance_to_box(waypoints: &[LonLat], b: [f64; 4]) -> f64 {
    let mut best = f64::INFINITY;
    for leg in waypoints.windows(2) {
        let n = 20_000;
        for i in 0..=n {
            let t = f64::from(i) / f64::from(n);
            let p = LonLat::new(
                leg[0].lon + t * (leg[1].lon - leg[0].lon),
                leg[0].lat + t * (leg[1].lat - leg[0].lat),
            );
            best = best.min(distance_to_box(p, b));
        }
    }
    best
}

fn path_cells_free(env: &Environment, route: &Route) {
    let g = env.grid();
    for &c in &route.path {
        let i = g.index(c).expect("path cell in the grid");
        assert!(
            !g.is_blocked(i),
            "path cell {c:?} is blocked: {:?}",
            g.reason(i)
        );
        assert!(g.reason(i).is_none());
    }
}

#[test]
fn a_keep_out_zone_across_the_channel_moves_the_route_around_it() {
    let free = plan(&env(vessel()));
    assert!(
        route_distance_to_box(&free.waypoints, ACROSS) == 0.0,
        "the plain route crosses the box"
    );
    let zoned = env(vessel().with_keep_out(Zone::new("exercise area", vec![rect(ACROSS)])));
    let route = plan(&zoned);
    path_cells_free(&zoned, &route);
    let d = route_distance_to_box(&route.waypoints, ACROSS);
    assert!(d > 0.0, "the route touches the zone");
    let detour = route.metrics.distance_nm - free.metrics.distance_nm;
    println!(
        "plain {:.3} NM, around the zone {:.3} NM (+{detour:.3} NM), {d:.1} m from it",
        free.metrics.distance_nm, route.metrics.distance_nm
    );
    assert!(detour > 0.05 && detour < 5.0, "detour {detour} NM");
    let reasons = zoned.grid().reasons();
    assert!(reasons
        .iter()
        .any(|r| r.to_string() == "keep-out zone 'exercise area'"));
}

#[test]
fn a_keep_out_clearance_is_kept() {
    let zone = Zone::new("exercise area", vec![rect(ACROSS)]).with_clearance(300.0);
    let zoned = env(vessel().with_keep_out(zone));
    let route = plan(&zoned);
    path_cells_free(&zoned, &route);
    let d = route_distance_to_box(&route.waypoints, ACROSS);
    println!("{d:.1} m from the zone with a 300 m clearance");
    assert!(d >= 300.0, "{d} m");
    // The grid's band is the zone's clearance, not much more: a free cell within 400 m.
    assert!(d < 500.0, "{d} m");
}

#[test]
fn a_zone_closing_the_channel_leaves_no_route_and_an_endpoint_inside_is_refused() {
    let closed = Zone::new("closure", vec![rect([-76.60, 38.69, -76.20, 38.71])]);
    let e = env(vessel().with_keep_out(closed));
    let err = e.plan(FROM, TO, &PlanOptions::default()).unwrap_err();
    // The planner's own error names the zones of the grid; the facade explains it: the way
    // nearest to open crosses the zone, and leaving it out plans a route.
    let bare = encroute::planner::plan(e.grid(), FROM, TO, &PlanOptions::default()).unwrap_err();
    assert!(
        bare.to_string().ends_with(
            ": the endpoints are in separate waters on this grid, where keep-out zone 'closure' blocks cells"
        ),
        "{bare}"
    );
    let Some(PlanError::Explained(why)) = err.as_plan() else {
        panic!("{err}")
    };
    assert_eq!(why.opening.leave_out, ["closure"], "{err}");
    assert!(
        why.opening.draft.is_none() && why.opening.allow.is_empty(),
        "{err}"
    );
    assert!(
        err.to_string()
            .contains(", which lies in keep-out zone 'closure'. Leaving out the keep-out zone 'closure' opens it: with it, a route of "),
        "{err}"
    );

    let zoned = env(vessel().with_keep_out(Zone::new("exercise area", vec![rect(ACROSS)])));
    let inside = LonLat::new(-76.40, 38.70);
    let err = zoned.plan(inside, TO, &PlanOptions::default()).unwrap_err();
    let text = err.to_string();
    assert!(
        text.starts_with("start 38.7000 N 76.4000 W lies in keep-out zone 'exercise area'; the nearest navigable water is "),
        "{text}"
    );
    let ringed = env(vessel()
        .with_keep_out(Zone::new("exercise area", vec![rect(ACROSS)]).with_clearance(300.0)));
    let near = LonLat::new(-76.40, 38.6785);
    let err = ringed
        .plan(FROM, near, &PlanOptions::default())
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("lies within 300 m of keep-out zone 'exercise area'"),
        "{err}"
    );
}

#[test]
fn a_keep_in_zone_holds_the_whole_route() {
    // A corridor along the east side of the channel, 6 km wide.
    let corridor = [-76.43, 38.405, -76.34, 38.995];
    let inside = env(vessel().with_keep_in(Zone::new("survey box", vec![rect(corridor)])));
    let route = plan(&inside);
    path_cells_free(&inside, &route);
    for w in &route.waypoints {
        assert_eq!(
            distance_to_box(*w, corridor),
            0.0,
            "{w:?} outside the corridor"
        );
    }
    let g = inside.grid();
    let west = g
        .index(g.cell_of(LonLat::new(-76.48, 38.70)).unwrap())
        .unwrap();
    assert_eq!(
        g.reason(west).map(ToString::to_string).as_deref(),
        Some("outside the keep-in zone 'survey box'")
    );
    let outside = LonLat::new(-76.48, 38.70);
    let err = inside
        .plan(outside, TO, &PlanOptions::default())
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("lies outside the keep-in zone 'survey box'"),
        "{err}"
    );
}

/// Every free cell of the fine conservative grid has its centre in a free cell of the coarse
/// optimistic one: the coarse level loses no passage.
fn optimistic_keeps_every_free_cell(vessel: &VesselProfile) {
    let region = GridSpec::metres(50.0).with_bbox(38.60, -76.55, 38.80, -76.30);
    let fine = build_charts(&[chart()], vessel, &region).unwrap();
    let coarse_spec = GridSpec::degrees(0.004).with_bbox(38.60, -76.55, 38.80, -76.30);
    let coarse = build_optimistic(&[chart()], vessel, &coarse_spec).unwrap();
    let (mut free, mut zone_blocked) = (0usize, 0usize);
    for i in 0..coarse.len() {
        if matches!(
            coarse.reason(i),
            Some(BlockCause::KeepOut { .. } | BlockCause::OutsideKeepIn { .. })
        ) {
            zone_blocked += 1;
        }
    }
    for i in 0..fine.len() {
        if fine.is_blocked(i) {
            continue;
        }
        free += 1;
        let p = fine.center_of(fine.cell(i));
        let Some(c) = coarse.cell_of(p).and_then(|c| coarse.index(c)) else {
            continue;
        };
        assert!(
            !coarse.is_blocked(c),
            "{p:?} free at 50 m, blocked coarse: {:?}",
            coarse.reason(c)
        );
    }
    assert!(
        free > 10_000 && zone_blocked > 20,
        "{free} free, {zone_blocked} zone-blocked"
    );
    assert_zone_cells(&fine);
}

fn assert_zone_cells(g: &NavGrid) {
    assert!((0..g.len()).any(|i| matches!(
        g.reason(i),
        Some(BlockCause::KeepOut { .. } | BlockCause::OutsideKeepIn { .. })
    )));
}

#[test]
fn the_optimistic_level_never_blocks_what_the_conservative_grid_leaves_free() {
    let out = Zone::new("exercise area", vec![rect(ACROSS)]).with_clearance(150.0);
    optimistic_keeps_every_free_cell(&vessel().with_keep_out(out));
    let box_in = Zone::new("survey box", vec![rect([-76.50, 38.62, -76.36, 38.78])]);
    optimistic_keeps_every_free_cell(&vessel().with_clearance(30.0).with_keep_in(box_in));
}

#[test]
fn a_bad_zone_is_refused_naming_it() {
    let flat = Polygon {
        exterior: vec![LonLat::new(-76.4, 38.7), LonLat::new(-76.3, 38.7)],
        holes: vec![],
    };
    let err = Encroute::builder()
        .decoded(chart().clone())
        .vessel(vessel())
        .avoid(Zone::new("line", vec![flat]))
        .build()
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "keep-out zone 'line' polygon 1: its exterior has 2 distinct position(s); a ring needs at least 3"
    );
}

#[test]
fn a_keep_out_zone_across_a_portfolio_voyage_is_kept_clear_in_every_window() {
    use encroute::portfolio::{CacheLocation, PortfolioOptions};
    let md = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/noaa/US4MD81M/US4MD81M.000"
    );
    let zone = Zone::new("exercise area", vec![rect(ACROSS)]).with_clearance(200.0);
    let env = Encroute::portfolio([md])
        .options(PortfolioOptions {
            cache: CacheLocation::Off,
            ..Default::default()
        })
        .vessel(vessel())
        .avoid(zone)
        .cell_m(50.0)
        .levels(200_000, 40_000)
        .build()
        .unwrap();
    let route = env.plan(FROM, TO, &PlanOptions::default()).unwrap();
    assert_eq!(route.blocked_window(), None);
    assert!(route.legs.len() >= 2, "{} windows", route.legs.len());
    let d = route_distance_to_box(&route.waypoints, ACROSS);
    println!(
        "voyage in {} windows, {d:.1} m from the zone",
        route.legs.len()
    );
    assert!(d >= 200.0, "{d} m");
}
