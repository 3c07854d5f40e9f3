//! What a figure is: stacked panels of lines, levels, bands and shaded
//! windows sharing one x axis, with a title; data only, drawn by
//! [`super::render`].

use plotters::style::RGBColor;

use super::style::Dash;

/// One line of a panel.
#[derive(Debug, Clone)]
pub struct Line {
    /// Legend entry.
    pub label: String,
    /// Abscissae (time \[s\]).
    pub x: Vec<f64>,
    /// Ordinates, in the panel's unit.
    pub y: Vec<f64>,
    /// Colour.
    pub color: RGBColor,
    /// Stroke width \[px at desktop size\]. Keep 1 for raw, chattering
    /// signals: plotters joins wider polylines with miters, which spike at
    /// sharp reversals.
    pub width: u32,
}

impl Line {
    /// A line.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, color: RGBColor, width: u32) -> Self {
        Line { label: label.into(), x, y, color, width }
    }
}

/// A horizontal level across a panel: a supply pressure, a saturation limit.
#[derive(Debug, Clone)]
pub struct Level {
    /// Its ordinate, in the panel's unit.
    pub y: f64,
    /// Legend entry; empty for none.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Dash pattern.
    pub dash: Dash,
}

/// A horizontal band `[lo, hi]`, e.g. a claim's threshold `±0.5 mm`.
#[derive(Debug, Clone)]
pub struct Band {
    /// Lower edge, in the panel's unit.
    pub lo: f64,
    /// Upper edge, in the panel's unit.
    pub hi: f64,
    /// Legend entry; empty for none.
    pub label: String,
    /// Colour, filled at 16 % opacity.
    pub color: RGBColor,
}

/// A shaded time window `[start, end]`, e.g. the window a metric is taken over.
#[derive(Debug, Clone)]
pub struct Span {
    /// Start, on the x axis (time \[s\]).
    pub start: f64,
    /// End, on the x axis (time \[s\]).
    pub end: f64,
    /// Legend entry; empty for none.
    pub label: String,
}

/// One panel of a figure.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Label of the y axis, with its unit.
    pub y_label: String,
    /// The lines.
    pub lines: Vec<Line>,
    /// Log scale on y (the data must be positive; values are floored at `log_floor`).
    pub log_y: bool,
    /// Floor of a log axis.
    pub log_floor: f64,
    /// Event markers `(x, label)`, e.g. a mass step, drawn above the data.
    pub marks: Vec<(f64, String)>,
    /// Horizontal levels; the y range includes them.
    pub levels: Vec<Level>,
    /// Horizontal bands; the y range includes them.
    pub bands: Vec<Band>,
    /// Shaded time windows.
    pub spans: Vec<Span>,
    /// Dash pattern of each line, by index; missing ones are solid.
    pub dashes: Vec<Dash>,
    /// The x range; `None` for the data's. The first panel's is the figure's.
    pub x_range: Option<(f64, f64)>,
    /// The abscissae are log10 of the quantity: ticks are labelled at the
    /// decades with the quantity itself (0.1, 1, 10, 100, 10³), the others left blank.
    pub decade_x: bool,
}

impl Panel {
    /// Dash pattern of line `k`.
    pub fn dash(&self, k: usize) -> Dash {
        self.dashes.get(k).copied().unwrap_or_default()
    }
}

/// A figure: a title over stacked panels sharing the x axis.
#[derive(Debug, Clone, Default)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// Desktop or phone rendering.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Size {
    /// An SVG 1200 px wide, for a page about 1000 px wide; its PNG 2400
    /// pixels wide, shown 1200 CSS px wide.
    Desktop,
    /// An SVG 800 px wide with twice the text, for a phone's column of
    /// about 360 px; its PNG 800 pixels wide, shown 400 CSS px wide.
    Phone,
}

impl Size {
    /// PNG pixels per SVG pixel: two CSS pixels' worth of device pixels
    /// at the size the PNG is shown (half its pixels), so that text and
    /// lines are sharp on a screen of two device pixels per CSS pixel. The
    /// phone's SVG is already twice the width it is shown at.
    pub fn density(self) -> f32 {
        match self {
            Size::Desktop => 2.0,
            Size::Phone => 1.0,
        }
    }
}

/// Keeps the first, minimum, maximum and last sample of each of `buckets`
/// equal slices of `x`, in their original order.
pub fn min_max_decimate(x: &[f64], y: &[f64], buckets: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n <= 4 * buckets.max(1) {
        return (x[..n].to_vec(), y[..n].to_vec());
    }
    let mut out_x = Vec::with_capacity(4 * buckets);
    let mut out_y = Vec::with_capacity(4 * buckets);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).max(b * n / buckets + 1));
        let slice = &y[lo..hi];
        let (mut imin, mut imax) = (0, 0);
        for (i, v) in slice.iter().enumerate() {
            // NaN never wins a comparison, so it is skipped.
            if *v < slice[imin] || slice[imin].is_nan() {
                imin = i;
            }
            if *v > slice[imax] || slice[imax].is_nan() {
                imax = i;
            }
        }
        let mut idx = [0, imin, imax, hi - lo - 1];
        idx.sort_unstable();
        let mut last = usize::MAX;
        for i in idx {
            if i != last {
                out_x.push(x[lo + i]);
                out_y.push(y[lo + i]);
                last = i;
            }
        }
    }
    (out_x, out_y)
}
