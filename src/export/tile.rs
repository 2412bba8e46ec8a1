//! Map tiles of the chart and of a vessel's grid, 256 × 256 pixels in Web Mercator (the
//! `z/x/y` scheme of every web map, EPSG:3857), for `plan serve`'s page.
//!
//! - [`chart_tile`]: the chart shaded as an ECDIS shades it for the vessel: drying areas in
//!   green, water shallower than the safety depth in blue, deeper water in pale blue to
//!   white, depth contours, land in buff with its coastline, dangers as on the route picture
//!   ([`super::png`]) from zoom [`DANGERS_FROM_ZOOM`], and the edge of the charts' coverage
//!   (M_COVR) dashed;
//! - [`grid_tile`]: the grid's blocked cells (magenta) and risky free cells (orange, the
//!   paper's n > 0) on a transparent tile, to lay over the chart.
//!
//! ```
//! use encroute::export::tile::TileId;
//!
//! let t = TileId::new(10, 294, 391).unwrap();
//! let b = t.bounds();
//! assert!((b.west - -76.640625).abs() < 1e-9 && b.north > b.south);
//! assert!(TileId::new(3, 8, 0).unwrap_err().contains("0 to 7"));
//! ```

use std::f64::consts::PI;
use std::io;

use encroute_grid::NavGrid;
use encroute_s57::{BBox, Chart, Geometry, LonLat, ObjectClass};
use tiny_skia::Pixmap;

use super::draw::{
    draw_contours, draw_dangers, draw_depths, draw_land, lines_path, polygons_path, stroke, Project,
};
use super::{invalid, png_encode};

/// The side of a tile in pixels.
pub const TILE_SIDE: u32 = 256;
/// The deepest zoom level served (about 0.15 m per pixel at the equator).
pub const MAX_ZOOM: u8 = 20;
/// The latitude where Web Mercator ends (the map is square).
pub const MAX_LAT: f64 = 85.051_128_779_806_6;

/// The zoom from which dangers are drawn (about 1:270,000 on a screen): below it their marks
/// would cover the water, as an ECDIS leaves them out at small display scales.
pub const DANGERS_FROM_ZOOM: u8 = 11;

/// Drying areas (DRVAL1 below 0), as an ECDIS shades them.
pub const DRYING: [u8; 3] = [163, 196, 140];
/// Water shallower than the safety depth.
pub const SHALLOW: [u8; 3] = [126, 178, 230];
/// Water at least the safety depth but less than twice it.
pub const MEDIUM: [u8; 3] = [196, 222, 246];
/// Water at least twice the safety depth.
pub const DEEP: [u8; 3] = [244, 249, 255];
/// Blocked cells on the grid overlay (magenta), with alpha.
pub const OVERLAY_BLOCKED: [u8; 4] = [190, 0, 160, 110];
/// Risky free cells on the grid overlay (orange), with alpha at one blocked neighbour.
pub const OVERLAY_RISKY: [u8; 4] = [255, 120, 0, 80];

/// A tile of the `z/x/y` scheme: column `x` and row `y` (from the north) of the `2^z × 2^z`
/// tiles of zoom `z`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TileId {
    /// Zoom level, 0 to [`MAX_ZOOM`].
    pub z: u8,
    /// Column from the antimeridian eastwards.
    pub x: u32,
    /// Row from the north.
    pub y: u32,
}

impl TileId {
    /// The tile, checked.
    ///
    /// # Errors
    /// A sentence naming the value out of range.
    pub fn new(z: u8, x: u32, y: u32) -> Result<Self, String> {
        if z > MAX_ZOOM {
            return Err(format!(
                "zoom {z} is beyond the deepest zoom served ({MAX_ZOOM})"
            ));
        }
        let n = 1u32 << z;
        for (name, v) in [("column", x), ("row", y)] {
            if v >= n {
                return Err(format!(
                    "tile {name} {v} does not exist at zoom {z} (0 to {})",
                    n - 1
                ));
            }
        }
        Ok(Self { z, x, y })
    }

    /// The tiles across the world at this zoom.
    fn count(self) -> f64 {
        2f64.powi(i32::from(self.z))
    }

    /// The tile's extent in degrees.
    pub fn bounds(self) -> BBox {
        let n = self.count();
        let lon = |x: f64| x / n * 360.0 - 180.0;
        let lat = |y: f64| (PI * (1.0 - 2.0 * y / n)).sinh().atan().to_degrees();
        let (x, y) = (f64::from(self.x), f64::from(self.y));
        BBox::new(lon(x), lat(y + 1.0), lon(x + 1.0), lat(y))
    }

    /// The position at pixel (`px`, `py`) of the tile (0.5, 0.5 is the first pixel's centre).
    pub fn position(self, px: f64, py: f64) -> LonLat {
        let n = self.count();
        let side = f64::from(TILE_SIDE);
        let (gx, gy) = (f64::from(self.x) + px / side, f64::from(self.y) + py / side);
        let lat = (PI * (1.0 - 2.0 * gy / n)).sinh().atan().to_degrees();
        LonLat::new(gx / n * 360.0 - 180.0, lat)
    }
}

impl Project for TileId {
    fn px(&self, p: LonLat) -> Option<(f32, f32)> {
        let n = self.count();
        let side = f64::from(TILE_SIDE);
        let lat = p.lat.clamp(-MAX_LAT, MAX_LAT).to_radians();
        let gx = (p.lon + 180.0) / 360.0 * n;
        let gy = (1.0 - (lat.tan() + 1.0 / lat.cos()).ln() / PI) / 2.0 * n;
        let x = (gx - f64::from(self.x)) * side;
        let y = (gy - f64::from(self.y)) * side;
        // Far outside the tile: clamp so that the rasteriser never meets huge coordinates.
        let (x, y) = (x.clamp(-1e5, 1e5) as f32, y.clamp(-1e5, 1e5) as f32);
        (x.is_finite() && y.is_finite()).then_some((x, y))
    }
}

/// The ECDIS shading of a depth area with shallowest depth `drval1` for a vessel whose safety
/// depth is `safety_depth` metres.
pub fn safety_shade(drval1: Option<f64>, safety_depth: f64) -> [u8; 3] {
    match drval1 {
        None => super::png::NO_DEPTH,
        Some(d) if d < 0.0 => DRYING,
        Some(d) if d < safety_depth => SHALLOW,
        Some(d) if d < 2.0 * safety_depth => MEDIUM,
        Some(_) => DEEP,
    }
}

/// The chart drawn on tile `id` for a vessel of safety depth `safety_depth` m, as PNG bytes
/// (transparent where the charts draw nothing).
///
/// # Errors
/// PNG encoding errors.
pub fn chart_tile(chart: &Chart, safety_depth: f64, id: TileId) -> io::Result<Vec<u8>> {
    let mut pm = blank()?;
    if chart.bbox().is_some_and(|b| b.intersects(&id.bounds())) {
        draw_depths(&mut pm, &id, chart, &|d| safety_shade(d, safety_depth));
        draw_contours(&mut pm, &id, chart);
        draw_land(&mut pm, &id, chart);
        if id.z >= DANGERS_FROM_ZOOM {
            draw_dangers(&mut pm, &id, chart);
        }
        draw_coverage(&mut pm, &id, chart);
    }
    encode(pm)
}

/// The edge of each cell's coverage (M_COVR, CATCOV 1) as a dashed grey line.
fn draw_coverage(pm: &mut Pixmap, id: &TileId, chart: &Chart) {
    for f in chart.features_of(ObjectClass::M_COVR) {
        let path = match &f.geometry {
            Geometry::Area(polys) => polygons_path(id, polys),
            Geometry::Line(chains) => lines_path(id, chains),
            _ => None,
        };
        if let Some(path) = path {
            stroke(pm, &path, [90, 90, 110], 1.2, Some((6.0, 4.0)));
        }
    }
}

/// The grid's blocked and risky cells on tile `id`, as a transparent PNG: each pixel shows
/// the cell under its centre.
///
/// # Errors
/// PNG encoding errors.
pub fn grid_tile(grid: &NavGrid, id: TileId) -> io::Result<Vec<u8>> {
    let side = TILE_SIDE as usize;
    let mut rgba = vec![0u8; side * side * 4];
    for (py, row) in rgba.chunks_exact_mut(side * 4).enumerate() {
        for (px, pixel) in row.chunks_exact_mut(4).enumerate() {
            let at = id.position(px as f64 + 0.5, py as f64 + 0.5);
            let Some(i) = grid.cell_of(at).and_then(|c| grid.index(c)) else {
                continue;
            };
            let colour = if grid.is_blocked(i) {
                OVERLAY_BLOCKED
            } else {
                match grid.blocked_neighbours(i) {
                    0 => continue,
                    n => {
                        let a = u16::from(OVERLAY_RISKY[3]) + 15 * u16::from(n - 1);
                        let [r, g, b, _] = OVERLAY_RISKY;
                        [r, g, b, a.min(200) as u8]
                    }
                }
            };
            pixel.copy_from_slice(&colour);
        }
    }
    encode_rgba(&rgba)
}

fn blank() -> io::Result<Pixmap> {
    Pixmap::new(TILE_SIDE, TILE_SIDE).ok_or_else(|| invalid("cannot make a tile picture"))
}

fn encode(pm: Pixmap) -> io::Result<Vec<u8>> {
    encode_rgba(&pm.take_demultiplied())
}

fn encode_rgba(rgba: &[u8]) -> io::Result<Vec<u8>> {
    let mut out = Vec::with_capacity(16 * 1024);
    let mut writer =
        png_encode::writer(&mut out, TILE_SIDE, TILE_SIDE, ::png::ColorType::Rgba, None)?;
    writer.write_image_data(rgba).map_err(png_encode::error)?;
    writer.finish().map_err(png_encode::error)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_and_positions_agree() {
        let t = TileId::new(12, 1178, 1566).unwrap();
        let p = t.position(100.5, 37.25);
        let (x, y) = t.px(p).unwrap();
        assert!((f64::from(x) - 100.5).abs() < 1e-3 && (f64::from(y) - 37.25).abs() < 1e-3);
        let b = t.bounds();
        let nw = t.position(0.0, 0.0);
        assert!((nw.lon - b.west).abs() < 1e-12 && (nw.lat - b.north).abs() < 1e-12);
    }

    #[test]
    fn shading_follows_the_safety_depth() {
        assert_eq!(safety_shade(Some(-0.5), 3.0), DRYING);
        assert_eq!(safety_shade(Some(2.0), 3.0), SHALLOW);
        assert_eq!(safety_shade(Some(3.0), 3.0), MEDIUM);
        assert_eq!(safety_shade(Some(6.0), 3.0), DEEP);
    }

    #[test]
    fn tiles_out_of_range_are_refused() {
        assert!(TileId::new(21, 0, 0).is_err());
        assert!(TileId::new(0, 1, 0).is_err());
        assert!(TileId::new(0, 0, 0).is_ok());
    }
}
