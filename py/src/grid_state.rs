//! The block reasons of a pickled `Grid`: typed tuples (version 3), and the sentences of
//! version 2 read back into the same typed causes.

use encroute::grid::dangers::Test;
use encroute::grid::policy::{area_cause, area_name, AVOIDED_ON_REQUEST};
use encroute::grid::zoc::ZocLevel;
use encroute::grid::{BlockCause, DangerCause, DangerRule, DANGER_TABLE};
use encroute::s57::{AttributeCode, ObjectClass};

use crate::Error;

/// One reason as pickled since version 3: the hazard clearances around it (outermost first,
/// metres), its kind (`"outside"` or the kind of danger, see [`danger_state`]), the danger's
/// class, RCID and cell name (0, 0, `""` for `"outside"`), and the numbers its kind compares.
pub(crate) type ReasonState = (Vec<f64>, String, u16, u32, String, Vec<f64>);

/// Between the names of the keep-in zones of one pickled reason (ASCII unit separator).
const NAME_SEP: &str = "\u{1f}";

/// One reason as pickled by version 2: class, RCID, cell name and the sentence.
pub(crate) type SentenceState = (u16, u32, String, String);

/// The pickled form of a reason.
pub(crate) fn reason_state(cause: &BlockCause) -> Result<ReasonState, Error> {
    let mut within = Vec::new();
    let mut c = cause;
    while let BlockCause::Clearance { metres, of } = c {
        within.push(*metres);
        c = of;
    }
    match c {
        BlockCause::OutsideCoverage => Ok((within, "outside".into(), 0, 0, String::new(), vec![])),
        // A zone: its name (the keep-in zones' names joined by NAME_SEP) where a danger's
        // cell name goes, and its clearance.
        BlockCause::KeepOut { name, clearance } => Ok((
            within,
            "keep-out".into(),
            0,
            0,
            name.clone(),
            vec![*clearance],
        )),
        BlockCause::OutsideKeepIn { names, clearance } => Ok((
            within,
            "keep-in".into(),
            0,
            0,
            names.join(NAME_SEP),
            vec![*clearance],
        )),
        BlockCause::Danger {
            class,
            rcid,
            cell_name,
            why,
        } => {
            let (kind, values) = danger_state(why).ok_or_else(|| unpicklable(cause))?;
            Ok((
                within,
                kind.into(),
                class.0,
                *rcid,
                cell_name.clone(),
                values,
            ))
        }
        _ => Err(unpicklable(cause)),
    }
}

fn unpicklable(cause: &BlockCause) -> Error {
    Error::Option(format!(
        "the block reason \"{cause}\" is of a kind this encroute cannot pickle"
    ))
}

/// The kind of a danger's cause and the numbers it compares (attribute codes as numbers).
fn danger_state(why: &DangerCause) -> Option<(&'static str, Vec<f64>)> {
    let code = |a: AttributeCode| f64::from(a.0);
    Some(match *why {
        DangerCause::Always { .. } => ("always", vec![]),
        DangerCause::Shallow {
            attribute,
            depth,
            safety_depth,
            ..
        } => ("shallow", vec![code(attribute), depth, safety_depth]),
        DangerCause::Sounding {
            depth,
            safety_depth,
            ..
        } => ("sounding", vec![depth, safety_depth]),
        DangerCause::UnknownDepth { attribute, .. } => ("unknown-depth", vec![code(attribute)]),
        DangerCause::AssumedDepth {
            depth,
            safety_depth,
            ..
        } => ("assumed-depth", vec![depth, safety_depth]),
        DangerCause::WaterLevel { watlev, .. } => ("water-level", vec![f64::from(watlev)]),
        DangerCause::Overhead {
            attribute,
            clearance,
            air_draft,
            ..
        } => ("overhead", vec![code(attribute), clearance, air_draft]),
        DangerCause::UnknownClearance { air_draft, .. } => ("unknown-clearance", vec![air_draft]),
        DangerCause::Restricted { restrn, .. } => ("restricted", vec![f64::from(restrn)]),
        DangerCause::Uncertain {
            attribute,
            depth,
            zoc,
            uncertainty,
            safety_depth,
            ..
        } => (
            "uncertain",
            vec![
                attribute.map_or(-1.0, code),
                depth,
                f64::from(zoc as u8),
                uncertainty,
                safety_depth,
            ],
        ),
        DangerCause::Area { why, .. } => {
            ("area", vec![f64::from(u8::from(why == AVOIDED_ON_REQUEST))])
        }
        _ => return None,
    })
}

/// The row of the danger table for a class.
fn rule_of(class: ObjectClass) -> Option<&'static DangerRule> {
    DANGER_TABLE.iter().find(|r| r.class == class)
}

/// A whole number in `0..=max` held as a float.
fn whole(x: f64, max: u32) -> Option<u32> {
    (x.fract() == 0.0 && (0.0..=f64::from(max)).contains(&x)).then_some(x as u32)
}

/// A reason from its pickled form.
pub(crate) fn reason_from_state(state: ReasonState) -> Result<BlockCause, Error> {
    let (within, kind, class, rcid, cell_name, values) = state;
    let bad = || {
        Error::Option(format!(
            "not a pickled encroute.Grid reason: kind {kind:?} of class {class} with values {values:?}"
        ))
    };
    let mut cause = if kind == "outside" {
        BlockCause::OutsideCoverage
    } else if let ("keep-out" | "keep-in", &[clearance]) = (kind.as_str(), values.as_slice()) {
        if kind == "keep-out" {
            BlockCause::KeepOut {
                name: cell_name,
                clearance,
            }
        } else {
            BlockCause::OutsideKeepIn {
                names: cell_name.split(NAME_SEP).map(str::to_owned).collect(),
                clearance,
            }
        }
    } else {
        let class = ObjectClass(class);
        let what = rule_of(class).map_or_else(|| area_name(class), |r| r.what);
        let attribute = |x: f64| whole(x, u32::from(u16::MAX)).map(|a| AttributeCode(a as u16));
        let why = match (kind.as_str(), values.as_slice()) {
            ("always", []) => Some(DangerCause::Always { what }),
            ("shallow", &[a, depth, safety_depth]) => {
                attribute(a).map(|attribute| DangerCause::Shallow {
                    what,
                    attribute,
                    depth,
                    safety_depth,
                })
            }
            ("sounding", &[depth, safety_depth]) => Some(DangerCause::Sounding {
                what,
                depth,
                safety_depth,
            }),
            ("unknown-depth", &[a]) => {
                attribute(a).map(|attribute| DangerCause::UnknownDepth { what, attribute })
            }
            ("assumed-depth", &[depth, safety_depth]) => Some(DangerCause::AssumedDepth {
                what,
                depth,
                safety_depth,
            }),
            ("water-level", &[w]) => {
                whole(w, u32::MAX).map(|watlev| DangerCause::WaterLevel { what, watlev })
            }
            ("overhead", &[a, clearance, air_draft]) => {
                attribute(a).map(|attribute| DangerCause::Overhead {
                    what,
                    attribute,
                    clearance,
                    air_draft,
                })
            }
            ("unknown-clearance", &[air_draft]) => {
                Some(DangerCause::UnknownClearance { what, air_draft })
            }
            ("restricted", &[r]) => whole(r, u32::MAX).map(|restrn| DangerCause::Restricted {
                what: area_name(class),
                restrn,
            }),
            ("uncertain", &[a, depth, level, uncertainty, safety_depth]) => {
                let attribute = if a == -1.0 {
                    Some(None)
                } else {
                    attribute(a).map(Some)
                };
                let zoc = whole(level, 4).and_then(|l| ZocLevel::of_level(l as u8));
                attribute
                    .zip(zoc)
                    .map(|(attribute, zoc)| DangerCause::Uncertain {
                        what,
                        attribute,
                        depth,
                        zoc,
                        uncertainty,
                        safety_depth,
                    })
            }
            ("area", &[by_request]) => whole(by_request, 1).map(|b| area_cause(class, b == 1)),
            _ => None,
        }
        .ok_or_else(bad)?;
        BlockCause::Danger {
            class,
            rcid,
            cell_name,
            why,
        }
    };
    for metres in within.into_iter().rev() {
        cause = BlockCause::Clearance {
            metres,
            of: Box::new(cause),
        };
    }
    Ok(cause)
}

/// A reason pickled by version 2 as a sentence, read back into its typed cause. The sentence
/// of an overhead feature of unknown clearance does not give the air draft: it is the
/// pickled vessel's (`air_draft`).
pub(crate) fn reason_from_sentence(
    state: SentenceState,
    air_draft: Option<f64>,
) -> Result<BlockCause, Error> {
    let (class, rcid, cell_name, why) = state;
    sentence_cause(ObjectClass(class), rcid, &cell_name, &why, air_draft).ok_or_else(|| {
        Error::Option(format!(
            "the reason {why:?} of a version 2 pickled encroute.Grid is not one this encroute \
             knows"
        ))
    })
}

fn sentence_cause(
    class: ObjectClass,
    rcid: u32,
    cell_name: &str,
    why: &str,
    air_draft: Option<f64>,
) -> Option<BlockCause> {
    if let Some(rest) = why.strip_prefix("within ") {
        let (metres, of) = rest.split_once(" m of ")?;
        let of = sentence_cause(class, rcid, cell_name, of, air_draft)?;
        return Some(BlockCause::Clearance {
            metres: metres.parse().ok()?,
            of: Box::new(of),
        });
    }
    if why == "outside the charts' coverage" && rcid == 0 && cell_name.is_empty() {
        return Some(BlockCause::OutsideCoverage);
    }
    let why = match rule_of(class) {
        Some(rule) => danger_cause(rule, why, air_draft)?,
        None => restricted_cause(class, why)?,
    };
    Some(BlockCause::Danger {
        class,
        rcid,
        cell_name: cell_name.to_owned(),
        why,
    })
}

/// The cause a rule's sentence states; `None` unless the cause prints as that sentence.
fn danger_cause(rule: &DangerRule, why: &str, air_draft: Option<f64>) -> Option<DangerCause> {
    let what = rule.what;
    let num = |s: &str| s.parse::<f64>().ok();
    let attribute = AttributeCode::from_acronym;
    // "{a} m < {label} {b} m"
    let compare = |s: &str, label: &str| -> Option<(f64, f64)> {
        let (a, b) = s.split_once(" m < ")?;
        let b = b
            .strip_prefix(label)?
            .strip_prefix(' ')?
            .strip_suffix(" m")?;
        Some((num(a)?, num(b)?))
    };
    let after_what = why.strip_prefix(what);
    let rest = after_what.and_then(|r| r.strip_prefix(' '));
    let cause = match rule.test {
        Test::Always => Some(DangerCause::Always { what }),
        Test::Soundings => {
            let (depth, safety_depth) = compare(rest?, "safety depth")?;
            Some(DangerCause::Sounding {
                what,
                depth,
                safety_depth,
            })
        }
        Test::DepthRange | Test::ValueOfSounding => {
            if let Some(r) = why.strip_prefix("non-dangerous ") {
                let r = r
                    .strip_prefix(what)?
                    .strip_prefix(" of unknown depth, taken as ")?;
                let (depth, safety_depth) = compare(r, "safety depth")?;
                Some(DangerCause::AssumedDepth {
                    what,
                    depth,
                    safety_depth,
                })
            } else if let Some(a) = rest?.strip_prefix("of unknown depth (no ") {
                let attribute = attribute(a.strip_suffix(')')?)?;
                Some(DangerCause::UnknownDepth { what, attribute })
            } else if let Some((_, w)) = rest?.rsplit_once(" (WATLEV ") {
                let watlev = w.strip_suffix(')')?.parse().ok()?;
                Some(DangerCause::WaterLevel { what, watlev })
            } else {
                let (a, r) = rest?.split_once(' ')?;
                let (depth, safety_depth) = compare(r, "safety depth")?;
                Some(DangerCause::Shallow {
                    what,
                    attribute: attribute(a)?,
                    depth,
                    safety_depth,
                })
            }
        }
        Test::Overhead => {
            if rest? == "of unknown vertical clearance" {
                Some(DangerCause::UnknownClearance {
                    what,
                    air_draft: air_draft?,
                })
            } else {
                let r = rest?.strip_prefix("vertical clearance ")?;
                let (a, r) = r.split_once(' ')?;
                let (clearance, air_draft) = compare(r, "air draft")?;
                Some(DangerCause::Overhead {
                    what,
                    attribute: attribute(a)?,
                    clearance,
                    air_draft,
                })
            }
        }
    }?;
    (cause.to_string() == why).then_some(cause)
}

/// The cause of a version 2 restricted area's sentence
/// ("restricted area: entry prohibited (RESTRN 7)"); `None` unless it prints as that sentence.
fn restricted_cause(class: ObjectClass, why: &str) -> Option<DangerCause> {
    let what = area_name(class);
    let r = why
        .strip_prefix(what)?
        .strip_prefix(": ")?
        .strip_suffix(')')?;
    let (_, restrn) = r.rsplit_once(" (RESTRN ")?;
    let cause = DangerCause::Restricted {
        what,
        restrn: restrn.parse().ok()?,
    };
    (cause.to_string() == why).then_some(cause)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kind of reason, with the sentence version 2 pickled for it.
    fn every_kind() -> Vec<(BlockCause, &'static str)> {
        let danger = |class: ObjectClass, why: DangerCause| BlockCause::Danger {
            class,
            rcid: 41,
            cell_name: "US5MD1AA".into(),
            why,
        };
        let land = danger(ObjectClass::LNDARE, DangerCause::Always { what: "land" });
        vec![
            (land.clone(), "land"),
            (
                danger(
                    ObjectClass::DEPARE,
                    DangerCause::Shallow {
                        what: "depth area",
                        attribute: AttributeCode::DRVAL1,
                        depth: 1.8,
                        safety_depth: 3.0,
                    },
                ),
                "depth area DRVAL1 1.8 m < safety depth 3 m",
            ),
            (
                danger(
                    ObjectClass::SOUNDG,
                    DangerCause::Sounding {
                        what: "sounding",
                        depth: 2.9,
                        safety_depth: 3.0,
                    },
                ),
                "sounding 2.9 m < safety depth 3 m",
            ),
            (
                danger(
                    ObjectClass::OBSTRN,
                    DangerCause::UnknownDepth {
                        what: "obstruction",
                        attribute: AttributeCode::VALSOU,
                    },
                ),
                "obstruction of unknown depth (no VALSOU)",
            ),
            (
                danger(
                    ObjectClass::WRECKS,
                    DangerCause::AssumedDepth {
                        what: "wreck",
                        depth: 20.0,
                        safety_depth: 25.0,
                    },
                ),
                "non-dangerous wreck of unknown depth, taken as 20 m < safety depth 25 m",
            ),
            (
                danger(
                    ObjectClass::UWTROC,
                    DangerCause::WaterLevel {
                        what: "rock",
                        watlev: 4,
                    },
                ),
                "rock covers and uncovers (WATLEV 4)",
            ),
            (
                danger(
                    ObjectClass::BRIDGE,
                    DangerCause::Overhead {
                        what: "bridge",
                        attribute: AttributeCode::VERCCL,
                        clearance: 12.5,
                        air_draft: 15.0,
                    },
                ),
                "bridge vertical clearance VERCCL 12.5 m < air draft 15 m",
            ),
            (
                danger(
                    ObjectClass::CBLOHD,
                    DangerCause::UnknownClearance {
                        what: "overhead cable",
                        air_draft: 15.0,
                    },
                ),
                "overhead cable of unknown vertical clearance",
            ),
            (
                danger(
                    ObjectClass::RESARE,
                    DangerCause::Restricted {
                        what: "restricted area",
                        restrn: 14,
                    },
                ),
                "restricted area: area to be avoided (RESTRN 14)",
            ),
            (BlockCause::OutsideCoverage, "outside the charts' coverage"),
            (
                BlockCause::Clearance {
                    metres: 37.5,
                    of: Box::new(land),
                },
                "within 37.5 m of land",
            ),
            (
                BlockCause::Clearance {
                    metres: 50.0,
                    of: Box::new(BlockCause::OutsideCoverage),
                },
                "within 50 m of outside the charts' coverage",
            ),
        ]
    }

    #[test]
    fn every_kind_of_reason_round_trips() {
        for (cause, _) in every_kind() {
            let state = reason_state(&cause).unwrap();
            assert_eq!(reason_from_state(state).unwrap(), cause);
        }
    }

    #[test]
    fn version_2_sentences_read_back_as_typed_causes() {
        for (cause, sentence) in every_kind() {
            let (class, rcid, cell) = match cause.origin() {
                BlockCause::Danger {
                    class,
                    rcid,
                    cell_name,
                    ..
                } => (class.0, *rcid, cell_name.clone()),
                // Version 2 wrote the coverage reason as M_COVR, RCID 0, no cell.
                _ => (ObjectClass::M_COVR.0, 0, String::new()),
            };
            let back =
                reason_from_sentence((class, rcid, cell, sentence.into()), Some(15.0)).unwrap();
            assert_eq!(back, cause, "{sentence}");
        }
        let unknown = (ObjectClass::LNDARE.0, 1, String::new(), "lava".to_string());
        assert!(reason_from_sentence(unknown, None).is_err());
        let no_air_draft = (
            ObjectClass::CBLOHD.0,
            1,
            String::new(),
            "overhead cable of unknown vertical clearance".to_string(),
        );
        assert!(reason_from_sentence(no_air_draft, None).is_err());
    }
}
