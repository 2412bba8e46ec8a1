//! End-to-end tests of routes on a portfolio: the Rust facade (`Encroute::portfolio`) chooses
//! the cells the route needs and plans at the resolution each chart calls for, and every
//! window's part of the route stays in free cells of its own conservative grid. `plan route DIR`
//! and `plan info DIR` are tested in `crates/cli/tests/portfolio_cli.rs`.

mod common;

use std::path::PathBuf;

use encroute::grid::{CellSize, GridSpec, VesselProfile};
use encroute::planner::{Algorithm, PlanOptions};
use encroute::portfolio::{CacheLocation, PortfolioOptions};
use encroute::s57::LonLat;
use encroute::{Encroute, PortfolioEnvironment};

use common::{repo, MD};

/// The Great Lakes exchange set: 124 cells of bands 4–6.
const LAKES: &str = "tests/data/noaa-great-lakes/ENC_ROOT";
/// Annapolis harbour (1:12,000), inside US4MD81M.
const ANNAPOLIS: &str = "tests/data/noaa-cells/US5MD1MC/US5MD1MC.000";

fn portfolio(paths: &[PathBuf], vessel: VesselProfile) -> PortfolioEnvironment {
    Encroute::portfolio(paths.iter().cloned())
        .options(PortfolioOptions {
            cache: CacheLocation::Off,
            ..Default::default()
        })
        .vessel(vessel)
        .build()
        .expect("the portfolio opens")
}

fn vessel() -> VesselProfile {
    VesselProfile::new(2.5).with_ukc(0.5)
}

fn geodesic_nm(a: LonLat, b: LonLat) -> f64 {
    encroute::planner::metrics::geodesic_length_m(&[a, b]) / 1852.0
}

#[test]
fn a_route_into_annapolis_harbour_is_planned_at_harbour_resolution() {
    let env = portfolio(&[repo(MD), repo(ANNAPOLIS)], vessel());
    let (from, to) = (LonLat::new(-76.400, 38.930), LonLat::new(-76.4768, 38.9762));
    let route = env.plan(from, to, &PlanOptions::default()).unwrap();
    assert_eq!(route.blocked_window(), None);
    assert_eq!(route.metrics.potential_hazards, 0, "{:?}", route.metrics);
    // US5MD1MC is compiled at 1:12,000: 6 m cells.
    assert!(
        route.legs.iter().all(|l| l.cell_m == 6.0),
        "{:?}",
        route.windows()
    );
    assert_eq!(route.cells_used, 2);
    let d = route.metrics.distance_nm;
    assert!(d >= geodesic_nm(from, to) && d < 8.0, "{d} NM");
    let (first, last) = (route.waypoints[0], *route.waypoints.last().unwrap());
    assert!(geodesic_nm(first, from) * 1852.0 < 6.0 && geodesic_nm(last, to) * 1852.0 < 6.0);
}

#[test]
fn the_repro_of_the_seam_between_three_lake_cells_plans() {
    // US4NY24M is cancelled (its update 1 has EDTN 0): the builder leaves it out, as a
    // portfolio does, and the route runs on the two cells in force.
    let cells: Vec<PathBuf> = ["US4NY2GH", "US4NY2GI", "US4NY24M"]
        .iter()
        .map(|c| repo(&format!("{LAKES}/{c}/{c}.000")))
        .collect();
    let env = Encroute::builder()
        .charts(cells)
        .vessel(VesselProfile::new(2.5))
        .spec(GridSpec::metres(50.0).with_bbox(43.30, -78.10, 43.50, -77.90))
        .build()
        .unwrap();
    let route = env
        .plan(
            LonLat::new(-78.03, 43.40),
            LonLat::new(-77.97, 43.40),
            &PlanOptions::default(),
        )
        .unwrap();
    assert_eq!(env.blocked_leg(&route), None);
    let names: Vec<&str> = env.chart().cells.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["US4NY2GH", "US4NY2GI"]);
    assert!(env
        .chart()
        .problems
        .iter()
        .any(|p| p.to_string().contains("US4NY24M") && p.to_string().contains("cancel")));
    // Straight along the parallel, across the seam at 78° W (0.06° of longitude at 43.4° N
    // is 2.62 NM).
    assert!(route.metrics.distance_nm < 2.7, "{:?}", route.metrics);
    let mid = env.grid().cell_of(LonLat::new(-78.00, 43.40)).unwrap();
    assert!(!env.grid().is_blocked(env.grid().index(mid).unwrap()));
}

#[test]
fn a_route_along_lake_ontario_from_harbour_to_harbour() {
    let env = portfolio(&[repo(LAKES)], vessel());
    // From Olcott harbour (US5NY25M, 1:10,000) to Sackets Harbor (US6NY27M, 1:5,000), over
    // 100 NM along the lake.
    let (from, to) = (OLCOTT, SACKETS);
    let route = env.plan(from, to, &PlanOptions::default()).unwrap();
    assert_eq!(route.blocked_window(), None);
    assert!(route.metrics.distance_nm > 100.0, "{:?}", route.metrics);
    let harbour = |p: LonLat| {
        let cell = &env.portfolio().cells()[env.portfolio().governing(p).unwrap()];
        cell.info.intended_usage
    };
    assert_eq!((harbour(from), harbour(to)), (5, 6));
    // Harbour resolution at both ends, coarser offshore.
    let sizes: Vec<f64> = route.legs.iter().map(|l| l.cell_m).collect();
    assert!(
        sizes[0] <= 6.0 && *sizes.last().unwrap() <= 6.0,
        "{sizes:?}"
    );
    assert!(sizes.iter().any(|&s| s >= 40.0), "{sizes:?}");
}

const OLCOTT: LonLat = LonLat::new(-78.7170, 43.3420);
const SACKETS: LonLat = LonLat::new(-76.1205, 43.9508);

#[test]
fn windows_cost_within_one_percent_of_one_fine_grid() {
    // A route cut into several windows against the same route on one grid of the same cell
    // size over the same charts.
    let (from, to) = (LonLat::new(-76.370, 38.990), LonLat::new(-76.349, 38.410));
    let options = PlanOptions::new(Algorithm::ImprovedAStar);
    let env = Encroute::portfolio([repo(MD)])
        .options(PortfolioOptions {
            cache: CacheLocation::Off,
            ..Default::default()
        })
        .vessel(vessel())
        .cell_m(50.0)
        .levels(200_000, 40_000)
        .build()
        .unwrap();
    let windows = env.plan(from, to, &options).unwrap();
    assert!(windows.legs.len() >= 3, "{:?}", windows.windows());
    assert_eq!(windows.blocked_window(), None);
    let single = Encroute::builder()
        .chart(repo(MD))
        .vessel(vessel())
        .cell(CellSize::Metres(50.0))
        .build()
        .unwrap()
        .plan(from, to, &options)
        .unwrap();
    let ratio = windows.metrics.distance_nm / single.metrics.distance_nm;
    println!(
        "windows {:.3} NM in {} windows, one grid {:.3} NM: ratio {ratio:.4}",
        windows.metrics.distance_nm,
        windows.legs.len(),
        single.metrics.distance_nm
    );
    assert!(ratio < 1.01, "ratio {ratio}");
}

#[cfg(unix)]
#[test]
fn a_directory_of_linked_regions_maryland_alaska_and_the_great_lakes() {
    // Users keep downloads as folders of links: Maryland and Alaska cells, and a whole
    // exchange set, 1,000 to 5,000 km apart, under one root.
    let root = tempfile::tempdir().unwrap();
    let link = |target: &str, name: &str| {
        std::os::unix::fs::symlink(repo(target), root.path().join(name)).unwrap()
    };
    link("tests/data/noaa", "noaa");
    link("tests/data/noaa-cells/US5MD1MC", "annapolis");
    link(LAKES, "lakes");
    let env = portfolio(&[root.path().to_path_buf()], vessel());
    assert_eq!(env.portfolio().cells().len(), 4 + 1 + 119);
    // In Maryland, into Annapolis harbour: two cells used.
    let md = env
        .plan(
            LonLat::new(-76.400, 38.930),
            LonLat::new(-76.4768, 38.9762),
            &PlanOptions::default(),
        )
        .unwrap();
    assert_eq!((md.cells_used, md.blocked_window()), (2, None));
    // In Alaska, across the seam of the two Kachemak Bay cells.
    let ak = env
        .plan(
            LonLat::new(-151.420, 59.585),
            LonLat::new(-151.255, 59.610),
            &PlanOptions::default(),
        )
        .unwrap();
    assert_eq!(ak.blocked_window(), None);
    assert!(ak.cells_used <= 3, "{}", ak.cells_used);
    // Between two regions there is no water: outside every chart's coverage in between is not
    // the question; the goal is simply unreachable.
    let e = env
        .plan(
            LonLat::new(-76.400, 38.930),
            LonLat::new(-151.420, 59.585),
            &PlanOptions::default(),
        )
        .unwrap_err();
    assert!(e.as_plan().is_some(), "{e}");
    // A position off every chart names the charts' extent.
    let e = env
        .plan(
            LonLat::new(-40.0, 30.0),
            LonLat::new(-76.4768, 38.9762),
            &PlanOptions::default(),
        )
        .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("start 30.0000 N 40.0000 W lies outside every chart's coverage"),
        "{e}"
    );
}

#[test]
fn a_coarse_level_that_disagrees_with_the_fine_one_still_gives_a_safe_route() {
    // Coarse cells of about 450 m over the Annapolis approach: narrower than the harbour's
    // channels and larger than its shoals. The optimistic coarse path crosses water the fine
    // level blocks; the windows find the way around it.
    let (from, to) = (LonLat::new(-76.400, 38.930), LonLat::new(-76.4768, 38.9762));
    let paths = [repo(MD), repo(ANNAPOLIS)];
    let build = |levels: (u64, u64)| {
        Encroute::portfolio(paths.iter().cloned())
            .options(PortfolioOptions {
                cache: CacheLocation::Off,
                ..Default::default()
            })
            .vessel(vessel())
            .levels(levels.0, levels.1)
            .build()
            .unwrap()
    };
    let fine = build((1_500_000, 4_000_000))
        .plan(from, to, &PlanOptions::default())
        .unwrap();
    assert_eq!(fine.legs.len(), 1, "one window holds the whole region");
    let coarse = build((700, 2_000_000));
    let route = coarse.plan(from, to, &PlanOptions::default()).unwrap();
    let level = route.coarse.as_ref().expect("a coarse level");
    assert!(level.cell_m > 300.0, "{}", level.cell_m);
    assert!(route.legs.len() >= 2);
    assert_eq!(route.blocked_window(), None);
    // The disagreement is real: some coarse path cell centre is blocked at the fine level.
    let grid = &fine.legs[0].grid;
    let blocked = level.path.iter().filter(|&&p| {
        grid.cell_of(p)
            .and_then(|c| grid.index(c))
            .is_some_and(|i| grid.is_blocked(i))
    });
    assert!(blocked.count() > 0);
    let ratio = route.metrics.distance_nm / fine.metrics.distance_nm;
    assert!((0.99..1.05).contains(&ratio), "ratio {ratio}");
}

#[test]
fn routes_longer_than_a_projection_zone_across_the_west_coast_overview() {
    // US1WC01M (band 1, 1:3,500,000) charts the whole West Coast: 600+ NM west across 13° of
    // longitude and north along the coast, each window in its own projection.
    let env = portfolio(&[repo("tests/data/noaa-cells/US1WC01M")], vessel());
    for (from, to) in [
        (LonLat::new(-123.20, 37.70), LonLat::new(-136.5, 40.0)),
        (LonLat::new(-123.20, 37.70), LonLat::new(-125.20, 47.70)),
    ] {
        let route = env.plan(from, to, &PlanOptions::default()).unwrap();
        assert_eq!(route.blocked_window(), None);
        let direct = geodesic_nm(from, to);
        let d = route.metrics.distance_nm;
        assert!(
            direct > 600.0 && d >= direct && d < direct * 1.02,
            "{d} NM against {direct}"
        );
        // 1:3,500,000 calls for 1,750 m: clamped to 500 m; the coarse level is in degrees.
        assert!(route.legs.iter().all(|l| l.cell_m == 500.0));
        assert!(route.coarse.is_some());
        for l in &route.legs {
            let (w_m, _) = l.grid.cell_size_m();
            assert!(
                (w_m - 500.0).abs() < 1.0,
                "a metric window of 500 m cells: {w_m}"
            );
        }
    }
}

#[test]
fn of_two_copies_of_a_cell_the_route_decodes_the_newer_only() {
    // US4MD81M twice: as first issued in `a`, with its three updates in `b`.
    let root = tempfile::tempdir().unwrap();
    let (a, b) = (
        root.path().join("a/US4MD81M"),
        root.path().join("b/US4MD81M"),
    );
    for dir in [&a, &b] {
        std::fs::create_dir_all(dir).unwrap();
    }
    for n in 0..=3 {
        let name = format!("US4MD81M.00{n}");
        let from = repo(&format!("tests/data/noaa/US4MD81M/{name}"));
        if n == 0 {
            std::fs::copy(&from, a.join(&name)).unwrap();
        }
        std::fs::copy(&from, b.join(&name)).unwrap();
    }
    let env = portfolio(&[root.path().to_path_buf()], vessel());
    let p = env.portfolio();
    assert_eq!(p.cells().len(), 1);
    assert_eq!(p.cells()[0].info.path, b.join("US4MD81M.000"));
    assert_eq!(p.superseded()[0].cell.info.path, a.join("US4MD81M.000"));
    let (from, to) = (LonLat::new(-76.370, 38.990), LonLat::new(-76.349, 38.410));
    let route = env.plan(from, to, &PlanOptions::default()).unwrap();
    assert_eq!(route.cells_used, 1);
    let decoded = p.charts(&[0]).unwrap();
    assert_eq!(decoded[0].cells[0].update, 3);
    assert_eq!(p.decoded_count(), 1);
    let newer_only = portfolio(&[b], vessel())
        .plan(from, to, &PlanOptions::default())
        .unwrap();
    assert_eq!(route.waypoints, newer_only.waypoints);
}
