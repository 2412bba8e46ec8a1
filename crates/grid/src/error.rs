//! Errors of the grid crate. The variants that are the caller's fault carry a typed kind
//! ([`ShapeKind`], [`TooLargeKind`], [`InputKind`]): which array or value, and what it was
//! held against, so a binding can map them without reading the sentence.

use std::fmt;

use encroute_s57::ObjectClass;

use crate::danger_set::Classification;
use crate::zones::{ZoneKind, ZoneProblem};

use encroute_s57::BBox;

/// Everything that can go wrong while building a navigability grid.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// Arrays given by the caller do not match the grid's shape.
    #[error("{kind}")]
    Shape {
        /// What did not match.
        kind: ShapeKind,
    },
    /// A limit was exceeded (cells, scales, reasons).
    #[error("{kind} is more than this grid can hold")]
    TooLarge {
        /// What was too large.
        kind: TooLargeKind,
    },
    /// The grid would need more memory than the limit set in the grid spec.
    #[error(
        "a grid of {width} × {height} cells would need about {} MiB while it is built ({} MiB kept), more than the limit of {} MiB; choose a larger cell size or a smaller region",
        .estimated_bytes / (1 << 20), .kept_bytes / (1 << 20), .limit_bytes / (1 << 20)
    )]
    MemoryLimit {
        /// Columns the grid would have.
        width: u64,
        /// Rows the grid would have.
        height: u64,
        /// Estimated peak memory while building, bytes.
        estimated_bytes: u64,
        /// Memory the finished grid keeps, bytes.
        kept_bytes: u64,
        /// The limit, bytes.
        limit_bytes: u64,
    },
    /// The requested region does not overlap the charts' coverage.
    #[error(
        "the region S {:.5}, W {:.5}, N {:.5}, E {:.5} does not overlap the charts, which cover S {:.5}, W {:.5}, N {:.5}, E {:.5}",
        .region.south, .region.west, .region.north, .region.east,
        .charts.south, .charts.west, .charts.north, .charts.east
    )]
    NoOverlap {
        /// The region asked for, degrees.
        region: BBox,
        /// The extent of the charts' coverage, degrees.
        charts: BBox,
    },
    /// The charts have no data coverage (no M_COVR with CATCOV = 1), so nothing is navigable.
    #[error("the charts have no data coverage (no M_COVR feature with CATCOV = 1)")]
    NoCoverage,
    /// A metric grid over a region so wide that the projection's scale error exceeds 0.1 %.
    #[error(
        "the region reaches {half_width_km:.0} km from its central meridian; a metric grid keeps the scale error below 0.1 % only within {limit_km:.0} km: use a smaller region or a grid in degrees"
    )]
    RegionTooWide {
        /// Largest distance from the central meridian, km.
        half_width_km: f64,
        /// The largest allowed, km.
        limit_km: f64,
    },
    /// The caller gave a value that cannot make a grid (bad cell size, box, vessel length,
    /// weight, or a danger set of another chart or vessel).
    #[error("{kind}")]
    InvalidInput {
        /// What was wrong.
        kind: InputKind,
    },
}

/// An array of a grid's cells that a caller hands over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum GridArray {
    /// The blocked mask.
    Mask,
    /// The reason index of each cell ([`NavGrid::reason_indices`](crate::NavGrid::reason_indices)).
    ReasonIndices,
    /// One value per cell, 0 = free, k = blocked for reason k − 1 (a build's cells).
    ReasonCells,
    /// The caller's own weights.
    Weights,
    /// The rules' cost factors ([`RuleCosts::with_factors`](crate::costs::RuleCosts::with_factors)).
    CostFactors,
    /// The lanes' traffic directions ([`RuleCosts::with_lanes`](crate::costs::RuleCosts::with_lanes)).
    LaneDirections,
}

/// How arrays fail to match a grid's shape ([`GridError::Shape`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ShapeKind {
    /// `array` has `len` cells, not the grid's `width × height`.
    Cells {
        /// Which array.
        array: GridArray,
        /// Its number of cells.
        len: usize,
        /// Columns of the grid.
        width: u32,
        /// Rows of the grid.
        height: u32,
    },
    /// A cell names reason `index` (1-based) but only `reasons` reasons were given.
    ReasonIndex {
        /// The reason index named.
        index: u32,
        /// How many reasons were given.
        reasons: usize,
    },
    /// The blocked mask is not 2-D.
    MaskDimensions {
        /// Its number of dimensions.
        ndim: usize,
    },
    /// The weights are not of the blocked mask's shape.
    WeightsShape {
        /// Their shape.
        shape: Vec<usize>,
        /// The mask's shape, `[rows, columns]`.
        mask: [usize; 2],
    },
}

impl fmt::Display for ShapeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapeKind::Cells {
                array,
                len,
                width,
                height,
            } => {
                let n = u64::from(*width) * u64::from(*height);
                match array {
                    GridArray::Mask => write!(
                        f,
                        "the blocked mask has {len} cells but the grid is {width} × {height} = {n}"
                    ),
                    GridArray::ReasonIndices => {
                        write!(f, "the reason array has {len} cells but the grid has {n}")
                    }
                    GridArray::ReasonCells => {
                        write!(f, "{len} cells given for a grid of {width} × {height}")
                    }
                    GridArray::Weights => write!(
                        f,
                        "{len} weights were given for a grid of {width} × {height} = {n} cells"
                    ),
                    GridArray::CostFactors => write!(
                        f,
                        "{len} cost factors were given for a grid of {width} × {height} = {n} cells"
                    ),
                    GridArray::LaneDirections => write!(
                        f,
                        "{len} lane directions were given for a grid of {width} × {height} = {n} cells"
                    ),
                }
            }
            ShapeKind::ReasonIndex { index, reasons } => write!(
                f,
                "a cell names reason {index} but only {reasons} reasons were given"
            ),
            ShapeKind::MaskDimensions { ndim } => write!(
                f,
                "the blocked mask must be 2-D (rows × columns), not {ndim}-D"
            ),
            ShapeKind::WeightsShape { shape, mask } => write!(
                f,
                "the weights are {shape:?} but the mask is [{}, {}]",
                mask[0], mask[1]
            ),
        }
    }
}

/// What was more than a grid can hold ([`GridError::TooLarge`]).
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum TooLargeKind {
    /// A grid of `width × height` cells, more than memory can index.
    Grid {
        /// Columns.
        width: u32,
        /// Rows.
        height: u32,
    },
    /// A mask of `rows × cols` cells, more than 2³² − 1 along a side.
    Mask {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// `count` distinct block reasons, more than `max`
    /// ([`MAX_REASONS`](crate::navgrid::MAX_REASONS)).
    Reasons {
        /// Reasons given.
        count: usize,
        /// The most a grid holds.
        max: usize,
    },
    /// Chart cells of `count` distinct compilation scales, more than `max`.
    Scales {
        /// Distinct scales.
        count: usize,
        /// The most a build groups.
        max: usize,
    },
}

impl fmt::Display for TooLargeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TooLargeKind::Grid { width, height } => {
                write!(f, "a grid of {width} × {height} cells")
            }
            TooLargeKind::Mask { rows, cols } => write!(f, "a mask of {rows} × {cols} cells"),
            TooLargeKind::Reasons { count, .. } => write!(f, "{count} distinct block reasons"),
            TooLargeKind::Scales { count, .. } => write!(f, "charts of {count} distinct scales"),
        }
    }
}

/// A length of a [`VesselProfile`](crate::VesselProfile).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VesselLength {
    /// The draft.
    Draft,
    /// The under-keel clearance.
    UnderKeelClearance,
    /// The hazard clearance.
    HazardClearance,
    /// The air draft.
    AirDraft,
    /// The comfort distance.
    Comfort,
    /// The turn radius.
    TurnRadius,
}

/// A number as a user reads it: `1e308`, not 309 digits.
fn compact(v: f64) -> String {
    if v.is_finite() && v.abs() >= 1e6 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl VesselLength {
    /// The largest value a vessel may give, metres: beyond any ship afloat or any distance a
    /// grid of a chart could use (a draft of 30 m, an under-keel clearance of 30 m, an air
    /// draft of 200 m, a hazard clearance, comfort distance or turn radius of 10 km).
    pub fn max(self) -> f64 {
        match self {
            VesselLength::Draft | VesselLength::UnderKeelClearance => 30.0,
            VesselLength::AirDraft => 200.0,
            VesselLength::HazardClearance | VesselLength::Comfort | VesselLength::TurnRadius => {
                10_000.0
            }
        }
    }
}

impl fmt::Display for VesselLength {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VesselLength::Draft => "draft",
            VesselLength::UnderKeelClearance => "under-keel clearance",
            VesselLength::HazardClearance => "hazard clearance",
            VesselLength::AirDraft => "air draft",
            VesselLength::Comfort => "comfort distance",
            VesselLength::TurnRadius => "turn radius",
        })
    }
}

/// What the caller gave that cannot make a grid ([`GridError::InvalidInput`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum InputKind {
    /// A vessel length that is negative or not finite, metres.
    VesselLength {
        /// Which length.
        length: VesselLength,
        /// Its value.
        value: f64,
    },
    /// A box that is not a region (south ≥ north, beyond ±90°, or west ≥ east), degrees.
    Region {
        /// South edge.
        south: f64,
        /// West edge.
        west: f64,
        /// North edge.
        north: f64,
        /// East edge.
        east: f64,
    },
    /// A cell size in degrees that is not a positive number.
    CellDegrees {
        /// The size given.
        size: f64,
    },
    /// A cell size in metres that is not a positive number.
    CellMetres {
        /// The size given.
        size: f64,
    },
    /// The weight of a free cell is not a finite number of at least 1.
    Weight {
        /// Row of the cell.
        row: u32,
        /// Column of the cell.
        col: u32,
        /// Its weight.
        weight: f32,
    },
    /// A cell's rule cost factor is not a finite number above 0.
    CostFactor {
        /// Row of the cell.
        row: u32,
        /// Column of the cell.
        col: u32,
        /// Its factor.
        factor: f32,
    },
    /// A free cell names a reason (only a blocked cell has one).
    ReasonOnFreeCell {
        /// Row of the cell.
        row: u32,
        /// Column of the cell.
        col: u32,
        /// The reason index it names (1-based).
        reason: u32,
    },
    /// Not one danger set per chart.
    SetCount {
        /// Charts given.
        charts: usize,
        /// Danger sets given.
        sets: usize,
    },
    /// A danger set classified for a vessel that classifies otherwise.
    SetVessel {
        /// Index of the chart.
        chart: usize,
        /// What the set was classified for.
        set: Box<Classification>,
        /// What this vessel classifies by.
        vessel: Box<Classification>,
    },
    /// A danger set classified from a chart with another number of features.
    SetFeatureCount {
        /// Index of the chart.
        chart: usize,
        /// Features of the chart the set was classified from.
        set: usize,
        /// Features of this chart.
        features: usize,
    },
    /// A keep-out or keep-in zone that cannot be used.
    Zone {
        /// Which list it is in.
        kind: ZoneKind,
        /// Its name.
        name: String,
        /// What is wrong with it.
        problem: ZoneProblem,
    },
    /// A danger set naming a feature as a class the chart's feature is not.
    SetFeature {
        /// Index of the chart.
        chart: usize,
        /// Index of the feature.
        feature: usize,
        /// The class of the set's table row (`None` for a row past the table).
        class: Option<ObjectClass>,
    },
}

impl fmt::Display for InputKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputKind::VesselLength { length, value } => write!(
                f,
                "the {length} must be a number of metres from 0 to {}, not {}",
                length.max(),
                compact(*value)
            ),
            InputKind::Region {
                south,
                west,
                north,
                east,
            } => write!(
                f,
                "the box S {south}, W {west}, N {north}, E {east} is not a region: it needs south < north within ±90° and west < east"
            ),
            InputKind::CellDegrees { size } => write!(
                f,
                "the cell size must be a positive number of degrees, not {size}"
            ),
            InputKind::CellMetres { size } => write!(
                f,
                "the cell size must be a positive number of metres, not {size}"
            ),
            InputKind::Weight { row, col, weight } => write!(
                f,
                "the weight of the free cell at row {row}, column {col} is {weight}; every free cell needs a finite weight of at least 1"
            ),
            InputKind::CostFactor { row, col, factor } => write!(
                f,
                "the cost factor of the cell at row {row}, column {col} is {factor}; every cost factor must be a finite number above 0"
            ),
            InputKind::ReasonOnFreeCell { row, col, reason } => write!(
                f,
                "the free cell at row {row}, column {col} names reason {reason}; only a blocked cell has a reason"
            ),
            InputKind::Zone {
                kind,
                name,
                problem,
            } => write!(f, "{kind} '{name}' {problem}"),
            InputKind::SetCount { charts, sets } => write!(
                f,
                "{charts} charts but {sets} danger sets: one set per chart"
            ),
            InputKind::SetVessel { chart, set, vessel } => write!(
                f,
                "the danger set of chart {chart} was classified for another vessel (safety depth {} m, unknown depth dangerous {}, air draft {:?}, area policy {}; this vessel: safety depth {} m, {}, {:?}, {}): classify it again for this vessel",
                set.safety_depth,
                set.unknown_depth_dangerous,
                set.air_draft,
                set.areas,
                vessel.safety_depth,
                vessel.unknown_depth_dangerous,
                vessel.air_draft,
                vessel.areas
            ),
            InputKind::SetFeatureCount {
                chart,
                set,
                features,
            } => write!(
                f,
                "the danger set of chart {chart} was classified from a chart of {set} features, not this one of {features}"
            ),
            InputKind::SetFeature {
                chart,
                feature,
                class,
            } => write!(
                f,
                "the danger set of chart {chart} names feature {feature} as {class:?}, which that chart's feature is not: the set was classified from another chart"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sentences the errors carried as text before their kinds were typed.
    #[test]
    fn kinds_read_as_the_sentences_they_replace() {
        let shape = |kind| GridError::Shape { kind }.to_string();
        let cells = |array, len| ShapeKind::Cells {
            array,
            len,
            width: 4,
            height: 3,
        };
        assert_eq!(
            shape(cells(GridArray::Mask, 11)),
            "the blocked mask has 11 cells but the grid is 4 × 3 = 12"
        );
        assert_eq!(
            shape(cells(GridArray::ReasonIndices, 11)),
            "the reason array has 11 cells but the grid has 12"
        );
        assert_eq!(
            shape(cells(GridArray::ReasonCells, 11)),
            "11 cells given for a grid of 4 × 3"
        );
        assert_eq!(
            shape(cells(GridArray::Weights, 11)),
            "11 weights were given for a grid of 4 × 3 = 12 cells"
        );
        assert_eq!(
            shape(ShapeKind::ReasonIndex {
                index: 2,
                reasons: 0
            }),
            "a cell names reason 2 but only 0 reasons were given"
        );
        assert_eq!(
            shape(ShapeKind::MaskDimensions { ndim: 3 }),
            "the blocked mask must be 2-D (rows × columns), not 3-D"
        );
        assert_eq!(
            shape(ShapeKind::WeightsShape {
                shape: vec![3, 5],
                mask: [3, 4]
            }),
            "the weights are [3, 5] but the mask is [3, 4]"
        );

        let large = |kind| GridError::TooLarge { kind }.to_string();
        assert_eq!(
            large(TooLargeKind::Grid {
                width: 70_000,
                height: 70_000
            }),
            "a grid of 70000 × 70000 cells is more than this grid can hold"
        );
        assert_eq!(
            large(TooLargeKind::Mask {
                rows: 5_000_000_000,
                cols: 2
            }),
            "a mask of 5000000000 × 2 cells is more than this grid can hold"
        );
        assert_eq!(
            large(TooLargeKind::Reasons {
                count: 200_000_000,
                max: crate::navgrid::MAX_REASONS
            }),
            "200000000 distinct block reasons is more than this grid can hold"
        );
        assert_eq!(
            large(TooLargeKind::Scales {
                count: 65_535,
                max: 65_534
            }),
            "charts of 65535 distinct scales is more than this grid can hold"
        );

        let input = |kind| GridError::InvalidInput { kind }.to_string();
        assert_eq!(
            input(InputKind::VesselLength {
                length: VesselLength::UnderKeelClearance,
                value: -1.0
            }),
            "the under-keel clearance must be a number of metres from 0 to 30, not -1"
        );
        assert_eq!(
            input(InputKind::Region {
                south: 39.0,
                west: -76.0,
                north: 38.0,
                east: -75.0
            }),
            "the box S 39, W -76, N 38, E -75 is not a region: it needs south < north within ±90° and west < east"
        );
        assert_eq!(
            input(InputKind::CellDegrees { size: 0.0 }),
            "the cell size must be a positive number of degrees, not 0"
        );
        assert_eq!(
            input(InputKind::CellMetres { size: f64::NAN }),
            "the cell size must be a positive number of metres, not NaN"
        );
        assert_eq!(
            input(InputKind::Weight {
                row: 1,
                col: 2,
                weight: 0.5
            }),
            "the weight of the free cell at row 1, column 2 is 0.5; every free cell needs a finite weight of at least 1"
        );
        assert_eq!(
            input(InputKind::SetCount { charts: 2, sets: 1 }),
            "2 charts but 1 danger sets: one set per chart"
        );
        let class = |sd: f64| Classification {
            safety_depth: sd,
            unknown_depth_dangerous: true,
            air_draft: None,
            areas: crate::policy::AreaPolicy::new(),
            zoc_margin: false,
        };
        assert_eq!(
            input(InputKind::SetVessel {
                chart: 0,
                set: Box::new(class(2.0)),
                vessel: Box::new(class(5.0))
            }),
            "the danger set of chart 0 was classified for another vessel (safety depth 2 m, unknown depth dangerous true, air draft None, area policy the defaults; this vessel: safety depth 5 m, true, None, the defaults): classify it again for this vessel"
        );
        assert_eq!(
            input(InputKind::SetFeatureCount {
                chart: 1,
                set: 10,
                features: 9
            }),
            "the danger set of chart 1 was classified from a chart of 10 features, not this one of 9"
        );
        assert_eq!(
            input(InputKind::SetFeature {
                chart: 1,
                feature: 3,
                class: Some(ObjectClass::LNDARE)
            }),
            format!(
                "the danger set of chart 1 names feature 3 as {:?}, which that chart's feature is not: the set was classified from another chart",
                Some(ObjectClass::LNDARE)
            )
        );
    }
}
