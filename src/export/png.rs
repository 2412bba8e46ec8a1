//! The route drawn on its chart as a PNG a mariner reads at a glance.
//!
//! North is up (for a metric grid, up is grid north; the north arrow shows true north at the
//! centre). From bottom to top:
//!
//! - the chart: depth areas (DEPARE, DRGARE) shaded in blues by their shallowest depth
//!   (DRVAL1: drying, 0–2, 2–5, 5–10, 10–20 and ≥ 20 m, darker where shallower, as on paper
//!   charts), depth contours, land (LNDARE) in buff with its coastline;
//! - the grid: blocked water cells in translucent magenta, and free cells next to a blocked one
//!   (the paper's n > 0, where the safety weight rises) in translucent orange;
//! - dangers (wrecks, obstructions, rocks) as dark marks, area dangers outlined;
//! - the search's grid path as a thin dashed line, the smoothed route as a bold red line with a
//!   white dot at each waypoint, the start (green) and the goal (red) labelled;
//! - a scale bar in nautical miles, a north arrow, a title with the route's figures and a
//!   legend, all labelled with a built-in bitmap font.

use std::io::{self, Write};
use std::path::Path;

use encroute_grid::NavGrid;
use encroute_planner::{Route, METRES_PER_NM};
use encroute_s57::{Chart, LonLat, ObjectClass};
use tiny_skia::{Color, PathBuilder, Pixmap, PixmapPaint, PremultipliedColorU8, Rect, Transform};

pub use super::draw::depth_colour;
use super::draw::{
    circle, danger_mark, draw_contours, draw_dangers, draw_depths, draw_land, fill, paint,
    rect_path, rgb, stroke, Project,
};
use super::{font, invalid, png_encode, RouteMeta};
use crate::output::{write_atomic, OutputError};

/// Colour of land (LNDARE), the buff of paper charts.
pub const LAND: [u8; 3] = [238, 214, 160];
/// Colour of the coastline.
pub const COAST: [u8; 3] = [130, 100, 55];
/// Depth shading: (shallowest DRVAL1 of the band in metres, colour), shallow to deep. A depth
/// area takes the colour of the last band whose lower bound its DRVAL1 reaches; drying areas
/// (DRVAL1 < 0) the first.
pub const DEPTH_BANDS: [(f64, [u8; 3]); 6] = [
    (f64::NEG_INFINITY, [168, 200, 150]),
    (0.0, [100, 162, 222]),
    (2.0, [138, 188, 236]),
    (5.0, [178, 213, 245]),
    (10.0, [210, 231, 250]),
    (20.0, [240, 247, 254]),
];
/// Colour of water without a depth area (and outside the charts).
pub const NO_DEPTH: [u8; 3] = [232, 232, 232];
/// Blocked water cells (translucent magenta, the colour of dangers on an ECDIS), with alpha.
pub const BLOCKED: [u8; 4] = [180, 0, 150, 72];
/// Free cells next to a blocked one (translucent orange) at n = 1, with alpha; more blocked
/// neighbours make it more opaque.
pub const RISKY: [u8; 4] = [255, 120, 0, 90];
/// Colour of the smoothed route.
pub const ROUTE: [u8; 3] = [214, 24, 40];
/// Colour of the grid path.
pub const GRID_PATH: [u8; 3] = [40, 40, 70];
/// Colour of danger marks.
pub const DANGER: [u8; 3] = [20, 20, 40];
/// Colour of the start marker.
pub const START: [u8; 3] = [0, 150, 60];

/// How to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PngOptions {
    /// The longer side of the map in pixels (the picture adds a title and a legend).
    pub map_side: u32,
}

impl Default for PngOptions {
    /// A map of 1400 pixels on its longer side.
    fn default() -> Self {
        Self { map_side: 1400 }
    }
}

/// What to draw.
#[derive(Debug, Clone, Copy)]
pub struct PngScene<'a> {
    /// The chart the grid was built from.
    pub chart: &'a Chart,
    /// The grid the route was planned on: its extent is the map's.
    pub grid: &'a NavGrid,
    /// The route.
    pub route: &'a Route,
    /// Name (the title) and time.
    pub meta: &'a RouteMeta,
}

/// The largest side of a map, pixels.
pub const MAX_SIDE: u32 = 8192;

const MARGIN: f32 = 14.0;
const TEXT: u32 = 2; // pixels per font pixel for labels
const TITLE: u32 = 3; // pixels per font pixel for the title

/// Draws the scene (see the [module docs](self)).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for an empty grid or a map side of 0 or more than
/// [`MAX_SIDE`].
pub fn render(scene: &PngScene<'_>, options: &PngOptions) -> io::Result<Pixmap> {
    let grid = scene.grid;
    if grid.is_empty() {
        return Err(invalid("the grid has no cells to draw"));
    }
    if options.map_side == 0 || options.map_side > MAX_SIDE {
        return Err(invalid(format!(
            "the map side must be 1 to {MAX_SIDE} pixels, not {}",
            options.map_side
        )));
    }
    // Square pixels on the ground: a degree grid's cells are narrower than tall away from the
    // equator, and are drawn so.
    let (cw, ch) = grid.cell_size_m();
    let (ew, ns) = (f64::from(grid.width()) * cw, f64::from(grid.height()) * ch);
    let metres_per_px = ew.max(ns) / f64::from(options.map_side);
    if !(metres_per_px.is_finite() && metres_per_px > 0.0) {
        return Err(invalid("the grid's cells have no size on the ground"));
    }
    let (sx, sy) = (
        (cw / metres_per_px).min(64.0) as f32,
        (ch / metres_per_px).min(64.0) as f32,
    );
    let map_w = ((grid.width() as f32 * sx).round() as u32).clamp(1, MAX_SIDE);
    let map_h = ((grid.height() as f32 * sy).round() as u32).clamp(1, MAX_SIDE);
    let map = Map { grid, sx, sy };

    let mut pm = pixmap(map_w, map_h)?;
    pm.fill(rgb(NO_DEPTH));
    draw_chart(&mut pm, &map, scene.chart);
    draw_dangers(&mut pm, &map, scene.chart);
    draw_route(&mut pm, &map, scene.route);
    draw_scale_bar(&mut pm, &map);
    draw_north_arrow(&mut pm, &map);

    // The picture: title above, legend below.
    let title = scene.meta.name.clone();
    let subtitle = subtitle(scene.route);
    let legend = legend_items();
    let min_w = font::text_width(&subtitle, TEXT).max(font::text_width(&title, TITLE)) as f32
        + 2.0 * MARGIN;
    let width = (map_w as f32 + 2.0 * MARGIN).max(min_w).max(760.0).ceil();
    let (rows, legend_h) = legend_layout(&legend, width);
    let header =
        MARGIN + (font::HEIGHT * TITLE) as f32 + 10.0 + (font::HEIGHT * TEXT) as f32 + MARGIN;
    let footer = MARGIN + legend_h + 10.0 + (font::HEIGHT * TEXT) as f32 + MARGIN;
    let height = (header + map_h as f32 + footer).ceil();
    let mut canvas = pixmap(width as u32, height as u32)?;
    canvas.fill(Color::from_rgba8(252, 252, 250, 255));
    text(&mut canvas, MARGIN, MARGIN, &title, TITLE, [20, 20, 30]);
    text(
        &mut canvas,
        MARGIN,
        MARGIN + (font::HEIGHT * TITLE) as f32 + 10.0,
        &subtitle,
        TEXT,
        [60, 60, 70],
    );
    let mx = ((width - map_w as f32) / 2.0).floor();
    canvas.draw_pixmap(
        mx as i32,
        header as i32,
        pm.as_ref(),
        &PixmapPaint::default(),
        Transform::identity(),
        None,
    );
    if let Some(frame) = rect_path(
        mx - 0.5,
        header.floor() - 0.5,
        map_w as f32 + 1.0,
        map_h as f32 + 1.0,
    ) {
        stroke(&mut canvas, &frame, [40, 40, 40], 1.0, None);
    }
    let top = header.floor() + map_h as f32 + MARGIN;
    draw_legend(&mut canvas, &legend, &rows, MARGIN, top);
    let chart_names: Vec<&str> = scene.chart.cells.iter().map(|c| c.name.as_str()).collect();
    let (cw, ch) = grid.cell_size_m();
    let footnote = format!(
        "NOT FOR NAVIGATION · CHART {} · GRID {} × {} CELLS OF {:.0} × {:.0} M",
        if chart_names.is_empty() {
            "-".to_string()
        } else {
            chart_names.join(", ")
        },
        grid.width(),
        grid.height(),
        cw,
        ch
    );
    text(
        &mut canvas,
        MARGIN,
        top + legend_h + 10.0,
        &footnote,
        TEXT,
        [120, 30, 30],
    );
    Ok(canvas)
}

/// Draws the scene and writes it as PNG.
///
/// # Errors
/// As [`render`]; PNG encoding and I/O errors from `out`.
pub fn write_png<W: Write>(
    mut out: W,
    scene: &PngScene<'_>,
    options: &PngOptions,
) -> io::Result<()> {
    let pm = render(scene, options)?;
    let (width, height) = (pm.width(), pm.height());
    // RGBA with straight alpha, as PNG stores it (tiny-skia keeps it premultiplied).
    let rgba = pm.take_demultiplied();
    let mut writer = png_encode::writer(&mut out, width, height, ::png::ColorType::Rgba, None)?;
    writer.write_image_data(&rgba).map_err(png_encode::error)?;
    writer.finish().map_err(png_encode::error)
}

/// Draws the scene and writes it as PNG to `path` atomically.
///
/// # Errors
/// [`OutputError`] naming `path` when the picture cannot be drawn or written.
pub fn write_png_file(
    path: &Path,
    scene: &PngScene<'_>,
    options: &PngOptions,
) -> Result<(), OutputError> {
    write_atomic(path, |w| write_png(w, scene, options))
}

/// The line under the title: the route's figures.
fn subtitle(route: &Route) -> String {
    let m = &route.metrics;
    let clearance = if m.min_clearance_m.is_finite() {
        format!(" · MIN CLEARANCE {:.0} M", m.min_clearance_m)
    } else {
        String::new()
    };
    format!(
        "{:.2} NM · {} WAYPOINTS · {} TURNS{clearance} · {} HAZARD CELLS NEAR · {}{}",
        m.distance_nm,
        route.waypoints.len(),
        m.turns,
        m.potential_hazards,
        route.options.algorithm,
        if route.options.weights {
            " WITH SAFETY WEIGHTS"
        } else {
            ""
        }
    )
}

/// The grid's extent mapped to pixels: `sx` × `sy` pixels per cell.
struct Map<'a> {
    grid: &'a NavGrid,
    sx: f32,
    sy: f32,
}

impl Project for Map<'_> {
    fn px(&self, p: LonLat) -> Option<(f32, f32)> {
        let (c, r) = self.grid.frame().to_grid(p);
        let (x, y) = ((c as f32) * self.sx, (r as f32) * self.sy);
        (x.is_finite() && y.is_finite()).then_some((x, y))
    }
}

impl Map<'_> {
    /// Metres per pixel, west–east.
    fn metres_per_px(&self) -> f32 {
        self.grid.cell_size_m().0 as f32 / self.sx
    }
}

fn pixmap(w: u32, h: u32) -> io::Result<Pixmap> {
    Pixmap::new(w, h).ok_or_else(|| invalid(format!("cannot make a {w} × {h} picture")))
}

/// The chart under the route: depth areas in the paper-chart bands, contours, the grid's
/// blocked and risky cells, land on top.
fn draw_chart(pm: &mut Pixmap, map: &Map<'_>, chart: &Chart) {
    draw_depths(pm, map, chart, &depth_colour);
    draw_contours(pm, map, chart);
    draw_cells(pm, map);
    draw_land(pm, map, chart);
}

/// The blocked and risky cells as one translucent overlay at map resolution. When a pixel
/// covers several cells it shows the worst of them (blocked over risky over free).
fn draw_cells(pm: &mut Pixmap, map: &Map<'_>) {
    let (w, h) = (pm.width(), pm.height());
    let grid = map.grid;
    let (gw, gh) = (grid.width(), grid.height());
    let Some(mut overlay) = Pixmap::new(w, h) else {
        return;
    };
    let span = |px: u32, n: u32, s: f32| -> (u32, u32) {
        let a = ((px as f32 / s).floor() as u32).min(n - 1);
        let b = ((((px + 1) as f32) / s).ceil() as u32).clamp(a + 1, n);
        (a, b)
    };
    let cols: Vec<(u32, u32)> = (0..w).map(|x| span(x, gw, map.sx)).collect();
    let premul = |c: [u8; 4]| {
        let m = |v: u8| ((u16::from(v) * u16::from(c[3]) + 127) / 255) as u8;
        // cannot fail: every channel is premultiplied by alpha, so none exceeds it.
        PremultipliedColorU8::from_rgba(m(c[0]), m(c[1]), m(c[2]), c[3])
            .unwrap_or(PremultipliedColorU8::TRANSPARENT)
    };
    let blocked = premul(BLOCKED);
    let risky: Vec<PremultipliedColorU8> = (0..=8u16)
        .map(|n| {
            let a = (u16::from(RISKY[3]) + 18 * n.saturating_sub(1)).min(200) as u8;
            premul([RISKY[0], RISKY[1], RISKY[2], a])
        })
        .collect();
    let pixels = overlay.pixels_mut();
    for y in 0..h {
        let (r0, r1) = span(y, gh, map.sy);
        for (x, &(c0, c1)) in cols.iter().enumerate() {
            // 0 free, 1..=8 risky with n blocked neighbours, 9 blocked.
            let mut worst = 0u8;
            'cells: for r in r0..r1 {
                for c in c0..c1 {
                    let k = r as usize * gw as usize + c as usize;
                    let v = if grid.is_blocked(k) {
                        9
                    } else {
                        grid.blocked_neighbours(k)
                    };
                    worst = worst.max(v);
                    if worst == 9 {
                        break 'cells;
                    }
                }
            }
            let colour = match worst {
                0 => continue,
                9 => blocked,
                n => risky[usize::from(n)],
            };
            if let Some(p) = pixels.get_mut((y * w) as usize + x) {
                *p = colour;
            }
        }
    }
    pm.draw_pixmap(
        0,
        0,
        overlay.as_ref(),
        &PixmapPaint::default(),
        Transform::identity(),
        None,
    );
}

fn draw_route(pm: &mut Pixmap, map: &Map<'_>, route: &Route) {
    let centre =
        |c: encroute_grid::Cell| ((c.col as f32 + 0.5) * map.sx, (c.row as f32 + 0.5) * map.sy);
    // The search's path through cell centres: thin and dashed.
    let mut pb = PathBuilder::new();
    for (i, &c) in route.path.iter().enumerate() {
        let (x, y) = centre(c);
        if i == 0 {
            pb.move_to(x, y);
        } else {
            pb.line_to(x, y);
        }
    }
    if let Some(path) = pb.finish() {
        stroke(pm, &path, [255, 255, 255], 3.0, None);
        stroke(pm, &path, GRID_PATH, 1.3, Some((5.0, 3.0)));
    }
    // The smoothed route: bold with a white casing.
    let pts: Vec<(f32, f32)> = route.waypoints.iter().filter_map(|&p| map.px(p)).collect();
    let mut pb = PathBuilder::new();
    for (i, &(x, y)) in pts.iter().enumerate() {
        if i == 0 {
            pb.move_to(x, y);
        } else {
            pb.line_to(x, y);
        }
    }
    if let Some(path) = pb.finish() {
        stroke(pm, &path, [255, 255, 255], 7.0, None);
        stroke(pm, &path, ROUTE, 3.5, None);
    }
    for &(x, y) in pts.iter().skip(1).take(pts.len().saturating_sub(2)) {
        if let Some(c) = circle(x, y, 4.0) {
            fill(pm, &c, [255, 255, 255], 255);
            stroke(pm, &c, ROUTE, 2.0, None);
        }
    }
    let (Some(&start), Some(&goal)) = (pts.first(), pts.last()) else {
        return;
    };
    for (at, colour, label) in [(start, START, "START"), (goal, ROUTE, "GOAL")] {
        let (x, y) = at;
        if let Some(c) = circle(x, y, 8.0) {
            fill(pm, &c, colour, 255);
            stroke(pm, &c, [255, 255, 255], 2.5, None);
        }
        if let Some(c) = circle(x, y, 3.0) {
            fill(pm, &c, [255, 255, 255], 255);
        }
        label_box(pm, x + 13.0, y - 7.0, label, colour);
    }
}

/// Text on a white box, kept inside the map.
fn label_box(pm: &mut Pixmap, x: f32, y: f32, label: &str, colour: [u8; 3]) {
    let (tw, th) = (
        font::text_width(label, TEXT) as f32,
        (font::HEIGHT * TEXT) as f32,
    );
    let (w, h) = (pm.width() as f32, pm.height() as f32);
    let x = if x + tw + 6.0 > w { x - tw - 32.0 } else { x }.max(2.0);
    let y = y.clamp(2.0, (h - th - 6.0).max(2.0));
    if let Some(r) = rect_path(x - 3.0, y - 3.0, tw + 6.0, th + 6.0) {
        fill(pm, &r, [255, 255, 255], 225);
        stroke(pm, &r, colour, 1.0, None);
    }
    text(pm, x, y, label, TEXT, colour);
}

/// Draws `label` with its top-left corner at (x, y), `scale` pixels per font pixel.
fn text(pm: &mut Pixmap, x: f32, y: f32, label: &str, scale: u32, colour: [u8; 3]) {
    let mut p = paint(colour, 255);
    p.anti_alias = false;
    let k = scale as f32;
    let (x, y) = (x.round(), y.round());
    font::for_each_pixel(label, |fx, fy| {
        if let Some(r) = Rect::from_xywh(x + fx as f32 * k, y + fy as f32 * k, k, k) {
            pm.fill_rect(r, &p, Transform::identity(), None);
        }
    });
}

/// A round length in nautical miles for a scale bar at most `max_nm` long.
pub fn scale_length_nm(max_nm: f64) -> f64 {
    const STEPS: [f64; 3] = [1.0, 2.0, 5.0];
    let mut best = 0.01;
    let mut decade = 0.01;
    while decade <= 10_000.0 {
        for s in STEPS {
            if s * decade <= max_nm {
                best = s * decade;
            }
        }
        decade *= 10.0;
    }
    best
}

/// A length in nautical miles as a label (`0.5 NM`, `2 NM`).
fn nm_label(nm: f64) -> String {
    let mut s = format!("{nm:.2}");
    while s.ends_with('0') {
        s.pop();
    }
    if s.ends_with('.') {
        s.pop();
    }
    format!("{s} NM")
}

fn draw_scale_bar(pm: &mut Pixmap, map: &Map<'_>) {
    let px_per_nm = METRES_PER_NM as f32 / map.metres_per_px();
    if !(px_per_nm.is_finite() && px_per_nm > 0.0) {
        return;
    }
    let max_px = (pm.width() as f32 * 0.3).max(60.0);
    let nm = scale_length_nm(f64::from(max_px / px_per_nm));
    let len = nm as f32 * px_per_nm;
    let label = nm_label(nm);
    let th = (font::HEIGHT * TEXT) as f32;
    let (x0, y0) = (12.0, pm.height() as f32 - 12.0 - 10.0);
    let box_w = len.max(font::text_width(&label, TEXT) as f32) + 16.0;
    if let Some(r) = rect_path(x0 - 8.0, y0 - th - 14.0, box_w, th + 28.0) {
        fill(pm, &r, [255, 255, 255], 215);
    }
    // Four alternating black and white parts with a black outline.
    for i in 0..4 {
        let seg = len / 4.0;
        if let Some(r) = rect_path(x0 + seg * i as f32, y0, seg, 6.0) {
            let c = if i % 2 == 0 {
                [20, 20, 20]
            } else {
                [255, 255, 255]
            };
            fill(pm, &r, c, 255);
        }
    }
    if let Some(r) = rect_path(x0, y0, len, 6.0) {
        stroke(pm, &r, [20, 20, 20], 1.0, None);
    }
    text(pm, x0, y0 - th - 5.0, &label, TEXT, [20, 20, 20]);
}

fn draw_north_arrow(pm: &mut Pixmap, map: &Map<'_>) {
    // True north at the centre of the map, as a unit vector in pixels.
    let grid = map.grid;
    let (cw, chh) = (
        f64::from(grid.width()) / 2.0,
        f64::from(grid.height()) / 2.0,
    );
    let c = grid.frame().to_lonlat(cw, chh);
    let (dx, dy) = match (map.px(c), map.px(LonLat::new(c.lon, c.lat + 0.01))) {
        (Some(a), Some(b)) => {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let n = dx.hypot(dy);
            if n > 0.0 {
                (dx / n, dy / n)
            } else {
                (0.0, -1.0)
            }
        }
        _ => (0.0, -1.0),
    };
    let (px, py) = (-dy, dx); // perpendicular
    let (cx, cy) = (pm.width() as f32 - 34.0, 54.0);
    if let Some(bg) = circle(cx, cy, 27.0) {
        fill(pm, &bg, [255, 255, 255], 215);
        stroke(pm, &bg, [60, 60, 60], 1.0, None);
    }
    let tip = (cx + dx * 20.0, cy + dy * 20.0);
    let tail = (cx - dx * 14.0, cy - dy * 14.0);
    let left = (cx - dx * 8.0 + px * 8.0, cy - dy * 8.0 + py * 8.0);
    let right = (cx - dx * 8.0 - px * 8.0, cy - dy * 8.0 - py * 8.0);
    let mut dark = PathBuilder::new();
    dark.move_to(tip.0, tip.1);
    dark.line_to(left.0, left.1);
    dark.line_to(tail.0, tail.1);
    dark.close();
    let mut light = PathBuilder::new();
    light.move_to(tip.0, tip.1);
    light.line_to(right.0, right.1);
    light.line_to(tail.0, tail.1);
    light.close();
    if let Some(p) = dark.finish() {
        fill(pm, &p, [20, 20, 20], 255);
    }
    if let Some(p) = light.finish() {
        fill(pm, &p, [255, 255, 255], 255);
        stroke(pm, &p, [20, 20, 20], 1.0, None);
    }
    let (tw, th) = (
        font::text_width("N", TEXT) as f32,
        (font::HEIGHT * TEXT) as f32,
    );
    // "N" beyond the tip, outside the circle's arrow.
    let (nx, ny) = (cx + dx * 34.0 - tw / 2.0, cy + dy * 34.0 - th / 2.0);
    let (nx, ny) = (nx.clamp(2.0, pm.width() as f32 - tw - 2.0), ny.max(2.0));
    if let Some(r) = rect_path(nx - 3.0, ny - 3.0, tw + 6.0, th + 6.0) {
        fill(pm, &r, [255, 255, 255], 215);
    }
    text(pm, nx, ny, "N", TEXT, [20, 20, 20]);
}

/// One legend entry: how its swatch is drawn, and its label.
enum Swatch {
    Fill([u8; 3], u8),
    Line([u8; 3], f32, bool),
    Dot,
    Danger,
}

fn legend_items() -> Vec<(Swatch, String)> {
    let mut v = vec![(Swatch::Fill(LAND, 255), "LAND".to_string())];
    let names = ["DRYING", "0-2 M", "2-5 M", "5-10 M", "10-20 M", "≥ 20 M"];
    for ((_, c), n) in DEPTH_BANDS.iter().zip(names) {
        v.push((Swatch::Fill(*c, 255), n.to_string()));
    }
    v.push((
        Swatch::Fill([BLOCKED[0], BLOCKED[1], BLOCKED[2]], BLOCKED[3]),
        "BLOCKED".into(),
    ));
    v.push((
        Swatch::Fill([RISKY[0], RISKY[1], RISKY[2]], RISKY[3] + 40),
        "NEXT TO BLOCKED".into(),
    ));
    v.push((Swatch::Danger, "WRECK / ROCK / OBSTRUCTION".into()));
    v.push((Swatch::Line(GRID_PATH, 1.3, true), "GRID PATH".into()));
    v.push((Swatch::Line(ROUTE, 3.5, false), "ROUTE".into()));
    v.push((Swatch::Dot, "WAYPOINT".into()));
    v
}

const SWATCH_W: f32 = 30.0;
const ITEM_GAP: f32 = 22.0;

fn swatch_width(swatch: &Swatch) -> f32 {
    match swatch {
        Swatch::Danger => 46.0,
        _ => SWATCH_W,
    }
}

/// Places legend items in rows within `width`: for each item its (x, row), and the height.
fn legend_layout(items: &[(Swatch, String)], width: f32) -> (Vec<(f32, u32)>, f32) {
    let mut out = Vec::with_capacity(items.len());
    let (mut x, mut row) = (MARGIN, 0u32);
    for (swatch, label) in items {
        let w = swatch_width(swatch) + 8.0 + font::text_width(label, TEXT) as f32;
        if x > MARGIN && x + w > width - MARGIN {
            x = MARGIN;
            row += 1;
        }
        out.push((x, row));
        x += w + ITEM_GAP;
    }
    let rows = row + 1;
    (
        out,
        rows as f32 * (font::HEIGHT * TEXT) as f32 + (rows - 1) as f32 * 10.0,
    )
}

fn draw_legend(pm: &mut Pixmap, items: &[(Swatch, String)], at: &[(f32, u32)], _x: f32, top: f32) {
    let th = (font::HEIGHT * TEXT) as f32;
    for ((swatch, label), &(x, row)) in items.iter().zip(at) {
        let y = top + row as f32 * (th + 10.0);
        let mid = y + th / 2.0;
        match *swatch {
            Swatch::Fill(c, a) => {
                if let Some(r) = rect_path(x, y, SWATCH_W, th) {
                    if a < 255 {
                        fill(pm, &r, DEPTH_BANDS[4].1, 255);
                    }
                    fill(pm, &r, c, a);
                    stroke(pm, &r, [90, 90, 90], 1.0, None);
                }
            }
            Swatch::Line(c, w, dashed) => {
                let mut pb = PathBuilder::new();
                pb.move_to(x + 1.0, mid);
                pb.line_to(x + SWATCH_W - 1.0, mid);
                if let Some(p) = pb.finish() {
                    stroke(pm, &p, c, w, dashed.then_some((5.0, 3.0)));
                }
            }
            Swatch::Dot => {
                let mut pb = PathBuilder::new();
                pb.move_to(x + 1.0, mid);
                pb.line_to(x + SWATCH_W - 1.0, mid);
                if let Some(p) = pb.finish() {
                    stroke(pm, &p, ROUTE, 3.5, None);
                }
                if let Some(c) = circle(x + SWATCH_W / 2.0, mid, 4.0) {
                    fill(pm, &c, [255, 255, 255], 255);
                    stroke(pm, &c, ROUTE, 2.0, None);
                }
            }
            Swatch::Danger => {
                danger_mark(pm, ObjectClass::WRECKS, x + 7.0, mid);
                danger_mark(pm, ObjectClass::UWTROC, x + 23.0, mid);
                danger_mark(pm, ObjectClass::OBSTRN, x + 39.0, mid);
            }
        }
        text(
            pm,
            x + swatch_width(swatch) + 8.0,
            y,
            label,
            TEXT,
            [30, 30, 40],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::testing;
    use encroute_grid::Frame;

    #[test]
    fn depth_bands_run_from_drying_to_deep() {
        assert_eq!(depth_colour(Some(-1.0)), DEPTH_BANDS[0].1);
        assert_eq!(depth_colour(Some(0.0)), DEPTH_BANDS[1].1);
        assert_eq!(depth_colour(Some(3.0)), DEPTH_BANDS[2].1);
        assert_eq!(depth_colour(Some(25.0)), DEPTH_BANDS[5].1);
        assert_eq!(depth_colour(None), NO_DEPTH);
    }

    #[test]
    fn scale_bars_have_round_lengths() {
        assert_eq!(scale_length_nm(1.3), 1.0);
        assert_eq!(scale_length_nm(0.7), 0.5);
        assert_eq!(scale_length_nm(4.9), 2.0);
        assert_eq!(nm_label(0.5), "0.5 NM");
        assert_eq!(nm_label(2.0), "2 NM");
    }

    #[test]
    fn a_small_scene_draws_and_encodes() {
        let frame = Frame::Degrees {
            west: -76.4,
            north: 39.0,
            dlon: 0.01,
            dlat: 0.01,
        };
        let mut mask = vec![false; 100];
        mask[55] = true;
        let grid = NavGrid::from_mask(frame, 10, 10, &mask).unwrap();
        let route = testing::route();
        let meta = RouteMeta::new("Test");
        let chart = Chart::default();
        let scene = PngScene {
            chart: &chart,
            grid: &grid,
            route: &route,
            meta: &meta,
        };
        let pm = render(&scene, &PngOptions { map_side: 200 }).unwrap();
        assert!(pm.width() >= 760);
        let mut out = Vec::new();
        write_png(&mut out, &scene, &PngOptions { map_side: 200 }).unwrap();
        assert_eq!(&out[1..4], b"PNG");
        assert!(render(&scene, &PngOptions { map_side: 0 }).is_err());
    }
}
