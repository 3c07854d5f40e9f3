//! The paper's chain against the Kalman estimator, beyond the paper.

use std::collections::BTreeMap;

use hydroservo_study::paper::beyond::KALMAN_LAST_PERIOD_MM;
use hydroservo_study::run::RunOutput;
use hydroservo_study::table::Quantity;

use super::run::{ENVELOPE_WINDOW, LOG_FLOOR_MM, envelope};
use crate::plot::{COLORS, Dash, Figure, Level, Line, Panel};

/// The paper's chain against the Kalman estimator: the true error's
/// envelope per cylinder over fig7's laboratory, log scale, with the
/// paper's ±0.5 mm and this claim's 0.12 mm.
pub fn figure(runs: &BTreeMap<String, RunOutput>) -> Figure {
    let runs_shown = [
        ("fig7-aflsc-lab", "the paper's chain: 100 Hz Butterworth, differentiated velocity"),
        ("fig7-aflsc-lab-kalman", "Kalman estimator, raw pressures"),
    ];
    let panels = (0..2)
        .map(|i| Panel {
            y_label: format!("|e|, HSS {} [mm]", i + 1),
            lines: runs_shown
                .iter()
                .enumerate()
                .filter_map(|(k, (id, label))| {
                    let run = runs.get(*id)?;
                    let e: Vec<f64> = run.table.axis(Quantity::Error, i)?.iter().map(|x| x * 1e3).collect();
                    let (x, y) = envelope(run.table.time(), &e, ENVELOPE_WINDOW);
                    Some(Line::new(*label, x, y, COLORS[k], 2))
                })
                .collect(),
            dashes: vec![Dash::Solid, Dash::nth(1)],
            levels: vec![
                Level { y: 0.5, label: "the paper's ±0.5 mm".into(), color: COLORS[0], dash: Dash::nth(2) },
                Level { y: KALMAN_LAST_PERIOD_MM, label: "0.12 mm".into(), color: COLORS[1], dash: Dash::nth(2) },
            ],
            log_y: true,
            log_floor: LOG_FLOOR_MM,
            ..Default::default()
        })
        .collect();
    Figure {
        title: format!(
            "AFLSC in the laboratory, the paper's chain against a Kalman estimator: true |e|, max over {} ms windows",
            ENVELOPE_WINDOW * 1e3
        ),
        x_label: "t [s]".into(),
        panels,
    }
}
