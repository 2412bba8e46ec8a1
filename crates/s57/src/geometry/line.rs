//! Line features (PRIM 2): edges chained in FSPT order.

use super::ring::Pt;
use super::{edge, GeometryIssue, Scale};
use crate::error::FieldTag;
use crate::model::{Geometry, LonLat, Severity};
use crate::records::{CellRecords, FeatureRecord, VectorKey, RCNM_EDGE};

/// Assembles a line feature: each FSPT edge walked in its orientation; an edge that begins at
/// the node (by identity) where the previous one ended continues the chain, anything else
/// starts a new chain. `current` is working memory for the chain being built (cleared here).
pub(crate) fn assemble(
    cell: &CellRecords,
    feature: &FeatureRecord,
    scale: Scale,
    current: &mut Vec<Pt>,
    issues: &mut Vec<GeometryIssue>,
) -> Geometry {
    let mut chains: Vec<Vec<LonLat>> = Vec::new();
    let mut short = 0usize;
    // A finished chain goes out in degrees; one of fewer than two positions is left out.
    let mut finish = |current: &mut Vec<Pt>| {
        if current.len() >= 2 {
            chains.push(current.iter().map(|&p| scale.lonlat(p)).collect());
        } else {
            short += 1;
        }
        current.clear();
    };
    current.clear();
    let mut current_end: Option<VectorKey> = None;
    for sp in &feature.fspt {
        if sp.target.0 != RCNM_EDGE {
            issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: FieldTag(*b"FSPT"),
                message: format!(
                    "line feature points to RCNM {} RCID {}, which is not an edge; pointer skipped",
                    sp.target.0, sp.target.1
                ),
            });
            continue;
        }
        let Some(e) = edge::resolve(
            cell,
            sp.target.1,
            sp.ornt,
            sp.usag,
            FieldTag(*b"FSPT"),
            issues,
        ) else {
            continue;
        };
        let joins = !current.is_empty() && e.begin.is_some() && e.begin == current_end;
        if !joins && !current.is_empty() {
            finish(current);
        }
        // When joining, the chain already ends with this edge's begin node.
        e.push_points(current, joins);
        current_end = e.end;
    }
    if !current.is_empty() {
        finish(current);
    }
    if short > 0 {
        issues.push(GeometryIssue {
            severity: Severity::Warning,
            field: FieldTag(*b"FSPT"),
            message: format!("{short} chain(s) of fewer than two positions left out of the line"),
        });
    }
    if chains.is_empty() {
        return Geometry::None;
    }
    Geometry::Line(chains)
}
