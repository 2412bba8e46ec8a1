//! Comfort distance: beyond the hard clearance, a cell costs more the nearer it is to a
//! blocked cell, like the inflation layer of a robot's costmap, so that a route keeps to the
//! middle of a wide channel when that costs little and still passes a narrow one.
//!
//! With a comfort distance `M` ([`VesselProfile::comfort`](crate::VesselProfile)), a free
//! cell whose closed square lies `d` metres from the nearest blocked cell's square gets the
//! factor
//!
//! ```text
//! 1 + COMFORT_COST × (1 − d / M)²    for d < M,   1 beyond,
//! ```
//!
//! ([`comfort_factor`]): `1 + COMFORT_COST` next to a blocked cell, falling smoothly (with a
//! zero slope at `M`) to 1. The factor multiplies the paper's safety weight and the area
//! policy's factor of the cell ([`costs`](crate::costs)); the paper's weights, which grade
//! only the 8 neighbours of a blocked cell, stay as they are. Distances are exact Euclidean
//! distances between closed squares (the transform of the hazard clearance).

/// The extra cost next to a blocked cell: the factor there is `1 + COMFORT_COST`.
pub const COMFORT_COST: f32 = 1.0;

/// The comfort factor of a cell `distance` metres from the nearest blocked cell, for a
/// comfort distance of `comfort` metres (see the [module](self)).
///
/// ```
/// use encroute_grid::comfort::{comfort_factor, COMFORT_COST};
/// assert_eq!(comfort_factor(0.0, 200.0), 1.0 + COMFORT_COST);
/// assert_eq!(comfort_factor(100.0, 200.0), 1.0 + COMFORT_COST / 4.0);
/// assert_eq!(comfort_factor(250.0, 200.0), 1.0);
/// assert_eq!(comfort_factor(10.0, 0.0), 1.0);
/// ```
pub fn comfort_factor(distance: f32, comfort: f32) -> f32 {
    if comfort.is_nan() || comfort <= 0.0 || distance.is_nan() || distance >= comfort {
        return 1.0;
    }
    let t = 1.0 - distance.max(0.0) / comfort;
    1.0 + COMFORT_COST * t * t
}
