//! Seamless coverage on the Great Lakes exchange set: cells of different scales overlapping
//! and meeting on a meridian never leave "outside the charts' coverage" inside their union.

mod common;

use std::sync::OnceLock;

use common::{connected, data, outside_coverage};
use encroute_grid::{build, build_charts, GridSpec, NavGrid, VesselProfile};
use encroute_s57::{open_any, Chart, LonLat, OpenOptions};

fn great_lakes(name: &str) -> std::path::PathBuf {
    data(&format!("noaa-great-lakes/ENC_ROOT/{name}/{name}.000"))
}

/// US4NY2GH and US4NY2GI (1:90,000) meet at 78° W; US4NY24M (1:80,000) overlaps both.
fn three_cells() -> &'static Chart {
    static CHART: OnceLock<Chart> = OnceLock::new();
    CHART.get_or_init(|| {
        let paths = ["US4NY2GH", "US4NY2GI", "US4NY24M"].map(great_lakes);
        open_any(&paths, &OpenOptions::default()).unwrap()
    })
}

fn all_cells() -> &'static Chart {
    static CHART: OnceLock<Chart> = OnceLock::new();
    CHART.get_or_init(|| {
        open_any(
            &[data("noaa-great-lakes/ENC_ROOT")],
            &OpenOptions::default(),
        )
        .unwrap()
    })
}

fn index_of(grid: &NavGrid, lon: f64, lat: f64) -> usize {
    let cell = grid.cell_of(LonLat::new(lon, lat)).unwrap();
    grid.index(cell).unwrap()
}

#[test]
fn three_cells_of_two_scales_meet_without_a_seam() {
    let chart = three_cells();
    assert_eq!(chart.cells.len(), 3);
    let spec = GridSpec::metres(50.0).with_bbox(43.35, -78.05, 43.45, -77.95);
    let grid = build(chart, &VesselProfile::new(2.5), &spec).unwrap();
    for lon in [-78.03, -78.00, -77.97] {
        let i = index_of(&grid, lon, 43.40);
        assert!(
            !outside_coverage(&grid, i),
            "43.40 N {lon}: {:?}",
            grid.reason(i)
        );
    }
    let a = grid.cell_of(LonLat::new(-78.03, 43.40)).unwrap();
    let b = grid.cell_of(LonLat::new(-77.97, 43.40)).unwrap();
    assert!(connected(&grid, a, b), "78.03 W and 77.97 W are not joined");
    // The same three cells given as three charts give the same grid.
    let parts: Vec<Chart> = ["US4NY2GH", "US4NY2GI", "US4NY24M"]
        .map(|n| open_any(&[great_lakes(n)], &OpenOptions::default()).unwrap())
        .into();
    let refs: Vec<&Chart> = parts.iter().collect();
    let separate = build_charts(&refs, &VesselProfile::new(2.5), &spec).unwrap();
    assert_eq!(separate, grid);
}

/// Even-odd point in polygon over the exterior and the holes.
fn holds(p: &encroute_s57::Polygon, x: f64, y: f64) -> bool {
    let mut odd = false;
    for ring in std::iter::once(&p.exterior).chain(&p.holes) {
        for e in ring.windows(2) {
            let (a, b) = (e[0], e[1]);
            if (a.lat > y) != (b.lat > y) {
                let xc = a.lon + (y - a.lat) / (b.lat - a.lat) * (b.lon - a.lon);
                if x < xc {
                    odd = !odd;
                }
            }
        }
    }
    odd
}

/// Distance (grid cells) from `p` to the segment a–b.
fn distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
}

/// Small boxes `(south, west, north, east)` where coverage boundaries of the set meet.
fn boxes(chart: &Chart) -> Vec<[f64; 4]> {
    let mut out = vec![[43.35, -78.05, 43.45, -77.95]];
    // A corner of the coverage of every 25th cell.
    for cell in chart.cells.iter().step_by(25) {
        if let Some(v) = cell.coverage.first().and_then(|p| p.exterior.first()) {
            out.push([v.lat - 0.03, v.lon - 0.03, v.lat + 0.03, v.lon + 0.03]);
        }
    }
    out
}

#[test]
fn random_points_inside_the_coverage_are_never_outside_it() {
    let chart = all_cells();
    assert!(chart.cells.len() >= 120, "{} cells", chart.cells.len());
    let polys: Vec<&encroute_s57::Polygon> = chart.cells.iter().flat_map(|c| &c.coverage).collect();
    let vessel = VesselProfile::new(2.5);
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let boxes = boxes(chart);
    let per_box = 2000 / boxes.len();
    let (mut checked, mut wrong) = (0, Vec::new());
    for (k, &[s, w, n, e]) in boxes.iter().enumerate() {
        // Alternate metric and degree grids.
        let spec = if k % 2 == 0 {
            GridSpec::metres(50.0)
        } else {
            GridSpec::degrees(0.0005)
        };
        let grid = build(chart, &vessel, &spec.with_bbox(s, w, n, e)).unwrap();
        let frame = *grid.frame();
        let g = |p: LonLat| {
            let (c, r) = frame.to_grid(p);
            [c, r]
        };
        let near: Vec<&encroute_s57::Polygon> = polys
            .iter()
            .copied()
            .filter(|p| {
                let (lo, la): (Vec<f64>, Vec<f64>) =
                    p.exterior.iter().map(|v| (v.lon, v.lat)).unzip();
                let min = |v: &[f64]| v.iter().copied().fold(f64::MAX, f64::min);
                let max = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
                min(&lo) < e + 0.1 && max(&lo) > w - 0.1 && min(&la) < n + 0.1 && max(&la) > s - 0.1
            })
            .collect();
        let edges: Vec<([f64; 2], [f64; 2])> = near
            .iter()
            .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
            .flat_map(|ring| ring.windows(2).map(|v| (g(v[0]), g(v[1]))))
            .collect();
        for _ in 0..per_box {
            let (lon, lat) = (w + next() * (e - w), s + next() * (n - s));
            if !near.iter().any(|p| holds(p, lon, lat)) {
                continue;
            }
            let q = g(LonLat::new(lon, lat));
            // A cell diagonal from every boundary: the whole square holding q is inside.
            if edges
                .iter()
                .any(|&(a, b)| distance(q, a, b) < std::f64::consts::SQRT_2)
            {
                continue;
            }
            let Some(cell) = grid.cell_of(LonLat::new(lon, lat)) else {
                continue;
            };
            checked += 1;
            let i = grid.index(cell).unwrap();
            if outside_coverage(&grid, i) {
                wrong.push((lat, lon));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} points outside: {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(10)]
    );
    assert!(checked > 500, "only {checked} points checked");
    eprintln!(
        "{checked} points inside the coverage checked in {} boxes",
        boxes.len()
    );
}
