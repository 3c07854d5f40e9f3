//! The report's "beyond the paper" section: the Kalman estimator and
//! bounded adaptation (model.md section 10), their claims marked as
//! hydroservo's own, the comparison figure, and what they change.

use std::fmt::Write;

use hydroservo_study::paper::Claim;

use super::inputs::Inputs;
use super::verdict;
use crate::format::{esc, sig};
use crate::html::table_head;

/// Writes the section.
pub fn section(h: &mut String, r: &Inputs) {
    h.push_str(
        "<h2 id=\"beyond\">Beyond the paper</h2>\n<p>Not in the paper, and marked <code>beyond_the_paper</code> in \
         <code>claims.json</code>; the paper's claims above are unchanged. The laboratory's 0.5&nbsp;mm in Fig.&nbsp;7 is \
         the 100&nbsp;Hz Butterworth position filter's group delay times the piston speed, not the law: AFLSC drives the \
         <em>measured</em> error to a few hundredths of a millimetre. <code>fig7-aflsc-lab-kalman</code> keeps fig7's \
         laboratory, sensors and gains and replaces the chain by a steady-state Kalman filter of the raw position \
         (constant-acceleration model, q = 300 m²/s⁵) with raw pressures; <code>fig7-aflsc-lab-60s</code> runs it for \
         60&nbsp;s with a &sigma;-modification of 0.2&nbsp;1/s on â₂, whose drift otherwise lets the error grow \
         (0.068 to 0.153&nbsp;mm per period on HSS&nbsp;1 over 60&nbsp;s).</p>\n<div class=\"scroll\"><table>",
    );
    table_head(h, &["claim", "quantity", "measured", "", "threshold", "result"]);
    h.push_str("<tbody>\n");
    for (k, c) in r.beyond.iter().enumerate() {
        let first = k == 0 || verdict::group(&r.beyond[k - 1].id) != verdict::group(&c.id);
        row(h, c, first);
    }
    h.push_str("</tbody></table></div>\n");
    let _ = writeln!(
        h,
        "<p>The comparison of the two chains is the figure <a href=\"#fig-beyond-kalman\">beyond-kalman</a> among the \
         comparison figures.</p>"
    );
}

fn row(h: &mut String, c: &Claim, first: bool) {
    // The verdict strip links each claim's first row.
    let id = if first { format!(" id=\"{}\"", verdict::anchor(verdict::group(&c.id))) } else { String::new() };
    let unit = if c.unit.is_empty() { String::new() } else { format!("&nbsp;{}", esc(&c.unit)) };
    let _ = writeln!(
        h,
        "<tr{id}><td class=\"nowrap\">{}</td><td>{}<br><small><i>{}</i></small></td><td class=\"n\">{}{unit}</td><td>{}</td><td class=\"n\">{}{unit}<br><small>{}</small></td><td class=\"{}\">{}</td></tr>",
        esc(&c.id),
        esc(&c.quantity),
        esc(&c.paper),
        sig(c.measured, 4),
        if c.comparison == "<=" { "&le;" } else { "&ge;" },
        sig(c.threshold, 3),
        esc(&c.threshold_from),
        if c.pass { "pass" } else { "fail" },
        if c.pass { "pass" } else { "FAIL" }
    );
}
