//! The charts' areas with special conditions, as candidates of the near-features engine.
//!
//! The area table is the grid's ([`encroute_grid::areas`]): each chart's special areas are
//! listed once ([`special_areas`]) and measured against the legs like the dangers, under the
//! same overlap policy (under [`Overlap::BestScale`] an area counts only where no finer cell's
//! coverage holds it).

use encroute_grid::areas::{
    area_rule, attr, lane_heading, special_areas, AreaKind, LaneHeading, Orientation, SpecialArea,
};
use encroute_s57::{Chart, ObjectClass};
use rayon::prelude::*;

use crate::geometry::course_at_deg;
use crate::governing::Governing;
use crate::near::{Candidate, Hit, Shape, Side};
use crate::report::Severity;
use crate::route::Leg;
use crate::Overlap;

/// TRAFIC 3: one-way.
const TRAFIC_ONE_WAY: u32 = 3;

/// An area with special conditions that a leg crosses or passes within its corridor.
#[derive(Debug, Clone, PartialEq)]
pub struct AreaFinding {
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
    /// The kind of special condition.
    pub kind: AreaKind,
    /// What it means to a mariner (the area table's words, e.g. `"military practice area
    /// \"…\": entry restricted"`).
    pub meaning: String,
    /// Whether the leg crosses it (enters the area, crosses the line).
    pub crossed: bool,
    /// Geodesic distance from the leg, metres (0 when crossed).
    pub distance_m: f64,
    /// Which side of the leg it lies on.
    pub side: Side,
    /// Distance along the leg from its start to its point nearest the area (where it first
    /// enters it, if crossed), metres.
    pub along_m: f64,
    /// How the leg's course lies against the area's direction of traffic flow, for an area that
    /// has one ([`traffic_flow`]) and that the leg enters; `None` for any other area and for a
    /// lane the leg only passes within its corridor. The course is the leg's where it
    /// meets the area ([`along_m`](Self::along_m)): an orthodrome's turns along it.
    pub lane: Option<LaneHeading>,
}

impl AreaFinding {
    /// Always [`Severity::Warning`]: an area with special conditions is to be looked at
    /// before sailing, never a danger by itself (the danger table decides what is dangerous
    /// for the vessel, restricted areas included).
    pub fn severity(&self) -> Severity {
        Severity::Warning
    }

    /// Whether the leg runs against the area's direction of traffic flow.
    pub fn is_against(&self) -> bool {
        matches!(self.lane, Some(LaneHeading::Against { .. }))
    }
}

/// The direction of traffic flow of a special area, degrees true, where the chart gives one:
/// the ORIENT of a class whose ORIENT is the direction of flow ([`Orientation::Flow`]: TSSLPT,
/// RCTLPT), or of a route part whose ORIENT is its axis ([`Orientation::Axis`]) and whose
/// TRAFIC is one-way. An inbound or outbound route's ORIENT does not say which way along the
/// axis is in, so it has none.
pub fn traffic_flow(area: &SpecialArea) -> Option<f64> {
    let orient = area.orient?;
    match area_rule(area.class)?.orientation {
        Orientation::Flow => Some(orient),
        Orientation::Axis => area
            .traffic
            .filter(|t| t.attribute == attr::TRAFIC && t.value == TRAFIC_ONE_WAY)
            .map(|_| orient),
        Orientation::None => None,
    }
}

/// What an area candidate is: its chart, its cell's name and the area.
#[derive(Debug, Clone)]
pub(crate) struct AreaRef {
    pub chart: usize,
    pub cell: String,
    pub area: SpecialArea,
}

impl AreaRef {
    /// The finding for a hit on a leg whose course where it meets the area is `course`
    /// (degrees true).
    fn finding(&self, hit: &Hit, course: f64) -> AreaFinding {
        AreaFinding {
            chart: self.chart,
            feature: self.area.feature,
            class: self.area.class,
            rcid: self.area.rcid,
            cell: self.cell.clone(),
            kind: self.area.kind,
            meaning: self.area.meaning.clone(),
            crossed: hit.crossed,
            distance_m: hit.distance_m,
            side: hit.side,
            along_m: hit.along_m,
            // Only a lane the leg enters is sailed along, across or against; one it passes
            // beside is kept clear of (Rule 10 (j)), whatever the course.
            lane: traffic_flow(&self.area)
                .filter(|_| hit.crossed)
                .and_then(|o| lane_heading(o, course)),
        }
    }
}

/// The areas a leg crosses or passes within its corridor (`port_m`, `starboard_m`), in order
/// along it. A lane is judged by the leg's course where the leg meets it (an orthodrome turns).
pub(crate) fn along(
    leg: &Leg<'_>,
    hits: &[Hit],
    refs: &[AreaRef],
    (port_m, starboard_m): (f64, f64),
) -> Vec<AreaFinding> {
    let mut areas: Vec<_> = hits
        .iter()
        .filter(|h| h.within(port_m, starboard_m))
        .map(|h| refs[h.candidate].finding(h, course_at_deg(leg, h.along_m)))
        .collect();
    areas.sort_by(|a, b| {
        a.along_m
            .total_cmp(&b.along_m)
            .then(a.chart.cmp(&b.chart))
            .then(a.feature.cmp(&b.feature))
    });
    areas
}

/// Every special area of the charts, with the mask the overlap policy gives it.
pub(crate) fn candidates<'a>(
    charts: &'a [&'a Chart],
    governing: &Governing<'a>,
    overlap: Overlap,
) -> (Vec<Candidate<'a>>, Vec<AreaRef>) {
    let per_chart: Vec<Vec<(Candidate<'a>, AreaRef)>> = charts
        .par_iter()
        .enumerate()
        .map(|(k, &chart)| {
            special_areas(chart)
                .into_iter()
                .filter_map(|area| {
                    let feature = chart.features.get(area.feature)?;
                    let mut candidate = Candidate::new(Shape::Geometry(&feature.geometry));
                    if let (Overlap::BestScale, Some(b)) = (overlap, candidate.bbox) {
                        candidate.mask = governing.finer_than(governing.group(k, feature.cell), &b);
                    }
                    let cell = chart
                        .cells
                        .get(feature.cell)
                        .map(|c| c.name.clone())
                        .unwrap_or_default();
                    Some((
                        candidate,
                        AreaRef {
                            chart: k,
                            cell,
                            area,
                        },
                    ))
                })
                .collect()
        })
        .collect();
    per_chart.into_iter().flatten().unzip()
}

#[cfg(test)]
mod tests {
    use encroute_grid::areas::{class, NamedValue};

    use super::*;

    fn area(class: ObjectClass, orient: Option<f64>, trafic: Option<u32>) -> SpecialArea {
        SpecialArea {
            feature: 0,
            cell: 0,
            rcid: 1,
            class,
            kind: AreaKind::TrafficLane,
            meaning: String::new(),
            restrictions: Vec::new(),
            categories: Vec::new(),
            orient,
            traffic: trafic.map(|value| NamedValue {
                attribute: attr::TRAFIC,
                value,
                name: None,
            }),
            name: None,
            national_name: None,
            inform: None,
            national_inform: None,
            text_file: None,
            national_text_file: None,
        }
    }

    #[test]
    fn lanes_and_one_way_routes_have_a_direction_of_flow_others_do_not() {
        assert_eq!(
            traffic_flow(&area(ObjectClass::TSSLPT, Some(42.0), None)),
            Some(42.0)
        );
        assert_eq!(traffic_flow(&area(ObjectClass::TSSLPT, None, None)), None);
        let dw = ObjectClass::DWRTPT;
        assert_eq!(traffic_flow(&area(dw, Some(45.0), Some(3))), Some(45.0));
        assert_eq!(traffic_flow(&area(dw, Some(45.0), Some(4))), None);
        assert_eq!(traffic_flow(&area(dw, Some(45.0), Some(1))), None);
        assert_eq!(traffic_flow(&area(dw, Some(45.0), None)), None);
        assert_eq!(
            traffic_flow(&area(class::TWRTPT, Some(45.0), Some(3))),
            Some(45.0)
        );
        assert_eq!(
            traffic_flow(&area(ObjectClass::RESARE, Some(45.0), Some(3))),
            None
        );
    }
}
