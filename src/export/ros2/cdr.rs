//! A small CDR encoder: plain XCDR1 (OMG DDS-XTypes "PLAIN_CDR"), little-endian, as ROS 2's
//! default middleware serialises a message.
//!
//! The buffer starts with the 4-byte encapsulation header `00 01 00 00` (CDR_LE, no options);
//! every primitive is aligned to its own size (8 at most) **relative to the end of that
//! header**, padding with zeros. A string is a `u32` length that counts its terminating NUL,
//! the bytes, then the NUL; a sequence is a `u32` element count followed by its elements.

/// The encapsulation header of little-endian plain CDR.
pub const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// A message being serialised (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// An empty message: only the encapsulation header.
    pub fn new() -> Self {
        Self {
            buf: CDR_LE.to_vec(),
        }
    }

    /// Pads with zeros until the body (what follows the header) is a multiple of `n` long.
    fn align(&mut self, n: usize) {
        let body = self.buf.len() - CDR_LE.len();
        let pad = (n - body % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    /// An `int8` (no alignment).
    pub fn i8(&mut self, v: i8) {
        self.buf.push(v.to_le_bytes()[0]);
    }

    /// A `uint32`, aligned to 4.
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int32`, aligned to 4.
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float32`, aligned to 4.
    pub fn f32(&mut self, v: f32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float64`, aligned to 8.
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `string`: its length with the NUL (`u32`), its UTF-8 bytes, a NUL. A NUL inside
    /// `s` would end the string early for a reader; callers pass frame names and the like.
    pub fn string(&mut self, s: &str) {
        self.u32(u32::try_from(s.len() + 1).unwrap_or(u32::MAX));
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// The element count that starts a sequence.
    ///
    /// # Errors
    /// `Err(len)` when the sequence has more than `u32::MAX` elements.
    pub fn sequence_len(&mut self, len: usize) -> Result<(), usize> {
        let n = u32::try_from(len).map_err(|_| len)?;
        self.u32(n);
        Ok(())
    }

    /// An `int8[]`: the count, then the bytes.
    ///
    /// # Errors
    /// `Err(len)` when there are more than `u32::MAX` values.
    pub fn i8_sequence(&mut self, values: &[i8]) -> Result<(), usize> {
        self.sequence_len(values.len())?;
        self.buf.extend(values.iter().map(|v| v.to_le_bytes()[0]));
        Ok(())
    }

    /// The serialised message, header included.
    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(w: CdrWriter) -> Vec<u8> {
        let b = w.into_bytes();
        assert_eq!(b[..4], CDR_LE);
        b[4..].to_vec()
    }

    #[test]
    fn starts_with_the_little_endian_header() {
        assert_eq!(CdrWriter::new().into_bytes(), [0, 1, 0, 0]);
    }

    #[test]
    fn primitives_align_to_their_size_after_the_header() {
        let mut w = CdrWriter::new();
        w.i8(-1);
        w.u32(0x0403_0201);
        w.i8(7);
        w.f64(1.0);
        w.f32(2.0);
        let mut want = vec![0xff, 0, 0, 0, 1, 2, 3, 4, 7, 0, 0, 0, 0, 0, 0, 0];
        want.extend_from_slice(&1.0f64.to_le_bytes());
        want.extend_from_slice(&2.0f32.to_le_bytes());
        assert_eq!(body(w), want);
    }

    #[test]
    fn an_aligned_value_needs_no_padding() {
        let mut w = CdrWriter::new();
        w.f64(0.5);
        w.i32(-2);
        w.u32(3);
        w.f64(0.25);
        let b = body(w);
        assert_eq!(b.len(), 24);
        assert_eq!(b[8..12], (-2i32).to_le_bytes());
        assert_eq!(b[16..], 0.25f64.to_le_bytes());
    }

    #[test]
    fn strings_count_their_nul() {
        let mut w = CdrWriter::new();
        w.string("map");
        w.string("");
        w.i8(1);
        assert_eq!(body(w), [4, 0, 0, 0, b'm', b'a', b'p', 0, 1, 0, 0, 0, 0, 1]);
    }

    #[test]
    fn a_string_then_a_double_pads_to_eight() {
        let mut w = CdrWriter::new();
        w.string("ab"); // 4 + 3 bytes
        w.f64(-1.0);
        let b = body(w);
        assert_eq!(b[..8], [3, 0, 0, 0, b'a', b'b', 0, 0]);
        assert_eq!(b[8..], (-1.0f64).to_le_bytes());
    }

    #[test]
    fn sequences_start_with_their_count() {
        let mut w = CdrWriter::new();
        w.i8(5);
        w.i8_sequence(&[0, 100, -1]).unwrap();
        w.sequence_len(2).unwrap();
        assert_eq!(
            body(w),
            [5, 0, 0, 0, 3, 0, 0, 0, 0, 100, 0xff, 0, 2, 0, 0, 0]
        );
    }
}
