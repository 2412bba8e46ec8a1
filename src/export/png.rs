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
//! - the areas that shape the route beyond the dangers: those the vessel's rules keep out of,
//!   price or prefer (caution, restricted and military areas, traffic schemes, …) and its
//!   keep-out and keep-in zones, each in the colour of its kind and the line of its effect
//!   (see `rule_areas.rs`);
//! - dangers (wrecks, obstructions, rocks) as dark marks, area dangers outlined;
//! - a scale bar in nautical miles and a north arrow;
//! - the search's grid path as a thin dashed line, the smoothed route as a bold red line with a
//!   white dot at each waypoint (along the arcs of its turns, inside the corners, when it was
//!   planned with a turn radius), the start (green) and the goal (red), labelled where the
//!   labels are clear of the scale bar, the north arrow and each other;
//! - a title with the route's figures (its clearance as every output states it) and a legend
//!   of what the picture holds, all labelled with a built-in bitmap font.
//!
//! The file also says its title and figures in words: PNG text chunks `Title` and
//! `Description`.

use std::io::{self, Write};
use std::path::Path;

use encroute_grid::{NavGrid, VesselProfile};
use encroute_planner::{Route, METRES_PER_NM};
use encroute_s57::{Chart, LonLat, ObjectClass};
use tiny_skia::{Color, PathBuilder, Pixmap, PixmapPaint, PremultipliedColorU8, Rect, Transform};

pub use super::draw::depth_colour;
use super::draw::{
    circle, danger_mark, draw_contours, draw_dangers, draw_depths, draw_land, fill, paint,
    rect_path, rgb, stroke, Project,
};
use super::rule_areas::{self, draw_rule_areas, rule_areas, RuleArea, Style};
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
    /// Name (the title), time and the route's report (its clearance in the figures).
    pub meta: &'a RouteMeta,
    /// The vessel the grid was built for: the areas its rules keep out of, price or prefer
    /// and its keep-out and keep-in zones are drawn.
    pub vessel: &'a VesselProfile,
}

/// The largest side of a map, pixels.
pub const MAX_SIDE: u32 = 8192;

const MARGIN: f32 = 14.0;
const TEXT: u32 = 2; // pixels per font pixel for labels
const TITLE: u32 = 3; // pixels per font pixel for the title

/// A rectangle on the picture, pixels: its left, top, width and height.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PxRect {
    x: f32,
    y: f32,
    w: f32,
    h: f32,
}

impl PxRect {
    /// The area the two rectangles share, square pixels (0 when apart or touching).
    fn overlap(&self, o: &PxRect) -> f32 {
        let w = (self.x + self.w).min(o.x + o.w) - self.x.max(o.x);
        let h = (self.y + self.h).min(o.y + o.h) - self.y.max(o.y);
        w.max(0.0) * h.max(0.0)
    }

    /// The smallest rectangle holding both.
    fn union(&self, o: &PxRect) -> PxRect {
        let (x, y) = (self.x.min(o.x), self.y.min(o.y));
        let (r, b) = (
            (self.x + self.w).max(o.x + o.w),
            (self.y + self.h).max(o.y + o.h),
        );
        PxRect {
            x,
            y,
            w: r - x,
            h: b - y,
        }
    }

    /// The same moved by (`dx`, `dy`).
    #[cfg(test)]
    fn offset(&self, dx: f32, dy: f32) -> PxRect {
        PxRect {
            x: self.x + dx,
            y: self.y + dy,
            ..*self
        }
    }
}

/// The scale bar: where it is drawn on the map and the box behind it.
struct ScaleBar {
    /// Left end and top of the bar.
    x0: f32,
    y0: f32,
    /// Length, pixels.
    len: f32,
    /// Its label (`"5 NM"`).
    label: String,
    /// The white box behind bar and label.
    bounds: PxRect,
}

/// The north arrow: its centre, true north as a unit vector in pixels, where its "N" goes and
/// the box holding it all.
struct NorthArrow {
    cx: f32,
    cy: f32,
    dx: f32,
    dy: f32,
    n_at: (f32, f32),
    bounds: PxRect,
}

/// A START or GOAL label: its marker's centre, its text's top-left corner and the box drawn
/// behind it.
struct Label {
    text: &'static str,
    colour: [u8; 3],
    marker: (f32, f32),
    at: (f32, f32),
    bounds: PxRect,
}

/// Where everything of the picture goes, before anything is drawn.
struct Layout<'a> {
    map: Map<'a>,
    map_w: u32,
    map_h: u32,
    /// The areas the vessel's rules act on, in drawing order.
    areas: Vec<RuleArea<'a>>,
    /// On the map: the scale bar (if the map has a scale), the north arrow, the labels.
    scale_bar: Option<ScaleBar>,
    north: NorthArrow,
    labels: Vec<Label>,
    /// The canvas: its size, the map's top-left corner on it, the title lines, the legend
    /// (items, their places, the box they fill) and the footnote's top.
    width: f32,
    height: f32,
    map_at: (f32, f32),
    title: String,
    subtitle: String,
    legend: Vec<(Swatch, String)>,
    legend_at: Vec<(f32, u32)>,
    legend_box: PxRect,
    footnote_y: f32,
}

/// Lays the scene out (see [`render`] for the errors).
fn layout<'a>(scene: &PngScene<'a>, options: &PngOptions) -> io::Result<Layout<'a>> {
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

    let scale_bar = scale_bar(&map, map_w, map_h);
    let north = north_arrow(&map, map_w);
    let mut obstacles: Vec<PxRect> = scale_bar.iter().map(|b| b.bounds).collect();
    obstacles.push(north.bounds);
    let labels = place_labels(&map, scene.route, (map_w, map_h), obstacles);

    let areas = rule_areas(scene.chart, scene.vessel);
    let title = scene.meta.name.clone();
    let subtitle = subtitle(scene.route, scene.meta);
    let legend = legend_items(&areas);
    let min_w = font::text_width(&subtitle, TEXT).max(font::text_width(&title, TITLE)) as f32
        + 2.0 * MARGIN;
    let width = (map_w as f32 + 2.0 * MARGIN).max(min_w).max(760.0).ceil();
    let (legend_at, legend_h) = legend_layout(&legend, width);
    let header =
        MARGIN + (font::HEIGHT * TITLE) as f32 + 10.0 + (font::HEIGHT * TEXT) as f32 + MARGIN;
    let footer = MARGIN + legend_h + 10.0 + (font::HEIGHT * TEXT) as f32 + MARGIN;
    let height = (header + map_h as f32 + footer).ceil();
    let map_at = (((width - map_w as f32) / 2.0).floor(), header.floor());
    let top = map_at.1 + map_h as f32 + MARGIN;
    Ok(Layout {
        map,
        map_w,
        map_h,
        areas,
        scale_bar,
        north,
        labels,
        width,
        height,
        map_at,
        title,
        subtitle,
        legend,
        legend_at,
        legend_box: PxRect {
            x: MARGIN,
            y: top,
            w: width - 2.0 * MARGIN,
            h: legend_h,
        },
        footnote_y: top + legend_h + 10.0,
    })
}

/// Draws the scene (see the [module docs](self)).
///
/// # Errors
/// [`io::ErrorKind::InvalidInput`] for an empty grid or a map side of 0 or more than
/// [`MAX_SIDE`].
pub fn render(scene: &PngScene<'_>, options: &PngOptions) -> io::Result<Pixmap> {
    draw(scene, &layout(scene, options)?)
}

/// Draws the scene as `layout` lays it out.
fn draw(scene: &PngScene<'_>, layout: &Layout<'_>) -> io::Result<Pixmap> {
    let map = &layout.map;
    let mut pm = pixmap(layout.map_w, layout.map_h)?;
    pm.fill(rgb(NO_DEPTH));
    draw_chart(&mut pm, map, scene.chart);
    draw_rule_areas(&mut pm, map, &layout.areas);
    draw_dangers(&mut pm, map, scene.chart);
    // The scale bar and the north arrow under the route: a marker is never hidden, and the
    // labels keep clear of both.
    if let Some(bar) = &layout.scale_bar {
        draw_scale_bar(&mut pm, bar);
    }
    draw_north_arrow(&mut pm, &layout.north);
    draw_route(&mut pm, map, scene.route);
    for label in &layout.labels {
        draw_label(&mut pm, label);
    }

    // The picture: title above, legend below.
    let mut canvas = pixmap(layout.width as u32, layout.height as u32)?;
    canvas.fill(Color::from_rgba8(252, 252, 250, 255));
    text(
        &mut canvas,
        MARGIN,
        MARGIN,
        &layout.title,
        TITLE,
        [20, 20, 30],
    );
    text(
        &mut canvas,
        MARGIN,
        MARGIN + (font::HEIGHT * TITLE) as f32 + 10.0,
        &layout.subtitle,
        TEXT,
        [60, 60, 70],
    );
    let (mx, my) = layout.map_at;
    canvas.draw_pixmap(
        mx as i32,
        my as i32,
        pm.as_ref(),
        &PixmapPaint::default(),
        Transform::identity(),
        None,
    );
    if let Some(frame) = rect_path(
        mx - 0.5,
        my - 0.5,
        layout.map_w as f32 + 1.0,
        layout.map_h as f32 + 1.0,
    ) {
        stroke(&mut canvas, &frame, [40, 40, 40], 1.0, None);
    }
    draw_legend(
        &mut canvas,
        &layout.legend,
        &layout.legend_at,
        layout.legend_box.y,
    );
    let grid = scene.grid;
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
        layout.footnote_y,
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
    let layout = layout(scene, options)?;
    let pm = draw(scene, &layout)?;
    let (width, height) = (pm.width(), pm.height());
    // RGBA with straight alpha, as PNG stores it (tiny-skia keeps it premultiplied).
    let rgba = pm.take_demultiplied();
    let text = [
        ("Title", layout.title.as_str()),
        ("Description", layout.subtitle.as_str()),
    ];
    let mut writer =
        png_encode::writer_with_text(&mut out, width, height, ::png::ColorType::Rgba, None, &text)?;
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

/// The line under the title, the route's figures: `"36.85 NM · 46 waypoints · 36 turns ·
/// clearance 88.1 m · 0 hazard cells near · improved-astar with safety weights"`, with the
/// route's clearance as every output states it ([`RouteMeta::clearance`]). The picture draws
/// it in capitals; the PNG's `Description` text holds it as it is here.
pub fn subtitle(route: &Route, meta: &RouteMeta) -> String {
    let m = &route.metrics;
    format!(
        "{:.2} NM · {} waypoints · {} turns · {} · {} hazard cells near · {}{}",
        m.distance_nm,
        route.waypoints.len(),
        m.turns,
        meta.clearance(route),
        m.potential_hazards,
        route.options.algorithm,
        if route.options.weights {
            " with safety weights"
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
    // The smoothed route: bold with a white casing, along the arcs of its turns.
    let pts: Vec<(f32, f32)> = route.waypoints.iter().filter_map(|&p| map.px(p)).collect();
    let mut pb = PathBuilder::new();
    for (i, &(x, y)) in sailed_px(map, route, &pts).iter().enumerate() {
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
    for (at, colour, _) in endpoints(map, route) {
        let (x, y) = at;
        if let Some(c) = circle(x, y, MARKER_R) {
            fill(pm, &c, colour, 255);
            stroke(pm, &c, [255, 255, 255], 2.5, None);
        }
        if let Some(c) = circle(x, y, 3.0) {
            fill(pm, &c, [255, 255, 255], 255);
        }
    }
}

/// The route's line in pixels: through the corners `pts`, or along the arcs of its turns when
/// it was planned with a turn radius ([`Route::turns`]; pixels are square on the ground, so
/// the arcs are the planner's).
fn sailed_px(map: &Map<'_>, route: &Route, pts: &[(f32, f32)]) -> Vec<(f32, f32)> {
    let Some(turns) = route
        .turns
        .as_ref()
        .filter(|_| pts.len() == route.waypoints.len())
    else {
        return pts.to_vec();
    };
    let mpp = f64::from(map.metres_per_px());
    let corners: Vec<[f64; 2]> = pts
        .iter()
        .map(|&(x, y)| [f64::from(x), f64::from(y)])
        .collect();
    let radii: Vec<f64> = turns.radii_m.iter().map(|r| r / mpp).collect();
    encroute_grid::wheel_over::sailed(&corners, &radii, 2.0)
        .into_iter()
        .map(|p| (p[0] as f32, p[1] as f32))
        .collect()
}

/// Radius of the START and GOAL markers, pixels.
const MARKER_R: f32 = 8.0;
/// Room between a marker's centre and its label, pixels.
const LABEL_GAP: f32 = 13.0;
/// Padding of a label's box around its text, pixels.
const LABEL_PAD: f32 = 3.0;

/// The route's start and goal on the map: pixel, colour and label.
fn endpoints(map: &Map<'_>, route: &Route) -> Vec<((f32, f32), [u8; 3], &'static str)> {
    let first = route.waypoints.first().and_then(|&p| map.px(p));
    let last = route.waypoints.last().and_then(|&p| map.px(p));
    match (first, last) {
        (Some(s), Some(g)) => vec![(s, START, "START"), (g, ROUTE, "GOAL")],
        _ => Vec::new(),
    }
}

/// How much farther a label may go from its marker, step by step, when every place nearer
/// is taken, pixels (a leader line then joins them).
const LABEL_FARTHER: [f32; 6] = [0.0, 12.0, 26.0, 42.0, 60.0, 90.0];

/// Places the START and GOAL labels beside their markers, inside the map, clear of
/// `obstacles` (the scale bar, the north arrow), the markers and the labels placed before
/// it: to the right, the left, above, below or at a corner, in that order of preference,
/// as near as a clear place is; where none is clear, where it overlaps least.
fn place_labels(
    map: &Map<'_>,
    route: &Route,
    (w, h): (u32, u32),
    mut obstacles: Vec<PxRect>,
) -> Vec<Label> {
    let ends = endpoints(map, route);
    let th = (font::HEIGHT * TEXT) as f32;
    for &((x, y), _, _) in &ends {
        let r = MARKER_R + 1.5;
        obstacles.push(PxRect {
            x: x - r,
            y: y - r,
            w: 2.0 * r,
            h: 2.0 * r,
        });
    }
    let (w, h) = (w as f32, h as f32);
    let mut labels: Vec<Label> = Vec::new();
    for ((x, y), colour, text) in ends {
        let tw = font::text_width(text, TEXT) as f32;
        let pad = LABEL_PAD + 2.0;
        let boxed = |(tx, ty): (f32, f32)| {
            let tx = tx.clamp(pad, (w - tw - pad).max(pad));
            let ty = ty.clamp(pad, (h - th - pad).max(pad));
            let bounds = PxRect {
                x: tx - LABEL_PAD,
                y: ty - LABEL_PAD,
                w: tw + 2.0 * LABEL_PAD,
                h: th + 2.0 * LABEL_PAD,
            };
            ((tx, ty), bounds)
        };
        let cost = |b: &PxRect| -> f32 { obstacles.iter().map(|o| b.overlap(o)).sum() };
        let (mut at, mut bounds) = boxed((x + LABEL_GAP, y - th / 2.0));
        let mut least = cost(&bounds);
        'far: for farther in LABEL_FARTHER {
            let g = LABEL_GAP + farther;
            let d = g * std::f32::consts::FRAC_1_SQRT_2;
            let candidates = [
                (x + g, y - th / 2.0),
                (x - g - tw, y - th / 2.0),
                (x - tw / 2.0, y - g - th),
                (x - tw / 2.0, y + g),
                (x + d, y - d - th),
                (x + d, y + d),
                (x - d - tw, y - d - th),
                (x - d - tw, y + d),
            ];
            for c in candidates {
                if least == 0.0 {
                    break 'far;
                }
                let (a, b) = boxed(c);
                let k = cost(&b);
                if k < least {
                    (at, bounds, least) = (a, b, k);
                }
            }
        }
        obstacles.push(bounds);
        labels.push(Label {
            text,
            colour,
            marker: (x, y),
            at,
            bounds,
        });
    }
    labels
}

/// A label: its text on a white box, joined to its marker by a leader line when the box had
/// to go farther than beside it.
fn draw_label(pm: &mut Pixmap, label: &Label) {
    let b = label.bounds;
    let (mx, my) = label.marker;
    let (nx, ny) = (mx.clamp(b.x, b.x + b.w), my.clamp(b.y, b.y + b.h));
    let far = (nx - mx).hypot(ny - my);
    if far > LABEL_GAP + 2.0 {
        // From the marker's rim to the box.
        let k = (MARKER_R + 1.5) / far;
        let mut pb = PathBuilder::new();
        pb.move_to(mx + (nx - mx) * k, my + (ny - my) * k);
        pb.line_to(nx, ny);
        if let Some(p) = pb.finish() {
            stroke(pm, &p, [255, 255, 255], 3.0, None);
            stroke(pm, &p, label.colour, 1.2, None);
        }
    }
    if let Some(r) = rect_path(b.x, b.y, b.w, b.h) {
        fill(pm, &r, [255, 255, 255], 225);
        stroke(pm, &r, label.colour, 1.0, None);
    }
    text(pm, label.at.0, label.at.1, label.text, TEXT, label.colour);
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

/// The scale bar of a map `w` × `h` pixels: in its lower left corner, at most 30 % of its width
/// long; `None` when the map has no scale.
fn scale_bar(map: &Map<'_>, w: u32, h: u32) -> Option<ScaleBar> {
    let px_per_nm = METRES_PER_NM as f32 / map.metres_per_px();
    if !(px_per_nm.is_finite() && px_per_nm > 0.0) {
        return None;
    }
    let max_px = (w as f32 * 0.3).max(60.0);
    let nm = scale_length_nm(f64::from(max_px / px_per_nm));
    let len = nm as f32 * px_per_nm;
    let label = nm_label(nm);
    let th = (font::HEIGHT * TEXT) as f32;
    let (x0, y0) = (12.0, h as f32 - 12.0 - 10.0);
    let box_w = len.max(font::text_width(&label, TEXT) as f32) + 16.0;
    Some(ScaleBar {
        x0,
        y0,
        len,
        label,
        bounds: PxRect {
            x: x0 - 8.0,
            y: y0 - th - 14.0,
            w: box_w,
            h: th + 28.0,
        },
    })
}

fn draw_scale_bar(pm: &mut Pixmap, bar: &ScaleBar) {
    let th = (font::HEIGHT * TEXT) as f32;
    let (x0, y0, len) = (bar.x0, bar.y0, bar.len);
    let b = bar.bounds;
    if let Some(r) = rect_path(b.x, b.y, b.w, b.h) {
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
    text(pm, x0, y0 - th - 5.0, &bar.label, TEXT, [20, 20, 20]);
}

/// The north arrow of a map `w` pixels wide: in its upper right corner, pointing to true north
/// at the map's centre.
fn north_arrow(map: &Map<'_>, w: u32) -> NorthArrow {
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
    let (cx, cy) = (w as f32 - 34.0, 54.0);
    let (tw, th) = (
        font::text_width("N", TEXT) as f32,
        (font::HEIGHT * TEXT) as f32,
    );
    // "N" beyond the tip, outside the circle's arrow.
    let (nx, ny) = (cx + dx * 34.0 - tw / 2.0, cy + dy * 34.0 - th / 2.0);
    let (nx, ny) = (nx.clamp(2.0, w as f32 - tw - 2.0), ny.max(2.0));
    let disc = PxRect {
        x: cx - 28.0,
        y: cy - 28.0,
        w: 56.0,
        h: 56.0,
    };
    let n_box = PxRect {
        x: nx - 3.0,
        y: ny - 3.0,
        w: tw + 6.0,
        h: th + 6.0,
    };
    NorthArrow {
        cx,
        cy,
        dx,
        dy,
        n_at: (nx, ny),
        bounds: disc.union(&n_box),
    }
}

fn draw_north_arrow(pm: &mut Pixmap, arrow: &NorthArrow) {
    let (cx, cy, dx, dy) = (arrow.cx, arrow.cy, arrow.dx, arrow.dy);
    let (px, py) = (-dy, dx); // perpendicular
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
    let (nx, ny) = arrow.n_at;
    if let Some(r) = rect_path(nx - 3.0, ny - 3.0, tw + 6.0, th + 6.0) {
        fill(pm, &r, [255, 255, 255], 215);
    }
    text(pm, nx, ny, "N", TEXT, [20, 20, 20]);
}

/// One legend entry: how its swatch is drawn, and its label.
enum Swatch {
    Fill([u8; 3], u8),
    Area(Style),
    Line([u8; 3], f32, bool),
    Dot,
    Danger,
}

/// The legend: the chart's colours, the grid's, the dangers, the areas the rules act on that
/// the picture holds ([`rule_areas::kinds`]), the route.
fn legend_items(areas: &[RuleArea<'_>]) -> Vec<(Swatch, String)> {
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
    for (family, effect) in rule_areas::kinds(areas) {
        v.push((
            Swatch::Area(rule_areas::style(family, effect)),
            rule_areas::label(family, effect),
        ));
    }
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

fn draw_legend(pm: &mut Pixmap, items: &[(Swatch, String)], at: &[(f32, u32)], top: f32) {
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
            Swatch::Area(st) => {
                if let Some(r) = rect_path(x + 1.0, y + 1.0, SWATCH_W - 2.0, th - 2.0) {
                    fill(pm, &r, DEPTH_BANDS[4].1, 255);
                    if st.fill_alpha > 0 {
                        fill(pm, &r, st.colour, st.fill_alpha);
                    }
                    stroke(
                        pm,
                        &r,
                        st.colour,
                        st.width,
                        st.dash.map(|(a, b)| (a / 2.0, b / 2.0)),
                    );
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

    /// Asserts that no two of the label, scale bar, north arrow and legend boxes of `layout`
    /// overlap, and that the labels lie inside the map.
    fn assert_clear(layout: &Layout<'_>) {
        let (w, h) = (layout.map_w as f32, layout.map_h as f32);
        let mut others: Vec<(&str, PxRect)> = vec![("north arrow", layout.north.bounds)];
        if let Some(bar) = &layout.scale_bar {
            others.push(("scale bar", bar.bounds));
        }
        let (mx, my) = layout.map_at;
        assert_eq!(layout.labels.len(), 2);
        for (i, l) in layout.labels.iter().enumerate() {
            let b = l.bounds;
            assert!(
                b.x >= 0.0 && b.y >= 0.0 && b.x + b.w <= w && b.y + b.h <= h,
                "{} at {b:?} leaves the {w} × {h} map",
                l.text
            );
            for (what, o) in &others {
                assert_eq!(
                    b.overlap(o),
                    0.0,
                    "{} {b:?} overlaps the {what} {o:?}",
                    l.text
                );
            }
            // On the canvas: clear of the legend below the map.
            let on_canvas = b.offset(mx, my);
            assert_eq!(
                on_canvas.overlap(&layout.legend_box),
                0.0,
                "{} {on_canvas:?} overlaps the legend {:?}",
                l.text,
                layout.legend_box
            );
            for other in &layout.labels[i + 1..] {
                assert_eq!(b.overlap(&other.bounds), 0.0, "the labels overlap");
            }
        }
    }

    #[test]
    fn start_and_goal_labels_keep_clear_of_the_scale_bar_north_arrow_and_legend() {
        // 100 × 100 cells of 0.001°: a map of 400 pixels a side at most.
        let frame = Frame::Degrees {
            west: -76.4,
            north: 39.0,
            dlon: 0.001,
            dlat: 0.001,
        };
        let grid = NavGrid::from_mask(frame, 100, 100, &[false; 10_000]).unwrap();
        let (chart, vessel, meta) = (
            Chart::default(),
            VesselProfile::new(2.0),
            RouteMeta::new("t"),
        );
        let options = PngOptions { map_side: 400 };
        fn laid_out<'a>(
            (chart, grid, meta, vessel): (&'a Chart, &'a NavGrid, &'a RouteMeta, &'a VesselProfile),
            route: &'a Route,
            options: &PngOptions,
        ) -> Layout<'a> {
            let scene = PngScene {
                chart,
                grid,
                route,
                meta,
                vessel,
            };
            layout(&scene, options).unwrap()
        }
        let parts = (&chart, &grid, &meta, &vessel);
        let base = testing::route();
        let empty = laid_out(parts, &base, &options);
        let (bar, north) = (empty.scale_bar.as_ref().unwrap().bounds, empty.north.bounds);
        let map = &empty.map;
        let at = |x: f32, y: f32| {
            grid.frame()
                .to_lonlat(f64::from(x / map.sx), f64::from(y / map.sy))
        };
        // Endpoints on the scale bar, under the north arrow, in the corners and on the edges,
        // and a goal right beside the start.
        let (w, h) = (empty.map_w as f32, empty.map_h as f32);
        let places = [
            (bar.x + bar.w / 2.0, bar.y + bar.h / 2.0),
            (north.x + north.w / 2.0, north.y + north.h / 2.0),
            (bar.x + bar.w - 2.0, bar.y + 4.0),
            (north.x - 4.0, north.y + north.h - 4.0),
            (3.0, 3.0),
            (w - 3.0, h - 3.0),
            (w / 2.0, h - 2.0),
            (w - 2.0, h / 2.0),
            (w / 2.0, h / 2.0),
            (w / 2.0 + 12.0, h / 2.0 + 4.0),
        ];
        for &a in &places {
            for &b in &places {
                if a == b {
                    continue;
                }
                let mut route = testing::route();
                route.waypoints = vec![at(a.0, a.1), at(b.0, b.1)];
                assert_clear(&laid_out(parts, &route, &options));
            }
        }
        // The first two places are in the scale bar's and the north arrow's boxes: the labels
        // moved out of them, not the markers.
        let mut route = testing::route();
        route.waypoints = vec![at(places[0].0, places[0].1), at(places[1].0, places[1].1)];
        let l = laid_out(parts, &route, &options);
        let ends = endpoints(&l.map, &route);
        let inside = |p: (f32, f32), r: &PxRect| {
            p.0 > r.x && p.0 < r.x + r.w && p.1 > r.y && p.1 < r.y + r.h
        };
        assert!(inside(ends[0].0, &bar) && inside(ends[1].0, &north));
    }

    #[test]
    fn the_demo_picture_keeps_its_labels_clear_and_states_the_true_clearance() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/noaa/US4MD81M/US4MD81M.000"
        );
        let chart = encroute_s57::open(path).unwrap();
        let vessel = VesselProfile::new(2.5).with_ukc(0.5);
        let grid =
            encroute_grid::build(&chart, &vessel, &encroute_grid::GridSpec::metres(200.0)).unwrap();
        let route = encroute_planner::plan(
            &grid,
            LonLat::new(-76.370, 38.990),
            LonLat::new(-76.349, 38.410),
            &encroute_planner::PlanOptions::default(),
        )
        .unwrap();
        let report = crate::report::RouteReport::checked(&route, &[&chart], &vessel).unwrap();
        let clearance = report.min_clearance_m.unwrap();
        let meta = RouteMeta::new("demo").with_report(report);
        let scene = PngScene {
            chart: &chart,
            grid: &grid,
            route: &route,
            meta: &meta,
            vessel: &vessel,
        };
        let l = layout(&scene, &PngOptions::default()).unwrap();
        assert_clear(&l);
        assert!(
            l.subtitle
                .contains(&format!("· clearance {clearance:.1} m ·")),
            "{}",
            l.subtitle
        );
        // The caution and military areas that price the demo's route are drawn and named.
        let legend: Vec<&str> = l.legend.iter().map(|(_, t)| t.as_str()).collect();
        for want in [
            "CAUTION AREA, COSTS MORE",
            "RESTRICTED / MILITARY AREA, COSTS MORE",
        ] {
            assert!(legend.contains(&want), "{legend:?}");
        }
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
        let vessel = VesselProfile::new(2.0);
        let scene = PngScene {
            chart: &chart,
            grid: &grid,
            route: &route,
            meta: &meta,
            vessel: &vessel,
        };
        let pm = render(&scene, &PngOptions { map_side: 200 }).unwrap();
        assert!(pm.width() >= 760);
        let mut out = Vec::new();
        write_png(&mut out, &scene, &PngOptions { map_side: 200 }).unwrap();
        assert_eq!(&out[1..4], b"PNG");
        assert!(render(&scene, &PngOptions { map_side: 0 }).is_err());
    }
}
