//! What the rules a mariner sails by add to the cost of a move, beside the paper's safety
//! weights: a factor per cell (an area the policy makes costlier or cheaper, the comfort
//! distance to the nearest danger) and the direction of traffic in the cells of a traffic
//! separation scheme's lanes.
//!
//! A move from a cell into a free cell `j` costs
//!
//! ```text
//! length × w(j) × factor(j) × lane(j, bearing)
//! ```
//!
//! where `w(j)` is the paper's safety weight (eq. 1; 1 when a search runs without weights, or
//! the caller's own weight, [`NavGrid::with_weights`](crate::NavGrid::with_weights)),
//! `factor(j)` is the cell's [cost factor](RuleCosts::factor) (1 where no rule applies) and
//! `lane(j, bearing)` is [`lane_factor`] of the cell's traffic direction and the move's
//! bearing (1 outside lanes; a move more than 90° off the traffic direction, plus
//! [`LANE_CROSSING_SLACK_DEG`], is not allowed).
//! A factor may be below 1 (a preferred fairway); the planners then scale their distance
//! heuristics by [`RuleCosts::min_factor`] so that they stay admissible (and consistent:
//! every move costs at least `min_factor` × its length, since `w ≥ 1` and `lane ≥ 1`).
//!
//! A move between 8-neighbours `i` → `j` is allowed only when it goes with the traffic (within
//! 90°, plus the slack) in both cells it lies in: half of it runs in `i`, so leaving a lane backwards is as
//! much against the traffic as entering it backwards. The any-angle search prices a segment
//! by integrating `w · factor · lane` along it, cell by cell, and refuses one that runs
//! against the traffic in any cell it crosses (for a length above 0).
//!
//! # Directions and the grid's frame
//! Lane directions and move bearings are both degrees clockwise from the grid's up
//! (decreasing row), measured in metres on the grid (see `lanes.rs` of the build for how an
//! ORIENT, degrees true, is turned into that frame: in a metric grid up is grid north, off
//! true north by the meridian convergence, which the build corrects for). A caller building
//! its own [`RuleCosts::with_lanes`] on a metric grid gives directions in that frame too;
//! within a few kilometres of the projection's centre they equal degrees true.
//!
//! # Memory
//! Nothing when no rule applies; 4 bytes per cell for the factors and 2 for the lane
//! directions when some do.

use crate::error::{GridArray, GridError, InputKind, ShapeKind};

/// No traffic direction in a cell ([`RuleCosts`]'s packed lane value).
const NO_LANE: u16 = u16::MAX;
/// Lane directions are packed in hundredths of a degree.
const LANE_UNIT: f32 = 100.0;

/// The largest deviation from a lane's direction that costs nothing extra, degrees: half the
/// angle between two of the grid's 8 move directions, so that a lane not aligned with the grid
/// costs no more to follow than open water.
pub const LANE_FREE_DEVIATION_DEG: f64 = 22.5;

/// How much more a move across a lane (90° off its direction) costs than one along it: the
/// factor of [`lane_factor`] at 90° is `1 + LANE_CROSSING_COST`. Below
/// `(1 − sin 22.5°) / sin 22.5°` ≈ 1.61, so that a lane is cheapest crossed at right angles.
pub const LANE_CROSSING_COST: f64 = 1.0;

/// How far past the right angle a move still counts as crossing a lane, degrees: a lane
/// charted at 090.01° (or one whose ORIENT the grid's frame turns by a hundredth of a degree)
/// must not forbid the move due north that crosses it at right angles. Beyond 90° plus this,
/// a move runs against the traffic.
pub const LANE_CROSSING_SLACK_DEG: f64 = 1.0;

/// The factor on a move of `bearing_deg` (degrees true) inside a lane whose traffic goes
/// `lane_deg`: 1 up to [`LANE_FREE_DEVIATION_DEG`] off, then growing with the sine of the
/// deviation to `1 + LANE_CROSSING_COST` at 90° (and up to [`LANE_CROSSING_SLACK_DEG`] past
/// it); `None` (not allowed) beyond that, against the traffic (COLREG Rule 10 b).
///
/// Why this shape: crossing a lane of width `W` at a deviation `δ` sails `W / sin δ` inside
/// it, so its cost is `W · f(δ) / sin δ`; with `f` growing like `sin δ` that cost is least at
/// `δ = 90°`, a crossing at right angles (Rule 10 c), as long as `LANE_CROSSING_COST` stays
/// below the bound given there.
///
/// ```
/// use encroute_grid::costs::{lane_factor, LANE_CROSSING_COST};
/// assert_eq!(lane_factor(42.0, 60.0), Some(1.0));
/// assert_eq!(lane_factor(0.0, 90.0), Some(1.0 + LANE_CROSSING_COST));
/// assert_eq!(lane_factor(0.0, 135.0), None);
/// assert!(lane_factor(350.0, 40.0).unwrap() > lane_factor(350.0, 10.0).unwrap());
/// ```
pub fn lane_factor(lane_deg: f64, bearing_deg: f64) -> Option<f64> {
    let d = (bearing_deg - lane_deg).rem_euclid(360.0);
    let deviation = d.min(360.0 - d);
    if deviation > 90.0 + LANE_CROSSING_SLACK_DEG {
        return None;
    }
    let free = LANE_FREE_DEVIATION_DEG.to_radians().sin();
    let s = deviation.min(90.0).to_radians().sin();
    Some(1.0 + LANE_CROSSING_COST * ((s - free) / (1.0 - free)).max(0.0))
}

/// The rules' part of a grid's move costs (see the [module](self)).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RuleCosts {
    /// One factor per cell, row-major, when some cell's differs from 1.
    factors: Option<Vec<f32>>,
    /// The smallest factor of a cell (1 without factors).
    min_factor: Option<f32>,
    /// One traffic direction per cell in hundredths of a degree, [`NO_LANE`] outside lanes,
    /// when some cell is in a lane.
    lanes: Option<Vec<u16>>,
}

impl RuleCosts {
    /// No rule anywhere: every factor 1, no lane.
    pub fn none() -> Self {
        Self::default()
    }

    /// Whether no rule changes any move's cost.
    pub fn is_none(&self) -> bool {
        self.factors.is_none() && self.lanes.is_none()
    }

    /// These costs with a factor per cell (row-major, `len` cells). All ones keep no copy.
    ///
    /// # Errors
    /// [`GridError::Shape`] when there are not `width × height` factors,
    /// [`GridError::InvalidInput`] when a factor is not a finite number above 0 (the error
    /// names its row and column).
    pub fn with_factors(
        mut self,
        factors: Vec<f32>,
        width: u32,
        height: u32,
    ) -> Result<Self, GridError> {
        check_len(factors.len(), width, height, GridArray::CostFactors)?;
        if let Some(i) = factors.iter().position(|f| !(f.is_finite() && *f > 0.0)) {
            let w = width.max(1) as usize;
            return Err(GridError::InvalidInput {
                kind: InputKind::CostFactor {
                    row: (i / w) as u32,
                    col: (i % w) as u32,
                    factor: factors[i],
                },
            });
        }
        let min = factors.iter().copied().fold(f32::INFINITY, f32::min);
        if factors.iter().all(|&f| f == 1.0) {
            self.factors = None;
            self.min_factor = None;
        } else {
            self.factors = Some(factors);
            self.min_factor = Some(min.min(1.0));
        }
        Ok(self)
    }

    /// These costs with a traffic direction per cell (row-major, degrees clockwise from the
    /// grid's up — true north in a degree grid, see the [module](self) — NaN outside lanes).
    /// No lane anywhere keeps no copy.
    ///
    /// # Errors
    /// [`GridError::Shape`] when there are not `width × height` directions.
    pub fn with_lanes(mut self, lanes: &[f32], width: u32, height: u32) -> Result<Self, GridError> {
        check_len(lanes.len(), width, height, GridArray::LaneDirections)?;
        let packed: Vec<u16> = lanes
            .iter()
            .map(|&d| {
                if d.is_finite() {
                    ((d.rem_euclid(360.0) * LANE_UNIT).round() as u32 % 36_000) as u16
                } else {
                    NO_LANE
                }
            })
            .collect();
        self.lanes = packed.iter().any(|&l| l != NO_LANE).then_some(packed);
        Ok(self)
    }

    /// The cost factor of the cell at `index` (1 where no rule applies).
    #[inline]
    pub fn factor(&self, index: usize) -> f32 {
        match &self.factors {
            None => 1.0,
            Some(f) => f.get(index).copied().unwrap_or(1.0),
        }
    }

    /// The factors of all cells, when some differ from 1.
    pub fn factors(&self) -> Option<&[f32]> {
        self.factors.as_deref()
    }

    /// The smallest factor of any cell, at most 1: what the planners scale their distance
    /// heuristics by.
    #[inline]
    pub fn min_factor(&self) -> f32 {
        self.min_factor.unwrap_or(1.0)
    }

    /// The direction of traffic (degrees clockwise from the grid's up, 0..360) in the cell at
    /// `index`, when it lies in a lane.
    #[inline]
    pub fn lane(&self, index: usize) -> Option<f32> {
        let l = *self.lanes.as_ref()?.get(index)?;
        (l != NO_LANE).then(|| f32::from(l) / LANE_UNIT)
    }

    /// The traffic direction of every cell (degrees, NaN outside lanes) as
    /// [`with_lanes`](Self::with_lanes) takes it back, when some cell lies in a lane.
    pub fn lane_directions(&self) -> Option<Vec<f32>> {
        let lanes = self.lanes.as_ref()?;
        Some(
            (0..lanes.len())
                .map(|i| self.lane(i).unwrap_or(f32::NAN))
                .collect(),
        )
    }

    /// Whether any cell lies in a lane.
    pub fn has_lanes(&self) -> bool {
        self.lanes.is_some()
    }

    /// The number of cells the costs were made for, `None` when they hold nothing.
    pub fn cells(&self) -> Option<usize> {
        self.factors
            .as_ref()
            .map(Vec::len)
            .or(self.lanes.as_ref().map(Vec::len))
    }

    /// Bytes held beside the cells.
    pub fn memory_bytes(&self) -> usize {
        self.factors.as_ref().map_or(0, |f| f.len() * 4)
            + self.lanes.as_ref().map_or(0, |l| l.len() * 2)
    }
}

fn check_len(len: usize, width: u32, height: u32, array: GridArray) -> Result<(), GridError> {
    if len == width as usize * height as usize {
        return Ok(());
    }
    Err(GridError::Shape {
        kind: ShapeKind::Cells {
            array,
            len,
            width,
            height,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lane_is_cheapest_crossed_at_right_angles() {
        // Cost of crossing a lane of unit width at deviation δ: f(δ) / sin δ.
        let cost = |d: f64| lane_factor(0.0, d).unwrap() / d.to_radians().sin();
        let best = (1..=90).map(f64::from).fold((0.0, f64::INFINITY), |b, d| {
            if cost(d) < b.1 {
                (d, cost(d))
            } else {
                b
            }
        });
        assert_eq!(best.0, 90.0);
        assert_eq!(lane_factor(90.0, 0.0), Some(2.0));
        assert_eq!(lane_factor(90.0, 270.0), None);
        assert_eq!(lane_factor(10.0, 10.0 + 22.5), Some(1.0));
        assert!(lane_factor(10.0, 10.0 + 45.0).unwrap() > 1.0);
        assert_eq!(lane_factor(10.0, 280.0), lane_factor(10.0, -80.0));
    }

    #[test]
    fn factors_and_lanes_are_kept_only_when_they_change_something() {
        let none = RuleCosts::none().with_factors(vec![1.0; 6], 3, 2).unwrap();
        assert!(none.is_none());
        let some = RuleCosts::none()
            .with_factors(vec![1.0, 2.0, 0.8, 1.0, 1.0, 1.0], 3, 2)
            .unwrap();
        assert_eq!(
            (some.factor(1), some.factor(2), some.min_factor()),
            (2.0, 0.8, 0.8)
        );
        assert!(RuleCosts::none().with_factors(vec![1.0; 5], 3, 2).is_err());
        let bad = RuleCosts::none().with_factors(vec![1.0, 0.0, 1.0, 1.0, 1.0, 1.0], 3, 2);
        assert!(bad.unwrap_err().to_string().contains("row 0, column 1"));
        let lanes = RuleCosts::none()
            .with_lanes(&[f32::NAN, 42.0, -90.0, f32::NAN], 2, 2)
            .unwrap();
        assert_eq!(
            (lanes.lane(0), lanes.lane(1), lanes.lane(2)),
            (None, Some(42.0), Some(270.0))
        );
        assert!(!RuleCosts::none()
            .with_lanes(&[f32::NAN; 4], 2, 2)
            .unwrap()
            .has_lanes());
    }
}
