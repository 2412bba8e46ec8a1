//! Reading a file the user named, safely: the one reader of charts, catalogues, routes, zones,
//! pair tables and caches.
//!
//! Only a **regular file** is read (a symbolic link is followed to one): a device (`/dev/zero`
//! would be read until memory runs out), a named pipe (opening it would wait forever for a
//! writer), a socket or a directory is refused before it is opened, and once open the handle is
//! checked again. The **size cap** holds whatever the metadata says: at most `limit + 1` bytes
//! are read, so a file that grows while it is read, or a file system that reports no size, is
//! still refused past the limit.

use std::io::{self, Read};
use std::path::Path;

/// The bytes of the regular file at `path`, refusing anything else and anything over `limit`
/// bytes.
///
/// # Errors
/// - [`io::ErrorKind::InvalidInput`] when `path` is not a regular file: its message says what
///   it is (`"it is a named pipe (FIFO), not a regular file"`);
/// - [`io::ErrorKind::FileTooLarge`] when it holds more than `limit` bytes (the message gives
///   the limit; [`too_large`] tells it apart);
/// - the system's error when it cannot be opened or read.
pub fn read_regular(path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    let kind = std::fs::metadata(path)?.file_type();
    refuse_unless_regular(kind)?;
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    refuse_unless_regular(meta.file_type())?;
    if meta.len() > limit {
        return Err(too_large_error(limit));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large_error(limit));
    }
    Ok(bytes)
}

/// Whether `e` is [`read_regular`]'s refusal of a file over its limit.
pub fn too_large(e: &io::Error) -> bool {
    e.kind() == io::ErrorKind::FileTooLarge
}

fn too_large_error(limit: u64) -> io::Error {
    io::Error::new(
        io::ErrorKind::FileTooLarge,
        format!("it holds more than the limit of {limit} bytes"),
    )
}

fn refuse_unless_regular(kind: std::fs::FileType) -> io::Result<()> {
    if kind.is_file() {
        return Ok(());
    }
    Err(io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("it is {}, not a regular file", what(kind)),
    ))
}

/// What a file that is not regular is, in words.
fn what(kind: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_fifo() {
            return "a named pipe (FIFO)";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    if kind.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_file_is_read_and_the_cap_holds() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        std::fs::write(&p, b"hello").unwrap();
        assert_eq!(read_regular(&p, 5).unwrap(), b"hello");
        let e = read_regular(&p, 4).unwrap_err();
        assert!(too_large(&e), "{e}");
        assert_eq!(e.to_string(), "it holds more than the limit of 4 bytes");
    }

    #[cfg(unix)]
    #[test]
    fn devices_pipes_and_directories_are_refused_without_reading() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_regular(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert_eq!(
            e.to_string(),
            "it is a character device, not a regular file"
        );
        let e = read_regular(dir.path(), 1 << 20).unwrap_err();
        assert_eq!(e.to_string(), "it is a directory, not a regular file");
        // A link to a device is followed and refused.
        let link = dir.path().join("zero.000");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let e = read_regular(&link, 1 << 20).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        // A FIFO: refused at once (opening it would wait for a writer).
        let fifo = dir.path().join("f.000");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = read_regular(&fifo, 1 << 20).unwrap_err();
            assert_eq!(
                e.to_string(),
                "it is a named pipe (FIFO), not a regular file"
            );
        }
    }
}
