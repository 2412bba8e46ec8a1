//! Discover, then load: find the cells of directories, exchange sets and files without reading
//! them, then decode each cell on its own (in parallel), or read only its summary.
//!
//! [`discover`] walks the paths given (following symbolic links, guarded against loops), reads
//! the catalogues (`CATALOG.031`) it meets and lists every cell once as a [`CellSource`]: its
//! base file, its update files in the order they apply, and what the CRC check needs. It reads
//! no cell file. [`load`] decodes one source into a [`Chart`] of one cell; [`par_load`] decodes
//! many in parallel; [`summarise`] reads a cell's [`CellInfo`] and coverage without decoding
//! its features. [`crate::open_any`] is [`discover`], [`par_load`] and [`Chart::append`] in
//! discovery order.
//!
//! A cell cancelled by an update whose DSID EDTN is 0 (S-57 Appendix B.1: the producer
//! withdraws it, an ECDIS deletes it) is still discovered and loaded as the updates before the
//! cancellation left it, with a warning on the cancelling file; [`CellSummary::cancelled`] says
//! which update cancelled it, so that an index can leave it out.
//!
//! ```
//! use encroute_s57::{discover, load, summarise, OpenOptions};
//!
//! let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/iho-s58/AA500006/ENC_ROOT");
//! let options = OpenOptions::default();
//! let found = discover(&[root], &options)?;
//! let source = &found.cells()[0];
//! assert_eq!(source.name, "AA500006");
//! assert_eq!(source.updates.len(), 2); // .001 and .002, from the catalogue
//! assert_eq!(source.files().count(), 3); // what a cache stamps
//!
//! // The summary: what the index of a portfolio needs, without decoding every feature.
//! let summary = summarise(source, &options)?;
//! assert_eq!(summary.info.update, 2);
//! // The whole cell, when a route needs it: the same cell information.
//! let chart = load(source, &options)?;
//! assert_eq!(chart.cells, [summary.info]);
//! # Ok::<(), encroute_s57::Error>(())
//! ```

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::error::{Error, FieldTag, Result};
use crate::exchange::{
    cell_file_name, crc_problem, is_base_cell, is_catalog, nothing_loaded, CatalogEntry,
    ExchangeSet, CATALOG_FILE_NAME,
};
use crate::model::{Cancellation, CellInfo, Chart, Polygon, Problem};
use crate::open::{
    decode_cell_into, find_updates, read_limited, summarise_cell, CellSummaryParts, OpenOptions,
};

/// Deepest directory nesting searched below a directory given to [`discover`].
const MAX_DEPTH: usize = 16;

/// How an exchange set catalogue lists a cell: what the CRC check of its files needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Listing {
    /// The catalogue (`CATALOG.031`) that lists the cell.
    pub catalog: PathBuf,
    /// The CATD entry of the base cell.
    pub base: CatalogEntry,
    /// The CATD entries of the updates, one per [`CellSource::updates`], in the same order.
    pub updates: Vec<CatalogEntry>,
}

/// One cell found by [`discover`]: the files to read, nothing read yet.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSource {
    /// The cell name: the base file's stem (e.g. `US5MI11M`).
    pub name: String,
    /// The base cell (`.000`).
    pub base: PathBuf,
    /// The update files, in the order they are applied (none when
    /// [`OpenOptions::apply_updates`] is false).
    pub updates: Vec<PathBuf>,
    /// The catalogue entries of the files, for the CRC check; `None` for a cell found by
    /// name (its updates are the ones beside it and no CRC is checked).
    pub listing: Option<Listing>,
}

impl CellSource {
    /// A cell found by name: `base` with the `updates` given, no catalogue.
    pub fn by_name(base: impl Into<PathBuf>, updates: Vec<PathBuf>) -> Self {
        let base = base.into();
        CellSource {
            name: stem(&base),
            base,
            updates,
            listing: None,
        }
    }

    /// Every file the cell is read from: the base, then the updates in order. A cache of
    /// decoded cells or summaries stamps these (size, modification time) to know when to
    /// read the cell again.
    pub fn files(&self) -> impl Iterator<Item = &Path> + '_ {
        std::iter::once(self.base.as_path()).chain(self.updates.iter().map(PathBuf::as_path))
    }
}

fn stem(path: &Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default()
        .to_owned()
}

/// What [`discover`] found: each cell once, in the order [`crate::open_any`] opens them, and
/// the problems met while finding them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Discovery {
    cells: Vec<CellSource>,
    problems: Vec<Problem>,
    /// The problems and the cells in the order [`crate::open_any`] reports and loads them.
    steps: Vec<Step>,
    /// The path named in the error when no cell loads.
    origin: PathBuf,
}

/// One step of opening what was discovered, in order.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    /// Report `problems[i]`.
    Problem(usize),
    /// Load `cells[cell]`; when `fatal`, a failure is the result (a cell given by path).
    Load { cell: usize, fatal: bool },
    /// Check the CRCs of an exchange set's text and picture files (they are not loaded).
    CheckFiles {
        catalog: PathBuf,
        entries: Vec<CatalogEntry>,
    },
}

impl Discovery {
    /// The cells found, each once, in discovery order.
    pub fn cells(&self) -> &[CellSource] {
        &self.cells
    }

    /// What was wrong while finding the cells: catalogue problems (missing or rejected files,
    /// unlisted updates), cells no catalogue lists, missing base cells, directories without
    /// a catalogue, symbolic link loops. Problems of reading and decoding a cell come from
    /// [`load`] or [`summarise`].
    pub fn problems(&self) -> &[Problem] {
        &self.problems
    }

    /// The cells and the problems, owned.
    pub fn into_parts(self) -> (Vec<CellSource>, Vec<Problem>) {
        (self.cells, self.problems)
    }

    /// Loads every cell found in parallel and merges them into one chart, exactly as
    /// [`crate::open_any`] does: cells in discovery order, each problem where it was met,
    /// the CRCs of the exchange sets' text and picture files checked.
    ///
    /// # Errors
    /// The error of a cell given by path that cannot be loaded; when no cell loads, the
    /// error that stopped the first one, or [`Error::InvalidInput`] quoting the problems.
    pub fn open(&self, options: &OpenOptions) -> Result<Chart> {
        open_discovered(self, options, None)
    }
}

/// Finds the cells of any mix of base cells (`.000`), exchange set catalogues
/// (`CATALOG.031`) and directories, without reading any cell file; see [`crate::open_any`]
/// for how each kind of path is searched. Each cell is listed once (by canonical path).
///
/// # Errors
/// For a path given: [`Error::Io`] when it does not exist or the updates beside a base cell
/// cannot be listed, [`Error::InvalidInput`] for an update file; for a catalogue, the errors
/// of [`ExchangeSet::read`].
pub fn discover<P: AsRef<Path>>(paths: &[P], options: &OpenOptions) -> Result<Discovery> {
    let mut d = Discoverer::new(options, paths.first().map(AsRef::as_ref));
    for path in paths {
        d.path(path.as_ref())?;
    }
    Ok(d.out)
}

/// Reads one cell (each file refused over [`OpenOptions::max_file_size`]), checks the CRCs
/// its [`Listing`] gives, applies its updates (when [`OpenOptions::apply_updates`]) and
/// decodes it into a [`Chart`] of one cell. A CRC mismatch or an update file that cannot be
/// read is a problem on the chart, before the problems of decoding.
///
/// # Errors
/// [`Error::Io`] or [`Error::LimitExceeded`] when the base file cannot be read,
/// [`Error::Format`] when it is not valid ISO 8211 / S-57.
pub fn load(source: &CellSource, options: &OpenOptions) -> Result<Chart> {
    load_parts(source, options).map_err(|(e, _)| e)
}

/// [`load`] for many cells, in parallel; the results in the order of `sources`.
pub fn par_load(sources: &[CellSource], options: &OpenOptions) -> Vec<Result<Chart>> {
    sources.par_iter().map(|s| load(s, options)).collect()
}

/// What the index of a chart portfolio needs of a cell, read without decoding its features.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CellSummary {
    /// The cell, exactly as [`load`] gives it in [`Chart::cells`].
    pub info: CellInfo,
    /// Where the cell has no data: the polygons of its M_COVR features with CATCOV = 2.
    pub no_data: Vec<Polygon>,
    /// The problems met: reading the files (CRC mismatches, unreadable updates), decoding the
    /// records and applying the updates, and assembling the M_COVR geometry. Attributes and
    /// geometry of the other features are not looked at, so their problems are not here.
    pub problems: Vec<Problem>,
    /// The update that cancels the cell (DSID EDTN 0), if one does: the producer has
    /// withdrawn the cell and an ECDIS deletes it, so an index leaves it out. `info` is still
    /// the cell as the updates before the cancellation left it (as [`load`] gives it).
    #[cfg_attr(feature = "serde", serde(default))]
    pub cancelled: Option<Cancellation>,
}

/// Reads a cell's base and updates (applied, as [`load`] does), its DSID and DSPM and the
/// geometry of its M_COVR features only: the same [`CellInfo`] as [`load`] (name, edition,
/// update, dates, usage, scale, factors, bounding box, coverage) at a fraction of the cost,
/// since no other feature is typed or assembled. A cell cancelled by an update (DSID EDTN 0)
/// has [`CellSummary::cancelled`] set.
///
/// # Errors
/// As [`load`].
pub fn summarise(source: &CellSource, options: &OpenOptions) -> Result<CellSummary> {
    let mut problems = Vec::new();
    let (base, updates) = read_cell(source, options, &mut problems)?;
    let refs = byte_refs(&updates);
    let CellSummaryParts {
        info,
        no_data,
        cancelled,
    } = summarise_cell(&source.base, &base, &refs, &mut problems)?;
    Ok(CellSummary {
        info,
        no_data,
        problems,
        cancelled,
    })
}

/// The update files of a source to apply, each with its CATD entry when listed.
fn updates_of<'s>(
    source: &'s CellSource,
    options: &OpenOptions,
) -> impl Iterator<Item = (&'s Path, Option<&'s CatalogEntry>)> + 's {
    let apply = options.apply_updates;
    source
        .updates
        .iter()
        .enumerate()
        .filter(move |_| apply)
        .map(move |(i, p)| {
            let entry = source.listing.as_ref().and_then(|l| l.updates.get(i));
            (p.as_path(), entry)
        })
}

type UpdateBytes<'s> = Vec<(&'s Path, Vec<u8>)>;

/// Reads the files of a cell, checking their CRCs; an update that cannot be read is a
/// problem (the decoder reports the gap it leaves in the chain).
fn read_cell<'s>(
    source: &'s CellSource,
    options: &OpenOptions,
    problems: &mut Vec<Problem>,
) -> Result<(Vec<u8>, UpdateBytes<'s>)> {
    let check = |problems: &mut Vec<Problem>, path: &Path, entry, bytes: &[u8]| {
        if let (Some(listing), Some(entry)) = (&source.listing, entry) {
            problems.extend(crc_problem(&listing.catalog, entry, path, bytes));
        }
    };
    let base = read_limited(&source.base, options)?;
    check(
        problems,
        &source.base,
        source.listing.as_ref().map(|l| &l.base),
        &base,
    );
    let mut updates = Vec::with_capacity(source.updates.len());
    for (path, entry) in updates_of(source, options) {
        match read_limited(path, options) {
            Ok(bytes) => {
                check(problems, path, entry, &bytes);
                updates.push((path, bytes));
            }
            Err(e) => problems.push(Problem::of_error(
                path,
                &e,
                "the update file cannot be read",
            )),
        }
    }
    Ok((base, updates))
}

fn byte_refs<'a>(updates: &'a [(&'a Path, Vec<u8>)]) -> Vec<(&'a Path, &'a [u8])> {
    updates.iter().map(|(p, b)| (*p, b.as_slice())).collect()
}

/// [`load`], keeping on failure the problems met before it (CRC mismatches, unreadable
/// updates): [`crate::open_any`] reports them.
fn load_parts(
    source: &CellSource,
    options: &OpenOptions,
) -> std::result::Result<Chart, (Error, Vec<Problem>)> {
    let mut chart = Chart::default();
    let (base, updates) = match read_cell(source, options, &mut chart.problems) {
        Ok(read) => read,
        Err(e) => return Err((e, chart.problems)),
    };
    let refs = byte_refs(&updates);
    match decode_cell_into(&mut chart, &source.base, &base, &refs) {
        Ok(_) => Ok(chart),
        Err(e) => Err((e, chart.problems)),
    }
}

/// What merging loaded cells gave.
pub(crate) struct Merged {
    /// Cells added.
    pub loaded: usize,
    /// The first error that stopped a cell found while searching.
    pub first_error: Option<Error>,
}

/// Loads the cells of `d` in parallel, then adds them to `chart` in discovery order with
/// every problem where the steps put it. A cell given by path that fails ends it with its
/// error; any other cell that fails becomes a problem.
pub(crate) fn merge_into(
    chart: &mut Chart,
    d: &Discovery,
    options: &OpenOptions,
) -> Result<Merged> {
    let mut results: Vec<Option<_>> = d
        .cells
        .par_iter()
        .map(|s| Some(load_parts(s, options)))
        .collect();
    let mut merged = Merged {
        loaded: 0,
        first_error: None,
    };
    for step in &d.steps {
        match step {
            Step::Problem(i) => chart.problems.extend(d.problems.get(*i).cloned()),
            Step::Load { cell, fatal } => {
                let Some(result) = results.get_mut(*cell).and_then(Option::take) else {
                    continue;
                };
                match result {
                    Ok(one) => {
                        chart.append(one);
                        merged.loaded += 1;
                    }
                    Err((e, _)) if *fatal => return Err(e),
                    Err((e, before)) => {
                        chart.problems.extend(before);
                        if let Some(source) = d.cells.get(*cell) {
                            chart.problems.push(Problem::of_error(
                                &source.base,
                                &e,
                                "the cell cannot be loaded",
                            ));
                        }
                        merged.first_error.get_or_insert(e);
                    }
                }
            }
            Step::CheckFiles { catalog, entries } => {
                for entry in entries {
                    let Some(path) = entry.path.as_deref() else {
                        continue;
                    };
                    match read_limited(path, options) {
                        Ok(bytes) => chart
                            .problems
                            .extend(crc_problem(catalog, entry, path, &bytes)),
                        Err(e) => chart.problems.push(Problem::of_error(
                            path,
                            &e,
                            "the file's CRC cannot be checked",
                        )),
                    }
                }
            }
        }
    }
    Ok(merged)
}

/// [`merge_into`] a new chart; `stopped` is the error that ended discovery early (it is the
/// result unless a cell given before it failed first).
pub(crate) fn open_discovered(
    d: &Discovery,
    options: &OpenOptions,
    stopped: Option<Error>,
) -> Result<Chart> {
    let mut chart = Chart::default();
    let mut merged = merge_into(&mut chart, d, options)?;
    if let Some(e) = stopped {
        return Err(e);
    }
    if merged.loaded == 0 {
        return Err(match merged.first_error.take() {
            Some(e) => e,
            None => nothing_loaded(&d.origin, &chart.problems),
        });
    }
    Ok(chart)
}

/// Finds cells once each (by canonical path), recording problems and cells in order.
pub(crate) struct Discoverer<'o> {
    options: &'o OpenOptions,
    /// Canonical paths of the base cells listed.
    seen: HashSet<PathBuf>,
    /// What was found.
    pub out: Discovery,
}

impl<'o> Discoverer<'o> {
    pub(crate) fn new(options: &'o OpenOptions, origin: Option<&Path>) -> Self {
        Discoverer {
            options,
            seen: HashSet::new(),
            out: Discovery {
                origin: origin.map(Path::to_path_buf).unwrap_or_default(),
                ..Discovery::default()
            },
        }
    }

    fn problem(&mut self, problem: Problem) {
        self.out.steps.push(Step::Problem(self.out.problems.len()));
        self.out.problems.push(problem);
    }

    /// True the first time a base cell is met.
    fn first_time(&mut self, base: &Path) -> bool {
        let key = base.canonicalize().unwrap_or_else(|_| base.to_path_buf());
        self.seen.insert(key)
    }

    fn add(&mut self, source: CellSource, fatal: bool) {
        self.out.steps.push(Step::Load {
            cell: self.out.cells.len(),
            fatal,
        });
        self.out.cells.push(source);
    }

    /// One path given to [`discover`].
    pub(crate) fn path(&mut self, path: &Path) -> Result<()> {
        let meta = std::fs::metadata(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        if meta.is_dir() {
            self.directory(path);
        } else if is_catalog(path) {
            let set = ExchangeSet::read_with(path, self.options)?;
            self.exchange_set(&set);
        } else {
            if cell_file_name(
                path.file_name()
                    .and_then(|n| n.to_str())
                    .unwrap_or_default(),
            )
            .is_some_and(|(_, n)| n != 0)
            {
                return Err(Error::InvalidInput {
                    path: path.to_path_buf(),
                    reason: "this is an update file; open the base cell (.000) instead".into(),
                });
            }
            if !self.first_time(path) {
                return Ok(());
            }
            let updates = if self.options.apply_updates {
                find_updates(path)?
            } else {
                Vec::new()
            };
            self.add(CellSource::by_name(path, updates), true);
        }
        Ok(())
    }

    /// A base cell found by name (no catalogue), with the updates beside it.
    fn cell_by_name(&mut self, base: &Path) {
        let updates = if self.options.apply_updates {
            match find_updates(base) {
                Ok(u) => u,
                Err(e) => {
                    self.problem(Problem::of_error(
                        base,
                        &e,
                        "the updates beside the cell cannot be listed",
                    ));
                    Vec::new()
                }
            }
        } else {
            Vec::new()
        };
        if self.first_time(base) {
            self.add(CellSource::by_name(base, updates), false);
        }
    }

    /// Every cell of an exchange set, with its problems, then the CRC check of its other
    /// files.
    pub(crate) fn exchange_set(&mut self, set: &ExchangeSet) {
        for p in &set.problems {
            self.problem(p.clone());
        }
        for cell in &set.cells {
            let Some(base_entry) = cell.base.and_then(|b| set.entries.get(b)) else {
                continue;
            };
            let Some(base) = &base_entry.path else {
                if !cell.updates.is_empty() {
                    self.problem(
                        Problem::error(
                            &set.catalog,
                            format!(
                                "cell {} is not loaded: its base cell is missing, so its {} update file(s) cannot be applied",
                                cell.name,
                                cell.updates.len()
                            ),
                        )
                        .at(base_entry.record())
                        .in_field(FieldTag(*b"FILE")),
                    );
                }
                continue;
            };
            let (mut paths, mut entries) = (Vec::new(), Vec::new());
            if self.options.apply_updates {
                for e in cell.updates.iter().filter_map(|&u| set.entries.get(u)) {
                    if let Some(p) = &e.path {
                        paths.push(p.clone());
                        entries.push(e.clone());
                    }
                }
            }
            if self.first_time(base) {
                let mut source = CellSource::by_name(base, paths);
                source.listing = Some(Listing {
                    catalog: set.catalog.clone(),
                    base: base_entry.clone(),
                    updates: entries,
                });
                self.add(source, false);
            }
        }
        // Text and picture files are not loaded, but their CRCs are checked too.
        let others: Vec<CatalogEntry> = set
            .entries
            .iter()
            .filter(|e| e.cell_file().is_none() && e.crc.is_some())
            .filter(|e| e.path.as_ref().is_some_and(|p| *p != set.catalog))
            .cloned()
            .collect();
        if !others.is_empty() {
            self.out.steps.push(Step::CheckFiles {
                catalog: set.catalog.clone(),
                entries: others,
            });
        }
    }

    /// A directory: every catalogue below it, then the base cells no catalogue lists.
    fn directory(&mut self, dir: &Path) {
        let mut walk = Walk::default();
        if let Ok(canon) = dir.canonicalize() {
            walk.visited.insert(canon);
        }
        walk.dir(dir, 0);
        for p in walk.problems {
            self.problem(p);
        }
        let mut listed: HashSet<PathBuf> = HashSet::new();
        for catalog in &walk.catalogs {
            match ExchangeSet::read_with(catalog, self.options) {
                Ok(set) => {
                    listed.extend(
                        set.entries
                            .iter()
                            .filter_map(|e| e.path.as_ref()?.canonicalize().ok()),
                    );
                    self.exchange_set(&set);
                }
                Err(e) => self.problem(Problem::of_error(
                    catalog,
                    &e,
                    "the catalogue cannot be read; the cells beside it are opened by name",
                )),
            }
        }
        if walk.catalogs.is_empty() {
            self.problem(Problem::warning(
                dir,
                format!(
                    "no {CATALOG_FILE_NAME} below this directory: its {} base cell(s) are opened by name, with the updates beside them and no CRC check",
                    walk.cells.len()
                ),
            ));
        }
        for cell in &walk.cells {
            let known = cell
                .canonicalize()
                .map(|c| listed.contains(&c))
                .unwrap_or(false);
            if known {
                continue;
            }
            if !walk.catalogs.is_empty() {
                self.problem(Problem::warning(
                    cell,
                    format!(
                        "the cell is not listed in any {CATALOG_FILE_NAME} found; it is opened by name with the updates beside it"
                    ),
                ));
            }
            self.cell_by_name(cell);
        }
    }
}

/// The catalogues and base cells below a directory, following symbolic links.
#[derive(Default)]
struct Walk {
    /// Canonical paths of the directories entered (so a link back to one is not followed).
    visited: HashSet<PathBuf>,
    catalogs: Vec<PathBuf>,
    cells: Vec<PathBuf>,
    /// Links and directories skipped because they lead where the walk has been.
    problems: Vec<Problem>,
}

impl Walk {
    /// Collects catalogues and base cells below `dir`, entries in sorted order, following
    /// symbolic links to files and directories.
    fn dir(&mut self, dir: &Path, depth: usize) {
        let Ok(read) = std::fs::read_dir(dir) else {
            return;
        };
        let mut entries: Vec<(PathBuf, std::fs::FileType)> = read
            .filter_map(|e| e.ok())
            .filter_map(|e| Some((e.path(), e.file_type().ok()?)))
            .collect();
        entries.sort_by(|a, b| a.0.cmp(&b.0));
        for (path, kind) in entries {
            if kind.is_dir() {
                if depth < MAX_DEPTH {
                    self.enter(&path, false, depth + 1);
                }
            } else if is_catalog(&path) {
                self.catalogs.push(path);
            } else if kind.is_symlink() && path.is_dir() {
                if depth < MAX_DEPTH {
                    self.enter(&path, true, depth + 1);
                }
            } else if is_base_cell(&path) && path.is_file() {
                self.cells.push(path);
            }
        }
    }

    /// Walks a directory below, unless the walk has been there (a loop or a second way in).
    fn enter(&mut self, path: &Path, link: bool, depth: usize) {
        if let Ok(canon) = path.canonicalize() {
            if self.visited.contains(&canon) {
                let message = if link {
                    format!(
                        "the symbolic link points to {}, a directory already searched (the link's own parent or one reached before); it is not followed",
                        canon.display()
                    )
                } else {
                    format!(
                        "the directory is {}, already searched by another path (through a symbolic link); it is not searched again",
                        canon.display()
                    )
                };
                self.problems.push(Problem::warning(path, message));
                return;
            }
            self.visited.insert(canon);
        }
        self.dir(path, depth);
    }
}

/// Whether one of the source's update files cancels the cell (its DSID EDTN is 0, S-57
/// Appendix B.1), read from the update files alone: the base is not read, so a front end
/// can tell whether a cell is withdrawn before it decodes it. An update file that cannot be
/// read or decoded cancels nothing here (decoding the cell reports it).
pub fn is_cancelled(source: &CellSource, options: &OpenOptions) -> bool {
    source.updates.iter().any(|path| {
        let Ok(bytes) = crate::open::read_limited(path, options) else {
            return false;
        };
        let mut problems = Vec::new();
        crate::decode::decode_file(path, &bytes, &mut problems)
            .is_ok_and(|f| f.dsid.edtn.trim() == "0")
    })
}
