//! The charts' dangers for the vessel, as candidates of the near-features engine.
//!
//! The danger table is the grid's ([`encroute_grid::dangers`]): each chart is classified once
//! ([`DangerSet::of_chart`]), so the check and the grid agree on what is dangerous and why.
//! A depth that is a danger only in poorer zones of confidence (the ZOC margin) is masked by
//! the M_QUAL areas of its cell whose zone is better, as the grid applies it only in cells of
//! a poorer zone ([`Governing::better_zones`]).

use encroute_grid::{DangerSet, VesselProfile};
use encroute_s57::{Chart, Feature};
use rayon::prelude::*;

use crate::governing::Governing;
use crate::near::{Candidate, Hit, Shape};
use crate::report::DangerFinding;
use crate::Overlap;

/// What a danger candidate is: its chart and feature, and why it is dangerous.
#[derive(Debug, Clone)]
pub(crate) struct DangerRef<'a> {
    pub chart: usize,
    pub feature_index: usize,
    pub feature: &'a Feature,
    pub cell: String,
    pub why: String,
}

impl DangerRef<'_> {
    pub fn finding(&self, hit: &Hit) -> DangerFinding {
        DangerFinding {
            chart: self.chart,
            feature: self.feature_index,
            class: self.feature.objl,
            rcid: self.feature.rcid,
            cell: self.cell.clone(),
            why: self.why.clone(),
            distance_m: hit.distance_m,
            crossed: hit.crossed,
            side: hit.side,
            on_danger: hit.on_feature,
            on_leg: hit.on_leg,
            along_m: hit.along_m,
        }
    }
}

/// Every danger of the charts for the vessel, with the mask the overlap policy gives it.
pub(crate) fn candidates<'a>(
    charts: &'a [&'a Chart],
    sets: &'a [DangerSet],
    governing: &Governing<'a>,
    overlap: Overlap,
) -> (Vec<Candidate<'a>>, Vec<DangerRef<'a>>) {
    let per_chart: Vec<Vec<(Candidate<'a>, DangerRef<'a>)>> = charts
        .par_iter()
        .zip(sets)
        .enumerate()
        .map(|(k, (&chart, set))| {
            set.dangers()
                .iter()
                .filter_map(|d| {
                    let feature = chart.features.get(d.feature)?;
                    let shape = match d.point {
                        Some(p) => Shape::Point(p),
                        None => Shape::Geometry(&feature.geometry),
                    };
                    let mut mask = match (overlap, d.bbox) {
                        (Overlap::BestScale, Some(b)) => {
                            governing.finer_than(governing.group(k, feature.cell), &b.to_array())
                        }
                        _ => Vec::new(),
                    };
                    if let (level @ 1.., Some(b)) = (d.why.zoc_level(), d.bbox) {
                        mask.extend(governing.better_zones(
                            (k, feature.cell),
                            level,
                            &b.to_array(),
                        ));
                    }
                    let cell = chart
                        .cells
                        .get(feature.cell)
                        .map(|c| c.name.clone())
                        .unwrap_or_default();
                    Some((
                        Candidate {
                            shape,
                            bbox: d.bbox.map(|b| b.to_array()),
                            mask,
                        },
                        DangerRef {
                            chart: k,
                            feature_index: d.feature,
                            feature,
                            cell,
                            why: d.why.to_string(),
                        },
                    ))
                })
                .collect()
        })
        .collect();
    per_chart.into_iter().flatten().unzip()
}

/// Classifies every chart for the vessel, one rayon task per chart.
pub(crate) fn classify(charts: &[&Chart], vessel: &VesselProfile) -> Vec<DangerSet> {
    charts
        .par_iter()
        .map(|c| DangerSet::of_chart(c, vessel))
        .collect()
}
