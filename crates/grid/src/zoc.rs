//! Zones of confidence: how well the chart knows its depths, and the margin a vessel keeps for
//! it ([`VesselProfile::zoc_margin`](crate::VesselProfile)).
//!
//! Every area of an ENC carries, in its M_QUAL meta feature, a CATZOC: the zone of confidence
//! of its bathymetric data (S-57 Appendix A; S-67 explains their use). Each zone states how far
//! a charted depth may be from the true one. With the margin on, a charted depth `d` counts as
//! `d − u(zone, d)`, so the safety depth is in effect raised by the uncertainty `u` of the
//! zone where the depth lies:
//!
//! | CATZOC | zone | depth uncertainty `u` | level |
//! |---|---|---|---|
//! | 1 | A1 | 0.5 m + 1 % of depth | 1 |
//! | 2 | A2 | 1.0 m + 2 % | 2 |
//! | 3 | B | 1.0 m + 2 % | 2 |
//! | 4 | C | 2.0 m + 5 % | 3 |
//! | 5 | D | worse than C: taken as 2.5 m + 10 % | 4 |
//! | 6 | U (not assessed) | taken as D | 4 |
//!
//! A1, A2, B and C are the figures of the S-57 table. D ("worse than ZOC C") and U (not
//! assessed) have none; half as much again as C's fixed part and twice its share of depth is
//! the conservative margin taken here, and it is also taken where no M_QUAL says anything.
//! Since `u` grows with the level for every depth, a depth that is deep enough in a zone of one
//! level is deep enough in every better zone: each such depth has a *threshold*, the lowest
//! level at which it is too shallow ([`threshold`]), and it is a danger exactly in the grid
//! cells whose zone is at that level or worse.
//!
//! In the grid a cell's zone is the worst of the M_QUAL areas that touch its square, among
//! those of the chart cells that govern it (the rule by which dangers apply, see
//! [`build`](crate::build)), and U where none does.

use std::fmt;

/// A zone of confidence by its level of depth uncertainty (see the [module](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ZocLevel {
    /// A1.
    A1 = 1,
    /// A2 or B.
    A2OrB = 2,
    /// C.
    C = 3,
    /// D, U (not assessed), or no M_QUAL.
    DOrU = 4,
}

impl ZocLevel {
    /// The level of a CATZOC value (1–6); `None` for another value.
    pub fn of_catzoc(catzoc: u32) -> Option<Self> {
        Some(match catzoc {
            1 => Self::A1,
            2 | 3 => Self::A2OrB,
            4 => Self::C,
            5 | 6 => Self::DOrU,
            _ => return None,
        })
    }

    /// The level of a number 1–4 ([`ZocLevel as u8`](Self)).
    pub fn of_level(level: u8) -> Option<Self> {
        [Self::A1, Self::A2OrB, Self::C, Self::DOrU]
            .into_iter()
            .find(|l| *l as u8 == level)
    }

    /// The depth uncertainty at `depth` metres, metres.
    pub fn uncertainty(self, depth: f64) -> f64 {
        let (fixed, share) = match self {
            Self::A1 => (0.5, 0.01),
            Self::A2OrB => (1.0, 0.02),
            Self::C => (2.0, 0.05),
            Self::DOrU => (2.5, 0.10),
        };
        fixed + share * depth.abs()
    }
}

impl fmt::Display for ZocLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::A1 => "A1",
            Self::A2OrB => "A2/B",
            Self::C => "C",
            Self::DOrU => "D/U",
        })
    }
}

/// The lowest level at which a charted `depth`, less its uncertainty, is shallower than
/// `safety_depth`; `None` when it is deep enough even in a zone D or U. (A depth already
/// shallower than the safety depth is a danger whatever the zone, and has no threshold.)
///
/// ```
/// use encroute_grid::zoc::{threshold, ZocLevel};
/// // 4 m of water for a safety depth of 3 m: enough in A1 (4 − 0.54), not in A2/B (4 − 1.08).
/// assert_eq!(threshold(4.0, 3.0), Some(ZocLevel::A2OrB));
/// assert_eq!(threshold(10.0, 3.0), None);
/// assert_eq!(threshold(2.0, 3.0), None);
/// ```
pub fn threshold(depth: f64, safety_depth: f64) -> Option<ZocLevel> {
    if depth.is_nan() || depth < safety_depth {
        return None;
    }
    [ZocLevel::A1, ZocLevel::A2OrB, ZocLevel::C, ZocLevel::DOrU]
        .into_iter()
        .find(|l| depth - l.uncertainty(depth) < safety_depth)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncertainty_grows_with_the_level_at_every_depth() {
        for d in [0.0, 1.0, 5.0, 20.0, 100.0, 1000.0] {
            let u: Vec<f64> = [ZocLevel::A1, ZocLevel::A2OrB, ZocLevel::C, ZocLevel::DOrU]
                .iter()
                .map(|l| l.uncertainty(d))
                .collect();
            assert!(u.windows(2).all(|w| w[0] < w[1]), "{d}: {u:?}");
        }
        assert_eq!(ZocLevel::C.uncertainty(10.0), 2.5);
        assert_eq!(ZocLevel::of_catzoc(3), Some(ZocLevel::A2OrB));
        assert_eq!(ZocLevel::of_catzoc(7), None);
        // A 3 m vessel in 5 m of water: safe in A1, A2/B (5 − 1.1), not in C (5 − 2.25).
        assert_eq!(threshold(5.0, 3.0), Some(ZocLevel::C));
        assert_eq!(threshold(5.5, 3.0), Some(ZocLevel::DOrU));
    }
}
