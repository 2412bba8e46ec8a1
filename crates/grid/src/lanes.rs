//! The direction of traffic in each grid cell of a traffic separation scheme: what the
//! planners' directional move costs ([`crate::costs`]) are made from.
//!
//! - **Lane parts (TSSLPT)**: a cell whose closed square touches a TSSLPT area with an ORIENT
//!   takes that ORIENT, the direction of traffic flow (S-57 Appendix A: "ORIENT: the
//!   direction of traffic flow"). A lane part without ORIENT gives no direction: nothing can
//!   be said about which way it runs. Touching, not the centre, decides, as for dangers: a
//!   route that keeps to the lane rule in every cell it crosses then never runs inside the
//!   lane's polygon against its flow, which is what the vector check measures (with centres
//!   only, a leg along a lane's edge ran up to half a cell inside it the wrong way, for as
//!   long as the edge went on).
//! - **Roundabouts (TSSRON)**: traffic goes round the roundabout's centre anticlockwise (IMO
//!   Ships' Routeing, "roundabout": a separation point or circular zone and a circular lane
//!   within which traffic moves counter-clockwise). The centre is the area centroid of the
//!   polygon's exterior ring (the middle of the ring's circle, whatever the central
//!   separation zone is drawn like), and a cell's direction (in every cell its square
//!   touches) is the tangent anticlockwise round it. Where a chart gives the roundabout's own lane parts (TSSLPT inside the
//!   TSSRON), those are "as charted" and take precedence. An ORIENT on a TSSRON is not read:
//!   one bearing cannot describe a flow round a ring (sailing it literally would send a
//!   vessel against the circulation on the far side).
//! - **Separation zones and lines, boundaries, crossings and precautionary areas** (TSEZNE,
//!   TSELNE, TSSBND, TSSCRS, PRCARE) give no direction: there is no single direction of flow
//!   in a crossing or precautionary area (traffic may come from any side, COLREG Rule 10 and
//!   IMO Ships' Routeing), and zones and lines are for the area policy to block.
//!
//! A chart feature of scale group `g` applies in a grid cell where `g ≤ coarsest` (as its
//! dangers do, see [`crate::build`]): where cells of several scales give a direction to one
//! grid cell, the finest scale wins, then a TSSLPT over a TSSRON, then the first feature.
//!
//! # Frame: which way is north
//! Directions are stored in the grid's own frame: degrees clockwise from the grid's "up"
//! (decreasing row), measured on the grid in metres (a column is
//! [`NavGrid::cell_size_m`](crate::NavGrid::cell_size_m)`.0` wide, a row `.1` high), the
//! frame in which the planners measure the bearing of a move. In a [`Frame::Degrees`] grid up
//! is true north. In a [`Frame::Metric`] grid (local transverse Mercator) up is grid north,
//! which differs from true north by the meridian convergence `γ ≈ Δλ · sin φ` (up to about 2°
//! at the 285 km edge of a region at 39° N): each ORIENT is turned into the grid's frame by
//! projecting a short step along it from the middle of each run of cells, so the correction
//! is exact to the convergence's change across one run (well under 0.01° for any lane). In
//! a degree grid the move bearings use the cell's metric size at the grid's central
//! latitude, so away from it an angle off a lane is off by the change of `cos φ` (under 0.5°
//! for a grid 1° of latitude tall at 39° N); the 90° limit of a lane is checked in that
//! frame.

use encroute_s57::{Chart, Feature, Geometry, LonLat, ObjectClass, Polygon};

use crate::areas::{attr, class};
use crate::navgrid::Frame;
use crate::projection::metres_per_degree;
use crate::raster::{self, Pt};

/// How far along a direction the frame is probed, degrees of latitude (about 11 m).
const PROBE_DEG: f64 = 1e-4;

/// The shape of the grid the directions are for.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneGrid<'a> {
    pub frame: &'a Frame,
    pub width: u32,
    pub height: u32,
    /// Cell width and height in metres.
    pub cell_m: (f64, f64),
}

/// The direction of traffic (degrees clockwise from the grid's up, see the module doc) of
/// every cell, row-major, NaN outside lanes and roundabouts. `group(chart, feature)` is the
/// scale group of a feature's chart cell, `coarsest` the coarsest group governing each cell.
pub(crate) fn directions(
    charts: &[&Chart],
    grid: LaneGrid<'_>,
    group: impl Fn(usize, &Feature) -> u16,
    coarsest: &[u16],
) -> Vec<f32> {
    let n = grid.width as usize * grid.height as usize;
    let mut dir = vec![f32::NAN; n];
    if coarsest.len() != n {
        return dir;
    }
    // Precedence key of the direction each cell holds: (group, roundabout?), lower wins.
    let mut key = vec![(u16::MAX, true); n];
    for (k, chart) in charts.iter().enumerate() {
        for f in &chart.features {
            let Some(source) = Source::of(f) else {
                continue;
            };
            let Geometry::Area(polys) = &f.geometry else {
                continue;
            };
            let g = group(k, f);
            for p in polys {
                let rings = project_polygon(grid.frame, p);
                let mut set = |i: usize, d: f64| {
                    let this = (g, source.is_roundabout());
                    if g <= coarsest[i] && this < key[i] {
                        key[i] = this;
                        dir[i] = d as f32;
                    }
                };
                source.paint(&rings, grid, &mut set);
            }
        }
    }
    dir
}

/// Where a feature's direction comes from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// A lane part's ORIENT, degrees true.
    Lane(f64),
    /// A roundabout: anticlockwise round its centre.
    Roundabout,
}

impl Source {
    fn of(f: &Feature) -> Option<Self> {
        if f.objl == ObjectClass::TSSLPT {
            let o = f.attr_f64(attr::ORIENT).filter(|o| o.is_finite())?;
            Some(Source::Lane(o))
        } else if f.objl == class::TSSRON {
            Some(Source::Roundabout)
        } else {
            None
        }
    }

    fn is_roundabout(self) -> bool {
        matches!(self, Source::Roundabout)
    }

    /// Calls `set(index, direction)` for every cell whose closed square touches `rings`.
    fn paint(self, rings: &[Vec<Pt>], grid: LaneGrid<'_>, set: &mut impl FnMut(usize, f64)) {
        let wu = grid.width as usize;
        match self {
            Source::Lane(orient) => {
                raster::polygon(rings, grid.width, grid.height, &mut |r, a, b| {
                    let mid = (f64::from(a) + f64::from(b) + 1.0) / 2.0;
                    let d = grid_bearing(grid, (mid, f64::from(r) + 0.5), orient);
                    for c in a..=b {
                        set(r as usize * wu + c as usize, d);
                    }
                })
            }
            Source::Roundabout => {
                let Some(centre) = rings.first().and_then(|e| centroid(e)) else {
                    return;
                };
                raster::polygon(rings, grid.width, grid.height, &mut |r, a, b| {
                    for c in a..=b {
                        let at = (f64::from(c) + 0.5, f64::from(r) + 0.5);
                        if let Some(d) = anticlockwise(grid.cell_m, centre, at) {
                            set(r as usize * wu + c as usize, d);
                        }
                    }
                })
            }
        }
    }
}

/// The bearing of a grid displacement (columns east, rows south) in the grid's metric frame,
/// degrees clockwise from up in 0..360.
pub(crate) fn bearing_of(cell_m: (f64, f64), dcol: f64, drow: f64) -> f64 {
    (dcol * cell_m.0)
        .atan2(-drow * cell_m.1)
        .to_degrees()
        .rem_euclid(360.0)
}

/// The direction `true_deg` (degrees true) at grid position `at` (column, row), in the
/// grid's frame: the bearing of a short step along it, projected (see the module doc).
fn grid_bearing(grid: LaneGrid<'_>, at: (f64, f64), true_deg: f64) -> f64 {
    let p = grid.frame.to_lonlat(at.0, at.1);
    let (m_lon, m_lat) = metres_per_degree(p.lat);
    let (s, c) = true_deg.to_radians().sin_cos();
    let step = |k: f64| {
        let q = LonLat::new(
            p.lon + k * s * PROBE_DEG * m_lat / m_lon.max(1e-9),
            p.lat + k * c * PROBE_DEG,
        );
        grid.frame.to_grid(q)
    };
    let (a, b) = (step(-1.0), step(1.0));
    let d = bearing_of(grid.cell_m, b.0 - a.0, b.1 - a.1);
    if d.is_finite() {
        d
    } else {
        true_deg.rem_euclid(360.0)
    }
}

/// The tangent anticlockwise round `centre` at `at` (both in grid coordinates), degrees
/// clockwise from up; `None` at the centre itself.
fn anticlockwise(cell_m: (f64, f64), centre: Pt, at: (f64, f64)) -> Option<f64> {
    // In metres east (x) and north (y) of the centre; anticlockwise turns (x, y) to (−y, x).
    let x = (at.0 - centre[0]) * cell_m.0;
    let y = -(at.1 - centre[1]) * cell_m.1;
    if x == 0.0 && y == 0.0 {
        return None;
    }
    Some((-y).atan2(x).to_degrees().rem_euclid(360.0))
}

/// The area centroid of a ring (grid coordinates, either orientation); the mean of its
/// vertices when the ring has no area, `None` when it has no vertex.
fn centroid(ring: &[Pt]) -> Option<Pt> {
    let n = ring.len();
    if n == 0 {
        return None;
    }
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let (p, q) = (ring[k], ring[(k + 1) % n]);
        let cross = p[0] * q[1] - q[0] * p[1];
        a += cross;
        cx += (p[0] + q[0]) * cross;
        cy += (p[1] + q[1]) * cross;
    }
    if a.abs() > 1e-12 {
        return Some([cx / (3.0 * a), cy / (3.0 * a)]);
    }
    let k = n as f64;
    Some([
        ring.iter().map(|p| p[0]).sum::<f64>() / k,
        ring.iter().map(|p| p[1]).sum::<f64>() / k,
    ])
}

/// The rings of a polygon (exterior first) in grid coordinates, non-finite positions left
/// out.
fn project_polygon(frame: &Frame, p: &Polygon) -> Vec<Vec<Pt>> {
    std::iter::once(&p.exterior)
        .chain(&p.holes)
        .map(|ring| {
            ring.iter()
                .filter(|q| q.lon.is_finite() && q.lat.is_finite())
                .map(|&q| {
                    let (c, r) = frame.to_grid(q);
                    [c, r]
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::projection::LocalProjection;

    #[test]
    fn a_roundabout_turns_anticlockwise() {
        let m = (10.0, 10.0);
        let c = [5.0, 5.0];
        // East of the centre traffic goes north; north of it, west; west, south; south, east.
        let at = |col: f64, row: f64| anticlockwise(m, c, (col, row)).unwrap();
        assert!((at(8.0, 5.0) - 0.0).abs() < 1e-9);
        assert!((at(5.0, 2.0) - 270.0).abs() < 1e-9);
        assert!((at(2.0, 5.0) - 180.0).abs() < 1e-9);
        assert!((at(5.0, 8.0) - 90.0).abs() < 1e-9);
        assert_eq!(anticlockwise(m, c, (5.0, 5.0)), None);
        let square = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]];
        assert_eq!(centroid(&square), Some([2.0, 1.0]));
    }

    #[test]
    fn an_orient_is_turned_by_the_meridian_convergence_of_a_metric_grid() {
        // A metric grid centred 2° of longitude west of a lane at 39° N: grid north there is
        // turned by about Δλ·sin φ = 1.26° from true north.
        let frame = Frame::Metric {
            projection: LocalProjection::new(-78.0, 39.0),
            x0: 150_000.0,
            y0: 10_000.0,
            size: 50.0,
        };
        let grid = LaneGrid {
            frame: &frame,
            width: 100,
            height: 100,
            cell_m: (50.0, 50.0),
        };
        let lane_col_row = frame.to_grid(LonLat::new(-76.0, 38.95));
        let d = grid_bearing(grid, lane_col_row, 90.0);
        let gamma = 2f64.to_radians().tan() * 38.95f64.to_radians().sin();
        // East of the central meridian true north leans west of grid north.
        let want = 90.0 - gamma.atan().to_degrees();
        assert!((d - want).abs() < 0.02, "{d} vs {want}");
        // In a degree grid up is true north, and bearings are measured in metres: at 60° N a
        // cell of 0.002° × 0.001° is about as wide as tall, so 045° true stays about 045°.
        let deg = Frame::Degrees {
            west: 0.0,
            north: 60.5,
            dlon: 0.002,
            dlat: 0.001,
        };
        let (m_lon, m_lat) = metres_per_degree(60.0);
        let g = LaneGrid {
            frame: &deg,
            width: 1000,
            height: 1000,
            cell_m: (0.002 * m_lon, 0.001 * m_lat),
        };
        let d = grid_bearing(g, deg.to_grid(LonLat::new(1.0, 60.0)), 45.0);
        assert!((d - 45.0).abs() < 0.01, "{d}");
        assert!((bearing_of((2.0, 1.0), 1.0, -1.0) - 63.434_948_822_922).abs() < 1e-9);
    }
}
