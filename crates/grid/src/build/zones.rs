//! The operator's keep-out and keep-in zones ([`crate::zones`]) applied to a build's cells,
//! after the dangers and coverage and before the hazard clearance. A zone blocks only cells
//! nothing else blocks, with its own reason, wherever the charts' scale groups put the cell.
//!
//! Conservative builds block a cell whose closed square touches a keep-out polygon (boundary
//! or interior, as a danger), or lies within the zone's clearance of one: the Euclidean
//! distance in metres from the square to the nearest projected edge (never overestimated:
//! the smallest metres per cell and the largest scale factor over the grid, as the hazard
//! clearance). For keep-in zones see [`crate::zones`]; "wholly inside the union" is the exact
//! area test the charts' coverage uses (`coverage.rs`).
//!
//! Optimistic builds block less, never a cell that holds a point some conservative grid on
//! the same zones leaves free: a keep-out zone blocks a square only when it lies wholly inside
//! one of the zone's polygons and none of its 8 neighbours is touched by the boundary, so every
//! point of it is at least a cell deep inside the zone (a conservative grid's frame draws the
//! same densified edges to well under a millimetre, [`crate::zones::MAX_STEP_DEG`]); the keep-in
//! set blocks a square only when no keep-in polygon touches it or any of its 8 neighbours.
//! Clearances are left out there.

use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::math::Vector;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use rayon::prelude::*;

use super::reach::Reach;
use super::runs::Mode;
use super::sources::project_polygon;
use crate::cause::BlockCause;
use crate::coverage::{self, CoverPolygon, OUTSIDE};
use crate::raster::{self, Pt};
use crate::region::Layout;
use crate::zones::{Zone, Zones};

/// Blocks the free cells of `cells` (0 = free, k = reason k − 1) that the zones block, adding
/// their reasons to `reasons`.
pub(super) fn apply(
    cells: &mut [u32],
    reasons: &mut Vec<BlockCause>,
    zones: &Zones,
    lay: &Layout,
    mode: Mode,
) {
    for zone in &zones.avoid {
        keep_out(cells, reasons, zone, lay, mode);
    }
    if !zones.within.is_empty() {
        keep_in(cells, reasons, zones, lay, mode);
    }
}

/// The polygons of a zone (each as rings in grid coordinates) that may reach the grid within
/// the zone's clearance.
fn rings_of(zone: &Zone, lay: &Layout) -> Vec<Vec<Vec<Pt>>> {
    let reach = Reach::new(lay, zone.clearance);
    zone.densified()
        .iter()
        .filter(|p| reach.meets(p.bbox().as_ref()))
        .map(|p| project_polygon(&lay.frame, p))
        .collect()
}

/// The cells a rasteriser emits, as a mask.
fn mask(lay: &Layout, fill: impl FnOnce(&mut dyn FnMut(u32, u32, u32))) -> Vec<bool> {
    let wu = lay.width as usize;
    let mut m = vec![false; wu * lay.height as usize];
    fill(&mut |r, c0, c1| {
        let row = r as usize * wu;
        m[row + c0 as usize..=row + c1 as usize].fill(true);
    });
    m
}

/// Gives the free cells of the mask the reason `cause` (pushed once, if any cell takes it).
fn block(cells: &mut [u32], reasons: &mut Vec<BlockCause>, m: &[bool], cause: BlockCause) {
    let index = reasons.len() as u32 + 1;
    let mut used = false;
    for (c, &hit) in cells.iter_mut().zip(m) {
        if hit && *c == 0 {
            *c = index;
            used = true;
        }
    }
    if used {
        reasons.push(cause);
    }
}

/// Every cell whose 8-neighbourhood (itself included) holds a cell of `m`.
fn grown(m: &[bool], lay: &Layout) -> Vec<bool> {
    let (w, h) = (lay.width as usize, lay.height as usize);
    (0..w * h)
        .into_par_iter()
        .map(|i| {
            let (r, c) = (i / w, i % w);
            (r.saturating_sub(1)..=(r + 1).min(h - 1))
                .any(|rr| (c.saturating_sub(1)..=(c + 1).min(w - 1)).any(|cc| m[rr * w + cc]))
        })
        .collect()
}

fn keep_out(
    cells: &mut [u32],
    reasons: &mut Vec<BlockCause>,
    zone: &Zone,
    lay: &Layout,
    mode: Mode,
) {
    let polys = rings_of(zone, lay);
    if polys.is_empty() {
        return;
    }
    let (w, h) = (lay.width, lay.height);
    let cause = |clearance| BlockCause::KeepOut {
        name: zone.name.clone(),
        clearance,
    };
    match mode {
        Mode::Conservative => {
            let touched = mask(lay, |mut e| {
                polys.iter().for_each(|p| raster::polygon(p, w, h, &mut e))
            });
            block(cells, reasons, &touched, cause(0.0));
            if zone.clearance > 0.0 {
                let band = near_edges(&polys, zone.clearance, lay, |i| !touched[i]);
                block(cells, reasons, &band, cause(zone.clearance));
            }
        }
        Mode::Optimistic => {
            let inner = mask(lay, |mut e| {
                polys.iter().for_each(|p| raster::interior(p, w, h, &mut e))
            });
            let edge = mask(lay, |mut e| {
                polys.iter().for_each(|p| raster::boundary(p, w, h, &mut e))
            });
            let near_edge = grown(&edge, lay);
            let deep: Vec<bool> = inner
                .iter()
                .zip(&near_edge)
                .map(|(&i, &n)| i && !n)
                .collect();
            block(cells, reasons, &deep, cause(0.0));
        }
    }
}

/// Whether each square is wholly inside the union of the polygons (each as rings).
fn inside_union(polys: &[Vec<Vec<Pt>>], lay: &Layout) -> Vec<bool> {
    let cover: Vec<CoverPolygon> = polys
        .iter()
        .map(|rings| CoverPolygon {
            group: 0,
            rings: rings.clone(),
        })
        .collect();
    coverage::coarsest(&cover, lay.width, lay.height)
        .into_iter()
        .map(|g| g != OUTSIDE)
        .collect()
}

fn keep_in(
    cells: &mut [u32],
    reasons: &mut Vec<BlockCause>,
    zones: &Zones,
    lay: &Layout,
    mode: Mode,
) {
    let names = zones.within_names();
    let per_zone: Vec<(&Zone, Vec<Vec<Vec<Pt>>>)> =
        zones.within.iter().map(|z| (z, rings_of(z, lay))).collect();
    let outside = |clearance| BlockCause::OutsideKeepIn {
        names: names.clone(),
        clearance,
    };
    if let Mode::Optimistic = mode {
        let (w, h) = (lay.width, lay.height);
        let touched = mask(lay, |mut e| {
            for (_, polys) in &per_zone {
                polys.iter().for_each(|p| raster::polygon(p, w, h, &mut e));
            }
        });
        let none: Vec<bool> = grown(&touched, lay).iter().map(|&t| !t).collect();
        block(cells, reasons, &none, outside(0.0));
        return;
    }
    let plain: Vec<Vec<Vec<Pt>>> = per_zone
        .iter()
        .filter(|(z, _)| z.clearance == 0.0)
        .flat_map(|(_, p)| p.iter().cloned())
        .collect();
    let mut inside = inside_union(&plain, lay);
    let mut allowed = inside.clone();
    let mut widest = 0.0f64;
    for (zone, polys) in per_zone.iter().filter(|(z, _)| z.clearance > 0.0) {
        let own = inside_union(polys, lay);
        let near = near_edges(polys, zone.clearance, lay, |i| own[i]);
        for (((i, a), &o), &n) in inside.iter_mut().zip(&mut allowed).zip(&own).zip(&near) {
            *i |= o;
            *a |= o && !n;
        }
        widest = widest.max(zone.clearance);
    }
    let out: Vec<bool> = inside.iter().map(|&i| !i).collect();
    block(cells, reasons, &out, outside(0.0));
    let band: Vec<bool> = inside
        .iter()
        .zip(&allowed)
        .map(|(&i, &a)| i && !a)
        .collect();
    block(cells, reasons, &band, outside(widest));
}

/// The cells (among those `consider` accepts) whose closed square lies within `clearance`
/// metres of an edge of the polygons (rings in grid coordinates).
fn near_edges(
    polys: &[Vec<Vec<Pt>>],
    clearance: f64,
    lay: &Layout,
    consider: impl Fn(usize) -> bool + Sync,
) -> Vec<bool> {
    let (cw, ch) = lay.min_cell_m;
    let radius = clearance * lay.max_scale;
    let (w, h) = (lay.width as usize, lay.height as usize);
    let m = |p: &Pt| [p[0] * cw, p[1] * ch];
    let edges: Vec<(Pt, Pt)> = polys
        .iter()
        .flatten()
        .flat_map(|ring| ring.windows(2).map(|s| (m(&s[0]), m(&s[1]))))
        .collect();
    let mut out = vec![false; w * h];
    let Some(ext) = edges
        .iter()
        .map(|(a, b)| Aabb::from_points([Vector::new(a[0], a[1]), Vector::new(b[0], b[1])]))
        .reduce(|x, y| x.merged(&y))
    else {
        return out;
    };
    let aabbs: Vec<Aabb> = edges
        .iter()
        .map(|(a, b)| Aabb::from_points([Vector::new(a[0], a[1]), Vector::new(b[0], b[1])]))
        .collect();
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
    let span = |lo: f64, hi: f64, size: f64, n: usize| {
        let a = ((lo - radius) / size).floor().max(0.0);
        let b = ((hi + radius) / size).ceil().min(n as f64);
        (a as usize, (b as usize).max(a as usize))
    };
    let (c0, c1) = span(ext.mins.x, ext.maxs.x, cw, w);
    let (r0, r1) = span(ext.mins.y, ext.maxs.y, ch, h);
    let cap = radius * radius * (1.0 + 1e-9);
    out.par_chunks_mut(w)
        .enumerate()
        .skip(r0)
        .take(r1 - r0)
        .for_each(|(r, row)| {
            for (c, v) in row.iter_mut().enumerate().take(c1).skip(c0) {
                if !consider(r * w + c) {
                    continue;
                }
                let lo = [c as f64 * cw, r as f64 * ch];
                let hi = [lo[0] + cw, lo[1] + ch];
                let query = Aabb::new(
                    Vector::new(lo[0] - radius, lo[1] - radius),
                    Vector::new(hi[0] + radius, hi[1] + radius),
                );
                *v = bvh
                    .intersect_aabb(&query)
                    .filter_map(|k| edges.get(k as usize))
                    .any(|&(a, b)| segment_square_d2(a, b, lo, hi) <= cap);
            }
        });
    out
}

/// Squared distance from the segment `a`–`b` to the closed rectangle `lo`–`hi`.
fn segment_square_d2(a: Pt, b: Pt, lo: Pt, hi: Pt) -> f64 {
    if segment_meets_box(a, b, lo, hi) {
        return 0.0;
    }
    let to_box = |p: Pt| {
        let dx = (lo[0] - p[0]).max(0.0).max(p[0] - hi[0]);
        let dy = (lo[1] - p[1]).max(0.0).max(p[1] - hi[1]);
        dx * dx + dy * dy
    };
    let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    corners
        .iter()
        .map(|&q| point_segment_d2(q, a, b))
        .fold(to_box(a).min(to_box(b)), f64::min)
}

fn point_segment_d2(p: Pt, a: Pt, b: Pt) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
    ex * ex + ey * ey
}

/// Liang–Barsky: whether the segment meets the closed box.
fn segment_meets_box(a: Pt, b: Pt, lo: Pt, hi: Pt) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for axis in 0..2 {
        let d = b[axis] - a[axis];
        for (p, q) in [(-d, a[axis] - lo[axis]), (d, hi[axis] - a[axis])] {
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
            }
        }
    }
    t0 <= t1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_square_distances() {
        let (lo, hi) = ([0.0, 0.0], [1.0, 1.0]);
        assert_eq!(segment_square_d2([-1.0, 0.5], [2.0, 0.5], lo, hi), 0.0);
        assert_eq!(segment_square_d2([0.5, 0.5], [0.6, 0.6], lo, hi), 0.0);
        assert_eq!(segment_square_d2([3.0, 0.0], [3.0, 5.0], lo, hi), 4.0);
        // A diagonal passing the corner (1, 1) at distance √2/2·(3 − 2) … from (2,3)-(3,2).
        let d = segment_square_d2([2.0, 3.0], [3.0, 2.0], lo, hi);
        assert!((d - 4.5).abs() < 1e-12, "{d}");
        assert_eq!(segment_square_d2([2.0, 2.0], [2.0, 2.0], lo, hi), 2.0);
    }
}
