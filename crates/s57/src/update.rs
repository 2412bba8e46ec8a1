//! Applying update files (`.001`, `.002`, …) to the records of a base cell (S-57 Part 3, 8.4).
//!
//! Each update record carries an instruction (RUIN 1 insert, 2 delete, 3 modify) and a record
//! version (RVER) that must be the target's plus one. A modify edits pointer and coordinate
//! lists by index (FSPC/FFPC/VRPC/SGCC: 1 insert before the 1-based index, 2 delete, 3 modify)
//! and attributes by code (an ATVL of 0x7F alone deletes the attribute).
//!
//! Nothing is merged silently: a record whose change cannot be applied exactly as written
//! (wrong RVER, missing or already existing target, an index out of range, a count that does
//! not match) is reported as a [`Problem`] naming file, record and field, and that record's
//! change is skipped whole; the other records still apply.

use std::collections::HashMap;
use std::path::Path;

use crate::decode::{Control, DecodedFeature, DecodedFile, DecodedVector};
use crate::model::{Problem, Severity};
use crate::records::{CellRecords, FeatureRecord, VectorRecord};

/// The ATVL that deletes an attribute in an update.
pub const DELETE_MARKER: &str = "\u{7f}";

/// The state of a cell while updates are applied to it.
#[derive(Debug)]
pub(crate) struct Updater {
    /// Edition of the base (DSID EDTN).
    pub edition: String,
    /// Number of the last update applied (DSID UPDN; the base's own number at first).
    pub updn: u32,
    /// Issue date of the last update applied.
    pub update_date: String,
    /// Feature RCID → index into `CellRecords::features`.
    index: HashMap<u32, usize>,
    /// False for features deleted by an update (removed from the list by [`Updater::finish`]).
    alive: Vec<bool>,
}

fn name_of(rcnm: u8) -> &'static str {
    match rcnm {
        110 => "vector isolated node",
        120 => "vector connected node",
        130 => "vector edge",
        140 => "vector face",
        _ => "vector record",
    }
}

impl Updater {
    /// Starts from a decoded base cell.
    pub fn new(cell: &CellRecords) -> Self {
        let mut index = HashMap::with_capacity(cell.features.len());
        for (i, f) in cell.features.iter().enumerate() {
            index.insert(f.rcid, i);
        }
        Updater {
            edition: cell.dsid.edtn.trim().to_owned(),
            updn: cell.dsid.updn.trim().parse().unwrap_or(0),
            update_date: String::new(),
            index,
            alive: vec![true; cell.features.len()],
        }
    }

    /// Applies one decoded update file. Returns false (after reporting why) when the file is
    /// not the next one of the chain and nothing of it was applied.
    pub fn apply(
        &mut self,
        cell: &mut CellRecords,
        file: &Path,
        update: DecodedFile,
        problems: &mut Vec<Problem>,
    ) -> bool {
        let report = |problems: &mut Vec<Problem>, field: &str, message: String| {
            problems.push(Problem {
                severity: Severity::Error,
                file: file.to_path_buf(),
                record: "DSID".to_owned(),
                field: field.to_owned(),
                message,
            });
        };
        let updn: Option<u32> = update.dsid.updn.trim().parse().ok();
        let expected = self.updn + 1;
        if updn != Some(expected) {
            report(
                problems,
                "UPDN",
                format!(
                    "update number is {:?}, the next in the chain is {expected}; the file is not applied",
                    update.dsid.updn
                ),
            );
            return false;
        }
        if update.dsid.edtn.trim() != self.edition {
            report(
                problems,
                "EDTN",
                format!(
                    "edition is {:?}, the base cell is edition {:?}; the file is not applied",
                    update.dsid.edtn, self.edition
                ),
            );
            return false;
        }
        if update.dsid.expp != 2 {
            problems.push(Problem {
                severity: Severity::Warning,
                file: file.to_path_buf(),
                record: "DSID".to_owned(),
                field: "EXPP".to_owned(),
                message: format!(
                    "exchange purpose is {}, expected 2 (revision) in an update",
                    update.dsid.expp
                ),
            });
        }
        for v in update.vectors {
            if let Err((field, message)) = apply_vector(cell, &v) {
                problems.push(Problem {
                    severity: Severity::Error,
                    file: file.to_path_buf(),
                    record: format!("{} RCID {}", name_of(v.record.rcnm), v.record.rcid),
                    field: field.to_owned(),
                    message: format!("{message}; this record's update is not applied"),
                });
            }
        }
        for f in update.features {
            if let Err((field, message)) = self.apply_feature(cell, f.clone()) {
                problems.push(Problem {
                    severity: Severity::Error,
                    file: file.to_path_buf(),
                    record: format!("feature RCID {}", f.record.rcid),
                    field: field.to_owned(),
                    message: format!("{message}; this record's update is not applied"),
                });
            }
        }
        self.updn = expected;
        self.update_date = update.dsid.isdt.trim().to_owned();
        cell.dsid.updn = expected.to_string();
        if !update.dsid.uadt.trim().is_empty() {
            cell.dsid.uadt = update.dsid.uadt.trim().to_owned();
        }
        true
    }

    fn apply_feature(&mut self, cell: &mut CellRecords, f: DecodedFeature) -> Result<(), Edit> {
        let rcid = f.record.rcid;
        let slot = self
            .index
            .get(&rcid)
            .copied()
            .filter(|&i| self.alive.get(i) == Some(&true));
        match (f.ruin, slot) {
            (1, Some(_)) => Err(("FRID", "inserts a feature that already exists".into())),
            (1, None) => {
                self.index.insert(rcid, cell.features.len());
                self.alive.push(true);
                cell.features.push(f.record);
                Ok(())
            }
            (2 | 3, None) => Err((
                "FRID",
                format!("{} a feature that does not exist", verb(f.ruin)),
            )),
            (2, Some(i)) => {
                let target = cell
                    .features
                    .get(i)
                    .ok_or(("FRID", "internal index".to_owned()))?;
                check_rver(target.rver, f.record.rver)?;
                if let Some(a) = self.alive.get_mut(i) {
                    *a = false;
                }
                self.index.remove(&rcid);
                Ok(())
            }
            (3, Some(i)) => {
                let target = cell
                    .features
                    .get(i)
                    .ok_or(("FRID", "internal index".to_owned()))?;
                check_rver(target.rver, f.record.rver)?;
                let mut edited = target.clone();
                modify_feature(&mut edited, &f)?;
                edited.rver = f.record.rver;
                if let Some(t) = cell.features.get_mut(i) {
                    *t = edited;
                }
                Ok(())
            }
            (other, _) => Err(("FRID", format!("unknown update instruction RUIN {other}"))),
        }
    }

    /// Removes the features deleted by updates. Returns the update number reached.
    pub fn finish(self, cell: &mut CellRecords) -> u32 {
        let mut alive = self.alive.into_iter();
        cell.features.retain(|_| alive.next().unwrap_or(true));
        self.updn
    }
}

/// A failed edit: the field concerned and why.
type Edit = (&'static str, String);

fn verb(ruin: u8) -> &'static str {
    if ruin == 2 {
        "deletes"
    } else {
        "modifies"
    }
}

fn check_rver(target: u16, update: u16) -> Result<(), Edit> {
    if u32::from(update) == u32::from(target) + 1 {
        Ok(())
    } else {
        Err((
            "RVER",
            format!(
                "record version is {update}, but the target is at version {target} (expected {})",
                u32::from(target) + 1
            ),
        ))
    }
}

fn apply_vector(cell: &mut CellRecords, v: &DecodedVector) -> Result<(), Edit> {
    let key = (v.record.rcnm, v.record.rcid);
    match (v.ruin, cell.vectors.get(&key)) {
        (1, Some(_)) => Err(("VRID", "inserts a record that already exists".into())),
        (1, None) => {
            cell.vectors.insert(key, v.record.clone());
            Ok(())
        }
        (2 | 3, None) => Err((
            "VRID",
            format!("{} a record that does not exist", verb(v.ruin)),
        )),
        (2, Some(t)) => {
            check_rver(t.rver, v.record.rver)?;
            cell.vectors.remove(&key);
            Ok(())
        }
        (3, Some(t)) => {
            check_rver(t.rver, v.record.rver)?;
            let mut edited = t.clone();
            modify_vector(&mut edited, v)?;
            edited.rver = v.record.rver;
            cell.vectors.insert(key, edited);
            Ok(())
        }
        (other, _) => Err(("VRID", format!("unknown update instruction RUIN {other}"))),
    }
}

fn modify_vector(t: &mut VectorRecord, v: &DecodedVector) -> Result<(), Edit> {
    if v.has_attv {
        edit_attributes(&mut t.attributes, &v.record.attributes, "ATTV")?;
    }
    match v.vrpc {
        Some(c) => edit_list(&mut t.pointers, c, &v.record.pointers, "VRPC")?,
        None if v.has_vrpt => {
            return Err(("VRPT", "pointers given without a VRPC control field".into()))
        }
        None => {}
    }
    match v.sgcc {
        Some(c) if v.has_sg3d || (!v.has_sg2d && t.coords.is_empty() && !t.coords3d.is_empty()) => {
            edit_list(&mut t.coords3d, c, &v.record.coords3d, "SGCC")?;
        }
        Some(c) => edit_list(&mut t.coords, c, &v.record.coords, "SGCC")?,
        None if v.has_sg2d || v.has_sg3d => {
            return Err((
                "SGCC",
                "coordinates given without an SGCC control field".into(),
            ));
        }
        None => {}
    }
    Ok(())
}

fn modify_feature(t: &mut FeatureRecord, f: &DecodedFeature) -> Result<(), Edit> {
    if f.has_attf {
        edit_attributes(&mut t.attf, &f.record.attf, "ATTF")?;
    }
    if f.has_natf {
        edit_attributes(&mut t.natf, &f.record.natf, "NATF")?;
    }
    match f.ffpc {
        Some(c) => edit_list(&mut t.ffpt, c, &f.record.ffpt, "FFPC")?,
        None if !f.record.ffpt.is_empty() => {
            return Err((
                "FFPT",
                "pointers given without an FFPC control field".into(),
            ));
        }
        None => {}
    }
    match f.fspc {
        Some(c) => edit_list(&mut t.fspt, c, &f.record.fspt, "FSPC")?,
        None if !f.record.fspt.is_empty() => {
            return Err((
                "FSPT",
                "pointers given without an FSPC control field".into(),
            ));
        }
        None => {}
    }
    Ok(())
}

/// Applies an indexed edit (insert before / delete / modify `c.n` elements from 1-based
/// `c.ix`) to `list`, taking new elements from `items`.
fn edit_list<T: Clone>(
    list: &mut Vec<T>,
    c: Control,
    items: &[T],
    field: &'static str,
) -> Result<(), Edit> {
    let len = list.len();
    let start =
        c.ix.checked_sub(1)
            .ok_or((field, "index 0 (indices start at 1)".to_owned()))?;
    let range_ok = start.checked_add(c.n).is_some_and(|end| end <= len);
    match c.ui {
        1 => {
            if start > len {
                return Err((
                    field,
                    format!("inserts at index {} of a list of {len}", c.ix),
                ));
            }
            if items.len() != c.n {
                return Err((
                    field,
                    format!(
                        "announces {} elements but the update holds {}",
                        c.n,
                        items.len()
                    ),
                ));
            }
            list.splice(start..start, items.iter().cloned());
        }
        2 => {
            if !range_ok {
                return Err((
                    field,
                    format!(
                        "deletes {} elements from index {} of a list of {len}",
                        c.n, c.ix
                    ),
                ));
            }
            list.drain(start..start + c.n);
        }
        3 => {
            if !range_ok {
                return Err((
                    field,
                    format!(
                        "modifies {} elements from index {} of a list of {len}",
                        c.n, c.ix
                    ),
                ));
            }
            if items.len() != c.n {
                return Err((
                    field,
                    format!(
                        "announces {} elements but the update holds {}",
                        c.n,
                        items.len()
                    ),
                ));
            }
            list.splice(start..start + c.n, items.iter().cloned());
        }
        other => return Err((field, format!("unknown update instruction {other}"))),
    }
    Ok(())
}

/// Edits attributes by code: the update's value replaces the target's (or is added); a value
/// of 0x7F alone deletes the attribute.
fn edit_attributes(
    list: &mut Vec<(u16, String)>,
    updates: &[(u16, String)],
    field: &'static str,
) -> Result<(), Edit> {
    for (code, value) in updates {
        let pos = list.iter().position(|(c, _)| c == code);
        match (value.as_str() == DELETE_MARKER, pos) {
            (true, Some(p)) => {
                list.remove(p);
            }
            (true, None) => {
                return Err((
                    field,
                    format!("deletes attribute {code}, which the feature does not have"),
                ));
            }
            (false, Some(p)) => {
                if let Some(slot) = list.get_mut(p) {
                    slot.1.clone_from(value);
                }
            }
            (false, None) => list.push((*code, value.clone())),
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctl(ui: u8, ix: usize, n: usize) -> Control {
        Control { ui, ix, n }
    }

    #[test]
    fn indexed_edits_follow_the_standard() {
        let mut l = vec![1, 2, 3, 4];
        edit_list(&mut l, ctl(1, 1, 2), &[8, 9], "FSPC").unwrap();
        assert_eq!(l, [8, 9, 1, 2, 3, 4]);
        edit_list(&mut l, ctl(1, 7, 1), &[5], "FSPC").unwrap();
        assert_eq!(l, [8, 9, 1, 2, 3, 4, 5]);
        edit_list(&mut l, ctl(2, 2, 3), &[], "FSPC").unwrap();
        assert_eq!(l, [8, 3, 4, 5]);
        edit_list(&mut l, ctl(3, 4, 1), &[7], "FSPC").unwrap();
        assert_eq!(l, [8, 3, 4, 7]);
        for bad in [
            ctl(2, 4, 2),
            ctl(3, 0, 1),
            ctl(1, 6, 1),
            ctl(9, 1, 1),
            ctl(2, usize::MAX, 2),
        ] {
            let before = l.clone();
            assert!(edit_list(&mut l, bad, &[1], "FSPC").is_err(), "{bad:?}");
            assert_eq!(l, before);
        }
        assert!(edit_list(&mut l, ctl(1, 1, 2), &[1], "FSPC").is_err());
    }

    #[test]
    fn attribute_edits_replace_add_and_delete() {
        let mut a = vec![(116, "Old".to_owned()), (87, "5".to_owned())];
        edit_attributes(
            &mut a,
            &[
                (116, "New".into()),
                (87, DELETE_MARKER.into()),
                (133, "22000".into()),
            ],
            "ATTF",
        )
        .unwrap();
        assert_eq!(a, vec![(116, "New".to_owned()), (133, "22000".to_owned())]);
        assert!(edit_attributes(&mut a, &[(1, DELETE_MARKER.into())], "ATTF").is_err());
    }
}
