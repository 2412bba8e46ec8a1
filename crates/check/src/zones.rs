//! The operator's keep-out and keep-in zones ([`encroute_grid::Zones`], the vessel's) against
//! the legs: the same zones the grid blocks, measured on their polygons in geodesic metres.
//!
//! A leg breaks a **keep-out zone** when it enters one of the zone's polygons or passes within
//! the zone's clearance of it. It breaks the **keep-in zones** when it leaves their union or
//! passes within a zone's clearance inside the union's edge: a zone's edge counts only where
//! no other keep-in zone holds it (closed), so two zones that share an edge or overlap are one
//! water; a leg whose start lies outside every keep-in zone breaks them there. Either is a
//! danger of the leg ([`LegCheck::zones`](crate::LegCheck::zones)): the grid blocks the same
//! water, so a route planned with the zones never breaks them.

use encroute_grid::{Zone, ZoneKind, Zones};
use encroute_s57::{Geometry, LonLat, Polygon};

use crate::geometry::polygon_holds;
use crate::near::{Candidate, Hit, RoutePath, Shape};
use crate::route::Route;

/// A leg that enters a keep-out zone or leaves the keep-in zones, or comes within a zone's
/// clearance of doing so.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneFinding {
    /// The zone's name.
    pub name: String,
    /// Keep-out or keep-in.
    pub kind: ZoneKind,
    /// The zone's clearance, metres.
    pub clearance_m: f64,
    /// Geodesic distance from the leg to the keep-out zone, or to the keep-in zones' edge,
    /// metres (0 when [`crossed`](Self::crossed)).
    pub distance_m: f64,
    /// Whether the leg enters the keep-out zone or leaves the keep-in zones (not only comes
    /// within the clearance).
    pub crossed: bool,
    /// The point of the leg nearest to the zone's edge (where it first crosses it when
    /// crossed).
    pub on_leg: LonLat,
    /// The point of the zone's edge nearest to the leg.
    pub on_zone: LonLat,
    /// Distance along the leg from its start to `on_leg`, metres.
    pub along_m: f64,
    /// Whether the leg starts outside every keep-in zone (then `name` is the first keep-in
    /// zone's and the positions are the leg's start).
    pub starts_outside: bool,
}

impl ZoneFinding {
    /// What the leg does, for a mariner: `"enters keep-out zone 'trial area'"`, `"passes 62 m
    /// from keep-out zone 'trial area', inside its clearance of 100 m"`, `"leaves the keep-in
    /// zones across the edge of 'harbour'"`, `"passes 20 m inside the edge of keep-in zone
    /// 'harbour', within its clearance of 50 m"`.
    pub fn what(&self) -> String {
        let name = &self.name;
        if self.starts_outside {
            return "starts outside every keep-in zone".to_owned();
        }
        match (self.kind, self.crossed) {
            (ZoneKind::KeepOut, true) => format!("enters keep-out zone '{name}'"),
            (ZoneKind::KeepOut, false) => format!(
                "passes {:.0} m from keep-out zone '{name}', inside its clearance of {} m",
                self.distance_m, self.clearance_m
            ),
            (ZoneKind::KeepIn, true) => {
                format!("leaves the keep-in zones across the edge of '{name}'")
            }
            (ZoneKind::KeepIn, false) => format!(
                "passes {:.0} m inside the edge of keep-in zone '{name}', within its clearance \
                 of {} m",
                self.distance_m, self.clearance_m
            ),
        }
    }

    fn of(zone: &Zone, kind: ZoneKind, h: &Hit) -> Self {
        Self {
            name: zone.name.clone(),
            kind,
            clearance_m: zone.clearance,
            distance_m: h.distance_m,
            crossed: h.crossed,
            on_leg: h.on_leg,
            on_zone: h.on_feature,
            along_m: h.along_m,
            starts_outside: false,
        }
    }
}

/// For every leg of `path` (the legs of `route`), the zones it breaks, keep-out zones first
/// in their order, then the keep-in zones, each once at its nearest point.
pub(crate) fn along(path: &RoutePath, route: &Route, zones: &Zones) -> Vec<Vec<ZoneFinding>> {
    let mut out = vec![Vec::new(); path.len()];
    if zones.is_empty() {
        return out;
    }
    keep_out(path, &zones.avoid, &mut out);
    keep_in(path, route, &zones.within, &mut out);
    out
}

fn keep_out(path: &RoutePath, avoid: &[Zone], out: &mut [Vec<ZoneFinding>]) {
    let shapes: Vec<Geometry> = avoid
        .iter()
        .map(|z| Geometry::Area(z.polygons.clone()))
        .collect();
    let cands: Vec<Candidate<'_>> = shapes
        .iter()
        .map(|g| Candidate::new(Shape::Geometry(g)))
        .collect();
    let reach = avoid.iter().fold(0.0_f64, |m, z| m.max(z.clearance));
    for (leg, hits) in path.near(&cands, reach).iter().enumerate() {
        let mut found: Vec<ZoneFinding> = first_per_candidate(hits)
            .filter(|h| breaks(&avoid[h.candidate], h))
            .map(|h| ZoneFinding::of(&avoid[h.candidate], ZoneKind::KeepOut, h))
            .collect();
        found.sort_by_key(|f| avoid.iter().position(|z| z.name == f.name));
        out[leg].extend(found);
    }
}

fn keep_in(path: &RoutePath, route: &Route, within: &[Zone], out: &mut [Vec<ZoneFinding>]) {
    if within.is_empty() {
        return;
    }
    let edges: Vec<Geometry> = within.iter().map(|z| Geometry::Line(rings(z))).collect();
    let cands: Vec<Candidate<'_>> = edges
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let mut c = Candidate::new(Shape::Geometry(g));
            c.mask = others(within, k).collect();
            c
        })
        .collect();
    let reach = within.iter().fold(0.0_f64, |m, z| m.max(z.clearance));
    let all: Vec<&Polygon> = within.iter().flat_map(|z| &z.polygons).collect();
    let near = path.near(&cands, reach);
    for (leg, (hits, l)) in near.iter().zip(route.legs()).enumerate() {
        let start = l.from.position;
        let nearest = first_per_candidate(hits)
            .filter(|h| breaks(&within[h.candidate], h))
            .min_by(|a, b| {
                b.crossed
                    .cmp(&a.crossed)
                    .then(a.along_m.total_cmp(&b.along_m))
            });
        if !all.iter().any(|p| polygon_holds(p, start)) {
            out[leg].push(outside(within, start));
        } else if let Some(h) = nearest {
            out[leg].push(ZoneFinding::of(&within[h.candidate], ZoneKind::KeepIn, h));
        }
    }
}

/// Whether a hit on a zone breaks it: the leg crosses it, or comes nearer than its clearance.
fn breaks(zone: &Zone, h: &Hit) -> bool {
    h.crossed || h.distance_m < zone.clearance
}

/// The nearest hit of each candidate (hits come nearest first).
fn first_per_candidate(hits: &[Hit]) -> impl Iterator<Item = &Hit> + '_ {
    let mut seen = Vec::new();
    hits.iter().filter(move |h| {
        if seen.contains(&h.candidate) {
            return false;
        }
        seen.push(h.candidate);
        true
    })
}

/// The rings of a zone's polygons as closed chains (its edge).
fn rings(zone: &Zone) -> Vec<Vec<LonLat>> {
    zone.polygons
        .iter()
        .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
        .filter(|r| !r.is_empty())
        .map(|r| {
            let mut r = r.clone();
            if r.first() != r.last() {
                r.push(r[0]);
            }
            r
        })
        .collect()
}

/// The polygons of every keep-in zone but number `k`.
fn others(within: &[Zone], k: usize) -> impl Iterator<Item = &Polygon> + '_ {
    within
        .iter()
        .enumerate()
        .filter(move |&(j, _)| j != k)
        .flat_map(|(_, z)| &z.polygons)
}

/// A leg that starts outside every keep-in zone, named by the first zone.
fn outside(within: &[Zone], start: LonLat) -> ZoneFinding {
    ZoneFinding {
        name: within[0].name.clone(),
        kind: ZoneKind::KeepIn,
        clearance_m: within[0].clearance,
        distance_m: 0.0,
        crossed: true,
        on_leg: start,
        on_zone: start,
        along_m: 0.0,
        starts_outside: true,
    }
}
