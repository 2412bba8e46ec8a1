//! Why no route exists, on the real chart US4MD81M at 50 m: three cases where the endpoints
//! are in separate waters for one vessel value (a draft too deep for the channel into a
//! creek, a hazard clearance too large for a passage of the Choptank, an avoided military
//! practice area closing the deep water of the bay). Each explanation names a place within
//! one cell of the feature that closes the way, and a vessel value that, given back to the
//! planner, finds a route (and is the largest that does, where the value is a number).

use std::sync::OnceLock;

use encroute::grid::{AreaPolicy, AreaSelector, BlockCause, CellSize, VesselProfile};
use encroute::planner::{explain, Checked, Explanation, PlanError, PlanOptions};
use encroute::s57::{Chart, Geometry, LonLat, ObjectClass};
use encroute::{Encroute, Environment};

/// Off the Bay Bridge: the demo route's start.
const FROM: LonLat = LonLat::new(-76.370, 38.990);
const CELL_M: f64 = 50.0;

fn chart() -> &'static Chart {
    static C: OnceLock<Chart> = OnceLock::new();
    C.get_or_init(|| {
        encroute::s57::open(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/noaa/US4MD81M/US4MD81M.000"
        ))
        .expect("US4MD81M decodes")
    })
}

fn env(vessel: VesselProfile) -> Environment {
    Encroute::builder()
        .decoded(chart().clone())
        .vessel(vessel)
        .cell(CellSize::Metres(CELL_M))
        .build()
        .expect("the grid builds")
}

/// The explanation of a route that cannot be planned.
fn explained(env: &Environment, to: LonLat) -> Explanation {
    let e = env
        .plan(FROM, to, &PlanOptions::default())
        .expect_err("no route for this vessel");
    match e.as_plan() {
        Some(PlanError::Explained(why)) => {
            println!("{e}");
            (**why).clone()
        }
        _ => panic!("expected an explanation, got {e}"),
    }
}

fn plans(vessel: VesselProfile, to: LonLat) -> bool {
    env(vessel).plan(FROM, to, &PlanOptions::default()).is_ok()
}

/// Metres between `p` and the feature `rcid` of class `class` (0 inside an area), on a local
/// equirectangular plane (distances of a few hundred metres).
fn distance_to_feature(p: LonLat, class: ObjectClass, rcid: u32) -> f64 {
    let f = chart()
        .features
        .iter()
        .find(|f| f.objl == class && f.rcid == rcid)
        .expect("the feature is on the chart");
    let Geometry::Area(polygons) = &f.geometry else {
        panic!("{class} {rcid} is not an area")
    };
    let (mx, my) = (111_320.0 * p.lat.to_radians().cos(), 110_574.0);
    let xy = |q: &LonLat| ((q.lon - p.lon) * mx, (q.lat - p.lat) * my);
    let mut best = f64::INFINITY;
    for poly in polygons {
        let mut inside = false;
        for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
            for w in ring.windows(2) {
                let ((ax, ay), (bx, by)) = (xy(&w[0]), xy(&w[1]));
                // Crossings of the ray to the east of p (at the origin).
                if (ay > 0.0) != (by > 0.0) && ax + (0.0 - ay) * (bx - ax) / (by - ay) > 0.0 {
                    inside = !inside;
                }
                let (dx, dy) = (bx - ax, by - ay);
                let t = (-(ax * dx + ay * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                best = best.min((ax + t * dx).hypot(ay + t * dy));
            }
        }
        if inside {
            return 0.0;
        }
    }
    best
}

/// The feature behind a stretch's cause (through a clearance band).
fn feature(cause: &BlockCause) -> (ObjectClass, u32) {
    match cause.origin() {
        BlockCause::Danger { class, rcid, .. } => (*class, *rcid),
        other => panic!("not a feature: {other}"),
    }
}

fn planned(why: &Explanation) -> f64 {
    match why.checked {
        Some(Checked::Planned { distance_nm }) => distance_nm,
        other => panic!("the opening was not planned: {other:?}"),
    }
}

#[test]
fn a_draft_too_deep_for_the_channel_names_the_bar_and_the_largest_draft() {
    // Up the Choptank to a creek whose entrance is 1.8 m deep (6 ft).
    let to = LonLat::new(-76.2305, 38.5348);
    let why = explained(&env(VesselProfile::new(1.5).with_ukc(0.5)), to);
    assert_eq!(why.stretches.len(), 1, "{why}");
    let bar = &why.stretches[0];
    let (class, rcid) = feature(&bar.cause);
    assert_eq!(class, ObjectClass::DEPARE);
    assert!(
        bar.cause.to_string().starts_with("depth area DRVAL1 1.8 m"),
        "{}",
        bar.cause
    );
    let d = distance_to_feature(bar.at, class, rcid);
    assert!(d <= CELL_M, "{d} m from {class} {rcid}");
    // The largest draft that passes: the depth less the under-keel clearance.
    assert_eq!(why.opening.draft, Some(1.3));
    assert_eq!(why.opening.least_depth, Some(1.8));
    assert!(why.opening.allow.is_empty() && why.opening.clearance.is_none());
    assert!(planned(&why) > 20.0);
    let text = why.to_string();
    assert!(
        text.contains(
            "A draft of at most 1.3 m (the least depth on that way, 1.8 m, less the under-keel \
             clearance of 0.5 m) opens it: with it, a route of "
        ),
        "{text}"
    );
    // Given back, it plans; a centimetre more does not.
    assert!(plans(VesselProfile::new(1.3).with_ukc(0.5), to));
    assert!(!plans(VesselProfile::new(1.31).with_ukc(0.5), to));
}

#[test]
fn a_clearance_too_large_for_a_passage_names_it_and_the_largest_clearance() {
    // Up the Choptank past a passage narrower than twice 150 m.
    let to = LonLat::new(-76.1351, 38.6180);
    let vessel = |c: f64| VesselProfile::new(2.5).with_ukc(0.5).with_clearance(c);
    let why = explained(&env(vessel(150.0)), to);
    assert_eq!(why.stretches.len(), 1, "{why}");
    let pass = &why.stretches[0];
    assert!(
        matches!(pass.cause, BlockCause::Clearance { metres, .. } if metres == 150.0),
        "{}",
        pass.cause
    );
    // The cell lies in the band, off the danger it keeps clear of.
    let (class, rcid) = feature(&pass.cause);
    let d = distance_to_feature(pass.at, class, rcid);
    assert!(
        d > 0.0 && d <= 150.0 + 3.0 * CELL_M,
        "{d} m from {class} {rcid}"
    );
    assert_eq!(why.opening.clearance, Some(141.0));
    assert!(why.opening.draft.is_none());
    planned(&why);
    assert!(why
        .to_string()
        .contains("A hazard clearance of at most 141 m opens it: with it, a route of "));
    // The place is the passage's narrowest point: with the largest clearance that passes,
    // the route goes through the cell named (or one beside it).
    let opened = env(vessel(141.0));
    let route = opened
        .plan(FROM, to, &PlanOptions::default())
        .expect("141 m plans");
    let named = opened.grid().cell_of(pass.at).expect("on the grid");
    let near = route
        .path
        .iter()
        .map(|c| c.row.abs_diff(named.row).max(c.col.abs_diff(named.col)))
        .min();
    assert!(
        near <= Some(1),
        "the route passes {near:?} cells from the place named"
    );
    assert!(!plans(vessel(142.0), to));
}

#[test]
fn an_avoided_area_closing_the_deep_water_names_it_and_the_area_to_allow() {
    // The demo pair for a 6 m draft, keeping out of the military practice areas: the deep
    // water of the bay between 38.6 and 38.7 N runs through them.
    let to = LonLat::new(-76.349, 38.410);
    let mipare: AreaSelector = "MIPARE".parse().expect("a class");
    let AreaSelector::Class(mipare_class) = mipare else {
        unreachable!()
    };
    let avoiding = VesselProfile::new(6.0)
        .with_ukc(0.5)
        .with_areas(AreaPolicy::new().avoid(mipare));
    let why = explained(&env(avoiding.clone()), to);
    assert_eq!(why.stretches.len(), 1, "{why}");
    let area = &why.stretches[0];
    let (class, rcid) = feature(&area.cause);
    assert_eq!(class, mipare_class);
    let d = distance_to_feature(area.at, class, rcid);
    assert!(d <= CELL_M, "{d} m from {class} {rcid}");
    assert_eq!(why.opening.allow, vec![mipare]);
    assert!(why.opening.draft.is_none(), "the draft stays: {why}");
    planned(&why);
    assert!(why
        .to_string()
        .contains("which lies on military practice area: avoided on request (MIPARE, RCID "));
    assert!(why
        .to_string()
        .contains("Allowing MIPARE opens it: with it, a route of "));
    assert!(plans(why.opening.apply(&avoiding), to));
}

#[test]
fn a_way_that_no_vessel_value_opens_says_so() {
    // A pond of the grid that no draft reaches: every way to it crosses land.
    let env = env(VesselProfile::new(2.5).with_ukc(0.5));
    let pond = isolated(&env);
    let e = env
        .plan(FROM, pond, &PlanOptions::default())
        .expect_err("separate waters");
    let text = e.to_string();
    match e.as_plan() {
        Some(PlanError::Explained(why)) if why.way.is_empty() => {}
        _ => panic!("expected no way: {text}"),
    }
    assert!(
        text.contains("No draft, clearance or rule opens a way between them"),
        "{text}"
    );
    let sentence = env.plan_error_sentence(e.as_plan().unwrap_or_else(|| unreachable!()));
    assert!(
        sentence.ends_with("; choose a goal in the same waters"),
        "{sentence}"
    );
}

/// A free cell of the grid in water that no change of the vessel joins to [`FROM`]'s: of the
/// waters a flood fill from [`FROM`] does not reach, the first for which the planner's
/// explanation finds no way.
fn isolated(env: &Environment) -> LonLat {
    let grid = env.grid();
    let (w, h) = (grid.width() as usize, grid.height() as usize);
    let mut seen = vec![false; grid.len()];
    let flood = |start: usize, seen: &mut Vec<bool>| {
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(k) = stack.pop() {
            let (r, c) = (k / w, k % w);
            for (dr, dc) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                let (nr, nc) = (r as i64 + dr, c as i64 + dc);
                if nr < 0 || nc < 0 || nr >= h as i64 || nc >= w as i64 {
                    continue;
                }
                let j = nr as usize * w + nc as usize;
                if !grid.is_blocked(j) && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
    };
    let from = grid.index(grid.cell_of(FROM).unwrap()).unwrap();
    flood(from, &mut seen);
    let mut tried = 0;
    for k in 0..grid.len() {
        if grid.is_blocked(k) || seen[k] {
            continue;
        }
        flood(k, &mut seen);
        let p = grid.center_of(grid.cell(k));
        let why = explain(grid, env.vessel(), FROM, p).expect("on the grid");
        if why.way.is_empty() {
            return p;
        }
        tried += 1;
        assert!(tried < 40, "40 separate waters, each opened by some change");
    }
    panic!("no water that no change opens")
}
