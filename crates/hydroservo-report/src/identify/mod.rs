//! `identify.html`: a fit's page. The estimates with their intervals and
//! what the experiment does not identify, the residual RMS before and
//! after, the correlations, and per log a chart of the measured positions
//! and pressures against their replay with the initial guesses and with
//! the estimates, and the residuals. Staged with `identify.json` and
//! `fitted.toml`, so that the three are written all or none.

use std::fmt::Write;
use std::path::Path;

use anyhow::Result;
use plotters::style::RGBColor;

use hydroservo_study::identify::Outcome;
use hydroservo_study::identify::output::{self, SignalRms};
use hydroservo_study::staging::Staged;

use crate::format::{esc, sig, unit};
use crate::html::table_head;
use crate::interactive::{self, Chart, Pane, Series, Source};
use crate::style::STYLE;

/// The measured signal's colour.
const MEASURED: RGBColor = RGBColor(90, 90, 90);
/// The replay with the initial guesses.
const INITIAL: RGBColor = RGBColor(214, 96, 0);
/// The replay with the estimates.
const FITTED: RGBColor = RGBColor(0, 90, 181);

/// Stages `identify.json`, `fitted.toml` and `identify.html` in `out`.
pub fn stage(staged: &mut Staged, out: &Path, outcome: &Outcome) -> Result<()> {
    output::stage(staged, out, outcome)?;
    staged.write(&out.join("identify.html"), html(outcome).as_bytes())
}

/// Writes the three files into `out`, all or none.
pub fn write(out: &Path, outcome: &Outcome) -> Result<()> {
    let mut staged = Staged::default();
    stage(&mut staged, out, outcome)?;
    staged.commit()
}

/// A signal's RMS in the unit it reads in: µm, bar.
fn rms_cell(v: f64, si_unit: &str) -> String {
    if si_unit == "m" { format!("{} µm", sig(v * 1e6, 3)) } else { format!("{} bar", sig(v * 1e-5, 3)) }
}

fn rms_table(h: &mut String, signals: &[SignalRms]) {
    h.push_str("<table>\n");
    table_head(h, &["signal", "RMS, initial guesses", "RMS, estimates"]);
    for s in signals {
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
            esc(&s.signal),
            rms_cell(s.rms_initial, &s.unit),
            rms_cell(s.rms_fitted, &s.unit)
        );
    }
    h.push_str("</table>\n");
}

fn html(o: &Outcome) -> String {
    let r = &o.result;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>hydroservo identify: {0}</title><style>{STYLE}</style>\n{1}</head><body>\n<h1 id=\"top\">{0}: parameters from measured data</h1>\n",
        esc(&r.base),
        interactive::head()
    );
    let _ = writeln!(
        h,
        "<p>{} log(s) ({}), {} segment(s) of {} s replayed from the measured state{}; {} weighted residuals (position σ {} µm, pressure σ {} bar), residual variance s² = {}. Levenberg–Marquardt: {} iterations, {} evaluations, {}; {} s. <a href=\"identify.json\">identify.json</a> has every number, <a href=\"fitted.toml\">fitted.toml</a> is the base scenario with the estimates.</p>",
        r.logs.len(),
        esc(&r.logs.join(", ")),
        r.segments,
        sig(r.segment_s, 3),
        if r.free_starts { ", each segment's start state (velocity, pressures, position) fitted too" } else { "" },
        r.residuals,
        sig(r.position_sigma * 1e6, 3),
        sig(r.pressure_sigma * 1e-5, 3),
        sig(r.residual_variance, 4),
        r.iterations,
        r.evaluations,
        if r.converged { "converged" } else { "<strong>not converged</strong>" },
        sig(r.wall_time_s, 3)
    );
    h.push_str("<h2 id=\"estimates\">Estimates</h2>\n<table>\n");
    table_head(&mut h, &["key", "initial", "estimate", "standard error", "95 % interval", "identified"]);
    for p in &r.parameters {
        let u = unit(&p.unit);
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{} {u}</td><td>{} {u}</td><td>{} {u}</td><td>[{}, {}] {u}</td><td>{}</td></tr>",
            esc(&p.key),
            sig(p.initial, 4),
            sig(p.estimate, 6),
            sig(p.std_error, 3),
            sig(p.ci95_low, 6),
            sig(p.ci95_high, 6),
            if p.identified {
                "yes"
            } else if p.at_bound {
                "no: at its bound"
            } else {
                "no"
            }
        );
    }
    h.push_str("</table>\n");
    h.push_str("<h2 id=\"identifiability\">What this experiment does not identify</h2>\n");
    if r.not_identifiable.is_empty() {
        h.push_str("<p class=\"ok\">Every fitted key is identified: the information matrix is well conditioned, no two estimates are correlated above 0.95, and every 95 % interval is within a factor of 2.</p>\n");
    } else {
        h.push_str("<ul class=\"findings\">\n");
        for f in &r.not_identifiable {
            let _ = writeln!(h, "<li><code>{}</code>: {}</li>", esc(&f.key), esc(&f.reason));
        }
        h.push_str("</ul>\n");
    }
    h.push_str("<h2 id=\"correlation\">Correlations</h2>\n<table>\n");
    let keys: Vec<String> = r.correlation.keys.iter().map(|k| format!("<code>{}</code>", esc(k))).collect();
    let mut head: Vec<&str> = vec![""];
    head.extend(keys.iter().map(String::as_str));
    table_head(&mut h, &head);
    for (k, row) in keys.iter().zip(&r.correlation.matrix) {
        let cells: String = row.iter().map(|v| format!("<td>{}</td>", sig(*v, 3))).collect();
        let _ = writeln!(h, "<tr><th scope=\"row\">{k}</th>{cells}</tr>");
    }
    h.push_str("</table>\n<h2 id=\"residuals\">Residuals</h2>\n<p>Per signal, after each segment's first sample (without fitted start states, each segment's position offset removed).</p>\n");
    rms_table(&mut h, &r.signals);
    if let Some(v) = &r.validation {
        let _ = writeln!(
            h,
            "<h2 id=\"validation\">Prediction on a held-out log</h2>\n<p>{} was not used by the fit; replayed in the same segments from its measured states.</p>",
            esc(&v.log)
        );
        rms_table(&mut h, &v.signals);
    }
    h.push_str("<h2 id=\"charts\">Measured against simulated</h2>\n");
    for (l, log) in o.experiment.logs.iter().enumerate() {
        let c = chart(o, l);
        let id = format!("log-{}", l + 1);
        h.push_str(&interactive::block(
            &id,
            &format!("{}: measured, initial guesses, estimates", log.name),
            Source::Inline(&c.thinned(interactive::BUCKETS)),
        ));
    }
    h.push_str("</body></html>\n");
    h
}

/// Log `l`'s chart: per axis its position (measured, replayed with the
/// guesses and with the estimates), the position residual of both, and the
/// chamber pressures where logged.
fn chart(o: &Outcome, l: usize) -> Chart {
    let log = &o.experiment.logs[l];
    let series = |label: String, color, dashed, y: Vec<f64>| Series { label, color, dashed, y };
    let mut panes = Vec::new();
    for (i, a) in log.axes.iter().enumerate() {
        let n = i + 1;
        let (init, fit) = (&o.initial[l][i], &o.fitted[l][i]);
        let mm = |v: &[f64]| v.iter().map(|x| x * 1e3).collect::<Vec<f64>>();
        panes.push(Pane {
            title: format!("axis {n}: position"),
            y_label: "x [mm]".into(),
            series: vec![
                series(format!("x{n} measured"), MEASURED, false, mm(&a.position)),
                series(format!("x{n} initial"), INITIAL, true, mm(&init.position)),
                series(format!("x{n} fitted"), FITTED, false, mm(&fit.position)),
            ],
        });
        let um = |sim: &[f64]| a.position.iter().zip(sim).map(|(m, s)| (m - s) * 1e6).collect::<Vec<f64>>();
        panes.push(Pane {
            title: format!("axis {n}: position residual, measured − simulated"),
            y_label: "[µm]".into(),
            series: vec![
                series(format!("x{n} − initial"), INITIAL, true, um(&init.position)),
                series(format!("x{n} − fitted"), FITTED, false, um(&fit.position)),
            ],
        });
        if let (Some(pa), Some(pb)) = (&a.pressure_a, &a.pressure_b) {
            let bar = |v: &[f64]| v.iter().map(|x| x * 1e-5).collect::<Vec<f64>>();
            panes.push(Pane {
                title: format!("axis {n}: chamber pressures"),
                y_label: "p [bar]".into(),
                series: vec![
                    series(format!("pA{n} measured"), MEASURED, false, bar(pa)),
                    series(format!("pA{n} fitted"), FITTED, false, bar(&fit.pressure_a)),
                    series(format!("pB{n} measured"), MEASURED, true, bar(pb)),
                    series(format!("pB{n} fitted"), FITTED, true, bar(&fit.pressure_b)),
                ],
            });
        }
    }
    Chart { x_label: "t [s]".into(), log_x: false, x: log.time.clone(), panes }
}
