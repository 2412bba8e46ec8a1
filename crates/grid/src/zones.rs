//! Zones the user draws: keep-out zones a route must not enter (an exercise area, a diver's
//! site, a line of buoys laid for a trial), and keep-in zones it must stay inside (a survey
//! box, a permitted corridor). They come from the operator, not from the chart: they never
//! enter the danger classification ([`DangerSet`](crate::DangerSet)), and they apply in every
//! part of the grid whatever chart governs it.
//!
//! A [`Zone`] is named (the name is what an error or a report says), has one or more polygons
//! in longitude/latitude (WGS-84, holes allowed) and a clearance in metres:
//!
//! * keep-out ([`Zones::avoid`]): a grid cell is blocked when its closed square touches one
//!   of the zone's polygons ([`BlockCause::KeepOut`](crate::BlockCause) with clearance 0), or
//!   lies within the zone's clearance of one (the distance from the square to the polygon,
//!   measured exactly on the projected polygon; the cause then carries the clearance).
//! * keep-in ([`Zones::within`]): a grid cell is blocked
//!   ([`BlockCause::OutsideKeepIn`](crate::BlockCause)) unless its closed square lies wholly
//!   inside the union of the keep-in zones without clearance, or wholly inside one keep-in zone
//!   with a clearance and at least that far from the zone's boundary (a zone with a clearance
//!   is shrunk by it). With no keep-in zone, nothing is blocked for it.
//!
//! The vessel's hazard clearance then dilates these cells as any other blocked cell, so a
//! route keeps its hazard clearance from a keep-out zone too. Zone edges are straight in
//! longitude/latitude, as S-57 draws chart edges; the build cuts them into pieces of at most
//! [`MAX_STEP_DEG`] so that every grid frame follows the same line to well under a millimetre.
//!
//! ```
//! use encroute_grid::{VesselProfile, Zone};
//! use encroute_s57::{LonLat, Polygon};
//!
//! let square = Polygon {
//!     exterior: [(-76.40, 38.80), (-76.38, 38.80), (-76.38, 38.82), (-76.40, 38.82)]
//!         .iter()
//!         .map(|&(lon, lat)| LonLat::new(lon, lat))
//!         .collect(),
//!     holes: vec![],
//! };
//! let zone = Zone::new("exercise area", vec![square]).with_clearance(200.0);
//! let vessel = VesselProfile::new(2.5).with_keep_out(zone);
//! assert!(vessel.validate().is_ok());
//! let bad = VesselProfile::new(2.5).with_keep_out(Zone::new("nothing", vec![]));
//! assert_eq!(
//!     bad.validate().unwrap_err().to_string(),
//!     "keep-out zone 'nothing' has no polygon"
//! );
//! ```

use std::fmt;

use encroute_s57::{BBox, LonLat, Polygon};

/// Longest piece of a zone edge, degrees of longitude or latitude, when the build projects it.
pub const MAX_STEP_DEG: f64 = 0.001;

/// One zone: a name, polygons in longitude/latitude and a clearance in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// What the zone is called in errors and reports, e.g. `"exercise area"`.
    pub name: String,
    /// Its polygons (WGS-84 longitude/latitude; holes allowed; rings closed or not).
    pub polygons: Vec<Polygon>,
    /// Metres (≥ 0): how far outside a keep-out zone, or inside a keep-in zone's boundary, a
    /// route keeps.
    pub clearance: f64,
}

impl Zone {
    /// A zone of these polygons without clearance.
    pub fn new(name: impl Into<String>, polygons: Vec<Polygon>) -> Self {
        Self {
            name: name.into(),
            polygons,
            clearance: 0.0,
        }
    }

    /// The same zone with a clearance, metres.
    #[must_use]
    pub fn with_clearance(mut self, clearance: f64) -> Self {
        self.clearance = clearance;
        self
    }

    /// The box of its exteriors (`None` when it has no position).
    pub fn bbox(&self) -> Option<BBox> {
        BBox::of_points(self.polygons.iter().flat_map(|p| &p.exterior))
    }

    /// Checks the clearance and every polygon.
    ///
    /// # Errors
    /// The first problem found, as a [`ZoneProblem`].
    pub fn check(&self) -> Result<(), ZoneProblem> {
        if !(self.clearance.is_finite() && self.clearance >= 0.0) {
            return Err(ZoneProblem::Clearance(self.clearance));
        }
        if self.polygons.is_empty() {
            return Err(ZoneProblem::NoPolygon);
        }
        for (k, p) in self.polygons.iter().enumerate() {
            for (r, ring) in std::iter::once(&p.exterior).chain(&p.holes).enumerate() {
                check_ring(ring).map_err(|what| ZoneProblem::Ring {
                    polygon: k + 1,
                    ring: r,
                    what,
                })?;
            }
        }
        Ok(())
    }

    /// Its polygons with every edge cut into pieces of at most [`MAX_STEP_DEG`], rings
    /// closed.
    pub(crate) fn densified(&self) -> Vec<Polygon> {
        self.polygons
            .iter()
            .map(|p| Polygon {
                exterior: densify(&p.exterior),
                holes: p.holes.iter().map(|h| densify(h)).collect(),
            })
            .collect()
    }
}

/// The zones of a vessel's voyage: keep-out and keep-in. Empty by default.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Zones {
    /// Keep-out zones: the route never touches them, nor comes within their clearance.
    pub avoid: Vec<Zone>,
    /// Keep-in zones: when there is any, the route stays inside their union.
    pub within: Vec<Zone>,
}

impl Zones {
    /// True when there is no zone of either kind.
    pub fn is_empty(&self) -> bool {
        self.avoid.is_empty() && self.within.is_empty()
    }

    /// The names of the keep-in zones, in order.
    pub fn within_names(&self) -> Vec<String> {
        self.within.iter().map(|z| z.name.clone()).collect()
    }
}

/// Which list a zone is in, for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZoneKind {
    /// [`Zones::avoid`].
    KeepOut,
    /// [`Zones::within`].
    KeepIn,
}

impl fmt::Display for ZoneKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ZoneKind::KeepOut => "keep-out zone",
            ZoneKind::KeepIn => "keep-in zone",
        })
    }
}

/// What is wrong with a zone ([`Zone::check`]); its `Display` is a clause that follows the
/// zone's name.
#[derive(Debug, Clone, PartialEq)]
pub enum ZoneProblem {
    /// The clearance is negative or not finite.
    Clearance(f64),
    /// The zone has no polygon.
    NoPolygon,
    /// A ring cannot bound an area.
    Ring {
        /// 1-based number of the polygon in the zone.
        polygon: usize,
        /// 0 for the exterior, k for the k-th hole.
        ring: usize,
        /// What is wrong with it.
        what: RingProblem,
    },
}

/// What is wrong with one ring of a zone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RingProblem {
    /// A position that is not finite or off the earth (longitude beyond ±180°, latitude
    /// beyond ±90°).
    Position(LonLat),
    /// Fewer than three distinct positions.
    TooFewPositions(usize),
}

impl fmt::Display for ZoneProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ZoneProblem::Clearance(c) => write!(
                f,
                "has a clearance of {c} m; a clearance is a finite number of metres ≥ 0"
            ),
            ZoneProblem::NoPolygon => f.write_str("has no polygon"),
            ZoneProblem::Ring {
                polygon,
                ring,
                what,
            } => {
                let which = match ring {
                    0 => "exterior".to_owned(),
                    k => format!("hole {k}"),
                };
                write!(f, "polygon {polygon}: its {which} ")?;
                match what {
                    RingProblem::Position(p) => write!(
                        f,
                        "has the position lon {}, lat {}, which is not on the earth",
                        p.lon, p.lat
                    ),
                    RingProblem::TooFewPositions(n) => {
                        write!(f, "has {n} distinct position(s); a ring needs at least 3")
                    }
                }
            }
        }
    }
}

fn check_ring(ring: &[LonLat]) -> Result<(), RingProblem> {
    if let Some(p) = ring.iter().find(|p| !on_earth(p)) {
        return Err(RingProblem::Position(*p));
    }
    let mut distinct: Vec<(u64, u64)> = ring
        .iter()
        .map(|p| (p.lon.to_bits(), p.lat.to_bits()))
        .collect();
    distinct.sort_unstable();
    distinct.dedup();
    if distinct.len() < 3 {
        return Err(RingProblem::TooFewPositions(distinct.len()));
    }
    Ok(())
}

fn on_earth(p: &LonLat) -> bool {
    p.lon.is_finite() && p.lat.is_finite() && p.lon.abs() <= 180.0 && p.lat.abs() <= 90.0
}

/// The ring closed, each edge cut into equal pieces of at most [`MAX_STEP_DEG`].
fn densify(ring: &[LonLat]) -> Vec<LonLat> {
    let mut pts: Vec<LonLat> = ring.to_vec();
    if let (Some(&a), Some(&b)) = (pts.first(), pts.last()) {
        if a != b {
            pts.push(a);
        }
    }
    let mut out = Vec::with_capacity(pts.len());
    for pair in pts.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let span = (b.lon - a.lon).abs().max((b.lat - a.lat).abs());
        // Positions are checked before a build: the span is finite and at most 360°.
        let n = (span / MAX_STEP_DEG).ceil().clamp(1.0, 1e6) as u32;
        for i in 0..n {
            let t = f64::from(i) / f64::from(n);
            out.push(LonLat::new(
                a.lon + t * (b.lon - a.lon),
                a.lat + t * (b.lat - a.lat),
            ));
        }
    }
    out.extend(pts.last().copied());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(pts: &[(f64, f64)]) -> Vec<LonLat> {
        pts.iter().map(|&(x, y)| LonLat::new(x, y)).collect()
    }

    fn zone(pts: &[(f64, f64)]) -> Zone {
        Zone::new(
            "z",
            vec![Polygon {
                exterior: ring(pts),
                holes: vec![],
            }],
        )
    }

    #[test]
    fn bad_zones_say_what_is_wrong() {
        let ok = zone(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        assert_eq!(ok.check(), Ok(()));
        assert_eq!(
            ok.clone().with_clearance(-1.0).check(),
            Err(ZoneProblem::Clearance(-1.0))
        );
        let flat = zone(&[(0.0, 0.0), (1.0, 0.0), (0.0, 0.0), (1.0, 0.0)]);
        assert_eq!(
            flat.check().unwrap_err().to_string(),
            "polygon 1: its exterior has 2 distinct position(s); a ring needs at least 3"
        );
        let nan = zone(&[(0.0, 0.0), (f64::NAN, 0.0), (1.0, 1.0)]);
        assert!(nan
            .check()
            .unwrap_err()
            .to_string()
            .contains("lon NaN, lat 0, which is not on the earth"));
        let off = zone(&[(0.0, 0.0), (1.0, 91.0), (1.0, 1.0)]);
        assert!(matches!(
            off.check(),
            Err(ZoneProblem::Ring {
                what: RingProblem::Position(_),
                ..
            })
        ));
    }

    #[test]
    fn densified_edges_are_short_and_keep_the_corners() {
        let z = zone(&[(0.0, 0.0), (0.0105, 0.0), (0.0105, 0.002)]);
        let d = z.densified();
        let e = &d[0].exterior;
        assert_eq!(e.first(), e.last());
        for w in e.windows(2) {
            let step = (w[1].lon - w[0].lon).abs().max((w[1].lat - w[0].lat).abs());
            assert!(step <= MAX_STEP_DEG + 1e-15 && step > 0.0, "{w:?}");
        }
        // 11 pieces along the first edge, 2 up, 11 back along the diagonal: 24 edges.
        assert_eq!(e.len(), 25);
        assert!(e.contains(&LonLat::new(0.0105, 0.0)));
    }
}
