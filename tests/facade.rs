//! End-to-end tests of the facade (`Encroute::builder` → `Environment` → routes) on the real
//! NOAA charts in `tests/data/noaa`.

mod common;

use std::path::PathBuf;
use std::sync::OnceLock;

use common::isolated_water;

use encroute::grid::{CellSize, GridSpec, NavGrid, VesselProfile};
use encroute::planner::{
    line_of_sight, metrics, Algorithm, Endpoint, PlanError, PlanOptions, Route, METRES_PER_NM,
};
use encroute::s57::LonLat;
use encroute::{Encroute, Environment, Error};

fn noaa(rel: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/noaa")).join(rel)
}

/// Off the Bay Bridge, and the southern edge of US4MD81M.
const FROM: LonLat = LonLat::new(-76.370, 38.990);
const TO: LonLat = LonLat::new(-76.349, 38.410);
/// Kent Island, well inland.
const KENT_ISLAND: LonLat = LonLat::new(-76.30, 38.93);
/// Kent Point, the southern tip of Kent Island, on the main channel.
const KENT_POINT: LonLat = LonLat::new(-76.37, 38.84);

fn vessel() -> VesselProfile {
    // No area policy: these tests hold the paper's claims about its method (Table 1, a
    // smoothed route of few waypoints), which the policy's priced areas would change.
    VesselProfile::new(2.5)
        .with_ukc(0.5)
        .with_areas(encroute::grid::AreaPolicy::off())
}

fn bay(cell: CellSize) -> Environment {
    Encroute::builder()
        .chart(noaa("US4MD81M/US4MD81M.000"))
        .vessel(vessel())
        .cell(cell)
        .build()
        .expect("US4MD81M and its grid")
}

fn bay_50m() -> &'static Environment {
    static ENV: OnceLock<Environment> = OnceLock::new();
    ENV.get_or_init(|| bay(CellSize::Metres(50.0)))
}

fn bay_deg() -> &'static Environment {
    static ENV: OnceLock<Environment> = OnceLock::new();
    ENV.get_or_init(|| bay(CellSize::Degrees(0.005)))
}

fn alaska() -> &'static Environment {
    static ENV: OnceLock<Environment> = OnceLock::new();
    ENV.get_or_init(|| {
        Encroute::builder()
            .charts([noaa("US5AK5SI/US5AK5SI.000"), noaa("US5AK5SJ/US5AK5SJ.000")])
            .vessel(VesselProfile::new(2.0).with_ukc(0.5))
            .cell(CellSize::Metres(25.0))
            .build()
            .expect("the two Alaska cells and their grid")
    })
}

fn flat(grid: &NavGrid, cells: &[encroute::grid::Cell]) -> Vec<u32> {
    cells
        .iter()
        .map(|&c| grid.index(c).expect("route cell on the grid") as u32)
        .collect()
}

/// Geodesic distance between two positions, nautical miles.
fn crow_flies_nm(a: LonLat, b: LonLat) -> f64 {
    metrics::geodesic_length_m(&[a, b]) / METRES_PER_NM
}

/// Geodesic distance between a route's ends (the centres of the endpoints' cells): a lower
/// bound on its length.
fn ends_nm(route: &Route) -> f64 {
    let (a, b) = (
        route.waypoints.first().unwrap(),
        route.waypoints.last().unwrap(),
    );
    crow_flies_nm(*a, *b)
}

/// Checks what every route must be, independently of the facade: the search's path steps to
/// 8-neighbours through free cells, every leg between waypoints touches only free cells, the
/// ends lie in the endpoints' cells, and the reported figures match the waypoints.
fn assert_safe(grid: &NavGrid, route: &Route, from: LonLat, to: LonLat) {
    let path = flat(grid, &route.path);
    let wps = flat(grid, &route.waypoint_cells);
    assert!(wps.len() >= 2, "a route has at least two waypoints");
    for &k in &path {
        assert!(!grid.is_blocked(k as usize), "path cell {k} is blocked");
    }
    if route.options.algorithm != Algorithm::ThetaStar {
        for step in route.path.windows(2) {
            let (dr, dc) = (
                step[0].row.abs_diff(step[1].row),
                step[0].col.abs_diff(step[1].col),
            );
            assert!(dr <= 1 && dc <= 1 && dr + dc > 0, "{step:?} is not a move");
        }
    }
    for (i, leg) in wps.windows(2).enumerate() {
        assert!(
            line_of_sight(grid, leg[0] as usize, leg[1] as usize),
            "leg {i} of {} touches a blocked cell",
            route.options.algorithm
        );
    }
    assert_eq!(grid.cell_of(from), route.waypoint_cells.first().copied());
    assert_eq!(grid.cell_of(to), route.waypoint_cells.last().copied());
    let m = &route.metrics;
    assert_eq!(m.route_nodes, route.waypoints.len());
    let length = metrics::geodesic_length_m(&route.waypoints) / METRES_PER_NM;
    assert!(
        (length - m.distance_nm).abs() < 1e-9,
        "{length} vs {}",
        m.distance_nm
    );
    assert_eq!(m.potential_hazards, metrics::potential_hazards(grid, &wps));
    assert!(m.min_clearance_m > 0.0);
}

#[test]
fn the_main_channel_at_50_m_is_safe_and_plausible() {
    let env = bay_50m();
    let grid = env.grid();
    assert_eq!(env.chart().cells.len(), 1);
    assert_eq!(
        env.chart().cells[0].updates.len(),
        3,
        "updates .001-.003 applied"
    );
    let route = env
        .plan(FROM, TO, &PlanOptions::new(Algorithm::ImprovedAStar))
        .expect("the channel is navigable");
    assert_safe(grid, &route, FROM, TO);
    assert_eq!(env.blocked_leg(&route), None);
    let m = &route.metrics;
    // 0.58° of latitude apart: about 34.8 NM as the crow flies, a few per cent more by water.
    let direct = crow_flies_nm(FROM, TO);
    assert!((34.5..35.0).contains(&direct), "{direct}");
    assert!(
        m.distance_nm >= ends_nm(&route) && m.distance_nm < direct * 1.08,
        "{}",
        m.distance_nm
    );
    assert!(
        route.waypoints.len() <= 20,
        "{} waypoints",
        route.waypoints.len()
    );
    assert!(route.options.weights && route.options.smooth);
    // The smoothed route is no nearer the dangers than the search's path, and much safer
    // than the unweighted searches.
    let unsmoothed = env
        .plan(
            FROM,
            TO,
            &PlanOptions {
                smooth: false,
                ..route.options
            },
        )
        .unwrap();
    let astar = env
        .plan(FROM, TO, &PlanOptions::new(Algorithm::AStar))
        .unwrap();
    assert!(m.potential_hazards <= unsmoothed.metrics.potential_hazards);
    assert!(m.potential_hazards * 5 < astar.metrics.potential_hazards);
    assert!(m.min_clearance_m >= astar.metrics.min_clearance_m);
}

#[test]
fn table1_has_every_algorithm_with_and_without_smoothing() {
    for env in [bay_deg(), bay_50m()] {
        let grid = env.grid();
        let table = env.compare(FROM, TO).expect("the channel is navigable");
        assert_eq!(table.rows.len(), 2 * Algorithm::ALL.len());
        for (i, algorithm) in Algorithm::ALL.into_iter().enumerate() {
            for (j, smooth) in [false, true].into_iter().enumerate() {
                let r = &table.rows[2 * i + j];
                assert_eq!(r.options.algorithm, algorithm);
                assert_eq!(r.options.smooth, smooth);
                assert_eq!(r.options.weights, algorithm.default_weights());
                assert!(std::ptr::eq(table.get(algorithm, smooth).unwrap(), r));
                assert_safe(grid, r, FROM, TO);
            }
        }
        let row = |a, s| &table.get(a, s).unwrap().metrics;
        // Dijkstra and A* (both unweighted) find equally short grid paths; A* expands fewer.
        let (d, a) = (
            table.get(Algorithm::Dijkstra, false).unwrap(),
            table.get(Algorithm::AStar, false).unwrap(),
        );
        assert!((d.cost - a.cost).abs() <= 1e-9 * d.cost);
        assert!(a.metrics.nodes_traversed < d.metrics.nodes_traversed);
        // Smoothing leaves the search alone and cuts waypoints and turns.
        for algorithm in Algorithm::ALL {
            let (raw, smooth) = (row(algorithm, false), row(algorithm, true));
            assert_eq!(raw.nodes_traversed, smooth.nodes_traversed);
            assert!(smooth.route_nodes <= raw.route_nodes);
            assert!(smooth.distance_nm <= raw.distance_nm + 1e-9);
            assert!(smooth.potential_hazards <= raw.potential_hazards);
        }
        let improved = row(Algorithm::ImprovedAStar, true);
        assert!(improved.route_nodes * 10 < row(Algorithm::Dijkstra, false).route_nodes);
        assert!(improved.potential_hazards < row(Algorithm::AStar, false).potential_hazards);
        assert!(improved.turns < row(Algorithm::AStar, false).turns);
        // The table prints a heading and one aligned line per route.
        let text = table.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + 2 * Algorithm::ALL.len(), "{text}");
        assert!(lines[0].starts_with("algorithm") && lines[0].contains("potential hazards"));
        let width = lines[0].chars().count();
        assert!(lines.iter().all(|l| l.chars().count() == width), "{text}");
        assert!(
            lines[5].starts_with("improved-astar  on       off"),
            "{text}"
        );
    }
    // At 50 m the any-angle route keeps a cell away from every danger.
    let table = bay_50m().compare(FROM, TO).unwrap();
    assert_eq!(
        table
            .get(Algorithm::ThetaStar, true)
            .unwrap()
            .metrics
            .potential_hazards,
        0
    );
}

#[test]
fn many_routes_on_one_grid_and_a_new_vessel_on_one_chart() {
    let env = bay_deg();
    let options = PlanOptions::default();
    let mut planner = env.planner();
    let first = planner.plan(FROM, TO, &options).unwrap();
    let back = planner.plan(TO, FROM, &options).unwrap();
    let again = planner.plan(FROM, TO, &options).unwrap();
    assert_eq!(first.waypoints, again.waypoints);
    assert_eq!(
        first.waypoints,
        env.plan(FROM, TO, &options).unwrap().waypoints
    );
    // A move costs by the cell it enters, and the area policy's factors differ from cell to
    // cell, so the two directions may differ a little (by where each enters a priced area).
    assert!((first.cost - back.cost).abs() <= 1e-2 * first.cost);

    // A deeper vessel on the same decoded chart blocks more, never less.
    let mut deeper = env.clone();
    let spec = *env.spec();
    deeper
        .regrid(VesselProfile::new(6.0).with_ukc(1.0), spec)
        .unwrap();
    assert_eq!(deeper.vessel().draft, 6.0);
    assert_eq!(deeper.grid().len(), env.grid().len());
    assert!(deeper.grid().blocked_count() > env.grid().blocked_count());
    for i in 0..env.grid().len() {
        assert!(!env.grid().is_blocked(i) || deeper.grid().is_blocked(i));
    }
    // The old route checked against the new grid: a blocked leg is reported, or none.
    if let Some(leg) = deeper.blocked_leg(&first) {
        assert!(leg + 1 < first.waypoints.len());
    }
    // A failed regrid leaves the environment as it was.
    let e = deeper.regrid(vessel(), GridSpec::metres(0.0)).unwrap_err();
    assert!(matches!(e, Error::Grid(_)), "{e:?}");
    assert_eq!(deeper.vessel().draft, 6.0);
}

#[test]
fn across_the_seam_of_the_two_alaska_cells() {
    let env = alaska();
    assert_eq!(env.chart().cells.len(), 2);
    let (from, to) = (LonLat::new(-151.420, 59.585), LonLat::new(-151.255, 59.610));
    let seam = -151.35;
    let table = env.compare(from, to).expect("the two cells join");
    for r in &table.rows {
        assert_safe(env.grid(), r, from, to);
        assert!(r.waypoints.first().unwrap().lon < seam && r.waypoints.last().unwrap().lon > seam);
    }
    let improved = table.get(Algorithm::ImprovedAStar, true).unwrap();
    assert_eq!(improved.metrics.potential_hazards, 0);
    assert_eq!(env.blocked_leg(improved), None);
    let direct = crow_flies_nm(from, to);
    let d = improved.metrics.distance_nm;
    assert!(
        d >= ends_nm(improved) && d < direct * 1.1,
        "{d} NM, {direct} NM direct"
    );
}

/// The planner's explanation of a failed plan.
fn plan_error(result: Result<Route, Error>) -> PlanError {
    match result {
        Err(Error::Plan(e)) => *e,
        other => panic!("expected a planning error, got {other:?}"),
    }
}

#[test]
fn endpoints_that_cannot_be_used_say_why() {
    let env = bay_50m();
    let options = PlanOptions::default();
    // On land: which endpoint, what it is on, where the water is.
    match plan_error(env.plan(KENT_ISLAND, TO, &options)) {
        PlanError::Blocked {
            which: Endpoint::Start,
            reason: Some(reason),
            nearest: Some(nearest),
            ..
        } => {
            assert!(
                matches!(
                    reason.as_ref(),
                    encroute::grid::BlockCause::Danger {
                        class: encroute::s57::ObjectClass::LNDARE,
                        ..
                    }
                ),
                "{reason}"
            );
            assert!(nearest.distance_m > 100.0);
        }
        other => panic!("expected a blocked start, got {other:?}"),
    }
    // Snapping moves a start on the shore of the channel to the water, and says so.
    let e = env.plan(KENT_POINT, TO, &options).unwrap_err();
    match e.as_plan() {
        Some(PlanError::Blocked {
            nearest: Some(nearest),
            ..
        }) => {
            let snap = PlanOptions {
                snap: Some(nearest.distance_m + 1.0),
                ..options
            };
            let r = env.plan(KENT_POINT, TO, &snap).unwrap();
            assert_eq!(r.snaps.len(), 1);
            assert_eq!(r.snaps[0].which, Endpoint::Start);
            assert_eq!(r.waypoints[0], nearest.at);
            assert_eq!(env.blocked_leg(&r), None);
        }
        other => panic!("expected a blocked start, got {other:?}"),
    }
    // South of the chart: outside the grid.
    let south = LonLat::new(-76.349, 37.9);
    match plan_error(env.plan(FROM, south, &options)) {
        e @ PlanError::OutsideGrid {
            which: Endpoint::Goal,
            ..
        } => {
            let text = e.to_string();
            assert!(
                text.starts_with("goal 37.9000 N 76.3490 W lies outside"),
                "{text}"
            );
        }
        other => panic!("expected a goal outside the grid, got {other:?}"),
    }
    // Water that the channel does not reach.
    let pond = isolated_water(env.grid(), FROM);
    match plan_error(env.plan(FROM, pond, &options)) {
        e @ PlanError::Explained(_) => {
            assert!(e.to_string().contains("separate waters"), "{e}")
        }
        other => panic!("expected no path, got {other:?}"),
    }
    let nan_snap = PlanOptions {
        snap: Some(f64::NAN),
        ..options
    };
    assert!(matches!(
        plan_error(env.plan(FROM, TO, &nan_snap)),
        PlanError::InvalidOption { .. }
    ));
}

#[test]
fn charts_that_cannot_be_read_are_chart_errors() {
    let missing = Encroute::builder()
        .chart(noaa("US4MD81M/US4XX00X.000"))
        .build()
        .unwrap_err();
    assert!(matches!(missing, Error::Chart(_)), "{missing:?}");
    assert!(missing.to_string().contains("US4XX00X.000"), "{missing}");
    let not_s57 = Encroute::builder()
        .chart(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .build()
        .unwrap_err();
    assert!(matches!(not_s57, Error::Chart(_)), "{not_s57:?}");
    let bad_vessel = Encroute::builder()
        .chart(noaa("US5AK5QG/US5AK5QG.000"))
        .vessel(VesselProfile::new(-1.0))
        .build()
        .unwrap_err();
    assert!(matches!(bad_vessel, Error::Grid(_)), "{bad_vessel:?}");
}
