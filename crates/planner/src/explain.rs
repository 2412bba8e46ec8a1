//! Why no route exists: when the endpoints are in separate waters, the way between them that is
//! nearest to open, where it is blocked, by what, and what would open it.
//!
//! Every blocked cell is priced by how far its cause ([`BlockCause`]) is from passing, as a
//! penalty on top of its length (a move into it costs `length × (1 + penalty)`):
//!
//! | cause | what opens it ([`Fix`]) | penalty |
//! |---|---|---|
//! | a depth below the safety depth (DRVAL1, VALSOU, a sounding, an assumed wreck depth; with the ZOC margin, the depth less its uncertainty) | a safety depth of at most that depth | [`BLOCKED`] + [`PER_METRE`] × the shortfall in metres; none when that depth leaves a draft under [`MIN_DRAFT`] |
//! | a vertical clearance below the air draft | an air draft of at most that clearance | [`BLOCKED`] + [`PER_METRE`] × the shortfall |
//! | the hazard clearance around a danger | a clearance below the cell's distance to it, or what opens that danger, whichever is nearer | [`BLOCKED`] + [`PER_METRE_OF_CLEARANCE`] × the clearance given up |
//! | an area the policy blocks (RESTRN 7, a marine farm, what `--avoid` names) | allowing its class or RESTRN value | [`BLOCKED`] + [`RULE`] |
//! | a keep-out zone, outside the keep-in zones | leaving the zone out | [`BLOCKED`] + [`RULE`] |
//! | an unknown depth, an overhead obstruction of unknown clearance | taking unknown depths as navigable, no air draft | [`BLOCKED`] + [`UNKNOWN`] |
//! | land, a construction, ground that dries, the charts' edge, a cell of no known cause | nothing | infinite |
//!
//! The search runs in two passes over the grid's 8 moves, and a diagonal move needs its two
//! corner cells opened as the planners need them free:
//!
//! 1. **Bottleneck.** A Dijkstra on the largest penalty along the way (a way's key is the
//!    worst cell it needs opened) gives the least that any way between the endpoints needs:
//!    for one kind of cause, the largest draft (or clearance, or air draft) for which a way
//!    exists at all.
//! 2. **Cheapest.** Among the ways that need nothing worse, an A* (Euclidean heuristic: every
//!    move costs at least its length) finds the one of least total cost, so the way crosses
//!    as few and as mildly blocked cells as it can, and no farther than it must.
//!
//! The way's blocked cells, in order, are cut into [`Stretch`]es (consecutive cells opened by
//! the same kind of change), each with the cell that decides its value (the shallowest, the
//! nearest to its danger) and that cell's cause; the [`Opening`] is every change together,
//! as vessel values: the largest draft that passes is the least depth on the way less the
//! under-keel clearance. A cell records only the cause highest in the danger table, so an
//! opening can fall short (a sounding shallower than the depth area it lies in): give its
//! vessel back to the planner on a grid built for it, and explain again if it still fails
//! (the facade does, `encroute::no_route`).
//!
//! ```
//! use encroute_grid::{BlockCause, DangerCause, Frame, LocalProjection, NavGrid, VesselProfile};
//! use encroute_planner::{explain, Fix};
//! use encroute_s57::{AttributeCode, LonLat, ObjectClass};
//!
//! // A 30 × 10 grid of 10 m cells split by a bar 1.8 m deep at column 15.
//! let (w, h) = (30u32, 10u32);
//! let blocked: Vec<bool> = (0..w * h).map(|i| i % w == 15).collect();
//! let reason: Vec<u32> = blocked.iter().map(|&b| u32::from(b)).collect();
//! let bar = BlockCause::Danger {
//!     class: ObjectClass::DEPARE,
//!     rcid: 4302,
//!     cell_name: "XX5BAR".into(),
//!     why: DangerCause::Shallow {
//!         what: "depth area",
//!         attribute: AttributeCode::DRVAL1,
//!         depth: 1.8,
//!         safety_depth: 3.0,
//!     },
//! };
//! let projection = LocalProjection::new(-76.4, 38.8);
//! let frame = Frame::Metric { projection, x0: 0.0, y0: 100.0, size: 10.0 };
//! let grid = NavGrid::from_parts(frame, w, h, &blocked, Some(&reason), vec![bar])?;
//! let vessel = VesselProfile::new(2.5).with_ukc(0.5);
//!
//! let west = grid.center_of(encroute_grid::Cell::new(5, 2));
//! let east = grid.center_of(encroute_grid::Cell::new(5, 27));
//! let why = explain(&grid, &vessel, west, east).expect("both ends on the grid");
//! assert_eq!(why.stretches.len(), 1);
//! assert_eq!(why.stretches[0].fix, Fix::Depth { depth: 1.8 });
//! assert_eq!(why.opening.draft, Some(1.3)); // 1.8 m less the 0.5 m under-keel clearance
//! println!("{why}");
//! # Ok::<(), encroute_grid::GridError>(())
//! ```

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::fmt;

use encroute_grid::{AreaSelector, BlockCause, DangerCause, NavGrid, VesselProfile};
use encroute_s57::LonLat;

use crate::error::Position;
use crate::search::{Entry, STEPS};

/// The penalty of every blocked cell that some change opens, before what the change costs:
/// a way never crosses a blocked cell it can go round within about ten cells.
pub const BLOCKED: f64 = 10.0;
/// The penalty per metre of depth (or of vertical clearance) that a cell lacks.
pub const PER_METRE: f64 = 1000.0;
/// The penalty per metre of hazard clearance given up: 100 m cost as much as 1 m of depth.
pub const PER_METRE_OF_CLEARANCE: f64 = 10.0;
/// The penalty of an area to allow or a zone to leave out: as much as 1 m of depth.
pub const RULE: f64 = 1000.0;
/// The penalty of a depth or a vertical clearance the chart does not give.
pub const UNKNOWN: f64 = 2000.0;
/// The least draft an opening offers, metres: a depth that leaves less than this under the
/// under-keel clearance opens for no vessel.
pub const MIN_DRAFT: f64 = 0.1;
/// The least air draft an opening offers, metres.
pub const MIN_AIR_DRAFT: f64 = 0.5;

/// What opens one blocked cell.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Fix {
    /// A safety depth (draft + under-keel clearance) of at most `depth` metres: the charted
    /// depth, less its zone of confidence's uncertainty under the ZOC margin.
    Depth {
        /// The depth, metres.
        depth: f64,
    },
    /// An air draft of at most the vertical clearance of an overhead obstruction, metres.
    AirDraft {
        /// The clearance, metres.
        clearance: f64,
    },
    /// No air draft: an overhead obstruction whose vertical clearance the chart does not give.
    NoAirDraft,
    /// A hazard clearance below the cell's distance to the danger it keeps clear of, metres.
    Clearance {
        /// The distance between the cell's square and the nearest blocked square, metres.
        distance: f64,
    },
    /// Allowing an area the policy blocks (`--allow CLASS` or `--allow RESTRN=N`).
    Allow(AreaSelector),
    /// Leaving out the operator's keep-out zone of this name.
    LeaveOut(String),
    /// Leaving out the operator's keep-in zones.
    LeaveKeepIn,
    /// Taking the depths the chart does not give as navigable.
    UnknownDepths,
}

impl Fix {
    /// What opens a cell blocked for `cause` itself (a clearance band is priced with its
    /// distance, see the [module](self)); `None` when nothing does.
    pub fn of(cause: &BlockCause) -> Option<Fix> {
        match cause {
            BlockCause::Danger { class, why, .. } => match why {
                DangerCause::Shallow { depth, .. }
                | DangerCause::Sounding { depth, .. }
                | DangerCause::AssumedDepth { depth, .. } => Some(Fix::Depth { depth: *depth }),
                DangerCause::Uncertain {
                    depth, uncertainty, ..
                } => Some(Fix::Depth {
                    depth: depth - uncertainty,
                }),
                DangerCause::UnknownDepth { .. } => Some(Fix::UnknownDepths),
                DangerCause::Overhead { clearance, .. } => Some(Fix::AirDraft {
                    clearance: *clearance,
                }),
                DangerCause::UnknownClearance { .. } => Some(Fix::NoAirDraft),
                DangerCause::Restricted { restrn, .. } => {
                    Some(Fix::Allow(AreaSelector::Restrn(*restrn)))
                }
                DangerCause::Area { .. } => Some(Fix::Allow(AreaSelector::Class(*class))),
                _ => None,
            },
            BlockCause::KeepOut { name, .. } => Some(Fix::LeaveOut(name.clone())),
            BlockCause::OutsideKeepIn { .. } => Some(Fix::LeaveKeepIn),
            _ => None,
        }
    }

    /// The penalty of a cell this opens, for `vessel` (see the [module](self)); infinite when
    /// no vessel value opens it.
    pub fn penalty(&self, vessel: &VesselProfile) -> f64 {
        match self {
            Fix::Depth { depth } if depth - vessel.ukc >= MIN_DRAFT => {
                BLOCKED + PER_METRE * (vessel.safety_depth() - depth).max(0.0)
            }
            Fix::AirDraft { clearance } if *clearance >= MIN_AIR_DRAFT => {
                let air = vessel.air_draft.unwrap_or(*clearance);
                BLOCKED + PER_METRE * (air - clearance).max(0.0)
            }
            Fix::Clearance { distance } => {
                BLOCKED + PER_METRE_OF_CLEARANCE * (vessel.clearance - distance).max(0.0)
            }
            Fix::Allow(_) | Fix::LeaveOut(_) | Fix::LeaveKeepIn => BLOCKED + RULE,
            Fix::NoAirDraft | Fix::UnknownDepths => BLOCKED + UNKNOWN,
            Fix::Depth { .. } | Fix::AirDraft { .. } => f64::INFINITY,
        }
    }

    /// Whether two fixes are changes of the same kind (one stretch): the same vessel value, or
    /// the same area or zone.
    pub fn same_kind(&self, other: &Fix) -> bool {
        match (self, other) {
            (Fix::Allow(a), Fix::Allow(b)) => a == b,
            (Fix::LeaveOut(a), Fix::LeaveOut(b)) => a == b,
            _ => std::mem::discriminant(self) == std::mem::discriminant(other),
        }
    }

    /// Whether `self` asks more of the vessel than `other` (of the same kind): the smaller
    /// depth, clearance or distance decides a stretch.
    fn stricter(&self, other: &Fix) -> bool {
        match (self, other) {
            (Fix::Depth { depth: a }, Fix::Depth { depth: b }) => a < b,
            (Fix::AirDraft { clearance: a }, Fix::AirDraft { clearance: b }) => a < b,
            (Fix::Clearance { distance: a }, Fix::Clearance { distance: b }) => a < b,
            _ => false,
        }
    }
}

/// One stretch of the way nearest to open: consecutive blocked cells that the same kind of
/// change opens.
#[derive(Debug, Clone, PartialEq)]
pub struct Stretch {
    /// Centre of the cell that decides what opens it (the shallowest, the nearest to its
    /// danger; the first for an area or zone).
    pub at: LonLat,
    /// Centre of its first cell along the way.
    pub from: LonLat,
    /// Centre of its last cell along the way.
    pub to: LonLat,
    /// How many blocked cells of the way it holds.
    pub cells: usize,
    /// Why the deciding cell is blocked.
    pub cause: BlockCause,
    /// What opens the deciding cell, and so the stretch.
    pub fix: Fix,
}

/// What opens the whole way, as vessel values: each `None` (or empty, or false) is a value
/// the way does not need changed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Opening {
    /// The largest draft that passes, metres (the least depth less the under-keel
    /// clearance, rounded down to the centimetre).
    pub draft: Option<f64>,
    /// The least depth on the way that [`draft`](Self::draft) comes from, metres (less its
    /// zone of confidence's uncertainty under the ZOC margin).
    pub least_depth: Option<f64>,
    /// The largest hazard clearance that passes, whole metres.
    pub clearance: Option<f64>,
    /// The largest air draft that passes, metres.
    pub air_draft: Option<f64>,
    /// The air draft left unset (an overhead obstruction of unknown clearance).
    pub no_air_draft: bool,
    /// The areas to allow, in the order the way meets them.
    pub allow: Vec<AreaSelector>,
    /// The keep-out zones to leave out, by name.
    pub leave_out: Vec<String>,
    /// The keep-in zones left out.
    pub leave_keep_in: bool,
    /// Depths the chart does not give taken as navigable.
    pub unknown_depths: bool,
}

/// `x` rounded down to `1 / per` (centimetres: 100), so that the rounded value never
/// exceeds `x` by a rounding of its own.
fn floor_to(x: f64, per: f64) -> f64 {
    ((x * per + 1e-6).floor() / per).max(0.0)
}

impl Opening {
    /// The opening of one fix, for a vessel of this under-keel clearance.
    pub fn of(fix: &Fix, ukc: f64) -> Self {
        let mut o = Self::default();
        o.add(fix, ukc);
        o
    }

    /// Adds what opens `fix`, for a vessel of this under-keel clearance.
    pub fn add(&mut self, fix: &Fix, ukc: f64) {
        let min = |old: Option<f64>, new: f64| Some(old.map_or(new, |o: f64| o.min(new)));
        match fix {
            Fix::Depth { depth } => {
                // The largest draft d, in centimetres, with d + ukc ≤ depth in floating point.
                let mut d = floor_to(depth - ukc, 100.0);
                while d > 0.0 && d + ukc > *depth {
                    d = floor_to(d - 0.01, 100.0);
                }
                self.draft = min(self.draft, d);
                self.least_depth = min(self.least_depth, *depth);
            }
            Fix::AirDraft { clearance } => {
                self.air_draft = min(self.air_draft, floor_to(*clearance, 100.0));
            }
            // The clearance band is "within R metres" with R scaled up by at most 0.1 % where
            // the projection stretches the grid: a whole metre below 0.999 × the distance.
            Fix::Clearance { distance } => {
                let below = (distance * 0.999).ceil() - 1.0;
                self.clearance = min(self.clearance, below.max(0.0));
            }
            Fix::NoAirDraft => self.no_air_draft = true,
            Fix::Allow(s) => {
                if !self.allow.contains(s) {
                    self.allow.push(*s);
                }
            }
            Fix::LeaveOut(n) => {
                if !self.leave_out.contains(n) {
                    self.leave_out.push(n.clone());
                }
            }
            Fix::LeaveKeepIn => self.leave_keep_in = true,
            Fix::UnknownDepths => self.unknown_depths = true,
        }
    }

    /// Both openings at once: the smaller of each value, every area and zone of either.
    pub fn merge(&mut self, other: &Opening) {
        let min = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        self.draft = min(self.draft, other.draft);
        self.least_depth = min(self.least_depth, other.least_depth);
        self.clearance = min(self.clearance, other.clearance);
        self.air_draft = min(self.air_draft, other.air_draft);
        self.no_air_draft |= other.no_air_draft;
        for s in &other.allow {
            if !self.allow.contains(s) {
                self.allow.push(*s);
            }
        }
        for n in &other.leave_out {
            if !self.leave_out.contains(n) {
                self.leave_out.push(n.clone());
            }
        }
        self.leave_keep_in |= other.leave_keep_in;
        self.unknown_depths |= other.unknown_depths;
    }

    /// True when every change it makes `other` makes too, at least as far: no smaller
    /// draft, clearance or air draft, no area or zone `other` leaves as it is.
    pub fn asks_no_more_than(&self, other: &Opening) -> bool {
        let le = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (None, _) => true,
            (Some(_), None) => false,
            (Some(a), Some(b)) => a >= b,
        };
        le(self.draft, other.draft)
            && le(self.clearance, other.clearance)
            && le(self.air_draft, other.air_draft)
            && (!self.no_air_draft || other.no_air_draft)
            && self.allow.iter().all(|s| other.allow.contains(s))
            && self.leave_out.iter().all(|n| other.leave_out.contains(n))
            && (!self.leave_keep_in || other.leave_keep_in)
            && (!self.unknown_depths || other.unknown_depths)
    }

    /// Each kind of change it makes, as a [`Fix`] of that kind (for
    /// [`without`](Self::without) and [`explain_without`]).
    pub fn kinds(&self) -> Vec<Fix> {
        let mut out = Vec::new();
        if let Some(depth) = self.least_depth {
            out.push(Fix::Depth { depth });
        }
        if let Some(c) = self.clearance {
            out.push(Fix::Clearance { distance: c + 1.0 });
        }
        if let Some(clearance) = self.air_draft {
            out.push(Fix::AirDraft { clearance });
        }
        if self.no_air_draft {
            out.push(Fix::NoAirDraft);
        }
        out.extend(self.allow.iter().map(|&s| Fix::Allow(s)));
        out.extend(self.leave_out.iter().cloned().map(Fix::LeaveOut));
        if self.leave_keep_in {
            out.push(Fix::LeaveKeepIn);
        }
        if self.unknown_depths {
            out.push(Fix::UnknownDepths);
        }
        out
    }

    /// The same opening without the changes of `kind`'s kind.
    pub fn without(&self, kind: &Fix) -> Opening {
        let mut o = self.clone();
        match kind {
            Fix::Depth { .. } => (o.draft, o.least_depth) = (None, None),
            Fix::Clearance { .. } => o.clearance = None,
            Fix::AirDraft { .. } => o.air_draft = None,
            Fix::NoAirDraft => o.no_air_draft = false,
            Fix::Allow(s) => o.allow.retain(|a| a != s),
            Fix::LeaveOut(n) => o.leave_out.retain(|a| a != n),
            Fix::LeaveKeepIn => o.leave_keep_in = false,
            Fix::UnknownDepths => o.unknown_depths = false,
        }
        o
    }

    /// True when it changes nothing.
    pub fn is_empty(&self) -> bool {
        self == &Opening::default()
    }

    /// `vessel` with these changes: the smaller draft, clearance and air draft, the areas
    /// allowed, the zones left out.
    pub fn apply(&self, vessel: &VesselProfile) -> VesselProfile {
        let mut v = vessel.clone();
        if let Some(d) = self.draft {
            v.draft = v.draft.min(d);
        }
        if let Some(c) = self.clearance {
            v.clearance = v.clearance.min(c);
        }
        if let (Some(a), Some(old)) = (self.air_draft, v.air_draft) {
            v.air_draft = Some(old.min(a));
        }
        if self.no_air_draft {
            v.air_draft = None;
        }
        for &s in &self.allow {
            v.areas = v.areas.allow(s);
        }
        v.zones.avoid.retain(|z| !self.leave_out.contains(&z.name));
        if self.leave_keep_in {
            v.zones.within.clear();
        }
        if self.unknown_depths {
            v.unknown_depth_dangerous = false;
        }
        v
    }

    /// Each change in words: `"a draft of at most 1.3 m"`, `"allowing CBLARE"`, …
    pub fn phrases(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(d) = self.draft {
            out.push(format!("a draft of at most {d} m"));
        }
        if let Some(c) = self.clearance {
            out.push(format!("a hazard clearance of at most {c} m"));
        }
        if let Some(a) = self.air_draft {
            out.push(format!("an air draft of at most {a} m"));
        }
        if self.no_air_draft {
            out.push("no air draft".to_string());
        }
        for s in &self.allow {
            out.push(format!("allowing {s}"));
        }
        for n in &self.leave_out {
            out.push(format!("leaving out the keep-out zone '{n}'"));
        }
        if self.leave_keep_in {
            out.push("leaving out the keep-in zones".to_string());
        }
        if self.unknown_depths {
            out.push("taking unknown depths as navigable".to_string());
        }
        out
    }
}

/// Whether the opening was given back to the planner on a grid built for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Checked {
    /// A route was planned with it, of this length (nautical miles).
    Planned {
        /// The route's length, nautical miles.
        distance_nm: f64,
    },
    /// A grid built for it still had no route (and explaining again found nothing more to
    /// open).
    NotPlanned,
}

/// Why no route joins two positions: the way nearest to open, where and by what it is
/// blocked, and what would open it. Its `Display` is the sentence every front end prints.
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// The start (the centre of its cell).
    pub start: LonLat,
    /// The goal (the centre of its cell).
    pub goal: LonLat,
    /// The way nearest to open, from start to goal: the centres of its cells where it turns.
    /// Empty when no change of the vessel opens any way.
    pub way: Vec<LonLat>,
    /// Its blocked stretches, from the start.
    pub stretches: Vec<Stretch>,
    /// Every change that opens it, as vessel values.
    pub opening: Opening,
    /// The vessel's under-keel clearance, metres (the draft is the depth less it).
    pub ukc: f64,
    /// Whether the opening was given back to the planner, and what came of it.
    pub checked: Option<Checked>,
}

/// The most places the sentence names (the first ones along the way, then how many more).
const MAX_PLACES: usize = 4;

/// `a`, `a and b`, `a, b and c`.
fn listed(items: &[String]) -> String {
    listed_with(items, " and ")
}

/// The items joined by `", "`, the last by `and` (`" and "`, or `"; and "` with `"; "` before
/// the others).
fn listed_with(items: &[String], and: &str) -> String {
    let sep = if and.starts_with(';') { "; " } else { ", " };
    match items.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{}{and}{last}", rest.join(sep)),
    }
}

impl fmt::Display for Explanation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "no route from {} to {}: the endpoints are in separate waters",
            Position(self.start),
            Position(self.goal)
        )?;
        if self.way.is_empty() {
            return f.write_str(
                ". No draft, clearance or rule opens a way between them: every way crosses land, \
                 ground that dries, the charts' edge or another danger that no vessel value opens",
            );
        }
        if self.stretches.is_empty() {
            return f.write_str(
                ". The way nearest to open crosses no blocked cell: the traffic lanes' direction \
                 of flow (COLREG Rule 10) closes it",
            );
        }
        let places: Vec<String> = self
            .stretches
            .iter()
            .map(|s| {
                // "at P (4 cells, from A to B), which lies on depth area …", as an endpoint
                // "lies on land" or "lies within 50 m of …".
                let span = if s.cells > 1 {
                    format!(
                        " ({} cells, from {} to {})",
                        s.cells,
                        Position(s.from),
                        Position(s.to)
                    )
                } else {
                    String::new()
                };
                format!(
                    "at {}{span}, which lies {}{}",
                    Position(s.at),
                    s.cause.preposition(),
                    s.cause
                )
            })
            .collect();
        match places.as_slice() {
            [one] => write!(f, ". The way nearest to open is blocked {one}")?,
            many if many.len() > MAX_PLACES => write!(
                f,
                ". The way nearest to open is blocked in {} places: {}; and {} more",
                many.len(),
                many[..MAX_PLACES - 1].join("; "),
                many.len() + 1 - MAX_PLACES
            )?,
            many => write!(
                f,
                ". The way nearest to open is blocked in {} places: {}",
                many.len(),
                listed_with(many, "; and ")
            )?,
        }
        let mut phrases = self.opening.phrases();
        if let (Some(d), Some(first)) = (self.opening.least_depth, phrases.first_mut()) {
            if self.opening.draft.is_some() {
                let ukc = if self.ukc > 0.0 {
                    format!(", less the under-keel clearance of {} m", self.ukc)
                } else {
                    String::new()
                };
                let from_zoc = self.stretches.iter().any(|s| {
                    matches!(s.cause.origin(), BlockCause::Danger {
                        why: DangerCause::Uncertain { depth, uncertainty, .. }, ..
                    } if (depth - uncertainty - d).abs() < 1e-9)
                });
                let zoc = if from_zoc {
                    " once its ZOC uncertainty is taken off"
                } else {
                    ""
                };
                first.push_str(&format!(
                    " (the least depth on that way, {} m{zoc}{ukc})",
                    floor_to(d, 100.0)
                ));
            }
        }
        let (verb, them) = if phrases.len() == 1 {
            ("opens", "it")
        } else {
            ("open", "them")
        };
        let what = listed(&phrases);
        let mut chars = what.chars();
        let what: String = chars
            .next()
            .map(|c| c.to_uppercase().chain(chars).collect())
            .unwrap_or_default();
        write!(f, ". {what} {verb} it")?;
        match self.checked {
            Some(Checked::Planned { distance_nm }) => {
                write!(f, ": with {them}, a route of {distance_nm:.2} NM plans")
            }
            Some(Checked::NotPlanned) => write!(
                f,
                ", as far as the grid's causes tell, but a grid built with {them} still has no route"
            ),
            None => Ok(()),
        }
    }
}

/// Explains why no route joins `start` and `goal` on `grid` (built for `vessel`): the way
/// nearest to open and what opens it (see the [module](self)). Endpoints in blocked cells are
/// taken as they are (give the cells the planner resolved, e.g. [`PlanError::NoPath`]'s
/// positions).
///
/// When the way needs changes of two or more kinds (a smaller draft and an area allowed), a
/// way that needs only some of them is looked for, each kind left out in turn; the first whose
/// opening [asks no more](Opening::asks_no_more_than) replaces it (fewer changes, none
/// larger), until none does.
///
/// Costs two searches over the water and the blocked cells some change opens (two Dijkstra
/// sweeps at most) per way looked for, 21 bytes per cell.
///
/// Returns `None` when an endpoint lies outside the grid, or the grid records no cause for
/// any cell (a grid made from a mask: nothing says what would open a cell).
///
/// [`PlanError::NoPath`]: crate::PlanError::NoPath
pub fn explain(
    grid: &NavGrid,
    vessel: &VesselProfile,
    start: LonLat,
    goal: LonLat,
) -> Option<Explanation> {
    explain_without(grid, vessel, (start, goal), &[])
}

/// As [`explain`], with the kinds of change of `without` (one [`Fix`] of each kind, as
/// [`Stretch::fix`] gives them) left out: the way nearest to open by the other changes alone.
/// An explanation with no way says that none opens one.
pub fn explain_without(
    grid: &NavGrid,
    vessel: &VesselProfile,
    (start, goal): (LonLat, LonLat),
    without: &[Fix],
) -> Option<Explanation> {
    if grid.reasons().is_empty() {
        return None;
    }
    let index = |p: LonLat| grid.cell_of(p).and_then(|c| grid.index(c));
    let (s, g) = (index(start)?, index(goal)?);
    let mut prices = Prices::new(grid, vessel);
    for k in without {
        prices.forbid(Some(k.clone()));
    }
    let mut out = Explanation {
        start: grid.center_of(grid.cell(s)),
        goal: grid.center_of(grid.cell(g)),
        way: Vec::new(),
        stretches: Vec::new(),
        opening: Opening::default(),
        ukc: vessel.ukc,
        checked: None,
    };
    let Some(mut found) = way(&mut prices, s, g) else {
        return Some(out);
    };
    let opening = |st: &[Stretch]| {
        let mut o = Opening::default();
        for s in st {
            o.add(&s.fix, vessel.ukc);
        }
        o
    };
    'fewer: loop {
        let kinds = kinds(&found.1);
        if kinds.len() < 2 {
            break;
        }
        let before = opening(&found.1);
        for k in &kinds {
            prices.forbid(Some(k.clone()));
            if let Some(other) = way(&mut prices, s, g) {
                if opening(&other.1).asks_no_more_than(&before) {
                    found = other;
                    continue 'fewer;
                }
            }
            prices.forbid(None);
        }
        break;
    }
    let (path, stretches) = found;
    out.way = turning_points(grid, &path);
    out.opening = opening(&stretches);
    out.stretches = stretches;
    Some(out)
}

/// The way nearest to open under `prices` (pass 1, then pass 2) and its stretches; `None` when
/// every way crosses a cell nothing opens.
fn way(prices: &mut Prices<'_>, s: usize, g: usize) -> Option<(Vec<u32>, Vec<Stretch>)> {
    let limit = bottleneck(prices, s, g)?;
    let path = cheapest(prices, s, g, limit)?;
    let st = stretches(prices, &path);
    Some((path, st))
}

/// The kinds of change the stretches need, one fix of each.
fn kinds(stretches: &[Stretch]) -> Vec<Fix> {
    let mut out: Vec<Fix> = Vec::new();
    for s in stretches {
        if !out.iter().any(|k| k.same_kind(&s.fix)) {
            out.push(s.fix.clone());
        }
    }
    out
}

/// The moves of cell `i`: neighbour, length in metres, and for a diagonal its two corner
/// cells.
fn moves(grid: &NavGrid, (dx, dy): (f64, f64), i: usize) -> impl Iterator<Item = Move> + '_ {
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let (r, c) = ((i as i64) / w, (i as i64) % w);
    STEPS.iter().filter_map(move |&(dr, dc)| {
        let (nr, nc) = (r + dr, c + dc);
        if nr < 0 || nc < 0 || nr >= h || nc >= w {
            return None;
        }
        let j = (nr * w + nc) as usize;
        let corners =
            (dr != 0 && dc != 0).then(|| [((r + dr) * w + c) as usize, (r * w + c + dc) as usize]);
        let len = match (dr, dc) {
            (0, _) => dx,
            (_, 0) => dy,
            _ => dx.hypot(dy),
        };
        Some(Move { j, len, corners })
    })
}

/// One move of [`moves`].
struct Move {
    j: usize,
    len: f64,
    corners: Option<[usize; 2]>,
}

/// The penalty of each cell, computed once per reason and, for the cells of a clearance band,
/// once per cell on first use; kinds of change can be left out ([`forbid`](Self::forbid)).
struct Prices<'g> {
    grid: &'g NavGrid,
    vessel: &'g VesselProfile,
    /// Each cell's reason index plus one ([`NavGrid::reason_indices`]).
    reason_of: Vec<u32>,
    /// Per reason: what opens it; for a clearance band, what opens the danger it keeps clear
    /// of.
    fixes: Vec<Option<Fix>>,
    /// Per reason: the penalty of its fix, infinite when there is none or its kind is left
    /// out.
    penalty: Vec<f64>,
    /// Per reason: the clearance of a band (its cells are priced with their distance), 0 for
    /// any other.
    band: Vec<f64>,
    /// The kinds of change left out (one fix of each).
    forbidden: Vec<Fix>,
    /// Penalty of each band cell, NaN until asked.
    memo: Vec<f32>,
    cell_m: (f64, f64),
}

impl<'g> Prices<'g> {
    fn new(grid: &'g NavGrid, vessel: &'g VesselProfile) -> Self {
        let mut fixes = Vec::with_capacity(grid.reasons().len());
        let mut band = Vec::with_capacity(grid.reasons().len());
        for r in grid.reasons() {
            let (metres, own) = match r {
                BlockCause::Clearance { metres, .. } => (*metres, r.origin()),
                _ => (0.0, r),
            };
            fixes.push(Fix::of(own));
            band.push(metres);
        }
        let any_band = band.iter().any(|&m| m > 0.0);
        let mut p = Self {
            grid,
            vessel,
            reason_of: grid.reason_indices(),
            fixes,
            penalty: Vec::new(),
            band,
            forbidden: Vec::new(),
            memo: if any_band {
                vec![f32::NAN; grid.len()]
            } else {
                Vec::new()
            },
            cell_m: grid.cell_size_m(),
        };
        p.forbid(None);
        p
    }

    /// Leaves out one more kind of change (`Some`), or takes back the last one left out
    /// (`None`), and prices again.
    fn forbid(&mut self, kind: Option<Fix>) {
        match kind {
            Some(k) => self.forbidden.push(k),
            None => {
                self.forbidden.pop();
            }
        }
        let (vessel, forbidden) = (self.vessel, &self.forbidden);
        self.penalty = self
            .fixes
            .iter()
            .map(|f| match f {
                Some(f) if !forbidden.iter().any(|k| k.same_kind(f)) => f.penalty(vessel),
                _ => f64::INFINITY,
            })
            .collect();
        self.memo.fill(f32::NAN);
    }

    /// The reason of cell `i` (index into the grid's reasons), `None` for a free cell or one
    /// of unknown cause.
    fn reason(&self, i: usize) -> Option<usize> {
        (self.reason_of[i] as usize).checked_sub(1)
    }

    /// Whether cell `i` is blocked by something other than a clearance band (a cell the band
    /// keeps clear of).
    fn is_core(&self, i: usize) -> bool {
        self.grid.is_blocked(i) && self.reason(i).is_none_or(|r| self.band[r] == 0.0)
    }

    /// The penalty of cell `i`: 0 when free, infinite when nothing opens it.
    fn price(&mut self, i: usize) -> f64 {
        if !self.grid.is_blocked(i) {
            return 0.0;
        }
        let Some(r) = self.reason(i) else {
            return f64::INFINITY;
        };
        if self.band[r] == 0.0 {
            return self.penalty[r];
        }
        let m = self.memo[i];
        if !m.is_nan() {
            return f64::from(m);
        }
        let p = self.band_fix(i, r).map_or(f64::INFINITY, |(_, p)| p);
        // The memo keeps f32: both passes see the value it keeps.
        self.memo[i] = p as f32;
        f64::from(self.memo[i])
    }

    /// What opens cell `i`; `None` when nothing does.
    fn fix(&mut self, i: usize) -> Option<Fix> {
        let r = self.reason(i)?;
        if self.band[r] == 0.0 {
            return self.fixes[r]
                .clone()
                .filter(|_| self.penalty[r].is_finite());
        }
        self.band_fix(i, r).map(|(f, _)| f)
    }

    /// A band cell's fix and penalty: a clearance below its distance to the nearest cell it
    /// keeps clear of, or what opens that danger, whichever costs less (of those not left
    /// out).
    fn band_fix(&self, i: usize, r: usize) -> Option<(Fix, f64)> {
        let clear = Fix::Clearance {
            distance: self.distance_to_core(i, self.band[r]),
        };
        let pc = if self.forbidden.iter().any(|k| k.same_kind(&clear)) {
            f64::INFINITY
        } else {
            clear.penalty(self.vessel)
        };
        let po = self.penalty[r];
        match &self.fixes[r] {
            Some(of) if po < pc => Some((of.clone(), po)),
            _ if pc.is_finite() => Some((clear, pc)),
            _ => None,
        }
    }

    /// The distance in metres between the square of cell `i` and the nearest square blocked
    /// by something other than a band, searched within `radius` metres and a cell (the
    /// band's width); beyond it, that bound.
    fn distance_to_core(&self, i: usize, radius: f64) -> f64 {
        let (dx, dy) = self.cell_m;
        let (w, h) = (self.grid.width() as i64, self.grid.height() as i64);
        let (r0, c0) = ((i as i64) / w, (i as i64) % w);
        let kc = (radius / dx).ceil() as i64 + 1;
        let kr = (radius / dy).ceil() as i64 + 1;
        let gap = |d: i64| (d.abs() - 1).max(0) as f64;
        let mut best = radius + dx.min(dy);
        for r in (r0 - kr).max(0)..=(r0 + kr).min(h - 1) {
            let ey = gap(r - r0) * dy;
            if ey >= best {
                continue;
            }
            for c in (c0 - kc).max(0)..=(c0 + kc).min(w - 1) {
                let d = ey.hypot(gap(c - c0) * dx);
                if d < best && self.is_core((r * w + c) as usize) {
                    best = d;
                }
            }
        }
        best
    }

    /// The penalty of a move: the cell entered and, for a diagonal, its corners (infinite
    /// when one of them cannot be opened).
    fn move_price(&mut self, m: &Move) -> f64 {
        let mut p = self.price(m.j);
        if let Some(cs) = m.corners {
            for c in cs {
                p = p.max(self.price(c));
            }
        }
        p
    }
}

/// Pass 1: the least, over every way from `s` to `g`, of the largest penalty a cell of it
/// needs; `None` when every way crosses a cell nothing opens.
fn bottleneck(prices: &mut Prices<'_>, s: usize, g: usize) -> Option<f64> {
    let grid = prices.grid;
    let cell_m = prices.cell_m;
    let mut key = vec![f64::INFINITY; grid.len()];
    let mut done = vec![false; grid.len()];
    let mut open = BinaryHeap::new();
    key[s] = 0.0;
    open.push(Reverse(Entry::new(0.0, 0.0, s)));
    while let Some(Reverse(e)) = open.pop() {
        let i = e.index();
        if done[i] {
            continue;
        }
        done[i] = true;
        if i == g {
            return Some(key[i]);
        }
        for m in moves(grid, cell_m, i) {
            if done[m.j] {
                continue;
            }
            let p = prices.move_price(&m);
            let k = key[i].max(p);
            if k < key[m.j] {
                key[m.j] = k;
                open.push(Reverse(Entry::new(k, 0.0, m.j)));
            }
        }
    }
    None
}

/// Pass 2: the way of least cost (`length × (1 + penalty)` per move, plus half a cell's side
/// times the penalty of each blocked corner a diagonal passes) through cells of penalty at
/// most `limit`, as flat indices from `s` to `g`.
fn cheapest(prices: &mut Prices<'_>, s: usize, g: usize, limit: f64) -> Option<Vec<u32>> {
    let grid = prices.grid;
    let cell_m = prices.cell_m;
    let (dx, dy) = cell_m;
    let w = grid.width() as usize;
    let pos = |i: usize| (((i % w) as f64 + 0.5) * dx, ((i / w) as f64 + 0.5) * dy);
    let (gx, gy) = pos(g);
    let h = |i: usize| {
        let (x, y) = pos(i);
        (x - gx).hypot(y - gy)
    };
    let limit = limit + 1e-9 * limit.max(1.0);
    let half = 0.5 * dx.min(dy);
    let mut cost = vec![f64::INFINITY; grid.len()];
    let mut parent = vec![u32::MAX; grid.len()];
    let mut done = vec![false; grid.len()];
    let mut open = BinaryHeap::new();
    cost[s] = 0.0;
    open.push(Reverse(Entry::new(h(s), h(s), s)));
    while let Some(Reverse(e)) = open.pop() {
        let i = e.index();
        if done[i] {
            continue;
        }
        done[i] = true;
        if i == g {
            let mut path = vec![g as u32];
            let mut k = g;
            while k != s {
                k = parent[k] as usize;
                path.push(k as u32);
            }
            path.reverse();
            return Some(path);
        }
        for m in moves(grid, cell_m, i) {
            if done[m.j] || prices.move_price(&m) > limit {
                continue;
            }
            let mut c = m.len * (1.0 + prices.price(m.j));
            if let Some(cs) = m.corners {
                for k in cs {
                    c += half * prices.price(k);
                }
            }
            let next = cost[i] + c;
            if next < cost[m.j] {
                cost[m.j] = next;
                parent[m.j] = i as u32;
                let hj = h(m.j);
                open.push(Reverse(Entry::new(next + hj, hj, m.j)));
            }
        }
    }
    None
}

/// The centres of the path's cells where it changes direction (and its ends).
fn turning_points(grid: &NavGrid, path: &[u32]) -> Vec<LonLat> {
    let w = grid.width() as i64;
    let step = |a: u32, b: u32| {
        let (a, b) = (i64::from(a), i64::from(b));
        (b / w - a / w, b % w - a % w)
    };
    let centre = |i: u32| grid.center_of(grid.cell(i as usize));
    let mut out = Vec::new();
    for (k, &i) in path.iter().enumerate() {
        let turns = k == 0 || k + 1 == path.len() || step(path[k - 1], i) != step(i, path[k + 1]);
        if turns {
            out.push(centre(i));
        }
    }
    out
}

/// Stretches of one kind of change at most this many moves apart along the way are one.
const JOIN_MOVES: usize = 10;

/// The blocked cells of the way in order (for a diagonal move, its blocked corners before
/// the cell it enters), cut into stretches: a cell joins the stretch before it when the same
/// kind of change opens both and they lie at most [`JOIN_MOVES`] moves apart.
fn stretches(prices: &mut Prices<'_>, path: &[u32]) -> Vec<Stretch> {
    let grid = prices.grid;
    let w = grid.width() as usize;
    let centre = |i: usize| grid.center_of(grid.cell(i));
    // Each blocked cell once, with the move of the way that needs it opened.
    let mut cells: Vec<(usize, usize)> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for (m, pair) in path.windows(2).enumerate() {
        let (a, b) = (pair[0] as usize, pair[1] as usize);
        let (ra, ca, rb, cb) = (a / w, a % w, b / w, b % w);
        let mut need = Vec::with_capacity(3);
        if ra != rb && ca != cb {
            need.extend([rb * w + ca, ra * w + cb]);
        }
        need.push(b);
        for k in need {
            if grid.is_blocked(k) && seen.insert(k) {
                cells.push((k, m));
            }
        }
    }
    // Each stretch with the move of its last cell.
    let mut out: Vec<(Stretch, usize)> = Vec::new();
    for (k, m) in cells {
        let (Some(fix), Some(cause)) = (prices.fix(k), grid.reason(k)) else {
            continue;
        };
        match out.last_mut() {
            Some((s, last)) if m <= *last + JOIN_MOVES && s.fix.same_kind(&fix) => {
                s.cells += 1;
                s.to = centre(k);
                *last = m;
                if fix.stricter(&s.fix) {
                    s.cause = cause.clone();
                    s.at = centre(k);
                    s.fix = fix;
                }
            }
            _ => out.push((
                Stretch {
                    at: centre(k),
                    from: centre(k),
                    to: centre(k),
                    cells: 1,
                    cause: cause.clone(),
                    fix,
                },
                m,
            )),
        }
    }
    out.into_iter().map(|(s, _)| s).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_grid::{Cell, Frame, LocalProjection, Zone};
    use encroute_s57::{AttributeCode, ObjectClass};

    fn shallow(rcid: u32, depth: f64) -> BlockCause {
        BlockCause::Danger {
            class: ObjectClass::DEPARE,
            rcid,
            cell_name: "XX5TEST".into(),
            why: DangerCause::Shallow {
                what: "depth area",
                attribute: AttributeCode::DRVAL1,
                depth,
                safety_depth: 3.0,
            },
        }
    }

    fn land() -> BlockCause {
        BlockCause::Danger {
            class: ObjectClass::LNDARE,
            rcid: 1,
            cell_name: "XX5TEST".into(),
            why: DangerCause::Always { what: "land" },
        }
    }

    /// A grid of 10 m cells from rows of characters: `.` free, `#` land, a digit the reason
    /// of that number (1-based) in `reasons`.
    fn grid(rows: &[&str], mut reasons: Vec<BlockCause>) -> NavGrid {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        reasons.push(land());
        let land_k = reasons.len() as u32;
        let mut blocked = Vec::new();
        let mut reason = Vec::new();
        for row in rows {
            for ch in row.chars() {
                let k = match ch {
                    '.' => 0,
                    '#' => land_k,
                    d => d.to_digit(10).unwrap(),
                };
                blocked.push(k != 0);
                reason.push(k);
            }
        }
        let frame = Frame::Metric {
            projection: LocalProjection::new(-76.4, 38.8),
            x0: 0.0,
            y0: 10.0 * h as f64,
            size: 10.0,
        };
        NavGrid::from_parts(frame, w, h, &blocked, Some(&reason), reasons).unwrap()
    }

    fn at(g: &NavGrid, r: u32, c: u32) -> LonLat {
        g.center_of(Cell::new(r, c))
    }

    #[test]
    fn the_way_takes_the_deepest_bar_and_its_draft_plans() {
        // Two bars across the water, 13 cells apart: 1.8 m (two cells wide) and 2.6 m (one);
        // both must be crossed, one after the other.
        let g = grid(
            &[
                "######################",
                "...11............2....",
                "...11............2....",
                "...11............2....",
                "######################",
            ],
            vec![shallow(41, 1.8), shallow(42, 2.6)],
        );
        let v = VesselProfile::new(2.5).with_ukc(0.5);
        let e = explain(&g, &v, at(&g, 2, 0), at(&g, 2, 21)).unwrap();
        assert_eq!(e.stretches.len(), 2, "{e}");
        assert_eq!(e.stretches[0].fix, Fix::Depth { depth: 1.8 });
        assert_eq!(e.stretches[0].cells, 2);
        assert_eq!(e.stretches[1].fix, Fix::Depth { depth: 2.6 });
        assert_eq!(e.opening.draft, Some(1.3));
        assert_eq!(e.opening.least_depth, Some(1.8));
        let text = e.to_string();
        assert!(text.contains("blocked in 2 places: at "), "{text}");
        assert!(
            text.contains(
                "A draft of at most 1.3 m (the least depth on that way, 1.8 m, less the \
                 under-keel clearance of 0.5 m) opens it"
            ),
            "{text}"
        );
        let opened = e.opening.apply(&v);
        assert_eq!(opened.draft, 1.3);
        assert!(opened.safety_depth() <= 1.8);
    }

    #[test]
    fn the_bottleneck_prefers_a_long_mild_channel_to_a_short_deep_bar() {
        // Upper way: a channel 2.9 m deep and 40 cells long; lower way: a bar of 1.0 m, one
        // cell wide. By the sum of penalties the bar is cheaper (one cell 2 m short against
        // forty 0.1 m short); the least the vessel must give up is the channel's 0.1 m.
        let wide = |row: String| row;
        let rows = [
            wide(format!("#{}#", "#".repeat(44))),
            wide(format!("..{}..", "1".repeat(42))),
            wide(format!("..{}..", "#".repeat(42))),
            wide(format!("{}2{}", ".".repeat(22), ".".repeat(23))),
            wide("#".repeat(46)),
        ];
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let g = grid(&refs, vec![shallow(1, 2.9), shallow(2, 1.0)]);
        let v = VesselProfile::new(2.5).with_ukc(0.5);
        let e = explain(&g, &v, at(&g, 1, 0), at(&g, 1, 45)).unwrap();
        assert_eq!(e.opening.draft, Some(2.4), "{e}");
        assert_eq!(e.stretches.len(), 1);
        assert_eq!(e.stretches[0].cells, 42);
        assert_eq!(e.stretches[0].fix, Fix::Depth { depth: 2.9 });
    }

    #[test]
    fn a_way_of_fewer_changes_replaces_one_of_more() {
        // Lower way: 6 cells of an avoided area, then 4 of a channel 0.1 m short: cheaper by
        // the sum of penalties, but it needs the draft changed too. Upper way: 10 cells of the
        // area alone.
        let area = BlockCause::Danger {
            class: ObjectClass::CTNARE,
            rcid: 9,
            cell_name: "XX5TEST".into(),
            why: DangerCause::Area {
                what: "caution area",
                why: "avoided on request",
            },
        };
        let g = grid(
            &[
                "##############",
                "..1111111111..",
                "..##########..",
                "..1111112222..",
                "##############",
            ],
            vec![area, shallow(5, 2.9)],
        );
        let v = VesselProfile::new(2.5).with_ukc(0.5);
        let e = explain(&g, &v, at(&g, 1, 0), at(&g, 1, 13)).unwrap();
        assert_eq!(
            e.opening.allow,
            vec![AreaSelector::Class(ObjectClass::CTNARE)],
            "{e}"
        );
        assert_eq!(e.opening.draft, None, "{e}");
        assert_eq!(e.stretches.len(), 1);
        assert_eq!(e.stretches[0].cells, 10);
        // Left to itself (the area's kind left out), no way opens.
        let no = explain_without(&g, &v, (e.start, e.goal), &e.opening.kinds()).unwrap();
        assert!(no.way.is_empty(), "{no}");
    }

    #[test]
    fn land_never_opens_and_the_sentence_says_so() {
        let g = grid(&["..#..", "..#..", "..#.."], vec![]);
        let v = VesselProfile::new(1.0);
        let e = explain(&g, &v, at(&g, 1, 0), at(&g, 1, 4)).unwrap();
        assert!(e.way.is_empty() && e.stretches.is_empty() && e.opening.is_empty());
        assert!(
            e.to_string()
                .contains("No draft, clearance or rule opens a way between them"),
            "{e}"
        );
        assert!(explain(&g, &v, LonLat::new(10.0, 10.0), at(&g, 0, 0)).is_none());
    }

    #[test]
    fn a_clearance_band_opens_below_its_distance() {
        // A passage of 3 cells between two coasts, closed by a 20 m clearance band: the
        // middle cell's square lies 10 m from either coast's.
        let band = BlockCause::Clearance {
            metres: 20.0,
            of: Box::new(land()),
        };
        let g = grid(
            &[
                "....#####....",
                "....#####....",
                "....11111....",
                "....11111....",
                "....11111....",
                "....#####....",
                "#############",
            ],
            vec![band],
        );
        let v = VesselProfile::new(1.0).with_clearance(20.0);
        let e = explain(&g, &v, at(&g, 3, 0), at(&g, 3, 12));
        // Not separate: the passage rows 2-4 are band, but rows 0-1 west and east join only
        // through it.
        let e = e.unwrap();
        assert_eq!(e.stretches.len(), 1, "{e}");
        assert_eq!(e.stretches[0].fix, Fix::Clearance { distance: 10.0 });
        assert_eq!(e.opening.clearance, Some(9.0));
        let text = e.to_string();
        assert!(
            text.contains(
                " cells, from 38.8003 N 76.3995 W to 38.8003 N 76.3990 W), which lies within 20 m \
                 of land (LNDARE, RCID 1 in XX5TEST). A hazard clearance of at most 9 m opens it"
            ),
            "{text}"
        );
        // The way goes through the middle row, farthest from both coasts.
        assert_eq!(g.cell_of(e.stretches[0].at).map(|c| c.row), Some(3));
    }

    #[test]
    fn areas_and_zones_open_by_allowing_and_leaving_out() {
        let farm = BlockCause::Danger {
            class: ObjectClass(86),
            rcid: 7,
            cell_name: "XX5TEST".into(),
            why: DangerCause::Restricted {
                what: "restricted area",
                restrn: 7,
            },
        };
        let zone = BlockCause::KeepOut {
            name: "closure".into(),
            clearance: 0.0,
        };
        let g = grid(&["..1..2..", "..1..2..", "..1..2.."], vec![farm, zone]);
        let v = VesselProfile::new(1.0).with_keep_out(Zone::new("closure", vec![]));
        let e = explain(&g, &v, at(&g, 1, 0), at(&g, 1, 7)).unwrap();
        assert_eq!(e.opening.allow, vec![AreaSelector::Restrn(7)]);
        assert_eq!(e.opening.leave_out, vec!["closure".to_string()]);
        let text = e.to_string();
        assert!(
            text.contains("Allowing RESTRN=7 and leaving out the keep-out zone 'closure' open it"),
            "{text}"
        );
        let opened = e.opening.apply(&v);
        assert!(opened.zones.avoid.is_empty());
    }

    #[test]
    fn a_draft_is_rounded_so_that_it_passes() {
        for (depth, ukc) in [(1.8, 0.5), (2.3, 0.7), (4.1, 0.3), (0.6, 0.5)] {
            let o = Opening::of(&Fix::Depth { depth }, ukc);
            let d = o.draft.unwrap();
            assert!(d + ukc <= depth, "{d} + {ukc} > {depth}");
            assert!(d + ukc > depth - 0.011, "{d} + {ukc} far below {depth}");
        }
        assert_eq!(
            Fix::Depth { depth: 0.55 }.penalty(&VesselProfile::new(1.0).with_ukc(0.5)),
            f64::INFINITY
        );
    }
}
