//! `sweep.html`: one self-contained page (inline style, no scripts) with
//! the counts, the limits, the percentiles of every metric, the failed
//! samples and the figures (PNG beside it, SVG linked).

use std::fmt::Write;

use hydroservo_study::sweep::results::{Meta, Summary};
use hydroservo_study::sweep::sample::Row;
use hydroservo_study::sweep::spec::Distribution;

use super::figures::SweepFigure;
use crate::format::esc;

/// Failed samples listed on the page; `samples.csv` has them all.
const LISTED_FAILURES: usize = 50;

const STYLE: &str = "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.3em .6em;text-align:left}\
td.n{text-align:right;font-variant-numeric:tabular-nums}th{background:#f3f3f3}\
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{color:#555}\
code{background:#f3f3f3;padding:0 .2em}";

fn num(v: Option<f64>) -> String {
    v.map_or_else(|| "&ndash;".into(), |x| format!("{x:.4}"))
}

fn distribution(d: &Distribution) -> String {
    let list = |v: &[f64]| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(", ");
    match d {
        Distribution::Uniform { low, high } => format!("uniform on [{low}, {high}]"),
        Distribution::Normal { mean, std } => format!("normal, mean {mean}, std {std}"),
        Distribution::LogNormal { median, sigma } => format!("log-normal, median {median}, sigma of ln {sigma}"),
        Distribution::Choice { values } => format!("one of {}", list(values)),
        Distribution::Grid { values } => format!("grid: {}", list(values)),
    }
}

/// Renders the page.
pub fn render(meta: &Meta, s: &Summary, rows: &[Row], figures: &[SweepFigure]) -> String {
    let mut h = String::new();
    let title = format!("hydroservo sweep {}", esc(&meta.name));
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title><style>{STYLE}</style></head><body>\n<h1>{title}</h1>\n<p>{}</p>\n",
        esc(&meta.description)
    );
    let _ = writeln!(
        h,
        "<p>Base scenario <code>{}</code>, {} samples ({} per grid point), seed {}: <b>{} ok, {} diverged, {} invalid</b>. \
         Every row of <code>samples.csv</code> is one sample; <code>summary.json</code> holds the numbers below.</p>",
        esc(&meta.base),
        s.samples,
        meta.samples_per_point,
        meta.seed,
        s.ok,
        s.diverged,
        s.invalid
    );
    h.push_str("<h2>Varied keys</h2>\n<table><tr><th>key</th><th>distribution</th></tr>\n");
    for v in &meta.vary {
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td></tr>",
            esc(&v.key),
            esc(&distribution(&v.distribution))
        );
    }
    h.push_str("</table>\n");
    if !s.limits.is_empty() {
        h.push_str("<h2>Limits</h2>\n<table><tr><th>limit</th><th>metric</th><th>bound</th><th>samples keeping it</th><th>fraction</th></tr>\n");
        for l in &s.limits {
            let _ = writeln!(
                h,
                "<tr><td><b>{}</b></td><td>all of them</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{:.1} %</td></tr>",
                esc(&l.name),
                l.max,
                l.kept,
                100.0 * l.fraction
            );
            for (m, k) in &l.kept_per_metric {
                let _ = writeln!(
                    h,
                    "<tr><td></td><td><code>{}</code></td><td class=\"n\">{}</td><td class=\"n\">{k}</td><td class=\"n\">{:.1} %</td></tr>",
                    esc(m),
                    l.max,
                    100.0 * *k as f64 / s.samples.max(1) as f64
                );
            }
        }
        h.push_str("</table>\n");
    }
    h.push_str("<h2>Metrics over the samples that ran</h2>\n<table><tr><th>metric</th><th>n</th><th>p5</th><th>p50</th><th>p95</th><th>max</th><th>mean</th></tr>\n");
    for m in &s.metrics {
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
            esc(&m.metric),
            m.n,
            num(m.p5),
            num(m.p50),
            num(m.p95),
            num(m.max),
            num(m.mean)
        );
    }
    h.push_str("</table>\n");
    let failed: Vec<&Row> = rows.iter().filter(|r| r.status.failed()).collect();
    if !failed.is_empty() {
        let _ = writeln!(h, "<h2>Failed samples ({})</h2>\n<table><tr><th>sample</th><th>status</th>", failed.len());
        for v in &meta.vary {
            let _ = write!(h, "<th><code>{}</code></th>", esc(&v.key));
        }
        h.push_str("<th>detail</th></tr>\n");
        for r in failed.iter().take(LISTED_FAILURES) {
            let _ = write!(h, "<tr><td class=\"n\">{}</td><td>{}</td>", r.sample, r.status.name());
            for v in &r.values {
                let _ = write!(h, "<td class=\"n\">{v:.6e}</td>");
            }
            let _ = writeln!(h, "<td>{}</td></tr>", esc(r.status.detail()));
        }
        h.push_str("</table>\n");
        if failed.len() > LISTED_FAILURES {
            let _ = writeln!(h, "<p>The first {LISTED_FAILURES}; <code>samples.csv</code> lists them all.</p>");
        }
    }
    h.push_str("<h2>Figures</h2>\n");
    for f in figures {
        let _ = writeln!(
            h,
            "<figure><img src=\"figures/{0}.png\" alt=\"{1}\"><figcaption>{1} (<a href=\"figures/{0}.svg\">SVG</a>)</figcaption></figure>",
            esc(&f.stem),
            esc(&f.caption)
        );
    }
    h.push_str("</body></html>\n");
    h
}
