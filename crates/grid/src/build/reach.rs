//! Which dangers can touch a grid at all: a test on their longitude/latitude boxes, so that a
//! small grid never projects the vertices of features far outside it.
//!
//! A danger is rasterised from its projected vertices joined by straight segments in grid
//! coordinates; every cell it can block (boundary, interior, or for an optimistic level a
//! wholly covered square) lies in the convex hull `H` of those projected vertices, and only
//! cells of the grid's rectangle `R` (closed squares, `[0, w] × [0, h]`) are ever emitted.
//! The hazard clearance dilates the grid's own blocked cells, never anything outside `R`. So a
//! danger whose `H` stays away from `R` changes nothing: leaving it out keeps every blocked
//! cell and every cell's reason (reasons keep their relative order, which decides
//! precedence and the clearance's ties). The test below leaves a danger out only when `H`
//! provably stays at least two cells plus the clearance away from `R`:
//!
//! * **Degree frames**: grid coordinates are an affine image of longitude/latitude, so `H`
//!   lies in the image of the danger's box `B`, and `R` is the box `E` = `[west, north −
//!   h·dlat, west + w·dlon, north]`. `B` is left out when it misses `E` grown by two cells
//!   and by the clearance in degrees (metres over the smallest metres per degree in the band,
//!   so never too little).
//! * **Metric frames** (transverse Mercator): `R`'s edges are curves in longitude/latitude;
//!   `E` is the box of 256 samples along each edge (`Frame::to_lonlat`), and the curves'
//!   overshoot between samples (a sagitta, `κ·step²/4`) is added to the margin. A chord
//!   between projected vertices may leave the image of `B` by at most the sagitta of `B`'s
//!   sides, `κ·W²/4` with `W` ≥ the metric diagonal of `B`, where `κ` bounds the curvature of
//!   projected parallels and meridians (`(tan φ + 0.1) / 6.3e6` per metre: a parallel's image
//!   curves by `tan φ / N` with `N ≥ 6.378e6 m`, the meridians and the scale's gradient by
//!   less than `0.1 / 6.3e6` within the projection's reach); a box whose `κ·W` exceeds ½ is
//!   always kept. Projected distances are never shorter than geodesic ones (the scale is ≥ 1
//!   everywhere), and a geodesic between points whose latitudes differ by `Δφ` is at least
//!   `Δφ · 110 574 m` long, between points in a band `|φ| ≤ φ*` whose longitudes differ by
//!   `Δλ` at least `Δλ` times the metres per degree of longitude at `φ*` — or it leaves the
//!   band, which takes at least the latitude margin. With the margin `M` = two cells +
//!   clearance + 1 m + both sagittas converted this way (and 1 % more), a box `B` missing `E`
//!   grown by `M` is at least two cells + clearance from `R` in grid metres, even after its
//!   chords bend outward.
//!
//! Near the poles (band beyond 85°) and, for metric frames, within a degree of the
//! antimeridian (where longitudes wrap in the projection but not in the boxes), nothing is
//! left out.

use crate::navgrid::Frame;
use crate::projection::metres_per_degree;
use crate::region::Layout;

/// Samples per edge of a metric grid's outline.
const STEPS: u32 = 256;
/// Metres per degree of latitude, at least (WGS-84, at the equator).
const MIN_M_PER_DEG_LAT: f64 = 110_574.0;
/// Metres per degree of longitude and of latitude, at most (equator; pole).
const MAX_M_PER_DEG: (f64, f64) = (111_325.0, 111_700.0);
/// Beyond this latitude (degrees) nothing is left out.
const POLAR: f64 = 85.0;
/// Safety factor on every conversion from metres to degrees.
const SAFETY: f64 = 1.01;

/// The reach of one grid: which boxes may touch it.
pub(super) enum Reach {
    /// Everything may (the test is off, or the grid is near a pole or the antimeridian).
    All,
    /// A degree frame: `[west, south, east, north]` grown by the margins already.
    Degrees([f64; 4]),
    /// A metric frame: the outline's box and the margin before any danger's sagitta, metres.
    Metric { ext: [f64; 4], base_m: f64 },
}

/// Curvature bound (per metre) of projected parallels and meridians up to latitude `phi`.
fn kappa(phi: f64) -> f64 {
    (phi.to_radians().tan() + 0.1) / 6.3e6
}

fn max_abs_lat(s: f64, n: f64) -> f64 {
    s.abs().max(n.abs())
}

/// Grows `ext` by `m` metres in every direction (never too little); `None` near a pole.
fn grow(ext: [f64; 4], m: f64) -> Option<[f64; 4]> {
    let [w, s, e, n] = ext;
    let dlat = SAFETY * m / MIN_M_PER_DEG_LAT;
    let band = max_abs_lat(s - dlat, n + dlat);
    // NaN (a non-finite box) counts as polar: nothing is left out.
    if band.is_nan() || band >= POLAR {
        return None;
    }
    let dlon = SAFETY * m / metres_per_degree(band).0;
    Some([w - dlon, s - dlat, e + dlon, n + dlat])
}

/// Whether two closed boxes meet.
fn meet(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

impl Reach {
    /// The reach of the grid `lay` for a hazard clearance of `clearance` metres.
    pub fn new(lay: &Layout, clearance: f64) -> Self {
        let (w, h) = (f64::from(lay.width), f64::from(lay.height));
        let clearance = if clearance.is_finite() {
            clearance
        } else {
            0.0
        };
        match lay.frame {
            Frame::Degrees {
                west,
                north,
                dlon,
                dlat,
            } => {
                let cells = [
                    west - 2.0 * dlon,
                    north - (h + 2.0) * dlat,
                    west + (w + 2.0) * dlon,
                    north + 2.0 * dlat,
                ];
                match grow(cells, clearance) {
                    Some(b) if b.iter().all(|v| v.is_finite()) => Reach::Degrees(b),
                    _ => Reach::All,
                }
            }
            Frame::Metric { size, .. } => {
                let mut ext = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
                for i in 0..=STEPS {
                    let t = f64::from(i) / f64::from(STEPS);
                    for (c, r) in [(t * w, 0.0), (t * w, h), (0.0, t * h), (w, t * h)] {
                        let p = lay.frame.to_lonlat(c, r);
                        ext = [
                            ext[0].min(p.lon),
                            ext[1].min(p.lat),
                            ext[2].max(p.lon),
                            ext[3].max(p.lat),
                        ];
                    }
                }
                if !ext.iter().all(|v| v.is_finite()) || ext[0] < -179.0 || ext[2] > 179.0 {
                    return Reach::All;
                }
                let step = w.max(h) * size / f64::from(STEPS);
                let phi = max_abs_lat(ext[1], ext[3]).min(POLAR);
                let slack = kappa(phi) * step * step / 4.0;
                let base_m = 2.0 * size + clearance + 1.0 + slack;
                match grow(ext, base_m) {
                    Some(g) if g[0] >= -179.0 && g[2] <= 179.0 => Reach::Metric { ext, base_m },
                    _ => Reach::All,
                }
            }
        }
    }

    /// Whether a danger (or coverage polygon) with this `[west, south, east, north]` box may
    /// touch the grid; `None` (no finite vertex) touches nothing (kept only by
    /// [`Reach::All`], which keeps everything).
    pub fn meets(&self, bbox: Option<&[f64; 4]>) -> bool {
        let Some(b) = bbox else {
            return matches!(self, Reach::All);
        };
        match self {
            Reach::All => true,
            Reach::Degrees(g) => meet(g, b),
            Reach::Metric { ext, base_m } => {
                let phi = max_abs_lat(ext[1], ext[3]).max(max_abs_lat(b[1], b[3]));
                if phi.is_nan() || phi >= POLAR {
                    return true;
                }
                let k = kappa(phi);
                let diag =
                    SAFETY * ((b[2] - b[0]) * MAX_M_PER_DEG.0 + (b[3] - b[1]) * MAX_M_PER_DEG.1);
                if (k * diag).is_nan() || k * diag > 0.5 {
                    return true;
                }
                match grow(*ext, base_m + k * diag * diag / 4.0) {
                    Some(g) => meet(&g, b),
                    None => true,
                }
            }
        }
    }
}
