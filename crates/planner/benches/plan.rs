//! Search benchmarks on US4MD81M (safety depth 3 m: draft 2.5 m + under-keel clearance 0.5 m)
//! at 100 m, 50 m and 25 m, for the five pairs of the planner issue: Dijkstra, A*, the
//! improved A*, Theta* and the fast search, all with safety weights; the fast search with 8
//! landmarks (`fast-landmarks`, computed once before timing); the cost-to-go fields
//! (`field-to`: one per goal; `route-from`: the five paths read off fields computed before;
//! `route-from-smoothed`: the whole `Field::route_from`, smoothing and metrics included);
//! and the `pathfinding` crate's `dijkstra` and `astar` on the same grid, the same move
//! costs and (for `astar`) the same heuristic as the improved A*. One iteration plans all
//! five pairs.
//!
//! `cargo bench -p encroute-planner --bench plan` (set `PLAN_BENCH_SIZES=50` to run only
//! some sizes).

mod support;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::time::Instant;

use encroute_planner::{improved_heuristic, Algorithm, PlanOptions, Planner, SearchSpace};
use support::{bay_grid, endpoints, pos, successors, us4md81m, Cost};

fn bench(c: &mut Criterion) {
    let chart = encroute_s57::open(us4md81m()).expect("US4MD81M decodes");
    let sizes: Vec<f64> = std::env::var("PLAN_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![100.0, 50.0, 25.0]);
    for size in sizes {
        let grid = bay_grid(&chart, size).expect("grid builds");
        let pairs = endpoints(&grid).expect("the pairs lie in navigable water");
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
            let f = planner
                .search(Algorithm::Fast, s, g, true)
                .expect("connected");
            assert!((f.cost - d.cost).abs() <= 1e-9 * d.cost);
        }
        let t0 = Instant::now();
        let mut with_landmarks = Planner::new(&grid).with_landmarks(8);
        let landmarks_s = t0.elapsed().as_secs_f64();
        let options = PlanOptions::new(Algorithm::Fast);
        let goal_at = |g: usize| grid.center_of(grid.cell(g));
        let start_at = |s: usize| grid.center_of(grid.cell(s));
        let t0 = Instant::now();
        let fields: Vec<_> = pairs
            .iter()
            .map(|&(_, g)| {
                Planner::new(&grid)
                    .field_to(goal_at(g), &options)
                    .expect("free")
            })
            .collect();
        let fields_s = t0.elapsed().as_secs_f64();
        for (&(s, g), field) in pairs.iter().zip(&fields) {
            let d = planner
                .search(Algorithm::Dijkstra, s, g, true)
                .expect("connected");
            let l = with_landmarks
                .search(Algorithm::Fast, s, g, true)
                .expect("connected");
            let r = field.path_from(s).expect("connected");
            assert!((l.cost - d.cost).abs() <= 1e-9 * d.cost);
            assert!((r.cost - d.cost).abs() <= 1e-9 * d.cost);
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
        group.bench_function(BenchmarkId::new("fast-landmarks", &label), |b| {
            b.iter(|| {
                for &(s, g) in &pairs {
                    black_box(with_landmarks.search(Algorithm::Fast, s, g, true));
                }
            })
        });
        group.bench_function(BenchmarkId::new("field-to", &label), |b| {
            let mut p = Planner::new(&grid);
            b.iter(|| {
                for &(_, g) in &pairs {
                    black_box(p.field_to(goal_at(g), &options).expect("free").reached());
                }
            })
        });
        group.bench_function(BenchmarkId::new("route-from", &label), |b| {
            b.iter(|| {
                for (&(s, _), field) in pairs.iter().zip(&fields) {
                    black_box(field.path_from(s));
                }
            })
        });
        group.bench_function(BenchmarkId::new("route-from-smoothed", &label), |b| {
            b.iter(|| {
                for (&(s, _), field) in pairs.iter().zip(&fields) {
                    black_box(field.route_from(start_at(s)).expect("connected"));
                }
            })
        });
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
            "{label}: {} × {} cells; search buffers {:.2} bytes/cell before a search, {:.2} after every search of the bench",
            grid.width(),
            grid.height(),
            space.memory_bytes() as f64 / grid.len() as f64,
            planner.space().memory_bytes() as f64 / grid.len() as f64
        );
        for &(s, g) in &pairs {
            black_box(planner.search(Algorithm::Fast, s, g, true));
        }
        eprintln!(
            "{label}: fast search buffers {:.2} bytes/cell after all pairs; 8 landmarks in {:.2} s, {:.2} bytes/cell; 5 fields in {:.2} s, {:.2} bytes/cell each",
            planner.space().memory_bytes() as f64 / grid.len() as f64,
            landmarks_s,
            with_landmarks.landmarks().map_or(0, |l| l.memory_bytes()) as f64 / grid.len() as f64,
            fields_s,
            fields[0].memory_bytes() as f64 / grid.len() as f64
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
