//! One axis's loop at one operating point, and the checks a control
//! engineer applies to it across the stroke:
//!
//! - a linear or PID loop whose sampled closed loop has a pole on or
//!   outside the unit circle, or whose gain margin is below 1, is an
//!   **error**: it limit-cycles or diverges (named with the position, the
//!   margin and its frequency, at the worst position);
//! - a gain margin below the design's (the baseline's own, else
//!   [`DESIGN_GAIN_MARGIN`]) or a phase margin below
//!   [`DESIGN_PHASE_MARGIN_DEG`] is a **warning**;
//! - a feedback-linearising law whose fastest error pole is faster than the
//!   slowest coupled hydraulic mode at any analysed position is a warning;
//! - an overlapped valve under a law that does not compensate the lap is a
//!   warning: the loop is open inside the dead band.

use hydroservo::analysis::loop_response::{LoopLaw, SampledAxis};
use hydroservo::analysis::margins::Margins;
use hydroservo::analysis::state_space::step_info;
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::{ControlLaw, Controller};
use hydroservo::error::short;

use super::output::{AxisInfo, Finding, StateSpaceJson, StepInfoJson};
use crate::scenario::Scenario;

/// The gain margin a loop is held to without a design of its own: 2, 6 dB.
pub const DESIGN_GAIN_MARGIN: f64 = 2.0;

/// The phase margin a loop is held to \[deg\].
pub const DESIGN_PHASE_MARGIN_DEG: f64 = 45.0;

/// The shortest and longest step response \[s\].
const STEP_SPAN: (f64, f64) = (0.05, 30.0);

/// A sampled linear loop: its margins, open loop and step.
pub struct LoopResult {
    /// Margins, bandwidth, stability.
    pub margins: Margins,
    /// The open loop as `analysis.json` gives it.
    pub open_loop: StateSpaceJson,
    /// The closed loop's poles, upper half-plane and real axis.
    pub poles: Vec<[f64; 2]>,
    /// The unit step, five time constants long.
    pub step: Vec<(f64, f64)>,
    /// Its characteristics, where the loop is stable.
    pub step_info: Option<StepInfoJson>,
}

/// The loop of `law` around `lin` sampled at `sample_rate` \[Hz\]; its
/// step response only `with_step` (the findings do not need it, and a
/// slow loop's step is most of the work).
pub fn sampled_loop(lin: &LinearisedAxis, law: &LoopLaw, sample_rate: f64, with_step: bool) -> LoopResult {
    let sampled = SampledAxis::new(lin, sample_rate);
    let margins = sampled.margins(law, 1e-3 * lin.textbook_frequency());
    let open = sampled.open_loop_state_space(law);
    let closed = open.closed();
    let samples = closed.settling_samples((STEP_SPAN.0 * sample_rate) as usize, (STEP_SPAN.1 * sample_rate) as usize);
    let samples = if margins.stable { samples } else { (0.5 * sample_rate) as usize };
    let step = if with_step { closed.step(samples) } else { Vec::new() };
    let info = (margins.stable && with_step).then(|| step_info(&step, closed.dc_gain())).flatten();
    let n = open.a.nrows();
    LoopResult {
        margins,
        open_loop: StateSpaceJson {
            a: (0..n).map(|r| (0..n).map(|k| open.a[(r, k)]).collect()).collect(),
            b: open.b.iter().copied().collect(),
            c: open.c.iter().copied().collect(),
            d: open.d,
            dt: open.period,
        },
        poles: closed.poles().iter().filter(|z| z.im >= 0.0).map(|z| [z.re, z.im]).collect(),
        step_info: info.map(|i| StepInfoJson {
            rise_time_s: i.rise_time,
            settling_time_s: i.settling_time,
            overshoot_percent: i.overshoot_percent,
            peak: i.peak,
            peak_time_s: i.peak_time,
            steady_state: i.steady_state,
            duration_s: samples as f64 / sample_rate,
        }),
        step,
    }
}

/// The gain margin `controller` is held to, where it is a linear law.
pub fn design_gain_margin(controller: &Controller) -> Option<f64> {
    match controller {
        Controller::Linear(l) => Some(l.design_gain_margin.unwrap_or(DESIGN_GAIN_MARGIN)),
        Controller::Pid(_) => Some(DESIGN_GAIN_MARGIN),
        _ => None,
    }
}

/// How bad a linear loop is, for picking the worst point: an unstable
/// closed loop first (-1), then the lowest gain margin.
pub fn severity(ax: &AxisInfo) -> f64 {
    if ax.stable == Some(false) { -1.0 } else { ax.gain_margin.unwrap_or(f64::INFINITY) }
}

/// The verdict of a linear loop's margins.
pub fn loop_verdict(m: &Margins, design_gm: f64) -> &'static str {
    if !m.stable || m.gain_margin <= 1.0 {
        if m.undamped_resonance.is_some() { "undamped" } else { "unstable" }
    } else if m.gain_margin < design_gm || m.phase_margin_deg.is_some_and(|pm| pm < DESIGN_PHASE_MARGIN_DEG) {
        "below design"
    } else {
        "ok"
    }
}

/// `v` to four significant digits.
fn sig4(v: f64) -> String {
    short(format!("{v:.3e}").parse().unwrap_or(v))
}

fn db(x: f64) -> String {
    format!("{} dB", short((20.0 * x.log10() * 100.0).round() / 100.0))
}

fn at_frequency(w: Option<f64>) -> String {
    w.map_or_else(String::new, |w| {
        format!(" at {} rad/s ({} Hz)", short(w.round()), short((w / std::f64::consts::TAU * 10.0).round() / 10.0))
    })
}

/// The findings of axis `i` over the analysed points `axes` (one
/// `AxisInfo` of this axis per point): each kind of finding once, at its
/// worst position.
pub fn findings(s: &Scenario, i: usize, axes: &[&AxisInfo]) -> Vec<Finding> {
    let name = &s.axes[i].name;
    let controller = &s.axes[i].axis.controller;
    let key = format!("{}.control", s.axes[i].key);
    let mut out = Vec::new();
    let finding = |level: &str, message: String| Finding { level: level.into(), axis: name.clone(), message };
    let linear = axes.iter().filter(|a| a.gain_margin.is_some()).collect::<Vec<_>>();
    if let Some(worst) = linear.iter().min_by(|a, b| severity(a).total_cmp(&severity(b))) {
        let gm = worst.gain_margin.unwrap_or(f64::INFINITY);
        let law = &worst.controller;
        let x = sig4(worst.position_m);
        if let Some(w) = worst.undamped_resonance_rad_s {
            out.push(finding(
                "error",
                format!(
                    "{key}: the {law} loop has no margin at x_p = {x} m: the plant's resonance{} is undamped (no \
                     viscous friction or leakage), so the loop touches the critical point (gain margin 1): add damping",
                    at_frequency(Some(w))
                ),
            ));
        } else if worst.stable == Some(false) || gm <= 1.0 {
            out.push(finding(
                "error",
                format!(
                    "{key}: the {law} loop is unstable at x_p = {x} m: gain margin {} ({}){}, closed-loop pole at \
                     |z| = {}: it limit-cycles or diverges; lower the gains",
                    short((gm * 1000.0).round() / 1000.0),
                    db(gm),
                    at_frequency(worst.phase_crossover_rad_s),
                    short((worst.closed_loop_spectral_radius.unwrap_or(f64::NAN) * 1e4).round() / 1e4),
                ),
            ));
        } else if let Some(design) = worst.design_gain_margin.filter(|d| gm < *d) {
            out.push(finding(
                "warning",
                format!(
                    "{key}: gain margin {} at x_p = {x} m{} is below the design's {}",
                    db(gm),
                    at_frequency(worst.phase_crossover_rad_s),
                    db(design)
                ),
            ));
        }
        let pm_worst = linear
            .iter()
            .filter(|a| a.stable == Some(true))
            .filter_map(|a| a.phase_margin_deg.map(|pm| (a, pm)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((a, pm)) = pm_worst.filter(|(_, pm)| *pm < DESIGN_PHASE_MARGIN_DEG) {
            out.push(finding(
                "warning",
                format!(
                    "{key}: phase margin {} deg at x_p = {} m{} is below {} deg",
                    short((pm * 10.0).round() / 10.0),
                    sig4(a.position_m),
                    at_frequency(a.gain_crossover_rad_s),
                    short(DESIGN_PHASE_MARGIN_DEG)
                ),
            ));
        }
    }
    // Error poles against the coupled modes.
    let above = axes
        .iter()
        .filter_map(|a| Some((a, a.fastest_error_pole_rad_s?, a.slowest_coupled_mode_rad_s?)))
        .filter(|(_, p, m)| p > m)
        .min_by(|a, b| a.2.total_cmp(&b.2));
    if let Some((a, p, m)) = above {
        out.push(finding(
            "warning",
            format!(
                "{key}.poles: the fastest error pole, |p| = {} rad/s, is faster than the slowest coupled hydraulic \
                 mode at x_p = {} m ({} rad/s): the law then acts on the resonance it neglects or cancels",
                short((p * 10.0).round() / 10.0),
                sig4(a.position_m),
                short((m * 10.0).round() / 10.0)
            ),
        ));
    }
    // A dead band the law does not cross.
    let lap = s.plant.actuator(i).valve.params.lap;
    if lap > 0.0 && matches!(controller, Controller::Linear(_) | Controller::Pid(_)) {
        let k_p = match controller {
            Controller::Linear(l) => l.gains.k_p,
            Controller::Pid(p) => p.k_p,
            _ => unreachable!("matched above"),
        };
        out.push(finding(
            "warning",
            format!(
                "{}.valve.lap = {}: the {} law does not compensate the overlap, so the loop is open while |u| <= {} \
                 (a position error of up to {} mm under K_p alone); the margins hold on the flow edges, beyond it",
                s.axes[i].key,
                short(lap),
                controller.name(),
                short(lap),
                if k_p > 0.0 { short((lap / k_p * 1e4).round() / 10.0) } else { "any".into() }
            ),
        ));
    }
    out
}
