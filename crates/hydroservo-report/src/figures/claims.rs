//! One figure per claim: the error over exactly the claim's window, with
//! the threshold drawn as a band and the measured statistic as levels, so
//! that a claim can be checked by eye at its own scale.

use hydroservo_study::paper::Claim;
use hydroservo_study::paper::scenarios::{ClaimWindow, Stat, window_text};
use hydroservo_study::run::RunOutput;
use hydroservo_study::table::Quantity;

use super::run::{measured_error_mm, stats_of};
use crate::plot::{Band, COLORS, Dash, Figure, Level, Line, Panel};

/// File stem of claim `id`'s figure.
pub fn stem(id: &str) -> String {
    format!("claim-{id}")
}

/// The zoom of claim `cw` on `run`; `claims` gives its per-cylinder threshold.
pub fn claim_figure(cw: &ClaimWindow, claims: &[Claim], run: &RunOutput) -> Figure {
    let t = run.table.time();
    let stat_name = if cw.stat == Stat::Rms { "RMS e" } else { "max |e|" };
    let panels = (0..2)
        .filter_map(|i| {
            let claim = claims.iter().find(|c| c.id == format!("{}-hss{}", cw.id, i + 1))?;
            let e: Vec<f64> = run.table.axis(Quantity::Error, i)?.iter().map(|v| v * 1e3).collect();
            let rel = if claim.comparison == "<=" { "≤" } else { "≥" };
            let th = claim.threshold;
            let mut lines = vec![Line::new("true e", t.to_vec(), e, COLORS[0], 1)];
            if let Some(m) = measured_error_mm(&run.table, i) {
                let label = stats_of(t, &m, cw.window).map_or_else(
                    || "measured e (what the controller saw)".to_string(),
                    |(rms, max)| format!("measured e (RMS {rms:.4} mm, max {max:.4} mm)"),
                );
                lines.push(Line::new(label, t.to_vec(), m, COLORS[3], 1));
            }
            let band = Band {
                lo: -th,
                hi: th,
                label: format!("threshold: {stat_name} {rel} {th:.4} mm"),
                color: if claim.pass { COLORS[2] } else { COLORS[1] },
            };
            let levels = vec![
                Level {
                    y: claim.measured,
                    label: format!(
                        "±{stat_name} measured = {:.4} mm ({:.2} of the threshold)",
                        claim.measured,
                        claim.measured / th
                    ),
                    color: COLORS[6],
                    dash: Dash::Dashed,
                },
                Level { y: -claim.measured, label: String::new(), color: COLORS[6], dash: Dash::Dashed },
            ];
            Some(Panel {
                y_label: format!("e, HSS {} [mm]", i + 1),
                lines,
                bands: vec![band],
                levels,
                dashes: vec![Dash::Solid, Dash::Dotted],
                x_range: Some((cw.window.start, cw.window.end)),
                ..Default::default()
            })
        })
        .collect();
    Figure {
        title: format!("Claim {}: {stat_name} over {}, {}", cw.id, window_text(cw.window), cw.scenario),
        x_label: "t [s]".into(),
        panels,
    }
}
