//! A route to check: waypoints, the geometry of each leg and its cross-track corridor.

use encroute_s57::LonLat;

/// How a leg is sailed between its two waypoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegGeometry {
    /// A rhumb line: constant course (RTZ `Loxodrome`, the default).
    #[default]
    Loxodrome,
    /// A great circle: the shortest way on the ellipsoid (RTZ `Orthodrome`).
    Orthodrome,
}

/// One waypoint of a route.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// Where it is, WGS-84.
    pub position: LonLat,
    /// Its name in the route file, if it had one.
    pub name: Option<String>,
    /// How the leg *arriving* at this waypoint is sailed (ignored on the first waypoint).
    pub leg: LegGeometry,
    /// Cross-track distance allowed to port on the arriving leg, metres (`None`: the check's
    /// default corridor).
    pub xtd_port_m: Option<f64>,
    /// Cross-track distance allowed to starboard on the arriving leg, metres (`None`: the
    /// check's default corridor).
    pub xtd_starboard_m: Option<f64>,
    /// Turn radius at this waypoint, metres (RTZ `radius`): the vessel leaves the corner to
    /// sail the arc of this radius tangent to both its legs, and the check measures that arc
    /// instead of the corner ([`crate::turns`]). `None`: the vessel's
    /// [`turn_radius`](encroute_grid::VesselProfile::turn_radius) (0 by default: a corner).
    /// Not read on the first and last waypoints.
    pub radius_m: Option<f64>,
}

impl Waypoint {
    /// A waypoint at `position` with no name, a loxodrome arriving leg and the default
    /// corridor.
    pub fn at(position: LonLat) -> Self {
        Self {
            position,
            name: None,
            leg: LegGeometry::Loxodrome,
            xtd_port_m: None,
            xtd_starboard_m: None,
            radius_m: None,
        }
    }
}

/// A route: two or more waypoints with finite positions.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// The route's name (RTZ `routeName`, GPX `name`), if it had one.
    pub name: Option<String>,
    waypoints: Vec<Waypoint>,
}

/// A route that cannot be checked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RouteError {
    /// Fewer than two waypoints.
    #[error("a route needs at least two waypoints, this one has {count}")]
    TooFewWaypoints {
        /// How many it has.
        count: usize,
    },
    /// A waypoint's position is not a position on the earth.
    #[error(
        "waypoint {number} is not a position (latitude {lat}, longitude {lon}): latitudes run from -90 to 90 and longitudes from -180 to 180"
    )]
    BadPosition {
        /// 1-based number of the waypoint.
        number: usize,
        /// Its latitude as given.
        lat: f64,
        /// Its longitude as given.
        lon: f64,
    },
    /// A cross-track distance is negative or not a number.
    #[error("waypoint {number} has a cross-track distance of {value} m: it must be 0 or more")]
    BadCrossTrack {
        /// 1-based number of the waypoint.
        number: usize,
        /// The value given, metres.
        value: f64,
    },
    /// A turn radius is negative or not a finite number.
    #[error(
        "waypoint {number} has a turn radius of {value} m: it must be a finite number of 0 or more"
    )]
    BadRadius {
        /// 1-based number of the waypoint.
        number: usize,
        /// The value given, metres.
        value: f64,
    },
}

impl Route {
    /// A route of these waypoints, refused when there are fewer than two, a position is not on
    /// the earth, a cross-track distance is negative or a turn radius negative or not finite.
    pub fn new(name: Option<String>, waypoints: Vec<Waypoint>) -> Result<Self, RouteError> {
        if waypoints.len() < 2 {
            return Err(RouteError::TooFewWaypoints {
                count: waypoints.len(),
            });
        }
        for (i, w) in waypoints.iter().enumerate() {
            let (lon, lat) = (w.position.lon, w.position.lat);
            if !(lat.is_finite() && lon.is_finite() && lat.abs() <= 90.0 && lon.abs() <= 180.0) {
                return Err(RouteError::BadPosition {
                    number: i + 1,
                    lat,
                    lon,
                });
            }
            for value in [w.xtd_port_m, w.xtd_starboard_m].into_iter().flatten() {
                if value.is_nan() || value < 0.0 {
                    return Err(RouteError::BadCrossTrack {
                        number: i + 1,
                        value,
                    });
                }
            }
            if let Some(value) = w.radius_m.filter(|r| !(r.is_finite() && *r >= 0.0)) {
                return Err(RouteError::BadRadius {
                    number: i + 1,
                    value,
                });
            }
        }
        Ok(Self { name, waypoints })
    }

    /// A route through these positions, with loxodrome legs and the default corridor.
    pub fn through(positions: impl IntoIterator<Item = LonLat>) -> Result<Self, RouteError> {
        Self::new(None, positions.into_iter().map(Waypoint::at).collect())
    }

    /// The waypoints, in order (at least two).
    pub fn waypoints(&self) -> &[Waypoint] {
        &self.waypoints
    }

    /// The legs, in order: one fewer than the waypoints.
    pub fn legs(&self) -> impl Iterator<Item = Leg<'_>> + '_ {
        self.waypoints.windows(2).enumerate().map(|(index, w)| Leg {
            index,
            from: &w[0],
            to: &w[1],
        })
    }
}

/// One leg of a [`Route`]: from one waypoint to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg<'a> {
    /// 0-based number of the leg.
    pub index: usize,
    /// The waypoint it starts at.
    pub from: &'a Waypoint,
    /// The waypoint it ends at (which carries the leg's geometry and corridor).
    pub to: &'a Waypoint,
}

impl Leg<'_> {
    /// How the leg is sailed.
    pub fn geometry(&self) -> LegGeometry {
        self.to.leg
    }

    /// The corridor to port and to starboard, metres: the leg's own cross-track distances, or
    /// `default_m` where it has none.
    pub fn corridor_m(&self, default_m: f64) -> (f64, f64) {
        (
            self.to.xtd_port_m.unwrap_or(default_m),
            self.to.xtd_starboard_m.unwrap_or(default_m),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_route_needs_two_finite_waypoints() {
        let p = LonLat::new(-76.4, 38.9);
        assert_eq!(
            Route::through([p]).unwrap_err(),
            RouteError::TooFewWaypoints { count: 1 }
        );
        let bad = Route::through([p, LonLat::new(-76.4, 91.0)]).unwrap_err();
        assert_eq!(
            bad.to_string(),
            "waypoint 2 is not a position (latitude 91, longitude -76.4): latitudes run from -90 to 90 and longitudes from -180 to 180"
        );
        let mut w = Waypoint::at(LonLat::new(-76.3, 38.8));
        w.xtd_port_m = Some(-1.0);
        assert!(matches!(
            Route::new(None, vec![Waypoint::at(p), w.clone()]),
            Err(RouteError::BadCrossTrack { number: 2, .. })
        ));
        w.xtd_port_m = None;
        w.radius_m = Some(f64::INFINITY);
        assert!(matches!(
            Route::new(None, vec![Waypoint::at(p), w]),
            Err(RouteError::BadRadius { number: 2, .. })
        ));
    }

    #[test]
    fn legs_take_their_geometry_and_corridor_from_the_waypoint_they_arrive_at() {
        let mut b = Waypoint::at(LonLat::new(-76.3, 38.8));
        b.leg = LegGeometry::Orthodrome;
        b.xtd_port_m = Some(40.0);
        let route = Route::new(
            Some("r".into()),
            vec![
                Waypoint::at(LonLat::new(-76.4, 38.9)),
                b,
                Waypoint::at(LonLat::new(-76.2, 38.7)),
            ],
        )
        .unwrap();
        let legs: Vec<_> = route.legs().collect();
        assert_eq!(legs.len(), 2);
        assert_eq!(legs[0].geometry(), LegGeometry::Orthodrome);
        assert_eq!(legs[0].corridor_m(30.0), (40.0, 30.0));
        assert_eq!(legs[1].geometry(), LegGeometry::Loxodrome);
        assert_eq!(legs[1].corridor_m(30.0), (30.0, 30.0));
    }
}
