//! The route check on real charts: US4MD81M (band 4, with its updates) and US5MD1MC (band 5,
//! Annapolis), with each reported distance checked against geographiclib's inverse between
//! the reported points and against a brute-force search on finely densified geometry.

use std::sync::OnceLock;

use encroute_check::{
    check, CheckOptions, DangerFinding, Overlap, Route, RouteCheck, Side, Waypoint,
};
use encroute_grid::VesselProfile;
use encroute_s57::{Chart, Geometry, LonLat, ObjectClass};
use geographiclib_rs::{Geodesic, InverseGeodesic};

fn data() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data")
}

fn us4() -> &'static Chart {
    static C: OnceLock<Chart> = OnceLock::new();
    C.get_or_init(|| encroute_s57::open(format!("{}/noaa/US4MD81M/US4MD81M.000", data())).unwrap())
}

fn us5() -> &'static Chart {
    static C: OnceLock<Chart> = OnceLock::new();
    C.get_or_init(|| {
        encroute_s57::open(format!("{}/noaa-cells/US5MD1MC/US5MD1MC.000", data())).unwrap()
    })
}

/// Draft 2.5 m, under-keel clearance 0.5 m (safety depth 3 m), clearance 30 m.
fn vessel() -> VesselProfile {
    VesselProfile::new(2.5).with_ukc(0.5).with_clearance(30.0)
}

/// A route through (lat, lon) pairs.
fn route(pts: &[(f64, f64)]) -> Route {
    Route::through(pts.iter().map(|&(lat, lon)| LonLat::new(lon, lat))).unwrap()
}

fn run(charts: &[&Chart], pts: &[(f64, f64)], overlap: Overlap) -> RouteCheck {
    let options = CheckOptions::new(vessel()).with_overlap(overlap);
    check(charts, &route(pts), &options).unwrap()
}

fn geodesic(a: LonLat, b: LonLat) -> f64 {
    Geodesic::wgs84().inverse(a.lat, a.lon, b.lat, b.lon)
}

/// The points of a → b, straight in longitude/latitude, every `step_m` metres or closer.
fn densify(a: LonLat, b: LonLat, step_m: f64) -> Vec<LonLat> {
    let n = (geodesic(a, b) / step_m).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| {
            let t = i as f64 / n as f64;
            LonLat::new(a.lon + t * (b.lon - a.lon), a.lat + t * (b.lat - a.lat))
        })
        .collect()
}

/// The reported distance is the geodesic distance between the reported points.
fn assert_consistent(d: &DangerFinding) {
    let g = geodesic(d.on_leg, d.on_danger);
    assert!((g - d.distance_m).abs() < 1e-6, "{d:?}: inverse gives {g}");
}

/// Brute force: the smallest geodesic distance between points every 5 cm of the leg and of
/// the feature's edges, both within `near_m` of `around`.
fn brute_force(leg: (LonLat, LonLat), geometry: &Geometry, around: LonLat, near_m: f64) -> f64 {
    let leg_pts: Vec<LonLat> = densify(leg.0, leg.1, 0.05)
        .into_iter()
        .filter(|p| geodesic(*p, around) <= near_m)
        .collect();
    let mut feature_pts = Vec::new();
    let mut edges = |chain: &[LonLat]| {
        for e in chain.windows(2) {
            if geodesic(e[0], around).min(geodesic(e[1], around)) < near_m + geodesic(e[0], e[1]) {
                let pts = densify(e[0], e[1], 0.05);
                feature_pts.extend(pts.into_iter().filter(|p| geodesic(*p, around) <= near_m));
            }
        }
    };
    match geometry {
        Geometry::Point(p) => feature_pts.push(*p),
        Geometry::Soundings(_) | Geometry::None => {}
        Geometry::Line(chains) => chains.iter().for_each(|c| edges(c)),
        Geometry::Area(polys) => {
            for p in polys {
                edges(&p.exterior);
                p.holes.iter().for_each(|h| edges(h));
            }
        }
    }
    let mut best = f64::INFINITY;
    for q in &feature_pts {
        for p in &leg_pts {
            // A cheap bound first: a degree of latitude is more than 110 km.
            if (p.lat - q.lat).abs() * 110_000.0 <= best {
                best = best.min(geodesic(*p, *q));
            }
        }
    }
    best
}

#[test]
fn a_route_past_a_wreck_of_unknown_depth_finds_it_inside_the_clearance() {
    // 1.1 km north along the meridian 19 m east of wreck RCID 3754 (no VALSOU, CATWRK 2).
    let pts = [(38.644102, -76.395619), (38.654102, -76.395619)];
    let r = run(&[us4()], &pts, Overlap::BestScale);
    assert!(!r.is_clean());
    let found: Vec<_> = r.dangers().collect();
    assert_eq!(found.len(), 1, "{found:#?}");
    let (leg, d) = found[0];
    assert_eq!(leg, 0);
    assert_eq!(
        (d.class, d.rcid, d.cell.as_str()),
        (ObjectClass::WRECKS, 3754, "US4MD81M")
    );
    assert_eq!(d.why, "wreck of unknown depth (no VALSOU)");
    assert!(!d.crossed);
    assert_eq!(d.side, Side::Port); // west of a leg sailed north
    assert_consistent(d);
    let wreck = LonLat::new(-76.3958395, 38.6491018);
    assert!(geodesic(d.on_danger, wreck) < 1e-3);
    assert!((d.on_leg.lon + 76.395619).abs() < 1e-9, "{:?}", d.on_leg);
    let feature = &us4().features[d.feature];
    let brute = brute_force(
        (
            LonLat::new(-76.395619, 38.644102),
            LonLat::new(-76.395619, 38.654102),
        ),
        &feature.geometry,
        wreck,
        100.0,
    );
    // (Every point of the leg within 100 m of the wreck was tried.)
    assert!(
        (d.distance_m - brute).abs() < 0.01,
        "{} vs brute force {brute}",
        d.distance_m
    );
    assert!((d.distance_m - 19.195).abs() < 0.01, "{}", d.distance_m);
    // The nearest danger of the route is the wreck itself.
    let c = r.clearance.as_ref().unwrap();
    assert_eq!((c.leg, c.danger.rcid), (0, 3754));
    // With a corridor of 15 m the wreck is outside it, but still the true clearance.
    let narrow = CheckOptions::new(vessel()).with_corridor(15.0);
    let r = check(&[us4()], &route(&pts), &narrow).unwrap();
    assert!(r.is_clean());
    assert_eq!(r.clearance.unwrap().danger.rcid, 3754);
    // The leg's own cross-track distances (as RTZ gives them) decide, side by side: the
    // wreck lies 19.2 m to port, so 15 m to port misses it however wide starboard is, and
    // 25 m to port finds it.
    let with_xtd = |port: f64, starboard: f64| {
        let mut to = Waypoint::at(LonLat::new(-76.395619, 38.654102));
        to.xtd_port_m = Some(port);
        to.xtd_starboard_m = Some(starboard);
        let from = Waypoint::at(LonLat::new(-76.395619, 38.644102));
        let route = Route::new(None, vec![from, to]).unwrap();
        check(&[us4()], &route, &CheckOptions::new(vessel())).unwrap()
    };
    assert!(with_xtd(15.0, 100.0).is_clean());
    let r = with_xtd(25.0, 5.0);
    assert_eq!(r.legs[0].dangers.len(), 1);
    assert_eq!((r.legs[0].port_m, r.legs[0].starboard_m), (25.0, 5.0));
}

#[test]
fn a_route_through_a_shoal_crosses_the_depth_area() {
    // East along 38.6° N into depth area RCID 4302 (DRVAL1 1.8 m < 3 m).
    let pts = [(38.60, -76.42), (38.60, -76.40)];
    let r = run(&[us4()], &pts, Overlap::BestScale);
    let found: Vec<_> = r.dangers().map(|(_, d)| d).collect();
    assert_eq!(found.len(), 1, "{found:#?}");
    let d = found[0];
    assert_eq!(
        (d.class, d.rcid, d.cell.as_str()),
        (ObjectClass::DEPARE, 4302, "US4MD81M")
    );
    assert_eq!(d.why, "depth area DRVAL1 1.8 m < safety depth 3 m");
    assert!(d.crossed);
    assert_eq!((d.distance_m, d.side), (0.0, Side::OnLeg));
    // Where the leg enters the area: on the leg, on the area's boundary.
    assert!((d.on_leg.lat - 38.60).abs() < 1e-9);
    assert!((d.on_leg.lon + 76.400_89).abs() < 1e-5, "{:?}", d.on_leg);
    let feature = &us4().features[d.feature];
    let brute = brute_force(
        (LonLat::new(-76.42, 38.60), LonLat::new(-76.40, 38.60)),
        &feature.geometry,
        d.on_leg,
        50.0,
    );
    assert!(brute < 0.05, "brute force {brute}");
    assert_eq!(r.clearance.unwrap().distance_m(), 0.0);
}

#[test]
fn a_route_over_land_is_reported_on_both_cells() {
    // Across Kent Island on US4MD81M.
    let r = run(
        &[us4()],
        &[(38.98, -76.36), (38.98, -76.30)],
        Overlap::BestScale,
    );
    let land: Vec<_> = r
        .dangers()
        .map(|(_, d)| d)
        .filter(|d| d.class == ObjectClass::LNDARE)
        .collect();
    assert_eq!(land.len(), 1);
    assert_eq!(
        (land[0].rcid, land[0].cell.as_str(), land[0].why.as_str()),
        (5096, "US4MD81M", "land")
    );
    assert!(land[0].crossed);
    assert!(
        (land[0].on_leg.lon + 76.330_536).abs() < 1e-5,
        "{:?}",
        land[0].on_leg
    );
    // Across the Annapolis peninsula on US5MD1MC: the leg starts on land (RCID 2633), so it
    // meets it at its first point.
    let r = run(
        &[us5()],
        &[(38.975, -76.455), (38.975, -76.48)],
        Overlap::BestScale,
    );
    let land: Vec<_> = r
        .dangers()
        .map(|(_, d)| d)
        .filter(|d| d.class == ObjectClass::LNDARE)
        .collect();
    let rcids: Vec<u32> = land.iter().map(|d| d.rcid).collect();
    assert!(rcids.contains(&2633) && rcids.contains(&2619), "{rcids:?}");
    let start = land.iter().find(|d| d.rcid == 2633).unwrap();
    assert_eq!(start.on_leg, LonLat::new(-76.455, 38.975));
    assert!(land.iter().all(|d| d.cell == "US5MD1MC" && d.crossed));
}

#[test]
fn a_clean_route_has_no_finding_and_names_its_chart() {
    let pts = [(38.85, -76.40), (38.90, -76.40)];
    let r = run(&[us4()], &pts, Overlap::BestScale);
    assert!(r.is_clean(), "{:#?}", r.dangers().collect::<Vec<_>>());
    let parts = &r.legs[0].coverage;
    assert_eq!(parts.len(), 1);
    let g = parts[0].governing.as_ref().unwrap();
    assert_eq!((g.name.as_str(), g.usage, g.scale), ("US4MD81M", 4, 80_000));
    assert_eq!((g.edition, g.update), (31, 3));
    assert!(!g.catzoc.is_empty());
    assert!((parts[0].to_m - r.legs[0].length_m).abs() < 1e-6);
    // Its true clearance is far outside the corridor: depth area 3872, about 1 km away.
    let c = r.clearance.unwrap();
    assert_eq!((c.danger.class, c.danger.rcid), (ObjectClass::DEPARE, 3872));
    assert!(
        (c.distance_m() - 1022.79).abs() < 0.01,
        "{}",
        c.distance_m()
    );
    assert_consistent(&c.danger);
}

/// The route `plan route` finds into Annapolis harbour on both cells (draft 2.5, ukc 0.5,
/// clearance 30, 10 m cells).
const ANNAPOLIS: [(f64, f64); 10] = [
    (38.92999007379532, -76.40003041700214),
    (38.968570378706616, -76.45973645645688),
    (38.97198763415319, -76.46401336313912),
    (38.97639006686886, -76.47221652050486),
    (38.976389409250125, -76.47267811816617),
    (38.9764793220703, -76.47279372863908),
    (38.97647915726568, -76.4729091281973),
    (38.97656906985464, -76.47302473910784),
    (38.97647516772005, -76.47567871730942),
    (38.97620325353093, -76.47683206408257),
];

#[test]
fn best_scale_and_union_differ_under_the_harbour_cell() {
    let charts = [us4(), us5()];
    // Best scale: the band-4 depth area of DRVAL1 0 m under the harbour cell does not count.
    let best = run(&charts, &ANNAPOLIS, Overlap::BestScale);
    assert!(best.is_clean(), "{:#?}", best.dangers().collect::<Vec<_>>());
    // Its true clearance: 56.3 m (GDAL's geometry), not the 7.07 m of the grid.
    let c = best.clearance.as_ref().unwrap();
    assert_eq!(
        (c.danger.class, c.danger.rcid, c.danger.cell.as_str()),
        (ObjectClass::DEPARE, 2166, "US5MD1MC")
    );
    assert!((c.distance_m() - 56.3).abs() < 0.05, "{}", c.distance_m());
    assert_consistent(&c.danger);
    let (a, b) = (ANNAPOLIS[c.leg], ANNAPOLIS[c.leg + 1]);
    let brute = brute_force(
        (LonLat::new(a.1, a.0), LonLat::new(b.1, b.0)),
        &us5().features[c.danger.feature].geometry,
        c.danger.on_danger,
        150.0,
    );
    assert!(
        (brute - c.distance_m()).abs() < 0.01,
        "{} vs brute force {brute}",
        c.distance_m()
    );
    // The harbour cell governs the end of the route, the band-4 cell its start.
    let first = best.legs[0].coverage[0].governing.as_ref().unwrap();
    assert_eq!(first.name, "US4MD81M");
    let last = best.legs.last().unwrap().coverage.last().unwrap();
    assert_eq!(last.governing.as_ref().unwrap().name, "US5MD1MC");
    assert!(best.legs.iter().all(|l| l.uncovered().next().is_none()));

    // Union: every leg crosses band-4 depth area 3870.
    let union = run(&charts, &ANNAPOLIS, Overlap::Union);
    assert!(!union.is_clean());
    for leg in &union.legs {
        let d = leg
            .dangers
            .iter()
            .find(|d| d.rcid == 3870 && d.cell == "US4MD81M");
        let d = d.unwrap_or_else(|| panic!("leg {}: {:#?}", leg.index, leg.dangers));
        assert!(d.crossed && d.distance_m == 0.0);
        assert_eq!(d.why, "depth area DRVAL1 0 m < safety depth 3 m");
    }
    assert_eq!(union.clearance.unwrap().distance_m(), 0.0);
}

#[test]
fn a_leg_outside_every_chart_is_a_danger() {
    // From the harbour cell's coverage out past its eastern edge, on that cell alone.
    let r = run(
        &[us5()],
        &[(38.95, -76.43), (38.95, -76.41)],
        Overlap::BestScale,
    );
    let parts = &r.legs[0].coverage;
    assert_eq!(parts.len(), 2, "{parts:#?}");
    assert_eq!(parts[0].governing.as_ref().unwrap().name, "US5MD1MC");
    assert!(parts[1].governing.is_none());
    assert!(
        (parts[1].from.lon + 76.425).abs() < 1e-6,
        "{:?}",
        parts[1].from
    );
    assert!(!r.is_clean());
}

#[test]
fn point_dangers_of_the_band_4_cell_unmatched_under_the_harbour_cell() {
    let charts = [us4(), us5()];
    let found = encroute_check::unmatched_dangers(&charts, &vessel(), 100.0).unwrap();
    assert!(!found.is_empty());
    let sets: Vec<_> = charts
        .iter()
        .map(|c| encroute_grid::DangerSet::of_chart(c, &vessel()))
        .collect();
    // The harbour cell's point dangers, by class, for an independent look.
    let harbour_points = |class: ObjectClass| -> Vec<LonLat> {
        sets[1]
            .dangers()
            .iter()
            .filter(|d| us5().features[d.feature].objl == class)
            .filter_map(|d| match (d.point, &us5().features[d.feature].geometry) {
                (Some(p), _) => Some(p),
                (None, Geometry::Point(p)) => Some(*p),
                _ => None,
            })
            .collect()
    };
    for u in &found {
        assert_eq!(
            (u.chart, u.cell.as_str(), u.under.as_str()),
            (0, "US4MD81M", "US5MD1MC")
        );
        // Inside the harbour cell's coverage box.
        assert!(
            (-76.5..=-76.425).contains(&u.position.lon)
                && (38.925..=39.0).contains(&u.position.lat)
        );
        let nearest = harbour_points(u.class)
            .iter()
            .map(|&q| geodesic(u.position, q))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest > 100.0,
            "{u:?}: a harbour {:?} is {nearest} m away",
            u.class
        );
    }
    // A pile and one shallow sounding (0.3 m) of the band-4 cell.
    let what: Vec<_> = found
        .iter()
        .map(|u| (u.class, u.rcid, u.why.as_str()))
        .collect();
    assert_eq!(
        what,
        [
            (ObjectClass::PILPNT, 7437, "pile"),
            (
                ObjectClass::SOUNDG,
                7839,
                "sounding 0.3 m < safety depth 3 m"
            )
        ],
        "{found:#?}"
    );
    // Farther than any two points of the harbour cell, everything has a match but what the
    // harbour cell has no danger of the same class for at all.
    let all = encroute_check::unmatched_dangers(&charts, &vessel(), 20_000.0).unwrap();
    assert!(all.iter().all(|u| harbour_points(u.class).is_empty()
        && sets[1]
            .dangers()
            .iter()
            .all(|d| us5().features[d.feature].objl != u.class)));
}

#[test]
fn a_route_under_the_bay_bridge_reports_its_vertical_clearance() {
    use encroute_check::Severity;
    // Due south under the Chesapeake Channel spans of the Bay Bridge (VERCLR 55.4 m).
    let pts = [(38.9975, -76.3819), (38.9915, -76.3819)];
    let cases = [
        (None, Severity::Warning, None),
        (Some(20.0), Severity::Information, Some(35.4)),
        (Some(60.0), Severity::Danger, Some(-4.6)),
    ];
    for (air, severity, margin) in cases {
        let v = match air {
            Some(a) => vessel().with_air_draft(a),
            None => vessel(),
        };
        let report = check(&[us4()], &route(&pts), &CheckOptions::new(v)).unwrap();
        let under: Vec<_> = report.overhead().map(|(_, o)| (o.class, o.rcid)).collect();
        assert_eq!(
            under,
            [(ObjectClass::BRIDGE, 3223), (ObjectClass::BRIDGE, 3227)],
            "air draft {air:?}"
        );
        let along: Vec<f64> = report.overhead().map(|(_, o)| o.along_m).collect();
        assert!(along[0] < along[1], "{along:?}");
        for (_, o) in report.overhead() {
            let c = o.clearance.unwrap();
            assert_eq!(
                (c.attribute.to_string().as_str(), c.metres),
                ("VERCLR", 55.4)
            );
            assert_eq!(o.air_draft_m, air);
            match (o.margin_m(), margin) {
                (Some(m), Some(want)) => assert!((m - want).abs() < 1e-9, "{m} against {want}"),
                (m, want) => assert_eq!(m, want),
            }
            assert_eq!(o.severity(), severity);
        }
        // Where the leg passes under span 3223: its line from (-76.384577, 38.9950684) to
        // (-76.3791877, 38.9938213) at 76.3819° W.
        let first = report.overhead().next().unwrap().1;
        assert!(
            (first.on_leg.lat - 38.99445).abs() < 1e-4,
            "{:?}",
            first.on_leg
        );
        assert!((first.on_leg.lon + 76.3819).abs() < 1e-6);
        // Too low for the air draft: a danger of the leg too, crossed; else no danger.
        let dangers: Vec<_> = report.dangers().map(|(_, d)| (d.rcid, d.crossed)).collect();
        let want: &[(u32, bool)] = if severity == Severity::Danger {
            &[(3223, true), (3227, true)]
        } else {
            &[]
        };
        assert_eq!(dangers, want, "air draft {air:?}");
        assert_eq!(report.severity(), severity, "air draft {air:?}");
        assert_eq!(report.is_clean(), severity != Severity::Danger);
    }
}

#[test]
fn a_band_4_pile_the_harbour_cell_does_not_chart_is_listed_for_review() {
    use encroute_check::Severity;
    let charts = [us4(), us5()];
    let pile = encroute_check::unmatched_dangers(&charts, &vessel(), 100.0)
        .unwrap()
        .into_iter()
        .find(|u| u.rcid == 7437)
        .unwrap();
    // Northbound, 20 m east of the pile: it lies 20 m to port, inside the 30 m corridor.
    let east = 20.0 / (111_320.0 * pile.position.lat.to_radians().cos());
    let lon = pile.position.lon + east;
    let pts = [
        (pile.position.lat - 0.002, lon),
        (pile.position.lat + 0.002, lon),
    ];
    let best = run(&charts, &pts, Overlap::BestScale);
    let review: Vec<_> = best.review().map(|(_, r)| r).collect();
    let r = review
        .iter()
        .find(|r| r.danger.rcid == 7437)
        .unwrap_or_else(|| panic!("{review:#?}"));
    assert_eq!(
        (r.danger.class, r.danger.cell.as_str(), r.under.as_str()),
        (ObjectClass::PILPNT, "US4MD81M", "US5MD1MC")
    );
    assert_eq!(r.danger.side, Side::Port);
    assert!(
        (r.danger.distance_m - 20.0).abs() < 0.5,
        "{}",
        r.danger.distance_m
    );
    assert_consistent(&r.danger);
    assert_eq!(r.severity(), Severity::Warning);
    // Best scale does not count it as a danger; union does, and has nothing to review.
    assert!(best
        .dangers()
        .all(|(_, d)| d.rcid != 7437 || d.cell != "US4MD81M"));
    let union = run(&charts, &pts, Overlap::Union);
    assert_eq!(union.review().count(), 0);
    assert!(union
        .dangers()
        .any(|(_, d)| (d.rcid, d.cell.as_str()) == (7437, "US4MD81M")));
    // A matching distance wider than the pile's distance to the harbour cell's nearest pile
    // takes it off the list.
    let options = CheckOptions::new(vessel()).with_reconcile(20_000.0);
    let wide = check(&charts, &route(&pts), &options).unwrap();
    assert!(wide.review().all(|(_, r)| r.danger.rcid != 7437));
}

#[test]
fn a_negative_matching_distance_is_refused() {
    let options = CheckOptions::new(vessel()).with_reconcile(-1.0);
    let err = check(
        &[us4()],
        &route(&[(38.7, -76.35), (38.74, -76.37)]),
        &options,
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("distance to a matching danger"),
        "{err}"
    );
}

/// The plane distance, metres, between two polylines (vertex to segment both ways, in an
/// equirectangular plane at `lat0`: within a few millimetres over the metres compared here);
/// 0 when they cross.
fn polyline_gap_m(a: &[LonLat], b: &[LonLat], lat0: f64) -> f64 {
    let k = lat0.to_radians().cos();
    let xy = |p: LonLat| (p.lon * 111_320.0 * k, p.lat * 110_574.0);
    let seg = |p: (f64, f64), s0: (f64, f64), s1: (f64, f64)| {
        let (dx, dy) = (s1.0 - s0.0, s1.1 - s0.1);
        let l2 = dx * dx + dy * dy;
        let t = if l2 == 0.0 {
            0.0
        } else {
            (((p.0 - s0.0) * dx + (p.1 - s0.1) * dy) / l2).clamp(0.0, 1.0)
        };
        ((p.0 - s0.0 - t * dx).powi(2) + (p.1 - s0.1 - t * dy).powi(2)).sqrt()
    };
    let one_way = |a: &[LonLat], b: &[LonLat]| {
        a.iter()
            .flat_map(|&p| b.windows(2).map(move |w| seg(xy(p), xy(w[0]), xy(w[1]))))
            .fold(f64::INFINITY, f64::min)
    };
    one_way(a, b).min(one_way(b, a))
}

#[test]
fn line_dangers_of_the_band_4_cell_are_matched_against_the_harbour_cells_lines() {
    let charts = [us4(), us5()];
    let at = |m: f64| encroute_check::unmatched_dangers(&charts, &vessel(), m).unwrap();
    let lines = |m: f64| -> Vec<(ObjectClass, u32)> {
        at(m)
            .iter()
            .filter(|u| !u.point)
            .map(|u| (u.class, u.rcid))
            .collect()
    };
    // Within 10 m, two shoreline constructions of the band-4 cell have no counterpart in the
    // harbour cell; within 30 m every line and area has one.
    assert_eq!(
        lines(10.0),
        [(ObjectClass::SLCONS, 2616), (ObjectClass::SLCONS, 2892)]
    );
    assert!(lines(30.0).is_empty());
    // Independently: those two lines are more than 10 m from every shoreline construction of
    // the harbour cell, and one of them is within 30 m.
    let chains = |c: &Chart, rcid: Option<u32>| -> Vec<Vec<LonLat>> {
        c.features
            .iter()
            .filter(|f| f.objl == ObjectClass::SLCONS && rcid.is_none_or(|r| f.rcid == r))
            .flat_map(|f| match &f.geometry {
                Geometry::Line(ch) => ch.clone(),
                Geometry::Area(p) => p.iter().map(|p| p.exterior.clone()).collect(),
                _ => Vec::new(),
            })
            .collect()
    };
    let harbour = chains(us5(), None);
    for rcid in [2616, 2892] {
        let gap = chains(us4(), Some(rcid))
            .iter()
            .flat_map(|a| harbour.iter().map(move |b| polyline_gap_m(a, b, 38.95)))
            .fold(f64::INFINITY, f64::min);
        assert!((10.0..30.0).contains(&gap), "SLCONS {rcid}: {gap} m");
    }
}
