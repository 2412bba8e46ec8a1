//! `plan batch`: the routes of a table of pairs, one grid per vessel, planned over all cores;
//! one JSON line per row on stdout, in the rows' order, and each route's GeoJSON on request.
//!
//! The rows are read and grouped by the facade ([`encroute::batch`]); this module builds
//! each vessel's grid, hands its pairs to [`encroute::batch::plan_each`] a chunk at a time,
//! and writes the answers: [`lines`] keeps them in order, [`progress`] shows the bar and the
//! tally.

mod lines;
mod progress;

use std::collections::HashMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;

use clap::Args;
use encroute::batch::{plan_each, profiles, read_pairs, PairRow, Planned};
use encroute::export::{geojson, route_name, RouteMeta};
use encroute::facade::{cell_size_text, Environment};
use encroute::fault::{Classify, Fault};
use encroute::grid::{GridSpec, VesselProfile};
use encroute::output::AtomicFiles;
use encroute::s57::Chart;
use serde_json::Value;

use crate::common::{ChartArgs, Context, GridArgs, VesselArgs};
use crate::failure::{Exit, Failure, OrExit};
use crate::route::{grid_failure, plan_failure, route_json, with_zones_json};
use crate::search_args::SearchArgs;
use crate::zone_args::ZoneArgs;
use lines::{error_line, route_line, Lines};
use progress::Progress;

/// Rows handed to the planning threads at a time: enough to keep every core busy, few enough
/// that lines come out steadily.
const CHUNK: usize = 256;

/// Options of `plan batch`.
#[derive(Debug, Args)]
#[command(after_help = "\
PAIRS is a CSV table whose first line names its columns, or JSON lines (one object per line):
from_lat, from_lon, to_lat, to_lon in decimal degrees, and optionally id, draft, ukc and
clearance (metres; each replaces --draft, --ukc or --clearance for its row). Other columns are
not read (the command says which). One grid is built for each distinct vessel, once; the pairs
of a grid are planned in parallel on all cores (--threads to choose).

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
  plan batch pairs.csv tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2.5 --ukc 0.5 > routes.jsonl
  plan batch pairs.jsonl tests/data/noaa/US4MD81M/US4MD81M.000 --draft 2 --cell 50 --algorithm fast --threads 2 --geojson-dir routes")]
pub struct BatchArgs {
    /// The pairs: a CSV table (id,from_lat,from_lon,to_lat,to_lon[,draft,ukc,clearance]) or
    /// JSON lines with the same keys.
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
    let pairs = read_pairs(&args.pairs).map_err(Failure::usage)?;
    let names = match &args.geojson_dir {
        Some(_) => Some(file_names(&pairs.rows)?),
        None => None,
    };
    let base = args.zones.apply(args.vessel.profile())?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.map_or(0, usize::from))
        .build()
        .map_err(|e| Failure::new(Exit::Internal, e))?;
    let run = Run {
        args,
        ctx,
        rows: &pairs.rows,
        names: names.as_deref(),
    };
    for column in &pairs.unused {
        ctx.note(format!(
            "{}: column \"{column}\" is not read",
            args.pairs.display()
        ));
    }
    pool.install(|| run.all(&base))
}

/// One run of the command over the rows of a file.
struct Run<'a> {
    args: &'a BatchArgs,
    ctx: &'a Context,
    rows: &'a [PairRow],
    /// The GeoJSON file name of each row, with --geojson-dir.
    names: Option<&'a [Option<String>]>,
}

/// Where the GeoJSON files go while the run lasts, and where they end up.
struct Files {
    group: AtomicFiles,
    staged: PathBuf,
    dir: PathBuf,
}

impl Run<'_> {
    /// Answers every row: the rows that cannot be used, then each vessel's rows on its grid.
    fn all(&self, base: &VesselProfile) -> Result<(), Failure> {
        let opened = self.args.charts.open(self.ctx)?;
        let mut files = self.staged_files()?;
        let mut progress = Progress::new(self.ctx, self.rows.len());
        let stdout = std::io::stdout();
        let mut lines = Lines::new(stdout.lock(), self.rows.len());
        for (i, row) in self.rows.iter().enumerate() {
            if let Err(why) = &row.pair {
                let f = Failure::usage(why);
                lines.answer(i, &error_line(&row.id, row.line, Fault::Option, &f));
                progress.failed(Fault::Option, false);
            }
        }
        lines.flush()?;
        let spec = self.args.grid.spec();
        let mut chart = opened.chart;
        let mut env = None;
        for (vessel, members) in profiles(base, self.rows) {
            progress.doing(format!("building the grid for {}", vessel_text(&vessel)));
            match grid_for(&mut env, &mut chart, vessel.clone(), spec) {
                Ok(env) => {
                    progress.note(grid_text(env, members.len()));
                    let mut batch = Batch {
                        run: self,
                        env,
                        files: files.as_mut(),
                        lines: &mut lines,
                        progress: &mut progress,
                    };
                    batch.plan(&members)?;
                }
                Err(e) => self.refuse(&vessel, &members, e, &mut lines, &mut progress)?,
            }
        }
        lines.flush()?;
        if let Some(f) = files {
            f.group
                .commit()
                .map_err(|e| Failure::new(Exit::Output, e))?;
            progress.note(format!("wrote {}", f.dir.display()));
        }
        progress.finish(rayon::current_num_threads());
        Ok(())
    }

    /// The staged directory of --geojson-dir, if asked for.
    fn staged_files(&self) -> Result<Option<Files>, Failure> {
        let Some(dir) = &self.args.geojson_dir else {
            return Ok(None);
        };
        let mut group = AtomicFiles::new();
        let staged = group
            .stage_dir(dir)
            .map_err(|e| Failure::new(Exit::Output, e))?;
        Ok(Some(Files {
            group,
            staged,
            dir: dir.clone(),
        }))
    }

    /// Answers the rows `members` of `vessel`, whose grid cannot be built, with why.
    fn refuse(
        &self,
        vessel: &VesselProfile,
        members: &[usize],
        e: encroute::Error,
        lines: &mut Lines<impl std::io::Write>,
        progress: &mut Progress,
    ) -> Result<(), Failure> {
        let fault = e.fault();
        let f = match e {
            encroute::Error::Grid(g) => grid_failure(g),
            other => Failure::new(fault.into(), other),
        };
        progress.note(format!(
            "{} pairs for {}: {f}",
            members.len(),
            vessel_text(vessel)
        ));
        for &i in members {
            let row = &self.rows[i];
            lines.answer(i, &error_line(&row.id, row.line, fault, &f));
            progress.failed(fault, false);
        }
        lines.flush()
    }
}

/// The rows of one vessel, planned on its grid.
struct Batch<'r, 'e, W: std::io::Write> {
    run: &'r Run<'r>,
    env: &'e Environment,
    files: Option<&'r mut Files>,
    lines: &'r mut Lines<W>,
    progress: &'r mut Progress,
}

impl<W: std::io::Write> Batch<'_, '_, W> {
    /// Plans the rows `members`, a chunk at a time, and answers each.
    fn plan(&mut self, members: &[usize]) -> Result<(), Failure> {
        let options = self.run.args.search.options();
        let target = self.env.target();
        for chunk in members.chunks(CHUNK) {
            let ends: Vec<_> = chunk
                .iter()
                .filter_map(|&i| self.run.rows[i].pair.as_ref().ok())
                .map(|p| (p.from, p.to))
                .collect();
            let results = plan_each(&target, &ends, &options, &self.progress.ticker());
            for (&i, result) in chunk.iter().zip(results) {
                self.answer(i, result)?;
            }
            self.lines.flush()?;
        }
        Ok(())
    }

    /// Keeps row `i`'s line and writes its GeoJSON file.
    fn answer(
        &mut self,
        i: usize,
        result: Result<Planned, encroute::Error>,
    ) -> Result<(), Failure> {
        let row = &self.run.rows[i];
        let line = match result {
            Ok(planned) => {
                let files = self.write_geojson(i, &planned)?;
                let mut doc = route_json(self.env, &planned.report, &files);
                with_zones_json(&mut doc, &self.env.vessel().zones, Some(self.env.grid()));
                self.progress.route();
                route_line(&row.id, row.line, doc)
            }
            Err(e) => {
                let fault = e.fault();
                let f = plan_failure(self.env, e);
                self.progress.failed(fault, true);
                error_line(&row.id, row.line, fault, &f)
            }
        };
        self.lines.answer(i, &line);
        Ok(())
    }

    /// Writes row `i`'s route to the staged directory as `plan route --out` does (named by the
    /// row's endpoints); the path it will have once the run is done.
    fn write_geojson(&mut self, i: usize, planned: &Planned) -> Result<Vec<PathBuf>, Failure> {
        let (Some(files), Some(names)) = (self.files.as_deref_mut(), self.run.names) else {
            return Ok(Vec::new());
        };
        let Some(name) = names.get(i).and_then(Option::as_deref) else {
            return Ok(Vec::new());
        };
        let Ok(pair) = &self.run.rows[i].pair else {
            return Ok(Vec::new());
        };
        let meta =
            RouteMeta::new(route_name(pair.from, pair.to)).with_report(planned.report.clone());
        let path = files.staged.join(name);
        let file = File::create(&path).or_exit(Exit::Output)?;
        geojson::write_route(BufWriter::new(file), &planned.route, &meta).or_exit(Exit::Output)?;
        Ok(vec![files.dir.join(name)])
    }
}

/// The environment of `vessel`: `env`'s chart with a new grid, or the first environment,
/// built on `chart` (which is given back when that grid cannot be built).
fn grid_for<'e>(
    env: &'e mut Option<Environment>,
    chart: &mut Chart,
    vessel: VesselProfile,
    spec: GridSpec,
) -> Result<&'e Environment, encroute::Error> {
    match env {
        Some(e) => {
            e.regrid(vessel, spec)?;
            Ok(e)
        }
        None => {
            let built =
                Environment::try_new(std::mem::take(chart), vessel, spec).map_err(|failed| {
                    let (given_back, e) = *failed;
                    *chart = given_back;
                    e
                })?;
            Ok(env.insert(built))
        }
    }
}

/// The vessel in words: `draft 2.5 m, UKC 0.5 m, clearance 0 m`.
fn vessel_text(v: &VesselProfile) -> String {
    format!(
        "draft {} m, UKC {} m, clearance {} m",
        v.draft, v.ukc, v.clearance
    )
}

/// The status line of a grid built: its vessel, size and time, and its rows.
fn grid_text(env: &Environment, rows: usize) -> String {
    format!(
        "grid for {}: {} × {} cells of {} built in {}; {rows} pair{}",
        vessel_text(env.vessel()),
        env.grid().width(),
        env.grid().height(),
        cell_size_text(env.spec().cell),
        crate::common::millis(env.timings().grid),
        if rows == 1 { "" } else { "s" }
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
        if let Some(first) = seen.insert(id.clone(), row.line) {
            return Err(Failure::usage(format!(
                "line {}: id \"{id}\" is also the id of line {first}; --geojson-dir writes one file per id, so every row needs its own",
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
            "id,from_lat,from_lon,to_lat,to_lon\na,1,2,3,4\na,1,2,3,4\n",
        ))
        .unwrap_err();
        assert!(e.to_string().contains("is also the id of line 2"), "{e}");
        // Without ids the rows' numbers name the files.
        let numbered = file_names(&rows("from_lat,from_lon,to_lat,to_lon\n1,2,3,4\n")).unwrap();
        assert_eq!(numbered, vec![Some("1.geojson".into())]);
    }
}
