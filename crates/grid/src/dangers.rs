//! Which chart features are dangerous for a vessel, and why: [`DANGER_TABLE`], the one place
//! that says it.
//!
//! The defaults follow what a mariner keeps clear of on an ECDIS with the safety contour set to
//! the vessel's safety depth (draft + under-keel clearance):
//!
//! | class | dangerous when | why |
//! |---|---|---|
//! | LNDARE (any primitive) | always | land |
//! | SLCONS, CAUSWY, DAMCON, DYKCON, GATCON | always | shoreline constructions, causeways, dams, dykes and gates are solid |
//! | PONTON, FLODOC, HULKES | always | floating or moored structures |
//! | OFSPLF, PILPNT, PYLONS | always | fixed structures standing in the water |
//! | MORFAC (all categories) | always | dolphins, bollards, tie-up walls, piles, mooring buoys and chains |
//! | FSHFAC | always | fishing stakes, traps, weirs and nets are fixed obstructions |
//! | UNSARE | always | nobody knows the depth |
//! | DEPARE, DRGARE | DRVAL1 < safety depth, or DRVAL1 unknown* | too shallow |
//! | OBSTRN, WRECKS, UWTROC | VALSOU < safety depth, VALSOU unknown*, or WATLEV 1, 2, 4, 5 (dries, covers and uncovers, awash) | may hit it |
//! | SOUNDG | each sounding shallower than the safety depth | too shallow |
//! | BRIDGE, CBLOHD, PIPOHD, CONVYR | air draft set and the lowest of VERCLR / VERCCL / VERCSA ([`vertical_clearance`]) below it, or all unknown | too low to pass under |
//! | any class | the vessel's area policy blocks it ([`policy`](crate::policy): RESTRN 7 or 14 on any class, marine farms, production areas, traffic separation zones and lines, what the caller avoids) | not allowed there |
//!
//! \* unknown depth counts as dangerous unless [`VesselProfile::unknown_depth_dangerous`] is
//! false. A wreck of category 1 ("non-dangerous wreck", CATWRK = 1) without VALSOU is taken as
//! 20 m deep, the depth S-4 (B-422.7) uses to call a wreck non-dangerous. Outside the charts'
//! coverage (M_COVR with CATCOV = 1) everything is dangerous too; that one is handled by the
//! grid builder, since it is the absence of a feature.
//!
//! The order of the table is the order of precedence when several dangers block one cell: the
//! reason recorded is the one highest in the table (land before a shallow depth area). The
//! area policy comes after every row, as rank [`POLICY_RANK`]; it decides a feature the table
//! leaves free (a dredged area deep enough but with RESTRN 7 is blocked by the policy).
//!
//! Each [`Danger`] says why as a [`DangerCause`]: the test that failed and the values it
//! compared (DRVAL1 1.8 m against a safety depth of 3 m, a clearance against the air draft,
//! the RESTRN refused), printed as the sentence of the *why* column.

use encroute_s57::{AttributeCode, Chart, Feature, Geometry, LonLat, ObjectClass};
use rayon::prelude::*;

use crate::cause::DangerCause;
use crate::policy::Decision;
use crate::vessel::VesselProfile;
use crate::zoc::threshold;

/// Assumed depth over a non-dangerous wreck (CATWRK = 1) whose VALSOU is not given, metres.
pub const NON_DANGEROUS_WRECK_DEPTH: f64 = 20.0;

/// How a class of features is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Test {
    /// Always dangerous.
    Always,
    /// Dangerous when DRVAL1 is below the safety depth or unknown.
    DepthRange,
    /// Dangerous when VALSOU is below the safety depth or unknown, or WATLEV says it dries,
    /// covers and uncovers or is awash.
    ValueOfSounding,
    /// Each sounding shallower than the safety depth is a point danger.
    Soundings,
    /// Dangerous when the vertical clearance is below the air draft (only with an air draft).
    Overhead,
}

/// One row of [`DANGER_TABLE`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DangerRule {
    /// The object class.
    pub class: ObjectClass,
    /// How it is judged.
    pub test: Test,
    /// What it is, in a mariner's words ([`DangerCause::what`]).
    pub what: &'static str,
}

const fn rule(class: ObjectClass, test: Test, what: &'static str) -> DangerRule {
    DangerRule { class, test, what }
}

/// Every class of chart feature that can be dangerous, in order of precedence.
pub const DANGER_TABLE: &[DangerRule] = &[
    rule(ObjectClass::LNDARE, Test::Always, "land"),
    rule(ObjectClass::SLCONS, Test::Always, "shoreline construction"),
    rule(ObjectClass::CAUSWY, Test::Always, "causeway"),
    rule(ObjectClass::DAMCON, Test::Always, "dam"),
    rule(ObjectClass::DYKCON, Test::Always, "dyke"),
    rule(ObjectClass::GATCON, Test::Always, "gate"),
    rule(ObjectClass::PONTON, Test::Always, "pontoon"),
    rule(ObjectClass::FLODOC, Test::Always, "floating dock"),
    rule(ObjectClass::HULKES, Test::Always, "hulk"),
    rule(ObjectClass::OFSPLF, Test::Always, "offshore platform"),
    rule(ObjectClass::PILPNT, Test::Always, "pile"),
    rule(ObjectClass::PYLONS, Test::Always, "bridge pylon"),
    rule(ObjectClass::MORFAC, Test::Always, "mooring facility"),
    rule(ObjectClass::FSHFAC, Test::Always, "fishing facility"),
    rule(ObjectClass::UNSARE, Test::Always, "unsurveyed area"),
    rule(ObjectClass::UWTROC, Test::ValueOfSounding, "rock"),
    rule(ObjectClass::WRECKS, Test::ValueOfSounding, "wreck"),
    rule(ObjectClass::OBSTRN, Test::ValueOfSounding, "obstruction"),
    rule(ObjectClass::DEPARE, Test::DepthRange, "depth area"),
    rule(ObjectClass::DRGARE, Test::DepthRange, "dredged area"),
    rule(ObjectClass::SOUNDG, Test::Soundings, "sounding"),
    rule(ObjectClass::BRIDGE, Test::Overhead, "bridge"),
    rule(ObjectClass::CBLOHD, Test::Overhead, "overhead cable"),
    rule(ObjectClass::PIPOHD, Test::Overhead, "overhead pipeline"),
    rule(ObjectClass::CONVYR, Test::Overhead, "conveyor"),
];

/// The rank of a danger the area policy makes ([`crate::policy`]): after every row of
/// [`DANGER_TABLE`].
pub const POLICY_RANK: usize = DANGER_TABLE.len();

/// Whether a danger of rank `rank` may be a feature of class `class`: the class of its table
/// row, or any class for the area policy.
pub(crate) fn rank_fits(rank: usize, class: ObjectClass) -> bool {
    match DANGER_TABLE.get(rank) {
        Some(r) => r.class == class,
        None => rank == POLICY_RANK,
    }
}

/// Where a danger is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DangerShape<'a> {
    /// The whole geometry of the feature (point, line or area).
    Geometry(&'a Geometry),
    /// One sounding of a SOUNDG feature.
    Point(LonLat),
}

/// One danger for one vessel: which feature, where, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Danger<'a> {
    /// Index of the feature in [`Chart::features`].
    pub feature: usize,
    /// Its shape.
    pub shape: DangerShape<'a>,
    /// Row of [`DANGER_TABLE`] that made it dangerous (lower = takes precedence).
    pub rank: usize,
    /// Why it is dangerous: the rule that applied and the values it compared (printed e.g.
    /// `"depth area DRVAL1 1.8 m < safety depth 3 m"`).
    pub why: DangerCause,
}

/// Every danger of the chart for this vessel, in order of precedence (table row, then feature
/// order). Features without geometry are skipped. Runs on rayon's pool.
pub fn dangers<'a>(chart: &'a Chart, vessel: &VesselProfile) -> Vec<Danger<'a>> {
    let mut out: Vec<Danger<'a>> = chart
        .features
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, f)| classify(i, f, vessel))
        .collect();
    out.sort_by_key(|d| (d.rank, d.feature));
    out
}

/// A danger of one of several charts: which chart (index into the slice given to
/// [`dangers_of`]) and the danger itself ([`Danger::feature`] indexes that chart's features).
#[derive(Debug, Clone, PartialEq)]
pub struct ChartDanger<'a> {
    /// Index of the chart in the slice given to [`dangers_of`].
    pub chart: usize,
    /// The danger.
    pub danger: Danger<'a>,
}

/// Every danger of several charts for this vessel, in order of precedence (table row, then
/// chart, then feature order): for one chart, the order of [`dangers`]; for charts each of one
/// cell, the order [`dangers`] gives on the same cells opened together into one chart.
pub fn dangers_of<'a>(charts: &[&'a Chart], vessel: &VesselProfile) -> Vec<ChartDanger<'a>> {
    let mut out: Vec<ChartDanger<'a>> = charts
        .iter()
        .enumerate()
        .flat_map(|(chart, c)| {
            dangers(c, vessel)
                .into_iter()
                .map(move |danger| ChartDanger { chart, danger })
        })
        .collect();
    // Stable: within one table row, chart order then feature order are kept.
    out.sort_by_key(|d| d.danger.rank);
    out
}

/// The lowest vertical clearance an overhead feature charts, with the attribute that gives it:
/// the least of VERCLR (vertical clearance), VERCCL (closed, for an opening bridge) and VERCSA
/// (safe, under a power line's safety margin); `None` when none is given. VERCOP (open) is
/// left out: a bridge is passed under as it may be, closed. This is the figure the danger
/// table compares with the air draft.
pub fn vertical_clearance(f: &Feature) -> Option<(AttributeCode, f64)> {
    [
        AttributeCode::VERCLR,
        AttributeCode::VERCCL,
        AttributeCode::VERCSA,
    ]
    .into_iter()
    .filter_map(|a| f.attr_f64(a).map(|v| (a, v)))
    .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The dangers one feature makes (none, one, or one per shallow sounding): those of its row of
/// the danger table, else the area policy's.
fn classify<'a>(index: usize, f: &'a Feature, vessel: &VesselProfile) -> Vec<Danger<'a>> {
    if matches!(f.geometry, Geometry::None) {
        return Vec::new();
    }
    let by_table = DANGER_TABLE
        .iter()
        .enumerate()
        .find(|(_, r)| r.class == f.objl)
        .map(|(rank, rule)| by_rule(index, f, rank, rule, vessel))
        .unwrap_or_default();
    if !by_table.is_empty() {
        return by_table;
    }
    match vessel.areas.decide(f) {
        Some(Decision::Block(why)) => vec![Danger {
            feature: index,
            shape: DangerShape::Geometry(&f.geometry),
            rank: POLICY_RANK,
            why,
        }],
        _ => Vec::new(),
    }
}

/// With the zone-of-confidence margin, the danger a charted `depth` (deep enough for the
/// safety depth) is in the zones where its uncertainty makes it too shallow.
fn uncertain(
    what: &'static str,
    attribute: Option<AttributeCode>,
    depth: f64,
    vessel: &VesselProfile,
) -> Option<DangerCause> {
    if !vessel.zoc_margin {
        return None;
    }
    let sd = vessel.safety_depth();
    let zoc = threshold(depth, sd)?;
    Some(DangerCause::Uncertain {
        what,
        attribute,
        depth,
        zoc,
        uncertainty: zoc.uncertainty(depth),
        safety_depth: sd,
    })
}

/// The dangers one feature makes by its row `rank` of the danger table.
fn by_rule<'a>(
    index: usize,
    f: &'a Feature,
    rank: usize,
    rule: &DangerRule,
    vessel: &VesselProfile,
) -> Vec<Danger<'a>> {
    let sd = vessel.safety_depth();
    let one = |why: DangerCause| {
        vec![Danger {
            feature: index,
            shape: DangerShape::Geometry(&f.geometry),
            rank,
            why,
        }]
    };
    let what = rule.what;
    match rule.test {
        Test::Always => one(DangerCause::Always { what }),
        Test::DepthRange => match f.attr_f64(AttributeCode::DRVAL1) {
            Some(d) if d < sd => one(DangerCause::Shallow {
                what,
                attribute: AttributeCode::DRVAL1,
                depth: d,
                safety_depth: sd,
            }),
            Some(d) => {
                uncertain(what, Some(AttributeCode::DRVAL1), d, vessel).map_or_else(Vec::new, one)
            }
            None if vessel.unknown_depth_dangerous => one(DangerCause::UnknownDepth {
                what,
                attribute: AttributeCode::DRVAL1,
            }),
            None => Vec::new(),
        },
        Test::ValueOfSounding => {
            let watlev = f.attr_list(AttributeCode::WATLEV);
            if let Some(&watlev) = watlev.iter().find(|w| matches!(w, 1 | 2 | 4 | 5)) {
                return one(DangerCause::WaterLevel { what, watlev });
            }
            let assumed = (f.objl == ObjectClass::WRECKS
                && f.attr_list(AttributeCode::CATWRK) == [1])
            .then_some(NON_DANGEROUS_WRECK_DEPTH);
            match f.attr_f64(AttributeCode::VALSOU) {
                Some(d) if d < sd => one(DangerCause::Shallow {
                    what,
                    attribute: AttributeCode::VALSOU,
                    depth: d,
                    safety_depth: sd,
                }),
                Some(d) => uncertain(what, Some(AttributeCode::VALSOU), d, vessel)
                    .map_or_else(Vec::new, one),
                None => match assumed {
                    Some(d) if d < sd => one(DangerCause::AssumedDepth {
                        what,
                        depth: d,
                        safety_depth: sd,
                    }),
                    Some(_) => Vec::new(),
                    None if vessel.unknown_depth_dangerous => one(DangerCause::UnknownDepth {
                        what,
                        attribute: AttributeCode::VALSOU,
                    }),
                    None => Vec::new(),
                },
            }
        }
        Test::Soundings => match &f.geometry {
            Geometry::Soundings(s) => s
                .iter()
                .filter_map(|s| {
                    let why = if s.depth < sd {
                        DangerCause::Sounding {
                            what,
                            depth: s.depth,
                            safety_depth: sd,
                        }
                    } else {
                        uncertain(what, None, s.depth, vessel)?
                    };
                    Some(Danger {
                        feature: index,
                        shape: DangerShape::Point(LonLat::new(s.lon, s.lat)),
                        rank,
                        why,
                    })
                })
                .collect(),
            _ => Vec::new(),
        },
        Test::Overhead => {
            let Some(air) = vessel.air_draft else {
                return Vec::new();
            };
            match vertical_clearance(f) {
                Some((attribute, clearance)) if clearance < air => one(DangerCause::Overhead {
                    what,
                    attribute,
                    clearance,
                    air_draft: air,
                }),
                Some(_) => Vec::new(),
                None => one(DangerCause::UnknownClearance {
                    what,
                    air_draft: air,
                }),
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use encroute_s57::{AttrValue, Attribute, Polygon, Primitive, Sounding};

    pub(crate) fn feature(objl: ObjectClass, rcid: u32, geometry: Geometry) -> Feature {
        Feature {
            cell: 0,
            rcid,
            prim: Primitive::Area,
            grup: 2,
            objl,
            rver: 1,
            agen: 550,
            fidn: rcid,
            fids: 1,
            attributes: Vec::new(),
            related: Vec::new(),
            geometry,
        }
    }

    pub(crate) fn with(mut f: Feature, code: AttributeCode, value: AttrValue) -> Feature {
        f.attributes.push(Attribute {
            code,
            value,
            raw: String::new(),
            national: false,
        });
        f
    }

    fn square() -> Geometry {
        let r = vec![
            LonLat::new(0.0, 0.0),
            LonLat::new(1.0, 0.0),
            LonLat::new(1.0, 1.0),
            LonLat::new(0.0, 1.0),
            LonLat::new(0.0, 0.0),
        ];
        Geometry::Area(vec![Polygon {
            exterior: r,
            holes: Vec::new(),
        }])
    }

    #[test]
    fn the_table_decides_with_the_vessel() {
        let v = VesselProfile::new(2.0).with_ukc(1.0);
        let dep = |d: Option<f64>| {
            let f = feature(ObjectClass::DEPARE, 1, square());
            match d {
                Some(d) => with(f, AttributeCode::DRVAL1, AttrValue::Float(d)),
                None => f,
            }
        };
        let shallow = dep(Some(1.8));
        let d = classify(0, &shallow, &v);
        assert_eq!(d.len(), 1);
        assert_eq!(
            d[0].why.to_string(),
            "depth area DRVAL1 1.8 m < safety depth 3 m"
        );
        assert!(classify(0, &dep(Some(3.0)), &v).is_empty());
        assert_eq!(classify(0, &dep(None), &v).len(), 1);
        let mut trusting = v.clone();
        trusting.unknown_depth_dangerous = false;
        assert!(classify(0, &dep(None), &trusting).is_empty());

        let rock = with(
            feature(
                ObjectClass::UWTROC,
                2,
                Geometry::Point(LonLat::new(0.5, 0.5)),
            ),
            AttributeCode::VALSOU,
            AttrValue::Float(10.0),
        );
        assert!(classify(0, &rock, &v).is_empty());
        let awash = with(rock, AttributeCode::WATLEV, AttrValue::Enum(5));
        assert_eq!(
            classify(0, &awash, &v)[0].why,
            DangerCause::WaterLevel {
                what: "rock",
                watlev: 5
            }
        );

        let wreck = with(
            feature(
                ObjectClass::WRECKS,
                3,
                Geometry::Point(LonLat::new(0.5, 0.5)),
            ),
            AttributeCode::CATWRK,
            AttrValue::Enum(1),
        );
        assert!(classify(0, &wreck, &v).is_empty());
        assert_eq!(classify(0, &wreck, &VesselProfile::new(25.0)).len(), 1);

        let soundings = feature(
            ObjectClass::SOUNDG,
            4,
            Geometry::Soundings(vec![
                Sounding {
                    lon: 0.1,
                    lat: 0.1,
                    depth: 2.9,
                },
                Sounding {
                    lon: 0.2,
                    lat: 0.2,
                    depth: 3.0,
                },
            ]),
        );
        assert_eq!(classify(0, &soundings, &v).len(), 1);

        let bridge = with(
            feature(ObjectClass::BRIDGE, 5, square()),
            AttributeCode::VERCLR,
            AttrValue::Float(12.0),
        );
        assert!(classify(0, &bridge, &v).is_empty());
        assert!(classify(0, &bridge, &v.clone().with_air_draft(10.0)).is_empty());
        assert_eq!(
            classify(0, &bridge, &v.clone().with_air_draft(15.0)).len(),
            1
        );

        let resare = with(
            feature(ObjectClass::RESARE, 6, square()),
            AttributeCode::RESTRN,
            AttrValue::List(vec![3, 8]),
        );
        assert!(classify(0, &resare, &v).is_empty());
        let mut strict = v.clone();
        strict.areas =
            crate::policy::AreaPolicy::new().avoid(crate::policy::AreaSelector::Restrn(8));
        assert_eq!(
            classify(0, &resare, &strict)[0].why.to_string(),
            "restricted area: entry restricted (RESTRN 8)"
        );
        let land = feature(ObjectClass::LNDARE, 7, Geometry::None);
        assert!(classify(0, &land, &v).is_empty());
    }

    #[test]
    fn dangers_come_in_order_of_precedence() {
        let chart = Chart {
            features: vec![
                feature(ObjectClass::DEPARE, 1, square()),
                feature(ObjectClass::LNDARE, 2, square()),
            ],
            ..Chart::default()
        };
        let d = dangers(&chart, &VesselProfile::default());
        assert_eq!(d.iter().map(|d| d.feature).collect::<Vec<_>>(), [1, 0]);
    }
}
