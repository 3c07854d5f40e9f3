//! A run's interactive chart: position against reference, the tracking
//! error (true, and measured where the run has sensors), the chamber
//! pressures with the supply, and the valve command, in four panes over
//! the run's time, thinned to [`BUCKETS`] buckets of min and max.

use hydroservo::math::BAR;
use hydroservo_study::run::RunOutput;
use hydroservo_study::scenario::Scenario;
use hydroservo_study::table::Quantity;

use super::run::measured_error_mm;
use crate::format::axis_label;
use crate::interactive::{BUCKETS, Chart, Pane, Series};
use crate::plot::COLORS;

fn scaled(run: &RunOutput, q: Quantity, axis: usize, factor: f64) -> Option<Vec<f64>> {
    Some(run.table.axis(q, axis)?.iter().map(|v| v * factor).collect())
}

/// The chart of `run` of scenario `s`.
pub fn run_chart(s: &Scenario, run: &RunOutput) -> Chart {
    let axes = s.axes.len();
    let name = |i: usize| axis_label(&s.axes[i].name);
    let color = |i: usize, k: usize| COLORS[(2 * i + k) % COLORS.len()];
    let series = |label: String, color, dashed, y: Option<Vec<f64>>| y.map(|y| Series { label, color, dashed, y });
    let mut position = Vec::new();
    let mut error = Vec::new();
    let mut pressure = Vec::new();
    let mut command = Vec::new();
    for i in 0..axes {
        position.extend(series(
            format!("x_p {}", name(i)),
            color(i, 0),
            false,
            scaled(run, Quantity::Position, i, 1e3),
        ));
        position.extend(series(
            format!("x_d {}", name(i)),
            color(i, 1),
            true,
            scaled(run, Quantity::Reference, i, 1e3),
        ));
        error.extend(series(format!("true e {}", name(i)), color(i, 0), false, scaled(run, Quantity::Error, i, 1e3)));
        error.extend(series(format!("measured e {}", name(i)), color(i, 1), true, measured_error_mm(&run.table, i)));
        pressure.extend(series(
            format!("p_A {}", name(i)),
            color(i, 0),
            false,
            scaled(run, Quantity::PressureA, i, 1.0 / BAR),
        ));
        pressure.extend(series(
            format!("p_B {}", name(i)),
            color(i, 1),
            true,
            scaled(run, Quantity::PressureB, i, 1.0 / BAR),
        ));
        command.extend(series(format!("u {}", name(i)), color(i, 0), false, scaled(run, Quantity::Command, i, 1.0)));
    }
    if let Some(p_s) = run.table.get("pS") {
        pressure.push(Series {
            label: "supply p_S".into(),
            color: COLORS[6],
            dashed: false,
            y: p_s.iter().map(|p| p / BAR).collect(),
        });
    }
    let panes = [
        ("position and reference", "x [mm]", position),
        ("tracking error e = x_p − x_d", "e [mm]", error),
        ("chamber pressures (absolute)", "p [bar]", pressure),
        ("valve command", "u [−]", command),
    ]
    .into_iter()
    .filter(|(_, _, s)| !s.is_empty())
    .map(|(title, y_label, series)| Pane { title: title.into(), y_label: y_label.into(), series })
    .collect();
    Chart { x_label: "t [s]".into(), log_x: false, x: run.table.time().to_vec(), panes }.thinned(BUCKETS)
}
