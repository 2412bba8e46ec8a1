//! The area policy, the comfort distance and the zone-of-confidence margin on the real chart
//! US4MD81M (Chesapeake Bay), which has marine farms (MARCUL), a restricted area where entry
//! is prohibited (RESARE RESTRN 7), military practice areas where entry is restricted (MIPARE
//! RESTRN 8), cable and pipeline areas, and M_QUAL areas of CATZOC 1, 2, 3, 4 and 6.

mod common;

use std::sync::OnceLock;

use encroute_grid::{
    build, AreaPolicy, AreaSelector, BlockCause, DangerCause, GridSpec, NavGrid, VesselProfile,
};
use encroute_s57::{AttributeCode, Chart, Feature, Geometry, LonLat, ObjectClass};

fn chart() -> &'static Chart {
    static C: OnceLock<Chart> = OnceLock::new();
    C.get_or_init(|| encroute_s57::open(common::data("noaa/US4MD81M/US4MD81M.000")).unwrap())
}

fn grid(vessel: &VesselProfile) -> NavGrid {
    build(chart(), vessel, &GridSpec::metres(50.0)).unwrap()
}

fn default_grid() -> &'static NavGrid {
    static G: OnceLock<NavGrid> = OnceLock::new();
    G.get_or_init(|| grid(&VesselProfile::new(2.0)))
}

fn areas_of(class: u16) -> Vec<&'static Feature> {
    chart()
        .features
        .iter()
        .filter(|f| f.objl == ObjectClass(class) && matches!(f.geometry, Geometry::Area(_)))
        .collect()
}

/// The vertices of a feature's outer rings.
fn vertices(f: &Feature) -> Vec<LonLat> {
    match &f.geometry {
        Geometry::Area(polys) => polys.iter().flat_map(|p| p.exterior.clone()).collect(),
        _ => Vec::new(),
    }
}

/// The origin of each blocked cell's reason whose danger is this class, counted.
fn cells_blocked_by(g: &NavGrid, class: u16) -> usize {
    (0..g.len())
        .filter(|&i| {
            matches!(g.reason(i).map(BlockCause::origin),
                Some(BlockCause::Danger { class: c, .. }) if *c == ObjectClass(class))
        })
        .count()
}

const MARCUL: u16 = 82;
const MIPARE: u16 = 83;
const CBLARE: u16 = 20;

#[test]
fn marine_farms_and_prohibited_areas_are_blocked_with_their_reason() {
    let g = default_grid();
    let farms = areas_of(MARCUL);
    assert_eq!(farms.len(), 6);
    for f in &farms {
        for p in vertices(f) {
            let i = g.index(g.cell_of(p).unwrap()).unwrap();
            assert!(g.is_blocked(i), "MARCUL {} vertex {p:?} free", f.rcid);
        }
    }
    let farm_cells = cells_blocked_by(g, MARCUL);
    assert!(farm_cells > 0);
    let reason = (0..g.len())
        .filter_map(|i| g.reason(i))
        .find(|r| matches!(r, BlockCause::Danger { class, .. } if *class == ObjectClass(MARCUL)))
        .unwrap();
    assert!(
        reason
            .to_string()
            .starts_with("marine farm: nets, lines and cages in the water (MARCUL, RCID"),
        "{reason}"
    );
    // The restricted area where entry is prohibited (a security zone): a danger of the
    // policy, each of its vertices in a blocked cell.
    let v = VesselProfile::new(2.0);
    let policy: Vec<_> = encroute_grid::dangers(chart(), &v)
        .into_iter()
        .filter(|d| d.rank == encroute_grid::dangers::POLICY_RANK)
        .collect();
    assert_eq!(policy.len(), 10, "9 marine farms and 1 prohibited area");
    let prohibited = policy
        .iter()
        .find(|d| matches!(d.why, DangerCause::Restricted { restrn: 7, .. }))
        .unwrap();
    assert_eq!(
        prohibited.why.to_string(),
        "restricted area: entry prohibited (RESTRN 7)"
    );
    for p in vertices(&chart().features[prohibited.feature]) {
        assert!(
            g.is_blocked(g.index(g.cell_of(p).unwrap()).unwrap()),
            "{p:?}"
        );
    }

    // Allowed, the farms free their cells (they are not dangers of the table).
    let allowed = grid(
        &VesselProfile::new(2.0)
            .with_areas(AreaPolicy::new().allow(AreaSelector::Class(ObjectClass(MARCUL)))),
    );
    assert_eq!(cells_blocked_by(&allowed, MARCUL), 0);
    assert!(allowed.blocked_count() + farm_cells / 2 < g.blocked_count() + 1);
}

#[test]
fn costlier_areas_carry_their_factor_in_every_cell_they_touch() {
    let g = default_grid();
    let costs = g.rule_costs();
    assert!(costs.factors().is_some());
    // A military practice area where entry is restricted (RESTRN 8): the dearer of 2 and 3.
    let mipare = areas_of(MIPARE);
    assert_eq!(mipare.len(), 3);
    for f in &mipare {
        assert_eq!(f.attr_list(AttributeCode::RESTRN), vec![8]);
        for p in vertices(f) {
            let i = g.index(g.cell_of(p).unwrap()).unwrap();
            if !g.is_blocked(i) {
                assert!(
                    costs.factor(i) >= 3.0,
                    "MIPARE {} at {p:?}: {}",
                    f.rcid,
                    costs.factor(i)
                );
            }
        }
    }
    // Cable areas (RESTRN 2, 6, 24: anchoring, trawling, dragging): 1.2 unless a dearer area
    // meets the same cell.
    let mut seen = 0;
    for f in areas_of(CBLARE) {
        for p in vertices(f) {
            let i = g.index(g.cell_of(p).unwrap()).unwrap();
            if !g.is_blocked(i) {
                assert!(costs.factor(i) >= 1.2, "CBLARE {} at {p:?}", f.rcid);
                seen += usize::from(costs.factor(i) == 1.2);
            }
        }
    }
    assert!(seen > 0, "{seen} cable-area cells of factor 1.2");
    // Open water far from any area: factor 1, and nothing is below 1 without a preference.
    assert_eq!(costs.min_factor(), 1.0);
    let preferred = grid(&VesselProfile::new(2.0).with_areas(AreaPolicy::new().prefer_routes()));
    assert_eq!(preferred.rule_costs().min_factor(), 0.9);
    // The blocked cells are the same: factors never block.
    assert_eq!(preferred.blocked_count(), g.blocked_count());
}

#[test]
fn the_comfort_distance_raises_costs_near_dangers_only() {
    let plain = default_grid();
    let comfort = grid(&VesselProfile::new(2.0).with_comfort(200.0));
    assert_eq!(comfort.blocked_count(), plain.blocked_count());
    let (mut near, mut far) = (0usize, 0usize);
    for i in 0..comfort.len() {
        if comfort.is_blocked(i) {
            continue;
        }
        let extra = comfort.rule_costs().factor(i) / plain.rule_costs().factor(i);
        assert!((1.0..=2.0 + 1e-6).contains(&extra), "cell {i}: {extra}");
        if comfort.blocked_neighbours(i) > 0 {
            // Next to a blocked cell: distance 0, the full extra cost.
            assert!((extra - 2.0).abs() < 1e-5, "cell {i}: {extra}");
            near += 1;
        } else if extra == 1.0 {
            far += 1;
        }
    }
    assert!(near > 1000 && far > 10_000, "{near} near, {far} far");
}

#[test]
fn the_zoc_margin_blocks_only_depths_too_shallow_for_their_zone() {
    let vessel = VesselProfile::new(2.5).with_ukc(0.5);
    let plain = grid(&vessel);
    let margin = grid(&vessel.clone().with_zoc_margin());
    let mut uncertain = 0;
    for i in 0..plain.len() {
        // The margin only adds blocked cells.
        assert!(!plain.is_blocked(i) || margin.is_blocked(i), "cell {i}");
        if let Some(BlockCause::Danger {
            why:
                DangerCause::Uncertain {
                    depth,
                    zoc,
                    uncertainty,
                    safety_depth,
                    ..
                },
            ..
        }) = margin.reason(i)
        {
            assert!(
                *depth >= 3.0 && depth - uncertainty < *safety_depth,
                "cell {i}"
            );
            assert_eq!(*uncertainty, zoc.uncertainty(*depth));
            uncertain += 1;
        }
    }
    assert!(
        margin.blocked_count() > plain.blocked_count() && uncertain > 0,
        "{} > {}, {uncertain} uncertain cells",
        margin.blocked_count(),
        plain.blocked_count()
    );
}
