//! The raw ISO/IEC 8211 layer: leaders, directories, the data descriptive record (field
//! controls, subfield labels, format controls) and data records, read zero-copy from a byte
//! slice. It knows nothing of S-57; [`crate::decode`] builds on it.
//!
//! ```
//! use encroute_s57::iso8211::{write::{FieldData, FileBuilder}, Reader};
//!
//! // A file with one field description and one data record.
//! let mut file = FileBuilder::new();
//! file.describe("0001", "0100;&   ", "Record identifier", "", "(b12)");
//! file.describe("ATTF", "2600;&   ", "Attributes", "*ATTL!ATVL", "(b12,A)");
//! file.record(&[
//!     ("0001", FieldData::new().b12(1).end()),
//!     ("ATTF", FieldData::new().b12(116).text("Ship").b12(87).text("5.2").end()),
//! ]);
//! let bytes = file.build();
//!
//! let reader = Reader::new(&bytes)?;
//! for record in reader.records() {
//!     let record = record?;
//!     let attf = record.field(b"ATTF").expect("the record has ATTF");
//!     let mut values = Vec::new();
//!     for group in attf.groups() {
//!         let group = group?;
//!         let code = group.get("ATTL")?.and_then(|v| v.as_u64());
//!         let text = group.get("ATVL")?.map(|v| v.as_bytes().to_vec());
//!         values.push((code, text));
//!     }
//!     assert_eq!(values[1], (Some(87), Some(b"5.2".to_vec())));
//! }
//! # Ok::<(), encroute_s57::Error>(())
//! ```
//!
//! Every read is bounds-checked and fails with [`Error::Format`] naming the byte offset, the
//! record index and the field; binary subfields are cut by the widths of their format controls,
//! never on terminator bytes (0x1E and 0x1F are ordinary values inside binary coordinates).

pub mod write;

use crate::error::{Error, FieldTag, FormatErrorKind, Result};

/// The field terminator (FT), ending every field.
pub const FIELD_TERMINATOR: u8 = 0x1E;
/// The unit terminator (UT), ending variable-length subfields.
pub const UNIT_TERMINATOR: u8 = 0x1F;

/// Length of a record leader in bytes.
pub const LEADER_LEN: usize = 24;

/// Most subfields one field description may expand to (repeat counts included), so that a
/// format such as `(9999(9999b11))` cannot exhaust memory.
pub const MAX_SUBFIELDS: usize = 4096;

/// Deepest nesting of parentheses accepted in format controls.
const MAX_FORMAT_DEPTH: usize = 16;

#[cold]
fn eof(offset: usize, needed: usize, available: usize) -> Error {
    Error::format(offset, FormatErrorKind::UnexpectedEof { needed, available })
}

/// `data[start..start + len]`, or an end-of-data error at `base + start`.
#[inline]
fn slice(data: &[u8], base: usize, start: usize, len: usize) -> Result<&[u8]> {
    match start.checked_add(len).and_then(|end| data.get(start..end)) {
        Some(s) => Ok(s),
        None => Err(eof(base + start, len, data.len().saturating_sub(start))),
    }
}

/// Parses an ASCII decimal number surrounded by optional spaces; `None` when it holds anything
/// else or is empty.
fn ascii_number(bytes: &[u8]) -> Option<usize> {
    // Directory entries and leaders hold digits only: read those in one pass.
    if !bytes.is_empty() && bytes.len() <= 12 {
        let mut acc = 0usize;
        let mut digits = true;
        for &b in bytes {
            let d = b.wrapping_sub(b'0');
            digits &= d <= 9;
            acc = acc.wrapping_mul(10).wrapping_add(usize::from(d));
        }
        if digits {
            return Some(acc);
        }
    }
    let start = bytes.iter().position(|&b| b != b' ')?;
    let end = bytes.iter().rposition(|&b| b != b' ')? + 1;
    let digits = bytes.get(start..end)?;
    if digits.len() > 12 {
        return None;
    }
    digits.iter().try_fold(0usize, |acc, &b| {
        b.is_ascii_digit().then(|| acc * 10 + usize::from(b - b'0'))
    })
}

/// A tag or label of up to 7 bytes packed with its length into one integer, so that lookups
/// compare integers rather than calling `memcmp`; `None` for longer ones.
#[inline]
fn pack(s: &[u8]) -> Option<u64> {
    if let Ok(&[a, b, c, d]) = <&[u8; 4]>::try_from(s) {
        // The common case (every S-57 tag and label), without a loop.
        return Some(u64::from(u32::from_le_bytes([a, b, c, d])) << 8 | 4);
    }
    if s.len() > 7 {
        return None;
    }
    let mut key = s.len() as u64;
    for (i, &b) in s.iter().enumerate() {
        key |= u64::from(b) << (8 * (i + 1));
    }
    Some(key)
}

/// A record leader (the first 24 bytes of every record).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Leader {
    /// Record length in bytes (0 in a leader means "computed from the directory").
    pub record_length: usize,
    /// Interchange level (DDR only, e.g. `3`).
    pub interchange_level: u8,
    /// Leader identifier: `L` for the DDR, `D` for a data record, `R` for a data record whose
    /// leader and directory are reused by every following record.
    pub leader_id: u8,
    /// Inline code extension indicator (DDR only).
    pub extension: u8,
    /// Version number (DDR only).
    pub version: u8,
    /// Application indicator (DDR only).
    pub application: u8,
    /// Field control length (DDR only; 0 when blank).
    pub field_control_length: usize,
    /// Offset of the field area from the start of the record.
    pub base_address: usize,
    /// Extended character set indicator (DDR only).
    pub extended_charset: [u8; 3],
    /// Size of the field length in a directory entry, in bytes.
    pub size_length: usize,
    /// Size of the field position in a directory entry, in bytes.
    pub size_position: usize,
    /// Size of the field tag in a directory entry, in bytes.
    pub size_tag: usize,
}

impl Leader {
    /// Parses the leader at `offset` of `data`.
    ///
    /// # Errors
    /// [`Error::Format`] when fewer than 24 bytes remain or a number is malformed.
    pub fn parse(data: &[u8], offset: usize) -> Result<Self> {
        let b = slice(data, 0, offset, LEADER_LEN)?;
        let bad = |what| Error::format(offset, FormatErrorKind::BadLeader(what));
        let digit = |i: usize, what| {
            let c = b.get(i).copied().unwrap_or(0);
            if c.is_ascii_digit() && c != b'0' {
                Ok(usize::from(c - b'0'))
            } else {
                Err(bad(what))
            }
        };
        let record_length = ascii_number(&b[0..5]).ok_or_else(|| bad("record length"))?;
        let base_address = ascii_number(&b[12..17]).ok_or_else(|| bad("base address"))?;
        let field_control_length = if b[10..12] == *b"  " {
            0
        } else {
            ascii_number(&b[10..12]).ok_or_else(|| bad("field control length"))?
        };
        let leader = Leader {
            record_length,
            interchange_level: b[5],
            leader_id: b[6],
            extension: b[7],
            version: b[8],
            application: b[9],
            field_control_length,
            base_address,
            extended_charset: [b[17], b[18], b[19]],
            size_length: digit(20, "size of field length")?,
            size_position: digit(21, "size of field position")?,
            size_tag: digit(23, "size of field tag")?,
        };
        if leader.base_address <= LEADER_LEN {
            return Err(bad("base address inside the leader"));
        }
        if leader.record_length != 0 && leader.record_length < leader.base_address {
            return Err(bad("record length smaller than the base address"));
        }
        Ok(leader)
    }

    fn entry_len(&self) -> usize {
        self.size_length + self.size_position + self.size_tag
    }
}

/// The format of one subfield, from the format controls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `A` or `C`: character data; fixed width in bytes, or `None` for variable length
    /// (terminated by the unit terminator).
    Char(Option<usize>),
    /// `I`: an integer written in ASCII.
    Integer(Option<usize>),
    /// `R` or `S`: a real number written in ASCII.
    Real(Option<usize>),
    /// `B(n)`: a bit field of `n / 8` bytes.
    Bits(usize),
    /// `bWn`: a little-endian binary number of `width` bytes; `kind` 1 unsigned integer,
    /// 2 signed integer, 4 IEEE float.
    Binary {
        /// 1 unsigned, 2 signed, 4 float.
        kind: u8,
        /// Width in bytes: 1, 2, 4 or 8.
        width: u8,
    },
    /// `X(n)`: `n` bytes to skip.
    Skip(usize),
}

impl Format {
    /// The width in bytes for a fixed-width format, `None` for a variable one.
    pub fn fixed_width(self) -> Option<usize> {
        match self {
            Format::Char(w) | Format::Integer(w) | Format::Real(w) => w,
            Format::Bits(n) | Format::Skip(n) => Some(n),
            Format::Binary { width, .. } => Some(usize::from(width)),
        }
    }
}

/// One subfield of a field description: its label and format.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SubfieldDesc<'a> {
    label: &'a [u8],
    /// `pack(label)`.
    key: Option<u64>,
    format: Format,
    /// Offset from the start of its section (the fixed prefix, or one repeated group), when
    /// every subfield before it in that section has a fixed width.
    offset: Option<usize>,
}

impl<'a> SubfieldDesc<'a> {
    /// The label, e.g. `YCOO` (empty for unlabelled elementary fields).
    pub fn label(&self) -> &'a [u8] {
        self.label
    }

    /// The format.
    pub fn format(&self) -> Format {
        self.format
    }
}

/// The description of one field in the data descriptive record.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldDesc<'a> {
    tag: &'a [u8],
    /// `pack(tag)`.
    key: Option<u64>,
    controls: &'a [u8],
    name: &'a [u8],
    labels: &'a [u8],
    formats: &'a [u8],
    subfields: Vec<SubfieldDesc<'a>>,
    /// Index of the first subfield of the repeated set (labels `*…`), if any.
    repeat_start: Option<usize>,
    /// Width of the fixed prefix, when fixed.
    prefix_width: Option<usize>,
    /// Width of one repeated group, when fixed.
    group_width: Option<usize>,
}

impl<'a> FieldDesc<'a> {
    /// The field tag, e.g. `SG2D`.
    pub fn tag(&self) -> &'a [u8] {
        self.tag
    }

    /// The field controls as stored (e.g. `1600;&   `).
    pub fn controls(&self) -> &'a [u8] {
        self.controls
    }

    /// The data structure code (first field control): `0` elementary, `1` vector, `2` array,
    /// `3` concatenated.
    pub fn structure(&self) -> u8 {
        self.controls.first().copied().unwrap_or(b'0')
    }

    /// The data type code (second field control): `0` character … `5` binary, `6` mixed.
    pub fn data_type(&self) -> u8 {
        self.controls.get(1).copied().unwrap_or(b'0')
    }

    /// The field name, e.g. `2-D coordinate field`.
    pub fn name(&self) -> &'a [u8] {
        self.name
    }

    /// The array descriptor as stored, e.g. `*YCOO!XCOO`.
    pub fn labels(&self) -> &'a [u8] {
        self.labels
    }

    /// The format controls as stored, e.g. `(2b24)`.
    pub fn formats(&self) -> &'a [u8] {
        self.formats
    }

    /// The subfields, in order (repeat counts expanded).
    pub fn subfields(&self) -> &[SubfieldDesc<'a>] {
        &self.subfields
    }

    /// The index of the subfield with the given label.
    pub fn index_of(&self, label: &str) -> Option<usize> {
        let label = label.as_bytes();
        match pack(label) {
            Some(key) => self.subfields.iter().position(|s| s.key == Some(key)),
            None => self.subfields.iter().position(|s| s.label == label),
        }
    }

    /// The index of the first subfield of the repeated set, or `None` when the field does not
    /// repeat.
    pub fn repeat_start(&self) -> Option<usize> {
        self.repeat_start
    }

    /// The width in bytes of one repeated group when all its subfields have fixed widths
    /// (e.g. 8 for SG2D `(2b24)`).
    pub fn group_width(&self) -> Option<usize> {
        self.group_width
    }

    /// The width in bytes of the subfields before the repeated set, when all are fixed.
    pub fn prefix_width(&self) -> Option<usize> {
        self.prefix_width
    }

    fn section(&self) -> std::ops::Range<usize> {
        self.repeat_start.unwrap_or(0)..self.subfields.len()
    }

    fn parse(tag: &'a [u8], data: &'a [u8], control_len: usize, offset: usize) -> Result<Self> {
        let bad = |what| Error::format(offset, FormatErrorKind::BadFieldDescription(what));
        let body = data.strip_suffix(&[FIELD_TERMINATOR]).unwrap_or(data);
        let controls = slice(body, offset, 0, control_len.min(body.len()))?;
        let rest = body.get(controls.len()..).unwrap_or_default();
        let mut parts = rest.splitn(3, |&b| b == UNIT_TERMINATOR);
        let name = parts.next().unwrap_or_default();
        let labels = parts.next().unwrap_or_default();
        let formats = trim(parts.next().unwrap_or_default());
        let mut desc = FieldDesc {
            tag,
            key: pack(tag),
            controls,
            name,
            labels,
            formats,
            subfields: Vec::new(),
            repeat_start: None,
            prefix_width: Some(0),
            group_width: None,
        };
        if formats.is_empty() {
            // An elementary field without formats (e.g. the file control field `0000`):
            // its data is read whole with `Field::data`.
            return Ok(desc);
        }
        let mut fmts = Vec::new();
        parse_formats(formats, &mut fmts).map_err(bad)?;
        let mut label_list: Vec<&[u8]> = Vec::new();
        let labels_text = trim(labels);
        if !labels_text.is_empty() {
            for (i, l) in labels_text.split(|&b| b == b'!').enumerate() {
                let l = if let Some(stripped) = l.strip_prefix(b"*") {
                    if desc.repeat_start.is_some() {
                        return Err(bad("more than one repeat marker in the labels"));
                    }
                    desc.repeat_start = Some(i);
                    stripped
                } else {
                    l
                };
                label_list.push(l);
            }
            if label_list.len() > MAX_SUBFIELDS {
                return Err(bad("too many subfield labels"));
            }
        }
        if label_list.is_empty() {
            label_list = vec![&[][..]; fmts.len()];
        }
        if fmts.len() != label_list.len() {
            return Err(bad(
                "the number of formats differs from the number of labels",
            ));
        }
        let repeat_start = desc.repeat_start.unwrap_or(label_list.len());
        let mut prefix = Some(0usize);
        let mut group = Some(0usize);
        for (i, (label, format)) in label_list.into_iter().zip(fmts).enumerate() {
            let acc = if i < repeat_start {
                &mut prefix
            } else {
                &mut group
            };
            let offset = *acc;
            *acc = match (*acc, format.fixed_width()) {
                (Some(a), Some(w)) => Some(a + w),
                _ => None,
            };
            desc.subfields.push(SubfieldDesc {
                label,
                key: pack(label),
                format,
                offset,
            });
        }
        desc.prefix_width = prefix;
        desc.group_width = if desc.repeat_start.is_some() {
            group.filter(|&w| w > 0)
        } else {
            None
        };
        if desc.repeat_start.is_some() && group == Some(0) {
            return Err(bad("a repeated set of zero width"));
        }
        Ok(desc)
    }
}

fn trim(bytes: &[u8]) -> &[u8] {
    let start = bytes.iter().position(|&b| b != b' ').unwrap_or(bytes.len());
    let end = bytes
        .iter()
        .rposition(|&b| b != b' ')
        .map_or(start, |e| e + 1);
    bytes.get(start..end).unwrap_or_default()
}

/// Expands format controls such as `(b11,2b24,A(3),3(I(5)))` into one [`Format`] per subfield.
fn parse_formats(text: &[u8], out: &mut Vec<Format>) -> Result<(), &'static str> {
    let inner = text
        .strip_prefix(b"(")
        .and_then(|t| t.strip_suffix(b")"))
        .ok_or("format controls are not in parentheses")?;
    let mut p = FormatParser { s: inner, i: 0 };
    p.list(out, 0)?;
    if p.i != inner.len() {
        return Err("unbalanced parentheses in the format controls");
    }
    Ok(())
}

struct FormatParser<'a> {
    s: &'a [u8],
    i: usize,
}

impl FormatParser<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn skip_spaces(&mut self) {
        while self.peek() == Some(b' ') {
            self.i += 1;
        }
    }

    fn number(&mut self) -> Result<Option<usize>, &'static str> {
        let start = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.i += 1;
        }
        if self.i == start {
            return Ok(None);
        }
        let digits = self.s.get(start..self.i).unwrap_or_default();
        ascii_number(digits)
            .filter(|&n| n <= 1_000_000)
            .map(Some)
            .ok_or("a number in the format controls is too large")
    }

    /// `(n)` after a format letter.
    fn width(&mut self) -> Result<Option<usize>, &'static str> {
        if self.peek() != Some(b'(') {
            return Ok(None);
        }
        self.i += 1;
        let n = self.number()?.ok_or("a format width is not a number")?;
        if self.peek() != Some(b')') {
            return Err("a format width is not closed");
        }
        self.i += 1;
        if n == 0 {
            return Err("a format width is zero");
        }
        Ok(Some(n))
    }

    fn list(&mut self, out: &mut Vec<Format>, depth: usize) -> Result<(), &'static str> {
        if depth > MAX_FORMAT_DEPTH {
            return Err("format controls nest too deeply");
        }
        loop {
            self.skip_spaces();
            self.item(out, depth)?;
            self.skip_spaces();
            match self.peek() {
                Some(b',') => self.i += 1,
                _ => return Ok(()),
            }
        }
    }

    fn item(&mut self, out: &mut Vec<Format>, depth: usize) -> Result<(), &'static str> {
        let count = self.number()?.unwrap_or(1);
        if count == 0 {
            return Err("a repeat count is zero");
        }
        let start = out.len();
        let c = self.peek().ok_or("format controls end early")?;
        self.i += 1;
        match c {
            b'(' => {
                self.list(out, depth + 1)?;
                if self.peek() != Some(b')') {
                    return Err("a format group is not closed");
                }
                self.i += 1;
            }
            b'A' | b'C' => out.push(Format::Char(self.width()?)),
            b'I' => out.push(Format::Integer(self.width()?)),
            b'R' | b'S' => out.push(Format::Real(self.width()?)),
            b'X' => out.push(Format::Skip(self.width()?.unwrap_or(1))),
            b'B' => {
                let bits = self.width()?.ok_or("a bit field has no width")?;
                if bits % 8 != 0 {
                    return Err("a bit field is not a whole number of bytes");
                }
                out.push(Format::Bits(bits / 8));
            }
            b'b' => {
                let kind = self.peek().ok_or("a binary format ends early")?;
                let width = self
                    .s
                    .get(self.i + 1)
                    .copied()
                    .ok_or("a binary format ends early")?;
                self.i += 2;
                let (kind, width) = (kind.wrapping_sub(b'0'), width.wrapping_sub(b'0'));
                let ok = match kind {
                    1 | 2 => matches!(width, 1 | 2 | 4 | 8),
                    4 => matches!(width, 4 | 8),
                    _ => false,
                };
                if !ok {
                    return Err("unsupported binary format (only b11..b18, b21..b28, b44, b48)");
                }
                out.push(Format::Binary { kind, width });
            }
            _ => return Err("unknown format letter"),
        }
        let group_len = out.len() - start;
        let total = group_len
            .checked_mul(count)
            .filter(|&t| start + t <= MAX_SUBFIELDS)
            .ok_or("format controls expand to too many subfields")?;
        for _ in 1..count {
            out.extend_from_within(start..start + group_len);
        }
        debug_assert_eq!(out.len(), start + total);
        Ok(())
    }
}

/// A subfield value, borrowed from the file where it is text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value<'a> {
    /// Character data (`A`, `C`) as stored, without its terminator.
    Text(&'a [u8]),
    /// A number written in ASCII (`I`, `R`, `S`) as stored.
    Number(&'a [u8]),
    /// An unsigned binary integer (`b1n`).
    UInt(u64),
    /// A signed binary integer (`b2n`).
    Int(i64),
    /// A binary float (`b4n`).
    Float(f64),
    /// A bit field (`B(n)`) or skipped bytes (`X`), as stored.
    Bits(&'a [u8]),
}

impl<'a> Value<'a> {
    /// The value as an unsigned integer: binary integers that are not negative, and ASCII
    /// numbers that parse as such (surrounding spaces allowed).
    pub fn as_u64(&self) -> Option<u64> {
        match *self {
            Value::UInt(v) => Some(v),
            Value::Int(v) => u64::try_from(v).ok(),
            Value::Number(t) | Value::Text(t) => std::str::from_utf8(t).ok()?.trim().parse().ok(),
            Value::Float(_) | Value::Bits(_) => None,
        }
    }

    /// The value as a signed integer.
    pub fn as_i64(&self) -> Option<i64> {
        match *self {
            Value::UInt(v) => i64::try_from(v).ok(),
            Value::Int(v) => Some(v),
            Value::Number(t) | Value::Text(t) => std::str::from_utf8(t).ok()?.trim().parse().ok(),
            Value::Float(_) | Value::Bits(_) => None,
        }
    }

    /// The value as a float (any numeric value, and ASCII text that parses as a number).
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::UInt(v) => Some(v as f64),
            Value::Int(v) => Some(v as f64),
            Value::Float(v) => Some(v),
            Value::Number(t) | Value::Text(t) => std::str::from_utf8(t).ok()?.trim().parse().ok(),
            Value::Bits(_) => None,
        }
    }

    /// The stored bytes of text, ASCII numbers and bit fields; empty for binary numbers.
    pub fn as_bytes(&self) -> &'a [u8] {
        match *self {
            Value::Text(t) | Value::Number(t) | Value::Bits(t) => t,
            Value::UInt(_) | Value::Int(_) | Value::Float(_) => &[],
        }
    }
}

/// Reads ISO 8211 records from a byte slice: parses the data descriptive record (DDR) on
/// creation, then [`Reader::records`] iterates the data records.
#[derive(Debug, Clone)]
pub struct Reader<'a> {
    data: &'a [u8],
    leader: Leader,
    control_field: Option<&'a [u8]>,
    fields: Vec<FieldDesc<'a>>,
    /// `fields[i].key`, or `u64::MAX` (which `pack` never returns) for a long tag: scanned
    /// for every field of every record, so kept contiguous.
    keys: Vec<u64>,
    ddr_len: usize,
}

impl<'a> Reader<'a> {
    /// Parses the DDR at the start of `data`.
    ///
    /// # Errors
    /// [`Error::Format`] when the DDR is truncated or malformed (leader, directory, field
    /// controls, labels, or format controls that cannot be expanded).
    pub fn new(data: &'a [u8]) -> Result<Self> {
        Self::parse_ddr(data).map_err(|e| e.with_record(0))
    }

    fn parse_ddr(data: &'a [u8]) -> Result<Self> {
        let leader = Leader::parse(data, 0)?;
        if leader.leader_id != b'L' {
            return Err(Error::format(
                6,
                FormatErrorKind::BadLeader("the first record is not a data descriptive record"),
            ));
        }
        if leader.record_length == 0 {
            return Err(Error::format(
                0,
                FormatErrorKind::BadLeader("the data descriptive record has no length"),
            ));
        }
        let record = slice(data, 0, 0, leader.record_length)?;
        let directory = directory(record, &leader, 0)?;
        let area = record.get(leader.base_address..).unwrap_or_default();
        let mut reader = Reader {
            data,
            leader,
            control_field: None,
            fields: Vec::with_capacity(directory.len() / leader.entry_len() + 1),
            keys: Vec::new(),
            ddr_len: leader.record_length,
        };
        for entry in Entries::new(directory, &leader) {
            let (tag, pos, len) = entry.map_err(|e| at(e, LEADER_LEN))?;
            let field_offset = leader.base_address + pos;
            let bytes = slice(area, leader.base_address, pos, len)
                .map_err(|e| e.with_field(FieldTag::new(tag)))?;
            if tag.iter().all(|&b| b == b'0') {
                reader.control_field = Some(bytes);
                continue;
            }
            let desc = FieldDesc::parse(tag, bytes, leader.field_control_length, field_offset)
                .map_err(|e| e.with_field(FieldTag::new(tag)))?;
            reader.fields.push(desc);
        }
        reader.keys = reader
            .fields
            .iter()
            .map(|f| f.key.unwrap_or(u64::MAX))
            .collect();
        Ok(reader)
    }

    /// The whole input.
    pub fn data(&self) -> &'a [u8] {
        self.data
    }

    /// The DDR's leader.
    pub fn leader(&self) -> &Leader {
        &self.leader
    }

    /// The file control field (tag `0000`), if present, as stored.
    pub fn control_field(&self) -> Option<&'a [u8]> {
        self.control_field
    }

    /// The field descriptions, in DDR order (without the file control field).
    pub fn field_descs(&self) -> &[FieldDesc<'a>] {
        &self.fields
    }

    /// The description of the field with the given tag.
    pub fn field_desc(&self, tag: &[u8]) -> Option<&FieldDesc<'a>> {
        match pack(tag) {
            Some(key) => {
                let i = self.keys.iter().position(|&k| k == key)?;
                self.fields.get(i)
            }
            None => self.fields.iter().find(|f| f.tag == tag),
        }
    }

    /// The data records, in file order. A record whose directory is malformed is yielded as
    /// an error and iteration goes on with the next record when the record's length (from its
    /// leader) says where that starts; after any other error (a malformed leader, data ending
    /// inside a record) iteration stops, and [`Records::stopped`] tells which happened.
    pub fn records(&self) -> Records<'_, 'a> {
        Records {
            reader: self,
            pos: self.ddr_len,
            index: 1,
            reuse: None,
            resume: None,
            failed: false,
        }
    }
}

/// Adds `base` to the offset of a format error.
fn at(e: Error, base: usize) -> Error {
    match e {
        Error::Format {
            file,
            record,
            rcid,
            field,
            offset,
            kind,
        } => Error::Format {
            file,
            record,
            rcid,
            field,
            offset: offset + base as u64,
            kind,
        },
        other => other,
    }
}

/// The directory bytes (without their terminator) of a record whose leader is `leader`.
fn directory<'a>(record: &'a [u8], leader: &Leader, offset: usize) -> Result<&'a [u8]> {
    let end = leader.base_address - 1;
    let dir = slice(record, offset, LEADER_LEN, end - LEADER_LEN)?;
    if record.get(end) != Some(&FIELD_TERMINATOR) {
        return Err(Error::format(
            offset + end,
            FormatErrorKind::BadDirectory("the directory does not end with a field terminator"),
        ));
    }
    if dir.len() % leader.entry_len() != 0 {
        return Err(Error::format(
            offset + LEADER_LEN,
            FormatErrorKind::BadDirectory("the directory is not a whole number of entries"),
        ));
    }
    Ok(dir)
}

/// Iterates directory entries as (tag, position, length); offsets in errors are relative to
/// the start of the directory.
struct Entries<'a> {
    dir: &'a [u8],
    pos: usize,
    sizes: (usize, usize, usize),
}

impl<'a> Entries<'a> {
    fn new(dir: &'a [u8], leader: &Leader) -> Self {
        Entries {
            dir,
            pos: 0,
            sizes: (leader.size_tag, leader.size_length, leader.size_position),
        }
    }
}

impl<'a> Iterator for Entries<'a> {
    type Item = Result<(&'a [u8], usize, usize)>;

    fn next(&mut self) -> Option<Self::Item> {
        let (st, sl, sp) = self.sizes;
        let entry = self.dir.get(self.pos..self.pos + st + sl + sp)?;
        let at = self.pos;
        self.pos += st + sl + sp;
        let tag = &entry[..st];
        let len = ascii_number(&entry[st..st + sl]);
        let pos = ascii_number(&entry[st + sl..]);
        Some(match (len, pos) {
            (Some(len), Some(pos)) => Ok((tag, pos, len)),
            _ => Err(Error::format(
                at,
                FormatErrorKind::BadDirectory("a field length or position is not a number"),
            )
            .with_field(FieldTag::new(tag))),
        })
    }
}

/// The layout of an `R` record, reused by all following records.
#[derive(Debug, Clone, Copy)]
struct Reuse<'a> {
    leader: Leader,
    directory: &'a [u8],
    area_len: usize,
}

/// Iterator over the data records of a [`Reader`].
#[derive(Debug, Clone)]
pub struct Records<'r, 'a> {
    reader: &'r Reader<'a>,
    pos: usize,
    index: u32,
    reuse: Option<Reuse<'a>>,
    /// Where the next record starts after the current one failed, when that is known.
    resume: Option<usize>,
    failed: bool,
}

impl<'r, 'a> Records<'r, 'a> {
    /// True once an error has stopped the iteration: the position of the next record is not
    /// known (a malformed leader, a record whose length cannot be worked out, data ending
    /// inside a record). An error confined to one record leaves this false.
    pub fn stopped(&self) -> bool {
        self.failed
    }

    fn read(&mut self) -> Result<Record<'r, 'a>> {
        let data = self.reader.data;
        let offset = self.pos;
        let (leader, directory, area_offset, area_len) = match self.reuse {
            Some(r) => (r.leader, r.directory, offset, r.area_len),
            None => {
                let leader = Leader::parse(data, offset)?;
                if !matches!(leader.leader_id, b'D' | b'R') {
                    return Err(Error::format(
                        offset + 6,
                        FormatErrorKind::BadLeader("the leader identifier is not D or R"),
                    ));
                }
                let head = slice(data, 0, offset, leader.base_address)?;
                let dir = match directory(head, &leader, offset) {
                    Ok(d) => d,
                    Err(e) => {
                        // The leader still says where the next record starts, unless this
                        // record's layout was to be reused by the following ones.
                        if leader.leader_id == b'D' && leader.record_length != 0 {
                            self.resume = offset.checked_add(leader.record_length);
                        }
                        return Err(e);
                    }
                };
                let area_len = if leader.record_length == 0 {
                    // A zero record length: the record ends where its last field ends.
                    let mut end = 0usize;
                    for e in Entries::new(dir, &leader) {
                        let (_, pos, len) = e.map_err(|e| at(e, offset + LEADER_LEN))?;
                        end = end.max(pos.saturating_add(len));
                    }
                    end
                } else {
                    leader.record_length - leader.base_address
                };
                if leader.leader_id == b'R' {
                    self.reuse = Some(Reuse {
                        leader,
                        directory: dir,
                        area_len,
                    });
                }
                (leader, dir, offset + leader.base_address, area_len)
            }
        };
        let area = slice(data, 0, area_offset, area_len)?;
        // Check every entry once: a field that cannot be read (its entry is malformed or
        // points outside the field area, or the DDR does not describe its tag) is left out
        // by `Record::fields` and listed by `Record::skipped_fields`.
        let skipped = Entries::new(directory, &leader).any(|e| match e {
            Ok((tag, pos, len)) => {
                entry_data(area, pos, len).is_none() || self.reader.field_desc(tag).is_none()
            }
            Err(_) => true,
        });
        let record = Record {
            reader: self.reader,
            index: self.index,
            offset,
            leader,
            directory,
            area,
            area_offset,
            skipped,
        };
        if area_len == 0 && self.reuse.is_some() {
            return Err(Error::format(
                offset,
                FormatErrorKind::BadLeader("a reused record layout has no field area"),
            ));
        }
        self.pos = area_offset + area_len;
        self.index += 1;
        Ok(record)
    }
}

impl<'r, 'a> Iterator for Records<'r, 'a> {
    type Item = Result<Record<'r, 'a>>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed || self.pos >= self.reader.data.len() {
            return None;
        }
        let index = self.index;
        let r = self.read().map_err(|e| e.with_record(index));
        if r.is_err() {
            match self.resume.take() {
                Some(next) => {
                    self.pos = next;
                    self.index += 1;
                }
                None => self.failed = true,
            }
        }
        Some(r)
    }
}

/// One data record: a directory and the fields it points to.
#[derive(Debug, Clone, Copy)]
pub struct Record<'r, 'a> {
    reader: &'r Reader<'a>,
    index: u32,
    offset: usize,
    leader: Leader,
    directory: &'a [u8],
    area: &'a [u8],
    area_offset: usize,
    /// True when some directory entry is left out of `fields` (see `skipped_fields`).
    skipped: bool,
}

/// The data of the directory entry at `pos`, `len` of a field area, when it lies inside.
#[inline]
fn entry_data(area: &[u8], pos: usize, len: usize) -> Option<&[u8]> {
    area.get(pos..pos.checked_add(len)?)
}

impl<'r, 'a> Record<'r, 'a> {
    /// Index of the record in the file (the DDR is record 0).
    pub fn index(&self) -> u32 {
        self.index
    }

    /// Byte offset of the record in the file.
    pub fn offset(&self) -> usize {
        self.offset
    }

    /// The record's leader (for a record after an `R` record, the reused leader).
    pub fn leader(&self) -> &Leader {
        &self.leader
    }

    /// The fields of the record, in directory order; a field that cannot be read is left
    /// out (see [`Record::skipped_fields`]).
    pub fn fields(&self) -> Fields<'r, 'a> {
        Fields {
            record: *self,
            entries: Entries::new(self.directory, &self.leader),
        }
    }

    /// The first field with the given tag.
    pub fn field(&self, tag: &[u8]) -> Option<Field<'r, 'a>> {
        self.fields().find(|f| f.tag == tag)
    }

    /// The number of directory entries (fields), skipped ones included.
    pub fn field_count(&self) -> usize {
        self.directory.len() / self.leader.entry_len()
    }

    /// The directory entries that [`Record::fields`] leaves out, each as the error reading it
    /// would be (naming the record, the field and the byte offset): a field whose tag the DDR
    /// does not describe ([`FormatErrorKind::UndescribedField`]), a field that lies outside
    /// the record's field area, or an entry whose length or position is not a number. Empty,
    /// without allocating, for a well-formed record.
    pub fn skipped_fields(&self) -> Vec<Error> {
        if !self.skipped {
            return Vec::new();
        }
        let dir_offset = self.offset + LEADER_LEN;
        Entries::new(self.directory, &self.leader)
            .filter_map(|e| {
                let e = match e {
                    Err(e) => at(e, dir_offset),
                    Ok((tag, pos, len)) => match entry_data(self.area, pos, len) {
                        None => match slice(self.area, self.area_offset, pos, len) {
                            Err(e) => e.with_field(FieldTag::new(tag)),
                            Ok(_) => return None,
                        },
                        Some(_) if self.reader.field_desc(tag).is_none() => {
                            Error::format(self.area_offset + pos, FormatErrorKind::UndescribedField)
                                .with_field(FieldTag::new(tag))
                        }
                        Some(_) => return None,
                    },
                };
                Some(e.with_record(self.index))
            })
            .collect()
    }
}

/// Iterator over the fields of a [`Record`].
#[derive(Debug, Clone)]
pub struct Fields<'r, 'a> {
    record: Record<'r, 'a>,
    entries: Entries<'a>,
}

impl std::fmt::Debug for Entries<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Entries").field("pos", &self.pos).finish()
    }
}

impl Clone for Entries<'_> {
    fn clone(&self) -> Self {
        Entries {
            dir: self.dir,
            pos: self.pos,
            sizes: self.sizes,
        }
    }
}

impl<'r, 'a> Iterator for Fields<'r, 'a> {
    type Item = Field<'r, 'a>;

    fn next(&mut self) -> Option<Self::Item> {
        // Entries that cannot be read are skipped here and listed by `skipped_fields`.
        loop {
            let Ok((tag, pos, len)) = self.entries.next()? else {
                continue;
            };
            let Some(raw) = entry_data(self.record.area, pos, len) else {
                continue;
            };
            let Some(desc) = self.record.reader.field_desc(tag) else {
                continue;
            };
            return Some(Field::new(
                desc,
                tag,
                raw,
                self.record.area_offset + pos,
                self.record.index,
            ));
        }
    }
}

/// One field of a data record, with its description.
#[derive(Debug, Clone, Copy)]
pub struct Field<'r, 'a> {
    desc: &'r FieldDesc<'a>,
    tag: &'a [u8],
    raw: &'a [u8],
    body: &'a [u8],
    offset: usize,
    record: u32,
    wide: bool,
}

impl<'r, 'a> Field<'r, 'a> {
    fn new(
        desc: &'r FieldDesc<'a>,
        tag: &'a [u8],
        raw: &'a [u8],
        offset: usize,
        record: u32,
    ) -> Self {
        let body = raw.strip_suffix(&[FIELD_TERMINATOR]).unwrap_or(raw);
        Field {
            desc,
            tag,
            raw,
            body,
            offset,
            record,
            wide: false,
        }
    }

    /// The same field, reading variable-length character subfields as 2-byte characters
    /// (S-57 lexical level 2, UCS-2): their unit terminator is then `1F 00` at an even offset,
    /// and the field terminator `1E 00`.
    #[must_use]
    pub fn with_wide_text(mut self, wide: bool) -> Self {
        self.wide = wide;
        self.body = if wide {
            self.raw
                .strip_suffix(&[FIELD_TERMINATOR, 0])
                .or_else(|| self.raw.strip_suffix(&[FIELD_TERMINATOR]))
                .unwrap_or(self.raw)
        } else {
            self.raw
                .strip_suffix(&[FIELD_TERMINATOR])
                .unwrap_or(self.raw)
        };
        self
    }

    /// The field tag.
    pub fn tag(&self) -> &'a [u8] {
        self.tag
    }

    /// The field's description from the DDR.
    pub fn desc(&self) -> &'r FieldDesc<'a> {
        self.desc
    }

    /// The field's data without its field terminator.
    pub fn data(&self) -> &'a [u8] {
        self.body
    }

    /// Byte offset of the field's data in the file.
    pub fn offset(&self) -> usize {
        self.offset
    }

    /// Index of the record holding this field.
    pub fn record_index(&self) -> u32 {
        self.record
    }

    #[cold]
    fn error(&self, pos: usize, kind: FormatErrorKind) -> Error {
        Error::format(self.offset + pos, kind)
            .with_field(FieldTag::new(self.tag))
            .with_record(self.record)
    }

    /// The (start, end, next) byte positions of subfield `format` read at `pos`.
    #[inline]
    fn span(&self, format: Format, pos: usize) -> Result<(usize, usize, usize)> {
        let data = self.body;
        if let Some(w) = format.fixed_width() {
            let end = pos.checked_add(w).filter(|&e| e <= data.len());
            return match end {
                Some(end) => Ok((pos, end, end)),
                None => Err(self.error(
                    pos,
                    FormatErrorKind::UnexpectedEof {
                        needed: w,
                        available: data.len().saturating_sub(pos),
                    },
                )),
            };
        }
        let rest = data.get(pos..).unwrap_or_default();
        if self.wide && matches!(format, Format::Char(None)) {
            let mut i = 0;
            while i + 1 < rest.len() {
                if matches!(rest[i], UNIT_TERMINATOR | FIELD_TERMINATOR) && rest[i + 1] == 0 {
                    return Ok((pos, pos + i, pos + i + 2));
                }
                i += 2;
            }
            Ok((pos, pos + rest.len(), pos + rest.len()))
        } else {
            match rest
                .iter()
                .position(|&b| b == UNIT_TERMINATOR || b == FIELD_TERMINATOR)
            {
                Some(i) => Ok((pos, pos + i, pos + i + 1)),
                None => Ok((pos, pos + rest.len(), pos + rest.len())),
            }
        }
    }

    /// Reads subfield `index` at `pos`: its value and the position after it.
    #[inline]
    fn read(&self, index: usize, pos: usize) -> Result<(Value<'a>, usize)> {
        let format = match self.desc.subfields.get(index) {
            Some(s) => s.format,
            None => return Err(self.error(pos, FormatErrorKind::BadSubfield("no such subfield"))),
        };
        let (start, end, next) = self.span(format, pos)?;
        let bytes = self.body.get(start..end).unwrap_or_default();
        let value = match format {
            Format::Char(_) => Value::Text(bytes),
            Format::Integer(_) | Format::Real(_) => Value::Number(bytes),
            Format::Bits(_) | Format::Skip(_) => Value::Bits(bytes),
            Format::Binary { kind, .. } => binary(kind, bytes),
        };
        Ok((value, next))
    }

    /// Position after the subfields `range`, read from `pos`.
    fn skip(&self, range: std::ops::Range<usize>, mut pos: usize) -> Result<usize> {
        for i in range {
            let format = self
                .desc
                .subfields
                .get(i)
                .map_or(Format::Skip(0), |s| s.format);
            pos = self.span(format, pos)?.2;
        }
        Ok(pos)
    }

    /// The value of subfield `index` (see [`FieldDesc::index_of`]); for a repeated subfield,
    /// its first occurrence. `None` when a repeated field has no group at all.
    ///
    /// # Errors
    /// [`Error::Format`] when the data ends inside the subfield or a subfield before it.
    pub fn value(&self, index: usize) -> Result<Option<Value<'a>>> {
        let Some(sub) = self.desc.subfields.get(index) else {
            return Ok(None);
        };
        let in_repeat = self.desc.repeat_start.is_some_and(|r| index >= r);
        if in_repeat {
            return match self.groups().next() {
                Some(g) => g?.value(index),
                None => Ok(None),
            };
        }
        let pos = match sub.offset {
            Some(o) => o,
            None => self.skip(0..index, 0)?,
        };
        self.read(index, pos).map(|(v, _)| Some(v))
    }

    /// The value of the subfield labelled `label` (its first occurrence); `None` when the
    /// field has no such subfield.
    ///
    /// # Errors
    /// As [`Field::value`].
    pub fn get(&self, label: &str) -> Result<Option<Value<'a>>> {
        match self.desc.index_of(label) {
            Some(i) => self.value(i),
            None => Ok(None),
        }
    }

    /// The repeated groups of the field (e.g. one per coordinate pair of SG2D). A field
    /// without a repeated set has exactly one group, covering all its subfields.
    pub fn groups(&self) -> Groups<'r, 'a> {
        let start = match (self.desc.repeat_start, self.desc.prefix_width) {
            (None, _) => Ok(0),
            (Some(_), Some(w)) => Ok(w),
            (Some(r), None) => self.skip(0..r, 0),
        };
        Groups {
            field: *self,
            pos: start,
            done: self.desc.repeat_start.is_none() && self.desc.subfields.is_empty(),
        }
    }

    /// Every subfield of the field in order, repeated groups included: `(index, value)`.
    pub fn subfields(&self) -> Subfields<'r, 'a> {
        Subfields {
            field: *self,
            index: 0,
            pos: 0,
            failed: false,
        }
    }

    /// The data of the repeated groups (after the fixed prefix) when the prefix has a fixed
    /// width: with [`FieldDesc::group_width`] this allows reading fixed-width groups with
    /// `chunks_exact` on hot paths.
    pub fn repeat_data(&self) -> Option<&'a [u8]> {
        self.desc.repeat_start?;
        self.body.get(self.desc.prefix_width?..)
    }
}

#[inline]
fn binary(kind: u8, bytes: &[u8]) -> Value<'_> {
    let mut v = 0u64;
    for (i, &b) in bytes.iter().enumerate().take(8) {
        v |= u64::from(b) << (8 * i);
    }
    let bits = bytes.len().min(8) * 8;
    match kind {
        2 => {
            let shift = 64 - bits as u32;
            Value::Int(((v << shift) as i64) >> shift)
        }
        4 => {
            if bits == 32 {
                Value::Float(f64::from(f32::from_bits(v as u32)))
            } else {
                Value::Float(f64::from_bits(v))
            }
        }
        _ => Value::UInt(v),
    }
}

/// Iterator over the repeated groups of a [`Field`]. Iteration stops after the first error.
#[derive(Debug)]
pub struct Groups<'r, 'a> {
    field: Field<'r, 'a>,
    pos: Result<usize>,
    done: bool,
}

impl<'r, 'a> Iterator for Groups<'r, 'a> {
    type Item = Result<Group<'r, 'a>>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let start = match &self.pos {
            Ok(p) => *p,
            Err(_) => {
                self.done = true;
                let err = std::mem::replace(&mut self.pos, Ok(0));
                return err.err().map(Err);
            }
        };
        let field = self.field;
        let desc = field.desc;
        if desc.repeat_start.is_none() {
            self.done = true;
            return Some(Ok(Group { field, start }));
        }
        if start >= field.body.len() {
            self.done = true;
            return None;
        }
        let next = match desc.group_width {
            Some(w) => match start.checked_add(w).filter(|&e| e <= field.body.len()) {
                Some(e) => Ok(e),
                None => Err(field.error(
                    start,
                    FormatErrorKind::UnexpectedEof {
                        needed: w,
                        available: field.body.len() - start,
                    },
                )),
            },
            None => field.skip(desc.section(), start),
        };
        match next {
            Ok(n) => {
                self.pos = Ok(n);
                Some(Ok(Group { field, start }))
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// One repeated group of a field (or the whole field when it does not repeat).
#[derive(Debug, Clone, Copy)]
pub struct Group<'r, 'a> {
    field: Field<'r, 'a>,
    start: usize,
}

impl<'r, 'a> Group<'r, 'a> {
    /// The value of subfield `index` in this group (a subfield before the repeated set is read
    /// from the field's prefix).
    ///
    /// # Errors
    /// [`Error::Format`] when the data ends inside the group.
    pub fn value(&self, index: usize) -> Result<Option<Value<'a>>> {
        let desc = self.field.desc;
        let Some(sub) = desc.subfields.get(index) else {
            return Ok(None);
        };
        let Some(first) = desc.repeat_start else {
            return self.field.value(index);
        };
        if index < first {
            return self.field.value(index);
        }
        let pos = match sub.offset {
            Some(o) => self.start + o,
            None => self.field.skip(first..index, self.start)?,
        };
        self.field.read(index, pos).map(|(v, _)| Some(v))
    }

    /// The value of the subfield labelled `label` in this group.
    ///
    /// # Errors
    /// As [`Group::value`].
    pub fn get(&self, label: &str) -> Result<Option<Value<'a>>> {
        match self.field.desc.index_of(label) {
            Some(i) => self.value(i),
            None => Ok(None),
        }
    }

    /// Byte position of the group inside the field's data.
    pub fn position(&self) -> usize {
        self.start
    }
}

/// Iterator over every subfield of a [`Field`]: `(subfield index, value)`.
#[derive(Debug, Clone)]
pub struct Subfields<'r, 'a> {
    field: Field<'r, 'a>,
    index: usize,
    pos: usize,
    failed: bool,
}

impl<'a> Iterator for Subfields<'_, 'a> {
    type Item = Result<(usize, Value<'a>)>;

    fn next(&mut self) -> Option<Self::Item> {
        let desc = self.field.desc;
        if self.failed || desc.subfields.is_empty() {
            return None;
        }
        if self.index >= desc.subfields.len() {
            let r = desc.repeat_start?;
            if self.pos >= self.field.body.len() {
                return None;
            }
            self.index = r;
        } else if self.pos >= self.field.body.len()
            && desc.repeat_start.is_some_and(|r| self.index == r)
        {
            return None;
        }
        let index = self.index;
        match self.field.read(index, self.pos) {
            Ok((v, next)) => {
                self.pos = next;
                self.index += 1;
                Some(Ok((index, v)))
            }
            Err(e) => {
                self.failed = true;
                Some(Err(e))
            }
        }
    }
}

#[cfg(test)]
mod tests;
