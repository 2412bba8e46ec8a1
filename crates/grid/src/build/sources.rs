//! What a build starts from: the charts' cells in scale groups, their coverage in grid
//! coordinates, the frame, and one block reason per danger.

use encroute_s57::{BBox, Chart, Feature, LonLat, Polygon};

use super::reach::Reach;
use crate::cause::{BlockCause, DangerCause};
use crate::coverage::{CoverPolygon, OUTSIDE};
use crate::danger_set::{wrong_feature, DangerSet};
use crate::dangers::{rank_fits, DangerShape};
use crate::error::{GridError, InputKind, TooLargeKind};
use crate::navgrid::Frame;
use crate::raster::Pt;
use crate::region::{layout, GridSpec, Layout};
use crate::vessel::VesselProfile;

/// The charts of one build, laid out on one frame.
pub(super) struct Job<'a> {
    pub charts: &'a [&'a Chart],
    pub lay: Layout,
    /// Scale group of every chart cell, 0 = largest scale.
    groups: ScaleGroups,
}

impl<'a> Job<'a> {
    /// Checks the vessel, groups the cells by scale and lays out the grid.
    pub fn new(
        charts: &'a [&'a Chart],
        vessel: &VesselProfile,
        spec: &GridSpec,
        clearance: bool,
    ) -> Result<Self, GridError> {
        vessel
            .validate()
            .map_err(|kind| GridError::InvalidInput { kind })?;
        let groups = scale_groups(charts)?;
        let extent = coverage_extent(charts).ok_or(GridError::NoCoverage)?;
        let lay = layout(spec, extent, clearance)?;
        Ok(Self {
            charts,
            lay,
            groups,
        })
    }

    pub fn frame(&self) -> &Frame {
        &self.lay.frame
    }

    pub fn size(&self) -> (u32, u32) {
        (self.lay.width, self.lay.height)
    }

    /// The scale group of cell `cell` of chart `chart` (0, finest, for a cell index that
    /// names no cell: its dangers then apply wherever there is coverage).
    pub fn group(&self, chart: usize, cell: usize) -> u16 {
        self.groups.group(chart, cell)
    }

    /// Every coverage polygon of every chart cell that may touch the grid (`reach`), in grid
    /// coordinates, with its group. A polygon that cannot touch the grid decides nothing in
    /// it (see `reach.rs`), so leaving it out changes no cell.
    pub fn cover_polygons(&self, reach: &Reach) -> Vec<CoverPolygon> {
        let mut out = Vec::new();
        for (k, chart) in self.charts.iter().enumerate() {
            for (i, cell) in chart.cells.iter().enumerate() {
                out.extend(
                    cell.coverage
                        .iter()
                        .filter(|p| reach.meets(p.bbox().as_ref()))
                        .map(|p| CoverPolygon {
                            group: self.group(k, i),
                            rings: project_polygon(self.frame(), p),
                        }),
                );
            }
        }
        out
    }

    /// The scale group of a feature's chart cell.
    pub fn group_of(&self, chart: usize, f: &Feature) -> u16 {
        self.group(chart, f.cell)
    }
}

/// The sort key of a compilation scale: its denominator, unknown (0) last.
fn scale_key(scale: u32) -> u32 {
    match scale {
        0 => u32::MAX,
        s => s,
    }
}

/// The scale group of every chart cell ([`ScaleGroups::group`]): the rank of its compilation
/// scale among the distinct scales of all the charts, largest scale (smallest CSCL
/// denominator) first as 0, an unknown scale (0) last. Cells of one scale share a group. This
/// is the ranking by which the grid lets the largest-scale cell govern where cells overlap.
///
/// # Errors
/// [`GridError::TooLarge`] for cells of 65,535 or more distinct scales.
pub fn scale_groups(charts: &[&Chart]) -> Result<ScaleGroups, GridError> {
    let mut scales: Vec<u32> = charts
        .iter()
        .flat_map(|c| &c.cells)
        .map(|c| scale_key(c.scale))
        .collect();
    scales.sort_unstable();
    scales.dedup();
    if scales.len() >= usize::from(OUTSIDE) {
        return Err(GridError::TooLarge {
            kind: TooLargeKind::Scales {
                count: scales.len(),
                max: usize::from(OUTSIDE) - 1,
            },
        });
    }
    let group = |s: u32| {
        // cannot fail: every scale is in `scales`, which has fewer than u16::MAX entries.
        scales.binary_search(&scale_key(s)).unwrap_or(0) as u16
    };
    Ok(ScaleGroups {
        groups: charts
            .iter()
            .map(|c| c.cells.iter().map(|cell| group(cell.scale)).collect())
            .collect(),
    })
}

/// The scale group of every cell of some charts ([`scale_groups`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScaleGroups {
    /// `groups[chart][cell]`.
    groups: Vec<Vec<u16>>,
}

impl ScaleGroups {
    /// The scale group of cell `cell` of chart `chart`, 0 for the largest scale (and for an
    /// index that names no cell: its dangers then apply wherever there is coverage).
    pub fn group(&self, chart: usize, cell: usize) -> u16 {
        self.groups
            .get(chart)
            .and_then(|g| g.get(cell))
            .copied()
            .unwrap_or(0)
    }
}

/// The box of the exteriors of every coverage polygon of the charts.
fn coverage_extent(charts: &[&Chart]) -> Option<BBox> {
    BBox::of_points(
        charts
            .iter()
            .flat_map(|c| &c.cells)
            .flat_map(|c| &c.coverage)
            .flat_map(|p| &p.exterior),
    )
}

/// One danger of a build, as rasterised: its chart, feature, shape, table row and why.
pub(super) struct Picked<'a> {
    /// Index of the chart in the build's slice.
    pub chart: usize,
    /// The feature.
    pub feature: &'a Feature,
    /// Where it is.
    pub shape: DangerShape<'a>,
    /// Row of the danger table (precedence).
    pub rank: usize,
    /// Why it is dangerous.
    pub why: &'a DangerCause,
}

/// The dangers of the sets (one per chart) that may touch the grid (`reach`), in order of
/// precedence: table row, then chart, then the set's order — the order of
/// [`dangers_of`](crate::dangers_of) with the unreachable ones left out. Checks each set
/// against its chart and the vessel.
pub(super) fn pick<'a>(
    charts: &[&'a Chart],
    sets: &[&'a DangerSet],
    vessel: &VesselProfile,
    reach: &Reach,
) -> Result<Vec<Picked<'a>>, GridError> {
    if charts.len() != sets.len() {
        return Err(GridError::InvalidInput {
            kind: InputKind::SetCount {
                charts: charts.len(),
                sets: sets.len(),
            },
        });
    }
    let mut out = Vec::new();
    for (k, (&chart, &set)) in charts.iter().zip(sets).enumerate() {
        set.check(k, chart, vessel)?;
        for d in set.dangers() {
            if !reach.meets(d.bbox.as_ref()) {
                continue;
            }
            let feature = chart
                .features
                .get(d.feature)
                .filter(|f| rank_fits(d.rank, f.objl))
                .ok_or_else(|| wrong_feature(k, d))?;
            let shape = match d.point {
                Some(p) => DangerShape::Point(p),
                None => DangerShape::Geometry(&feature.geometry),
            };
            out.push(Picked {
                chart: k,
                feature,
                shape,
                rank: d.rank,
                why: &d.why,
            });
        }
    }
    // Stable: within one table row, chart order then each set's order are kept.
    out.sort_by_key(|d| d.rank);
    Ok(out)
}

/// Positions in continuous grid coordinates, non-finite ones left out.
pub(super) fn project(frame: &Frame, pts: &[LonLat]) -> Vec<Pt> {
    pts.iter()
        .filter(|p| p.lon.is_finite() && p.lat.is_finite())
        .map(|&p| {
            let (c, r) = frame.to_grid(p);
            [c, r]
        })
        .collect()
}

/// The rings of a polygon (exterior first) in grid coordinates.
pub(super) fn project_polygon(frame: &Frame, p: &Polygon) -> Vec<Vec<Pt>> {
    std::iter::once(&p.exterior)
        .chain(&p.holes)
        .map(|ring| project(frame, ring))
        .collect()
}

/// One block reason per danger, in the dangers' order, then the reason "outside the charts'
/// coverage"; returns the reasons and the 1-based index of that last one.
pub(super) fn reasons(charts: &[&Chart], dangers: &[Picked<'_>]) -> (Vec<BlockCause>, u32) {
    let mut reasons: Vec<BlockCause> = dangers
        .iter()
        .map(|d| BlockCause::Danger {
            class: d.feature.objl,
            rcid: d.feature.rcid,
            cell_name: charts
                .get(d.chart)
                .and_then(|c| c.cells.get(d.feature.cell))
                .map(|c| c.name.clone())
                .unwrap_or_default(),
            why: d.why.clone(),
        })
        .collect();
    reasons.push(BlockCause::OutsideCoverage);
    let outside = reasons.len() as u32;
    (reasons, outside)
}
