//! The rules' cost factor of every cell of a conservative build: the areas the vessel's area
//! policy prices ([`crate::policy`]) and the comfort distance ([`crate::comfort`]).

use encroute_s57::{Chart, Feature};
use rayon::prelude::*;

use super::reach::Reach;
use super::runs::touching;
use super::sources::Job;
use crate::dangers::DangerShape;
use crate::policy::{combine, priced, Decision};
use crate::vessel::VesselProfile;

/// One priced feature's run of cells.
struct PricedRun {
    row: u32,
    c0: u32,
    c1: u32,
    factor: f32,
    group: u16,
}

/// The factor of every cell from the priced areas, `None` when none meets the grid. An area
/// of group g applies where `g <= coarsest` (the rule of the dangers), a cell takes
/// [`combine`] of the factors that apply.
pub(super) fn areas(
    job: &Job<'_>,
    vessel: &VesselProfile,
    reach: &Reach,
    coarsest: &[u16],
) -> Option<Vec<f32>> {
    let priced = priced_features(job.charts, vessel, reach);
    if priced.is_empty() {
        return None;
    }
    let (w, h) = job.size();
    let mut runs: Vec<PricedRun> = priced
        .par_iter()
        .flat_map_iter(|&(chart, f, factor)| {
            let group = job.group_of(chart, f);
            let mut out = Vec::new();
            let shape = DangerShape::Geometry(&f.geometry);
            touching(job.frame(), w, h, &shape, &mut |row, c0, c1| {
                out.push(PricedRun {
                    row,
                    c0,
                    c1,
                    factor,
                    group,
                })
            });
            out
        })
        .collect();
    if runs.is_empty() {
        return None;
    }
    runs.par_sort_unstable_by_key(|r| r.row);
    Some(apply(&runs, coarsest, w as usize))
}

/// The lines and areas of the charts that the policy prices and that may meet the grid.
fn priced_features<'a>(
    charts: &[&'a Chart],
    vessel: &VesselProfile,
    reach: &Reach,
) -> Vec<(usize, &'a Feature, f32)> {
    charts
        .iter()
        .enumerate()
        .flat_map(|(k, c)| c.features.iter().map(move |f| (k, f)))
        .filter(|(_, f)| priced(f.prim) && reach.meets(f.geometry.bbox().as_ref()))
        .filter_map(|(k, f)| match vessel.areas.decide(f) {
            Some(Decision::Factor(x)) => Some((k, f, x)),
            _ => None,
        })
        .collect()
}

/// Applies the runs row by row.
fn apply(runs: &[PricedRun], coarsest: &[u16], w: usize) -> Vec<f32> {
    let mut starts = vec![0usize];
    for (i, pair) in runs.windows(2).enumerate() {
        if pair[0].row != pair[1].row {
            starts.push(i + 1);
        }
    }
    starts.push(runs.len());
    let mut out = vec![1.0f32; coarsest.len()];
    let rows: Vec<(usize, &[PricedRun])> = starts
        .windows(2)
        .map(|s| (runs[s[0]].row as usize, &runs[s[0]..s[1]]))
        .collect();
    let mut chunks: Vec<(usize, &mut [f32])> = out.chunks_mut(w.max(1)).enumerate().collect();
    chunks.par_iter_mut().for_each(|(r, row)| {
        if let Ok(k) = rows.binary_search_by_key(r, |x| x.0) {
            apply_row(rows[k].1, &coarsest[*r * w..(*r + 1) * w], row);
        }
    });
    out
}

/// The factor of each cell of one row from the runs of that row.
fn apply_row(runs: &[PricedRun], own: &[u16], row: &mut [f32]) {
    let mut dear = vec![1.0f32; row.len()];
    let mut cheap = vec![1.0f32; row.len()];
    for run in runs {
        let span = run.c0 as usize..run.c1 as usize + 1;
        let cells = dear[span.clone()].iter_mut().zip(&mut cheap[span.clone()]);
        for ((d, ch), &o) in cells.zip(&own[span]) {
            if run.group <= o {
                *d = d.max(run.factor);
                *ch = ch.min(run.factor);
            }
        }
    }
    for ((v, &d), &ch) in row.iter_mut().zip(&dear).zip(&cheap) {
        *v = combine(&[d, ch]).unwrap_or(1.0);
    }
}
