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
    // Each product of two i32 lies in (-2^62, 2^62], so their difference fits in i64
    // (the extremes, i32::MIN² and i32::MIN * i32::MAX, differ by 2^63 - 2^31); only the
    // sum needs i128.
    let term = |a: &Pt, b: &Pt| {
        i128::from(i64::from(a.x) * i64::from(b.y) - i64::from(b.x) * i64::from(a.y))
    };
    let next = ring.get(1..).unwrap_or_default();
    let mut sum = term(last, first);
    for (a, b) in ring.iter().zip(next) {
        sum += term(a, b);
    }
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
#[cfg(test)]
pub(crate) fn locate(p: Pt, ring: &[Pt]) -> Location {
    locate_scaled(i64::from(p.x), i64::from(p.y), ring, 1, None)
}

/// The `y` range of each run of [`RingIndex::CHUNK`] consecutive segments of a closed ring:
/// a point test skips every run whose range does not hold the point's `y` (on the large
/// rings of a depth area, nearly all of them) and reads the segments of the others. Built
/// in one pass over the ring, so it pays off from the first test.
#[derive(Debug, Clone, Default)]
pub(crate) struct RingIndex {
    /// `(min y, max y)` of the positions of run `c`: segments `c * CHUNK ..` up to the
    /// next run's first segment, and the position that ends the run's last segment.
    runs: Vec<(i32, i32)>,
}

impl RingIndex {
    /// Segments per run.
    pub const CHUNK: usize = 16;

    /// Rings with fewer positions are searched whole: an index would not pay off.
    pub const MIN_POINTS: usize = 4 * Self::CHUNK;

    /// The index of `ring`, or `None` when the ring is too small to be worth it.
    #[cfg(test)]
    pub fn new(ring: &[Pt]) -> Option<Self> {
        let mut index = Self::default();
        index.build(ring).then_some(index)
    }

    /// Indexes `ring`, reusing this index's memory; false (and the index left empty) when
    /// the ring is too small to be worth it.
    pub fn build(&mut self, ring: &[Pt]) -> bool {
        self.runs.clear();
        if ring.len() < Self::MIN_POINTS {
            return false;
        }
        let segments = ring.len() - 1;
        self.runs.reserve(segments.div_ceil(Self::CHUNK));
        let mut start = 0;
        while start < segments {
            let end = (start + Self::CHUNK).min(segments);
            // Positions start..=end: every end point of the run's segments.
            let run = ring.get(start..=end).unwrap_or_default();
            let (lo, hi) = run.iter().fold((i32::MAX, i32::MIN), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
            self.runs.push((lo, hi));
            start = end;
        }
        true
    }
}

/// Locates the point `(px, py)` relative to `ring` with every ring coordinate multiplied by
/// `k` (1 or 2): with `k = 2` a segment midpoint (sum of its ends) is located exactly. With
/// an `index` of the ring the runs of segments wholly above or below the point are skipped,
/// with the same result: the test below skips each of their segments anyway.
fn locate_scaled(px: i64, py: i64, ring: &[Pt], k: i64, index: Option<&RingIndex>) -> Location {
    let next = ring.get(1..).unwrap_or_default();
    let segments = ring.iter().copied().zip(next.iter().copied());
    match index {
        Some(index) if !index.runs.is_empty() => {
            let runs = index
                .runs
                .iter()
                .enumerate()
                .filter(|(_, &(lo, hi))| k * i64::from(lo) <= py && py <= k * i64::from(hi));
            let chunk = RingIndex::CHUNK;
            // The positions of run `c`: its segments join consecutive ones.
            let run = |(c, _): (usize, _)| {
                let start = c * chunk;
                let pts = ring
                    .get(start..=(start + chunk).min(next.len()))
                    .unwrap_or_default();
                let ends = pts.get(1..).unwrap_or_default();
                pts.iter().copied().zip(ends.iter().copied())
            };
            locate_segments(px, py, runs.flat_map(run), k)
        }
        _ => locate_segments(px, py, segments, k),
    }
}

/// The crossing-number test of [`locate_scaled`] over the segments given, in any order.
#[inline]
fn locate_segments(px: i64, py: i64, segments: impl Iterator<Item = (Pt, Pt)>, k: i64) -> Location {
    let mut inside = false;
    for (a, b) in segments {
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
pub(crate) fn ring_inside(inner: &[Pt], outer: &[Pt], index: Option<&RingIndex>) -> bool {
    for &p in inner {
        match locate_scaled(i64::from(p.x), i64::from(p.y), outer, 1, index) {
            Location::Inside => return true,
            Location::Outside => return false,
            Location::Boundary => {}
        }
    }
    for w in inner.windows(2) {
        let mx = i64::from(w[0].x) + i64::from(w[1].x);
        let my = i64::from(w[0].y) + i64::from(w[1].y);
        match locate_scaled(mx, my, outer, 2, index) {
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
        // The extreme products of one term: i32::MIN² and i32::MIN * i32::MAX.
        let (lo, hi) = (i32::MIN, i32::MAX);
        let ring = pts(&[(lo, lo), (hi, lo), (lo, hi), (hi, hi), (lo, lo)]);
        let exact: i128 = ring
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                i128::from(a.x) * i128::from(b.y) - i128::from(b.x) * i128::from(a.y)
            })
            .sum();
        assert_eq!(signed_area2(&ring), exact);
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

    /// A closed ring of `n` positions on a jagged star (random radii), plus a long thin
    /// north-south spike so that some runs span most of the ring's height.
    fn jagged(n: usize, seed: u64) -> Vec<Pt> {
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as i64
        };
        let mut ring: Vec<Pt> = (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                let r = 500.0 + (next() % 500) as f64;
                Pt {
                    x: (r * a.cos()).round() as i32,
                    y: (r * a.sin()).round() as i32,
                }
            })
            .collect();
        ring.insert(n / 4, Pt { x: 3, y: 5000 });
        ring.push(ring[0]);
        ring
    }

    #[test]
    fn band_index_gives_the_linear_result() {
        for (n, seed) in [(70, 1), (300, 2), (2000, 3), (5000, 4)] {
            let ring = jagged(n, seed);
            let index = RingIndex::new(&ring).expect("large enough");
            let mut probes: Vec<(i64, i64, i64)> = Vec::new();
            // Every vertex, every segment midpoint (k = 2), and a grid around the ring.
            for w in ring.windows(2) {
                probes.push((i64::from(w[0].x), i64::from(w[0].y), 1));
                probes.push((
                    i64::from(w[0].x) + i64::from(w[1].x),
                    i64::from(w[0].y) + i64::from(w[1].y),
                    2,
                ));
            }
            for x in (-1100..=1100).step_by(37) {
                for y in (-1100..=5100).step_by(41) {
                    probes.push((x, y, 1));
                    probes.push((2 * x + 1, 2 * y + 1, 2));
                }
            }
            let mut seen = [0usize; 3];
            for (px, py, k) in probes {
                let linear = locate_scaled(px, py, &ring, k, None);
                let banded = locate_scaled(px, py, &ring, k, Some(&index));
                assert_eq!(linear, banded, "n {n}: ({px}, {py}) / {k}");
                seen[linear as usize] += 1;
            }
            assert!(seen.iter().all(|&c| c > 0), "{seen:?}");
        }
        assert!(RingIndex::new(&jagged(8, 5)).is_none());
        // The last run may be short; every segment is in exactly one run.
        let ring = jagged(100, 6);
        let index = RingIndex::new(&ring).unwrap();
        assert_eq!(
            index.runs.len(),
            (ring.len() - 1).div_ceil(RingIndex::CHUNK)
        );
    }

    #[test]
    fn ring_inside_with_shared_nodes() {
        let outer = pts(&[(0, 0), (10, 0), (10, 10), (0, 10), (0, 0)]);
        // A hole touching the exterior at (0,0).
        let hole = pts(&[(0, 0), (5, 2), (2, 5), (0, 0)]);
        assert!(ring_inside(&hole, &outer, None));
        assert!(!ring_inside(&outer, &hole, None));
        // The lower-left half shares all its vertices with the square.
        let half = pts(&[(0, 0), (10, 0), (0, 10), (0, 0)]);
        assert!(ring_inside(&half, &outer, None));
        assert!(!ring_inside(&outer, &outer, None));
    }
}
