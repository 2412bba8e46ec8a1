//! What to grid: the region (the charts' coverage or a latitude/longitude box), the cell size
//! (metres in a local transverse Mercator projection, or degrees) and a memory limit.

use encroute_s57::BBox;

use crate::error::{GridError, InputKind};
use crate::navgrid::Frame;
use crate::projection::{LocalProjection, MAX_HALF_WIDTH_M};

/// Default memory limit of a build: 2 GiB.
pub const DEFAULT_MEMORY_LIMIT: u64 = 2 << 30;

/// Bytes per cell the finished grid keeps.
pub const KEPT_BYTES_PER_CELL: u64 = 4;
/// Bytes per cell at the peak of a build without hazard clearance.
pub const BUILD_BYTES_PER_CELL: u64 = 6;
/// Extra bytes per cell at the peak of a build with hazard clearance (distance transform).
pub const CLEARANCE_BYTES_PER_CELL: u64 = 16;

/// The area the grid covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    /// The bounding box of the charts' data coverage (M_COVR, CATCOV = 1).
    Coverage,
    /// A box in degrees; it must overlap the charts' coverage.
    BBox(BBox),
}

/// The size of a grid cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CellSize {
    /// Square cells of this many metres in a local transverse Mercator projection centred on
    /// the region (scale error below 0.1 % is checked).
    Metres(f64),
    /// Cells of this many degrees of latitude and of longitude (the paper's mode, e.g. 0.005).
    Degrees(f64),
}

/// What grid to build: region, cell size and memory limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    /// The region.
    pub region: Region,
    /// The cell size.
    pub cell: CellSize,
    /// The most memory a build may use, bytes (estimated before anything is allocated).
    pub memory_limit: u64,
}

impl GridSpec {
    /// Metric cells of `size` metres over the charts' coverage.
    pub fn metres(size: f64) -> Self {
        Self {
            region: Region::Coverage,
            cell: CellSize::Metres(size),
            memory_limit: DEFAULT_MEMORY_LIMIT,
        }
    }

    /// Cells of `deg` degrees over the charts' coverage.
    pub fn degrees(deg: f64) -> Self {
        Self {
            cell: CellSize::Degrees(deg),
            ..Self::metres(1.0)
        }
    }

    /// The same spec over a box in degrees.
    pub fn with_region(mut self, region: BBox) -> Self {
        self.region = Region::BBox(region);
        self
    }

    /// The same spec over a box given as the command line's `--bbox` gives it: south, west,
    /// north, east (degrees). A convenience for [`GridSpec::with_region`].
    pub fn with_bbox(self, south: f64, west: f64, north: f64, east: f64) -> Self {
        self.with_region(BBox::new(west, south, east, north))
    }

    /// The same spec with another memory limit (bytes).
    pub fn with_memory_limit(mut self, bytes: u64) -> Self {
        self.memory_limit = bytes;
        self
    }
}

/// The frame and shape a spec gives over a coverage extent.
#[derive(Debug)]
pub(crate) struct Layout {
    pub frame: Frame,
    pub width: u32,
    pub height: u32,
    /// Largest point scale factor of the projection over the region (1 for degree grids).
    pub max_scale: f64,
    /// Smallest metres per cell along a column and along a row over the region, for
    /// distances that must never be overestimated.
    pub min_cell_m: (f64, f64),
}

fn invalid(kind: InputKind) -> GridError {
    GridError::InvalidInput { kind }
}

/// Lays out the grid: checks the region, the overlap with `coverage`, the scale error and the
/// memory estimate.
pub(crate) fn layout(
    spec: &GridSpec,
    coverage: BBox,
    clearance: bool,
) -> Result<Layout, GridError> {
    let bbox = match spec.region {
        Region::Coverage => coverage,
        Region::BBox(b) => {
            let BBox {
                west,
                south,
                east,
                north,
            } = b;
            if !b.to_array().iter().all(|v| v.is_finite())
                || south >= north
                || west >= east
                || south < -90.0
                || north > 90.0
            {
                return Err(invalid(InputKind::Region {
                    south,
                    west,
                    north,
                    east,
                }));
            }
            // Boxes that only touch leave no cell to grid.
            if west >= coverage.east
                || east <= coverage.west
                || south >= coverage.north
                || north <= coverage.south
            {
                return Err(GridError::NoOverlap {
                    region: b,
                    charts: coverage,
                });
            }
            b
        }
    };
    let BBox {
        west,
        south,
        east,
        north,
    } = bbox;
    let (frame, wf, hf, max_scale, min_cell_m) = match spec.cell {
        CellSize::Degrees(d) => {
            if !(d.is_finite() && d > 0.0) {
                return Err(invalid(InputKind::CellDegrees { size: d }));
            }
            let wf = ((east - west) / d).ceil().max(1.0);
            let hf = ((north - south) / d).ceil().max(1.0);
            // Smallest metres per degree of longitude is at the latitude farthest from the
            // equator; of latitude, nearest the equator.
            let far = south.abs().max(north.abs());
            let near = if south <= 0.0 && north >= 0.0 {
                0.0
            } else {
                south.abs().min(north.abs())
            };
            let mx = crate::projection::metres_per_degree(far).0;
            let my = crate::projection::metres_per_degree(near).1;
            let frame = Frame::Degrees {
                west,
                north,
                dlon: d,
                dlat: d,
            };
            (frame, wf, hf, 1.0, (d * mx, d * my))
        }
        CellSize::Metres(size) => {
            if !(size.is_finite() && size > 0.0) {
                return Err(invalid(InputKind::CellMetres { size }));
            }
            let lon0 = (west + east) / 2.0;
            let lat0 = (south + north) / 2.0;
            let proj = LocalProjection::new(lon0, lat0);
            let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            // The box's outline, 64 steps a side including corners and mid-points: TM bends
            // parallels, so the extreme northing of an edge can lie at its middle.
            const STEPS: u32 = 64;
            for i in 0..=STEPS {
                let t = f64::from(i) / f64::from(STEPS);
                let lon = west + t * (east - west);
                let lat = south + t * (north - south);
                for (x, y) in [
                    proj.forward(lon, south),
                    proj.forward(lon, north),
                    proj.forward(west, lat),
                    proj.forward(east, lat),
                ] {
                    xmin = xmin.min(x);
                    xmax = xmax.max(x);
                    ymin = ymin.min(y);
                    ymax = ymax.max(y);
                }
            }
            let half = xmin.abs().max(xmax.abs());
            if half.is_nan() || half > MAX_HALF_WIDTH_M {
                return Err(GridError::RegionTooWide {
                    half_width_km: half / 1000.0,
                    limit_km: MAX_HALF_WIDTH_M / 1000.0,
                });
            }
            let near = if south <= 0.0 && north >= 0.0 {
                0.0
            } else {
                south.abs().min(north.abs())
            };
            let max_scale = proj.scale_at(half, near);
            let wf = ((xmax - xmin) / size).ceil().max(1.0);
            let hf = ((ymax - ymin) / size).ceil().max(1.0);
            let frame = Frame::Metric {
                projection: proj,
                x0: xmin,
                y0: ymax,
                size,
            };
            (frame, wf, hf, max_scale, (size, size))
        }
    };
    let per_cell = BUILD_BYTES_PER_CELL
        + if clearance {
            CLEARANCE_BYTES_PER_CELL
        } else {
            0
        };
    let cells = wf * hf;
    let estimated = cells * per_cell as f64;
    if estimated > spec.memory_limit as f64 || wf > f64::from(u32::MAX) || hf > f64::from(u32::MAX)
    {
        return Err(GridError::MemoryLimit {
            width: wf as u64,
            height: hf as u64,
            estimated_bytes: estimated as u64,
            kept_bytes: (cells * KEPT_BYTES_PER_CELL as f64) as u64,
            limit_bytes: spec.memory_limit,
        });
    }
    Ok(Layout {
        frame,
        width: wf as u32,
        height: hf as u32,
        max_scale,
        min_cell_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const CHESAPEAKE: BBox = BBox::new(-76.58, 38.37, -76.06, 39.03);

    #[test]
    fn metric_layout_covers_the_box() {
        let l = layout(&GridSpec::metres(50.0), CHESAPEAKE, false).unwrap();
        // ~45 km × 73 km.
        assert!((890..=920).contains(&l.width), "{}", l.width);
        assert!((1460..=1480).contains(&l.height), "{}", l.height);
        assert!(l.max_scale > 1.0 && l.max_scale < 1.0001);
        for (lon, lat) in [(-76.58, 38.37), (-76.06, 39.03), (-76.58, 39.03)] {
            let (c, r) = l.frame.to_grid(encroute_s57::LonLat::new(lon, lat));
            assert!(
                c >= -1e-9 && r >= -1e-9 && c <= f64::from(l.width) && r <= f64::from(l.height)
            );
        }
    }

    #[test]
    fn bad_specs_are_refused_with_the_numbers() {
        let e = layout(&GridSpec::metres(0.01), CHESAPEAKE, false).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, GridError::MemoryLimit { .. }), "{msg}");
        assert!(
            msg.contains("MiB") && msg.contains("limit of 2048 MiB"),
            "{msg}"
        );
        let e = layout(
            &GridSpec::metres(50.0).with_bbox(10.0, 10.0, 11.0, 11.0),
            CHESAPEAKE,
            false,
        )
        .unwrap_err();
        assert!(matches!(e, GridError::NoOverlap { .. }));
        assert!(e.to_string().contains("N 11.00000") && e.to_string().contains("W -76.58000"));
        assert!(layout(&GridSpec::degrees(-1.0), CHESAPEAKE, false).is_err());
        assert!(matches!(
            layout(
                &GridSpec::metres(500.0).with_bbox(38.0, -80.0, 39.0, -70.0),
                CHESAPEAKE,
                false
            ),
            Err(GridError::RegionTooWide { .. })
        ));
    }
}
