//! Exchange sets and opening several cells into one [`Chart`].
//!
//! An S-57 exchange set is a directory tree whose root (named `ENC_ROOT` for ENCs) holds the
//! catalogue `CATALOG.031`: an ISO 8211 file with one catalogue directory record (CATD) per
//! file of the set, giving the file's name relative to the root, its implementation (`BIN`
//! cells and updates, `ASC`/`TXT` text), its coverage and, optionally, its CRC-32.
//!
//! [`ExchangeSet::read`] reads a catalogue and resolves its file names; [`open_any`] opens any
//! mix of base cells, directories and catalogues into one [`Chart`], each cell with its
//! updates in order. What is wrong with the set (a listed file that is missing, a CRC that does
//! not match, a file name that would leave the root) becomes a [`Problem`] naming the file and
//! the CATD record; whatever can be loaded still loads.
//!
//! File names from a catalogue never escape the exchange set's root: names holding `..`, a
//! leading separator or a drive letter are rejected, and a name that resolves (through
//! symbolic links) outside the root is rejected after canonicalisation.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use crate::bbox::BBox;
use crate::discover::{merge_into, open_discovered, Discoverer};
use crate::error::{Error, FieldTag, RecordRef, Result};
use crate::iso8211::{Field, Reader, Value};
use crate::model::{Chart, Problem, Severity};
use crate::open::{find_updates, read_limited, OpenOptions};

/// The file name of an exchange set catalogue.
pub const CATALOG_FILE_NAME: &str = "CATALOG.031";

/// The name S-57 gives the root directory of an ENC exchange set.
pub const ROOT_DIR_NAME: &str = "ENC_ROOT";

/// The implementation of a catalogued file (CATD IMPL).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Implementation {
    /// `ASC`: an ASCII file in ISO 8211 form (the catalogue itself).
    Ascii,
    /// `BIN`: a binary ISO 8211 file (a base cell or an update).
    Binary,
    /// `TXT`: a text file (README, text referenced by TXTDSC/NTXTDS).
    Text,
    /// Anything else, as stored (e.g. `TIF`, `PNG` for pictures).
    Other(String),
}

impl Implementation {
    fn parse(s: &str) -> Self {
        match s.trim() {
            "ASC" => Self::Ascii,
            "BIN" => Self::Binary,
            "TXT" => Self::Text,
            other => Self::Other(other.to_owned()),
        }
    }
}

/// One catalogue directory record (CATD) of a `CATALOG.031`.
#[derive(Debug, Clone, PartialEq)]
pub struct CatalogEntry {
    /// Record identification number (RCID).
    pub rcid: u32,
    /// The file name as stored (FILE), relative to the root, with `\` separators.
    pub file: String,
    /// Long file name (LFIL), often empty.
    pub long_file: String,
    /// Volume (VOLM), e.g. `V01X01`.
    pub volume: String,
    /// Implementation (IMPL).
    pub implementation: Implementation,
    /// Coverage in degrees (WLON, SLAT, ELON, NLAT), when all four are given.
    pub bounds: Option<BBox>,
    /// The CRC-32 of the file (CRCS), when given as hexadecimal digits.
    pub crc: Option<u32>,
    /// Comment (COMT).
    pub comment: String,
    /// Where the file is: the root joined with FILE (matched case-insensitively where the
    /// exact name is missing); `None` when the file is missing or its name was rejected.
    pub path: Option<PathBuf>,
}

impl CatalogEntry {
    /// The base name of FILE (after the last `\` or `/`).
    pub fn file_name(&self) -> &str {
        self.file.rsplit(['\\', '/']).next().unwrap_or(&self.file)
    }

    /// For a cell file (extension of three digits): its stem and number (0 for the base
    /// cell, 1… for updates).
    pub fn cell_file(&self) -> Option<(&str, u32)> {
        cell_file_name(self.file_name())
    }

    pub(crate) fn record(&self) -> RecordRef {
        RecordRef::Catalogue { rcid: self.rcid }
    }
}

/// `(stem, number)` for a name ending in a three-digit extension (not the catalogue, whose
/// extension `031` is digits too).
pub(crate) fn cell_file_name(name: &str) -> Option<(&str, u32)> {
    if name.eq_ignore_ascii_case(CATALOG_FILE_NAME) {
        return None;
    }
    let (stem, ext) = name.rsplit_once('.')?;
    if stem.is_empty() || ext.len() != 3 || !ext.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    ext.parse().ok().map(|n| (stem, n))
}

/// One cell of an exchange set: its base file and its updates, as indexes into
/// [`ExchangeSet::entries`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CellFiles {
    /// The cell name (the file stem, e.g. `AA500006`).
    pub name: String,
    /// The base cell's entry (`.000`); `None` when the catalogue lists updates only.
    pub base: Option<usize>,
    /// The update entries, by update number.
    pub updates: Vec<usize>,
}

/// A catalogue read from disk, with its file names resolved inside the root.
#[derive(Debug, Clone, PartialEq)]
pub struct ExchangeSet {
    /// The root: the directory holding the catalogue.
    pub root: PathBuf,
    /// The catalogue file.
    pub catalog: PathBuf,
    /// The catalogue directory records, in file order.
    pub entries: Vec<CatalogEntry>,
    /// The cells listed, by name.
    pub cells: Vec<CellFiles>,
    /// What was wrong with the catalogue or the files it lists (missing files, rejected names,
    /// updates beside a cell that the catalogue omits). CRCs are checked when the set is
    /// opened ([`ExchangeSet::open_into`]) or by [`ExchangeSet::verify`].
    pub problems: Vec<Problem>,
}

impl ExchangeSet {
    /// Reads a catalogue: `path` is a `CATALOG.031` file or the directory holding it.
    ///
    /// ```
    /// let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/iho-s58/AA500006/ENC_ROOT");
    /// let set = encroute_s57::ExchangeSet::read(root)?;
    /// assert_eq!(set.cells.len(), 1);
    /// assert_eq!(set.cells[0].updates.len(), 2); // AA500006.001 and .002
    /// # Ok::<(), encroute_s57::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Io`] when the catalogue cannot be read (or a directory holds none),
    /// [`Error::LimitExceeded`] for a catalogue over the default size limit, [`Error::Format`]
    /// when it is not valid ISO 8211.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        Self::read_with(path, &OpenOptions::default())
    }

    /// [`ExchangeSet::read`] with options (the file size limit).
    ///
    /// # Errors
    /// As [`ExchangeSet::read`].
    pub fn read_with(path: impl AsRef<Path>, options: &OpenOptions) -> Result<Self> {
        let path = path.as_ref();
        let catalog = if path.is_dir() {
            find_child(path, CATALOG_FILE_NAME).ok_or_else(|| Error::Io {
                path: path.join(CATALOG_FILE_NAME),
                source: std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    "the directory holds no CATALOG.031",
                ),
            })?
        } else {
            path.to_path_buf()
        };
        let root = match catalog.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let bytes = read_limited(&catalog, options)?;
        let mut problems = Vec::new();
        let mut entries = parse_catalog(&catalog, &bytes, &mut problems)?;
        let root_name = root.canonicalize().ok();
        let root_name = root_name
            .as_deref()
            .and_then(Path::file_name)
            .and_then(|n| n.to_str());
        if let Some(name) = root_name.filter(|n| !n.eq_ignore_ascii_case(ROOT_DIR_NAME)) {
            problems.push(Problem::warning(
                &catalog,
                format!(
                    "the exchange set root directory is named {name:?}; S-57 names it {ROOT_DIR_NAME}"
                ),
            ));
        }
        let mut set_problem = |severity, entry: &CatalogEntry, field: &[u8; 4], message: String| {
            problems.push(
                Problem::new(severity, &catalog, message)
                    .at(entry.record())
                    .in_field(FieldTag(*field)),
            );
        };
        let canon_root = root.canonicalize().map_err(|source| Error::Io {
            path: root.clone(),
            source,
        })?;
        // Where each entry's file is: found (or the catalogue itself), missing, or rejected.
        let mut outcomes: Vec<std::result::Result<bool, &'static str>> =
            Vec::with_capacity(entries.len());
        for entry in &mut entries {
            if entry.file.eq_ignore_ascii_case(CATALOG_FILE_NAME) {
                entry.path = Some(catalog.clone());
                outcomes.push(Ok(true));
                continue;
            }
            outcomes.push(match resolve(&root, &canon_root, &entry.file) {
                Ok(Some(p)) => {
                    entry.path = Some(p);
                    Ok(true)
                }
                Ok(None) => Ok(false),
                Err(reason) => Err(reason),
            });
        }
        let cells = group_cells(&entries);
        let beside = find_beside(&root, &canon_root, &cells, &mut entries, &mut outcomes);
        for (i, (entry, outcome)) in entries.iter().zip(&outcomes).enumerate() {
            if let Some(message) = beside.iter().find_map(|(b, m)| (*b == i).then_some(m)) {
                set_problem(Severity::Warning, entry, b"FILE", message.clone());
            }
            match outcome {
                Ok(true) => {}
                Ok(false) => {
                    let (severity, what) = match entry.cell_file() {
                        Some((_, 0)) => (Severity::Error, "base cell"),
                        Some(_) => (Severity::Error, "update file"),
                        None => (Severity::Warning, "file"),
                    };
                    set_problem(
                        severity,
                        entry,
                        b"FILE",
                        format!(
                            "the {what} {:?} listed in the catalogue is missing from the exchange set",
                            entry.file
                        ),
                    );
                }
                Err(reason) => set_problem(
                    Severity::Error,
                    entry,
                    b"FILE",
                    format!("the file name {:?} is rejected: {reason}", entry.file),
                ),
            }
        }
        for cell in &cells {
            let Some(base) = cell.base.and_then(|b| entries.get(b)) else {
                if let Some(first) = cell.updates.first().and_then(|&u| entries.get(u)) {
                    set_problem(
                        Severity::Error,
                        first,
                        b"FILE",
                        format!(
                            "the catalogue lists update files of cell {} but not its base cell {}.000; the updates cannot be applied",
                            cell.name, cell.name
                        ),
                    );
                }
                continue;
            };
            let Some(base_path) = &base.path else {
                continue;
            };
            // Update files beside the base cell that the catalogue does not list.
            let listed: HashSet<PathBuf> = cell
                .updates
                .iter()
                .filter_map(|&u| entries.get(u)?.path.as_ref()?.canonicalize().ok())
                .collect();
            for found in find_updates(base_path).unwrap_or_default() {
                let known = found
                    .canonicalize()
                    .map(|c| listed.contains(&c))
                    .unwrap_or(true);
                if !known {
                    set_problem(
                        Severity::Warning,
                        base,
                        b"FILE",
                        format!(
                            "{} is beside the cell but not listed in the catalogue; it is not applied",
                            found.display()
                        ),
                    );
                }
            }
        }
        Ok(ExchangeSet {
            root,
            catalog,
            entries,
            cells,
            problems,
        })
    }

    /// Checks the CRC-32 of every listed file that is present and has a CRC, reading each
    /// file once. Returns one [`Severity::Error`] problem per mismatch (and per file that
    /// cannot be read).
    pub fn verify(&self, options: &OpenOptions) -> Vec<Problem> {
        let mut problems = Vec::new();
        for entry in &self.entries {
            let (Some(path), Some(_)) = (&entry.path, entry.crc) else {
                continue;
            };
            if path == &self.catalog {
                continue;
            }
            match read_limited(path, options) {
                Ok(bytes) => problems.extend(crc_problem(&self.catalog, entry, path, &bytes)),
                Err(e) => problems.push(
                    Problem::error(path, format!("the CRC cannot be checked: {e}"))
                        .at(entry.record())
                        .in_field(FieldTag(*b"CRCS")),
                ),
            }
        }
        problems
    }

    /// Opens the set's cells, each with its listed updates in order (no updates when
    /// `options.apply_updates` is false), into one chart. The set's problems and the CRC
    /// mismatches are added to the chart's problems.
    ///
    /// # Errors
    /// When no cell can be loaded: the error that stopped the first cell, or
    /// [`Error::InvalidInput`] quoting the problems met (e.g. every base cell is missing).
    pub fn open(&self, options: &OpenOptions) -> Result<Chart> {
        let mut found = Discoverer::new(options, Some(&self.catalog));
        found.exchange_set(self);
        open_discovered(&found.out, options, None)
    }

    /// [`ExchangeSet::open`] into an existing chart; returns how many cells were added. A
    /// cell that cannot be read or decoded becomes a [`Severity::Error`] problem and the
    /// other cells still load.
    pub fn open_into(&self, chart: &mut Chart, options: &OpenOptions) -> usize {
        let mut found = Discoverer::new(options, Some(&self.catalog));
        found.exchange_set(self);
        // Only cells given by path stop a merge, and an exchange set has none.
        merge_into(chart, &found.out, options).map_or(0, |m| m.loaded)
    }
}

/// The CRC mismatch of a file listed in `catalog` by `entry`, if its CRC-32 differs.
pub(crate) fn crc_problem(
    catalog: &Path,
    entry: &CatalogEntry,
    path: &Path,
    bytes: &[u8],
) -> Option<Problem> {
    let expected = entry.crc?;
    let actual = crc32fast::hash(bytes);
    (actual != expected).then(|| {
        Problem::error(
            path,
            format!(
                "the file's CRC-32 is {actual:08X} but {} says {expected:08X}: the file is corrupt or was changed after the catalogue was made (it is loaded as it is)",
                catalog.display()
            ),
        )
        .at(entry.record())
        .in_field(FieldTag(*b"CRCS"))
    })
}

/// Text of a catalogue subfield: ASCII (lexical level 0) as stored, bytes beyond ASCII taken
/// as ISO 8859-1 so nothing is lost.
fn latin1(bytes: &[u8]) -> String {
    bytes.iter().map(|&b| char::from(b)).collect()
}

/// Reads the CATD records of a catalogue. A record that cannot be read is reported and
/// skipped; a broken record structure ends the catalogue (reported) with the entries so far.
fn parse_catalog(
    path: &Path,
    bytes: &[u8],
    problems: &mut Vec<Problem>,
) -> Result<Vec<CatalogEntry>> {
    let reader = Reader::new(bytes).map_err(|e| e.with_file(path))?;
    if reader.field_desc(b"CATD").is_none() {
        return Err(Error::format(
            0,
            crate::error::FormatErrorKind::MissingField(
                "CATD in the data descriptive record (this is not an exchange set catalogue)",
            ),
        )
        .with_record(0)
        .with_file(path));
    }
    let mut entries = Vec::new();
    let mut problem = |p: Problem| problems.push(p);
    for rec in reader.records() {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                problem(Problem::error(
                    path,
                    format!(
                        "the catalogue's record structure is broken, so later records are not read: {}",
                        e.with_file(path)
                    ),
                ));
                break;
            }
        };
        let index = rec.index();
        let Some(catd) = rec.field(b"CATD") else {
            problem(
                Problem::warning(path, "the record has no CATD field and is ignored")
                    .at(RecordRef::Index { index, rcid: None }),
            );
            continue;
        };
        let (entry, issues) = catd_entry(&catd);
        let record = entry
            .as_ref()
            .map_or(RecordRef::Index { index, rcid: None }, CatalogEntry::record);
        for (severity, field, message) in issues {
            problem(
                Problem::new(severity, path, message)
                    .at(record)
                    .in_field(field),
            );
        }
        entries.extend(entry);
    }
    Ok(entries)
}

type Issue = (Severity, FieldTag, String);

/// One CATD field as an entry (`None` when it names no file), with what was odd about it.
fn catd_entry(catd: &Field<'_, '_>) -> (Option<CatalogEntry>, Vec<Issue>) {
    let mut issues = Vec::new();
    let mut values: Vec<(&[u8], Value<'_>)> = Vec::with_capacity(12);
    for sub in catd.subfields() {
        match sub {
            Ok((i, v)) => {
                if let Some(d) = catd.desc().subfields().get(i) {
                    values.push((d.label(), v));
                }
            }
            Err(e) => {
                issues.push((
                    Severity::Warning,
                    FieldTag(*b"CATD"),
                    format!("the field ends early; the subfields after the last one read are taken as empty: {e}"),
                ));
                break;
            }
        }
    }
    let get = |label: &str| {
        values
            .iter()
            .find(|(l, _)| *l == label.as_bytes())
            .map(|(_, v)| *v)
    };
    let text = |label: &str| get(label).map_or_else(String::new, |v| latin1(v.as_bytes()));
    let file = text("FILE").trim().to_owned();
    if file.is_empty() {
        issues.push((
            Severity::Warning,
            FieldTag(*b"FILE"),
            "the catalogue record names no file and is ignored".into(),
        ));
        return (None, issues);
    }
    let rcnm = text("RCNM");
    if rcnm.trim() != "CD" {
        issues.push((
            Severity::Warning,
            FieldTag(*b"RCNM"),
            format!("RCNM is {rcnm:?}, not \"CD\""),
        ));
    }
    let rcid = get("RCID").and_then(|v| v.as_u64()).unwrap_or_else(|| {
        issues.push((
            Severity::Warning,
            FieldTag(*b"RCID"),
            "RCID is missing or not a number; 0 is used".into(),
        ));
        0
    });
    let coord = |a: &str, b: &str| {
        get(a)
            .or_else(|| get(b))
            .and_then(|v| v.as_f64())
            .filter(|f| f.is_finite())
    };
    let bounds = match (
        coord("WLON", "WLAT"),
        coord("SLAT", "SLAT"),
        coord("ELON", "ELAT"),
        coord("NLAT", "NLAT"),
    ) {
        (Some(w), Some(s), Some(e), Some(n)) => Some(BBox::new(w, s, e, n)),
        _ => None,
    };
    let crcs = text("CRCS");
    let crcs = crcs.trim();
    let crc = if crcs.is_empty() {
        None
    } else if crcs.len() <= 8 && crcs.bytes().all(|b| b.is_ascii_hexdigit()) {
        u32::from_str_radix(crcs, 16).ok()
    } else {
        issues.push((
            Severity::Warning,
            FieldTag(*b"CRCS"),
            format!("CRCS {crcs:?} is not a CRC-32 in hexadecimal digits; the file's CRC is not checked"),
        ));
        None
    };
    let entry = CatalogEntry {
        rcid: u32::try_from(rcid).unwrap_or(u32::MAX),
        file,
        long_file: text("LFIL"),
        volume: text("VOLM"),
        implementation: Implementation::parse(&text("IMPL")),
        bounds,
        crc,
        comment: text("COMT"),
        path: None,
    };
    (Some(entry), issues)
}

/// Resolves a catalogue file name inside the root: `Ok(None)` when the file is missing,
/// `Err(reason)` when the name is not acceptable (it would leave the root).
fn resolve(
    root: &Path,
    canon_root: &Path,
    name: &str,
) -> std::result::Result<Option<PathBuf>, &'static str> {
    if name.starts_with(['\\', '/']) {
        return Err("it is an absolute path; catalogue names are relative to the root");
    }
    if name.contains(':') {
        return Err("it holds a drive letter or device name (':')");
    }
    if name.contains('\0') {
        return Err("it holds a NUL character");
    }
    let mut parts = Vec::new();
    for part in name.split(['\\', '/']) {
        match part {
            "" | "." => {}
            ".." => return Err("it climbs out of the root ('..')"),
            p => parts.push(p),
        }
    }
    if parts.is_empty() {
        return Err("it names no file");
    }
    let mut path = root.to_path_buf();
    for part in parts {
        let exact = path.join(part);
        if std::fs::symlink_metadata(&exact).is_ok() {
            path = exact;
            continue;
        }
        match find_child(&path, part) {
            Some(p) => path = p,
            None => return Ok(None),
        }
    }
    let Ok(canon) = path.canonicalize() else {
        // A dangling symbolic link: nothing to read.
        return Ok(None);
    };
    if !canon.starts_with(canon_root) {
        return Err("it resolves outside the root (through a symbolic link)");
    }
    Ok(canon.is_file().then_some(path))
}

/// The cells whose base cell the catalogue's path does not find but that lies beside the
/// catalogue (a catalogue moved into the cell's own folder, its paths still naming that
/// folder): their base, and the listed updates that lie beside it too, are taken from there
/// (`entries` and `outcomes` updated). Returns the base entry of each such cell with the
/// warning that says so.
fn find_beside(
    root: &Path,
    canon_root: &Path,
    cells: &[CellFiles],
    entries: &mut [CatalogEntry],
    outcomes: &mut [std::result::Result<bool, &'static str>],
) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for cell in cells {
        let Some(b) = cell.base else { continue };
        if outcomes[b] != Ok(false) {
            continue;
        }
        let Ok(Some(base)) = resolve(root, canon_root, entries[b].file_name()) else {
            continue;
        };
        entries[b].path = Some(base.clone());
        outcomes[b] = Ok(true);
        let mut updates = 0;
        for &u in &cell.updates {
            if outcomes[u] != Ok(false) {
                continue;
            }
            if let Ok(Some(p)) = resolve(root, canon_root, entries[u].file_name()) {
                entries[u].path = Some(p);
                outcomes[u] = Ok(true);
                updates += 1;
            }
        }
        let with = match updates {
            0 => String::new(),
            1 => ", with the 1 listed update file beside it".to_owned(),
            n => format!(", with the {n} listed update files beside it"),
        };
        found.push((
            b,
            format!(
                "the base cell {:?} is not where the catalogue's path puts it but beside the catalogue: {} is loaded{with}",
                entries[b].file,
                base.display()
            ),
        ));
    }
    found
}

/// The entry of `dir` named `name`, the exact name first, then matched case-insensitively
/// (catalogues are written on systems that ignore case); the first match in sorted order.
fn find_child(dir: &Path, name: &str) -> Option<PathBuf> {
    let exact = dir.join(name);
    if std::fs::symlink_metadata(&exact).is_ok() {
        return Some(exact);
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .filter(|e| {
            e.file_name()
                .to_str()
                .is_some_and(|n| n.eq_ignore_ascii_case(name))
        })
        .map(|e| e.path())
        .collect();
    found.sort();
    found.into_iter().next()
}

/// Groups the cell files of a catalogue by cell name (case-insensitive), updates by number.
fn group_cells(entries: &[CatalogEntry]) -> Vec<CellFiles> {
    /// Name as first written, base entry, update entries by number.
    type Grouped = (String, Option<usize>, BTreeMap<u32, usize>);
    let mut cells: BTreeMap<String, Grouped> = BTreeMap::new();
    for (i, e) in entries.iter().enumerate() {
        let Some((stem, n)) = e.cell_file() else {
            continue;
        };
        let cell = cells
            .entry(stem.to_ascii_uppercase())
            .or_insert_with(|| (stem.to_owned(), None, BTreeMap::new()));
        if n == 0 {
            cell.1.get_or_insert(i);
        } else {
            cell.2.entry(n).or_insert(i);
        }
    }
    cells
        .into_values()
        .map(|(name, base, updates)| CellFiles {
            name,
            base,
            updates: updates.into_values().collect(),
        })
        .collect()
}

/// The error when nothing could be loaded: it quotes the first problems met.
pub(crate) fn nothing_loaded(path: &Path, problems: &[Problem]) -> Error {
    let mut reason = String::from("no cell could be loaded");
    let serious: Vec<&Problem> = problems
        .iter()
        .filter(|p| p.severity == Severity::Error)
        .collect();
    for (i, p) in serious.iter().take(3).enumerate() {
        reason.push_str(if i == 0 { ": " } else { "; " });
        reason.push_str(&p.to_string());
    }
    if serious.len() > 3 {
        reason.push_str(&format!(" (and {} more)", serious.len() - 3));
    }
    Error::InvalidInput {
        path: path.to_path_buf(),
        reason,
    }
}

pub(crate) fn is_catalog(path: &Path) -> bool {
    path.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.eq_ignore_ascii_case(CATALOG_FILE_NAME))
}

pub(crate) fn is_base_cell(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e == "000")
}

/// Opens any mix of base cells (`.000`), exchange set catalogues (`CATALOG.031`) and
/// directories into one [`Chart`]; [`crate::Feature::cell`] indexes [`Chart::cells`], in the
/// order the cells were opened.
///
/// - A `.000` is opened with the updates beside it (`.001`, `.002`, …, as [`find_updates`]).
/// - A `CATALOG.031` is opened as an exchange set ([`ExchangeSet`]): its cells with the
///   updates it lists, CRCs checked.
/// - A directory is searched recursively (up to 16 levels) for catalogues; base cells that
///   no catalogue lists, or every base cell when there is no catalogue, are opened by name.
///   Symbolic links to files and directories are followed; a link to a directory already
///   searched (a parent of the link, or one reached another way) is not followed, and is
///   reported as a [`Severity::Warning`] problem naming the link and where it points.
///
/// A cell met twice (by canonical path: also through a link and directly) is loaded once.
/// Problems of the exchange sets (missing files, CRC mismatches, rejected names) and of
/// decoding are on [`Chart::problems`], in the order met.
///
/// This is [`crate::discover`], then the cells decoded in parallel ([`crate::par_load`]) and
/// merged in discovery order ([`Chart::append`]).
///
/// ```
/// let noaa = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa");
/// let chart = encroute_s57::open_any(
///     &[format!("{noaa}/US5AK5SI/US5AK5SI.000"), format!("{noaa}/US5AK5SJ/US5AK5SJ.000")],
///     &encroute_s57::OpenOptions::default(),
/// )?;
/// assert_eq!(chart.cells.len(), 2);
/// assert!(chart.features.iter().any(|f| f.cell == 1));
/// # Ok::<(), encroute_s57::Error>(())
/// ```
///
/// # Errors
/// For a path given: [`Error::Io`] when it does not exist or cannot be read,
/// [`Error::InvalidInput`] for an update file (open its base cell), and the errors of
/// [`crate::open`] for a base cell; for a catalogue, those of [`ExchangeSet::read`]. When
/// nothing could be loaded at all: the error that stopped the first cell found, or
/// [`Error::InvalidInput`] quoting the problems met.
pub fn open_any<P: AsRef<Path>>(paths: &[P], options: &OpenOptions) -> Result<Chart> {
    let mut found = Discoverer::new(options, paths.first().map(AsRef::as_ref));
    // A path that stops discovery is the error, unless a cell given before it fails first.
    let stopped = paths.iter().find_map(|p| found.path(p.as_ref()).err());
    open_discovered(&found.out, options, stopped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iso8211::write::{FieldData, FileBuilder};

    /// A fresh, empty directory for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("encroute-exchange-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A catalogue with one CATD record per `(file, impl, crcs)`.
    fn catalogue(files: &[(&str, &str, &str)]) -> Vec<u8> {
        let mut b = FileBuilder::new();
        b.describe(
            "0001",
            "0100;&   ",
            "ISO/IEC 8211 Record Identifier",
            "",
            "(I(5))",
        );
        b.describe(
            "CATD",
            "1600;&   ",
            "Catalogue Directory Field",
            "RCNM!RCID!FILE!LFIL!VOLM!IMPL!SLAT!WLON!NLAT!ELON!CRCS!COMT",
            "(A(2),I(10),3A,A(3),4R,2A)",
        );
        for (i, (file, imp, crcs)) in files.iter().enumerate() {
            let id = i + 1;
            b.record(&[
                ("0001", FieldData::new().fixed(&format!("{id:05}")).end()),
                (
                    "CATD",
                    FieldData::new()
                        .fixed("CD")
                        .fixed(&format!("{id:010}"))
                        .text(file)
                        .text("")
                        .text("V01X01")
                        .fixed(imp)
                        .text("60.5")
                        .text("-32.5")
                        .text("61")
                        .text("-32")
                        .text(crcs)
                        .text("")
                        .end(),
                ),
            ]);
        }
        b.build()
    }

    #[test]
    fn catd_records_are_read_with_their_subfields() {
        let bytes = catalogue(&[
            ("CATALOG.031", "ASC", ""),
            ("CELLS\\AA000001.000", "BIN", "0000abcd"),
            ("README.TXT", "TXT", "not-a-crc"),
        ]);
        let mut problems = Vec::new();
        let entries = parse_catalog(Path::new("CATALOG.031"), &bytes, &mut problems).unwrap();
        assert_eq!(entries.len(), 3);
        let cell = &entries[1];
        assert_eq!(cell.rcid, 2);
        assert_eq!(cell.file, "CELLS\\AA000001.000");
        assert_eq!(cell.file_name(), "AA000001.000");
        assert_eq!(cell.cell_file(), Some(("AA000001", 0)));
        assert_eq!(cell.volume, "V01X01");
        assert_eq!(cell.implementation, Implementation::Binary);
        assert_eq!(cell.bounds, Some(BBox::new(-32.5, 60.5, -32.0, 61.0)));
        assert_eq!(cell.crc, Some(0xABCD));
        assert_eq!(entries[0].cell_file(), None, "CATALOG.031 is not a cell");
        assert_eq!(entries[2].crc, None);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert_eq!(
            (problems[0].record, problems[0].field),
            (
                Some(RecordRef::Catalogue { rcid: 3 }),
                Some(FieldTag(*b"CRCS"))
            )
        );
    }

    #[test]
    fn a_file_that_is_not_a_catalogue_is_an_error() {
        let mut b = FileBuilder::new();
        b.describe("0001", "0100;&   ", "Record identifier", "", "(b12)");
        b.record(&[("0001", FieldData::new().b12(1).end())]);
        let err = parse_catalog(Path::new("X.031"), &b.build(), &mut Vec::new()).unwrap_err();
        assert!(err.to_string().contains("CATD"), "{err}");
    }

    #[test]
    fn names_never_leave_the_root() {
        let dir = scratch("escape");
        let root = dir.join("ENC_ROOT");
        std::fs::create_dir_all(root.join("Sub")).unwrap();
        std::fs::write(dir.join("SECRET.000"), b"x").unwrap();
        std::fs::write(root.join("Sub").join("Cell.000"), b"x").unwrap();
        let canon = root.canonicalize().unwrap();
        for bad in [
            "..\\SECRET.000",
            "SUB\\..\\..\\SECRET.000",
            "\\SECRET.000",
            "/etc/passwd",
            "C:\\SECRET.000",
            "C:SECRET.000",
        ] {
            assert!(resolve(&root, &canon, bad).is_err(), "{bad} accepted");
        }
        // Case differs from the disk: found case-insensitively, component by component.
        let found = resolve(&root, &canon, "SUB\\CELL.000").unwrap().unwrap();
        assert_eq!(found, root.join("Sub").join("Cell.000"));
        assert_eq!(resolve(&root, &canon, "SUB\\NONE.000").unwrap(), None);
        assert_eq!(resolve(&root, &canon, "Sub").unwrap(), None, "a directory");
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.join("SECRET.000"), root.join("LINK.000")).unwrap();
            assert!(resolve(&root, &canon, "LINK.000").is_err());
            std::os::unix::fs::symlink(&dir, root.join("UP")).unwrap();
            assert!(resolve(&root, &canon, "UP\\SECRET.000").is_err());
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn exchange_set_reports_missing_files_crc_mismatch_and_escapes() {
        let dir = scratch("set");
        let root = dir.join("ENC_ROOT");
        std::fs::create_dir_all(&root).unwrap();
        std::fs::write(root.join("README.TXT"), b"hello").unwrap();
        let good = format!("{:08X}", crc32fast::hash(b"hello"));
        std::fs::write(root.join("NOTES.TXT"), b"changed").unwrap();
        let bytes = catalogue(&[
            ("CATALOG.031", "ASC", ""),
            ("AA000001.001", "BIN", ""),
            ("readme.txt", "TXT", &good),
            ("NOTES.TXT", "TXT", "12345678"),
            ("..\\OUTSIDE.TXT", "TXT", ""),
        ]);
        std::fs::write(root.join("CATALOG.031"), bytes).unwrap();
        let set = ExchangeSet::read(&root).unwrap();
        assert_eq!(set.entries.len(), 5);
        assert_eq!(set.entries[2].path, Some(root.join("README.TXT")));
        let by_record = |problems: &[Problem], rcid: u32| -> Vec<(Severity, String)> {
            let record = format!("CATD RCID {rcid}");
            problems
                .iter()
                .filter(|p| p.record_name() == record)
                .map(|p| (p.severity, p.field_name()))
                .collect()
        };
        // The update is missing, and it has no base cell either.
        assert_eq!(
            by_record(&set.problems, 2),
            [
                (Severity::Error, "FILE".to_owned()),
                (Severity::Error, "FILE".to_owned())
            ]
        );
        assert_eq!(
            by_record(&set.problems, 5),
            [(Severity::Error, "FILE".to_owned())]
        );
        assert!(by_record(&set.problems, 3).is_empty());
        let crc = set.verify(&OpenOptions::default());
        assert_eq!(crc.len(), 1, "{crc:?}");
        assert_eq!(crc[0].file, root.join("NOTES.TXT"));
        assert_eq!(crc[0].severity, Severity::Error);
        assert!(crc[0].message.contains("12345678"), "{}", crc[0].message);
        // Nothing to load: an error quoting the problems.
        let err = set.open(&OpenOptions::default()).unwrap_err();
        assert!(matches!(err, Error::InvalidInput { .. }), "{err}");
        assert!(err.to_string().contains("no cell could be loaded"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn cell_files_beside_a_catalogue_whose_paths_do_not_resolve_are_used() {
        // The catalogue names AA000001\AA000001.000 and its updates, but sits in AA000001/ itself.
        let dir = scratch("beside");
        let root = dir.join("AA000001");
        std::fs::create_dir_all(&root).unwrap();
        for f in ["AA000001.000", "AA000001.001"] {
            std::fs::write(root.join(f), b"cell").unwrap();
        }
        let bytes = catalogue(&[
            ("CATALOG.031", "ASC", ""),
            ("AA000001\\AA000001.000", "BIN", ""),
            ("AA000001\\AA000001.001", "BIN", ""),
            ("AA000001\\AA000001.002", "BIN", ""),
            ("AA000001\\AA000002.000", "BIN", ""),
        ]);
        std::fs::write(root.join("CATALOG.031"), bytes).unwrap();
        let set = ExchangeSet::read(&root).unwrap();
        let paths: Vec<Option<PathBuf>> = set.entries.iter().map(|e| e.path.clone()).collect();
        assert_eq!(
            paths[1..],
            [
                Some(root.join("AA000001.000")),
                Some(root.join("AA000001.001")),
                None,
                None
            ]
        );
        let said: Vec<(Severity, String, String)> = set
            .problems
            .iter()
            .filter(|p| !p.message.contains("root directory is named"))
            .map(|p| (p.severity, p.record_name(), p.message.clone()))
            .collect();
        assert_eq!(
            said,
            [
                (
                    Severity::Warning,
                    "CATD RCID 2".to_owned(),
                    format!(
                        "the base cell \"AA000001\\\\AA000001.000\" is not where the catalogue's path puts it but beside the catalogue: {} is loaded, with the 1 listed update file beside it",
                        root.join("AA000001.000").display()
                    )
                ),
                (
                    Severity::Error,
                    "CATD RCID 4".to_owned(),
                    "the update file \"AA000001\\\\AA000001.002\" listed in the catalogue is missing from the exchange set".to_owned()
                ),
                (
                    Severity::Error,
                    "CATD RCID 5".to_owned(),
                    "the base cell \"AA000001\\\\AA000002.000\" listed in the catalogue is missing from the exchange set".to_owned()
                ),
            ]
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn mutated_catalogues_never_panic() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/data/iho-s58/AA500006/ENC_ROOT/CATALOG.031"
        );
        let bytes = std::fs::read(path).unwrap();
        let name = Path::new("CATALOG.031");
        let full = parse_catalog(name, &bytes, &mut Vec::new()).unwrap();
        assert_eq!(full.len(), 7);
        for cut in 0..bytes.len() {
            let mut problems = Vec::new();
            if let Ok(entries) = parse_catalog(name, &bytes[..cut], &mut problems) {
                assert!(entries.len() <= full.len());
            }
        }
        // Byte flips with a fixed xorshift seed.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        for _ in 0..4000 {
            let mut m = bytes.clone();
            for _ in 0..3 {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let at = (state % m.len() as u64) as usize;
                m[at] ^= (state >> 32) as u8 | 1;
            }
            let _ = parse_catalog(name, &m, &mut Vec::new());
        }
    }
}
