//! The pairs of a batch: a CSV table or JSON lines of `id, from_lat, from_lon, to_lat, to_lon`
//! and optional per-row vessel columns `draft, ukc, clearance`.
//!
//! A row that cannot be used (a missing or non-numeric position, a latitude beyond 90°, a
//! negative draft) is kept as a row with its error, so that one bad row never stops the others
//! and every row of the file has its answer. Only a file that cannot be read, or a table
//! without the four position columns, is refused whole.

use std::fmt;
use std::path::{Path, PathBuf};

use encroute_grid::VesselProfile;
use encroute_s57::LonLat;
use serde_json::{Map, Value};

/// The columns a pairs file must have.
pub const REQUIRED_COLUMNS: [&str; 4] = ["from_lat", "from_lon", "to_lat", "to_lon"];
/// The optional columns: the row's id and its vessel (over the vessel given for all rows).
pub const OPTIONAL_COLUMNS: [&str; 4] = ["id", "draft", "ukc", "clearance"];

/// One row of a pairs file: where it is, its id, and its pair or why it cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub struct PairRow {
    /// The line of the file the row starts on (1 = the first line; a CSV header is line 1).
    pub line: u64,
    /// The row's `id` as given (a string in a CSV; any JSON scalar in JSON lines), or the
    /// row's number (1 = the first row) when the file has no id.
    pub id: Value,
    /// The pair, or what is wrong with the row in one sentence.
    pub pair: Result<Pair, String>,
}

/// Two positions and the row's own vessel figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    /// Start.
    pub from: LonLat,
    /// Goal.
    pub to: LonLat,
    /// The row's vessel columns.
    pub vessel: RowVessel,
}

/// A row's vessel columns; each one given replaces the batch vessel's figure.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RowVessel {
    /// Draft in metres.
    pub draft: Option<f64>,
    /// Under-keel clearance in metres.
    pub ukc: Option<f64>,
    /// Hazard clearance in metres.
    pub clearance: Option<f64>,
}

impl RowVessel {
    /// `base` with this row's figures in place of its own.
    pub fn apply(&self, base: &VesselProfile) -> VesselProfile {
        let mut v = base.clone();
        if let Some(d) = self.draft {
            v.draft = d;
        }
        if let Some(u) = self.ukc {
            v.ukc = u;
        }
        if let Some(c) = self.clearance {
            v.clearance = c;
        }
        v
    }
}

/// The rows of a pairs file, and the columns (or JSON keys) it has that are not used.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pairs {
    /// Every row, in the file's order.
    pub rows: Vec<PairRow>,
    /// Columns or keys of the file that encroute does not read, in the order met.
    pub unused: Vec<String>,
}

/// A pairs file that cannot be read at all.
#[derive(Debug)]
pub enum PairsError {
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A CSV table without one of [`REQUIRED_COLUMNS`] (or a header that cannot be read).
    Header {
        /// The file.
        source: String,
        /// What is wrong.
        problem: String,
    },
}

impl fmt::Display for PairsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PairsError::Read { path, source } => {
                write!(f, "cannot read the pairs file {}: {source}", path.display())
            }
            PairsError::Header { source, problem } => write!(f, "{source}: {problem}"),
        }
    }
}

impl std::error::Error for PairsError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PairsError::Read { source, .. } => Some(source),
            PairsError::Header { .. } => None,
        }
    }
}

/// The largest pairs file read, bytes (1 GiB: some ten million rows).
pub const MAX_PAIRS_BYTES: u64 = 1 << 30;

/// Reads a pairs file: JSON lines when its first character (after a byte-order mark and
/// blanks) is `{`, a CSV table with a header otherwise.
///
/// # Errors
/// [`PairsError`] for a file that cannot be read or a table without a required column.
pub fn read_pairs(path: &Path) -> Result<Pairs, PairsError> {
    let bytes = encroute_s57::files::read_regular(path, MAX_PAIRS_BYTES).map_err(|source| {
        PairsError::Read {
            path: path.to_path_buf(),
            source,
        }
    })?;
    parse_pairs(&bytes, &path.display().to_string())
}

/// Parses the bytes of a pairs file named `source` (for messages), as [`read_pairs`].
///
/// # Errors
/// As [`read_pairs`].
pub fn parse_pairs(bytes: &[u8], source: &str) -> Result<Pairs, PairsError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match bytes.iter().find(|b| !b.is_ascii_whitespace()) {
        Some(b'{') => Ok(json_lines(bytes)),
        _ => csv_table(bytes, source),
    }
}

/// The rows of JSON lines: one object per non-blank line.
fn json_lines(bytes: &[u8]) -> Pairs {
    let mut pairs = Pairs::default();
    let mut number = 0u64;
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        if line.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        number += 1;
        let line_no = i as u64 + 1;
        let row = match serde_json::from_slice::<Value>(line) {
            Ok(Value::Object(map)) => {
                note_unused(map.keys().map(String::as_str), &mut pairs.unused);
                json_row(line_no, number, &map)
            }
            Ok(_) => bad_row(line_no, number, "the line is not a JSON object".into()),
            Err(e) => bad_row(line_no, number, format!("the line is not JSON ({e})")),
        };
        pairs.rows.push(row);
    }
    pairs
}

/// One JSON object as a row.
fn json_row(line: u64, number: u64, map: &Map<String, Value>) -> PairRow {
    let id = match map.get("id") {
        Some(v @ (Value::String(_) | Value::Number(_) | Value::Bool(_))) => v.clone(),
        None | Some(Value::Null) => Value::from(number),
        Some(_) => return bad_row(line, number, "id must be a string or a number".into()),
    };
    let field = |name: &str| -> Result<Option<f64>, String> {
        match map.get(name) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::Number(n)) => Ok(n.as_f64()),
            Some(other) => Err(format!("{name} must be a number, not {other}")),
        }
    };
    PairRow {
        line,
        id,
        pair: pair_from(field),
    }
}

/// The rows of a CSV table with a header.
fn csv_table(bytes: &[u8], source: &str) -> Result<Pairs, PairsError> {
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(bytes);
    let header_problem = |problem: String| PairsError::Header {
        source: source.to_string(),
        problem,
    };
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| header_problem(format!("the header cannot be read ({e})")))?
        .iter()
        .map(|h| h.to_ascii_lowercase())
        .collect();
    let column = |name: &str| header.iter().position(|h| h == name);
    let missing: Vec<&str> = REQUIRED_COLUMNS
        .into_iter()
        .filter(|c| column(c).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(header_problem(format!(
            "the table has no column {} (its first line must name the columns: id,from_lat,from_lon,to_lat,to_lon and optionally draft,ukc,clearance)",
            missing.join(", ")
        )));
    }
    let mut pairs = Pairs::default();
    note_unused(header.iter().map(String::as_str), &mut pairs.unused);
    let id_col = column("id");
    for (i, record) in reader.records().enumerate() {
        let number = i as u64 + 1;
        let row = match record {
            Ok(r) => {
                let line = r
                    .position()
                    .map_or(number + 1, |p| line_at(bytes, p.byte()));
                let cell = |name: &str| column(name).and_then(|c| r.get(c)).unwrap_or("");
                let id = match id_col {
                    Some(c) => Value::from(r.get(c).unwrap_or("")),
                    None => Value::from(number),
                };
                let field = |name: &str| -> Result<Option<f64>, String> {
                    match cell(name) {
                        "" => Ok(None),
                        text => text
                            .parse::<f64>()
                            .map(Some)
                            .map_err(|_| format!("{name} \"{text}\" is not a number")),
                    }
                };
                PairRow {
                    line,
                    id,
                    pair: pair_from(field),
                }
            }
            Err(e) => {
                let line = e
                    .position()
                    .map_or(number + 1, |p| line_at(bytes, p.byte()));
                bad_row(line, number, format!("the row cannot be read ({e})"))
            }
        };
        pairs.rows.push(row);
    }
    Ok(pairs)
}

/// The line (1 = the first) of the first character at or after byte `offset` of `bytes` that
/// is not blank: the csv reader starts a record where the last one ended, before any blank
/// lines it skips, and its own line count does not count them.
fn line_at(bytes: &[u8], offset: u64) -> u64 {
    let start = usize::try_from(offset).map_or(bytes.len(), |o| o.min(bytes.len()));
    let blank = bytes[start..]
        .iter()
        .take_while(|b| b.is_ascii_whitespace())
        .count();
    let end = (start + blank).min(bytes.len());
    bytes[..end].iter().filter(|&&b| b == b'\n').count() as u64 + 1
}

/// A row that cannot be used, with its number as its id.
fn bad_row(line: u64, number: u64, why: String) -> PairRow {
    PairRow {
        line,
        id: Value::from(number),
        pair: Err(why),
    }
}

/// Notes the names among `names` that are not columns encroute reads.
fn note_unused<'a>(names: impl Iterator<Item = &'a str>, unused: &mut Vec<String>) {
    for name in names {
        let known = REQUIRED_COLUMNS.contains(&name) || OPTIONAL_COLUMNS.contains(&name);
        if !known && !unused.iter().any(|u| u == name) {
            unused.push(name.to_string());
        }
    }
}

/// The start and goal of a row whose numeric fields `field` reads by the names of
/// [`REQUIRED_COLUMNS`] (`Ok(None)` for an absent or empty one, `Err` with the sentence for
/// one that is not a number), or what is wrong with them in one sentence: a position missing,
/// a latitude beyond ±90° or a longitude beyond ±180° (NaN is neither). `plan batch`'s files
/// and Python's `Grid.plan_many` rows are checked by this one function.
///
/// # Errors
/// The first problem found, in the order of [`REQUIRED_COLUMNS`].
pub fn ends_from(
    field: impl Fn(&str) -> Result<Option<f64>, String>,
) -> Result<(LonLat, LonLat), String> {
    let position = |lat: &str, lon: &str| -> Result<LonLat, String> {
        let need = |name: &str| field(name)?.ok_or_else(|| format!("{name} is missing"));
        let (y, x) = (need(lat)?, need(lon)?);
        if !(y.is_finite() && (-90.0..=90.0).contains(&y)) {
            return Err(format!(
                "{lat} {y} is not a latitude: give decimal degrees from -90 to 90"
            ));
        }
        if !(x.is_finite() && (-180.0..=180.0).contains(&x)) {
            return Err(format!(
                "{lon} {x} is not a longitude: give decimal degrees from -180 to 180"
            ));
        }
        Ok(LonLat::new(x, y))
    };
    Ok((
        position("from_lat", "from_lon")?,
        position("to_lat", "to_lon")?,
    ))
}

/// The pair of a row whose numeric fields `field` reads (`None` for an empty one).
fn pair_from(field: impl Fn(&str) -> Result<Option<f64>, String>) -> Result<Pair, String> {
    let (from, to) = ends_from(&field)?;
    let length = |name: &str| -> Result<Option<f64>, String> {
        match field(name)? {
            Some(v) if !(v.is_finite() && v >= 0.0) => Err(format!(
                "{name} {v} is not a length: give a number of metres ≥ 0"
            )),
            other => Ok(other),
        }
    };
    Ok(Pair {
        from,
        to,
        vessel: RowVessel {
            draft: length("draft")?,
            ukc: length("ukc")?,
            clearance: length("clearance")?,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Pairs {
        parse_pairs(text.as_bytes(), "pairs.csv").unwrap()
    }

    #[test]
    fn a_csv_table_gives_one_row_per_record_with_its_line() {
        let p = parse(
            "id,from_lat,from_lon,to_lat,to_lon,draft,port\n\
             a,38.99,-76.37,38.41,-76.349,,Annapolis\n\
             \n\
             b, 38.9 ,-76.4,95,-76.3,2\n\
             c,38.9,-76.4,38.5,-76.3,-1\n\
             d,38.9,x,38.5,-76.3\n\
             e,38.9,-76.4\n",
        );
        assert_eq!(p.unused, vec!["port".to_string()]);
        assert_eq!(p.rows.len(), 5);
        let a = &p.rows[0];
        assert_eq!((a.line, a.id.as_str()), (2, Some("a")));
        let pair = a.pair.as_ref().unwrap();
        assert_eq!(pair.from, LonLat::new(-76.37, 38.99));
        assert_eq!(pair.to, LonLat::new(-76.349, 38.41));
        assert_eq!(pair.vessel, RowVessel::default());
        assert_eq!(p.rows[1].line, 4);
        assert_eq!(
            p.rows[1].pair,
            Err("to_lat 95 is not a latitude: give decimal degrees from -90 to 90".into())
        );
        assert_eq!(
            p.rows[2].pair,
            Err("draft -1 is not a length: give a number of metres ≥ 0".into())
        );
        assert_eq!(p.rows[3].pair, Err("from_lon \"x\" is not a number".into()));
        assert_eq!(p.rows[4].pair, Err("to_lat is missing".into()));
        assert_eq!(p.rows[4].id, Value::from("e"));
    }

    #[test]
    fn a_table_without_a_position_column_is_refused_whole() {
        let e = parse_pairs(b"id,from_lat,from_lon,to_lat\n1,2,3,4\n", "p.csv").unwrap_err();
        assert!(e
            .to_string()
            .starts_with("p.csv: the table has no column to_lon"));
        // Header names are matched without regard to case; no id column numbers the rows.
        let p = parse("FROM_LAT,From_Lon,to_lat,to_lon,Draft\n1,2,3,4,5\n1,2,3,4,\n");
        assert_eq!(p.rows[0].id, Value::from(1));
        assert_eq!(p.rows[1].id, Value::from(2));
        assert_eq!(p.rows[0].pair.as_ref().unwrap().vessel.draft, Some(5.0));
        assert!(p.unused.is_empty());
    }

    #[test]
    fn json_lines_keep_their_ids_and_report_bad_lines() {
        let text = "\u{feff}{\"id\": 7, \"from_lat\": 1, \"from_lon\": 2, \"to_lat\": 3, \"to_lon\": 4, \"ukc\": 0.5, \"note\": \"x\"}\n\
                    \n\
                    [1, 2]\n\
                    {\"id\": \"b\", \"from_lat\": \"1\"}\n\
                    {\"from_lat\": 1, \"from_lon\": 2, \"to_lat\": 3, \"to_lon\": 4, \"draft\": null}\n\
                    {oops\n";
        let p = parse(text);
        assert_eq!(p.unused, vec!["note".to_string()]);
        assert_eq!(p.rows.len(), 5);
        assert_eq!(p.rows[0].id, Value::from(7));
        assert_eq!(p.rows[0].pair.as_ref().unwrap().vessel.ukc, Some(0.5));
        assert_eq!(p.rows[1].line, 3);
        assert_eq!(p.rows[1].pair, Err("the line is not a JSON object".into()));
        assert_eq!(p.rows[2].id, Value::from("b"));
        assert_eq!(
            p.rows[2].pair,
            Err("from_lat must be a number, not \"1\"".into())
        );
        assert_eq!(p.rows[3].id, Value::from(4));
        assert!(p.rows[3].pair.is_ok());
        assert_eq!(p.rows[4].line, 6);
        assert!(p.rows[4]
            .pair
            .as_ref()
            .unwrap_err()
            .starts_with("the line is not JSON"));
    }

    #[test]
    fn a_row_vessel_replaces_only_what_it_gives() {
        let base = VesselProfile::new(2.0).with_ukc(0.5).with_clearance(30.0);
        let row = RowVessel {
            draft: Some(3.0),
            ukc: None,
            clearance: Some(0.0),
        };
        let v = row.apply(&base);
        assert_eq!((v.draft, v.ukc, v.clearance), (3.0, 0.5, 0.0));
    }
}
