//! `plan info`: what is in a chart — cells, editions and updates, scale, extent, features per
//! class, and the problems met while decoding.

use crate::zone_args::{zones_extent_json, zones_extent_text, ZoneArgs};
use std::collections::BTreeMap;
use std::io::Write;

use clap::Args;
use encroute::check::{unmatched_dangers, UnmatchedDanger, DEFAULT_RECONCILE_M};
use encroute::fault::Classify;
use encroute::grid::VesselProfile;
use encroute::report::LatLon;
use encroute::s57::{CellInfo, Chart, ObjectClass, Severity};
use serde_json::{json, Value};

use crate::common::{metres, millis, ChartArgs, Context};
use crate::failure::{Exit, Failure, OrExit};
use encroute::numbers::{scale, thousands};

/// Options of `plan info`.
#[derive(Debug, Args)]
#[command(after_help = "\
A directory or CATALOG.031 is shown as a portfolio, from its index (cells by band, editions,
updates, coverage, problems; cached, so a second run is instant); --features decodes it all.

Examples:
  plan info tests/data/noaa-great-lakes/ENC_ROOT
  plan info tests/data/noaa/US4MD81M/US4MD81M.000
  plan info tests/data/noaa/US5AK5SI/US5AK5SI.000 tests/data/noaa/US5AK5SJ/US5AK5SJ.000 --json
  plan info tests/data/noaa/US4MD81M/US4MD81M.000 tests/data/noaa-cells/US5MD1MC/US5MD1MC.000 --draft 2.5 --ukc 0.5")]
pub struct InfoArgs {
    #[command(flatten)]
    charts: ChartArgs,
    /// Print one JSON object instead of text (every problem included).
    #[arg(long)]
    json: bool,
    /// How many problems to list in the text output (all are counted).
    #[arg(long, value_name = "N", default_value_t = 10)]
    problems: usize,
    /// For directories and catalogues too, decode every feature and count them per class
    /// (without it, a directory or catalogue is shown from its index: cells by band,
    /// editions, updates, coverage and problems, without decoding features).
    #[arg(long)]
    features: bool,
    /// With a vessel's draft, also list the dangers of smaller-scale cells under a larger-scale
    /// cell's coverage that the larger-scale cell does not chart within --reconcile-distance:
    /// what a best-scale check or grid leaves out (a directory is then decoded whole).
    #[arg(long, value_name = "M", value_parser = metres)]
    draft: Option<f64>,
    /// Under-keel clearance added to --draft, metres.
    #[arg(long, value_name = "M", value_parser = metres, default_value_t = 0.0, requires = "draft")]
    ukc: f64,
    /// Air draft, metres: bridges and overhead cables lower than it are dangers too.
    #[arg(long, value_name = "M", value_parser = metres, requires = "draft")]
    air_draft: Option<f64>,
    /// How near a danger of the same class in the larger-scale cell must be to match one of a
    /// smaller-scale cell, metres.
    #[arg(long, value_name = "M", value_parser = metres, default_value_t = DEFAULT_RECONCILE_M, requires = "draft")]
    reconcile_distance: f64,
    #[command(flatten)]
    zones: ZoneArgs,
}

fn is_catalog(p: &std::path::Path) -> bool {
    p.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.eq_ignore_ascii_case("CATALOG.031"))
}

/// Intended usage (DSID INTU) in words.
pub fn usage_name(intu: u8) -> &'static str {
    match intu {
        1 => "overview",
        2 => "general",
        3 => "coastal",
        4 => "approach",
        5 => "harbour",
        6 => "berthing",
        _ => "unknown",
    }
}

/// `YYYYMMDD` → `YYYY-MM-DD` (other text is returned as it is).
pub fn date(d: &str) -> String {
    if d.len() == 8 && d.bytes().all(|b| b.is_ascii_digit()) {
        format!("{}-{}-{}", &d[..4], &d[4..6], &d[6..])
    } else {
        d.to_owned()
    }
}

/// Feature counts per class acronym (the number for classes the catalogue does not know), per
/// cell and in total.
fn class_counts(chart: &Chart) -> (Vec<BTreeMap<String, usize>>, BTreeMap<String, usize>) {
    let mut per_cell = vec![BTreeMap::new(); chart.cells.len()];
    let mut total = BTreeMap::new();
    for f in &chart.features {
        let name = class_name(f.objl);
        if let Some(m) = per_cell.get_mut(f.cell) {
            *m.entry(name.clone()).or_insert(0) += 1;
        }
        *total.entry(name).or_insert(0) += 1;
    }
    (per_cell, total)
}

fn class_name(c: ObjectClass) -> String {
    c.to_string()
}

fn cell_json(cell: &CellInfo, classes: &BTreeMap<String, usize>) -> Value {
    json!({
        "name": cell.name,
        "path": cell.path.display().to_string(),
        "updates": cell.updates.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "edition": cell.edition,
        "update": cell.update,
        "issue_date": cell.issue_date,
        "update_date": cell.update_date,
        "intended_usage": cell.intended_usage,
        "scale": cell.scale,
        "comf": cell.comf,
        "somf": cell.somf,
        "bbox": cell.bbox.map(|b| b.to_array()),
        "coverage_polygons": cell.coverage.len(),
        "features": classes.values().sum::<usize>(),
        "classes": classes,
    })
}

/// Runs `plan info`.
pub fn run(args: &InfoArgs, ctx: &Context) -> Result<(), Failure> {
    let portfolio = args
        .charts
        .charts
        .iter()
        .any(|p| p.is_dir() || is_catalog(p));
    let no_zones = args.zones.avoid_area.is_empty() && args.zones.within.is_empty();
    if portfolio && !args.features && args.draft.is_none() && no_zones {
        return crate::portfolio_info::run(&args.charts.charts, args.json, args.problems, ctx);
    }
    let zones = args.zones.apply(VesselProfile::default())?.zones;
    let opened = args.charts.open(ctx)?;
    let chart = &opened.chart;
    let (per_cell, total) = class_counts(chart);
    let errors = chart
        .problems
        .iter()
        .filter(|p| p.severity == Severity::Error)
        .count();
    let unmatched = match args.draft {
        Some(draft) => Some(unmatched(args, draft, chart, ctx)?),
        None => None,
    };
    let mut out = std::io::BufWriter::new(crate::stdout::stdout());
    if args.json {
        let mut doc = json!({
            "cells": chart.cells.iter().zip(&per_cell).map(|(c, k)| cell_json(c, k)).collect::<Vec<_>>(),
            "bbox": chart.bbox().map(|b| b.to_array()),
            "features": chart.features.len(),
            "classes": total,
            "problems": {
                "count": chart.problems.len(),
                "errors": errors,
                "warnings": chart.problems.len() - errors,
                "list": chart.problems.iter().map(|p| json!({
                    "severity": match p.severity { Severity::Error => "error", Severity::Warning => "warning" },
                    "file": p.file.display().to_string(),
                    "record": p.record_name(),
                    "field": p.field_name(),
                    "message": p.message,
                })).collect::<Vec<_>>(),
            },
            "decode_ms": opened.elapsed.as_secs_f64() * 1000.0,
        });
        if let (Some(list), Value::Object(map)) = (&unmatched, &mut doc) {
            map.insert("unmatched".into(), unmatched_json(args, list));
        }
        if let (false, Value::Object(map)) = (zones.is_empty(), &mut doc) {
            map.insert("zones".into(), zones_extent_json(&zones, chart.bbox()));
        }
        serde_json::to_writer_pretty(&mut out, &doc).or_exit(Exit::Output)?;
        writeln!(out).or_exit(Exit::Output)?;
    } else {
        write_text(&mut out, chart, &per_cell, &total, errors, args.problems)
            .or_exit(Exit::Output)?;
        if let Some(list) = &unmatched {
            write_unmatched(&mut out, args, list).or_exit(Exit::Output)?;
        }
        out.write_all(zones_extent_text(&zones, chart.bbox()).as_bytes())
            .or_exit(Exit::Output)?;
    }
    out.flush().or_exit(Exit::Output)?;
    ctx.note(format!("decoded in {}", millis(opened.elapsed)));
    Ok(())
}

/// The dangers of smaller-scale cells that the larger-scale cell over them does not chart.
fn unmatched(
    args: &InfoArgs,
    draft: f64,
    chart: &Chart,
    ctx: &Context,
) -> Result<Vec<UnmatchedDanger>, Failure> {
    let mut vessel = VesselProfile::new(draft).with_ukc(args.ukc);
    if let Some(air) = args.air_draft {
        vessel = vessel.with_air_draft(air);
    }
    let _spinner = ctx.spinner("comparing the dangers of overlapping cells");
    unmatched_dangers(&[chart], &vessel, args.reconcile_distance)
        .map_err(|e| Failure::msg(e.fault().into(), e))
}

fn unmatched_json(args: &InfoArgs, list: &[UnmatchedDanger]) -> Value {
    json!({
        "draft_m": args.draft,
        "ukc_m": args.ukc,
        "air_draft_m": args.air_draft,
        "distance_m": args.reconcile_distance,
        "count": list.len(),
        "list": list.iter().map(|u| json!({
            "class": u.class.to_string(),
            "rcid": u.rcid,
            "cell": u.cell,
            "why": u.why,
            "position": LatLon::from(u.position),
            "point": u.point,
            "under": u.under,
        })).collect::<Vec<_>>(),
    })
}

fn write_unmatched(
    out: &mut impl Write,
    args: &InfoArgs,
    list: &[UnmatchedDanger],
) -> std::io::Result<()> {
    let mut classes: BTreeMap<String, usize> = BTreeMap::new();
    for u in list {
        *classes.entry(u.class.to_string()).or_default() += 1;
    }
    let by_class: Vec<String> = classes.iter().map(|(c, n)| format!("{n} {c}")).collect();
    writeln!(
        out,
        "
unmatched dangers: {} ({}) of smaller-scale cells under a larger-scale cell that charts none of their class within {} m",
        list.len(),
        if by_class.is_empty() { "none".to_string() } else { by_class.join(", ") },
        args.reconcile_distance
    )?;
    for u in list.iter().take(args.problems) {
        writeln!(
            out,
            "  {} RCID {} in {} at {}, under {}: {}",
            u.class,
            u.rcid,
            u.cell,
            encroute::planner::Position(u.position),
            u.under,
            u.why
        )?;
    }
    if list.len() > args.problems {
        writeln!(
            out,
            "  … and {} more (see --problems N or --json)",
            list.len() - args.problems
        )?;
    }
    Ok(())
}

fn write_text(
    out: &mut impl Write,
    chart: &Chart,
    per_cell: &[BTreeMap<String, usize>],
    total: &BTreeMap<String, usize>,
    errors: usize,
    max_problems: usize,
) -> std::io::Result<()> {
    for cell in &chart.cells {
        writeln!(out, "{}", cell.name)?;
        let updates = match cell.updates.len() {
            0 => String::new(),
            1 => " + 1 update".to_owned(),
            n => format!(" + {n} updates"),
        };
        writeln!(out, "  file       {}{updates}", cell.path.display())?;
        let mut edition = format!(
            "  edition    {}, update {}, issued {}",
            cell.edition,
            cell.update,
            date(&cell.issue_date)
        );
        if !cell.update_date.is_empty() {
            edition.push_str(&format!(", updated {}", date(&cell.update_date)));
        }
        writeln!(out, "{edition}")?;
        writeln!(
            out,
            "  scale      {}, intended usage {} ({})",
            scale(cell.scale),
            cell.intended_usage,
            usage_name(cell.intended_usage)
        )?;
        match cell.bbox {
            Some(b) => writeln!(
                out,
                "  bbox       S,W,N,E {},{},{},{}",
                b.south, b.west, b.north, b.east
            )?,
            None => writeln!(out, "  bbox       none (no coordinates)")?,
        }
    }
    writeln!(
        out,
        "\nfeatures: {} in {} classes",
        thousands(chart.features.len()),
        total.len()
    )?;
    let several = chart.cells.len() > 1;
    if several {
        write!(out, "  {:<8}", "class")?;
        for c in &chart.cells {
            write!(out, " {:>9}", c.name)?;
        }
        writeln!(out, " {:>9}  name", "total")?;
    }
    for (class, n) in total {
        write!(out, "  {class:<8}")?;
        if several {
            for cell in per_cell {
                write!(out, " {:>9}", cell.get(class).copied().unwrap_or(0))?;
            }
        }
        let name = ObjectClass::from_acronym(class)
            .and_then(encroute::s57::catalogue::object_class)
            .map_or("", |d| d.name);
        writeln!(out, " {n:>9}  {name}")?;
    }
    writeln!(
        out,
        "\nproblems: {} ({errors} errors, {} warnings)",
        chart.problems.len(),
        chart.problems.len() - errors
    )?;
    for p in chart.problems.iter().take(max_problems) {
        let sev = match p.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        writeln!(out, "  {sev}: {p}")?;
    }
    if chart.problems.len() > max_problems {
        writeln!(
            out,
            "  … and {} more (see --problems N or --json)",
            chart.problems.len() - max_problems
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_and_usage() {
        assert_eq!(date("20240105"), "2024-01-05");
        assert_eq!(date(""), "");
        assert_eq!(date("2024"), "2024");
        assert_eq!(usage_name(5), "harbour");
        assert_eq!(usage_name(9), "unknown");
    }
}
