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
        "malformed data in {}{}{}, at byte {offset}: {kind}",
        file_name(file),
        record_part(*record, *rcid),
        field_part(*field)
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

fn record_part(record: Option<u32>, rcid: Option<u32>) -> String {
    match (record, rcid) {
        (Some(i), Some(r)) => format!(", record {i} (RCID {r})"),
        (Some(i), None) => format!(", record {i}"),
        (None, Some(r)) => format!(", record RCID {r}"),
        (None, None) => String::new(),
    }
}

fn field_part(field: Option<FieldTag>) -> String {
    field.map_or_else(String::new, |f| format!(", field {f}"))
}

impl Error {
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
    fn error_stays_small() {
        assert!(
            std::mem::size_of::<Error>() <= 96,
            "{}",
            std::mem::size_of::<Error>()
        );
    }
}
