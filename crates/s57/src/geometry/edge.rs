//! Edges (RCNM 130) resolved from their records: the two connected nodes, the interior
//! vertices, and the orientation the feature uses them in.

use super::ring::Pt;
use super::GeometryIssue;
use crate::error::FieldTag;
use crate::model::Severity;
use crate::records::{
    CellRecords, VectorKey, VectorRecord, RCNM_CONNECTED_NODE, RCNM_EDGE, RCNM_ISOLATED_NODE,
};

/// TOPI value of a beginning node.
const TOPI_BEGIN: u8 = 1;
/// TOPI value of an end node.
const TOPI_END: u8 = 2;
/// ORNT value of a reversed edge.
const ORNT_REVERSE: u8 = 2;

/// One edge as a feature uses it: begin and end already swapped when the pointer reverses it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Edge<'a> {
    /// The edge's RCID.
    pub rcid: u32,
    /// The node the feature enters the edge at (after orientation), if the edge names one.
    pub begin: Option<VectorKey>,
    /// The node the feature leaves the edge at (after orientation).
    pub end: Option<VectorKey>,
    /// The position of `begin`, if its record was found.
    pub begin_pt: Option<Pt>,
    /// The position of `end`, if its record was found.
    pub end_pt: Option<Pt>,
    /// The interior vertices (SG2D `[YCOO, XCOO]`) in stored order.
    interior: &'a [[i32; 2]],
    /// True when the interior is walked from its last stored vertex to its first.
    reversed: bool,
    /// USAG of the pointer that referenced the edge.
    pub usag: u8,
}

impl<'a> Edge<'a> {
    /// The same edge walked the other way.
    pub fn flipped(self) -> Self {
        Self {
            begin: self.end,
            end: self.begin,
            begin_pt: self.end_pt,
            end_pt: self.begin_pt,
            reversed: !self.reversed,
            ..self
        }
    }

    /// Number of positions [`Edge::push_points`] appends at most.
    pub fn len_hint(&self) -> usize {
        self.interior.len() + 2
    }

    /// Appends the edge's positions in walking order: begin node (unless `skip_begin`), the
    /// interior vertices, end node. A node whose record is missing contributes nothing.
    pub fn push_points(&self, out: &mut Vec<Pt>, skip_begin: bool) {
        out.reserve(self.len_hint());
        if !skip_begin {
            out.extend(self.begin_pt);
        }
        if self.reversed {
            out.extend(self.interior.iter().rev().map(|&c| Pt::from_sg2d(c)));
        } else {
            out.extend(self.interior.iter().map(|&c| Pt::from_sg2d(c)));
        }
        out.extend(self.end_pt);
    }
}

/// Resolves the edge `rcid` as referenced with orientation `ornt` and usage `usag`.
/// Returns `None` (with an issue) when the record is missing; missing nodes are reported and
/// left out.
pub(crate) fn resolve<'a>(
    cell: &'a CellRecords,
    rcid: u32,
    ornt: u8,
    usag: u8,
    field: FieldTag,
    issues: &mut Vec<GeometryIssue>,
) -> Option<Edge<'a>> {
    let Some(rec) = cell.vectors.get(&(RCNM_EDGE, rcid)) else {
        issues.push(GeometryIssue {
            severity: Severity::Error,
            field,
            message: format!("edge RCID {rcid} is referenced but not in the cell; edge skipped"),
        });
        return None;
    };
    let (begin, end) = end_nodes(rec);
    if begin.is_none() || end.is_none() {
        issues.push(GeometryIssue {
            severity: Severity::Error,
            field: FieldTag(*b"VRPT"),
            message: format!(
                "edge RCID {rcid} does not name both its begin and end nodes ({} node pointers)",
                rec.pointers.len()
            ),
        });
    }
    if !matches!(ornt, 1 | ORNT_REVERSE | 255) {
        issues.push(GeometryIssue {
            severity: Severity::Warning,
            field,
            message: format!("edge RCID {rcid} has orientation ORNT {ornt}; used forward"),
        });
    }
    let begin_pt = begin.and_then(|k| node_point(cell, k, rcid, issues));
    let end_pt = end.and_then(|k| node_point(cell, k, rcid, issues));
    let edge = Edge {
        rcid,
        begin,
        end,
        begin_pt,
        end_pt,
        interior: &rec.coords,
        reversed: false,
        usag,
    };
    Some(if ornt == ORNT_REVERSE {
        edge.flipped()
    } else {
        edge
    })
}

/// The begin and end node keys of an edge record: the node pointers with TOPI 1 and 2; when
/// TOPI is missing or null, the first node pointer begins the edge and the second ends it.
fn end_nodes(rec: &VectorRecord) -> (Option<VectorKey>, Option<VectorKey>) {
    let is_node = |k: &VectorKey| matches!(k.0, RCNM_CONNECTED_NODE | RCNM_ISOLATED_NODE);
    let nodes = || {
        rec.pointers
            .iter()
            .enumerate()
            .filter(|(_, p)| is_node(&p.target))
    };
    let by_topi = |topi: u8| nodes().find(|(_, p)| p.topi == topi).map(|(i, _)| i);
    let (b, e) = match (by_topi(TOPI_BEGIN), by_topi(TOPI_END)) {
        (Some(b), Some(e)) => (Some(b), Some(e)),
        (Some(b), None) => (Some(b), nodes().map(|(i, _)| i).find(|&i| i != b)),
        (None, Some(e)) => (nodes().map(|(i, _)| i).find(|&i| i != e), Some(e)),
        (None, None) => {
            let mut it = nodes().map(|(i, _)| i);
            (it.next(), it.next())
        }
    };
    let key = |i: Option<usize>| i.and_then(|i| rec.pointers.get(i)).map(|p| p.target);
    (key(b), key(e))
}

/// The position of a node record (its first SG2D pair, else its first SG3D triple).
fn node_point(
    cell: &CellRecords,
    key: VectorKey,
    edge: u32,
    issues: &mut Vec<GeometryIssue>,
) -> Option<Pt> {
    let pt = cell.vectors.get(&key).and_then(|n| {
        n.coords
            .first()
            .map(|&c| Pt::from_sg2d(c))
            .or_else(|| n.coords3d.first().map(|c| Pt::from_sg2d([c[0], c[1]])))
    });
    if pt.is_none() {
        issues.push(GeometryIssue {
            severity: Severity::Error,
            field: FieldTag(*b"VRPT"),
            message: format!(
                "node RCNM {} RCID {} of edge RCID {edge} is missing or has no coordinates",
                key.0, key.1
            ),
        });
    }
    pt
}
