//! The figures of the reproduction, built from the runs' columns.

use std::collections::BTreeMap;

use crate::claims::stats_mm;
use crate::paper::{self, SCENARIOS, SETTLED, window_text};
use crate::plot::{COLORS, Figure, Line, Panel};
use crate::run::RunOutput;
use crate::scenario::Scenario;
use crate::table::{Quantity, Table};

/// Width of the windows of the error envelope [s].
pub const ENVELOPE_WINDOW: f64 = 0.02;
/// Floor of the log-scale error axes [mm].
pub const LOG_FLOOR_MM: f64 = 1e-5;

fn column(table: &Table, quantity: Quantity, axis: usize) -> Vec<f64> {
    table.axis(quantity, axis).map(<[f64]>::to_vec).unwrap_or_default()
}

fn scaled(table: &Table, quantity: Quantity, axis: usize, factor: f64) -> Vec<f64> {
    table.axis(quantity, axis).map(|v| v.iter().map(|x| x * factor).collect()).unwrap_or_default()
}

/// Max |y| over consecutive windows of `width` [s]: `(window centre, max)`.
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
    s.plant.payload_steps().iter().map(|(t, m)| (*t, format!("{m:+} kg payload"))).collect()
}

/// Tracking error of HSS 1 and HSS 2 in mm against time, like the paper's
/// figures 2, 3, 4, 6 and 7.
pub fn error_figure(s: &Scenario, run: &RunOutput) -> Figure {
    let t = run.table.time().to_vec();
    let marks = payload_marks(s);
    let panels = (0..s.axes.len())
        .map(|i| {
            let rms = stats_mm(run, i, SETTLED).map_or(String::new(), |(rms, max)| {
                format!(" (RMS {rms:.4} mm, max {max:.4} mm over {})", window_text(SETTLED))
            });
            Panel {
                y_label: format!("e, HSS {} [mm]", i + 1),
                lines: vec![Line {
                    label: format!("HSS {}{rms}", i + 1),
                    x: t.clone(),
                    y: scaled(&run.table, Quantity::Error, i, 1e3),
                    color: COLORS[i],
                    width: 1,
                }],
                marks: marks.clone(),
                ..Default::default()
            }
        })
        .collect();
    Figure { title: format!("{}: tracking error e = x_p - x_d", s.description), x_label: "t [s]".into(), panels }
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
                    Some(Line { label: p.label.to_string(), x, y, color: COLORS[k], width: 2 })
                })
                .collect(),
            log_y: true,
            log_floor: LOG_FLOOR_MM,
            marks: Vec::new(),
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
    let names = [("a1", "a^1", "s"), ("a2", "a^2", "-"), ("a3", "a^3", "m/s")];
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
                        Some(Line {
                            label: format!("{}, HSS {}", paper::label(id), i + 1),
                            x: run.table.time().to_vec(),
                            y: column(&run.table, Quantity::Channel(channel), i),
                            color: COLORS[2 * k + i],
                            width: 2,
                        })
                    })
                })
                .collect(),
            ..Default::default()
        })
        .collect();
    Figure {
        title: "AFLSC: adaptive estimates a^ (initial values from paper Eq. 27)".into(),
        x_label: "t [s]".into(),
        panels,
    }
}

/// The valve command u in the laboratory runs.
pub fn valve_figure(runs: &BTreeMap<String, RunOutput>) -> Figure {
    let panels = (0..2)
        .map(|i| Panel {
            y_label: format!("u, HSS {} [-]", i + 1),
            lines: ["fig4-flsc-lab", "fig7-aflsc-lab"]
                .iter()
                .enumerate()
                .filter_map(|(k, id)| {
                    let run = runs.get(*id)?;
                    Some(Line {
                        label: paper::label(id),
                        x: run.table.time().to_vec(),
                        y: column(&run.table, Quantity::Command, i),
                        color: COLORS[2 + k],
                        width: 1,
                    })
                })
                .collect(),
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
