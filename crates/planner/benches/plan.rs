//! Search benchmarks on US4MD81M (safety depth 3 m: draft 2.5 m + under-keel clearance 0.5 m)
//! at 100 m, 50 m and 25 m, for the five pairs of the planner issue: Dijkstra, A*, the
//! improved A* and Theta*, all with safety weights, and the `pathfinding` crate's `dijkstra`
//! and `astar` on the same grid, the same move costs and (for `astar`) the same heuristic as
//! the improved A*. One iteration plans all five pairs.
//!
//! `cargo bench -p encroute-planner --bench plan` (set `PLAN_BENCH_SIZES=50` to run only
//! some sizes).

use std::hint::black_box;
use std::ops::Add;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use encroute_grid::{build, GridSpec, NavGrid, VesselProfile};
use encroute_planner::{improved_heuristic, nearest_free, Algorithm, LonLat, Planner, SearchSpace};
use pathfinding::num_traits::Zero;

/// The five benchmark pairs: (lat N, lon W) → (lat N, lon W).
const PAIRS: [((f64, f64), (f64, f64)); 5] = [
    ((38.990, 76.370), (38.410, 76.349)),
    ((38.960, 76.453), (38.629, 76.146)),
    ((38.760, 76.524), (38.526, 76.312)),
    ((38.859, 76.280), (38.436, 76.429)),
    ((38.701, 76.174), (38.985, 76.400)),
];

fn chart_path() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa"
    ))
    .join("US4MD81M/US4MD81M.000")
}

/// Flat indices of the pairs' cells, moved to the nearest navigable cell if needed.
fn endpoints(grid: &NavGrid) -> Vec<(usize, usize)> {
    let index = |(lat, lon): (f64, f64)| {
        let p = LonLat::new(-lon, lat);
        let i = grid
            .index(grid.cell_of(p).expect("pair inside the chart"))
            .expect("in grid");
        if grid.is_blocked(i) {
            nearest_free(grid, p).expect("navigable water exists").0
        } else {
            i
        }
    };
    PAIRS.iter().map(|&(a, b)| (index(a), index(b))).collect()
}

/// A cost for `pathfinding`: an `f64` with a total order.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cost(f64);
impl Eq for Cost {}
impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Cost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}
impl Add for Cost {
    type Output = Cost;
    fn add(self, o: Cost) -> Cost {
        Cost(self.0 + o.0)
    }
}
impl Zero for Cost {
    fn zero() -> Self {
        Cost(0.0)
    }
    fn is_zero(&self) -> bool {
        self.0 == 0.0
    }
}

/// The planner's move set and weighted costs (paper eq. 1), written against the public grid
/// API for `pathfinding`.
fn successors(grid: &NavGrid, i: usize) -> Vec<(usize, Cost)> {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (dx, dy) = grid.cell_size_m();
    let (r, c) = (i as i64 / w, i as i64 % w);
    let free = |r: i64, c: i64| {
        r >= 0 && c >= 0 && r < h && c < w && !grid.is_blocked((r * w + c) as usize)
    };
    let mut out = Vec::with_capacity(8);
    for (dr, dc) in [
        (-1, 0),
        (1, 0),
        (0, -1),
        (0, 1),
        (-1, -1),
        (-1, 1),
        (1, -1),
        (1, 1),
    ] {
        if !free(r + dr, c + dc) || (dr != 0 && dc != 0 && !(free(r + dr, c) && free(r, c + dc))) {
            continue;
        }
        let len = ((dr as f64 * dy).powi(2) + (dc as f64 * dx).powi(2)).sqrt();
        let j = ((r + dr) * w + c + dc) as usize;
        out.push((j, Cost(len * f64::from(grid.weight(j)))));
    }
    out
}

fn pos(grid: &NavGrid, i: usize) -> (f64, f64) {
    let (dx, dy) = grid.cell_size_m();
    let w = grid.width() as usize;
    (((i % w) as f64 + 0.5) * dx, ((i / w) as f64 + 0.5) * dy)
}

fn bench(c: &mut Criterion) {
    let chart = encroute_s57::open(chart_path()).expect("US4MD81M decodes");
    let vessel = VesselProfile::new(2.5).with_ukc(0.5);
    let sizes: Vec<f64> = std::env::var("PLAN_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![100.0, 50.0, 25.0]);
    for size in sizes {
        let grid = build(&chart, &vessel, &GridSpec::metres(size)).expect("grid builds");
        let pairs = endpoints(&grid);
        let mut planner = Planner::new(&grid);
        // Check once, outside the timed loops, that the exact searches agree.
        for &(s, g) in &pairs {
            let d = planner
                .search(Algorithm::Dijkstra, s, g, true)
                .expect("connected");
            let ia = planner
                .search(Algorithm::ImprovedAStar, s, g, true)
                .expect("connected");
            assert!((d.cost - ia.cost).abs() <= 1e-9 * d.cost);
            assert!(ia.expanded <= d.expanded);
            let (gs, gg) = (pos(&grid, s), pos(&grid, g));
            let pf = pathfinding::directed::astar::astar(
                &s,
                |&i| successors(&grid, i),
                |&i| Cost(improved_heuristic(pos(&grid, i), gs, gg)),
                |&i| i == g,
            )
            .expect("connected");
            assert!((pf.1 .0 - d.cost).abs() <= 1e-9 * d.cost);
        }
        let label = format!("{size}m");
        let mut group = c.benchmark_group(format!("five-pairs/{label}"));
        group.sample_size(10);
        for algorithm in Algorithm::ALL {
            group.bench_function(BenchmarkId::new(algorithm.name(), &label), |b| {
                b.iter(|| {
                    for &(s, g) in &pairs {
                        black_box(planner.search(algorithm, s, g, true));
                    }
                })
            });
        }
        group.bench_function(BenchmarkId::new("pathfinding-dijkstra", &label), |b| {
            b.iter(|| {
                for &(s, g) in &pairs {
                    black_box(pathfinding::directed::dijkstra::dijkstra(
                        &s,
                        |&i| successors(&grid, i),
                        |&i| i == g,
                    ));
                }
            })
        });
        group.bench_function(BenchmarkId::new("pathfinding-astar", &label), |b| {
            b.iter(|| {
                for &(s, g) in &pairs {
                    let (gs, gg) = (pos(&grid, s), pos(&grid, g));
                    black_box(pathfinding::directed::astar::astar(
                        &s,
                        |&i| successors(&grid, i),
                        |&i| Cost(improved_heuristic(pos(&grid, i), gs, gg)),
                        |&i| i == g,
                    ));
                }
            })
        });
        group.finish();
        let space = SearchSpace::for_grid(&grid);
        eprintln!(
            "{label}: {} × {} cells; search buffers {:.2} bytes/cell before a search, {:.2} after the improved A* on all pairs",
            grid.width(),
            grid.height(),
            space.memory_bytes() as f64 / grid.len() as f64,
            planner.space().memory_bytes() as f64 / grid.len() as f64
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
