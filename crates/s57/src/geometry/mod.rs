//! Geometry assembly from the vector topology of one cell.
//!
//! A feature record points (FSPT) to vector records; this module turns those pointers into
//! WGS-84 [`Geometry`]:
//!
//! - PRIM 1, point: the isolated (110) or connected (120) node pointed to → [`Geometry::Point`];
//!   a node with SG3D (soundings) → [`Geometry::Soundings`] with depth = VE3D / SOMF.
//! - PRIM 2, line: the edges (130) in FSPT order, each walked begin node → SG2D interior →
//!   end node (reversed for ORNT 2); consecutive edges that meet at the same node (by identity)
//!   form one chain → [`Geometry::Line`].
//! - PRIM 3, area: rings chained from the edges by node identity, nested geometrically and
//!   oriented per RFC 7946 → [`Geometry::Area`]; see the `area` module for the rules. Faces
//!   (140, full topology) are expanded to their edges.
//!
//! Positions are XCOO / COMF (longitude) and YCOO / COMF (latitude) from DSPM. Everything the
//! records get wrong is reported as a [`GeometryIssue`] and assembly goes on with what is
//! usable: nothing here panics or loops on arbitrary records.

mod area;
mod edge;
mod line;
mod ring;

use crate::error::FieldTag;
use crate::model::{Geometry, LonLat, Severity, Sounding};
use crate::records::{CellRecords, FeatureRecord, RCNM_CONNECTED_NODE, RCNM_ISOLATED_NODE};
use ring::Pt;

/// A problem met while assembling one feature's geometry; the caller adds the file and record.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryIssue {
    /// How serious it is.
    pub severity: Severity,
    /// The field it concerns (e.g. `FSPT`, `VRPT`, `SG2D`).
    pub field: FieldTag,
    /// One sentence saying what was wrong.
    pub message: String,
}

/// The scale from stored integer coordinates to degrees (1 / COMF).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scale {
    comf: f64,
}

impl Scale {
    /// The position in degrees of a stored point.
    fn lonlat(self, p: Pt) -> LonLat {
        LonLat::new(f64::from(p.x) / self.comf, f64::from(p.y) / self.comf)
    }
}

/// Assembles the WGS-84 geometry of `feature` from the vector records of `cell` (updates
/// already applied). Problems are pushed to `issues`; the geometry returned is as much as
/// could be assembled, [`Geometry::None`] when nothing could (or PRIM is 255).
///
/// For many features of one cell, an [`Assembler`] gives the same results and reuses its
/// working memory from one feature to the next.
pub fn assemble(
    cell: &CellRecords,
    feature: &FeatureRecord,
    issues: &mut Vec<GeometryIssue>,
) -> Geometry {
    Assembler::new(cell).assemble(feature, issues)
}

/// Assembles the geometry of the features of one cell, as [`assemble`] does, keeping the
/// buffers it works in (edges, ring adjacency, point-in-ring indexes) from one feature to
/// the next.
#[derive(Debug)]
pub struct Assembler<'a> {
    cell: &'a CellRecords,
    area: area::Scratch<'a>,
    /// The chain being built by line assembly.
    line: Vec<Pt>,
}

impl<'a> Assembler<'a> {
    /// An assembler for the features of `cell`.
    pub fn new(cell: &'a CellRecords) -> Self {
        Self {
            cell,
            area: area::Scratch::default(),
            line: Vec::new(),
        }
    }

    /// The geometry of `feature`; see [`assemble`].
    pub fn assemble(
        &mut self,
        feature: &FeatureRecord,
        issues: &mut Vec<GeometryIssue>,
    ) -> Geometry {
        let cell = self.cell;
        if feature.prim == 255 || !matches!(feature.prim, 1..=3) {
            if feature.prim != 255 {
                issues.push(GeometryIssue {
                    severity: Severity::Warning,
                    field: FieldTag(*b"FRID"),
                    message: format!(
                        "unknown geometric primitive PRIM {}; no geometry",
                        feature.prim
                    ),
                });
            }
            return Geometry::None;
        }
        if feature.fspt.is_empty() {
            issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: FieldTag(*b"FSPT"),
                message: format!(
                    "feature of primitive PRIM {} has no spatial pointers; no geometry",
                    feature.prim
                ),
            });
            return Geometry::None;
        }
        if cell.dspm.comf == 0 {
            issues.push(GeometryIssue {
                severity: Severity::Error,
                field: FieldTag(*b"DSPM"),
                message: "coordinate multiplication factor COMF is 0; no geometry".to_owned(),
            });
            return Geometry::None;
        }
        let scale = Scale {
            comf: f64::from(cell.dspm.comf),
        };
        match feature.prim {
            1 => point(cell, feature, scale, issues),
            2 => line::assemble(cell, feature, scale, &mut self.line, issues),
            _ => area::assemble(cell, feature, scale, &mut self.area, issues),
        }
    }
}

/// A point feature: the first node's SG2D position, or the soundings (SG3D) of every node.
fn point(
    cell: &CellRecords,
    feature: &FeatureRecord,
    scale: Scale,
    issues: &mut Vec<GeometryIssue>,
) -> Geometry {
    let mut soundings: Vec<Sounding> = Vec::new();
    let mut first: Option<LonLat> = None;
    let mut extra_points = 0usize;
    for sp in &feature.fspt {
        if !matches!(sp.target.0, RCNM_ISOLATED_NODE | RCNM_CONNECTED_NODE) {
            issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: FieldTag(*b"FSPT"),
                message: format!(
                    "point feature points to RCNM {} RCID {}, which is not a node; pointer skipped",
                    sp.target.0, sp.target.1
                ),
            });
            continue;
        }
        let Some(node) = cell.vectors.get(&sp.target) else {
            issues.push(GeometryIssue {
                severity: Severity::Error,
                field: FieldTag(*b"FSPT"),
                message: format!(
                    "node RCNM {} RCID {} is referenced but not in the cell",
                    sp.target.0, sp.target.1
                ),
            });
            continue;
        };
        if !node.coords3d.is_empty() {
            if cell.dspm.somf == 0 {
                issues.push(GeometryIssue {
                    severity: Severity::Error,
                    field: FieldTag(*b"DSPM"),
                    message: format!(
                        "sounding multiplication factor SOMF is 0; the {} soundings of node \
                         RCID {} are left out",
                        node.coords3d.len(),
                        node.rcid
                    ),
                });
                continue;
            }
            let somf = f64::from(cell.dspm.somf);
            soundings.reserve(node.coords3d.len());
            soundings.extend(node.coords3d.iter().map(|c| {
                let p = scale.lonlat(Pt::from_sg2d([c[0], c[1]]));
                Sounding {
                    lon: p.lon,
                    lat: p.lat,
                    depth: f64::from(c[2]) / somf,
                }
            }));
        } else if let Some(&c) = node.coords.first() {
            if node.coords.len() > 1 {
                issues.push(GeometryIssue {
                    severity: Severity::Warning,
                    field: FieldTag(*b"SG2D"),
                    message: format!(
                        "node RCID {} has {} positions; the first is used",
                        node.rcid,
                        node.coords.len()
                    ),
                });
            }
            if first.is_none() {
                first = Some(scale.lonlat(Pt::from_sg2d(c)));
            } else {
                extra_points += 1;
            }
        } else {
            issues.push(GeometryIssue {
                severity: Severity::Error,
                field: FieldTag(*b"SG2D"),
                message: format!("node RCID {} has no coordinates", node.rcid),
            });
        }
    }
    if !soundings.is_empty() {
        if first.is_some() {
            issues.push(GeometryIssue {
                severity: Severity::Warning,
                field: FieldTag(*b"FSPT"),
                message: "point feature mixes soundings and 2-D nodes; the 2-D nodes are left out"
                    .to_owned(),
            });
        }
        return Geometry::Soundings(soundings);
    }
    if extra_points > 0 {
        issues.push(GeometryIssue {
            severity: Severity::Warning,
            field: FieldTag(*b"FSPT"),
            message: format!(
                "point feature points to {} nodes; the first is used",
                extra_points + 1
            ),
        });
    }
    first.map_or(Geometry::None, Geometry::Point)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Polygon;
    use crate::records::{SpatialPointer, VectorPointer, VectorRecord, RCNM_EDGE, RCNM_FACE};

    /// A small cell builder: COMF 10, so stored 15 is 1.5°.
    struct Cell(CellRecords);

    impl Cell {
        fn new() -> Self {
            let mut c = CellRecords::default();
            c.dspm.comf = 10;
            c.dspm.somf = 10;
            Cell(c)
        }

        /// A connected node at stored (x, y).
        fn node(mut self, rcid: u32, x: i32, y: i32) -> Self {
            self.0.vectors.insert(
                (RCNM_CONNECTED_NODE, rcid),
                VectorRecord {
                    rcnm: RCNM_CONNECTED_NODE,
                    rcid,
                    coords: vec![[y, x]],
                    ..Default::default()
                },
            );
            self
        }

        /// An edge from node `b` to node `e` through the interior (x, y) vertices.
        fn edge(mut self, rcid: u32, b: u32, e: u32, interior: &[(i32, i32)]) -> Self {
            let ptr = |n: u32, topi: u8| VectorPointer {
                target: (RCNM_CONNECTED_NODE, n),
                ornt: 255,
                usag: 255,
                topi,
                mask: 255,
            };
            self.0.vectors.insert(
                (RCNM_EDGE, rcid),
                VectorRecord {
                    rcnm: RCNM_EDGE,
                    rcid,
                    pointers: vec![ptr(b, 1), ptr(e, 2)],
                    coords: interior.iter().map(|&(x, y)| [y, x]).collect(),
                    ..Default::default()
                },
            );
            self
        }
    }

    fn fspt(edges: &[(u32, u8, u8)]) -> Vec<SpatialPointer> {
        edges
            .iter()
            .map(|&(rcid, ornt, usag)| SpatialPointer {
                target: (RCNM_EDGE, rcid),
                ornt,
                usag,
                mask: 255,
            })
            .collect()
    }

    fn feature(prim: u8, fspt: Vec<SpatialPointer>) -> FeatureRecord {
        FeatureRecord {
            rcid: 1,
            prim,
            objl: 42,
            fspt,
            ..Default::default()
        }
    }

    fn ll(c: &[(f64, f64)]) -> Vec<LonLat> {
        c.iter().map(|&(x, y)| LonLat::new(x, y)).collect()
    }

    /// Signed area in square degrees (positive counter-clockwise).
    fn signed_area(r: &[LonLat]) -> f64 {
        r.windows(2)
            .map(|w| w[0].lon * w[1].lat - w[1].lon * w[0].lat)
            .sum::<f64>()
            / 2.0
    }

    fn polygons(g: Geometry) -> Vec<Polygon> {
        match g {
            Geometry::Area(p) => p,
            other => panic!("expected an area, got {other:?}"),
        }
    }

    /// A 10×10 square (stored 0..100) in four edges with nodes at the corners, and a 4×4
    /// hole (stored 30..70) as one closed edge around node 5.
    fn square_with_hole() -> Cell {
        Cell::new()
            .node(1, 0, 0)
            .node(2, 100, 0)
            .node(3, 100, 100)
            .node(4, 0, 100)
            .edge(11, 1, 2, &[(50, 0)])
            .edge(12, 2, 3, &[])
            .edge(13, 3, 4, &[])
            .edge(14, 4, 1, &[])
            .node(5, 30, 30)
            // Stored counter-clockwise; the hole must come out clockwise.
            .edge(15, 5, 5, &[(70, 30), (70, 70), (30, 70)])
    }

    #[test]
    fn point_and_soundings() {
        let mut cell = Cell::new().0;
        cell.vectors.insert(
            (RCNM_ISOLATED_NODE, 7),
            VectorRecord {
                rcnm: RCNM_ISOLATED_NODE,
                rcid: 7,
                coords: vec![[-15, 25]],
                ..Default::default()
            },
        );
        cell.vectors.insert(
            (RCNM_ISOLATED_NODE, 8),
            VectorRecord {
                rcnm: RCNM_ISOLATED_NODE,
                rcid: 8,
                coords3d: vec![[10, 20, 55], [11, 21, -3]],
                ..Default::default()
            },
        );
        let ptr = |rcid| SpatialPointer {
            target: (RCNM_ISOLATED_NODE, rcid),
            ornt: 255,
            usag: 255,
            mask: 255,
        };
        let mut issues = Vec::new();
        let g = assemble(&cell, &feature(1, vec![ptr(7)]), &mut issues);
        assert_eq!(g, Geometry::Point(LonLat::new(2.5, -1.5)));
        let g = assemble(&cell, &feature(1, vec![ptr(8)]), &mut issues);
        assert_eq!(
            g,
            Geometry::Soundings(vec![
                Sounding {
                    lon: 2.0,
                    lat: 1.0,
                    depth: 5.5
                },
                Sounding {
                    lon: 2.1,
                    lat: 1.1,
                    depth: -0.3
                },
            ])
        );
        assert!(issues.is_empty(), "{issues:?}");

        cell.dspm.somf = 0;
        let g = assemble(&cell, &feature(1, vec![ptr(8)]), &mut issues);
        assert_eq!(g, Geometry::None);
        assert_eq!(issues.len(), 1);
        assert_eq!(issues[0].field, FieldTag(*b"DSPM"));
    }

    #[test]
    fn zero_comf_gives_no_geometry_and_an_issue() {
        let mut cell = square_with_hole().0;
        cell.dspm.comf = 0;
        let mut issues = Vec::new();
        let g = assemble(&cell, &feature(3, fspt(&[(11, 1, 1)])), &mut issues);
        assert_eq!(g, Geometry::None);
        assert_eq!(issues.len(), 1);
        assert_eq!(issues[0].severity, Severity::Error);
    }

    #[test]
    fn line_chains_edges_and_reverses() {
        let cell = Cell::new()
            .node(1, 0, 0)
            .node(2, 10, 0)
            .node(3, 20, 0)
            .node(4, 50, 50)
            .edge(21, 1, 2, &[(5, 5)])
            // Stored 3 → 2; walked reversed: 2 → 3.
            .edge(22, 3, 2, &[(15, 7), (12, 6)])
            .edge(23, 4, 1, &[]);
        let mut issues = Vec::new();
        let f = feature(2, fspt(&[(21, 1, 255), (22, 2, 255), (23, 1, 255)]));
        let g = assemble(&cell.0, &f, &mut issues);
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(
            g,
            Geometry::Line(vec![
                ll(&[
                    (0.0, 0.0),
                    (0.5, 0.5),
                    (1.0, 0.0),
                    (1.2, 0.6),
                    (1.5, 0.7),
                    (2.0, 0.0)
                ]),
                // Does not begin where the chain ended: a second chain.
                ll(&[(5.0, 5.0), (0.0, 0.0)]),
            ])
        );
    }

    #[test]
    fn line_leaves_out_chains_of_one_position() {
        // Edge 22 starts at node 9, which is not in the cell: its chain is node 3 alone.
        let cell = Cell::new()
            .node(1, 0, 0)
            .node(2, 10, 0)
            .node(3, 20, 0)
            .edge(21, 1, 2, &[])
            .edge(22, 9, 3, &[]);
        let mut issues = Vec::new();
        let f = feature(2, fspt(&[(21, 1, 255), (22, 1, 255)]));
        let g = assemble(&cell.0, &f, &mut issues);
        assert_eq!(g, Geometry::Line(vec![ll(&[(0.0, 0.0), (1.0, 0.0)])]));
        let messages: Vec<&str> = issues.iter().map(|i| i.message.as_str()).collect();
        assert_eq!(
            messages.last().copied(),
            Some("1 chain(s) of fewer than two positions left out of the line"),
            "{issues:?}"
        );
        // With edge 21 gone as well, nothing is left.
        let f = feature(2, fspt(&[(22, 1, 255)]));
        assert_eq!(assemble(&cell.0, &f, &mut issues), Geometry::None);
    }

    #[test]
    fn line_joins_by_node_identity_not_coordinates() {
        // Nodes 2 and 5 share a position but are different nodes.
        let cell = Cell::new()
            .node(1, 0, 0)
            .node(2, 10, 0)
            .node(5, 10, 0)
            .node(3, 20, 0)
            .edge(21, 1, 2, &[])
            .edge(22, 5, 3, &[]);
        let mut issues = Vec::new();
        let g = assemble(
            &cell.0,
            &feature(2, fspt(&[(21, 1, 255), (22, 1, 255)])),
            &mut issues,
        );
        assert_eq!(
            g,
            Geometry::Line(vec![
                ll(&[(0.0, 0.0), (1.0, 0.0)]),
                ll(&[(1.0, 0.0), (2.0, 0.0)])
            ])
        );
    }

    #[test]
    fn missing_topi_uses_pointer_order() {
        let mut cell = Cell::new()
            .node(1, 0, 0)
            .node(2, 10, 0)
            .edge(21, 1, 2, &[(5, 3)])
            .0;
        if let Some(e) = cell.vectors.get_mut(&(RCNM_EDGE, 21)) {
            for p in &mut e.pointers {
                p.topi = 255;
            }
        }
        let mut issues = Vec::new();
        let g = assemble(&cell, &feature(2, fspt(&[(21, 1, 255)])), &mut issues);
        assert_eq!(
            g,
            Geometry::Line(vec![ll(&[(0.0, 0.0), (0.5, 0.3), (1.0, 0.0)])])
        );
        assert!(issues.is_empty());
    }

    #[test]
    fn square_with_hole_is_oriented_and_closed() {
        let cell = square_with_hole();
        let mut issues = Vec::new();
        let f = feature(
            3,
            fspt(&[(11, 1, 1), (12, 1, 1), (13, 1, 1), (14, 1, 1), (15, 1, 2)]),
        );
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(polys.len(), 1);
        let p = &polys[0];
        assert_eq!(
            p.exterior,
            ll(&[
                (0.0, 0.0),
                (5.0, 0.0),
                (10.0, 0.0),
                (10.0, 10.0),
                (0.0, 10.0),
                (0.0, 0.0)
            ])
        );
        assert_eq!(p.holes.len(), 1);
        assert_eq!(
            p.holes[0],
            ll(&[(3.0, 3.0), (3.0, 7.0), (7.0, 7.0), (7.0, 3.0), (3.0, 3.0)])
        );
        assert_eq!(signed_area(&p.exterior), 100.0);
        assert_eq!(signed_area(&p.holes[0]), -16.0);
    }

    #[test]
    fn clockwise_exterior_is_reversed() {
        // The square walked clockwise: every edge reversed, in reverse order.
        let cell = square_with_hole();
        let mut issues = Vec::new();
        let f = feature(3, fspt(&[(14, 2, 1), (13, 2, 1), (12, 2, 1), (11, 2, 1)]));
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(polys.len(), 1);
        assert_eq!(signed_area(&polys[0].exterior), 100.0);
        assert_eq!(polys[0].exterior.len(), 6);
        assert_eq!(polys[0].exterior.first(), polys[0].exterior.last());
    }

    #[test]
    fn out_of_order_edges_chain_by_node() {
        let cell = square_with_hole();
        let mut issues = Vec::new();
        // Hole first (and mislabelled USAG 1), then the square's edges shuffled.
        let f = feature(
            3,
            fspt(&[(15, 1, 1), (13, 1, 1), (11, 1, 1), (14, 1, 1), (12, 1, 1)]),
        );
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0].holes.len(), 1);
        assert_eq!(signed_area(&polys[0].exterior), 100.0);
        assert_eq!(signed_area(&polys[0].holes[0]), -16.0);
        // Ring from 13: 3→4→1→2→3.
        assert_eq!(polys[0].exterior.first(), Some(&LonLat::new(10.0, 10.0)));
        // The mislabelled hole is reported, not trusted.
        assert_eq!(issues.len(), 1, "{issues:?}");
        assert!(issues[0].message.contains("USAG 1"));
    }

    #[test]
    fn two_exteriors_make_two_polygons() {
        let cell = square_with_hole()
            .node(6, 200, 0)
            .edge(31, 6, 6, &[(210, 0), (210, 10)]);
        let mut issues = Vec::new();
        let f = feature(
            3,
            fspt(&[
                (11, 1, 1),
                (12, 1, 1),
                (13, 1, 1),
                (14, 1, 1),
                (31, 1, 1),
                (15, 1, 2),
            ]),
        );
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(polys.len(), 2);
        assert_eq!(polys[0].holes.len(), 1);
        assert!(polys[1].holes.is_empty());
        assert_eq!(
            polys[1].exterior,
            ll(&[(20.0, 0.0), (21.0, 0.0), (21.0, 1.0), (20.0, 0.0)])
        );
        assert_eq!(signed_area(&polys[1].exterior), 0.5);
    }

    #[test]
    fn interior_ring_outside_every_exterior_becomes_an_exterior() {
        let cell = square_with_hole()
            .node(6, 200, 0)
            .edge(31, 6, 6, &[(210, 0), (210, 10)]);
        let mut issues = Vec::new();
        let f = feature(
            3,
            fspt(&[(11, 1, 1), (12, 1, 1), (13, 1, 1), (14, 1, 1), (31, 1, 2)]),
        );
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert_eq!(polys.len(), 2);
        assert_eq!(issues.len(), 1);
        assert_eq!(issues[0].severity, Severity::Warning);
        assert!(issues[0].message.contains("USAG 2"), "{issues:?}");
    }

    #[test]
    fn broken_ring_is_reported_and_the_closed_ones_kept() {
        let cell = square_with_hole();
        let mut issues = Vec::new();
        // Edge 13 missing from the square: 4 → 1 → 2 → 3 and nothing leaves node 3.
        let f = feature(3, fspt(&[(11, 1, 1), (12, 1, 1), (14, 1, 1), (15, 1, 2)]));
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert_eq!(polys.len(), 1);
        // The hole ring is what closed; with no exterior it is kept as an exterior.
        assert_eq!(signed_area(&polys[0].exterior), 16.0);
        let err: Vec<_> = issues
            .iter()
            .filter(|i| i.severity == Severity::Error)
            .collect();
        assert_eq!(err.len(), 1, "{issues:?}");
        assert_eq!(err[0].field, FieldTag(*b"FSPT"));
        assert!(err[0].message.contains("11, 12"), "{}", err[0].message);
        assert!(err[0].message.contains("RCID 3"), "{}", err[0].message);
    }

    #[test]
    fn missing_edge_is_reported_and_skipped() {
        let cell = square_with_hole();
        let mut issues = Vec::new();
        let f = feature(3, fspt(&[(15, 1, 1), (99, 1, 1)]));
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert_eq!(polys.len(), 1);
        assert_eq!(issues.len(), 1);
        assert!(issues[0].message.contains("edge RCID 99"));
    }

    #[test]
    fn truncated_exterior_and_masked_edges_are_kept() {
        let cell = square_with_hole();
        let mut issues = Vec::new();
        let mut ptrs = fspt(&[(11, 1, 3), (12, 1, 3), (13, 1, 1), (14, 1, 1)]);
        ptrs[1].mask = 1;
        let polys = polygons(assemble(&cell.0, &feature(3, ptrs), &mut issues));
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(polys.len(), 1);
        assert_eq!(signed_area(&polys[0].exterior), 100.0);
        assert_eq!(polys[0].exterior.len(), 6);
    }

    #[test]
    fn wrongly_oriented_edge_is_walked_backwards_with_a_warning() {
        let cell = square_with_hole();
        let mut issues = Vec::new();
        // Edge 12 claims forward orientation... but it is given reversed: 3 → 2.
        let f = feature(3, fspt(&[(11, 1, 1), (12, 2, 1), (13, 1, 1), (14, 1, 1)]));
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert_eq!(polys.len(), 1);
        assert_eq!(signed_area(&polys[0].exterior), 100.0);
        assert_eq!(issues.len(), 1);
        assert_eq!(issues[0].severity, Severity::Warning);
        assert!(issues[0].message.contains("edge RCID 12"));
    }

    #[test]
    fn island_in_a_lake_in_an_area_nests_three_deep() {
        let cell =
            square_with_hole()
                .node(7, 40, 40)
                .edge(41, 7, 7, &[(60, 40), (60, 60), (40, 60)]);
        let mut issues = Vec::new();
        let f = feature(
            3,
            fspt(&[
                (11, 1, 1),
                (12, 1, 1),
                (13, 1, 1),
                (14, 1, 1),
                (15, 1, 2),
                (41, 1, 1),
            ]),
        );
        let polys = polygons(assemble(&cell.0, &f, &mut issues));
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(polys.len(), 2);
        assert_eq!(polys[0].holes.len(), 1);
        assert_eq!(signed_area(&polys[1].exterior), 4.0);
    }

    #[test]
    fn faces_expand_to_their_edges() {
        let mut cell = square_with_hole().0;
        let vp = |rcid, usag| VectorPointer {
            target: (RCNM_EDGE, rcid),
            ornt: 1,
            usag,
            topi: 255,
            mask: 255,
        };
        cell.vectors.insert(
            (RCNM_FACE, 9),
            VectorRecord {
                rcnm: RCNM_FACE,
                rcid: 9,
                pointers: vec![vp(11, 1), vp(12, 1), vp(13, 1), vp(14, 1), vp(15, 2)],
                ..Default::default()
            },
        );
        let f = feature(
            3,
            vec![SpatialPointer {
                target: (RCNM_FACE, 9),
                ornt: 255,
                usag: 255,
                mask: 255,
            }],
        );
        let mut issues = Vec::new();
        let polys = polygons(assemble(&cell, &f, &mut issues));
        assert!(issues.is_empty(), "{issues:?}");
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0].holes.len(), 1);
    }

    #[test]
    fn self_referencing_and_garbage_records_do_not_panic() {
        let mut cell = square_with_hole().0;
        // An edge whose node pointers point at itself and at a face.
        cell.vectors.insert(
            (RCNM_EDGE, 50),
            VectorRecord {
                rcnm: RCNM_EDGE,
                rcid: 50,
                pointers: vec![VectorPointer {
                    target: (RCNM_EDGE, 50),
                    ornt: 9,
                    usag: 9,
                    topi: 9,
                    mask: 9,
                }],
                ..Default::default()
            },
        );
        let mut ptrs = fspt(&[(50, 7, 7), (11, 1, 1), (11, 1, 1), (11, 2, 1), (0, 0, 0)]);
        ptrs.push(SpatialPointer {
            target: (0, u32::MAX),
            ornt: 0,
            usag: 0,
            mask: 0,
        });
        for prim in [0, 1, 2, 3, 4, 255] {
            let mut issues = Vec::new();
            let _ = assemble(&cell, &feature(prim, ptrs.clone()), &mut issues);
        }
        // An edge walked forward then backward is a closed degenerate ring: left out.
        let mut issues = Vec::new();
        let g = assemble(
            &cell,
            &feature(3, fspt(&[(12, 1, 1), (12, 2, 1)])),
            &mut issues,
        );
        assert_eq!(g, Geometry::None);
        assert_eq!(issues.len(), 1);
    }

    #[test]
    fn large_feature_is_linear() {
        // A ring of 20,000 edges given in reverse order still assembles (quickly).
        let n = 20_000u32;
        let mut cell = Cell::new();
        for i in 0..n {
            let a = f64::from(i) / f64::from(n) * std::f64::consts::TAU;
            cell = cell.node(i, (a.cos() * 1e6) as i32, (a.sin() * 1e6) as i32);
        }
        for i in 0..n {
            cell = cell.edge(100_000 + i, i, (i + 1) % n, &[]);
        }
        let ptrs: Vec<_> = (0..n).rev().map(|i| (100_000 + i, 1, 1)).collect();
        let mut issues = Vec::new();
        let polys = polygons(assemble(&cell.0, &feature(3, fspt(&ptrs)), &mut issues));
        assert!(issues.is_empty());
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0].exterior.len(), n as usize + 1);
        assert!(signed_area(&polys[0].exterior) > 0.0);
    }

    #[test]
    fn one_assembler_for_a_whole_cell_gives_what_fresh_ones_give() {
        // Reused buffers (edges, adjacency, rings, indexes) must not leak from one feature
        // into the next: every feature of a real cell, big areas and small, both ways.
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/data/noaa/US5AK5QG/US5AK5QG.000"
        );
        let bytes = std::fs::read(path).unwrap();
        let cell = crate::decode_records(std::path::Path::new(path), &bytes, &[], &mut Vec::new())
            .unwrap()
            .records;
        let mut assembler = Assembler::new(&cell);
        let (mut reused_issues, mut fresh_issues) = (Vec::new(), Vec::new());
        let mut areas = 0;
        // Largest feature first, so later small ones run in buffers grown by it.
        let mut features: Vec<&FeatureRecord> = cell.features.iter().collect();
        features.sort_by_key(|f| std::cmp::Reverse(f.fspt.len()));
        for f in features {
            let reused = assembler.assemble(f, &mut reused_issues);
            let fresh = assemble(&cell, f, &mut fresh_issues);
            assert_eq!(reused, fresh, "feature RCID {}", f.rcid);
            areas += usize::from(matches!(fresh, Geometry::Area(_)));
        }
        assert_eq!(reused_issues, fresh_issues);
        assert!(areas > 100, "{areas} areas");
    }
}
