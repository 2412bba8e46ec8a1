//! The route's waypoints as poses: in the ENU frame for `nav_msgs/Path`, in latitude and
//! longitude for `geographic_msgs/GeoPath`, each facing along its leg (the last along the leg
//! that reaches it; a route of one waypoint faces east).

use std::io;

use encroute_planner::Route;
use encroute_s57::LonLat;
use geographiclib_rs::{Geodesic, InverseGeodesic};

use super::enu::{yaw_quaternion, Enu};
use super::messages::{GeoPose, Pose};

/// The route's waypoints, checked and with longitudes in [−180°, 180°).
fn waypoints(route: &Route) -> io::Result<Vec<LonLat>> {
    let mut points = super::super::line_positions(&route.waypoints)?;
    points.truncate(route.waypoints.len());
    Ok(points)
}

/// The legs each waypoint faces along: `(from, to)` indices.
fn legs(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n).map(move |i| match (i + 1 < n, i > 0) {
        (true, _) => (i, i + 1),
        (false, true) => (i - 1, i),
        (false, false) => (i, i),
    })
}

/// The waypoints in `enu`: x east and y north of its origin (z 0, the sea surface drawn flat),
/// yaw from east towards north along the leg in that plane.
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for a route without waypoints or with a position that is
/// not a WGS-84 position.
pub fn enu_poses(route: &Route, enu: &Enu) -> io::Result<Vec<Pose>> {
    let points = waypoints(route)?;
    let plane: Vec<[f64; 2]> = points.iter().map(|p| enu.to_plane(*p)).collect();
    Ok(legs(plane.len())
        .zip(&plane)
        .map(|((a, b), p)| {
            let yaw = if a == b {
                0.0
            } else {
                (plane[b][1] - plane[a][1]).atan2(plane[b][0] - plane[a][0])
            };
            Pose {
                position: [p[0], p[1], 0.0],
                orientation: yaw_quaternion(yaw),
            }
        })
        .collect())
}

/// The waypoints as geographic poses at altitude 0, each oriented in its own local ENU frame
/// along the geodesic of its leg (the course leaving it; at the last, the course arriving).
///
/// # Errors
/// As [`enu_poses`].
pub fn geo_poses(route: &Route) -> io::Result<Vec<GeoPose>> {
    let points = waypoints(route)?;
    let g = Geodesic::wgs84();
    Ok(legs(points.len())
        .enumerate()
        .map(|(i, (a, b))| {
            let (p, q) = (points[a], points[b]);
            let yaw = if a == b {
                0.0
            } else {
                let (_, azi1, azi2, _): (f64, f64, f64, f64) =
                    g.inverse(p.lat, p.lon, q.lat, q.lon);
                let course = if i == a { azi1 } else { azi2 };
                (90.0 - course).to_radians()
            };
            GeoPose {
                latitude: points[i].lat,
                longitude: points[i].lon,
                altitude: 0.0,
                orientation: yaw_quaternion(yaw),
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::testing;

    #[test]
    fn poses_face_along_their_legs() {
        let route = testing::route();
        let enu = Enu::new(route.waypoints[0]);
        let poses = enu_poses(&route, &enu).unwrap();
        assert_eq!(poses.len(), 3);
        assert!(poses[0].position.iter().all(|v| v.abs() < 1e-9));
        // Both legs run south and a little east: yaw a little more than −90°.
        for p in &poses {
            let yaw = 2.0 * p.orientation[2].atan2(p.orientation[3]);
            assert!(
                (-90f64.to_radians()..-80f64.to_radians()).contains(&yaw),
                "{yaw}"
            );
        }
        assert_eq!(poses[1].orientation, poses[2].orientation);
    }

    #[test]
    fn geo_poses_keep_the_waypoints_and_their_courses() {
        let route = testing::route();
        let geo = geo_poses(&route).unwrap();
        assert_eq!(geo[1].latitude, 38.9);
        assert_eq!(geo[1].longitude, -76.36123456789012);
        let yaw = 2.0 * geo[2].orientation[2].atan2(geo[2].orientation[3]);
        assert!(
            (-90f64.to_radians()..-85f64.to_radians()).contains(&yaw),
            "{yaw}"
        );
    }

    #[test]
    fn a_single_waypoint_faces_east() {
        let mut route = testing::route();
        route.waypoints.truncate(1);
        let poses = enu_poses(&route, &Enu::new(route.waypoints[0])).unwrap();
        assert_eq!(poses.len(), 1);
        assert_eq!(poses[0].orientation, [0.0, 0.0, 0.0, 1.0]);
        route.waypoints.clear();
        assert!(geo_poses(&route).is_err());
    }
}
