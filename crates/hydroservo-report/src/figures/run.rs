//! The figures of the reproduction, built from the runs' columns (every
//! sample, not the decimated CSV): per run its error (true and, in the
//! laboratory, measured), position against reference, chamber pressures and
//! valve command; across runs the error envelopes, AFLSC's estimates and
//! the laboratory valve commands.

use std::collections::BTreeMap;

use hydroservo::math::BAR;
use hydroservo::plant::cylinder::{CAVITATION_PRESSURE, CavitationModel};
use hydroservo::sim::metrics::{Window, window_stats};

use hydroservo_study::paper::claims::stats_mm;
use hydroservo_study::paper::scenarios::{self as paper, SCENARIOS, SETTLED, Stat, claim_windows, window_text};
use hydroservo_study::run::RunOutput;
use hydroservo_study::scenario::Scenario;
use hydroservo_study::table::{Quantity, Table};

use crate::format::{axis_label, typeset};
use crate::plot::{COLORS, Dash, Figure, GREY, Level, Line, Panel, Span};

/// Width of the windows of the error envelope \[s\].
pub const ENVELOPE_WINDOW: f64 = 0.02;
/// Floor of the log-scale error axes \[mm\].
pub const LOG_FLOOR_MM: f64 = 1e-5;

fn column(table: &Table, quantity: Quantity, axis: usize) -> Vec<f64> {
    table.axis(quantity, axis).map(<[f64]>::to_vec).unwrap_or_default()
}

fn scaled(table: &Table, quantity: Quantity, axis: usize, factor: f64) -> Vec<f64> {
    table.axis(quantity, axis).map(|v| v.iter().map(|x| x * factor).collect()).unwrap_or_default()
}

/// The measured tracking error `x_meas - x_ref` \[mm\], what the controller
/// (and the paper's laboratory plots) could see; `None` with ideal sensors.
pub fn measured_error_mm(table: &Table, axis: usize) -> Option<Vec<f64>> {
    let x = table.axis(Quantity::MeasuredPosition, axis)?;
    let r = table.axis(Quantity::Reference, axis)?;
    Some(x.iter().zip(r).map(|(x, r)| (x - r) * 1e3).collect())
}

/// RMS and max |y| of `y` over `window` of `t`, by the library's rule.
pub fn stats_of(t: &[f64], y: &[f64], window: Window) -> Option<(f64, f64)> {
    window_stats(t.iter().copied().zip(y.iter().copied()), window).map(|s| (s.rms, s.max_abs))
}

/// Max |y| over consecutive windows of `width` \[s\]: `(window centre, max)`.
pub fn envelope(t: &[f64], y: &[f64], width: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    let mut i = 0;
    while i < t.len() {
        let start = t[i];
        let mut m: f64 = 0.0;
        let mut j = i;
        while j < t.len() && t[j] < start + width {
            if y[j].is_finite() {
                m = m.max(y[j].abs());
            }
            j += 1;
        }
        xs.push(0.5 * (start + t[j - 1]));
        ys.push(m);
        i = j;
    }
    (xs, ys)
}

/// Payload steps of a scenario as figure marks.
fn payload_marks(s: &Scenario) -> Vec<(f64, String)> {
    s.plant.payload_steps().iter().map(|(t, m)| (*t, format!("{m:+} kg payload at {t} s"))).collect()
}

/// The windows the claims measure on this run, shaded.
fn claim_spans(id: &str) -> Vec<Span> {
    claim_windows(id)
        .map(|c| Span {
            start: c.window.start,
            end: c.window.end,
            label: format!(
                "claim {}: {} over {}",
                c.id,
                if c.stat == Stat::Rms { "RMS e" } else { "max |e|" },
                window_text(c.window)
            ),
        })
        .collect()
}

fn stats_label(stats: Option<(f64, f64)>) -> String {
    stats.map_or(String::new(), |(rms, max)| {
        format!(": RMS {rms:.4} mm, max |e| {max:.4} mm over {}", window_text(SETTLED))
    })
}

/// Tracking error of HSS 1 and HSS 2 in mm against time, like the paper's
/// figures 2, 3, 4, 6 and 7; with laboratory sensors the measured error in
/// a panel below the true one.
pub fn error_figure(s: &Scenario, run: &RunOutput) -> Figure {
    let t = run.table.time().to_vec();
    let marks = payload_marks(s);
    let spans = claim_spans(&s.name);
    let mut panels = Vec::new();
    for i in 0..s.axes.len() {
        let true_label =
            format!("true e = x_p − x_d, {}{}", axis_label(&s.axes[i].name), stats_label(stats_mm(run, i, SETTLED)));
        panels.push(Panel {
            y_label: format!("e, {} [mm]", axis_label(&s.axes[i].name)),
            lines: vec![Line::new(true_label, t.clone(), scaled(&run.table, Quantity::Error, i, 1e3), COLORS[0], 1)],
            marks: marks.clone(),
            spans: spans.clone(),
            ..Default::default()
        });
        if let Some(e) = measured_error_mm(&run.table, i) {
            let label = format!(
                "measured e = x_meas − x_d, {}{}",
                axis_label(&s.axes[i].name),
                stats_label(stats_of(&t, &e, SETTLED))
            );
            panels.push(Panel {
                y_label: format!("e_meas, {} [mm]", axis_label(&s.axes[i].name)),
                lines: vec![Line::new(label, t.clone(), e, COLORS[1], 1)],
                spans: spans.clone(),
                ..Default::default()
            });
        }
    }
    let what = if panels.len() > s.axes.len() { "true and measured tracking error" } else { "tracking error" };
    Figure { title: format!("{}: {what}", typeset(&s.description)), x_label: "t [s]".into(), panels }
}

/// Piston position against its reference, per cylinder.
pub fn position_figure(s: &Scenario, run: &RunOutput) -> Figure {
    let t = run.table.time().to_vec();
    let panels = (0..s.axes.len())
        .map(|i| {
            let mut lines =
                vec![Line::new("x_p (true)", t.clone(), scaled(&run.table, Quantity::Position, i, 1e3), COLORS[0], 2)];
            if run.table.axis(Quantity::Reference, i).is_some() {
                let x_d = scaled(&run.table, Quantity::Reference, i, 1e3);
                lines.push(Line::new("x_d (reference)", t.clone(), x_d, COLORS[1], 2));
            }
            let stroke = s.plant.actuator(i).cylinder.stroke * 1e3;
            Panel {
                y_label: format!("x, {} [mm]", axis_label(&s.axes[i].name)),
                lines,
                levels: vec![
                    Level { y: 0.0, label: "end stops".into(), color: GREY, dash: Dash::Dotted },
                    Level { y: stroke, label: String::new(), color: GREY, dash: Dash::Dotted },
                ],
                marks: payload_marks(s),
                dashes: vec![Dash::Solid, Dash::Dashed],
                ..Default::default()
            }
        })
        .collect();
    Figure {
        title: format!("{}: piston position and reference", typeset(&s.description)),
        x_label: "t [s]".into(),
        panels,
    }
}

/// Chamber pressures with the supply pressure and the cavitation region.
pub fn pressure_figure(s: &Scenario, run: &RunOutput) -> Figure {
    let t = run.table.time().to_vec();
    let panels = (0..s.axes.len())
        .map(|i| {
            let supply = s.plant.nominal_supply();
            let cavitation = s.plant.actuator(i).cylinder.cavitation;
            let mut lines = vec![
                Line::new("p_A", t.clone(), scaled(&run.table, Quantity::PressureA, i, 1.0 / BAR), COLORS[0], 1),
                Line::new("p_B", t.clone(), scaled(&run.table, Quantity::PressureB, i, 1.0 / BAR), COLORS[1], 1),
            ];
            let mut levels = Vec::new();
            match run.table.get("pS") {
                Some(p_s) => {
                    lines.push(Line::new("supply p_S", t.clone(), p_s.iter().map(|p| p / BAR).collect(), COLORS[6], 1))
                }
                None => levels.push(Level {
                    y: supply.supply_pressure / BAR,
                    label: format!("supply p_S = {} bar", supply.supply_pressure / BAR),
                    color: COLORS[6],
                    dash: Dash::Dashed,
                }),
            }
            match cavitation.model {
                CavitationModel::Soft => {
                    levels.push(Level {
                        y: CAVITATION_PRESSURE / BAR,
                        label: format!("cavitation softening below {} bar", CAVITATION_PRESSURE / BAR),
                        color: COLORS[4],
                        dash: Dash::Dotted,
                    });
                    levels.push(Level {
                        y: 0.0,
                        label: "cavitation floor 0 bar (absolute)".into(),
                        color: COLORS[4],
                        dash: Dash::Solid,
                    });
                }
                CavitationModel::Deficit => levels.push(Level {
                    y: cavitation.floor / BAR,
                    label: format!("cavitation floor {} bar (absolute)", cavitation.floor / BAR),
                    color: COLORS[4],
                    dash: Dash::Solid,
                }),
            }
            Panel {
                y_label: format!("p, {} [bar]", axis_label(&s.axes[i].name)),
                lines,
                levels,
                marks: payload_marks(s),
                ..Default::default()
            }
        })
        .collect();
    Figure {
        title: format!("{}: chamber pressures (absolute)", typeset(&s.description)),
        x_label: "t [s]".into(),
        panels,
    }
}

fn saturation_levels() -> Vec<Level> {
    vec![
        Level { y: 1.0, label: "saturation |u| = 1".into(), color: COLORS[6], dash: Dash::Dashed },
        Level { y: -1.0, label: String::new(), color: COLORS[6], dash: Dash::Dashed },
    ]
}

/// The valve command with its saturation.
pub fn command_figure(s: &Scenario, run: &RunOutput) -> Figure {
    let t = run.table.time().to_vec();
    let panels = (0..s.axes.len())
        .map(|i| {
            let u = column(&run.table, Quantity::Command, i);
            let saturated = u.iter().filter(|v| v.abs() >= 1.0).count();
            let share = 100.0 * saturated as f64 / u.len().max(1) as f64;
            Panel {
                y_label: format!("u, {} [−]", axis_label(&s.axes[i].name)),
                lines: vec![Line::new(format!("u (saturated in {share:.1} % of samples)"), t.clone(), u, COLORS[0], 1)],
                levels: saturation_levels(),
                marks: payload_marks(s),
                ..Default::default()
            }
        })
        .collect();
    Figure {
        title: format!("{}: valve command u (normalised spool command)", typeset(&s.description)),
        x_label: "t [s]".into(),
        panels,
    }
}

/// All controllers' error envelopes per cylinder, log scale.
pub fn comparison_figure(runs: &BTreeMap<String, RunOutput>) -> Figure {
    let panels = (0..2)
        .map(|i| Panel {
            y_label: format!("|e|, HSS {} [mm]", i + 1),
            lines: SCENARIOS
                .iter()
                .enumerate()
                .filter_map(|(k, p)| {
                    let run = runs.get(p.id)?;
                    let (x, y) =
                        envelope(run.table.time(), &scaled(&run.table, Quantity::Error, i, 1e3), ENVELOPE_WINDOW);
                    Some(Line::new(p.label, x, y, COLORS[k], 2))
                })
                .collect(),
            dashes: (0..SCENARIOS.len()).map(Dash::nth).collect(),
            log_y: true,
            log_floor: LOG_FLOOR_MM,
            ..Default::default()
        })
        .collect();
    Figure {
        title: format!("Tracking error of every controller: max |e| over {} ms windows", ENVELOPE_WINDOW * 1e3),
        x_label: "t [s]".into(),
        panels,
    }
}

/// AFLSC's adaptive estimates against time, simulation and laboratory.
pub fn estimates_figure(runs: &BTreeMap<String, RunOutput>) -> Figure {
    let names = [("a1", "â₁", "s"), ("a2", "â₂", "−"), ("a3", "â₃", "m/s")];
    let panels = names
        .iter()
        .map(|(channel, name, unit)| Panel {
            y_label: format!("{name} [{unit}]"),
            lines: ["fig6-aflsc-sim", "fig7-aflsc-lab"]
                .iter()
                .enumerate()
                .flat_map(|(k, id)| {
                    (0..2).filter_map(move |i| {
                        let run = runs.get(*id)?;
                        let y = column(&run.table, Quantity::Channel(channel), i);
                        let label = format!("{}, HSS {}", paper::label(id), i + 1);
                        Some(Line::new(label, run.table.time().to_vec(), y, COLORS[2 * k + i], 2))
                    })
                })
                .collect(),
            dashes: (0..4).map(Dash::nth).collect(),
            ..Default::default()
        })
        .collect();
    Figure {
        title: "AFLSC: adaptive estimates â (initial values from paper Eq. 27)".into(),
        x_label: "t [s]".into(),
        panels,
    }
}

/// The valve command u in the laboratory runs.
pub fn valve_figure(runs: &BTreeMap<String, RunOutput>) -> Figure {
    let panels = (0..2)
        .map(|i| Panel {
            y_label: format!("u, HSS {} [−]", i + 1),
            lines: ["fig4-flsc-lab", "fig7-aflsc-lab"]
                .iter()
                .enumerate()
                .filter_map(|(k, id)| {
                    let run = runs.get(*id)?;
                    let u = column(&run.table, Quantity::Command, i);
                    Some(Line::new(paper::label(id), run.table.time().to_vec(), u, COLORS[1 + k], 1))
                })
                .collect(),
            levels: saturation_levels(),
            ..Default::default()
        })
        .collect();
    Figure {
        title: "Laboratory runs: valve command u (normalised spool command)".into(),
        x_label: "t [s]".into(),
        panels,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_takes_the_max_of_each_window() {
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.001).collect();
        let y: Vec<f64> = (0..100).map(|k| if k == 37 { -5.0 } else { 1.0 }).collect();
        let (x, m) = envelope(&t, &y, 0.02);
        assert_eq!(m.len(), 5);
        assert_eq!(m, vec![1.0, 5.0, 1.0, 1.0, 1.0]);
        assert!((x[0] - 0.0095).abs() < 1e-12);
    }
}
