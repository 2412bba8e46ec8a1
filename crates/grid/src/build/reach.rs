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

use encroute_s57::{BBox, LonLat};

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
    /// A degree frame: its box grown by the margins already.
    Degrees(BBox),
    /// A metric frame: the outline's box and the margin before any danger's sagitta, metres.
    Metric { ext: BBox, base_m: f64 },
}

/// Curvature bound (per metre) of projected parallels and meridians up to latitude `phi`.
fn kappa(phi: f64) -> f64 {
    (phi.to_radians().tan() + 0.1) / 6.3e6
}

fn max_abs_lat(s: f64, n: f64) -> f64 {
    s.abs().max(n.abs())
}

/// Grows `ext` by `m` metres in every direction (never too little); `None` near a pole.
fn grow(ext: BBox, m: f64) -> Option<BBox> {
    let dlat = SAFETY * m / MIN_M_PER_DEG_LAT;
    let band = max_abs_lat(ext.south - dlat, ext.north + dlat);
    // NaN (a non-finite box) counts as polar: nothing is left out.
    if band.is_nan() || band >= POLAR {
        return None;
    }
    let dlon = SAFETY * m / metres_per_degree(band).0;
    Some(ext.grow_by(dlon, dlat))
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
                let cells = BBox::new(
                    west - 2.0 * dlon,
                    north - (h + 2.0) * dlat,
                    west + (w + 2.0) * dlon,
                    north + 2.0 * dlat,
                );
                match grow(cells, clearance) {
                    Some(b) if b.to_array().iter().all(|v| v.is_finite()) => Reach::Degrees(b),
                    _ => Reach::All,
                }
            }
            Frame::Metric { size, .. } => {
                let outline: Vec<LonLat> = (0..=STEPS)
                    .flat_map(|i| {
                        let t = f64::from(i) / f64::from(STEPS);
                        [(t * w, 0.0), (t * w, h), (0.0, t * h), (w, t * h)]
                            .map(|(c, r)| lay.frame.to_lonlat(c, r))
                    })
                    .collect();
                // A sample that is not finite leaves the outline unknown: keep everything.
                let finite = outline
                    .iter()
                    .all(|p| p.lon.is_finite() && p.lat.is_finite());
                let Some(ext) = BBox::of_points(&outline).filter(|_| finite) else {
                    return Reach::All;
                };
                if ext.west < -179.0 || ext.east > 179.0 {
                    return Reach::All;
                }
                let step = w.max(h) * size / f64::from(STEPS);
                let phi = max_abs_lat(ext.south, ext.north).min(POLAR);
                let slack = kappa(phi) * step * step / 4.0;
                let base_m = 2.0 * size + clearance + 1.0 + slack;
                match grow(ext, base_m) {
                    Some(g) if g.west >= -179.0 && g.east <= 179.0 => Reach::Metric { ext, base_m },
                    _ => Reach::All,
                }
            }
        }
    }

    /// Whether a danger (or coverage polygon) with this box may touch the grid; `None` (no
    /// finite vertex) touches nothing (kept only by [`Reach::All`], which keeps everything).
    pub fn meets(&self, bbox: Option<&BBox>) -> bool {
        let Some(b) = bbox else {
            return matches!(self, Reach::All);
        };
        match self {
            Reach::All => true,
            Reach::Degrees(g) => g.intersects(b),
            Reach::Metric { ext, base_m } => {
                let phi = max_abs_lat(ext.south, ext.north).max(max_abs_lat(b.south, b.north));
                if phi.is_nan() || phi >= POLAR {
                    return true;
                }
                let k = kappa(phi);
                let diag = SAFETY * (b.width() * MAX_M_PER_DEG.0 + b.height() * MAX_M_PER_DEG.1);
                if (k * diag).is_nan() || k * diag > 0.5 {
                    return true;
                }
                match grow(*ext, base_m + k * diag * diag / 4.0) {
                    Some(g) => g.intersects(b),
                    None => true,
                }
            }
        }
    }
}
