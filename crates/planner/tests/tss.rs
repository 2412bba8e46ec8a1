//! Traffic separation schemes end to end: a scheme charted in a cell written by the test
//! (`common/scheme.rs`), built into a grid (lanes from TSSLPT ORIENT and the TSSRON
//! roundabout) and planned on. Routes in both directions keep to the lane of their own
//! direction, never enter a separation zone or cross the separation line, pass the
//! roundabout anticlockwise, and cross a lane at right angles (the lanes run 090°/270° and
//! 045°/225°, whose perpendiculars are grid directions). On a lane of any other orientation
//! Theta* crosses on the grid direction nearest the right angle (within 15° of it where one
//! is, else the nearest: 25.2° for a lane of 070°).

mod common;

use common::scheme::{self, lonlat, plane, plane_areas, Plane};
use encroute_grid::areas::{lane_heading, LaneHeading};
use encroute_grid::{build, Frame, GridSpec, NavGrid, RuleCosts, VesselProfile};
use encroute_planner::{plan, smooth, theta_star, Algorithm, PlanOptions, Route, SearchSpace};
use encroute_s57::LonLat;

const SLACK: f64 = encroute_grid::costs::LANE_CROSSING_SLACK_DEG;

/// Whether the test cell also charts its separation zones and line as land: needed while the
/// grid's area policy does not block TSEZNE and TSELNE themselves (false once it does, so
/// that the tests stand on the real classes).
const ZONES_AS_LAND: bool = false;

fn grid(zones_as_land: bool) -> NavGrid {
    let chart = scheme::chart(zones_as_land);
    build(&chart, &VesselProfile::new(3.0), &GridSpec::metres(100.0)).expect("the grid builds")
}

/// Whether `p` lies inside `poly` and more than 30 m from its edges (the cells' centres
/// decide a lane's cells, and this plane is the chart's to 0.1 %).
fn well_inside(poly: &[(f64, f64)], p: (f64, f64)) -> bool {
    let edge = (0..poly.len()).fold(f64::INFINITY, |d, k| {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        let (vx, vy) = (b.0 - a.0, b.1 - a.1);
        let t = (((p.0 - a.0) * vx + (p.1 - a.1) * vy) / (vx * vx + vy * vy)).clamp(0.0, 1.0);
        d.min((a.0 + t * vx - p.0).hypot(a.1 + t * vy - p.1))
    });
    edge > 30.0 && inside(poly, p)
}

fn inside(poly: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut odd = false;
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1) {
            odd = !odd;
        }
    }
    odd
}

/// Points every 20 m along each leg of a route (local plane), with the leg's bearing.
fn samples(route: &Route) -> Vec<((f64, f64), f64)> {
    let mut out = Vec::new();
    for w in route.waypoints.windows(2) {
        let (a, b) = (plane(w[0]), plane(w[1]));
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let bearing = (b.0 - a.0).atan2(b.1 - a.1).to_degrees().rem_euclid(360.0);
        let n = (len / 20.0).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            out.push(((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)), bearing));
        }
    }
    out
}

/// Whether segments `p`–`q` and `a`–`b` intersect (proper or touching).
fn crosses(p: (f64, f64), q: (f64, f64), a: (f64, f64), b: (f64, f64)) -> bool {
    let side = |o: (f64, f64), u: (f64, f64), v: (f64, f64)| {
        ((u.0 - o.0) * (v.1 - o.1) - (u.1 - o.1) * (v.0 - o.0)).signum()
    };
    side(p, q, a) * side(p, q, b) <= 0.0 && side(a, b, p) * side(a, b, q) <= 0.0
}

fn deviation(orient: f64, bearing: f64) -> f64 {
    let d = (bearing - orient).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// Checks a route against the scheme: never in a lane of the other direction, within 90° of
/// its own lanes, never in a zone, never across the line; returns the share of its samples
/// in its own lanes.
fn keeps_to(
    route: &Route,
    own: &[(Vec<(f64, f64)>, f64)],
    other: &[(Vec<(f64, f64)>, f64)],
    p: &Plane,
    what: &str,
) -> f64 {
    let s = samples(route);
    let mut in_own = 0;
    for &(at, bearing) in &s {
        for (poly, orient) in other {
            assert!(
                !well_inside(poly, at),
                "{what}: {at:?} on {bearing:.0}° in the lane of {orient}°"
            );
        }
        for (poly, orient) in own {
            if well_inside(poly, at) {
                in_own += 1;
                assert!(
                    deviation(*orient, bearing) <= 90.0 + SLACK,
                    "{what}: {at:?} on {bearing:.0}° against {orient}°"
                );
            }
        }
        for z in &p.zones {
            assert!(
                !well_inside(z, at),
                "{what}: {at:?} inside a separation zone"
            );
        }
    }
    for w in route.waypoints.windows(2) {
        let (a, b) = (plane(w[0]), plane(w[1]));
        assert!(
            !crosses(a, b, p.line[0], p.line[1]),
            "{what}: leg {a:?}–{b:?} crosses the separation line"
        );
    }
    in_own as f64 / s.len() as f64
}

fn options(algorithm: Algorithm, smooth: bool) -> PlanOptions {
    PlanOptions {
        smooth,
        ..PlanOptions::new(algorithm)
    }
}

#[test]
fn the_grid_holds_the_charted_directions_and_the_roundabouts() {
    let g = grid(ZONES_AS_LAND);
    let at = |x: f64, y: f64| {
        let c = g.cell_of(lonlat(x, y)).expect("inside the grid");
        g.rule_costs().lane(g.index(c).expect("inside"))
    };
    let near =
        |got: Option<f32>, want: f64| got.is_some_and(|d| deviation(want, f64::from(d)) < 1.5);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        near(at(-10_000.0, -2_000.0), 90.0),
        "{:?}",
        at(-10_000.0, -2_000.0)
    );
    assert!(near(at(-10_000.0, 2_000.0), 270.0));
    assert!(near(
        at(6_000.0 * h + 2_000.0 * h, 6_000.0 * h - 2_000.0 * h),
        45.0
    ));
    assert!(near(
        at(6_000.0 * h - 2_000.0 * h, 6_000.0 * h + 2_000.0 * h),
        225.0
    ));
    let (rx, ry) = scheme::ROUNDABOUT;
    // Anticlockwise: north of the centre traffic goes west, east of it north, and so on.
    assert!(near(at(rx, ry + 2_250.0), 270.0));
    assert!(near(at(rx + 2_250.0, ry), 0.0));
    assert!(near(at(rx, ry - 2_250.0), 90.0));
    assert!(near(at(rx - 2_250.0, ry), 180.0));
    // No direction in the zone's gap, outside the scheme, or in a coarse level.
    assert_eq!(at(-7_500.0, 0.0), None);
    assert_eq!(at(-25_000.0, 10_000.0), None);
    let chart = scheme::chart(ZONES_AS_LAND);
    let coarse = encroute_grid::build_optimistic(
        &[&chart],
        &VesselProfile::new(3.0),
        &GridSpec::metres(400.0),
    )
    .unwrap();
    assert!(coarse.rule_costs().is_none());
}

#[test]
fn routes_in_both_directions_keep_to_their_own_lanes() {
    let g = grid(ZONES_AS_LAND);
    let p = plane_areas();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let ne = |along: f64, right: f64| lonlat(along * h + right * h, along * h - right * h);
    let east = (lonlat(-17_000.0, -2_000.0), ne(11_000.0, 2_000.0));
    let west = (ne(11_000.0, -2_000.0), lonlat(-17_000.0, 2_000.0));
    for (algorithm, smooth) in [
        (Algorithm::ImprovedAStar, false),
        (Algorithm::ImprovedAStar, true),
        (Algorithm::Dijkstra, true),
        (Algorithm::ThetaStar, true),
    ] {
        let o = options(algorithm, smooth);
        let what = format!("{algorithm:?} smoothed={smooth}");
        let r = plan(&g, east.0, east.1, &o).expect("an east-bound route");
        let share = keeps_to(
            &r,
            &p.east_lanes,
            &p.west_lanes,
            &p,
            &format!("east-bound {what}"),
        );
        assert!(
            share > 0.6,
            "east-bound {what}: {share:.2} of the route in its lanes"
        );
        let r = plan(&g, west.0, west.1, &o).expect("a west-bound route");
        let share = keeps_to(
            &r,
            &p.west_lanes,
            &p.east_lanes,
            &p,
            &format!("west-bound {what}"),
        );
        assert!(
            share > 0.6,
            "west-bound {what}: {share:.2} of the route in its lanes"
        );
    }
}

#[test]
fn the_roundabout_is_passed_anticlockwise() {
    let g = grid(ZONES_AS_LAND);
    let (rx, ry) = scheme::ROUNDABOUT;
    let (south, north) = (lonlat(rx, ry - 2_250.0), lonlat(rx, ry + 2_250.0));
    for algorithm in [Algorithm::ImprovedAStar, Algorithm::ThetaStar] {
        let o = options(algorithm, true);
        // South to north anticlockwise is round the east side, north to south round the west.
        for (from, to, east_side) in [(south, north, true), (north, south, false)] {
            let r = plan(&g, from, to, &o).expect("a route round the roundabout");
            for &(at, bearing) in &samples(&r) {
                let x = at.0 - rx;
                assert!(
                    if east_side { x > -150.0 } else { x < 150.0 },
                    "{algorithm:?}: {at:?} on the wrong side"
                );
                let (dx, dy) = (at.0 - rx, at.1 - ry);
                let radius = dx.hypot(dy);
                if (scheme::ZONE_R..scheme::RING_R).contains(&radius) {
                    let tangent = (-dy).atan2(dx).to_degrees().rem_euclid(360.0);
                    assert!(deviation(tangent, bearing) <= 90.0 + SLACK + 1.0, "{algorithm:?}: {at:?} on {bearing:.0}° against the circulation {tangent:.0}°");
                }
            }
        }
    }
}

/// The largest angle off the perpendicular of the route's legs where they lie in `lanes`.
fn worst_crossing(route: &Route, lanes: &[(Vec<(f64, f64)>, f64)]) -> Option<f64> {
    let mut worst: Option<f64> = None;
    for &(at, bearing) in &samples(route) {
        for (poly, orient) in lanes {
            if well_inside(poly, at) {
                let off = match lane_heading(*orient, bearing) {
                    Some(LaneHeading::Across { off_perpendicular }) => off_perpendicular,
                    _ => 90.0,
                };
                worst = Some(worst.map_or(off, |w: f64| w.max(off)));
            }
        }
    }
    worst
}

#[test]
fn a_lane_is_crossed_at_right_angles() {
    let g = grid(ZONES_AS_LAND);
    let p = plane_areas();
    // From the south coast to the zone's gap, 2.5 km to the west: against the east-bound
    // lane's flow; from the gap to the north coast, 2.5 km to the east: against the
    // west-bound lane's. Straight, both legs would cross their lane 38° off the right angle.
    let cases = [
        (
            lonlat(-5_000.0, -3_250.0),
            lonlat(-7_500.0, 0.0),
            &p.east_lanes,
        ),
        (
            lonlat(-7_500.0, 0.0),
            lonlat(-5_000.0, 3_250.0),
            &p.west_lanes,
        ),
    ];
    for (from, to, lanes) in cases {
        for algorithm in [
            Algorithm::ImprovedAStar,
            Algorithm::Dijkstra,
            Algorithm::ThetaStar,
        ] {
            for smooth in [false, true] {
                let r = plan(&g, from, to, &options(algorithm, smooth)).expect("a crossing route");
                let worst = worst_crossing(&r, lanes).expect("the route crosses the lane");
                assert!(
                    worst <= 15.0,
                    "{algorithm:?} smoothed={smooth}: {worst:.1}° off the right angle"
                );
            }
        }
        // Without the lanes the same search crosses obliquely: the lanes make the difference.
        let bare = grid(ZONES_AS_LAND)
            .with_rule_costs(RuleCosts::none())
            .unwrap();
        let r = plan(&bare, from, to, &options(Algorithm::ThetaStar, true)).unwrap();
        assert!(worst_crossing(&r, lanes).unwrap() > 25.0);
    }
}

/// A grid of `w` × `h` free cells of 50 m with a lane 30 cells wide along a line through its
/// centre, traffic towards `orient` degrees.
fn band_grid(w: u32, h: u32, orient: f64) -> NavGrid {
    let frame = Frame::Degrees {
        west: 2.0,
        north: 0.5,
        dlon: 0.00045,
        dlat: 0.00045,
    };
    let g = NavGrid::from_mask(frame, w, h, &vec![false; (w * h) as usize]).unwrap();
    let (dx, dy) = g.cell_size_m();
    let (s, c) = orient.to_radians().sin_cos();
    let lanes: Vec<f32> = (0..w * h)
        .map(|i| {
            let x = (f64::from(i % w) + 0.5 - f64::from(w) / 2.0) * dx;
            let y = -(f64::from(i / w) + 0.5 - f64::from(h) / 2.0) * dy;
            // Distance across the lane's axis (east s, north c).
            let across = x * c - y * s;
            if across.abs() <= 15.0 * dx {
                orient as f32
            } else {
                f32::NAN
            }
        })
        .collect();
    g.with_rule_costs(RuleCosts::none().with_lanes(&lanes, w, h).unwrap())
        .unwrap()
}

#[test]
fn theta_star_crosses_a_lane_of_any_orientation_as_near_the_right_angle_as_the_grid_allows() {
    let (w, h) = (160u32, 160u32);
    for orient in [70.0, 110.0, 200.0, 333.0] {
        let g = band_grid(w, h, orient);
        let (dx, dy) = g.cell_size_m();
        let (s, c) = orient.to_radians().sin_cos();
        // Start and goal 50 cells either side of the axis, 25 cells apart along it against
        // the flow.
        let at = |along: f64, across: f64| {
            let x = along * s + across * c;
            let y = along * c - across * s;
            let col = (f64::from(w) / 2.0 + x).floor() as usize;
            let row = (f64::from(h) / 2.0 - y).floor() as usize;
            row * w as usize + col
        };
        let (a, b) = (at(12.0, -50.0), at(-12.0, 50.0));
        let t = theta_star(&g, &mut SearchSpace::new(), a, b, false).expect("a path");
        let route = smooth(&g, &t.cells);
        // The 8 grid directions that may cross the lane towards the goal, and how near the
        // right angle the best of them comes: Theta* crosses inside the lane by grid moves
        // (any-angle segments through a lane are rare: a chord at 75° off the lane costs at
        // most 3.5 % more than one at 90° under any lane factor that grows with the
        // deviation), so that is what it can be held to.
        let grid_best = (0..8)
            .map(|k| {
                let (dr, dc) = [
                    (-1.0, 0.0),
                    (1.0, 0.0),
                    (0.0, -1.0),
                    (0.0, 1.0),
                    (-1.0, -1.0),
                    (-1.0, 1.0),
                    (1.0, -1.0),
                    (1.0, 1.0),
                ][k];
                (dc * dx).atan2(-dr * dy).to_degrees()
            })
            // Towards the goal's side of the lane, and not against it.
            .filter(|&b| (b - orient).to_radians().sin() > 0.0)
            .map(|b| deviation(orient, b))
            .filter(|&d| d <= 90.0 + SLACK)
            .map(|d| (90.0 - d).abs())
            .fold(f64::INFINITY, f64::min);
        let mut worst: f64 = 0.0;
        let mut crossed = false;
        for leg in route.windows(2) {
            let (p, q) = (leg[0] as usize, leg[1] as usize);
            let (pc, pr) = ((p % w as usize) as f64, (p / w as usize) as f64);
            let (qc, qr) = ((q % w as usize) as f64, (q / w as usize) as f64);
            let bearing = ((qc - pc) * dx)
                .atan2(-(qr - pr) * dy)
                .to_degrees()
                .rem_euclid(360.0);
            // A leg is in the lane when an end is, or when it spans the lane from one side
            // to the other (a smoothed chord need not stop inside it).
            let side = |col: f64, row: f64| {
                let x = (col + 0.5 - f64::from(w) / 2.0) * dx;
                let y = -(row + 0.5 - f64::from(h) / 2.0) * dy;
                (x * c - y * s).signum()
            };
            let in_lane = [p, q].iter().any(|&k| g.rule_costs().lane(k).is_some())
                || side(pc, pr) != side(qc, qr);
            if in_lane && p != q {
                crossed = true;
                let off = (90.0 - deviation(orient, bearing)).abs();
                assert!(
                    deviation(orient, bearing) <= 90.0 + SLACK,
                    "lane {orient}°: leg on {bearing:.1}° against it"
                );
                assert!(off <= grid_best + 1e-6 || off <= 15.0, "lane {orient}°: leg on {bearing:.1}° is {off:.1}° off the right angle, the grid's best {grid_best:.1}°");
                worst = worst.max(off);
            }
        }
        assert!(crossed, "lane {orient}°: the path never meets the lane");
        eprintln!("lane {orient}°: worst leg {worst:.1}° off the right angle, grid's best direction {grid_best:.1}°");
    }
}

#[test]
fn endpoints_sit_where_the_scheme_says() {
    // The scheme's own geometry: the lanes are 2 km wide and the line runs along the axis.
    let p = plane_areas();
    let (x, y) = plane(LonLat::new(2.0, 51.5));
    assert!(x.abs() < 1e-9 && y.abs() < 1e-9);
    assert!(inside(&p.east_lanes[0].0, (-10_000.0, -2_000.0)));
    assert!(!inside(&p.east_lanes[0].0, (-10_000.0, 2_000.0)));
    assert!(inside(&p.zones[0], (-12_000.0, 0.0)) && !inside(&p.zones[0], (-7_500.0, 0.0)));
}
