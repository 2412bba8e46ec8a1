//! The cell size a chart's compilation scale calls for.
//!
//! A chart compiled at 1:S shows nothing smaller than about half a millimetre on paper (a
//! sounding's figure, a rock's symbol, the width of a narrow channel drawn as two lines): S ×
//! 0.5 mm on the ground. That is the rule: a harbour cell at 1:12,000 is planned on 6 m cells,
//! an approach cell at 1:80,000 on 40 m, a coastal cell at 1:250,000 on 125 m; clamped to
//! [`MIN_CELL_M`]…[`MAX_CELL_M`]. A cell of unknown scale (CSCL 0) is taken as the coarsest.

/// Ground size of the smallest detail a chart draws, metres per unit of scale denominator.
pub const DETAIL_M_PER_SCALE: f64 = 0.0005;
/// The finest cell the rule gives, metres.
pub const MIN_CELL_M: f64 = 5.0;
/// The coarsest cell the rule gives, metres.
pub const MAX_CELL_M: f64 = 500.0;

/// The cell size in metres for a chart of compilation scale 1:`scale`.
///
/// ```
/// use encroute_portfolio::cell_size_for_scale;
/// assert_eq!(cell_size_for_scale(12_000), 6.0);
/// assert_eq!(cell_size_for_scale(80_000), 40.0);
/// assert_eq!(cell_size_for_scale(5_000), 5.0); // clamped
/// assert_eq!(cell_size_for_scale(0), 500.0); // unknown: the coarsest
/// ```
pub fn cell_size_for_scale(scale: u32) -> f64 {
    if scale == 0 {
        return MAX_CELL_M;
    }
    (f64::from(scale) * DETAIL_M_PER_SCALE).clamp(MIN_CELL_M, MAX_CELL_M)
}
