//! The index cache on disk: one JSON file per set of roots, each cell's summary stamped with
//! the size, modification time and content digest of every file it was read from.
//!
//! A cell is taken from the cache only when every one of its files (base and updates, as the
//! discovery lists them now) has the size, modification time and digest stamped then (the
//! digest, FNV-1a of the whole file up to 256 KiB and of its first and last 64 KiB beyond,
//! catches a new edition copied over the old with the same size and time: the DSID with the
//! edition and update number is in the first bytes), and the same
//! catalogue lists it with the same CRCs (or none does, as then); a new, removed or changed
//! file, or a cell newly listed or no longer listed, makes its cell be summarised again. The
//! cache holds each cell's own summary only: which copy of a cell is in force, which is
//! cancelled or superseded, is decided afresh at every opening (`in_force`), so it cannot
//! go stale. The file is written whole (a temporary
//! file renamed over the old one), so a run that stops half-way never leaves a torn cache, and
//! a cache that cannot be read or written only costs time: the index is then built from the
//! charts and a warning says why. The file carries a checksum of its cells, so a cache changed
//! by anything but encroute (a hand edit, a disk error) is rebuilt with a warning, never used.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::UNIX_EPOCH;

use encroute_s57::{CellSource, CellSummary};
use serde::{Deserialize, Serialize};

/// Bumped whenever the layout of the cache or of a summary changes: older files are ignored.
/// 2: summaries say whether an update cancelled the cell.
/// 3: problems name their record and field as typed values, not text.
/// 4: bounding boxes are `BBox` records (west, south, east, north by name), not arrays.
/// 5: entries are keyed by the catalogue and CRCs that list the cell too, and a catalogue
///    whose paths do not resolve finds the cell files beside it.
/// 6: stamps carry a content digest, and the file a checksum of its cells.
const FORMAT: u32 = 6;

/// Files up to this size are digested whole.
const WHOLE_BYTES: u64 = 256 << 10;
/// Of a larger file, the first and the last this many bytes are digested.
const SAMPLE_BYTES: usize = 64 << 10;

/// FNV-1a (64 bits) of `bytes`, continuing from `h`.
fn fnv(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// FNV-1a's starting value.
const FNV_START: u64 = 0xcbf2_9ce4_8422_2325;

/// The content digest of the regular file `path` of `len` bytes: the whole file up to
/// [`WHOLE_BYTES`], else its first and last [`SAMPLE_BYTES`] and its length.
fn digest(path: &Path, len: u64) -> Option<u64> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = std::fs::File::open(path).ok()?;
    if len <= WHOLE_BYTES {
        let mut all = Vec::with_capacity(len as usize);
        f.take(WHOLE_BYTES).read_to_end(&mut all).ok()?;
        return Some(fnv(FNV_START, &all));
    }
    let mut sample = vec![0; SAMPLE_BYTES];
    f.read_exact(&mut sample).ok()?;
    let h = fnv(FNV_START, &sample);
    f.seek(SeekFrom::End(-(SAMPLE_BYTES as i64))).ok()?;
    f.read_exact(&mut sample).ok()?;
    Some(fnv(fnv(h, &sample), &len.to_le_bytes()))
}

/// The largest index cache read, bytes (a cache of 10,000 cells is some 50 MB): a file past
/// it is no cache of ours and is rebuilt.
const MAX_CACHE_BYTES: u64 = 1 << 30;

/// Where the index cache lives.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum CacheLocation {
    /// `$ENCROUTE_CACHE_DIR`, else `$XDG_CACHE_HOME/encroute`, else `$HOME/.cache/encroute`;
    /// no cache when none of them is set.
    #[default]
    Default,
    /// This directory (created when missing).
    Dir(PathBuf),
    /// No cache: every run summarises every cell.
    Off,
}

impl CacheLocation {
    /// The directory this location stands for, if any.
    pub fn dir(&self) -> Option<PathBuf> {
        let env = |k: &str| {
            std::env::var_os(k)
                .filter(|v| !v.is_empty())
                .map(PathBuf::from)
        };
        match self {
            CacheLocation::Off => None,
            CacheLocation::Dir(d) => Some(d.clone()),
            CacheLocation::Default => env("ENCROUTE_CACHE_DIR")
                .or_else(|| env("XDG_CACHE_HOME").map(|d| d.join("encroute")))
                .or_else(|| env("HOME").map(|d| d.join(".cache").join("encroute"))),
        }
    }
}

/// Size, modification time and content digest of one file, as the cache compares them.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Stamp {
    /// The file.
    pub path: PathBuf,
    /// Its size in bytes.
    pub len: u64,
    /// Its modification time, nanoseconds since 1970 (0 when the system does not say).
    pub mtime_ns: u128,
    /// FNV-1a of its content (whole up to 256 KiB, else its first and last 64 KiB).
    pub digest: u64,
}

impl Stamp {
    /// The stamp of `path` now, `None` when it cannot be read or is not a regular file.
    pub fn of(path: &Path) -> Option<Stamp> {
        let meta = std::fs::metadata(path)
            .ok()
            .filter(std::fs::Metadata::is_file)?;
        let mtime_ns = meta
            .modified()
            .ok()
            .and_then(|t| t.duration_since(UNIX_EPOCH).ok())
            .map_or(0, |d| d.as_nanos());
        Some(Stamp {
            path: path.to_path_buf(),
            len: meta.len(),
            mtime_ns,
            digest: digest(path, meta.len())?,
        })
    }
}

/// What a cell's summary was made from: the stamps of its files and, for a cell that a
/// catalogue lists, the catalogue and the CRC it gives each file (the summary's CRC problems
/// depend on both).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub(crate) struct Key {
    stamps: Vec<Stamp>,
    listed: Option<Listed>,
}

/// How a catalogue lists a cell, as far as its summary depends on it.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
struct Listed {
    catalog: PathBuf,
    /// The CRC of the base, then of each update, `None` where the catalogue gives none.
    crcs: Vec<Option<u32>>,
}

impl Key {
    /// The key of `source` as its files are now.
    pub fn of(source: &CellSource) -> Key {
        let listed = source.listing.as_ref().map(|l| Listed {
            catalog: l.catalog.clone(),
            crcs: std::iter::once(&l.base)
                .chain(&l.updates)
                .map(|e| e.crc)
                .collect(),
        });
        Key {
            stamps: source.files().filter_map(Stamp::of).collect(),
            listed,
        }
    }
}

/// One cached cell: what its summary was made from, and the summary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct Entry {
    pub key: Key,
    pub summary: CellSummary,
}

/// The cache file as read: its layout, the checksum of its cells (FNV-1a of their JSON, as
/// written) and the cells, kept as written until the checksum is known to match.
#[derive(Deserialize)]
struct File<'a> {
    format: u32,
    checksum: Option<String>,
    #[serde(borrow)]
    cells: &'a serde_json::value::RawValue,
}

/// The cached cells of one set of roots, by their stamps.
#[derive(Debug, Default)]
pub(crate) struct Cache {
    path: Option<PathBuf>,
    entries: HashMap<Key, CellSummary>,
}

impl Cache {
    /// Reads the cache of `roots` at `location`; a missing or unreadable file is an empty
    /// cache (a warning for one that exists but cannot be used is returned beside it).
    pub fn read(location: &CacheLocation, roots: &[PathBuf]) -> (Cache, Option<String>) {
        let Some(dir) = location.dir() else {
            return (Cache::default(), None);
        };
        let path = dir.join(file_name(roots));
        let mut cache = Cache {
            path: Some(path.clone()),
            entries: HashMap::new(),
        };
        let bytes = match encroute_s57::files::read_regular(&path, MAX_CACHE_BYTES) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return (cache, None),
            // The warning is on the cache's path: the message says only what is wrong.
            Err(e) => {
                return (
                    cache,
                    Some(format!("cannot read the index cache ({e}); it is rebuilt")),
                )
            }
        };
        let not_ours =
            |e: &dyn std::fmt::Display| Some(format!("not an index cache ({e}); it is rebuilt"));
        let file = match serde_json::from_slice::<File<'_>>(&bytes) {
            Ok(file) => file,
            Err(e) => return (cache, not_ours(&e)),
        };
        if file.format != FORMAT {
            return (cache, None); // an older layout: rebuilt without a word
        }
        let sum = format!("{:016x}", fnv(FNV_START, file.cells.get().as_bytes()));
        if file.checksum.as_deref() != Some(sum.as_str()) {
            let why = "the index cache was changed since encroute wrote it (its checksum does not match); it is rebuilt";
            return (cache, Some(why.into()));
        }
        match serde_json::from_str::<Vec<Entry>>(file.cells.get()) {
            Ok(cells) => {
                cache.entries = cells.into_iter().map(|e| (e.key, e.summary)).collect();
                (cache, None)
            }
            Err(e) => (cache, not_ours(&e)),
        }
    }

    /// The summary cached for a cell of exactly this key.
    pub fn get(&self, key: &Key) -> Option<&CellSummary> {
        self.entries.get(key)
    }

    /// Writes `entries` as the new cache, whole or not at all; the error says why not.
    pub fn write(&self, entries: &[Entry]) -> Result<(), String> {
        let Some(path) = &self.path else {
            return Ok(());
        };
        let fail = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let dir = path.parent().unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).map_err(|e| fail(&e))?;
        let cells = serde_json::to_vec(entries).map_err(|e| fail(&e))?;
        let head = format!(
            "{{\"format\":{FORMAT},\"checksum\":\"{:016x}\",\"cells\":",
            fnv(FNV_START, &cells)
        );
        let bytes = [head.as_bytes(), &cells, b"}"].concat();
        let tmp = path.with_extension(format!("tmp{}", std::process::id()));
        // A file half written (a full disk) goes at once, not left for the next run.
        if let Err(e) = std::fs::write(&tmp, bytes) {
            let _ = std::fs::remove_file(&tmp);
            return Err(fail(&e));
        }
        std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            fail(&e)
        })
    }

    /// Where the cache is kept, when it is.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }
}

/// `index-<hash>.json`, the hash (FNV-1a, 64 bits) of the canonical roots in order.
fn file_name(roots: &[PathBuf]) -> String {
    let mut h = FNV_START;
    for root in roots {
        let canonical = root.canonicalize().unwrap_or_else(|_| root.clone());
        h = fnv(h, canonical.to_string_lossy().as_bytes());
        h = fnv(h, &[0]);
    }
    format!("index-{h:016x}.json")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_change_with_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.000");
        std::fs::write(&p, b"one").unwrap();
        let a = Stamp::of(&p).unwrap();
        assert_eq!(a.len, 3);
        std::fs::write(&p, b"three").unwrap();
        assert_ne!(Stamp::of(&p).unwrap(), a);
        assert_eq!(Stamp::of(&dir.path().join("missing")), None);
    }

    #[test]
    fn locations_and_names() {
        assert_eq!(CacheLocation::Off.dir(), None);
        let d = PathBuf::from("/tmp/x");
        assert_eq!(CacheLocation::Dir(d.clone()).dir(), Some(d));
        let a = file_name(&[PathBuf::from("/a")]);
        assert_ne!(a, file_name(&[PathBuf::from("/b")]));
        assert!(a.starts_with("index-") && a.ends_with(".json"));
    }

    #[test]
    fn an_unreadable_cache_is_empty_and_said() {
        let dir = tempfile::tempdir().unwrap();
        let loc = CacheLocation::Dir(dir.path().to_path_buf());
        let roots = [PathBuf::from("/nowhere")];
        let (cache, warn) = Cache::read(&loc, &roots);
        assert!(warn.is_none() && cache.entries.is_empty());
        std::fs::write(cache.path().unwrap(), b"{not json").unwrap();
        let (cache, warn) = Cache::read(&loc, &roots);
        assert!(cache.entries.is_empty());
        assert!(warn.unwrap().contains("not an index cache"));
        cache.write(&[]).unwrap();
        let (_, warn) = Cache::read(&loc, &roots);
        assert!(warn.is_none());
    }

    #[test]
    fn a_changed_cache_file_is_rebuilt_not_used() {
        let dir = tempfile::tempdir().unwrap();
        let loc = CacheLocation::Dir(dir.path().to_path_buf());
        let roots = [PathBuf::from("/nowhere")];
        let (cache, _) = Cache::read(&loc, &roots);
        cache.write(&[]).unwrap();
        let path = cache.path().unwrap().to_path_buf();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("{\"format\":6,\"checksum\":\""), "{text}");
        std::fs::write(&path, text.replace("\"cells\":[]", "\"cells\":[ ]")).unwrap();
        let (cache, warn) = Cache::read(&loc, &roots);
        assert!(cache.entries.is_empty());
        assert_eq!(
            warn.as_deref(),
            Some("the index cache was changed since encroute wrote it (its checksum does not match); it is rebuilt")
        );
    }

    #[test]
    fn a_new_edition_of_the_same_size_and_time_has_another_stamp() {
        let dir = tempfile::tempdir().unwrap();
        for size in [1000usize, 300_000] {
            let p = dir.path().join(format!("a{size}.000"));
            let mut bytes = vec![b'x'; size];
            bytes[20] = b'1'; // the edition, in the first record
            std::fs::write(&p, &bytes).unwrap();
            let when = std::fs::metadata(&p).unwrap().modified().unwrap();
            let one = Stamp::of(&p).unwrap();
            bytes[20] = b'7';
            std::fs::write(&p, &bytes).unwrap();
            let f = std::fs::File::options().write(true).open(&p).unwrap();
            f.set_modified(when).unwrap();
            let seven = Stamp::of(&p).unwrap();
            assert_eq!((one.len, one.mtime_ns), (seven.len, seven.mtime_ns));
            assert_ne!(one, seven, "{size} bytes");
        }
        // Not a regular file: no stamp (and no read that waits or never ends).
        assert_eq!(Stamp::of(dir.path()), None);
    }
}
