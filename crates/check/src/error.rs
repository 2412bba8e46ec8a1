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
    /// The route itself is not usable (fewer than two waypoints, a position off the earth, a
    /// negative cross-track distance).
    #[error(transparent)]
    Route(#[from] crate::route::RouteError),
    /// The vessel is not usable (a negative or non-finite length).
    #[error("{0}")]
    Vessel(encroute_grid::InputKind),
    /// An option of the check is a negative, non-finite or too long length.
    #[error("the {option} must be a number of metres from 0 to {}, not {}", MAX_CHECK_LENGTH_M, compact(*.value))]
    InvalidLength {
        /// Which option, in words (`"corridor half-width"`).
        option: CheckLength,
        /// The value given, metres.
        value: f64,
    },
    /// The charts have too many distinct compilation scales to rank.
    #[error("the charts have cells of {scales} or more distinct compilation scales, more than the check can rank")]
    TooManyScales {
        /// The number of scales the ranking holds at most.
        scales: usize,
    },
}

/// A number as a user reads it: `1e308`, not 309 digits.
fn compact(v: f64) -> String {
    if v.is_finite() && v.abs() >= 1e6 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The longest corridor half-width or matching distance a check takes, metres (50 km, some
/// 27 NM: wider than any harbour cell, far beyond any corridor an ECDIS uses).
pub const MAX_CHECK_LENGTH_M: f64 = 50_000.0;

/// The lengths a check takes besides the vessel's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CheckLength {
    /// The default corridor on either side of a leg without cross-track distances of its own.
    Corridor,
    /// How near a danger of the larger-scale cell must be to match one of a smaller-scale cell.
    MatchDistance,
}

impl std::fmt::Display for CheckLength {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            CheckLength::Corridor => "corridor half-width",
            CheckLength::MatchDistance => "distance to a matching danger",
        })
    }
}

impl From<encroute_grid::InputKind> for CheckError {
    fn from(kind: encroute_grid::InputKind) -> Self {
        CheckError::Vessel(kind)
    }
}
