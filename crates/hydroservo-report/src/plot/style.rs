//! The look of the figures: their font, a colour-blind-safe palette, dash
//! patterns, tick labels without `-0` whose decimals follow the step, and
//! the pixel layout at desktop and phone size.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::Ranged;
use plotters::style::RGBColor;

use crate::format::superscript;

/// The font family the figures name: DejaVu Sans, which plotters measures
/// text with and resvg draws, and which a browser showing or printing an
/// SVG uses where it has it, else its sans-serif.
pub const FONT: &str = "DejaVu Sans, sans-serif";
/// DejaVu Sans, the figures' one font: plotters measures text with it,
/// resvg draws it.
pub static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// Okabe and Ito's palette, safe for the common colour-vision deficiencies,
/// in an order where neighbours differ in lightness too; its yellow, too
/// pale on white, is darkened to an olive and put last.
pub const COLORS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),   // blue
    RGBColor(213, 94, 0),    // vermillion
    RGBColor(0, 158, 115),   // bluish green
    RGBColor(230, 159, 0),   // orange
    RGBColor(204, 121, 167), // reddish purple
    RGBColor(86, 180, 233),  // sky blue
    RGBColor(0, 0, 0),       // black
    RGBColor(153, 136, 34),  // olive
];
/// Shading of windows and neutral marks.
pub const GREY: RGBColor = RGBColor(90, 90, 90);

/// Dash pattern of a line, so that lines differ without colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dash {
    /// A continuous line.
    #[default]
    Solid,
    /// Dashes 10 px long with 6 px gaps, at desktop size.
    Dashed,
    /// Dots 3 px long with 4 px gaps, at desktop size.
    Dotted,
}

impl Dash {
    /// `(on, off)` lengths \[px at desktop size\], `None` for solid.
    pub fn pattern(self) -> Option<(u32, u32)> {
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some((10, 6)),
            Dash::Dotted => Some((3, 4)),
        }
    }

    /// The k-th of a sequence of styles.
    pub fn nth(k: usize) -> Dash {
        [Dash::Solid, Dash::Dashed, Dash::Dotted][k % 3]
    }
}

/// Pixel sizes of one rendering.
#[derive(Debug, Clone)]
pub struct Layout {
    /// Image width \[px\].
    pub width: u32,
    /// Text and line scale relative to the desktop rendering.
    scale: f64,
    /// Height of one panel's plotting area \[px\].
    chart: u32,
    /// Legend rows of each panel.
    pub legend_rows: Vec<usize>,
}

impl Layout {
    /// Desktop: 1200 px wide. Phone: 800 px wide with text 1.9 times
    /// larger, so that at the 360 CSS px of a phone's column tick labels are
    /// about 13 px high.
    pub fn new(phone: bool) -> Self {
        if phone {
            Layout { width: 800, scale: 1.9, chart: 560, legend_rows: Vec::new() }
        } else {
            Layout { width: 1200, scale: 1.0, chart: 300, legend_rows: Vec::new() }
        }
    }

    /// Font size \[px\] for a desktop size `n`.
    pub fn font(&self, n: u32) -> u32 {
        (f64::from(n) * self.scale).round() as u32
    }

    /// A length \[px\] for a desktop length `n`.
    pub fn px(&self, n: u32) -> u32 {
        (f64::from(n) * self.scale).round() as u32
    }

    /// Height of a legend row \[px\].
    pub fn legend_line(&self) -> u32 {
        self.px(24)
    }

    /// Estimated width of a text \[px\] at desktop size `font` (DejaVu Sans
    /// averages 0.58 em).
    pub fn text_width(&self, s: &str, font: u32) -> u32 {
        (s.chars().count() as f64 * f64::from(self.font(font)) * 0.58).ceil() as u32
    }

    /// Height of panel `k`'s legend strip \[px\].
    pub fn strip_height(&self, k: usize) -> u32 {
        let rows = self.legend_rows.get(k).copied().unwrap_or(0) as u32;
        if rows == 0 { self.px(6) } else { rows * self.legend_line() + self.px(10) }
    }

    /// Height of panel `k` with its legend strip \[px\].
    pub fn panel_height(&self, k: usize, last: bool) -> u32 {
        self.strip_height(k) + self.chart + if last { self.px(24) } else { 0 }
    }

    /// The title's lines at this width.
    pub fn title_lines(&self, title: &str) -> Vec<String> {
        wrap(title, self.width - self.px(40), |s| self.text_width(s, 24))
    }

    /// Height of a title of `lines` lines \[px\].
    pub fn title_height(&self, lines: usize) -> u32 {
        lines as u32 * self.px(30) + self.px(14)
    }

    /// Height of a figure with `panels` panels and a title of `title_lines` lines \[px\].
    pub fn height(&self, panels: usize, title_lines: usize) -> u32 {
        self.title_height(title_lines)
            + (0..panels).map(|k| self.panel_height(k, k + 1 == panels)).sum::<u32>()
            + self.px(8)
    }

    /// Number of x ticks.
    pub fn x_ticks(&self) -> usize {
        if self.scale > 1.0 { 6 } else { 12 }
    }

    /// Where each legend entry goes: `(x, row, text lines)`, and the rows
    /// used. Entries flow left to right; a text too wide wraps at spaces.
    pub fn legend_places(&self, labels: &[&str]) -> (Vec<(u32, usize, Vec<String>)>, usize) {
        // A phone has no width to spare: the legend starts at the edge.
        let left = if self.scale > 1.0 { 20 } else { self.px(100) };
        let right = self.width - self.px(20);
        let fixed = self.px(30) + self.px(8) + self.px(22);
        let (mut x, mut row, mut row_height) = (left, 0, 1);
        let mut out = Vec::new();
        for label in labels {
            let lines = wrap(label, right - left - fixed, |s| self.text_width(s, 16));
            let w = fixed + lines.iter().map(|l| self.text_width(l, 16)).max().unwrap_or(0);
            if x + w > right && x > left {
                x = left;
                row += row_height;
                row_height = 1;
            }
            row_height = row_height.max(lines.len());
            out.push((x, row, lines));
            x += w;
        }
        let rows = if labels.is_empty() { 0 } else { row + row_height };
        (out, rows)
    }
}

/// `text` broken at spaces into lines no wider than `max` by `width`.
pub fn wrap(text: &str, max: u32, width: impl Fn(&str) -> u32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split(' ') {
        let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if width(&candidate) > max && !line.is_empty() {
            lines.push(std::mem::take(&mut line));
            line = word.to_string();
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// The ticks plotters labels on a linear axis over `lo..hi` asked for at
/// most `n` labels: the same computation its mesh makes.
pub fn linear_ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    RangedCoordf64::from(lo..hi).key_points(n)
}

/// The step between consecutive `ticks`: the smallest gap, 0 for fewer than two.
pub fn tick_step(ticks: &[f64]) -> f64 {
    let gap = ticks.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
    if gap.is_finite() { gap } else { 0.0 }
}

/// Decimals that tell ticks `step` apart: 1 → 0, 0.2 → 1, 0.05 → 2, 0.005 → 3.
/// The steps are 1, 2 or 5 times a power of ten, so one digit below the
/// step's leading digit is never needed.
pub fn tick_decimals(step: f64) -> usize {
    if !(step > 0.0 && step.is_finite()) {
        return 0;
    }
    // A step of 0.01 computed as a difference of ticks is 0.0099999…: a
    // little tolerance keeps it at two decimals.
    (-step.log10() - 1e-6).ceil().max(0.0) as usize
}

/// A tick label: as many decimals as the step between ticks needs, so
/// that neighbouring labels differ, never `-0`, a true minus sign; on a
/// log axis powers of ten as `10⁻³`.
pub fn tick_label(v: f64, step: f64, log: bool) -> String {
    if log {
        let k = v.log10().round();
        if (v / 10f64.powf(k) - 1.0).abs() < 1e-6 {
            return format!("10{}", superscript(k as i32));
        }
        return minus(&crate::format::sig(v, 2));
    }
    let decimals = tick_decimals(step);
    let s = format!("{v:.decimals$}");
    if s.parse::<f64>().is_ok_and(|x| x == 0.0) { "0".into() } else { minus(&s) }
}

fn minus(s: &str) -> String {
    s.replace('-', "\u{2212}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(-0.0001, 0.2, false), "0");
        assert_eq!(tick_label(-0.4, 0.2, false), "\u{2212}0.4");
        assert_eq!(tick_label(6.0, 1.0, false), "6");
        assert_eq!(tick_label(0.001, 1.0, true), "10⁻³");
        assert_eq!(tick_label(100.0, 1.0, true), "10²");
    }

    #[test]
    fn tick_decimals_follow_the_step() {
        assert_eq!(tick_decimals(1.0), 0);
        assert_eq!(tick_decimals(50.0), 0);
        assert_eq!(tick_decimals(0.2), 1);
        assert_eq!(tick_decimals(0.05), 2);
        assert_eq!(tick_decimals(0.02 - 0.01), 2, "a step computed from ticks");
        assert_eq!(tick_decimals(0.005), 3);
        assert_eq!(tick_decimals(0.0), 0);
    }

    /// By hand: over 0.0005..0.031 with at most 6 labels the round steps
    /// are 0.01 (3 ticks, 0.01 to 0.03), 0.005 (6 ticks, 0.005 to 0.03) and
    /// 0.002 (15 ticks, too many): plotters draws 0.005, …, 0.03, which need
    /// three decimals. Two, as a step guessed from the range over 6 (0.01)
    /// gave, printed 0.01, 0.01, 0.01, 0.02, 0.03, 0.03.
    #[test]
    fn labels_of_the_drawn_ticks_all_differ() {
        let ticks = linear_ticks(0.0005, 0.031, 6);
        assert_eq!(ticks.len(), 6, "{ticks:?}");
        assert!((ticks[0] - 0.005).abs() < 1e-12 && (ticks[5] - 0.03).abs() < 1e-12, "{ticks:?}");
        let step = tick_step(&ticks);
        assert!((step - 0.005).abs() < 1e-12, "{step}");
        let labels: Vec<String> = ticks.iter().map(|v| tick_label(*v, step, false)).collect();
        assert_eq!(labels, ["0.005", "0.010", "0.015", "0.020", "0.025", "0.030"]);
        for (lo, hi, n) in [(-0.37, 2.9, 6), (0.0, 12.0, 12), (-1.2e-4, 3.1e-4, 6), (95.0, 104.0, 6), (0.0, 7.3, 12)] {
            let ticks = linear_ticks(lo, hi, n);
            let step = tick_step(&ticks);
            let labels: Vec<String> = ticks.iter().map(|v| tick_label(*v, step, false)).collect();
            assert!(labels.windows(2).all(|w| w[0] != w[1]), "{lo}..{hi}: {labels:?}");
        }
    }

    #[test]
    fn wrapping_and_legend_places() {
        let w = |s: &str| s.len() as u32;
        assert_eq!(wrap("aa bb cc", 5, w), ["aa bb", "cc"]);
        assert_eq!(wrap("toolongword x", 4, w), ["toolongword", "x"]);
        let layout = Layout::new(true);
        let long = "a legend entry long enough to need two lines at phone width, surely more";
        let (places, rows) = layout.legend_places(&["short", long, "short"]);
        assert!(places[1].2.len() >= 2, "{places:?}");
        assert_eq!(places[1].1, 1, "the long entry starts a row");
        assert_eq!(rows, places[2].1 + 1);
    }
}
