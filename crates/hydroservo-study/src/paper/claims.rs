//! The paper's claims (model.md section 7), checked against the runs of
//! its six scenarios.
//!
//! Every statistic is computed here from the runs' error columns over the
//! windows model.md names, not taken from the presets' metric windows, so a
//! preset cannot change what a claim measures. Claims are per cylinder.

use std::collections::BTreeMap;

use serde::Serialize;

use hydroservo::sim::metrics::{Window, window_stats};

use super::scenarios::{AFTER_STEP, LAST_PERIOD, SETTLED, window_text};
use crate::run::RunOutput;
use crate::table::Quantity;

/// One claim on one cylinder.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Claim {
    /// Identifier, e.g. `"1a-hss1"`.
    pub id: String,
    /// Claim number in model.md section 7.
    pub claim: u32,
    /// Cylinder, `"hss1"` or `"hss2"`.
    pub axis: String,
    /// The paper's words this claim stands on.
    pub paper: String,
    /// What is measured, in words.
    pub quantity: String,
    /// Measured value, in `unit` (mm; a bare ratio for the long-run claim B2).
    pub measured: f64,
    /// `"<="` or `">="`.
    pub comparison: String,
    /// The threshold, in `unit`.
    pub threshold: f64,
    /// How the threshold is formed, in words.
    pub threshold_from: String,
    /// Unit of `measured` and `threshold`.
    pub unit: String,
    /// Whether the claim holds.
    pub pass: bool,
    /// A claim of hydroservo's own, beyond what the paper shows.
    pub beyond_the_paper: bool,
}

/// `claims.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ClaimsFile {
    /// Every claim on every cylinder: the paper's first, then those beyond it.
    pub claims: Vec<Claim>,
}

/// Statistics of one run, axis and window, in mm: `(rms, max |e|)`.
pub fn stats_mm(run: &RunOutput, axis: usize, window: Window) -> Option<(f64, f64)> {
    let t = run.table.time();
    let e = run.table.axis(Quantity::Error, axis)?;
    let s = window_stats(t.iter().copied().zip(e.iter().copied()), window)?;
    Some((s.rms * 1e3, s.max_abs * 1e3))
}

/// Evaluates every claim. Fails when a scenario or its error column is missing.
pub fn evaluate(runs: &BTreeMap<String, RunOutput>) -> anyhow::Result<Vec<Claim>> {
    let get = |id: &str, axis: usize, w: Window| -> anyhow::Result<(f64, f64)> {
        let run = runs.get(id).ok_or_else(|| anyhow::anyhow!("scenario {id} did not run"))?;
        stats_mm(run, axis, w).ok_or_else(|| anyhow::anyhow!("scenario {id} has no tracking error for hss{}", axis + 1))
    };
    let mut out = Vec::new();
    for axis in 0..2 {
        let name = format!("hss{}", axis + 1);
        let mut push = |id: &str,
                        claim: u32,
                        paper: &str,
                        quantity: String,
                        measured: f64,
                        le: bool,
                        threshold: f64,
                        threshold_from: String| {
            out.push(Claim {
                id: format!("{id}-{name}"),
                claim,
                axis: name.clone(),
                paper: paper.to_string(),
                quantity,
                measured,
                comparison: if le { "<=" } else { ">=" }.to_string(),
                threshold,
                threshold_from,
                unit: "mm".into(),
                pass: if le { measured <= threshold } else { measured >= threshold },
                beyond_the_paper: false,
            });
        };
        let s = window_text(SETTLED);
        let fig3 = get("fig3-flsc-sim", axis, SETTLED)?.0;
        let fig4 = get("fig4-flsc-lab", axis, SETTLED)?.0;
        push(
            "1a",
            1,
            "This linearisation results in a linear control system, but with varying inertia, which showed good performance both in the case of varying parameters and robustness to load changes",
            format!("RMS e over {s}, fig2-flpc-sim"),
            get("fig2-flpc-sim", axis, SETTLED)?.0,
            true,
            0.01,
            "0.01 mm".into(),
        );
        push(
            "1b",
            1,
            "a stepwise increase in the tool centre point mass by 50 [kg] has no significant influence on the resulting position tracking error response",
            format!("max |e| over {}, fig2-flpc-sim", window_text(AFTER_STEP)),
            get("fig2-flpc-sim", axis, AFTER_STEP)?.1,
            true,
            0.1,
            "0.1 mm".into(),
        );
        push(
            "2",
            2,
            "The controller [FLSC] showed very good performance in the simulation",
            format!("RMS e over {s}, fig3-flsc-sim"),
            fig3,
            true,
            0.2,
            "0.2 mm".into(),
        );
        push(
            "3",
            3,
            "the measured tracking errors are approximately an order of magnitude larger than the simulated",
            format!("RMS e over {s}, fig4-flsc-lab"),
            fig4,
            false,
            5.0 * fig3,
            format!("5 x RMS of fig3-flsc-sim ({fig3:.4} mm)"),
        );
        push(
            "4a",
            4,
            "the steady-state errors on both cylinder pistons are limited to ±0.5 mm",
            format!("max |e| over {} (the last period), fig7-aflsc-lab", window_text(LAST_PERIOD)),
            get("fig7-aflsc-lab", axis, LAST_PERIOD)?.1,
            true,
            0.5,
            "0.5 mm".into(),
        );
        push(
            "4b",
            4,
            "the AFLSC was developed by adding an adaptive control scheme, whereby the performance was improved significantly",
            format!("RMS e over {s}, fig7-aflsc-lab"),
            get("fig7-aflsc-lab", axis, SETTLED)?.0,
            true,
            fig4 / 3.0,
            format!("RMS of fig4-flsc-lab / 3 ({fig4:.4} mm / 3)"),
        );
        push(
            "5",
            5,
            "As seen from the results the performance of the AFLSC is very good",
            format!("RMS e over {s}, fig6-aflsc-sim"),
            get("fig6-aflsc-sim", axis, SETTLED)?.0,
            true,
            fig3,
            format!("RMS of fig3-flsc-sim ({fig3:.4} mm)"),
        );
        push(
            "6",
            6,
            "the linear controllers have to be dimensioned conservatively to ensure stability",
            format!("RMS e over {s}, linear-sim"),
            get("linear-sim", axis, SETTLED)?.0,
            false,
            5.0 * fig3,
            format!("5 x RMS of fig3-flsc-sim ({fig3:.4} mm)"),
        );
    }
    out.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(out)
}

/// The claims as a text table.
pub fn table(claims: &[Claim]) -> String {
    let mut s =
        format!("{:<9} {:<58} {:>10} {:>3} {:>10}  {}\n", "claim", "quantity", "measured", "", "threshold", "result");
    for c in claims {
        s.push_str(&format!(
            "{:<9} {:<58} {:>10.4} {:>3} {:>10.4}  {}\n",
            c.id,
            c.quantity,
            c.measured,
            c.comparison,
            c.threshold,
            if c.pass { "pass" } else { "FAIL" }
        ));
    }
    let passed = claims.iter().filter(|c| c.pass).count();
    s.push_str(&format!("{passed} of {} claims hold (values in mm unless a ratio)\n", claims.len()));
    s
}
