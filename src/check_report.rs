//! The route check's report for every front end: one JSON form (`plan check --json`, and what
//! Python returns) and one text form (what `plan check` prints), both from
//! [`encroute_check::RouteCheck`].
//!
//! JSON keys: `clean` (no danger and no leg outside coverage), `severity` (`"danger"`,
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
//! cell does not chart near them: a danger's fields and `under`, the governing cell).

use std::fmt::Write as _;

use encroute_check::{
    AreaFinding, CoveragePart, DangerFinding, LegCheck, OverheadFinding, Overlap, ReviewFinding,
    RouteCheck, Severity, Side,
};
use encroute_grid::areas::LaneHeading;
use encroute_planner::{Position, METRES_PER_NM};
use serde_json::{json, Value};

use crate::numbers::scale;
use crate::report::LatLon;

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

fn leg_json(leg: &LegCheck) -> Value {
    json!({
        "leg": leg.index + 1,
        "from": LatLon::from(leg.from),
        "to": LatLon::from(leg.to),
        "length_m": leg.length_m,
        "port_m": leg.port_m,
        "starboard_m": leg.starboard_m,
        "dangers": leg.dangers.iter().map(danger_json).collect::<Vec<_>>(),
        "coverage": leg.coverage.iter().map(part_json).collect::<Vec<_>>(),
        "areas": leg.areas.iter().map(area_json).collect::<Vec<_>>(),
        "overhead": leg.overhead.iter().map(overhead_json).collect::<Vec<_>>(),
        "review": leg.review.iter().map(review_json).collect::<Vec<_>>(),
    })
}

/// Every finding of the check as one flat list of records (ready for a data frame): `leg`
/// (1-based), `kind` (`"danger"`, `"outside coverage"`, `"area"`, `"overhead"` or
/// `"review"`), `severity`, `class`,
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
    json!({
        "clean": check.is_clean(),
        "severity": severity_name(check.severity()),
        "overlap": overlap_name(check.overlap),
        "clearance": clearance,
        "legs": check.legs.iter().map(leg_json).collect::<Vec<_>>(),
        "findings": findings_json(check),
    })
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

fn area_line(a: &AreaFinding) -> String {
    let place = if a.crossed {
        "crossed".to_string()
    } else {
        format!("{:.0} m to {}", a.distance_m, side_name(a.side))
    };
    let lane = match a.lane {
        Some(LaneHeading::Against { off }) => {
            format!("; AGAINST the lane's direction of traffic flow ({off:+.0}°)")
        }
        Some(LaneHeading::Across { off_perpendicular }) => {
            format!("; crossing the lane {off_perpendicular:.0}° off a right angle")
        }
        Some(LaneHeading::Along { .. }) => "; along the lane's direction".to_string(),
        _ => String::new(),
    };
    format!(
        "  area    {} RCID {} in {}, {place}: {}{lane}",
        a.class, a.rcid, a.cell, a.meaning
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

fn part_line(p: &CoveragePart) -> String {
    let span = format!("{:.0}–{:.0} m", p.from_m, p.to_m);
    match &p.governing {
        Some(g) => {
            let zoc = if g.catzoc.is_empty() {
                String::new()
            } else {
                let z: Vec<String> = g.catzoc.iter().map(|z| zoc_name(*z)).collect();
                format!(", ZOC {}", z.join("/"))
            };
            format!(
                "  chart   {span}: {} (band {}, {}, edition {} update {}{zoc})",
                g.name,
                g.usage,
                scale(g.scale),
                g.edition,
                g.update
            )
        }
        None => format!("  DANGER  {span}: outside every chart's coverage"),
    }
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

/// The check as text: one block per leg (its charts, then its dangers), the clearance and a
/// verdict.
pub fn check_text(check: &RouteCheck) -> String {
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
        for p in &leg.coverage {
            let _ = writeln!(s, "{}", part_line(p));
        }
        for d in &leg.dangers {
            let _ = writeln!(s, "{}", danger_line(d));
        }
        for a in &leg.areas {
            let _ = writeln!(s, "{}", area_line(a));
        }
        for o in &leg.overhead {
            let _ = writeln!(s, "{}", overhead_line(o));
        }
        for r in &leg.review {
            let _ = writeln!(s, "{}", review_line(r));
        }
    }
    match &check.clearance {
        Some(c) => {
            let d = &c.danger;
            let _ = writeln!(
                s,
                "clearance {:.1} m: {} RCID {} in {} at {} ({}), nearest to leg {}",
                d.distance_m,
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
                "clearance: no danger within {:.0} m of the route",
                encroute_check::CLEARANCE_SEARCH_M
            );
        }
    }
    let review = check.review().count();
    if review > 0 {
        let _ = writeln!(
            s,
            "{review} danger(s) of smaller-scale charts to review: the governing chart does not chart them"
        );
    }
    let areas = check.areas().count();
    if areas > 0 {
        let _ = writeln!(s, "{areas} area(s) with special conditions on the way");
    }
    for (leg, a) in check.against_lanes() {
        let _ = writeln!(
            s,
            "WARNING: leg {} runs against the traffic flow of {} RCID {} in {}",
            leg + 1,
            a.class,
            a.rcid,
            a.cell
        );
    }
    let dangers = check.dangers().count();
    let uncovered = check.uncovered().count();
    if check.is_clean() {
        let _ = writeln!(
            s,
            "clean: no danger in any leg's corridor ({} overlap)",
            overlap_name(check.overlap)
        );
    } else {
        let _ = writeln!(
            s,
            "NOT CLEAN: {dangers} danger(s) in the corridors, {uncovered} part(s) outside coverage ({} overlap)",
            overlap_name(check.overlap)
        );
    }
    s
}
