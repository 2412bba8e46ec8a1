//! What directional move costs cost the planners: the improved A*, Dijkstra and Theta* on
//! US4MD81M at 50 m on the five pairs of `plan.rs`, on the bare grid and on the same grid with
//! a synthetic rule-cost layer: cost factors (1.25 over the east half, 0.8 — a preferred
//! fairway — over a band across the middle) and an east-bound lane (090°) over the west third
//! of the middle third of the rows. One iteration plans all five pairs.
//!
//! `cargo bench -p encroute-planner --bench rules` (`PLAN_BENCH_SIZES` as for `plan.rs`;
//! `RULES_BENCH_LAYER=factors` or `lanes` for one half of the layer).

mod support;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use encroute_grid::{NavGrid, RuleCosts};
use encroute_planner::{Algorithm, Planner};
use support::{bay_grid, endpoints, us4md81m};

/// The grid with the synthetic rule-cost layer (see the module doc).
fn with_rules(grid: &NavGrid) -> NavGrid {
    let (w, h) = (grid.width(), grid.height());
    let cells = (w * h) as usize;
    let at = |i: usize| ((i / w as usize) as u32, (i % w as usize) as u32);
    let factors: Vec<f32> = (0..cells)
        .map(|i| {
            let (r, c) = at(i);
            if (2 * h / 5..3 * h / 5).contains(&r) {
                0.8
            } else if c >= w / 2 {
                1.25
            } else {
                1.0
            }
        })
        .collect();
    let lanes: Vec<f32> = (0..cells)
        .map(|i| {
            let (r, c) = at(i);
            if (h / 3..2 * h / 3).contains(&r) && c < w / 3 {
                90.0
            } else {
                f32::NAN
            }
        })
        .collect();
    let layer = std::env::var("RULES_BENCH_LAYER").unwrap_or_default();
    let mut costs = RuleCosts::none();
    if layer != "lanes" {
        costs = costs
            .with_factors(factors, w, h)
            .expect("one factor per cell");
    }
    if layer != "factors" {
        costs = costs
            .with_lanes(&lanes, w, h)
            .expect("one direction per cell");
    }
    grid.clone().with_rule_costs(costs).expect("same size")
}

fn bench(c: &mut Criterion) {
    let chart = encroute_s57::open(us4md81m()).expect("US4MD81M decodes");
    let sizes: Vec<f64> = std::env::var("PLAN_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![50.0]);
    let algorithms = [
        Algorithm::ImprovedAStar,
        Algorithm::Dijkstra,
        Algorithm::ThetaStar,
    ];
    for size in sizes {
        let bare = bay_grid(&chart, size).expect("grid builds");
        let ruled = with_rules(&bare);
        let pairs = endpoints(&bare).expect("the pairs lie in navigable water");
        let label = format!("{size}m");
        for (name, grid) in [("bare", &bare), ("rules", &ruled)] {
            let mut planner = Planner::new(grid);
            // Once, outside the timed loops: every pair has a route, and the exact searches
            // agree on its cost.
            for &(s, g) in &pairs {
                let d = planner
                    .search(Algorithm::Dijkstra, s, g, true)
                    .expect("connected");
                let ia = planner
                    .search(Algorithm::ImprovedAStar, s, g, true)
                    .expect("connected");
                assert!(
                    (d.cost - ia.cost).abs() <= 1e-9 * d.cost,
                    "{name}: {} vs {}",
                    d.cost,
                    ia.cost
                );
                eprintln!(
                    "{label} {name}: pair cost {:.1}, improved A* expanded {}",
                    d.cost, ia.expanded
                );
            }
            let mut group = c.benchmark_group(format!("rules/{label}/{name}"));
            group.sample_size(10);
            for algorithm in algorithms {
                group.bench_function(BenchmarkId::new(algorithm.name(), &label), |b| {
                    b.iter(|| {
                        for &(s, g) in &pairs {
                            black_box(planner.search(algorithm, s, g, true));
                        }
                    })
                });
            }
            group.finish();
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
