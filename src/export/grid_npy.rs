//! A navigability grid as NumPy arrays plus a JSON sidecar that says where the grid lies.
//!
//! `--npy PREFIX` writes three files:
//!
//! | file | content |
//! |---|---|
//! | `PREFIX.blocked.npy` | `bool`, shape `(height, width)`: true where the cell is non-navigable |
//! | `PREFIX.weights.npy` | `float32`, shape `(height, width)`: the paper's safety weight of each free cell (1, 1.5, 2, 3, 5, …, 65), `inf` for blocked cells |
//! | `PREFIX.json` | the geo-transform (below) and a summary |
//!
//! Arrays are row-major with row 0 along the **north** edge and column 0 along the **west**
//! edge (image order). The sidecar's `frame` says how cells map to the earth:
//! - `"kind": "degrees"`: cell (row, col) spans longitudes `west + col·dlon … + dlon` and
//!   latitudes `north − (row+1)·dlat … north − row·dlat`, WGS-84 (EPSG:4326). `geotransform` is
//!   GDAL's `[west, dlon, 0, north, 0, −dlat]`.
//! - `"kind": "metric"`: square cells of `cell_size_m` metres in a transverse Mercator
//!   projection on WGS-84 with scale 1 on the central meridian `lon0`, whose origin (0, 0) is
//!   at (`lon0`, `lat0`); cell (row, col) spans eastings `x0 + col·size …` and northings
//!   `y0 − (row+1)·size … y0 − row·size`. `proj4` gives that projection for PROJ / rasterio,
//!   and `geotransform` is `[x0, size, 0, y0, 0, −size]` in it.
//!
//! The four corners in lon/lat (`corners`) are given for both kinds.

use std::path::{Path, PathBuf};

use encroute_grid::{Frame, NavGrid};
use serde_json::{json, Value};

use crate::export::npy;
use crate::output::{AtomicFiles, OutputError};

/// The three file names for `--npy PREFIX`: blocked mask, weights, sidecar.
pub fn npy_paths(prefix: &Path) -> [PathBuf; 3] {
    let with = |suffix: &str| {
        let mut s = prefix.as_os_str().to_os_string();
        s.push(suffix);
        PathBuf::from(s)
    };
    [with(".blocked.npy"), with(".weights.npy"), with(".json")]
}

/// The sidecar describing `grid`: shape, array layout, frame, geo-transform, corners, counts.
/// `blocked_file` and `weights_file` are the array file names to record (names only, no
/// directories: the sidecar sits beside them).
pub fn sidecar(grid: &NavGrid, blocked_file: &str, weights_file: &str) -> Value {
    let (w, h) = (grid.width(), grid.height());
    let corner = |col: u32, row: u32| {
        let p = grid.frame().to_lonlat(f64::from(col), f64::from(row));
        json!([p.lon, p.lat])
    };
    let (frame, geotransform) = match *grid.frame() {
        Frame::Degrees {
            west,
            north,
            dlon,
            dlat,
        } => (
            json!({
                "kind": "degrees",
                "west": west, "north": north, "dlon": dlon, "dlat": dlat,
                "crs": "EPSG:4326 (WGS-84 longitude, latitude in degrees)",
            }),
            json!([west, dlon, 0.0, north, 0.0, -dlat]),
        ),
        Frame::Metric {
            projection,
            x0,
            y0,
            size,
        } => {
            let (lon0, lat0) = projection.origin();
            (
                json!({
                    "kind": "metric",
                    "x0": x0, "y0": y0, "cell_size_m": size,
                    "projection": {
                        "name": "transverse Mercator on WGS-84, scale 1 on the central meridian, origin at (lon0, lat0)",
                        "lon0": lon0, "lat0": lat0,
                    },
                    "proj4": format!(
                        "+proj=tmerc +lat_0={lat0} +lon_0={lon0} +k=1 +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs"
                    ),
                }),
                json!([x0, size, 0.0, y0, 0.0, -size]),
            )
        }
    };
    let (cw, ch) = grid.cell_size_m();
    let blocked = grid.blocked_count();
    json!({
        "format": "encroute navigability grid, version 1",
        "width": w,
        "height": h,
        "layout": "row-major (C order), row 0 = north edge, column 0 = west edge",
        "blocked": { "file": blocked_file, "dtype": "bool", "meaning": "true = non-navigable" },
        "weights": {
            "file": weights_file,
            "dtype": "float32",
            "meaning": "safety weight w = 1 for n = 0, 1 + 0.5*2^(n-1) for n >= 1 blocked of 8 neighbours (outside counts as blocked); inf = blocked",
        },
        "frame": frame,
        "geotransform": geotransform,
        "cell_size_m": [cw, ch],
        "corners": {
            "north_west": corner(0, 0),
            "north_east": corner(w, 0),
            "south_east": corner(w, h),
            "south_west": corner(0, h),
        },
        "cells": grid.len(),
        "blocked_cells": blocked,
    })
}

/// Adds the three `--npy PREFIX` files of `grid` to `files` (they appear when the group is
/// committed).
///
/// # Errors
/// [`OutputError`] naming the file that could not be written.
pub fn write_npy(
    files: &mut AtomicFiles,
    prefix: &Path,
    grid: &NavGrid,
) -> Result<(), OutputError> {
    let [blocked_path, weights_path, json_path] = npy_paths(prefix);
    let shape = [grid.height() as usize, grid.width() as usize];
    let mask = grid.blocked_mask();
    files.write(&blocked_path, |w| npy::write_u8_bool(w, &shape, &mask))?;
    drop(mask);
    let weights = grid.weights();
    files.write(&weights_path, |w| npy::write_f32(w, &shape, &weights))?;
    drop(weights);
    let name = |p: &Path| {
        p.file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
    };
    let doc = sidecar(grid, &name(&blocked_path), &name(&weights_path));
    files.write(&json_path, |w| {
        serde_json::to_writer_pretty(&mut *w, &doc)?;
        std::io::Write::write_all(w, b"\n")
    })
}

#[cfg(test)]
mod tests {
    use encroute_grid::LocalProjection;

    use super::*;

    #[test]
    fn paths_append_to_the_prefix() {
        let [b, w, j] = npy_paths(Path::new("out/bay.grid"));
        assert_eq!(b, Path::new("out/bay.grid.blocked.npy"));
        assert_eq!(w, Path::new("out/bay.grid.weights.npy"));
        assert_eq!(j, Path::new("out/bay.grid.json"));
    }

    #[test]
    fn sidecar_describes_both_frames() {
        let f = Frame::Degrees {
            west: -76.5,
            north: 39.0,
            dlon: 0.005,
            dlat: 0.005,
        };
        let g = NavGrid::from_mask(
            f,
            4,
            2,
            &[true, false, false, false, false, false, false, true],
        )
        .unwrap();
        let s = sidecar(&g, "a.blocked.npy", "a.weights.npy");
        assert_eq!(s["width"], 4);
        assert_eq!(s["height"], 2);
        assert_eq!(s["blocked_cells"], 2);
        assert_eq!(s["frame"]["kind"], "degrees");
        assert_eq!(
            s["geotransform"],
            json!([-76.5, 0.005, 0.0, 39.0, 0.0, -0.005])
        );
        assert_eq!(s["corners"]["south_east"], json!([-76.48, 38.99]));

        let p = LocalProjection::new(-76.3, 38.7);
        let f = Frame::Metric {
            projection: p,
            x0: -100.0,
            y0: 50.0,
            size: 50.0,
        };
        let g = NavGrid::from_mask(f, 4, 2, &[false; 8]).unwrap();
        let s = sidecar(&g, "a", "b");
        assert_eq!(s["frame"]["kind"], "metric");
        assert_eq!(s["frame"]["projection"]["lon0"], -76.3);
        assert!(s["frame"]["proj4"]
            .as_str()
            .unwrap()
            .contains("+lat_0=38.7 +lon_0=-76.3"));
        assert_eq!(
            s["geotransform"],
            json!([-100.0, 50.0, 0.0, 50.0, 0.0, -50.0])
        );
        assert_eq!(s["cell_size_m"], json!([50.0, 50.0]));
    }
}
