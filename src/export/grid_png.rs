//! A navigability grid drawn as a PNG a mariner reads at a glance: blocked cells in the buff
//! of land on a paper chart, risky free cells (next to a blocked one, the paper's n > 0) in
//! amber, growing darker as more neighbours are blocked, and free water in pale blue.
//!
//! North is up; one cell is `scale` × `scale` pixels.
//!
//! ```
//! use encroute::grid::{Frame, NavGrid};
//! let frame = Frame::Degrees { west: 0.0, north: 1.0, dlon: 0.1, dlat: 0.1 };
//! let grid = NavGrid::from_mask(frame, 3, 2, &[true, false, false, false, false, false]).unwrap();
//! let mut png = Vec::new();
//! encroute::export::grid_png::write_grid_png(&mut png, &grid, 2).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

use std::io::{self, Write};

use encroute_grid::NavGrid;

use super::png_encode;

/// Colour of blocked cells (land buff, as paper charts print land).
pub const BLOCKED: [u8; 3] = [222, 200, 140];
/// Colour of free cells with one blocked neighbour (light amber); more neighbours darken it
/// towards [`RISKY_MAX`].
pub const RISKY: [u8; 3] = [255, 214, 120];
/// Colour of free cells with eight blocked neighbours (deep amber).
pub const RISKY_MAX: [u8; 3] = [214, 120, 0];
/// Colour of free cells away from any blocked cell (pale sea blue).
pub const FREE: [u8; 3] = [214, 236, 250];

/// The largest image side this module draws, in pixels (larger grids are refused).
pub const MAX_SIDE: u32 = 32_768;

/// The colour of the cell at `index`.
pub fn cell_colour(grid: &NavGrid, index: usize) -> [u8; 3] {
    if grid.is_blocked(index) {
        return BLOCKED;
    }
    match grid.blocked_neighbours(index) {
        0 => FREE,
        n => {
            let t = f32::from(n - 1) / 7.0;
            let mix =
                |a: u8, b: u8| (f32::from(a) + (f32::from(b) - f32::from(a)) * t).round() as u8;
            [
                mix(RISKY[0], RISKY_MAX[0]),
                mix(RISKY[1], RISKY_MAX[1]),
                mix(RISKY[2], RISKY_MAX[2]),
            ]
        }
    }
}

/// A scale (pixels per cell) that makes the longer side of the image at least `min_side`
/// pixels, at most 8, and never beyond [`MAX_SIDE`].
pub fn auto_scale(grid: &NavGrid, min_side: u32) -> u32 {
    let side = grid.width().max(grid.height()).max(1);
    let want = min_side.div_ceil(side).clamp(1, 8);
    want.min((MAX_SIDE / side).max(1))
}

/// Writes the grid as an 8-bit RGB PNG, `scale` pixels per cell (at least 1).
///
/// # Errors
/// I/O errors from `out`; [`io::ErrorKind::InvalidInput`] for an empty grid or an image side
/// beyond [`MAX_SIDE`].
pub fn write_grid_png<W: Write>(out: W, grid: &NavGrid, scale: u32) -> io::Result<()> {
    let scale = scale.max(1);
    let (w, h) = (grid.width(), grid.height());
    let (pw, ph) = match (w.checked_mul(scale), h.checked_mul(scale)) {
        (Some(pw), Some(ph)) if pw <= MAX_SIDE && ph <= MAX_SIDE && pw > 0 && ph > 0 => (pw, ph),
        _ => {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "a {w} × {h} grid at {scale} pixels per cell does not make an image of 1 to {MAX_SIDE} pixels a side"
                ),
            ))
        }
    };
    let mut writer = png_encode::writer(
        out,
        pw,
        ph,
        png::ColorType::Rgb,
        Some(png::Compression::Fast),
    )?;
    let mut stream = writer.stream_writer().map_err(png_encode::error)?;
    let mut row = vec![0u8; pw as usize * 3];
    for r in 0..h as usize {
        let base = r * w as usize;
        for (c, px) in row.chunks_exact_mut(3 * scale as usize).enumerate() {
            let colour = cell_colour(grid, base + c);
            for p in px.chunks_exact_mut(3) {
                p.copy_from_slice(&colour);
            }
        }
        for _ in 0..scale {
            stream.write_all(&row)?;
        }
    }
    stream.finish().map_err(png_encode::error)
}

#[cfg(test)]
mod tests {
    use encroute_grid::Frame;

    use super::*;

    fn grid() -> NavGrid {
        let frame = Frame::Degrees {
            west: -76.5,
            north: 39.0,
            dlon: 0.01,
            dlat: 0.01,
        };
        // 5 × 4, one blocked cell at (1, 1).
        let mut mask = vec![false; 20];
        mask[6] = true;
        NavGrid::from_mask(frame, 5, 4, &mask).unwrap()
    }

    #[test]
    fn colours_follow_the_grid() {
        let g = grid();
        assert_eq!(cell_colour(&g, 6), BLOCKED);
        // (2, 3): no blocked neighbour, not on the border.
        assert_eq!(cell_colour(&g, 13), FREE);
        // (1, 2): one blocked neighbour.
        assert_eq!(cell_colour(&g, 7), RISKY);
        // (0, 0): 5 outside + (1,1) = 6 neighbours.
        assert_ne!(cell_colour(&g, 0), RISKY);
        assert_ne!(cell_colour(&g, 0), FREE);
    }

    #[test]
    fn png_decodes_to_the_grid() {
        let g = grid();
        let mut bytes = Vec::new();
        write_grid_png(&mut bytes, &g, 3).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (15, 12));
        let px = |x: usize, y: usize| {
            let i = (y * 15 + x) * 3;
            [buf[i], buf[i + 1], buf[i + 2]]
        };
        // Cell (1, 1) covers pixels 3..6 × 3..6.
        assert_eq!(px(4, 4), BLOCKED);
        assert_eq!(px(3, 5), BLOCKED);
        assert_eq!(px(10, 7), FREE);
        assert_eq!(px(7, 4), RISKY);
    }

    #[test]
    fn scale_and_limits() {
        let g = grid();
        assert_eq!(auto_scale(&g, 800), 8);
        assert_eq!(auto_scale(&g, 1), 1);
        assert!(write_grid_png(Vec::new(), &g, MAX_SIDE).is_err());
    }
}
