//! The areas with special conditions of real charts: NOAA's US4MD81M (with its three updates)
//! and the IHO S-58 dataset AA400002, the only chart of the collection with a traffic
//! separation scheme.

mod common;

use std::collections::BTreeMap;

use encroute_grid::areas::{lane_heading, special_areas, AreaKind, LaneHeading, Restriction};
use encroute_grid::SpecialArea;
use encroute_s57::ObjectClass;

fn counts(areas: &[SpecialArea]) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for a in areas {
        *out.entry(a.class.to_string()).or_insert(0) += 1;
    }
    out
}

fn by_rcid(areas: &[SpecialArea], rcid: u32) -> &SpecialArea {
    areas
        .iter()
        .find(|a| a.rcid == rcid)
        .unwrap_or_else(|| panic!("no special area of RCID {rcid}"))
}

fn expected(pairs: &[(&str, usize)]) -> BTreeMap<String, usize> {
    pairs.iter().map(|&(c, n)| (c.to_string(), n)).collect()
}

#[test]
fn chesapeake_areas_say_what_they_mean() {
    let chart = encroute_s57::open(common::data("noaa/US4MD81M/US4MD81M.000")).unwrap();
    assert_eq!(chart.cells[0].update, 3);
    let areas = special_areas(&chart);
    // The 73 offshore platforms and the 2 fishing facilities are points and lines: dangers,
    // not areas.
    assert_eq!(
        counts(&areas),
        expected(&[
            ("CBLARE", 7),
            ("CTNARE", 55),
            ("DMPGRD", 4),
            ("FAIRWY", 20),
            ("MARCUL", 9),
            ("MIPARE", 3),
            ("PIPARE", 2),
            ("RECTRC", 1),
            ("RESARE", 12),
        ])
    );

    // The military practice area issue #12 names, crossed by the bundled north-south route.
    let nrl = by_rcid(&areas, 5037);
    assert_eq!(nrl.class.to_string(), "MIPARE");
    assert_eq!(nrl.kind, AreaKind::Military);
    assert_eq!(
        nrl.name.as_deref(),
        Some("Naval Research Laboratory Restricted Area C")
    );
    assert_eq!(nrl.restrictions, [Restriction::ENTRY_RESTRICTED]);
    assert_eq!(nrl.categories[0].name, Some("firing danger area"));
    assert!(nrl.meaning.starts_with(
        "military practice area \"Naval Research Laboratory Restricted Area C\" \
         (firing danger area): entry restricted; 33 CFR 334.170"
    ));
    assert_eq!(&chart.cells[nrl.cell].name, "US4MD81M");
    assert_eq!(chart.features[nrl.feature].rcid, 5037);
    let military: Vec<u32> = areas
        .iter()
        .filter(|a| a.kind == AreaKind::Military)
        .map(|a| a.rcid)
        .collect();
    assert_eq!(military, [5037, 5038, 5039]);

    // Caution areas, with their text and the text file beside the cell.
    let traps = by_rcid(&areas, 3438);
    assert_eq!(traps.kind, AreaKind::Caution);
    assert_eq!(
        traps.meaning,
        "caution area: Fish trap areas and structures; see US4MD81D.TXT"
    );
    assert_eq!(traps.text_file.as_deref(), Some("US4MD81D.TXT"));
    assert_eq!(
        by_rcid(&areas, 3497).meaning,
        "caution area: Shoal to 1.5 meters/5 feet reported in 2006"
    );

    // Cable areas carry RESTRN 24, a value added after the Edition 3.1 catalogue.
    let cable = by_rcid(&areas, 6711);
    assert_eq!(cable.kind, AreaKind::CableOrPipeline);
    assert_eq!(
        cable.restrictions,
        [
            Restriction::ANCHORING_RESTRICTED,
            Restriction::TRAWLING_RESTRICTED,
            Restriction::DRAGGING_PROHIBITED
        ]
    );
    assert_eq!(
        cable.meaning,
        "cable area (power line): anchoring restricted; trawling restricted; dragging prohibited"
    );
    assert_eq!(
        areas
            .iter()
            .filter(|a| a.kind == AreaKind::CableOrPipeline)
            .count(),
        9
    );

    // Restricted areas: a security zone where entry is prohibited, no-discharge zones.
    let security = by_rcid(&areas, 7621);
    assert_eq!(security.restrictions, [Restriction::ENTRY_PROHIBITED]);
    assert!(security
        .meaning
        .starts_with("restricted area (offshore safety zone): entry prohibited; Security zone."));
    assert_eq!(
        by_rcid(&areas, 7615).meaning,
        "restricted area: discharging prohibited; 40 CFR 140; see US4MD81C.TXT"
    );
    assert_eq!(
        by_rcid(&areas, 7916).meaning,
        "recommended track, one-way, orientation 198.3°"
    );
}

#[test]
fn the_traffic_scheme_of_aa400002() {
    let chart = encroute_s57::open(common::data("iho-s58/AA400002/ENC_ROOT/AA400002.000")).unwrap();
    let areas = special_areas(&chart);
    assert_eq!(
        counts(&areas),
        expected(&[
            ("CTNARE", 2),
            ("DWRTCL", 3),
            ("DWRTPT", 3),
            ("ICEARE", 1),
            ("MARCUL", 6),
            ("PRCARE", 2),
            ("PRDARE", 2),
            ("RCRTCL", 1),
            ("RCTLPT", 2),
            ("RECTRC", 6),
            ("RESARE", 1),
            ("TSSLPT", 1),
            ("TWRTPT", 2),
        ])
    );
    // The dataset's one lane part has no ORIENT (an S-58 check case): the meaning says so.
    let lane = by_rcid(&areas, 85);
    assert_eq!(lane.class, ObjectClass::TSSLPT);
    assert_eq!(lane.kind, AreaKind::TrafficLane);
    assert_eq!(lane.orient, None);
    assert_eq!(
        lane.meaning,
        "traffic separation scheme lane, direction not charted"
    );
    // A one-way deep-water route part of ORIENT 45°, judged with the lane rule.
    let deep = by_rcid(&areas, 73);
    assert_eq!(deep.kind, AreaKind::DeepWaterRoute);
    assert_eq!(deep.orient, Some(45.0));
    assert_eq!(deep.meaning, "deep-water route, one-way, orientation 045°");
    let orient = deep.orient.unwrap();
    assert_eq!(
        lane_heading(orient, 50.0),
        Some(LaneHeading::Along { off: 5.0 })
    );
    assert_eq!(
        lane_heading(orient, 320.0),
        Some(LaneHeading::Across {
            off_perpendicular: 5.0
        })
    );
    assert_eq!(
        lane_heading(orient, 225.0),
        Some(LaneHeading::Against { off: 180.0 })
    );
    assert_eq!(by_rcid(&areas, 40).kind, AreaKind::Precautionary);
    assert_eq!(
        by_rcid(&areas, 318).meaning,
        "two-way route, orientation 045°"
    );
}
