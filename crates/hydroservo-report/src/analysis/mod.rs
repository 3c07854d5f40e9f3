//! The outputs of `analyze`: `analysis.json`, the figures (its `figures` module),
//! `analysis.html` in the report's style (the findings first, then the
//! table across the stroke with a verdict per row, the steps'
//! characteristics, the laws' checks, the sine-dwell, zoomable Bode
//! charts; SVG figures in print), and the summary table.

mod chart;
mod figures;

use std::fmt::Write;
use std::path::Path;

use anyhow::Result;

use hydroservo_study::analyze::Analysis;
use hydroservo_study::staging::Staged;

use crate::format::{esc, sig};
use crate::html::{table_head, toc, with_back_to_top};
use crate::interactive::{self, Source};
use crate::plot::Figure;
use crate::style::STYLE;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite()).map_or_else(|| "-".to_string(), |x| sig(x, digits))
}

/// The summary table printed by `analyze`.
pub fn summary(a: &Analysis) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} operating points, sample rate {} Hz",
        a.scenario,
        a.operating_points.len(),
        a.sample_rate_hz
    );
    let mid = &a.operating_points[0];
    let modes: Vec<String> =
        mid.modes.iter().map(|m| format!("{:.1} Hz (zeta {:.3})", m.natural_frequency_hz, m.damping)).collect();
    let _ = writeln!(s, "coupled hydraulic modes at mid stroke: {}", modes.join(", "));
    // The axis column as wide as the longest name (the file names the axes).
    let w =
        a.operating_points.iter().flat_map(|op| op.axes.iter().map(|ax| ax.axis.len())).chain([6]).max().unwrap_or(6);
    let _ = writeln!(
        s,
        "{:<w$} {:>10} {:>10} {:>10} {:>8} {:>10} {:<10} {:>8} {:>8} {:>10} {:>10}  verdict",
        "axis", "x_p [m]", "M_eq [kg]", "w_h [r/s]", "zeta", "formula", "law", "GM", "GM [dB]", "PM [deg]", "BW [r/s]"
    );
    for op in &a.operating_points {
        for ax in &op.axes {
            let _ = writeln!(
                s,
                "{:<w$} {:>10.4} {:>10.1} {:>10.1} {:>8.4} {:>10.1} {:<10} {:>8} {:>8} {:>10} {:>10}  {}",
                ax.axis,
                ax.position_m,
                ax.equivalent_mass_kg,
                ax.natural_frequency_rad_s,
                ax.damping,
                ax.formula_rad_s,
                ax.controller,
                opt(ax.gain_margin, 4),
                opt(ax.gain_margin_db, 3),
                opt(ax.phase_margin_deg, 3),
                opt(ax.bandwidth_rad_s, 3),
                ax.verdict,
            );
        }
    }
    for c in &a.cross_check {
        let _ = writeln!(
            s,
            "sine-dwell {}: simulation against linearisation within {:.3} dB and {:.2} deg at {} frequencies up to {:.0} rad/s",
            c.axis,
            c.max_error_db,
            c.max_error_deg,
            c.points.len(),
            c.points.last().map_or(0.0, |p| p.frequency_rad_s)
        );
    }
    for d in &a.design_checks {
        for w in &d.warnings {
            let _ = writeln!(s, "warning: {w}");
        }
    }
    for f in &a.findings {
        let _ = writeln!(s, "{}: {}", f.level, f.message);
    }
    s
}

/// Stages `analysis.json`, the figures and `analysis.html` into `dir`.
pub fn stage(staged: &mut Staged, dir: &Path, a: &Analysis) -> Result<()> {
    let json = serde_json::to_string_pretty(a)?;
    staged.write(&dir.join("analysis.json"), format!("{json}\n").as_bytes())?;
    let mut figures: Vec<(String, Figure)> = vec![("modes".into(), figures::modes(a))];
    for k in 0..a.operating_points[0].axes.len() {
        figures.push((format!("bode-{}", k + 1), figures::bode(a, k)));
    }
    let optional = [
        ("stroke", figures::stroke(a)),
        ("poles", figures::poles(a)),
        ("step", figures::step(a)),
        ("dwell", figures::dwell(a)),
    ];
    figures.extend(optional.into_iter().filter_map(|(stem, f)| f.map(|f| (stem.to_string(), f))));
    for (stem, f) in &figures {
        staged.write(&dir.join(format!("{stem}.png")), &f.png()?)?;
        staged.write(&dir.join(format!("{stem}.svg")), f.svg()?.as_bytes())?;
    }
    let stems: Vec<&str> = figures.iter().map(|f| f.0.as_str()).collect();
    staged.write(&dir.join("analysis.html"), html(a, &stems).as_bytes())?;
    Ok(())
}

fn html(a: &Analysis, stems: &[&str]) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>hydroservo analyze: {0}</title><style>{STYLE}</style>\n{1}</head><body>\n<h1 id=\"top\">{0}: the linearised drive</h1>\n",
        esc(&a.scenario),
        interactive::head()
    );
    let _ = writeln!(
        h,
        "<p>Linearised at rest with the valve at its holding command; margins in discrete time at {} Hz with the exact zero-order-hold model. <a href=\"analysis.json\">analysis.json</a> has every number.</p>",
        a.sample_rate_hz
    );
    let intro = h.len();
    h.push_str("<h2 id=\"findings\">Findings</h2>\n");
    if a.findings.is_empty() {
        h.push_str("<p class=\"ok\">No finding: every linear loop is stable with its design margins at every analysed position, and every feedback-linearising law's error poles stay below the coupled modes.</p>\n");
    } else {
        h.push_str("<ul class=\"findings\">\n");
        for f in &a.findings {
            let _ = writeln!(
                h,
                "<li class=\"{0}\"><strong>{0}</strong> ({1}): {2}</li>",
                esc(&f.level),
                esc(&f.axis),
                esc(&f.message)
            );
        }
        h.push_str("</ul>\n");
    }
    h.push_str("<h2 id=\"operating-points\">Operating points</h2>\n<div class=\"scroll\"><table class=\"wide\" id=\"points\">\n");
    table_head(
        &mut h,
        &[
            "axis",
            "x<sub>p</sub> [m]",
            "M<sub>eq</sub> [kg]",
            "&omega;<sub>h</sub> [rad/s]",
            "&zeta;",
            "formula [rad/s]",
            "law",
            "GM",
            "GM [dB]",
            "PM [&deg;]",
            "&omega;<sub>gc</sub> [rad/s]",
            "&omega;<sub>pc</sub> [rad/s]",
            "bandwidth [rad/s]",
            "closed-loop |z|<sub>max</sub>",
            "verdict",
            "coupled modes [rad/s]",
        ],
    );
    h.push_str("<tbody>\n");
    for op in &a.operating_points {
        let modes: Vec<String> = op
            .modes
            .iter()
            .map(|m| format!("{} (&zeta; {})", sig(m.natural_frequency_rad_s, 4), sig(m.damping, 3)))
            .collect();
        for ax in &op.axes {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"verdict\">{}</td><td>{}</td></tr>",
                esc(&ax.axis),
                sig(ax.position_m, 4),
                sig(ax.equivalent_mass_kg, 4),
                sig(ax.natural_frequency_rad_s, 4),
                sig(ax.damping, 3),
                sig(ax.formula_rad_s, 4),
                esc(&ax.controller),
                opt(ax.gain_margin, 4),
                opt(ax.gain_margin_db, 3),
                opt(ax.phase_margin_deg, 3),
                opt(ax.gain_crossover_rad_s, 4),
                opt(ax.phase_crossover_rad_s, 4),
                opt(ax.bandwidth_rad_s, 3),
                opt(ax.closed_loop_spectral_radius, 6),
                esc(&ax.verdict),
                modes.join(", ")
            );
        }
    }
    h.push_str("</tbody></table></div>\n");
    let steps: Vec<_> = a
        .operating_points
        .iter()
        .flat_map(|op| op.axes.iter())
        .filter_map(|ax| ax.step_info.as_ref().map(|i| (ax, i)))
        .collect();
    if !steps.is_empty() {
        h.push_str("<h2 id=\"step-responses\">Step responses</h2>\n<p>The sampled closed loop's unit step from rest, five time constants of its slowest pole long; rise from 10 % to 90 %, settling into 2 %, as python-control's <code>step_info</code> defines them.</p>\n<div class=\"scroll\"><table id=\"steps\">\n");
        table_head(
            &mut h,
            &[
                "axis",
                "x<sub>p</sub> [m]",
                "rise time [s]",
                "settling time [s]",
                "overshoot [%]",
                "peak",
                "steady state",
                "simulated [s]",
            ],
        );
        h.push_str("<tbody>\n");
        for (ax, i) in steps {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                esc(&ax.axis),
                sig(ax.position_m, 4),
                sig(i.rise_time_s, 4),
                sig(i.settling_time_s, 4),
                sig(i.overshoot_percent, 4),
                sig(i.peak, 4),
                sig(i.steady_state, 6),
                sig(i.duration_s, 3)
            );
        }
        h.push_str("</tbody></table></div>\n");
    }
    if !a.design_checks.is_empty() {
        h.push_str("<h2 id=\"laws\">Feedback-linearising laws</h2>\n<div class=\"scroll\"><table>\n");
        table_head(
            &mut h,
            &["axis", "law", "error poles [rad/s]", "slowest mode [rad/s]", "f<sub>s</sub>/10 [rad/s]", "checks"],
        );
        h.push_str("<tbody>\n");
        for d in &a.design_checks {
            let poles: Vec<String> = d
                .poles
                .iter()
                .map(|p| {
                    format!("{} {} {}i", sig(p[0], 4), if p[1] < 0.0 { "&minus;" } else { "+" }, sig(p[1].abs(), 4))
                })
                .collect();
            let checks = if d.warnings.is_empty() {
                "well below both".to_string()
            } else {
                d.warnings.iter().map(|w| esc(w)).collect::<Vec<_>>().join("<br>")
            };
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td></tr>",
                esc(&d.axis),
                esc(&d.controller),
                poles.join(", "),
                sig(d.slowest_mode_rad_s, 4),
                sig(d.tenth_of_sample_rate_rad_s, 4),
                checks
            );
        }
        h.push_str("</tbody></table></div>\n");
    }
    h.push_str("<h2 id=\"dwell\">Check by simulation</h2>\n<p>A sine-dwell on the nonlinear plant at mid stroke (the valve's opening &plusmn; 0.02 about its holding value, the command compensated for any overlap): the piston velocity's fundamental against the linearisation's x<sub>p</sub>'/u, up to and past the slowest mode.</p>\n<ul>\n");
    for c in &a.cross_check {
        let _ = writeln!(
            h,
            "<li>{}: within {} dB and {}&deg; at {} frequencies from {} to {} rad/s</li>",
            esc(&c.axis),
            sig(c.max_error_db, 3),
            sig(c.max_error_deg, 3),
            c.points.len(),
            sig(c.points[0].frequency_rad_s, 3),
            sig(c.points[c.points.len() - 1].frequency_rad_s, 3)
        );
    }
    h.push_str("</ul>\n<h2 id=\"charts\">Interactive Bode charts</h2>\n");
    for k in 0..a.operating_points.first().map_or(0, |p| p.axes.len()) {
        if let Some(c) = chart::bode(a, k) {
            let summary =
                format!("Bode diagram of {}, plant and open loop, mid stroke and worst point", c.panes[0].title);
            h.push_str(&interactive::block(&format!("bode-{}", k + 1), &summary, Source::Inline(&c)));
        }
    }
    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for stem in stems {
        // On screen the PNG, loaded as it nears the viewport; in print the SVG.
        let _ = writeln!(
            h,
            "<figure id=\"fig-{stem}\"><picture class=\"screen\"><img src=\"{stem}.png\" alt=\"{stem}\" loading=\"lazy\" decoding=\"async\"></picture>\
             <img class=\"print\" src=\"{stem}.svg\" alt=\"{stem}\" loading=\"lazy\"><figcaption>{stem} (<a href=\"{stem}.svg\">SVG</a>)</figcaption></figure>"
        );
    }
    let body = with_back_to_top(&h[intro..]);
    let contents = toc(&body);
    h.truncate(intro);
    h.push_str(&contents);
    h.push_str(&body);
    h.push_str("</body></html>\n");
    h
}
