//! Which cells are in force: the one place that decides it, for every front end.
//!
//! A portfolio can hold a cell name more than once: the same cell in two folders, an old
//! download beside a new one, a copy with its updates and one without. Only one copy of a
//! name is in force, the newest: the higher edition (DSID EDTN), then the higher update
//! (UPDN of the last update applied; a cancelling update counts with its own number), then
//! the later issue date (of the last update applied, else of the base). Of identical copies
//! the first found is kept. The others are superseded: left out of planning, features and
//! tiles, each with a warning naming both copies. When the newest copy is cancelled (an
//! update whose EDTN is 0), no copy of the name is in force.
//!
//! The choice is made afresh from the cells' summaries each time a portfolio opens, never
//! kept in the index cache, so it follows the files as they are now.

use std::collections::HashMap;
use std::fmt;
use std::path::PathBuf;

use encroute_s57::{Cancellation, Problem};

use crate::portfolio::{CancelledCell, IndexedCell};

/// How new one copy of a cell is, as copies of the same name are compared: by edition, then
/// update, then issue date.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Version {
    /// Edition (DSID EDTN).
    pub edition: u32,
    /// The last update applied (DSID UPDN, 0 for the base alone); for a cancelled copy the
    /// number of the update that cancels it.
    pub update: u32,
    /// Issue date (`YYYYMMDD`) of the last file applied: the cancelling update, else the last
    /// update, else the base.
    pub issued: String,
    /// True when the copy is cancelled (its last update has EDTN 0).
    pub cancelled: bool,
}

impl Version {
    /// The version of a copy indexed as `cell`, cancelled by `cancellation` if one is given.
    pub fn of(cell: &IndexedCell, cancellation: Option<&Cancellation>) -> Version {
        let info = &cell.info;
        let issued = match cancellation {
            Some(c) if !c.issue_date.is_empty() => c.issue_date.clone(),
            _ if !info.update_date.is_empty() => info.update_date.clone(),
            _ => info.issue_date.clone(),
        };
        Version {
            edition: info.edition,
            update: cancellation.map_or(info.update, |c| c.update),
            issued,
            cancelled: cancellation.is_some(),
        }
    }
}

/// `edition 4, update 2`, or `edition 3, cancelled by update 2`.
impl fmt::Display for Version {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.cancelled {
            write!(
                f,
                "edition {}, cancelled by update {}",
                self.edition, self.update
            )
        } else {
            write!(f, "edition {}, update {}", self.edition, self.update)
        }
    }
}

/// A copy of a cell that a newer copy of the same name supersedes (or an identical copy found
/// first): indexed, warned of among the portfolio's problems, but never selected, governing
/// or decoded.
#[derive(Debug, Clone)]
pub struct SupersededCell {
    /// The copy left out.
    pub cell: IndexedCell,
    /// Its version.
    pub version: Version,
    /// The base file of the copy that supersedes it: the one in force, or the cancelled one
    /// when the newest copy of the name is cancelled.
    pub by: PathBuf,
    /// That copy's version.
    pub by_version: Version,
}

/// The cells found, sorted into those in force, cancelled and superseded.
#[derive(Debug, Default)]
pub(crate) struct Chosen {
    /// One copy per name, in force, in discovery order.
    pub cells: Vec<IndexedCell>,
    /// The newest copies that are cancelled, in discovery order.
    pub cancelled: Vec<CancelledCell>,
    /// Every other copy, in discovery order.
    pub superseded: Vec<SupersededCell>,
    /// One warning per superseded copy, in the same order.
    pub problems: Vec<Problem>,
}

/// Sorts the cells found (in discovery order, each with the update that cancels it, if one
/// does) into those in force, cancelled and superseded.
pub(crate) fn choose(found: Vec<(IndexedCell, Option<Cancellation>)>) -> Chosen {
    let versions: Vec<Version> = found
        .iter()
        .map(|(cell, c)| Version::of(cell, c.as_ref()))
        .collect();
    // The newest copy of each name; a later copy replaces it only when strictly newer.
    let mut newest: HashMap<String, usize> = HashMap::new();
    for (i, (cell, _)) in found.iter().enumerate() {
        newest
            .entry(name_key(cell))
            .and_modify(|best| {
                if versions[i] > versions[*best] {
                    *best = i;
                }
            })
            .or_insert(i);
    }
    let winners: HashMap<String, (usize, PathBuf)> = newest
        .into_iter()
        .map(|(name, i)| (name, (i, found[i].0.info.path.clone())))
        .collect();
    let mut chosen = Chosen::default();
    for (i, ((cell, cancellation), version)) in found.into_iter().zip(&versions).enumerate() {
        let (best, by) = &winners[&name_key(&cell)];
        if *best == i {
            match cancellation {
                Some(cancellation) => chosen.cancelled.push(CancelledCell { cell, cancellation }),
                None => chosen.cells.push(cell),
            }
            continue;
        }
        let by_version = versions[*best].clone();
        chosen
            .problems
            .push(warning(&cell, version, by, &by_version));
        chosen.superseded.push(SupersededCell {
            cell,
            version: version.clone(),
            by: by.clone(),
            by_version,
        });
    }
    chosen
}

/// The name copies are matched by: the cell's DSID name (its file stem when it has none), in
/// capitals.
fn name_key(cell: &IndexedCell) -> String {
    let name = if cell.info.name.is_empty() {
        &cell.source.name
    } else {
        &cell.info.name
    };
    name.to_ascii_uppercase()
}

/// The warning on a superseded copy, naming both copies and their editions.
fn warning(
    cell: &IndexedCell,
    version: &Version,
    by: &std::path::Path,
    newer: &Version,
) -> Problem {
    let name = &cell.info.name;
    let message = if version == newer {
        format!(
            "the cell {name} here ({version}) is also at {}, the same edition and update, which is used: this copy is left out",
            by.display()
        )
    } else if (version.edition, version.update) == (newer.edition, newer.update) {
        format!(
            "the cell {name} here ({version}, issued {}) is superseded by the copy at {} ({newer}, issued {}): this copy is left out",
            date(&version.issued),
            by.display(),
            date(&newer.issued)
        )
    } else {
        format!(
            "the cell {name} here ({version}) is superseded by the copy at {} ({newer}): this copy is left out",
            by.display()
        )
    };
    Problem::warning(cell.info.path.clone(), message)
}

/// `YYYYMMDD` as `YYYY-MM-DD`; other text as it is, and `no date` for none.
fn date(d: &str) -> String {
    match d.as_bytes() {
        [] => "no date".to_owned(),
        b if b.len() == 8 && b.iter().all(u8::is_ascii_digit) => {
            format!("{}-{}-{}", &d[..4], &d[4..6], &d[6..])
        }
        _ => d.to_owned(),
    }
}
