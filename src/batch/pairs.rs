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
///
/// Each line is one record: a quoted field may hold commas and doubled quotes but never a line
/// break, so an unclosed quote spoils its own line only (a general CSV reader reads on to the
/// next closing quote and merges the rows between into one). A row whose number of fields
/// differs from the header's is refused with both counts, never planned with its fields
/// shifted.
fn csv_table(bytes: &[u8], source: &str) -> Result<Pairs, PairsError> {
    let header_problem = |problem: String| PairsError::Header {
        source: source.to_string(),
        problem,
    };
    let mut lines = csv_lines(bytes);
    let Some((header_line, header)) = lines.next() else {
        return Err(header_problem(format!(
            "the file is empty ({COLUMNS_HINT})"
        )));
    };
    let header: Vec<String> = header
        .and_then(csv_fields)
        .map_err(|e| header_problem(format!("line {header_line}, the header: {e}")))?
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
            "the table has no column {} ({COLUMNS_HINT})",
            missing.join(", ")
        )));
    }
    let mut pairs = Pairs::default();
    note_unused(header.iter().map(String::as_str), &mut pairs.unused);
    let id_col = column("id");
    for (i, (line, text)) in lines.enumerate() {
        let number = i as u64 + 1;
        let fields = match text.and_then(csv_fields) {
            Ok(fields) => fields,
            Err(why) => {
                pairs.rows.push(bad_row(line, number, why));
                continue;
            }
        };
        let id = match id_col {
            Some(c) => Value::from(fields.get(c).map_or("", String::as_str)),
            None => Value::from(number),
        };
        let pair = if fields.len() == header.len() {
            let cell = |name: &str| column(name).map_or("", |c| fields[c].as_str());
            pair_from(|name: &str| match cell(name) {
                "" => Ok(None),
                text => text
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| format!("{name} \"{text}\" is not a number")),
            })
        } else {
            Err(format!(
                "the row has {} fields but the header names {} columns",
                fields.len(),
                header.len()
            ))
        };
        pairs.rows.push(PairRow { line, id, pair });
    }
    Ok(pairs)
}

/// What the first line of a CSV table must say.
const COLUMNS_HINT: &str = "its first line must name the columns: id,from_lat,from_lon,to_lat,to_lon and optionally draft,ukc,clearance";

/// The lines of a CSV table that are not blank, with their line numbers (1 = the first) and
/// their text without the line ending, or why a line is not text.
fn csv_lines(bytes: &[u8]) -> impl Iterator<Item = (u64, Result<&str, String>)> {
    bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .filter(|(_, line)| !line.iter().all(u8::is_ascii_whitespace))
        .map(|(i, line)| {
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            let text = std::str::from_utf8(line)
                .map_err(|e| format!("the line is not UTF-8 text (byte {})", e.valid_up_to() + 1));
            (i as u64 + 1, text)
        })
}

/// The fields of one CSV line, trimmed of blanks: separated by commas, a field in double
/// quotes may hold commas and doubled quotes (`""` for one).
///
/// # Errors
/// A quote not closed on the line, or text after a closing quote, naming the field (1 = the
/// first).
fn csv_fields(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut rest = line;
    loop {
        let field = rest.trim_start();
        let (text, after) = match field.strip_prefix('"') {
            Some(quoted) => quoted_field(quoted, fields.len() + 1)?,
            None => match field.split_once(',') {
                Some((text, after)) => (text.trim_end().to_string(), Some(after)),
                None => (field.trim_end().to_string(), None),
            },
        };
        fields.push(text);
        match after {
            Some(after) => rest = after,
            None => return Ok(fields),
        }
    }
}

/// A quoted field whose opening quote is already read (`s` starts after it): its text and the
/// rest of the line after its separating comma (`None` at the end of the line).
fn quoted_field(s: &str, number: usize) -> Result<(String, Option<&str>), String> {
    let mut text = String::new();
    let mut chars = s.char_indices();
    while let Some((i, c)) = chars.next() {
        if c != '"' {
            text.push(c);
            continue;
        }
        let after = &s[i + 1..];
        if after.starts_with('"') {
            text.push('"');
            chars.next();
            continue;
        }
        let after = after.trim_start();
        return match after.strip_prefix(',') {
            Some(rest) => Ok((text, Some(rest))),
            None if after.is_empty() => Ok((text, None)),
            None => Err(format!("field {number} has text after its closing quote")),
        };
    }
    Err(format!(
        "the quote that opens field {number} is not closed on its line"
    ))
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
             b, 38.9 ,-76.4,95,-76.3,2,\n\
             c,38.9,-76.4,38.5,-76.3,-1,\n\
             d,38.9,x,38.5,-76.3,,\n\
             e,38.9,-76.4,,,,\n",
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
    fn a_malformed_csv_row_spoils_its_own_line_only() {
        let p = parse(
            "id,from_lat,from_lon,to_lat,to_lon\r\n\
             a,38.99,-76.37,38.41,-76.349\r\n\
             \"b,38.99,-76.37,38.41,-76.349\n\
             c,38.99,-76.37,38.41,-76.349\n\
             d,38.99,-76.37,38.41,-76.349,extra\n\
             e,38.99,-76.37\n\
             \"f, \"\"the\"\" pier\" , 38.99,-76.37,38.41,-76.349\n\
             \"g\"x,38.99,-76.37,38.41,-76.349\n\
             h,38.99,-76.37,38.41,-76.349\n",
        );
        let ids: Vec<&str> = p.rows.iter().filter_map(|r| r.id.as_str()).collect();
        assert_eq!(p.rows.len(), 8, "{ids:?}");
        let lines: Vec<u64> = p.rows.iter().map(|r| r.line).collect();
        assert_eq!(lines, [2, 3, 4, 5, 6, 7, 8, 9]);
        assert!(p.rows[0].pair.is_ok());
        assert_eq!(
            p.rows[1].pair,
            Err("the quote that opens field 1 is not closed on its line".into())
        );
        assert_eq!(p.rows[2].id, Value::from("c"));
        assert!(p.rows[2].pair.is_ok());
        assert_eq!(p.rows[3].id, Value::from("d"));
        assert_eq!(
            p.rows[3].pair,
            Err("the row has 6 fields but the header names 5 columns".into())
        );
        assert_eq!(
            p.rows[4].pair,
            Err("the row has 3 fields but the header names 5 columns".into())
        );
        assert_eq!(p.rows[5].id, Value::from("f, \"the\" pier"));
        assert!(p.rows[5].pair.is_ok());
        assert_eq!(
            p.rows[6].pair,
            Err("field 1 has text after its closing quote".into())
        );
        assert!(p.rows[7].pair.is_ok());
        let e = parse_pairs(b"\n\n", "p.csv").unwrap_err().to_string();
        assert!(e.starts_with("p.csv: the file is empty"), "{e}");
        let e = parse_pairs(b"\"id,from_lat\n", "p.csv")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "p.csv: line 1, the header: the quote that opens field 1 is not closed on its line"
        );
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
