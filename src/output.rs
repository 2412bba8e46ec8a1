//! Writing output files so that none is ever left half-written.
//!
//! Each file is written to a temporary file in the directory it will live in, flushed and
//! synced, and only then renamed over its final name (a rename within one file system is
//! atomic). A group of files ([`AtomicFiles`]) is renamed only after every member was written,
//! so a failure while writing any of them leaves none behind; and a rename that fails takes
//! back those of the group already renamed, so that a group (the files of several routes) is
//! in place whole or not at all. A directory of files (a rosbag2 bag) joins a group the same
//! way ([`AtomicFiles::write_dir`]): written whole into a temporary sibling directory, renamed
//! into place with the rest.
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

use tempfile::{NamedTempFile, TempDir};

use crate::inputs::{FileId, Inputs};
use crate::temporaries;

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
///
/// A group made [`protecting`](Self::protecting) the inputs of a command refuses an output
/// that would replace one of them, and any group refuses two outputs of one name.
#[derive(Debug, Default)]
pub struct AtomicFiles {
    pending: Vec<(Pending, PathBuf, Tracked)>,
    inputs: Inputs,
}

/// A member of a group waiting to be renamed: a file or a whole directory.
#[derive(Debug)]
enum Pending {
    File(NamedTempFile),
    Dir(TempDir),
}

/// A temporary known to [`temporaries`] (removed on a signal) for as long as this lives.
#[derive(Debug)]
struct Tracked(PathBuf);

impl Tracked {
    fn new(path: &Path) -> Self {
        temporaries::track(path);
        Self(path.to_path_buf())
    }
}

impl Drop for Tracked {
    fn drop(&mut self) {
        temporaries::untrack(&self.0);
    }
}

/// The directory `path` will live in (`.` for a bare name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The temporary name's prefix for `path`: `.NAME.`.
fn temp_prefix(path: &Path) -> Result<std::ffi::OsString, OutputError> {
    let file_name = path.file_name().ok_or_else(|| {
        OutputError::new(
            path,
            io::Error::new(io::ErrorKind::InvalidInput, "the path does not name a file"),
        )
    })?;
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(file_name);
    prefix.push(".");
    Ok(prefix)
}

/// Whether `path` may become a directory written whole: it does not exist, or is an empty
/// directory.
fn free_for_dir(path: &Path) -> io::Result<()> {
    let taken = |why: &str| io::Error::new(io::ErrorKind::AlreadyExists, why.to_string());
    match std::fs::read_dir(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Ok(mut entries) => match entries.next() {
            None => Ok(()),
            Some(_) => Err(taken("a directory that is not empty has that name")),
        },
        Err(_) if path.exists() && !path.is_dir() => {
            Err(taken("a file that is not a directory has that name"))
        }
        Err(e) => Err(e),
    }
}

impl AtomicFiles {
    /// An empty group.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty group whose outputs may not replace any of `inputs` (the files the command
    /// reads: a chart, a route, a table of pairs).
    pub fn protecting(inputs: &Inputs) -> Self {
        Self {
            pending: Vec::new(),
            inputs: inputs.clone(),
        }
    }

    /// Whether `path` may be written by this group: it is not one of its inputs, nor the name
    /// of another of its outputs (by identity: `a` and `./a` are one name).
    fn claim(&self, path: &Path) -> Result<(), OutputError> {
        let refuse = |why: String| {
            Err(OutputError::new(
                path,
                io::Error::new(io::ErrorKind::AlreadyExists, why),
            ))
        };
        if let Some(input) = self.inputs.find(path) {
            return refuse(if input == path {
                "this command reads it; give the output another name".into()
            } else {
                format!(
                    "it is {}, which this command reads; give the output another name",
                    input.display()
                )
            });
        }
        let key = OutputName::of(path);
        if key.is_none() {
            return Ok(());
        }
        match self
            .pending
            .iter()
            .find(|(_, p, _)| OutputName::of(p) == key)
        {
            Some((_, other, _)) if other == path => {
                refuse("another output of this command has that name".into())
            }
            Some((_, other, _)) => refuse(format!(
                "it is {}, another output of this command",
                other.display()
            )),
            None => Ok(()),
        }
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
        self.claim(path)?;
        let dir = parent_of(path);
        let prefix = temp_prefix(path)?;
        temporaries::remove_leftovers(dir, &prefix);
        let prefix = temporaries::with_pid(&prefix);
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
        let tracked = Tracked::new(tmp.path());
        {
            let mut w = BufWriter::with_capacity(1 << 16, tmp.as_file());
            write(&mut w).map_err(|e| OutputError::new(path, e))?;
            w.flush().map_err(|e| OutputError::new(path, e))?;
        }
        tmp.as_file()
            .sync_all()
            .map_err(|e| OutputError::new(path, e))?;
        self.pending
            .push((Pending::File(tmp), path.to_path_buf(), tracked));
        Ok(())
    }

    /// Writes a directory of the group: `write` fills a new temporary directory beside `path`
    /// (given its path), which [`commit`](Self::commit) renames to `path`.
    ///
    /// # Errors
    /// [`OutputError`] naming `path` when `path` is a file or a directory that is not empty,
    /// the temporary directory cannot be created (the parent is missing or not writable), or
    /// `write` fails; the temporary directory is then removed with all it holds.
    pub fn write_dir<F>(&mut self, path: &Path, write: F) -> Result<(), OutputError>
    where
        F: FnOnce(&Path) -> io::Result<()>,
    {
        let tmp = self.stage_dir(path)?;
        write(&tmp).map_err(|e| {
            // The directory staged last is this one: it goes, with all it holds.
            self.pending.pop();
            OutputError::new(path, e)
        })
    }

    /// Adds a directory to the group and returns the temporary directory beside `path` to
    /// fill, for a caller that writes into it over a long run (`plan batch`'s GeoJSON files);
    /// [`commit`](Self::commit) renames it to `path`, dropping the group removes it.
    ///
    /// # Errors
    /// [`OutputError`] naming `path` when `path` is a file or a directory that is not empty,
    /// or the temporary directory cannot be created (the parent is missing or not writable).
    pub fn stage_dir(&mut self, path: &Path) -> Result<PathBuf, OutputError> {
        free_for_dir(path).map_err(|e| OutputError::new(path, e))?;
        self.claim(path)?;
        let prefix = temp_prefix(path)?;
        temporaries::remove_leftovers(parent_of(path), &prefix);
        let prefix = temporaries::with_pid(&prefix);
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // As for files: the finished directory gets the mode any new directory gets.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o777));
        }
        let tmp = builder
            .tempdir_in(parent_of(path))
            .map_err(|e| OutputError::new(path, e))?;
        let staged = tmp.path().to_path_buf();
        let tracked = Tracked::new(tmp.path());
        self.pending
            .push((Pending::Dir(tmp), path.to_path_buf(), tracked));
        Ok(staged)
    }

    /// Renames every file of the group to its final name, in the order written. A directory
    /// in the place of any of them fails the group before anything is renamed.
    ///
    /// # Errors
    /// [`OutputError`] for a final name held by a directory, or for the first rename that
    /// fails: then the files of the group already renamed are removed (a file they replaced
    /// is gone with them) and the temporary files not yet renamed are deleted.
    pub fn commit(self) -> Result<Vec<PathBuf>, OutputError> {
        for (pending, path, _) in &self.pending {
            let in_the_way = match pending {
                Pending::File(_) => path.is_dir().then(|| {
                    io::Error::new(io::ErrorKind::IsADirectory, "a directory has that name")
                }),
                Pending::Dir(_) => free_for_dir(path).err(),
            };
            if let Some(why) = in_the_way {
                return Err(OutputError::new(path, why));
            }
        }
        let mut done: Vec<(PathBuf, bool)> = Vec::with_capacity(self.pending.len());
        for (pending, path, _tracked) in self.pending {
            let is_dir = matches!(pending, Pending::Dir(_));
            if let Err(e) = persist(pending, &path) {
                for (renamed, was_dir) in &done {
                    // Best effort: the rename's error is the one to report.
                    let _ = if *was_dir {
                        std::fs::remove_dir_all(renamed)
                    } else {
                        std::fs::remove_file(renamed)
                    };
                }
                return Err(OutputError::new(&path, e));
            }
            done.push((path, is_dir));
        }
        Ok(done.into_iter().map(|(p, _)| p).collect())
    }
}

/// The name an output will have, by identity: the file's own when it exists, else its
/// directory's and its file name (`None` when neither can be known).
#[derive(Debug, PartialEq, Eq)]
enum OutputName {
    File(FileId),
    InDir(FileId, std::ffi::OsString),
}

impl OutputName {
    fn of(path: &Path) -> Option<Self> {
        if let Some(id) = FileId::of(path) {
            return Some(Self::File(id));
        }
        Some(Self::InDir(
            FileId::of(parent_of(path))?,
            path.file_name()?.to_os_string(),
        ))
    }
}

/// Renames one member of a group to `path`; a directory that cannot be renamed is removed
/// (when its [`TempDir`] is dropped).
fn persist(pending: Pending, path: &Path) -> io::Result<()> {
    match pending {
        Pending::File(tmp) => tmp.persist(path).map(|_| ()).map_err(|e| e.error),
        Pending::Dir(tmp) => {
            // An empty directory in the way is replaced by the rename (checked before).
            std::fs::rename(tmp.path(), path)?;
            let _ = tmp.keep();
            Ok(())
        }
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

    #[test]
    fn an_output_may_not_replace_an_input_or_another_output() {
        let dir = tempfile::tempdir().unwrap();
        let chart = dir.path().join("US5XX01M.000");
        std::fs::write(&chart, b"chart").unwrap();
        let link = dir.path().join("link.000");
        #[cfg(unix)]
        std::os::unix::fs::symlink(&chart, &link).unwrap();
        let mut files = AtomicFiles::protecting(&Inputs::of([dir.path()]));
        for name in [&chart, &link, &dir.path().join(".").join("US5XX01M.000")] {
            let e = files.write(name, |w| w.write_all(b"{}")).unwrap_err();
            let e = e.to_string();
            assert!(
                e.starts_with(&format!("cannot write {}: ", name.display()))
                    && e.ends_with("reads; give the output another name")
                    || e.ends_with("reads it; give the output another name"),
                "{e}"
            );
        }
        let out = dir.path().join("route.geojson");
        files.write(&out, |w| w.write_all(b"{}")).unwrap();
        let again = dir.path().join(".").join("route.geojson");
        let e = files.write(&again, |w| w.write_all(b"<gpx/>")).unwrap_err();
        assert!(e
            .to_string()
            .ends_with(": another output of this command has that name"));
        #[cfg(unix)]
        {
            let alias = tempfile::tempdir().unwrap();
            let alias = alias.path().join("alias");
            std::os::unix::fs::symlink(dir.path(), &alias).unwrap();
            let other = alias.join("route.geojson");
            let e = files.write(&other, |w| w.write_all(b"<gpx/>")).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!(
                    "cannot write {}: it is {}, another output of this command",
                    other.display(),
                    out.display()
                )
            );
        }
        // Devices are streams, not names: two outputs may both go to /dev/null.
        if Path::new("/dev/null").exists() {
            files.write(Path::new("/dev/null"), |_| Ok(())).unwrap();
            files.write(Path::new("/dev/null"), |_| Ok(())).unwrap();
        }
        assert_eq!(files.commit().unwrap(), vec![out.clone()]);
        assert_eq!(std::fs::read(&chart).unwrap(), b"chart");
        assert_eq!(std::fs::read(&out).unwrap(), b"{}");
    }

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

    #[test]
    fn a_directory_is_written_whole_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let bag = dir.path().join("bag");
        let mut files = AtomicFiles::new();
        files
            .write_dir(&bag, |d| std::fs::write(d.join("metadata.yaml"), b"x"))
            .unwrap();
        assert!(!bag.exists());
        files.commit().unwrap();
        assert_eq!(names(&bag), ["metadata.yaml"]);
        assert_eq!(names(dir.path()), ["bag"]);

        // Not empty now: refused, nothing new left.
        let mut files = AtomicFiles::new();
        let err = files.write_dir(&bag, |_| Ok(())).unwrap_err();
        assert!(err.to_string().contains("not empty"), "{err}");
        // A failing writer leaves no temporary directory.
        let other = dir.path().join("other");
        let err = files
            .write_dir(&other, |d| {
                std::fs::write(d.join("half"), b"x")?;
                Err(io::Error::other("disk full"))
            })
            .unwrap_err();
        assert!(err.to_string().contains("other"), "{err}");
        drop(files);
        assert_eq!(names(dir.path()), ["bag"]);
    }

    #[test]
    fn an_empty_directory_is_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let bag = dir.path().join("bag");
        std::fs::create_dir(&bag).unwrap();
        let mut files = AtomicFiles::new();
        files
            .write_dir(&bag, |d| std::fs::write(d.join("a"), b"1"))
            .unwrap();
        files.commit().unwrap();
        assert_eq!(names(&bag), ["a"]);
    }
}
