//! Dangers a best-scale check leaves out that the user may want to see: dangers of a
//! smaller-scale cell lying under a larger-scale cell's coverage with no danger of the same
//! class near them in that larger-scale cell.
//!
//! Under [`Overlap::BestScale`](crate::Overlap::BestScale) the finer cell governs, so such a
//! danger does not count; but the coarser chart may know of a wreck, a rock or a shoal the
//! finer one charts elsewhere, or not at all. [`unmatched_dangers`] lists them for review, and
//! [`check`](crate::check) lists those within a leg's corridor
//! ([`LegCheck::review`](crate::LegCheck::review)).
//!
//! Every danger is compared:
//! - a point danger (a wreck, a rock, an obstruction, a pile, each shallow sounding) whose
//!   position lies under the finer cell's coverage;
//! - a line or an area danger (a shallow depth area, land, a causeway) with a vertex under the
//!   finer cell's coverage, probed at the first such vertex. A line or area that holds the finer
//!   cell's whole coverage without a vertex under it is not compared: the finer cell charts
//!   that water in its own detail.
//!
//! It is matched when a danger of the same class of the finer cell lies within the distance of
//! it: of the point; of any edge of the line or area, or inside the area.

use std::collections::HashMap;

use encroute_grid::{DangerSet, VesselProfile};
use encroute_s57::{Chart, Geometry, LonLat, ObjectClass};
use rayon::prelude::*;

use crate::dangers::classify;
use crate::dangers::DangerRef;
use crate::error::{CheckError, CheckLength};
use crate::geometry::{grow, meets, polygon_holds, union, LegPath};
use crate::governing::Governing;
use crate::near::{near_leg, Candidate, RoutePath, Shape};
use crate::report::ReviewFinding;
use crate::route::Route;

/// The distance within which a danger of the larger-scale cell matches one of a smaller-scale
/// cell by default, metres.
pub const DEFAULT_RECONCILE_M: f64 = 100.0;

/// A danger of a smaller-scale cell under a larger-scale cell's coverage with no danger of the
/// same class within the distance asked for in that cell.
#[derive(Debug, Clone, PartialEq)]
pub struct UnmatchedDanger {
    /// Index of its chart in the slice given to [`unmatched_dangers`].
    pub chart: usize,
    /// Index of its feature in that chart's features.
    pub feature: usize,
    /// Its object class.
    pub class: ObjectClass,
    /// Its RCID.
    pub rcid: u32,
    /// Its cell.
    pub cell: String,
    /// Why it is dangerous for the vessel.
    pub why: String,
    /// Where it is: a point danger's position, or the vertex of a line or area danger that lies
    /// under the larger-scale cell's coverage.
    pub position: LonLat,
    /// Whether it is a single position (a point feature or one sounding), not a line or area.
    pub point: bool,
    /// The larger-scale cell whose coverage holds it (the finest there).
    pub under: String,
}

/// Every danger of a smaller-scale cell, for `vessel`, that lies under the coverage of a
/// larger-scale cell which has no danger of the same class within `distance_m` metres
/// (geodesic) of it (see the [module](self) for the rule). In chart, then danger-table order.
/// Runs on rayon's pool.
///
/// # Errors
/// [`CheckError::Vessel`] for a bad vessel, [`CheckError::InvalidLength`] for a negative or
/// non-finite distance; [`CheckError::TooManyScales`] for cells of 65,535 or more distinct scales.
pub fn unmatched_dangers(
    charts: &[&Chart],
    vessel: &VesselProfile,
    distance_m: f64,
) -> Result<Vec<UnmatchedDanger>, CheckError> {
    vessel.validate()?;
    validate_distance(distance_m)?;
    let governing = Governing::new(charts)?;
    let sets = classify(charts, vessel);
    Ok(find(charts, &sets, &governing, distance_m, None)
        .into_iter()
        .map(|(u, _)| u)
        .collect())
}

/// Refuses a negative or non-finite matching distance.
pub(crate) fn validate_distance(distance_m: f64) -> Result<(), CheckError> {
    if distance_m.is_finite() && (0.0..=crate::error::MAX_CHECK_LENGTH_M).contains(&distance_m) {
        Ok(())
    } else {
        Err(CheckError::InvalidLength {
            option: CheckLength::MatchDistance,
            value: distance_m,
        })
    }
}

/// A danger of a coarser cell under finer coverage, to be matched.
struct Probe<'a> {
    chart: usize,
    feature: usize,
    why: String,
    shape: Shape<'a>,
    bbox: [f64; 4],
    at: LonLat,
    /// The finer cell there: (chart, cell).
    under: (usize, usize),
}

/// The unmatched dangers whose box meets `within` (all without it), each with its shape as the
/// check measures it.
pub(crate) fn find<'a>(
    charts: &'a [&'a Chart],
    sets: &'a [DangerSet],
    governing: &Governing<'a>,
    distance_m: f64,
    within: Option<[f64; 4]>,
) -> Vec<(UnmatchedDanger, Shape<'a>)> {
    // Every danger as a candidate, by chart, cell and class.
    let mut pool: HashMap<(usize, usize, ObjectClass), Vec<Candidate<'a>>> = HashMap::new();
    let mut probes = Vec::new();
    for (k, (&chart, set)) in charts.iter().zip(sets).enumerate() {
        for d in set.dangers() {
            let (Some(f), Some(bbox)) = (chart.features.get(d.feature), d.bbox) else {
                continue;
            };
            let bbox = bbox.to_array();
            let shape = match d.point {
                Some(p) => Shape::Point(p),
                None => Shape::Geometry(&f.geometry),
            };
            pool.entry((k, f.cell, f.objl))
                .or_default()
                .push(Candidate {
                    shape,
                    bbox: Some(bbox),
                    mask: Vec::new(),
                });
            if within.is_some_and(|w| !meets(&bbox, &w)) {
                continue;
            }
            if let Some((at, under)) = under_finer(governing, k, f.cell, shape) {
                probes.push(Probe {
                    chart: k,
                    feature: d.feature,
                    why: d.why.to_string(),
                    shape,
                    bbox,
                    at,
                    under,
                });
            }
        }
    }
    probes
        .into_par_iter()
        .filter_map(|p| {
            let f = &charts[p.chart].features[p.feature];
            let same = pool
                .get(&(p.under.0, p.under.1, f.objl))
                .map_or(&[][..], Vec::as_slice);
            if matched(&p, same, distance_m) {
                return None;
            }
            let name = |k: usize, c: usize| {
                charts[k]
                    .cells
                    .get(c)
                    .map(|c| c.name.clone())
                    .unwrap_or_default()
            };
            let danger = UnmatchedDanger {
                chart: p.chart,
                feature: p.feature,
                class: f.objl,
                rcid: f.rcid,
                cell: name(p.chart, f.cell),
                why: p.why,
                position: p.at,
                point: is_point(p.shape),
                under: name(p.under.0, p.under.1),
            };
            Some((danger, p.shape))
        })
        .collect()
}

/// For every leg, the dangers of smaller-scale cells under finer coverage with no match in
/// the finer cell within `reconcile_m` ([`find`]), within its corridor (`widths`, port and starboard).
pub(crate) fn review(
    charts: &[&Chart],
    sets: &[DangerSet],
    governing: &Governing<'_>,
    path: &RoutePath,
    reconcile_m: f64,
    widths: &[(f64, f64)],
) -> Vec<Vec<ReviewFinding>> {
    let reach = widths.iter().fold(0.0_f64, |m, &(p, s)| m.max(p).max(s));
    let around = path
        .legs
        .iter()
        .map(|l| l.bbox)
        .reduce(union)
        .map(|b| grow(b, reach));
    let found = find(charts, sets, governing, reconcile_m, around);
    let cands: Vec<Candidate<'_>> = found.iter().map(|(_, s)| Candidate::new(*s)).collect();
    path.near(&cands, reach)
        .into_iter()
        .zip(widths)
        .map(|(hits, &(port_m, starboard_m))| {
            hits.iter()
                .filter(|h| h.within(port_m, starboard_m))
                .map(|h| {
                    let u = &found[h.candidate].0;
                    let danger = DangerRef {
                        chart: u.chart,
                        feature_index: u.feature,
                        feature: &charts[u.chart].features[u.feature],
                        cell: u.cell.clone(),
                        why: u.why.clone(),
                    };
                    ReviewFinding {
                        danger: danger.finding(h),
                        under: u.under.clone(),
                    }
                })
                .collect()
        })
        .collect()
}

fn is_point(shape: Shape<'_>) -> bool {
    matches!(shape, Shape::Point(_) | Shape::Geometry(Geometry::Point(_)))
}

/// The first vertex of the danger under the coverage of a cell finer than its own, with that
/// cell (chart, cell).
fn under_finer(
    governing: &Governing<'_>,
    chart: usize,
    cell: usize,
    shape: Shape<'_>,
) -> Option<(LonLat, (usize, usize))> {
    let own = governing.group(chart, cell);
    shape
        .vertices()
        .filter(|p| p.lon.is_finite() && p.lat.is_finite())
        .find_map(|p| {
            let (kc, c) = governing.at(p)?;
            (governing.group(kc, c) < own).then_some((p, (kc, c)))
        })
}

/// Whether a danger of `same` lies within `distance_m` of the probe: of its position, of an
/// edge of its line or area, or inside its area.
fn matched(p: &Probe<'_>, same: &[Candidate<'_>], distance_m: f64) -> bool {
    let reach = grow(p.bbox, distance_m);
    let near: Vec<Candidate<'_>> = same
        .iter()
        .filter(|c| c.bbox.is_some_and(|b| meets(&b, &reach)))
        .cloned()
        .collect();
    if near.is_empty() {
        return false;
    }
    let edge_meets = |a: LonLat, b: LonLat| {
        let Ok(route) = Route::through([a, b]) else {
            return false;
        };
        let Some(path) = route.legs().next().and_then(|leg| LegPath::new(&leg).ok()) else {
            return false;
        };
        !near_leg(&path, &near, distance_m).is_empty()
    };
    match p.shape {
        Shape::Geometry(Geometry::Line(chains)) => chains
            .iter()
            .any(|c| c.windows(2).any(|w| edge_meets(w[0], w[1]))),
        Shape::Geometry(Geometry::Area(polys)) => {
            let inside = near.iter().any(|c| {
                c.shape
                    .vertices()
                    .next()
                    .is_some_and(|v| polys.iter().any(|poly| polygon_holds(poly, v)))
            });
            inside
                || polys.iter().any(|poly| {
                    std::iter::once(&poly.exterior)
                        .chain(&poly.holes)
                        .any(|ring| ring_edges(ring).any(|(a, b)| edge_meets(a, b)))
                })
        }
        _ => edge_meets(p.at, p.at),
    }
}

/// The edges of a ring, closed whether or not its last vertex repeats its first.
fn ring_edges(ring: &[LonLat]) -> impl Iterator<Item = (LonLat, LonLat)> + '_ {
    let n = ring.len();
    (0..n).map(move |i| (ring[i], ring[(i + 1) % n]))
}
