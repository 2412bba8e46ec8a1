//! What to tell the user when no route can be planned: the planner's sentence and what to do
//! about it, in the words every front end uses (`plan`'s error line, `plan serve`'s JSON
//! errors).
//!
//! ```
//! use encroute::advice::{extent_text, plan_error_sentence};
//! use encroute::planner::{Endpoint, PlanError};
//! use encroute::s57::{BBox, LonLat};
//!
//! let extent = extent_text(&BBox::new(-76.622, 38.347, -75.998, 39.053));
//! assert_eq!(extent, "38.347 N to 39.053 N, 76.622 W to 75.998 W");
//! let e = PlanError::OutsideGrid { which: Endpoint::Goal, at: LonLat::new(-70.0, 40.0) };
//! let s = plan_error_sentence(&e, Some(&format!(" (they cover {extent})")));
//! assert!(s.contains("lies outside the charts (they cover 38.347 N"), "{s}");
//! ```

use encroute_planner::{PlanError, Position};
use encroute_s57::BBox;

/// A box in words: `38.347 N to 39.053 N, 76.622 W to 75.998 W`.
pub fn extent_text(b: &BBox) -> String {
    let [w, s, e, n] = b.to_array();
    let lon = |v: f64| format!("{:.3} {}", v.abs(), if v < 0.0 { 'W' } else { 'E' });
    let lat = |v: f64| format!("{:.3} {}", v.abs(), if v < 0.0 { 'S' } else { 'N' });
    format!("{} to {}, {} to {}", lat(s), lat(n), lon(w), lon(e))
}

/// The planner's sentence and what to do. `charts_extent` is `Some` (the extent in words,
/// as ` (they cover …)`, or empty) when the grid covers the charts given, so that "outside
/// the grid" means outside the charts; `None` when the grid covers a box the user chose.
pub fn plan_error_sentence(p: &PlanError, charts_extent: Option<&str>) -> String {
    match (p, charts_extent) {
        (PlanError::OutsideGrid { which, at }, Some(extent)) => format!(
            "{which} {} lies outside the charts{extent}; give a position on the charts or add the chart that covers it",
            Position(*at)
        ),
        (PlanError::OutsideGrid { .. }, None) => {
            format!("{p}; give a position inside --bbox or leave --bbox out")
        }
        (PlanError::Blocked { nearest: Some(_), .. }, _) => {
            format!("{p}; give a position in navigable water or allow moving it with --snap METRES")
        }
        (PlanError::Blocked { .. }, _) => format!("{p}; check the draft, clearances and charts"),
        (PlanError::NoPath { .. }, _) => format!(
            "{p}; choose a goal in the same waters, or check the draft, clearances and cell size"
        ),
        (PlanError::NoPathInZones { .. }, _) => {
            format!("{p}; check the zones, the draft, clearances and cell size")
        }
        // The explanation says what opens the way; when nothing does, the goal must move.
        (PlanError::Explained(why), _) if why.way.is_empty() => {
            format!("{p}; choose a goal in the same waters")
        }
        _ => p.to_string(),
    }
}
