//! A figure's tree drawn node by node, in document order: each opaque,
//! axis-aligned line or rectangle whose edges fall on device pixels'
//! boundaries (the grid, axes, ticks, dashes of a level, legend samples)
//! filled straight into the canvas, everything else drawn by resvg.
//!
//! Such a shape covers whole pixels and paints them its colour, which
//! resvg does too, but only after stroking it to a path, building and
//! sorting its edges and scanning them row by row: a figure has hundreds of
//! these shapes, which were a good part of its drawing time.

use resvg::tiny_skia::{FillRule, PathSegment, PixmapMut, Rect, Transform};
use resvg::usvg::{self, LineCap, Node, Paint, PaintOrder, ShapeRendering};

/// Draws `tree` at `scale` device pixels per SVG pixel onto `pixmap`, as
/// `resvg::render` would; a tree with a node this module cannot place
/// exactly (an image, a gradient, a moved path) is left to resvg whole.
pub fn render(tree: &usvg::Tree, scale: f32, pixmap: &mut PixmapMut) {
    let transform = Transform::from_scale(scale, scale);
    if tree.root().children().iter().all(drawn_here) {
        draw_nodes(tree.root(), scale, transform, pixmap);
    } else {
        resvg::render(tree, transform, pixmap);
    }
}

/// The nodes of `group`, in order, at `transform` (which is `scale`).
fn draw_nodes(group: &usvg::Group, scale: f32, transform: Transform, pixmap: &mut PixmapMut) {
    for node in group.children() {
        match node {
            Node::Path(path) => match crisp_box(path, scale) {
                Some((area, colour)) => paint_area(pixmap, area, colour),
                None => draw_path(path, transform, pixmap),
            },
            Node::Group(inner) if !inner.should_isolate() && inner.transform().is_identity() => {
                draw_nodes(inner, scale, transform, pixmap);
            }
            _ => {
                // `render_node` draws a node at its own bounding box's
                // origin; shifted back, it lands where `render` puts it
                // (a node without a box draws nothing there either).
                let Some(bbox) = node.abs_layer_bounding_box() else { continue };
                resvg::render_node(node, transform.pre_translate(bbox.x(), bbox.y()), pixmap);
            }
        }
    }
}

/// Whether [`render`] draws `node` as resvg does: a path painted with
/// plain colours, text, a group with a box (which `resvg::render_node`
/// places by it), or a group of such nodes that moves none of them.
fn drawn_here(node: &Node) -> bool {
    match node {
        Node::Path(path) => {
            path.abs_transform().is_identity()
                && path.fill().is_none_or(|f| matches!(f.paint(), Paint::Color(_)))
                && path.stroke().is_none_or(|s| matches!(s.paint(), Paint::Color(_)))
        }
        Node::Text(_) => true,
        Node::Group(group) => {
            let flat = !group.should_isolate() && group.transform().is_identity();
            if flat { group.children().iter().all(drawn_here) } else { group.abs_layer_bounding_box().is_some() }
        }
        Node::Image(_) => false,
    }
}

/// A path as resvg's own drawing of it does: fill and stroke in their
/// order, each in its colour and opacity, antialiased unless asked not to.
fn draw_path(path: &usvg::Path, transform: Transform, pixmap: &mut PixmapMut) {
    if !path.is_visible() {
        return;
    }
    let paint = |c: &usvg::Color, opacity: usvg::Opacity| {
        let mut paint = resvg::tiny_skia::Paint::default();
        paint.set_color_rgba8(c.red, c.green, c.blue, opacity.to_u8());
        paint.anti_alias = path.rendering_mode().use_shape_antialiasing();
        paint
    };
    let fill = |pixmap: &mut PixmapMut| {
        let bounds = path.data().bounds();
        // resvg leaves out the fill of a horizontal or vertical line.
        if let Some(fill) = path.fill().filter(|_| bounds.width() > 0.0 && bounds.height() > 0.0)
            && let Paint::Color(c) = fill.paint()
        {
            let rule = match fill.rule() {
                usvg::FillRule::NonZero => FillRule::Winding,
                usvg::FillRule::EvenOdd => FillRule::EvenOdd,
            };
            pixmap.fill_path(path.data(), &paint(c, fill.opacity()), rule, transform, None);
        }
    };
    let stroke = |pixmap: &mut PixmapMut| {
        if let Some(stroke) = path.stroke()
            && let Paint::Color(c) = stroke.paint()
        {
            pixmap.stroke_path(path.data(), &paint(c, stroke.opacity()), &stroke.to_tiny_skia(), transform, None);
        }
    };
    if path.paint_order() == PaintOrder::FillAndStroke {
        fill(pixmap);
        stroke(pixmap);
    } else {
        stroke(pixmap);
        fill(pixmap);
    }
}

/// Device pixels `[x0, x1) × [y0, y1)`.
type Area = [i64; 4];

/// The pixels a node covers and its colour, if it is one opaque solid
/// rectangle on whole device pixels: a `<rect>` fill, or the stroke of a
/// horizontal or vertical line with butt caps.
fn crisp_box(path: &usvg::Path, scale: f32) -> Option<(Area, [u8; 3])> {
    if !path.is_visible() || path.rendering_mode() != ShapeRendering::CrispEdges || !path.abs_transform().is_identity()
    {
        return None;
    }
    let bounds = path.data().bounds();
    // resvg leaves out the fill of a horizontal or vertical line.
    let fill = path.fill().filter(|_| bounds.width() > 0.0 && bounds.height() > 0.0);
    let (area, paint) = match (fill, path.stroke()) {
        (Some(fill), None) if is_rectangle(path.data()) && fill.opacity().to_u8() == 255 => (bounds, fill.paint()),
        (None, Some(stroke))
            if stroke.linecap() == LineCap::Butt
                && stroke.dasharray().is_none()
                && stroke.opacity().to_u8() == 255
                && path.data().points().len() == 2 =>
        {
            let half = stroke.width().get() / 2.0;
            let area = if bounds.width() == 0.0 {
                Rect::from_ltrb(bounds.left() - half, bounds.top(), bounds.right() + half, bounds.bottom())
            } else if bounds.height() == 0.0 {
                Rect::from_ltrb(bounds.left(), bounds.top() - half, bounds.right(), bounds.bottom() + half)
            } else {
                None
            }?;
            (area, stroke.paint())
        }
        _ => return None,
    };
    let Paint::Color(c) = paint else { return None };
    let whole = |v: f32| -> Option<i64> {
        let d = v * scale;
        (d.is_finite() && d.fract() == 0.0).then_some(d as i64)
    };
    let area = [whole(area.left())?, whole(area.top())?, whole(area.right())?, whole(area.bottom())?];
    Some((area, [c.red, c.green, c.blue]))
}

/// Whether a path is one axis-aligned rectangle, as usvg makes of a
/// `<rect>` without rounded corners.
fn is_rectangle(data: &resvg::tiny_skia::Path) -> bool {
    let one_contour = data.segments().filter(|s| matches!(s, PathSegment::MoveTo(_))).count() == 1;
    let points = data.points();
    if !one_contour {
        return false;
    }
    let corners = match points.len() {
        4 => points,
        5 if points[4] == points[0] => &points[..4],
        _ => return false,
    };
    (0..4).all(|k| {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        (a.x == b.x) != (a.y == b.y)
    })
}

/// Paints `area`, clipped to the canvas, opaque `colour`.
fn paint_area(pixmap: &mut PixmapMut, area: Area, colour: [u8; 3]) {
    let (w, h) = (i64::from(pixmap.width()), i64::from(pixmap.height()));
    let [x0, y0, x1, y1] = [area[0].clamp(0, w), area[1].clamp(0, h), area[2].clamp(0, w), area[3].clamp(0, h)];
    if x0 >= x1 || y0 >= y1 {
        return;
    }
    let pixel = [colour[0], colour[1], colour[2], 255];
    let (row, from, to) = (4 * w as usize, 4 * x0 as usize, 4 * x1 as usize);
    for y in y0 as usize..y1 as usize {
        for p in pixmap.data_mut()[y * row + from..y * row + to].chunks_exact_mut(4) {
            p.copy_from_slice(&pixel);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::raster::{for_raster, parse};
    use crate::plot::{Band, COLORS, Dash, Figure, Level, Line, Panel, Size, Span};
    use resvg::tiny_skia::Pixmap;

    /// Every pixel of a figure drawn here and by `resvg::render`, at both
    /// sizes: the same, with many of its shapes filled directly.
    #[test]
    fn draws_what_resvg_draws() {
        let x: Vec<f64> = (0..3000).map(|i| i as f64 * 0.01).collect();
        let fig = Figure {
            title: "lines, levels, bands, spans, marks".into(),
            x_label: "t [s]".into(),
            panels: vec![Panel {
                y_label: "p [bar]".into(),
                lines: vec![
                    Line::new("a", x.clone(), x.iter().map(|v| (2.0 * v).sin()).collect(), COLORS[0], 1),
                    Line::new("b", x.clone(), x.iter().map(|v| (v * 0.2).floor() * 0.1).collect(), COLORS[1], 2),
                ],
                dashes: vec![Dash::Solid, Dash::Dotted],
                levels: vec![Level { y: 0.6, label: "limit".into(), color: COLORS[2], dash: Dash::Dashed }],
                bands: vec![Band { lo: -0.3, hi: 0.3, label: "±0.3".into(), color: COLORS[3] }],
                spans: vec![Span { start: 5.0, end: 9.0, label: "window".into() }],
                marks: vec![(12.0, "step".into())],
                ..Default::default()
            }],
        };
        for size in [Size::Desktop, Size::Phone] {
            let scale = size.density();
            let tree = parse(&for_raster(&fig.svg_at(size).unwrap(), scale)).unwrap();
            let (w, h) = ((tree.size().width() * scale) as u32, (tree.size().height() * scale) as u32);
            let crisp = tree
                .root()
                .children()
                .iter()
                .filter(|n| matches!(n, Node::Path(p) if crisp_box(p, scale).is_some()))
                .count();
            if size == Size::Desktop {
                assert!(crisp > 100, "{crisp} shapes filled directly");
            }
            assert!(tree.root().children().iter().all(drawn_here));
            let mut ours = Pixmap::new(w, h).unwrap();
            let mut theirs = ours.clone();
            render(&tree, scale, &mut ours.as_mut());
            resvg::render(&tree, Transform::from_scale(scale, scale), &mut theirs.as_mut());
            assert!(ours.data() == theirs.data(), "{size:?}: pixels differ");
        }
    }
}
