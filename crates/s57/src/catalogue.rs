//! The S-57 object and attribute catalogue (IHO S-57 Appendix A), embedded at build time from
//! the CSV tables in `catalogue/`.

use std::sync::OnceLock;

use crate::codes::{AttributeCode, ObjectClass};

/// One object class of the catalogue.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjectClassDef {
    /// Numeric code (OBJL).
    pub code: u16,
    /// Six-character acronym, e.g. `DEPARE`.
    pub acronym: &'static str,
    /// Human-readable name, e.g. `Depth area`.
    pub name: &'static str,
    /// Class: `G` geo, `M` meta, `C` collection, `$` cartographic.
    pub class: &'static str,
    /// Allowed primitives as listed, e.g. `Line;Area;`.
    pub primitives: &'static str,
}

/// The value type of an attribute in the catalogue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttrType {
    /// `E`: a single enumeration value.
    Enum,
    /// `L`: a comma-separated list of enumeration values.
    List,
    /// `F`: a float.
    Float,
    /// `I`: an integer.
    Integer,
    /// `A`: coded string.
    Coded,
    /// `S`: free text.
    Text,
}

/// One attribute of the catalogue.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AttributeDef {
    /// Numeric code (ATTL).
    pub code: u16,
    /// Six-character acronym, e.g. `DRVAL1`.
    pub acronym: &'static str,
    /// Human-readable name.
    pub name: &'static str,
    /// Value type.
    pub kind: AttrType,
}

/// One enumeration value of an attribute (expected input).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExpectedInput {
    /// Attribute code.
    pub attribute: u16,
    /// Enumeration value.
    pub id: u32,
    /// Its meaning, e.g. `land area` for WATLEV…
    pub meaning: &'static str,
}

const OBJECT_CSV: &str = include_str!("../catalogue/s57objectclasses.csv");
const ATTRIBUTE_CSV: &str = include_str!("../catalogue/s57attributes.csv");
const EXPECTED_CSV: &str = include_str!("../catalogue/s57expectedinput.csv");

struct Tables {
    objects: Vec<ObjectClassDef>,
    attributes: Vec<AttributeDef>,
    expected: Vec<ExpectedInput>,
}

/// Splits one CSV line into fields, honouring double quotes (with `""` as an escaped quote only
/// where the tables use it; the embedded tables contain no escaped quotes).
fn split_csv(line: &'static str) -> Vec<&'static str> {
    let mut out = Vec::new();
    let bytes = line.as_bytes();
    let mut i = 0;
    while i <= bytes.len() {
        if i < bytes.len() && bytes[i] == b'"' {
            let start = i + 1;
            let end = line[start..].find('"').map_or(line.len(), |p| start + p);
            out.push(&line[start..end]);
            i = end + 1;
            // skip to the comma after the closing quote
            while i < bytes.len() && bytes[i] != b',' {
                i += 1;
            }
            i += 1;
        } else {
            let end = line[i..].find(',').map_or(line.len(), |p| i + p);
            out.push(&line[i..end]);
            i = end + 1;
        }
    }
    out
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let rows = |csv: &'static str| {
            csv.lines()
                .skip(1)
                .map(|l| l.trim_end_matches('\r'))
                .filter(|l| !l.is_empty())
                .map(split_csv)
                .collect::<Vec<_>>()
        };
        let objects = rows(OBJECT_CSV)
            .into_iter()
            .filter_map(|f| {
                Some(ObjectClassDef {
                    code: f.first()?.parse().ok()?,
                    name: f.get(1)?,
                    acronym: f.get(2)?,
                    class: f.get(6).copied().unwrap_or(""),
                    primitives: f.get(7).copied().unwrap_or(""),
                })
            })
            .collect();
        let attributes = rows(ATTRIBUTE_CSV)
            .into_iter()
            .filter_map(|f| {
                let kind = match *f.get(3)? {
                    "E" => AttrType::Enum,
                    "L" => AttrType::List,
                    "F" => AttrType::Float,
                    "I" => AttrType::Integer,
                    "A" => AttrType::Coded,
                    _ => AttrType::Text,
                };
                Some(AttributeDef {
                    code: f.first()?.parse().ok()?,
                    name: f.get(1)?,
                    acronym: f.get(2)?,
                    kind,
                })
            })
            .collect();
        let expected = rows(EXPECTED_CSV)
            .into_iter()
            .filter_map(|f| {
                Some(ExpectedInput {
                    attribute: f.first()?.parse().ok()?,
                    id: f.get(1)?.parse().ok()?,
                    meaning: f.get(2)?,
                })
            })
            .collect();
        Tables {
            objects,
            attributes,
            expected,
        }
    })
}

/// The catalogue entry of an object class.
pub fn object_class(class: ObjectClass) -> Option<&'static ObjectClassDef> {
    tables().objects.iter().find(|o| o.code == class.0)
}

/// The catalogue entry of an object class by acronym (case-sensitive, e.g. `DEPARE`).
pub fn object_class_by_acronym(acronym: &str) -> Option<&'static ObjectClassDef> {
    tables().objects.iter().find(|o| o.acronym == acronym)
}

/// The catalogue entry of an attribute.
pub fn attribute(code: AttributeCode) -> Option<&'static AttributeDef> {
    tables().attributes.iter().find(|a| a.code == code.0)
}

/// The catalogue entry of an attribute by acronym.
pub fn attribute_by_acronym(acronym: &str) -> Option<&'static AttributeDef> {
    tables().attributes.iter().find(|a| a.acronym == acronym)
}

/// The meaning of an enumeration value of an attribute, e.g. WATLEV 3 → `always submerged`.
pub fn meaning(code: AttributeCode, id: u32) -> Option<&'static str> {
    tables()
        .expected
        .iter()
        .find(|e| e.attribute == code.0 && e.id == id)
        .map(|e| e.meaning)
}

/// All object classes of the catalogue.
pub fn object_classes() -> &'static [ObjectClassDef] {
    &tables().objects
}

/// All attributes of the catalogue.
pub fn attributes() -> &'static [AttributeDef] {
    &tables().attributes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_codes_resolve() {
        assert_eq!(ObjectClass::DEPARE.acronym(), Some("DEPARE"));
        assert_eq!(ObjectClass::M_COVR.acronym(), Some("M_COVR"));
        assert_eq!(AttributeCode::DRVAL1.acronym(), Some("DRVAL1"));
        assert_eq!(
            attribute(AttributeCode::DRVAL1).map(|a| a.kind),
            Some(AttrType::Float)
        );
        assert_eq!(
            attribute(AttributeCode::WATLEV).map(|a| a.kind),
            Some(AttrType::Enum)
        );
        assert_eq!(
            object_class_by_acronym("BCNCAR").map(|o| o.name),
            Some("Beacon, cardinal")
        );
        assert_eq!(ObjectClass(9999).to_string(), "9999");
        assert!(object_classes().len() > 280);
        assert!(attributes().len() > 480);
    }
}
