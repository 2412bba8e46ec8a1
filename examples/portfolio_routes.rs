//! Routes of growing length across the Great Lakes exchange set, for docs/BENCHMARKS.md: the
//! index cold and warm, each route planned cold (its cells decoded) and warm (decoded cells
//! kept), the windows it used, and the peak memory of the process.
//!
//! ```sh
//! cargo run --release --example portfolio_routes -- index        # index cold, then warm
//! cargo run --release --example portfolio_routes -- route 2      # route 2 alone (peak memory)
//!                                                                 # 0–3 Lake Ontario, 4–5 West Coast
//! cargo run --release --example portfolio_routes -- single 45    # windows vs one grid at 45 m
//! ```

use std::time::Instant;

use encroute::grid::{GridSpec, VesselProfile};
use encroute::planner::PlanOptions;
use encroute::portfolio::{CacheLocation, Portfolio, PortfolioOptions};
use encroute::s57::{BBox, LonLat};
use encroute::{Encroute, PortfolioEnvironment};

const LAKES: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/noaa-great-lakes/ENC_ROOT"
);

/// Olcott harbour (US5NY25M, 1:10,000).
const OLCOTT: LonLat = LonLat::new(-78.7170, 43.3420);

/// Goals east of Olcott along Lake Ontario: offshore, Rochester harbour, Oswego harbour,
/// Sackets Harbor (the set's one berthing cell, 1:5,000).
const GOALS: [(&str, LonLat); 4] = [
    ("offshore, 10 NM", LonLat::new(-78.50, 43.40)),
    ("Rochester harbour", LonLat::new(-77.6038, 43.2637)),
    ("Oswego harbour", LonLat::new(-76.5120, 43.4620)),
    ("Sackets Harbor", LonLat::new(-76.1205, 43.9508)),
];

/// Off San Francisco, on the West Coast overview cell US1WC01M (band 1, 1:3,500,000).
const OFF_SAN_FRANCISCO: LonLat = LonLat::new(-123.20, 37.70);

/// Goals along and off the West Coast: about 200 NM north, and 600+ NM west.
const COAST: [(&str, LonLat); 2] = [
    ("coast, 200 NM north", LonLat::new(-124.60, 40.90)),
    ("ocean, 640 NM west", LonLat::new(-136.50, 40.00)),
];

const WEST_COAST: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/noaa-cells/US1WC01M"
);

fn vessel() -> VesselProfile {
    VesselProfile::new(2.5).with_ukc(0.5)
}

/// Peak resident memory of this process so far, MB (Linux), 0 where it cannot be read.
fn peak_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))?
                .split_whitespace()
                .nth(1)?
                .parse::<f64>()
                .ok()
        })
        .map_or(0.0, |kb| kb / 1024.0)
}

fn environment(cache: CacheLocation, cell_m: Option<f64>) -> PortfolioEnvironment {
    let mut b = Encroute::portfolio([LAKES])
        .options(PortfolioOptions {
            cache,
            ..Default::default()
        })
        .vessel(vessel());
    if let Some(m) = cell_m {
        b = b.cell_m(m);
    }
    b.build().expect("the Great Lakes set opens")
}

fn index() {
    let dir = std::env::temp_dir().join(format!("encroute-bench-{}", std::process::id()));
    let cache = CacheLocation::Dir(dir.clone());
    let options = PortfolioOptions {
        cache,
        ..Default::default()
    };
    for run in ["cold", "warm", "warm"] {
        let t = Instant::now();
        let p = Portfolio::open(&[LAKES], &options).expect("opens");
        println!(
            "index {run}: {} cells ({} cancelled) in {:.1} ms, {} from the cache",
            p.cells().len(),
            p.cancelled().len(),
            t.elapsed().as_secs_f64() * 1e3,
            p.stats().cached
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

fn route(k: usize) {
    let (root, from, (name, goal)) = match k.checked_sub(GOALS.len()) {
        None => (LAKES, OLCOTT, GOALS[k]),
        Some(c) => (WEST_COAST, OFF_SAN_FRANCISCO, COAST[c.min(COAST.len() - 1)]),
    };
    let env = Encroute::portfolio([root])
        .vessel(vessel())
        .build()
        .expect("the charts open");
    for run in ["cold", "warm"] {
        let t = Instant::now();
        let r = env
            .plan(from, goal, &PlanOptions::default())
            .expect("a route");
        let cells: usize = r.legs.iter().map(|l| l.grid.len()).sum();
        let sizes: Vec<String> = r.legs.iter().map(|l| format!("{}", l.cell_m)).collect();
        println!(
            "{name} {run}: {:.1} NM in {:.0} ms, {} cells used, coarse {}, {} windows (m: {}), {:.1} M window cells, {} hazards, peak {:.0} MB",
            r.metrics.distance_nm,
            t.elapsed().as_secs_f64() * 1e3,
            r.cells_used,
            r.coarse.as_ref().map_or("none".into(), |c| format!("{:.0} m × {}", c.cell_m, c.cells)),
            r.legs.len(),
            sizes.join("/"),
            cells as f64 / 1e6,
            r.metrics.potential_hazards,
            peak_mb()
        );
        assert_eq!(r.blocked_window(), None);
    }
}

/// The Sackets route in windows of `cell` metres against one grid of `cell` metres over the
/// same region (the portfolio's box of the endpoints padded as the route's first region).
fn single(cell: f64) {
    let (_, goal) = GOALS[3];
    // At a coarse fixed size the harbour endpoints may lie in blocked cells: both may move
    // up to 300 m.
    let options = PlanOptions {
        snap: Some(300.0),
        ..PlanOptions::default()
    };
    let env = environment(CacheLocation::Default, Some(cell));
    let t = Instant::now();
    let w = env.plan(OLCOTT, goal, &options).expect("a route");
    let windows_ms = t.elapsed().as_secs_f64() * 1e3;
    let windows_peak = peak_mb();
    let region = BBox::of_points(&w.waypoints)
        .expect("waypoints")
        .grow_m(5_000.0);
    let ids = env.portfolio().select(&region);
    let charts = env.portfolio().charts(&ids).expect("decoded");
    let mut chart = encroute::s57::Chart::default();
    for c in charts {
        chart.append(c.as_ref().clone());
    }
    let spec = GridSpec::metres(cell).with_region(region);
    let t = Instant::now();
    match encroute::Environment::new(chart, vessel(), spec) {
        Ok(one) => {
            let r = one
                .plan(OLCOTT, goal, &options)
                .expect("a route");
            println!(
                "{cell} m: windows {:.2} NM in {windows_ms:.0} ms (peak {windows_peak:.0} MB); one grid of {} × {} {:.2} NM in {:.0} ms (peak {:.0} MB); ratio {:.4}",
                w.metrics.distance_nm,
                one.grid().width(),
                one.grid().height(),
                r.metrics.distance_nm,
                t.elapsed().as_secs_f64() * 1e3,
                peak_mb(),
                w.metrics.distance_nm / r.metrics.distance_nm
            );
        }
        Err(e) => println!(
            "{cell} m: windows {:.2} NM in {windows_ms:.0} ms (peak {windows_peak:.0} MB); one grid: {e}",
            w.metrics.distance_nm
        ),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize| args.get(i).map(String::as_str);
    match (arg(0), arg(1).and_then(|s| s.parse::<f64>().ok())) {
        (Some("index"), _) => index(),
        (Some("route"), Some(k)) => route(k as usize),
        (Some("single"), Some(cell)) => single(cell),
        _ => {
            index();
            for k in 0..GOALS.len() + COAST.len() {
                route(k);
            }
            single(45.0);
        }
    }
}
