//! The invariant of `tests/own_check.rs` (a planned route passes its own check with the same
//! vessel and rule options) on drawn charts: each case writes an S-57 cell with the project's
//! ISO 8211 writer (`encroute_s57::testing::CellBuilder`) whose nine slots each hold nothing,
//! a shoal, an island, a traffic lane of any direction, a two-way scheme (two lanes and a
//! separation zone between), a caution area, a restricted area of a drawn RESTRN or a
//! dangerous wreck; the cell's three columns carry M_QUAL of any CATZOC (1–6) or none, and
//! its open water a drawn depth. The vessel draws its draft, the ZOC margin, a hazard
//! clearance, the comfort distance, preferred routes, an avoided caution area, an allowed
//! RESTRN 7 and a keep-out zone over one slot; the planner draws its algorithm and whether it
//! smooths. `PROPTEST_CASES` sets the number of cases (600 by default; run it once with 10000 before a release).

use encroute::grid::{AreaPolicy, AreaSelector, GridSpec, NavGrid, VesselProfile, Zone};
use encroute::planner::{Algorithm, PlanOptions};
use encroute::s57::{LonLat, ObjectClass, Polygon};
use encroute::Environment;
use encroute_s57::testing::CellBuilder;
use proptest::prelude::*;

const LON0: f64 = 1.0;
const LAT0: f64 = 50.0;
/// A slot's size, degrees of longitude and latitude (about 2.9 km by 2.7 km).
const SLOT: (f64, f64) = (0.04, 0.024);
/// Metres per degree at 50° N (to 0.2 %), for the shapes drawn in metres.
const M_PER_DEG: (f64, f64) = (71_700.0, 111_230.0);

/// What one slot of the cell holds.
#[derive(Debug, Clone)]
enum Slot {
    Empty,
    /// A depth area of this least depth, metres.
    Shoal(f64),
    Island,
    /// A lane whose axis runs at this bearing, its ORIENT the bearing or its reverse.
    Lane {
        bearing: f64,
        reverse: bool,
    },
    /// Two lanes of opposite flow and a separation zone, the axis at this bearing.
    Scheme {
        bearing: f64,
    },
    Caution,
    Restricted(u32),
    /// A wreck of this depth over it, metres.
    Wreck(f64),
}

fn slot() -> impl Strategy<Value = Slot> {
    prop_oneof![
        Just(Slot::Empty),
        prop::sample::select(vec![0.5, 1.5, 2.5, 3.5, 5.0, 8.0]).prop_map(Slot::Shoal),
        Just(Slot::Island),
        (0u32..360, any::<bool>()).prop_map(|(b, reverse)| Slot::Lane {
            bearing: f64::from(b),
            reverse
        }),
        (0u32..360).prop_map(|b| Slot::Scheme {
            bearing: f64::from(b)
        }),
        Just(Slot::Caution),
        prop::sample::select(vec![1u32, 2, 4, 7, 8, 14]).prop_map(Slot::Restricted),
        prop::sample::select(vec![1.0, 2.0, 4.0]).prop_map(Slot::Wreck),
    ]
}

/// The vessel's drawn options.
#[derive(Debug, Clone)]
struct Options {
    draft: f64,
    zoc_margin: bool,
    clearance: f64,
    comfort: f64,
    prefer_routes: bool,
    avoid_caution: bool,
    allow_restrn_7: bool,
    keep_out: Option<usize>,
}

fn options() -> impl Strategy<Value = Options> {
    (
        prop::sample::select(vec![1.0, 2.0, 3.0, 4.5]),
        any::<bool>(),
        prop::sample::select(vec![0.0, 30.0, 60.0]),
        prop::sample::select(vec![0.0, 150.0]),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        prop::option::of(0usize..9),
    )
        .prop_map(
            |(draft, zoc_margin, clearance, comfort, prefer_routes, avoid, allow, keep_out)| {
                Options {
                    draft,
                    zoc_margin,
                    clearance,
                    comfort,
                    prefer_routes,
                    avoid_caution: avoid,
                    allow_restrn_7: allow,
                    keep_out,
                }
            },
        )
}

/// The slot's centre, degrees.
fn centre(k: usize) -> (f64, f64) {
    let (col, row) = ((k % 3) as f64, (k / 3) as f64);
    (LON0 + (col + 0.5) * SLOT.0, LAT0 + (row + 0.5) * SLOT.1)
}

/// The square of `frac` of slot `k`'s size about its centre, as a ring.
fn square(k: usize, frac: f64) -> Vec<(f64, f64)> {
    let (x, y) = centre(k);
    let (dx, dy) = (SLOT.0 * frac / 2.0, SLOT.1 * frac / 2.0);
    vec![
        (x - dx, y - dy),
        (x + dx, y - dy),
        (x + dx, y + dy),
        (x - dx, y + dy),
    ]
}

/// A rectangle about slot `k`'s centre: `along` metres along `bearing`, from `right0` to
/// `right1` metres to the right of the axis.
fn strip(k: usize, bearing: f64, along: f64, right0: f64, right1: f64) -> Vec<(f64, f64)> {
    let (x, y) = centre(k);
    let b = bearing.to_radians();
    let (ux, uy) = (b.sin(), b.cos()); // along, east and north
    let (rx, ry) = (uy, -ux); // to the right
    let at = |a: f64, r: f64| {
        (
            x + (a * ux + r * rx) / M_PER_DEG.0,
            y + (a * uy + r * ry) / M_PER_DEG.1,
        )
    };
    let h = along / 2.0;
    vec![at(-h, right0), at(h, right0), at(h, right1), at(-h, right1)]
}

fn orient(bearing: f64) -> String {
    format!("{}", bearing.rem_euclid(360.0))
}

fn cell(slots: &[Slot], depth: f64, zocs: &[u8]) -> CellBuilder {
    let mut cell = CellBuilder::new("ZZ5OWN01")
        .with_scale(22_000)
        .with_usage(5);
    let whole = vec![
        (LON0, LAT0),
        (LON0 + 3.0 * SLOT.0, LAT0),
        (LON0 + 3.0 * SLOT.0, LAT0 + 3.0 * SLOT.1),
        (LON0, LAT0 + 3.0 * SLOT.1),
    ];
    cell.area("M_COVR", &whole, &[("CATCOV", "1")]);
    let holes: Vec<Vec<(f64, f64)>> = (0..9)
        .filter(|&k| matches!(slots[k], Slot::Shoal(_) | Slot::Island))
        .map(|k| square(k, 0.6).into_iter().rev().collect())
        .collect();
    let hole_refs: Vec<&[(f64, f64)]> = holes.iter().map(Vec::as_slice).collect();
    let (d1, d2) = (format!("{depth}"), format!("{}", depth + 10.0));
    cell.area_with_holes(
        "DEPARE",
        &whole,
        &hole_refs,
        &[("DRVAL1", d1.as_str()), ("DRVAL2", d2.as_str())],
    );
    for (col, &zoc) in zocs.iter().enumerate() {
        if zoc > 6 {
            continue; // no M_QUAL: unassessed
        }
        let (w, e) = (LON0 + col as f64 * SLOT.0, LON0 + (col + 1) as f64 * SLOT.0);
        let strip = [
            (w, LAT0),
            (e, LAT0),
            (e, LAT0 + 3.0 * SLOT.1),
            (w, LAT0 + 3.0 * SLOT.1),
        ];
        let z = format!("{zoc}");
        cell.area("M_QUAL", &strip, &[("CATZOC", z.as_str())]);
    }
    for (k, s) in slots.iter().enumerate() {
        add_slot(&mut cell, k, s);
    }
    cell
}

fn add_slot(cell: &mut CellBuilder, k: usize, s: &Slot) {
    match *s {
        Slot::Empty => {}
        Slot::Shoal(d) => {
            let (d1, d2) = (format!("{d}"), format!("{}", d + 2.0));
            let attrs = [("DRVAL1", d1.as_str()), ("DRVAL2", d2.as_str())];
            cell.area("DEPARE", &square(k, 0.6), &attrs);
        }
        Slot::Island => {
            cell.area("LNDARE", &square(k, 0.6), &[]);
        }
        Slot::Lane { bearing, reverse } => {
            let o = orient(if reverse { bearing + 180.0 } else { bearing });
            let ring = strip(k, bearing, 2_400.0, -250.0, 250.0);
            cell.area("TSSLPT", &ring, &[("ORIENT", o.as_str()), ("CATTSS", "1")]);
        }
        Slot::Scheme { bearing } => {
            let (ahead, back) = (orient(bearing), orient(bearing + 180.0));
            // Traffic keeps to starboard: the lane of `bearing` on the right of the axis.
            let right = strip(k, bearing, 2_400.0, 100.0, 500.0);
            let left = strip(k, bearing, 2_400.0, -500.0, -100.0);
            cell.area(
                "TSSLPT",
                &right,
                &[("ORIENT", ahead.as_str()), ("CATTSS", "1")],
            );
            cell.area(
                "TSSLPT",
                &left,
                &[("ORIENT", back.as_str()), ("CATTSS", "1")],
            );
            cell.area("TSEZNE", &strip(k, bearing, 2_400.0, -100.0, 100.0), &[]);
        }
        Slot::Caution => {
            cell.area("CTNARE", &square(k, 0.5), &[]);
        }
        Slot::Restricted(r) => {
            let v = format!("{r}");
            cell.area("RESARE", &square(k, 0.5), &[("RESTRN", v.as_str())]);
        }
        Slot::Wreck(d) => {
            let v = format!("{d}");
            cell.point(
                "WRECKS",
                centre(k),
                &[("CATWRK", "2"), ("VALSOU", v.as_str())],
            );
        }
    }
}

fn vessel(o: &Options) -> VesselProfile {
    let mut v = VesselProfile::new(o.draft)
        .with_ukc(0.5)
        .with_clearance(o.clearance)
        .with_comfort(o.comfort);
    if o.zoc_margin {
        v = v.with_zoc_margin();
    }
    let mut areas = AreaPolicy::new();
    if o.prefer_routes {
        areas = areas.prefer_routes();
    }
    if o.avoid_caution {
        areas = areas.avoid(AreaSelector::Class(ObjectClass::CTNARE));
    }
    if o.allow_restrn_7 {
        areas = areas.allow(AreaSelector::Restrn(7));
    }
    if let Some(k) = o.keep_out {
        let ring = square(k, 0.4);
        let zone = Zone::new(
            "drawn zone",
            vec![Polygon {
                exterior: ring.iter().map(|&(x, y)| LonLat::new(x, y)).collect(),
                holes: vec![],
            }],
        )
        .with_clearance(50.0);
        v = v.with_keep_out(zone);
    }
    v.with_areas(areas)
}

/// The centre of free cell number `n` (modulo the free cells), `None` when none is free.
fn free_cell(grid: &NavGrid, n: u64) -> Option<LonLat> {
    let free: Vec<usize> = (0..grid.len()).filter(|&i| !grid.is_blocked(i)).collect();
    let k = *free.get((n % free.len().max(1) as u64) as usize)?;
    Some(grid.center_of(grid.cell(k)))
}

const ALGORITHMS: [Algorithm; 5] = [
    Algorithm::ImprovedAStar,
    Algorithm::AStar,
    Algorithm::Dijkstra,
    Algorithm::ThetaStar,
    Algorithm::Fast,
];

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(600);
    // CI draws the same cases every run (a fixed seed), so that a run fails for a change and
    // not by the draw; PROPTEST_RNG_SEED=N draws others, as the long runs before a release
    // do.
    let rng_seed = match std::env::var("PROPTEST_RNG_SEED") {
        Ok(_) => ProptestConfig::default().rng_seed,
        Err(_) => proptest::test_runner::RngSeed::Fixed(CI_SEED),
    };
    ProptestConfig {
        cases,
        rng_seed,
        ..ProptestConfig::default()
    }
}

/// The seed of CI's draw.
const CI_SEED: u64 = 20_261_225;

proptest! {
    #![proptest_config(config())]

    #[test]
    fn a_route_planned_on_a_drawn_chart_passes_its_own_check(
        slots in prop::collection::vec(slot(), 9),
        depth in prop::sample::select(vec![4.0, 6.0, 10.0, 20.0]),
        zocs in prop::collection::vec(1u8..=7, 3),
        o in options(),
        algorithm in 0usize..5,
        smooth in any::<bool>(),
        ends in (any::<u64>(), any::<u64>()),
    ) {
        let chart = cell(&slots, depth, &zocs).decode().expect("the drawn cell decodes");
        let v = vessel(&o);
        let Ok(env) = Environment::new(chart, v, GridSpec::metres(50.0)) else {
            return Ok(()); // no grid for this vessel (never on these cells, but not the point)
        };
        let grid = env.grid();
        let (Some(from), Some(to)) = (free_cell(grid, ends.0), free_cell(grid, ends.1)) else {
            return Ok(()); // no free water at all
        };
        let mut options = PlanOptions::new(ALGORITHMS[algorithm]);
        options.smooth = smooth;
        let Ok(route) = env.planner().plan(from, to, &options) else {
            return Ok(()); // separate waters
        };
        let Some(check) = env.check_planned(&route).expect("the check runs") else {
            return Ok(()); // one waypoint
        };
        prop_assert!(
            check.obeys_rules(),
            "{:?} smooth={smooth} {from:?} → {to:?} waypoints {:?}: dangers {:#?}, zones {:#?}, uncovered {:?}, against lanes {:#?}",
            ALGORITHMS[algorithm],
            route.waypoints,
            check.dangers().collect::<Vec<_>>(),
            check.zones().collect::<Vec<_>>(),
            check.uncovered().collect::<Vec<_>>(),
            check.against_lanes().collect::<Vec<_>>()
        );
    }
}
