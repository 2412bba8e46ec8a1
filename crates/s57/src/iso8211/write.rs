//! A small ISO 8211 writer, for building test inputs from readable parts rather than hex
//! blobs (and for tools that need a valid file to start from).
//!
//! ```
//! use encroute_s57::iso8211::write::{FieldData, FileBuilder};
//!
//! let mut file = FileBuilder::new();
//! file.describe("0001", "0100;&   ", "Record identifier", "", "(b12)");
//! file.describe("SG2D", "2500;&   ", "2-D coordinates", "*YCOO!XCOO", "(2b24)");
//! file.record(&[
//!     ("0001", FieldData::new().b12(1).end()),
//!     ("SG2D", FieldData::new().b24(-1).b24(0x1E1E_1E1E).end()),
//! ]);
//! let bytes = file.build();
//! assert_eq!(&bytes[5..7], b"3L");
//! ```

/// The bytes of one field, built subfield by subfield (binary numbers little-endian).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FieldData(Vec<u8>);

impl FieldData {
    /// Empty field data.
    pub fn new() -> Self {
        Self::default()
    }

    /// A `b11` subfield.
    #[must_use]
    pub fn b11(mut self, v: u8) -> Self {
        self.0.push(v);
        self
    }

    /// A `b12` subfield.
    #[must_use]
    pub fn b12(mut self, v: u16) -> Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `b14` subfield.
    #[must_use]
    pub fn b14(mut self, v: u32) -> Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `b24` subfield.
    #[must_use]
    pub fn b24(mut self, v: i32) -> Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `b48` subfield.
    #[must_use]
    pub fn b48(mut self, v: f64) -> Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `B(40)` record name: RCNM then RCID.
    #[must_use]
    pub fn name(self, rcnm: u8, rcid: u32) -> Self {
        self.b11(rcnm).b14(rcid)
    }

    /// A `B(64)` long name: AGEN, FIDN, FIDS.
    #[must_use]
    pub fn lnam(self, agen: u16, fidn: u32, fids: u16) -> Self {
        self.b12(agen).b14(fidn).b12(fids)
    }

    /// A variable-length text subfield followed by its unit terminator.
    #[must_use]
    pub fn text(self, s: &str) -> Self {
        self.bytes(s.as_bytes()).bytes(&[super::UNIT_TERMINATOR])
    }

    /// A variable-length text subfield in UCS-2 little-endian (lexical level 2) followed by
    /// the 2-byte unit terminator.
    #[must_use]
    pub fn text_ucs2(mut self, s: &str) -> Self {
        for unit in s.encode_utf16() {
            self.0.extend_from_slice(&unit.to_le_bytes());
        }
        self.bytes(&[super::UNIT_TERMINATOR, 0])
    }

    /// A fixed-width text subfield (no terminator).
    #[must_use]
    pub fn fixed(self, s: &str) -> Self {
        self.bytes(s.as_bytes())
    }

    /// Raw bytes.
    #[must_use]
    pub fn bytes(mut self, b: &[u8]) -> Self {
        self.0.extend_from_slice(b);
        self
    }

    /// The field's bytes, with the field terminator appended.
    pub fn end(mut self) -> Vec<u8> {
        self.0.push(super::FIELD_TERMINATOR);
        self.0
    }

    /// The field's bytes as they are, without a terminator.
    pub fn into_bytes(self) -> Vec<u8> {
        self.0
    }
}

#[derive(Debug, Clone)]
struct Desc {
    tag: String,
    bytes: Vec<u8>,
}

#[derive(Debug, Clone)]
enum Rec {
    Normal {
        leader_id: u8,
        zero_length: bool,
        fields: Vec<(String, Vec<u8>)>,
    },
    /// A field area only, for the records after an `R` record.
    Reused(Vec<u8>),
}

/// Builds an ISO 8211 file: a DDR from field descriptions, then data records.
#[derive(Debug, Clone, Default)]
pub struct FileBuilder {
    descs: Vec<Desc>,
    records: Vec<Rec>,
}

fn digits(n: usize) -> usize {
    n.to_string().len()
}

/// Leader and directory for fields of the given tags and lengths, field area appended.
fn record_bytes(fields: &[(String, Vec<u8>)], ddr: bool, leader_id: u8, zero_len: bool) -> Vec<u8> {
    let max_len = fields.iter().map(|f| f.1.len()).max().unwrap_or(0);
    let total: usize = fields.iter().map(|f| f.1.len()).sum();
    let size_len = digits(max_len).max(1);
    let size_pos = digits(total).max(1);
    let entry = 4 + size_len + size_pos;
    let base = 24 + entry * fields.len() + 1;
    let length = base + total;
    let mut out = Vec::with_capacity(length);
    let len_text = if zero_len {
        "00000".to_owned()
    } else {
        format!("{length:05}")
    };
    out.extend_from_slice(len_text.as_bytes());
    if ddr {
        out.extend_from_slice(b"3LE1 09");
    } else {
        out.push(b' ');
        out.push(leader_id);
        out.extend_from_slice(b"     ");
    }
    out.extend_from_slice(format!("{base:05}").as_bytes());
    out.extend_from_slice(if ddr { b" ! " } else { b"   " });
    out.extend_from_slice(format!("{size_len}{size_pos}04").as_bytes());
    let mut pos = 0;
    for (tag, data) in fields {
        out.extend_from_slice(tag.as_bytes());
        out.extend_from_slice(format!("{:0w$}", data.len(), w = size_len).as_bytes());
        out.extend_from_slice(format!("{pos:0w$}", w = size_pos).as_bytes());
        pos += data.len();
    }
    out.push(super::FIELD_TERMINATOR);
    for (_, data) in fields {
        out.extend_from_slice(data);
    }
    out
}

impl FileBuilder {
    /// An empty file (a DDR holding only the file control field).
    pub fn new() -> Self {
        Self::default()
    }

    /// Describes a field: tag (4 characters), field controls (9 characters, e.g.
    /// `1600;&   `), name, array descriptor (labels, `*` before the repeated set) and format
    /// controls (e.g. `(b12,A)`).
    pub fn describe(&mut self, tag: &str, controls: &str, name: &str, labels: &str, formats: &str) {
        let mut bytes = controls.as_bytes().to_vec();
        bytes.extend_from_slice(name.as_bytes());
        bytes.push(super::UNIT_TERMINATOR);
        bytes.extend_from_slice(labels.as_bytes());
        bytes.push(super::UNIT_TERMINATOR);
        bytes.extend_from_slice(formats.as_bytes());
        bytes.push(super::FIELD_TERMINATOR);
        self.descs.push(Desc {
            tag: tag.to_owned(),
            bytes,
        });
    }

    /// Adds a data record (leader identifier `D`) with the given fields (tag, bytes).
    pub fn record(&mut self, fields: &[(&str, Vec<u8>)]) {
        self.record_with(b'D', false, fields);
    }

    /// Adds a data record with the given leader identifier (`D` or `R`), and a record
    /// length of `00000` in its leader when `zero_length` is set.
    pub fn record_with(&mut self, leader_id: u8, zero_length: bool, fields: &[(&str, Vec<u8>)]) {
        self.records.push(Rec::Normal {
            leader_id,
            zero_length,
            fields: fields
                .iter()
                .map(|(t, d)| ((*t).to_owned(), d.clone()))
                .collect(),
        });
    }

    /// Adds a record that reuses the leader and directory of the last `R` record: only its
    /// field area is written (the fields must have the lengths of that record's fields).
    pub fn reused_record(&mut self, fields: &[Vec<u8>]) {
        self.records.push(Rec::Reused(fields.concat()));
    }

    /// The file's bytes.
    pub fn build(&self) -> Vec<u8> {
        let mut ddr_fields = vec![("0000".to_owned(), b"0000;&   \x1e".to_vec())];
        ddr_fields.extend(self.descs.iter().map(|d| (d.tag.clone(), d.bytes.clone())));
        let mut out = record_bytes(&ddr_fields, true, b'L', false);
        for rec in &self.records {
            match rec {
                Rec::Normal {
                    leader_id,
                    zero_length,
                    fields,
                } => out.extend(record_bytes(fields, false, *leader_id, *zero_length)),
                Rec::Reused(area) => out.extend_from_slice(area),
            }
        }
        out
    }
}
