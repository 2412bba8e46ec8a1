//! Where the vessel may go and at what price: the area policy, [`AREA_POLICY`] and
//! [`RESTRN_POLICY`], beside the danger table of [`dangers`](crate::dangers).
//!
//! The danger table says where the vessel cannot be (land, shoals, low bridges). The area
//! policy says what the chart's areas of special conditions ([`areas`](crate::areas)) mean for
//! a route: some are kept out of, some cost more to cross, some may be preferred. The defaults
//! are what a prudent operator of an unmanned vessel chooses; every row can be overridden per
//! class and per RESTRN value ([`AreaPolicy::avoid`], [`AreaPolicy::allow`],
//! [`AreaPolicy::prefer`]; `plan --avoid CLASS,RESTRN=8 --allow MIPARE --prefer FAIRWY`).
//!
//! | class or value | default | why |
//! |---|---|---|
//! | RESTRN 7 (entry prohibited), 14 (area to be avoided), on **every** class | blocked | the chart says not to enter |
//! | MARCUL | blocked | a marine farm: nets, lines and cages in the water |
//! | PRDARE, OFSPLF (areas) | blocked | an offshore production area: platforms, moorings and safety zones (an OFSPLF of any primitive is a danger already) |
//! | TSEZNE | blocked | a traffic separation zone is not entered except to cross, in an emergency or to fish (COLREG Rule 10 e) |
//! | TSELNE | blocked | a traffic separation line is not crossed except when crossing the scheme |
//! | RESTRN 8 (entry restricted) | cost × 3 | entry is restricted: permission or conditions apply |
//! | MIPARE | cost × 2 | a military practice area: firing and exercises |
//! | ISTZNE | cost × 2 | an inshore traffic zone is not for through traffic (Rule 10 d) |
//! | CTNARE | cost × 1.5 | a caution area |
//! | ACHARE, ACHBRT | cost × 1.5 | ships at anchor and manoeuvring to anchor |
//! | PRCARE, TSSCRS | cost × 1.5 | traffic from several directions meets |
//! | DMPGRD | cost × 1.5 | depths may be less than charted |
//! | SPLARE | cost × 1.5 | seaplanes landing and taking off |
//! | SUBTLN | cost × 1.5 | submarines may be exercising dived |
//! | CBLARE, PIPARE | cost × 1.2 | do not anchor or trawl: a vessel in trouble there cannot |
//! | FAIRWY, RECTRC, RCRTCL, RCTLPT, DWRTPT, DWRTCL, TWRTPT | cost × 0.9 **when preferred** (off by default) | the charted way to go |
//!
//! A feature's action is the strongest of its class's row and the rows of each RESTRN value it
//! carries: blocked before any factor, then the largest factor above 1, then a preferred
//! factor below 1. So `--allow ACHARE` lets the route through anchorages, but not through one
//! whose RESTRN is 7: allow that value too (`--allow RESTRN=7`) to go there. A blocked feature
//! is a danger of the grid, after every row of the danger table and with a
//! [`DangerCause::Restricted`] or [`DangerCause::Area`] naming why; a costlier or preferred one
//! multiplies the cost of moves into the cells its square touches (lines and areas; see
//! [`costs`](crate::costs) for how factors combine with the safety weights). A cell where
//! several areas apply takes the largest factor above 1, else the smallest below 1.
//!
//! Traffic lanes (TSSLPT) and roundabouts (TSSRON) are not in this table: their rule is a
//! direction, not a price ([`costs::lane_factor`](crate::costs::lane_factor)).

use std::fmt;
use std::str::FromStr;

use encroute_s57::{catalogue, AttributeCode, Feature, ObjectClass, Primitive};

use crate::areas::{area_rule, class, Restriction};
use crate::cause::DangerCause;

/// What the policy does with an area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AreaAction {
    /// The vessel keeps out: the area is a danger.
    Block,
    /// Moves into the area cost this many times more (1 = as open water; below 1 = preferred).
    Factor(f32),
}

/// One row of [`AREA_POLICY`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolicyRow {
    /// The object class.
    pub class: ObjectClass,
    /// What the policy does by default.
    pub default: AreaAction,
    /// The factor when the caller prefers the class ([`AreaPolicy::prefer`]), for the
    /// charted routes.
    pub preferred: Option<f32>,
    /// Why, one phrase.
    pub why: &'static str,
}

const fn row(class: ObjectClass, default: AreaAction, why: &'static str) -> PolicyRow {
    PolicyRow {
        class,
        default,
        preferred: None,
        why,
    }
}

const fn route(class: ObjectClass) -> PolicyRow {
    PolicyRow {
        class,
        default: AreaAction::Factor(1.0),
        preferred: Some(PREFERRED_FACTOR),
        why: "the charted way to go",
    }
}

/// The factor of a preferred charted route (fairway, recommended track, deep-water route).
pub const PREFERRED_FACTOR: f32 = 0.9;

use AreaAction::{Block, Factor};

/// The policy of each class (see the [module](self) for the table and its reasons).
pub const AREA_POLICY: &[PolicyRow] = &[
    row(class::MARCUL, Block, "nets, lines and cages in the water"),
    row(class::PRDARE, Block, "platforms, moorings and safety zones"),
    row(ObjectClass::OFSPLF, Block, "a platform and its safety zone"),
    row(
        class::TSEZNE,
        Block,
        "not to be entered except to cross the scheme (COLREG Rule 10 e)",
    ),
    row(
        class::TSELNE,
        Block,
        "not to be crossed except when crossing the scheme (COLREG Rule 10 e)",
    ),
    row(class::MIPARE, Factor(2.0), "firing and exercises"),
    row(
        ObjectClass::ISTZNE,
        Factor(2.0),
        "not for through traffic (COLREG Rule 10 d)",
    ),
    row(ObjectClass::CTNARE, Factor(1.5), "navigate with caution"),
    row(class::ACHARE, Factor(1.5), "ships at anchor"),
    row(class::ACHBRT, Factor(1.5), "ships at anchor"),
    row(
        ObjectClass::PRCARE,
        Factor(1.5),
        "traffic from several directions meets",
    ),
    row(
        class::TSSCRS,
        Factor(1.5),
        "traffic from several directions meets",
    ),
    row(
        class::DMPGRD,
        Factor(1.5),
        "depths may be less than charted",
    ),
    row(
        class::SPLARE,
        Factor(1.5),
        "seaplanes landing and taking off",
    ),
    row(
        class::SUBTLN,
        Factor(1.5),
        "submarines may be exercising dived",
    ),
    row(class::CBLARE, Factor(1.2), "do not anchor or trawl"),
    row(class::PIPARE, Factor(1.2), "do not anchor or trawl"),
    route(ObjectClass::FAIRWY),
    route(class::RECTRC),
    route(class::RCRTCL),
    route(class::RCTLPT),
    route(ObjectClass::DWRTPT),
    route(ObjectClass::DWRTCL),
    route(class::TWRTPT),
];

/// The policy of RESTRN values, on whatever class carries them: value, default, why.
pub const RESTRN_POLICY: &[(u32, AreaAction)] = &[(7, Block), (14, Block), (8, Factor(3.0))];

/// What a policy override names: a class, or a RESTRN value on any class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AreaSelector {
    /// Every feature of this class.
    Class(ObjectClass),
    /// Every feature carrying this RESTRN value.
    Restrn(u32),
}

impl FromStr for AreaSelector {
    type Err = PolicyError;

    /// `MARCUL` (a class acronym of the S-57 catalogue, any case) or `RESTRN=8`.
    fn from_str(s: &str) -> Result<Self, PolicyError> {
        let t = s.trim();
        let upper = t.to_ascii_uppercase();
        if let Some(v) = upper.strip_prefix("RESTRN=") {
            return match v.trim().parse::<u32>() {
                Ok(n) if Restriction(n).name().is_some() => Ok(Self::Restrn(n)),
                _ => Err(PolicyError::UnknownRestriction(t.to_string())),
            };
        }
        catalogue::object_class_by_acronym(&upper)
            .map(|d| Self::Class(ObjectClass(d.code)))
            .ok_or_else(|| PolicyError::UnknownClass(t.to_string()))
    }
}

impl fmt::Display for AreaSelector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Class(c) => f.write_str(&class_label(*c)),
            Self::Restrn(v) => write!(f, "RESTRN={v}"),
        }
    }
}

/// Why an override cannot be made.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum PolicyError {
    /// Not an object class acronym of the S-57 catalogue.
    UnknownClass(String),
    /// `RESTRN=` with a value that is not a RESTRN value.
    UnknownRestriction(String),
    /// `prefer` on a class that has no preferred factor.
    NotPreferable(ObjectClass),
}

impl fmt::Display for PolicyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownClass(s) => write!(
                f,
                "'{s}' is not an S-57 object class (give an acronym such as MARCUL, or RESTRN=7)"
            ),
            Self::UnknownRestriction(s) => write!(
                f,
                "'{s}' is not a RESTRN value of S-57 (1 to 27, e.g. RESTRN=7 entry prohibited)"
            ),
            Self::NotPreferable(c) => write!(
                f,
                "{} cannot be preferred: only the charted routes can ({})",
                class_label(*c),
                preferable().collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

impl std::error::Error for PolicyError {}

/// The acronyms of the classes that can be preferred.
pub fn preferable() -> impl Iterator<Item = String> {
    AREA_POLICY
        .iter()
        .filter(|r| r.preferred.is_some())
        .map(|r| class_label(r.class))
}

/// A class's acronym, or its code when the catalogue does not know it.
fn class_label(c: ObjectClass) -> String {
    catalogue::object_class(c).map_or_else(|| format!("class {}", c.0), |d| d.acronym.to_string())
}

/// The vessel's area policy: the defaults of [`AREA_POLICY`] and [`RESTRN_POLICY`] with the
/// caller's overrides (the last override of a selector wins).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AreaPolicy {
    overrides: Vec<(AreaSelector, AreaAction)>,
    /// No area rule at all ([`AreaPolicy::off`]).
    off: bool,
}

impl fmt::Display for AreaPolicy {
    /// `"the defaults"`, or the overrides: `"avoid MARCUL, allow RESTRN=7, prefer FAIRWY"`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.off {
            return f.write_str("off");
        }
        if self.overrides.is_empty() {
            return f.write_str("the defaults");
        }
        for (i, (sel, action)) in self.overrides.iter().enumerate() {
            let how = match action {
                Block => "avoid".to_string(),
                Factor(x) if *x == 1.0 => "allow".to_string(),
                Factor(x) if *x < 1.0 => "prefer".to_string(),
                Factor(x) => format!("cost ×{x}"),
            };
            write!(f, "{}{how} {sel}", if i > 0 { ", " } else { "" })?;
        }
        Ok(())
    }
}

/// What the policy decides for one feature.
#[derive(Debug, Clone, PartialEq)]
pub enum Decision {
    /// A danger, for this reason.
    Block(DangerCause),
    /// Moves into it cost this factor more (never 1).
    Factor(f32),
}

impl AreaPolicy {
    /// The defaults, no override.
    pub fn new() -> Self {
        Self::default()
    }

    /// No area rule at all: no area blocks and none is priced (the paper's setting, where only
    /// the danger table decides).
    pub fn off() -> Self {
        Self {
            overrides: Vec::new(),
            off: true,
        }
    }

    /// Keeps out of what `sel` names.
    pub fn avoid(self, sel: AreaSelector) -> Self {
        self.with(sel, Block)
    }

    /// Lets the vessel through what `sel` names as through open water (factor 1).
    pub fn allow(self, sel: AreaSelector) -> Self {
        self.with(sel, Factor(1.0))
    }

    /// Prefers a charted route class (its factor below 1, [`PolicyRow::preferred`]).
    ///
    /// # Errors
    /// [`PolicyError::NotPreferable`] for a class without a preferred factor.
    pub fn prefer(self, class: ObjectClass) -> Result<Self, PolicyError> {
        let factor = AREA_POLICY
            .iter()
            .find(|r| r.class == class)
            .and_then(|r| r.preferred)
            .ok_or(PolicyError::NotPreferable(class))?;
        Ok(self.with(AreaSelector::Class(class), Factor(factor)))
    }

    /// Prefers every charted route class.
    pub fn prefer_routes(self) -> Self {
        AREA_POLICY
            .iter()
            .filter_map(|r| r.preferred.map(|p| (r.class, p)))
            .fold(self, |p, (c, f)| p.with(AreaSelector::Class(c), Factor(f)))
    }

    /// The policy with one more override.
    pub fn with(mut self, sel: AreaSelector, action: AreaAction) -> Self {
        self.overrides.retain(|(s, _)| *s != sel);
        self.overrides.push((sel, action));
        self
    }

    /// The caller's overrides, in the order made.
    pub fn overrides(&self) -> &[(AreaSelector, AreaAction)] {
        &self.overrides
    }

    /// What the policy does with what `sel` names (its override, else its default), `None`
    /// when nothing is said about it.
    pub fn action(&self, sel: AreaSelector) -> Option<AreaAction> {
        if let Some((_, a)) = self.overrides.iter().rev().find(|(s, _)| *s == sel) {
            return Some(*a);
        }
        match sel {
            AreaSelector::Class(c) => AREA_POLICY.iter().find(|r| r.class == c).map(|r| r.default),
            AreaSelector::Restrn(v) => RESTRN_POLICY.iter().find(|r| r.0 == v).map(|r| r.1),
        }
    }

    /// What the policy decides for `f`: the strongest of its class's action and those of its
    /// RESTRN values; `None` when it is as open water.
    pub fn decide(&self, f: &Feature) -> Option<Decision> {
        if self.off {
            return None;
        }
        let restrn = f.attr_list(AttributeCode::RESTRN);
        let mut blocked: Option<DangerCause> = None;
        let mut factors: Vec<f32> = Vec::new();
        let what = area_name(f.objl);
        for &v in &restrn {
            match self.action(AreaSelector::Restrn(v)) {
                Some(Block) if blocked.is_none() => {
                    blocked = Some(DangerCause::Restricted { what, restrn: v });
                }
                Some(Factor(x)) => factors.push(x),
                _ => {}
            }
        }
        match self.action(AreaSelector::Class(f.objl)) {
            Some(Block) if blocked.is_none() => blocked = Some(self.class_cause(f.objl)),
            Some(Factor(x)) => factors.push(x),
            _ => {}
        }
        if let Some(why) = blocked {
            return Some(Decision::Block(why));
        }
        combine(&factors).map(Decision::Factor)
    }

    fn class_cause(&self, c: ObjectClass) -> DangerCause {
        let overridden = self
            .overrides
            .iter()
            .any(|(s, _)| *s == AreaSelector::Class(c));
        area_cause(c, overridden)
    }
}

/// Why the policy blocks a feature of class `c`: its row's reason, or "avoided on request"
/// when the caller asked (`by_request`) or the class has no row.
pub fn area_cause(c: ObjectClass, by_request: bool) -> DangerCause {
    let why = match AREA_POLICY.iter().find(|r| r.class == c) {
        Some(r) if !by_request => r.why,
        _ => AVOIDED_ON_REQUEST,
    };
    DangerCause::Area {
        what: area_name(c),
        why,
    }
}

/// The reason of an area the caller avoided ([`AreaPolicy::avoid`]).
pub const AVOIDED_ON_REQUEST: &str = "avoided on request";

/// The factor of a cell where areas of these factors apply: the largest above 1, else the
/// smallest below 1; `None` when all are 1 (or none).
pub fn combine(factors: &[f32]) -> Option<f32> {
    let dear = factors
        .iter()
        .copied()
        .filter(|&x| x > 1.0)
        .fold(None, |m: Option<f32>, x| Some(m.map_or(x, |m| m.max(x))));
    let cheap = || {
        factors
            .iter()
            .copied()
            .filter(|&x| x < 1.0)
            .fold(None, |m: Option<f32>, x| Some(m.map_or(x, |m| m.min(x))))
    };
    dear.or_else(cheap)
}

/// Whether the policy's factor applies to this primitive: lines and areas (a point has no
/// extent to cross).
pub fn priced(prim: Primitive) -> bool {
    matches!(prim, Primitive::Line | Primitive::Area)
}

/// A class's name in a mariner's words: the special-area table's, else the catalogue's.
pub fn area_name(c: ObjectClass) -> &'static str {
    area_rule(c)
        .map(|r| r.what)
        .or_else(|| catalogue::object_class(c).map(|d| d.name))
        .unwrap_or("area")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dangers::tests::{feature, with};
    use encroute_s57::{AttrValue, Geometry};

    fn area(objl: ObjectClass, restrn: &[u32]) -> Feature {
        let f = feature(objl, 1, Geometry::None);
        if restrn.is_empty() {
            return f;
        }
        with(f, AttributeCode::RESTRN, AttrValue::List(restrn.to_vec()))
    }

    #[test]
    fn the_defaults_block_prohibited_and_avoided_areas_on_every_class() {
        let p = AreaPolicy::new();
        let cable = area(class::CBLARE, &[7]);
        assert_eq!(
            p.decide(&cable),
            Some(Decision::Block(DangerCause::Restricted {
                what: "cable area",
                restrn: 7
            }))
        );
        assert!(matches!(
            p.decide(&area(ObjectClass::DRGARE, &[14])),
            Some(Decision::Block(_))
        ));
        assert!(matches!(
            p.decide(&area(class::MARCUL, &[])),
            Some(Decision::Block(_))
        ));
        assert_eq!(
            p.decide(&area(class::CBLARE, &[])),
            Some(Decision::Factor(1.2))
        );
        // Entry restricted on a military practice area: the dearer of 3 and 2.
        assert_eq!(
            p.decide(&area(class::MIPARE, &[8])),
            Some(Decision::Factor(3.0))
        );
        assert_eq!(p.decide(&area(ObjectClass::RESARE, &[1, 2])), None);
        assert_eq!(p.decide(&area(ObjectClass::FAIRWY, &[])), None);
    }

    #[test]
    fn overrides_change_a_class_or_a_value() {
        let p = AreaPolicy::new()
            .allow("MARCUL".parse().unwrap())
            .avoid("restrn=8".parse().unwrap())
            .prefer(ObjectClass::FAIRWY)
            .unwrap();
        assert_eq!(p.decide(&area(class::MARCUL, &[])), None);
        // Allowing the class leaves a blocking RESTRN in force.
        assert!(matches!(
            p.decide(&area(class::MARCUL, &[7])),
            Some(Decision::Block(_))
        ));
        assert!(matches!(
            p.decide(&area(ObjectClass::RESARE, &[8])),
            Some(Decision::Block(DangerCause::Restricted { restrn: 8, .. }))
        ));
        assert_eq!(
            p.decide(&area(ObjectClass::FAIRWY, &[])),
            Some(Decision::Factor(0.9))
        );
        let fairway_anchorage = combine(&[0.9, 1.5]);
        assert_eq!(fairway_anchorage, Some(1.5));
        let avoided = AreaPolicy::new().avoid(AreaSelector::Class(class::CBLARE));
        assert_eq!(
            avoided.decide(&area(class::CBLARE, &[])).map(|d| match d {
                Decision::Block(c) => c.to_string(),
                Decision::Factor(_) => String::new(),
            }),
            Some("cable area: avoided on request".to_string())
        );
    }

    #[test]
    fn bad_overrides_are_named() {
        let e = "MARCULX".parse::<AreaSelector>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "'MARCULX' is not an S-57 object class (give an acronym such as MARCUL, or RESTRN=7)"
        );
        assert!("RESTRN=99".parse::<AreaSelector>().is_err());
        let e = AreaPolicy::new().prefer(class::MARCUL).unwrap_err();
        assert!(
            e.to_string().starts_with("MARCUL cannot be preferred"),
            "{e}"
        );
    }

    #[test]
    fn every_policy_class_is_in_the_catalogue_and_listed_once() {
        for (i, r) in AREA_POLICY.iter().enumerate() {
            assert!(catalogue::object_class(r.class).is_some(), "{:?}", r.class);
            assert!(
                AREA_POLICY[..i].iter().all(|o| o.class != r.class),
                "{:?}",
                r.class
            );
        }
    }
}
