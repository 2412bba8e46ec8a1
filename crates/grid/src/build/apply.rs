//! Runs and coverage applied to the cells, and the hazard clearance.

use rayon::prelude::*;

use super::runs::Runs;
use crate::cause::BlockCause;
use crate::clearance;
use crate::comfort::comfort_factor;
use crate::coverage::OUTSIDE;
use crate::region::Layout;
use crate::vessel::VesselProfile;

/// One value per cell, row-major: 0 = free, k = blocked for reason `k − 1`. A cell whose
/// group is [`OUTSIDE`] gets `outside`; a run applies where its group is at most the cell's
/// (`coarsest`) and, for a danger of some zones of confidence only, where the cell's zone
/// (`zoc`, [`crate::zoc`]) is at its level or worse; a cell keeps the lowest reason that
/// applies.
pub(super) fn cells(
    runs: &Runs,
    groups: &[u16],
    zoc: Option<&[u8]>,
    w: u32,
    outside: u32,
) -> Vec<u32> {
    let wu = w as usize;
    let mut cells = vec![0u32; groups.len()];
    cells
        .par_chunks_mut(wu)
        .zip(groups.par_chunks(wu))
        .enumerate()
        .for_each(|(r, (row, own))| {
            for (v, &o) in row.iter_mut().zip(own) {
                if o == OUTSIDE {
                    *v = outside;
                }
            }
            let zones = zoc.and_then(|z| z.get(r * wu..(r + 1) * wu));
            for run in runs.row(r) {
                let span = run.c0 as usize..=run.c1 as usize;
                for (c, (v, &o)) in span
                    .clone()
                    .zip(row[span.clone()].iter_mut().zip(&own[span]))
                {
                    let zone_ok = run.zoc == 0 || zones.is_some_and(|z| z[c] >= run.zoc);
                    if run.group <= o && zone_ok && (*v == 0 || run.reason < *v) {
                        *v = run.reason;
                    }
                }
            }
        });
    cells
}

/// The comfort factor of every free cell ([`crate::comfort`]) multiplied into `factors`
/// (created when `None`).
pub(super) fn comfort(
    cells: &[u32],
    factors: &mut Option<Vec<f32>>,
    vessel: &VesselProfile,
    lay: &Layout,
) {
    let (wu, h) = (lay.width as usize, lay.height as usize);
    let (cw, ch) = lay.min_cell_m;
    let dist = clearance::distances_within(cells, wu, h, cw, ch, vessel.comfort);
    let m = vessel.comfort as f32;
    let out = factors.get_or_insert_with(|| vec![1.0; cells.len()]);
    out.par_iter_mut()
        .zip(dist.par_iter())
        .zip(cells.par_iter())
        .for_each(|((f, &d), &c)| {
            if c == 0 {
                *f *= comfort_factor(d, m);
            }
        });
}

/// Blocks every free cell within the vessel's hazard clearance of a blocked one, with a
/// [`BlockCause::Clearance`] of each reason that keeps a cell clear.
pub(super) fn dilate(
    cells: &mut [u32],
    reasons: &mut Vec<BlockCause>,
    vessel: &VesselProfile,
    lay: &Layout,
) {
    let (wu, h) = (lay.width as usize, lay.height as usize);
    let (cw, ch) = lay.min_cell_m;
    let radius = vessel.clearance * lay.max_scale;
    let near = clearance::nearest_within(cells, wu, h, cw, ch, radius);
    let mut used = vec![false; reasons.len() + 1];
    for (&n, &c) in near.iter().zip(cells.iter()) {
        if c == 0 && n != 0 {
            if let Some(u) = used.get_mut(n as usize) {
                *u = true;
            }
        }
    }
    let mut variant = vec![0u32; reasons.len() + 1];
    for (k, &u) in used.iter().enumerate() {
        if u {
            let v = BlockCause::Clearance {
                metres: vessel.clearance,
                of: Box::new(reasons[k - 1].clone()),
            };
            reasons.push(v);
            variant[k] = reasons.len() as u32;
        }
    }
    cells
        .par_iter_mut()
        .zip(near.par_iter())
        .for_each(|(c, &n)| {
            if *c == 0 && n != 0 {
                *c = variant.get(n as usize).copied().unwrap_or(n);
            }
        });
}
