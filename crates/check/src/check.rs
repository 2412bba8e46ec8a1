//! The route check: options, and the one function that runs it.

use encroute_grid::VesselProfile;
use encroute_s57::Chart;
use rayon::prelude::*;

use crate::areas;
use crate::dangers::{candidates, classify, DangerRef};
use crate::error::{CheckError, CheckLength};
use crate::governing::Governing;
use crate::near::{Candidate, Hit, RoutePath};
use crate::overhead;
use crate::report::{Clearance, LegCheck, RouteCheck};
use crate::route::Route;
use crate::unmatched::{self, validate_distance, DEFAULT_RECONCILE_M};
use crate::zones;

/// How dangers of overlapping chart cells count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Overlap {
    /// Where cells overlap, each position is governed by the cell of largest scale (as an
    /// ECDIS displays them, and as the grid decides): a danger counts only where no finer
    /// cell's coverage holds it.
    #[default]
    BestScale,
    /// Every cell's dangers count everywhere (for unattended operation).
    Union,
}

/// What a check is made for.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckOptions {
    /// The vessel: its safety depth, air draft and restricted-area policy decide what is
    /// dangerous (the grid's danger table).
    pub vessel: VesselProfile,
    /// Half-width of a leg's corridor either side, metres, where the leg has no cross-track
    /// distance of its own (the vessel's clearance by default).
    pub corridor_m: f64,
    /// How dangers of overlapping cells count.
    pub overlap: Overlap,
    /// Under [`Overlap::BestScale`], how near a danger of the same class in the larger-scale
    /// cell must be to match a danger of a smaller-scale cell under its coverage, metres; those
    /// without a match within a leg's corridor are listed for review
    /// ([`LegCheck::review`](crate::LegCheck::review)).
    pub reconcile_m: f64,
}

/// The true clearance is searched for up to this distance from the route, metres (10 NM):
/// beyond it [`RouteCheck::clearance`] is `None`.
pub const CLEARANCE_SEARCH_M: f64 = 18_520.0;

impl CheckOptions {
    /// Options for `vessel`: its clearance as the default corridor, best-scale overlap.
    pub fn new(vessel: VesselProfile) -> Self {
        Self {
            corridor_m: vessel.clearance,
            vessel,
            overlap: Overlap::BestScale,
            reconcile_m: DEFAULT_RECONCILE_M,
        }
    }

    /// The same options with another matching distance for the dangers to review, metres.
    pub fn with_reconcile(mut self, reconcile_m: f64) -> Self {
        self.reconcile_m = reconcile_m;
        self
    }

    /// The same options with another default corridor half-width, metres.
    pub fn with_corridor(mut self, corridor_m: f64) -> Self {
        self.corridor_m = corridor_m;
        self
    }

    /// The same options with another overlap policy.
    pub fn with_overlap(mut self, overlap: Overlap) -> Self {
        self.overlap = overlap;
        self
    }

    fn validate(&self) -> Result<(), CheckError> {
        self.vessel.validate()?;
        let max = crate::error::MAX_CHECK_LENGTH_M;
        if !(self.corridor_m.is_finite() && (0.0..=max).contains(&self.corridor_m)) {
            return Err(CheckError::InvalidLength {
                option: CheckLength::Corridor,
                value: self.corridor_m,
            });
        }
        validate_distance(self.reconcile_m)
    }
}

/// Checks a route against the charts' vector geometry, each leg as it is sailed between the
/// arcs of its turns where its waypoints have a turn radius ([`crate::turns`]; the vessel's
/// [`turn_radius`](encroute_grid::VesselProfile::turn_radius) where a waypoint gives none):
/// every danger of the danger table for the vessel within each leg's corridor (the leg's own cross-track distances, or
/// [`CheckOptions::corridor_m`]), every area with special conditions of the area table the leg
/// crosses or passes within that corridor, the cells governing each part of each leg (parts
/// outside every coverage are dangers of their own), and the route's true clearance. Charts are
/// usually one decoded cell each; every danger names its chart by its index in `charts`.
/// Runs on rayon's pool.
///
/// # Errors
/// - [`CheckError::Vessel`], [`CheckError::InvalidLength`]: a negative or non-finite vessel
///   length or corridor.
/// - [`CheckError::AntimeridianLeg`], [`CheckError::PolarLeg`]: a leg the check cannot
///   measure.
/// - [`CheckError::TooManyScales`]: cells of 65,535 or more distinct compilation scales.
pub fn check(
    charts: &[&Chart],
    route: &Route,
    options: &CheckOptions,
) -> Result<RouteCheck, CheckError> {
    options.validate()?;
    let path = RoutePath::with_turn_radius(route, options.vessel.turn_radius)?;
    let governing = Governing::new(charts)?;
    let sets = classify(charts, &options.vessel);
    let (cands, refs) = candidates(charts, &sets, &governing, options.overlap);
    let widths: Vec<(f64, f64)> = route
        .legs()
        .map(|l| l.corridor_m(options.corridor_m))
        .collect();
    let reach = widths.iter().fold(0.0_f64, |m, &(p, s)| m.max(p).max(s));
    let hits = path.near(&cands, reach);
    let (area_cands, area_refs) = areas::candidates(charts, &governing, options.overlap);
    let area_hits = path.near(&area_cands, reach);
    let (overhead_cands, overhead_refs) = overhead::candidates(charts, &governing, options.overlap);
    let overhead_hits = path.near(&overhead_cands, 0.0);
    let air_draft = options.vessel.air_draft;
    let review_hits = match options.overlap {
        Overlap::BestScale => unmatched::review(
            charts,
            &sets,
            &governing,
            &path,
            options.reconcile_m,
            &widths,
        ),
        Overlap::Union => vec![Vec::new(); path.legs.len()],
    };
    let coverage: Vec<_> = path.legs.par_iter().map(|l| governing.parts(l)).collect();
    let mut zone_hits = zones::along(&path, route, &options.vessel.zones).into_iter();
    let legs = route
        .legs()
        .zip(&hits)
        .zip(&area_hits)
        .zip(&overhead_hits)
        .zip(review_hits)
        .zip(coverage)
        .zip(&path.legs)
        .map(
            |((((((leg, hits), area_hits), overhead_hits), review), coverage), lp)| {
                let (port_m, starboard_m) = widths[leg.index];
                LegCheck {
                    index: leg.index,
                    from: leg.from.position,
                    to: leg.to.position,
                    length_m: lp.length_m,
                    turns_m: lp.turns_m,
                    port_m,
                    starboard_m,
                    dangers: hits
                        .iter()
                        .filter(|h| h.within(port_m, starboard_m))
                        .map(|h| refs[h.candidate].finding(h))
                        .collect(),
                    areas: areas::along(&leg, area_hits, &area_refs, (port_m, starboard_m)),
                    overhead: overhead::along(overhead_hits, &overhead_refs, air_draft),
                    review,
                    coverage,
                    zones: zone_hits.next().unwrap_or_default(),
                }
            },
        )
        .collect();
    let clearance = nearest(&path, &cands, &refs, &hits, reach);
    Ok(RouteCheck {
        overlap: options.overlap,
        legs,
        turns: path.turns,
        clearance,
    })
}

/// The nearest danger: among the hits already found, else searched for farther and farther
/// out, up to [`CLEARANCE_SEARCH_M`].
fn nearest(
    path: &RoutePath,
    cands: &[Candidate<'_>],
    refs: &[DangerRef<'_>],
    hits: &[Vec<Hit>],
    reach: f64,
) -> Option<Clearance> {
    let best = |hits: &[Vec<Hit>]| {
        hits.iter()
            .enumerate()
            .flat_map(|(leg, h)| h.first().map(|h| (leg, *h)))
            .min_by(|a, b| {
                a.1.distance_m
                    .total_cmp(&b.1.distance_m)
                    .then(a.1.candidate.cmp(&b.1.candidate))
            })
    };
    let mut found = best(hits);
    let mut r = reach.max(100.0);
    while found.is_none() && r < CLEARANCE_SEARCH_M {
        r = (r * 4.0).min(CLEARANCE_SEARCH_M);
        found = best(&path.near(cands, r));
    }
    found.map(|(leg, h)| Clearance {
        leg,
        danger: refs[h.candidate].finding(&h),
    })
}
