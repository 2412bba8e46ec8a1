//! One invariant: a planned route passes its own vector check with the same vessel and rule
//! options (`RouteCheck::obeys_rules`: no danger in any leg's corridor, no leg outside the
//! charts, no leg against a traffic lane, no keep-out zone entered and no keep-in zone left,
//! each within its clearance), and never enters the vessel's keep-out zone by an independent
//! test of its own box.
//!
//! Property-tested on US4MD81M at 100 m for every algorithm and vessels drawn with the ZOC
//! margin, the comfort distance, avoided, allowed and preferred areas, a hazard clearance, an
//! air draft, a keep-out zone and a keep-in zone. `PROPTEST_CASES` sets the number of cases (600 by default;
//! run it once with 10000 before a release).
//!
//! Through a portfolio too: US4MD81M and the Annapolis harbour cell US5MD1MC, routes from
//! the harbour to the bay south of it, planned in windows at each cell's resolution and joined
//! (a hundredth of the cases, at least 12), checked against both cells.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use encroute::grid::{AreaPolicy, AreaSelector, CellSize, NavGrid, VesselProfile, Zone};
use encroute::planner::{Algorithm, PlanOptions};
use encroute::portfolio::{CacheLocation, PortfolioOptions};
use encroute::s57::{LonLat, ObjectClass, Polygon};
use encroute::{Encroute, Environment, PortfolioEnvironment};
use proptest::prelude::*;

/// A keep-out square in the main channel off Kent Point, (west, south, east, north).
const KEEP_OUT: (f64, f64, f64, f64) = (-76.40, 38.80, -76.37, 38.82);

fn keep_out() -> Zone {
    let (w, s, e, n) = KEEP_OUT;
    let ring = [(w, s), (e, s), (e, n), (w, n), (w, s)];
    Zone::new(
        "trial area",
        vec![Polygon {
            exterior: ring.iter().map(|&(x, y)| LonLat::new(x, y)).collect(),
            holes: vec![],
        }],
    )
    .with_clearance(100.0)
}

/// A keep-in zone over most of the bay (west, south, east, north), the keep-out square
/// inside it.
const KEEP_IN: (f64, f64, f64, f64) = (-76.56, 38.45, -76.22, 38.98);

fn keep_in() -> Zone {
    let (w, s, e, n) = KEEP_IN;
    let ring = [(w, s), (e, s), (e, n), (w, n)];
    Zone::new(
        "survey box",
        vec![Polygon {
            exterior: ring.iter().map(|&(x, y)| LonLat::new(x, y)).collect(),
            holes: vec![],
        }],
    )
    .with_clearance(50.0)
}

fn class(acronym: &str) -> AreaSelector {
    AreaSelector::Class(ObjectClass::from_acronym(acronym).expect("an S-57 class"))
}

/// The vessel of option set `k` (0–7): each set turns several rules on.
fn vessel(k: u8) -> VesselProfile {
    let mut v = VesselProfile::new(2.5).with_ukc(0.5);
    let mut areas = AreaPolicy::new();
    if k & 1 != 0 {
        v = v.with_zoc_margin().with_clearance(30.0);
    }
    if k & 2 != 0 {
        areas = areas.avoid(class("CBLARE")).allow(class("CTNARE"));
        v = v.with_comfort(150.0).with_air_draft(10.0);
    }
    if k & 4 != 0 {
        areas = areas.prefer_routes();
        v = v.with_keep_out(keep_out()).with_keep_in(keep_in());
    }
    v.with_areas(areas)
}

fn env(k: u8) -> Arc<Environment> {
    static ENVS: OnceLock<Mutex<HashMap<u8, Arc<Environment>>>> = OnceLock::new();
    let envs = ENVS.get_or_init(|| Mutex::new(HashMap::new()));
    let mut envs = envs.lock().unwrap();
    envs.entry(k)
        .or_insert_with(|| {
            Arc::new(
                Encroute::builder()
                    .chart(PathBuf::from(concat!(
                        env!("CARGO_MANIFEST_DIR"),
                        "/tests/data/noaa/US4MD81M/US4MD81M.000"
                    )))
                    .vessel(vessel(k))
                    .cell(CellSize::Metres(100.0))
                    .build()
                    .expect("US4MD81M and its grid"),
            )
        })
        .clone()
}

/// Whether the straight lon/lat segment `a`–`b` meets the box `(w, s, e, n)` grown by
/// `margin` degrees.
fn meets_box(a: LonLat, b: LonLat, (w, s, e, n): (f64, f64, f64, f64), margin: f64) -> bool {
    (0..=200).any(|i| {
        let t = f64::from(i) / 200.0;
        let (x, y) = (a.lon + t * (b.lon - a.lon), a.lat + t * (b.lat - a.lat));
        x >= w - margin && x <= e + margin && y >= s - margin && y <= n + margin
    })
}

const ALGORITHMS: [Algorithm; 5] = [
    Algorithm::ImprovedAStar,
    Algorithm::AStar,
    Algorithm::Dijkstra,
    Algorithm::ThetaStar,
    Algorithm::Fast,
];

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(600);
    // CI draws the same cases every run (a fixed seed), so that a run fails for a change and
    // not by the draw; PROPTEST_RNG_SEED=N draws others, as the long runs before a release
    // do.
    let rng_seed = match std::env::var("PROPTEST_RNG_SEED") {
        Ok(_) => ProptestConfig::default().rng_seed,
        Err(_) => proptest::test_runner::RngSeed::Fixed(CI_SEED),
    };
    ProptestConfig {
        cases,
        rng_seed,
        ..ProptestConfig::default()
    }
}

/// The seed of CI's draw.
const CI_SEED: u64 = 20_261_225;

proptest! {
    #![proptest_config(config())]

    #[test]
    fn a_planned_route_passes_its_own_check(
        set in 0u8..8,
        algorithm in 0usize..5,
        smooth in any::<bool>(),
        ends in (any::<u64>(), any::<u64>()),
    ) {
        let env = env(set);
        let grid = env.grid();
        let (from, to) = (
            free_cell_in(grid, ends.0, EVERYWHERE).expect("a free cell"),
            free_cell_in(grid, ends.1, EVERYWHERE).expect("a free cell"),
        );
        let mut options = PlanOptions::new(ALGORITHMS[algorithm]);
        options.smooth = smooth;
        let Ok(route) = env.plan(from, to, &options) else {
            return Ok(()); // separate waters
        };
        let Some(check) = env.check_planned(&route).expect("the check runs") else {
            return Ok(()); // one waypoint
        };
        prop_assert!(
            check.obeys_rules(),
            "set {set} {:?} smooth={smooth} {from:?} → {to:?}: dangers {:#?}, zones {:#?}, against lanes {:#?}",
            ALGORITHMS[algorithm],
            check.dangers().collect::<Vec<_>>(),
            check.zones().collect::<Vec<_>>(),
            check.against_lanes().collect::<Vec<_>>()
        );
        if set & 4 != 0 {
            // 100 m of clearance is about 0.0009° of latitude; half of it is a safe margin
            // for the straight lon/lat test.
            for w in route.waypoints.windows(2) {
                prop_assert!(!meets_box(w[0], w[1], KEEP_OUT, 0.0004), "leg {w:?} enters the keep-out zone");
            }
        }
    }
}

/// Every position (west, south, east, north).
const EVERYWHERE: (f64, f64, f64, f64) = (-180.0, -90.0, 180.0, 90.0);

/// Inside US5MD1MC's coverage, Annapolis harbour (west, south, east, north).
const HARBOUR_BOX: (f64, f64, f64, f64) = (-76.50, 38.93, -76.43, 38.995);
/// The bay south and east of it, in US4MD81M only.
const BAY_BOX: (f64, f64, f64, f64) = (-76.45, 38.70, -76.30, 38.90);

fn portfolio(k: u8) -> Arc<PortfolioEnvironment> {
    static ENVS: OnceLock<Mutex<HashMap<u8, Arc<PortfolioEnvironment>>>> = OnceLock::new();
    let envs = ENVS.get_or_init(|| Mutex::new(HashMap::new()));
    let mut envs = envs.lock().unwrap();
    envs.entry(k)
        .or_insert_with(|| {
            let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
            let cells = [
                root.join("tests/data/noaa/US4MD81M/US4MD81M.000"),
                root.join("tests/data/noaa-cells/US5MD1MC/US5MD1MC.000"),
            ];
            let options = PortfolioOptions {
                cache: CacheLocation::Off,
                ..Default::default()
            };
            Arc::new(
                Encroute::portfolio(cells)
                    .options(options)
                    .vessel(vessel(k))
                    .build()
                    .expect("the two cells open"),
            )
        })
        .clone()
}

/// The centre of free cell number `n` (modulo them) of the grid among those in `bbox`.
fn free_cell_in(grid: &NavGrid, n: u64, (w, s, e, north): (f64, f64, f64, f64)) -> Option<LonLat> {
    let free: Vec<LonLat> = (0..grid.len())
        .filter(|&i| !grid.is_blocked(i))
        .map(|i| grid.center_of(grid.cell(i)))
        .filter(|p| (w..=e).contains(&p.lon) && (s..=north).contains(&p.lat))
        .collect();
    free.get((n % free.len().max(1) as u64) as usize).copied()
}

fn portfolio_config() -> ProptestConfig {
    ProptestConfig {
        cases: (config().cases / 100).max(12),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(portfolio_config())]

    #[test]
    fn a_portfolio_route_passes_its_own_check(
        set in 0u8..8,
        algorithm in 0usize..5,
        smooth in any::<bool>(),
        ends in (any::<u64>(), any::<u64>()),
    ) {
        let grid = env(set);
        let (Some(from), Some(to)) = (
            free_cell_in(grid.grid(), ends.0, HARBOUR_BOX),
            free_cell_in(grid.grid(), ends.1, BAY_BOX),
        ) else {
            return Ok(());
        };
        let env = portfolio(set);
        let mut options = PlanOptions::new(ALGORITHMS[algorithm]);
        options.smooth = smooth;
        let Ok(route) = env.plan(from, to, &options) else {
            return Ok(()); // an endpoint on a danger of the harbour cell, or separate waters
        };
        let Some(check) = env.check_planned(&route).expect("the check runs") else {
            return Ok(());
        };
        prop_assert!(
            check.obeys_rules(),
            "portfolio set {set} {:?} smooth={smooth} {from:?} → {to:?}: windows {:?}, dangers {:#?}, zones {:#?}, against lanes {:#?}",
            ALGORITHMS[algorithm],
            route.windows(),
            check.dangers().collect::<Vec<_>>(),
            check.zones().collect::<Vec<_>>(),
            check.against_lanes().collect::<Vec<_>>()
        );
    }
}
