//! The areas that shape a route beyond the dangers, as the route picture ([`super::png`]) draws
//! them: each chart area or line the vessel's area policy keeps out of, prices or prefers
//! ([`AreaPolicy::decide`](encroute_grid::AreaPolicy::decide), the decision the grid was built
//! with), the lanes and roundabouts of traffic separation schemes (whose direction prices
//! every move in them), and the keep-out and keep-in zones given with the vessel.
//!
//! Each is drawn in the colour of its family (caution, restricted or military, traffic scheme,
//! other, zone) and the line of its effect (solid: kept out; dashed: costs more; dotted:
//! preferred; thin: one way), and the legend names each pair that the picture holds.

use encroute_grid::areas::{area_rule, class, AreaKind};
use encroute_grid::policy::Decision;
use encroute_grid::VesselProfile;
use encroute_s57::{Chart, Geometry, LonLat, ObjectClass, Polygon};
use tiny_skia::Pixmap;

use super::draw::{fill, lines_path, polygons_path, stroke, Project};

/// What kind of area it is, for its colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Family {
    /// A caution area (CTNARE).
    Caution,
    /// A restricted area, a sensitive sea area or a military practice area.
    Restricted,
    /// A part of a traffic separation scheme.
    Traffic,
    /// Any other area the policy acts on (marine farms, anchorages, cable areas, …).
    Other,
    /// A keep-out zone given with the vessel.
    KeepOut,
    /// A keep-in zone given with the vessel.
    KeepIn,
}

/// What the rules do with it, for its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Effect {
    /// The route keeps out (the area is a danger of the grid).
    KeptOut,
    /// Moves into it cost more.
    CostsMore,
    /// Moves into it cost less (a preferred charted route).
    Preferred,
    /// Traffic goes one way in it (a lane or roundabout).
    OneWay,
    /// The route keeps inside it.
    KeptIn,
}

/// How an area is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Style {
    /// Outline (and fill) colour.
    pub colour: [u8; 3],
    /// Outline width, pixels.
    pub width: f32,
    /// Dash and gap, pixels; `None`: solid.
    pub dash: Option<(f32, f32)>,
    /// Fill alpha (0: none).
    pub fill_alpha: u8,
}

/// The style of a family's areas of an effect.
pub(crate) fn style(family: Family, effect: Effect) -> Style {
    let colour = match family {
        Family::Caution => [205, 125, 0],
        Family::Restricted => [196, 0, 150],
        Family::Traffic => [110, 50, 190],
        Family::Other => [0, 125, 125],
        Family::KeepOut => [210, 20, 20],
        Family::KeepIn => [0, 140, 60],
    };
    let (width, dash, fill_alpha) = match effect {
        Effect::KeptOut => (2.0, None, 60),
        Effect::CostsMore => (2.0, Some((7.0, 4.0)), 26),
        Effect::Preferred => (2.0, Some((2.0, 3.0)), 20),
        Effect::OneWay => (1.5, None, 34),
        Effect::KeptIn => (2.5, Some((10.0, 4.0)), 0),
    };
    Style {
        colour,
        width,
        dash,
        fill_alpha,
    }
}

/// The legend's words for a family's areas of an effect: `"CAUTION AREA, COSTS MORE"`.
pub(crate) fn label(family: Family, effect: Effect) -> String {
    let what = match family {
        Family::Caution => "CAUTION AREA",
        Family::Restricted => "RESTRICTED / MILITARY AREA",
        Family::Traffic => "TRAFFIC SCHEME",
        Family::Other => "OTHER AREA",
        Family::KeepOut => return "KEEP-OUT ZONE".into(),
        Family::KeepIn => return "KEEP-IN ZONE".into(),
    };
    let how = match effect {
        Effect::KeptOut => "KEPT OUT",
        Effect::CostsMore => "COSTS MORE",
        Effect::Preferred => "PREFERRED",
        Effect::OneWay => "ONE WAY",
        Effect::KeptIn => "KEPT INSIDE",
    };
    format!("{what}, {how}")
}

/// The geometry of an area to draw.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Shape<'a> {
    /// Polygons, filled and outlined.
    Areas(&'a [Polygon]),
    /// Lines (a separation line, a scheme boundary), stroked.
    Lines(&'a [Vec<LonLat>]),
}

/// One area the rules act on.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RuleArea<'a> {
    /// Its family.
    pub family: Family,
    /// What the rules do with it.
    pub effect: Effect,
    /// Its geometry.
    pub shape: Shape<'a>,
}

/// The family of a chart class.
fn family(c: ObjectClass) -> Family {
    match area_rule(c).map(|r| r.kind) {
        Some(AreaKind::Caution) => Family::Caution,
        Some(AreaKind::Restricted | AreaKind::SensitiveSea | AreaKind::Military) => {
            Family::Restricted
        }
        Some(
            AreaKind::TrafficLane
            | AreaKind::Roundabout
            | AreaKind::SeparationZone
            | AreaKind::SeparationLine
            | AreaKind::SchemeBoundary
            | AreaKind::SchemeCrossing
            | AreaKind::Precautionary
            | AreaKind::InshoreTrafficZone,
        ) => Family::Traffic,
        _ => Family::Other,
    }
}

/// The areas and lines of `chart` that `vessel`'s rules act on, then its zones: in drawing
/// order, zones last.
pub(crate) fn rule_areas<'a>(chart: &'a Chart, vessel: &'a VesselProfile) -> Vec<RuleArea<'a>> {
    let mut out = Vec::new();
    for f in &chart.features {
        let shape = match &f.geometry {
            Geometry::Area(p) => Shape::Areas(p),
            Geometry::Line(l) => Shape::Lines(l),
            _ => continue,
        };
        let effect = match vessel.areas.decide(f) {
            Some(Decision::Block(_)) => Effect::KeptOut,
            Some(Decision::Factor(x)) if x > 1.0 => Effect::CostsMore,
            Some(Decision::Factor(_)) => Effect::Preferred,
            None if f.objl == ObjectClass::TSSLPT || f.objl == class::TSSRON => Effect::OneWay,
            None => continue,
        };
        out.push(RuleArea {
            family: family(f.objl),
            effect,
            shape,
        });
    }
    for (zones, family, effect) in [
        (&vessel.zones.avoid, Family::KeepOut, Effect::KeptOut),
        (&vessel.zones.within, Family::KeepIn, Effect::KeptIn),
    ] {
        out.extend(zones.iter().map(|z| RuleArea {
            family,
            effect,
            shape: Shape::Areas(&z.polygons),
        }));
    }
    out
}

/// The (family, effect) pairs of `areas`, each once, in legend order.
pub(crate) fn kinds(areas: &[RuleArea<'_>]) -> Vec<(Family, Effect)> {
    let mut kinds: Vec<(Family, Effect)> = areas.iter().map(|a| (a.family, a.effect)).collect();
    kinds.sort_unstable();
    kinds.dedup();
    kinds
}

/// Draws `areas`: fills first, then every outline, so that no fill hides an outline.
pub(crate) fn draw_rule_areas(pm: &mut Pixmap, map: &dyn Project, areas: &[RuleArea<'_>]) {
    let paths: Vec<(Style, bool, tiny_skia::Path)> = areas
        .iter()
        .filter_map(|a| {
            let s = style(a.family, a.effect);
            match a.shape {
                Shape::Areas(p) => polygons_path(map, p).map(|path| (s, true, path)),
                Shape::Lines(l) => lines_path(map, l).map(|path| (s, false, path)),
            }
        })
        .collect();
    for (s, filled, path) in &paths {
        if *filled && s.fill_alpha > 0 {
            fill(pm, path, s.colour, s.fill_alpha);
        }
    }
    for (s, _, path) in &paths {
        stroke(pm, path, s.colour, s.width, s.dash);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_grid::{AreaPolicy, AreaSelector, Zone};

    #[test]
    fn the_demo_chart_has_priced_and_blocked_areas_and_zones_come_last() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/noaa/US4MD81M/US4MD81M.000"
        );
        let chart = encroute_s57::open(path).unwrap();
        let square = Polygon {
            exterior: vec![
                LonLat::new(-76.45, 38.68),
                LonLat::new(-76.37, 38.68),
                LonLat::new(-76.37, 38.72),
                LonLat::new(-76.45, 38.68),
            ],
            holes: vec![],
        };
        let vessel =
            VesselProfile::new(2.5).with_keep_out(Zone::new("exercise area", vec![square]));
        let areas = rule_areas(&chart, &vessel);
        let kinds = kinds(&areas);
        assert!(
            kinds.contains(&(Family::Caution, Effect::CostsMore)),
            "{kinds:?}"
        );
        assert!(
            kinds.contains(&(Family::Restricted, Effect::CostsMore)),
            "{kinds:?}"
        );
        assert!(
            kinds.contains(&(Family::KeepOut, Effect::KeptOut)),
            "{kinds:?}"
        );
        assert_eq!(areas.last().map(|a| a.family), Some(Family::KeepOut));
        // Allowing caution areas takes them out of the picture: it draws what the rules do.
        let allowed = VesselProfile::new(2.5)
            .with_areas(AreaPolicy::new().allow("CTNARE".parse::<AreaSelector>().unwrap()));
        let kinds = super::kinds(&rule_areas(&chart, &allowed));
        assert!(!kinds.iter().any(|k| k.0 == Family::Caution), "{kinds:?}");
        assert!(rule_areas(
            &chart,
            &VesselProfile::new(2.5).with_areas(AreaPolicy::off())
        )
        .is_empty());
    }

    #[test]
    fn every_kind_has_words_and_a_line() {
        assert_eq!(
            label(Family::Caution, Effect::CostsMore),
            "CAUTION AREA, COSTS MORE"
        );
        assert_eq!(label(Family::KeepOut, Effect::KeptOut), "KEEP-OUT ZONE");
        assert!(style(Family::Caution, Effect::KeptOut).dash.is_none());
        assert!(style(Family::Caution, Effect::CostsMore).dash.is_some());
    }
}
