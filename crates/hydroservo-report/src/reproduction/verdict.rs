//! The verdict of each claim, and the two places the report states it: the
//! strip at the top of the page (every claim × cylinder, its result and
//! margin, on the first screen of a phone and a desktop), and the claims
//! table (result and margin next to the claim, the paper's words once per
//! claim, one card per claim on a phone).
//!
//! A claim's standing, from its measured value m and threshold T:
//!
//! ```text
//! fails      m > T (claim "≤") or m < T (claim "≥")
//! thin       holds, with m within THIN_MARGIN of T
//! deviates   holds as model.md specifies it, but the paper's own words
//!            do not (claim 3: "approximately an order of magnitude" is
//!            read as a ratio within half a decade of 10×, 3.2× to 32×)
//! holds      otherwise
//! ```

use std::fmt::Write;

use hydroservo_study::paper::Claim;

use super::inputs::THIN_MARGIN;
use crate::format::{esc, sig, typeset};
use crate::html::table_head;

/// Where a claim stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standing {
    /// Holds with margin.
    Holds,
    /// Holds within [`THIN_MARGIN`] of its threshold.
    Thin,
    /// Holds as specified, but not as the paper words it.
    Deviates,
    /// Does not hold.
    Fails,
}

impl Standing {
    /// CSS class of its cells.
    fn class(self) -> &'static str {
        match self {
            Standing::Holds => "pass",
            Standing::Thin => "thin",
            Standing::Deviates => "amber",
            Standing::Fails => "fail",
        }
    }

    /// Its mark and word.
    fn word(self) -> &'static str {
        match self {
            Standing::Holds => "✓ holds",
            Standing::Thin => "! thin",
            Standing::Deviates => "≈ holds, deviates from the paper",
            Standing::Fails => "✗ FAILS",
        }
    }
}

/// A claim's verdict: its standing, its margin in words, and why it
/// deviates from the paper where it does.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Where it stands.
    pub standing: Standing,
    /// `2.5× below`, `1.0 % to spare`, `misses by 12 %`.
    pub margin: String,
    /// Why a claim that holds deviates from the paper's words.
    pub deviation: Option<String>,
}

/// The measured value of claim `id`.
pub fn measured(claims: &[Claim], id: &str) -> Option<f64> {
    claims.iter().find(|c| c.id == id).map(|c| c.measured)
}

/// Claim 3's ratio (FLSC in the laboratory over FLSC in simulation) against
/// the paper's "approximately an order of magnitude".
fn deviation(c: &Claim, claims: &[Claim]) -> Option<String> {
    let axis = c.id.strip_prefix("3-")?;
    let ratio = c.measured / measured(claims, &format!("2-{axis}"))?;
    let decades = ratio.log10();
    ((decades - 1.0).abs() > 0.5).then(|| {
        format!(
            "holds as specified (at least 5×), but {}× is {:.1} orders of magnitude, not the paper's \
             “approximately an order of magnitude”",
            sig(ratio, 3),
            decades
        )
    })
}

/// The verdict of claim `c`; `claims` holds the claims it is compared with.
pub fn verdict(c: &Claim, claims: &[Claim]) -> Verdict {
    let ratio = c.measured / c.threshold;
    let le = c.comparison == "<=";
    // How far the measured value is from failing, as a fraction of the threshold.
    let spare = if le { 1.0 - ratio } else { ratio - 1.0 };
    let margin = if !c.pass {
        format!("misses by {:.1} %", 100.0 * -spare)
    } else if spare < THIN_MARGIN {
        format!("{:.1} % {}", 100.0 * spare, if le { "to spare" } else { "above" })
    } else if le {
        format!("{}× below", sig(1.0 / ratio, 2))
    } else {
        format!("{}× above", sig(ratio, 2))
    };
    let deviation = if c.pass { deviation(c, claims) } else { None };
    let standing = match (c.pass, spare < THIN_MARGIN, &deviation) {
        (false, _, _) => Standing::Fails,
        (true, true, _) => Standing::Thin,
        (true, false, Some(_)) => Standing::Deviates,
        (true, false, None) => Standing::Holds,
    };
    Verdict { standing, margin, deviation }
}

/// The claim's id without its cylinder: `4a` of `4a-hss1`.
pub fn group(id: &str) -> &str {
    id.split_once('-').map_or(id, |(g, _)| g)
}

/// Anchor of claim group `g`'s first row in the claims table.
pub fn anchor(g: &str) -> String {
    format!("claim-{g}")
}

/// Claims grouped by id without the cylinder, in order.
fn groups(claims: &[Claim]) -> Vec<(&str, Vec<&Claim>)> {
    let mut out: Vec<(&str, Vec<&Claim>)> = Vec::new();
    for c in claims {
        match out.last_mut() {
            Some((g, v)) if *g == group(&c.id) => v.push(c),
            _ => out.push((group(&c.id), vec![c])),
        }
    }
    out
}

/// The strip: one row per claim, one cell per cylinder.
pub fn strip(h: &mut String, paper: &[Claim], beyond: &[Claim]) {
    let all: Vec<Claim> = paper.iter().chain(beyond).cloned().collect();
    let holding = all.iter().filter(|c| c.pass).count();
    let _ = write!(
        h,
        "<div id=\"verdict\"><p class=\"verdict-head\"><b>{holding} of {} claims hold</b> \
         <span class=\"note\">(✓ holds, ! thin, ≈ holds but deviates from the paper, ✗ fails; B: beyond the paper)</span></p>\
         <div class=\"scroll\"><table class=\"verdict\">",
        all.len()
    );
    table_head(h, &["claim", "HSS 1", "HSS 2"]);
    h.push_str("<tbody>\n");
    for (g, cs) in groups(&all) {
        let _ = write!(h, "<tr><th scope=\"row\"><a href=\"#{}\">{}</a></th>", anchor(g), esc(g));
        for axis in ["hss1", "hss2"] {
            match cs.iter().find(|c| c.axis == axis) {
                Some(c) => {
                    let v = verdict(c, &all);
                    let mark = v.standing.word().split(' ').next().unwrap_or("");
                    let _ = write!(
                        h,
                        "<td class=\"{}\" title=\"{}\">{mark} {}</td>",
                        v.standing.class(),
                        esc(v.deviation.as_deref().unwrap_or(v.standing.word())),
                        esc(&v.margin)
                    );
                }
                None => h.push_str("<td>&ndash;</td>"),
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</tbody></table></div></div>\n");
}

/// The claims table: result and margin after the claim, the paper's words
/// once per claim.
pub fn table(h: &mut String, claims: &[Claim], figure_of: impl Fn(&str) -> Option<String>) {
    h.push_str("<div class=\"scroll\"><table class=\"claims\">");
    table_head(
        h,
        &[
            "claim",
            "result",
            "margin",
            "measured [mm]",
            "",
            "threshold [mm]",
            "measured / threshold",
            "quantity",
            "the paper",
        ],
    );
    h.push_str("<tbody>\n");
    for (g, cs) in groups(claims) {
        for (k, c) in cs.iter().enumerate() {
            let v = verdict(c, claims);
            let first = k == 0;
            let id = if first { format!(" id=\"{}\"", anchor(g)) } else { String::new() };
            let claim_cell = match figure_of(g).filter(|_| first) {
                Some(fig) => format!("{} <small>(<a href=\"#{}\">figure</a>)</small>", esc(&c.id), esc(&fig)),
                None => esc(&c.id),
            };
            let result = match &v.deviation {
                Some(d) => format!("{}<br><small>{}</small>", v.standing.word(), esc(d)),
                None => v.standing.word().to_string(),
            };
            // A fixed threshold is its own explanation.
            let from = if c.threshold_from.ends_with(" mm") && c.threshold_from.len() < 12 {
                String::new()
            } else {
                format!("<br><small>{}</small>", esc(&typeset(&c.threshold_from)))
            };
            let _ = write!(
                h,
                "<tr{id}{row}><td class=\"nowrap\" data-label=\"claim\">{claim_cell}</td>\
                 <td class=\"{cls}\" data-label=\"result\">{result}</td><td data-label=\"margin\">{margin}</td>\
                 <td class=\"n\" data-label=\"measured [mm]\">{m:.4}</td><td data-label=\"must be\">{rel}</td>\
                 <td class=\"n\" data-label=\"threshold [mm]\">{t:.4}{from}</td>\
                 <td class=\"n\" data-label=\"measured / threshold\">{ratio}</td><td data-label=\"quantity\">{q}</td>",
                cls = v.standing.class(),
                // Rows that hold with a reservation are shaded whole.
                row = match v.standing {
                    Standing::Thin | Standing::Deviates => format!(" class=\"{}\"", v.standing.class()),
                    Standing::Holds | Standing::Fails => String::new(),
                },
                margin = esc(&v.margin),
                m = c.measured,
                rel = if c.comparison == "<=" { "≤" } else { "≥" },
                t = c.threshold,
                ratio = sig(c.measured / c.threshold, 3),
                q = esc(&typeset(&c.quantity)),
            );
            if first {
                let _ = write!(
                    h,
                    "<td class=\"quote\" rowspan=\"{}\" data-label=\"the paper\"><i>&ldquo;{}&rdquo;</i></td>",
                    cs.len(),
                    esc(&c.paper)
                );
            }
            h.push_str("</tr>\n");
        }
    }
    h.push_str("</tbody></table></div>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(id: &str, measured: f64, comparison: &str, threshold: f64) -> Claim {
        let pass = if comparison == "<=" { measured <= threshold } else { measured >= threshold };
        Claim {
            id: id.into(),
            claim: 0,
            axis: id.split_once('-').map(|(_, a)| a.to_string()).unwrap_or_default(),
            paper: String::new(),
            quantity: String::new(),
            measured,
            comparison: comparison.into(),
            threshold,
            threshold_from: String::new(),
            unit: "mm".into(),
            pass,
            beyond_the_paper: false,
        }
    }

    #[test]
    fn standings_and_margins_by_hand() {
        let v = verdict(&claim("1a-hss1", 0.004, "<=", 0.01), &[]);
        assert_eq!((v.standing, v.margin.as_str()), (Standing::Holds, "2.5× below"));
        let v = verdict(&claim("4a-hss1", 0.495, "<=", 0.5), &[]);
        assert_eq!((v.standing, v.margin.as_str()), (Standing::Thin, "1.0 % to spare"));
        let v = verdict(&claim("4a-hss1", 0.56, "<=", 0.5), &[]);
        assert_eq!((v.standing, v.margin.as_str()), (Standing::Fails, "misses by 12.0 %"));
        let v = verdict(&claim("6-hss1", 2.0, ">=", 0.5), &[]);
        assert_eq!((v.standing, v.margin.as_str()), (Standing::Holds, "4× above"));
    }

    #[test]
    fn claim_3_deviates_beyond_half_a_decade_of_ten() {
        let sim = claim("2-hss1", 0.05, "<=", 0.2);
        // 366× is 2.6 decades: holds as specified, deviates from the paper.
        let far = claim("3-hss1", 18.3, ">=", 0.25);
        let v = verdict(&far, &[sim.clone(), far.clone()]);
        assert_eq!(v.standing, Standing::Deviates);
        assert!(v.deviation.unwrap().contains("366×"));
        // 10× is what the paper says.
        let near = claim("3-hss1", 0.5, ">=", 0.25);
        assert_eq!(verdict(&near, &[sim, near.clone()]).standing, Standing::Holds);
    }

    #[test]
    fn rows_group_by_claim_with_the_quote_once() {
        let claims = [claim("1a-hss1", 0.004, "<=", 0.01), claim("1a-hss2", 0.006, "<=", 0.01)];
        let mut h = String::new();
        table(&mut h, &claims, |_| None);
        assert_eq!(h.matches("rowspan=\"2\"").count(), 1);
        assert_eq!(h.matches("id=\"claim-1a\"").count(), 1);
        let mut s = String::new();
        strip(&mut s, &claims, &[]);
        assert!(s.contains("2 of 2 claims hold") && s.matches("class=\"pass\"").count() == 2, "{s}");
    }
}
