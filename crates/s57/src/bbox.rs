//! A longitude/latitude bounding box with one documented axis order.

use crate::model::LonLat;

/// A box in WGS-84 degrees: `west ≤ east`, `south ≤ north` (a box that spans the antimeridian
/// keeps its longitudes beyond ±180 as S-57 stores them, so `west ≤ east` still holds).
///
/// The one axis order of the workspace: fields by name, and [`BBox::to_array`] /
/// [`BBox::from_array`] in GeoJSON's order `[west, south, east, north]`. The command line's
/// `--bbox S,W,N,E` is parsed into it by name.
///
/// ```
/// use encroute_s57::{BBox, LonLat};
/// let a = BBox::new(-76.5, 38.9, -76.4, 39.0);
/// let b = BBox::new(-76.45, 38.95, -76.3, 39.1);
/// assert!(a.intersects(&b));
/// assert_eq!(a.union(&b), BBox::new(-76.5, 38.9, -76.3, 39.1));
/// assert!(a.contains(LonLat::new(-76.45, 38.95)));
/// assert_eq!(BBox::around(LonLat::new(0.0, 0.0)).grow(1.0), BBox::new(-1.0, -1.0, 1.0, 1.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BBox {
    /// Western longitude, degrees.
    pub west: f64,
    /// Southern latitude, degrees.
    pub south: f64,
    /// Eastern longitude, degrees.
    pub east: f64,
    /// Northern latitude, degrees.
    pub north: f64,
}

impl BBox {
    /// A box from its edges, in GeoJSON order (west, south, east, north).
    pub const fn new(west: f64, south: f64, east: f64, north: f64) -> Self {
        Self {
            west,
            south,
            east,
            north,
        }
    }

    /// The box of one position (zero width and height).
    pub const fn around(p: LonLat) -> Self {
        Self::new(p.lon, p.lat, p.lon, p.lat)
    }

    /// The smallest box holding every finite position of `points` (given by value or by
    /// reference); `None` when there is none.
    pub fn of_points<P: std::borrow::Borrow<LonLat>>(
        points: impl IntoIterator<Item = P>,
    ) -> Option<Self> {
        points
            .into_iter()
            .map(|p| *p.borrow())
            .filter(|p| p.lon.is_finite() && p.lat.is_finite())
            .map(Self::around)
            .reduce(|a, b| a.union(&b))
    }

    /// The smallest box holding every box of `boxes`; `None` when there is none.
    pub fn union_all(boxes: impl IntoIterator<Item = Self>) -> Option<Self> {
        boxes.into_iter().reduce(|a, b| a.union(&b))
    }

    /// `[west, south, east, north]`, GeoJSON's order.
    pub const fn to_array(self) -> [f64; 4] {
        [self.west, self.south, self.east, self.north]
    }

    /// From `[west, south, east, north]`, GeoJSON's order.
    pub const fn from_array(a: [f64; 4]) -> Self {
        Self::new(a[0], a[1], a[2], a[3])
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &Self) -> Self {
        Self::new(
            self.west.min(other.west),
            self.south.min(other.south),
            self.east.max(other.east),
            self.north.max(other.north),
        )
    }

    /// The part both boxes share, `None` when they do not overlap (boxes that only touch
    /// share a line and do overlap).
    pub fn intersection(&self, other: &Self) -> Option<Self> {
        let b = Self::new(
            self.west.max(other.west),
            self.south.max(other.south),
            self.east.min(other.east),
            self.north.min(other.north),
        );
        (b.west <= b.east && b.south <= b.north).then_some(b)
    }

    /// True when the closed boxes share at least one point (false when an edge of either is
    /// NaN).
    pub fn intersects(&self, other: &Self) -> bool {
        self.west <= other.east
            && other.west <= self.east
            && self.south <= other.north
            && other.south <= self.north
    }

    /// True when the closed box holds `p`.
    pub fn contains(&self, p: LonLat) -> bool {
        (self.west..=self.east).contains(&p.lon) && (self.south..=self.north).contains(&p.lat)
    }

    /// True when the closed box holds all of `other`.
    pub fn contains_box(&self, other: &Self) -> bool {
        self.west <= other.west
            && self.south <= other.south
            && self.east >= other.east
            && self.north >= other.north
    }

    /// The box widened by `degrees` on every side (latitudes are not clamped).
    pub fn grow(&self, degrees: f64) -> Self {
        self.grow_by(degrees, degrees)
    }

    /// The box widened by `dlon` degrees west and east and `dlat` degrees south and north.
    pub fn grow_by(&self, dlon: f64, dlat: f64) -> Self {
        Self::new(
            self.west - dlon,
            self.south - dlat,
            self.east + dlon,
            self.north + dlat,
        )
    }

    /// The box widened by `metres` on every side, in degrees at the box's latitudes (the
    /// longitude margin uses the latitude farthest from the equator, so it is never short).
    pub fn grow_m(&self, metres: f64) -> Self {
        const M_PER_DEG_LAT: f64 = 111_320.0;
        let lat = self.south.abs().max(self.north.abs()).min(89.0);
        let dlat = metres / M_PER_DEG_LAT;
        let dlon = metres / (M_PER_DEG_LAT * lat.to_radians().cos());
        self.grow_by(dlon, dlat)
    }

    /// Width in degrees of longitude.
    pub fn width(&self) -> f64 {
        self.east - self.west
    }

    /// Height in degrees of latitude.
    pub fn height(&self) -> f64 {
        self.north - self.south
    }

    /// The centre.
    pub fn center(&self) -> LonLat {
        LonLat::new(
            (self.west + self.east) / 2.0,
            (self.south + self.north) / 2.0,
        )
    }

    /// True when every edge is finite and the box is not inverted.
    pub fn is_valid(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
            && self.west <= self.east
            && self.south <= self.north
    }
}

impl std::fmt::Display for BBox {
    /// `38.9000 N–39.0000 N, 76.5000 W–76.4000 W`: latitudes then longitudes, four decimals,
    /// hemispheres by sign.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let ns = |v: f64| if v < 0.0 { 'S' } else { 'N' };
        let ew = |v: f64| if v < 0.0 { 'W' } else { 'E' };
        write!(
            f,
            "{:.4} {}–{:.4} {}, {:.4} {}–{:.4} {}",
            self.south.abs(),
            ns(self.south),
            self.north.abs(),
            ns(self.north),
            self.west.abs(),
            ew(self.west),
            self.east.abs(),
            ew(self.east)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_meet_touch_and_miss() {
        let a = BBox::new(0.0, 0.0, 1.0, 1.0);
        assert!(
            a.intersects(&BBox::new(1.0, 1.0, 2.0, 2.0)),
            "corners touch"
        );
        assert!(!a.intersects(&BBox::new(1.5, 0.0, 2.0, 1.0)));
        assert_eq!(
            a.intersection(&BBox::new(0.5, -1.0, 2.0, 0.5)),
            Some(BBox::new(0.5, 0.0, 1.0, 0.5))
        );
        assert!(a.contains_box(&BBox::new(0.2, 0.2, 0.8, 0.8)));
        assert!(!a.contains(LonLat::new(1.01, 0.5)));
        assert_eq!(BBox::from_array(a.to_array()), a);
        assert!(a.is_valid() && !BBox::new(1.0, 0.0, 0.0, 1.0).is_valid());
    }

    #[test]
    fn metric_margins_are_never_short() {
        let b = BBox::new(-76.5, 38.9, -76.4, 39.0).grow_m(1852.0);
        assert!((b.north - 39.0 - 1852.0 / 111_320.0).abs() < 1e-12);
        // At 39° N a degree of longitude is 86.63 km on WGS-84: the margin is at least 1852 m.
        assert!((-76.5 - b.west) * 86_630.0 >= 1852.0);
        assert_eq!(
            BBox::of_points([LonLat::new(2.0, 1.0), LonLat::new(-1.0, 3.0)]),
            Some(BBox::new(-1.0, 1.0, 2.0, 3.0))
        );
        assert_eq!(BBox::of_points(Vec::<LonLat>::new()), None);
        assert_eq!(
            BBox::of_points([LonLat::new(f64::NAN, 1.0), LonLat::new(5.0, 6.0)]),
            Some(BBox::new(5.0, 6.0, 5.0, 6.0)),
            "non-finite positions are left out"
        );
        assert_eq!(
            BBox::union_all([
                BBox::new(0.0, 0.0, 1.0, 1.0),
                BBox::new(-1.0, 0.5, 0.5, 2.0)
            ]),
            Some(BBox::new(-1.0, 0.0, 1.0, 2.0))
        );
        assert_eq!(BBox::union_all([]), None);
        let nan = BBox::new(f64::NAN, 0.0, 1.0, 1.0);
        assert!(!nan.intersects(&BBox::new(0.0, 0.0, 1.0, 1.0)));
        assert_eq!(
            BBox::new(-76.5, 38.9, -76.4, 39.0).to_string(),
            "38.9000 N–39.0000 N, 76.5000 W–76.4000 W"
        );
    }
}
