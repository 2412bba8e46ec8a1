//! Exact planar primitives on the integer coordinates stored in the cell.
//!
//! Rings are classified before the coordinates are scaled to degrees: with the stored `i32`
//! values, signed areas and point-in-ring tests are computed exactly in `i128`, so orientation
//! and nesting never depend on floating-point rounding (a hole that touches its exterior at a
//! node is still found inside it).

/// A position as stored in SG2D, reordered to `x` = XCOO (longitude), `y` = YCOO (latitude).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct Pt {
    /// XCOO: longitude × COMF.
    pub x: i32,
    /// YCOO: latitude × COMF.
    pub y: i32,
}

impl Pt {
    /// The point of an SG2D pair, which S-57 stores as `[YCOO, XCOO]`.
    pub fn from_sg2d(c: [i32; 2]) -> Self {
        Self { x: c[1], y: c[0] }
    }
}

/// An axis-aligned box of integer coordinates, inclusive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct IBox {
    pub min_x: i32,
    pub min_y: i32,
    pub max_x: i32,
    pub max_y: i32,
}

impl IBox {
    /// The box of `pts`, or `None` when empty.
    pub fn of(pts: &[Pt]) -> Option<Self> {
        let first = pts.first()?;
        let mut b = Self {
            min_x: first.x,
            min_y: first.y,
            max_x: first.x,
            max_y: first.y,
        };
        for p in pts {
            b.min_x = b.min_x.min(p.x);
            b.min_y = b.min_y.min(p.y);
            b.max_x = b.max_x.max(p.x);
            b.max_y = b.max_y.max(p.y);
        }
        Some(b)
    }

    /// True when `other` lies inside this box (boundaries included).
    pub fn contains(&self, other: &Self) -> bool {
        self.min_x <= other.min_x
            && self.min_y <= other.min_y
            && self.max_x >= other.max_x
            && self.max_y >= other.max_y
    }
}

/// Twice the signed area of a ring (shoelace formula), positive when counter-clockwise.
/// The ring may be closed (first == last) or not; the closing segment is implied.
pub(crate) fn signed_area2(ring: &[Pt]) -> i128 {
    let (Some(first), Some(last)) = (ring.first(), ring.last()) else {
        return 0;
    };
    let term =
        |a: &Pt, b: &Pt| i128::from(a.x) * i128::from(b.y) - i128::from(b.x) * i128::from(a.y);
    let mut sum: i128 = ring.windows(2).map(|w| term(&w[0], &w[1])).sum();
    sum += term(last, first);
    sum
}

/// Where a point lies relative to a ring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Location {
    /// Strictly inside.
    Inside,
    /// Strictly outside.
    Outside,
    /// On one of the ring's segments.
    Boundary,
}

/// Locates `p` relative to the closed ring `ring` (crossing number, exact integer arithmetic).
pub(crate) fn locate(p: Pt, ring: &[Pt]) -> Location {
    locate_scaled(i64::from(p.x), i64::from(p.y), ring, 1)
}

/// Locates the point `(px, py)` relative to `ring` with every ring coordinate multiplied by
/// `k`: with `k = 2` a segment midpoint (sum of its ends) is located exactly.
fn locate_scaled(px: i64, py: i64, ring: &[Pt], k: i64) -> Location {
    let mut inside = false;
    let next = ring.get(1..).unwrap_or_default();
    for (a, b) in ring.iter().zip(next) {
        // Both outcomes below need `py` within the segment's y range: test that first, in
        // i64 (k ≤ 2 keeps every value far from overflow), and skip the exact i128 cross
        // product for every other segment.
        let (ay, by) = (k * i64::from(a.y), k * i64::from(b.y));
        if (ay < py && by < py) || (ay > py && by > py) {
            continue;
        }
        let (ax, bx) = (k * i64::from(a.x), k * i64::from(b.x));
        let (ax, ay, bx, by) = (
            i128::from(ax),
            i128::from(ay),
            i128::from(bx),
            i128::from(by),
        );
        let (px, py) = (i128::from(px), i128::from(py));
        // > 0 when p is left of a→b.
        let cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
        if cross == 0 && ax.min(bx) <= px && px <= ax.max(bx) {
            // py is within [min(ay, by), max(ay, by)] here.
            return Location::Boundary;
        }
        if (ay > py) != (by > py) && (cross > 0) == (by > ay) {
            inside = !inside;
        }
    }
    if inside {
        Location::Inside
    } else {
        Location::Outside
    }
}

/// True when ring `inner` lies inside ring `outer`: decided by the first vertex of `inner`
/// that is not on `outer`'s boundary, else by the first such midpoint of its segments (which
/// separates e.g. a ring from its mirror across a shared chord). Rings that share their whole
/// boundary are not nested.
pub(crate) fn ring_inside(inner: &[Pt], outer: &[Pt]) -> bool {
    for &p in inner {
        match locate(p, outer) {
            Location::Inside => return true,
            Location::Outside => return false,
            Location::Boundary => {}
        }
    }
    for w in inner.windows(2) {
        let mx = i64::from(w[0].x) + i64::from(w[1].x);
        let my = i64::from(w[0].y) + i64::from(w[1].y);
        match locate_scaled(mx, my, outer, 2) {
            Location::Inside => return true,
            Location::Outside => return false,
            Location::Boundary => {}
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(c: &[(i32, i32)]) -> Vec<Pt> {
        c.iter().map(|&(x, y)| Pt { x, y }).collect()
    }

    #[test]
    fn signed_area_sign_follows_orientation() {
        let ccw = pts(&[(0, 0), (10, 0), (10, 10), (0, 10), (0, 0)]);
        assert_eq!(signed_area2(&ccw), 200);
        let cw: Vec<Pt> = ccw.iter().rev().copied().collect();
        assert_eq!(signed_area2(&cw), -200);
        assert_eq!(signed_area2(&[]), 0);
    }

    #[test]
    fn signed_area_does_not_overflow_at_extreme_coordinates() {
        let m = i32::MAX;
        let ring = pts(&[(-m, -m), (m, -m), (m, m), (-m, m), (-m, -m)]);
        let side = 2 * i128::from(m);
        assert_eq!(signed_area2(&ring), 2 * side * side);
    }

    #[test]
    fn locate_inside_outside_boundary() {
        let sq = pts(&[(0, 0), (10, 0), (10, 10), (0, 10), (0, 0)]);
        assert_eq!(locate(Pt { x: 5, y: 5 }, &sq), Location::Inside);
        assert_eq!(locate(Pt { x: 15, y: 5 }, &sq), Location::Outside);
        assert_eq!(locate(Pt { x: 10, y: 5 }, &sq), Location::Boundary);
        assert_eq!(locate(Pt { x: 0, y: 0 }, &sq), Location::Boundary);
        // A ray through a vertex is counted once.
        let diamond = pts(&[(5, 0), (10, 5), (5, 10), (0, 5), (5, 0)]);
        assert_eq!(locate(Pt { x: 2, y: 5 }, &diamond), Location::Inside);
        assert_eq!(locate(Pt { x: -2, y: 5 }, &diamond), Location::Outside);
    }

    #[test]
    fn ring_inside_with_shared_nodes() {
        let outer = pts(&[(0, 0), (10, 0), (10, 10), (0, 10), (0, 0)]);
        // A hole touching the exterior at (0,0).
        let hole = pts(&[(0, 0), (5, 2), (2, 5), (0, 0)]);
        assert!(ring_inside(&hole, &outer));
        assert!(!ring_inside(&outer, &hole));
        // The lower-left half shares all its vertices with the square.
        let half = pts(&[(0, 0), (10, 0), (0, 10), (0, 0)]);
        assert!(ring_inside(&half, &outer));
        assert!(!ring_inside(&outer, &outer));
    }
}
