//! Interactive charts: a run's signals in stacked panes sharing the time
//! axis, with zoom (drag across a pane), pan and zoom-out buttons, reset
//! (double-click) and a cursor readout of every signal, drawn in the
//! browser by the vendored uPlot (`assets/uplot/`, MIT, inlined with its
//! notice, so the pages work offline and need no network).
//!
//! A chart is data ([`Chart`]): the page holds a closed `<details>` box per
//! chart, and its data is read only when the box is opened, from a script
//! file beside the page (`chart.js`) or, for a page that travels alone,
//! from JSON inlined in it. Static figures stay for print.
//!
//! The data is thinned by buckets: each bucket of consecutive samples
//! keeps every signal's minimum and maximum, in the order they occur, so
//! that a limit cycle or a spike survives the thinning,
//!
//! ```text
//! bucket j = samples [j n / B, (j + 1) n / B):  t -> (t_first, t_middle),
//! y -> (min y, max y) ordered by where they occur
//! ```

use std::fmt::Write;

use plotters::style::RGBColor;

use crate::format::esc;

mod json;

/// uPlot's library, unchanged but for its banner (see [`NOTICE`]).
const UPLOT_JS: &str = include_str!("../../assets/uplot/uPlot.iife.min.js");
/// uPlot's stylesheet.
const UPLOT_CSS: &str = include_str!("../../assets/uplot/uPlot.min.css");
/// uPlot's licence, kept with the library in every page.
const UPLOT_LICENSE: &str = include_str!("../../assets/uplot/LICENSE");
/// The glue: opens charts when their box opens, syncs panes, pans.
const GLUE_JS: &str = include_str!("../../assets/interactive.js");

/// Buckets a chart is thinned to: two points each.
pub const BUCKETS: usize = 800;

/// One signal of a pane.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry and readout label, with its unit where the pane has none.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Drawn dashed.
    pub dashed: bool,
    /// Values at the chart's abscissae, in the pane's unit; NaN for none.
    pub y: Vec<f64>,
}

/// One pane: its own y axis.
#[derive(Debug, Clone)]
pub struct Pane {
    /// Title above the pane.
    pub title: String,
    /// The y axis label with its unit, `e [mm]`.
    pub y_label: String,
    /// Its signals.
    pub series: Vec<Series>,
}

/// A chart: panes over one shared abscissa.
#[derive(Debug, Clone)]
pub struct Chart {
    /// The x axis label with its unit, `t [s]`.
    pub x_label: String,
    /// A log10 x axis (frequency).
    pub log_x: bool,
    /// Abscissae, increasing.
    pub x: Vec<f64>,
    /// Panes, top to bottom.
    pub panes: Vec<Pane>,
}

impl Chart {
    /// The chart thinned to `buckets` buckets of min and max; a chart with
    /// fewer than `2 buckets` points is returned as it is.
    pub fn thinned(&self, buckets: usize) -> Chart {
        let n = self.x.len();
        if n <= 2 * buckets.max(1) {
            return self.clone();
        }
        let mut x = Vec::with_capacity(2 * buckets);
        let mut picks: Vec<Vec<f64>> =
            self.panes.iter().flat_map(|p| &p.series).map(|_| Vec::with_capacity(2 * buckets)).collect();
        for b in 0..buckets {
            let (lo, hi) = (b * n / buckets, (b + 1) * n / buckets);
            x.push(self.x[lo]);
            x.push(self.x[(lo + hi) / 2]);
            for (out, s) in picks.iter_mut().zip(self.panes.iter().flat_map(|p| &p.series)) {
                let (first, second) = min_max_in_order(&s.y[lo..hi.min(s.y.len())]);
                out.push(first);
                out.push(second);
            }
        }
        let mut picks = picks.into_iter();
        let panes = self
            .panes
            .iter()
            .map(|p| Pane {
                title: p.title.clone(),
                y_label: p.y_label.clone(),
                series: p.series.iter().map(|s| Series { y: picks.next().unwrap_or_default(), ..s.clone() }).collect(),
            })
            .collect();
        Chart { x_label: self.x_label.clone(), log_x: self.log_x, x, panes }
    }

    /// The chart as JSON, numbers to five significant digits of each
    /// signal's largest magnitude.
    pub fn to_json(&self) -> String {
        json::chart(self)
    }
}

/// The minimum and maximum of `y`, in the order they occur; NaN where `y`
/// has no finite value.
fn min_max_in_order(y: &[f64]) -> (f64, f64) {
    let (mut imin, mut imax) = (None::<usize>, None::<usize>);
    for (i, v) in y.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        if imin.is_none_or(|k| *v < y[k]) {
            imin = Some(i);
        }
        if imax.is_none_or(|k| *v > y[k]) {
            imax = Some(i);
        }
    }
    match (imin, imax) {
        (Some(a), Some(b)) if a <= b => (y[a], y[b]),
        (Some(a), Some(b)) => (y[b], y[a]),
        _ => (f64::NAN, f64::NAN),
    }
}

/// The library, its notice and the glue, for a page's `<head>`.
pub fn head() -> String {
    // The banner names the project's web address; the notice replaces it
    // so that a page holds no address it could fetch.
    let body = UPLOT_JS
        .split_once('\n')
        .map_or(UPLOT_JS, |(first, rest)| if first.starts_with("/*!") { rest } else { UPLOT_JS });
    format!(
        "<style>{UPLOT_CSS}</style>\n<script>/*! uPlot 1.6.32, github.com/leeoniya/uPlot\n{}*/\n{body}</script>\n<script>{GLUE_JS}</script>\n",
        UPLOT_LICENSE.replace("*/", "* /")
    )
}

/// Where a chart's data comes from.
pub enum Source<'a> {
    /// A `chart.js` beside the page, at this relative path.
    File(&'a str),
    /// Inlined JSON, for a page that travels alone.
    Inline(&'a Chart),
}

/// The script file beside the page that holds chart `id`'s data.
pub fn chart_file(id: &str, chart: &Chart) -> String {
    format!(
        "(window.HYDROSERVO_CHARTS = window.HYDROSERVO_CHARTS || {{}})[{}] = {};\n",
        json::string(id),
        chart.to_json()
    )
}

/// The closed box of chart `id` with its summary line.
pub fn block(id: &str, summary: &str, source: Source) -> String {
    let mut h = String::new();
    let _ = write!(h, "<details class=\"chart\" data-chart=\"{}\"", esc(id));
    match source {
        Source::File(path) => {
            let _ = write!(h, " data-src=\"{}\">", esc(path));
        }
        Source::Inline(chart) => {
            // `</` never occurs in the JSON: labels are escaped by json::string.
            let _ = write!(h, "><script type=\"application/json\">{}</script>", chart.to_json());
        }
    }
    let _ = writeln!(
        h,
        "<summary>Interactive chart: {}</summary><p class=\"note\">Drag across a pane to zoom, the buttons to pan, \
         double-click to reset; the legend reads the signals at the cursor. Each point is the minimum or maximum of \
         its slice of the run, so spikes survive; every sample is in <code>trajectory.csv</code>.</p>\
         <div class=\"chart-box\"></div></details>",
        esc(summary)
    );
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(x: Vec<f64>, y: Vec<f64>) -> Chart {
        Chart {
            x_label: "t [s]".into(),
            log_x: false,
            x,
            panes: vec![Pane {
                title: "p".into(),
                y_label: "y".into(),
                series: vec![Series { label: "y".into(), color: RGBColor(0, 0, 0), dashed: false, y }],
            }],
        }
    }

    #[test]
    fn thinning_keeps_each_buckets_extremes_in_order() {
        // Two buckets of four: [0, 5, -1, 2] keeps 5 then -1; [3, 3, -7, 9] keeps -7 then 9.
        let c = chart((0..8).map(f64::from).collect(), vec![0.0, 5.0, -1.0, 2.0, 3.0, 3.0, -7.0, 9.0]);
        let t = c.thinned(2);
        assert_eq!(t.x, [0.0, 2.0, 4.0, 6.0]);
        assert_eq!(t.panes[0].series[0].y, [5.0, -1.0, -7.0, 9.0]);
        // Short charts are kept whole.
        assert_eq!(c.thinned(4).x.len(), 8);
    }

    #[test]
    fn a_bucket_without_finite_values_is_a_gap() {
        assert!(min_max_in_order(&[f64::NAN, f64::INFINITY]).0.is_nan());
        assert_eq!(min_max_in_order(&[f64::NAN, 2.0, 1.0]), (2.0, 1.0));
    }

    #[test]
    fn the_page_names_no_address_and_keeps_the_licence() {
        let h = head();
        assert!(!h.contains("https://") && !h.contains("http://"));
        assert!(h.contains("Leon Sorokin") && h.contains("Permission is hereby granted"));
        let b = block("a</script>", "x", Source::Inline(&chart(vec![0.0], vec![1.0])));
        assert!(!b.contains("a</script>"), "{b}");
    }
}
