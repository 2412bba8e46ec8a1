//! Features near a leg: the one geometry code path of the check.
//!
//! Given candidate features (each with its longitude/latitude box, for a cheap prefilter, and
//! the polygons where it does not count), [`RoutePath::near`] tells for every leg which
//! candidates lie within a reach of it: whether the leg crosses it (a point of the leg on the
//! feature, or inside an area: distance 0), and otherwise the closest point on the leg and on
//! the feature, the geodesic distance between them and the side of the leg the feature lies
//! on. Dangers use it ([`check`](crate::check)) and so can any other table of features (areas
//! with special conditions): build [`Candidate`]s and read the [`Hit`]s.
//!
//! Where a candidate has a mask (the coverage of finer cells, under the best-scale overlap
//! policy) only its part outside the mask is measured: a point inside the mask is left out, a
//! line or an area edge is cut where it crosses the mask's rings and only the pieces outside
//! are kept, and for an area the mask's own edges inside the area bound what is left of it.
//! See [`geometry`](crate::geometry) for the shapes and the accuracy.

use encroute_s57::{BBox, Geometry, LonLat, Polygon};
use rayon::prelude::*;

use crate::error::CheckError;
use crate::geometry::{
    closest_on_segment, closest_segments, cross, cuts, geodesic_m, grow, lerp, meets, on_boundary,
    polygon_holds, polygon_holds_closed, Chunk, LegPath, Xy, MAX_DEPTH, SAGITTA_M,
};
use crate::route::Route;
use crate::turns::TurnFinding;

/// Where a feature lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape<'a> {
    /// A single position (one sounding, a point feature).
    Point(LonLat),
    /// A feature's whole geometry: points, soundings (each a point), lines or areas.
    Geometry(&'a Geometry),
}

/// A feature to measure against the legs.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate<'a> {
    /// Its shape.
    pub shape: Shape<'a>,
    /// `[west, south, east, north]` of its vertices, degrees; a candidate without one is never
    /// near anything.
    pub bbox: Option<[f64; 4]>,
    /// Polygons inside which it does not count (closed: their boundary too).
    pub mask: Vec<&'a Polygon>,
}

impl<'a> Shape<'a> {
    /// Its vertices in order: the point, each sounding's position, each chain's or each ring's
    /// (exterior, then holes) positions.
    pub(crate) fn vertices(self) -> Box<dyn Iterator<Item = LonLat> + 'a> {
        match self {
            Shape::Point(p) => Box::new(std::iter::once(p)),
            Shape::Geometry(Geometry::Point(p)) => Box::new(std::iter::once(*p)),
            Shape::Geometry(Geometry::Soundings(s)) => {
                Box::new(s.iter().map(|s| LonLat::new(s.lon, s.lat)))
            }
            Shape::Geometry(Geometry::Line(chains)) => Box::new(chains.iter().flatten().copied()),
            Shape::Geometry(Geometry::Area(polys)) => {
                Box::new(polys.iter().flat_map(rings).flatten().copied())
            }
            Shape::Geometry(Geometry::None) => Box::new(std::iter::empty()),
        }
    }
}

impl<'a> Candidate<'a> {
    /// A candidate of this shape, its box computed from its finite vertices, with no mask.
    pub fn new(shape: Shape<'a>) -> Self {
        Self {
            shape,
            bbox: BBox::of_points(shape.vertices()).map(|b| b.to_array()),
            mask: Vec::new(),
        }
    }
}

/// Which side of a leg a feature lies on, looking along the leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The leg crosses it (or passes through its point): distance 0.
    OnLeg,
    /// To port (left).
    Port,
    /// To starboard (right).
    Starboard,
    /// Neither: a leg of no length, or the feature dead ahead or astern of the leg's end.
    Ahead,
}

/// One candidate near one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Index of the candidate in the slice given to [`RoutePath::near`].
    pub candidate: usize,
    /// Geodesic distance between [`on_leg`](Self::on_leg) and [`on_feature`](Self::on_feature),
    /// metres (0 when crossed).
    pub distance_m: f64,
    /// Whether the leg crosses the feature (enters its area, crosses its line, passes through
    /// its point); then the two positions are where the leg first meets it.
    pub crossed: bool,
    /// The side of the leg it lies on.
    pub side: Side,
    /// The point of the leg closest to the feature (the first point on it when crossed).
    pub on_leg: LonLat,
    /// The point of the feature closest to the leg.
    pub on_feature: LonLat,
    /// Distance along the leg from its start to `on_leg`, metres.
    pub along_m: f64,
}

impl Hit {
    /// Whether the feature lies within the corridor of `port_m` and `starboard_m` metres either
    /// side of the leg (the larger of the two for [`Side::Ahead`]).
    pub fn within(&self, port_m: f64, starboard_m: f64) -> bool {
        match self.side {
            Side::OnLeg => true,
            Side::Port => self.distance_m <= port_m,
            Side::Starboard => self.distance_m <= starboard_m,
            Side::Ahead => self.distance_m <= port_m.max(starboard_m),
        }
    }
}

/// A route cut into the pieces a check measures on (see [`geometry`](crate::geometry)), each
/// leg as it is sailed between the arcs of its turns ([`crate::turns`]).
#[derive(Debug, Clone)]
pub struct RoutePath {
    pub(crate) legs: Vec<LegPath>,
    pub(crate) turns: Vec<TurnFinding>,
}

impl RoutePath {
    /// Cuts every leg of the route, turning on the arcs of the radii its waypoints give
    /// ([`Waypoint::radius_m`](crate::Waypoint::radius_m); a waypoint without one is a
    /// corner).
    ///
    /// # Errors
    /// [`CheckError::AntimeridianLeg`] for a leg across the antimeridian and
    /// [`CheckError::PolarLeg`] for one beyond ±85° of latitude.
    pub fn new(route: &Route) -> Result<Self, CheckError> {
        Self::with_turn_radius(route, 0.0)
    }

    /// As [`new`](Self::new), with `radius_m` metres for every waypoint that gives no radius
    /// of its own (the vessel's turn radius).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_turn_radius(route: &Route, radius_m: f64) -> Result<Self, CheckError> {
        let (turns, findings) = crate::turns::turns(route, radius_m)?;
        let legs = route
            .legs()
            .map(|l| LegPath::sailed(&l, turns[l.index].as_ref(), turns[l.index + 1].as_ref()))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            legs,
            turns: findings,
        })
    }

    /// The turns measured, in order: the waypoints with a turn radius where the course
    /// changes.
    pub fn turns(&self) -> &[TurnFinding] {
        &self.turns
    }

    /// Number of legs.
    pub fn len(&self) -> usize {
        self.legs.len()
    }

    /// Whether there are no legs (never, for a [`Route`]).
    pub fn is_empty(&self) -> bool {
        self.legs.is_empty()
    }

    /// Geodesic length of each leg, metres.
    pub fn leg_lengths_m(&self) -> impl Iterator<Item = f64> + '_ {
        self.legs.iter().map(|l| l.length_m)
    }

    /// For every leg, every candidate within `reach_m` metres of it (crossed ones included),
    /// ordered by distance then candidate. Runs on rayon's pool, one task per leg and
    /// candidate block.
    pub fn near(&self, candidates: &[Candidate<'_>], reach_m: f64) -> Vec<Vec<Hit>> {
        self.legs
            .par_iter()
            .map(|leg| near_leg(leg, candidates, reach_m))
            .collect()
    }
}

/// Every candidate within `reach_m` of one leg.
pub(crate) fn near_leg(leg: &LegPath, candidates: &[Candidate<'_>], reach_m: f64) -> Vec<Hit> {
    let reach_m = if reach_m.is_finite() {
        reach_m.max(0.0)
    } else {
        0.0
    };
    let leg_box = grow(leg.bbox, reach_m);
    let mut hits: Vec<Hit> = candidates
        .par_iter()
        .enumerate()
        .filter(|(_, c)| c.bbox.is_some_and(|b| meets(&b, &leg_box)))
        .filter_map(|(i, c)| measure(leg, c, reach_m).map(|h| Hit { candidate: i, ..h }))
        .filter(|h| h.crossed || h.distance_m <= reach_m)
        .collect();
    hits.sort_by(|a, b| {
        a.distance_m
            .total_cmp(&b.distance_m)
            .then(a.candidate.cmp(&b.candidate))
    });
    hits
}

/// The best pair found so far on one leg.
#[derive(Debug, Clone, Copy)]
struct Best {
    /// Squared plane distance (0 when crossed).
    d2: f64,
    /// (chunk, piece, fraction) on the leg: the order along it.
    at: (usize, usize, f64),
    on_leg: LonLat,
    on_feature: LonLat,
    along_m: f64,
    side: Side,
}

/// Measures one candidate against one leg, chunk by chunk.
struct Probe<'l> {
    chunk_index: usize,
    chunk: &'l Chunk,
    /// The leg piece boxes in the plane.
    boxes: Vec<[f64; 4]>,
    best: Option<Best>,
    /// Plane distance beyond which nothing is wanted (grown by the scale error).
    reach: f64,
}

impl Probe<'_> {
    fn limit2(&self) -> f64 {
        let r = self
            .best
            .map_or(self.reach, |b| b.d2.sqrt().min(self.reach));
        r * r
    }

    fn offer(&mut self, d2: f64, piece: usize, t: f64, on_feature: LonLat, f_xy: Xy) {
        let at = (self.chunk_index, piece, t);
        let better = match self.best {
            None => true,
            // Among crossings (and exact touches) the first along the leg wins.
            Some(b) if d2 == 0.0 && b.d2 == 0.0 => at < b.at,
            Some(b) => d2 < b.d2,
        };
        if !better {
            return;
        }
        let c = self.chunk;
        let (p0, p1) = (c.xy[piece], c.xy[piece + 1]);
        let on_leg = lerp(c.ll[piece], c.ll[piece + 1], t);
        let along_m = c.along_m[piece] + t * (c.along_m[piece + 1] - c.along_m[piece]);
        let side = if d2 == 0.0 {
            Side::OnLeg
        } else {
            let l = [p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1])];
            let dir = [p1[0] - p0[0], p1[1] - p0[1]];
            let s = cross(dir, [f_xy[0] - l[0], f_xy[1] - l[1]]);
            if s > 0.0 {
                Side::Port
            } else if s < 0.0 {
                Side::Starboard
            } else {
                Side::Ahead
            }
        };
        self.best = Some(Best {
            d2,
            at,
            on_leg,
            on_feature,
            along_m,
            side,
        });
    }

    /// A point of the feature.
    fn point(&mut self, p: LonLat) {
        let (x, y) = self.chunk.proj.forward(p.lon, p.lat);
        let q = [x, y];
        for i in 0..self.boxes.len() {
            if box_gap2(&self.boxes[i], &[x, y, x, y]) > self.limit2() {
                continue;
            }
            let (a, b) = (self.chunk.xy[i], self.chunk.xy[i + 1]);
            let t = closest_on_segment(q, a, b);
            let l = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let d2 = (q[0] - l[0]).powi(2) + (q[1] - l[1]).powi(2);
            if d2 <= self.limit2() {
                self.offer(d2, i, t, p, q);
            }
        }
    }

    /// The part of a feature's edge between fractions `t0` and `t1` of `a → b` (straight in
    /// longitude/latitude), bisected until its chords keep to the bound.
    fn edge(&mut self, a: LonLat, b: LonLat, t0: f64, t1: f64) {
        let proj = &self.chunk.proj;
        let fwd = |t: f64| {
            let p = lerp(a, b, t);
            let (x, y) = proj.forward(p.lon, p.lat);
            (t, p, [x, y])
        };
        let mut pts = vec![fwd(t0)];
        let mut stack = vec![(fwd(t0), fwd(t1), 0u32)];
        while let Some((s, e, depth)) = stack.pop() {
            let m = fwd(0.5 * (s.0 + e.0));
            let mid = [0.5 * (s.2[0] + e.2[0]), 0.5 * (s.2[1] + e.2[1])];
            let sag = (m.2[0] - mid[0]).hypot(m.2[1] - mid[1]);
            if depth < MAX_DEPTH && sag > SAGITTA_M {
                // Second half last, so the first half is taken next: points stay in order.
                stack.push((m, e, depth + 1));
                stack.push((s, m, depth + 1));
            } else {
                pts.push(e);
            }
        }
        for w in pts.windows(2) {
            let (f0, f1) = (w[0].2, w[1].2);
            let fb = [
                f0[0].min(f1[0]),
                f0[1].min(f1[1]),
                f0[0].max(f1[0]),
                f0[1].max(f1[1]),
            ];
            for i in 0..self.boxes.len() {
                if box_gap2(&self.boxes[i], &fb) > self.limit2() {
                    continue;
                }
                let (l0, l1) = (self.chunk.xy[i], self.chunk.xy[i + 1]);
                let (d2, t, u) = closest_segments(l0, l1, f0, f1);
                if d2 <= self.limit2() {
                    let on_feature = lerp(w[0].1, w[1].1, u);
                    let f_xy = [f0[0] + u * (f1[0] - f0[0]), f0[1] + u * (f1[1] - f0[1])];
                    self.offer(d2, i, t, on_feature, f_xy);
                }
            }
        }
    }
}

/// Squared gap between two plane boxes `[x0, y0, x1, y1]` (0 when they meet).
fn box_gap2(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    let dx = (b[0] - a[2]).max(a[0] - b[2]).max(0.0);
    let dy = (b[1] - a[3]).max(a[1] - b[3]).max(0.0);
    dx * dx + dy * dy
}

/// Whether a mask polygon holds `p`, its boundary included (a masked area's edge that runs
/// along a mask's edge, as a depth area's and a zone of confidence's along the cell's edge,
/// is masked).
fn masked(mask: &[&Polygon], p: LonLat) -> bool {
    mask.iter().any(|m| polygon_holds_closed(m, p))
}

/// The parts of `a → b` outside every mask polygon, as fraction intervals.
fn outside(a: LonLat, b: LonLat, mask: &[&Polygon]) -> Vec<(f64, f64)> {
    if mask.is_empty() {
        return vec![(0.0, 1.0)];
    }
    keep(a, b, cuts(a, b, mask.iter().copied()), |p| !masked(mask, p))
}

/// The intervals between consecutive cuts whose midpoint passes `keep_at`, merged.
fn keep(a: LonLat, b: LonLat, ts: Vec<f64>, keep_at: impl Fn(LonLat) -> bool) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for w in ts.windows(2) {
        if w[1] <= w[0] || !keep_at(lerp(a, b, 0.5 * (w[0] + w[1]))) {
            continue;
        }
        match out.last_mut() {
            Some(last) if last.1 == w[0] => last.1 = w[1],
            _ => out.push((w[0], w[1])),
        }
    }
    out
}

fn rings(p: &Polygon) -> impl Iterator<Item = &Vec<LonLat>> {
    std::iter::once(&p.exterior).chain(&p.holes)
}

fn edge_box(a: LonLat, b: LonLat) -> [f64; 4] {
    [
        a.lon.min(b.lon),
        a.lat.min(b.lat),
        a.lon.max(b.lon),
        a.lat.max(b.lat),
    ]
}

/// The hit of one candidate on one leg, if it is within reach (candidate index left 0).
fn measure(leg: &LegPath, c: &Candidate<'_>, reach_m: f64) -> Option<Hit> {
    let bbox = c.bbox?;
    let mut best: Option<Best> = None;
    // The plane distance of a geodesic distance d is at most d·(1 + 10⁻⁵) within the
    // clearance search of any chunk (see the module doc of `geometry`): the slack keeps what
    // the plane puts just beyond the reach; the geodesic distance decides in the end.
    let reach = reach_m * (1.0 + 1e-5) + 0.01;
    let points: Vec<LonLat> = match c.shape {
        Shape::Point(p) => vec![p],
        Shape::Geometry(Geometry::Point(p)) => vec![*p],
        Shape::Geometry(Geometry::Soundings(s)) => {
            s.iter().map(|s| LonLat::new(s.lon, s.lat)).collect()
        }
        _ => Vec::new(),
    };
    let points: Vec<LonLat> = points
        .into_iter()
        .filter(|p| p.lon.is_finite() && p.lat.is_finite() && !masked(&c.mask, *p))
        .collect();
    for (k, chunk) in leg.chunks.iter().enumerate() {
        let near = grow(chunk.bbox, reach_m);
        if !meets(&bbox, &near) {
            continue;
        }
        let boxes = chunk
            .xy
            .windows(2)
            .map(|w| {
                [
                    w[0][0].min(w[1][0]),
                    w[0][1].min(w[1][1]),
                    w[0][0].max(w[1][0]),
                    w[0][1].max(w[1][1]),
                ]
            })
            .collect();
        let mut probe = Probe {
            chunk_index: k,
            chunk,
            boxes,
            best,
            reach,
        };
        for &p in points
            .iter()
            .filter(|p| meets(&[p.lon, p.lat, p.lon, p.lat], &near))
        {
            probe.point(p);
        }
        let edges = |chains: &mut dyn Iterator<Item = &Vec<LonLat>>, probe: &mut Probe<'_>| {
            for chain in chains {
                for e in chain.windows(2) {
                    if !(e[0].lon.is_finite()
                        && e[0].lat.is_finite()
                        && e[1].lon.is_finite()
                        && e[1].lat.is_finite())
                    {
                        continue;
                    }
                    if meets(&edge_box(e[0], e[1]), &near) {
                        for (t0, t1) in outside(e[0], e[1], &c.mask) {
                            probe.edge(e[0], e[1], t0, t1);
                        }
                    }
                }
            }
        };
        match c.shape {
            Shape::Geometry(Geometry::Line(chains)) => edges(&mut chains.iter(), &mut probe),
            Shape::Geometry(Geometry::Area(polys)) => {
                edges(&mut polys.iter().flat_map(rings), &mut probe);
                area_mask_edges(polys, &c.mask, &near, &mut probe);
                // A leg that starts inside the area crosses it at its start.
                let start = chunk.ll[0];
                if k == 0
                    && polys.iter().any(|p| polygon_holds(p, start))
                    && !masked(&c.mask, start)
                {
                    probe.offer(0.0, 0, 0.0, start, chunk.xy[0]);
                }
            }
            _ => {}
        }
        best = probe.best;
    }
    let b = best?;
    let crossed = b.d2 == 0.0;
    let distance_m = if crossed {
        0.0
    } else {
        geodesic_m(b.on_leg, b.on_feature)
    };
    Some(Hit {
        candidate: 0,
        distance_m,
        crossed,
        side: b.side,
        on_leg: b.on_leg,
        on_feature: if crossed { b.on_leg } else { b.on_feature },
        along_m: b.along_m,
    })
}

/// The edges of the mask inside the area (and outside the other mask polygons): where the
/// mask cuts the area, they are the boundary of what is left of it.
///
/// An edge two mask polygons share (two zones of confidence of one cell, drawn on one edge of
/// its topology) lies inside the mask on both sides: it bounds nothing and is left out.
fn area_mask_edges(polys: &[Polygon], mask: &[&Polygon], near: &[f64; 4], probe: &mut Probe<'_>) {
    let shared = shared_edges(mask, near);
    for (mi, m) in mask.iter().enumerate() {
        for ring in rings(m) {
            for e in ring.windows(2) {
                if !meets(&edge_box(e[0], e[1]), near) || shared.contains(&edge_key(e[0], e[1])) {
                    continue;
                }
                let others = mask
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != mi)
                    .map(|(_, p)| *p);
                let ts = cuts(e[0], e[1], polys.iter().chain(others));
                // Inside the area, not on its edge (a mask edge along the area's own edge
                // bounds nothing), and outside the other mask polygons, their edges included.
                let inside = |p: LonLat| {
                    polys
                        .iter()
                        .any(|a| polygon_holds(a, p) && !on_boundary(a, p))
                        && !mask
                            .iter()
                            .enumerate()
                            .any(|(j, o)| j != mi && polygon_holds_closed(o, p))
                };
                for (t0, t1) in keep(e[0], e[1], ts, inside) {
                    probe.edge(e[0], e[1], t0, t1);
                }
            }
        }
    }
}

/// An edge's endpoints as exact bits, in a fixed order (the same for both directions).
type EdgeKey = [u64; 4];

fn edge_key(a: LonLat, b: LonLat) -> EdgeKey {
    let (a, b) = (
        (a.lon.to_bits(), a.lat.to_bits()),
        (b.lon.to_bits(), b.lat.to_bits()),
    );
    let (p, q) = if a <= b { (a, b) } else { (b, a) };
    [p.0, p.1, q.0, q.1]
}

/// The edges (near `near`) that more than one of the mask polygons has.
fn shared_edges(mask: &[&Polygon], near: &[f64; 4]) -> std::collections::HashSet<EdgeKey> {
    let mut seen = std::collections::HashMap::<EdgeKey, usize>::new();
    let mut shared = std::collections::HashSet::new();
    if mask.len() < 2 {
        return shared;
    }
    for (mi, m) in mask.iter().enumerate() {
        for ring in rings(m) {
            for e in ring
                .windows(2)
                .filter(|e| meets(&edge_box(e[0], e[1]), near))
            {
                let key = edge_key(e[0], e[1]);
                match seen.insert(key, mi) {
                    Some(other) if other != mi => {
                        shared.insert(key);
                    }
                    _ => {}
                }
            }
        }
    }
    shared
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(w: f64, s: f64, e: f64, n: f64) -> Polygon {
        let ring = [(w, s), (e, s), (e, n), (w, n), (w, s)];
        Polygon {
            exterior: ring.iter().map(|&(x, y)| LonLat::new(x, y)).collect(),
            holes: vec![],
        }
    }

    fn path(pts: &[(f64, f64)]) -> RoutePath {
        RoutePath::new(
            &Route::through(pts.iter().map(|&(lon, lat)| LonLat::new(lon, lat))).unwrap(),
        )
        .unwrap()
    }

    fn candidate<'a>(g: &'a Geometry, mask: Vec<&'a Polygon>) -> Candidate<'a> {
        Candidate {
            mask,
            ..Candidate::new(Shape::Geometry(g))
        }
    }

    #[test]
    fn sides_distances_and_crossings() {
        // A leg north along 10° E; an island 0.001° west, a point east, an area it crosses.
        let p = path(&[(10.0, 50.0), (10.0, 50.01)]);
        let west = Geometry::Area(vec![square(9.998, 50.004, 9.999, 50.006)]);
        let east = Geometry::Point(LonLat::new(10.0005, 50.005));
        let across = Geometry::Area(vec![square(9.9, 50.008, 10.1, 50.02)]);
        let line = Geometry::Line(vec![vec![
            LonLat::new(9.99, 50.002),
            LonLat::new(10.01, 50.002),
        ]]);
        let cands = [
            candidate(&west, vec![]),
            candidate(&east, vec![]),
            candidate(&across, vec![]),
            candidate(&line, vec![]),
        ];
        let hits = &p.near(&cands, 200.0)[0];
        assert_eq!(hits.len(), 4);
        let by = |i: usize| hits.iter().find(|h| h.candidate == i).unwrap();
        assert_eq!(by(0).side, Side::Port);
        assert!(
            (by(0).distance_m - 71.7).abs() < 0.1,
            "{}",
            by(0).distance_m
        );
        assert_eq!(by(1).side, Side::Starboard);
        assert!((by(1).distance_m - by(0).distance_m / 2.0).abs() < 0.01);
        assert!(by(2).crossed && by(2).distance_m == 0.0);
        assert!(
            (by(2).on_leg.lat - 50.008).abs() < 1e-9,
            "{:?}",
            by(2).on_leg
        );
        assert!(by(3).crossed && (by(3).on_leg.lat - 50.002).abs() < 1e-9);
        assert!(by(1).within(0.0, 40.0) && !by(1).within(100.0, 30.0));
        // Out of reach: nothing.
        assert!(p.near(&cands[..2], 20.0)[0].is_empty());
    }

    #[test]
    fn an_edge_two_mask_polygons_share_bounds_nothing() {
        // Two zones of confidence of one cell share the edge at 50.005° N; together they cover
        // the area where the leg crosses it, so the leg is 0.005° of longitude (358 m) from
        // what is left, not on the shared edge.
        let p = path(&[(10.0, 50.0), (10.0, 50.01)]);
        let area = Geometry::Area(vec![square(9.99, 50.004, 10.01, 50.006)]);
        let (south, north) = (
            square(9.995, 50.0, 10.005, 50.005),
            square(9.995, 50.005, 10.005, 50.01),
        );
        let hits = &p.near(&[candidate(&area, vec![&south, &north])], 1000.0)[0];
        assert_eq!(hits.len(), 1);
        assert!(!hits[0].crossed, "{:?}", hits[0]);
        assert!((hits[0].distance_m - 358.4).abs() < 0.5, "{:?}", hits[0]);
    }

    #[test]
    fn an_edge_along_the_mask_edge_is_masked() {
        // A depth area and the zone of confidence over its western part both end on the
        // cell's northern edge at 50.01° N (the same coordinates). Near that edge in the
        // western part nothing of the area is left: the nearest of it is the mask's eastern
        // edge at 10.005° E, not the area's northern edge 0.001° north of the leg.
        let p = path(&[(9.992, 50.009), (9.998, 50.009)]);
        let area = Geometry::Area(vec![square(9.99, 50.0, 10.01, 50.01)]);
        let west = square(9.99, 50.0, 10.005, 50.01);
        let hits = &p.near(&[candidate(&area, vec![&west])], 1000.0)[0];
        assert_eq!(hits.len(), 1, "{hits:?}");
        assert!(
            (hits[0].on_feature.lon - 10.005).abs() < 1e-9,
            "{:?}",
            hits[0]
        );
        let want = geodesic_m(LonLat::new(9.998, 50.009), LonLat::new(10.005, 50.009));
        assert!((hits[0].distance_m - want).abs() < 0.01, "{:?}", hits[0]);
    }

    #[test]
    fn a_mask_takes_away_what_it_covers() {
        let p = path(&[(10.0, 50.0), (10.0, 50.01)]);
        let area = Geometry::Area(vec![square(9.99, 50.004, 10.01, 50.006)]);
        // The mask covers the area where the leg crosses it, leaving its two ends 0.005° away.
        let mask = square(9.995, 50.0, 10.005, 50.01);
        let hits = &p.near(&[candidate(&area, vec![&mask])], 1000.0)[0];
        assert_eq!(hits.len(), 1);
        assert!(!hits[0].crossed);
        // 0.005° of longitude at 50° N is about 358 m.
        assert!(
            (hits[0].distance_m - 358.4).abs() < 0.5,
            "{}",
            hits[0].distance_m
        );
        assert!(
            (hits[0].on_feature.lon.abs() - 9.995).abs() < 1e-9
                || (hits[0].on_feature.lon - 10.005).abs() < 1e-9
        );
        // A point under the mask is gone; an area the mask cuts is measured to the mask's edge.
        let under = Geometry::Point(LonLat::new(10.001, 50.005));
        assert!(p.near(&[candidate(&under, vec![&mask])], 1000.0)[0].is_empty());
        let big = Geometry::Area(vec![square(9.9, 50.02, 10.1, 50.03)]);
        let part = square(9.9, 50.015, 10.1, 50.025);
        let hits = &p.near(&[candidate(&big, vec![&part])], 2000.0)[0];
        // What is left starts at 50.025° N: 0.015° of latitude north of the leg's end.
        assert!(
            (hits[0].on_feature.lat - 50.025).abs() < 1e-9,
            "{:?}",
            hits[0]
        );
        let want = geodesic_m(LonLat::new(10.0, 50.01), LonLat::new(10.0, 50.025));
        assert!(
            (hits[0].distance_m - want).abs() < 1e-6,
            "{}",
            hits[0].distance_m
        );
        assert_eq!(hits[0].side, Side::Ahead);
    }

    #[test]
    fn degenerate_geometry_does_not_panic() {
        let p = path(&[(10.0, 50.0), (10.0, 50.0)]);
        let empty = Geometry::Area(vec![Polygon::default()]);
        let repeated = Geometry::Line(vec![vec![LonLat::new(10.0, 50.0); 3], vec![]]);
        let nan = Geometry::Point(LonLat::new(f64::NAN, 50.0));
        let cands = [
            candidate(&empty, vec![]),
            candidate(&repeated, vec![]),
            Candidate {
                shape: Shape::Geometry(&nan),
                bbox: Some([9.0, 49.0, 11.0, 51.0]),
                mask: vec![],
            },
        ];
        let hits = &p.near(&cands, 100.0)[0];
        assert_eq!(hits.len(), 1);
        assert!(hits[0].crossed && hits[0].candidate == 1);
    }
}
