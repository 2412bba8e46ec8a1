//! `plan info DIR`: a portfolio at a glance, from its index alone (no feature is decoded):
//! cells by usage band, editions and updates, coverage, the cells left out (cancelled, and
//! older copies of a cell superseded by a newer one), and the problems of the exchange sets.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;

use encroute::portfolio::{IndexedCell, Portfolio, PortfolioOptions};
use encroute::s57::{Problem, Severity};
use serde_json::{json, Value};

use crate::common::{millis, Context};
use crate::failure::{Exit, Failure, OrExit};
use crate::info::{date, usage_name};
use encroute::numbers::{scale, thousands};

/// Indexes `paths` as a portfolio and prints it.
pub fn run(
    paths: &[PathBuf],
    json_out: bool,
    max_problems: usize,
    ctx: &Context,
) -> Result<(), Failure> {
    let portfolio = {
        let _spinner = ctx.spinner("indexing the charts");
        Portfolio::open(paths, &PortfolioOptions::default()).map_err(|e| match e {
            encroute::portfolio::Error::Chart(c) => {
                Failure::msg(Exit::Chart, encroute::describe_chart_error(&c))
            }
            other => Failure::msg(Exit::Chart, other),
        })?
    };
    let mut out = std::io::BufWriter::new(crate::stdout::stdout());
    if json_out {
        writeln!(out, "{}", document(&portfolio)).or_exit(Exit::Output)?;
    } else {
        out.write_all(text(&portfolio, max_problems).as_bytes())
            .or_exit(Exit::Output)?;
    }
    out.flush().or_exit(Exit::Output)
}

fn severity(p: &Problem) -> &'static str {
    match p.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

fn cell_json(c: &IndexedCell) -> Value {
    let i = &c.info;
    json!({
        "name": i.name,
        "path": i.path.display().to_string(),
        "updates": i.updates.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "edition": i.edition,
        "update": i.update,
        "issue_date": i.issue_date,
        "update_date": i.update_date,
        "intended_usage": i.intended_usage,
        "scale": i.scale,
        "coverage_polygons": i.coverage.len(),
        "no_data_polygons": c.no_data.len(),
        "coverage_bbox": c.coverage_box.map(|b| b.to_array()),
    })
}

/// `--json`: every cell, the bands, the extent, the index's making and every problem.
fn document(p: &Portfolio) -> Value {
    let stats = p.stats();
    let mut bands: BTreeMap<u8, usize> = BTreeMap::new();
    for c in p.cells() {
        *bands.entry(c.info.intended_usage).or_insert(0) += 1;
    }
    json!({
        "cells": p.cells().iter().map(cell_json).collect::<Vec<_>>(),
        "bands": bands.iter().map(|(b, n)| json!({ "band": b, "usage": usage_name(*b), "cells": n })).collect::<Vec<_>>(),
        "cancelled": p.cancelled().iter().map(|c| json!({
            "name": c.cell.info.name,
            "path": c.cell.info.path.display().to_string(),
            "by": c.cancellation.file.display().to_string(),
            "update": c.cancellation.update,
            "issue_date": c.cancellation.issue_date,
        })).collect::<Vec<_>>(),
        "superseded": p.superseded().iter().map(|c| json!({
            "name": c.cell.info.name,
            "path": c.cell.info.path.display().to_string(),
            "edition": c.version.edition,
            "update": c.version.update,
            "by": c.by.display().to_string(),
            "by_edition": c.by_version.edition,
            "by_update": c.by_version.update,
            "by_cancelled": c.by_version.cancelled,
        })).collect::<Vec<_>>(),
        "extent": p.extent().map(|b| b.to_array()),
        "index": { "cached": stats.cached, "summarised": stats.summarised, "cancelled": stats.cancelled, "superseded": stats.superseded, "time_ms": stats.elapsed.as_secs_f64() * 1000.0 },
        "problems": p.problems().iter().map(|q| json!({
            "severity": severity(q),
            "file": q.file.display().to_string(),
            "record": q.record_name(),
            "field": q.field_name(),
            "message": q.message,
        })).collect::<Vec<_>>(),
    })
}

/// The text: a head line, the bands, one line per cell (those left out too, each under its
/// name), the problems.
fn text(p: &Portfolio, max_problems: usize) -> String {
    let stats = p.stats();
    let superseded = match p.superseded().len() {
        0 => String::new(),
        n => format!(", {} superseded", thousands(n)),
    };
    let mut s = format!(
        "portfolio of {} cells in force ({} cancelled{superseded}), indexed in {} ({} from the cache)\n",
        thousands(p.cells().len()),
        p.cancelled().len(),
        millis(stats.elapsed),
        stats.cached
    );
    if let Some(e) = p.extent() {
        s.push_str(&format!("coverage {e}\n"));
    }
    s.push_str(&bands_text(p));
    s.push_str(
        "\ncell        band  scale        edition  update  issued      updated     coverage\n",
    );
    for (_, row) in rows(p) {
        s.push_str(&row);
    }
    let errors = p
        .problems()
        .iter()
        .filter(|q| q.severity == Severity::Error)
        .count();
    s.push_str(&format!(
        "\nproblems: {errors} error(s), {} warning(s)\n",
        p.problems().len() - errors
    ));
    for q in p.problems().iter().take(max_problems) {
        s.push_str(&format!("  {}: {q}\n", severity(q)));
    }
    if p.problems().len() > max_problems {
        s.push_str(&format!(
            "  … {} more (--problems N or --json)\n",
            p.problems().len() - max_problems
        ));
    }
    s
}

/// The table's lines, by cell name: each cell in force, and under it the copies of it that
/// are left out (stable, so cells of one name stay in discovery order).
fn rows(p: &Portfolio) -> Vec<(String, String)> {
    let mut rows: Vec<(String, String)> = p
        .cells()
        .iter()
        .map(|c| {
            let i = &c.info;
            let line = format!(
                "{:<10}  {:>4}  1:{:<10}  {:>7}  {:>6}  {:<10}  {:<10}  {} polygon(s)\n",
                i.name,
                i.intended_usage,
                thousands(i.scale as usize),
                i.edition,
                i.update,
                date(&i.issue_date),
                if i.update_date.is_empty() {
                    "-".to_string()
                } else {
                    date(&i.update_date)
                },
                i.coverage.len()
            );
            (i.name.clone(), line)
        })
        .collect();
    rows.extend(p.cancelled().iter().map(|c| {
        let line = format!(
            "{:<10}  cancelled by update {} ({}, issued {}): left out\n",
            c.cell.info.name,
            c.cancellation.update,
            c.cancellation.file.display(),
            date(&c.cancellation.issue_date)
        );
        (c.cell.info.name.clone(), line)
    }));
    rows.extend(p.superseded().iter().map(|c| {
        let line = format!(
            "{:<10}  superseded by {} ({}): {} ({}) left out\n",
            c.cell.info.name,
            c.by.display(),
            c.by_version,
            c.cell.info.path.display(),
            c.version
        );
        (c.cell.info.name.clone(), line)
    }));
    rows.sort_by(|a, b| a.0.cmp(&b.0));
    rows
}

/// One line per usage band: cells and the range of scales.
fn bands_text(p: &Portfolio) -> String {
    let mut bands: BTreeMap<u8, (usize, u32, u32)> = BTreeMap::new();
    for c in p.cells() {
        let e = bands
            .entry(c.info.intended_usage)
            .or_insert((0, u32::MAX, 0));
        e.0 += 1;
        e.1 = e.1.min(c.info.scale);
        e.2 = e.2.max(c.info.scale);
    }
    bands
        .iter()
        .map(|(b, (n, lo, hi))| {
            format!(
                "band {b} {:<9} {:>5} cell(s), {} to {}\n",
                usage_name(*b),
                n,
                scale(*lo),
                scale(*hi)
            )
        })
        .collect()
}
