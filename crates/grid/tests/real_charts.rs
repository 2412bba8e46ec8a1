//! End-to-end tests of the grid on the real NOAA charts in `tests/data/noaa`.
//!
//! The conservativeness check recomputes, for sampled cells, whether the cell's closed square
//! touches a danger with code that shares nothing with the crate's rasteriser: Liang–Barsky
//! clipping of each edge against the square (found through a uniform bucket grid of edges) and
//! an even-odd ray cast of the square's centre (edges bucketed by row). Only the danger table
//! (`encroute_grid::dangers`) and the frame's definition of a cell (`Frame::to_grid`) are shared:
//! they define what is checked, not how cells are found.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use encroute_grid::{build, dangers, DangerShape, GridError, GridSpec, NavGrid, VesselProfile};
use encroute_s57::{Chart, Geometry, LonLat, OpenOptions};

fn data(rel: &str) -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa"
    ))
    .join(rel)
}

fn chesapeake() -> &'static Chart {
    static CHART: OnceLock<Chart> = OnceLock::new();
    CHART.get_or_init(|| encroute_s57::open(data("US4MD81M/US4MD81M.000")).unwrap())
}

fn kachemak() -> &'static Chart {
    static CHART: OnceLock<Chart> = OnceLock::new();
    CHART.get_or_init(|| {
        let mut chart = encroute_s57::open(data("US5AK5SI/US5AK5SI.000")).unwrap();
        encroute_s57::open_files_into(
            &mut chart,
            &data("US5AK5SJ/US5AK5SJ.000"),
            &[],
            &OpenOptions::new(),
        )
        .unwrap();
        chart
    })
}

/// A tolerance band (in cells) inside which the check accepts either answer.
const TOL: f64 = 1e-7;

type P = [f64; 2];

/// Does the closed segment a–b meet the rectangle [x0, x1] × [y0, y1]? (Liang–Barsky.)
fn segment_meets_rect(a: P, b: P, x0: f64, y0: f64, x1: f64, y1: f64) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a[0] - x0),
        (dx, x1 - a[0]),
        (-dy, a[1] - y0),
        (dy, y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// One checked shape: its edges (a point is a zero-length edge) and whether it has an inside.
struct Shape {
    edges: Vec<(P, P)>,
    area: bool,
    /// Blocking, or the coverage (whose outside blocks).
    coverage: bool,
}

/// Edges bucketed by blocks of `B` × `B` cells, and by row for the ray cast.
struct Index {
    shapes: Vec<Shape>,
    blocks: HashMap<(i64, i64), Vec<(u32, u32)>>,
    rows: HashMap<i64, Vec<(u32, u32)>>,
}

const B: f64 = 8.0;

impl Index {
    fn new(shapes: Vec<Shape>) -> Self {
        let mut blocks: HashMap<(i64, i64), Vec<(u32, u32)>> = HashMap::new();
        let mut rows: HashMap<i64, Vec<(u32, u32)>> = HashMap::new();
        for (s, shape) in shapes.iter().enumerate() {
            for (e, &(a, b)) in shape.edges.iter().enumerate() {
                let lo = [a[0].min(b[0]) - 1.0, a[1].min(b[1]) - 1.0];
                let hi = [a[0].max(b[0]) + 1.0, a[1].max(b[1]) + 1.0];
                if hi[0] < -10.0 || hi[1] < -10.0 || lo[0] > 1e6 || lo[1] > 1e6 {
                    continue;
                }
                let (bx0, bx1) = ((lo[0] / B).floor() as i64, (hi[0] / B).floor() as i64);
                let (by0, by1) = ((lo[1] / B).floor() as i64, (hi[1] / B).floor() as i64);
                for bx in bx0..=bx1 {
                    for by in by0..=by1 {
                        blocks
                            .entry((bx, by))
                            .or_default()
                            .push((s as u32, e as u32));
                    }
                }
                if shape.area {
                    for r in (lo[1].floor() as i64)..=(hi[1].floor() as i64) {
                        rows.entry(r).or_default().push((s as u32, e as u32));
                    }
                }
            }
        }
        Self {
            shapes,
            blocks,
            rows,
        }
    }

    /// For the square of cell (r, c): (definitely blocked, definitely free).
    fn expect(&self, r: u32, c: u32) -> (bool, bool) {
        let (x, y) = (f64::from(c), f64::from(r));
        let mut strict_hit = vec![false; self.shapes.len()];
        let mut loose_hit = vec![false; self.shapes.len()];
        let key = ((x / B).floor() as i64, (y / B).floor() as i64);
        for &(s, e) in self.blocks.get(&key).into_iter().flatten() {
            let (a, b) = self.shapes[s as usize].edges[e as usize];
            if segment_meets_rect(a, b, x - TOL, y - TOL, x + 1.0 + TOL, y + 1.0 + TOL) {
                loose_hit[s as usize] = true;
                if segment_meets_rect(a, b, x + TOL, y + TOL, x + 1.0 - TOL, y + 1.0 - TOL) {
                    strict_hit[s as usize] = true;
                }
            }
        }
        // Ray cast from the centre towards +x.
        let (px, py) = (x + 0.5, y + 0.5);
        let mut inside = vec![false; self.shapes.len()];
        for &(s, e) in self.rows.get(&(r as i64)).into_iter().flatten() {
            let (a, b) = self.shapes[s as usize].edges[e as usize];
            if (a[1] > py) != (b[1] > py) {
                let xc = a[0] + (py - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                if xc > px {
                    inside[s as usize] = !inside[s as usize];
                }
            }
        }
        let (mut sure_blocked, mut sure_free) = (false, true);
        let mut covered_somewhere = false;
        let mut coverage_crossed = false;
        let mut coverage_near = false;
        for (s, shape) in self.shapes.iter().enumerate() {
            if shape.coverage {
                covered_somewhere |= inside[s];
                coverage_crossed |= strict_hit[s];
                coverage_near |= loose_hit[s];
            } else {
                if strict_hit[s] || inside[s] {
                    sure_blocked = true;
                }
                if loose_hit[s] || inside[s] {
                    sure_free = false;
                }
            }
        }
        // Outside the (single-cell) coverage: the centre is outside, or the boundary runs
        // through the square's inside.
        if !covered_somewhere || coverage_crossed {
            sure_blocked = true;
        }
        if coverage_near {
            sure_free = false;
        }
        if sure_blocked {
            sure_free = false;
        }
        (sure_blocked, sure_free)
    }
}

fn shapes_for(chart: &Chart, vessel: &VesselProfile, grid: &NavGrid) -> Vec<Shape> {
    let f = *grid.frame();
    let g = |p: LonLat| -> P {
        let (c, r) = f.to_grid(p);
        [c, r]
    };
    let ring_edges =
        |ring: &[LonLat]| -> Vec<(P, P)> { ring.windows(2).map(|w| (g(w[0]), g(w[1]))).collect() };
    let mut out = Vec::new();
    for d in dangers(chart, vessel) {
        let shape = match d.shape {
            DangerShape::Point(p) => Shape {
                edges: vec![(g(p), g(p))],
                area: false,
                coverage: false,
            },
            DangerShape::Geometry(geom) => match geom {
                Geometry::None => continue,
                Geometry::Point(p) => Shape {
                    edges: vec![(g(*p), g(*p))],
                    area: false,
                    coverage: false,
                },
                Geometry::Soundings(s) => Shape {
                    edges: s
                        .iter()
                        .map(|s| {
                            let p = g(LonLat::new(s.lon, s.lat));
                            (p, p)
                        })
                        .collect(),
                    area: false,
                    coverage: false,
                },
                Geometry::Line(chains) => Shape {
                    edges: chains.iter().flat_map(|c| ring_edges(c)).collect(),
                    area: false,
                    coverage: false,
                },
                Geometry::Area(polys) => {
                    // One shape per polygon, so the parity of one does not mix with another.
                    for p in polys {
                        let mut edges = ring_edges(&p.exterior);
                        for h in &p.holes {
                            edges.extend(ring_edges(h));
                        }
                        out.push(Shape {
                            edges,
                            area: true,
                            coverage: false,
                        });
                    }
                    continue;
                }
            },
        };
        out.push(shape);
    }
    for cell in &chart.cells {
        for p in &cell.coverage {
            let mut edges = ring_edges(&p.exterior);
            for h in &p.holes {
                edges.extend(ring_edges(h));
            }
            out.push(Shape {
                edges,
                area: true,
                coverage: true,
            });
        }
    }
    out
}

#[test]
fn every_blocked_cell_touches_a_danger_and_no_touching_cell_is_free() {
    let chart = chesapeake();
    let vessel = VesselProfile::new(2.0).with_ukc(0.5);
    let grid = build(chart, &vessel, &GridSpec::metres(50.0)).unwrap();
    let index = Index::new(shapes_for(chart, &vessel, &grid));
    // Every 11th cell, and every cell of a 200 × 200 window in the middle of the bay.
    let (w, h) = (grid.width(), grid.height());
    let mut sample: Vec<usize> = (0..grid.len()).step_by(11).collect();
    let (r0, c0) = (h / 2 - 100, w / 2 - 100);
    for r in r0..r0 + 200 {
        sample.extend((c0..c0 + 200).map(|c| (r * w + c) as usize));
    }
    assert!(sample.len() >= 100_000, "{} cells sampled", sample.len());
    let (mut blocked, mut free, mut unsure) = (0usize, 0usize, 0usize);
    let mut wrong = Vec::new();
    for &i in &sample {
        let cell = grid.cell(i);
        let (sure_blocked, sure_free) = index.expect(cell.row, cell.col);
        let is = grid.is_blocked(i);
        if sure_blocked {
            blocked += 1;
            if !is {
                wrong.push(format!("missed {cell:?}"));
            }
        } else if sure_free {
            free += 1;
            if is {
                wrong.push(format!("over-blocked {cell:?}: {:?}", grid.reason(i)));
            }
        } else {
            unsure += 1;
        }
    }
    assert!(
        wrong.is_empty(),
        "{} mismatches: {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(10)]
    );
    // Both kinds were really exercised, and the tolerance band hardly ever matters.
    assert!(
        blocked > 20_000 && free > 20_000,
        "{blocked} blocked, {free} free"
    );
    assert!(
        unsure * 1000 < sample.len(),
        "{unsure} cells within {TOL} cell of a danger"
    );
    eprintln!(
        "checked {} cells: {blocked} blocked, {free} free, {unsure} within tolerance",
        sample.len()
    );
}

fn blocked_set(grid: &NavGrid) -> Vec<bool> {
    (0..grid.len()).map(|i| grid.is_blocked(i)).collect()
}

#[test]
fn a_deeper_draft_or_a_wider_clearance_never_frees_a_cell() {
    let chart = chesapeake();
    let spec = GridSpec::metres(100.0);
    let mut prev: Option<Vec<bool>> = None;
    let mut counts = Vec::new();
    for draft in [0.5, 2.0, 4.0, 8.0, 15.0] {
        let grid = build(chart, &VesselProfile::new(draft), &spec).unwrap();
        let now = blocked_set(&grid);
        if let Some(p) = &prev {
            let freed = p.iter().zip(&now).filter(|(a, b)| **a && !**b).count();
            assert_eq!(freed, 0, "draft {draft} m frees {freed} cells");
        }
        counts.push(grid.blocked_count());
        prev = Some(now);
    }
    // Deeper drafts really block more water.
    assert!(counts.windows(2).all(|w| w[0] < w[1]), "{counts:?}");

    let base = build(chart, &VesselProfile::new(2.0), &spec).unwrap();
    let wide = build(chart, &VesselProfile::new(2.0).with_clearance(250.0), &spec).unwrap();
    let (b, wd) = (blocked_set(&base), blocked_set(&wide));
    assert!(b.iter().zip(&wd).all(|(a, c)| !*a || *c));
    // 250 m at 100 m cells: any free cell two cells from a blocked one (gap 100 m) is blocked.
    let w = base.width() as usize;
    let mut checked = 0;
    for i in (0..base.len()).step_by(7) {
        let (r, c) = (i / w, i % w);
        if !b[i] && r >= 2 && c >= 2 && r + 2 < base.height() as usize && c + 2 < w {
            let near = b[i - 2] || b[i + 2] || b[i - 2 * w] || b[i + 2 * w];
            if near {
                checked += 1;
                assert!(
                    wd[i],
                    "cell {r},{c} is 100 m from a danger but free with 250 m clearance"
                );
                assert!(matches!(
                    wide.reason(i),
                    Some(encroute_grid::BlockCause::Clearance { metres, .. }) if *metres == 250.0
                ));
            }
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn weights_match_the_formula_everywhere_including_the_border() {
    let grid = build(
        chesapeake(),
        &VesselProfile::new(3.0),
        &GridSpec::metres(100.0),
    )
    .unwrap();
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let blocked = |r: i64, c: i64| {
        r < 0 || c < 0 || r >= h || c >= w || grid.is_blocked((r * w + c) as usize)
    };
    let counts = grid.neighbour_counts();
    let weights = grid.weights();
    let mut seen = [0usize; 9];
    for r in 0..h {
        for c in 0..w {
            let i = (r * w + c) as usize;
            let mut n = 0u8;
            for dr in -1..=1 {
                for dc in -1..=1 {
                    if (dr, dc) != (0, 0) && blocked(r + dr, c + dc) {
                        n += 1;
                    }
                }
            }
            assert_eq!(counts[i], n);
            assert_eq!(grid.blocked_neighbours(i), n);
            let want = if grid.is_blocked(i) {
                f32::INFINITY
            } else if n == 0 {
                1.0
            } else {
                1.0 + 0.5 * 2f32.powi(i32::from(n) - 1)
            };
            assert_eq!(weights[i], want, "cell {r},{c} with {n} blocked neighbours");
            assert_eq!(grid.weight(i), want);
            if !grid.is_blocked(i) {
                seen[n as usize] += 1;
            }
        }
    }
    // Free cells with every neighbour count from 0 to 5 occur on this chart.
    assert!(seen[..6].iter().all(|&k| k > 0), "{seen:?}");
    // Corner cells have 5 outside neighbours at least.
    assert!(grid.blocked_neighbours(0) >= 5);
}

/// Blocked cells along the column holding `lon` and two columns either side.
fn seam_profile(grid: &NavGrid, lon: f64, lat: f64) -> Vec<(usize, usize)> {
    let col = grid.cell_of(LonLat::new(lon, lat)).unwrap().col as i64;
    (-2..=2)
        .map(|dc| {
            let c = (col + dc) as u32;
            let (mut blocked, mut uncharted) = (0, 0);
            for r in 0..grid.height() {
                let i = grid.index(encroute_grid::Cell::new(r, c)).unwrap();
                if grid.is_blocked(i) {
                    blocked += 1;
                    if matches!(
                        grid.reason(i).unwrap().origin(),
                        encroute_grid::BlockCause::OutsideCoverage
                    ) {
                        uncharted += 1;
                    }
                }
            }
            (blocked, uncharted)
        })
        .collect()
}

#[test]
fn adjacent_alaska_cells_make_one_seamless_grid() {
    let chart = kachemak();
    assert_eq!(chart.cells.len(), 2);
    let vessel = VesselProfile::new(2.0);
    // Metric cells straddle the meridian 151°21' W; degree cells of 0.0005° have a grid
    // line exactly on it (the coverage starts at a whole number of cells west of it).
    for spec in [GridSpec::metres(25.0), GridSpec::degrees(0.0005)] {
        let grid = build(chart, &vessel, &spec).unwrap();
        let profile = seam_profile(&grid, -151.35, 59.59);
        let (mid_blocked, mid_uncharted) = profile[2];
        let others = [profile[0], profile[1], profile[3], profile[4]];
        let most = others.iter().map(|p| p.0).max().unwrap();
        let most_uncharted = others.iter().map(|p| p.1).max().unwrap();
        // The border column is no more blocked than its neighbours: no seam.
        assert!(mid_blocked <= most, "{spec:?}: {profile:?}");
        assert!(mid_uncharted <= most_uncharted, "{spec:?}: {profile:?}");
        // And the water there is really open: most of the column is free.
        assert!(mid_blocked * 2 < grid.height() as usize, "{profile:?}");
    }
}

#[test]
fn bad_requests_are_refused_with_the_numbers() {
    let chart = chesapeake();
    let vessel = VesselProfile::new(2.0);
    let e = build(chart, &vessel, &GridSpec::metres(0.5)).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, GridError::MemoryLimit { .. }), "{msg}");
    // ~ 110,000 × 160,000 cells at 6 bytes each.
    assert!(
        msg.contains("would need about") && msg.contains("limit of 2048 MiB"),
        "{msg}"
    );
    if let GridError::MemoryLimit {
        estimated_bytes, ..
    } = e
    {
        assert!(estimated_bytes > 50 << 30, "{estimated_bytes}");
    }
    let e = build(
        chart,
        &vessel,
        &GridSpec::metres(50.0).with_bbox(10.0, 10.0, 11.0, 11.0),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, GridError::NoOverlap { .. }), "{msg}");
    assert!(
        msg.contains("S 10.00000, W 10.00000, N 11.00000, E 11.00000"),
        "{msg}"
    );
    assert!(
        msg.contains("S 38.36667, W -76.58278, N 39.03333, E -76.02961"),
        "{msg}"
    );
    // A box inside the chart works, and gives the grid of that box only.
    let grid = build(
        chart,
        &vessel,
        &GridSpec::metres(50.0).with_bbox(38.6, -76.45, 38.7, -76.35),
    )
    .unwrap();
    assert!(
        (170..=180).contains(&grid.width()) && (220..=225).contains(&grid.height()),
        "{}x{}",
        grid.width(),
        grid.height()
    );
}
