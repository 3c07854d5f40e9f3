//! `hydroservo analyze`: the scenario's plant linearised at rest across the
//! stroke, its hydraulic modes (coupled, and per axis with the other
//! locked), the margins of its linear loops in discrete time, design checks
//! for the feedback-linearising laws, and a sine-dwell on the nonlinear
//! plant that checks the linearisation. The library's [`analysis`] does the
//! work; this module picks the operating points and collects the results.
//!
//! [`analysis`]: hydroservo::analysis

mod loops;
mod output;

use std::f64::consts::TAU;

use hydroservo::analysis::linear_model::{LinearModel, OUTPUTS_PER_AXIS, linearise};
use hydroservo::analysis::loop_response::{LoopLaw, SampledAxis};
use hydroservo::analysis::operating_point::{OperatingPoint, operating_point};
use hydroservo::analysis::sine_dwell::{DwellSettings, velocity_response};
use hydroservo::control::design::design_checks;
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::{AxisModel, ControlLaw};
use hydroservo::error::SimError;
use hydroservo::plant::{Plant, PlantVisitor};

pub use loops::{DESIGN_GAIN_MARGIN, DESIGN_PHASE_MARGIN_DEG};
pub use output::*;

use crate::scenario::Scenario;
use crate::scenario::control::checks::design_warnings;

/// Where to analyse: mid stroke, then `positions` points across the
/// stroke (5 % to 95 %, all axes together), or the given positions.
#[derive(Debug, Clone, PartialEq)]
pub enum Points {
    /// Mid stroke and this many across the stroke.
    Across(usize),
    /// Mid stroke and these positions, one per axis \[m\].
    At(Vec<f64>),
}

/// Runs the analysis of `s`.
pub fn analyze(s: &Scenario, points: &Points) -> Result<Analysis, SimError> {
    s.plant.visit(Analyzer { s, points, full: true })
}

/// The checks of `s`'s loops at mid stroke and 9 points across the stroke,
/// as `analyze` makes them (no sine-dwell, no figures): what `run` warns of.
pub fn loop_findings(s: &Scenario) -> Result<Vec<Finding>, SimError> {
    Ok(s.plant.visit(Analyzer { s, points: &Points::Across(9), full: false })?.findings)
}

struct Analyzer<'a> {
    s: &'a Scenario,
    points: &'a Points,
    /// With the sine-dwell and the figures' data.
    full: bool,
}

fn mode_info(w: f64, damping: f64) -> ModeInfo {
    ModeInfo { natural_frequency_rad_s: w, natural_frequency_hz: w / TAU, damping }
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

/// Axis `i` at `positions`: its decoupled mode, and its loop where the law is linear.
fn axis_info<P: Plant<N, A>, const N: usize, const A: usize>(
    s: &Scenario,
    plant: &P,
    i: usize,
    op: &OperatingPoint<N, A>,
    slowest_coupled: Option<f64>,
    full: bool,
) -> (AxisInfo, Option<loops::LoopResult>) {
    let positions = &op.positions;
    let loads = plant.axis_loads(0.0, positions);
    let model = AxisModel::nominal(plant.actuator(i), plant.nominal_supply(), loads[i]);
    let lin = LinearisedAxis::at(&model, positions[i]);
    let controller = &s.axes[i].axis.controller;
    let law = LoopLaw::of(controller);
    let result = law.map(|l| loops::sampled_loop(&lin, &l, s.config.sample_rate, full));
    let margins = result.as_ref().map(|r| r.margins);
    let design_gm = loops::design_gain_margin(controller);
    let fastest_error_pole = design_checks(controller, &model, s.config.sample_rate).map(|c| c.fastest_pole);
    let verdict = match (margins, fastest_error_pole) {
        (Some(m), _) => loops::loop_verdict(&m, design_gm.unwrap_or(DESIGN_GAIN_MARGIN)).to_string(),
        (None, Some(p)) if slowest_coupled.is_some_and(|w| p > w) => "pole above mode".to_string(),
        (None, Some(_)) => "ok".to_string(),
        (None, None) => "-".to_string(),
    };
    let info = AxisInfo {
        axis: s.axes[i].name.clone(),
        position_m: positions[i],
        holding_command: op.commands[i],
        equivalent_mass_kg: loads[i].mass,
        natural_frequency_rad_s: lin.natural_frequency(),
        damping: lin.damping_ratio(),
        formula_rad_s: lin.textbook_frequency(),
        controller: controller.name().to_string(),
        gain_margin: margins.map(|m| m.gain_margin),
        gain_margin_db: margins.map(|m| db(m.gain_margin)),
        phase_margin_deg: margins.and_then(|m| m.phase_margin_deg),
        gain_crossover_rad_s: margins.and_then(|m| m.gain_crossover),
        phase_crossover_rad_s: margins.and_then(|m| m.phase_crossover),
        bandwidth_rad_s: margins.and_then(|m| m.bandwidth),
        gain_margin_continuous: match law {
            Some(LoopLaw::Proportional(k_p)) => Some(lin.gain_margin(k_p)),
            _ => None,
        },
        stable: margins.map(|m| m.stable),
        closed_loop_spectral_radius: margins.map(|m| m.spectral_radius),
        closed_loop_poles_z: result.as_ref().map_or(Vec::new(), |r| r.poles.clone()),
        undamped_resonance_rad_s: margins.and_then(|m| m.undamped_resonance),
        design_gain_margin: design_gm,
        design_phase_margin_deg: law.map(|_| DESIGN_PHASE_MARGIN_DEG),
        step_info: result.as_ref().and_then(|r| r.step_info.clone()),
        open_loop: result.as_ref().map(|r| r.open_loop.clone()),
        fastest_error_pole_rad_s: fastest_error_pole,
        slowest_coupled_mode_rad_s: slowest_coupled,
        verdict,
    };
    (info, result)
}

impl PlantVisitor for Analyzer<'_> {
    type Output = Result<Analysis, SimError>;

    fn visit<P: Plant<N, A>, const N: usize, const A: usize>(self, plant: &P) -> Self::Output {
        let s = self.s;
        let strokes = plant.strokes();
        let mut sets: Vec<[f64; A]> = vec![plant.mid_stroke()];
        match self.points {
            Points::Across(n) => {
                for k in 0..*n {
                    let f = if *n == 1 { 0.5 } else { 0.05 + 0.9 * k as f64 / (*n - 1) as f64 };
                    sets.push(strokes.map(|st| f * st));
                }
            }
            Points::At(x) => sets.push(std::array::from_fn(|i| x[i])),
        }
        let mut operating_points = Vec::new();
        let mut bode = Vec::new();
        let mut mid_model: Option<(LinearModel, OperatingPoint<N, A>)> = None;
        for (point, positions) in sets.iter().enumerate() {
            let op = operating_point(plant, positions)?;
            let model = linearise(plant, &op);
            let modes: Vec<ModeInfo> =
                model.modes().iter().map(|m| mode_info(m.natural_frequency, m.damping)).collect();
            let slowest = modes.first().map(|m| m.natural_frequency_rad_s);
            let mut axes = Vec::new();
            for i in 0..A {
                let (info, result) = axis_info(s, plant, i, &op, slowest, self.full);
                if self.full {
                    bode.push(bode_of(s, plant, i, &op, point, result.as_ref()));
                }
                axes.push(info);
            }
            if mid_model.is_none() {
                mid_model = Some((model, op));
            }
            operating_points.push(OperatingPointInfo { positions_m: positions.to_vec(), modes, axes });
        }
        let (model, op) = mid_model.expect("mid stroke is analysed first");
        let nominal = AxisModel::nominal_models(plant);
        let design_checks = (0..A).filter_map(|i| design_check(s, i, &nominal[i])).collect();
        let mut findings: Vec<Finding> = (0..A)
            .flat_map(|i| {
                let axes: Vec<&AxisInfo> = operating_points.iter().map(|p| &p.axes[i]).collect();
                loops::findings(s, i, &axes)
            })
            .collect();
        findings.sort_by_key(|f| f.level != "error");
        let worst_points = (0..A)
            .map(|i| {
                let severity = |k: usize| loops::severity(&operating_points[k].axes[i]);
                (0..operating_points.len())
                    .filter(|&k| operating_points[k].axes[i].gain_margin.is_some())
                    .min_by(|&a, &b| severity(a).total_cmp(&severity(b)))
            })
            .collect();
        let cross_check = if self.full { sine_dwell(s, plant, &model, &op, &operating_points[0])? } else { Vec::new() };
        Ok(Analysis {
            scenario: s.name.clone(),
            sample_rate_hz: s.config.sample_rate,
            operating_points,
            design_checks,
            cross_check,
            findings,
            worst_points,
            bode,
        })
    }
}

/// The sine-dwell: twelve frequencies a seventh of a decade apart from a
/// twentieth of the slowest mode at mid stroke, the first eight up to half
/// of it, the last at 1.86 times it: up to and past the hydraulic resonance.
fn sine_dwell<P: Plant<N, A>, const N: usize, const A: usize>(
    s: &Scenario,
    plant: &P,
    model: &LinearModel,
    op: &OperatingPoint<N, A>,
    mid: &OperatingPointInfo,
) -> Result<Vec<CrossCheck>, SimError> {
    let slowest = mid.modes.first().map_or(f64::INFINITY, |m| m.natural_frequency_rad_s);
    let settings = DwellSettings::default();
    let mut cross_check = Vec::new();
    for i in 0..A {
        let mut points = Vec::new();
        for k in 0..DWELL_FREQUENCIES {
            let w = slowest / 20.0 * 10f64.powf(k as f64 / 7.0);
            let sim = velocity_response(plant, op, i, w, &settings)?;
            let lin = model.response(OUTPUTS_PER_AXIS * i + 1, i, w);
            points.push(DwellPoint {
                frequency_rad_s: w,
                simulated_db: db(sim.norm()),
                linearised_db: db(lin.norm()),
                simulated_deg: sim.arg().to_degrees(),
                linearised_deg: lin.arg().to_degrees(),
            });
        }
        let max_error_db = points.iter().map(|p| (p.simulated_db - p.linearised_db).abs()).fold(0.0, f64::max);
        let max_error_deg = points
            .iter()
            .map(|p| {
                let d = (p.simulated_deg - p.linearised_deg).rem_euclid(360.0);
                d.min(360.0 - d)
            })
            .fold(0.0, f64::max);
        cross_check.push(CrossCheck { axis: s.axes[i].name.clone(), points, max_error_db, max_error_deg });
    }
    Ok(cross_check)
}

/// Frequencies of the sine-dwell.
const DWELL_FREQUENCIES: usize = 12;

/// Bode data of axis `i` at operating point `op` (index `point`).
fn bode_of<P: Plant<N, A>, const N: usize, const A: usize>(
    s: &Scenario,
    plant: &P,
    i: usize,
    op: &OperatingPoint<N, A>,
    point: usize,
    result: Option<&loops::LoopResult>,
) -> Bode {
    let loads = plant.axis_loads(0.0, &op.positions);
    let lin =
        LinearisedAxis::at(&AxisModel::nominal(plant.actuator(i), plant.nominal_supply(), loads[i]), op.positions[i]);
    let sampled = SampledAxis::new(&lin, s.config.sample_rate);
    // One grid per axis across the stroke: from the mid-stroke textbook frequency.
    let mid = plant.mid_stroke();
    let mid_loads = plant.axis_loads(0.0, &mid);
    let w0 = LinearisedAxis::at(&AxisModel::nominal(plant.actuator(i), plant.nominal_supply(), mid_loads[i]), mid[i])
        .textbook_frequency();
    let top = (0.999 * sampled.nyquist()).min(100.0 * w0);
    let grid: Vec<f64> = (0..=400).map(|k| 1e-3 * w0 * (top / (1e-3 * w0)).powf(k as f64 / 400.0)).collect();
    let g: Vec<_> = grid.iter().map(|&w| sampled.response(w)).collect();
    let law = LoopLaw::of(&s.axes[i].axis.controller);
    let l: Vec<_> = law.map_or(Vec::new(), |law| grid.iter().map(|&w| sampled.open_loop(&law, w)).collect());
    Bode {
        axis: s.axes[i].name.clone(),
        axis_index: i,
        position_m: op.positions[i],
        point,
        frequency_rad_s: grid,
        plant_db: g.iter().map(|z| db(z.norm())).collect(),
        plant_deg: unwrap_deg(&g),
        loop_db: l.iter().map(|z| db(z.norm())).collect(),
        loop_deg: unwrap_deg(&l),
        step: result.map_or(Vec::new(), |r| r.step.clone()),
    }
}

/// Phases in degrees, unwrapped along the list.
fn unwrap_deg(z: &[hydroservo::nalgebra::Complex<f64>]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(z.len());
    for c in z {
        let mut p = c.arg().to_degrees();
        if let Some(&last) = out.last() {
            p += 360.0 * ((last - p) / 360.0).round();
        }
        out.push(p);
    }
    out
}

/// The design rules of axis `i`'s law on its nominal model (the library's
/// one definition of the slowest mode: the axis alone, over its stroke).
fn design_check(s: &Scenario, i: usize, model: &AxisModel) -> Option<DesignCheck> {
    let controller = &s.axes[i].axis.controller;
    let checks = design_checks(controller, model, s.config.sample_rate)?;
    let key = format!("{}.control", s.axes[i].name);
    Some(DesignCheck {
        axis: s.axes[i].name.clone(),
        controller: controller.name().to_string(),
        poles: checks.poles.iter().map(|&(re, im)| [re, im]).collect(),
        fastest_pole_rad_s: checks.fastest_pole,
        slowest_mode_rad_s: checks.slowest_mode.natural_frequency,
        slowest_mode_position_m: checks.slowest_mode.position,
        tenth_of_sample_rate_rad_s: checks.sample_rate_limit,
        warnings: design_warnings(&key, controller, model, s.config.sample_rate),
    })
}

/// `--at` positions: one per axis, each inside its stroke.
pub fn check_positions(s: &Scenario, x: &[f64]) -> Result<Vec<f64>, crate::error::InputError> {
    if x.len() != s.axes.len() {
        return Err(crate::error::InputError::Message(format!(
            "--at {}: give one position per cylinder ({} for this plant)",
            x.iter().map(f64::to_string).collect::<Vec<_>>().join(","),
            s.axes.len()
        )));
    }
    for (i, &xi) in x.iter().enumerate() {
        let stroke = s.plant.actuator(i).cylinder.stroke;
        hydroservo::error::require_in(&format!("--at ({})", s.axes[i].name), xi, 0.0, stroke, "m (the stroke)")?;
    }
    Ok(x.to_vec())
}
