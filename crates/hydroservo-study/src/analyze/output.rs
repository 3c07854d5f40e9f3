//! What `analyze` returns and writes as `analysis.json`: the operating
//! points with their modes and loops, the design checks, the sine-dwell and
//! the findings. Every quantity carries its unit in its name or its doc.

use serde::Serialize;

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
    /// Whether every pole of the sampled closed loop lies inside the unit
    /// circle; `None` for laws that are not linear.
    pub stable: Option<bool>,
    /// The largest |z| of the sampled closed loop's poles \[-\].
    pub closed_loop_spectral_radius: Option<f64>,
    /// The sampled closed loop's poles `[re, im]` in the z-plane, upper half
    /// and real axis.
    pub closed_loop_poles_z: Vec<[f64; 2]>,
    /// The plant's lowest undamped resonance, where the gain margin is 1 \[rad/s\].
    pub undamped_resonance_rad_s: Option<f64>,
    /// The gain margin the law is held to: its own design's for a baseline
    /// designed from one, else [`DESIGN_GAIN_MARGIN`](super::DESIGN_GAIN_MARGIN).
    pub design_gain_margin: Option<f64>,
    /// The phase margin the law is held to, [`DESIGN_PHASE_MARGIN_DEG`](super::DESIGN_PHASE_MARGIN_DEG) \[deg\].
    pub design_phase_margin_deg: Option<f64>,
    /// The step response of the sampled closed loop (`x_p / r`).
    pub step_info: Option<StepInfoJson>,
    /// The sampled open loop `L(z)` from the error `r - x_p` to `x_p`.
    pub open_loop: Option<StateSpaceJson>,
    /// |p| of the fastest error pole of a feedback-linearising law \[rad/s\].
    pub fastest_error_pole_rad_s: Option<f64>,
    /// The slowest of the coupled modes at this point (all axes free) \[rad/s\].
    pub slowest_coupled_mode_rad_s: Option<f64>,
    /// `ok`, `below design`, `unstable`, `undamped`, `pole above mode`, or
    /// `-` for an open loop.
    pub verdict: String,
}

/// A discrete state space `x_{k+1} = A x_k + B u_k`, `y_k = C x_k + D u_k`
/// at sample period `dt`: python-control's `ss(a, b, c, d, dt)`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StateSpaceJson {
    /// A, by rows.
    pub a: Vec<Vec<f64>>,
    /// B, one entry per state.
    pub b: Vec<f64>,
    /// C, one entry per state.
    pub c: Vec<f64>,
    /// D.
    pub d: f64,
    /// The sample period T \[s\].
    pub dt: f64,
}

/// The characteristics of a unit step response, as python-control's
/// `step_info` names them.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StepInfoJson {
    /// 10 % to 90 % of the final value \[s\].
    pub rise_time_s: f64,
    /// Into the 2 % band for good \[s\].
    pub settling_time_s: f64,
    /// Above the final value, in percent of it \[%\].
    pub overshoot_percent: f64,
    /// Largest |x_p / r| \[-\].
    pub peak: f64,
    /// Where it is reached \[s\].
    pub peak_time_s: f64,
    /// The final value, the closed loop's gain at z = 1 \[-\].
    pub steady_state: f64,
    /// The simulated length of the step, five time constants of the slowest
    /// closed-loop pole (at least 0.05 s, at most 30 s) \[s\].
    pub duration_s: f64,
}

/// A finding of the checks, as `analyze` and `run` print it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Finding {
    /// `error` (the loop is unstable or has no margin) or `warning`.
    pub level: String,
    /// The axis's name.
    pub axis: String,
    /// The message, naming the position, the margin and its frequency.
    pub message: String,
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
    /// Twelve frequencies a seventh of a decade apart from a twentieth of
    /// the plant's slowest coupled mode at mid stroke: eight up to half of
    /// it, the last at 1.86 times it, past the hydraulic resonance.
    pub points: Vec<DwellPoint>,
    /// Largest |`simulated_db` - `linearised_db`| over the points \[dB\].
    pub max_error_db: f64,
    /// Largest difference of the phases over the points, taken modulo 360 (so
    /// at most 180) \[deg\].
    pub max_error_deg: f64,
}

/// Bode data of one axis at one operating point, for the figures.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Bode {
    /// The axis's name, `hss1` or `hss2`.
    pub axis: String,
    /// Index of the axis.
    pub axis_index: usize,
    /// The piston position \[m\].
    pub position_m: f64,
    /// The operating point's index in `operating_points`.
    pub point: usize,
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
    /// Closed-loop response to a unit step `(t, x_p)`, five time constants long.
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
    /// The checks' findings, errors first: unstable loops, margins below
    /// design, error poles above the coupled modes, dead bands.
    pub findings: Vec<Finding>,
    /// For each axis with a linear law, the operating point of its worst
    /// gain margin (an index into `operating_points`).
    pub worst_points: Vec<Option<usize>>,
    /// Bode data of each axis at each operating point, for the figures; not
    /// written to `analysis.json`.
    #[serde(skip)]
    pub bode: Vec<Bode>,
}
