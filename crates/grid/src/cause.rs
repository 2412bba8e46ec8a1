//! Why a feature is a danger ([`DangerCause`]) and why a grid cell is blocked
//! ([`BlockCause`]), as values: the rule of [`DANGER_TABLE`](crate::DANGER_TABLE) that applied
//! and the numbers it compared, so that a caller can tell a shallow depth area from a low
//! bridge without reading the sentence. Their `Display` is the sentence a mariner reads.
//!
//! ```
//! use encroute_grid::{BlockCause, DangerCause};
//! use encroute_s57::{AttributeCode, ObjectClass};
//!
//! let why = DangerCause::Shallow {
//!     what: "depth area",
//!     attribute: AttributeCode::DRVAL1,
//!     depth: 1.8,
//!     safety_depth: 3.0,
//! };
//! assert_eq!(why.to_string(), "depth area DRVAL1 1.8 m < safety depth 3 m");
//! let cell = BlockCause::Danger {
//!     class: ObjectClass::DEPARE,
//!     rcid: 41,
//!     cell_name: "US5MD1AA".into(),
//!     why,
//! };
//! let near = BlockCause::Clearance { metres: 50.0, of: Box::new(cell) };
//! assert_eq!(
//!     near.to_string(),
//!     "within 50 m of depth area DRVAL1 1.8 m < safety depth 3 m (DEPARE, RCID 41 in US5MD1AA)"
//! );
//! assert!(matches!(near.origin(), BlockCause::Danger { why: DangerCause::Shallow { .. }, .. }));
//! ```

use std::fmt;

use encroute_s57::{AttributeCode, ObjectClass};

use crate::zoc::ZocLevel;

/// Why one feature is dangerous for a vessel: the test of its row of
/// [`DANGER_TABLE`](crate::DANGER_TABLE) that failed, with the values it compared. `what` is the
/// row's name for the feature (e.g. `"depth area"`, [`DangerRule::what`](crate::DangerRule)).
/// Depths and heights are metres.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DangerCause {
    /// Dangerous whatever its attributes (land, a shoreline construction, an unsurveyed area…):
    /// `"land"`.
    Always {
        /// What it is.
        what: &'static str,
    },
    /// A charted depth (DRVAL1 of a depth or dredged area, VALSOU of a rock, wreck or
    /// obstruction) less than the safety depth: `"depth area DRVAL1 1.8 m < safety depth 3 m"`.
    Shallow {
        /// What it is.
        what: &'static str,
        /// The attribute that gives the depth (DRVAL1 or VALSOU).
        attribute: AttributeCode,
        /// The charted depth.
        depth: f64,
        /// The vessel's safety depth (draft + under-keel clearance).
        safety_depth: f64,
    },
    /// One sounding of a SOUNDG feature shallower than the safety depth:
    /// `"sounding 2.9 m < safety depth 3 m"`.
    Sounding {
        /// What it is.
        what: &'static str,
        /// The sounding.
        depth: f64,
        /// The vessel's safety depth.
        safety_depth: f64,
    },
    /// The chart gives no depth and unknown depths count as dangerous
    /// ([`VesselProfile::unknown_depth_dangerous`](crate::VesselProfile)):
    /// `"wreck of unknown depth (no VALSOU)"`.
    UnknownDepth {
        /// What it is.
        what: &'static str,
        /// The attribute that is missing (DRVAL1 or VALSOU).
        attribute: AttributeCode,
    },
    /// A non-dangerous wreck (CATWRK = 1) without VALSOU, taken as
    /// [`NON_DANGEROUS_WRECK_DEPTH`](crate::dangers::NON_DANGEROUS_WRECK_DEPTH) deep, which is
    /// less than the safety depth:
    /// `"non-dangerous wreck of unknown depth, taken as 20 m < safety depth 25 m"`.
    AssumedDepth {
        /// What it is.
        what: &'static str,
        /// The depth assumed.
        depth: f64,
        /// The vessel's safety depth.
        safety_depth: f64,
    },
    /// WATLEV says it dries, covers and uncovers or is awash (1, 2, 4, 5):
    /// `"rock awash (WATLEV 5)"`.
    WaterLevel {
        /// What it is.
        what: &'static str,
        /// The WATLEV value.
        watlev: u32,
    },
    /// The lowest vertical clearance (VERCLR, VERCCL or VERCSA) is less than the air draft:
    /// `"bridge vertical clearance VERCLR 12 m < air draft 15 m"`.
    Overhead {
        /// What it is.
        what: &'static str,
        /// The attribute that gives the lowest clearance.
        attribute: AttributeCode,
        /// That clearance.
        clearance: f64,
        /// The vessel's air draft.
        air_draft: f64,
    },
    /// An overhead feature with no vertical clearance given, for a vessel with an air draft:
    /// `"overhead cable of unknown vertical clearance"`.
    UnknownClearance {
        /// What it is.
        what: &'static str,
        /// The vessel's air draft.
        air_draft: f64,
    },
    /// With the zone-of-confidence margin ([`crate::zoc`]), a charted depth that is deep
    /// enough but not once its uncertainty in a zone of `zoc` or worse is taken off; a danger
    /// only in the cells of such zones:
    /// `"depth area DRVAL1 4 m − 1.08 m (ZOC A2/B or worse) < safety depth 3 m"`.
    Uncertain {
        /// What it is.
        what: &'static str,
        /// The attribute that gives the depth (DRVAL1 or VALSOU); `None` for a sounding.
        attribute: Option<AttributeCode>,
        /// The charted depth.
        depth: f64,
        /// The best zone in which it is too shallow.
        zoc: ZocLevel,
        /// The depth uncertainty of that zone at this depth.
        uncertainty: f64,
        /// The vessel's safety depth.
        safety_depth: f64,
    },
    /// An area carrying a RESTRN value the vessel's area policy blocks
    /// ([`RESTRN_POLICY`](crate::policy::RESTRN_POLICY): 7 and 14 by default), on whatever
    /// class: `"restricted area: entry prohibited (RESTRN 7)"`.
    Restricted {
        /// What it is.
        what: &'static str,
        /// The RESTRN value refused.
        restrn: u32,
    },
    /// An area whose class the vessel's area policy blocks
    /// ([`AREA_POLICY`](crate::policy::AREA_POLICY)):
    /// `"marine farm: nets, lines and cages in the water"`.
    Area {
        /// What it is.
        what: &'static str,
        /// Why the policy keeps out of it.
        why: &'static str,
    },
}

impl DangerCause {
    /// The zone of confidence from which on this danger applies, as its level (1–4; see
    /// [`crate::zoc`]), or 0 for a danger wherever it lies.
    pub fn zoc_level(&self) -> u8 {
        match self {
            DangerCause::Uncertain { zoc, .. } => *zoc as u8,
            _ => 0,
        }
    }

    /// What the feature is, in the table's words (e.g. `"depth area"`).
    pub fn what(&self) -> &'static str {
        match *self {
            DangerCause::Always { what }
            | DangerCause::Shallow { what, .. }
            | DangerCause::Sounding { what, .. }
            | DangerCause::UnknownDepth { what, .. }
            | DangerCause::AssumedDepth { what, .. }
            | DangerCause::WaterLevel { what, .. }
            | DangerCause::Overhead { what, .. }
            | DangerCause::UnknownClearance { what, .. }
            | DangerCause::Uncertain { what, .. }
            | DangerCause::Restricted { what, .. }
            | DangerCause::Area { what, .. } => what,
        }
    }
}

impl fmt::Display for DangerCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            DangerCause::Always { what } => f.write_str(what),
            DangerCause::Shallow {
                what,
                attribute,
                depth,
                safety_depth,
            } => write!(
                f,
                "{what} {attribute} {depth} m < safety depth {safety_depth} m"
            ),
            DangerCause::Sounding {
                what,
                depth,
                safety_depth,
            } => write!(f, "{what} {depth} m < safety depth {safety_depth} m"),
            DangerCause::UnknownDepth { what, attribute } => {
                write!(f, "{what} of unknown depth (no {attribute})")
            }
            DangerCause::AssumedDepth {
                what,
                depth,
                safety_depth,
            } => write!(
                f,
                "non-dangerous {what} of unknown depth, taken as {depth} m < safety depth {safety_depth} m"
            ),
            DangerCause::WaterLevel { what, watlev } => {
                let how = match watlev {
                    1 => "partly above water at high water",
                    2 => "always dry",
                    4 => "covers and uncovers",
                    5 => "awash",
                    _ => "at a water level that blocks",
                };
                write!(f, "{what} {how} (WATLEV {watlev})")
            }
            DangerCause::Overhead {
                what,
                attribute,
                clearance,
                air_draft,
            } => write!(
                f,
                "{what} vertical clearance {attribute} {clearance} m < air draft {air_draft} m"
            ),
            DangerCause::UnknownClearance { what, .. } => {
                write!(f, "{what} of unknown vertical clearance")
            }
            DangerCause::Uncertain {
                what,
                attribute,
                depth,
                zoc,
                uncertainty,
                safety_depth,
            } => {
                let by = attribute.map_or_else(String::new, |a| format!(" {a}"));
                let u = (uncertainty * 100.0).round() / 100.0;
                write!(
                    f,
                    "{what}{by} {depth} m − {u} m (ZOC {zoc} or worse) < safety depth {safety_depth} m"
                )
            }
            DangerCause::Restricted { what, restrn } => {
                let how = crate::areas::Restriction(restrn).name().unwrap_or("refused");
                write!(f, "{what}: {how} (RESTRN {restrn})")
            }
            DangerCause::Area { what, why } => write!(f, "{what}: {why}"),
        }
    }
}

/// Why a grid cell is blocked: a danger feature, the absence of chart coverage, one of the
/// operator's zones ([`crate::zones`]), or the vessel's hazard clearance around any of them. The cells of a [`NavGrid`](crate::NavGrid) name
/// one of its [`reasons`](crate::NavGrid::reasons) each.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum BlockCause {
    /// The cell touches a chart feature that is dangerous for the vessel:
    /// `"land (LNDARE, RCID 5213 in US4MD81M)"`.
    Danger {
        /// Object class of the feature, e.g. LNDARE.
        class: ObjectClass,
        /// Record id (FRID RCID) of the feature in its cell.
        rcid: u32,
        /// Name of the chart cell the feature comes from (empty when unknown).
        cell_name: String,
        /// Why the feature is dangerous.
        why: DangerCause,
    },
    /// The cell is not wholly inside the charts' data coverage (M_COVR, CATCOV = 1):
    /// `"outside the charts' coverage"`.
    OutsideCoverage,
    /// The cell touches a keep-out zone (`clearance` 0): `"keep-out zone 'exercise area'"`,
    /// or lies within the zone's clearance of it: `"within 200 m of keep-out zone 'exercise
    /// area'"`.
    KeepOut {
        /// The zone's name.
        name: String,
        /// 0 when the cell touches the zone, else the zone's clearance (metres) it lies within.
        clearance: f64,
    },
    /// The cell is not wholly inside the keep-in zones (`clearance` 0): `"outside the keep-in
    /// zone 'survey box'"`, or lies within a keep-in zone's clearance of its edge: `"within
    /// 50 m of the edge of the keep-in zone 'survey box'"`.
    OutsideKeepIn {
        /// The names of the keep-in zones.
        names: Vec<String>,
        /// 0 when the cell is outside them, else the clearance (metres) it lies within.
        clearance: f64,
    },
    /// The cell is free itself but lies within the vessel's hazard clearance of a cell blocked
    /// for `of`: `"within 50 m of land (LNDARE, RCID 5213 in US4MD81M)"`.
    Clearance {
        /// The hazard clearance, metres.
        metres: f64,
        /// The cause of the nearest blocked cell it keeps clear of.
        of: Box<BlockCause>,
    },
}

impl BlockCause {
    /// The cause itself, or for a clearance band the cause it keeps clear of (followed to the
    /// end): a [`Danger`](Self::Danger), [`OutsideCoverage`](Self::OutsideCoverage), a zone
    /// ([`KeepOut`](Self::KeepOut), [`OutsideKeepIn`](Self::OutsideKeepIn)).
    pub fn origin(&self) -> &BlockCause {
        let mut c = self;
        while let BlockCause::Clearance { of, .. } = c {
            c = of;
        }
        c
    }

    /// The word that puts a position in this cause's place, with its space: `"on "` land or
    /// any danger feature, `"in "` a keep-out zone, nothing before a cause that says where
    /// it is itself ("outside the charts' coverage", "within 50 m of …"). An endpoint error
    /// reads "start … lies " + this + the cause.
    pub fn preposition(&self) -> &'static str {
        match self {
            BlockCause::Danger { .. } => "on ",
            BlockCause::KeepOut { clearance, .. } if *clearance == 0.0 => "in ",
            _ => "",
        }
    }
}

/// `'a'`, `'a' and 'b'`, `'a', 'b' and 'c'`.
fn quoted_names(names: &[String]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("'{n}'")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
    }
}

impl fmt::Display for BlockCause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BlockCause::Danger {
                class,
                rcid,
                cell_name,
                why,
            } => {
                if *rcid == 0 && cell_name.is_empty() {
                    // A feature known by neither record nor cell: its why alone.
                    return write!(f, "{why}");
                }
                write!(f, "{why} ({class}, RCID {rcid}")?;
                if !cell_name.is_empty() {
                    write!(f, " in {cell_name}")?;
                }
                f.write_str(")")
            }
            BlockCause::OutsideCoverage => f.write_str("outside the charts' coverage"),
            BlockCause::Clearance { metres, of } => write!(f, "within {metres} m of {of}"),
            BlockCause::KeepOut { name, clearance } => {
                if *clearance > 0.0 {
                    write!(f, "within {clearance} m of ")?;
                }
                write!(f, "keep-out zone '{name}'")
            }
            BlockCause::OutsideKeepIn { names, clearance } => {
                let zones = if names.len() == 1 { "zone" } else { "zones" };
                let names = quoted_names(names);
                if *clearance > 0.0 {
                    write!(
                        f,
                        "within {clearance} m of the edge of the keep-in {zones} {names}"
                    )
                } else {
                    write!(f, "outside the keep-in {zones} {names}")
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every sentence [`crate::dangers`] wrote as text before the causes were typed.
    #[test]
    fn danger_causes_read_as_the_sentences_of_the_table() {
        let cases = [
            (DangerCause::Always { what: "land" }, "land"),
            (
                DangerCause::Shallow {
                    what: "depth area",
                    attribute: AttributeCode::DRVAL1,
                    depth: 1.8,
                    safety_depth: 3.0,
                },
                "depth area DRVAL1 1.8 m < safety depth 3 m",
            ),
            (
                DangerCause::Shallow {
                    what: "obstruction",
                    attribute: AttributeCode::VALSOU,
                    depth: 0.5,
                    safety_depth: 2.25,
                },
                "obstruction VALSOU 0.5 m < safety depth 2.25 m",
            ),
            (
                DangerCause::Sounding {
                    what: "sounding",
                    depth: 2.9,
                    safety_depth: 3.0,
                },
                "sounding 2.9 m < safety depth 3 m",
            ),
            (
                DangerCause::UnknownDepth {
                    what: "dredged area",
                    attribute: AttributeCode::DRVAL1,
                },
                "dredged area of unknown depth (no DRVAL1)",
            ),
            (
                DangerCause::UnknownDepth {
                    what: "wreck",
                    attribute: AttributeCode::VALSOU,
                },
                "wreck of unknown depth (no VALSOU)",
            ),
            (
                DangerCause::AssumedDepth {
                    what: "wreck",
                    depth: 20.0,
                    safety_depth: 25.0,
                },
                "non-dangerous wreck of unknown depth, taken as 20 m < safety depth 25 m",
            ),
            (
                DangerCause::WaterLevel {
                    what: "rock",
                    watlev: 1,
                },
                "rock partly above water at high water (WATLEV 1)",
            ),
            (
                DangerCause::WaterLevel {
                    what: "wreck",
                    watlev: 2,
                },
                "wreck always dry (WATLEV 2)",
            ),
            (
                DangerCause::WaterLevel {
                    what: "obstruction",
                    watlev: 4,
                },
                "obstruction covers and uncovers (WATLEV 4)",
            ),
            (
                DangerCause::WaterLevel {
                    what: "rock",
                    watlev: 5,
                },
                "rock awash (WATLEV 5)",
            ),
            (
                DangerCause::Overhead {
                    what: "bridge",
                    attribute: AttributeCode::VERCLR,
                    clearance: 12.0,
                    air_draft: 15.0,
                },
                "bridge vertical clearance VERCLR 12 m < air draft 15 m",
            ),
            (
                DangerCause::UnknownClearance {
                    what: "overhead cable",
                    air_draft: 15.0,
                },
                "overhead cable of unknown vertical clearance",
            ),
            (
                DangerCause::Restricted {
                    what: "restricted area",
                    restrn: 7,
                },
                "restricted area: entry prohibited (RESTRN 7)",
            ),
            (
                DangerCause::Restricted {
                    what: "restricted area",
                    restrn: 8,
                },
                "restricted area: entry restricted (RESTRN 8)",
            ),
            (
                DangerCause::Restricted {
                    what: "restricted area",
                    restrn: 14,
                },
                "restricted area: area to be avoided (RESTRN 14)",
            ),
        ];
        for (cause, sentence) in cases {
            assert_eq!(cause.to_string(), sentence, "{cause:?}");
        }
    }

    #[test]
    fn block_causes_read_as_the_grids_sentences() {
        let land = |rcid: u32, cell: &str| BlockCause::Danger {
            class: ObjectClass::LNDARE,
            rcid,
            cell_name: cell.into(),
            why: DangerCause::Always { what: "land" },
        };
        assert_eq!(
            land(5213, "US4MD81M").to_string(),
            "land (LNDARE, RCID 5213 in US4MD81M)"
        );
        assert_eq!(land(5213, "").to_string(), "land (LNDARE, RCID 5213)");
        assert_eq!(land(0, "").to_string(), "land");
        assert_eq!(
            BlockCause::OutsideCoverage.to_string(),
            "outside the charts' coverage"
        );
        let near = |of: BlockCause| BlockCause::Clearance {
            metres: 12.5,
            of: Box::new(of),
        };
        assert_eq!(
            near(land(7, "US5MD1AA")).to_string(),
            "within 12.5 m of land (LNDARE, RCID 7 in US5MD1AA)"
        );
        assert_eq!(
            near(BlockCause::OutsideCoverage).to_string(),
            "within 12.5 m of outside the charts' coverage"
        );
        assert_eq!(
            near(near(BlockCause::OutsideCoverage)).origin(),
            &BlockCause::OutsideCoverage
        );
        assert_eq!(land(7, "").origin(), &land(7, ""));
    }

    #[test]
    fn zone_causes_read_as_places_an_endpoint_lies_in() {
        let out = |clearance| BlockCause::KeepOut {
            name: "exercise area".into(),
            clearance,
        };
        let lies = |c: &BlockCause| format!("lies {}{c}", c.preposition());
        assert_eq!(lies(&out(0.0)), "lies in keep-out zone 'exercise area'");
        assert_eq!(
            lies(&out(200.0)),
            "lies within 200 m of keep-out zone 'exercise area'"
        );
        let inside = |names: &[&str], clearance| BlockCause::OutsideKeepIn {
            names: names.iter().map(|n| n.to_string()).collect(),
            clearance,
        };
        assert_eq!(
            lies(&inside(&["survey box"], 0.0)),
            "lies outside the keep-in zone 'survey box'"
        );
        assert_eq!(
            lies(&inside(&["a", "b", "c"], 0.0)),
            "lies outside the keep-in zones 'a', 'b' and 'c'"
        );
        assert_eq!(
            lies(&inside(&["a", "b"], 50.0)),
            "lies within 50 m of the edge of the keep-in zones 'a' and 'b'"
        );
        let band = BlockCause::Clearance {
            metres: 30.0,
            of: Box::new(out(0.0)),
        };
        assert_eq!(
            lies(&band),
            "lies within 30 m of keep-out zone 'exercise area'"
        );
        assert_eq!(band.origin(), &out(0.0));
    }
}
