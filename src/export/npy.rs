//! NumPy `.npy` files (format version 1.0), for handing grids to Python without a binding.
//!
//! The format is small: the magic `\x93NUMPY`, the version bytes `1 0`, a little-endian `u16`
//! header length, an ASCII Python dict literal (`descr`, `fortran_order`, `shape`) padded with
//! spaces and ended by a newline so the data starts on a 64-byte boundary, then the array in C
//! (row-major) order. `numpy.load` reads what this module writes.
//!
//! ```
//! let mut out = Vec::new();
//! encroute::export::npy::write_u8_bool(&mut out, &[2, 3], &[0, 1, 0, 1, 1, 0]).unwrap();
//! assert_eq!(&out[..6], b"\x93NUMPY");
//! // A 128-byte header (padded to a multiple of 64), then one byte per value.
//! assert_eq!(out.len(), 128 + 6);
//! ```

use std::io::{self, Write};

/// Writes the header of an array of `shape` and dtype `descr` (e.g. `"<f4"`, `"|b1"`).
///
/// # Errors
/// I/O errors from `out`; [`io::ErrorKind::InvalidInput`] when the header would not fit the
/// version 1.0 limit of 65,535 bytes (it cannot for the shapes a grid has).
pub fn write_header<W: Write + ?Sized>(
    out: &mut W,
    descr: &str,
    shape: &[usize],
) -> io::Result<()> {
    let dims = match shape {
        [one] => format!("({one},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", parts.join(", "))
        }
    };
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {dims}, }}");
    // magic (6) + version (2) + length (2) + dict + padding + '\n' ≡ 0 (mod 64)
    let unpadded = 10 + dict.len() + 1;
    let padding = (64 - unpadded % 64) % 64;
    dict.extend(std::iter::repeat_n(' ', padding));
    dict.push('\n');
    let len = u16::try_from(dict.len()).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            "the .npy header is longer than 65,535 bytes",
        )
    })?;
    out.write_all(b"\x93NUMPY\x01\x00")?;
    out.write_all(&len.to_le_bytes())?;
    out.write_all(dict.as_bytes())
}

fn check_len(shape: &[usize], len: usize) -> io::Result<()> {
    let want = shape.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    if want == Some(len) {
        Ok(())
    } else {
        Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{len} values do not fill an array of shape {shape:?}"),
        ))
    }
}

/// Writes a boolean array (`|b1`) from bytes that are 0 or 1 (any non-zero byte is written as
/// 1, so the file always holds valid NumPy booleans).
///
/// # Errors
/// I/O errors, or [`io::ErrorKind::InvalidInput`] when `data` does not fill `shape`.
pub fn write_u8_bool<W: Write + ?Sized>(
    out: &mut W,
    shape: &[usize],
    data: &[u8],
) -> io::Result<()> {
    check_len(shape, data.len())?;
    write_header(out, "|b1", shape)?;
    if data.iter().all(|&b| b <= 1) {
        out.write_all(data)
    } else {
        let clean: Vec<u8> = data.iter().map(|&b| u8::from(b != 0)).collect();
        out.write_all(&clean)
    }
}

/// Writes a little-endian `float32` array (`<f4`).
///
/// # Errors
/// I/O errors, or [`io::ErrorKind::InvalidInput`] when `data` does not fill `shape`.
pub fn write_f32<W: Write + ?Sized>(out: &mut W, shape: &[usize], data: &[f32]) -> io::Result<()> {
    check_len(shape, data.len())?;
    write_header(out, "<f4", shape)?;
    let mut buf = Vec::with_capacity(data.len().min(1 << 16) * 4);
    for chunk in data.chunks(1 << 16) {
        buf.clear();
        for v in chunk {
            buf.extend_from_slice(&v.to_le_bytes());
        }
        out.write_all(&buf)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header_text(bytes: &[u8]) -> &str {
        let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        std::str::from_utf8(&bytes[10..10 + len]).unwrap()
    }

    #[test]
    fn header_is_aligned_and_well_formed() {
        let mut out = Vec::new();
        write_f32(&mut out, &[2, 3], &[1.0, 2.0, 3.0, 4.0, 5.0, f32::INFINITY]).unwrap();
        assert_eq!(&out[..8], b"\x93NUMPY\x01\x00");
        let h = header_text(&out);
        assert!(h.starts_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"));
        assert!(h.ends_with('\n'));
        let data = 10 + h.len();
        assert_eq!(data % 64, 0);
        assert_eq!(out.len(), data + 24);
        assert_eq!(&out[data..data + 4], &1.0f32.to_le_bytes());
        assert_eq!(&out[data + 20..], &f32::INFINITY.to_le_bytes());
    }

    #[test]
    fn booleans_are_normalised_and_shapes_checked() {
        let mut out = Vec::new();
        write_u8_bool(&mut out, &[3], &[0, 7, 1]).unwrap();
        assert!(header_text(&out).contains("'descr': '|b1'"));
        assert!(header_text(&out).contains("'shape': (3,)"));
        assert_eq!(&out[out.len() - 3..], &[0, 1, 1]);
        assert!(write_u8_bool(&mut Vec::new(), &[2, 2], &[0, 1, 0]).is_err());
        assert!(write_f32(&mut Vec::new(), &[usize::MAX, 2], &[]).is_err());
    }
}
