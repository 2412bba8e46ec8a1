//! What every end-to-end test may share, whichever package runs it: the repository's NOAA
//! cells (paths relative to the repository root) and a flood fill that finds water a route
//! cannot reach. Included by `tests/common/mod.rs` (the library's tests) and by
//! `crates/cli/tests/common/mod.rs` (the command line's).

use encroute::grid::NavGrid;
use encroute::s57::LonLat;

/// Chesapeake Bay, Annapolis to the Patuxent (with updates .001–.003).
pub const MD: &str = "tests/data/noaa/US4MD81M/US4MD81M.000";
/// The two adjacent Alaska cells.
pub const SI: &str = "tests/data/noaa/US5AK5SI/US5AK5SI.000";
pub const SJ: &str = "tests/data/noaa/US5AK5SJ/US5AK5SJ.000";
/// A third Alaska cell.
pub const QG: &str = "tests/data/noaa/US5AK5QG/US5AK5QG.000";

/// The centre of a free cell that no navigable path joins to `from`'s cell: a flood fill over
/// the grid's moves (8 neighbours, no corner cutting), independent of the planner.
pub fn isolated_water(grid: &NavGrid, from: LonLat) -> LonLat {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let start = grid.index(grid.cell_of(from).unwrap()).unwrap();
    let mut seen = vec![false; grid.len()];
    let mut stack = vec![start];
    seen[start] = true;
    while let Some(i) = stack.pop() {
        let (r, c) = ((i / w) as i64, (i % w) as i64);
        for (dr, dc) in [
            (-1i64, -1i64),
            (-1, 0),
            (-1, 1),
            (0, -1),
            (0, 1),
            (1, -1),
            (1, 0),
            (1, 1),
        ] {
            let (rr, cc) = (r + dr, c + dc);
            if rr < 0 || cc < 0 || rr >= h as i64 || cc >= w as i64 {
                continue;
            }
            let j = rr as usize * w + cc as usize;
            let side_a = rr as usize * w + c as usize;
            let side_b = r as usize * w + cc as usize;
            if seen[j]
                || grid.is_blocked(j)
                || (dr != 0 && dc != 0 && (grid.is_blocked(side_a) || grid.is_blocked(side_b)))
            {
                continue;
            }
            seen[j] = true;
            stack.push(j);
        }
    }
    let k = (0..grid.len())
        .find(|&k| !grid.is_blocked(k) && !seen[k])
        .expect("the chart has water the channel does not reach");
    grid.center_of(grid.cell(k))
}
