//! The sweep's figures, on `plot`'s figures and lines:
//! - per window and statistic, the empirical CDF of every axis's metric
//!   over the samples that ran, a limit on it marked;
//! - per varied key and window, the sensitivity: the metric's median and
//!   95th percentile in bins of the key, and the share of failed samples.

use plotters::style::RGBColor;

use crate::plot::{COLORS, Figure, Line, Panel};

use super::plan::{Metric, Stat};
use super::results::{Meta, percentile};
use super::sample::{Row, Status};
use super::spec::Vary;

/// Bins of a continuous key in a sensitivity figure.
const BINS: usize = 10;

/// A figure and where it goes: `figures/{stem}.png` and `.svg`.
#[derive(Debug, Clone)]
pub struct SweepFigure {
    pub stem: String,
    pub caption: String,
    pub figure: Figure,
}

/// `text` in lower case, anything but letters and digits a dash.
fn slug(text: &str) -> String {
    let s: String =
        text.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '-' }).collect();
    s.split('-').filter(|p| !p.is_empty()).collect::<Vec<_>>().join("-")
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

fn cdf_line(label: String, sorted: &[f64], color: RGBColor) -> Line {
    let n = sorted.len() as f64;
    let (mut x, mut y) = (Vec::with_capacity(2 * sorted.len()), Vec::with_capacity(2 * sorted.len()));
    for (k, v) in sorted.iter().enumerate() {
        x.extend([*v, *v]);
        y.extend([k as f64 / n, (k + 1) as f64 / n]);
    }
    line(label, x, y, color)
}

/// A solid line two pixels wide.
fn line(label: String, x: Vec<f64>, y: Vec<f64>, color: RGBColor) -> Line {
    Line { label, x, y, color, width: 2 }
}

fn cdf(meta: &Meta, rows: &[Row], window: &str, stat: Stat) -> Option<SweepFigure> {
    let mut panel = Panel { y_label: "fraction of samples that ran".into(), ..Default::default() };
    for (a, (k, m)) in columns(meta, window, stat).enumerate() {
        let sorted = finite_sorted(rows.iter().filter(|r| r.status == Status::Ok).map(|r| r.metrics[k]));
        if !sorted.is_empty() {
            panel.lines.push(cdf_line(format!("{} (n = {})", m.axis, sorted.len()), &sorted, COLORS[a % COLORS.len()]));
        }
        for l in meta.limits.iter().filter(|l| l.metrics.contains(&m.name())) {
            if !panel.marks.iter().any(|(x, _)| *x == l.max) {
                panel.marks.push((l.max, format!("{}: {}", l.name, l.max)));
            }
        }
    }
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
            for (q, name, c) in [(0.5, "median", 2 * a), (0.95, "p95", 2 * a + 1)] {
                let (mut x, mut y) = (Vec::new(), Vec::new());
                for (bx, rs) in &bins {
                    let v = finite_sorted(rs.iter().filter(|r| r.status == Status::Ok).map(|r| r.metrics[k]));
                    if !v.is_empty() {
                        x.push(*bx);
                        y.push(percentile(&v, q));
                    }
                }
                panel.lines.push(line(format!("{} {name}", m.axis), x, y, COLORS[c % COLORS.len()]));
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
        COLORS[3],
    );
    panels.push(Panel { y_label: "failed samples [%]".into(), lines: vec![failed], ..Default::default() });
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

/// Every figure of a sweep, CDFs first.
pub fn figures(meta: &Meta, rows: &[Row]) -> Vec<SweepFigure> {
    let windows = windows(meta);
    let mut out = Vec::new();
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
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_file_names() {
        assert_eq!(slug("last period"), "last-period");
        assert_eq!(slug("hss1.cylinder.bulk_modulus"), "hss1-cylinder-bulk-modulus");
    }

    #[test]
    fn a_cdf_steps_from_zero_to_one() {
        let l = cdf_line("a".into(), &[1.0, 2.0, 4.0], COLORS[0]);
        assert_eq!(l.x, vec![1.0, 1.0, 2.0, 2.0, 4.0, 4.0]);
        assert_eq!(l.y.first(), Some(&0.0));
        assert_eq!(l.y.last(), Some(&1.0));
    }
}
