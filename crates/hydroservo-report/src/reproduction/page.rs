//! `report.html`: one page, inline style, no scripts, no network, that
//! reads on a phone, a desktop and paper. Claims with their margins and a
//! zoom of each claim's window; the paper's words beside our runs, figure by
//! figure; parameters, solver and provenance. Figures are PNG files beside
//! the report (with a phone-sized variant and an SVG), or embedded in it
//! with `--single-file`.

use std::fmt::Write;

use hydroservo_study::paper::claims::{Claim, stats_mm};
use hydroservo_study::paper::scenarios::{CLAIM_WINDOWS, LAST_PERIOD, SCENARIOS, SETTLED, claim_windows, window_text};
use hydroservo_study::run::RunOutput;

use super::inputs::{Inputs, THIN_MARGIN};
use super::provenance::Provenance;
use super::verdict::{self, measured};
use super::{beyond, modes, paper_side, params};
use crate::figures::run::{measured_error_mm, stats_of};
use crate::figures::run_chart::run_chart;
use crate::format::{esc, sig, typeset};
use crate::html::{Links, table_head, toc, with_back_to_top};
use crate::interactive::{self, Source};
use crate::style::STYLE;

/// Renders the report.
pub fn render(r: &Inputs) -> String {
    let mut body = String::with_capacity(1 << 16);
    claims_section(&mut body, r);
    ratios(&mut body, r.claims);
    body.push_str(
        "<h2 id=\"evidence\">Each claim's window</h2>\n<p>Each claim drawn as it reads: an RMS claim as the running RMS \
         of the error from its window's start, which ends at the claimed value, against the threshold (with the run \
         that sets a relative threshold); a max |e| claim as the error inside the band it must not leave. In the \
         laboratory the measured error (what the controller saw) is dotted over the true one.</p>\n",
    );
    for cw in CLAIM_WINDOWS {
        if let Some(f) = r.claim_figures.get(cw.id) {
            let back = format!(" In the table: <a href=\"#{}\">claim {}</a>.", verdict::anchor(cw.id), esc(cw.id));
            body.push_str(&r.links.figure_with(f, &back));
        }
    }
    paper_section(&mut body, r);
    beyond::section(&mut body, r);
    modes::section(&mut body, r);
    body.push_str("<h2 id=\"compare\">All controllers</h2>\n");
    for f in r.comparisons {
        body.push_str(&r.links.figure(f));
    }
    metrics_section(&mut body, r);
    body.push_str("<h2 id=\"parameters\">Parameters</h2>\n");
    if let Some(s) = r.scenarios.get("fig3-flsc-sim") {
        params::robot(&mut body, s);
    }
    if let Some(s) = r.scenarios.get("fig4-flsc-lab") {
        params::laboratory(&mut body, s);
    }
    params::solvers(&mut body, r.scenarios);
    params::gains(&mut body, r.scenarios, r.runs, r.links);
    body.push_str(ERRATA);
    provenance_section(&mut body, r.provenance);

    let mut h = String::with_capacity(body.len() + (1 << 16));
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>hydroservo: reproduction of the paper</title><style>{}</style>\n{}</head><body>\n",
        STYLE,
        interactive::head()
    );
    h.push_str("<h1 id=\"top\">Feedback linearisation applied on a hydraulic servo system: reproduction</h1>\n");
    verdict::strip(&mut h, r.claims, r.beyond);
    let _ = writeln!(
        h,
        "<p>Every figure of the paper rerun on the reference robot of <code>docs/model.md</code> by <code>hydroservo reproduce</code>. \
         <b>{} of {} of the paper's claims hold.</b> Each scenario's directory holds its <code>trajectory.csv</code>, \
         <code>metrics.json</code> and the fully resolved <code>scenario.toml</code>, which <code>hydroservo run</code> accepts as is.</p>",
        r.claims.iter().filter(|c| c.pass).count(),
        r.claims.len()
    );
    h.push_str(&toc(&body));
    h.push_str(&with_back_to_top(&body));
    h.push_str("</body></html>\n");
    h
}

fn claims_section(h: &mut String, r: &Inputs) {
    h.push_str("<h2 id=\"claims\">Claims and margins</h2>\n");
    verdict::table(h, r.claims, |g| r.claim_figures.get(g).map(|f| format!("fig-{}", f.stem.replace('/', "-"))));
    let _ = writeln!(
        h,
        "<p>A claim is flagged <span class=\"flag\">thin</span> when its measured value lies within {:.0} % of its threshold, \
         and <span class=\"flag amber\">≈</span> when it holds as model.md specifies it but not as the paper words it. \
         Claim 4a is set by the laboratory's position filter: AFLSC drives the <em>measured</em> (filtered) error to a few \
         hundredths of a millimetre, and the second-order 100 Hz Butterworth filter's group delay, about 2.25 ms, then leaves a \
         true error of that delay times the piston speed, about 0.5 mm at HSS 1's peak speed of 0.24 m/s.</p>",
        100.0 * THIN_MARGIN
    );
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
        if let Some(id) = pf.scenario {
            run_figures_and_chart(h, r, id);
        }
    }
    if let Some(figs) = r.run_figures.get("linear-sim") {
        h.push_str("<h3 id=\"paper-linear\">The linear baseline (the paper's premise, no figure)</h3>\n");
        h.push_str("<blockquote>&ldquo;the linear controllers have to be dimensioned conservatively to ensure stability&rdquo;</blockquote>\n");
        if let Some(run) = r.runs.get("linear-sim") {
            ours(h, r, "linear-sim", run);
        }
        if !figs.is_empty() {
            run_figures_and_chart(h, r, "linear-sim");
        }
    }
}

/// Run `id`'s figures, linked to the claims measured on it, and its
/// interactive chart.
fn run_figures_and_chart(h: &mut String, r: &Inputs, id: &str) {
    let claims: Vec<String> =
        claim_windows(id).map(|cw| format!("<a href=\"#{}\">{}</a>", verdict::anchor(cw.id), esc(cw.id))).collect();
    let back = if claims.is_empty() { String::new() } else { format!(" Claims on this run: {}.", claims.join(", ")) };
    for f in r.run_figures.get(id).into_iter().flatten() {
        h.push_str(&r.links.figure_with(f, &back));
    }
    let (Some(s), Some(run)) = (r.scenarios.get(id), r.runs.get(id)) else { return };
    let summary = format!("{id}, position, error, pressures and command");
    let chart = match r.links {
        Links::Files => interactive::block(id, &summary, Source::File(&format!("{id}/chart.js"))),
        Links::SingleFile(_) => interactive::block(id, &summary, Source::Inline(&run_chart(s, run))),
    };
    h.push_str(&chart);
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
        "<section id=\"provenance\"><h2 id=\"provenance-of\">Provenance</h2>\n<ul><li>hydroservo {}</li><li>source commit: {}</li>\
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
