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
//!
//! An update whose DSID EDTN is 0 cancels the cell (S-57 Edition 3.1, Appendix B.1, ENC
//! Product Specification): the producer has withdrawn it and an ECDIS deletes it. It is
//! reported as a warning on the file's DSID EDTN (an error when the file also carries records,
//! which a cancellation must not; they are not applied), kept as a [`Cancellation`], and no
//! later update is applied. The records stay as the updates before it left them.

use std::collections::HashMap;
use std::path::Path;

use crate::decode::{Control, DecodedFeature, DecodedFile, DecodedVector};
use crate::error::{FieldTag, RecordRef};
use crate::model::{Cancellation, Problem, Severity};
use crate::records::{BuildKeyHasher, CellRecords, FeatureRecord, VectorRecord};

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
    /// The cell name for messages (the base's DSID DSNM without extension).
    name: String,
    /// The update that cancelled the cell, once one has.
    pub cancelled: Option<Cancellation>,
    /// Feature RCID → index into `CellRecords::features`.
    index: HashMap<u32, usize, BuildKeyHasher>,
    /// False for features deleted by an update (removed from the list by [`Updater::finish`]).
    alive: Vec<bool>,
}

impl Updater {
    /// Starts from a decoded base cell.
    pub fn new(cell: &CellRecords) -> Self {
        let mut index =
            HashMap::with_capacity_and_hasher(cell.features.len(), BuildKeyHasher::default());
        for (i, f) in cell.features.iter().enumerate() {
            index.insert(f.rcid, i);
        }
        let dsnm = cell.dsid.dsnm.trim();
        let name = Path::new(dsnm)
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or(dsnm)
            .to_owned();
        Updater {
            edition: cell.dsid.edtn.trim().to_owned(),
            updn: cell.dsid.updn.trim().parse().unwrap_or(0),
            update_date: String::new(),
            name,
            cancelled: None,
            index,
            alive: vec![true; cell.features.len()],
        }
    }

    /// Applies one decoded update file. Returns false (after reporting why) when the file is
    /// not the next one of the chain and nothing of it was applied, or when it cancels the cell
    /// ([`Updater::cancelled`] is then set; the caller applies no later update).
    pub fn apply(
        &mut self,
        cell: &mut CellRecords,
        file: &Path,
        update: DecodedFile,
        problems: &mut Vec<Problem>,
    ) -> bool {
        let report = |problems: &mut Vec<Problem>, field: &[u8; 4], message: String| {
            problems.push(
                Problem::error(file, message)
                    .at(RecordRef::Dsid)
                    .in_field(FieldTag(*field)),
            );
        };
        let updn: Option<u32> = update.dsid.updn.trim().parse().ok();
        let expected = self.updn + 1;
        if updn != Some(expected) {
            report(
                problems,
                b"UPDN",
                format!(
                    "update number is {:?}, the next in the chain is {expected}; the file is not applied",
                    update.dsid.updn
                ),
            );
            return false;
        }
        if update.dsid.edtn.trim() == "0" {
            self.cancel(file, expected, &update, problems);
            return false;
        }
        if update.dsid.edtn.trim() != self.edition {
            report(
                problems,
                b"EDTN",
                format!(
                    "edition is {:?}, the base cell is edition {:?}; the file is not applied",
                    update.dsid.edtn, self.edition
                ),
            );
            return false;
        }
        if update.dsid.expp != 2 {
            problems.push(
                Problem::warning(
                    file,
                    format!(
                        "exchange purpose is {}, expected 2 (revision) in an update",
                        update.dsid.expp
                    ),
                )
                .at(RecordRef::Dsid)
                .in_field(FieldTag(*b"EXPP")),
            );
        }
        for v in update.vectors {
            if let Err((field, message)) = apply_vector(cell, &v) {
                problems.push(
                    Problem::error(
                        file,
                        format!("{message}; this record's update is not applied"),
                    )
                    .at(RecordRef::vector(v.record.rcnm, v.record.rcid))
                    .in_field(field),
                );
            }
        }
        for f in update.features {
            if let Err((field, message)) = self.apply_feature(cell, f.clone()) {
                problems.push(
                    Problem::error(
                        file,
                        format!("{message}; this record's update is not applied"),
                    )
                    .at(RecordRef::Feature {
                        rcid: f.record.rcid,
                    })
                    .in_field(field),
                );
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

    /// Records the cancellation of the cell by `update` (EDTN 0), number `updn` of the chain.
    fn cancel(
        &mut self,
        file: &Path,
        updn: u32,
        update: &DecodedFile,
        problems: &mut Vec<Problem>,
    ) {
        let issue_date = update.dsid.isdt.trim().to_owned();
        let name = if self.name.is_empty() {
            file.file_stem().and_then(|s| s.to_str()).unwrap_or("")
        } else {
            &self.name
        };
        let issued = match issue_date.as_bytes() {
            [] => "no issue date".to_owned(),
            d if d.len() == 8 && d.iter().all(u8::is_ascii_digit) => format!(
                "issued {}-{}-{}",
                &issue_date[..4],
                &issue_date[4..6],
                &issue_date[6..]
            ),
            _ => format!("issued {issue_date}"),
        };
        let withdrawn = format!(
            "the cell {name} is cancelled by this update (EDTN 0, {issued}): its data is withdrawn and an ECDIS deletes it"
        );
        let (vectors, features) = (update.vectors.len(), update.features.len());
        let (severity, message) = if vectors + features == 0 {
            (Severity::Warning, withdrawn)
        } else {
            (
                Severity::Error,
                format!(
                    "edition is \"0\": {withdrawn}; but the file also carries {vectors} vector and {features} feature record(s), which a cancellation must not, and they are not applied"
                ),
            )
        };
        problems.push(
            Problem::new(severity, file, message)
                .at(RecordRef::Dsid)
                .in_field(FieldTag(*b"EDTN")),
        );
        self.cancelled = Some(Cancellation {
            file: file.to_path_buf(),
            update: updn,
            issue_date,
        });
    }

    fn apply_feature(&mut self, cell: &mut CellRecords, f: DecodedFeature) -> Result<(), Edit> {
        let rcid = f.record.rcid;
        let slot = self
            .index
            .get(&rcid)
            .copied()
            .filter(|&i| self.alive.get(i) == Some(&true));
        match (f.ruin, slot) {
            (1, Some(_)) => Err((
                FieldTag(*b"FRID"),
                "inserts a feature that already exists".into(),
            )),
            (1, None) => {
                self.index.insert(rcid, cell.features.len());
                self.alive.push(true);
                cell.features.push(f.record);
                Ok(())
            }
            (2 | 3, None) => Err((
                FieldTag(*b"FRID"),
                format!("{} a feature that does not exist", verb(f.ruin)),
            )),
            (2, Some(i)) => {
                let target = cell
                    .features
                    .get(i)
                    .ok_or((FieldTag(*b"FRID"), "internal index".to_owned()))?;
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
                    .ok_or((FieldTag(*b"FRID"), "internal index".to_owned()))?;
                check_rver(target.rver, f.record.rver)?;
                let mut edited = target.clone();
                modify_feature(&mut edited, &f)?;
                edited.rver = f.record.rver;
                if let Some(t) = cell.features.get_mut(i) {
                    *t = edited;
                }
                Ok(())
            }
            (other, _) => Err((
                FieldTag(*b"FRID"),
                format!("unknown update instruction RUIN {other}"),
            )),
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
type Edit = (FieldTag, String);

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
            FieldTag(*b"RVER"),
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
        (1, Some(_)) => Err((
            FieldTag(*b"VRID"),
            "inserts a record that already exists".into(),
        )),
        (1, None) => {
            cell.vectors.insert(key, v.record.clone());
            Ok(())
        }
        (2 | 3, None) => Err((
            FieldTag(*b"VRID"),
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
        (other, _) => Err((
            FieldTag(*b"VRID"),
            format!("unknown update instruction RUIN {other}"),
        )),
    }
}

fn modify_vector(t: &mut VectorRecord, v: &DecodedVector) -> Result<(), Edit> {
    if v.has_attv {
        edit_attributes(&mut t.attributes, &v.record.attributes, FieldTag(*b"ATTV"))?;
    }
    match v.vrpc {
        Some(c) => edit_list(&mut t.pointers, c, &v.record.pointers, FieldTag(*b"VRPC"))?,
        None if v.has_vrpt => {
            return Err((
                FieldTag(*b"VRPT"),
                "pointers given without a VRPC control field".into(),
            ))
        }
        None => {}
    }
    match v.sgcc {
        Some(c) if v.has_sg3d || (!v.has_sg2d && t.coords.is_empty() && !t.coords3d.is_empty()) => {
            edit_list(&mut t.coords3d, c, &v.record.coords3d, FieldTag(*b"SGCC"))?;
        }
        Some(c) => edit_list(&mut t.coords, c, &v.record.coords, FieldTag(*b"SGCC"))?,
        None if v.has_sg2d || v.has_sg3d => {
            return Err((
                FieldTag(*b"SGCC"),
                "coordinates given without an SGCC control field".into(),
            ));
        }
        None => {}
    }
    Ok(())
}

fn modify_feature(t: &mut FeatureRecord, f: &DecodedFeature) -> Result<(), Edit> {
    if f.has_attf {
        edit_attributes(&mut t.attf, &f.record.attf, FieldTag(*b"ATTF"))?;
    }
    if f.has_natf {
        edit_attributes(&mut t.natf, &f.record.natf, FieldTag(*b"NATF"))?;
    }
    match f.ffpc {
        Some(c) => edit_list(&mut t.ffpt, c, &f.record.ffpt, FieldTag(*b"FFPC"))?,
        None if !f.record.ffpt.is_empty() => {
            return Err((
                FieldTag(*b"FFPT"),
                "pointers given without an FFPC control field".into(),
            ));
        }
        None => {}
    }
    match f.fspc {
        Some(c) => edit_list(&mut t.fspt, c, &f.record.fspt, FieldTag(*b"FSPC"))?,
        None if !f.record.fspt.is_empty() => {
            return Err((
                FieldTag(*b"FSPT"),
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
    field: FieldTag,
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
    field: FieldTag,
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
pub(crate) mod tests {
    use super::*;
    use crate::iso8211::write::{FieldData, FileBuilder};
    use crate::records::RCNM_ISOLATED_NODE;

    /// The DDR of an S-57 update file (a superset of a base file's).
    pub(crate) fn s57_file() -> FileBuilder {
        let mut f = FileBuilder::new();
        let d =
            |f: &mut FileBuilder, tag, c, labels, formats| f.describe(tag, c, tag, labels, formats);
        d(&mut f, "0001", "0100;&   ", "", "(b12)");
        d(
            &mut f,
            "DSID",
            "1600;&   ",
            "RCNM!RCID!EXPP!INTU!DSNM!EDTN!UPDN!UADT!ISDT!STED!PRSP!PSDN!PRED!PROF!AGEN!COMT",
            "(b11,b14,2b11,3A,2A(8),R(4),b11,2A,b11,b12,A)",
        );
        d(
            &mut f,
            "DSSI",
            "1600;&   ",
            "DSTR!AALL!NALL!NOMR!NOCR!NOGR!NOLR!NOIN!NOCN!NOED!NOFA",
            "(3b11,8b14)",
        );
        d(
            &mut f,
            "DSPM",
            "1600;&   ",
            "RCNM!RCID!HDAT!VDAT!SDAT!CSCL!DUNI!HUNI!PUNI!COUN!COMF!SOMF!COMT",
            "(b11,b14,3b11,b14,4b11,2b14,A)",
        );
        d(
            &mut f,
            "VRID",
            "1600;&   ",
            "RCNM!RCID!RVER!RUIN",
            "(b11,b14,b12,b11)",
        );
        d(&mut f, "SGCC", "1600;&   ", "CCUI!CCIX!CCNC", "(b11,2b12)");
        d(&mut f, "SG2D", "2500;&   ", "*YCOO!XCOO", "(2b24)");
        d(
            &mut f,
            "FRID",
            "1600;&   ",
            "RCNM!RCID!PRIM!GRUP!OBJL!RVER!RUIN",
            "(b11,b14,2b11,2b12,b11)",
        );
        d(
            &mut f,
            "FOID",
            "1600;&   ",
            "AGEN!FIDN!FIDS",
            "(b12,b14,b12)",
        );
        d(&mut f, "ATTF", "2600;&-A ", "*ATTL!ATVL", "(b12,A)");
        d(&mut f, "NATF", "2600;&-A ", "*ATTL!ATVL", "(b12,A)");
        d(&mut f, "FSPC", "1600;&   ", "FSUI!FSIX!NSPT", "(b11,2b12)");
        d(
            &mut f,
            "FSPT",
            "2600;&   ",
            "*NAME!ORNT!USAG!MASK",
            "(B(40),3b11)",
        );
        f
    }

    /// Adds DSID and DSSI (NALL 2: national attributes in UCS-2), and DSPM for a base.
    pub(crate) fn header(f: &mut FileBuilder, updn: u32, edtn: &str, isdt: &str) {
        let dsid = FieldData::new()
            .b11(10)
            .b14(1)
            .b11(if updn == 0 { 1 } else { 2 })
            .b11(5)
            .text(&format!("TEST.{updn:03}"))
            .text(edtn)
            .text(&updn.to_string())
            .fixed(isdt)
            .fixed(isdt)
            .fixed("03.1")
            .b11(1)
            .text("2.0")
            .text("")
            .b11(2)
            .b12(550)
            .text("")
            .end();
        let dssi = FieldData::new()
            .b11(2)
            .b11(1)
            .b11(2)
            .b14(0)
            .b14(0)
            .b14(2)
            .b14(0)
            .b14(2)
            .b14(0)
            .b14(0)
            .b14(0)
            .end();
        f.record(&[
            ("0001", FieldData::new().b12(1).end()),
            ("DSID", dsid),
            ("DSSI", dssi),
        ]);
        if updn == 0 {
            let dspm = FieldData::new()
                .b11(20)
                .b14(1)
                .b11(2)
                .b11(17)
                .b11(23)
                .b14(12000)
                .b11(1)
                .b11(1)
                .b11(1)
                .b11(1)
                .b14(10_000_000)
                .b14(10)
                .text("")
                .end();
            f.record(&[("0001", FieldData::new().b12(2).end()), ("DSPM", dspm)]);
        }
    }

    fn node(f: &mut FileBuilder, rcid: u32, rver: u16, ruin: u8, lonlat: Option<(f64, f64)>) {
        let mut fields = vec![
            ("0001", FieldData::new().b12(3).end()),
            (
                "VRID",
                FieldData::new()
                    .b11(RCNM_ISOLATED_NODE)
                    .b14(rcid)
                    .b12(rver)
                    .b11(ruin)
                    .end(),
            ),
        ];
        if let Some((lon, lat)) = lonlat {
            fields.push((
                "SG2D",
                FieldData::new()
                    .b24((lat * 1e7) as i32)
                    .b24((lon * 1e7) as i32)
                    .end(),
            ));
        }
        f.record(&fields);
    }

    /// A point feature (OBJL 159, wreck) on node `node`, with attributes.
    fn wreck(
        f: &mut FileBuilder,
        rcid: u32,
        rver: u16,
        ruin: u8,
        node: Option<u32>,
        attf: &[(u16, &str)],
        natf: &[(u16, &str)],
    ) {
        let mut fields = vec![
            ("0001", FieldData::new().b12(4).end()),
            (
                "FRID",
                FieldData::new()
                    .b11(100)
                    .b14(rcid)
                    .b11(1)
                    .b11(2)
                    .b12(159)
                    .b12(rver)
                    .b11(ruin)
                    .end(),
            ),
            (
                "FOID",
                FieldData::new().b12(550).b14(1000 + rcid).b12(1).end(),
            ),
        ];
        if !attf.is_empty() {
            let mut a = FieldData::new();
            for (c, v) in attf {
                a = a.b12(*c).text(v);
            }
            fields.push(("ATTF", a.end()));
        }
        if !natf.is_empty() {
            let mut a = FieldData::new();
            for (c, v) in natf {
                a = a.b12(*c).text_ucs2(v);
            }
            fields.push(("NATF", a.bytes(&[0x1E, 0]).into_bytes()));
        }
        if let Some(n) = node {
            fields.push((
                "FSPT",
                FieldData::new()
                    .name(RCNM_ISOLATED_NODE, n)
                    .b11(255)
                    .b11(255)
                    .b11(255)
                    .end(),
            ));
        }
        f.record(&fields);
    }

    fn base() -> Vec<u8> {
        let mut f = s57_file();
        header(&mut f, 0, "2", "20250101");
        node(&mut f, 1, 1, 1, Some((-76.5, 38.5)));
        node(&mut f, 2, 1, 1, Some((-76.4, 38.6)));
        wreck(
            &mut f,
            10,
            1,
            1,
            Some(1),
            &[(179, "4.5"), (71, "2"), (116, "Old")],
            &[(301, "Épave Ἀ")],
        );
        wreck(&mut f, 11, 1, 1, Some(2), &[(179, "x")], &[]);
        f.build()
    }

    fn chart(updates: &[(&str, Vec<u8>)]) -> crate::Chart {
        let refs: Vec<(&std::path::Path, &[u8])> = updates
            .iter()
            .map(|(n, b)| (std::path::Path::new(*n), b.as_slice()))
            .collect();
        crate::decode_cell(std::path::Path::new("TEST.000"), &base(), &refs).unwrap()
    }

    fn errors(c: &crate::Chart) -> Vec<String> {
        c.problems
            .iter()
            .filter(|p| p.severity == Severity::Error)
            .map(|p| p.to_string())
            .collect()
    }

    #[test]
    fn builder_cell_decodes_with_typed_and_wide_attributes() {
        let c = chart(&[]);
        assert_eq!(c.features.len(), 2);
        let f = &c.features[0];
        assert_eq!(f.attr_f64(crate::AttributeCode::VALSOU), Some(4.5));
        assert_eq!(
            f.attribute(crate::AttributeCode::CATWRK).unwrap().value,
            crate::AttrValue::Enum(2)
        );
        let n = f.attribute(crate::AttributeCode::NOBJNM).unwrap();
        assert!(n.national);
        assert_eq!(n.raw, "Épave Ἀ");
        assert_eq!(
            f.geometry,
            crate::Geometry::Point(crate::LonLat::new(-76.5, 38.5))
        );
        // VALSOU "x" is kept as text with a warning naming the feature and field.
        let g = &c.features[1];
        assert_eq!(
            g.attribute(crate::AttributeCode::VALSOU).unwrap().value,
            crate::AttrValue::Text("x".into())
        );
        let w: Vec<_> = c.problems.iter().map(|p| p.to_string()).collect();
        assert_eq!(w, vec!["TEST.000, feature RCID 11, field ATTF: attribute VALSOU value \"x\" is not a number; it is kept as text"]);
        assert_eq!(
            c.cells[0].bbox,
            Some(crate::BBox::new(-76.5, 38.5, -76.4, 38.6))
        );
    }

    #[test]
    fn good_update_inserts_deletes_and_modifies() {
        let mut u = s57_file();
        header(&mut u, 1, "2", "20250201");
        node(&mut u, 3, 1, 1, Some((-76.3, 38.7)));
        wreck(&mut u, 12, 1, 1, Some(3), &[(179, "9")], &[]);
        wreck(&mut u, 11, 2, 2, None, &[], &[]);
        wreck(
            &mut u,
            10,
            2,
            3,
            None,
            &[(179, "3.25"), (116, DELETE_MARKER), (187, "3")],
            &[],
        );
        let c = chart(&[("TEST.001", u.build())]);
        assert!(errors(&c).is_empty(), "{:?}", errors(&c));
        assert_eq!(
            c.features.iter().map(|f| f.rcid).collect::<Vec<_>>(),
            vec![10, 12]
        );
        let f = &c.features[0];
        assert_eq!(f.rver, 2);
        let codes: Vec<_> = f
            .attributes
            .iter()
            .map(|a| (a.code.0, a.raw.as_str()))
            .collect();
        assert_eq!(
            codes,
            vec![(179, "3.25"), (71, "2"), (187, "3"), (301, "Épave Ἀ")]
        );
        assert_eq!(
            c.features[1].geometry,
            crate::Geometry::Point(crate::LonLat::new(-76.3, 38.7))
        );
        assert_eq!(
            (c.cells[0].update, c.cells[0].update_date.as_str()),
            (1, "20250201")
        );
    }

    #[test]
    fn broken_updates_are_reported_not_merged() {
        let mut u = s57_file();
        header(&mut u, 1, "2", "20250201");
        wreck(&mut u, 10, 1, 1, Some(1), &[], &[]); // insert of an existing feature
        wreck(&mut u, 99, 2, 2, None, &[], &[]); // delete of a missing feature
        wreck(&mut u, 11, 5, 3, None, &[(179, "1")], &[]); // wrong RVER
        node(&mut u, 1, 2, 3, Some((0.0, 0.0))); // SG2D without SGCC
        wreck(&mut u, 10, 2, 3, None, &[(116, "Kept")], &[]); // a good one still applies
        let c = chart(&[("TEST.001", u.build())]);
        let e = errors(&c);
        assert_eq!(e.len(), 4, "{e:#?}");
        assert!(
            e[0].starts_with("TEST.001, vector isolated node RCID 1, field SGCC:"),
            "{}",
            e[0]
        );
        assert!(
            e[1].starts_with(
                "TEST.001, feature RCID 10, field FRID: inserts a feature that already exists"
            ),
            "{}",
            e[1]
        );
        assert!(
            e[2].starts_with(
                "TEST.001, feature RCID 99, field FRID: deletes a feature that does not exist"
            ),
            "{}",
            e[2]
        );
        assert!(
            e[3].starts_with("TEST.001, feature RCID 11, field RVER: record version is 5"),
            "{}",
            e[3]
        );
        assert_eq!(
            c.features[0]
                .attribute(crate::AttributeCode::OBJNAM)
                .unwrap()
                .raw,
            "Kept"
        );
        assert_eq!(c.features[1].attr_f64(crate::AttributeCode::VALSOU), None);
        assert_eq!(c.features[1].rver, 1);
    }

    #[test]
    fn chain_gaps_and_mismatches_stop_the_file() {
        let upd = |updn, edtn| {
            let mut u = s57_file();
            header(&mut u, updn, edtn, "20250301");
            wreck(&mut u, 10, 2, 3, None, &[(116, "Changed")], &[]);
            u.build()
        };
        // Wrong edition: the file is not applied.
        let c = chart(&[("TEST.001", upd(1, "3"))]);
        assert_eq!(errors(&c).len(), 1);
        assert!(errors(&c)[0].contains("field EDTN"), "{:?}", errors(&c));
        assert_eq!(c.cells[0].update, 0);
        // UPDN 2 in .001: not the next of the chain.
        let c = chart(&[("TEST.001", upd(2, "2"))]);
        assert!(errors(&c)[0].contains("field UPDN"), "{:?}", errors(&c));
        assert!(c.cells[0].updates.is_empty());
        // .002 missing: .003 is not applied.
        let c = chart(&[("TEST.001", upd(1, "2")), ("TEST.003", upd(3, "2"))]);
        assert_eq!(c.cells[0].update, 1);
        assert!(
            errors(&c)[0].contains("update 2 is missing"),
            "{:?}",
            errors(&c)
        );
        // A garbage update file is reported with its decoding error.
        let c = chart(&[("TEST.001", b"not ISO 8211".to_vec())]);
        assert!(
            errors(&c)[0].starts_with("TEST.001: the update file cannot be decoded"),
            "{:?}",
            errors(&c)
        );
    }

    fn records(updates: &[(&str, Vec<u8>)]) -> (crate::DecodedCell, Vec<Problem>) {
        let refs: Vec<(&std::path::Path, &[u8])> = updates
            .iter()
            .map(|(n, b)| (std::path::Path::new(*n), b.as_slice()))
            .collect();
        let mut problems = Vec::new();
        let cell = crate::decode_records(
            std::path::Path::new("TEST.000"),
            &base(),
            &refs,
            &mut problems,
        )
        .unwrap();
        (cell, problems)
    }

    #[test]
    fn edition_zero_cancels_the_cell_and_later_updates_are_not_applied() {
        let renamed = |updn| {
            let mut u = s57_file();
            header(&mut u, updn, "2", "20250201");
            wreck(&mut u, 10, 2, 3, None, &[(116, "Renamed")], &[]);
            u.build()
        };
        let mut cancel = s57_file();
        header(&mut cancel, 2, "0", "20250301");
        let cancel = cancel.build();
        let (cell, problems) = records(&[
            ("TEST.001", renamed(1)),
            ("TEST.002", cancel.clone()),
            ("TEST.003", renamed(3)),
        ]);
        assert_eq!(
            cell.cancelled,
            Some(Cancellation {
                file: "TEST.002".into(),
                update: 2,
                issue_date: "20250301".into(),
            })
        );
        // The records as update 1 left them; the cancellation is not an applied update.
        assert_eq!(cell.updates, [std::path::PathBuf::from("TEST.001")]);
        assert_eq!(cell.update_date, "20250201");
        assert_eq!(cell.records.features.len(), 2);
        let shown: Vec<String> = problems.iter().map(|p| p.to_string()).collect();
        assert_eq!(
            shown,
            [
                "TEST.002, DSID, field EDTN: the cell TEST is cancelled by this update (EDTN 0, issued 2025-03-01): its data is withdrawn and an ECDIS deletes it",
                "TEST.003: the cell was cancelled by update 2 (TEST.002), so this later update is not applied",
            ]
        );
        assert_eq!(
            problems.iter().map(|p| p.severity).collect::<Vec<_>>(),
            [Severity::Warning, Severity::Error]
        );
        // The chart keeps the cell's features, with the same problems.
        let c = chart(&[("TEST.001", renamed(1)), ("TEST.002", cancel)]);
        assert_eq!(c.features.len(), 2);
        assert_eq!(c.cells[0].update, 1);
        assert!(errors(&c).is_empty(), "{:?}", errors(&c));
        // Without an issue date, the message says so.
        let mut undated = s57_file();
        header(&mut undated, 1, " 0 ", "        ");
        let (cell, problems) = records(&[("TEST.001", undated.build())]);
        assert_eq!(cell.cancelled.unwrap().issue_date, "");
        assert!(problems[0].message.contains("(EDTN 0, no issue date)"));
    }

    #[test]
    fn a_cancellation_carrying_records_is_an_error_and_its_records_are_not_applied() {
        let mut u = s57_file();
        header(&mut u, 1, "0", "20250301");
        node(&mut u, 3, 1, 1, Some((-76.3, 38.7)));
        wreck(&mut u, 12, 1, 1, Some(3), &[(179, "9")], &[]);
        let (cell, problems) = records(&[("TEST.001", u.build())]);
        assert_eq!(cell.cancelled.map(|c| c.update), Some(1));
        assert_eq!(cell.records.features.len(), 2);
        assert!(!cell.records.vectors.contains_key(&(RCNM_ISOLATED_NODE, 3)));
        assert_eq!(problems.len(), 1, "{problems:?}");
        let p = &problems[0];
        assert_eq!(
            (p.severity, p.record, p.field),
            (
                Severity::Error,
                Some(RecordRef::Dsid),
                Some(FieldTag(*b"EDTN"))
            )
        );
        assert!(
            p.message
                .contains("the cell TEST is cancelled by this update")
                && p.message.contains("1 vector and 1 feature record(s)"),
            "{p}"
        );
    }

    fn ctl(ui: u8, ix: usize, n: usize) -> Control {
        Control { ui, ix, n }
    }

    #[test]
    fn indexed_edits_follow_the_standard() {
        let mut l = vec![1, 2, 3, 4];
        edit_list(&mut l, ctl(1, 1, 2), &[8, 9], FieldTag(*b"FSPC")).unwrap();
        assert_eq!(l, [8, 9, 1, 2, 3, 4]);
        edit_list(&mut l, ctl(1, 7, 1), &[5], FieldTag(*b"FSPC")).unwrap();
        assert_eq!(l, [8, 9, 1, 2, 3, 4, 5]);
        edit_list(&mut l, ctl(2, 2, 3), &[], FieldTag(*b"FSPC")).unwrap();
        assert_eq!(l, [8, 3, 4, 5]);
        edit_list(&mut l, ctl(3, 4, 1), &[7], FieldTag(*b"FSPC")).unwrap();
        assert_eq!(l, [8, 3, 4, 7]);
        for bad in [
            ctl(2, 4, 2),
            ctl(3, 0, 1),
            ctl(1, 6, 1),
            ctl(9, 1, 1),
            ctl(2, usize::MAX, 2),
        ] {
            let before = l.clone();
            assert!(
                edit_list(&mut l, bad, &[1], FieldTag(*b"FSPC")).is_err(),
                "{bad:?}"
            );
            assert_eq!(l, before);
        }
        assert!(edit_list(&mut l, ctl(1, 1, 2), &[1], FieldTag(*b"FSPC")).is_err());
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
            FieldTag(*b"ATTF"),
        )
        .unwrap();
        assert_eq!(a, vec![(116, "New".to_owned()), (133, "22000".to_owned())]);
        assert!(edit_attributes(&mut a, &[(1, DELETE_MARKER.into())], FieldTag(*b"ATTF")).is_err());
    }
}
