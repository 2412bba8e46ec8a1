//! The zone of confidence of every cell: the worst CATZOC of the M_QUAL areas that touch its
//! square among those of the chart cells that govern it, D/U where none does
//! ([`crate::zoc`]). Only built when the vessel keeps the zone-of-confidence margin.

use encroute_s57::{AttributeCode, Geometry, ObjectClass};
use rayon::prelude::*;

use super::reach::Reach;
use super::runs::touching;
use super::sources::Job;
use crate::dangers::DangerShape;
use crate::zoc::ZocLevel;

/// The level (1–4) of every cell, row-major.
pub(super) fn levels(job: &Job<'_>, reach: &Reach, coarsest: &[u16]) -> Vec<u8> {
    let (w, h) = job.size();
    let mut runs: Vec<(u32, u32, u32, u8, u16)> = job
        .charts
        .par_iter()
        .enumerate()
        .flat_map_iter(|(k, chart)| {
            chart
                .features
                .iter()
                .filter(|f| f.objl == ObjectClass::M_QUAL)
                .filter(|f| matches!(f.geometry, Geometry::Area(_)))
                .filter(|f| reach.meets(f.geometry.bbox().as_ref()))
                .filter_map(move |f| {
                    let catzoc = f.attr_list(AttributeCode::CATZOC).first().copied();
                    Some((k, f, catzoc.and_then(ZocLevel::of_catzoc)?))
                })
        })
        .flat_map_iter(|(k, f, level)| {
            let group = job.group_of(k, f);
            let mut out = Vec::new();
            let shape = DangerShape::Geometry(&f.geometry);
            touching(job.frame(), w, h, &shape, &mut |row, c0, c1| {
                out.push((row, c0, c1, level as u8, group))
            });
            out
        })
        .collect();
    runs.par_sort_unstable_by_key(|r| r.0);
    let wu = w as usize;
    let mut out = vec![0u8; coarsest.len()];
    out.par_chunks_mut(wu.max(1))
        .enumerate()
        .for_each(|(r, row)| {
            let first = runs.partition_point(|x| (x.0 as usize) < r);
            let own = &coarsest[r * wu..(r + 1) * wu];
            for &(_, c0, c1, level, group) in runs[first..].iter().take_while(|x| x.0 as usize == r)
            {
                let span = c0 as usize..c1 as usize + 1;
                for (v, &o) in row[span.clone()].iter_mut().zip(&own[span]) {
                    if group <= o {
                        *v = (*v).max(level);
                    }
                }
            }
            for v in row.iter_mut().filter(|v| **v == 0) {
                *v = ZocLevel::DOrU as u8;
            }
        });
    out
}
