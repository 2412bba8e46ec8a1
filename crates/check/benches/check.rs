//! The route check of a 50-leg route across US4MD81M (with its updates): 51 waypoints zig-zag
//! 1.1 km apart in latitude between the meridians 76.40° W and 76.42° W, from 38.40° N to
//! 38.96° N, clearance 30 m, under each overlap policy; and the danger classification alone,
//! which every check starts with.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use encroute_check::{check, CheckOptions, Overlap, Route};
use encroute_grid::{DangerSet, VesselProfile};
use encroute_s57::{Chart, LonLat};

fn chart() -> Chart {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa/US4MD81M/US4MD81M.000"
    );
    // cannot fail: the chart is part of the repository.
    encroute_s57::open(path).expect("US4MD81M decodes")
}

fn route() -> Route {
    let pts = (0..=50).map(|i| {
        let lon = if i % 2 == 0 { -76.40 } else { -76.42 };
        LonLat::new(lon, 38.40 + 0.0112 * f64::from(i))
    });
    // cannot fail: 51 finite waypoints.
    Route::through(pts).expect("a valid route")
}

fn vessel() -> VesselProfile {
    VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0)
}

fn bench(c: &mut Criterion) {
    let chart = chart();
    let route = route();
    let mut group = c.benchmark_group("check");
    group.sample_size(20);
    for overlap in [Overlap::BestScale, Overlap::Union] {
        let options = CheckOptions::new(vessel()).with_overlap(overlap);
        // Asserted once, outside the timed loop.
        // cannot fail: valid vessel, route and chart.
        let report = check(&[&chart], &route, &options).expect("the check runs");
        assert_eq!(report.legs.len(), 50);
        assert!(report.clearance.is_some());
        group.bench_with_input(
            BenchmarkId::new("US4MD81M 50 legs", format!("{overlap:?}")),
            &options,
            |b, options| b.iter(|| check(&[&chart], &route, options)),
        );
    }
    group.bench_function("classify US4MD81M", |b| {
        b.iter(|| DangerSet::of_chart(&chart, &vessel()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
