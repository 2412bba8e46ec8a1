//! The IHO S-58 validation datasets in `tests/data/iho-s58`: every dataset is opened as an
//! exchange set with no panic; it decodes, or fails with an error naming file, record and
//! field. Each cell file's records (by RCNM and RCID), its DSID text and its feature
//! attributes are checked against the text dump beside the dataset (`*_000.txt`,
//! `*_001.txt`); the problems reported per dataset are listed in [`EXPECTED`]. Also: the two
//! adjacent Alaska NOAA cells opened together, and the `tests/data/noaa` directory.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use encroute_s57::iso8211::Reader;
use encroute_s57::{
    decode_records, open, open_any, Chart, Error, ExchangeSet, OpenOptions, Problem, Severity,
};

fn iho() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/iho-s58")
}

fn noaa() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/noaa")
}

/// Every file below `dir`, sorted.
fn files_below(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn latin1(bytes: &[u8]) -> String {
    bytes.iter().map(|&b| char::from(b)).collect()
}

/// A reader of the text dumps: records separated by blank lines, one `TAG:\t` line per
/// field, repeated groups on following lines starting with a tab; `<n>` for binary
/// subfields, `text!` for variable-length ASCII ones. The first block is the DDR.
mod dump {
    /// One field: its tag and its lines (continuation lines appended, tab removed).
    pub struct Field {
        pub tag: String,
        pub lines: Vec<Vec<u8>>,
    }

    /// One data record.
    pub struct Record {
        pub fields: Vec<Field>,
    }

    impl Record {
        pub fn field(&self, tag: &str) -> Option<&Field> {
            self.fields.iter().find(|f| f.tag == tag)
        }

        /// `(RCNM, RCID)` from the record identifier field (DSID, DSPM, VRID, FRID, …).
        pub fn name(&self) -> Option<(u32, u32)> {
            let f = self.fields.iter().find(|f| f.tag != "0001")?;
            let n = numbers(f.lines.first()?);
            Some((*n.first()?, *n.get(1)?))
        }
    }

    /// The leading `<n>` numbers of a line (stops at the first text).
    pub fn numbers(line: &[u8]) -> Vec<u32> {
        let mut out = Vec::new();
        let mut rest = line;
        while let Some(r) = rest.strip_prefix(b"<") {
            let Some(end) = r.iter().position(|&b| b == b'>') else {
                break;
            };
            let Some(n) = std::str::from_utf8(&r[..end])
                .ok()
                .and_then(|s| s.parse().ok())
            else {
                break;
            };
            out.push(n);
            rest = &r[end + 1..];
        }
        out
    }

    /// The `(ATTL, ATVL)` groups of an ATTF/NATF/ATTV field: `<code>text!` repeated.
    pub fn attributes(field: &Field) -> Vec<(u16, Vec<u8>)> {
        let mut out = Vec::new();
        for line in &field.lines {
            let mut rest = line.as_slice();
            while let Some(r) = rest.strip_prefix(b"<") {
                let Some(end) = r.iter().position(|&b| b == b'>') else {
                    break;
                };
                let Some(code) = std::str::from_utf8(&r[..end])
                    .ok()
                    .and_then(|s| s.parse().ok())
                else {
                    break;
                };
                let r = &r[end + 1..];
                let stop = r.iter().position(|&b| b == b'!').unwrap_or(r.len());
                out.push((code, r[..stop].to_vec()));
                rest = r.get(stop + 1..).unwrap_or_default();
            }
        }
        out
    }

    fn crlf_to_lf(bytes: &[u8]) -> Vec<u8> {
        let mut out = Vec::with_capacity(bytes.len());
        let mut i = 0;
        while let Some(&b) = bytes.get(i) {
            if b == b'\r' && bytes.get(i + 1) == Some(&b'\n') {
                i += 1;
                continue;
            }
            out.push(b);
            i += 1;
        }
        out
    }

    /// Parses a dump. Some dumps were written with CRLF line ends (every LF of the output,
    /// including those inside text values, became CRLF): they are turned back first.
    pub fn parse(bytes: &[u8]) -> Vec<Record> {
        let first_line = bytes.split(|&b| b == b'\n').next().unwrap_or_default();
        let unix;
        let bytes = if first_line.ends_with(b"\r") {
            unix = crlf_to_lf(bytes);
            unix.as_slice()
        } else {
            bytes
        };
        let mut records = Vec::new();
        let mut current: Option<Record> = None;
        let mut in_ddr = false;
        for line in bytes.split(|&b| b == b'\n') {
            if line.is_empty() {
                records.extend(current.take());
                in_ddr = false;
                continue;
            }
            let tagged = line.len() > 5
                && line[4] == b':'
                && line[5] == b'\t'
                && line[..4]
                    .iter()
                    .all(|b| b.is_ascii_uppercase() || b.is_ascii_digit());
            if tagged && &line[..4] == b"0000" {
                in_ddr = true;
                continue;
            }
            if in_ddr {
                continue;
            }
            if tagged {
                let tag = String::from_utf8_lossy(&line[..4]).into_owned();
                let value = line[6..].to_vec();
                let rec = current.get_or_insert_with(|| Record { fields: Vec::new() });
                rec.fields.push(Field {
                    tag,
                    lines: vec![value],
                });
            } else if let Some(f) = current.as_mut().and_then(|r| r.fields.last_mut()) {
                match line.strip_prefix(b"\t") {
                    // The next repeated group.
                    Some(group) => f.lines.push(group.to_vec()),
                    // A text value holding a line feed goes on.
                    None => {
                        if let Some(last) = f.lines.last_mut() {
                            last.push(b'\n');
                            last.extend_from_slice(line);
                        }
                    }
                }
            }
        }
        records.extend(current);
        records
    }
}

/// The records of one file as the dump lists them: `(RCNM, RCID)` in file order.
fn dump_names(records: &[dump::Record]) -> Vec<(u32, u32)> {
    records.iter().filter_map(dump::Record::name).collect()
}

/// The records of one file as our ISO 8211 reader finds them: `(RCNM, RCID)` of the first
/// field after the record identifier, and the error that ended the file early, if any.
fn reader_names(bytes: &[u8]) -> (Vec<(u32, u32)>, Option<Error>) {
    let reader = Reader::new(bytes).unwrap();
    let mut out = Vec::new();
    for rec in reader.records() {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => return (out, Some(e)),
        };
        let Some(f) = rec.fields().find(|f| f.tag() != b"0001") else {
            continue;
        };
        let get = |l: &str| f.get(l).ok().flatten().and_then(|v| v.as_u64());
        if let (Some(rcnm), Some(rcid)) = (get("RCNM"), get("RCID")) {
            out.push((rcnm as u32, rcid as u32));
        }
    }
    (out, None)
}

/// Our reader sees the records of the dump, in order; were it to stop early, the records
/// before would be the dump's and the error would name the next record and its field.
fn assert_reader_matches(file: &Path, bytes: &[u8], names: &[(u32, u32)]) {
    match reader_names(bytes) {
        (ours, None) => assert_eq!(ours, names, "{}", file.display()),
        (ours, Some(e)) => {
            assert_eq!(ours, names[..ours.len()], "{}", file.display());
            match e {
                Error::Format { record, field, .. } => {
                    assert_eq!(
                        record,
                        Some(ours.len() as u32 + 1),
                        "{}: {e}",
                        file.display()
                    );
                    assert!(field.is_some(), "{}: {e}", file.display());
                }
                other => panic!("{}: {other}", file.display()),
            }
        }
    }
}

/// Counts by RCNM, e.g. `{10: 1, 20: 1, 100: 52, 110: 41, …}`.
fn by_rcnm(names: &[(u32, u32)]) -> BTreeMap<u32, usize> {
    let mut m = BTreeMap::new();
    for (rcnm, _) in names {
        *m.entry(*rcnm).or_insert(0) += 1;
    }
    m
}

/// Checks one base cell against its dump: record counts and names by RCNM, DSID text and
/// every feature's ATTF values. Returns the counts by RCNM.
fn check_base_against_dump(cell: &Path, dump_path: &Path) -> BTreeMap<u32, usize> {
    let bytes = std::fs::read(cell).unwrap();
    let dumped = dump::parse(&std::fs::read(dump_path).unwrap());
    let names = dump_names(&dumped);
    assert_eq!(
        names.len(),
        dumped.len(),
        "{}: a record without a name",
        dump_path.display()
    );
    assert_reader_matches(cell, &bytes, &names);
    let mut problems = Vec::new();
    let decoded = match decode_records(cell, &bytes, &[], &mut problems) {
        Ok(d) => d,
        Err(e) => {
            assert_names_file_record_field(&e, cell);
            return by_rcnm(&names);
        }
    };
    let r = &decoded.records;
    let mut features: Vec<u32> = r.features.iter().map(|f| f.rcid).collect();
    // Features and vectors by their record identifier field (AA400010 has a feature record
    // with RCNM 101).
    let named = |tag: &str| -> Vec<(u32, u32)> {
        dumped
            .iter()
            .filter(|r| r.field(tag).is_some())
            .filter_map(dump::Record::name)
            .collect()
    };
    let mut dump_features: Vec<u32> = named("FRID").iter().map(|n| n.1).collect();
    features.sort_unstable();
    dump_features.sort_unstable();
    assert_eq!(features, dump_features, "{}: feature RCIDs", cell.display());
    let mut vectors: Vec<(u32, u32)> = r.vectors.keys().map(|k| (u32::from(k.0), k.1)).collect();
    let mut dump_vectors: Vec<(u32, u32)> = named("VRID");
    vectors.sort_unstable();
    dump_vectors.sort_unstable();
    dump_vectors.dedup();
    assert_eq!(vectors, dump_vectors, "{}: vector names", cell.display());
    // DSID text subfields: DSNM!EDTN!UPDN! after the four binary ones.
    let dsid = dumped[0].field("DSID").expect("the first record is DSID");
    let line = &dsid.lines[0];
    // RCNM, RCID, EXPP, INTU come first, each `<n>`.
    let mut text_start = 0;
    for _ in 0..4 {
        text_start += line[text_start..].iter().position(|&b| b == b'>').unwrap() + 1;
    }
    let texts: Vec<String> = line[text_start..]
        .split(|&b| b == b'!')
        .take(3)
        .map(latin1)
        .collect();
    assert_eq!(
        [
            r.dsid.dsnm.as_str(),
            r.dsid.edtn.as_str(),
            r.dsid.updn.as_str()
        ],
        [texts[0].as_str(), texts[1].as_str(), texts[2].as_str()],
        "{}",
        cell.display()
    );
    // Feature attributes, where the dump's ATVL is ASCII. Features are matched by RCID and,
    // where a cell repeats an RCID (AA500004 has two features RCID 134), by file order.
    let mut by_rcid: BTreeMap<u32, Vec<&encroute_s57::records::FeatureRecord>> = BTreeMap::new();
    for f in &r.features {
        by_rcid.entry(f.rcid).or_default().push(f);
    }
    let mut seen: BTreeMap<u32, usize> = BTreeMap::new();
    let mut compared = 0;
    for rec in &dumped {
        let (Some(_), Some((_, rcid))) = (rec.field("FRID"), rec.name()) else {
            continue;
        };
        let nth = seen.entry(rcid).or_insert(0);
        let ours = &by_rcid[&rcid][*nth].attf;
        *nth += 1;
        let Some(attf) = rec.field("ATTF") else {
            continue;
        };
        let theirs = dump::attributes(attf);
        if theirs.iter().any(|(_, v)| !v.is_ascii()) {
            continue;
        }
        let theirs: Vec<(u16, String)> = theirs.into_iter().map(|(c, v)| (c, latin1(&v))).collect();
        if theirs.len() < ours.len() {
            // The dump tool cut the field at a 0x1E byte: the next attribute code holds one.
            let next = ours[theirs.len()].0.to_le_bytes();
            assert!(
                next.contains(&0x1E)
                    || ours[..theirs.len()]
                        .iter()
                        .any(|(c, _)| c.to_le_bytes().contains(&0x1E)),
                "{}: feature RCID {rcid}: dump {theirs:?}, decoded {ours:?}",
                cell.display()
            );
            assert_eq!(
                &ours[..theirs.len()],
                &theirs[..],
                "{}: feature RCID {rcid}",
                cell.display()
            );
        } else {
            assert_eq!(ours, &theirs, "{}: feature RCID {rcid}", cell.display());
        }
        compared += 1;
    }
    assert!(
        compared > 0 || !dumped.iter().any(|r| r.field("ATTF").is_some()),
        "{}",
        cell.display()
    );
    by_rcnm(&names)
}

/// An update file against its dump: every record, by name, in order.
fn check_update_against_dump(file: &Path, dump_path: &Path) -> BTreeMap<u32, usize> {
    let bytes = std::fs::read(file).unwrap();
    let dumped = dump::parse(&std::fs::read(dump_path).unwrap());
    let names = dump_names(&dumped);
    assert_eq!(names.len(), dumped.len(), "{}", dump_path.display());
    assert_reader_matches(file, &bytes, &names);
    by_rcnm(&names)
}

fn assert_names_file_record_field(e: &Error, file: &Path) {
    match e {
        Error::Format {
            file: f,
            record,
            field,
            ..
        } => {
            assert_eq!(f.file_name(), file.file_name(), "{e}");
            assert!(record.is_some() && field.is_some(), "{e}");
        }
        other => panic!("{}: not a format error: {other}", file.display()),
    }
}

/// What we report per dataset, as `(file name, record, field, severity, words of the
/// message)`. Every problem reported must be listed here and every row must be reported.
/// Where the S-58 dataset tests an exchange set rule, the row is the check that catches it
/// (CRC mismatches, missing files, a catalogue record that does not parse, an update beside
/// a cell that the catalogue does not list, a root not named ENC_ROOT, a missing catalogue);
/// the others come from decoding (DSSI counts, updates, topology).
type Row = (
    &'static str,
    &'static str,
    &'static str,
    Severity,
    &'static str,
);

use Severity::{Error as E, Warning as W};

const EXPECTED: &[(&str, &[Row])] = &[
    ("AA3MSPAN", &[]),
    (
        "AA400001",
        &[(
            "AA400001.000",
            "feature RCID 55",
            "FSPT",
            E,
            "does not close",
        )],
    ),
    ("AA400002", &[]),
    (
        "AA400003",
        &[("AA400003.000", "CATD RCID 2", "CRCS", E, "80BD5318 but")],
    ),
    (
        "AA400004",
        &[(
            "AA400004.000",
            "DSSI",
            "NOGR",
            W,
            "say 40 feature records, the file holds 39",
        )],
    ),
    (
        "AA400005",
        &[("AA400005.000", "CATD RCID 2", "CRCS", E, "053E1E76 but")],
    ),
    (
        "AA400006",
        &[
            ("AA400006.000", "DSPM", "HDAT", W, "not WGS-84"),
            (
                "AA400006.000",
                "feature RCID 76",
                "VRPT",
                E,
                "begin and end nodes",
            ),
            (
                "AA400006.000",
                "feature RCID 77",
                "VRPT",
                E,
                "begin and end nodes",
            ),
        ],
    ),
    (
        "AA400008",
        &[
            ("AA400008", "", "", W, "no CATALOG.031"),
            ("AA400008.000", "feature RCID 43", "ATTF", W, "NATQUA"),
            (
                "AA400008.000",
                "feature RCID 63",
                "FSPT",
                W,
                "interior ring",
            ),
            (
                "AA400008.000",
                "feature RCID 63",
                "FSPT",
                W,
                "exterior ring",
            ),
            (
                "AA400008.000",
                "feature RCID 65",
                "FSPT",
                W,
                "interior ring",
            ),
            (
                "AA400008.000",
                "feature RCID 147",
                "FSPT",
                W,
                "interior ring",
            ),
        ],
    ),
    (
        "AA400009",
        &[
            ("AA400009.000", "DSSI", "NOIN", W, "says 34"),
            ("AA400009.000", "DSSI", "NOCN", W, "says 37"),
            (
                "AA400009.000",
                "feature RCID 60",
                "VRPT",
                E,
                "begin and end nodes",
            ),
        ],
    ),
    (
        "AA400010",
        &[
            (
                "CATALOG.031",
                "CATD RCID 2",
                "FILE",
                W,
                "AA400010.001 is beside the cell but not listed",
            ),
            ("AA400010.000", "CATD RCID 2", "CRCS", E, "407A3FAC but"),
            ("AA400010.000", "feature RCID 2", "FSPT", W, "ORNT 3"),
            ("AA400010.000", "feature RCID 34", "FSPT", W, "ORNT 3"),
        ],
    ),
    (
        "AA400011",
        &[
            (
                "AA400011.001",
                "feature RCID 99",
                "ATTF",
                E,
                "does not have",
            ),
            (
                "AA400011.001",
                "feature RCID 99",
                "RVER",
                E,
                "record version is 3",
            ),
            (
                "AA400011.000",
                "feature RCID 99",
                "FSPT",
                E,
                "edge RCID 173",
            ),
            (
                "AA400011.000",
                "feature RCID 99",
                "FSPT",
                E,
                "edge RCID 174",
            ),
            (
                "AA400011.000",
                "feature RCID 99",
                "FSPT",
                E,
                "edge RCID 175",
            ),
        ],
    ),
    (
        "AA400012",
        &[
            (
                "CATALOG.031",
                "CATD RCID 4",
                "FILE",
                W,
                "\"12BRIDGE\" listed in the catalogue is missing",
            ),
            (
                "CATALOG.031",
                "CATD RCID 5",
                "FILE",
                W,
                "\"AA400B.TIF\" listed in the catalogue is missing",
            ),
            (
                "CATALOG.031",
                "CATD RCID 9",
                "FILE",
                W,
                "\"AABRIDGE.PNG\" listed in the catalogue is missing",
            ),
            ("AA400012.000", "CATD RCID 2", "CRCS", E, "BBE28437 but"),
            ("AA400012.000", "DSSI", "NOGR", W, "say 335"),
            ("AA400012.000", "feature RCID 151", "ATTF", W, "NATQUA"),
            ("AA400012.000", "feature RCID 294", "ATTF", W, "CATWRK"),
            ("AA400012.000", "feature RCID 336", "ATTF", W, "SCAMIN"),
            ("AA400012.000", "feature RCID 335", "ATTF", W, "ELEVAT"),
        ],
    ),
    (
        "AA400013",
        &[
            ("00400013.000", "CATD RCID 2", "CRCS", E, "A1B952B9 but"),
            ("00400013.000", "DSPM", "COUN", W, "coordinate units are 2"),
        ],
    ),
    (
        "AA400014",
        &[("00700014.000", "CATD RCID 2", "CRCS", E, "F8347AFC but")],
    ),
    (
        "AA400015",
        &[
            ("AA400015.000", "CATD RCID 2", "CRCS", E, "CAA46F64 but"),
            (
                "AA400015.000",
                "vector record RCID 16",
                "VRID",
                W,
                "RUIN is 100",
            ),
        ],
    ),
    ("AA400016", &[]),
    (
        "AA500001",
        &[
            ("AA500001.000", "DSSI", "NOIN", W, "says 40"),
            ("AA500001.000", "DSSI", "NOCN", W, "says 215"),
            ("AA500001.000", "feature RCID 67", "ATTF", W, "NATSUR"),
            ("AA500001.000", "feature RCID 67", "ATTF", W, "NATQUA"),
            (
                "AA500001.000",
                "feature RCID 181",
                "FSPT",
                W,
                "against its orientation",
            ),
            (
                "AA500001.000",
                "feature RCID 182",
                "FSPT",
                E,
                "edges RCID 304 does not close",
            ),
            (
                "AA500001.000",
                "feature RCID 182",
                "FSPT",
                E,
                "edges RCID 303 does not close",
            ),
        ],
    ),
    (
        "AA500002",
        &[("AA500002.000", "CATD RCID 2", "CRCS", E, "133CA702 but")],
    ),
    (
        "AA500003",
        &[
            ("AA500003.000", "feature RCID 109", "ATTF", W, "NATQUA"),
            ("AA500003.000", "feature RCID 114", "ATTF", W, "NATQUA"),
        ],
    ),
    // Record 28 holds an ARCC field its DDR does not describe: the field is skipped, so
    // isolated node 25 has no coordinates (see `aa500004_skips_the_undescribed_field`).
    (
        "AA500004",
        &[
            (
                "AA500004.000",
                "record 28 (RCID 25)",
                "ARCC",
                E,
                "field ARCC is not described in the file's DDR; its data was skipped",
            ),
            ("AA500004.000", "DSSI", "NOIN", W, "NOIN says 26 records"),
            ("AA500004.000", "feature RCID 15", "ATTF", W, "NATQUA"),
            (
                "AA500004.000",
                "feature RCID 32",
                "FSPT",
                W,
                "points to 2 nodes",
            ),
            ("AA500004.000", "feature RCID 71", "ATTF", W, "NATQUA"),
            (
                "AA500004.000",
                "feature RCID 134",
                "SG2D",
                E,
                "node RCID 25 has no coordinates",
            ),
        ],
    ),
    (
        "AA500005",
        &[
            (
                "AA500005.000",
                "feature RCID 54",
                "FSPT",
                W,
                "exterior ring",
            ),
            (
                "AA500005.000",
                "feature RCID 55",
                "FSPT",
                W,
                "interior ring",
            ),
            (
                "AA500005.000",
                "feature RCID 56",
                "FSPT",
                W,
                "interior ring",
            ),
        ],
    ),
    (
        "AA500006",
        &[
            (
                "AA500006.000",
                "feature RCID 53",
                "FSPT",
                E,
                "RCID 30 is referenced but not in the cell",
            ),
            (
                "AA500006.000",
                "feature RCID 57",
                "FSPT",
                E,
                "RCID 93 is referenced but not in the cell",
            ),
            (
                "AA500006.000",
                "feature RCID 100",
                "FSPT",
                W,
                "no spatial pointers",
            ),
        ],
    ),
    (
        "AA500007",
        &[
            (
                "AA500007.001",
                "vector edge RCID 26",
                "VRPC",
                E,
                "from index 2 of a list of 2",
            ),
            (
                "AA500007.001",
                "feature RCID 2",
                "FSPC",
                E,
                "announces 3 elements",
            ),
            (
                "AA500007.001",
                "feature RCID 45",
                "FFPC",
                E,
                "announces 2 elements",
            ),
            (
                "AA500007.000",
                "feature RCID 3",
                "FSPT",
                E,
                "does not close",
            ),
        ],
    ),
    ("AA500008", &[]),
    (
        "AA500009",
        &[("AA500009.001", "DSID", "EDTN", E, "edition is \"0\"")],
    ),
    (
        "AA500010",
        &[("AA500010.001", "DSID", "UPDN", E, "update number is \"2\"")],
    ),
    ("AA500011", &[]),
    ("AA500012", &[]),
    (
        "AA500013",
        &[
            (
                "CATALOG.031",
                "CATD RCID 2",
                "CRCS",
                W,
                "\"61.1788444\" is not a CRC-32",
            ),
            ("CATALOG.031", "", "", E, "record structure is broken"),
        ],
    ),
    ("AA500014", &[]),
    (
        "AA500015",
        &[
            ("AA500015.000", "feature RCID 6", "VRPT", E, "edge RCID 28"),
            (
                "AA500015.000",
                "feature RCID 6",
                "FSPT",
                W,
                "neither an edge nor a face",
            ),
            (
                "AA500015.000",
                "feature RCID 6",
                "FSPT",
                E,
                "does not close",
            ),
            ("AA500015.000", "feature RCID 7", "VRPT", E, "edge RCID 28"),
            (
                "AA500015.000",
                "feature RCID 7",
                "FSPT",
                E,
                "does not close",
            ),
            ("AA500015.000", "feature RCID 12", "VRPT", E, "edge RCID 28"),
        ],
    ),
    (
        "AA500016",
        &[
            ("AA500016.001", "CATD RCID 3", "CRCS", E, "EF2CD95F but"),
            (
                "AA500016.001",
                "vector edge RCID 15",
                "VRPC",
                E,
                "index 65535",
            ),
            ("AA500016.001", "feature RCID 31", "FSPC", E, "index 65535"),
            ("AA500016.001", "feature RCID 48", "FFPC", E, "index 65535"),
            (
                "AA500016.000",
                "feature RCID 31",
                "FSPT",
                E,
                "does not close",
            ),
            (
                "AA500016.000",
                "feature RCID 32",
                "FSPT",
                E,
                "does not close",
            ),
        ],
    ),
    // AA500017: five broken exchange sets, each a dataset of its own.
    (
        "AA500017/test-case-1",
        // README.TXT sits outside ENC_ROOT.
        &[(
            "CATALOG.031",
            "CATD RCID 3",
            "FILE",
            W,
            "\"README.TXT\" listed in the catalogue is missing",
        )],
    ),
    (
        "AA500017/test-case-2",
        // The update AA500017.001 sits outside ENC_ROOT: the base cell loads without it.
        &[(
            "CATALOG.031",
            "CATD RCID 4",
            "FILE",
            E,
            "update file \"AA500017.001\" listed in the catalogue is missing",
        )],
    ),
    (
        "AA500017/test-case-3",
        // The base cell sits outside ENC_ROOT: the catalogue's cell cannot load; the stray
        // base cell is found by name and loads without the update.
        &[
            (
                "CATALOG.031",
                "CATD RCID 2",
                "FILE",
                E,
                "base cell \"AA500017.000\" listed in the catalogue is missing",
            ),
            (
                "CATALOG.031",
                "CATD RCID 2",
                "FILE",
                E,
                "its 1 update file(s) cannot be applied",
            ),
            ("AA500017.000", "", "", W, "not listed in any CATALOG.031"),
        ],
    ),
    (
        "AA500017/test-case-4",
        // CATALOG.031 sits above ENC_ROOT: every file it lists is missing there; the cell
        // is found by name in ENC_ROOT and loads with its update.
        &[
            (
                "CATALOG.031",
                "",
                "",
                W,
                "named \"AA500017\"; S-57 names it ENC_ROOT",
            ),
            (
                "CATALOG.031",
                "CATD RCID 2",
                "FILE",
                E,
                "base cell \"AA500017.000\" listed in the catalogue is missing",
            ),
            (
                "CATALOG.031",
                "CATD RCID 3",
                "FILE",
                W,
                "\"README.TXT\" listed in the catalogue is missing",
            ),
            (
                "CATALOG.031",
                "CATD RCID 4",
                "FILE",
                E,
                "update file \"AA500017.001\" listed in the catalogue is missing",
            ),
            (
                "CATALOG.031",
                "CATD RCID 2",
                "FILE",
                E,
                "its 1 update file(s) cannot be applied",
            ),
            ("AA500017.000", "", "", W, "not listed in any CATALOG.031"),
        ],
    ),
    (
        "AA500017/test-case-5",
        // The root directory is named ENC_FILE.
        &[(
            "CATALOG.031",
            "",
            "",
            W,
            "named \"ENC_FILE\"; S-57 names it ENC_ROOT",
        )],
    ),
    (
        "AA500018",
        &[
            ("AA500018.000", "DSSI", "NOIN", W, "says 29"),
            ("AA500018.000", "DSSI", "NOED", W, "says 13"),
        ],
    ),
];

/// The problems of a chart as table rows (file name, record, field, severity).
fn rows(problems: &[Problem]) -> Vec<(String, String, String, Severity)> {
    let mut v: Vec<_> = problems
        .iter()
        .map(|p| {
            (
                p.file
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                p.record_name(),
                p.field_name(),
                p.severity,
            )
        })
        .collect();
    v.sort();
    v
}

/// The problems formatted as table rows, to paste into [`EXPECTED`] when they change.
fn as_table(problems: &[Problem]) -> String {
    problems
        .iter()
        .map(|p| {
            format!(
                "    ({:?}, {:?}, {:?}, {}, {:?}),\n",
                p.file.file_name().unwrap_or_default().to_string_lossy(),
                p.record_name(),
                p.field_name(),
                if p.severity == Severity::Error {
                    "E"
                } else {
                    "W"
                },
                p.message
            )
        })
        .collect()
}

fn open_dataset(dir: &Path) -> std::thread::Result<encroute_s57::error::Result<Chart>> {
    catch_unwind(AssertUnwindSafe(|| {
        open_any(&[dir], &OpenOptions::default())
    }))
}

#[test]
fn every_dataset_is_listed() {
    let mut listed: Vec<&str> = EXPECTED.iter().map(|(d, _)| *d).collect();
    let mut found: Vec<String> = Vec::new();
    for e in std::fs::read_dir(iho()).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name == "AA500017" {
            for c in 1..=5 {
                found.push(format!("AA500017/test-case-{c}"));
            }
        } else {
            found.push(name);
        }
    }
    found.sort();
    listed.sort_unstable();
    assert_eq!(listed, found);
}

/// AA500004 holds a record (28, isolated node RCID 25) with a field (ARCC, arcs) that its
/// DDR does not describe. The field is skipped with a problem naming file, record and field;
/// the node is kept without coordinates and every other record decodes.
#[test]
fn aa500004_skips_the_undescribed_field() {
    let dir = iho().join("AA500004");
    let chart = open_dataset(&dir).expect("no panic").unwrap();
    let p = chart
        .problems
        .iter()
        .find(|p| p.field_name() == "ARCC")
        .expect("the ARCC field is reported");
    assert_eq!(p.file.file_name().unwrap(), "AA500004.000");
    assert_eq!(p.record_name(), "record 28 (RCID 25)");
    assert_eq!(p.severity, Severity::Error);
    // 161 feature records (DSSI NOMR 3 + NOGR 158), all decoded, as in the dump.
    assert_eq!(chart.features.len(), 161);
    let path = dir.join("ENC_ROOT/AA500004.000");
    let bytes = std::fs::read(&path).unwrap();
    let cell = decode_records(&path, &bytes, &[], &mut Vec::new()).unwrap();
    let node = &cell.records.vectors[&(110, 25)];
    assert!(node.coords.is_empty() && node.coords3d.is_empty());
    // The record after it (isolated node 27) is read as usual.
    assert_eq!(
        cell.records.vectors[&(110, 27)].coords,
        [[-325_128_684, 609_654_482]]
    );
}

#[test]
fn every_dataset_opens_with_the_problems_listed() {
    let mut failures = Vec::new();
    for (dataset, expected) in EXPECTED {
        let dir = iho().join(dataset);
        let chart = match open_dataset(&dir) {
            Err(_) => {
                failures.push(format!("{dataset}: panicked"));
                continue;
            }
            Ok(Err(e)) => {
                failures.push(format!("{dataset} does not open: {e}"));
                continue;
            }
            Ok(Ok(chart)) => chart,
        };
        assert!(!chart.cells.is_empty(), "{dataset}");
        for p in &chart.problems {
            // Every problem names its file; those of a record name it.
            assert!(p.file.file_name().is_some(), "{dataset}: {p}");
            assert!(!p.message.is_empty(), "{dataset}: {p}");
        }
        let mut want: Vec<(String, String, String, Severity)> = expected
            .iter()
            .map(|(f, r, fl, s, _)| ((*f).into(), (*r).into(), (*fl).into(), *s))
            .collect();
        want.sort();
        if rows(&chart.problems) != want {
            failures.push(format!(
                "{dataset}: the problems reported differ from the table; reported:\n{}",
                as_table(&chart.problems)
            ));
            continue;
        }
        for (file, record, field, severity, words) in *expected {
            let hit = chart.problems.iter().any(|p| {
                p.file.file_name().is_some_and(|n| n == *file)
                    && p.record_name() == *record
                    && p.field_name() == *field
                    && p.severity == *severity
                    && p.message.contains(words)
            });
            if !hit {
                failures.push(format!(
                    "{dataset}: no problem ({file}, {record}, {field}) saying {words:?}; reported:\n{}",
                    as_table(&chart.problems)
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn records_match_the_text_dumps() {
    let mut total: BTreeMap<u32, usize> = BTreeMap::new();
    let mut files = 0;
    for dump_path in files_below(&iho()) {
        let name = dump_path
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let Some(stem) = name.strip_suffix(".txt") else {
            continue;
        };
        let Some((cell, ext)) = stem.rsplit_once('_') else {
            continue;
        };
        if ext.len() != 3 || !ext.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        let wanted = format!("{cell}.{ext}");
        let dataset = dump_path.parent().unwrap();
        let file = files_below(dataset)
            .into_iter()
            .find(|p| p.file_name().is_some_and(|n| n == wanted.as_str()))
            .unwrap_or_else(|| panic!("{}: no {wanted}", dump_path.display()));
        let counts = catch_unwind(|| {
            if ext == "000" {
                check_base_against_dump(&file, &dump_path)
            } else {
                check_update_against_dump(&file, &dump_path)
            }
        })
        .unwrap_or_else(|_| panic!("{}: failed (see above)", file.display()));
        for (k, v) in counts {
            *total.entry(k).or_insert(0) += v;
        }
        files += 1;
    }
    // 47 dumped files, 8,021 data records (the dumps hold 8,068 "0001" lines, one per DDR);
    // by RCNM: DSID 10, DSPM 20, feature 100, isolated node 110, connected node 120, edge
    // 130; the odd ones are deliberate (a feature record with RCNM 101 in AA400010, a DSID
    // and a vector record with RCNMs 255 and 266).
    assert_eq!(files, 47);
    let expected: BTreeMap<u32, usize> = [
        (10, 46),
        (20, 33),
        (100, 2763),
        (101, 1),
        (110, 1072),
        (120, 1811),
        (130, 2293),
        (255, 1),
        (266, 1),
    ]
    .into_iter()
    .collect();
    assert_eq!(total, expected);
    assert_eq!(total.values().sum::<usize>(), 8068 - 47);
}

#[test]
fn every_catalogue_reads_and_its_cells_resolve() {
    for catalog in files_below(&iho()) {
        if catalog.file_name().is_none_or(|n| n != "CATALOG.031") {
            continue;
        }
        let set = ExchangeSet::read(&catalog).unwrap();
        assert!(set.entries.len() >= 2, "{}", catalog.display());
        assert_eq!(set.entries[0].file, "CATALOG.031");
        for e in &set.entries {
            if let Some(p) = &e.path {
                assert!(p.starts_with(&set.root), "{}", p.display());
            }
        }
        // Every entry that is missing is reported, naming its CATD record.
        for e in set.entries.iter().filter(|e| e.path.is_none()) {
            let record = format!("CATD RCID {}", e.rcid);
            assert!(
                set.problems
                    .iter()
                    .any(|p| p.record_name() == record && p.field_name() == "FILE"),
                "{}: {record}",
                catalog.display()
            );
        }
    }
    let set = ExchangeSet::read(iho().join("AA500006/ENC_ROOT/CATALOG.031")).unwrap();
    assert_eq!(set.cells.len(), 1);
    let cell = &set.cells[0];
    let files: Vec<&str> = cell
        .updates
        .iter()
        .map(|&u| set.entries[u].file.as_str())
        .collect();
    assert_eq!(
        (
            cell.name.as_str(),
            set.entries[cell.base.unwrap()].file.as_str(),
            files
        ),
        (
            "AA500006",
            "AA500006.000",
            vec!["AA500006.001", "AA500006.002"]
        )
    );
    let base = &set.entries[cell.base.unwrap()];
    assert_eq!(base.crc, Some(0x77DD_A7D3));
    // The IHO catalogues store longitudes in SLAT/NLAT and latitudes in WLON/ELON (the cell
    // lies at 61° N 32.5° W): kept as labelled.
    assert_eq!(
        base.bounds.map(|b| b.to_array()),
        Some([60.9666667, -32.5, 61.0042444, -32.4666667])
    );
    assert!(set.problems.is_empty(), "{:?}", set.problems);
    assert!(set.verify(&OpenOptions::default()).is_empty());
}

/// The update chain comes from the catalogue: AA500006 applies .001 and .002 in order.
#[test]
fn catalogue_updates_are_applied_in_order() {
    let chart = open_any(&[iho().join("AA500006/ENC_ROOT")], &OpenOptions::default()).unwrap();
    let cell = &chart.cells[0];
    let names: Vec<String> = cell
        .updates
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["AA500006.001", "AA500006.002"]);
    assert_eq!(cell.update, 2);
    // Without updates: the base as it is.
    let base = open_any(
        &[iho().join("AA500006/ENC_ROOT/CATALOG.031")],
        &OpenOptions::default().apply_updates(false),
    )
    .unwrap();
    assert!(base.cells[0].updates.is_empty());
    assert_eq!(base.cells[0].update, 0);
}

/// Opening the whole AA500017 folder: the five test cases in one chart, each cell once.
#[test]
fn aa500017_as_one_directory() {
    let chart = open_any(&[iho().join("AA500017")], &OpenOptions::default()).unwrap();
    // test-case-1, -2, -4 (by name), -5 from catalogues or by name; test-case-3 by name.
    assert_eq!(chart.cells.len(), 5);
    for (i, c) in chart.cells.iter().enumerate() {
        assert_eq!(c.name, "AA500017");
        assert!(chart.features.iter().any(|f| f.cell == i));
    }
    let with_update = chart.cells.iter().filter(|c| c.update == 1).count();
    // Cases 1, 4 and 5 apply AA500017.001; in 2 and 3 it is out of reach.
    assert_eq!(with_update, 3);
}

#[test]
fn alaska_cells_open_together_into_one_chart() {
    let si = noaa().join("US5AK5SI/US5AK5SI.000");
    let sj = noaa().join("US5AK5SJ/US5AK5SJ.000");
    let both = open_any(&[&si, &sj], &OpenOptions::default()).unwrap();
    let (a, b) = (open(&si).unwrap(), open(&sj).unwrap());
    assert_eq!(both.cells.len(), 2);
    assert_eq!(
        (both.cells[0].name.as_str(), both.cells[1].name.as_str()),
        ("US5AK5SI", "US5AK5SJ")
    );
    assert_eq!(both.features.len(), a.features.len() + b.features.len());
    let in_cell = |i| both.features.iter().filter(|f| f.cell == i).count();
    assert_eq!(
        (in_cell(0), in_cell(1)),
        (a.features.len(), b.features.len())
    );
    // Features keep their own cell's records: the first of SJ is SJ's first.
    assert_eq!(both.features[a.features.len()].rcid, b.features[0].rcid);
    assert_eq!(both.features[a.features.len()].cell, 1);
    for (mine, alone) in both.cells.iter().zip([&a.cells[0], &b.cells[0]]) {
        assert_eq!(mine.scale, alone.scale);
        assert_eq!(mine.coverage, alone.coverage);
        assert!(!mine.coverage.is_empty());
    }
    // The cells share the meridian 151°21' W.
    let (ba, bb) = (
        both.cells[0].bbox.unwrap().to_array(),
        both.cells[1].bbox.unwrap().to_array(),
    );
    assert!(
        (ba[2] - (-151.35)).abs() < 1e-3 && (bb[0] - (-151.35)).abs() < 1e-3,
        "{ba:?} {bb:?}"
    );
    let whole = both.bbox().unwrap().to_array();
    assert_eq!((whole[0], whole[2]), (ba[0], bb[2]));
    // The same cell twice is loaded once.
    let twice = open_any(&[&si, &si], &OpenOptions::default()).unwrap();
    assert_eq!(twice.cells.len(), 1);
    // An update file is not a way in.
    let err = open_any(
        &[noaa().join("US4MD81M/US4MD81M.001")],
        &OpenOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(err, Error::InvalidInput { .. }), "{err}");
}

#[test]
fn noaa_directory_opens_every_cell_with_its_updates() {
    let chart = open_any(&[noaa()], &OpenOptions::default()).unwrap();
    let names: Vec<&str> = chart.cells.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["US4MD81M", "US5AK5QG", "US5AK5SI", "US5AK5SJ"]);
    let md = &chart.cells[0];
    assert_eq!(md.updates.len(), 3);
    assert_eq!(md.update, 3);
    assert_eq!(md.scale, 80_000);
    // No catalogue: said once, as a warning.
    let missing: Vec<&Problem> = chart
        .problems
        .iter()
        .filter(|p| p.message.contains("no CATALOG.031"))
        .collect();
    assert_eq!(missing.len(), 1);
    assert_eq!(missing[0].severity, Severity::Warning);
    for (i, c) in chart.cells.iter().enumerate() {
        assert!(chart.features.iter().any(|f| f.cell == i), "{}", c.name);
        assert!(!c.coverage.is_empty(), "{}", c.name);
    }
    let alone = open(noaa().join("US4MD81M/US4MD81M.000")).unwrap();
    assert_eq!(
        chart.features.iter().filter(|f| f.cell == 0).count(),
        alone.features.len()
    );
}

#[test]
fn a_missing_path_is_an_io_error() {
    let err = open_any(&[iho().join("NO_SUCH_DATASET")], &OpenOptions::default()).unwrap_err();
    assert!(matches!(err, Error::Io { .. }), "{err}");
}

/// AA500017 test case 3 opened at its ENC_ROOT: the catalogue's base cell is missing and
/// nothing else is there, so opening fails, quoting the CATD record; test case 4 opened at
/// its ENC_ROOT has no catalogue there: the cell loads by name with its update.
#[test]
fn an_exchange_set_with_nothing_to_load_is_an_error() {
    let root = iho().join("AA500017/test-case-3/AA500017/ENC_ROOT");
    let err = open_any(&[&root], &OpenOptions::default()).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, Error::InvalidInput { .. }), "{text}");
    assert!(
        text.contains("CATD RCID 2") && text.contains("AA500017.000"),
        "{text}"
    );
    let set = ExchangeSet::read(&root).unwrap();
    assert!(set.open(&OpenOptions::default()).is_err());

    let root = iho().join("AA500017/test-case-4/AA500017/ENC_ROOT");
    let chart = open_any(&[&root], &OpenOptions::default()).unwrap();
    assert_eq!((chart.cells.len(), chart.cells[0].update), (1, 1));
    assert_eq!(rows(&chart.problems).len(), 1, "{:?}", chart.problems);
    assert!(chart.problems[0].message.contains("no CATALOG.031"));
}
