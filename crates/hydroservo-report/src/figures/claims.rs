//! One figure per claim, drawn as the claim reads, so that it can be
//! checked by eye at its own scale:
//!
//! - an RMS claim draws the *running* RMS from the window's start,
//!   `RMS(t) = sqrt( (1/n(t)) sum_{t0 <= t_k <= t} e_k^2 )`, which ends at
//!   the claimed value, against the threshold as a level; a claim relative
//!   to another run overlays that run's running RMS, on a log axis when the
//!   two lie far apart (claim 3: the laboratory's RMS against at least
//!   5 × the simulation's);
//! - a max |e| claim draws the error itself inside the band `±threshold`
//!   it must not leave; claim 1b ("no significant influence" of the 50 kg
//!   step at 6 s) shows [5, 8] s, with the peak before and after the step.

use hydroservo::sim::metrics::{Window, WindowAccumulator};
use hydroservo_study::paper::Claim;
use hydroservo_study::paper::scenarios::{AFTER_STEP, ClaimWindow, Stat, window_text};
use hydroservo_study::run::RunOutput;
use hydroservo_study::table::Quantity;

use super::run::{measured_error_mm, stats_of};
use crate::plot::{Band, COLORS, Dash, Figure, GREY, Level, Line, Panel};

/// File stem of claim `id`'s figure.
pub fn stem(id: &str) -> String {
    format!("claim-{id}")
}

/// What claim `cw`'s figure shows, for its caption.
pub fn caption(cw: &ClaimWindow) -> String {
    match (cw.stat, cw.reference) {
        (Stat::Rms, Some(r)) => format!(
            "Claim {}: running RMS of the error over {} against its threshold, with {r}'s running RMS that sets it",
            cw.id,
            window_text(cw.window)
        ),
        (Stat::Rms, None) => {
            format!("Claim {}: running RMS of the error over {} against its threshold", cw.id, window_text(cw.window))
        }
        (Stat::MaxAbs, _) if cw.window == AFTER_STEP => format!(
            "Claim {}: the error from 1 s before the 50 kg step to 2 s after it, inside the band ±threshold",
            cw.id
        ),
        (Stat::MaxAbs, _) => format!(
            "Claim {}: the error over {}, inside the band ±threshold it must not leave",
            cw.id,
            window_text(cw.window)
        ),
    }
}

/// The running RMS of `y` over `window` of `t`, by the library's rule
/// (every sample in the window counts once): `(t_k, RMS up to t_k)`.
pub fn running_rms(t: &[f64], y: &[f64], window: Window) -> (Vec<f64>, Vec<f64>) {
    let mut acc = WindowAccumulator::new(window);
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for (&tk, &yk) in t.iter().zip(y) {
        // The accumulator decides what lies in the window: a sample counts
        // when it raises the count.
        let before = acc.stats().map_or(0, |s| s.samples);
        acc.push(tk, yk);
        if let Some(s) = acc.stats().filter(|s| s.samples > before) {
            xs.push(tk);
            ys.push(s.rms);
        }
    }
    (xs, ys)
}

/// The claim of `cw` on cylinder `axis` (0-based).
fn claim_of<'c>(claims: &'c [Claim], cw: &ClaimWindow, axis: usize) -> Option<&'c Claim> {
    claims.iter().find(|c| c.id == format!("{}-hss{}", cw.id, axis + 1))
}

fn error_mm(run: &RunOutput, axis: usize) -> Option<Vec<f64>> {
    Some(run.table.axis(Quantity::Error, axis)?.iter().map(|v| v * 1e3).collect())
}

/// The threshold as a level, green when the claim holds and red when not.
fn threshold_level(claim: &Claim, stat: &str) -> Level {
    let (rel, side) = if claim.comparison == "<=" { ("≤", "below") } else { ("≥", "above") };
    Level {
        y: claim.threshold,
        label: format!(
            "threshold: {stat} {rel} {:.4} mm ({} at the window's end)",
            claim.threshold,
            if claim.pass { format!("holds, {side} it") } else { "fails".to_string() }
        ),
        color: if claim.pass { COLORS[2] } else { COLORS[1] },
        dash: Dash::Dashed,
    }
}

fn rms_panel(
    cw: &ClaimWindow,
    claim: &Claim,
    run: &RunOutput,
    reference: Option<&RunOutput>,
    i: usize,
) -> Option<Panel> {
    let t = run.table.time();
    let (x, y) = running_rms(t, &error_mm(run, i)?, cw.window);
    let mut lines = vec![Line::new(
        format!("running RMS e, {} (ends at {:.4} mm)", cw.scenario, claim.measured),
        x,
        y,
        COLORS[0],
        2,
    )];
    let mut top = claim.measured.max(claim.threshold);
    let mut bottom = claim.measured.min(claim.threshold);
    if let (Some(name), Some(r)) = (cw.reference, reference)
        && let Some(e) = error_mm(r, i)
    {
        let (x, y) = running_rms(r.table.time(), &e, cw.window);
        if let Some(&last) = y.last() {
            top = top.max(last);
            bottom = bottom.min(last);
            lines.push(Line::new(format!("running RMS e, {name} (ends at {last:.4} mm)"), x, y, GREY, 2));
        }
    }
    // Values two orders of magnitude apart read only on a log axis.
    let log_y = top > 30.0 * bottom;
    Some(Panel {
        y_label: format!("RMS e, HSS {} [mm]", i + 1),
        lines,
        levels: vec![threshold_level(claim, "RMS e")],
        dashes: vec![Dash::Solid, Dash::Dashed],
        log_y,
        log_floor: bottom / 10.0,
        x_range: Some((cw.window.start, cw.window.end)),
        ..Default::default()
    })
}

fn max_panel(cw: &ClaimWindow, claim: &Claim, run: &RunOutput, i: usize, shown: Window) -> Option<Panel> {
    let t = run.table.time();
    let e = error_mm(run, i)?;
    let th = claim.threshold;
    let step = cw.window == AFTER_STEP;
    let label = if step {
        let before = Window { start: shown.start, end: AFTER_STEP.start };
        let (_, b) = stats_of(t, &e, before)?;
        format!(
            "true e: peak |e| {b:.4} mm over {} before the step, {:.4} mm over {} ({:.0}×)",
            window_text(before),
            claim.measured,
            window_text(cw.window),
            claim.measured / b
        )
    } else {
        format!("true e: max |e| {:.4} mm over {}", claim.measured, window_text(cw.window))
    };
    let mut lines = vec![Line::new(label, t.to_vec(), e, COLORS[0], 1)];
    if let Some(m) = measured_error_mm(&run.table, i) {
        let label = stats_of(t, &m, cw.window).map_or_else(
            || "measured e (what the controller saw)".to_string(),
            |(_, max)| format!("measured e (what the controller saw; max |e| {max:.4} mm)"),
        );
        lines.push(Line::new(label, t.to_vec(), m, COLORS[3], 1));
    }
    let band = Band {
        lo: -th,
        hi: th,
        label: format!(
            "max |e| ≤ {th:.4} mm: the error must stay inside ({})",
            if claim.pass { "it does" } else { "it leaves" }
        ),
        color: if claim.pass { COLORS[2] } else { COLORS[1] },
    };
    Some(Panel {
        y_label: format!("e, HSS {} [mm]", i + 1),
        lines,
        bands: vec![band],
        dashes: vec![Dash::Solid, Dash::Dotted],
        marks: if step { vec![(AFTER_STEP.start, "50 kg step".to_string())] } else { Vec::new() },
        x_range: Some((shown.start, shown.end)),
        ..Default::default()
    })
}

/// The figure of claim `cw` on `run`; `claims` gives its per-cylinder
/// thresholds, `reference` the run a relative claim's threshold comes from.
pub fn claim_figure(cw: &ClaimWindow, claims: &[Claim], run: &RunOutput, reference: Option<&RunOutput>) -> Figure {
    // Claim 1b: one second before the step, so that its effect can be seen.
    let shown = if cw.window == AFTER_STEP { Window { start: AFTER_STEP.start - 1.0, end: 8.0 } } else { cw.window };
    let panels = (0..2)
        .filter_map(|i| {
            let claim = claim_of(claims, cw, i)?;
            match cw.stat {
                Stat::Rms => rms_panel(cw, claim, run, reference, i),
                Stat::MaxAbs => max_panel(cw, claim, run, i, shown),
            }
        })
        .collect();
    let what = match cw.stat {
        Stat::Rms => format!("running RMS e over {}", window_text(cw.window)),
        Stat::MaxAbs => format!("max |e| over {}", window_text(cw.window)),
    };
    let shown_text = if shown == cw.window { String::new() } else { format!(" (shown over {})", window_text(shown)) };
    Figure { title: format!("Claim {}: {what}{shown_text}, {}", cw.id, cw.scenario), x_label: "t [s]".into(), panels }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_rms_by_hand() {
        // e = 3, 4 from t = 1: RMS 3, then sqrt((9 + 16) / 2); t = 0 is outside.
        let (x, y) = running_rms(&[0.0, 1.0, 2.0, 3.0], &[100.0, 3.0, 4.0, 0.0], Window { start: 1.0, end: 2.0 });
        assert_eq!(x, [1.0, 2.0]);
        assert_eq!(y[0], 3.0);
        assert!((y[1] - 12.5f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn running_rms_ends_at_the_window_statistic() {
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
        let e: Vec<f64> = t.iter().map(|t| (40.0 * t).sin() + 0.1).collect();
        let w = Window { start: 0.25, end: 0.75 };
        let (_, y) = running_rms(&t, &e, w);
        let (rms, _) = stats_of(&t, &e, w).unwrap();
        assert_eq!(*y.last().unwrap(), rms);
    }
}
