//! S-57 records of one cell as decoded from ISO 8211, before geometry is assembled: the
//! semantic layer between the raw ISO 8211 reader and the owned [`crate::Chart`].
//!
//! Coordinates stay as the integers stored in the file; [`DatasetParams::comf`] and
//! [`DatasetParams::somf`] turn them into degrees and metres. Updates are applied to these
//! records (see `update.rs`) before geometry is assembled from them.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Record name (RCNM) of an isolated node.
pub const RCNM_ISOLATED_NODE: u8 = 110;
/// Record name (RCNM) of a connected node.
pub const RCNM_CONNECTED_NODE: u8 = 120;
/// Record name (RCNM) of an edge.
pub const RCNM_EDGE: u8 = 130;
/// Record name (RCNM) of a face.
pub const RCNM_FACE: u8 = 140;
/// Record name (RCNM) of a feature record.
pub const RCNM_FEATURE: u8 = 100;

/// The key of a vector record: its record name (RCNM) and identification number (RCID).
pub type VectorKey = (u8, u32);

/// A fast, deterministic hasher for small integer keys such as [`VectorKey`]: the integers
/// written are packed into one 64-bit word (a `(u8, u32)` key exactly, without collisions),
/// which [`Hasher::finish`] mixes with one 64×64→128-bit multiply whose halves are folded
/// together (the scheme of foldhash and aHash's fallback) and a final xor-shift, so every
/// input bit reaches the low bits the table indexes by. It is not keyed: a crafted file can at worst slow down
/// its own decoding, as with any deterministic hash.
#[derive(Debug, Clone, Copy, Default)]
pub struct KeyHasher(u64);

/// An odd 64-bit constant with well-spread bits (the fractional part of π).
const KEY_MULTIPLIER: u64 = 0x243f_6a88_85a3_08d3;

impl KeyHasher {
    /// Appends the `bits`-bit integer `v`: packed exactly while the word has room, else
    /// mixed in after folding what is there.
    #[inline]
    fn add(&mut self, v: u64, bits: u32) {
        self.0 = if bits < 64 && self.0.leading_zeros() >= bits {
            self.0 << bits | v
        } else {
            fold(self.0 ^ KEY_MULTIPLIER) ^ v
        };
    }
}

/// One folded multiply: the 128-bit product's halves xor-ed.
#[inline]
fn fold(x: u64) -> u64 {
    let full = u128::from(x) * u128::from(KEY_MULTIPLIER);
    (full as u64) ^ ((full >> 64) as u64)
}

impl Hasher for KeyHasher {
    #[inline]
    fn finish(&self) -> u64 {
        // The xor-shift brings the product's best-mixed middle bits down to the low bits.
        let h = fold(self.0);
        h ^ (h >> 32)
    }

    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word.get_mut(..chunk.len())
                .unwrap_or_default()
                .copy_from_slice(chunk);
            self.add(u64::from_le_bytes(word), 64);
        }
    }

    #[inline]
    fn write_u8(&mut self, v: u8) {
        self.add(u64::from(v), 8);
    }

    #[inline]
    fn write_u16(&mut self, v: u16) {
        self.add(u64::from(v), 16);
    }

    #[inline]
    fn write_u32(&mut self, v: u32) {
        self.add(u64::from(v), 32);
    }

    #[inline]
    fn write_u64(&mut self, v: u64) {
        self.add(v, 64);
    }

    #[inline]
    fn write_usize(&mut self, v: usize) {
        self.add(v as u64, 64);
    }
}

/// Builds [`KeyHasher`]s: the hasher of the maps keyed by record identifiers.
pub type BuildKeyHasher = BuildHasherDefault<KeyHasher>;

/// The vector records of a cell by key.
pub type VectorMap = HashMap<VectorKey, VectorRecord, BuildKeyHasher>;

/// Dataset identification (DSID) and structure information (DSSI).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DatasetId {
    /// DSID RCID.
    pub rcid: u32,
    /// Exchange purpose (EXPP): 1 new, 2 revision (update).
    pub expp: u8,
    /// Intended usage (INTU).
    pub intu: u8,
    /// Data set name (DSNM), e.g. `US4MD81M.000`.
    pub dsnm: String,
    /// Edition number (EDTN), as text in the file.
    pub edtn: String,
    /// Update number (UPDN), as text in the file.
    pub updn: String,
    /// Update application date (UADT), `YYYYMMDD`.
    pub uadt: String,
    /// Issue date (ISDT), `YYYYMMDD`.
    pub isdt: String,
    /// Edition number of S-57 (STED), e.g. `03.1`.
    pub sted: String,
    /// Product specification (PRSP).
    pub prsp: u8,
    /// Producing agency (AGEN).
    pub agen: u16,
    /// Comment (COMT).
    pub comt: String,
    /// DSSI data structure (DSTR).
    pub dstr: u8,
    /// DSSI ATTF lexical level (AALL): 0 ASCII, 1 ISO 8859-1, 2 UCS-2.
    pub aall: u8,
    /// DSSI NATF lexical level (NALL).
    pub nall: u8,
    /// DSSI number of meta records (NOMR).
    pub nomr: u32,
    /// DSSI number of cartographic records (NOCR).
    pub nocr: u32,
    /// DSSI number of geo records (NOGR).
    pub nogr: u32,
    /// DSSI number of collection records (NOLR).
    pub nolr: u32,
    /// DSSI number of isolated node records (NOIN).
    pub noin: u32,
    /// DSSI number of connected node records (NOCN).
    pub nocn: u32,
    /// DSSI number of edge records (NOED).
    pub noed: u32,
    /// DSSI number of face records (NOFA).
    pub nofa: u32,
}

/// Dataset geographic reference (DSPM).
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetParams {
    /// Horizontal geodetic datum (HDAT); 2 = WGS-84.
    pub hdat: u8,
    /// Vertical datum (VDAT).
    pub vdat: u8,
    /// Sounding datum (SDAT).
    pub sdat: u8,
    /// Compilation scale denominator (CSCL).
    pub cscl: u32,
    /// Units of depth measurement (DUNI): 1 metres.
    pub duni: u8,
    /// Units of height measurement (HUNI).
    pub huni: u8,
    /// Units of positional accuracy (PUNI).
    pub puni: u8,
    /// Coordinate units (COUN): 1 lat/lon.
    pub coun: u8,
    /// Coordinate multiplication factor (COMF).
    pub comf: u32,
    /// 3-D (sounding) multiplication factor (SOMF).
    pub somf: u32,
}

impl Default for DatasetParams {
    fn default() -> Self {
        // S-57 defaults used by the producers when DSPM omits them.
        Self {
            hdat: 2,
            vdat: 0,
            sdat: 0,
            cscl: 0,
            duni: 1,
            huni: 1,
            puni: 1,
            coun: 1,
            comf: 10_000_000,
            somf: 10,
        }
    }
}

/// A pointer from a vector record to another vector record (VRPT).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VectorPointer {
    /// The target's record name and id (from the NAME subfield).
    pub target: VectorKey,
    /// Orientation (ORNT): 1 forward, 2 reverse, 255 null.
    pub ornt: u8,
    /// Usage indicator (USAG): 1 exterior, 2 interior, 3 exterior truncated, 255 null.
    pub usag: u8,
    /// Topology indicator (TOPI): 1 beginning node, 2 end node, 3 left face, 4 right face,
    /// 5 containing face, 255 null.
    pub topi: u8,
    /// Masking indicator (MASK): 1 mask, 2 show, 255 null.
    pub mask: u8,
}

/// A vector record: isolated node, connected node, edge or face (VRID and its fields).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VectorRecord {
    /// Record name (RCNM): 110, 120, 130 or 140.
    pub rcnm: u8,
    /// Record identification number (RCID).
    pub rcid: u32,
    /// Record version (RVER).
    pub rver: u16,
    /// Attributes (ATTV): attribute code and value text.
    pub attributes: Vec<(u16, String)>,
    /// Pointers to other vector records (VRPT), in file order.
    pub pointers: Vec<VectorPointer>,
    /// 2-D coordinates (SG2D) as stored: `[YCOO, XCOO]` integers, in file order. For an edge
    /// these are the interior vertices only; its end points are the nodes of its pointers.
    pub coords: Vec<[i32; 2]>,
    /// 3-D coordinates (SG3D) as stored: `[YCOO, XCOO, VE3D]`.
    pub coords3d: Vec<[i32; 3]>,
}

/// A pointer from a feature record to a spatial (vector) record (FSPT).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpatialPointer {
    /// The target's record name and id.
    pub target: VectorKey,
    /// Orientation (ORNT): 1 forward, 2 reverse, 255 null.
    pub ornt: u8,
    /// Usage indicator (USAG): 1 exterior, 2 interior, 3 exterior truncated, 255 null.
    pub usag: u8,
    /// Masking indicator (MASK).
    pub mask: u8,
}

/// A pointer from a feature record to another feature record (FFPT).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FeaturePointer {
    /// Producing agency of the target.
    pub agen: u16,
    /// Feature identification number of the target.
    pub fidn: u32,
    /// Feature identification subdivision of the target.
    pub fids: u16,
    /// Relationship indicator (RIND).
    pub rind: u8,
    /// Comment (COMT).
    pub comt: String,
}

/// A feature record (FRID and its fields).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FeatureRecord {
    /// Record identification number (RCID).
    pub rcid: u32,
    /// Geometric primitive (PRIM).
    pub prim: u8,
    /// Group (GRUP).
    pub grup: u8,
    /// Object class code (OBJL).
    pub objl: u16,
    /// Record version (RVER).
    pub rver: u16,
    /// Producing agency (FOID AGEN).
    pub agen: u16,
    /// Feature identification number (FOID FIDN).
    pub fidn: u32,
    /// Feature identification subdivision (FOID FIDS).
    pub fids: u16,
    /// Attributes (ATTF): code and value, decoded to UTF-8 by the lexical level AALL.
    pub attf: Vec<(u16, String)>,
    /// National attributes (NATF): code and value, decoded by the lexical level NALL.
    pub natf: Vec<(u16, String)>,
    /// Feature-to-feature pointers (FFPT), in file order.
    pub ffpt: Vec<FeaturePointer>,
    /// Feature-to-spatial pointers (FSPT), in file order.
    pub fspt: Vec<SpatialPointer>,
}

/// All records of one cell, with updates applied once `update.rs` has run over them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CellRecords {
    /// DSID and DSSI.
    pub dsid: DatasetId,
    /// DSPM.
    pub dspm: DatasetParams,
    /// Vector records by key.
    pub vectors: VectorMap,
    /// Feature records in file order (inserts from updates are appended).
    pub features: Vec<FeatureRecord>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::hash::BuildHasher;

    #[test]
    fn key_hasher_packs_record_keys_and_spreads_them() {
        let build = BuildKeyHasher::default();
        // Deterministic: the same key hashes alike in every map and every run.
        assert_eq!(build.hash_one((130u8, 7u32)), build.hash_one((130u8, 7u32)));
        // Keys that differ only in their high RCID bits (a pattern that defeats a plain
        // multiplicative hash) still differ in the low bits the table indexes by.
        let mut low: Vec<u64> = (0..4096u32)
            .map(|k| build.hash_one((130u8, k << 20)) & 0xfff)
            .collect();
        low.sort_unstable();
        low.dedup();
        // 4096 random values into 4096 slots give about 2590 distinct ones.
        assert!(low.len() > 2400, "{} distinct low bit patterns", low.len());
        // Every (RCNM, RCID) key of a map stays distinct and retrievable.
        let mut map: VectorMap = VectorMap::default();
        for rcid in 0..1000 {
            for rcnm in [110, 120, 130] {
                map.insert((rcnm, rcid), VectorRecord::default());
            }
        }
        assert_eq!(map.len(), 3000);
        assert!(map.contains_key(&(120, 999)) && !map.contains_key(&(140, 1)));
        // Longer keys and byte strings go through the same mixing.
        assert_ne!(build.hash_one("ARCC"), build.hash_one("ARCD"));
        assert_ne!(
            build.hash_one((1u64, 2u64, 3u64)),
            build.hash_one((1u64, 3u64, 2u64))
        );
    }
}
