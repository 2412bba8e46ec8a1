//! The wheel-over arc of a turn, in a plane: the one definition the planner (on the grid's
//! plane) and the route check (on a local conformal projection) both measure.
//!
//! A vessel that changes course by Δ at a waypoint does not turn on the spot: it sails the
//! circle of radius R tangent to both legs, leaving the arriving leg at the wheel-over point
//! R·tan(Δ/2) before the waypoint and joining the next leg as far after it. The arc lies
//! inside the corner, at most R·(1/cos(Δ/2) − 1) from it, so a corner in free water can hide
//! an arc that is not.
//!
//! When the two legs of a waypoint are too short for both tangent points,
//! [`fit_tangents`] shares each leg between the waypoints at its ends and the radius shrinks
//! to what fits ([`WheelOver::radius_for`]).
//!
//! ```
//! use encroute_grid::wheel_over::WheelOver;
//!
//! // A right-angle turn at the origin with a radius of 100 m: tangent points 100 m either side.
//! let arc = WheelOver::new([-500.0, 0.0], [0.0, 0.0], [0.0, 500.0], 100.0).unwrap();
//! assert!((arc.tangent - 100.0).abs() < 1e-9);
//! assert!((arc.from[0] + 100.0).abs() < 1e-9 && (arc.to[1] - 100.0).abs() < 1e-9);
//! assert!((arc.length() - 100.0 * std::f64::consts::FRAC_PI_2).abs() < 1e-9);
//! // The corner is 41.4 m outside the arc's midpoint.
//! let mid = arc.point(0.5);
//! assert!((mid[0].hypot(mid[1]) - 100.0 * (2f64.sqrt() - 1.0)).abs() < 1e-9);
//! ```

/// A point of the plane, metres.
pub type Xy = [f64; 2];

/// Course changes smaller than this (radians) are no turn: the waypoint has no arc.
pub const MIN_TURN_RAD: f64 = 1e-9;

/// The circle of radius `radius` tangent to the legs `a → p` and `p → b` at a corner `p`,
/// from its tangent point on the arriving leg to the one on the leaving leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelOver {
    /// The arc's centre.
    pub centre: Xy,
    /// Its radius, metres (> 0).
    pub radius: f64,
    /// Distance from the corner to each tangent point along its leg, metres:
    /// `radius · tan(Δ/2)`.
    pub tangent: f64,
    /// The tangent point on the arriving leg (the wheel-over point).
    pub from: Xy,
    /// The tangent point on the leaving leg.
    pub to: Xy,
    /// Direction of `from` seen from the centre, radians.
    start: f64,
    /// The turn, radians, signed as the plane's orientation (|sweep| = Δ).
    sweep: f64,
}

fn sub(a: Xy, b: Xy) -> Xy {
    [a[0] - b[0], a[1] - b[1]]
}

fn unit(v: Xy) -> Option<Xy> {
    let n = v[0].hypot(v[1]);
    (n > 0.0 && n.is_finite()).then(|| [v[0] / n, v[1] / n])
}

/// The course change at `p` between the legs `a → p` and `p → b`, radians in 0..=π, and its
/// sign (positive when `b` lies to the side of positive cross product): `None` when a leg
/// has no length.
pub fn course_change(a: Xy, p: Xy, b: Xy) -> Option<(f64, f64)> {
    let (u1, u2) = (unit(sub(p, a))?, unit(sub(b, p))?);
    let cross = u1[0] * u2[1] - u1[1] * u2[0];
    let dot = u1[0] * u2[0] + u1[1] * u2[1];
    Some((cross.abs().atan2(dot), cross.signum()))
}

/// The tangent length of a turn of `delta` radians on a radius of `radius` metres:
/// `radius · tan(Δ/2)`, infinite for a reversal (Δ = π) and 0 without a turn.
pub fn tangent_length(radius: f64, delta: f64) -> f64 {
    if delta < MIN_TURN_RAD || radius <= 0.0 {
        return 0.0;
    }
    let half = 0.5 * delta;
    if half.cos() <= 1e-12 {
        return f64::INFINITY;
    }
    radius * half.tan()
}

/// The tangent length each waypoint gets, given what each wants (`want[k]`, metres; 0 at the
/// ends of the route) and the length of each leg (`legs[k]` from waypoint `k` to `k + 1`):
/// a waypoint gets what it wants unless a leg is too short for the tangent points at both
/// its ends; then a waypoint that wants no more than half the leg keeps its want and the
/// other gets the rest, else each gets half. So the tangent points of a leg never cross.
pub fn fit_tangents(want: &[f64], legs: &[f64]) -> Vec<f64> {
    let mut got: Vec<f64> = want.iter().map(|&t| t.max(0.0)).collect();
    for (k, &len) in legs.iter().enumerate() {
        let (Some(&a), Some(&b)) = (want.get(k), want.get(k + 1)) else {
            continue;
        };
        let (a, b, len) = (a.max(0.0), b.max(0.0), len.max(0.0));
        if a + b <= len {
            continue;
        }
        let half = 0.5 * len;
        let (sa, sb) = if a <= half {
            (a, len - a)
        } else if b <= half {
            (len - b, b)
        } else {
            (half, half)
        };
        got[k] = got[k].min(sa);
        got[k + 1] = got[k + 1].min(sb);
    }
    got
}

impl WheelOver {
    /// The arc of `radius` metres at corner `p` between the legs `a → p` and `p → b`; `None`
    /// when a leg has no length, the course does not change ([`MIN_TURN_RAD`]), the route
    /// turns back on itself, or `radius` is not a positive finite number. The tangent points
    /// may lie beyond `a` or `b`: whether they fit their legs is the caller's to check
    /// ([`fit_tangents`]).
    pub fn new(a: Xy, p: Xy, b: Xy, radius: f64) -> Option<Self> {
        if !(radius.is_finite() && radius > 0.0) {
            return None;
        }
        let (delta, side) = course_change(a, p, b)?;
        let tangent = tangent_length(radius, delta);
        if delta < MIN_TURN_RAD || !tangent.is_finite() {
            return None;
        }
        let (u1, u2) = (unit(sub(p, a))?, unit(sub(b, p))?);
        let from = [p[0] - u1[0] * tangent, p[1] - u1[1] * tangent];
        let to = [p[0] + u2[0] * tangent, p[1] + u2[1] * tangent];
        // The normal of the arriving leg on the side the route turns to.
        let n = [-u1[1] * side, u1[0] * side];
        let centre = [from[0] + n[0] * radius, from[1] + n[1] * radius];
        let start = (from[1] - centre[1]).atan2(from[0] - centre[0]);
        Some(Self {
            centre,
            radius,
            tangent,
            from,
            to,
            start,
            sweep: delta * side,
        })
    }

    /// The radius whose tangent length is `tangent` on a turn of `delta` radians:
    /// `tangent / tan(Δ/2)` (0 for a reversal, infinite without a turn).
    pub fn radius_for(tangent: f64, delta: f64) -> f64 {
        if delta < MIN_TURN_RAD {
            return f64::INFINITY;
        }
        let t = (0.5 * delta).tan();
        if t.is_finite() && t > 0.0 {
            tangent.max(0.0) / t
        } else {
            0.0
        }
    }

    /// The course change, radians (0..π).
    pub fn delta(&self) -> f64 {
        self.sweep.abs()
    }

    /// The arc's length, metres.
    pub fn length(&self) -> f64 {
        self.radius * self.sweep.abs()
    }

    /// The point at fraction `f` (0 at [`from`](Self::from), 1 at [`to`](Self::to)) of the
    /// arc.
    pub fn point(&self, f: f64) -> Xy {
        if f <= 0.0 {
            return self.from;
        }
        if f >= 1.0 {
            return self.to;
        }
        let a = self.start + f * self.sweep;
        [
            self.centre[0] + self.radius * a.cos(),
            self.centre[1] + self.radius * a.sin(),
        ]
    }

    /// Points of the arc from fraction `f0` to `f1` (either order), ends included, no two
    /// consecutive ones farther apart along the arc than `step` metres (and at least one
    /// piece).
    pub fn points(&self, f0: f64, f1: f64, step: f64) -> Vec<Xy> {
        let span = (f1 - f0).abs() * self.length();
        let n = if step > 0.0 && span.is_finite() {
            ((span / step).ceil() as usize).clamp(1, 1 << 20)
        } else {
            1
        };
        (0..=n)
            .map(|i| self.point(f0 + (f1 - f0) * i as f64 / n as f64))
            .collect()
    }

    /// Whether the direction `angle` (radians, seen from the centre) points at the arc.
    fn holds_angle(&self, angle: f64) -> bool {
        let tau = std::f64::consts::TAU;
        let along = ((angle - self.start) * self.sweep.signum()).rem_euclid(tau);
        along <= self.sweep.abs() + 1e-12 || along >= tau - 1e-12
    }

    /// `[x0, y0, x1, y1]` of the arc.
    pub fn bbox(&self) -> [f64; 4] {
        let mut b = [
            self.from[0].min(self.to[0]),
            self.from[1].min(self.to[1]),
            self.from[0].max(self.to[0]),
            self.from[1].max(self.to[1]),
        ];
        let (c, r) = (self.centre, self.radius);
        for (k, angle) in [0.0f64, 0.5, 1.0, 1.5].iter().enumerate() {
            if self.holds_angle(angle * std::f64::consts::PI) {
                match k {
                    0 => b[2] = b[2].max(c[0] + r),
                    1 => b[3] = b[3].max(c[1] + r),
                    2 => b[0] = b[0].min(c[0] - r),
                    _ => b[1] = b[1].min(c[1] - r),
                }
            }
        }
        b
    }

    /// Whether the arc meets the closed box from `lo` to `hi` (`lo ≤ hi` on both axes).
    pub fn meets_box(&self, lo: Xy, hi: Xy) -> bool {
        let inside = |p: Xy| p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1];
        if inside(self.from) || inside(self.to) {
            return true;
        }
        let (c, r) = (self.centre, self.radius);
        // Where the circle crosses each edge line, on the edge and on the arc.
        for axis in 0..2 {
            let other = 1 - axis;
            for edge in [lo[axis], hi[axis]] {
                let d = edge - c[axis];
                let h2 = r * r - d * d;
                if h2 < 0.0 {
                    continue;
                }
                let h = h2.sqrt();
                for s in [-h, h] {
                    let v = c[other] + s;
                    if v < lo[other] || v > hi[other] {
                        continue;
                    }
                    let (dx, dy) = if axis == 0 { (d, s) } else { (s, d) };
                    if self.holds_angle(dy.atan2(dx)) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// The line a vessel sails along the corners `points` (a polyline in a plane) with the turn
/// radius `radii[k]` at each (0, or a missing value, is a corner; the ends are corners): the
/// straight parts between the tangent points and each arc as points at most `step` apart, the
/// tangent lengths shared on legs too short for both ([`fit_tangents`]).
pub fn sailed(points: &[Xy], radii: &[f64], step: f64) -> Vec<Xy> {
    let n = points.len();
    let radius = |k: usize| {
        if k == 0 || k + 1 >= n {
            0.0
        } else {
            radii.get(k).copied().unwrap_or(0.0)
        }
    };
    let delta =
        |k: usize| course_change(points[k - 1], points[k], points[k + 1]).map_or(0.0, |d| d.0);
    let want: Vec<f64> = (0..n)
        .map(|k| {
            if radius(k) > 0.0 {
                tangent_length(radius(k), delta(k))
            } else {
                0.0
            }
        })
        .collect();
    let legs: Vec<f64> = points
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .collect();
    let got = fit_tangents(&want, &legs);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let arc = (radius(k) > 0.0 && want[k] > 0.0)
            .then(|| {
                let r = if got[k] < want[k] {
                    WheelOver::radius_for(got[k], delta(k))
                } else {
                    radius(k)
                };
                WheelOver::new(points[k - 1], points[k], points[k + 1], r.min(radius(k)))
            })
            .flatten();
        match arc {
            Some(arc) => out.extend(arc.points(0.0, 1.0, step)),
            None => out.push(points[k]),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Xy, b: Xy) -> bool {
        (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-9
    }

    #[test]
    fn the_arc_is_tangent_to_both_legs_on_either_side() {
        for (b, sign) in [([0.0, 500.0], 1.0), ([0.0, -500.0], -1.0)] {
            let arc = WheelOver::new([-500.0, 0.0], [0.0, 0.0], b, 50.0).unwrap();
            assert!(close(arc.from, [-50.0, 0.0]));
            assert!(close(arc.to, [0.0, 50.0 * sign]));
            assert!(close(arc.centre, [-50.0, 50.0 * sign]));
            assert!(close(arc.point(1.0), arc.to));
            // Every point is on the circle, inside the corner.
            for p in arc.points(0.0, 1.0, 5.0) {
                let r = (p[0] - arc.centre[0]).hypot(p[1] - arc.centre[1]);
                assert!((r - 50.0).abs() < 1e-9);
                assert!(p[0] <= 1e-9 && p[1] * sign >= -1e-9);
            }
            let bb = arc.bbox();
            assert!((bb[2] - 0.0).abs() < 1e-9 && (bb[0] + 50.0).abs() < 1e-9);
        }
        // A gentle turn: the tangent is short; a straight line and a reversal have no arc.
        let arc = WheelOver::new([-500.0, 0.0], [0.0, 0.0], [500.0, 50.0], 300.0).unwrap();
        assert!((arc.tangent - 300.0 * (0.1f64.atan() / 2.0).tan()).abs() < 1e-9);
        assert!(WheelOver::new([-1.0, 0.0], [0.0, 0.0], [1.0, 0.0], 10.0).is_none());
        assert!(WheelOver::new([-1.0, 0.0], [0.0, 0.0], [-2.0, 0.0], 10.0).is_none());
        assert!(WheelOver::new([0.0, 0.0], [0.0, 0.0], [1.0, 1.0], 10.0).is_none());
    }

    #[test]
    fn an_arc_meets_the_boxes_it_crosses_only() {
        let arc = WheelOver::new([-500.0, 0.0], [0.0, 0.0], [0.0, 500.0], 100.0).unwrap();
        // The arc's midpoint is at (-29.3, 29.3): the box around it meets it, the corner's
        // own small box does not, nor one beyond the centre.
        assert!(arc.meets_box([-35.0, 25.0], [-25.0, 35.0]));
        assert!(!arc.meets_box([-10.0, -10.0], [10.0, 10.0]));
        assert!(!arc.meets_box([-90.0, 60.0], [-70.0, 90.0]));
        // A box that the circle crosses beyond the arc's ends does not count.
        assert!(!arc.meets_box([-210.0, 90.0], [-190.0, 110.0]));
        // One that holds the whole arc does.
        assert!(arc.meets_box([-200.0, -1.0], [1.0, 200.0]));
    }

    #[test]
    fn the_sailed_line_leaves_the_corner_for_the_arc() {
        let corners = [[-500.0, 0.0], [0.0, 0.0], [0.0, 500.0]];
        let line = sailed(&corners, &[0.0, 100.0, 0.0], 10.0);
        assert_eq!(line[0], corners[0]);
        assert_eq!(line[line.len() - 1], corners[2]);
        assert!(close(line[1], [-100.0, 0.0]));
        assert!(close(line[line.len() - 2], [0.0, 100.0]));
        assert!(!line.contains(&corners[1]));
        assert_eq!(sailed(&corners, &[], 10.0), corners);
    }

    #[test]
    fn tangents_share_a_short_leg() {
        // Legs of 100 and 60 m between waypoints wanting 0, 30, 50, 0.
        assert_eq!(
            fit_tangents(&[0.0, 30.0, 50.0, 0.0], &[100.0, 60.0, 100.0]),
            [0.0, 30.0, 30.0, 0.0]
        );
        assert_eq!(
            fit_tangents(&[0.0, 80.0, 50.0, 0.0], &[100.0, 60.0, 100.0]),
            [0.0, 30.0, 30.0, 0.0]
        );
        assert_eq!(
            fit_tangents(&[0.0, 10.0, 50.0, 0.0], &[100.0, 60.0, 100.0]),
            [0.0, 10.0, 50.0, 0.0]
        );
        assert_eq!(
            fit_tangents(&[0.0, 200.0, 0.0], &[100.0, 100.0]),
            [0.0, 100.0, 0.0]
        );
        assert!((WheelOver::radius_for(100.0, std::f64::consts::FRAC_PI_2) - 100.0).abs() < 1e-9);
    }
}
