//! Chart errors worded for the person who gave the path: what is wrong with it and what to give
//! instead.
//!
//! The decoder's [`encroute_s57::Error`] names the file, record, field and byte offset, which is
//! what a developer debugging a cell needs. Someone who passed the wrong path needs to hear
//! that it does not exist, or that it is not a chart at all, and what the tools accept. The
//! `plan` command line and the Python package (`encroute.ChartError`) both print
//! [`describe_chart_error`], so a failure reads the same from either.
//!
//! ```
//! use encroute::describe_chart_error;
//! use encroute::s57::{self, OpenOptions};
//!
//! let e = s57::open_any(&["/nowhere/US4MD81M.000"], &OpenOptions::new()).unwrap_err();
//! assert!(describe_chart_error(&e).starts_with("/nowhere/US4MD81M.000 does not exist; give S-57"));
//! ```

use encroute_s57::{Error, FormatErrorKind};

/// What the tools accept as charts, appended to a message about a path that is not one.
pub const CHART_HINT: &str = "give S-57 base cells (.000, their updates beside them are applied), \
                              exchange-set catalogues (CATALOG.031) or directories holding them";

/// One line telling a user why a chart cannot be read:
///
/// - a path that does not exist: `"<path> does not exist; "` followed by [`CHART_HINT`];
/// - a file whose first bytes are not an ISO 8211 leader (a text file, an image, an empty
///   file): `"<path> is not an S-57 chart (it does not start with an ISO 8211 record); "`
///   followed by [`CHART_HINT`];
/// - a path the caller should not have given (an update file `.001` as a base cell, a
///   directory without cells): the decoder's own message, which says so;
/// - a path that is not a regular file (a device, a named pipe, a socket): `"cannot read
///   <path>: it is a character device, not a regular file; "` followed by [`CHART_HINT`];
/// - a file the system cannot read (permissions): the system's words;
/// - anything else (a cell that is truncated or damaged after its first record, a refused
///   limit, unsupported content): the decoder's message, which names the file, record and
///   byte, followed by `"; the file is damaged or not an S-57 cell"`.
///
/// The line holds no line break.
pub fn describe_chart_error(e: &Error) -> String {
    let line = match e {
        Error::Io { source, path } if source.kind() == std::io::ErrorKind::NotFound => {
            format!("{} does not exist; {CHART_HINT}", path.display())
        }
        Error::Format {
            file,
            record: Some(0) | None,
            kind: FormatErrorKind::BadLeader(_) | FormatErrorKind::UnexpectedEof { .. },
            offset: 0..=23,
            ..
        } => format!(
            "{} is not an S-57 chart (it does not start with an ISO 8211 record); {CHART_HINT}",
            file.display()
        ),
        Error::InvalidInput { .. } => e.to_string(),
        // A device, a pipe, a directory given as a file: not a chart.
        Error::Io { source, .. } if source.kind() == std::io::ErrorKind::InvalidInput => {
            format!("{e}; {CHART_HINT}")
        }
        // Permission denied, a read that failed: the system's words, not the data's fault.
        Error::Io { .. } => e.to_string(),
        _ => format!("{e}; the file is damaged or not an S-57 cell"),
    };
    line.replace(['\n', '\r'], " ")
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    use encroute_s57::{open_any, OpenOptions};

    use super::*;

    fn data(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(rel)
    }

    fn describe(path: &Path) -> String {
        let e = open_any(&[path], &OpenOptions::new()).expect_err("the path is not a chart");
        describe_chart_error(&e)
    }

    #[test]
    fn a_missing_path_does_not_exist() {
        let p = data("noaa/NOPE/NOPE.000");
        assert_eq!(
            describe(&p),
            format!("{} does not exist; {CHART_HINT}", p.display())
        );
    }

    #[test]
    fn a_text_file_is_not_an_s57_chart() {
        let p = data("noaa/NOAA-ENC-USER-AGREEMENT.TXT");
        assert_eq!(
            describe(&p),
            format!(
                "{} is not an S-57 chart (it does not start with an ISO 8211 record); \
                 {CHART_HINT}",
                p.display()
            )
        );
    }

    #[test]
    fn a_truncated_cell_is_damaged() {
        // The real cell cut after 4000 bytes: its first records are fine, then a record ends
        // early.
        let bytes = std::fs::read(data("noaa/US4MD81M/US4MD81M.000")).expect("the bundled cell");
        let dir = tempfile::tempdir().expect("a temporary directory");
        let cut = dir.path().join("US4MD81M.000");
        std::fs::write(&cut, bytes.get(..4000).expect("the cell is larger")).expect("written");
        assert_eq!(
            describe(&cut),
            format!(
                "malformed data in {}, record 3, at byte 1884: the data ends early (35293 bytes \
                 needed, 2116 left); the file is damaged or not an S-57 cell",
                cut.display()
            )
        );
    }

    #[test]
    fn an_update_file_keeps_the_decoders_words() {
        let line = describe(&data("noaa/US4MD81M/US4MD81M.001"));
        assert!(line.starts_with("invalid input "), "{line}");
        assert!(line.contains("update file"), "{line}");
    }
}
