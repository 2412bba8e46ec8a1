//! Turns: where a route gives a waypoint a turn radius (RTZ `radius`), the vessel does not
//! sail the corner but the wheel-over arc of that radius tangent to both legs
//! ([`WheelOver`], the planner's own geometry), and the check measures the arc.
//!
//! At each waypoint but the first and last with a radius R > 0 (its own
//! [`Waypoint::radius_m`](crate::Waypoint::radius_m), else the vessel's
//! [`turn_radius`](encroute_grid::VesselProfile::turn_radius)):
//!
//! - the course change Δ is measured in a transverse Mercator projection centred on the
//!   waypoint, between the legs' directions there (from their points 50 m, or half the leg,
//!   away along their own curves);
//! - the arc is the circle of radius R in that projection tangent to both directions
//!   (conformal: within a few parts in 10⁷ of a circle on the ellipsoid within 10 km), leaving
//!   each leg R·tan(Δ/2) from the waypoint, measured along the leg;
//! - where a leg is too short for the tangent points of the arcs at both its ends, the leg is
//!   shared between them ([`fit_tangents`]) and the arc's radius shrinks to what fits: the
//!   route as written cannot be sailed on the radius it gives, a warning
//!   ([`TurnFinding::severity`]).
//!
//! Each leg is then checked as it is sailed: from the middle of the arc at its first waypoint,
//! along the leg between the tangent points, to the middle of the arc at its last
//! ([`LegCheck::turns_m`](crate::LegCheck::turns_m) gives the length of each half arc), with
//! the leg's corridor; the corner itself is not sailed and not checked.

use encroute_grid::wheel_over::{course_change, fit_tangents, tangent_length, WheelOver};
use encroute_grid::LocalProjection;
use encroute_s57::LonLat;

use crate::error::CheckError;
use crate::geometry::{geodesic_m, leg_point};
use crate::report::Severity;
use crate::route::Route;

/// How far from a waypoint its legs' directions are taken, metres (or half the leg).
const DIRECTION_M: f64 = 50.0;

/// The arc of one waypoint, as the legs on either side cut it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Turn {
    /// The projection centred on the waypoint, in which the arc is a circle.
    pub proj: LocalProjection,
    /// The arc.
    pub arc: WheelOver,
    /// The fraction of the arriving leg where the arc leaves it.
    pub f_in: f64,
    /// The fraction of the leaving leg where the arc joins it.
    pub f_out: f64,
}

/// A turn the check measured: a waypoint with a turn radius where the course changes.
#[derive(Debug, Clone, PartialEq)]
pub struct TurnFinding {
    /// The waypoint (0-based).
    pub waypoint: usize,
    /// Where it is.
    pub at: LonLat,
    /// The radius the route gives it (or the vessel's), metres.
    pub radius_m: f64,
    /// The radius checked, metres: the one given, or less when its legs are too short for the
    /// arc's tangent points.
    pub checked_m: f64,
    /// The course change, degrees.
    pub course_change_deg: f64,
    /// The distance from the waypoint to each tangent point, metres.
    pub tangent_m: f64,
}

impl TurnFinding {
    /// Whether the arc checked is smaller than the radius given.
    pub fn is_reduced(&self) -> bool {
        self.checked_m < self.radius_m * (1.0 - 1e-9)
    }

    /// [`Severity::Warning`] when the arc does not fit its legs ([`is_reduced`](Self::is_reduced)),
    /// else [`Severity::Information`].
    pub fn severity(&self) -> Severity {
        if self.is_reduced() {
            Severity::Warning
        } else {
            Severity::Information
        }
    }
}

/// A waypoint's corner in its own plane: the projection, the plane points before, at and
/// after the corner, and the course change.
type Corner = (LocalProjection, [[f64; 2]; 3], f64);

/// The turns of `route`, one per waypoint (`None` where there is no arc), and what was
/// measured of each; `default_m` stands for a waypoint's radius where it gives none.
///
/// # Errors
/// As [`LegPath::new`](crate::geometry::LegPath::new) for a leg next to a turn.
pub(crate) fn turns(
    route: &Route,
    default_m: f64,
) -> Result<(Vec<Option<Turn>>, Vec<TurnFinding>), CheckError> {
    let wps = route.waypoints();
    let n = wps.len();
    let legs: Vec<_> = route.legs().collect();
    let lengths: Vec<f64> = legs
        .iter()
        .map(|l| geodesic_m(l.from.position, l.to.position))
        .collect();
    let radius = |k: usize| -> f64 {
        if k == 0 || k + 1 >= n {
            0.0
        } else {
            wps[k].radius_m.unwrap_or(default_m).max(0.0)
        }
    };
    // Per waypoint: its projection, the plane points of its legs' directions, the change.
    let mut corners: Vec<Option<Corner>> = vec![None; n];
    let mut want = vec![0.0; n];
    for k in 1..n.saturating_sub(1) {
        let r = radius(k);
        if r <= 0.0 {
            continue;
        }
        let (arriving, leaving) = (&legs[k - 1], &legs[k]);
        let (l_in, l_out) = (lengths[k - 1], lengths[k]);
        if l_in <= 0.0 || l_out <= 0.0 {
            continue;
        }
        let p = wps[k].position;
        let proj = LocalProjection::new(p.lon, p.lat);
        let fwd = |q: LonLat| {
            let (x, y) = proj.forward(q.lon, q.lat);
            [x, y]
        };
        let a = fwd(leg_point(
            arriving,
            1.0 - DIRECTION_M.min(0.5 * l_in) / l_in,
        )?);
        let b = fwd(leg_point(leaving, DIRECTION_M.min(0.5 * l_out) / l_out)?);
        let c = fwd(p);
        let Some((delta, _)) = course_change(a, c, b) else {
            continue;
        };
        want[k] = tangent_length(r, delta);
        corners[k] = Some((proj, [a, c, b], delta));
    }
    let got = fit_tangents(&want, &lengths);
    let mut out = vec![None; n];
    let mut findings = Vec::new();
    for k in 1..n.saturating_sub(1) {
        let Some((proj, [a, c, b], delta)) = corners[k] else {
            continue;
        };
        let r = radius(k);
        let checked = if got[k] < want[k] {
            WheelOver::radius_for(got[k], delta).min(r)
        } else {
            r
        };
        let Some(arc) = WheelOver::new(a, c, b, checked) else {
            continue;
        };
        findings.push(TurnFinding {
            waypoint: k,
            at: wps[k].position,
            radius_m: r,
            checked_m: checked,
            course_change_deg: delta.to_degrees(),
            tangent_m: arc.tangent,
        });
        out[k] = Some(Turn {
            proj,
            arc,
            f_in: 1.0 - arc.tangent / lengths[k - 1],
            f_out: arc.tangent / lengths[k],
        });
    }
    Ok((out, findings))
}
