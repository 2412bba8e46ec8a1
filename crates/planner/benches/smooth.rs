//! What smoothing costs beside the search, under the default rules: the improved A* paths of
//! the five benchmark pairs on US4MD81M at 50 m (area policy on: caution and practice areas
//! priced), searched (`search`, one iteration all five) and smoothed (`smooth`, the five
//! paths found once, outside the timed loop).
//!
//! `cargo bench -p encroute-planner --bench smooth`

mod support;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use encroute_grid::{build, AreaPolicy, GridSpec, VesselProfile};
use encroute_planner::{smooth, Algorithm, Planner};
use support::{endpoints, us4md81m};

fn bench(c: &mut Criterion) {
    let chart = encroute_s57::open(us4md81m()).expect("US4MD81M");
    let vessel = VesselProfile::new(2.5)
        .with_ukc(0.5)
        .with_areas(AreaPolicy::new());
    let grid = build(&chart, &vessel, &GridSpec::metres(50.0)).expect("the 50 m grid");
    let pairs = endpoints(&grid).expect("the five pairs");
    let mut planner = Planner::new(&grid);
    let paths: Vec<Vec<u32>> = pairs
        .iter()
        .map(|&(s, g)| {
            let p = planner.search(Algorithm::ImprovedAStar, s, g, true);
            p.expect("water joins each pair").cells
        })
        .collect();
    let before: usize = paths.iter().map(Vec::len).sum();
    let after: usize = paths.iter().map(|p| smooth(&grid, p).len()).sum();
    assert!(after * 20 < before, "{after} waypoints from {before} cells");
    let mut group = c.benchmark_group("smooth-50m");
    group.sample_size(10);
    group.bench_function("search", |b| {
        b.iter(|| {
            for &(s, g) in &pairs {
                black_box(planner.search(Algorithm::ImprovedAStar, s, g, true));
            }
        })
    });
    group.bench_function("smooth", |b| {
        b.iter(|| {
            for p in &paths {
                black_box(smooth(&grid, p));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
