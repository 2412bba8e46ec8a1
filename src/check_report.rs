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
//! — `heading` `along`, `across` or `against` the direction of traffic flow — or `null`).

use std::fmt::Write as _;

use encroute_check::{
    AreaFinding, CoveragePart, DangerFinding, LegCheck, Overlap, RouteCheck, Severity, Side,
};
use encroute_grid::areas::LaneHeading;
use encroute_planner::{Position, METRES_PER_NM};
use serde_json::{json, Value};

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
    })
}

/// Every finding of the check as one flat list of records (ready for a data frame): `leg`
/// (1-based), `kind` (`"danger"`, `"outside coverage"` or `"area"`), `severity`, `class`,
/// `rcid`, `cell`, `what` (why it is a danger, or what the area means), `distance_m`,
/// `crossed`, `lat`, `lon` (a danger's point nearest to the leg, or where the uncovered part
/// begins; `null` for an area).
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
    let place = if d.crossed {
        "crossed".to_string()
    } else {
        format!("{:.1} m to {}", d.distance_m, side_name(d.side))
    };
    format!(
        "  DANGER  {} RCID {} in {}, {place} at {}: {}",
        d.class,
        d.rcid,
        d.cell,
        Position(d.on_danger),
        d.why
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
                "  chart   {span}: {} (band {}, 1:{}, edition {} update {}{zoc})",
                g.name, g.usage, g.scale, g.edition, g.update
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
    let uncovered = check.legs.iter().flat_map(|l| l.uncovered()).count();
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
