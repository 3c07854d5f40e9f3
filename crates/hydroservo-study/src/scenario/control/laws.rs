//! The closed-loop control kinds' keys and how each becomes a library
//! controller. The design itself (gains from poles, the gain-margin design,
//! the estimates of Eq. 27) is the library's; here are only the keys, their
//! defaults and units.

use hydroservo::control::aflsc::Aflsc;
use hydroservo::control::flpc::Flpc;
use hydroservo::control::flsc::{Flsc, FlscLaw};
use hydroservo::control::linear::{Linear, ProportionalGain};
use hydroservo::control::pid::Pid;
use hydroservo::control::poles::{Complex, parse_pole};
use hydroservo::control::{AxisModel, Controller};
use hydroservo::error::{SimError, short};

use super::context::{AxisContext, model_inputs};
use super::model::{MODEL, model};
use crate::error::{InputError, Res};
use crate::scenario::keys::{DefaultValue::*, Key, Range::*, si};
use crate::scenario::table::{Table, bad};

/// Default poles: model.md section 6's simulation scenarios.
const FLPC_POLES: [&str; 3] = ["-150", "-100+40i", "-100-40i"];
const FLSC_POLES: [&str; 2] = ["-100+40i", "-100-40i"];
/// Default pressure feedback lambda \[m/(s Pa)\] (model.md section 4).
const LAMBDA: f64 = 1e-8;
/// Default adaptation gains (model.md section 6's starting point).
const GAMMA: [f64; 3] = [10.0, 1000.0, 1000.0];

/// The controller's model, a table of every closed-loop kind but PID.
const MODEL_KEY: Key = Key::table("model", &MODEL, "the controller's own estimates of its axis");

/// `kind = "linear"`.
pub const LINEAR: &[Key] = &[
    Key::number(
        "gain_margin",
        si(""),
        Depends("> 1"),
        Si(2.0),
        "gain margin the proportional gain is designed for (a factor: 2 is 6 dB)",
    ),
    Key::number(
        "k_p",
        si("1/m"),
        Positive,
        Absent("designed from gain_margin"),
        "proportional gain, instead of gain_margin",
    ),
    Key::flag("velocity_feedforward", true, "velocity feed-forward A_p / K_q of the reference"),
    MODEL_KEY,
];

/// `kind = "flpc"`.
pub const FLPC: &[Key] = &[
    Key::texts(
        "poles",
        Text("[\"-150\", \"-100+40i\", \"-100-40i\"]"),
        "the 3 error poles [rad/s], \"-150\" or \"-100+40i\"",
    ),
    MODEL_KEY,
];

const FLSC_POLES_KEY: Key =
    Key::texts("poles", Text("[\"-100+40i\", \"-100-40i\"]"), "the 2 error poles [rad/s], \"-100+40i\" or \"-50\"");
const LAMBDA_KEY: Key = Key::number(
    "lambda",
    si("m/(s Pa)"),
    Any,
    Si(LAMBDA),
    "pressure feedback lambda, a flow-pressure coefficient A_p lambda",
);

/// `kind = "flsc"`.
pub const FLSC: &[Key] = &[FLSC_POLES_KEY, LAMBDA_KEY, MODEL_KEY];

/// `kind = "aflsc"`.
pub const AFLSC: &[Key] = &[
    FLSC_POLES_KEY,
    LAMBDA_KEY,
    Key::numbers("gamma", si(""), Text("[10, 1000, 1000]"), "adaptation gains of a^1, a^2, a^3"),
    Key::numbers("alpha", si(""), Text("[0, 0, 0]"), "proportional adaptation gains"),
    Key::numbers("sigma", si("1/s"), Text("[0, 0, 0]"), "sigma-modification towards a^(0), beyond the paper"),
    Key::numbers("a_min", si(""), Absent("no projection"), "lower projection bounds, with a_max (beyond the paper)"),
    Key::numbers("a_max", si(""), Absent("no projection"), "upper projection bounds, with a_min"),
    MODEL_KEY,
];

/// `kind = "pid"`.
pub const PID: &[Key] = &[
    Key::number("k_p", si("1/m"), Finite, Required, "proportional gain"),
    Key::number("k_i", si("1/(m s)"), Finite, Si(0.0), "integral gain"),
    Key::number("k_d", si("s/m"), Finite, Si(0.0), "derivative gain"),
    Key::number("derivative_filter", si("s"), NonNegative, Si(0.0), "time constant T_f of k_d s / (T_f s + 1)"),
    Key::flag("anti_windup", true, "conditional integration while the valve is saturated"),
];

/// Parses the poles of table `t`, `default` when absent. A sampled law
/// cannot place a pole above the Nyquist frequency `pi f_s` \[rad/s\]: such a
/// pole is refused. (The design rules, poles below the slowest mode and a
/// tenth of the sample rate, are checked on the designed law.)
fn poles(t: &mut Table, default: &[&str], ctx: &AxisContext) -> Res<Vec<Complex<f64>>> {
    let key = t.key_name("poles");
    let texts = t.texts_or("poles", default);
    let sample_rate = ctx.sample_rate;
    let nyquist = std::f64::consts::PI * sample_rate;
    let poles: Vec<Complex<f64>> = texts
        .iter()
        .map(|p| {
            let pole = parse_pole(p).ok_or_else(|| {
                bad(&key, format!("{p:?}"), "a pole written like \"-150\", \"-100+40i\" or \"-100-40i\"")
            })?;
            if pole.norm() >= nyquist {
                return Err(bad(
                    &key,
                    format!("{p:?}"),
                    format!(
                        "poles slower than the Nyquist frequency pi f_s = {} rad/s of sample_rate = {sample_rate} Hz \
                         (|p| = {} rad/s)",
                        short(nyquist),
                        short(pole.norm())
                    ),
                ));
            }
            Ok(pole)
        })
        .collect::<Res<_>>()?;
    Ok(poles)
}

/// Three gains, one per estimate, `default` when absent.
fn triple(t: &mut Table, name: &str, default: [f64; 3]) -> Res<[f64; 3]> {
    let v = t.numbers_or(name, Some(&default)).unwrap_or_default();
    <[f64; 3]>::try_from(v.as_slice())
        .map_err(|_| bad(&t.key_name(name), format!("{v:?}"), "a list of 3 gains, for a^1, a^2, a^3"))
}

/// The controller's model from the kind's `model` table.
fn axis_model(t: &mut Table, ctx: &AxisContext) -> Res<AxisModel> {
    let mut m = t.table("model")?;
    let model = model(&mut m, &ctx.model)?;
    t.put_table("model", m);
    Ok(model)
}

/// `kind = "linear"`: the gain-margin design, or a given gain.
pub fn linear(t: &mut Table, ctx: &AxisContext, _: Option<&str>) -> Res<Controller> {
    let key = t.path().to_string();
    let model = axis_model(t, ctx)?;
    let gain = match (t.has("k_p"), t.has("gain_margin")) {
        (true, true) => return Err(InputError::Message(format!("{key}: give either k_p or gain_margin, not both"))),
        (true, false) => ProportionalGain::Fixed(t.number_unchecked("k_p", f64::NAN)),
        (false, _) => ProportionalGain::GainMargin(t.number_unchecked("gain_margin", 2.0)),
    };
    let ff = t.flag("velocity_feedforward");
    let linear = Linear::design(&model, gain, ff).map_err(|e| match e.within(&key) {
        SimError::InvalidParameter { key: k, value, allowed } => {
            SimError::InvalidParameter { key: k, value, allowed: format!("{allowed}; {}", model_inputs(&key, &model)) }
        }
        other => other,
    })?;
    Ok(linear.into())
}

/// `kind = "flpc"`.
pub fn flpc(t: &mut Table, ctx: &AxisContext, _: Option<&str>) -> Res<Controller> {
    let poles = poles(t, &FLPC_POLES, ctx)?;
    let model = axis_model(t, ctx)?;
    Ok(Flpc::design(model, &poles).map_err(|e| e.within(&t.path().to_string()))?.into())
}

/// The FLSC law of FLSC and AFLSC, from their shared keys.
fn flsc_law(t: &mut Table, ctx: &AxisContext) -> Res<FlscLaw> {
    let poles = poles(t, &FLSC_POLES, ctx)?;
    let lambda = t.number("lambda")?;
    let model = axis_model(t, ctx)?;
    Ok(FlscLaw::design(model, &poles, lambda).map_err(|e| e.within(&t.path().to_string()))?)
}

/// `kind = "flsc"`.
pub fn flsc(t: &mut Table, ctx: &AxisContext, _: Option<&str>) -> Res<Controller> {
    Ok(Flsc::new(flsc_law(t, ctx)?).into())
}

/// `kind = "aflsc"`.
pub fn aflsc(t: &mut Table, ctx: &AxisContext, _: Option<&str>) -> Res<Controller> {
    let key = t.path().to_string();
    let law = flsc_law(t, ctx)?;
    let gamma = triple(t, "gamma", GAMMA)?;
    let alpha = triple(t, "alpha", [0.0; 3])?;
    let sigma = triple(t, "sigma", [0.0; 3])?;
    check_leakage(&t.key_name("sigma"), &sigma, ctx.sample_rate)?;
    let bounds = match (t.has("a_min"), t.has("a_max")) {
        (false, false) => None,
        (true, true) => Some((triple(t, "a_min", [0.0; 3])?, triple(t, "a_max", [0.0; 3])?)),
        _ => return Err(InputError::Message(format!("{key}: give both a_min and a_max, or neither"))),
    };
    let within = |e: SimError| e.within(&key);
    Ok(Aflsc::design(law, gamma, alpha).map_err(within)?.bounded(sigma, bounds).map_err(within)?.into())
}

/// `kind = "pid"`.
pub fn pid(t: &mut Table, ctx: &AxisContext, _: Option<&str>) -> Res<Controller> {
    let key = t.path().to_string();
    // No default gain: a stable K_p depends on the axis (the linear
    // baseline's margin-2 gain is 4.2 /m on HSS 1, 40 /m suits the
    // single-rod preset), so it must be set.
    if !t.has("k_p") {
        return Err(InputError::Message(format!(
            "{key}.k_p is missing: the proportional gain of kind \"pid\" (1/m; the linear kind's gain_margin design gives a stable one)"
        )));
    }
    let k_p = t.number_unchecked("k_p", f64::NAN);
    let k_i = t.number_unchecked("k_i", 0.0);
    let k_d = t.number_unchecked("k_d", 0.0);
    let t_f = t.number_unchecked("derivative_filter", 0.0);
    let anti_windup = t.flag("anti_windup");
    let pid = Pid::design(k_p, k_i, k_d, t_f, anti_windup).map_err(|e| e.within(&key))?;
    check_finite_terms(&key, &pid, 1.0 / ctx.sample_rate)?;
    Ok(pid.into())
}

/// The sigma-modification's discrete update is `I_k+1 = (1 - sigma T) I_k
/// + e w T`: with `sigma T >= 1` the leakage overshoots zero each sample
/// (at `sigma T > 2` it diverges), so such a design is refused, not run.
fn check_leakage(key: &str, sigma: &[f64; 3], sample_rate: f64) -> Res<()> {
    for (j, s) in sigma.iter().enumerate() {
        if s / sample_rate >= 1.0 {
            return Err(bad(
                key,
                format!("{sigma:?}"),
                format!(
                    "each < the sample rate {sample_rate} Hz (sigma_{} T = {} >= 1 makes the discrete leakage \
                     overshoot and diverge)",
                    j + 1,
                    short(s / sample_rate)
                ),
            ));
        }
    }
    Ok(())
}

/// The PID's terms for an error of 1 m: `K_p`, `K_i T` per sample and the
/// derivative's `K_d / (T_f + T)` must be finite numbers. A gain whose
/// product with the sample period overflows (`k_d = 1e308` at 1 ms) makes
/// the command infinite at the first movement.
fn check_finite_terms(key: &str, pid: &Pid, dt: f64) -> Res<()> {
    let terms = [
        ("k_i", pid.k_i, pid.k_i * dt, "k_i T"),
        ("k_d", pid.k_d, pid.k_d / (pid.derivative_filter + dt), "k_d / (derivative_filter + T)"),
    ];
    for (name, gain, term, what) in terms {
        if !term.is_finite() {
            return Err(bad(
                &format!("{key}.{name}"),
                short(gain),
                format!("a gain whose term {what} is finite at T = {} s; it overflows", short(dt)),
            ));
        }
    }
    Ok(())
}
