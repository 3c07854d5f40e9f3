//! `report.html`: one page, inline style, no scripts, no network, that
//! reads on a phone, a desktop and paper. Claims with their margins and a
//! zoom of each claim's window; the paper's words beside our runs, figure by
//! figure; parameters, solver and provenance. Figures are PNG files beside
//! the report (with a phone-sized variant and an SVG), or embedded in it
//! with `--single-file`.

use std::fmt::Write;

use hydroservo_study::paper::claims::{Claim, stats_mm};
use hydroservo_study::paper::scenarios::{CLAIM_WINDOWS, LAST_PERIOD, SCENARIOS, SETTLED, window_text};
use hydroservo_study::run::RunOutput;

use super::inputs::{Inputs, THIN_MARGIN};
use super::provenance::Provenance;
use super::{beyond, modes, paper_side, params};
use crate::figures::run::{measured_error_mm, stats_of};
use crate::format::{esc, sig, typeset};
use crate::html::table_head;
use crate::style::STYLE;

/// Renders the report.
pub fn render(r: &Inputs) -> String {
    let mut h = String::with_capacity(1 << 16);
    let passed = r.claims.iter().filter(|c| c.pass).count();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>hydroservo: reproduction of the paper</title><style>{}</style></head><body>\n",
        STYLE
    );
    let _ = write!(
        h,
        "<h1>Feedback linearisation applied on a hydraulic servo system: reproduction</h1>\n\
         <p>Every figure of the paper rerun on the reference robot of <code>docs/model.md</code> by <code>hydroservo reproduce</code>. \
         <b>{passed} of {} claims hold.</b> Each scenario's directory holds its <code>trajectory.csv</code>, \
         <code>metrics.json</code> and the fully resolved <code>scenario.toml</code>, which <code>hydroservo run</code> accepts as is.</p>\n",
        r.claims.len()
    );
    h.push_str(
        "<nav><ol><li><a href=\"#claims\">Claims and margins</a></li><li><a href=\"#evidence\">Each claim's window</a></li>\
         <li><a href=\"#paper\">The paper beside us</a></li><li><a href=\"#compare\">All controllers</a></li>\
         <li><a href=\"#metrics\">Metrics</a></li><li><a href=\"#parameters\">Parameters, solver</a></li>\
         <li><a href=\"#errata\">Errata</a></li><li><a href=\"#provenance\">Provenance</a></li></ol></nav>\n",
    );
    claims_section(&mut h, r.claims);
    ratios(&mut h, r.claims);
    h.push_str("<h2 id=\"evidence\">Each claim's window</h2>\n<p>The error over exactly the window each claim measures, \
                with the threshold as a band and the measured statistic as dashed levels; in the laboratory the measured error \
                (what the controller saw) is dotted over the true one.</p>\n");
    for cw in CLAIM_WINDOWS {
        if let Some(f) = r.claim_figures.get(cw.id) {
            h.push_str(&r.links.figure(f));
        }
    }
    paper_section(&mut h, r);
    beyond::section(&mut h, r);
    modes::section(&mut h, r);
    h.push_str("<h2 id=\"compare\">All controllers</h2>\n");
    for f in r.comparisons {
        h.push_str(&r.links.figure(f));
    }
    metrics_section(&mut h, r);
    h.push_str("<h2 id=\"parameters\">Parameters</h2>\n");
    if let Some(s) = r.scenarios.get("fig3-flsc-sim") {
        params::robot(&mut h, s);
    }
    if let Some(s) = r.scenarios.get("fig4-flsc-lab") {
        params::laboratory(&mut h, s);
    }
    params::solvers(&mut h, r.scenarios);
    params::gains(&mut h, r.scenarios, r.runs, r.links);
    h.push_str(ERRATA);
    provenance_section(&mut h, r.provenance);
    h.push_str("</body></html>\n");
    h
}

fn claims_section(h: &mut String, claims: &[Claim]) {
    h.push_str("<h2 id=\"claims\">Claims and margins</h2>\n<div class=\"scroll\"><table class=\"wide\">");
    table_head(
        h,
        &[
            "claim",
            "the paper",
            "quantity",
            "measured [mm]",
            "",
            "threshold [mm]",
            "measured / threshold",
            "margin",
            "result",
        ],
    );
    h.push_str("<tbody>\n");
    for c in claims {
        let ratio = c.measured / c.threshold;
        let le = c.comparison == "<=";
        let thin = c.pass && if le { ratio > 1.0 - THIN_MARGIN } else { ratio < 1.0 + THIN_MARGIN };
        let margin = match (le, thin) {
            (true, true) => format!("<span class=\"flag\">thin: {:.1} % to spare</span>", 100.0 * (1.0 - ratio)),
            (false, true) => format!("<span class=\"flag\">thin: {:.1} % above</span>", 100.0 * (ratio - 1.0)),
            (true, false) if ratio <= 1.0 => format!("{}× below", sig(1.0 / ratio, 2)),
            (false, false) if ratio >= 1.0 => format!("{}× above", sig(ratio, 2)),
            _ => "misses".into(),
        };
        let _ = writeln!(
            h,
            "<tr{}><td class=\"nowrap\"><a href=\"#fig-{}\">{}</a></td><td class=\"quote\"><i>&ldquo;{}&rdquo;</i></td><td>{}</td><td class=\"n\">{:.4}</td>\
             <td>{}</td><td class=\"n\">{:.4}<br><small>{}</small></td><td class=\"n\">{}</td><td>{}</td><td class=\"{}\">{}</td></tr>",
            if thin { " class=\"thin\"" } else { "" },
            esc(&crate::figures::claims::stem(c.id.split('-').next().unwrap_or(&c.id))),
            esc(&c.id),
            esc(&c.paper),
            esc(&typeset(&c.quantity)),
            c.measured,
            if le { "≤" } else { "≥" },
            c.threshold,
            // A fixed threshold is its own explanation.
            if c.threshold_from.ends_with(" mm") && c.threshold_from.len() < 12 {
                String::new()
            } else {
                esc(&typeset(&c.threshold_from))
            },
            sig(ratio, 3),
            margin,
            if c.pass { "pass" } else { "fail" },
            if c.pass { "pass" } else { "FAIL" }
        );
    }
    h.push_str("</tbody></table></div>\n");
    let _ = writeln!(
        h,
        "<p>A claim is flagged <span class=\"flag\">thin</span> when its measured value lies within {:.0} % of its threshold. \
         Claim 4a is set by the laboratory's position filter: AFLSC drives the <em>measured</em> (filtered) error to a few \
         hundredths of a millimetre, and the second-order 100 Hz Butterworth filter's group delay, about 2.25 ms, then leaves a \
         true error of that delay times the piston speed, about 0.5 mm at HSS 1's peak speed of 0.24 m/s.</p>",
        100.0 * THIN_MARGIN
    );
}

fn measured(claims: &[Claim], id: &str) -> Option<f64> {
    claims.iter().find(|c| c.id == id).map(|c| c.measured)
}

/// The ratio behind each ratio claim, said plainly against the paper's words.
fn ratios(h: &mut String, claims: &[Claim]) {
    h.push_str("<h3>The ratios behind the ratio claims</h3>\n<ul>\n");
    let per_axis = |num: &str, den: &str| -> Option<[f64; 2]> {
        let r =
            |k: usize| Some(measured(claims, &format!("{num}-hss{k}"))? / measured(claims, &format!("{den}-hss{k}"))?);
        Some([r(1)?, r(2)?])
    };
    let orders = |r: f64| format!("{:.1} orders of magnitude", r.log10());
    if let Some([a, b]) = per_axis("3", "2") {
        let _ = writeln!(
            h,
            "<li><b>Claim 3</b>, FLSC laboratory over simulation (RMS over {}): <b>{}×</b> (HSS 1, {}) and <b>{}×</b> (HSS 2, {}). \
             The paper says &ldquo;approximately an order of magnitude&rdquo;, about 10×. Ours is {}: the claim as model.md states it \
             (at least 5×) holds, but our emulated laboratory degrades FLSC far more than the paper's did, through the \
             80 Hz limit cycle of its down-strokes (see <code>lab-valve</code> below).</li>",
            window_text(SETTLED),
            sig(a, 3),
            orders(a),
            sig(b, 3),
            orders(b),
            if a.max(b) > 30.0 {
                "closer to two orders of magnitude than to one"
            } else {
                "about one order of magnitude"
            }
        );
    }
    if let Some([a, b]) = per_axis("3", "4b") {
        let _ = writeln!(
            h,
            "<li><b>Claim 4b</b>, FLSC over AFLSC in the laboratory (RMS): <b>{}×</b> (HSS 1) and <b>{}×</b> (HSS 2). \
             The paper says the adaptation &ldquo;improved significantly&rdquo; the performance; model.md asks for at least 3×.</li>",
            sig(a, 3),
            sig(b, 3)
        );
    }
    if let Some([a, b]) = per_axis("2", "5") {
        let _ = writeln!(
            h,
            "<li><b>Claim 5</b>, FLSC over AFLSC in simulation (RMS): <b>{}×</b> (HSS 1) and <b>{}×</b> (HSS 2); \
             the paper calls AFLSC &ldquo;very good&rdquo;, model.md asks that it be no worse than FLSC (1×).</li>",
            sig(a, 3),
            sig(b, 3)
        );
    }
    if let Some([a, b]) = per_axis("6", "2") {
        let _ = writeln!(
            h,
            "<li><b>Claim 6</b>, linear baseline over FLSC in simulation (RMS): <b>{}×</b> (HSS 1) and <b>{}×</b> (HSS 2); \
             the paper's premise is that linear controllers &ldquo;have to be dimensioned conservatively&rdquo;; model.md asks for at least 5×.</li>",
            sig(a, 3),
            sig(b, 3)
        );
    }
    h.push_str("</ul>\n");
}

fn paper_section(h: &mut String, r: &Inputs) {
    h.push_str(
        "<h2 id=\"paper\">The paper beside us</h2>\n<p>For each of the paper's figures, what its text says (quoted) and \
         what our rerun shows. The paper prints no error values, so most comparisons are with its words.</p>\n",
    );
    for pf in &paper_side::FIGURES {
        let _ = write!(
            h,
            "<h3 id=\"paper-{}\">{}</h3>\n<div class=\"pair\"><div class=\"paper\"><p><b>The paper:</b> <i>{}</i></p>",
            pf.figure.replace(". ", ""),
            pf.figure,
            esc(pf.caption)
        );
        for w in pf.words {
            let _ = write!(h, "<blockquote>&ldquo;{}&rdquo;</blockquote>", esc(w));
        }
        let _ = write!(h, "<p>Numbers: {}</p>", esc(pf.numbers));
        if !pf.error_shown.is_empty() {
            let _ = write!(h, "<p>Error shown: {}.</p>", esc(pf.error_shown));
        }
        h.push_str("</div><div class=\"ours\">");
        match (pf.figure, pf.scenario.and_then(|id| Some((id, r.runs.get(id)?)))) {
            ("Fig. 1", _) => {
                h.push_str(
                    "<p><b>Ours:</b> the reference robot of model.md section 2, drawn to scale from its parameters \
                            at mid stroke of both cylinders; dashed, the arm at the two ends of HSS 1's stroke.</p>",
                );
                h.push_str(r.robot_svg);
            }
            ("Fig. 5", _) => {
                h.push_str("<p><b>Ours:</b> the AFLSC loop as implemented (<code>control/aflsc.rs</code>), from the \
                            paper's Eqs. 28, 32 and 33; in the laboratory the controller sees only the sensors' signals.</p>");
                h.push_str(r.block_svg);
            }
            (_, Some((id, run))) => ours(h, r, id, run),
            _ => h.push_str("<p>No run.</p>"),
        }
        h.push_str("</div></div>\n");
        if let Some(figs) = pf.scenario.and_then(|id| r.run_figures.get(id)) {
            for f in figs {
                h.push_str(&r.links.figure(f));
            }
        }
    }
    if let Some(figs) = r.run_figures.get("linear-sim") {
        h.push_str("<h3 id=\"paper-linear\">The linear baseline (the paper's premise, no figure)</h3>\n");
        h.push_str("<blockquote>&ldquo;the linear controllers have to be dimensioned conservatively to ensure stability&rdquo;</blockquote>\n");
        if let Some(run) = r.runs.get("linear-sim") {
            ours(h, r, "linear-sim", run);
        }
        for f in figs {
            h.push_str(&r.links.figure(f));
        }
    }
}

/// Our side of one figure: the run's statistics, true and measured.
fn ours(h: &mut String, r: &Inputs, id: &str, run: &RunOutput) {
    let desc = r.scenarios.get(id).map_or(String::new(), |s| s.description.clone());
    let _ = write!(
        h,
        "<p><b>Ours:</b> {} ({}).</p><ul>",
        esc(&typeset(&desc)),
        r.links.file(&format!("{id}/metrics.json"), id)
    );
    let t = run.table.time();
    let lab = measured_error_mm(&run.table, 0).is_some();
    for i in 0..run.metrics.axes.len() {
        for w in [SETTLED, LAST_PERIOD] {
            let Some((rms, max)) = stats_mm(run, i, w) else { continue };
            let _ = write!(h, "<li>HSS {} over {}: true RMS {rms:.4} mm, max |e| {max:.4} mm", i + 1, window_text(w));
            if let Some((mr, mm)) = measured_error_mm(&run.table, i).and_then(|e| stats_of(t, &e, w)) {
                let _ = write!(h, "; measured RMS {mr:.4} mm, max |e| {mm:.4} mm");
            }
            h.push_str("</li>");
        }
    }
    h.push_str("</ul>");
    if lab {
        h.push_str(
            "<p>A laboratory plot can show only the measured error (the filtered sensor signal against the reference):              the paper's numbers compare with our measured values; the claims use the true error.</p>",
        );
    }
}

fn metrics_section(h: &mut String, r: &Inputs) {
    h.push_str("<h2 id=\"metrics\">Metrics</h2>\n<div class=\"scroll\"><table>");
    table_head(h, &["scenario", "controller", "cylinder", "window", "RMS e [mm]", "max |e| [mm]"]);
    h.push_str("<tbody>\n");
    let mm = |v: Option<f64>| v.map_or_else(|| "&ndash;".into(), |x| format!("{x:.4}"));
    for id in SCENARIOS.map(|p| p.id) {
        let Some(run) = r.runs.get(id) else { continue };
        for w in &run.metrics.windows {
            for (i, a) in w.axes.iter().enumerate() {
                let _ = writeln!(
                    h,
                    "<tr><td>{}</td><td>{}</td><td class=\"nowrap\">HSS {}</td><td>{} [{}, {}] s</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                    r.links.file(&format!("{id}/metrics.json"), id),
                    esc(&run.metrics.axes[i].controller),
                    i + 1,
                    esc(&w.name),
                    w.start_s,
                    w.end_s,
                    mm(a.rms_mm),
                    mm(a.max_abs_mm)
                );
            }
        }
    }
    h.push_str("</tbody></table></div>\n");
    let d = r.decimation;
    let rows: Vec<String> = d.rows.iter().map(|(id, (rows, samples))| format!("{id}: {rows} of {samples}")).collect();
    let _ = writeln!(
        h,
        "<p class=\"note\">Metrics, claims and figures are computed from every simulated sample. To keep the output small, \
         each run's <code>trajectory.csv</code> holds every k-th sample, k chosen for {} Hz (rows written of samples simulated: {}). \
         <code>hydroservo run</code> on a scenario's <code>scenario.toml</code> writes every sample.</p>",
        sig(d.rate_hz, 4),
        esc(&rows.join("; "))
    );
}

fn provenance_section(h: &mut String, p: &Provenance) {
    let _ = writeln!(
        h,
        "<section id=\"provenance\"><h2>Provenance</h2>\n<ul><li>hydroservo {}</li><li>source commit: {}</li>\
         <li>run on {}</li><li>command: <code>{}</code></li></ul></section>",
        esc(&p.version),
        p.commit.as_deref().map_or_else(
            || "unknown (no source tree beside the binary)".into(),
            |c| format!("<code>{}</code>", esc(c))
        ),
        esc(&p.date),
        esc(&p.command)
    );
}

const ERRATA: &str = "<h2 id=\"errata\">Errata: where the implementation departs from the paper's printed equations</h2>\n<ol>\n\
<li>Eq. 2: the <i>u</i> &lt; 0 branches of Q<sub>A</sub> and Q<sub>B</sub> are swapped in the paper; for <i>u</i> &lt; 0 chamber A drains to tank (p<sub>A</sub> &minus; p<sub>T</sub>) and chamber B fills from supply (p<sub>S</sub> &minus; p<sub>B</sub>).</li>\n\
<li>Eq. 10 has the wrong sign pattern; Eq. 22's L<sub>f</sub>h = &minus;&beta; A<sub>p</sub> (1/V<sub>A</sub> + 1/V<sub>B</sub>)(A<sub>p</sub> &#x1E8B;<sub>p</sub> + C<sub>L</sub> p<sub>L</sub>) is the correct one.</li>\n\
<li>Eqs. 15&ndash;17: the pressure-linearised loop is third order, M x&#x20DB; + B &#x1E8D; + K = &nu;, so Eq. 17 needs x&#x20DB;<sub>d</sub> (not &#x1E8D;<sub>d</sub>) and B&#x302; &#x1E8D;<sub>p</sub> (not B&#x302; &#x1E8B;<sub>p</sub>); Eq. 18's left side is e&#x20DB; + &hellip;</li>\n\
<li>Eqs. 21 and 30: the companion matrix's last row is [&minus;k<sub>p</sub>, &minus;k<sub>v</sub>, &minus;k<sub>a</sub>] ([&minus;k<sub>p</sub>, &minus;k<sub>v</sub>]) for the state [e, &#x117;, &euml;] ([e, &#x117;]).</li>\n\
<li>Eq. 32: the left side is the rate of &acirc;, not &acirc;; it is implemented in integrated form, &acirc;(t) = &acirc;(0) &minus; &gamma; &int; e w dt &minus; &alpha; e w.</li>\n\
</ol>\n";
