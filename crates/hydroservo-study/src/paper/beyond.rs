//! Beyond the paper: the laboratory with a Kalman estimator instead of the
//! Butterworth chain, and bounded adaptation over a 60 s run (model.md
//! section 10). The paper's claims are not touched; these are hydroservo's
//! own, marked `beyond_the_paper` in `claims.json`.

use std::collections::BTreeMap;

use hydroservo::sim::metrics::Window;

use super::claims::{Claim, stats_mm};
use super::scenarios::{LAST_PERIOD, window_text};
use crate::run::RunOutput;

/// The presets of the beyond-the-paper claims.
pub const SCENARIOS: [&str; 2] = ["fig7-aflsc-lab-kalman", "fig7-aflsc-lab-60s"];

/// Last-period max |e| the Kalman estimator must keep, both cylinders \[mm\].
pub const KALMAN_LAST_PERIOD_MM: f64 = 0.12;
/// Largest ratio of the 60 s run's last-period max to its max over [9, 12] s.
pub const LONG_RUN_GROWTH: f64 = 1.3;
/// The last reference period of the 60 s run \[s\].
pub const LONG_LAST_PERIOD: Window = Window { start: 57.0, end: 60.0 };

/// The beyond-the-paper claims, per cylinder.
pub fn evaluate(runs: &BTreeMap<String, RunOutput>) -> anyhow::Result<Vec<Claim>> {
    let get = |id: &str, axis: usize, w: Window| -> anyhow::Result<f64> {
        let run = runs.get(id).ok_or_else(|| anyhow::anyhow!("scenario {id} did not run"))?;
        Ok(stats_mm(run, axis, w)
            .ok_or_else(|| anyhow::anyhow!("scenario {id} has no tracking error for hss{}", axis + 1))?
            .1)
    };
    let mut out = Vec::new();
    for axis in 0..2 {
        let name = format!("hss{}", axis + 1);
        let claim =
            |id: &str, quantity: String, measured: f64, threshold: f64, threshold_from: String, words: &str| Claim {
                id: format!("{id}-{name}"),
                claim: 0,
                axis: name.clone(),
                paper: words.to_string(),
                quantity,
                measured,
                comparison: "<=".into(),
                threshold,
                threshold_from,
                unit: if id == "B2" { "" } else { "mm" }.into(),
                pass: measured <= threshold,
                beyond_the_paper: true,
            };
        out.push(claim(
            "B1",
            format!("max |e| over {} (the last period), fig7-aflsc-lab-kalman", window_text(LAST_PERIOD)),
            get("fig7-aflsc-lab-kalman", axis, LAST_PERIOD)?,
            KALMAN_LAST_PERIOD_MM,
            format!("{KALMAN_LAST_PERIOD_MM} mm"),
            "beyond the paper: a lag-free estimator takes AFLSC from the paper's ±0.5 mm to about ±0.1 mm",
        ));
        let early = get("fig7-aflsc-lab-60s", axis, LAST_PERIOD)?;
        let late = get("fig7-aflsc-lab-60s", axis, LONG_LAST_PERIOD)?;
        out.push(claim(
            "B2",
            format!(
                "max |e| over {} / max |e| over {}, fig7-aflsc-lab-60s",
                window_text(LONG_LAST_PERIOD),
                window_text(LAST_PERIOD)
            ),
            late / early,
            LONG_RUN_GROWTH,
            format!("{LONG_RUN_GROWTH} ({late:.4} mm against {early:.4} mm)"),
            "beyond the paper: with bounded adaptation the error does not grow over a 60 s run",
        ));
    }
    out.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(out)
}
