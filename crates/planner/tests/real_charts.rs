//! End-to-end planning on the real NOAA charts in `tests/data/noaa`: the paper's Table 1 on
//! US4MD81M (0.005° cells as in the paper, and 50 m), the cross-cell Alaska pair, and endpoint
//! errors that say why. Run with `--nocapture` to see the tables.

use std::path::PathBuf;
use std::sync::OnceLock;

use encroute_grid::{build, GridSpec, NavGrid, VesselProfile};
use encroute_planner::{
    grid_path_cost, line_of_sight, metrics, plan, Algorithm, Endpoint, LonLat, PlanError,
    PlanOptions, Planner, Route,
};
use encroute_s57::{Chart, OpenOptions};

fn data(rel: &str) -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa"
    ))
    .join(rel)
}

fn chesapeake() -> &'static Chart {
    static CHART: OnceLock<Chart> = OnceLock::new();
    CHART.get_or_init(|| encroute_s57::open(data("US4MD81M/US4MD81M.000")).expect("US4MD81M"))
}

/// Safety depth 3 m: draft 2.5 m plus under-keel clearance 0.5 m; no area policy, as in the
/// paper (only the danger table decides), so Table 1's claims are about its method alone.
fn vessel() -> VesselProfile {
    VesselProfile::new(2.5)
        .with_ukc(0.5)
        .with_areas(encroute_grid::AreaPolicy::off())
}

fn grid_deg() -> &'static NavGrid {
    static G: OnceLock<NavGrid> = OnceLock::new();
    G.get_or_init(|| build(chesapeake(), &vessel(), &GridSpec::degrees(0.005)).expect("grid"))
}

fn grid_50m() -> &'static NavGrid {
    static G: OnceLock<NavGrid> = OnceLock::new();
    G.get_or_init(|| build(chesapeake(), &vessel(), &GridSpec::metres(50.0)).expect("grid"))
}

/// Off the Bay Bridge to the chart's southern edge (the main channel pair).
const START: LonLat = LonLat::new(-76.370, 38.990);
const GOAL: LonLat = LonLat::new(-76.349, 38.410);

fn indices(grid: &NavGrid, r: &Route) -> (Vec<u32>, Vec<u32>) {
    let f = |cells: &[encroute_grid::Cell]| {
        cells
            .iter()
            .map(|&c| grid.index(c).expect("route cell in grid") as u32)
            .collect::<Vec<u32>>()
    };
    (f(&r.path), f(&r.waypoint_cells))
}

/// Plans every algorithm with and without smoothing, checks the invariants of each route and
/// returns the routes keyed by (algorithm, smooth).
fn table(grid: &NavGrid, title: &str) -> Vec<(Algorithm, bool, Route)> {
    let mut planner = Planner::new(grid);
    let mut rows = Vec::new();
    println!("\n{title}: {} × {} cells", grid.width(), grid.height());
    println!("| algorithm | weights | smooth | NM | route nodes | traversed | hazards | turns | turn ° | clearance m |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for algorithm in Algorithm::ALL {
        for smooth in [false, true] {
            let options = PlanOptions {
                smooth,
                ..PlanOptions::new(algorithm)
            };
            let r = planner
                .plan(START, GOAL, &options)
                .expect("the channel is navigable");
            let m = &r.metrics;
            println!(
                "| {algorithm} | {} | {smooth} | {:.2} | {} | {} | {} | {} | {:.0} | {:.0} |",
                options.weights,
                m.distance_nm,
                m.route_nodes,
                m.nodes_traversed,
                m.potential_hazards,
                m.turns,
                m.total_turn_deg,
                m.min_clearance_m
            );
            let (path, wps) = indices(grid, &r);
            // The search's path stays in free cells; grid paths never cut a corner.
            if algorithm != Algorithm::ThetaStar {
                let c = grid_path_cost(grid, &path, options.weights);
                assert!(
                    (c - r.cost).abs() <= 1e-9 * c,
                    "{algorithm}: path cost {c} vs {}",
                    r.cost
                );
            }
            // Every leg of the final route touches only free cells.
            for pair in wps.windows(2) {
                assert!(
                    line_of_sight(grid, pair[0] as usize, pair[1] as usize),
                    "{algorithm}: leg {pair:?} is blocked"
                );
            }
            // Smoothing never adds a potential hazard.
            assert!(m.potential_hazards <= metrics::potential_hazards(grid, &path));
            assert_eq!(m.route_nodes, r.waypoints.len());
            rows.push((algorithm, smooth, r));
        }
    }
    rows
}

fn row(rows: &[(Algorithm, bool, Route)], a: Algorithm, smooth: bool) -> &Route {
    &rows
        .iter()
        .find(|r| r.0 == a && r.1 == smooth)
        .expect("row")
        .2
}

fn exact_costs_agree(grid: &NavGrid) {
    let mut planner = Planner::new(grid);
    let s = grid.index(grid.cell_of(START).unwrap()).unwrap();
    let g = grid.index(grid.cell_of(GOAL).unwrap()).unwrap();
    for weighted in [false, true] {
        let d = planner.search(Algorithm::Dijkstra, s, g, weighted).unwrap();
        let a = planner.search(Algorithm::AStar, s, g, weighted).unwrap();
        let ia = planner
            .search(Algorithm::ImprovedAStar, s, g, weighted)
            .unwrap();
        let t = planner
            .search(Algorithm::ThetaStar, s, g, weighted)
            .unwrap();
        assert!(
            (a.cost - d.cost).abs() <= 1e-9 * d.cost,
            "A* {} vs Dijkstra {}",
            a.cost,
            d.cost
        );
        assert!(
            (ia.cost - d.cost).abs() <= 1e-9 * d.cost,
            "improved A* {} vs Dijkstra {}",
            ia.cost,
            d.cost
        );
        assert!(a.expanded < d.expanded && ia.expanded < d.expanded);
        if !weighted {
            // Any-angle never costs more than the best grid path (same weight mode).
            assert!(t.cost <= d.cost);
        }
    }
}

fn paper_claims_hold(rows: &[(Algorithm, bool, Route)]) {
    let dijkstra = row(rows, Algorithm::Dijkstra, false);
    let astar = row(rows, Algorithm::AStar, false);
    let improved = row(rows, Algorithm::ImprovedAStar, true);
    let theta = row(rows, Algorithm::ThetaStar, true);
    let theta_raw = row(rows, Algorithm::ThetaStar, false);
    // Far fewer route nodes and turns than the unsmoothed grid searches.
    assert!(improved.metrics.route_nodes * 10 < dijkstra.metrics.route_nodes);
    assert!(improved.metrics.turns < astar.metrics.turns);
    // Shorter than unsmoothed A*; fewer nodes traversed than Dijkstra.
    assert!(improved.metrics.distance_nm < astar.metrics.distance_nm);
    assert!(improved.metrics.nodes_traversed < dijkstra.metrics.nodes_traversed);
    assert!(astar.metrics.nodes_traversed < dijkstra.metrics.nodes_traversed);
    // Fewer potential hazards than the unweighted searches; Theta* is the shortest.
    assert!(improved.metrics.potential_hazards < astar.metrics.potential_hazards);
    // Theta* (any-angle) is the shortest; smoothing's hazard pass may lengthen a route a
    // little to keep off a danger, never by more than 0.5 %.
    assert!(theta_raw.metrics.distance_nm <= improved.metrics.distance_nm + 1e-9);
    assert!(theta.metrics.distance_nm <= improved.metrics.distance_nm * 1.005);
    assert!(theta.metrics.potential_hazards <= improved.metrics.potential_hazards);
    // Smoothing leaves every route with at most one potential hazard (the 0.005° grid's
    // start lies in a bay two cells east of land, see `table1_at_0005_degrees`).
    for (algorithm, smoothed, route) in rows {
        if *smoothed {
            assert!(
                route.metrics.potential_hazards <= 1,
                "{algorithm:?} smoothed: {} hazards",
                route.metrics.potential_hazards
            );
        }
    }
    // Sanity of the distance: the pair is ~35 NM apart along the bay.
    assert!((34.0..38.0).contains(&improved.metrics.distance_nm));
}

#[test]
fn table1_at_0005_degrees() {
    let grid = grid_deg();
    let rows = table(grid, "US4MD81M, 0.005° cells");
    exact_costs_agree(grid);
    paper_claims_hold(&rows);
    // The start cell (38.990 N 76.370 W) lies in a bay with land two cells to its west; the
    // first leg of the improved A* route passes within one cell of it, the only hazard left.
    let improved = row(&rows, Algorithm::ImprovedAStar, true);
    assert_eq!(improved.metrics.potential_hazards, 1);
}

#[test]
fn table1_at_50_metres() {
    let grid = grid_50m();
    let rows = table(grid, "US4MD81M, 50 m cells");
    exact_costs_agree(grid);
    paper_claims_hold(&rows);
    // At 50 m the paper's claim holds: the smoothed improved A* and the any-angle route keep
    // a cell away from every danger.
    for algorithm in [Algorithm::ImprovedAStar, Algorithm::ThetaStar] {
        assert_eq!(row(&rows, algorithm, true).metrics.potential_hazards, 0);
    }
}

#[test]
fn endpoint_on_land_says_why_and_where_the_water_is() {
    let grid = grid_50m();
    // Kent Island, well inland.
    let land = LonLat::new(-76.30, 38.93);
    let err = plan(grid, land, GOAL, &PlanOptions::default()).unwrap_err();
    let text = err.to_string();
    assert!(
        text.starts_with("start 38.9300 N 76.3000 W lies on land (LNDARE, RCID "),
        "{text}"
    );
    assert!(
        text.contains("in US4MD81M); the nearest navigable water is "),
        "{text}"
    );
    let PlanError::Blocked {
        which,
        nearest: Some(n),
        ..
    } = err
    else {
        panic!("{text}")
    };
    assert_eq!(which, Endpoint::Start);
    assert!(n.distance_m > 100.0 && n.distance_m < 20_000.0);
    // Its nearest water is a pond or creek on the island: snapping there finds no route, and
    // the error says the endpoints are in separate waters.
    let opts = PlanOptions {
        snap: Some(n.distance_m + 1.0),
        ..PlanOptions::default()
    };
    let text = plan(grid, land, GOAL, &opts).unwrap_err().to_string();
    assert!(
        text.contains("the endpoints are in separate waters"),
        "{text}"
    );
    // Too small a snap distance is still an error, and says so.
    let opts = PlanOptions {
        snap: Some(n.distance_m / 2.0),
        ..PlanOptions::default()
    };
    let text = plan(grid, land, GOAL, &opts).unwrap_err().to_string();
    assert!(text.contains("farther than the snap distance"), "{text}");
    // The first land cell east of the start (behind the shallows of the shore): snapping
    // moves it into navigable water, says so, and the route is planned.
    let s = grid.cell_of(START).unwrap();
    let shore = (s.col..grid.width())
        .map(|c| encroute_grid::Cell::new(s.row, c))
        .find(|&c| {
            grid.reason(grid.index(c).unwrap()).is_some_and(|r| {
                matches!(
                    r,
                    encroute_grid::BlockCause::Danger {
                        class: encroute_s57::ObjectClass::LNDARE,
                        ..
                    }
                )
            })
        })
        .expect("land east of the start");
    let shore = grid.center_of(shore);
    let err = plan(grid, shore, GOAL, &PlanOptions::default()).unwrap_err();
    let PlanError::Blocked {
        nearest: Some(n), ..
    } = err
    else {
        panic!("{err}")
    };
    let opts = PlanOptions {
        snap: Some(n.distance_m + 1.0),
        ..PlanOptions::default()
    };
    let r = plan(grid, shore, GOAL, &opts).expect("snapped start plans");
    assert_eq!(r.snaps.len(), 1);
    assert_eq!(r.snaps[0].which, Endpoint::Start);
    assert!((r.snaps[0].distance_m - n.distance_m).abs() < 1e-6);
    assert!(r.snaps[0].distance_m < 5_000.0, "{}", r.snaps[0].distance_m);
    assert!(!grid.is_blocked(grid.index(grid.cell_of(r.snaps[0].to).unwrap()).unwrap()));
    // Outside the grid.
    let err = plan(
        grid,
        LonLat::new(-70.0, 38.9),
        GOAL,
        &PlanOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(
        err,
        PlanError::OutsideGrid {
            which: Endpoint::Start,
            ..
        }
    ));
}

#[test]
fn alaska_route_crosses_from_us5ak5si_into_us5ak5sj() {
    let mut chart = encroute_s57::open(data("US5AK5SI/US5AK5SI.000")).expect("SI");
    encroute_s57::open_files_into(
        &mut chart,
        &data("US5AK5SJ/US5AK5SJ.000"),
        &[],
        &OpenOptions::new(),
    )
    .expect("SJ");
    let grid = build(&chart, &vessel(), &GridSpec::metres(25.0)).expect("grid");
    let start = LonLat::new(-151.420, 59.585);
    let goal = LonLat::new(-151.255, 59.610);
    let bbox = |name: &str| {
        chart
            .cells
            .iter()
            .find(|c| c.name == name)
            .and_then(|c| c.bbox.map(|b| b.to_array()))
            .expect("bbox")
    };
    let (si, sj) = (bbox("US5AK5SI"), bbox("US5AK5SJ"));
    let inside =
        |b: [f64; 4], p: LonLat| p.lon >= b[0] && p.lon <= b[2] && p.lat >= b[1] && p.lat <= b[3];
    assert!(
        inside(si, start) && !inside(sj, start),
        "start lies in US5AK5SI only"
    );
    assert!(
        inside(sj, goal) && !inside(si, goal),
        "goal lies in US5AK5SJ only"
    );
    for algorithm in Algorithm::ALL {
        let r =
            plan(&grid, start, goal, &PlanOptions::new(algorithm)).expect("the pair is connected");
        let (path, wps) = indices(&grid, &r);
        for pair in wps.windows(2) {
            assert!(line_of_sight(&grid, pair[0] as usize, pair[1] as usize));
        }
        assert!(r.metrics.potential_hazards <= metrics::potential_hazards(&grid, &path));
        let direct = metrics::geodesic_length_m(&[start, goal]) / metrics::METRES_PER_NM;
        assert!(r.metrics.distance_nm >= direct * 0.99 && r.metrics.distance_nm < direct * 2.0);
        println!(
            "Alaska {algorithm}: {:.2} NM ({:.2} NM direct), {} waypoints, {} traversed, {} hazards, clearance {:.0} m",
            r.metrics.distance_nm, direct, r.metrics.route_nodes, r.metrics.nodes_traversed,
            r.metrics.potential_hazards, r.metrics.min_clearance_m
        );
    }
}

/// The distance in metres from the centre of `cell` to the nearest centre of a blocked cell,
/// looked for up to `radius` cells away (`radius` cells' width beyond).
fn distance_to_blocked(grid: &NavGrid, cell: encroute_grid::Cell, radius: i64) -> f64 {
    let (cw, ch) = grid.cell_size_m();
    let mut best = f64::INFINITY;
    for dr in -radius..=radius {
        for dc in -radius..=radius {
            let (r, c) = (i64::from(cell.row) + dr, i64::from(cell.col) + dc);
            if r < 0 || c < 0 || r >= i64::from(grid.height()) || c >= i64::from(grid.width()) {
                continue;
            }
            let i = r as usize * grid.width() as usize + c as usize;
            if grid.is_blocked(i) {
                best = best.min((dc as f64 * cw).hypot(dr as f64 * ch));
            }
        }
    }
    best.min(radius as f64 * cw)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn the_comfort_distance_keeps_the_main_route_further_from_dangers_for_little_length() {
    let plain = grid_50m();
    let comfort = build(
        chesapeake(),
        &vessel().with_comfort(300.0),
        &GridSpec::metres(50.0),
    )
    .unwrap();
    let opts = PlanOptions::new(Algorithm::ImprovedAStar);
    let a = plan(plain, START, GOAL, &opts).unwrap();
    let b = plan(&comfort, START, GOAL, &opts).unwrap();
    // Distances measured on the same (plain) grid, along every cell of each search path.
    // Where the comfort distance can matter: the path cells within twice its reach of a
    // blocked cell (the rest of the pair is open water kilometres wide).
    let away = |r: &Route| {
        let near: Vec<f64> = r
            .path
            .iter()
            .map(|&c| distance_to_blocked(plain, c, 60))
            .filter(|&d| d < 600.0)
            .collect();
        median(near)
    };
    let (da, db) = (away(&a), away(&b));
    let (la, lb) = (a.metrics.distance_nm, b.metrics.distance_nm);
    eprintln!("comfort 300 m: median distance {da:.0} m -> {db:.0} m, {la:.3} NM -> {lb:.3} NM");
    assert!(
        db > da * 1.2,
        "median distance to the nearest blocked cell {da} -> {db} m"
    );
    // The documented bound: at most 2 % longer on this pair.
    assert!(lb < la * 1.02, "{la} NM -> {lb} NM");
}
