//! The vessel's grid as a ROS 2 occupancy grid: the value of each cell, the order of the
//! cells, and where the grid lies in the ENU frame.
//!
//! **Values.** 0 for a free cell of safety weight 1 (open water), 100 for a blocked cell,
//! −1 for a cell blocked because it lies outside every chart's coverage (no data), and for a
//! free cell of weight `w > 1` (next to blocked cells: the paper's 1.5, 2, 3, 5, 9, 17, 33,
//! 65) `round(99 · ln w / ln 65)` held to 1–99: 10, 16, 26, 38, 52, 67, 83 and 99.
//!
//! **Order.** ROS puts cell (0, 0) at the origin with x along a row and rows going up (north),
//! so the first row of `data` is the grid's southern row; the grid's own row 0 is its
//! northern one ([`NavGrid`]), so rows are written in reverse.
//!
//! **Placement.** The grid is square cells of a local transverse Mercator projection, which is
//! not the ENU tangent plane: the two differ by a rotation (the meridian convergence between
//! the projection's centre and the ENU origin, 0 when they coincide) and, far from both, by
//! less than a metre at a few tens of kilometres. The grid keeps its own cells, one for one;
//! `info.origin` is the rigid placement (translation and a yaw about z) that best fits, in
//! least squares over a lattice of points of the grid, the exact ENU position of each point,
//! and [`Placement::max_error_m`] is the largest distance left between a lattice point's
//! placed and exact positions. A grid in degrees is refused: its cells are not square.

use std::io;

use encroute_grid::{BlockCause, Frame, NavGrid};
use encroute_s57::LonLat;

use super::enu::{yaw_quaternion, Enu};
use super::messages::Pose;

/// Points per side of the lattice the placement is fitted on.
const FIT_POINTS: u32 = 9;
/// Points per side of the lattice the placement's error is measured on.
const CHECK_POINTS: u32 = 17;

/// The occupancy of a cell of weight `weight` (infinity when blocked); `no_data`: blocked
/// because it lies outside the charts' coverage (see the [module docs](self)).
pub fn occupancy(weight: f32, no_data: bool) -> i8 {
    if no_data {
        -1
    } else if !weight.is_finite() {
        100
    } else if weight <= 1.0 {
        0
    } else {
        let scaled = 99.0 * f64::from(weight).ln() / 65f64.ln();
        scaled.round().clamp(1.0, 99.0) as i8
    }
}

/// Every cell's occupancy in ROS order: the southern row first, west to east in each row.
pub fn cells(grid: &NavGrid) -> Vec<i8> {
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let weights = grid.weights();
    let mut out = Vec::with_capacity(weights.len());
    for row in (0..h).rev() {
        for col in 0..w {
            let i = row * w + col;
            let no_data = grid.reason(i) == Some(&BlockCause::OutsideCoverage);
            out.push(occupancy(
                weights.get(i).copied().unwrap_or(f32::INFINITY),
                no_data,
            ));
        }
    }
    out
}

/// Where the grid lies in the ENU frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The pose of the south-west corner of the grid, x along its rows.
    pub origin: Pose,
    /// The rotation from east to the grid's rows, radians anticlockwise.
    pub yaw: f64,
    /// The largest distance between a point of the grid placed by `origin` and its exact
    /// ENU position, metres.
    pub max_error_m: f64,
    /// Cell side, metres.
    pub resolution: f64,
}

/// A point's grid coordinates and its exact ENU position, metres.
type Pair = ([f64; 2], [f64; 2]);

/// The exact ENU positions of a `k` × `k` lattice of the grid, with their grid coordinates
/// (metres east and north of the south-west corner along the grid's axes).
fn lattice(grid: &NavGrid, enu: &Enu, k: u32) -> Vec<Pair> {
    let (w, h) = (f64::from(grid.width()), f64::from(grid.height()));
    let (cw, _) = grid.cell_size_m();
    let mut out = Vec::with_capacity((k * k) as usize);
    for a in 0..k {
        for b in 0..k {
            let (col, up) = (
                w * f64::from(a) / f64::from(k - 1),
                h * f64::from(b) / f64::from(k - 1),
            );
            let p: LonLat = grid.frame().to_lonlat(col, h - up);
            out.push(([col * cw, up * cw], enu.to_plane(p)));
        }
    }
    out
}

/// The side of the grid's square cells in metres.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a grid in degrees, or one without cells.
pub fn metric_cell(grid: &NavGrid) -> io::Result<f64> {
    let Frame::Metric { size, .. } = *grid.frame() else {
        let (w, h) = grid.cell_size_m();
        return Err(super::super::invalid(format!(
            "a ROS 2 occupancy grid needs square cells in metres, and this grid's cells are in degrees (about {w:.0} m × {h:.0} m); build the grid with a cell size in metres"
        )));
    };
    if grid.is_empty() {
        return Err(super::super::invalid("the grid has no cells"));
    }
    Ok(size)
}

/// The grid's placement in `enu` (see the [module docs](self)).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a grid in degrees, or one without cells.
pub fn place(grid: &NavGrid, enu: &Enu) -> io::Result<Placement> {
    let size = metric_cell(grid)?;
    let fit = lattice(grid, enu, FIT_POINTS);
    let n = fit.len() as f64;
    let mean = |f: &dyn Fn(&Pair) -> f64| fit.iter().map(f).sum::<f64>() / n;
    let (gu, gv) = (mean(&|p| p.0[0]), mean(&|p| p.0[1]));
    let (ge, gn) = (mean(&|p| p.1[0]), mean(&|p| p.1[1]));
    let (mut c, mut s) = (0.0, 0.0);
    for ([u, v], [e, nn]) in &fit {
        let (u, v, e, nn) = (u - gu, v - gv, e - ge, nn - gn);
        c += u * e + v * nn;
        s += u * nn - v * e;
    }
    let yaw = s.atan2(c);
    let (sy, cy) = yaw.sin_cos();
    let place = |[u, v]: [f64; 2]| {
        [
            ge + cy * (u - gu) - sy * (v - gv),
            gn + sy * (u - gu) + cy * (v - gv),
        ]
    };
    let max_error_m = lattice(grid, enu, CHECK_POINTS)
        .iter()
        .map(|(g, exact)| {
            let p = place(*g);
            (p[0] - exact[0]).hypot(p[1] - exact[1])
        })
        .fold(0.0, f64::max);
    let [x, y] = place([0.0, 0.0]);
    Ok(Placement {
        origin: Pose {
            position: [x, y, 0.0],
            orientation: yaw_quaternion(yaw),
        },
        yaw,
        max_error_m,
        resolution: size,
    })
}

#[cfg(test)]
mod tests {
    use encroute_grid::LocalProjection;

    use super::*;

    #[test]
    fn weights_map_to_occupancy_by_the_documented_rule() {
        let paper = [1.0f32, 1.5, 2.0, 3.0, 5.0, 9.0, 17.0, 33.0, 65.0];
        let got: Vec<i8> = paper.iter().map(|&w| occupancy(w, false)).collect();
        assert_eq!(got, [0, 10, 16, 26, 38, 52, 67, 83, 99]);
        assert_eq!(occupancy(f32::INFINITY, false), 100);
        assert_eq!(occupancy(f32::INFINITY, true), -1);
        assert_eq!(occupancy(1.0001, false), 1);
        assert_eq!(occupancy(1e6, false), 99);
    }

    fn metric(lon0: f64, lat0: f64, w: u32, h: u32) -> NavGrid {
        let f = Frame::Metric {
            projection: LocalProjection::new(lon0, lat0),
            x0: -f64::from(w) * 25.0,
            y0: f64::from(h) * 25.0,
            size: 50.0,
        };
        let mut mask = vec![false; (w * h) as usize];
        mask[0] = true; // north-west corner
        NavGrid::from_mask(f, w, h, &mask).unwrap()
    }

    #[test]
    fn rows_go_south_to_north() {
        let g = metric(-76.4, 38.7, 3, 2);
        let c = cells(&g);
        // The blocked north-west cell is the first of the last (northern) ROS row.
        assert_eq!(c[3], 100);
        assert_eq!(c.len(), 6);
        assert!(c[..3].iter().all(|&v| v > 0 && v < 100));
    }

    #[test]
    fn a_grid_centred_on_the_origin_is_placed_without_turning() {
        let g = metric(-76.4, 38.7, 200, 300);
        let p = place(&g, &Enu::new(LonLat::new(-76.4, 38.7))).unwrap();
        assert!(p.yaw.abs() < 1e-6, "{}", p.yaw);
        assert!(
            (p.origin.position[0] + 5000.0).abs() < 0.5,
            "{:?}",
            p.origin
        );
        assert!(
            (p.origin.position[1] + 7500.0).abs() < 0.5,
            "{:?}",
            p.origin
        );
        assert!(p.max_error_m < 0.1, "{}", p.max_error_m);
    }

    #[test]
    fn an_origin_off_the_central_meridian_turns_the_grid_by_the_convergence() {
        let g = metric(-76.4, 38.7, 200, 300);
        let p = place(&g, &Enu::new(LonLat::new(-76.2, 38.7))).unwrap();
        // The meridian convergence between the two: about 0.2° · sin 38.7° = 0.125°.
        assert!(
            (p.yaw.to_degrees().abs() - 0.125).abs() < 0.01,
            "{}",
            p.yaw.to_degrees()
        );
        assert!(p.max_error_m < 0.5, "{}", p.max_error_m);
    }

    #[test]
    fn a_degree_grid_is_refused() {
        let f = Frame::Degrees {
            west: -76.4,
            north: 39.0,
            dlon: 0.005,
            dlat: 0.005,
        };
        let g = NavGrid::from_mask(f, 2, 2, &[false; 4]).unwrap();
        let e = place(&g, &Enu::new(LonLat::new(-76.4, 39.0))).unwrap_err();
        assert!(e.to_string().contains("square cells in metres"), "{e}");
    }
}
