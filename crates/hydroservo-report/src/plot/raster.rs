//! SVG to PNG: a figure's SVG rasterised by resvg, its text shaped and
//! kerned with the DejaVu Sans font shipped in `assets/` (never a system
//! font), then encoded as a small PNG by [`super::encode`].
//!
//! Before rasterising, the SVG is spared work that changes no pixel (see
//! [`for_raster`]); its lines and rectangles on whole pixels are then
//! filled directly (see [`super::crisp`]), and its canvas is kept for the
//! next figure.

use std::sync::{Arc, LazyLock};

use anyhow::{Context, Result, anyhow};
use resvg::tiny_skia::PixmapMut;
use resvg::usvg::{self, FontdbResolver, fontdb};

use super::crisp::render;
use super::encode::{Pool, encode};
use super::style::FONT_BYTES;

/// The family the bundled font is known by.
pub const FAMILY: &str = "DejaVu Sans";

/// Fonts for text: the bundled DejaVu Sans, also standing for the generic
/// families, so that `sans-serif` or a missing family render the same.
static FONTS: LazyLock<FontdbResolver> = LazyLock::new(|| {
    FontdbResolver::new(|| {
        let mut db = fontdb::Database::new();
        db.load_font_source(fontdb::Source::Binary(Arc::new(FONT_BYTES)));
        db.set_sans_serif_family(FAMILY);
        db.set_serif_family(FAMILY);
        db.set_monospace_family(FAMILY);
        db
    })
});

/// `svg` read with the bundled font: its text laid out as resvg draws it
/// (the boxes of [`usvg::Text::abs_bounding_box`] say where).
pub fn parse(svg: &str) -> Result<usvg::Tree> {
    let options = usvg::Options { font_family: FAMILY.to_string(), ..usvg::Options::default() };
    let resolvers = usvg::Resolvers { font: &*FONTS, ..usvg::Resolvers::default() };
    usvg::Tree::from_str(svg, &options, &resolvers).context("reading the figure's SVG")
}

/// The canvases figures are drawn on, kept for the next figure.
static CANVASES: Pool = Pool::new();

/// `svg` drawn at `scale` device pixels per SVG pixel on white, as PNG bytes.
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>> {
    rasterise(&for_raster(svg, scale), scale, encode)
}

/// `svg` drawn at `scale` on white, its premultiplied RGBA pixels and
/// size handed to `then`.
fn rasterise<T>(svg: &str, scale: f32, then: impl FnOnce(&[u8], u32, u32) -> Result<T>) -> Result<T> {
    let tree = parse(svg)?;
    let size = tree.size();
    let (w, h) = ((size.width() * scale).round() as u32, (size.height() * scale).round() as u32);
    let (w, h) = (w.max(1), h.max(1));
    CANVASES.with(|canvas| {
        canvas.clear();
        // Opaque white, premultiplied.
        canvas.resize(4 * w as usize * h as usize, 255);
        let mut pixmap = PixmapMut::from_bytes(canvas, w, h).ok_or_else(|| anyhow!("no {w}×{h} image"))?;
        render(&tree, scale, &mut pixmap);
        then(canvas, w, h)
    })
}

/// `svg` as plotters writes it, with what changes no pixel at `scale` on
/// a white canvas left out or made cheaper:
///
/// - a white background as the first thing drawn, white on white;
/// - the antialiasing of a horizontal or vertical line (grid, axis, tick,
///   a dash of a level, a legend's sample) or of a `<rect>` (shading,
///   legend swatch) whose edges all fall on device pixels' boundaries: it
///   covers whole pixels, which it draws the same without antialiasing,
///   in a fraction of the time (a figure has hundreds of such lines).
pub fn for_raster(svg: &str, scale: f32) -> String {
    let mut out = String::with_capacity(svg.len() + svg.len() / 8);
    for (k, element) in svg.lines().enumerate() {
        if k == 1
            && element.starts_with("<rect ")
            && element.ends_with(r##" opacity="1" fill="#FFFFFF" stroke="none"/>"##)
        {
            continue;
        }
        let tag = ["<line ", "<rect ", "<polyline "].into_iter().find(|t| element.starts_with(t));
        match tag {
            Some(tag) if pixel_aligned(element, scale) => {
                let rest = &element[tag.len()..];
                out.push_str(tag);
                out.push_str(r#"shape-rendering="crispEdges" "#);
                out.push_str(rest);
            }
            _ => out.push_str(element),
        }
        out.push('\n');
    }
    out
}

/// Whether a `<line …/>` or a two-point `<polyline …/>` with butt caps is
/// horizontal or vertical, or a `<rect …/>` without a stroke, with every
/// edge on a whole pixel at `scale`.
fn pixel_aligned(element: &str, scale: f32) -> bool {
    let attr = |name: &str| -> Option<f32> {
        let at = element.find(&format!(" {name}=\""))? + name.len() + 3;
        element[at..].split('"').next()?.parse().ok()
    };
    let whole = |v: f32| v.is_finite() && v.fract() == 0.0;
    let all_whole = |vs: &[Option<f32>]| vs.iter().all(|v| v.is_some_and(|v| whole(scale * v)));
    if !element.ends_with("/>")
        || ["stroke-linecap", "transform", "stroke-dasharray", "style", "rx", "ry"]
            .iter()
            .any(|a| element.contains(&format!(" {a}=")))
    {
        return false;
    }
    if element.starts_with("<rect ") {
        let no_stroke = !element.contains(" stroke=") || element.contains(r#" stroke="none""#);
        return no_stroke && all_whole(&[attr("x"), attr("y"), attr("width"), attr("height")]);
    }
    let ends = if element.starts_with("<polyline ") {
        let Some(points) = element.split(r#" points=""#).nth(1).and_then(|p| p.split('"').next()) else {
            return false;
        };
        let xy: Vec<Option<f32>> = points.split([' ', ',']).filter(|v| !v.is_empty()).map(|v| v.parse().ok()).collect();
        let fill_none = element.contains(r#" fill="none""#);
        match xy[..] {
            [x1, y1, x2, y2] if fill_none => (x1, y1, x2, y2),
            _ => return false,
        }
    } else {
        (attr("x1"), attr("y1"), attr("x2"), attr("y2"))
    };
    let ((Some(x1), Some(y1), Some(x2), Some(y2)), Some(width)) = (ends, attr("stroke-width")) else {
        return false;
    };
    let across = if x1 == x2 {
        x1
    } else if y1 == y2 {
        y1
    } else {
        return false;
    };
    let half = width / 2.0;
    width > 0.0 && all_whole(&[Some(x1), Some(y1), Some(x2), Some(y2), Some(across - half), Some(across + half)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{Band, COLORS, Dash, Figure, Level, Line, Panel, Size, Span};

    #[test]
    fn text_renders_with_the_bundled_font() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="80" height="20"><text x="2" y="15" font-family="sans-serif" font-size="14">claim</text></svg>"#;
        let png = svg_to_png(svg, 2.0).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (160, 40));
        assert!(buf.iter().any(|b| *b != buf[0]), "some text is drawn");
    }

    #[test]
    fn lines_on_pixel_boundaries_are_found() {
        let line = |w: &str, c: [&str; 4]| {
            format!(
                r##"<line opacity="1" stroke="#EEEEEE" stroke-width="{w}" x1="{}" y1="{}" x2="{}" y2="{}"/>"##,
                c[0], c[1], c[2], c[3]
            )
        };
        assert!(pixel_aligned(&line("1", ["100", "343", "100", "86"]), 2.0));
        assert!(pixel_aligned(&line("1", ["10", "5", "90", "5"]), 2.0));
        assert!(!pixel_aligned(&line("1", ["100", "343", "100", "86"]), 1.0), "edges at half pixels");
        assert!(pixel_aligned(&line("2", ["100", "343", "100", "86"]), 1.0));
        assert!(!pixel_aligned(&line("1", ["0", "0", "10", "10"]), 2.0), "slanted");
        assert!(!pixel_aligned(&line("1", ["0.25", "0", "0.25", "10"]), 2.0));
        let polyline = |points: &str| {
            format!(r##"<polyline fill="none" opacity="1" stroke="#5A5A5A" stroke-width="2" points="{points}"/>"##)
        };
        assert!(pixel_aligned(&polyline("615,60 625,60 "), 1.0));
        assert!(!pixel_aligned(&polyline("100,355 101,356 "), 2.0), "slanted");
        assert!(!pixel_aligned(&polyline("100,355 101,355 102,355"), 2.0), "joins");
        let rect = |x: &str, stroke: &str| {
            format!(
                r##"<rect x="{x}" y="118" width="982" height="225" opacity="0.1" fill="#5A5A5A" stroke="{stroke}"/>"##
            )
        };
        assert!(pixel_aligned(&rect("189", "none"), 1.0));
        assert!(pixel_aligned(&rect("189.5", "none"), 2.0));
        assert!(!pixel_aligned(&rect("189.5", "none"), 1.0));
        assert!(!pixel_aligned(&rect("189", "#000000"), 2.0), "a stroke straddles the edge");
    }

    /// Every pixel of a figure, with its SVG as written and as given to the
    /// rasteriser, at both sizes: the same.
    #[test]
    fn the_raster_svg_draws_the_same_pixels() {
        let x: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
        let fig = Figure {
            title: "grid, ticks, axes, a level, a span".into(),
            x_label: "t [s]".into(),
            panels: vec![Panel {
                y_label: "e [mm]".into(),
                lines: vec![Line::new("a", x.clone(), x.iter().map(|v| (3.0 * v).sin()).collect(), COLORS[0], 1)],
                levels: vec![Level { y: 0.5, label: "limit".into(), color: COLORS[1], dash: Dash::Dashed }],
                bands: vec![Band { lo: -0.2, hi: 0.2, label: "±0.2 mm".into(), color: COLORS[2] }],
                spans: vec![Span { start: 2.0, end: 4.0, label: "window".into() }],
                ..Default::default()
            }],
        };
        let pixels = |svg: &str, scale: f32| rasterise(svg, scale, |rgba, _, _| Ok(rgba.to_vec())).unwrap();
        for size in [Size::Desktop, Size::Phone] {
            let svg = fig.svg_at(size).unwrap();
            let raster = for_raster(&svg, size.density());
            assert!(raster.len() < svg.len() + svg.len() / 4);
            if size == Size::Desktop {
                assert!(
                    raster.matches("<line shape-rendering=\"crispEdges\"").count() > 50,
                    "the grid without antialiasing"
                );
            }
            assert!(raster.matches("<rect shape-rendering=\"crispEdges\"").count() >= 2, "the band and span");
            assert!(raster.matches("<polyline shape-rendering=\"crispEdges\"").count() > 20, "the level's dashes");
            assert!(pixels(&svg, size.density()) == pixels(&raster, size.density()), "{size:?}: pixels differ");
        }
    }
}
