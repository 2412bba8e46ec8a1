//! The geometry a check measures on: each leg cut into short pieces, each run of pieces with a
//! local conformal projection of its own, and the plane primitives used inside it.
//!
//! # The shapes
//!
//! - A **loxodrome** leg is the rhumb line: the straight line between its waypoints in the
//!   Mercator projection of the WGS-84 ellipsoid (isometric latitude ψ linear in longitude).
//! - An **orthodrome** leg is the geodesic on the WGS-84 ellipsoid (geographiclib).
//! - A **chart edge** is straight in longitude/latitude between its two vertices, as the
//!   decoder delivers it and as GDAL, shapely and the grid builder take it.
//!
//! # The bound
//!
//! A leg is first cut into pieces of at most [`PIECE_M`] (100 m) and the pieces into *chunks*
//! of at most [`CHUNK_PIECES`] (≤ 5 km), each with a transverse Mercator projection centred on
//! the chunk ([`LocalProjection`]). Inside a chunk, every leg piece and every chart edge that
//! is measured is bisected until its chord in the projection passes within [`SAGITTA_M`]
//! (0.5 mm) of the curve's own midpoint; a curve of nearly constant curvature is farthest from
//! its chord at the midpoint, so every chord stays within about 0.5 mm of its curve. (At 100 m a
//! rhumb line or an edge straight in longitude/latitude is off its chord by well under 0.5 mm
//! below 60° of latitude, so the bisection seldom runs.) The projection is conformal with
//! point scale `k ≈ 1 + x²/(2R²)` at easting `x` from its central meridian: for a feature
//! within 2 km of the leg, `x` ≤ 4.5 km and `k − 1` ≤ 2.5 · 10⁻⁷, so a distance of up to
//! 2 km is measured in the plane within 0.5 mm of its length on the ellipsoid. So the pair of
//! points the plane finds closest is within about 1.5 mm of the true closest pair's distance,
//! and the distance **reported** is the geodesic distance (geographiclib's inverse) between
//! the two points found, which lie on the leg and on the feature. Farther away, within the
//! true clearance search ([`CLEARANCE_SEARCH_M`](crate::CLEARANCE_SEARCH_M), 18.52 km), the
//! relative error of the choice stays below 10⁻⁵.
//! The tests check the reported distances against geographiclib's inverse and against a
//! brute-force densified search.
//!
//! Legs are refused, not approximated, where this does not hold: a leg across the antimeridian
//! (its longitudes more than 180° apart) and a leg reaching beyond ±[`MAX_LATITUDE`].

use encroute_grid::LocalProjection;
use encroute_s57::{LonLat, Polygon};
use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};

use crate::error::CheckError;
use crate::route::{Leg, LegGeometry};
use crate::turns::Turn;

/// A point of a projection's plane: metres east and north of its origin.
pub(crate) type Xy = [f64; 2];

/// Longest piece a leg is first cut into, metres.
pub const PIECE_M: f64 = 100.0;
/// Largest distance between a piece's chord and its curve at the midpoint, metres.
pub const SAGITTA_M: f64 = 0.0005;
/// Pieces of a leg in one chunk (one projection).
pub const CHUNK_PIECES: usize = 50;
/// Legs reaching beyond this latitude (degrees, north or south) are refused.
pub const MAX_LATITUDE: f64 = 85.0;
/// Deepest bisection of one piece (2¹² sub-pieces): far beyond what any curve below
/// [`MAX_LATITUDE`] needs; it only bounds the work on nonsense input.
pub(crate) const MAX_DEPTH: u32 = 12;

/// One leg, cut into chunks of pieces.
#[derive(Debug, Clone)]
pub(crate) struct LegPath {
    pub chunks: Vec<Chunk>,
    /// Geodesic length of the leg along its pieces, metres.
    pub length_m: f64,
    /// `[west, south, east, north]` of the leg's points.
    pub bbox: [f64; 4],
    /// Length of the half arc of the turn the leg starts in and of the one it ends in,
    /// metres (0 where it starts or ends at a corner).
    pub turns_m: [f64; 2],
}

/// A run of consecutive pieces of a leg with the projection they are measured in.
#[derive(Debug, Clone)]
pub(crate) struct Chunk {
    pub proj: LocalProjection,
    /// The points of the leg (two or more), on the leg's curve.
    pub ll: Vec<LonLat>,
    /// The same points in the chunk's projection.
    pub xy: Vec<Xy>,
    /// Geodesic distance along the leg from its start to each point, metres.
    pub along_m: Vec<f64>,
    /// `[west, south, east, north]` of the points.
    pub bbox: [f64; 4],
}

/// A point on a leg's curve at fraction `f` of the way (not of the length for loxodromes).
#[derive(Debug, Clone, Copy)]
enum Curve {
    Rhumb {
        from: LonLat,
        dlat: f64,
        dlon: f64,
        psi0: f64,
        dpsi: f64,
    },
    Geodesic {
        from: LonLat,
        azi: f64,
        s: f64,
    },
}

/// Isometric latitude on WGS-84, radians (for |lat| < 90°).
fn isometric(lat: f64) -> f64 {
    let e =
        (encroute_grid::projection::WGS84_F * (2.0 - encroute_grid::projection::WGS84_F)).sqrt();
    let s = lat.to_radians().sin();
    s.atanh() - e * (e * s).atanh()
}

impl Curve {
    fn at(&self, f: f64) -> LonLat {
        match *self {
            Curve::Rhumb {
                from,
                dlat,
                dlon,
                psi0,
                dpsi,
            } => {
                let lat = from.lat + f * dlat;
                let lon = if dpsi.abs() > 1e-12 {
                    from.lon + dlon * (isometric(lat) - psi0) / dpsi
                } else {
                    from.lon + f * dlon
                };
                LonLat::new(lon, lat)
            }
            Curve::Geodesic { from, azi, s } => {
                let (lat, lon): (f64, f64) =
                    Geodesic::wgs84().direct(from.lat, from.lon, azi, f * s);
                LonLat::new(lon, lat)
            }
        }
    }
}

/// The course at the start of a leg, degrees true in 0..360: the constant bearing of a
/// loxodrome (on the WGS-84 ellipsoid, from the isometric latitudes), the initial geodesic
/// azimuth of an orthodrome. 0 for a leg of no length.
pub(crate) fn course_deg(leg: &Leg<'_>) -> f64 {
    let (a, b) = (leg.from.position, leg.to.position);
    let course = match leg.geometry() {
        LegGeometry::Loxodrome => {
            let dlon = (b.lon - a.lon).to_radians();
            let dpsi = isometric(b.lat) - isometric(a.lat);
            dlon.atan2(dpsi).to_degrees()
        }
        LegGeometry::Orthodrome => {
            let (_s12, azi1, _azi2, _a12): (f64, f64, f64, f64) =
                Geodesic::wgs84().inverse(a.lat, a.lon, b.lat, b.lon);
            azi1
        }
    };
    true_course(course)
}

/// The course at the point `along_m` metres along a leg from its start, degrees true in
/// 0..360: a loxodrome's constant course, an orthodrome's geodesic azimuth there (which turns
/// along a long leg: from 61° to 119° on the great circle from 70° N 30° W to 70° N 30° E).
pub(crate) fn course_at_deg(leg: &Leg<'_>, along_m: f64) -> f64 {
    match leg.geometry() {
        LegGeometry::Loxodrome => course_deg(leg),
        LegGeometry::Orthodrome => {
            let a = leg.from.position;
            let (lat, lon, azi2): (f64, f64, f64) =
                Geodesic::wgs84().direct(a.lat, a.lon, course_deg(leg), along_m);
            if lat.is_finite() && lon.is_finite() {
                true_course(azi2)
            } else {
                course_deg(leg)
            }
        }
    }
}

/// A course in 0..360 degrees (0 for one that is not finite).
fn true_course(course: f64) -> f64 {
    let course = course.rem_euclid(360.0);
    if course.is_finite() && course < 360.0 {
        course
    } else {
        0.0
    }
}

/// Geodesic distance between two positions, metres.
pub(crate) fn geodesic_m(a: LonLat, b: LonLat) -> f64 {
    Geodesic::wgs84().inverse(a.lat, a.lon, b.lat, b.lon)
}

fn bbox_of(pts: &[LonLat]) -> [f64; 4] {
    pts.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |[w, s, e, n], p| [w.min(p.lon), s.min(p.lat), e.max(p.lon), n.max(p.lat)],
    )
}

/// Distance of the chord midpoint from the curve's midpoint in the plane, metres.
fn sagitta(proj: &LocalProjection, a: Xy, b: Xy, mid: LonLat) -> f64 {
    let (x, y) = proj.forward(mid.lon, mid.lat);
    let (cx, cy) = (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]));
    (x - cx).hypot(y - cy)
}

/// Appends the points after `fa` up to `fb` (both on `at`) so every chord is within
/// [`SAGITTA_M`] of its curve's midpoint: `(fraction, position, plane point)`.
fn refine(
    proj: &LocalProjection,
    at: &dyn Fn(f64) -> LonLat,
    a: (f64, LonLat, Xy),
    b: (f64, LonLat, Xy),
    depth: u32,
    out: &mut Vec<(f64, LonLat, Xy)>,
) {
    let fm = 0.5 * (a.0 + b.0);
    let mid = at(fm);
    if depth < MAX_DEPTH && sagitta(proj, a.2, b.2, mid) > SAGITTA_M {
        let (x, y) = proj.forward(mid.lon, mid.lat);
        let m = (fm, mid, [x, y]);
        refine(proj, at, a, m, depth + 1, out);
        refine(proj, at, m, b, depth + 1, out);
    } else {
        out.push(b);
    }
}

/// The curve of a leg and its geodesic length, metres; refused across the antimeridian and
/// beyond [`MAX_LATITUDE`].
fn curve_of(leg: &Leg<'_>) -> Result<(Curve, f64), CheckError> {
    let (a, b) = (leg.from.position, leg.to.position);
    let number = leg.index + 1;
    if (b.lon - a.lon).abs() > 180.0 {
        return Err(CheckError::AntimeridianLeg { leg: number });
    }
    let polar = |p: LonLat| p.lat.abs() > MAX_LATITUDE;
    if polar(a) || polar(b) {
        return Err(CheckError::PolarLeg { leg: number });
    }
    let g = Geodesic::wgs84();
    let (s12, azi1, _azi2, _a12): (f64, f64, f64, f64) = g.inverse(a.lat, a.lon, b.lat, b.lon);
    let curve = match leg.geometry() {
        LegGeometry::Loxodrome => Curve::Rhumb {
            from: a,
            dlat: b.lat - a.lat,
            dlon: b.lon - a.lon,
            psi0: isometric(a.lat),
            dpsi: isometric(b.lat) - isometric(a.lat),
        },
        LegGeometry::Orthodrome => Curve::Geodesic {
            from: a,
            azi: azi1,
            s: s12,
        },
    };
    Ok((curve, s12))
}

/// The point at fraction `f` (0 at its start, 1 at its end) of a leg's curve.
///
/// # Errors
/// As [`LegPath::new`].
pub(crate) fn leg_point(leg: &Leg<'_>, f: f64) -> Result<LonLat, CheckError> {
    let (curve, _) = curve_of(leg)?;
    Ok(if f >= 1.0 {
        leg.to.position
    } else if f <= 0.0 {
        leg.from.position
    } else {
        curve.at(f)
    })
}

/// A chunk of `pts` (plane points of `proj`, already within [`SAGITTA_M`] of their curve),
/// its geodesic distances counted on from `along`.
fn chunk_of(
    proj: LocalProjection,
    pts: Vec<(LonLat, Xy)>,
    along: &mut f64,
    number: usize,
) -> Result<Chunk, CheckError> {
    let ll: Vec<LonLat> = pts.iter().map(|p| p.0).collect();
    if ll
        .iter()
        .any(|p| p.lat.abs() > MAX_LATITUDE || !p.lon.is_finite() || !p.lat.is_finite())
    {
        return Err(CheckError::PolarLeg { leg: number });
    }
    let mut along_m = Vec::with_capacity(ll.len());
    along_m.push(*along);
    for w in ll.windows(2) {
        *along += geodesic_m(w[0], w[1]);
        along_m.push(*along);
    }
    Ok(Chunk {
        proj,
        bbox: bbox_of(&ll),
        xy: pts.iter().map(|p| p.1).collect(),
        ll,
        along_m,
    })
}

/// Half of a turn's arc as a chunk in the turn's own projection: its second half (from its
/// middle to where it joins the leaving leg) when `second`, else its first (from where it
/// leaves the arriving leg to its middle). Its end on the leg is `pin`, the leg's own point
/// there (a fraction of a millimetre from the arc's end), so the sailed leg has no gap.
fn half_arc(
    turn: &Turn,
    second: bool,
    pin: LonLat,
    along: &mut f64,
    number: usize,
) -> Result<Chunk, CheckError> {
    // A chord of length c is c²/(8R) from its arc: at most SAGITTA_M.
    let step = (8.0 * turn.arc.radius * SAGITTA_M).sqrt().min(PIECE_M);
    let proj = turn.proj;
    let (f0, f1) = if second { (0.5, 1.0) } else { (0.0, 0.5) };
    let mut pts: Vec<(LonLat, Xy)> = turn
        .arc
        .points(f0, f1, step)
        .into_iter()
        .map(|p| {
            let (lon, lat) = proj.inverse(p[0], p[1]);
            (LonLat::new(lon, lat), p)
        })
        .collect();
    let (x, y) = proj.forward(pin.lon, pin.lat);
    let end = if second { pts.len() - 1 } else { 0 };
    pts[end] = (pin, [x, y]);
    chunk_of(proj, pts, along, number)
}

impl LegPath {
    /// Cuts a leg into chunks of pieces.
    ///
    /// # Errors
    /// [`CheckError::AntimeridianLeg`] and [`CheckError::PolarLeg`], with the leg's 1-based
    /// number.
    pub fn new(leg: &Leg<'_>) -> Result<Self, CheckError> {
        Self::sailed(leg, None, None)
    }

    /// The leg as it is sailed: from the middle of the arc of the turn at its first waypoint
    /// (`start`) along that arc's second half to the leg, along the leg, and along the first
    /// half of the arc of the turn at its last waypoint (`end`) to its middle. Each half arc is
    /// one chunk in its turn's projection; without turns this is [`new`](Self::new).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub(crate) fn sailed(
        leg: &Leg<'_>,
        start: Option<&Turn>,
        end: Option<&Turn>,
    ) -> Result<Self, CheckError> {
        let (a, b) = (leg.from.position, leg.to.position);
        let number = leg.index + 1;
        let (curve, s12) = curve_of(leg)?;
        let at = |f: f64| {
            if f >= 1.0 {
                b
            } else if f <= 0.0 {
                a
            } else {
                curve.at(f)
            }
        };
        let f0 = start.map_or(0.0, |t| t.f_out).clamp(0.0, 1.0);
        let f1 = end.map_or(1.0, |t| t.f_in).clamp(f0, 1.0);
        let mut chunks = Vec::new();
        let mut along = 0.0;
        if let Some(t) = start {
            chunks.push(half_arc(t, true, at(f0), &mut along, number)?);
        }
        let first_turn_m = along;
        if f1 > f0 || chunks.is_empty() {
            // A rhumb line is at most a few per cent longer than the geodesic below 85°; the
            // bisection takes care of what the first cut leaves.
            let pieces = (((f1 - f0) * s12 / PIECE_M).ceil() as usize).clamp(1, 1 << 22);
            let fractions: Vec<f64> = (0..=pieces)
                .map(|i| f0 + (f1 - f0) * i as f64 / pieces as f64)
                .collect();
            for first in (0..pieces).step_by(CHUNK_PIECES) {
                // Each chunk starts where the previous one ended.
                let run = &fractions[first..=(first + CHUNK_PIECES).min(pieces)];
                let centre = at(0.5 * (run[0] + run[run.len() - 1]));
                let proj = LocalProjection::new(centre.lon, centre.lat);
                let point = |f: f64| {
                    let p = at(f);
                    let (x, y) = proj.forward(p.lon, p.lat);
                    (f, p, [x, y])
                };
                let mut pts = vec![point(run[0])];
                for w in run.windows(2) {
                    let start = pts.last().copied().unwrap_or_else(|| point(w[0]));
                    refine(&proj, &at, start, point(w[1]), 0, &mut pts);
                }
                let pts = pts.into_iter().map(|p| (p.1, p.2)).collect();
                chunks.push(chunk_of(proj, pts, &mut along, number)?);
            }
        }
        let before_last_turn = along;
        if let Some(t) = end {
            chunks.push(half_arc(t, false, at(f1), &mut along, number)?);
        }
        let empty = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let bbox = chunks.iter().map(|c| c.bbox).fold(empty, union);
        Ok(Self {
            chunks,
            length_m: along,
            bbox,
            turns_m: [first_turn_m, along - before_last_turn],
        })
    }

    /// Every point of the leg in order, each once.
    pub fn points(&self) -> impl Iterator<Item = (LonLat, f64)> + '_ {
        self.chunks.iter().enumerate().flat_map(|(k, c)| {
            let skip = usize::from(k > 0);
            c.ll.iter()
                .copied()
                .zip(c.along_m.iter().copied())
                .skip(skip)
        })
    }
}

/// `bbox` grown by `m` metres on every side (in degrees, generously at its poleward edge).
pub(crate) fn grow(bbox: [f64; 4], m: f64) -> [f64; 4] {
    let lat = bbox[1].abs().max(bbox[3].abs()).min(MAX_LATITUDE + 1.0);
    // 110.5 km per degree of latitude is less than the ellipsoid's shortest.
    let dlat = m / 110_500.0;
    let dlon = m / (110_500.0 * (lat + dlat).min(89.0).to_radians().cos());
    [
        bbox[0] - dlon,
        bbox[1] - dlat,
        bbox[2] + dlon,
        bbox[3] + dlat,
    ]
}

/// Whether two `[west, south, east, north]` boxes meet (closed).
/// The smallest `[west, south, east, north]` box holding both.
pub(crate) fn union(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0].min(b[0]),
        a[1].min(b[1]),
        a[2].max(b[2]),
        a[3].max(b[3]),
    ]
}

pub(crate) fn meets(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

/// The position at fraction `t` of the way from `a` to `b`, straight in longitude/latitude.
pub(crate) fn lerp(a: LonLat, b: LonLat, t: f64) -> LonLat {
    LonLat::new(a.lon + t * (b.lon - a.lon), a.lat + t * (b.lat - a.lat))
}

fn sub(a: Xy, b: Xy) -> Xy {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: Xy, b: Xy) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

pub(crate) fn cross(a: Xy, b: Xy) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The fraction along `a0 → a1` of the point closest to `p` (0 for a segment of no length).
pub(crate) fn closest_on_segment(p: Xy, a0: Xy, a1: Xy) -> f64 {
    let d = sub(a1, a0);
    let len2 = dot(d, d);
    if len2 > 0.0 {
        (dot(sub(p, a0), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Where two segments meet, as fractions along each, when they meet at one point (or
/// overlap: then the first common point along `a`).
pub(crate) fn intersection(a0: Xy, a1: Xy, b0: Xy, b1: Xy) -> Option<(f64, f64)> {
    let r = sub(a1, a0);
    let s = sub(b1, b0);
    let den = cross(r, s);
    let qp = sub(b0, a0);
    if den != 0.0 {
        let t = cross(qp, s) / den;
        let u = cross(qp, r) / den;
        return ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then_some((t, u));
    }
    if cross(qp, r) != 0.0 {
        return None; // parallel, apart
    }
    // Collinear (or degenerate): the first point of `a` lying on `b`, if any.
    let on_b = |p: Xy| {
        let u = closest_on_segment(p, b0, b1);
        let q = [b0[0] + u * s[0], b0[1] + u * s[1]];
        (sub(p, q) == [0.0, 0.0]).then_some(u)
    };
    if let Some(u) = on_b(a0) {
        return Some((0.0, u));
    }
    let r2 = dot(r, r);
    [b0, b1]
        .iter()
        .map(|&q| {
            (
                if r2 > 0.0 {
                    dot(sub(q, a0), r) / r2
                } else {
                    0.0
                },
                q,
            )
        })
        .filter(|(t, q)| {
            (0.0..=1.0).contains(t) && sub(*q, [a0[0] + t * r[0], a0[1] + t * r[1]]) == [0.0, 0.0]
        })
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map(|(t, q)| (t, closest_on_segment(q, b0, b1)))
}

/// The closest points of two segments: (squared distance, fraction along `a`, along `b`).
pub(crate) fn closest_segments(a0: Xy, a1: Xy, b0: Xy, b1: Xy) -> (f64, f64, f64) {
    if let Some((t, u)) = intersection(a0, a1, b0, b1) {
        return (0.0, t, u);
    }
    let at = |s0: Xy, s1: Xy, t: f64| [s0[0] + t * (s1[0] - s0[0]), s0[1] + t * (s1[1] - s0[1])];
    let d2 = |p: Xy, q: Xy| dot(sub(p, q), sub(p, q));
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for (p, t) in [(a0, 0.0), (a1, 1.0)] {
        let u = closest_on_segment(p, b0, b1);
        let d = d2(p, at(b0, b1, u));
        if d < best.0 {
            best = (d, t, u);
        }
    }
    for (q, u) in [(b0, 0.0), (b1, 1.0)] {
        let t = closest_on_segment(q, a0, a1);
        let d = d2(q, at(a0, a1, t));
        if d < best.0 {
            best = (d, t, u);
        }
    }
    best
}

/// Whether `p` lies inside the ring by the even-odd rule, straight edges in
/// longitude/latitude (a ring of fewer than three positions holds nothing).
fn ring_holds(ring: &[LonLat], p: LonLat) -> bool {
    let n = ring.len();
    if n < 3 {
        return false;
    }
    let mut odd = false;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        if (a.lat > p.lat) != (b.lat > p.lat) {
            let x = a.lon + (p.lat - a.lat) / (b.lat - a.lat) * (b.lon - a.lon);
            if p.lon < x {
                odd = !odd;
            }
        }
    }
    odd
}

/// Whether the polygon (its exterior less its holes) holds `p`.
pub(crate) fn polygon_holds(poly: &Polygon, p: LonLat) -> bool {
    ring_holds(&poly.exterior, p) && !poly.holes.iter().any(|h| ring_holds(h, p))
}

/// How near to a ring's edge, degrees, a position counts as on it (about 0.1 mm): the edges
/// two features share are the same coordinates, and a point cut from one lies on the other
/// to rounding.
pub(crate) const ON_EDGE_DEG: f64 = 1e-9;

/// Whether `p` lies on an edge of one of the polygon's rings (within [`ON_EDGE_DEG`],
/// straight in longitude/latitude).
pub(crate) fn on_boundary(poly: &Polygon, p: LonLat) -> bool {
    std::iter::once(&poly.exterior)
        .chain(&poly.holes)
        .any(|ring| on_ring(ring, p))
}

fn on_ring(ring: &[LonLat], p: LonLat) -> bool {
    let n = ring.len();
    (0..n).any(|i| {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let lo = |u: f64, v: f64| u.min(v) - ON_EDGE_DEG;
        let hi = |u: f64, v: f64| u.max(v) + ON_EDGE_DEG;
        if p.lon < lo(a.lon, b.lon)
            || p.lon > hi(a.lon, b.lon)
            || p.lat < lo(a.lat, b.lat)
            || p.lat > hi(a.lat, b.lat)
        {
            return false;
        }
        let (dx, dy) = (b.lon - a.lon, b.lat - a.lat);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((p.lon - a.lon) * dx + (p.lat - a.lat) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (ex, ey) = (a.lon + t * dx - p.lon, a.lat + t * dy - p.lat);
        ex * ex + ey * ey <= ON_EDGE_DEG * ON_EDGE_DEG
    })
}

/// Whether the closed polygon holds `p`: inside, or on the edge of one of its rings.
pub(crate) fn polygon_holds_closed(poly: &Polygon, p: LonLat) -> bool {
    polygon_holds(poly, p) || on_boundary(poly, p)
}

/// The fractions along `a → b` (straight in longitude/latitude) where it crosses an edge of
/// one of the polygons' rings, in order, with 0 and 1.
pub(crate) fn cuts<'p>(
    a: LonLat,
    b: LonLat,
    polygons: impl Iterator<Item = &'p Polygon>,
) -> Vec<f64> {
    let bb = bbox_of(&[a, b]);
    let mut ts = vec![0.0, 1.0];
    let xy = |p: LonLat| [p.lon, p.lat];
    for poly in polygons {
        for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
            for e in ring.windows(2) {
                if !meets(&bb, &bbox_of(e)) {
                    continue;
                }
                if let Some((t, _)) = intersection(xy(a), xy(b), xy(e[0]), xy(e[1])) {
                    ts.push(t);
                }
            }
        }
    }
    ts.sort_unstable_by(f64::total_cmp);
    ts.dedup();
    ts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::{Route, Waypoint};

    fn leg_path(a: LonLat, b: LonLat, geometry: LegGeometry) -> LegPath {
        let mut w = Waypoint::at(b);
        w.leg = geometry;
        let route = Route::new(None, vec![Waypoint::at(a), w]).unwrap();
        let leg = route.legs().next().unwrap();
        LegPath::new(&leg).unwrap()
    }

    fn course(a: LonLat, b: LonLat, geometry: LegGeometry) -> f64 {
        let mut w = Waypoint::at(b);
        w.leg = geometry;
        let route = Route::new(None, vec![Waypoint::at(a), w]).unwrap();
        let leg = route.legs().next().unwrap();
        course_deg(&leg)
    }

    #[test]
    fn an_orthodromes_course_turns_along_it_a_loxodromes_does_not() {
        let (a, b) = (LonLat::new(-30.0, 70.0), LonLat::new(30.0, 70.0));
        for geometry in [LegGeometry::Loxodrome, LegGeometry::Orthodrome] {
            let route = Route::new(
                None,
                vec![Waypoint::at(a), {
                    let mut w = Waypoint::at(b);
                    w.leg = geometry;
                    w
                }],
            )
            .unwrap();
            let leg = route.legs().next().unwrap();
            let (s12, azi1, azi2, _a12): (f64, f64, f64, f64) =
                Geodesic::wgs84().inverse(a.lat, a.lon, b.lat, b.lon);
            let start = course_at_deg(&leg, 0.0);
            let end = course_at_deg(&leg, s12);
            assert!((start - course_deg(&leg)).abs() < 1e-9, "{start}");
            match geometry {
                LegGeometry::Loxodrome => assert!((end - 90.0).abs() < 1e-9, "{end}"),
                LegGeometry::Orthodrome => {
                    assert!((start - azi1).abs() < 1e-9, "{start} {azi1}");
                    assert!((end - azi2).abs() < 1e-6, "{end} {azi2}");
                    assert!(start < 62.0 && end > 118.0, "{start} {end}");
                    let middle = course_at_deg(&leg, s12 / 2.0);
                    assert!((middle - 90.0).abs() < 1e-6, "{middle}");
                }
            }
        }
    }

    #[test]
    fn a_legs_course_is_its_rhumb_bearing_or_its_initial_azimuth() {
        let a = LonLat::new(-76.4, 38.9);
        let east = LonLat::new(-75.4, 38.9);
        assert!((course(a, east, LegGeometry::Loxodrome) - 90.0).abs() < 1e-9);
        // The great circle east leaves a northern parallel a little north of east.
        let gc = course(a, east, LegGeometry::Orthodrome);
        assert!(gc > 89.5 && gc < 90.0, "{gc}");
        let south = LonLat::new(-76.4, 38.4);
        assert!((course(a, south, LegGeometry::Loxodrome) - 180.0).abs() < 1e-9);
        let west = LonLat::new(-76.5, 38.9);
        assert!((course(a, west, LegGeometry::Loxodrome) - 270.0).abs() < 1e-9);
        assert_eq!(course(a, a, LegGeometry::Loxodrome), 0.0);
        // Over 14 km the rhumb line's bearing is the geodesic's azimuth halfway along.
        let ne = LonLat::new(-76.3, 39.0);
        let g = Geodesic::wgs84();
        let (s12, azi1, _azi2, _a12): (f64, f64, f64, f64) =
            g.inverse(a.lat, a.lon, ne.lat, ne.lon);
        let (_lat, _lon, mid): (f64, f64, f64) = g.direct(a.lat, a.lon, azi1, 0.5 * s12);
        let rhumb = course(a, ne, LegGeometry::Loxodrome);
        assert!((rhumb - mid).abs() < 0.01, "{rhumb} {mid}");
    }

    #[test]
    fn legs_are_cut_into_short_pieces_on_their_curve() {
        let (a, b) = (LonLat::new(-76.4, 38.9), LonLat::new(-76.2, 39.0));
        for geometry in [LegGeometry::Loxodrome, LegGeometry::Orthodrome] {
            let p = leg_path(a, b, geometry);
            let pts: Vec<_> = p.points().collect();
            assert_eq!(pts[0].0, a);
            assert_eq!(pts.last().unwrap().0, b);
            assert!(pts.windows(2).all(|w| w[1].1 - w[0].1 <= PIECE_M * 1.01));
            let direct = geodesic_m(a, b);
            assert!(p.length_m >= direct - 1e-6 && p.length_m < direct * 1.0001);
        }
        // A loxodrome keeps its course: the isometric latitude is linear in longitude.
        let p = leg_path(a, b, LegGeometry::Loxodrome);
        let slope = (isometric(b.lat) - isometric(a.lat)) / (b.lon - a.lon);
        for (q, _) in p.points() {
            let want = isometric(a.lat) + slope * (q.lon - a.lon);
            assert!((isometric(q.lat) - want).abs() < 1e-12);
        }
    }

    #[test]
    fn an_orthodrome_is_the_geodesic_and_a_loxodrome_is_not() {
        // 300 km from Lisbon to the west-north-west: the two differ by far more than the bound.
        let (a, b) = (LonLat::new(-9.14, 38.71), LonLat::new(-12.5, 40.0));
        let direct = geodesic_m(a, b);
        let gap = |geometry| {
            let p = leg_path(a, b, geometry);
            p.points()
                .map(|(q, _)| geodesic_m(a, q) + geodesic_m(q, b) - direct)
                .fold(0.0_f64, f64::max)
        };
        assert!(gap(LegGeometry::Orthodrome) < 1e-6);
        assert!(gap(LegGeometry::Loxodrome) > 1.0);
    }

    #[test]
    fn degenerate_legs_do_not_panic() {
        let a = LonLat::new(10.0, 50.0);
        let p = leg_path(a, a, LegGeometry::Loxodrome);
        assert_eq!(p.length_m, 0.0);
        let p = leg_path(a, a, LegGeometry::Orthodrome);
        assert_eq!(p.length_m, 0.0);
        let across = Route::through([LonLat::new(179.9, 0.0), LonLat::new(-179.9, 0.0)]).unwrap();
        let leg = across.legs().next().unwrap();
        assert!(matches!(
            LegPath::new(&leg),
            Err(CheckError::AntimeridianLeg { leg: 1 })
        ));
        let polar = Route::through([LonLat::new(0.0, 80.0), LonLat::new(1.0, 89.0)]).unwrap();
        let leg = polar.legs().next().unwrap();
        assert!(matches!(
            LegPath::new(&leg),
            Err(CheckError::PolarLeg { leg: 1 })
        ));
    }

    #[test]
    fn segments_meet_and_keep_apart() {
        assert_eq!(
            intersection([0.0, 0.0], [2.0, 0.0], [1.0, -1.0], [1.0, 1.0]),
            Some((0.5, 0.5))
        );
        assert_eq!(
            intersection([0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]),
            None
        );
        assert_eq!(
            intersection([0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [3.0, 0.0]),
            Some((0.5, 0.0))
        );
        assert_eq!(
            intersection([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]),
            Some((0.0, 0.0))
        );
        let (d2, t, u) = closest_segments([0.0, 0.0], [2.0, 0.0], [1.0, 1.0], [3.0, 3.0]);
        assert_eq!((d2, t, u), (1.0, 0.5, 0.0));
        let (d2, _, _) = closest_segments([0.0, 0.0], [0.0, 0.0], [3.0, 4.0], [3.0, 4.0]);
        assert_eq!(d2, 25.0);
    }
}
