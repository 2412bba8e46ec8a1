//! Line features (PRIM 2): edges chained in FSPT order.

use super::ring::Pt;
use super::{edge, GeometryIssue, Scale};
use crate::model::{Geometry, LonLat, Severity};
use crate::records::{CellRecords, FeatureRecord, VectorKey, RCNM_EDGE};

/// Assembles a line feature: each FSPT edge walked in its orientation; an edge that begins at
/// the node (by identity) where the previous one ended continues the chain, anything else
/// starts a new chain.
pub(crate) fn assemble(
    cell: &CellRecords,
    feature: &FeatureRecord,
    scale: Scale,
    issues: &mut Vec<GeometryIssue>,
) -> Geometry {
    let mut chains: Vec<Vec<Pt>> = Vec::new();
    let mut current: Vec<Pt> = Vec::new();
    let mut current_end: Option<VectorKey> = None;
    for sp in &feature.fspt {
        if sp.target.0 != RCNM_EDGE {
            issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: "FSPT",
                message: format!(
                    "line feature points to RCNM {} RCID {}, which is not an edge; pointer skipped",
                    sp.target.0, sp.target.1
                ),
            });
            continue;
        }
        let Some(e) = edge::resolve(cell, sp.target.1, sp.ornt, sp.usag, "FSPT", issues) else {
            continue;
        };
        let joins = !current.is_empty() && e.begin.is_some() && e.begin == current_end;
        if !joins && !current.is_empty() {
            chains.push(std::mem::take(&mut current));
        }
        // When joining, the chain already ends with this edge's begin node.
        e.push_points(&mut current, joins);
        current_end = e.end;
    }
    if !current.is_empty() {
        chains.push(current);
    }
    let before = chains.len();
    chains.retain(|c| c.len() >= 2);
    if chains.len() < before {
        issues.push(GeometryIssue {
            severity: Severity::Warning,
            field: "FSPT",
            message: format!(
                "{} chain(s) of fewer than two positions left out of the line",
                before - chains.len()
            ),
        });
    }
    if chains.is_empty() {
        return Geometry::None;
    }
    Geometry::Line(
        chains
            .iter()
            .map(|c| c.iter().map(|&p| scale.lonlat(p)).collect::<Vec<LonLat>>())
            .collect(),
    )
}
