//! FLPC: input-output linearisation of the pressure dynamics with the piston
//! force as output (paper Eq. 22, corrected by model.md errata 2-4).
//!
//! ```text
//! y     = A_A p_A - A_B p_B
//! L_f h = -beta [A_A (A_A x_p' + C_L p_L) / V_A + A_B (A_B x_p' + C_L p_L) / V_B]
//! L_g h =  beta (A_A H / V_A + A_B I / V_B),  H = Q_A/u, I = Q_B/u on the branch of sign(u)
//! nu    = M^_eq (x_d''' - k_a e'' - k_v e' - k_p e) + B^_t x_p'' + K^
//! u     = (nu - L_f h) / L_g h
//! ```
//!
//! Derivation for unequal areas (model.md section 9): with the chamber
//! equations `p_A' = beta/V_A (Q_A - A_A x_p' - C_L p_L)` and
//! `p_B' = beta/V_B (A_B x_p' - Q_B + C_L p_L)`, the force rate is
//! `y' = A_A p_A' - A_B p_B'`; the terms without `Q` are `L_f h` and those
//! with `Q_A = u H`, `Q_B = u I` are `L_g h u`. At `A_A = A_B = A_p` it is the
//! paper's `L_f h = -beta A_p (1/V_A + 1/V_B)(A_p x_p' + C_L p_L)`,
//! `L_g h = beta A_p (H/V_A + I/V_B)` (Eq. 22), and it is computed as
//! `-beta A_A (1/V_A + alpha/V_B)(A_A x_p' + C_L p_L) - beta A_A alpha (A_B - A_A) x_p' / V_B`,
//! whose last term vanishes there.
//!
//! `y' = L_f h + L_g h u` is the force rate of the chamber equations, so
//! the law makes `y' = nu`. With `M x''' + B x'' + K = y'` (the time
//! derivative of Eq. 1) and exact estimates, the error obeys
//! `e''' + k_a e'' + k_v e' + k_p e = 0`. The loop is third order: it needs
//! `x_d'''` and the piston acceleration `x_p''` (errata 3).
//!
//! `L_g h > 0` on both branches while `p_T < p_A, p_B < p_S`, so `u` has the
//! sign of `nu - L_f h`, which selects the branch.
//!
//! **Lap.** `u` above is the edge opening; an overlapped valve gets the lap
//! added in the direction of the opening ([`Valve::command_for_opening`]),
//! so the law crosses the dead band at once. Inside an underlap's centre
//! region the real flow gain is up to twice `L_g h`; the feedback absorbs it.
//!
//! [`Valve::command_for_opening`]: crate::plant::valve::Valve::command_for_opening
//!
//! **Guards.** The chamber volumes use the measured position clamped to the
//! stroke. `L_g h` is floored at [`LGH_FLOOR_FRACTION`] of its value at the
//! valve's null with both chambers at `(p_S + p_T)/2` and mid stroke: a
//! measured pressure beyond supply or tank would otherwise flip or zero it,
//! and the division would blow up; at the floor the command saturates.
//!
//! The law is designed here, on the controller's [`AxisModel`]; it runs as
//! its target form ([`Flpc::target_form`], `hydroservo_control::flpc`),
//! the code a rig runs.

use nalgebra::Complex;

use crate::control::poles::gains_from_poles;
use crate::control::{AxisModel, Channel, ControlInput, ControlLaw, ControlOutput, Needs, Parameter};
use crate::error::SimError;
use crate::plant::supply::Supply;
use crate::signals::{Measurement, RefSample, SignalSet};
use hydroservo_control::flpc::Drift;

/// Fraction of the nominal `L_g h` below which it is not trusted.
pub const LGH_FLOOR_FRACTION: f64 = 1e-3;

/// FLPC with its gains and its own model of the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flpc {
    /// The controller's estimates (`M^_eq = model.mass`, `B^_t = model.viscous`).
    pub model: AxisModel,
    /// `[k_a, k_v, k_p]` \[1/s, 1/s^2, 1/s^3\] of `s^3 + k_a s^2 + k_v s + k_p`.
    pub gains: [f64; 3],
    /// Disturbance force-rate estimate K^ \[N/s\]. model.md: 0.
    pub k_hat: f64,
    lgh_floor: f64,
}

/// The two Lie derivatives at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LieDerivatives {
    /// Drift `L_f h` \[N/s\].
    pub lf_h: f64,
    /// Input gain `L_g h` \[N/s per unit u\], on the branch asked for.
    pub lg_h: f64,
}

impl Flpc {
    /// FLPC for `model` with the error poles `poles` (three); errors name
    /// the field `poles`.
    pub fn design(model: AxisModel, poles: &[Complex<f64>]) -> Result<Self, SimError> {
        Ok(Flpc::new(model, gains_from_poles("poles", poles)?))
    }

    /// FLPC for `model` with gains `[k_a, k_v, k_p]` and `K^ = 0`.
    pub fn new(model: AxisModel, gains: [f64; 3]) -> Self {
        let mut f = Flpc { model, gains, k_hat: 0.0, lgh_floor: 0.0 };
        let mid_p = 0.5 * (model.supply.supply_pressure + model.supply.tank_pressure);
        let nominal = f.lie_derivatives(0.5 * model.cylinder.stroke, 0.0, mid_p, mid_p, true).lg_h;
        f.lgh_floor = LGH_FLOOR_FRACTION * nominal;
        f
    }

    /// `L_f h` and `L_g h` (unguarded) at a state, `L_g h` on the branch
    /// `extending` (`u >= 0`) or not.
    pub fn lie_derivatives(&self, x_p: f64, v: f64, p_a: f64, p_b: f64, extending: bool) -> LieDerivatives {
        self.lie_derivatives_at(x_p, v, p_a, p_b, extending, &self.model.supply)
    }

    /// [`Flpc::lie_derivatives`] with the valve fed from `supply`.
    #[inline]
    pub fn lie_derivatives_at(
        &self,
        x_p: f64,
        v: f64,
        p_a: f64,
        p_b: f64,
        extending: bool,
        supply: &Supply,
    ) -> LieDerivatives {
        let d = self.drift(x_p, v, p_a, p_b);
        LieDerivatives { lf_h: d.lf_h, lg_h: self.gain(&d, p_a, p_b, extending, supply) }
    }

    /// `L_f h` and the chamber volumes it was computed at.
    #[inline]
    fn drift(&self, x_p: f64, v: f64, p_a: f64, p_b: f64) -> Drift {
        self.target_form().drift(x_p, v, p_a, p_b)
    }

    /// `L_g h` on the valve's branch `extending`, at the volumes of `d`.
    #[inline]
    fn gain(&self, d: &Drift, p_a: f64, p_b: f64, extending: bool, supply: &Supply) -> f64 {
        self.target_form().input_gain(d, p_a, p_b, extending, &(*supply).into())
    }

    /// `nu = M^ (x_d''' - k_a e'' - k_v e' - k_p e) + B^ x_p'' + K^` \[N/s\].
    #[inline]
    pub fn virtual_input(&self, meas: &Measurement, r: &RefSample) -> f64 {
        self.target_form().virtual_input(&meas.into(), &(*r).into())
    }

    /// `(u, nu)`: the command saturated to [-1, 1] and the virtual input.
    /// A missing acceleration counts as 0 ([`check_pairing`](crate::control::check_pairing)
    /// refuses that pairing before a run).
    #[inline]
    pub fn command(&self, meas: &Measurement, r: &RefSample) -> (f64, f64) {
        self.target_form().command(&meas.into(), &(*r).into())
    }

    /// The law as it runs: gains, floor and the model's numbers it uses.
    #[inline]
    pub fn target_form(&self) -> hydroservo_control::flpc::Flpc {
        let m = &self.model;
        hydroservo_control::flpc::Flpc {
            gains: self.gains,
            k_hat: self.k_hat,
            lgh_floor: self.lgh_floor,
            mass: m.mass,
            viscous: m.viscous,
            cylinder: m.cylinder.controller_model(),
            valve: m.target_valve(),
            supply: m.supply.into(),
            supply_source: m.supply_source,
        }
    }
}

/// The channels of [`Flpc`].
const FLPC_CHANNELS: [Channel; 1] =
    [Channel { name: "nu", unit: "N/s", description: "virtual input, the demanded force rate" }];

impl ControlLaw for Flpc {
    type State = ();

    fn name(&self) -> &'static str {
        "FLPC"
    }

    fn needs(&self) -> Needs {
        Needs { reference: true, signals: SignalSet { acceleration: true, pressures: true } }
    }

    fn channels(&self) -> &'static [Channel] {
        &FLPC_CHANNELS
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter::new("k_a", self.gains[0], "1/s"),
            Parameter::new("k_v", self.gains[1], "1/s^2"),
            Parameter::new("k_p", self.gains[2], "1/s^3"),
            Parameter::new("M^_eq", self.model.mass, "kg"),
            Parameter::new("B^_t", self.model.viscous, "N s/m"),
            Parameter::new("beta^", self.model.cylinder.bulk_modulus, "Pa"),
        ]
    }

    fn error_polynomial(&self) -> Option<Vec<f64>> {
        Some(self.gains.to_vec())
    }

    fn target(&self) -> Option<hydroservo_control::Law> {
        Some(hydroservo_control::Law::Flpc(self.target_form()))
    }

    fn initial_state(&self) {}

    #[inline]
    fn step(&self, _state: &(), input: &ControlInput) -> ((), ControlOutput) {
        let (m, r) = input.target();
        ((), self.target_form().step(&m, &r))
    }
}
