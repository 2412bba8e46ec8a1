//! Dangers rasterised into runs of grid cells, sorted by row.

use encroute_s57::{Geometry, LonLat};
use rayon::prelude::*;

use super::sources::{project, project_polygon, Job, Picked};
use crate::dangers::DangerShape;
use crate::navgrid::Frame;
use crate::raster;

/// A run of cells `c0..=c1` in row `row`, blocked for reason index `reason` (1-based).
#[derive(Clone, Copy)]
pub(super) struct Run {
    pub row: u32,
    pub c0: u32,
    pub c1: u32,
    pub reason: u32,
    /// Scale group of the danger's chart cell: it applies where `group <= coarsest`.
    pub group: u16,
    /// The zone-of-confidence level from which on it applies (0: everywhere).
    pub zoc: u8,
}

/// Runs sorted by row, with the index of each row's first run (`h + 1` entries).
pub(super) struct Runs {
    pub runs: Vec<Run>,
    pub row_start: Vec<usize>,
}

impl Runs {
    /// The runs of row `r`.
    pub fn row(&self, r: usize) -> &[Run] {
        match (self.row_start.get(r), self.row_start.get(r + 1)) {
            (Some(&a), Some(&b)) => &self.runs[a..b],
            _ => &[],
        }
    }
}

/// How the cells of one danger are found.
#[derive(Clone, Copy)]
pub(super) enum Mode {
    /// Every cell whose closed square touches the danger.
    Conservative,
    /// Only cells whose closed square lies wholly inside one area danger polygon.
    Optimistic,
}

/// The runs of every danger; danger `k` blocks for reason `k + 1`.
pub(super) fn rasterise(job: &Job<'_>, dangers: &[Picked<'_>], mode: Mode) -> Runs {
    let (w, h) = job.size();
    let mut runs: Vec<Run> = dangers
        .par_iter()
        .enumerate()
        .flat_map_iter(|(k, d)| {
            let group = job.group_of(d.chart, d.feature);
            let zoc = d.why.zoc_level();
            let mut out = Vec::new();
            let mut emit = |row, c0, c1| {
                out.push(Run {
                    row,
                    c0,
                    c1,
                    reason: k as u32 + 1,
                    group,
                    zoc,
                })
            };
            match mode {
                Mode::Conservative => touching(job.frame(), w, h, &d.shape, &mut emit),
                // A danger of some zones only may not block a whole coarse square.
                Mode::Optimistic if zoc > 0 => {}
                Mode::Optimistic => inside(job.frame(), w, h, &d.shape, &mut emit),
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
    Runs { runs, row_start }
}

/// Emits the cells whose closed square touches the danger.
pub(super) fn touching(
    frame: &Frame,
    w: u32,
    h: u32,
    shape: &DangerShape<'_>,
    emit: &mut impl FnMut(u32, u32, u32),
) {
    match *shape {
        DangerShape::Point(p) => raster::polyline(&project(frame, &[p]), w, h, emit),
        DangerShape::Geometry(g) => match g {
            Geometry::None => {}
            Geometry::Point(p) => raster::polyline(&project(frame, &[*p]), w, h, emit),
            Geometry::Soundings(s) => {
                let pts: Vec<LonLat> = s.iter().map(|s| LonLat::new(s.lon, s.lat)).collect();
                for p in project(frame, &pts) {
                    raster::segment(p, p, w, h, emit);
                }
            }
            Geometry::Line(chains) => {
                for chain in chains {
                    raster::polyline(&project(frame, chain), w, h, emit);
                }
            }
            Geometry::Area(polys) => {
                for p in polys {
                    raster::polygon(&project_polygon(frame, p), w, h, emit);
                }
            }
        },
    }
}

/// Emits the cells whose closed square lies wholly inside one polygon of an area danger;
/// nothing for points, lines and soundings.
fn inside(
    frame: &Frame,
    w: u32,
    h: u32,
    shape: &DangerShape<'_>,
    emit: &mut impl FnMut(u32, u32, u32),
) {
    if let DangerShape::Geometry(Geometry::Area(polys)) = *shape {
        for p in polys {
            raster::interior(&project_polygon(frame, p), w, h, emit);
        }
    }
}
