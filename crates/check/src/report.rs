//! What a check finds: per leg its dangers, its areas with special conditions and the cells
//! governing it, and the route's true clearance, each finding with its severity.

use encroute_s57::{LonLat, ObjectClass};

use crate::areas::AreaFinding;
use crate::near::Side;
use crate::overhead::OverheadFinding;
use crate::turns::TurnFinding;
use crate::zones::ZoneFinding;
use crate::Overlap;

/// How serious a finding is (IEC 61174 speaks of alarms, warnings and indications).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// Worth knowing (the governing chart of a part of the route).
    Information,
    /// To be looked at before sailing (areas with special conditions).
    Warning,
    /// Not to be sailed as it is: a danger in a leg's corridor or a leg outside every chart's
    /// coverage.
    Danger,
}

/// A danger of the danger table within a leg's corridor (or, for [`Clearance`], the nearest).
#[derive(Debug, Clone, PartialEq)]
pub struct DangerFinding {
    /// Index of the chart in the slice given to [`check`](crate::check).
    pub chart: usize,
    /// Index of the feature in that chart's [`features`](encroute_s57::Chart::features).
    pub feature: usize,
    /// Its object class.
    pub class: ObjectClass,
    /// Its record identification number (FRID RCID).
    pub rcid: u32,
    /// The name of its chart cell.
    pub cell: String,
    /// Why it is dangerous for the vessel (the danger table's words, e.g. `"depth area DRVAL1
    /// 0 m < safety depth 3 m"`).
    pub why: String,
    /// Geodesic distance from the leg, metres (0 when the leg crosses it).
    pub distance_m: f64,
    /// Whether the leg crosses it.
    pub crossed: bool,
    /// Which side of the leg it lies on.
    pub side: Side,
    /// The point of the danger closest to the leg (where the leg first meets it, if crossed).
    pub on_danger: LonLat,
    /// The point of the leg closest to the danger.
    pub on_leg: LonLat,
    /// Distance along the leg from its start to `on_leg`, metres.
    pub along_m: f64,
}

impl DangerFinding {
    /// Always [`Severity::Danger`].
    pub fn severity(&self) -> Severity {
        Severity::Danger
    }
}

/// A danger of a smaller-scale cell within a leg's corridor, under a larger-scale cell's
/// coverage that charts no danger of its class near it: the best-scale check leaves it out,
/// the mariner should look at it ([`unmatched_dangers`](crate::unmatched_dangers) for the rule).
#[derive(Debug, Clone, PartialEq)]
pub struct ReviewFinding {
    /// The danger as the smaller-scale cell charts it, measured against the leg.
    pub danger: DangerFinding,
    /// The larger-scale cell that governs there.
    pub under: String,
}

impl ReviewFinding {
    /// Always [`Severity::Warning`]: the governing chart does not chart it.
    pub fn severity(&self) -> Severity {
        Severity::Warning
    }
}

/// The cell that governs a part of a leg.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GoverningCell {
    /// Index of the chart in the slice given to [`check`](crate::check).
    pub chart: usize,
    /// Index of the cell in that chart's [`cells`](encroute_s57::Chart::cells).
    pub cell: usize,
    /// The cell name.
    pub name: String,
    /// Its intended usage (navigational purpose, band): 1 overview … 6 berthing.
    pub usage: u8,
    /// Its compilation scale denominator (0 unknown).
    pub scale: u32,
    /// Its edition.
    pub edition: u32,
    /// The last update applied.
    pub update: u32,
    /// CATZOC of its M_QUAL polygons the part crosses, ascending (1 A1 … 5 D, 6 unassessed;
    /// empty where the cell has no M_QUAL there or none with CATZOC).
    pub catzoc: Vec<u32>,
}

/// A part of a leg governed by one cell, or by none.
#[derive(Debug, Clone, PartialEq)]
pub struct CoveragePart {
    /// Where it starts.
    pub from: LonLat,
    /// Where it ends.
    pub to: LonLat,
    /// Distance along the leg to `from`, metres.
    pub from_m: f64,
    /// Distance along the leg to `to`, metres.
    pub to_m: f64,
    /// The governing cell; `None`: outside every chart's coverage.
    pub governing: Option<GoverningCell>,
}

impl CoveragePart {
    /// [`Severity::Danger`] outside every coverage, else [`Severity::Information`].
    pub fn severity(&self) -> Severity {
        if self.governing.is_some() {
            Severity::Information
        } else {
            Severity::Danger
        }
    }
}

/// The check of one leg.
#[derive(Debug, Clone, PartialEq)]
pub struct LegCheck {
    /// 0-based number of the leg.
    pub index: usize,
    /// Its start.
    pub from: LonLat,
    /// Its end.
    pub to: LonLat,
    /// Its geodesic length as it is sailed, metres: along its geometry between the tangent
    /// points of its turns, and half of each turn's arc ([`crate::turns`]).
    pub length_m: f64,
    /// How far the leg runs on the arc of the turn at its first waypoint and on the one at its
    /// last, metres (0 at a corner): a finding with [`DangerFinding::along_m`] below the first
    /// or above `length_m` less the second lies on a turn's arc. Distances along the leg
    /// are counted from the middle of the first turn's arc.
    pub turns_m: [f64; 2],
    /// The corridor to port, metres.
    pub port_m: f64,
    /// The corridor to starboard, metres.
    pub starboard_m: f64,
    /// Every danger within the corridor, nearest first.
    pub dangers: Vec<DangerFinding>,
    /// Every area with special conditions the leg crosses or passes within its corridor, in
    /// order along the leg (by [`AreaFinding::along_m`]).
    pub areas: Vec<AreaFinding>,
    /// Every bridge, overhead cable or pipeline and conveyor the leg passes under, with its
    /// vertical clearance against the air draft, in order along the leg.
    pub overhead: Vec<OverheadFinding>,
    /// Under the best-scale overlap policy, the dangers of smaller-scale cells within the
    /// corridor that the governing larger-scale cell does not chart near them, nearest first.
    pub review: Vec<ReviewFinding>,
    /// The leg in parts by governing cell, in order along it.
    pub coverage: Vec<CoveragePart>,
    /// The vessel's keep-out zones the leg enters or passes within their clearance, then the
    /// keep-in zones it leaves or comes within a clearance of leaving ([`crate::zones`]):
    /// dangers of the leg.
    pub zones: Vec<ZoneFinding>,
}

impl LegCheck {
    /// The parts of the leg outside every chart's coverage.
    pub fn uncovered(&self) -> impl Iterator<Item = &CoveragePart> + '_ {
        self.coverage.iter().filter(|p| p.governing.is_none())
    }

    /// Whether the leg has no danger in its corridor, no part outside the coverage and breaks
    /// no keep-out or keep-in zone (its areas with special conditions are warnings and do not
    /// count).
    pub fn is_clean(&self) -> bool {
        self.dangers.is_empty() && self.uncovered().next().is_none() && self.zones.is_empty()
    }
}

/// The true clearance of a route: its nearest danger, wherever it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// 0-based number of the leg nearest to it.
    pub leg: usize,
    /// The danger, with its distance and closest points.
    pub danger: DangerFinding,
}

impl Clearance {
    /// Geodesic distance from the route to the nearest danger, metres.
    pub fn distance_m(&self) -> f64 {
        self.danger.distance_m
    }
}

/// The check of a whole route.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteCheck {
    /// The overlap policy it was made under.
    pub overlap: Overlap,
    /// Each leg's check, in order.
    pub legs: Vec<LegCheck>,
    /// Every turn measured, in order: the waypoints with a turn radius where the course
    /// changes, with the radius checked.
    pub turns: Vec<TurnFinding>,
    /// The nearest danger to the route, `None` when there is none within
    /// [`CLEARANCE_SEARCH_M`](crate::CLEARANCE_SEARCH_M).
    pub clearance: Option<Clearance>,
}

impl RouteCheck {
    /// Whether no leg has a danger in its corridor, a part outside the coverage or a broken
    /// keep-out or keep-in zone (areas with special conditions are warnings and do not count).
    pub fn is_clean(&self) -> bool {
        self.legs.iter().all(LegCheck::is_clean)
    }

    /// Whether the route is clean and keeps the rules the grid plans by: no leg runs against
    /// a traffic lane ([`against_lanes`](Self::against_lanes)). Separation zones and lines,
    /// avoided areas and areas of RESTRN 7 or 14 are dangers of the vessel's area policy
    /// already (the grid blocks them); areas the policy only prices stay information. A route
    /// the planner made with the same vessel always obeys them.
    pub fn obeys_rules(&self) -> bool {
        self.is_clean() && self.against_lanes().next().is_none()
    }

    /// The most serious finding: [`Severity::Danger`] unless the route is clean, else
    /// [`Severity::Warning`] when a leg meets an area with special conditions or passes under
    /// an overhead structure with no air draft to compare or has a danger to review, or a
    /// turn's arc does not fit its legs ([`TurnFinding::is_reduced`]), else
    /// [`Severity::Information`].
    pub fn severity(&self) -> Severity {
        if !self.is_clean() {
            return Severity::Danger;
        }
        let overhead = self.overhead().map(|(_, o)| o.severity());
        let areas = self.areas().map(|(_, a)| a.severity());
        let review = self.review().map(|(_, r)| r.severity());
        let turns = self.turns.iter().map(TurnFinding::severity);
        overhead
            .chain(areas)
            .chain(review)
            .chain(turns)
            .max()
            .unwrap_or(Severity::Information)
    }

    /// Every part of a leg outside every chart's coverage, leg by leg.
    pub fn uncovered(&self) -> impl Iterator<Item = (usize, &CoveragePart)> + '_ {
        self.legs
            .iter()
            .flat_map(|l| l.uncovered().map(move |p| (l.index, p)))
    }

    /// Every danger to review (see [`LegCheck::review`]), leg by leg.
    pub fn review(&self) -> impl Iterator<Item = (usize, &ReviewFinding)> + '_ {
        self.legs
            .iter()
            .flat_map(|l| l.review.iter().map(move |r| (l.index, r)))
    }

    /// Every overhead structure a leg passes under, leg by leg.
    pub fn overhead(&self) -> impl Iterator<Item = (usize, &OverheadFinding)> + '_ {
        self.legs
            .iter()
            .flat_map(|l| l.overhead.iter().map(move |o| (l.index, o)))
    }

    /// Every keep-out zone entered (or passed within its clearance) and every departure from
    /// the keep-in zones, leg by leg.
    pub fn zones(&self) -> impl Iterator<Item = (usize, &ZoneFinding)> + '_ {
        self.legs
            .iter()
            .flat_map(|l| l.zones.iter().map(move |z| (l.index, z)))
    }

    /// Every danger in a corridor, leg by leg.
    pub fn dangers(&self) -> impl Iterator<Item = (usize, &DangerFinding)> + '_ {
        self.legs
            .iter()
            .flat_map(|l| l.dangers.iter().map(move |d| (l.index, d)))
    }

    /// Every area with special conditions a leg crosses or passes within its corridor, leg by
    /// leg, in order along each leg.
    pub fn areas(&self) -> impl Iterator<Item = (usize, &AreaFinding)> + '_ {
        self.legs
            .iter()
            .flat_map(|l| l.areas.iter().map(move |a| (l.index, a)))
    }

    /// The areas a leg enters and whose direction of traffic flow it runs against (a traffic
    /// lane sailed the wrong way), leg by leg: warnings like every area, listed apart because COLREG Rule 10
    /// forbids it.
    pub fn against_lanes(&self) -> impl Iterator<Item = (usize, &AreaFinding)> + '_ {
        self.areas().filter(|(_, a)| a.is_against())
    }
}
