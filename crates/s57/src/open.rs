//! The public way in: open a base cell (`.000`) with its updates, or decode cells from bytes,
//! into an owned [`Chart`] with typed attributes and assembled geometry.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::bbox::BBox;
use crate::catalogue::{self, AttrType};
use crate::codes::{AttributeCode, ObjectClass};
use crate::decode::{decode_file, DecodedFile};
use crate::error::{Error, FieldTag, RecordRef, Result};
use crate::model::{
    AttrValue, Attribute, Cancellation, CellInfo, Chart, Feature, FeatureRef, Geometry, Primitive,
    Problem, Severity,
};
use crate::records::{BuildKeyHasher, CellRecords};
use crate::update::Updater;

/// How to open a cell. Build it with [`OpenOptions::new`] and the setters, or as a struct
/// literal ending in `..Default::default()`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OpenOptions {
    /// Apply the update files found beside the base cell (default `true`).
    pub apply_updates: bool,
    /// Largest file accepted, in bytes (default 256 MiB; the largest ENC cells are ~5 MB).
    pub max_file_size: u64,
}

impl Default for OpenOptions {
    fn default() -> Self {
        OpenOptions {
            apply_updates: true,
            max_file_size: 256 << 20,
        }
    }
}

impl OpenOptions {
    /// The default options: updates applied, files up to 256 MiB.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets whether updates are applied.
    #[must_use]
    pub fn apply_updates(mut self, apply: bool) -> Self {
        self.apply_updates = apply;
        self
    }

    /// Sets the largest file accepted, in bytes.
    #[must_use]
    pub fn max_file_size(mut self, bytes: u64) -> Self {
        self.max_file_size = bytes;
        self
    }
}

/// Opens a base cell (`.000`) and applies the updates found beside it (`.001`, `.002`, …, in
/// order).
///
/// # Errors
/// [`Error::Io`] when a file cannot be read, [`Error::InvalidInput`] for an update file given
/// as base, [`Error::LimitExceeded`] for a file over the size limit, [`Error::Format`] when the
/// base file is not valid ISO 8211 / S-57. Problems in updates are reported on the chart.
pub fn open(path: impl AsRef<Path>) -> Result<Chart> {
    open_with(path, &OpenOptions::default())
}

/// [`open`] with options.
///
/// # Errors
/// As [`open`].
pub fn open_with(path: impl AsRef<Path>, options: &OpenOptions) -> Result<Chart> {
    let path = path.as_ref();
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if ext.len() == 3 && ext.bytes().all(|b| b.is_ascii_digit()) && ext != "000" {
        return Err(Error::InvalidInput {
            path: path.to_path_buf(),
            reason: "this is an update file; open the base cell (.000) instead".into(),
        });
    }
    let updates = if options.apply_updates {
        find_updates(path)?
    } else {
        Vec::new()
    };
    open_files(path, &updates, options)
}

/// The update files beside a base cell: same stem, a three-digit extension from `001`, sorted
/// by number. Gaps are kept (they are reported when the chain is applied).
///
/// # Errors
/// [`Error::Io`] when the directory cannot be listed.
pub fn find_updates(base: &Path) -> Result<Vec<PathBuf>> {
    let dir = match base.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let stem = base.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    let io = |source| Error::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let p = entry.map_err(io)?.path();
        let (Some(s), Some(e)) = (
            p.file_stem().and_then(|s| s.to_str()),
            p.extension().and_then(|e| e.to_str()),
        ) else {
            continue;
        };
        if s.eq_ignore_ascii_case(stem) && e.len() == 3 {
            if let Ok(n) = e.parse::<u32>() {
                if n > 0 {
                    found.push((n, p));
                }
            }
        }
    }
    found.sort();
    Ok(found.into_iter().map(|(_, p)| p).collect())
}

/// Reads a file, refusing one over [`OpenOptions::max_file_size`] and anything that is not a
/// regular file ([`crate::files::read_regular`]): the one reader of cell, update, catalogue
/// and text files.
pub(crate) fn read_limited(path: &Path, options: &OpenOptions) -> Result<Vec<u8>> {
    crate::files::read_regular(path, options.max_file_size).map_err(|source| {
        if crate::files::too_large(&source) {
            Error::LimitExceeded {
                file: path.to_path_buf(),
                what: "file size in bytes",
                limit: options.max_file_size,
                actual: std::fs::metadata(path)
                    .map_or(0, |m| m.len())
                    .max(options.max_file_size.saturating_add(1)),
            }
        } else {
            Error::Io {
                path: path.to_path_buf(),
                source,
            }
        }
    })
}

/// Opens a base cell and exactly the update files given, applied in the order given.
///
/// # Errors
/// As [`open`].
pub fn open_files(base: &Path, updates: &[PathBuf], options: &OpenOptions) -> Result<Chart> {
    let mut chart = Chart::default();
    open_files_into(&mut chart, base, updates, options)?;
    Ok(chart)
}

/// [`open_files`] adding the cell to an existing chart (for exchange sets of several cells).
/// Returns the index of the new cell in [`Chart::cells`].
///
/// # Errors
/// As [`open`]; on error the chart is left unchanged.
pub fn open_files_into(
    chart: &mut Chart,
    base: &Path,
    updates: &[PathBuf],
    options: &OpenOptions,
) -> Result<usize> {
    let base_bytes = read_limited(base, options)?;
    let mut update_bytes = Vec::with_capacity(updates.len());
    for u in updates {
        update_bytes.push((u.as_path(), read_limited(u, options)?));
    }
    let refs: Vec<(&Path, &[u8])> = update_bytes
        .iter()
        .map(|(p, b)| (*p, b.as_slice()))
        .collect();
    decode_cell_into(chart, base, &base_bytes, &refs)
}

/// Decodes a cell from bytes: `base` is the `.000` file (its name is used in problems and
/// errors), `updates` the update files in order, each with its name.
///
/// ```
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/noaa/US5AK5QG/US5AK5QG.000");
/// let bytes = std::fs::read(path)?;
/// let chart = encroute_s57::decode_cell(std::path::Path::new("US5AK5QG.000"), &bytes, &[])?;
/// assert_eq!(chart.cells[0].name, "US5AK5QG");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`Error::Format`] when the base file is not valid ISO 8211 / S-57.
pub fn decode_cell(base_name: &Path, base: &[u8], updates: &[(&Path, &[u8])]) -> Result<Chart> {
    decode_one(base_name, base, updates)
}

/// The records of one cell with its updates applied, before geometry assembly.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodedCell {
    /// The records.
    pub records: CellRecords,
    /// The update files applied, in order.
    pub updates: Vec<PathBuf>,
    /// Issue date (DSID ISDT) of the last update applied, empty when none.
    pub update_date: String,
    /// The update that cancels the cell (DSID EDTN 0), if one does: the records are those
    /// the updates before it left, the cancelling file is not in `updates`, and no update
    /// after it is applied.
    pub cancelled: Option<Cancellation>,
}

/// The decoded records of a cell with its updates applied, before geometry assembly; what
/// was wrong is pushed to `problems`.
///
/// # Errors
/// As [`decode_cell`].
pub fn decode_records(
    base_name: &Path,
    base: &[u8],
    updates: &[(&Path, &[u8])],
    problems: &mut Vec<Problem>,
) -> Result<DecodedCell> {
    let decoded = decode_file(base_name, base, problems)?;
    let mut cell = base_records(base_name, decoded, problems);
    let mut updater = Updater::new(&cell);
    let mut applied = Vec::new();
    for (i, (name, bytes)) in updates.iter().enumerate() {
        if let Some(c) = &updater.cancelled {
            problems.push(Problem::error(
                *name,
                format!(
                    "the cell was cancelled by update {} ({}), so this later update is not applied",
                    c.update,
                    c.file
                        .file_name()
                        .unwrap_or(c.file.as_os_str())
                        .to_string_lossy()
                ),
            ));
            continue;
        }
        let expected = updater.updn + 1;
        if let Some(n) = update_number(name) {
            if n > expected {
                problems.push(Problem::error(
                    *name,
                    format!(
                        "update {expected} is missing from the chain: this and the {} later update file(s) are not applied",
                        updates.len() - i - 1
                    ),
                ));
                break;
            }
        }
        let upd = match decode_file(name, bytes, problems) {
            Ok(u) => u,
            Err(e) => {
                problems.push(Problem::error(
                    *name,
                    format!("the update file cannot be decoded, so it and later ones are not applied: {e}"),
                ));
                break;
            }
        };
        if updater.apply(&mut cell, name, upd, problems) {
            applied.push(name.to_path_buf());
        }
    }
    let update_date = updater.update_date.clone();
    let cancelled = updater.cancelled.take();
    updater.finish(&mut cell);
    Ok(DecodedCell {
        records: cell,
        updates: applied,
        update_date,
        cancelled,
    })
}

fn update_number(name: &Path) -> Option<u32> {
    let e = name.extension()?.to_str()?;
    (e.len() == 3).then(|| e.parse().ok()).flatten()
}

/// Moves a decoded base file into [`CellRecords`], reporting what does not fit a base cell.
fn base_records(file: &Path, decoded: DecodedFile, problems: &mut Vec<Problem>) -> CellRecords {
    // `field` is a tag, or empty when the problem names none.
    let mut warn = |severity, record, field: &[u8], message: String| {
        let p = Problem::new(severity, file, message).at(record);
        problems.push(if field.is_empty() {
            p
        } else {
            p.in_field(FieldTag::new(field))
        });
    };
    let dsid = decoded.dsid;
    let dspm = match decoded.dspm {
        Some(p) => p,
        None => {
            warn(
                Severity::Error,
                RecordRef::Dspm,
                b"",
                "the base cell has no DSPM record; S-57 defaults (COMF 10000000, SOMF 10) are used"
                    .into(),
            );
            crate::records::DatasetParams::default()
        }
    };
    if dspm.hdat != 2 {
        warn(
            Severity::Warning,
            RecordRef::Dspm,
            b"HDAT",
            format!(
                "horizontal datum is {}, not WGS-84 (2); coordinates are used as they are",
                dspm.hdat
            ),
        );
    }
    if dspm.coun != 1 {
        warn(
            Severity::Warning,
            RecordRef::Dspm,
            b"COUN",
            format!(
                "coordinate units are {}, not latitude/longitude (1)",
                dspm.coun
            ),
        );
    }
    let mut vectors = crate::records::VectorMap::with_capacity_and_hasher(
        decoded.vectors.len(),
        Default::default(),
    );
    let (mut noin, mut nocn, mut noed, mut nofa) = (0u32, 0u32, 0u32, 0u32);
    for v in decoded.vectors {
        let r = v.record;
        match r.rcnm {
            110 => noin += 1,
            120 => nocn += 1,
            130 => noed += 1,
            140 => nofa += 1,
            _ => {}
        }
        if v.ruin != 1 {
            warn(
                Severity::Warning,
                RecordRef::Vector {
                    rcnm: None,
                    rcid: Some(r.rcid),
                },
                b"VRID",
                format!("RUIN is {} in a base cell (expected 1, insert)", v.ruin),
            );
        }
        if vectors.insert((r.rcnm, r.rcid), r).is_some() {
            warn(
                Severity::Error,
                RecordRef::Vector {
                    rcnm: None,
                    rcid: None,
                },
                b"VRID",
                "two vector records have the same name; the later one is kept".into(),
            );
        }
    }
    let mut features = Vec::with_capacity(decoded.features.len());
    for f in decoded.features {
        if f.ruin != 1 {
            warn(
                Severity::Warning,
                RecordRef::Feature {
                    rcid: f.record.rcid,
                },
                b"FRID",
                format!("RUIN is {} in a base cell (expected 1, insert)", f.ruin),
            );
        }
        features.push(f.record);
    }
    let counts = [
        ("NOIN", dsid.noin, noin),
        ("NOCN", dsid.nocn, nocn),
        ("NOED", dsid.noed, noed),
        ("NOFA", dsid.nofa, nofa),
    ];
    for (name, said, found) in counts {
        if said != found {
            warn(
                Severity::Warning,
                RecordRef::Dssi,
                name.as_bytes(),
                format!("{name} says {said} records, the file holds {found}"),
            );
        }
    }
    // Summed wide: four counts from the file may add up past u32 (found by fuzzing).
    let said_features: u64 = [dsid.nomr, dsid.nocr, dsid.nogr, dsid.nolr]
        .into_iter()
        .map(u64::from)
        .sum();
    if said_features != features.len() as u64 {
        warn(
            Severity::Warning,
            RecordRef::Dssi,
            b"NOGR",
            format!(
                "NOMR+NOCR+NOGR+NOLR say {said_features} feature records, the file holds {}",
                features.len()
            ),
        );
    }
    CellRecords {
        dsid,
        dspm,
        vectors,
        features,
    }
}

/// Catalogue types by attribute code (the catalogue's own lookup is a linear search).
fn attr_types() -> &'static HashMap<u16, AttrType, BuildKeyHasher> {
    static TYPES: OnceLock<HashMap<u16, AttrType, BuildKeyHasher>> = OnceLock::new();
    TYPES.get_or_init(|| {
        catalogue::attributes()
            .iter()
            .map(|a| (a.code, a.kind))
            .collect()
    })
}

/// Types an attribute value by the catalogue; `Err` when it does not parse as its type.
fn typed(code: u16, raw: &str) -> Result<AttrValue, AttrType> {
    let v = raw.trim();
    if v.is_empty() {
        return Ok(AttrValue::Unknown);
    }
    let kind = attr_types().get(&code).copied().unwrap_or(AttrType::Text);
    let parsed = match kind {
        AttrType::Enum => v.parse().ok().map(AttrValue::Enum),
        AttrType::List => v
            .split(',')
            .map(|s| s.trim().parse().ok())
            .collect::<Option<Vec<u32>>>()
            .map(AttrValue::List),
        AttrType::Integer => v.parse().ok().map(AttrValue::Integer),
        AttrType::Float => v
            .parse::<f64>()
            .ok()
            .filter(|f| f.is_finite())
            .map(AttrValue::Float),
        AttrType::Coded | AttrType::Text => Some(AttrValue::Text(raw.to_owned())),
    };
    parsed.ok_or(kind)
}

fn type_name(kind: AttrType) -> &'static str {
    match kind {
        AttrType::Enum => "an enumeration value",
        AttrType::List => "a list of enumeration values",
        AttrType::Integer => "an integer",
        AttrType::Float => "a number",
        AttrType::Coded | AttrType::Text => "text",
    }
}

/// Decodes a cell from bytes into an existing chart; returns the index of the new cell.
///
/// # Errors
/// As [`decode_cell`]; on error the chart is left unchanged.
pub fn decode_cell_into(
    chart: &mut Chart,
    base_name: &Path,
    base: &[u8],
    updates: &[(&Path, &[u8])],
) -> Result<usize> {
    let one = decode_one(base_name, base, updates)?;
    let index = chart.cells.len();
    chart.append(one);
    Ok(index)
}

/// Decodes a cell into a chart of its own (every [`Feature::cell`] is 0).
fn decode_one(base_name: &Path, base: &[u8], updates: &[(&Path, &[u8])]) -> Result<Chart> {
    let mut problems = Vec::new();
    let DecodedCell {
        records: mut cell,
        updates: applied,
        update_date,
        cancelled: _,
    } = decode_records(base_name, base, updates, &mut problems)?;
    // Geometry needs only the vector records: the feature records are consumed, so their
    // attribute text moves into the chart rather than being copied.
    let records = std::mem::take(&mut cell.features);
    let mut features = Vec::with_capacity(records.len());
    let mut issues = Vec::new();
    let mut coverage = Vec::new();
    let mut assembler = crate::geometry::Assembler::new(&cell);
    for mut fr in records {
        let mut attributes = Vec::with_capacity(fr.attf.len() + fr.natf.len());
        let (attf, natf) = (std::mem::take(&mut fr.attf), std::mem::take(&mut fr.natf));
        for (national, list) in [(false, attf), (true, natf)] {
            for (code, raw) in list {
                let value = match typed(code, &raw) {
                    Ok(v) => v,
                    Err(kind) => {
                        problems.push(
                            Problem::warning(
                                base_name,
                                format!(
                                    "attribute {} value {raw:?} is not {}; it is kept as text",
                                    AttributeCode(code),
                                    type_name(kind)
                                ),
                            )
                            .at(RecordRef::Feature { rcid: fr.rcid })
                            .in_field(FieldTag(if national { *b"NATF" } else { *b"ATTF" })),
                        );
                        AttrValue::Text(raw.clone())
                    }
                };
                attributes.push(Attribute {
                    code: AttributeCode(code),
                    value,
                    raw,
                    national,
                });
            }
        }
        let geometry = assemble(&mut assembler, &fr, base_name, &mut issues, &mut problems);
        if fr.objl == ObjectClass::M_COVR.0 {
            let catcov = attributes.iter().find(|a| a.code == AttributeCode::CATCOV);
            if catcov.is_some_and(|a| a.value == AttrValue::Enum(1)) {
                if let Geometry::Area(polys) = &geometry {
                    coverage.extend(polys.iter().cloned());
                }
            }
        }
        features.push(Feature {
            cell: 0,
            rcid: fr.rcid,
            prim: Primitive::from_code(fr.prim),
            grup: fr.grup,
            objl: ObjectClass(fr.objl),
            rver: fr.rver,
            agen: fr.agen,
            fidn: fr.fidn,
            fids: fr.fids,
            attributes,
            related: fr
                .ffpt
                .iter()
                .map(|p| FeatureRef {
                    agen: p.agen,
                    fidn: p.fidn,
                    fids: p.fids,
                    rind: p.rind,
                })
                .collect(),
            geometry,
        });
    }
    let info = cell_info(&cell, base_name, applied, update_date, coverage);
    Ok(Chart {
        cells: vec![info],
        features,
        problems,
    })
}

/// Assembles one feature's geometry, its issues becoming problems naming the feature.
fn assemble(
    assembler: &mut crate::geometry::Assembler<'_>,
    fr: &crate::records::FeatureRecord,
    file: &Path,
    issues: &mut Vec<crate::geometry::GeometryIssue>,
    problems: &mut Vec<Problem>,
) -> Geometry {
    issues.clear();
    let geometry = assembler.assemble(fr, issues);
    for issue in issues.drain(..) {
        problems.push(
            Problem::new(issue.severity, file, issue.message)
                .at(RecordRef::Feature { rcid: fr.rcid })
                .in_field(issue.field),
        );
    }
    geometry
}

/// What is known of a decoded cell, with the coverage gathered from its M_COVR features.
fn cell_info(
    cell: &CellRecords,
    base_name: &Path,
    updates: Vec<PathBuf>,
    update_date: String,
    coverage: Vec<crate::model::Polygon>,
) -> CellInfo {
    let name = {
        let dsnm = cell.dsid.dsnm.trim();
        let stem = Path::new(dsnm)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("");
        if stem.is_empty() {
            base_name
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("")
                .to_owned()
        } else {
            stem.to_owned()
        }
    };
    CellInfo {
        name,
        path: base_name.to_path_buf(),
        updates,
        edition: cell.dsid.edtn.trim().parse().unwrap_or(0),
        update: cell.dsid.updn.trim().parse().unwrap_or(0),
        issue_date: cell.dsid.isdt.trim().to_owned(),
        update_date,
        intended_usage: cell.dsid.intu,
        scale: cell.dspm.cscl,
        comf: cell.dspm.comf,
        somf: cell.dspm.somf,
        bbox: bbox(cell),
        coverage,
    }
}

/// A cell's information and no-data coverage, from [`summarise_cell`].
pub(crate) struct CellSummaryParts {
    pub info: CellInfo,
    /// The polygons of M_COVR features with CATCOV = 2.
    pub no_data: Vec<crate::model::Polygon>,
    /// The update that cancels the cell, if one does.
    pub cancelled: Option<Cancellation>,
}

/// The [`CellInfo`] that [`decode_cell`] gives, and the no-data coverage, decoding the
/// records and applying the updates as it does but typing no attribute and assembling the
/// geometry of the M_COVR features only.
///
/// # Errors
/// As [`decode_cell`].
pub(crate) fn summarise_cell(
    base_name: &Path,
    base: &[u8],
    updates: &[(&Path, &[u8])],
    problems: &mut Vec<Problem>,
) -> Result<CellSummaryParts> {
    let DecodedCell {
        records: cell,
        updates: applied,
        update_date,
        cancelled,
    } = decode_records(base_name, base, updates, problems)?;
    let mut issues = Vec::new();
    let (mut coverage, mut no_data) = (Vec::new(), Vec::new());
    let mut assembler = crate::geometry::Assembler::new(&cell);
    for fr in cell
        .features
        .iter()
        .filter(|f| f.objl == ObjectClass::M_COVR.0)
    {
        let geometry = assemble(&mut assembler, fr, base_name, &mut issues, problems);
        // As a full decode finds it: the first CATCOV among ATTF then NATF, typed.
        let catcov = fr
            .attf
            .iter()
            .chain(&fr.natf)
            .find(|(code, _)| *code == AttributeCode::CATCOV.0)
            .and_then(|(code, raw)| typed(*code, raw).ok());
        let into = match catcov {
            Some(AttrValue::Enum(1)) => &mut coverage,
            Some(AttrValue::Enum(2)) => &mut no_data,
            _ => continue,
        };
        if let Geometry::Area(polys) = geometry {
            into.extend(polys);
        }
    }
    let info = cell_info(&cell, base_name, applied, update_date, coverage);
    Ok(CellSummaryParts {
        info,
        no_data,
        cancelled,
    })
}

/// The bounding box of every coordinate of the cell's vector records, in degrees.
fn bbox(cell: &CellRecords) -> Option<BBox> {
    if cell.dspm.comf == 0 {
        return None;
    }
    let mut b: Option<[i32; 4]> = None;
    let mut add = |y: i32, x: i32| {
        let r = b.get_or_insert([x, y, x, y]);
        r[0] = r[0].min(x);
        r[1] = r[1].min(y);
        r[2] = r[2].max(x);
        r[3] = r[3].max(y);
    };
    for v in cell.vectors.values() {
        for c in &v.coords {
            add(c[0], c[1]);
        }
        for c in &v.coords3d {
            add(c[0], c[1]);
        }
    }
    let f = f64::from(cell.dspm.comf);
    b.map(|[w, s, e, n]| {
        BBox::new(
            f64::from(w) / f,
            f64::from(s) / f,
            f64::from(e) / f,
            f64::from(n) / f,
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::CellBuilder;

    /// DSSI record counts of u32::MAX each once overflowed their sum (a panic in builds with
    /// overflow checks); now they are a warning like any other wrong count.
    #[test]
    fn record_counts_near_u32_max_are_a_warning_not_an_overflow() {
        let mut cell = CellBuilder::new("ZZ5TEST1");
        cell.point("BOYLAT", (-76.4, 38.9), &[]);
        let mut bytes = cell.build();
        // DSSI's data: DSTR 2, AALL 1, NALL 2, then NOMR, NOCR, NOGR, NOLR (4 bytes each).
        let at = bytes
            .windows(4)
            .position(|w| w == [2, 1, 2, 0])
            .expect("the DSSI field");
        bytes[at + 3..at + 19].fill(0xFF);
        let chart = decode_cell(Path::new("ZZ5TEST1.000"), &bytes, &[]).unwrap();
        assert_eq!(chart.features.len(), 1);
        assert!(chart.problems.iter().any(|p| p.message
            == "NOMR+NOCR+NOGR+NOLR say 17179869180 feature records, the file holds 1"));
    }
}
