//! Which chart cell governs each part of a leg, and where a danger counts.
//!
//! The cells are ranked by compilation scale with the grid's own ranking
//! ([`encroute_grid::scale_groups`]: group 0 is the largest scale). A position is *governed*
//! by the finest group whose coverage (M_COVR, CATCOV = 1, in [`CellInfo::coverage`]) holds
//! it; among cells of that one scale the first in chart order is named. A position no coverage
//! holds is outside the charts.
//!
//! Under [`Overlap::BestScale`](crate::Overlap::BestScale) a danger of a cell of group `g`
//! counts only where no finer cell's coverage holds the position (where its own cell or a
//! coarser one governs, or nothing does): exactly where the grid builder applies it. Under
//! [`Overlap::Union`](crate::Overlap::Union) every danger counts everywhere.
//!
//! [`CellInfo::coverage`]: encroute_s57::CellInfo::coverage

use encroute_grid::ScaleGroups;
use encroute_s57::{AttributeCode, Chart, Geometry, LonLat, ObjectClass, Polygon};

use crate::error::CheckError;
use crate::geometry::{cuts, lerp, meets, polygon_holds, LegPath};
use crate::report::{CoveragePart, GoverningCell};

/// One coverage polygon of one cell.
#[derive(Debug)]
struct Cover<'a> {
    chart: usize,
    cell: usize,
    group: u16,
    polygon: &'a Polygon,
    bbox: [f64; 4],
}

/// One polygon of an M_QUAL feature.
#[derive(Debug)]
struct Quality<'a> {
    chart: usize,
    cell: usize,
    catzoc: Option<u32>,
    polygon: &'a Polygon,
    bbox: [f64; 4],
}

/// The charts' cells ranked by scale, with their coverage and data quality polygons.
#[derive(Debug)]
pub(crate) struct Governing<'a> {
    charts: &'a [&'a Chart],
    groups: ScaleGroups,
    covers: Vec<Cover<'a>>,
    qualities: Vec<Quality<'a>>,
}

/// A polygon's box (every finite vertex, holes included) as the check's array.
fn polygon_bbox(p: &Polygon) -> Option<[f64; 4]> {
    p.bbox().map(|b| b.to_array())
}

impl<'a> Governing<'a> {
    /// Ranks the cells of the charts.
    ///
    /// # Errors
    /// [`CheckError::TooLarge`] for cells of 65,535 or more distinct scales.
    pub fn new(charts: &'a [&'a Chart]) -> Result<Self, CheckError> {
        let groups =
            encroute_grid::scale_groups(charts).map_err(|_| CheckError::TooManyScales {
                scales: usize::from(u16::MAX),
            })?;
        let mut covers = Vec::new();
        let mut qualities = Vec::new();
        for (k, chart) in charts.iter().enumerate() {
            for (i, cell) in chart.cells.iter().enumerate() {
                for polygon in &cell.coverage {
                    if let Some(bbox) = polygon_bbox(polygon) {
                        covers.push(Cover {
                            chart: k,
                            cell: i,
                            group: groups.group(k, i),
                            polygon,
                            bbox,
                        });
                    }
                }
            }
            for f in chart.features_of(ObjectClass::M_QUAL) {
                let Geometry::Area(polys) = &f.geometry else {
                    continue;
                };
                let catzoc = f.attr_list(AttributeCode::CATZOC).first().copied();
                for polygon in polys {
                    if let Some(bbox) = polygon_bbox(polygon) {
                        qualities.push(Quality {
                            chart: k,
                            cell: f.cell,
                            catzoc,
                            polygon,
                            bbox,
                        });
                    }
                }
            }
        }
        Ok(Self {
            charts,
            groups,
            covers,
            qualities,
        })
    }

    /// The scale group of a cell (0, finest, for an index that names no cell).
    pub fn group(&self, chart: usize, cell: usize) -> u16 {
        self.groups.group(chart, cell)
    }

    /// The coverage polygons of cells finer than `group` whose box meets `bbox`: where a
    /// danger of that group does not count under the best-scale policy.
    pub fn finer_than(&self, group: u16, bbox: &[f64; 4]) -> Vec<&'a Polygon> {
        self.covers
            .iter()
            .filter(|c| c.group < group && meets(&c.bbox, bbox))
            .map(|c| c.polygon)
            .collect()
    }

    /// The data quality polygons (M_QUAL) of one chart cell whose zone of confidence is better
    /// than `level` (1–4, [`encroute_grid::zoc::ZocLevel`]) and whose box meets `bbox`: where
    /// a danger of that cell that applies only from `level` on (a depth too shallow once the
    /// uncertainty of such a zone is taken off) does not count. The grid blocks such a danger
    /// in the cells whose worst zone is at `level` or worse, D/U where no M_QUAL is charted,
    /// so a route in free cells lies in these polygons wherever it meets the danger.
    pub fn better_zones(
        &self,
        (chart, cell): (usize, usize),
        level: u8,
        bbox: &[f64; 4],
    ) -> Vec<&'a Polygon> {
        self.qualities
            .iter()
            .filter(|q| q.chart == chart && q.cell == cell && meets(&q.bbox, bbox))
            .filter(|q| {
                q.catzoc
                    .and_then(encroute_grid::zoc::ZocLevel::of_catzoc)
                    .is_some_and(|z| (z as u8) < level)
            })
            .map(|q| q.polygon)
            .collect()
    }

    /// The governing cell at `p`: (chart, cell), or `None` outside every coverage.
    pub fn at(&self, p: LonLat) -> Option<(usize, usize)> {
        self.covers
            .iter()
            .filter(|c| {
                meets(&c.bbox, &[p.lon, p.lat, p.lon, p.lat]) && polygon_holds(c.polygon, p)
            })
            .min_by_key(|c| (c.group, c.chart, c.cell))
            .map(|c| (c.chart, c.cell))
    }

    fn cell(&self, (chart, cell): (usize, usize), catzoc: Vec<u32>) -> Option<GoverningCell> {
        let info = self.charts.get(chart)?.cells.get(cell)?;
        Some(GoverningCell {
            chart,
            cell,
            name: info.name.clone(),
            usage: info.intended_usage,
            scale: info.scale,
            edition: info.edition,
            update: info.update,
            catzoc,
        })
    }

    /// The leg in parts by governing cell, each with the CATZOC of the governing cell's M_QUAL
    /// polygons it crosses (ascending, each once); a part outside every coverage has none.
    pub fn parts(&self, leg: &LegPath) -> Vec<CoveragePart> {
        let near = leg.bbox;
        let covers: Vec<&Cover<'_>> = self
            .covers
            .iter()
            .filter(|c| meets(&c.bbox, &near))
            .collect();
        let quals: Vec<&Quality<'_>> = self
            .qualities
            .iter()
            .filter(|q| meets(&q.bbox, &near))
            .collect();
        let points: Vec<(LonLat, f64)> = leg.points().collect();
        // (governing cell, CATZOC, from, to, from_m, to_m)
        type Open = (Option<(usize, usize)>, Vec<u32>, LonLat, LonLat, f64, f64);
        let mut out: Vec<Open> = Vec::new();
        for w in points.windows(2) {
            let ((a, am), (b, bm)) = (w[0], w[1]);
            let polys = covers
                .iter()
                .map(|c| c.polygon)
                .chain(quals.iter().map(|q| q.polygon));
            let ts = cuts(a, b, polys);
            for t in ts.windows(2) {
                if t[1] <= t[0] {
                    continue;
                }
                let mid = lerp(a, b, 0.5 * (t[0] + t[1]));
                let gov = self.at(mid);
                let zoc: Vec<u32> = quals
                    .iter()
                    .filter(|q| Some((q.chart, q.cell)) == gov && polygon_holds(q.polygon, mid))
                    .filter_map(|q| q.catzoc)
                    .collect();
                let (from, to) = (lerp(a, b, t[0]), lerp(a, b, t[1]));
                let (fm, tm) = (am + t[0] * (bm - am), am + t[1] * (bm - am));
                match out.last_mut() {
                    Some(last) if last.0 == gov => {
                        last.1.extend(zoc);
                        last.3 = to;
                        last.5 = tm;
                    }
                    _ => out.push((gov, zoc, from, to, fm, tm)),
                }
            }
        }
        if out.is_empty() {
            // A leg of no length: one part at its point.
            if let Some(&(p, m)) = points.first() {
                out.push((self.at(p), Vec::new(), p, p, m, m));
            }
        }
        out.into_iter()
            .map(|(gov, mut zoc, from, to, from_m, to_m)| {
                zoc.sort_unstable();
                zoc.dedup();
                CoveragePart {
                    from,
                    to,
                    from_m,
                    to_m,
                    governing: gov.and_then(|g| self.cell(g, zoc)),
                }
            })
            .collect()
    }
}
