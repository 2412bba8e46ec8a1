//! Errors of the planner.

use std::fmt;

use encroute_grid::BlockCause;
use encroute_s57::LonLat;

use crate::explain::Explanation;

/// Which end of a route.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Endpoint {
    /// Where the route begins.
    Start,
    /// Where the route ends.
    Goal,
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// An 8-point compass direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Compass {
    /// North.
    N,
    /// North-east.
    NE,
    /// East.
    E,
    /// South-east.
    SE,
    /// South.
    S,
    /// South-west.
    SW,
    /// West.
    W,
    /// North-west.
    NW,
}

impl Compass {
    /// The 8-point direction of a displacement given as metres east and north.
    pub fn from_east_north(east: f64, north: f64) -> Self {
        let bearing = east.atan2(north).to_degrees().rem_euclid(360.0);
        const ALL: [Compass; 8] = [
            Compass::N,
            Compass::NE,
            Compass::E,
            Compass::SE,
            Compass::S,
            Compass::SW,
            Compass::W,
            Compass::NW,
        ];
        ALL[(((bearing + 22.5) / 45.0) as usize) % 8]
    }
}

impl fmt::Display for Compass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Compass::N => "north",
            Compass::NE => "north-east",
            Compass::E => "east",
            Compass::SE => "south-east",
            Compass::S => "south",
            Compass::SW => "south-west",
            Compass::W => "west",
            Compass::NW => "north-west",
        })
    }
}

/// A position printed the way a mariner reads it: `38.9012 N 76.4400 W`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Position(pub LonLat);

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let LonLat { lon, lat } = self.0;
        write!(
            f,
            "{:.4} {} {:.4} {}",
            lat.abs(),
            if lat < 0.0 { 'S' } else { 'N' },
            lon.abs(),
            if lon < 0.0 { 'W' } else { 'E' }
        )
    }
}

/// The nearest navigable cell to a position that is not navigable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearestFree {
    /// Centre of that cell.
    pub at: LonLat,
    /// Distance from the requested position to that centre, metres.
    pub distance_m: f64,
    /// Direction from the requested position to that centre.
    pub direction: Compass,
}

/// Everything that can go wrong while planning a route.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// An endpoint lies outside the grid (or is not a finite position).
    #[error("{which} {} lies outside the grid", Position(*.at))]
    OutsideGrid {
        /// Which endpoint.
        which: Endpoint,
        /// The requested position.
        at: LonLat,
    },
    /// An endpoint lies in a non-navigable cell and was not snapped.
    #[error("{}", blocked_message(*.which, *.at, .reason.as_deref(), .nearest.as_ref(), *.snap))]
    Blocked {
        /// Which endpoint.
        which: Endpoint,
        /// The requested position.
        at: LonLat,
        /// Why its cell is blocked, when the grid knows (boxed: the error stays small).
        reason: Option<Box<BlockCause>>,
        /// The nearest navigable cell, when there is one.
        nearest: Option<NearestFree>,
        /// The snap distance that was allowed, if any (the nearest water is farther).
        snap: Option<f64>,
    },
    /// No navigable connection joins the endpoints.
    #[error(
        "no route from {} to {}: the endpoints are in separate waters (no navigable \
         connection joins them on this grid)",
        Position(*.start),
        Position(*.goal)
    )]
    NoPath {
        /// The start position used by the search.
        start: LonLat,
        /// The goal position used by the search.
        goal: LonLat,
    },
    /// No navigable connection joins the endpoints on a grid where the operator's zones
    /// block cells (so the zones may be what closes the way).
    #[error(
        "no route from {} to {}: the endpoints are in separate waters on this grid, where {}",
        Position(*.start),
        Position(*.goal),
        zones_clause(.zones)
    )]
    NoPathInZones {
        /// The start position used by the search.
        start: LonLat,
        /// The goal position used by the search.
        goal: LonLat,
        /// The zones that block cells of the grid, as the grid names them
        /// (`"keep-out zone 'closure'"`, `"outside the keep-in zone 'survey box'"`).
        zones: Vec<String>,
    },
    /// No navigable connection joins the endpoints, and why: the way nearest to open, where
    /// and by what it is blocked, and what would open it ([`explain`](crate::explain())).
    #[error("{0}")]
    Explained(Box<Explanation>),
    /// An option has a value that cannot be used.
    #[error("invalid option: {kind}")]
    InvalidOption {
        /// Which option, and its value.
        kind: OptionKind,
    },
    /// The grid has more cells than the search can index.
    #[error("the grid has {cells} cells, more than the planner can search ({max})")]
    TooLarge {
        /// Cells in the grid.
        cells: usize,
        /// The largest supported number of cells.
        max: usize,
    },
}

/// An option of [`PlanOptions`](crate::PlanOptions) with a value that cannot be used
/// ([`PlanError::InvalidOption`]).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum OptionKind {
    /// An algorithm name that is not one of [`Algorithm::ALL`](crate::Algorithm::ALL).
    Algorithm {
        /// The name given.
        name: String,
    },
    /// A snap distance that is negative or not finite, metres.
    Snap {
        /// The distance given.
        metres: f64,
    },
    /// A goal at the start position itself: a route of no length is not a route.
    SameEnds {
        /// The position given for both.
        at: LonLat,
    },
}

impl fmt::Display for OptionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptionKind::Algorithm { name } => write!(
                f,
                "unknown algorithm {name:?}; expected one of dijkstra, astar, improved-astar, \
                 theta-star"
            ),
            OptionKind::Snap { metres } => write!(
                f,
                "the snap distance must be a non-negative number of metres, not {metres}"
            ),
            OptionKind::SameEnds { at } => write!(
                f,
                "the goal is the start itself ({:.6}, {:.6}); a route needs two different positions",
                at.lat, at.lon
            ),
        }
    }
}

/// `keep-out zone 'a' blocks cells` (and more, joined), for [`PlanError::NoPathInZones`].
fn zones_clause(zones: &[String]) -> String {
    let list = zones.join(" and ");
    let verb = if zones.len() == 1 { "blocks" } else { "block" };
    format!("{list} {verb} cells")
}

/// The zones that block cells of `grid` (their reasons without clearance, each once):
/// what [`PlanError::NoPathInZones`] names.
pub(crate) fn zone_reasons(grid: &encroute_grid::NavGrid) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in grid.reasons() {
        let zone = match r.origin() {
            BlockCause::KeepOut { name, .. } => BlockCause::KeepOut {
                name: name.clone(),
                clearance: 0.0,
            },
            BlockCause::OutsideKeepIn { names, .. } => BlockCause::OutsideKeepIn {
                names: names.clone(),
                clearance: 0.0,
            },
            _ => continue,
        };
        let text = zone.to_string();
        if !out.contains(&text) {
            out.push(text);
        }
    }
    out
}

fn blocked_message(
    which: Endpoint,
    at: LonLat,
    reason: Option<&BlockCause>,
    nearest: Option<&NearestFree>,
    snap: Option<f64>,
) -> String {
    let mut s = format!("{which} {} lies ", Position(at));
    match reason {
        // "lies on land", "lies in keep-out zone 'x'", but "lies outside the charts'
        // coverage", "lies within 50 m of …".
        Some(r) => s.push_str(&format!("{}{r}", r.preposition())),
        None => s.push_str("in a non-navigable cell"),
    }
    match nearest {
        Some(n) => {
            s.push_str(&format!(
                "; the nearest navigable water is {:.0} m to the {}",
                n.distance_m, n.direction
            ));
            if let Some(limit) = snap {
                s.push_str(&format!(", farther than the snap distance of {limit:.0} m"));
            }
        }
        None => s.push_str("; the grid has no navigable water"),
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_grid::DangerCause;
    use encroute_s57::ObjectClass;

    #[test]
    fn blocked_message_reads_like_a_sentence() {
        let e = PlanError::Blocked {
            which: Endpoint::Start,
            at: LonLat::new(-76.44, 38.9012),
            reason: Some(Box::new(BlockCause::Danger {
                class: ObjectClass::LNDARE,
                rcid: 5213,
                cell_name: "US4MD81M".into(),
                why: DangerCause::Always { what: "land" },
            })),
            nearest: Some(NearestFree {
                at: LonLat::new(-76.438, 38.899),
                distance_m: 240.4,
                direction: Compass::SE,
            }),
            snap: None,
        };
        assert_eq!(
            e.to_string(),
            "start 38.9012 N 76.4400 W lies on land (LNDARE, RCID 5213 in US4MD81M); the \
             nearest navigable water is 240 m to the south-east"
        );
        assert_eq!(Compass::from_east_north(1.0, -1.0), Compass::SE);
        assert_eq!(Compass::from_east_north(0.0, 1.0), Compass::N);
        assert_eq!(Compass::from_east_north(-1.0, 0.1), Compass::W);
    }

    #[test]
    fn invalid_options_read_as_before() {
        let e = |kind| PlanError::InvalidOption { kind }.to_string();
        assert_eq!(
            e(OptionKind::Algorithm { name: "bfs".into() }),
            "invalid option: unknown algorithm \"bfs\"; expected one of dijkstra, astar, \
             improved-astar, theta-star"
        );
        assert_eq!(
            e(OptionKind::Snap { metres: -5.0 }),
            "invalid option: the snap distance must be a non-negative number of metres, not -5"
        );
    }

    #[test]
    fn coverage_and_clearance_reasons_read_without_on() {
        let msg = |reason: BlockCause| {
            PlanError::Blocked {
                which: Endpoint::Goal,
                at: LonLat::new(-76.0, 38.0),
                reason: Some(Box::new(reason)),
                nearest: None,
                snap: None,
            }
            .to_string()
        };
        assert_eq!(
            msg(BlockCause::OutsideCoverage),
            "goal 38.0000 N 76.0000 W lies outside the charts' coverage; the grid has no \
             navigable water"
        );
        let land = BlockCause::Danger {
            class: ObjectClass::LNDARE,
            rcid: 7,
            cell_name: "US4MD81M".into(),
            why: DangerCause::Always { what: "land" },
        };
        assert!(msg(BlockCause::Clearance {
            metres: 50.0,
            of: Box::new(land)
        })
        .starts_with("goal 38.0000 N 76.0000 W lies within 50 m of land (LNDARE, RCID 7"));
    }
}
