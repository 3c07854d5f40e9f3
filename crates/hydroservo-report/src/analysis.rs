//! The outputs of `analyze`: `analysis.json`, the figures (modes across the
//! stroke, Bode of plant and open loop with the margins marked, the
//! closed-loop step), `analysis.html` in the report's style, and the
//! summary table.

use std::fmt::Write;
use std::path::Path;

use anyhow::Result;

use hydroservo_study::analyze::Analysis;
use hydroservo_study::staging::Staged;

use crate::format::{esc, sig};
use crate::html::table_head;
use crate::plot::{COLORS, Dash, Figure, Level, Line, Panel};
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
        "{:<w$} {:>10} {:>10} {:>10} {:>8} {:>10} {:<10} {:>8} {:>8} {:>10} {:>10}",
        "axis", "x_p [m]", "M_eq [kg]", "w_h [r/s]", "zeta", "formula", "law", "GM", "GM [dB]", "PM [deg]", "BW [r/s]"
    );
    for op in &a.operating_points {
        for ax in &op.axes {
            let _ = writeln!(
                s,
                "{:<w$} {:>10.4} {:>10.1} {:>10.1} {:>8.4} {:>10.1} {:<10} {:>8} {:>8} {:>10} {:>10}",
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
            );
        }
    }
    for c in &a.cross_check {
        let _ = writeln!(
            s,
            "sine-dwell {}: simulation against linearisation within {:.3} dB and {:.2} deg at 8 frequencies",
            c.axis, c.max_error_db, c.max_error_deg
        );
    }
    for d in &a.design_checks {
        for w in &d.warnings {
            let _ = writeln!(s, "warning: {w}");
        }
    }
    s
}

/// Natural frequency and damping across the stroke, coupled and per axis.
fn modes_figure(a: &Analysis) -> Figure {
    let x: Vec<f64> = a.operating_points[1..].iter().map(|op| op.positions_m[0]).collect();
    let axes = a.operating_points[0].axes.len();
    let per_axis = |f: &dyn Fn(&hydroservo_study::analyze::AxisInfo) -> f64, k: usize| -> Vec<f64> {
        a.operating_points[1..].iter().map(|op| f(&op.axes[k])).collect()
    };
    let mut freq = Vec::new();
    let mut damp = Vec::new();
    let mut dashes = Vec::new();
    for k in 0..axes {
        let name = &a.operating_points[0].axes[k].axis;
        freq.push(Line::new(
            format!("{name}, other axes locked"),
            x.clone(),
            per_axis(&|ax| ax.natural_frequency_rad_s, k),
            COLORS[k % COLORS.len()],
            2,
        ));
        freq.push(Line::new(
            format!("{name}, textbook formula"),
            x.clone(),
            per_axis(&|ax| ax.formula_rad_s, k),
            COLORS[k % COLORS.len()],
            1,
        ));
        damp.push(Line::new(name.to_string(), x.clone(), per_axis(&|ax| ax.damping, k), COLORS[k % COLORS.len()], 2));
        dashes.extend([Dash::Solid, Dash::nth(1)]);
    }
    let modes = a.operating_points[1..].first().map_or(0, |op| op.modes.len());
    for m in 0..modes {
        let y: Vec<f64> = a.operating_points[1..]
            .iter()
            .map(|op| op.modes.get(m).map_or(f64::NAN, |x| x.natural_frequency_rad_s))
            .collect();
        freq.push(Line::new(format!("coupled mode {}", m + 1), x.clone(), y, COLORS[(axes + m) % COLORS.len()], 2));
        dashes.push(Dash::nth(2));
    }
    Figure {
        title: format!("{}: hydraulic modes across the stroke", a.scenario),
        x_label: format!(
            "x_p of {} [m] (all axes at the same fraction of their stroke)",
            a.operating_points[0].axes[0].axis
        ),
        panels: vec![
            Panel { y_label: "natural frequency [rad/s]".into(), lines: freq, dashes, ..Default::default() },
            Panel { y_label: "damping ratio [-]".into(), lines: damp, ..Default::default() },
        ],
    }
}

/// Bode of the plant and the open loop of each axis at mid stroke, on a
/// log10 frequency axis, with the crossovers marked.
fn bode_figure(a: &Analysis) -> Figure {
    let mut panels = Vec::new();
    for (k, b) in a.bode.iter().enumerate() {
        let lw: Vec<f64> = b.frequency_rad_s.iter().map(|w| w.log10()).collect();
        let ax = &a.operating_points[0].axes[k];
        let mut mag =
            vec![Line::new(format!("{}: plant x_p / u", b.axis), lw.clone(), b.plant_db.clone(), COLORS[0], 2)];
        let mut phase = vec![Line::new(format!("{}: plant", b.axis), lw.clone(), b.plant_deg.clone(), COLORS[0], 2)];
        if !b.loop_db.is_empty() {
            mag.push(Line::new(
                format!("open loop with {}", ax.controller),
                lw.clone(),
                b.loop_db.clone(),
                COLORS[1],
                2,
            ));
            phase.push(Line::new("open loop", lw.clone(), b.loop_deg.clone(), COLORS[1], 2));
        }
        let mut marks = Vec::new();
        if let Some(w) = ax.gain_crossover_rad_s {
            marks.push((w.log10(), format!("PM {} deg", opt(ax.phase_margin_deg, 3))));
        }
        if let Some(w) = ax.phase_crossover_rad_s {
            marks.push((w.log10(), format!("GM {} ({} dB)", opt(ax.gain_margin, 3), opt(ax.gain_margin_db, 3))));
        }
        let zero_db = Level { y: 0.0, label: "0 dB".into(), color: COLORS[7], dash: Dash::nth(1) };
        let minus_180 = Level { y: -180.0, label: "-180 deg".into(), color: COLORS[7], dash: Dash::nth(1) };
        panels.push(Panel {
            y_label: format!("|.| {} [dB]", b.axis),
            lines: mag,
            marks: marks.clone(),
            levels: vec![zero_db],
            ..Default::default()
        });
        panels.push(Panel {
            y_label: format!("phase {} [deg]", b.axis),
            lines: phase,
            marks,
            levels: vec![minus_180],
            ..Default::default()
        });
    }
    Figure {
        title: format!("{}: frequency responses at mid stroke, zero-order hold included", a.scenario),
        x_label: "log10 of frequency [rad/s]".into(),
        panels,
    }
}

/// Closed-loop responses to a unit step, for the axes with a linear law.
fn step_figure(a: &Analysis) -> Option<Figure> {
    let lines: Vec<Line> = a
        .bode
        .iter()
        .enumerate()
        .filter(|(_, b)| !b.step.is_empty())
        .map(|(k, b)| {
            Line::new(
                format!("{} with {}", b.axis, a.operating_points[0].axes[k].controller),
                b.step.iter().map(|p| p.0).collect(),
                b.step.iter().map(|p| p.1).collect(),
                COLORS[k % COLORS.len()],
                2,
            )
        })
        .collect();
    (!lines.is_empty()).then(|| Figure {
        title: format!("{}: closed-loop position for a unit reference step (linearised, at mid stroke)", a.scenario),
        x_label: "t [s]".into(),
        panels: vec![Panel { y_label: "x_p / step [-]".into(), lines, ..Default::default() }],
    })
}

/// Stages `analysis.json`, the figures and `analysis.html` into `dir`.
pub fn stage(staged: &mut Staged, dir: &Path, a: &Analysis) -> Result<()> {
    let json = serde_json::to_string_pretty(a)?;
    staged.write(&dir.join("analysis.json"), format!("{json}\n").as_bytes())?;
    let mut figures = vec![("modes", modes_figure(a)), ("bode", bode_figure(a))];
    if let Some(f) = step_figure(a) {
        figures.push(("step", f));
    }
    for (stem, f) in &figures {
        staged.write(&dir.join(format!("{stem}.png")), &f.png()?)?;
        staged.write(&dir.join(format!("{stem}.svg")), f.svg()?.as_bytes())?;
    }
    staged.write(&dir.join("analysis.html"), html(a, &figures.iter().map(|f| f.0).collect::<Vec<_>>()).as_bytes())?;
    Ok(())
}

fn html(a: &Analysis, stems: &[&str]) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>hydroservo analyze: {0}</title><style>{STYLE}</style></head><body>\n<h1>{0}: the linearised drive</h1>\n",
        esc(&a.scenario)
    );
    let _ = writeln!(
        h,
        "<p>Linearised at rest with the valve at its holding command; margins in discrete time at {} Hz with the exact zero-order-hold model. <a href=\"analysis.json\">analysis.json</a> has every number.</p>",
        a.sample_rate_hz
    );
    h.push_str("<h2>Operating points</h2>\n<div class=\"scroll\"><table class=\"wide\">\n");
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
            "coupled modes [Hz]",
        ],
    );
    h.push_str("<tbody>\n");
    for op in &a.operating_points {
        let modes: Vec<String> = op
            .modes
            .iter()
            .map(|m| format!("{} (&zeta; {})", sig(m.natural_frequency_hz, 4), sig(m.damping, 3)))
            .collect();
        for ax in &op.axes {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td></tr>",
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
                modes.join(", ")
            );
        }
    }
    h.push_str("</tbody></table></div>\n");
    if !a.design_checks.is_empty() {
        h.push_str("<h2>Feedback-linearising laws</h2>\n<div class=\"scroll\"><table>\n");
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
    h.push_str("<h2>Check by simulation</h2>\n<p>A sine-dwell on the nonlinear plant at mid stroke (the valve's command &plusmn; 0.02 about its holding value): the piston velocity's fundamental against the linearisation's x<sub>p</sub>'/u.</p>\n<ul>\n");
    for c in &a.cross_check {
        let _ = writeln!(
            h,
            "<li>{}: within {} dB and {}&deg; at 8 frequencies from {} to {} rad/s</li>",
            esc(&c.axis),
            sig(c.max_error_db, 3),
            sig(c.max_error_deg, 3),
            sig(c.points[0].frequency_rad_s, 3),
            sig(c.points[c.points.len() - 1].frequency_rad_s, 3)
        );
    }
    h.push_str("</ul>\n<h2>Figures</h2>\n");
    for stem in stems {
        let _ = writeln!(
            h,
            "<figure><img src=\"{stem}.png\" alt=\"{stem}\"><figcaption><a href=\"{stem}.svg\">SVG</a></figcaption></figure>"
        );
    }
    h.push_str("</body></html>\n");
    h
}
