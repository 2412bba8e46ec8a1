//! Exact supercover walk of a straight segment between two cell centres: every cell whose
//! closed square the segment touches, with the length of the segment inside it.
//!
//! The walk is a grid traversal (Amanatides & Woo) done in integer arithmetic: centres lie at
//! half-integer grid coordinates and cell edges at integers, so whether the segment next
//! crosses a column edge, a row edge, or both at once (through a cell corner) is decided
//! exactly by comparing `(2k + 1)·|Δrow|` with `(2m + 1)·|Δcol|`. When the segment passes
//! exactly through a corner it also touches the two cells beside that corner; they are
//! visited with length 0, so a line of sight can never slip between two diagonal blocked
//! cells.

/// Walks the segment from the centre of cell (`r0`, `c0`) to the centre of (`r1`, `c1`) on a
/// grid of `width` columns, calling `visit(index, length)` for every touched cell in order;
/// `length` is in the units of `seg_len` (the full segment length). Stops early and returns
/// `false` as soon as `visit` returns `false`.
///
/// Both cells must lie inside the grid; every visited cell then does too (the segment stays
/// inside the convex grid rectangle, and corner cells touched lie between two cells of the
/// segment).
pub(crate) fn walk(
    width: usize,
    (r0, c0): (usize, usize),
    (r1, c1): (usize, usize),
    seg_len: f64,
    mut visit: impl FnMut(usize, f64) -> bool,
) -> bool {
    let adx = c1.abs_diff(c0) as u64;
    let ady = r1.abs_diff(r0) as u64;
    let sx: isize = if c1 >= c0 { 1 } else { -1 };
    let sy: isize = if r1 >= r0 { 1 } else { -1 };
    let (mut r, mut c) = (r0 as isize, c0 as isize);
    let idx = |r: isize, c: isize| r as usize * width + c as usize;
    let (mut ix, mut iy) = (0u64, 0u64);
    let mut t_prev = 0.0f64;
    while ix < adx || iy < ady {
        // Parameter t of the next column edge is (2ix+1)/(2adx), of the next row edge
        // (2iy+1)/(2ady); compare them exactly by cross-multiplying.
        let ord = if ix >= adx {
            std::cmp::Ordering::Greater
        } else if iy >= ady {
            std::cmp::Ordering::Less
        } else {
            ((2 * ix + 1) * ady).cmp(&((2 * iy + 1) * adx))
        };
        let t = match ord {
            std::cmp::Ordering::Greater => (2 * iy + 1) as f64 / (2 * ady) as f64,
            _ => (2 * ix + 1) as f64 / (2 * adx) as f64,
        };
        if !visit(idx(r, c), (t - t_prev) * seg_len) {
            return false;
        }
        t_prev = t;
        match ord {
            std::cmp::Ordering::Less => {
                c += sx;
                ix += 1;
            }
            std::cmp::Ordering::Greater => {
                r += sy;
                iy += 1;
            }
            std::cmp::Ordering::Equal => {
                // Through a corner: the two side cells are touched at one point.
                if !visit(idx(r, c + sx), 0.0) || !visit(idx(r + sy, c), 0.0) {
                    return false;
                }
                c += sx;
                r += sy;
                ix += 1;
                iy += 1;
            }
        }
    }
    visit(idx(r, c), (1.0 - t_prev) * seg_len)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(a: (usize, usize), b: (usize, usize)) -> Vec<(usize, usize, f64)> {
        let mut v = Vec::new();
        walk(100, a, b, 1.0, |i, l| {
            v.push((i / 100, i % 100, l));
            true
        });
        v
    }

    #[test]
    fn straight_and_diagonal_segments() {
        let v = cells((5, 5), (5, 8));
        assert_eq!(
            v.iter().map(|x| (x.0, x.1)).collect::<Vec<_>>(),
            vec![(5, 5), (5, 6), (5, 7), (5, 8)]
        );
        let total: f64 = v.iter().map(|x| x.2).sum();
        assert!((total - 1.0).abs() < 1e-12);
        // A 45° diagonal passes through corners: it touches the side cells too.
        let v = cells((0, 0), (2, 2));
        let rc: Vec<_> = v.iter().map(|x| (x.0, x.1)).collect();
        assert_eq!(
            rc,
            vec![(0, 0), (0, 1), (1, 0), (1, 1), (1, 2), (2, 1), (2, 2)]
        );
        assert_eq!(v[1].2, 0.0);
        assert!((v[0].2 - 0.25).abs() < 1e-12 && (v[3].2 - 0.5).abs() < 1e-12);
    }

    #[test]
    fn knight_move_and_single_cell() {
        // (0,0) → (1,2) crosses column edge 1 at t = ¼, row edge 1 at t = ½ and column
        // edge 2 at t = ¾: four cells, no corner.
        let rc: Vec<_> = cells((0, 0), (1, 2)).iter().map(|x| (x.0, x.1)).collect();
        assert_eq!(rc, vec![(0, 0), (0, 1), (1, 1), (1, 2)]);
        let v = cells((3, 3), (3, 3));
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].2, 1.0);
    }

    #[test]
    fn reversal_visits_the_same_cells() {
        for (a, b) in [
            ((0, 0), (7, 3)),
            ((9, 1), (2, 8)),
            ((4, 4), (4, 0)),
            ((0, 9), (9, 0)),
        ] {
            let mut f: Vec<_> = cells(a, b).iter().map(|x| (x.0, x.1)).collect();
            let mut r: Vec<_> = cells(b, a).iter().map(|x| (x.0, x.1)).collect();
            f.sort_unstable();
            r.sort_unstable();
            assert_eq!(f, r, "{a:?} {b:?}");
        }
    }
}
