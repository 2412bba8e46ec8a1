//! The one way the exports encode PNG: the route picture ([`super::png`]) and the grid picture
//! ([`super::grid_png`]) both start their image here and map the encoder's errors the same way.

use std::io::{self, Write};

/// Writes the PNG signature and header of a `width` × `height` image of 8-bit `color` pixels
/// and returns the writer for its data. `compression` `None` keeps the encoder's default.
///
/// # Errors
/// I/O errors from `out`; the encoder's errors (e.g. a zero side) as [`io::Error`]s.
pub(crate) fn writer<W: Write>(
    out: W,
    width: u32,
    height: u32,
    color: png::ColorType,
    compression: Option<png::Compression>,
) -> io::Result<png::Writer<W>> {
    writer_with_text(out, width, height, color, compression, &[])
}

/// [`writer`] with `text` as iTXt chunks (UTF-8) before the image: `(keyword, text)` pairs,
/// keywords as PNG defines them (`Title`, `Description`, …), so image viewers and readers
/// show what the picture says in words.
///
/// # Errors
/// As [`writer`].
pub(crate) fn writer_with_text<W: Write>(
    out: W,
    width: u32,
    height: u32,
    color: png::ColorType,
    compression: Option<png::Compression>,
    text: &[(&str, &str)],
) -> io::Result<png::Writer<W>> {
    let mut encoder = png::Encoder::new(out, width, height);
    for (keyword, t) in text {
        encoder
            .add_itxt_chunk((*keyword).to_string(), (*t).to_string())
            .map_err(error)?;
    }
    encoder.set_color(color);
    encoder.set_depth(png::BitDepth::Eight);
    if let Some(compression) = compression {
        encoder.set_compression(compression);
    }
    encoder.write_header().map_err(error)
}

/// An encoder error as an I/O error: the I/O error itself when it is one.
pub(crate) fn error(e: png::EncodingError) -> io::Error {
    match e {
        png::EncodingError::IoError(e) => e,
        other => io::Error::other(other.to_string()),
    }
}
