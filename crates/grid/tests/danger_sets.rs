//! Dangers classified once per chart and used by many small builds.

mod common;

use common::data;
use encroute_grid::{
    build_charts, build_classified, build_optimistic, build_optimistic_classified, DangerSet,
    GridError, GridSpec, VesselProfile,
};
use encroute_s57::Chart;

/// Windows of `size` degrees at fractions of the charts' extent.
fn windows(charts: &[&Chart], size: f64) -> Vec<[f64; 4]> {
    let e = charts
        .iter()
        .flat_map(|c| &c.cells)
        .filter_map(|c| c.bbox.map(|b| b.to_array()))
        .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |a, b| {
            [
                a[0].min(b[0]),
                a[1].min(b[1]),
                a[2].max(b[2]),
                a[3].max(b[3]),
            ]
        });
    [(0.5, 0.5), (0.23, 0.71), (0.8, 0.3), (0.6, 0.6)]
        .iter()
        .map(|&(fx, fy)| {
            let w = e[0] + fx * (e[2] - e[0]) - size / 2.0;
            let s = e[1] + fy * (e[3] - e[1]) - size / 2.0;
            [w, s, w + size, s + size]
        })
        .collect()
}

/// One set per chart, classified once, gives every window the grid `build_charts` gives.
fn sets_classified_once_give_the_same_grids(charts: &[&Chart], size: f64) {
    let classify_for = VesselProfile::new(2.0).with_ukc(0.5);
    let sets: Vec<DangerSet> = charts
        .iter()
        .map(|c| DangerSet::of_chart(c, &classify_for))
        .collect();
    let pairs: Vec<(&Chart, &DangerSet)> = charts.iter().copied().zip(&sets).collect();
    let mut built = 0;
    for clearance in [0.0, 30.0] {
        // The clearance is not part of the classification: the same sets serve.
        let vessel = classify_for.clone().with_clearance(clearance);
        for b in windows(charts, size) {
            for cell in [GridSpec::metres(10.0), GridSpec::degrees(0.0001)] {
                let spec = cell.with_bbox(b[1], b[0], b[3], b[2]);
                let Ok(expected) = build_charts(charts, &vessel, &spec) else {
                    continue;
                };
                let got = build_classified(&pairs, &vessel, &spec).unwrap();
                for i in 0..expected.len() {
                    assert_eq!(
                        got.is_blocked(i),
                        expected.is_blocked(i),
                        "{spec:?} cell {i}"
                    );
                    assert_eq!(got.reason(i), expected.reason(i), "{spec:?} cell {i}");
                }
                assert_eq!(got, expected, "{spec:?}");
                let expected = build_optimistic(charts, &vessel, &spec).unwrap();
                let got = build_optimistic_classified(&pairs, &vessel, &spec).unwrap();
                assert_eq!(got, expected, "optimistic {spec:?}");
                built += 1;
            }
        }
    }
    assert!(built >= 12, "{built} windows built");
}

#[test]
fn us4md81m_windows_from_one_classification() {
    let chart = encroute_s57::open(data("noaa/US4MD81M/US4MD81M.000")).unwrap();
    sets_classified_once_give_the_same_grids(&[&chart], 0.02);
}

#[test]
fn alaska_pair_windows_from_one_classification() {
    let a = encroute_s57::open(data("noaa/US5AK5SI/US5AK5SI.000")).unwrap();
    let b = encroute_s57::open(data("noaa/US5AK5SJ/US5AK5SJ.000")).unwrap();
    sets_classified_once_give_the_same_grids(&[&a, &b], 0.03);
}

#[test]
fn a_set_is_refused_with_another_vessel_or_chart() {
    let a = encroute_s57::open(data("noaa/US5AK5SI/US5AK5SI.000")).unwrap();
    let b = encroute_s57::open(data("noaa/US5AK5SJ/US5AK5SJ.000")).unwrap();
    let vessel = VesselProfile::new(2.0);
    let set = DangerSet::of_chart(&a, &vessel);
    assert!(set.fits(&vessel.clone().with_clearance(50.0)));
    // Same safety depth, split otherwise between draft and under-keel clearance: fits.
    assert!(set.fits(&VesselProfile::new(1.5).with_ukc(0.5)));
    let spec = GridSpec::metres(50.0);
    for other in [
        VesselProfile::new(3.0),
        VesselProfile::new(2.0).with_air_draft(10.0),
        VesselProfile {
            unknown_depth_dangerous: false,
            ..VesselProfile::new(2.0)
        },
        VesselProfile {
            areas: encroute_grid::AreaPolicy::new().allow(encroute_grid::AreaSelector::Restrn(7)),
            ..VesselProfile::new(2.0)
        },
    ] {
        assert!(!set.fits(&other));
        let err = build_classified(&[(&a, &set)], &other, &spec).unwrap_err();
        assert!(
            matches!(
                &err,
                GridError::InvalidInput {
                    kind: encroute_grid::error::InputKind::SetVessel { .. }
                }
            ),
            "{err}"
        );
        let err = build_optimistic_classified(&[(&a, &set)], &other, &spec).unwrap_err();
        assert!(matches!(err, GridError::InvalidInput { .. }), "{err}");
    }
    // The set of one chart with another chart.
    let err = build_classified(&[(&b, &set)], &vessel, &spec).unwrap_err();
    assert!(matches!(err, GridError::InvalidInput { .. }), "{err}");
}
