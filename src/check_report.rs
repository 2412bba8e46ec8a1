//! The route check's report for every front end: one JSON form (`plan check --json`, and what
//! Python returns) and one text form (what `plan check` prints), both from
//! [`encroute_check::RouteCheck`].
//!
//! JSON keys: `clean` (no danger, no leg outside coverage and no zone broken), `obeys_rules`
//! (clean, and no leg against a traffic lane: what `plan check --rules` passes), `severity` (`"danger"`,
//! `"warning"`, `"information"`), `overlap` (`"best-scale"` or `"union"`), `clearance` (the
//! nearest danger to the whole route: `distance_m`, `leg` (1-based), and the danger's fields,
//! or `null` when none lies within [`encroute_check::CLEARANCE_SEARCH_M`]) and `legs`, each
//! with `leg` (1-based), `from`, `to` (`{lat, lon}`), `length_m`, `port_m`, `starboard_m`,
//! `dangers` (`class`, `rcid`, `cell`, `why`, `distance_m`, `crossed`, `side`, `on_danger`,
//! `on_leg`, `along_m`), `coverage` (`from_m`, `to_m`, and `cell` with `name`, `usage`,
//! `scale`, `edition`, `update`, `catzoc`, or `null` outside every chart's coverage) and
//! `areas` (the areas with special conditions the leg crosses or passes within its corridor:
//! `class`, `rcid`, `cell`, `meaning`, `crossed`, `distance_m`, `side`, `along_m`, and `lane`
//! — `heading` `along`, `across` or `against` the direction of traffic flow — or `null`) and
//! `overhead` (what the leg passes under: `class`, `rcid`, `cell`, `what`, `clearance_m` and
//! `clearance_attribute` or `null` when not charted, `open_m`, `air_draft_m`, `margin_m`,
//! `severity`, `on_leg`, `along_m`) and `review` (dangers of smaller-scale cells the governing
//! cell does not chart near them: a danger's fields and `under`, the governing cell) and
//! `zones` (the vessel's keep-out zones entered or passed within their clearance and the
//! keep-in zones left: `name`, `kind` — `"keep-out"` or `"keep-in"` — `what`, `clearance_m`,
//! `distance_m`, `crossed`, `on_leg`, `on_zone`, `along_m`; dangers of the leg).
//!
//! Where the route's waypoints have turn radii ([`encroute_check::turns`]), a leg is checked
//! as it is sailed, along the arcs of its turns: a danger on a turn's arc has `on_turn`, the
//! 1-based number of the waypoint it turns at; each leg has `turns_m` (the lengths of the
//! half arcs it starts and ends on); and `turns` lists every turn measured (`waypoint`,
//! 1-based, `lat`, `lon`, `radius_m`, `checked_m`, `course_change_deg`, `tangent_m`,
//! `severity`: a warning when the arc does not fit its legs and was checked smaller). These
//! keys are left out of a check without turns.

use std::fmt::Write as _;

use encroute_check::{
    AreaFinding, CoveragePart, DangerFinding, LegCheck, OverheadFinding, Overlap, ReviewFinding,
    RouteCheck, Severity, Side, TurnFinding, ZoneFinding,
};
use encroute_grid::areas::LaneHeading;
use encroute_grid::ZoneKind;
use encroute_planner::{Position, METRES_PER_NM};
use serde_json::{json, Value};

use crate::numbers::scale;
use crate::report::{
    area_lines_with, area_reports, grouped, leg_ranges, zoc_line, ClearanceFigure, LatLon,
    LegQuality,
};

/// The name of an overlap policy as the command line spells it.
pub fn overlap_name(overlap: Overlap) -> &'static str {
    match overlap {
        Overlap::Union => "union",
        _ => "best-scale",
    }
}

fn severity_name(s: Severity) -> &'static str {
    match s {
        Severity::Danger => "danger",
        Severity::Warning => "warning",
        _ => "information",
    }
}

fn side_name(s: Side) -> &'static str {
    match s {
        Side::OnLeg => "on the leg",
        Side::Port => "port",
        Side::Starboard => "starboard",
        _ => "ahead",
    }
}

fn danger_json(d: &DangerFinding) -> Value {
    json!({
        "class": d.class.to_string(),
        "rcid": d.rcid,
        "cell": d.cell,
        "why": d.why,
        "distance_m": d.distance_m,
        "crossed": d.crossed,
        "side": side_name(d.side),
        "on_danger": LatLon::from(d.on_danger),
        "on_leg": LatLon::from(d.on_leg),
        "along_m": d.along_m,
    })
}

/// A leg's heading against a lane's direction of traffic flow, as JSON.
fn lane_json(lane: &LaneHeading) -> Value {
    match *lane {
        LaneHeading::Along { off } => json!({ "heading": "along", "off_deg": off }),
        LaneHeading::Across { off_perpendicular } => {
            json!({ "heading": "across", "off_perpendicular_deg": off_perpendicular })
        }
        LaneHeading::Against { off } => json!({ "heading": "against", "off_deg": off }),
    }
}

fn area_json(a: &AreaFinding) -> Value {
    json!({
        "class": a.class.to_string(),
        "rcid": a.rcid,
        "cell": a.cell,
        "meaning": a.meaning,
        "crossed": a.crossed,
        "distance_m": a.distance_m,
        "side": side_name(a.side),
        "along_m": a.along_m,
        "lane": a.lane.as_ref().map(lane_json),
    })
}

fn review_json(r: &ReviewFinding) -> Value {
    let mut d = danger_json(&r.danger);
    if let Value::Object(map) = &mut d {
        map.insert("under".into(), json!(r.under));
    }
    d
}

fn overhead_json(o: &OverheadFinding) -> Value {
    json!({
        "class": o.class.to_string(),
        "rcid": o.rcid,
        "cell": o.cell,
        "what": o.what,
        "clearance_m": o.clearance.map(|c| c.metres),
        "clearance_attribute": o.clearance.map(|c| c.attribute.to_string()),
        "open_m": o.open_m,
        "air_draft_m": o.air_draft_m,
        "margin_m": o.margin_m(),
        "severity": severity_name(o.severity()),
        "on_leg": LatLon::from(o.on_leg),
        "along_m": o.along_m,
    })
}

fn part_json(p: &CoveragePart) -> Value {
    let cell = p.governing.as_ref().map(|g| {
        json!({
            "name": g.name,
            "usage": g.usage,
            "scale": g.scale,
            "edition": g.edition,
            "update": g.update,
            "catzoc": g.catzoc,
        })
    });
    json!({ "from_m": p.from_m, "to_m": p.to_m, "cell": cell })
}

/// The waypoint (0-based) of the turn on whose arc the point `along_m` metres along `leg`
/// lies, if it lies on one.
pub fn turn_at(leg: &LegCheck, along_m: f64) -> Option<usize> {
    let [first, last] = leg.turns_m;
    if first > 0.0 && along_m <= first {
        Some(leg.index)
    } else if last > 0.0 && along_m >= leg.length_m - last {
        Some(leg.index + 1)
    } else {
        None
    }
}

/// The name of a zone's kind in JSON.
fn zone_kind_name(kind: ZoneKind) -> &'static str {
    match kind {
        ZoneKind::KeepOut => "keep-out",
        ZoneKind::KeepIn => "keep-in",
    }
}

fn zone_json(z: &ZoneFinding) -> Value {
    json!({
        "name": z.name,
        "kind": zone_kind_name(z.kind),
        "what": z.what(),
        "clearance_m": z.clearance_m,
        "distance_m": z.distance_m,
        "crossed": z.crossed,
        "on_leg": LatLon::from(z.on_leg),
        "on_zone": LatLon::from(z.on_zone),
        "along_m": z.along_m,
    })
}

/// A zone broken, as a line of the text.
fn zone_line(z: &ZoneFinding) -> String {
    format!("  DANGER  {} at {}", z.what(), Position(z.on_leg))
}

fn leg_json(leg: &LegCheck) -> Value {
    let dangers: Vec<Value> = leg
        .dangers
        .iter()
        .map(|d| {
            let mut v = danger_json(d);
            if let (Some(k), Value::Object(map)) = (turn_at(leg, d.along_m), &mut v) {
                map.insert("on_turn".into(), json!(k + 1));
            }
            v
        })
        .collect();
    let mut v = json!({
        "leg": leg.index + 1,
        "from": LatLon::from(leg.from),
        "to": LatLon::from(leg.to),
        "length_m": leg.length_m,
        "port_m": leg.port_m,
        "starboard_m": leg.starboard_m,
        "dangers": dangers,
        "coverage": leg.coverage.iter().map(part_json).collect::<Vec<_>>(),
        "areas": leg.areas.iter().map(area_json).collect::<Vec<_>>(),
        "overhead": leg.overhead.iter().map(overhead_json).collect::<Vec<_>>(),
        "review": leg.review.iter().map(review_json).collect::<Vec<_>>(),
        "zones": leg.zones.iter().map(zone_json).collect::<Vec<_>>(),
    });
    if let (true, Value::Object(map)) = (leg.turns_m != [0.0, 0.0], &mut v) {
        map.insert("turns_m".into(), json!(leg.turns_m));
    }
    v
}

fn turn_json(t: &TurnFinding) -> Value {
    json!({
        "waypoint": t.waypoint + 1,
        "lat": t.at.lat,
        "lon": t.at.lon,
        "radius_m": t.radius_m,
        "checked_m": t.checked_m,
        "course_change_deg": t.course_change_deg,
        "tangent_m": t.tangent_m,
        "severity": severity_name(t.severity()),
    })
}

/// A turn whose arc does not fit its legs, in words.
fn turn_what(t: &TurnFinding) -> String {
    format!(
        "the turn radius {:.0} m does not fit the legs at waypoint {} (a {:.0}° turn needs {:.0} m of each leg): checked on {:.0} m",
        t.radius_m,
        t.waypoint + 1,
        t.course_change_deg,
        encroute_grid::wheel_over::tangent_length(t.radius_m, t.course_change_deg.to_radians()),
        t.checked_m
    )
}

/// Every finding of the check as one flat list of records (ready for a data frame): `leg`
/// (1-based), `kind` (`"danger"`, `"outside coverage"`, `"zone"`, `"area"`, `"overhead"`,
/// `"review"` or `"turn"`), `severity`, `class` (the zone's name for a zone),
/// `rcid`, `cell`, `what` (why it is a danger, or what the area means), `distance_m`,
/// `crossed`, `lat`, `lon` (a danger's point nearest to the leg, or where the uncovered part
/// begins, where the leg passes under an overhead structure; `null` for an area).
pub fn findings_json(check: &RouteCheck) -> Vec<Value> {
    let mut out = Vec::new();
    for leg in &check.legs {
        let n = leg.index + 1;
        for d in &leg.dangers {
            out.push(json!({
                "leg": n, "kind": "danger", "severity": "danger", "class": d.class.to_string(),
                "rcid": d.rcid, "cell": d.cell, "what": d.why, "distance_m": d.distance_m,
                "crossed": d.crossed, "lat": d.on_danger.lat, "lon": d.on_danger.lon,
            }));
        }
        for p in leg.uncovered() {
            out.push(json!({
                "leg": n, "kind": "outside coverage", "severity": "danger", "class": null,
                "rcid": null, "cell": null, "what": "outside every chart's coverage",
                "distance_m": 0.0, "crossed": true, "lat": p.from.lat, "lon": p.from.lon,
            }));
        }
        for z in &leg.zones {
            out.push(json!({
                "leg": n, "kind": "zone", "severity": "danger", "class": z.name,
                "rcid": null, "cell": null, "what": z.what(), "distance_m": z.distance_m,
                "crossed": z.crossed, "lat": z.on_leg.lat, "lon": z.on_leg.lon,
            }));
        }
        for a in &leg.areas {
            out.push(json!({
                "leg": n, "kind": "area", "severity": "warning", "class": a.class.to_string(),
                "rcid": a.rcid, "cell": a.cell, "what": a.meaning, "distance_m": a.distance_m,
                "crossed": a.crossed, "lat": null, "lon": null,
            }));
        }
        for r in &leg.review {
            let d = &r.danger;
            out.push(json!({
                "leg": n, "kind": "review", "severity": "warning", "class": d.class.to_string(),
                "rcid": d.rcid, "cell": d.cell, "what": review_what(r),
                "distance_m": d.distance_m, "crossed": d.crossed, "lat": d.on_danger.lat,
                "lon": d.on_danger.lon,
            }));
        }
        for o in &leg.overhead {
            out.push(json!({
                "leg": n, "kind": "overhead", "severity": severity_name(o.severity()),
                "class": o.class.to_string(), "rcid": o.rcid, "cell": o.cell,
                "what": overhead_what(o), "distance_m": 0.0, "crossed": true,
                "lat": o.on_leg.lat, "lon": o.on_leg.lon,
            }));
        }
    }
    for t in check.turns.iter().filter(|t| t.is_reduced()) {
        out.push(json!({
            "leg": t.waypoint, "kind": "turn", "severity": "warning", "class": null,
            "rcid": null, "cell": null, "what": turn_what(t), "distance_m": null,
            "crossed": false, "lat": t.at.lat, "lon": t.at.lon,
        }));
    }
    out
}

/// The check as JSON (see the [module](self) for the keys, and [`findings_json`] for
/// `findings`).
pub fn check_json(check: &RouteCheck) -> Value {
    let clearance = check.clearance.as_ref().map(|c| {
        let mut d = danger_json(&c.danger);
        if let Value::Object(map) = &mut d {
            map.insert("leg".into(), json!(c.leg + 1));
        }
        d
    });
    let mut v = json!({
        "clean": check.is_clean(),
        "obeys_rules": check.obeys_rules(),
        "severity": severity_name(check.severity()),
        "overlap": overlap_name(check.overlap),
        "clearance": clearance,
        "legs": check.legs.iter().map(leg_json).collect::<Vec<_>>(),
        "findings": findings_json(check),
    });
    if let (false, Value::Object(map)) = (check.turns.is_empty(), &mut v) {
        map.insert(
            "turns".into(),
            check.turns.iter().map(turn_json).collect::<Vec<_>>().into(),
        );
    }
    v
}

fn danger_line(d: &DangerFinding) -> String {
    finding_line("DANGER", d, &d.why)
}

/// A danger's line: `tag`, where it is against the leg, and `what` about it.
fn finding_line(tag: &str, d: &DangerFinding, what: &str) -> String {
    let place = if d.crossed {
        "crossed".to_string()
    } else {
        format!("{:.1} m to {}", d.distance_m, side_name(d.side))
    };
    format!(
        "  {tag:<8}{} RCID {} in {}, {place} at {}: {what}",
        d.class,
        d.rcid,
        d.cell,
        Position(d.on_danger),
    )
}

/// Why a danger is to be reviewed, in words: `"wreck VALSOU unknown; US5MD1MC (larger scale)
/// governs here and charts no WRECKS near it"`.
fn review_what(r: &ReviewFinding) -> String {
    format!(
        "{}; {} (larger scale) governs here and charts no {} near it",
        r.danger.why, r.under, r.danger.class
    )
}

fn review_line(r: &ReviewFinding) -> String {
    finding_line("review", &r.danger, &review_what(r))
}

/// An overhead crossing in words: `"bridge, vertical clearance VERCLR 12 m, 4 m above the air
/// draft 8 m"`.
fn overhead_what(o: &OverheadFinding) -> String {
    let mut s = match o.clearance {
        Some(c) => format!(
            "{}, vertical clearance {} {} m",
            o.what, c.attribute, c.metres
        ),
        None => format!("{}, vertical clearance not charted", o.what),
    };
    if let Some(open) = o.open_m {
        let _ = write!(s, " (open: {open} m)");
    }
    match (o.margin_m(), o.air_draft_m) {
        (Some(m), Some(air)) if m >= 0.0 => {
            let _ = write!(s, ", {m:.1} m above the air draft {air} m");
        }
        (Some(m), Some(air)) => {
            let _ = write!(s, ", {:.1} m BELOW the air draft {air} m", -m);
        }
        (None, Some(air)) => {
            let _ = write!(s, ", unknown against the air draft {air} m");
        }
        _ => s.push_str(", no air draft given to compare"),
    }
    s
}

fn overhead_line(o: &OverheadFinding) -> String {
    format!(
        "  under   {} RCID {} in {}, at {} ({:.0} m along): {}",
        o.class,
        o.rcid,
        o.cell,
        Position(o.on_leg),
        o.along_m,
        overhead_what(o)
    )
}

/// A part of a leg outside every chart's coverage: `"  DANGER  120–480 m: outside every
/// chart's coverage"`.
fn uncovered_line(p: &CoveragePart) -> String {
    format!(
        "  DANGER  {:.0}–{:.0} m: outside every chart's coverage",
        p.from_m, p.to_m
    )
}

/// The cells governing the route, each once with the zones of confidence of the parts it
/// governs and the legs it governs: `"  chart   US4MD81M (band 4, 1:80,000, edition 3 update
/// 3, ZOC B/C) on legs 1-12"`.
fn chart_lines(check: &RouteCheck) -> Vec<String> {
    let parts = check.legs.iter().flat_map(|leg| {
        leg.coverage
            .iter()
            .filter_map(|p| p.governing.as_ref())
            .map(move |g| {
                (
                    (&g.name, g.usage, g.scale, g.edition, g.update),
                    (leg.index + 1, &g.catzoc),
                )
            })
    });
    grouped(parts)
        .into_iter()
        .map(|((name, usage, scale_denominator, edition, update), on)| {
            let mut catzoc: Vec<u32> = on.iter().flat_map(|(_, z)| z.iter().copied()).collect();
            catzoc.sort_unstable();
            catzoc.dedup();
            let zoc = if catzoc.is_empty() {
                String::new()
            } else {
                let z: Vec<String> = catzoc.iter().map(|z| zoc_name(*z)).collect();
                format!(", ZOC {}", z.join("/"))
            };
            format!(
                "  chart   {name} (band {usage}, {}, edition {edition} update {update}{zoc}) on {}",
                scale(scale_denominator),
                leg_ranges(on.iter().map(|(leg, _)| *leg))
            )
        })
        .collect()
}

/// How the legs that enter a traffic lane head in it, besides against it (which the area's
/// line says already): `"along the lane's direction on legs 3-4, crossing it on leg 7 (at most
/// 12° off a right angle)"`; `None` for an area that is not a lane or that no leg enters.
fn lane_note(check: &RouteCheck, class: &str, rcid: u32, cell: &str) -> Option<String> {
    let headings: Vec<(usize, LaneHeading)> = check
        .areas()
        .filter(|(_, a)| a.rcid == rcid && a.cell == cell && a.class.to_string() == class)
        .filter_map(|(leg, a)| a.lane.map(|h| (leg + 1, h)))
        .collect();
    let along = leg_ranges(
        headings
            .iter()
            .filter(|(_, h)| matches!(h, LaneHeading::Along { .. }))
            .map(|(leg, _)| *leg),
    );
    let across: Vec<(usize, f64)> = headings
        .iter()
        .filter_map(|&(leg, h)| match h {
            LaneHeading::Across { off_perpendicular } => Some((leg, off_perpendicular)),
            _ => None,
        })
        .collect();
    let mut notes: Vec<String> = Vec::new();
    if !along.is_empty() {
        notes.push(format!("along the lane's direction on {along}"));
    }
    if !across.is_empty() {
        let worst = across.iter().map(|(_, off)| *off).fold(0.0, f64::max);
        notes.push(format!(
            "crossing it on {} (at most {worst:.0}° off a right angle)",
            leg_ranges(across.iter().map(|(leg, _)| *leg))
        ));
    }
    (!notes.is_empty()).then(|| notes.join(", "))
}

/// CATZOC as a mariner reads it: A1, A2, B, C, D, U (not assessed).
fn zoc_name(catzoc: u32) -> String {
    match catzoc {
        1 => "A1".into(),
        2 => "A2".into(),
        3 => "B".into(),
        4 => "C".into(),
        5 => "D".into(),
        6 => "U".into(),
        other => other.to_string(),
    }
}

/// The check as text: one block per leg (its dangers, parts outside coverage, overhead
/// structures and dangers to review), then what the route meets on many legs, each once with
/// the legs it touches: the governing charts, the zones of confidence and the areas with
/// special conditions; then the clearance and a verdict.
pub fn check_text(check: &RouteCheck) -> String {
    text(check, true)
}

/// The check as text after the route report of the same check (`plan route --check`): as
/// [`check_text`] without the zones of confidence and the areas, which the report above it
/// ([`RouteReport::findings_lines`](crate::report::RouteReport::findings_lines)) gives in the
/// same words.
pub fn check_text_after_report(check: &RouteCheck) -> String {
    text(check, false)
}

/// The check as text, with or without the zones and areas.
fn text(check: &RouteCheck, zones_and_areas: bool) -> String {
    let mut s = String::new();
    for leg in &check.legs {
        let _ = writeln!(
            s,
            "leg {} {} → {}, {:.2} NM, corridor {:.0} m to port, {:.0} m to starboard",
            leg.index + 1,
            Position(leg.from),
            Position(leg.to),
            leg.length_m / METRES_PER_NM,
            leg.port_m,
            leg.starboard_m
        );
        for d in &leg.dangers {
            let turn = turn_at(leg, d.along_m)
                .map(|k| format!(" (on the arc of the turn at waypoint {})", k + 1))
                .unwrap_or_default();
            let _ = writeln!(s, "{}{turn}", danger_line(d));
        }
        for p in leg.coverage.iter().filter(|p| p.governing.is_none()) {
            let _ = writeln!(s, "{}", uncovered_line(p));
        }
        for z in &leg.zones {
            let _ = writeln!(s, "{}", zone_line(z));
        }
        for o in &leg.overhead {
            let _ = writeln!(s, "{}", overhead_line(o));
        }
        for r in &leg.review {
            let _ = writeln!(s, "{}", review_line(r));
        }
    }
    let _ = writeln!(s, "charts:");
    for line in chart_lines(check) {
        let _ = writeln!(s, "{line}");
    }
    if zones_and_areas {
        let quality: Vec<LegQuality> = check.legs.iter().map(LegQuality::of).collect();
        let _ = writeln!(s, "{}", zoc_line(&quality));
        let lanes = |class: &str, rcid: u32, cell: &str| lane_note(check, class, rcid, cell);
        for line in area_lines_with(&area_reports(check), lanes) {
            let _ = writeln!(s, "{line}");
        }
    }
    match &check.clearance {
        Some(c) => {
            let d = &c.danger;
            let _ = writeln!(
                s,
                "{}: {} RCID {} in {} at {} ({}), nearest to leg {}",
                ClearanceFigure::Danger(d.distance_m),
                d.class,
                d.rcid,
                d.cell,
                Position(d.on_danger),
                d.why,
                c.leg + 1
            );
        }
        None => {
            let _ = writeln!(
                s,
                "{}: no danger of the charts within that distance of the route",
                ClearanceFigure::Beyond(encroute_check::CLEARANCE_SEARCH_M)
            );
        }
    }
    if !check.turns.is_empty() {
        let radii: Vec<f64> = check.turns.iter().map(|t| t.radius_m).collect();
        let (lo, hi) = radii.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &r| {
            (lo.min(r), hi.max(r))
        });
        let radius = if lo == hi {
            format!("{lo:.0} m")
        } else {
            format!("{lo:.0}–{hi:.0} m")
        };
        let _ = writeln!(
            s,
            "{} turn(s) checked along their arcs (radius {radius}), not at the corners",
            check.turns.len()
        );
    }
    for t in check.turns.iter().filter(|t| t.is_reduced()) {
        let _ = writeln!(s, "WARNING: {}", turn_what(t));
    }
    let review = check.review().count();
    if review > 0 {
        let _ = writeln!(
            s,
            "{review} danger(s) of smaller-scale charts to review: the governing chart does not chart them"
        );
    }
    let against = check
        .against_lanes()
        .map(|(leg, a)| ((a.class, a.rcid, a.cell.as_str()), leg + 1));
    for ((class, rcid, cell), legs) in grouped(against) {
        let one = legs.len() == 1;
        let _ = writeln!(
            s,
            "WARNING: {} run{} against the traffic flow of {class} RCID {rcid} in {cell}",
            leg_ranges(legs),
            if one { "s" } else { "" },
        );
    }
    let dangers = check.dangers().count();
    let uncovered = check.uncovered().count();
    let zones = match check.zones().count() {
        0 => String::new(),
        n => format!(", {n} zone(s) broken"),
    };
    if check.is_clean() {
        let _ = writeln!(
            s,
            "clean: no danger in any leg's corridor ({} overlap)",
            overlap_name(check.overlap)
        );
    } else {
        let _ = writeln!(
            s,
            "NOT CLEAN: {dangers} danger(s) in the corridors, {uncovered} part(s) outside coverage{zones} ({} overlap)",
            overlap_name(check.overlap)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute_check::{Clearance, GoverningCell};
    use encroute_grid::areas::AreaKind;
    use encroute_s57::{LonLat, ObjectClass};

    fn lane(lane: Option<LaneHeading>) -> AreaFinding {
        AreaFinding {
            chart: 0,
            feature: 7,
            class: ObjectClass::TSSLPT,
            rcid: 12,
            cell: "ZZ5TSS01".into(),
            kind: AreaKind::TrafficLane,
            meaning: "traffic separation scheme lane, direction 045°".into(),
            crossed: true,
            distance_m: 0.0,
            side: Side::OnLeg,
            along_m: 0.0,
            lane,
        }
    }

    fn part(catzoc: Option<Vec<u32>>) -> CoveragePart {
        CoveragePart {
            from: LonLat::new(2.0, 51.5),
            to: LonLat::new(2.01, 51.5),
            from_m: 0.0,
            to_m: 700.0,
            governing: catzoc.map(|catzoc| GoverningCell {
                chart: 0,
                cell: 0,
                name: "ZZ5TSS01".into(),
                usage: 5,
                scale: 50_000,
                edition: 2,
                update: 1,
                catzoc,
            }),
        }
    }

    /// Six legs: the lane entered along its direction on legs 2-3, crossed on 4, sailed
    /// against on 5 and 6; leg 6 leaves the chart's coverage at its end.
    fn six_legs() -> RouteCheck {
        let headings = [
            None,
            Some(LaneHeading::Along { off: 3.0 }),
            Some(LaneHeading::Along { off: -2.0 }),
            Some(LaneHeading::Across {
                off_perpendicular: 7.0,
            }),
            Some(LaneHeading::Against { off: 170.0 }),
            Some(LaneHeading::Against { off: 175.0 }),
        ];
        let legs = headings
            .iter()
            .enumerate()
            .map(|(i, &h)| {
                let mut coverage = vec![part(Some(vec![if i < 3 { 2 } else { 4 }]))];
                if i == 5 {
                    coverage.push(part(None));
                }
                LegCheck {
                    index: i,
                    from: LonLat::new(2.0 + 0.01 * i as f64, 51.5),
                    to: LonLat::new(2.01 + 0.01 * i as f64, 51.5),
                    length_m: 700.0,
                    port_m: 30.0,
                    starboard_m: 30.0,
                    dangers: vec![],
                    areas: h.map(|h| lane(Some(h))).into_iter().collect(),
                    overhead: vec![],
                    zones: vec![],
                    review: vec![],
                    coverage,
                    turns_m: [0.0, 0.0],
                }
            })
            .collect();
        RouteCheck {
            overlap: Overlap::BestScale,
            legs,
            turns: vec![],
            clearance: None::<Clearance>,
        }
    }

    #[test]
    fn the_check_names_each_chart_zone_and_area_once_with_its_legs() {
        let check = six_legs();
        let text = check_text(&check);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.iter().filter(|l| l.starts_with("leg ")).count(), 6);
        let chart = lines.iter().filter(|l| l.starts_with("  chart   ")).count();
        assert_eq!(chart, 1, "{text}");
        assert!(
            text.contains(
                "  chart   ZZ5TSS01 (band 5, 1:50,000, edition 2 update 1, ZOC A2/C) on legs 1-6"
            ),
            "{text}"
        );
        assert!(
            text.contains("zones of confidence: A2 on legs 1-3; C on legs 4-6\n"),
            "{text}"
        );
        assert!(
            text.contains("1 area(s) with special conditions on the way:\n"),
            "{text}"
        );
        assert!(
            text.contains(
                "  TSSLPT RCID 12 in ZZ5TSS01, crossed by legs 2-6, AGAINST the lane's direction of \
                 traffic flow on legs 5-6, along the lane's direction on legs 2-3, crossing it on \
                 leg 4 (at most 7° off a right angle): traffic separation scheme lane, direction 045°\n"
            ),
            "{text}"
        );
        assert!(
            text.contains(
                "WARNING: legs 5-6 run against the traffic flow of TSSLPT RCID 12 in ZZ5TSS01\n"
            ),
            "{text}"
        );
        // The part of leg 6 outside coverage stays in its leg's block.
        let leg6 = lines.iter().position(|l| l.starts_with("leg 6 ")).unwrap();
        assert_eq!(
            lines[leg6 + 1],
            "  DANGER  0–700 m: outside every chart's coverage"
        );
        assert!(text.contains("clearance over 18520 m: no danger"), "{text}");
        // After the route's report, the check leaves out the zones and areas it gave.
        let after = check_text_after_report(&check);
        assert!(!after.contains("zones of confidence") && !after.contains("area(s)"));
        assert!(after.contains("  chart   ZZ5TSS01 ") && after.contains("WARNING: legs 5-6 run"));
    }
}
