//! Errors of the grid crate.

use encroute_s57::BBox;

/// Everything that can go wrong while building a navigability grid.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// Arrays given by the caller do not match the grid's shape.
    #[error("{message}")]
    Shape {
        /// What did not match.
        message: String,
    },
    /// A limit was exceeded (cells, memory, reasons).
    #[error("{what} is more than this grid can hold")]
    TooLarge {
        /// What was too large.
        what: String,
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
    /// The caller gave a value that cannot make a grid (bad cell size, box, vessel length).
    #[error("{message}")]
    InvalidInput {
        /// What was wrong, in one sentence.
        message: String,
    },
}
