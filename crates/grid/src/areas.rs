//! Areas for which special conditions exist (IEC 61174's route check, IMO's ECDIS performance
//! standard): which chart features they are, and what each means to a mariner —
//! [`AREA_TABLE`], the one place that says it, beside the danger table of [`dangers`](crate::dangers).
//!
//! A danger is where the vessel must not be; a special area is where it may be, but under a rule
//! the mariner has to know: a traffic lane to follow in its direction, a restricted area where
//! anchoring is prohibited, a military practice area where entry is restricted, a cable area.
//! [`special_area`] describes one feature of a class of the table, [`special_areas`] every such
//! feature of a chart. Every class code, attribute code and value name below is taken from the
//! S-57 Edition 3.1 object catalogue (IHO S-57 Appendix A), which the decoder embeds
//! (`encroute_s57::catalogue`) and the tests check these tables against; the few values added
//! to S-57 after that catalogue (RESTRN 16–27, CATREA 27 and 28) are listed apart
//! ([`RESTRN_AFTER_EDITION_3_1`], [`CATREA_AFTER_EDITION_3_1`]).
//!
//! | class | kind | what it means to a mariner |
//! |---|---|---|
//! | TSSLPT | [`TrafficLane`](AreaKind::TrafficLane) | a one-way lane of a traffic separation scheme; ORIENT is the direction of traffic flow; proceed in that direction, join and leave at the ends, cross at right angles (COLREG Rule 10, see [`lane_heading`]) |
//! | TSSRON | [`Roundabout`](AreaKind::Roundabout) | a roundabout of a traffic separation scheme: traffic goes round its centre anticlockwise unless charted otherwise |
//! | TSEZNE | [`SeparationZone`](AreaKind::SeparationZone) | a separation zone between the lanes: not to be entered except to cross, in an emergency or to fish in it (Rule 10 e) |
//! | TSELNE | [`SeparationLine`](AreaKind::SeparationLine) | a separation line between the lanes: not to be crossed except when crossing the scheme |
//! | TSSBND | [`SchemeBoundary`](AreaKind::SchemeBoundary) | the outer limit of a traffic separation scheme: Rule 10 applies inside |
//! | TSSCRS | [`SchemeCrossing`](AreaKind::SchemeCrossing) | where traffic lanes cross: traffic from several directions meets |
//! | PRCARE | [`Precautionary`](AreaKind::Precautionary) | a precautionary area: navigate with particular caution, often where schemes meet |
//! | ISTZNE | [`InshoreTrafficZone`](AreaKind::InshoreTrafficZone) | between a scheme and the coast: not for through traffic that can use the lane (Rule 10 d) |
//! | TWRTPT | [`TwoWayRoute`](AreaKind::TwoWayRoute) | a two-way route: keep to the starboard side of its axis (ORIENT) |
//! | DWRTPT, DWRTCL | [`DeepWaterRoute`](AreaKind::DeepWaterRoute) | a deep-water route, for ships that need its depth: others keep out of their way |
//! | FAIRWY | [`Fairway`](AreaKind::Fairway) | a fairway: keep to its starboard side (Rule 9); do not impede ships that can only navigate in it |
//! | RECTRC, RCRTCL, RCTLPT | [`RecommendedRoute`](AreaKind::RecommendedRoute) | a recommended track, route or lane: the way to go, in its direction where charted |
//! | RESARE | [`Restricted`](AreaKind::Restricted) | a restricted area: what is restricted is in RESTRN, why in CATREA |
//! | RESARE of CATREA 27 or 28, or whose INFORM begins with the name | [`SensitiveSea`](AreaKind::SensitiveSea) | an environmentally or particularly sensitive sea area (ESSA, PSSA): IMO's protective measures apply |
//! | MIPARE | [`Military`](AreaKind::Military) | a military practice area (CATMPA: firing, torpedo, submarine, mine-laying exercises) |
//! | CTNARE | [`Caution`](AreaKind::Caution) | a caution area: read INFORM or TXTDSC before entering |
//! | MARCUL | [`MarineFarm`](AreaKind::MarineFarm) | a marine farm: nets, lines and cages in the water |
//! | PRDARE, OFSPLF (areas) | [`Offshore`](AreaKind::Offshore) | an offshore production or storage area, a platform's area: structures, moorings and safety zones |
//! | ACHARE, ACHBRT | [`Anchorage`](AreaKind::Anchorage) | an anchorage area or anchor berth: ships at anchor, ships manoeuvring to anchor |
//! | CBLARE, PIPARE | [`CableOrPipeline`](AreaKind::CableOrPipeline) | a cable or pipeline area: do not anchor, trawl or dredge |
//! | DMPGRD | [`DumpingGround`](AreaKind::DumpingGround) | a dumping ground: depths may be less than charted, explosives or chemicals may lie there |
//! | SPLARE | [`SeaplaneLanding`](AreaKind::SeaplaneLanding) | a seaplane landing area: keep clear of seaplanes landing and taking off |
//! | SUBTLN | [`SubmarineTransit`](AreaKind::SubmarineTransit) | a submarine transit lane: submarines may be exercising dived |
//! | FSHGRD, FSHFAC (areas) | [`Fishing`](AreaKind::Fishing) | a fishing ground or an area of fishing facilities (stakes, traps, weirs, nets) |
//! | ICEARE | [`Ice`](AreaKind::Ice) | an area of ice (CATICE: fast ice, glacier, polar ice) |
//!
//! A point or line of FSHFAC or OFSPLF is a danger, not an area (see the danger table); only
//! their areas are special areas here. RESTRN may be given on most of these classes (the
//! catalogue allows it on RESARE, MIPARE, ACHARE, CBLARE, PIPARE, DMPGRD, MARCUL, SPLARE,
//! SUBTLN, ISTZNE, PRCARE, TSSLPT, TSSRON, TSSCRS, DWRTPT, FAIRWY, …); its values are read
//! wherever they are given, since a chart producer may use them on any class.
//!
//! ```
//! use encroute_grid::areas::{lane_heading, special_areas, AreaKind, LaneHeading, Restriction};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa/US4MD81M/US4MD81M.000");
//! let chart = encroute_s57::open(path)?;
//! let areas = special_areas(&chart);
//! let nrl = areas.iter().find(|a| a.kind == AreaKind::Military).unwrap();
//! assert!(nrl.restrictions.contains(&Restriction::ENTRY_RESTRICTED));
//! assert!(nrl.meaning.contains("entry restricted"));
//! // A lane of ORIENT 42°: a course of 60° follows it, 130° crosses it 2° off the right angle.
//! assert!(matches!(lane_heading(42.0, 60.0), Some(LaneHeading::Along { .. })));
//! assert_eq!(lane_heading(42.0, 130.0), Some(LaneHeading::Across { off_perpendicular: 2.0 }));
//! # Ok::<(), encroute_s57::Error>(())
//! ```

use std::fmt;

use encroute_s57::{AttrValue, AttributeCode, Chart, Feature, Geometry, ObjectClass, Primitive};

/// What kind of special condition an area sets, for a report or a planning policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum AreaKind {
    /// A traffic separation scheme lane part (TSSLPT): one-way, in the direction of ORIENT.
    TrafficLane,
    /// A traffic separation scheme roundabout (TSSRON).
    Roundabout,
    /// A traffic separation zone (TSEZNE).
    SeparationZone,
    /// A traffic separation line (TSELNE).
    SeparationLine,
    /// A traffic separation scheme boundary (TSSBND).
    SchemeBoundary,
    /// A traffic separation scheme crossing (TSSCRS).
    SchemeCrossing,
    /// A precautionary area (PRCARE).
    Precautionary,
    /// An inshore traffic zone (ISTZNE).
    InshoreTrafficZone,
    /// A two-way route part (TWRTPT).
    TwoWayRoute,
    /// A deep-water route part or centreline (DWRTPT, DWRTCL).
    DeepWaterRoute,
    /// A fairway (FAIRWY).
    Fairway,
    /// A recommended track, route centreline or traffic lane part (RECTRC, RCRTCL, RCTLPT).
    RecommendedRoute,
    /// A restricted area (RESARE).
    Restricted,
    /// An environmentally or particularly sensitive sea area (RESARE with CATREA 27 or 28, or
    /// whose INFORM begins with "Environmentally Sensitive Sea Area" or "Particularly
    /// Sensitive Sea Area", the encoding S-57 Edition 3.1.1 asks for beside the new values).
    SensitiveSea,
    /// A military practice area (MIPARE).
    Military,
    /// A caution area (CTNARE).
    Caution,
    /// A marine farm or culture (MARCUL).
    MarineFarm,
    /// An offshore production or storage area, or an offshore platform's area (PRDARE, OFSPLF).
    Offshore,
    /// An anchorage area or anchor berth (ACHARE, ACHBRT).
    Anchorage,
    /// A cable or pipeline area (CBLARE, PIPARE).
    CableOrPipeline,
    /// A dumping ground (DMPGRD).
    DumpingGround,
    /// A seaplane landing area (SPLARE).
    SeaplaneLanding,
    /// A submarine transit lane (SUBTLN).
    SubmarineTransit,
    /// A fishing ground or an area of fishing facilities (FSHGRD, FSHFAC).
    Fishing,
    /// An ice area (ICEARE).
    Ice,
}

/// What a class's ORIENT says, where it has one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orientation {
    /// The class has no ORIENT (or it is not read).
    None,
    /// ORIENT is the direction of traffic flow, degrees true (TSSLPT, RCTLPT): see
    /// [`lane_heading`].
    Flow,
    /// ORIENT is the orientation of the route's axis, degrees true; the direction of traffic
    /// is given by TRAFIC (inbound, outbound, one-way, two-way) where the chart says it.
    Axis,
}

/// Which primitives of a class are special areas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Primitives {
    /// Points, lines and areas alike.
    Any,
    /// Areas only (the points and lines of the class are dangers, not areas).
    AreasOnly,
}

/// One row of [`AREA_TABLE`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AreaRule {
    /// The object class.
    pub class: ObjectClass,
    /// What kind of special condition it sets.
    pub kind: AreaKind,
    /// What it is, in a mariner's words: the start of [`SpecialArea::meaning`].
    pub what: &'static str,
    /// The class's category attribute (CATREA, CATMPA, CATACH, …), whose value names go into
    /// the meaning, if it has one.
    pub category: Option<AttributeCode>,
    /// What its ORIENT says.
    pub orientation: Orientation,
    /// Which of its primitives are special areas.
    pub primitives: Primitives,
    /// What the mariner does there, one sentence.
    pub rule: &'static str,
}

/// Object class codes of the catalogue that the decoder's [`ObjectClass`] has no constant for.
/// Each is checked against the embedded catalogue's acronym in the tests.
pub mod class {
    use encroute_s57::ObjectClass;

    /// Anchor berth.
    pub const ACHBRT: ObjectClass = ObjectClass(3);
    /// Anchorage area.
    pub const ACHARE: ObjectClass = ObjectClass(4);
    /// Cable area.
    pub const CBLARE: ObjectClass = ObjectClass(20);
    /// Dumping ground.
    pub const DMPGRD: ObjectClass = ObjectClass(48);
    /// Fishing ground.
    pub const FSHGRD: ObjectClass = ObjectClass(56);
    /// Marine farm/culture.
    pub const MARCUL: ObjectClass = ObjectClass(82);
    /// Military practice area.
    pub const MIPARE: ObjectClass = ObjectClass(83);
    /// Pipeline area.
    pub const PIPARE: ObjectClass = ObjectClass(92);
    /// Production / storage area.
    pub const PRDARE: ObjectClass = ObjectClass(97);
    /// Recommended route centreline.
    pub const RCRTCL: ObjectClass = ObjectClass(108);
    /// Recommended track.
    pub const RECTRC: ObjectClass = ObjectClass(109);
    /// Recommended traffic lane part.
    pub const RCTLPT: ObjectClass = ObjectClass(110);
    /// Sea-plane landing area.
    pub const SPLARE: ObjectClass = ObjectClass(120);
    /// Submarine transit lane.
    pub const SUBTLN: ObjectClass = ObjectClass(133);
    /// Traffic separation line.
    pub const TSELNE: ObjectClass = ObjectClass(145);
    /// Traffic separation scheme boundary.
    pub const TSSBND: ObjectClass = ObjectClass(146);
    /// Traffic separation scheme crossing.
    pub const TSSCRS: ObjectClass = ObjectClass(147);
    /// Traffic separation scheme roundabout.
    pub const TSSRON: ObjectClass = ObjectClass(149);
    /// Traffic separation zone.
    pub const TSEZNE: ObjectClass = ObjectClass(150);
    /// Two-way route part.
    pub const TWRTPT: ObjectClass = ObjectClass(152);
}

/// Attribute codes of the catalogue that the decoder's [`AttributeCode`] has no constant for.
/// Each is checked against the embedded catalogue's acronym in the tests.
pub mod attr {
    use encroute_s57::AttributeCode;

    /// Category of anchorage (list).
    pub const CATACH: AttributeCode = AttributeCode(8);
    /// Category of cable (enumeration).
    pub const CATCBL: AttributeCode = AttributeCode(11);
    /// Category of dumping ground (list).
    pub const CATDPG: AttributeCode = AttributeCode(23);
    /// Category of fishing facility (enumeration).
    pub const CATFIF: AttributeCode = AttributeCode(26);
    /// Category of ice (enumeration).
    pub const CATICE: AttributeCode = AttributeCode(32);
    /// Category of marine farm/culture (enumeration).
    pub const CATMFA: AttributeCode = AttributeCode(38);
    /// Category of military practice area (list).
    pub const CATMPA: AttributeCode = AttributeCode(39);
    /// Category of offshore platform (list).
    pub const CATOFP: AttributeCode = AttributeCode(43);
    /// Category of pipeline / pipe (list).
    pub const CATPIP: AttributeCode = AttributeCode(47);
    /// Category of production area (enumeration).
    pub const CATPRA: AttributeCode = AttributeCode(48);
    /// Category of restricted area (list).
    pub const CATREA: AttributeCode = AttributeCode(56);
    /// Information (free text).
    pub const INFORM: AttributeCode = AttributeCode(102);
    /// Orientation (degrees true).
    pub const ORIENT: AttributeCode = AttributeCode(117);
    /// Textual description (the name of a text file of the exchange set).
    pub const TXTDSC: AttributeCode = AttributeCode(158);
    /// Traffic flow (enumeration).
    pub const TRAFIC: AttributeCode = AttributeCode(172);
    /// Information in national language (free text).
    pub const NINFOM: AttributeCode = AttributeCode(300);
    /// Textual description in national language (a file name).
    pub const NTXTDS: AttributeCode = AttributeCode(304);
}

const fn row(
    class: ObjectClass,
    kind: AreaKind,
    what: &'static str,
    category: Option<AttributeCode>,
    orientation: Orientation,
    rule: &'static str,
) -> AreaRule {
    AreaRule {
        class,
        kind,
        what,
        category,
        orientation,
        primitives: Primitives::Any,
        rule,
    }
}

const fn areas_only(mut r: AreaRule) -> AreaRule {
    r.primitives = Primitives::AreasOnly;
    r
}

/// Every class of chart feature that is an area with special conditions, traffic schemes
/// first. The module documentation gives the same table in prose.
pub const AREA_TABLE: &[AreaRule] = &[
    row(
        ObjectClass::TSSLPT,
        AreaKind::TrafficLane,
        "traffic separation scheme lane",
        None,
        Orientation::Flow,
        "proceed in the lane's direction of traffic flow, join and leave at its ends, cross it at right angles (COLREG Rule 10 b, c)",
    ),
    row(
        class::TSSRON,
        AreaKind::Roundabout,
        "traffic separation scheme roundabout",
        None,
        Orientation::None,
        "go round the centre anticlockwise unless the chart says otherwise",
    ),
    row(
        class::TSEZNE,
        AreaKind::SeparationZone,
        "traffic separation zone",
        None,
        Orientation::None,
        "do not enter except to cross the scheme, in an emergency or to fish in it (COLREG Rule 10 e)",
    ),
    row(
        class::TSELNE,
        AreaKind::SeparationLine,
        "traffic separation line",
        None,
        Orientation::None,
        "do not cross except when crossing the scheme (COLREG Rule 10 e)",
    ),
    row(
        class::TSSBND,
        AreaKind::SchemeBoundary,
        "traffic separation scheme boundary",
        None,
        Orientation::None,
        "COLREG Rule 10 applies inside; join or leave at a lane's ends where possible",
    ),
    row(
        class::TSSCRS,
        AreaKind::SchemeCrossing,
        "traffic separation scheme crossing",
        None,
        Orientation::None,
        "traffic of several lanes meets: navigate with particular caution",
    ),
    row(
        ObjectClass::PRCARE,
        AreaKind::Precautionary,
        "precautionary area",
        None,
        Orientation::None,
        "navigate with particular caution, in the direction of traffic flow where one is charted",
    ),
    row(
        ObjectClass::ISTZNE,
        AreaKind::InshoreTrafficZone,
        "inshore traffic zone",
        None,
        Orientation::None,
        "not for through traffic that can safely use the adjacent lane (COLREG Rule 10 d)",
    ),
    row(
        class::TWRTPT,
        AreaKind::TwoWayRoute,
        "two-way route",
        None,
        Orientation::Axis,
        "keep to the starboard side of the route's axis",
    ),
    row(
        ObjectClass::DWRTPT,
        AreaKind::DeepWaterRoute,
        "deep-water route",
        None,
        Orientation::Axis,
        "meant for ships that need its depth; others keep out of their way",
    ),
    row(
        ObjectClass::DWRTCL,
        AreaKind::DeepWaterRoute,
        "deep-water route centreline",
        None,
        Orientation::Axis,
        "meant for ships that need its depth; others keep out of their way",
    ),
    row(
        ObjectClass::FAIRWY,
        AreaKind::Fairway,
        "fairway",
        None,
        Orientation::Axis,
        "keep to the starboard side (COLREG Rule 9); do not impede ships that can only navigate in it",
    ),
    row(
        class::RECTRC,
        AreaKind::RecommendedRoute,
        "recommended track",
        None,
        Orientation::Axis,
        "the track to follow, in its direction where one is charted",
    ),
    row(
        class::RCRTCL,
        AreaKind::RecommendedRoute,
        "recommended route centreline",
        None,
        Orientation::Axis,
        "the route to follow, in its direction where one is charted",
    ),
    row(
        class::RCTLPT,
        AreaKind::RecommendedRoute,
        "recommended traffic lane",
        None,
        Orientation::Flow,
        "proceed in the lane's recommended direction of traffic flow",
    ),
    row(
        ObjectClass::RESARE,
        AreaKind::Restricted,
        "restricted area",
        Some(attr::CATREA),
        Orientation::None,
        "respect the restrictions (RESTRN) that apply there",
    ),
    row(
        class::MIPARE,
        AreaKind::Military,
        "military practice area",
        Some(attr::CATMPA),
        Orientation::None,
        "exercises or firing may take place: check the notices in force before entering",
    ),
    row(
        ObjectClass::CTNARE,
        AreaKind::Caution,
        "caution area",
        None,
        Orientation::None,
        "read what the chart says of it (INFORM, TXTDSC) before entering",
    ),
    row(
        class::MARCUL,
        AreaKind::MarineFarm,
        "marine farm",
        Some(attr::CATMFA),
        Orientation::None,
        "nets, lines and cages may lie in the water: keep clear",
    ),
    row(
        class::PRDARE,
        AreaKind::Offshore,
        "production area",
        Some(attr::CATPRA),
        Orientation::None,
        "structures, moorings and safety zones: keep clear",
    ),
    areas_only(row(
        ObjectClass::OFSPLF,
        AreaKind::Offshore,
        "offshore platform area",
        Some(attr::CATOFP),
        Orientation::None,
        "structures, moorings and safety zones: keep clear",
    )),
    row(
        class::ACHARE,
        AreaKind::Anchorage,
        "anchorage area",
        Some(attr::CATACH),
        Orientation::None,
        "ships at anchor and manoeuvring to anchor: pass with caution",
    ),
    row(
        class::ACHBRT,
        AreaKind::Anchorage,
        "anchor berth",
        Some(attr::CATACH),
        Orientation::None,
        "a berth for one ship at anchor: pass with caution",
    ),
    row(
        class::CBLARE,
        AreaKind::CableOrPipeline,
        "cable area",
        Some(attr::CATCBL),
        Orientation::None,
        "submarine cables: do not anchor, trawl or dredge",
    ),
    row(
        class::PIPARE,
        AreaKind::CableOrPipeline,
        "pipeline area",
        Some(attr::CATPIP),
        Orientation::None,
        "submarine pipelines: do not anchor, trawl or dredge",
    ),
    row(
        class::DMPGRD,
        AreaKind::DumpingGround,
        "dumping ground",
        Some(attr::CATDPG),
        Orientation::None,
        "depths may be less than charted and dumped material may be dangerous",
    ),
    row(
        class::SPLARE,
        AreaKind::SeaplaneLanding,
        "seaplane landing area",
        None,
        Orientation::None,
        "keep clear of seaplanes landing and taking off",
    ),
    row(
        class::SUBTLN,
        AreaKind::SubmarineTransit,
        "submarine transit lane",
        None,
        Orientation::None,
        "submarines may be exercising dived: keep a good lookout, do not trawl",
    ),
    row(
        class::FSHGRD,
        AreaKind::Fishing,
        "fishing ground",
        None,
        Orientation::None,
        "fishing vessels, often with gear out: keep clear of them",
    ),
    areas_only(row(
        ObjectClass::FSHFAC,
        AreaKind::Fishing,
        "fishing facility area",
        Some(attr::CATFIF),
        Orientation::None,
        "stakes, traps, weirs or nets in the water: keep clear",
    )),
    row(
        ObjectClass::ICEARE,
        AreaKind::Ice,
        "ice area",
        Some(attr::CATICE),
        Orientation::None,
        "ice: navigable only by vessels built for it",
    ),
];

/// The row of [`AREA_TABLE`] for a class, if it is one of an area with special conditions.
pub fn area_rule(class: ObjectClass) -> Option<&'static AreaRule> {
    AREA_TABLE.iter().find(|r| r.class == class)
}

/// A value of RESTRN (restriction), with its catalogue name: a newtype with named constants,
/// so a value the catalogue does not list still decodes and prints as its number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Restriction(pub u32);

macro_rules! restrictions {
    ($($name:ident = $code:expr, $text:expr;)*) => {
        impl Restriction {
            $(#[doc = concat!("RESTRN ", stringify!($code), ": ", $text, ".")]
              pub const $name: Restriction = Restriction($code);)*
        }
        /// Every RESTRN value and its name: 1–15 of the S-57 Edition 3.1 catalogue, and 16–27,
        /// added to S-57 after that catalogue (the codes and names S-101's restriction list
        /// keeps). Charts use them: the cable areas of NOAA's US4MD81M carry RESTRN 24, its
        /// no-discharge zones RESTRN 16.
        pub const RESTRN_VALUES: &[(u32, &str)] = &[$(($code, $text)),*];
    };
}

restrictions! {
    ANCHORING_PROHIBITED = 1, "anchoring prohibited";
    ANCHORING_RESTRICTED = 2, "anchoring restricted";
    FISHING_PROHIBITED = 3, "fishing prohibited";
    FISHING_RESTRICTED = 4, "fishing restricted";
    TRAWLING_PROHIBITED = 5, "trawling prohibited";
    TRAWLING_RESTRICTED = 6, "trawling restricted";
    ENTRY_PROHIBITED = 7, "entry prohibited";
    ENTRY_RESTRICTED = 8, "entry restricted";
    DREDGING_PROHIBITED = 9, "dredging prohibited";
    DREDGING_RESTRICTED = 10, "dredging restricted";
    DIVING_PROHIBITED = 11, "diving prohibited";
    DIVING_RESTRICTED = 12, "diving restricted";
    NO_WAKE = 13, "no wake";
    AREA_TO_BE_AVOIDED = 14, "area to be avoided";
    CONSTRUCTION_PROHIBITED = 15, "construction prohibited";
    DISCHARGING_PROHIBITED = 16, "discharging prohibited";
    DISCHARGING_RESTRICTED = 17, "discharging restricted";
    EXPLORATION_PROHIBITED = 18, "industrial or mineral exploration/development prohibited";
    EXPLORATION_RESTRICTED = 19, "industrial or mineral exploration/development restricted";
    DRILLING_PROHIBITED = 20, "drilling prohibited";
    DRILLING_RESTRICTED = 21, "drilling restricted";
    REMOVAL_OF_ARTEFACTS_PROHIBITED = 22, "removal of historical artefacts prohibited";
    LIGHTERING_PROHIBITED = 23, "cargo transhipment (lightering) prohibited";
    DRAGGING_PROHIBITED = 24, "dragging prohibited";
    STOPPING_PROHIBITED = 25, "stopping prohibited";
    LANDING_PROHIBITED = 26, "landing prohibited";
    SPEED_RESTRICTED = 27, "speed restricted";
}

/// RESTRN values of [`RESTRN_VALUES`] added after the S-57 Edition 3.1 catalogue the decoder
/// embeds.
pub const RESTRN_AFTER_EDITION_3_1: std::ops::RangeInclusive<u32> = 16..=27;

impl Restriction {
    /// The catalogue's name of the value (e.g. `"entry restricted"` for 8), or `None` for a
    /// value the catalogue does not list.
    pub fn name(self) -> Option<&'static str> {
        value_in(RESTRN_VALUES, self.0)
    }
}

impl fmt::Display for Restriction {
    /// The name, or `RESTRN n` for a value the catalogue does not list.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name() {
            Some(n) => f.write_str(n),
            None => write!(f, "RESTRN {}", self.0),
        }
    }
}

/// CATREA (category of restricted area): the values of the S-57 Edition 3.1 catalogue (2, 3,
/// 11, 13, 15, 16 and 17 were withdrawn: their meanings moved to RESTRN, ISTZNE and CTNARE),
/// and 27 and 28, added by S-57 Edition 3.1.1 for environmentally and particularly sensitive
/// sea areas.
pub const CATREA_VALUES: &[(u32, &str)] = &[
    (1, "offshore safety zone"),
    (4, "nature reserve"),
    (5, "bird sanctuary"),
    (6, "game preserve"),
    (7, "seal sanctuary"),
    (8, "degaussing range"),
    (9, "military area"),
    (10, "historic wreck area"),
    (12, "navigational aid safety zone"),
    (14, "minefield"),
    (18, "swimming area"),
    (19, "waiting area"),
    (20, "research area"),
    (21, "dredging area"),
    (22, "fish sanctuary"),
    (23, "ecological reserve"),
    (24, "no wake area"),
    (25, "swinging area"),
    (27, "environmentally sensitive sea area"),
    (28, "particularly sensitive sea area"),
];

/// CATREA values of [`CATREA_VALUES`] that S-57 Edition 3.1.1 added after the 3.1 catalogue
/// the decoder embeds.
pub const CATREA_AFTER_EDITION_3_1: &[u32] = &[27, 28];

/// CATMPA (category of military practice area).
pub const CATMPA_VALUES: &[(u32, &str)] = &[
    (2, "torpedo exercise area"),
    (3, "submarine exercise area"),
    (4, "firing danger area"),
    (5, "mine-laying practice area"),
    (6, "small arms firing range"),
];

/// CATACH (category of anchorage).
pub const CATACH_VALUES: &[(u32, &str)] = &[
    (1, "unrestricted anchorage"),
    (2, "deep water anchorage"),
    (3, "tanker anchorage"),
    (4, "explosives anchorage"),
    (5, "quarantine anchorage"),
    (6, "sea-plane anchorage"),
    (7, "small craft anchorage"),
    (8, "small craft mooring area"),
    (9, "anchorage for periods up to 24 hours"),
];

/// CATMFA (category of marine farm/culture).
pub const CATMFA_VALUES: &[(u32, &str)] = &[
    (1, "crustaceans"),
    (2, "oyster/mussels"),
    (3, "fish"),
    (4, "seaweed"),
];

/// CATPRA (category of production area).
pub const CATPRA_VALUES: &[(u32, &str)] = &[
    (1, "quarry"),
    (2, "mine"),
    (3, "stockpile"),
    (4, "power station area"),
    (5, "refinery area"),
    (6, "timber yard"),
    (7, "factory area"),
    (8, "tank farm"),
    (9, "wind farm"),
];

/// CATOFP (category of offshore platform). The catalogue spells 9 "accomodation platform".
pub const CATOFP_VALUES: &[(u32, &str)] = &[
    (1, "oil derrick / rig"),
    (2, "production platform"),
    (3, "observation / research platform"),
    (4, "articulated loading platform (ALP)"),
    (5, "single anchor leg mooring (SALM)"),
    (6, "mooring tower"),
    (7, "artificial island"),
    (
        8,
        "floating production, storage and off-loading vessel (FPSO)",
    ),
    (9, "accommodation platform"),
    (10, "navigation, communication and control buoy (NCCB)"),
];

/// CATCBL (category of cable).
pub const CATCBL_VALUES: &[(u32, &str)] = &[
    (1, "power line"),
    (3, "transmission line"),
    (4, "telephone"),
    (5, "telegraph"),
    (6, "mooring cable/chain"),
];

/// CATPIP (category of pipeline / pipe).
pub const CATPIP_VALUES: &[(u32, &str)] = &[
    (2, "outfall pipe"),
    (3, "intake pipe"),
    (4, "sewer"),
    (5, "bubbler system"),
    (6, "supply pipe"),
];

/// CATDPG (category of dumping ground).
pub const CATDPG_VALUES: &[(u32, &str)] = &[
    (2, "chemical waste dumping ground"),
    (3, "nuclear waste dumping ground"),
    (4, "explosives dumping ground"),
    (5, "spoil ground"),
    (6, "vessel dumping ground"),
];

/// CATFIF (category of fishing facility).
pub const CATFIF_VALUES: &[(u32, &str)] = &[
    (1, "fishing stake"),
    (2, "fish trap"),
    (3, "fish weir"),
    (4, "tunny net"),
];

/// CATICE (category of ice).
pub const CATICE_VALUES: &[(u32, &str)] = &[(1, "fast ice"), (5, "glacier"), (8, "polar ice")];

/// TRAFIC (traffic flow).
pub const TRAFIC_VALUES: &[(u32, &str)] = &[
    (1, "inbound"),
    (2, "outbound"),
    (3, "one-way"),
    (4, "two-way"),
];

/// Every attribute whose value names this module gives, with its names.
pub const NAMED_VALUES: &[(AttributeCode, &[(u32, &str)])] = &[
    (AttributeCode::RESTRN, RESTRN_VALUES),
    (attr::CATREA, CATREA_VALUES),
    (attr::CATMPA, CATMPA_VALUES),
    (attr::CATACH, CATACH_VALUES),
    (attr::CATMFA, CATMFA_VALUES),
    (attr::CATPRA, CATPRA_VALUES),
    (attr::CATOFP, CATOFP_VALUES),
    (attr::CATCBL, CATCBL_VALUES),
    (attr::CATPIP, CATPIP_VALUES),
    (attr::CATDPG, CATDPG_VALUES),
    (attr::CATFIF, CATFIF_VALUES),
    (attr::CATICE, CATICE_VALUES),
    (attr::TRAFIC, TRAFIC_VALUES),
];

fn value_in(table: &[(u32, &'static str)], value: u32) -> Option<&'static str> {
    table.iter().find(|(v, _)| *v == value).map(|(_, n)| *n)
}

/// The name of an enumerated value of one of the attributes of [`NAMED_VALUES`] (e.g. CATMPA 4
/// → `"firing danger area"`), or `None` for another attribute or a value it does not list.
pub fn value_name(attribute: AttributeCode, value: u32) -> Option<&'static str> {
    NAMED_VALUES
        .iter()
        .find(|(a, _)| *a == attribute)
        .and_then(|(_, t)| value_in(t, value))
}

/// One enumerated value of a feature's attribute, with its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NamedValue {
    /// The attribute (e.g. CATREA).
    pub attribute: AttributeCode,
    /// The value as charted.
    pub value: u32,
    /// Its name from [`NAMED_VALUES`], or `None` for a value not listed there.
    pub name: Option<&'static str>,
}

impl fmt::Display for NamedValue {
    /// The name, or `ATTRIBUTE n` for a value not listed.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name {
            Some(n) => f.write_str(n),
            None => write!(f, "{} {}", self.attribute, self.value),
        }
    }
}

/// One feature that is an area with special conditions, and what it means.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecialArea {
    /// Index of the feature in [`Chart::features`].
    pub feature: usize,
    /// Index of its cell in [`Chart::cells`].
    pub cell: usize,
    /// Its record identification number (FRID RCID) in that cell.
    pub rcid: u32,
    /// Its object class.
    pub class: ObjectClass,
    /// The kind of special condition.
    pub kind: AreaKind,
    /// What it means, in a mariner's words: what it is, its name, its categories, its
    /// direction, its restrictions and what the chart says of it, e.g.
    /// `"restricted area: entry restricted; anchoring prohibited"`,
    /// `"traffic separation scheme lane, direction 042°"`, `"caution area: <INFORM>"`.
    pub meaning: String,
    /// Its RESTRN values, in the order charted.
    pub restrictions: Vec<Restriction>,
    /// The values of the class's category attribute ([`AreaRule::category`]), in the order
    /// charted.
    pub categories: Vec<NamedValue>,
    /// ORIENT, degrees true as charted, for a class that has one
    /// ([`AreaRule::orientation`]) and where the chart gives it.
    pub orient: Option<f64>,
    /// TRAFIC (inbound, outbound, one-way, two-way), where the chart gives it.
    pub traffic: Option<NamedValue>,
    /// OBJNAM.
    pub name: Option<String>,
    /// NOBJNM, the name in the national language.
    pub national_name: Option<String>,
    /// INFORM.
    pub inform: Option<String>,
    /// NINFOM, INFORM in the national language.
    pub national_inform: Option<String>,
    /// TXTDSC: the name of a text file of the exchange set that describes the area.
    pub text_file: Option<String>,
    /// NTXTDS: the same in the national language.
    pub national_text_file: Option<String>,
}

/// A text attribute's value, trimmed; `None` when absent or empty.
fn text(f: &Feature, code: AttributeCode) -> Option<String> {
    let a = f.attribute(code)?;
    let s = match &a.value {
        AttrValue::Text(s) => s.as_str(),
        _ => a.raw.as_str(),
    };
    let s = s.trim();
    (!s.is_empty()).then(|| s.to_string())
}

fn starts_with_ignoring_case(s: &str, prefix: &str) -> bool {
    s.get(..prefix.len())
        .is_some_and(|head| head.eq_ignore_ascii_case(prefix))
}

/// ORIENT as printed in a meaning: degrees true within 0–360, three digits before the point,
/// one decimal only when the chart gives one (`042°`, `042.5°`).
fn degrees(orient: f64) -> String {
    let d = orient.rem_euclid(360.0);
    if d.fract() == 0.0 {
        format!("{d:03.0}°")
    } else {
        format!("{d:05.1}°")
    }
}

/// The special area a feature of the chart is, or `None` when its class is not in
/// [`AREA_TABLE`], when it is a point or line of a class whose areas only count
/// ([`Primitives::AreasOnly`]), or when `index` is not a feature of the chart.
///
/// Attribute values that do not parse (a RESTRN that is not a list, an ORIENT that is not a
/// number) are left out; the decoder has already reported them as problems of the chart.
pub fn special_area(chart: &Chart, index: usize) -> Option<SpecialArea> {
    let f = chart.features.get(index)?;
    let rule = area_rule(f.objl)?;
    if rule.primitives == Primitives::AreasOnly && f.prim != Primitive::Area {
        return None;
    }
    let restrictions: Vec<Restriction> = f
        .attr_list(AttributeCode::RESTRN)
        .into_iter()
        .map(Restriction)
        .collect();
    let named = |code: AttributeCode, value: u32| NamedValue {
        attribute: code,
        value,
        name: value_name(code, value),
    };
    let categories: Vec<NamedValue> = rule
        .category
        .map(|c| f.attr_list(c).into_iter().map(|v| named(c, v)).collect())
        .unwrap_or_default();
    let orient = match rule.orientation {
        Orientation::None => None,
        _ => f.attr_f64(attr::ORIENT).filter(|o| o.is_finite()),
    };
    let traffic = match rule.orientation {
        Orientation::Axis => f
            .attr_list(attr::TRAFIC)
            .first()
            .map(|&v| named(attr::TRAFIC, v)),
        _ => None,
    };
    let name = text(f, AttributeCode::OBJNAM);
    let inform = text(f, attr::INFORM);
    let text_file = text(f, attr::TXTDSC);

    let mut kind = rule.kind;
    if f.objl == ObjectClass::RESARE {
        let sensitive_category = categories.iter().any(|c| matches!(c.value, 27 | 28));
        let sensitive_text = inform.as_deref().is_some_and(|s| {
            starts_with_ignoring_case(s, "environmentally sensitive sea area")
                || starts_with_ignoring_case(s, "particularly sensitive sea area")
        });
        if sensitive_category || sensitive_text {
            kind = AreaKind::SensitiveSea;
        }
    }

    let mut meaning = rule.what.to_string();
    if let Some(n) = &name {
        meaning.push_str(&format!(" \"{n}\""));
    }
    if !categories.is_empty() {
        let list: Vec<String> = categories.iter().map(ToString::to_string).collect();
        meaning.push_str(&format!(" ({})", list.join(", ")));
    }
    if let Some(t) = &traffic {
        meaning.push_str(&format!(", {t}"));
    }
    match (rule.orientation, orient) {
        (Orientation::Flow, Some(o)) => meaning.push_str(&format!(", direction {}", degrees(o))),
        (Orientation::Flow, None) => meaning.push_str(", direction not charted"),
        (_, Some(o)) => meaning.push_str(&format!(", orientation {}", degrees(o))),
        (_, None) => {}
    }
    let mut details: Vec<String> = restrictions.iter().map(ToString::to_string).collect();
    details.extend(inform.iter().cloned());
    details.extend(text_file.iter().map(|t| format!("see {t}")));
    if !details.is_empty() {
        meaning.push_str(": ");
        meaning.push_str(&details.join("; "));
    }

    Some(SpecialArea {
        feature: index,
        cell: f.cell,
        rcid: f.rcid,
        class: f.objl,
        kind,
        meaning,
        restrictions,
        categories,
        orient,
        traffic,
        name,
        national_name: text(f, AttributeCode::NOBJNM),
        inform,
        national_inform: text(f, attr::NINFOM),
        text_file,
        national_text_file: text(f, attr::NTXTDS),
    })
}

/// Every feature of the chart that is an area with special conditions ([`special_area`]), in
/// feature order. Features without geometry are skipped.
pub fn special_areas(chart: &Chart) -> Vec<SpecialArea> {
    (0..chart.features.len())
        .filter(|&i| !matches!(chart.features[i].geometry, Geometry::None))
        .filter_map(|i| special_area(chart, i))
        .collect()
}

/// Within how many degrees of a lane's direction of traffic flow a course counts as following
/// the lane ([`LaneHeading::Along`]), and within how many of the opposite direction as running
/// against it ([`LaneHeading::Against`]): 45°, halfway between following (0°) or running against
/// the flow (180°) and crossing at right angles (90°), so a course is called whichever of the
/// three it is nearest. COLREG Rule 10 gives
/// no number: it asks to "proceed in the general direction of traffic flow" and to cross "on a
/// heading as nearly as practicable at right angles to the general direction of traffic flow".
pub const ALONG_TOLERANCE_DEG: f64 = 45.0;

/// How a course lies against a traffic lane's direction of traffic flow (COLREG Rule 10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LaneHeading {
    /// Following the lane: the course is within the tolerance of the lane's direction.
    Along {
        /// Course minus lane direction, degrees in −tolerance..=tolerance (positive: the course
        /// points to starboard of the lane's direction).
        off: f64,
    },
    /// Crossing the lane: more than the tolerance off its direction and off the opposite
    /// direction (slanting with the flow or against it: 91° off is a crossing 1° past the
    /// right angle).
    Across {
        /// How far the crossing is from a right angle, degrees in 0..90−tolerance (0: exactly
        /// perpendicular, as Rule 10 c asks).
        off_perpendicular: f64,
    },
    /// Against the lane's direction: within the tolerance of the opposite direction.
    Against {
        /// Course minus lane direction, degrees in −180..=−(180−tolerance) or
        /// 180−tolerance..=180 (±180: head-on against the flow).
        off: f64,
    },
}

/// How a course lies against a traffic lane: `orient` is the lane's ORIENT and `course` the
/// leg's course, both degrees true (any finite value; they are taken modulo 360, so 350° and
/// 10° are 20° apart). Along within [`ALONG_TOLERANCE_DEG`] (inclusive) of the lane's
/// direction, against within it (inclusive) of the opposite direction, across in between, on
/// both sides of the right angle: a leg that crosses a lane at right angles is never called
/// against it for being a hair past 90° off. `None` when either angle is not finite.
pub fn lane_heading(orient: f64, course: f64) -> Option<LaneHeading> {
    lane_heading_with(orient, course, ALONG_TOLERANCE_DEG)
}

/// [`lane_heading`] with another tolerance, degrees (clamped to 0–90; `None` when it is not
/// finite).
pub fn lane_heading_with(orient: f64, course: f64, tolerance: f64) -> Option<LaneHeading> {
    if !(orient.is_finite() && course.is_finite() && tolerance.is_finite()) {
        return None;
    }
    let tolerance = tolerance.clamp(0.0, 90.0);
    let mut off = (course - orient).rem_euclid(360.0);
    if off > 180.0 {
        off -= 360.0;
    }
    let abs = off.abs();
    Some(if abs <= tolerance {
        LaneHeading::Along { off }
    } else if abs >= 180.0 - tolerance {
        LaneHeading::Against { off }
    } else {
        LaneHeading::Across {
            off_perpendicular: (90.0 - abs).abs(),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dangers::tests::{feature, with};
    use encroute_s57::{catalogue, LonLat, Polygon};

    fn square() -> Geometry {
        let r = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)];
        Geometry::Area(vec![Polygon {
            exterior: r.iter().map(|&(x, y)| LonLat::new(x, y)).collect(),
            holes: Vec::new(),
        }])
    }

    fn text_value(s: &str) -> AttrValue {
        AttrValue::Text(s.to_string())
    }

    fn one(f: Feature) -> Option<SpecialArea> {
        let chart = Chart {
            features: vec![f],
            ..Chart::default()
        };
        special_area(&chart, 0)
    }

    #[test]
    fn codes_are_the_catalogues() {
        let classes = [
            (class::ACHBRT, "ACHBRT"),
            (class::ACHARE, "ACHARE"),
            (class::CBLARE, "CBLARE"),
            (class::DMPGRD, "DMPGRD"),
            (class::FSHGRD, "FSHGRD"),
            (class::MARCUL, "MARCUL"),
            (class::MIPARE, "MIPARE"),
            (class::PIPARE, "PIPARE"),
            (class::PRDARE, "PRDARE"),
            (class::RCRTCL, "RCRTCL"),
            (class::RECTRC, "RECTRC"),
            (class::RCTLPT, "RCTLPT"),
            (class::SPLARE, "SPLARE"),
            (class::SUBTLN, "SUBTLN"),
            (class::TSELNE, "TSELNE"),
            (class::TSSBND, "TSSBND"),
            (class::TSSCRS, "TSSCRS"),
            (class::TSSRON, "TSSRON"),
            (class::TSEZNE, "TSEZNE"),
            (class::TWRTPT, "TWRTPT"),
        ];
        for (c, acronym) in classes {
            assert_eq!(c.acronym(), Some(acronym), "class {}", c.0);
        }
        let attributes = [
            (attr::CATACH, "CATACH"),
            (attr::CATCBL, "CATCBL"),
            (attr::CATDPG, "CATDPG"),
            (attr::CATFIF, "CATFIF"),
            (attr::CATICE, "CATICE"),
            (attr::CATMFA, "CATMFA"),
            (attr::CATMPA, "CATMPA"),
            (attr::CATOFP, "CATOFP"),
            (attr::CATPIP, "CATPIP"),
            (attr::CATPRA, "CATPRA"),
            (attr::CATREA, "CATREA"),
            (attr::INFORM, "INFORM"),
            (attr::ORIENT, "ORIENT"),
            (attr::TXTDSC, "TXTDSC"),
            (attr::TRAFIC, "TRAFIC"),
            (attr::NINFOM, "NINFOM"),
            (attr::NTXTDS, "NTXTDS"),
        ];
        for (a, acronym) in attributes {
            assert_eq!(a.acronym(), Some(acronym), "attribute {}", a.0);
        }
    }

    #[test]
    fn every_row_is_a_catalogue_class_with_its_category() {
        for (i, r) in AREA_TABLE.iter().enumerate() {
            let def = catalogue::object_class(r.class)
                .unwrap_or_else(|| panic!("row {i}: class {} not in the catalogue", r.class.0));
            assert!(
                AREA_TABLE[..i].iter().all(|o| o.class != r.class),
                "{} twice",
                def.acronym
            );
            if let Some(c) = r.category {
                assert!(
                    NAMED_VALUES.iter().any(|(a, _)| *a == c),
                    "{}: no names for {c}",
                    def.acronym
                );
            }
        }
    }

    #[test]
    fn value_names_are_the_catalogues() {
        // Where this module's names differ from the embedded catalogue on purpose.
        let corrected = [(attr::CATOFP, 9, "accomodation platform")];
        for &(code, names) in NAMED_VALUES {
            let def = catalogue::attribute(code).unwrap();
            assert!(matches!(
                def.kind,
                catalogue::AttrType::Enum | catalogue::AttrType::List
            ));
            for &(v, name) in names {
                let in_catalogue = catalogue::meaning(code, v);
                let later = (code == attr::CATREA && CATREA_AFTER_EDITION_3_1.contains(&v))
                    || (code == AttributeCode::RESTRN && RESTRN_AFTER_EDITION_3_1.contains(&v));
                if later {
                    assert_eq!(in_catalogue, None, "{code} {v} now in the catalogue");
                } else if let Some(&(_, _, spelled)) =
                    corrected.iter().find(|(a, id, _)| *a == code && *id == v)
                {
                    assert_eq!(in_catalogue, Some(spelled));
                } else {
                    assert_eq!(in_catalogue, Some(name), "{code} {v}");
                }
            }
            // And every value the catalogue lists is named here.
            for v in 0..100 {
                if catalogue::meaning(code, v).is_some() {
                    assert!(value_in(names, v).is_some(), "{code} {v} not named");
                }
            }
        }
        assert_eq!(Restriction(8).to_string(), "entry restricted");
        assert_eq!(Restriction(14), Restriction::AREA_TO_BE_AVOIDED);
        assert_eq!(Restriction(24).to_string(), "dragging prohibited");
        assert_eq!(Restriction(99).to_string(), "RESTRN 99");
        assert_eq!(value_name(attr::CATMPA, 4), Some("firing danger area"));
        assert_eq!(value_name(AttributeCode::WATLEV, 1), None);
    }

    #[test]
    fn meanings_say_what_the_chart_says() {
        let resare = with(
            feature(ObjectClass::RESARE, 1, square()),
            AttributeCode::RESTRN,
            AttrValue::List(vec![8, 1]),
        );
        let a = one(resare).unwrap();
        assert_eq!(a.kind, AreaKind::Restricted);
        assert_eq!(
            a.meaning,
            "restricted area: entry restricted; anchoring prohibited"
        );
        assert_eq!(
            a.restrictions,
            [
                Restriction::ENTRY_RESTRICTED,
                Restriction::ANCHORING_PROHIBITED
            ]
        );

        let lane = with(
            feature(ObjectClass::TSSLPT, 2, square()),
            attr::ORIENT,
            AttrValue::Float(42.0),
        );
        let a = one(lane).unwrap();
        assert_eq!(a.kind, AreaKind::TrafficLane);
        assert_eq!(a.orient, Some(42.0));
        assert_eq!(a.meaning, "traffic separation scheme lane, direction 042°");
        let unoriented = feature(ObjectClass::TSSLPT, 2, square());
        assert_eq!(
            one(unoriented).unwrap().meaning,
            "traffic separation scheme lane, direction not charted"
        );
        let bent = with(
            feature(ObjectClass::TSSLPT, 2, square()),
            attr::ORIENT,
            AttrValue::Float(-2.5),
        );
        assert_eq!(
            one(bent).unwrap().meaning,
            "traffic separation scheme lane, direction 357.5°"
        );

        let caution = with(
            feature(ObjectClass::CTNARE, 3, square()),
            attr::INFORM,
            text_value(" Submerged piles. "),
        );
        let a = one(caution).unwrap();
        assert_eq!(a.meaning, "caution area: Submerged piles.");
        assert_eq!(a.inform.as_deref(), Some("Submerged piles."));

        let mipare = with(
            with(
                with(
                    feature(class::MIPARE, 4, square()),
                    attr::CATMPA,
                    AttrValue::List(vec![4, 9]),
                ),
                AttributeCode::OBJNAM,
                text_value("Range B"),
            ),
            attr::TXTDSC,
            text_value("XX4RANGE.TXT"),
        );
        let a = one(mipare).unwrap();
        assert_eq!(
            a.meaning,
            "military practice area \"Range B\" (firing danger area, CATMPA 9): see XX4RANGE.TXT"
        );
        assert_eq!(a.categories[1].name, None);

        let route = with(
            with(
                feature(ObjectClass::DWRTPT, 5, square()),
                attr::TRAFIC,
                AttrValue::Enum(3),
            ),
            attr::ORIENT,
            AttrValue::Float(180.0),
        );
        assert_eq!(
            one(route).unwrap().meaning,
            "deep-water route, one-way, orientation 180°"
        );
    }

    #[test]
    fn sensitive_sea_areas_are_recognised_both_ways() {
        let by_category = with(
            feature(ObjectClass::RESARE, 1, square()),
            attr::CATREA,
            AttrValue::List(vec![28]),
        );
        let a = one(by_category).unwrap();
        assert_eq!(a.kind, AreaKind::SensitiveSea);
        assert_eq!(
            a.meaning,
            "restricted area (particularly sensitive sea area)"
        );
        let by_text = with(
            with(
                feature(ObjectClass::RESARE, 2, square()),
                attr::CATREA,
                AttrValue::List(vec![4]),
            ),
            attr::INFORM,
            text_value("PARTICULARLY SENSITIVE SEA AREA: Wadden Sea"),
        );
        assert_eq!(one(by_text).unwrap().kind, AreaKind::SensitiveSea);
        let reserve = with(
            feature(ObjectClass::RESARE, 3, square()),
            attr::CATREA,
            AttrValue::List(vec![4]),
        );
        assert_eq!(one(reserve).unwrap().kind, AreaKind::Restricted);
    }

    #[test]
    fn points_of_area_only_classes_and_others_are_not_areas() {
        let mut stake = feature(
            ObjectClass::FSHFAC,
            1,
            Geometry::Point(LonLat::new(0.5, 0.5)),
        );
        stake.prim = Primitive::Point;
        assert_eq!(one(stake), None);
        assert!(one(feature(ObjectClass::FSHFAC, 2, square())).is_some());
        assert_eq!(one(feature(ObjectClass::DEPARE, 3, square())), None);
        let chart = Chart::default();
        assert_eq!(special_area(&chart, 0), None);
        let chart = Chart {
            features: vec![feature(ObjectClass::CTNARE, 4, Geometry::None)],
            ..Chart::default()
        };
        assert!(special_areas(&chart).is_empty());
    }

    fn along(h: Option<LaneHeading>) -> Option<f64> {
        match h? {
            LaneHeading::Along { off } => Some(off),
            _ => None,
        }
    }

    #[test]
    fn lane_heading_at_the_boundaries() {
        assert_eq!(along(lane_heading(42.0, 42.0)), Some(0.0));
        assert_eq!(along(lane_heading(42.0, 87.0)), Some(45.0));
        assert_eq!(along(lane_heading(42.0, -3.0)), Some(-45.0));
        assert_eq!(
            lane_heading(42.0, 87.5),
            Some(LaneHeading::Across {
                off_perpendicular: 44.5
            })
        );
        assert_eq!(
            lane_heading(42.0, 132.0),
            Some(LaneHeading::Across {
                off_perpendicular: 0.0
            })
        );
        assert_eq!(
            lane_heading(42.0, 312.0),
            Some(LaneHeading::Across {
                off_perpendicular: 0.0
            })
        );
        // Past the right angle, slanting against the flow: still a crossing.
        assert_eq!(
            lane_heading(42.0, 132.5),
            Some(LaneHeading::Across {
                off_perpendicular: 0.5
            })
        );
        assert_eq!(
            lane_heading(42.0, 311.5),
            Some(LaneHeading::Across {
                off_perpendicular: 0.5
            })
        );
        assert_eq!(
            lane_heading(42.0, 176.5),
            Some(LaneHeading::Across {
                off_perpendicular: 44.5
            })
        );
        assert_eq!(
            lane_heading(42.0, 177.0),
            Some(LaneHeading::Against { off: 135.0 })
        );
        assert_eq!(
            lane_heading(42.0, 267.0),
            Some(LaneHeading::Against { off: -135.0 })
        );
        assert_eq!(
            lane_heading(42.0, 222.0),
            Some(LaneHeading::Against { off: 180.0 })
        );
    }

    #[test]
    fn lane_heading_wraps_at_north() {
        assert_eq!(along(lane_heading(350.0, 10.0)), Some(20.0));
        assert_eq!(along(lane_heading(10.0, 350.0)), Some(-20.0));
        assert_eq!(along(lane_heading(0.0, 360.0)), Some(0.0));
        assert_eq!(along(lane_heading(360.0, 45.0)), Some(45.0));
        assert_eq!(along(lane_heading(-10.0, 395.0)), Some(45.0));
        assert_eq!(
            lane_heading(355.0, 85.0),
            Some(LaneHeading::Across {
                off_perpendicular: 0.0
            })
        );
        assert_eq!(
            lane_heading(355.0, 86.0),
            Some(LaneHeading::Across {
                off_perpendicular: 1.0
            })
        );
        assert_eq!(
            lane_heading(355.0, 130.0),
            Some(LaneHeading::Against { off: 135.0 })
        );
        assert_eq!(
            lane_heading(5.0, 185.0),
            Some(LaneHeading::Against { off: 180.0 })
        );
        assert_eq!(
            lane_heading(185.0, 5.0),
            Some(LaneHeading::Against { off: 180.0 })
        );
        assert_eq!(lane_heading(f64::NAN, 5.0), None);
        assert_eq!(lane_heading(5.0, f64::INFINITY), None);
        assert_eq!(along(lane_heading_with(0.0, 10.0, 10.0)), Some(10.0));
        assert_eq!(
            lane_heading_with(0.0, 10.5, 10.0),
            Some(LaneHeading::Across {
                off_perpendicular: 79.5
            })
        );
        assert_eq!(
            lane_heading_with(0.0, 169.5, 10.0),
            Some(LaneHeading::Across {
                off_perpendicular: 79.5
            })
        );
        assert_eq!(
            lane_heading_with(0.0, 170.0, 10.0),
            Some(LaneHeading::Against { off: 170.0 })
        );
        assert_eq!(along(lane_heading_with(0.0, 90.0, 200.0)), Some(90.0));
        // A tolerance of 90°: along up to the right angle, against beyond, never across.
        assert_eq!(
            lane_heading_with(0.0, 90.5, 90.0),
            Some(LaneHeading::Against { off: 90.5 })
        );
        // A tolerance of 0°: only the exact directions are along and against.
        assert_eq!(
            lane_heading_with(0.0, 179.0, 0.0),
            Some(LaneHeading::Across {
                off_perpendicular: 89.0
            })
        );
        assert_eq!(
            lane_heading_with(0.0, 180.0, 0.0),
            Some(LaneHeading::Against { off: 180.0 })
        );
    }
}
