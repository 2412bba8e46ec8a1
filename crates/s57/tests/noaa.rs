//! Decoding the NOAA cells in `tests/data/noaa`: counts against DSSI, DSID and DSPM values,
//! and the changes the US4MD81M update chain makes (found by diffing the files record by
//! record with an independent reader).

use std::path::{Path, PathBuf};

use encroute_s57::{
    decode_records, open, open_with, AttrValue, AttributeCode, Chart, Feature, Geometry,
    ObjectClass, OpenOptions, Primitive, Severity,
};

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/noaa")
        .join(rel)
}

const US4MD81M: &str = "US4MD81M/US4MD81M.000";

fn feature(chart: &Chart, rcid: u32) -> Option<&Feature> {
    chart.features.iter().find(|f| f.rcid == rcid)
}

fn text(f: &Feature, code: u16) -> Option<&str> {
    f.attribute(AttributeCode(code)).map(|a| a.raw.as_str())
}

#[test]
fn record_counts_match_dssi() {
    let path = data(US4MD81M);
    let bytes = std::fs::read(&path).unwrap();
    let mut problems = Vec::new();
    let cell = decode_records(&path, &bytes, &[], &mut problems).unwrap();
    assert!(problems.is_empty(), "{problems:?}");
    let r = &cell.records;
    let d = &r.dsid;
    let count = |rcnm| r.vectors.keys().filter(|k| k.0 == rcnm).count() as u32;
    assert_eq!(
        (d.noin, d.nocn, d.noed, d.nofa),
        (count(110), count(120), count(130), 0)
    );
    assert_eq!(
        (d.nomr + d.nocr + d.nogr + d.nolr) as usize,
        r.features.len()
    );
    assert!(d.noed > 1000 && d.noin > 1000, "{d:?}");
    assert_eq!(r.vectors.len() as u32, d.noin + d.nocn + d.noed);
    // DSID and DSPM as stored.
    assert_eq!(d.dsnm, "US4MD81M.000");
    assert_eq!((d.edtn.as_str(), d.updn.as_str()), ("31", "0"));
    assert_eq!((d.expp, d.intu, d.agen), (1, 4, 550));
    assert_eq!(d.isdt, "20250722");
    assert_eq!(d.sted, "03.1");
    assert_eq!((d.aall, d.nall), (1, 1));
    assert_eq!(
        (r.dspm.comf, r.dspm.somf, r.dspm.cscl),
        (10_000_000, 10, 80_000)
    );
    assert_eq!((r.dspm.hdat, r.dspm.duni, r.dspm.coun), (2, 1, 1));
}

#[test]
fn base_without_updates() {
    let chart = open_with(data(US4MD81M), &OpenOptions::new().apply_updates(false)).unwrap();
    let cell = &chart.cells[0];
    assert_eq!(cell.name, "US4MD81M");
    assert_eq!((cell.edition, cell.update), (31, 0));
    assert!(cell.updates.is_empty() && cell.update_date.is_empty());
    assert_eq!(
        (cell.scale, cell.comf, cell.somf, cell.intended_usage),
        (80_000, 10_000_000, 10, 4)
    );
    // The README's extent: 38.37–39.03 N, 76.58–76.06 W, inside the coordinates' bbox.
    let [w, s, e, n] = cell.bbox.unwrap().to_array();
    assert!(
        w < -76.58 && e > -76.06 && s < 38.37 && n > 39.03,
        "{:?}",
        cell.bbox
    );
    assert!(e - w < 1.0 && n - s < 1.0);
    assert!(!cell.coverage.is_empty());
    // Soundings deleted by .001 are still there.
    assert_eq!(feature(&chart, 7857).unwrap().objl, ObjectClass::SOUNDG);
    assert!(feature(&chart, 7924).is_none());
    assert_eq!(feature(&chart, 3942).unwrap().rver, 1);
}

#[test]
fn update_chain_is_applied_in_order() {
    let base = open_with(data(US4MD81M), &OpenOptions::new().apply_updates(false)).unwrap();
    let chart = open(data(US4MD81M)).unwrap();
    let cell = &chart.cells[0];
    assert_eq!(cell.update, 3);
    assert_eq!(cell.updates.len(), 3);
    assert!(cell.updates[2].ends_with("US4MD81M.003"));
    assert_eq!(cell.issue_date, "20250722");
    assert_eq!(cell.update_date, "20250923");
    let errors: Vec<_> = chart
        .problems
        .iter()
        .filter(|p| p.severity == Severity::Error)
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");

    // .001 deletes two soundings and inserts six (RCID 7918..=7923).
    assert!(feature(&chart, 7857).is_none() && feature(&chart, 7883).is_none());
    for rcid in 7918..=7923 {
        let f = feature(&chart, rcid).unwrap();
        assert_eq!(
            (f.objl, f.rver, f.prim),
            (ObjectClass::SOUNDG, 1, Primitive::Point)
        );
        assert!(
            matches!(&f.geometry, Geometry::Soundings(s) if !s.is_empty()),
            "{rcid}"
        );
    }
    assert_eq!(chart.features.len(), base.features.len() - 2 + 6 + 1);
    // .001 modifies DEPARE 3942 twice (RVER 2 then 3) through FSPC.
    assert_eq!(feature(&chart, 3942).unwrap().rver, 3);
    assert_ne!(
        feature(&chart, 3942).unwrap().geometry,
        feature(&base, 3942).unwrap().geometry
    );
    // .001 modifies DRGARE 4367: DRVAL1 becomes 1.6.
    let drg = feature(&chart, 4367).unwrap();
    assert_eq!(drg.objl, ObjectClass::DRGARE);
    assert_eq!(
        drg.attribute(AttributeCode::DRVAL1).unwrap().value,
        AttrValue::Float(1.6)
    );
    assert_ne!(
        feature(&base, 4367)
            .unwrap()
            .attribute(AttributeCode::DRVAL1)
            .unwrap()
            .value,
        AttrValue::Float(1.6)
    );
    // .002 inserts a wreck on a new isolated node.
    let wreck = feature(&chart, 7924).unwrap();
    assert_eq!(wreck.objl, ObjectClass::WRECKS);
    assert_eq!(wreck.attr_f64(AttributeCode::VALSOU), Some(11.9));
    assert_eq!(wreck.attr_list(AttributeCode::CATWRK), vec![2]);
    assert_eq!(wreck.attr_list(AttributeCode::WATLEV), vec![3]);
    assert_eq!(text(wreck, 148), Some("US,US,reprt,L-360-2025"));
    let Geometry::Point(p) = wreck.geometry else {
        panic!("{:?}", wreck.geometry)
    };
    assert!(
        p.lon > -76.7 && p.lon < -75.9 && p.lat > 38.3 && p.lat < 39.1,
        "{p:?}"
    );
    // .003 modifies light 564: LITCHR (107) becomes 28.
    let light = feature(&chart, 564).unwrap();
    assert_eq!((light.rver, text(light, 107)), (2, Some("28")));
    assert_eq!(
        light.attribute(AttributeCode(107)).unwrap().value,
        AttrValue::Enum(28)
    );
    assert_ne!(text(feature(&base, 564).unwrap(), 107), Some("28"));
}

#[test]
fn all_noaa_cells_decode_without_errors() {
    for cell in [
        US4MD81M,
        "US5AK5QG/US5AK5QG.000",
        "US5AK5SI/US5AK5SI.000",
        "US5AK5SJ/US5AK5SJ.000",
    ] {
        let chart = open(data(cell)).unwrap();
        let errors: Vec<_> = chart
            .problems
            .iter()
            .filter(|p| p.severity == Severity::Error)
            .collect();
        assert!(errors.is_empty(), "{cell}: {errors:#?}");
        // The only warnings: US4MD81M has two M_QUAL NATQUA values ",4" (an empty list
        // element), kept as text.
        for p in &chart.problems {
            assert!(p.message.contains("NATQUA value \",4\""), "{cell}: {p}");
        }
        let info = &chart.cells[0];
        assert_eq!(info.coverage.len(), 1, "{cell}");
        assert!(chart.features.len() > 500, "{cell}");
        let no_geometry = chart
            .features
            .iter()
            .filter(|f| f.prim != Primitive::None && f.geometry == Geometry::None)
            .count();
        assert_eq!(no_geometry, 0, "{cell}");
    }
}

#[test]
fn update_given_as_base_is_refused() {
    let e = open(data("US4MD81M/US4MD81M.001")).unwrap_err();
    assert!(matches!(e, encroute_s57::Error::InvalidInput { .. }), "{e}");
    let e = open(data("US4MD81M/NOPE.000")).unwrap_err();
    assert!(e.to_string().contains("NOPE.000"), "{e}");
}
