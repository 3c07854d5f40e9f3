//! Figures: time series in stacked panels, drawn with plotters to PNG and
//! SVG. Text uses the DejaVu Sans font shipped in `assets/`, so nothing
//! depends on the system's fonts.
//!
//! Long series are reduced to the minimum and maximum of each pixel column
//! before drawing: the plotted envelope is exactly the data's, chattering
//! included, and an SVG stays small.

use std::sync::Once;

use anyhow::{Context, Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// Width and height of the PNGs [px].
pub const SIZE: (u32, u32) = (1200, 760);
const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Distinguishable line colours (Tableau 10).
pub const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// One line of a panel.
#[derive(Debug, Clone)]
pub struct Line {
    /// Legend entry.
    pub label: String,
    /// Abscissae (time [s]).
    pub x: Vec<f64>,
    /// Ordinates, in the panel's unit.
    pub y: Vec<f64>,
    /// Colour.
    pub color: RGBColor,
    /// Stroke width [px]. Keep 1 for raw, chattering signals: plotters joins
    /// wider polylines with miters, which spike at sharp reversals.
    pub width: u32,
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
    /// Vertical markers `(x, label)`, e.g. a mass step.
    pub marks: Vec<(f64, String)>,
}

/// A figure: a title over stacked panels sharing the x axis.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// Label of the x axis, with its unit.
    pub x_label: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
}

fn register_font() -> Result<()> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        result = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
            .map_err(|_| anyhow!("the bundled font does not load"));
    });
    result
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

impl Figure {
    fn decimated(&self) -> Figure {
        let mut f = self.clone();
        for p in &mut f.panels {
            for l in &mut p.lines {
                let (x, y) = min_max_decimate(&l.x, &l.y, SIZE.0 as usize);
                l.x = x;
                l.y = y;
            }
        }
        f
    }

    /// The figure as PNG bytes.
    pub fn png(&self) -> Result<Vec<u8>> {
        register_font()?;
        let fig = self.decimated();
        let (w, h) = SIZE;
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
            draw(&root, &fig).map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
            root.present().map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
        }
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, w, h);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut writer = enc.write_header().context("PNG header")?;
            writer.write_image_data(&rgb).context("PNG data")?;
        }
        Ok(out)
    }

    /// The figure as an SVG document.
    pub fn svg(&self) -> Result<String> {
        register_font()?;
        let fig = self.decimated();
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
            draw(&root, &fig).map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
            root.present().map_err(|e| anyhow!("drawing {:?}: {e}", self.title))?;
        }
        Ok(text)
    }
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| Some(acc.map_or((v, v), |(lo, hi): (f64, f64)| (lo.min(v), hi.max(v)))))
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(&fig.title, (FONT, 26).into_font())?;
    let x_range = finite_range(fig.panels.iter().flat_map(|p| p.lines.iter().flat_map(|l| l.x.iter().copied())))
        .unwrap_or((0.0, 1.0));
    let x_range = if x_range.1 > x_range.0 { x_range.0..x_range.1 } else { x_range.0..x_range.0 + 1.0 };
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    for (k, (area, panel)) in areas.iter().zip(&fig.panels).enumerate() {
        let last = k + 1 == fig.panels.len();
        let ys = panel.lines.iter().flat_map(|l| l.y.iter().copied());
        let mut builder = ChartBuilder::on(area);
        builder.margin(12).margin_right(36).x_label_area_size(if last { 48 } else { 28 }).y_label_area_size(90);
        if panel.log_y {
            let floor = panel.log_floor.max(f64::MIN_POSITIVE);
            let (lo, hi) = finite_range(ys.map(|v| v.max(floor))).unwrap_or((floor, 10.0 * floor));
            let hi = if hi > lo { hi * 1.5 } else { lo * 10.0 };
            let mut chart = builder.build_cartesian_2d(x_range.clone(), (lo.max(floor)..hi).log_scale())?;
            mesh(&mut chart, fig, panel, last)?;
            series(&mut chart, panel, floor)?;
            marks(&mut chart, panel, lo.max(floor), hi)?;
            legend(&mut chart)?;
        } else {
            let (lo, hi) = finite_range(ys).unwrap_or((-1.0, 1.0));
            let pad = 0.08 * (hi - lo).max(1e-12);
            let (lo, hi) = (lo - pad, hi + pad);
            let mut chart = builder.build_cartesian_2d(x_range.clone(), lo..hi)?;
            mesh(&mut chart, fig, panel, last)?;
            series(&mut chart, panel, f64::NEG_INFINITY)?;
            marks(&mut chart, panel, lo, hi)?;
            legend(&mut chart)?;
        }
    }
    Ok(())
}

type Chart<'a, DB, Y> = ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>;

fn mesh<'a, DB: DrawingBackend + 'a, Y>(
    chart: &mut Chart<'a, DB, Y>,
    fig: &Figure,
    panel: &Panel,
    last: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut m = chart.configure_mesh();
    m.y_desc(panel.y_label.as_str())
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(235, 235, 235));
    if last {
        m.x_desc(fig.x_label.as_str());
    }
    m.draw()
}

fn series<'a, DB: DrawingBackend + 'a, Y>(
    chart: &mut Chart<'a, DB, Y>,
    panel: &Panel,
    floor: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64>,
{
    for l in &panel.lines {
        let color = l.color;
        let points =
            l.x.iter().zip(&l.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, y.max(floor)));
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(l.width)))?
            .label(l.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3)));
    }
    Ok(())
}

fn marks<'a, DB: DrawingBackend + 'a, Y>(
    chart: &mut Chart<'a, DB, Y>,
    panel: &Panel,
    lo: f64,
    hi: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64>,
{
    for (x, label) in &panel.marks {
        let grey = RGBColor(90, 90, 90);
        // Dashed vertical line.
        let n = 40;
        for i in (0..n).step_by(2) {
            let frac = |i: usize| {
                if chart_is_log(lo, hi) {
                    lo * (hi / lo).powf(i as f64 / n as f64)
                } else {
                    lo + (hi - lo) * i as f64 / n as f64
                }
            };
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(*x, frac(i)), (*x, frac(i + 1))],
                grey.stroke_width(2),
            )))?;
        }
        // Label near the bottom, clear of the legend in the upper right.
        let y_text = if chart_is_log(lo, hi) { lo * (hi / lo).powf(0.1) } else { lo + 0.1 * (hi - lo) };
        chart.draw_series(std::iter::once(Text::new(
            format!(" {label}"),
            (*x, y_text),
            (FONT, 17).into_font().color(&grey),
        )))?;
    }
    Ok(())
}

/// A log axis has `lo > 0` and spans more than a decade in our figures; a
/// linear one usually crosses zero. Only used to space the dashes evenly.
fn chart_is_log(lo: f64, hi: f64) -> bool {
    lo > 0.0 && hi / lo > 10.0
}

fn legend<'a, DB: DrawingBackend + 'a, Y>(
    chart: &mut Chart<'a, DB, Y>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font((FONT, 16))
        .draw()
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn renders_png_and_svg() {
        let x: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
        let fig = Figure {
            title: "test".into(),
            x_label: "t [s]".into(),
            panels: vec![
                Panel {
                    y_label: "e [mm]".into(),
                    lines: vec![Line {
                        label: "a".into(),
                        y: x.iter().map(|v| v.sin()).collect(),
                        x: x.clone(),
                        color: COLORS[0],
                        width: 1,
                    }],
                    marks: vec![(6.0, "+50 kg".into())],
                    ..Default::default()
                },
                Panel {
                    y_label: "|e| [mm]".into(),
                    lines: vec![Line {
                        label: "b".into(),
                        y: x.iter().map(|v| v.sin().abs()).collect(),
                        x,
                        color: COLORS[1],
                        width: 2,
                    }],
                    log_y: true,
                    log_floor: 1e-4,
                    ..Default::default()
                },
            ],
        };
        let png = fig.png().unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = fig.svg().unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("e [mm]") && svg.contains("+50 kg"));
    }
}
