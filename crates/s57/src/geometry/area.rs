//! Area features (PRIM 3): rings chained from edges by node identity, then classified into
//! exteriors and holes by nesting.
//!
//! # Ring building
//!
//! Every edge is walked in the orientation its pointer gives (ORNT 2 reverses it). A ring
//! starts at the first unused edge in FSPT order and continues from the node where the last
//! edge ended (the node record's identity, not its coordinates): with the next edge in FSPT
//! order if it begins there, else with any unused edge that begins there, else, as a last
//! resort reported as a warning, with an unused edge that *ends* there, walked against its
//! ORNT. The ring closes when it is back at its first node. Each step uses up one edge, so a
//! feature of `n` edges takes `O(n)` steps (per node, a list of its edges in FSPT order from
//! which used ones are unlinked as met). A ring that cannot be closed is reported as an error
//! naming its edges and the node where it broke, and is left out; the rings that close are
//! kept.
//!
//! Masked edges (MASK 1) are part of the boundary like any other: masking affects drawing only.
//!
//! # Classification
//!
//! S-57 lists the exterior ring first with USAG 1 (or 3, exterior truncated by the data limit)
//! and the holes with USAG 2, but producers are not always careful, so the decision is made
//! geometrically: rings are nested by exact point-in-ring tests on the stored integer
//! coordinates (after a bounding-box test; on a large ring, only the runs of segments whose
//! `y` range holds the point are read); a ring inside an even number of rings is an exterior,
//! inside an odd number a hole of the smallest ring that contains it. Several exteriors make
//! several polygons. Where the geometry contradicts USAG (a USAG 2 ring inside no exterior,
//! kept as an exterior; a USAG 1/3 ring inside an exterior, used as a hole) a warning is
//! reported. Orientation then follows RFC 7946: exteriors counter-clockwise, holes clockwise,
//! every ring closed.

use std::collections::HashMap;
use std::mem;

use super::edge::{self, Edge};
use super::ring::{ring_inside, signed_area2, IBox, Pt, RingIndex};
use super::{GeometryIssue, Scale};
use crate::error::FieldTag;
use crate::model::{Geometry, LonLat, Polygon, Severity};
use crate::records::{BuildKeyHasher, CellRecords, FeatureRecord, VectorKey, RCNM_EDGE, RCNM_FACE};

/// USAG of an interior ring.
const USAG_INTERIOR: u8 = 2;
/// USAG of an exterior ring and of an exterior ring truncated by the data limit.
const USAG_EXTERIOR: [u8; 2] = [1, 3];

/// A closed ring in stored integer coordinates.
#[derive(Debug)]
struct Ring {
    pts: Vec<Pt>,
    area2: i128,
    bbox: IBox,
    /// USAG of the ring's first edge.
    usag: u8,
    /// RCID of the ring's first edge, to name the ring in issues.
    first_edge: u32,
}

/// No edge: the end of a list in [`Adjacency`].
const NONE: u32 = u32::MAX;

/// The edges of a feature by the node they begin (or end) at, as singly linked lists in
/// FSPT order: `head[node]` is the first edge not yet known to be used, `next[i]` the edge
/// after `i`. Used entries are unlinked from the head as met, so every entry is looked at a
/// bounded number of times over the whole feature.
#[derive(Debug, Default)]
struct Adjacency {
    head: HashMap<VectorKey, u32, BuildKeyHasher>,
    next: Vec<u32>,
}

impl Adjacency {
    /// Links edge `i` in front of the list of `node` (edges are added last to first).
    fn push_front(&mut self, node: VectorKey, i: u32) {
        let after = self.head.insert(node, i).unwrap_or(NONE);
        if let Some(slot) = self.next.get_mut(i as usize) {
            *slot = after;
        }
    }

    /// Empties the lists for a feature of `n` edges, keeping the memory unless a much
    /// larger feature left it (clearing a hash table costs its capacity).
    fn reset(&mut self, n: usize) {
        if self.head.capacity() > 4 * n + 64 {
            self.head = HashMap::default();
        }
        self.head.clear();
        self.next.clear();
        self.next.resize(n, NONE);
    }

    /// The first unused edge at `node`.
    fn next_unused(&mut self, node: Option<VectorKey>, used: &[bool]) -> Option<usize> {
        let slot = self.head.get_mut(&node?)?;
        while *slot != NONE {
            let j = *slot as usize;
            if !used.get(j).copied().unwrap_or(true) {
                return Some(j);
            }
            *slot = self.next.get(j).copied().unwrap_or(NONE);
        }
        None
    }
}

/// Working memory of area assembly, kept from one feature to the next by
/// [`super::Assembler`] (every buffer is cleared before use).
#[derive(Debug, Default)]
pub(crate) struct Scratch<'a> {
    /// The feature's edges in FSPT order.
    edges: Vec<Edge<'a>>,
    used: Vec<bool>,
    by_begin: Adjacency,
    by_end: Adjacency,
    /// The walk of the ring being built, and the part prepended to an open one.
    walk: Vec<(usize, bool)>,
    back: Vec<(usize, bool)>,
    rings: Vec<Ring>,
    /// Position buffers of the rings of earlier features, for reuse.
    spare_pts: Vec<Vec<Pt>>,
    /// Ring nesting: rings by decreasing area, parent and depth of each, rings placed.
    order: Vec<usize>,
    parent: Vec<Option<usize>>,
    depth: Vec<usize>,
    placed: Vec<usize>,
    polygon_of: Vec<Option<usize>>,
    /// Point-in-ring indexes, reused; `index_of[k]` names ring `k`'s, if it has one.
    indexes: Vec<RingIndex>,
    index_of: Vec<Option<usize>>,
}

/// Assembles an area feature; see the module documentation.
pub(crate) fn assemble<'a>(
    cell: &'a CellRecords,
    feature: &FeatureRecord,
    scale: Scale,
    scratch: &mut Scratch<'a>,
    issues: &mut Vec<GeometryIssue>,
) -> Geometry {
    collect_edges(cell, feature, &mut scratch.edges, issues);
    build_rings(scratch, issues);
    let polygons = classify(scratch, scale, issues);
    // Hand the rings' position buffers back for the next feature.
    let Scratch {
        rings, spare_pts, ..
    } = scratch;
    spare_pts.extend(rings.drain(..).map(|mut r| {
        r.pts.clear();
        r.pts
    }));
    if polygons.is_empty() {
        Geometry::None
    } else {
        Geometry::Area(polygons)
    }
}

/// The feature's edges in FSPT order, faces expanded to their edges; edges that lack a node
/// cannot be chained and are left out (already reported by [`edge::resolve`]).
fn collect_edges<'a>(
    cell: &'a CellRecords,
    feature: &FeatureRecord,
    edges: &mut Vec<Edge<'a>>,
    issues: &mut Vec<GeometryIssue>,
) {
    edges.clear();
    edges.reserve(feature.fspt.len());
    let mut push = |e: Option<Edge<'a>>| {
        if let Some(e) = e.filter(|e| e.begin.is_some() && e.end.is_some()) {
            edges.push(e);
        }
    };
    for sp in &feature.fspt {
        match sp.target.0 {
            RCNM_EDGE => push(edge::resolve(
                cell,
                sp.target.1,
                sp.ornt,
                sp.usag,
                FieldTag(*b"FSPT"),
                issues,
            )),
            RCNM_FACE => match cell.vectors.get(&sp.target) {
                Some(face) => {
                    for vp in face.pointers.iter().filter(|p| p.target.0 == RCNM_EDGE) {
                        push(edge::resolve(
                            cell,
                            vp.target.1,
                            vp.ornt,
                            vp.usag,
                            FieldTag(*b"VRPT"),
                            issues,
                        ));
                    }
                }
                None => issues.push(GeometryIssue {
                    severity: Severity::Error,
                    field: FieldTag(*b"FSPT"),
                    message: format!(
                        "face RCID {} is referenced but not in the cell; face skipped",
                        sp.target.1
                    ),
                }),
            },
            other => issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: FieldTag(*b"FSPT"),
                message: format!(
                    "area feature points to RCNM {other} RCID {}, which is neither an edge nor a \
                     face; pointer skipped",
                    sp.target.1
                ),
            }),
        }
    }
}

/// Chains the edges of `scratch.edges` into closed rings (`scratch.rings`) by node identity.
fn build_rings(scratch: &mut Scratch<'_>, issues: &mut Vec<GeometryIssue>) {
    let Scratch {
        edges,
        used,
        by_begin,
        by_end,
        walk,
        back,
        rings,
        spare_pts,
        ..
    } = scratch;
    let edges: &[Edge<'_>] = edges;
    let n = edges.len();
    rings.clear();
    if u32::try_from(n).is_err() {
        // More edges than a list index holds (far beyond any real feature): no rings.
        return;
    }
    by_begin.reset(n);
    by_end.reset(n);
    // Linked last to first, so each list runs in FSPT order.
    for (i, e) in edges.iter().enumerate().rev() {
        if let (Some(b), Some(en)) = (e.begin, e.end) {
            // cannot truncate: n fits in u32 (checked above).
            by_begin.push_front(b, i as u32);
            by_end.push_front(en, i as u32);
        }
    }
    used.clear();
    used.resize(n, false);
    // The ring being built: the edges walked, each as (index, walked against its ORNT).
    for (start, first) in edges.iter().enumerate() {
        if used.get(start).copied().unwrap_or(true) {
            continue;
        }
        mark(used, start);
        walk.clear();
        walk.push((start, false));
        let start_node = first.begin;
        let mut cur = first.end;
        let mut last = start;
        // Each step marks one more edge used, so this ends within n steps.
        while cur != start_node {
            let in_order = edges
                .get(last + 1)
                .filter(|e| e.begin == cur && !used.get(last + 1).copied().unwrap_or(true))
                .map(|_| (last + 1, false));
            let pick = in_order
                .or_else(|| by_begin.next_unused(cur, used).map(|j| (j, false)))
                .or_else(|| by_end.next_unused(cur, used).map(|j| (j, true)));
            let Some((j, flip)) = pick else { break };
            let Some(next) = edges.get(j) else { break };
            mark(used, j);
            walk.push((j, flip));
            cur = if flip { next.begin } else { next.end };
            last = j;
        }
        if cur != start_node {
            // Open chain: take in what continues it backwards too, so the report names the
            // whole open chain once (and so a chain that closes that way is still a ring).
            let mut head = start_node;
            back.clear();
            while head != cur {
                let pick = by_end
                    .next_unused(head, used)
                    .map(|j| (j, false))
                    .or_else(|| by_begin.next_unused(head, used).map(|j| (j, true)));
                let Some((j, flip)) = pick else { break };
                let Some(prev) = edges.get(j) else { break };
                mark(used, j);
                back.push((j, flip));
                head = if flip { prev.end } else { prev.begin };
            }
            back.reverse();
            back.extend_from_slice(walk);
            mem::swap(walk, back);
            if head != cur {
                let ids: Vec<u32> = walk
                    .iter()
                    .filter_map(|&(j, _)| edges.get(j))
                    .map(|e| e.rcid)
                    .collect();
                issues.push(GeometryIssue {
                    severity: Severity::Error,
                    field: FieldTag(*b"FSPT"),
                    message: format!(
                        "ring of edges RCID {} does not close: it runs from node {} to node {} \
                         and no unused edge continues it; ring left out",
                        join_ids(&ids),
                        node_name(head),
                        node_name(cur),
                    ),
                });
                continue;
            }
        }
        for &(j, flip) in walk.iter() {
            if flip {
                if let Some(e) = edges.get(j) {
                    issues.push(GeometryIssue {
                        severity: Severity::Warning,
                        field: FieldTag(*b"FSPT"),
                        message: format!(
                            "edge RCID {} is walked against its orientation (ORNT) to close a ring",
                            e.rcid
                        ),
                    });
                }
            }
        }
        let pts = spare_pts.pop().unwrap_or_default();
        if let Some(ring) = finish_ring(edges, walk, pts, issues) {
            rings.push(ring);
        }
    }
}

fn mark(used: &mut [bool], i: usize) {
    if let Some(u) = used.get_mut(i) {
        *u = true;
    }
}

/// The positions of a closed walk, closed exactly; `None` (reported) when under 4 positions.
fn finish_ring(
    edges: &[Edge<'_>],
    walk: &[(usize, bool)],
    mut pts: Vec<Pt>,
    issues: &mut Vec<GeometryIssue>,
) -> Option<Ring> {
    let oriented = || {
        walk.iter()
            .filter_map(|&(j, flip)| edges.get(j).map(|&e| if flip { e.flipped() } else { e }))
    };
    let first = oriented().next()?;
    pts.clear();
    pts.reserve(oriented().map(|e| e.len_hint()).sum());
    for (i, e) in oriented().enumerate() {
        e.push_points(&mut pts, i > 0);
    }
    if let (Some(&a), Some(&b)) = (pts.first(), pts.last()) {
        if a != b {
            pts.push(a);
        }
    }
    let Some(bbox) = IBox::of(&pts).filter(|_| pts.len() >= 4) else {
        let ids: Vec<u32> = oriented().map(|e| e.rcid).collect();
        issues.push(GeometryIssue {
            severity: Severity::Warning,
            field: FieldTag(*b"FSPT"),
            message: format!(
                "ring of edges RCID {} has fewer than 4 positions; ring left out",
                join_ids(&ids)
            ),
        });
        return None;
    };
    Some(Ring {
        area2: signed_area2(&pts),
        pts,
        bbox,
        usag: first.usag,
        first_edge: first.rcid,
    })
}

/// Nests the rings and builds the polygons, oriented per RFC 7946.
fn classify(
    scratch: &mut Scratch<'_>,
    scale: Scale,
    issues: &mut Vec<GeometryIssue>,
) -> Vec<Polygon> {
    let Scratch {
        rings,
        order,
        parent,
        depth,
        placed,
        polygon_of,
        indexes,
        index_of,
        ..
    } = scratch;
    let rings: &[Ring] = rings;
    let r = rings.len();
    // Largest first; equal areas in discovery order.
    order.clear();
    order.extend(0..r);
    order.sort_unstable_by(|&a, &b| {
        let (aa, ab) = (area_of(rings, a), area_of(rings, b));
        ab.cmp(&aa).then(a.cmp(&b))
    });
    parent.clear();
    parent.resize(r, None);
    depth.clear();
    depth.resize(r, 0);
    placed.clear();
    // A large ring tested as a parent (the exterior of a depth area with hundreds of
    // islands) gets an index of its runs of segments, so each test reads few segments.
    index_of.clear();
    index_of.resize(r, None);
    let mut built = 0usize;
    for &k in order.iter() {
        let Some(ring) = rings.get(k) else { continue };
        // Placed rings are at least as large; the last one that contains `ring` is the
        // smallest, i.e. its immediate parent.
        let par = placed.iter().rev().copied().find(|&c| {
            let Some(outer) = rings.get(c) else {
                return false;
            };
            if !outer.bbox.contains(&ring.bbox) {
                return false;
            }
            let Some(slot) = index_of.get_mut(c) else {
                return false;
            };
            if slot.is_none() && outer.pts.len() >= RingIndex::MIN_POINTS {
                if built == indexes.len() {
                    indexes.push(RingIndex::default());
                }
                if indexes.get_mut(built).is_some_and(|i| i.build(&outer.pts)) {
                    *slot = Some(built);
                    built += 1;
                }
            }
            let index = slot.and_then(|i| indexes.get(i));
            ring_inside(&ring.pts, &outer.pts, index)
        });
        if let Some(p) = par {
            let d = depth.get(p).copied().unwrap_or(0) + 1;
            if let (Some(slot), Some(dslot)) = (parent.get_mut(k), depth.get_mut(k)) {
                *slot = Some(p);
                *dslot = d;
            }
        }
        placed.push(k);
    }

    let mut polygons: Vec<Polygon> = Vec::new();
    polygon_of.clear();
    polygon_of.resize(r, None);
    // Exteriors first, in discovery order, so every hole finds its polygon.
    for (k, ring) in rings.iter().enumerate() {
        let d = depth.get(k).copied().unwrap_or(0);
        if d % 2 != 0 {
            continue;
        }
        if ring.usag == USAG_INTERIOR {
            issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: FieldTag(*b"FSPT"),
                message: format!(
                    "interior ring (USAG 2) starting at edge RCID {} is inside no exterior \
                     ring; kept as an exterior ring",
                    ring.first_edge
                ),
            });
        }
        if let Some(slot) = polygon_of.get_mut(k) {
            *slot = Some(polygons.len());
        }
        polygons.push(Polygon {
            exterior: to_lonlat(&ring.pts, ring.area2 < 0, scale),
            holes: Vec::new(),
        });
    }
    for (k, ring) in rings.iter().enumerate() {
        let d = depth.get(k).copied().unwrap_or(0);
        if d % 2 == 0 {
            continue;
        }
        if USAG_EXTERIOR.contains(&ring.usag) {
            issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: FieldTag(*b"FSPT"),
                message: format!(
                    "exterior ring (USAG {}) starting at edge RCID {} lies inside another \
                     exterior ring; used as a hole",
                    ring.usag, ring.first_edge
                ),
            });
        }
        let poly = parent
            .get(k)
            .copied()
            .flatten()
            .and_then(|p| polygon_of.get(p).copied().flatten());
        if let Some(poly) = poly.and_then(|i| polygons.get_mut(i)) {
            poly.holes.push(to_lonlat(&ring.pts, ring.area2 > 0, scale));
        }
    }
    polygons
}

fn area_of(rings: &[Ring], k: usize) -> u128 {
    rings.get(k).map_or(0, |r| r.area2.unsigned_abs())
}

/// The ring in degrees, reversed when `reverse`.
fn to_lonlat(pts: &[Pt], reverse: bool, scale: Scale) -> Vec<LonLat> {
    if reverse {
        pts.iter().rev().map(|&p| scale.lonlat(p)).collect()
    } else {
        pts.iter().map(|&p| scale.lonlat(p)).collect()
    }
}

fn join_ids(ids: &[u32]) -> String {
    let shown: Vec<String> = ids.iter().take(20).map(u32::to_string).collect();
    let mut s = shown.join(", ");
    if ids.len() > shown.len() {
        s.push_str(&format!(" … ({} edges)", ids.len()));
    }
    s
}

fn node_name(node: Option<VectorKey>) -> String {
    match node {
        Some((rcnm, rcid)) => format!("RCNM {rcnm} RCID {rcid}"),
        None => "(none)".to_owned(),
    }
}
