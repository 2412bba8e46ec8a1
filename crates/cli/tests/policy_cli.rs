//! The area policy on the command line: on US4MD81M the demo's pair keeps out of the military
//! practice areas where entry is restricted (MIPARE, RESTRN 8: cost × 3) and `--allow` brings
//! the shorter route through them back; bad overrides are usage errors.

mod common;

use common::{fails, json, ok, MD};
use serde_json::Value;

fn route(extra: &[&str]) -> Value {
    let mut args = vec![
        "route",
        MD,
        "--from",
        "38.990,-76.370",
        "--to",
        "38.410,-76.349",
        "--draft",
        "2.5",
        "--ukc",
        "0.5",
        "--cell",
        "50",
        "--json",
        "-q",
    ];
    args.extend_from_slice(extra);
    json(&ok(&args))
}

fn crossed(report: &Value, class: &str) -> usize {
    report["areas"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|a| a["class"] == class && a["crossed"] == true)
        .count()
}

#[test]
fn the_default_route_keeps_out_of_entry_restricted_areas_and_allow_brings_it_back() {
    // The search goes round the practice area (entry restricted, cost × 3); smoothing takes
    // no shortcut through it (rule 6 of the smoothing).
    let default = route(&[]);
    let allowed = route(&["--allow", "MIPARE,RESTRN=8"]);
    assert_eq!(crossed(&default, "MIPARE"), 0, "{:#}", default["areas"]);
    assert!(crossed(&allowed, "MIPARE") > 0, "{:#}", allowed["areas"]);
    let (d, a) = (
        default["distance_nm"].as_f64().unwrap(),
        allowed["distance_nm"].as_f64().unwrap(),
    );
    // Measured: 36.85 NM round the practice area, 35.38 NM through it.
    assert!(a + 1.0 < d && d < a + 2.5, "default {d} NM, allowed {a} NM");
    // The report lists the restricted areas crossed, with what they mean, and the zones of
    // confidence under each leg.
    let mipare = allowed["areas"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["class"] == "MIPARE")
        .unwrap();
    assert!(
        mipare["meaning"]
            .as_str()
            .unwrap()
            .contains("entry restricted"),
        "{mipare:#}"
    );
    let legs = default["legs"].as_array().unwrap();
    assert_eq!(
        legs.len(),
        default["waypoints"].as_array().unwrap().len() - 1
    );
    assert!(legs
        .iter()
        .all(|l| l["cells"] == serde_json::json!(["US4MD81M"])));
    assert!(legs
        .iter()
        .any(|l| !l["zoc"].as_array().unwrap().is_empty()));
}

#[test]
fn avoiding_cable_areas_blocks_them_and_the_zoc_margin_never_shortens_a_route() {
    let default = route(&[]);
    let avoid = route(&["--avoid", "CBLARE,PIPARE"]);
    assert_eq!(crossed(&avoid, "CBLARE") + crossed(&avoid, "PIPARE"), 0);
    let margin = route(&["--zoc-margin"]);
    // More water refused never makes the optimum cheaper (the distance may differ either way).
    let cost = |r: &Value| r["cost"].as_f64().unwrap();
    assert!(cost(&margin) >= cost(&default) * (1.0 - 1e-12));
    assert!(cost(&avoid) >= cost(&default) * (1.0 - 1e-12));
}

#[test]
fn the_zoc_margin_route_passes_its_own_check_with_the_margin() {
    // The check applies a depth too shallow only in a poorer zone where the chart's M_QUAL
    // says the zone is that poor, as the grid does (it said 17 dangers before, on edges that
    // two zones of confidence share and in the better zones).
    let margin = route(&["--zoc-margin", "--check"]);
    assert_eq!(margin["check"]["clean"], true, "{:#}", margin["check"]);
    let findings = margin["check"]["findings"].as_array().unwrap();
    assert!(
        findings.iter().all(|f| f["severity"] != "danger"),
        "{findings:#?}"
    );
}

#[test]
fn bad_overrides_are_usage_errors_in_one_sentence() {
    let base = [
        "route",
        MD,
        "--from",
        "38.99,-76.37",
        "--to",
        "38.41,-76.349",
        "--draft",
        "2",
    ];
    fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [base, extra].concat()
    }
    let e = fails(&with(&base, &["--avoid", "MARCULX"]), 2);
    assert!(e.contains("'MARCULX' is not an S-57 object class"), "{e}");
    let e = fails(&with(&base, &["--allow", "RESTRN=99"]), 2);
    assert!(
        e.contains("'RESTRN=99' is not a RESTRN value of S-57"),
        "{e}"
    );
    let e = fails(&with(&base, &["--prefer", "MARCUL"]), 2);
    assert!(e.contains("MARCUL cannot be preferred"), "{e}");
}
