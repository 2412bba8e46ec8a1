//! A traffic separation scheme written as an S-57 cell by the project's own ISO 8211 writer
//! ([`encroute_s57::testing::CellBuilder`]), shaped like a real approach through a strait:
//!
//! - a strait 7 km wide between two coasts (LNDARE), running east, then bending to north-east
//!   at the bend point B;
//! - two lanes (TSSLPT) 2 km wide, the east-bound one on the south (starboard) side with ORIENT
//!   090° before the bend and 045° after it, the west-bound one on the north side with 270° and
//!   225°;
//! - a separation zone (TSEZNE) 2 km wide between them before the bend, interrupted for 3 km
//!   (a crossing point), and a separation line (TSELNE) on the axis after the bend;
//! - the scheme's boundary (TSSBND) along the lanes' outer edges;
//! - in open water west of the strait a roundabout: a circular separation zone of 1 km radius
//!   and a TSSRON ring out to 3.5 km, where the lanes end;
//! - deep water (DEPARE 20–50 m) and coverage (M_COVR) over the whole cell.
//!
//! Positions are in a local plane: metres east (`x`) and north (`y`) of the bend, and along
//! the scheme by its axis and an offset to the right of the axis (`along`, `right`).

use encroute_s57::testing::CellBuilder;
use encroute_s57::{Chart, LonLat};

pub const CELL: &str = "ZZ5TSS02";
const LON0: f64 = 2.0;
const LAT0: f64 = 51.5;
/// Metres per degree of latitude and longitude at 51.5° N (to 0.1 %).
const M_PER_DEG_LAT: f64 = 111_250.0;
const M_PER_DEG_LON: f64 = 69_440.0;

/// Where the axis starts (west), bends and ends (north-east), metres east and north.
pub const WEST_END: (f64, f64) = (-17_500.0, 0.0);
pub const NE_LENGTH: f64 = 12_000.0;
/// The roundabout's centre, its zone's radius and its ring's outer radius.
pub const ROUNDABOUT: (f64, f64) = (-21_000.0, 0.0);
pub const ZONE_R: f64 = 1_000.0;
pub const RING_R: f64 = 3_500.0;
/// The interruption of the separation zone (x range, before the bend).
pub const GAP: (f64, f64) = (-9_000.0, -6_000.0);
/// Where the strait's coasts begin (x), and their offset from the axis.
pub const COAST_FROM: f64 = -14_000.0;
pub const COAST_OFFSET: f64 = 3_500.0;

/// The position `x` metres east and `y` north of the bend.
pub fn lonlat(x: f64, y: f64) -> LonLat {
    LonLat::new(LON0 + x / M_PER_DEG_LON, LAT0 + y / M_PER_DEG_LAT)
}

/// Metres east and north of the bend of a position.
pub fn plane(p: LonLat) -> (f64, f64) {
    (
        (p.lon - LON0) * M_PER_DEG_LON,
        (p.lat - LAT0) * M_PER_DEG_LAT,
    )
}

fn ll(p: (f64, f64)) -> (f64, f64) {
    let q = lonlat(p.0, p.1);
    (q.lon, q.lat)
}

const H: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// The point `right` metres to the right of the axis at the start of the part before the bend
/// (`east = false`, at `x`) or at distance `along` after the bend (`east = true`).
fn west_part(x: f64, right: f64) -> (f64, f64) {
    (x, -right)
}

fn ne_part(along: f64, right: f64) -> (f64, f64) {
    (along * H + right * H, along * H - right * H)
}

/// The point at offset `right` on the bisector of the bend (the miter point).
fn miter(right: f64) -> (f64, f64) {
    // The normals (0, −1) and (H, −H) average to a direction 22.5° off each; the miter lies
    // right / cos 22.5° along it.
    let (nx, ny) = (H, -1.0 - H);
    let len = nx.hypot(ny);
    let k = right / (22.5f64.to_radians().cos() * len);
    (nx * k, ny * k)
}

/// The band between offsets `r0` and `r1` of the part before the bend, from `x0` to `x1`
/// (`x1 = None`: to the bend's miter).
fn band_west(x0: f64, x1: Option<f64>, r0: f64, r1: f64) -> Vec<(f64, f64)> {
    let (a, b) = match x1 {
        Some(x1) => (west_part(x1, r0), west_part(x1, r1)),
        None => (miter(r0), miter(r1)),
    };
    vec![west_part(x0, r0), a, b, west_part(x0, r1)]
}

/// The band between offsets `r0` and `r1` of the part after the bend.
fn band_ne(r0: f64, r1: f64) -> Vec<(f64, f64)> {
    vec![
        miter(r0),
        ne_part(NE_LENGTH, r0),
        ne_part(NE_LENGTH, r1),
        miter(r1),
    ]
}

fn circle(c: (f64, f64), r: f64, n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// The scheme's areas in the local plane, for the tests' own geometry checks.
pub struct Plane {
    /// East-bound lane parts (before, after the bend) with their ORIENT.
    pub east_lanes: Vec<(Vec<(f64, f64)>, f64)>,
    /// West-bound lane parts with their ORIENT.
    pub west_lanes: Vec<(Vec<(f64, f64)>, f64)>,
    /// Separation zones (the two parts before the bend, the roundabout's).
    pub zones: Vec<Vec<(f64, f64)>>,
    /// The separation line after the bend.
    pub line: Vec<(f64, f64)>,
}

/// The scheme's geometry.
pub fn plane_areas() -> Plane {
    let west = WEST_END.0;
    Plane {
        east_lanes: vec![
            (band_west(west, None, 1_000.0, 3_000.0), 90.0),
            (band_ne(1_000.0, 3_000.0), 45.0),
        ],
        west_lanes: vec![
            (band_west(west, None, -3_000.0, -1_000.0), 270.0),
            (band_ne(-3_000.0, -1_000.0), 225.0),
        ],
        zones: vec![
            band_west(west + 1_500.0, Some(GAP.0), -1_000.0, 1_000.0),
            band_west(GAP.1, None, -1_000.0, 1_000.0),
            circle(ROUNDABOUT, ZONE_R, 48),
        ],
        line: vec![ne_part(0.0, 0.0), ne_part(NE_LENGTH, 0.0)],
    }
}

/// Writes and decodes the scheme's cell. `zones_as_land` also charts every separation zone
/// and line as land, for a build whose area policy does not block them.
pub fn chart(zones_as_land: bool) -> Chart {
    let mut cell = CellBuilder::new(CELL).with_scale(50_000).with_usage(4);
    let whole = [
        (-30_000.0, -16_000.0),
        (16_000.0, -16_000.0),
        (16_000.0, 16_000.0),
        (-30_000.0, 16_000.0),
    ]
    .map(ll);
    cell.area("M_COVR", &whole, &[("CATCOV", "1")]);
    cell.area("DEPARE", &whole, &[("DRVAL1", "20"), ("DRVAL2", "50")]);
    let p = plane_areas();
    let ring = |v: &[(f64, f64)]| v.iter().map(|&q| ll(q)).collect::<Vec<_>>();
    for (poly, orient) in p.east_lanes.iter().chain(&p.west_lanes) {
        let o = format!("{orient}");
        cell.area(
            "TSSLPT",
            &ring(poly),
            &[("ORIENT", o.as_str()), ("CATTSS", "1")],
        );
    }
    for z in &p.zones {
        cell.area("TSEZNE", &ring(z), &[]);
        if zones_as_land {
            cell.area("LNDARE", &ring(z), &[]);
        }
    }
    cell.line("TSELNE", &ring(&p.line), &[]);
    if zones_as_land {
        cell.line("LNDARE", &ring(&p.line), &[]);
    }
    let hole = ring(
        &circle(ROUNDABOUT, ZONE_R, 48)
            .into_iter()
            .rev()
            .collect::<Vec<_>>(),
    );
    cell.area_with_holes(
        "TSSRON",
        &ring(&circle(ROUNDABOUT, RING_R, 96)),
        &[&hole],
        &[("CATTSS", "1")],
    );
    for side in [3_000.0, -3_000.0] {
        let edge = vec![
            west_part(WEST_END.0, side),
            miter(side),
            ne_part(NE_LENGTH, side),
        ];
        cell.line("TSSBND", &ring(&edge), &[]);
    }
    // The strait's coasts, from COAST_FROM east, beyond the lanes' outer edges.
    for (r0, r1) in [(COAST_OFFSET, 12_000.0), (-12_000.0, -COAST_OFFSET)] {
        let mut coast = band_west(COAST_FROM, None, r0, r1);
        let ne = band_ne(r0, r1);
        // West part, then the part after the bend, as one polygon.
        coast = vec![coast[0], coast[1], ne[1], ne[2], coast[2], coast[3]];
        cell.area("LNDARE", &ring(&coast), &[]);
    }
    cell.decode().expect("the test cell decodes")
}
