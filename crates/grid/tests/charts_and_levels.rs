//! Several charts without merging them, and the optimistic coarse level.

mod common;

use common::{connected, data};
use encroute_grid::{build, build_charts, build_optimistic, GridSpec, VesselProfile};
use encroute_s57::{
    open_any, CellInfo, Chart, Feature, Geometry, LonLat, ObjectClass, OpenOptions, Polygon,
    Primitive,
};

#[test]
fn separate_charts_give_the_grid_of_the_merged_chart() {
    let (si, sj) = (
        data("noaa/US5AK5SI/US5AK5SI.000"),
        data("noaa/US5AK5SJ/US5AK5SJ.000"),
    );
    let a = encroute_s57::open(&si).unwrap();
    let b = encroute_s57::open(&sj).unwrap();
    let merged = open_any(&[&si, &sj], &OpenOptions::default()).unwrap();
    let names: Vec<&str> = merged.cells.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["US5AK5SI", "US5AK5SJ"]);
    let vessel = VesselProfile::new(2.0).with_clearance(60.0);
    let spec = GridSpec::metres(50.0);
    let separate = build_charts(&[&a, &b], &vessel, &spec).unwrap();
    let together = build(&merged, &vessel, &spec).unwrap();
    assert_eq!(
        (separate.width(), separate.height()),
        (together.width(), together.height())
    );
    let mut named = std::collections::BTreeSet::new();
    for i in 0..together.len() {
        assert_eq!(separate.is_blocked(i), together.is_blocked(i), "cell {i}");
        assert_eq!(separate.reason(i), together.reason(i), "cell {i}");
        if let Some(encroute_grid::BlockCause::Danger { cell_name, .. }) =
            together.reason(i).map(encroute_grid::BlockCause::origin)
        {
            named.insert(cell_name.clone());
        }
    }
    // Both cells' dangers block cells, each under its own name.
    assert!(
        named.contains("US5AK5SI") && named.contains("US5AK5SJ"),
        "{named:?}"
    );
    assert_eq!(separate, together);
}

fn rect(w: f64, s: f64, e: f64, n: f64) -> Polygon {
    let ring = [(w, s), (e, s), (e, n), (w, n), (w, s)];
    Polygon {
        exterior: ring.iter().map(|&(x, y)| LonLat::new(x, y)).collect(),
        holes: vec![],
    }
}

fn land(rcid: u32, p: Polygon) -> Feature {
    Feature {
        cell: 0,
        rcid,
        prim: Primitive::Area,
        grup: 1,
        objl: ObjectClass::LNDARE,
        rver: 1,
        agen: 550,
        fidn: rcid,
        fids: 1,
        attributes: vec![],
        related: vec![],
        geometry: Geometry::Area(vec![p]),
    }
}

#[test]
fn the_optimistic_level_keeps_a_channel_narrower_than_its_cells() {
    let (w, s, e, n) = (-76.40, 38.60, -76.30, 38.70);
    // 60 m of water between two islands that reach across the whole chart.
    let lat = 38.65f64;
    let deg_per_m = 1.0 / (111_320.0 * lat.to_radians().cos());
    let (x0, x1) = (-76.35, -76.35 + 60.0 * deg_per_m);
    let cell = CellInfo {
        name: "XX5CHAN1".into(),
        path: "XX5CHAN1.000".into(),
        updates: vec![],
        edition: 1,
        update: 0,
        issue_date: String::new(),
        update_date: String::new(),
        intended_usage: 5,
        scale: 20_000,
        comf: 10_000_000,
        somf: 10,
        bbox: Some(encroute_s57::BBox::new(w, s, e, n)),
        coverage: vec![rect(w, s, e, n)],
    };
    let chart = Chart {
        cells: vec![cell],
        features: vec![
            land(1, rect(w, 38.63, x0, 38.67)),
            land(2, rect(x1, 38.63, e, 38.67)),
        ],
        problems: vec![],
    };
    let vessel = VesselProfile::new(2.0);
    let spec = GridSpec::metres(200.0);
    let mid = (x0 + x1) / 2.0;
    let ends = |g: &encroute_grid::NavGrid| {
        (
            g.cell_of(LonLat::new(mid, 38.69)).unwrap(),
            g.cell_of(LonLat::new(mid, 38.61)).unwrap(),
        )
    };
    let coarse = build_optimistic(&[&chart], &vessel, &spec).unwrap();
    let (a, b) = ends(&coarse);
    assert!(
        connected(&coarse, a, b),
        "the optimistic level lost the channel"
    );
    // Deep inside the islands it is still blocked, as land.
    let i = coarse
        .index(coarse.cell_of(LonLat::new(-76.38, 38.65)).unwrap())
        .unwrap();
    assert!(matches!(
        coarse.reason(i),
        Some(encroute_grid::BlockCause::Danger {
            class: ObjectClass::LNDARE,
            ..
        })
    ));
    let conservative = build(&chart, &vessel, &spec).unwrap();
    let (a, b) = ends(&conservative);
    assert!(
        !connected(&conservative, a, b),
        "a 60 m channel in 200 m cells"
    );
}

#[test]
fn every_free_fine_cell_lies_in_a_free_optimistic_square() {
    let chart = encroute_s57::open(data("noaa/US4MD81M/US4MD81M.000")).unwrap();
    let vessel = VesselProfile::new(2.5).with_ukc(0.5);
    let bbox = |spec: GridSpec| spec.with_bbox(38.6, -76.45, 38.7, -76.35);
    let fine = build(&chart, &vessel, &bbox(GridSpec::metres(50.0))).unwrap();
    let coarse = build_optimistic(&[&chart], &vessel, &bbox(GridSpec::metres(400.0))).unwrap();
    let (mut free, mut wrong) = (0, Vec::new());
    for i in (0..fine.len()).filter(|&i| !fine.is_blocked(i)) {
        free += 1;
        let cell = fine.cell(i);
        let p = fine
            .frame()
            .to_lonlat(f64::from(cell.col) + 0.5, f64::from(cell.row) + 0.5);
        let blocked = coarse
            .cell_of(p)
            .and_then(|c| coarse.index(c))
            .is_none_or(|j| coarse.is_blocked(j));
        if blocked {
            wrong.push(cell);
        }
    }
    assert!(
        wrong.is_empty(),
        "{} free cells in blocked squares: {:?}",
        wrong.len(),
        &wrong[..wrong.len().min(10)]
    );
    // Meaningful: much water, and the coarse level still blocks land.
    assert!(
        free > 1000 && coarse.blocked_count() > 0,
        "{free} free, {} blocked",
        coarse.blocked_count()
    );
}
