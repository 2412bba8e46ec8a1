//! ISO 8211 records → S-57 records: DSID/DSSI, DSPM, vector records (VRID, ATTV, VRPC, VRPT,
//! SGCC, SG2D, SG3D) and feature records (FRID, FOID, ATTF, NATF, FFPC, FFPT, FSPC, FSPT).
//!
//! A base file and an update file decode alike into a [`DecodedFile`]: records in file order
//! with their update instruction (RUIN) and update controls, which `update.rs` applies.

use std::path::Path;

use crate::error::{Error, FieldTag, FormatErrorKind, RecordRef, Result};
use crate::iso8211::{
    Field, FieldDesc, Format, Reader, Record, Value, FIELD_TERMINATOR, UNIT_TERMINATOR,
};
use crate::model::Problem;
use crate::records::{
    DatasetId, DatasetParams, FeaturePointer, FeatureRecord, SpatialPointer, VectorKey,
    VectorPointer, VectorRecord,
};
use crate::text::{self, LexicalLevel};

/// An update control field (VRPC, SGCC, FFPC, FSPC): instruction, 1-based index, count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Control {
    /// Update instruction: 1 insert, 2 delete, 3 modify.
    pub ui: u8,
    /// 1-based index of the first element concerned (insert: before it).
    pub ix: usize,
    /// Number of elements concerned.
    pub n: usize,
}

/// A vector record as found in a file, with its update instruction and controls.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DecodedVector {
    pub record: VectorRecord,
    /// Record update instruction (RUIN): 1 insert, 2 delete, 3 modify.
    pub ruin: u8,
    pub vrpc: Option<Control>,
    pub sgcc: Option<Control>,
    pub has_attv: bool,
    pub has_vrpt: bool,
    pub has_sg2d: bool,
    pub has_sg3d: bool,
}

impl DecodedVector {
    /// A vector record from its VRID, before any of its other fields are read.
    fn new(record: VectorRecord, ruin: u8) -> Self {
        Self {
            record,
            ruin,
            vrpc: None,
            sgcc: None,
            has_attv: false,
            has_vrpt: false,
            has_sg2d: false,
            has_sg3d: false,
        }
    }
}

/// A feature record as found in a file, with its update instruction and controls.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DecodedFeature {
    pub record: FeatureRecord,
    /// Record update instruction (RUIN): 1 insert, 2 delete, 3 modify.
    pub ruin: u8,
    pub ffpc: Option<Control>,
    pub fspc: Option<Control>,
    pub has_attf: bool,
    pub has_natf: bool,
}

impl DecodedFeature {
    /// A feature record from its FRID, before any of its other fields are read.
    fn new(record: FeatureRecord, ruin: u8) -> Self {
        Self {
            record,
            ruin,
            ffpc: None,
            fspc: None,
            has_attf: false,
            has_natf: false,
        }
    }
}

/// Every record of one file.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct DecodedFile {
    pub dsid: DatasetId,
    pub dspm: Option<DatasetParams>,
    pub vectors: Vec<DecodedVector>,
    pub features: Vec<DecodedFeature>,
}

/// `b11`, `b12`, `b14`: unsigned little-endian integers of 1, 2 and 4 bytes.
const B11: Format = Format::Binary { kind: 1, width: 1 };
const B12: Format = Format::Binary { kind: 1, width: 2 };
const B14: Format = Format::Binary { kind: 1, width: 4 };
/// `B(40)`: a record name (RCNM + RCID).
const B40: Format = Format::Bits(5);

/// The S-57 layouts of the hottest fields (S-57 Part 3, 7.7), checked once per file against
/// the DDR. A field whose DDR says exactly this is read directly from its bytes; any other
/// description goes through the label-driven reader, with the same results.
#[derive(Debug, Default)]
struct Layouts {
    /// VRID `RCNM!RCID!RVER!RUIN` `(b11,b14,b12,b11)`.
    vrid: bool,
    /// FRID `RCNM!RCID!PRIM!GRUP!OBJL!RVER!RUIN` `(b11,b14,2b11,2b12,b11)`.
    frid: bool,
    /// FOID `AGEN!FIDN!FIDS` `(b12,b14,b12)`.
    foid: bool,
    /// ATTF `*ATTL!ATVL` `(b12,A)`.
    attf: bool,
    /// NATF `*ATTL!ATVL` `(b12,A)`.
    natf: bool,
    /// ATTV `*ATTL!ATVL` `(b12,A)`.
    attv: bool,
    /// VRPT `*NAME!ORNT!USAG!TOPI!MASK` `(B(40),4b11)`.
    vrpt: bool,
    /// FSPT `*NAME!ORNT!USAG!MASK` `(B(40),3b11)`.
    fspt: bool,
}

impl Layouts {
    fn of(reader: &Reader<'_>) -> Self {
        let is = |tag: &[u8], repeat: Option<usize>, subs: &[(&str, Format)]| {
            reader
                .field_desc(tag)
                .is_some_and(|d| has_layout(d, repeat, subs))
        };
        let attr = [("ATTL", B12), ("ATVL", Format::Char(None))];
        Layouts {
            vrid: is(
                b"VRID",
                None,
                &[("RCNM", B11), ("RCID", B14), ("RVER", B12), ("RUIN", B11)],
            ),
            frid: is(
                b"FRID",
                None,
                &[
                    ("RCNM", B11),
                    ("RCID", B14),
                    ("PRIM", B11),
                    ("GRUP", B11),
                    ("OBJL", B12),
                    ("RVER", B12),
                    ("RUIN", B11),
                ],
            ),
            foid: is(
                b"FOID",
                None,
                &[("AGEN", B12), ("FIDN", B14), ("FIDS", B12)],
            ),
            attf: is(b"ATTF", Some(0), &attr),
            natf: is(b"NATF", Some(0), &attr),
            attv: is(b"ATTV", Some(0), &attr),
            vrpt: is(
                b"VRPT",
                Some(0),
                &[
                    ("NAME", B40),
                    ("ORNT", B11),
                    ("USAG", B11),
                    ("TOPI", B11),
                    ("MASK", B11),
                ],
            ),
            fspt: is(
                b"FSPT",
                Some(0),
                &[("NAME", B40), ("ORNT", B11), ("USAG", B11), ("MASK", B11)],
            ),
        }
    }
}

/// True when `desc` has exactly the subfields `subs` (labels and formats, in order) and its
/// repeated set starts at `repeat`.
fn has_layout(desc: &FieldDesc<'_>, repeat: Option<usize>, subs: &[(&str, Format)]) -> bool {
    desc.repeat_start() == repeat
        && desc.subfields().len() == subs.len()
        && desc
            .subfields()
            .iter()
            .zip(subs)
            .all(|(s, (label, format))| s.label() == label.as_bytes() && s.format() == *format)
}

/// The first `N` bytes of a fixed-layout field, or `None` when it is shorter (the
/// label-driven reader then reports exactly where it ends).
fn prefix<const N: usize>(field: &Field<'_, '_>) -> Option<[u8; N]> {
    field.data().get(..N)?.try_into().ok()
}

fn le16(b: [u8; 2]) -> u16 {
    u16::from_le_bytes(b)
}

fn le32(b: [u8; 4]) -> u32 {
    u32::from_le_bytes(b)
}

/// The end-of-data error of a repeated group of `width` bytes cut short at `pos`.
#[cold]
fn short_group(field: &Field<'_, '_>, pos: usize, width: usize) -> Error {
    Error::format(
        field.offset() + pos,
        FormatErrorKind::UnexpectedEof {
            needed: width,
            available: field.data().len().saturating_sub(pos),
        },
    )
    .with_field(FieldTag::new(field.tag()))
}

/// Fixed-width repeated groups of a field, or the error the label-driven reader gives for
/// a trailing partial group.
fn groups_of<'a, const W: usize>(
    field: &Field<'_, 'a>,
) -> Result<impl ExactSizeIterator<Item = [u8; W]> + 'a> {
    let data = field.data();
    let chunks = data.chunks_exact(W);
    if chunks.remainder().is_empty() {
        // `chunks_exact` yields exactly W bytes, so the conversion always succeeds.
        Ok(chunks.map(|c| <[u8; W]>::try_from(c).unwrap_or([0; W])))
    } else {
        Err(short_group(field, data.len() - chunks.remainder().len(), W))
    }
}

/// [`attributes`] for the layout `*ATTL!ATVL` `(b12,A)`, reading the bytes directly: a
/// 2-byte code, then text up to its unit (or field) terminator, or to the end of the data.
fn attributes_fast(
    field: &Field<'_, '_>,
    level: LexicalLevel,
    out: &mut Vec<(u16, String)>,
) -> Result<()> {
    let field = field.with_wide_text(level.is_wide());
    let data = field.data();
    let mut pos = 0;
    while pos < data.len() {
        let Some(&[lo, hi]) = data.get(pos..pos + 2) else {
            return Err(short_group(&field, pos, 2));
        };
        let rest = data.get(pos + 2..).unwrap_or_default();
        let (len, used) = if level.is_wide() {
            let mut i = 0;
            loop {
                match (rest.get(i), rest.get(i + 1)) {
                    (Some(&(UNIT_TERMINATOR | FIELD_TERMINATOR)), Some(&0)) => break (i, i + 2),
                    (Some(_), Some(_)) => i += 2,
                    _ => break (rest.len(), rest.len()),
                }
            }
        } else {
            match rest
                .iter()
                .position(|&b| b == UNIT_TERMINATOR || b == FIELD_TERMINATOR)
            {
                Some(i) => (i, i + 1),
                None => (rest.len(), rest.len()),
            }
        };
        let value = rest.get(..len).unwrap_or_default();
        out.push((u16::from_le_bytes([lo, hi]), text::decode(value, level)));
        pos += 2 + used;
    }
    Ok(())
}

fn missing(field: &Field<'_, '_>, what: &'static str) -> Error {
    Error::format(field.offset(), FormatErrorKind::MissingField(what))
        .with_field(FieldTag::new(field.tag()))
}

/// Reads subfield `label` of `field` (first occurrence) as an unsigned number; 0 when the
/// DDR does not describe it, an error when it is present but not a number.
fn uint(field: &Field<'_, '_>, label: &'static str) -> Result<u64> {
    match field.get(label)? {
        None => Ok(0),
        Some(Value::Text(t) | Value::Number(t)) if t.iter().all(|&b| b == b' ') => Ok(0),
        Some(v) => v.as_u64().ok_or_else(|| {
            Error::format(field.offset(), FormatErrorKind::BadValue(label))
                .with_field(FieldTag::new(field.tag()))
        }),
    }
}

fn uint_at(group_value: Option<Value<'_>>, default: u64) -> u64 {
    group_value.and_then(|v| v.as_u64()).unwrap_or(default)
}

fn u8_of(v: u64) -> u8 {
    u8::try_from(v).unwrap_or(u8::MAX)
}

fn u16_of(v: u64) -> u16 {
    u16::try_from(v).unwrap_or(u16::MAX)
}

fn u32_of(v: u64) -> u32 {
    u32::try_from(v).unwrap_or(u32::MAX)
}

/// ASCII text of subfield `label` (level 0, lenient).
fn string(field: &Field<'_, '_>, label: &'static str) -> Result<String> {
    Ok(field
        .get(label)?
        .map(|v| text::decode(v.as_bytes(), LexicalLevel::Ascii))
        .unwrap_or_default())
}

/// A `B(40)` record name: RCNM and RCID.
fn name(v: Option<Value<'_>>, field: &Field<'_, '_>) -> Result<VectorKey> {
    match v.map(|v| v.as_bytes()) {
        Some(&[rcnm, a, b, c, d]) => Ok((rcnm, u32::from_le_bytes([a, b, c, d]))),
        _ => Err(Error::format(
            field.offset(),
            FormatErrorKind::BadValue("NAME is not 5 bytes"),
        )
        .with_field(FieldTag::new(field.tag()))),
    }
}

fn control(
    field: &Field<'_, '_>,
    ui: &'static str,
    ix: &'static str,
    n: &'static str,
) -> Result<Control> {
    Ok(Control {
        ui: u8_of(uint(field, ui)?),
        ix: usize::try_from(uint(field, ix)?).unwrap_or(usize::MAX),
        n: usize::try_from(uint(field, n)?).unwrap_or(usize::MAX),
    })
}

fn attributes(
    field: &Field<'_, '_>,
    level: LexicalLevel,
    out: &mut Vec<(u16, String)>,
) -> Result<()> {
    let field = field.with_wide_text(level.is_wide());
    let (Some(attl), Some(atvl)) = (field.desc().index_of("ATTL"), field.desc().index_of("ATVL"))
    else {
        return Err(missing(&field, "ATTL/ATVL subfields"));
    };
    for g in field.groups() {
        let g = g?;
        let code = u16_of(uint_at(g.value(attl)?, 0));
        let value = g
            .value(atvl)?
            .map(|v| text::decode(v.as_bytes(), level))
            .unwrap_or_default();
        out.push((code, value));
    }
    Ok(())
}

/// Reads coordinates of `dims` signed 32-bit integers per group (SG2D: 2, SG3D: 3).
fn coords<const N: usize>(field: &Field<'_, '_>, out: &mut Vec<[i32; N]>) -> Result<()> {
    let desc = field.desc();
    let fast = desc.repeat_start() == Some(0)
        && desc.group_width() == Some(4 * N)
        && desc.subfields().len() == N
        && desc
            .subfields()
            .iter()
            .all(|s| s.format() == crate::iso8211::Format::Binary { kind: 2, width: 4 });
    if fast {
        let data = field.data();
        let chunks = data.chunks_exact(4 * N);
        if !chunks.remainder().is_empty() {
            let pos = data.len() - chunks.remainder().len();
            return Err(short_group(field, pos, 4 * N));
        }
        out.reserve(data.len() / (4 * N));
        for c in chunks {
            let mut v = [0i32; N];
            for (k, slot) in v.iter_mut().enumerate() {
                let b = c.get(4 * k..4 * k + 4).unwrap_or(&[0; 4]);
                *slot = i32::from_le_bytes([b[0], b[1], b[2], b[3]]);
            }
            out.push(v);
        }
        return Ok(());
    }
    // Any other layout the DDR may describe: by label.
    const LABELS: [&str; 3] = ["YCOO", "XCOO", "VE3D"];
    let mut idx = [0usize; N];
    for (k, slot) in idx.iter_mut().enumerate() {
        *slot = desc
            .index_of(LABELS[k])
            .ok_or_else(|| missing(field, "YCOO/XCOO/VE3D"))?;
    }
    for g in field.groups() {
        let g = g?;
        let mut v = [0i32; N];
        for (k, slot) in v.iter_mut().enumerate() {
            let n = g.value(idx[k])?.and_then(|v| v.as_i64()).unwrap_or(0);
            *slot = i32::try_from(n).map_err(|_| {
                Error::format(
                    field.offset() + g.position(),
                    FormatErrorKind::BadValue("coordinate out of range"),
                )
                .with_field(FieldTag::new(field.tag()))
            })?;
        }
        out.push(v);
    }
    Ok(())
}

/// Pointer groups `*NAME!…` read by label: the record name, then the one-byte subfields
/// `labels` in order, each 255 when the DDR does not describe it or the group leaves it empty.
fn pointers<const K: usize, T>(
    field: &Field<'_, '_>,
    labels: [&str; K],
    make: impl Fn(VectorKey, [u8; K]) -> T,
    out: &mut Vec<T>,
) -> Result<()> {
    let d = field.desc();
    let name_i = d
        .index_of("NAME")
        .ok_or_else(|| missing(field, "NAME subfield"))?;
    let idx = labels.map(|l| d.index_of(l));
    for g in field.groups() {
        let g = g?;
        let target = name(g.value(name_i)?, field)?;
        let mut bytes = [255; K];
        for (slot, ix) in bytes.iter_mut().zip(idx) {
            if let Some(ix) = ix {
                *slot = u8_of(uint_at(g.value(ix)?, 255));
            }
        }
        out.push(make(target, bytes));
    }
    Ok(())
}

/// VRPT `*NAME!ORNT!USAG!TOPI!MASK`: from its bytes when `fast` (the S-57 layout), else by label.
fn vector_pointers(field: &Field<'_, '_>, fast: bool, out: &mut Vec<VectorPointer>) -> Result<()> {
    let make = |target, [ornt, usag, topi, mask]: [u8; 4]| VectorPointer {
        target,
        ornt,
        usag,
        topi,
        mask,
    };
    if !fast {
        return pointers(field, ["ORNT", "USAG", "TOPI", "MASK"], make, out);
    }
    let groups = groups_of::<9>(field)?;
    out.reserve(groups.len());
    out.extend(
        groups.map(|[rcnm, i0, i1, i2, i3, ornt, usag, topi, mask]| {
            make((rcnm, le32([i0, i1, i2, i3])), [ornt, usag, topi, mask])
        }),
    );
    Ok(())
}

/// FSPT `*NAME!ORNT!USAG!MASK`: from its bytes when `fast` (the S-57 layout), else by label.
fn spatial_pointers(
    field: &Field<'_, '_>,
    fast: bool,
    out: &mut Vec<SpatialPointer>,
) -> Result<()> {
    let make = |target, [ornt, usag, mask]: [u8; 3]| SpatialPointer {
        target,
        ornt,
        usag,
        mask,
    };
    if !fast {
        return pointers(field, ["ORNT", "USAG", "MASK"], make, out);
    }
    let groups = groups_of::<8>(field)?;
    out.reserve(groups.len());
    out.extend(groups.map(|[rcnm, i0, i1, i2, i3, ornt, usag, mask]| {
        make((rcnm, le32([i0, i1, i2, i3])), [ornt, usag, mask])
    }));
    Ok(())
}

fn feature_pointers(field: &Field<'_, '_>, out: &mut Vec<FeaturePointer>) -> Result<()> {
    let d = field.desc();
    let lnam = d
        .index_of("LNAM")
        .ok_or_else(|| missing(field, "LNAM subfield"))?;
    let (rind, comt) = (d.index_of("RIND"), d.index_of("COMT"));
    for g in field.groups() {
        let g = g?;
        let Some(&[a0, a1, f0, f1, f2, f3, s0, s1]) = g.value(lnam)?.map(|v| v.as_bytes()) else {
            return Err(Error::format(
                field.offset() + g.position(),
                FormatErrorKind::BadValue("LNAM is not 8 bytes"),
            )
            .with_field(FieldTag::new(field.tag())));
        };
        let rind = match rind {
            Some(i) => u8_of(uint_at(g.value(i)?, 255)),
            None => 255,
        };
        let comt = match comt {
            Some(i) => g
                .value(i)?
                .map(|v| text::decode(v.as_bytes(), LexicalLevel::Ascii))
                .unwrap_or_default(),
            None => String::new(),
        };
        out.push(FeaturePointer {
            agen: u16::from_le_bytes([a0, a1]),
            fidn: u32::from_le_bytes([f0, f1, f2, f3]),
            fids: u16::from_le_bytes([s0, s1]),
            rind,
            comt,
        });
    }
    Ok(())
}

enum Kind {
    None,
    Dataset,
    Params(DatasetParams),
    Vector(DecodedVector),
    Feature(DecodedFeature),
}

struct Levels {
    attf: LexicalLevel,
    natf: LexicalLevel,
    layouts: Layouts,
}

fn record(
    rec: &Record<'_, '_>,
    file: &mut DecodedFile,
    levels: &mut Levels,
    skipped: &mut Vec<FieldTag>,
) -> Result<Kind> {
    let mut kind = Kind::None;
    for field in rec.fields() {
        match one_field(&field, &mut kind, file, levels) {
            Ok(true) => {}
            Ok(false) => skipped.push(FieldTag::new(field.tag())),
            Err(e) => {
                return Err(match rcid_of(&kind) {
                    Some(r) => e.with_rcid(r),
                    None => e,
                })
            }
        }
    }
    Ok(kind)
}

/// Decodes one field into the record being built, routing it by the kind of record it
/// belongs to; `Ok(false)` when S-57 does not allow the field where it stands (it is then
/// left out, and the record kept). A record identifier field (DSID/DSSI/DSPM, VRID, FRID)
/// is read wherever it stands; any other field only within a vector or feature record.
fn one_field(
    field: &Field<'_, '_>,
    kind: &mut Kind,
    file: &mut DecodedFile,
    levels: &mut Levels,
) -> Result<bool> {
    match (field.tag(), kind) {
        (b"0001", _) => {}
        (b"DSID" | b"DSSI" | b"DSPM", kind) => dataset_field(field, kind, file, levels)?,
        (b"VRID", kind) => *kind = Kind::Vector(vrid(field, &levels.layouts)?),
        (b"FRID", kind) => *kind = Kind::Feature(frid(field, &levels.layouts)?),
        (_, Kind::Vector(v)) => return vector_field(field, v, &levels.layouts),
        (_, Kind::Feature(f)) => return feature_field(field, f, levels),
        _ => return Ok(false),
    }
    Ok(true)
}

/// A data set record field: DSID or DSSI (into the file's [`DatasetId`]) or DSPM.
fn dataset_field(
    field: &Field<'_, '_>,
    kind: &mut Kind,
    file: &mut DecodedFile,
    levels: &mut Levels,
) -> Result<()> {
    *kind = match field.tag() {
        b"DSID" => dsid(field, &mut file.dsid).map(|()| Kind::Dataset)?,
        b"DSSI" => dssi(field, &mut file.dsid, levels).map(|()| Kind::Dataset)?,
        _ => Kind::Params(dspm(field)?),
    };
    Ok(())
}

/// DSID, the data set identification field.
fn dsid(field: &Field<'_, '_>, d: &mut DatasetId) -> Result<()> {
    d.rcid = u32_of(uint(field, "RCID")?);
    d.expp = u8_of(uint(field, "EXPP")?);
    d.intu = u8_of(uint(field, "INTU")?);
    d.dsnm = string(field, "DSNM")?;
    d.edtn = string(field, "EDTN")?;
    d.updn = string(field, "UPDN")?;
    d.uadt = string(field, "UADT")?;
    d.isdt = string(field, "ISDT")?;
    d.sted = string(field, "STED")?;
    d.prsp = u8_of(uint(field, "PRSP")?);
    d.agen = u16_of(uint(field, "AGEN")?);
    d.comt = string(field, "COMT")?;
    Ok(())
}

/// DSSI, the data set structure information field; its lexical levels (AALL, NALL) are
/// those of the file's ATTF and NATF text from here on.
fn dssi(field: &Field<'_, '_>, d: &mut DatasetId, levels: &mut Levels) -> Result<()> {
    d.dstr = u8_of(uint(field, "DSTR")?);
    d.aall = u8_of(uint(field, "AALL")?);
    d.nall = u8_of(uint(field, "NALL")?);
    d.nomr = u32_of(uint(field, "NOMR")?);
    d.nocr = u32_of(uint(field, "NOCR")?);
    d.nogr = u32_of(uint(field, "NOGR")?);
    d.nolr = u32_of(uint(field, "NOLR")?);
    d.noin = u32_of(uint(field, "NOIN")?);
    d.nocn = u32_of(uint(field, "NOCN")?);
    d.noed = u32_of(uint(field, "NOED")?);
    d.nofa = u32_of(uint(field, "NOFA")?);
    levels.attf = LexicalLevel::from_code(d.aall);
    levels.natf = LexicalLevel::from_code(d.nall);
    Ok(())
}

/// DSPM, the data set parameter field; COMF and SOMF of 0 (or absent) keep their defaults.
fn dspm(field: &Field<'_, '_>) -> Result<DatasetParams> {
    let def = DatasetParams::default();
    let or = |v: u64, d: u32| if v == 0 { d } else { u32_of(v) };
    Ok(DatasetParams {
        hdat: u8_of(uint(field, "HDAT")?),
        vdat: u8_of(uint(field, "VDAT")?),
        sdat: u8_of(uint(field, "SDAT")?),
        cscl: u32_of(uint(field, "CSCL")?),
        duni: u8_of(uint(field, "DUNI")?),
        huni: u8_of(uint(field, "HUNI")?),
        puni: u8_of(uint(field, "PUNI")?),
        coun: u8_of(uint(field, "COUN")?),
        comf: or(uint(field, "COMF")?, def.comf),
        somf: or(uint(field, "SOMF")?, def.somf),
    })
}

/// VRID, the vector record identifier: a new vector record.
fn vrid(field: &Field<'_, '_>, layouts: &Layouts) -> Result<DecodedVector> {
    if let (true, Some([rcnm, i0, i1, i2, i3, v0, v1, ruin])) = (layouts.vrid, prefix(field)) {
        let record = VectorRecord {
            rcnm,
            rcid: le32([i0, i1, i2, i3]),
            rver: le16([v0, v1]),
            ..VectorRecord::default()
        };
        return Ok(DecodedVector::new(record, ruin));
    }
    let record = VectorRecord {
        rcnm: u8_of(uint(field, "RCNM")?),
        rcid: u32_of(uint(field, "RCID")?),
        rver: u16_of(uint(field, "RVER")?),
        ..VectorRecord::default()
    };
    Ok(DecodedVector::new(record, u8_of(uint(field, "RUIN")?)))
}

/// A field of a vector record after its VRID: ATTV, VRPC, VRPT, SGCC, SG2D or SG3D;
/// `Ok(false)` for any other.
fn vector_field(field: &Field<'_, '_>, v: &mut DecodedVector, layouts: &Layouts) -> Result<bool> {
    let r = &mut v.record;
    match field.tag() {
        b"ATTV" => {
            v.has_attv = true;
            let level = LexicalLevel::Latin1;
            attribute_field(field, layouts.attv, level, &mut r.attributes)?;
        }
        b"VRPC" => v.vrpc = Some(control(field, "VPUI", "VPIX", "NVPT")?),
        b"VRPT" => {
            v.has_vrpt = true;
            vector_pointers(field, layouts.vrpt, &mut r.pointers)?;
        }
        b"SGCC" => v.sgcc = Some(control(field, "CCUI", "CCIX", "CCNC")?),
        b"SG2D" => {
            v.has_sg2d = true;
            coords::<2>(field, &mut r.coords)?;
        }
        b"SG3D" => {
            v.has_sg3d = true;
            coords::<3>(field, &mut r.coords3d)?;
        }
        _ => return Ok(false),
    }
    Ok(true)
}

/// FRID, the feature record identifier: a new feature record.
fn frid(field: &Field<'_, '_>, layouts: &Layouts) -> Result<DecodedFeature> {
    if let (true, Some(b)) = (layouts.frid, prefix::<12>(field)) {
        let [_rcnm, i0, i1, i2, i3, prim, grup, o0, o1, v0, v1, ruin] = b;
        let record = FeatureRecord {
            rcid: le32([i0, i1, i2, i3]),
            prim,
            grup,
            objl: le16([o0, o1]),
            rver: le16([v0, v1]),
            ..FeatureRecord::default()
        };
        return Ok(DecodedFeature::new(record, ruin));
    }
    let record = FeatureRecord {
        rcid: u32_of(uint(field, "RCID")?),
        prim: u8_of(uint(field, "PRIM")?),
        grup: u8_of(uint(field, "GRUP")?),
        objl: u16_of(uint(field, "OBJL")?),
        rver: u16_of(uint(field, "RVER")?),
        ..FeatureRecord::default()
    };
    Ok(DecodedFeature::new(record, u8_of(uint(field, "RUIN")?)))
}

/// FOID, the feature object identifier (AGEN, FIDN, FIDS).
fn foid(field: &Field<'_, '_>, fast: bool, r: &mut FeatureRecord) -> Result<()> {
    if let (true, Some([a0, a1, f0, f1, f2, f3, s0, s1])) = (fast, prefix(field)) {
        r.agen = le16([a0, a1]);
        r.fidn = le32([f0, f1, f2, f3]);
        r.fids = le16([s0, s1]);
    } else {
        r.agen = u16_of(uint(field, "AGEN")?);
        r.fidn = u32_of(uint(field, "FIDN")?);
        r.fids = u16_of(uint(field, "FIDS")?);
    }
    Ok(())
}

/// A field of a feature record after its FRID: FOID, ATTF, NATF, FFPC, FFPT, FSPC or FSPT;
/// `Ok(false)` for any other.
fn feature_field(field: &Field<'_, '_>, f: &mut DecodedFeature, levels: &Levels) -> Result<bool> {
    let (r, layouts) = (&mut f.record, &levels.layouts);
    match field.tag() {
        b"FOID" => foid(field, layouts.foid, r)?,
        b"ATTF" => {
            f.has_attf = true;
            attribute_field(field, layouts.attf, levels.attf, &mut r.attf)?;
        }
        b"NATF" => {
            f.has_natf = true;
            attribute_field(field, layouts.natf, levels.natf, &mut r.natf)?;
        }
        b"FFPC" => f.ffpc = Some(control(field, "FFUI", "FFIX", "NFPT")?),
        b"FFPT" => feature_pointers(field, &mut r.ffpt)?,
        b"FSPC" => f.fspc = Some(control(field, "FSUI", "FSIX", "NSPT")?),
        b"FSPT" => spatial_pointers(field, layouts.fspt, &mut r.fspt)?,
        _ => return Ok(false),
    }
    Ok(true)
}

/// An attribute field (ATTF, NATF, ATTV): from its bytes when `fast` (the S-57 layout
/// `*ATTL!ATVL` `(b12,A)`), else by label.
fn attribute_field(
    field: &Field<'_, '_>,
    fast: bool,
    level: LexicalLevel,
    out: &mut Vec<(u16, String)>,
) -> Result<()> {
    if fast {
        attributes_fast(field, level, out)
    } else {
        attributes(field, level, out)
    }
}

fn rcid_of(kind: &Kind) -> Option<u32> {
    match kind {
        Kind::Vector(v) => Some(v.record.rcid),
        Kind::Feature(f) => Some(f.record.rcid),
        _ => None,
    }
}

/// Decodes every record of one S-57 file (base or update). What can be confined is reported
/// in `problems` and decoding goes on: a field the DDR does not describe, that lies outside
/// its record or that S-57 does not allow where it stands is left out of its record; a record
/// whose directory is malformed or whose fields cannot be decoded is skipped. A file whose
/// DDR or record structure is broken (so that the next record cannot be found), or whose
/// first record is not a valid DSID, is an error.
///
/// # Errors
/// [`Error::Format`] for a malformed DDR or leader, data ending inside a record, or a
/// missing/bad DSID.
pub(crate) fn decode_file(
    path: &Path,
    bytes: &[u8],
    problems: &mut Vec<Problem>,
) -> Result<DecodedFile> {
    let reader = Reader::new(bytes).map_err(|e| e.with_file(path))?;
    // About 70 bytes per record in real cells: reserve by size, capped by what is there.
    let estimate = bytes.len() / 160;
    let mut file = DecodedFile {
        vectors: Vec::with_capacity(estimate),
        features: Vec::with_capacity(estimate / 2),
        ..DecodedFile::default()
    };
    let mut levels = Levels {
        attf: LexicalLevel::Latin1,
        natf: LexicalLevel::Latin1,
        layouts: Layouts::of(&reader),
    };
    let mut seen_dsid = false;
    let mut skipped = Vec::new();
    let mut records = reader.records();
    let skip_record = |problems: &mut Vec<Problem>, e: Error, index: Option<u32>| {
        // Named by its place in the file (the error's, else the caller's), with the RCID the
        // error knows.
        let (record, rcid) = match &e {
            Error::Format { record, rcid, .. } => (*record, *rcid),
            _ => (None, None),
        };
        let mut p = Problem::of_error(path, &e, "the record is skipped");
        p.record = record
            .or(index)
            .map(|index| RecordRef::Index { index, rcid });
        problems.push(p);
    };
    while let Some(rec) = records.next() {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                let e = e.with_file(path);
                if records.stopped() || !seen_dsid {
                    return Err(e);
                }
                skip_record(problems, e, None);
                continue;
            }
        };
        let first = !seen_dsid;
        skipped.clear();
        let kind = match record(&rec, &mut file, &mut levels, &mut skipped) {
            Ok(k) => k,
            Err(e) => {
                let e = e.with_record(rec.index()).with_file(path);
                if first {
                    return Err(e);
                }
                skip_record(problems, e, Some(rec.index()));
                continue;
            }
        };
        let name = RecordRef::Index {
            index: rec.index(),
            rcid: rcid_of(&kind),
        };
        for e in rec.skipped_fields() {
            let Error::Format {
                field,
                kind,
                offset,
                ..
            } = e
            else {
                continue;
            };
            let tag = field.unwrap_or(FieldTag(*b"    "));
            let why = match kind {
                FormatErrorKind::UndescribedField => {
                    "is not described in the file's DDR; its data was skipped".to_owned()
                }
                other => format!("cannot be read ({other}, at byte {offset}); it was skipped"),
            };
            problems.push(
                Problem::error(path, format!("field {tag} {why}"))
                    .at(name)
                    .in_field(tag),
            );
        }
        for tag in &skipped {
            problems.push(
                Problem::warning(
                    path,
                    format!(
                        "field {tag} is not one S-57 allows in this record (or before its record \
                         identifier field); its data was skipped"
                    ),
                )
                .at(name)
                .in_field(*tag),
            );
        }
        match kind {
            Kind::Dataset => seen_dsid = true,
            _ if first => {
                return Err(Error::format(
                    rec.offset(),
                    FormatErrorKind::MissingField("DSID in the first data record"),
                )
                .with_record(rec.index())
                .with_file(path));
            }
            Kind::Params(p) => file.dspm = Some(p),
            Kind::Vector(v) => file.vectors.push(v),
            Kind::Feature(f) => file.features.push(f),
            Kind::None => problems.push(
                Problem::warning(
                    path,
                    "the record holds no S-57 record identifier field and is ignored",
                )
                .at(RecordRef::Index {
                    index: rec.index(),
                    rcid: None,
                }),
            ),
        }
    }
    if !seen_dsid {
        return Err(Error::format(
            bytes.len(),
            FormatErrorKind::MissingField("DSID (the file has no data record)"),
        )
        .with_file(path));
    }
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iso8211::write::{FieldData, FileBuilder};
    use crate::model::Severity;

    /// A base file: DSID, then an isolated node whose ARCC field the DDR does not describe
    /// (as in the IHO test cell AA500004), then a node with an ATTF field, which S-57 does
    /// not allow in a vector record, then a plain node.
    fn file() -> Vec<u8> {
        let mut f = FileBuilder::new();
        f.describe(
            "0001",
            "0500;&   ",
            "ISO 8211 Record Identifier",
            "",
            "(b12)",
        );
        f.describe(
            "DSID",
            "1600;&   ",
            "Data set identification field",
            "RCNM!RCID!EXPP!INTU!DSNM",
            "(b11,b14,2b11,A)",
        );
        f.describe(
            "VRID",
            "1600;&   ",
            "Vector record identifier field",
            "RCNM!RCID!RVER!RUIN",
            "(b11,b14,b12,b11)",
        );
        f.describe(
            "ATTF",
            "2600;&   ",
            "Feature record attribute field",
            "*ATTL!ATVL",
            "(b12,A)",
        );
        f.describe(
            "SG2D",
            "2500;&   ",
            "2-D Coordinate field",
            "*YCOO!XCOO",
            "(2b24)",
        );
        let id = |n| ("0001", FieldData::new().b12(n).end());
        let vrid = |rcid| {
            (
                "VRID",
                FieldData::new().b11(110).b14(rcid).b12(1).b11(1).end(),
            )
        };
        let sg2d = |y, x| ("SG2D", FieldData::new().b24(y).b24(x).end());
        f.record(&[
            id(1),
            (
                "DSID",
                FieldData::new()
                    .b11(10)
                    .b14(1)
                    .b11(1)
                    .b11(5)
                    .text("AA500004.000")
                    .end(),
            ),
        ]);
        f.record(&[
            id(2),
            vrid(25),
            ("ARCC", FieldData::new().b11(1).b11(2).end()),
            sg2d(-3, 4),
        ]);
        f.record(&[
            id(3),
            vrid(26),
            ("ATTF", FieldData::new().b12(116).text("x").end()),
        ]);
        f.record(&[id(4), vrid(27), sg2d(-5, 6)]);
        f.build()
    }

    #[test]
    fn fields_that_cannot_be_used_are_skipped_with_a_problem() {
        let mut problems = Vec::new();
        let decoded = decode_file(Path::new("AA500004.000"), &file(), &mut problems).unwrap();
        let nodes: Vec<(u32, &[[i32; 2]])> = decoded
            .vectors
            .iter()
            .map(|v| (v.record.rcid, v.record.coords.as_slice()))
            .collect();
        // Every record is kept, with the fields after the skipped one.
        assert_eq!(
            nodes,
            [(25, &[[-3, 4]][..]), (26, &[][..]), (27, &[[-5, 6]][..])]
        );
        let rows: Vec<(String, String, &str, Severity)> = problems
            .iter()
            .map(|p| {
                assert_eq!(p.file, Path::new("AA500004.000"));
                (
                    p.record_name(),
                    p.field_name(),
                    p.message.as_str(),
                    p.severity,
                )
            })
            .collect();
        assert_eq!(
            rows,
            [
                (
                    "record 2 (RCID 25)".to_owned(),
                    "ARCC".to_owned(),
                    "field ARCC is not described in the file's DDR; its data was skipped",
                    Severity::Error
                ),
                (
                    "record 3 (RCID 26)".to_owned(),
                    "ATTF".to_owned(),
                    "field ATTF is not one S-57 allows in this record (or before its record \
                     identifier field); its data was skipped",
                    Severity::Warning
                ),
            ]
        );
    }

    #[test]
    fn a_record_with_a_malformed_directory_is_skipped_with_a_problem() {
        let mut bytes = file();
        // Break the directory terminator of the record of node 26 (the fourth record).
        let mut pos = 0;
        for _ in 0..3 {
            pos += crate::iso8211::Leader::parse(&bytes, pos)
                .unwrap()
                .record_length;
        }
        let leader = crate::iso8211::Leader::parse(&bytes, pos).unwrap();
        bytes[pos + leader.base_address - 1] = b'X';
        let mut problems = Vec::new();
        let decoded = decode_file(Path::new("AA500004.000"), &bytes, &mut problems).unwrap();
        let rcids: Vec<u32> = decoded.vectors.iter().map(|v| v.record.rcid).collect();
        assert_eq!(rcids, [25, 27]);
        let skipped = problems
            .iter()
            .find(|p| p.record_name() == "record 3")
            .expect("the broken record is reported");
        assert_eq!(skipped.severity, Severity::Error);
        assert!(
            skipped.message.contains("the record is skipped")
                && skipped.message.contains("directory"),
            "{}",
            skipped.message
        );

        // A broken DSID record is still fatal.
        let mut bytes = file();
        let ddr = crate::iso8211::Leader::parse(&bytes, 0)
            .unwrap()
            .record_length;
        let leader = crate::iso8211::Leader::parse(&bytes, ddr).unwrap();
        bytes[ddr + leader.base_address - 1] = b'X';
        assert!(decode_file(Path::new("AA500004.000"), &bytes, &mut Vec::new()).is_err());
    }
}
