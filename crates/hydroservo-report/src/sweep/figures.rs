//! The sweep's figures, on `plot`'s figures and lines:
//! - per window and statistic, the empirical CDF of every axis's metric
//!   over the samples that ran, a limit on it marked;
//!   on a log axis where the values spread over more than two decades;
//! - per varied key, the limited metrics against it, a point per sample
//!   ([`super::scatter`]): what drives a failure shows as a trend or a
//!   cluster of crosses, where binned percentiles of a few samples each
//!   would only show noise.

use plotters::style::RGBColor;

use anyhow::Result;

use crate::format::sig;
use crate::plot::{COLORS, Figure, Line, Panel, Size, Span};

use hydroservo_study::sweep::plan::{Metric, Stat};
use hydroservo_study::sweep::results::Meta;
use hydroservo_study::sweep::sample::{Row, Status};
use hydroservo_study::sweep::spec::Limit;

use super::scatter::{Scatter, ScatterPanel, wide};
use super::units::KeyUnit;
/// Steps of a CDF at most.
const CDF_STEPS: usize = 4096;

/// What draws a figure: the plot module's lines, or a scatter.
#[derive(Debug, Clone)]
pub enum Drawing {
    /// Lines in panels (the CDFs).
    Plot(Figure),
    /// Points in panels.
    Scatter(Scatter),
}

impl Drawing {
    /// The figure as PNG bytes.
    pub fn png_at(&self, size: Size) -> Result<Vec<u8>> {
        match self {
            Drawing::Plot(f) => f.png_at(size),
            Drawing::Scatter(s) => s.png_at(size),
        }
    }

    /// The figure as an SVG document.
    pub fn svg(&self) -> Result<String> {
        match self {
            Drawing::Plot(f) => f.svg(),
            Drawing::Scatter(s) => s.svg(),
        }
    }
}

/// A figure and where it goes: `figures/{stem}.png`, `.phone.png` and `.svg`.
#[derive(Debug, Clone)]
pub struct SweepFigure {
    /// File stem under `figures/`: `cdf-...`, `limit-...` or `scatter-...`.
    pub stem: String,
    /// The caption under the figure on `sweep.html`.
    pub caption: String,
    /// The figure.
    pub drawing: Drawing,
}

/// Longest slug, in characters: a figure's stem stays a short file name
/// (255 bytes is the usual limit) whatever the window's name.
const SLUG_CHARS: usize = 40;

/// `text` in lower case, anything but ASCII letters and digits a dash, at
/// most [`SLUG_CHARS`] long; `x` for text with no ASCII letter or digit.
/// Different texts can give one slug: [`unique_stems`] tells them apart.
fn slug(text: &str) -> String {
    let s: String =
        text.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '-' }).collect();
    let s: String = s.split('-').filter(|p| !p.is_empty()).collect::<Vec<_>>().join("-");
    let s = s.chars().take(SLUG_CHARS).collect::<String>().trim_end_matches('-').to_string();
    if s.is_empty() { "x".into() } else { s }
}

/// Makes every stem unique, in the figures' order: a stem already taken
/// gets `-2`, `-3`, … (the first free one), so that two windows whose names
/// slug alike (`[1, 1.2] s` and `[1.1, 2] s`) write two files.
fn unique_stems(figures: &mut [SweepFigure]) {
    let mut taken = std::collections::HashSet::new();
    for f in figures {
        let mut stem = f.stem.clone();
        let mut n = 2;
        while !taken.insert(stem.clone()) {
            stem = format!("{}-{n}", f.stem);
            n += 1;
        }
        f.stem = stem;
    }
}

/// Windows in the order of the metric columns, each once.
fn windows(meta: &Meta) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for m in &meta.metrics {
        if !out.contains(&m.window) {
            out.push(m.window.clone());
        }
    }
    out
}

/// The metric columns of `window` and `stat`, one per axis.
fn columns<'a>(meta: &'a Meta, window: &'a str, stat: Stat) -> impl Iterator<Item = (usize, &'a Metric)> + 'a {
    meta.metrics.iter().enumerate().filter(move |(_, m)| m.window == window && m.stat == stat)
}

fn finite_sorted(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The empirical CDF as steps; past `CDF_STEPS` samples, the steps at
/// evenly spaced ranks (finer than a pixel in both directions).
fn cdf_line(label: String, sorted: &[f64], color: RGBColor) -> Line {
    let n = sorted.len();
    let steps = n.min(CDF_STEPS);
    let (mut x, mut y) = (Vec::with_capacity(2 * steps), Vec::with_capacity(2 * steps));
    for j in 0..steps {
        // Ranks 0..n-1, first and last included.
        let k = if steps > 1 { j * (n - 1) / (steps - 1) } else { 0 };
        x.extend([sorted[k], sorted[k]]);
        y.extend([k as f64 / n as f64, (k + 1) as f64 / n as f64]);
    }
    line(label, x, y, color)
}

/// A solid line two pixels wide.
fn line(label: String, x: Vec<f64>, y: Vec<f64>, color: RGBColor) -> Line {
    Line::new(label, x, y, color, 2)
}

/// The shaded range a limit allows.
fn limit_span(l: &Limit) -> Span {
    Span { start: 0.0_f64.min(l.max), end: l.max, label: format!("{}: <= {}", l.name, l.max) }
}

/// The CDF panel of metric columns `cols`, the limits on them shaded.
fn cdf_panel(meta: &Meta, rows: &[Row], cols: &[(usize, &Metric)]) -> Panel {
    let mut panel = Panel { y_label: "fraction of samples that ran".into(), ..Default::default() };
    for (a, (k, m)) in cols.iter().enumerate() {
        let sorted = finite_sorted(rows.iter().filter(|r| r.status == Status::Ok).map(|r| r.metrics[*k]));
        if !sorted.is_empty() {
            let label = format!("{} (n = {})", m.axis, sorted.len());
            panel.lines.push(cdf_line(label, &sorted, COLORS[a % COLORS.len()]));
        }
        for l in meta.limits.iter().filter(|l| l.metrics.contains(&m.name())) {
            if !panel.spans.iter().any(|s| s.end == l.max) {
                panel.spans.push(limit_span(l));
            }
        }
    }
    panel
}

/// The panel on a log x axis: each abscissa its log10, the limits' shading
/// from the left edge to the bound, the ticks labelled at the decades.
fn log_x(panel: &mut Panel) {
    for l in &mut panel.lines {
        l.x.iter_mut().for_each(|x| *x = x.log10());
    }
    panel.spans.retain(|s| s.end > 0.0);
    for s in &mut panel.spans {
        s.start = f64::NEG_INFINITY;
        s.end = s.end.log10();
    }
    panel.decade_x = true;
}

fn cdf(meta: &Meta, rows: &[Row], window: &str, stat: Stat) -> Option<SweepFigure> {
    let cols: Vec<(usize, &Metric)> = columns(meta, window, stat).collect();
    let mut panel = cdf_panel(meta, rows, &cols);
    if panel.lines.is_empty() {
        return None;
    }
    // A spread over decades (a few samples far out, or two modes) would
    // crowd all but the largest values against the left edge.
    let log = wide(panel.lines.iter().flat_map(|l| l.x.iter().copied()));
    if log {
        log_x(&mut panel);
    }
    let scale = if log { " (log scale)" } else { "" };
    Some(SweepFigure {
        stem: format!("cdf-{}-{}", slug(window), stat.suffix().replace('_', "-")),
        caption: format!("Distribution of {} over the window \"{window}\"{scale}", stat.label()),
        drawing: Drawing::Plot(Figure {
            title: format!("{}: {} over \"{window}\"", meta.name, stat.label()),
            x_label: format!("{}{scale}", stat.label()),
            panels: vec![panel],
        }),
    })
}

/// A limit's metrics near its bound: their CDFs on `[0, 2 max]`.
fn limit_figure(meta: &Meta, rows: &[Row], l: &Limit) -> Option<SweepFigure> {
    let cols: Vec<(usize, &Metric)> =
        meta.metrics.iter().enumerate().filter(|(_, m)| l.metrics.contains(&m.name())).collect();
    let mut panel = cdf_panel(meta, rows, &cols);
    if panel.lines.is_empty() || l.max <= 0.0 {
        return None;
    }
    for (line, (_, m)) in panel.lines.iter_mut().zip(&cols) {
        line.label = format!("{}/{}", m.axis, m.window);
    }
    panel.x_range = Some((0.0, 2.0 * l.max));
    let unit = cols.first().map_or("", |(_, m)| m.stat.label());
    Some(SweepFigure {
        stem: format!("limit-{}", slug(&l.name)),
        caption: format!("{}: the CDF of each metric it bounds near its bound {}", l.name, l.max),
        drawing: Drawing::Plot(Figure {
            title: format!("{}: {}, bound {} and the CDF of each metric it bounds", meta.name, l.name, l.max),
            x_label: unit.into(),
            panels: vec![panel],
        }),
    })
}

/// The metric columns the scatter figures show: those a limit bounds, in
/// the limits' order; without limits, each axis's largest error over the
/// last window.
fn scatter_columns(meta: &Meta) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for l in &meta.limits {
        for name in &l.metrics {
            if let Some(k) = meta.metrics.iter().position(|m| &m.name() == name)
                && !out.contains(&k)
            {
                out.push(k);
            }
        }
    }
    if out.is_empty()
        && let Some(last) = windows(meta).last()
    {
        out.extend(columns(meta, last, Stat::MaxAbsMm).map(|(k, _)| k));
    }
    out
}

/// Whether sample `r` ran and keeps every limit.
fn keeps_all(meta: &Meta, r: &Row) -> bool {
    r.status == Status::Ok
        && meta.limits.iter().all(|l| {
            l.metrics
                .iter()
                .all(|name| meta.metrics.iter().position(|m| &m.name() == name).is_none_or(|k| r.metrics[k] <= l.max))
        })
}

/// Each shown metric against varied key `j`: a point per sample that ran.
fn scatter(meta: &Meta, rows: &[Row], j: usize) -> Option<SweepFigure> {
    let vary = &meta.vary[j];
    let unit = KeyUnit::of(meta, j);
    let ran: Vec<&Row> = rows.iter().filter(|r| r.status == Status::Ok && r.values[j].is_finite()).collect();
    let cols = scatter_columns(meta);
    if ran.is_empty() || cols.is_empty() {
        return None;
    }
    let x = |r: &Row| r.values[j] / unit.size;
    let mut panels = Vec::new();
    for &k in &cols {
        let m = &meta.metrics[k];
        let mut panel = ScatterPanel { y_label: format!("{} {}", m.axis, m.stat.label()), ..Default::default() };
        for r in ran.iter().filter(|r| r.metrics[k].is_finite()) {
            let point = (x(r), r.metrics[k]);
            if keeps_all(meta, r) { panel.pass.push(point) } else { panel.fail.push(point) }
        }
        for l in meta.limits.iter().filter(|l| l.metrics.contains(&m.name())) {
            panel.limits.push((l.max, format!("{}: ≤ {} mm", l.name, sig(l.max, 4))));
        }
        panel.log_y = wide(panel.pass.iter().chain(&panel.fail).map(|p| p.1));
        panels.push(panel);
    }
    let log_x = wide(ran.iter().map(|r| x(r)));
    let shown: Vec<String> = cols.iter().map(|&k| meta.metrics[k].name()).collect();
    let failed = rows.len() - ran.len();
    let left = if failed > 0 {
        format!("; {failed} samples that did not run are in the table of failed samples")
    } else {
        String::new()
    };
    Some(SweepFigure {
        stem: format!("scatter-{}", slug(&vary.key)),
        caption: format!(
            "{} against {}: one point per sample that ran, a cross where it breaks a limit, \
             each limit a dashed line{left}",
            shown.join(", "),
            unit.label(&vary.key)
        ),
        drawing: Drawing::Scatter(Scatter {
            title: format!("{}: the limited errors against {}", meta.name, vary.key),
            x_label: unit.label(&vary.key),
            log_x,
            panels,
        }),
    })
}

/// Every figure of a sweep: the limits, the CDFs, the scatters against each key.
pub fn figures(meta: &Meta, rows: &[Row]) -> Vec<SweepFigure> {
    let windows = windows(meta);
    let mut out: Vec<SweepFigure> = meta.limits.iter().filter_map(|l| limit_figure(meta, rows, l)).collect();
    for w in &windows {
        for stat in [Stat::RmsMm, Stat::MaxAbsMm] {
            out.extend(cdf(meta, rows, w, stat));
        }
    }
    for j in 0..meta.vary.len() {
        out.extend(scatter(meta, rows, j));
    }
    unique_stems(&mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_file_names() {
        assert_eq!(slug("last period"), "last-period");
        assert_eq!(slug("hss1.cylinder.bulk_modulus"), "hss1-cylinder-bulk-modulus");
        assert_eq!(slug("äö"), "x");
        assert_eq!(slug(&"a".repeat(1000)).len(), SLUG_CHARS);
    }

    /// Windows whose names slug alike, and a name that is another's slug
    /// with a suffix, still give one file each.
    #[test]
    fn stems_are_unique() {
        let fig = |stem: &str| SweepFigure {
            stem: stem.into(),
            caption: String::new(),
            drawing: Drawing::Plot(Figure::default()),
        };
        let mut figs: Vec<SweepFigure> =
            ["cdf-1-1-2-s", "cdf-1-1-2-s", "cdf-1-1-2-s-2", "cdf-x", "cdf-x"].into_iter().map(fig).collect();
        unique_stems(&mut figs);
        let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
        assert_eq!(stems, ["cdf-1-1-2-s", "cdf-1-1-2-s-2", "cdf-1-1-2-s-2-2", "cdf-x", "cdf-x-2"]);
    }

    /// A log axis takes the log10 of every abscissa and shades a limit
    /// from the left edge to the bound's log.
    #[test]
    fn a_wide_cdf_goes_on_a_log_axis() {
        let mut panel = Panel {
            lines: vec![cdf_line("a".into(), &[0.01, 0.1, 100.0], COLORS[0])],
            spans: vec![Span { start: 0.0, end: 10.0, label: "l".into() }],
            ..Default::default()
        };
        assert!(wide(panel.lines[0].x.iter().copied()));
        log_x(&mut panel);
        assert_eq!(panel.lines[0].x, vec![-2.0, -2.0, -1.0, -1.0, 2.0, 2.0]);
        assert_eq!((panel.spans[0].start, panel.spans[0].end), (f64::NEG_INFINITY, 1.0));
        assert!(panel.decade_x);
        assert_eq!(panel.lines[0].y.first().zip(panel.lines[0].y.last()), Some((&0.0, &1.0)));
    }

    #[test]
    fn a_cdf_steps_from_zero_to_one() {
        let l = cdf_line("a".into(), &[1.0, 2.0, 4.0], COLORS[0]);
        assert_eq!(l.x, vec![1.0, 1.0, 2.0, 2.0, 4.0, 4.0]);
        assert_eq!(l.y.first(), Some(&0.0));
        assert_eq!(l.y.last(), Some(&1.0));
        let many: Vec<f64> = (0..100_000).map(f64::from).collect();
        let l = cdf_line("b".into(), &many, COLORS[0]);
        assert_eq!(l.x.len(), 2 * CDF_STEPS);
        assert_eq!((l.x[0], l.x[l.x.len() - 1], l.y[l.y.len() - 1]), (0.0, 99_999.0, 1.0));
    }
}
