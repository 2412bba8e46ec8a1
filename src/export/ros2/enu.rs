//! The local East-North-Up frame the bag's poses are in: the plane tangent to the WGS-84
//! ellipsoid at an origin, x east, y north, z up, in metres.
//!
//! A position goes to Earth-centred Earth-fixed coordinates (exact closed form on the
//! ellipsoid), then is rotated into the origin's east, north and up axes: the ENU coordinates
//! PROJ computes with `+proj=topocentric`. Positions are at altitude 0 (the sea surface);
//! away from the origin their up coordinate is negative by the earth's curvature (about
//! −d²/2R: −125 m at 40 km), which [`Enu::to_plane`] leaves out for a 2-D stack.

use encroute_s57::LonLat;

/// WGS-84 semi-major axis, metres.
const A: f64 = 6_378_137.0;
/// WGS-84 flattening.
const F: f64 = 1.0 / 298.257_223_563;

/// A local ENU frame at an origin on the ellipsoid (altitude 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Enu {
    origin: LonLat,
    ecef0: [f64; 3],
    sin_lat: f64,
    cos_lat: f64,
    sin_lon: f64,
    cos_lon: f64,
}

/// Earth-centred Earth-fixed coordinates of a position at altitude 0, metres.
fn ecef(p: LonLat) -> [f64; 3] {
    let e2 = F * (2.0 - F);
    let (sl, cl) = p.lat.to_radians().sin_cos();
    let (so, co) = p.lon.to_radians().sin_cos();
    let n = A / (1.0 - e2 * sl * sl).sqrt();
    [n * cl * co, n * cl * so, n * (1.0 - e2) * sl]
}

impl Enu {
    /// The frame at `origin` (degrees).
    pub fn new(origin: LonLat) -> Self {
        let (sin_lat, cos_lat) = origin.lat.to_radians().sin_cos();
        let (sin_lon, cos_lon) = origin.lon.to_radians().sin_cos();
        Self {
            origin,
            ecef0: ecef(origin),
            sin_lat,
            cos_lat,
            sin_lon,
            cos_lon,
        }
    }

    /// The frame's origin.
    pub fn origin(&self) -> LonLat {
        self.origin
    }

    /// East, north and up of a position at altitude 0, metres.
    pub fn to_enu(&self, p: LonLat) -> [f64; 3] {
        let q = ecef(p);
        let d = [
            q[0] - self.ecef0[0],
            q[1] - self.ecef0[1],
            q[2] - self.ecef0[2],
        ];
        let east = -self.sin_lon * d[0] + self.cos_lon * d[1];
        let north = -self.sin_lat * self.cos_lon * d[0] - self.sin_lat * self.sin_lon * d[1]
            + self.cos_lat * d[2];
        let up = self.cos_lat * self.cos_lon * d[0]
            + self.cos_lat * self.sin_lon * d[1]
            + self.sin_lat * d[2];
        [east, north, up]
    }

    /// East and north of a position, metres (its [`to_enu`](Self::to_enu) without the up).
    pub fn to_plane(&self, p: LonLat) -> [f64; 2] {
        let [e, n, _] = self.to_enu(p);
        [e, n]
    }
}

/// The quaternion `[x, y, z, w]` of a rotation by `yaw` radians about z.
pub fn yaw_quaternion(yaw: f64) -> [f64; 4] {
    let (s, c) = (yaw / 2.0).sin_cos();
    [0.0, 0.0, s, c]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_origin_is_zero_and_axes_point_east_and_north() {
        let enu = Enu::new(LonLat::new(-76.37, 38.99));
        let o = enu.to_enu(LonLat::new(-76.37, 38.99));
        assert!(o.iter().all(|v| v.abs() < 1e-9), "{o:?}");
        let [e, n, _] = enu.to_enu(LonLat::new(-76.37, 39.0));
        assert!(e.abs() < 1e-6 && (n - 1110.9).abs() < 1.0, "{e} {n}");
        let [e, n, _] = enu.to_enu(LonLat::new(-76.36, 38.99));
        assert!((e - 865.8).abs() < 1.0 && n.abs() < 0.1, "{e} {n}");
    }

    #[test]
    fn far_points_fall_below_the_plane() {
        let enu = Enu::new(LonLat::new(0.0, 0.0));
        let [e, _, u] = enu.to_enu(LonLat::new(0.36, 0.0)); // about 40 km east
        assert!((u + e * e / (2.0 * A)).abs() < 0.5, "{u}");
    }

    #[test]
    fn yaw_quaternions_are_unit_rotations_about_z() {
        let q = yaw_quaternion(std::f64::consts::FRAC_PI_2);
        assert!((q[2] - 0.5f64.sqrt()).abs() < 1e-15 && (q[3] - 0.5f64.sqrt()).abs() < 1e-15);
        assert_eq!(yaw_quaternion(0.0), [0.0, 0.0, 0.0, 1.0]);
    }
}
