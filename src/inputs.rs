//! The files a command reads, which none of its outputs may replace.
//!
//! Outputs are compared with inputs by file identity (device and inode), not by name, so a
//! link, `./chart.000` beside `chart.000`, or a cell found inside a chart directory are all
//! recognised: `plan route CHART … --out CHART` must not turn the chart into GeoJSON.
//!
//! ```
//! let dir = tempfile::tempdir().unwrap();
//! let cell = dir.path().join("US5XX01M.000");
//! std::fs::write(&cell, b"chart").unwrap();
//! let inputs = encroute::inputs::Inputs::of([dir.path()]);
//! assert_eq!(inputs.find(&dir.path().join("./US5XX01M.000")), Some(cell.as_path()));
//! assert_eq!(inputs.find(&dir.path().join("route.gpx")), None);
//! ```

use std::path::{Path, PathBuf};

/// A file's identity: the device and inode it has (two names of one file are one identity).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FileId {
    dev: u64,
    ino: u64,
}

impl FileId {
    /// The identity of the file `path` names (following links), `None` when there is no such
    /// file (or the platform has no inodes).
    pub fn of(path: &Path) -> Option<Self> {
        let meta = std::fs::metadata(path).ok()?;
        Self::from_meta(&meta)
    }

    #[cfg(unix)]
    fn from_meta(meta: &std::fs::Metadata) -> Option<Self> {
        use std::os::unix::fs::MetadataExt;
        Some(Self {
            dev: meta.dev(),
            ino: meta.ino(),
        })
    }

    #[cfg(not(unix))]
    fn from_meta(_: &std::fs::Metadata) -> Option<Self> {
        None
    }
}

/// Directories below an input directory that are searched for its files.
const MAX_DEPTH: usize = 16;
/// Files of input directories remembered (far more than the largest exchange set).
const MAX_FILES: usize = 1_000_000;

/// The regular files a command reads, by identity: the files and every file under the
/// directories it was given.
#[derive(Debug, Clone, Default)]
pub struct Inputs {
    files: Vec<(FileId, PathBuf)>,
}

impl Inputs {
    /// No inputs.
    pub fn new() -> Self {
        Self::default()
    }

    /// The inputs `paths` (files, or directories holding them).
    pub fn of<P: AsRef<Path>>(paths: impl IntoIterator<Item = P>) -> Self {
        let mut inputs = Self::new();
        for p in paths {
            inputs.add(p.as_ref());
        }
        inputs
    }

    /// Adds `path`: a regular file, or the regular files under a directory (links to files
    /// followed, links to directories not).
    pub fn add(&mut self, path: &Path) {
        let mut stack = vec![(path.to_path_buf(), 0)];
        while let Some((p, depth)) = stack.pop() {
            let Ok(meta) = std::fs::metadata(&p) else {
                continue;
            };
            if meta.is_file() && self.files.len() < MAX_FILES {
                if let Some(id) = FileId::from_meta(&meta) {
                    self.files.push((id, p));
                }
            } else if meta.is_dir() && depth <= MAX_DEPTH && (depth == 0 || !is_link(&p)) {
                let Ok(entries) = std::fs::read_dir(&p) else {
                    continue;
                };
                stack.extend(entries.flatten().map(|e| (e.path(), depth + 1)));
            }
        }
    }

    /// The input file that `path` names, if it names one.
    pub fn find(&self, path: &Path) -> Option<&Path> {
        let id = FileId::of(path)?;
        self.files
            .iter()
            .find(|(f, _)| *f == id)
            .map(|(_, p)| p.as_path())
    }
}

fn is_link(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink())
}
