//! Writing output files so that none is ever left half-written.
//!
//! Each file is written to a temporary file in the directory it will live in, flushed and
//! synced, and only then renamed over its final name (a rename within one file system is
//! atomic). A group of files ([`AtomicFiles`]) is renamed only after every member was written,
//! so a failure while writing any of them leaves none behind; and a rename that fails takes
//! back those of the group already renamed, so that a group (the files of several routes) is
//! in place whole or not at all.
//!
//! ```
//! use std::io::Write;
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("route.geojson");
//! encroute::output::write_atomic(&path, |w| w.write_all(b"{}")).unwrap();
//! assert_eq!(std::fs::read(&path).unwrap(), b"{}");
//! ```

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

/// An output file that could not be written: which, and why.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct OutputError {
    /// The file that was to be written.
    pub path: PathBuf,
    /// What went wrong.
    #[source]
    pub source: io::Error,
}

impl OutputError {
    fn new(path: &Path, source: io::Error) -> Self {
        Self {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Files written to temporary names, renamed to their final names together by
/// [`commit`](Self::commit). Dropping the group without committing deletes the temporary files.
#[derive(Debug, Default)]
pub struct AtomicFiles {
    pending: Vec<(NamedTempFile, PathBuf)>,
}

impl AtomicFiles {
    /// An empty group.
    pub fn new() -> Self {
        Self::default()
    }

    /// How many files wait in the group to be renamed into place (a device or pipe written to
    /// straight away is not one of them).
    pub fn len(&self) -> usize {
        self.pending.len()
    }

    /// Whether no file waits in the group.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }

    /// Writes one file of the group through a buffered writer given to `write`.
    ///
    /// # Errors
    /// [`OutputError`] naming `path` when the temporary file cannot be created (for example
    /// the directory does not exist), `write` fails, or flushing fails.
    pub fn write<F>(&mut self, path: &Path, write: F) -> Result<(), OutputError>
    where
        F: FnOnce(&mut BufWriter<&File>) -> io::Result<()>,
    {
        // A device, FIFO or socket (`-o /dev/null`, `/dev/stdout`, a named pipe) cannot be
        // replaced by a rename — that would put a regular file in its place. Such outputs are
        // streams: written straight away, not atomic.
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(|e| OutputError::new(path, e))?;
            let mut w = BufWriter::with_capacity(1 << 16, &file);
            write(&mut w).map_err(|e| OutputError::new(path, e))?;
            return w.flush().map_err(|e| OutputError::new(path, e));
        }
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let file_name = path.file_name().ok_or_else(|| {
            OutputError::new(
                path,
                io::Error::new(io::ErrorKind::InvalidInput, "the path does not name a file"),
            )
        })?;
        let mut prefix = std::ffi::OsString::from(".");
        prefix.push(file_name);
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // Temporary files are private (0600) by default; the finished file gets the mode any
        // new file gets (0666 less the umask).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let tmp = builder
            .tempfile_in(dir)
            .map_err(|e| OutputError::new(path, e))?;
        {
            let mut w = BufWriter::with_capacity(1 << 16, tmp.as_file());
            write(&mut w).map_err(|e| OutputError::new(path, e))?;
            w.flush().map_err(|e| OutputError::new(path, e))?;
        }
        tmp.as_file()
            .sync_all()
            .map_err(|e| OutputError::new(path, e))?;
        self.pending.push((tmp, path.to_path_buf()));
        Ok(())
    }

    /// Renames every file of the group to its final name, in the order written. A directory
    /// in the place of any of them fails the group before anything is renamed.
    ///
    /// # Errors
    /// [`OutputError`] for a final name held by a directory, or for the first rename that
    /// fails: then the files of the group already renamed are removed (a file they replaced
    /// is gone with them) and the temporary files not yet renamed are deleted.
    pub fn commit(self) -> Result<Vec<PathBuf>, OutputError> {
        if let Some((_, path)) = self.pending.iter().find(|(_, p)| p.is_dir()) {
            let why = io::Error::new(io::ErrorKind::IsADirectory, "a directory has that name");
            return Err(OutputError::new(path, why));
        }
        let mut done = Vec::with_capacity(self.pending.len());
        for (tmp, path) in self.pending {
            if let Err(e) = tmp.persist(&path) {
                for renamed in &done {
                    // Best effort: the rename's error is the one to report.
                    let _ = std::fs::remove_file(renamed);
                }
                return Err(OutputError::new(&path, e.error));
            }
            done.push(path);
        }
        Ok(done)
    }
}

/// Writes one file atomically (see the [module docs](self)).
///
/// # Errors
/// As [`AtomicFiles::write`] and [`AtomicFiles::commit`].
pub fn write_atomic<F>(path: &Path, write: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut BufWriter<&File>) -> io::Result<()>,
{
    let mut files = AtomicFiles::new();
    files.write(path, write)?;
    files.commit().map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failed_group_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let mut files = AtomicFiles::new();
        files
            .write(&dir.path().join("a.npy"), |w| w.write_all(b"aaa"))
            .unwrap();
        let err = files
            .write(&dir.path().join("b.npy"), |w| {
                w.write_all(b"partial")?;
                Err(io::Error::other("disk full"))
            })
            .unwrap_err();
        assert!(err.to_string().contains("b.npy"));
        assert!(err.to_string().contains("disk full"));
        drop(files);
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
    }

    #[test]
    fn a_group_is_renamed_together() {
        let dir = tempfile::tempdir().unwrap();
        let mut files = AtomicFiles::new();
        files
            .write(&dir.path().join("a"), |w| w.write_all(b"1"))
            .unwrap();
        files
            .write(&dir.path().join("b"), |w| w.write_all(b"2"))
            .unwrap();
        assert_eq!(names(dir.path()).len(), 2);
        assert_eq!(files.len(), 2);
        assert!(!dir.path().join("a").exists());
        let done = files.commit().unwrap();
        assert_eq!(done.len(), 2);
        assert_eq!(names(dir.path()), ["a", "b"]);
        assert_eq!(std::fs::read(dir.path().join("b")).unwrap(), b"2");
    }

    #[test]
    fn a_directory_in_the_way_fails_the_group_before_any_rename() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("b")).unwrap();
        let mut files = AtomicFiles::new();
        for name in ["a", "b"] {
            files
                .write(&dir.path().join(name), |w| w.write_all(b"1"))
                .unwrap();
        }
        let err = files.commit().unwrap_err();
        assert!(
            err.to_string().contains("a directory has that name"),
            "{err}"
        );
        assert_eq!(names(dir.path()), ["b"]);
    }

    #[test]
    fn a_failed_rename_takes_back_the_files_already_renamed() {
        let dir = tempfile::tempdir().unwrap();
        let mut files = AtomicFiles::new();
        for name in ["a", "b", "c"] {
            files
                .write(&dir.path().join(name), |w| w.write_all(b"1"))
                .unwrap();
        }
        // b's temporary file vanishes before the group is renamed: its rename fails.
        let tmp_b = names(dir.path())
            .into_iter()
            .find(|n| n.starts_with(".b."))
            .unwrap();
        std::fs::remove_file(dir.path().join(tmp_b)).unwrap();
        let err = files.commit().unwrap_err();
        assert!(err.to_string().starts_with("cannot write"), "{err}");
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_to_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let null = Path::new("/dev/null");
        if !std::fs::metadata(null).is_ok_and(|m| m.file_type().is_char_device()) {
            return; // no /dev/null device on this system
        }
        write_atomic(null, |w| w.write_all(b"route")).unwrap();
        let mut files = AtomicFiles::new();
        files.write(null, |w| w.write_all(b"grid")).unwrap();
        files.commit().unwrap();
        assert!(std::fs::metadata(null)
            .unwrap()
            .file_type()
            .is_char_device());
    }

    #[test]
    fn a_missing_directory_is_named() {
        let err =
            write_atomic(Path::new("/nonexistent-dir-encroute/x.png"), |_| Ok(())).unwrap_err();
        assert!(err
            .to_string()
            .starts_with("cannot write /nonexistent-dir-encroute/x.png"));
    }
}
