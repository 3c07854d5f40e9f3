//! The figures of `analyze`, one unit (rad/s) across them and the tables:
//!
//! - `modes`: natural frequency and damping across the stroke;
//! - `bode-<axis>`: plant and open loop on a logarithmic frequency axis,
//!   the family across the stroke thin and the worst case bold, its
//!   margins marked as MATLAB's `margin()` marks them (value and frequency);
//! - `stroke`: gain and phase margin and bandwidth against position, the
//!   design values drawn;
//! - `poles`: the closed loop's poles across the stroke (continuous
//!   equivalents `ln z / T`), and the error poles of a feedback-linearising
//!   law against the slowest coupled mode;
//! - `step`: the closed loop's unit step at mid stroke and at the worst
//!   point, five time constants long;
//! - `dwell`: the sine-dwell on the nonlinear plant against the
//!   linearisation, up to and past the resonance.

use hydroservo_study::analyze::{Analysis, AxisInfo, Bode};

use crate::format::sig;
use crate::plot::{COLORS, Dash, Figure, Level, Line, Panel};

/// Light grey for the family across the stroke.
const FAMILY: plotters::style::RGBColor = plotters::style::RGBColor(175, 175, 175);

fn positions(a: &Analysis) -> Vec<f64> {
    a.operating_points[1..].iter().map(|op| op.positions_m[0]).collect()
}

fn per_axis(a: &Analysis, k: usize, f: &dyn Fn(&AxisInfo) -> f64) -> Vec<f64> {
    a.operating_points[1..].iter().map(|op| f(&op.axes[k])).collect()
}

fn axes(a: &Analysis) -> usize {
    a.operating_points[0].axes.len()
}

fn x_label(a: &Analysis) -> String {
    format!("x_p of {} [m] (all axes at the same fraction of their stroke)", a.operating_points[0].axes[0].axis)
}

/// Natural frequency and damping across the stroke, coupled and per axis.
pub fn modes(a: &Analysis) -> Figure {
    let x = positions(a);
    let (mut freq, mut damp, mut dashes) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..axes(a) {
        let name = &a.operating_points[0].axes[k].axis;
        let c = COLORS[k % COLORS.len()];
        freq.push(Line::new(
            format!("{name}, other axes locked"),
            x.clone(),
            per_axis(a, k, &|ax| ax.natural_frequency_rad_s),
            c,
            2,
        ));
        freq.push(Line::new(
            format!("{name}, textbook formula"),
            x.clone(),
            per_axis(a, k, &|ax| ax.formula_rad_s),
            c,
            1,
        ));
        damp.push(Line::new(name.to_string(), x.clone(), per_axis(a, k, &|ax| ax.damping), c, 2));
        dashes.extend([Dash::Solid, Dash::nth(1)]);
    }
    let modes = a.operating_points[1..].first().map_or(0, |op| op.modes.len());
    for m in 0..modes {
        let y = a.operating_points[1..]
            .iter()
            .map(|op| op.modes.get(m).map_or(f64::NAN, |x| x.natural_frequency_rad_s))
            .collect();
        freq.push(Line::new(format!("coupled mode {}", m + 1), x.clone(), y, COLORS[(axes(a) + m) % COLORS.len()], 2));
        dashes.push(Dash::nth(2));
    }
    Figure {
        title: format!("{}: hydraulic modes across the stroke", a.scenario),
        x_label: x_label(a),
        panels: vec![
            Panel { y_label: "natural frequency [rad/s]".into(), lines: freq, dashes, ..Default::default() },
            Panel { y_label: "damping ratio [-]".into(), lines: damp, ..Default::default() },
        ],
    }
}

/// The margins' marks of one axis at one point, as `margin()` labels them.
pub fn margin_marks(ax: &AxisInfo) -> Vec<(f64, String)> {
    let mut marks = Vec::new();
    if let (Some(w), Some(pm)) = (ax.gain_crossover_rad_s, ax.phase_margin_deg) {
        marks.push((w.log10(), format!("PM {} deg at {} rad/s", sig(pm, 3), sig(w, 4))));
    }
    if let (Some(w), Some(gm)) = (ax.phase_crossover_rad_s, ax.gain_margin_db) {
        marks.push((w.log10(), format!("GM {} dB at {} rad/s", sig(gm, 3), sig(w, 4))));
    }
    marks
}

/// Bode of axis `k`: the family across the stroke thin, the worst point bold.
pub fn bode(a: &Analysis, k: usize) -> Figure {
    let family: Vec<&Bode> = a.bode.iter().filter(|b| b.axis_index == k && b.point > 0).collect();
    let worst = a.worst_points.get(k).copied().flatten().unwrap_or(0);
    let bold = a.bode.iter().find(|b| b.axis_index == k && b.point == worst).expect("every point has its Bode data");
    let ax = &a.operating_points[worst].axes[k];
    let lw = |b: &Bode| b.frequency_rad_s.iter().map(|w| w.log10()).collect::<Vec<_>>();
    let has_loop = !bold.loop_db.is_empty();
    let (mut mag, mut phase, mut dashes) = (Vec::new(), Vec::new(), Vec::new());
    for (n, b) in family.iter().enumerate() {
        let label = if n == 0 { "across the stroke".to_string() } else { String::new() };
        let (db, deg) = if has_loop { (&b.loop_db, &b.loop_deg) } else { (&b.plant_db, &b.plant_deg) };
        mag.push(Line::new(label.clone(), lw(b), db.clone(), FAMILY, 1));
        phase.push(Line::new(label, lw(b), deg.clone(), FAMILY, 1));
        dashes.push(Dash::Solid);
    }
    let at = format!("x_p = {} m", sig(bold.position_m, 4));
    mag.push(Line::new(format!("plant x_p / u at {at}"), lw(bold), bold.plant_db.clone(), COLORS[0], 2));
    phase.push(Line::new("plant", lw(bold), bold.plant_deg.clone(), COLORS[0], 2));
    dashes.push(if has_loop { Dash::Dashed } else { Dash::Solid });
    if has_loop {
        let which = if worst == 0 { "mid stroke" } else { "worst point" };
        mag.push(Line::new(
            format!("open loop with {} at {at} ({which})", ax.controller),
            lw(bold),
            bold.loop_db.clone(),
            COLORS[1],
            3,
        ));
        phase.push(Line::new("open loop", lw(bold), bold.loop_deg.clone(), COLORS[1], 3));
        dashes.push(Dash::Solid);
    }
    let marks = margin_marks(ax);
    let zero_db = Level { y: 0.0, label: "0 dB".into(), color: COLORS[7], dash: Dash::nth(1) };
    // The -180 deg line (of the unwrapped phase) nearest the phase at the
    // phase crossover, or at the top of the grid without one.
    let phases = if has_loop { &bold.loop_deg } else { &bold.plant_deg };
    let at_w = ax.phase_crossover_rad_s.unwrap_or(f64::INFINITY);
    let k = bold.frequency_rad_s.partition_point(|w| *w < at_w).min(phases.len().saturating_sub(1));
    let phase_ref = phases.get(k).copied().filter(|p| p.is_finite()).unwrap_or(-180.0);
    let minus_180 = -180.0 + 360.0 * ((phase_ref + 180.0) / 360.0).round();
    let minus_180 = Level { y: minus_180, label: "-180 deg".into(), color: COLORS[7], dash: Dash::nth(1) };
    Figure {
        title: format!(
            "{}: {} frequency response, zero-order hold at {} Hz included",
            a.scenario,
            ax.axis,
            sig(a.sample_rate_hz, 4)
        ),
        x_label: "frequency [rad/s] (log scale)".into(),
        panels: vec![
            Panel {
                y_label: "magnitude [dB]".into(),
                lines: mag,
                dashes: dashes.clone(),
                marks: marks.clone(),
                levels: vec![zero_db],
                decade_x: true,
                ..Default::default()
            },
            Panel {
                y_label: "phase [deg]".into(),
                lines: phase,
                dashes,
                marks,
                levels: vec![minus_180],
                decade_x: true,
                ..Default::default()
            },
        ],
    }
}

/// Margins and bandwidth against position, with the design values.
pub fn stroke(a: &Analysis) -> Option<Figure> {
    let x = positions(a);
    let linear: Vec<usize> = (0..axes(a)).filter(|&k| a.operating_points[0].axes[k].gain_margin.is_some()).collect();
    if linear.is_empty() {
        return None;
    }
    let (mut gm, mut pm, mut bw, mut levels_gm) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for &k in &linear {
        let ax0 = &a.operating_points[0].axes[k];
        let c = COLORS[k % COLORS.len()];
        gm.push(Line::new(
            ax0.axis.clone(),
            x.clone(),
            per_axis(a, k, &|ax| ax.gain_margin_db.unwrap_or(f64::NAN)),
            c,
            2,
        ));
        pm.push(Line::new(
            ax0.axis.clone(),
            x.clone(),
            per_axis(a, k, &|ax| ax.phase_margin_deg.unwrap_or(f64::NAN)),
            c,
            2,
        ));
        bw.push(Line::new(
            ax0.axis.clone(),
            x.clone(),
            per_axis(a, k, &|ax| ax.bandwidth_rad_s.unwrap_or(f64::NAN)),
            c,
            2,
        ));
        if let Some(d) = ax0.design_gain_margin {
            levels_gm.push(Level {
                y: 20.0 * d.log10(),
                label: format!("design {} dB ({})", sig(20.0 * d.log10(), 3), ax0.axis),
                color: c,
                dash: Dash::Dashed,
            });
        }
    }
    levels_gm.push(Level { y: 0.0, label: "0 dB: unstable below".into(), color: COLORS[3], dash: Dash::Dotted });
    let pm_design = a.operating_points[0].axes[linear[0]].design_phase_margin_deg.unwrap_or(45.0);
    Some(Figure {
        title: format!("{}: margins and bandwidth across the stroke (sampled loops)", a.scenario),
        x_label: x_label(a),
        panels: vec![
            Panel { y_label: "gain margin [dB]".into(), lines: gm, levels: levels_gm, ..Default::default() },
            Panel {
                y_label: "phase margin [deg]".into(),
                lines: pm,
                levels: vec![Level {
                    y: pm_design,
                    label: format!("design {} deg", sig(pm_design, 3)),
                    color: COLORS[7],
                    dash: Dash::Dashed,
                }],
                ..Default::default()
            },
            Panel { y_label: "bandwidth [rad/s]".into(), lines: bw, ..Default::default() },
        ],
    })
}

/// Closed-loop poles across the stroke as `ln z / T` (real part against
/// imaginary), and the error poles against the slowest coupled mode.
pub fn poles(a: &Analysis) -> Option<Figure> {
    let t = 1.0 / a.sample_rate_hz;
    let mut panels = Vec::new();
    for k in 0..axes(a) {
        let ax0 = &a.operating_points[0].axes[k];
        if ax0.gain_margin.is_some() {
            // Each pole's path across the stroke, ordered by frequency at each point.
            let sets: Vec<Vec<(f64, f64)>> = a.operating_points[1..]
                .iter()
                .map(|op| {
                    let mut s: Vec<(f64, f64)> = op.axes[k]
                        .closed_loop_poles_z
                        .iter()
                        .filter(|z| z[0].hypot(z[1]) > 1e-9)
                        .map(|z| {
                            let c = hydroservo::nalgebra::Complex::new(z[0], z[1]).ln() / t;
                            (c.re, c.im)
                        })
                        .collect();
                    s.sort_by(|p, q| p.1.total_cmp(&q.1).then(p.0.total_cmp(&q.0)));
                    s
                })
                .collect();
            let n = sets.iter().map(Vec::len).min().unwrap_or(0);
            let c = COLORS[k % COLORS.len()];
            let mut lines = Vec::new();
            for j in 0..n {
                let label = if j == 0 {
                    format!("{}: closed-loop poles (+), paths from 5 % to 95 % of the stroke", ax0.axis)
                } else {
                    String::new()
                };
                lines.push(Line::new(
                    label,
                    sets.iter().map(|s| s[j].0).collect(),
                    sets.iter().map(|s| s[j].1).collect(),
                    c,
                    1,
                ));
            }
            // A cross at every pole, sized from the spread of them all.
            let all: Vec<(f64, f64)> = sets.iter().flatten().copied().collect();
            let span = |f: &dyn Fn(&(f64, f64)) -> f64| {
                let (lo, hi) =
                    all.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
                (hi.max(0.0) - lo.min(0.0)).max(1e-9)
            };
            let (dx, dy) = (0.008 * span(&|p| p.0), 0.02 * span(&|p| p.1));
            for &(re, im) in &all {
                lines.push(Line::new("", vec![re - dx, re + dx], vec![im, im], c, 2));
                lines.push(Line::new("", vec![re, re], vec![im - dy, im + dy], c, 2));
            }
            let hi = sets.iter().flatten().map(|p| p.1).fold(1.0, f64::max);
            lines.push(Line::new("stability boundary (Re = 0)", vec![0.0, 0.0], vec![0.0, hi], COLORS[3], 1));
            panels.push(Panel { y_label: format!("Im [rad/s] ({})", ax0.axis), lines, ..Default::default() });
        }
    }
    if !panels.is_empty() {
        return Some(Figure {
            title: format!("{}: closed-loop poles across the stroke, as ln z / T", a.scenario),
            x_label: "Re [1/s] (stable left of 0)".into(),
            panels,
        });
    }
    // Feedback-linearising laws: the error poles against the coupled modes.
    let x = positions(a);
    let mut lines = Vec::new();
    for k in 0..axes(a) {
        let ax0 = &a.operating_points[0].axes[k];
        if let Some(p) = ax0.fastest_error_pole_rad_s {
            lines.push(Line::new(
                format!("{}: fastest error pole |p|", ax0.axis),
                x.clone(),
                vec![p; x.len()],
                COLORS[k % COLORS.len()],
                2,
            ));
        }
    }
    if lines.is_empty() {
        return None;
    }
    let slowest = per_axis(a, 0, &|ax| ax.slowest_coupled_mode_rad_s.unwrap_or(f64::NAN));
    lines.push(Line::new("slowest coupled hydraulic mode", x.clone(), slowest, COLORS[3], 3));
    Some(Figure {
        title: format!("{}: error poles against the slowest coupled mode across the stroke", a.scenario),
        x_label: x_label(a),
        panels: vec![Panel { y_label: "[rad/s]".into(), lines, ..Default::default() }],
    })
}

/// Closed-loop unit steps at mid stroke and at the worst point.
pub fn step(a: &Analysis) -> Option<Figure> {
    let mut lines = Vec::new();
    let mut marks = Vec::new();
    for k in 0..axes(a) {
        let worst = a.worst_points.get(k).copied().flatten();
        for (n, point) in [Some(0), worst.filter(|w| *w != 0)].into_iter().flatten().enumerate() {
            let Some(b) = a.bode.iter().find(|b| b.axis_index == k && b.point == point && !b.step.is_empty()) else {
                continue;
            };
            let ax = &a.operating_points[point].axes[k];
            if let Some(i) = ax.step_info.as_ref().filter(|_| marks.is_empty()) {
                marks.push((
                    i.settling_time_s,
                    format!(
                        "{}: rise {} s, settles (2 %) at {} s, overshoot {} %",
                        b.axis,
                        sig(i.rise_time_s, 3),
                        sig(i.settling_time_s, 3),
                        sig(i.overshoot_percent, 3)
                    ),
                ));
            }
            lines.push(Line::new(
                format!(
                    "{} with {} at x_p = {} m{}",
                    b.axis,
                    ax.controller,
                    sig(b.position_m, 4),
                    if n == 0 { "" } else { " (worst)" }
                ),
                b.step.iter().map(|p| p.0).collect(),
                b.step.iter().map(|p| p.1).collect(),
                COLORS[(2 * k + n) % COLORS.len()],
                2,
            ));
        }
    }
    (!lines.is_empty()).then(|| Figure {
        title: format!("{}: closed-loop position for a unit reference step (linearised)", a.scenario),
        x_label: "t [s]".into(),
        panels: vec![Panel {
            y_label: "x_p / step [-]".into(),
            lines,
            marks,
            levels: vec![Level { y: 1.0, label: String::new(), color: COLORS[7], dash: Dash::Dotted }],
            ..Default::default()
        }],
    })
}

/// The sine-dwell on the nonlinear plant against the linearisation.
pub fn dwell(a: &Analysis) -> Option<Figure> {
    let mut mag = Vec::new();
    let mut phase = Vec::new();
    for (k, c) in a.cross_check.iter().enumerate() {
        let lw: Vec<f64> = c.points.iter().map(|p| p.frequency_rad_s.log10()).collect();
        let col = COLORS[k % COLORS.len()];
        mag.push(Line::new(
            format!("{}: nonlinear plant", c.axis),
            lw.clone(),
            c.points.iter().map(|p| p.simulated_db).collect(),
            col,
            3,
        ));
        mag.push(Line::new(
            format!("{}: linearised", c.axis),
            lw.clone(),
            c.points.iter().map(|p| p.linearised_db).collect(),
            col,
            1,
        ));
        phase.push(Line::new(
            format!("{}: nonlinear plant", c.axis),
            lw.clone(),
            c.points.iter().map(|p| p.simulated_deg).collect(),
            col,
            3,
        ));
        phase.push(Line::new(
            format!("{}: linearised", c.axis),
            lw,
            c.points.iter().map(|p| p.linearised_deg).collect(),
            col,
            1,
        ));
    }
    if mag.is_empty() {
        return None;
    }
    let dashes: Vec<Dash> = (0..mag.len()).map(|n| if n % 2 == 0 { Dash::Solid } else { Dash::Dashed }).collect();
    let mid = &a.operating_points[0];
    let marks: Vec<(f64, String)> = mid
        .modes
        .first()
        .map(|m| {
            (m.natural_frequency_rad_s.log10(), format!("slowest mode {} rad/s", sig(m.natural_frequency_rad_s, 4)))
        })
        .into_iter()
        .collect();
    Some(Figure {
        title: format!("{}: sine-dwell at mid stroke, x_p' / u, nonlinear plant against linearisation", a.scenario),
        x_label: "frequency [rad/s] (log scale)".into(),
        panels: vec![
            Panel {
                y_label: "|x_p' / u| [dB]".into(),
                lines: mag,
                dashes: dashes.clone(),
                marks: marks.clone(),
                decade_x: true,
                ..Default::default()
            },
            Panel { y_label: "phase [deg]".into(), lines: phase, dashes, marks, decade_x: true, ..Default::default() },
        ],
    })
}
