//! Figures: time series in stacked panels, drawn with plotters to SVG at
//! desktop width or at phone width with larger text, and rasterised from
//! that SVG to PNG by [`super::raster`]. Text uses the DejaVu Sans font
//! shipped in `assets/`, so nothing depends on the system's fonts.
//!
//! Each panel's legend sits in a strip above its plotting area, never on
//! the data; event marks (a payload step) are drawn in a headroom above the
//! data. Long series are reduced to the minimum and maximum of each pixel
//! column before drawing: the plotted envelope is exactly the data's,
//! chattering included, and an SVG stays small.

use std::sync::Once;

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::figure::{Figure, Panel, Size, min_max_decimate};
use super::legend::{Entry, draw_legend, legend_entries};
use super::raster::svg_to_png;
use super::style::{Dash, FONT, FONT_BYTES, GREY, Layout, linear_ticks, tick_label, tick_step};

/// Fraction of a linear panel's y range kept free above the data for marks.
const HEADROOM: f64 = 0.14;

/// Registers the bundled DejaVu Sans with plotters under [`FONT`], once;
/// every figure drawn with plotters (and the sweep's scatters) needs it
/// for its text metrics.
pub fn register_font() -> Result<()> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        result = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
            .map_err(|_| anyhow!("the bundled font does not load"));
    });
    result
}

/// A figure drawn at one size: its SVG, the PNG rasterised from it and the
/// CSS size to show that PNG at.
#[derive(Debug, Clone)]
pub struct Drawn {
    /// The SVG document.
    pub svg: String,
    /// The PNG, [`Size::density`] device pixels per SVG pixel.
    pub png: Vec<u8>,
    /// `(width, height)` to show the PNG at \[CSS px\]: half its pixels, so
    /// that a screen of two device pixels per CSS pixel shows every one.
    pub css: (u32, u32),
}

impl Figure {
    /// The x range drawn: the figure's, else the data's.
    fn x_span(&self) -> (f64, f64) {
        let (lo, hi) = self.panels.iter().find_map(|p| p.x_range).unwrap_or_else(|| {
            finite_range(self.panels.iter().flat_map(|p| p.lines.iter().flat_map(|l| l.x.iter().copied())))
                .unwrap_or((0.0, 1.0))
        });
        if hi > lo { (lo, hi) } else { (lo, lo + 1.0) }
    }

    /// Only the samples inside the x range, each line reduced to its
    /// per-pixel-column envelope.
    fn decimated(&self, width: u32) -> Figure {
        let (lo, hi) = self.x_span();
        let mut f = self.clone();
        for p in &mut f.panels {
            for l in &mut p.lines {
                let a = l.x.partition_point(|x| *x < lo).saturating_sub(1);
                let b = (l.x.partition_point(|x| *x <= hi) + 1).min(l.x.len());
                let (x, y) = min_max_decimate(&l.x[a..b], &l.y[a..b.min(l.y.len())], width as usize);
                l.x = x;
                l.y = y;
            }
        }
        f
    }

    fn layout(&self, size: Size) -> Layout {
        let mut layout = Layout::new(size == Size::Phone);
        layout.legend_rows = self
            .panels
            .iter()
            .map(|p| layout.legend_places(&legend_entries(p).iter().map(Entry::label).collect::<Vec<_>>()).1)
            .collect();
        layout
    }

    /// The figure as PNG bytes at desktop size.
    pub fn png(&self) -> Result<Vec<u8>> {
        self.png_at(Size::Desktop)
    }

    /// The figure as PNG bytes.
    pub fn png_at(&self, size: Size) -> Result<Vec<u8>> {
        Ok(self.drawn(size)?.png)
    }

    /// The figure as an SVG document at desktop size (it scales with its box).
    pub fn svg(&self) -> Result<String> {
        self.svg_at(Size::Desktop)
    }

    /// The figure drawn once at `size`: the SVG, and the PNG made from it.
    pub fn drawn(&self, size: Size) -> Result<Drawn> {
        let svg = self.svg_at(size)?;
        let png = svg_to_png(&svg, size.density()).map_err(|e| anyhow!("drawing {:?}: {e:#}", self.title))?;
        let (w, h) = png_size(&png);
        Ok(Drawn { svg, png, css: (w.div_ceil(2), h.div_ceil(2)) })
    }

    /// The figure as an SVG document in the layout of `size`.
    pub fn svg_at(&self, size: Size) -> Result<String> {
        register_font()?;
        let layout = self.layout(size);
        let fig = self.decimated(layout.width);
        let mut text = String::new();
        {
            let dims = (layout.width, layout.height(self.panels.len(), layout.title_lines(&self.title).len()));
            let root = SVGBackend::with_string(&mut text, dims).into_drawing_area();
            draw(&root, &fig, &layout).map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
            root.present().map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
        }
        Ok(text)
    }
}

/// `(width, height)` of a PNG from its header \[px\].
pub fn png_size(png: &[u8]) -> (u32, u32) {
    let be = |i: usize| png.get(i..i + 4).map_or(0, |b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]));
    (be(16), be(20))
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| Some(acc.map_or((v, v), |(lo, hi): (f64, f64)| (lo.min(v), hi.max(v)))))
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    layout: &Layout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let title = layout.title_lines(&fig.title);
    let (head, root) = root.split_vertically(layout.title_height(title.len()));
    let style = (FONT, layout.font(24)).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
    for (k, line) in title.iter().enumerate() {
        let at = ((layout.width / 2) as i32, (layout.px(8) + k as u32 * layout.px(30)) as i32);
        head.draw(&Text::new(line.clone(), at, style.clone()))?;
    }
    let (x0, x1) = fig.x_span();
    let mut rest = root;
    for (k, panel) in fig.panels.iter().enumerate() {
        let last = k + 1 == fig.panels.len();
        let (area, below) = rest.split_vertically(layout.panel_height(k, last));
        rest = below;
        let (strip, area) = area.split_vertically(layout.strip_height(k));
        draw_legend(&strip, &legend_entries(panel), layout)?;
        let ys = panel.lines.iter().flat_map(|l| {
            let a = l.x.partition_point(|x| *x < x0);
            let b = l.x.partition_point(|x| *x <= x1);
            l.y[a.min(l.y.len())..b.min(l.y.len())].iter().copied()
        });
        let extra = panel.levels.iter().map(|l| l.y).chain(panel.bands.iter().flat_map(|b| [b.lo, b.hi]));
        let mut builder = ChartBuilder::on(&area);
        builder
            .margin(layout.px(8))
            .margin_right(layout.px(28))
            .x_label_area_size(layout.px(if last { 48 } else { 26 }))
            .y_label_area_size(layout.px(92));
        if panel.log_y {
            let floor = panel.log_floor.max(f64::MIN_POSITIVE);
            let (lo, hi) = finite_range(ys.chain(extra).map(|v| v.max(floor))).unwrap_or((floor, 10.0 * floor));
            // Headroom of a decade and a half for the marks.
            let hi = if hi > lo { hi * 30.0 } else { lo * 100.0 };
            let mut chart = builder.build_cartesian_2d(x0..x1, (lo.max(floor)..hi).log_scale())?;
            decorate(&mut chart, fig, panel, layout, last, lo.max(floor), hi, true)?;
        } else {
            let (lo, hi) = finite_range(ys.chain(extra)).unwrap_or((-1.0, 1.0));
            let span = (hi - lo).max(1e-12 * hi.abs().max(1.0));
            let (lo, hi) = (lo - 0.06 * span, hi + (0.06 + HEADROOM) * span);
            let mut chart = builder.build_cartesian_2d(x0..x1, lo..hi)?;
            decorate(&mut chart, fig, panel, layout, last, lo, hi, false)?;
        }
    }
    Ok(())
}

type Chart<'a, DB, Y> = ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>;

/// Mesh, shading, bands, levels, lines and marks, back to front.
#[allow(clippy::too_many_arguments)]
fn decorate<'a, DB: DrawingBackend + 'a, Y>(
    chart: &mut Chart<'a, DB, Y>,
    fig: &Figure,
    panel: &Panel,
    layout: &Layout,
    last: bool,
    lo: f64,
    hi: f64,
    log: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (x0, x1) = fig.x_span();
    // Top of the data region: marks live above it.
    let top = if log { hi / 20.0 } else { hi - HEADROOM * (hi - lo) / (1.0 + HEADROOM) };
    for s in &panel.spans {
        let rect = [(s.start.max(x0), lo), (s.end.min(x1), top)];
        chart.draw_series(std::iter::once(Rectangle::new(rect, GREY.mix(0.10).filled())))?;
    }
    for b in &panel.bands {
        let rect = [(x0, b.lo.max(lo)), (x1, b.hi.min(hi))];
        chart.draw_series(std::iter::once(Rectangle::new(rect, b.color.mix(0.16).filled())))?;
    }
    let x_step = tick_step(&linear_ticks(x0, x1, layout.x_ticks()));
    let y_step = tick_step(&linear_ticks(lo, hi, 6));
    let decade_x = panel.decade_x;
    let fx = move |v: &f64| if decade_x { decade_label(*v) } else { tick_label(*v, x_step, false) };
    let fy = move |v: &f64| tick_label(*v, y_step, log);
    let mut m = chart.configure_mesh();
    m.y_desc(panel.y_label.as_str())
        .label_style((FONT, layout.font(16)))
        .axis_desc_style((FONT, layout.font(18)))
        .x_labels(layout.x_ticks())
        .y_labels(6)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215));
    if last {
        m.x_desc(fig.x_label.as_str());
    }
    m.draw()?;
    for l in &panel.levels {
        let style = l.color.stroke_width(layout.px(2));
        draw_path(chart, vec![(x0, l.y), (x1, l.y)], l.dash, style, layout)?;
    }
    for (k, l) in panel.lines.iter().enumerate() {
        let floor = if log { panel.log_floor.max(f64::MIN_POSITIVE) } else { f64::NEG_INFINITY };
        let points: Vec<(f64, f64)> =
            l.x.iter()
                .zip(&l.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .map(|(x, y)| (*x, y.max(floor)))
                .collect();
        draw_path(chart, points, panel.dash(k), l.color.stroke_width(layout.px(l.width)), layout)?;
    }
    for (x, label) in &panel.marks {
        let y_base = if log { top * 1.5 } else { top + 0.15 * (hi - top) };
        let y_text = if log { hi / 1.6 } else { hi - 0.1 * (hi - top) };
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(*x, y_base), (*x, hi)],
            BLACK.stroke_width(layout.px(2)),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            format!(" {label}"),
            (*x, y_text),
            (FONT, layout.font(16)).into_font().color(&BLACK),
        )))?;
    }
    Ok(())
}

fn draw_path<'a, DB: DrawingBackend + 'a, Y>(
    chart: &mut Chart<'a, DB, Y>,
    points: Vec<(f64, f64)>,
    dash: Dash,
    style: ShapeStyle,
    layout: &Layout,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64>,
{
    match dash.pattern() {
        None => chart.draw_series(LineSeries::new(points, style)).map(|_| ()),
        Some((on, off)) => chart
            .draw_series(DashedLineSeries::new(points, layout.px(on) as i32, layout.px(off) as i32, style))
            .map(|_| ()),
    }
}

/// The label of a tick at `v = log10(q)`: `q` at a decade, blank between.
fn decade_label(v: f64) -> String {
    let k = v.round();
    if (v - k).abs() > 1e-6 {
        return String::new();
    }
    match k as i32 {
        k @ -3..=3 => crate::format::sig(10f64.powi(k), 1),
        k => tick_label(10f64.powi(k), 1.0, true),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{Band, COLORS, Dash, Level, Line, Span};

    #[test]
    fn decimation_keeps_the_envelope() {
        let x: Vec<f64> = (0..100_000).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| (v * 0.37).sin() * (1.0 + v / 1e5)).collect();
        let (dx, dy) = min_max_decimate(&x, &y, 1000);
        assert!(dx.len() <= 4000 && dx.len() >= 2000);
        let max = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max);
        let min = |v: &[f64]| v.iter().cloned().fold(f64::MAX, f64::min);
        assert_eq!(max(&dy), max(&y));
        assert_eq!(min(&dy), min(&y));
        assert!(dx.windows(2).all(|w| w[0] < w[1]), "order kept");
        assert_eq!((dx[0], *dx.last().unwrap()), (0.0, 99_999.0));
    }

    #[test]
    fn decades_are_labelled_with_the_quantity() {
        assert_eq!(decade_label(2.0), "100");
        assert_eq!(decade_label(-1.0), "0.1");
        assert_eq!(decade_label(0.0), "1");
        assert_eq!(decade_label(4.0), "10⁴");
        assert_eq!(decade_label(2.5), "");
    }

    #[test]
    fn renders_png_and_svg_with_legends_levels_bands_and_spans() {
        let x: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
        let fig = Figure {
            title: "test".into(),
            x_label: "t [s]".into(),
            panels: vec![
                Panel {
                    y_label: "e [mm]".into(),
                    lines: vec![Line::new("a", x.clone(), x.iter().map(|v| v.sin()).collect(), COLORS[0], 1)],
                    marks: vec![(6.0, "+50 kg".into())],
                    levels: vec![Level { y: 1.2, label: "limit".into(), color: COLORS[1], dash: Dash::Dashed }],
                    bands: vec![Band { lo: -0.5, hi: 0.5, label: "±0.5 mm".into(), color: COLORS[2] }],
                    spans: vec![Span { start: 2.0, end: 4.0, label: "window".into() }],
                    ..Default::default()
                },
                Panel {
                    y_label: "|e| [mm]".into(),
                    lines: vec![Line::new("b", x.clone(), x.iter().map(|v| v.sin().abs()).collect(), COLORS[1], 2)],
                    dashes: vec![Dash::Dotted],
                    log_y: true,
                    log_floor: 1e-4,
                    ..Default::default()
                },
            ],
        };
        for size in [Size::Desktop, Size::Phone] {
            let png = fig.png_at(size).unwrap();
            assert_eq!(&png[1..4], b"PNG");
        }
        let svg = fig.svg().unwrap();
        for text in ["e [mm]", "+50 kg", "±0.5 mm", "window", "limit"] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert!(!svg.contains(">-0<") && !svg.contains(">-0.0<"), "no negative zero tick");
        // Self-contained, for print: no file, font or style from elsewhere,
        // and every text in the font the PNGs are drawn with.
        let doc = roxmltree::Document::parse(&svg).unwrap();
        assert!(doc.descendants().all(|n| !n.has_tag_name("image") && n.attribute("href").is_none()));
        assert!(!svg.contains("url(") && !svg.contains("@import") && !svg.contains("@font-face"));
        let texts: Vec<_> = doc.descendants().filter(|n| n.has_tag_name("text")).collect();
        assert!(texts.len() > 10);
        assert!(texts.iter().all(|t| t.attribute("font-family") == Some("DejaVu Sans, sans-serif")));
        let phone = fig.drawn(Size::Phone).unwrap();
        assert_eq!(crate::plot::png_size(&phone.png).0, 800);
        assert_eq!(phone.css.0, 400, "shown at half its pixels");
        let desktop = fig.drawn(Size::Desktop).unwrap();
        assert_eq!((crate::plot::png_size(&desktop.png).0, desktop.css.0), (2400, 1200));
    }
}
