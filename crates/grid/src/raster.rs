//! Conservative rasterisation in continuous grid coordinates (column, row): cell (r, c) is the
//! closed square `[c, c+1] × [r, r+1]`.
//!
//! * Boundaries: a per-segment supercover walk, row band by row band. In each band the part
//!   of the segment inside `r ≤ y ≤ r+1` is an interval of x, and every cell whose closed
//!   square meets that interval is touched, including cells met only at an edge or a corner.
//! * Interiors: an even-odd scanline fill at row centres. A cell the boundary does not touch is
//!   entirely inside or entirely outside, so its centre decides.
//!
//! Both cost O(edges + rows spanned + cells emitted): never cells × edges. Cells are reported
//! as runs `(row, first col, last col)`; anything outside the grid is clipped away first, so a
//! feature far from the region costs nothing but its edges.
//!
//! Interval ends are widened by [`EPS`] cells so that rounding in the interpolation can only
//! add a cell the segment passes within 10⁻⁹ cell of, never miss one it touches.

/// A point in continuous grid coordinates: `[column, row]`.
pub(crate) type Pt = [f64; 2];

/// Widening of every interval, in cells.
pub(crate) const EPS: f64 = 1e-9;

/// Index range of cells `k` whose closed interval `[k, k+1]` meets `[lo, hi]`, clipped to
/// `0..n`; `None` when empty.
#[inline]
fn span(lo: f64, hi: f64, n: u32) -> Option<(u32, u32)> {
    let n = f64::from(n);
    let a = (lo.ceil() - 1.0).max(0.0);
    let b = hi.floor().min(n - 1.0);
    // NaN compares false: a NaN coordinate emits nothing.
    (a <= b).then_some((a as u32, b as u32))
}

#[inline]
fn finite(p: Pt) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Emits the runs of cells whose closed square touches the closed segment `p`–`q` (a point
/// when `p == q`).
pub(crate) fn segment(p: Pt, q: Pt, w: u32, h: u32, emit: &mut impl FnMut(u32, u32, u32)) {
    if !(finite(p) && finite(q)) {
        return;
    }
    let (ylo, yhi) = if p[1] <= q[1] {
        (p[1], q[1])
    } else {
        (q[1], p[1])
    };
    let Some((r0, r1)) = span(ylo - EPS, yhi + EPS, h) else {
        return;
    };
    let dy = q[1] - p[1];
    let x_at = |y: f64| -> f64 {
        let t = ((y - p[1]) / dy).clamp(0.0, 1.0);
        p[0] + t * (q[0] - p[0])
    };
    for r in r0..=r1 {
        let band_lo = f64::from(r).max(ylo);
        let band_hi = f64::from(r + 1).min(yhi);
        let (xa, xb) = if dy == 0.0 || band_lo > band_hi {
            // Horizontal, or a band the segment only reaches within EPS: take the nearer end
            // (for horizontal segments the whole x range).
            if dy == 0.0 {
                (p[0], q[0])
            } else {
                let y = band_lo.min(band_hi);
                let x = x_at(y);
                (x, x)
            }
        } else {
            (x_at(band_lo), x_at(band_hi))
        };
        let (lo, hi) = if xa <= xb { (xa, xb) } else { (xb, xa) };
        if let Some((c0, c1)) = span(lo - EPS, hi + EPS, w) {
            emit(r, c0, c1);
        }
    }
}

/// Emits every cell of the polyline's segments.
pub(crate) fn polyline(points: &[Pt], w: u32, h: u32, emit: &mut impl FnMut(u32, u32, u32)) {
    match points {
        [] => {}
        [p] => segment(*p, *p, w, h, emit),
        _ => {
            for s in points.windows(2) {
                segment(s[0], s[1], w, h, emit);
            }
        }
    }
}

/// The edges of a ring, closing it when the last point differs from the first.
fn edges(ring: &[Pt]) -> impl Iterator<Item = (Pt, Pt)> + '_ {
    let closing = match (ring.first(), ring.last()) {
        (Some(a), Some(b)) if a != b && ring.len() > 2 => Some((*b, *a)),
        _ => None,
    };
    ring.windows(2).map(|s| (s[0], s[1])).chain(closing)
}

/// Emits the runs of cells whose centre lies inside the rings (even-odd rule over all rings,
/// so holes are honoured). Cells the boundary touches may or may not be emitted: callers
/// rasterise the boundary too.
pub(crate) fn fill(rings: &[Vec<Pt>], w: u32, h: u32, emit: &mut impl FnMut(u32, u32, u32)) {
    let mut crossings: Vec<(u32, f64)> = Vec::new();
    for ring in rings {
        for (p, q) in edges(ring) {
            if p[1] == q[1] || !(finite(p) && finite(q)) {
                continue;
            }
            let (a, b) = if p[1] < q[1] { (p, q) } else { (q, p) };
            // Row centres y = r + 0.5 with a.y <= y < b.y (half-open: a vertex counts once).
            let first = (a[1] - 0.5).ceil().max(0.0);
            let last = ((b[1] - 0.5).ceil() - 1.0).min(f64::from(h) - 1.0);
            if first.partial_cmp(&last).is_none_or(|o| o.is_gt()) {
                continue;
            }
            let slope = (b[0] - a[0]) / (b[1] - a[1]);
            for r in first as u32..=last as u32 {
                let y = f64::from(r) + 0.5;
                crossings.push((r, a[0] + (y - a[1]) * slope));
            }
        }
    }
    crossings.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let wf = f64::from(w);
    for row in crossings.chunk_by(|a, b| a.0 == b.0) {
        for pair in row.chunks_exact(2) {
            let (r, x0, x1) = (pair[0].0, pair[0].1, pair[1].1);
            // Centres c + 0.5 within [x0, x1].
            let c0 = (x0 - 0.5).ceil().max(0.0);
            let c1 = (x1 - 0.5).floor().min(wf - 1.0);
            if c0 <= c1 {
                emit(r, c0 as u32, c1 as u32);
            }
        }
    }
}

/// Emits every cell whose closed square touches one of the rings (each ring closed, when its
/// last point differs from the first, by an edge back to the first).
pub(crate) fn boundary(rings: &[Vec<Pt>], w: u32, h: u32, emit: &mut impl FnMut(u32, u32, u32)) {
    for ring in rings {
        match ring.as_slice() {
            [p] => segment(*p, *p, w, h, emit),
            _ => {
                for (p, q) in edges(ring) {
                    segment(p, q, w, h, emit);
                }
            }
        }
    }
}

/// Emits the runs of cells whose closed square lies wholly inside the polygon: the centre is
/// inside (even-odd over all rings, as [`fill`]) and no ring touches the square (as
/// [`segment`] finds touching cells, so a square a ring only grazes within [`EPS`] is left
/// out too).
pub(crate) fn interior(rings: &[Vec<Pt>], w: u32, h: u32, emit: &mut impl FnMut(u32, u32, u32)) {
    let mut touched: Vec<(u32, u32, u32)> = Vec::new();
    boundary(rings, w, h, &mut |r, a, b| touched.push((r, a, b)));
    touched.sort_unstable();
    fill(rings, w, h, &mut |r, c0, c1| {
        let lo = touched.partition_point(|t| t.0 < r);
        let hi = touched.partition_point(|t| t.0 <= r);
        let mut start = c0;
        for &(_, a, b) in &touched[lo..hi] {
            if a > c1 {
                break;
            }
            if a > start {
                emit(r, start, a - 1);
            }
            start = start.max(b + 1);
            if start > c1 {
                return;
            }
        }
        emit(r, start, c1);
    });
}

/// Emits every cell whose closed square touches the closed polygon (boundary and interior).
pub(crate) fn polygon(rings: &[Vec<Pt>], w: u32, h: u32, emit: &mut impl FnMut(u32, u32, u32)) {
    for ring in rings {
        for (p, q) in edges(ring) {
            segment(p, q, w, h, emit);
        }
    }
    fill(rings, w, h, emit);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(f: impl FnOnce(&mut dyn FnMut(u32, u32, u32))) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        f(&mut |r, c0, c1| out.extend((c0..=c1).map(|c| (r, c))));
        out.sort_unstable();
        out.dedup();
        out
    }

    #[test]
    fn a_point_on_a_corner_touches_four_cells() {
        let got = cells(|e| segment([2.0, 3.0], [2.0, 3.0], 10, 10, &mut |r, a, b| e(r, a, b)));
        assert_eq!(got, [(2, 1), (2, 2), (3, 1), (3, 2)]);
        let inside = cells(|e| segment([2.5, 3.5], [2.5, 3.5], 10, 10, &mut |r, a, b| e(r, a, b)));
        assert_eq!(inside, [(3, 2)]);
    }

    #[test]
    fn a_diagonal_through_corners_touches_the_corner_neighbours() {
        // From (0,0) to (2,2): passes through the corner (1,1), which cells (0,1) and (1,0)
        // touch.
        let got = cells(|e| segment([0.0, 0.0], [2.0, 2.0], 5, 5, &mut |r, a, b| e(r, a, b)));
        assert_eq!(
            got,
            [(0, 0), (0, 1), (1, 0), (1, 1), (1, 2), (2, 1), (2, 2)]
        );
    }

    #[test]
    fn a_square_with_a_hole_fills_around_it() {
        let outer = vec![[0.5, 0.5], [9.5, 0.5], [9.5, 9.5], [0.5, 9.5], [0.5, 0.5]];
        let hole = vec![[3.2, 3.2], [3.2, 6.8], [6.8, 6.8], [6.8, 3.2], [3.2, 3.2]];
        let got = cells(|e| polygon(&[outer, hole], 10, 10, &mut |r, a, b| e(r, a, b)));
        // All 100 cells touch the outer square except the hole's strict inside: rows/cols 4..=5.
        assert_eq!(got.len(), 100 - 4);
        assert!(!got.contains(&(4, 4)) && got.contains(&(3, 3)) && got.contains(&(9, 9)));
    }

    #[test]
    fn the_interior_leaves_out_every_square_a_ring_touches() {
        let outer = vec![[0.5, 0.5], [9.5, 0.5], [9.5, 9.5], [0.5, 9.5], [0.5, 0.5]];
        let hole = vec![[3.2, 3.2], [3.2, 6.8], [6.8, 6.8], [6.8, 3.2], [3.2, 3.2]];
        let rings = [outer, hole];
        let got = cells(|e| interior(&rings, 10, 10, &mut |r, a, b| e(r, a, b)));
        // Rows/cols 1..=8 lie inside the outer square; of those, 3..=6 touch the hole.
        let want: Vec<(u32, u32)> = (1..=8)
            .flat_map(|r| (1..=8).map(move |c| (r, c)))
            .filter(|&(r, c)| !((3..=6).contains(&r) && (3..=6).contains(&c)))
            .collect();
        assert_eq!(got, want);
        // A ring along grid lines: the squares it runs along are touched, so not interior.
        let exact = [vec![[2.0, 2.0], [6.0, 2.0], [6.0, 6.0], [2.0, 6.0]]];
        let got = cells(|e| interior(&exact, 10, 10, &mut |r, a, b| e(r, a, b)));
        assert_eq!(got, [(3, 3), (3, 4), (4, 3), (4, 4)]);
    }

    #[test]
    fn far_away_and_nan_input_emits_nothing() {
        assert!(cells(
            |e| segment([-1e300, 5.0], [-1e299, 6.0], 10, 10, &mut |r, a, b| e(
                r, a, b
            ))
        )
        .is_empty());
        assert!(cells(
            |e| segment([f64::NAN, 5.0], [1.0, 6.0], 10, 10, &mut |r, a, b| e(
                r, a, b
            ))
        )
        .is_empty());
    }
}
