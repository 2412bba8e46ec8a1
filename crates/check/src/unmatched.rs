//! Dangers a best-scale check leaves out that the user may want to see: point dangers of a
//! smaller-scale cell lying under a larger-scale cell's coverage with no danger of the same
//! class near them in that larger-scale cell.
//!
//! Under [`Overlap::BestScale`](crate::Overlap::BestScale) the finer cell governs, so such a
//! danger does not count; but the coarser chart may know of a wreck or rock the finer one
//! charts elsewhere, or not at all. [`unmatched_dangers`] lists them for review.
//!
//! Only dangers that are a position are compared: point features (wrecks, rocks,
//! obstructions, piles, …) and each shallow sounding. A line or area danger of a coarser cell
//! under finer coverage is the same water charted in less detail and is not listed.

use encroute_grid::VesselProfile;
use encroute_s57::{Chart, Geometry, LonLat, ObjectClass};
use rayon::prelude::*;

use crate::dangers::classify;
use crate::error::{CheckError, CheckLength};
use crate::geometry::LegPath;
use crate::governing::Governing;
use crate::near::{near_leg, Candidate, Shape};
use crate::route::Route;

/// A point danger of a smaller-scale cell under a larger-scale cell's coverage with no danger
/// of the same class within the distance asked for in that cell.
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
    /// Where it is.
    pub position: LonLat,
    /// The larger-scale cell whose coverage holds it (the finest there).
    pub under: String,
}

/// Every point danger of a smaller-scale cell, for `vessel`, that lies under the coverage of
/// a larger-scale cell which has no danger of the same class within `distance_m` metres
/// (geodesic) of it. In chart, then danger-table order. Runs on rayon's pool.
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
    if !(distance_m.is_finite() && distance_m >= 0.0) {
        return Err(CheckError::InvalidLength {
            option: CheckLength::MatchDistance,
            value: distance_m,
        });
    }
    let governing = Governing::new(charts)?;
    let sets = classify(charts, vessel);
    // Every danger, as a candidate with its chart, cell and class.
    let mut pool: Vec<(usize, usize, ObjectClass, Candidate<'_>)> = Vec::new();
    // Point dangers under finer coverage: (chart, feature, why, position, finer chart, cell).
    let mut probes = Vec::new();
    for (k, (&chart, set)) in charts.iter().zip(&sets).enumerate() {
        for d in set.dangers() {
            let Some(f) = chart.features.get(d.feature) else {
                continue;
            };
            let (shape, point) = match (d.point, &f.geometry) {
                (Some(p), _) => (Shape::Point(p), Some(p)),
                (None, Geometry::Point(p)) => (Shape::Geometry(&f.geometry), Some(*p)),
                (None, g) => (Shape::Geometry(g), None),
            };
            pool.push((
                k,
                f.cell,
                f.objl,
                Candidate {
                    shape,
                    bbox: d.bbox.map(|b| b.to_array()),
                    mask: Vec::new(),
                },
            ));
            let Some(p) = point.filter(|p| p.lon.is_finite() && p.lat.is_finite()) else {
                continue;
            };
            if let Some((kc, c)) = governing.at(p) {
                if governing.group(kc, c) < governing.group(k, f.cell) {
                    probes.push((k, d.feature, d.why.to_string(), p, kc, c));
                }
            }
        }
    }
    let out = probes
        .into_par_iter()
        .filter_map(|(k, feature, why, p, kc, c)| {
            let f = &charts[k].features[feature];
            let same: Vec<Candidate<'_>> = pool
                .iter()
                .filter(|(pk, pc, class, _)| (*pk, *pc, *class) == (kc, c, f.objl))
                .map(|(_, _, _, cand)| cand.clone())
                .collect();
            // A leg of no length at the danger: the engine measures from the point.
            let route = Route::through([p, p]).ok()?;
            let leg = route.legs().next()?;
            let path = LegPath::new(&leg).ok()?;
            if !near_leg(&path, &same, distance_m).is_empty() {
                return None;
            }
            Some(UnmatchedDanger {
                chart: k,
                feature,
                class: f.objl,
                rcid: f.rcid,
                cell: charts[k]
                    .cells
                    .get(f.cell)
                    .map(|c| c.name.clone())
                    .unwrap_or_default(),
                why,
                position: p,
                under: charts[kc].cells[c].name.clone(),
            })
        })
        .collect();
    Ok(out)
}
