//! Everything `plan batch` writes: the lines on stdout in the rows' order, the GeoJSON files
//! of `--geojson-dir` (staged, renamed into place at the end) and the progress and tally on
//! stderr. The two ways of planning ([`super::grid`], [`super::portfolio`]) hand it one
//! [`Outcome`] per row.

use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;

use encroute::export::{geojson, route_name, RouteMeta};
use encroute::fault::Fault;
use encroute::grid::VesselProfile;
use encroute::output::AtomicFiles;
use encroute::planner::Route;
use encroute::report::RouteReport;
use serde_json::Value;

use super::lines::{error_line, route_line, Lines};
use super::progress::Progress;
use super::{vessel_text, Run};
use crate::failure::{Exit, Failure, OrExit};

/// A row's route, ready to be answered: its `plan route --json` document (without `files`),
/// the route as one line of waypoints and its report (for the GeoJSON file).
pub struct Answer {
    pub doc: Value,
    pub route: Route,
    pub report: RouteReport,
}

/// A row's answer: its route, or the kind of failure and `plan route`'s sentence for it.
pub type Outcome = Result<Answer, (Fault, Failure)>;

/// Where the GeoJSON files go while the run lasts, and where they end up.
struct Files {
    group: AtomicFiles,
    staged: PathBuf,
    dir: PathBuf,
}

/// The outputs of one run.
pub struct Output<'r> {
    run: &'r Run<'r>,
    lines: Lines<crate::stdout::Stdout>,
    files: Option<Files>,
    pub progress: Progress,
}

impl<'r> Output<'r> {
    /// The outputs of `run`, with the rows that cannot be used answered already.
    ///
    /// # Errors
    /// An output failure (exit 6) when the --geojson-dir cannot be staged or stdout written.
    pub fn new(run: &'r Run<'r>) -> Result<Self, Failure> {
        let files = match &run.args.geojson_dir {
            Some(dir) => {
                let mut group = AtomicFiles::protecting(&run.inputs());
                let staged = group
                    .stage_dir(dir)
                    .map_err(|e| Failure::new(Exit::Output, e))?;
                Some(Files {
                    group,
                    staged,
                    dir: dir.clone(),
                })
            }
            None => None,
        };
        let mut out = Self {
            run,
            lines: Lines::new(crate::stdout::stdout(), run.rows.len()),
            files,
            progress: Progress::new(run.ctx, run.rows.len()),
        };
        for (i, row) in run.rows.iter().enumerate() {
            if let Err(why) = &row.pair {
                let f = Failure::usage(why);
                out.lines
                    .answer(i, &error_line(&row.id, row.line, Fault::Option, &f));
                out.progress.failed(Fault::Option, false);
            }
        }
        out.lines.flush()?;
        Ok(out)
    }

    /// Answers row `i`: its line, and its GeoJSON file with --geojson-dir.
    ///
    /// # Errors
    /// An output failure (exit 6) when the file cannot be written.
    pub fn answer(&mut self, i: usize, outcome: Outcome) -> Result<(), Failure> {
        let row = &self.run.rows[i];
        let line = match outcome {
            Ok(answer) => {
                let files = self.write_geojson(i, &answer)?;
                let mut doc = answer.doc;
                if let Value::Object(map) = &mut doc {
                    let files = files.iter().map(|p| p.display().to_string()).collect();
                    map.insert("files".into(), files);
                }
                self.progress.route();
                route_line(&row.id, row.line, doc)
            }
            Err((fault, f)) => {
                self.progress.failed(fault, true);
                error_line(&row.id, row.line, fault, &f)
            }
        };
        self.lines.answer(i, &line);
        Ok(())
    }

    /// Answers the rows `members` of `vessel`, whose grid or portfolio cannot be used, with
    /// why.
    ///
    /// # Errors
    /// An output failure (exit 6) when stdout cannot be written.
    pub fn refuse(
        &mut self,
        vessel: &VesselProfile,
        members: &[usize],
        fault: Fault,
        f: &Failure,
    ) -> Result<(), Failure> {
        let n = members.len();
        self.progress
            .note(format!("{n} pairs for {}: {f}", vessel_text(vessel)));
        for &i in members {
            let row = &self.run.rows[i];
            self.lines
                .answer(i, &error_line(&row.id, row.line, fault, f));
            self.progress.failed(fault, false);
        }
        self.flush()
    }

    /// Writes the lines every row before them has.
    ///
    /// # Errors
    /// An output failure (exit 6) when stdout cannot be written.
    pub fn flush(&mut self) -> Result<(), Failure> {
        self.lines.flush()
    }

    /// Writes the last lines, renames the GeoJSON directory into place and prints the tally.
    ///
    /// # Errors
    /// An output failure (exit 6) when stdout or the directory cannot be written.
    pub fn finish(mut self) -> Result<(), Failure> {
        self.flush()?;
        if let Some(f) = self.files.take() {
            f.group
                .commit()
                .map_err(|e| Failure::new(Exit::Output, e))?;
            self.progress.note(format!("wrote {}", f.dir.display()));
        }
        self.progress.finish(rayon::current_num_threads());
        Ok(())
    }

    /// Writes row `i`'s route to the staged directory as `plan route --out` does (named by the
    /// row's endpoints); the path it will have once the run is done.
    fn write_geojson(&mut self, i: usize, answer: &Answer) -> Result<Vec<PathBuf>, Failure> {
        let (Some(files), Some(names)) = (self.files.as_ref(), self.run.names) else {
            return Ok(Vec::new());
        };
        let (Some(name), Ok(pair)) = (
            names.get(i).and_then(Option::as_deref),
            &self.run.rows[i].pair,
        ) else {
            return Ok(Vec::new());
        };
        let meta =
            RouteMeta::new(route_name(pair.from, pair.to)).with_report(answer.report.clone());
        let file = File::create(files.staged.join(name)).or_exit(Exit::Output)?;
        geojson::write_route(BufWriter::new(file), &answer.route, &meta).or_exit(Exit::Output)?;
        Ok(vec![files.dir.join(name)])
    }
}
