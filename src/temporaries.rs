//! The temporary files and directories of outputs being written ([`crate::output`]), known
//! by name so that none outlives its run: [`remove_all`] takes them away when the run is
//! interrupted (the command line calls it on SIGINT, SIGTERM and SIGHUP), and a run finds
//! and removes what a killed run (SIGKILL, a power cut) left beside an output of the same name
//! ([`remove_leftovers`]).
//!
//! A temporary name holds the process id of its writer (`.route.geojson.4242.Xa3kq.tmp`), so
//! leftovers are told from the temporaries of a run still going: only those of a process that
//! no longer exists are removed.

use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporaries of this process that exist now.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Notes that `path` is a temporary of this process.
pub(crate) fn track(path: &Path) {
    if let Ok(mut live) = LIVE.lock() {
        live.push(path.to_path_buf());
    }
}

/// Notes that `path` is no longer a temporary (renamed into place or removed).
pub(crate) fn untrack(path: &Path) {
    if let Ok(mut live) = LIVE.lock() {
        live.retain(|p| p != path);
    }
}

/// Removes every temporary of this process (files, and directories with what they hold),
/// for a run that is being interrupted; how many were removed.
pub fn remove_all() -> usize {
    let paths = match LIVE.lock() {
        Ok(mut live) => std::mem::take(&mut *live),
        Err(_) => return 0,
    };
    paths.iter().filter(|p| remove(p)).count()
}

/// The prefix of this process's temporaries for an output whose prefix is `prefix`
/// (`.route.geojson.` → `.route.geojson.4242.`).
pub(crate) fn with_pid(prefix: &OsStr) -> OsString {
    let mut p = prefix.to_os_string();
    p.push(format!("{}.", std::process::id()));
    p
}

/// Removes the temporaries in `dir` named with `prefix` (`.route.geojson.`) whose writer is
/// gone: left by a run that was killed before it could remove them. Only where processes can
/// be looked up (Linux); elsewhere nothing is removed.
pub(crate) fn remove_leftovers(dir: &Path, prefix: &OsStr) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let prefix = prefix.to_string_lossy();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let Some(rest) = name.strip_prefix(&*prefix) else {
            continue;
        };
        let pid = rest.split('.').next().and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid {
            if name.ends_with(".tmp") && pid != std::process::id() && !alive(pid) {
                remove(&entry.path());
            }
        }
    }
}

/// Whether process `pid` exists (true where that cannot be known).
fn alive(pid: u32) -> bool {
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// Removes a file, or a directory with all it holds; whether something was removed.
fn remove(path: &Path) -> bool {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path).is_ok(),
        Ok(_) => std::fs::remove_file(path).is_ok(),
        Err(_) => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leftovers_of_dead_writers_go_and_live_ones_stay() {
        let dir = tempfile::tempdir().unwrap();
        let mine = dir
            .path()
            .join(format!(".r.json.{}.abc.tmp", std::process::id()));
        // Process ids stop well below 2^31 - 2 on Linux (pid_max is at most 2^22).
        let dead = dir.path().join(".r.json.2147483646.xyz.tmp");
        let dead_dir = dir.path().join(".r.json.2147483645.qq.tmp");
        let other = dir.path().join(".s.json.2147483646.xyz.tmp");
        let user = dir.path().join(".r.json.notes");
        for f in [&mine, &dead, &other, &user] {
            std::fs::write(f, b"x").unwrap();
        }
        std::fs::create_dir(&dead_dir).unwrap();
        std::fs::write(dead_dir.join("a.geojson"), b"{}").unwrap();
        remove_leftovers(dir.path(), OsStr::new(".r.json."));
        assert!(mine.exists() && other.exists() && user.exists());
        if cfg!(target_os = "linux") {
            assert!(!dead.exists() && !dead_dir.exists());
        }
        // remove_all itself is not called here: it would take the temporaries of the other
        // tests of this process too.
        let listed = || LIVE.lock().unwrap().contains(&mine);
        track(&mine);
        assert!(listed());
        untrack(&mine);
        assert!(!listed());
        assert!(remove(&mine) && !mine.exists() && !remove(&mine));
    }
}
