//! A local conformal projection for metric grids: transverse Mercator on the WGS-84 ellipsoid
//! (Krüger's series to order n⁴, after Karney 2011), centred on the region.
//!
//! The projection is exact to well under a millimetre within a few hundred kilometres of its
//! central meridian. Its point scale is `k ≈ 1 + x²/(2R²)` at easting `x`, so a region whose
//! half-width stays below [`MAX_HALF_WIDTH_M`] keeps the scale error below 0.1 %.

/// WGS-84 semi-major axis in metres.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// Largest easting (metres from the central meridian) at which the scale error stays below
/// 0.1 %: `x = R·√(2·0.001)`.
pub const MAX_HALF_WIDTH_M: f64 = 285_000.0;

/// Transverse Mercator with scale 1 on the central meridian, false origin at
/// (`lon0`, `lat0`) so that projected coordinates are metres east and north of that point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalProjection {
    lon0: f64,
    lat0: f64,
    /// Northing of `lat0` on the central meridian, subtracted so (lon0, lat0) maps to (0, 0).
    n0: f64,
    a_rect: f64,
    alpha: [f64; 4],
    beta: [f64; 4],
    delta: [f64; 4],
    e_term: f64,
}

impl LocalProjection {
    /// A projection centred on `lon0`, `lat0` (degrees).
    pub fn new(lon0: f64, lat0: f64) -> Self {
        let n = WGS84_F / (2.0 - WGS84_F);
        let (n2, n3, n4) = (n * n, n * n * n, n * n * n * n);
        let a_rect = WGS84_A / (1.0 + n) * (1.0 + n2 / 4.0 + n4 / 64.0);
        let alpha = [
            n / 2.0 - 2.0 * n2 / 3.0 + 5.0 * n3 / 16.0 + 41.0 * n4 / 180.0,
            13.0 * n2 / 48.0 - 3.0 * n3 / 5.0 + 557.0 * n4 / 1440.0,
            61.0 * n3 / 240.0 - 103.0 * n4 / 140.0,
            49561.0 * n4 / 161_280.0,
        ];
        let beta = [
            n / 2.0 - 2.0 * n2 / 3.0 + 37.0 * n3 / 96.0 - n4 / 360.0,
            n2 / 48.0 + n3 / 15.0 - 437.0 * n4 / 1440.0,
            17.0 * n3 / 480.0 - 37.0 * n4 / 840.0,
            4397.0 * n4 / 161_280.0,
        ];
        let delta = [
            2.0 * n - 2.0 * n2 / 3.0 - 2.0 * n3 + 116.0 * n4 / 45.0,
            7.0 * n2 / 3.0 - 8.0 * n3 / 5.0 - 227.0 * n4 / 45.0,
            56.0 * n3 / 15.0 - 136.0 * n4 / 35.0,
            4279.0 * n4 / 630.0,
        ];
        let e_term = 2.0 * n.sqrt() / (1.0 + n);
        let mut p = Self {
            lon0,
            lat0,
            n0: 0.0,
            a_rect,
            alpha,
            beta,
            delta,
            e_term,
        };
        p.n0 = p.raw_forward(lon0, lat0).1;
        p
    }

    /// The centre (lon, lat) in degrees.
    pub fn origin(&self) -> (f64, f64) {
        (self.lon0, self.lat0)
    }

    fn raw_forward(&self, lon: f64, lat: f64) -> (f64, f64) {
        let phi = lat.to_radians();
        let lam = (lon - self.lon0).to_radians();
        let s = phi.sin();
        let t = (s.atanh() - self.e_term * (self.e_term * s).atanh()).sinh();
        let xi_p = t.atan2(lam.cos());
        let eta_p = (lam.sin() / (1.0 + t * t).sqrt()).atanh();
        // ξ + iη = ζ' + Σ αₖ sin(2k ζ') with ζ' = ξ' + iη': the complex sines of the multiple
        // angles by the Chebyshev recurrence sin((k+1)θ) = 2 cos θ sin(kθ) − sin((k−1)θ),
        // so one sin/cos and one exp serve all four terms (the projection is the hot loop of
        // rasterisation: every vertex of every danger goes through it).
        let (s2, c2) = (2.0 * xi_p).sin_cos();
        let e2 = (2.0 * eta_p).exp();
        let (sh2, ch2) = ((e2 - 1.0 / e2) / 2.0, (e2 + 1.0 / e2) / 2.0);
        // cos 2ζ' and sin 2ζ' as (re, im).
        let cos2 = (c2 * ch2, -s2 * sh2);
        let sin1 = (s2 * ch2, c2 * sh2);
        let (mut prev, mut cur) = ((0.0, 0.0), sin1);
        let (mut xi, mut eta) = (xi_p, eta_p);
        for a in &self.alpha {
            xi += a * cur.0;
            eta += a * cur.1;
            let next = (
                2.0 * (cos2.0 * cur.0 - cos2.1 * cur.1) - prev.0,
                2.0 * (cos2.0 * cur.1 + cos2.1 * cur.0) - prev.1,
            );
            prev = cur;
            cur = next;
        }
        (self.a_rect * eta, self.a_rect * xi)
    }

    /// Projects (lon, lat) in degrees to (x east, y north) in metres from the origin.
    pub fn forward(&self, lon: f64, lat: f64) -> (f64, f64) {
        let (x, y) = self.raw_forward(lon, lat);
        (x, y - self.n0)
    }

    /// The inverse of [`forward`](Self::forward): (x, y) metres → (lon, lat) degrees.
    pub fn inverse(&self, x: f64, y: f64) -> (f64, f64) {
        let xi = (y + self.n0) / self.a_rect;
        let eta = x / self.a_rect;
        let mut xi_p = xi;
        let mut eta_p = eta;
        for (j, b) in self.beta.iter().enumerate() {
            let k = 2.0 * (j as f64 + 1.0);
            xi_p -= b * (k * xi).sin() * (k * eta).cosh();
            eta_p -= b * (k * xi).cos() * (k * eta).sinh();
        }
        let chi = (xi_p.sin() / eta_p.cosh()).asin();
        let mut phi = chi;
        for (j, d) in self.delta.iter().enumerate() {
            let k = 2.0 * (j as f64 + 1.0);
            phi += d * (k * chi).sin();
        }
        let lam = eta_p.sinh().atan2(xi_p.cos());
        (self.lon0 + lam.to_degrees(), phi.to_degrees())
    }

    /// Point scale factor at projected easting `x` (metres), accurate to 1e-9 within the
    /// region this projection is meant for.
    pub fn scale_at(&self, x: f64, lat: f64) -> f64 {
        // Series for the TM point scale: k = 1 + x²/(2ρν) + …, with ρν the Gaussian radius².
        let e2 = WGS84_F * (2.0 - WGS84_F);
        let s = lat.to_radians().sin();
        let w = 1.0 - e2 * s * s;
        let rho_nu = WGS84_A * WGS84_A * (1.0 - e2) / (w * w);
        let q = x * x / rho_nu;
        1.0 + q / 2.0 + q * q / 24.0
    }
}

/// Metres per degree of longitude and of latitude on WGS-84 at latitude `lat` (degrees).
pub fn metres_per_degree(lat: f64) -> (f64, f64) {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let phi = lat.to_radians();
    let s = phi.sin();
    let w = (1.0 - e2 * s * s).sqrt();
    let nu = WGS84_A / w; // prime vertical radius
    let rho = WGS84_A * (1.0 - e2) / (w * w * w); // meridional radius
    let d = std::f64::consts::PI / 180.0;
    (nu * phi.cos() * d, rho * d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact_to_micrometres() {
        let p = LocalProjection::new(-76.32, 38.70);
        for &(lon, lat) in &[
            (-76.58, 38.37),
            (-76.06, 39.03),
            (-76.32, 38.70),
            (-75.0, 40.0),
        ] {
            let (x, y) = p.forward(lon, lat);
            let (lon2, lat2) = p.inverse(x, y);
            assert!((lon - lon2).abs() < 1e-10, "{lon} vs {lon2}");
            assert!((lat - lat2).abs() < 1e-10, "{lat} vs {lat2}");
        }
        let (x, y) = p.forward(-76.32, 38.70);
        assert!(x.abs() < 1e-9 && y.abs() < 1e-9);
    }

    #[test]
    fn distances_match_ellipsoid_locally() {
        // One minute of latitude on the central meridian near 38.7 N is ~1852.6 m.
        let p = LocalProjection::new(-76.32, 38.70);
        let (_, y1) = p.forward(-76.32, 38.70);
        let (_, y2) = p.forward(-76.32, 38.70 + 1.0 / 60.0);
        let (_, mlat) = metres_per_degree(38.70 + 1.0 / 120.0);
        assert!(((y2 - y1) - mlat / 60.0).abs() < 0.01, "{}", y2 - y1);
        // Along a parallel at the origin the scale is 1: 0.01° of longitude.
        let (x3, _) = p.forward(-76.32 + 0.005, 38.70);
        let (x4, _) = p.forward(-76.32 - 0.005, 38.70);
        let (mlon, _) = metres_per_degree(38.70);
        assert!(((x3 - x4) - mlon * 0.01).abs() < 0.01);
        assert!((p.scale_at(MAX_HALF_WIDTH_M, 38.7) - 1.001).abs() < 5e-5);
    }
}
