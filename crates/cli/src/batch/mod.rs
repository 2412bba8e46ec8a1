//! `plan batch`: the routes of a table of pairs, one grid per vessel, planned over all cores;
//! one JSON line per row on stdout, in the rows' order, and each route's GeoJSON on request.
//!
//! The rows are read and grouped by the facade ([`encroute::batch`]). [`grid`] builds each
//! vessel's grid and hands its pairs to [`encroute::batch::plan_each`] a chunk at a time;
//! without a cell size, [`portfolio`] plans them through the portfolio's windows, as `plan
//! route DIR` does. [`output`] writes the answers: [`lines`] keeps them in order,
//! [`progress`] shows the bar and the tally.

mod grid;
mod lines;
mod output;
mod portfolio;
mod progress;

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use clap::Args;
use encroute::batch::{parse_pairs, profiles, read_pairs, PairRow, Pairs};
use encroute::grid::VesselProfile;
use encroute::s57::LonLat;
use serde_json::Value;

use crate::common::{ChartArgs, Context, GridArgs, VesselArgs};
use crate::failure::{Exit, Failure};
use crate::search_args::SearchArgs;
use crate::zone_args::ZoneArgs;
use output::Output;

/// Rows handed to the planning threads at a time: enough to keep every core busy, few enough
/// that lines come out steadily.
const CHUNK: usize = 256;

/// Options of `plan batch`.
#[derive(Debug, Args)]
#[command(after_help = "\
PAIRS is a CSV table whose first line names its columns, or JSON lines (one object per line):
from_lat, from_lon, to_lat, to_lon in decimal degrees, and optionally id, draft, ukc and
clearance (metres; each replaces --draft, --ukc or --clearance for its row). Other columns are
not read (the command says which). With --cell, --cell-deg or --bbox, one grid is built for
each distinct vessel, once, and its pairs are planned in parallel on all cores (--threads to
choose). Without them, as `plan route` without them, the charts are opened as a portfolio and
each pair follows the charts' own scales through its windows (every route builds its own).

Each row gets one line on stdout, in the rows' order: {\"id\", \"line\", then every key of
`plan route --json` (distance_nm, waypoints, cost, grid, files, ...)} for a route, or
{\"id\", \"line\", \"error\", \"kind\", \"exit\"} for a row without one: the sentence `plan route`
would print, the kind of failure (option, grid, endpoint, no_route) and the exit code `plan
route` would end with. A bad row never stops the others. The id is the row's own (a string in
a CSV, as given in JSON lines) or the row's number when the file has none; line is the line
of the file the row starts on.

The command exits 0 when it answered every row; 2 for a PAIRS file it cannot read or a table
without the four position columns, 3 for charts it cannot read, 6 when stdout or a GeoJSON
file cannot be written. --geojson-dir writes the directory whole or not at all.

Examples:
  plan batch pairs.csv tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2.5 --ukc 0.5 --cell 50 > routes.jsonl
  plan batch pairs.csv tests/data/noaa --draft 2.5 > routes.jsonl
  generate-pairs | plan batch - tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2 --cell 50
  plan batch pairs.jsonl tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2 --cell 50 --algorithm fast --threads 2 --geojson-dir routes")]
pub struct BatchArgs {
    /// The pairs: a CSV table (id,from_lat,from_lon,to_lat,to_lon[,draft,ukc,clearance]) or
    /// JSON lines with the same keys; `-` reads them from standard input.
    #[arg(value_name = "PAIRS")]
    pub pairs: PathBuf,
    #[command(flatten)]
    pub charts: ChartArgs,
    #[command(flatten)]
    pub vessel: VesselArgs,
    #[command(flatten)]
    pub zones: ZoneArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    #[command(flatten)]
    pub search: SearchArgs,
    /// Write each route as GeoJSON (as `plan route --out` writes it) to DIR/ID.geojson; DIR
    /// must not exist or be empty, and every row's id must be different and name a file
    /// (letters, digits, '.', '-', '_').
    #[arg(long, value_name = "DIR")]
    pub geojson_dir: Option<PathBuf>,
    /// Plan on this many threads (default: one per core).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
}

/// Runs `plan batch`.
pub fn run(args: &BatchArgs, ctx: &Context) -> Result<(), Failure> {
    let pairs = read(&args.pairs)?;
    let names = match &args.geojson_dir {
        Some(_) => Some(file_names(&pairs.rows)?),
        None => None,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.map_or(0, usize::from))
        .build()
        .map_err(|e| Failure::new(Exit::Internal, e))?;
    let run = Run {
        args,
        ctx,
        rows: &pairs.rows,
        base: args.zones.apply(args.vessel.profile())?,
        names: names.as_deref(),
    };
    for column in &pairs.unused {
        ctx.note(format!(
            "{}: column \"{column}\" is not read",
            args.pairs.display()
        ));
    }
    pool.install(|| run.all())
}

/// The rows of the pairs file, or of standard input for `-`.
fn read(path: &Path) -> Result<Pairs, Failure> {
    if path.as_os_str() != "-" {
        return read_pairs(path).map_err(Failure::usage);
    }
    let mut bytes = Vec::new();
    std::io::stdin()
        .read_to_end(&mut bytes)
        .map_err(|e| Failure::usage(format!("cannot read the pairs from standard input: {e}")))?;
    parse_pairs(&bytes, "standard input").map_err(Failure::usage)
}

/// One run of the command over the rows of a file.
pub struct Run<'a> {
    args: &'a BatchArgs,
    ctx: &'a Context,
    rows: &'a [PairRow],
    /// The batch's vessel (--draft, --ukc, --clearance, the rules and zones).
    base: VesselProfile,
    /// The GeoJSON file name of each row, with --geojson-dir.
    names: Option<&'a [Option<String>]>,
}

impl Run<'_> {
    /// Answers every row: the charts opened (decoded for one grid per vessel, or indexed as a
    /// portfolio without a cell size), then the rows that cannot be used, then each vessel's
    /// rows.
    fn all(&self) -> Result<(), Failure> {
        if self.args.grid.follows_charts() {
            let env =
                crate::voyage::open_portfolio(&self.args.charts, self.base.clone(), self.ctx)?;
            let mut out = Output::new(self)?;
            portfolio::plan_all(self, env, &mut out)?;
            out.finish()
        } else {
            let opened = self.args.charts.open(self.ctx)?;
            self.args
                .charts
                .refuse_stale(&opened.chart.problems, self.ctx)?;
            let mut out = Output::new(self)?;
            grid::plan_all(self, opened.chart, &mut out)?;
            out.finish()
        }
    }

    /// The files the run reads (the pairs, charts and zones), which no output may replace.
    fn inputs(&self) -> encroute::inputs::Inputs {
        let mut inputs = self.args.charts.inputs();
        self.args.zones.add_inputs(&mut inputs);
        inputs.add(&self.args.pairs);
        inputs
    }

    /// The rows that can be planned, grouped by vessel ([`profiles`]).
    fn profiles(&self) -> Vec<(VesselProfile, Vec<usize>)> {
        profiles(&self.base, self.rows)
    }

    /// The endpoints of the rows `chunk` (rows that can be planned).
    fn ends(&self, chunk: &[usize]) -> Vec<(LonLat, LonLat)> {
        chunk
            .iter()
            .filter_map(|&i| self.rows[i].pair.as_ref().ok())
            .map(|p| (p.from, p.to))
            .collect()
    }
}

/// The vessel in words: `draft 2.5 m, UKC 0.5 m, clearance 0 m` (and `, turn radius 300 m`
/// when it has one).
fn vessel_text(v: &VesselProfile) -> String {
    let turn = if v.turn_radius > 0.0 {
        format!(", turn radius {} m", v.turn_radius)
    } else {
        String::new()
    };
    format!(
        "draft {} m, UKC {} m, clearance {} m{turn}",
        v.draft, v.ukc, v.clearance
    )
}

/// The GeoJSON file name of each row that can be planned (`ID.geojson`).
///
/// # Errors
/// A usage failure naming the line of an id that cannot name a file, or that another row has.
fn file_names(rows: &[PairRow]) -> Result<Vec<Option<String>>, Failure> {
    let mut seen: HashMap<String, u64> = HashMap::new();
    let mut names = Vec::with_capacity(rows.len());
    for row in rows {
        if row.pair.is_err() {
            names.push(None);
            continue;
        }
        let id = id_text(&row.id);
        if !names_a_file(&id) {
            return Err(Failure::usage(format!(
                "line {}: id \"{id}\" cannot name a file in --geojson-dir: use letters, digits, '.', '-' and '_' (not first '.')",
                row.line
            )));
        }
        // Some file systems do not tell "A.geojson" from "a.geojson".
        if let Some(first) = seen.insert(id.to_ascii_lowercase(), row.line) {
            return Err(Failure::usage(format!(
                "line {}: id \"{id}\" is also the id of line {first} (ids that differ only in case count as one); --geojson-dir writes one file per id, so every row needs its own",
                row.line
            )));
        }
        names.push(Some(format!("{id}.geojson")));
    }
    Ok(names)
}

/// An id as text: a string as it is, a number as JSON writes it.
fn id_text(id: &Value) -> String {
    match id {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Whether `id` is a safe file name stem on every system.
fn names_a_file(id: &str) -> bool {
    !id.is_empty()
        && id.len() <= 200
        && !id.starts_with('.')
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'))
}

#[cfg(test)]
mod tests {
    use super::*;
    use encroute::batch::parse_pairs;

    #[test]
    fn ids_must_name_files_once_each_with_a_geojson_dir() {
        let rows = |text: &str| parse_pairs(text.as_bytes(), "p.csv").unwrap().rows;
        let ok =
            rows("id,from_lat,from_lon,to_lat,to_lon\na-1,1,2,3,4\nb_2.x,1,2,3,4\nbad/,95,2,3,4\n");
        let names = file_names(&ok).unwrap();
        assert_eq!(
            names,
            vec![
                Some("a-1.geojson".into()),
                Some("b_2.x.geojson".into()),
                None
            ]
        );
        let e =
            file_names(&rows("id,from_lat,from_lon,to_lat,to_lon\n../x,1,2,3,4\n")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("line 2: id \"../x\" cannot name a file"),
            "{e}"
        );
        let e = file_names(&rows(
            "id,from_lat,from_lon,to_lat,to_lon\na,1,2,3,4\nA,1,2,3,4\n",
        ))
        .unwrap_err();
        assert!(e.to_string().contains("is also the id of line 2"), "{e}");
        // Without ids the rows' numbers name the files.
        let numbered = file_names(&rows("from_lat,from_lon,to_lat,to_lon\n1,2,3,4\n")).unwrap();
        assert_eq!(numbered, vec![Some("1.geojson".into())]);
    }
}
