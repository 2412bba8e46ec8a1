//! Which chart cells govern each grid cell: the charts' data coverage (M_COVR, CATCOV = 1) and
//! the ECDIS rule that the largest-scale cell's data wins inside its coverage.
//!
//! Chart cells are put in *scale groups*, one per distinct compilation scale: group 0 holds the
//! largest scale (smallest CSCL denominator; an unknown scale, 0, counts as the smallest). A
//! point p is *governed* by the finest group one of whose coverage polygons holds p (closed
//! polygons, holes respected). Two cells of one scale are one group: where they overlap, both
//! govern, so the dangers of both apply.
//!
//! For every grid cell (its closed square s) this module decides:
//!
//! * *covered*: the union of all coverage polygons, of every group, holds the whole square.
//!   Anything else touches uncharted water and is blocked ([`OUTSIDE`]). So a point inside any
//!   cell's coverage is never "outside coverage", and adjacent or overlapping cells are
//!   seamless whatever their scales: only the union counts.
//! * `coarsest(s)`: the coarsest group that governs some part of positive area of the square.
//!
//! The grid builder applies a danger of a chart cell of group g in square s exactly when
//! `g <= coarsest(s)`. That is conservative: a danger applies wherever its own cell governs any
//! part of the square (so a route in the square cannot reach a point where the danger rules
//! without the square being blocked), and the danger of a finer cell is never ignored, even
//! where a coarser cell governs. Only the dangers of cells coarser than every cell governing
//! the square are left out: there a finer chart shows the same water in more detail, which is
//! the "best scale wins" of an ECDIS. Points of zero area (a polygon meeting the square along
//! an edge) are governed as in the neighbouring square, which shares them.
//!
//! Squares the coverage boundaries do not touch are wholly inside or outside each polygon, so
//! their centre decides (scanline fill): covered when some polygon holds the centre, and
//! `coarsest` = the finest group holding it. Squares on a boundary — typically a few thousand —
//! are measured exactly: each nearby polygon (parry BVH on the polygons' AABBs) is clipped to
//! the square (Sutherland–Hodgman), and the clipped pieces are measured by a vertical slab
//! decomposition. Between consecutive x values where a vertex lies or two edges cross, no edge
//! ends or crosses another, so along every vertical line of the slab the pieces' intervals keep
//! their order and their lengths vary linearly: the length at the slab's middle times its
//! width is the slab's exact area. Walking the groups finest first, the part each group adds
//! to the union so far is the area it governs; what no group covers is the uncovered area.
//!
//! [`finest_touching`] gives what an optimistic coarse level needs instead: the finest group
//! whose coverage touches the closed square at all.

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Vector;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use rayon::prelude::*;

use crate::raster::{self, Pt};

/// Group value of a grid cell outside the coverage (and the largest group count + 1).
pub(crate) const OUTSIDE: u16 = u16::MAX;

/// One coverage polygon in grid coordinates, with the scale group of its chart cell (0 = most
/// detailed).
#[derive(Debug)]
pub(crate) struct CoverPolygon {
    pub group: u16,
    pub rings: Vec<Vec<Pt>>,
}

/// Tolerance on a square's uncovered area (in cells²).
const AREA_EPS: f64 = 1e-9;
/// Smallest area (cells²) of a square a group must govern to count: far below [`AREA_EPS`],
/// so that rounding can only make more dangers apply, not fewer.
const PART_EPS: f64 = 1e-12;

/// `coarsest(s)` of every grid cell (row-major), or [`OUTSIDE`] when the square is not
/// wholly covered.
pub(crate) fn coarsest(polys: &[CoverPolygon], w: u32, h: u32) -> Vec<u16> {
    let mut owner = by_centre(polys, w, h);
    let boundary = boundary_cells(polys, w, h);
    let decided = measure_squares(polys, &boundary, w as usize);
    for (&i, &o) in boundary.iter().zip(&decided) {
        owner[i] = o;
    }
    owner
}

/// The finest group whose coverage holds each square's centre, or [`OUTSIDE`].
fn by_centre(polys: &[CoverPolygon], w: u32, h: u32) -> Vec<u16> {
    let wu = w as usize;
    let mut owner = vec![OUTSIDE; wu * h as usize];
    for p in polys {
        raster::fill(&p.rings, w, h, &mut |r, c0, c1| {
            let row = r as usize * wu;
            for o in &mut owner[row + c0 as usize..=row + c1 as usize] {
                *o = (*o).min(p.group);
            }
        });
    }
    owner
}

/// `coarsest` of each square at the given indices (row-major, `wu` columns), measured
/// exactly from the polygons near it (parry BVH on their AABBs).
fn measure_squares(polys: &[CoverPolygon], squares: &[usize], wu: usize) -> Vec<u16> {
    let aabbs: Vec<Aabb> = polys
        .iter()
        .map(|p| {
            let pts = p.rings.iter().flatten().map(|q| Vector::new(q[0], q[1]));
            Aabb::from_points(pts)
        })
        .collect();
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
    squares
        .par_iter()
        .map(|&i| {
            let (r, c) = ((i / wu) as f64, (i % wu) as f64);
            let square = Aabb::new(Vector::new(c, r), Vector::new(c + 1.0, r + 1.0));
            let pieces: Vec<Piece> = bvh
                .intersect_aabb(&square)
                .filter_map(|leaf| polys.get(leaf as usize))
                .filter_map(|p| clip_polygon(p, c, r))
                .collect();
            decide(pieces)
        })
        .collect()
}

/// The finest group whose coverage touches each closed square (boundary or interior), or
/// [`OUTSIDE`] when none does.
pub(crate) fn finest_touching(polys: &[CoverPolygon], w: u32, h: u32) -> Vec<u16> {
    let wu = w as usize;
    let mut owner = vec![OUTSIDE; wu * h as usize];
    for p in polys {
        raster::polygon(&p.rings, w, h, &mut |r, c0, c1| {
            let row = r as usize * wu;
            for o in &mut owner[row + c0 as usize..=row + c1 as usize] {
                *o = (*o).min(p.group);
            }
        });
    }
    owner
}

/// Indices of the grid cells some coverage ring touches, sorted, each once.
fn boundary_cells(polys: &[CoverPolygon], w: u32, h: u32) -> Vec<usize> {
    let wu = w as usize;
    let mut boundary: Vec<usize> = Vec::new();
    for p in polys {
        raster::boundary(&p.rings, w, h, &mut |r, c0, c1| {
            let row = r as usize * wu;
            boundary.extend(row + c0 as usize..=row + c1 as usize);
        });
    }
    boundary.par_sort_unstable();
    boundary.dedup();
    boundary
}

/// A coverage polygon clipped to one square, in the square's own coordinates (`[0, 1]²`).
struct Piece {
    group: u16,
    rings: Vec<Vec<Pt>>,
}

fn clip_polygon(p: &CoverPolygon, c: f64, r: f64) -> Option<Piece> {
    let rings: Vec<Vec<Pt>> = p
        .rings
        .iter()
        .map(|ring| {
            clip_ring(ring, c, r)
                .into_iter()
                .map(|q| [q[0] - c, q[1] - r])
                .collect::<Vec<Pt>>()
        })
        .filter(|ring| ring.len() >= 3)
        .collect();
    (!rings.is_empty()).then_some(Piece {
        group: p.group,
        rings,
    })
}

/// `coarsest` of one boundary square from the pieces of coverage clipped to it.
fn decide(mut pieces: Vec<Piece>) -> u16 {
    pieces.sort_by_key(|p| p.group);
    let (parts, covered) = governed_areas(&pieces);
    if 1.0 - covered > AREA_EPS {
        return OUTSIDE;
    }
    parts
        .iter()
        .filter(|&&(_, a)| a > PART_EPS)
        .map(|&(g, _)| g)
        .max()
        .unwrap_or(OUTSIDE)
}

/// The edges of each piece's rings, rings closed, zero-length edges left out.
fn piece_edges(pieces: &[Piece]) -> Vec<Vec<(Pt, Pt)>> {
    pieces
        .iter()
        .map(|piece| {
            let mut out = Vec::new();
            for ring in &piece.rings {
                let n = ring.len();
                for i in 0..n {
                    let (a, b) = (ring[i], ring[(i + 1) % n]);
                    if a != b {
                        out.push((a, b));
                    }
                }
            }
            out
        })
        .collect()
}

/// The x of the common point of two segments when they meet at exactly one point.
fn crossing_x(a: (Pt, Pt), b: (Pt, Pt)) -> Option<f64> {
    let (p, r) = (a.0, [a.1[0] - a.0[0], a.1[1] - a.0[1]]);
    let (q, s) = (b.0, [b.1[0] - b.0[0], b.1[1] - b.0[1]]);
    let den = r[0] * s[1] - r[1] * s[0];
    if den == 0.0 {
        return None;
    }
    let qp = [q[0] - p[0], q[1] - p[1]];
    let t = (qp[0] * s[1] - qp[1] * s[0]) / den;
    let u = (qp[0] * r[1] - qp[1] * r[0]) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then(|| p[0] + t * r[0])
}

/// The slab boundaries: 0, 1, every vertex x and every x where two edges cross, within
/// `[0, 1]`, sorted, each once.
fn slab_xs(edges: &[Vec<(Pt, Pt)>]) -> Vec<f64> {
    let all: Vec<(Pt, Pt)> = edges.iter().flatten().copied().collect();
    let mut xs = vec![0.0, 1.0];
    xs.extend(all.iter().map(|e| e.0[0]));
    for (i, &a) in all.iter().enumerate() {
        for &b in &all[i + 1..] {
            if let Some(x) = crossing_x(a, b) {
                xs.push(x);
            }
        }
    }
    xs.retain(|x| (0.0..=1.0).contains(x));
    xs.sort_unstable_by(f64::total_cmp);
    xs.dedup();
    xs
}

/// Appends the y-intervals (within `[0, 1]`) of one piece on the vertical line at `x`
/// (even-odd over its rings). `x` must be no vertex's x.
fn intervals_at(edges: &[(Pt, Pt)], x: f64, out: &mut Vec<(f64, f64)>) {
    let mut ys: Vec<f64> = edges
        .iter()
        .filter(|e| (e.0[0] < x) != (e.1[0] < x))
        .map(|&(a, b)| a[1] + (x - a[0]) / (b[0] - a[0]) * (b[1] - a[1]))
        .collect();
    ys.sort_unstable_by(f64::total_cmp);
    for pair in ys.chunks_exact(2) {
        let (lo, hi) = (pair[0].clamp(0.0, 1.0), pair[1].clamp(0.0, 1.0));
        if hi > lo {
            out.push((lo, hi));
        }
    }
}

/// Total length of a set of intervals (overlaps counted once); sorts them.
fn union_length(iv: &mut [(f64, f64)]) -> f64 {
    iv.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut total = 0.0;
    let mut cur: Option<(f64, f64)> = None;
    for &(lo, hi) in iv.iter() {
        cur = match cur {
            Some((a, b)) if lo <= b => Some((a, b.max(hi))),
            Some((a, b)) => {
                total += b - a;
                Some((lo, hi))
            }
            None => Some((lo, hi)),
        };
    }
    total + cur.map_or(0.0, |(a, b)| b - a)
}

/// The pieces of each group: `(group, first piece, end)`, for pieces sorted by group.
fn group_ranges(pieces: &[Piece]) -> Vec<(u16, usize, usize)> {
    let mut out: Vec<(u16, usize, usize)> = Vec::new();
    for (k, p) in pieces.iter().enumerate() {
        match out.last_mut() {
            Some(last) if last.0 == p.group => last.2 = k + 1,
            _ => out.push((p.group, k, k + 1)),
        }
    }
    out
}

/// For pieces sorted by group: the area each group governs (the part of the square it adds to
/// the union of the finer groups' coverage), and the covered area in all.
fn governed_areas(pieces: &[Piece]) -> (Vec<(u16, f64)>, f64) {
    let edges = piece_edges(pieces);
    let ranges = group_ranges(pieces);
    let mut parts: Vec<(u16, f64)> = ranges.iter().map(|&(g, _, _)| (g, 0.0)).collect();
    let mut covered = 0.0;
    let mut taken: Vec<(f64, f64)> = Vec::new();
    for slab in slab_xs(&edges).windows(2) {
        let width = slab[1] - slab[0];
        let x = 0.5 * (slab[0] + slab[1]);
        taken.clear();
        let mut before = 0.0;
        for (part, &(_, first, end)) in parts.iter_mut().zip(&ranges) {
            for e in &edges[first..end] {
                intervals_at(e, x, &mut taken);
            }
            let now = union_length(&mut taken);
            part.1 += (now - before) * width;
            before = now;
        }
        covered += before * width;
    }
    (parts, covered)
}

/// Sutherland–Hodgman clipping of a ring to the square `[c, c+1] × [r, r+1]`.
fn clip_ring(ring: &[Pt], c: f64, r: f64) -> Vec<Pt> {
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
            break;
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
    pts
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Pt> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]
    }

    fn poly(group: u16, rings: Vec<Vec<Pt>>) -> CoverPolygon {
        CoverPolygon { group, rings }
    }

    /// (areas governed per group, covered area) of the polygons in the square at (c, r).
    fn measure(polys: &[CoverPolygon], c: f64, r: f64) -> (Vec<(u16, f64)>, f64) {
        let mut pieces: Vec<Piece> = polys.iter().filter_map(|p| clip_polygon(p, c, r)).collect();
        pieces.sort_by_key(|p| p.group);
        governed_areas(&pieces)
    }

    #[test]
    fn clipping_measures_the_part_inside() {
        let area = |rings: Vec<Vec<Pt>>| measure(&[poly(0, rings)], 1.0, 1.0).1;
        assert!((area(vec![rect(-5.0, -5.0, 5.0, 5.0)]) - 1.0).abs() < 1e-12);
        assert!((area(vec![rect(0.0, 0.0, 1.5, 9.0)]) - 0.5).abs() < 1e-12);
        assert_eq!(area(vec![rect(3.0, 3.0, 4.0, 4.0)]), 0.0);
        let holed = vec![rect(-5.0, -5.0, 5.0, 5.0), rect(1.25, 1.25, 1.75, 1.75)];
        assert!((area(holed) - 0.75).abs() < 1e-12);
        // A triangle cutting the square along its diagonal, and one crossing it.
        let tri = vec![vec![[1.0, 1.0], [2.0, 1.0], [1.0, 2.0]]];
        assert!((area(tri) - 0.5).abs() < 1e-12);
        let a = poly(0, vec![rect(0.0, 0.0, 1.5, 3.0)]);
        let b = poly(1, vec![vec![[1.0, 1.0], [2.0, 2.0], [2.0, 1.0]]]);
        let (parts, covered) = measure(&[a, b], 1.0, 1.0);
        // b (0.5) minus its part under a (a triangle of 0.125): 0.375.
        assert!((parts[0].1 - 0.5).abs() < 1e-12 && (parts[1].1 - 0.375).abs() < 1e-12);
        assert!((covered - 0.875).abs() < 1e-12);
    }

    #[test]
    fn adjacent_coverages_leave_no_seam() {
        // Two cells meeting at x = 4.3, same group; a third, more detailed, inside the first.
        let polys = [
            poly(1, vec![rect(0.2, 0.2, 4.3, 5.7)]),
            poly(1, vec![rect(4.3, 0.2, 9.6, 5.7)]),
            poly(0, vec![rect(1.0, 1.0, 3.0, 3.0)]),
        ];
        let o = coarsest(&polys, 10, 6);
        let at = |r: usize, c: usize| o[r * 10 + c];
        // Row 0 and row 5 touch the outer boundary; column 0 and 9 too.
        assert!((0..10).all(|c| at(0, c) == OUTSIDE && at(5, c) == OUTSIDE));
        assert_eq!(at(2, 0), OUTSIDE);
        assert_eq!(at(2, 9), OUTSIDE);
        // Column 4 straddles the shared border: covered by both together.
        assert_eq!(at(2, 4), 1);
        assert_eq!(at(2, 5), 1);
        assert_eq!(at(1, 1), 0);
        assert_eq!(at(2, 2), 0);
        // Touched by the detailed cell only along its edge: governed by the coarser one.
        assert_eq!(at(3, 1), 1);
    }

    #[test]
    fn three_scales_over_a_seam_leave_nothing_outside_inside_the_union() {
        // Two cells of group 1 meeting on x = 5; a finer cell (group 0) whose boundary crosses
        // the seam, reaching past the others' outer edge; a coarser one (group 2) further out.
        let polys = [
            poly(1, vec![rect(1.0, 1.0, 5.0, 9.0)]),
            poly(1, vec![rect(5.0, 1.0, 9.0, 9.0)]),
            poly(
                0,
                vec![vec![[3.3, 0.5], [6.7, 2.9], [6.2, 7.1], [2.6, 4.4]]],
            ),
            poly(2, vec![rect(8.5, 3.0, 11.0, 6.0)]),
        ];
        let (w, h) = (12, 10);
        let o = coarsest(&polys, w, h);
        for r in 0..h as usize {
            for c in 0..w as usize {
                let inside_union = (1..=8).contains(&r) && (1..=8).contains(&c)
                    || (3..=5).contains(&r) && (9..=10).contains(&c);
                let got = o[r * w as usize + c];
                assert_eq!(got != OUTSIDE, inside_union, "square ({r}, {c}): {got}");
            }
        }
        // Where the fine cell's boundary crosses a square, the coarser cell governs a part.
        assert_eq!(o[12 + 4], 1);
        assert_eq!(o[12 + 5], 1);
        assert_eq!(o[4 * 12 + 4], 0);
        assert_eq!(o[4 * 12 + 5], 0);
        // The coarsest cell governs only where no finer one holds the water.
        assert_eq!(o[4 * 12 + 8], 1);
        assert_eq!(o[4 * 12 + 9], 2);
        // Above the others, the fine cell sticks out (row 0): not wholly covered.
        assert_eq!(o[3], OUTSIDE);
    }

    fn inside(rings: &[Vec<Pt>], p: Pt) -> bool {
        let mut odd = false;
        for ring in rings {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                if (a[1] > p[1]) != (b[1] > p[1]) {
                    let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                    if p[0] < x {
                        odd = !odd;
                    }
                }
            }
        }
        odd
    }

    /// The finest group holding `p`, or `None`.
    fn governing(polys: &[CoverPolygon], p: Pt) -> Option<u16> {
        polys
            .iter()
            .filter(|q| inside(&q.rings, p))
            .map(|q| q.group)
            .min()
    }

    /// 8 × 8 sample points in square (r, c), at the centres of its sub-squares.
    fn samples(r: u32, c: u32) -> impl Iterator<Item = Pt> {
        (0..64).map(move |k| {
            let (i, j) = (k % 8, k / 8);
            [
                f64::from(c) + (f64::from(i) + 0.5) / 8.0,
                f64::from(r) + (f64::from(j) + 0.5) / 8.0,
            ]
        })
    }

    const W: u32 = 6;
    const H: u32 = 5;

    fn rectangles() -> impl Strategy<Value = Vec<CoverPolygon>> {
        // Corners on a quarter-cell lattice, so each 1/8 sub-square is wholly in or out.
        let q = |n: i32| (-2..=4 * n + 2).prop_map(|v| f64::from(v) / 4.0);
        let one = (q(W as i32), q(H as i32), 1..=12i32, 1..=12i32, 0u16..4).prop_map(
            |(x, y, dx, dy, g)| {
                poly(
                    g,
                    vec![rect(x, y, x + f64::from(dx) / 4.0, y + f64::from(dy) / 4.0)],
                )
            },
        );
        proptest::collection::vec(one, 1..7)
    }

    fn polygons() -> impl Strategy<Value = Vec<CoverPolygon>> {
        let pt = (-1.0..(f64::from(W) + 1.0), -1.0..(f64::from(H) + 1.0)).prop_map(|(x, y)| [x, y]);
        let one = (proptest::collection::vec(pt, 3..6), 0u16..4)
            .prop_map(|(ring, g)| poly(g, vec![ring]));
        proptest::collection::vec(one, 1..7)
    }

    proptest! {
        #[test]
        fn rectangles_are_decided_exactly(polys in rectangles()) {
            let o = coarsest(&polys, W, H);
            for r in 0..H {
                for c in 0..W {
                    let govs: Vec<Option<u16>> = samples(r, c).map(|p| governing(&polys, p)).collect();
                    let got = o[(r * W + c) as usize];
                    if govs.iter().all(Option::is_some) {
                        let want = govs.iter().flatten().max().copied();
                        prop_assert_eq!(Some(got), want, "square ({}, {})", r, c);
                    } else {
                        prop_assert_eq!(got, OUTSIDE, "square ({}, {})", r, c);
                    }
                }
            }
        }

        #[test]
        fn polygons_are_decided_conservatively(polys in polygons()) {
            let o = coarsest(&polys, W, H);
            for r in 0..H {
                for c in 0..W {
                    let got = o[(r * W + c) as usize];
                    if got == OUTSIDE {
                        continue;
                    }
                    for p in samples(r, c) {
                        let g = governing(&polys, p);
                        prop_assert!(g.is_some(), "square ({}, {}) covered but {:?} is not", r, c, p);
                        prop_assert!(g <= Some(got), "{:?} governed by {:?} > {}", p, g, got);
                    }
                }
            }
        }
    }
}
