//! Which chart cell owns each grid cell: the charts' data coverage (M_COVR, CATCOV = 1) and the
//! ECDIS rule that the largest-scale cell's data wins inside its coverage.
//!
//! A grid cell is *covered* when its closed square lies inside the union of the closed
//! coverage polygons; anything else touches uncharted water and is blocked. Its *owner* is the
//! most detailed chart cell whose coverage alone holds the whole square; dangers of less
//! detailed cells are ignored there.
//!
//! Cells the coverage boundaries do not touch are decided at their centre (scanline fill).
//! Cells on a coverage boundary — typically a few thousand — get an exact test: the area of
//! each nearby coverage polygon inside the square, by Sutherland–Hodgman clipping of its rings
//! to the square (nearby = parry BVH query on the polygons' AABBs). A square is covered when
//! the areas add up to the whole square. So two adjacent cells that share a border make one
//! seamless coverage: the squares along the shared meridian are half in one, half in the
//! other, and covered.
//!
//! Coverage polygons of different cells may overlap (a harbour cell inside an approach cell);
//! there, a sum above the square's area shows the overlap, and the square is only called
//! covered when one polygon alone holds it (conservative).

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Vector;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use rayon::prelude::*;

use crate::raster::{self, Pt};

/// Owner value of a cell outside the coverage.
pub(crate) const OUTSIDE: u8 = 255;
/// Owner value of a covered cell that no single chart cell's coverage holds alone.
pub(crate) const SHARED: u8 = 254;
/// The largest number of chart cells a grid can be built from.
pub(crate) const MAX_CHART_CELLS: usize = 250;

/// One coverage polygon in grid coordinates, with the rank of its chart cell (0 = most
/// detailed).
pub(crate) struct CoverPolygon {
    pub rank: u8,
    pub rings: Vec<Vec<Pt>>,
}

/// Tolerance on a square's area (in cells²) when adding up coverage.
const AREA_EPS: f64 = 1e-9;

/// The owner of every cell: a rank, [`SHARED`] or [`OUTSIDE`].
pub(crate) fn owners(polys: &[CoverPolygon], w: u32, h: u32) -> Vec<u8> {
    let wu = w as usize;
    let mut owner = vec![OUTSIDE; wu * h as usize];
    // Interiors by centre, the most detailed rank winning.
    for p in polys {
        raster::fill(&p.rings, w, h, &mut |r, c0, c1| {
            let row = r as usize * wu;
            for o in &mut owner[row + c0 as usize..=row + c1 as usize] {
                *o = (*o).min(p.rank);
            }
        });
    }
    // Boundary cells.
    let mut boundary: Vec<usize> = Vec::new();
    for p in polys {
        for ring in &p.rings {
            raster::polyline(ring, w, h, &mut |r, c0, c1| {
                let row = r as usize * wu;
                boundary.extend(row + c0 as usize..=row + c1 as usize);
            });
        }
    }
    boundary.par_sort_unstable();
    boundary.dedup();
    let aabbs: Vec<Aabb> = polys
        .iter()
        .map(|p| {
            let pts = p.rings.iter().flatten().map(|q| Vector::new(q[0], q[1]));
            Aabb::from_points(pts)
        })
        .collect();
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
    let decided: Vec<u8> = boundary
        .par_iter()
        .map(|&i| {
            let (r, c) = ((i / wu) as f64, (i % wu) as f64);
            let square = Aabb::new(Vector::new(c, r), Vector::new(c + 1.0, r + 1.0));
            let mut sum = 0.0;
            let mut alone = OUTSIDE;
            for leaf in bvh.intersect_aabb(&square) {
                let Some(p) = polys.get(leaf as usize) else {
                    continue;
                };
                let a = area_in_square(&p.rings, c, r);
                sum += a;
                if a >= 1.0 - AREA_EPS {
                    alone = alone.min(p.rank);
                }
            }
            if alone != OUTSIDE {
                alone
            } else if (1.0 - AREA_EPS..=1.0 + AREA_EPS).contains(&sum) {
                SHARED
            } else {
                OUTSIDE
            }
        })
        .collect();
    for (&i, &o) in boundary.iter().zip(&decided) {
        // cannot fail: boundary indices come from runs clipped to the grid.
        owner[i] = o;
    }
    owner
}

/// Area (cells²) of the polygon `rings` (exterior first, then holes) inside the unit square
/// with north-west corner (`c`, `r`).
fn area_in_square(rings: &[Vec<Pt>], c: f64, r: f64) -> f64 {
    let mut total = 0.0;
    for (k, ring) in rings.iter().enumerate() {
        let a = clipped_area(ring, c, r).abs();
        if k == 0 {
            total += a;
        } else {
            total -= a;
        }
    }
    total.max(0.0)
}

/// Shoelace area of a ring clipped (Sutherland–Hodgman) to the square
/// `[c, c+1] × [r, r+1]`; sign follows the ring's orientation.
fn clipped_area(ring: &[Pt], c: f64, r: f64) -> f64 {
    let mut pts: Vec<Pt> = ring.to_vec();
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    // (axis, bound, keep >= bound)
    for (axis, bound, keep_ge) in [
        (0usize, c, true),
        (0, c + 1.0, false),
        (1, r, true),
        (1, r + 1.0, false),
    ] {
        if pts.is_empty() {
            return 0.0;
        }
        let inside = |p: &Pt| {
            if keep_ge {
                p[axis] >= bound
            } else {
                p[axis] <= bound
            }
        };
        let mut out = Vec::with_capacity(pts.len() + 4);
        for i in 0..pts.len() {
            let cur = pts[i];
            let prev = pts[(i + pts.len() - 1) % pts.len()];
            let (ci, pi) = (inside(&cur), inside(&prev));
            if ci != pi {
                let t = (bound - prev[axis]) / (cur[axis] - prev[axis]);
                let mut x = [
                    prev[0] + t * (cur[0] - prev[0]),
                    prev[1] + t * (cur[1] - prev[1]),
                ];
                x[axis] = bound;
                out.push(x);
            }
            if ci {
                out.push(cur);
            }
        }
        pts = out;
    }
    let n = pts.len();
    let mut s = 0.0;
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        s += a[0] * b[1] - b[0] * a[1];
    }
    s / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Pt> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
    }

    #[test]
    fn clipping_measures_the_part_inside() {
        assert!((area_in_square(&[rect(-5.0, -5.0, 5.0, 5.0)], 1.0, 1.0) - 1.0).abs() < 1e-12);
        assert!((area_in_square(&[rect(0.0, 0.0, 1.5, 9.0)], 1.0, 1.0) - 0.5).abs() < 1e-12);
        assert_eq!(area_in_square(&[rect(3.0, 3.0, 4.0, 4.0)], 1.0, 1.0), 0.0);
        let holed = [rect(-5.0, -5.0, 5.0, 5.0), rect(1.25, 1.25, 1.75, 1.75)];
        assert!((area_in_square(&holed, 1.0, 1.0) - 0.75).abs() < 1e-12);
    }

    #[test]
    fn adjacent_coverages_leave_no_seam() {
        // Two cells meeting at x = 4.3, same rank; a third, more detailed, inside the first.
        let polys = [
            CoverPolygon {
                rank: 1,
                rings: vec![rect(0.2, 0.2, 4.3, 5.7)],
            },
            CoverPolygon {
                rank: 1,
                rings: vec![rect(4.3, 0.2, 9.6, 5.7)],
            },
            CoverPolygon {
                rank: 0,
                rings: vec![rect(1.0, 1.0, 3.0, 3.0)],
            },
        ];
        let o = owners(&polys, 10, 6);
        let at = |r: usize, c: usize| o[r * 10 + c];
        // Row 0 and row 5 touch the outer boundary; column 0 and 9 too.
        assert!((0..10).all(|c| at(0, c) == OUTSIDE && at(5, c) == OUTSIDE));
        assert_eq!(at(2, 0), OUTSIDE);
        assert_eq!(at(2, 9), OUTSIDE);
        // Column 4 straddles the shared border: covered by both together.
        assert_eq!(at(2, 4), SHARED);
        assert_eq!(at(2, 5), 1);
        assert_eq!(at(1, 1), 0);
        assert_eq!(at(2, 2), 0);
        assert_eq!(at(3, 1), 1);
    }
}
