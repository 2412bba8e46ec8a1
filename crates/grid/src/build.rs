//! From a chart and a vessel to a finished [`NavGrid`].
//!
//! 1. [`dangers`] lists what is dangerous for the vessel (the table in `dangers.rs`).
//! 2. The region and cell size give the frame ([`GridSpec`]); the memory the build needs is
//!    estimated and checked before anything is allocated.
//! 3. The coverage of every chart cell is rasterised: which chart cell owns each grid cell
//!    (largest scale wins) and which grid cells touch uncharted water (`coverage.rs`).
//! 4. Every danger is projected once, vertex by vertex, into continuous grid coordinates and
//!    rasterised conservatively (`raster.rs`), one rayon task per danger, into runs of cells.
//!    In a metric frame a straight chart edge (straight in longitude/latitude, as S-57 draws
//!    it) becomes a very slightly curved line; between two vertices a few hundred metres apart
//!    at 39° N the two differ by well under a millimetre, far below any cell size, so the
//!    projected vertices are joined by straight segments.
//! 5. The runs are applied row by row in parallel: a cell keeps the reason of the danger
//!    highest in the table that touches it, unless a more detailed chart cell owns it.
//! 6. With a hazard clearance, the blocked set is dilated exactly (`clearance.rs`).
//! 7. The 8-neighbour counts (and so the paper's weights) are computed in [`NavGrid`].

use encroute_s57::{Chart, Geometry, LonLat, ObjectClass, Polygon};
use rayon::prelude::*;

use crate::clearance;
use crate::coverage::{self, CoverPolygon, MAX_CHART_CELLS, OUTSIDE};
use crate::dangers::{dangers, DangerShape};
use crate::error::GridError;
use crate::navgrid::{BlockReason, Frame, NavGrid};
use crate::raster::{self, Pt};
use crate::region::{layout, GridSpec};
use crate::vessel::VesselProfile;

/// A run of cells `c0..=c1` in row `row`, blocked for reason index `reason` (0-based).
#[derive(Clone, Copy)]
struct Run {
    row: u32,
    c0: u32,
    c1: u32,
    reason: u32,
    /// Lowest owner rank at which the danger still applies (see `coverage.rs`).
    min_owner: u8,
}

fn project(frame: &Frame, pts: &[LonLat]) -> Vec<Pt> {
    pts.iter()
        .filter(|p| p.lon.is_finite() && p.lat.is_finite())
        .map(|&p| {
            let (c, r) = frame.to_grid(p);
            [c, r]
        })
        .collect()
}

fn project_polygon(frame: &Frame, p: &Polygon) -> Vec<Vec<Pt>> {
    std::iter::once(&p.exterior)
        .chain(&p.holes)
        .map(|ring| project(frame, ring))
        .collect()
}

/// `[west, south, east, north]` of every coverage polygon of the chart.
fn coverage_extent(chart: &Chart) -> Option<[f64; 4]> {
    chart
        .cells
        .iter()
        .flat_map(|c| &c.coverage)
        .flat_map(|p| &p.exterior)
        .filter(|p| p.lon.is_finite() && p.lat.is_finite())
        .fold(None, |acc: Option<[f64; 4]>, p| {
            Some(match acc {
                None => [p.lon, p.lat, p.lon, p.lat],
                Some(b) => [
                    b[0].min(p.lon),
                    b[1].min(p.lat),
                    b[2].max(p.lon),
                    b[3].max(p.lat),
                ],
            })
        })
}

/// Builds the navigability grid of `vessel` on `chart` over the region and cell size of
/// `spec`. The work runs on rayon's global thread pool.
///
/// A cell is blocked exactly when its closed square touches a danger of the table in
/// [`crate::dangers`] (area inside or boundary, line, point), touches water outside the
/// charts' coverage, or lies within the vessel's hazard clearance of such a cell. Where chart
/// cells overlap, the dangers of the largest-scale cell rule inside its coverage. Every blocked
/// cell records a [`BlockReason`].
///
/// # Errors
/// - [`GridError::InvalidInput`]: a negative or non-finite vessel length, cell size or box.
/// - [`GridError::NoCoverage`]: no chart cell has an M_COVR coverage polygon.
/// - [`GridError::NoOverlap`]: the box does not overlap the coverage (both extents given).
/// - [`GridError::RegionTooWide`]: a metric grid whose scale error would exceed 0.1 %.
/// - [`GridError::MemoryLimit`]: the grid would need more memory than `spec.memory_limit`.
/// - [`GridError::TooLarge`]: more than 250 chart cells.
pub fn build(chart: &Chart, vessel: &VesselProfile, spec: &GridSpec) -> Result<NavGrid, GridError> {
    vessel
        .validate()
        .map_err(|message| GridError::InvalidInput { message })?;
    if chart.cells.len() > MAX_CHART_CELLS {
        return Err(GridError::TooLarge {
            what: format!("a chart of {} cells", chart.cells.len()),
        });
    }
    let extent = coverage_extent(chart).ok_or(GridError::NoCoverage)?;
    let lay = layout(spec, extent, vessel.clearance > 0.0)?;
    let (frame, w, h) = (lay.frame, lay.width, lay.height);
    let wu = w as usize;

    // Rank chart cells: 0 = largest scale (smallest CSCL denominator; 0 = unknown, last).
    let mut order: Vec<usize> = (0..chart.cells.len()).collect();
    let scale = |i: usize| match chart.cells[i].scale {
        0 => u32::MAX,
        s => s,
    };
    order.sort_by_key(|&i| (scale(i), i));
    let mut rank = vec![0u8; chart.cells.len()];
    let mut min_owner = vec![0u8; chart.cells.len()];
    for (k, &i) in order.iter().enumerate() {
        // cannot fail: at most MAX_CHART_CELLS (< 254) cells.
        rank[i] = k as u8;
        let first_same = order
            .iter()
            .position(|&j| scale(j) == scale(i))
            .unwrap_or(k);
        min_owner[i] = first_same as u8;
    }

    let covers: Vec<CoverPolygon> = chart
        .cells
        .iter()
        .enumerate()
        .flat_map(|(i, c)| c.coverage.iter().map(move |p| (i, p)))
        .map(|(i, p)| CoverPolygon {
            rank: rank[i],
            rings: project_polygon(&frame, p),
        })
        .collect();
    let owner = coverage::owners(&covers, w, h);
    drop(covers);

    let dangers = dangers(chart, vessel);
    let mut reasons: Vec<BlockReason> = dangers
        .iter()
        .map(|d| {
            let f = &chart.features[d.feature];
            BlockReason {
                class: f.objl,
                rcid: f.rcid,
                cell_name: chart
                    .cells
                    .get(f.cell)
                    .map(|c| c.name.clone())
                    .unwrap_or_default(),
                why: d.why.clone(),
            }
        })
        .collect();
    let outside_reason = reasons.len() as u32 + 1;
    reasons.push(BlockReason {
        class: ObjectClass::M_COVR,
        rcid: 0,
        cell_name: String::new(),
        why: "outside the charts' coverage".to_string(),
    });

    let mut runs: Vec<Run> = dangers
        .par_iter()
        .enumerate()
        .flat_map_iter(|(k, d)| {
            let f = &chart.features[d.feature];
            let min_owner = min_owner.get(f.cell).copied().unwrap_or(0);
            let mut out = Vec::new();
            let mut emit = |row, c0, c1| {
                out.push(Run {
                    row,
                    c0,
                    c1,
                    reason: k as u32 + 1,
                    min_owner,
                })
            };
            match d.shape {
                DangerShape::Point(p) => raster::polyline(&project(&frame, &[p]), w, h, &mut emit),
                DangerShape::Geometry(g) => match g {
                    Geometry::None => {}
                    Geometry::Point(p) => {
                        raster::polyline(&project(&frame, &[*p]), w, h, &mut emit)
                    }
                    Geometry::Soundings(s) => {
                        let pts: Vec<LonLat> =
                            s.iter().map(|s| LonLat::new(s.lon, s.lat)).collect();
                        for p in project(&frame, &pts) {
                            raster::segment(p, p, w, h, &mut emit);
                        }
                    }
                    Geometry::Line(chains) => {
                        for chain in chains {
                            raster::polyline(&project(&frame, chain), w, h, &mut emit);
                        }
                    }
                    Geometry::Area(polys) => {
                        for p in polys {
                            raster::polygon(&project_polygon(&frame, p), w, h, &mut emit);
                        }
                    }
                },
            }
            out
        })
        .collect();
    runs.par_sort_unstable_by_key(|r| r.row);
    let mut row_start = vec![0usize; h as usize + 1];
    for r in &runs {
        row_start[r.row as usize + 1] += 1;
    }
    for i in 0..h as usize {
        row_start[i + 1] += row_start[i];
    }

    let mut cells = vec![0u32; wu * h as usize];
    cells
        .par_chunks_mut(wu)
        .zip(owner.par_chunks(wu))
        .enumerate()
        .for_each(|(r, (row, own))| {
            for (v, &o) in row.iter_mut().zip(own) {
                if o == OUTSIDE {
                    *v = outside_reason;
                }
            }
            for run in &runs[row_start[r]..row_start[r + 1]] {
                let span = run.c0 as usize..=run.c1 as usize;
                for (v, &o) in row[span.clone()].iter_mut().zip(&own[span]) {
                    if o >= run.min_owner && (*v == 0 || run.reason < *v) {
                        *v = run.reason;
                    }
                }
            }
        });
    drop(runs);
    drop(owner);

    if vessel.clearance > 0.0 {
        let (cw, ch) = lay.min_cell_m;
        let radius = vessel.clearance * lay.max_scale;
        let near = clearance::nearest_within(&cells, wu, h as usize, cw, ch, radius);
        // One "within clearance of" reason per reason that keeps a cell clear.
        let mut used = vec![false; reasons.len() + 1];
        for (&n, &c) in near.iter().zip(&cells) {
            if c == 0 && n != 0 {
                if let Some(u) = used.get_mut(n as usize) {
                    *u = true;
                }
            }
        }
        let mut variant = vec![0u32; reasons.len() + 1];
        for (k, &u) in used.iter().enumerate() {
            if u {
                let base = &reasons[k - 1];
                let why = format!("within {} m of {}", vessel.clearance, base.why);
                let v = BlockReason {
                    why,
                    ..base.clone()
                };
                reasons.push(v);
                variant[k] = reasons.len() as u32;
            }
        }
        cells
            .par_iter_mut()
            .zip(near.par_iter())
            .for_each(|(c, &n)| {
                if *c == 0 && n != 0 {
                    *c = variant.get(n as usize).copied().unwrap_or(n);
                }
            });
    }
    NavGrid::from_reason_cells(frame, w, h, cells, reasons)
}
