//! The dangers of one chart for one vessel, classified once and kept for many builds.
//!
//! A route across a portfolio builds many small grids (windows) over the same chart cells:
//! classifying every feature again for each build, and projecting every vertex of every
//! danger into each grid's frame, is most of the work of a small build. A [`DangerSet`] holds
//! what the classification decided — for each danger its feature, its table row, why it is
//! dangerous and its longitude/latitude bounding box — so that a build
//! ([`build_classified`](crate::build_classified),
//! [`build_optimistic_classified`](crate::build_optimistic_classified)) only has to look at
//! the dangers whose box meets its grid.
//!
//! # Contract
//!
//! A set is valid only with the chart it was classified from (the same decoded [`Chart`],
//! unchanged) and with a vessel that classifies the same way: the same safety depth
//! (draft + under-keel clearance), [`VesselProfile::unknown_depth_dangerous`], air draft and
//! area policy. The hazard clearance does not enter the classification, so one set
//! serves vessels that differ only in clearance. A build checks the vessel (and that the chart
//! has as many features as when the set was made, and that each danger's feature still has
//! its class) and refuses a mismatch with [`GridError::InvalidInput`]; it cannot tell two
//! different charts of the same shape apart, so a cache keyed by chart cell (and edition /
//! update) is the caller's to keep.
//!
//! ```
//! use std::sync::Arc;
//! use encroute_grid::{build_classified, DangerSet, GridSpec, VesselProfile};
//! # use encroute_s57::{CellInfo, Chart, LonLat, Polygon};
//! # let square = |w: f64, s: f64, e: f64, n: f64| {
//! #     let ring = [(w, s), (e, s), (e, n), (w, n), (w, s)];
//! #     Polygon { exterior: ring.iter().map(|&(x, y)| LonLat::new(x, y)).collect(), holes: vec![] }
//! # };
//! # let cell = CellInfo {
//! #     name: "XX5DEMO1".into(), path: "XX5DEMO1.000".into(), updates: vec![], edition: 1,
//! #     update: 0, issue_date: String::new(), update_date: String::new(), intended_usage: 5,
//! #     scale: 20_000, comf: 10_000_000, somf: 10, bbox: Some(encroute_s57::BBox::new(-76.4, 38.6, -76.3, 38.7)),
//! #     coverage: vec![square(-76.4, 38.6, -76.3, 38.7)],
//! # };
//! # let chart = Chart { cells: vec![cell], features: vec![], problems: vec![] };
//! let vessel = VesselProfile::new(2.0);
//! // Classified once per chart cell and vessel, e.g. kept in a cache…
//! let set = Arc::new(DangerSet::of_chart(&chart, &vessel));
//! // …and used by every window over that cell.
//! for west in [-76.39, -76.37, -76.35] {
//!     let spec = GridSpec::metres(20.0).with_bbox(38.62, west, 38.64, west + 0.02);
//!     let grid = build_classified(&[(&chart, &*set)], &vessel, &spec)?;
//!     assert!(grid.len() > 0);
//! }
//! // Another safety depth classifies otherwise: refused.
//! let deeper = VesselProfile::new(5.0);
//! assert!(build_classified(&[(&chart, &*set)], &deeper, &GridSpec::metres(50.0)).is_err());
//! # Ok::<(), encroute_grid::GridError>(())
//! ```

use encroute_s57::{BBox, Chart, LonLat};

use crate::cause::DangerCause;
use crate::dangers::{dangers, DangerShape, DANGER_TABLE};
use crate::error::{GridError, InputKind};
use crate::policy::AreaPolicy;
use crate::vessel::VesselProfile;

/// One classified danger of a [`DangerSet`].
#[derive(Debug, Clone, PartialEq)]
pub struct ClassifiedDanger {
    /// Index of the feature in [`Chart::features`].
    pub feature: usize,
    /// `Some` for one sounding of a SOUNDG feature (the danger is that point); `None` when the
    /// danger is the feature's whole geometry.
    pub point: Option<LonLat>,
    /// Row of [`DANGER_TABLE`] that made it dangerous (lower = takes precedence).
    pub rank: usize,
    /// Why it is dangerous (as [`Danger::why`](crate::Danger)).
    pub why: DangerCause,
    /// The box of every finite vertex of the danger, degrees (a point's box is the point);
    /// `None` when it has none, so it can block no cell.
    pub bbox: Option<BBox>,
}

/// What of a vessel the classification depends on: two vessels with the same classify every
/// feature the same way.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// Draft + under-keel clearance, metres.
    pub safety_depth: f64,
    /// [`VesselProfile::unknown_depth_dangerous`].
    pub unknown_depth_dangerous: bool,
    /// [`VesselProfile::air_draft`], metres.
    pub air_draft: Option<f64>,
    /// [`VesselProfile::areas`].
    pub areas: AreaPolicy,
    /// [`VesselProfile::zoc_margin`].
    pub zoc_margin: bool,
}

impl Classification {
    /// What `v` classifies by.
    pub fn of(v: &VesselProfile) -> Self {
        Self {
            safety_depth: v.safety_depth(),
            unknown_depth_dangerous: v.unknown_depth_dangerous,
            air_draft: v.air_draft,
            areas: v.areas.clone(),
            zoc_margin: v.zoc_margin,
        }
    }
}

/// The dangers of one chart for one vessel (see the [module](self) for the contract).
#[derive(Debug, Clone, PartialEq)]
pub struct DangerSet {
    classification: Classification,
    features: usize,
    dangers: Vec<ClassifiedDanger>,
}

impl DangerSet {
    /// Classifies every feature of `chart` for `vessel` ([`dangers`]: the same dangers, in
    /// the same order) and computes each danger's bounding box. Runs on rayon's pool.
    pub fn of_chart(chart: &Chart, vessel: &VesselProfile) -> Self {
        let dangers = dangers(chart, vessel)
            .into_iter()
            .map(|d| {
                let (point, bbox) = match d.shape {
                    DangerShape::Point(p) => (Some(p), BBox::of_points([p])),
                    DangerShape::Geometry(g) => (None, g.bbox()),
                };
                ClassifiedDanger {
                    feature: d.feature,
                    point,
                    rank: d.rank,
                    why: d.why,
                    bbox,
                }
            })
            .collect();
        Self {
            classification: Classification::of(vessel),
            features: chart.features.len(),
            dangers,
        }
    }

    /// The dangers, in order of precedence (table row, then feature order).
    pub fn dangers(&self) -> &[ClassifiedDanger] {
        &self.dangers
    }

    /// Number of dangers.
    pub fn len(&self) -> usize {
        self.dangers.len()
    }

    /// Whether the chart holds no danger for the vessel.
    pub fn is_empty(&self) -> bool {
        self.dangers.is_empty()
    }

    /// Whether `vessel` classifies the chart's features as the vessel this set was made for
    /// did (same safety depth, unknown-depth rule, air draft and restricted-area policy).
    pub fn fits(&self, vessel: &VesselProfile) -> bool {
        self.classification == Classification::of(vessel)
    }

    /// Checks the set against the chart and vessel of a build.
    pub(crate) fn check(
        &self,
        chart_index: usize,
        chart: &Chart,
        vessel: &VesselProfile,
    ) -> Result<(), GridError> {
        if !self.fits(vessel) {
            return Err(GridError::InvalidInput {
                kind: InputKind::SetVessel {
                    chart: chart_index,
                    set: Box::new(self.classification.clone()),
                    vessel: Box::new(Classification::of(vessel)),
                },
            });
        }
        if self.features != chart.features.len() {
            return Err(GridError::InvalidInput {
                kind: InputKind::SetFeatureCount {
                    chart: chart_index,
                    set: self.features,
                    features: chart.features.len(),
                },
            });
        }
        Ok(())
    }
}

/// The error of a danger whose feature is not the one it was classified from.
pub(crate) fn wrong_feature(chart_index: usize, d: &ClassifiedDanger) -> GridError {
    GridError::InvalidInput {
        kind: InputKind::SetFeature {
            chart: chart_index,
            feature: d.feature,
            class: DANGER_TABLE.get(d.rank).map(|r| r.class),
        },
    }
}
