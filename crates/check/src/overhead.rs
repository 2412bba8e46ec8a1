//! What a leg passes under: bridges, overhead cables and pipelines, conveyors, each with its
//! charted vertical clearance against the vessel's air draft.
//!
//! The classes are the danger table's overhead rows ([`Test::Overhead`] in
//! [`DANGER_TABLE`]) and the clearance is the one the danger table compares
//! ([`vertical_clearance`]), so a crossing below the air draft is also a danger of the leg;
//! the overhead list adds every crossing with its numbers, clear or not, as a mariner plans
//! an air-draft passage. The same overlap policy as the dangers applies.

use encroute_grid::dangers::Test;
use encroute_grid::{vertical_clearance, DANGER_TABLE};
use encroute_s57::{AttributeCode, Chart, Geometry, LonLat, ObjectClass};
use rayon::prelude::*;

use crate::governing::Governing;
use crate::near::{Candidate, Hit, Shape};
use crate::report::Severity;
use crate::Overlap;

/// A vertical clearance as charted: the attribute and its value, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalClearance {
    /// VERCLR, VERCCL or VERCSA.
    pub attribute: AttributeCode,
    /// Metres above the vertical datum.
    pub metres: f64,
}

/// An overhead structure a leg passes under.
#[derive(Debug, Clone, PartialEq)]
pub struct OverheadFinding {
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
    /// What it is, in the danger table's words (`"bridge"`, `"overhead cable"`, …).
    pub what: &'static str,
    /// The lowest vertical clearance charted ([`vertical_clearance`]); `None`: not charted.
    pub clearance: Option<VerticalClearance>,
    /// VERCOP, the clearance of an opening bridge when open, metres, where charted.
    pub open_m: Option<f64>,
    /// The vessel's air draft, metres, when it was given.
    pub air_draft_m: Option<f64>,
    /// Where the leg passes under it.
    pub on_leg: LonLat,
    /// Distance along the leg from its start to `on_leg`, metres.
    pub along_m: f64,
}

impl OverheadFinding {
    /// The clearance left above the air draft, metres (negative: too low); `None` without an
    /// air draft or a charted clearance.
    pub fn margin_m(&self) -> Option<f64> {
        Some(self.clearance?.metres - self.air_draft_m?)
    }

    /// [`Severity::Danger`] when it is too low for the air draft or its clearance is not
    /// charted (as the danger table decides); [`Severity::Warning`] when no air draft was
    /// given, so nobody compared; else [`Severity::Information`].
    pub fn severity(&self) -> Severity {
        match (self.air_draft_m, self.margin_m()) {
            (None, _) => Severity::Warning,
            (Some(_), Some(m)) if m >= 0.0 => Severity::Information,
            _ => Severity::Danger,
        }
    }
}

/// What an overhead candidate is: its chart, feature and cell.
#[derive(Debug, Clone)]
pub(crate) struct OverheadRef {
    chart: usize,
    feature: usize,
    class: ObjectClass,
    rcid: u32,
    cell: String,
    what: &'static str,
    clearance: Option<VerticalClearance>,
    open_m: Option<f64>,
}

impl OverheadRef {
    /// The finding for a leg that passes under it at `hit`.
    fn finding(&self, hit: &Hit, air_draft_m: Option<f64>) -> OverheadFinding {
        OverheadFinding {
            chart: self.chart,
            feature: self.feature,
            class: self.class,
            rcid: self.rcid,
            cell: self.cell.clone(),
            what: self.what,
            clearance: self.clearance,
            open_m: self.open_m,
            air_draft_m,
            on_leg: hit.on_leg,
            along_m: hit.along_m,
        }
    }
}

/// The structures a leg passes under (its crossed hits), in order along it.
pub(crate) fn along(
    hits: &[Hit],
    refs: &[OverheadRef],
    air_draft_m: Option<f64>,
) -> Vec<OverheadFinding> {
    let mut out: Vec<OverheadFinding> = hits
        .iter()
        .filter(|h| h.crossed)
        .map(|h| refs[h.candidate].finding(h, air_draft_m))
        .collect();
    out.sort_by(|a, b| {
        a.along_m
            .total_cmp(&b.along_m)
            .then(a.chart.cmp(&b.chart))
            .then(a.feature.cmp(&b.feature))
    });
    out
}

/// The danger table's name for an overhead class; `None` for any other class.
fn overhead_what(class: ObjectClass) -> Option<&'static str> {
    DANGER_TABLE
        .iter()
        .find(|r| r.class == class && r.test == Test::Overhead)
        .map(|r| r.what)
}

/// Every overhead feature of the charts, with the mask the overlap policy gives it.
pub(crate) fn candidates<'a>(
    charts: &'a [&'a Chart],
    governing: &Governing<'a>,
    overlap: Overlap,
) -> (Vec<Candidate<'a>>, Vec<OverheadRef>) {
    let per_chart: Vec<Vec<(Candidate<'a>, OverheadRef)>> = charts
        .par_iter()
        .enumerate()
        .map(|(k, &chart)| {
            chart
                .features
                .iter()
                .enumerate()
                .filter(|(_, f)| !matches!(f.geometry, Geometry::None))
                .filter_map(|(i, f)| {
                    let what = overhead_what(f.objl)?;
                    let mut candidate = Candidate::new(Shape::Geometry(&f.geometry));
                    if let (Overlap::BestScale, Some(b)) = (overlap, candidate.bbox) {
                        candidate.mask = governing.finer_than(governing.group(k, f.cell), &b);
                    }
                    let cell = chart.cells.get(f.cell).map(|c| c.name.clone());
                    let clearance = vertical_clearance(f)
                        .map(|(attribute, metres)| VerticalClearance { attribute, metres });
                    let r = OverheadRef {
                        chart: k,
                        feature: i,
                        class: f.objl,
                        rcid: f.rcid,
                        cell: cell.unwrap_or_default(),
                        what,
                        clearance,
                        open_m: f.attr_f64(AttributeCode::VERCOP),
                    };
                    Some((candidate, r))
                })
                .collect()
        })
        .collect();
    per_chart.into_iter().flatten().unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn finding(clearance: Option<f64>, air: Option<f64>) -> OverheadFinding {
        OverheadFinding {
            chart: 0,
            feature: 0,
            class: ObjectClass::BRIDGE,
            rcid: 1,
            cell: "X".into(),
            what: "bridge",
            clearance: clearance.map(|metres| VerticalClearance {
                attribute: AttributeCode::VERCLR,
                metres,
            }),
            open_m: None,
            air_draft_m: air,
            on_leg: LonLat::new(0.0, 0.0),
            along_m: 0.0,
        }
    }

    #[test]
    fn a_crossing_is_a_danger_below_the_air_draft_and_a_warning_without_one() {
        assert_eq!(finding(Some(12.0), Some(8.0)).margin_m(), Some(4.0));
        assert_eq!(
            finding(Some(12.0), Some(8.0)).severity(),
            Severity::Information
        );
        assert_eq!(
            finding(Some(12.0), Some(12.0)).severity(),
            Severity::Information
        );
        assert_eq!(finding(Some(7.5), Some(8.0)).severity(), Severity::Danger);
        assert_eq!(finding(None, Some(8.0)).severity(), Severity::Danger);
        assert_eq!(finding(Some(12.0), None).severity(), Severity::Warning);
        assert_eq!(finding(None, None).severity(), Severity::Warning);
    }

    #[test]
    fn the_overhead_classes_are_the_danger_tables() {
        for class in [
            ObjectClass::BRIDGE,
            ObjectClass::CBLOHD,
            ObjectClass::PIPOHD,
            ObjectClass::CONVYR,
        ] {
            assert!(overhead_what(class).is_some(), "{class}");
        }
        assert_eq!(overhead_what(ObjectClass::DEPARE), None);
    }
}
