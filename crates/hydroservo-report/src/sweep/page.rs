//! `sweep.html`: one page (the report's stylesheet inline, no scripts) that
//! reads on a phone and prints: where the sweep came from, the counts and
//! the warnings, the varied keys in engineering units, the limits, each
//! limit's worst samples with the command that reruns one alone, the
//! percentiles of every metric, the failed samples and the figures (PNG
//! beside it at desktop and phone size, SVG linked).

use std::fmt::Write;

use hydroservo_study::sweep::results::{Meta, Summary};
use hydroservo_study::sweep::sample::Row;

use super::units::KeyUnit;
use super::worst::worst;
use crate::format::{esc, sig};
use crate::html::{FigureRef, Links, table_head};
use crate::style::STYLE;

/// Failed samples listed on the page; `samples.csv` has them all.
const LISTED_FAILURES: usize = 50;
/// Worst samples listed per limit.
pub const WORST: usize = 5;

/// What the sweep page adds to the report's stylesheet: a command that one
/// tap selects whole and that does not wrap (its box scrolls), and keys in
/// table cells that break only after their dots.
const SWEEP_STYLE: &str = "code.cmd{white-space:nowrap;user-select:all;-webkit-user-select:all}\n\
td code,th code{overflow-wrap:normal}\n";

/// A dotted key in HTML that may break after each dot (`hss1.` `cylinder.` `bulk_modulus`).
fn key_html(key: &str) -> String {
    esc(key).replace('.', ".<wbr>")
}

/// `n samples`, `1 sample`.
fn samples(n: u64) -> String {
    if n == 1 { "1 sample".into() } else { format!("{n} samples") }
}

fn num(v: Option<f64>) -> String {
    v.map_or_else(|| "&ndash;".into(), |x| format!("{x:.4}"))
}

/// A table in its own scrolling box, so that it never widens the page.
fn open_table(h: &mut String, cols: &[&str]) {
    h.push_str("<div class=\"scroll\"><table>");
    table_head(h, cols);
    h.push_str("<tbody>\n");
}

fn close_table(h: &mut String) {
    h.push_str("</tbody></table></div>\n");
}

/// The command that reruns sample `i`, as code to copy.
fn rerun(meta: &Meta, i: u64) -> String {
    meta.rerun_command(i).map_or_else(|| "&ndash;".into(), |c| format!("<code class=\"cmd\">{}</code>", esc(&c)))
}

/// Where the sweep came from: version, sweep, base scenario, seed, shard.
fn provenance(h: &mut String, meta: &Meta) {
    let source = match (&meta.file, &meta.preset) {
        (Some(f), _) => format!("file <code>{}</code>", esc(f)),
        (None, Some(p)) => format!("built-in sweep <code>{}</code>", esc(p)),
        (None, None) => "given as text".into(),
    };
    let version = if meta.version.is_empty() { "an earlier version".into() } else { esc(&meta.version) };
    let _ = writeln!(
        h,
        "<p class=\"note\">hydroservo {version}; sweep {source}; base scenario <code>{}</code>; seed {}; \
         {} samples ({} per grid point); fingerprint <code>{}</code>.</p>",
        esc(&meta.base),
        meta.seed,
        meta.samples,
        meta.samples_per_point,
        esc(&meta.fingerprint)
    );
    let whole = meta.source_args().map(|a| format!("hydroservo sweep {a} --out DIR"));
    if let Some(c) = whole {
        let _ = writeln!(
            h,
            "<p class=\"note\">The whole sweep again:</p><div class=\"scroll\"><code class=\"cmd\">{}</code></div>",
            esc(&c)
        );
    }
}

/// The counts and the warnings of `summary.json`.
fn counts(h: &mut String, meta: &Meta, s: &Summary) {
    let _ = writeln!(
        h,
        "<p><b>{} ok, {} diverged, {} invalid</b> of {} samples. Every row of <code>samples.csv</code> is one \
         sample; <code>summary.json</code> holds the numbers below.</p>",
        s.ok, s.diverged, s.invalid, s.samples
    );
    if meta.axes.is_empty() {
        return;
    }
    let w = &s.warnings;
    let _ = writeln!(
        h,
        "<ul><li class=\"{}\">{} with an axis's valve saturated for more than 10&nbsp;% of the run \
         (<code>AXIS/valve_saturated_fraction</code>)</li>\
         <li class=\"{}\">{} with a chamber at the cavitation floor at some time \
         (<code>AXIS/cavitation_s</code>)</li>\
         <li class=\"{}\">{} diverged (<code>diverged</code>)</li></ul>",
        if w.valve_saturated > 0 { "warning" } else { "" },
        samples(w.valve_saturated),
        if w.cavitated > 0 { "warning" } else { "" },
        samples(w.cavitated),
        if w.diverged > 0 { "error" } else { "" },
        samples(w.diverged)
    );
}

fn varied_keys(h: &mut String, meta: &Meta, rows: &[Row], units: &[KeyUnit]) {
    h.push_str("<h2>Varied keys</h2>\n");
    open_table(h, &["key", "unit", "distribution", "drawn"]);
    for (j, v) in meta.vary.iter().enumerate() {
        let u = &units[j];
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td class=\"n\">{}</td></tr>",
            key_html(&v.key),
            if u.unit.is_empty() { "&ndash;".into() } else { esc(&u.unit) },
            esc(&u.distribution(&v.distribution)),
            esc(&u.drawn(rows, j))
        );
    }
    close_table(h);
}

fn limits(h: &mut String, s: &Summary) {
    if s.limits.is_empty() {
        return;
    }
    h.push_str("<h2>Limits</h2>\n");
    open_table(h, &["limit", "metric", "bound [mm]", "samples keeping it", "fraction"]);
    for l in &s.limits {
        let _ = writeln!(
            h,
            "<tr><td><b>{}</b></td><td>all of them</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{:.1}&nbsp;%</td></tr>",
            esc(&l.name),
            l.max,
            l.kept,
            100.0 * l.fraction
        );
        for (m, k) in &l.kept_per_metric {
            let _ = writeln!(
                h,
                "<tr><td></td><td><code>{}</code></td><td class=\"n\">{}</td><td class=\"n\">{k}</td><td class=\"n\">{:.1}&nbsp;%</td></tr>",
                esc(m),
                l.max,
                100.0 * *k as f64 / s.samples.max(1) as f64
            );
        }
    }
    close_table(h);
}

/// The warning cells of a row: per axis the saturated share and the time
/// at the cavitation floor.
fn warning_cells(h: &mut String, meta: &Meta, r: &Row) {
    for i in 0..meta.axes.len() {
        let (sat, cav) = (r.saturated(i), r.cavitation_s(i));
        let sat = if sat.is_finite() { format!("{:.1}&nbsp;%", 100.0 * sat) } else { "&ndash;".into() };
        let cav = if cav.is_finite() { format!("{}&nbsp;ms", sig(1e3 * cav, 3)) } else { "&ndash;".into() };
        let _ = write!(h, "<td class=\"n\">{sat}</td><td class=\"n\">{cav}</td>");
    }
}

fn key_cells(h: &mut String, r: &Row, units: &[KeyUnit]) {
    for (v, u) in r.values.iter().zip(units) {
        let _ = write!(h, "<td class=\"n\">{}</td>", esc(&u.number(*v)));
    }
}

/// The head of a table of samples: the given columns, each varied key
/// with its unit, the warning columns, the rerun command.
fn sample_columns(meta: &Meta, units: &[KeyUnit], first: &[&str]) -> Vec<String> {
    let mut cols: Vec<String> = first.iter().map(|c| (*c).to_string()).collect();
    for (v, u) in meta.vary.iter().zip(units) {
        cols.push(format!("<code>{}</code>", key_html(&u.label(&v.key))));
    }
    for a in &meta.axes {
        cols.push(format!("{} valve saturated", esc(a)));
        cols.push(format!("{} at cavitation floor", esc(a)));
    }
    cols.push("rerun it alone".into());
    cols
}

fn worst_samples(h: &mut String, meta: &Meta, rows: &[Row], units: &[KeyUnit]) {
    if meta.limits.is_empty() {
        return;
    }
    let _ = writeln!(
        h,
        "<h2 id=\"worst\">Worst samples</h2>\n<p>Per limit, the {WORST} samples that ran with the largest of the \
         metrics it bounds, and the command that reruns one alone: its <code>metrics.json</code> holds its row of \
         <code>samples.csv</code>, its <code>trajectory.csv</code> shows how the error came about.</p>"
    );
    for l in &meta.limits {
        let ranked = worst(meta, rows, l, WORST);
        let _ = writeln!(h, "<h3>{} (bound {} mm)</h3>", esc(&l.name), l.max);
        if ranked.is_empty() {
            h.push_str("<p>No sample ran.</p>\n");
            continue;
        }
        let cols = sample_columns(meta, units, &["sample", "largest [mm]", "metric", "keeps it"]);
        open_table(h, &cols.iter().map(String::as_str).collect::<Vec<_>>());
        for w in &ranked {
            let keeps = if w.keeps(l) { "<span class=\"pass\">yes</span>" } else { "<span class=\"fail\">no</span>" };
            let _ = write!(
                h,
                "<tr><td class=\"n\">{}</td><td class=\"n\">{:.4}</td><td><code>{}</code></td><td>{keeps}</td>",
                w.row.sample,
                w.value,
                esc(&w.metric)
            );
            key_cells(h, w.row, units);
            warning_cells(h, meta, w.row);
            let _ = writeln!(h, "<td>{}</td></tr>", rerun(meta, w.row.sample));
        }
        close_table(h);
    }
}

fn metrics(h: &mut String, s: &Summary) {
    h.push_str("<h2>Metrics over the samples that ran</h2>\n");
    open_table(h, &["metric", "n", "p5", "p50", "p95", "max", "mean"]);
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
    close_table(h);
}

fn failures(h: &mut String, meta: &Meta, rows: &[Row], units: &[KeyUnit]) {
    let failed: Vec<&Row> = rows.iter().filter(|r| r.status.failed()).collect();
    if failed.is_empty() {
        return;
    }
    let _ = writeln!(h, "<h2 id=\"failed\">Failed samples ({})</h2>", failed.len());
    let mut cols = sample_columns(meta, units, &["sample", "status"]);
    cols.insert(cols.len() - 1, "detail".into());
    open_table(h, &cols.iter().map(String::as_str).collect::<Vec<_>>());
    for r in failed.iter().take(LISTED_FAILURES) {
        let _ = write!(h, "<tr><td class=\"n\">{}</td><td>{}</td>", r.sample, r.status.name());
        key_cells(h, r, units);
        warning_cells(h, meta, r);
        let _ = writeln!(h, "<td>{}</td><td>{}</td></tr>", esc(r.status.detail()), rerun(meta, r.sample));
    }
    close_table(h);
    if failed.len() > LISTED_FAILURES {
        let _ = writeln!(h, "<p>The first {LISTED_FAILURES}; <code>samples.csv</code> lists them all.</p>");
    }
}

/// Renders the page; `figures` are beside it, under `figures/`.
pub fn render(meta: &Meta, s: &Summary, rows: &[Row], figures: &[FigureRef]) -> String {
    let units: Vec<KeyUnit> = (0..meta.vary.len()).map(|j| KeyUnit::of(meta, j)).collect();
    let mut h = String::new();
    let title = format!("hydroservo sweep {}", esc(&meta.name));
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{title}</title><style>{STYLE}{SWEEP_STYLE}</style></head><body>\n<h1>{title}</h1>\n<p>{}</p>\n",
        esc(&meta.description)
    );
    provenance(&mut h, meta);
    counts(&mut h, meta, s);
    varied_keys(&mut h, meta, rows, &units);
    limits(&mut h, s);
    worst_samples(&mut h, meta, rows, &units);
    metrics(&mut h, s);
    failures(&mut h, meta, rows, &units);
    h.push_str("<h2>Figures</h2>\n");
    for f in figures {
        h.push_str(&Links::Files.figure(f));
    }
    h.push_str("</body></html>\n");
    h
}
