//! End-to-end tests of routes on a portfolio: `plan route DIR` without `--cell` or `--bbox`
//! chooses the cells the route needs and plans at the resolution each chart calls for; the
//! Rust facade (`Encroute::portfolio`) does the same, and every window's part of the route stays
//! in free cells of its own conservative grid.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use encroute::grid::{CellSize, GridSpec, VesselProfile};
use encroute::planner::{Algorithm, PlanOptions};
use encroute::portfolio::{CacheLocation, PortfolioOptions};
use encroute::s57::LonLat;
use encroute::{Encroute, PortfolioEnvironment};
use serde_json::Value;

use common::{repo, MD};

/// The Great Lakes exchange set: 124 cells of bands 4–6.
const LAKES: &str = "tests/data/noaa-great-lakes/ENC_ROOT";
/// Annapolis harbour (1:12,000), inside US4MD81M.
const ANNAPOLIS: &str = "tests/data/noaa-cells/US5MD1MC/US5MD1MC.000";

/// Runs `plan` in the repository with its own index cache directory; must succeed.
fn plan_ok(cache: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(args)
        .env("ENCROUTE_CACHE_DIR", cache)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the plan binary runs");
    assert!(
        out.status.success(),
        "plan {args:?} failed ({:?}): {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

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
    // Straight along the parallel, across the seam at 78° W (0.06° of longitude at 43.4° N
    // is 2.62 NM).
    assert!(route.metrics.distance_nm < 2.7, "{:?}", route.metrics);
    let mid = env.grid().cell_of(LonLat::new(-78.00, 43.40)).unwrap();
    assert!(!env.grid().is_blocked(env.grid().index(mid).unwrap()));
}

#[test]
fn a_directory_of_several_regions_just_works() {
    let cache = tempfile::tempdir().unwrap();
    // The Maryland and Alaska cells lie 5,000 km apart: the route picks Maryland's.
    let out = plan_ok(
        cache.path(),
        &[
            "route",
            "tests/data/noaa",
            "--from",
            "38.990,-76.370",
            "--to",
            "38.410,-76.349",
            "--draft",
            "2.5",
            "--json",
            "-q",
        ],
    );
    let doc = json(&out);
    assert_eq!(doc["portfolio"]["cells_indexed"], 4);
    assert_eq!(doc["portfolio"]["cells_used"], 1);
    let d = doc["distance_nm"].as_f64().unwrap();
    assert!((34.8..37.5).contains(&d), "{d} NM");
    assert_eq!(doc["potential_hazards"], 0);
}

#[test]
fn the_index_is_cached_and_noticed_when_stale() {
    let cache = tempfile::tempdir().unwrap();
    let first = json(&plan_ok(cache.path(), &["info", LAKES, "--json", "-q"]));
    // 124 cells, 5 of them cancelled by NOAA (an update with EDTN 0).
    assert_eq!(first["cells"].as_array().unwrap().len(), 119);
    assert_eq!(first["cancelled"].as_array().unwrap().len(), 5);
    assert_eq!(first["index"]["summarised"], 124);
    let bands: Vec<u64> = first["bands"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["cells"].as_u64().unwrap())
        .collect();
    assert_eq!(bands, [26, 92, 1]);
    let second = json(&plan_ok(cache.path(), &["info", LAKES, "--json", "-q"]));
    assert_eq!(second["index"]["cached"], 124);
    assert_eq!(second["index"]["summarised"], 0);
    assert_eq!(first["cells"], second["cells"]);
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
