//! Times one algorithm on the five benchmark pairs of US4MD81M at one cell size, with CPU
//! time so that a busy machine disturbs the numbers less than wall time:
//! `cargo run --release -p encroute-planner --example speed -- improved-astar 50 5`.

use std::error::Error;
use std::time::Instant;

use encroute_grid::{build, GridSpec, VesselProfile};
use encroute_planner::{nearest_free, Algorithm, LonLat, Planner};

const PAIRS: [((f64, f64), (f64, f64)); 5] = [
    ((38.990, 76.370), (38.410, 76.349)),
    ((38.960, 76.453), (38.629, 76.146)),
    ((38.760, 76.524), (38.526, 76.312)),
    ((38.859, 76.280), (38.436, 76.429)),
    ((38.701, 76.174), (38.985, 76.400)),
];

fn cpu_seconds() -> f64 {
    // /proc/self/stat fields 14 and 15: user and system time in clock ticks (100 Hz).
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = s.rsplit(')').next()?.to_string();
            let f: Vec<&str> = rest.split_whitespace().collect();
            Some((f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?) / 100.0)
        })
        .unwrap_or(0.0)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let algorithm: Algorithm = args.first().map_or("improved-astar", |s| s).parse()?;
    let size: f64 = args.get(1).map_or(Ok(50.0), |s| s.parse())?;
    let reps: usize = args.get(2).map_or(Ok(5), |s| s.parse())?;
    let chart = encroute_s57::open(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa/US4MD81M/US4MD81M.000"
    ))?;
    let grid = build(
        &chart,
        &VesselProfile::new(2.5).with_ukc(0.5),
        &GridSpec::metres(size),
    )?;
    let idx = |(lat, lon): (f64, f64)| {
        let p = LonLat::new(-lon, lat);
        let i = grid
            .cell_of(p)
            .and_then(|c| grid.index(c))
            .ok_or("pair outside grid")?;
        Ok::<usize, Box<dyn Error>>(if grid.is_blocked(i) {
            nearest_free(&grid, p).ok_or("no water")?.0
        } else {
            i
        })
    };
    let mut pairs = Vec::new();
    for (a, b) in PAIRS {
        pairs.push((idx(a)?, idx(b)?));
    }
    let mut planner = Planner::new(&grid);
    let mut expanded = 0;
    let (c0, t0) = (cpu_seconds(), Instant::now());
    for _ in 0..reps {
        for &(s, g) in &pairs {
            expanded += planner
                .search(algorithm, s, g, true)
                .map_or(0, |p| p.expanded);
        }
    }
    let n = (reps * pairs.len()) as f64;
    println!(
        "{algorithm} {size} m: {:.2} ms CPU, {:.2} ms wall per pair, {:.0} expanded per pair",
        (cpu_seconds() - c0) * 1e3 / n,
        t0.elapsed().as_secs_f64() * 1e3 / n,
        expanded as f64 / n
    );
    Ok(())
}
