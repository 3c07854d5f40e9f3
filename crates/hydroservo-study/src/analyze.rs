//! `hydroservo analyze`: the scenario's plant linearised at rest across the
//! stroke, its hydraulic modes (coupled, and per axis with the other
//! locked), the margins of its linear loops in discrete time, design checks
//! for the feedback-linearising laws, and a sine-dwell on the nonlinear
//! plant that checks the linearisation. The library's [`analysis`] does the
//! work; this module picks the operating points and collects the results.
//!
//! [`analysis`]: hydroservo::analysis

use std::f64::consts::TAU;

use serde::Serialize;

use hydroservo::analysis::linear_model::{LinearModel, OUTPUTS_PER_AXIS, linearise};
use hydroservo::analysis::loop_response::{LoopLaw, SampledAxis};
use hydroservo::analysis::operating_point::operating_point;
use hydroservo::analysis::sine_dwell::{DwellSettings, velocity_response};
use hydroservo::control::design::design_checks;
use hydroservo::control::linearised::LinearisedAxis;
use hydroservo::control::{AxisModel, ControlLaw};
use hydroservo::error::SimError;
use hydroservo::plant::{Plant, PlantVisitor};

use crate::scenario::Scenario;
use crate::scenario::control::checks::design_warnings;

/// One oscillatory mode.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ModeInfo {
    /// Natural frequency |lambda| of the eigenvalue pair \[rad/s\].
    pub natural_frequency_rad_s: f64,
    /// The same in hertz, |lambda| / 2 pi \[Hz\].
    pub natural_frequency_hz: f64,
    /// Damping ratio -Re(lambda) / |lambda| \[-\].
    pub damping: f64,
}

/// One axis at one operating point.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AxisInfo {
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// Piston position x_p at this operating point \[m\].
    pub position_m: f64,
    /// The valve command u that holds the piston's force at rest, making up
    /// the leakage \[-\]: small, but not zero with leakage.
    pub holding_command: f64,
    /// Equivalent moving mass M_eq the cylinder drives at this point \[kg\].
    pub equivalent_mass_kg: f64,
    /// Decoupled: the other axes locked.
    pub natural_frequency_rad_s: f64,
    /// Damping ratio of that hydraulic mode, friction and leakage included \[-\].
    pub damping: f64,
    /// `sqrt(beta (A_A^2 / V_A + A_B^2 / V_B) / M_eq)`.
    pub formula_rad_s: f64,
    /// The axis's control law by its short name (`linear P`, `FLSC`, ...).
    pub controller: String,
    /// With the zero-order hold of the sample rate; `None` for laws that are not linear.
    pub gain_margin: Option<f64>,
    /// `gain_margin` in decibels, 20 log10 of it \[dB\]; `None` where
    /// `gain_margin` is. Both are infinite, `null` in JSON, without a phase
    /// crossover up to Nyquist.
    pub gain_margin_db: Option<f64>,
    /// Phase margin of the sampled loop \[deg\]; `None` without a gain
    /// crossover up to Nyquist, or for laws that are not linear.
    pub phase_margin_deg: Option<f64>,
    /// Gain crossover of the sampled loop, where |L| = 1 \[rad/s\]; `None` as
    /// for `phase_margin_deg`.
    pub gain_crossover_rad_s: Option<f64>,
    /// Phase crossover of the sampled loop, where the phase of L passes
    /// -180 deg, or Nyquist itself when L reaches -180 deg only there
    /// \[rad/s\]; `None` without one, or for laws that are not linear.
    pub phase_crossover_rad_s: Option<f64>,
    /// Closed-loop bandwidth, where |L / (1 + L)| falls to -3 dB \[rad/s\];
    /// `None` without one below Nyquist, or for laws that are not linear.
    pub bandwidth_rad_s: Option<f64>,
    /// The same loop in continuous time (no hold): what the linear baseline is designed on.
    pub gain_margin_continuous: Option<f64>,
}

/// One operating point.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct OperatingPointInfo {
    /// Piston positions x_p of the point, one per axis \[m\].
    pub positions_m: Vec<f64>,
    /// Coupled modes, slowest first.
    pub modes: Vec<ModeInfo>,
    /// Each axis alone at this point (the other axes locked), in axis order.
    pub axes: Vec<AxisInfo>,
}

/// The error poles of a feedback-linearising law next to the plant.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DesignCheck {
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// The law's short name: `FLPC`, `FLSC` or `AFLSC`.
    pub controller: String,
    /// `[re, im]` \[rad/s\].
    pub poles: Vec<[f64; 2]>,
    /// |p| of the fastest error pole \[rad/s\].
    pub fastest_pole_rad_s: f64,
    /// The axis's slowest hydraulic mode over its stroke, the other axes locked.
    pub slowest_mode_rad_s: f64,
    /// Where it is slowest \[m\].
    pub slowest_mode_position_m: f64,
    /// A tenth of the sample rate, 2 pi f_s / 10 \[rad/s\]: the fastest pole
    /// should stay below it, and below `slowest_mode_rad_s`.
    pub tenth_of_sample_rate_rad_s: f64,
    /// The design rules the poles break, as `run` prints them: the sample
    /// rate's first, then the mode's; empty when the design keeps both.
    pub warnings: Vec<String>,
}

/// One frequency of the sine-dwell.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DwellPoint {
    /// The frequency w of the dwell \[rad/s\].
    pub frequency_rad_s: f64,
    /// |x_p' / u| measured on the nonlinear plant (x_p' in m/s, u the valve
    /// command) \[dB\].
    pub simulated_db: f64,
    /// |x_p' / u| of the whole plant linearised at mid stroke (axes coupled)
    /// \[dB\].
    pub linearised_db: f64,
    /// Phase of x_p' / u measured on the nonlinear plant, in (-180, 180] \[deg\].
    pub simulated_deg: f64,
    /// Phase of x_p' / u of the linearised plant, in (-180, 180] \[deg\].
    pub linearised_deg: f64,
}

/// The sine-dwell of one axis at mid stroke: `x_p' / u`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CrossCheck {
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// Eight frequencies, log-spaced from a twentieth to half of the plant's
    /// slowest coupled mode at mid stroke.
    pub points: Vec<DwellPoint>,
    /// Largest |`simulated_db` - `linearised_db`| over the points \[dB\].
    pub max_error_db: f64,
    /// Largest difference of the phases over the points, taken modulo 360 (so
    /// at most 180) \[deg\].
    pub max_error_deg: f64,
}

/// Bode data of one axis at mid stroke, for the figures.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Bode {
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// 401 frequencies, log-spaced from 1e-3 omega_h (the textbook value) to
    /// the lower of 100 omega_h and 0.999 times Nyquist \[rad/s\].
    pub frequency_rad_s: Vec<f64>,
    /// `x_p / u` of the decoupled axis, sampled \[dB\] and \[deg\].
    pub plant_db: Vec<f64>,
    /// Phase of `x_p / u`, unwrapped along the frequencies \[deg\].
    pub plant_deg: Vec<f64>,
    /// The open loop `C(z) G(z)`, where the law is linear.
    pub loop_db: Vec<f64>,
    /// Phase of the open loop, unwrapped \[deg\]; empty, as `loop_db` is,
    /// where the law is not linear.
    pub loop_deg: Vec<f64>,
    /// Closed-loop response to a unit step `(t, x_p)`.
    pub step: Vec<(f64, f64)>,
}

/// `analysis.json`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Analysis {
    /// The scenario's name (file stem or preset name).
    pub scenario: String,
    /// The controllers' sample rate f_s \[Hz\].
    pub sample_rate_hz: f64,
    /// The first is mid stroke.
    pub operating_points: Vec<OperatingPointInfo>,
    /// One per axis whose law places error poles (FLPC, FLSC, AFLSC).
    pub design_checks: Vec<DesignCheck>,
    /// The sine-dwell of each axis at mid stroke, in axis order.
    pub cross_check: Vec<CrossCheck>,
    /// Bode data of each axis, for the figures; not written to `analysis.json`.
    #[serde(skip)]
    pub bode: Vec<Bode>,
}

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
    s.plant.visit(Analyzer { s, points })
}

struct Analyzer<'a> {
    s: &'a Scenario,
    points: &'a Points,
}

fn mode_info(w: f64, damping: f64) -> ModeInfo {
    ModeInfo { natural_frequency_rad_s: w, natural_frequency_hz: w / TAU, damping }
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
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
        let mut mid_model: Option<(LinearModel, [f64; A], _)> = None;
        for positions in &sets {
            let op = operating_point(plant, positions)?;
            let model = linearise(plant, &op);
            let modes: Vec<ModeInfo> =
                model.modes().iter().map(|m| mode_info(m.natural_frequency, m.damping)).collect();
            let loads = plant.axis_loads(0.0, positions);
            let axes = (0..A)
                .map(|i| {
                    let lin = LinearisedAxis::at(
                        &AxisModel::nominal(plant.actuator(i), plant.nominal_supply(), loads[i]),
                        positions[i],
                    );
                    let controller = &s.axes[i].axis.controller;
                    let law = LoopLaw::of(controller);
                    let sampled = SampledAxis::new(&lin, s.config.sample_rate);
                    let margins = law.map(|l| sampled.margins(&l, 1e-3 * lin.textbook_frequency()));
                    AxisInfo {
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
                    }
                })
                .collect();
            if mid_model.is_none() {
                mid_model = Some((model, *positions, op));
            }
            operating_points.push(OperatingPointInfo { positions_m: positions.to_vec(), modes, axes });
        }
        let (model, mid, op) = mid_model.expect("mid stroke is analysed first");
        let slowest = operating_points[0].modes.first().map_or(f64::INFINITY, |m| m.natural_frequency_rad_s);
        let nominal = AxisModel::nominal_models(plant);
        let design_checks = (0..A).filter_map(|i| design_check(s, i, &nominal[i])).collect();

        // The sine-dwell: eight frequencies from a twentieth to half of the
        // slowest mode at mid stroke.
        let settings = DwellSettings::default();
        let mut cross_check = Vec::new();
        for i in 0..A {
            let mut points = Vec::new();
            for k in 0..8 {
                let w = slowest / 20.0 * 10f64.powf(k as f64 / 7.0);
                let sim = velocity_response(plant, &op, i, w, &settings)?;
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

        let loads = plant.axis_loads(0.0, &mid);
        let bode = (0..A)
            .map(|i| {
                let lin = LinearisedAxis::at(
                    &AxisModel::nominal(plant.actuator(i), plant.nominal_supply(), loads[i]),
                    mid[i],
                );
                let sampled = SampledAxis::new(&lin, s.config.sample_rate);
                let w0 = lin.textbook_frequency();
                let top = (0.999 * sampled.nyquist()).min(100.0 * w0);
                let grid: Vec<f64> =
                    (0..=400).map(|k| 1e-3 * w0 * (top / (1e-3 * w0)).powf(k as f64 / 400.0)).collect();
                let g: Vec<_> = grid.iter().map(|&w| sampled.response(w)).collect();
                let law = LoopLaw::of(&s.axes[i].axis.controller);
                let l: Vec<_> =
                    law.map_or(Vec::new(), |law| grid.iter().map(|&w| sampled.open_loop(&law, w)).collect());
                let step = law.map_or(Vec::new(), |law| {
                    let samples = (0.5 * s.config.sample_rate) as usize;
                    sampled.step_response(&law, samples)
                });
                Bode {
                    axis: s.axes[i].name.clone(),
                    frequency_rad_s: grid,
                    plant_db: g.iter().map(|z| db(z.norm())).collect(),
                    plant_deg: unwrap_deg(&g),
                    loop_db: l.iter().map(|z| db(z.norm())).collect(),
                    loop_deg: unwrap_deg(&l),
                    step,
                }
            })
            .collect();
        Ok(Analysis {
            scenario: s.name.clone(),
            sample_rate_hz: s.config.sample_rate,
            operating_points,
            design_checks,
            cross_check,
            bode,
        })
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
