//! Scatter figures of a sweep, drawn with plotters to SVG (desktop and
//! phone layout) and rasterised from it to PNG: stacked panels of one
//! metric each against one varied key, a point per sample that ran, the samples that keep every limit in
//! one colour and shape and those that break one in another, each limit
//! on the metric a horizontal dashed line. An axis whose positive values
//! spread over more than two decades ([`wide`]) is logarithmic. Text uses
//! the DejaVu Sans font the plot module registers.

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::format::{sig, superscript};
use crate::plot::render::register_font;
use crate::plot::style::FONT;
use crate::plot::{COLORS, Size};

/// Colour of the samples that keep every limit.
const PASS: RGBColor = COLORS[0];
/// Colour of the samples that break one.
const FAIL: RGBColor = COLORS[1];

/// Whether values spread wide enough for a log axis: all positive, and
/// either the largest more than 100 times the smallest or two groups a
/// decade apart, two values or more in each (no value between `v` and
/// `10 v`: two modes, or a few samples that went far out).
pub fn wide(values: impl Iterator<Item = f64>) -> bool {
    let mut v: Vec<f64> = values.filter(|v| v.is_finite()).collect();
    if v.len() < 2 || v.iter().any(|x| *x <= 0.0) {
        return false;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    v[n - 1] > 100.0 * v[0] || (2..n.saturating_sub(1)).any(|k| v[k] > 10.0 * v[k - 1])
}

/// One panel: a metric against the key.
#[derive(Debug, Clone, Default)]
pub struct ScatterPanel {
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// `(key, metric)` of the samples that keep every limit.
    pub pass: Vec<(f64, f64)>,
    /// `(key, metric)` of the samples that break a limit.
    pub fail: Vec<(f64, f64)>,
    /// Bounds on the metric: `(value, legend entry)`.
    pub limits: Vec<(f64, String)>,
    /// Log scale on y.
    pub log_y: bool,
}

/// A figure: a title over stacked scatter panels sharing the x axis.
#[derive(Debug, Clone, Default)]
pub struct Scatter {
    /// Title.
    pub title: String,
    /// Label of the x axis (the key, with its unit).
    pub x_label: String,
    /// Log scale on x.
    pub log_x: bool,
    /// Panels, top to bottom.
    pub panels: Vec<ScatterPanel>,
}

/// Pixel sizes of one rendering.
#[derive(Debug, Clone, Copy)]
struct Px {
    width: u32,
    scale: f64,
    chart: u32,
}

impl Px {
    fn new(size: Size) -> Px {
        match size {
            Size::Desktop => Px { width: 1200, scale: 1.0, chart: 300 },
            Size::Phone => Px { width: 800, scale: 1.9, chart: 520 },
        }
    }
    fn n(&self, v: u32) -> u32 {
        (f64::from(v) * self.scale).round() as u32
    }
    /// Estimated width of a text at desktop font size `font` \[px\]
    /// (DejaVu Sans averages 0.58 em).
    fn text_width(&self, text: &str, font: u32) -> u32 {
        (text.chars().count() as f64 * f64::from(self.n(font)) * 0.58).ceil() as u32
    }
    /// The title broken into lines that fit the width.
    fn title_lines(&self, title: &str) -> Vec<String> {
        let mut lines: Vec<String> = Vec::new();
        for word in title.split(' ') {
            match lines.last_mut() {
                Some(l) if self.text_width(&format!("{l} {word}"), 22) <= self.width - self.n(40) => {
                    l.push(' ');
                    l.push_str(word);
                }
                _ => lines.push(word.to_string()),
            }
        }
        lines
    }
    fn title(&self, lines: usize) -> u32 {
        lines as u32 * self.n(28) + self.n(16)
    }
    fn legend_row(&self) -> u32 {
        self.n(30)
    }
    fn panel(&self, rows: usize) -> u32 {
        rows as u32 * self.legend_row() + self.chart + self.n(56)
    }
    fn height(&self, s: &Scatter) -> u32 {
        self.title(self.title_lines(&s.title).len())
            + s.panels.iter().map(|p| self.panel(legend_rows(p, *self).len())).sum::<u32>()
            + self.n(8)
    }
}

/// A legend entry's mark.
#[derive(Debug, Clone, Copy)]
enum Mark {
    Pass,
    Fail,
    Limit,
}

/// A panel's legend entries, in rows that fit the width.
fn legend_rows(p: &ScatterPanel, px: Px) -> Vec<Vec<(Mark, String)>> {
    let mut entries = vec![(Mark::Pass, format!("keeps every limit ({})", p.pass.len()))];
    if !p.fail.is_empty() {
        entries.push((Mark::Fail, format!("breaks one ({})", p.fail.len())));
    }
    entries.extend(p.limits.iter().map(|(_, l)| (Mark::Limit, l.clone())));
    let mut rows: Vec<Vec<(Mark, String)>> = Vec::new();
    let mut used = 0;
    for e in entries {
        let w = entry_width(&e.1, px);
        match rows.last_mut() {
            Some(row) if used + w <= px.width - px.n(100) => row.push(e),
            _ => {
                rows.push(vec![e]);
                used = 0;
            }
        }
        used += w;
    }
    rows
}

fn entry_width(label: &str, px: Px) -> u32 {
    px.text_width(label, 16) + px.n(64)
}

/// `v` on an axis: its log10 on a log axis (`None` for a value a log axis
/// cannot show).
fn coord(v: f64, log: bool) -> Option<f64> {
    match (v.is_finite(), log) {
        (false, _) => None,
        (true, true) if v > 0.0 => Some(v.log10()),
        (true, true) => None,
        (true, false) => Some(v),
    }
}

/// The drawn range of `values` (already on the axis), padded by 5 %; a
/// linear axis of positive data starts at 0.
fn range(values: &[f64], log: bool) -> (f64, f64) {
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let lo = if !log && lo > 0.0 && lo < 0.5 * hi { 0.0 } else { lo };
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) * 0.1 };
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// A tick label: the quantity at a decade of a log axis (blank between),
/// else the value with three significant digits.
fn tick(v: f64, log: bool) -> String {
    if log {
        let k = v.round();
        if (v - k).abs() > 1e-6 {
            return String::new();
        }
        return match k as i32 {
            k @ -3..=3 => sig(10f64.powi(k), 1),
            k => format!("10{}", superscript(k)),
        };
    }
    if v.abs() < 1e-12 { "0".into() } else { sig(v, 3).replace('-', "\u{2212}") }
}

impl Scatter {
    /// The figure as PNG bytes: its SVG at `size`, rasterised at the
    /// size's density, as every figure of the pages is.
    pub fn png_at(&self, size: Size) -> Result<Vec<u8>> {
        crate::plot::raster::svg_to_png(&self.svg_at(size)?, size.density())
            .map_err(|e| anyhow!("drawing {:?}: {e:#}", self.title))
    }

    /// The figure as an SVG document (desktop layout; it scales with its box).
    pub fn svg(&self) -> Result<String> {
        self.svg_at(Size::Desktop)
    }

    /// The figure as an SVG document in the layout of `size`.
    fn svg_at(&self, size: Size) -> Result<String> {
        register_font()?;
        let px = Px::new(size);
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, (px.width, px.height(self))).into_drawing_area();
            draw(&root, self, px).map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
            root.present().map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
        }
        Ok(text)
    }
}

type Failure<DB> = DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>;

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, s: &Scatter, px: Px) -> Result<(), Failure<DB>> {
    root.fill(&WHITE)?;
    let title = px.title_lines(&s.title);
    let (head, mut rest) = root.split_vertically(px.title(title.len()));
    let style = (FONT, px.n(22)).into_font().color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
    for (k, line) in title.into_iter().enumerate() {
        head.draw(&Text::new(line, ((px.width / 2) as i32, (px.n(10) + k as u32 * px.n(28)) as i32), style.clone()))?;
    }
    let xs: Vec<f64> =
        s.panels.iter().flat_map(|p| p.pass.iter().chain(&p.fail).filter_map(|(x, _)| coord(*x, s.log_x))).collect();
    let (x0, x1) = range(&xs, s.log_x);
    for p in &s.panels {
        let rows = legend_rows(p, px);
        let (area, below) = rest.split_vertically(px.panel(rows.len()));
        rest = below;
        let (strip, area) = area.split_vertically(rows.len() as u32 * px.legend_row());
        legend(&strip, &rows, px)?;
        let mut ys: Vec<f64> = p.pass.iter().chain(&p.fail).filter_map(|(_, y)| coord(*y, p.log_y)).collect();
        ys.extend(p.limits.iter().filter_map(|(y, _)| coord(*y, p.log_y)));
        let (y0, y1) = range(&ys, p.log_y);
        let mut chart = ChartBuilder::on(&area)
            .margin(px.n(8))
            .margin_right(px.n(28))
            .x_label_area_size(px.n(48))
            .y_label_area_size(px.n(92))
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let (log_x, log_y) = (s.log_x, p.log_y);
        let fx = move |v: &f64| tick(*v, log_x);
        let fy = move |v: &f64| tick(*v, log_y);
        chart
            .configure_mesh()
            .x_desc(s.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .label_style((FONT, px.n(16)))
            .axis_desc_style((FONT, px.n(18)))
            .x_labels(if px.scale > 1.0 { 6 } else { 10 })
            .y_labels(6)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        let at = |(x, y): &(f64, f64)| Some((coord(*x, log_x)?, coord(*y, log_y)?));
        let r = px.n(3) as i32;
        chart.draw_series(p.pass.iter().filter_map(at).map(|c| Circle::new(c, r, PASS.mix(0.75).filled())))?;
        let style = FAIL.stroke_width(px.n(2));
        chart.draw_series(p.fail.iter().filter_map(at).map(|c| Cross::new(c, r + 1, style)))?;
        for (y, _) in &p.limits {
            if let Some(y) = coord(*y, log_y) {
                let line = DashedLineSeries::new(
                    vec![(x0, y), (x1, y)],
                    px.n(10) as i32,
                    px.n(6) as i32,
                    BLACK.stroke_width(px.n(2)),
                );
                chart.draw_series(line)?;
            }
        }
    }
    Ok(())
}

/// The panel's legend in a strip above it: the two kinds of point with
/// their counts, and each limit.
fn legend<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    rows: &[Vec<(Mark, String)>],
    px: Px,
) -> Result<(), Failure<DB>> {
    let font = (FONT, px.n(16)).into_font().color(&BLACK).pos(Pos::new(HPos::Left, VPos::Center));
    let r = px.n(4) as i32;
    let dash = px.n(24) as i32;
    for (k, row) in rows.iter().enumerate() {
        let y = (k as u32 * px.legend_row() + px.legend_row() / 2) as i32;
        let mut x = px.n(100) as i32;
        for (mark, label) in row {
            match mark {
                Mark::Pass => strip.draw(&Circle::new((x + dash / 2, y), r, PASS.filled()))?,
                Mark::Fail => strip.draw(&Cross::new((x + dash / 2, y), r + 1, FAIL.stroke_width(px.n(2))))?,
                Mark::Limit => {
                    strip.draw(&PathElement::new(vec![(x, y), (x + dash, y)], BLACK.stroke_width(px.n(2))))?
                }
            }
            strip.draw(&Text::new(label.clone(), (x + dash + px.n(8) as i32, y), font.clone()))?;
            x += entry_width(label, px) as i32;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wide_means_positive_over_two_decades() {
        assert!(wide([0.01, 0.5, 2.0].into_iter()));
        assert!(!wide([0.1, 5.0].into_iter()));
        assert!(!wide([0.0, 0.01, 50.0].into_iter()));
        assert!(!wide([f64::NAN, 3.0].into_iter()));
        assert!(wide([f64::NAN, 1e-3, 1.0].into_iter()));
        assert!(wide([0.3, 0.4, 0.45, 12.6, 17.0].into_iter()), "two modes a decade apart");
        assert!(!wide([0.3, 0.4, 2.0, 12.6, 17.0].into_iter()));
        assert!(!wide([0.3, 0.4, 0.45, 17.0].into_iter()), "one value alone is not a mode");
    }

    #[test]
    fn ticks_read_as_the_quantity() {
        assert_eq!(tick(2.0, true), "100");
        assert_eq!(tick(-1.0, true), "0.1");
        assert_eq!(tick(0.5, true), "");
        assert_eq!(tick(5.0, true), "10⁵");
        assert_eq!(tick(0.30000000000000004, false), "0.3");
        assert_eq!(tick(-2e-17, false), "0");
    }

    #[test]
    fn renders_points_limits_and_log_axes() {
        let panel = |log_y| ScatterPanel {
            y_label: "max |e| [mm]".into(),
            pass: vec![(0.6, 0.1), (0.8, 0.2), (1.0, 0.3)],
            fail: vec![(0.7, 60.0)],
            limits: vec![(0.5, "claim 4a: ≤ 0.5 mm".into())],
            log_y,
        };
        let s = Scatter {
            title: "test".into(),
            x_label: "bulk modulus [GPa]".into(),
            log_x: false,
            panels: vec![panel(false), panel(true)],
        };
        for size in [Size::Desktop, Size::Phone] {
            let png = s.png_at(size).unwrap();
            assert_eq!(&png[1..4], b"PNG");
            let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
            // Rasterised at the size's density (2 on a desktop, 1 for the phone layout).
            assert_eq!(width, (Px::new(size).width as f32 * size.density()) as u32);
        }
        let svg = s.svg().unwrap();
        for text in ["bulk modulus [GPa]", "claim 4a", "keeps every limit (3)", "breaks one (1)", "\n10\n"] {
            assert!(svg.contains(text), "{text} missing");
        }
        assert_eq!(svg.matches("<circle").count(), 2 * 3 + 2, "a circle per sample that keeps, and the legends'");
    }
}
