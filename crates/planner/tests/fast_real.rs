//! The fast search, the landmark bound and the cost-to-go field on the real chart: on the five
//! benchmark pairs of US4MD81M at 0.005° (the paper's cells), 50 m and 25 m, each returns the
//! weighted Dijkstra's optimal cost to 1e-9, with far fewer cells expanded, and none of them
//! finds a path where Dijkstra finds none (at 0.005° three of the pairs lie in waters the
//! coarse grid does not join).

#[path = "../benches/support/mod.rs"]
mod support;

use encroute_grid::{build, GridSpec, NavGrid, VesselProfile};
use encroute_planner::{Algorithm, PlanOptions, Planner};
use support::{endpoints, us4md81m};

fn grid(spec: &GridSpec) -> NavGrid {
    let chart = encroute_s57::open(us4md81m()).expect("US4MD81M");
    let vessel = VesselProfile::new(2.5)
        .with_ukc(0.5)
        .with_areas(encroute_grid::AreaPolicy::off());
    build(&chart, &vessel, spec).expect("grid")
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b
}

fn five_pairs_agree(spec: GridSpec, label: &str) {
    let grid = grid(&spec);
    let pairs = endpoints(&grid).expect("the pairs lie on the grid");
    let mut plain = Planner::new(&grid);
    let mut alt = Planner::new(&grid).with_landmarks(4);
    assert_eq!(alt.landmarks().map(|l| l.cells().len()), Some(4));
    let options = PlanOptions::new(Algorithm::Fast);
    let mut joined = 0;
    for (k, &(s, g)) in pairs.iter().enumerate() {
        let field = plain
            .field_to(grid.center_of(grid.cell(g)), &options)
            .expect("the goal is free");
        let Some(d) = plain.search(Algorithm::Dijkstra, s, g, true) else {
            assert!(plain.search(Algorithm::Fast, s, g, true).is_none());
            assert!(alt.search(Algorithm::Fast, s, g, true).is_none());
            assert!(field.path_from(s).is_none() && field.cost_to_go(s).is_none());
            continue;
        };
        joined += 1;
        let f = plain.search(Algorithm::Fast, s, g, true).expect("a path");
        let l = alt.search(Algorithm::Fast, s, g, true).expect("a path");
        let r = field.path_from(s).expect("the start reaches the goal");
        println!(
            "{label} P{}: dijkstra {:.3} m ({} expanded), fast {} expanded, +landmarks {}, field {} cells",
            k + 1,
            d.cost,
            d.expanded,
            f.expanded,
            l.expanded,
            field.reached()
        );
        for (name, c) in [
            ("fast", f.cost),
            ("fast+landmarks", l.cost),
            ("route_from", r.cost),
        ] {
            assert!(
                same(c, d.cost),
                "{label} P{}: {name} {c} vs dijkstra {}",
                k + 1,
                d.cost
            );
        }
        // Far fewer cells taken off the open list than Dijkstra (the runs record the rest).
        for (name, e) in [("fast", f.expanded), ("fast+landmarks", l.expanded)] {
            assert!(
                e * 3 < d.expanded,
                "{label} P{}: {name} expanded {e}",
                k + 1
            );
        }
        assert_eq!(r.cells.first().copied(), Some(s as u32));
        assert_eq!(r.cells.last().copied(), Some(g as u32));
    }
    assert!(joined >= 2, "{label}: only {joined} pairs joined");
}

#[test]
fn five_pairs_at_0005_degrees() {
    five_pairs_agree(GridSpec::degrees(0.005), "0.005°");
}

#[test]
fn five_pairs_at_50_metres() {
    five_pairs_agree(GridSpec::metres(50.0), "50 m");
}

#[test]
fn five_pairs_at_25_metres() {
    five_pairs_agree(GridSpec::metres(25.0), "25 m");
}
