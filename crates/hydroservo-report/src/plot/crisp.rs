//! A figure's tree drawn node by node, in document order: each opaque,
//! axis-aligned line or rectangle whose edges fall on device pixels'
//! boundaries (the grid, axes, ticks, dashes of a level, legend samples)
//! filled straight into the canvas, and each such rectangle under an
//! element opacity (a shaded window or band, its legend swatch) blended
//! straight into it; everything else drawn by resvg.
//!
//! Such a shape covers whole pixels and paints them its colour, which
//! resvg does too, but only after stroking it to a path, building and
//! sorting its edges and scanning them row by row: a figure has hundreds of
//! these shapes, which were a good part of its drawing time.
//!
//! Under an opacity `o`, resvg draws the rectangle into a layer of its own
//! (allocated and cleared, 2 px wider on each side) and composites the
//! layer source-over in tiny-skia's `f32` pipeline. Here each channel of
//! each covered pixel becomes what that pipeline stores, in the same `f32`
//! operations and order:
//!
//! ```text
//! s_k = (c_k / 255) o,  s_a = (255 / 255) o      the layer's texel, scaled
//! d'_k = round_even(255 clamp01((d_k / 255)(1 - s_a) + s_k))
//! ```
//!
//! (`x / 255` is `x * (1/255)` there, and so it is here.) The layer's
//! transparent margin stores each pixel back unchanged, which a test checks
//! for every byte value.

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
            Node::Group(inner) if let Some((area, colour, opacity)) = translucent_box(inner, scale) => {
                blend_area(pixmap, area, colour, opacity);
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

/// The pixels, colour and opacity of a group that holds one crisp box
/// ([`crisp_box`]) and is set apart only by its opacity: no clip, mask,
/// filter, blend mode, isolation or transform.
fn translucent_box(group: &usvg::Group, scale: f32) -> Option<(Area, [u8; 3], f32)> {
    let opacity = group.opacity().get();
    let apart_by_opacity_only = opacity < 1.0
        && group.clip_path().is_none()
        && group.mask().is_none()
        && group.filters().is_empty()
        && group.blend_mode() == usvg::BlendMode::Normal
        && !group.isolate()
        && group.transform().is_identity();
    match group.children() {
        [Node::Path(path)] if apart_by_opacity_only => {
            crisp_box(path, scale).map(|(area, colour)| (area, colour, opacity))
        }
        _ => None,
    }
}

/// tiny-skia's `f32` pipeline's `1/255`, by which it multiplies a byte.
const FROM_BYTE: f32 = 1.0 / 255.0;

/// A channel in [0, 1] stored as a byte, as tiny-skia's pipeline stores
/// it: clamped, scaled and rounded to the nearest, ties to even.
fn to_byte(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round_ties_even() as u8
}

/// Blends `area`, clipped to the canvas, with opaque `colour` under
/// `opacity`, source-over, as resvg's layer for it does (module doc). The
/// source is the same at every pixel, so each channel is a table of the
/// 256 bytes it can meet.
fn blend_area(pixmap: &mut PixmapMut, area: Area, colour: [u8; 3], opacity: f32) {
    let [r, g, b] = colour;
    let source = [r, g, b, 255].map(|c| f32::from(c) * FROM_BYTE * opacity);
    let keep = 1.0 - source[3];
    let tables: [[u8; 256]; 4] =
        std::array::from_fn(|k| std::array::from_fn(|d| to_byte(d as f32 * FROM_BYTE * keep + source[k])));
    for_each_pixel(pixmap, area, |p| {
        for (k, c) in p.iter_mut().enumerate() {
            *c = tables[k][usize::from(*c)];
        }
    });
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
    let pixel = [colour[0], colour[1], colour[2], 255];
    for_each_pixel(pixmap, area, |p| p.copy_from_slice(&pixel));
}

/// `paint` on each pixel's four bytes (premultiplied RGBA) of `area`,
/// clipped to the canvas.
#[inline(always)]
fn for_each_pixel(pixmap: &mut PixmapMut, area: Area, mut paint: impl FnMut(&mut [u8])) {
    let (w, h) = (i64::from(pixmap.width()), i64::from(pixmap.height()));
    let [x0, y0, x1, y1] = [area[0].clamp(0, w), area[1].clamp(0, h), area[2].clamp(0, w), area[3].clamp(0, h)];
    if x0 >= x1 || y0 >= y1 {
        return;
    }
    let (row, from, to) = (4 * w as usize, 4 * x0 as usize, 4 * x1 as usize);
    for y in y0 as usize..y1 as usize {
        pixmap.data_mut()[y * row + from..y * row + to].chunks_exact_mut(4).for_each(&mut paint);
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
            let count = |drawn: &dyn Fn(&Node) -> bool| tree.root().children().iter().filter(|n| drawn(n)).count();
            let crisp = count(&|n| matches!(n, Node::Path(p) if crisp_box(p, scale).is_some()));
            let translucent = count(&|n| matches!(n, Node::Group(g) if translucent_box(g, scale).is_some()));
            if size == Size::Desktop {
                assert!(crisp > 100, "{crisp} shapes filled directly");
            }
            // The band, the span and their legend swatches.
            assert!(translucent >= 4, "{size:?}: {translucent} shapes blended directly");
            assert!(tree.root().children().iter().all(drawn_here));
            let mut ours = Pixmap::new(w, h).unwrap();
            let mut theirs = ours.clone();
            render(&tree, scale, &mut ours.as_mut());
            resvg::render(&tree, Transform::from_scale(scale, scale), &mut theirs.as_mut());
            assert!(ours.data() == theirs.data(), "{size:?}: pixels differ");
        }
    }

    /// A layer's transparent texel composited source-over leaves every
    /// byte as it was: the margin resvg's layer adds around a blended box
    /// changes no pixel, so [`blend_area`] need not visit it.
    #[test]
    fn a_transparent_texel_stores_each_byte_back() {
        for d in 0..=255u8 {
            assert_eq!(to_byte(f32::from(d) * FROM_BYTE * (1.0 - 0.0) + 0.0), d);
        }
    }

    /// Blended boxes over every colour the canvas can hold beneath them,
    /// at several opacities and colours, against resvg pixel for pixel.
    #[test]
    fn blends_what_resvg_blends() {
        // A gradient of every byte in each channel under the boxes.
        let mut svg =
            String::from(r#"<svg width="256" height="64" viewBox="0 0 256 64" xmlns="http://www.w3.org/2000/svg">"#);
        for x in 0..256 {
            let (r, g, b) = (x, 255 - x, (x * 7) % 256);
            svg += &format!(
                r#"<rect x="{x}" y="0" width="1" height="64" fill="rgb({r},{g},{b})" shape-rendering="crispEdges"/>"#
            );
        }
        for (k, (opacity, fill)) in
            [(0.1, "#5A5A5A"), (0.25, "#5A5A5A"), (0.5, "#0072B2"), (0.9, "#E69F00"), (0.33, "#000000")]
                .iter()
                .enumerate()
        {
            let y = 4 + 12 * k;
            svg += &format!(
                r#"<rect x="3" y="{y}" width="250" height="10" opacity="{opacity}" fill="{fill}" stroke="none" shape-rendering="crispEdges"/>"#
            );
        }
        svg += "</svg>";
        let tree = parse(&svg).unwrap();
        let groups =
            tree.root().children().iter().filter(|n| matches!(n, Node::Group(g) if translucent_box(g, 1.0).is_some()));
        assert_eq!(groups.count(), 5);
        let mut ours = Pixmap::new(256, 64).unwrap();
        ours.fill(resvg::tiny_skia::Color::WHITE);
        let mut theirs = ours.clone();
        render(&tree, 1.0, &mut ours.as_mut());
        resvg::render(&tree, Transform::identity(), &mut theirs.as_mut());
        assert!(ours.data() == theirs.data(), "pixels differ");
    }
}
