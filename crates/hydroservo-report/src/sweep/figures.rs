//! The sweep's figures, on `plot`'s figures and lines:
//! - per window and statistic, the empirical CDF of every axis's metric
//!   over the samples that ran, a limit on it marked;
//! - per varied key and window, the sensitivity: the metric's median and
//!   95th percentile in bins of the key, and the share of failed samples.

use plotters::style::RGBColor;

use crate::plot::{COLORS, Dash, Figure, Line, Panel, Span};

use hydroservo_study::sweep::plan::{Metric, Stat};
use hydroservo_study::sweep::results::{Meta, percentile};
use hydroservo_study::sweep::sample::{Row, Status};
use hydroservo_study::sweep::spec::{Limit, Vary};

/// Bins of a continuous key in a sensitivity figure.
const BINS: usize = 10;
/// Steps of a CDF at most.
const CDF_STEPS: usize = 4096;

/// A figure and where it goes: `figures/{stem}.png` and `.svg`.
#[derive(Debug, Clone)]
pub struct SweepFigure {
    /// File stem under `figures/`: `cdf-...`, `limit-...` or `sens-...`.
    pub stem: String,
    /// The caption under the figure on `sweep.html`.
    pub caption: String,
    /// The figure.
    pub figure: Figure,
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

fn cdf(meta: &Meta, rows: &[Row], window: &str, stat: Stat) -> Option<SweepFigure> {
    let cols: Vec<(usize, &Metric)> = columns(meta, window, stat).collect();
    let panel = cdf_panel(meta, rows, &cols);
    if panel.lines.is_empty() {
        return None;
    }
    Some(SweepFigure {
        stem: format!("cdf-{}-{}", slug(window), stat.suffix().replace('_', "-")),
        caption: format!("Distribution of {} over the window \"{window}\"", stat.label()),
        figure: Figure {
            title: format!("{}: {} over \"{window}\"", meta.name, stat.label()),
            x_label: stat.label().into(),
            panels: vec![panel],
        },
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
        figure: Figure {
            title: format!("{}: {}, bound {} and the CDF of each metric it bounds", meta.name, l.name, l.max),
            x_label: unit.into(),
            panels: vec![panel],
        },
    })
}

/// The bins of key `j`: `(x, rows in the bin)`, by value for a finite
/// set of values, else `BINS` equal widths over the drawn range.
fn bins<'a>(vary: &Vary, j: usize, rows: &'a [Row]) -> Vec<(f64, Vec<&'a Row>)> {
    let xs = finite_sorted(rows.iter().map(|r| r.values[j]));
    let (Some(&lo), Some(&hi)) = (xs.first(), xs.last()) else { return Vec::new() };
    if vary.distribution.is_discrete() || lo == hi {
        let mut distinct = xs.clone();
        distinct.dedup();
        return distinct.into_iter().map(|x| (x, rows.iter().filter(|r| r.values[j] == x).collect())).collect();
    }
    let width = (hi - lo) / BINS as f64;
    let mut out: Vec<(f64, Vec<&Row>)> = (0..BINS).map(|b| (lo + (b as f64 + 0.5) * width, Vec::new())).collect();
    for r in rows.iter().filter(|r| r.values[j].is_finite()) {
        let b = (((r.values[j] - lo) / width) as usize).min(BINS - 1);
        out[b].1.push(r);
    }
    out.retain(|(_, rs)| !rs.is_empty());
    out
}

fn sensitivity(meta: &Meta, rows: &[Row], j: usize, window: &str) -> Option<SweepFigure> {
    let vary = &meta.vary[j];
    let bins = bins(vary, j, rows);
    if bins.is_empty() {
        return None;
    }
    let mut panels = Vec::new();
    for stat in [Stat::RmsMm, Stat::MaxAbsMm] {
        let mut panel = Panel { y_label: stat.label().into(), ..Default::default() };
        for (a, (k, m)) in columns(meta, window, stat).enumerate() {
            for (q, name, dash) in [(0.5, "median", Dash::Solid), (0.95, "p95", Dash::Dashed)] {
                let (mut x, mut y) = (Vec::new(), Vec::new());
                for (bx, rs) in &bins {
                    let v = finite_sorted(rs.iter().filter(|r| r.status == Status::Ok).map(|r| r.metrics[k]));
                    if !v.is_empty() {
                        x.push(*bx);
                        y.push(percentile(&v, q));
                    }
                }
                panel.dashes.push(dash);
                panel.lines.push(line(format!("{} {name}", m.axis), x, y, COLORS[a % COLORS.len()]));
            }
        }
        panels.push(panel);
    }
    let failed = line(
        "failed".into(),
        bins.iter().map(|(x, _)| *x).collect(),
        bins.iter()
            .map(|(_, rs)| 100.0 * rs.iter().filter(|r| r.status.failed()).count() as f64 / rs.len() as f64)
            .collect(),
        COLORS[6],
    );
    if rows.iter().any(|r| r.status.failed()) {
        panels.push(Panel { y_label: "failed samples [%]".into(), lines: vec![failed], ..Default::default() });
    }
    Some(SweepFigure {
        stem: format!("sens-{}-{}", slug(&vary.key), slug(window)),
        caption: format!(
            "Sensitivity to {} over the window \"{window}\": median and 95th percentile per bin",
            vary.key
        ),
        figure: Figure {
            title: format!("{}: {} against {}, \"{window}\"", meta.name, "tracking error", vary.key),
            x_label: vary.key.clone(),
            panels,
        },
    })
}

/// Every figure of a sweep: the limits, the CDFs, the sensitivities.
pub fn figures(meta: &Meta, rows: &[Row]) -> Vec<SweepFigure> {
    let windows = windows(meta);
    let mut out: Vec<SweepFigure> = meta.limits.iter().filter_map(|l| limit_figure(meta, rows, l)).collect();
    for w in &windows {
        for stat in [Stat::RmsMm, Stat::MaxAbsMm] {
            out.extend(cdf(meta, rows, w, stat));
        }
    }
    for j in 0..meta.vary.len() {
        for w in &windows {
            out.extend(sensitivity(meta, rows, j, w));
        }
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
        let fig = |stem: &str| SweepFigure { stem: stem.into(), caption: String::new(), figure: Figure::default() };
        let mut figs: Vec<SweepFigure> =
            ["cdf-1-1-2-s", "cdf-1-1-2-s", "cdf-1-1-2-s-2", "cdf-x", "cdf-x"].into_iter().map(fig).collect();
        unique_stems(&mut figs);
        let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
        assert_eq!(stems, ["cdf-1-1-2-s", "cdf-1-1-2-s-2", "cdf-1-1-2-s-2-2", "cdf-x", "cdf-x-2"]);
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
