//! The one error type of this crate, split by who is at fault: the file's bytes
//! ([`Error::Format`]), a valid but unsupported construct ([`Error::Unsupported`]), a limit the
//! caller set ([`Error::LimitExceeded`]), the caller ([`Error::InvalidInput`]) or the system
//! ([`Error::Io`]).
//!
//! Problems that leave the rest of a cell usable (a broken feature, a wrong update record) are
//! not errors: they become [`crate::Problem`]s on the chart.

use std::fmt;
use std::path::{Path, PathBuf};

/// A field tag as it appears in an ISO 8211 directory (four ASCII characters in S-57, e.g.
/// `SG2D`). Tags of other lengths are cut or padded with spaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FieldTag(pub [u8; 4]);

impl FieldTag {
    /// The tag for the given bytes (cut to four, padded with spaces).
    pub fn new(bytes: &[u8]) -> Self {
        let mut tag = [b' '; 4];
        for (t, b) in tag.iter_mut().zip(bytes) {
            *t = *b;
        }
        FieldTag(tag)
    }
}

impl fmt::Display for FieldTag {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for &b in &self.0 {
            let c = if b.is_ascii_graphic() || b == b' ' {
                char::from(b)
            } else {
                '?'
            };
            write!(f, "{c}")?;
        }
        Ok(())
    }
}

/// The record of a file that a format [`Error`] or a [`crate::Problem`] is tied to, displayed
/// as the messages name it (`record 12 (RCID 5)`, `feature RCID 42`, `DSPM`, …).
///
/// ```
/// use encroute_s57::RecordRef;
/// assert_eq!(RecordRef::at(Some(12), Some(5)).unwrap().to_string(), "record 12 (RCID 5)");
/// assert_eq!(RecordRef::at(None, None), None);
/// assert_eq!(RecordRef::vector(130, 7).to_string(), "vector edge RCID 7");
/// assert_eq!(RecordRef::Feature { rcid: 42 }.to_string(), "feature RCID 42");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum RecordRef {
    /// A record by its place in the file (0 is the data descriptive record) and its RCID when
    /// known: `record 12 (RCID 5)`, `record 12`.
    Index {
        /// Index of the record in the file.
        index: u32,
        /// Its record identification number (RCID), when known.
        rcid: Option<u32>,
    },
    /// A record known by its RCID only: `record RCID 5`.
    Rcid {
        /// Its record identification number.
        rcid: u32,
    },
    /// The data set identification record: `DSID`.
    Dsid,
    /// The data set structure information of the DSID record (its DSSI field), as the
    /// record-count checks name it: `DSSI`.
    Dssi,
    /// The data set parameter record: `DSPM`.
    Dspm,
    /// A feature record: `feature RCID 42`.
    Feature {
        /// Its record identification number.
        rcid: u32,
    },
    /// A vector record: `vector edge RCID 7` by its record name (RCNM 110 isolated node, 120
    /// connected node, 130 edge, 140 face), `vector record RCID 7` when the name is not given
    /// or unknown, `vector record` when neither is given.
    Vector {
        /// Its record name (RCNM), when given.
        rcnm: Option<u8>,
        /// Its record identification number, when given.
        rcid: Option<u32>,
    },
    /// A catalogue directory record of an exchange set: `CATD RCID 3`.
    Catalogue {
        /// Its record identification number.
        rcid: u32,
    },
}

impl RecordRef {
    /// The record at `index` in the file and/or of RCID `rcid`, as a format [`Error`] knows it;
    /// `None` when neither is known.
    pub const fn at(index: Option<u32>, rcid: Option<u32>) -> Option<Self> {
        match (index, rcid) {
            (Some(index), rcid) => Some(RecordRef::Index { index, rcid }),
            (None, Some(rcid)) => Some(RecordRef::Rcid { rcid }),
            (None, None) => None,
        }
    }

    /// The vector record of record name `rcnm` and RCID `rcid`.
    pub const fn vector(rcnm: u8, rcid: u32) -> Self {
        RecordRef::Vector {
            rcnm: Some(rcnm),
            rcid: Some(rcid),
        }
    }
}

impl fmt::Display for RecordRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            RecordRef::Index {
                index,
                rcid: Some(r),
            } => write!(f, "record {index} (RCID {r})"),
            RecordRef::Index { index, rcid: None } => write!(f, "record {index}"),
            RecordRef::Rcid { rcid } => write!(f, "record RCID {rcid}"),
            RecordRef::Dsid => f.write_str("DSID"),
            RecordRef::Dssi => f.write_str("DSSI"),
            RecordRef::Dspm => f.write_str("DSPM"),
            RecordRef::Feature { rcid } => write!(f, "feature RCID {rcid}"),
            RecordRef::Vector { rcnm, rcid } => {
                let kind = match rcnm {
                    Some(110) => "isolated node",
                    Some(120) => "connected node",
                    Some(130) => "edge",
                    Some(140) => "face",
                    _ => "record",
                };
                write!(f, "vector {kind}")?;
                match rcid {
                    Some(r) => write!(f, " RCID {r}"),
                    None => Ok(()),
                }
            }
            RecordRef::Catalogue { rcid } => write!(f, "CATD RCID {rcid}"),
        }
    }
}

/// Where in a file something was met, as the messages of [`Error::Format`] and
/// [`crate::Problem`] both write it: `, record 12 (RCID 5), field SG2D`, each part left out
/// when unknown.
pub(crate) struct Place(pub Option<RecordRef>, pub Option<FieldTag>);

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(r) = self.0 {
            write!(f, ", {r}")?;
        }
        if let Some(t) = self.1 {
            write!(f, ", field {t}")?;
        }
        Ok(())
    }
}

/// What was wrong with the bytes of a file ([`Error::Format`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FormatErrorKind {
    /// The data ended before a structure was complete.
    UnexpectedEof {
        /// Bytes the structure needed.
        needed: usize,
        /// Bytes that were left.
        available: usize,
    },
    /// A record leader is malformed; the text says which part.
    BadLeader(&'static str),
    /// A record directory is malformed; the text says which part.
    BadDirectory(&'static str),
    /// A data descriptive field (field controls, labels or format controls) is malformed.
    BadFieldDescription(&'static str),
    /// A data record holds a field whose tag the data descriptive record does not describe.
    UndescribedField,
    /// A subfield value does not match its format (e.g. a bit field that is not whole bytes).
    BadSubfield(&'static str),
    /// A field required by S-57 is missing, e.g. DSID in the first data record.
    MissingField(&'static str),
    /// A field or subfield has a value S-57 does not allow; the text says which.
    BadValue(&'static str),
}

impl fmt::Display for FormatErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnexpectedEof { needed, available } => write!(
                f,
                "the data ends early ({needed} bytes needed, {available} left)"
            ),
            Self::BadLeader(what) => write!(f, "malformed record leader: {what}"),
            Self::BadDirectory(what) => write!(f, "malformed record directory: {what}"),
            Self::BadFieldDescription(what) => write!(f, "malformed field description: {what}"),
            Self::UndescribedField => {
                f.write_str("the field is not described in the data descriptive record")
            }
            Self::BadSubfield(what) => write!(f, "malformed subfield: {what}"),
            Self::MissingField(what) => write!(f, "missing field: {what}"),
            Self::BadValue(what) => write!(f, "bad value: {what}"),
        }
    }
}

/// An error that stops a file from being decoded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file's bytes are not valid ISO 8211 / S-57 at the position given.
    #[error(
        "malformed data in {}{}, at byte {offset}: {kind}",
        file_name(file),
        Place(RecordRef::at(*record, *rcid), *field)
    )]
    Format {
        /// The file (empty when decoding bytes that have no name).
        file: PathBuf,
        /// Index of the record in the file (0 is the data descriptive record), when known.
        record: Option<u32>,
        /// Record identification number (RCID) of the record, when known.
        rcid: Option<u32>,
        /// The field, when known.
        field: Option<FieldTag>,
        /// Byte offset from the start of the file.
        offset: u64,
        /// What was wrong.
        kind: FormatErrorKind,
    },
    /// The file is valid but uses something this decoder does not support.
    #[error("unsupported content in {}: {what}", file_name(file))]
    Unsupported {
        /// The file.
        file: PathBuf,
        /// What is not supported.
        what: String,
    },
    /// A size in the file exceeds a limit set in the options.
    #[error(
        "{} exceeds a limit: {what} is {actual}, the limit is {limit}",
        file_name(file)
    )]
    LimitExceeded {
        /// The file.
        file: PathBuf,
        /// What exceeded the limit, e.g. `file size in bytes`.
        what: &'static str,
        /// The limit.
        limit: u64,
        /// The size found.
        actual: u64,
    },
    /// The caller asked for something that cannot be done, e.g. opening a file that is not a
    /// base cell (`.000`).
    #[error("invalid input {}: {reason}", file_name(path))]
    InvalidInput {
        /// The path given.
        path: PathBuf,
        /// Why it cannot be used.
        reason: String,
    },
    /// Reading a file failed.
    #[error("cannot read {}: {source}", file_name(path))]
    Io {
        /// The file.
        path: PathBuf,
        /// The system error.
        #[source]
        source: std::io::Error,
    },
}

fn file_name(path: &Path) -> String {
    if path.as_os_str().is_empty() {
        "<bytes>".to_owned()
    } else {
        path.display().to_string()
    }
}

impl Error {
    /// The record and field a format error names (`(None, None)` for other errors).
    pub fn place(&self) -> (Option<RecordRef>, Option<FieldTag>) {
        match self {
            Error::Format {
                record,
                rcid,
                field,
                ..
            } => (RecordRef::at(*record, *rcid), *field),
            _ => (None, None),
        }
    }

    /// A format error at `offset` with no file, record or field yet; callers add them.
    #[cold]
    pub(crate) fn format(offset: usize, kind: FormatErrorKind) -> Self {
        Error::Format {
            file: PathBuf::new(),
            record: None,
            rcid: None,
            field: None,
            offset: offset as u64,
            kind,
        }
    }

    /// Sets the file of this error where it has none yet.
    #[must_use]
    pub fn with_file(mut self, path: &Path) -> Self {
        match &mut self {
            Error::Format { file, .. }
            | Error::Unsupported { file, .. }
            | Error::LimitExceeded { file, .. } => {
                if file.as_os_str().is_empty() {
                    *file = path.to_path_buf();
                }
            }
            Error::InvalidInput { .. } | Error::Io { .. } => {}
        }
        self
    }

    /// Sets the record index of a format error where it has none yet.
    #[must_use]
    pub(crate) fn with_record(mut self, index: u32) -> Self {
        if let Error::Format { record, .. } = &mut self {
            record.get_or_insert(index);
        }
        self
    }

    /// Sets the RCID of a format error where it has none yet.
    #[must_use]
    #[allow(dead_code)] // used by the S-57 layer
    pub(crate) fn with_rcid(mut self, id: u32) -> Self {
        if let Error::Format { rcid, .. } = &mut self {
            rcid.get_or_insert(id);
        }
        self
    }

    /// Sets the field of a format error where it has none yet.
    #[must_use]
    pub(crate) fn with_field(mut self, tag: FieldTag) -> Self {
        if let Error::Format { field, .. } = &mut self {
            field.get_or_insert(tag);
        }
        self
    }
}

/// The result type of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_error_reads_as_one_sentence() {
        let e = Error::format(1234, FormatErrorKind::BadSubfield("odd width"))
            .with_record(12)
            .with_rcid(5)
            .with_field(FieldTag(*b"SG2D"))
            .with_file(Path::new("US4MD81M.000"));
        assert_eq!(
            e.to_string(),
            "malformed data in US4MD81M.000, record 12 (RCID 5), field SG2D, at byte 1234: \
             malformed subfield: odd width"
        );
        let e = Error::format(
            7,
            FormatErrorKind::BadLeader("record length is not a number"),
        );
        assert_eq!(
            e.to_string(),
            "malformed data in <bytes>, at byte 7: malformed record leader: record length is not a number"
        );
    }

    #[test]
    fn records_read_as_the_messages_name_them() {
        let names = [
            (RecordRef::at(Some(3), None), "record 3"),
            (RecordRef::at(None, Some(9)), "record RCID 9"),
            (Some(RecordRef::Dsid), "DSID"),
            (Some(RecordRef::Dssi), "DSSI"),
            (Some(RecordRef::Dspm), "DSPM"),
            (
                Some(RecordRef::vector(110, 1)),
                "vector isolated node RCID 1",
            ),
            (
                Some(RecordRef::vector(120, 2)),
                "vector connected node RCID 2",
            ),
            (Some(RecordRef::vector(140, 4)), "vector face RCID 4"),
            (Some(RecordRef::vector(99, 5)), "vector record RCID 5"),
            (
                Some(RecordRef::Vector {
                    rcnm: None,
                    rcid: None,
                }),
                "vector record",
            ),
            (Some(RecordRef::Catalogue { rcid: 3 }), "CATD RCID 3"),
        ];
        for (record, name) in names {
            assert_eq!(record.map(|r| r.to_string()).as_deref(), Some(name));
        }
    }

    #[test]
    fn a_problem_names_its_place_as_the_format_error_does() {
        let e = Error::format(40, FormatErrorKind::BadValue("RUIN 9"))
            .with_record(12)
            .with_rcid(5)
            .with_field(FieldTag(*b"FRID"))
            .with_file(Path::new("US4MD81M.001"));
        let p = crate::Problem::of_error("US4MD81M.001", &e, "the record is skipped");
        assert_eq!(
            p.to_string(),
            "US4MD81M.001, record 12 (RCID 5), field FRID: the record is skipped: \
             malformed data in US4MD81M.001, record 12 (RCID 5), field FRID, at byte 40: \
             bad value: RUIN 9"
        );
        assert_eq!(
            (p.record_name(), p.field_name()),
            ("record 12 (RCID 5)".to_owned(), "FRID".to_owned())
        );
        let bare = crate::Problem::warning("CATALOG.031", "no CATD");
        assert_eq!(bare.to_string(), "CATALOG.031: no CATD");
        assert_eq!(
            (bare.record_name(), bare.field_name()),
            (String::new(), String::new())
        );
        let io = Error::InvalidInput {
            path: "x".into(),
            reason: "why".into(),
        };
        assert_eq!(crate::Problem::of_error("x", &io, "cannot").record, None);
    }

    #[test]
    fn error_stays_small() {
        assert!(
            std::mem::size_of::<Error>() <= 96,
            "{}",
            std::mem::size_of::<Error>()
        );
    }
}
