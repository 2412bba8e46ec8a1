//! Text in S-57 lexical levels (DSSI AALL for ATTF, NALL for NATF), decoded to UTF-8.
//!
//! | level | encoding | unit terminator |
//! |---|---|---|
//! | 0 | ASCII (IRV of ISO 646) | `1F` |
//! | 1 | ISO 8859-1 (Latin-1) | `1F` |
//! | 2 | UCS-2 (ISO 10646 BMP), little-endian | `1F 00` |
//!
//! Level 0 text with bytes above 0x7F is read as Latin-1 rather than rejected, so nothing the
//! chart says is lost; unpaired UCS-2 surrogates and a trailing odd byte become U+FFFD.

/// A lexical level of S-57 text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LexicalLevel {
    /// Level 0: ASCII.
    #[default]
    Ascii,
    /// Level 1: ISO 8859-1.
    Latin1,
    /// Level 2: UCS-2 little-endian, 2 bytes per character.
    Ucs2,
}

impl LexicalLevel {
    /// The level for a DSSI AALL/NALL value; unknown values read as level 1 (a superset of
    /// level 0), since one byte per character is what every other level uses.
    pub fn from_code(code: u8) -> Self {
        match code {
            0 => Self::Ascii,
            2 => Self::Ucs2,
            _ => Self::Latin1,
        }
    }

    /// True when characters take two bytes (level 2).
    pub fn is_wide(self) -> bool {
        self == Self::Ucs2
    }
}

/// Decodes `bytes` (without terminator) in the given lexical level.
pub fn decode(bytes: &[u8], level: LexicalLevel) -> String {
    match level {
        LexicalLevel::Ascii | LexicalLevel::Latin1 => {
            if bytes.is_ascii() {
                // ASCII is valid UTF-8 as it is (so the conversion cannot fail).
                std::str::from_utf8(bytes)
                    .map(str::to_owned)
                    .unwrap_or_default()
            } else {
                bytes.iter().map(|&b| char::from(b)).collect()
            }
        }
        LexicalLevel::Ucs2 => {
            let units = bytes.chunks(2).map(|c| match *c {
                [lo, hi] => u16::from_le_bytes([lo, hi]),
                _ => 0xFFFD,
            });
            char::decode_utf16(units)
                .map(|r| r.unwrap_or(char::REPLACEMENT_CHARACTER))
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_each_level() {
        assert_eq!(decode(b"Baltimore", LexicalLevel::Ascii), "Baltimore");
        assert_eq!(decode(b"\x7f", LexicalLevel::Ascii), "\u{7f}");
        assert_eq!(
            decode(b"Chenal \xe9troit", LexicalLevel::Latin1),
            "Chenal étroit"
        );
        assert_eq!(decode(b"\xe9", LexicalLevel::Ascii), "é");
        assert_eq!(
            decode(&[0xE9, 0, 0x00, 0x1F], LexicalLevel::Ucs2),
            "é\u{1f00}"
        );
        assert_eq!(decode(&[0x41, 0, 0x42], LexicalLevel::Ucs2), "A\u{fffd}");
        assert_eq!(decode(&[0x00, 0xD8], LexicalLevel::Ucs2), "\u{fffd}");
        assert_eq!(LexicalLevel::from_code(2), LexicalLevel::Ucs2);
        assert!(LexicalLevel::from_code(2).is_wide());
    }
}
