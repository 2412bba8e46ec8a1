//! Why no route exists, on US4MD81M at 50 m: the planner's explanation
//! ([`encroute_planner::explain`]: the bottleneck pass, the cheapest way under it and, when the
//! way needs two kinds of change, one more way per kind left out) for the three cases of
//! `tests/no_route.rs`, each on its vessel's grid, from off the Bay Bridge:
//!
//! - `draft`: 1.5 m draft, 0.5 m under-keel clearance, to a creek of the Choptank behind a
//!   1.8 m bar (opens with a draft of 1.3 m);
//! - `clearance`: 2.5 m + 0.5 m with a 150 m hazard clearance, up the Choptank past a narrow
//!   passage (opens with 141 m);
//! - `avoid`: 6 m + 0.5 m keeping out of the military practice areas, to the chart's southern
//!   edge (opens by allowing MIPARE).
//!
//! The facade's check of each opening (a grid built for it and a route planned on it) is the
//! grid build's and the planner's own time, measured in their benchmarks.
//!
//! `cargo bench -p encroute-planner --bench explain`

mod support;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use encroute_grid::{build, AreaPolicy, AreaSelector, GridSpec, VesselProfile};
use encroute_planner::{explain, LonLat};
use support::us4md81m;

/// Off the Bay Bridge: the demo route's start.
const FROM: LonLat = LonLat::new(-76.370, 38.990);

fn bench(c: &mut Criterion) {
    let chart = encroute_s57::open(us4md81m()).expect("US4MD81M decodes");
    let mipare: AreaSelector = "MIPARE".parse().expect("a class");
    let cases = [
        (
            "draft",
            VesselProfile::new(1.5).with_ukc(0.5),
            LonLat::new(-76.2305, 38.5348),
        ),
        (
            "clearance",
            VesselProfile::new(2.5).with_ukc(0.5).with_clearance(150.0),
            LonLat::new(-76.1351, 38.6180),
        ),
        (
            "avoid",
            VesselProfile::new(6.0)
                .with_ukc(0.5)
                .with_areas(AreaPolicy::new().avoid(mipare)),
            LonLat::new(-76.349, 38.410),
        ),
    ];
    let mut group = c.benchmark_group("explain/50m");
    group.sample_size(10);
    for (name, vessel, to) in cases {
        let grid = build(&chart, &vessel, &GridSpec::metres(50.0)).expect("grid builds");
        // Once, outside the timed loop: the endpoints are in separate waters, and the
        // explanation opens the way with the value the tests check.
        assert!(encroute_planner::plan(&grid, FROM, to, &Default::default()).is_err());
        let why = explain(&grid, &vessel, FROM, to).expect("on the grid");
        let o = &why.opening;
        match name {
            "draft" => assert_eq!(o.draft, Some(1.3), "{why}"),
            "clearance" => assert_eq!(o.clearance, Some(141.0), "{why}"),
            _ => assert_eq!(o.allow, vec![mipare], "{why}"),
        }
        eprintln!(
            "{name}: {} × {} cells, {} stretch(es), {}",
            grid.width(),
            grid.height(),
            why.stretches.len(),
            o.phrases().join(", ")
        );
        group.bench_function(BenchmarkId::new(name, "50m"), |b| {
            b.iter(|| black_box(explain(&grid, &vessel, FROM, to)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
