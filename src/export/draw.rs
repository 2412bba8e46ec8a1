//! Drawing the chart's layers onto a picture through a projection: the route picture
//! ([`super::png`], on the grid's own frame) and the map tiles ([`super::tile`], in Web
//! Mercator) draw depth areas, contours, land and dangers with the same code and colours.

use encroute_s57::{AttributeCode, Chart, Geometry, LonLat, ObjectClass, Polygon};
use tiny_skia::{
    Color, FillRule, LineCap, LineJoin, Paint, Path as SkPath, PathBuilder, Pixmap, Rect, Stroke,
    StrokeDash, Transform,
};

use super::png::{COAST, DANGER, DEPTH_BANDS, LAND, NO_DEPTH};

/// Where a position falls on the picture, in pixels (`None`: it cannot be drawn).
pub(crate) trait Project {
    /// The pixel of `p`: x to the east (right), y to the south (down).
    fn px(&self, p: LonLat) -> Option<(f32, f32)>;
}

pub(crate) fn rgb(c: [u8; 3]) -> Color {
    Color::from_rgba8(c[0], c[1], c[2], 255)
}

pub(crate) fn paint(c: [u8; 3], alpha: u8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c[0], c[1], c[2], alpha);
    p.anti_alias = true;
    p
}

pub(crate) fn stroke(
    pm: &mut Pixmap,
    path: &SkPath,
    c: [u8; 3],
    width: f32,
    dash: Option<(f32, f32)>,
) {
    let st = Stroke {
        width,
        line_cap: LineCap::Round,
        line_join: LineJoin::Round,
        dash: dash.and_then(|(on, off)| StrokeDash::new(vec![on, off], 0.0)),
        ..Stroke::default()
    };
    pm.stroke_path(path, &paint(c, 255), &st, Transform::identity(), None);
}

pub(crate) fn fill(pm: &mut Pixmap, path: &SkPath, c: [u8; 3], alpha: u8) {
    pm.fill_path(
        path,
        &paint(c, alpha),
        FillRule::EvenOdd,
        Transform::identity(),
        None,
    );
}

pub(crate) fn rect_path(x: f32, y: f32, w: f32, h: f32) -> Option<SkPath> {
    Rect::from_xywh(x, y, w, h).map(PathBuilder::from_rect)
}

pub(crate) fn circle(x: f32, y: f32, r: f32) -> Option<SkPath> {
    PathBuilder::from_circle(x, y, r)
}

/// A path through `points` (closed rings when `close`), skipping unmappable positions.
pub(crate) fn add_line(pb: &mut PathBuilder, map: &dyn Project, points: &[LonLat], close: bool) {
    let mut first = true;
    for &p in points {
        let Some((x, y)) = map.px(p) else { continue };
        if first {
            pb.move_to(x, y);
            first = false;
        } else {
            pb.line_to(x, y);
        }
    }
    if close && !first {
        pb.close();
    }
}

pub(crate) fn polygons_path(map: &dyn Project, polygons: &[Polygon]) -> Option<SkPath> {
    let mut pb = PathBuilder::new();
    for p in polygons {
        add_line(&mut pb, map, &p.exterior, true);
        for h in &p.holes {
            add_line(&mut pb, map, h, true);
        }
    }
    pb.finish()
}

pub(crate) fn lines_path(map: &dyn Project, chains: &[Vec<LonLat>]) -> Option<SkPath> {
    let mut pb = PathBuilder::new();
    for c in chains {
        add_line(&mut pb, map, c, false);
    }
    pb.finish()
}

/// The shading of a depth area with shallowest depth `drval1`.
pub fn depth_colour(drval1: Option<f64>) -> [u8; 3] {
    match drval1 {
        None => NO_DEPTH,
        Some(d) => DEPTH_BANDS
            .iter()
            .rev()
            .find(|(lo, _)| d >= *lo)
            .map_or(DEPTH_BANDS[0].1, |(_, c)| *c),
    }
}

/// Depth areas (DEPARE, DRGARE), each filled with `shade` of its shallowest depth (DRVAL1).
pub(crate) fn draw_depths(
    pm: &mut Pixmap,
    map: &dyn Project,
    chart: &Chart,
    shade: &dyn Fn(Option<f64>) -> [u8; 3],
) {
    for class in [ObjectClass::DEPARE, ObjectClass::DRGARE] {
        for f in chart.features_of(class) {
            if let Geometry::Area(polys) = &f.geometry {
                if let Some(path) = polygons_path(map, polys) {
                    fill(pm, &path, shade(f.attr_f64(AttributeCode::DRVAL1)), 255);
                }
            }
        }
    }
}

/// Depth contours (DEPCNT) as thin blue lines.
pub(crate) fn draw_contours(pm: &mut Pixmap, map: &dyn Project, chart: &Chart) {
    for f in chart.features_of(ObjectClass::DEPCNT) {
        if let Geometry::Line(chains) = &f.geometry {
            if let Some(path) = lines_path(map, chains) {
                stroke(pm, &path, [110, 140, 185], 0.8, None);
            }
        }
    }
}

/// Land (LNDARE) in buff with its coastline; land lines and points as coast.
pub(crate) fn draw_land(pm: &mut Pixmap, map: &dyn Project, chart: &Chart) {
    for f in chart.features_of(ObjectClass::LNDARE) {
        match &f.geometry {
            Geometry::Area(polys) => {
                if let Some(path) = polygons_path(map, polys) {
                    fill(pm, &path, LAND, 255);
                    stroke(pm, &path, COAST, 1.0, None);
                }
            }
            Geometry::Line(chains) => {
                if let Some(path) = lines_path(map, chains) {
                    stroke(pm, &path, COAST, 1.5, None);
                }
            }
            Geometry::Point(p) => {
                if let Some(path) = map.px(*p).and_then(|(x, y)| circle(x, y, 2.5)) {
                    fill(pm, &path, LAND, 255);
                    stroke(pm, &path, COAST, 1.0, None);
                }
            }
            _ => {}
        }
    }
}

/// Dangers (wrecks, obstructions, rocks) as dark marks, area dangers outlined.
pub(crate) fn draw_dangers(pm: &mut Pixmap, map: &dyn Project, chart: &Chart) {
    for class in [
        ObjectClass::OBSTRN,
        ObjectClass::WRECKS,
        ObjectClass::UWTROC,
    ] {
        for f in chart.features_of(class) {
            match &f.geometry {
                Geometry::Point(p) => {
                    if let Some((x, y)) = map.px(*p) {
                        danger_mark(pm, class, x, y);
                    }
                }
                Geometry::Area(polys) => {
                    if let Some(path) = polygons_path(map, polys) {
                        fill(pm, &path, DANGER, 40);
                        stroke(pm, &path, DANGER, 1.2, Some((3.0, 2.5)));
                    }
                }
                Geometry::Line(chains) => {
                    if let Some(path) = lines_path(map, chains) {
                        stroke(pm, &path, DANGER, 1.2, Some((3.0, 2.5)));
                    }
                }
                _ => {}
            }
        }
    }
}

/// A wreck as a hull with masts, a rock as an asterisk, an obstruction as a dotted circle.
pub(crate) fn danger_mark(pm: &mut Pixmap, class: ObjectClass, x: f32, y: f32) {
    let mut pb = PathBuilder::new();
    if class == ObjectClass::WRECKS {
        pb.move_to(x - 6.0, y);
        pb.line_to(x + 6.0, y);
        for dx in [-3.0, 0.0, 3.0] {
            pb.move_to(x + dx, y - 3.5);
            pb.line_to(x + dx, y + 3.5);
        }
    } else if class == ObjectClass::UWTROC {
        pb.move_to(x - 4.5, y);
        pb.line_to(x + 4.5, y);
        pb.move_to(x, y - 4.5);
        pb.line_to(x, y + 4.5);
        pb.move_to(x - 3.2, y - 3.2);
        pb.line_to(x + 3.2, y + 3.2);
        pb.move_to(x - 3.2, y + 3.2);
        pb.line_to(x + 3.2, y - 3.2);
    } else if let Some(c) = circle(x, y, 4.5) {
        if let Some(halo) = circle(x, y, 6.0) {
            fill(pm, &halo, [255, 255, 255], 150);
        }
        stroke(pm, &c, DANGER, 1.5, Some((1.5, 1.5)));
        return;
    }
    if let Some(path) = pb.finish() {
        stroke(pm, &path, [255, 255, 255], 3.5, None);
        stroke(pm, &path, DANGER, 1.5, None);
    }
}
