//! The navigability grid: which cells a vessel may enter, why the others are blocked, and the
//! paper's safety weight of each free cell.
//!
//! Cells are stored row-major, `index = row * width + col`, with row 0 along the **north**
//! edge and column 0 along the **west** edge (image order). Each cell is one packed `u32`:
//! bit 31 = blocked, bits 27–30 = number of blocked 8-neighbours (0–8), bits 0–26 = index of
//! the reason it is blocked (0 = none). The weights are derived from the neighbour count on
//! demand, never stored — unless the caller replaced them with its own per-cell weights
//! ([`NavGrid::with_weights`]), which are then kept beside the cells (4 more bytes per cell).

use encroute_s57::LonLat;
use rayon::prelude::*;

use crate::cause::BlockCause;
use crate::costs::RuleCosts;
use crate::error::{GridArray, GridError, InputKind, ShapeKind, TooLargeKind};
use crate::projection::{metres_per_degree, LocalProjection};

const BLOCKED_BIT: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
const COUNT_MASK: u32 = 0xF << COUNT_SHIFT;
const REASON_MASK: u32 = (1 << COUNT_SHIFT) - 1;

/// The largest number of distinct block reasons a grid can hold.
pub const MAX_REASONS: usize = REASON_MASK as usize;

/// A cell of the grid: row (0 = north) and column (0 = west).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Row, counted from the north edge.
    pub row: u32,
    /// Column, counted from the west edge.
    pub col: u32,
}

impl Cell {
    /// A cell from its row and column.
    pub const fn new(row: u32, col: u32) -> Self {
        Self { row, col }
    }
}

/// How grid cells map to the earth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Frame {
    /// Cells of `dlon` × `dlat` degrees (the paper's mode); (`west`, `north`) is the north-west
    /// corner of cell (0, 0).
    Degrees {
        /// Longitude of the west edge, degrees.
        west: f64,
        /// Latitude of the north edge, degrees.
        north: f64,
        /// Cell width in degrees of longitude.
        dlon: f64,
        /// Cell height in degrees of latitude.
        dlat: f64,
    },
    /// Square cells of `size` metres in a local transverse Mercator projection; (`x0`, `y0`)
    /// is the north-west corner of cell (0, 0) in projected metres.
    Metric {
        /// The projection.
        projection: LocalProjection,
        /// Easting of the west edge, metres.
        x0: f64,
        /// Northing of the north edge, metres.
        y0: f64,
        /// Cell side, metres.
        size: f64,
    },
}

impl Frame {
    /// Continuous grid coordinates (column, row) of a position; cell (r, c) spans
    /// `[c, c+1) × [r, r+1)`.
    pub fn to_grid(&self, p: LonLat) -> (f64, f64) {
        match *self {
            Frame::Degrees {
                west,
                north,
                dlon,
                dlat,
            } => ((p.lon - west) / dlon, (north - p.lat) / dlat),
            Frame::Metric {
                projection,
                x0,
                y0,
                size,
            } => {
                let (x, y) = projection.forward(p.lon, p.lat);
                ((x - x0) / size, (y0 - y) / size)
            }
        }
    }

    /// The position at continuous grid coordinates (column, row).
    pub fn to_lonlat(&self, col: f64, row: f64) -> LonLat {
        match *self {
            Frame::Degrees {
                west,
                north,
                dlon,
                dlat,
            } => LonLat::new(west + col * dlon, north - row * dlat),
            Frame::Metric {
                projection,
                x0,
                y0,
                size,
            } => {
                let (lon, lat) = projection.inverse(x0 + col * size, y0 - row * size);
                LonLat::new(lon, lat)
            }
        }
    }
}

/// The paper's safety weight for a free cell with `n` blocked neighbours (eq. 1):
/// `w = 1` for `n = 0`, `w = 1 + ½·2^(n−1)` for `n ≥ 1` (so 1.5, 2, 3, 5, 9, 17, 33, 65).
#[inline]
pub fn safety_weight(n: u8) -> f32 {
    if n == 0 {
        1.0
    } else {
        1.0 + 0.5 * (1u32 << (n.min(8) - 1)) as f32
    }
}

/// A navigability grid for one vessel.
#[derive(Debug, Clone, PartialEq)]
pub struct NavGrid {
    width: u32,
    height: u32,
    cells: Vec<u32>,
    reasons: Vec<BlockCause>,
    frame: Frame,
    cell_w_m: f64,
    cell_h_m: f64,
    /// The caller's own weights, row-major (infinity for blocked cells), when given.
    custom_weights: Option<Vec<f32>>,
    /// What the rules (area policy, comfort distance, traffic lanes) add to move costs.
    costs: RuleCosts,
    /// The vessel's turn radius, metres (0: none).
    turn_radius: f64,
}

impl NavGrid {
    /// Builds a grid from a blocked mask and, per cell, the index of its reason into `reasons`
    /// plus one (0 = no reason recorded). Neighbour counts are computed here (in parallel);
    /// cells outside the grid count as blocked.
    ///
    /// # Errors
    /// [`GridError::Shape`] when the arrays do not have `width × height` cells, or a reason
    /// index points past `reasons`; [`GridError::InvalidInput`] when a free cell names a
    /// reason (only blocked cells have one); [`GridError::TooLarge`] when there are more than
    /// [`MAX_REASONS`] reasons or the dimensions overflow.
    pub fn from_parts(
        frame: Frame,
        width: u32,
        height: u32,
        blocked: &[bool],
        reason_of: Option<&[u32]>,
        reasons: Vec<BlockCause>,
    ) -> Result<Self, GridError> {
        let n = (width as usize)
            .checked_mul(height as usize)
            .ok_or(GridError::TooLarge {
                kind: TooLargeKind::Grid { width, height },
            })?;
        let cells = |array, len| GridError::Shape {
            kind: ShapeKind::Cells {
                array,
                len,
                width,
                height,
            },
        };
        if blocked.len() != n {
            return Err(cells(GridArray::Mask, blocked.len()));
        }
        if let Some(r) = reason_of {
            if r.len() != n {
                return Err(cells(GridArray::ReasonIndices, r.len()));
            }
            if let Some(&index) = r.iter().find(|&&i| i as usize > reasons.len()) {
                return Err(GridError::Shape {
                    kind: ShapeKind::ReasonIndex {
                        index,
                        reasons: reasons.len(),
                    },
                });
            }
            if let Some(i) = (0..n).find(|&i| r[i] != 0 && !blocked[i]) {
                return Err(GridError::InvalidInput {
                    kind: InputKind::ReasonOnFreeCell {
                        row: (i / width as usize) as u32,
                        col: (i % width as usize) as u32,
                        reason: r[i],
                    },
                });
            }
        }
        if reasons.len() > MAX_REASONS {
            return Err(too_many_reasons(reasons.len()));
        }
        let mut cells: Vec<u32> = (0..n)
            .into_par_iter()
            .map(|i| {
                let mut v = reason_of.map_or(0, |r| r[i] & REASON_MASK);
                if blocked[i] {
                    v |= BLOCKED_BIT;
                }
                v
            })
            .collect();
        let (cell_w_m, cell_h_m) = cell_metres(&frame, width, height);
        count_neighbours(&mut cells, width as usize, height as usize);
        Ok(Self {
            width,
            height,
            cells,
            reasons,
            frame,
            cell_w_m,
            cell_h_m,
            custom_weights: None,
            costs: RuleCosts::none(),
            turn_radius: 0.0,
        })
    }

    /// A grid from one value per cell, row-major: 0 = free, k = blocked for reason `k − 1`.
    /// Reuses the vector's memory (the packing is done in place).
    pub(crate) fn from_reason_cells(
        frame: Frame,
        width: u32,
        height: u32,
        mut cells: Vec<u32>,
        reasons: Vec<BlockCause>,
    ) -> Result<Self, GridError> {
        if cells.len() != width as usize * height as usize {
            return Err(GridError::Shape {
                kind: ShapeKind::Cells {
                    array: GridArray::ReasonCells,
                    len: cells.len(),
                    width,
                    height,
                },
            });
        }
        if reasons.len() > MAX_REASONS {
            return Err(too_many_reasons(reasons.len()));
        }
        cells.par_iter_mut().for_each(|v| {
            if *v != 0 {
                *v = (*v & REASON_MASK) | BLOCKED_BIT;
            }
        });
        let (cell_w_m, cell_h_m) = cell_metres(&frame, width, height);
        count_neighbours(&mut cells, width as usize, height as usize);
        Ok(Self {
            width,
            height,
            cells,
            reasons,
            frame,
            cell_w_m,
            cell_h_m,
            custom_weights: None,
            costs: RuleCosts::none(),
            turn_radius: 0.0,
        })
    }

    /// A grid from a blocked mask only (no reasons), e.g. a robot's own occupancy map.
    ///
    /// # Errors
    /// As [`from_parts`](Self::from_parts).
    pub fn from_mask(
        frame: Frame,
        width: u32,
        height: u32,
        blocked: &[bool],
    ) -> Result<Self, GridError> {
        Self::from_parts(frame, width, height, blocked, None, Vec::new())
    }

    /// Number of columns.
    #[inline]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Number of rows.
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Number of cells.
    #[inline]
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True for a grid without cells.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The flat index of a cell (`row * width + col`), or `None` outside the grid.
    #[inline]
    pub fn index(&self, cell: Cell) -> Option<usize> {
        (cell.row < self.height && cell.col < self.width)
            .then(|| cell.row as usize * self.width as usize + cell.col as usize)
    }

    /// The cell at a flat index (the index must be below [`len`](Self::len)).
    #[inline]
    pub fn cell(&self, index: usize) -> Cell {
        let w = self.width as usize;
        Cell::new((index / w) as u32, (index % w) as u32)
    }

    /// True when the cell at `index` is non-navigable. Indices past the grid are blocked.
    #[inline]
    pub fn is_blocked(&self, index: usize) -> bool {
        self.cells.get(index).is_none_or(|&c| c & BLOCKED_BIT != 0)
    }

    /// True when the cell at `index` and all 8 of its neighbours are navigable (so it lies
    /// off the grid's edge and carries the paper's weight 1). One read of the cell's word.
    #[inline]
    pub fn is_open(&self, index: usize) -> bool {
        self.cells
            .get(index)
            .is_some_and(|&c| c & (BLOCKED_BIT | COUNT_MASK) == 0)
    }

    /// Number of blocked cells among the 8 neighbours of `index` (outside counts as blocked).
    #[inline]
    pub fn blocked_neighbours(&self, index: usize) -> u8 {
        self.cells
            .get(index)
            .map_or(8, |&c| ((c & COUNT_MASK) >> COUNT_SHIFT) as u8)
    }

    /// The weight of the cell at `index`: the paper's safety weight ([`safety_weight`] of its
    /// neighbour count), or the caller's own weight when the grid has
    /// [custom weights](Self::with_weights); infinity for a blocked cell.
    #[inline]
    pub fn weight(&self, index: usize) -> f32 {
        if self.is_blocked(index) {
            f32::INFINITY
        } else if let Some(w) = &self.custom_weights {
            w.get(index).copied().unwrap_or(f32::INFINITY)
        } else {
            safety_weight(self.blocked_neighbours(index))
        }
    }

    /// Replaces the paper's safety weights by the caller's own, one per cell, row-major
    /// (e.g. a cost map from another tool). Every move of the planners then costs its length
    /// times the weight of the cell it enters. Blocked cells stay blocked whatever their
    /// weight (it is stored as infinity). Weights equal to the paper's on every free cell are
    /// recognised as the paper's (the grid keeps no copy), so handing back
    /// [`weights`](Self::weights) changes nothing.
    ///
    /// # Errors
    /// [`GridError::Shape`] when there are not `width × height` weights;
    /// [`GridError::InvalidInput`] when a free cell's weight is not a finite number of at
    /// least 1 (a weight below 1 would make a move cheaper than its length, and the
    /// planners' distance heuristics would no longer be admissible). The error names the row
    /// and column of the first such cell.
    pub fn with_weights(mut self, mut weights: Vec<f32>) -> Result<Self, GridError> {
        if weights.len() != self.cells.len() {
            return Err(GridError::Shape {
                kind: ShapeKind::Cells {
                    array: GridArray::Weights,
                    len: weights.len(),
                    width: self.width,
                    height: self.height,
                },
            });
        }
        let bad = self
            .cells
            .par_iter()
            .zip(weights.par_iter())
            .position_first(|(&c, &w)| c & BLOCKED_BIT == 0 && !(w.is_finite() && w >= 1.0));
        if let Some(i) = bad {
            let cell = self.cell(i);
            return Err(GridError::InvalidInput {
                kind: InputKind::Weight {
                    row: cell.row,
                    col: cell.col,
                    weight: weights[i],
                },
            });
        }
        let papers = self
            .cells
            .par_iter()
            .zip(weights.par_iter())
            .all(|(&c, &w)| {
                c & BLOCKED_BIT != 0 || w == safety_weight(((c & COUNT_MASK) >> COUNT_SHIFT) as u8)
            });
        if papers {
            self.custom_weights = None;
            return Ok(self);
        }
        self.cells
            .par_iter()
            .zip(weights.par_iter_mut())
            .for_each(|(&c, w)| {
                if c & BLOCKED_BIT != 0 {
                    *w = f32::INFINITY;
                }
            });
        self.custom_weights = Some(weights);
        Ok(self)
    }

    /// The caller's own weights given with [`with_weights`](Self::with_weights) (row-major,
    /// infinity for blocked cells), or `None` when the grid uses the paper's weights.
    #[inline]
    pub fn custom_weights(&self) -> Option<&[f32]> {
        self.custom_weights.as_deref()
    }

    /// What the rules add to the cost of a move into each cell ([`RuleCosts`]: a factor per
    /// cell and the traffic direction of lane cells; none by default).
    #[inline]
    pub fn rule_costs(&self) -> &RuleCosts {
        &self.costs
    }

    /// The same grid with these rule costs (see [`crate::costs`] for how they combine with the
    /// safety weights).
    ///
    /// # Errors
    /// [`GridError::Shape`] when the costs were made for another number of cells.
    pub fn with_rule_costs(mut self, costs: RuleCosts) -> Result<Self, GridError> {
        let len = costs.cells().unwrap_or(self.cells.len());
        if len != self.cells.len() {
            return Err(GridError::Shape {
                kind: ShapeKind::Cells {
                    array: GridArray::CostFactors,
                    len,
                    width: self.width,
                    height: self.height,
                },
            });
        }
        self.costs = costs;
        Ok(self)
    }

    /// The turn radius of the vessel the grid was built for, metres (0, the default: none):
    /// the planner fits a wheel-over arc of this radius at every waypoint of a smoothed route
    /// and keeps it in free cells (`encroute_planner::turns`). It changes no cell.
    #[inline]
    pub fn turn_radius(&self) -> f64 {
        self.turn_radius
    }

    /// The same grid with a turn radius, metres ([`VesselProfile::turn_radius`]
    /// (crate::VesselProfile::turn_radius); a grid built for a vessel has the vessel's).
    ///
    /// # Errors
    /// [`GridError::InvalidInput`] for a radius that is negative or not finite.
    pub fn with_turn_radius(mut self, metres: f64) -> Result<Self, GridError> {
        if !(metres.is_finite() && metres >= 0.0) {
            return Err(GridError::InvalidInput {
                kind: InputKind::VesselLength {
                    length: crate::error::VesselLength::TurnRadius,
                    value: metres,
                },
            });
        }
        self.turn_radius = metres;
        Ok(self)
    }

    /// Why the cell at `index` is blocked, when known.
    pub fn reason(&self, index: usize) -> Option<&BlockCause> {
        let r = (*self.cells.get(index)? & REASON_MASK) as usize;
        r.checked_sub(1).and_then(|i| self.reasons.get(i))
    }

    /// All distinct block reasons.
    pub fn reasons(&self) -> &[BlockCause] {
        &self.reasons
    }

    /// The reason of every cell, row-major, as [`from_parts`](Self::from_parts) takes it back:
    /// the index of the cell's reason in [`reasons`](Self::reasons) plus one, 0 for none.
    /// `NavGrid::from_parts(frame, width, height, &mask, Some(&reason_indices), reasons)`
    /// with the [`blocked_mask`](Self::blocked_mask) rebuilds the same grid.
    pub fn reason_indices(&self) -> Vec<u32> {
        self.cells.par_iter().map(|&c| c & REASON_MASK).collect()
    }

    /// The frame that maps cells to the earth.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// Cell width (west–east) and height (south–north) in metres. Exact for metric grids; for
    /// degree grids, measured on the ellipsoid at the grid's central latitude.
    #[inline]
    pub fn cell_size_m(&self) -> (f64, f64) {
        (self.cell_w_m, self.cell_h_m)
    }

    /// The cell containing a position, or `None` outside the grid.
    pub fn cell_of(&self, p: LonLat) -> Option<Cell> {
        let (c, r) = self.frame.to_grid(p);
        if !(c.is_finite() && r.is_finite()) || c < 0.0 || r < 0.0 {
            return None;
        }
        let (c, r) = (c.floor(), r.floor());
        (c < f64::from(self.width) && r < f64::from(self.height))
            .then(|| Cell::new(r as u32, c as u32))
    }

    /// The position of a cell's centre.
    pub fn center_of(&self, cell: Cell) -> LonLat {
        self.frame
            .to_lonlat(f64::from(cell.col) + 0.5, f64::from(cell.row) + 0.5)
    }

    /// Number of blocked cells.
    pub fn blocked_count(&self) -> usize {
        self.cells
            .par_iter()
            .filter(|&&c| c & BLOCKED_BIT != 0)
            .count()
    }

    /// The blocked mask, row-major (1 = blocked).
    pub fn blocked_mask(&self) -> Vec<u8> {
        self.cells
            .par_iter()
            .map(|&c| u8::from(c & BLOCKED_BIT != 0))
            .collect()
    }

    /// The number of blocked 8-neighbours of every cell (0–8, outside counts as blocked),
    /// row-major.
    pub fn neighbour_counts(&self) -> Vec<u8> {
        self.cells
            .par_iter()
            .map(|&c| ((c & COUNT_MASK) >> COUNT_SHIFT) as u8)
            .collect()
    }

    /// The GDAL-style affine geo-transform `[x_west, dx, 0, y_north, 0, −dy]` of the grid:
    /// the point at column `c`, row `r` (continuous) is
    /// `(t[0] + c·t[1] + r·t[2], t[3] + c·t[4] + r·t[5])`. The coordinates are degrees of
    /// longitude/latitude for a degree grid, and projected metres in the frame's projection
    /// ([`crs_proj4`](Self::crs_proj4)) for a metric grid.
    pub fn geo_transform(&self) -> [f64; 6] {
        match self.frame {
            Frame::Degrees {
                west,
                north,
                dlon,
                dlat,
            } => [west, dlon, 0.0, north, 0.0, -dlat],
            Frame::Metric { x0, y0, size, .. } => [x0, size, 0.0, y0, 0.0, -size],
        }
    }

    /// The coordinate reference system of [`geo_transform`](Self::geo_transform) as a PROJ
    /// string: WGS-84 longitude/latitude, or the local transverse Mercator projection (scale 1
    /// on the central meridian, origin at the projection's centre).
    pub fn crs_proj4(&self) -> String {
        match self.frame {
            Frame::Degrees { .. } => "+proj=longlat +datum=WGS84 +no_defs".to_string(),
            Frame::Metric { projection, .. } => {
                let (lon0, lat0) = projection.origin();
                format!(
                    "+proj=tmerc +lat_0={lat0} +lon_0={lon0} +k=1 +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs"
                )
            }
        }
    }

    /// The weights of all cells, row-major (infinity for blocked cells): the paper's safety
    /// weights, or the caller's own when given.
    pub fn weights(&self) -> Vec<f32> {
        if let Some(w) = &self.custom_weights {
            return w.clone();
        }
        (0..self.cells.len())
            .into_par_iter()
            .map(|i| self.weight(i))
            .collect()
    }
}

fn too_many_reasons(count: usize) -> GridError {
    GridError::TooLarge {
        kind: TooLargeKind::Reasons {
            count,
            max: MAX_REASONS,
        },
    }
}

/// Cell width and height in metres of a grid of this frame and size (see
/// [`NavGrid::cell_size_m`]).
pub(crate) fn cell_metres(frame: &Frame, width: u32, height: u32) -> (f64, f64) {
    match *frame {
        Frame::Degrees {
            north, dlon, dlat, ..
        } => {
            let mid = north - dlat * f64::from(height) / 2.0;
            let (mx, my) = metres_per_degree(mid);
            let _ = width;
            (dlon * mx, dlat * my)
        }
        Frame::Metric { size, .. } => (size, size),
    }
}

/// Fills bits 27–30 of every cell with its number of blocked 8-neighbours.
fn count_neighbours(cells: &mut [u32], w: usize, h: usize) {
    if w == 0 || h == 0 {
        return;
    }
    let blocked: Vec<bool> = cells.par_iter().map(|&c| c & BLOCKED_BIT != 0).collect();
    let at = |r: isize, c: isize| -> bool {
        r < 0 || c < 0 || r >= h as isize || c >= w as isize || blocked[r as usize * w + c as usize]
    };
    cells.par_chunks_mut(w).enumerate().for_each(|(r, row)| {
        let r = r as isize;
        for (c, v) in row.iter_mut().enumerate() {
            let c = c as isize;
            let mut n = 0u32;
            for dr in -1..=1 {
                for dc in -1..=1 {
                    if (dr != 0 || dc != 0) && at(r + dr, c + dc) {
                        n += 1;
                    }
                }
            }
            *v = (*v & !COUNT_MASK) | (n << COUNT_SHIFT);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame::Degrees {
            west: -76.5,
            north: 39.0,
            dlon: 0.005,
            dlat: 0.005,
        }
    }

    #[test]
    fn weights_follow_the_paper_including_the_border() {
        // 4 × 3 grid, one blocked cell at (1, 1).
        let mut mask = vec![false; 12];
        mask[5] = true;
        let g = NavGrid::from_mask(frame(), 4, 3, &mask).unwrap();
        // Corner (0,0): outside neighbours = 5, plus (1,1) blocked = 6.
        assert_eq!(g.blocked_neighbours(0), 6);
        assert_eq!(g.weight(0), 1.0 + 0.5 * 32.0);
        // (1,2): no border, only (1,1) → n = 1 → 1.5.
        assert_eq!(g.blocked_neighbours(6), 1);
        assert_eq!(g.weight(6), 1.5);
        // (1,3): east border (3 outside) + (1,1)? no, (1,1) is two columns away → 3.
        assert_eq!(g.blocked_neighbours(7), 3);
        assert_eq!(g.weight(7), 3.0);
        assert!(g.weight(5).is_infinite());
        assert_eq!(safety_weight(0), 1.0);
        assert_eq!(safety_weight(8), 65.0);
    }

    #[test]
    fn cell_and_center_are_inverse() {
        let g = NavGrid::from_mask(frame(), 100, 80, &vec![false; 8000]).unwrap();
        for cell in [Cell::new(0, 0), Cell::new(79, 99), Cell::new(40, 17)] {
            assert_eq!(g.cell_of(g.center_of(cell)), Some(cell));
        }
        assert_eq!(g.cell_of(LonLat::new(-76.6, 38.9)), None);
        assert_eq!(g.cell_of(LonLat::new(f64::NAN, 38.9)), None);
        let (w, h) = g.cell_size_m();
        assert!(
            (h - 555.0).abs() < 2.0
                && (w - 0.005 * 111_320.0 * 38.8f64.to_radians().cos()).abs() < 3.0
        );
    }

    #[test]
    fn metric_frame_round_trips() {
        let p = LocalProjection::new(-76.3, 38.7);
        let f = Frame::Metric {
            projection: p,
            x0: -20_000.0,
            y0: 30_000.0,
            size: 50.0,
        };
        let g = NavGrid::from_mask(f, 800, 1200, &vec![false; 800 * 1200]).unwrap();
        let c = Cell::new(600, 400);
        let ll = g.center_of(c);
        assert!((ll.lon - -76.3).abs() < 0.01 && (ll.lat - 38.7).abs() < 0.01);
        assert_eq!(g.cell_of(ll), Some(c));
    }

    #[test]
    fn custom_weights_replace_the_papers_and_are_checked() {
        let mut mask = vec![false; 12];
        mask[5] = true;
        let g = NavGrid::from_mask(frame(), 4, 3, &mask).unwrap();
        assert!(g.custom_weights().is_none());
        let mut w: Vec<f32> = (0..12).map(|i| 1.0 + i as f32).collect();
        w[5] = 0.0; // blocked: any value, stored as infinity
        let g = g.with_weights(w).unwrap();
        assert_eq!(g.weight(0), 1.0);
        assert_eq!(g.weight(11), 12.0);
        assert!(g.weight(5).is_infinite());
        assert!(g.custom_weights().unwrap()[5].is_infinite());
        assert_eq!(g.weights()[7], 8.0);
        // The paper's own weights handed back are the paper's: no custom copy.
        let paper = NavGrid::from_mask(frame(), 4, 3, &mask).unwrap();
        let back = paper.clone().with_weights(paper.weights()).unwrap();
        assert!(back.custom_weights().is_none());
        assert_eq!(back, paper);
        // A free cell below 1 or not finite is refused with its row and column.
        let g = NavGrid::from_mask(frame(), 4, 3, &mask).unwrap();
        let mut w = vec![1.0f32; 12];
        w[6] = 0.5;
        let err = g.clone().with_weights(w).unwrap_err().to_string();
        assert!(
            err.contains("row 1, column 2") && err.contains("0.5"),
            "{err}"
        );
        let mut w = vec![1.0f32; 12];
        w[0] = f32::NAN;
        assert!(g.clone().with_weights(w).is_err());
        assert!(matches!(
            g.with_weights(vec![1.0; 11]),
            Err(GridError::Shape { .. })
        ));
    }

    /// A grid with a reason of every kind, as a build makes them.
    fn grid_with_every_cause() -> NavGrid {
        use crate::cause::DangerCause;
        use encroute_s57::{AttributeCode, ObjectClass};
        let danger = |class, rcid, why| BlockCause::Danger {
            class,
            rcid,
            cell_name: "US5MD1AA".into(),
            why,
        };
        let land = danger(ObjectClass::LNDARE, 7, DangerCause::Always { what: "land" });
        let reasons = vec![
            land.clone(),
            danger(
                ObjectClass::DEPARE,
                8,
                DangerCause::Shallow {
                    what: "depth area",
                    attribute: AttributeCode::DRVAL1,
                    depth: 1.8,
                    safety_depth: 3.0,
                },
            ),
            danger(
                ObjectClass::BRIDGE,
                9,
                DangerCause::UnknownClearance {
                    what: "bridge",
                    air_draft: 15.0,
                },
            ),
            BlockCause::OutsideCoverage,
            BlockCause::Clearance {
                metres: 25.0,
                of: Box::new(land),
            },
            BlockCause::Clearance {
                metres: 25.0,
                of: Box::new(BlockCause::OutsideCoverage),
            },
        ];
        let reason_of = [1, 2, 0, 3, 4, 0, 5, 6, 0, 0, 0, 1];
        let mask: Vec<bool> = reason_of.iter().map(|&r| r != 0).collect();
        NavGrid::from_parts(frame(), 4, 3, &mask, Some(&reason_of), reasons).unwrap()
    }

    #[test]
    fn a_grid_rebuilds_from_its_reason_indices() {
        let g = grid_with_every_cause();
        assert_eq!(g.reason_indices(), [1, 2, 0, 3, 4, 0, 5, 6, 0, 0, 0, 1]);
        assert_eq!(g.reason(4), Some(&BlockCause::OutsideCoverage));
        assert_eq!(g.reason(2), None);
        let mask: Vec<bool> = g.blocked_mask().iter().map(|&b| b != 0).collect();
        let back = NavGrid::from_parts(
            *g.frame(),
            g.width(),
            g.height(),
            &mask,
            Some(&g.reason_indices()),
            g.reasons().to_vec(),
        )
        .unwrap();
        assert_eq!(back, g);
        // A reason on a free cell is refused, naming the cell.
        let mut free = mask.clone();
        free[6] = false;
        let err = NavGrid::from_parts(
            *g.frame(),
            4,
            3,
            &free,
            Some(&g.reason_indices()),
            g.reasons().to_vec(),
        )
        .unwrap_err();
        assert!(matches!(err, GridError::InvalidInput { .. }), "{err}");
        assert!(err.to_string().contains("row 1, column 2"), "{err}");
    }

    #[test]
    fn shape_errors_are_reported() {
        assert!(matches!(
            NavGrid::from_mask(frame(), 4, 3, &[false; 11]),
            Err(GridError::Shape { .. })
        ));
        assert!(
            NavGrid::from_parts(frame(), 2, 1, &[true, false], Some(&[2, 0]), Vec::new()).is_err()
        );
    }
}
