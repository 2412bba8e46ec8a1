//! The one error of the check: what cannot be checked, and why.

/// A check that cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CheckError {
    /// A leg runs across the antimeridian (its waypoints' longitudes are more than 180° apart).
    #[error("leg {leg} crosses the antimeridian (its waypoints' longitudes are more than 180° apart), which the check does not measure: split the route there")]
    AntimeridianLeg {
        /// 1-based number of the leg.
        leg: usize,
    },
    /// A leg reaches beyond ±85° of latitude.
    #[error("leg {leg} reaches beyond 85° of latitude, where the check does not measure")]
    PolarLeg {
        /// 1-based number of the leg.
        leg: usize,
    },
    /// An option or the vessel is not usable (a negative or non-finite length).
    #[error("{message}")]
    InvalidInput {
        /// One sentence saying what was wrong.
        message: String,
    },
    /// The charts have too many distinct compilation scales to rank.
    #[error("the charts have {what}, more than the check can rank")]
    TooLarge {
        /// What there is too much of.
        what: String,
    },
}
