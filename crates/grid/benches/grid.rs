//! From a decoded US4MD81M to the finished grid (mask, reasons, neighbour counts and the
//! weights array) at 200, 100, 50 and 25 m.
//!
//! With `ENCROUTE_BENCH_GDAL=1` the same dangers, projected into each grid's coordinates, are
//! written to the target directory and `gdal_rasterize.py` (beside this file) times GDAL's
//! rasteriser (`rasterio.features.rasterize(all_touched=True)`) plus the weights in NumPy on
//! them, in the same run; the ratios are printed at the end.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use criterion::{criterion_group, BenchmarkId, Criterion, Throughput};
use encroute_grid::{
    build, build_charts, build_classified, dangers, DangerSet, DangerShape, GridSpec, NavGrid,
    VesselProfile,
};
use encroute_s57::{Chart, Geometry, LonLat};

const SIZES: [f64; 4] = [200.0, 100.0, 50.0, 25.0];

fn chart() -> Chart {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa/US4MD81M/US4MD81M.000"
    );
    // cannot fail: the chart is part of the repository.
    encroute_s57::open(path).expect("US4MD81M decodes")
}

fn vessel() -> VesselProfile {
    VesselProfile::new(2.0).with_ukc(0.5)
}

fn finished(chart: &Chart, size: f64) -> (NavGrid, Vec<f32>) {
    // cannot fail: the spec is valid for this chart (asserted once before timing).
    let grid = build(chart, &vessel(), &GridSpec::metres(size)).expect("grid builds");
    let weights = grid.weights();
    (grid, weights)
}

fn bench_grid(c: &mut Criterion) {
    let chart = chart();
    let mut group = c.benchmark_group("us4md81m_grid");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    for size in SIZES {
        let (grid, weights) = finished(&chart, size);
        assert_eq!(weights.len(), grid.len());
        assert!(grid.blocked_count() > grid.len() / 2);
        group.throughput(Throughput::Elements(grid.len() as u64));
        group.bench_with_input(BenchmarkId::new("metres", size as u32), &size, |b, &s| {
            b.iter(|| finished(&chart, s))
        });
    }
    group.finish();
}

/// A window of a voyage: 10 m cells over a 0.05° box in the middle of US4MD81M, built from
/// the chart (classifying every feature and projecting every danger) and from a danger set
/// classified once (only the dangers whose box meets the window).
fn bench_window(c: &mut Criterion) {
    let chart = chart();
    let vessel = vessel();
    // cannot fail: the chart has cells with a box.
    let b = chart.cells[0].bbox.expect("US4MD81M has a box").to_array();
    let (lon, lat) = ((b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0);
    let spec = GridSpec::metres(10.0).with_bbox(lat - 0.025, lon - 0.025, lat + 0.025, lon + 0.025);
    let set = DangerSet::of_chart(&chart, &vessel);
    // cannot fail: the box lies inside the chart's coverage (asserted equal before timing).
    let expected = build_charts(&[&chart], &vessel, &spec).expect("window builds");
    let got = build_classified(&[(&chart, &set)], &vessel, &spec).expect("window builds");
    assert_eq!(got, expected);
    let mut group = c.benchmark_group("us4md81m_window_10m_0.05deg");
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(6));
    group.throughput(Throughput::Elements(expected.len() as u64));
    group.bench_function("build_charts", |b| {
        b.iter(|| build_charts(&[&chart], &vessel, &spec).expect("window builds"))
    });
    group.bench_function("build_classified_cached_set", |b| {
        b.iter(|| build_classified(&[(&chart, &set)], &vessel, &spec).expect("window builds"))
    });
    group.bench_function("classify_only", |b| {
        b.iter(|| DangerSet::of_chart(&chart, &vessel))
    });
    group.finish();
}

/// GeoJSON-like coordinates of a ring in grid coordinates.
fn ring_json(out: &mut String, grid: &NavGrid, ring: &[LonLat]) {
    out.push('[');
    for (k, p) in ring.iter().enumerate() {
        let (x, y) = grid.frame().to_grid(*p);
        if k > 0 {
            out.push(',');
        }
        let _ = write!(out, "[{x:.6},{y:.6}]");
    }
    out.push(']');
}

/// The dangers of the grid (and the uncharted water around the coverage) as GeoJSON
/// geometries in grid coordinates.
fn dangers_json(chart: &Chart, grid: &NavGrid) -> String {
    let mut geoms: Vec<String> = Vec::new();
    let point = |p: LonLat| {
        let (x, y) = grid.frame().to_grid(p);
        format!("{{\"type\":\"Point\",\"coordinates\":[{x:.6},{y:.6}]}}")
    };
    for d in dangers(chart, &vessel()) {
        match d.shape {
            DangerShape::Point(p) => geoms.push(point(p)),
            DangerShape::Geometry(g) => match g {
                Geometry::None => {}
                Geometry::Point(p) => geoms.push(point(*p)),
                Geometry::Soundings(s) => {
                    geoms.extend(s.iter().map(|s| point(LonLat::new(s.lon, s.lat))))
                }
                Geometry::Line(chains) => {
                    for c in chains {
                        let mut s = String::from("{\"type\":\"LineString\",\"coordinates\":");
                        ring_json(&mut s, grid, c);
                        s.push('}');
                        geoms.push(s);
                    }
                }
                Geometry::Area(polys) => {
                    for p in polys {
                        let mut s = String::from("{\"type\":\"Polygon\",\"coordinates\":[");
                        ring_json(&mut s, grid, &p.exterior);
                        for h in &p.holes {
                            s.push(',');
                            ring_json(&mut s, grid, h);
                        }
                        s.push_str("]}");
                        geoms.push(s);
                    }
                }
            },
        }
    }
    // Uncharted water: the grid's frame (one cell wider) with the coverage as holes.
    let (w, h) = (f64::from(grid.width()), f64::from(grid.height()));
    let mut s = format!(
        "{{\"type\":\"Polygon\",\"coordinates\":[[[-1,-1],[{w1},-1],[{w1},{h1}],[-1,{h1}],[-1,-1]]",
        w1 = w + 1.0,
        h1 = h + 1.0
    );
    for cell in &chart.cells {
        for p in &cell.coverage {
            s.push(',');
            ring_json(&mut s, grid, &p.exterior);
        }
    }
    s.push_str("]}");
    geoms.push(s);
    format!("[{}]", geoms.join(","))
}

fn compare_with_gdal() {
    if std::env::var_os("ENCROUTE_BENCH_GDAL").is_none() {
        return;
    }
    let chart = chart();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/grid-bench");
    let _ = std::fs::create_dir_all(&dir);
    let mut ours = Vec::new();
    let mut args = Vec::new();
    for size in SIZES {
        let (grid, _) = finished(&chart, size);
        let file = dir.join(format!("dangers_{}.json", size as u32));
        if std::fs::write(&file, dangers_json(&chart, &grid)).is_err() {
            eprintln!("cannot write {}", file.display());
            return;
        }
        let mut best = Duration::MAX;
        for _ in 0..5 {
            let t = Instant::now();
            std::hint::black_box(finished(&chart, size));
            best = best.min(t.elapsed());
        }
        ours.push((best, grid.blocked_count() as f64 / grid.len() as f64));
        args.push(format!(
            "{}:{}:{}:{}",
            size,
            grid.width(),
            grid.height(),
            file.display()
        ));
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/gdal_rasterize.py");
    let out = std::process::Command::new("python3")
        .arg(script)
        .args(&args)
        .output();
    let Some(out) = out.ok().filter(|o| o.status.success()) else {
        eprintln!("GDAL comparison skipped: python3 with rasterio and numpy is needed");
        return;
    };
    let text = String::from_utf8_lossy(&out.stdout);
    println!("\nsize     cells   encroute (best of 5)  GDAL+numpy (best of 5)  GDAL/encroute  blocked share");
    for (line, (size, ours)) in text.lines().zip(SIZES.iter().zip(&ours)) {
        // "<size> <cells> <seconds> GDAL-blocked-share <share>"
        let f: Vec<&str> = line.split_whitespace().collect();
        let gdal: f64 = f.get(2).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN);
        println!(
            "{size:>4} m {:>9} {:>17.1} ms {:>20.1} ms {:>13.2}×  ours {:.4}, GDAL {}",
            f.get(1).unwrap_or(&"?"),
            ours.0.as_secs_f64() * 1e3,
            gdal * 1e3,
            gdal / ours.0.as_secs_f64(),
            ours.1,
            f.get(4).unwrap_or(&"?")
        );
    }
}

criterion_group!(benches, bench_window, bench_grid);

fn main() {
    benches();
    criterion::Criterion::default()
        .configure_from_args()
        .final_summary();
    compare_with_gdal();
}
